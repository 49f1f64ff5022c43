"""A bare rclpy node with exactly rollyaw_node's subscriptions and publications and no computation: the
baseline of ``bench/bench_node.py``'s CPU rows (issue 26 item 4).

Entities (the node's own tables, :mod:`rollyaw_ros.ros.topics` and :mod:`rollyaw_ros.ros.qos`, so the two can
never drift apart; the bench also compares both nodes' topics and types on the graph):

* subscriptions: the six ``wave/*`` inputs (reliable, depth 10) and ``imu``, ``velocity``, ``odom`` (sensor data
  QoS: best effort, depth 5), each with ``QoSOverridingOptions`` like the node's;
* publications: ``rollyaw/state`` (Imu) and ``rollyaw/forecast`` (a PointCloud2 table of
  ``forecast_horizon / forecast_step`` = 30 rows) from a 20 Hz timer, the latched tables (``rollyaw/rao`` on
  every ``wave/frequency`` message, ``rollyaw/resonance`` and ``rollyaw/parametric_roll`` once at start, the
  others never, as the node with a regular wave), ``/diagnostics`` at 1 Hz with seven statuses of the node's
  size (:data:`STATUS_SHAPES`) and ``rollyaw/quiescence`` (101 rows) at 1 Hz, each publisher without rclpy's
  default event handlers, like the node's outputs.

The callbacks only keep the latest value (the IMU's quaternion, each wave input) and fill the messages from it:
what any node with these inputs and outputs must do, with nothing of the node's filter, model or diagnostics.
Spun by rclpy's SingleThreadedExecutor, as rollyaw_node is (:func:`rollyaw_ros.ros.main.run`).

    python bench/bare_node.py --ros-args -r __ns:=/bench_bare
"""
from __future__ import annotations

import os
import sys

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')      # as rollyaw_node sets it

import numpy as np  # noqa: E402
import rclpy  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue  # noqa: E402
from rclpy.executors import ExternalShutdownException  # noqa: E402
from std_msgs.msg import Bool  # noqa: E402

from rollyaw_ros.app.rollyaw_core import INPUTS  # noqa: E402
from rollyaw_ros.ros import qos  # noqa: E402
from rollyaw_ros.ros.tables import Table  # noqa: E402
from rollyaw_ros.ros.topics import OUTPUTS, SENSOR_INPUTS, TABLES, WAVE_INPUTS  # noqa: E402

UPDATE_RATE = 20.0        # Hz: the node's default update_rate
DIAGNOSTIC_PERIOD = 1.0   # s: the node's default diagnostic_period
FORECAST_ROWS = 30        # the node's default forecast_horizon 30 s / forecast_step 1 s
# (kind, message characters, values, characters of all keys, characters of all values) of the node's seven
# statuses, measured on rollyaw_node with a regular wave and a 100 Hz IMU (the bench's load).
STATUS_SHAPES = (('resonance', 50, 11, 187, 65), ('inputs', 263, 45, 1030, 72), ('model', 44, 49, 718, 1202),
                 ('stability', 67, 13, 184, 39), ('guidance', 69, 1, 17, 3), ('parametric_roll', 52, 10, 133, 49),
                 ('quiescence', 132, 8, 121, 35))
QUIESCENCE_ROWS = 101     # window starts 0 ... 50 s on the 0.5 s grid (quiescence_horizon 60 s, window 10 s)


def _texts(n, chars, stem):
    """``n`` strings of ``chars`` characters in all (the node's keys or values, in size)."""
    base, extra = divmod(chars, max(n, 1))
    return [(stem * (base + 1))[:base + (1 if i < extra else 0)] for i in range(n)]


class BareNode:
    """The entities of rollyaw_node (module docstring) on an rclpy node named ``name``."""

    def __init__(self, name='bare_node'):
        self.node = node = rclpy.create_node(name)
        opts = qos.overridable
        self.pubs = {key: node.create_publisher(kind, topic, qos.copy(profile), event_callbacks=qos.no_default_events(),
                                                qos_overriding_options=opts())
                     for key, (kind, topic, profile) in OUTPUTS.items()}
        self.latest = {}
        for key, kind in WAVE_INPUTS.items():
            node.create_subscription(kind, INPUTS[key], self._wave(key), qos.copy(qos.INPUT),
                                     qos_overriding_options=opts())
        for key, kind in SENSOR_INPUTS.items():
            node.create_subscription(kind, INPUTS[key], self._sensor(key), qos.copy(qos.IMU),
                                     qos_overriding_options=opts())
        rows = {'forecast': FORECAST_ROWS, 'quiescence': QUIESCENCE_ROWS}
        self.tables = {key: Table(fields, rows.get(key, 1), 'base_link') for key, fields in TABLES.items()}
        self.quiet = np.zeros((QUIESCENCE_ROWS, len(TABLES['quiescence'])))
        self.forecast = np.zeros((FORECAST_ROWS, len(TABLES['forecast'])))
        self.forecast[:, 0] = np.arange(1, FORECAST_ROWS + 1, dtype=float)
        self.rao = np.zeros((1, len(TABLES['rao'])))
        self.state = self.pubs['state'].msg_type()
        self.state.header.frame_id = 'base_link'
        self.state.linear_acceleration_covariance[0] = -1.0
        prefix = node.get_fully_qualified_name().lstrip('/')
        self.shapes = [(f'{prefix}: {kind}', 'm' * message,
                        list(zip(_texts(n, keys, 'key_'), _texts(n, values, '0.1'))))
                       for kind, message, n, keys, values in STATUS_SHAPES]
        self.pubs['resonance'].publish(Bool(data=False))
        self.pubs['parametric_roll'].publish(Bool(data=False))
        node.create_timer(1.0 / UPDATE_RATE, self._on_update)
        node.create_timer(DIAGNOSTIC_PERIOD, self._on_diagnostics)

    def _wave(self, key):
        def callback(msg):
            self.latest[key] = msg.data
            if key == 'frequency':                 # the node publishes the RAO once per frequency message
                self.rao[0, 0] = msg.data
                self.pubs['rao'].publish(self.tables['rao'].message(self._stamp(), self.rao))
        return callback

    def _sensor(self, key):
        def callback(msg):
            self.latest[key] = msg.orientation if key == 'imu' else msg
        return callback

    def _stamp(self):
        return self.node.get_clock().now().seconds_nanoseconds()

    def _on_update(self):
        now = self.node.get_clock().now()
        msg = self.state
        msg.header.stamp = now.to_msg()
        q = self.latest.get('imu')
        if q is not None:
            o = msg.orientation
            o.x, o.y, o.z, o.w = q.x, q.y, q.z, q.w
            self.forecast[:, 1] = q.x
        self.pubs['state'].publish(msg)
        self.pubs['forecast'].publish(self.tables['forecast'].message(now.seconds_nanoseconds(), self.forecast))

    def _on_diagnostics(self):
        msg = DiagnosticArray()
        msg.header.stamp = self.node.get_clock().now().to_msg()
        msg.status = [DiagnosticStatus(name=name, message=message, hardware_id='bare', level=DiagnosticStatus.OK,
                                       values=[KeyValue(key=k, value=v) for k, v in values])
                      for name, message, values in self.shapes]
        self.pubs['diagnostics'].publish(msg)
        # the node's quiet windows, every quiescence_period (1 s, as the diagnostics here)
        self.pubs['quiescence'].publish(self.tables['quiescence'].message(self._stamp(), self.quiet))


def main(args=None):
    rclpy.init(args=args)
    bare = BareNode()
    try:
        rclpy.spin(bare.node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        bare.node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
