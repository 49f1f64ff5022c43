"""``ros2 run rollyaw_ros wave_source``: a demo sea for rollyaw_node (parameters in config/wave_source.yaml).

Modes (parameter ``mode``):

* ``sweep`` / ``fixed``: a regular wave. Publishes ``wave/frequency`` (std_msgs/Float64, rad/s) and
  ``wave/amplitude`` (Float64, m) at ``publish_rate``: a fixed sea state, or a triangular sweep across the
  vessel's table that passes resonance (0.74 rad/s) about 15 s after start.
* ``irregular``: a JONSWAP sea (``significant_height``, ``peak_period``, ``gamma``) of ``components``
  (>= 100) components with random phases (seed ``sea_seed``). Publishes ``wave/significant_height``
  (Float64, m) and ``wave/peak_period`` (Float64, s), and also ``wave/frequency`` = 2 pi / Tp and
  ``wave/amplitude`` = Hs / 2 (the regular wave of the same height and peak frequency), so a node that reads
  only the regular-wave inputs still runs.

With ``simulate_imu`` it also publishes ``imu`` (sensor_msgs/Imu): roll and heading of the simulated ship
(:mod:`rollyaw_ros.analysis.model_simulation`) plus white measurement noise. A vessel without quadratic roll damping
is solved exactly on the full (every-term) linear model; with it (the default vessel,
``baghfalaki2012_150m_viscous.yaml``) the true quadratic moment B44q |X4'| X4' bounds the roll (tens of
degrees at resonance for D <= 1 m instead of the linear model's thousands). The regular-wave simulation is
quasi-static in frequency: the equations at the current frequency drive the state carried over. Without
viscous damping, the paper's data are unstable between 0.640 and 0.736 rad/s (Table 1's damping matrix is
indefinite at 0.7 rad/s).
"""
from __future__ import annotations

import functools
import math
import os
import sys

# The node's matrices are 4x4 to 14x14: BLAS threads gain nothing there and, competing with DDS threads
# and other nodes for the cores, made each matrix exponential 10x to 100x slower in measurements. Set before
# the first numpy import (an explicit OPENBLAS_NUM_THREADS in the environment wins).
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

from .main import quiet_startup_signals, run  # noqa: E402 - light; before the heavy imports below

quiet_startup_signals('wave_source')

from typing import Any  # noqa: E402 - annotations; after the signals are taken

import numpy as np  # noqa: E402
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, SetParametersResult
from rclpy.node import Node
from rclpy.qos import QoSProfile, qos_profile_sensor_data
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64

from ..analysis.model_simulation import MIN_COMPONENTS, IrregularSeaSimulator, SeaSimulator
from ..app.frames import quaternion_from_roll_yaw
from ..core.angles import wrap_angle
from ..core.seastate import SpectralSea
from ..core.statistics import response_statistics
from ..core.vessel import VesselError
from ..io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path
from .parameter_descriptors import numbers_as_doubles, overrides_as_doubles

NODE_NAME = 'wave_source'


def _range(lo, hi):
    return {'floating_point_range': [FloatingPointRange(from_value=lo, to_value=hi, step=0.0)]}


