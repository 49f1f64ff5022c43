"""Start the colcon-installed executables with the phase trace on, signal them, and judge how they ended.

The phase trace (``ROLLYAW_PHASE_TRACE``, rollyaw_ros/ros/main.py and docs/node.md "Start-up and shutdown")
makes an executable write ``rollyaw_ros phase <name> ...`` when it enters a phase and ``rollyaw_ros phase
signal <SIGNAME> during <phase> ...`` when it takes a signal, so a test knows where a signal landed instead of
assuming that a sleep put it there. Shared by the subprocess tests and ``bench/stress_startup.py``.
"""
from __future__ import annotations

import queue
import random
import signal
import subprocess
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

TRACE_ENV = 'ROLLYAW_PHASE_TRACE'
MARKER = 'rollyaw_ros phase '
OK_OUTCOMES = ('ok', 'window')
OUTCOMES = ('ok', 'window', 'crash', 'traceback', 'error', 'hang')
LIVE = set()                        # processes started and not yet finished (for a caller's clean-up)


def parse_trace(output):
    """(phases entered in order, phase the first signal was taken in or '', exit code the trace gave or None)."""
    phases, during, code = [], '', None
    for line in output.splitlines():
        if not line.startswith(MARKER):
            continue
        words = line[len(MARKER):].split()
        if words[:1] == ['signal'] and len(words) >= 4 and words[2] == 'during':
            during = during or words[3]
        elif words:
            phases.append(words[0])
            if words[0] == 'exit' and len(words) > 1 and words[1].startswith('code='):
                code = int(words[1][len('code='):])
    return phases, during, code


def classify(returncode, output, sent, resent=False):
    """Outcome of one start-signal-wait cycle.

    ``ok``: exit code 0, no traceback. ``window``: the signal landed before the package's first line and the
    process did exactly what docs/node.md says the interpreter alone does then: with no phase marker at all,
    SIGTERM killed it (exit -15, no output) and SIGINT killed it (-2, no output) or Python's KeyboardInterrupt
    ended it (-2, or 1 when it hit the site import or the script set-up, after its traceback; or 1 with a
    "Fatal Python error: init_..." of the interpreter's own initialization, e.g. init_sys_streams); or the
    signal was lost before the package ran (:func:`lost_before_package`; Python printed and dropped its
    KeyboardInterrupt, or the process inherited SIGINT ignored) and the second one, sent once the package ran
    (``resent``), ended it with 0 and no traceback. ``crash``: killed by any other signal, or by the one
    sent after package code ran. ``traceback``: a traceback or "Exception ignored" anywhere else. ``error``:
    any other non-zero exit code. ``hang``: still running when the cycle gave up (``returncode`` None).
    """
    if returncode is None:
        return 'hang'
    _, marked, after = output.partition(MARKER)
    if not marked and _default_end(returncode, output, sent):
        return 'window'
    if resent and returncode == 0 and not _traceback(marked + after) and ' during ' in after:
        return 'window'
    if _traceback(output):
        return 'traceback'
    if returncode == 0:
        return 'ok'
    return 'crash' if returncode < 0 else 'error'


def lost_before_package(output, t_sent):
    """Whether a signal sent at ``t_sent`` (CLOCK_MONOTONIC, before the kill) was lost before the package's
    first line: it was sent before the ``imports`` marker (written right after the package took SIGINT and
    SIGTERM), yet the process left the imports phase (``init`` marker) without reporting a signal, which it
    does for every signal that reaches it from its first line on (the watcher takes it at once).
    """
    times = _marker_times(output)
    return 'imports' in times and 'init' in times and 'signal' not in times and t_sent < times['imports']


def _marker_times(output):
    got = {}
    for line in output.splitlines():
        if line.startswith(MARKER) and ' t=' in line:
            got.setdefault(line[len(MARKER):].split()[0], float(line.rsplit(' t=', 1)[1]))
    return got


def _traceback(text):
    return 'Traceback' in text or 'Exception ignored' in text


def _default_end(returncode, output, sent):
    """Whether ``returncode`` and ``output`` are what the interpreter alone does with ``sent``."""
    if sent == signal.SIGTERM:
        return returncode == -signal.SIGTERM and not output.strip()
    if sent == signal.SIGINT:
        if returncode == -signal.SIGINT and not output.strip():
            return True                       # before Python installed its SIGINT handler
        lines = [ln for ln in output.splitlines() if ln.strip()]
        if returncode == 1 and lines and lines[0].startswith('Fatal Python error: init_'):
            return True                       # in the interpreter's own initialization (Py_Initialize's init_*)
        return (returncode in (-signal.SIGINT, 1) and bool(lines) and lines[-1].startswith('KeyboardInterrupt')
                and 'Exception ignored' not in output)
    return False


