"""The 2-D deep-water free-surface Green function of a pulsating source, and its exact panel integrals.

Frame (SPEC section 1): y horizontal, z up, still water at z = 0, fluid in z < 0; time factor e^{i omega t};
K = omega^2 / g. For a source of unit strength at q = (eta, zeta) and a field point p = (y, z):

    G(p, q) = ln r - ln r1 + W,    W = -2 Re F(X) + 2 pi i Re e^X,    X = K [(z + zeta) + i (y - eta)]

with r = |p - q|, r1 = |p - q'| (q' the image of q above the surface) and

    F(X) = PV int_0^inf e^{k w} / (k - K) dk = e^X E1(X) + i pi sgn(Im X) e^X     (w = X / K, Re X < 0).

``Re`` is the real part in the spatial complex variable X; the ``i`` in front of 2 pi is the temporal one.
G satisfies G_z = K G on z = 0 and radiates outgoing waves 2 pi i e^{K(z+zeta)} e^{-i K |y-eta|}.
F is analytic in the whole left half-plane (the jump of E1 across the negative real axis is cancelled by
the sgn term), with F' = F - 1/X and the analytic antiderivative

    H(X) = e^X E1(X) + ln X + i pi sgn(Im X) (e^X - 1),       H' = F,   H(0) = -gamma.

So along a straight panel, where X is linear in arc length, the integrals of F and of its gradient are
differences of H and F at the panel ends: no quadrature anywhere (see :mod:`.frank`).

The functions below work on the representative X with Im X >= 0 and use F(conj X) = conj F(X).
e^X E1(X) comes from its power series, evaluated for all frequencies of one section at once as a matrix
product over the series terms (X = K D with D fixed by the geometry), and from ``scipy.special.exp1``
where |X| > ``SERIES_RADIUS``.
"""
from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike
from scipy.special import exp1

from ..core.errors import InputError

EULER_GAMMA = 0.5772156649015329
SERIES_RADIUS = 12.0    # |X| up to which the power series is used (relative accuracy ~1e-12 or better there)
SERIES_TERMS = 64       # 12^64 / (64 * 64!) < 1e-20
MAX_ABS_REAL = 650.0    # e^{-Re X} must stay finite: K * (depth of field point + depth of source) <= this

_N = np.arange(1, SERIES_TERMS + 1)
# S(X) = sum_{n>=1} (-1)^{n+1} X^n / (n n!), so E1(X) = -gamma - ln X + S(X).
_SERIES_COEF = np.array([(-1.0) ** (n + 1) / (int(n) * math.factorial(int(n))) for n in _N])


def _check(x):
    if np.any(x.real > 1e-9 * (1.0 + np.abs(x))):
        raise InputError('free-surface Green function: Re X > 0 (a point above the still-water level)')
    if np.any(x.real < -MAX_ABS_REAL):
        raise InputError(f'free-surface Green function: K*depth exceeds {MAX_ABS_REAL:g} (frequency too high '
                         'for this section depth to evaluate e^X E1(X) in double precision)')


def exp_e1_upper(x: np.ndarray, series: np.ndarray | None = None) -> np.ndarray:
    """e^X E1(X) for X with Re X <= 0 and Im X >= 0 (principal branch, X = -x + i0 on the negative axis).

    Parameters
    ----------
    x : numpy.ndarray
        Complex X, dimensionless.
    series : numpy.ndarray or None
        Optional precomputed S(X) (same shape) for the points with |X| <= SERIES_RADIUS.

    Returns
    -------
    numpy.ndarray
        Complex, the shape of ``x``.
    """
    x = np.asarray(x, dtype=complex)
    _check(x)
    out = np.empty_like(x)
    small = np.abs(x) <= SERIES_RADIUS
    zero = x == 0
    if np.any(small & ~zero):
        xs = x[small & ~zero]
        s = series[small & ~zero] if series is not None else _series(xs)
        out[small & ~zero] = np.exp(xs) * (-EULER_GAMMA - np.log(xs) + s)
    if np.any(~small):
        xl = x[~small]
        out[~small] = np.exp(xl) * exp1(xl)
    out[zero] = np.inf
    return out


def _series(x):
    """S(X) by Horner's rule (any shape)."""
    acc = np.zeros_like(x)
    for c in _SERIES_COEF[::-1]:
        acc = (acc + c) * x
    return acc


def exp_e1(x: np.ndarray) -> np.ndarray:
    """e^X E1(X) for Re X <= 0, either half-plane (conjugate symmetry; X real negative: the +i0 side).

    Parameters
    ----------
    x : numpy.ndarray
        Complex X, dimensionless.

    Returns
    -------
    numpy.ndarray
        Complex, the shape of ``x``.
    """
    x = np.asarray(x, dtype=complex)
    lower = x.imag < 0
    xu = np.where(lower, np.conj(x), x.real + 1j * np.abs(x.imag))
    val = exp_e1_upper(xu)
    return np.where(lower, np.conj(val), val)


