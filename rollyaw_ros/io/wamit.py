"""WAMIT numeric output: ``.1`` (added mass and damping), ``.3`` (diffraction excitation) or ``.2``
(Haskind excitation), ``.hst`` (hydrostatic restoring); read with WAMIT's non-dimensionalization undone.

WAMIT's conventions (WAMIT User Manual, "Definitions of nondimensional quantities"): time factor e^{+i omega t}
and phases relative to the incident wave elevation at the origin, as in this project, so nothing is
conjugated; ``BETA`` is the direction of wave propagation from the +x axis, beam seas towards +y are 90 deg.
With L the length scale ``ULEN``, rho, g and the wave amplitude A:

    A_ij = rho L^k Abar_ij,  B_ij = rho L^k omega Bbar_ij,   k = 3 (i, j <= 3), 4 (one of them > 3), 5 (both > 3)
    X_i  = rho g A L^m Xbar_i,                               m = 2 (i <= 3), 3 (i > 3)
    C_ij = rho g L^k Cbar_ij,                                k = 2 (3,3), 3 (3,4), (3,5), 4 (4,4), (4,5), (5,5)

Rows: ``.1`` ``PER I J Abar [Bbar]`` (PER = -1 and 0 are the zero- and infinite-frequency limits: skipped),
``.2``/``.3`` ``PER BETA I Mod Pha Re Im``, ``.hst`` ``I J Cbar``. PER is the period in s (WAMIT's default
IPEROUT = 1) or, with ``frequency='omega'``, omega in rad/s. Any whitespace, Fortran ``E`` or ``D`` exponents.
The reader returns :class:`~rollyaw_ros.core.hydro_coefficients.HydroCoefficients` of modes 2, 4, 6 (other modes are
read and ignored) and C44. WAMIT's BETA is this project's relative heading beta (docs/underway.md: propagation
towards +x is 0, towards +y 90 deg): the rows of every heading in [0, 180] deg that has roll and yaw at every
frequency become ``headings`` / ``excitation_h`` (the phase is already against the elevation at the origin, the
yaw axis x_ref = 0 of the import); other headings (the port side, incomplete ones) are skipped.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ..core.errors import InputError
from ..core.hydro_coefficients import MODES, HydroCoefficients
from .files import read_text_limited

MAX_WAMIT_BYTES = 64 * 1024 * 1024      # many frequencies and headings make long .3 files


class WamitError(InputError):
    """A WAMIT file that cannot be read; the message names the file and line."""


def _k_added(i, j):
    return 3 + (i > 3) + (j > 3)


def _m_force(i):
    return 2 if i <= 3 else 3


def _k_restoring(i, j):
    return 2 + (i > 3) + (j > 3)


def _rows(path, ncols_min, what):
    path = Path(path)
    if not path.is_file():
        raise WamitError(f'{path}: {what} file not found')
    rows = []
    text = read_text_limited(path, WamitError, f'WAMIT {what} file', MAX_WAMIT_BYTES)
    for n, line in enumerate(text.splitlines(), start=1):
        text = line.strip()
        if not text:
            continue
        try:
            vals = [float(v.replace('D', 'E').replace('d', 'e')) for v in text.split()]
        except ValueError:
            raise WamitError(f'{path}: line {n}: not a row of numbers') from None
        if len(vals) < ncols_min:
            raise WamitError(f'{path}: line {n}: {len(vals)} values, a {what} row has at least {ncols_min}')
        if not all(map(math.isfinite, vals)):
            raise WamitError(f'{path}: line {n}: values must be finite')
        rows.append(vals)
    if not rows:
        raise WamitError(f'{path}: no rows')
    return rows


def _omega(per, frequency):
    return 2.0 * math.pi / per if frequency == 'period' else per


def read_wamit(one: str | os.PathLike, excitation: str | os.PathLike, hst: str | os.PathLike | None = None, *,
               ulen: float = 1.0, rho: float = 1025.0, g: float = 9.80665, frequency: str = 'period',
               beta_deg: float = 90.0) -> tuple[HydroCoefficients, float | None]:
    """Read a WAMIT ``.1`` file and a ``.3`` (or ``.2``) file (and optionally ``.hst``), dimensional SI.

    The excitation is the total of the file (WAMIT's .3 and .2 do not split Froude-Krylov and scattering): it
    goes into ``diffraction``, ``froude_krylov`` is 0.

    Parameters
    ----------
    one : str or os.PathLike
        The ``.1`` file (added mass and damping).
    excitation : str or os.PathLike
        The ``.3`` or ``.2`` file.
    hst : str or os.PathLike, optional
        The ``.hst`` file (restoring).
    ulen : float
        WAMIT's length scale ULEN, m.
    rho : float
        Water density, kg/m^3.
    g : float
        Acceleration of gravity, m/s^2.
    frequency : str
        What PER is: 'period' (s, WAMIT's IPEROUT = 1) or 'omega' (rad/s).
    beta_deg : float
        The heading of the beam-sea excitation, deg (WAMIT's BETA).

    Returns
    -------
    coefficients : HydroCoefficients
        Modes 2, 4, 6, SI, with the complete headings in [0, 180] deg.
    c44 : float or None
        Roll restoring from the ``.hst`` file, N m/rad (None without one).

    Raises
    ------
    InputError
        For an unknown ``frequency``; WamitError (an InputError) for an unreadable file, a malformed row, a
        missing heading, frequency, mode or C(4,4).
    """
    if frequency not in ('period', 'omega'):
        raise InputError("frequency must be 'period' or 'omega'")
    added, damp = {}, {}
    for vals in _rows(one, 4, '.1'):
        per, i, j = vals[0], int(vals[1]), int(vals[2])
        if per <= 0:
            continue                   # -1: omega = 0, 0: omega = infinity (added mass only)
        if len(vals) < 5:
            raise WamitError(f'{one}: a row at PER {per:g} has no damping')
        w = _omega(per, frequency)
        key = round(w, 12)
        k = _k_added(i, j)
        added.setdefault(key, {})[(i, j)] = rho * ulen ** k * vals[3]
        damp.setdefault(key, {})[(i, j)] = rho * ulen ** k * w * vals[4]
    if not added:
        raise WamitError(f'{one}: no finite, non-zero frequency')
    force = {}
    by_heading = {}
    for vals in _rows(excitation, 7, '.3/.2'):
        per, beta, i = vals[0], vals[1], int(vals[2])
        if per <= 0:
            continue
        w = _omega(per, frequency)
        value = rho * g * ulen ** _m_force(i) * complex(vals[5], vals[6])
        b = beta % 360.0
        if b <= 180.0 + 1e-9:
            by_heading.setdefault(round(min(b, 180.0), 9), {}).setdefault(round(w, 12), {})[i] = value
        if abs(((beta - beta_deg) + 180.0) % 360.0 - 180.0) > 1e-6:
            continue
        force.setdefault(round(w, 12), {})[i] = value
    if not force:
        raise WamitError(f'{excitation}: no row at wave heading {beta_deg:g} deg (beam seas)')
    omegas = sorted(added)
    missing = [w for w in omegas if w not in force]
    if missing:
        raise WamitError(f'{excitation}: no excitation at omega {missing[0]:g} rad/s, which {one} has')
    nf = len(omegas)
    a = np.full((nf, 3, 3), np.nan)
    b = np.full((nf, 3, 3), np.nan)
    f = np.full((nf, 3), np.nan + 0j)
    for n, w in enumerate(omegas):
        for p, i in enumerate(MODES):
            for q, j in enumerate(MODES):
                if (i, j) in added[w]:
                    a[n, p, q] = added[w][(i, j)]
                    b[n, p, q] = damp[w][(i, j)]
            if i in force[w]:
                f[n, p] = force[w][i]
    for mode in (4, 6):
        p = MODES.index(mode)
        if np.any(np.isnan(a[:, p, p])) or np.any(np.isnan(f[:, p])):
            raise WamitError(f'{one}, {excitation}: mode {mode} is missing at some frequency')
    c44 = None
    if hst is not None:
        for vals in _rows(hst, 3, '.hst'):
            if int(vals[0]) == 4 and int(vals[1]) == 4:
                c44 = rho * g * ulen ** _k_restoring(4, 4) * vals[2]
        if c44 is None:
            raise WamitError(f'{hst}: no C(4,4) row')
    complete = [h for h in sorted(by_heading) if all(w in by_heading[h] and 4 in by_heading[h][w] and
                                                      6 in by_heading[h][w] for w in omegas)]
    headings, exc_h = None, None
    if len(complete) >= 2:
        headings = np.radians(np.array(complete, float))
        exc_h = np.full((nf, len(complete), 3), np.nan + 0j)
        for h, key in enumerate(complete):
            for n, w in enumerate(omegas):
                for p, i in enumerate(MODES):
                    if i in by_heading[key][w]:
                        exc_h[n, h, p] = by_heading[key][w][i]
    coef = HydroCoefficients(omega=np.array(omegas), added_mass=a, damping=b, froude_krylov=np.zeros_like(f),
                             diffraction=f, rho=rho, g=g, water_depth=math.inf, x_ref=0.0,
                             info={'source': 'WAMIT', 'ulen_m': ulen}, headings=headings, excitation_h=exc_h)
    return coef, c44
