"""Lewis forms, the geometry: the conformal map of the unit circle onto a ship-like section (Lewis 1929).

A Lewis form is the image of the unit circle under w(zeta) = M (zeta + a1/zeta + a3/zeta^3), w = y + i d
(y to port, d = -z the depth). On zeta = e^{i theta}, theta = 0 is the port waterline, pi/2 the keel:

    y = M [(1 + a1) cos theta + a3 cos 3 theta],    -z = M [(1 - a1) sin theta - a3 sin 3 theta]

so B/2 = M (1 + a1 + a3), T = M (1 - a1 + a3), and the area coefficient is
sigma = A/(B T) = pi (1 - a1^2 - 3 a3^2) / (4 (1 + a3)^2 - 4 a1^2)  (Journee & Massie, Offshore
Hydromechanics, sec. 3.2). :func:`lewis_parameters` inverts that for (B, T, sigma).

Shared by the hull geometry (:mod:`.hull`), Ikeda's viscous roll damping (:mod:`.viscous_estimates`) and the
multipole solver of :mod:`rollyaw_ros.strip.lewis`; it holds no hydrodynamics.
"""
from __future__ import annotations

import math

import numpy as np

from .errors import InputError


class LewisError(InputError):
    """(B, T, sigma) outside the range of Lewis forms, or a map that is not one-to-one."""


def lewis_parameters(beam: float, draught: float, sigma: float) -> tuple[float, float, float]:
    """The Lewis form with beam B, draught T and sectional area coefficient sigma.

    Parameters
    ----------
    beam : float
        Beam B, m (> 0).
    draught : float
        Draught T, m (> 0).
    sigma : float
        Area coefficient A / (B T), in (0, 1.5).

    Returns
    -------
    a1, a3 : float
        Lewis coefficients, dimensionless.
    M : float
        Scale factor, m.

    Raises
    ------
    LewisError
        For a beam or draught <= 0, sigma outside (0, 1.5), or no Lewis form with these proportions.
    """
    if not (beam > 0 and draught > 0):
        raise LewisError(f'Lewis section needs beam > 0 and draught > 0 (got B={beam:g} m, T={draught:g} m)')
    if not 0 < sigma < 1.5:
        raise LewisError(f'Lewis area coefficient must be in (0, 1.5) (got {sigma:g})')
    h0 = beam / (2.0 * draught)
    c1 = (3.0 + 4.0 * sigma / math.pi) + (1.0 - 4.0 * sigma / math.pi) * ((h0 - 1.0) / (h0 + 1.0)) ** 2
    disc = 9.0 - 2.0 * c1
    if disc < 0:
        raise LewisError(f'no Lewis form with B/T = {beam / draught:.3g} and sigma = {sigma:.3g} '
                         '(area coefficient too large)')
    a3 = (-c1 + 3.0 + math.sqrt(disc)) / c1
    a1 = (h0 - 1.0) * (a3 + 1.0) / (h0 + 1.0)
    m = beam / (2.0 * (1.0 + a1 + a3))
    check_lewis(a1, a3, f'B/T = {beam / draught:.3g}, sigma = {sigma:.3g}')
    return a1, a3, m


def check_lewis(a1: float, a3: float, what: str = '') -> None:
    """Check that w(zeta) is one-to-one outside the unit circle and the half contour stays on the port side.

    Parameters
    ----------
    a1, a3 : float
        Lewis coefficients, dimensionless.
    what : str
        The form's description in the message.

    Raises
    ------
    LewisError
        When w'(zeta) = 0 outside the unit circle (the contour loops), or the half contour crosses the
        centreline or rises above the waterline.
    """
    roots = np.roots([1.0, -a1, -3.0 * a3])              # zeta^2 where w'(zeta) = 0
    if np.any(np.abs(roots) >= 1.0 - 1e-9):
        raise LewisError(f'Lewis form {what} (a1 = {a1:.4g}, a3 = {a3:.4g}) is not conformal outside the '
                         'unit circle: its contour loops (outside the range of Lewis forms)')
    th = np.linspace(0.0, np.pi / 2, 721)
    y = (1 + a1) * np.cos(th) + a3 * np.cos(3 * th)
    d = (1 - a1) * np.sin(th) - a3 * np.sin(3 * th)
    if np.any(y[:-1] < -1e-12) or np.any(d[1:] < -1e-12):
        raise LewisError(f'Lewis form {what} (a1 = {a1:.4g}, a3 = {a3:.4g}) crosses the centreline or '
                         'rises above the waterline')


def lewis_area(a1: float, a3: float, m: float) -> float:
    """Full-section area of a Lewis form.

    Parameters
    ----------
    a1, a3 : float
        Lewis coefficients, dimensionless.
    m : float
        Scale factor M, m.

    Returns
    -------
    float
        The area, m^2.
    """
    return 0.5 * math.pi * m * m * (1.0 - a1 * a1 - 3.0 * a3 * a3)


def lewis_contour(a1: float, a3: float, m: float, n: int = 64) -> tuple[np.ndarray, np.ndarray]:
    """The port half contour of a Lewis form, keel -> waterline, n + 1 points uniform in theta.

    Parameters
    ----------
    a1, a3 : float
        Lewis coefficients, dimensionless.
    m : float
        Scale factor M, m.
    n : int
        Number of intervals.

    Returns
    -------
    y, z : numpy.ndarray
        The contour, m.
    """
    th = np.linspace(np.pi / 2, 0.0, n + 1)
    y = m * ((1 + a1) * np.cos(th) + a3 * np.cos(3 * th))
    z = -m * ((1 - a1) * np.sin(th) - a3 * np.sin(3 * th))
    y[0], z[-1] = 0.0, 0.0
    return y, z
