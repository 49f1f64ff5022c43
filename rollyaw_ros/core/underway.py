"""The coupled roll-yaw response of a ship at speed U and relative heading beta (docs/underway.md).

A regular wave of frequency omega (rad/s), amplitude a, meets the ship at the encounter frequency
omega_e = omega - omega^2 U cos(beta) / g (:mod:`.encounter`). The ship's equations of motion run at omega_e:

    [-omega_e^2 (M + A(omega_e; U)) + i omega_e B(omega_e; U) + C] X = a F(omega, beta),

the radiation coefficients at the ENCOUNTER frequency (with the forward-speed terms of Salvesen, Tuck &
Faltinsen 1970 when the vessel carries the sway integrals A22, B22, A24, B24), the exciting moments at the
WAVE frequency and heading (:meth:`~.vessel.Vessel.excitation`; the zero-speed F(omega, beta): the speed
dependence of the diffraction is not modelled). Where omega_e < 0 (the ship overtakes the wave) the motion is at
|omega_e| with the forcing conjugated: Re(F e^{i omega_e t}) = Re(conj(F) e^{i |omega_e| t}); the system matrix
of a real system at -w is conj(H(w)), so X = H(|omega_e|)^-1 conj(F) has the same modulus as the signed solve and
the roll-yaw phase is kept right (the two moments' relative phase matters: |H^-1 F| != |H^-1 conj F| in general).

Speed terms (STF Table 1 for the modes 4 and 6; superscript 0: zero-speed strip integrals at omega_e):

    A46 = A46^0 + (U / w^2) B24^0,   A64 = A46^0 - (U / w^2) B24^0,   A66 = A66^0 + (U^2 / w^2) A22^0,
    B46 = B46^0 - U A24^0,           B64 = B46^0 + U A24^0,           B66 = B66^0 + (U^2 / w^2) B22^0,

A44, B44 unchanged (no potential-flow speed term in roll). Not included: transom end terms, the speed dependence
of the exciting moments, the speed dependence of viscous roll damping (lift damping), hull-propeller-rudder
forces (no autopilot: yaw has no restoring, so its variance is unbounded wherever the encounter frequency
passes through zero; :func:`yaw_unbounded`).

Coefficients at encounter frequencies outside the vessel's table are held at the nearest end (their speed terms
too, evaluated at that end's frequency, so 1/w^2 never blows up): the statistics report how much of the roll
variance comes from there (``roll_m0_clamped_fraction``). The wave frequency itself must lie in the table (the
exciting moments are known nowhere else).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import PchipInterpolator

from .encounter import MIN_ENCOUNTER_OMEGA, check_heading, check_speed, clean_cos_sin, encounter_frequency
from .response_spectra import RollYawResponse
from .vessel import SPEED_COLUMNS, Vessel

BEAM = 0.5 * math.pi


def is_beam_at_rest(speed: float, beta: float) -> bool:
    """True for the ship at rest in beam seas from starboard (the paper's case, today's numbers bit for bit).

    Parameters
    ----------
    speed : float
        Ship speed, m/s.
    beta : float
        Relative heading, rad.

    Returns
    -------
    bool
        speed == 0 and beta == pi/2 (within :data:`~rollyaw_ros.core.encounter.EXACT_TOLERANCE`).
    """
    c, s = clean_cos_sin(beta)
    return float(speed) == 0.0 and c == 0.0 and s == 1.0


@dataclass(frozen=True)
class UnderwayResponse:
    """The response pieces of a ship at ``speed`` and relative heading ``beta`` at the wave frequencies ``omega``.

    Attributes
    ----------
    omega : numpy.ndarray
        Wave frequencies, rad/s.
    omega_e : numpy.ndarray
        The signed encounter frequencies, rad/s.
    speed : float
        Ship speed, m/s.
    beta : float
        Relative heading, rad.
    response : RollYawResponse
        The 2x2 system at |omega_e| with the forcing conjugated where omega_e < 0 (its ``omega`` is the motion
        frequency).
    clamped : numpy.ndarray
        Boolean, where |omega_e| lies outside the coefficient table (coefficients held at the nearest end).
    speed_terms : bool
        Whether the STF speed terms were applied.
    """

    omega: np.ndarray
    omega_e: np.ndarray
    speed: float
    beta: float
    response: RollYawResponse
    clamped: np.ndarray
    speed_terms: bool

    @property
    def omega_motion(self) -> np.ndarray:
        """|omega_e| (floored at 1e-9 rad/s), rad/s: the frequency the ship moves at."""
        return self.response.omega

    def rao(self, extra: ArrayLike = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """(Z4, Z6): roll and yaw per metre of wave amplitude at |omega_e|, with extra roll damping.

        Their phase is against the wave elevation at the origin in the moving frame (conjugated where omega_e < 0,
        see the module docstring).

        Parameters
        ----------
        extra : array_like
            Extra linear roll damping dB44, kg m^2/s.

        Returns
        -------
        Z4, Z6 : numpy.ndarray
            Complex, rad/m.
        """
        return self.response.both(extra)


def _speed_interpolants(vessel):
    return {k: PchipInterpolator(vessel.omega, vessel.table[k], extrapolate=False) for k in SPEED_COLUMNS}


def underway_matrices(vessel: Vessel, omega_motion: ArrayLike, speed: float,
                      speed_terms: bool = True) -> dict[str, object]:
    """M + A and B at the motion frequencies of a ship at ``speed``, with the STF speed terms.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    omega_motion : array_like
        Motion (encounter) frequencies, rad/s; outside the table the nearest end's values.
    speed : float
        Ship speed, m/s.
    speed_terms : bool
        Include the STF speed terms (only when the vessel carries A22, B22, A24, B24).

    Returns
    -------
    dict
        Arrays ``m44, m46, m64, m66`` (kg m^2), ``B44, B46, B64, B66`` (kg m^2/s), ``clamped`` (boolean:
        outside the table) and ``applied`` (bool: the speed terms were included).
    """
    w = np.asarray(omega_motion, dtype=float)
    coef = vessel.coefficients(w, out_of_range='clamp')
    m44, m46, m66 = coef.m44, coef.m46, coef.m66
    b44, b46, b66 = coef.B44, coef.B46, coef.B66
    out = dict(m44=m44, m46=m46, m64=m46, m66=m66, B44=b44, B46=b46, B64=b46, B66=b66, clamped=coef.clamped,
               applied=False)
    u = float(speed)
    if not (speed_terms and u > 0 and vessel.has_speed_terms):
        return out
    lo, hi = vessel.omega_range
    wc = np.clip(w, lo, hi)
    p = {k: f(wc) for k, f in _speed_interpolants(vessel).items()}
    ratio = u / wc ** 2
    out.update(m46=m46 + ratio * p['B24'], m64=m46 - ratio * p['B24'], m66=m66 + u * ratio * p['A22'],
               B46=b46 - u * p['A24'], B64=b46 + u * p['A24'], B66=b66 + u * ratio * p['B22'], applied=True)
    return out


def underway_response(vessel: Vessel, omega: ArrayLike, speed: float, beta: float, speed_terms: bool = True,
                      out_of_range: str = 'error') -> UnderwayResponse:
    """The :class:`UnderwayResponse` at wave frequencies ``omega``, ``speed`` and relative heading ``beta``.

    At speed 0 in beam seas its ``response`` is :meth:`RollYawResponse.from_coefficients` of the table, bit for
    bit.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    omega : array_like
        Wave frequencies, rad/s, inside the table unless ``out_of_range`` is 'clamp'.
    speed : float
        Ship speed, m/s (>= 0).
    beta : float
        Relative heading, rad.
    speed_terms : bool
        Apply the STF speed terms when the vessel carries them.
    out_of_range : str
        The policy for wave frequencies outside the table (:meth:`~rollyaw_ros.core.vessel.Vessel.coefficients`).

    Returns
    -------
    UnderwayResponse
        The response pieces.

    Raises
    ------
    InputError
        For a negative or non-finite speed, a non-finite heading, or (OutOfRangeError) a wave frequency
        outside the table under 'error'.
    """
    u = check_speed(speed)
    b = check_heading(beta)
    w = np.asarray(omega, dtype=float)
    f4, f6 = vessel.excitation(w, b, out_of_range)
    we = np.asarray(encounter_frequency(w, u, b, vessel.g), dtype=float)
    if we.ndim == 0:
        we = we.reshape(w.shape)
    wm = np.maximum(np.abs(we), MIN_ENCOUNTER_OMEGA)
    if u == 0.0:
        wm = w                                   # exactly the wave frequency (no floor, no abs)
    neg = we < 0
    if np.any(neg):
        f4 = np.where(neg, np.conj(f4), f4)
        f6 = np.where(neg, np.conj(f6), f6)
    mat = underway_matrices(vessel, wm, u, speed_terms)
    w2 = wm * wm
    h11 = (vessel.C44 - w2 * mat['m44']) + 1j * (wm * mat['B44'])
    h12 = (-w2 * mat['m46']) + 1j * (wm * mat['B46'])
    h22 = (-w2 * mat['m66']) + 1j * (wm * mat['B66'])
    h21 = (-w2 * mat['m64']) + 1j * (wm * mat['B64']) if mat['applied'] else h12
    resp = RollYawResponse.from_matrices(wm, h11, h12, h21 if mat['applied'] else None, h22, f4, f6) \
        if mat['applied'] else _symmetric(wm, h11, h12, h22, f4, f6)
    return UnderwayResponse(omega=w, omega_e=we, speed=u, beta=b, response=resp, clamped=np.asarray(mat['clamped']),
                            speed_terms=bool(mat['applied']))


def _symmetric(w, h11, h12, h22, f4, f6):
    """:class:`RollYawResponse` with the arithmetic of ``from_coefficients`` (bit for bit at zero speed)."""
    f4, f6 = np.broadcast_arrays(np.asarray(f4, complex), np.asarray(f6, complex))
    return RollYawResponse(omega=w, det0=h11 * h22 - h12 * h12, num4=h22 * f4 - h12 * f6, h11=h11, h12=h12, h22=h22,
                           F4=f4, F6=f6)


def underway_rao(vessel: Vessel, omega: ArrayLike, speed: float, beta: float, speed_terms: bool = True,
                 out_of_range: str = 'error') -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The coupled roll and yaw RAO of the ship at ``speed`` and relative heading ``beta``.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    omega : array_like
        Wave frequencies, rad/s.
    speed : float
        Ship speed, m/s (>= 0).
    beta : float
        Relative heading, rad.
    speed_terms : bool
        Apply the STF speed terms when the vessel carries them.
    out_of_range : str
        The policy for wave frequencies outside the table.

    Returns
    -------
    Z4, Z6 : numpy.ndarray
        Roll and yaw per metre of wave amplitude, complex, rad/m.
    omega_e : numpy.ndarray
        The signed encounter frequency, rad/s.

    Raises
    ------
    InputError
        As :func:`underway_response`.
    """
    r = underway_response(vessel, omega, speed, beta, speed_terms, out_of_range)
    z4, z6 = r.rao()
    return z4, z6, r.omega_e


