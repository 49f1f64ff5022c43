"""Frank's (1967) close-fit pulsating-source method for sway, roll and the sway/roll exciting loads.

A symmetric section is given by its port half contour, from the keel (y = 0) to the waterline (z = 0).
It is cut into straight panels carrying constant source strengths sigma_j; the starboard half carries
-sigma_j (sway and roll are antisymmetric, SPEC section 1), so only the port half is unknown. The
potential at a point is sum_j sigma_j int_panel G ds with the free-surface Green function of
:mod:`.green`; the panel integrals of G and of grad G are exact closed forms (the logarithms by the
classical formulas, the wave part through the antiderivative H). Collocation at the panel midpoints
gives, on the body, pi sigma_i + sum_j sigma_j dG_ij/dn = V_n.

Irregular frequencies (the eigenfrequencies of the interior Dirichlet problem, where the source
formulation has no unique solution: for an antisymmetric mode of a rectangle B x T at
K = k coth(kT), k = 2 pi m / B, e.g. 1.76 rad/s for B = 20 m, T = 10 m; the symmetric, heave-type ones,
1.30 rad/s there, do not enter sway and roll) are removed by a lid (after Ohmatsu 1975 and Kleinman
1982): sources also on the interior waterplane, and there the extra condition that the interior flow has
no vertical velocity, d(phi_i)/dz = K phi - 2 pi sigma_lid = 0. The interior problem then has a Dirichlet
(body) and a Neumann (lid) part and no eigenvalues, so the sources are unique at every frequency, while
the exterior field, which never depends on how the interior is closed, is unchanged. (A Dirichlet lid,
phi_i = 0, is also unique but forces a singular source density at the waterline corner, where phi_i
jumps; the Neumann lid meets the body at a right angle without one.) ``lid=False`` gives the classic
method, whose smallest singular value is reported so that an irregular frequency can be seen.

Everything is vectorised over the frequencies of one section: the wave terms for all frequencies come
from one matrix product (see :class:`.green.WaveTerms`) and the linear systems are solved as a batch.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError
from ..core.hull import contour_corners, graded_points
from .green import WaveTerms
from .sectional import SectionCoefficients, oblique_incident


@dataclass(frozen=True)
class Panels:
    """A panelled half section: vertices keel -> waterline (port side) and the lid vertices.

    Attributes
    ----------
    y, z : numpy.ndarray
        Body vertices (n + 1), m.
    lid_y : numpy.ndarray
        Lid vertices on z = 0 from the centre to the waterline (n_lid + 1), m.
    """

    y: np.ndarray         # body vertices, m (n + 1)
    z: np.ndarray
    lid_y: np.ndarray     # lid vertices on z = 0 from the centre to the waterline, m (n_lid + 1)

    @property
    def n(self) -> int:
        """The number of body panels."""
        return len(self.y) - 1

    @property
    def n_lid(self) -> int:
        """The number of lid panels."""
        return len(self.lid_y) - 1

    @property
    def length(self) -> np.ndarray:
        """Panel lengths, m."""
        return np.hypot(np.diff(self.y), np.diff(self.z))

    @property
    def mid(self) -> tuple[np.ndarray, np.ndarray]:
        """(y, z) of the panel midpoints, m."""
        return 0.5 * (self.y[1:] + self.y[:-1]), 0.5 * (self.z[1:] + self.z[:-1])

    @property
    def tangent(self) -> tuple[np.ndarray, np.ndarray]:
        """Unit tangents (y, z) of the panels, keel-to-waterline."""
        ln = self.length
        return np.diff(self.y) / ln, np.diff(self.z) / ln

    @property
    def normal(self) -> tuple[np.ndarray, np.ndarray]:
        """Unit normal out of the body into the fluid (keel-to-waterline order on the port side)."""
        ty, tz = self.tangent
        return tz, -ty

    def generalized_normals(self) -> tuple[np.ndarray, np.ndarray]:
        """(n2, n4) at the panel midpoints: n_y and y n_z - z n_y (roll about the waterline centre; n4 in m)."""
        ny, nz = self.normal
        my, mz = self.mid
        return ny, my * nz - mz * ny


def panelize(y: ArrayLike, z: ArrayLike, n_panels: int = 32, corner_deg: float = 15.0,
             lid_panels: int | None = None) -> Panels:
    """Panels for the half contour (y, z) (keel to waterline, as validated by :mod:`rollyaw_ros.core.hull`).

    Vertices where the contour turns by more than ``corner_deg`` are kept; between them (a "stretch")
    the polyline is resampled in arc length, each stretch getting a share of ``n_panels`` proportional to
    its length (at least one), with panels clustered towards the ends where the flow is singular: the
    waterline, corners, and the keel if the section meets the centreline at an angle (a V keel). The lid
    gets panels of about four times the mean body panel length (at least 3): it only has to close the
    interior, and a finer lid makes the waterline corner slightly less accurate.

    Parameters
    ----------
    y, z : array_like
        The half contour, m.
    n_panels : int
        Body panels, >= 2.
    corner_deg : float
        Turn that keeps a vertex, deg.
    lid_panels : int or None
        Lid panels (None: from the mean body panel length).

    Returns
    -------
    Panels
        The panelled half section.

    Raises
    ------
    InputError
        When ``n_panels`` < 2.
    """
    y, z = np.asarray(y, float), np.asarray(z, float)
    if n_panels < 2:
        raise InputError(f'panels per half section must be >= 2, got {n_panels}')
    seg = np.hypot(np.diff(y), np.diff(z))
    s = np.concatenate(([0.0], np.cumsum(seg)))
    keep = np.concatenate(([0], contour_corners(y, z, corner_deg), [len(y) - 1]))
    total = s[-1]
    stretches = np.diff(s[keep])
    counts = np.maximum(1, np.round(n_panels * stretches / total).astype(int))
    v_keel = abs(z[1] - z[0]) > np.tan(np.radians(corner_deg)) * abs(y[1] - y[0])
    pts_s = []
    for i, n in enumerate(counts):
        t = graded_points(n, fine_start=(i > 0 or v_keel), fine_end=True)
        pts_s.append(s[keep[i]] + t[:-1] * stretches[i])
    snew = np.concatenate(pts_s + [[total]])
    # interpolate in arc length; the kept corners are hit exactly
    ny = np.interp(snew, s, y)
    nz = np.interp(snew, s, z)
    ny[0], nz[-1] = 0.0, 0.0
    if lid_panels is None:       # the lid only closes the interior: a quarter of the body's panel density
        lid_panels = max(3, int(round(0.25 * ny[-1] / (total / counts.sum()))))
    return Panels(ny, nz, np.linspace(0.0, ny[-1], lid_panels + 1))


# --------------------------------------------------------------------------------------- Rankine part

def _log_panel(py, pz, ay, az, by, bz, self_diag=False):
    """int_panel ln|p - q| ds and its gradient w.r.t. p, for points p (shape P, 1) and panels A->B (1, N).

    ``self_diag``: point i is the midpoint of panel i (P == N); there the principal value is taken
    (angle 0; the caller adds the jump pi sigma).
    """
    dy, dz = by - ay, bz - az
    ln = np.hypot(dy, dz)
    ty, tz = dy / ln, dz / ln
    vy, vz = tz, -ty                       # a normal; the formulas do not depend on its orientation
    ry, rz = py - ay, pz - az
    u = ry * ty + rz * tz
    v = ry * vy + rz * vz
    a1, a2 = -u, ln - u
    on_panel = np.zeros(np.broadcast(u, v).shape, bool)
    if self_diag:
        idx = np.arange(on_panel.shape[0])
        on_panel[idx, idx] = True
    v_safe = np.where(on_panel, 0.0, v)

    def prim(a):
        r2 = a * a + v_safe * v_safe
        alog = np.where(r2 > 0, 0.5 * a * np.log(np.where(r2 > 0, r2, 1.0)), 0.0)
        atn = np.where(v_safe != 0, v_safe * np.arctan(a / np.where(v_safe != 0, v_safe, 1.0)), 0.0)
        return alog - a + atn

    integral = prim(a2) - prim(a1)
    ra2 = ry * ry + rz * rz
    rb2 = (py - by) ** 2 + (pz - bz) ** 2
    d_u = 0.5 * (np.log(ra2) - np.log(rb2))
    # subtended angle, signed with v
    ay_, az_ = ay - py, az - pz
    by_, bz_ = by - py, bz - pz
    cross = ay_ * bz_ - az_ * by_
    # the (t, v) frame is left-handed (v = t rotated by -90 deg), so the angle signed with v is -cross
    theta = np.arctan2(-cross, ay_ * by_ + az_ * bz_)
    # a point on the panel itself: principal value 0 (the jump pi sigma is added by the caller)
    theta = np.where(on_panel, 0.0, theta)
    gy = ty * d_u + vy * theta
    gz = tz * d_u + vz * theta
    return integral, gy, gz


def rankine_influence(panels: Panels, py: np.ndarray, pz: np.ndarray, self_points: bool = False
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Potential and gradient at points of the Rankine part ln r - ln r1 of all body panels, mirror included.

    Parameters
    ----------
    panels : Panels
        The body panels.
    py, pz : numpy.ndarray
        Field points, m.
    self_points : bool
        The points are the panel midpoints (principal value on the diagonal; the jump pi is not included).

    Returns
    -------
    tuple of numpy.ndarray
        Potential (m), d/dy and d/dz (dimensionless), each (P, N).
    """
    py, pz = np.asarray(py)[:, None], np.asarray(pz)[:, None]
    ay, az, by, bz = panels.y[None, :-1], panels.z[None, :-1], panels.y[None, 1:], panels.z[None, 1:]
    phi = 0.0
    gy = 0.0
    gz = 0.0
    for sy, sz, sign in ((1, 1, 1.0), (1, -1, -1.0), (-1, 1, -1.0), (-1, -1, 1.0)):
        i, ggy, ggz = _log_panel(py, pz, sy * ay, sz * az, sy * by, sz * bz,
                                 self_diag=self_points and sign > 0 and sy > 0)
        phi = phi + sign * i
        gy = gy + sign * ggy
        gz = gz + sign * ggz
    return phi, gy, gz