# name: (default, description, descriptor extras, changeable at runtime)
PARAMETERS = {
    'vessel': (NODE_VESSEL_FILE, 'Vessel file (path or bare name in share/rollyaw_ros/config/vessels)', {},
               False),
    'mode': ('sweep', "'sweep' (triangle between sweep_start and sweep_end), 'fixed' (frequency) or "
             "'irregular' (JONSWAP significant_height, peak_period, gamma)",
             {'additional_constraints': 'one of: sweep, fixed, irregular'}, True),
    'frequency': (0.40, 'Wave frequency of the fixed sea state [rad/s]', _range(0.01, 10.0), True),
    'amplitude': (0.5, 'Wave amplitude D [m]', _range(0.0, 20.0), True),
    'sweep_start': (0.0, 'Sweep start [rad/s]; 0: the vessel table minimum', _range(0.0, 10.0), True),
    'sweep_end': (0.0, 'Sweep end [rad/s]; 0: the vessel table maximum', _range(0.0, 10.0), True),
    'sweep_period': (30.0, 'Time from sweep_start to sweep_end (and as long back) [s]', _range(1.0, 3600.0),
                     True),
    'significant_height': (2.0, 'Significant wave height Hs of the irregular sea [m]', _range(0.0, 20.0), True),
    'peak_period': (8.5, 'Peak period Tp of the irregular sea [s]', _range(2.0, 30.0), True),
    'gamma': (3.3, 'JONSWAP peak enhancement of the irregular sea (1: Pierson-Moskowitz)', _range(1.0, 20.0),
              True),
    'components': (200, 'Wave components of the irregular sea (random phases)', {'integer_range': [IntegerRange(
        from_value=MIN_COMPONENTS, to_value=5000, step=1)]}, False),
    'sea_seed': (1, 'Seed of the irregular sea\'s component frequencies and phases', {'integer_range': [
        IntegerRange(from_value=0, to_value=2 ** 31 - 1, step=1)]}, False),
    'publish_rate': (10.0, 'Rate of wave/frequency and wave/amplitude [Hz]', _range(0.1, 1000.0), False),
    'simulate_imu': (True, 'Publish a simulated imu from the full model', {}, False),
    'imu_rate': (20.0, 'Rate of the simulated imu [Hz]', _range(0.1, 1000.0), False),
    'roll_noise': (0.0087, 'Std of the white noise on simulated roll [rad]', _range(0.0, 1.0), True),
    'yaw_noise': (0.0087, 'Std of the white noise on simulated heading [rad]', _range(0.0, 1.0), True),
    'mean_heading': (0.0, 'Heading the simulated yaw oscillates about [rad]', _range(-math.pi, math.pi), True),
    'frame_id': ('imu_link', 'header.frame_id of the simulated imu', {}, True),
    'seed': (0, 'Seed of the measurement-noise generator', {'integer_range': [IntegerRange(
        from_value=0, to_value=2 ** 31 - 1, step=1)]}, False),
    'log_period': (5.0, 'Period of the one-line INFO log [s]; 0: off', _range(0.0, 3600.0), False),
}


def triangle(t: float, period: float) -> float:
    """0 -> 1 over ``period`` s, back to 0 over the next ``period`` s, repeating.

    Parameters
    ----------
    t : float
        Time, s.
    period : float
        Time of one leg, s.

    Returns
    -------
    float
        The triangle wave at ``t``, in [0, 1].
    """
    phase = (t / period) % 2.0
    return phase if phase <= 1.0 else 2.0 - phase


