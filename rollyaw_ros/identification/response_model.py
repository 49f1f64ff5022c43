"""The model response spectra the fit compares with the measured ones (SI, one-sided, per rad/s).

S_roll(w) = |Z4c(w; f C44, B44 + dB44)|^2 S_J(w; Hs, Tp, gamma) + N_roll and S_yaw(w) = |Z6c|^2 S_J + N_yaw:
the coupled RAO of :func:`rollyaw_ros.core.rao.coupled_rao` with the vessel's table coefficients (its linear
``B44`` and ``B44_visc``) evaluated inside the table only, the restoring C44 scaled by the GM factor f and a
constant added roll damping dB44 = zeta_a B_ref (B_ref = 2 sqrt(C44 m44(wn)) of the vessel file), the exact-
normalized JONSWAP of :mod:`rollyaw_ros.core.wave_spectra` (m0 = Hs^2/16; for a free gamma its normalization is
interpolated from exact quadratures at 25 values, 1e-7 relative), and white IMU noise floors N.
"""
from __future__ import annotations

import dataclasses
import math
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import CubicSpline

from ..core.damping import roll_natural_frequency
from ..core.rao import ScaledRao
from ..core.wave_spectra import jonswap_shape, shape_integral

if TYPE_CHECKING:
    from ..core.vessel import Vessel

GAMMA_BOUNDS = (1.0, 7.0)
# The roll natural periods searched (s): real ships roll at 5-30 s whatever the vessel file says; the GM factor's
# bounds are those of this range on each vessel (NaturalFrequency.factor_bounds), not a band around the file's.
ROLL_PERIOD_RANGE_S = (5.0, 30.0)
# Fit parameters and their bounds (the fit works on their logarithms; gamma on its own scale). gm_factor's
# entry is only the outer limit: the fit uses the vessel's ROLL_PERIOD_RANGE_S bounds.
PARAMS = ('hs', 'tp', 'gamma', 'gm_factor', 'zeta_added')
BOUNDS = {'hs': (0.02, 30.0), 'tp': (2.5, 40.0), 'gamma': GAMMA_BOUNDS, 'gm_factor': (0.02, 50.0),
          'zeta_added': (1e-4, 1.5)}


@lru_cache(maxsize=1)
def _normalization_spline():
    g = np.linspace(GAMMA_BOUNDS[0], GAMMA_BOUNDS[1], 25)
    return CubicSpline(g, [1.0 / (5.0 * shape_integral(float(x))) for x in g])


def jonswap_any_gamma(omega: ArrayLike, hs: float, tp: float, gamma: float) -> np.ndarray:
    """JONSWAP (m^2 s/rad) at ``omega`` for any gamma in GAMMA_BOUNDS, exact normalization to 1e-7.

    Parameters
    ----------
    omega : array_like
        Wave frequencies, rad/s.
    hs : float
        Significant wave height, m.
    tp : float
        Peak period, s.
    gamma : float
        Peak enhancement, clipped to GAMMA_BOUNDS.

    Returns
    -------
    numpy.ndarray
        The one-sided wave spectral density at ``omega``, m^2 s/rad.
    """
    wp = 2.0 * math.pi / tp
    a = float(_normalization_spline()(min(max(gamma, GAMMA_BOUNDS[0]), GAMMA_BOUNDS[1])))
    return a * (5.0 / 16.0) * hs * hs / wp * jonswap_shape(np.asarray(omega) / wp, gamma)


_NATURAL = {}


def _natural(vessel):
    """The :class:`NaturalFrequency` of ``vessel``, kept for the last few vessels (one per estimator)."""
    key = id(vessel)
    hit = _NATURAL.get(key)
    if hit is None or hit.vessel is not vessel:
        if len(_NATURAL) > 8:
            _NATURAL.clear()
        hit = _NATURAL[key] = NaturalFrequency(vessel)
    return hit


