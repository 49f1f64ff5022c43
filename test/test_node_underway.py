"""The ship underway through topics (issue 24, the inputs): the speed through the water from
geometry_msgs/TwistStamped or nav_msgs/Odometry, the waves' direction on wave/direction, checked like every
input; without them the model status says the ship is taken at rest and beam-on.
"""
import math
import time

import numpy as np
import pytest
from geometry_msgs.msg import TwistStamped
from nav_msgs.msg import Odometry
from rclpy.qos import qos_profile_sensor_data
from std_msgs.msg import Float64
from test_node_harness import values

from rollyaw_ros.app.rollyaw_core import encounter_angle
from rollyaw_ros.ros.convert import level_of


def _publishers(rig):
    node = rig.probe.node
    pubs = (node.create_publisher(TwistStamped, 'velocity', qos_profile_sensor_data),
            node.create_publisher(Odometry, 'odom', 10), node.create_publisher(Float64, 'wave/direction', 10))
    assert rig.until(lambda: all(p.get_subscription_count() for p in pubs))
    return pubs


def test_speed_and_wave_direction_reach_the_model_status(rig):
    velocity, odom, direction = _publishers(rig)
    rig.sea(0.6, 0.5)
    heading = 0.3
    rig.probe.publish_imu(0.0, heading)
    assert rig.until(lambda: rig.node.core.input_clock.count['imu'] > 0)
    st = rig.fresh_status('model')
    assert values(st)['speed_source'] == 'none: 0 assumed' and values(st)['encounter_angle_source'] == \
        'beam seas assumed'
    assert rig.fresh_status('inputs').message == 'all inputs fresh'          # optional: not a note there
    msg = TwistStamped()
    msg.twist.linear.x = 6.0
    velocity.publish(msg)
    wave_from = heading - 0.5 * math.pi                      # from starboard: 90 deg
    direction.publish(Float64(data=wave_from))
    st = rig.fresh_status('model', lambda s: values(s)['speed_source'] == 'measured'
                          and values(s)['encounter_angle_source'] == 'heading and wave/direction')
    v = values(st)
    assert float(v['speed_m_per_s']) == 6.0
    assert float(v['encounter_angle_deg']) == pytest.approx(90.0, abs=2.0)      # the filter's heading
    o = Odometry()
    o.twist.twist.linear.x = 3.0
    odom.publish(o)
    assert rig.until(lambda: rig.node.core.speed == 3.0)
    # bad values are rejected with their class, the last good ones kept
    before = rig.node.core.counters.rejected['speed_nonfinite']
    msg.twist.linear.x = float('nan')
    velocity.publish(msg)
    direction.publish(Float64(data=float('inf')))
    msg.twist.linear.x = 100.0
    velocity.publish(msg)
    c = rig.node.core.counters
    assert rig.until(lambda: c.rejected['speed_nonfinite'] > before and c.rejected['speed_too_large'] > 0
                     and c.rejected['wave_direction_nonfinite'] > 0)
    assert rig.node.core.speed == 3.0 and rig.node.core.wave_direction == pytest.approx(wave_from)


@pytest.mark.parametrize('rig', [{'wave_direction_convention': 'compass'}], indirect=True)
def test_a_compass_wave_direction_is_converted_to_enu(rig):
    _, _, direction = _publishers(rig)
    direction.publish(Float64(data=math.radians(90.0)))      # waves from the east, clockwise from north
    assert rig.until(lambda: rig.node.core.wave_direction is not None)
    assert rig.node.core.wave_direction == pytest.approx(0.0, abs=1e-12)     # east is ENU 0


def test_the_encounter_angle_follows_circ_1228():
    """0 head sea, 90 deg waves from starboard, 180 following (heading ENU, direction the waves come from)."""
    h = 1.0
    assert encounter_angle(h, h) == pytest.approx(0.0)
    assert encounter_angle(h, h - math.pi / 2) == pytest.approx(math.pi / 2)
    assert encounter_angle(h, h + math.pi) == pytest.approx(math.pi)
    assert encounter_angle(h, h + math.pi / 2) == pytest.approx(3 * math.pi / 2)     # from port: 270 deg


