"""Read-only views of :class:`~rollyaw_ros.estimation.spectral_filter.SpectralFilter`: roll, yaw, rates and their
variances as linear functions of the state (roll = b + sum c_k; yaw about the mean heading = sum u_k; a
phasor's rate is d/dt (c + i s) = (-a beta + i w)(c + i s)), a mixin on the filter's state.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..core.angles import wrap_angle

if TYPE_CHECKING:
    from .waveband import Bank

BIAS, HEADING, TURN = 0, 1, 2


class Readout:
    """Properties of the spectral filter (see the module docstring)."""

    @property
    def roll(self) -> float:
        """The roll estimate, rad: heel plus the wave components."""
        return float(self._x[BIAS] + self._x[self._c].sum())

    @property
    def roll_var(self) -> float:
        """Variance of the roll estimate, rad^2."""
        h = self._H[0]
        return float(h @ self._P @ h)

    @property
    def roll_rate(self) -> float:
        """The roll rate estimate, rad/s."""
        return float(self._w @ (-self._x[self._s]) - self._alpha * self._bank.beta @ self._x[self._c])

    @property
    def roll_rate_var(self) -> float:
        """Variance of the roll rate estimate, (rad/s)^2."""
        h = np.zeros(self._n)
        h[self._c] = -self._alpha * self._bank.beta
        h[self._s] = -self._w
        return float(h @ self._P @ h)

    @property
    def yaw(self) -> float:
        """Yaw about the mean heading (rad): the wave-frequency yaw."""
        return float(self._x[self._u].sum())

    @property
    def yaw_var(self) -> float:
        """Variance of the yaw about the mean heading, rad^2."""
        return float(self._P[np.ix_(self._u, self._u)].sum())

    @property
    def yaw_rate(self) -> float:
        """The yaw rate estimate, rad/s: the turn rate plus the wave-frequency yaw rate."""
        return float(self._x[TURN] + self._w @ (-self._x[self._vv])
                     - self._alpha * self._bank.beta @ self._x[self._u])

    @property
    def yaw_rate_var(self) -> float:
        """Variance of the yaw rate estimate, (rad/s)^2."""
        h = np.zeros(self._n)
        h[TURN] = 1.0
        h[self._u] = -self._alpha * self._bank.beta
        h[self._vv] = -self._w
        return float(h @ self._P @ h)

    def orientation(self) -> tuple[float, float, np.ndarray]:
        """(roll rad, full-heading offset from the reference rad, their 2x2 covariance rad^2)."""
        h = self._H
        return float(h[0] @ self._x), float(h[1] @ self._x), h @ self._P @ h.T

    def rate_covariance(self) -> np.ndarray:
        """The 2x2 covariance of (roll rate, yaw rate), (rad/s)^2."""
        a = np.zeros((2, self._n))
        a[0, self._c] = -self._alpha * self._bank.beta
        a[0, self._s] = -self._w
        a[1, TURN] = 1.0
        a[1, self._u] = -self._alpha * self._bank.beta
        a[1, self._vv] = -self._w
        return a @ self._P @ a.T

    @property
    def heading(self) -> float:
        """The mean heading, rad, wrapped to (-pi, pi]; NaN before the first heading fix."""
        if self._yaw_ref is None:
            return math.nan
        return float(wrap_angle(self._yaw_ref + self._x[HEADING]))

    @property
    def heading_var(self) -> float:
        """Variance of the mean heading, rad^2."""
        return float(self._P[HEADING, HEADING])

    @property
    def heel(self) -> float:
        """The roll bias (static heel), rad."""
        return float(self._x[BIAS])

    @property
    def yaw_reference(self) -> float | None:
        """The heading the state's heading offset is measured from, rad; None before the first fix."""
        return self._yaw_ref

    @property
    def x(self) -> np.ndarray:
        """A copy of the state vector (rad, rad/s; :mod:`~rollyaw_ros.estimation.spectral_filter`)."""
        return self._x.copy()

    @property
    def P(self) -> np.ndarray:
        """A copy of the state covariance (state units squared)."""
        return self._P.copy()

    @property
    def bank(self) -> Bank:
        """The wave components the filter runs on."""
        return self._bank

    @property
    def adaptation(self) -> tuple[float, float, np.ndarray]:
        """(roll noise scale, yaw noise scale, adapted component roll variances rad^2)."""
        return self._alpha, self._alpha_y, self._v.copy()

