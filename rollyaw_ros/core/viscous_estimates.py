"""Viscous roll damping B44* (SPEC section 3, Eq. 8: B44 = int b44 dxi + B44*): the estimates, and what a
vessel file's ``viscous_roll_damping`` block declares turned into numbers (:func:`block_damping`).

Two estimates, both explicit (nothing is added unless asked for):

- ``fraction_of_critical(zeta, ...)``: B44* = 2 zeta sqrt(C44 (I44 + A44(omega_n))), a constant, with
  omega_n the undamped roll natural frequency found on the computed A44(omega) (fixed point of
  omega_n^2 = C44 / (I44 + A44(omega_n)), A44 interpolated, clamped to the table ends).
- ``ikeda(...)``: the zero-speed, naked-hull components of Ikeda's method for a roll amplitude phi_a,
  linearised (equivalent linear damping, frequency dependent):
  friction after Kato (1958), B_F = (4/3pi) rho S r_f^3 phi_a omega C_f, C_f = 1.328 (3.22 r_f^2 phi_a^2
  / (T nu))^-1/2 with T = 2 pi / omega the roll period (Kato's Reynolds number 0.512 (r_f phi_a)^2 omega / nu),
  S the wetted surface and r_f the mean distance of the wetted contour from the roll axis (computed from the
  sections, not from Ikeda's regression);
  eddy making after Ikeda (1978), per section B_E' = (4/3pi) rho d^4 omega phi_a C_R with C_R from the
  section's Lewis form (a1, a3), its area coefficient, the bilge radius estimate and OG (the depth of the
  roll axis below the waterline), integrated over the length. Wave damping is the potential part already
  in B44; lift and bilge-keel components (forward speed, appendages) are not included.

The vessel-file block (:mod:`rollyaw_ros.io.viscous_block` parses and validates it into a :class:`ViscousBlock`;
docs/vessel_format.md): its quadratic parts add up to ``B44q`` (N m s^2), its linear parts to a per-row
addition to the ``B44_visc`` column (kg m^2/s). The fractions of critical are taken at the vessel's undamped
roll natural frequency; Ikeda's eddy making, linear in the roll amplitude, is the harmonic linearization of a
quadratic B44q; Kato's friction does not depend on it and stays linear.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .errors import InputError
from .hull import Hull
from .lewis_form import lewis_parameters
from .vessel import Vessel

NU_SEA = 1.19e-6      # kinematic viscosity of sea water at 15 deg C, m^2/s


def natural_roll_frequency(omega: ArrayLike, a44: ArrayLike, i44: float, c44: float,
                           iterations: int = 200) -> tuple[float, bool]:
    """The undamped roll natural frequency omega_n on the table A44(omega), and whether it is inside the table.

    The fixed point of omega_n^2 = C44 / (I44 + A44(omega_n)), A44 interpolated linearly, clamped to the table
    ends.

    Parameters
    ----------
    omega : array_like
        Table frequencies, rad/s.
    a44 : array_like
        Roll added inertia at them, kg m^2.
    i44 : float
        Roll moment of inertia, kg m^2.
    c44 : float
        Roll restoring, N m per rad.
    iterations : int
        Most damped fixed-point steps.

    Returns
    -------
    omega_n : float
        rad/s.
    inside : bool
        True when omega_n lies inside the table.
    """
    omega, a44 = np.asarray(omega, float), np.asarray(a44, float)
    w = math.sqrt(c44 / (i44 + float(np.interp(omega[len(omega) // 2], omega, a44))))
    for _ in range(iterations):
        w_new = math.sqrt(c44 / (i44 + float(np.interp(w, omega, a44))))
        if abs(w_new - w) < 1e-12 * w:
            break
        w = 0.5 * (w + w_new)
    return w, bool(omega[0] <= w <= omega[-1])


def fraction_of_critical(zeta: float, omega: ArrayLike, a44: ArrayLike, i44: float,
                         c44: float) -> tuple[float, float, bool]:
    """The roll damping B44* = 2 zeta sqrt(C44 (I44 + A44(omega_n))) of a damping ratio zeta.

    Parameters
    ----------
    zeta : float
        Fraction of critical, in [0, 1).
    omega : array_like
        Table frequencies, rad/s.
    a44 : array_like
        Roll added inertia at them, kg m^2.
    i44 : float
        Roll moment of inertia, kg m^2.
    c44 : float
        Roll restoring, N m per rad.

    Returns
    -------
    b44 : float
        B44*, kg m^2/s.
    omega_n : float
        The undamped roll natural frequency, rad/s.
    inside : bool
        True when omega_n lies inside the table.

    Raises
    ------
    InputError
        When zeta is outside [0, 1).
    """
    if not 0 <= zeta < 1:
        raise InputError(f'viscous roll damping fraction of critical must be in [0, 1), got {zeta:g}')
    wn, inside = natural_roll_frequency(omega, a44, i44, c44)
    a_n = float(np.interp(wn, omega, a44))
    return 2.0 * zeta * math.sqrt(c44 * (i44 + a_n)), wn, inside


def _bilge_radius(beam, d, h0, sigma):
    """Ikeda's estimate of the bilge radius of a section (m)."""
    s = min(sigma, 0.99)
    rb = 2.0 * d * math.sqrt(max(h0 * (s - 1.0) / (math.pi - 4.0), 0.0))
    if h0 >= 1.0 and rb > d:
        rb = d
    if h0 < 1.0 and rb > h0 * d:
        rb = 0.5 * beam
    return rb


