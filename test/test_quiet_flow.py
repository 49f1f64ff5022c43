"""The quiet windows of the application core (rollyaw_ros/app/quiet_flow.py): the online trustworthy horizon on
forecasts whose skill is known, the table and the status from a Gaussian forecast whose answer is known in
closed form, a failing forecast reported rather than raised, and the quiescence evaluation's bookkeeping
(rollyaw_ros/analysis/quiescence_eval.py) on signals whose answer is known.
"""
import math

import numpy as np
import pytest

from rollyaw_ros.analysis.quiescence_eval import (
    QuiescenceEvalConfig,
    _climatology,
    _quiet_after,
    evaluate,
    reliability,
    scores,
)
from rollyaw_ros.app.levels import OK, STALE
from rollyaw_ros.app.parameters import defaults
from rollyaw_ros.app.quiet_flow import QUIESCENCE_FIELDS, SKILL_MIN_COUNT, ForecastSkill, QuietFlow
from rollyaw_ros.io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path


def test_the_trustworthy_horizon_ends_where_the_forecast_stops_beating_zero():
    """Roll = sin(t); a forecast exact up to 6 s ahead and 3 x the truth beyond (worse than zero there)."""
    skill = ForecastSkill(20.0)
    grid = np.arange(0.0, 20.5, 0.5)
    assert math.isnan(skill.trustworthy_horizon())
    for k in range(200):
        t = float(k)
        truth = np.sin(t + grid)
        skill.keep(t, grid, np.where(grid <= 6.0, truth, 3.0 * truth))
        skill.score(t, math.sin(t))
    assert skill.count[:20].min() >= SKILL_MIN_COUNT
    assert skill.trustworthy_horizon() == 6.0
    r = skill.ratios()
    np.testing.assert_allclose(r[:6], 0.0, atol=1e-12)
    np.testing.assert_allclose(r[6:], 2.0, rtol=0.05)       # |3x - x| / |x|


def test_a_forecast_worse_than_zero_from_the_start_trusts_no_horizon():
    skill = ForecastSkill(5.0)
    grid = np.arange(0.0, 5.5, 0.5)
    for k in range(100):
        skill.keep(float(k), grid, 2.0 + np.zeros(grid.size))
        skill.score(float(k), 0.1 * math.sin(k))
    assert skill.trustworthy_horizon() == 0.0


def _values(**kw):
    return dict(defaults(), **kw)


def test_independent_horizons_give_the_product_of_the_marginals():
    """A forecast of independent N(0, s^2) values: P(quiet over a window of m grid points) = P(|x| < L)^m."""
    p = _values(quiescence_window=2.0, quiescence_horizon=5.0, quiescence_roll_limit=0.05)
    flow = QuietFlow(p)
    s = 0.03
    n = flow.grid.size

    def forecast(h):
        return np.zeros(h.size), s * s * np.eye(h.size)
    assert flow.due(0.0)
    rows = flow.update(0.0, forecast)
    assert rows.shape == (n - 4, len(QUIESCENCE_FIELDS))     # starts 0 ... 3 s on the 0.5 s grid
    marginal = math.erf(0.05 / (s * math.sqrt(2.0)))
    np.testing.assert_allclose(rows[:, 1], marginal ** 5, atol=3 * 0.016)   # 5 grid points in 2 s
    assert flow.probability == rows[0, 1] and not flow.due(0.5) and flow.due(1.0)
    st = flow.status(0.2)
    assert st.level == OK and st.message.startswith('P(|roll| < 2.86 deg for the next 2 s)')
    assert dict(st.values)['age_s'] == pytest.approx(0.2)


