"""The ship underway: angle conventions, the encounter frequency, its inverse and the encounter spectrum.

Conventions (docs/underway.md states them with figures; every function below follows them):

* **Frames.** Ship axes as SPEC section 1 and REP 103: x forward, y to port, z up. Earth angles are compass
  angles, clockwise from north (the NED yaw); a REP 103 (ENU) yaw psi is the compass heading pi/2 - psi.
* **Wave direction** ``chi``: the compass direction the waves come FROM (as ``wave/direction`` will be, and as
  mariners and wave buoys report it).
* **Ship heading** ``psi_c``: the compass course of the bow (REP 103 yaw converted as above).
* **Encounter angle** ``alpha`` (IMO MSC.1/Circ.1228): the direction the waves come from, measured clockwise
  from the bow: alpha = chi - psi_c (mod 360 deg). 0 deg head seas, 90 deg waves from starboard, 180 deg
  following seas, 270 deg waves from port.
* **Relative heading** ``beta`` (seakeeping, ITTC): the direction the waves travel TO, measured from the ship's
  x axis towards its y axis (port): the incident wave is Re(a e^{i(omega t - K(x cos beta + y sin beta))}) in
  ship axes. 180 deg head seas, 90 deg beam seas from starboard (waves travelling towards +y: this project's
  beam seas at zero speed, SPEC section 1), 0 deg following seas, 270 deg (-90 deg) beam seas from port.
  beta = 180 deg - alpha.
* **Port and starboard.** A starboard sea is 0 < alpha < 180 deg (0 < beta < 180 deg); its mirror image, the
  port sea alpha' = 360 deg - alpha (beta' = -beta), gives a hull symmetric about its centre plane the same
  roll and yaw with both signs reversed (roll and yaw are rotations about x and z: the reflection y -> -y
  reverses them).

Encounter frequency (deep water, K = omega^2 / g): a ship at speed U (m/s, forward, through the water) meets
the wave of frequency omega at

    omega_e = omega - K U cos(beta) = omega - omega^2 U cos(beta) / g.

In head seas (cos beta < 0) omega_e > omega, monotone in omega. In following and quartering seas (c = U cos
beta / g > 0) omega_e rises to its maximum 1 / (4 c) at omega = 1 / (2 c) and falls, through zero at omega =
1 / c (the ship runs as fast as the wave's phase along its course), to negative values (the ship overtakes
the wave: the same encounter frequency |omega_e| with the phase running the other way). The response of a
linear ship sees |omega_e|; so one observed encounter frequency w_e >= 0 comes from up to THREE wave
frequencies, the positive roots of c w^2 - w + w_e = 0 (two, while tau = c w_e = U w_e cos(beta) / g < 1/4)
and of c w^2 - w - w_e = 0 (one, always):

    w1 = 2 w_e / (1 + sqrt(1 - 4 tau))       (the branch that tends to w_e as U -> 0)
    w2 = (1 + sqrt(1 - 4 tau)) / (2 c)       (tau <= 1/4)
    w3 = (1 + sqrt(1 + 4 tau)) / (2 c)       (omega_e(w3) = -w_e: waves the ship overtakes)

written in the forms without cancellation. At tau = 1/4 the first two meet at the singular point
w* = g / (2 U cos beta) where the Jacobian dw_e/dw = 1 - 2 w U cos(beta) / g vanishes. The encounter
spectrum of the wave elevation met by the ship (energy conserved: S_e dw_e = S dw on every branch) is

    S_e(w_e) = sum over the branches i of S(w_i) / |1 - 2 w_i U cos(beta) / g|,

infinite (an integrable inverse square-root singularity) at tau = 1/4. **Moments are never integrated over
S_e**: every moment of a response in the encounter domain is an integral over the wave frequency with the
encounter frequency inside, m_n = int |omega_e(w)|^n |Z(w)|^2 S(w) dw (the change of variables summed over the
branches, with no singularity left); S_e is for display and for placing things in the encounter domain.
Sources: Lewis (ed.), Principles of Naval Architecture III (SNAME 1989), ch. 8 (encounter frequency,
encounter spectrum, its singular point); Price & Bishop, Probabilistic Theory of Ship Dynamics (1974);
Faltinsen, Sea Loads on Ships and Offshore Structures (1990).

Angles are radians in every function (SI inside); speeds m/s; :data:`KNOT` converts knots.
"""
from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from .errors import InputError