def yaw_unbounded(vessel: Vessel, omega: ArrayLike, speed: float, beta: float) -> bool:
    """True when the encounter frequency of some wave frequency in ``omega`` is zero or changes sign between them.

    With no yaw restoring (no autopilot in the model) the yaw angle's response there grows as 1/|omega_e| and
    its variance is unbounded (the yaw rate's is not).

    Parameters
    ----------
    vessel : Vessel
        The vessel (its ``g``).
    omega : array_like
        Wave frequencies, rad/s.
    speed : float
        Ship speed, m/s.
    beta : float
        Relative heading, rad.

    Returns
    -------
    bool
        Whether the yaw variance is unbounded.
    """
    we = np.atleast_1d(encounter_frequency(np.asarray(omega, dtype=float), speed, beta, vessel.g))
    return bool(np.any(we <= 0))


def growth_rates_underway(resp_matrices: dict[str, object], c44: float, extra_b44: ArrayLike,
                          omega_motion: ArrayLike) -> np.ndarray:
    """The largest real part of the eigenvalues of the roll-yaw model frozen at each motion frequency.

    Parameters
    ----------
    resp_matrices : dict
        The matrices of :func:`underway_matrices` at the N motion frequencies.
    c44 : float
        Roll restoring C44, N m per rad.
    extra_b44 : array_like
        Extra roll damping, kg m^2/s, shape (K, 1).
    omega_motion : array_like
        The N motion frequencies, rad/s.

    Returns
    -------
    numpy.ndarray
        (K, N), 1/s.
    """
    m = resp_matrices
    n = np.size(omega_motion)
    k = np.asarray(extra_b44, dtype=float).shape[0]
    mass = np.empty((n, 2, 2))
    mass[:, 0, 0], mass[:, 0, 1], mass[:, 1, 0], mass[:, 1, 1] = (np.broadcast_to(m[x], (n,)) for x in
                                                                    ('m44', 'm46', 'm64', 'm66'))
    damp = np.empty((k, n, 2, 2))
    damp[..., 0, 0] = np.broadcast_to(m['B44'], (n,)) + extra_b44
    damp[..., 0, 1] = np.broadcast_to(m['B46'], (n,))
    damp[..., 1, 0] = np.broadcast_to(m['B64'], (n,))
    damp[..., 1, 1] = np.broadcast_to(m['B66'], (n,))
    minv = np.linalg.inv(mass)
    a = np.zeros((k, n, 4, 4))
    a[..., 0, 1] = a[..., 2, 3] = 1.0
    acc_v = -minv @ damp
    a[..., 1, 1], a[..., 1, 3], a[..., 3, 1], a[..., 3, 3] = acc_v[..., 0, 0], acc_v[..., 0, 1], acc_v[..., 1, 0], \
        acc_v[..., 1, 1]
    a[..., 1, 0], a[..., 3, 0] = -minv[..., 0, 0] * c44, -minv[..., 1, 0] * c44
    ev = np.linalg.eigvals(a)
    nonzero = np.where(np.abs(ev) >= 1e-9, ev.real, -np.inf)
    return nonzero.max(axis=-1)
