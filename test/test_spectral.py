"""The spectral filter (issue 12): exact closed-form discretization, forecast = prediction, tracking on the
independent truth simulator (seeded, seconds), heel, lock-out handled by covariance inflation, bounded
adaptation, sea switches that keep the estimate.
"""
import math

import numpy as np
import pytest

from rollyaw_ros.analysis.scenarios import told_sea
from rollyaw_ros.core.seastate import RegularWave, SpectralSea
from rollyaw_ros.estimation.estimator import Estimator
from rollyaw_ros.estimation.filter_config import SpectralFilterConfig
from rollyaw_ros.estimation.group_state_space import discretize
from rollyaw_ros.estimation.spectral_filter import SpectralFilter
from rollyaw_ros.truth.rk4_truth import Scenario, simulate

SIG = math.radians(0.5)


def continuous(f):
    """The continuous (A, Qc) of the filter as written in the module docstring, built independently."""
    n = f.x.size
    a = np.zeros((n, n))
    a[1, 2] = 1.0
    alpha, alpha_y, v = f.adaptation
    b = f.bank
    for k in range(b.size):
        for j in (3 + 4 * k, 5 + 4 * k):
            a[j, j] = a[j + 1, j + 1] = -alpha * b.beta[k]
            a[j, j + 1], a[j + 1, j] = -b.omega[k], b.omega[k]
    return a


def test_closed_form_transition_equals_van_loan(vessel):
    cfg = SpectralFilterConfig(yaw_freedom=0.5)
    f = SpectralFilter(vessel, SpectralSea(2.0, 8.0), config=cfg)
    for dt in (0.05, 0.7):
        phi, q = f.transition(dt)
        a = continuous(f)
        np.testing.assert_allclose(phi, discretize(a, np.zeros(a.shape[0]), dt)[0], atol=1e-12)
        # Q of a component block: Sigma (1 - e^{-2 beta dt}) equals the Lyapunov integral with Qc = 2 beta Sigma
        k = 0
        sl = slice(3, 7)
        beta = f.bank.beta[k]
        sigma = q[sl, sl] / (1 - math.exp(-2 * beta * dt))
        ak = a[sl, sl]
        t = np.linspace(0, dt, 2001)
        integrand = [(e := np.real(__import__('scipy.linalg', fromlist=['expm']).expm(ak * s))) @ (2 * beta * sigma)
                     @ e.T for s in t]
        np.testing.assert_allclose(np.trapezoid(integrand, t, axis=0), q[sl, sl], rtol=1e-6, atol=1e-14)
        assert q[0, 0] == pytest.approx(cfg.heel_psd * dt)


def test_forecast_is_the_prediction_and_has_no_side_effects(vessel):
    f = SpectralFilter(vessel, SpectralSea(2.0, 7.0))
    rng = np.random.default_rng(1)
    for k in range(50):
        f.predict(0.1)
        f.update(0.05 * math.sin(0.9 * 0.1 * k) + SIG * rng.standard_normal(), 0.3)
    x, p = f.x, f.P
    fc = f.forecast([0.0, 3.0])
    assert np.array_equal(f.x, x) and np.array_equal(f.P, p)
    f.predict(3.0)
    assert fc.roll_rad[1] == pytest.approx(f.roll, abs=1e-12)
    assert fc.roll_var[1] == pytest.approx(f.roll_var, rel=1e-9)
    assert fc.yaw_rad[1] == pytest.approx(f.yaw, abs=1e-12) and fc.yaw_var[1] == pytest.approx(f.yaw_var, rel=1e-9)


def run(vessel, sc, seconds, runs=2, seed=7, config=None):
    tr = simulate(vessel, sc, seconds, 10.0, runs, np.random.default_rng(seed), SIG, SIG)
    out = []
    for r in range(runs):
        est = Estimator(vessel, told_sea(sc, 0.0), 'C', None, config or SpectralFilterConfig(), 0.0)
        roll, fc5 = [], []
        gated = 0
        for k in range(1, tr.t.size):
            gated += not est.measure(tr.t[k], tr.roll_meas[k, r], tr.yaw_meas[k, r])
            roll.append(est.state().roll)
            fc5.append(est.forecast_at([5.0])[0][0])
        out.append((np.array(roll), np.array(fc5), gated, est))
    return tr, out


def test_regular_wave_forecast_beats_persistence(vessel):
    tr, out = run(vessel, Scenario('r', omega=1.0, amplitude=0.5), 120.0)
    k0 = 600
    for r, (roll, fc5, gated, est) in enumerate(out):
        truth = tr.roll[1:, r]
        err5 = fc5[k0:-50] - truth[k0 + 50:]
        pers = truth[k0:-50] - truth[k0 + 50:]
        assert np.sqrt(np.mean(err5 ** 2)) < 0.05 * np.sqrt(np.mean(pers ** 2))
        assert np.sqrt(np.mean((roll[k0:] - truth[k0:]) ** 2)) < 0.5 * SIG
        assert gated <= 6 and est.lockouts == 0 and est.resets == 0


def test_static_heel_is_estimated_without_restarts(vessel):
    tr, out = run(vessel, Scenario('h', sea='jonswap', omega=0.75, hs=2.0, quad_zeta=0.3, heel=0.1), 120.0)
    for roll, fc5, gated, est in out:
        assert est.filter.heel == pytest.approx(0.1, abs=0.01)
        assert est.lockouts == 0 and gated < 0.02 * roll.size


