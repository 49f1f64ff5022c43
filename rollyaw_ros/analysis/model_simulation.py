"""The ship in waves in the time domain: the truth the demo's simulated IMU reports (and the Monte Carlo's).

Two seas:

* :class:`SeaSimulator`, a regular wave whose frequency may change. A vessel without quadratic roll damping
  is solved exactly, piecewise in time, on the full (every-term) model of :mod:`rollyaw_ros.core.groups`.
  A vessel with quadratic damping B44q |X4'| X4' is integrated (RK4, steps <= ``max_step``) on the
  equations of motion with the coefficients at the current wave frequency, the true nonlinear moment
  included (:class:`FrozenShip`); quasi-static in frequency like the exact path.
* :class:`IrregularSeaSimulator`, a spectral sea of ``n_components`` (>= 100) wave components with random
  phases, each with the coefficients at its own frequency. The response is split exactly as
  x = x_eq + d: x_eq = sum_k a_k Re(Z_eq(w_k) e^{i(w_k t + phi_k)}) is the stationary response of the
  stochastically linearized vessel (frequency-dependent coefficients, each component at its own frequency),
  and d obeys the equations of motion frozen at w_ref (the peak of the roll response spectrum) with the
  equivalent damping, driven by the residual moment -(B44q |X4'| X4' - dB44 X4'). For frequency-independent
  coefficients x is then the exact solution of the nonlinear equation, whatever dB44; otherwise only the
  small residual feels the frozen coefficients. Without quadratic damping d = 0 and x is exact.

This is the demo's truth model; it shares no code with the filter's (:mod:`rollyaw_ros.estimation`), but
it uses the same vessel data and the core's RAO.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import expm

from ..core.damping import equivalent_vessel, quadratic_coefficient
from ..core.errors import InputError
from ..core.groups import group_model
from ..core.rao import coupled_rao
from ..core.response_spectra import RollYawResponse, SpectralGrid
from ..core.seastate import RegularWave
from ..core.timedomain import augmented, make_forcing, steady_state

if TYPE_CHECKING:
    from ..core.groups import ReducedModel
    from ..core.seastate import SpectralSea, TabulatedSpectrum
    from ..core.vessel import Vessel

MAX_STEP = 0.05          # s, longest RK4 step of the nonlinear paths
MIN_COMPONENTS = 100


class FrozenShip:
    """M x'' + B x' + C x + [B44q |x4'| x4', 0] = u(t) on y = [X4, X4', X6, X6'], coefficients at omega_ref.

    M = M + A(omega_ref), B = B(omega_ref) with ``extra_b44`` added to B44, C = diag(C44, 0).
    Vectorized: y has shape (..., 4) and u (..., 2) (N m).

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    omega_ref : float
        Frequency of the frozen coefficients, rad/s.
    b44q : float or None
        Quadratic roll damping, N m s^2 (None: the vessel's).
    extra_b44 : float
        Linear roll damping added to B44, kg m^2/s.
    out_of_range : str
        'error' or 'clamp' for ``omega_ref`` outside the table.
    """

    def __init__(self, vessel: Vessel, omega_ref: float, b44q: float | None = None, extra_b44: float = 0.0,
                 out_of_range: str = 'error') -> None:
        coef = vessel.coefficients(np.atleast_1d(float(omega_ref)), out_of_range=out_of_range)
        mass, damp, restoring = (m[0] for m in coef.matrices())
        damp = damp.copy()
        damp[0, 0] += float(extra_b44)
        self.omega_ref = float(omega_ref)
        self.minv = np.linalg.inv(mass)
        self.damping = damp
        self.restoring = restoring
        self.b44q = quadratic_coefficient(vessel) if b44q is None else float(b44q)
        self.F = np.array([complex(coef.F4[0]), complex(coef.F6[0])])

    def derivative(self, y: np.ndarray, u: np.ndarray) -> np.ndarray:
        """dy/dt of the frozen equations.

        Parameters
        ----------
        y : numpy.ndarray
            (..., 4) state [X4 rad, X4' rad/s, X6 rad, X6' rad/s].
        u : numpy.ndarray
            (..., 2) roll and yaw moments, N m.

        Returns
        -------
        numpy.ndarray
            (..., 4), per s.
        """
        x, v = y[..., 0::2], y[..., 1::2]
        force = u - v @ self.damping.T - x @ self.restoring.T
        force[..., 0] -= self.b44q * np.abs(v[..., 0]) * v[..., 0]
        acc = force @ self.minv.T
        out = np.empty_like(y)
        out[..., 0::2], out[..., 1::2] = v, acc
        return out

    def rk4(self, y: np.ndarray, dt: float, u0: np.ndarray, uh: np.ndarray, u1: np.ndarray) -> np.ndarray:
        """One classical Runge-Kutta step of ``dt`` with the forcing at t, t + dt/2 and t + dt.

        Parameters
        ----------
        y : numpy.ndarray
            (..., 4) state.
        dt : float
            Step, s.
        u0, uh, u1 : numpy.ndarray
            (..., 2) moments at t, t + dt/2, t + dt, N m.

        Returns
        -------
        numpy.ndarray
            The state after the step.
        """
        k1 = self.derivative(y, u0)
        k2 = self.derivative(y + 0.5 * dt * k1, uh)
        k3 = self.derivative(y + 0.5 * dt * k2, uh)
        k4 = self.derivative(y + dt * k3, u1)
        return y + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


class SeaSimulator:
    """The ship under a regular wave whose frequency may change (see the module docstring).

    State z = [X4, X4', X6, X6', cos(phi), sin(phi)] with phi the wave phase (0 at the start: elevation
    D cos(omega t)); the wave oscillator carries the phase continuously across frequency changes. The ship
    starts in the steady state of the first wave it meets (it has been at sea, not dropped into the water
    at rest), given by :meth:`start`; without it the first :meth:`step` starts from rest. With quadratic
    damping the start is the harmonic-linearization steady state (the periodic solution to within its
    higher harmonics, which then settle).

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    max_step : float
        Largest integration step, s.
    """

    def __init__(self, vessel: Vessel, max_step: float = MAX_STEP) -> None:
        self.vessel = vessel
        self.nonlinear = quadratic_coefficient(vessel) > 0
        self.max_step = float(max_step)
        self.z = np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0])
        self._key = None
        self._phi = None
        self._ship = None

    @staticmethod
    def steady_state(model: ReducedModel, amplitude: float) -> np.ndarray:
        """Real state x(0) = Re(Xs) of the periodic forced response to D cos(omega t) (phase 0).

        Parameters
        ----------
        model : ReducedModel
            The group model at the wave frequency.
        amplitude : float
            Wave amplitude D, m.

        Returns
        -------
        numpy.ndarray
            The state, rad and rad/s.
        """
        return steady_state(model, make_forcing(model, 'harmonic', amplitude)).real

    def start(self, omega: float, amplitude: float) -> None:
        """Put the ship in the steady state of a wave of ``omega`` and ``amplitude``, phase 0.

        Parameters
        ----------
        omega : float
            Wave frequency, rad/s.
        amplitude : float
            Wave amplitude, m.
        """
        vessel = self.vessel
        if self.nonlinear:
            vessel, _ = equivalent_vessel(vessel, RegularWave(omega, amplitude))
        self.z = np.concatenate([self.steady_state(group_model(vessel, omega, case='full'), amplitude),
                                 [1.0, 0.0]])

    def step(self, omega: float, amplitude: float, dt: float) -> np.ndarray:
        """Advance by ``dt`` under the wave of ``omega`` and ``amplitude`` (phase continuous).

        Parameters
        ----------
        omega : float
            Wave frequency, rad/s.
        amplitude : float
            Wave amplitude, m.
        dt : float
            Time step, s.

        Returns
        -------
        numpy.ndarray
            [X4, X4', X6, X6'] (rad, rad/s).
        """
        if self.nonlinear:
            return self._step_nonlinear(omega, amplitude, dt)
        key = (round(omega, 9), amplitude, dt)
        if key != self._key:
            model = group_model(self.vessel, omega, case='full')
            az, _ = augmented(model, make_forcing(model, 'harmonic', amplitude))
            self._phi, self._key = expm(az * dt), key
        self.z = self._phi @ self.z
        c, s = self.z[4], self.z[5]
        norm = math.hypot(c, s)
        self.z[4], self.z[5] = c / norm, s / norm
        return self.z[:4]

    def _step_nonlinear(self, omega, amplitude, dt):
        if self._ship is None or self._ship.omega_ref != round(float(omega), 9):
            self._ship = FrozenShip(self.vessel, round(float(omega), 9))
        ship = self._ship
        n = max(1, int(math.ceil(dt / self.max_step - 1e-9)))
        h = dt / n
        g = float(amplitude) * ship.F
        y = self.z[:4].copy()
        phase0 = complex(self.z[4], self.z[5])
        rot_h, rot = np.exp(0.5j * omega * h), np.exp(1j * omega * h)
        for _ in range(n):
            e0 = phase0
            u0, uh, u1 = ((g * e).real for e in (e0, e0 * rot_h, e0 * rot))
            y = ship.rk4(y, h, u0, uh, u1)
            phase0 = e0 * rot
        phase0 /= abs(phase0)
        self.z[:4] = y
        self.z[4], self.z[5] = phase0.real, phase0.imag
        return self.z[:4]


def wave_components(sea: SpectralSea | TabulatedSpectrum, lo: float, hi: float, n: int, rng: np.random.Generator
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``n`` random-frequency wave components of ``sea`` over [lo, hi].

    Equal bins of width dw = (hi - lo)/n, one frequency drawn uniformly in each (no repeat period), amplitude
    sqrt(2 S dw), phase uniform in [0, 2 pi).

    Parameters
    ----------
    sea : SpectralSea or TabulatedSpectrum
        The sea.
    lo, hi : float
        The band, rad/s.
    n : int
        Components.
    rng : numpy.random.Generator
        The random source.

    Returns
    -------
    tuple of numpy.ndarray
        (omega rad/s, amplitude m, phase rad).

    Raises
    ------
    InputError
        For fewer than MIN_COMPONENTS components.
    """
    if n < MIN_COMPONENTS:
        raise InputError(f'an irregular sea needs at least {MIN_COMPONENTS} components, got {n}')
    dw = (hi - lo) / n
    omega = lo + dw * (np.arange(n) + rng.uniform(0.0, 1.0, n))
    amp = np.sqrt(2.0 * sea.spectrum(omega) * dw)
    return omega, amp, rng.uniform(0.0, 2.0 * np.pi, n)


class IrregularSeaSimulator:
    """The ship in an irregular (spectral) sea, :attr:`t` from 0 (see the module docstring).

    Components only inside the vessel's table (the part of the wave energy outside is in
    :attr:`outside_fraction`). :meth:`step` advances by ``dt`` and returns [X4, X4', X6, X6'] (rad, rad/s);
    :meth:`elevation` is the simulated wave at the origin.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    sea : SpectralSea or TabulatedSpectrum
        A :class:`~rollyaw_ros.core.seastate.SpectralSea` or :class:`~rollyaw_ros.core.seastate.TabulatedSpectrum`.
    n_components : int
        Wave components.
    seed : int
        Seed of the components.
    max_step : float
        Largest integration step, s.

    Raises
    ------
    InputError
        For fewer than MIN_COMPONENTS components.
    """

    def __init__(self, vessel: Vessel, sea: SpectralSea | TabulatedSpectrum, n_components: int = 200, seed: int = 0,
                 max_step: float = MAX_STEP) -> None:
        self.vessel = vessel
        self.sea = sea
        self.max_step = float(max_step)
        rng = np.random.default_rng(seed)
        lo, hi = vessel.omega_range
        self.omega, self.amplitude, self.phase = wave_components(sea, lo, hi, int(n_components), rng)
        grid = SpectralGrid.over(vessel)
        inside = float(grid.moment(sea.spectrum(grid.omega), 0))
        self.outside_fraction = max(0.0, 1.0 - inside / sea.m0) if sea.m0 > 0 else 0.0
        eq, self.linearization = equivalent_vessel(vessel, sea, grid)
        z4, z6 = coupled_rao(eq.coefficients(self.omega))
        # Complex amplitudes of x_eq = Re(sum c e^{i w t}) for [X4, X4', X6, X6'].
        base = self.amplitude * np.exp(1j * self.phase)
        self._c = np.stack([base * z4, 1j * self.omega * base * z4, base * z6, 1j * self.omega * base * z6])
        self.b44q = quadratic_coefficient(vessel)
        self.b44_eq = self.linearization.B44_eq
        self.omega_ref = None
        self._ship = None
        if self.b44q > 0:
            resp = RollYawResponse.from_coefficients(eq.coefficients(grid.omega))
            s_roll = np.abs(resp.roll()) ** 2 * sea.spectrum(grid.omega)
            self.omega_ref = float(grid.omega[int(np.argmax(s_roll))])
            self._ship = FrozenShip(vessel, self.omega_ref, b44q=self.b44q, extra_b44=self.b44_eq)
        self.t = 0.0
        self.d = np.zeros(4)

    def linear_state(self, t: ArrayLike) -> np.ndarray:
        """x_eq at times ``t``.

        Parameters
        ----------
        t : array_like
            Times, s.

        Returns
        -------
        numpy.ndarray
            t.shape + (4,), rad and rad/s.
        """
        t = np.asarray(t, dtype=float)
        e = np.exp(1j * np.multiply.outer(t, self.omega))
        return (e @ self._c.T).real

    def elevation(self, t: ArrayLike) -> np.ndarray:
        """Wave elevation at the origin from the simulated components.

        Parameters
        ----------
        t : array_like
            Times, s.

        Returns
        -------
        numpy.ndarray
            Elevation, m, the shape of ``t``.
        """
        t = np.asarray(t, dtype=float)
        return (self.amplitude * np.cos(np.multiply.outer(t, self.omega) + self.phase)).sum(axis=-1)

    def state(self) -> np.ndarray:
        """[X4, X4', X6, X6'] now (rad, rad/s)."""
        return self.linear_state(self.t) + self.d

    def step(self, dt: float) -> np.ndarray:
        """Advance by ``dt``.

        Parameters
        ----------
        dt : float
            Time step, s.

        Returns
        -------
        numpy.ndarray
            [X4, X4', X6, X6'] (rad, rad/s).
        """
        dt = float(dt)
        if self._ship is not None:
            n = max(1, int(math.ceil(dt / self.max_step - 1e-9)))
            h = dt / n
            times = self.t + h * np.arange(0, 2 * n + 1) / 2.0
            v4 = self.linear_state(times)[:, 1]
            for i in range(n):
                self.d = self._rk4_residual(self.d, h, v4[2 * i], v4[2 * i + 1], v4[2 * i + 2])
        self.t += dt
        return self.state()

    def _rk4_residual(self, d, h, v0, vh, v1):
        ship = self._ship

        def f(y, v_eq):
            v = v_eq + y[1]
            u = np.array([-(self.b44q * abs(v) * v - self.b44_eq * v), 0.0])
            # the frozen ship's own quadratic term is off here: the residual carries all of it
            x, vel = y[0::2], y[1::2]
            acc = ship.minv @ (u - ship.damping @ vel - ship.restoring @ x)
            return np.array([vel[0], acc[0], vel[1], acc[1]])

        k1 = f(d, v0)
        k2 = f(d + 0.5 * h * k1, vh)
        k3 = f(d + 0.5 * h * k2, vh)
        k4 = f(d + h * k3, v1)
        return d + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
