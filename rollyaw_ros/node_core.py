"""The node's logic without ROS: per-frequency response cache, input checks, resonance rule, estimator clock.

:mod:`rollyaw_ros.node` only converts messages and parameters to calls of this module and back. Nothing
here imports rclpy, so all of it is testable (and benchmarkable) on its own.
"""
from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from .groups import classify, normalize, reduced_model, threshold_of
from .kalman import HEADING, ROLL, ROLL_RATE, YAW, YAW_RATE, RollYawFilter
from .natfreq import natural_frequencies
from .rao import compute_rao

OK, WARN, ERROR, STALE = 0, 1, 2, 3
OMEGA_DECIMALS = 9          # cache key: omega rounded to 1e-9 rad/s (and evaluated there)


@dataclass(frozen=True)
class Response:
    """Everything the node reports about one wave frequency (SI: rad/s, rad/m)."""
    omega: float
    Z4c: complex
    Z6c: complex
    Z4: complex
    Z6: complex
    wn: float
    wnR: float
    wnI: float
    wn4: float
    model: object            # groups.ReducedModel at omega
    group: str               # label of the table group with the same terms ('none' if no table row has them)
    rao_row: tuple           # ros_convert.RAO_FIELDS values

    @property
    def terms(self):
        return self.model.terms

    @property
    def stability(self):
        return self.model.stability


class ResponseCache:
    """RAO, natural frequencies and reduced model per wave frequency, LRU-cached per (vessel, threshold).

    Group labels are relative to a set of frequencies; here they are the labels over the vessel's table
    frequencies (classified once), and a frequency's group is the table group with its present terms.
    """

    def __init__(self, vessel, case=None, threshold=None, maxsize=256):
        self.vessel = vessel
        self.case = case
        self.threshold = threshold_of(case, threshold)
        self.maxsize = int(maxsize)
        self._lru = OrderedDict()
        self.hits = self.misses = 0
        labels, groups = classify(normalize(vessel.table_coefficients()), self.threshold)
        self.table_labels = tuple(labels)
        self.groups = tuple(groups)
        self._label_of_terms = {g.terms: g.label for g in groups}

    def get(self, omega):
        """The :class:`Response` at ``omega`` (rad/s); ValueError / OutOfRangeError from the core if invalid."""
        key = round(float(omega), OMEGA_DECIMALS)
        hit = self._lru.get(key)
        if hit is not None:
            self._lru.move_to_end(key)
            self.hits += 1
            return hit
        self.misses += 1
        value = self._compute(key)
        self._lru[key] = value
        if len(self._lru) > self.maxsize:
            self._lru.popitem(last=False)
        return value

    def _compute(self, omega):
        coef = self.vessel.coefficients(np.atleast_1d(omega))
        rao = compute_rao(coef)
        nat = natural_frequencies(coef)
        model = reduced_model(normalize(coef), 0, self.threshold)
        z4c, z6c, z4, z6 = (complex(getattr(rao, n)[0]) for n in ('Z4c', 'Z6c', 'Z4', 'Z6'))
        wn, wnr, wni, wn4 = (float(getattr(nat, n)[0]) for n in ('wn', 'wnR', 'wnI', 'wn4'))
        row = (omega, abs(z4c), math.atan2(z4c.imag, z4c.real), abs(z6c), math.atan2(z6c.imag, z6c.real),
               abs(z4), abs(z6), wn, wnr, wni)
        return Response(omega=omega, Z4c=z4c, Z6c=z6c, Z4=z4, Z6=z6, wn=wn, wnR=wnr, wnI=wni, wn4=wn4,
                        model=model, group=self._label_of_terms.get(model.terms, 'none'), rao_row=row)


# ------------------------------------------------------------------------------------------ input checks