@pytest.mark.parametrize('rig', [{'vessel': 'baghfalaki2012_150m_viscous.yaml', 'guidance_period': 1.0,
                                  'guidance_max_speed': 4.0, 'guidance_speed_step': 1.0,
                                  'guidance_angle_step': math.radians(30.0), 'sea_mode': 'spectral'}],
                         indirect=True)
def test_a_following_sea_at_resonant_encounter_raises_synchronous_roll_and_the_advice_clears_it(rig):
    """Hs 2 m, Tp 6 s from the east, the ship heading west (following sea, encounter angle 180 deg) at 2.7 m/s:
    the encounter period of the spectral peak is near the roll period (8.5 s), Circ.1228's synchronous roll. The
    guidance status says so and names the nearest change; making that change clears it.
    """
    velocity, _, direction = _publishers(rig)
    hs_pub = rig.probe.node.create_publisher(Float64, 'wave/significant_height', 10)
    tp_pub = rig.probe.node.create_publisher(Float64, 'wave/peak_period', 10)
    assert rig.until(lambda: hs_pub.get_subscription_count() and tp_pub.get_subscription_count())
    speed, heading = 2.7, math.pi                       # ENU: heading west; waves from the east (ENU 0)
    msg = TwistStamped()

    def feed(until, speed, heading, timeout=60.0):
        msg.twist.linear.x = speed
        last = [-math.inf]

        def step():
            # the inputs at 10 Hz (an IMU's rate, not the spin loop's): publishing at every spin kept the node's
            # executor thread busy enough to starve the sea-state and guidance workers of the GIL for tens of s
            if time.monotonic() - last[0] >= 0.1:
                last[0] = time.monotonic()
                hs_pub.publish(Float64(data=2.0))
                tp_pub.publish(Float64(data=6.0))
                direction.publish(Float64(data=0.0))
                velocity.publish(msg)
                rig.probe.publish_imu(0.0, heading)
            return until()
        return rig.until(step, timeout=timeout)

    def guidance(pred=lambda v: True):
        found = []
        def check():
            st = rig.probe.status(rig.name('guidance'))
            if st is not None and 'Circ.1228' in st.message or (st is not None and 'no Circ.1228' in st.message):
                if pred(values(st)):
                    found[:] = [st]
                    return True
            return False
        return check, found

    check, found = guidance(lambda v: v.get('synchronous_roll') == 'true')
    assert feed(check, speed, heading), rig.probe.status(rig.name('guidance'))
    st = found[0]
    v = values(st)
    assert level_of(st) == 1 and 'synchronous_roll' in st.message and 'clears with' in st.message
    assert float(v['encounter_angle_deg']) == pytest.approx(180.0, abs=5.0)
    assert abs(float(v['encounter_period_s']) / float(v['roll_period_s']) - 1.0) <= 0.3
    new_speed = float(v['clearing_speed_kn']) * 1852.0 / 3600.0
    new_heading = heading - math.radians(float(v['clearing_course_change_deg']))   # compass +: clockwise
    check, found = guidance(lambda v: v.get('synchronous_roll') == 'false')
    assert feed(check, new_speed, new_heading), rig.probe.status(rig.name('guidance'))
    assert level_of(found[0]) == 0, found[0].message


def _regular_events(duration=30.0, rate=10.0, speed=None, wave_from=None, heading=0.0, omega=0.9, amplitude=0.5):
    """Replay events: a regular wave, the IMU at the heading, optionally a speed and a wave direction."""
    from rollyaw_ros.io.recording import Event
    out = [Event(0.0, 'frequency', omega), Event(0.0, 'amplitude', amplitude)]
    if speed is not None:
        out.append(Event(0.0, 'velocity', speed))
    if wave_from is not None:
        out.append(Event(0.0, 'wave_direction', wave_from))
    for k in range(int(duration * rate)):
        t = k / rate
        out.append(Event(t, 'imu', (0.02 * math.sin(omega * t), heading)))
    return out


def test_at_rest_and_beam_on_the_underway_inputs_change_nothing(vessel):
    """Speed 0 and waves from the beam give exactly the rows of a replay without the underway inputs."""
    from rollyaw_ros.app.parameters import defaults
    from rollyaw_ros.app.replay import Replay
    values = dict(defaults(), vessel='baghfalaki2012_150m.yaml', sea_state_source='topics')
    plain = Replay(values, vessel).run(_regular_events(), [1.0, 5.0])
    beam = Replay(values, vessel).run(_regular_events(speed=0.0, wave_from=-0.5 * math.pi), [1.0, 5.0])
    np.testing.assert_array_equal(np.array(plain), np.array(beam))


