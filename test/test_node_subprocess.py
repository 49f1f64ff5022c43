"""The colcon-installed rollyaw_node, started exactly as ``ros2 run rollyaw_ros rollyaw_node --ros-args
--params-file ...`` starts it, driven over topics from this process and stopped by SIGINT or SIGTERM with
exit code 0 and no traceback, also when the signal arrives while it is starting up: in each start-up phase,
which the executable's phase trace proves, and from the first millisecond, where the signal either lands
before the package's first line (the documented window: the interpreter's default) or ends it with 0.
"""
import re
import signal
import subprocess

import numpy as np
import pytest
import yaml
from colcon_support import ros2run_resolve
from startup_support import Traced, parse_trace, run_cycle
from test_node_harness import Probe, make_executor, rao_fields, spin_until, stamp_s, values

from rollyaw_ros.core.damping import equivalent_vessel
from rollyaw_ros.core.rao import compute_rao
from rollyaw_ros.core.seastate import RegularWave
from rollyaw_ros.io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path
from rollyaw_ros.ros.convert import level_of
from rollyaw_ros.ros.node import status_name

STATUS_RESONANCE, STATUS_INPUTS, STATUS_MODEL = (status_name('/vessel/rollyaw_node', k)
                                                 for k in ('resonance', 'inputs', 'model'))


