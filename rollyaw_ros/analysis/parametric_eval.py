"""``rollyaw parametric-eval``: the parametric-roll detector on independent truths (issue 25, item 3).

Onsets (:mod:`rollyaw_ros.truth.parametric_truth`, which shares no code with the detector): for each roll
period T0, nominal growth (sigma T0) and sea kind (a regular wave met at about 2 w0, as in a model basin, or
narrow-band irregular waves) ``runs`` realizations whose other parameters are drawn at random (seeded) from
the ranges of :func:`draw_onset`; the IMU at each rate with 0.5 deg noise on roll and pitch. An onset counts
when the roll envelope doubles from its pre-onset level within 20 T0 and the doubling is the parametric
excitation's (the counterfactual without GM variation does not double by then + T0); it is a hit when the
alarm comes no later than one T0 after the doubling (an alarm before the onset is a false alarm, not a hit).

False alarms: seas without parametric excitation, with pitch (:func:`draw_null`): ``beam`` (the roll from
beam waves, a weak longitudinal sea), ``head`` and ``following`` (longitudinal seas met at 1.8-2.2 w0, the
2:1 frequency condition of parametric roll without any GM variation, and a beam component), each at the
roll periods of the onsets; and ``kf-eval``: every scenario of ``rollyaw kf-eval --scenarios`` on the
package's own truth (:mod:`rollyaw_ros.truth.rk4_truth`, no pitch in it), with a pitch from a head sea met at
twice its roll frequency (the worst case). Rising edges of the alarm per hour, with the exact (Garwood)
Poisson upper bound at 95 %.

Baselines in the same run, on the same records, with thresholds from the same false-alarm design on the
calibration records (``scripts/parametric_calibrate.py``): ``envelope`` (the roll envelope, sqrt(2) times
the RMS roll over the last roll period, above X deg), ``amplitude-ratio`` (the roll amplitude over its robust
reference above A: doubling without pitch) and ``growth`` (the roll amplitude's growth rate per roll period
above G).
"""
from __future__ import annotations

import math
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..identification.parametric_roll import RATE_DESIGNS, ParametricRollDetector, ParametricRollOptions
from ..truth import parametric_truth as pt

if TYPE_CHECKING:
    from ..core.vessel import Vessel

DEG = math.pi / 180.0
PERIODS_S = (10.0, 20.0, 32.0)
GROWTHS = (0.2, 0.4, 0.8)
SEAS = ('regular', 'irregular')
RATES_HZ = (1.0, 10.0)
NULL_FAMILIES = ('beam', 'head', 'following', 'kf-eval', 'tuned')
CALIBRATION_PERIODS_S = (12.0, 16.0, 25.0)
CALIBRATION_FAMILIES = ('beam', 'head', 'following')
DESIGN_MTBFA_H = 100.0
PRE_PERIODS = 15.0       # onset at 15 T0 (the first 10 T0 are the detector's warm-up)
POST_PERIODS = 20.0      # an onset must double within 20 T0
NOISE_RAD = 0.5 * DEG
# Baseline thresholds: the same false-alarm design (100 h) on the calibration records
# (scripts/parametric_calibrate.py); the detector's own threshold is ParametricRollOptions.threshold.
BASELINES = {'envelope': 13.8, 'amplitude-ratio': 5.3, 'growth': 1.29}


def _uniform(rng, lo, hi):
    return float(rng.uniform(lo, hi))


def wave_length_for(omega_e: float, speed: float, heading: str) -> float:
    """Wave length (m) of the waves met at ``omega_e`` rad/s at ``speed`` m/s from ahead / astern.

    Parameters
    ----------
    omega_e : float
        Encounter frequency, rad/s.
    speed : float
        Ship speed, m/s.
    heading : str
        'head' (waves from ahead) or 'following' (from astern).

    Returns
    -------
    float
        The deep-water wave length 2 pi g / w^2 of the wave frequency w met at ``omega_e``, m.
    """
    sea = pt.LongitudinalSea(encounter_ratio=1.0, heading=heading, speed_m_per_s=speed)
    w = sea.wave_peak(omega_e)
    return 2.0 * math.pi * pt.G / (w * w)


