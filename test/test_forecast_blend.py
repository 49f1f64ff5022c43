"""The forecast blend (estimation/forecast_blend.py): the least-squares weights and the variance calibration
against their closed forms on forecasts with known joint errors, the ramp (no jump), each horizon scored when its
target is measured, a perfect filter kept, and with the real online predictor on an AR(2) roll: a useless filter
replaced and the blend's +-2 sigma calibrated; random timing, silences and restarts (property-based); then through
the node's core.
"""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.signal import lfilter
from test_blp import A1, A2

from rollyaw_ros.estimation.forecast_blend import SCALE_LIMITS, ForecastBlend


class KnownPredictor:
    """A predictor whose forecasts the test sets (``next``) and whose measured values are a known truth."""

    def __init__(self, truth):
        self.truth, self.next, self.last, self.ready, self.noise_factor = truth, None, -math.inf, True, 1.0

    def reset(self):
        self.last = -math.inf

    def add(self, t, roll):
        self.last = t

    def last_centre(self):
        return self.last

    def forecast(self, t, horizons):
        return np.array(self.next, dtype=float) if self.next is not None else np.full(np.shape(horizons), np.nan)

    def values_at(self, times):
        return self.truth(np.asarray(times, dtype=float))


AMPLITUDE = 3.0


def truth(t):
    return AMPLITUDE * np.sin(0.5 * t)


def drive(blend, pred, errors, claimed, until):
    """One origin per second: the filter's forecast truth + eF (claimed variance ``claimed``), the predictor's
    truth + eL; ``errors(k)`` gives (eF, eL) at the grid's horizons.
    """
    for k in range(until):
        t = float(k)
        pred.add(t, 0.0)
        blend.add(t, 0.0)
        e_f, e_l = errors(k)
        target = truth(t + blend.grid)
        pred.next = target + e_l
        blend.keep(t, target + e_f, np.full(blend.grid.size, claimed))


def test_least_squares_weights_and_calibrated_variance_against_the_closed_form():
    rng = np.random.default_rng(2)
    cov = np.array([[4.0, 1.0], [1.0, 2.0]])                 # var eF, cov, var eL
    chol = np.linalg.cholesky(cov)
    pred = KnownPredictor(truth)
    blend = ForecastBlend(0.0, memory_s=1e6, min_scored=50, predictor=pred)

    def errors(k):
        e = chol @ rng.standard_normal((2, blend.grid.size))
        return e[0], e[1]

    drive(blend, pred, errors, claimed=4.0, until=6000)
    a, b, c, scale = blend.weights()
    assert not c.any()                                       # no iterated AR: its forecast repeats L
    # y, F = y + eF, L = y + eL, var y = A^2 / 2: the normal equations of min E[(y - a F - b L)^2]
    v = AMPLITUDE ** 2 / 2
    want_a, want_b = np.linalg.solve([[v + 4.0, v + 1.0], [v + 1.0, v + 2.0]], [v, v])     # 0.18, 0.54
    want_var = (1 - want_a - want_b) ** 2 * v + want_a ** 2 * 4.0 + want_b ** 2 * 2.0 + 2 * want_a * want_b
    assert a == pytest.approx(np.full(a.size, want_a), abs=0.04)
    assert b == pytest.approx(np.full(b.size, want_b), abs=0.04)
    assert scale == pytest.approx(np.full(a.size, want_var / 4.0), rel=0.08)
    # apply: the published mean is the weighted one, the variance the filter's times the factor
    f, lin = np.array([1.0, 2.0]), np.array([3.0, 6.0])
    pred.next = None
    pred.forecast = lambda t, h: lin[:len(h)].copy()
    roll, var = blend.apply(6000.0, [5.0, 10.0], f, np.array([4.0, 9.0]))
    i5, i10 = list(blend.grid).index(5.0), list(blend.grid).index(10.0)
    assert roll == pytest.approx([a[i5] * 1.0 + b[i5] * 3.0, a[i10] * 2.0 + b[i10] * 6.0])   # the mean roll 0
    assert var == pytest.approx([4.0 * scale[i5], 9.0 * scale[i10]])
    # beyond the grid the weights taper to the filter's own, reached 1.5 s after 30 s (no step at 30 s)
    pred.forecast = lambda t, h: np.full(len(h), 3.0)
    roll, var = blend.apply(6000.0, [30.0, 30.75, 31.5, 60.0], np.ones(4), np.full(4, 4.0))
    a30, b30, s30 = a[-1], b[-1], scale[-1]
    assert roll == pytest.approx([a30 + 3 * b30, (a30 + 1) / 2 + 3 * b30 / 2, 1.0, 1.0])
    assert var == pytest.approx([4 * s30, 4 * (s30 + 1) / 2, 4.0, 4.0])
    # below the grid likewise from the filter's own at 0 s (its estimate; nothing is scored there) to the 1 s
    # weights. Before: the 1 s weights and variance factor at 0 and 0.5 s as well.
    roll, var = blend.apply(6000.0, [0.0, 0.5, 1.0], np.ones(3), np.full(3, 4.0))
    a1, b1, s1 = a[0], b[0], scale[0]
    assert roll == pytest.approx([1.0, (1 + a1) / 2 + 3 * b1 / 2, a1 + 3 * b1])
    assert var == pytest.approx([4.0, 4 * (1 + s1) / 2, 4 * s1])
    assert f"x {a[4]:.2f} + the linear predictor's x {b[4]:.2f}" in blend.summary()


