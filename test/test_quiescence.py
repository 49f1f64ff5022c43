"""Quiet-window probabilities from a forecast's joint Gaussian (rollyaw_ros/core/quiescence.py) against closed
forms (independent and fully correlated horizons, the geometric wait), brute-force Monte Carlo and scipy's
multivariate normal CDF (Genz), with a roll-rate limit, and its refusals.
"""
import math

import numpy as np
import pytest
from scipy.stats import norm

from rollyaw_ros.core.errors import InputError
from rollyaw_ros.core.quiescence import quiet_probability_genz, quiet_windows, with_rates

LIMIT = math.radians(2.5)


def narrowband(h, sigma_deg=1.5, period=10.0, decay=0.05, mean_deg=3.0):
    """A forecast like a filter's: the mean decays and oscillates, the covariance grows from 0 and is that of a
    narrow-band roll between horizons.
    """
    w = 2 * math.pi / period
    s = math.radians(sigma_deg) * np.sqrt(1 - np.exp(-0.2 * h))
    dh = h[:, None] - h[None, :]
    cov = np.outer(s, s) * np.exp(-decay * np.abs(dh)) * np.cos(w * dh)
    mean = math.radians(mean_deg) * np.exp(-0.05 * h) * np.cos(w * h)
    return mean, cov


def test_independent_horizons_multiply_their_marginals():
    h = np.arange(0.0, 20.5, 1.0)
    sd = np.radians(np.linspace(0.5, 2.0, h.size))
    m = np.radians(np.linspace(1.0, -1.0, h.size))
    q = quiet_windows(h, m, np.diag(sd ** 2), LIMIT, 4.0, samples=8192, seed=1)
    p1 = norm.cdf((LIMIT - m) / sd) - norm.cdf((-LIMIT - m) / sd)
    exact = np.array([np.prod(p1[i:i + 5]) for i in range(q.start_s.size)])
    assert q.start_s.tolist() == h[:h.size - 4].tolist()
    assert np.all(np.abs(q.probability - exact) <= 4 * np.maximum(q.standard_error, 1e-3))


def test_fully_correlated_horizons_are_one_draw():
    h = np.arange(0.0, 10.5, 0.5)
    sd = math.radians(2.0)
    q = quiet_windows(h, np.zeros(h.size), np.full((h.size, h.size), sd ** 2), LIMIT, 5.0, samples=8192)
    exact = 2 * norm.cdf(LIMIT / sd) - 1
    assert np.allclose(q.probability, exact, atol=4 * q.standard_error[0])
    assert q.p_none == pytest.approx(1 - exact, abs=0.02) and q.expected_wait_s == 0.0


def test_narrow_band_forecast_agrees_with_brute_force_monte_carlo_and_genz():
    h = np.arange(0.0, 60.5, 0.5)
    m, c = narrowband(h)
    q = quiet_windows(h, m, c, LIMIT, 10.0, samples=4096, seed=3)
    rng = np.random.default_rng(0)
    w, v = np.linalg.eigh(c)
    x = m + (rng.standard_normal((100_000, h.size)) * np.sqrt(np.clip(w, 0, None))) @ v.T
    quiet = np.abs(x) < LIMIT
    for i in (0, 10, 30, 60, 100):
        e = np.searchsorted(h, h[i] + 10.0 + 1e-9, 'right')
        mc = quiet[:, i:e].all(axis=1).mean()
        se = math.sqrt(max(mc * (1 - mc), 1e-4) / 100_000) + q.standard_error[i]
        assert abs(q.probability[i] - mc) <= 4 * se, i
    assert quiet_probability_genz(h, m, c, LIMIT, 10.0, start=60) == pytest.approx(q.probability[60], abs=0.03)
    # the wait: per path the first quiet start; brute force again
    bad = np.concatenate([np.zeros((x.shape[0], 1), int), np.cumsum(~quiet, axis=1)], axis=1)
    starts = np.flatnonzero(h + 10.0 <= h[-1] + 1e-9)
    ends = np.searchsorted(h, h[starts] + 10.0 + 1e-9, 'right')
    ok = (bad[:, ends] - bad[:, starts]) == 0
    found = ok.any(axis=1)
    assert q.p_none == pytest.approx(1 - found.mean(), abs=0.02)
    assert q.expected_wait_s == pytest.approx(h[starts][np.argmax(ok, axis=1)][found].mean(), rel=0.05)


