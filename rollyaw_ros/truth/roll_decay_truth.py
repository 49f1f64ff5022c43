"""An independent truth for ``rollyaw decay`` (docs/decay.md): synthetic roll-decay records.

It shares no code with :mod:`rollyaw_ros.identification.roll_decay`: the roll equation is written here from
the physics and integrated by scipy's ``solve_ivp`` (DOP853, tight tolerances; the analysis uses LSODA with
sensitivity equations)::

    I phi'' + B1 phi' + B2 |phi'| phi' + B3 phi'^3 + C x + C3 x^3 = M(t),   x = phi - phi_eq(t)

(B3 a cubic damping, C3 a cubic restoring: a GZ curve that stiffens, C3 > 0, or softens with heel).

A release is one of: ``'instant'`` (at rest at phi0 at t = 0), ``'ramp'`` (held at phi0 by a heeling moment
that is removed over ``release_time`` s after ``hold`` s: phi_eq goes smoothly from phi0 to 0) or
``'forced'`` (from rest, a harmonic moment at the natural frequency builds the roll up over ``forced_cycles``
cycles, then stops: the last large excursion before the free decay is the release). The measured record adds
a static heel ``offset``, a linear ``drift`` (rad/s), white noise of ``noise_std`` and a quantization
``quantum`` (rad), sampled every ``dt`` s.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp


@dataclass(frozen=True)
class DecayTruth:
    """Roll equation parameters of a free decay.

    Attributes
    ----------
    inertia : float
        I44 + A44, kg m^2.
    b1 : float
        Linear damping B1, kg m^2/s.
    b2 : float
        Quadratic damping B2, N m s^2.
    c44 : float
        Restoring C, N m/rad.
    b3 : float
        Cubic damping B3, N m s^3 (per rad^3: the moment B3 phi'^3).
    c3 : float
        Cubic restoring C3, N m (per rad^3: the moment C3 phi^3).
    """

    inertia: float
    b1: float
    b2: float
    c44: float
    b3: float = 0.0
    c3: float = 0.0

    @property
    def omega0(self) -> float:
        """Undamped natural frequency sqrt(C / I), rad/s."""
        return math.sqrt(self.c44 / self.inertia)

    @property
    def zeta(self) -> float:
        """Linear fraction of critical B1 / (2 sqrt(C I)), dimensionless."""
        return self.b1 / (2.0 * math.sqrt(self.c44 * self.inertia))

    @classmethod
    def from_nondimensional(cls, period_s: float, zeta: float, q_per_rad: float, inertia: float = 1.0,
                            q3_s_per_rad2: float = 0.0, k3_per_rad2: float = 0.0) -> DecayTruth:
        """From the undamped period, the linear fraction of critical, q = B2 / I, q3 = B3 / I and k3 = C3 / C.

        Parameters
        ----------
        period_s : float
            Undamped period, s.
        zeta : float
            Linear fraction of critical, dimensionless.
        q_per_rad : float
            q = B2 / I, 1/rad.
        inertia : float
            I44 + A44, kg m^2.
        q3_s_per_rad2 : float
            q3 = B3 / I, s/rad^2.
        k3_per_rad2 : float
            k3 = C3 / C, 1/rad^2.

        Returns
        -------
        DecayTruth
            The parameters.
        """
        w0 = 2 * math.pi / period_s
        c = w0 * w0 * inertia
        return cls(inertia, 2 * zeta * w0 * inertia, q_per_rad * inertia, c, q3_s_per_rad2 * inertia, k3_per_rad2 * c)


def _smoothstep(x):
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3 - 2 * x)


def simulate(truth: DecayTruth, phi0: float, duration: float, dt: float, release: str = 'instant',
             hold: float = 0.0, release_time: float = 0.0, forced_cycles: int = 4, offset: float = 0.0,
             drift: float = 0.0, noise_std: float = 0.0, quantum: float = 0.0, seed: int = 0
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A decay record: the true roll about the equilibrium (``solve_ivp``) and its measurement.

    Parameters
    ----------
    truth : DecayTruth
        The roll equation.
    phi0 : float
        Initial (or forced, or held) heel, rad.
    duration, dt : float
        Record length and sample interval, s.
    release : str
        'instant', 'ramp' (the equilibrium moves from ``phi0`` to 0 over ``release_time`` after ``hold``) or
        'forced' (a resonant moment for ``forced_cycles`` periods from rest).
    hold, release_time : float
        Of the 'ramp' release, s.
    forced_cycles : int
        Of the 'forced' release, periods.
    offset : float
        Measurement offset, rad.
    drift : float
        Measurement drift, rad/s.
    noise_std : float
        Measurement noise standard deviation, rad.
    quantum : float
        Measurement quantization step, rad (0: none).
    seed : int
        Seed of the noise.

    Returns
    -------
    tuple of numpy.ndarray
        (t s, measured roll rad, true roll rad about the equilibrium).
    """
    w0 = truth.omega0
    period = 2 * math.pi / w0

    def eq(t):
        if release == 'ramp':
            return phi0 * (1.0 - _smoothstep((t - hold) / max(release_time, 1e-12)))
        return 0.0

    if release == 'forced':
        t_force = forced_cycles * period
        # a moment that would drive the undamped, linear ship to about phi0 after the build-up
        m0 = phi0 * 2 * truth.inertia * w0 / t_force + truth.b1 * w0 * phi0 + truth.b2 * (w0 * phi0) ** 2

        def moment(t):
            return m0 * math.sin(w0 * t) if t < t_force else 0.0
    else:
        def moment(_t):
            return 0.0

    def rhs(t, y):
        phi, v = y
        x = phi - eq(t)
        damping = truth.b1 * v + truth.b2 * abs(v) * v + truth.b3 * v ** 3
        acc = (moment(t) - damping - truth.c44 * x - truth.c3 * x ** 3) / truth.inertia
        return [v, acc]

    n = int(round(duration / dt)) + 1
    t = dt * np.arange(n)
    y0 = [0.0, 0.0] if release == 'forced' else [phi0, 0.0]
    sol = solve_ivp(rhs, (0.0, t[-1]), y0, method='DOP853', t_eval=t, rtol=1e-11, atol=1e-13,
                    max_step=period / 40)
    true = sol.y[0]
    rng = np.random.default_rng(seed)
    measured = true + offset + drift * t + noise_std * rng.standard_normal(n)
    if quantum > 0:
        measured = quantum * np.round(measured / quantum)
    return t, measured, true
