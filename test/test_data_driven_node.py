"""Any ship, from its own motion (issue 23 item 2), through the application core the node and `rollyaw replay`
share: a record of a ship the package has no vessel file for, at 1 Hz, with no sea-state input, gives a filtered
state and a forecast from its first minute, and the model status says which model runs; a sea state arriving
later takes over without a jump in the estimate; a motion unit's record of the roll alone (no heading column)
forecasts the roll the same way.
"""
import math
import re

import numpy as np
import pytest
from test_support import run_cli, slow_roll_imu_events

from rollyaw_ros.app.parameters import defaults
from rollyaw_ros.app.replay import Replay
from rollyaw_ros.io.recording import Event
from rollyaw_ros.truth.periodic_truth import simulate_periodic
from rollyaw_ros.truth.rk4_truth import Scenario
from rollyaw_ros.truth.ship_variants import froude_scaled


@pytest.fixture(scope='module')
def other_ship(vessel):
    """A 250 m ship rolling at 14 s: not the default vessel, whose file the node is given."""
    return froude_scaled(vessel, 250.0, roll_period_s=14.0)


def _record(ship, rate, duration, seed, hs=3.0, tp=11.0):
    sc = Scenario('other', sea='jonswap', hs=hs, omega=2 * math.pi / tp, quad_zeta=0.1)
    return simulate_periodic(ship, sc, duration, rate, 1, np.random.default_rng(seed), math.radians(0.5),
                             math.radians(0.5))


def _imu_events(tr, start=0.0):
    return [Event(float(t) + start, 'imu', (float(tr.roll_meas[k, 0]), float(tr.yaw_meas[k, 0])),
                  (float(tr.roll[k, 0]), float(tr.yaw[k, 0]))) for k, t in enumerate(tr.t)]


def test_a_1_hz_record_of_an_unknown_ship_forecasts_from_its_first_minute(vessel, other_ship):
    """The node's defaults (the default vessel file, auto): the IMU sea-state estimate, read through that file,
    finds a GM far from it (a 250 m ship is not the 150 m one), so the data-driven model stays in use.
    """
    tr = _record(other_ship, 1.0, 480.0, seed=5)
    # The node's defaults (no wave/* input at all), but no quiet-window table (40 % of this test's CPU; the
    # forecast does not use it; test_node_decision_support has it).
    values = dict(defaults(), sea_state_source='auto', quiescence_period=0.0)
    rep = Replay(values, vessel)
    rows = np.array(rep.run(_imu_events(tr), [5.0]))
    assert rows.shape[0] > 0 and rows[0, 0] - tr.t[0] <= 60.0          # the first forecast row within 60 s
    st = dict(rep.core.statuses(float(tr.t[-1])))
    v = dict(st['model'].values)
    assert st['model'].level == 0 and 'data-driven model' in st['model'].message
    assert v['model_in_use'].startswith('measured response')
    assert "the linear predictor's x" in v['forecast_blend']          # the forecast blend is in by 480 s
    assert v['estimate_calibration'].startswith('roll variance x ')   # the data-driven (spectral) filter's
    res = dict(st['resonance'].values)                                 # the spectral status's key names, and the old
    assert res['basis'] == 'measured response (no sea state)'
    assert res['roll_significant_amplitude_rad'] == res['significant_roll_amplitude_rad'] > 0
    # the 5 s forecast after the first 3 minutes beats predicting zero, and its sigma is calibrated
    t, fc, sd, truth = rows[:, 0], rows[:, 5], rows[:, 6], np.asarray(tr.roll[:, 0])
    k = np.searchsorted(tr.t, t + 5.0)
    keep = (t >= tr.t[0] + 180.0) & (k < tr.t.size)
    err = fc[keep] - truth[k[keep]]
    rms, zero = np.sqrt(np.mean(err ** 2)), np.sqrt(np.mean(truth[k[keep]] ** 2))
    assert rms < 0.85 * zero, (rms, zero)
    coverage = np.mean(np.abs(err) <= 2.0 * sd[keep])
    assert 0.8 <= coverage <= 1.0, coverage
    rep.close()