class WaveSource(Node):
    """The demo sea node (module docstring): regular or JONSWAP wave inputs, optionally a simulated IMU.

    Parameters
    ----------
    node_name : str
        The node's name.
    **kwargs
        Passed to ``rclpy.node.Node`` (``parameter_overrides``, ``context``, ...).

    Raises
    ------
    ValueError
        When the parameters are inconsistent (the reason; logged as FATAL by :func:`main`).
    """

    def __init__(self, node_name: str = NODE_NAME, **kwargs: Any) -> None:
        super().__init__(node_name, **kwargs)
        self._p = {}
        doubles = frozenset(name for name, spec in PARAMETERS.items() if isinstance(spec[0], float))
        overrides_as_doubles(self, doubles)          # `omega_start: 1` is 1.0, as rollyaw_node takes it
        for name, (default, text, extra, runtime) in PARAMETERS.items():
            desc = ParameterDescriptor(description=text, read_only=not runtime, **extra)
            self._p[name] = self.declare_parameter(name, default, desc).value
        problem = self._check(self._p)
        if problem:
            raise ValueError(problem)
        self._vessel = load_vessel(resolve_vessel_path(self._p['vessel']))
        self._sim = SeaSimulator(self._vessel)
        self._irr = None
        self._rng = np.random.default_rng(self._p['seed'])
        self._t0 = self._now()
        self._omega = self._frequency_at(0.0)
        self._x = np.zeros(4)
        if self._p['mode'] == 'irregular':
            self._build_irregular()
        else:
            self._sim.start(self._omega, float(self._p['amplitude']))
        self._pub_w = self.create_publisher(Float64, 'wave/frequency', QoSProfile(depth=10))
        self._pub_d = self.create_publisher(Float64, 'wave/amplitude', QoSProfile(depth=10))
        self._pub_hs = self.create_publisher(Float64, 'wave/significant_height', QoSProfile(depth=10))
        self._pub_tp = self.create_publisher(Float64, 'wave/peak_period', QoSProfile(depth=10))
        self.create_timer(1.0 / self._p['publish_rate'], self._on_wave)
        self._imu_msg = None
        if self._p['simulate_imu']:
            self._pub_imu = self.create_publisher(Imu, 'imu', qos_profile_sensor_data)
            self._imu_msg = Imu()
            self._imu_msg.linear_acceleration_covariance[0] = -1.0
            self.create_timer(1.0 / self._p['imu_rate'], self._on_imu)
        if self._p['log_period'] > 0:
            self.create_timer(self._p['log_period'], self._on_log)
        self.add_pre_set_parameters_callback(functools.partial(numbers_as_doubles, doubles=doubles))
        self.add_on_set_parameters_callback(self._validate)
        self.add_post_set_parameters_callback(self._apply)
        self.get_logger().info(f'{self._vessel.name}: {self._describe()}, simulated imu '
                               f'{"on" if self._imu_msg is not None else "off"}')

    def _describe(self):
        p = self._p
        if p['mode'] == 'irregular':
            return (f'irregular JONSWAP Hs {p["significant_height"]:g} m, Tp {p["peak_period"]:g} s, gamma '
                    f'{p["gamma"]:g}, {p["components"]} components')
        lo, hi = self._sweep_range()
        what = (f'sweep {lo:g} -> {hi:g} rad/s every {p["sweep_period"]:g} s' if p['mode'] == 'sweep'
                else f'fixed {p["frequency"]:g} rad/s')
        return f'{what}, D {p["amplitude"]:g} m'

    def _now(self):
        return self.get_clock().now().nanoseconds * 1e-9

    def _check(self, p):
        if p['mode'] not in ('sweep', 'fixed', 'irregular'):
            return f"mode {p['mode']!r}: expected sweep, fixed or irregular"
        if not p['frame_id'] or ' ' in p['frame_id']:
            return 'frame_id must be non-empty, without spaces'
        try:
            vessel = getattr(self, '_vessel', None) or load_vessel(resolve_vessel_path(p['vessel']))
        except VesselError as exc:
            return f'vessel: {exc}'
        lo, hi = vessel.omega_range
        start, end = p['sweep_start'] or lo, p['sweep_end'] or hi
        wp = 2.0 * math.pi / p['peak_period']
        for name, value in (('sweep_start', start), ('sweep_end', end), ('frequency', p['frequency'])):
            if not bool(vessel.in_range(value)):
                return f'{name} {value:g} rad/s is outside the vessel table [{lo:g}, {hi:g}] rad/s'
        if not bool(vessel.in_range(wp)):
            return (f'peak_period {p["peak_period"]:g} s: its peak frequency {wp:.4g} rad/s is outside the vessel '
                    f'table [{lo:g}, {hi:g}] rad/s (Tp {2 * math.pi / hi:.3g}-{2 * math.pi / lo:.3g} s)')
        return None

    def _validate(self, parameters):
        merged = dict(self._p, **{prm.name: prm.value for prm in parameters if prm.name in self._p})
        problem = self._check(merged)
        return SetParametersResult(successful=problem is None, reason=problem or '')

    def _apply(self, parameters):
        before = dict(self._p)
        for prm in parameters:
            if prm.name in self._p:
                self._p[prm.name] = prm.value
        sea_keys = ('significant_height', 'peak_period', 'gamma')
        if self._p['mode'] == 'irregular' and (before['mode'] != 'irregular' or
                                               any(before[k] != self._p[k] for k in sea_keys)):
            self._irr = None               # rebuilt on the next tick (the linearization takes ~10 ms)
        elif self._p['mode'] != 'irregular' and before['mode'] == 'irregular':
            self._irr = None
            self._sim.z[:4] = self._x      # the regular wave takes over the ship where it is

    def _build_irregular(self):
        p = self._p
        sea = SpectralSea(p['significant_height'], p['peak_period'], p['gamma'])
        t = self._irr.t if self._irr is not None else 0.0
        self._irr = IrregularSeaSimulator(self._vessel, sea, n_components=p['components'], seed=p['sea_seed'])
        self._irr.t = t
        st = response_statistics(self._vessel, sea)
        self.get_logger().info(
            f'irregular sea {sea.describe()}: predicted significant roll amplitude '
            f'{math.degrees(st.roll_significant_amplitude):.1f} deg (2 sqrt(m0)), Tz {st.roll_tz:.1f} s, equivalent '
            f'roll damping {st.B44_eq:.3g} kg m^2/s; {100 * self._irr.outside_fraction:.1f} % of the wave energy '
            'lies outside the vessel table and is not simulated')

    def _sweep_range(self):
        lo, hi = self._vessel.omega_range
        return self._p['sweep_start'] or lo, self._p['sweep_end'] or hi

    def _frequency_at(self, t):
        if self._p['mode'] == 'fixed':
            return float(self._p['frequency'])
        if self._p['mode'] == 'irregular':
            return 2.0 * math.pi / self._p['peak_period']
        lo, hi = self._sweep_range()
        return lo + (hi - lo) * triangle(t, self._p['sweep_period'])

    def _on_wave(self):
        self._omega = self._frequency_at(self._now() - self._t0)
        self._pub_w.publish(Float64(data=self._omega))
        if self._p['mode'] == 'irregular':
            hs = float(self._p['significant_height'])
            self._pub_d.publish(Float64(data=0.5 * hs))
            self._pub_hs.publish(Float64(data=hs))
            self._pub_tp.publish(Float64(data=float(self._p['peak_period'])))
        else:
            self._pub_d.publish(Float64(data=float(self._p['amplitude'])))

    def _on_imu(self):
        dt = 1.0 / self._p['imu_rate']
        try:
            if self._p['mode'] == 'irregular':
                if self._irr is None:
                    self._build_irregular()
                x = self._irr.step(dt)
            else:
                x = self._sim.step(self._omega, float(self._p['amplitude']), dt)
        except ValueError as exc:
            self.get_logger().error(f'simulation: {exc}', throttle_duration_sec=5.0)
            return
        self._x = np.array(x[:4], dtype=float)
        p, msg = self._p, self._imu_msg
        roll = x[0] + p['roll_noise'] * self._rng.standard_normal()
        yaw = p['mean_heading'] + x[2] + p['yaw_noise'] * self._rng.standard_normal()
        msg.header.stamp = self.get_clock().now().to_msg()
        msg.header.frame_id = p['frame_id']
        o = msg.orientation
        o.x, o.y, o.z, o.w = quaternion_from_roll_yaw(roll, wrap_angle(yaw))
        cov = msg.orientation_covariance
        cov[0], cov[4], cov[8] = p['roll_noise'] ** 2, p['roll_noise'] ** 2, p['yaw_noise'] ** 2
        v = msg.angular_velocity
        v.x, v.y, v.z = float(x[1]), 0.0, float(x[3])
        self._pub_imu.publish(msg)

    def _on_log(self):
        x = self._x
        if self._p['mode'] == 'irregular':
            sea = f'Hs {self._p["significant_height"]:g} m, Tp {self._p["peak_period"]:g} s'
        else:
            sea = f'omega {self._omega:.3f} rad/s, D {self._p["amplitude"]:g} m'
        self.get_logger().info(sea + (f', simulated roll {math.degrees(x[0]):+.1f} deg, yaw '
                                      f'{math.degrees(x[2]):+.1f} deg' if self._imu_msg is not None else ''))


def main(args: list[str] | None = None) -> int:
    """Entry point of ``ros2 run rollyaw_ros wave_source [--ros-args ...]``; returns the exit code.

    Parameters
    ----------
    args : list of str, optional
        Command-line arguments for ``rclpy.init`` (None: sys.argv).

    Returns
    -------
    int
        The process exit code (0; 1 for a bad configuration).
    """
    return run(WaveSource, NODE_NAME, startup_errors=(ValueError,), args=args)


if __name__ == '__main__':
    sys.exit(main())
