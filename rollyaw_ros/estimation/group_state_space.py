"""Kalman-filter propagation of roll and yaw on the active group model (issue 5; docs/kalman.md).

Pure numerics (numpy, scipy, filterpy); :class:`~rollyaw_ros.estimation.group_filter.GroupFilter` runs on it.

State (7, SI), in this order (``STATE_NAMES``)::

    x = [X4 (rad), X4' (rad/s), y6 (rad), X6' (rad/s), eta_c (m), eta_s (m), h (rad)]

``X4`` roll, ``X6'`` yaw rate, ``y6`` the yaw *about the mean heading*, ``eta_c + i eta_s`` the complex
wave elevation at the origin (``eta_c`` is the elevation itself, rotating as ``e^{i w t}``), ``h`` the mean
heading relative to a reference fixed at the first yaw measurement. The mean heading is defined as the
first-order low-pass (time constant ``tau = GroupFilterConfig.heading_time_constant``) of the total yaw
``psi = h + y6``, so that, exactly::

    dy6/dt = X6' - y6/tau          dh/dt = y6/tau          d(h + y6)/dt = X6'

i.e. the model's free yaw integrator (C66 = 0) is carried by ``h`` and the oscillation ``y6`` is the yaw
high-passed by ``s tau / (1 + s tau)``. The group model (``groups.group_model``) has no term in X6 itself,
so replacing X6 by y6 leaves the roll and yaw-rate rows unchanged. The wave forcing is
``u = Re((f4, f6) (eta_c + i eta_s))`` (rad/s^2), so a wave of amplitude D drives the model with D f.

Continuous white process noise (PSD, per second) acts on roll and yaw acceleration and on both wave
states; the process model is discretized exactly (matrix exponential, Van Loan's method for Q).
"""
from __future__ import annotations

import math
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import solve_sylvester

from ..core.errors import InputError

if TYPE_CHECKING:
    from ..core.groups import ReducedModel
    from .filter_config import GroupFilterConfig

STATE_NAMES = ('roll', 'roll_rate', 'yaw', 'yaw_rate', 'wave_c', 'wave_s', 'heading')
ROLL, ROLL_RATE, YAW, YAW_RATE, WAVE_C, WAVE_S, HEADING = range(7)
NX = 7
_WAVE = slice(WAVE_C, WAVE_S + 1)


def continuous_model(model: ReducedModel, tau: float) -> np.ndarray:
    """The 7x7 continuous system matrix of the filter state (module docstring).

    For a :class:`~rollyaw_ros.core.groups.ReducedModel` and mean-heading time constant ``tau`` (s).

    Parameters
    ----------
    model : ReducedModel
        The active group model (SI, at its wave frequency).
    tau : float
        Mean-heading time constant, s.

    Returns
    -------
    numpy.ndarray
        The system matrix, shape (7, 7), 1/s (state order ``STATE_NAMES``).

    Raises
    ------
    InputError
        When the group model has a yaw restoring term (a column in X6).
    """
    if np.any(model.A[:, 2] != 0.0):
        raise InputError('the group model has a yaw restoring term (a column in X6); the yaw/mean-heading '
                         'split of this filter needs C66 = 0')
    a = np.zeros((NX, NX))
    a[:4, :4] = model.A
    a[YAW, YAW] = -1.0 / tau
    f = np.array([[model.f4.real, -model.f4.imag], [model.f6.real, -model.f6.imag]])
    a[:4, _WAVE] = model.Bu @ f
    a[WAVE_C, WAVE_S] = -model.omega
    a[WAVE_S, WAVE_C] = model.omega
    a[HEADING, YAW] = 1.0 / tau
    return a


def process_psd(config: GroupFilterConfig) -> np.ndarray:
    """Diagonal of the continuous process-noise spectral density (per state, unit^2/s).

    Parameters
    ----------
    config : GroupFilterConfig
        The filter's settings (``roll_accel_psd``, ``yaw_accel_psd`` rad^2/s^3, ``wave_psd`` m^2/s).

    Returns
    -------
    numpy.ndarray
        The PSD diagonal, shape (7,), (state unit)^2/s.
    """
    q = np.zeros(NX)
    q[ROLL_RATE] = config.roll_accel_psd
    q[YAW_RATE] = config.yaw_accel_psd
    q[_WAVE] = config.wave_psd
    return q


@lru_cache(maxsize=64)
def gate_threshold(dof: int, probability: float) -> float:
    """chi2(dof).ppf(probability), inf for probability 1 (memoized: scipy.stats is slow to set up).

    Parameters
    ----------
    dof : int
        Degrees of freedom (measurements in the update).
    probability : float
        Gate probability, in (0, 1].

    Returns
    -------
    float
        The NIS threshold, dimensionless.
    """
    if probability >= 1.0:
        return math.inf
    from scipy.stats import chi2  # here, not at import: scipy.stats costs the node's start-up 0.3-0.4 s
    return float(chi2(dof).ppf(probability))


@lru_cache(maxsize=256)
def _shared_entry(a_bytes, n, q_bytes, dt):
    a = np.frombuffer(a_bytes).reshape(n, n)
    entry = discretize(a, np.frombuffer(q_bytes), dt)
    for m in entry:
        m.flags.writeable = False
    return entry


