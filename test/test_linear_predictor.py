"""The online linear predictor (estimation/linear_predictor.py): its online forecast against the closed-form
Wiener predictor of a process with a known autocovariance, the block grid at 1, 10 and 100 Hz and on irregular
timing, the forecast's timing between blocks, gaps, bad input.
"""
import math

import numpy as np
import pytest
from scipy.signal import lfilter
from test_blp import A1, A2, SIG, ar2_autocovariance

from rollyaw_ros.analysis.blp import wiener_coefficients
from rollyaw_ros.core.autoregression import burg, iterated_coefficients
from rollyaw_ros.estimation.linear_predictor import OnlinePredictor


def feed(pred, t, z, origins=(), horizons=(5.0,)):
    """Samples one by one; the forecasts at the sample indices ``origins`` (made right after the sample)."""
    out, want = [], set(int(k) for k in origins)
    for k in range(t.size):
        pred.add(float(t[k]), float(z[k]))
        if k in want:
            out.append(pred.forecast(float(t[k]), horizons))
    return np.array(out)


def test_online_forecast_approaches_the_wiener_predictor_of_an_ar2_in_noise():
    """1 Hz AR(2) resonance in white noise: after the training window fills, the online direct regression's
    forecast error is within 8 % of the exact Wiener predictor's with the same history (16 samples).
    """
    rng = np.random.default_rng(11)
    noise, h, n = 1.0, 5, 4000
    e = rng.standard_normal(n + 500) * SIG
    y = lfilter([1.0], [1.0, -A1, -A2], e)[500:]
    z = y + noise * rng.standard_normal(n)
    t = np.arange(n, dtype=float)
    pred = OnlinePredictor(history_s=16.0, window_s=900.0)
    origins = np.arange(1000, n - h)
    fc = feed(pred, t, z, origins, horizons=(float(h),))[:, 0]
    assert pred.step == 1.0 and pred.per_block == 1 and pred.m == 16
    mse = float(np.mean((fc - y[origins + h]) ** 2))
    _, exact = wiener_coefficients(ar2_autocovariance(16 + h + 1), noise ** 2, 16, h)
    assert exact < mse < 1.08 * exact, (mse, exact)
    assert mse < 0.5 * float(np.var(y))                    # and far better than the zero forecast


@pytest.mark.parametrize('rate, step, per_block', [(1.0, 1.0, 1), (10.0, 0.2, 2), (100.0, 0.25, 25),
                                                    (2.0, 0.5, 1), (0.5, 2.0, 1)])
def test_block_length_is_a_whole_number_of_samples_near_a_quarter_second(rate, step, per_block):
    pred = OnlinePredictor()
    t = np.arange(40) / rate
    feed(pred, t, np.sin(t))
    assert pred.step == pytest.approx(step) and pred.per_block == per_block


def test_forecast_timing_between_blocks_on_a_sinusoid():
    """A noise-free 10 Hz sinusoid: forecasts from any instant (on and off the block grid) land on the truth."""
    w = 2 * math.pi / 9.0
    t = np.arange(0, 400, 0.1)
    pred = OnlinePredictor()
    feed(pred, t, np.sin(w * t))
    assert pred.ready
    for dt in (0.0, 0.05, 0.13, 0.19):
        now = t[-1] + dt
        hz = np.array([0.5, 1.0, 2.5, 5.0, 10.0, 30.0])
        got = pred.forecast(now, hz)
        # a block mean of two samples is the sinusoid at the block's centre times cos(w dt / 2); between the
        # steps the forecast is interpolated linearly: at most (w step)^2 / 8 = 2.4e-3 off
        gain = math.cos(w * 0.05)
        assert got == pytest.approx(gain * np.sin(w * (now + hz)), abs=(w * 0.2) ** 2 / 8 + 2e-4), dt
    assert np.isnan(pred.forecast(t[-1], [32.0, 40.0])).all()       # beyond the fitted horizon (30 + 1.5 s)


