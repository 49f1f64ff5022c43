"""rollyaw_node with the sea state estimated from the IMU (issue 13 item 3), through real topics.

A 300+ s window is far too slow in real time, so these tests run the node on ROS simulated time
(``use_sim_time`` and a ``/clock`` publisher here) and publish the IMU roll and heading of an independent truth
(truth/rk4_truth.py; the paper's vessel, linear damping, JONSWAP Hs 0.4 m, Tp 10 s: the paper's lightly
damped roll is 10-15 deg rms already), sampled at 1 Hz as ships' motion units commonly are, in lock step with the
clock: each sample is published once the node's clock shows its time, so the node timestamps it exactly as a
real-time node would. The node's timers, input ages and the estimator's schedule all run on that clock
(docs/node.md, *Sea state from the IMU*). Windows: sea_window 600 s, sea_min_window 300 s, an estimate every 60 s.
"""
import math

import numpy as np
import pytest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float64
from test_node_harness import LATCHED, Rig, values

from rollyaw_ros.app.sea_estimate_worker import ESTIMATE_FIELDS
from rollyaw_ros.core.seastate import SpectralSea
from rollyaw_ros.ros.convert import level_of, stamp_seconds, table_columns
from rollyaw_ros.truth.rk4_truth import Scenario, simulate

T0 = 1000.0          # s: the simulated clock's start (not 0: nothing may assume it)
RATE = 1.0           # Hz of the IMU samples
HS = 0.4             # m
SIM = {'use_sim_time': True, 'sea_window': 600.0, 'sea_min_window': 300.0, 'sea_estimate_period': 60.0,
       'update_rate': 10.0, 'diagnostic_period': 1.0,
       'imu_timeout': 3600.0,    # settle() ticks the clock past the last IMU sample as long as the worker needs
       'guidance_period': 0.0,   # no polar table of the estimated sea (7 s of CPU in a worker thread; not tested here)
       'quiescence_period': 0.0}  # no quiet-window table (4 s of this test; test_node_decision_support has it)


def truth(gm_factor, duration):
    sc = Scenario('t', sea='jonswap', hs=HS, omega=2 * math.pi / 10.0, components=150, gm_factor=gm_factor)
    from rollyaw_ros.io.vessel_file import load_vessel, resolve_vessel_path
    vessel = load_vessel(resolve_vessel_path('baghfalaki2012_150m.yaml'))
    return simulate(vessel, sc, duration, RATE, 1, np.random.default_rng(7), 0.002, 0.002)


class SimRig:
    """A Rig on simulated time: :meth:`step` advances /clock and publishes what belongs to that instant."""

    def __init__(self, context, **params):
        self.rig = Rig(context, connect=False, **dict(SIM, **params))
        n, p = self.rig.probe.node, self.rig.probe
        n.destroy_publisher(p.freq)                      # no wave/* publisher at all unless a test makes one
        n.destroy_publisher(p.amp)
        self.clock = n.create_publisher(Clock, '/clock', 10)
        self.hs = n.create_publisher(Float64, 'wave/significant_height', 10)
        self.tp = n.create_publisher(Float64, 'wave/peak_period', 10)
        p.listen(PointCloud2, 'rollyaw/sea_state_estimate', 'estimate', LATCHED)
        p.listen(PointCloud2, 'rollyaw/sea_statistics', 'sea_statistics', LATCHED)
        self.node = self.rig.node
        self.t = T0
        self.step(T0)
        assert self.rig.until(lambda: self.clock.get_subscription_count() and p.imu.get_subscription_count()
                              and self.hs.get_subscription_count() and self.tp.get_subscription_count())

    def step(self, t, roll=None, yaw=None, hs=None, tp=None):
        """Set the clock to ``t`` (s), then publish the wave values and the IMU sample of that instant."""
        self.t = t
        msg = Clock()
        msg.clock.sec, msg.clock.nanosec = int(t), int(round((t - int(t)) * 1e9))
        self.clock.publish(msg)
        assert self.rig.until(lambda: abs(self.node.now() - t) < 1e-6), f'the node clock never reached {t}'
        count = self.node.core.input_clock.count
        seen = dict(count)
        if hs is not None:
            self.hs.publish(Float64(data=hs))
            self.tp.publish(Float64(data=tp))
        if roll is not None:
            self.rig.probe.publish_imu(roll, yaw)
        # one wait for all of this instant's messages (each its own topic: taken in any order at clock t)
        self.rig.until(lambda: (hs is None or count['peak_period'] > seen['peak_period'])
                       and (roll is None or count['imu'] > seen['imu']), timeout=0.5)   # the IMU best effort

    def feed(self, run, start, stop, **wave):
        """The truth's samples of [start, stop) s (record time) at T0 + t."""
        for k in range(int(round(start * RATE)), int(round(stop * RATE))):
            self.step(T0 + run.t[k], run.roll_meas[k, 0], run.yaw_meas[k, 0], **wave)

    def settle(self, predicate, timeout=30.0):
        """Let the workers finish (the estimator's and the spectral model's; wall time, clock held: a spectral
        result may wait for its worker's duty, app/workers.py), then tick the clock until ``predicate``.
        """
        def done():
            if self.node.core.sea.working():
                return False
            self.step(self.t + 0.1)
            return predicate()
        assert self.rig.until(done, timeout), 'condition never met'

    def estimates(self):
        return [{n: float(c[0]) for n, c in table_columns(m).items()} | {'stamp': stamp_seconds(m.header)}
                for _, m in self.rig.probe.got['estimate']]

    def close(self):
        self.rig.close()


