"""kf-eval scenarios beyond the filter's own world (issue 12; docs/kalman.md, "Scenarios").

Each scenario is a truth of :mod:`rollyaw_ros.truth.rk4_truth` (independent of the filter's model code); the
filters run through :class:`~rollyaw_ros.estimation.estimator.Estimator`, exactly as in the node (same event
times, same divergence policy), told the sea state the node would be told (:func:`told_sea`).
Baselines in the same run, on the same realizations:

* ``zero``: roll forecast 0 (its RMS is the roll's own RMS);
* ``persistence``: the *true* roll and heading at the forecast origin held (noise-free, most favourable);
* ``ar``: :class:`~rollyaw_ros.analysis.arpredict.OnlineAR`, AR(16) + intercept on the measured roll at 2 Hz,
  recursive least squares with a 120 s memory (model-free);
* ``blp``: the best linear predictor of the truth (:mod:`rollyaw_ros.analysis.blp`): the direct regression of the
  roll h s ahead on 25.6 s of the measured roll, fitted for each run on the *other* runs of the same scenario (and,
  with fewer than ``blp_runs`` of them, on further realizations of it simulated on another random stream), applied
  to the same noisy samples as the filters -- the forecast-skill limit of a linear filter on the roll (issue 26).
  Each filter row carries its ratio to it at 5 s and 10 s;
* ``blp+heading``: the same with the measured heading's last 16 s as regressors too
  (:func:`~rollyaw_ros.analysis.blp.heading_features`): the limit of a linear predictor from everything the IMU
  gives, lower than ``blp`` where the heading's wave part carries the waves; the ratios
  ``roll_fc5_over_blp_heading``, ``roll_fc10_over_blp_heading``.

Yaw is scored as the full heading (what ``rollyaw/state`` publishes), estimate and forecast.
"""
from __future__ import annotations

import math
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..app.measured_sea import ResponseTracker, run_model_free
from ..core.angles import wrap_angle
from ..core.errors import InputError, excerpt
from ..core.seastate import RegularWave, SpectralSea
from ..estimation.estimator import FILTER_KINDS, Estimator, config_for
from ..estimation.forecast_blend import ForecastBlend
from ..estimation.motion_filter import rao_frequency
from ..io.progress import progress_bar
from ..truth.rk4_truth import Scenario, TruthRun, simulate
from .arpredict import forecasts_at as ar_forecasts_at
from .blp import leave_one_out

if TYPE_CHECKING:
    from ..core.vessel import Vessel

BLEND_WINDOW_S = 600.0   # s: the node's forecast_blend_window default (app/parameters.py)
QZ = 0.10     # quadratic roll damping of the non-linear truths: 0.10 of critical at 10 deg (the issue-11 vessel)
SCENARIOS = {s.name: s for s in (
    Scenario('regular-0.5', omega=0.5, amplitude=0.5, tags=('regular',)),
    Scenario('regular-1.0', omega=1.0, amplitude=0.5, tags=('regular',)),
    Scenario('jonswap-0.5', sea='jonswap', omega=0.5, hs=2.0, quad_zeta=QZ, tags=('irregular',)),
    Scenario('jonswap-0.75', sea='jonswap', omega=0.75, hs=2.0, quad_zeta=QZ, tags=('irregular',)),
    Scenario('jonswap-1.0', sea='jonswap', omega=1.0, hs=2.0, quad_zeta=QZ, tags=('irregular',)),
    Scenario('mismatch-gm', sea='jonswap', omega=0.75, hs=2.0, quad_zeta=QZ, gm_factor=1.15, tags=('robust',)),
    Scenario('mismatch-b44', sea='jonswap', omega=0.75, hs=2.0, quad_zeta=QZ, b44_factor=3.0, tags=('robust',)),
    Scenario('mismatch-a44', sea='jonswap', omega=0.75, hs=2.0, quad_zeta=QZ, a44_factor=0.8, tags=('robust',)),
    Scenario('rest', sea='jonswap', omega=0.75, hs=2.0, quad_zeta=QZ, start='rest', tags=('robust',)),
    Scenario('rest-regular', omega=0.9, amplitude=0.5, quad_zeta=QZ, start='rest', tags=('robust',)),
    Scenario('freq-step', omega=0.6, amplitude=0.5, quad_zeta=QZ, step_time=300.0, step_omega=0.9,
             tags=('robust',)),
    Scenario('heel', sea='jonswap', omega=0.75, hs=2.0, quad_zeta=QZ, heel=0.1, tags=('robust',)),
    Scenario('turn', sea='jonswap', omega=0.75, hs=2.0, quad_zeta=QZ, turn=0.5, tags=('robust',)),
    Scenario('jonswap-0.75-told-regular', sea='jonswap', omega=0.75, hs=2.0, quad_zeta=QZ, tell='regular',
             tags=('informed',)),
    Scenario('autopilot', sea='jonswap', omega=0.75, hs=2.0, quad_zeta=QZ, heading_wander=math.radians(0.5),
             tags=('heading',)),
    Scenario('autopilot-regular', omega=0.5, amplitude=0.5, heading_wander=math.radians(0.5), tags=('heading',)),
)}
FORECAST_5S = 5.0
FORECAST_10S = 10.0
HORIZONS = (0.0, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0)   # s, the table's horizons
BLP_RUNS = 12        # at least this many training realizations for the best linear predictor