class Traced:
    """One executable started with the phase trace (stdout and stderr merged), its lines read as they come."""

    def __init__(self, argv, env, trace='1'):
        self.sent = self.t_sent = None
        self.t_start = time.monotonic()
        self.proc = subprocess.Popen(argv, env=dict(env, **{TRACE_ENV: trace}), stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True, errors='replace')
        LIVE.add(self.proc)
        self.lines = []
        self._queue = queue.Queue()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for line in self.proc.stdout:
            self.lines.append(line)
            self._queue.put(line)
        self._queue.put(None)

    def wait_for(self, text, timeout=60.0):
        """Block until a line containing ``text`` was printed (True), or the output ended / ``timeout`` (False)."""
        if any(text in line for line in self.lines):
            return True
        deadline = time.monotonic() + timeout
        while True:
            try:
                line = self._queue.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                return False
            if line is None:
                return False
            if text in line:
                return True

    def wait_for_phase(self, phase, timeout=60.0):
        return self.wait_for(f'{MARKER}{phase} ', timeout)

    def signal(self, sig):
        self.sent = sig
        self.t_sent = time.monotonic()
        if self.proc.poll() is None:
            self.proc.send_signal(sig)

    def finish(self, timeout=20.0):
        """Wait for the end (kill after ``timeout``); returns (returncode or None if it hung, output)."""
        try:
            self.proc.wait(timeout=timeout)
            code = self.proc.returncode
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            code = None
        self._reader.join(timeout=10)
        LIVE.discard(self.proc)
        return code, self.output

    @property
    def output(self):
        return ''.join(self.lines)


@dataclass
class Cycle:
    index: int
    signal: int
    delay_s: float
    returncode: int | None = None
    outcome: str = ''
    phase: str = ''                 # phase the child took the signal in ('' if it said nothing)
    phases: list = field(default_factory=list)
    output: str = ''
    resent: bool = False            # the signal was sent twice (the first was lost before package code)
    t_start: float = 0.0            # CLOCK_MONOTONIC when Popen returned (the trace's t= use the same clock)

    def times(self):
        """{marker: seconds after the start} from the trace ('signal' for the first signal taken)."""
        return {name: t - self.t_start for name, t in _marker_times(self.output).items()}


def run_cycle(index, argv, env, sig, delay_s, timeout_s=20.0, after_text=None):
    """Start ``argv``, send ``sig`` ``delay_s`` after the start (after the first line containing
    ``after_text`` if given), wait for the end; returns a :class:`Cycle`.
    If the signal was lost before the package ran (:func:`lost_before_package`), the same signal is sent
    once more, as a person or a supervisor would.
    """
    run = Traced(argv, env)
    t0 = run.t_start
    if after_text is not None:
        run.wait_for(after_text, timeout=120.0)
        t0 = time.monotonic()
    time.sleep(max(0.0, t0 + delay_s - time.monotonic()))
    run.signal(sig)
    resent = False
    deadline = time.monotonic() + timeout_s
    t_sent = run.t_sent
    while run.proc.poll() is None and time.monotonic() < deadline:
        if lost_before_package(run.output, t_sent):
            run.signal(sig)
            resent = True
            break
        time.sleep(0.02)
    code, output = run.finish(max(0.0, deadline - time.monotonic()) if not resent else timeout_s)
    phases, during, _ = parse_trace(output)
    return Cycle(index, sig, delay_s, code, classify(code, output, sig, resent), during, phases, output, resent,
                 run.t_start)


def run_cycles(argv, env, cycles, max_delay_s=3.0, min_delay_s=0.0, signals=(signal.SIGINT, signal.SIGTERM),
               seed=None, jobs=1, timeout_s=20.0, progress=None, after_text=None):
    """``cycles`` cycles, ``jobs`` at a time (each job in its own namespace); returns them in order."""
    rng = random.Random(seed)
    plan = [(k, rng.choice(signals), rng.uniform(min_delay_s, max_delay_s)) for k in range(cycles)]
    done = []
    lock = threading.Lock()
    slots = queue.Queue()
    for slot in range(jobs):
        slots.put(slot)

    def one(item):
        k, sig, delay = item
        args = list(argv)
        slot = slots.get()
        if jobs > 1:                  # one namespace per running cycle: concurrent nodes never share a name
            args += ([] if '--ros-args' in args else ['--ros-args']) + ['-r', f'__ns:=/stress_{slot}']
        try:
            cycle = run_cycle(k, args, env, sig, delay, timeout_s, after_text)
        finally:
            slots.put(slot)
        with lock:
            done.append(cycle)
            if progress:
                progress(done)
        return cycle

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(one, plan))
