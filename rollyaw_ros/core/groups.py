"""Normalized coefficients, the paper's Cases A/B/C, frequency groups and reduced models (SPEC section 6).

Eq. (35) divides the roll row of the equations of motion by m44 = I44 + A44 and the yaw row by
m66 = I66 + A66. A normalized coefficient is *present* in a case when its magnitude exceeds the case's
threshold (Case A 1.0, B 0.1, C 0.01, or any value); the exciting terms f4, f6 are always kept. Frequencies
that keep the same set of terms form a *group*; groups are derived from the coefficients, never listed by
hand, so another vessel gets its own groups.

The reduced model of a group is the linear system, on the state x = [X4, dX4/dt, X6, dX6/dt],

    [1    a46] [X4'']   [b44 b46] [X4']   [c44 0] [X4]   [D f4(t)]
    [a64  1  ] [X6''] + [b64 b66] [X6'] + [0   0] [X6] = [D f6(t)]      (Eqs. 33-34, absent terms zero)

written as dx/dt = A x + Bu u, with u = [D f4(t), D f6(t)] and the 2x2 inertia matrix solved exactly.
"""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from scipy.linalg import schur, solve_sylvester

from .errors import InputError
from .vessel import Coefficients, Vessel

CASE_THRESHOLDS = {'A': 1.0, 'B': 0.1, 'C': 0.01}
# The normalized terms that classification may drop, in the paper's Table 3 column order.
TERMS = ('b44', 'c44', 'a46', 'b46', 'a64', 'b64', 'b66')
ZERO_EIG = 1e-9   # relative: |eigenvalue| <= ZERO_EIG * max|A_ij| counts as zero (see zero_tolerance)
ROMAN = ('I', 'II', 'III', 'IV', 'V', 'VI', 'VII', 'VIII', 'IX', 'X', 'XI', 'XII')


@dataclass(frozen=True)
class Normalized:
    """Eq. (35) at each wave frequency: the coefficients divided by m44 (roll row) and m66 (yaw row).

    Attributes
    ----------
    omega : numpy.ndarray
        Wave frequencies, rad/s.
    b44, b46, b64, b66 : numpy.ndarray
        Normalized damping, 1/s.
    c44 : numpy.ndarray
        Normalized roll restoring, 1/s^2.
    a46, a64 : numpy.ndarray
        Normalized inertia coupling, dimensionless.
    f4, f6 : numpy.ndarray
        Normalized exciting moments, complex, rad/s^2 per m of wave amplitude.
    """

    omega: np.ndarray
    b44: np.ndarray
    c44: np.ndarray
    a46: np.ndarray
    b46: np.ndarray
    a64: np.ndarray
    b64: np.ndarray
    b66: np.ndarray
    f4: np.ndarray
    f6: np.ndarray

    def at(self, i: int) -> dict[str, float | complex]:
        """The normalized coefficients at one frequency.

        Parameters
        ----------
        i : int
            Index of the frequency in ``omega``.

        Returns
        -------
        dict
            ``omega``, the :data:`TERMS` and ``f4``, ``f6`` at that frequency, scalars in the units above.
        """
        return {name: getattr(self, name)[i] for name in ('omega', *TERMS, 'f4', 'f6')}


def normalize(coef: Coefficients) -> Normalized:
    """The :class:`Normalized` coefficients of Eq. (35).

    Parameters
    ----------
    coef : Coefficients
        Coefficients at the wave frequencies, SI (:class:`~rollyaw_ros.core.vessel.Coefficients`).

    Returns
    -------
    Normalized
        The coefficients divided by m44 (roll row) and m66 (yaw row), arrays over ``coef.omega``.
    """
    m44, m66, m46 = coef.m44, coef.m66, coef.m46
    arr = np.broadcast_to
    shape = np.shape(m44)
    return Normalized(
        omega=np.asarray(coef.omega, dtype=float), b44=coef.B44 / m44, c44=coef.C44 / m44 + np.zeros(shape),
        a46=m46 / m44, b46=coef.B46 / m44, a64=m46 / m66, b64=coef.B46 / m66, b66=coef.B66 / m66,
        f4=arr(coef.F4 / m44, shape).copy(), f6=arr(coef.F6 / m66, shape).copy())


