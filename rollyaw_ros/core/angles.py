"""Angle helpers: the project's one wrapping convention.

Every wrapped angle in the package is in [-pi, pi) (radians): ``wrap_angle(pi) == -pi``. Use
:func:`wrap_angle` rather than ``math.remainder`` (which returns [-pi, pi] with ties to even) or an inline
modulo, so that the filter, the node and the simulators agree to the last bit.
"""
from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

TWO_PI = 2.0 * math.pi


def wrap_angle(a: ArrayLike) -> float | np.ndarray:
    """Angles wrapped to [-pi, pi), the project's one convention (``wrap_angle(pi) == -pi``).

    Parameters
    ----------
    a : array_like
        Angle(s), rad.

    Returns
    -------
    float or numpy.ndarray
        The wrapped angle(s), rad: a float for a scalar (or 0-d) input, else an array of the input's shape.
    """
    out = (np.asarray(a, dtype=float) + math.pi) % TWO_PI - math.pi
    return float(out) if out.ndim == 0 else out


def unwrap_near(angle: ArrayLike, reference: ArrayLike) -> float | np.ndarray:
    """The angle equal to ``angle`` modulo 2 pi that is nearest to ``reference``.

    Parameters
    ----------
    angle, reference : array_like
        Angles, rad (broadcast together).

    Returns
    -------
    float or numpy.ndarray
        reference + the wrapped difference, in [reference - pi, reference + pi), rad.
    """
    return reference + wrap_angle(angle - reference)
