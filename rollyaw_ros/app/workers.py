"""One worker thread for the node's heavy computations, off the executor (no ROS): the latest submitted job
is the one that matters, polled from the node's timers (:mod:`.sea_model`, :mod:`.sea_estimate_worker`).

A worker thread shares the GIL with the executor's thread: one that computes without pause (a flood of new
sea states, each a new spectral result) halved the rate at which the executor took messages (measured: 6,000
against 3,000 small messages per second beside back-to-back spectral results). So a job starts no earlier than
``(1 - duty) / duty`` times the previous job's duration after it ended: a worker made with ``duty``
:data:`WORKER_DUTY` (the spectral results, which every new spectral sea state starts) computes at most a
quarter of the time, whatever arrives; a job submitted after a quiet spell starts at once, and a job superseded
while it waits for its start is skipped. The sea-state estimator's and the guidance workers, started by the
node's clock (``sea_estimate_period``, ``guidance_period``), keep duty 1 (no wait): their periods bound them,
and on simulated time their jobs come as fast as the clock runs.

A long job calls :meth:`ThreadWorker.checkpoint` between its steps (the polar table once per cell): after
:meth:`ThreadWorker.shutdown`, or once a newer job was submitted, it raises :class:`JobCancelled` there, so a
node that stops does not wait seconds for a table nobody will read (the interpreter joins the pool's thread at
exit), and a test's node leaves no computing thread behind for the next test.
"""
from __future__ import annotations

import threading
import time
from collections.abc import Callable, Hashable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

from ..core.errors import bounded

WORKER_DUTY = 0.25          # the longest fraction of the time a worker thread computes (module docstring)


class JobCancelled(Exception):
    """Raised by :meth:`ThreadWorker.checkpoint` inside a job whose result can no longer be used."""


class ThreadWorker:
    """A single worker thread (named ``name``) and the latest job submitted to it.

    Parameters
    ----------
    name : str
        The thread's name prefix (started at the first :meth:`submit`).
    duty : float
        The longest fraction of the time the thread computes, in (0, 1] (module docstring; 1: no wait).

    Raises
    ------
    ValueError
        For a duty outside (0, 1].
    """

    def __init__(self, name: str, duty: float = 1.0) -> None:
        if not 0.0 < duty <= 1.0:
            raise ValueError(f'duty must be in (0, 1], got {duty!r}')
        self.name = name
        self.duty = float(duty)
        self._pool = None
        self._lock = threading.Lock()
        self._job = None              # (key, future) of the latest submitted job
        self._serial = 0              # of the latest submitted job (a waiting job that is not the latest skips)
        self._running = 0             # serial of the job computing now
        self._not_before = 0.0        # time.monotonic() before which the next job does not start
        self._stop = threading.Event()

    def submit(self, key: Hashable, fn: Callable[..., Any], *args: Any) -> None:
        """Run ``fn(*args)`` as the latest job, keyed ``key``; an earlier job that has not started is cancelled.

        One that runs finishes unused.

        Parameters
        ----------
        key : hashable
            What the job computes (handed back by :meth:`take`).
        fn : callable
            The job.
        *args
            Its arguments.
        """
        with self._lock:
            if self._pool is None:
                self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix=self.name)
            if self._job is not None:
                self._job[1].cancel()
            self._serial += 1
            self._job = (key, self._pool.submit(self._paced, self._serial, fn, args))

    def _paced(self, serial, fn, args):
        """``fn(*args)`` once the duty rule allows; None, without computing, when a newer job came meanwhile."""
        wait = self._not_before - time.monotonic()
        if wait > 0 and self._stop.wait(wait) or serial != self._serial:
            return None                         # shut down, or superseded (its result would go unused)
        self._running = serial
        start = time.monotonic()
        try:
            return fn(*args)
        finally:
            end = time.monotonic()
            self._not_before = end + (end - start) * (1.0 - self.duty) / self.duty

    def checkpoint(self) -> None:
        """Between the steps of a long job: raise :class:`JobCancelled` once its result can no longer be used.

        That is after :meth:`shutdown` or when a newer job was submitted; otherwise return at once.

        Raises
        ------
        JobCancelled
            When the job should stop.
        """
        if self._stop.is_set() or self._running != self._serial:
            raise JobCancelled

    def pending(self) -> bool:
        """A job was submitted and its result not taken yet."""
        return self._job is not None

    def running(self) -> bool:
        """True while the latest job is not done."""
        job = self._job
        return job is not None and not job[1].done()

    def take(self) -> tuple[Hashable, Any, Exception | None] | None:
        """(key, result, exception) of the latest job once it is done, once; None before."""
        job = self._job
        if job is None or not job[1].done():
            return None
        self._job = None
        try:
            return job[0], job[1].result(), None
        except Exception as exc:  # noqa: BLE001 - handed to the caller, who reports it
            return job[0], None, exc

    def collect(self, owner: Any, describe: Callable[[Hashable], str]) -> Any:
        """The latest job's result once it is done (None before, or on failure), for ``owner``'s ``poll``.

        A success counts ``owner.computed`` and clears ``owner.last_error``; a failure sets
        ``owner.last_error`` to a bounded line, ``describe(key)`` first.

        Parameters
        ----------
        owner : object
            Has ``computed`` (int) and ``last_error`` (str) attributes.
        describe : callable
            key -> what the job computed, for the failure's line.

        Returns
        -------
        object
            The job's result, or None (not done, or failed).
        """
        got = self.take()
        if got is None:
            return None
        key, out, exc = got
        if exc is not None:
            owner.last_error = bounded(f'{describe(key)}: {type(exc).__name__}: {exc}')
            return None
        owner.computed += 1
        owner.last_error = ''
        return out

    def wait(self, timeout: float) -> bool:
        """Wait up to ``timeout`` s for the latest job; True when it is done (or there is none).

        Parameters
        ----------
        timeout : float
            Longest wait, s.

        Returns
        -------
        bool
            True when done (or no job).
        """
        job = self._job
        if job is None:
            return True
        try:
            job[1].exception(timeout=timeout)
        except TimeoutError:
            return False
        return True

    def shutdown(self) -> None:
        """Stop the thread; a job not yet started is cancelled."""
        self._stop.set()
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)


class _Done:
    """A finished job's outcome with the part of the Future interface the workers use."""

    def __init__(self, fn, args):
        self._result = self._exc = None
        try:
            self._result = fn(*args)
        except Exception as exc:  # noqa: BLE001 - handed to the caller at collect, as a thread's would be
            self._exc = exc

    def done(self):
        return True

    def cancel(self):
        return False

    def result(self):
        if self._exc is not None:
            raise self._exc
        return self._result

    def exception(self, timeout=None):
        return self._exc


class InlineWorker(ThreadWorker):
    """The same interface, the job computed at once in :meth:`submit` (module docstring)."""

    def submit(self, key: Hashable, fn: Callable[..., Any], *args: Any) -> None:
        """Compute ``fn(*args)`` now as the latest job, keyed ``key`` (an exception is kept for :meth:`take`).

        Parameters
        ----------
        key : hashable
            What the job computes.
        fn : callable
            The job.
        *args
            Its arguments.
        """
        with self._lock:
            self._job = (key, _Done(fn, args))

    def shutdown(self) -> None:
        """Forget the latest job."""
        self._job = None


WORKERS = {'thread': ThreadWorker, 'inline': InlineWorker}
