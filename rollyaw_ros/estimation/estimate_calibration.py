"""The published roll estimate's variance, checked against the filter's own innovations (issue 26; docs/kalman.md,
"Calibration of the estimate").

The spectral filter's noise scales are matched to its forecast errors a few seconds ahead (its adaptation), so
under model error its prior covariance can be larger than the estimate's actual error: the roll estimate's ±2σ
band covered the truth 96.6–99.3 % of the time in kf-eval's scenarios. The innovations tell how large the prior
error really is. For the measured roll, with prior variance V, measurement variance r and
innovation nu = z - H x:

    E[nu^2] = kappa V + r          (kappa: the prior error's actual variance per unit of V)

Per update, normalized by the innovation variance the filter expects, S = V + r (so that the large V of a fresh
start weighs no more than any other update): with u = nu^2 / S (the NIS) and w = V / S, E[u] = kappa E[w] + 1 -
E[w], so kappa = (E[u] - 1 + E[w]) / E[w], the means over the last ``time_s`` seconds. The update weighs the measurement
with w, so the posterior error's actual variance is (1 - w)^2 kappa V + w^2 r, against the filter's (1 - w) V:
their ratio, 1 + (1 - w)(kappa - 1), is the scale this module gives for the published roll variance (the heading's
is left as the filter's: docs/kalman.md). The filter's gains
and its forecasts are not touched. It rests on r being the IMU's noise (the filter rests on it too); kappa is
kept in [1/KAPPA_MAX, KAPPA_MAX], and starts at 1 with the weight of PRIOR_UPDATES updates.
"""
from __future__ import annotations

import math

KAPPA_MAX = 10.0          # kappa in [1/KAPPA_MAX, KAPPA_MAX]
PRIOR_UPDATES = 100       # the start (kappa 1) counts as this many updates


class EstimateCalibration:
    """Variance scale of the published roll estimate from the filter's roll innovations.

    Parameters
    ----------
    time_s : float
        Averaging time of the innovation statistics, s (> 0).

    Raises
    ------
    ValueError
        For a time that is not finite and positive.
    """

    def __init__(self, time_s: float) -> None:
        if not (math.isfinite(time_s) and time_s > 0):
            raise ValueError(f'time_s must be finite and > 0, got {time_s!r}')
        self.time_s = float(time_s)
        self.reset()

    def reset(self) -> None:
        """Forget the statistics (a filter restarted from its prior)."""
        self._u = 1.0                # mean NIS, dimensionless
        self._w = 0.0                # mean V / S, dimensionless
        self._n = 0                  # updates counted (the start as PRIOR_UPDATES)
        self.scale = 1.0             # the estimate's variance over the filter's, dimensionless
        self.kappa = 1.0             # the prior's actual variance per unit of the filter's, dimensionless

    def update(self, prior_var: float, innovation: float, noise_var: float, dt: float) -> None:
        """One accepted measurement: its prior variance, innovation and noise variance.

        Parameters
        ----------
        prior_var : float
            H P H' before the update, rad^2.
        innovation : float
            z - H x before the update, rad.
        noise_var : float
            The measurement variance the filter used, rad^2.
        dt : float
            Time since the previous update, s.
        """
        if not (prior_var > 0.0 and noise_var > 0.0 and math.isfinite(innovation)):
            return
        s = prior_var + noise_var
        u, w = innovation * innovation / s, prior_var / s
        if self._n == 0:
            self._u, self._w = 1.0, w                    # kappa 1 to start with
            self._n = PRIOR_UPDATES
        else:
            self._n += 1
            g = max(-math.expm1(-max(dt, 0.0) / self.time_s), 1.0 / self._n)
            self._u += g * (u - self._u)
            self._w += g * (w - self._w)
        kappa = (self._u - 1.0 + self._w) / self._w
        self.kappa = min(max(kappa, 1.0 / KAPPA_MAX), KAPPA_MAX)
        # the posterior's actual variance (1 - w)^2 kappa V + w^2 r over the filter's (1 - w) V (w S = V)
        self.scale = 1.0 + (1.0 - w) * (self.kappa - 1.0)
