"""The data-driven sea of the spectral filter (issue 23 item 2; docs/kalman.md, "The data-driven model").

:class:`ResponseTracker` keeps the IMU samples of the last ``window_s`` and re-identifies the ship's measured
response (:func:`~rollyaw_ros.identification.measured_response.measured_response`) every ``every_s``; the first
identification is tried as soon as the samples span ``min_window_s``. What a caller does with it (the node, the
replay, kf-eval)::

    tracker.add(t, roll, yaw)
    if tracker.due(t):
        mr, why = tracker.identify(t)
        if mr is not None:
            if estimator is None:       # the first forecast: build on it and replay the buffered samples
                estimator = Estimator(None, mr, 'C', None, config, tracker.first_time(), kind='spectral')
                for s in tracker.samples(): estimator.measure(*s)
            else:
                estimator.set_sea(mr)   # state kept (SpectralFilter._switch)

:func:`run_model_free` is that loop over a record (kf-eval and the tests use it).
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..core.errors import InputError
from ..identification.measured_response import measured_response

if TYPE_CHECKING:
    from ..core.seastate import MeasuredResponse
    from ..core.vessel import Vessel
    from ..estimation.estimator import Estimator
    from ..estimation.filter_config import SpectralFilterConfig

WINDOW_S = 600.0        # s of IMU samples the measured response is identified on
EVERY_S = 30.0          # s between identifications
MIN_WINDOW_S = 60.0     # s: the first identification


class ResponseTracker:
    """IMU samples over the last ``window_s`` s and the identification schedule (module docstring).

    Parameters
    ----------
    window_s : float
        IMU window the response is identified on, s.
    every_s : float
        Time between identifications, s.
    min_window_s : float
        Samples needed for the first identification, s (<= ``window_s``).

    Raises
    ------
    InputError
        When one is not a finite number > 0, or ``min_window_s`` exceeds ``window_s``.
    """

    def __init__(self, window_s: float = WINDOW_S, every_s: float = EVERY_S,
                 min_window_s: float = MIN_WINDOW_S) -> None:
        for name, v in (('window_s', window_s), ('every_s', every_s), ('min_window_s', min_window_s)):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InputError(f'ResponseTracker: {name} must be a finite number > 0 s, got {v!r}')
        if min_window_s > window_s:
            raise InputError(f'ResponseTracker: min_window_s {min_window_s:g} s exceeds window_s {window_s:g} s')
        self.window_s, self.every_s, self.min_window_s = float(window_s), float(every_s), float(min_window_s)
        self._t, self._r, self._y = [], [], []
        self._start = 0
        self._next = -math.inf
        self.last = None            # the last MeasuredResponse
        self.reason = 'no samples yet'
        self.identifications = 0

    def add(self, t: float, roll: float | None, yaw: float | None) -> None:
        """One IMU sample (s, rad, rad; NaN = missing).

        Parameters
        ----------
        t : float
            Sample time, s (earlier than the last one: the samples kept are cleared first).
        roll, yaw : float or None
            ENU roll and heading, rad (None or NaN: missing).
        """
        t = float(t)
        if self._t and t < self._t[-1]:          # a clock that went backwards: start again
            self.clear()
        self._t.append(t)
        self._r.append(float(roll) if roll is not None else math.nan)
        self._y.append(float(yaw) if yaw is not None else math.nan)
        while self._t[self._start] < t - self.window_s:
            self._start += 1
        if self._start > 4096 and self._start > len(self._t) // 2:
            del self._t[:self._start], self._r[:self._start], self._y[:self._start]
            self._start = 0

    def clear(self) -> None:
        """Forget every sample and the schedule."""
        self._t, self._r, self._y = [], [], []
        self._start = 0
        self._next = -math.inf

    def first_time(self) -> float:
        """Time of the oldest sample kept (s), or NaN."""
        return self._t[self._start] if len(self._t) > self._start else math.nan

    def samples(self) -> list[tuple[float, float, float]]:
        """(t, roll, yaw) of every sample kept, oldest first."""
        return list(zip(self._t[self._start:], self._r[self._start:], self._y[self._start:]))

    def due(self, t: float) -> bool:
        """True when an identification is due at ``t`` (s).

        The samples span ``min_window_s`` and ``every_s`` has passed since the last successful one.

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        bool
            Whether to :meth:`identify` now.
        """
        if len(self._t) <= self._start:
            return False
        return t >= self._next and t - self._t[self._start] >= self.min_window_s - self._interval()

    def _interval(self):
        n = len(self._t) - self._start
        return (self._t[-1] - self._t[self._start]) / (n - 1) if n > 1 else 0.0

    def identify(self, t: float) -> tuple[MeasuredResponse | None, str]:
        """(MeasuredResponse | None, reason) on the samples kept, ending at ``t``.

        The next one is due ``every_s`` later when it succeeds (else at the next sample).

        Parameters
        ----------
        t : float
            The end of the window, s.

        Returns
        -------
        response : MeasuredResponse or None
            The measured response (None when the window cannot give one).
        reason : str
            Why not, one line.
        """
        s = slice(self._start, None)
        mr, why = measured_response(np.asarray(self._t[s]), np.asarray(self._r[s]), np.asarray(self._y[s]), t,
                                    self.window_s, self.min_window_s)
        self.reason = why
        if mr is not None:
            self.last = mr
            self.identifications += 1
            self._next = t + self.every_s - 1e-9
        return mr, why


def run_model_free(t: Sequence[float], roll: Sequence[float], yaw: Sequence[float],
                   config: SpectralFilterConfig | None = None, vessel: Vessel | None = None,
                   window_s: float = WINDOW_S, every_s: float = EVERY_S, min_window_s: float = MIN_WINDOW_S,
                   on_sample: Callable[[int, Estimator | None], None] | None = None) -> tuple[Estimator | None, int]:
    """Run the spectral filter on the measured response of a record, with no sea-state input.

    A record (``t`` s, ``roll``, ``yaw`` rad, one run), from its first sample: the filter starts at the first
    successful identification (replaying the samples kept) and is re-identified every ``every_s``.
    ``on_sample(k, estimator)`` is called after sample k once the filter runs (estimator None before). Returns
    (estimator or None, index of the first sample with a filter, or -1).

    Parameters
    ----------
    t : sequence of float
        Sample times, s.
    roll, yaw : sequence of float
        ENU roll and heading, rad (NaN: missing).
    config : SpectralFilterConfig, optional
        The filter's configuration (None: the default).
    vessel : rollyaw_ros.core.vessel.Vessel, optional
        A vessel model for the filter (None: none, the data-driven model).
    window_s, every_s, min_window_s : float
        As for :class:`ResponseTracker`, s.
    on_sample : callable, optional
        (k, estimator or None) -> None, after each sample.

    Returns
    -------
    estimator : Estimator or None
        The filter at the end (None: never identified).
    first : int
        Index of the first sample with a filter, or -1.
    """
    from ..estimation.estimator import Estimator
    tracker = ResponseTracker(window_s, every_s, min_window_s)
    est, first = None, -1
    for k in range(len(t)):
        tk = float(t[k])
        tracker.add(tk, roll[k], yaw[k])
        if est is not None:
            est.measure(tk, roll[k], yaw[k])
        if tracker.due(tk):
            mr, _ = tracker.identify(tk)
            if mr is not None:
                if est is None:
                    est = Estimator(vessel, mr, 'C', None, config, tracker.first_time(), kind='spectral')
                    for s in tracker.samples():
                        est.measure(*s)
                    first = k
                else:
                    est.set_sea(mr)
        if on_sample is not None:
            on_sample(k, est)
    return est, first
