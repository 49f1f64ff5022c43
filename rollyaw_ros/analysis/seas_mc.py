"""Time-domain Monte Carlo of roll in a spectral sea: the check of :mod:`rollyaw_ros.core.statistics`.

Two independent time-domain models, both on components at the exact frequencies of an FFT grid
(w_k = k dw, dw = 2 pi / T, random phases, amplitudes sqrt(2 S(w_k) dw)), so one record of length T is
one period of a stationary Gaussian-like process and is synthesized by an inverse real FFT:

* :func:`linear_records`: the linear system (frequency-dependent coefficients, each component at its own
  frequency): x(t) = sum_k a_k Re(Z(w_k) e^{i(w_k t + phi_k)}), i.e. the steady response of the linear
  equations to the irregular wave, evaluated exactly;
* :func:`nonlinear_records`: the equations of motion with the TRUE quadratic moment B44q |X4'| X4'
  (:class:`~rollyaw_ros.analysis.model_simulation.FrozenShip`, coefficients frozen at one frequency: exact for a
  vessel whose table does not depend on frequency), integrated by RK4 over an ensemble of realizations at
  once from rest; whole periods of the forcing are discarded as the transient, then one period is kept.

:func:`record_statistics` counts what the spectral statistics predict: the variance of roll (m0), of its
rate (m2) and the rate of upcrossings of levels.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError
from ..core.rao import coupled_rao
from .model_simulation import FrozenShip

if TYPE_CHECKING:
    from ..core.seastate import SpectralSea, TabulatedSpectrum
    from ..core.vessel import Vessel


def fft_components(vessel: Vessel, sea: SpectralSea | TabulatedSpectrum, duration: float, dt: float
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """The FFT-grid wave components inside the vessel table for a record of ``duration`` sampled every ``dt``.

    The table must lie below the Nyquist frequency pi/dt.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    sea : SpectralSea or TabulatedSpectrum
        The sea.
    duration : float
        Record length, s.
    dt : float
        Sample interval, s.

    Returns
    -------
    tuple
        (omega rad/s, amplitude m, FFT indices, samples n).

    Raises
    ------
    InputError
        When the Nyquist frequency is below the table end.
    """
    n = int(round(duration / dt))
    dw = 2.0 * math.pi / (n * dt)
    lo, hi = vessel.omega_range
    if hi >= math.pi / dt:
        raise InputError(f'dt {dt:g} s: the Nyquist frequency {math.pi / dt:g} rad/s is below the table end {hi:g}')
    k = np.arange(int(math.ceil(lo / dw - 1e-9)), int(math.floor(hi / dw + 1e-9)) + 1)
    omega = k * dw
    return omega, np.sqrt(2.0 * sea.spectrum(omega) * dw), k, n


def _synthesize(n, k, coeffs):
    """Real signals sum_k Re(c_k e^{i w_k t}) on the n-point grid, for coeffs of shape (..., len(k))."""
    spec = np.zeros(coeffs.shape[:-1] + (n // 2 + 1,), dtype=complex)
    spec[..., k] = coeffs
    return np.fft.irfft(spec, n=n, axis=-1) * (n / 2.0)


def linear_records(vessel: Vessel, sea: SpectralSea | TabulatedSpectrum, duration: float, dt: float,
                   realizations: int = 1, seed: int = 0, random_amplitudes: bool = False
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(t, roll, roll rate, yaw) records of the linear system.

    Deterministic amplitudes sqrt(2 S dw) with random phases (the usual wave synthesis: the variance of a
    record is then the discrete sum, by Parseval), or with ``random_amplitudes`` complex Gaussian
    coefficients of the same mean square (Rayleigh amplitudes: a Gaussian process, whose record variance
    scatters like a real measurement's).

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    sea : SpectralSea or TabulatedSpectrum
        The sea.
    duration : float
        Record length, s.
    dt : float
        Sample interval, s.
    realizations : int
        Records.
    seed : int
        Seed.
    random_amplitudes : bool
        Rayleigh amplitudes instead of deterministic ones.

    Returns
    -------
    tuple of numpy.ndarray
        t (n,) s; roll, roll rate, yaw (realizations, n) in rad, rad/s, rad.
    """
    omega, amp, k, n = fft_components(vessel, sea, duration, dt)
    z4, z6 = coupled_rao(vessel.coefficients(omega))
    rng = np.random.default_rng(seed)
    shape = (realizations, omega.size)
    if random_amplitudes:
        base = amp * (rng.standard_normal(shape) + 1j * rng.standard_normal(shape)) / math.sqrt(2.0)
    else:
        base = amp * np.exp(1j * rng.uniform(0.0, 2.0 * np.pi, shape))
    roll = _synthesize(n, k, base * z4)
    rate = _synthesize(n, k, base * z4 * 1j * omega)
    yaw = _synthesize(n, k, base * z6)
    return dt * np.arange(n), roll, rate, yaw


