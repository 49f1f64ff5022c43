"""Roll-decay analysis, the decrement curve (docs/decay.md): the fits of the half-cycle decrements and the backbone.

The decrement curve of successive half-cycle extrema, dphi = |phi_n| - |phi_n+1| against the mean amplitude
phi_m, fitted dphi = a phi_m + b phi_m^2 (and the cubic form with c phi_m^3) by generalised least squares with the
tridiagonal [2, -1] covariance of successive decrements; the damped frequency against amplitude from the half
periods between zero crossings (the backbone). The relations between these coefficients and the damping, and the
constants below, are derived in :mod:`rollyaw_ros.identification.roll_decay`, which uses them on a record.

SI inside (s, rad); pure numpy.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError

HALF_CYCLE_ZETA = math.pi                 # a = pi zeta (half-cycle decrement)
QUADRATIC_B = 4.0 / 3.0                   # b = (4/3) q
HARMONIC_Q = 4.0 / (3.0 * math.pi)        # zeta_eq = zeta + (4 / 3 pi) q phi_a
CUBIC_C = 3.0 * math.pi / 8.0             # c = (3 pi / 8) q3 w0 (half-cycle decrement of q3 phi'^3)
HARMONIC_Q3 = 3.0 / 8.0                   # zeta_eq += (3/8) q3 w0 phi_a^2
BACKBONE_K3 = 3.0 / 8.0                   # w(phi_a) = w0 (1 + (3/8) k3 phi_a^2) (Duffing, first order)
RESOLVED_SIGMAS = 3.0                     # a cubic term is kept when |value| > 3 sigma (and the BIC drops)


class DecayError(InputError):
    """The record cannot be analysed as a roll decay; the message says why."""


@dataclass
class DecrementFit:
    """dphi = a phi_m + b phi_m^2 per half cycle (a dimensionless, b 1/rad), covariance of (a, b).

    Attributes
    ----------
    a : float
        Linear decrement coefficient, dimensionless (pi zeta).
    b : float
        Quadratic decrement coefficient, 1/rad ((4/3) q).
    cov : numpy.ndarray
        Covariance of (a, b), shape (2, 2).
    phi_m : numpy.ndarray
        Mean amplitudes of the successive half cycles, rad.
    dphi : numpy.ndarray
        Their decrements, rad.
    dof : int
        Degrees of freedom of the residual.
    """

    a: float
    b: float
    cov: np.ndarray
    phi_m: np.ndarray
    dphi: np.ndarray
    dof: int

    @property
    def zeta(self) -> float:
        """Linear damping ratio a / pi, fraction of critical."""
        return self.a / HALF_CYCLE_ZETA

    @property
    def q(self) -> float:
        """Quadratic damping B44q / (I44 + A44) = (3/4) b, 1/rad."""
        return self.b / QUADRATIC_B

    def zeta_eq(self, amplitude: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(zeta_eq, sigma) at roll amplitude(s) ``amplitude`` (rad).

        Parameters
        ----------
        amplitude : array_like
            Roll amplitudes, rad.

        Returns
        -------
        zeta_eq, sigma : numpy.ndarray
            The equivalent linear damping ratio and its one sigma, fraction of critical.
        """
        amp = np.asarray(amplitude, float)
        value = (self.a + self.b * amp) / math.pi
        var = (self.cov[0, 0] + 2 * amp * self.cov[0, 1] + amp ** 2 * self.cov[1, 1]) / math.pi ** 2
        return value, np.sqrt(np.maximum(var, 0.0))