def _longitudinal(rng, w0, ratio, heading, regular=False, steepness=(1 / 60, 1 / 30), hs_max=9.0):
    """A longitudinal sea met at ``ratio`` w0, a ship length near the wave length, a speed that can meet it."""
    we = ratio * w0
    if heading == 'head':
        speed = _uniform(rng, 3.0, 8.0)
    else:
        speed = _uniform(rng, 0.3, 0.8) * pt.G / (4.0 * we)
    lam = wave_length_for(we, speed, heading)
    length = float(np.clip(lam * _uniform(rng, 0.7, 1.3), 60.0, 400.0))
    hs = min(hs_max, lam * _uniform(rng, *steepness))
    sea = pt.LongitudinalSea(hs_m=hs, encounter_ratio=ratio, heading=heading, speed_m_per_s=speed,
                             gamma=_uniform(rng, 3.3, 7.0), components=1 if regular else 60)
    return sea, length


def _ship(rng, period, length):
    return pt.RollShip(period_s=period, zeta=_uniform(rng, 0.03, 0.06), q_per_rad=_uniform(rng, 0.3, 0.6),
                       c3_per_rad2=_uniform(rng, 2.0, 4.0), length_m=length)


def draw_onset(rng: np.random.Generator, period: float, growth: float, sea_kind: str) -> pt.Case:
    """A random parametric-roll onset (a :class:`~rollyaw_ros.truth.parametric_truth.Case`).

    Roll period ``period`` s, nominal growth ``growth`` per period, ``sea_kind`` 'regular' or 'irregular'; drawn: the
    damping (zeta 0.03-0.06, q 0.3-0.6 1/rad, c3 2-4 1/rad^2), from ahead (70 %) or astern, the encounter
    ratio 1.9-2.1, speed, the ship's length 0.7-1.3 wave lengths (60-400 m), Hs 1/60-1/30 of the wave length
    (at most 9 m), the beam background (roll 0.75-2 deg standard deviation, peak 0.8-1.8 w0) and the onset's
    kind (GM variation switched on, or a wave group arriving).

    Parameters
    ----------
    rng : numpy.random.Generator
        The random draws' generator.
    period : float
        Natural roll period T0, s.
    growth : float
        Nominal growth sigma T0 of the roll envelope per roll period (dimensionless).
    sea_kind : str
        'regular' (one wave component) or 'irregular' (narrow-band, 60 components).

    Returns
    -------
    Case
        The ship, its longitudinal and beam seas and the onset at :data:`PRE_PERIODS` T0 (s).
    """
    w0 = 2.0 * math.pi / period
    heading = 'head' if rng.uniform() < 0.7 else 'following'
    sea, length = _longitudinal(rng, w0, _uniform(rng, 1.9, 2.1), heading, regular=sea_kind == 'regular')
    beam = pt.BeamSea(roll_std_rad=_uniform(rng, 0.75, 2.0) * DEG, peak_ratio=_uniform(rng, 0.8, 1.8))
    onset = pt.Onset(time_s=PRE_PERIODS * period, growth_per_period=growth,
                     kind='gm' if rng.uniform() < 0.5 else 'group')
    return pt.Case(ship=_ship(rng, period, length), longitudinal=sea, beam=beam, onset=onset,
                   name=f'onset T0 {period:g} s, growth {growth:g}, {sea_kind}')


def draw_null(rng: np.random.Generator, family: str, period: float) -> pt.Case:
    """A random sea without parametric excitation (a :class:`~rollyaw_ros.truth.parametric_truth.Case`).

    Of ``family`` 'beam', 'head' or 'following' (see the module docstring; or 'tuned', met at 1.8-2.2 w0) for
    a ship of roll period ``period`` s.

    Parameters
    ----------
    rng : numpy.random.Generator
        The random draws' generator.
    family : str
        'beam', 'head', 'following' or 'tuned'.
    period : float
        Natural roll period T0, s.

    Returns
    -------
    Case
        The ship and its seas, without an onset.

    Raises
    ------
    ValueError
        For another family.
    """
    w0 = 2.0 * math.pi / period
    if family == 'beam':
        sea, length = _longitudinal(rng, w0, _uniform(rng, 0.8, 3.0), 'head', steepness=(1 / 200, 1 / 80))
        beam = pt.BeamSea(roll_std_rad=_uniform(rng, 1.0, 4.0) * DEG, peak_ratio=_uniform(rng, 0.7, 1.5))
    elif family in ('head', 'following'):
        sea, length = _longitudinal(rng, w0, _uniform(rng, 0.5, 3.5), family)
        beam = pt.BeamSea(roll_std_rad=_uniform(rng, 0.5, 2.0) * DEG, peak_ratio=_uniform(rng, 0.8, 1.8))
    elif family == 'tuned':
        heading = 'head' if rng.uniform() < 0.7 else 'following'
        sea, length = _longitudinal(rng, w0, _uniform(rng, 1.8, 2.2), heading)
        beam = pt.BeamSea(roll_std_rad=_uniform(rng, 0.5, 2.0) * DEG, peak_ratio=_uniform(rng, 0.8, 1.8))
    else:
        raise ValueError(family)
    return pt.Case(ship=_ship(rng, period, length), longitudinal=sea, beam=beam, onset=None,
                   name=f'{family} T0 {period:g} s')


