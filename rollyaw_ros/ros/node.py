"""``ros2 run rollyaw_ros rollyaw_node``: the ROS 2 shell around the application core (topics: docs/node.md).

Wiring only: parameters, subscriptions, publishers and timers, each callback one call of
:class:`~rollyaw_ros.app.rollyaw_core.RollYawCore` (the decisions, the same object ``rollyaw replay`` drives),
the core's outputs turned into messages (:mod:`rollyaw_ros.ros.convert`). Every callback is guarded
(:func:`~rollyaw_ros.ros.callbacks.guarded`): an unexpected exception is logged and counted, never fatal.
"""
from __future__ import annotations

import functools
import os
import sys

# The node's matrices are 4x4 to 14x14: BLAS threads gain nothing there and, competing with DDS threads
# and other nodes for the cores, made each matrix exponential 10x to 100x slower in measurements. Set before
# the first numpy import (an explicit OPENBLAS_NUM_THREADS in the environment wins).
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

from .main import quiet_startup_signals, run  # noqa: E402 - light; before the heavy imports below

quiet_startup_signals('rollyaw_node')

from typing import Any  # noqa: E402

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from rcl_interfaces.msg import SetParametersResult  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rclpy.timer import Timer  # noqa: E402 - annotations (already loaded by rclpy.node)
from std_msgs.msg import Bool  # noqa: E402

from ..app import parameters as P  # noqa: E402
from ..app.inputs import INPUTS
from ..app.rollyaw_core import RollYawCore  # noqa: E402
from ..app.status import STATUS_KINDS, status_name  # noqa: E402
from ..core.errors import bounded  # noqa: E402
from . import convert as rc  # noqa: E402
from . import parameter_descriptors, qos  # noqa: E402
from .callbacks import guarded  # noqa: E402
from .topics import OUTPUTS, SENSOR_INPUTS, TABLES, WAVE_INPUTS  # noqa: E402

NODE_NAME = 'rollyaw_node'
TIMERS = ('update_rate', 'diagnostic_period', 'summary_period')


class ConfigError(RuntimeError):
    """The node's startup parameters are invalid (the message gives every reason)."""