def test_a_record_of_the_roll_alone_forecasts_the_roll_and_leaves_the_heading_empty(other_ship, tmp_path):
    """`rollyaw replay` on a 1 Hz CSV of t_s and roll_rad only (a motion unit that logs no heading), the node's
    defaults: a note says so, the yaw columns are empty (NaN), and the roll is forecast from the first minute as
    with a heading (5 s forecast below 0.85 x zero's after 3 minutes, its +-2 sigma covering 80-100 %).
    """
    tr = _record(other_ship, 1.0, 480.0, seed=6)
    path, out = tmp_path / 'roll_only.csv', tmp_path / 'out.csv'
    path.write_text('t_s,roll_rad\n' + ''.join(f'{t!r},{r!r}\n' for t, r in zip(tr.t.tolist(),
                                                                                 tr.roll_meas[:, 0].tolist())))
    status, _, err = run_cli('replay', path, '--horizons', '5', '--out', out)
    assert status == 0, err
    assert 'no yaw_rad column: the roll alone' in err
    rows = np.genfromtxt(out, delimiter=',', names=True)
    assert rows.size > 0 and rows['t_s'][0] - tr.t[0] <= 60.0
    assert np.isnan(rows['yaw_rad']).all() and np.isnan(rows['yaw_fc_5_std_rad']).all()
    assert np.isfinite(rows['roll_fc_5_rad']).all()
    t, truth = rows['t_s'], np.asarray(tr.roll[:, 0])
    k = np.searchsorted(tr.t, t + 5.0)
    keep = (t >= tr.t[0] + 180.0) & (k < tr.t.size)
    err5 = rows['roll_fc_5_rad'][keep] - truth[k[keep]]
    assert np.sqrt(np.mean(err5 ** 2)) < 0.85 * np.sqrt(np.mean(truth[k[keep]] ** 2))
    assert 0.8 <= np.mean(np.abs(err5) <= 2.0 * rows['roll_fc_5_std_rad'][keep]) <= 1.0


def test_an_estimate_from_the_roll_alone_is_reported_not_run_on(vessel, other_ship):
    """The IMU sea-state estimate of a record without a heading (from 300 s on) is the roll spectrum's alone,
    which trades the sea against the ship: the data-driven model stays, no self-calibration, and the stability
    status does not judge its GM; the same record with its heading is estimated with it.
    """
    tr = _record(other_ship, 1.0, 480.0, seed=6)
    events = [Event(float(t), 'imu', (float(tr.roll_meas[k, 0]), math.nan)) for k, t in enumerate(tr.t)]
    values = dict(defaults(), sea_state_source='auto', quiescence_period=0.0)
    rep = Replay(values, vessel)
    rep.run(events, [5.0])
    assert rep.estimates and rep.estimates[-1].valid and rep.estimates[-1].from_roll_alone
    st = dict(rep.core.statuses(float(tr.t[-1])))
    v = dict(st['model'].values)
    assert v['model_in_use'].startswith('measured response')
    assert 'from the roll alone' in v['sea_state_source'] and 'from the roll alone' in v['self_calibration_note']
    assert st['stability'].level == 3                                  # STALE: not judged
    rep.close()
    with_heading = Replay(values, vessel)
    with_heading.run(_imu_events(tr), [5.0])
    assert not with_heading.estimates[-1].from_roll_alone
    with_heading.close()


def test_a_sea_state_takes_over_without_a_jump(vessel):
    """The default ship, no sea state for 240 s (the data-driven model runs), then Hs and Tp on the topics:
    the filter hands over keeping its state -- the roll estimate right after the hand-over is the one just
    before it, well within its sigma.
    """
    tr = _record(vessel, 5.0, 360.0, seed=9, hs=2.0, tp=9.0)
    # no guidance or quiet-window tables (most of the CPU; the hand-over does not use them)
    values = dict(defaults(), vessel='baghfalaki2012_150m.yaml', sea_state_source='topics', sea_mode='spectral',
                  guidance_period=0.0, quiescence_period=0.0)
    events = _imu_events(tr)
    handover = 240.0
    events += [Event(handover + 0.01, 'significant_height', 2.0), Event(handover + 0.01, 'peak_period', 9.0)]
    rep = Replay(values, vessel)
    rows = np.array(rep.run(events, [5.0]))
    assert rep.core.result is not None and not rep.core.runner.measured          # on the vessel model now
    t, roll, sd, truth = rows[:, 0], rows[:, 1], rows[:, 2], rows[:, -2]
    err = np.abs(roll - truth)
    before = (t > handover - 30.0) & (t < handover)
    after = (t > handover) & (t < handover + 10.0)
    assert before.sum() > 100 and after.sum() > 40
    # no jump: the estimate's error right after the hand-over stays at its level before it, and its sigma too
    assert err[after].max() <= max(2.0 * err[before].max(), 3.0 * sd[before].max()), (err[after].max(),
                                                                                       err[before].max())
    assert sd[after].max() <= 2.0 * sd[before].max()
    assert rep.core.counters.recoveries == 0
    rep.close()