def _rng(seed, *key):
    return np.random.default_rng([int(seed), zlib.crc32('/'.join(map(str, key)).encode())])


def _stack(records):
    """One record with the runs of ``records`` (same times) side by side."""
    first = records[0]
    cat = {k: np.concatenate([getattr(r, k) for r in records], axis=1)
           for k in ('roll_true', 'pitch_true')}
    cat.update({k: np.concatenate([getattr(r, k) for r in records])
                for k in ('pre_level_rad', 'doubling_s', 'background_doubling_s', 'peak_envelope_rad')})
    return first.t, cat


def simulate_set(cases: Sequence[pt.Case], duration: float, rate: float,
                 rng: np.random.Generator) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """True roll and pitch (S, N) at ``rate`` Hz of one realization of each case, and the labels.

    The same sample times for every case; no measurement noise (:func:`with_noise` adds it).

    Parameters
    ----------
    cases : sequence of Case
        N cases of :mod:`rollyaw_ros.truth.parametric_truth`.
    duration : float
        Record length, s.
    rate : float
        Sample rate, Hz.
    rng : numpy.random.Generator
        The truth's random generator (its waves).

    Returns
    -------
    t : numpy.ndarray
        (S,) sample times, s.
    labels : dict
        ``roll_true``, ``pitch_true`` (S, N), rad; per run (N,): ``pre_level_rad`` (rad), ``doubling_s``,
        ``background_doubling_s`` (s, NaN: never), ``peak_envelope_rad`` (rad).
    """
    recs = [pt.simulate(c, duration, rate, 1, rng, noise_rad=0.0) for c in cases]
    return _stack(recs)


def with_noise(true: np.ndarray, rng: np.random.Generator, noise: float = NOISE_RAD) -> np.ndarray:
    """The IMU's measurement: ``true`` plus white Gaussian noise of standard deviation ``noise``.

    Parameters
    ----------
    true : numpy.ndarray
        Noise-free angles, rad.
    rng : numpy.random.Generator
        The noise's random generator.
    noise : float
        Noise standard deviation, rad.

    Returns
    -------
    numpy.ndarray
        The measured angles, rad (the shape of ``true``).
    """
    return true + noise * rng.standard_normal(true.shape)


def decimate(t: np.ndarray, arrays: Sequence[np.ndarray], rate_from: float,
             rate_to: float) -> tuple[np.ndarray, list[np.ndarray]]:
    """Every k-th sample (k = round(rate_from / rate_to)) of ``t`` and of each array (along its first axis).

    Parameters
    ----------
    t : numpy.ndarray
        (S,) sample times, s.
    arrays : sequence of numpy.ndarray
        Records (S, ...) at ``rate_from``.
    rate_from, rate_to : float
        The records' rate and the wanted rate, Hz (``rate_to`` divides ``rate_from``).

    Returns
    -------
    t : numpy.ndarray
        The kept times, s.
    arrays : list of numpy.ndarray
        The kept samples of each record.
    """
    step = int(round(rate_from / rate_to))
    return t[::step], [a[::step] for a in arrays]