class KnownPair(KnownPredictor):
    """A predictor with a direct and an iterated forecast, both set by the test (``next``, ``next_iterated``)."""

    def forecasts(self, t, horizons):
        both = np.full((2, np.size(horizons)), np.nan)
        if self.next is not None:
            both[0], both[1] = self.next, self.next_iterated
        return both


def test_three_forecasts_weighted_by_their_normal_equations():
    """The filter's F, the direct predictor's L and the iterated AR's I with correlated errors of known covariance:
    the weights are the solution of min E[(y - a F - b L - c I)^2] (all three inside [0, 1]), the published mean
    is the weighted one, and an iterated forecast that only repeats L takes no weight.
    """
    rng = np.random.default_rng(21)
    cov = np.array([[4.0, 1.0, 0.5], [1.0, 2.0, 1.2], [0.5, 1.2, 1.5]])
    chol = np.linalg.cholesky(cov)
    pred = KnownPair(truth)
    blend = ForecastBlend(0.0, memory_s=1e6, min_scored=50, predictor=pred)
    for k in range(6000):
        t = float(k)
        pred.add(t, 0.0)
        blend.add(t, 0.0)
        e = chol @ rng.standard_normal((3, blend.grid.size))
        target = truth(t + blend.grid)
        pred.next, pred.next_iterated = target + e[1], target + e[2]
        blend.keep(t, target + e[0], np.full(blend.grid.size, 4.0))
    a, b, c, _ = blend.weights()
    v = AMPLITUDE ** 2 / 2
    want = np.linalg.solve(v + cov, np.full(3, v))                # E[F F] = v + cov, E[F y] = v
    assert (want > 0).all() and want.sum() < 1
    for got, w in zip((a, b, c), want):
        assert got == pytest.approx(np.full(got.size, w), abs=0.04)
    pred.next, pred.next_iterated = np.array([3.0]), np.array([5.0])
    roll, _ = blend.apply(6000.0, [5.0], np.array([1.0]), np.array([4.0]))
    i5 = list(blend.grid).index(5.0)
    assert roll[0] == pytest.approx(a[i5] * 1.0 + b[i5] * 3.0 + c[i5] * 5.0)
    assert 'iterated AR' in blend.summary()
    # the same scores with I = L exactly: the earlier subset (F, L) wins the tie, I gets nothing
    m = blend.moments.copy()
    m[6], m[7], m[8], m[9] = m[1], m[2], m[1], m[4]              # ii = ll, fi = fl, li = ll, iy = ly
    a2, b2, c2 = ForecastBlend._least_squares(m)
    assert not c2.any() and (b2 > 0).all()


