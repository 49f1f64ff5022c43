"""Self-calibration (issue 23): the rule that decides when an IMU estimate adjusts the model, and the core
applying it end to end on an independent truth whose GM is not the vessel file's.
"""
import math
import time
from dataclasses import replace

import numpy as np
import pytest

from rollyaw_ros.app.parameters import defaults
from rollyaw_ros.app.replay import Replay
from rollyaw_ros.app.self_calibration import Calibration, evidence, replaces
from rollyaw_ros.app.vessel_flow import VesselFlow, out_of_table
from rollyaw_ros.core.natfreq import resonance_frequency
from rollyaw_ros.identification.result import SeaStateEstimate
from rollyaw_ros.io.recording import Event
from rollyaw_ros.io.vessel_file import vessel_from_dict, vessel_to_dict, write_vessel
from rollyaw_ros.truth.rk4_truth import Scenario, simulate

GOOD = SeaStateEstimate(valid=True, time_s=600.0, gm_m=3.0, gm_sigma_m=0.05, stability='warn',
                        stability_message='GM -25 %', roll_damping_extra_ratio=0.0, roll_damping_ratio_sigma=0.01)


def test_the_rule_takes_clear_evidence_only():
    cal, why = evidence(GOOD, gm_file=4.0, gm_model=4.0)
    assert why == '' and cal.gm_m == 3.0 and cal.gm_factor == pytest.approx(0.75)
    for bad, words in ((replace(GOOD, valid=False), 'no valid'), (replace(GOOD, stability='unknown'), 'cannot tell'),
                       (replace(GOOD, gm_sigma_m=0.5), 'sigma'), (replace(GOOD, gm_m=3.95), 'agrees'),
                       (replace(GOOD, gm_m=1.5), 'more than its GM'), (replace(GOOD, gm_m=math.nan), 'no GM'),
                       (replace(GOOD, heading_used=False), 'from the roll alone')):
        cal, why = evidence(bad, gm_file=4.0, gm_model=4.0)
        assert cal is None and words in why, (bad, why)
    # already calibrated: an estimate that agrees with the model within 2 sigma changes nothing
    assert evidence(replace(GOOD, gm_m=3.05), gm_file=4.0, gm_model=3.0)[0] is None
    # extra damping only when it is clear, and capped
    cal = evidence(replace(GOOD, roll_damping_extra_ratio=0.05, roll_damping_ratio_sigma=0.01), 4.0, 4.0)[0]
    assert cal.extra_damping_ratio == 0.05
    assert evidence(replace(GOOD, roll_damping_extra_ratio=0.05, roll_damping_ratio_sigma=0.03), 4.0, 4.0)[0] \
        .extra_damping_ratio == 0.0
    assert evidence(replace(GOOD, roll_damping_extra_ratio=0.9, roll_damping_ratio_sigma=0.01), 4.0, 4.0)[0] \
        .extra_damping_ratio == 0.3
    a = Calibration(0.0, 3.0, 0.05, 4.0)
    assert replaces(a, None) and not replaces(Calibration(1.0, 3.04, 0.05, 4.0), a) \
        and replaces(Calibration(1.0, 3.2, 0.05, 4.0), a)


def test_the_calibrated_vessel_has_the_gm_and_the_damping(vessel):
    cal = Calibration(0.0, 0.8 * vessel.gm, 0.01, vessel.gm, extra_damping_ratio=0.05)
    v = cal.vessel(vessel)
    assert v.gm == pytest.approx(0.8 * vessel.gm) and v.C44 == pytest.approx(0.8 * vessel.C44)
    wn = resonance_frequency(v)
    assert wn == pytest.approx(resonance_frequency(vessel) * math.sqrt(0.8), rel=0.03)   # C44 scales wn^2
    extra = v.table['B44_visc'] - vessel.table['B44_visc']
    assert np.allclose(extra, extra[0]) and extra[0] > 0
    c = v.coefficients(np.array([wn]))
    assert extra[0] / (2 * math.sqrt(c.C44 * c.m44[0])) == pytest.approx(0.05, rel=0.05)


