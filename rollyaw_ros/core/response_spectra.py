"""Roll and yaw response spectra on a frequency grid inside the vessel's table, with extra roll damping.

S_R(w) = |Z(w)|^2 S(w) (one-sided, rad^2 s/rad for roll and yaw), moments m_n = int w^n S_R dw by the
trapezoidal rule on a uniform grid over the coefficient table (the RAO is known nowhere else). The wave
energy outside the table is not dropped silently: :class:`SpectralGrid` reports it.

:class:`RollYawResponse` evaluates the coupled RAO of Eq. (13) at fixed frequencies for any extra linear
roll damping dB44 (added to B44), batched: Cramer's rule with h11 -> h11 + i w dB44 is exact algebra,
det -> det0 + i w dB44 h22, and the roll numerator does not depend on dB44. This is what the fixed points
of :mod:`rollyaw_ros.core.damping` iterate on.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .errors import InputError
from .seastate import SpectralSea, TabulatedSpectrum
from .vessel import Coefficients, Vessel

DEFAULT_POINTS = 4001        # uniform grid points over the table (0.9 rad/s wide: 2.25e-4 rad/s spacing)
MAX_POINTS = 2 ** 16 + 1     # adaptive refinement stops here
REFINE_RTOL = 1e-4           # m0 and m2 of roll must agree to this between a grid and its every-other point


@dataclass(frozen=True)
class RollYawResponse:
    """h-matrix pieces of Eq. (13) at the frequencies of a :class:`~rollyaw_ros.core.vessel.Coefficients`.

    With h11 = C44 - w^2 m44 + i w B44, h12 = -w^2 m46 + i w B46, h22 = -w^2 m66 + i w B66 (N m per rad).

    Attributes
    ----------
    omega : numpy.ndarray
        Frequency of the motion, rad/s (the encounter frequency |omega_e| of a ship underway,
        :mod:`rollyaw_ros.core.underway`).
    det0 : numpy.ndarray
        h11 h22 - h12 h21 without extra damping, complex, (N m)^2 per rad^2.
    num4 : numpy.ndarray
        The roll numerator h22 F4 - h12 F6, complex, (N m)^2 per rad per m.
    h11, h12, h22 : numpy.ndarray
        The h-matrix entries, complex, N m per rad.
    F4, F6 : numpy.ndarray
        Exciting moments, complex, N m per m of wave amplitude.
    h21 : numpy.ndarray
        The yaw-row coupling where it differs from ``h12`` (forward speed makes the coupling non-symmetric),
        None when symmetric.
    """

    omega: np.ndarray
    det0: np.ndarray
    num4: np.ndarray
    h11: np.ndarray
    h12: np.ndarray
    h22: np.ndarray
    F4: np.ndarray
    F6: np.ndarray
    h21: np.ndarray = None

    @classmethod
    def from_coefficients(cls, coef: Coefficients) -> RollYawResponse:
        """The pieces at the frequencies of zero-speed coefficients (symmetric coupling).

        Parameters
        ----------
        coef : Coefficients
            Coefficients at the wave frequencies, SI.

        Returns
        -------
        RollYawResponse
            Its h-matrix pieces.
        """
        w = np.asarray(coef.omega, dtype=float)
        w2 = w * w
        h11 = (coef.C44 - w2 * coef.m44) + 1j * (w * coef.B44)
        h12 = (-w2 * coef.m46) + 1j * (w * coef.B46)
        h22 = (-w2 * coef.m66) + 1j * (w * coef.B66)
        f4, f6 = np.broadcast_arrays(np.asarray(coef.F4, complex), np.asarray(coef.F6, complex))
        return cls(omega=w, det0=h11 * h22 - h12 * h12, num4=h22 * f4 - h12 * f6, h11=h11, h12=h12, h22=h22,
                   F4=f4, F6=f6)

    @classmethod
    def from_matrices(cls, omega: ArrayLike, h11: np.ndarray, h12: np.ndarray, h21: np.ndarray, h22: np.ndarray,
                      f4: ArrayLike, f6: ArrayLike) -> RollYawResponse:
        """The pieces of H Z = F for H = [[h11, h12], [h21, h22]] at motion frequencies ``omega``.

        Parameters
        ----------
        omega : array_like
            Frequency of the motion, rad/s.
        h11, h12, h21, h22 : numpy.ndarray
            The entries of H, complex, N m per rad.
        f4, f6 : array_like
            Exciting moments, complex, N m per m of wave amplitude.

        Returns
        -------
        RollYawResponse
            The pieces, ``h21`` kept.
        """
        f4, f6 = np.broadcast_arrays(np.asarray(f4, complex), np.asarray(f6, complex))
        return cls(omega=np.asarray(omega, dtype=float), det0=h11 * h22 - h12 * h21, num4=h22 * f4 - h12 * f6,
                   h11=h11, h12=h12, h22=h22, F4=f4, F6=f6, h21=h21)

    def roll(self, extra: ArrayLike = 0.0) -> np.ndarray:
        """Z4c with extra roll damping.

        Parameters
        ----------
        extra : array_like
            Extra linear roll damping dB44, kg m^2/s; shape (K, 1) gives K rows.

        Returns
        -------
        numpy.ndarray
            Z4c, complex, rad/m.
        """
        return self.num4 / (self.det0 + 1j * self.omega * np.asarray(extra, dtype=float) * self.h22)

    def min_denominator(self) -> np.ndarray:
        """The minimum over dB44 >= 0 of |det0 + i w dB44 h22| at each frequency (so |Z4c| <= |num4| / this).

        Returns
        -------
        numpy.ndarray
            (N m)^2 per rad^2.
        """
        c = 1j * self.omega * self.h22
        d = np.maximum(0.0, -np.real(np.conj(c) * self.det0) / np.abs(c) ** 2)
        return np.abs(self.det0 + d * c)

    def both(self, extra: ArrayLike = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """(Z4c, Z6c) with extra roll damping.

        Parameters
        ----------
        extra : array_like
            Extra linear roll damping dB44, kg m^2/s (broadcast against ``omega``).

        Returns
        -------
        Z4c, Z6c : numpy.ndarray
            Coupled roll and yaw RAOs, complex, rad/m.
        """
        d = 1j * self.omega * np.asarray(extra, dtype=float)
        inv = 1.0 / (self.det0 + d * self.h22)
        h21 = self.h12 if self.h21 is None else self.h21
        return self.num4 * inv, ((self.h11 + d) * self.F6 - h21 * self.F4) * inv


@dataclass(frozen=True)
class SpectralGrid:
    """A uniform frequency grid over the vessel's table and the trapezoidal weights on it.

    Attributes
    ----------
    omega : numpy.ndarray
        The grid, rad/s.
    weights : numpy.ndarray
        Trapezoidal weights, rad/s.
    """

    omega: np.ndarray
    weights: np.ndarray

    @classmethod
    def over(cls, vessel: Vessel, points: int = DEFAULT_POINTS) -> SpectralGrid:
        """The uniform grid over a vessel's table.

        Parameters
        ----------
        vessel : Vessel
            The vessel whose ``omega_range`` (rad/s) the grid spans.
        points : int
            Number of points (>= 3).

        Returns
        -------
        SpectralGrid
            The grid and its weights.

        Raises
        ------
        InputError
            For fewer than 3 points.
        """
        points = int(points)
        if points < 3:
            raise InputError(f'a spectral grid needs at least 3 points, got {points}')
        lo, hi = vessel.omega_range
        w = np.linspace(lo, hi, points)
        weights = np.full(points, (hi - lo) / (points - 1))
        weights[0] *= 0.5
        weights[-1] *= 0.5
        return cls(omega=w, weights=weights)

    @property
    def points(self) -> int:
        """Number of grid points."""
        return self.omega.size

    def coarser(self) -> SpectralGrid:
        """Every other point of this grid (needs an odd number of points) with its trapezoidal weights.

        Returns
        -------
        SpectralGrid
            The coarser grid.
        """
        w = self.omega[::2]
        step = w[1] - w[0]
        weights = np.full(w.size, step)
        weights[0] *= 0.5
        weights[-1] *= 0.5
        return SpectralGrid(omega=w, weights=weights)

    def finer(self) -> SpectralGrid:
        """The grid with a point between each pair (2n - 1 points).

        Returns
        -------
        SpectralGrid
            The finer grid.
        """
        lo, hi = float(self.omega[0]), float(self.omega[-1])
        n = 2 * self.points - 1
        w = np.linspace(lo, hi, n)
        weights = np.full(n, (hi - lo) / (n - 1))
        weights[0] *= 0.5
        weights[-1] *= 0.5
        return SpectralGrid(omega=w, weights=weights)

    def moment(self, spectrum: ArrayLike, n: int) -> np.ndarray:
        """Int w^n S dw over the grid for spectra of shape (..., points).

        Parameters
        ----------
        spectrum : array_like
            Spectral densities on the grid (unit u^2 s/rad, e.g. m^2 s/rad or rad^2 s/rad).
        n : int
            Order of the moment.

        Returns
        -------
        numpy.ndarray
            The moments, shape (...), u^2 (rad/s)^n.
        """
        return np.asarray(spectrum) @ (self.weights * self.omega ** n)


def wave_energy_split(sea: SpectralSea | TabulatedSpectrum, grid: SpectralGrid) -> tuple[float, float, float, float]:
    """How much of a sea's wave energy the grid covers, and how much lies below and above it.

    The whole-spectrum m0 is exact (Hs^2/16 for JONSWAP with exact normalization, the integral of the
    interpolant for a tabulated spectrum); the part below and above the table is whole minus inside, split by
    integrating the spectrum below and above on its own (fine) grid.

    Parameters
    ----------
    sea : SpectralSea or TabulatedSpectrum
        The spectral sea.
    grid : SpectralGrid
        The grid over the table.

    Returns
    -------
    inside, total : float
        m0 inside the grid's range and of the whole spectrum, m^2.
    below, above : float
        Fractions of the whole m0 below and above the grid (0 for a calm sea).
    """
    s = sea.spectrum(grid.omega)
    inside = float(grid.moment(s, 0))
    total = float(sea.m0)
    lo, hi = float(grid.omega[0]), float(grid.omega[-1])
    if hasattr(sea, 'density'):            # tabulated: exact integrals of the interpolant outside
        below = tabulated_integral(sea, 0.0, lo)
        above = tabulated_integral(sea, hi, math.inf)
    else:
        wl = np.linspace(1e-6, lo, 4001)
        below = float(np.trapezoid(sea.spectrum(wl), wl))
        above = max(total - inside - below, 0.0)
    if total <= 0:
        return inside, total, 0.0, 0.0
    return inside, total, below / total, above / total


def tabulated_integral(sea: TabulatedSpectrum, a: float, b: float) -> float:
    """The exact integral of a :class:`~rollyaw_ros.core.seastate.TabulatedSpectrum`'s interpolant over [a, b].

    Parameters
    ----------
    sea : TabulatedSpectrum
        The tabulated spectrum (zero outside its points).
    a, b : float
        Limits, rad/s.

    Returns
    -------
    float
        The integral, m^2.
    """
    w, s = sea.omega, sea.density
    pts = np.concatenate([[max(a, w[0])], w[(w > a) & (w < b)], [min(b, w[-1])]])
    if pts[-1] <= pts[0]:
        return 0.0
    return float(np.trapezoid(np.interp(pts, w, s), pts))