def nonlinear_records(vessel: Vessel, sea: SpectralSea | TabulatedSpectrum, duration: float, dt: float,
                      realizations: int, seed: int = 0, transient: float = 300.0, omega_ref: float | None = None
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, roll, roll rate) of the nonlinear equations (true quadratic damping), frozen at ``omega_ref``.

    RK4 with step ``dt`` from rest; the records are the last ``duration`` s, which is exactly one period of the
    forcing (components on the FFT grid of ``duration``).

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    sea : SpectralSea or TabulatedSpectrum
        The sea.
    duration : float
        Record length, s.
    dt : float
        RK4 step and sample interval, s.
    realizations : int
        Records.
    seed : int
        Seed.
    transient : float
        Time simulated before the record, s.
    omega_ref : float or None
        Frequency of the frozen coefficients, rad/s (None: the table middle).

    Returns
    -------
    tuple of numpy.ndarray
        t (n,) s; roll and roll rate (realizations, n) in rad and rad/s.
    """
    lo, hi = vessel.omega_range
    ship = FrozenShip(vessel, 0.5 * (lo + hi) if omega_ref is None else omega_ref)
    omega, amp, k, n = fft_components(vessel, sea, duration, dt / 2.0)
    coef = vessel.coefficients(omega)
    rng = np.random.default_rng(seed)
    base = amp * np.exp(1j * rng.uniform(0.0, 2.0 * np.pi, (realizations, omega.size)))
    u = np.stack([_synthesize(n, k, base * coef.F4), _synthesize(n, k, base * coef.F6)], axis=-1)
    steps = n // 2                                   # RK4 steps per period
    start = int(math.ceil(transient / duration)) * steps if transient > 0 else 0
    y = np.zeros((realizations, 4))
    roll = np.empty((realizations, steps))
    rate = np.empty_like(roll)
    for i in range(start + steps):
        j = 2 * (i % steps)
        if i >= start:
            roll[:, i - start], rate[:, i - start] = y[:, 0], y[:, 1]
        y = ship.rk4(y, dt, u[:, j], u[:, j + 1], u[:, (j + 2) % n])
    return dt * np.arange(steps), roll, rate


@dataclass(frozen=True)
class RecordStatistics:
    """Sample statistics of roll records.

    Attributes
    ----------
    m0 : float
        Sample variance of roll about its mean, rad^2.
    m2 : float
        Sample variance of the roll rate, rad^2/s^2.
    levels : numpy.ndarray
        Levels, rad.
    upcrossing_rate : numpy.ndarray
        Counted upcrossings of each level per unit time, 1/s.
    upcrossings : numpy.ndarray
        Counts.
    duration : float
        Total time counted, s.
    """

    m0: float                 # rad^2, sample variance of roll about its mean
    m2: float                 # rad^2/s^2, sample variance of the roll rate
    levels: np.ndarray        # rad
    upcrossing_rate: np.ndarray   # 1/s, counted upcrossings of each level per unit time
    upcrossings: np.ndarray   # counts
    duration: float           # s, total time counted


def record_statistics(t: np.ndarray, roll: np.ndarray, rate: np.ndarray, levels: ArrayLike) -> RecordStatistics:
    """Sample m0, m2 and counted upcrossing rates of ``levels`` over every record (rows).

    Parameters
    ----------
    t : numpy.ndarray
        Times, s.
    roll : numpy.ndarray
        (records, n) roll, rad.
    rate : numpy.ndarray
        (records, n) roll rate, rad/s.
    levels : array_like
        Levels, rad.

    Returns
    -------
    RecordStatistics
        The statistics.
    """
    roll = np.atleast_2d(roll)
    rate = np.atleast_2d(rate)
    dt = float(t[1] - t[0])
    x = roll - roll.mean(axis=1, keepdims=True)
    counts = np.array([np.sum((x[:, :-1] < a) & (x[:, 1:] >= a)) for a in np.atleast_1d(levels)])
    total = x.shape[0] * (x.shape[1] - 1) * dt
    return RecordStatistics(m0=float(np.mean(x ** 2)), m2=float(np.mean(rate ** 2)), levels=np.atleast_1d(levels),
                            upcrossing_rate=counts / total, upcrossings=counts, duration=total)