class _Baselines:
    """The baseline detectors on the detector's own front end (so that the comparison is of the evidence,
    not of the filters): per block, a threshold rule with the detector's warm-up and a re-arm after the
    statistic falls below its threshold for a roll period.
    """

    def __init__(self, n, thresholds):
        self.th = thresholds
        self.n = n
        self.ms = np.zeros(n)           # roll mean square over the last roll period (the envelope baseline)
        self.mean = np.zeros(n)
        self.t = None
        self.state = {k: np.zeros(n, bool) for k in thresholds}
        self.below_since = {k: np.zeros(n) for k in thresholds}
        self.edges = {k: [[] for _ in range(n)] for k in thresholds}

    def update(self, t, roll, snap):
        """Advance to block time ``t``; returns the statistics (or None on the first block)."""
        if self.t is None:
            self.t = t
            self.mean = roll.copy()
            return None
        dt = t - self.t
        self.t = t
        period = snap['roll_period_s']
        a = np.exp(-dt / (5.0 * period))
        self.mean = a * self.mean + (1 - a) * roll
        a = np.exp(-dt / period)
        self.ms = a * self.ms + (1 - a) * (roll - self.mean) ** 2
        ready = snap['ready']
        values = {'envelope': np.sqrt(2.0 * self.ms) / DEG, 'amplitude-ratio': snap['amplitude_ratio'],
                  'growth': snap['growth_rate_per_s'] * period}
        for k, th in self.th.items():
            over = ready & (values[k] >= th)
            rise = over & ~self.state[k]
            for j in np.flatnonzero(rise):
                self.edges[k][j].append(t)
            self.below_since[k] = np.where(over, t, self.below_since[k])
            self.state[k] = over | (self.state[k] & (t - self.below_since[k] < period))
        return values


def run_detectors(t: np.ndarray, roll: np.ndarray, pitch: np.ndarray, options: ParametricRollOptions | None = None,
                  baselines: dict[str, float] | None = None, calibration: bool = False) -> dict[str, object]:
    """Alarm rising-edge times (s) of the detector and of each baseline on records (S, N).

    {'detector': [N arrays], name: [N arrays]}; with ``calibration`` also the detector's CUSUM excursion maxima
    (``'excursions'``) and the baselines' statistics and the detector's score per block (``'statistics'``: name ->
    (B, N) array, with ``'score'`` and ``'dt_periods'``).

    Parameters
    ----------
    t : numpy.ndarray
        (S,) sample times, s.
    roll, pitch : numpy.ndarray
        (S, N) measured roll and pitch, rad, N records run side by side.
    options : ParametricRollOptions or None
        The detector's options (None: its defaults).
    baselines : dict or None
        {baseline name: threshold} (envelope deg, amplitude ratio, growth per roll period); None:
        :data:`BASELINES`.
    calibration : bool
        Also return the CUSUM excursion maxima, the baselines' statistics and the detector's score.

    Returns
    -------
    dict
        {'detector': list of N arrays of alarm rising-edge times (s), baseline name: the same}; with
        ``calibration`` also ``'excursions'`` (array) and ``'statistics'`` ({name: (B, N) array,
        ``'dt_periods'``: block length in roll periods}).
    """
    n = roll.shape[1]
    det = ParametricRollDetector(options, batch=n)
    if calibration:
        det.track_excursions()
    base = _Baselines(n, BASELINES if baselines is None else baselines)
    edges = [[] for _ in range(n)]
    was = np.zeros(n, bool)
    traces = {k: [] for k in (*base.th, 'score', 'dt_periods')}
    for k in range(t.size):
        det.add(t[k], roll[k], pitch[k])
        if det._t is not None and det._t != base.t and det._block is None:
            snap = det.snapshot()
            values = base.update(det._t, det._x[0] + det._mean[0], snap)
            if calibration and values is not None:
                for name, v in (*values.items(), ('score', snap['score'])):
                    traces[name].append(np.where(snap['ready'], v, -np.inf))
                traces['dt_periods'].append(np.broadcast_to(getattr(det, '_dt_periods', 0.0), (n,)).copy())
            now = snap['alarm']
            for j in np.flatnonzero(now & ~was):
                edges[j].append(float(t[k]))
            was = now
    out = {'detector': [np.asarray(e) for e in edges]}
    out.update({k: [np.asarray(e) for e in v] for k, v in base.edges.items()})
    if calibration:
        out['excursions'] = np.asarray(det.excursions + det.open_excursions())
        out['statistics'] = {k: np.asarray(v) for k, v in traces.items()}
    return out


