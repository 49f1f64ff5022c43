"""The node's callback guard: an exception in a subscription, timer or parameter callback is counted and logged
as an internal fault (:meth:`~rollyaw_ros.app.rollyaw_core.RollYawCore.fault`), never raised into rclpy's
executor, which would stop the node.
"""
from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any


def guarded(where: str) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Decorator for a node method used as a callback: any exception becomes an internal fault.

    The decorated method's node must have ``context`` (rclpy's), ``core`` (the application core) and
    ``_flush()`` (publish the core's outputs). While the context is shutting down (a signal: publishers and
    timers going away) an exception is dropped instead.

    Parameters
    ----------
    where : str
        What the callback is, in the fault's text (``'imu'``, ``'update timer'``).

    Returns
    -------
    callable
        The decorator: method -> the guarded method (same name and docstring).
    """
    def wrap(method):
        @functools.wraps(method)
        def callback(self, *args):
            try:
                return method(self, *args)
            except Exception as exc:  # noqa: BLE001 - a callback must never take the node down
                if self.context.ok():       # not shutting down (a signal: publishers and timers going away)
                    self.core.fault(where, exc)
                    self._flush()
        return callback
    return wrap
