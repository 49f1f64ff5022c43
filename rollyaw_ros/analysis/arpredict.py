"""A model-free baseline for kf-eval: an autoregressive predictor of roll fitted online on the measured roll.

AR(p) with an intercept (the heel) on the IMU roll decimated to ``step`` s, fitted by recursive least squares
with exponential forgetting (time constant ``memory`` s), vectorized over Monte Carlo runs. A forecast
iterates the fitted recursion forward from the latest ``p`` samples (no measurements after the origin).
Nothing of the ship model enters: it is the "learn the roll from the roll" baseline the filter must beat.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


class OnlineAR:
    """An online AR baseline per run: recursive least squares with forgetting on decimated roll samples.

    Parameters
    ----------
    runs : int
        Independent runs.
    order : int
        AR order, decimated samples.
    memory : float
        Forgetting time constant, s.
    step : float
        Decimation step, s.
    delta : float
        Initial inverse covariance scale of the recursive least squares.
    """

    def __init__(self, runs: int, order: int = 16, memory: float = 120.0, step: float = 0.5, delta: float = 1e2
                 ) -> None:
        self.p, self.step = int(order), float(step)
        self.lam = float(np.exp(-step / memory))
        self.theta = np.zeros((runs, self.p + 1))
        self.cov = np.broadcast_to(np.eye(self.p + 1) * delta, (runs, self.p + 1, self.p + 1)).copy()
        self.hist = np.zeros((runs, self.p))      # newest first
        self.count = 0

    def _regressor(self):
        return np.concatenate([self.hist, np.ones((self.hist.shape[0], 1))], axis=1)

    def add(self, y: np.ndarray) -> None:
        """Take one decimated sample per run.

        Parameters
        ----------
        y : numpy.ndarray
            Roll, rad, shape (runs,).
        """
        if self.count >= self.p:
            phi = self._regressor()
            pphi = np.einsum('nij,nj->ni', self.cov, phi)
            gain = pphi / (self.lam + np.einsum('ni,ni->n', phi, pphi))[:, None]
            err = y - np.einsum('ni,ni->n', phi, self.theta)
            self.theta += gain * err[:, None]
            self.cov = (self.cov - gain[:, :, None] * pphi[:, None, :]) / self.lam
        self.hist = np.concatenate([y[:, None], self.hist[:, :-1]], axis=1)
        self.count += 1

    def forecast(self, steps: int) -> np.ndarray:
        """Predicted roll at 0, 1, ..., steps decimation steps ahead (0: the last sample).

        Parameters
        ----------
        steps : int
            Decimation steps ahead.

        Returns
        -------
        numpy.ndarray
            (runs, steps + 1), rad.
        """
        hist = self.hist.copy()
        out = np.empty((hist.shape[0], steps + 1))
        out[:, 0] = hist[:, 0]
        a, c = self.theta[:, :-1], self.theta[:, -1]
        for k in range(1, steps + 1):
            y = np.einsum('ni,ni->n', hist, a) + c
            out[:, k] = y
            hist = np.concatenate([y[:, None], hist[:, :-1]], axis=1)
        return out


def forecasts_at(measured: np.ndarray, rate: float, origins: np.ndarray, horizons: ArrayLike, step: float = 0.5
                 ) -> np.ndarray:
    """The AR baseline as kf-eval scores it: :class:`OnlineAR` on ``measured`` decimated to about ``step``.

    Parameters
    ----------
    measured : numpy.ndarray
        (K+1, runs) roll samples, rad.
    rate : float
        Sample rate, Hz.
    origins : numpy.ndarray
        Sample indices of the forecasts, increasing.
    horizons : array_like
        Horizons, s.
    step : float
        Decimation step, s.

    Returns
    -------
    numpy.ndarray
        (len(origins), len(horizons), runs) forecasts, rad; NaN at origins off the decimated grid.
    """
    dec = max(1, int(round(step * rate)))
    ar = OnlineAR(measured.shape[1], step=dec / rate)
    hstep = np.round(np.asarray(horizons, dtype=float) * rate / dec).astype(int)
    out = np.full((len(origins), hstep.size, measured.shape[1]), np.nan)
    j = 0
    for k in range(int(origins[-1]) + 1 if len(origins) else 0):
        if k % dec == 0:
            ar.add(measured[k])
        if j < len(origins) and origins[j] == k:
            if k % dec == 0:
                out[j] = ar.forecast(int(hstep.max()))[:, hstep].T
            j += 1
    return out