def pv_function(x: np.ndarray) -> np.ndarray:
    """F(X) = PV int_0^inf e^{kX/K}/(k-K) dk (dimensionless form), analytic for Re X < 0.

    Parameters
    ----------
    x : numpy.ndarray
        Complex X, dimensionless.

    Returns
    -------
    numpy.ndarray
        Complex F, the shape of ``x``.
    """
    x = np.asarray(x, dtype=complex)
    lower = x.imag < 0
    xu = x.real + 1j * np.abs(x.imag)
    ex = np.exp(xu)
    val = exp_e1_upper(xu) + 1j * np.pi * ex
    return np.where(lower, np.conj(val), val)


def pv_antiderivative(x: np.ndarray) -> np.ndarray:
    """H(X) = e^X E1(X) + ln X + i pi sgn(Im X)(e^X - 1), the analytic antiderivative of F; H(0) = -gamma.

    Parameters
    ----------
    x : numpy.ndarray
        Complex X, dimensionless.

    Returns
    -------
    numpy.ndarray
        Complex H, the shape of ``x``.
    """
    x = np.asarray(x, dtype=complex)
    lower = x.imag < 0
    xu = x.real + 1j * np.abs(x.imag)
    val = _antiderivative_upper(xu, exp_e1_upper(np.where(xu == 0, -1.0, xu)), np.exp(xu))
    return np.where(lower, np.conj(val), val)


def _antiderivative_upper(xu, ee1, ex):
    safe = np.where(xu == 0, 1.0, xu)
    val = ee1 + np.log(safe) + 1j * np.pi * (ex - 1.0)
    return np.where(xu == 0, -EULER_GAMMA, val)


def green(y: ArrayLike, z: ArrayLike, eta: ArrayLike, zeta: ArrayLike, k: float) -> np.ndarray:
    """G(p, q) at field points (y, z) for sources (eta, zeta) (broadcasting), wavenumber K = omega^2/g.

    Parameters
    ----------
    y, z : array_like
        Field points, m.
    eta, zeta : array_like
        Source points, m.
    k : float
        Wavenumber K, 1/m.

    Returns
    -------
    numpy.ndarray
        Complex G, dimensionless, of the broadcast shape.
    """
    y, z, eta, zeta = (np.asarray(a, dtype=float) for a in (y, z, eta, zeta))
    r = np.hypot(y - eta, z - zeta)
    r1 = np.hypot(y - eta, z + zeta)
    x = k * ((z + zeta) + 1j * (y - eta))
    return np.log(r) - np.log(r1) - 2.0 * pv_function(x).real + 2j * np.pi * np.exp(x).real


class WaveTerms:
    """F, H and e^X at X = K_f * D_p for many wavenumbers K_f and fixed geometry D_p (complex lengths, m).

    Returns arrays of shape (len(K),) + D.shape. The series part is a matrix product over the series
    terms, (n_freq x n_terms) @ (n_terms x n_points), and ln X = ln K + ln D; the points with
    |K D| > SERIES_RADIUS are redone with scipy's exp1. D = 0 is not allowed (a collocation point on a
    vertex at the free surface).

    Parameters
    ----------
    d : numpy.ndarray
        The complex lengths D, m.

    Raises
    ------
    InputError
        When D = 0 (a field point coincides with a source point on the free surface).
    """

    def __init__(self, d: np.ndarray) -> None:
        d = np.asarray(d, dtype=complex)
        self.shape = d.shape
        du = (d.real + 1j * np.abs(d.imag)).ravel()
        if np.any(du == 0):
            raise InputError('free-surface Green function: a field point coincides with a source point on '
                             'the free surface')
        _check(du)
        self.sign = np.where(d.imag.ravel() < 0, -1.0, 1.0)
        self.min_real = float(np.min(du.real))
        self.du = du
        self.log_du = np.log(du)
        self.scale = float(np.max(np.abs(du)))
        self.powers = (du / self.scale)[None, :] ** _N[:, None]          # (n_terms, n_points)

    def evaluate(self, k: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """F, H and e^X at X = K D for each wavenumber.

        Parameters
        ----------
        k : array_like
            Wavenumbers K, 1/m.

        Returns
        -------
        tuple of numpy.ndarray
            F, H, e^X, each (len(K),) + D.shape.

        Raises
        ------
        InputError
            When a point lies above the still-water level or K*depth is too large.
        """
        k = np.atleast_1d(np.asarray(k, dtype=float))
        xu = k[:, None] * self.du[None, :]
        if np.max(k) * self.min_real < -MAX_ABS_REAL:
            _check(xu)
        ks = np.minimum(k * self.scale, 1e4)
        coef = _SERIES_COEF[None, :] * (ks[:, None] ** _N[None, :])
        ee1 = coef.astype(complex) @ self.powers                           # S(X)
        ln = np.log(k)[:, None] + self.log_du[None, :]
        ee1 -= ln
        ee1 -= EULER_GAMMA
        ex = np.exp(xu)
        ee1 *= ex                                                          # e^X E1(X)
        big = np.abs(xu) > SERIES_RADIUS
        if np.any(big):
            ee1[big] = ex[big] * exp1(xu[big])
        f = ee1 + 1j * np.pi * ex
        h = ee1 + ln
        h += 1j * np.pi * (ex - 1.0)
        for a in (f, h, ex):
            a.imag *= self.sign
        shape = (len(k),) + self.shape
        return f.reshape(shape), h.reshape(shape), ex.reshape(shape)
