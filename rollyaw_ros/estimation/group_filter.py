"""The group filter: the roll-yaw Kalman filter (filterpy) on the active group model, one
:class:`~rollyaw_ros.estimation.motion_filter.MotionFilter`; its state and model are
:mod:`rollyaw_ros.estimation.group_state_space` (docs/kalman.md). Pure numerics; the node's
:class:`~rollyaw_ros.estimation.estimator.Estimator` drives :class:`GroupFilter`.
"""
from __future__ import annotations

import math
from dataclasses import replace
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..core.angles import unwrap_near, wrap_angle
from ..core.errors import InputError
from ..core.groups import group_model, threshold_of
from ..core.seastate import RegularWave
from .filter_config import GroupFilterConfig, own_config
from .group_forecast import ForecastOperators
from .group_state_space import (
    HEADING,
    NX,
    ROLL,
    ROLL_RATE,
    WAVE_C,
    WAVE_S,
    YAW,
    YAW_RATE,
    continuous_model,
    gate_threshold,
    initial_covariance,
    process_psd,
    shared_discretize,
)
from .motion_filter import (
    FilterState,
    Forecast,
    check_horizons,
    checked_sea,
    covariance_rows,
    propagated_roll_covariance,
    rao_frequency,
    wave_amplitude,
)

LOCKOUT = 10    # consecutive gated IMU updates that mean divergence (a consistent filter at gate probability
                # 0.999 does this with probability 1e-30): the Estimator then restarts the filter, which takes
                # that update and the next LOCKOUT - 1 ungated

_WAVE = slice(WAVE_C, WAVE_S + 1)        # the two wave states, as group_state_space lays them out

if TYPE_CHECKING:
    from ..core.groups import ReducedModel
    from ..core.vessel import Vessel
    from .motion_filter import Sea

# ------------------------------------------------------------------------------------------ the filter