def exceedance_maxima(values: np.ndarray, dt_periods: object, base: float) -> np.ndarray:
    """Maxima of ``values - base`` over the runs of blocks where it is positive (per column of (B, N)).

    Parameters
    ----------
    values : numpy.ndarray
        (B, N) a baseline's statistic or the detector's score per block (its own unit: deg, ratio, growth per
        roll period, or the score's).
    dt_periods : object
        Not used (the blocks' lengths in roll periods; the maxima do not depend on them).
    base : float
        The level excursions are counted from, in the unit of ``values``.

    Returns
    -------
    numpy.ndarray
        The maxima of every excursion above ``base``, over all columns, in the unit of ``values`` (minus
        ``base``).
    """
    from ..identification.parametric_roll import excursion_maxima
    return excursion_maxima(np.maximum(np.asarray(values) - base, 0.0))


def calibrate(rates: Sequence[float] = RATES_HZ, periods: Sequence[float] = CALIBRATION_PERIODS_S,
              families: Sequence[str] = CALIBRATION_FAMILIES, runs: int = 4, seed: int = 1000,
              mtbfa_h: float = DESIGN_MTBFA_H, options: ParametricRollOptions | None = None,
              progress: Callable[[int, int, str], object] | None = None) -> dict[str, object]:
    """The false-alarm design on calibration records: the thresholds of the detector and the baselines.

    On other seeds, roll periods and families than :func:`evaluate`'s: per rate, the detector's CUSUM and score
    thresholds, each for a mean time between false alarms of 2 ``mtbfa_h`` hours (so that the detector's two
    alarms together meet ``mtbfa_h``), and the thresholds of the baselines for ``mtbfa_h`` hours
    (:func:`~rollyaw_ros.identification.parametric_roll.design_threshold`); the largest over the rates is the
    design. ``runs`` one-hour records per family and period.

    Parameters
    ----------
    rates : sequence of float
        IMU rates, Hz.
    periods : sequence of float
        Natural roll periods of the calibration ships, s.
    families : sequence of str
        Families of :func:`draw_null`.
    runs : int
        One-hour records per family and period.
    seed : int
        Random seed.
    mtbfa_h : float
        The design's mean time between false alarms, h.
    options : ParametricRollOptions or None
        The detector's options (None: its defaults).
    progress : callable or None
        ``progress(step, total, what)`` after every family and period.

    Returns
    -------
    dict
        ``hours`` (h simulated), ``mtbfa_h`` (h), ``rates``: {rate Hz: {'detector' (the CUSUM), 'score' and
        each baseline: the dict of ``design_threshold`` (the score's and a baseline's with its ``base``)}},
        ``design``: {name: the largest threshold over the rates} (the CUSUM's, the score's, and the baselines' in
        their units).
    """
    from ..identification.parametric_roll import design_threshold
    options = (options if options is not None else ParametricRollOptions()).validated()
    rates = tuple(sorted(set(float(r) for r in rates)))
    base_rate = max(10.0, max(rates))
    collected = {r: {'excursions': [], 'statistics': {k: [] for k in (*BASELINES, 'score')}} for r in rates}
    hours = 0.0
    total, step = len(families) * len(periods), 0
    for family in families:
        for period in periods:
            rng = _rng(seed, 'calibration', family, period)
            cases = [draw_null(rng, family, period) for _ in range(runs)]
            t, rec = simulate_set(cases, 3600.0 * NULL_RUN_HOURS, base_rate, rng)
            hours += runs * NULL_RUN_HOURS
            for rate in rates:
                tt, (rt, pt_) = decimate(t, [rec['roll_true'], rec['pitch_true']], base_rate, rate)
                nrng = _rng(seed, 'calibration-noise', family, period, rate)
                out = run_detectors(tt, with_noise(rt, nrng), with_noise(pt_, nrng), options, calibration=True)
                collected[rate]['excursions'].append(out['excursions'])
                for k in (*BASELINES, 'score'):
                    collected[rate]['statistics'][k].append(out['statistics'][k])
            step += 1
            if progress is not None:
                progress(step, total, f'calibration {family} T0 {period:g} s')
    result = {'hours': hours, 'mtbfa_h': mtbfa_h, 'rates': {}}
    for rate in rates:
        c = collected[rate]
        # the detector's two alarms (CUSUM, Shewhart on the score) each at twice the design's time: together it
        row = {'detector': design_threshold(np.concatenate(c['excursions']), hours, 2.0 * mtbfa_h)}
        for k in (*BASELINES, 'score'):
            values = np.concatenate([v.reshape(-1) for v in c['statistics'][k]])
            base = float(np.quantile(values[np.isfinite(values)], 0.99))
            maxima = np.concatenate([exceedance_maxima(v, None, base) for v in c['statistics'][k]])
            d = design_threshold(maxima, hours, mtbfa_h * (2.0 if k == 'score' else 1.0))
            d['threshold'] += base
            d['base'] = base
            row[k] = d
        result['rates'][rate] = row
    result['design'] = {name: max(result['rates'][r][name]['threshold'] for r in rates)
                        for name in ('detector', 'score', *BASELINES)}
    return result