def threshold_of(case: str | None = None, threshold: float | None = None) -> float:
    """The classification threshold of a case letter (A, B, C), 'full' (0: keep everything) or a value.

    Parameters
    ----------
    case : str, optional
        'A' (1.0), 'B' (0.1), 'C' (0.01) or 'full' (0), any case.
    threshold : float, optional
        A threshold on the normalized coefficients (>= 0; their units: 1/s, 1/s^2 or none); not with ``case``.

    Returns
    -------
    float
        The threshold.

    Raises
    ------
    InputError
        For both or neither given, an unknown case, or a threshold that is negative or not finite.
    """
    if threshold is not None:
        if case is not None:
            raise InputError('give a case or a threshold, not both')
        threshold = float(threshold)
        if not np.isfinite(threshold) or threshold < 0:
            raise InputError(f'threshold must be a finite number >= 0, got {threshold!r}')
        return threshold
    if case is None:
        raise InputError('give a case (A, B, C or full) or a threshold')
    key = str(case).strip()
    if key.lower() == 'full':
        return 0.0
    if key.upper() not in CASE_THRESHOLDS:
        raise InputError(f"unknown case {case!r}: expected A, B, C, full, or a numeric threshold")
    return CASE_THRESHOLDS[key.upper()]


def present_terms(norm: Normalized, threshold: float) -> dict[str, np.ndarray]:
    """Which terms are present at each frequency: |value| > threshold.

    Parameters
    ----------
    norm : Normalized
        The normalized coefficients.
    threshold : float
        The classification threshold.

    Returns
    -------
    dict of str to numpy.ndarray
        Term -> boolean mask over ``norm.omega``.
    """
    return {t: np.abs(getattr(norm, t)) > threshold for t in TERMS}


@dataclass(frozen=True)
class Group:
    """The wave frequencies that keep one set of terms.

    Attributes
    ----------
    label : str
        'I', 'II', ... in order of the lowest frequency that has the term set.
    terms : tuple
        The present terms, in :data:`TERMS` order.
    omega : numpy.ndarray
        Wave frequencies of the group, rad/s.
    """

    label: str            # 'I', 'II', ... in order of the lowest frequency that has the term set
    terms: tuple          # present terms, in TERMS order
    omega: np.ndarray     # wave frequencies of the group, rad/s


def classify(norm: Normalized, threshold: float) -> tuple[list[str], list[Group]]:
    """The frequency groups of a classification threshold.

    Parameters
    ----------
    norm : Normalized
        The normalized coefficients.
    threshold : float
        The classification threshold (:func:`threshold_of`).

    Returns
    -------
    labels : list of str
        The group label of each frequency of ``norm.omega``.
    groups : list of Group
        The groups, in the order of their lowest frequency.
    """
    mask = present_terms(norm, threshold)
    sets = [tuple(t for t in TERMS if mask[t][i]) for i in range(norm.omega.size)]
    labels, order = {}, []
    for s in sets:
        if s not in labels:
            labels[s] = ROMAN[len(order)] if len(order) < len(ROMAN) else str(len(order) + 1)
            order.append(s)
    groups = [Group(label=labels[s], terms=s, omega=norm.omega[[x == s for x in sets]]) for s in order]
    return [labels[s] for s in sets], groups


