"""The knowledge ladder of docs/any_ship.md (analysis/knowledge_eval.py) on a short record: every level and every
baseline scored on the same realization, the node forecasting from its first minute on a ship it has no vessel
file for, and knowing the ship and its sea better than knowing nothing.
"""
import math

import pytest

from rollyaw_ros.analysis.knowledge_eval import (
    LEVELS,
    KnowledgeEvalConfig,
    evaluate_ship,
    markdown,
    particulars_of,
    ship_for,
)
from rollyaw_ros.io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path
from rollyaw_ros.truth.ship_variants import variants


@pytest.fixture(scope='module')
def default_vessel():
    return load_vessel(resolve_vessel_path(NODE_VESSEL_FILE))


def test_particulars_are_what_a_naval_architect_would_type(default_vessel):
    ship = variants(default_vessel)['250m-14s']
    main, mass = particulars_of(ship)
    assert (main.length, main.beam, main.draught) == (ship.length, ship.beam, ship.draught)
    assert 0.5 < main.cb < 0.99
    assert mass['gm'] == ship.gm and mass['roll_radius'] ** 2 * ship.mass == pytest.approx(ship.I44)


def test_every_level_and_baseline_on_the_same_short_record(default_vessel):
    ship = variants(default_vessel)['60m-8s']
    # short: no IMU sea-state estimate (1.2 s each; test_data_driven_node hands over to one), no guidance table
    # (7 s; test_node_underway), ticks at 2 Hz, and the particulars level given the ship itself (rollyaw vessel
    # takes 5-15 s; its own tests cover it)
    cfg = KnowledgeEvalConfig(runs=1, blp_extra=3, duration=200.0, burn_in=100.0, rate=1.0,
                              overrides=(('update_rate', 2.0), ('sea_estimate_period', 0.0), ('guidance_period', 0.0)))
    rows = evaluate_ship(default_vessel, ship, 8.0, 1.4, 1.5, cfg, particulars_vessel=ship)
    by = {r['predictor']: r for r in rows}
    assert set(by) == set(LEVELS) | {'zero', 'persistence', 'AR(16)', 'best linear predictor'}
    assert all(math.isfinite(r['rms_5_deg']) and math.isfinite(r['rms_10_deg']) for r in rows)
    assert by['imu only']['first_forecast_s'] <= 60.0          # issue 23: a forecast within the first minute
    assert by['told sea']['first_forecast_s'] <= 2.0
    for level in LEVELS:
        assert by[level]['rms_5_deg'] < 0.85 * by['zero']['rms_5_deg'], level
        assert 0.5 < by[level]['coverage_5'] <= 1.0
    assert by['imu only']['model_at_end'] == 'data-driven' and by['told sea']['model_at_end'] == 'vessel model'
    assert by['zero']['rms_5_deg'] == pytest.approx(by['zero']['roll_std_deg'], rel=0.3)
    assert markdown(rows).count('\n') == len(rows) + 1


def test_a_ship_key_is_the_default_vessel_froude_scaled_to_that_length_and_roll_period(default_vessel):
    ship, period = ship_for(default_vessel, '120m-11s')
    assert period == 11.0 and ship.length == pytest.approx(120.0)
    lam = 120.0 / default_vessel.length
    assert ship.mass == pytest.approx(default_vessel.mass * lam ** 3)
    w = 2.0 * math.pi / 11.0               # the uncoupled roll natural frequency the GM was set for
    assert math.sqrt(ship.mass * ship.g * ship.gm / (ship.I44 + float(ship.coefficients(w).A44))) == pytest.approx(w)
    known = {'60m-8s': default_vessel}
    assert ship_for(default_vessel, '60m-8s', known) == (default_vessel, 8.0)
    with pytest.raises(ValueError):
        ship_for(default_vessel, '120m')


def test_fewer_levels_replay_only_those_and_keep_every_baseline(default_vessel):
    ship, _ = ship_for(default_vessel, '90m-9s')
    cfg = KnowledgeEvalConfig(runs=1, blp_extra=3, duration=150.0, burn_in=90.0, rate=1.0, levels=('imu only',),
                              overrides=(('update_rate', 2.0), ('sea_estimate_period', 0.0), ('guidance_period', 0.0)))
    rows = evaluate_ship(default_vessel, ship, 9.0, 0.8, 2.5, cfg)
    assert [r['predictor'] for r in rows] == ['imu only', 'zero', 'persistence', 'AR(16)', 'best linear predictor']