def test_a_regular_wave_met_underway_is_judged_at_its_encounter_frequency(vessel):
    """A 0.55 rad/s wave from ahead is met at omega_e = omega + omega^2 U / g: at U = 3.45 m/s near the roll
    natural frequency (0.74 rad/s), a synchronous-roll WARN the ship at rest (omega/wn = 0.74) does not get; the
    filter runs its wave component at the encounter frequency.
    """
    from rollyaw_ros.app.parameters import defaults
    from rollyaw_ros.app.replay import Replay
    from rollyaw_ros.core.encounter import encounter_frequency
    values = dict(defaults(), vessel='baghfalaki2012_150m_viscous.yaml', sea_state_source='topics')
    omega = 0.55
    rest = Replay(values, vessel)
    rest.run(_regular_events(omega=omega, amplitude=0.2), [5.0])
    assert rest.core.resonance.level == 0 and rest.core.resonance.ratio == pytest.approx(0.75, abs=0.05)
    head = Replay(values, vessel)            # heading ENU 0 (east), waves from the east: head sea
    head.run(_regular_events(omega=omega, amplitude=0.2, speed=3.45, wave_from=0.0, heading=0.0), [5.0])
    core = head.core
    assert core.sea.underway[0] == pytest.approx(3.5) and core.sea.underway[1] == pytest.approx(math.pi)
    we = float(encounter_frequency(omega, 3.5, math.pi, core.vessel.g))
    assert core.resonance.level >= 1 and abs(core.resonance.ratio - 1.0) < 0.1, core.resonance
    assert core.estimator.filter.omega == pytest.approx(we, rel=1e-9)        # the filter's wave component
    v = dict(dict(core.statuses(30.0))['resonance'].values)
    assert v['underway_speed_m_per_s'] == pytest.approx(3.5) and v['underway_relative_heading_deg'] == \
        pytest.approx(180.0)
    rest.close()
    head.close()


def test_a_spectral_sea_met_underway_has_its_statistics_at_the_encounter_frequency(vessel):
    """The node's spectral statistics (rollyaw/sea_statistics, the exceedance rule) at the quantized speed and
    heading equal core.statistics.response_statistics at them, and differ from the ship at rest.
    """
    from rollyaw_ros.app.parameters import defaults
    from rollyaw_ros.app.replay import Replay
    from rollyaw_ros.core.seastate import SpectralSea
    from rollyaw_ros.core.statistics import response_statistics
    from rollyaw_ros.io.recording import Event
    values = dict(defaults(), vessel='baghfalaki2012_150m_viscous.yaml', sea_state_source='topics',
                  sea_mode='spectral')
    ev = [Event(0.0, 'velocity', 4.1), Event(0.0, 'wave_direction', 0.0)]
    for k in range(60):
        t = 0.1 * k
        ev += [Event(t, 'significant_height', 2.0), Event(t, 'peak_period', 9.0),
               Event(t, 'imu', (0.0, 0.25 * math.pi))]         # waves from the east, heading north-east
    rep = Replay(values, vessel)
    rep.run(ev, [5.0])
    core = rep.core
    speed, beta = core.sea.underway
    assert speed == 4.0 and math.degrees(beta) == pytest.approx(135.0)      # bow quartering (alpha 45 deg)
    st = response_statistics(core.vessel, SpectralSea(2.0, 9.0), duration=values['exceedance_duration'],
                             angle=values['roll_limit_angle'], speed=speed, heading=beta)
    got = core.result.statistics
    assert got['roll_significant_amplitude_rad'] == pytest.approx(st.roll_significant_amplitude, rel=1e-12)
    rest = response_statistics(core.vessel, SpectralSea(2.0, 9.0), duration=values['exceedance_duration'],
                               angle=values['roll_limit_angle'])
    assert abs(got['roll_significant_amplitude_rad'] / rest.roll_significant_amplitude - 1.0) > 0.05
    rep.close()
