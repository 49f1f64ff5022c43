"""The application core's IMU sea-state estimator (no ROS): samples in from each IMU message, the heavy
estimate in a worker (:mod:`.workers`), polled at the core's ticks (the pattern of :mod:`.sea_model`), and
the one-row rollyaw/sea_state_estimate table.

:class:`EstimateWorker` wraps :class:`~rollyaw_ros.identification.SeaStateEstimator`: :meth:`~EstimateWorker.add`
is O(1) and thread-safe (called for each IMU message with the validated ENU roll and heading at the node's
clock), :meth:`~EstimateWorker.submit` starts ``estimate(t)`` (0.2-1 s) in one worker thread every
``sea_estimate_period`` s of the node's clock (:meth:`~EstimateWorker.due`), never while one still runs, and
:meth:`~EstimateWorker.poll` returns the finished estimate once. In the node the worker is a thread;
``rollyaw replay`` computes the estimate inline at the same tick and takes it at the next tick
(:mod:`.workers`).
"""
from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from ..identification import SeaStateEstimator, column_names
from .levels import OK, STALE, WARN
from .workers import ThreadWorker

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from ..identification import SeaStateEstimate

TEXT_COLUMNS = ('reason', 'stability', 'stability_message')
STABILITY_LEVELS = {'ok': OK, 'warn': WARN, 'unknown': STALE}
# The one-row rollyaw/sea_state_estimate table: SeaStateEstimate.columns() without its text (valid 1/0), plus
# the stability status's level (0 ok, 1 warn, 3 unknown) and whether the node's filter runs on the estimate.
ESTIMATE_FIELDS = tuple(n for n in column_names() if n not in TEXT_COLUMNS) + ('stability_level', 'in_use')


def estimator_options(p: Mapping[str, Any]) -> dict[str, float]:
    """SeaStateEstimator keyword arguments of a node parameter set.

    Parameters
    ----------
    p : mapping
        The node's parameters (``sea_window``, ``sea_min_window`` s; ``gm_tolerance``, a fraction).

    Returns
    -------
    dict
        ``window``, ``min_window`` (s), ``gm_tolerance``.
    """
    return dict(window=p['sea_window'], min_window=p['sea_min_window'], gm_tolerance=p['gm_tolerance'])


def estimate_row(estimate: SeaStateEstimate, in_use: bool) -> np.ndarray:
    """The float64 row of :data:`ESTIMATE_FIELDS` of a SeaStateEstimate.

    Parameters
    ----------
    estimate : SeaStateEstimate
        The estimate.
    in_use : bool
        Whether the node's filter runs on it.

    Returns
    -------
    numpy.ndarray
        Shape (len(ESTIMATE_FIELDS),), in the units the field names say (NaN for a missing value).
    """
    cols = estimate.columns()
    row = []
    for name in ESTIMATE_FIELDS[:-2]:
        v = cols[name]
        row.append(float(v) if v is not None else math.nan)
    row += [float(STABILITY_LEVELS[estimate.stability]), 1.0 if in_use else 0.0]
    return np.array(row, dtype=float)


class EstimateWorker:
    """The estimator of one vessel and window, its schedule and its worker thread (module docstring).

    Parameters
    ----------
    vessel : rollyaw_ros.core.vessel.Vessel
        The vessel file's vessel.
    p : mapping
        The node's parameters (``sea_window``, ``sea_min_window``, ``sea_estimate_period`` s;
        ``gm_tolerance``).
    worker : callable
        Thread name -> the worker (:class:`~.workers.ThreadWorker` or :class:`~.workers.InlineWorker`).
    """

    def __init__(self, vessel: Vessel, p: Mapping[str, Any],
                 worker: Callable[[str], ThreadWorker] = ThreadWorker) -> None:
        self.vessel = vessel
        self.estimator = SeaStateEstimator(vessel, **estimator_options(p))
        self.period = float(p['sea_estimate_period'])
        self.next_due = None          # node-clock s of the next estimate (set at the first due check)
        self.samples = 0
        self._worker = worker('rollyaw_seastate')
        self.computed = 0
        self.last_error = ''

    def configure(self, p: Mapping[str, Any]) -> None:
        """New ``sea_min_window``, ``gm_tolerance``, ``sea_estimate_period`` (the window's samples are kept).

        Parameters
        ----------
        p : mapping
            The node's parameters (s; ``gm_tolerance`` a fraction).
        """
        self.estimator.options = replace(self.estimator.options, min_window=float(p['sea_min_window']),
                                         gm_tolerance=float(p['gm_tolerance']))
        period = float(p['sea_estimate_period'])
        if period != self.period:
            self.period, self.next_due = period, None

    def add(self, t: float, roll: float, yaw: float) -> None:
        """One validated IMU sample: node-clock time ``t`` s, ENU roll and heading (rad).

        Parameters
        ----------
        t : float
            Node-clock time, s.
        roll, yaw : float
            ENU roll and heading, rad.
        """
        if self.estimator.add(t, roll, yaw):
            self.samples += 1

    def due(self, t: float) -> bool:
        """True when an estimate is due at ``t`` (every ``period`` s from the first check with samples).

        Parameters
        ----------
        t : float
            Node-clock time, s.

        Returns
        -------
        bool
            Whether to :meth:`submit` now.
        """
        if self.period <= 0 or self.samples == 0:
            return False
        if self.next_due is None or t < self.next_due - self.period:    # first check, or the clock went back
            self.next_due = t + self.period
            return False
        return t >= self.next_due

    def _scheduled(self, t):
        self.next_due = max(self.next_due + self.period, t) if self.next_due is not None else t + self.period

    def submit(self, t: float) -> bool:
        """Start ``estimate(t)`` in the worker thread; False (nothing started) while one still runs.

        Parameters
        ----------
        t : float
            Node-clock time of the estimate, s.

        Returns
        -------
        bool
            True when started.
        """
        if self._worker.running():
            return False
        self._worker.submit(t, self.estimator.estimate, t)
        self._scheduled(t)
        return True

    def busy(self) -> bool:
        """True while an estimate runs."""
        return self._worker.running()

    def poll(self) -> SeaStateEstimate | None:
        """The finished estimate, once (None while it runs or if none); a failure in :attr:`last_error`."""
        return self._worker.collect(self, lambda t: f'sea-state estimate at t {t:.1f} s')

    def wait(self, timeout: float) -> bool:
        """Wait up to ``timeout`` s for a running estimate; True when none runs.

        Parameters
        ----------
        timeout : float
            Longest wait, s.

        Returns
        -------
        bool
            True when none runs.
        """
        return self._worker.wait(timeout)

    def shutdown(self) -> None:
        """Stop the worker thread."""
        self._worker.shutdown()