def test_the_filter_alone_until_scored_then_a_ramp_without_jumps():
    rng = np.random.default_rng(5)
    pred = KnownPredictor(truth)
    blend = ForecastBlend(0.0, memory_s=1e6, min_scored=100, predictor=pred)
    weights = []
    for k in range(600):
        t = float(k)
        blend.add(t, 0.0)
        pred.add(t, 0.0)
        target = truth(t + blend.grid)
        pred.next = target + 0.5 * rng.standard_normal(blend.grid.size)      # the better forecast
        f = target + 2.0 * rng.standard_normal(blend.grid.size)
        out, var = blend.apply(t, blend.grid, f, np.full(f.size, 4.0))
        if blend.scored.max() <= blend.min_scored:
            assert np.array_equal(out, f) and np.array_equal(var, np.full(f.size, 4.0))   # bit for bit
        blend.keep(t, f, np.full(f.size, 4.0))
        weights.append(blend.weights()[:2])
    a, b = np.array(weights)[:, 0, 4], np.array(weights)[:, 1, 4]
    assert b[:105].max() == 0.0 and a[:105].min() == 1.0      # 100 scored at 5 s (+5 s to their targets) first
    assert b[106] > 0.0
    assert b[-1] > 0.8 and a[-1] < 0.15
    assert np.abs(np.diff(b)).max() < 0.03 and np.abs(np.diff(a)).max() < 0.03   # in by ~1/100 per origin
    assert 'scored' in blend.summary()


def test_short_horizons_calibrate_their_variance_with_the_weights_and_long_ones_wait():
    """The variance calibration of a horizon h starts at min_calibrated * min(1, h / 5 s) scored origins, never before
    the weights' min_scored: the errors of 1 s forecasts a second apart are nearly independent, those of 5 s ones
    share most of their window. A filter claiming four times its error variance: at 1 s its band narrows from the
    weights' start, at 5 s only from min_calibrated on.
    """
    from rollyaw_ros.estimation.forecast_blend import CALIBRATION_HORIZON_S
    rng = np.random.default_rng(9)
    pred = KnownPredictor(truth)
    blend = ForecastBlend(0.0, memory_s=1e6, min_scored=20, min_calibrated=80, predictor=pred)
    i1, i3, i5 = (list(blend.grid).index(h) for h in (1.0, 3.0, 5.0))
    assert CALIBRATION_HORIZON_S == 5.0
    seen = {}
    for k in range(260):
        t = float(k)
        blend.add(t, 0.0)
        pred.add(t, 0.0)
        target = truth(t + blend.grid)
        pred.next = target + rng.standard_normal(blend.grid.size)
        blend.keep(t, target + rng.standard_normal(blend.grid.size), np.full(blend.grid.size, 4.0))
        n = blend.scored
        scale = blend.weights()[3]
        for i in (i1, i3, i5):
            seen.setdefault((i, 'first'), None)
            if scale[i] != 1.0 and seen[(i, 'first')] is None:
                seen[(i, 'first')] = int(n[i])
    # the first scored count at which each horizon's band moved: 1 s with the weights (20), 3 s at 80 * 3/5 = 48,
    # 5 s at 80
    assert seen[(i1, 'first')] == 21 and seen[(i3, 'first')] == 49 and seen[(i5, 'first')] == 81
    # the blend of two independent unit-variance errors has about 0.5 of error variance against the claimed 4:
    # a factor 0.125, held at the calibration's lower bound
    assert blend.weights()[3][i1] == SCALE_LIMITS[0]