@dataclass
class ScenarioResult:
    """One scenario's evaluation.

    Attributes
    ----------
    name : str
        The scenario.
    horizons : numpy.ndarray
        Horizons, s.
    rows : list of dict
        Per predictor: metrics (units in the keys).
    curves : list of dict
        Per predictor and horizon: roll/yaw forecast RMS, rad.
    info : dict
        What the truth used.
    """

    name: str
    horizons: np.ndarray
    rows: list[dict] = field(default_factory=list)  # per predictor: metrics
    curves: list[dict] = field(default_factory=list)  # per predictor and horizon: roll/yaw forecast RMS
    info: dict = field(default_factory=dict)


def told_sea(sc: Scenario, t: float) -> RegularWave | SpectralSea:
    """The sea state a scenario's inputs tell the filter at ``t``.

    Parameters
    ----------
    sc : Scenario
        The scenario.
    t : float
        Time, s.

    Returns
    -------
    RegularWave or SpectralSea
        :meth:`~rollyaw_ros.truth.rk4_truth.Scenario.told` as a sea-state type.
    """
    kind, *numbers = sc.told(t)
    return RegularWave(*numbers) if kind == 'regular' else SpectralSea(*numbers)


def _rms(a):
    return float(np.sqrt(np.nanmean(np.square(a))))


def _rate_metrics(errors, hits):
    """RMS error (rad/s) and 2-sigma coverage of the roll and yaw rate estimates; empty without a truth's rates."""
    if not errors:
        return {}
    e, c = np.concatenate(errors), np.concatenate(hits)
    return {'roll_rate_est_rms_rad_per_s': _rms(e[:, 0]), 'yaw_rate_est_rms_rad_per_s': _rms(e[:, 1]),
            'roll_rate_est_cover': float(np.mean(c[:, 0])), 'yaw_rate_est_cover': float(np.mean(c[:, 1]))}


MODEL_FREE = 'measured'      # kf-eval's name of the spectral filter on the measured response, no vessel, no sea
HANDED = 'spectral-measured'  # the spectral filter on vessel and sea, then on the measured response (vessel kept)
BLENDED = 'spectral+blend'    # the spectral filter's roll forecast blended as the node publishes it (forecast_blend)
EVAL_FILTERS = FILTER_KINDS + (MODEL_FREE, HANDED, BLENDED)
SPECTRAL_KINDS = (MODEL_FREE, HANDED, BLENDED)   # kf-eval's own kinds, each the spectral filter (its configuration)


