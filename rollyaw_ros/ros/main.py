"""The ``main()`` of the package's ROS 2 executables: start-up, spin, and a clean exit (code 0, no traceback)
on SIGINT or SIGTERM at any moment from the package's first line on; code 1 with a FATAL line when the
configuration is invalid. docs/node.md ("Start-up and shutdown") describes the phases and the one window,
before any package code runs, that no code of the package can cover.

How signals are taken (and why, issue 17):

* The installed executables (``lib/rollyaw_ros/<name>``, written by setup.py's ``direct_script``) take SIGINT
  and SIGTERM in their own first statements, before any package code is imported, with a handler that only
  records them, and hand what it recorded to :func:`quiet_startup_signals` (issue 22: setuptools' wrapper
  spent 25-40 ms in importlib.metadata first, where a SIGINT gave Python's KeyboardInterrupt traceback).
* :func:`quiet_startup_signals` is the first statement of each executable module, before numpy, scipy and
  rclpy are imported. It installs a Python-level handler for SIGINT and SIGTERM that never raises (so no
  signal kills or raises from here on), blocks both in the main thread, hence in every thread created after
  it (BLAS, Fast DDS, rclpy), and starts one watcher thread that takes them synchronously with ``sigwait``.
  No signal handler ever interrupts Python code or a C library at an arbitrary instruction, and the
  watcher never dies (a failure in it ends the process rather than leave the signals without a taker).
* rclpy's own handlers are not installed (``SignalHandlerOptions.NO``). They chain to Python's SIGINT
  handler, which raises KeyboardInterrupt at whatever bytecode the main thread is executing (inside
  rclpy's ``Task.__init__``, for one, leaving a half-built Task whose ``__del__`` fails with "'Task' object
  has no attribute '_exception'"), and they call ``rcl_shutdown`` on the context from their own thread while
  the main thread is still creating or destroying entities on it (the SIGSEGV in ``destroy_node`` that
  issue 17 caught).
* The watcher, on the first signal: during the imports (no ROS context, nothing to flush) it ends the
  process at once with exit code 0; from rclpy's init on, it completes a stop future, which wakes the
  executor. The main thread finishes the step it is in (rclpy init, the node's constructor, a callback),
  then tears down alone and in order: executor, node, context. Further signals are ignored.

The phase trace (test-only): with ``ROLLYAW_PHASE_TRACE=1`` in the environment the executable writes
``rollyaw_ros phase <name> pid=<pid> t=<CLOCK_MONOTONIC s>`` to stderr when it enters each phase (imports,
init, node, spin, shutdown; then ``exit code=<n>``), the imports line also giving the dispositions it
inherited (``inherited=SIGINT:default,SIGTERM:default``; ``ignored`` for a command started with & by a
non-interactive shell), and ``rollyaw_ros phase signal <SIGNAME> during <phase> t=...`` when it takes a
signal. ``ROLLYAW_PHASE_TRACE=hold:<phase>`` (imports, init or node) also makes the main thread wait,
right after that phase's marker and before the phase's work, until a signal has been taken (at most
:data:`HOLD_MAX_S`), so that a test can land a signal in a phase of a few milliseconds.
"""
from __future__ import annotations

import os
import signal
import sys
import threading
import time

# Not typing.TYPE_CHECKING: importing typing (about 4 ms) would lengthen the start-up before the signals are
# taken; type checkers read this constant the same way.
TYPE_CHECKING = False
if TYPE_CHECKING:
    from collections.abc import Callable, Iterable, Mapping
    from typing import Any

    from rclpy.node import Node
    from rclpy.timer import Timer

SIGNALS = (signal.SIGINT, signal.SIGTERM)
TRACE_ENV = 'ROLLYAW_PHASE_TRACE'
HOLDABLE = ('imports', 'init', 'node')     # phases ROLLYAW_PHASE_TRACE=hold:<phase> can hold
HOLD_MAX_S = 30.0
# Same-name check: the graph is read every NAMESAKE_PERIOD_S for the first NAMESAKE_CHECKS periods (a timer:
# the executor never waits for discovery); one WARN line at the first sight of a namesake.
NAMESAKE_PERIOD_S = 0.5
NAMESAKE_CHECKS = 20