def test_irregular_timing_and_gaps():
    rng = np.random.default_rng(4)
    w = 0.6
    t = np.cumsum(rng.uniform(0.05, 0.15, 6000))                     # 10 Hz on average, jittered
    z = np.sin(w * t) + 0.01 * rng.standard_normal(t.size)
    pred = OnlinePredictor()
    feed(pred, t, z)
    assert pred.per_block in (2, 3) and pred.ready
    assert pred.forecast(t[-1], [5.0]) == pytest.approx(np.sin(w * (t[-1] + 5.0)), abs=0.05)
    # a short hole (0.6 s) is interpolated: the forecast stays
    t2 = t[-1] + 0.7 + 0.1 * np.arange(5)
    feed(pred, t2, np.sin(w * t2))
    assert np.isfinite(pred.forecast(t2[-1], [5.0])).all()
    # a 30 s gap: no forecast until 16 s of blocks after it, then one
    t3 = t2[-1] + 30.0 + 0.1 * np.arange(100)
    feed(pred, t3, np.sin(w * t3))
    assert np.isnan(pred.forecast(t3[-1], [5.0])).all()
    t4 = t3[-1] + 0.1 * np.arange(1, 100)
    feed(pred, t4, np.sin(w * t4))
    assert pred.forecast(t4[-1], [5.0]) == pytest.approx(np.sin(w * (t4[-1] + 5.0)), abs=0.05)


def test_values_at_interpolates_the_block_means():
    pred = OnlinePredictor()
    t = np.arange(0, 100, 1.0)
    feed(pred, t, 0.01 * t)
    got = pred.values_at([10.0, 10.5, 50.25, -5.0, 500.0])
    assert got[:3] == pytest.approx([0.10, 0.105, 0.5025])
    assert np.isnan(got[3:]).all()


def test_bad_samples_and_options():
    pred = OnlinePredictor()
    t = np.arange(0, 200, 1.0)
    feed(pred, t, np.sin(0.5 * t))
    before = pred.blocks.copy()
    for bad in ((math.nan, 0.1), (t[-1] + 1, math.inf), (t[-1] + 1, math.nan), (-1e9, 0.1)):
        pred.add(*bad)
    assert np.array_equal(pred.blocks, before)
    assert np.isnan(OnlinePredictor().forecast(0.0, [5.0])).all()    # nothing yet
    for kw in (dict(history_s=0.0), dict(window_s=30.0), dict(ridge=-1.0), dict(refit_s=0.0), dict(horizon_s=0)):
        with pytest.raises(ValueError, match='the predictor needs'):
            OnlinePredictor(**kw)


def test_a_constant_roll_forecasts_its_mean():
    """A frozen IMU value (every sample the same): no singular fit, the forecast is the value."""
    pred = OnlinePredictor()
    t = np.arange(0, 300, 0.1)
    feed(pred, t, np.full(t.size, 0.0123))
    assert pred.ready
    assert pred.forecast(t[-1], [1.0, 5.0, 30.0]) == pytest.approx([0.0123] * 3)


def test_a_huge_time_jump_starts_again_without_allocating_the_gap():
    """A clock jump of 1e9 s (a corrupt record): the blocks start again after it (no 5e9-element array), and the
    predictor forecasts again once history_s of samples have come.
    """
    pred = OnlinePredictor()
    t = np.arange(0, 300, 0.1)
    feed(pred, t, np.sin(0.6 * t))
    t2 = 1e9 + np.arange(0, 300, 0.1)
    feed(pred, t2[:5], np.sin(0.6 * t2[:5]))
    assert pred.blocks.size < 10 and np.isnan(pred.forecast(t2[4], [5.0])).all()
    feed(pred, t2[5:], np.sin(0.6 * t2[5:]))
    assert pred.forecast(t2[-1], [5.0]) == pytest.approx(np.sin(0.6 * (t2[-1] + 5.0)), abs=0.05)


def test_the_forecast_starts_from_the_newest_sample():
    """Two samples per block (10 Hz): a forecast made right after the sample that opens a block is as good as one
    made after the sample that closes it (the grid's newest complete block is then 0.1 s older; before stop 35 the
    forecast started from it and its 1 s error's mean square was 24 % larger on these origins), and its regressors
    are the block means laid back from the newest sample.
    """
    rng = np.random.default_rng(3)
    dt, w0, zeta, n = 0.1, 0.7, 0.05, 9000
    # a lightly damped resonance (a roll-like process) sampled at 10 Hz, in white measurement noise
    r = math.exp(-zeta * w0 * dt)
    a1, a2 = 2 * r * math.cos(w0 * dt * math.sqrt(1 - zeta ** 2)), -r * r
    y = lfilter([1.0], [1.0, -a1, -a2], rng.standard_normal(n + 2000))[2000:]
    y /= np.std(y)
    z = y + 0.02 * rng.standard_normal(n)
    t = np.arange(n) * dt
    h = 1.0
    pred = OnlinePredictor()
    origins = np.arange(3000, n - 60)
    fc = feed(pred, t, z, origins, horizons=(h,))[:, 0]
    assert pred.per_block == 2
    err = fc - y[origins + 10]
    opens = (origins - 0) % 2 == 0          # the grid's blocks start at sample 0: even samples open a block
    mse_open, mse_close = np.mean(err[opens] ** 2), np.mean(err[~opens] ** 2)
    assert mse_open == pytest.approx(mse_close, rel=0.03), (mse_open, mse_close)
    # the regressors: means of pairs of samples ending at the newest one, newest first
    k = n - 1
    x = z[k - 2 * pred.m + 1:k + 1].reshape(pred.m, 2).mean(axis=1)[::-1] - pred.mean
    centre = t[k] - 0.5 * dt
    want = np.interp((t[k] + h - centre) / pred.step, np.arange(pred.steps + 1), x @ pred.coef) + pred.mean
    assert pred.forecast(t[k], [h])[0] == pytest.approx(want, abs=1e-12)