def eddy_coefficient(a1: float, a3: float, m: float, d: float, sigma: float, og: float) -> float:
    """Ikeda's eddy-making coefficient C_R of a Lewis section rolling about a point OG below the waterline.

    Parameters
    ----------
    a1, a3 : float
        Lewis coefficients (half breadth M(1 + a1 + a3)).
    m : float
        Lewis scale factor M, m.
    d : float
        Draught, m.
    sigma : float
        Area coefficient.
    og : float
        Depth of the roll axis below the waterline, m.

    Returns
    -------
    float
        C_R (>= 0), dimensionless.
    """
    beam = 2.0 * m * (1.0 + a1 + a3)
    h0 = 0.5 * beam / d
    f1 = 0.5 * (1.0 + math.tanh(20.0 * (sigma - 0.7)))
    f2 = (0.5 * (1.0 - math.cos(math.pi * sigma))
          - 1.5 * (1.0 - math.exp(-5.0 * (1.0 - sigma))) * math.sin(math.pi * sigma) ** 2)
    f3 = 1.0 + 4.0 * math.exp(-1.65e5 * (1.0 - sigma) ** 2)
    h0p = h0 * d / (d - og)
    sp = (sigma * d - og) / (d - og)

    def r_of(psi):     # distance from O of the contour point at angle psi from the downward vertical
        return m * math.hypot((1 + a1) * math.sin(psi) - a3 * math.sin(3 * psi),
                              (1 - a1) * math.cos(psi) + a3 * math.cos(3 * psi))

    candidates = [0.0]
    if a3 != 0 and abs(a1 * (1 + a3) / (4 * a3)) <= 1:
        candidates.append(0.5 * math.acos(a1 * (1 + a3) / (4 * a3)))
    psi = max(candidates, key=r_of)
    r_max = r_of(psi)
    a_ = (-2 * a3 * math.cos(5 * psi) + a1 * (1 - a3) * math.cos(3 * psi)
          + ((6 - 3 * a1) * a3 ** 2 + (a1 ** 2 - 3 * a1) * a3 + a1 ** 2) * math.cos(psi))
    b_ = (-2 * a3 * math.sin(5 * psi) + a1 * (1 - a3) * math.sin(3 * psi)
          + ((6 + 3 * a1) * a3 ** 2 + (3 * a1 + a1 ** 2) * a3 + a1 ** 2) * math.sin(psi))
    h = 1 + a1 ** 2 + 9 * a3 ** 2 + 2 * a1 * (1 - 3 * a3) * math.cos(2 * psi) - 6 * a3 * math.cos(4 * psi)
    gamma = (math.sqrt(math.pi) * f3 * (r_max + 2 * m / h * math.hypot(a_, b_))
             / (2 * d * (1 - og / d) * math.sqrt(h0p * sp)))
    cp = 0.5 * (0.87 * math.exp(-gamma) - 4 * math.exp(-0.187 * gamma) + 3)
    rb = _bilge_radius(beam, d, h0, sigma)
    shape = (1 - f1 * rb / d) * (1 - og / d - f1 * rb / d) + f2 * (h0 - f1 * rb / d) ** 2
    return max((r_max / d) ** 2 * cp * shape, 0.0)