class GroupFilter:
    """Kalman filter of roll and yaw on the active group model, with the wave in the state.

    ``vessel`` a :class:`~rollyaw_ros.core.vessel.Vessel`; ``sea`` a
    :class:`~rollyaw_ros.core.seastate.RegularWave` (its frequency and amplitude D) or a spectral sea
    (:class:`~rollyaw_ros.core.seastate.SpectralSea`, :class:`~rollyaw_ros.core.seastate.TabulatedSpectrum`:
    one wave at the spectral peak clamped to the vessel's table, amplitude Hs / 2 -- this filter has one wave
    frequency); ``case`` 'A', 'B', 'C' or 'full' (every term), or a numeric ``threshold`` instead; ``config`` a
    :class:`~rollyaw_ros.estimation.filter_config.GroupFilterConfig`. The wave phase is unknown at start (mean
    zero, variance D^2/2 per wave state) unless :meth:`set_wave_phase` is called.

    Parameters
    ----------
    vessel : Vessel
        The ship.
    sea : Sea
        The sea state (RegularWave, SpectralSea or TabulatedSpectrum; SI).
    case : str or None
        The coupling case 'A', 'B', 'C' or 'full'.
    threshold : float or None
        A numeric coupling threshold instead of ``case``.
    config : GroupFilterConfig or None
        The settings; None: the defaults.
    out_of_range : str
        What the vessel's coefficient table does outside its frequencies ('error' or 'clamp').

    Raises
    ------
    InputError
        On a bad sea, case, threshold, configuration or a frequency outside the table.
    """

    kind = 'group'
    config_type = GroupFilterConfig
    _CACHE_SIZE = 32

    def __init__(self, vessel: Vessel, sea: Sea, case: str | None = 'C', threshold: float | None = None,
                 config: GroupFilterConfig | None = None, out_of_range: str = 'error') -> None:
        self._config = own_config(config, GroupFilterConfig)
        if threshold is not None:
            case = None
        self._out_of_range = out_of_range
        built = self._build(vessel, sea, case, threshold)
        self._commit(built)
        # Imported here, not with the module: filterpy.kalman imports scipy.stats (0.3-0.4 s of the node's
        # start-up, before any sea state asks for a filter).
        from filterpy.kalman import KalmanFilter
        kf = KalmanFilter(dim_x=NX, dim_z=2)
        kf.H = np.zeros((2, NX))
        kf.H[0, ROLL] = 1.0
        kf.H[1, YAW] = kf.H[1, HEADING] = 1.0
        self._kf = kf
        self._h1 = {0: kf.H[:1].copy(), 1: kf.H[1:].copy()}
        self._roll_row = kf.H[0].copy()
        self._apply_noise()
        self._t = 0.0
        self._accepted = 0
        self._rejected = 0
        self.reset()

    def _apply_noise(self):
        """Measurement noise and gate thresholds from the configuration."""
        kf = self._kf
        kf.R = np.diag([self._config.roll_sigma ** 2, self._config.yaw_sigma ** 2])
        self._r1 = {0: kf.R[:1, :1].copy(), 1: kf.R[1:, 1:].copy()}
        self._gate = {k: gate_threshold(k, self._config.gate_probability) for k in (1, 2)}

    def reset(self) -> None:
        """Restart from the prior of the current sea (random-phase wave, unknown mean heading).

        The sea, the configuration and the accepted/rejected counts stay. For recovery from divergence.
        """
        self._kf.x = np.zeros((NX, 1))
        self._kf.P = initial_covariance(self._a, self._config, self._amplitude)
        self._yaw_ref = None
        self._last_nis = math.nan
        self._gated_in_a_row = 0

    def set_config(self, config: GroupFilterConfig) -> None:
        """New noise, gate and mean-heading settings (a GroupFilterConfig).

        The state and covariance carry over. Raises InputError (a ValueError; nothing changed) on a bad value.

        Parameters
        ----------
        config : GroupFilterConfig
            The new settings.
        """
        config = own_config(config, GroupFilterConfig)
        a = self._a
        if config.heading_time_constant != self._config.heading_time_constant:
            a = continuous_model(self._model, config.heading_time_constant)
        self._config = config
        self._commit(dict(vessel=self._vessel, sea=self._sea, omega=self._omega, amplitude=self._amplitude,
                          case=self._case, threshold=self._threshold, model=self._model, a=a))
        self._apply_noise()

    # ------------------------------------------------------------------------------------ model switching
    def _build(self, vessel, sea, case, threshold):
        """Validate and build everything a sea state needs, without touching the filter (atomic switch)."""
        if vessel is None:
            raise InputError('a vessel is required')
        sea = checked_sea(sea, measured=False)
        omega, amplitude = rao_frequency(sea, vessel), wave_amplitude(sea)
        thr = threshold_of(case, threshold)
        if case is not None:
            case = str(case).strip()
            case = 'full' if case.lower() == 'full' else case.upper()
        model = group_model(vessel, omega, threshold=thr, out_of_range=self._out_of_range)
        a = continuous_model(model, self._config.heading_time_constant)
        return dict(vessel=vessel, sea=sea, omega=omega, amplitude=amplitude, case=case, threshold=thr, model=model,
                    a=a)

    def _commit(self, built):
        self._vessel = built['vessel']
        self._sea = built['sea']
        self._omega = built['omega']
        self._amplitude = built['amplitude']
        self._case = built['case']
        self._threshold = built['threshold']
        self._model = built['model']
        self._a = built['a']
        self._q = process_psd(self._config)
        self._transition = lru_cache(maxsize=self._CACHE_SIZE)(
            lambda dt: shared_discretize(self._a, self._q, dt))    # dt -> (Phi, Q) for the active model
        self._forecast_ops = ForecastOperators(self._a, self._q, (ROLL, YAW))

    def set_sea(self, sea: Sea | None = None, vessel: Vessel | None = None, case: str | None = None,
                threshold: float | None = None) -> None:
        """Switch the model: a new ``sea``, ``vessel``, ``case`` or ``threshold``; None keeps the current one.

        ``sea`` a RegularWave, SpectralSea or TabulatedSpectrum. The state and covariance carry over: the physical
        states and the wave elevation are kept as they are; an amplitude change scales the wave states (and
        their covariance rows and columns) by D_new/D_old. Raises InputError (nothing changed) on a bad value.

        Parameters
        ----------
        sea : Sea or None
            The new sea state; None: unchanged.
        vessel : Vessel or None
            The new vessel; None: unchanged.
        case : str or None
            The new coupling case; None: unchanged.
        threshold : float or None
            The new numeric threshold; None: unchanged.

        Raises
        ------
        InputError
            When both ``case`` and ``threshold`` are given, or on a bad value (nothing changed).
        """
        if case is not None and threshold is not None:
            raise InputError('give a case or a threshold, not both')
        if case is None and threshold is None:
            case, threshold = self._case, (None if self._case is not None else self._threshold)
        built = self._build(self._vessel if vessel is None else vessel, self._sea if sea is None else sea, case,
                            threshold)
        old = self._amplitude
        self._commit(built)
        new = self._amplitude
        if new != old:
            x, p = self._kf.x, self._kf.P
            if old > 0:
                r = new / old
                x[_WAVE] *= r
                p[_WAVE, :] *= r
                p[:, _WAVE] *= r
            else:                       # from a calm sea: a fresh random-phase wave, uncorrelated
                x[_WAVE] = 0.0
                p[_WAVE, :] = 0.0
                p[:, _WAVE] = 0.0
                p[_WAVE, _WAVE] = 0.5 * new ** 2 * np.eye(2)

    def set_wave_phase(self, phase: float, sigma: float = 0.0) -> None:
        """Declare the wave known: elevation at the origin now D cos(phase).

        I.e. [eta_c, eta_s] = D [cos, sin](phase); ``sigma`` (m) the std left on each wave state (0: exactly
        known).

        Parameters
        ----------
        phase : float
            Wave phase at the origin now, rad.
        sigma : float
            Standard deviation left on each wave state, m.

        Raises
        ------
        InputError
            When ``phase`` or ``sigma`` is not finite, or ``sigma`` < 0.
        """
        phase, sigma = float(phase), float(sigma)
        if not (math.isfinite(phase) and math.isfinite(sigma)) or sigma < 0:
            raise InputError(f'phase must be finite and sigma >= 0, got {phase!r}, {sigma!r}')
        x, p = self._kf.x, self._kf.P
        x[WAVE_C, 0] = self._amplitude * math.cos(phase)
        x[WAVE_S, 0] = self._amplitude * math.sin(phase)
        p[_WAVE, :] = 0.0
        p[:, _WAVE] = 0.0
        p[_WAVE, _WAVE] = sigma ** 2 * np.eye(2)

    # ------------------------------------------------------------------------------------------ propagation
    def transition(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """(Phi, Q) of the active model over dt seconds, cached (LRU) per dt.

        Parameters
        ----------
        dt : float
            Step, s.

        Returns
        -------
        phi, q : numpy.ndarray
            Transition and process-noise covariance, shape (7, 7).
        """
        return self._transition(float(dt))

    def predict(self, dt: float) -> None:
        """Propagate by dt seconds (>= 0) on the exact discretization of the active model.

        Parameters
        ----------
        dt : float
            Step, s.

        Raises
        ------
        InputError
            When ``dt`` is not finite or negative.
        """
        dt = float(dt)
        if not math.isfinite(dt) or dt < 0:
            raise InputError(f'dt must be a finite number >= 0 s, got {dt!r}')
        if dt == 0.0:
            return
        phi, q = self.transition(dt)
        self._kf.predict(F=phi, Q=q)
        self._t += dt

    def _innovation(self, roll, yaw):
        """(rows of H, R, z, nis, dof, yaw reference or None) of a roll / raw-yaw measurement (rad; None/NaN =
        missing), or None when both are missing. The yaw is unwrapped about the prediction; the first yaw
        fixes the reference of the mean heading (so before it the yaw innovation is zero).
        """
        zr = math.nan if roll is None else float(roll)
        zy = math.nan if yaw is None else float(yaw)
        if math.isinf(zr) or math.isinf(zy):
            raise InputError(f'measurements must be finite or NaN (missing), got roll={roll!r}, yaw={yaw!r}')
        have_r, have_y = not math.isnan(zr), not math.isnan(zy)
        if not (have_r or have_y):
            return None
        x, p = self._kf.x, self._kf.P
        predicted = x[YAW, 0] + x[HEADING, 0]
        if have_y:
            ref = zy - predicted if self._yaw_ref is None else self._yaw_ref
            zy = unwrap_near(zy - ref, predicted)
        # innovation and its covariance S = H P H' + R, written out for the two fixed rows of H
        vr, vy = zr - x[ROLL, 0], zy - predicted if have_y else math.nan
        s_rr = p[ROLL, ROLL] + self._kf.R[0, 0]
        s_yy = p[YAW, YAW] + 2.0 * p[YAW, HEADING] + p[HEADING, HEADING] + self._kf.R[1, 1]
        if have_r and have_y:
            s_ry = p[ROLL, YAW] + p[ROLL, HEADING]
            nis = (s_yy * vr * vr - 2.0 * s_ry * vr * vy + s_rr * vy * vy) / (s_rr * s_yy - s_ry * s_ry)
            return self._kf.H, self._kf.R, np.array([[zr], [zy]]), float(nis), 2, ref if have_y else None
        if have_r:
            return self._h1[0], self._r1[0], np.array([[zr]]), float(vr * vr / s_rr), 1, None
        return self._h1[1], self._r1[1], np.array([[zy]]), float(vy * vy / s_yy), 1, ref

    def nis(self, roll: float | None, yaw: float | None) -> tuple[float, int]:
        """(normalized innovation squared, degrees of freedom) the measurement would have; no side effects.

        (nan, 0) when both are missing.

        Parameters
        ----------
        roll : float or None
            Measured roll, rad; None/NaN: missing.
        yaw : float or None
            Measured raw heading, rad; None/NaN: missing.

        Returns
        -------
        nis : float
            Normalized innovation squared, dimensionless.
        dof : int
            Measurements in it.
        """
        inn = self._innovation(roll, yaw)
        return (math.nan, 0) if inn is None else (inn[3], inn[4])

    def update(self, roll: float | None, yaw: float | None, gate: bool = True) -> bool:
        """Measurement update from roll and yaw (rad).

        ``yaw`` is the raw heading/yaw angle, wrapped or not; the filter removes the mean heading itself. Either may be
        None/NaN (that component is skipped). With ``gate`` (default) an innovation beyond the chi-square gate is
        rejected; ``gate=False`` takes it regardless (re-acquisition after :meth:`reset`). Returns True if accepted,
        False if gated out (or if both are missing). ``gated_in_a_row`` counts the gated-out updates since the last
        accepted one.

        Parameters
        ----------
        roll : float or None
            Measured roll, rad; None/NaN: missing.
        yaw : float or None
            Measured raw heading, rad; None/NaN: missing.
        gate : bool
            False: take the measurement regardless of the gate.

        Returns
        -------
        bool
            True if accepted.
        """
        inn = self._innovation(roll, yaw)
        if inn is None:
            return False
        h, r, z, nis, dof, ref = inn
        self._last_nis = nis
        if gate and nis > self._gate[dof]:
            self._rejected += 1
            self._gated_in_a_row += 1
            return False
        if ref is not None:
            self._yaw_ref = ref
        self._kf.update(z, R=r, H=h)
        self._accepted += 1
        self._gated_in_a_row = 0
        return True

    # ---------------------------------------------------------------------------------------------- forecast
    def forecast(self, horizons: ArrayLike, full_heading: bool = False) -> Forecast:
        """Mean and variance of roll and yaw about the mean heading ``horizons`` seconds ahead.

        Horizons 1-D, finite, >= 0; without measurements and without changing the filter. With ``full_heading`` the yaw
        is the full heading instead: the mean heading (0 before the first yaw fix) plus the yaw about it, not wrapped,
        its variance plus the mean heading's.

        Parameters
        ----------
        horizons : array_like
            Horizons, s.
        full_heading : bool
            True: the yaw is the full heading.

        Returns
        -------
        Forecast
            Means (rad) and variances (rad^2).
        """
        t = check_horizons(horizons)
        g, qd = self._forecast_ops(t)
        mean = g @ self._kf.x[:, 0]
        var = ((g @ self._kf.P) * g).sum(axis=-1) + qd
        yaw, yaw_var = mean[:, 1], var[:, 1]
        if full_heading:
            heading = self.heading
            yaw = yaw + (heading if math.isfinite(heading) else 0.0)
            yaw_var = yaw_var + self.heading_var
        return Forecast(t_s=t, roll_rad=mean[:, 0], roll_var=var[:, 0], yaw_rad=yaw, yaw_var=yaw_var)

    def forecast_covariance(self, horizons: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(mean (H,), cov (H, H)): the joint Gaussian of roll (rad, rad^2) ``horizons`` s ahead.

        Exact for the model (:func:`~rollyaw_ros.estimation.motion_filter.propagated_roll_covariance` on the exact
        discretization :meth:`transition`); its diagonal is :meth:`forecast`'s roll variance.

        Parameters
        ----------
        horizons : array_like
            Horizons, s.

        Returns
        -------
        mean : numpy.ndarray
            Mean roll, rad, shape (H,).
        cov : numpy.ndarray
            Joint covariance, rad^2, shape (H, H).
        """
        return propagated_roll_covariance(self._kf.x[:, 0], self._kf.P, self._roll_row, self.transition, horizons)

    def state(self) -> FilterState:
        """The :class:`~rollyaw_ros.estimation.motion_filter.FilterState` of the filter now.

        Yaw the mean heading (0 before the first yaw fix) plus the yaw about it, wrapped; its variance includes
        the mean heading's.
        """
        x, p = self._kf.x[:, 0], self._kf.P
        heading = self.heading
        yaw = x[YAW] + (heading if math.isfinite(heading) else 0.0)
        orient = ((p[ROLL, ROLL], p[ROLL, YAW] + p[ROLL, HEADING]),
                  (p[ROLL, YAW] + p[ROLL, HEADING], p[YAW, YAW] + p[HEADING, HEADING] + 2.0 * p[YAW, HEADING]))
        rates = ((p[ROLL_RATE, ROLL_RATE], p[ROLL_RATE, YAW_RATE]), (p[ROLL_RATE, YAW_RATE], p[YAW_RATE, YAW_RATE]))
        return FilterState(roll=float(x[ROLL]), yaw=wrap_angle(yaw), roll_rate=float(x[ROLL_RATE]),
                           yaw_rate=float(x[YAW_RATE]), orientation_cov=covariance_rows(orient),
                           rate_cov=covariance_rows(rates))

    def finite(self) -> bool:
        """True when the state and its covariance are all finite."""
        return bool(np.isfinite(self._kf.x).all() and np.isfinite(self._kf.P).all())

    # --------------------------------------------------------------------------------------------- read-only
    @property
    def roll(self) -> float:
        """Roll estimate, rad."""
        return float(self._kf.x[ROLL, 0])

    @property
    def roll_rate(self) -> float:
        """Roll rate estimate, rad/s."""
        return float(self._kf.x[ROLL_RATE, 0])

    @property
    def yaw(self) -> float:
        """Yaw about the mean heading (rad)."""
        return float(self._kf.x[YAW, 0])

    @property
    def yaw_rate(self) -> float:
        """Yaw rate estimate, rad/s."""
        return float(self._kf.x[YAW_RATE, 0])

    @property
    def roll_var(self) -> float:
        """Variance of the roll estimate, rad^2."""
        return float(self._kf.P[ROLL, ROLL])

    @property
    def roll_rate_var(self) -> float:
        """Variance of the roll rate estimate, (rad/s)^2."""
        return float(self._kf.P[ROLL_RATE, ROLL_RATE])

    @property
    def yaw_var(self) -> float:
        """Variance of the yaw about the mean heading, rad^2."""
        return float(self._kf.P[YAW, YAW])

    @property
    def yaw_rate_var(self) -> float:
        """Variance of the yaw rate estimate, (rad/s)^2."""
        return float(self._kf.P[YAW_RATE, YAW_RATE])

    @property
    def heading(self) -> float:
        """Mean heading (rad, wrapped to [-pi, pi)); NaN before the first yaw measurement."""
        if self._yaw_ref is None:
            return math.nan
        return float(wrap_angle(self._yaw_ref + self._kf.x[HEADING, 0]))

    @property
    def heading_var(self) -> float:
        """Variance of the mean heading, rad^2."""
        return float(self._kf.P[HEADING, HEADING])

    @property
    def yaw_reference(self) -> float | None:
        """The reference the heading state ``h`` is relative to (rad), None before the first yaw fix."""
        return self._yaw_ref

    @property
    def x(self) -> np.ndarray:
        """The state (copy, shape (7,)), order ``STATE_NAMES``."""
        return self._kf.x[:, 0].copy()

    @property
    def P(self) -> np.ndarray:
        """The state covariance (copy, 7x7)."""
        return self._kf.P.copy()

    @property
    def model(self) -> ReducedModel:
        """The active group model (:class:`~rollyaw_ros.core.groups.ReducedModel`)."""
        return self._model

    @property
    def config(self) -> GroupFilterConfig:
        """A copy of the filter's configuration."""
        return replace(self._config)

    @property
    def sea(self) -> Sea:
        """The sea state the filter runs on (RegularWave, SpectralSea or TabulatedSpectrum)."""
        return self._sea

    @property
    def accepted(self) -> int:
        """IMU updates accepted."""
        return self._accepted

    @property
    def gated_in_a_row(self) -> int:
        """Gated-out updates since the last accepted one (reset by :meth:`reset`)."""
        return self._gated_in_a_row

    @property
    def inflations(self) -> int:
        """Covariance inflations: none, this filter restarts instead (the Estimator's lock-out policy)."""
        return 0

    @property
    def lockout_after(self) -> int:
        """Gated updates in a row after which the Estimator restarts this filter (:data:`LOCKOUT`)."""
        return LOCKOUT

    @property
    def ungated_after_lockout(self) -> int:
        """Updates taken without the gate after such a restart, besides the one that caused it."""
        return LOCKOUT - 1

    @property
    def max_roll_estimate(self) -> None:
        """None: no physical-roll reset (the group model's linear RAO at resonance is tens of rad/m)."""
        return None

    @property
    def rejected(self) -> int:
        """IMU updates gated out."""
        return self._rejected

    @property
    def last_nis(self) -> float:
        """Normalized innovation squared of the last update, dimensionless."""
        return self._last_nis

    @property
    def omega(self) -> float:
        """The wave frequency of the model (rad/s): the regular wave's, or the clamped spectral peak."""
        return self._omega

    @property
    def amplitude(self) -> float:
        """The wave amplitude of the model (m): the regular wave's, or Hs / 2."""
        return self._amplitude

    @property
    def hs(self) -> float | None:
        """Significant wave height of a spectral sea (m), None for a regular wave."""
        return None if isinstance(self._sea, RegularWave) else self._sea.hs

    @property
    def tp(self) -> float | None:
        """Peak period of a spectral sea (s), None for a regular wave."""
        return None if isinstance(self._sea, RegularWave) else self._sea.tp

    @property
    def case(self) -> str | None:
        """The coupling case ('A', 'B', 'C', 'full'), None when a numeric threshold was given."""
        return self._case

    @property
    def threshold(self) -> float:
        """The numeric coupling threshold of the active model."""
        return self._threshold

    @property
    def vessel(self) -> Vessel:
        """The vessel the model is built on."""
        return self._vessel

    @property
    def t(self) -> float:
        """Seconds propagated since construction."""
        return self._t

    @property
    def continuous_matrix(self) -> np.ndarray:
        """A copy of the 7x7 continuous system matrix, 1/s."""
        return self._a.copy()
