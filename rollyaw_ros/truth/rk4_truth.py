"""An independent truth simulator for ``rollyaw kf-eval`` scenarios (issue 12; docs/kalman.md).

It shares no code with the filter's model (``rollyaw_ros.estimation``): it reads the vessel's coefficient
table (``Vessel.coefficients``, data access only) and integrates the coupled roll-yaw equations of motion in
time, written here from the physics::

    [M + A_r] x'' + B_r x' + C x + B44q |X4'| X4' e4 = sum_k Re(F_eq,k e^{i(w_k t + eps_k)}) + M_heel e4 + N(t) e6

with x = [X4, X6] (roll, yaw; rad). The constant ``A_r, B_r`` are the coefficients at the truth's own roll
natural frequency w_r (fixed point of w^2 = C44 / (I44 + A44(w))), so free oscillations and transients run at
the ship's natural frequency. The excitation of each wave component k (frequency w_k, random phase eps_k,
amplitude a_k = sqrt(2 S(w_k) dw)) is the *equivalent* force F_eq,k = H_r(w_k) H(w_k)^-1 F(w_k) a_k, with
H(w) = -w^2 (M + A(w)) + i w B(w) + C the frequency-dependent system: the linear steady response to each
component is then exactly the coupled RAO with the coefficients interpolated at that component's frequency
(Eq. 13), while the quadratic roll damping, the heeling moment and the turning moment act in time on the
real motion. Integration: classical RK4 at ``substeps`` per IMU sample.

Scenario physics:

* irregular sea: JONSWAP (``jonswap`` below, the minimal spectrum this module needs; the core's spectral
  sea of issue 11 can replace it), components on the vessel's table band only (the RAO is unknown outside),
  frequencies jittered inside equal bins so the sea does not repeat;
* a linear viscous roll damping ``lin_zeta`` (0.02 of critical by default, at w_r): Table 1's damping
  matrix is indefinite between 0.64 and 0.736 rad/s, which without it makes the coupled roll mode at w_r
  self-excited (+0.003 1/s on the default vessel), an oscillator fed by the water that no ship is;
* quadratic roll damping ``B44q`` sized like the issue-11 viscous vessel: a fraction ``quad_zeta`` of
  critical at 10 deg roll amplitude at w_r, B44q = (3 pi / 4) zeta (I44 + A44(w_r)) / X4a;
* mismatch: the truth's B44, A44 and GM are the vessel's times factors (the filter keeps the file's);
* start from rest (X = X' = 0 at t = 0 in a developed sea) or from the linear periodic response followed by
  a warm-up of ``warmup`` s when the truth is non-linear;
* static heel: a constant heeling moment C44 * heel (wind, cargo) from the start, the ship in equilibrium;
* course change: a yaw moment N(t) = m66 psi_c'' + B66 psi_c' that turns the ship through ``turn`` rad along
  a cosine ramp psi_c; the beam-sea excitation scales with cos(psi - psi_0) as the heading leaves the beam;
* frequency step: a regular wave whose frequency changes at ``step_time`` (phase continuous).

The IMU reports roll + N(0, roll_sigma^2) and wrap(psi_0 + X6 + N(0, yaw_sigma^2)) at ``rate``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..core.angles import wrap_angle

if TYPE_CHECKING:
    from ..core.vessel import Vessel

TEN_DEG = math.radians(10.0)


def jonswap(omega: ArrayLike, hs: float, wp: float, gamma: float = 3.3) -> np.ndarray:
    """One-sided JONSWAP spectrum, normalized numerically so that m0 = Hs^2/16 (sigma 0.07 below the peak, 0.09 above).

    Parameters
    ----------
    omega : array_like
        Wave frequencies, rad/s.
    hs : float
        Significant wave height, m.
    wp : float
        Peak frequency, rad/s.
    gamma : float
        Peak enhancement factor, dimensionless.

    Returns
    -------
    numpy.ndarray
        S(omega), m^2 s/rad.
    """
    def shape(w):
        w = np.asarray(w, dtype=float)
        with np.errstate(divide='ignore', over='ignore', invalid='ignore'):
            pm = np.where(w > 0, w ** -5.0 * np.exp(-1.25 * (w / wp) ** -4.0), 0.0)
        sig = np.where(w <= wp, 0.07, 0.09)
        return pm * gamma ** np.exp(-(w - wp) ** 2 / (2.0 * sig ** 2 * wp ** 2))
    grid = np.linspace(0.2 * wp, 6.0 * wp, 6000)
    vals = shape(grid)
    m0 = float(np.sum(0.5 * (vals[1:] + vals[:-1]) * np.diff(grid)))
    return hs ** 2 / 16.0 * shape(omega) / m0


@dataclass
class Scenario:
    """One kf-eval truth (all SI); defaults: linear truth, steady start, no heel/turn.

    Attributes
    ----------
    name : str
        The scenario's name.
    sea : str
        'regular' (``omega``, ``amplitude``) or 'jonswap' (``hs``, ``omega`` the peak frequency, ``gamma``).
    omega : float
        Wave frequency or peak frequency, rad/s.
    amplitude : float
        Regular wave amplitude, m.
    hs : float
        Significant wave height, m.
    gamma : float
        JONSWAP peak enhancement, dimensionless.
    components : int
        Wave components of a JONSWAP sea.
    quad_zeta : float
        Quadratic roll damping, fraction of critical at 10 deg.
    lin_zeta : float
        Linear viscous roll damping (skin friction, linear eddy), fraction of critical.
    b44_factor, a44_factor, gm_factor : float
        Mismatch factors of B44, A44 and GM, dimensionless.
    start : str
        'steady' or 'rest'.
    warmup : float
        Warm-up of non-linear truths, s.
    heel : float
        Steady heel, rad.
    turn : float
        Heading change of a turn, rad.
    turn_time, turn_duration : float
        Start and length of the turn, s.
    heading_wander : float
        Standard deviation of an autopilot's heading wander about the course, rad (0: none).
    wander_periods : tuple of float
        Periods of the wander's components (equal shares of its variance, random phases per run), s.
    step_time : float or None
        Time of a regular wave frequency step, s.
    step_omega : float or None
        Wave frequency after the step, rad/s.
    tell : str
        What the filter is told: 'sea' (its own kind) or 'regular' (peak, Hs/2).
    tags : tuple of str
        Labels of the scenario.
    """

    name: str
    sea: str = 'regular'
    omega: float = 1.0
    amplitude: float = 0.5
    hs: float = 2.0
    gamma: float = 3.3
    components: int = 80
    quad_zeta: float = 0.0            # quadratic roll damping, fraction of critical at 10 deg
    lin_zeta: float = 0.02            # linear viscous roll damping (skin friction, linear eddy), of critical
    b44_factor: float = 1.0
    a44_factor: float = 1.0
    gm_factor: float = 1.0
    start: str = 'steady'             # or 'rest'
    warmup: float = 150.0             # s, non-linear truths only
    heel: float = 0.0                 # rad
    turn: float = 0.0                 # rad
    turn_time: float = 200.0          # s, start of the turn
    turn_duration: float = 60.0       # s
    heading_wander: float = 0.0       # rad, std of an autopilot's wander about the course
    wander_periods: tuple[float, ...] = (40.0, 70.0, 110.0)    # s
    step_time: float | None = None           # s: regular wave frequency step
    step_omega: float | None = None          # rad/s after the step
    tell: str = 'sea'                 # what the filter is told: 'sea' (its own kind) or 'regular' (peak, Hs/2)
    tags: tuple[str, ...] = field(default=())

    def told(self, t: float) -> tuple:
        """What the sea-state inputs tell the filter at time ``t``, as numbers.

        Only what the filter is told; the truth's own sea is simulated here, from its own spectrum (the
        evaluation builds the model's sea types from it).

        Parameters
        ----------
        t : float
            Time, s.

        Returns
        -------
        tuple
            ('regular', omega rad/s, amplitude m) or ('spectral', Hs m, Tp = 2 pi / omega s, gamma).
        """
        if self.sea == 'regular':
            w = self.step_omega if self.step_time is not None and t >= self.step_time else self.omega
            return ('regular', w, self.amplitude)
        if self.tell == 'regular':                      # the node before issue 11: frequency and amplitude only
            return ('regular', self.omega, self.hs / 2.0)
        return ('spectral', self.hs, 2.0 * math.pi / self.omega, self.gamma)


@dataclass
class TruthRun:
    """Sampled truth and measurements of ``N`` runs at ``K + 1`` times.

    Attributes
    ----------
    t : numpy.ndarray
        (K+1,) sample times, s.
    roll : numpy.ndarray
        (K+1, N) true roll, rad.
    yaw : numpy.ndarray
        (K+1, N) true total heading, unwrapped, rad.
    roll_meas : numpy.ndarray
        (K+1, N) measured roll, rad.
    yaw_meas : numpy.ndarray
        (K+1, N) measured heading, wrapped to [-pi, pi), rad.
    info : dict
        What the truth used (reference frequency, quadratic coefficient, growth rate; units in the names).
    roll_rate, yaw_rate : numpy.ndarray or None
        (K+1, N) true roll and heading rates, rad/s (None where a truth does not give them).
    """

    t: np.ndarray          # (K+1,) s
    roll: np.ndarray       # (K+1, N) rad
    yaw: np.ndarray        # (K+1, N) rad, total heading, unwrapped
    roll_meas: np.ndarray  # (K+1, N) rad
    yaw_meas: np.ndarray   # (K+1, N) rad, wrapped to [-pi, pi)
    info: dict
    roll_rate: np.ndarray | None = None   # (K+1, N) rad/s
    yaw_rate: np.ndarray | None = None    # (K+1, N) rad/s


class TruthShip:
    """The truth's hydrodynamics: its own 2x2 complex solves on (possibly mismatched) coefficients.

    Parameters
    ----------
    vessel : Vessel
        The vessel (its data only).
    sc : Scenario
        The scenario, for its mismatch factors and damping.
    """

    def __init__(self, vessel: Vessel, sc: Scenario) -> None:
        self.vessel, self.sc = vessel, sc
        self.c44 = vessel.C44 * sc.gm_factor
        lo, hi = vessel.omega_range
        w = math.sqrt(self.c44 / (vessel.I44 + vessel.coefficients(0.7, out_of_range='clamp').A44 * sc.a44_factor))
        for _ in range(60):
            c = vessel.coefficients(min(max(w, lo), hi))
            w = math.sqrt(self.c44 / (vessel.I44 + float(c.A44) * sc.a44_factor))
        self.w_ref = min(max(w, lo), hi)
        self.b44_lin = 0.0
        m_ref, _ = self.matrices(self.w_ref)
        self.b44_lin = sc.lin_zeta * 2.0 * math.sqrt(self.c44 * m_ref[0, 0, 0])
        self.mass, self.damp = self.matrices(self.w_ref)
        self.mass = self.mass[0]
        self.damp = self.damp[0]
        self.minv = np.linalg.inv(self.mass)
        self.b44q = 0.75 * math.pi * sc.quad_zeta * self.mass[0, 0] / TEN_DEG
        a = np.zeros((4, 4))
        a[:2, 2:] = np.eye(2)
        a[2:, :2] = -self.minv @ np.diag([self.c44, 0.0])
        a[2:, 2:] = -self.minv @ self.damp
        ev = np.linalg.eigvals(a)
        self.linear_growth = float(ev[np.abs(ev.imag) > 1e-9].real.max())   # 1/s of the roll mode, < 0

    def matrices(self, omega: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """The truth's mass and damping matrices (roll, yaw) at ``omega``.

        Parameters
        ----------
        omega : array_like
            Frequencies, rad/s (clamped to the table).

        Returns
        -------
        tuple of numpy.ndarray
            (K, 2, 2) mass (kg m^2) and damping (kg m^2/s).
        """
        c = self.vessel.coefficients(np.atleast_1d(omega), out_of_range='clamp')
        v, f = self.vessel, self.sc
        m = np.empty((c.omega.size, 2, 2))
        m[:, 0, 0] = v.I44 + c.A44 * f.a44_factor
        m[:, 0, 1] = m[:, 1, 0] = -v.I46 + c.A46
        m[:, 1, 1] = v.I66 + c.A66
        b = np.empty_like(m)
        b[:, 0, 0] = c.B44 * f.b44_factor + self.b44_lin
        b[:, 0, 1] = b[:, 1, 0] = c.B46
        b[:, 1, 1] = c.B66
        return m, b

    def equivalent_force(self, omega: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """The equivalent force on the reference matrices and the linear RAO at ``omega``.

        Parameters
        ----------
        omega : array_like
            Wave frequencies, rad/s.

        Returns
        -------
        tuple of numpy.ndarray
            (K, 2) complex F_eq per m of wave amplitude (N m/m) and the (K, 2) linear RAO (roll, yaw; rad/m).
        """
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        c = self.vessel.coefficients(omega, out_of_range='clamp')
        m, b = self.matrices(omega)
        rest = np.zeros((2, 2))
        rest[0, 0] = self.c44
        w = omega[:, None, None]
        h = -w ** 2 * m + 1j * w * b + rest
        rao = np.linalg.solve(h, np.stack([c.F4, c.F6], axis=-1)[..., None])[..., 0]
        h_ref = -w ** 2 * self.mass + 1j * w * self.damp + rest
        return (h_ref @ rao[..., None])[..., 0], rao


def _components(ship, sc, rng, runs):
    """Per run: frequencies (N, K), complex amplitudes (N, K) of the wave elevation at the origin."""
    if sc.sea == 'regular':
        w = np.full((runs, 1), sc.omega)
        a = sc.amplitude * np.exp(1j * rng.uniform(-math.pi, math.pi, (runs, 1)))
        return w, a
    lo, hi = ship.vessel.omega_range
    edges = np.linspace(lo, hi, sc.components + 1)
    dw = edges[1] - edges[0]
    w = edges[:-1] + dw * rng.uniform(0.0, 1.0, (runs, sc.components))
    amp = np.sqrt(2.0 * jonswap(w, sc.hs, sc.omega, sc.gamma) * dw)
    return w, amp * np.exp(1j * rng.uniform(-math.pi, math.pi, w.shape))


def _turn_profile(sc, t):
    """Commanded heading change psi_c and its first two derivatives at times t (cosine ramp)."""
    if sc.turn == 0.0:
        z = np.zeros_like(t)
        return z, z, z
    u = np.clip((t - sc.turn_time) / sc.turn_duration, 0.0, 1.0)
    inside = (t > sc.turn_time) & (t < sc.turn_time + sc.turn_duration)
    k = math.pi / sc.turn_duration
    psi = 0.5 * sc.turn * (1.0 - np.cos(math.pi * u))
    rate = np.where(inside, 0.5 * sc.turn * k * np.sin(math.pi * u), 0.0)
    acc = np.where(inside, 0.5 * sc.turn * k * k * np.cos(math.pi * u), 0.0)
    return psi, rate, acc


def _wander(sc, t, rng, runs):
    """(K+1, N) an autopilot's heading wander, rad, and its rate, rad/s: a sum of sinusoids at ``wander_periods``
    with equal amplitudes (stationary std ``heading_wander``) and random phases per run. Added to the heading alone:
    at a wander of tenths of a degree the beam-sea excitation's cos(psi - psi_0) is 1 to 1e-4.
    """
    periods = np.asarray(sc.wander_periods, dtype=float)
    amp = sc.heading_wander * math.sqrt(2.0 / periods.size)
    phase = rng.uniform(-math.pi, math.pi, (runs, periods.size))
    w = 2 * math.pi / periods[None, None, :]
    arg = w * t[:, None, None] + phase[None]
    return amp * np.sin(arg).sum(axis=2), amp * (w * np.cos(arg)).sum(axis=2)


def simulate(vessel: Vessel, sc: Scenario, duration: float, rate: float, runs: int, rng: np.random.Generator,
             roll_sigma: float, yaw_sigma: float, substeps: int = 4) -> TruthRun:
    """``runs`` realizations of scenario ``sc`` sampled at ``rate`` for ``duration``.

    Parameters
    ----------
    vessel : Vessel
        The vessel (its data only).
    sc : Scenario
        The scenario.
    duration : float
        Record length, s.
    rate : float
        Sample rate, Hz.
    runs : int
        Realizations.
    rng : numpy.random.Generator
        The random source.
    roll_sigma, yaw_sigma : float
        Measurement noise standard deviations, rad.
    substeps : int
        RK4 steps per sample interval.

    Returns
    -------
    TruthRun
        Truth and measurements, rad.
    """
    ship = TruthShip(vessel, sc)
    dt = 1.0 / (rate * substeps)
    steps = int(round(duration * rate))
    w, amp = _components(ship, sc, rng, runs)
    feq, rao = ship.equivalent_force(w.reshape(-1))
    feq, rao = feq.reshape(runs, -1, 2), rao.reshape(runs, -1, 2)
    coef = amp[..., None] * feq                                   # (N, K, 2) complex force amplitudes
    if sc.step_time is not None:
        f2, r2 = ship.equivalent_force(np.full(runs, sc.step_omega))
        # phase continuous at the step: e^{i(w1 ts + e)} = e^{i(w2 ts + e2)}
        amp2 = amp[:, 0] * np.exp(1j * (sc.omega - sc.step_omega) * sc.step_time)
        coef2 = amp2[:, None] * f2
    nonlinear = sc.quad_zeta > 0
    warm = sc.warmup if (nonlinear and sc.start == 'steady') else 0.0
    t0 = -warm
    # initial state: the linear periodic response (or rest), at t0
    x = np.zeros((runs, 4))                                      # [X4, X6, X4', X6']
    if sc.start == 'steady':
        ph = amp[..., None] * rao * np.exp(1j * w[..., None] * t0)
        x[:, 0:2] = np.real(ph.sum(axis=1))
        x[:, 2:4] = np.real((1j * w[..., None] * ph).sum(axis=1))
    x[:, 0] += sc.heel
    m_heel = ship.c44 * sc.heel
    minv, c44, b44q = ship.minv, ship.c44, ship.b44q
    m66, b66 = ship.mass[1, 1], ship.damp[1, 1]
    # The equations solved for the accelerations: a = M^-1 (cos(X6) F(t) + [r, N(t)] - B x') with
    # r = M_heel - C44 X4 - B44q |X4'| X4' and N(t) the turning moment (the cosine only with a turn: the beam-sea
    # excitation leaves with the heading). Written as x' = A x + [0, cos(X6) G(t) + c(t)] - B44q |X4'| X4' [0, e4]
    # with A the linear part (C44 and B through M^-1), G = M^-1 F, c = N(t) e6 + M_heel e4 and e_j = M^-1 e_j:
    # what depends on time alone (G, c at every stage time) is evaluated for a block of steps at once,
    # vectorized; the step loop keeps only what depends on the state.
    e4, e6 = minv[:, 0], minv[:, 1]                              # M^-1 e4, M^-1 e6
    a = np.zeros((4, 4))
    a[0, 2] = a[1, 3] = 1.0
    a[2:, 0] = -c44 * e4
    a[2:, 2:] = -minv @ ship.damp
    a_t = a.T.copy()
    turn = bool(sc.turn)

    rotate = {0.0: 1.0, 0.5: np.exp(1j * w * (0.5 * dt)), 1.0: np.exp(1j * w * dt)}

    def forces(ts, stage):
        """(T, N, 2) at the times ts + stage dt: G(t), plus c(t) unless the ship turns (then the cosine acts on
        G alone). The wave phases at the half and full step are those at ts turned by w dt / 2 and w dt.
        """
        t = ts + stage * dt
        phase = np.exp(1j * w[None] * ts[:, None, None]) * rotate[stage]
        f = np.real(np.einsum('tnk,nkd->tnd', phase, coef))
        if sc.step_time is not None:
            late = t >= sc.step_time
            f[late] = np.real(coef2[None] * np.exp(1j * sc.step_omega * t[late])[:, None, None])
        g = f @ minv.T
        _, r_c, a_c = _turn_profile(sc, t)
        c = (m66 * a_c + b66 * r_c)[:, None] * e6 + m_heel * e4     # (T, 2)
        return (g, c[:, None, :]) if turn else (g + c[:, None, :], None)

    def deriv(x, g, c):
        out = np.dot(x, a_t)
        if turn:
            g = np.cos(x[:, 1:2]) * g + c
        if b44q:
            v4 = x[:, 2:3]
            g = g - (b44q * np.abs(v4) * v4) * e4
        out[:, 2:] += g
        return out

    # the start time of every RK4 step, accumulated as the samples are taken: warm-up from t0, then from each
    # sample time k / rate, ``substeps`` steps of dt
    n_warm = int(round(warm / dt))
    starts = [t0 + 0.0] * n_warm
    t = t0
    for i in range(n_warm):
        starts[i] = t
        t += dt
    for k in range(steps):
        t = k / rate
        for _ in range(substeps):
            starts.append(t)
            t += dt
    starts = np.array(starts)
    out = np.empty((steps + 1, runs, 4))                          # X4, X6, X4', X6'
    step, record = 0, 0
    if n_warm == 0:
        out[0] = x
        record = 1
    block = max(16, 2 ** 18 // max(1, runs * w.shape[1]))
    half, sixth = 0.5 * dt, dt / 6.0
    while step < len(starts):
        ts = starts[step:step + block]
        (g0, c0), (gh, ch), (g1, c1) = forces(ts, 0.0), forces(ts, 0.5), forces(ts, 1.0)
        if not turn:
            c0 = ch = c1 = [None] * len(ts)
        for j in range(len(ts)):
            k1 = deriv(x, g0[j], c0[j])
            k2 = deriv(x + half * k1, gh[j], ch[j])
            k3 = deriv(x + half * k2, gh[j], ch[j])
            k4 = deriv(x + dt * k3, g1[j], c1[j])
            x = x + sixth * (k1 + 2.0 * (k2 + k3) + k4)
            step += 1
            if step == n_warm and record == 0:
                out[0] = x
                record = 1
            elif step > n_warm and (step - n_warm) % substeps == 0:
                out[record] = x
                record += 1
    psi0 = rng.uniform(-math.pi, math.pi, runs)
    yaw, yaw_rate = out[..., 1] + psi0, out[..., 3].copy()
    if sc.heading_wander > 0:
        wander, wander_rate = _wander(sc, np.arange(steps + 1) / rate, rng, runs)
        yaw, yaw_rate = yaw + wander, yaw_rate + wander_rate
    roll_meas = out[..., 0] + roll_sigma * rng.standard_normal((steps + 1, runs))
    yaw_meas = wrap_angle(yaw + yaw_sigma * rng.standard_normal((steps + 1, runs)))
    info = {'w_ref_rad_per_s': ship.w_ref, 'b44q_kg_m2': ship.b44q, 'linear_growth_per_s': ship.linear_growth,
            'roll_std_rad': float(np.std(out[..., 0] - sc.heel)),
            'yaw_rate_std_rad_per_s': float(np.std(np.diff(out[..., 1], axis=0)) * rate)}
    return TruthRun(t=np.arange(steps + 1) / rate, roll=out[..., 0], yaw=yaw, roll_meas=roll_meas,
                    yaw_meas=yaw_meas, info=info, roll_rate=out[..., 2].copy(), yaw_rate=yaw_rate)


def with_changes(sc: Scenario, **kw: object) -> Scenario:
    """A copy of ``sc`` with some fields changed.

    Parameters
    ----------
    sc : Scenario
        The scenario.
    **kw : object
        New values of its fields.

    Returns
    -------
    Scenario
        The changed copy.
    """
    return replace(sc, **kw)
