"""Quiet windows in the application core (issue 25 item 3; docs/parametric_roll.md, *Quiet windows*).

Every ``quiescence_period`` s (at a tick) :class:`QuietFlow` takes the **joint** Gaussian of the published roll
forecast over the next ``quiescence_horizon`` s on a grid of :data:`GRID_STEP_S` (the core's: the filter's
``Estimator.forecast_covariance`` with the forecast blend's mean and variances) and turns it into
(:func:`rollyaw_ros.core.quiescence.quiet_windows`):

* for every start s on the grid whose window fits, the probability that |roll| stays below
  ``quiescence_roll_limit`` over [s, s + ``quiescence_window``] (and, with ``quiescence_roll_rate_limit`` > 0,
  |roll rate| below it: each path's rate by differences on the grid);
* ``quiescent_probability``: that probability for the window starting now; ``quiescent_wait_s``: the expected
  wait until the first quiet window, given one starts within the horizon (NaN if none is likely to), and the
  probability that none does.

:class:`ForecastSkill` estimates, online, the longest horizon at which the forecast still beats the zero
forecast: each evaluation's forecast mean is kept for ``quiescence_horizon`` s and scored at every later
evaluation against the latest IMU roll (at the exact lag, grouped in bins of :data:`SKILL_BIN_S`); the
squared errors of the forecast and of zero are averaged with a forgetting time of :data:`SKILL_TIME_S` per
bin. The trustworthy horizon is the end of the run of bins from the first on in which the forecast's mean
squared error is below zero's, each with at least :data:`SKILL_MIN_COUNT` scored forecasts (NaN before).
The IMU roll carries its noise: it adds the same variance to both errors, which does not change which one is
smaller, only how many scored forecasts it takes to tell.
"""
from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from ..core.quiescence import quiet_windows
from .levels import OK, STALE
from .status import Status

GRID_STEP_S = 0.5        # s: the forecast grid the windows are checked on (a tenth of a 5 s roll period)
SAMPLES = 1024           # quasi-Monte Carlo paths (a probability's standard error <= 0.016)
SKILL_BIN_S = 1.0        # s: horizon bins of the online skill
SKILL_TIME_S = 1200.0    # s: forgetting time of the online skill
SKILL_MIN_COUNT = 30     # scored forecasts a bin needs before it counts
QUIESCENCE_FIELDS = ('t_offset_s', 'quiescent_probability', 'quiescent_probability_se', 'quiescent_wait_s',
                     'no_quiet_window_probability', 'trustworthy_horizon_s')


