"""A second truth for stationary seas: the exact periodic response with frequency-dependent coefficients.

:mod:`.rk4_truth` integrates in time with the coefficients *constant* at its roll natural frequency (its linear
response is made exact by an equivalent force, but its quadratic roll damping then acts on a constant-coefficient
ship: away from the natural frequency the equivalent-linear roll differs from the frequency-dependent one). A
real hull's radiation forces are frequency-dependent (Cummins' equation: a convolution with the retardation
kernel), and for a stationary sea on a record of period T they act on each harmonic k 2 pi / T through the
coefficients at that frequency, exactly. This module solves the periodic steady state of::

    sum_k H(w_k) X_k e^{i w_k t} + B44q |X4'(t)| X4'(t) e4 = sum_k F(w_k) a_k e^{i w_k t}

with H(w) = -w^2 (M + A(w)) + i w B(w) + C (the table's coefficients at every harmonic, clamped beyond the table
where the response is small; the same mismatch factors and linear viscous damping ``lin_zeta`` as :mod:`.rk4_truth`)
by a fixed-point iteration over the whole record in the frequency domain: the quadratic term is split into a
linear part B_s X4' that joins the 2x2 solve and the remainder B44q |X4'| X4' - B_s X4', evaluated on a fine
time grid (``oversample`` x the IMU rate: its odd harmonics resolved) and moved to the right-hand side. With
B_s = B44q max|X4'| (recomputed every pass) the remainder's slope 2 B44q |X4'| - B_s stays within +-B_s, so each
pass contracts (at resonance by B_s / (B44 + B_s) < 1; the equivalent-linear B_eq = sqrt(8/pi) sigma B44q does
not: peaks of 3 sigma give a slope twice B_eq, and the iteration diverges). The fixed point does not depend on
B_s. The iteration stops when the relative change is below ``tol``.

Wave components sit on the record's harmonics inside the table band (amplitude sqrt(2 S(w) dw), dw = 2 pi / T,
random phases): the sea is periodic with the record, no repetition inside it; a regular wave must be one of the
harmonics. Stationary seas only: no start from rest, heel, turn or frequency step (:mod:`.rk4_truth` has those).
Shares no code with the estimators.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..core.angles import wrap_angle
from .rk4_truth import Scenario, TruthRun, TruthShip, jonswap

if TYPE_CHECKING:
    from ..core.vessel import Vessel


def _solve2(h, f):
    """Batched 2x2 complex solve h x = f (h (..., 2, 2), f (..., 2)) by Cramer's rule."""
    det = h[..., 0, 0] * h[..., 1, 1] - h[..., 0, 1] * h[..., 1, 0]
    x0 = (h[..., 1, 1] * f[..., 0] - h[..., 0, 1] * f[..., 1]) / det
    x1 = (h[..., 0, 0] * f[..., 1] - h[..., 1, 0] * f[..., 0]) / det
    return np.stack([x0, x1], axis=-1)