def test_each_horizon_is_scored_as_soon_as_its_target_is_measured():
    """Horizon h of an origin t0 is scored at the first sample after t0 + h (not when the grid's last target is),
    and each horizon's moments are the forgotten sums over its own scored origins, in their order.
    """
    rng = np.random.default_rng(8)
    pred = KnownPredictor(truth)
    blend = ForecastBlend(0.0, memory_s=40.0, min_scored=10, predictor=pred)
    kept = []
    for k in range(120):
        t = 0.5 * k
        blend.add(t, 0.0)
        expected = [sum(1 for t0, *_ in kept if t0 + h < t) for h in blend.grid]
        assert blend.scored.tolist() == expected, t
        if blend.due(t):
            target = truth(t + blend.grid)
            pred.next = target + rng.standard_normal(blend.grid.size)
            f = target + 2.0 * rng.standard_normal(blend.grid.size)
            blend.keep(t, f, np.full(f.size, 4.0))
            kept.append((t, f, pred.next))
    last = 0.5 * 119
    for i, h in enumerate(blend.grid):
        ff = fy = ll = 0.0
        for t0, f, lin in kept:
            if t0 + h < last:
                y = truth(t0 + h)
                lam = blend.forget
                ff, fy, ll = lam * ff + f[i] ** 2, lam * fy + f[i] * y, lam * ll + lin[i] ** 2
        assert blend.moments[[0, 3, 1], i] == pytest.approx([ff, fy, ll], rel=1e-12)
    assert len(blend.pending) == sum(1 for t0, *_ in kept if t0 + blend.grid[-1] >= last)   # the done ones dropped


def test_origins_kept_through_a_silence_are_scored_in_their_order_when_the_imu_returns():
    """Twenty origins kept while the IMU is silent, then one sample at 80 s reaches every target at once: each
    horizon's moments equal its origins' forgotten sums taken oldest first (several rounds of one update each).
    """
    rng = np.random.default_rng(9)
    pred = KnownPredictor(truth)
    blend = ForecastBlend(0.0, memory_s=15.0, min_scored=10, predictor=pred)
    blend.add(0.0, 0.0)
    kept = []
    for k in range(20):
        t = float(k)
        pred.next = truth(t + blend.grid) + rng.standard_normal(blend.grid.size)
        f = truth(t + blend.grid) + 2.0 * rng.standard_normal(blend.grid.size)
        blend.keep(t, f, np.full(f.size, 4.0))
        kept.append((t, f, pred.next))
    assert blend.scored.sum() == 0
    blend.add(80.0, 0.0)
    assert blend.scored.tolist() == [20] * blend.grid.size and not blend.pending
    lam = blend.forget
    for i, h in enumerate(blend.grid):
        ff = fy = 0.0
        for t0, f, _ in kept:
            ff, fy = lam * ff + f[i] ** 2, lam * fy + f[i] * truth(t0 + h)
        assert blend.moments[[0, 3], i] == pytest.approx([ff, fy], rel=1e-12)


def test_a_perfect_filter_keeps_its_forecast():
    rng = np.random.default_rng(6)
    pred = KnownPredictor(truth)
    blend = ForecastBlend(0.0, memory_s=600.0, min_scored=50, predictor=pred)
    drive(blend, pred, lambda k: (1e-3 * rng.standard_normal(blend.grid.size), rng.standard_normal(blend.grid.size)),
          claimed=1e-6, until=800)
    a, b, c, _ = blend.weights()
    assert b.max() < 0.01 and c.max() < 0.01 and a.min() > 0.99


def test_with_the_online_predictor_a_useless_filter_is_replaced_and_the_band_calibrated():
    """1 Hz AR(2) roll in 0.3 noise; the 'filter' forecasts zero with the process variance: the blend moves to
    the linear predictor, its 5 s error is the predictor's, and its +-2 sigma covers 90-98 % of the truths.
    """
    rng = np.random.default_rng(8)
    n, noise = 5000, 0.3
    y = lfilter([1.0], [1.0, -A1, -A2], rng.standard_normal(n + 500))[500:]
    z = y + noise * rng.standard_normal(n)
    blend = ForecastBlend(noise ** 2, memory_s=600.0)
    var_y = float(np.var(y))
    hits, errs, lin_errs = [], [], []
    for k in range(n - 10):
        t = float(k)
        blend.add(t, float(z[k]))
        if blend.due(t):
            blend.keep(t, np.zeros(blend.grid.size), np.full(blend.grid.size, var_y))
        if k > 1500:
            roll, var = blend.apply(t, [5.0], np.zeros(1), np.array([var_y]))
            errs.append(roll[0] - y[k + 5])
            hits.append(abs(roll[0] - y[k + 5]) <= 2 * math.sqrt(var[0]))
            lin_errs.append(blend.predictor.forecast(t, [5.0])[0] - y[k + 5])
    a, b, c, _ = blend.weights()
    assert b[4] + c[4] > 0.8                                            # the direct and the iterated AR
    rms, lin = math.sqrt(np.mean(np.square(errs))), math.sqrt(np.mean(np.square(lin_errs)))
    assert rms < 1.02 * lin and rms < 0.75 * math.sqrt(var_y)          # the filter: 1.0
    assert 0.90 <= np.mean(hits) <= 0.98, np.mean(hits)


