"""The kf-eval truth simulator (issue 12), checked against the core and against physics it must obey: it is
an independent implementation (its own 2x2 solves and time integration), so agreement with
core.rao.coupled_rao is a real cross-check; plus JONSWAP normalization, static heel, quadratic damping,
the course change, and the fast scenario evaluation with every baseline.
"""
import math

import numpy as np
import pytest

from rollyaw_ros.analysis.scenarios import SCENARIOS, evaluate_scenario, select
from rollyaw_ros.core.rao import coupled_rao
from rollyaw_ros.truth.rk4_truth import Scenario, TruthShip, jonswap, simulate


@pytest.mark.parametrize('omega', [0.4, 0.9, 1.1])
def test_regular_linear_truth_moves_with_the_coupled_rao(vessel, omega):
    sc = Scenario('lin', omega=omega, amplitude=0.5, lin_zeta=0.0)
    tr = simulate(vessel, sc, 200.0, 10.0, 3, np.random.default_rng(0), 0.0, 0.0)
    z4, z6 = coupled_rao(vessel.coefficients(omega))
    amp = 0.5 * float(abs(z4))
    # the steady motion is a sinusoid of amplitude |Z4c| D: its RMS is amp / sqrt(2) (3 phases, 200 s)
    assert np.sqrt(np.mean(tr.roll ** 2, axis=0)) == pytest.approx(amp / math.sqrt(2), rel=0.01)
    yaw = tr.yaw - tr.yaw.mean(axis=0)
    assert np.sqrt(np.mean(yaw ** 2, axis=0)) == pytest.approx(0.5 * float(abs(z6)) / math.sqrt(2), rel=0.02)


def test_jonswap_has_the_energy_of_hs():
    w = np.linspace(0.05, 10.0, 200001)
    for wp in (0.5, 0.75, 1.0):
        s = jonswap(w, 2.0, wp)
        assert np.trapezoid(s, w) == pytest.approx(2.0 ** 2 / 16, rel=1e-3)
        assert w[np.argmax(s)] == pytest.approx(wp, abs=1e-3)


def test_the_truth_reference_system_is_stable_with_its_viscous_damping(vessel):
    assert TruthShip(vessel, Scenario('x', lin_zeta=0.0)).linear_growth > 0      # Table 1 alone: self-excited
    assert TruthShip(vessel, Scenario('x')).linear_growth < 0


@pytest.mark.parametrize('effect', ['quadratic', 'heel', 'turn'])
def test_heel_quadratic_damping_and_turn_are_physics(vessel, effect):
    # One case per effect (the same sea for each variant, the same assertions as when they ran in one test).
    rng = lambda: np.random.default_rng(4)          # noqa: E731 - the same sea for each variant
    if effect == 'quadratic':
        base = Scenario('j', sea='jonswap', omega=0.75, hs=2.0)
        lin = simulate(vessel, base, 300.0, 10.0, 2, rng(), 0.0, 0.0)
        quad = simulate(vessel, Scenario('q', sea='jonswap', omega=0.75, hs=2.0, quad_zeta=0.1), 300.0, 10.0, 2,
                        rng(), 0.0, 0.0)
        assert np.std(quad.roll) < 0.8 * np.std(lin.roll)                   # quadratic damping takes energy
    elif effect == 'heel':
        heel = simulate(vessel, Scenario('h', sea='jonswap', omega=0.75, hs=2.0, quad_zeta=0.1, heel=0.1), 300.0,
                        10.0, 2, rng(), 0.0, 0.0)
        assert np.mean(heel.roll) == pytest.approx(0.1, abs=0.01)           # the ship rolls about its heel
    else:
        turn = simulate(vessel, Scenario('t', sea='jonswap', omega=0.75, hs=2.0, quad_zeta=0.1, turn=0.5,
                                         turn_time=50.0, turn_duration=60.0), 300.0, 10.0, 2, rng(), 0.0, 0.0)
        change = turn.yaw[-1000:].mean(axis=0) - turn.yaw[:400].mean(axis=0)
        assert change == pytest.approx(np.full(2, 0.5), abs=0.05)


def test_the_autopilot_wander_is_added_to_the_heading_alone_at_its_stated_spread(vessel):
    """The 'autopilot' truths: the same realization with and without the wander differ in the heading by the
    wander only (the roll identical), whose spread over many runs is heading_wander, zero-mean, and slow (its
    rate far below the wave yaw's).
    """
    from dataclasses import replace
    sc = SCENARIOS['autopilot-regular']
    still = replace(sc, heading_wander=0.0)
    a = simulate(vessel, sc, 400.0, 2.0, 40, np.random.default_rng(4), 0.0, 0.0)
    b = simulate(vessel, still, 400.0, 2.0, 40, np.random.default_rng(4), 0.0, 0.0)
    assert np.array_equal(a.roll, b.roll)
    wander = a.yaw - b.yaw
    assert np.std(wander) == pytest.approx(sc.heading_wander, rel=0.1)
    assert abs(np.mean(wander)) < 0.1 * sc.heading_wander
    rate = np.diff(wander, axis=0) * 2.0
    assert np.std(rate) < 2 * math.pi / min(sc.wander_periods) * sc.heading_wander * 1.1


