"""Calibration of the roll forecast at every horizon (issue 26 item 3; docs/kalman.md, "Calibration").

From the filter's joint Gaussian of roll over the horizons (``forecast_covariance``: mean and covariance at
1, 2, ..., 30 s from one origin), on the independent truth of a kf-eval scenario:

* per horizon, the fraction of forecasts whose truth lies inside +-2 sigma (sigma the square root of the joint
  covariance's diagonal; ideal 95.4 %);
* per horizon, the probability integral transform u = Phi((truth - mean) / sigma) in ``bins`` equal bins: a
  calibrated Gaussian forecast gives 1/bins in each; the flatness bound is stated as the largest deviation of a
  bin from 1/bins (forecast origins are ``every`` s apart, so the samples are correlated over a roll period and a
  chi-square p-value would be meaningless; the deviation is reported with its Monte Carlo spread instead);
* the joint check: the squared Mahalanobis distance of the whole error vector e' C^-1 e over the H horizons,
  whose mean is H for a filter whose joint covariance is right (the cross-horizon terms included).
"""
from __future__ import annotations

import math
import zlib
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from scipy.special import ndtr

from ..app.measured_sea import run_model_free
from ..estimation.estimator import Estimator, config_for
from .scenarios import MODEL_FREE, simulate_scenario, told_sea

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from ..estimation.filter_config import FilterConfigBase
    from ..truth.rk4_truth import Scenario

HORIZONS = tuple(float(h) for h in range(1, 31))


def calibrate(vessel: Vessel, sc: Scenario, kind: str = 'spectral', runs: int = 4, duration: float = 600.0,
              seed: int = 0, rate: float = 10.0, burn_in: float = 60.0, every: float = 2.0,
              horizons: Sequence[float] = HORIZONS, bins: int = 10, config: FilterConfigBase | None = None
              ) -> dict[str, object]:
    """The calibration figures of the module docstring on a kf-eval scenario for one filter.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    sc : Scenario
        The kf-eval scenario (its independent truth).
    kind : str
        'spectral', or 'measured': the model-free one.
    runs : int
        Monte Carlo runs.
    duration : float
        Record length, s.
    seed : int
        Seed of the truth.
    rate : float
        IMU rate, Hz.
    burn_in : float
        Time before the first forecast origin, s.
    every : float
        Time between forecast origins, s.
    horizons : sequence of float
        Horizons, s.
    bins : int
        Bins of the PIT histogram.
    config : FilterConfigBase or None
        The filter's settings (None: the defaults of ``kind``).

    Returns
    -------
    dict
        Per-horizon arrays (``horizons_s``, ``cover2``, ``pit``, ``pit_max_dev``) and the joint statistic
        ``mahalanobis_mean_per_horizon`` (dimensionless).
    """
    cfg = config or config_for('spectral' if kind == MODEL_FREE else kind)
    h = np.asarray(horizons, dtype=float)
    rng = np.random.default_rng([int(seed), zlib.crc32(sc.name.encode()), 2])
    truth = simulate_scenario(vessel, sc, duration, rate, runs, rng, cfg.roll_sigma, cfg.yaw_sigma, 1)
    hidx = np.round(h * rate).astype(int)
    first, step = int(math.ceil(burn_in * rate)), int(round(every * rate))
    origins = set(range(first, truth.t.size - int(hidx.max()), step))
    z, maha = [], []

    def take(k, est, r):
        if est is None or k not in origins:
            return
        mean, cov = est.filter.forecast_covariance(h)
        e = truth.roll[k + hidx, r] - mean
        sd = np.sqrt(np.maximum(np.diag(cov), 1e-300))
        z.append(e / sd)
        maha.append(float(e @ np.linalg.solve(cov, e)))

    for r in range(runs):
        if kind == MODEL_FREE:
            run_model_free(truth.t, truth.roll_meas[:, r], truth.yaw_meas[:, r], cfg,
                           on_sample=lambda k, est: take(k, est, r))
        else:
            est = Estimator(vessel, told_sea(sc, 0.0), 'C', None, cfg, 0.0, kind=kind)
            for k in range(1, truth.t.size):
                est.measure(truth.t[k], truth.roll_meas[k, r], truth.yaw_meas[k, r])
                take(k, est, r)
    z = np.asarray(z)
    u = ndtr(z)
    hist = np.stack([np.histogram(u[:, i], bins=bins, range=(0.0, 1.0))[0] / u.shape[0] for i in range(h.size)])
    return {'scenario': sc.name, 'model': kind, 'horizons_s': h, 'cover2': np.mean(np.abs(z) <= 2.0, axis=0),
            'pit': hist, 'pit_max_dev': np.max(np.abs(hist - 1.0 / bins), axis=1), 'forecasts': int(z.shape[0]),
            'mahalanobis_mean_per_horizon': float(np.mean(maha) / h.size)}
