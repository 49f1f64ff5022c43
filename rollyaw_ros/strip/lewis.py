"""Lewis-form sections and their sway/roll coefficients by the multipole method (Ursell 1949, Tasai 1959).

A Lewis form is the image of the unit circle under w(zeta) = M (zeta + a1/zeta + a3/zeta^3), w = y + i d
(y to port, d = -z the depth). On zeta = e^{i theta}, theta = 0 is the port waterline, pi/2 the keel:

    y = M [(1 + a1) cos theta + a3 cos 3 theta],    -z = M [(1 - a1) sin theta - a3 sin 3 theta]

so B/2 = M (1 + a1 + a3), T = M (1 - a1 + a3), and the area coefficient is
sigma = A/(B T) = pi (1 - a1^2 - 3 a3^2) / (4 (1 + a3)^2 - 4 a1^2)  (Journee & Massie, Offshore
Hydromechanics, sec. 3.2). The map itself, :func:`~rollyaw_ros.core.lewis_form.lewis_parameters` that inverts
it for (B, T, sigma) and its checks are :mod:`rollyaw_ros.core.lewis_form`.

The antisymmetric (sway, roll) potential is expanded as

    phi = c0 phi_D + sum_{m=1}^{M} c_m psi_m

- ``phi_D``: the horizontal wave dipole at the waterline centre, in the physical plane,
  y/r^2 + K Im F(K(z + i y)) - i pi K e^{Kz} sin(Ky) (F of :mod:`.green`), which satisfies the free-surface
  and radiation conditions exactly and radiates pi K sgn(y) e^{Kz} e^{-iK|y|};
- ``psi_m = Re Psi_m(zeta)``, wave-free multipoles of the zeta-plane that satisfy the free-surface
  condition through the map, (1/rho) d(psi)/d(theta) + K w'(rho) psi = 0 at theta = 0:
  Psi_m = zeta^-(2m+1) - i (KM/2m) zeta^-2m + i (KM a1/(2m+2)) zeta^-(2m+2) + i (3 KM a3/(2m+4)) zeta^-(2m+4).

The body condition dphi/dn = V_n is met in the least-squares sense at Gauss-Legendre points of the half
contour, whose weights also integrate the pressure. No panels and no integral equation: independent of
:mod:`.frank` in everything but the function F, and free of irregular frequencies.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError
from ..core.lewis_form import check_lewis, lewis_parameters
from .green import pv_function
from .sectional import SectionCoefficients, oblique_incident


def dipole(y: np.ndarray, z: np.ndarray, k: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """phi_D and its gradient (d/dy, d/dz) at points (y, z) for wavenumbers k.

    Parameters
    ----------
    y, z : numpy.ndarray
        Points, m (z up, 0 at the waterline).
    k : numpy.ndarray
        Wavenumbers omega^2 / g, 1/m.

    Returns
    -------
    tuple of numpy.ndarray
        phi_D, d phi_D/dy, d phi_D/dz, each (F, P).
    """
    k = np.asarray(k, float)[:, None]
    y, z = np.asarray(y, float)[None, :], np.asarray(z, float)[None, :]
    r2 = y * y + z * z
    x = k * (z + 1j * y)
    f = pv_function(x)
    fp = f - 1.0 / x
    e = np.exp(k * z)
    phi = y / r2 + k * f.imag - 1j * np.pi * k * e * np.sin(k * y)
    gy = (z * z - y * y) / r2 ** 2 + k * (1j * k * fp).imag - 1j * np.pi * k * k * e * np.cos(k * y)
    gz = -2 * y * z / r2 ** 2 + k * (k * fp).imag - 1j * np.pi * k * k * e * np.sin(k * y)
    return phi, gy, gz


class LewisSection:
    """Multipole solver for one Lewis form; :meth:`solve` does all frequencies at once.

    Parameters
    ----------
    a1, a3 : float
        Lewis coefficients, dimensionless.
    m : float
        Lewis scale, m.
    n_terms : int
        Multipoles.
    n_points : int or None
        Gauss points on the quarter contour (None: 3 (n_terms + 1)).
    """

    def __init__(self, a1: float, a3: float, m: float, n_terms: int = 24, n_points: int | None = None) -> None:
        check_lewis(a1, a3)
        self.a1, self.a3, self.m = float(a1), float(a3), float(m)
        self.n_terms = int(n_terms)
        npts = int(n_points or 3 * (self.n_terms + 1))
        x, wts = np.polynomial.legendre.leggauss(npts)
        th = 0.25 * np.pi * (x + 1.0)                      # (0, pi/2)
        self.weights = 0.25 * np.pi * wts
        zeta = np.exp(1j * th)
        self.zeta = zeta
        w = m * (zeta + a1 / zeta + a3 / zeta ** 3)
        dw = m * (1.0 - a1 / zeta ** 2 - 3.0 * a3 / zeta ** 4)
        self.y, self.z = w.real, -w.imag
        self.jac = np.abs(dw)                               # dl / dtheta
        nw = dw * zeta / np.abs(dw * zeta)                  # into the fluid, in the w = y + i d plane
        self.ny, self.nz = nw.real, -nw.imag
        self.n2 = self.ny
        self.n4 = self.y * self.nz - self.z * self.ny

    def _multipoles(self, k):
        """psi_m and d(psi_m)/dn on the contour: (F, P, M)."""
        zeta = self.zeta[None, :, None]
        mm = np.arange(1, self.n_terms + 1)[None, None, :]
        km = (np.asarray(k, float) * self.m)[:, None, None]
        terms = [(1.0 + 0j, 2 * mm + 1), (-1j * km / (2 * mm), 2 * mm),
                 (1j * km * self.a1 / (2 * mm + 2), 2 * mm + 2), (3j * km * self.a3 / (2 * mm + 4), 2 * mm + 4)]
        psi = 0.0
        dpsi = 0.0
        for coef, n in terms:
            p = zeta ** (-n)
            psi = psi + (coef * p).real
            dpsi = dpsi + (-n * coef * p).real          # zeta Psi'(zeta) on |zeta| = 1
        return psi, dpsi / self.jac[None, :, None]

    def solve(self, omega: ArrayLike, rho: float = 1025.0, g: float = 9.81, headings: ArrayLike | None = None
              ) -> SectionCoefficients:
        """Sectional coefficients at ``omega``, with ``headings`` also the oblique-wave loads.

        The oblique-wave loads (:mod:`.sectional`) are fitted separately so the beam-sea numbers are those of a
        run without headings.

        Parameters
        ----------
        omega : array_like
            Frequencies, rad/s.
        rho : float
            Water density, kg/m^3.
        g : float
            Gravity, m/s^2.
        headings : array_like or None
            Relative headings, rad.

        Returns
        -------
        SectionCoefficients
            Per metre of section, SI.

        Raises
        ------
        InputError
            When a frequency is not finite and > 0 rad/s.
        """
        omega = np.atleast_1d(np.asarray(omega, float))
        if np.any(omega <= 0) or not np.all(np.isfinite(omega)):
            raise InputError('section solver: frequencies must be finite and > 0 rad/s')
        k = omega ** 2 / g
        pd, gy, gz = dipole(self.y, self.z, k)
        dpd = gy * self.ny + gz * self.nz
        psi, dpsi = self._multipoles(k)
        basis = np.concatenate([pd[:, :, None], psi.astype(complex)], axis=2)       # (F, P, M+1)
        dbasis = np.concatenate([dpd[:, :, None], dpsi.astype(complex)], axis=2)
        wl = self.weights * self.jac                                                 # dl quadrature
        sw = np.sqrt(wl)[None, :, None]
        amp = (g / omega)[:, None]
        e = np.exp(k[:, None] * self.z[None, :])
        phi0 = amp * e * np.sin(k[:, None] * self.y[None, :])
        dphi0 = amp * k[:, None] * e * (np.cos(k[:, None] * self.y) * self.ny + np.sin(k[:, None] * self.y) * self.nz)
        nf = len(omega)
        rhs = np.empty((nf, len(self.y), 3), complex)
        rhs[:, :, 0] = self.n2
        rhs[:, :, 1] = self.n4
        rhs[:, :, 2] = -dphi0
        q_, r_ = np.linalg.qr(sw * dbasis)
        coef = np.linalg.solve(r_, np.conj(np.swapaxes(q_, 1, 2)) @ (sw * rhs))
        pot = basis @ coef                                                          # (F, P, 3)
        resid = dbasis @ coef - rhs
        nj = np.stack([self.n2, self.n4]) * 2.0 * wl
        q = np.einsum('jp,fpk->fjk', nj, pot[:, :, :2])
        added = -rho * q.real
        damp = rho * omega[:, None, None] * q.imag
        fk = 1j * omega[:, None] * rho * np.einsum('jp,fp->fj', nj, phi0)
        dif = 1j * omega[:, None] * rho * np.einsum('jp,fp->fj', nj, pot[:, :, 2])
        hask = fk - 1j * omega[:, None] * rho * np.einsum('p,fp,fpj->fj', 2.0 * wl, dphi0, pot[:, :, :2])
        scale = np.sqrt(np.einsum('p,fpk->fk', wl, np.abs(rhs) ** 2))
        info = {'terms': self.n_terms, 'points': len(self.y),
                'rms_residual': np.sqrt(np.einsum('p,fpk->fk', wl, np.abs(resid) ** 2)) / np.maximum(scale, 1e-300)}
        oblique = {}
        if headings is not None:
            h = np.atleast_1d(np.asarray(headings, float))
            p0, dp0 = oblique_incident(omega, g, h, self.y, self.z, self.ny, self.nz)       # (F, P, H)
            coef_h = np.linalg.solve(r_, np.conj(np.swapaxes(q_, 1, 2)) @ (sw * -dp0))
            pot_h = basis @ coef_h
            fk_h = 1j * omega[:, None, None] * rho * np.einsum('jp,fph->fjh', nj, p0)
            dif_h = 1j * omega[:, None, None] * rho * np.einsum('jp,fph->fjh', nj, pot_h)
            hask_h = fk_h - 1j * omega[:, None, None] * rho * np.einsum('p,fph,fpj->fjh', 2.0 * wl, dp0, pot[:, :, :2])
            oblique = dict(headings=h, fk2_h=fk_h[:, 0], dif2_h=dif_h[:, 0], fk4_h=fk_h[:, 1], dif4_h=dif_h[:, 1],
                           haskind2_h=hask_h[:, 0], haskind4_h=hask_h[:, 1])
        return SectionCoefficients(
            omega=omega, a22=added[:, 0, 0], b22=damp[:, 0, 0], a24=added[:, 0, 1], b24=damp[:, 0, 1],
            a42=added[:, 1, 0], b42=damp[:, 1, 0], a44=added[:, 1, 1], b44=damp[:, 1, 1],
            fk2=fk[:, 0], dif2=dif[:, 0], fk4=fk[:, 1], dif4=dif[:, 1], method='lewis',
            haskind2=hask[:, 0], haskind4=hask[:, 1], info=info, **oblique)


def lewis_coefficients(beam: float, draught: float, sigma: float, omega: ArrayLike, rho: float = 1025.0,
                       g: float = 9.81, n_terms: int = 24, headings: ArrayLike | None = None
                       ) -> SectionCoefficients:
    """Sectional coefficients of the Lewis form (B, T, sigma) by the multipole method.

    Parameters
    ----------
    beam, draught : float
        Section beam and draught, m.
    sigma : float
        Section area coefficient, dimensionless.
    omega : array_like
        Frequencies, rad/s.
    rho : float
        Water density, kg/m^3.
    g : float
        Gravity, m/s^2.
    n_terms : int
        Multipoles.
    headings : array_like or None
        Relative headings of oblique-wave loads, rad.

    Returns
    -------
    SectionCoefficients
        Per metre of section, SI.
    """
    a1, a3, m = lewis_parameters(beam, draught, sigma)
    return LewisSection(a1, a3, m, n_terms).solve(omega, rho, g, headings)
