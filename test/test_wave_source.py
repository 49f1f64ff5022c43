"""wave_source: its simulated ship reproduces the core's RAO, its sweep stays in the vessel table, its IMU is
valid; and the README's demo chain (installed wave_source + installed rollyaw_node, two processes) raises
and clears the resonance warning while the IMU updates the filter.
"""
import math
import signal
import subprocess

import numpy as np
import pytest
from colcon_support import ros2run_resolve
from rclpy.parameter import Parameter
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64
from test_node_harness import Probe, make_executor, spin_until, values

from rollyaw_ros.analysis.model_simulation import SeaSimulator
from rollyaw_ros.core.groups import group_model
from rollyaw_ros.core.rao import compute_rao
from rollyaw_ros.core.timedomain import fit_harmonic, make_forcing, simulate
from rollyaw_ros.ros.convert import imu_roll_yaw
from rollyaw_ros.ros.node import status_name
from rollyaw_ros.ros.wave_source import WaveSource, triangle


def test_triangle_sweep_shape():
    assert [triangle(t, 10.0) for t in (0.0, 5.0, 10.0, 15.0, 20.0, 25.0)] == pytest.approx(
        [0.0, 0.5, 1.0, 0.5, 0.0, 0.5])


def test_simulator_steps_are_the_exact_solution_and_settle_on_the_core_rao(vessel):
    omega, amp, dt = 0.40, 0.5, 0.05
    sim = SeaSimulator(vessel)
    n = int(400 / dt)
    x = np.array([sim.step(omega, amp, dt).copy() for _ in range(n)])
    t = dt * np.arange(1, n + 1)
    model = group_model(vessel, omega, case='full')
    exact = simulate(model, np.concatenate([[0.0], t]), '0,0,0,0', make_forcing(model, 'harmonic', amp))
    np.testing.assert_allclose(x, exact.x[1:], rtol=0, atol=1e-9)
    # The free oscillation decays with a 27 s time constant at 0.40 rad/s: after 300 s only the forced
    # response is left, Re(D Z e^{i w t}) with the core's coupled RAO (wave elevation cos(w t) at start).
    tail = t > 300
    roll, _ = fit_harmonic(t[tail], x[tail, 0], omega)
    yaw_rate, _ = fit_harmonic(t[tail], x[tail, 3], omega)
    rao = compute_rao(vessel.coefficients(omega))
    assert roll == pytest.approx(amp * complex(rao.Z4c[()]), rel=1e-3)
    assert yaw_rate == pytest.approx(1j * omega * amp * complex(rao.Z6c[()]), rel=1e-3)


@pytest.mark.parametrize('omega', [0.40, 0.90, 0.74])
def test_simulator_started_at_sea_is_in_the_steady_state_at_once(vessel, omega):
    amp, dt = 0.5, 0.05
    sim = SeaSimulator(vessel)
    sim.start(omega, amp)
    x = np.array([sim.step(omega, amp, dt).copy() for _ in range(400)])
    t = dt * np.arange(1, 401)
    rao = compute_rao(vessel.coefficients(omega))
    roll, resid = fit_harmonic(t, x[:, 0], omega)
    assert roll == pytest.approx(amp * complex(rao.Z4c[()]), rel=1e-6) and resid < 1e-6 * abs(roll)


def test_simulator_keeps_the_wave_phase_across_frequency_changes(vessel):
    sim, dt = SeaSimulator(vessel), 0.05
    for _ in range(100):
        sim.step(0.40, 0.5, dt)
    for _ in range(60):
        sim.step(0.50, 0.5, dt)
    phase = 0.40 * 100 * dt + 0.50 * 60 * dt
    assert sim.z[4:] == pytest.approx([math.cos(phase), math.sin(phase)], abs=1e-9)


def test_wave_source_node_sweeps_inside_the_table_and_publishes_a_valid_imu(ros_context, vessel):
    node = WaveSource(context=ros_context, parameter_overrides=[
        Parameter('sweep_period', value=1.0), Parameter('publish_rate', value=50.0),
        Parameter('imu_rate', value=50.0), Parameter('log_period', value=0.0)])
    probe = Probe(ros_context)
    probe.listen(Float64, 'wave/frequency', 'w')
    probe.listen(Float64, 'wave/amplitude', 'd')
    probe.listen(Imu, 'imu', 'imu', qos_profile_sensor_data)
    executor = make_executor(ros_context, node, probe.node)
    try:
        assert spin_until(executor, lambda: probe.count('w') > 100 and probe.count('imu') > 50, timeout=10)
        w = np.array([m.data for _, m in probe.got['w']])
        lo, hi = vessel.omega_range
        assert w.min() >= lo and w.max() <= hi and w.max() - w.min() > 0.8 * (hi - lo)
        assert {m.data for _, m in probe.got['d']} == {0.5}
        for _, msg in probe.got['imu']:
            (roll, yaw), bad = imu_roll_yaw(msg)
            assert bad is None and math.isfinite(roll) and math.isfinite(yaw)
            assert msg.header.frame_id == 'imu_link' and msg.linear_acceleration_covariance[0] == -1.0
        result = node.set_parameters([Parameter('frequency', value=2.0)])[0]
        assert not result.successful and 'outside the vessel table' in result.reason
        assert node.set_parameters([Parameter('mode', value='fixed')])[0].successful
        n = probe.count('w')
        assert spin_until(executor, lambda: probe.count('w') > n + 5)
        assert {m.data for _, m in probe.got['w'][n + 1:]} == {0.40}
    finally:
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        probe.destroy()


