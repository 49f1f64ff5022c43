"""From 3-D coefficients (:class:`~rollyaw_ros.core.hydro_coefficients.HydroCoefficients`, this project's
conventions) and the mass properties to a :class:`~rollyaw_ros.core.vessel.Vessel` (SI): the roll-yaw table
of SPEC section 2.

The vessel keeps one A46 (= A64) and one B46 column: the mean of the two off-diagonal terms, whose
difference (a reciprocity error of the 3-D solution, A46 = A64 exactly in theory) is reported when it
exceeds 1 % of sqrt(A44 A66).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..core.vessel import Vessel, VesselError

if TYPE_CHECKING:
    from ..core.hull import Hull
    from ..core.hydro_coefficients import HydroCoefficients
    from ..core.vessel import HeadingTable

RECIPROCITY_NOTE = 0.01


@dataclass(frozen=True)
class Particulars:
    """What a vessel needs besides its coefficients, SI.

    Attributes
    ----------
    length, beam, draught : float
        Main dimensions, m.
    mass : float
        Displacement mass, kg.
    zg : float
        z of the centre of gravity, m above the waterline (negative below).
    gm : float
        Transverse GM, m.
    I44, I66, I46 : float
        Roll, yaw and roll-yaw moments of inertia, kg m^2.
    """

    length: float
    beam: float
    draught: float
    mass: float
    zg: float
    gm: float
    I44: float
    I66: float
    I46: float


def roll_yaw_table(coef: HydroCoefficients) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, list[str]]:
    """The vessel file's table and loads from sway/roll/yaw coefficients (modes 2, 4, 6).

    Parameters
    ----------
    coef : HydroCoefficients
        3-D coefficients, SI.

    Returns
    -------
    tuple
        (table {column: array} in SI, F4 (N m/m), F6 (N m/m), notes).

    Raises
    ------
    VesselError
        When roll or yaw is missing, or a diagonal damping is negative.
    """
    r, y = coef.mode(4), coef.mode(6)
    a, b = coef.added_mass, coef.damping
    f = coef.excitation
    notes = []
    for name, m in (('A', a), ('B', b)):
        diff = np.abs(m[:, r, y] - m[:, y, r]) / np.sqrt(np.abs(m[:, r, r] * m[:, y, y]))
        diff = np.where(np.isfinite(diff), diff, 0.0)
        if np.max(diff) > RECIPROCITY_NOTE:
            i = int(np.argmax(diff))
            notes.append(f'{name}46 and {name}64 differ by {100 * diff[i]:.1f} % of sqrt({name}44 {name}66) at '
                         f'omega {coef.omega[i]:g} rad/s (reciprocity error of the 3-D solution; the mean is kept)')
    for name in ('A44', 'A66', 'B44', 'B66'):
        m = a if name[0] == 'A' else b
        j = r if name[1] == '4' else y
        if not np.all(np.isfinite(m[:, j, j])):
            raise VesselError(f'the coefficients have no {name} (roll and yaw are both needed)')
    table = {'omega': np.asarray(coef.omega, float), 'A44': a[:, r, r], 'A46': 0.5 * (a[:, r, y] + a[:, y, r]),
             'A66': a[:, y, y], 'B44': b[:, r, r], 'B46': 0.5 * (b[:, r, y] + b[:, y, r]), 'B66': b[:, y, y]}
    if np.any(table['B44'] < 0) or np.any(table['B66'] < 0):
        bad = 'B44' if np.any(table['B44'] < 0) else 'B66'
        i = int(np.argmin(table[bad]))
        if table[bad][i] < -1e-6 * np.max(np.abs(table[bad])):
            raise VesselError(f'{bad} = {table[bad][i]:.4g} < 0 at omega {coef.omega[i]:g} rad/s: the 3-D '
                              'solution is not physical there (irregular frequency or too coarse a mesh?)')
        table[bad] = np.maximum(table[bad], 0.0)
    return table, f[:, r], f[:, y], notes


HEAD_FOLLOWING_RTOL = 1e-3


def heading_table(coef: HydroCoefficients, f4: np.ndarray, f6: np.ndarray, notes: list[str]) -> HeadingTable | None:
    """The :class:`~rollyaw_ros.core.vessel.HeadingTable` of coefficients with loads at several headings, or None.

    The beam-sea column is the beam-sea F4, F6 exactly; in head and following seas the moments of a hull
    symmetric about its centre plane vanish (within 1e-3 of the largest, then exactly 0), otherwise no table is
    made.

    Parameters
    ----------
    coef : HydroCoefficients
        3-D coefficients with ``headings``.
    f4, f6 : numpy.ndarray
        The beam-sea roll and yaw moments, N m/m.
    notes : list of str
        Where a note is appended when no table can be made.

    Returns
    -------
    HeadingTable or None
        The table, or None.
    """
    from ..core.encounter import clean_cos_sin
    from ..core.vessel import HeadingTable
    if coef.headings is None:
        return None
    r, y = coef.mode(4), coef.mode(6)
    beta = np.asarray(coef.headings, float)
    h4, h6 = coef.excitation_h[:, :, r].copy(), coef.excitation_h[:, :, y].copy()
    if not (np.all(np.isfinite(h4)) and np.all(np.isfinite(h6))):
        notes.append('the loads at other headings lack roll or yaw: no heading table (beam seas only)')
        return None
    c, s = clean_cos_sin(beta)
    beam = (c == 0) & (s == 1)
    h4[:, beam], h6[:, beam] = f4[:, None], f6[:, None]
    ends = s == 0
    for name, h in (('F4', h4), ('F6', h6)):
        top = max(float(np.max(np.abs(h))), 1e-300)
        if ends.any() and np.max(np.abs(h[:, ends])) > HEAD_FOLLOWING_RTOL * top:
            notes.append(f'{name} in head or following seas is {np.max(np.abs(h[:, ends])) / top:.2g} of its largest '
                         'value, not 0: not a hull symmetric about its centre plane, no heading table (beam seas '
                         'only)')
            return None
        h[:, ends] = 0.0
    return HeadingTable(beta=beta, F4=h4, F6=h6, source='3-D panel method')


def build_vessel(coef: HydroCoefficients, particulars: Particulars, *, name: str, source: str = '',
                 provenance: str = '', b44_visc: ArrayLike | None = None) -> tuple[Vessel, list[str]]:
    """A :class:`~rollyaw_ros.core.vessel.Vessel` from coefficients and :class:`Particulars`.

    Loads at several headings (``coef.headings``) become the vessel's heading table (:func:`heading_table`).

    Parameters
    ----------
    coef : HydroCoefficients
        3-D coefficients, SI.
    particulars : Particulars
        Mass properties and dimensions.
    name, source, provenance : str
        The vessel's name, source file and provenance text.
    b44_visc : array_like or None
        Viscous roll damping per table frequency, kg m^2/s.

    Returns
    -------
    tuple of (Vessel, list of str)
        The vessel and the notes.

    Raises
    ------
    VesselError
        For fewer than 2 frequencies, GM <= 0 or a dimension or mass not > 0.
    """
    table, f4, f6, notes = roll_yaw_table(coef)
    p = Particulars(**{k: float(v) for k, v in particulars.__dict__.items()})
    n = len(table['omega'])
    if n < 2 or np.any(np.diff(table['omega']) <= 0):
        raise VesselError('the coefficient table needs at least 2 distinct frequencies')
    visc = np.zeros(n) if b44_visc is None else np.broadcast_to(np.asarray(b44_visc, float), (n,)).copy()
    table['B44_visc'] = visc
    if not p.gm > 0:
        raise VesselError(f'GM = {p.gm:.4g} m is not > 0 (the vessel would have no roll restoring)')
    for k in ('length', 'beam', 'draught', 'mass', 'I44', 'I66'):
        if not getattr(p, k) > 0:
            raise VesselError(f'{k} must be > 0, got {getattr(p, k)!r}')
    headings = heading_table(coef, np.asarray(f4), np.asarray(f6), notes)
    return Vessel(name=name, provenance=provenance, source=source, length=p.length, beam=p.beam,
                  draught=p.draught, mass=p.mass, zg=p.zg, gm=p.gm, rho=coef.rho, g=coef.g, I44=p.I44,
                  I66=p.I66, I46=p.I46, omega=table['omega'], table=table, F4=np.asarray(f4), F6=np.asarray(f6),
                  headings=headings), notes


def particulars_from_hull(hull: Hull, rho: float, kg: float, r44: float, r66: float, i46: float) -> Particulars:
    """The :class:`Particulars` of a hull file's hull at a KG and radii of gyration.

    Parameters
    ----------
    hull : Hull
        The hull.
    rho : float
        Water density, kg/m^3.
    kg : float
        Height of G above the keel, m.
    r44, r66 : float
        Radii of gyration, m.
    i46 : float
        Roll-yaw product of inertia, kg m^2.

    Returns
    -------
    Particulars
        SI.
    """
    hs = hull.hydrostatics()
    mass = rho * hs.volume
    return Particulars(length=hs.length, beam=hs.beam, draught=hs.draught, mass=mass, zg=hs.keel_z + kg,
                       gm=hs.gm(kg), I44=mass * r44 ** 2, I66=mass * r66 ** 2, I46=float(i46))