class RollYawNode(Node):
    """The rollyaw_node.

    Parameters
    ----------
    node_name : str
        The node's name (default ``rollyaw_node``).
    **kwargs
        To :class:`rclpy.node.Node` (context, parameter_overrides, namespace, cli_args ...).

    Raises
    ------
    ConfigError
        Invalid startup parameters, or topics that cannot be created (an invalid ``qos_overrides`` value).
    """

    def __init__(self, node_name: str = NODE_NAME, **kwargs: Any) -> None:
        super().__init__(node_name, **kwargs)
        values = parameter_descriptors.declare(self)
        reasons, vessel = P.check(values)
        if reasons:
            raise ConfigError(bounded('invalid parameters: ' + '; '.join(reasons), 2000))
        try:
            self._wire()
        except Exception as exc:  # noqa: BLE001 - an invalid qos_overrides.* value: a configuration error
            raise ConfigError(bounded(f'cannot create topics: {type(exc).__name__}: {exc}', 2000)) from exc
        self.core = RollYawCore(values, vessel, worker='thread', topics=self.topics)
        frame = values['frame_id']
        self._state_msg = rc.new_state_message(frame)
        rows = {'forecast': len(self.core.forecast_buf), 'guidance': 0, 'quiescence': 0}
        self._tables = {key: rc.Table(fields, rows.get(key, 1), frame) for key, fields in TABLES.items()}
        self.status_names = {k: status_name(self.get_fully_qualified_name(), k) for k in STATUS_KINDS}
        self._my_timers = {}
        self._configure_timers(TIMERS)
        parameter_descriptors.add_callbacks(self, self._validate_parameters, self._apply_parameters)
        self._flush()

    def _wire(self):
        opts, quiet = qos.overridable, qos.no_default_events
        self.pubs = {key: self.create_publisher(kind, topic, qos.copy(profile), event_callbacks=quiet(),
                                                qos_overriding_options=opts())
                     for key, (kind, topic, profile) in OUTPUTS.items()}
        subs = {name: self.create_subscription(kind, INPUTS[name], self._wave_callback(name), qos.copy(qos.INPUT),
                                               qos_overriding_options=opts())
                for name, kind in WAVE_INPUTS.items()}
        callbacks = {'imu': self._on_imu, 'velocity': self._on_velocity, 'odom': self._on_odom}
        for name, kind in SENSOR_INPUTS.items():
            subs[name] = self.create_subscription(kind, INPUTS[name], callbacks[name], qos.copy(qos.IMU),
                                                  qos_overriding_options=opts())
        self.topics = {name: sub.topic_name for name, sub in subs.items()}   # resolved (remapped) names

    def now(self) -> float:
        """The node's clock in s (sim time with use_sim_time)."""
        return self.get_clock().now().nanoseconds * 1e-9

    @property
    def update_timer(self) -> Timer | None:
        """The timer that ticks the core (update_rate), or None."""
        return self._my_timers.get('update_rate')

    # ------------------------------------------------------------------------------------------ outputs
    def _flush(self):
        """Publish (or do) what the core has produced since the last call; stamped now unless it has its own."""
        outputs = self.core.drain()
        if not outputs:
            return
        stamp = self.get_clock().now().seconds_nanoseconds()
        for out in outputs:
            if out.topic == 'log':
                self._log(*out.value)
            elif out.topic in ('resonance', 'parametric_roll'):          # the latched alarms
                self.pubs[out.topic].publish(Bool(data=out.value))
            elif out.topic == 'set_parameter':
                self.set_parameters([Parameter(out.value[0], value=out.value[1])])
            else:                        # a table (one row, the guidance table's cells, the window starts)
                when = rc.stamp_of(out.t) if out.t is not None else stamp
                table = self._tables[out.topic]
                if out.topic in ('guidance', 'quiescence') and table.rows != len(out.value):
                    table.resize(len(out.value))
                self.pubs[out.topic].publish(table.message(when, out.value))

    def _log(self, level, text):
        log = self.get_logger()          # one call site per severity (rclpy ties a call site to one severity)
        if level == 'error':
            log.error(text)
        elif level == 'warning':
            log.warning(text)
        elif level == 'info':
            log.info(text)
        else:
            log.debug(text)

    # ------------------------------------------------------------------------------------------ inputs
    def _wave_callback(self, name):
        @guarded(INPUTS[name])
        def callback(self, msg):
            if name == 'wave_direction':
                self.core.on_wave_direction(self.now(), msg.data)
            elif name == 'spectrum':
                dims = msg.layout.dim
                self.core.on_wave(name, self.now(), (msg.data, [d.label for d in dims], [d.size for d in dims]))
            else:
                self.core.on_wave(name, self.now(), msg.data)
            self._flush()
        return functools.partial(callback, self)

    @guarded('velocity')
    def _on_velocity(self, msg):
        self.core.on_speed('velocity', self.now(), msg.twist.linear.x)      # body frame: forward speed
        self._flush()

    @guarded('odom')
    def _on_odom(self, msg):
        self.core.on_speed('odom', self.now(), msg.twist.twist.linear.x)    # child (body) frame, REP 105
        self._flush()

    @guarded('imu')
    def _on_imu(self, msg):
        q = msg.orientation
        if self.update_timer is not None:          # taken in order before the next tick (or other input)
            self.core.queue_imu(self.now(), (q.x, q.y, q.z, q.w), msg.orientation_covariance)
            return
        self.core.on_imu(self.now(), (q.x, q.y, q.z, q.w), msg.orientation_covariance)
        self._flush()

    # ------------------------------------------------------------------------------------------ timers
    @guarded('update timer')
    def _on_update(self):
        now = self.get_clock().now()
        out = self.core.tick(now.nanoseconds * 1e-9)
        self._flush()
        if out is None:
            return
        state, forecast = out
        rc.fill_state(self._state_msg, now.to_msg(), *state)
        self.pubs['state'].publish(self._state_msg)
        # The same stamp as the state: the forecast's origin is the state it was made from.
        self.pubs['forecast'].publish(self._tables['forecast'].message(now.seconds_nanoseconds(), forecast))

    @guarded('diagnostics timer')
    def _on_diagnostics(self):
        now = self.get_clock().now()
        msg = DiagnosticArray()
        msg.header.stamp = now.to_msg()
        hardware_id = self.core.values['hardware_id'] or self.core.vessel.name
        msg.status = [rc.status(self.status_names[kind], s, hardware_id)
                      for kind, s in self.core.statuses(now.nanoseconds * 1e-9)]
        self.pubs['diagnostics'].publish(msg)

    @guarded('summary timer')
    def _on_summary(self):
        self.get_logger().info(self.core.summary(self.now()))

    def _configure_timers(self, names):
        callbacks = {'update_rate': self._on_update, 'diagnostic_period': self._on_diagnostics,
                     'summary_period': self._on_summary}
        for name in names:
            old = self._my_timers.pop(name, None)
            if old is not None:
                self.destroy_timer(old)
            value = self.core.values[name]
            if value > 0:
                period = 1.0 / value if name == 'update_rate' else value
                self._my_timers[name] = self.create_timer(period, callbacks[name])

    # ------------------------------------------------------------------------------------------ parameters
    def _validate_parameters(self, parameters):
        """on-set callback: the core checks the whole new set (the reason names every fault, bounded)."""
        reason = self.core.validate({prm.name: prm.value for prm in parameters})
        return SetParametersResult(successful=not reason, reason=reason)

    @guarded('parameter update')
    def _apply_parameters(self, parameters):
        """post-set callback: the core applies the values; the node re-times and re-frames what is its own."""
        changed = self.core.apply(self.now(), {prm.name: prm.value for prm in parameters})
        values = self.core.values
        if changed & {'forecast_horizon', 'forecast_step'}:
            self._tables['forecast'].resize(len(self.core.forecast_buf))
        if 'frame_id' in changed:
            self._state_msg.header.frame_id = values['frame_id']
            for table in self._tables.values():
                table.resize(table.rows, values['frame_id'])
        if changed & set(TIMERS):
            self._configure_timers(changed & set(TIMERS))
        self._flush()

    def destroy_node(self) -> None:
        """Shut the core's workers down, then destroy the node."""
        self.core.shutdown()
        return super().destroy_node()


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run rollyaw_ros rollyaw_node [--ros-args ...]``.

    Parameters
    ----------
    args : list of str or None
        Command-line arguments (default ``sys.argv``).

    Returns
    -------
    int
        The exit code: 0 on a clean stop (a signal included), 1 on a startup error.
    """
    return run(RollYawNode, NODE_NAME, startup_errors=(ConfigError,), args=args)


if __name__ == '__main__':
    sys.exit(main())