def test_burg_recovers_an_autoregression_and_its_iteration_is_the_recursion():
    """Burg's estimate of a long noise-free AR(2) record is its coefficients (to the sampling error), a stable
    model on any record; the iterated coefficients reproduce the recursion x[t+k] = sum a_i x[t+k-i] step by step.
    """
    rng = np.random.default_rng(3)
    y = lfilter([1.0], [1.0, -A1, -A2], rng.standard_normal(20500))[500:]
    full, _ = burg(y - y.mean(), 4)
    a = -full[1:]                                           # x[t] = sum a_i x[t - i]
    assert a[:2] == pytest.approx([A1, A2], abs=0.02) and np.abs(a[2:]).max() < 0.02
    assert not burg(np.zeros(50), 6)[0][1:].any()          # a constant record: the mean is the forecast
    coef = iterated_coefficients(full, 12)
    x = list(rng.standard_normal(4))                        # oldest first
    for _ in range(12):
        x.append(float(np.dot(a, x[:-5:-1])))
    newest_first = np.array(x[3::-1])
    assert newest_first @ coef == pytest.approx(x[3:], abs=1e-12)


def test_the_iterated_forecast_comes_from_the_same_regressors():
    """``forecasts``: the direct fit's forecast (``forecast``) and the iterated AR's, both from the newest
    regressors; the iterated one is the Burg fit of the training window iterated, and close to the direct one on
    an AR(2) in little noise (where both are the best predictor).
    """
    rng = np.random.default_rng(12)
    n = 3000
    y = lfilter([1.0], [1.0, -A1, -A2], rng.standard_normal(n + 500))[500:]
    z = y + 0.05 * rng.standard_normal(n)
    t = np.arange(n, dtype=float)
    pred = OnlinePredictor()
    feed(pred, t, z)
    assert pred.fit()                                       # on the window as it is now
    both = pred.forecasts(t[-1], [1.0, 5.0, 10.0])
    assert both[0] == pytest.approx(pred.forecast(t[-1], [1.0, 5.0, 10.0]), abs=1e-15)
    x = z[-pred.m:][::-1] - pred.mean
    assert both[1] == pytest.approx(x @ pred.iterated[:, [1, 5, 10]] + pred.mean, abs=1e-12)
    window = pred.blocks[-pred.window_blocks:]
    assert pred.iterated == pytest.approx(iterated_coefficients(burg(window - window.mean(), pred.m)[0],
                                                                pred.steps), abs=1e-12)
    assert both[1] == pytest.approx(both[0], abs=0.15 * float(np.std(y)))


def test_no_iterated_fit_on_a_window_with_holes():
    """More than 5 % of the window's blocks empty (gaps longer than a second): no iterated AR, whose recursion
    would run through the zero-filled holes; ``forecasts`` repeats the direct one.
    """
    rng = np.random.default_rng(4)
    t = np.arange(2000, dtype=float)
    keep = (t % 120) < 108                                  # 12 s missing every 120 s
    z = np.sin(0.5 * t) + 0.1 * rng.standard_normal(t.size)
    pred = OnlinePredictor()
    feed(pred, t[keep], z[keep])
    assert pred.ready and pred.iterated is None
    both = pred.forecasts(t[keep][-1], [2.0])
    assert np.isfinite(both).all() and both[1] == both[0]
    pred.reset()
    keep = (t % 200) < 198                                  # 2 s missing every 200 s: 1 % empty
    feed(pred, t[keep], z[keep])
    assert pred.iterated is not None
