"""The node's logic without ROS: per-frequency response cache, input checks, resonance rule, estimator clock.

:mod:`rollyaw_ros.node` only converts messages and parameters to calls of this module and back. Nothing
here imports rclpy, so all of it is testable (and benchmarkable) on its own.
"""
from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass, replace

import numpy as np
from scipy.stats import chi2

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

    Every event (timer tick, IMU message) first predicts the filter to its time. The chi-square gate on IMU
    updates is applied here, not in the filter (which runs with gate_probability 1), with the same
    normalized innovation squared as ``RollYawFilter.update``, so that a diverged filter can be recovered:

    * gate lock-out, :data:`LOCKOUT` consecutive updates gated out (the filter is confidently wrong, e.g.
      after a model mismatch): the filter restarts from its prior and the next :data:`LOCKOUT` updates are
      taken ungated to re-acquire the ship's motion (counted in ``lockouts``);
    * non-finite state (possible after hours of prediction on an unstable model without measurements):
      the filter restarts from its prior (counted in ``resets``).
    """

    def __init__(self, vessel, omega, amplitude, case, threshold, config, now):
        self._args = dict(vessel=vessel, case=case, threshold=threshold)
        self._set_config(config)
        self.filter = self._new_filter(omega, amplitude)
        self.t = float(now)
        self.resets = self.lockouts = 0
        self.gated_in_a_row = 0
        self.ungated_left = 0
        self.last_nis = math.nan
        self._fc_key = self._fc_ops = None

    def _set_config(self, config):
        self.config = config
        self._filter_config = replace(config, gate_probability=1.0)
        p = config.gate_probability
        self._gate = {k: (math.inf if p >= 1.0 else float(chi2(k).ppf(p))) for k in (1, 2)}

    def _new_filter(self, omega, amplitude):
        a = self._args
        return RollYawFilter(a['vessel'], omega, amplitude, case=a['case'], threshold=a['threshold'],
                             config=self._filter_config)

    def _rebuild(self):
        self.gated_in_a_row = 0
        self.filter = self._new_filter(self.filter.omega, self.filter.amplitude)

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
                self._rebuild()

    def nis(self, roll, yaw):
        """(normalized innovation squared, degrees of freedom) of a roll and raw-heading measurement (rad),
        exactly as RollYawFilter.update computes it (yaw wrapped about the prediction; roll only before the
        filter has a heading reference)."""
        f = self.filter
        x, p = f.x, f.P
        c = self.config
        vr = roll - x[ROLL]
        s_rr = p[ROLL, ROLL] + c.roll_sigma ** 2
        ref = f.yaw_reference
        if ref is None:
            return vr * vr / s_rr, 1
        predicted = x[YAW] + x[HEADING]
        vy = (yaw - ref - predicted + math.pi) % (2.0 * math.pi) - math.pi
        s_yy = p[YAW, YAW] + 2.0 * p[YAW, HEADING] + p[HEADING, HEADING] + c.yaw_sigma ** 2
        s_ry = p[ROLL, YAW] + p[ROLL, HEADING]
        return float((s_yy * vr * vr - 2.0 * s_ry * vr * vy + s_rr * vy * vy) / (s_rr * s_yy - s_ry * s_ry)), 2

    def measure(self, now, roll, yaw):
        """Predict to ``now`` and update with roll and raw heading (rad); True if accepted, False if gated."""
        self.advance(now)
        nis, dof = self.nis(roll, yaw)
        self.last_nis = nis
        if self.ungated_left > 0:
            self.ungated_left -= 1
        elif nis > self._gate[dof]:
            self.gated_in_a_row += 1
            if self.gated_in_a_row < LOCKOUT:
                return False
            self.lockouts += 1
            self._rebuild()
            self.ungated_left = LOCKOUT - 1
        self.gated_in_a_row = 0
        return self.filter.update(roll, yaw)

    def set_sea(self, **kwargs):
        """Model switch keeping the state (RollYawFilter.set_sea); vessel/case/threshold are remembered."""
        self.filter.set_sea(**kwargs)
        for key in ('vessel', 'case', 'threshold'):
            if key in kwargs:
                self._args[key] = kwargs[key]
        if kwargs.get('case') is not None:
            self._args['threshold'] = None
        if kwargs.get('threshold') is not None:
            self._args['case'] = None

    def forecast(self, step, rows):
        """(roll, roll_var, yaw, yaw_var) arrays at step, 2 step, ... rows * step seconds ahead: the same
        mean and variance as ``RollYawFilter.forecast`` (yaw about the mean heading), built from powers of
        the one-step transition, Phi(k h) = Phi(h)^k and Q(k h) = Phi(h) Q((k-1) h) Phi(h)' + Q(h), which is
        exact. The per-row operators are cached per model, so a model switch costs one matrix exponential
        and ``rows`` small products instead of one exponential per row."""
        f = self.filter
        key = self._fc_key
        if key is None or key[0] is not f.model or key[1:] != (step, rows):
            phi, q = f.transition(step)
            g = np.empty((rows, 2, phi.shape[0]))
            qd = np.empty((rows, 2))
            power, acc = phi.copy(), q.copy()
            for k in range(rows):
                if k:
                    power = phi @ power
                    acc = phi @ acc @ phi.T + q
                g[k, 0], g[k, 1] = power[ROLL], power[YAW]
                qd[k] = acc[ROLL, ROLL], acc[YAW, YAW]
            self._fc_key, self._fc_ops = (f.model, step, rows), (g, qd)
        g, qd = self._fc_ops
        x, p = f.x, f.P
        mean = g @ x
        var = ((g @ p) * g).sum(axis=-1) + qd
        return mean[:, 0], var[:, 0], mean[:, 1], var[:, 1]

    def reconfigure(self, config):
        """New noise/gate settings: the filter restarts from its prior (RollYawFilter has no config setter)."""
        self._set_config(config)
        self._rebuild()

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