def poisson_upper(count: int, exposure: float, level: float = 0.95) -> float:
    """The exact one-sided upper confidence bound of a Poisson rate (count events in ``exposure``).

    Parameters
    ----------
    count : int
        Events seen.
    exposure : float
        The time they were seen in, h (or any unit: the bound is per that unit).
    level : float
        Confidence level.

    Returns
    -------
    float
        The upper bound of the rate, per unit of ``exposure`` (1/h).
    """
    from scipy import stats  # here, not at import: scipy.stats costs every `rollyaw` command ~0.3 s
    return float(stats.chi2.ppf(level, 2 * (count + 1)) / (2.0 * exposure))


@dataclass
class Evaluation:
    """The result of :func:`evaluate`: rows of the onsets and of the false alarms, delays and the options.

    Attributes
    ----------
    onsets : list
        One dict per (rate, period, growth, sea, detector): ``rate_Hz`` (Hz), ``period_s`` (s),
        ``growth_per_period``, ``onsets``, ``hits``, ``hit_rate``, delay quantiles (roll periods after the
        doubling), counts of early, missed and background doublings, ``pre_level_median_deg`` (deg).
    nulls : list
        One dict per (rate, family, detector): ``exposure_h`` (h), ``false_alarms``, ``false_alarms_per_h`` and
        ``false_alarms_per_h_upper95`` (1/h).
    delays : dict
        {'<rate> Hz/<detector>': array of the delays after doubling of every counted onset, roll periods (NaN:
        missed)}.
    meta : dict
        The options: runs, ``rates_Hz``, ``periods_s``, growths, seas, ``null_hours_per_family`` (h), families,
        seed, the detector's thresholds (CUSUM, score; by rate or fixed, the designs), the baselines'
        thresholds, ``noise_deg`` (deg).
    """

    onsets: list = field(default_factory=list)        # one row per (rate, period, growth, sea, detector)
    nulls: list = field(default_factory=list)         # one row per (rate, family, detector)
    delays: dict = field(default_factory=dict)        # (rate, detector) -> delays after doubling (s / T0)
    meta: dict = field(default_factory=dict)


DETECTORS = ('detector', *BASELINES)


def _score_onsets(edges, t_on, doubling, background, period):
    """Per run: (counts as an onset, hit, delay after the doubling in periods (NaN: missed), alarm before
    the onset).
    """
    onset = np.isfinite(doubling) & (doubling <= t_on + POST_PERIODS * period) & \
        ~(background <= doubling + period)
    out = []
    for j, e in enumerate(edges):
        before = bool(np.any(e < t_on))
        after = e[e >= t_on]
        first = float(after[0]) if after.size else math.nan
        delay = (first - doubling[j]) / period if math.isfinite(first) else math.nan
        hit = bool(onset[j] and math.isfinite(delay) and delay <= 1.0)
        out.append((bool(onset[j]), hit, delay, before))
    return out