def shared_discretize(a: ArrayLike, q_diag: ArrayLike, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """:func:`discretize` memoized across filters (read-only arrays), for Monte Carlo runs and restarts.

    Parameters
    ----------
    a : array_like
        Continuous system matrix, shape (n, n), 1/s.
    q_diag : array_like
        Process-noise PSD diagonal, shape (n,), (state unit)^2/s.
    dt : float
        Step, s.

    Returns
    -------
    phi, q : numpy.ndarray
        Transition and process-noise covariance over ``dt``, shape (n, n), read-only.
    """
    a = np.ascontiguousarray(a, dtype=float)
    return _shared_entry(a.tobytes(), a.shape[0], np.ascontiguousarray(q_diag, dtype=float).tobytes(), float(dt))


def discretize(a: np.ndarray, q_diag: ArrayLike, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(Phi, Q) of dx = a x dt + dw, E[dw dw'] = diag(q_diag) dt, over dt seconds: exact.

    Van Loan's method (``filterpy.common.van_loan_discretization``) on a step short enough that
    ``|a| dt <= 1``; its block exponential holds both e^{a t} and e^{-a t}, which loses every digit for long
    steps of a model with fast decaying modes, so a long step is that short step doubled ``n`` times:
    ``Q(2t) = Phi(t) Q(t) Phi(t)' + Q(t)``, ``Phi(2t) = Phi(t)^2`` (the same exact integral).

    Parameters
    ----------
    a : numpy.ndarray
        Continuous system matrix, shape (n, n), 1/s.
    q_diag : array_like
        Process-noise PSD diagonal, shape (n,), (state unit)^2/s.
    dt : float
        Step, s.

    Returns
    -------
    phi : numpy.ndarray
        Transition matrix over ``dt``, shape (n, n).
    q : numpy.ndarray
        Process-noise covariance over ``dt``, shape (n, n), (state unit)^2.
    """
    n = a.shape[0]
    if dt == 0.0:
        return np.eye(n), np.zeros((n, n))
    size = float(np.abs(a).sum(axis=0).max()) * dt
    doublings = max(0, int(math.ceil(math.log2(size)))) if size > 1.0 else 0
    from filterpy.common import van_loan_discretization  # here: filterpy.common imports scipy.stats
    phi, q = van_loan_discretization(a, np.diag(np.sqrt(q_diag)), dt / 2.0 ** doublings)
    q = 0.5 * (q + q.T)
    for _ in range(doublings):
        q = phi @ q @ phi.T + q
        phi = phi @ phi
    return phi, 0.5 * (q + q.T)


def steady_state_map(a: np.ndarray) -> np.ndarray | None:
    """T (4x2): the periodic forced response of the physical states, x_phys = T [eta_c, eta_s].

    Solves A_p T - T W = -A_pw (Sylvester), W the wave rotation. Returns None when the model has an
    eigenvalue at +-i w (an undamped resonance: no periodic solution).

    Parameters
    ----------
    a : numpy.ndarray
        The 7x7 continuous system matrix (:func:`continuous_model`), 1/s.

    Returns
    -------
    numpy.ndarray or None
        T, shape (4, 2), rad/m and rad/(s m); None without a periodic solution.
    """
    ap, apw, w = a[:4, :4], a[:4, _WAVE], a[_WAVE, _WAVE]
    try:
        t = solve_sylvester(ap, -w, -apw)
    except (np.linalg.LinAlgError, ValueError):
        return None
    if not np.all(np.isfinite(t)) or np.abs(ap @ t - t @ w + apw).max() > 1e-8 * max(1.0, np.abs(t).max()):
        return None
    return t


def steady_state_rao(model: ReducedModel, tau: float) -> np.ndarray | None:
    """Complex RAO (rad/m, per m of wave amplitude) of [X4, X4', y6, X6'] implied by the filter's model.

    The response to wave elevation Re(e^{i w t}) is Re(Z e^{i w t}).

    Parameters
    ----------
    model : ReducedModel
        The active group model.
    tau : float
        Mean-heading time constant, s.

    Returns
    -------
    numpy.ndarray or None
        Z, shape (4,), rad/m and rad/(s m); None without a periodic solution.
    """
    t = steady_state_map(continuous_model(model, tau))
    return None if t is None else t[:, 0] - 1j * t[:, 1]


def initial_covariance(a: np.ndarray, config: GroupFilterConfig, amplitude: float) -> np.ndarray:
    """The filter's prior covariance of the 7 states.

    Random-phase wave (variance D^2/2 per wave state), its periodic forced response, plus the response to
    process noise over ``config.initial_window`` s, and a diffuse mean heading.

    Parameters
    ----------
    a : numpy.ndarray
        The 7x7 continuous system matrix, 1/s.
    config : GroupFilterConfig
        The filter's settings.
    amplitude : float
        Wave amplitude D, m.

    Returns
    -------
    numpy.ndarray
        The covariance, shape (7, 7), in the state units squared (``STATE_NAMES``).
    """
    sigma = 0.5 * amplitude ** 2
    p = np.zeros((NX, NX))
    t = steady_state_map(a)
    if t is None:
        t = np.zeros((4, 2))
    q = process_psd(config)
    _, noise = shared_discretize(np.ascontiguousarray(a[:4, :4]), q[:4], config.initial_window)
    p[:4, :4] = sigma * t @ t.T + noise
    p[:4, _WAVE] = sigma * t
    p[_WAVE, :4] = sigma * t.T
    p[_WAVE, _WAVE] = sigma * np.eye(2)
    p[HEADING, HEADING] = config.initial_heading_sigma ** 2
    return p


