"""Start-up and shutdown of the colcon-installed executables beyond rollyaw_node's own subprocess tests:
wave_source in each start-up phase and in its first milliseconds (the same rules as rollyaw_node:
docs/node.md "Start-up and shutdown"), and the WARN that two nodes with one fully qualified name give over
DDS. Phases are proven by the executables' phase trace, not assumed from a sleep.
"""
import os
import signal
import subprocess
import time

import pytest
from colcon_support import ros2run_resolve
from startup_support import Traced, parse_trace, run_cycle

from rollyaw_ros.ros.main import namesakes

NAMESAKE_WARNING = 'another node named /twin/rollyaw_node is on the ROS graph'
PHASES_SEEN = {'imports': ['imports'], 'init': ['imports', 'init', 'shutdown', 'exit'],
               'node': ['imports', 'init', 'node', 'shutdown', 'exit'],
               'spin': ['imports', 'init', 'node', 'spin', 'shutdown', 'exit']}
WAVE_SOURCE_UP = 'simulated imu on'          # the constructor's INFO line


@pytest.mark.parametrize('phase, sig', [('imports', signal.SIGTERM), ('init', signal.SIGINT),
                                        ('node', signal.SIGTERM), ('spin', signal.SIGINT)],
                         ids=['imports-SIGTERM', 'init-SIGINT', 'node-SIGTERM', 'spin-SIGINT'])
def test_wave_source_signal_in_each_startup_phase_exits_0(colcon_install, phase, sig):
    _, env = colcon_install
    _, exe = ros2run_resolve('wave_source', env)
    run = Traced([exe], env, trace='1' if phase == 'spin' else f'hold:{phase}')
    reached = run.wait_for_phase(phase)
    run.signal(sig)
    code, out = run.finish()
    assert reached, out
    phases, during, exit_code = parse_trace(out)
    assert (during, code) == (phase, 0), out
    assert 'Traceback' not in out and 'Exception ignored' not in out, out
    assert phases == PHASES_SEEN[phase], out
    assert (WAVE_SOURCE_UP in out) == (phase in ('node', 'spin')), out


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_wave_source_signal_in_the_first_milliseconds_ends_as_documented(colcon_install, sig):
    """Either the documented window before the package's first line, or exit 0 taken by the executable."""
    _, env = colcon_install
    _, exe = ros2run_resolve('wave_source', env)
    for k, delay in enumerate((0.0, 0.005, 0.01, 0.02, 0.04, 0.08, 0.15)):
        cycle = run_cycle(k, [exe], env, sig, delay)
        assert cycle.outcome in ('window', 'ok'), (delay, cycle.returncode, cycle.output)
        if cycle.outcome == 'ok':
            assert cycle.phase, cycle.output


def test_namesakes_counts_fully_qualified_names():
    graph = [('rollyaw_node', '/'), ('rollyaw_node', '/twin'), ('rollyaw_node', '/twin'), ('probe_1', '/twin'),
             ('rollyaw_node', '/twin/deeper')]
    assert namesakes('/rollyaw_node', graph) == 1
    assert namesakes('/twin/rollyaw_node', graph) == 2
    assert namesakes('/twin/deeper/rollyaw_node', graph) == 1
    assert namesakes('/other/rollyaw_node', graph) == 0


def test_two_installed_nodes_with_one_name_warn_once(colcon_install):
    """Two real rollyaw_node processes in /twin over DDS: the one that starts second finds the first on the
    graph within its discovery window and logs one WARN (the first may also see the second: at most one);
    both still stop with exit 0. test_node_subprocess's topic test is the control: alone among probe nodes,
    the node logs no such line.
    """
    _, env = colcon_install
    _, exe = ros2run_resolve('rollyaw_node', env)
    argv = [exe, '--ros-args', '-r', '__ns:=/twin']
    first = Traced(argv, env)
    runs = [first]
    try:
        assert first.wait_for_phase('spin'), first.output
        second = Traced(argv, env)
        runs.append(second)
        assert second.wait_for(NAMESAKE_WARNING, timeout=60), second.output
    finally:
        for run in runs:
            run.signal(signal.SIGINT)
        ended = [run.finish() for run in runs]
    for code, out in ended:
        assert code == 0 and 'Traceback' not in out, out
    second_out = ended[1][1]
    warnings = [ln for ln in second_out.splitlines() if NAMESAKE_WARNING in ln]
    assert len(warnings) == 1 and '[WARN]' in warnings[0], second_out
    assert '(2 with this name)' in warnings[0], warnings
    assert sum(NAMESAKE_WARNING in ln for ln in ended[0][1].splitlines()) <= 1, ended[0][1]