class _Collect:
    """Per-sample estimates and the forecasts at the origins of one run (NaN before the filter runs)."""

    def __init__(self, n, origins, horizons, blend=None):
        self.roll, self.roll_sd, self.yaw, self.yaw_sd = (np.full(n, np.nan) for _ in range(4))
        self.rates, self.rates_sd = np.full((n, 2), np.nan), np.full((n, 2), np.nan)   # roll, yaw rate, rad/s
        self.fr, self.frs, self.fy, self.fys = (np.full((len(origins), horizons.size), np.nan) for _ in range(4))
        self.origins, self.horizons, self.j = origins, horizons, 0
        self.first_forecast = -1
        self.blend = blend                # a ForecastBlend for the BLENDED kind: the roll forecast as published

    def __call__(self, k, est):
        origins = self.origins
        while self.j < len(origins) and origins[self.j] < k:
            self.j += 1
        if est is None:
            return
        st = est.state()
        cov = st.orientation_cov
        self.roll[k], self.yaw[k] = st.roll, st.yaw
        self.roll_sd[k], self.yaw_sd[k] = math.sqrt(max(cov[0][0], 0)), math.sqrt(max(cov[1][1], 0))
        rc = st.rate_cov
        self.rates[k] = st.roll_rate, st.yaw_rate
        self.rates_sd[k] = math.sqrt(max(rc[0][0], 0)), math.sqrt(max(rc[1][1], 0))
        if self.first_forecast < 0:
            self.first_forecast = k
        if self.j < len(origins) and origins[self.j] == k:
            fc = est.filter.forecast(self.horizons, full_heading=True)      # yaw: the full heading (not wrapped)
            j = self.j
            roll, roll_var = fc.roll_rad, fc.roll_var
            if self.blend is not None:        # the roll forecast as published (app.rollyaw_core.tick)
                roll, roll_var = self.blend.apply(float(est.t), self.horizons, roll, roll_var)
            self.fr[j], self.frs[j] = roll, np.sqrt(np.maximum(roll_var, 0))
            self.fy[j], self.fys[j] = fc.yaw_rad, np.sqrt(np.maximum(fc.yaw_var, 0))
            self.j += 1


def _run_filter(vessel, sc, kind, config, truth, run, origins, horizons, rate):
    n = truth.t.size
    blend = ForecastBlend(config.roll_sigma ** 2, memory_s=BLEND_WINDOW_S) if kind == BLENDED else None
    out = _Collect(n, origins, horizons, blend)
    gated = 0
    if kind == MODEL_FREE:               # no vessel, no sea state: the measured response from the first sample
        est, _ = run_model_free(truth.t[1:], truth.roll_meas[1:, run], truth.yaw_meas[1:, run], config,
                                on_sample=lambda k, e: out(k + 1, e))
        if est is None:
            est = _Idle()
        gated = est.filter.rejected if est.filter is not None else 0
    else:
        sea = told_sea(sc, 0.0)
        est = Estimator(vessel, sea, 'C', None, config, 0.0, kind='spectral' if kind in SPECTRAL_KINDS else kind)
        tracker = ResponseTracker() if kind == HANDED else None
        if blend is not None:                     # as the core tells it each sea the filter is told
            blend.on_sea(rao_frequency(sea, vessel))
        stepped = False
        for k in range(1, n):
            t = truth.t[k]
            if sc.step_time is not None and not stepped and t >= sc.step_time:
                est.advance(t)
                sea = told_sea(sc, t)
                est.set_sea(sea)
                if blend is not None:
                    blend.on_sea(rao_frequency(sea, vessel))
                stepped = True
            if not est.measure(t, truth.roll_meas[k, run], truth.yaw_meas[k, run]):
                gated += 1
            elif blend is not None:               # as the node's core: the blend learns from samples not gated
                blend.add(t, truth.roll_meas[k, run])
            if blend is not None and blend.due(t):
                blend.keep(t, *est.forecast_at(blend.grid)[:2])
            if tracker is not None:
                tracker.add(t, truth.roll_meas[k, run], truth.yaw_meas[k, run])
                if tracker.due(t):
                    mr, _ = tracker.identify(t)
                    if mr is not None:
                        est.set_sea(mr)
            out(k, est)
    return dict(roll=out.roll, roll_sd=out.roll_sd, yaw=out.yaw, yaw_sd=out.yaw_sd, rates=out.rates,
                rates_sd=out.rates_sd, fr=out.fr, frs=out.frs,
                fy=out.fy, fys=out.fys, gated=gated, updates=n - 1, inflations=est.inflations,
                lockouts=est.lockouts, resets=est.resets, first_forecast_s=(
                    float(truth.t[out.first_forecast] - truth.t[1]) if out.first_forecast >= 0 else math.nan))


class _Idle:
    """A model-free run that never identified a measured response (no filter, no forecast)."""

    filter = None
    inflations = lockouts = resets = 0


