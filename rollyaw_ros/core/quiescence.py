"""Quiet windows from a forecast's joint distribution (issue 25, item 3: the mathematics; docs/parametric_roll.md).

Helicopter landing, boat launch and recovery and crane lifts need a period of ``window`` seconds in which
|roll| (and optionally |roll rate|) stays below a limit (NATO STANAG 4154 quotes roll 2.5 deg; users set
their own). Given a Gaussian forecast of roll on a horizon grid h_0 < h_1 < ... < h_{H-1} (s after now) with
mean m (H,) and *joint* covariance C (H, H) -- the correlation between horizons is what makes a window quiet
or not; per-horizon marginals cannot tell -- :func:`quiet_windows` gives

* for each start s = h_i whose window [h_i, h_i + window] lies inside the grid, the probability that every
  grid point in the window is quiet: P(|x(h_j)| < limit for all h_i <= h_j <= h_i + window);
* the distribution of the wait until the first quiet window (the first start whose window is quiet, on the
  grid): its mean and median given that one starts within the grid, and the probability that none does.

With a roll-rate limit the forecast is the joint one of roll and roll rate: ``mean`` (2H,) and ``cov``
(2H, 2H) ordered [roll(h_0..h_{H-1}), rate(h_0..h_{H-1})]; :func:`with_rates` makes it from a roll forecast
alone (the rate by differences of the roll on the grid).

Method: ``samples`` paths of the Gaussian, x = m + L z with L from the covariance (Cholesky, or the
eigen-decomposition with the negative eigenvalues of a rounding-noisy covariance set to 0) and z from a
scrambled Sobol sequence mapped through the normal quantile (randomized quasi-Monte Carlo, seeded, so a
result is reproducible); every path is checked at every grid point at once and the windows by cumulative
sums (vectorized). The standard error of a probability p is at most sqrt(p (1 - p) / samples) (plain Monte
Carlo's; quasi-Monte Carlo is usually better) and is returned. The condition is checked at the grid points
only: a grid step of a tenth of the roll period or less keeps the excursions between points small.
Estimation-independent: any forecaster's (mean, joint covariance) will do. SI: s, rad, rad/s.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike
from scipy.special import ndtri

from .errors import InputError

MAX_HORIZONS = 4096
MAX_SAMPLES = 1 << 20


@dataclass(frozen=True)
class QuietWindows:
    """The result of :func:`quiet_windows` (SI).

    ``start_s`` (M,) window starts on the grid whose window fits inside it; ``probability`` (M,) that the
    window starting there is quiet; ``standard_error`` (M,) of those probabilities; ``p_quiet_now`` the
    first of them (the window starting at the first horizon); ``p_none`` the probability that no window
    within the grid is quiet; ``expected_wait_s`` the mean wait until the first quiet window given there is
    one (NaN if no sampled path has one), ``median_wait_s`` the median wait over all paths (inf when more than
    half have none); ``samples`` the number of sampled paths.

    Attributes
    ----------
    start_s : numpy.ndarray
        (M,) window starts on the horizon grid whose window fits inside it, s after now.
    probability : numpy.ndarray
        (M,) probability that the window starting there is quiet (dimensionless).
    standard_error : numpy.ndarray
        (M,) standard error of those probabilities, sqrt(p (1 - p) / samples) (dimensionless).
    p_quiet_now : float
        Probability that the window starting at the first horizon is quiet (NaN when no window fits).
    p_none : float
        Probability that no window within the grid is quiet.
    expected_wait_s : float
        Mean wait from the first horizon to the first quiet window given there is one, s (NaN: none sampled).
    median_wait_s : float
        Median wait over all paths, s (inf when more than half have none).
    samples : int
        Number of sampled paths.
    window_s : float
        The window length asked, s.
    limit_rad : float
        The limit on |roll|, rad.
    rate_limit_rad_per_s : float
        The limit on |roll rate|, rad/s (NaN: no rate limit).
    """

    start_s: np.ndarray
    probability: np.ndarray
    standard_error: np.ndarray
    p_quiet_now: float
    p_none: float
    expected_wait_s: float
    median_wait_s: float
    samples: int
    window_s: float
    limit_rad: float
    rate_limit_rad_per_s: float

    def columns(self) -> dict[str, np.ndarray]:
        """Per-start columns with units in their names (a table or CSV): ``start_s``, ``p_quiet``, ``p_quiet_se``."""
        return {'start_s': self.start_s, 'p_quiet': self.probability, 'p_quiet_se': self.standard_error}


def _check(horizons, mean, cov, limit, window, rate_limit, samples):
    h = np.asarray(horizons, dtype=float)
    if h.ndim != 1 or not 1 <= h.size <= MAX_HORIZONS:
        raise InputError(f'horizons must be a 1-D grid of 1 to {MAX_HORIZONS} values (s)')
    if not np.all(np.isfinite(h)) or np.any(np.diff(h) <= 0):
        raise InputError('horizons must be finite and strictly increasing (s)')
    n = h.size * (2 if rate_limit is not None else 1)
    m = np.asarray(mean, dtype=float).reshape(-1)
    c = np.asarray(cov, dtype=float)
    if rate_limit is not None and m.size == h.size and h.size >= 2:
        n = h.size                                   # roll only: the rate by differences of the paths
    if m.size != n or c.shape != (n, n):
        raise InputError(f'mean must have {n} values and cov shape ({n}, {n}) for {h.size} horizons'
                         + (' with roll and roll rate' if rate_limit is not None else '') +
                         f'; got {m.size} and {c.shape}')
    if not (np.all(np.isfinite(m)) and np.all(np.isfinite(c))):
        raise InputError('mean and cov must be finite')
    if not np.allclose(c, c.T, rtol=1e-8, atol=1e-12 * max(1.0, float(np.abs(c).max()))):
        raise InputError('cov must be symmetric')
    if not (isinstance(limit, (int, float)) and math.isfinite(limit) and limit > 0):
        raise InputError(f'limit must be a finite number > 0 rad, got {limit!r}')
    if not (isinstance(window, (int, float)) and math.isfinite(window) and window >= 0):
        raise InputError(f'window must be a finite number >= 0 s, got {window!r}')
    if rate_limit is not None and not (isinstance(rate_limit, (int, float)) and math.isfinite(rate_limit)
                                       and rate_limit > 0):
        raise InputError(f'rate_limit must be a finite number > 0 rad/s, got {rate_limit!r}')
    if not (isinstance(samples, (int, np.integer)) and 16 <= samples <= MAX_SAMPLES):
        raise InputError(f'samples must be a whole number in [16, {MAX_SAMPLES}], got {samples!r}')
    return h, m, c


def factor(cov: ArrayLike) -> np.ndarray:
    """A matrix L with L L^T = cov.

    Cholesky; for a semi-definite or rounding-noisy cov the symmetric square root with negative eigenvalues
    set to 0.

    Parameters
    ----------
    cov : array_like
        (n, n) symmetric covariance, in the squared units of the variables (rad^2, rad^2/s^2, rad^2/s).

    Returns
    -------
    numpy.ndarray
        (n, n) factor L, in the units of the variables (lower-triangular when Cholesky succeeds).

    Raises
    ------
    InputError
        For a clearly indefinite cov (an eigenvalue below -1e-8 of the largest magnitude).
    """
    c = np.asarray(cov, dtype=float)
    try:
        return np.linalg.cholesky(c)
    except np.linalg.LinAlgError:
        pass
    w, v = np.linalg.eigh(0.5 * (c + c.T))
    scale = max(float(np.abs(w).max()), 1e-300)
    if w.min() < -1e-8 * scale:
        raise InputError(f'cov is not positive semi-definite (eigenvalue {w.min():.3g} against {scale:.3g})')
    return v * np.sqrt(np.clip(w, 0.0, None))


@lru_cache(maxsize=8)
def _normal_points(n, samples, seed):
    """(samples, n) standard normal quasi-random points (scrambled Sobol through the normal quantile), kept
    for the next call with the same sizes and seed (a node asks every tick); read-only.
    """
    from scipy.stats import qmc  # here, not at import: scipy.stats costs the node's start-up 0.3-0.4 s
    u = qmc.Sobol(d=n, scramble=True, seed=seed).random(samples)
    z = ndtri(np.clip(u, 1e-12, 1.0 - 1e-12))
    z.setflags(write=False)
    return z


def gaussian_paths(mean: ArrayLike, cov: ArrayLike, samples: int, seed: int = 0) -> np.ndarray:
    """(samples, n) draws of N(mean, cov) by scrambled Sobol points through the normal quantile (seeded).

    Parameters
    ----------
    mean : array_like
        (n,) mean, in the units of the variables (rad, rad/s).
    cov : array_like
        (n, n) covariance, in their squared units; factored by :func:`factor`.
    samples : int
        Number of paths (a power of two keeps the Sobol sequence balanced).
    seed : int
        Seed of the scrambling (the same seed gives the same paths).

    Returns
    -------
    numpy.ndarray
        (samples, n) paths, in the units of ``mean``.

    Raises
    ------
    InputError
        From :func:`factor`, for a clearly indefinite ``cov``.
    """
    m = np.asarray(mean, dtype=float).reshape(-1)
    low = factor(cov)
    return m + _normal_points(m.size, int(samples), int(seed)) @ low.T


def _differences(h):
    """(lo, hi, span) of the rate at each grid point: (x[hi] - x[lo]) / span, central inside, one-sided at the ends."""
    rows = np.arange(h.size)
    lo, hi = np.maximum(rows - 1, 0), np.minimum(rows + 1, h.size - 1)
    return lo, hi, h[hi] - h[lo]


def with_rates(horizons: ArrayLike, mean: ArrayLike, cov: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """The joint Gaussian of roll and roll rate from a roll forecast's, the rate by differences on the grid.

    The rate at h_j is the roll's central difference (x(h_(j+1)) - x(h_(j-1))) / (h_(j+1) - h_(j-1)), one-sided
    at the grid's two ends: a linear map D of the roll path, so the rate's mean is D m, the joint covariance
    [[C, C D'], [D C, D C D']] and every correlation between roll and rate at any two horizons comes with it.
    It is the rate averaged over two grid steps: for a roll of frequency w the difference over 2 dt is the
    derivative times sin(w dt) / (w dt) (at dt 0.5 s: 0.98 for a 10 s roll period, 0.94 for 5 s). A forecaster's
    own rate (a state's derivative) can be given to :func:`quiet_windows` directly instead.

    Parameters
    ----------
    horizons : array_like
        (H,) strictly increasing horizons, s (at least two).
    mean : array_like
        (H,) the roll forecast's mean, rad.
    cov : array_like
        (H, H) its joint covariance, rad^2.

    Returns
    -------
    mean : numpy.ndarray
        (2H,) [roll (rad), roll rate (rad/s)].
    cov : numpy.ndarray
        (2H, 2H) in that order (rad^2, rad^2/s, rad^2/s^2).

    Raises
    ------
    InputError
        For fewer than two horizons, a grid that is not strictly increasing, or shapes that do not match.
    """
    h = np.asarray(horizons, dtype=float).reshape(-1)
    m = np.asarray(mean, dtype=float).reshape(-1)
    c = np.asarray(cov, dtype=float)
    if h.size < 2 or not np.all(np.diff(h) > 0):
        raise InputError('a roll rate from the roll forecast needs at least two strictly increasing horizons (s)')
    if m.size != h.size or c.shape != (h.size, h.size):
        raise InputError(f'mean must have {h.size} values and cov shape ({h.size}, {h.size}); got {m.size} and '
                         f'{c.shape}')
    n = h.size
    lo, hi, span = _differences(h)
    d = np.zeros((n, n))
    rows = np.arange(n)
    d[rows, hi] = 1.0 / span
    d[rows, lo] -= 1.0 / span
    dc = d @ c
    joint = np.block([[c, dc.T], [dc, dc @ d.T]])
    return np.concatenate([m, d @ m]), 0.5 * (joint + joint.T)


def quiet_windows(horizons: ArrayLike, mean: ArrayLike, cov: ArrayLike, limit: float, window: float,
                  rate_limit: float | None = None, samples: int = 4096, seed: int = 0) -> QuietWindows:
    """P(quiet over [s, s + window]) for every start s on ``horizons`` and the wait to the first quiet window.

    From the forecast's joint Gaussian (see the module docstring). ``limit`` rad on |roll|, ``rate_limit``
    rad/s on |roll rate| (optional: then ``mean``/``cov`` include the rate), ``window`` s.

    Parameters
    ----------
    horizons : array_like
        (H,) strictly increasing forecast horizons, s after now (1 to :data:`MAX_HORIZONS`).
    mean : array_like
        (H,) forecast roll mean, rad; with ``rate_limit`` (2H,) [roll (rad), roll rate (rad/s)], or (H,) roll
        only: then each path's rate is its differences on the grid (:func:`with_rates`' map, H >= 2).
    cov : array_like
        (H, H) joint covariance of the roll forecast, rad^2; (2H, 2H) in the order of a (2H,) ``mean``
        (rad^2, rad^2/s, rad^2/s^2).
    limit : float
        Limit on |roll|, rad (> 0).
    window : float
        Length of the quiet window, s (>= 0).
    rate_limit : float or None
        Limit on |roll rate|, rad/s (> 0); None: roll only.
    samples : int
        Number of quasi-Monte Carlo paths, in [16, :data:`MAX_SAMPLES`].
    seed : int
        Seed of the scrambled Sobol sequence.

    Returns
    -------
    QuietWindows
        The probability per start (s), its standard error and the wait to the first quiet window (s).

    Raises
    ------
    InputError
        For a bad grid, shapes, non-finite or asymmetric values, limits or sample count, or a clearly
        indefinite covariance (one line, no values echoed but the offending scalar).
    """
    h, m, c = _check(horizons, mean, cov, limit, window, rate_limit, samples)
    x = gaussian_paths(m, c, int(samples), seed)
    hn = h.size
    if rate_limit is not None and m.size == hn:           # roll only: each path's rate by its differences
        lo, hi, span = _differences(h)
        x = np.concatenate([x, (x[:, hi] - x[:, lo]) / span], axis=1)
    quiet = np.abs(x[:, :hn]) < limit
    if rate_limit is not None:
        quiet &= np.abs(x[:, hn:]) < rate_limit
    ends = np.searchsorted(h, h + window * (1.0 + 1e-12) + 1e-12, side='right') - 1   # last point in the window
    fits = h + window <= h[-1] * (1.0 + 1e-12) + 1e-12
    starts = np.flatnonzero(fits)
    bad = np.concatenate([np.zeros((x.shape[0], 1), int), np.cumsum(~quiet, axis=1)], axis=1)
    ok = (bad[:, ends[starts] + 1] - bad[:, starts]) == 0                 # (samples, M)
    p = ok.mean(axis=0)
    se = np.sqrt(p * (1.0 - p) / x.shape[0])
    if starts.size:
        any_ok = ok.any(axis=1)
        first = np.argmax(ok, axis=1)
        wait = np.where(any_ok, h[starts][first] - h[0], np.inf)
        p_none = float(1.0 - any_ok.mean())
        expected = float(wait[any_ok].mean()) if any_ok.any() else math.nan
        median = float(np.median(wait))
    else:
        p_none, expected, median = 1.0, math.nan, math.inf
    return QuietWindows(start_s=h[starts], probability=p, standard_error=se,
                        p_quiet_now=float(p[0]) if p.size and starts[0] == 0 else math.nan, p_none=p_none,
                        expected_wait_s=expected, median_wait_s=median, samples=int(x.shape[0]),
                        window_s=float(window), limit_rad=float(limit),
                        rate_limit_rad_per_s=float(rate_limit) if rate_limit is not None else math.nan)


def quiet_probability_genz(horizons: ArrayLike, mean: ArrayLike, cov: ArrayLike, limit: float, window: float,
                           start: int = 0, rate_limit: float | None = None, seed: int = 0, abseps: float = 1e-3,
                           points_per_dimension: int = 2000) -> float:
    """P(quiet over the window starting at grid point ``start``) by scipy's multivariate normal CDF.

    Over the box |x_j| < limit (Genz's quasi-random integration, to ``abseps``): an independent cross-check of
    :func:`quiet_windows`, one start at a time (slow beyond a few tens of points).

    Parameters
    ----------
    horizons, mean, cov, limit, window, rate_limit : see :func:`quiet_windows`
        Horizons (s), forecast mean (rad, rad/s) and joint covariance, limits (rad, rad/s), window (s).
    start : int
        Index of the window's first grid point.
    seed : int
        Seed of the integration's random generator.
    abseps : float
        Absolute error tolerance of the probability (dimensionless).
    points_per_dimension : int
        Integrand evaluations per dimension of the box (the budget is this times its dimension).

    Returns
    -------
    float
        Probability that every grid point of the window is quiet (dimensionless).

    Raises
    ------
    InputError
        For the inputs :func:`quiet_windows` refuses.
    """
    from scipy.stats import multivariate_normal
    h, m, c = _check(horizons, mean, cov, limit, window, rate_limit, 4096)
    hn = h.size
    end = int(np.searchsorted(h, h[start] + window * (1.0 + 1e-12) + 1e-12, side='right'))
    idx = np.arange(start, end)
    lim = np.full(idx.size, float(limit))
    if rate_limit is not None:
        idx = np.concatenate([idx, idx + hn])
        lim = np.concatenate([lim, np.full(end - start, float(rate_limit))])
    sub_m, sub_c = m[idx], c[np.ix_(idx, idx)]
    return float(multivariate_normal.cdf(lim, mean=sub_m, cov=sub_c, allow_singular=True, lower_limit=-lim,
                                         maxpts=points_per_dimension * idx.size, abseps=abseps, releps=0.0,
                                         rng=np.random.default_rng(seed)))