@pytest.mark.parametrize('name', ['jonswap-0.75', 'turn', 'autopilot', 'heel'])
def test_the_truths_rates_are_the_derivatives_of_its_angles(vessel, name):
    """TruthRun.roll_rate and yaw_rate (the integrated velocities, the wander's rate added to the heading's) equal
    the central differences of roll and heading at 20 Hz to the differences' own error (a few 1e-3 of the rate's
    spread at these frequencies); they are what kf-eval scores the published rates against.
    """
    tr = simulate(vessel, SCENARIOS[name], 200.0, 20.0, 2, np.random.default_rng(8), 0.0, 0.0)
    for angle, rate in ((tr.roll, tr.roll_rate), (tr.yaw, tr.yaw_rate)):
        diff = (angle[2:] - angle[:-2]) * 10.0              # (x(t + dt) - x(t - dt)) / (2 dt), dt = 0.05 s
        assert np.max(np.abs(diff - rate[1:-1])) < 5e-3 * np.std(rate) + 1e-9, name


def test_scenario_evaluation_reports_every_baseline_and_no_restarts(vessel):
    res = evaluate_scenario(vessel, SCENARIOS['turn'], runs=1, duration=120.0, burn_in=30.0, seed=11,
                            horizons=(0.0, 5.0), blp_runs=3)   # the BLP's column, trained on 3 records, not 12
    models = [r['model'] for r in res.rows]
    assert models == ['spectral', 'zero', 'persistence', 'ar', 'blp', 'blp+heading']
    spec = res.rows[0]
    assert spec['resets'] == 0 and spec['lockouts'] == 0 and spec['gated_fraction'] < 0.02
    # the published rates scored against the truth's (their RMS well below the rates' own spread, a coverage)
    rate_spread = res.info['roll_std_rad'] * res.info['w_ref_rad_per_s']     # about the roll rate's std
    assert 0 < spec['roll_rate_est_rms_rad_per_s'] < 0.35 * rate_spread
    assert 0.5 < spec['roll_rate_est_cover'] <= 1.0 and 0.5 < spec['yaw_rate_est_cover'] <= 1.0
    zero = res.rows[1]['roll_fc5_rms_rad']
    assert spec['roll_fc5_rms_rad'] < 0.6 * zero                           # a useful 5 s forecast already
    assert spec['roll_est_rms_rad'] < math.radians(0.5)
    assert [s.name for s in select('robust')][:2] == ['mismatch-gm', 'mismatch-b44']
    with pytest.raises(ValueError, match='unknown scenario'):
        select('nope')


def test_the_blended_kind_is_the_spectral_filter_with_the_published_roll_forecast(vessel):
    """``spectral+blend``: the same filter (estimates identical), its roll forecast blended as the node's core
    publishes it (app.rollyaw_core.tick): unchanged while the blend has scored too little, different once it has.
    """
    from rollyaw_ros.analysis.scenarios import BLENDED
    res = evaluate_scenario(vessel, SCENARIOS['jonswap-0.75'], runs=1, duration=400.0, burn_in=30.0, seed=5,
                            horizons=(5.0,), blp_runs=0, filters=('spectral', BLENDED))
    spec, blend = res.rows[0], res.rows[1]
    assert (spec['model'], blend['model']) == ('spectral', BLENDED)
    for key in ('roll_est_rms_rad', 'yaw_est_rms_rad', 'roll_est_cover', 'yaw_fc5_rms_rad'):
        assert blend[key] == spec[key]
    assert blend['roll_fc5_rms_rad'] != spec['roll_fc5_rms_rad']
    assert blend['roll_fc5_rms_rad'] < 1.2 * spec['roll_fc5_rms_rad']


def test_kf_eval_scenarios_are_scored_from_the_burn_in():
    """``rollyaw kf-eval --scenarios ... --burn-in`` reaches the scoring (it was ignored until stop 35: every
    scenario table was scored from 60 s whatever was asked); the document records it.
    """
    import json

    from test_support import run_cli
    docs = {}
    for burn in ('20', '60'):
        status, out, err = run_cli('kf-eval', '--scenarios', 'regular-1.0', '--runs', '2', '--duration', '240',
                                   '--burn-in', burn, '--format', 'json', '--no-progress')
        assert status == 0, err[-500:]
        docs[burn] = json.loads(out)
    assert [d['meta']['burn_in_s'] for d in docs.values()] == [20.0, 60.0]
    first = {b: {r['model']: r for r in d['scenarios']} for b, d in docs.items()}
    # the same truth (same seed), scored over different origins: the start from rest rings down, so the
    # zero forecast's and the estimate's errors differ
    assert first['20']['zero']['roll_fc5_rms_rad'] != first['60']['zero']['roll_fc5_rms_rad']
    assert first['20']['spectral']['roll_est_rms_rad'] != first['60']['spectral']['roll_est_rms_rad']