def simulate_periodic(vessel: Vessel, sc: Scenario, duration: float, rate: float, runs: int,
                      rng: np.random.Generator, roll_sigma: float, yaw_sigma: float, oversample: int = 8,
                      tol: float = 1e-9, max_iter: int = 300) -> TruthRun:
    """``runs`` periodic realizations of the stationary scenario ``sc`` over one period.

    ``steps + 1`` samples, the last equal to the first. ``info`` has the iterations and the final relative
    change: a truth that has not converged is never returned.

    Parameters
    ----------
    vessel : Vessel
        The vessel (its data only).
    sc : Scenario
        A stationary :class:`.rk4_truth.Scenario` (no heel, turn, step or start from rest).
    duration : float
        The period, s.
    rate : float
        Sample rate, Hz.
    runs : int
        Realizations.
    rng : numpy.random.Generator
        The random source.
    roll_sigma, yaw_sigma : float
        Measurement noise standard deviations, rad.
    oversample : int
        Harmonics solved per sample interval.
    tol : float
        Relative change at convergence, dimensionless.
    max_iter : int
        Largest number of passes.

    Returns
    -------
    TruthRun
        Truth and measurements, rad.

    Raises
    ------
    ValueError
        For a non-stationary scenario, or a regular wave outside the table or off a harmonic k 2 pi / duration.
    ArithmeticError
        When the relative change is above ``tol`` after ``max_iter`` passes.
    """
    if sc.heel or sc.turn or sc.step_time is not None or sc.start != 'steady':
        raise ValueError('the periodic truth simulates stationary seas only (no heel, turn, step, start from rest)')
    ship = TruthShip(vessel, sc)
    steps = int(round(duration * rate))
    n = steps * oversample
    fs = rate * oversample
    omega = 2.0 * math.pi * np.fft.rfftfreq(n, 1.0 / fs)
    dw = omega[1]
    lo, hi = vessel.omega_range
    if sc.sea == 'regular':
        k = int(round(sc.omega / dw))
        if not (lo <= sc.omega <= hi and abs(k * dw - sc.omega) <= 1e-9 * sc.omega):
            raise ValueError('a regular wave must lie in the table and on a harmonic k 2 pi / duration')
        sea = np.zeros(omega.size, dtype=bool)
        sea[k] = True
    else:
        sea = (omega >= lo) & (omega <= hi)
    h = np.zeros((omega.size, 2, 2), dtype=complex)
    h[:] = np.eye(2)                                            # the mean (k = 0) is held at zero
    m, b = ship.matrices(np.maximum(omega[1:], 1e-6))
    w = omega[1:, None, None]
    h[1:] = -w ** 2 * m + 1j * w * b
    h[1:, 0, 0] += ship.c44
    c = vessel.coefficients(omega[sea])
    amp = np.array([sc.amplitude]) if sc.sea == 'regular' else \
        np.sqrt(2.0 * jonswap(omega[sea], sc.hs, sc.omega, sc.gamma) * dw)
    phase = np.exp(1j * rng.uniform(-math.pi, math.pi, (runs, amp.size)))
    force = np.zeros((runs, omega.size, 2), dtype=complex)      # rfft convention: n/2 x complex amplitude
    force[:, sea, 0] = 0.5 * n * amp * phase * c.F4
    force[:, sea, 1] = 0.5 * n * amp * phase * c.F6
    x = _solve2(h[None], force)
    x[:, 0] = 0.0
    iw = 1j * omega[None, :]
    change, it = math.inf, 0
    hk = np.broadcast_to(h, (runs,) + h.shape).copy()           # per run: only its roll-roll term changes
    while change > tol and it < max_iter and ship.b44q > 0:
        it += 1
        v4 = np.fft.irfft(iw * x[..., 0], n=n, axis=1)
        beq = ship.b44q * np.max(np.abs(v4), axis=1)                              # (runs,)
        rest = ship.b44q * np.abs(v4) * v4 - beq[:, None] * v4
        rhs = force.copy()
        rhs[..., 0] -= np.fft.rfft(rest, axis=1)
        hk[:, 1:, 0, 0] = h[None, 1:, 0, 0] + 1j * omega[None, 1:] * beq[:, None]
        new = _solve2(hk, rhs)
        new[:, 0] = 0.0
        change = float(np.linalg.norm(new - x) / np.linalg.norm(new))
        x = new
    if change > tol and ship.b44q > 0:
        raise ArithmeticError(f'periodic truth not converged: relative change {change:.2g} after {it} passes')
    out = np.fft.irfft(x, n=n, axis=1)[:, ::oversample]          # (runs, steps, 2)
    out = np.concatenate([out, out[:, :1]], axis=1).transpose(1, 0, 2)
    psi0 = rng.uniform(-math.pi, math.pi, runs)
    yaw = out[..., 1] + psi0
    roll_meas = out[..., 0] + roll_sigma * rng.standard_normal((steps + 1, runs))
    yaw_meas = wrap_angle(yaw + yaw_sigma * rng.standard_normal((steps + 1, runs)))
    info = {'w_ref_rad_per_s': ship.w_ref, 'b44q_kg_m2': ship.b44q, 'iterations': it,
            'relative_change': change if it else 0.0, 'roll_std_rad': float(np.std(out[..., 0])),
            'spectrum': x, 'force': force, 'omega_rad_per_s': omega, 'impedance': h}
    return TruthRun(t=np.arange(steps + 1) / rate, roll=out[..., 0], yaw=yaw, roll_meas=roll_meas,
                    yaw_meas=yaw_meas, info=info)
