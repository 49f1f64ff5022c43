"""Decision support through real topics (issue 25): a parametric-roll onset fed to the node as IMU messages
raises the latched alarm and the ERROR status; a quiet sea gives a high quiet-window probability on
rollyaw/quiescence and a rough one a low one; `rollyaw replay` writes the same as columns.

The onset runs on ROS simulated time (``use_sim_time`` and a ``/clock`` published here, each IMU sample
published once the node's clock shows its time, as in test_node_seastate.py): roll at an 8 s period with
pitch at half of it (the 2:1 relation), sampled at 1 Hz with 0.5 deg noise on both, the roll amplitude
growing at 0.06 1/s from 90 s on (the detector's warm-up: 10 roll periods).
"""
import math

import numpy as np
import pytest
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Bool
from test_node_harness import LATCHED, values

from rollyaw_ros.app.frames import quaternion_from_roll_yaw
from rollyaw_ros.app.parameters import defaults
from rollyaw_ros.app.quiet_flow import QUIESCENCE_FIELDS
from rollyaw_ros.app.replay import WATCH_COLUMNS, Replay, columns
from rollyaw_ros.io.recording import Event
from rollyaw_ros.ros.convert import level_of, stamp_seconds, table_columns

DEG = math.pi / 180.0
T0 = 500.0           # s: the simulated clock's start
RATE = 1.0           # Hz: the IMU (a ship's motion unit on its network)
PERIOD = 8.0         # s: the roll period
ONSET = 90.0         # s after T0: the roll starts to grow
GROWTH = 0.06        # 1/s


def onset_record(duration, seed=0):
    """(t, roll, pitch) of a 2:1 locked roll/pitch pair whose roll grows from ONSET on (rad; t from 0)."""
    t = np.arange(0.0, duration, 1.0 / RATE)
    w = 2 * math.pi / PERIOD
    rng = np.random.default_rng(seed)
    amp = 2 * DEG * np.exp(GROWTH * np.maximum(t - ONSET, 0.0))
    roll = amp * np.cos(w * t + 0.4) + 0.5 * DEG * rng.standard_normal(t.size)
    pitch = 1.5 * DEG * np.cos(2 * w * t - 1.1) + 0.5 * DEG * rng.standard_normal(t.size)
    return t, roll, pitch


SIM = {'connect': False, 'use_sim_time': True, 'diagnostic_period': 2.0, 'imu_timeout': 3600.0}


class SimClock:
    """The rig's node on a simulated clock published here: :meth:`step` sets it, :meth:`imu` publishes a sample
    once the node's clock shows its time (so the node stamps it as a real-time node would).
    """

    def __init__(self, rig):
        self.rig, self.node = rig, rig.node
        self.clock = rig.probe.node.create_publisher(Clock, '/clock', 10)
        p = rig.probe
        assert rig.until(lambda: self.clock.get_subscription_count() and p.imu.get_subscription_count()
                         and p.freq.get_subscription_count() and p.amp.get_subscription_count())

    def step(self, t):
        msg = Clock()
        msg.clock.sec, msg.clock.nanosec = int(t), int(round((t - int(t)) * 1e9))
        self.clock.publish(msg)
        assert self.rig.until(lambda: abs(self.node.now() - t) < 1e-6), f'the node clock never reached {t}'

    def imu(self, t, roll, yaw, pitch=0.0):
        self.step(t)
        seen = self.node.core.input_clock.count['imu']
        self.rig.probe.publish_imu(roll, yaw, raw=quaternion_from_roll_yaw(roll, yaw, pitch))
        self.rig.until(lambda: self.node.core.input_clock.count['imu'] > seen, timeout=0.5)   # best effort


@pytest.mark.parametrize('rig', [dict(SIM, update_rate=1.0, motion_model='off', quiescence_period=0.0)],
                         indirect=True)
def test_a_parametric_onset_raises_the_latched_alarm_and_the_error_status(rig):
    node, probe = rig.node, rig.probe
    probe.listen(Bool, 'rollyaw/parametric_roll', 'parametric', LATCHED)
    sim = SimClock(rig)
    t, roll, pitch = onset_record(140.0)
    alarm_at = None
    for k in range(t.size):
        sim.imu(T0 + t[k], roll[k], 0.3, pitch[k])
        if alarm_at is None and node.core.parametric.alarm:
            alarm_at = t[k]
    assert node.core.input_clock.count['imu'] >= 0.95 * t.size          # best effort: almost all delivered
    doubled = ONSET + math.log(2.0) / GROWTH
    assert alarm_at is not None and ONSET < alarm_at <= doubled + 3 * PERIOD, alarm_at
    assert rig.until(lambda: any(m.data for _, m in probe.got['parametric']))
    assert probe.got['parametric'][0][1].data is False                      # false at start (latched), then true
    name = rig.name('parametric_roll')
    for k in range(1, 4):                            # the diagnostics timer runs on the simulated clock too
        sim.step(T0 + t[-1] + k)
    assert rig.until(lambda: rig.probe.status(name) is not None and level_of(rig.probe.status(name)) == 2)
    status = rig.probe.status(name)
    v = values(status)
    assert status.message.startswith('parametric roll: pitch/roll frequency ratio')
    assert float(v['frequency_ratio']) == pytest.approx(2.0, abs=0.1)
    assert float(v['phase_lock']) > 0.8 and float(v['indicator']) >= 1.0
    assert float(v['roll_period_s']) == pytest.approx(PERIOD, rel=0.05)
    assert float(v['growth_rate_per_s']) == pytest.approx(GROWTH, rel=0.3)


