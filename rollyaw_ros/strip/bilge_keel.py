"""Ikeda's bilge-keel roll damping at zero speed (Ikeda, Komatsu, Himeno & Tanaka 1976-79, as given by
Himeno 1981, *Prediction of ship roll damping: state of the art*, Univ. of Michigan NAME report 239, and by the
ITTC Recommended Procedure 7.5-02-07-04.5, *Numerical estimation of roll damping*, 2011, sec. 2.2.5.1).

A pair of bilge keels (one each side) of length ``l`` and height ``b`` (normal to the hull) sits at the
45 degree point of the midship section's circular bilge (radius R; the section of flat bottom and vertical
sides). With r the distance from the roll axis (through G, a depth OG below the waterline) to the keel root,
f = 1 + 0.3 exp(-160 (1 - sigma)) the flow's speed-up at the bilge (sigma the midship area coefficient) and
roll phi = phi_a sin(w t), two components, each the harmonic linearization (equivalent linear damping,
kg m^2/s) of a moment quadratic in the roll rate:

- **normal force** on the keels, drag coefficient C_D = 22.5 b / (pi r phi_a f) + 2.4 (the Keulegan-Carpenter
  dependence):  B_N = (8 / 3 pi) rho r^3 l b w phi_a f^2 C_D;
- **hull pressure** the keels' vortices induce on the hull: C_p+ = 1.2 in front of a keel, falling linearly
  to 0 at the waterline (or the centreline), C_p- = -22.5 b / (pi r phi_a f) - 1.2 behind it over a girth
  S0 = 0.3 pi f r phi_a + 1.95 b:  B_H = (4 / 3 pi) rho r^2 w phi_a f^2 l I, with
  I = -C_p- I_minus + C_p+ I_plus the pressure moment per unit pressure coefficient, both keels together.
  :func:`pressure_integrals` integrates it on the section itself (side, bilge arc, bottom; Ikeda's closed
  form d^2 (-A C_p- + B C_p+) approximates the arc's share by regression, ``test_vessel_from_particulars``
  compares the two).

Because C_D and C_p- grow like 1/phi_a, each component is w (c0 + c1 phi_a + ...) : an amplitude-independent
(linear) part and a part growing with the amplitude (quadratic in the roll rate). :func:`bilge_keel_damping`
evaluates them at any amplitude; :mod:`.roll_damping` splits them into the vessel file's linear and quadratic
terms. The keel's own wave making (small) is not included.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError

CP_PLUS = 1.2
GIRTH_POINTS = 4000            # midpoint rule on each branch of the girth (error ~1e-7 of the integral)


@dataclass(frozen=True)
class BilgeKeels:
    """A pair of bilge keels.

    Attributes
    ----------
    length : float
        Length of each keel, m.
    height : float
        Their breadth normal to the hull, m.

    Raises
    ------
    InputError
        When either is not a finite number > 0 m.
    """

    length: float
    height: float

    def __post_init__(self):
        for name in ('length', 'height'):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InputError(f'bilge keel {name} must be a finite number > 0 m, got {v!r}')


@dataclass(frozen=True)
class KeelSection:
    """The section the keels sit on.

    Attributes
    ----------
    half_breadth : float
        Half-breadth b, m.
    draught : float
        Draught d, m.
    radius : float
        Bilge radius, m.
    sigma : float
        Area coefficient, dimensionless.
    og : float
        Depth of the roll axis below the waterline, m (negative above).
    """

    half_breadth: float
    draught: float
    radius: float
    sigma: float
    og: float

    def keel_point(self) -> tuple[float, float]:
        """(y, z) of the keel root: the 45 degree point of the bilge arc (the corner when R = 0), m."""
        c = self.radius * (1.0 - math.sqrt(0.5))
        return self.half_breadth - c, -self.draught + c

    def lever(self) -> float:
        """r: distance from the roll axis (0, -og) to the keel root, m (ITTC 7.5-02-07-04.5 eq. 2.31)."""
        y, z = self.keel_point()
        return math.hypot(y, z + self.og)

    def speed_up(self) -> float:
        """The speed-up f = 1 + 0.3 exp(-160 (1 - sigma)) of the flow at the bilge, dimensionless."""
        return 1.0 + 0.3 * math.exp(-160.0 * (1.0 - self.sigma))


def _branches(sec, n=GIRTH_POINTS):
    """The two girth branches from the keel root, as (s, q) on a midpoint grid: s the girth from the keel, q
    the signed lever y n_z - (z - z_O) n_y of a unit pressure at that point (n the outward normal). 'up' runs
    over the bilge arc to the side and up to the waterline, 'down' over the arc to the bottom and in to the
    centreline.
    """
    b, d, rr, og = sec.half_breadth, sec.draught, sec.radius, sec.og
    cy, cz = b - rr, -d + rr
    zo = -og
    out = {}
    for name, arc_to, line_len in (('up', 0.0, d - rr), ('down', -0.5 * math.pi, b - rr)):
        arc_len = 0.25 * math.pi * rr
        total = arc_len + line_len
        s = (np.arange(n) + 0.5) * (total / n)
        ds = total / n
        on_arc = s < arc_len
        sign = 1.0 if name == 'up' else -1.0
        phi = -0.25 * math.pi + sign * np.where(on_arc, s, arc_len) / max(rr, 1e-300)
        if rr == 0:
            phi = np.full_like(s, arc_to)
        y = np.where(on_arc, cy + rr * np.cos(phi), cy + rr * math.cos(arc_to))
        z = np.where(on_arc, cz + rr * np.sin(phi), cz + rr * math.sin(arc_to))
        ny, nz = np.where(on_arc, np.cos(phi), math.cos(arc_to)), np.where(on_arc, np.sin(phi), math.sin(arc_to))
        t = s - arc_len                                   # along the straight part beyond the arc
        if name == 'up':
            y = np.where(on_arc, y, b)
            z = np.where(on_arc, z, cz + t)
        else:
            y = np.where(on_arc, y, cy - t)
            z = np.where(on_arc, z, -d)
        q = y * nz - (z - zo) * ny
        out[name] = (s, q, ds, total)
    return out


def pressure_integrals(sec: KeelSection, s0: float) -> tuple[float, float]:
    """The moments of Ikeda's hull-pressure model on the section, by the midpoint rule along the girth.

    Per metre of length, per unit pressure coefficient, both keels: C_p- acts over the girth ``s0`` behind a
    keel (one keel's 'behind' is towards the side, the other's towards the bottom: the roll flow is mirrored),
    C_p+ in front, falling linearly from the keel to 0 at the girth's end. The moment of both keels is
    I = -C_p- I_minus + C_p+ I_plus.

    Parameters
    ----------
    sec : KeelSection
        The section.
    s0 : float
        Girth behind a keel over which C_p- acts, m.

    Returns
    -------
    tuple of float
        (I_minus, I_plus), m^2.
    """
    br = _branches(sec)
    i_minus = i_plus = 0.0
    for name, sign in (('up', 1.0), ('down', -1.0)):
        s, q, ds, total = br[name]
        edges = np.concatenate([[0.0], np.cumsum(q * ds)])         # int_0^s q at the cell edges
        i_minus += sign * float(np.interp(min(s0, total), np.arange(len(edges)) * ds, edges))
        i_plus += sign * float(np.sum((1.0 - s / total) * q) * ds)
    return i_minus, i_plus


def bilge_keel_damping(omega: ArrayLike, phi_a: float, keels: BilgeKeels, sec: KeelSection, rho: float
                       ) -> dict[str, np.ndarray]:
    """Equivalent linear damping of the bilge keels at a roll amplitude.

    Parameters
    ----------
    omega : array_like
        Frequencies, rad/s.
    phi_a : float
        Roll amplitude, rad, > 0.
    keels : BilgeKeels
        The keels.
    sec : KeelSection
        The section they sit on.
    rho : float
        Water density, kg/m^3.

    Returns
    -------
    dict
        {'normal': B_N, 'hull': B_H}, each an array over omega, kg m^2/s.

    Raises
    ------
    InputError
        When ``phi_a`` is not > 0.
    """
    omega = np.asarray(omega, float)
    if not phi_a > 0:
        raise InputError('bilge keel damping needs a roll amplitude > 0')
    r, f = sec.lever(), sec.speed_up()
    kc = 22.5 * keels.height / (math.pi * r * phi_a * f)
    cd = kc + 2.4
    normal = 8.0 / (3.0 * math.pi) * rho * r ** 3 * keels.length * keels.height * omega * phi_a * f ** 2 * cd
    s0 = 0.3 * math.pi * f * r * phi_a + 1.95 * keels.height
    i_minus, i_plus = pressure_integrals(sec, s0)
    cp_minus = -kc - 1.2
    moment = -cp_minus * i_minus + CP_PLUS * i_plus
    hull = 4.0 / (3.0 * math.pi) * rho * r ** 2 * omega * phi_a * f ** 2 * keels.length * moment
    return {'normal': normal, 'hull': hull}