def test_origins_kept_while_the_imu_is_silent_are_bounded():
    blend = ForecastBlend(0.0)
    for k in range(5000):                       # ticks every second, no IMU sample ever
        if blend.due(float(k)):
            blend.keep(float(k), np.zeros(blend.grid.size), np.ones(blend.grid.size))
    assert len(blend.pending) == 150            # 30 s of horizons and 120 s more


def test_bad_options():
    for kw in (dict(noise_var=-1.0), dict(noise_var=0.0, memory_s=0.0), dict(noise_var=0.0, min_scored=0),
               dict(noise_var=0.0, min_scored=130),
               dict(noise_var=0.0, every_s=0.0), dict(noise_var=0.0, grid=())):
        with pytest.raises(ValueError, match='the blend needs'):
            ForecastBlend(**kw)
    assert ForecastBlend(0.0).summary() == 'linear predictor learning (no fit yet)'


def test_through_the_nodes_core_on_a_ship_without_a_vessel_file():
    """Rollyaw replay (the node's core, 1 Hz IMU, no sea state, the default vessel file on a 120 m ship): the
    rows are the filter's alone until the blend has its scores, then the blend's 5 s roll forecast beats the
    filter's alone on the same samples, and the model status says so.
    """
    from rollyaw_ros.analysis.knowledge_eval import imu_events, ship_for
    from rollyaw_ros.app import parameters as P
    from rollyaw_ros.app.replay import Replay
    from rollyaw_ros.io.vessel_file import default_vessel
    from rollyaw_ros.truth.rk4_truth import Scenario, simulate

    vessel = default_vessel()
    ship, period = ship_for(vessel, '120m-11s')
    sc = Scenario('blend', sea='jonswap', hs=3.0, omega=1.2 * 2 * math.pi / period, quad_zeta=0.10)
    truth = simulate(ship, sc, 610.0, 1.0, 1, np.random.default_rng(31), math.radians(0.5), math.radians(0.5))
    t = np.asarray(truth.t)
    events = imu_events(t, truth.roll_meas[:, 0], truth.yaw_meas[:, 0], truth.roll[:, 0], truth.yaw[:, 0])
    rows, summary = {}, {}
    for window in (600.0, 0.0):
        # no IMU sea-state estimate (the data-driven model throughout) and no quiet windows: not what is tested
        rep = Replay(dict(P.defaults(), update_rate=1.0, forecast_blend_window=window, sea_estimate_period=0.0,
                          quiescence_period=0.0), vessel)
        rows[window] = np.array(rep.run(events, [5.0], every=1.0))
        summary[window] = dict(rep.core.statuses(600.0))['model'].values
        rep.close()
    a, b = rows[600.0], rows[0.0]
    assert np.array_equal(a[:, 0], b[:, 0])
    early = a[:, 0] < 140.0                                 # before 60 scored 5 s forecasts (about 145 s)
    assert np.array_equal(a[early, 5:7], b[early, 5:7])
    uncalibrated = a[:, 0] < 200.0                          # the variance until 120 are (about 205 s)
    assert np.array_equal(a[uncalibrated, 6], b[uncalibrated, 6])
    assert not np.array_equal(a[uncalibrated, 5], b[uncalibrated, 5])        # the weights came in before
    late = (a[:, 0] >= 360.0) & (a[:, 0] + 5.0 <= t[-1])
    k = np.round(a[late, 0] + 5.0 - t[0]).astype(int)
    rms = {w: math.sqrt(np.mean((r[late, 5] - truth.roll[k, 0]) ** 2)) for w, r in rows.items()}
    assert rms[600.0] < rms[0.0], rms
    assert "the linear predictor's x" in dict(summary[600.0])['forecast_blend']
    assert dict(summary[0.0])['forecast_blend'].startswith('off')