@pytest.fixture
def sim(ros_context, request):
    r = SimRig(ros_context, **getattr(request, 'param', {}))
    yield r
    r.close()


@pytest.mark.parametrize('sim', [{'sea_state_source': 'imu'}], indirect=True)
def test_imu_source_runs_the_filter_on_the_estimate_and_warns_of_a_changed_gm(sim):
    run = truth(0.8, 420.0)                              # GM 20 % below the vessel file's
    sim.feed(run, 0.0, 280.0)
    # before the first valid estimate no sea state: the data-driven model runs (issue 23), and says so
    assert sim.node.core.result is None and sim.node.core.runner.measured
    assert 'data-driven model' in sim.rig.probe.status(sim.rig.name('model')).message
    sim.feed(run, 280.0, 420.0)
    def running_on_the_estimate():
        used = [e for e in sim.estimates() if e['in_use'] == 1.0 and e['valid'] == 1.0]
        return sim.node.core.estimator is not None and used and sim.node.core.estimator.filter.hs == pytest.approx(
            used[-1]['hs_m'])
    sim.settle(running_on_the_estimate)          # the filter takes a new sea at the next tick
    got = sim.estimates()
    assert list(table_columns(sim.rig.probe.last('estimate'))) == list(ESTIMATE_FIELDS)
    first = got[0]
    assert first['valid'] == 0.0 and first['window_s'] < 300 and first['stamp'] == pytest.approx(first['t_s'])
    used = [e for e in got if e['in_use'] == 1.0]
    assert used and used[-1]['valid'] == 1.0
    e = used[-1]
    assert e['tp_s'] == pytest.approx(10.0, rel=0.1) and e['hs_m'] == pytest.approx(HS, rel=0.35)
    assert sim.node.core.result.sea == SpectralSea(e['hs_m'], e['tp_s'], e['gamma'])   # the filter's sea
    assert sim.node.core.estimator.filter.hs == pytest.approx(e['hs_m'])
    sim.settle(lambda: level_of(sim.rig.probe.status(sim.rig.name('stability'))) == 1)
    st = sim.rig.probe.status(sim.rig.name('stability'))
    v = values(st)
    assert st.message.startswith('GM differs from the vessel file: GM ')
    assert float(v['gm_change']) == pytest.approx(-0.2, abs=0.05) and float(v['gm_sigma_m']) > 0
    assert float(v['gm_file_m']) == pytest.approx(sim.node.core.vessel.gm) and float(v['window_s']) >= 300
    model = values(sim.rig.probe.status(sim.rig.name('model')))
    assert model['sea_state_source'].startswith('sea_state_source imu: IMU estimate Hs ')
    assert model['sea_estimate_valid'] == 'true' and float(model['sea_estimate_hs_sigma_m']) > 0
    inputs = sim.rig.probe.status(sim.rig.name('inputs'))
    assert level_of(inputs) == 0 and 'wave/significant_height not used' in inputs.message
    # The filter publishes from the tick that gave it the sea; the message arrives over DDS some time later.
    sim.settle(lambda: sim.rig.probe.count('state') > 0)