def equations(terms: Iterable[str]) -> tuple[str, str]:
    """The reduced equations of a term set, written as in the paper (Eqs. 36-43).

    Parameters
    ----------
    terms : iterable of str
        The present terms.

    Returns
    -------
    roll, yaw : str
        The roll and yaw equations.
    """
    t = set(terms)
    roll = ['X4\'\'']
    roll += [s for name, s in (('b44', "b44 X4'"), ('c44', 'c44 X4'), ('a46', "a46 X6''"), ('b46', "b46 X6'"))
             if name in t]
    yaw = [s for name, s in (('a64', "a64 X4''"), ('b64', "b64 X4'")) if name in t] + ["X6''"]
    yaw += ["b66 X6'"] if 'b66' in t else []
    return ' + '.join(roll) + ' = D4 f4', ' + '.join(yaw) + ' = D6 f6'


@dataclass(frozen=True)
class ReducedModel:
    """The state-space form of one frequency's reduced model (see the module docstring).

    ``A`` and ``Bu`` act on x = [X4 (rad), X4' (rad/s), X6 (rad), X6' (rad/s)] and u = [D f4(t), D f6(t)]
    (rad/s^2).

    Attributes
    ----------
    omega : float
        Wave frequency the coefficients were taken at, rad/s.
    threshold : float
        The classification threshold.
    terms : tuple
        The present terms, in :data:`TERMS` order.
    coefficients : dict
        The kept normalized values by term (absent ones 0), units as :class:`Normalized`.
    f4, f6 : complex
        Normalized exciting moments, rad/s^2 per m of wave amplitude.
    A : numpy.ndarray
        System matrix (4, 4), 1/s.
    Bu : numpy.ndarray
        Input matrix (4, 2).
    """

    omega: float
    threshold: float
    terms: tuple
    coefficients: dict
    f4: complex
    f6: complex
    A: np.ndarray
    Bu: np.ndarray

    @property
    def eigenvalues(self) -> np.ndarray:
        """The eigenvalues of ``A``, complex, 1/s."""
        return np.linalg.eigvals(self.A)

    @property
    def growth_rate(self) -> float:
        """Largest real part (1/s) among the non-zero eigenvalues: < 0 transients decay (time constant
        -1/growth_rate), > 0 they grow; NaN when every eigenvalue is zero (pure integrator chains).
        """
        ev = self.eigenvalues
        nonzero = ev[np.abs(ev) > zero_tolerance(self.A)]
        return float(np.max(nonzero.real)) if nonzero.size else float('nan')

    def drift_orders(self) -> dict[str, int]:
        """The polynomial growth orders of roll and yaw under constant forcing (:func:`drift_orders`).

        Derived from the Jordan structure of the zero eigenvalue of the system augmented with the constant input.

        Returns
        -------
        dict of str to int
            {'X4': d4, 'X6': d6}: under constant forcing and generic initial conditions X_k grows like t^d_k
            (0: stays bounded).
        """
        return drift_orders(self.A, self.Bu @ np.ones(2))

    def character(self) -> list[str]:
        """Plain-language facts about the model, derived from its terms and eigenvalues.

        Returns
        -------
        list of str
            Restoring, growth under constant forcing, free oscillations and their damping, zero modes and
            stability, one fact per item.
        """
        t = set(self.terms)
        facts = []
        if 'c44' not in t:
            facts.append('no roll restoring (c44 absent): roll drifts without bound under constant forcing')
        else:
            facts.append(f'roll restoring c44 = {self.coefficients["c44"]:.4g} 1/s^2 '
                         f'(uncoupled roll frequency {np.sqrt(self.coefficients["c44"]):.4g} rad/s)')
        facts.append('yaw has no restoring (C66 = 0): the heading keeps any offset; a constant yaw moment '
                     'makes it drift')
        if 'b66' not in t:
            facts.append('no yaw damping (b66 absent): a constant yaw moment accelerates the yaw rate without '
                         'bound')
        if 'c44' in t and 'b44' not in t:
            if t & {'a64', 'b64'}:
                facts.append('roll undamped by itself (b44 absent): only the yaw feedback (a64, b64) can damp it')
            else:
                facts.append('roll undamped by itself (b44 absent) and yaw does not feed back (a64, b64 absent): '
                             'a roll oscillation never decays')
        d = self.drift_orders()
        words = {0: 'stays bounded', 1: 'grows like t'}
        facts.append('under constant forcing ' + ', '.join(
            f'{k} ' + words.get(v, f'grows like t^{v}') for k, v in d.items()))
        ev, tol = self.eigenvalues, zero_tolerance(self.A)
        for lam in ev[(ev.imag > tol)]:
            if lam.real > tol:
                facts.append(f'UNSTABLE free oscillation at {lam.imag:.4g} rad/s growing as exp({lam.real:.4g} t) '
                             f'(amplitude doubles every {np.log(2) / lam.real:.4g} s)')
            elif lam.real >= -tol:
                facts.append(f'undamped free oscillation at {lam.imag:.4g} rad/s (never decays)')
            else:
                facts.append(f'free oscillation at {lam.imag:.4g} rad/s decaying as exp({lam.real:.4g} t) '
                             f'(time constant {-1 / lam.real:.4g} s)')
        for lam in ev[(np.abs(ev.imag) <= tol) & (np.abs(ev) > tol)]:
            kind = 'growing' if lam.real > 0 else 'decaying'
            facts.append(f'non-oscillatory mode {kind} as exp({lam.real:.4g} t)')
        zero = int(np.sum(np.abs(ev) <= tol))
        facts.append(f'{zero} zero eigenvalue(s); {self.stability}')
        return facts

    @property
    def stability(self) -> str:
        """'stable' (all eigenvalues in the open left half-plane), 'marginal' (simple zero modes: bounded
        free response), 'unbounded' (repeated zero modes without damping: free response grows like t) or
        'unstable' (an eigenvalue with positive real part).
        """
        ev, tol = self.eigenvalues, zero_tolerance(self.A)
        if np.any(ev.real > tol):
            return 'unstable'
        zero = int(np.sum(np.abs(ev) <= tol))
        if zero == 0:
            return 'marginal' if np.any(ev.real >= -tol) else 'stable'
        geometric = self.A.shape[0] - np.linalg.matrix_rank(self.A, tol=tol)
        return 'unbounded' if geometric < zero else 'marginal'

    def equations(self) -> tuple[str, str]:
        """The model's roll and yaw equations as the paper writes them (:func:`equations`).

        Returns
        -------
        roll, yaw : str
            The two equations.
        """
        return equations(self.terms)


