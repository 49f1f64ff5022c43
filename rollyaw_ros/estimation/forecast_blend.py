"""The roll forecast the node publishes: the filter's, blended with the online linear predictor's where they help.

Issues 23 and 26 (docs/kalman.md, "The forecast blend"). The Kalman filter's roll forecast F (on the vessel model
or the data-driven one) and the two forecasts of
:class:`~rollyaw_ros.estimation.linear_predictor.OnlinePredictor` (learnt from the roll alone: the direct
regression L and the iterated Burg AR I) are scored *prequentially*: every ``every_s`` the three forecasts over a
grid of horizons are kept, and once the IMU has reached each target their errors against the measured roll
(block means) update exponentially forgotten moments (time constant ``memory_s``). At each horizon h the
published mean is

    mu + a (F - mu) + b (L - mu) + c (I - mu),   (a, b, c) = argmin E[(y - mu - a (F - mu) - ...)^2], each in [0, 1]

with mu the predictor's mean roll (the heel) and y the measured roll: the least-squares combination of the
forecasts (the IMU noise in y adds variance, no bias; the bounds by the best subset of forecasts).
Where the forecasts are good a + b + c is about 1 (the minimum-variance combination of correlated forecasts);
at long horizons, where none knows much, the sum falls below 1 and shrinks the forecast towards the mean (the
zero forecast about the heel) instead of doing worse than it. The direct fit and the iterated AR differ where
it matters: the iterated one learns faster in an irregular sea, the direct one keeps a regular wave's phase, and
the filter knows the sea before either has learnt. Each horizon is scored as soon as the IMU has passed its
target (the 5 s horizon 25 s before the 30 s one). The weights are ramped in from (1, 0, 0) between
``min_scored`` and twice as many scored origins, so the published forecast is the filter's until the evidence is
there and moves to the blend without a jump. The variance at h is the
filter's own times the blend's scored mean squared error over the filter's claimed variance (the mean squared
standardized error, the noise's share removed, so that the band's coverage, not only its mean width, is what the
scores set): the filter's time variation kept, its level calibrated by what happened, ramped in between
``min_calibrated`` and twice as many scored origins (a variance needs more scores than the weights: measured in
docs/kalman.md) from :data:`CALIBRATION_HORIZON_S` on, and below it from that many times h / 5 s but not before the
weights (forecasts ``every_s`` apart have errors correlated over about their horizon: a 1 s horizon's scores are
nearly independent).
Where the measured error is mostly IMU noise (a regular sea) the level is left alone. Yaw, the state and the
filter's joint covariance (quiet windows) stay the filter's.

Units: times s, roll rad, variances rad^2.
"""
from __future__ import annotations

import math
from bisect import bisect_left
from collections import deque

import numpy as np
from numpy.typing import ArrayLike

from .linear_predictor import LATENCY_S, OnlinePredictor

GRID_S = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0, 25.0, 30.0)   # s, the scored horizons
TAPER_S = LATENCY_S             # s: beyond the last scored horizon the blend tapers to the filter's in this
SCALE_LIMITS = (0.25, 4.0)      # the variance calibration's bounds (dimensionless)
NOISE_SHARE = 0.25              # below this share of the error variance beyond the IMU noise: no calibration
CALIBRATION_HORIZON_S = 5.0     # s: from this horizon on the variance calibration waits for min_calibrated scores
SEA_CHANGE = 0.15               # a told sea whose frequency moves by more than this fraction restarts the blend
MOMENTS = 10                    # the scores' moments: ff, ll, fl, fy, ly, yy, ii, fi, li, iy
SUBSETS = ((0,), (1,), (2,), (0, 1), (0, 2), (1, 2), (0, 1, 2))   # the forecasts' subsets tried (f, l, i)