# --------------------------------------------------------------------------------------- the solver

class FrankSection:
    """Frequency-independent set-up of one panelled section; :meth:`solve` does the frequencies.

    Parameters
    ----------
    panels : Panels
        The panelled half section.
    lid : bool
        Collocation points on the interior free surface (irregular frequencies).
    """

    def __init__(self, panels: Panels, lid: bool = True) -> None:
        self.p = panels
        self.lid = lid and panels.n_lid > 0
        nb = panels.n
        my, mz = panels.mid
        ly = 0.5 * (panels.lid_y[1:] + panels.lid_y[:-1]) if self.lid else np.zeros(0)
        self.cy = np.concatenate([my, ly])
        self.cz = np.concatenate([mz, np.zeros_like(ly)])
        vy = np.concatenate([panels.y, panels.lid_y if self.lid else np.zeros(0)])
        vz = np.concatenate([panels.z, np.zeros(len(panels.lid_y)) if self.lid else np.zeros(0)])
        ia = np.arange(nb)
        if self.lid:
            ia = np.concatenate([ia, nb + 1 + np.arange(panels.n_lid)])
        self.ia, self.ib = ia, ia + 1
        dy, dz = vy[self.ib] - vy[self.ia], vz[self.ib] - vz[self.ia]
        ln = np.hypot(dy, dz)
        ty, tz = dy / ln, dz / ln
        self.tau = np.stack([tz - 1j * ty, tz + 1j * ty])          # dX/ds / K, direct and mirrored source
        cy, cz = self.cy[:, None], self.cz[:, None]
        d_dir = (cz + vz[None, :]) + 1j * (cy - vy[None, :])
        d_mir = (cz + vz[None, :]) + 1j * (cy + vy[None, :])
        self.wave = WaveTerms(np.stack([d_dir, d_mir]))
        # Rankine part at the body collocation points from the body panels (zero for lid rows/columns)
        phi, gy, gz = rankine_influence(panels, my, mz, self_points=True)
        self.r_phi, self.r_gy, self.r_gz = phi, gy, gz
        self.nb, self.nc = nb, len(self.cy)
        self.ny, self.nz = panels.normal
        self.n2, self.n4 = panels.generalized_normals()
        self.ln = panels.length

    def influence(self, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Potential influence at all collocation points and normal-derivative influence at the body points.

        Parameters
        ----------
        k : numpy.ndarray
            Wavenumbers (F,), 1/m.

        Returns
        -------
        tuple of numpy.ndarray
            Phi (F, C, N) and dPhi/dn (F, Nb, N), per unit source strength.
        """
        f, h, ex = self.wave.evaluate(k)                          # (F, 2, C, V)
        keep = self.ia
        kk = np.asarray(k, float)[:, None, None, None]
        tau = self.tau[None, :, None, :]
        d_h = np.diff(h, axis=-1)[..., keep]
        d_ex = np.diff(ex, axis=-1)[..., keep]
        d_f = np.diff(f, axis=-1)[..., keep]
        d_ex /= tau
        d_f /= tau
        d_h /= tau
        # W = -2 Re F + 2 pi i Re e^X: potential, d/dz, d/dy (d/dy of a panel integral is i times d/dz)
        w_phi = -2.0 * d_h.real / kk + 2j * np.pi * d_ex.real / kk
        w_gz = -2.0 * d_f.real + 2j * np.pi * d_ex.real
        w_gy = 2.0 * d_f.imag - 2j * np.pi * d_ex.imag
        phi = w_phi[:, 0] - w_phi[:, 1]
        nb = self.nb
        gy = w_gy[:, 0, :nb] - w_gy[:, 1, :nb]
        gz = w_gz[:, 0, :nb] - w_gz[:, 1, :nb]
        phi[:, :nb, :nb] += self.r_phi
        gy[:, :, :nb] += self.r_gy
        gz[:, :, :nb] += self.r_gz
        dn = self.ny[None, :, None] * gy + self.nz[None, :, None] * gz
        idx = np.arange(nb)
        dn[:, idx, idx] += np.pi
        return phi, dn

    def solve(self, omega: ArrayLike, rho: float = 1025.0, g: float = 9.81, headings: ArrayLike | None = None
              ) -> SectionCoefficients:
        """Sectional coefficients at ``omega`` as :class:`SectionCoefficients`.

        With ``headings`` also the loads of the oblique incident waves (:mod:`.sectional`), from a second solve
        with the same matrix (the beam-sea numbers are those of a run without headings, bit for bit).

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
        phi, dn = self.influence(k)
        nb = self.nb
        if self.lid:
            # interior vertical velocity on the lid: d/dz from below = K phi - 2 pi sigma (own layer)
            lid_rows = k[:, None, None] * phi[:, nb:, :]
            il = np.arange(self.nc - nb)
            lid_rows[:, il, nb + il] -= 2.0 * np.pi
            a = np.concatenate([dn, lid_rows], axis=1)
        else:
            a = dn[:, :, :nb]
            phi = phi[:, :, :nb]
        my, mz = self.cy[:nb], self.cz[:nb]
        # antisymmetric part of the incident wave (g/omega) e^{Kz} sin(Ky), per unit amplitude
        amp = (g / omega)[:, None]
        e = np.exp(k[:, None] * mz[None, :])
        phi0 = amp * e * np.sin(k[:, None] * my[None, :])
        dphi0_dy = amp * k[:, None] * e * np.cos(k[:, None] * my[None, :])
        dphi0_dz = k[:, None] * phi0
        dphi0_dn = dphi0_dy * self.ny[None, :] + dphi0_dz * self.nz[None, :]
        nf = len(omega)
        rhs = np.zeros((nf, a.shape[1], 3), complex)
        rhs[:, :nb, 0] = self.n2
        rhs[:, :nb, 1] = self.n4
        rhs[:, :nb, 2] = -dphi0_dn
        sigma = np.linalg.solve(a, rhs)
        pot = np.einsum('fcn,fnr->fcr', phi[:, :nb, :], sigma)     # potentials at the body points
        w2 = 2.0 * self.ln                                         # both halves
        nj = np.stack([self.n2, self.n4])                          # (2, Nb)
        q = np.einsum('jc,fck->fjk', nj * w2, pot[:, :, :2])        # Q[j, k] = int phi_k n_j
        added = -rho * q.real
        damp = rho * omega[:, None, None] * q.imag
        fk = 1j * omega[:, None] * rho * np.einsum('jc,fc->fj', nj * w2, phi0)
        dif = 1j * omega[:, None] * rho * np.einsum('jc,fc->fj', nj * w2, pot[:, :, 2])
        hask = fk - 1j * omega[:, None] * rho * np.einsum('c,fc,fcj->fj', w2, dphi0_dn, pot[:, :, :2])
        info = {'panels': self.nb, 'lid_panels': self.p.n_lid if self.lid else 0}
        if not self.lid:
            info['min_singular_value'] = np.linalg.svd(a, compute_uv=False)[:, -1]
        oblique = {}
        if headings is not None:
            h = np.atleast_1d(np.asarray(headings, float))
            p0, dp0 = oblique_incident(omega, g, h, my, mz, self.ny, self.nz)       # (F, Nb, H)
            rhs_h = np.zeros((nf, a.shape[1], h.size), complex)
            rhs_h[:, :nb, :] = -dp0
            pot_h = np.einsum('fcn,fnr->fcr', phi[:, :nb, :], np.linalg.solve(a, rhs_h))
            fk_h = 1j * omega[:, None, None] * rho * np.einsum('jc,fch->fjh', nj * w2, p0)
            dif_h = 1j * omega[:, None, None] * rho * np.einsum('jc,fch->fjh', nj * w2, pot_h)
            hask_h = fk_h - 1j * omega[:, None, None] * rho * np.einsum('c,fch,fcj->fjh', w2, dp0, pot[:, :, :2])
            oblique = dict(headings=h, fk2_h=fk_h[:, 0], dif2_h=dif_h[:, 0], fk4_h=fk_h[:, 1], dif4_h=dif_h[:, 1],
                           haskind2_h=hask_h[:, 0], haskind4_h=hask_h[:, 1])
        return SectionCoefficients(
            omega=omega, a22=added[:, 0, 0], b22=damp[:, 0, 0], a24=added[:, 0, 1], b24=damp[:, 0, 1],
            a42=added[:, 1, 0], b42=damp[:, 1, 0], a44=added[:, 1, 1], b44=damp[:, 1, 1],
            fk2=fk[:, 0], dif2=dif[:, 0], fk4=fk[:, 1], dif4=dif[:, 1], method='frank' + ('+lid' if self.lid else ''),
            haskind2=hask[:, 0], haskind4=hask[:, 1], info=info, **oblique)

    def infinite_frequency(self, rho: float = 1025.0) -> np.ndarray:
        """Added masses for K -> infinity (phi = 0 on the free surface: G = ln r - ln r1), 2x2 (sway, roll).

        Parameters
        ----------
        rho : float
            Water density, kg/m^3.

        Returns
        -------
        numpy.ndarray
            2x2 [[a22 kg/m, a24 kg], [a42 kg, a44 kg m]].
        """
        nb = self.nb
        dn = self.ny[:, None] * self.r_gy + self.nz[:, None] * self.r_gz
        dn[np.arange(nb), np.arange(nb)] += np.pi
        sigma = np.linalg.solve(dn, np.stack([self.n2, self.n4], axis=1))
        pot = self.r_phi @ sigma
        nj = np.stack([self.n2, self.n4]) * 2.0 * self.ln
        return -rho * (nj @ pot)


def frank_coefficients(y: ArrayLike, z: ArrayLike, omega: ArrayLike, rho: float = 1025.0, g: float = 9.81,
                       n_panels: int = 32, lid: bool = True, headings: ArrayLike | None = None
                       ) -> SectionCoefficients:
    """Sectional coefficients of the half contour (y, z) (keel to waterline) by Frank's method.

    Parameters
    ----------
    y, z : array_like
        The half contour, m.
    omega : array_like
        Frequencies, rad/s.
    rho : float
        Water density, kg/m^3.
    g : float
        Gravity, m/s^2.
    n_panels : int
        Body panels.
    lid : bool
        Collocation points on the interior free surface.
    headings : array_like or None
        Relative headings, rad.

    Returns
    -------
    SectionCoefficients
        Per metre of section, SI.
    """
    return FrankSection(panelize(y, z, n_panels), lid=lid).solve(omega, rho, g, headings)