@pytest.mark.parametrize('sim', [{'sea_state_source': 'auto'}], indirect=True)
def test_auto_falls_back_to_the_estimate_when_the_topics_go_stale_and_returns(sim):
    run = truth(1.0, 420.0)
    stats = lambda: {n: float(c[0]) for n, c in table_columns(sim.rig.probe.last('sea_statistics')).items()}  # noqa
    sim.feed(run, 0.0, 360.0, hs=HS, tp=10.0)           # a wave radar on the topics, every sample
    sim.settle(lambda: sim.node.core.sea.source.held is not None)
    assert sim.node.core.sea.source.in_use(sim.t) == 'topics' and sim.node.core.result.sea == SpectralSea(HS, 10.0, 3.3)
    sim.feed(run, 360.0, 400.0)                          # the topics stop: stale after 5 s
    held = sim.node.core.sea.source.held
    assert sim.node.core.sea.source.in_use(sim.t) == 'imu'
    # The statistics are published when the worker's result is used; the filter takes the sea at the next tick.
    sim.settle(lambda: sim.rig.probe.count('sea_statistics') and stats()['hs_m'] == sim.node.core.sea.source.held[0]
               and sim.node.core.estimator.filter.hs == sim.node.core.sea.source.held[0])
    assert stats()['hs_m'] != HS and held is not None
    sim.feed(run, 400.0, 410.0, hs=0.5, tp=11.0)         # back
    sim.settle(lambda: stats()['hs_m'] == 0.5 and stats()['tp_s'] == 11.0 and sim.node.core.estimator.filter.hs == 0.5)
    assert sim.node.core.sea.source.in_use(sim.t) == 'topics'
    assert sim.node.core.result.sea == SpectralSea(0.5, 11.0, 3.3)
    st = sim.rig.probe.status(sim.rig.name('stability'))
    assert level_of(st) in (0, 3), st.message            # GM as in the file: no stability warning


def test_the_new_parameters_change_at_runtime_with_their_rules(rig):
    from rclpy.parameter import Parameter
    node = rig.node
    worker = node.core.sea.estimates
    assert node.set_parameters([Parameter('sea_state_source', value='auto')])[0].successful
    assert node.core.sea.source.source == 'auto' and node.core.sea.estimates is worker          # the window is kept
    assert node.set_parameters([Parameter('gm_tolerance', value=0.2)])[0].successful
    assert node.core.sea.estimates is worker and worker.estimator.options.gm_tolerance == 0.2
    assert node.set_parameters([Parameter('sea_min_window', value=200.0)])[0].successful
    assert worker.estimator.options.min_window == 200.0
    assert node.set_parameters([Parameter('sea_window', value=900.0)])[0].successful
    assert node.core.sea.estimates is not worker                                        # a new window
    assert node.core.sea.estimates.estimator.options.window == 900.0
    assert node.core.sea.source.hold == 900.0
    assert node.set_parameters([Parameter('sea_state_source', value='imu')])[0].successful
    bad = node.set_parameters([Parameter('sea_mode', value='regular')])[0]
    assert not bad.successful and 'needs sea_mode auto or spectral' in bad.reason
    assert node.set_parameters([Parameter('sea_state_source', value='auto')])[0].successful
    bad = node.set_parameters([Parameter('sea_min_window', value=1000.0)])[0]
    assert not bad.successful and 'must be <= sea_window' in bad.reason
    assert node.set_parameters([Parameter('sea_estimate_period', value=0.0)])[0].successful
    assert 'sea_estimate_period is 0' in rig.fresh_status('stability').message


@pytest.mark.parametrize('rig', [{'sea_state_source': 'auto', 'sea_mode': 'regular'}], indirect=True)
def test_auto_with_a_regular_sea_mode_needs_the_wave_topics(rig):
    # The IMU estimate is a spectral sea: with sea_mode regular, auto is the topics alone, so a wave input that
    # never arrives is a WARN (before: reported as optional, "the IMU sea-state estimate is used").
    st = rig.fresh_status('inputs', lambda s: level_of(s) == 1)
    assert 'never received' in st.message and 'IMU sea-state estimate' not in st.message
    assert rig.node.core.sea.source.in_use(rig.node.now() + 1e6) == 'topics'


@pytest.mark.parametrize('rig', [{'sea_state_source': 'auto'}], indirect=True)
def test_auto_takes_the_wave_topics_as_optional(rig):
    st = rig.fresh_status('inputs')
    assert 'never received' not in st.message and 'IMU sea-state estimate' in st.message