def evaluate(runs: int = 10, rates: Sequence[float] = RATES_HZ, periods: Sequence[float] = PERIODS_S,
             growths: Sequence[float] = GROWTHS, seas: Sequence[str] = SEAS, null_hours: float = 10.0,
             families: Sequence[str] = NULL_FAMILIES, seed: int = 0, options: ParametricRollOptions | None = None,
             baselines: dict[str, float] | None = None, progress: Callable[[int, int, str], object] | None = None,
             vessel: Vessel | None = None) -> Evaluation:
    """The whole evaluation (module docstring); ``progress(step, total, what)`` is called as it goes.

    Parameters
    ----------
    runs : int
        Simulated onsets per roll period, growth and sea.
    rates : sequence of float
        IMU rates, Hz (each dividing max(10, the highest)).
    periods : sequence of float
        Natural roll periods T0 of the onsets and of the seas without parametric excitation, s.
    growths : sequence of float
        Nominal growth rates sigma T0 per roll period of the onsets (dimensionless).
    seas : sequence of str
        Onset seas: 'regular' and/or 'irregular'.
    null_hours : float
        Simulated hours per family of seas without parametric excitation, h.
    families : sequence of str
        Those families (:data:`NULL_FAMILIES`).
    seed : int
        Random seed.
    options : ParametricRollOptions or None
        The detector's options (None: its defaults).
    baselines : dict or None
        {baseline name: threshold}; None: :data:`BASELINES`.
    progress : callable or None
        ``progress(step, total, what)`` after every onset condition and false-alarm period.
    vessel : Vessel or None
        The ship of the ``kf-eval`` family's truth (None: the node's default vessel).

    Returns
    -------
    Evaluation
        The onset and false-alarm rows, the delays (roll periods) and the options.
    """
    options = (options if options is not None else ParametricRollOptions()).validated()
    baselines = BASELINES if baselines is None else baselines
    ev = Evaluation()
    names = ('detector', *baselines)
    rates = tuple(sorted(set(float(r) for r in rates)))
    base_rate = max(10.0, max(rates))
    conditions = [(p, g, s) for p in periods for g in growths for s in seas]
    fams = list(families)
    total = len(conditions) + len(fams) * max(1, len(periods))
    step = 0

    def tick(what):
        nonlocal step
        step += 1
        if progress is not None:
            progress(step, total, what)

    delays = {(r, d): [] for r in rates for d in names}
    for period, growth, sea in conditions:
        rng = _rng(seed, 'onset', period, growth, sea)
        cases = [draw_onset(rng, period, growth, sea) for _ in range(runs)]
        duration = (PRE_PERIODS + POST_PERIODS + 2.0) * period
        t, rec = simulate_set(cases, duration, base_rate, rng)
        for rate in rates:
            tt, (rt, pt_) = decimate(t, [rec['roll_true'], rec['pitch_true']], base_rate, rate)
            nrng = _rng(seed, 'noise', period, growth, sea, rate)
            edges = run_detectors(tt, with_noise(rt, nrng), with_noise(pt_, nrng), options, baselines)
            for name in names:
                sc = _score_onsets(edges[name], PRE_PERIODS * period, rec['doubling_s'],
                                   rec['background_doubling_s'], period)
                counted = [s for s in sc if s[0]]
                d = [s[2] for s in counted]
                delays[(rate, name)] += d
                ev.onsets.append({
                    'rate_Hz': rate, 'period_s': period, 'growth_per_period': growth, 'sea': sea,
                    'detector': name, 'runs': runs, 'onsets': len(counted),
                    'hits': sum(s[1] for s in counted),
                    'hit_rate': (sum(s[1] for s in counted) / len(counted)) if counted else math.nan,
                    'delay_median_periods': float(np.nanmedian(d)) if counted and np.isfinite(d).any() else math.nan,
                    'delay_p90_periods': float(np.nanpercentile(d, 90)) if counted and np.isfinite(d).any()
                    else math.nan,
                    'before_doubling': sum(1 for s in counted if math.isfinite(s[2]) and s[2] < 0),
                    'missed': sum(1 for s in counted if not math.isfinite(s[2])),
                    'alarm_before_onset': sum(s[3] for s in sc),
                    'background_doublings': int(np.sum(np.isfinite(rec['doubling_s'])
                                                       & (rec['background_doubling_s']
                                                          <= rec['doubling_s'] + period))),
                    'no_doubling': int(np.sum(~np.isfinite(rec['doubling_s']))),
                    'doubling_median_periods': float(np.nanmedian((rec['doubling_s'] - PRE_PERIODS * period)
                                                                   / period))
                    if np.isfinite(rec['doubling_s']).any() else math.nan,
                    'pre_level_median_deg': float(np.median(rec['pre_level_rad']) / DEG),
                })
        tick(f'onsets T0 {period:g} s, growth {growth:g}, {sea}')
    ev.delays = {f'{r:g} Hz/{d}': np.asarray(v) for (r, d), v in delays.items()}
    for family in fams:
        counts = {(r, d): 0 for r in rates for d in names}
        exposure = {r: 0.0 for r in rates}
        for period in (periods if family != 'kf-eval' else (None,)):
            t, true_roll, true_pitch, hours = _null_records(family, period, null_hours / (
                len(periods) if family != 'kf-eval' else 1), seed, base_rate, vessel)
            for rate in rates:
                tt, (rt, pt_) = decimate(t, [true_roll, true_pitch], base_rate, rate)
                nrng = _rng(seed, 'null-noise', family, period, rate)
                edges = run_detectors(tt, with_noise(rt, nrng), with_noise(pt_, nrng), options, baselines)
                for name in names:
                    counts[(rate, name)] += sum(int(e.size) for e in edges[name])
                exposure[rate] += hours
            tick(f'false alarms {family}' + (f' T0 {period:g} s' if period else ''))
        for rate in rates:
            for name in names:
                c, h = counts[(rate, name)], exposure[rate]
                ev.nulls.append({'rate_Hz': rate, 'family': family, 'detector': name, 'exposure_h': h,
                                 'false_alarms': c, 'false_alarms_per_h': c / h if h else math.nan,
                                 'false_alarms_per_h_upper95': poisson_upper(c, h) if h else math.nan})
    ev.meta = {'runs': runs, 'rates_Hz': list(rates), 'periods_s': list(periods), 'growths': list(growths),
               'seas': list(seas), 'null_hours_per_family': null_hours, 'families': fams, 'seed': seed,
               'threshold': options.threshold, 'score_threshold': options.score_threshold,
               'thresholds_by_rate': options.by_rate, 'rate_designs': [list(d) for d in RATE_DESIGNS],
               'baselines': dict(baselines), 'noise_deg': NOISE_RAD / DEG}
    return ev