def test_the_joint_matters_marginals_would_overstate_the_window():
    """A window is quiet only if every point is: with correlated horizons the probability lies between the
    product of the marginals (independent) and the smallest marginal (fully correlated).
    """
    h = np.arange(0.0, 30.5, 0.5)
    m, c = narrowband(h, mean_deg=0.0)
    q = quiet_windows(h, m, c, LIMIT, 10.0, samples=8192)
    sd = np.sqrt(np.diag(c))
    with np.errstate(divide='ignore', invalid='ignore'):
        p1 = np.where(sd > 0, 2 * norm.cdf(LIMIT / np.where(sd > 0, sd, 1)) - 1, 1.0)
    i = 20
    e = np.searchsorted(h, h[i] + 10.0 + 1e-9, 'right')
    assert np.prod(p1[i:e]) - 0.01 < q.probability[i] < p1[i:e].min() + 0.01
    assert q.probability[i] < p1[i:e].min() - 0.05          # far from a marginal: the joint counts


def test_a_roll_rate_limit_uses_the_joint_roll_and_rate_forecast():
    """The joint covariance of roll and roll rate of a random-phase sum of waves, sum a_k cos(w_k t + e_k):
    cov(x1, x2) = sum a^2/2 cos(w dt), cov(x1, x2') = sum a^2 w/2 sin(w dt), cov(x1', x2') = sum a^2 w^2/2 cos(w dt)
    with dt = t1 - t2 (exact, positive semi-definite).
    """
    h = np.arange(0.0, 20.5, 0.5)
    n = h.size
    w = np.linspace(0.5, 0.75, 30)
    a2 = np.full(w.size, 2 * math.radians(1.5) ** 2 / w.size)        # roll std 1.5 deg
    dh = (h[:, None] - h[None, :])[..., None]
    cxx = np.sum(a2 / 2 * np.cos(w * dh), axis=-1)
    cxr = np.sum(a2 * w / 2 * np.sin(w * dh), axis=-1)
    crr = np.sum(a2 * w * w / 2 * np.cos(w * dh), axis=-1)
    big = np.block([[cxx, cxr], [cxr.T, crr]])
    rate_limit = math.radians(1.0)
    q = quiet_windows(h, np.zeros(2 * n), big, LIMIT, 5.0, rate_limit=rate_limit, samples=8192, seed=2)
    roll_only = quiet_windows(h, np.zeros(n), cxx, LIMIT, 5.0, samples=8192, seed=2)
    assert np.all(q.probability <= roll_only.probability + 1e-12)
    assert q.probability[0] < roll_only.probability[0] - 0.05        # the rate limit binds
    g = quiet_probability_genz(h, np.zeros(2 * n), big, LIMIT, 5.0, start=0, rate_limit=rate_limit)
    assert q.probability[0] == pytest.approx(g, abs=4 * q.standard_error[0] + 0.01)
    assert q.rate_limit_rad_per_s == rate_limit and math.isnan(roll_only.rate_limit_rad_per_s)