def test_the_blend_learns_from_no_refused_or_gated_sample():
    """Through the core: a decoded roll of 1e200 or inf is refused like an out-of-bounds quaternion (counted, the
    filter and the blend never see it), a 1 rad spike the filter gates out is not learnt from either.
    """
    from rollyaw_ros.app import parameters as P
    from rollyaw_ros.app.replay import Replay
    from rollyaw_ros.io.recording import Event
    from rollyaw_ros.io.vessel_file import default_vessel

    spikes = {300: 1e200, 350: math.inf, 400: 1.0}
    events = [Event(float(k), 'imu', (0.1 * math.sin(0.6 * k) + spikes.get(k, 0.0), 0.0), None) for k in range(600)]
    rep = Replay(dict(P.defaults(), update_rate=2.0, sea_estimate_period=0.0, quiescence_period=0.0),
                 default_vessel())
    rows = np.array(rep.run(events, [5.0]))
    counts = rep.core.counters.rejected
    assert counts['imu_out_of_bounds'] == 1 and counts['imu_invalid'] == 1 and counts['imu_gated'] == 1
    blocks = rep.core.blend.predictor.blocks
    assert np.nanmax(np.abs(blocks)) <= 0.1 + 1e-12                    # no spike among the learnt blocks
    assert np.isfinite(rows[:, 5:7]).all()
    rep.close()


def test_a_step_of_the_told_sea_restarts_the_blend_and_jitter_does_not():
    from rollyaw_ros.estimation.forecast_blend import SEA_CHANGE
    rng = np.random.default_rng(9)
    pred = KnownPredictor(truth)
    blend = ForecastBlend(0.0, memory_s=600.0, min_scored=50, predictor=pred)
    assert blend.on_sea(0.6) is False                                   # the first sea: the reference
    drive(blend, pred, lambda k: (rng.standard_normal(blend.grid.size), 0.1 * rng.standard_normal(blend.grid.size)),
          claimed=1.0, until=300)
    scored = blend.scored.copy()
    assert scored.min() > 100 and blend.weights()[1][4] > 0.5          # the predictor is in
    for bad in (math.nan, math.inf, 0.0, -1.0):
        assert blend.on_sea(bad) is False
    assert blend.on_sea(0.6 * (1 + 0.9 * SEA_CHANGE)) is False           # within the jitter allowed
    assert blend.on_sea(0.6 * (1 - 0.9 * SEA_CHANGE)) is False
    assert np.array_equal(blend.scored, scored)
    assert blend.on_sea(0.9) is True                                    # a step: forgotten
    assert blend.restarts == 1 and 'restarted 1 x on a step of the sea, the latest to 0.9 rad/s' in blend.summary()
    assert blend.scored.max() == 0 and blend.weights()[1].max() == 0.0
    f = np.arange(blend.grid.size, dtype=float)
    out, var = blend.apply(400.0, blend.grid, f, np.ones(f.size))
    assert np.array_equal(out, f) and np.array_equal(var, np.ones(f.size))   # the filter's alone again
    assert blend.on_sea(0.9 * (1 + 0.9 * SEA_CHANGE)) is False           # the new sea is the reference now


