"""Autoregressive models: Burg's fit and the iterated forecast of an autoregression.

Shared by the measured response spectrum (:mod:`rollyaw_ros.identification.measured_response`, the AR spectrum)
and the online predictor (:mod:`rollyaw_ros.estimation.linear_predictor`, the iterated forecast). Burg's method
(Burg 1967; Kay & Marple 1981) chooses each reflection coefficient to minimize the forward and backward prediction
errors together, so the model is stable (every reflection coefficient within +-1) on any record and keeps a narrow
spectral peak that the biased autocovariance of Yule-Walker smears.

Units: the series' own; the coefficients are dimensionless.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike


def burg(x: ArrayLike, order: int) -> tuple[np.ndarray, float]:
    """Burg's autoregressive model (a, e) of the zero-mean series ``x``.

    a (order + 1,), a[0] = 1, with x_n + sum a_k x_(n-k) = e_n, and the innovation variance e.

    Parameters
    ----------
    x : array_like
        The zero-mean series, shape (n,), any unit.
    order : int
        The model order (fewer when the series is shorter).

    Returns
    -------
    a : numpy.ndarray
        The AR coefficients, shape (order + 1,), a[0] = 1, dimensionless.
    e : float
        The innovation variance, units of x^2.
    """
    x = np.asarray(x, dtype=float)
    f, b = x[1:].copy(), x[:-1].copy()
    a = np.array([1.0])
    e = float(x @ x) / x.size
    for _ in range(int(order)):
        den = f @ f + b @ b
        k = -2.0 * (f @ b) / den if den > 0 else 0.0
        ext = np.concatenate([a, [0.0]])
        a = ext + k * ext[::-1]
        e *= 1.0 - k * k
        f, b = (f + k * b)[1:], (b + k * f)[:-1]
        if f.size == 0:
            break
    return a, e


def iterated_coefficients(a: np.ndarray, steps: int) -> np.ndarray:
    """The autoregression ``a`` iterated: its forecast's coefficients on the last m values (newest first), 0..H ahead.

    With ``a`` from :func:`burg` (a[0] = 1, x_n + sum_k a_k x_(n-k) = e_n), the k-step forecast is
    x^(n + k) = c_k . (x_n, x_(n-1), ..., x_(n-m+1)), c_0 the first unit vector.

    Parameters
    ----------
    a : numpy.ndarray
        AR coefficients, shape (m + 1,), a[0] = 1, dimensionless.
    steps : int
        Steps ahead H.

    Returns
    -------
    numpy.ndarray
        (m, H + 1), dimensionless; column 0 the identity (the newest value).
    """
    m = a.size - 1
    companion = np.zeros((m, m))
    companion[0] = -np.asarray(a[1:], dtype=float)
    companion[1:, :-1] = np.eye(m - 1)
    rows = np.empty((steps + 1, m))
    rows[0] = np.eye(m)[0]
    for k in range(steps):
        rows[k + 1] = rows[k] @ companion
    return rows.T
