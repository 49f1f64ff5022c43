"""The paper's closed-form solutions (Appendix, Eqs. A.2-A.8) for constant forcing u = [D4 f4, D6 f6].

Each form applies to a *family* of term sets, recognised from the terms a group keeps (never from its label):

=========  ==========================================  =========================================
family     kept terms                                  paper
=========  ==========================================  =========================================
``A.2``    a subset of {a46, b46}                      Eq. (36) (b46 = 0), Eq. (37): Case A I, II
``A.3``    b66 and a subset of {a46, b46}              Eq. (38): Case A III; a46 = 0: Case A IV
``A.5``    c44 and a subset of {a46, b46}              Eq. (40): Case B I
``A.7``    c44, b66, optionally b44, subset {a46,b46}  Eq. (41) (b44 = 0), Eq. (42): Case B II, III
=========  ==========================================  =========================================

Yaw coupled back to roll (a64 or b64 kept: Eq. 39 as printed, Eq. 43, Case C) has no closed form here; use
:func:`rollyaw_ros.core.timedomain.simulate`. Every form below was re-derived (docs/groups.md); the velocities
are the exact time derivatives. (A.7) is written with a complex Omega so it also covers 4 c44 < b44^2.
"""
from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike

from .errors import InputError
from .groups import ReducedModel
from .timedomain import Forcing, Trajectory, initial_state

_ROLL_FREE = {'a46', 'b46'}


def family(terms: Iterable[str]) -> str | None:
    """The Appendix form ('A.2', 'A.3', 'A.5', 'A.7') that solves a term set, or None.

    Parameters
    ----------
    terms : iterable of str
        The normalized terms a group keeps (names of :data:`rollyaw_ros.core.groups.TERMS`).

    Returns
    -------
    str or None
        The family's equation label, None when no closed form covers the set.
    """
    t = set(terms)
    if t & {'a64', 'b64'}:
        return None
    rest = t - _ROLL_FREE
    if 'c44' not in t:
        return {frozenset(): 'A.2', frozenset({'b66'}): 'A.3'}.get(frozenset(rest))
    if 'b66' not in t:
        return 'A.5' if rest == {'c44'} else None
    return 'A.7' if rest <= {'c44', 'b66', 'b44'} else None


