"""Parametric-roll detection in the application core (issue 25 item 2; docs/parametric_roll.md).

:class:`ParametricWatch` feeds every IMU sample with a pitch to the online detector
(:class:`~rollyaw_ros.identification.parametric_roll.ParametricRollDetector`: the phase lock of roll^2 with
pitch at the 2:1 frequency ratio, and a CUSUM and a Shewhart chart on it with a calibrated false-alarm design),
and gives the ``parametric_roll`` diagnostic status and the value of the latched ``rollyaw/parametric_roll``
topic (the alarm). No pitch (a recording without ``pitch_rad``): the status is STALE and says so.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ..identification.parametric_roll import ParametricRollDetector, ParametricRollOptions
from .levels import ERROR, OK, STALE, WARN
from .parameters import defaults
from .status import Status

if TYPE_CHECKING:
    from ..identification.parametric_roll import ParametricRollState

LEVELS = {'OK': OK, 'WARN': WARN, 'ERROR': ERROR}


def unused_thresholds(values: dict, defaults: dict) -> str | None:
    """A warning when a threshold parameter is set but not used (``parametric_roll_by_rate`` true), else None.

    Parameters
    ----------
    values, defaults : dict
        The parameters in use and their defaults.

    Returns
    -------
    str or None
        One line naming the parameters set and not used.
    """
    if not values['parametric_roll_by_rate']:
        return None
    names = [n for n in ('parametric_roll_threshold', 'parametric_roll_score_threshold') if values[n] != defaults[n]]
    if not names:
        return None
    return (f'{" and ".join(names)} set but not used: parametric_roll_by_rate is true (the false-alarm design at '
            'the IMU rate); set it false to use them')


class ParametricWatch:
    """The detector of one ship: the false-alarm design at the IMU's rate, or fixed alarm thresholds.

    Parameters
    ----------
    threshold : float
        The CUSUM's alarm threshold, dimensionless (the ``parametric_roll_threshold`` parameter).
    score_threshold : float
        The Shewhart chart's alarm threshold on the score, dimensionless (``parametric_roll_score_threshold``).
    by_rate : bool
        The design at the IMU rate the detector measures instead of the two (``parametric_roll_by_rate``).
    """

    def __init__(self, threshold: float, score_threshold: float, by_rate: bool = True) -> None:
        self.detector = ParametricRollDetector(ParametricRollOptions(
            threshold=float(threshold), score_threshold=float(score_threshold), by_rate=bool(by_rate)))
        self.unused = None            # a warning: a threshold parameter set but not used (from_parameters)
        self.samples = 0              # IMU samples with a pitch given to the detector

    @classmethod
    def from_parameters(cls, values: dict) -> ParametricWatch:
        """The watch of the node's parameters, with :attr:`unused` the warning of :func:`unused_thresholds`.

        Parameters
        ----------
        values : dict
            The parameters (``parametric_roll_threshold``, ``parametric_roll_score_threshold``,
            ``parametric_roll_by_rate``).

        Returns
        -------
        ParametricWatch
            The watch.
        """
        watch = cls(values['parametric_roll_threshold'], values['parametric_roll_score_threshold'],
                    values['parametric_roll_by_rate'])
        watch.unused = unused_thresholds(values, defaults())
        return watch

    def add(self, t: float, roll: float, pitch: float) -> bool:
        """An IMU sample at ``t`` s: roll and pitch (rad); True when the alarm changed.

        Parameters
        ----------
        t : float
            Sample time, s.
        roll, pitch : float
            Roll and pitch, rad (a non-finite one: the sample is skipped).

        Returns
        -------
        bool
            True when the alarm changed.
        """
        if not (math.isfinite(roll) and math.isfinite(pitch)):
            return False
        before = self.alarm
        self.detector.add(t, roll, pitch)
        self.samples += 1
        return self.alarm != before

    @property
    def alarm(self) -> bool:
        """True while the detector's alarm holds (the latched topic's value)."""
        return self.detector.alarm

    def state(self, t: float | None = None) -> ParametricRollState | None:
        """The detector's :class:`~rollyaw_ros.identification.parametric_roll.ParametricRollState` or None.

        Parameters
        ----------
        t : float, optional
            The time of the state, s (None: the last sample's).

        Returns
        -------
        ParametricRollState or None
            None before any sample with a pitch.
        """
        if not self.samples:
            return None
        return self.detector.state(t)

    def indicator(self) -> float:
        """The detector's indicator (the CUSUM's or the score's progress to the alarm at 1), NaN before any pitch."""
        return self.detector.indicator if self.samples else math.nan

    def status(self, t: float) -> Status:
        """The ``parametric_roll`` :class:`~.status.Status` at ``t`` s.

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        Status
            STALE before any pitch, else the detector's level and reason with its values (rad, s, 1/s).
        """
        s = self.state(t)
        det = self.detector
        cusum_th, score_th = det.thresholds
        design = (('threshold', cusum_th), ('score_threshold', score_th),
                  ('thresholds', 'by the IMU rate' if det.options.by_rate else 'fixed'), ('imu_rate_hz', det.rate_hz))
        if s is None:
            return Status(STALE, 'no IMU pitch yet: parametric-roll detection needs the roll and the pitch', design)
        values = (('indicator', s.indicator), ('score', s.score), *design, ('frequency_ratio', s.frequency_ratio),
                  ('phase_lock', s.phase_lock), ('amplitude_ratio', s.amplitude_ratio),
                  ('growth_rate_per_s', s.growth_rate_per_s), ('roll_period_s', s.roll_period_s),
                  ('roll_amplitude_rad', s.roll_amplitude_rad), ('pitch_amplitude_rad', s.pitch_amplitude_rad),
                  ('restarts', self.detector.restarts))
        return Status(LEVELS[s.level], s.reason, values)
