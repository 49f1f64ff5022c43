"""The estimate's variance from the innovations (:mod:`rollyaw_ros.estimation.estimate_calibration`) against a
scalar Kalman filter whose process noise is wrong by a known factor: the scaled variance is the estimate's
actual error variance (Monte Carlo), whichever way the filter is wrong; a right filter keeps its own.
"""
import math

import numpy as np
import pytest

from rollyaw_ros.estimation.estimate_calibration import KAPPA_MAX, EstimateCalibration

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