def closed_form(model: ReducedModel, t: ArrayLike, x0: str | int | ArrayLike, u: ArrayLike) -> np.ndarray:
    """The Appendix solution of a reduced model under constant forcing, at times ``t``.

    Parameters
    ----------
    model : ReducedModel
        The group's reduced model; its kept terms select the family.
    t : array_like
        Times, s.
    x0 : str, int or array_like
        Initial state [p0, p1, q0, q1] (rad, rad/s, rad, rad/s), or '1' / '2' (:func:`initial_state`).
    u : array_like
        [D f4, D f6], rad/s^2 (real constants; an imaginary part is ignored).

    Returns
    -------
    numpy.ndarray
        States, shape t.shape + (4,): [X4 rad, X4' rad/s, X6 rad, X6' rad/s].

    Raises
    ------
    InputError
        When the model's terms have no closed form, or (A.7) is critically damped (4 c44 = b44^2).
    """
    name = family(model.terms)
    if name is None:
        raise InputError(f'no closed form for the terms {", ".join(model.terms) or "(none)"}: the Appendix '
                         'covers Eqs. (36)-(38), (40)-(42) only (use the numeric solver)')
    k = model.coefficients
    a46, b46, b66, b44, c44 = k['a46'], k['b46'], k['b66'], k['b44'], k['c44']
    p0, p1, q0, q1 = initial_state(x0)
    u4, u6 = (float(v) for v in np.real(u))
    t = np.asarray(t, dtype=float)
    if name in ('A.2', 'A.5'):                                        # yaw: X6'' = u6
        x6 = 0.5 * u6 * t ** 2 + q1 * t + q0
        v6 = u6 * t + q1
    else:                                                             # yaw: X6'' + b66 X6' = u6, (A.3)
        c4 = (u6 / b66 - q1) / b66
        e = np.exp(-b66 * t)
        x6 = (q0 - c4) + c4 * e + (u6 / b66) * t
        v6 = u6 / b66 - b66 * c4 * e
    if name == 'A.2':                                                 # (A.2)
        kk = u4 - a46 * u6 - b46 * q1
        x4 = -b46 * u6 * t ** 3 / 6.0 + 0.5 * kk * t ** 2 + p1 * t + p0
        v4 = -0.5 * b46 * u6 * t ** 2 + kk * t + p1
    elif name == 'A.3':                                               # (A.3), (A.4)
        r = b46 / b66 - a46
        c1 = p1 + (b46 - a46 * b66) * c4
        c2 = p0 + (a46 - b46 / b66) * c4
        acc = u4 - b46 * u6 / b66
        x4 = r * c4 * e + 0.5 * acc * t ** 2 + c1 * t + c2
        v4 = -b66 * r * c4 * e + acc * t + c1
    elif name == 'A.5':                                               # (A.5), (A.6)
        s = np.sqrt(c44)
        kk = u4 - a46 * u6 - b46 * q1
        c1 = p0 - kk / c44
        c2 = (p1 + b46 * u6 / c44) / s
        x4 = c1 * np.cos(s * t) + c2 * np.sin(s * t) - (b46 * u6 / c44) * t + kk / c44
        v4 = -s * c1 * np.sin(s * t) + s * c2 * np.cos(s * t) - b46 * u6 / c44
    else:                                                             # (A.7), (A.8)
        disc = 4.0 * c44 - b44 ** 2
        if abs(disc) <= 1e-12 * max(1.0, 4.0 * c44):
            raise InputError('critically damped roll (4 c44 = b44^2): (A.7) is singular; use the numeric solver')
        om = 0.5 * np.sqrt(complex(disc))
        g = (b46 * b66 - a46 * b66 ** 2) * c4 / (b66 ** 2 - b44 * b66 + c44)
        xs = u4 / c44 - b46 * u6 / (b66 * c44)
        c1 = p0 - g - xs
        c2 = (p1 + 0.5 * b44 * c1 + b66 * g) / om
        env = np.exp(-0.5 * b44 * t)
        cos, sin = np.cos(om * t), np.sin(om * t)
        x4 = (env * (c1 * cos + c2 * sin)).real + g * e + xs
        v4 = (env * ((om * c2 - 0.5 * b44 * c1) * cos - (om * c1 + 0.5 * b44 * c2) * sin)).real - b66 * g * e
    return np.stack([x4, v4, x6, v6], axis=-1)


def solve_closed(model: ReducedModel, t: ArrayLike, x0: str | int | ArrayLike, forcing: Forcing) -> Trajectory:
    """The closed-form :class:`~rollyaw_ros.core.timedomain.Trajectory` of a model (constant forcing only).

    Parameters
    ----------
    model : ReducedModel
        The group's reduced model.
    t : array_like
        Times, s.
    x0 : str, int or array_like
        Initial state, as :func:`closed_form` takes it.
    forcing : Forcing
        'constant' or 'none' forcing (:func:`~rollyaw_ros.core.timedomain.make_forcing`).

    Returns
    -------
    Trajectory
        The states at ``t``, ``method`` 'closed (A.n)'.

    Raises
    ------
    InputError
        For harmonic forcing, or when :func:`closed_form` refuses the model.
    """
    if forcing.kind not in ('constant', 'none'):
        raise InputError("the Appendix closed forms hold D f constant: use --forcing constant or the "
                         "numeric solver")
    u = forcing.g.real if forcing.kind == 'constant' else np.zeros(2)
    x = closed_form(model, t, x0, u)
    return Trajectory(t=np.asarray(t, dtype=float), x=x, method=f'closed ({family(model.terms)})',
                      forcing=forcing.kind)