class ForecastBlend:
    """Prequential scores of the filter's and the linear predictor's (direct, iterated) roll forecasts, and their blend.

    Parameters
    ----------
    noise_var : float
        Variance of one IMU roll sample's noise, rad^2.
    memory_s : float
        Forgetting time constant of the scores, s.
    min_scored : int
        Scored origins per horizon before the weights move from the filter's alone (they are complete at twice
        as many).
    min_calibrated : int
        Scored origins per horizon before the variance calibration starts (complete at twice as many): a mean
        squared error needs more scores than two weights do.
    every_s : float
        Time between kept forecast origins, s.
    predictor : OnlinePredictor or None
        The linear predictor; None: :class:`~rollyaw_ros.estimation.linear_predictor.OnlinePredictor`'s
        defaults with ``horizon_s`` the grid's last horizon.
    grid : tuple of float
        Scored horizons, s, increasing.

    Raises
    ------
    ValueError
        When an option is out of its range.
    """

    def __init__(self, noise_var: float, memory_s: float = 600.0, min_scored: int = 60, every_s: float = 1.0,
                 predictor: OnlinePredictor | None = None, grid: tuple[float, ...] = GRID_S,
                 min_calibrated: int = 120) -> None:
        if not (noise_var >= 0 and memory_s > 0 and 1 <= min_scored <= min_calibrated and every_s > 0 and len(grid)):
            raise ValueError('the blend needs noise_var >= 0, memory_s > 0, 1 <= min_scored <= min_calibrated, '
                             'every_s > 0 and a grid of horizons')
        self.noise_var, self.memory_s, self.min_scored = float(noise_var), float(memory_s), int(min_scored)
        self.min_calibrated = int(min_calibrated)
        # scored origins before each horizon's variance calibration: errors of forecasts every_s apart are
        # correlated over about their horizon, so a horizon h has about n every_s / h independent scores; the
        # full min_calibrated from CALIBRATION_HORIZON_S on, in proportion below it, never before the weights
        share = np.minimum(1.0, np.asarray(grid, dtype=float) / CALIBRATION_HORIZON_S)
        self._calibration_start = np.maximum(self.min_scored, self.min_calibrated * share)
        self.every_s = float(every_s)
        self.grid = np.asarray(grid, dtype=float)
        self._grid = [float(g) for g in self.grid]      # the same, for the per-sample bookkeeping
        # the grid and its tapers: from the filter's alone at 0 s to the first horizon, and after the last
        self._lead = 1 if self.grid[0] > 0.0 else 0
        self._taper_grid = np.concatenate([[0.0] * self._lead, self.grid, [self.grid[-1] + TAPER_S]])
        self.predictor = predictor if predictor is not None else OnlinePredictor(horizon_s=float(self.grid[-1]))
        self.restarts = 0                   # by on_sea: the told sea moved by more than SEA_CHANGE
        self._restarted_to = None           # rad/s: the sea of the latest restart
        self.forget = math.exp(-self.every_s / self.memory_s)
        self.reset()

    def reset(self) -> None:
        """Forget the scores and the predictor's samples."""
        self.predictor.reset()
        n = self.grid.size
        # forgotten sums of the products ff, ll, fl, fy, ly, yy, ii, fi, li, iy of the centred filter forecast f,
        # direct predictor forecast l, iterated AR forecast i and measured roll y (rad^2), and the same over the
        # filter's claimed variance (z: 1)
        self.moments, self.z_moments = np.zeros((MOMENTS, n)), np.zeros((MOMENTS, n))
        self.z_noise = np.zeros(n)          # forgotten sum of 1 / claimed variance, 1/rad^2
        self.weight_sum = np.zeros(n)       # the forgotten count
        self.scored = np.zeros(n, dtype=int)
        # (t, filter means, filter variances, predictor means (direct, iterated), mean roll, horizons scored);
        # bounded: while the IMU is silent nothing is scored, and the oldest origins are dropped
        self.pending: deque = deque(maxlen=int(math.ceil((self.grid[-1] + 120.0) / self.every_s)))
        self._weights = None                # weights() until the next score
        self._tapered = None                # (weights(), then each with its value at the taper's end), for apply
        self._next = -math.inf
        self._due = math.inf                # s: the earliest target of a kept origin not yet scored
        self._sea_omega = None              # rad/s: the told sea's frequency when the scores started (on_sea)

    def on_sea(self, omega: float) -> bool:
        """The filter was told a sea of frequency ``omega``: restart if it moved by more than SEA_CHANGE.

        The scores and the predictor's samples are the old sea's: after a step of the sea state (a new
        dominant frequency told on the wave topics) they would keep trusting a predictor of a sea that is gone
        for as long as the scores' memory, while the filter, told the new sea, is right at once. So a frequency
        more than :data:`SEA_CHANGE` (relative) from the one the scores started with forgets both (:meth:`reset`):
        the filter's forecast is published until the new sea has been scored. Small moves (a sensor's jitter,
        a slowly drifting peak) keep them.

        Parameters
        ----------
        omega : float
            The sea's frequency the filter uses (a regular wave's, a spectrum's peak), rad/s.

        Returns
        -------
        bool
            True when it restarted.
        """
        if not (math.isfinite(omega) and omega > 0):
            return False
        ref = self._sea_omega
        if ref is not None and abs(omega / ref - 1.0) > SEA_CHANGE:
            self.reset()
            self._sea_omega = self._restarted_to = omega
            self.restarts += 1
            return True
        if ref is None:
            self._sea_omega = omega
        return False

    # ------------------------------------------------------------------------------------------ inputs
    def add(self, t: float, roll: float) -> None:
        """An IMU roll sample: to the predictor, then every kept origin whose targets it completed is scored.

        Parameters
        ----------
        t : float
            Sample time, s.
        roll : float
            Roll, rad.
        """
        self.predictor.add(t, roll)
        last = self.predictor.last_centre()
        if not last > self._due:             # a target is measured once a block centre lies beyond it
            return
        grid, n = self._grid, len(self._grid)
        due, picks = math.inf, []
        for entry in self.pending:              # oldest first; each horizon scored once its target is measured
            t0, done = entry[0], entry[-1]
            if done < n and t0 + grid[done] < last:
                reached = bisect_left(grid, last, key=lambda g: t0 + g)     # the horizons with t0 + h < last
                picks += [(entry, i) for i in range(done, reached)]
                entry[-1] = done = reached
            if done < n:
                due = min(due, t0 + grid[done])
        self._score(picks)
        while self.pending and self.pending[0][-1] == n:
            self.pending.popleft()
        self._due = due

    def due(self, t: float) -> bool:
        """Whether an origin should be kept at ``t``.

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        bool
            True every ``every_s``.
        """
        return t >= self._next

    def keep(self, t: float, roll: np.ndarray, roll_var: np.ndarray) -> None:
        """Keep the filter's forecast at the grid's horizons (and the predictor's, made now) to score later.

        Parameters
        ----------
        t : float
            The forecast origin, s.
        roll : numpy.ndarray
            The filter's forecast at :attr:`grid` s ahead, rad.
        roll_var : numpy.ndarray
            Its variances, rad^2.
        """
        self._next = t + self.every_s
        self.pending.append([t, np.array(roll, dtype=float), np.array(roll_var, dtype=float),
                             self._predictions(t, self.grid), self._mean(), 0])
        self._due = min(self._due, t + self.grid[0])

    def _mean(self):
        return float(getattr(self.predictor, 'mean', 0.0))

    def _predictions(self, t, horizons):
        """The predictor's direct and iterated forecasts, (2, horizons) rad; the iterated one is the direct one
        where it has none (a predictor without :meth:`~OnlinePredictor.forecasts`, or no iterated fit).
        """
        if not hasattr(self.predictor, 'forecasts'):
            lin = self.predictor.forecast(t, horizons)
            return np.stack([lin, lin])
        both = self.predictor.forecasts(t, horizons)
        both[1] = np.where(np.isfinite(both[1]), both[1], both[0])
        return both

    def _score(self, picks):
        """Score the (kept origin, grid horizon index) ``picks`` (oldest origin first), each horizon's in order.

        One vectorized update per round of distinct horizons: the k-th pick of a horizon goes to round k, so each
        horizon's moments are forgotten and added to in the order of its origins (usually one round).
        """
        rounds: list[list] = []
        seen = [0] * len(self._grid)
        for entry, i in picks:
            k = seen[i]
            seen[i] += 1
            if k == len(rounds):
                rounds.append([])
            rounds[k].append((entry, i))
        for part in rounds:
            idx = np.array([i for _, i in part])
            f, fv, lin, it, mu, times = (np.array(v, dtype=float) for v in zip(
                *[(e[1][i], e[2][i], e[3][0, i], e[3][1, i], e[4], e[0] + self._grid[i]) for e, i in part]))
            target = self.predictor.values_at(times)
            ok = np.isfinite(target) & np.isfinite(f) & np.isfinite(fv) & np.isfinite(lin)
            fc, lc, ic, yc = (np.where(ok, v - mu, 0.0) for v in (f, lin, it, target))   # it: lin where it has none
            products = np.stack([fc * fc, lc * lc, fc * lc, fc * yc, lc * yc, yc * yc,
                                 ic * ic, fc * ic, lc * ic, ic * yc])
            lam = np.where(ok, self.forget, 1.0)
            inv = np.where(ok, 1.0 / np.maximum(fv, 1e-30), 0.0)
            self.moments[:, idx] = lam * self.moments[:, idx] + products
            self.z_moments[:, idx] = lam * self.z_moments[:, idx] + products * inv
            self.z_noise[idx] = lam * self.z_noise[idx] + inv
            self.weight_sum[idx] = lam * self.weight_sum[idx] + ok
            self.scored[idx] += ok
            self._weights = None

    # ------------------------------------------------------------------------------------------ the blend
    def ramp(self, start: int | np.ndarray | None = None) -> np.ndarray:
        """How far the blend has come in at each grid horizon: 0 before ``start`` scored origins, 1 from twice as many.

        Parameters
        ----------
        start : int, numpy.ndarray or None
            Scored origins where the ramp starts (one, or one per grid horizon); None: ``min_scored`` (the
            weights' ramp; the variance calibration's starts at ``min_calibrated`` from
            :data:`CALIBRATION_HORIZON_S` on, in proportion to the horizon below it, not before ``min_scored``).

        Returns
        -------
        numpy.ndarray
            Dimensionless, in [0, 1].
        """
        return np.clip(self.scored / (self.min_scored if start is None else start) - 1.0, 0.0, 1.0)

    def weights(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The weights of the filter's, the direct and the iterated forecasts, and the variance factor, per horizon.

        At each grid horizon, the ramp included.

        Returns
        -------
        tuple of numpy.ndarray
            (a, b, c, each in [0, 1]; the variance factor in :data:`SCALE_LIMITS`), dimensionless.
        """
        if self._weights is None:
            self._weights = self._compute_weights()
        return self._weights

    @staticmethod
    def _normal_equations(m):
        """(G, c, yy): the forecasts' Gram matrices (n, 3, 3), their products with the roll (n, 3) and yy (n)."""
        ff, ll, fl, fy, ly, yy, ii, fi, li, iy = m
        g = np.stack([np.stack([ff, fl, fi], -1), np.stack([fl, ll, li], -1), np.stack([fi, li, ii], -1)], -2)
        return g, np.stack([fy, ly, iy], -1), yy

    @classmethod
    def _least_squares(cls, m):
        """(a, b, c), each in [0, 1], minimizing E[(y - a f - b l - c i)^2] from the moments (:data:`MOMENTS`).

        Each subset of the three forecasts is solved by least squares and clipped to [0, 1]; the subset whose
        clipped weights leave the least squared error is kept (ties, within 1e-9 relative: the earlier in
        :data:`SUBSETS`, so a repeated forecast takes no weight).
        """
        g, c, yy = cls._normal_equations(m)
        n = yy.size
        best, err = np.zeros((n, 3)), np.full(n, np.inf)
        for subset in SUBSETS:
            idx = list(subset)
            gs, cs = g[:, idx][:, :, idx], c[:, idx]
            # a tiny ridge: two forecasts that are (nearly) proportional share their weight instead of failing
            eps = 1e-9 * np.einsum('nii->n', gs)[:, None, None] / len(idx) + 1e-300
            w = np.zeros((n, 3))
            w[:, idx] = np.clip(np.linalg.solve(gs + eps * np.eye(len(idx)), cs[..., None])[..., 0], 0.0, 1.0)
            e = cls._sse(g, c, yy, w)
            better = e < err * (1.0 - 1e-9)      # a tie (a forecast repeated, as when no iterated AR) keeps the earlier
            best[better], err[better] = w[better], e[better]
        return best[:, 0], best[:, 1], best[:, 2]

    @classmethod
    def _squared_error(cls, m, w):
        """The forgotten sum of (y - w . (f, l, i))^2 from the moments; ``w`` (n, 3) or (3,)."""
        return cls._sse(*cls._normal_equations(m), w)

    @staticmethod
    def _sse(g, c, yy, w):
        """The same from the normal equations (:meth:`_normal_equations`)."""
        w = np.broadcast_to(np.asarray(w, dtype=float), c.shape)
        return yy - 2 * np.einsum('ni,ni->n', w, c) + np.einsum('ni,nij,nj->n', w, g, w)

    def _compute_weights(self):
        ramp = self.ramp()
        a, b, c = self._least_squares(self.moments)
        w = np.stack([(1 - ramp) + ramp * a, ramp * b, ramp * c], -1)
        with np.errstate(invalid='ignore', divide='ignore'):
            n = np.maximum(self.weight_sum, 1e-12)
            blend = self._squared_error(self.moments, w) / n
            noise = self.noise_var * self.predictor.noise_factor
            # the blend's mean squared error over the filter's claimed variance, the noise's share removed
            z = (self._squared_error(self.z_moments, w) - noise * self.z_noise) / n
            scale = np.where(blend - noise > NOISE_SHARE * blend, np.clip(z, *SCALE_LIMITS), 1.0)
        return w[:, 0], w[:, 1], w[:, 2], scale ** self.ramp(self._calibration_start)

    def apply(self, t: float, horizons: ArrayLike, roll: np.ndarray, roll_var: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray]:
        """The published roll forecast at ``horizons`` from the filter's (``roll``, ``roll_var``) there.

        Parameters
        ----------
        t : float
            The forecast origin, s.
        horizons : array_like
            Horizons, s.
        roll : numpy.ndarray
            The filter's forecast, rad.
        roll_var : numpy.ndarray
            Its variances, rad^2.

        Returns
        -------
        tuple of numpy.ndarray
            (roll rad, variance rad^2): the filter's unchanged before the blend starts, at 0 s, from
            :data:`TAPER_S` after the grid's last horizon on (linear between each and the grid) and where the
            predictor cannot forecast.
        """
        hz = np.asarray(horizons, dtype=float)
        roll, roll_var = np.array(roll, dtype=float), np.array(roll_var, dtype=float)
        if not self.scored.max() > self.min_scored:
            return roll, roll_var
        # from the filter's alone at 0 s (its estimate: nothing was scored there) linearly to the first horizon's
        # weights; beyond the last linearly to the filter's alone TAPER_S later (as far as the predictor forecasts:
        # no step in a forecast table longer than the grid)
        grid = self._taper_grid
        if self._tapered is None or self._tapered[0] is not self.weights():
            a, b, c, scale = self.weights()
            lead = self._lead
            self._tapered = (self.weights(), np.r_[[1.0] * lead, a, 1.0], np.r_[[0.0] * lead, b, 0.0],
                             np.r_[[0.0] * lead, c, 0.0], np.r_[[1.0] * lead, scale, 1.0])
        _, a, b, c, scale = self._tapered
        ah, sh = np.interp(hz, grid, a, right=1.0), np.interp(hz, grid, scale, right=1.0)
        bh, ch = np.interp(hz, grid, b, right=0.0), np.interp(hz, grid, c, right=0.0)
        lin, it = self._predictions(t, hz)
        ok = np.isfinite(lin)
        mu = self._mean()
        roll[ok] = mu + ah[ok] * (roll[ok] - mu) + bh[ok] * (lin[ok] - mu) + ch[ok] * (it[ok] - mu)
        roll_var[ok] = roll_var[ok] * sh[ok]
        return roll, roll_var

    def summary(self, horizon: float = 5.0) -> str:
        """One line for the model status: the three weights and the blend's error at ``horizon``.

        Parameters
        ----------
        horizon : float
            The horizon described, s (the nearest grid horizon).

        Returns
        -------
        str
            'at 5 s the filter's forecast x 0.38 + the linear predictor's x 0.30 + the iterated AR's x 0.30: roll
            error 0.91 x the filter's (240 scored)', or why not yet.
        """
        i = int(np.argmin(np.abs(self.grid - horizon)))
        h, n = self.grid[i], int(self.scored[i])
        since = (f'; restarted {self.restarts} x on a step of the sea, the latest to {self._restarted_to:.3g} rad/s'
                 if self.restarts else '')
        if not self.predictor.ready:
            return 'linear predictor learning (no fit yet)' + since
        if n <= self.min_scored:
            return (f'linear predictor scored {n} of {self.min_scored} forecasts at {h:g} s before it blends in'
                    + since)
        a, b, c, _ = self.weights()
        blend = float(self._squared_error(self.moments[:, i:i + 1], [a[i], b[i], c[i]])[0])
        alone = float(self._squared_error(self.moments[:, i:i + 1], [1.0, 0.0, 0.0])[0])
        noise = self.noise_var * self.predictor.noise_factor * self.weight_sum[i]
        ratio = math.sqrt(max(blend - noise, 0.0) / max(alone - noise, 1e-30))
        return (f"at {h:g} s the filter's forecast x {a[i]:.2f} + the linear predictor's x {b[i]:.2f} + the "
                f"iterated AR's x {c[i]:.2f}: "
                f"roll error {ratio:.2f} x the filter's ({n} scored)" + since)