class ResponseModel:
    """The vessel's coefficients on a fixed grid ``omega`` (inside its table), ready for fast evaluation.

    Parameters
    ----------
    vessel : Vessel
        The ship.
    omega : array_like
        The frequency grid, rad/s, inside the vessel's table (raises outside it: never extrapolated).
    """

    def __init__(self, vessel: Vessel, omega: ArrayLike) -> None:
        self.vessel = vessel
        self.omega = np.asarray(omega, dtype=float)
        self.coef = vessel.coefficients(self.omega)           # raises outside the table: never extrapolated
        self.natural = _natural(vessel)
        self.wn_file = self.natural(1.0)
        m44 = float(vessel.coefficients(np.atleast_1d(self.wn_file), out_of_range='clamp').m44[0])
        self.b_ref = 2.0 * math.sqrt(vessel.C44 * m44)
        self.scaled = ScaledRao(self.coef, vessel.C44, self.b_ref)   # coupled_rao bit for bit, its fixed parts once

    def rao(self, gm_factor: float, zeta_added: float) -> tuple[np.ndarray, np.ndarray]:
        """(Z4c, Z6c) rad/m on the grid with C44 * gm_factor and B44 + zeta_added * B_ref.

        Parameters
        ----------
        gm_factor : float
            GM over the vessel file's, dimensionless.
        zeta_added : float
            Added roll damping as a fraction of B_ref (critical at the file's wn), dimensionless.

        Returns
        -------
        z4c, z6c : numpy.ndarray
            Complex roll and yaw RAOs on the grid, rad/m.
        """
        return self.scaled(gm_factor, zeta_added)

    def spectra(self, p: dict[str, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(S_wave, S_roll, S_yaw) without noise on the grid for parameters ``p`` (a dict of PARAMS).

        Parameters
        ----------
        p : dict
            {name: value} of PARAMS (hs m, tp s, gamma, gm_factor, zeta_added).

        Returns
        -------
        s_wave : numpy.ndarray
            Wave spectrum on the grid, m^2 s/rad.
        s_roll, s_yaw : numpy.ndarray
            Roll and yaw response spectra on the grid, rad^2 s/rad.
        """
        z4, z6 = self.rao(p['gm_factor'], p['zeta_added'])
        s = jonswap_any_gamma(self.omega, p['hs'], p['tp'], p['gamma'])
        return s, (z4.real ** 2 + z4.imag ** 2) * s, (z6.real ** 2 + z6.imag ** 2) * s


class NaturalFrequency:
    """wn(f), rad/s: the undamped uncoupled roll natural frequency with GM x f.

    The root of w^2 (I44 + A44(w)) = f C44 on a dense grid over the table (linear interpolation between 2001
    points; the table's ends outside it, as :func:`~rollyaw_ros.core.damping.roll_natural_frequency`, which it
    equals to 1e-6 where w^2 m44 rises).

    Parameters
    ----------
    vessel : Vessel
        The ship.
    points : int
        Points of the grid over the table.
    """

    def __init__(self, vessel: Vessel, points: int = 2001) -> None:
        self.vessel = vessel
        lo, hi = vessel.omega_range
        self.w = np.linspace(lo, hi, points)
        c = vessel.coefficients(self.w)
        self.m44, self.b44 = np.asarray(c.m44, dtype=float), np.asarray(c.B44, dtype=float)
        self.k = self.w ** 2 * self.m44                    # the C44 that puts wn at w
        self.monotone = bool(np.all(np.diff(self.k) > 0))

    def factor(self, wn: float) -> float:
        """The GM factor f whose natural frequency is ``wn`` rad/s: wn^2 (I44 + A44(wn)) / C44.

        The table's ends are held outside it, as :meth:`__call__`.

        Parameters
        ----------
        wn : float
            Roll natural frequency, rad/s.

        Returns
        -------
        float
            The GM factor, dimensionless.
        """
        m44 = float(np.interp(wn, self.w, self.m44))
        return wn * wn * m44 / self.vessel.C44

    def factor_bounds(self, periods: tuple[float, float] = ROLL_PERIOD_RANGE_S) -> tuple[float, float]:
        """(f_lo, f_hi): the GM factors of the longest and shortest roll natural period of ``periods`` (s).

        Parameters
        ----------
        periods : tuple of float
            Roll natural periods, s.

        Returns
        -------
        f_lo, f_hi : float
            The GM factors of the longest and the shortest period, dimensionless.
        """
        return self.factor(2.0 * math.pi / max(periods)), self.factor(2.0 * math.pi / min(periods))

    def __call__(self, gm_factor):
        c44 = self.vessel.C44 * gm_factor
        if not self.monotone:
            return natural_frequency(self.vessel, gm_factor)
        if c44 <= self.k[0]:
            return math.sqrt(c44 / self.m44[0])
        if c44 >= self.k[-1]:
            return math.sqrt(c44 / self.m44[-1])
        return float(np.interp(c44, self.k, self.w))

    def damping_ratio(self, gm_factor: float, zeta_added: float, b_ref: float) -> tuple[float, float]:
        """The total linear roll damping ratio at wn, and wn.

        The damping is table B44 + B44_visc + zeta_added b_ref at wn, as a fraction of critical
        2 sqrt(f C44 (I44 + A44(wn))).

        Parameters
        ----------
        gm_factor : float
            GM over the vessel file's, dimensionless.
        zeta_added : float
            Added damping as a fraction of ``b_ref``, dimensionless.
        b_ref : float
            Reference damping, N m s/rad.

        Returns
        -------
        zeta : float
            Damping ratio, fraction of critical.
        wn : float
            Roll natural frequency, rad/s.
        """
        wn = self(gm_factor)
        wc = min(max(wn, self.w[0]), self.w[-1])
        b = float(np.interp(wc, self.w, self.b44)) + zeta_added * b_ref
        m44 = float(np.interp(wc, self.w, self.m44))
        return b / (2.0 * math.sqrt(self.vessel.C44 * gm_factor * m44)), wn


def natural_frequency(vessel: Vessel, gm_factor: float) -> float:
    """Undamped uncoupled roll natural frequency (rad/s) with the vessel's GM times ``gm_factor`` (bisection).

    Parameters
    ----------
    vessel : Vessel
        The ship.
    gm_factor : float
        GM over the vessel file's, dimensionless.

    Returns
    -------
    float
        The natural frequency, rad/s.
    """
    return roll_natural_frequency(dataclasses.replace(vessel, gm=vessel.gm * gm_factor))


def gm_from_natural_frequency(vessel: Vessel, wn: float) -> float:
    """GM (m) of C44 = rho g V GM = wn^2 (I44 + A44(wn)) with the vessel's inertia and displacement.

    Parameters
    ----------
    vessel : Vessel
        The ship.
    wn : float
        Roll natural frequency, rad/s.

    Returns
    -------
    float
        The metacentric height, m.
    """
    m44 = float(vessel.coefficients(np.atleast_1d(wn), out_of_range='clamp').m44[0])
    return wn * wn * m44 / (vessel.rho * vessel.g * vessel.volume)
