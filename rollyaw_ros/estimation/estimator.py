"""The node's estimator: a :class:`~rollyaw_ros.estimation.motion_filter.MotionFilter` driven by event
times, with the divergence policy (no ROS). It keeps only the clock and the policy; everything about the
filter is behind the interface, so a new filter plugs in by being added to :data:`FILTERS`.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..core.angles import wrap_angle
from ..core.errors import InputError
from .group_filter import LOCKOUT, GroupFilter
from .spectral_filter import MAX_ESTIMATE_ROLL_RAD, SpectralFilter

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from .filter_config import FilterConfigBase
    from .motion_filter import FilterState, Sea

DT_QUANTUM = 1e-3    # s: filter steps are whole milliseconds (the remainder carries over), so the filter's
                     # per-dt transition cache hits despite timer jitter
FILTERS = {f.kind: f for f in (SpectralFilter, GroupFilter)}   # kind -> class; the node's parameter filter_model
FILTER_KINDS = tuple(FILTERS)
__all__ = ['DT_QUANTUM', 'FILTERS', 'FILTER_KINDS', 'LOCKOUT', 'MAX_ESTIMATE_ROLL_RAD', 'Estimator', 'config_for']


def config_for(kind: str) -> FilterConfigBase:
    """The default configuration of the filter ``kind`` (its own configuration class).

    Parameters
    ----------
    kind : str
        A filter kind of :data:`FILTER_KINDS` ('spectral', 'group').

    Returns
    -------
    FilterConfigBase
        The defaults of that filter's configuration class.

    Raises
    ------
    InputError
        When ``kind`` is not a filter kind (through ``_filter_class``).
    """
    return _filter_class(kind).config_type()


def _filter_class(kind):
    if not isinstance(kind, str) or kind not in FILTERS:
        raise InputError(f"filter kind must be one of {', '.join(FILTER_KINDS)}, got {kind!r}")
    return FILTERS[kind]


class Estimator:
    """The node's filter driven by event times (s, the node's clock), with the divergence policy.

    ``sea`` a :class:`~rollyaw_ros.core.seastate.RegularWave`, :class:`~rollyaw_ros.core.seastate.SpectralSea`
    or :class:`~rollyaw_ros.core.seastate.TabulatedSpectrum`; ``config`` the filter's own configuration
    (:class:`~rollyaw_ros.estimation.filter_config.SpectralFilterConfig` or
    :class:`~rollyaw_ros.estimation.filter_config.GroupFilterConfig`; None: its defaults); ``kind`` 'spectral'
    (:class:`~rollyaw_ros.estimation.spectral_filter.SpectralFilter`, issue 12) or 'group'
    (:class:`~rollyaw_ros.estimation.group_filter.GroupFilter`, issue 5); None: the config's kind, or
    'spectral'. Every event (timer tick, IMU message) first predicts the filter to its time. Divergence
    recovery, with the numbers the filter gives:

    * ``filter.lockout_after`` gated updates in a row restart the filter from its prior (counted in
      ``lockouts``); it takes that update and the next ``filter.ungated_after_lockout`` ungated (group filter:
      :data:`LOCKOUT` = 10, then 9; spectral filter: ``reset_after`` (50), then none -- it inflates its
      covariance itself before that, ``inflations``);
    * a roll estimate beyond ``filter.max_roll_estimate`` (spectral filter: +/- 90 deg; group filter: no such
      rule) resets the filter (``resets``);
    * a non-finite state (hours of prediction on an unstable model without measurements) restarts the
      filter from its prior (``resets``).

    Parameters
    ----------
    vessel : Vessel
        The ship.
    sea : Sea
        The sea state (SI).
    case : str or None
        The coupling case 'A', 'B', 'C' or 'full' of the group model.
    threshold : float or None
        A numeric coupling threshold instead of a case; None: the case's.
    config : FilterConfigBase or None
        The filter's own configuration; None: its defaults.
    now : float
        The clock at construction, s.
    kind : str or None
        'spectral' or 'group'; None: the config's kind, or 'spectral'.

    Raises
    ------
    InputError
        When ``kind`` is not a filter kind, or the filter refuses its arguments.
    """

    def __init__(self, vessel: Vessel, sea: Sea, case: str | None, threshold: float | None,
                 config: FilterConfigBase | None, now: float, kind: str | None = None) -> None:
        if kind is None:
            kind = config.kind if config is not None and getattr(config, 'kind', '') in FILTERS else 'spectral'
        self.kind = kind
        self.filter = _filter_class(kind)(vessel, sea, case=case, threshold=threshold, config=config)
        self.t = float(now)
        self.resets = self.lockouts = 0
        self.ungated_left = 0

    @property
    def inflations(self) -> int:
        """Covariance inflations on gate lock-out (the spectral filter's; 0 for the group filter)."""
        return self.filter.inflations

    @property
    def config(self) -> FilterConfigBase:
        """The filter's own configuration."""
        return self.filter.config

    @property
    def last_nis(self) -> float:
        """The filter's normalized innovation squared of the last update, dimensionless."""
        return self.filter.last_nis

    @property
    def gated_in_a_row(self) -> int:
        """Gated IMU updates since the last accepted one (the filter's count)."""
        return self.filter.gated_in_a_row

    @property
    def lockout_after(self) -> int:
        """Gated IMU updates in a row that restart the filter (the filter's number)."""
        return self.filter.lockout_after

    def advance(self, now: float) -> None:
        """Predict to ``now``; a clock that went backwards restarts the time base and keeps the state.

        Parameters
        ----------
        now : float
            The event time, s (the node's clock).
        """
        dt = now - self.t
        if dt < 0.0:
            self.t = now
            return
        steps = round(dt / DT_QUANTUM)
        if steps:
            self.filter.predict(steps * DT_QUANTUM)
            self.t += steps * DT_QUANTUM
            if not self.filter.finite():
                self._reset()

    def _reset(self):
        self.resets += 1
        self.filter.reset()

    def measure(self, now: float, roll: float | None, yaw: float | None) -> bool:
        """Predict to ``now`` and update with roll and raw heading (rad); True if accepted, False if gated.

        The ``lockout_after``-th rejection in a row restarts the filter, which then takes that measurement and
        the next ``ungated_after_lockout`` ungated; a roll estimate beyond ``max_roll_estimate`` resets it.

        Parameters
        ----------
        now : float
            The measurement time, s.
        roll : float or None
            Measured roll, rad; None/NaN: missing.
        yaw : float or None
            Measured raw heading, rad; None/NaN: missing.

        Returns
        -------
        bool
            True if accepted, False if gated.
        """
        self.advance(now)
        f = self.filter
        gate = self.ungated_left == 0
        if not gate:
            self.ungated_left -= 1
        accepted = f.update(roll, yaw, gate=gate)
        if not accepted and f.gated_in_a_row >= f.lockout_after:
            self.lockouts += 1
            f.reset()
            self.ungated_left = f.ungated_after_lockout
            accepted = f.update(roll, yaw, gate=False)
        limit = f.max_roll_estimate
        if limit is not None and not abs(f.roll) <= limit:
            # a sum of stationary damped components, each bounded by its prior, cannot give a roll no ship has:
            # the filter has lost track (a stream of contradictory measurements, two IMUs on one topic, drove
            # it to 1e5 deg with a bounded covariance)
            self._reset()
        return accepted

    def set_sea(self, sea: Sea | None = None, vessel: Vessel | None = None, case: str | None = None,
                threshold: float | None = None) -> None:
        """Model switch keeping the state (the filter's set_sea; None keeps that part).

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
        """
        self.filter.set_sea(sea, vessel=vessel, case=case, threshold=threshold)

    def forecast(self, step: float, rows: int,
                 full_heading: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(roll, roll_var, yaw, yaw_var) arrays at step, 2 step, ... rows * step seconds ahead.

        Yaw about the mean heading; with ``full_heading`` the full heading, wrapped, instead.

        Parameters
        ----------
        step : float
            Horizon step, s.
        rows : int
            Number of horizons.
        full_heading : bool
            True: the yaw is the full heading, wrapped.

        Returns
        -------
        roll, roll_var, yaw, yaw_var : numpy.ndarray
            Means (rad) and variances (rad^2), shape (rows,).
        """
        return self.forecast_at(step * np.arange(1, rows + 1), full_heading=full_heading)

    def forecast_at(self, horizons: ArrayLike,
                    full_heading: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(roll, roll_var, yaw, yaw_var) at arbitrary ``horizons`` (s).

        Yaw the full heading, wrapped (what ``rollyaw replay`` writes), or about the mean heading without
        ``full_heading``.

        Parameters
        ----------
        horizons : array_like
            Horizons, s, 1-D, finite, >= 0.
        full_heading : bool
            True: the yaw is the full heading, wrapped; False: about the mean heading.

        Returns
        -------
        roll, roll_var, yaw, yaw_var : numpy.ndarray
            Means (rad) and variances (rad^2) at each horizon.
        """
        fc = self.filter.forecast(horizons, full_heading=full_heading)
        yaw = wrap_angle(fc.yaw_rad) if full_heading else fc.yaw_rad
        return fc.roll_rad, fc.roll_var, yaw, fc.yaw_var

    def forecast_covariance(self, horizons: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(mean (H,), cov (H, H)): the filter's joint Gaussian of roll at ``horizons`` s ahead.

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
        return self.filter.forecast_covariance(horizons)

    def reconfigure(self, config: FilterConfigBase) -> None:
        """New noise/gate settings (the filter's own configuration class); the filter keeps its state.

        Parameters
        ----------
        config : FilterConfigBase
            The filter's own configuration.
        """
        self.filter.set_config(config)

    def state(self) -> FilterState:
        """The filter's :class:`~rollyaw_ros.estimation.motion_filter.FilterState`.

        Roll, yaw the full heading wrapped, roll_rate, yaw_rate, orientation_cov, rate_cov; rad, rad/s; iterable
        in that order.
        """
        return self.filter.state()
