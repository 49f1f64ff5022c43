"""Repeated log lines at most once per period per key, with the count suppressed since (no ROS).

The application core logs a rejected input, a fault or a resonance level change through :class:`LogThrottle`:
a flood (a topic fuzzed at 1 kHz, a sea state flapping across a threshold) gives one line per ``period`` with
"(N more since the last report)". rclpy's own ``throttle_duration_sec`` would cost about 2 ms per suppressed
call here (it inspects the caller's frame first; ``bench/bench_ros_shortcuts.py``) against 0.4 us, and would
not count what it suppressed; the replay, which has no rclpy logger, throttles the same way.
"""
from __future__ import annotations

import math
import time
from collections.abc import Callable, Hashable


class LogThrottle:
    """``period`` s between lines of one key; ``clock`` the monotonic clock (s).

    Parameters
    ----------
    period : float
        Least time between two lines of one key, s.
    clock : callable
        The monotonic clock, returning s.
    """

    def __init__(self, period: float = 2.0, clock: Callable[[], float] = time.monotonic) -> None:
        self.period, self.clock = float(period), clock
        self._times = {}              # key -> (last line's time, lines suppressed since)

    def due(self, key: Hashable) -> str | None:
        """None to suppress the line of ``key`` now, else the suffix to append ('' or the suppressed count).

        Parameters
        ----------
        key : hashable
            What the line is about (a topic, a fault, a level).

        Returns
        -------
        str or None
            None to suppress the line; else '' or " (N more since the last report)".
        """
        now = self.clock()
        last, skipped = self._times.get(key, (-math.inf, 0))
        if now - last < self.period:
            self._times[key] = (last, skipped + 1)
            return None
        self._times[key] = (now, 0)
        return f' ({skipped} more since the last report)' if skipped else ''
