"""Shared harness of the node tests (imported by test_node*.py and test_wave_source*.py), with its own checks.

A :class:`Probe` is a plain rclpy node that publishes the rollyaw_node inputs and records every output
(with receive times). :func:`spin_until` spins an executor until a condition holds, so no test sleeps a
fixed time. Real DDS on localhost, in the domain conftest.py locked for this run.
"""
import tempfile
import time
from pathlib import Path

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from rclpy.time import Time
from sensor_msgs.msg import Imu, PointCloud2
from std_msgs.msg import Bool, Float64

from rollyaw_ros.ros.convert import level_of, quaternion_from_roll_yaw, table_columns
from rollyaw_ros.ros.node import RollYawNode, status_name

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
_COUNTER = [0]
ROOT_CONFIG = Path(__file__).resolve().parent.parent / 'config' / 'rollyaw.yaml'


def spin_until(executor, predicate, timeout=5.0, step=0.02):
    """Spin ``executor`` until ``predicate()`` is true (True) or ``timeout`` seconds pass (False)."""
    deadline = time.monotonic() + timeout
    while True:
        if predicate():
            return True
        if time.monotonic() > deadline:
            return False
        executor.spin_once(timeout_sec=step)


def spin_for(executor, seconds, step=0.02):
    """Spin for a while (only where a test must show that something does NOT happen)."""
    spin_until(executor, lambda: False, timeout=seconds, step=step)


class Probe:
    """Publishes wave/frequency, wave/amplitude, imu (under ``namespace``) and records all outputs."""

    def __init__(self, context, namespace=''):
        _COUNTER[0] += 1
        self.node = rclpy.create_node(f'probe_{_COUNTER[0]}', namespace=namespace or '/', context=context)
        n = self.node
        self.freq = n.create_publisher(Float64, 'wave/frequency', 10)
        self.amp = n.create_publisher(Float64, 'wave/amplitude', 10)
        self.imu = n.create_publisher(Imu, 'imu', qos_profile_sensor_data)
        self.got = {k: [] for k in ('state', 'forecast', 'rao', 'resonance', 'diagnostics', 'frequency', 'imu_in')}
        self._sub(Imu, 'rollyaw/state', 'state', 10)
        self._sub(PointCloud2, 'rollyaw/forecast', 'forecast', 10)
        self._sub(PointCloud2, 'rollyaw/rao', 'rao', LATCHED)
        self._sub(Bool, 'rollyaw/resonance', 'resonance', LATCHED)
        self._sub(DiagnosticArray, '/diagnostics', 'diagnostics', 50)

    def _sub(self, kind, topic, key, qos):
        # Without rclpy's default incompatible-QoS/type handlers: a test's probe does not need their warning,
        # and each is one more entity the executor scans per message (test_node_hardening's 10,000 messages).
        self.node.create_subscription(kind, topic, lambda m: self.got[key].append((time.monotonic(), m)), qos,
                                      event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False))

    def listen(self, kind, topic, key, qos=10):
        """Record another topic under ``key``."""
        self.got.setdefault(key, [])
        self._sub(kind, topic, key, qos)

    def sea(self, omega, amplitude=None):
        self.freq.publish(Float64(data=float(omega)))
        if amplitude is not None:
            self.amp.publish(Float64(data=float(amplitude)))

    def publish_imu(self, roll, yaw, covariance=1e-4, raw=None):
        msg = Imu()
        msg.header.stamp = self.node.get_clock().now().to_msg()
        msg.header.frame_id = 'imu_link'
        o = msg.orientation
        o.x, o.y, o.z, o.w = raw if raw is not None else quaternion_from_roll_yaw(roll, yaw)
        msg.orientation_covariance[0] = covariance
        msg.linear_acceleration_covariance[0] = -1.0
        self.imu.publish(msg)

    def last(self, key):
        return self.got[key][-1][1] if self.got[key] else None

    def count(self, key):
        return len(self.got[key])

    def statuses(self, name, since=0, stamped_from=None):
        """Every DiagnosticStatus named ``name`` received after the ``since``-th diagnostics message (and, given
        ``stamped_from`` in ns, only from arrays stamped at or after it).
        """
        return [s for _, arr in self.got['diagnostics'][since:]
                if stamped_from is None or Time.from_msg(arr.header.stamp).nanoseconds >= stamped_from
                for s in arr.status if s.name == name]

    def status(self, name):
        found = self.statuses(name)
        return found[-1] if found else None

    def destroy(self):
        self.node.destroy_node()


def values(status):
    """{key: value} of a DiagnosticStatus."""
    return {kv.key: kv.value for kv in status.values}