def test_the_rate_by_differences_of_the_roll_forecast():
    """with_rates on a random-phase wave a cos(w t + e): the central difference over 2 dt is the derivative times
    sin(w dt) / (w dt) (its variance a^2 w^2 / 2 times that squared), uncorrelated with the roll at the same
    horizon; one-sided at the ends; and quiet_windows with a roll-only forecast and a rate limit takes each path's
    differences: the same as the joint Gaussian of with_rates (to the sampling error), the roll-only numbers
    exactly when the rate limit cannot bind, never more.
    """
    h = np.arange(0.0, 20.5, 0.5)
    w, a = 2 * math.pi / 8.0, math.radians(2.0)
    dh = h[:, None] - h[None, :]
    cov = a * a / 2 * np.cos(w * dh)
    mean, joint = with_rates(h, np.zeros(h.size), cov)
    n = h.size
    sinc = math.sin(w * 0.5) / (w * 0.5)
    np.testing.assert_allclose(np.diag(joint)[n + 1:-1], a * a * w * w / 2 * sinc ** 2, rtol=1e-12)
    np.testing.assert_allclose(joint[np.arange(1, n - 1), n + np.arange(1, n - 1)], 0.0, atol=1e-15)
    assert joint[n, n] == pytest.approx(a * a * (1 - math.cos(w * 0.5)) / 0.25, rel=1e-12)      # forward at 0
    np.testing.assert_allclose(joint, joint.T, atol=0)
    x = 0.02 * np.cos(w * h)
    m2, _ = with_rates(h, x, cov)
    np.testing.assert_allclose(m2[n + 1:-1], -0.02 * w * np.sin(w * h[1:-1]) * sinc, rtol=1e-9, atol=1e-15)
    mean_n, cov_n = narrowband(h, sigma_deg=1.0, mean_deg=0.5)
    rate_limit = math.radians(0.5)
    by_paths = quiet_windows(h, mean_n, cov_n, LIMIT, 5.0, rate_limit=rate_limit, samples=8192, seed=3)
    m2, c2 = with_rates(h, mean_n, cov_n)
    by_joint = quiet_windows(h, m2, c2, LIMIT, 5.0, rate_limit=rate_limit, samples=8192, seed=3)
    np.testing.assert_allclose(by_paths.probability, by_joint.probability,
                               atol=float(4 * np.max(by_paths.standard_error) + 0.01))
    roll_only = quiet_windows(h, mean_n, cov_n, LIMIT, 5.0, samples=8192, seed=3)
    loose = quiet_windows(h, mean_n, cov_n, LIMIT, 5.0, rate_limit=10.0, samples=8192, seed=3)
    np.testing.assert_array_equal(loose.probability, roll_only.probability)
    assert np.all(by_paths.probability <= roll_only.probability)
    assert by_paths.probability[0] < roll_only.probability[0] - 0.05 and by_paths.rate_limit_rad_per_s == rate_limit
    with pytest.raises(InputError, match='two strictly increasing'):
        with_rates([1.0], [0.0], [[1.0]])
    with pytest.raises(InputError, match='cov shape'):
        with_rates(h, np.zeros(n), np.eye(n - 1))


def test_the_wait_is_geometric_for_independent_identical_points():
    h = np.arange(0.0, 12.0, 1.0)
    sd = math.radians(2.5)                       # p = P(|x| < sd) = 0.683 at each point
    q = quiet_windows(h, np.zeros(h.size), np.eye(h.size) * sd * sd, LIMIT, 0.0, samples=16384, seed=5)
    p = 2 * norm.cdf(1.0) - 1
    i = np.arange(h.size)
    pi = (1 - p) ** i * p
    assert q.p_none == pytest.approx((1 - p) ** h.size, abs=0.002)
    assert q.expected_wait_s == pytest.approx(np.sum(h * pi) / pi.sum(), abs=0.03)
    assert q.p_quiet_now == pytest.approx(p, abs=0.02)


def test_reproducible_and_refusals():
    h = np.arange(0.0, 10.5, 0.5)
    m, c = narrowband(h)
    a = quiet_windows(h, m, c, LIMIT, 3.0, seed=9)
    b = quiet_windows(h, m, c, LIMIT, 3.0, seed=9)
    assert np.array_equal(a.probability, b.probability)
    too_long = quiet_windows(h, m, c, LIMIT, 30.0)                  # no window fits in 10 s
    assert too_long.start_s.size == 0 and too_long.p_none == 1.0 and math.isnan(too_long.p_quiet_now)
    cases = [((h[::-1], m, c, LIMIT, 3.0), 'increasing'), ((h, m[:-1], c, LIMIT, 3.0), 'mean must have'),
             ((h, m, c + np.triu(np.ones_like(c)), LIMIT, 3.0), 'symmetric'),
             ((h, m, -np.eye(h.size), LIMIT, 3.0), 'positive semi-definite'),
             ((h, m, c, 0.0, 3.0), 'limit'), ((h, m, c, LIMIT, -1.0), 'window'),
             ((h, m * np.nan, c, LIMIT, 3.0), 'finite')]
    for args, match in cases:
        with pytest.raises(InputError, match=match):
            quiet_windows(*args)
    with pytest.raises(InputError, match='samples'):
        quiet_windows(h, m, c, LIMIT, 3.0, samples=3)
    with pytest.raises(InputError, match='rate_limit'):
        quiet_windows(h, np.zeros(2 * h.size), np.eye(2 * h.size), LIMIT, 3.0, rate_limit=-1.0)