def reduced_model(norm: Normalized, i: int, threshold: float) -> ReducedModel:
    """The :class:`ReducedModel` at one frequency of ``norm`` for a classification threshold.

    Parameters
    ----------
    norm : Normalized
        The normalized coefficients.
    i : int
        Index of the frequency in ``norm.omega``.
    threshold : float
        The classification threshold: a term is kept when its magnitude exceeds it.

    Returns
    -------
    ReducedModel
        The state-space model of the kept terms, the 2x2 inertia matrix solved exactly.
    """
    c = norm.at(i)
    mask = {t: abs(c[t]) > threshold for t in TERMS}
    k = {t: (float(c[t]) if mask[t] else 0.0) for t in TERMS}
    inertia = np.array([[1.0, k['a46']], [k['a64'], 1.0]])
    damping = np.array([[k['b44'], k['b46']], [k['b64'], k['b66']]])
    restoring = np.array([[k['c44'], 0.0], [0.0, 0.0]])
    inv = np.linalg.inv(inertia)
    a = np.zeros((4, 4))
    a[0, 1] = a[2, 3] = 1.0
    acc_x = -inv @ restoring        # acceleration per displacement [X4, X6]
    acc_v = -inv @ damping          # acceleration per velocity [X4', X6']
    for row, r in ((1, 0), (3, 1)):
        a[row, 0], a[row, 2] = acc_x[r]
        a[row, 1], a[row, 3] = acc_v[r]
    bu = np.zeros((4, 2))
    bu[1], bu[3] = inv[0], inv[1]
    return ReducedModel(omega=float(c['omega']), threshold=float(threshold),
                        terms=tuple(t for t in TERMS if mask[t]), coefficients=k, f4=complex(c['f4']),
                        f6=complex(c['f6']), A=a, Bu=bu)


