"""The roll-yaw forecast as the node publishes it (docs/kalman.md, "The forecast blend").

The filter's forecast -- the filter in use's, or the model arbiter's shadow's where its scores say it forecasts
this ship better (:meth:`.model_arbiter.ModelArbiter.published_forecast`) -- with its roll blended with the
linear predictor learnt online from the IMU roll (:class:`~rollyaw_ros.estimation.forecast_blend.ForecastBlend`,
``forecast_blend_window``; 0: off). :class:`PublishedForecast` holds the blend and the published rows' buffer;
:class:`~.rollyaw_core.RollYawCore` feeds it the IMU roll and the sea's frequency and asks it for the rows at
its ticks, the forecast at any horizons, and the joint Gaussian the quiet windows are computed from.
"""
from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from ..estimation.forecast_blend import ForecastBlend
from . import parameters as P

if TYPE_CHECKING:
    from ..estimation.estimator import Estimator
    from .model_arbiter import ModelArbiter
    from .runner import FilterRunner

FORECAST_FIELDS = ('t_offset_s', 'roll_rad', 'roll_var_rad2', 'yaw_rad', 'yaw_var_rad2')


class PublishedForecast:
    """The published forecast of the filter ``runner`` for the node's parameters ``values``.

    Parameters
    ----------
    values : mapping
        The node's parameters (``forecast_horizon``, ``forecast_step``, ``forecast_blend_window``,
        ``roll_sigma``), read when :meth:`configure` and :meth:`new_blend` are called.
    runner : FilterRunner
        The filter in use.
    arbiter : callable
        () -> the model arbiter, or None (it is rebuilt when its parameters change).

    Attributes
    ----------
    blend : ForecastBlend or None
        The roll blend (None: ``forecast_blend_window`` 0).
    rows : numpy.ndarray
        The published rows (:data:`FORECAST_FIELDS` columns: s, rad, rad^2, rad, rad^2), reused by every tick.
    """

    def __init__(self, values: Mapping[str, Any], runner: FilterRunner,
                 arbiter: Callable[[], ModelArbiter | None]) -> None:
        self.values, self.runner, self._arbiter = values, runner, arbiter
        self.blend = None
        self.new_blend()
        self.configure()

    def new_blend(self) -> None:
        """A new blend for ``forecast_blend_window`` (None when 0): what it learnt is dropped."""
        window = self.values['forecast_blend_window']
        self.blend = ForecastBlend(self.values['roll_sigma'] ** 2, memory_s=window) if window > 0 else None

    def configure(self) -> None:
        """The rows' buffer for ``forecast_horizon`` and ``forecast_step``."""
        step = self.values['forecast_step']
        rows = P.forecast_rows(self.values['forecast_horizon'], step)
        self.rows = np.zeros((rows, len(FORECAST_FIELDS)))
        self.rows[:, 0] = step * np.arange(1, rows + 1)

    def keep(self, t: float) -> None:
        """At a tick ``t`` s: the blend keeps the filter's forecast of this origin when one is due.

        Parameters
        ----------
        t : float
            The time now, s.
        """
        blend = self.blend
        if blend is not None and blend.due(t):
            blend.keep(t, *self.filter_forecast(t, 'forecast_at', blend.grid)[:2])

    def fill(self, t: float) -> np.ndarray:
        """The published rows at ``t`` s (the buffer :attr:`rows`, filled in place).

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        numpy.ndarray
            :attr:`rows`.
        """
        buf = self.rows
        if len(buf):
            buf[:, 1], buf[:, 2], buf[:, 3], buf[:, 4] = self.filter_forecast(t, 'forecast',
                                                                              self.values['forecast_step'], len(buf))
            if self.blend is not None:
                buf[:, 1], buf[:, 2] = self.blend.apply(t, buf[:, 0], buf[:, 1], buf[:, 2])
        return buf

    def at(self, t: float, horizons: np.ndarray) -> tuple[np.ndarray, ...]:
        """(roll, roll_var, yaw, yaw_var) at ``horizons`` s ahead of ``t``, the roll blended.

        Parameters
        ----------
        t : float
            The time now, s.
        horizons : numpy.ndarray
            Horizons, s.

        Returns
        -------
        tuple of numpy.ndarray
            rad, rad^2 (the yaw the full heading).
        """
        roll, roll_var, yaw, yaw_var = self.filter_forecast(t, 'forecast_at', horizons)
        if self.blend is not None:
            roll, roll_var = self.blend.apply(t, horizons, roll, roll_var)
        return roll, roll_var, yaw, yaw_var

    def joint(self, t: float, horizons: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(mean rad (H,), covariance rad^2 (H, H)) of the published roll forecast at ``horizons``.

        The joint Gaussian of the filter the published forecast is made of (:meth:`filter_forecast`'s) with the
        blend's mean and, at each horizon, the blend's calibrated variance: the filter's correlations between
        horizons kept (the blend has none of its own), its covariance scaled by D C D, D the square roots of the
        blend's variance factors. Without the blend the filter's.

        Parameters
        ----------
        t : float
            The time now, s.
        horizons : numpy.ndarray
            Horizons, s.

        Returns
        -------
        tuple of numpy.ndarray
            The mean (rad) and the covariance (rad^2).
        """
        out = self._shadow(t, lambda shadow: shadow.forecast_covariance(horizons))
        mean, cov = out if out is not None else self.runner.estimator.forecast_covariance(horizons)
        if self.blend is None:
            return mean, cov
        var = np.diag(cov).copy()
        roll, roll_var = self.blend.apply(t, horizons, mean, var)
        with np.errstate(invalid='ignore', divide='ignore'):
            d = np.sqrt(np.where(var > 0, roll_var / var, 1.0))
        return roll, cov * np.outer(d, d)

    def filter_forecast(self, t: float, how: str, *args: object) -> tuple[np.ndarray, ...]:
        """The filter forecast the published one is made of, before the blend.

        The filter in use's (``runner.forecast`` or ``runner.forecast_at``), or the arbiter's shadow's where its
        scores say it forecasts this ship better.

        Parameters
        ----------
        t : float
            The time now, s.
        how : str
            'forecast' (args: step s, rows) or 'forecast_at' (args: horizons s).
        *args : object
            As ``how`` takes them.

        Returns
        -------
        tuple of numpy.ndarray
            (roll, roll_var, yaw, yaw_var): rad, rad^2.
        """
        out = self._shadow(t, lambda shadow: getattr(shadow, how)(*args))
        return out if out is not None else getattr(self.runner, how)(t, *args)

    def _shadow(self, t: float, call: Callable[[Estimator], tuple]) -> tuple | None:
        """``call(shadow)`` when the published roll forecast is the arbiter's shadow's, else None."""
        arb = self._arbiter()
        if arb is None:
            return None
        return arb.published_forecast(t, 'data' if self.runner.measured else 'vessel', call)