def _imu_noise(configs):
    """(roll_sigma, yaw_sigma) rad of the truth's IMU: the filters' measurement noise, which must agree."""
    noise = {(c.roll_sigma, c.yaw_sigma) for c in configs.values()} or {(config_for('spectral').roll_sigma,
                                                                         config_for('spectral').yaw_sigma)}
    if len(noise) > 1:
        raise InputError('the filters compared on one truth need the same roll_sigma and yaw_sigma (its IMU noise)')
    return noise.pop()


def evaluate_scenario(vessel: Vessel, sc: Scenario, configs: dict | None = None, runs: int = 20,
                      duration: float = 600.0, rate: float = 10.0, seed: int = 0, burn_in: float = 60.0,
                      horizons: Sequence[float] = HORIZONS, forecast_every: float = 1.0,
                      filters: Sequence[str] = ('spectral',), progress: Callable[[int], object] | None = None,
                      blp_runs: int = BLP_RUNS, imu_every: int = 1) -> ScenarioResult:
    """One scenario: truth, each filter, the baselines; see the module docstring.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    sc : Scenario
        The scenario.
    configs : dict or None
        {filter kind: its configuration} (a kind left out runs on its defaults); the truth's IMU noise is their
        roll_sigma and yaw_sigma.
    runs : int
        Realizations.
    duration : float
        Record length, s.
    rate : float
        The truth's sample rate, Hz.
    seed : int
        Seed.
    burn_in : float
        Time before scoring, s.
    horizons : sequence of float
        Horizons, s.
    forecast_every : float
        Time between forecast origins, s.
    filters : sequence of str
        Filter kinds.
    progress : callable or None
        Called with 1 per filter run.
    blp_runs : int
        At least this many training realizations for the best linear predictor.
    imu_every : int
        The IMU reports every ``imu_every``-th truth sample (a 1 Hz IMU on the same 10 Hz truth).

    Returns
    -------
    ScenarioResult
        Rows and curves.

    Raises
    ------
    InputError
        When the filters compared do not share roll_sigma and yaw_sigma.
    """
    configs = {kind: (configs or {}).get(kind) or config_for('spectral' if kind in SPECTRAL_KINDS else kind)
               for kind in filters}
    roll_sigma, yaw_sigma = _imu_noise(configs)
    h = np.asarray(horizons, dtype=float)
    rng = np.random.default_rng([int(seed), zlib.crc32(sc.name.encode())])
    truth = simulate_scenario(vessel, sc, duration, rate, runs, rng, roll_sigma, yaw_sigma, imu_every)
    rate = rate / imu_every
    hidx = np.round(h * rate).astype(int)
    steps = truth.t.size - 1
    first = int(math.ceil(burn_in * rate))
    every = int(round(forecast_every * rate))
    origins = np.arange(first, steps - hidx.max() + 1, every)
    target = origins[:, None] + hidx[None, :]
    true_roll, true_yaw = truth.roll[target], truth.yaw[target]          # (J, H, N)
    res = ScenarioResult(name=sc.name, horizons=h, info=dict(truth.info))
    i5 = int(np.argmin(np.abs(h - FORECAST_5S)))
    i10 = int(np.argmin(np.abs(h - FORECAST_10S)))
    roll_rms = _rms(truth.roll[first:])

    def add(name, er, ey, extra):
        rr = np.sqrt(np.nanmean(np.square(er), axis=(0, 2)))
        ry = np.sqrt(np.nanmean(np.square(ey), axis=(0, 2))) if ey is not None else np.full(h.size, np.nan)
        for i, hh in enumerate(h):
            res.curves.append({'scenario': sc.name, 'model': name, 'horizon_s': float(hh),
                               'roll_rms_rad': float(rr[i]), 'yaw_rms_rad': float(ry[i])})
        row = {'scenario': sc.name, 'model': name, 'roll_fc5_rms_rad': float(rr[i5]),
               'roll_fc10_rms_rad': float(rr[i10]), 'yaw_fc5_rms_rad': float(ry[i5]), 'roll_true_rms_rad': roll_rms}
        row.update(extra)
        res.rows.append(row)

    for kind in filters:
        er, ey = np.empty_like(true_roll), np.empty_like(true_roll)
        est_r, est_y, cov_r, cov_y, cov_f5, cov_y5 = [], [], [], [], [], []
        rate_err, rate_cov = [], []                 # (samples, 2) roll and yaw rate errors and their 2-sigma hits
        tot = {'gated': 0, 'updates': 0, 'inflations': 0, 'lockouts': 0, 'resets': 0}
        first_fc = []
        for r in range(runs):
            out = _run_filter(vessel, sc, kind, configs[kind], truth, r, origins, h, rate)
            er[:, :, r] = out['fr'] - true_roll[:, :, r]
            ey[:, :, r] = wrap_angle(out['fy'] - true_yaw[:, :, r])
            e_r = out['roll'][first:] - truth.roll[first:, r]
            e_y = wrap_angle(out['yaw'][first:] - truth.yaw[first:, r])
            est_r.append(e_r)
            est_y.append(e_y)
            cov_r.append(np.abs(e_r) <= 2 * out['roll_sd'][first:])
            cov_y.append(np.abs(e_y) <= 2 * out['yaw_sd'][first:])
            cov_f5.append(np.abs(er[:, i5, r]) <= 2 * out['frs'][:, i5])
            cov_y5.append(np.abs(ey[:, i5, r]) <= 2 * out['fys'][:, i5])
            if truth.roll_rate is not None:
                e_rate = out['rates'][first:] - np.stack([truth.roll_rate[first:, r], truth.yaw_rate[first:, r]], 1)
                rate_err.append(e_rate)
                rate_cov.append(np.abs(e_rate) <= 2 * out['rates_sd'][first:])
            for key in tot:
                tot[key] += out[key]
            first_fc.append(out['first_forecast_s'])
            if progress is not None:
                progress(1)
        add(kind, er, ey, {
            'roll_est_rms_rad': _rms(est_r), 'yaw_est_rms_rad': _rms(est_y),
            'roll_est_cover': float(np.mean(cov_r)), 'yaw_est_cover': float(np.mean(cov_y)),
            **_rate_metrics(rate_err, rate_cov),
            'roll_fc5_cover': float(np.mean(cov_f5)), 'yaw_fc5_cover': float(np.mean(cov_y5)),
            'gated_fraction': tot['gated'] / max(tot['updates'], 1), **tot,
            'first_forecast_s': float(np.max(first_fc)) if first_fc else math.nan})
    add('zero', -true_roll, None, {})
    add('persistence', truth.roll[origins][:, None, :] - true_roll,
        wrap_angle(truth.yaw[origins][:, None, :] - true_yaw), {})
    # the AR baseline on the measured roll, decimated to 2 Hz
    add('ar', ar_forecasts_at(truth.roll_meas, rate, origins, h) - true_roll, None, {})
    if blp_runs:
        more = blp_runs - (runs - 1)
        extra = None if more <= 0 else simulate_scenario(
            vessel, sc, duration, rate * imu_every, more,
            np.random.default_rng([int(seed), zlib.crc32(sc.name.encode()), 1]), roll_sigma, yaw_sigma,
            imu_every)
        roll_extra = None if extra is None else extra.roll_meas
        add('blp', leave_one_out(truth.roll_meas, rate, h, origins, roll_extra, first=first) - true_roll, None, {})
        # the same from the IMU's roll and heading: the limit of everything the IMU gives (a lower bar)
        add('blp+heading', leave_one_out(truth.roll_meas, rate, h, origins, roll_extra, first=first,
                                         heading=truth.yaw_meas,
                                         extra_heading=None if extra is None else extra.yaw_meas) - true_roll,
            None, {})
        lim, both = res.rows[-2], res.rows[-1]
        for row in res.rows:
            if row['model'] in filters:
                row['roll_fc5_over_blp'] = row['roll_fc5_rms_rad'] / lim['roll_fc5_rms_rad']
                row['roll_fc10_over_blp'] = row['roll_fc10_rms_rad'] / lim['roll_fc10_rms_rad']
                row['roll_fc5_over_blp_heading'] = row['roll_fc5_rms_rad'] / both['roll_fc5_rms_rad']
                row['roll_fc10_over_blp_heading'] = row['roll_fc10_rms_rad'] / both['roll_fc10_rms_rad']
    return res