def test_wave_source_irregular_mode_publishes_the_sea_and_a_physical_imu(ros_context):
    node = WaveSource(context=ros_context, parameter_overrides=[
        Parameter('mode', value='irregular'), Parameter('significant_height', value=3.0),
        Parameter('publish_rate', value=50.0), Parameter('imu_rate', value=50.0), Parameter('log_period', value=0.0)])
    probe = Probe(ros_context)
    for topic, key in (('wave/frequency', 'w'), ('wave/amplitude', 'd'), ('wave/significant_height', 'hs'),
                       ('wave/peak_period', 'tp')):
        probe.listen(Float64, topic, key)
    probe.listen(Imu, 'imu', 'imu', qos_profile_sensor_data)
    executor = make_executor(ros_context, node, probe.node)
    try:
        assert spin_until(executor, lambda: probe.count('hs') > 10 and probe.count('imu') > 50, timeout=15)
        assert {m.data for _, m in probe.got['hs']} == {3.0} and {m.data for _, m in probe.got['tp']} == {8.5}
        assert {m.data for _, m in probe.got['d']} == {1.5}
        assert all(m.data == pytest.approx(2 * math.pi / 8.5) for _, m in probe.got['w'])
        rolls = [imu_roll_yaw(m)[0][0] for _, m in probe.got['imu']]
        assert all(math.isfinite(r) and abs(r) < math.radians(60) for r in rolls)
        assert node._irr is not None and node._irr.omega.size == 200 and node._irr.b44q > 0
        # a peak period whose peak frequency lies outside the table is refused
        result = node.set_parameters([Parameter('peak_period', value=4.0)])[0]
        assert not result.successful and 'outside the vessel table' in result.reason
        # a new sea restarts the irregular simulation; back to a regular sweep keeps the ship where it is
        assert node.set_parameters([Parameter('significant_height', value=1.0)])[0].successful
        assert node._irr is None
        n = probe.count('hs')
        assert spin_until(executor, lambda: probe.count('hs') > n + 5 and node._irr is not None)
        assert node._irr.sea.hs == 1.0
        assert node.set_parameters([Parameter('mode', value='fixed')])[0].successful
        n = probe.count('d')
        assert spin_until(executor, lambda: probe.count('d') > n + 5)
        assert {m.data for _, m in probe.got['d'][n + 1:]} == {0.5}
    finally:
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        probe.destroy()


MODEL = status_name('/rollyaw_node', 'model')


def test_demo_chain_two_installed_processes(colcon_install, ros_context):
    """wave_source + rollyaw_node as the README runs them (fast sweep): warning raised, then cleared."""
    install, env = colcon_install
    procs = []
    for exe, args in (('rollyaw_node', ['-p', 'diagnostic_period:=0.2']),
                      ('wave_source', ['-p', 'sweep_period:=2.0', '-p', 'publish_rate:=20.0'])):
        _, path = ros2run_resolve(exe, env)
        procs.append(subprocess.Popen([path, '--ros-args', *args], env=env, stdout=subprocess.PIPE,
                                      stderr=subprocess.STDOUT, text=True))
    probe = Probe(ros_context)
    executor = make_executor(ros_context, probe.node)
    try:
        flags = lambda: [m.data for _, m in probe.got['resonance']]     # noqa: E731
        # 0.30 -> 1.20 rad/s in 2 s and back: resonance (0.74) after ~1 s, clear again above ~0.89 rad/s.
        assert spin_until(executor, lambda: flags()[-2:] == [True, False], timeout=30), flags()
        assert spin_until(executor, lambda: probe.status(MODEL) is not None
                          and int(values(probe.status(MODEL)).get('imu_updates_accepted', 0)) > 20,
                          timeout=10)
    finally:
        outs = []
        for proc in procs:
            proc.send_signal(signal.SIGINT)
        for proc in procs:
            try:
                outs.append(proc.communicate(timeout=15)[0])
            except subprocess.TimeoutExpired:
                proc.kill()
                outs.append(proc.communicate()[0])
        executor.shutdown(timeout_sec=1.0)
        probe.destroy()
    assert [p.returncode for p in procs] == [0, 0], outs
    assert 'resonance ERROR' in outs[0] or 'resonance WARN' in outs[0], outs[0]


def test_a_whole_number_for_a_double_parameter_is_that_number(ros_context):
    # As rollyaw_node: `-p frequency:=1` is rcl's INTEGER, which rclpy alone refuses for a double.
    from rclpy.parameter import Parameter

    from rollyaw_ros.ros.wave_source import WaveSource
    node = WaveSource(context=ros_context, parameter_overrides=[Parameter('mode', value='fixed'),
                                                                 Parameter('frequency', value=1)])
    try:
        p = node.get_parameter('frequency')
        assert p.type_ == Parameter.Type.DOUBLE and p.value == 1.0
        assert node.set_parameters([Parameter('amplitude', value=2)])[0].successful
        assert node.get_parameter('amplitude').value == 2.0
    finally:
        node.destroy_node()