def test_the_core_restarts_the_blend_when_the_told_wave_frequency_steps():
    from rollyaw_ros.app import parameters as P
    from rollyaw_ros.app.rollyaw_core import RollYawCore
    values = P.defaults()
    _, vessel = P.check(values)
    core = RollYawCore(values, vessel, worker='inline')
    logs = []
    for k, omega in enumerate([0.6, 0.62, 0.9]):                          # jitter, then a step
        t = 10.0 * k
        core.on_wave('frequency', t, omega)
        core.on_wave('amplitude', t, 0.5)
        core.tick(t + 0.05)
        logs.append([o.value[1] for o in core.drain() if o.topic == 'log' and 'blend restarted' in o.value[1]])
    assert logs[0] == [] and logs[1] == [] and len(logs[2]) == 1 and '0.9 rad/s' in logs[2][0]


@settings(max_examples=30, deadline=None)
@given(base=st.sampled_from([0.1, 1.0]), frozen=st.booleans(), duration=st.floats(120.0, 600.0),
       seed=st.integers(0, 2 ** 32), silences=st.floats(0.0, 0.05), missing=st.floats(0.0, 1.0))
def test_any_timing_keeps_the_bookkeeping_bounded_and_the_weights_in_range(base, frozen, duration, seed, silences,
                                                                           missing):
    """Random timing at 10 or 1 Hz (bursts at twice the rate, silences of 7 and 45 s), rolls (or a frozen IMU),
    kept origins with finite or missing filter forecasts and restarts on a moved sea: no exception, every horizon
    scored at most once per kept origin, the kept origins bounded, the weights in [0, 1], the variance factor in its
    limits and the published forecast finite wherever the filter's is.
    """
    rng = np.random.default_rng(seed)
    blend = ForecastBlend(1e-4, memory_s=120.0, min_scored=5, min_calibrated=10)
    t, kept, seas = 0.0, 0, 0
    for _ in range(min(int(duration / base), 2400)):         # at most 240 s at 10 Hz
        u = rng.random() / base                  # silences and restarts per second, whatever the rate
        t += 45.0 if u < silences / 4 else 7.0 if u < silences else 0.5 * base if u < 0.1 else base
        blend.add(t, 0.1 if frozen else 0.3 * math.sin(0.7 * t) + 0.02 * rng.standard_normal())
        if u < silences / 2:
            seas += 1
            kept = 0 if blend.on_sea((0.5, 0.8)[seas % 2]) else kept
        if blend.due(t):
            f = np.full(blend.grid.size, np.nan if rng.random() < missing else 0.3 * math.sin(0.7 * t))
            blend.keep(t, f, np.full(blend.grid.size, 0.01))
            kept += 1
        assert blend.scored.max() <= kept
        assert len(blend.pending) <= blend.pending.maxlen
    a, b, c, scale = blend.weights()
    assert ((0.0 <= a) & (a <= 1.0) & (0.0 <= b) & (b <= 1.0) & (0.0 <= c) & (c <= 1.0)).all()
    assert ((scale >= SCALE_LIMITS[0] - 1e-12) & (scale <= SCALE_LIMITS[1] + 1e-12)).all()
    roll, var = blend.apply(t, [1.0, 5.0, 30.0, 40.0], np.full(4, 0.2), np.full(4, 0.01))
    assert np.isfinite(roll).all() and (var > 0).all()


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 2 ** 32), scale=st.sampled_from([1e-8, 1e-4, 1.0, 1e4]),
       repeat=st.sampled_from([None, 1, 2]))