def _params_file(tmp_path):
    """Faster diagnostics and a short summary period, for the node in namespace /vessel (given after the
    installed config/rollyaw.yaml, which is keyed '/**' and so applies there too).
    """
    path = tmp_path / 'rollyaw_test.yaml'
    path.write_text(yaml.safe_dump({'/vessel/rollyaw_node': {'ros__parameters': {
        'diagnostic_period': 0.2, 'summary_period': 0.5, 'hardware_id': 'MV Test'}}}))
    return path


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_installed_node_over_topics_then_signal_exits_0(colcon_install, ros_context, tmp_path, sig):
    install, env = colcon_install
    _, exe = ros2run_resolve('rollyaw_node', env)
    installed = install / 'rollyaw_ros' / 'share' / 'rollyaw_ros' / 'config' / 'rollyaw.yaml'
    proc = subprocess.Popen([exe, '--ros-args', '--params-file', str(installed), '--params-file',
                             str(_params_file(tmp_path)), '-r', '__ns:=/vessel', '-p', 'frame_id:=hull'],
                            env=env, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    probe = Probe(ros_context, namespace='vessel')
    executor = make_executor(ros_context, probe.node)
    try:
        assert spin_until(executor, lambda: probe.freq.get_subscription_count() and probe.amp.get_subscription_count()
                          and probe.count('diagnostics'), timeout=30), 'installed node never came up'
        probe.sea(0.74, 0.5)
        assert spin_until(executor, lambda: probe.count('rao') and probe.count('state') and probe.count('forecast')
                          and probe.count('resonance') and probe.last('resonance').data is True, timeout=10)
        # The shipped default vessel has quadratic roll damping: the RAO at (0.74 rad/s, 0.5 m) is the
        # equivalent-linear one, 0.58 rad/m (16.7 deg at 0.5 m), not the linear table's 54.84 rad/m.
        eq, _ = equivalent_vessel(load_vessel(resolve_vessel_path(NODE_VESSEL_FILE)), RegularWave(0.74, 0.5))
        want = abs(compute_rao(eq.coefficients(0.74)).Z4c)
        assert rao_fields(probe.last('rao'))['Z4c_abs_rad_per_m'] == pytest.approx(want, rel=1e-9)
        assert probe.last('state').header.frame_id == 'hull'       # -p after the files wins
        # diagnostic_period 0.2 s from the file (the default is 1 s): the stamps of the last few messages
        n0 = probe.count('diagnostics')
        assert spin_until(executor, lambda: probe.count('diagnostics') >= n0 + 4, timeout=3)
        # (a status change publishes at once too: the median interval is the period)
        stamps = [stamp_s(m) for _, m in probe.got['diagnostics'][n0:]]
        assert sorted(stamps) == stamps and float(np.median(np.diff(stamps))) == pytest.approx(0.2, rel=0.25), stamps
        assert probe.last('forecast').width == 30
        assert spin_until(executor, lambda: probe.status(STATUS_RESONANCE) is not None
                          and level_of(probe.status(STATUS_RESONANCE)) == 1, timeout=5)   # in the band
        assert probe.status(STATUS_RESONANCE).hardware_id == 'MV Test'
        model = values(probe.status(STATUS_MODEL))
        assert model['vessel_file'].startswith(str(install)), model['vessel_file']   # from the install tree
        probe.sea(-1.0)
        assert spin_until(executor, lambda: probe.status(STATUS_INPUTS) is not None and
                          values(probe.status(STATUS_INPUTS))['rejected_frequency_nonpositive'] == '1', timeout=5)
        probe.sea(0.40, 0.5)
        assert spin_until(executor, lambda: probe.last('resonance').data is False, timeout=5)
        assert proc.poll() is None
    finally:
        proc.send_signal(sig)
        try:
            out, _ = proc.communicate(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, _ = proc.communicate()
        executor.shutdown(timeout_sec=1.0)
        probe.destroy()
    assert proc.returncode == 0, out
    assert 'Traceback' not in out, out
    assert 'another node named' not in out, out    # no namesake on the graph (probes are named probe_N)
    assert 'resonance WARN' in out and 'resonance OK' in out           # the level changes were logged
    assert re.search(r'omega 0\.\d{3} rad/s \(omega/wn [\d.]+\), D 0\.50 m, group', out)   # periodic summary


def test_installed_node_refuses_an_invalid_params_file(colcon_install, tmp_path):
    install, env = colcon_install
    _, exe = ros2run_resolve('rollyaw_node', env)
    bad = tmp_path / 'bad.yaml'
    bad.write_text(yaml.safe_dump({'/**': {'ros__parameters': {'roll_warning_angle': 0.6,
                                                                        'roll_limit_angle': 0.5}}}))
    proc = subprocess.run([exe, '--ros-args', '--params-file', str(bad)], env=env, capture_output=True,
                          text=True, timeout=30)
    assert proc.returncode == 1
    assert 'roll_limit_angle 0.5 rad must be >= roll_warning_angle 0.6 rad' in proc.stderr + proc.stdout
    assert 'Traceback' not in proc.stderr + proc.stdout


# Phases the trace shows when the signal is taken in each one: during the imports the process ends at once
# (nothing to clean up); later the step under way finishes, then executor, node and context are torn down.
PHASES_SEEN = {'imports': ['imports'], 'init': ['imports', 'init', 'shutdown', 'exit'],
               'node': ['imports', 'init', 'node', 'shutdown', 'exit'],
               'spin': ['imports', 'init', 'node', 'spin', 'shutdown', 'exit']}
NODE_UP = 'waiting for /wave/frequency and /wave/amplitude'   # the constructor's last INFO line (resolved names)


@pytest.mark.parametrize('phase', ['imports', 'init', 'node', 'spin'])
@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_signal_in_each_startup_phase_exits_0_without_traceback(colcon_install, sig, phase):
    """The signal is sent right after the phase's marker and the executable itself reports the phase it
    took it in. imports, init and node last milliseconds to a second, so the test-only hold keeps the main
    thread at the phase's start until the signal is taken; the phase's work (rclpy init, the constructor)
    then still runs, as it would for a signal landing in the middle of it.
    """
    _, env = colcon_install
    _, exe = ros2run_resolve('rollyaw_node', env)
    run = Traced([exe], env, trace='1' if phase == 'spin' else f'hold:{phase}')
    reached = run.wait_for_phase(phase)
    run.signal(sig)
    code, out = run.finish()
    assert reached, out
    phases, during, exit_code = parse_trace(out)
    assert during == phase, out
    assert code == 0 and 'Traceback' not in out and 'Exception ignored' not in out, out
    assert phases == PHASES_SEEN[phase], out
    assert exit_code == (None if phase == 'imports' else 0), out
    assert (NODE_UP in out) == (phase in ('node', 'spin')), out      # a constructor is never cut short


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_signal_in_the_first_milliseconds_ends_as_documented(colcon_install, sig):
    """From 0 ms on: a signal that lands before the package's first line (no phase marker) gets the
    interpreter's default (docs/node.md: SIGTERM kills, exit -15; SIGINT kills, exit -2, or Python's
    KeyboardInterrupt, exit -2 or 1 with its traceback); one that lands after it is taken by the executable
    (it says so) and ends it with exit 0, no traceback. Nothing else.
    """
    _, env = colcon_install
    _, exe = ros2run_resolve('rollyaw_node', env)
    seen = []
    for k, delay in enumerate((0.0, 0.002, 0.005, 0.01, 0.02, 0.03, 0.05, 0.08, 0.12, 0.2)):
        cycle = run_cycle(k, [exe], env, sig, delay)
        seen.append((delay, cycle.outcome))
        assert cycle.outcome in ('window', 'ok'), (delay, cycle.returncode, cycle.output)
        if cycle.outcome == 'ok':
            assert cycle.phase, cycle.output                    # the executable took the signal itself