def ikeda(hull: Hull, omega: ArrayLike, rho: float, roll_amplitude: float, zg: float,
          nu: float = NU_SEA) -> tuple[np.ndarray, dict[str, object]]:
    """Ikeda's friction + eddy-making B44* on a frequency grid, linearized at one roll amplitude.

    Parameters
    ----------
    hull : Hull
        The hull's sections.
    omega : array_like
        Frequencies, rad/s.
    rho : float
        Water density, kg/m^3.
    roll_amplitude : float
        Roll amplitude phi_a, rad (> 0).
    zg : float
        z of G, the roll axis, m (negative below the waterline).
    nu : float
        Kinematic viscosity, m^2/s.

    Returns
    -------
    b44 : numpy.ndarray
        B44* at ``omega``, kg m^2/s.
    parts : dict
        ``friction``, ``eddy`` (kg m^2/s, arrays), ``r_f_m`` (the mean roll radius of the wetted contour, m),
        ``wetted_surface_m2``.

    Raises
    ------
    InputError
        For a roll amplitude <= 0, a roll axis below a section's keel, or a section without a Lewis form.
    """
    omega = np.asarray(omega, float)
    if not roll_amplitude > 0:
        raise InputError('Ikeda roll damping needs a roll amplitude > 0')
    og = -zg                                          # depth of the roll axis below the waterline
    x = hull.x
    cr = np.zeros(len(x))
    d4 = np.zeros(len(x))
    rbar = np.zeros(len(x))
    girth = np.zeros(len(x))
    for i, s in enumerate(hull.sections):
        if s.empty:
            continue
        d = s.draught
        if og >= d:
            raise InputError(f'Ikeda roll damping: the roll axis ({og:g} m below the waterline) is not above '
                             f'the keel of {s.label}')
        if not s.thin:      # a thin end plate: friction only (Ikeda's eddy regression is for ship sections)
            a1, a3, m = s.lewis_fit() if s.lewis is not None else lewis_parameters(2 * s.half_breadth, d,
                                                                                  min(s.area_coefficient, 0.999))
            cr[i] = eddy_coefficient(a1, a3, m, d, min(s.area_coefficient, 0.999), og)
            d4[i] = d ** 4
        seg = np.hypot(np.diff(s.y), np.diff(s.z))
        my, mz = 0.5 * (s.y[1:] + s.y[:-1]), 0.5 * (s.z[1:] + s.z[:-1])
        rbar[i] = np.sum(np.hypot(my, mz - zg) * seg) / np.sum(seg)
        girth[i] = 2 * np.sum(seg)
    eddy = np.trapezoid(d4 * cr, x) * 4.0 / (3.0 * math.pi) * rho * omega * roll_amplitude
    area = np.trapezoid(girth, x)
    rf = np.trapezoid(girth * rbar, x) / area
    cf = 1.328 * (3.22 * rf ** 2 * roll_amplitude ** 2 * omega / (2.0 * math.pi * nu)) ** -0.5     # 1/T = w/2pi
    friction = 4.0 / (3.0 * math.pi) * rho * area * rf ** 3 * roll_amplitude * omega * cf
    return friction + eddy, {'friction': friction, 'eddy': eddy, 'r_f_m': rf, 'wetted_surface_m2': area}


IKEDA_BLOCK_AMPLITUDE_RAD = 0.1      # roll amplitude Ikeda's parts are evaluated at (the eddy part's B44q does
                                     # not depend on it; the friction part does not either)


@dataclass(frozen=True)
class ViscousBlock:
    """What a vessel file's ``viscous_roll_damping`` block declares, SI, nothing computed yet; None: not given.

    Attributes
    ----------
    quadratic : float
        B44q as given, N m s^2.
    quadratic_fraction : float
        A quadratic damping as a fraction of critical at roll amplitude ``quadratic_amplitude``.
    quadratic_amplitude : float
        That roll amplitude, rad.
    linear : float
        A linear damping, kg m^2/s.
    linear_fraction : float
        A linear damping as a fraction of critical.
    ikeda_hull : Hull
        The :class:`~rollyaw_ros.core.hull.Hull` of Ikeda's estimate.
    ikeda_name : str
        The hull file as the block names it.
    """

    quadratic: float = None
    quadratic_fraction: float = None
    quadratic_amplitude: float = None
    linear: float = None
    linear_fraction: float = None
    ikeda_hull: object = None
    ikeda_name: str = ''


