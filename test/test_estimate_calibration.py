"""The estimate's variance from the innovations (:mod:`rollyaw_ros.estimation.estimate_calibration`) against a
scalar Kalman filter whose process noise is wrong by a known factor: the scaled variance is the estimate's
actual error variance (Monte Carlo), whichever way the filter is wrong; a right filter keeps its own.
"""
import math

import numpy as np
import pytest
from test_support import slow_roll_imu_events

from rollyaw_ros.estimation.estimate_calibration import KAPPA_MAX, EstimateCalibration, heading_hold_ratio

PHI, Q_TRUE, R, DT = 0.98, 1e-4, 4e-4, 0.1


def _run(q_factor, n=30000, seed=1):
    """An AR(1) truth, its noisy measurements, a scalar Kalman filter with q_factor x the true process noise."""
    rng = np.random.default_rng(seed)
    x = 0.0
    m, p = 0.0, Q_TRUE / (1 - PHI ** 2)
    q = q_factor * Q_TRUE
    cal = EstimateCalibration(300.0)
    err, var, scaled = [], [], []
    for _ in range(n):
        x = PHI * x + math.sqrt(Q_TRUE) * rng.standard_normal()
        z = x + math.sqrt(R) * rng.standard_normal()
        m, p = PHI * m, PHI * PHI * p + q                  # predict
        nu = z - m
        cal.update(p, nu, R, DT)
        k = p / (p + R)
        m, p = m + k * nu, (1 - k) * p                     # update
        err.append(m - x)
        var.append(p)
        scaled.append(p * cal.scale)
    keep = slice(n // 3, None)
    return (np.mean(np.square(err[keep])), np.mean(var[keep]), np.mean(scaled[keep]), cal)


@pytest.mark.parametrize('q_factor', [0.25, 4.0, 16.0])
def test_the_scaled_variance_is_the_actual_error_variance_of_a_mistuned_filter(q_factor):
    actual, filt, scaled, _ = _run(q_factor)
    assert abs(filt / actual - 1) > 0.15                 # the filter's own variance is off ...
    assert scaled == pytest.approx(actual, rel=0.08)     # ... the calibrated one is not


def test_a_right_filter_keeps_its_own_variance():
    actual, filt, scaled, cal = _run(1.0)
    assert filt == pytest.approx(actual, rel=0.06)
    assert scaled == pytest.approx(filt, rel=0.06) and cal.kappa == pytest.approx(1.0, abs=0.12)


def test_bounds_start_and_bad_input():
    cal = EstimateCalibration(10.0)
    assert cal.scale == 1.0 and cal.kappa == 1.0
    cal.update(1e-4, 0.0, 1e-4, 0.1)                  # the start counts as kappa 1
    assert cal.kappa == 1.0
    for _ in range(5000):
        cal.update(1e-4, 0.0, 1e-4, 0.1)               # innovations far below the noise: kappa at its floor
    assert cal.kappa == pytest.approx(1.0 / KAPPA_MAX)
    for _ in range(5000):
        cal.update(1e-4, 1.0, 1e-4, 0.1)               # far above: at its ceiling
    assert cal.kappa == pytest.approx(KAPPA_MAX)
    before = cal.kappa
    for bad in (math.nan, math.inf):
        cal.update(1e-4, bad, 1e-4, 0.1)
    cal.update(0.0, 0.1, 1e-4, 0.1)
    cal.update(1e-4, 0.1, -1.0, 0.1)
    assert cal.kappa == before                         # ignored
    cal.reset()
    assert cal.kappa == 1.0 and cal.scale == 1.0
    with pytest.raises(ValueError):
        EstimateCalibration(0.0)


def test_the_spectral_filters_roll_estimate_covers_the_truth_at_its_stated_rate(vessel):
    """kf-eval's irregular scenario (its own truth, quadratic damping; one 600 s run): the published roll
    estimate's +-2 sigma covers the truth 92-97 % of the time, against above 97 % without the calibration.
    """
    from dataclasses import replace

    from rollyaw_ros.analysis.scenarios import SCENARIOS, evaluate_scenario
    from rollyaw_ros.estimation.filter_config import SpectralFilterConfig
    cover = {}
    for time_s in (300.0, 0.0):
        cfg = replace(SpectralFilterConfig(), estimate_calibration_time=time_s)
        res = evaluate_scenario(vessel, SCENARIOS['jonswap-0.75'], configs={'spectral': cfg}, runs=1,
                                duration=600.0, seed=3, blp_runs=0)
        row = next(r for r in res.rows if r['model'] == 'spectral')
        cover[time_s] = (row['roll_est_cover'], row['roll_est_rms_rad'], row['yaw_est_cover'])
    assert 0.92 <= cover[300.0][0] <= 0.97 < cover[0.0][0]
    assert cover[300.0][1:] == cover[0.0][1:]        # the estimates and the heading's variance are untouched


def _heading_run(q_truth, q_model=1e-6, r=math.radians(0.5) ** 2, dt=0.1, steps=3000, runs=300, seed=5):
    """The mean heading's model alone (heading, turn rate; white angular acceleration of PSD q_model), written
    out here, on ``runs`` truths whose acceleration has PSD q_truth (0: a heading that never changes): the
    heading's actual error variance over the filter's claim after the first quarter, the errors and the claims.
    The gain does not depend on the data, so the runs go side by side.
    """
    rng = np.random.default_rng(seed)
    phi = np.array([[1.0, dt], [0.0, 1.0]])
    shape = np.array([[dt ** 3 / 3, dt ** 2 / 2], [dt ** 2 / 2, dt]])
    chol = np.linalg.cholesky(shape)
    x, m, p = np.zeros((2, runs)), np.zeros((2, runs)), np.diag([r, 1e-4])
    err, var = np.empty((steps, runs)), np.empty(steps)
    for i in range(steps):
        x = phi @ x + math.sqrt(q_truth) * (chol @ rng.standard_normal((2, runs)))
        z = x[0] + math.sqrt(r) * rng.standard_normal(runs)
        m, p = phi @ m, phi @ p @ phi.T + q_model * shape
        k = p[:, 0] / (p[0, 0] + r)
        m, p = m + np.outer(k, z - m[0]), p - np.outer(k, p[0])
        err[i], var[i] = m[0] - x[0], p[0, 0]
    keep = slice(steps // 4, None)
    e, v = err[keep], np.broadcast_to(var[keep, None], err[keep].shape)
    return np.mean(e ** 2) / np.mean(v), e, v


def test_the_heading_hold_ratio_is_what_a_held_heading_actually_has():
    """Monte Carlo of the turn model on a heading that never turns: its actual error variance is
    heading_hold_ratio of the claim; on a heading that turns as modelled, the claim is right; and the published
    claim (weight 1/2, the ratio's square root) covers +-2 sigma inside 92-97 % in both limits.
    """
    r = math.radians(0.5) ** 2
    held, e_held, v_held = _heading_run(0.0)
    turning, e_turn, v_turn = _heading_run(1e-6)
    rho = heading_hold_ratio(1e-6, r, 0.1)
    assert held == pytest.approx(rho, rel=0.03) and rho < 0.8
    assert turning == pytest.approx(1.0, rel=0.03)
    claim = math.sqrt(rho)
    for e, v in ((e_held, v_held), (e_turn, v_turn)):
        cover = np.mean(np.abs(e) <= 2 * np.sqrt(claim * v))
        assert 0.92 <= cover <= 0.97
    assert np.mean(np.abs(e_held) <= 2 * np.sqrt(v_held)) > 0.97          # the turn model's own claim: too wide


def test_the_heading_hold_ratio_limits_and_bad_input():
    r = math.radians(0.5) ** 2
    assert heading_hold_ratio(1e-14, r, 0.01) == pytest.approx(0.75, abs=0.002)      # small gains: 3/4
    ratios = [heading_hold_ratio(q, r, 0.1) for q in (1e-10, 1e-8, 1e-6, 1e-4, 1e-2, 1.0, 100.0)]
    assert all(a < b for a, b in zip(ratios, ratios[1:])) and 0.99 < ratios[-1] <= 1.0   # gains near 1: right
    assert heading_hold_ratio(1e4, r, 0.1) > ratios[-1]
    assert heading_hold_ratio(1e-6, r, 0.1) == heading_hold_ratio(1e-3, r, 0.01)     # lambda = q dt^3 / r alone
    for bad in ((0.0, r, 0.1), (1e-6, 0.0, 0.1), (1e-6, r, 0.0), (math.nan, r, 0.1), (math.inf, r, 0.1),
                (1e-6, r, -1.0), (1e300, 1e-300, 1e3)):
        assert heading_hold_ratio(*bad) == 1.0


def test_the_published_heading_variance_is_the_filters_with_the_mean_headings_share_scaled(vessel):
    """SpectralFilter.state(): weight 0 publishes the filter's own heading variance; weight w scales the mean
    heading's error by rho^(w/2) in the yaw row and its covariance with the roll; the roll's variance is the same
    (the weight changes nothing else, so the three filters run alike).
    """
    from dataclasses import replace

    from rollyaw_ros.core.seastate import RegularWave
    from rollyaw_ros.estimation.filter_config import SpectralFilterConfig
    from rollyaw_ros.estimation.spectral_filter import HEADING, SpectralFilter
    states = {}
    for w in (0.0, 0.5, 1.0):
        cfg = replace(SpectralFilterConfig(), heading_hold_weight=w)
        f = SpectralFilter(vessel, RegularWave(0.6, 0.5), config=cfg)
        local = np.random.default_rng(2)
        for k in range(600):
            f.predict(0.1)
            f.update(0.02 * math.sin(0.6 * k * 0.1) + 0.005 * local.standard_normal(),
                     1.0 + 0.005 * local.standard_normal())
        states[w] = (np.array(f.state().orientation_cov).reshape(2, 2), f)
    own, f0 = states[0.0]
    _, _, cov = f0.orientation()
    assert own[1, 1] == cov[1, 1]                    # weight 0: the filter's own (the roll's is calibrated)
    rho = heading_hold_ratio(f0._alpha_y * f0.config.turn_accel_psd, f0.config.yaw_sigma ** 2, 0.1)
    for w in (0.5, 1.0):
        pub, f = states[w]
        rows = f._H.copy()
        rows[1, HEADING] = rho ** (w / 2)
        expect = rows @ f._P @ rows.T
        assert pub[1, 1] == pytest.approx(expect[1, 1], rel=1e-9) and pub[1, 1] < own[1, 1]
        assert pub[0, 1] / own[0, 1] == pytest.approx(expect[0, 1] / cov[0, 1], rel=1e-9)   # the same filters
        assert pub[0, 0] == pytest.approx(own[0, 0], rel=1e-12)
    assert states[1.0][0][1, 1] < states[0.5][0][1, 1]


def test_heading_hold_weight_as_a_node_parameter_changes_the_published_heading_variance_at_once(vessel):
    """Through the application core (the node's and `rollyaw replay`'s): setting the parameter to 0 at runtime
    publishes the filter's own heading variance from the next state on, the filter's state untouched.
    """
    from rollyaw_ros.app.parameters import defaults
    from rollyaw_ros.app.replay import Replay
    events = slow_roll_imu_events()
    seen = {}

    def look(t, core):
        est = core.runner.estimator
        if est is None or t < 100.0:
            return
        published = np.asarray(core.state(t).orientation_cov, dtype=float).reshape(2, 2)[1, 1]
        own = est.filter.orientation()[2][1, 1]
        key = 'before' if 'before' not in seen else 'after' if 'after' not in seen else None
        if key == 'before':
            seen[key] = (published, own)
            core.apply(t, {'heading_hold_weight': 0.0})
        elif key == 'after':
            seen[key] = (published, own)

    rep = Replay(dict(defaults()), vessel, on_tick=look)
    rep.run(events, [5.0])
    rep.close()
    (pub0, own0), (pub1, own1) = seen['before'], seen['after']
    assert pub0 < 0.95 * own0                       # weight 0.5: the held heading's share taken off
    assert pub1 == pytest.approx(own1, rel=1e-12)   # weight 0: the filter's own