def rao_fields(msg):
    """{field name: value} of a rollyaw/rao message (its one row; names from its fields)."""
    return {name: float(col[0]) for name, col in table_columns(msg).items()}


def stamp_s(msg):
    """header.stamp of a message in s."""
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


def make_executor(context, *nodes):
    executor = SingleThreadedExecutor(context=context)
    for n in nodes:
        executor.add_node(n)
    return executor


# The paper's vessel (linear damping only): the numbers these tests compare with the core are the paper's.
# The node's default vessel adds quadratic roll damping (equivalent linear damping at the sea state), tested in
# test_node_sea.py. The pair timeout is short: Rig.sea sends a frequency and then its amplitude, and a test
# that changes only one of them would otherwise wait 2 s for its partner.
PAPER_VESSEL = 'baghfalaki2012_150m.yaml'
# vessel_dirs: the shipped vessel files and the temporary directory the tests write theirs in.
FAST = {'update_rate': 50.0, 'diagnostic_period': 0.1, 'summary_period': 0.0, 'vessel': PAPER_VESSEL,
        'vessel_dirs': ['config/vessels', tempfile.gettempdir()],
        'sea_state_source': 'topics',
        'sea_pair_timeout': 0.3}


class Rig:
    """A rollyaw_node (parameter overrides) + a probe on one executor, connected before use."""

    def __init__(self, context, namespace='', cli_args=None, connect=True, **overrides):
        params = dict(FAST, **overrides)
        kwargs = {'namespace': namespace} if namespace else {}
        if cli_args:
            kwargs['cli_args'] = cli_args
        self.node = RollYawNode(context=context, parameter_overrides=[Parameter(k, value=v) for k, v in
                                                                      params.items()], **kwargs)
        self.probe = Probe(context, namespace=namespace)
        self.executor = make_executor(context, self.node, self.probe.node)
        p = self.probe
        assert not connect or self.until(lambda: p.freq.get_subscription_count() and p.amp.get_subscription_count()
                                         and p.imu.get_subscription_count() and p.count('diagnostics')), \
            'probe never connected'

    def name(self, kind):
        """The full diagnostic status name of ``kind`` ('resonance', 'inputs', 'model') of this rig's node."""
        return status_name(self.node.get_fully_qualified_name(), kind)

    def until(self, predicate, timeout=5.0):
        return spin_until(self.executor, predicate, timeout)

    def sea(self, omega, amplitude):
        """Publish a sea state and wait until the node runs on it (its filter too: at rest and beam-on the wave
        itself, underway the wave met at its encounter frequency).
        """
        from rollyaw_ros.core.seastate import RegularWave
        self.probe.sea(omega, amplitude)
        core = self.node.core
        assert self.until(lambda: core.response is not None and core.response.omega == omega
                          and core.result is not None and core.result.sea == RegularWave(omega, amplitude)
                          and core.estimator is not None and core.estimator.filter.sea is core.runner.sea)

    def fresh_status(self, name, predicate=lambda s: True, timeout=5.0):
        """The first status named ``name`` (or of that kind: 'resonance', 'inputs', 'model') published from
        now on that satisfies ``predicate``.
        """
        if ':' not in name:
            name = self.name(name)
        start = self.probe.count('diagnostics')
        found = []

        def check():
            found[:] = [s for s in self.probe.statuses(name, since=start) if predicate(s)]
            return bool(found)
        assert self.until(check, timeout), f'no {name} status satisfying the condition; last: ' \
                                           f'{self.probe.status(name)}'
        return found[0]

    def close(self):
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        self.probe.destroy()


# ------------------------------------------------------------------------------------ the harness's own checks

def test_spin_until_reports_timeout_and_success(ros_context):
    probe = Probe(ros_context)
    executor = make_executor(ros_context, probe.node)
    try:
        t0 = time.monotonic()
        assert spin_until(executor, lambda: False, timeout=0.2) is False
        assert 0.2 <= time.monotonic() - t0 < 1.0
        got = []
        probe.node.create_subscription(Float64, 'wave/frequency', lambda m: got.append(m.data), 10)
        assert spin_until(executor, lambda: probe.freq.get_subscription_count() > 0, timeout=5.0)
        probe.sea(0.5)
        assert spin_until(executor, lambda: got, timeout=5.0)
        assert got == [0.5]
    finally:
        executor.shutdown(timeout_sec=1.0)
        probe.destroy()


def test_level_of_reads_byte_levels():
    from diagnostic_msgs.msg import DiagnosticStatus
    s = DiagnosticStatus()
    s.level = DiagnosticStatus.ERROR
    assert level_of(s) == 2
