"""Natural (system) frequencies and resonance (SPEC section 5, the paper's Eqs. 25-32).

The coefficients depend on the wave frequency, so each formula gives a natural frequency *at* a wave
frequency omega. The resonance the ship actually meets is the fixed point omega = wn(omega) of the
interpolated coefficients, found here by bracketing and Brent's method; the frequency of the largest coupled
roll response (peak |Z4c|) is found separately, since damping shifts it from the fixed point.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from .rao import coupled_rao
from .vessel import Coefficients, Vessel


@dataclass(frozen=True)
class NaturalFrequencies:
    """Natural frequencies (rad/s) at each wave frequency ``omega``.

    Uncoupled yaw has no restoring (C66 = 0), so its Eq. (32) frequency is 0 and is not listed.

    Attributes
    ----------
    omega : numpy.ndarray
        Wave frequencies, rad/s.
    wn : numpy.ndarray
        Coupled, undamped, Eq. (31), rad/s.
    wnR, wnI : numpy.ndarray
        From Re|S| = 0 and Im|S| = 0, Eqs. (28), (29), rad/s.
    wnRI : numpy.ndarray
        sqrt(wnR^2 + wnI^2) as in Table 2, rad/s.
    wn4 : numpy.ndarray
        Uncoupled roll, Eq. (32), rad/s.
    """

    omega: np.ndarray
    wn: np.ndarray
    wnR: np.ndarray
    wnI: np.ndarray
    wnRI: np.ndarray
    wn4: np.ndarray

    def columns(self) -> dict[str, np.ndarray]:
        """Named columns with units (``omega_rad_per_s``, ``wn_rad_per_s``, ...), the form the CLI writes."""
        return {'omega_rad_per_s': self.omega, 'wn_rad_per_s': self.wn, 'wnR_rad_per_s': self.wnR,
                'wnI_rad_per_s': self.wnI, 'wnRI_rad_per_s': self.wnRI, 'wn4_rad_per_s': self.wn4}


def natural_frequencies(coef: Coefficients) -> NaturalFrequencies:
    """The natural frequencies of Eqs. (28)-(32) at the frequencies of ``coef`` (vectorized).

    Parameters
    ----------
    coef : Coefficients
        Coefficients at the wave frequencies, SI.

    Returns
    -------
    NaturalFrequencies
        The natural frequencies at each wave frequency, rad/s.
    """
    m44, m46, m66 = coef.m44, coef.m46, coef.m66
    b44, b46, b66, c44 = coef.B44, coef.B46, coef.B66, coef.C44
    det_m = m44 * m66 - m46 * m46
    wn = np.sqrt(c44 * m66 / det_m)
    wnr = np.sqrt((c44 * m66 + b44 * b66 - b46 * b46) / det_m)
    wni = np.sqrt(np.abs(b66 * c44 / (b66 * m44 + b44 * m66 - 2.0 * b46 * m46)))
    wn4 = np.sqrt(c44 / m44)
    omega = np.asarray(coef.omega, dtype=float)
    return NaturalFrequencies(omega=omega, wn=wn, wnR=wnr, wnI=wni, wnRI=np.hypot(wnr, wni), wn4=wn4)


def resonance_frequencies(vessel: Vessel, which: str = 'wn', samples: int = 400) -> np.ndarray:
    """Every fixed point omega = w_which(omega) inside the vessel's table, ascending.

    Sign changes of w_which(omega) - omega on a fine grid are bracketed and refined by Brent's method to
    1e-12 rad/s.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    which : str
        A field of :class:`NaturalFrequencies`: 'wn', 'wnR', 'wnI', 'wnRI' or 'wn4'.
    samples : int
        Points of the grid scanned for sign changes.

    Returns
    -------
    numpy.ndarray
        The fixed points, rad/s (empty when there is none).
    """
    lo, hi = vessel.omega_range

    def gap(w):
        return float(getattr(natural_frequencies(vessel.coefficients(w)), which)) - w

    grid = np.linspace(lo, hi, samples)
    values = getattr(natural_frequencies(vessel.coefficients(grid)), which) - grid
    roots = []
    for i in np.flatnonzero(np.sign(values[:-1]) * np.sign(values[1:]) <= 0):
        if values[i] == 0.0:
            roots.append(float(grid[i]))
        elif values[i + 1] != 0.0:
            roots.append(brentq(gap, grid[i], grid[i + 1], xtol=1e-12))
    if values[-1] == 0.0:
        roots.append(float(grid[-1]))
    return np.unique(np.round(roots, 12))


def resonance_frequency(vessel: Vessel, which: str = 'wn') -> float:
    """The fixed point omega = w_which(omega) (the first if several), or NaN if the table has none.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    which : str
        A field of :class:`NaturalFrequencies` (:func:`resonance_frequencies`).

    Returns
    -------
    float
        The resonance frequency, rad/s, or NaN.
    """
    roots = resonance_frequencies(vessel, which)
    return float(roots[0]) if roots.size else float('nan')


def peak_response_frequency(vessel: Vessel, samples: int = 2000) -> tuple[float, float]:
    """The frequency and size of the largest coupled roll RAO over the vessel's table, refined by Brent.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    samples : int
        Points of the grid searched before refining.

    Returns
    -------
    omega : float
        Frequency of the peak, rad/s.
    z4c : float
        |Z4c| there, rad/m.
    """
    lo, hi = vessel.omega_range
    grid = np.linspace(lo, hi, samples)
    amp = np.abs(coupled_rao(vessel.coefficients(grid))[0])
    i = int(np.argmax(amp))
    a, b = grid[max(i - 1, 0)], grid[min(i + 1, samples - 1)]
    res = minimize_scalar(lambda w: -abs(coupled_rao(vessel.coefficients(w))[0]), bounds=(a, b),
                          method='bounded', options={'xatol': 1e-10})
    if -res.fun >= amp[i]:
        return float(res.x), float(-res.fun)
    return float(grid[i]), float(amp[i])