def test_the_core_calibrates_to_a_gm_the_vessel_file_does_not_have(vessel):
    """The node's code (replay over the core), the true sea on the topics, a ship whose GM is 0.8 of the file's
    (linear truth): a clear estimate moves the model's GM to it, and the stability status still warns.

    Hs 0.5 m: the undamped linear truth rolls within the IMU's 90 deg bound (at Hs 2 m it rolled to 165 deg, which
    the core now refuses from decoded angles as it always did from quaternions).
    """
    sc = Scenario('gm', sea='jonswap', hs=0.5, omega=2 * math.pi / 9.0, gm_factor=0.8)
    rate = 5.0
    tr = simulate(vessel, sc, 480.0, rate, 1, np.random.default_rng(23), math.radians(0.5), math.radians(0.5))
    values = dict(defaults(), vessel='baghfalaki2012_150m.yaml', sea_state_source='topics', sea_min_window=300.0,
                  sea_estimate_period=60.0, quiescence_period=0.0,        # no quiet-window table: not tested here
                  update_rate=rate)                                       # ticks at the IMU's rate
    events = []
    for k, t in enumerate(tr.t):
        if k % int(rate) == 0:
            events += [Event(float(t), 'significant_height', 0.5), Event(float(t), 'peak_period', 9.0)]
        events.append(Event(float(t), 'imu', (float(tr.roll_meas[k, 0]), float(tr.yaw_meas[k, 0]))))
    rep = Replay(values, vessel)
    rep.run(events, [5.0])
    core = rep.core
    assert core.ship.calibration is not None, core.ship.note
    assert core.ship.calibration.gm_m == pytest.approx(0.8 * vessel.gm, rel=0.05)
    assert core.estimator.filter.vessel.gm == pytest.approx(core.ship.calibration.gm_m)      # the filter's model
    status = dict(core.statuses(480.0))
    assert status['stability'].level == 1                                                 # still a WARN
    assert dict(status['model'].values)['model_gm_m'] == pytest.approx(core.ship.calibration.gm_m)
    # turned off at runtime: the held calibration goes (until stop 35 it stayed in use), its row marked inactive
    core.drain()
    core.apply(480.0, {'self_calibration': False})
    assert core.ship.calibration is None and core.ship.note == 'dropped: self_calibration is off'
    assert [o for o in core.drain() if o.topic == 'calibration']
    core.tick(480.2)
    assert core.estimator.filter.vessel.gm == pytest.approx(vessel.gm)                  # the file's model again
    assert dict(dict(core.statuses(480.2))['model'].values)['model_gm_m'] == pytest.approx(vessel.gm)
    rep.close()


def test_the_vessel_flow_switches_files_and_holds_the_calibration_alone(vessel, tmp_path):
    """VesselFlow without the core: a file loaded within the wait is taken by take_pending, a file whose table
    misses the current frequency is refused with why, a calibration changes the model once rebuilt and is dropped
    when the parameters no longer allow it.
    """
    values = defaults()
    flow = VesselFlow(values, vessel)
    assert flow.model is vessel and flow.cache.vessel is vessel and not flow.switching
    assert flow.check(values, {'case': 'B'}, 0.9) is None and not flow.switching      # no file named: nothing
    path = write_vessel(vessel, tmp_path / 'copy.yaml')
    merged = dict(values, vessel=str(path), vessel_dirs=[str(tmp_path)])
    assert flow.check(merged, {'vessel': str(path)}, 0.9, refused=True) is None and not flow.switching
    assert flow.check(merged, {'vessel': str(path)}, 0.9) is None
    values.update(merged)
    if flow.switching:
        assert flow.take_pending() is None                                       # no calibration was held
    else:                            # a loaded machine may need more than SYNC_WAIT_S: then it finishes behind
        deadline = time.monotonic() + 20.0
        while not flow.poll(0.9)[0] and time.monotonic() < deadline:
            time.sleep(0.01)
    assert flow.value == str(path) and flow.vessel.name == vessel.name and flow.vessel is not vessel
    assert flow.model is vessel                            # the model changes when the caller rebuilds it
    flow.rebuild()
    assert flow.model is flow.vessel and flow.cache.vessel is flow.vessel
    # a calibration: the model vessel follows it once rebuilt; a change of the rule's parameters drops it
    estimate = replace(GOOD, gm_m=0.8 * vessel.gm, gm_sigma_m=0.01 * vessel.gm)
    cal = flow.calibrate(estimate)
    assert cal is not None and flow.note == 'applied' and flow.model is flow.vessel
    flow.rebuild()
    assert flow.model.gm == pytest.approx(0.8 * vessel.gm) and flow.cache.vessel is flow.model
    assert flow.calibrate(estimate) is None and 'agrees' in flow.note                      # held, nothing new
    assert flow.disallowed() is None
    values['calibration_max_change'] = 0.1
    assert 'beyond calibration_max_change' in flow.disallowed()
    values['self_calibration'] = False
    assert flow.disallowed() == 'self_calibration is off'
    row = flow.reset_calibration('dropped: test')
    assert row.shape == (1, len(cal.row())) and flow.calibration is None and flow.note == 'dropped: test'
    assert flow.reset_calibration('again') is None
    # a table that does not reach the current frequency is refused with the frequency and the table named
    doc = vessel_to_dict(vessel)
    cols = doc['coefficients']['columns']
    doc['coefficients']['rows'] = [r for r in doc['coefficients']['rows'] if r[cols.index('omega')] <= 0.8]
    narrow = vessel_from_dict(doc, source='narrow')
    assert out_of_table(narrow, 0.5) is None and out_of_table(narrow, None) is None
    assert '0.9 rad/s is outside the table' in out_of_table(narrow, 0.9)
    flow.shutdown()
