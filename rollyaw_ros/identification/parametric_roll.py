"""Online parametric-roll detection from roll and pitch (issue 25, item 2; docs/parametric_roll.md).

Parametric roll grows when the restoring varies at about twice the roll frequency (waves from ahead or
astern met at the encounter frequency w_e ~ 2 w_roll): the roll then oscillates at exactly w_e / 2, roll^2
is phase-locked to the pitch (which the same waves drive), and the roll amplitude grows. Following Galeazzi,
Blanke & Poulsen (IEEE TCST 21(2), 2013: the 2:1 frequency condition, the phase correlation of roll^2 with
pitch, a change detector on the indicator), the detector measures, online:

* the dominant roll and pitch frequencies (two banks of ``bank_size`` complex resonators, log-spaced,
  constant Q = 1 / (2 ``bank_q``); the peak of their smoothed power, placed by a parabola in log frequency,
  re-read every 0.5 s) and their ratio ``frequency_ratio`` (2 at parametric resonance);
* the analytic roll R(t) near w_p / 2 and pitch P(t) near w_p: first-order complex band-pass filters with a
  zero at the mirror frequency, H(s) = beta (s + i w_c) / ((s + beta - i w_c) 2 i w_c), gain 1 at w_c and
  none at -w_c, the same absolute bandwidth beta = ``relative_bandwidth`` w_p / 2 for both (the same group
  delay, 1 / beta);
* the phase lock of roll^2 with pitch, ``phase_lock`` = |<R^2 conj(P)>| / <|R^2 conj(P)|>, exponential means
  over ``lock_periods`` roll periods (1: locked, near 0: unrelated phases);
* the roll amplitude |R| against a robust reference level (an exponential mean of |R|^2 over
  ``reference_periods`` roll periods in which a sample counts at most 2.25 times the reference, so that a
  growing roll does not drag its own reference up), ``amplitude_ratio`` = |R| / sqrt(reference), and the
  growth rate of ln |R| (the difference of exponential means over 0.25 and 1 roll period, 1/s);
* the indicator, per block: ``score = lock_weight * ratio_weight * ln(amplitude_ratio)``, ``lock_weight`` the
  phase lock above ``lock_floor`` rescaled to [0, 1], ``ratio_weight`` 1 for |ratio - 2| <= ``ratio_tolerance``
  falling linearly to 0 at twice that;
* two change detectors on it: a CUSUM (Page), S <- max(0, S + (score - ``allowance``) dt / T_roll), which
  integrates moderate evidence, and a Shewhart chart on the score itself, which answers a fast onset without
  the CUSUM's integration time; the alarm is raised when S reaches ``threshold`` or the score reaches
  ``score_threshold``, and held while S > 0 (at least ``hold_periods`` roll periods). ``indicator`` =
  max(S / threshold, (score - allowance) / (score_threshold - allowance)) (the alarm at 1; the score's part is
  its excess over the allowance, where the CUSUM begins to count, so that WARN at half of it stays rare in
  seas without parametric excitation: 0.11-0.14 an hour on the calibration seas, against 0.6-1.3 at half the
  score's threshold itself).

The thresholds are the false-alarm design (docs/parametric_roll.md), each for twice the design's mean time
between false alarms so that the two together meet it: the CUSUM's excursions (from 0 back to 0) on
calibration records of seas without parametric excitation have maxima whose tail is exponential (the
Cramer-Lundberg / Siegmund form of a CUSUM's excursions), and so, above a high quantile, have the maxima of
the score's exceedances; with r excursions per hour and the tail P(M > h) = p_u exp(-(h - u) / s) above the
quantile u of the fit, the false-alarm rate is r P(M > h), and the threshold gives the design mean time
between false alarms (:func:`design_threshold`). The defaults come from ``scripts/parametric_calibrate.py``
(100 h for the two together, on other seeds, roll periods and seas than ``rollyaw parametric-eval`` uses).

Work per sample: samples are averaged into blocks of at least ``step_s`` (0.25 s; a 1 Hz IMU's samples are
processed one by one), and a block costs a fixed amount of vectorized work (two banks, two complex filters,
a handful of exponential means), so a 100 Hz IMU costs little more than a 4 Hz one. Irregular timing is
exact: every filter is the exact discretization of its continuous-time form over the actual step, with the
input linear between samples. A gap longer than ``max_gap_s`` restarts the detector (its warm-up of
``warmup_periods`` roll periods shows in the state).

The detector runs one ship (scalar inputs; :meth:`ParametricRollDetector.state`) or ``batch`` independent
records sampled at the same times (arrays of shape (batch,); :meth:`ParametricRollDetector.snapshot`), which
is how the evaluation runs many realizations at once. SI inside: s, rad, rad/s.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields, replace

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError

LEVELS = ('OK', 'WARN', 'ERROR')
# The false-alarm design per IMU rate (scripts/parametric_calibrate.py: 100 h for the two alarms together, each
# 200 h): (rate Hz, CUSUM threshold, score threshold); log-linear in the rate between two, the nearest outside.
# The score's designs rest on 55-80-point tails; the CUSUM's 1 Hz one (0.29) on 6 points, and with it the
# evaluation's 40 h at 1 Hz held a false alarm: its largest design, 0.48, is kept at every rate.
RATE_DESIGNS = ((1.0, 0.48, 1.24), (10.0, 0.48, 1.14))
GROWTH_FAST_PERIODS = 0.25       # the growth rate: exponential means of ln|R| over 0.25 and 1 roll periods
GROWTH_SLOW_PERIODS = 1.0
MEAN_PERIODS = 5.0               # roll and pitch means (heel, trim) over 5 roll periods
WINSOR = 1.5 ** 2                # a sample counts at most 2.25 x the reference in the reference level
TINY = 1e-30


@dataclass(frozen=True)
class ParametricRollOptions:
    """The detector's settings (SI; periods in roll periods of the current estimate).

    ``threshold`` is the CUSUM alarm threshold (dimensionless: roll periods x log amplitude excess) and
    ``score_threshold`` the Shewhart chart's on the score (log amplitude ratio x weights), used when ``by_rate``
    is False; with ``by_rate`` (the default) the thresholds are the calibrated false-alarm design at the IMU rate
    the detector measures (:data:`RATE_DESIGNS`; until 10 samples have come, the larger of each, which are
    these two defaults); ``warn_fraction`` of the indicator is the WARN level. ``min_roll_period_s`` and
    ``max_roll_period_s`` bound the roll periods the detector looks for (pitch periods from half the minimum to
    half the maximum are searched as well: the banks cover [min/2, max]).

    Attributes
    ----------
    threshold : float
        CUSUM alarm threshold, dimensionless (roll periods x log amplitude excess).
    score_threshold : float
        Shewhart alarm threshold on the score, dimensionless (log amplitude ratio x weights).
    by_rate : bool
        Use the false-alarm design at the measured IMU rate (:data:`RATE_DESIGNS`) instead of the two above.
    allowance : float
        CUSUM allowance subtracted from the score, dimensionless.
    warn_fraction : float
        Fraction of the threshold that is the WARN level, in [0, 1].
    min_roll_period_s, max_roll_period_s : float
        Bounds of the roll periods looked for, s.
    bank_size : int
        Resonators in each of the two banks.
    bank_q : float
        Resonator bandwidth over frequency (Q = 1 / (2 bank_q)), dimensionless.
    relative_bandwidth : float
        Bandwidth of the analytic roll and pitch filters over w_p / 2, dimensionless.
    lock_periods : float
        Averaging time of the phase lock, roll periods.
    lock_floor : float
        Phase lock below which the score is 0, dimensionless.
    ratio_tolerance : float
        |frequency ratio - 2| with full weight (none at twice it), dimensionless.
    reference_periods : float
        Averaging time of the roll reference level, roll periods.
    warmup_periods : float
        Warm-up before the detector reports, roll periods.
    hold_periods : float
        Shortest alarm hold, roll periods.
    step_s : float
        Shortest block of averaged samples, s.
    max_gap_s : float
        A gap longer than this restarts the detector, s.
    initial_roll_period_s : float
        The roll period assumed before one is measured, s.
    """

    threshold: float = 0.48
    score_threshold: float = 1.24
    by_rate: bool = True
    allowance: float = 0.55
    warn_fraction: float = 0.5
    min_roll_period_s: float = 4.0
    max_roll_period_s: float = 40.0
    bank_size: int = 28
    bank_q: float = 0.2
    relative_bandwidth: float = 0.5
    lock_periods: float = 1.0
    lock_floor: float = 0.7
    ratio_tolerance: float = 0.25
    reference_periods: float = 30.0
    warmup_periods: float = 10.0
    hold_periods: float = 3.0
    step_s: float = 0.25
    max_gap_s: float = 5.0
    initial_roll_period_s: float = 15.0

    def validated(self) -> ParametricRollOptions:
        """These options, checked: every number finite and in its range (InputError naming the first bad).

        Returns
        -------
        ParametricRollOptions
            A copy with ``bank_size`` an int.

        Raises
        ------
        InputError
            When an option is not a finite number in its range, min_roll_period_s >= max_roll_period_s or
            score_threshold <= allowance.
        """
        limits = {'threshold': (1e-6, 1e6), 'score_threshold': (1e-6, 1e6), 'allowance': (0.0, 10.0),
                  'warn_fraction': (0.0, 1.0),
                  'min_roll_period_s': (0.5, 1000.0), 'max_roll_period_s': (0.5, 1000.0), 'bank_size': (8, 200),
                  'bank_q': (0.01, 1.0),
                  'relative_bandwidth': (0.05, 2.0), 'lock_periods': (0.25, 100.0), 'lock_floor': (0.0, 0.99),
                  'ratio_tolerance': (0.01, 1.0), 'reference_periods': (1.0, 1000.0),
                  'warmup_periods': (0.0, 1000.0), 'hold_periods': (0.0, 1000.0), 'step_s': (0.0, 10.0),
                  'max_gap_s': (0.01, 3600.0), 'initial_roll_period_s': (0.5, 1000.0)}
        if not isinstance(self.by_rate, bool):
            raise InputError(f'parametric roll option by_rate must be true or false, got {self.by_rate!r}')
        for f in fields(self):
            if f.name == 'by_rate':
                continue
            value = getattr(self, f.name)
            lo, hi = limits[f.name]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                    or not lo <= value <= hi:
                raise InputError(f'parametric roll option {f.name} must be a finite number in [{lo:g}, {hi:g}], '
                                 f'got {value!r}')
        if not self.min_roll_period_s < self.max_roll_period_s:
            raise InputError('parametric roll option min_roll_period_s must be below max_roll_period_s')
        if not self.score_threshold > self.allowance:
            raise InputError('parametric roll option score_threshold must be above allowance')
        return replace(self, bank_size=int(self.bank_size))


@dataclass(frozen=True)
class ParametricRollState:
    """What the detector says at one time (SI).

    ``level`` 'OK', 'WARN' (evidence building: the indicator above ``warn_fraction``) or 'ERROR' (the
    alarm); ``indicator`` the larger of the CUSUM statistic over its threshold and the score's excess over the
    allowance over its threshold's (the alarm at 1); the evidence: ``frequency_ratio``
    (pitch over roll dominant frequency; 2 at parametric resonance), ``phase_lock`` (0..1), ``amplitude_ratio`` (roll
    amplitude over its reference level), ``growth_rate_per_s`` (of the roll amplitude, 1/s), ``roll_period_s`` (the roll
    period the detector uses: twice the pitch period when the ratio holds, else the roll's own); ``reason`` one line.

    Attributes
    ----------
    t : float
        Time, s.
    level : str
        'OK', 'WARN' or 'ERROR'.
    alarm : bool
        True while the alarm holds.
    indicator : float
        max(CUSUM / threshold, (score - allowance) / (score_threshold - allowance)) (the alarm at 1),
        dimensionless.
    score : float
        The score the two alarms watch (ln amplitude ratio x lock and ratio weights), dimensionless.
    frequency_ratio : float
        Pitch over roll dominant frequency, dimensionless (2 at parametric resonance).
    phase_lock : float
        Phase lock of roll^2 with pitch, 0..1.
    amplitude_ratio : float
        Roll amplitude over its reference level, dimensionless.
    growth_rate_per_s : float
        Growth rate of the roll amplitude, 1/s.
    roll_period_s : float
        The roll period the detector uses, s.
    roll_amplitude_rad, pitch_amplitude_rad : float
        Roll and pitch amplitudes (twice the analytic signals' moduli), rad.
    reason : str
        One line with the evidence.
    """

    t: float
    level: str
    alarm: bool
    indicator: float
    score: float
    frequency_ratio: float
    phase_lock: float
    amplitude_ratio: float
    growth_rate_per_s: float
    roll_period_s: float
    roll_amplitude_rad: float
    pitch_amplitude_rad: float
    reason: str

    def as_dict(self) -> dict[str, float | str | bool]:
        """{field: value} of every field (units in the names, as the attributes)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _foh(p, dt):
    """(E, c0, c1) of z' = p z + p_in x over a step dt with x linear between samples: z1 = E z0 + c0 x0 + c1 x1
    (without the input gain).
    """
    e = np.exp(p * dt)
    a0 = (e - 1.0) / p
    a1 = (e - 1.0 - p * dt) / (p * p * dt)
    return e, a0 - a1, a1


def _decay(dt, tau):
    return np.exp(-dt / tau)


class ParametricRollDetector:
    """The online parametric-roll detector (see the module docstring).

    ``add(t, roll, pitch)`` per IMU sample (s, rad, rad; non-finite values and times that do not increase are skipped
    and counted in ``skipped``); ``state(t)`` (scalar mode) or ``snapshot()`` (batch mode) reads it.

    Parameters
    ----------
    options : ParametricRollOptions or None
        The settings; None: the defaults.
    batch : int or None
        Independent records run at once (batch mode); None: one ship (scalar mode).
    """

    def __init__(self, options: ParametricRollOptions | None = None, batch: int | None = None) -> None:
        self.options = (options if options is not None else ParametricRollOptions()).validated()
        self.batch = batch
        self.shape = (1,) if batch is None else (int(batch),)
        o = self.options
        w_lo = 2.0 * math.pi / o.max_roll_period_s
        w_hi = 2.0 * math.pi / (0.5 * o.min_roll_period_s)
        self.bank_omega = np.geomspace(w_lo, w_hi, o.bank_size)
        self.bank_beta = o.bank_q * self.bank_omega
        self._bank_pole = -self.bank_beta + 1j * self.bank_omega
        self._w_lo, self._w_hi = w_lo, w_hi
        self._log_step = math.log(self.bank_omega[1] / self.bank_omega[0])
        self._scales = np.array([o.lock_periods, GROWTH_FAST_PERIODS, GROWTH_SLOW_PERIODS,
                                 o.reference_periods])[:, None]
        self.skipped = 0
        self.restarts = 0
        self.blocks = 0                # blocks processed (the work done: at most one per step_s)
        self.excursions = None         # a list to collect CUSUM excursion maxima into (track_excursions())
        self._reset()

    @property
    def alarm(self) -> bool | np.ndarray:
        """True while the alarm holds (scalar mode: a bool; batch mode: a (batch,) bool array)."""
        return bool(self._alarm[0]) if self.batch is None else self._alarm.copy()

    @property
    def indicator(self) -> float | np.ndarray:
        """max(CUSUM / threshold, (score - allowance) / (score_threshold - allowance)) (the alarm at 1).

        A float, or (batch,) in batch mode.
        """
        out = self._indicator()
        return float(out[0]) if self.batch is None else out

    def _indicator(self):
        cusum_th, score_th = self.thresholds
        allowance = self.options.allowance
        return np.maximum(self._cusum / cusum_th, (self._score - allowance) / (score_th - allowance))

    @property
    def rate_hz(self) -> float:
        """The IMU rate measured since the last (re)start, Hz (NaN before 10 samples)."""
        n, span = self._samples, (self._t_last - self._t_first) if self._samples else 0.0
        return (n - 1) / span if n >= 10 and span > 0 else math.nan

    @property
    def thresholds(self) -> tuple[float, float]:
        """(CUSUM, score) thresholds in use: the options' or, with ``by_rate``, the design at :attr:`rate_hz`."""
        o = self.options
        if not o.by_rate:
            return o.threshold, o.score_threshold
        rate = self.rate_hz
        key = round(math.log(rate), 3) if rate == rate else None      # the design moves with the rate's log
        if self._design is None or self._design[0] != key:
            self._design = (key, design_at(rate))
        return self._design[1]

    def track_excursions(self) -> ParametricRollDetector:
        """Collect the maxima of the CUSUM's excursions from now on (``excursions``; the calibration's data)."""
        self.excursions = []
        return self

    def open_excursions(self) -> list[float]:
        """Maxima of the excursions still open (the CUSUM above 0 at the end of a record)."""
        return self._excursion[self._excursion > 0].tolist()

    # -- state ------------------------------------------------------------------------------------------------
    def _reset(self):
        n = self.shape[0]
        k = self.options.bank_size
        self._samples, self._t_first, self._t_last = 0, math.nan, math.nan   # accepted samples: the IMU rate
        self._design = None            # (rate key, thresholds) of the design in use
        self._t = None                 # (mean) time of the last processed block
        self._block = None             # [count, sum t, sum roll, sum pitch, last t]
        self._age = 0.0
        self._x = np.zeros((2, n))     # last processed (roll, pitch) about their means
        self._mean = np.zeros((2, n))
        self._bank = np.zeros((2, n, k), complex)
        self._power = np.zeros((2, n, k))
        self._omega = np.full((2, n), 2.0 * math.pi / self.options.initial_roll_period_s)
        self._omega[1] *= 2.0
        self._filt = np.zeros((2, n), complex)      # the analytic roll R and pitch P
        self._cross = np.zeros(n, complex)
        self._cross_norm = np.zeros(n)
        self._ln_fast = np.zeros(n)
        self._ln_slow = np.zeros(n)
        self._ref = np.zeros(n)
        self._cusum = np.zeros(n)
        self._alarm = np.zeros(n, bool)
        self._alarm_since = np.full(n, -np.inf)
        self._score = np.zeros(n)
        self._cache_dt = None
        self._excursion = np.zeros(n)
        self._last = None              # time of the last sample of the last block
        self._next_peak = -math.inf
        self._period = self._periods()

    def _periods(self):
        """Roll period (s) the detector's time scales use: 2 pi / (w_p / 2) when the ratio holds, else the
        roll's own dominant period; clipped to the options' range.
        """
        o = self.options
        wr, wp = self._omega[0], self._omega[1]
        w = np.where(np.abs(wp - 2.0 * wr) <= 2.0 * o.ratio_tolerance * wr, 0.5 * wp, wr)
        return np.minimum(np.maximum(2.0 * math.pi / w, o.min_roll_period_s), o.max_roll_period_s)

    # -- input ------------------------------------------------------------------------------------------------
    def add(self, t: float, roll: float | ArrayLike, pitch: float | ArrayLike | None) -> None:
        """One IMU sample: time ``t`` (s), ``roll`` and ``pitch`` (rad).

        Arrays of shape (batch,) in batch mode; in scalar mode a pitch of None is a missing pitch. Non-finite
        values and times that do not increase are skipped and counted in ``skipped``.

        Parameters
        ----------
        t : float
            Sample time, s.
        roll : float or array_like
            Roll, rad (shape (batch,) in batch mode).
        pitch : float, array_like or None
            Pitch, rad (shape (batch,) in batch mode); None: missing (scalar mode).
        """
        try:
            t = float(t)
            if self.batch is None:
                roll = float(roll)
                pitch = math.nan if pitch is None else float(pitch)
                good = math.isfinite(t) and math.isfinite(roll) and math.isfinite(pitch)
            else:
                roll = np.asarray(roll, dtype=float).reshape(self.shape)
                pitch = np.asarray(pitch, dtype=float).reshape(self.shape)
                good = math.isfinite(t) and bool(np.isfinite(roll).all() and np.isfinite(pitch).all())
        except (TypeError, ValueError):           # not a number (or not batch numbers): skipped like a NaN
            self.skipped += 1
            return
        b = self._block
        last = b[4] if b is not None else self._last
        if not good or (last is not None and not t > last):
            self.skipped += 1
            return
        if last is not None and t - last > self.options.max_gap_s:
            self.restarts += 1
            self._reset()
            b = None
        if not self._samples:
            self._t_first = t
        self._samples += 1
        self._t_last = t
        if b is None:
            self._block = b = [1, t, roll, pitch, t]
        else:
            b[0] += 1
            b[1] += t
            b[2] = b[2] + roll
            b[3] = b[3] + pitch
            b[4] = t
        if self._last is None or t - self._last >= self.options.step_s - 1e-9:
            n = b[0]
            self._last = t
            self._block = None
            self._process(b[1] / n, np.atleast_1d(b[2] / n), np.atleast_1d(b[3] / n))

    # -- one block --------------------------------------------------------------------------------------------
    def _process(self, t, roll, pitch):
        o = self.options
        self.blocks += 1
        if self._t is None:
            self._t = t
            self._mean[0], self._mean[1] = roll, pitch
            self._x[:] = 0.0
            return
        dt = t - self._t
        self._t = t
        self._age += dt
        age = self._age
        period = self._period
        a = np.minimum(np.exp(-dt / (MEAN_PERIODS * period)), 1.0 - dt / age)
        self._mean = a * self._mean + (1.0 - a) * np.stack([roll, pitch])
        x1 = np.stack([roll, pitch]) - self._mean
        x0 = self._x
        self._x = x1
        # frequency banks (the dominant frequencies are re-read every second)
        if self._cache_dt is None or abs(dt - self._cache_dt) > 1e-9 * dt:
            e, c0, c1 = _foh(self._bank_pole, dt)
            self._cache = (e, self.bank_beta * c0, self.bank_beta * c1, np.exp(-dt * self.bank_beta))
            self._cache_dt = dt
        e, c0, c1, pw = self._cache
        bank = e * self._bank + c0 * x0[..., None] + c1 * x1[..., None]
        self._bank = bank
        self._power += (1.0 - pw) * (bank.real ** 2 + bank.imag ** 2 - self._power)
        if t >= self._next_peak:
            self._omega = self._peak(self._power)
            self._period = period = self._periods()
            self._next_peak = t + 0.5
        # analytic roll near w_p / 2 and pitch near w_p, the same absolute bandwidth (the same group delay): one
        # complex pole and a zero at the mirror frequency, H(s) = beta (s + i wc) / ((s + beta - i wc) 2 i wc)
        wp = self._omega[1]
        beta = o.relative_bandwidth * 0.5 * wp
        wc = np.stack([0.5 * wp, wp])
        e, c0, c1 = _foh(-beta + 1j * wc, dt)
        g = beta / (2j * wc)
        slope = (x1 - x0) / dt
        self._filt = f = e * self._filt + g * (c0 * (slope + 1j * wc * x0) + c1 * (slope + 1j * wc * x1))
        r, p = f[0], f[1]
        w = r * r * np.conj(p)
        amp2 = r.real ** 2 + r.imag ** 2
        decay = np.exp(-dt / (period * self._scales))       # lock, growth fast, growth slow, reference
        a = decay[0]
        self._cross = a * self._cross + (1.0 - a) * w
        self._cross_norm = a * self._cross_norm + (1.0 - a) * np.abs(w)
        ln_amp = 0.5 * np.log(amp2 + TINY)
        self._ln_fast += (1.0 - decay[1]) * (ln_amp - self._ln_fast)
        self._ln_slow += (1.0 - decay[2]) * (ln_amp - self._ln_slow)
        a = np.minimum(decay[3], 1.0 - dt / age)
        capped = np.minimum(amp2, WINSOR * self._ref) if age >= 3.0 * o.max_roll_period_s or \
            bool((age >= 3.0 * period).all()) else amp2
        self._ref = a * self._ref + (1.0 - a) * capped
        # indicator and CUSUM
        lock = np.abs(self._cross) / np.maximum(self._cross_norm, TINY)
        wr = self._omega[0]
        lock_w = np.minimum(np.maximum((lock - o.lock_floor) / (1.0 - o.lock_floor), 0.0), 1.0)
        ratio_w = np.minimum(np.maximum(2.0 - np.abs(wp / wr - 2.0) / o.ratio_tolerance, 0.0), 1.0)
        level = 0.5 * np.log((amp2 + TINY) / (self._ref + TINY))
        ready = age >= o.warmup_periods * period
        self._score = np.where(ready, lock_w * ratio_w * level, 0.0)
        self._dt_periods = dt / period
        self._cusum = np.maximum(0.0, self._cusum + (self._score - o.allowance) * self._dt_periods)
        if self.excursions is not None:               # the maxima of the CUSUM's excursions (calibration)
            ended = (self._cusum <= 0.0) & (self._excursion > 0.0)
            if ended.any():
                self.excursions.extend(self._excursion[ended].tolist())
            self._excursion = np.where(self._cusum > 0.0, np.maximum(self._excursion, self._cusum), 0.0)
        cusum_th, score_th = self.thresholds
        over = ready & ((self._cusum >= cusum_th) | (self._score >= score_th))
        if over.any() or self._alarm.any():
            self._alarm_since = np.where(over & ~self._alarm, t, self._alarm_since)
            held = (t - self._alarm_since) < o.hold_periods * period
            self._alarm = over | (self._alarm & ready & ((self._cusum > 0.0) | held))

    def _peak(self, power):
        """(2, n) dominant frequency of each bank: the largest power, placed by a parabola in log frequency."""
        k = np.argmax(power, axis=-1)
        k = np.minimum(np.maximum(k, 1), power.shape[-1] - 2)
        lp = np.log(np.take_along_axis(power, np.stack([k - 1, k, k + 1], axis=-1), axis=-1) + TINY)
        den = lp[..., 0] - 2.0 * lp[..., 1] + lp[..., 2]
        off = np.where(den < 0, 0.5 * (lp[..., 0] - lp[..., 2]) / np.where(den < 0, den, -1.0), 0.0)
        return self.bank_omega[k] * np.exp(np.minimum(np.maximum(off, -0.5), 0.5) * self._log_step)

    # -- output -----------------------------------------------------------------------------------------------
    def snapshot(self) -> dict[str, np.ndarray]:
        """The detector's quantities as arrays of shape (batch,) (scalar mode: (1,)).

        See :class:`ParametricRollState` for their meaning and units; ``cusum``, ``score`` and ``ready`` besides.
        """
        o = self.options
        period = self._period
        r, p = self._filt[0], self._filt[1]
        amp2 = r.real ** 2 + r.imag ** 2
        slow = GROWTH_SLOW_PERIODS - GROWTH_FAST_PERIODS
        return {
            'alarm': self._alarm.copy(), 'cusum': self._cusum.copy(), 'score': self._score.copy(),
            'indicator': self._indicator(),
            'frequency_ratio': self._omega[1] / self._omega[0],
            'phase_lock': np.abs(self._cross) / np.maximum(self._cross_norm, TINY),
            'amplitude_ratio': np.sqrt((amp2 + TINY) / (self._ref + TINY)),
            'growth_rate_per_s': (self._ln_fast - self._ln_slow) / (slow * period),
            'roll_period_s': period, 'roll_amplitude_rad': 2.0 * np.sqrt(amp2),
            'pitch_amplitude_rad': 2.0 * np.abs(p),
            'ready': np.full(self.shape, self._t is not None) & (self._age >= o.warmup_periods * period),
        }

    def state(self, t: float | None = None) -> ParametricRollState:
        """A :class:`ParametricRollState` (scalar mode) at time ``t`` (default: the last processed sample's).

        Parameters
        ----------
        t : float or None
            The time reported, s; None: the last processed sample's.

        Returns
        -------
        ParametricRollState
            The level, the alarm and the evidence.

        Raises
        ------
        InputError
            In batch mode (use :meth:`snapshot`).
        """
        if self.batch is not None:
            raise InputError('state() reads a single-ship detector; use snapshot() in batch mode')
        o = self.options
        s = {k: (float(v[0]) if v.dtype != bool else bool(v[0])) for k, v in self.snapshot().items()}
        t = float(t) if t is not None else (self._t if self._t is not None else math.nan)
        ratio, lock, amp = s['frequency_ratio'], s['phase_lock'], s['amplitude_ratio']
        evidence = (f'pitch/roll frequency ratio {ratio:.2f}, phase lock {lock:.2f}, roll {amp:.2f} x its '
                    f'reference, growth {s["growth_rate_per_s"]:+.3f} 1/s')
        if self._t is None or not s['ready']:
            level, reason = 'OK', (f'warming up: {o.warmup_periods:g} roll periods of roll and pitch needed'
                                   + (f' (restarted after a gap > {o.max_gap_s:g} s)' if self.restarts else ''))
        elif s['alarm']:
            level, reason = 'ERROR', f'parametric roll: {evidence}'
        elif s['indicator'] >= o.warn_fraction:
            level, reason = 'WARN', f'parametric roll possible ({100 * s["indicator"]:.0f} % of the alarm): {evidence}'
        else:
            level, reason = 'OK', f'no parametric roll: {evidence}'
        return ParametricRollState(
            t=t, level=level, alarm=s['alarm'], indicator=s['indicator'], score=s['score'], frequency_ratio=ratio,
            phase_lock=lock,
            amplitude_ratio=amp, growth_rate_per_s=s['growth_rate_per_s'], roll_period_s=s['roll_period_s'],
            roll_amplitude_rad=s['roll_amplitude_rad'], pitch_amplitude_rad=s['pitch_amplitude_rad'], reason=reason)


def design_at(rate_hz: float, designs: tuple = RATE_DESIGNS) -> tuple[float, float]:
    """(CUSUM, score) thresholds of the false-alarm design at an IMU rate.

    Log-linear in the rate between the two nearest designed rates, the nearest one's outside them; an unknown
    rate (NaN) gets the larger of each (the most conservative).

    Parameters
    ----------
    rate_hz : float
        The IMU rate, Hz (NaN: not known yet).
    designs : tuple
        ((rate Hz, CUSUM threshold, score threshold), ...), rates increasing.

    Returns
    -------
    tuple of float
        (CUSUM threshold, score threshold), dimensionless.
    """
    rates = np.array([d[0] for d in designs], dtype=float)
    cusum = np.array([d[1] for d in designs], dtype=float)
    score = np.array([d[2] for d in designs], dtype=float)
    if not (isinstance(rate_hz, (int, float)) and rate_hz > 0 and math.isfinite(rate_hz)):
        return float(cusum.max()), float(score.max())
    x = math.log(rate_hz)
    lx = np.log(rates)
    return float(np.interp(x, lx, cusum)), float(np.interp(x, lx, score))


def run_batch(t: np.ndarray, roll: ArrayLike, pitch: ArrayLike, options: ParametricRollOptions | None = None,
              every_s: float | None = None,
              on_block: Callable[[float, ParametricRollDetector], None] | None = None,
              ) -> tuple[list[np.ndarray], ParametricRollDetector]:
    """Run a batch detector over records ``roll``, ``pitch`` (S, N) sampled at ``t`` (S,).

    Returns (alarm rising-edge times: a list of N arrays (s), the final detector); ``on_block(t, detector)`` is
    called after each sample if given (e.g. to record a trace), at most every ``every_s`` s.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times, s, shape (S,).
    roll, pitch : array_like
        Records, rad, shape (S, N).
    options : ParametricRollOptions or None
        The settings; None: the defaults.
    every_s : float or None
        Least time between calls of ``on_block``, s; None: every sample.
    on_block : callable or None
        ``on_block(t, detector)``.

    Returns
    -------
    edges : list of numpy.ndarray
        Alarm rising-edge times of each record, s.
    detector : ParametricRollDetector
        The final detector.
    """
    roll, pitch = np.asarray(roll, dtype=float), np.asarray(pitch, dtype=float)
    n = roll.shape[1]
    det = ParametricRollDetector(options, batch=n)
    edges = [[] for _ in range(n)]
    was = np.zeros(n, bool)
    next_call = -math.inf
    for k in range(t.size):
        det.add(t[k], roll[k], pitch[k])
        now = det._alarm
        for j in np.flatnonzero(now & ~was):
            edges[j].append(float(t[k]))
        was = now.copy()
        if on_block is not None and t[k] >= next_call:
            on_block(float(t[k]), det)
            next_call = t[k] + (every_s or 0.0)
    return [np.asarray(e) for e in edges], det


def design_threshold(maxima: ArrayLike, hours: float, mtbfa_h: float,
                     tail_fraction: float = 0.1) -> dict[str, float | int | bool]:
    """The CUSUM threshold for a mean time between false alarms of ``mtbfa_h`` hours.

    From the maxima of the CUSUM's excursions (from 0 back to 0) seen in ``hours`` hours of records without
    parametric excitation.

    The tail above the ``1 - tail_fraction`` quantile u is fitted by an exponential (maximum likelihood:
    the scale is the mean excess); with r the excursion rate per hour and p_u the fraction above u, the false
    alarm rate at h is r p_u exp(-(h - u) / scale), solved for 1 / mtbfa_h. Returns a dict: ``threshold``,
    ``u``, ``scale``, ``rate_per_h``, ``p_u``, ``n_tail``, and ``extrapolated`` (the threshold is beyond the
    largest maximum seen).

    Parameters
    ----------
    maxima : array_like
        Excursion maxima, dimensionless (at least 20 finite positive ones).
    hours : float
        Hours of records they come from, h.
    mtbfa_h : float
        Design mean time between false alarms, h.
    tail_fraction : float
        Fraction of the maxima in the fitted exponential tail.

    Returns
    -------
    dict
        ``threshold`` (dimensionless), ``u``, ``scale``, ``rate_per_h`` (1/h), ``p_u``, ``n_tail``,
        ``extrapolated``.

    Raises
    ------
    InputError
        With fewer than 20 maxima, or hours or mtbfa_h not > 0.
    """
    m = np.sort(np.asarray(maxima, dtype=float))
    m = m[np.isfinite(m) & (m > 0)]
    if m.size < 20 or not (hours > 0) or not (mtbfa_h > 0):
        raise InputError('design_threshold needs at least 20 excursion maxima, hours > 0 and mtbfa_h > 0')
    u = float(np.quantile(m, 1.0 - tail_fraction))
    tail = m[m > u]
    scale = float(np.mean(tail - u)) if tail.size else float(np.mean(m))
    rate = m.size / hours
    p_u = tail.size / m.size
    target = 1.0 / mtbfa_h
    h = u + scale * math.log(rate * p_u / target) if rate * p_u > target else u
    return {'threshold': float(h), 'u': u, 'scale': scale, 'rate_per_h': rate, 'p_u': p_u,
            'n_tail': int(tail.size), 'extrapolated': bool(h > m[-1])}


def excursion_maxima(cusum: ArrayLike) -> np.ndarray:
    """Maxima of the excursions of CUSUM traces ``cusum`` (S, N).

    Each excursion a run of positive values from 0 back to 0; one still open at the end counts.

    Parameters
    ----------
    cusum : array_like
        CUSUM traces, dimensionless, shape (S, N) or (S,).

    Returns
    -------
    numpy.ndarray
        The maxima of every excursion, dimensionless.
    """
    c = np.asarray(cusum, dtype=float)
    if c.ndim == 1:
        c = c[:, None]
    out = []
    for j in range(c.shape[1]):
        pos = c[:, j] > 0
        if not pos.any():
            continue
        edges = np.diff(np.concatenate([[0], pos.astype(int), [0]]))
        starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
        out += [float(c[s:e, j].max()) for s, e in zip(starts, ends)]
    return np.asarray(out)