def _quiet_table(rig, sim, start, amplitude):
    """The last rollyaw/quiescence table after 20 s (simulated, from ``start`` s) on a regular wave of
    ``amplitude`` m with the IMU roll of that wave at 10 Hz (0.49 rad of roll per m at 0.9 rad/s on the paper
    vessel; without an IMU the filter's prior leaves the heel unknown by about 11 deg and no window is quiet
    with confidence).
    """
    core = rig.node.core
    sim.step(start)
    rig.probe.sea(0.9, amplitude)
    k = 0
    while not (core.result is not None and core.result.sea.amplitude == amplitude):   # applied at a tick
        k += 1
        assert k < 50, 'the sea state was never applied'
        sim.step(start + 0.01 * k)
    start += 0.01 * k
    for k in range(200):
        t = start + 0.1 * (k + 1)
        sim.imu(t, 0.49 * amplitude * math.sin(0.9 * t), 0.3)
    seen = len(rig.probe.got['quiescence'])
    sim.step(start + 21.1)                          # past the next evaluation (quiescence_period 1 s)
    assert rig.until(lambda: len(rig.probe.got['quiescence']) > seen)
    msg = rig.probe.got['quiescence'][-1][1]
    return msg, table_columns(msg)


@pytest.mark.parametrize('rig', [dict(SIM, update_rate=10.0, quiescence_horizon=30.0)], indirect=True)
def test_a_quiet_sea_gives_a_high_quiescent_probability_and_a_rough_one_a_low_one(rig):
    rig.probe.listen(PointCloud2, 'rollyaw/quiescence', 'quiescence')
    sim = SimClock(rig)
    quiet_msg, quiet = _quiet_table(rig, sim, T0, 0.01)     # 0.28 deg of roll
    assert list(quiet) == list(QUIESCENCE_FIELDS)
    start = quiet['t_offset_s']
    np.testing.assert_allclose(start, 0.5 * np.arange(start.size))          # window starts on the 0.5 s grid
    assert start[-1] == pytest.approx(30.0 - 10.0)                          # horizon minus window
    assert quiet['quiescent_probability'][0] > 0.95
    assert quiet['quiescent_wait_s'][0] == pytest.approx(0.0, abs=0.5)
    assert 0 <= quiet['no_quiet_window_probability'][0] < 0.05
    assert np.all(quiet['quiescent_probability_se'] <= 0.02)
    assert stamp_seconds(quiet_msg.header) == pytest.approx(T0 + 21.1, abs=0.2)   # the forecast origin: a tick
    name = rig.name('quiescence')
    assert rig.until(lambda: rig.probe.status(name) is not None)
    st = rig.probe.status(name)
    assert level_of(st) == 0 and st.message.startswith('P(|roll| < 2.5 deg for the next 10 s)')
    assert float(values(st)['quiescent_probability']) > 0.95

    # the same quiet sea with a roll-rate limit below its rate (0.25 deg/s), set as `ros2 param set` does
    client = AsyncParameterClient(rig.probe.node, rig.node.get_name())
    assert rig.until(lambda: client.services_are_ready(), timeout=5.0)

    def set_rate_limit(value):
        future = client.set_parameters([Parameter('quiescence_roll_rate_limit', value=value)])
        assert rig.until(future.done, timeout=5.0) and future.result().results[0].successful
    set_rate_limit(0.05 * DEG)
    _, tight = _quiet_table(rig, sim, T0 + 30.0, 0.0101)     # a new amplitude, so the helper sees it applied
    assert tight['quiescent_probability'][0] < 0.05
    assert rig.until(lambda: '|roll rate| < 0.05 deg/s' in (rig.probe.status(name).message or ''))
    set_rate_limit(0.0)

    _, rough = _quiet_table(rig, sim, T0 + 60.0, 1.0)      # 28 deg of roll: never below 2.5 deg for 10 s
    assert rough['quiescent_probability'][0] < 0.05
    assert rough['no_quiet_window_probability'][0] > 0.9
    assert np.all(rough['quiescent_probability'] < 0.05)


def test_replay_writes_the_alarm_and_the_quiet_window_columns(vessel):
    """The same core offline: the onset as a recording (t_s, roll_rad, yaw_rad, pitch_rad) gives
    parametric_roll 0 before the onset and 1 after it; a regular wave gives quiescent probabilities in [0, 1].
    """
    t, roll, pitch = onset_record(140.0)
    events = [Event(float(t[k]), 'imu', (float(roll[k]), 0.3, float(pitch[k])), None) for k in range(t.size)]
    events += [Event(0.0, 'frequency', 0.9), Event(0.0, 'amplitude', 0.05)]
    rep = Replay(dict(defaults(), vessel='baghfalaki2012_150m.yaml', sea_state_source='topics'), vessel)
    rows = np.array(rep.run(events, [5.0]))
    rep.close()
    names = columns([5.0])
    assert names[-len(WATCH_COLUMNS):] == list(WATCH_COLUMNS)
    col = {n: rows[:, i] for i, n in enumerate(names)}
    before, after = col['t_s'] < ONSET, col['t_s'] > ONSET + math.log(2.0) / GROWTH + 3 * PERIOD
    assert before.sum() > 80 and after.sum() > 10
    assert np.all(col['parametric_roll'][before] == 0) and np.all(col['parametric_roll'][after] == 1)
    assert np.all(col['parametric_roll_indicator'][after] >= 1.0)
    p = col['quiescent_probability']
    assert np.isfinite(p[col['t_s'] > 5.0]).all() and np.all((p[np.isfinite(p)] >= 0) & (p[np.isfinite(p)] <= 1))
    # a growing roll of tens of degrees leaves no quiet window: the probability falls with it
    assert p[-1] < 0.05 < 0.5 < np.median(p[before & (col['t_s'] > 30.0)])
