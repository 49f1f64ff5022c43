"""Issue 13's node criterion, fast: the node's code path (app.replay.Replay) in ``auto`` with no wave/* input runs the
filter on the IMU estimate, and its 5 s roll forecast is within 1.5x of the same node given the true sea on the
topics. One seed, a 9-min record scored over its last 3 min (the full table, 3 seeds x 4 seas, 40-min records:
``scripts/seastate_node_eval.py``, docs/node.md).
"""
import math
from dataclasses import replace

import pytest

from rollyaw_ros.analysis.seastate_node_eval import NodeEvalConfig, run_case
from rollyaw_ros.io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path


@pytest.fixture(scope='module')
def viscous():
    return load_vessel(resolve_vessel_path(NODE_VESSEL_FILE))


def test_auto_on_the_imu_estimate_forecasts_within_1p5x_of_the_true_sea(viscous):
    # Both modes alike, lighter than the node's defaults: estimates at 300, 400 and 500 s (the scored minutes
    # have two), the IMU and the ticks at 2 Hz, no quiet-window table (not scored).
    cfg = replace(NodeEvalConfig(), duration=540.0, score_last=180.0, rate=2.0, seed=21,
                  params={'sea_estimate_period': 100.0, 'quiescence_period': 0.0, 'update_rate': 2.0})
    r = run_case(viscous, cfg, 0, 2.0, 9.0, 0)
    assert r['valid_estimates'] >= 2 and r['first_valid_s'] == pytest.approx(300.0, abs=1.0)
    assert r['tp_est_s'] == pytest.approx(9.0, rel=0.15) and r['hs_est_m'] == pytest.approx(2.0, rel=0.3)
    assert r['auto'] <= 1.5 * r['topics'], r
    # What is physical besides: both beat the zero forecast and persistence (5 s is about half a roll period).
    for mode in ('topics', 'auto'):
        assert r[mode] < 0.6 * r['zero'] and r[mode] < r['persistence']
    assert all(math.isfinite(r[k]) for k in ('topics', 'auto', 'zero', 'persistence', 'ar'))