def test_the_weights_are_the_best_bounded_combination_of_any_scores(seed, scale, repeat):
    """Random scores (any error covariance of three forecasts, at any scale, one of them possibly a copy of another):
    the weights are in [0, 1], finite, and leave no more squared error than any single forecast at its best bounded
    weight or than the filter's forecast alone.
    """
    rng = np.random.default_rng(seed)
    n = 5
    x = rng.standard_normal((n, 4, 40)) * scale            # per horizon: 40 scored values of f, l, i and y
    x[:, 0] += rng.uniform(0, 1) * x[:, 3]
    x[:, 1] += rng.uniform(0, 1) * x[:, 3]
    if repeat is not None:
        x[:, repeat] = x[:, 1 if repeat == 2 else 0]
    f, lin, it, y = x[:, 0], x[:, 1], x[:, 2], x[:, 3]
    s = lambda u, v: np.sum(u * v, axis=-1)             # noqa: E731
    m = np.stack([s(f, f), s(lin, lin), s(f, lin), s(f, y), s(lin, y), s(y, y), s(it, it), s(f, it), s(lin, it),
                  s(it, y)])
    a, b, c = ForecastBlend._least_squares(m)
    w = np.stack([a, b, c], -1)
    assert np.isfinite(w).all() and (w >= 0).all() and (w <= 1).all()
    err = ForecastBlend._squared_error(m, w)
    assert (err >= -1e-9 * s(y, y)).all()
    for k, fc in enumerate((f, lin, it)):
        single = np.zeros((n, 3))
        single[:, k] = np.clip(s(fc, y) / np.maximum(s(fc, fc), 1e-300), 0.0, 1.0)
        assert (err <= ForecastBlend._squared_error(m, single) * (1 + 1e-6) + 1e-12 * scale ** 2).all()
    filter_alone = np.tile([1.0, 0.0, 0.0], (n, 1))
    assert (err <= ForecastBlend._squared_error(m, filter_alone) * (1 + 1e-6) + 1e-12 * scale ** 2).all()


def test_the_quiet_windows_use_the_published_forecast():
    """Through the node's core (the default vessel told a JONSWAP sea, 10 Hz): once the blend is in, the quiet-window
    probability at a tick is that of the published forecast's Gaussian — the blended mean and variances at the
    window grid, the filter's correlations between horizons — and not the filter's alone.
    """
    from rollyaw_ros.app import parameters as P
    from rollyaw_ros.app.replay import Replay
    from rollyaw_ros.core.quiescence import quiet_windows
    from rollyaw_ros.io.recording import Event
    from rollyaw_ros.io.vessel_file import default_vessel
    from rollyaw_ros.truth.rk4_truth import Scenario, simulate

    vessel = default_vessel()
    sc = Scenario('quiet', sea='jonswap', hs=0.3, omega=2 * math.pi / 14.0, quad_zeta=0.10)
    truth = simulate(vessel, sc, 330.0, 10.0, 1, np.random.default_rng(4), math.radians(0.5), math.radians(0.5))
    t = np.asarray(truth.t)
    events = [Event(float(t[0]), 'significant_height', 0.3), Event(float(t[0]), 'peak_period', 14.0)]
    events += [Event(float(tk), 'imu', (float(r), float(y)), None) for tk, r, y in
               zip(t, truth.roll_meas[:, 0], truth.yaw_meas[:, 0])]
    values = dict(P.defaults(), sea_state_source='topics', update_rate=2.0, quiescence_roll_limit=math.radians(2.5))
    seen = []

    def probe(tick, core):
        q = core.quiet
        if q.latest is None or q.latest_t != tick or tick < 300.0 or seen:
            return
        grid = q.grid
        roll, roll_var, _, _ = core.forecast_at(tick, grid)            # the published forecast (blended)
        mean, cov = core.estimator.forecast_covariance(grid)            # the filter's joint Gaussian
        d = np.sqrt(roll_var / np.diag(cov))
        expected = quiet_windows(grid, roll, cov * np.outer(d, d), values['quiescence_roll_limit'],
                                 values['quiescence_window'], samples=1024, seed=0)
        filter_only = quiet_windows(grid, mean, cov, values['quiescence_roll_limit'], values['quiescence_window'],
                                    samples=1024, seed=0)
        seen.append((q.probability, expected.p_quiet_now, filter_only.p_quiet_now, np.abs(roll - mean).max(),
                     core.blend.scored.max()))

    rep = Replay(values, vessel, on_tick=probe)
    rep.run(events, [])
    rep.close()
    assert seen, 'no quiet-window evaluation after 300 s'
    published, expected, filter_only, moved, scored = seen[0]
    assert scored > 2 * 60 and moved > 0                                # the blend is in and moves the mean
    assert published == pytest.approx(expected, abs=1e-12)
    assert math.isfinite(filter_only)
