"""The data-driven model on other ships (issue 23 item 2; docs/kalman.md, "The data-driven model").

The spectral filter on the measured response alone (no vessel, no sea state: kf-eval's ``measured``), from the
first IMU sample, on the independent truth (:mod:`rollyaw_ros.truth.rk4_truth`) of Froude-scaled ships
(:mod:`rollyaw_ros.truth.ship_variants`: 60 m with an 8 s roll, 250 m with 14 s and 20 s) in JONSWAP seas with
quadratic roll damping, with a 10 Hz and a 1 Hz IMU (the same 10 Hz truth, every 10th sample). Scored after
``burn_in`` (3 min): 5 s and 10 s roll forecast RMS against the sliding AR(16), zero, persistence and the best
linear predictor in the same run, the +-2 sigma coverage of the 5 s forecast, the time to the first forecast.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from ..truth.rk4_truth import Scenario
from ..truth.ship_variants import variants
from .scenarios import MODEL_FREE, QZ, evaluate_scenario

if TYPE_CHECKING:
    from ..core.vessel import Vessel

# (ship, peak frequency / roll natural frequency, Hs m)
CASES = (('60m-8s', 1.4, 1.5), ('250m-14s', 1.0, 4.0), ('250m-20s', 1.4, 4.0))
RATES = (10.0, 1.0)


def evaluate_ships(vessel: Vessel, runs: int = 4, duration: float = 600.0, seed: int = 0, burn_in: float = 180.0,
                   cases: Sequence[tuple[str, float, float]] = CASES, rates: Sequence[float] = RATES,
                   progress: Callable[[int], object] | None = None) -> list[dict]:
    """Rows (one per case, IMU rate and predictor) of the evaluation in the module docstring.

    Parameters
    ----------
    vessel : Vessel
        The vessel to Froude-scale (:func:`~rollyaw_ros.truth.ship_variants.variants`).
    runs : int
        Monte Carlo runs per case.
    duration : float
        Record length, s.
    seed : int
        Seed of the truths.
    burn_in : float
        Time before scoring, s.
    cases : sequence of tuple
        (ship variant, peak frequency / roll natural frequency, Hs m) of :data:`CASES`.
    rates : sequence of float
        IMU rates, Hz.
    progress : callable or None
        Called with 1 per finished case and rate.

    Returns
    -------
    list of dict
        The rows, units in the keys.
    """
    ships = variants(vessel)
    rows = []
    for name, ratio, hs in cases:
        ship = ships[name]
        w_roll = 2.0 * math.pi / float(name.split('-')[1].rstrip('s'))
        sc = Scenario(f'{name}-wp{ratio:g}', sea='jonswap', omega=ratio * w_roll, hs=hs, quad_zeta=QZ)
        for imu in rates:
            res = evaluate_scenario(ship, sc, runs=runs, duration=duration, rate=10.0, seed=seed, burn_in=burn_in,
                                    filters=(MODEL_FREE,), imu_every=int(round(10.0 / imu)),
                                    horizons=(0.0, 5.0, 10.0))
            for r in res.rows:
                rows.append(dict(r, ship=ship.name, imu_rate_hz=imu, peak_over_roll=ratio, hs_m=hs))
            if progress is not None:
                progress(1)
    return rows
