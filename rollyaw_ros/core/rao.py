"""Response amplitude operators of roll and yaw (SPEC section 4, the paper's Eqs. 12-17).

All functions are vectorized over any array of wave frequencies and take a
:class:`~rollyaw_ros.core.vessel.Coefficients` (SI). RAOs are complex responses per metre of wave amplitude,
rad/m, phase relative to the wave with the convention ``x(t) = Re(Z e^{i w t})`` of Eq. (1).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .vessel import Coefficients, Vessel


@dataclass(frozen=True)
class RAO:
    """Uncoupled (Eq. 12) and coupled (Eq. 13) roll and yaw RAOs over ``omega``.

    Attributes
    ----------
    omega : numpy.ndarray
        Wave frequencies, rad/s.
    Z4, Z6 : numpy.ndarray
        Uncoupled roll and yaw RAOs, complex, rad/m.
    Z4c, Z6c : numpy.ndarray
        Coupled roll and yaw RAOs, complex, rad/m.
    """

    omega: np.ndarray
    Z4: np.ndarray
    Z6: np.ndarray
    Z4c: np.ndarray
    Z6c: np.ndarray

    def columns(self) -> dict[str, np.ndarray]:
        """Named columns with units (real and imaginary parts, magnitudes rad/m, phases deg), as the CLI writes."""
        out = {'omega_rad_per_s': self.omega}
        for name in ('Z4', 'Z6', 'Z4c', 'Z6c'):
            z = getattr(self, name)
            out[f'{name}_re_rad_per_m'] = z.real
            out[f'{name}_im_rad_per_m'] = z.imag
            out[f'{name}_abs_rad_per_m'] = np.abs(z)
            out[f'{name}_arg_deg'] = np.degrees(np.angle(z))
        return out


def system_matrix(coef: Coefficients) -> np.ndarray:
    """H(omega) = -w^2 (M + A) + i w B + C, Eq. (3).

    Parameters
    ----------
    coef : Coefficients
        Coefficients at the wave frequencies, SI.

    Returns
    -------
    numpy.ndarray
        Complex, shape omega.shape + (2, 2), N m per rad (mode order roll, yaw).
    """
    mass, damp, restoring = coef.matrices()
    w = np.asarray(coef.omega, dtype=float)[..., None, None]
    return -w ** 2 * mass + 1j * w * damp + restoring


def coupled_rao(coef: Coefficients) -> tuple[np.ndarray, np.ndarray]:
    """(Z4c, Z6c): the 2x2 complex system H Z = F (Eq. 13) solved explicitly, batched over any shape.

    With h11 = C44 - w^2 m44 + i w B44, h12 = -w^2 m46 + i w B46, h22 = -w^2 m66 + i w B66 and
    det = h11 h22 - h12^2 (Cramer's rule): Z4c = (h22 F4 - h12 F6) / det, Z6c = (h11 F6 - h12 F4) / det.
    :func:`coupled_rao_solve` is the general linear solve it is tested against.

    Parameters
    ----------
    coef : Coefficients
        Coefficients at the wave frequencies, SI. Every coefficient array broadcasts against ``omega`` (e.g.
        B44 of shape (K, N) for K damping values on N frequencies).

    Returns
    -------
    Z4c, Z6c : numpy.ndarray
        Coupled roll and yaw RAOs, complex, rad/m, of the broadcast shape.
    """
    w = np.asarray(coef.omega, dtype=float)
    w2 = w * w
    h11 = (coef.C44 - w2 * coef.m44) + 1j * (w * coef.B44)
    h12 = (-w2 * coef.m46) + 1j * (w * coef.B46)
    h22 = (-w2 * coef.m66) + 1j * (w * coef.B66)
    det = h11 * h22
    det -= h12 * h12
    inv_det = np.reciprocal(det, out=det) if isinstance(det, np.ndarray) else 1.0 / det
    z4 = h22 * coef.F4
    z4 -= h12 * coef.F6
    z4 *= inv_det
    z6 = h11 * coef.F6
    z6 -= h12 * coef.F4
    z6 *= inv_det
    return z4, z6


class ScaledRao:
    """:func:`coupled_rao` of fixed coefficients with C44 x f and B44 + zeta_a B_ref, for many (f, zeta_a).

    The parts that do not depend on (f, zeta_a) are computed once with the very operations :func:`coupled_rao`
    performs, so a call gives its numbers bit for bit (test_core_cost): the sea-state fits evaluate the model a few
    thousand times per estimate.

    Parameters
    ----------
    coef : Coefficients
        Coefficients at the frequencies, SI (their C44 and B44 are replaced).
    c44 : float
        The restoring coefficient f multiplies, N m/rad.
    b_ref : float
        The damping zeta_a multiplies, N m s/rad.
    """

    def __init__(self, coef: Coefficients, c44: float, b_ref: float) -> None:
        self.coef, self.c44, self.b_ref = coef, float(c44), float(b_ref)
        w = self.omega = np.asarray(coef.omega, dtype=float)
        w2 = w * w
        h12 = (-w2 * coef.m46) + 1j * (w * coef.B46)
        self.w2m44, self.h12h12 = w2 * coef.m44, h12 * h12
        self.h22 = (-w2 * coef.m66) + 1j * (w * coef.B66)
        z4 = self.h22 * coef.F4
        z4 -= h12 * coef.F6
        self.z4_numerator, self.h12f4, self.f6 = z4, h12 * coef.F4, coef.F6

    def h11(self, gm_factor: float, zeta_added: float) -> np.ndarray:
        """h11 = f C44 - w^2 m44 + i w (B44 + zeta_a B_ref) on the frequencies, N m/rad, complex.

        Parameters
        ----------
        gm_factor : float
            C44 x this, dimensionless.
        zeta_added : float
            B44 + this x B_ref, dimensionless.

        Returns
        -------
        numpy.ndarray
            h11, complex, N m/rad.
        """
        return (self.c44 * gm_factor - self.w2m44) + 1j * (self.omega * (self.coef.B44 + zeta_added * self.b_ref))

    def __call__(self, gm_factor: float, zeta_added: float) -> tuple[np.ndarray, np.ndarray]:
        """(Z4c, Z6c) rad/m, complex, with C44 x ``gm_factor`` and B44 + ``zeta_added`` B_ref.

        Parameters
        ----------
        gm_factor : float
            C44 x this, dimensionless.
        zeta_added : float
            B44 + this x B_ref, dimensionless.

        Returns
        -------
        tuple of numpy.ndarray
            (Z4c, Z6c), rad/m: :func:`coupled_rao` of those coefficients, bit for bit.
        """
        h11 = self.h11(gm_factor, zeta_added)
        det = h11 * self.h22
        det -= self.h12h12
        inv_det = np.reciprocal(det, out=det)
        z4 = self.z4_numerator * inv_det
        z6 = h11 * self.f6
        z6 -= self.h12f4
        z6 *= inv_det
        return z4, z6


def coupled_rao_solve(coef: Coefficients) -> tuple[np.ndarray, np.ndarray]:
    """(Z4c, Z6c) by one batched general linear solve of H Z = F (np.linalg.solve): the cross-check.

    Parameters
    ----------
    coef : Coefficients
        Coefficients at the wave frequencies, SI.

    Returns
    -------
    Z4c, Z6c : numpy.ndarray
        Coupled roll and yaw RAOs, complex, rad/m.
    """
    h = system_matrix(coef)
    rhs = np.stack(np.broadcast_arrays(coef.F4, coef.F6), axis=-1)[..., None]
    z = np.linalg.solve(h, rhs)[..., 0]
    return z[..., 0], z[..., 1]


def uncoupled_rao(coef: Coefficients) -> tuple[np.ndarray, np.ndarray]:
    """(Z4, Z6) of Eq. (12): each mode alone, F_k / (-w^2 m_kk + i w B_kk + C_kk).

    Parameters
    ----------
    coef : Coefficients
        Coefficients at the wave frequencies, SI.

    Returns
    -------
    Z4, Z6 : numpy.ndarray
        Uncoupled roll and yaw RAOs, complex, rad/m.
    """
    w = np.asarray(coef.omega, dtype=float)
    z4 = coef.F4 / (-w ** 2 * coef.m44 + 1j * w * coef.B44 + coef.C44)
    z6 = coef.F6 / (-w ** 2 * coef.m66 + 1j * w * coef.B66)
    return z4, z6


def determinant(coef: Coefficients) -> np.ndarray:
    """|S| of Eq. (15), written out term by term as the paper does.

    Parameters
    ----------
    coef : Coefficients
        Coefficients at the wave frequencies, SI.

    Returns
    -------
    numpy.ndarray
        The complex determinant over ``omega``, (N m)^2 per rad^2.
    """
    w = np.asarray(coef.omega, dtype=float)
    m44, m46, m66 = coef.m44, coef.m46, coef.m66
    b44, b46, b66, c44 = coef.B44, coef.B46, coef.B66, coef.C44
    return (w ** 4 * (m44 * m66 - m46 * m46)
            - 1j * w ** 3 * (b66 * m44 + b44 * m66 - b46 * m46 - b46 * m46)
            - w ** 2 * (c44 * m66 + b44 * b66 - b46 * b46)
            + 1j * w * b66 * c44)


def closed_form_rao(coef: Coefficients, d4: float = 1.0, d6: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """(Z4c, Z6c) from the paper's closed form, Eqs. (15)-(17), with wave amplitudes D4, D6 (cross-check).

    Parameters
    ----------
    coef : Coefficients
        Coefficients at the wave frequencies, SI.
    d4, d6 : float
        Wave amplitudes of the roll and yaw moments, m (only their ratio enters).

    Returns
    -------
    Z4c, Z6c : numpy.ndarray
        Coupled roll and yaw RAOs, complex, rad/m.
    """
    w = np.asarray(coef.omega, dtype=float)
    s = determinant(coef)
    z4 = ((-w ** 2 * coef.m66 + 1j * w * coef.B66) * coef.F4
          + (w ** 2 * coef.m46 - 1j * w * coef.B46) * (d6 / d4) * coef.F6) / s
    z6 = ((w ** 2 * coef.m46 - 1j * w * coef.B46) * (d4 / d6) * coef.F4
          + (-w ** 2 * coef.m44 + 1j * w * coef.B44 + coef.C44) * coef.F6) / s
    return z4, z6


def compute_rao(coef: Coefficients) -> RAO:
    """Both RAOs at the frequencies of ``coef`` as one :class:`RAO`.

    Parameters
    ----------
    coef : Coefficients
        Coefficients at the wave frequencies, SI (:meth:`~rollyaw_ros.core.vessel.Vessel.coefficients`).

    Returns
    -------
    RAO
        Uncoupled and coupled roll and yaw RAOs, rad/m.
    """
    z4c, z6c = coupled_rao(coef)
    z4, z6 = uncoupled_rao(coef)
    return RAO(omega=np.asarray(coef.omega, dtype=float), Z4=z4, Z6=z6, Z4c=z4c, Z6c=z6c)


def nonfinite_terms(vessel: Vessel) -> list[str]:
    """The terms of the equations of motion at the vessel's table rows that are not finite in double precision.

    The backstop behind a vessel file's per-field bounds (:mod:`rollyaw_ros.io.vessel_file`), for what they
    cannot see: an undamped resonance exactly at a row makes the determinant 0.

    Parameters
    ----------
    vessel : Vessel
        The vessel, evaluated at its table rows (where the interpolants are exact).

    Returns
    -------
    list of str
        Names, in this order: ``C44``, ``m44``, ``m66``, ``F`` (F4, F6), ``Z_coupled`` (Z4c, Z6c),
        ``Z_uncoupled`` (Z4, Z6); empty when all are finite.
    """
    with np.errstate(all='ignore'):
        coef = vessel.table_coefficients()
        rao = compute_rao(coef)
        terms = (('C44', vessel.C44), ('m44', coef.m44), ('m66', coef.m66), ('F', (coef.F4, coef.F6)),
                 ('Z_coupled', (rao.Z4c, rao.Z6c)), ('Z_uncoupled', (rao.Z4, rao.Z6)))
        return [name for name, value in terms if not np.all(np.isfinite(value))]