def test_the_arbiter_keeps_the_data_driven_model_where_it_forecasts_better(vessel):
    """docs/any_ship.md, *The model arbiter*: a 60 m ship rolling at 8 s given the default 150 m vessel file (8.5 s:
    close enough that the IMU estimate's GM does not contradict it), in a 0.6 m sea (its estimate through the
    file reads 2.8-3.6 m, a plausible sea). The vessel model takes over at the first valid estimate, the
    data-driven model runs beside it as the shadow, and once it has forecast 5 s ahead better by more than the
    margin it is in use again, the model status saying why with both scores.
    """
    ship = froude_scaled(vessel, 60.0, roll_period_s=8.0)
    tr = _record(ship, 1.0, 540.0, seed=11, hs=0.6, tp=2 * math.pi / (1.4 * 2 * math.pi / 8.0))
    values = dict(defaults(), sea_state_source='auto', sea_estimate_period=100.0, guidance_period=0.0,
                  quiescence_period=0.0)
    seen = []
    rep = Replay(values, vessel, on_tick=lambda t, core: seen.append(
        (t, 'data' if core.runner.measured else 'vessel' if core.result is not None else 'none')))
    rep.run(_imu_events(tr), [5.0])
    core = rep.core
    vessel_from = next(t for t, m in seen if m == 'vessel')
    back = next(t for t, m in seen if t > vessel_from and m == 'data')
    assert vessel_from == pytest.approx(300.0, abs=2.0)            # the first valid IMU estimate
    assert back - vessel_from >= 60.0                              # after MIN_SCORED scored forecasts
    assert all(m == 'data' for t, m in seen if t > back)          # and it stays
    st = dict(dict(core.statuses(float(tr.t[-1])))['model'].values)
    assert st['vessel_contradicted'].startswith('the data-driven model forecasts this ship better: 5 s roll')
    why = st['vessel_contradicted']
    got = re.search(r'RMS ([0-9.]+) deg in use, ([0-9.]+) deg the data-driven model \((\d+) scored', why)
    assert float(got[1]) > 1.1 * float(got[2]) and int(got[3]) >= 60, why
    assert core.arbiter.shadow_model == 'vessel'                  # the vessel model is scored in its turn
    rep.close()


def test_an_estimate_steeper_than_any_sea_is_not_run_on(vessel):
    """The same ship in a 1.5 m sea: read through the 150 m file the IMU estimate gives Hs 9-12 m at Tp 5.7 s
    (Hs over the peak wavelength 0.17-0.25, no real sea), which the GM rule does not catch (verdict unknown):
    it is reported and not run on, so the data-driven model stays throughout and says why.
    """
    ship = froude_scaled(vessel, 60.0, roll_period_s=8.0)
    tr = _record(ship, 1.0, 420.0, seed=11, hs=1.5, tp=2 * math.pi / (1.4 * 2 * math.pi / 8.0))
    values = dict(defaults(), sea_state_source='auto', sea_estimate_period=100.0, guidance_period=0.0,
                  quiescence_period=0.0)
    seen = []
    rep = Replay(values, vessel, on_tick=lambda t, core: seen.append(core.result is None or core.runner.measured))
    rep.run(_imu_events(tr), [5.0])
    est = rep.estimates[-1]
    assert est.valid and est.hs_m > 0.1 * 9.81 * est.tp_s ** 2 / (2 * math.pi)
    assert all(seen)                                          # never the vessel model
    v = dict(dict(rep.core.statuses(float(tr.t[-1])))['model'].values)
    assert v['model_in_use'].startswith('measured response') and 'steeper than any sea' in v['sea_state_source']
    rep.close()