@pytest.mark.parametrize('executable, sig', [('rollyaw_node', signal.SIGINT), ('rollyaw_node', signal.SIGTERM),
                                             ('wave_source', signal.SIGINT)],
                         ids=['rollyaw_node-SIGINT', 'rollyaw_node-SIGTERM', 'wave_source-SIGINT'])
def test_an_executable_on_sim_time_without_a_clock_stops_with_0(colcon_install, executable, sig):
    """``use_sim_time`` true and no ``/clock`` (a bag paused, or played to its end): no timer of the node fires,
    no callback is ever ready -- and a signal still ends it at once with 0 (it did not: ``ros2 launch`` sent
    SIGINT, then SIGTERM, then SIGKILL).
    """
    _, env = colcon_install
    _, exe = ros2run_resolve(executable, env)
    run = Traced([exe, '--ros-args', '-p', 'use_sim_time:=true'], env)
    reached = run.wait_for_phase('spin')
    time.sleep(0.5)                                   # spinning, idle: nothing is ready on a stopped clock
    run.signal(sig)
    code, out = run.finish(timeout=20.0)
    took = time.monotonic() - run.t_sent
    assert reached, out
    assert code == 0 and took < 10.0, (code, took, out)
    phases, during, _ = parse_trace(out)
    assert during == 'spin' and phases == PHASES_SEEN['spin'], out
    assert 'Traceback' not in out, out


def test_node_whose_output_reader_went_away_still_stops_with_0(colcon_install):
    """The watcher thread is the only taker of SIGINT/SIGTERM: a failure in it (here writing the trace to a
    pipe nobody reads any more, EPIPE) must not leave the process deaf to signals (it did: it ran on).
    """
    _, env = colcon_install
    _, exe = ros2run_resolve('rollyaw_node', env)
    proc = subprocess.Popen([exe], env=dict(env, ROLLYAW_PHASE_TRACE='1'), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT)
    try:
        seen = b''
        while b'rollyaw_ros phase spin ' not in seen:
            chunk = os.read(proc.stdout.fileno(), 65536)
            assert chunk, seen.decode(errors='replace')          # the output ended before spin
            seen += chunk
    finally:
        proc.stdout.close()                 # the reader goes away: the node's next writes fail with EPIPE
        proc.send_signal(signal.SIGTERM)
        try:
            code = proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
            raise
    assert code == 0


def test_the_window_classification_of_the_interpreters_own_endings():
    """classify(): what the interpreter alone does with a signal before the package's first line is 'window';
    the same text after a phase marker, or an exit the interpreter does not produce, is not (docs/node.md).
    """
    from startup_support import MARKER, classify
    streams = ("Fatal Python error: init_sys_streams: can't initialize sys standard streams\n"
               'Python runtime state: core initialized\nTraceback (most recent call last):\n'
               '  File "<frozen io>", line 111, in <module>\nTypeError: expected a message argument\n')
    site = ('Fatal Python error: init_import_site: Failed to import the site module\nTraceback (most recent call '
            'last):\n  File "<frozen site>", line 1, in <module>\nKeyboardInterrupt\n')
    wrapper = 'Traceback (most recent call last):\n  File "/x/rollyaw_node", line 3, in <module>\nKeyboardInterrupt\n'
    sigint, sigterm = signal.SIGINT, signal.SIGTERM
    assert classify(1, streams, sigint) == 'window'
    assert classify(1, site, sigint) == 'window'
    assert classify(-2, wrapper, sigint) == 'window'
    assert classify(-2, '', sigint) == 'window' and classify(-15, '', sigterm) == 'window'
    assert classify(1, streams, sigterm) == 'traceback'                 # SIGTERM is never Python's to handle
    assert classify(1, f'{MARKER}imports t=1.0\n' + streams, sigint) == 'traceback'   # package code ran
    assert classify(2, streams, sigint) == 'traceback'
    assert classify(0, f'{MARKER}imports t=1.0\n', sigint) == 'ok'