def simulate_scenario(vessel: Vessel, sc: Scenario, duration: float, rate: float, runs: int,
                      rng: np.random.Generator, roll_sigma: float, yaw_sigma: float, every: int) -> TruthRun:
    """The truth of ``sc`` at ``rate``, kept every ``every``-th sample.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    sc : Scenario
        The scenario.
    duration : float
        Record length, s.
    rate : float
        Integration sample rate, Hz.
    runs : int
        Realizations.
    rng : numpy.random.Generator
        The random source.
    roll_sigma, yaw_sigma : float
        IMU noise standard deviations, rad.
    every : int
        Decimation.

    Returns
    -------
    TruthRun
        Truth and measurements, rad.
    """
    truth = simulate(vessel, sc, duration, rate, runs, rng, roll_sigma, yaw_sigma)
    if every == 1:
        return truth
    return TruthRun(t=truth.t[::every], roll=truth.roll[::every], yaw=truth.yaw[::every],
                    roll_meas=truth.roll_meas[::every], yaw_meas=truth.yaw_meas[::every], info=truth.info,
                    roll_rate=truth.roll_rate[::every], yaw_rate=truth.yaw_rate[::every])


SCENARIO_CLASSES = {'regular': 'regular seas (linear truth)', 'irregular': 'JONSWAP Hs 2 m, quadratic damping',
                    'robust': 'mismatch, start from rest, frequency step, heel, course change',
                    'informed': 'an irregular sea told to the filter as a regular wave (peak, Hs/2): the node today',
                    'heading': "an autopilot's heading wander of 0.5 deg (periods 40-110 s) in an irregular and a "
                               'regular sea'}