def check_frequency(value, vessel):
    """None if ``value`` (rad/s) is a usable wave frequency, else (class, reason)."""
    if not math.isfinite(value):
        return 'frequency_nonfinite', f'wave/frequency {value!r} is not finite'
    if value <= 0.0:
        return 'frequency_nonpositive', f'wave/frequency {value:g} rad/s is not > 0'
    if not bool(vessel.in_range(value)):
        lo, hi = vessel.omega_range
        return 'frequency_out_of_table', (f'wave/frequency {value:g} rad/s is outside the table of '
                                          f'{vessel.name} [{lo:g}, {hi:g}] rad/s')
    return None


def check_amplitude(value):
    """None if ``value`` (m) is a usable wave amplitude, else (class, reason)."""
    if not math.isfinite(value):
        return 'amplitude_nonfinite', f'wave/amplitude {value!r} is not finite'
    if value < 0.0:
        return 'amplitude_negative', f'wave/amplitude {value:g} m is negative'
    return None


REJECT_CLASSES = ('frequency_nonfinite', 'frequency_nonpositive', 'frequency_out_of_table',
                  'amplitude_nonfinite', 'amplitude_negative', 'imu_invalid', 'imu_gated')


# ------------------------------------------------------------------------------------------ resonance

@dataclass(frozen=True)
class Resonance:
    level: int               # OK, WARN, ERROR
    message: str
    ratio: float             # omega / wn
    roll_amplitude: float    # predicted steady roll amplitude |Z4c| D, rad


def resonance(response, amplitude, band, warning_angle, limit_angle):
    """The resonance rule: WARN inside the band |omega/wn - 1| < band or when |Z4c| D > warning_angle,
    ERROR when |Z4c| D > limit_angle."""
    ratio = response.omega / response.wn
    roll = abs(response.Z4c) * amplitude
    in_band = abs(ratio - 1.0) < band
    deg = math.degrees(roll)
    if roll > limit_angle:
        return Resonance(ERROR, f'predicted roll amplitude {deg:.1f} deg exceeds the limit '
                                f'{math.degrees(limit_angle):.1f} deg (omega/wn = {ratio:.3f})', ratio, roll)
    if roll > warning_angle:
        return Resonance(WARN, f'predicted roll amplitude {deg:.1f} deg exceeds the warning angle '
                               f'{math.degrees(warning_angle):.1f} deg (omega/wn = {ratio:.3f})', ratio, roll)
    if in_band:
        return Resonance(WARN, f'near resonance: omega/wn = {ratio:.3f} within +/-{band:g}; predicted roll '
                               f'amplitude {deg:.1f} deg', ratio, roll)
    return Resonance(OK, f'omega/wn = {ratio:.3f}; predicted roll amplitude {deg:.1f} deg', ratio, roll)


# ------------------------------------------------------------------------------------------ staleness

class InputClock:
    """Last receive time (s) of each input; ``age`` is inf before the first message."""

    def __init__(self, names):
        self.last = {n: None for n in names}
        self.count = {n: 0 for n in names}

    def seen(self, name, now):
        self.last[name] = now
        self.count[name] += 1

    def age(self, name, now):
        t = self.last[name]
        return math.inf if t is None else max(0.0, now - t)

    def stale(self, name, now, timeout):
        return self.age(name, now) > timeout



# ------------------------------------------------------------------------------------------ estimator

DT_QUANTUM = 1e-3    # s: filter steps are whole milliseconds (the remainder carries over), so the filter's
                     # per-dt transition cache hits despite timer jitter
LOCKOUT = 10         # consecutive gated IMU updates that mean divergence (a consistent filter at gate
                     # probability 0.999 does this with probability 1e-30)