@dataclass(frozen=True)
class BlockDamping:
    """The damping a :class:`ViscousBlock` gives a vessel.

    Attributes
    ----------
    B44q : float
        Quadratic roll damping, N m s^2.
    linear : numpy.ndarray
        The addition to the ``B44_visc`` column per table row, kg m^2/s.
    components : tuple
        (name, value, unit, note) in the block's order.
    hull_volume : float
        Displaced volume of the Ikeda hull, m^3 (None without one).
    """

    B44q: float
    linear: np.ndarray
    components: tuple
    hull_volume: float = None


def block_damping(vessel: Vessel, block: ViscousBlock) -> BlockDamping:
    """The :class:`BlockDamping` of a vessel file's viscous block on its vessel.

    A quadratic B44q from a fraction zeta of critical at amplitude X4a: (8/3pi) wn X4a B44q = 2 zeta wn m44(wn);
    a linear one: 2 zeta sqrt(C44 m44(wn)), wn the undamped roll natural frequency (solved only when a fraction
    is given). Ikeda's parts on the hull at the vessel's table frequencies, rho and zg: B44q = mean of the eddy
    part / ((8/3pi) omega phi_a), friction per row.

    Parameters
    ----------
    vessel : Vessel
        The vessel (a :class:`~rollyaw_ros.core.vessel.Vessel`, SI) without the block's damping.
    block : ViscousBlock
        The parsed block.

    Returns
    -------
    BlockDamping
        B44q (N m s^2), the linear addition per row (kg m^2/s) and the components.

    Raises
    ------
    InputError
        Only from the Ikeda part: the roll axis below a section's keel, a section without a Lewis form.
    """
    from .damping import HARMONIC_FACTOR, roll_natural_frequency
    parts, b44q = [], 0.0
    linear = np.zeros_like(vessel.omega)
    if block.quadratic_fraction is not None or block.linear_fraction is not None:
        wn = roll_natural_frequency(vessel)
        m44n = float(vessel.coefficients(np.atleast_1d(wn), out_of_range='clamp').m44[0])
    if block.quadratic is not None:
        b44q += block.quadratic
        parts.append(('quadratic', block.quadratic, 'N m s^2', 'B44q as given'))
    if block.quadratic_fraction is not None:
        zeta, xa = block.quadratic_fraction, block.quadratic_amplitude
        q = 2.0 * zeta * wn * m44n / (HARMONIC_FACTOR * wn * xa)
        b44q += q
        parts.append(('quadratic_from_fraction_of_critical', q, 'N m s^2',
                      f'(8/3pi) wn X4a B44q = {zeta:g} of critical at X4a = {math.degrees(xa):g} deg, '
                      f'wn = {wn:.4g} rad/s'))
    if block.linear is not None:
        linear += block.linear
        parts.append(('linear', block.linear, 'kg m^2/s', 'as given'))
    if block.linear_fraction is not None:
        zeta = block.linear_fraction
        b = 2.0 * zeta * math.sqrt(vessel.C44 * m44n)
        linear += b
        parts.append(('linear_fraction_of_critical', b, 'kg m^2/s', f'{zeta:g} of critical at wn = {wn:.4g} rad/s'))
    volume = None
    if block.ikeda_hull is not None:
        phi = IKEDA_BLOCK_AMPLITUDE_RAD
        _, ik = ikeda(block.ikeda_hull, vessel.omega, vessel.rho, phi, vessel.zg)
        q = float(np.mean(ik['eddy'] / (HARMONIC_FACTOR * vessel.omega * phi)))
        fric = np.asarray(ik['friction'], float) * np.ones_like(vessel.omega)
        b44q += q
        linear += fric
        parts.append(('ikeda_eddy', q, 'N m s^2', f'Ikeda eddy making from {block.ikeda_name}'))
        parts.append(('ikeda_friction', fric, 'kg m^2/s', 'Kato friction (Ikeda), per table row'))
        volume = block.ikeda_hull.hydrostatics().volume
    return BlockDamping(B44q=b44q, linear=linear, components=tuple(parts), hull_volume=volume)