KNOT = 1852.0 / 3600.0            # m/s per knot (international nautical mile per hour)
G_STANDARD = 9.80665              # m/s^2, only a default for callers without a vessel
EXACT_TOLERANCE = 1e-12           # |cos|, |sin| below this are exactly 0: beam seas stay beam seas bit for bit
MIN_ENCOUNTER_OMEGA = 1e-9        # rad/s: |omega_e| below this is evaluated at this (the static limit)


def wrap_two_pi(angle: ArrayLike) -> float | np.ndarray:
    """Angle(s) wrapped to [0, 2 pi).

    Parameters
    ----------
    angle : array_like
        Angle(s), rad.

    Returns
    -------
    float or numpy.ndarray
        The wrapped angle(s), rad; a float for a scalar input.
    """
    out = np.mod(np.asarray(angle, dtype=float), 2.0 * math.pi)
    out = np.where(out >= 2.0 * math.pi, 0.0, out)
    return float(out) if out.ndim == 0 else out


def clean_cos_sin(beta: ArrayLike) -> tuple[float | np.ndarray, float | np.ndarray]:
    """(cos beta, sin beta) with values within :data:`EXACT_TOLERANCE` of 0 set to exactly 0.

    So beam seas (beta = pi/2 in floating point, whose cosine is 6e-17) give exactly the zero-speed, beam-sea
    numbers and head or following seas exactly no roll excitation.

    Parameters
    ----------
    beta : array_like
        Relative heading(s), rad.

    Returns
    -------
    cos, sin : float or numpy.ndarray
        Arrays, or floats for a scalar input.
    """
    b = np.asarray(beta, dtype=float)
    c, s = np.cos(b), np.sin(b)
    c = np.where(np.abs(c) < EXACT_TOLERANCE, 0.0, c)
    s = np.where(np.abs(s) < EXACT_TOLERANCE, 0.0, s)
    if c.ndim == 0:
        return float(c), float(s)
    return c, s


def encounter_angle(beta: ArrayLike) -> float | np.ndarray:
    """Circ.1228's encounter angle alpha = pi - beta of a relative heading beta.

    Parameters
    ----------
    beta : array_like
        Relative heading(s), rad.

    Returns
    -------
    float or numpy.ndarray
        alpha, rad, in [0, 2 pi).
    """
    return wrap_two_pi(math.pi - np.asarray(beta, dtype=float))


def relative_heading(alpha: ArrayLike) -> float | np.ndarray:
    """The relative heading beta = pi - alpha of an encounter angle alpha.

    Parameters
    ----------
    alpha : array_like
        Encounter angle(s), rad.

    Returns
    -------
    float or numpy.ndarray
        beta, rad, in [0, 2 pi).
    """
    return wrap_two_pi(math.pi - np.asarray(alpha, dtype=float))


def encounter_angle_from_compass(wave_direction: ArrayLike, ship_heading: ArrayLike) -> float | np.ndarray:
    """The encounter angle alpha = chi - psi_c of the waves' direction and the ship's heading.

    Parameters
    ----------
    wave_direction : array_like
        Compass direction the waves come FROM, chi, rad clockwise from north.
    ship_heading : array_like
        The ship's compass heading psi_c, rad clockwise from north.

    Returns
    -------
    float or numpy.ndarray
        alpha, rad, in [0, 2 pi).
    """
    return wrap_two_pi(np.asarray(wave_direction, dtype=float) - np.asarray(ship_heading, dtype=float))


def compass_heading_from_enu_yaw(yaw: ArrayLike) -> float | np.ndarray:
    """The compass heading of a REP 103 ENU yaw, pi/2 - yaw.

    Parameters
    ----------
    yaw : array_like
        ENU yaw, rad counter-clockwise from east.

    Returns
    -------
    float or numpy.ndarray
        Compass heading, rad clockwise from north, in [0, 2 pi).
    """
    return wrap_two_pi(0.5 * math.pi - np.asarray(yaw, dtype=float))


def check_speed(speed: float) -> float:
    """A ship speed as a float: finite and >= 0 (a ship going astern is not modelled).

    Parameters
    ----------
    speed : float
        Speed through the water, m/s.

    Returns
    -------
    float
        The speed, m/s.

    Raises
    ------
    InputError
        When it is negative or not finite.
    """
    u = float(speed)
    if not (math.isfinite(u) and u >= 0):
        raise InputError(f'ship speed must be a finite number >= 0 m/s, got {speed!r}')
    return u


def check_heading(beta: float) -> float:
    """A relative heading as a float: finite.

    Parameters
    ----------
    beta : float
        Relative heading, rad.

    Returns
    -------
    float
        The heading, rad.

    Raises
    ------
    InputError
        When it is not finite.
    """
    b = float(beta)
    if not math.isfinite(b):
        raise InputError(f'relative heading must be a finite angle in rad, got {beta!r}')
    return b