class ForecastSkill:
    """The online mean squared errors of the forecast and of zero per horizon bin (module docstring).

    Parameters
    ----------
    horizon : float
        The longest lag scored, s (``quiescence_horizon``).
    """

    def __init__(self, horizon: float) -> None:
        self.horizon = float(horizon)
        n = int(math.floor(self.horizon / SKILL_BIN_S + 1e-9))
        self.bins = SKILL_BIN_S * np.arange(1, n + 1)       # bin centres, s
        self.err_fc = np.zeros(n)
        self.err_zero = np.zeros(n)
        self.count = np.zeros(n)
        self._kept = deque()                                 # (origin s, mean rad (H,)) on self._grid
        self._grid = None
        self._t = None

    def keep(self, t: float, grid: np.ndarray, mean: np.ndarray) -> None:
        """Keep the forecast mean (rad) on ``grid`` (s after ``t``, increasing) made at ``t`` s, to be scored later.

        A forecast on another grid than the kept ones' replaces them.

        Parameters
        ----------
        t : float
            The forecast's origin, s.
        grid : numpy.ndarray
            Lags after ``t``, s, increasing.
        mean : numpy.ndarray
            The forecast roll mean on ``grid``, rad.
        """
        grid = np.asarray(grid, dtype=float)
        if self._grid is None or self._grid.shape != grid.shape or not np.array_equal(self._grid, grid):
            self._grid = grid.copy()
            self._kept.clear()
        self._kept.append((float(t), np.array(mean, dtype=float)))

    def score(self, t: float, roll: float) -> None:
        """Score the kept forecasts against ``roll`` (rad) measured at ``t`` s.

        Parameters
        ----------
        t : float
            Measurement time, s.
        roll : float
            Measured roll, rad (not finite: ignored).
        """
        if not math.isfinite(roll) or not self.bins.size:
            return
        while self._kept and t - self._kept[0][0] > self.horizon + 0.5 * SKILL_BIN_S:
            self._kept.popleft()
        if self._t is not None and t > self._t:
            forget = math.exp(-(t - self._t) / SKILL_TIME_S)
            self.err_fc *= forget
            self.err_zero *= forget
            self.count *= forget
        self._t = t if self._t is None else max(self._t, t)
        if not self._kept:
            return
        grid = self._grid
        lag = t - np.array([origin for origin, _ in self._kept])
        k = np.rint(lag / SKILL_BIN_S).astype(int) - 1
        use = (k >= 0) & (k < self.bins.size) & (lag >= grid[0]) & (lag <= grid[-1])
        if not use.any():
            return
        means = np.stack([mean for (_, mean), u in zip(self._kept, use) if u])
        lag, k = lag[use], k[use]
        j = np.clip(np.searchsorted(grid, lag), 1, grid.size - 1) if grid.size > 1 else np.zeros(lag.size, int)
        if grid.size > 1:                                    # linear between the grid points around the lag
            f = (lag - grid[j - 1]) / (grid[j] - grid[j - 1])
            rows = np.arange(lag.size)
            value = means[rows, j - 1] * (1.0 - f) + means[rows, j] * f
        else:
            value = means[:, 0]
        np.add.at(self.err_fc, k, (value - roll) ** 2)
        np.add.at(self.err_zero, k, roll * roll)
        np.add.at(self.count, k, 1.0)

    def trustworthy_horizon(self) -> float:
        """The longest horizon (s) up to which the forecast beats zero in every bin, NaN before enough data."""
        ready = self.count >= SKILL_MIN_COUNT
        if not self.bins.size or not ready[0]:
            return math.nan
        good = ready & (self.err_fc < self.err_zero)
        if not good[0]:
            return 0.0
        bad = np.flatnonzero(~good)
        return float(self.bins[bad[0] - 1] if bad.size else self.bins[-1])

    def ratios(self) -> np.ndarray:
        """RMS error of the forecast over zero's per bin (NaN where a bin has too few scored forecasts)."""
        ok = (self.count >= SKILL_MIN_COUNT) & (self.err_zero > 0)
        out = np.full(self.bins.size, math.nan)
        out[ok] = np.sqrt(self.err_fc[ok] / self.err_zero[ok])
        return out


