"""Self-calibration (issue 23): the roll natural frequency and damping the ship's own motion shows adjust the
model the node runs (RAO, natural frequencies, resonance rule, the filter), when the evidence is clear.

The IMU sea-state estimator (:mod:`rollyaw_ros.identification`) fits the GM (through the roll natural
frequency) and the roll damping beyond the vessel file's. The rule, stated once (:func:`evidence`):

* the estimate is valid, was fitted with a heading (not from the roll alone) and its stability verdict is not
  ``unknown`` (the estimator could tell);
* its GM is precise: sigma at most ``calibration_gm_sigma`` of the GM (default 5 %);
* and it differs from the model's GM by more than two sigmas (else the model is kept: nothing to correct);
* the change is bounded: |GM / GM_file - 1| at most ``calibration_max_change`` (default 0.5); a larger one
  says the vessel file is wrong in more than its GM, so it is reported and not applied;
* the extra roll damping is applied when it is positive, more than two sigmas and its sigma at most 0.02 of
  critical, capped at 0.3 of critical (a linear term added to the table's viscous column at every frequency).

A calibration holds until a new one replaces it (a clear estimate more than one sigma away from it) or the
vessel file changes; an estimate that cannot tell does not undo it (a ship's GM does not come back by itself).
The stability status keeps comparing the estimate with the vessel FILE's GM: a GM that differs from the file is
a stability finding for the crew whether or not the model follows it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from ..core.damping import roll_natural_frequency

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from ..identification.result import SeaStateEstimate

CALIBRATION_FIELDS = ('t_s', 'active', 'gm_file_m', 'gm_m', 'gm_sigma_m', 'gm_factor', 'extra_damping_ratio',
                      'extra_damping_ratio_sigma')
MAX_EXTRA_DAMPING = 0.3          # of critical: the cap of the added linear roll damping
MAX_EXTRA_SIGMA = 0.02           # of critical: the extra damping's sigma must be at most this to be applied


@dataclass(frozen=True)
class Calibration:
    """What the model takes from one clear IMU estimate (SI).

    Its window end ``t_s``, the GM with its sigma, the vessel file's GM, the linear roll damping added
    (fraction of critical at the natural frequency).

    Attributes
    ----------
    t_s : float
        The end of the estimate's window, s.
    gm_m, gm_sigma_m : float
        The estimated GM and its sigma, m.
    gm_file_m : float
        The vessel file's GM, m.
    extra_damping_ratio : float
        Linear roll damping added, fraction of critical at the natural frequency (0: none).
    extra_damping_ratio_sigma : float
        Its sigma, fraction of critical (NaN when none is added).
    """

    t_s: float
    gm_m: float
    gm_sigma_m: float
    gm_file_m: float
    extra_damping_ratio: float = 0.0
    extra_damping_ratio_sigma: float = math.nan

    @property
    def gm_factor(self) -> float:
        """GM / the vessel file's GM, dimensionless."""
        return self.gm_m / self.gm_file_m

    def vessel(self, file_vessel: Vessel) -> Vessel:
        """The vessel file's vessel with this GM (C44 = m g GM) and the extra linear roll damping.

        Parameters
        ----------
        file_vessel : rollyaw_ros.core.vessel.Vessel
            The vessel of the vessel file.

        Returns
        -------
        rollyaw_ros.core.vessel.Vessel
            The calibrated vessel (named '... (self-calibrated)').
        """
        vessel = replace(file_vessel, gm=self.gm_m, name=f'{file_vessel.name} (self-calibrated)')
        if self.extra_damping_ratio > 0:
            wn = roll_natural_frequency(vessel)
            c = vessel.coefficients(np.atleast_1d(min(max(wn, vessel.omega_range[0]), vessel.omega_range[1])))
            extra = float(2.0 * self.extra_damping_ratio * np.sqrt(c.C44 * c.m44)[0])
            table = dict(vessel.table, B44_visc=vessel.table['B44_visc'] + extra)
            vessel = replace(vessel, table=table)
        return vessel

    def describe(self) -> str:
        """One line: the GM with its sigma, the file's GM, the damping added, the estimate's time."""
        text = f'GM {self.gm_m:.3g} +/- {self.gm_sigma_m:.2g} m (vessel file {self.gm_file_m:.3g} m)'
        if self.extra_damping_ratio > 0:
            text += f', roll damping +{self.extra_damping_ratio:.3g} of critical'
        return text + f' from the IMU estimate of t {self.t_s:.0f} s'

    def row(self, active: bool = True) -> np.ndarray:
        """The float64 row of :data:`CALIBRATION_FIELDS`.

        Parameters
        ----------
        active : bool
            Whether the model runs this calibration (1.0 or 0.0 in the row).

        Returns
        -------
        numpy.ndarray
            Shape (8,), in the units the field names say.
        """
        return np.array([self.t_s, 1.0 if active else 0.0, self.gm_file_m, self.gm_m, self.gm_sigma_m,
                         self.gm_factor, self.extra_damping_ratio, self.extra_damping_ratio_sigma], dtype=float)


