"""app/workers.py: the latest job wins, and a worker with a duty below 1 leaves the executor's thread its share
of the GIL under a flood of jobs (the spectral results of a flood of sea states).
"""
import threading
import time

import pytest

from rollyaw_ros.app.workers import WORKER_DUTY, InlineWorker, JobCancelled, ThreadWorker


def _until(predicate, timeout=5.0):
    deadline = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < deadline, 'never'
        time.sleep(0.002)


def _busy(seconds, log, key):
    """A job that computes (holds the GIL) for ``seconds`` and records when it ran."""
    start = time.monotonic()
    while time.monotonic() - start < seconds:
        pass
    log.append((key, start, time.monotonic()))
    return key


def test_a_flood_of_jobs_keeps_the_duty_and_the_latest_result():
    w = ThreadWorker('t_duty', duty=WORKER_DUTY)
    log = []
    try:
        t0 = time.monotonic()
        k = 0
        while time.monotonic() - t0 < 1.2:            # a new job every 2 ms, each 20 ms of computing
            w.submit(k, _busy, 0.02, log, k)
            k += 1
            time.sleep(0.002)
        last = k - 1
        _until(lambda: not w.running())
        key, result, exc = w.take()
    finally:
        w.shutdown()
    assert (key, result, exc) == (last, last, None)             # the latest job's own result
    assert log[-1][0] == last
    busy = sum(end - start for _, start, end in log)
    span = log[-1][2] - log[0][1]
    assert busy / span <= WORKER_DUTY * 1.3, (busy, span)       # the duty, with the sleeps' slack
    assert busy / span >= WORKER_DUTY * 0.6, (busy, span)       # and still working under the flood
    gaps = [b[1] - a[2] for a, b in zip(log, log[1:])]
    assert min(gaps) >= 0.02 * (1 - WORKER_DUTY) / WORKER_DUTY * 0.9, gaps
    assert len(log) < k / 5                                     # superseded jobs were skipped, not computed


def test_after_a_quiet_spell_a_job_starts_at_once_and_duty_1_never_waits():
    log = []
    w = ThreadWorker('t_quiet', duty=WORKER_DUTY)
    one = ThreadWorker('t_one')
    try:
        w.submit('a', _busy, 0.01, log, 'a')
        _until(lambda: not w.running())
        time.sleep(0.1)                                          # longer than the 0.03 s the duty asks
        asked = time.monotonic()
        w.submit('b', _busy, 0.01, log, 'b')
        _until(lambda: not w.running())
        assert log[-1][1] - asked < 0.05                         # (bounds loose for a loaded machine)
        for key in ('c', 'd'):                                   # 50 ms jobs: duty 0.25 would wait 150 ms
            asked = time.monotonic()
            one.submit(key, _busy, 0.05, log, key)
            _until(lambda: not one.running())
            assert log[-1][1] - asked < 0.05, key
    finally:
        w.shutdown()
        one.shutdown()


def test_shutdown_ends_a_waiting_job_and_a_bad_duty_is_refused():
    w = ThreadWorker('t_stop', duty=0.01)                        # waits 99x a job's duration
    log = []
    w.submit('a', _busy, 0.01, log, 'a')
    _until(lambda: not w.running())
    w.take()
    w.submit('b', _busy, 0.01, log, 'b')                          # would start about 1 s later
    started = time.monotonic()
    w.shutdown()
    _until(lambda: not any(t.name.startswith('t_stop') for t in threading.enumerate()), timeout=0.5)
    assert time.monotonic() - started < 0.5 and [k for k, *_ in log] == ['a']
    for duty in (0.0, -1.0, 1.5, float('nan')):
        with pytest.raises(ValueError):
            ThreadWorker('t_bad', duty=duty)
    assert InlineWorker('t_inline', duty=WORKER_DUTY).duty == WORKER_DUTY      # the same constructor


def _steps(worker, n, log):
    """A long job of ``n`` 5 ms steps with a checkpoint between them."""
    for k in range(n):
        worker.checkpoint()
        _busy(0.005, log, k)
    return n


def test_a_long_job_stops_at_its_next_checkpoint_after_shutdown_or_a_newer_job():
    w = ThreadWorker('t_cancel')
    log = []
    w.submit('long', _steps, w, 2000, log)                       # 10 s if nothing stopped it
    _until(lambda: len(log) > 3)
    stopped = time.monotonic()
    w.shutdown()
    _until(lambda: not any(t.name.startswith('t_cancel') for t in threading.enumerate()), timeout=1.0)
    assert time.monotonic() - stopped < 0.5 and len(log) < 200                # (10 s if not stopped)
    assert isinstance(w._job[1].exception(), JobCancelled)
    w = ThreadWorker('t_newer')
    first, second = [], []
    w.submit('a', _steps, w, 2000, first)
    _until(lambda: len(first) > 3)
    w.submit('b', _steps, w, 5, second)                          # the running job's result would go unused
    _until(lambda: not w.running(), timeout=1.0)
    assert w.take() == ('b', 5, None) and len(first) < 100
    w.shutdown()
    inline = InlineWorker('t_inline')                            # the replay's: computed at once, never cancelled
    inline.submit('c', _steps, inline, 3, [])
    assert inline.take() == ('c', 3, None)