class Estimator:
    """:class:`~rollyaw_ros.kalman.RollYawFilter` driven by event times (s, the node's clock), with the
    node's divergence policy.

    Every event (timer tick, IMU message) first predicts the filter to its time. Divergence recovery:

    * gate lock-out, :data:`LOCKOUT` consecutive IMU updates gated out (the filter is confidently wrong,
      e.g. after a model mismatch): the filter restarts from its prior (``RollYawFilter.reset``) and takes
      that update and the next ``LOCKOUT - 1`` ungated to re-acquire the ship's motion (``lockouts``);
    * non-finite state (possible after hours of prediction on an unstable model without measurements):
      the filter restarts from its prior (counted in ``resets``).
    """

    def __init__(self, vessel, omega, amplitude, case, threshold, config, now):
        self.filter = RollYawFilter(vessel, omega, amplitude, case=case, threshold=threshold, config=config)
        self.t = float(now)
        self.resets = self.lockouts = 0
        self.gated_in_a_row = 0
        self.ungated_left = 0

    @property
    def config(self):
        return self.filter.config

    @property
    def last_nis(self):
        return self.filter.last_nis

    def advance(self, now):
        """Predict to ``now``; a clock that went backwards restarts the time base and keeps the state."""
        dt = now - self.t
        if dt < 0.0:
            self.t = now
            return
        steps = round(dt / DT_QUANTUM)
        if steps:
            self.filter.predict(steps * DT_QUANTUM)
            self.t += steps * DT_QUANTUM
            if not (np.all(np.isfinite(self.filter.x)) and np.all(np.isfinite(self.filter.P))):
                self.resets += 1
                self.gated_in_a_row = 0
                self.filter.reset()

    def measure(self, now, roll, yaw):
        """Predict to ``now`` and update with roll and raw heading (rad); True if accepted, False if gated.
        The :data:`LOCKOUT`-th rejection in a row restarts the filter, which then takes that measurement
        and the next ``LOCKOUT - 1`` ungated."""
        self.advance(now)
        gate = self.ungated_left == 0
        if not gate:
            self.ungated_left -= 1
        if self.filter.update(roll, yaw, gate=gate):
            self.gated_in_a_row = 0
            return True
        self.gated_in_a_row += 1
        if self.gated_in_a_row < LOCKOUT:
            return False
        self.lockouts += 1
        self.gated_in_a_row = 0
        self.filter.reset()
        self.ungated_left = LOCKOUT - 1
        return self.filter.update(roll, yaw, gate=False)

    def set_sea(self, **kwargs):
        """Model switch keeping the state (RollYawFilter.set_sea)."""
        self.filter.set_sea(**kwargs)

    def forecast(self, step, rows):
        """(roll, roll_var, yaw, yaw_var) arrays at step, 2 step, ... rows * step seconds ahead (yaw about
        the mean heading): ``RollYawFilter.forecast``, which caches the uniform grid's operators per model."""
        fc = self.filter.forecast(step * np.arange(1, rows + 1))
        return fc.roll_rad, fc.roll_var, fc.yaw_rad, fc.yaw_var

    def reconfigure(self, config):
        """New noise/gate settings; the filter keeps its state (RollYawFilter.set_config)."""
        self.filter.set_config(config)

    def state(self):
        """(roll, yaw, roll_rate, yaw_rate, orientation covariance 2x2, rate covariance 2x2), rad and rad/s.

        ``yaw`` is the full heading, mean heading + yaw about it (the yaw about the mean alone before the
        first heading measurement, when the mean heading is unknown); its variance includes the mean's.
        """
        f = self.filter
        x, p = f.x, f.P
        heading = f.heading
        yaw = x[YAW] + (heading if math.isfinite(heading) else 0.0)
        orient = ((p[ROLL, ROLL], p[ROLL, YAW] + p[ROLL, HEADING]),
                  (p[ROLL, YAW] + p[ROLL, HEADING], p[YAW, YAW] + p[HEADING, HEADING] + 2.0 * p[YAW, HEADING]))
        rates = ((p[ROLL_RATE, ROLL_RATE], p[ROLL_RATE, YAW_RATE]), (p[ROLL_RATE, YAW_RATE], p[YAW_RATE, YAW_RATE]))
        return float(x[ROLL]), float(math.remainder(yaw, 2.0 * math.pi)), float(x[ROLL_RATE]), \
            float(x[YAW_RATE]), orient, rates