class _State:
    """The process's signal state, shared by the main thread and the watcher (under ``lock``)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.phase = 'imports'
        self.received = None          # the first signal taken
        self.taken = threading.Event()
        self.on_signal = None         # set by run(): completes the stop future (wakes the executor)
        self.watcher = None
        self.early = None             # a signal the Python-level handler took before the watcher ran
        self.inherited = {}           # signal -> the Python-level handler found at _install
        trace = os.environ.get(TRACE_ENV, '')
        self.trace = trace not in ('', '0')
        self.hold = trace.partition('hold:')[2] if trace.startswith('hold:') else ''


_STATE = _State()


def _trace(text):
    if _STATE.trace:
        try:
            os.write(2, f'rollyaw_ros phase {text} t={time.monotonic():.6f}\n'.encode())
        except OSError:
            pass                          # stderr closed (its reader gone): the trace is not worth dying for


def _enter(phase, detail=''):
    """Move the main thread into ``phase`` (the watcher sees either the old phase or the new one)."""
    with _STATE.lock:
        _STATE.phase = phase
    _trace(f'{phase} pid={os.getpid()}{detail}')
    if _STATE.hold == phase and phase in HOLDABLE:
        _STATE.taken.wait(HOLD_MAX_S)


def _watch():
    while True:
        signum = signal.sigwait(SIGNALS)
        try:
            _take(signum)
        except Exception:  # noqa: BLE001 - nothing else takes the signals: never leave them without a taker
            os._exit(1)


def _take(signum):
    with _STATE.lock:
        _trace(f'signal {signal.Signals(signum).name} during {_STATE.phase}')
        if _STATE.received is not None:
            return                        # already stopping: the main thread is on its way out
        _STATE.received = signum
        if _STATE.phase == 'imports':
            os._exit(0)                   # no ROS context yet, nothing written: nothing to clean up
        if _STATE.on_signal is not None:
            _STATE.on_signal(signum)
        _STATE.taken.set()


def _forward(signum, frame):
    # The Python-level handler, which never raises. It runs only for a signal that reached the process before
    # the block below, or that a thread not blocking the signals took (one started before _install, e.g. with
    # ``python -m``): it hands the signal to the watcher, or keeps it until the watcher runs.
    if _STATE.watcher is None:
        _STATE.early = signum
    else:
        signal.pthread_kill(_STATE.watcher.ident, signum)


def _install(early=None):
    if _STATE.watcher is not None:
        return
    for sig in SIGNALS:                   # first: from here on no signal raises or kills
        previous = signal.signal(sig, _forward)
        inherited = (early or {}).get('inherited', {}).get(sig, previous)
        _STATE.inherited[sig] = signal.Handlers(inherited) if isinstance(inherited, int) else inherited
    pending = (early or {}).get('pending') or ()
    if pending and _STATE.early is None:  # taken by the executable's wrapper before this module was imported
        _STATE.early = pending[0]
    signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS)
    watcher = threading.Thread(target=_watch, name='rollyaw-signals', daemon=True)
    watcher.start()
    _STATE.watcher = watcher


def _deliver_early():
    # A signal taken before the watcher ran, handed to it now: after the caller's phase line, which the watcher's
    # exit during the imports would otherwise race (the trace lost under load).
    early, _STATE.early = _STATE.early, None     # once
    if early is not None and _STATE.watcher is not None:
        signal.pthread_kill(_STATE.watcher.ident, early)


def quiet_startup_signals(executable: str, early: Mapping[str, Any] | None = None) -> None:
    """Take SIGINT and SIGTERM from here on and enter the ``imports`` phase, when this process is ``executable``.

    Not in a test or bench importing the module; how: the module docstring.

    ``early``: what the executable's wrapper (setup.py ``direct_script``), whose first statements took both
    signals with a handler that only records them, saw before this module was imported: ``{'inherited':
    {signal: the disposition it replaced}, 'pending': [signals taken]}``; the first pending signal is acted on
    as if it had arrived here.

    Parameters
    ----------
    executable : str
        The executable's name (``rollyaw_node``, ``wave_source``), compared with ``sys.argv[0]``'s base name.
    early : mapping, optional
        What the wrapper saw: ``{'inherited': {signal: disposition}, 'pending': [signals]}`` (None: nothing).
    """
    if os.path.basename(sys.argv[0]) != executable or _STATE.watcher is not None:
        return
    _install(early)
    _enter('imports', ' inherited=' + ','.join(f'{signal.Signals(sig).name}:{_disposition(handler)}'
                                               for sig, handler in _STATE.inherited.items()))
    _deliver_early()


def _disposition(handler):
    if handler is signal.SIG_IGN:
        return 'ignored'                  # e.g. a command started with & by a non-interactive shell
    if handler is signal.SIG_DFL:
        return 'default'
    return 'keyboardinterrupt' if handler is signal.default_int_handler else 'other'


def namesakes(fqn: str, names_and_namespaces: Iterable[tuple[str, str]]) -> int:
    """How many of the graph's ``(name, namespace)`` pairs have the fully qualified name ``fqn``.

    Parameters
    ----------
    fqn : str
        A fully qualified node name (``/ns/name``).
    names_and_namespaces : iterable of (str, str)
        The graph's nodes, as ``Node.get_node_names_and_namespaces`` gives them.

    Returns
    -------
    int
        The count (1: only the node itself).
    """
    return sum(1 for name, namespace in names_and_namespaces
               if f'{namespace.rstrip("/")}/{name}' == fqn)


def warn_on_namesakes(node: Node, period_s: float = NAMESAKE_PERIOD_S, checks: int = NAMESAKE_CHECKS) -> Timer:
    """Log one WARN if another node with ``node``'s name appears on the graph soon after start-up.

    Within the first ``period_s * checks`` seconds (a timer on ``node``; returns it).

    Parameters
    ----------
    node : rclpy.node.Node
        The node whose fully qualified name is watched.
    period_s : float
        Period of the graph checks, s.
    checks : int
        Number of checks.

    Returns
    -------
    rclpy.timer.Timer
        The timer (it destroys itself after the last check or the warning).
    """
    fqn = node.get_fully_qualified_name()
    left = [checks]

    def check():
        left[0] -= 1
        try:
            count = namesakes(fqn, node.get_node_names_and_namespaces())
        except Exception:  # noqa: BLE001 - a graph query failing must not stop the node; try again next period
            count = 0
        if count > 1:
            node.get_logger().warning(
                f'another node named {fqn} is on the ROS graph ({count} with this name): both get the same '
                f'topics, parameter changes and services; give each its own name or namespace '
                f'(--ros-args -r __node:=NAME or -r __ns:=/NAMESPACE)')
        if count > 1 or left[0] <= 0:
            timer.cancel()
            node.destroy_timer(timer)

    timer = node.create_timer(period_s, check)
    return timer


def _teardown(executor, node, rclpy):
    """Executor, node, context, in this order, each even if the one before failed; returns the failures."""
    failures = []
    steps = (('executor', executor and (lambda: executor.shutdown(timeout_sec=1.0))),
             ('node', node and node.destroy_node), ('context', rclpy.try_shutdown))
    for name, step in steps:
        if step:
            try:
                step()
            except Exception as exc:  # noqa: BLE001 - reported, and the next step still runs
                failures.append(f'{name}: {type(exc).__name__}: {exc}')
    return failures


def run(factory: Callable[[], Node], name: str, startup_errors: tuple[type[BaseException], ...] = (),
        args: list[str] | None = None) -> int:
    """``rclpy.init(args)``, ``node = factory()``, spin until SIGINT/SIGTERM; returns the process exit code.

    0; 1 for a bad configuration, whose ``startup_errors`` types are logged as FATAL with their message. The
    process ends here (``os._exit``) once torn down.

    Parameters
    ----------
    factory : callable
        Makes the node (after ``rclpy.init``).
    name : str
        The logger name of a FATAL start-up line and of shutdown failures.
    startup_errors : tuple of exception types
        Exceptions of ``factory`` that mean a bad configuration (besides rclpy's ParameterException).
    args : list of str, optional
        Arguments for ``rclpy.init`` (None: sys.argv).

    Returns
    -------
    int
        The exit code (not reached in practice: the process exits with it).
    """
    _install()
    _deliver_early()
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.task import Future

    stop = Future()
    made = {}
    with _STATE.lock:
        _STATE.on_signal = stop.set_result
        if _STATE.received is not None:       # taken before the watcher knew of the future
            stop.set_result(_STATE.received)
    try:
        code = _start_and_spin(rclpy, factory, name, startup_errors, args, stop, made)
    except ExternalShutdownException:
        code = 0                              # someone else shut the context down: the normal end too
    finally:
        with _STATE.lock:
            _STATE.on_signal = None
        _enter('shutdown')
        failures = _teardown(made.get('executor'), made.get('node'), rclpy)
        for failure in failures:
            print(f'{name}: shutdown: {failure}', file=sys.stderr)
    code = code or (1 if failures else 0)
    _trace(f'exit code={code}')
    _exit_now(code)
    return code                           # not reached (kept for a caller that replaced _exit_now)


def _exit_now(code):
    """End the process with ``code`` once executor, node and context are torn down: flush what Python and the
    C library buffered (rcutils writes the log lines through C stdio), then ``os._exit``.

    What is skipped is the interpreter's own finalization (every module and object of numpy, scipy, rclpy
    freed one by one): 0.6-0.8 s after the ``exit`` marker at load 6 (issue 22), work nobody waits for; the
    package registers no atexit handler, and the DDS participant went with the node.
    """
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except Exception:  # noqa: BLE001 - a closed or broken stream: nothing left to save
            pass
    try:
        import ctypes
        ctypes.CDLL(None).fflush(None)
    except Exception:  # noqa: BLE001 - no libc symbol to call: the C streams end with the process anyway
        pass
    os._exit(code)


def _start_and_spin(rclpy, factory, name, startup_errors, args, stop, made):
    import rclpy.exceptions
    import rclpy.logging
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.signals import SignalHandlerOptions

    _enter('init')
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    if stop.done():
        return 0
    _enter('node')
    try:
        made['node'] = node = factory()
    except (rclpy.exceptions.ParameterException, *startup_errors) as exc:
        rclpy.logging.get_logger(name).fatal(f'cannot start: {exc}')
        return 1
    if stop.done():
        return 0
    made['executor'] = executor = SingleThreadedExecutor()
    executor.add_node(node)
    warn_on_namesakes(node)
    _enter('spin')
    spin_until_stopped(executor, stop)
    return 0


def _nothing():
    """The task that wakes the spin loop (:func:`spin_until_stopped`)."""


def spin_until_stopped(executor: Any, stop: Any) -> None:
    """Spin ``executor`` until the future ``stop`` is done (a signal) or its context shuts down.

    Not rclpy's ``spin_until_future_complete``: in this rclpy (Jazzy) it adds a done-callback to the future at
    every wake-up, a list that only empties when the future completes -- 130 entries a second at the node's
    default load, about 470,000 an hour, all kept and walked by the garbage collector for as long as the node
    runs (measured in ``test_main_spin.py``). One callback here wakes the executor when ``stop`` is set, by
    handing it a task that does nothing: ``Executor.wake()`` alone triggers the executor's guard condition, but
    ``spin_once`` waits on until some callback is ready, so a node whose timers do not fire -- on
    ``use_sim_time`` with no ``/clock`` coming (a bag paused or played to its end) and no input -- never
    stopped on SIGINT or SIGTERM (``ros2 launch`` escalated to SIGKILL); a task is work, and ends the wait.

    Parameters
    ----------
    executor : rclpy.executors.Executor
        The executor, its nodes added.
    stop : rclpy.task.Future
        Done when the process is to stop.
    """
    stop.add_done_callback(lambda _: executor.create_task(_nothing))
    context = executor.context
    while context.ok() and not stop.done() and not stop.cancelled():
        executor.spin_once()
