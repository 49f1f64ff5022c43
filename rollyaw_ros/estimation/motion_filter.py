"""The one interface of the roll-yaw motion filters (issue 22; docs/kalman.md, "The filter interface").

:class:`MotionFilter` is what :class:`~rollyaw_ros.estimation.estimator.Estimator` (the node's clock and
divergence policy) needs from a filter; :class:`~rollyaw_ros.estimation.spectral_filter.SpectralFilter` and
:class:`~rollyaw_ros.estimation.group_filter.GroupFilter` implement it, and so must any later filter (a
data-driven one). Everything is SI: angles rad, rates rad/s, variances rad^2 (rad^2/s^2), times s.

Also here: the records the interface returns (:class:`Forecast`, :class:`FilterState`) and the sea-state rule
shared by the filters (:func:`checked_sea`, :func:`rao_frequency`, :func:`wave_amplitude`): a filter is handed
a :mod:`rollyaw_ros.core.seastate` object, never loose numbers.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, Union, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError
from ..core.seastate import MeasuredResponse, RegularWave, SpectralSea, TabulatedSpectrum

Sea = Union[RegularWave, SpectralSea, TabulatedSpectrum, MeasuredResponse]
MODEL_SEAS = (RegularWave, SpectralSea, TabulatedSpectrum)
SEA_TYPES = MODEL_SEAS + (MeasuredResponse,)

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from .filter_config import FilterConfigBase


@dataclass
class Forecast:
    """Predicted mean and variance of roll and yaw ``t_s`` seconds ahead.

    ``yaw_rad`` is the yaw about the mean heading, or with ``forecast(..., full_heading=True)`` the full heading
    (continuous, not wrapped: wrap it for display), whose variance then includes the mean heading's.

    Attributes
    ----------
    t_s : numpy.ndarray
        The horizons asked for, s, shape (H,).
    roll_rad, roll_var : numpy.ndarray
        Mean roll, rad, and its variance, rad^2, at each horizon.
    yaw_rad, yaw_var : numpy.ndarray
        Mean yaw (about the mean heading, or the full heading), rad, and its variance, rad^2.
    """

    t_s: np.ndarray       # s, the horizons asked for
    roll_rad: np.ndarray
    roll_var: np.ndarray  # rad^2
    yaw_rad: np.ndarray
    yaw_var: np.ndarray   # rad^2


@dataclass(frozen=True)
class FilterState:
    """The filtered state the node publishes (``rollyaw/state``).

    ``roll`` (rad), ``yaw`` the full heading wrapped to [-pi, pi) (rad; the yaw about the mean heading alone before
    the first heading measurement), ``roll_rate`` and ``yaw_rate`` (rad/s), ``orientation_cov`` the 2x2 covariance
    of (roll, yaw) (rad^2) and ``rate_cov`` that of the rates (rad^2/s^2), each a tuple of two rows.

    Iterating yields the six fields in this order (``fill_state(msg, stamp, *state)``).

    Attributes
    ----------
    roll : float
        Roll, rad.
    yaw : float
        Full heading wrapped to [-pi, pi), rad.
    roll_rate, yaw_rate : float
        Rates, rad/s.
    orientation_cov : tuple
        Covariance of (roll, yaw), two rows of two floats, rad^2.
    rate_cov : tuple
        Covariance of (roll_rate, yaw_rate), two rows of two floats, rad^2/s^2.
    """

    roll: float
    yaw: float
    roll_rate: float
    yaw_rate: float
    orientation_cov: tuple
    rate_cov: tuple

    def __iter__(self) -> Iterator[float | tuple]:
        return iter((self.roll, self.yaw, self.roll_rate, self.yaw_rate, self.orientation_cov, self.rate_cov))


def covariance_rows(c: ArrayLike) -> tuple[tuple[float, float], tuple[float, float]]:
    """A 2x2 covariance as a tuple of two rows of floats.

    Parameters
    ----------
    c : array_like
        A 2x2 covariance (any unit).

    Returns
    -------
    tuple
        ((c00, c01), (c10, c11)), floats in the unit of ``c``.
    """
    return ((float(c[0][0]), float(c[0][1])), (float(c[1][0]), float(c[1][1])))


@runtime_checkable
class MotionFilter(Protocol):
    """A roll-yaw filter the :class:`~rollyaw_ros.estimation.estimator.Estimator` can drive.

    Construction (not part of the protocol, but every registered filter has it):
    ``Filter(vessel, sea, case='C', threshold=None, config=None, out_of_range='error')`` with ``sea`` a
    :data:`Sea` and ``config`` the filter's own configuration class (``Filter.config_type``).

    Divergence-policy numbers, read by the Estimator after every update: ``lockout_after`` gated updates in
    a row (``gated_in_a_row``) restart the filter from its prior (:meth:`reset`), which then takes that
    measurement and the next ``ungated_after_lockout`` ones without the gate; a roll estimate beyond
    ``max_roll_estimate`` rad (None: no such rule) resets it as well.
    """

    kind: str

    def predict(self, dt: float) -> None:
        """Propagate by ``dt`` seconds (finite, >= 0).

        Parameters
        ----------
        dt : float
            Time step, s.
        """

    def update(self, roll: float | None, yaw: float | None, gate: bool = True) -> bool:
        """Measurement update from roll and the raw heading (rad; None/NaN = missing).

        Parameters
        ----------
        roll : float or None
            Measured roll, rad; None/NaN: missing.
        yaw : float or None
            Measured raw heading, rad; None/NaN: missing.
        gate : bool
            False: take the measurement regardless of the innovation gate.

        Returns
        -------
        bool
            True if accepted, False if gated out or if both are missing.
        """

    def forecast(self, horizons: ArrayLike, full_heading: bool = False) -> Forecast:
        """Mean and variance of roll and yaw ``horizons`` s ahead (1-D, finite, >= 0), no side effects.

        Parameters
        ----------
        horizons : array_like
            Horizons, s, 1-D, finite, >= 0.
        full_heading : bool
            True: the yaw is the full heading (with the mean heading's variance), else about the mean heading.

        Returns
        -------
        Forecast
            Means (rad) and variances (rad^2) at each horizon.
        """

    def forecast_covariance(self, horizons: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(mean (H,), cov (H, H)): the joint Gaussian of roll (rad, rad^2) at ``horizons`` s ahead.

        Parameters
        ----------
        horizons : array_like
            Horizons, s, 1-D, finite, >= 0.

        Returns
        -------
        mean : numpy.ndarray
            Mean roll at each horizon, rad, shape (H,).
        cov : numpy.ndarray
            Joint covariance of those rolls, rad^2, shape (H, H).
        """

    def state(self) -> FilterState:
        """The filtered state now (see :class:`FilterState`)."""

    def reset(self) -> None:
        """Restart from the prior of the current sea; sea, configuration and counters stay."""

    def set_sea(self, sea: Sea | None = None, vessel: Vessel | None = None, case: str | None = None,
                threshold: float | None = None) -> None:
        """A new sea state (a :data:`Sea`) and/or vessel, case or threshold (None: unchanged).

        The state carries over. Raises InputError (nothing changed) on a bad value.

        Parameters
        ----------
        sea : Sea or None
            The new sea state (SI); None: unchanged.
        vessel : Vessel or None
            The new vessel; None: unchanged.
        case : str or None
            The coupling case 'A', 'B', 'C' or 'full'; None: unchanged.
        threshold : float or None
            A numeric coupling threshold instead of a case; None: unchanged.
        """

    def set_config(self, config: FilterConfigBase) -> None:
        """New settings of the filter's own configuration class; the state carries over.

        Parameters
        ----------
        config : FilterConfigBase
            The filter's own configuration (SI).
        """

    def finite(self) -> bool:
        """True when the state and its covariance are all finite."""

    @property
    def accepted(self) -> int:
        """IMU updates accepted."""
        ...

    @property
    def rejected(self) -> int:
        """IMU updates gated out."""
        ...

    @property
    def inflations(self) -> int:
        """Covariance inflations on gate lock-out."""
        ...

    @property
    def gated_in_a_row(self) -> int:
        """Gated updates since the last accepted one."""
        ...

    @property
    def last_nis(self) -> float:
        """Normalized innovation squared of the last update, dimensionless."""
        ...

    @property
    def roll(self) -> float:
        """The roll estimate, rad."""
        ...

    @property
    def roll_var(self) -> float:
        """Its variance, rad^2."""
        ...

    @property
    def yaw_var(self) -> float:
        """Variance of the yaw about the mean heading, rad^2."""
        ...

    @property
    def config(self) -> FilterConfigBase:
        """The filter's own configuration."""
        ...

    @property
    def lockout_after(self) -> int:
        """Gated updates in a row that restart the filter."""
        ...

    @property
    def ungated_after_lockout(self) -> int:
        """Updates taken without the gate after a lock-out restart."""
        ...

    @property
    def max_roll_estimate(self) -> float | None:
        """Roll estimate, rad, beyond which the filter is reset; None: no such rule."""
        ...


# ------------------------------------------------------------------------------------------ sea states

def checked_sea(sea: object, measured: bool = True) -> Sea:
    """``sea`` itself if it is a :data:`Sea`, else InputError.

    A :data:`Sea` is a RegularWave, SpectralSea, TabulatedSpectrum, or with ``measured`` a MeasuredResponse.

    Parameters
    ----------
    sea : object
        The candidate sea state.
    measured : bool
        True: a MeasuredResponse is accepted too.

    Returns
    -------
    Sea
        ``sea`` itself.

    Raises
    ------
    InputError
        When ``sea`` is not a sea state (or a MeasuredResponse without ``measured``).
    """
    if isinstance(sea, MeasuredResponse) and not measured:
        raise InputError('this filter needs a model sea state (RegularWave, SpectralSea or TabulatedSpectrum): a '
                         'MeasuredResponse (a sea known only by its effect on the ship) runs on the spectral filter')
    if not isinstance(sea, SEA_TYPES):
        raise InputError(f'a sea state must be a RegularWave, SpectralSea or TabulatedSpectrum (or, for the spectral '
                         f'filter, a MeasuredResponse), got {type(sea).__name__}')
    return sea


def rao_frequency(sea: Sea, vessel: Vessel | None) -> float:
    """The frequency (rad/s) at which a filter with one wave frequency evaluates the RAO.

    A regular wave's own, a spectral sea's peak 2 pi / Tp clamped to the vessel's table, a measured response's
    roll peak (clamped to the table when there is a vessel).

    Parameters
    ----------
    sea : Sea
        The sea state.
    vessel : Vessel or None
        The ship (its table clamps the frequency); None: no clamp.

    Returns
    -------
    float
        The frequency, rad/s.
    """
    if isinstance(sea, RegularWave):
        return sea.omega
    if vessel is None:
        return float(sea.omega_peak)
    lo, hi = vessel.omega_range
    return min(max(float(sea.omega_peak), lo), hi)


def wave_amplitude(sea: Sea) -> float:
    """The amplitude (m) of the one wave of a single-frequency filter.

    A regular wave's, Hs / 2 of a spectral sea (its significant amplitude); NaN for a measured response (the
    waves are not known, only the ship's motion).

    Parameters
    ----------
    sea : Sea
        The sea state.

    Returns
    -------
    float
        The wave amplitude, m.
    """
    if isinstance(sea, MeasuredResponse):
        return math.nan
    return sea.amplitude if isinstance(sea, RegularWave) else 0.5 * sea.hs


def check_horizons(horizons: ArrayLike) -> np.ndarray:
    """Forecast horizons as a 1-D float array (a copy) of finite seconds >= 0, else InputError.

    Parameters
    ----------
    horizons : array_like
        Horizons, s (a scalar or 1-D).

    Returns
    -------
    numpy.ndarray
        The horizons, s, 1-D float (a copy).

    Raises
    ------
    InputError
        When they are not 1-D, not finite or negative.
    """
    t = np.array(horizons, dtype=float).reshape(-1) if np.ndim(horizons) <= 1 else None
    if t is None or not np.all(np.isfinite(t)) or np.any(t < 0):
        raise InputError('forecast horizons must be a 1-D array of finite seconds >= 0')
    return t


def propagated_roll_covariance(x: np.ndarray, p: np.ndarray, row: np.ndarray,
                               transition: Callable[[float], tuple[np.ndarray, np.ndarray]],
                               horizons: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """(mean (H,), cov (H, H)) of ``row @ x(h)`` at ``horizons`` (s) for a linear Gaussian model.

    The model is x(t + dt) = Phi(dt) x(t) + w, w ~ N(0, Q(dt)), ``transition(dt) -> (Phi, Q)``, from
    x ~ N(``x``, ``p``).

    Horizons in increasing order u_1 <= u_2 <= ...: x(u_j) = Phi(u_j - u_(j-1)) x(u_(j-1)) + w_j with w_j
    independent of everything before, so Cov(x(u_i), x(u_j)) = Cov(x(u_i), x(u_(j-1))) Phi(u_j - u_(j-1))'
    for i < j, i.e. Phi(u_i) P Phi(u_j)' + Q(u_i) Phi(u_j - u_i)': the noise shared up to min(u_i, u_j),
    propagated. Exact; one transition per distinct gap.

    Parameters
    ----------
    x : numpy.ndarray
        State mean now, shape (n,), SI.
    p : numpy.ndarray
        State covariance now, shape (n, n).
    row : numpy.ndarray
        The linear read-out (roll = ``row @ x``), shape (n,).
    transition : callable
        ``transition(dt) -> (Phi, Q)`` for a step of ``dt`` s.
    horizons : array_like
        Horizons, s, 1-D, finite, >= 0, any order.

    Returns
    -------
    mean : numpy.ndarray
        Mean of ``row @ x`` at each horizon, shape (H,) (rad for roll).
    cov : numpy.ndarray
        Their joint covariance, shape (H, H) (rad^2 for roll).

    Raises
    ------
    InputError
        When the horizons are not 1-D finite seconds >= 0 (through :func:`check_horizons`).
    """
    t = check_horizons(horizons)
    order = np.argsort(t, kind='stable')
    u = t[order]
    n = x.size
    mean_u = np.empty(u.size)
    cov_u = np.empty((u.size, u.size))
    rows = np.empty((u.size, n))          # rows[i] = row' Cov(x(u_i), x(u_now)), i <= now
    m, c, prev = np.array(x, dtype=float), np.array(p, dtype=float), 0.0
    cache = {}
    for j, h in enumerate(u):
        gap = float(h - prev)
        if gap > 0.0:
            if gap not in cache:
                cache[gap] = transition(gap)
            phi, q = cache[gap]
            m = phi @ m
            c = phi @ c @ phi.T + q
            rows[:j] = rows[:j] @ phi.T
        rows[j] = row @ c
        cov_u[:j + 1, j] = rows[:j + 1] @ row
        mean_u[j] = row @ m
        prev = h
    cov_u = np.triu(cov_u) + np.triu(cov_u, 1).T
    inv = np.empty_like(order)
    inv[order] = np.arange(order.size)
    return mean_u[inv], cov_u[np.ix_(inv, inv)]
