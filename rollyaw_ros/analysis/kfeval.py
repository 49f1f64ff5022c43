"""Monte Carlo evaluation of the roll/yaw Kalman filter (``rollyaw kf-eval``; issue 5, docs/kalman.md).

Truth: the full group model (every term kept, threshold 0; or Case C on request) driven by a harmonic wave
of known amplitude and uniformly random phase, plus white process noise on roll and yaw acceleration. The
truth is simulated in its own coordinates, independent of the filter's: total yaw Psi (with a random mean
heading psi0) and the mean heading psi_bar = first-order low-pass of Psi (the filter's definition), exactly
discretized (matrix exponential, Van Loan). Its yaw about the mean heading is y6 = Psi - psi_bar. The IMU
reports roll + noise and wrap(Psi + noise) at ``imu_rate``.

Compared predictors of roll and y6 at t + h:
  * the Kalman filter on the truth model ('C'), on Case B and on Case A group models;
  * persistence: x(t + h) = x(t), with the *true* x(t) (noise-free: the most favourable persistence);
  * the deterministic RAO predictor: Re(Z e^{i w h} eta(t)) with the paper's coupled RAO (Eq. 13; yaw times the
    mean-heading high-pass) and the *true* wave eta(t) (an oracle for the wave phase the filter must estimate).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import expm, solve_sylvester

from ..core.angles import wrap_angle
from ..core.errors import InputError
from ..core.groups import group_model, threshold_of
from ..core.rao import coupled_rao
from ..core.seastate import RegularWave
from ..estimation.filter_config import GroupFilterConfig
from ..estimation.group_filter import GroupFilter
from ..estimation.group_state_space import NX

if TYPE_CHECKING:
    from ..core.groups import ReducedModel
    from ..core.vessel import Vessel

FILTER_MODELS = ('C', 'B', 'A')
# Filter labels and the group-model case each one runs: 'C' is the filter on the truth model; 'paper-C' the
# paper's Case C (threshold 0.01), which differs from the full model below 0.6 rad/s on the default vessel.
EXTRA_FILTERS = ('paper-C', 'full')


def filter_case(label: str, truth_case: str) -> str:
    """The group-model case of a filter label (see FILTER_MODELS, EXTRA_FILTERS).

    Parameters
    ----------
    label : str
        The filter label ('C', 'B', 'A', 'paper-C', 'full').
    truth_case : str
        The truth's case ('full' uses the truth's own).

    Returns
    -------
    str
        The case.

    Raises
    ------
    InputError
        For an unknown label.
    """
    if label == 'C':
        return truth_case
    if label == 'paper-C':
        return 'C'
    if label in ('B', 'A', 'full'):
        return label
    raise InputError(f"unknown filter {label!r}: expected one of {', '.join(FILTER_MODELS + EXTRA_FILTERS)}")
DEFAULT_HORIZONS = np.round(np.arange(0.0, 30.0 + 1e-9, 0.5), 10)


# ------------------------------------------------------------------------------------------------ truth

def _exact_step(a, q_diag, dt):
    """(Phi, Q) over dt by Van Loan's block exponential [[-A, Qc], [0, A']] (scipy expm), dt short."""
    n = a.shape[0]
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n] = -a * dt
    m[:n, n:] = np.diag(q_diag) * dt
    m[n:, n:] = a.T * dt
    e = expm(m)
    phi = e[n:, n:].T
    q = phi @ e[:n, n:]
    return phi, 0.5 * (q + q.T)


def _sqrtm_psd(q):
    w, v = np.linalg.eigh(q)
    return v * np.sqrt(np.clip(w, 0.0, None))


def truth_matrix(model: ReducedModel, tau: float) -> np.ndarray:
    """Continuous matrix of the truth state [X4, X4', Psi, X6', eta_c, eta_s, psi_bar].

    Parameters
    ----------
    model : ReducedModel
        The group model at the wave frequency.
    tau : float
        Time constant of the mean heading, s.

    Returns
    -------
    numpy.ndarray
        (7, 7), 1/s.
    """
    a = np.zeros((7, 7))
    a[:4, :4] = model.A                     # row 2: dPsi/dt = X6'
    f = np.array([[model.f4.real, -model.f4.imag], [model.f6.real, -model.f6.imag]])
    a[:4, 4:6] = model.Bu @ f
    a[4, 5], a[5, 4] = -model.omega, model.omega
    a[6, 2], a[6, 6] = 1.0 / tau, -1.0 / tau
    return a


@dataclass
class Truth:
    """Truth realizations of the group model's stochastic dynamics, in filter coordinates.

    Attributes
    ----------
    t : numpy.ndarray
        (K+1,) sample times, s.
    state : numpy.ndarray
        (K+1, N, 7) filter coordinates [X4, X4', y6, X6', eta_c, eta_s, psi_bar] (rad, rad/s, m).
    roll_meas : numpy.ndarray
        (K+1, N) measured roll, rad (index 0 unused).
    yaw_meas : numpy.ndarray
        (K+1, N) measured yaw, rad, wrapped to [-pi, pi).
    """

    t: np.ndarray            # (K+1,) s
    state: np.ndarray        # (K+1, N, 7) filter coordinates [X4, X4', y6, X6', eta_c, eta_s, psi_bar]
    roll_meas: np.ndarray    # (K+1, N) rad (index 0 unused)
    yaw_meas: np.ndarray     # (K+1, N) rad, wrapped to [-pi, pi)


MAX_SUBSTEPS = 100_000     # sub-steps of one truth sample (a real ship needs 1 to a few)


def _truth_steps(vessel, omega, case, config, wave_psd, dt):
    """Exact per-sample (Phi, sqrt Q) of the truth, with and without wave diffusion, and its matrix."""
    model = group_model(vessel, omega, threshold=threshold_of(case), out_of_range='error')
    a = truth_matrix(model, config.heading_time_constant)
    q = np.zeros(7)
    q[1], q[3] = config.roll_accel_psd, config.yaw_accel_psd
    qw = q.copy()
    qw[4] = qw[5] = wave_psd
    stiffness = np.abs(a).sum(axis=0).max() * dt      # ||A||_1 dt: the sub-steps the exact step is built from
    if not stiffness <= 0.5 * MAX_SUBSTEPS:
        raise InputError(f'the truth model at omega {omega:g} rad/s is too stiff for the IMU period {dt:g} s '
                         f'(||A|| dt = {stiffness:.3g}, more than {MAX_SUBSTEPS} sub-steps): its natural frequencies '
                         'are far above the wave band; check the vessel inertias and restoring')
    sub = max(1, int(math.ceil(stiffness / 0.5)))
    out = []
    for qq in (qw, q):
        phi1, q1 = _exact_step(a, qq, dt / sub)
        phi, qd = phi1, q1
        for _ in range(sub - 1):
            qd = phi1 @ qd @ phi1.T + q1
            phi = phi1 @ phi
        out.append((phi, _sqrtm_psd(qd)))
    return a, out[0], out[1]


def simulate_truth(vessel: Vessel, omega: float, amplitude: float, config: GroupFilterConfig, duration: float,
                   rate: float, runs: int, rng: np.random.Generator, case: str = 'full', gaussian_wave: bool = False,
                   wave_psd: float = 0.0, switch: tuple[float, float, float] | None = None) -> Truth:
    """``runs`` truth realizations on t = 0, 1/rate, ..., duration (vectorized over runs).

    Harmonic wave (``gaussian_wave=False``): eta = D e^{i(w t + eps)}, eps uniform; the motion starts on the
    periodic forced response plus the response to ``config.initial_window`` s of process noise.
    ``gaussian_wave=True`` draws eta(0) ~ N(0, D^2/2 I) instead (the filter's own prior) and lets the wave
    diffuse with ``wave_psd``: then truth and filter agree in every assumption. ``switch`` changes the sea at
    t_s: from then on the wave rotates at omega2 with amplitude2 (wave states scaled by amplitude2/amplitude,
    phase continuous) and the truth model is the one at omega2; the motion carries over.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    omega : float
        Wave frequency, rad/s.
    amplitude : float
        Wave amplitude D, m.
    config : GroupFilterConfig
        The filter's noise settings, shared by the truth.
    duration : float
        Record length, s.
    rate : float
        Sample rate, Hz.
    runs : int
        Realizations.
    rng : numpy.random.Generator
        The random source.
    case : str
        The truth's group-model case.
    gaussian_wave : bool
        Draw the wave from the filter's prior.
    wave_psd : float
        Wave diffusion, m^2/s.
    switch : tuple of float or None
        (t_s s, omega2 rad/s, amplitude2 m).

    Returns
    -------
    Truth
        The realizations.

    Raises
    ------
    InputError
        When the truth model is too stiff for the sample period.
    """
    dt = 1.0 / rate
    steps = int(round(duration * rate))
    a, (phi, lq), (phiw, lqw) = _truth_steps(vessel, omega, case, config, wave_psd, dt)
    if switch is not None:
        k_switch = int(round(switch[0] * rate))
        _, (phi2, lq2), _ = _truth_steps(vessel, switch[1], case, config, wave_psd, dt)
        ratio = switch[2] / amplitude if amplitude > 0 else 0.0
    else:
        k_switch = steps + 1

    # periodic forced response of [X4, X4', Psi, X6', psi_bar] to the wave, a Sylvester equation
    phys = [0, 1, 2, 3, 6]
    w = a[4:6, 4:6]
    tmap = solve_sylvester(a[np.ix_(phys, phys)], -w, -a[np.ix_(phys, [4, 5])])
    if gaussian_wave:
        eta = rng.standard_normal((runs, 2)) * (amplitude / math.sqrt(2.0))
    else:
        eps = rng.uniform(-math.pi, math.pi, runs)
        eta = amplitude * np.stack([np.cos(eps), np.sin(eps)], axis=1)
    # start the warm-up initial_window seconds earlier, on the periodic solution with the wave rotated back
    warm = int(round(config.initial_window * rate))
    back = np.array([[math.cos(omega * warm * dt), math.sin(omega * warm * dt)],
                     [-math.sin(omega * warm * dt), math.cos(omega * warm * dt)]])
    eta0 = eta @ back.T
    x = np.zeros((runs, 7))
    x[:, 4:6] = eta0
    x[:, phys] = eta0 @ tmap.T
    psi0 = rng.uniform(-math.pi, math.pi, runs)
    x[:, 2] += psi0
    x[:, 6] += psi0
    for _ in range(warm):
        x = x @ phiw.T + rng.standard_normal((runs, 7)) @ lqw.T
    out = np.empty((steps + 1, runs, 7))
    out[0] = x
    for k in range(1, steps + 1):
        if k == k_switch + 1:
            x[:, 4:6] *= ratio
            phi, lq = phi2, lq2
        x = x @ phi.T + rng.standard_normal((runs, 7)) @ lq.T
        out[k] = x
    state = out.copy()
    state[..., 2] = out[..., 2] - out[..., 6]          # y6 = Psi - psi_bar
    roll_meas = out[..., 0] + config.roll_sigma * rng.standard_normal((steps + 1, runs))
    yaw_meas = wrap_angle(out[..., 2] + config.yaw_sigma * rng.standard_normal((steps + 1, runs)))
    return Truth(t=np.arange(steps + 1) * dt, state=state, roll_meas=roll_meas, yaw_meas=yaw_meas)


# ------------------------------------------------------------------------------------------------ runs

def nees(filt: GroupFilter, true_state: np.ndarray) -> float:
    """Normalized estimation error squared of the full filter state against a truth row.

    Parameters
    ----------
    filt : GroupFilter
        The filter.
    true_state : numpy.ndarray
        The truth row in filter coordinates (the last entry the absolute mean heading, rad).

    Returns
    -------
    float
        NEES, dimensionless.
    """
    e = filt.x - true_state
    e[6] = float(wrap_angle(filt.x[6] - (true_state[6] - filt.yaw_reference)))
    return float(e @ np.linalg.solve(filt.P, e))


@dataclass
class RunResult:
    """One filter through one truth realization.

    Attributes
    ----------
    roll_est : numpy.ndarray
        (K+1,) filtered roll, rad.
    yaw_est : numpy.ndarray
        (K+1,) filtered yaw about the mean heading, rad.
    forecast_roll, forecast_yaw : numpy.ndarray
        (J, H) forecast means at the forecast origins, rad.
    nees_final : float
        NEES at the end, dimensionless.
    accepted, rejected : int
        Measurements the filter took and gated out.
    """

    roll_est: np.ndarray     # (K+1,) filtered roll
    yaw_est: np.ndarray      # (K+1,) filtered yaw about the mean heading
    forecast_roll: np.ndarray  # (J, H) forecast means at the forecast origins
    forecast_yaw: np.ndarray
    nees_final: float
    accepted: int
    rejected: int


def run_filter(vessel: Vessel, omega: float, amplitude: float, case: str, config: GroupFilterConfig, truth: Truth,
               run: int, origins: np.ndarray, horizons: np.ndarray, truth_case: str = 'full') -> RunResult:
    """One filter through one truth realization: estimates, forecasts at ``origins`` (sample indices).

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    omega : float
        Wave frequency, rad/s.
    amplitude : float
        Wave amplitude, m.
    case : str
        The filter label (:func:`filter_case`).
    config : GroupFilterConfig
        The filter's settings.
    truth : Truth
        The realizations.
    run : int
        Which realization.
    origins : numpy.ndarray
        Sample indices of the forecasts.
    horizons : numpy.ndarray
        Horizons, s.
    truth_case : str
        The truth's case.

    Returns
    -------
    RunResult
        Estimates and forecasts, rad.
    """
    filt = GroupFilter(vessel, RegularWave(omega, amplitude), case=filter_case(case, truth_case), config=config)
    steps = truth.t.size - 1
    dt = truth.t[1] - truth.t[0]
    roll = np.empty(steps + 1)
    yaw = np.empty(steps + 1)
    roll[0], yaw[0] = filt.roll, filt.yaw
    fr = np.empty((len(origins), horizons.size))
    fy = np.empty_like(fr)
    j = 0
    for k in range(1, steps + 1):
        filt.predict(dt)
        filt.update(truth.roll_meas[k, run], truth.yaw_meas[k, run])
        roll[k], yaw[k] = filt.roll, filt.yaw
        if j < len(origins) and origins[j] == k:
            fc = filt.forecast(horizons)
            fr[j], fy[j] = fc.roll_rad, fc.yaw_rad
            j += 1
    return RunResult(roll_est=roll, yaw_est=yaw, forecast_roll=fr, forecast_yaw=fy,
                     nees_final=nees(filt, truth.state[-1, run]), accepted=filt.accepted, rejected=filt.rejected)


def monte_carlo_nees(vessel: Vessel, omega: float, amplitude: float, config: GroupFilterConfig, runs: int,
                     duration: float, rate: float, seed: int, case: str = 'full') -> tuple[np.ndarray, int]:
    """NEES at t = duration over ``runs`` runs with truth = the filter's own model and assumptions.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    omega : float
        Wave frequency, rad/s.
    amplitude : float
        Wave amplitude, m.
    config : GroupFilterConfig
        The filter's settings.
    runs : int
        Realizations.
    duration : float
        Record length, s.
    rate : float
        Sample rate, Hz.
    seed : int
        Seed.
    case : str
        The group-model case.

    Returns
    -------
    tuple of (numpy.ndarray, int)
        (NEES values, dof).
    """
    rng = np.random.default_rng(seed)
    truth = simulate_truth(vessel, omega, amplitude, config, duration, rate, runs, rng, case=case,
                           gaussian_wave=True, wave_psd=config.wave_psd)
    values = np.empty(runs)
    for r in range(runs):
        filt = GroupFilter(vessel, RegularWave(omega, amplitude), case=case, config=config)
        for k in range(1, truth.t.size):
            filt.predict(1.0 / rate)
            filt.update(truth.roll_meas[k, r], truth.yaw_meas[k, r])
        values[r] = nees(filt, truth.state[-1, r])
    return values, NX


def nees_bounds(runs: int, dof: int, confidence: float = 0.95) -> tuple[float, float]:
    """Two-sided chi-square bounds of the average NEES over ``runs`` independent runs of ``dof`` states.

    Parameters
    ----------
    runs : int
        Runs.
    dof : int
        States.
    confidence : float
        Two-sided confidence, dimensionless.

    Returns
    -------
    tuple of float
        (low, high) of the average NEES.
    """
    from scipy.stats import chi2  # here, not at import: scipy.stats costs every `rollyaw` command ~0.3 s
    lo, hi = chi2(runs * dof).ppf([(1 - confidence) / 2, (1 + confidence) / 2])
    return float(lo / runs), float(hi / runs)


# ------------------------------------------------------------------------------------------- evaluation

@dataclass
class Evaluation:
    """The kf-eval result.

    Attributes
    ----------
    omega : list of float
        Wave frequencies, rad/s.
    horizons : numpy.ndarray
        Horizons, s.
    nees : dict
        The truth-model filter's NEES, pooled over omegas.
    forecast : list of dict
        Rows {model, omega_rad_per_s, horizon_s, roll_rms_rad, ...}.
    estimation : list of dict
        Rows {model, omega_rad_per_s, roll_rms_rad, yaw_rms_rad, ...}.
    meta : dict
        What the evaluation rests on.
    """

    omega: list[float]
    horizons: np.ndarray
    nees: dict                               # the truth-model filter, pooled over omegas
    forecast: list = field(default_factory=list)    # rows {model, omega_rad_per_s, horizon_s, roll_rms_rad, ...}
    estimation: list = field(default_factory=list)  # rows {model, omega_rad_per_s, roll_rms_rad, yaw_rms_rad, ...}
    meta: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        """The JSON document of ``rollyaw kf-eval`` (units in the keys)."""
        return {'nees': self.nees, 'forecast': self.forecast, 'estimation': self.estimation, 'meta': self.meta}


def _check_horizons(horizons, rate):
    h = np.asarray(horizons, dtype=float).reshape(-1)
    if h.size == 0 or not np.all(np.isfinite(h)) or np.any(h < 0):
        raise InputError('forecast horizons must be finite seconds >= 0')
    idx = np.round(h * rate)
    if np.any(np.abs(idx - h * rate) > 1e-6):
        raise InputError(f'every forecast horizon must be a multiple of the IMU period 1/{rate:g} s '
                         '(the truth is sampled at the IMU rate)')
    return h, idx.astype(int)


def evaluate(vessel: Vessel, omegas: Sequence[float], amplitude: float = 0.5,
             config: GroupFilterConfig | None = None, duration: float = 300.0, rate: float = 10.0, runs: int = 10,
             seed: int = 0, burn_in: float = 60.0, horizons: ArrayLike = DEFAULT_HORIZONS,
             forecast_every: float = 1.0, truth_case: str = 'full', models: Sequence[str] = FILTER_MODELS
             ) -> Evaluation:
    """The kf-eval Monte Carlo over each wave frequency in ``omegas``; see the module docstring.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    omegas : sequence of float
        Wave frequencies, rad/s.
    amplitude : float
        Wave amplitude, m.
    config : GroupFilterConfig or None
        The filter's settings (None: the defaults).
    duration : float
        Record length, s.
    rate : float
        IMU rate, Hz.
    runs : int
        Realizations, >= 1.
    seed : int
        Seed.
    burn_in : float
        Time before scoring, s.
    horizons : array_like
        Horizons, s, multiples of the IMU period.
    forecast_every : float
        Time between forecast origins, s.
    truth_case : str
        The truth's group-model case.
    models : sequence of str
        Filter labels.

    Returns
    -------
    Evaluation
        The result.

    Raises
    ------
    InputError
        For a duration, IMU rate or forecast interval not > 0, runs < 1, a burn-in outside [0, duration), no forecast
        origin, or horizons that are not finite multiples of the IMU period.
    """
    config = (config if config is not None else GroupFilterConfig()).validated()
    for name, value in (('duration', duration), ('imu rate', rate), ('forecast interval', forecast_every)):
        if not math.isfinite(value) or value <= 0:
            raise InputError(f'{name} must be a finite number > 0, got {value!r}')
    if int(runs) != runs or runs < 1:
        raise InputError(f'runs must be a whole number >= 1, got {runs!r}')
    if not 0 <= burn_in < duration:
        raise InputError(f'burn-in ({burn_in:g} s) must be >= 0 and shorter than the duration ({duration:g} s)')
    h, hidx = _check_horizons(horizons, rate)
    for m in models:
        filter_case(m, truth_case)
    steps = int(round(duration * rate))
    first = max(1, int(math.ceil(burn_in * rate)))
    every = max(1, int(round(forecast_every * rate)))
    origins = np.arange(first, steps - hidx.max() + 1, every)
    if origins.size == 0:
        raise InputError(f'duration {duration:g} s leaves no forecast origin after the burn-in {burn_in:g} s '
                         f'and the longest horizon {h.max():g} s')
    tau = config.heading_time_constant
    ev = Evaluation(omega=[float(w) for w in omegas], horizons=h, nees={})
    pooled, pooled_n = 0.0, 0
    for iw, omega in enumerate(omegas):
        omega = float(omega)
        rng = np.random.default_rng([int(seed), iw])
        truth = simulate_truth(vessel, omega, amplitude, config, duration, rate, runs, rng, case=truth_case)
        s = truth.state
        target = origins[:, None] + hidx[None, :]
        true_roll = s[..., 0][target]                    # (J, H, N)
        true_yaw = s[..., 2][target]
        err = {}
        # persistence and the RAO oracle
        err['persistence'] = (s[..., 0][origins][:, None, :] - true_roll, s[..., 2][origins][:, None, :] - true_yaw)
        z4, z6 = coupled_rao(vessel.coefficients(omega))
        hp = 1j * omega * tau / (1 + 1j * omega * tau)
        zeta = (s[..., 4][origins] + 1j * s[..., 5][origins])[:, None, :] * np.exp(1j * omega * h)[None, :, None]
        err['rao'] = (np.real(z4[()] * zeta) - true_roll, np.real(z6[()] * hp * zeta) - true_yaw)
        after = slice(first, None)
        for m in models:
            er, ey = np.empty_like(true_roll), np.empty_like(true_roll)
            est_r, est_y, nees_v, acc, rej = [], [], [], 0, 0
            for r in range(runs):
                res = run_filter(vessel, omega, amplitude, m, config, truth, r, origins, h, truth_case)
                er[:, :, r] = res.forecast_roll - true_roll[:, :, r]
                ey[:, :, r] = res.forecast_yaw - true_yaw[:, :, r]
                est_r.append(res.roll_est[after] - s[after, r, 0])
                est_y.append(res.yaw_est[after] - s[after, r, 2])
                nees_v.append(res.nees_final)
                acc += res.accepted
                rej += res.rejected
            err[m] = (er, ey)
            ev.estimation.append({
                'model': m, 'omega_rad_per_s': omega,
                'roll_rms_rad': float(np.sqrt(np.mean(np.square(est_r)))),
                'yaw_rms_rad': float(np.sqrt(np.mean(np.square(est_y)))),
                'nees_mean': float(np.mean(nees_v)), 'accepted': acc, 'rejected': rej,
                'group_terms': ' '.join(group_model(vessel, omega, threshold=threshold_of(
                    filter_case(m, truth_case))).terms)})
            if m == 'C':
                pooled += float(np.sum(nees_v))
                pooled_n += runs
        for m in (*models, 'persistence', 'rao'):
            er, ey = err[m]
            rr = np.sqrt(np.mean(np.square(er), axis=(0, 2)))
            ry = np.sqrt(np.mean(np.square(ey), axis=(0, 2)))
            for i, hh in enumerate(h):
                ev.forecast.append({'model': m, 'omega_rad_per_s': omega, 'horizon_s': float(hh),
                                    'roll_rms_rad': float(rr[i]), 'yaw_rms_rad': float(ry[i])})
    if pooled_n:
        lo, hi = nees_bounds(pooled_n, NX)
        ev.nees = {'mean': pooled / pooled_n, 'lower': lo, 'upper': hi, 'dof': NX, 'runs': pooled_n,
                   'model': 'C', 'at_s': float(steps / rate)}
    ev.meta = {'vessel': vessel.name, 'truth': f'group model {truth_case!r} (threshold {threshold_of(truth_case):g})',
               'C_means': f'the filter on the truth model ({truth_case!r})', 'amplitude_m': amplitude,
               'duration_s': duration, 'imu_rate_hz': rate, 'runs': int(runs), 'seed': int(seed),
               'burn_in_s': burn_in, 'forecast_origins_per_run': int(origins.size),
               'roll_sigma_rad': config.roll_sigma, 'yaw_sigma_rad': config.yaw_sigma,
               'roll_accel_psd': config.roll_accel_psd, 'yaw_accel_psd': config.yaw_accel_psd,
               'wave_psd_filter': config.wave_psd, 'heading_time_constant_s': tau,
               'persistence': 'true state at the forecast origin held constant',
               'rao': 'paper coupled RAO (Eq. 13) with the true wave phase (oracle)'}
    return ev