def test_the_published_forecast_stays_on_the_data_driven_model_while_the_vessel_model_is_on_trial(vessel):
    """The same ship and record: from the first valid estimate the vessel model is in use (the RAO outputs), but
    the roll forecast published stays the data-driven model's, which the blend had scored and which scores
    better beside it (model_arbiter.published): the published 5 s forecast is the blend of the shadow's.
    """
    ship = froude_scaled(vessel, 60.0, roll_period_s=8.0)
    tr = _record(ship, 1.0, 540.0, seed=11, hs=0.6, tp=2 * math.pi / (1.4 * 2 * math.pi / 8.0))
    values = dict(defaults(), sea_state_source='auto', sea_estimate_period=100.0, guidance_period=0.0,
                  quiescence_period=0.0)
    seen, checked = [], []

    def look(t, core):
        in_use = 'data' if core.runner.measured else 'vessel' if core.result is not None else 'none'
        arb = core.arbiter
        seen.append((t, in_use, arb.publishing if arb.shadow is not None else in_use))
        if in_use == 'vessel' and arb.shadow is not None and arb.publishing == 'data':
            h = np.array([5.0])
            roll = core.forecast_at(t, h)[0]
            shadow = arb.shadow.forecast_at(h)
            expect = core.blend.apply(t, h, shadow[0].copy(), shadow[1].copy())[0] if core.blend else shadow[0]
            checked.append(abs(roll[0] - expect[0]))

    rep = Replay(values, vessel, on_tick=look)
    rep.run(_imu_events(tr), [5.0])
    rep.close()
    trial = [p for t, m, p in seen if m == 'vessel']
    assert trial and all(p == 'data' for p in trial)              # the vessel model never published here
    assert all(p == m for t, m, p in seen if m != 'vessel')        # otherwise the model in use
    assert len(checked) == len(trial) and max(checked) < 1e-12


def test_a_shadow_that_fails_to_forecast_is_dropped_and_the_filter_in_use_publishes(vessel):
    """A shadow whose forecast raises or is not finite while its forecast is published: the arbiter drops it with
    the reason, the tick publishes the filter in use's forecast, finite, and no exception leaves the core.
    """
    ship = froude_scaled(vessel, 60.0, roll_period_s=8.0)
    tr = _record(ship, 1.0, 420.0, seed=11, hs=0.6, tp=2 * math.pi / (1.4 * 2 * math.pi / 8.0))
    values = dict(defaults(), sea_state_source='auto', sea_estimate_period=100.0, guidance_period=0.0,
                  quiescence_period=0.0)
    notes, rows = [], []

    def broken(*args, **kwargs):
        raise FloatingPointError('a broken shadow')

    def nan_forecast(*args, **kwargs):
        return tuple(np.full(len(np.atleast_1d(args[0])), np.nan) for _ in range(4))

    def look(t, core):
        arb = core.arbiter
        if core.result is not None and arb.shadow is not None:
            if 330.0 <= t < 331.0 and arb.publishing == 'data':
                arb.shadow.forecast_at = nan_forecast
                arb.shadow.forecast = lambda step, n: nan_forecast(np.ones(n))
            elif 380.0 <= t < 381.0:
                arb.publishing = 'data'          # the restarted shadow published (as after 60 better scores)
                arb.shadow.forecast_at = arb.shadow.forecast = broken
        fc = core.forecast_at(t, np.array([5.0]))
        if fc is not None:
            rows.append(fc[0][0])
        notes.append(arb.note)

    rep = Replay(values, vessel, on_tick=look)
    out = rep.run(_imu_events(tr), [5.0])
    rep.close()
    assert any('failed: FloatingPointError: a broken shadow' in n for n in notes)
    assert any('non-finite forecast' in n for n in notes)
    assert np.isfinite(rows).all() and len(out) > 300


