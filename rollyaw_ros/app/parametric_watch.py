"""Parametric-roll detection in the application core (issue 25 item 2; docs/parametric_roll.md).

:class:`ParametricWatch` feeds every IMU sample with a pitch to the online detector
(:class:`~rollyaw_ros.identification.parametric_roll.ParametricRollDetector`: the phase lock of roll^2 with
pitch at the 2:1 frequency ratio, and a CUSUM change detector on it with a calibrated false-alarm design),
and gives the ``parametric_roll`` diagnostic status and the value of the latched ``rollyaw/parametric_roll``
topic (the alarm). No pitch (a recording without ``pitch_rad``): the status is STALE and says so.
"""
from __future__ import annotations

import math

from ..identification.parametric_roll import ParametricRollDetector, ParametricRollOptions
from .levels import ERROR, OK, STALE, WARN
from .status import Status

LEVELS = {'OK': OK, 'WARN': WARN, 'ERROR': ERROR}


class ParametricWatch:
    """The detector of one ship at the alarm threshold ``threshold`` (the CUSUM's, dimensionless)."""

    def __init__(self, threshold):
        self.threshold = float(threshold)
        self.detector = ParametricRollDetector(ParametricRollOptions(threshold=self.threshold))
        self.samples = 0              # IMU samples with a pitch given to the detector
        self.last = None              # the detector's state at the last read (ParametricRollState)

    def add(self, t, roll, pitch):
        """An IMU sample at ``t`` s: roll and pitch (rad); True when the alarm changed."""
        if not (math.isfinite(roll) and math.isfinite(pitch)):
            return False
        before = self.alarm
        self.detector.add(t, roll, pitch)
        self.samples += 1
        return self.alarm != before

    @property
    def alarm(self):
        """True while the detector's alarm holds (the latched topic's value)."""
        return self.detector.alarm

    def state(self, t=None):
        """The detector's :class:`~rollyaw_ros.identification.parametric_roll.ParametricRollState` or None."""
        if not self.samples:
            return None
        self.last = self.detector.state(t)
        return self.last

    def indicator(self):
        """The CUSUM statistic over the threshold (the alarm at 1), NaN before any pitch."""
        return self.detector.indicator if self.samples else math.nan

    def status(self, t):
        """The ``parametric_roll`` :class:`~.status.Status` at ``t`` s."""
        s = self.state(t)
        if s is None:
            return Status(STALE, 'no IMU pitch yet: parametric-roll detection needs the roll and the pitch',
                          (('threshold', self.threshold),))
        values = (('indicator', s.indicator), ('threshold', self.threshold), ('frequency_ratio', s.frequency_ratio),
                  ('phase_lock', s.phase_lock), ('amplitude_ratio', s.amplitude_ratio),
                  ('growth_rate_per_s', s.growth_rate_per_s), ('roll_period_s', s.roll_period_s),
                  ('roll_amplitude_rad', s.roll_amplitude_rad), ('pitch_amplitude_rad', s.pitch_amplitude_rad),
                  ('restarts', self.detector.restarts))
        return Status(LEVELS[s.level], s.reason, values)