def _c(speed, beta, g):
    cos_b, _ = clean_cos_sin(beta)
    return np.asarray(speed, dtype=float) * cos_b / float(g)


def encounter_frequency(omega: ArrayLike, speed: ArrayLike, beta: ArrayLike,
                        g: float = G_STANDARD) -> float | np.ndarray:
    """Signed encounter frequency omega_e = omega - omega^2 U cos(beta) / g, broadcast over the inputs.

    Negative where the ship overtakes the wave. At U = 0 or beam seas it is ``omega`` exactly.

    Parameters
    ----------
    omega : array_like
        Wave frequency, rad/s.
    speed : array_like
        Ship speed U, m/s.
    beta : array_like
        Relative heading, rad.
    g : float
        Acceleration of gravity, m/s^2.

    Returns
    -------
    float or numpy.ndarray
        omega_e, rad/s.
    """
    w = np.asarray(omega, dtype=float)
    c = _c(speed, beta, g)
    out = w - c * w * w
    return float(out) if out.ndim == 0 else out


def encounter_jacobian(omega: ArrayLike, speed: ArrayLike, beta: ArrayLike,
                       g: float = G_STANDARD) -> float | np.ndarray:
    """The Jacobian d omega_e / d omega = 1 - 2 omega U cos(beta) / g (signed; 0 at the singular point).

    Parameters
    ----------
    omega : array_like
        Wave frequency, rad/s.
    speed : array_like
        Ship speed U, m/s.
    beta : array_like
        Relative heading, rad.
    g : float
        Acceleration of gravity, m/s^2.

    Returns
    -------
    float or numpy.ndarray
        The Jacobian, dimensionless.
    """
    w = np.asarray(omega, dtype=float)
    out = 1.0 - 2.0 * _c(speed, beta, g) * w
    return float(out) if out.ndim == 0 else out


def singular_frequency(speed: ArrayLike, beta: ArrayLike, g: float = G_STANDARD) -> float | np.ndarray:
    """The wave frequency w* = g / (2 U cos beta) where the Jacobian vanishes.

    There the encounter frequency is largest, 1 / (4 c) = g / (4 U cos beta).

    Parameters
    ----------
    speed : array_like
        Ship speed U, m/s.
    beta : array_like
        Relative heading, rad.
    g : float
        Acceleration of gravity, m/s^2.

    Returns
    -------
    float or numpy.ndarray
        w*, rad/s; inf where U cos beta <= 0 (no singular point).
    """
    c = _c(speed, beta, g)
    with np.errstate(divide='ignore'):
        out = np.where(c > 0, 0.5 / np.where(c > 0, c, 1.0), np.inf)
    return float(out) if out.ndim == 0 else out


def tau(omega_e: ArrayLike, speed: ArrayLike, beta: ArrayLike, g: float = G_STANDARD) -> float | np.ndarray:
    """The parameter tau = U omega_e cos(beta) / g of the three following-sea branches.

    Three wave frequencies meet one encounter frequency while 0 < tau < 1/4.

    Parameters
    ----------
    omega_e : array_like
        Encounter frequency, rad/s.
    speed : array_like
        Ship speed U, m/s.
    beta : array_like
        Relative heading, rad.
    g : float
        Acceleration of gravity, m/s^2.

    Returns
    -------
    float or numpy.ndarray
        tau, dimensionless.
    """
    out = _c(speed, beta, g) * np.asarray(omega_e, dtype=float)
    return float(out) if np.ndim(out) == 0 else out


