"""Wave spectra, one-sided, in m^2 s/rad over the wave frequency omega in rad/s (SPEC section 10).

* :func:`jonswap` (DNV-RP-C205 section 3.5.5): S(w) = A_gamma S_PM(w) gamma^r,
  r = exp(-(w - wp)^2 / (2 sigma^2 wp^2)), sigma = 0.07 for w <= wp and 0.09 above, wp = 2 pi / Tp, with the
  Pierson-Moskowitz form S_PM(w) = (5/16) Hs^2 wp^4 w^-5 exp(-1.25 (w/wp)^-4). The normalization A_gamma
  is, by default, exact (m0 = Hs^2/16 to round-off, from one quadrature per gamma); ``normalization='dnv'``
  uses DNV's closed form A_gamma = 1 - 0.287 ln(gamma), within 0.33 % of the exact value for
  1 <= gamma <= 5 (1.8 % low at gamma = 7, 7 % at 10: measured, test/test_spectra.py).
* :func:`pierson_moskowitz`: the two-parameter (Hs, Tp) Pierson-Moskowitz / Bretschneider (ITTC, ISSC)
  spectrum, JONSWAP with gamma = 1 (A_gamma = 1 exactly: m0 = Hs^2/16 in closed form).
* :func:`pierson_moskowitz_wind`: the original fully developed sea of Pierson & Moskowitz (1964),
  S = alpha g^2 w^-5 exp(-0.74 (g / (U w))^4), alpha = 8.1e-3, U the wind speed at 19.5 m (m/s); it is the
  Bretschneider form with Hs and Tp given by :func:`pm_wind_sea_state`.

Substituting x = w/wp, int_0^inf x^-5 exp(-1.25 x^-4) dx = 1/5, which is how m0 = Hs^2/16 follows for PM.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike

from .errors import InputError

SIGMA_LOW, SIGMA_HIGH = 0.07, 0.09
GAMMA_RANGE = (1.0, 20.0)          # accepted peak enhancement factors (DNV quotes 1-7 for real seas)
MAX_SIGNIFICANT_HEIGHT_M = 30.0   # above the largest significant wave heights ever measured (~19-20 m)
PM_ALPHA, PM_BETA = 8.1e-3, 0.74


def check_sea(hs: float, tp: float, gamma: float = 1.0) -> tuple[float, float, float]:
    """A validated JONSWAP sea state as floats.

    Parameters
    ----------
    hs : float
        Significant wave height, m, in [0, :data:`MAX_SIGNIFICANT_HEIGHT_M`].
    tp : float
        Peak period, s (> 0).
    gamma : float
        Peak enhancement, in :data:`GAMMA_RANGE`.

    Returns
    -------
    hs, tp, gamma : float
        The values (m, s, dimensionless).

    Raises
    ------
    InputError
        Naming the bad value (InputError is a ValueError).
    """
    hs, tp, gamma = float(hs), float(tp), float(gamma)
    if not (math.isfinite(hs) and 0 <= hs <= MAX_SIGNIFICANT_HEIGHT_M):
        raise InputError(f'significant wave height Hs must be a finite number in [0, {MAX_SIGNIFICANT_HEIGHT_M:g}] m '
                         f'(above the largest ever measured), got {hs!r}')
    if not (math.isfinite(tp) and tp > 0):
        raise InputError(f'peak period Tp must be a finite number > 0 s, got {tp!r}')
    if not (math.isfinite(gamma) and GAMMA_RANGE[0] <= gamma <= GAMMA_RANGE[1]):
        raise InputError(f'JONSWAP peak enhancement gamma must be in [{GAMMA_RANGE[0]:g}, {GAMMA_RANGE[1]:g}], '
                         f'got {gamma!r}')
    return hs, tp, gamma


def jonswap_shape(x: ArrayLike, gamma: float) -> np.ndarray:
    """Unnormalized JONSWAP shape in x = w/wp: x^-5 exp(-1.25 x^-4) gamma^r(x) (0 at x <= 0).

    Parameters
    ----------
    x : array_like
        Frequency over the peak frequency, dimensionless.
    gamma : float
        Peak enhancement.

    Returns
    -------
    numpy.ndarray
        The shape, dimensionless, shape of ``x``.
    """
    x = np.asarray(x, dtype=float)
    out = np.zeros_like(x)
    pos = x > 0
    xp = x[pos]
    sigma = np.where(xp <= 1.0, SIGMA_LOW, SIGMA_HIGH)
    with np.errstate(over='ignore', under='ignore', invalid='ignore'):
        r = np.exp(-(xp - 1.0) ** 2 / (2.0 * sigma ** 2))
        v = xp ** -5 * np.exp(-1.25 * xp ** -4) * gamma ** r
    out[pos] = np.where(np.isnan(v), 0.0, v)        # inf * 0 far below the peak (x^-4 beyond the float range): 0
    return out


def _shape_at(x, gamma):
    """:func:`jonswap_shape` at one x (a float), for the quadratures below: the same expression in Python
    floats, 20-30 x cheaper per call than a one-element array (an estimate integrates it ~15,000 times).
    """
    if x <= 0.0:
        return 0.0
    sigma = SIGMA_LOW if x <= 1.0 else SIGMA_HIGH
    r = math.exp(-(x - 1.0) ** 2 / (2.0 * sigma ** 2))
    try:
        return x ** -5 * math.exp(-1.25 * x ** -4) * gamma ** r
    except OverflowError:            # x ** -5 beyond a float where the exponential is 0 anyway
        return 0.0


@lru_cache(maxsize=256)
def shape_integral(gamma: float) -> float:
    """I(gamma) = int_0^inf x^-5 exp(-1.25 x^-4) gamma^r(x) dx (1/5 at gamma = 1), by adaptive quadrature.

    Parameters
    ----------
    gamma : float
        Peak enhancement.

    Returns
    -------
    float
        The integral, dimensionless (cached per gamma).
    """
    gamma = float(gamma)
    if gamma == 1.0:
        return 0.2
    from scipy.integrate import quad  # here, not at import: scipy.integrate costs the node's start-up ~0.1 s
    f = lambda x: _shape_at(x, gamma)      # noqa: E731
    parts = [quad(f, a, b, limit=200, epsabs=0, epsrel=1e-12)[0]
             for a, b in ((0.0, 0.5), (0.5, 1.0), (1.0, 1.5), (1.5, 3.0))]
    parts.append(quad(f, 3.0, np.inf, limit=200, epsabs=0, epsrel=1e-12)[0])
    return float(sum(parts))


def jonswap_normalization(gamma: float, normalization: str = 'exact') -> float:
    """The JONSWAP normalization A_gamma.

    Parameters
    ----------
    gamma : float
        Peak enhancement.
    normalization : str
        ``'exact'`` makes m0 = Hs^2/16 (1 / (5 I(gamma))); ``'dnv'`` is 1 - 0.287 ln(gamma).

    Returns
    -------
    float
        A_gamma, dimensionless.

    Raises
    ------
    InputError
        For another normalization.
    """
    if normalization == 'exact':
        return 1.0 / (5.0 * shape_integral(float(gamma)))
    if normalization == 'dnv':
        return 1.0 - 0.287 * math.log(float(gamma))
    raise InputError(f"normalization must be 'exact' or 'dnv', not {normalization!r}")


def jonswap(omega: ArrayLike, hs: float, tp: float, gamma: float = 3.3, normalization: str = 'exact') -> np.ndarray:
    """JONSWAP spectrum S(omega) (0 at omega <= 0).

    Parameters
    ----------
    omega : array_like
        Wave frequency, rad/s.
    hs : float
        Significant wave height, m.
    tp : float
        Peak period, s.
    gamma : float
        Peak enhancement (1: Pierson-Moskowitz).
    normalization : str
        'exact' or 'dnv' (:func:`jonswap_normalization`).

    Returns
    -------
    numpy.ndarray
        S, m^2 s/rad, shape of ``omega``.

    Raises
    ------
    InputError
        For a bad sea state (:func:`check_sea`) or normalization.
    """
    hs, tp, gamma = check_sea(hs, tp, gamma)
    wp = 2.0 * math.pi / tp
    x = np.asarray(omega, dtype=float) / wp
    return jonswap_normalization(gamma, normalization) * (5.0 / 16.0) * hs ** 2 / wp * jonswap_shape(x, gamma)


def pierson_moskowitz(omega: ArrayLike, hs: float, tp: float) -> np.ndarray:
    """Two-parameter Pierson-Moskowitz (Bretschneider) spectrum: JONSWAP with gamma = 1.

    Parameters
    ----------
    omega : array_like
        Wave frequency, rad/s.
    hs : float
        Significant wave height, m.
    tp : float
        Peak period, s.

    Returns
    -------
    numpy.ndarray
        S, m^2 s/rad.

    Raises
    ------
    InputError
        For a bad sea state.
    """
    return jonswap(omega, hs, tp, 1.0)


def pm_wind_sea_state(wind_speed: float) -> tuple[float, float]:
    """The fully developed Pierson-Moskowitz sea of a wind speed U19.5 (g = 9.81 m/s^2).

    Parameters
    ----------
    wind_speed : float
        Wind speed at 19.5 m, m/s (> 0).

    Returns
    -------
    hs : float
        Significant wave height, m.
    tp : float
        Peak period, s.

    Raises
    ------
    InputError
        When the wind speed is not a finite number > 0.
    """
    u = float(wind_speed)
    if not (math.isfinite(u) and u > 0):
        raise InputError(f'wind speed must be a finite number > 0 m/s, got {wind_speed!r}')
    w0 = 9.81 / u
    hs = 4.0 * math.sqrt(PM_ALPHA * 9.81 ** 2 / (4.0 * PM_BETA * w0 ** 4))
    wp = w0 * (4.0 * PM_BETA / 5.0) ** 0.25
    return hs, 2.0 * math.pi / wp


def pierson_moskowitz_wind(omega: ArrayLike, wind_speed: float, g: float = 9.81) -> np.ndarray:
    """The original one-parameter Pierson-Moskowitz spectrum for a wind speed U19.5.

    Parameters
    ----------
    omega : array_like
        Wave frequency, rad/s.
    wind_speed : float
        Wind speed at 19.5 m, m/s.
    g : float
        Acceleration of gravity, m/s^2.

    Returns
    -------
    numpy.ndarray
        S, m^2 s/rad (0 at omega <= 0).
    """
    w = np.asarray(omega, dtype=float)
    w0 = g / float(wind_speed)
    out = np.zeros_like(w)
    pos = w > 0
    with np.errstate(over='ignore', under='ignore'):
        out[pos] = PM_ALPHA * g ** 2 * w[pos] ** -5 * np.exp(-PM_BETA * (w0 / w[pos]) ** 4)
    return out


def jonswap_cumulative(omega: ArrayLike, tp: float, gamma: float = 3.3) -> np.ndarray:
    """Fraction of the JONSWAP (exact normalization) m0 below ``omega``.

    Exact for gamma = 1: exp(-1.25 (omega/wp)^-4); for gamma > 1 by quadrature of the shape.

    Parameters
    ----------
    omega : array_like
        Wave frequency, rad/s.
    tp : float
        Peak period, s.
    gamma : float
        Peak enhancement.

    Returns
    -------
    numpy.ndarray
        The fraction, shape of ``omega``.
    """
    wp = 2.0 * math.pi / float(tp)
    x = np.atleast_1d(np.asarray(omega, dtype=float)) / wp
    if float(gamma) == 1.0:
        with np.errstate(divide='ignore', over='ignore'):
            out = np.where(x > 0, np.exp(-1.25 / np.where(x > 0, x, 1.0) ** 4), 0.0)
        return out.reshape(np.shape(omega))
    from scipy.integrate import quad  # here, not at import (as in shape_integral)
    f = lambda s: _shape_at(s, float(gamma))      # noqa: E731
    total = shape_integral(float(gamma))
    out = np.array([0.0 if xi <= 0 else quad(f, 0.0, xi, limit=200, epsabs=0, epsrel=1e-10)[0] / total
                    for xi in x])
    return out.reshape(np.shape(omega))