def group_model(vessel: Vessel, omega: float, case: str | None = None, threshold: float | None = None,
                out_of_range: str = 'error') -> ReducedModel:
    """The reduced model of the vessel at one wave frequency for a case or threshold.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    omega : float
        Wave frequency, rad/s.
    case : str, optional
        'A', 'B', 'C' or 'full' (:func:`threshold_of`).
    threshold : float, optional
        A classification threshold instead of a case.
    out_of_range : str
        The coefficient table's out-of-range policy (:meth:`~rollyaw_ros.core.vessel.Vessel.coefficients`).

    Returns
    -------
    ReducedModel
        The model at ``omega``.

    Raises
    ------
    InputError
        For a bad case or threshold; OutOfRangeError for ``omega`` outside the table under 'error'.
    """
    thr = threshold_of(case, threshold)
    norm = normalize(vessel.coefficients(np.atleast_1d(float(omega)), out_of_range=out_of_range))
    return reduced_model(norm, 0, thr)


def zero_tolerance(a: np.ndarray) -> float:
    """The magnitude at or below which an eigenvalue of ``a`` counts as zero.

    ZERO_EIG relative to the largest entry of ``a``, so that every classification is independent of the unit of
    time.

    Parameters
    ----------
    a : numpy.ndarray
        A system matrix, 1/s.

    Returns
    -------
    float
        The tolerance, 1/s (0 for an empty matrix).
    """
    return ZERO_EIG * float(np.max(np.abs(a))) if np.size(a) else 0.0


def drift_orders(a: np.ndarray, b: np.ndarray) -> dict[str, int]:
    """The polynomial growth orders of X4 and X6 for dx/dt = A x + b (b constant) and generic initial states.

    The system is augmented with the constant (z = [x, 1], dz/dt = Az z). Its zero eigenvalue's generalized
    eigenspace carries the polynomial part of expm(Az t): with P0 the spectral projector on it (ordered
    Schur form, the other block split off with a Sylvester equation) and N = Az P0 nilpotent,
    z_poly(t) = sum_j t^j / j! N^j P0 z0. The order of a component is the largest j whose row of N^j P0 is
    non-zero. Exponential modes (decaying, oscillating or growing) are not counted here: see ``stability``.

    Parameters
    ----------
    a : numpy.ndarray
        System matrix (n, n), 1/s, on x = [X4, X4', X6, X6'].
    b : numpy.ndarray
        The constant input (n,), the rate of x.

    Returns
    -------
    dict of str to int
        {'X4': d4, 'X6': d6}: X_k grows like t^d_k (0: stays bounded).
    """
    n = a.shape[0]
    az = np.zeros((n + 1, n + 1))
    az[:n, :n], az[:n, n] = a, b
    tol = zero_tolerance(az)
    tmat, q, k = schur(az, output='real', sort=lambda re, im: np.hypot(re, im) <= tol)
    if k == 0:
        return {'X4': 0, 'X6': 0}
    proj = np.zeros_like(az)
    proj[:k, :k] = np.eye(k)
    if k < n + 1:
        x = solve_sylvester(tmat[:k, :k], -tmat[k:, k:], -tmat[:k, k:])
        proj[:k, k:] = -x
    p0 = q @ proj @ q.T
    nil = az @ p0
    orders, power = {'X4': 0, 'X6': 0}, p0
    ref, a_scale = float(np.max(np.abs(p0))), float(np.max(np.abs(az)))
    for j in range(k + 1):
        big = np.abs(power) > 1e-7 * ref * a_scale ** j        # N^j P0 is of order |Az|^j |P0| when non-zero
        for name, row in (('X4', 0), ('X6', 2)):
            if big[row].any():
                orders[name] = j
        power = nil @ power
    return orders
