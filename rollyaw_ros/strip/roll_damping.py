"""Ikeda's component roll damping of a generated hull at zero speed, split into the vessel file's linear and
quadratic terms (docs/vessel_from_particulars.md, *Roll damping*).

Components (Ikeda's method as summarized by Himeno 1981 and ITTC 7.5-02-07-04.5; Kawahara, Maekawa & Ikeda
2009 give a simplified regression of the same components, not used here):

- wave making: the radiation damping B44 of the coefficient table (strip theory or the panel method), not
  repeated here;
- friction (Kato 1958) and eddy making (Ikeda 1978) of the naked hull:
  :func:`~rollyaw_ros.core.viscous_estimates.ikeda` on the hull's sections; friction does not depend on the
  amplitude (a linear term, per table row), eddy making is exactly (8/3pi) w phi_a B44q with
  B44q = (rho/2) int d^4 C_R (a quadratic term);
- lift: zero at zero speed;
- bilge keels (:mod:`.bilge_keel`): per unit frequency the normal-force part is c0 + c1 phi_a, the
  hull-pressure part grows faster than phi_a (the girth S0 of its negative pressure grows with phi_a); their sum
  is fitted by k0 + k1 phi_a (k0, k1 >= 0, least squares in relative terms over ``FIT_AMPLITUDES_DEG``), the
  linear and quadratic terms the vessel file can hold; the fit's largest relative error is reported.

:class:`RollDamping` keeps every component at the table frequencies and evaluates both the direct formulas and
the fitted linear + quadratic model at any amplitude.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import nnls

from ..core.damping import HARMONIC_FACTOR
from ..core.hull import Hull
from ..core.vessel import ViscousRollDamping
from ..core.viscous_estimates import ikeda
from .bilge_keel import BilgeKeels, KeelSection, bilge_keel_damping

FIT_AMPLITUDES_DEG = (5.0, 15.0)
FIT_POINTS = 37
REFERENCE_AMPLITUDE = math.radians(10.0)   # where friction and eddy are evaluated (both scale exactly)


@dataclass(frozen=True)
class RollDamping:
    """Ikeda's components of a hull at the table frequencies ``omega``, SI.

    Attributes
    ----------
    omega : numpy.ndarray
        Table frequencies, rad/s.
    rho : float
        Water density, kg/m^3.
    friction : numpy.ndarray
        Linear friction damping per row, kg m^2/s.
    eddy_q : float
        B44q of eddy making, N m s^2.
    keel_linear : numpy.ndarray
        The bilge keels' fitted linear part per row, kg m^2/s.
    keel_q : float
        The bilge keels' fitted quadratic part, N m s^2.
    keel_fit_error : float
        The largest relative error of the fitted keel damping over the fit range, dimensionless.
    fit_amplitudes_deg : tuple of float
        The fit range, deg.
    keels : BilgeKeels or None
        Input of the direct formulas (None without keels).
    section : KeelSection or None
        Input of the direct formulas (None without keels).
    friction_info : dict or None
        What the friction estimate used.
    """

    omega: np.ndarray
    rho: float
    friction: np.ndarray
    eddy_q: float
    keel_linear: np.ndarray
    keel_q: float
    keel_fit_error: float
    fit_amplitudes_deg: tuple[float, ...]
    keels: BilgeKeels | None = None
    section: KeelSection | None = None
    friction_info: dict | None = None

    @property
    def linear(self) -> np.ndarray:
        """The vessel file's linear viscous roll damping per row (kg m^2/s): friction + keels' linear part."""
        return self.friction + self.keel_linear

    @property
    def quadratic(self) -> float:
        """The vessel file's B44q (N m s^2): eddy making + the keels' quadratic part."""
        return self.eddy_q + self.keel_q

    def components_at(self, omega: ArrayLike, phi_a: float) -> dict[str, np.ndarray]:
        """The direct formulas at a roll amplitude (friction interpolated on the table).

        Parameters
        ----------
        omega : array_like
            Frequencies, rad/s.
        phi_a : float
            Roll amplitude, rad.

        Returns
        -------
        dict
            {name: equivalent linear damping at ``omega``, kg m^2/s}.
        """
        omega = np.atleast_1d(np.asarray(omega, float))
        # Kato's friction: w C_f with C_f ~ w^-1/2 (and phi_a^-1, cancelling phi_a): exactly ~ sqrt(w)
        out = {'friction': self.friction[0] * np.sqrt(omega / self.omega[0]),
               'eddy': HARMONIC_FACTOR * omega * phi_a * self.eddy_q}
        if self.keels is not None:
            bk = bilge_keel_damping(omega, phi_a, self.keels, self.section, self.rho)
            out['bilge_keel_normal'], out['bilge_keel_hull'] = bk['normal'], bk['hull']
        else:
            out['bilge_keel_normal'] = out['bilge_keel_hull'] = np.zeros_like(omega)
        return out

    def model_at(self, omega: ArrayLike, phi_a: float) -> np.ndarray:
        """The vessel file's model at ``phi_a``: linear(omega) + (8/3pi) omega phi_a B44q.

        Parameters
        ----------
        omega : array_like
            Frequencies, rad/s.
        phi_a : float
            Roll amplitude, rad.

        Returns
        -------
        numpy.ndarray
            Equivalent linear damping, kg m^2/s.
        """
        omega = np.atleast_1d(np.asarray(omega, float))
        return np.interp(omega, self.omega, self.linear) + HARMONIC_FACTOR * omega * phi_a * self.quadratic

    def viscous_block(self) -> ViscousRollDamping:
        """The :class:`~rollyaw_ros.core.vessel.ViscousRollDamping` of the vessel (linear parts: B44_visc column)."""
        parts = [('ikeda_friction', self.friction, 'kg m^2/s', 'Kato (1958) via Ikeda, per table row'),
                 ('ikeda_eddy', self.eddy_q, 'N m s^2', 'Ikeda (1978) eddy making, naked hull')]
        if self.keels is not None:
            parts += [('ikeda_bilge_keel_linear', self.keel_linear, 'kg m^2/s',
                       f'bilge keels {self.keels.length:g} x {self.keels.height:g} m, per table row'),
                      ('ikeda_bilge_keel_quadratic', self.keel_q, 'N m s^2',
                       f'bilge keels; hull-pressure part fitted over {self.fit_amplitudes_deg[0]:g}-'
                       f'{self.fit_amplitudes_deg[1]:g} deg, largest error {100 * self.keel_fit_error:.1f} %')]
        source = ('Ikeda component method at zero speed (Himeno 1981; ITTC 7.5-02-07-04.5): friction (Kato) and '
                  'eddy making of the naked hull' + (', bilge keels (normal force and hull pressure)'
                                                     if self.keels is not None else ', no bilge keels')
                  + '; wave damping is the table B44; no lift at zero speed; rollyaw vessel')
        return ViscousRollDamping(B44q=self.quadratic, linear=np.array(self.linear, float), components=tuple(parts),
                                  source=source)


def roll_damping(hull: Hull, omega: ArrayLike, rho: float, zg: float, keels: BilgeKeels | None = None,
                 section: KeelSection | None = None, fit_amplitudes_deg: Sequence[float] = FIT_AMPLITUDES_DEG
                 ) -> RollDamping:
    """:class:`RollDamping` of ``hull`` (a :class:`~rollyaw_ros.core.hull.Hull`) at ``omega``.

    Parameters
    ----------
    hull : Hull
        The hull.
    omega : array_like
        Table frequencies, rad/s.
    rho : float
        Water density, kg/m^3.
    zg : float
        z of G, the roll axis, m.
    keels : BilgeKeels or None
        :class:`~rollyaw_ros.strip.bilge_keel.BilgeKeels` on ``section``, or None.
    section : KeelSection or None
        The :class:`~rollyaw_ros.strip.bilge_keel.KeelSection` the keels sit on.
    fit_amplitudes_deg : sequence of float
        Roll amplitudes of the linear + quadratic fit of the keels' damping, deg.

    Returns
    -------
    RollDamping
        The components, SI.
    """
    omega = np.asarray(omega, float)
    phi = REFERENCE_AMPLITUDE
    _, parts = ikeda(hull, omega, rho, phi, zg)
    friction = np.asarray(parts['friction'], float) * np.ones_like(omega)
    eddy_q = float(np.mean(parts['eddy'] / (HARMONIC_FACTOR * omega * phi)))
    keel_linear, keel_q, err = np.zeros_like(omega), 0.0, 0.0
    if keels is not None:
        amps = np.radians(np.linspace(*fit_amplitudes_deg, FIT_POINTS))
        unit = np.ones(1)
        normal = np.array([bilge_keel_damping(unit, a, keels, section, rho)['normal'][0] for a in amps])
        hullp = np.array([bilge_keel_damping(unit, a, keels, section, rho)['hull'][0] for a in amps])
        # normal force: exactly c0 + c1 phi_a per unit omega; hull pressure: least squares h0 + h1 phi_a
        # per unit omega the keels give c0 + c1 phi_a (normal force) plus a hull-pressure part that grows faster
        # than phi_a (its negative-pressure girth grows with phi_a): fitted as k0 + k1 phi_a, k0, k1 >= 0 (the
        # file's B44_visc and B44q are), least squares in relative terms over the fit range
        total = normal + hullp
        weight = 1.0 / total
        design = np.column_stack([np.ones_like(amps), amps])
        (k0, k1), _ = nnls(design * weight[:, None], total * weight)
        err = float(np.max(np.abs(design @ np.array([k0, k1]) - total) / total))
        keel_linear = k0 * omega
        keel_q = float(k1 / HARMONIC_FACTOR)
    return RollDamping(omega=omega, rho=float(rho), friction=friction, eddy_q=eddy_q, keel_linear=keel_linear,
                       keel_q=keel_q, keel_fit_error=err, fit_amplitudes_deg=tuple(fit_amplitudes_deg), keels=keels,
                       section=section, friction_info={'r_f_m': parts['r_f_m'],
                                                       'wetted_surface_m2': parts['wetted_surface_m2']})