def evidence(estimate: SeaStateEstimate | None, gm_file: float, gm_model: float, max_sigma: float = 0.05,
             max_change: float = 0.5) -> tuple[Calibration | None, str]:
    """``(Calibration, '')`` when ``estimate`` is clear evidence to adjust the model, else ``(None, reason)``.

    ``estimate`` (a SeaStateEstimate) against a model whose GM is ``gm_model`` (the vessel file's is
    ``gm_file``; m); the rule: the module docstring.

    Parameters
    ----------
    estimate : SeaStateEstimate or None
        The latest IMU estimate.
    gm_file, gm_model : float
        The vessel file's and the model's GM, m.
    max_sigma : float
        ``calibration_gm_sigma``: the largest GM sigma, a fraction of the GM.
    max_change : float
        ``calibration_max_change``: the largest |GM / gm_file - 1| applied.

    Returns
    -------
    calibration : Calibration or None
        The calibration when the evidence is clear.
    reason : str
        Why not ('' when it is).
    """
    if estimate is None or not estimate.valid:
        return None, 'no valid IMU estimate'
    if estimate.from_roll_alone:
        return None, 'the estimate is from the roll alone (no heading): it cannot separate the GM from the sea'
    if estimate.stability == 'unknown':
        return None, f'the estimate cannot tell ({estimate.stability_message or "verdict unknown"})'
    gm, sigma = float(estimate.gm_m), float(estimate.gm_sigma_m)
    if not (math.isfinite(gm) and math.isfinite(sigma) and gm > 0 and sigma > 0):
        return None, 'the estimate has no GM'
    if sigma > max_sigma * gm:
        return None, f'GM sigma {sigma:.2g} m is more than {max_sigma:g} of the GM'
    if abs(gm - gm_model) <= 2.0 * sigma:
        return None, f'GM {gm:.3g} m agrees with the model ({gm_model:.3g} m) within 2 sigma'
    if abs(gm / gm_file - 1.0) > max_change:
        return None, (f'GM {gm:.3g} m is more than {max_change:g} away from the vessel file\'s {gm_file:.3g} m: '
                      'the file is wrong in more than its GM (not applied)')
    extra, extra_sigma = float(estimate.roll_damping_extra_ratio), float(estimate.roll_damping_ratio_sigma)
    usable = (math.isfinite(extra) and math.isfinite(extra_sigma) and extra > 2.0 * extra_sigma
              and extra_sigma <= MAX_EXTRA_SIGMA)
    return Calibration(t_s=float(estimate.time_s), gm_m=gm, gm_sigma_m=sigma, gm_file_m=float(gm_file),
                       extra_damping_ratio=min(extra, MAX_EXTRA_DAMPING) if usable else 0.0,
                       extra_damping_ratio_sigma=extra_sigma if usable else math.nan), ''


def replaces(new: Calibration, current: Calibration | None) -> bool:
    """A new calibration replaces the current one when it differs by more than one of its sigmas.

    Parameters
    ----------
    new : Calibration
        The new calibration.
    current : Calibration or None
        The one in use.

    Returns
    -------
    bool
        True when ``new`` is to be used.
    """
    return current is None or abs(new.gm_m - current.gm_m) > new.gm_sigma_m