def select(names: str) -> list[Scenario]:
    """Scenario objects for a comma list of names, class names (regular, irregular, robust) or 'all'.

    Parameters
    ----------
    names : str
        The list.

    Returns
    -------
    list of Scenario
        Each once, in order.

    Raises
    ------
    InputError
        For an unknown name.
    """
    out = []
    for name in [n.strip() for n in names.split(',') if n.strip()]:
        if name == 'all':
            out += list(SCENARIOS.values())
        elif name in SCENARIO_CLASSES:
            out += [s for s in SCENARIOS.values() if name in s.tags]
        elif name in SCENARIOS:
            out.append(SCENARIOS[name])
        else:
            raise InputError(f"unknown scenario {excerpt(name)}: expected all, {', '.join(SCENARIO_CLASSES)} or one "
                             f"of {', '.join(SCENARIOS)}")
    seen, uniq = set(), []
    for s in out:
        if s.name not in seen:
            seen.add(s.name)
            uniq.append(s)
    return uniq


def evaluate_scenarios(vessel: Vessel, scenarios: Sequence[Scenario], configs: dict | None = None, runs: int = 20,
                       duration: float = 600.0, seed: int = 0, filters: Sequence[str] = ('spectral',),
                       horizons: Sequence[float] = HORIZONS,
                       show_progress: bool | None = None, burn_in: float = 60.0) -> dict:
    """Every scenario in turn, with a progress bar over filter runs on stderr; a JSON-ready dict.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    scenarios : sequence of Scenario
        The scenarios.
    configs : dict or None
        {filter kind: configuration}.
    runs : int
        Realizations per scenario.
    duration : float
        Record length, s.
    seed : int
        Seed.
    filters : sequence of str
        Filter kinds.
    horizons : sequence of float
        Horizons, s.
    show_progress : bool or None
        The bar: True, False or None, only when stderr is a terminal (:func:`rollyaw_ros.io.progress.progress_bar`).
    burn_in : float
        Time before scoring (estimates and forecast origins), s.

    Returns
    -------
    dict
        {'scenarios': rows, 'forecast': curves, 'meta': ...}, units in the keys.
    """
    rows, curves, info = [], [], {}
    with progress_bar('kf-eval scenarios', len(scenarios) * runs * len(filters), show_progress, unit='runs') as bar:
        for sc in scenarios:
            bar.describe(sc.name)
            res = evaluate_scenario(vessel, sc, configs, runs=runs, duration=duration, seed=seed, filters=filters,
                                    horizons=horizons, progress=bar.advance, burn_in=burn_in)
            rows += res.rows
            curves += res.curves
            info[sc.name] = dict(res.info, tags=list(sc.tags))
    return {'scenarios': rows, 'forecast': curves, 'meta': {'vessel': vessel.name, 'runs': runs,
                                                             'duration_s': duration, 'seed': seed,
                                                             'burn_in_s': burn_in,
                                                             'filters': list(filters), 'truth': info}}
