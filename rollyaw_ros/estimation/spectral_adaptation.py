"""The bounded adaptation of the spectral filter (issue 12; docs/kalman.md, "Adaptation").

A mixin on :class:`~rollyaw_ros.estimation.spectral_filter.SpectralFilter`'s state:

* noise scales ``a`` (roll bandwidth) and ``ay`` (yaw's own variance and heading noise): innovation-based
  covariance matching at the adaptation horizon L -- each measurement scores the forecast the filter made
  L s before (at most one kept per :data:`ADAPT_EVERY` s), d log a = (interval / nis_time)
  (min(e^2 / s, nis_clip) - 1), a in [1/adapt_max, adapt_max];
* component variances V_k: exponential average (``adapt_time``) of the estimated power, the M step of EM;
* component frequencies: a phase-locked loop on each roll phasor (``frequency_time``) inside its cell;
* covariance inflation on gate lock-out, each state at most up to its prior variance (:meth:`Adaptation._inflate`).
"""
from __future__ import annotations

import math

import numpy as np

BIAS, HEADING, TURN, FIRST = 0, 1, 2, 3     # as in .spectral
ADAPT_EVERY = 0.5     # s: at most one adaptation-horizon forecast kept per this interval


class Adaptation:
    """Methods of the spectral filter that adapt its noise, variances and frequencies (no state of their own)."""

    def _remember(self):
        """Keep the forecast of roll and heading ``adapt_horizon`` s ahead (at most one per
        ``ADAPT_EVERY`` s), to score when that time comes.
        """
        cfg = self._config
        interval = ADAPT_EVERY if math.isfinite(self._next_remember) else 0.0
        self._next_remember = self._t + ADAPT_EVERY - 1e-9
        if cfg.nis_time <= 0 or cfg.adapt_horizon <= 0:
            return
        lag = cfg.adapt_horizon
        d = np.exp(-self._alpha * self._bank.beta * lag)
        co, si = d * np.cos(self._w * lag), d * np.sin(self._w * lag)
        g = self._g_rows
        g[1, TURN] = lag
        g[0, self._c], g[0, self._s], g[1, self._u], g[1, self._vv] = co, -si, co, -si
        mean = g @ self._x
        var = ((g @ self._P) * g).sum(axis=1)
        grow = 1.0 - d * d
        var[0] += grow @ self._v + cfg.heel_psd * lag
        var[1] += grow @ (self._v * self._yaw_factor()) + self._alpha_y * cfg.turn_accel_psd * lag ** 3 / 3.0
        self._pending.append((self._t + lag - 1e-9, mean, var, self._yaw_ref is not None, interval))

    def _adapt_noise(self, rows, z, dt):
        """Innovation-based covariance matching at the adaptation horizon: each measurement scores the
        forecast made ``adapt_horizon`` s earlier, d log a = (dt / nis_time) (min(e^2 / s, nis_clip) - 1).
        """
        cfg = self._config
        if cfg.nis_time <= 0:
            return
        lo, hi = 1.0 / cfg.adapt_max, cfg.adapt_max
        while self._pending and self._pending[0][0] <= self._t:
            _, mean, var, have_yaw, interval = self._pending.popleft()
            self._transitions.clear()
            gain = min(1.0, interval / cfg.nis_time)
            for i, row in enumerate(rows):
                if row == 1 and not have_yaw:
                    continue
                e = z[i] - mean[row]
                n = min(e * e / (var[row] + self._r[row]), cfg.nis_clip)
                if row == 0:
                    self._alpha = min(hi, max(lo, self._alpha * math.exp(gain * (n - 1.0))))
                else:
                    self._alpha_y = min(hi, max(lo, self._alpha_y * math.exp(gain * (n - 1.0))))

    def _adapt_step(self):
        """Every ``ADAPT_EVERY`` s (after an accepted update): frequency tracking and EM variances over the
        interval since the last step, then the forecast to score later; the cached transitions are dropped.
        """
        if self._t < self._next_remember:
            return
        x = self._x
        c1, s1 = x[self._c], x[self._s]
        if self._then is not None:
            interval = self._t - self._then[0]
            if interval > 0:
                self._track_frequency(self._then[1], self._then[2], c1, s1, interval)
                self._adapt_variance(interval)
        self._then = (self._t, c1.copy(), s1.copy())
        self._remember()
        self._transitions.clear()

    def _track_frequency(self, c0, s0, c1, s1, interval):
        """Each component's frequency integrates the phase corrections of its roll phasor (a phase-locked
        loop): the phase of the estimate now against the estimate ``interval`` s ago rotated on at w_k, i.e.
        the sum of the corrections the updates applied, weighted by the component's share of its own
        variance, w_k += weight dphase / frequency_time, inside [lo, hi].
        """
        cfg = self._config
        if cfg.frequency_time <= 0:
            return
        rc, rs = np.cos(self._w * interval), np.sin(self._w * interval)
        p0, q0 = rc * c0 - rs * s0, rs * c0 + rc * s0          # the old phasor, rotated on
        dphase = np.arctan2(p0 * s1 - q0 * c1, p0 * c1 + q0 * s1)
        weight = np.minimum(1.0, (c1 * c1 + s1 * s1) / (2.0 * self._v))
        w = self._w + weight * dphase / cfg.frequency_time
        self._w = np.minimum(np.maximum(w, self._bank.lo), self._bank.hi)

    def _adapt_variance(self, interval):
        """V_k moves towards the estimated power (|x_k|^2 + tr P_kk) / 2 with time constant adapt_time."""
        cfg = self._config
        if cfg.adapt_time <= 0:
            return
        lam = min(1.0, interval / cfg.adapt_time)
        x, dp = self._x, self._P.diagonal()
        c, s = self._c, self._s
        power = 0.5 * (x[c] ** 2 + x[s] ** 2 + dp[c] + dp[s])
        v = self._v + lam * (power - self._v)
        self._v = np.minimum(np.maximum(v, cfg.variance_floor), cfg.max_roll_std ** 2)

    def _prior_diagonal(self):
        """The variances of the prior (:meth:`~rollyaw_ros.estimation.spectral_filter.SpectralFilter.reset`) at
        the current adapted component variances.
        """
        c = self._config
        d = np.empty(self._n)
        d[BIAS], d[HEADING], d[TURN] = (c.initial_heel_sigma ** 2, c.initial_heading_sigma ** 2,
                                        c.initial_turn_sigma ** 2)
        d[FIRST:] = self._sigma().diagonal(axis1=1, axis2=2).ravel()
        return d

    def _inflate(self):
        """Inflate P by ``inflation_factor``, each state at most up to its prior variance (P <- D P D with D
        diagonal: P stays positive semi-definite). Beyond its prior a state's variance means nothing, and
        unbounded inflation under a stream of contradictory measurements (two IMUs on one topic, an IMU that
        outputs random angles) grew P to 1e41 and the estimate to 1e9 deg. False when no state can grow
        (every one at its prior): the update is then gated, and ``reset_after`` of them in a row reset.
        """
        prior, var = self._prior_diagonal(), np.diag(self._P)
        with np.errstate(divide='ignore', invalid='ignore'):
            k = np.where(var > 0, np.minimum(self._config.inflation_factor, prior / var), 1.0)
        k = np.maximum(k, 1.0)
        if not np.any(k > 1.0 + 1e-12):
            return False
        d = np.sqrt(k)
        p = self._P
        p += p.T
        p *= 0.5 * d[:, None] * d[None, :]
        self.inflations += 1
        self._inflated_at = self._accepted
        return True