NULL_RUN_HOURS = 1.0


def _null_records(family, period, hours, seed, rate, vessel=None):
    """(t, true roll, true pitch, simulated hours) of ``hours`` hours of ``family`` seas (1 h records)."""
    n = max(1, int(math.ceil(hours / NULL_RUN_HOURS - 1e-9)))
    duration = 3600.0 * hours / n
    rng = _rng(seed, 'null', family, period)
    if family == 'kf-eval':
        return _kf_eval_records(duration, rate, n, rng, vessel)
    cases = [draw_null(rng, family, period) for _ in range(n)]
    t, rec = simulate_set(cases, duration, rate, rng)
    return t, rec['roll_true'], rec['pitch_true'], n * duration / 3600.0


def _kf_eval_records(duration, rate, n, rng, vessel):
    """Every kf-eval scenario on the package's own truth (rk4_truth), ``n`` runs shared out among them, with a
    pitch from a head sea met at twice the roll's frequency.
    """
    from scipy.interpolate import CubicSpline

    from ..analysis.scenarios import SCENARIOS
    from ..io.vessel_file import node_vessel
    from ..truth.rk4_truth import simulate as rk4
    vessel = vessel if vessel is not None else node_vessel()
    scenarios = list(SCENARIOS.values())
    per = duration * n / len(scenarios)            # the same hours in total, shared among the scenarios
    sim_rate = 2.0
    t = np.arange(int(math.floor(per * rate + 1e-9)) + 1) / rate
    rolls, pitches = [], []
    for sc in scenarios:
        tr = rk4(vessel, sc, per, sim_rate, 1, rng, 0.0, 0.0, substeps=5)
        roll = CubicSpline(tr.t, tr.roll[:, 0])(t)
        w_roll = sc.omega if sc.sea == 'regular' else tr.info['w_ref_rad_per_s']
        sea = pt.LongitudinalSea(hs_m=_uniform(rng, 2.0, 6.0), encounter_ratio=2.0,
                                 speed_m_per_s=_uniform(rng, 3.0, 8.0), gamma=_uniform(rng, 3.3, 7.0))
        pitch, _ = pt.pitch_only(sea, vessel.length, w_roll, t, 1, rng, noise_rad=0.0)
        rolls.append(roll[:, None])
        pitches.append(pitch)
    return t, np.concatenate(rolls, axis=1), np.concatenate(pitches, axis=1), per * len(scenarios) / 3600.0
