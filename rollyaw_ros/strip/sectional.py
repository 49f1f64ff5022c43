"""The result of a 2-D section computation, common to the Frank and the Lewis (Ursell-Tasai) solvers.

Per unit length of the section, SI, at the wave frequencies ``omega`` (rad/s), deep water, the incident
wave travelling towards +y (from starboard to port) with unit amplitude and elevation e^{i(omega t - K y)}:

- ``a22, b22``: sway added mass (kg/m) and damping (kg/(m s));
- ``a44, b44``: roll added moment of inertia (kg m) and damping (kg m/s), roll about the waterline
  centre (the origin of SPEC section 1);
- ``a24, b24``: sway force per unit roll motion, ``a42, b42``: roll moment per unit sway motion (kg, kg/s);
  symmetric by reciprocity, both kept so that the symmetry can be checked;
- ``fk2, dif2``: Froude-Krylov and diffraction sway force (N/m per m of wave amplitude, complex);
- ``fk4, dif4``: the same for the roll moment (N m/m per m of wave amplitude).

The paper's f_j, h_j (Eq. 11, ``F4A = alpha rho int (f4 + h4) dxi``) are ``fk_j / rho`` and ``dif_j / rho``.

Oblique seas (the ship underway, docs/underway.md): with ``headings`` (relative headings beta, rad) the section
also sees the incident wave e^{i(omega t - K (x cos beta + y sin beta))} at its own station x = 0: the 2-D
problem of the slender-body theory (Salvesen, Tuck & Faltinsen 1970) with the transverse wave number K sin beta
in the body condition and the vertical decay e^{Kz}. ``fk2_h, dif2_h, fk4_h, dif4_h`` (and the Haskind check
``haskind2_h, haskind4_h``) are its loads, shape (omega, headings); the station's longitudinal phase
e^{-i K x cos beta} is applied by the strip integration.
Complex amplitudes follow the vessel file's convention: x(t) = Re(X e^{i omega t}), phases relative to the
incident elevation at y = 0.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True)
class SectionCoefficients:
    """2-D sway/roll coefficients of one section per metre of length at ``omega`` (SI).

    Attributes
    ----------
    omega : numpy.ndarray
        Frequencies, rad/s.
    a22, b22 : numpy.ndarray
        Sway added mass (kg/m) and damping (kg/(m s)).
    a24, b24, a42, b42 : numpy.ndarray
        Sway-roll coupling added mass (kg) and damping (kg/s).
    a44, b44 : numpy.ndarray
        Roll added inertia (kg m) and damping (kg m/s).
    fk2, dif2 : numpy.ndarray
        Froude-Krylov and diffraction sway force of the beam-sea wave, complex, N/m per m of wave amplitude.
    fk4, dif4 : numpy.ndarray
        The same for the roll moment, N m/m per m of wave amplitude.
    method : str
        What computed them.
    haskind2, haskind4 : numpy.ndarray or None
        The exciting loads from the radiation potential (Haskind), for checking.
    info : dict
        Solver facts.
    headings : numpy.ndarray or None
        Relative headings of the oblique-wave loads below, rad.
    fk2_h, dif2_h, fk4_h, dif4_h, haskind2_h, haskind4_h : numpy.ndarray or None
        (omega, headings) complex, as fk2 ... for the oblique wave at the station.
    """

    omega: np.ndarray
    a22: np.ndarray
    b22: np.ndarray
    a24: np.ndarray
    b24: np.ndarray
    a42: np.ndarray
    b42: np.ndarray
    a44: np.ndarray
    b44: np.ndarray
    fk2: np.ndarray
    dif2: np.ndarray
    fk4: np.ndarray
    dif4: np.ndarray
    method: str = ''
    haskind2: np.ndarray | None = None    # sway force from the radiation potential (Haskind), for checking
    haskind4: np.ndarray | None = None
    info: dict = field(default_factory=dict)
    headings: np.ndarray | None = None    # relative headings of the oblique-wave loads below, rad
    fk2_h: np.ndarray | None = None       # (omega, headings) complex, as fk2 ... for the oblique wave at the station
    dif2_h: np.ndarray | None = None
    fk4_h: np.ndarray | None = None
    dif4_h: np.ndarray | None = None
    haskind2_h: np.ndarray | None = None
    haskind4_h: np.ndarray | None = None

    @property
    def f2_h(self) -> np.ndarray:
        """Exciting sway force of the oblique waves at the station (N/m/m), (omega, headings)."""
        return self.fk2_h + self.dif2_h

    @property
    def f4_h(self) -> np.ndarray:
        """Exciting roll moment of the oblique waves at the station (N m/m/m), (omega, headings)."""
        return self.fk4_h + self.dif4_h

    @property
    def f2(self) -> np.ndarray:
        """Total exciting sway force per m of wave amplitude (N/m/m)."""
        return self.fk2 + self.dif2

    @property
    def f4(self) -> np.ndarray:
        """Total exciting roll moment per m of wave amplitude (N m/m/m)."""
        return self.fk4 + self.dif4

    @classmethod
    def zero(cls, omega: ArrayLike, method: str = 'empty section', headings: ArrayLike | None = None
             ) -> SectionCoefficients:
        """All-zero coefficients (a section with no wetted area).

        Parameters
        ----------
        omega : array_like
            Frequencies, rad/s.
        method : str
            What to call them.
        headings : array_like or None
            Relative headings of the (zero) oblique-wave loads, rad.

        Returns
        -------
        SectionCoefficients
            Zeros of the shape of ``omega``.
        """
        z = np.zeros(np.shape(omega))
        c = z.astype(complex)
        out = cls(np.asarray(omega, float), z, z, z, z, z, z, z, z, c, c, c, c, method, c, c)
        if headings is None:
            return out
        h = np.zeros(np.shape(omega) + (np.size(headings),), complex)
        return replace(out, headings=np.asarray(headings, float), fk2_h=h, dif2_h=h, fk4_h=h, dif4_h=h,
                       haskind2_h=h, haskind4_h=h)

    def columns(self) -> dict[str, np.ndarray]:
        """Named SI columns (for CSV output)."""
        return {'omega_rad_per_s': self.omega, 'a22_kg_per_m': self.a22, 'b22_kg_per_m_s': self.b22,
                'a24_kg': self.a24, 'b24_kg_per_s': self.b24, 'a42_kg': self.a42, 'b42_kg_per_s': self.b42,
                'a44_kg_m': self.a44, 'b44_kg_m_per_s': self.b44,
                'F2_abs_N_per_m2': np.abs(self.f2), 'F2_arg_deg': np.degrees(np.angle(self.f2)),
                'F4_abs_N_m_per_m2': np.abs(self.f4), 'F4_arg_deg': np.degrees(np.angle(self.f4))}


def oblique_incident(omega: np.ndarray, g: float, headings: ArrayLike, y: np.ndarray, z: np.ndarray, ny: np.ndarray,
                     nz: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The antisymmetric part of the oblique incident potential at body points, per unit wave amplitude.

    phi0 = (g / omega) e^{Kz} sin(K sin(beta) y) (the part of (i g / omega) e^{Kz} e^{-i K y sin beta} odd in y;
    sway and roll see only it), K = omega^2 / g. At beta = pi/2 it is the beam-sea wave of the solvers.
    ``sin(beta)`` within 1e-12 of 0 is exactly 0.

    Parameters
    ----------
    omega : numpy.ndarray
        Frequencies, rad/s.
    g : float
        Gravity, m/s^2.
    headings : array_like
        Relative headings beta, rad.
    y, z : numpy.ndarray
        Body points, m.
    ny, nz : numpy.ndarray
        Unit normals at the points.

    Returns
    -------
    tuple of numpy.ndarray
        (phi0 m^2/s per m, dphi0/dn m/s per m), each (omega, points, headings).
    """
    from ..core.encounter import clean_cos_sin
    _, s = clean_cos_sin(np.atleast_1d(np.asarray(headings, float)))
    k = np.asarray(omega, float) ** 2 / g
    ky = k[:, None, None] * s[None, None, :]
    amp = (g / np.asarray(omega, float))[:, None, None]
    e = np.exp(k[:, None, None] * np.asarray(z, float)[None, :, None])
    yy = np.asarray(y, float)[None, :, None]
    phi0 = amp * e * np.sin(ky * yy)
    dy = amp * ky * e * np.cos(ky * yy)
    dz = k[:, None, None] * phi0
    return phi0, dy * np.asarray(ny)[None, :, None] + dz * np.asarray(nz)[None, :, None]