def test_a_roll_rate_limit_lowers_the_probability_and_is_reported():
    """quiescence_roll_rate_limit: the same forecast is less often quiet with a rate limit that binds, exactly as
    often with one that cannot, and the status names the limit.
    """
    def forecast(h):
        w = 2 * math.pi / 8.0
        dh = h[:, None] - h[None, :]
        return np.zeros(h.size), math.radians(1.0) ** 2 * np.cos(w * dh) * np.exp(-0.05 * np.abs(dh))
    base = _values(quiescence_window=5.0, quiescence_horizon=20.0)
    rows = QuietFlow(base).update(0.0, forecast)
    tight = QuietFlow(dict(base, quiescence_roll_rate_limit=math.radians(0.5)))
    with_rate = tight.update(0.0, forecast)
    loose = QuietFlow(dict(base, quiescence_roll_rate_limit=1.0)).update(0.0, forecast)
    assert np.all(with_rate[:, 1] <= rows[:, 1]) and with_rate[0, 1] < rows[0, 1] - 0.1
    np.testing.assert_array_equal(loose[:, 1], rows[:, 1])
    st = tight.status(0.0)
    assert '|roll rate| < 0.5 deg/s' in st.message
    assert dict(st.values)['roll_rate_limit_rad_per_s'] == pytest.approx(math.radians(0.5))


def test_a_failing_forecast_is_reported_not_raised():
    flow = QuietFlow(_values())

    def broken(h):
        raise FloatingPointError('no forecast')
    assert flow.update(0.0, broken) is None
    st = flow.status(0.0)
    assert st.level == STALE and 'FloatingPointError: no forecast' in st.message
    assert math.isnan(flow.probability) and math.isnan(flow.wait_s)
    off = QuietFlow(_values(quiescence_period=0.0))
    assert not off.due(0.0) and off.status(0.0).level == STALE


def test_quiet_after_and_climatology_on_a_known_signal():
    t = np.arange(0.0, 100.0, 0.5)
    x = np.where((t >= 40.0) & (t < 60.0), 0.0, 1.0)          # quiet only in [40, 60)
    q = _quiet_after(t, x, np.array([30.0, 40.0, 45.0, 50.0, 50.5, 95.0]), 10.0, 0.5)
    np.testing.assert_array_equal(q[:5], [0.0, 1.0, 1.0, 0.0, 0.0])     # [50, 60] includes t = 60
    assert math.isnan(q[5])                                          # past the record
    c = _climatology(t, x, np.array([5.0, 52.0, 99.0]), 10.0, 0.5)
    assert c[0] == 0.5                                               # no window ended yet
    assert c[1] == pytest.approx(3.0 / 43.0)          # 43 windows end at 10 ... 52 s; quiet: ending 50, 51, 52
    assert 0 < c[2] < 1


def test_reliability_and_scores_count_what_they_say():
    p = np.array([0.05, 0.1, 0.5, 0.95, 0.95, 1.0])
    quiet = np.array([0.0, 0.0, 1.0, 1.0, 0.0, 1.0])
    rows = reliability(p, quiet, (0.0, 0.2, 0.8, 1.0))
    assert [r['cases'] for r in rows] == [2, 1, 3]
    assert rows[2]['observed_fraction'] == pytest.approx(2 / 3) and rows[2]['mean_probability'] == pytest.approx(
        (0.95 + 0.95 + 1.0) / 3)
    s = scores(p, quiet, 0.9)
    assert s['hit_rate'] == pytest.approx(2 / 3) and s['false_quiet_rate'] == pytest.approx(1 / 3)
    assert s['brier'] == pytest.approx(np.mean((p - quiet) ** 2))


def test_the_evaluation_runs_the_core_and_scores_every_predictor():
    cfg = QuiescenceEvalConfig(seas=((0.1, 8.0, 2.5),), runs=1, duration=100.0, burn_in=50.0, rate=1.0)
    got = evaluate(load_vessel(resolve_vessel_path(NODE_VESSEL_FILE)), cfg)
    n = got['seas'][0]['cases']
    assert n >= 5                                                    # origins 50, 60, ... 100 s
    for name, r in got['predictors'].items():
        assert r['scores']['cases'] == n and sum(b['cases'] for b in r['coarse']) == n, name
        p = np.array(got['probabilities'][name])
        assert np.all((p >= 0) & (p <= 1))
    assert set(got['quiet']) <= {0.0, 1.0}
