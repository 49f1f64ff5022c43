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
their ratio, 1 + (1 - w)(kappa - 1), is the scale this module gives for the published roll variance. The filter's gains
and its forecasts are not touched. It rests on r being the IMU's noise (the filter rests on it too); kappa is
kept in [1/KAPPA_MAX, KAPPA_MAX], and starts at 1 with the weight of PRIOR_UPDATES updates.

The heading's innovations cannot do the same (its gain is a few per cent, so its innovations are the IMU's noise;
docs/kalman.md). Its claim is fixed in closed form instead (:func:`heading_hold_ratio`): the mean heading's
model (heading and turn rate driven by white angular acceleration) allows course changes, and on a heading that
does not change, its steady-state posterior variance is 1/rho of the error's actual variance, rho 0.75-0.99
depending only on lambda = q dt^3 / r. The published mean heading's variance is rho^hold_weight times the
filter's: hold weight 0, the turn model's claim (right on a ship that turns as modelled); 1, a held heading's
actual variance; 1/2, their geometric mean, which keeps ±2σ inside 93.8-96.8 % in both limits at 10 Hz
(:meth:`~.spectral_filter.SpectralFilter.state`).
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from scipy.linalg import solve_discrete_are, solve_discrete_lyapunov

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


LAMBDA_BINS = 20          # heading_hold_ratio's lambda rounded to 1/LAMBDA_BINS decade


def heading_hold_ratio(turn_psd: float, noise_var: float, dt: float) -> float:
    """A held heading's actual error variance over the turn model's claim, in the filter's steady state.

    The model: heading h and turn rate r, d/dt h = r, d/dt r = white noise of PSD ``turn_psd``; h measured every
    ``dt`` s with variance ``noise_var``. Its steady-state Kalman filter (the discrete Riccati equation) claims the
    posterior variance P; on a truth whose heading never changes, the actual error e+ = (I - K H) Phi e+ - K v has
    the variance X of a discrete Lyapunov equation. The ratio X / P depends only on lambda = q dt^3 / r: 0.750 as
    lambda -> 0 (small gains, long memory), 0.756 at the filter's defaults at 10 Hz, 0.99 at gains near 1. Lambda
    is rounded to 1/20 decade and the ratio kept (a few per mille).

    Parameters
    ----------
    turn_psd : float
        The heading acceleration's PSD, rad^2/s^3 (> 0).
    noise_var : float
        The heading measurement's variance, rad^2 (> 0).
    dt : float
        The interval between heading measurements, s (> 0).

    Returns
    -------
    float
        The ratio, in (0, 1]; 1 for inputs that are not finite and positive (the claim left as it is).
    """
    if not (turn_psd > 0.0 and noise_var > 0.0 and dt > 0.0):
        return 1.0
    lam = turn_psd * dt ** 3 / noise_var
    if not (lam > 0.0 and math.isfinite(lam)):             # an infinite input or an overflow
        return 1.0
    return _ratio_at(round(math.log10(lam) * LAMBDA_BINS))


@lru_cache(maxsize=256)
def _ratio_at(key: int) -> float:
    """heading_hold_ratio at lambda = 10^(key / LAMBDA_BINS) (dt 1, r 1)."""
    lam = 10.0 ** (key / LAMBDA_BINS)
    phi = np.array([[1.0, 1.0], [0.0, 1.0]])
    q = lam * np.array([[1.0 / 3.0, 0.5], [0.5, 1.0]])
    h = np.array([[1.0, 0.0]])
    try:
        prior = solve_discrete_are(phi.T, h.T, q, np.eye(1))
    except (ValueError, np.linalg.LinAlgError):
        return 1.0
    k = prior @ h.T / (h @ prior @ h.T + 1.0)
    a = np.eye(2) - k @ h
    post = a @ prior
    actual = solve_discrete_lyapunov(a @ phi, k @ k.T)
    ratio = float(actual[0, 0] / post[0, 0])
    return min(max(ratio, 1e-3), 1.0) if math.isfinite(ratio) else 1.0
