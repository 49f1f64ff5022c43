"""Vessel files loaded off the node's executor thread (no ROS).

Parsing YAML is pure Python and slow: about 3.5 s for a valid 1 MiB vessel file and 7-11 s for 1 MiB of
other YAML on these machines (docs/node.md, *Measured*), which is why the node's default size limit is
256 KiB (a 1000-row table; vessel files are a few kB). The node therefore never parses on its callback thread
once it runs: :class:`VesselLoader` parses in one worker thread, the node waits for the result at most
:data:`SYNC_WAIT_S` (a typical vessel file of a few kB loads in a few ms, so a bad one is still refused with
its reason), and otherwise completes the change later (:meth:`Job.done`, polled from the node's timers).
The worker holds the GIL while it parses, but Python hands it to the executor thread at least every 5 ms
(``sys.getswitchinterval``), so the node's timers keep running.
"""
from __future__ import annotations

import gc
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TYPE_CHECKING

from ..core.errors import bounded, excerpt
from ..core.vessel import VesselError
from ..io.vessel_file import load_vessel, resolve_vessel_path

if TYPE_CHECKING:
    from concurrent.futures import Future

    from ..core.vessel import Vessel

SYNC_WAIT_S = 0.05       # s: longest the node's executor waits for a vessel file before loading goes on behind


class Job:
    """One vessel file being loaded: ``value`` the parameter value, then ``vessel`` or ``error`` (text).

    Parameters
    ----------
    value : str
        The ``vessel`` parameter value (a path or a bare name).
    future : concurrent.futures.Future
        The load in the worker thread; its result is (vessel, None) or (None, reason).
    """

    def __init__(self, value: str, future: Future) -> None:
        self.value = value
        self._future = future

    def done(self) -> bool:
        """True when the load has finished (loaded or failed)."""
        return self._future.done()

    def wait(self, timeout: float) -> bool:
        """True when loaded (or failed) within ``timeout`` s.

        Parameters
        ----------
        timeout : float
            Longest wait, s.

        Returns
        -------
        bool
            True when finished within it.
        """
        try:
            self._future.exception(timeout=timeout)
        except TimeoutError:
            return False
        return True

    def result(self) -> tuple[Vessel | None, str | None]:
        """(vessel, None) or (None, reason) of a finished job."""
        return self._future.result()


def _load(value, max_bytes, allow):
    # Cyclic garbage collection is paused while the file parses: a full collection over a large parse tree
    # holds the GIL at a stretch (up to 250 ms measured for 1 MiB; 70 ms with the pause). Reference counting
    # still frees everything meanwhile; collection resumes when the parse ends.
    paused = gc.isenabled()
    if paused:
        gc.disable()
    try:
        return load_vessel(resolve_vessel_path(value), max_bytes=max_bytes, allow=allow), None
    except VesselError as exc:
        return None, bounded(f'vessel: {exc}')
    except (OSError, ValueError, RecursionError, MemoryError) as exc:   # a reader fault still refuses, bounded
        return None, bounded(f'vessel: cannot load {excerpt(value)}: {type(exc).__name__}: {exc}')
    finally:
        if paused:
            gc.enable()


class VesselLoader:
    """One worker thread that loads vessel files; :meth:`submit` returns a :class:`Job`."""

    def __init__(self) -> None:
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix='rollyaw_vessel')
        self._lock = threading.Lock()

    def submit(self, value: str, max_bytes: int, allow: Callable[[str], str | None] | None = None) -> Job:
        """Load the vessel file ``value`` (at most ``max_bytes``; ``allow`` as for load_vessel) in the thread.

        Parameters
        ----------
        value : str
            The ``vessel`` parameter value (a path or a bare name).
        max_bytes : int
            Largest file read, bytes.
        allow : callable, optional
            path -> None when it may be read, else the reason
            (:func:`~rollyaw_ros.app.parameters.vessel_dirs_rule`).

        Returns
        -------
        Job
            The load under way.
        """
        with self._lock:
            return Job(value, self._pool.submit(_load, value, max_bytes, allow))

    def shutdown(self) -> None:
        """Stop the thread; a load not yet started is cancelled."""
        self._pool.shutdown(wait=False, cancel_futures=True)