def test_lockout_inflates_instead_of_resetting(vessel):
    est = Estimator(vessel, RegularWave(0.9, 0.5), 'C', None, SpectralFilterConfig(), 0.0)
    rng = np.random.default_rng(2)
    for k in range(1, 300):
        est.measure(0.1 * k, 0.02 * math.sin(0.9 * 0.1 * k) + SIG * rng.standard_normal(), 0.2)
    before = est.inflations
    # the ship takes a sudden 0.3 rad list (cargo shift): gated, then inflated and accepted
    results = [est.measure(30.0 + 0.1 * k, 0.3 + 0.02 * math.sin(0.9 * (30 + 0.1 * k)), 0.2) for k in range(40)]
    assert est.inflations > before and est.lockouts == 0 and est.resets == 0
    assert not all(results[:1]) and all(results[5:])
    assert est.state().roll == pytest.approx(0.3, abs=0.03)


def test_adaptation_is_bounded(vessel):
    cfg = SpectralFilterConfig(adapt_max=10.0, gate_probability=1.0)
    f = SpectralFilter(vessel, RegularWave(0.9, 0.5), config=cfg)
    rng = np.random.default_rng(3)
    for _ in range(3000):
        f.predict(0.1)
        f.update(0.5 * rng.standard_normal(), 3 * rng.standard_normal())
    alpha, alpha_y, v = f.adaptation
    assert 0.1 <= alpha <= 10.0 and 0.1 <= alpha_y <= 10.0
    assert alpha_y == pytest.approx(10.0)
    assert np.all(v <= cfg.max_roll_std ** 2) and np.all(v >= cfg.variance_floor)
    assert np.all(np.isfinite(f.P)) and np.all(np.linalg.eigvalsh(f.P) > -1e-12)


def test_sea_switch_keeps_the_estimate(vessel):
    f = SpectralFilter(vessel, RegularWave(0.6, 0.5))
    for k in range(1, 200):
        f.predict(0.1)
        f.update(0.1 * math.sin(0.6 * 0.1 * k), 0.1)
    roll, heading = f.roll, f.heading
    f.set_sea(RegularWave(0.9, 0.5))
    assert f.roll == pytest.approx(roll, abs=1e-12) and f.heading == pytest.approx(heading, abs=1e-12)
    f.set_sea(SpectralSea(2.0, 8.0))
    assert f.bank.kind == 'spectral' and f.bank.size == int(SpectralFilterConfig().components) + 1
    assert f.heading == pytest.approx(heading, abs=1e-12)
    with pytest.raises(ValueError):
        f.set_sea(RegularWave(5.0, 0.5))
    assert f.bank.kind == 'spectral'


@pytest.mark.parametrize('hs, tp', [(None, None), (2.0, 9.0)])
def test_contradictory_measurements_keep_the_estimate_physical(vessel, hs, tp):
    # Two IMUs on one topic (the ship's, and one reading random angles). Before: unbounded inflation grew P to
    # 1e41 and the roll estimate to 5e9 deg; inflation now stops at each state's prior, and a roll estimate
    # beyond +/-90 deg resets the filter (counted).
    sea = RegularWave(0.6, 0.5) if hs is None else SpectralSea(hs, tp)
    est = Estimator(vessel, sea, 'C', None, SpectralFilterConfig(), 0.0)
    rng = np.random.default_rng(4)
    f, worst = est.filter, 0.0
    for k in range(1, 6001):
        t = 0.01 * k
        roll = 0.05 * math.sin(0.6 * t) if k % 2 else float(rng.uniform(-1.5, 1.5))
        yaw = float(rng.uniform(-math.pi, math.pi)) if k % 3 == 0 else 0.1
        est.measure(t, roll, yaw)
        worst = max(worst, abs(f.roll))
        assert np.max(np.diag(f.P)) <= 4.0                 # rad^2 (the heading's prior is 1 rad^2)
    assert worst <= 0.5 * math.pi and f.inflations > 0
    # the lone ship IMU afterwards: the filter follows it again
    for k in range(6001, 9001):
        t = 0.01 * k
        est.measure(t, 0.05 * math.sin(0.6 * t) + SIG * rng.standard_normal(), 0.1)
    assert est.state().roll == pytest.approx(0.05 * math.sin(0.6 * 90.0), abs=0.02)


def test_shared_noise_product_form_equals_the_direct_sum():
    """The (H, K) x (K, H) form of the components' shared forecast noise equals the term-by-term sum of
    v_k (1 - e^{-2 beta_k min}) e^{-beta_k |lag|} cos(w_k lag), for unsorted horizons with a repeat and zero,
    and the direct branch (beta t > 300, where e^{beta t} would overflow) is finite and symmetric.
    """
    from rollyaw_ros.estimation.spectral_filter import shared_noise
    rng = np.random.default_rng(4)
    t = rng.permutation(np.concatenate([[0.0, 7.5, 7.5], rng.uniform(0.0, 60.0, 40)]))
    beta, w, v = rng.uniform(0.0, 0.4, 12), rng.uniform(0.3, 1.5, 12), rng.uniform(0.0, 1e-3, 12)
    lag, early = np.abs(np.subtract.outer(t, t))[..., None], np.minimum.outer(t, t)[..., None]
    direct = ((1.0 - np.exp(-2.0 * early * beta)) * np.exp(-lag * beta) * np.cos(lag * w)) @ v
    np.testing.assert_allclose(shared_noise(t, beta, w, v), direct, rtol=0, atol=1e-14 * np.abs(direct).max())
    far = shared_noise(20.0 * t, 3.0 * beta, w, v)
    assert np.isfinite(far).all() and np.allclose(far, far.T)