def test_under_the_group_filter_the_data_driven_filter_takes_the_spectral_parameters_and_their_changes(vessel):
    """`filter_model: group` selects the vessel-model filter; the data-driven filter is spectral whatever it says.
    It is built with the node's spectral parameters (until stop 35 with the built-in defaults), and a runtime change
    of one reaches it with its state kept (until stop 35 the group configuration was handed to it, which it refused:
    the filter was rebuilt from its prior and a recovery counted while the log said it kept its state).
    """
    events = slow_roll_imu_events()
    seen = {}

    def look(t, core):
        est = core.runner.estimator
        if est is None or t < 100.0 or 'after' in seen:
            return
        assert core.runner.measured and est.kind == 'spectral'
        if 'before' not in seen:
            seen['before'] = (est, est.filter.config)
            core.apply(t, {'roll_sigma': 0.03})
        else:
            seen['after'] = (est, est.filter.config)

    values = dict(defaults(), filter_model='group', components=3, roll_sigma=0.02, gate_probability=0.99)
    rep = Replay(values, vessel, on_tick=look)
    rep.run(events, [5.0])
    rep.close()
    (est0, cfg0), (est1, cfg1) = seen['before'], seen['after']
    assert (cfg0.components, cfg0.roll_sigma, cfg0.gate_probability) == (3, 0.02, 0.99)
    assert est1 is est0 and cfg1.roll_sigma == 0.03 and cfg1.components == 3
    assert rep.core.counters.recoveries == 0


def test_motion_model_turned_off_at_runtime_stops_the_data_driven_filter(vessel):
    """`motion_model: off` (docs: nothing is published before a sea state): turned off while the data-driven filter
    runs, the filter stops at once and stays stopped (until stop 35 it kept publishing).
    """
    events = slow_roll_imu_events()
    seen = []

    def look(t, core):
        if t >= 100.0 and not seen:
            assert core.runner.measured and core.runner.estimator is not None
            core.apply(t, {'motion_model': 'off'})
            seen.append(t)
        elif seen:
            seen.append(core.runner.estimator)

    rep = Replay(dict(defaults()), vessel, on_tick=look)
    rep.run(events, [5.0])
    rep.close()
    assert len(seen) > 100 and all(e is None for e in seen[1:])
    assert rep.core.motion is None and not rep.core.runner.measured


def test_a_filter_parameter_changed_at_runtime_reaches_the_arbiters_shadow(vessel):
    """The model arbiter's shadow (a spectral filter beside the model in use) takes a runtime change of a spectral
    parameter with its state and scores kept, as the filter in use does (until stop 35 only a new shadow did).
    """
    ship = froude_scaled(vessel, 60.0, roll_period_s=8.0)
    tr = _record(ship, 1.0, 420.0, seed=11, hs=0.6, tp=2 * math.pi / (1.4 * 2 * math.pi / 8.0))
    values = dict(defaults(), sea_state_source='auto', sea_estimate_period=100.0, guidance_period=0.0,
                  quiescence_period=0.0)
    seen = {}

    def look(t, core):
        arb = core.arbiter
        if arb is None or arb.shadow is None or 'after' in seen:
            return
        if 'before' not in seen:
            seen['before'] = arb.shadow
            core.apply(t, {'roll_sigma': 0.02})
        else:
            seen['after'] = (arb.shadow, arb.shadow.filter.config.roll_sigma)

    rep = Replay(values, vessel, on_tick=look)
    rep.run(_imu_events(tr), [5.0])
    rep.close()
    shadow, sigma = seen['after']
    assert shadow is seen['before'] and sigma == 0.02


def test_the_model_status_says_what_the_start_up_waits_for(vessel):
    # Before: 'no IMU data yet' for the first motion_min_window seconds while IMU samples came.
    from rollyaw_ros.app.rollyaw_core import RollYawCore
    values = defaults()
    core = RollYawCore(values, vessel, worker='inline')
    for k in range(21):
        core.on_imu_angles(float(k), 0.02 * math.sin(0.6 * k), 0.1)
        core.tick(float(k), outputs=False)
    model = dict(core.statuses(20.0))['model']
    note = dict(model.values)['motion_model']
    assert note == f'collecting the IMU window: 20 s of the motion_min_window {values["motion_min_window"]:g} s'
    # With a sea state in use the data-driven model is not what waits: the note is left as it was.
    told = RollYawCore(values, vessel, worker='inline')
    told.on_wave('frequency', 0.0, 0.5)
    told.on_wave('amplitude', 0.0, 0.5)
    for k in range(21):
        told.on_imu_angles(float(k), 0.02 * math.sin(0.6 * k), 0.1)
        told.tick(float(k), outputs=False)
    assert told.result is not None and told.choice.note == 'no IMU data yet'
