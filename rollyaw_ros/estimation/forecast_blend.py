"""The roll forecast the node publishes: the filter's, blended with the online linear predictor where it helps.

Issues 23 and 26 (docs/kalman.md, "The forecast blend"). The Kalman filter's roll forecast (on the vessel model or
the data-driven one) and :class:`~rollyaw_ros.estimation.linear_predictor.OnlinePredictor`'s (learnt from the
roll alone) are both scored *prequentially*: every ``every_s`` the two forecasts over a grid of horizons are
kept, and once the IMU has reached each target their errors against the measured roll (block means) update
exponentially forgotten moments (time constant ``memory_s``). At each horizon h the published mean is

    mu + a (F - mu) + b (L - mu),   (a, b) = argmin E[(y - mu - a (F - mu) - b (L - mu))^2], each in [0, 1]

with mu the predictor's mean roll (the heel) and y the measured roll: the least-squares combination of the two
forecasts (the IMU noise in y adds variance, no bias). Where both forecasts are good a + b is about 1 (the
minimum-variance combination of two correlated forecasts); at long horizons, where neither knows much, a + b < 1
shrinks the forecast towards the mean (the zero forecast about the heel) instead of doing worse than it.
Each horizon is scored as soon as the IMU has passed its target (the 5 s horizon 25 s before the 30 s one).
(a, b) are ramped in from (1, 0) between ``min_scored`` and twice as many scored origins, so the published forecast
is the filter's until the evidence is there and moves to the blend without a jump. The variance at h is the
filter's own times the blend's scored mean squared error over the filter's claimed variance (the mean squared
standardized error, the noise's share removed, so that the band's coverage, not only its mean width, is what the
scores set): the filter's time variation kept, its level calibrated by what happened, ramped in between
``min_calibrated`` and twice as many scored origins (a variance needs more scores than two weights: measured in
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


class ForecastBlend:
    """Prequential scores of the filter's and the linear predictor's roll forecasts, and their blend.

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
        self.predictor = predictor if predictor is not None else OnlinePredictor(horizon_s=float(self.grid[-1]))
        self.restarts = 0                   # by on_sea: the told sea moved by more than SEA_CHANGE
        self._restarted_to = None           # rad/s: the sea of the latest restart
        self.forget = math.exp(-self.every_s / self.memory_s)
        self.reset()

    def reset(self) -> None:
        """Forget the scores and the predictor's samples."""
        self.predictor.reset()
        n = self.grid.size
        # forgotten sums of the products ff, ll, fl, fy, ly, yy of the centred filter forecast f, predictor
        # forecast l and measured roll y (rad^2), and the same over the filter's claimed variance (z: 1)
        self.moments, self.z_moments = np.zeros((6, n)), np.zeros((6, n))
        self.z_noise = np.zeros(n)          # forgotten sum of 1 / claimed variance, 1/rad^2
        self.weight_sum = np.zeros(n)       # the forgotten count
        self.scored = np.zeros(n, dtype=int)
        # (t, filter means, filter variances, predictor means, mean roll); bounded: while the IMU is silent
        # nothing is scored, and the oldest origins are dropped
        self.pending: deque = deque(maxlen=int(math.ceil((self.grid[-1] + 120.0) / self.every_s)))
        self._weights = None                # weights() until the next score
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
                             self.predictor.forecast(t, self.grid), self._mean(), 0])
        self._due = min(self._due, t + self.grid[0])

    def _mean(self):
        return float(getattr(self.predictor, 'mean', 0.0))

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
            f, fv, lin, mu, times = (np.array(v, dtype=float) for v in zip(
                *[(e[1][i], e[2][i], e[3][i], e[4], e[0] + self._grid[i]) for e, i in part]))
            target = self.predictor.values_at(times)
            ok = np.isfinite(target) & np.isfinite(f) & np.isfinite(fv) & np.isfinite(lin)
            fc, lc, yc = (np.where(ok, v - mu, 0.0) for v in (f, lin, target))
            products = np.stack([fc * fc, lc * lc, fc * lc, fc * yc, lc * yc, yc * yc])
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

    def weights(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The filter's and the predictor's weights and the variance factor at each grid horizon (ramp included).

        Returns
        -------
        tuple of numpy.ndarray
            (a, b, each in [0, 1]; the variance factor in :data:`SCALE_LIMITS`), dimensionless.
        """
        if self._weights is None:
            self._weights = self._compute_weights()
        return self._weights

    @classmethod
    def _least_squares(cls, m):
        """(a, b), each in [0, 1], minimizing E[(y - a f - b l)^2] from the moments ff, ll, fl, fy, ly, yy."""
        ff, ll, fl, fy, ly, _ = m
        det = ff * ll - fl * fl
        solvable = det > 1e-9 * ff * ll                     # the two forecasts not (nearly) proportional
        with np.errstate(invalid='ignore', divide='ignore'):
            a = np.where(solvable, (fy * ll - ly * fl) / det, -1.0)
            b = np.where(solvable, (ly * ff - fy * fl) / det, -1.0)
            a_alone = np.clip(np.where(ff > 0, fy / ff, 1.0), 0.0, 1.0)      # the best a with b = 0
            b_alone = np.clip(np.where(ll > 0, ly / ll, 0.0), 0.0, 1.0)      # the best b with a = 0
        inside = (a >= 0) & (b >= 0)
        filter_edge = cls._squared_error(m, a_alone, 0.0) <= cls._squared_error(m, 0.0, b_alone)   # else the other
        a = np.where(inside, np.clip(a, 0.0, 1.0), np.where(filter_edge, a_alone, 0.0))
        b = np.where(inside, np.clip(b, 0.0, 1.0), np.where(filter_edge, 0.0, b_alone))
        return a, b

    @staticmethod
    def _squared_error(m, a, b):
        """The forgotten sum of (y - a f - b l)^2 from the moments ff, ll, fl, fy, ly, yy."""
        ff, ll, fl, fy, ly, yy = m
        return yy - 2 * a * fy - 2 * b * ly + a * a * ff + b * b * ll + 2 * a * b * fl

    def _compute_weights(self):
        ramp = self.ramp()
        a, b = self._least_squares(self.moments)
        a = (1 - ramp) + ramp * a
        b = ramp * b
        with np.errstate(invalid='ignore', divide='ignore'):
            n = np.maximum(self.weight_sum, 1e-12)
            blend = self._squared_error(self.moments, a, b) / n
            noise = self.noise_var * self.predictor.noise_factor
            # the blend's mean squared error over the filter's claimed variance, the noise's share removed
            z = (self._squared_error(self.z_moments, a, b) - noise * self.z_noise) / n
            scale = np.where(blend - noise > NOISE_SHARE * blend, np.clip(z, *SCALE_LIMITS), 1.0)
        return a, b, scale ** self.ramp(self._calibration_start)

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
            (roll rad, variance rad^2): the filter's unchanged before the blend starts, from :data:`TAPER_S`
            after the grid's last horizon on (linear between) and where the predictor cannot forecast.
        """
        hz = np.asarray(horizons, dtype=float)
        roll, roll_var = np.array(roll, dtype=float), np.array(roll_var, dtype=float)
        if not self.scored.max() > self.min_scored:
            return roll, roll_var
        a, b, scale = self.weights()
        # below the first horizon its weights; beyond the last linearly to the filter's alone TAPER_S later (as
        # far as the predictor forecasts: no step in a forecast table longer than the grid)
        grid = np.append(self.grid, self.grid[-1] + TAPER_S)
        ah = np.interp(hz, grid, np.append(a, 1.0), right=1.0)
        bh = np.interp(hz, grid, np.append(b, 0.0), right=0.0)
        sh = np.interp(hz, grid, np.append(scale, 1.0), right=1.0)
        lin = self.predictor.forecast(t, hz)
        ok = np.isfinite(lin)
        mu = self._mean()
        roll[ok] = mu + ah[ok] * (roll[ok] - mu) + bh[ok] * (lin[ok] - mu)
        roll_var[ok] = roll_var[ok] * sh[ok]
        return roll, roll_var

    def summary(self, horizon: float = 5.0) -> str:
        """One line for the model status: the two weights and the blend's error at ``horizon``.

        Parameters
        ----------
        horizon : float
            The horizon described, s (the nearest grid horizon).

        Returns
        -------
        str
            'at 5 s the filter's forecast x 0.38 + the linear predictor's x 0.60: roll error 0.91 x the filter's
            (240 scored)', or why not yet.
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
        a, b, _ = self.weights()
        blend = self._squared_error(self.moments[:, i], a[i], b[i])
        alone = self._squared_error(self.moments[:, i], 1.0, 0.0)
        noise = self.noise_var * self.predictor.noise_factor * self.weight_sum[i]
        ratio = math.sqrt(max(blend - noise, 0.0) / max(alone - noise, 1e-30))
        return (f"at {h:g} s the filter's forecast x {a[i]:.2f} + the linear predictor's x {b[i]:.2f}: "
                f"roll error {ratio:.2f} x the filter's ({n} scored)" + since)
