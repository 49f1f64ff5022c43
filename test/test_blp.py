"""The best linear predictor baseline (analysis/blp.py): the regression on noisy records against the closed-form
Wiener predictor of a process with a known autocovariance, leave-one-out honesty, the heading's regressors, bad
input.
"""
import numpy as np
import pytest
from scipy.signal import lfilter

from rollyaw_ros.analysis.blp import HEADING_BLOCKS, fit_direct, heading_features, leave_one_out, wiener_coefficients
from rollyaw_ros.core.errors import InputError

A1, A2, SIG = 1.6, -0.9, 1.0          # an AR(2) resonance (pole radius 0.95), unit innovations


def ar2_autocovariance(lags):
    """Closed form (Yule-Walker): r0, r1 = a1 r0 / (1 - a2), r_k = a1 r_(k-1) + a2 r_(k-2)."""
    r = np.empty(lags)
    r[0] = (1 - A2) / (1 + A2) * SIG ** 2 / ((1 - A2) ** 2 - A1 ** 2)
    r[1] = A1 * r[0] / (1 - A2)
    for k in range(2, lags):
        r[k] = A1 * r[k - 1] + A2 * r[k - 2]
    return r


def ar2_records(rng, samples, runs, noise):
    e = rng.standard_normal((samples + 500, runs)) * SIG
    y = lfilter([1.0], [1.0, -A1, -A2], e, axis=0)[500:]
    return y, y + noise * rng.standard_normal(y.shape)


def test_the_regression_on_noisy_records_is_the_wiener_predictor():
    rng = np.random.default_rng(3)
    noise, order, h = 1.5, 24, 3
    y, z = ar2_records(rng, 4000, 30, noise)
    fit = fit_direct(z, 1.0, [float(h)], order=order, step=1.0)
    a, mse = wiener_coefficients(ar2_autocovariance(order + h + 1), noise ** 2, order, h)
    assert np.allclose(fit.coef[0, :order], a, atol=0.03)
    assert abs(fit.coef[0, order]) < 0.05                                   # no intercept in a zero-mean process
    yt, zt = ar2_records(rng, 4000, 10, noise)                              # scored on fresh realizations
    origins = np.arange(order, 4000 - h)
    err = fit.forecasts_at(zt, origins)[:, 0] - yt[origins + h]
    assert np.mean(err ** 2) == pytest.approx(mse, rel=0.03)
    # the noisy target: training residual = forecast MSE + noise variance
    assert fit.mse[0] == pytest.approx(mse + noise ** 2, rel=0.03)
    # more noise, less skill: the limit knows the IMU noise
    assert wiener_coefficients(ar2_autocovariance(order + h + 1), 4 * noise ** 2, order, h)[1] > mse
    # horizon 0 with no noise is the sample itself
    a0, m0 = wiener_coefficients(ar2_autocovariance(order + 1), 0.0, order, 0)
    assert m0 == pytest.approx(0.0, abs=1e-9) and a0[0] == pytest.approx(1.0)


def test_leave_one_out_never_sees_the_run_it_predicts():
    rng = np.random.default_rng(4)
    _, z = ar2_records(rng, 600, 5, 0.5)
    _, extra = ar2_records(rng, 600, 3, 0.5)
    origins = np.arange(40, 590, 7)
    loo = leave_one_out(z, 2.0, [1.0, 2.5], origins, extra, order=16, step=0.5)
    for r in range(5):
        others = np.concatenate([np.delete(z, r, axis=1), extra], axis=1)
        fit = fit_direct(others, 2.0, [1.0, 2.5], order=16, step=0.5)
        assert np.allclose(loo[:, :, r], fit.forecasts_at(z[:, r:r + 1], origins)[:, :, 0], atol=1e-8)


def test_the_heading_regressors_are_its_motion_about_the_newest_block_across_the_wrap():
    """A steady turn through +-pi: every block mean lies a whole number of blocks' turn behind the newest one,
    whatever the wrap; a steady course gives zeros at any heading; too short a history gives NaN.
    """
    rate, turn = 10.0, 0.05                                     # Hz, rad/s
    t = np.arange(600) / rate
    psi = np.angle(np.exp(1j * (3.0 + turn * t)))[:, None]     # wrapped, crosses pi at t = 2.8 s
    origins = np.array([200, 350, 599])
    f = heading_features(psi, rate, origins)
    expect = -turn * 1.0 * np.arange(1, HEADING_BLOCKS + 1)    # 1 s blocks
    assert f.shape == (3, 1, HEADING_BLOCKS)
    assert np.allclose(f[:, 0], expect, atol=1e-12)
    assert np.allclose(heading_features(np.full((400, 2), -2.9), rate, origins[:2]), 0.0, atol=1e-12)
    assert np.isnan(heading_features(psi, rate, np.array([100]))).all()          # 17 s needed, 10 s there


def test_the_heading_adds_what_it_knows_of_the_roll_and_nothing_when_it_knows_nothing():
    """Roll and heading driven by the same innovations (two resonances of one input), the roll seen in heavy
    noise: with the heading's regressors the leave-one-out forecast error falls well below the roll-only BLP's;
    with a heading independent of the roll it stays the roll-only error within the regression's sampling (2 %).
    """
    rng = np.random.default_rng(5)
    n, runs, h = 3000, 12, 3
    e = rng.standard_normal((n + 500, runs))
    y = lfilter([1.0], [1.0, -A1, -A2], e, axis=0)[500:]
    shared = lfilter([0.3], [1.0, -1.2, 0.5], e, axis=0)[500:]
    alone = lfilter([0.3], [1.0, -1.2, 0.5], rng.standard_normal((n + 500, runs)), axis=0)[500:]
    z = y + 3.0 * rng.standard_normal(y.shape)
    origins = np.arange(40, n - h)
    kw = dict(order=16, step=1.0)
    mse = {}
    for name, psi in (('roll', None), ('shared', shared), ('alone', alone)):
        heading = None if psi is None else psi + 0.05 * rng.standard_normal(psi.shape) + 1.0
        f = leave_one_out(z, 1.0, [float(h)], origins, heading=heading, **kw)[:, 0]
        mse[name] = float(np.mean((f - y[origins + h]) ** 2))
    assert mse['shared'] < 0.8 * mse['roll']
    assert mse['alone'] == pytest.approx(mse['roll'], rel=0.02)


def test_bad_input_is_refused():
    with pytest.raises(InputError, match='more training data'):
        fit_direct(np.zeros((50, 1)), 1.0, [1.0], order=16, step=1.0)
    with pytest.raises(InputError, match='finite'):
        fit_direct(np.full((500, 2), np.nan), 1.0, [1.0], order=16, step=1.0)
    with pytest.raises(InputError, match='lags'):
        wiener_coefficients(np.ones(5), 0.0, 8, 1)
    z = np.zeros((300, 3))
    with pytest.raises(InputError, match='headings must be finite'):
        leave_one_out(z, 1.0, [1.0], np.arange(40, 290), heading=np.zeros((300, 2)), order=16, step=1.0)
    with pytest.raises(InputError, match='headings must be finite'):
        leave_one_out(z, 1.0, [1.0], np.arange(40, 290), heading=np.full((300, 3), np.inf), order=16, step=1.0)
    with pytest.raises(InputError, match='extra runs need their headings'):
        leave_one_out(z, 1.0, [1.0], np.arange(40, 290), extra=z, heading=z, order=16, step=1.0)