class QuietFlow:
    """Quiet-window probabilities of the running filter's forecast at the parameters ``p`` (module docstring).

    Parameters
    ----------
    p : mapping
        The node's parameters (``quiescence_roll_limit`` rad, ``quiescence_roll_rate_limit`` rad/s;
        ``quiescence_window``, ``quiescence_horizon``,
        ``quiescence_period`` s), read at every call.
    """

    def __init__(self, p: Mapping[str, Any]) -> None:
        self.p = p
        self.configure()

    def configure(self) -> None:
        """(Re)start at the current parameter values (the skill's history is kept when the horizon stays)."""
        p = self.p
        self.grid = GRID_STEP_S * np.arange(int(math.floor(p['quiescence_horizon'] / GRID_STEP_S + 1e-9)) + 1)
        if getattr(self, 'skill', None) is None or self.skill.horizon != p['quiescence_horizon']:
            self.skill = ForecastSkill(p['quiescence_horizon'])
        self.latest = None            # core.quiescence.QuietWindows of the last evaluation
        self.latest_t = None
        self._next = -math.inf
        self.last_error = ''

    def due(self, t: float) -> bool:
        """True when an evaluation is due at ``t`` s (``quiescence_period`` 0: never).

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        bool
            Whether to :meth:`update` now.
        """
        return self.p['quiescence_period'] > 0 and t >= self._next

    def update(self, t: float, forecast_covariance: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
               measured: tuple[float, float] | None = None) -> np.ndarray | None:
        """Evaluate at ``t`` s from ``forecast_covariance(horizons) -> (mean, cov)``, the published forecast's.

        At ``t``; ``measured`` (time s, roll rad) the latest IMU roll, which scores the
        kept forecasts first. Returns the table rows (:data:`QUIESCENCE_FIELDS`) or None if the evaluation
        failed (the reason in ``last_error``).

        Parameters
        ----------
        t : float
            The time now, s.
        forecast_covariance : callable
            Horizons (s, shape (H,)) -> (roll mean rad (H,), covariance rad^2 (H, H)).
        measured : tuple of float, optional
            (time s, roll rad) of the latest IMU roll.

        Returns
        -------
        numpy.ndarray or None
            Shape (starts, len(QUIESCENCE_FIELDS)), or None on failure.
        """
        p = self.p
        self._next = t + p['quiescence_period']
        if measured is not None:
            self.skill.score(*measured)
        try:
            mean, cov = forecast_covariance(self.grid)
            q = quiet_windows(self.grid, mean, cov, p['quiescence_roll_limit'], p['quiescence_window'],
                              rate_limit=p['quiescence_roll_rate_limit'] or None, samples=SAMPLES, seed=0)
        except Exception as exc:  # noqa: BLE001 - a failed evaluation is reported, the node runs on
            self.last_error = f'{type(exc).__name__}: {exc}'[:200]
            self.latest = None
            return None
        self.skill.keep(t, self.grid, mean)
        self.latest, self.latest_t = q, t
        self.last_error = ''
        return self.rows()

    def clear(self) -> None:
        """No forecast to evaluate (the filter stopped): the probabilities are unknown."""
        self.latest = self.latest_t = None

    @property
    def probability(self) -> float:
        """P(|roll| < limit over the next window), NaN without an evaluation."""
        q = self.latest
        return q.p_quiet_now if q is not None else math.nan

    @property
    def wait_s(self) -> float:
        """Expected wait (s) until the first quiet window given one starts within the horizon; NaN if none."""
        q = self.latest
        return q.expected_wait_s if q is not None else math.nan

    def rows(self) -> np.ndarray:
        """The table: one row per window start (:data:`QUIESCENCE_FIELDS`; the last three the same in each)."""
        q = self.latest
        n = q.start_s.size
        return np.column_stack([q.start_s, q.probability, q.standard_error, np.full(n, q.expected_wait_s),
                                np.full(n, q.p_none), np.full(n, self.skill.trustworthy_horizon())])

    def status(self, t: float) -> Status:
        """The ``quiescence`` :class:`~.status.Status` at ``t`` s.

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        Status
            STALE when off or without an evaluation, else OK with the probabilities and waits (rad, s).
        """
        p = self.p
        values = (('roll_limit_rad', p['quiescence_roll_limit']),
                  ('roll_rate_limit_rad_per_s', p['quiescence_roll_rate_limit']), ('window_s', p['quiescence_window']),
                  ('horizon_s', p['quiescence_horizon']))
        horizon = self.skill.trustworthy_horizon()
        beats = (f'the forecast beats zero up to {horizon:g} s' if math.isfinite(horizon)
                 else 'the forecast skill is not measured yet')
        if p['quiescence_period'] <= 0:
            return Status(STALE, 'quiet windows off (quiescence_period 0)', values)
        q = self.latest
        if q is None:
            why = self.last_error or 'no forecast yet'
            return Status(STALE, f'no quiet-window probability: {why}', values)
        wait = (f'expected wait for a quiet window {q.expected_wait_s:.1f} s' if math.isfinite(q.expected_wait_s)
                else f'no quiet window expected within {p["quiescence_horizon"]:g} s')
        lim = math.degrees(p['quiescence_roll_limit'])
        rate = math.degrees(p['quiescence_roll_rate_limit'])
        rate = f' and |roll rate| < {rate:.3g} deg/s' if rate > 0 else ''
        msg = (f'P(|roll| < {lim:.3g} deg{rate} for the next {p["quiescence_window"]:g} s) {q.p_quiet_now:.2f}; {wait} '
               f'(P none {q.p_none:.2f}); {beats}')
        return Status(OK, msg, values + (('quiescent_probability', q.p_quiet_now),
                                         ('quiescent_wait_s', q.expected_wait_s),
                                         ('no_quiet_window_probability', q.p_none),
                                         ('trustworthy_horizon_s', horizon), ('age_s', t - self.latest_t)))