@dataclass
class CubicDecrementFit:
    """dphi = a phi_m + b phi_m^2 + c phi_m^3 per half cycle (a dimensionless, b 1/rad, c 1/rad^2).

    The decrement curve with a cubic term (Himeno 1981): c = (3 pi / 8) q3 w0 for a cubic damping q3 phi'^3.
    ``resolved`` when c is more than 3 sigma from zero and the Bayesian information criterion of the GLS fit is
    lower than the two-term curve's (``delta_bic`` < 0).

    Attributes
    ----------
    a : float
        Linear decrement coefficient, dimensionless.
    b : float
        Quadratic decrement coefficient, 1/rad.
    c : float
        Cubic decrement coefficient, 1/rad^2.
    cov : numpy.ndarray
        Covariance of (a, b, c), shape (3, 3).
    dof : int
        Degrees of freedom of the residual.
    delta_bic : float
        BIC of this fit minus the two-term curve's, dimensionless (negative: the cubic term is supported).
    resolved : bool
        True when the cubic term is resolved (above).
    """

    a: float
    b: float
    c: float
    cov: np.ndarray
    dof: int
    delta_bic: float
    resolved: bool

    def zeta_eq(self, amplitude: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(zeta_eq, sigma) = (a + b phi_a + c phi_a^2) / pi at roll amplitude(s) ``amplitude`` (rad).

        Parameters
        ----------
        amplitude : array_like
            Roll amplitudes, rad.

        Returns
        -------
        zeta_eq, sigma : numpy.ndarray
            The equivalent linear damping ratio and its one sigma, fraction of critical.
        """
        amp = np.asarray(amplitude, float)
        g = np.stack([np.ones_like(amp), amp, amp ** 2])
        value = (self.a + self.b * amp + self.c * amp ** 2) / math.pi
        var = np.einsum('i...,ij,j...->...', g, self.cov, g) / math.pi ** 2
        return value, np.sqrt(np.maximum(var, 0.0))


@dataclass
class Backbone:
    """The damped roll frequency against amplitude from the zero crossings: w(phi_a) = w_d (1 + (3/8) k3 phi_a^2).

    Each half period between successive zero crossings gives w = pi / (half period) at the amplitude of the
    extremum between them (GLS with the tridiagonal covariance: one crossing's error enters two half periods).
    k3 = C44c / C44 of a restoring C44 (phi + k3 phi^3) (Duffing, first order in k3 phi_a^2).

    Attributes
    ----------
    omega_d : float
        Damped small-amplitude roll frequency, rad/s.
    k3 : float
        Cubic restoring C44c / C44, 1/rad^2 (positive: hardening, the period shortens with amplitude).
    cov : numpy.ndarray
        Covariance of (omega_d, k3), shape (2, 2).
    half_periods : int
        Half periods used.
    resolved : bool
        True when k3 is more than 3 sigma from zero.
    """

    omega_d: float
    k3: float
    cov: np.ndarray
    half_periods: int
    resolved: bool

    def period(self, amplitude: ArrayLike) -> np.ndarray:
        """Damped roll period 2 pi / (w_d (1 + (3/8) k3 phi_a^2)) at amplitude(s) ``amplitude`` (rad), s.

        Parameters
        ----------
        amplitude : array_like
            Roll amplitudes, rad.

        Returns
        -------
        numpy.ndarray
            The period, s.
        """
        amp = np.asarray(amplitude, float)
        return 2 * math.pi / (self.omega_d * (1 + BACKBONE_K3 * self.k3 * amp ** 2))


# --- the decrement fit ---------------------------------------------------------------------------------------

def _gls(X, y):
    """GLS of y = X beta with the tridiagonal [2, -1] noise covariance of successive decrements:
    (beta, covariance scaled by the residual, dof); :func:`_gls_rss` without the residual sum.
    """
    return _gls_rss(X, y)[:3]


def fit_decrement(amplitudes: ArrayLike) -> DecrementFit:
    """GLS fit of dphi = a phi_m + b phi_m^2 to successive half-cycle amplitudes (rad): a :class:`DecrementFit`.

    Parameters
    ----------
    amplitudes : array_like
        Successive half-cycle amplitudes, rad.

    Returns
    -------
    DecrementFit
        The fit.

    Raises
    ------
    DecayError
        With fewer than 4 amplitudes (3 decrements).
    """
    amp = np.asarray(amplitudes, float)
    dphi = amp[:-1] - amp[1:]
    phi_m = 0.5 * (amp[:-1] + amp[1:])
    if dphi.size < 3:
        raise DecayError(f'{amp.size} free-decay extrema give {dphi.size} decrement(s); the fit needs at least 3')
    beta, cov, dof = _gls(np.column_stack([phi_m, phi_m ** 2]), dphi)
    return DecrementFit(float(beta[0]), float(beta[1]), cov, phi_m, dphi, dof)


def fit_decrement_offset(tk: np.ndarray, pk: np.ndarray, t_ref: float,
                         drift: bool = True) -> tuple[DecrementFit, float, float]:
    """The decrement fit with the equilibrium c0 + c1 (t - t_ref) fitted with it.

    From the signed extrema ``pk`` at ``tk``: with s_k = sign(p_k - c), |p_k - c_k| - |p_k+1 - c_k+1| = s_k (p_k +
    p_k+1) - s_k (c_k + c_k+1), linear in (a, b, c0, c1). Returns (:class:`DecrementFit` on the amplitudes about the
    fitted line, c0, c1).

    Parameters
    ----------
    tk : numpy.ndarray
        Times of the extrema, s.
    pk : numpy.ndarray
        Signed extrema, rad.
    t_ref : float
        Reference time of the equilibrium line, s.
    drift : bool
        Fit a drift c1 too (with at least 7 extrema).

    Returns
    -------
    fit : DecrementFit
        The decrement fit about the fitted line.
    c0 : float
        Equilibrium at ``t_ref``, rad.
    c1 : float
        Its drift, rad/s.
    """
    c0, c1 = 0.0, 0.0
    n = pk.size - 1
    use_drift = drift and n >= 6
    if n < 3 + (1 if use_drift else 0) + 1:
        amp = np.abs(pk)
        return fit_decrement(amp), c0, c1
    sk = np.sign(pk[:-1] - np.mean(pk))
    sk = sk[0] * (-1.0) ** np.arange(n)
    for _ in range(3):                  # phi_m about the current line, then refit
        ck = c0 + c1 * (tk - t_ref)
        amp = np.abs(pk - ck)
        phi_m = 0.5 * (amp[:-1] + amp[1:])
        y = sk * (pk[:-1] + pk[1:])
        cols = [phi_m, phi_m ** 2, 2 * sk]
        if use_drift:
            cols.append(sk * (tk[:-1] + tk[1:] - 2 * t_ref))
        beta, cov, dof = _gls(np.column_stack(cols), y)
        c0 = float(beta[2])
        c1 = float(beta[3]) if use_drift else 0.0
    amp = np.abs(pk - (c0 + c1 * (tk - t_ref)))
    dphi = amp[:-1] - amp[1:]
    phi_m = 0.5 * (amp[:-1] + amp[1:])
    return DecrementFit(float(beta[0]), float(beta[1]), cov[:2, :2], phi_m, dphi, dof), c0, c1


def _gls_rss(X, y):
    """:func:`_gls` and the weighted residual sum of squares r' S^-1 r."""
    n = y.size
    S = 2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)       # one extremum's noise in two decrements
    W = np.linalg.inv(S)
    A = X.T @ W @ X
    beta = np.linalg.solve(A, X.T @ W @ y)
    r = y - X @ beta
    dof = n - X.shape[1]
    rss = float(r @ W @ r)
    s2 = rss / dof if dof > 0 else math.nan
    return beta, s2 * np.linalg.inv(A), dof, rss


def fit_decrement_cubic(amplitudes: ArrayLike) -> CubicDecrementFit:
    """GLS fit of dphi = a phi_m + b phi_m^2 + c phi_m^3 to successive half-cycle amplitudes (rad).

    With the same tridiagonal noise covariance as :func:`fit_decrement`; ``delta_bic`` compares it with the
    two-term curve on the same amplitudes, BIC = n ln(RSS_W / n) + k ln n.

    Parameters
    ----------
    amplitudes : array_like
        Successive half-cycle amplitudes, rad.

    Returns
    -------
    CubicDecrementFit
        The fit (``resolved`` when c is above 3 sigma and the BIC drops).

    Raises
    ------
    DecayError
        With fewer than 5 amplitudes (4 decrements).
    """
    amp = np.asarray(amplitudes, float)
    dphi = amp[:-1] - amp[1:]
    phi_m = 0.5 * (amp[:-1] + amp[1:])
    n = dphi.size
    if n < 4:
        raise DecayError(f'{amp.size} free-decay extrema give {n} decrement(s); the cubic curve needs at least 4')
    _, _, _, rss2 = _gls_rss(np.column_stack([phi_m, phi_m ** 2]), dphi)
    beta, cov, dof, rss3 = _gls_rss(np.column_stack([phi_m, phi_m ** 2, phi_m ** 3]), dphi)
    tiny = 1e-300
    delta_bic = n * math.log(max(rss3, tiny) / max(rss2, tiny)) + math.log(n)
    sd = math.sqrt(max(cov[2, 2], 0.0)) if np.isfinite(cov[2, 2]) else math.nan
    resolved = bool(math.isfinite(sd) and abs(beta[2]) > RESOLVED_SIGMAS * sd and delta_bic < 0)
    return CubicDecrementFit(float(beta[0]), float(beta[1]), float(beta[2]), cov, dof, float(delta_bic), resolved)


def fit_backbone(crossings_t: ArrayLike, peaks_t: ArrayLike, amplitudes: ArrayLike) -> Backbone | None:
    """The damped roll frequency against amplitude, w = pi / (half period) = w_d (1 + (3/8) k3 phi_a^2).

    Each half period between successive zero crossings (s) that holds exactly one of the extrema (at
    ``peaks_t`` s, amplitude ``amplitudes`` rad) gives one point; GLS with the tridiagonal covariance.

    Parameters
    ----------
    crossings_t : array_like
        Zero-crossing times, s.
    peaks_t : array_like
        Times of the extrema, s.
    amplitudes : array_like
        Their amplitudes, rad.

    Returns
    -------
    Backbone or None
        The fit; None with fewer than 5 half periods.
    """
    zc = np.asarray(crossings_t, float)
    pt = np.asarray(peaks_t, float)
    amp = np.asarray(amplitudes, float)
    if zc.size < 6:
        return None
    j = np.searchsorted(pt, zc)                   # peaks before each crossing
    one = (j[1:] - j[:-1]) == 1                   # exactly one extremum in the half period
    k = j[:-1][one]
    half = np.diff(zc)[one]
    if half.size < 5:
        return None
    w = math.pi / half
    a2 = amp[k] ** 2
    beta, cov, _, _ = _gls_rss(np.column_stack([np.ones_like(a2), a2]), w)
    wd, slope = float(beta[0]), float(beta[1])
    k3 = slope / (BACKBONE_K3 * wd)
    g = np.array([[1.0, 0.0], [-slope / (BACKBONE_K3 * wd * wd), 1.0 / (BACKBONE_K3 * wd)]])   # d(wd, k3)/d(beta)
    c = g @ cov @ g.T
    sd = math.sqrt(max(c[1, 1], 0.0)) if np.isfinite(c[1, 1]) else math.nan
    return Backbone(wd, k3, c, int(half.size), bool(math.isfinite(sd) and abs(k3) > RESOLVED_SIGMAS * sd))
