"""The speed x heading polar table of the ship in one sea state (`rollyaw polar`, docs/underway.md), and the
nearest course or speed change that clears its hazards (for the node's guidance status).

Per speed V (kn) and Circ.1228 encounter angle alpha (deg; 0 head, 90 waves from starboard, 180 following):
the compass course that gives it for the waves' direction (course = wave direction - alpha), the encounter
period of the spectral peak T_E = 2 pi / |omega_e(2 pi / Tp)|, the roll statistics of
:func:`~rollyaw_ros.core.statistics.response_statistics` at that speed and heading (significant amplitude
2 sqrt(m0) single amplitude, the probability that |roll| exceeds the roll limit at least once in the duration,
both at the encounter frequency), and one 0/1 column per hazard of :mod:`.circ1228`. T_W is the peak period Tp
and lambda its deep-water wave length g Tp^2 / (2 pi); T_R the vessel's roll natural period (the coupled
resonance fixed point omega = omega_n(omega) of Eq. 31 at rest, else the uncoupled one) unless given.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..core.damping import roll_natural_frequency
from ..core.encounter import KNOT, encounter_period, wavelength
from ..core.errors import InputError
from ..core.natfreq import resonance_frequency
from ..core.seastate import SpectralSea, TabulatedSpectrum
from ..core.statistics import DEFAULT_DURATION, response_statistics
from ..core.vessel import Vessel
from . import circ1228

COLUMNS = ('speed_kn', 'encounter_angle_deg', 'course_deg', 'encounter_period_s', 'roll_significant_amplitude_deg',
           'roll_exceedance_probability', 'synchronous_roll', 'parametric_roll', 'successive_high_waves',
           'surf_riding', 'roll_tz_s', 'roll_clamped_fraction')
DEFAULT_ROLL_LIMIT_DEG = 30.0          # the node's roll_limit_angle


@dataclass(frozen=True)
class PolarTable:
    """The cells of a polar table, speed-major (every angle of the first speed, then the next speed).

    Attributes
    ----------
    columns : dict
        {name: array over cells} in the order of :data:`COLUMNS` (units in the names).
    speeds_kn : numpy.ndarray
        The speeds of the grid, kn.
    angles_deg : numpy.ndarray
        The encounter angles of the grid, deg.
    meta : dict
        {name: value} of what the table rests on (vessel, sea, T_R, bands, rule).
    """

    columns: dict
    speeds_kn: np.ndarray
    angles_deg: np.ndarray
    meta: dict = field(default_factory=dict)

    def grid(self, name: str) -> np.ndarray:
        """Column ``name`` as an array (speeds, angles).

        Parameters
        ----------
        name : str
            A name of :data:`COLUMNS`.

        Returns
        -------
        numpy.ndarray
            Shape (speeds, angles), in the column's unit.
        """
        return np.asarray(self.columns[name]).reshape(self.speeds_kn.size, self.angles_deg.size)

    @property
    def hazard(self) -> np.ndarray:
        """True per cell where any Circ.1228 hazard is flagged."""
        return np.any([np.asarray(self.columns[h], bool) for h in circ1228.HAZARDS], axis=0)


def roll_period(vessel: Vessel) -> float:
    """T_R: 2 pi over the coupled roll resonance fixed point at rest (Eq. 31), else the uncoupled one.

    Parameters
    ----------
    vessel : Vessel
        The vessel.

    Returns
    -------
    float
        Natural roll period, s.
    """
    w = resonance_frequency(vessel)
    if not (math.isfinite(w) and w > 0):
        w = roll_natural_frequency(vessel)
    return 2.0 * math.pi / w


def _check_grid(values, name, lo, hi):
    v = np.unique(np.asarray(values, dtype=float).ravel())
    if v.size == 0 or not np.all(np.isfinite(v)) or np.any(v < lo) or np.any(v > hi):
        raise InputError(f'{name}: need finite values in [{lo:g}, {hi:g}]')
    return v


def polar_table(vessel: Vessel, sea: SpectralSea | TabulatedSpectrum, wave_direction_deg: float,
                speeds_kn: ArrayLike, angles_deg: ArrayLike, duration: float = DEFAULT_DURATION,
                roll_limit_deg: float = DEFAULT_ROLL_LIMIT_DEG, roll_period_s: float | None = None,
                synchronous_band: float = circ1228.SYNCHRONOUS_BAND, parametric_band: float = circ1228.PARAMETRIC_BAND,
                surf_riding_rule: str = 'circular', progress: Callable[[], object] | None = None) -> PolarTable:
    """The :class:`PolarTable` of ``vessel`` in the spectral ``sea`` over speeds x encounter angles.

    The port side of a cell is the mirror of its starboard side and is not computed again.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    sea : SpectralSea or TabulatedSpectrum
        The spectral sea.
    wave_direction_deg : float
        Where the waves come from, compass, deg.
    speeds_kn : array_like
        Ship speeds, kn, >= 0.
    angles_deg : array_like
        Encounter angles alpha, deg in [0, 360).
    duration : float
        Exposure of the exceedance probability, s.
    roll_limit_deg : float
        Roll angle of the exceedance probability, deg.
    roll_period_s : float or None
        Overrides T_R, s (None: :func:`roll_period`).
    synchronous_band, parametric_band : float
        The bands of :mod:`.circ1228`, dimensionless.
    surf_riding_rule : str
        ``'circular'`` or ``'sector'`` (:func:`~rollyaw_ros.guidance.circ1228.surf_riding_speed`).
    progress : callable or None
        Called once per computed cell.

    Returns
    -------
    PolarTable
        The table, cells speed-major.

    Raises
    ------
    InputError
        On a non-finite wave direction, a roll limit outside (0, 180] deg, a roll period <= 0 s or a grid value
        out of range.
    """
    speeds = _check_grid(speeds_kn, 'speeds', 0.0, 60.0)
    angles = np.unique(np.mod(_check_grid(angles_deg, 'angles', -360.0, 720.0), 360.0))
    chi = float(wave_direction_deg)
    if not math.isfinite(chi):
        raise InputError('wave direction must be a finite compass angle in deg')
    if not (math.isfinite(roll_limit_deg) and 0 < roll_limit_deg <= 180):
        raise InputError('roll limit must be in (0, 180] deg')
    tr = roll_period(vessel) if roll_period_s is None else float(roll_period_s)
    if not (math.isfinite(tr) and tr > 0):
        raise InputError('roll period must be a finite number > 0 s')
    tp, hs = float(sea.tp), float(sea.hs)
    wp = 2.0 * math.pi / tp
    lam = wavelength(wp, vessel.g)
    length = float(vessel.length)
    cache = {}
    rows = {name: [] for name in COLUMNS}
    for v in speeds:
        for a in angles:
            key = (v, min(a, 360.0 - a))          # the port side mirrors the starboard side
            if key not in cache:
                beta = math.radians(180.0 - key[1])
                st = response_statistics(vessel, sea, duration=duration, angle=math.radians(roll_limit_deg),
                                         speed=v * KNOT, heading=beta)
                clamped = 0.0 if st.encounter is None else float(st.encounter.roll_m0_clamped_fraction)
                prob = st.roll_exceedance_probability if st.roll_m0 > 0 else 0.0     # no roll: no exceedance
                cache[key] = (math.degrees(st.roll_significant_amplitude), prob, st.roll_tz, clamped)
                if progress is not None:
                    progress()
            sig, prob, tz, clamped = cache[key]
            te = encounter_period(wp, v * KNOT, math.radians(180.0 - a), vessel.g)
            rows['speed_kn'].append(v)
            rows['encounter_angle_deg'].append(a)
            rows['course_deg'].append(float(np.mod(chi - a, 360.0)))
            rows['encounter_period_s'].append(te)
            rows['roll_significant_amplitude_deg'].append(sig)
            rows['roll_exceedance_probability'].append(prob)
            rows['roll_tz_s'].append(tz)
            rows['roll_clamped_fraction'].append(clamped)
    cols = {k: np.asarray(v, dtype=float) for k, v in rows.items() if v}
    te = cols['encounter_period_s']
    cols['synchronous_roll'] = circ1228.synchronous_roll(te, tr, synchronous_band).astype(int)
    cols['parametric_roll'] = circ1228.parametric_roll(te, tr, lam, length, parametric_band).astype(int)
    cols['successive_high_waves'] = circ1228.successive_high_waves(te, tp, lam, hs, length).astype(int)
    cols['surf_riding'] = circ1228.surf_riding(cols['speed_kn'], cols['encounter_angle_deg'], length,
                                               surf_riding_rule).astype(int)
    meta = {'vessel': vessel.name, 'vessel_file': vessel.source, 'sea': sea.describe(),
            'wave_direction_deg': chi, 'length_m': length, 'roll_period_s': tr, 'wave_period_s': tp,
            'wavelength_m': lam, 'duration_s': float(duration), 'roll_limit_deg': float(roll_limit_deg),
            'synchronous_band': float(synchronous_band), 'parametric_band': float(parametric_band),
            'parametric_wavelength_band': circ1228.PARAMETRIC_WAVELENGTH, 'surf_riding_rule': surf_riding_rule,
            'surf_riding_speed_at_180_kn': float(circ1228.surf_riding_speed(180.0, length, surf_riding_rule))}
    return PolarTable(columns={k: cols[k] for k in COLUMNS}, speeds_kn=speeds, angles_deg=angles, meta=meta)


def _angle_gap(a, b):
    return np.abs((np.asarray(a, dtype=float) - b + 180.0) % 360.0 - 180.0)


def nearest_clearing_change(table: PolarTable, speed_kn: float, alpha_deg: float, deg_per_knot: float = 10.0,
                            max_exceedance: float | None = None) -> tuple[float, float, str]:
    """The cell of ``table`` nearest to the present speed and encounter angle that no Circ.1228 hazard flags.

    With ``max_exceedance``, the cell's roll exceedance probability must also be at most that. Nearness:
    |delta alpha| (deg) + ``deg_per_knot`` x |delta V| (kn): by default a 10 deg course change counts as much as
    1 kn of speed. The present state is taken at its nearest cell. When it is clear the answer is that cell with
    why 'clear'; when no cell is clear, (nan, nan, why). A course change follows from the new angle:
    course = wave direction - alpha (the table's ``course_deg``).

    Parameters
    ----------
    table : PolarTable
        The polar table.
    speed_kn : float
        Present speed, kn.
    alpha_deg : float
        Present encounter angle, deg.
    deg_per_knot : float
        Weight of a speed change, deg per kn.
    max_exceedance : float or None
        Largest roll exceedance probability of a clearing cell, dimensionless.

    Returns
    -------
    tuple of (float, float, str)
        New speed (kn), new encounter angle (deg), why.
    """
    cols = table.columns
    v = np.asarray(cols['speed_kn'], dtype=float)
    a = np.asarray(cols['encounter_angle_deg'], dtype=float)
    here = int(np.argmin(np.abs(v - float(speed_kn)) * deg_per_knot + _angle_gap(a, float(alpha_deg))))
    flags = {h: np.asarray(cols[h], bool) for h in circ1228.HAZARDS}
    bad = np.any(list(flags.values()), axis=0)
    if max_exceedance is not None:
        over = np.asarray(cols['roll_exceedance_probability'], dtype=float) > float(max_exceedance)
        flags['roll_exceedance'] = over
        bad = bad | over
    present = [name for name, f in flags.items() if f[here]]
    where = f'{v[here]:g} kn, encounter angle {a[here]:g} deg'
    if not bad[here]:
        return float(v[here]), float(a[here]), f'clear: no hazard at {where}'
    cost = np.abs(v - v[here]) * deg_per_knot + _angle_gap(a, a[here])
    cost = np.where(bad, np.inf, cost)
    best = int(np.argmin(cost))
    if not np.isfinite(cost[best]):
        return math.nan, math.nan, f'{", ".join(present)} at {where}; no speed and course of the table clears it'
    change = []
    if v[best] != v[here]:
        change.append(f'speed {v[here]:g} -> {v[best]:g} kn')
    if a[best] != a[here]:
        course = cols.get('course_deg')
        turn = f'encounter angle {a[here]:g} -> {a[best]:g} deg'
        if course is not None:
            turn += f' (course {course[here]:g} -> {course[best]:g} deg)'
        change.append(turn)
    return float(v[best]), float(a[best]), f'{", ".join(present)} at {where}; clears with ' + ' and '.join(change)
