"""A direct linear predictor of roll learnt online from the IMU roll alone (issues 23 and 26; docs/kalman.md).

For a stationary roll y seen in white noise, z = y + v, the least-squares regression of the *noisy* z(t + h) on
the past z is the best linear predictor of y(t + h) (E[v(t + h) | past] = 0; :mod:`rollyaw_ros.analysis.blp`).
:class:`OnlinePredictor` fits that regression on the ship's own recent roll: block means of the IMU roll on a
uniform grid (``step`` = the median sample interval times the whole number of samples nearest 0.25 s: 1 s at
1 Hz, 0.2 s at 10 Hz, 0.25 s at 100 Hz), the last ``history_s`` of blocks as regressors, one coefficient set per
step ahead up to ``horizon_s`` (*direct*: no iterated recursion, which is the best predictor only of an exact
autoregressive process), ridge-regularized, refitted every ``refit_s`` on the last ``window_s``. A forecast at
any horizon interpolates linearly between the steps. Gaps: a run of up to a second of empty blocks is
interpolated, a longer one is a gap (no regression row spans it, and no forecast is made until ``history_s`` of
blocks have come after it).

A forecast's regressors are the means of blocks that end at the *newest sample* (the grid's block length, laid
back from that sample over the raw samples kept), not the grid's last complete blocks: with several samples per
block the grid's newest complete block is up to a block older than the newest sample, a latency that costs a
5 s forecast a few per cent at 10 Hz (docs/kalman.md, *The predictor's latency*). The coefficients are those
fitted on the grid (a stationary roll's statistics do not depend on where the grid starts). Where a block of
that sliding grid holds no sample (a hole, a gap), the grid's own blocks are used, as before.

A second forecast comes from the same regressors (:meth:`OnlinePredictor.forecasts`): Burg's AR(m) of the
training window (:func:`~rollyaw_ros.core.autoregression.burg`), iterated. An iterated AR fits one step ahead,
whose errors are nearly independent, so it learns from a short record faster than the direct fit, whose h-step
errors overlap over h; but it is the best predictor only of an exact autoregression, and through a regular
wave in noise it loses its phase. The blend weighs the two by their scores (docs/kalman.md, *The forecast
blend*). It is fitted when at least :data:`ITERATED_FINITE` of the window's blocks are measured (its recursion
would run through zero-filled holes).

Nothing of the ship enters: the vessel model and the sea state meet it only in
:class:`~rollyaw_ros.estimation.forecast_blend.ForecastBlend`, which scores it against the filter's forecast.
Units: times s, roll rad.
"""
from __future__ import annotations

import math

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from numpy.typing import ArrayLike

from ..core.autoregression import burg, iterated_coefficients

BLOCK_S = 0.25            # s, the block length aimed at (a whole number of samples)
FILL_S = 1.0              # s, the longest run of empty blocks interpolated
RATE_SAMPLES = 20         # intervals measured before the block length is fixed
LATENCY_S = 1.5           # s, the longest time from the newest block's centre to a forecast origin
RAW_SPARE = 16            # raw samples kept beyond the history's nominal count (timing jitter)
ITERATED_FINITE = 0.95    # the iterated AR is fitted when at least this share of the window's blocks is measured