def wave_frequencies(omega_e: ArrayLike, speed: ArrayLike, beta: ArrayLike, g: float = G_STANDARD) -> np.ndarray:
    """The wave frequencies that a ship at ``speed`` and relative heading ``beta`` meets at ``omega_e``.

    The branches w1, w2, w3 of the module docstring: w2 and w3 exist only in following and quartering seas,
    w2 only for tau <= 1/4. At tau = 1/4 w1 == w2 (the singular point). With U cos beta <= 0 (head, beam,
    bow seas) only w1.

    Parameters
    ----------
    omega_e : array_like
        Encounter frequency, rad/s, >= 0 (the physical |omega_e|).
    speed : array_like
        Ship speed U, m/s.
    beta : array_like
        Relative heading, rad.
    g : float
        Acceleration of gravity, m/s^2.

    Returns
    -------
    numpy.ndarray
        Shape ``omega_e.shape + (3,)``, rad/s, NaN where a branch does not exist.

    Raises
    ------
    InputError
        When an encounter frequency is negative or not finite.
    """
    we = np.asarray(omega_e, dtype=float)
    if np.any(~np.isfinite(we)) or np.any(we < 0):
        raise InputError('encounter frequencies must be finite and >= 0 rad/s')
    c = np.broadcast_to(_c(speed, beta, g), we.shape) if np.ndim(_c(speed, beta, g)) else _c(speed, beta, g)
    t = c * we
    out = np.full(np.broadcast(we, t).shape + (3,), np.nan)
    disc = 1.0 - 4.0 * t
    real = disc >= 0
    root = np.sqrt(np.where(real, disc, 0.0))
    out[..., 0] = np.where(real, 2.0 * we / (1.0 + root), np.nan)
    following = np.asarray(c > 0)
    with np.errstate(divide='ignore', invalid='ignore'):
        cc = np.where(following, c, 1.0)
        out[..., 1] = np.where(following & real, (1.0 + root) / (2.0 * cc), np.nan)
        out[..., 2] = np.where(following, (1.0 + np.sqrt(1.0 + 4.0 * np.where(following, t, 0.0))) / (2.0 * cc),
                               np.nan)
    # w_e = 0 in following seas: w1 = 0 (no wave) and w3 = 1/c; w2 = 1/c too (the same wave): keep one
    zero = following & (we == 0)
    out[..., 1] = np.where(zero, np.nan, out[..., 1])
    return out


def encounter_spectrum(omega_e: ArrayLike, spectrum: Callable[[np.ndarray], np.ndarray] | object,
                       speed: ArrayLike, beta: ArrayLike, g: float = G_STANDARD) -> np.ndarray:
    """The encounter spectrum S_e(omega_e) = sum_i S(w_i) / |J(w_i)| of a one-sided wave spectrum.

    For display and placement only: moments are integrals over the wave frequency (module docstring).

    Parameters
    ----------
    omega_e : array_like
        Encounter frequencies, rad/s, >= 0.
    spectrum : callable or sea
        S(omega) in m^2 s/rad, a callable of omega (rad/s) or a sea with a ``spectrum`` method.
    speed : array_like
        Ship speed U, m/s.
    beta : array_like
        Relative heading, rad.
    g : float
        Acceleration of gravity, m/s^2.

    Returns
    -------
    numpy.ndarray
        S_e, m^2 s/rad, shape of ``omega_e``; +inf at the singular point tau = 1/4 (where S > 0).

    Raises
    ------
    InputError
        When an encounter frequency is negative or not finite.
    """
    fn = spectrum.spectrum if hasattr(spectrum, 'spectrum') else spectrum
    roots = wave_frequencies(omega_e, speed, beta, g)
    jac = np.abs(encounter_jacobian(np.nan_to_num(roots, nan=1.0), speed, beta, g))
    valid = np.isfinite(roots) & (roots > 0)
    s = np.where(valid, fn(np.where(valid, roots, 1.0)), 0.0)
    with np.errstate(divide='ignore', invalid='ignore'):
        parts = np.where(valid, np.where(jac > 0, s / np.where(jac > 0, jac, 1.0), np.where(s > 0, np.inf, 0.0)),
                         0.0)
    return parts.sum(axis=-1)


def encounter_period(omega: ArrayLike, speed: ArrayLike, beta: ArrayLike, g: float = G_STANDARD) -> float | np.ndarray:
    """Encounter period 2 pi / |omega_e| of the wave of frequency ``omega``.

    Parameters
    ----------
    omega : array_like
        Wave frequency, rad/s.
    speed : array_like
        Ship speed U, m/s.
    beta : array_like
        Relative heading, rad.
    g : float
        Acceleration of gravity, m/s^2.

    Returns
    -------
    float or numpy.ndarray
        The period, s; inf where the ship runs with the wave (omega_e = 0).
    """
    we = np.abs(np.asarray(encounter_frequency(omega, speed, beta, g), dtype=float))
    with np.errstate(divide='ignore'):
        out = np.where(we > 0, 2.0 * math.pi / np.where(we > 0, we, 1.0), np.inf)
    return float(out) if out.ndim == 0 else out


def wavelength(omega: ArrayLike, g: float = G_STANDARD) -> float | np.ndarray:
    """Deep-water wave length 2 pi g / omega^2 of the wave frequency ``omega``.

    Parameters
    ----------
    omega : array_like
        Wave frequency, rad/s.
    g : float
        Acceleration of gravity, m/s^2.

    Returns
    -------
    float or numpy.ndarray
        The wave length, m.
    """
    w = np.asarray(omega, dtype=float)
    out = 2.0 * math.pi * float(g) / (w * w)
    return float(out) if out.ndim == 0 else out
