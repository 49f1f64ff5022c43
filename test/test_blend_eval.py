"""The per-horizon blend evaluation (analysis/blend_eval.py) on a short record: its rows, the baselines on the same
samples, and the blend equal to the filter alone where it has not started.
"""
import math

import pytest

from rollyaw_ros.analysis.blend_eval import BlendEvalConfig, evaluate, markdown
from rollyaw_ros.io.vessel_file import default_vessel


def test_rows_on_a_short_record():
    cfg = BlendEvalConfig(ship='60m-8s', peak_ratio=1.4, hs=1.5, level='imu only', horizons=(5.0, 10.0), runs=1,
                          blp_extra=2, duration=300.0, burn_in=60.0, rate=1.0,
                          overrides=(('update_rate', 1.0), ('sea_estimate_period', 0.0), ('quiescence_period', 0.0)))
    before = evaluate(default_vessel(), BlendEvalConfig(**dict(cfg.__dict__, duration=140.0, blp_extra=3)))
    for r in before:        # 140 s: the blend has not its 60 scored forecasts, so it is the filter's forecast
        assert r['blend_deg'] == r['filter_deg'] and r['blend_coverage'] == r['filter_coverage']
        assert r['blend_pit'] == r['filter_pit']
    rows = evaluate(default_vessel(), cfg)
    assert [r['horizon_s'] for r in rows] == [5.0, 10.0]
    for r in rows:
        for key in ('blend_deg', 'filter_deg', 'zero_deg', 'persistence_deg', 'ar_deg', 'predictor_deg', 'blp_deg'):
            assert math.isfinite(r[key]) and r[key] > 0, key
        assert r['blend_deg'] < r['zero_deg'] and r['filter_deg'] < r['zero_deg']
        assert 0.0 <= r['blend_coverage'] <= 1.0 and 0.0 <= r['filter_coverage'] <= 1.0
        assert 0.0 <= r['blend_pit'] <= 0.9 and 0.0 <= r['filter_pit'] <= 0.9
    assert markdown(rows).count('\n') == 3 and 'linear predictor alone' in markdown(rows)
    with pytest.raises(ValueError, match='level is'):
        evaluate(default_vessel(), BlendEvalConfig(level='vessel file'))


def test_pit_deviation_against_known_shapes():
    """Flat for standard normal errors (within its sampling spread), a known excess for a band twice too wide."""
    import numpy as np

    from rollyaw_ros.analysis.blend_eval import pit_deviation
    z = np.random.default_rng(3).standard_normal(200_000)
    assert pit_deviation(z) < 0.003
    # sigma twice the errors': u = Phi(z / 2) in bin j <=> z in [2 Phi^-1(j / 10), 2 Phi^-1((j + 1) / 10))
    from scipy.special import ndtr, ndtri
    edges = np.r_[-np.inf, 2 * ndtri(np.arange(1, 10) / 10), np.inf]
    expect = np.max(np.abs(np.diff(ndtr(edges)) - 0.1))          # 0.095, the outer bins nearly empty
    assert pit_deviation(z / 2) == pytest.approx(expect, abs=0.003)
    assert math.isnan(pit_deviation(np.array([np.nan, np.inf])))
    assert pit_deviation(np.array([np.inf, -np.inf, 0.0])) == pytest.approx(0.9)   # one finite value, one bin