class OnlinePredictor:
    """Direct multi-step least-squares predictor of roll, fitted on a sliding window of the IMU roll.

    A second forecast from the same regressors: the window's Burg AR iterated (:meth:`forecasts`).

    Parameters
    ----------
    history_s : float
        Regressor history, s (16 s: at 1 Hz 16 regressors, at 10 Hz 80).
    window_s : float
        Training window, s.
    refit_s : float
        Time between refits, s.
    ridge : float
        Ridge penalty as a fraction of the mean regressor variance (dimensionless).
    horizon_s : float
        Longest horizon, s (a forecast beyond it is NaN).

    Raises
    ------
    ValueError
        When an option is out of its range.
    """

    def __init__(self, history_s: float = 16.0, window_s: float = 900.0, refit_s: float = 10.0,
                 ridge: float = 1e-4, horizon_s: float = 30.0) -> None:
        if not (history_s > 0 and window_s > history_s + horizon_s and refit_s > 0 and ridge >= 0
                and horizon_s > 0):
            raise ValueError('the predictor needs history_s > 0, horizon_s > 0, window_s > history_s + horizon_s, '
                             'refit_s > 0 and ridge >= 0')
        self.history_s, self.window_s, self.refit_s = float(history_s), float(window_s), float(refit_s)
        self.ridge, self.horizon_s = float(ridge), float(horizon_s)
        self.reset()

    def reset(self) -> None:
        """Forget every sample and the fit."""
        self._first: list[tuple[float, float]] = []   # the first (t, roll) samples, until the block length is fixed
        self.step = math.nan              # s, the block length
        self.per_block = 0                # samples per full block
        self._edge = math.nan             # s, the start of block 0
        self.blocks = np.empty(0)         # block means, rad (NaN: empty), oldest first
        self.first_block = 0              # the index of blocks[0]
        self._cur = -1                    # the block being filled
        self._sum, self._count = 0.0, 0
        self.coef = None                  # (m, H + 1) coefficients at steps 0..H (step 0: the identity)
        self.iterated = None              # (m, H + 1) the same from Burg's one-step AR iterated, or None
        self._both = None                 # (m, 2 H + 2): coef then iterated (iterated: coef where None)
        self.mean = 0.0                   # rad, the training window's mean (the heel)
        self.rows = 0                     # regression rows of the last fit
        self._steps_ahead = None          # cached forecast at steps 0..H from the newest blocks (None: stale)
        self._next_fit = -math.inf
        self._raw = np.empty((3, 0))      # the newest raw samples (t, roll, running sum of roll), columns [0, _raw_n)
        self._raw_n = 0
        self._sliding = None              # cached (forecast at steps 0..H, the newest block's centre) or None

    # ------------------------------------------------------------------------------------------ samples
    @property
    def m(self) -> int:
        """Regressors (blocks of history); 0 before the block length is known."""
        return max(1, int(round(self.history_s / self.step))) if self.step == self.step else 0

    @property
    def steps(self) -> int:
        """Steps ahead fitted (H: ``horizon_s`` and :data:`LATENCY_S` more); 0 before the block length is known."""
        return int(math.ceil((self.horizon_s + LATENCY_S) / self.step)) + 1 if self.step == self.step else 0

    @property
    def window_blocks(self) -> int:
        """Blocks in the training window (``window_s``); 0 before the block length is known."""
        return int(math.ceil(self.window_s / self.step)) if self.step == self.step else 0

    @property
    def ready(self) -> bool:
        """A fit exists."""
        return self.coef is not None

    def add(self, t: float, roll: float) -> None:
        """One IMU roll sample (non-finite values and times before the last block are ignored).

        Parameters
        ----------
        t : float
            Sample time, s.
        roll : float
            Roll, rad.
        """
        if not (math.isfinite(t) and math.isfinite(roll)):
            return
        if self.step != self.step:
            self._learn_rate(t, roll)
            return
        b = int(math.floor((t - self._edge) / self.step))
        if b < self._cur:
            return                                          # out of order: dropped
        self._keep_raw(t, roll)
        if b > self._cur:
            self._close(b)
        self._sum += roll
        self._count += 1
        if self._count >= self.per_block:
            self._close(b + 1)
        self._maybe_fit(t)

    def _keep_raw(self, t, roll):
        n, raw = self._raw_n, self._raw
        if n and t <= raw[0, n - 1]:
            return                                          # not after the newest: its block has it, the slide not
        if n == raw.shape[1]:
            keep = (self.m + 1) * self.per_block + RAW_SPARE
            if n < 2 * keep:
                raw = self._raw = np.concatenate([raw, np.empty((3, 2 * keep - n))], axis=1)
            else:                                           # full: the newest ``keep`` to the front, sums rebased
                raw[:, :keep] = raw[:, n - keep:n]
                raw[2, :keep] -= raw[2, 0] - raw[1, 0]
                n = keep
        raw[0, n], raw[1, n] = t, roll
        raw[2, n] = roll + (raw[2, n - 1] if n else 0.0)
        self._raw_n = n + 1
        self._sliding = None

    def _learn_rate(self, t, roll):
        if self._first and t <= self._first[-1][0]:
            return
        self._first.append((t, roll))
        if len(self._first) <= RATE_SAMPLES:
            return
        ts = np.array([p[0] for p in self._first])
        dt = float(np.median(np.diff(ts)))
        self.per_block = max(1, int(round(BLOCK_S / dt)))
        self.step = self.per_block * dt
        self._edge = ts[0] - 0.5 * dt                       # samples sit in the middle of their share of a block
        first, self._first = self._first, []
        for tk, rk in first:
            self.add(tk, rk)

    def _close(self, upto):
        """Finish the block being filled and open block ``upto`` (empty blocks between them: NaN or filled)."""
        if self._cur >= 0 and self._count:
            self._append(self._cur, self._sum / self._count)
        self._cur = upto
        self._sum, self._count = 0.0, 0

    def _append(self, b, value):
        end = self.first_block + self.blocks.size
        if not self.blocks.size:
            self.first_block, end = b, b
        if b < end:                                          # the block closed early was reopened: keep one
            return
        gap = b - end
        keep = self.window_blocks + self.m + self.steps
        if gap >= keep:                                      # a gap longer than all that is kept: start again
            self.blocks, self.first_block, gap = np.empty(0), b, 0
        if gap:
            fill = np.full(gap, math.nan)
            last = self.blocks[-1] if self.blocks.size else math.nan
            if gap * self.step <= FILL_S + 1e-9 and math.isfinite(last) and math.isfinite(value):
                fill = last + (value - last) * np.arange(1, gap + 1) / (gap + 1)
            self.blocks = np.concatenate([self.blocks, fill])
        self.blocks = np.append(self.blocks, value)
        self._steps_ahead = None
        if self.blocks.size > keep + 256:
            cut = self.blocks.size - keep
            self.blocks = self.blocks[cut:]
            self.first_block += cut

    # ------------------------------------------------------------------------------------------ the fit
    def _maybe_fit(self, t):
        if t < self._next_fit:
            return
        self._next_fit = t + self.refit_s
        self.fit()

    def fit(self) -> bool:
        """Refit on the last ``window_s`` of blocks; False (the last fit kept) with too few rows.

        Returns
        -------
        bool
            A new fit was made.
        """
        m, h = self.m, self.steps
        y = self.blocks[-self.window_blocks:] if m else np.empty(0)
        if y.size < m + h + 2 * m:
            return False
        finite = np.isfinite(y)
        mean = float(np.mean(y[finite])) if finite.any() else 0.0
        yc = np.where(finite, y - mean, 0.0)
        win = sliding_window_view(yc, m + h)                 # rows: m regressors then h targets, oldest first
        good = sliding_window_view(finite, m + h).all(axis=1)
        if good.sum() < 2 * m:
            return False
        win = win[good]
        phi = win[:, m - 1::-1]                              # newest first
        targets = win[:, m:]
        g = phi.T @ phi
        lam = self.ridge * float(np.trace(g)) / m
        if not lam > 1e-30 * m:                              # a constant roll (a frozen or quantized IMU):
            coef = np.zeros((m, h))                          # the mean is the forecast
        else:
            coef = np.linalg.solve(g + lam * np.eye(m), phi.T @ targets)
        ident = np.zeros((m, 1))
        ident[0, 0] = 1.0
        self.coef = np.concatenate([ident, coef], axis=1)
        if finite.mean() >= ITERATED_FINITE:              # Burg's AR(m) on the window, iterated; the holes as the mean
            a = np.zeros(m + 1)
            fitted = burg(yc, m)[0]
            a[:fitted.size] = fitted
            self.iterated = iterated_coefficients(a, h)
        else:
            self.iterated = None
        self._both = np.concatenate([self.coef, self.coef if self.iterated is None else self.iterated], axis=1)
        self.mean, self.rows = mean, int(good.sum())
        self._steps_ahead = self._sliding = None
        return True

    # ------------------------------------------------------------------------------------------ forecasts
    def last_centre(self) -> float:
        """The time of the newest complete block's centre, s (NaN: none).

        Returns
        -------
        float
            s.
        """
        if not self.blocks.size:
            return math.nan
        return self._edge + (self.first_block + self.blocks.size - 0.5) * self.step

    def forecast(self, t: float, horizons: ArrayLike) -> np.ndarray:
        """Predicted roll at ``t + horizons`` from the blocks complete at ``t`` (the direct fit).

        Parameters
        ----------
        t : float
            The forecast origin, s.
        horizons : array_like
            Horizons, s.

        Returns
        -------
        numpy.ndarray
            rad, one per horizon; NaN where the predictor cannot forecast (no fit yet, a gap in the last
            ``history_s``, more than ``horizon_s`` + :data:`LATENCY_S` after the newest block's centre).
        """
        return self.forecasts(t, horizons)[0]

    def forecasts(self, t: float, horizons: ArrayLike) -> np.ndarray:
        """The direct fit's and the iterated AR's predicted roll at ``t + horizons``, from the same regressors.

        Parameters
        ----------
        t : float
            The forecast origin, s.
        horizons : array_like
            Horizons, s.

        Returns
        -------
        numpy.ndarray
            rad, shape (2, horizons): the direct fit's (:meth:`forecast`), then the iterated AR's (the direct
            fit's where no iterated AR was fitted: a window with more than 5 % of its blocks empty); NaN where the
            predictor cannot forecast.
        """
        hz = np.asarray(horizons, dtype=float)
        out = np.full((2,) + hz.shape, math.nan)
        if self.coef is None or self.blocks.size < self.m:
            return out
        f, centre = self._slide()
        if f is None:                                      # a hole in the sliding blocks: the grid's
            f, centre = self._steps_ahead, self.last_centre()
            if f is None:
                x = self.blocks[-1:-self.m - 1:-1] - self.mean
                f = self._steps_ahead = x @ self._both     # NaN throughout after a gap in the history
        if not np.isfinite(f[0]):
            return out
        ahead = (t + hz - centre) / self.step
        ok = (ahead >= 0) & (ahead <= self.steps)
        grid = np.arange(self.steps + 1)
        for k, part in enumerate((f[:self.steps + 1], f[self.steps + 1:])):
            out[k][ok] = np.interp(ahead[ok], grid, part) + self.mean
        return out

    def _slide(self):
        """(forecast at steps 0..H, the newest block's centre, s) from blocks ending at the newest sample; (None,
        None) when one of them is empty or the raw samples kept do not reach back over them.
        """
        if self._sliding is None:
            self._sliding = (None, None)
            n, m = self._raw_n, self.m
            if n:
                t, total = self._raw[0, :n], self._raw[2, :n]
                half = 0.5 * self.step / self.per_block            # a sample sits mid-share, as on the grid
                edges = t[-1] + half - self.step * np.arange(m, -1, -1)      # oldest first, m + 1 edges
                cut = np.searchsorted(t, edges, side='right')
                counts = np.diff(cut)
                if t[0] <= edges[0] and counts.all():            # every sample after the oldest edge kept
                    x = (np.diff(total[cut - 1]) / counts)[::-1] - self.mean      # block means, newest first
                    self._sliding = (x @ self._both, float(edges[-1] - 0.5 * self.step))
        return self._sliding

    def values_at(self, times: ArrayLike) -> np.ndarray:
        """The block means interpolated at ``times`` (NaN outside the blocks or next to an empty one).

        Parameters
        ----------
        times : array_like
            Times, s.

        Returns
        -------
        numpy.ndarray
            rad.
        """
        tt = np.asarray(times, dtype=float)
        if not self.blocks.size:
            return np.full(tt.shape, math.nan)
        pos = (tt - self._edge) / self.step - 0.5 - self.first_block
        lo = np.floor(pos).astype(int)
        ok = (lo >= 0) & (lo + 1 < self.blocks.size)
        out = np.full(tt.shape, math.nan)
        frac = pos[ok] - lo[ok]
        out[ok] = (1 - frac) * self.blocks[lo[ok]] + frac * self.blocks[lo[ok] + 1]
        return out

    @property
    def noise_factor(self) -> float:
        """The variance of a block mean's noise over one sample's (1 / samples per block; 1 before known)."""
        return 1.0 / self.per_block if self.per_block else 1.0
