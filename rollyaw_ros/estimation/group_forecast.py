"""Forecast operators of a linear Gaussian model: the rows of Phi(h) and the diagonal of Q(h) that carry the
state's mean and covariance h seconds ahead, for a grid of horizons, cached per grid.
"""
from __future__ import annotations

from collections.abc import Sequence
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike

from .group_state_space import shared_discretize


class ForecastOperators:
    """Cached forecast operators ``ops(horizons) -> (g, qd)`` of a continuous linear Gaussian model.

    For the continuous model ``a`` with process-noise PSD diagonal ``q_diag``: ``g[i]`` the ``rows`` of
    Phi(horizons[i]) (shape (len(rows), n)), ``qd[i]`` Q(horizons[i]) at those rows' diagonal.
    The forecast mean is ``g @ x`` and its variance ``((g @ P) * g).sum(-1) + qd``.

    A uniform grid h, 2h, ... (optionally starting at 0) uses powers of the one-step transition,
    Phi(kh) = Phi(h)^k, Q(kh) = Phi(h) Q((k-1)h) Phi(h)' + Q(h): exact, and one matrix exponential per grid
    instead of one per horizon. The last ``maxsize`` grids are kept.

    Parameters
    ----------
    a : array_like
        Continuous system matrix, shape (n, n), 1/s (state in its own units, SI).
    q_diag : array_like
        Diagonal of the continuous process-noise power spectral density, shape (n,), (state unit)^2/s.
    rows : sequence of int
        The state rows the forecast reads (for example roll angle and yaw angle).
    maxsize : int
        How many horizon grids to keep cached.
    """

    def __init__(self, a: ArrayLike, q_diag: ArrayLike, rows: Sequence[int], maxsize: int = 4) -> None:
        self._a = np.ascontiguousarray(a, dtype=float)
        self._q = np.asarray(q_diag, dtype=float)
        self._rows = list(rows)
        self._cached = lru_cache(maxsize=maxsize)(self._build)

    def __call__(self, horizons: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """The operators at ``horizons``.

        Parameters
        ----------
        horizons : array_like
            Forecast horizons, s, shape (H,); a uniform grid h, 2h, ... (optionally from 0) is the fast path.

        Returns
        -------
        g : numpy.ndarray
            Rows of Phi(h), shape (H, len(rows), n), read-only.
        qd : numpy.ndarray
            Q(h) at those rows' diagonal, shape (H, len(rows)), (state unit)^2, read-only.
        """
        horizons = np.ascontiguousarray(horizons, dtype=float)
        return self._cached(horizons.tobytes())

    def _build(self, key):
        horizons = np.frombuffer(key)
        n, rows = self._a.shape[0], self._rows
        g = np.empty((horizons.size, len(rows), n))
        qd = np.empty((horizons.size, len(rows)))
        start = 1 if horizons.size and horizons[0] == 0.0 else 0
        step = horizons[start] if horizons.size > start else 0.0
        uniform = step > 0 and np.allclose(horizons[start:], step * np.arange(1, horizons.size - start + 1),
                                           rtol=0, atol=1e-12 * max(1.0, horizons[-1]))
        if uniform:
            phi, q = shared_discretize(self._a, self._q, float(step))
            power, acc = np.eye(n), np.zeros((n, n))
            if start:
                g[0], qd[0] = power[rows], 0.0
            for i in range(start, horizons.size):
                power, acc = phi @ power, phi @ acc @ phi.T + q
                g[i], qd[i] = power[rows], acc[rows, rows]
        else:
            for i, h in enumerate(horizons):
                phi, q = shared_discretize(self._a, self._q, float(h))
                g[i], qd[i] = phi[rows], q[rows, rows]
        g.flags.writeable = qd.flags.writeable = False
        return g, qd
