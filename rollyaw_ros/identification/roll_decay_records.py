"""Roll-decay analysis, the whole record (docs/decay.md): the equation of motion integrated and fitted to the record.

phi'' + 2 zeta w0 phi' + q |phi'| phi' + w0^2 phi = 0 (q = B44q / (I44 + A44)), integrated from the first free
extremum with its sensitivity equations (an exact Jacobian), least squares on the record with a fitted offset and
drift; and the cubic model (a cubic damping q3 phi'^3 and a cubic restoring w0^2 k3 phi^3), each cubic term kept
only when resolved. Started from the decrement fit (:mod:`rollyaw_ros.identification.roll_decay_fits`); used on a
record by :mod:`rollyaw_ros.identification.roll_decay`.

SI inside (s, rad); numpy and scipy's LSODA and least squares.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy import integrate, optimize

from .roll_decay_fits import BACKBONE_K3, HARMONIC_Q, HARMONIC_Q3, RESOLVED_SIGMAS


@dataclass
class RecordFit:
    """The equation of motion fitted to the record, its parameters and their covariance.

    Parameters (w0 rad/s, zeta, q 1/rad, phi0 rad, dphi0 rad/s, offset rad, drift rad/s) at ``t0`` and their
    covariance; ``converged`` and a ``message``.

    Attributes
    ----------
    params : numpy.ndarray
        (w0 rad/s, zeta, q 1/rad, phi0 rad, dphi0 rad/s, offset rad, drift rad/s), shape (7,).
    cov : numpy.ndarray
        Their covariance, shape (7, 7) (residual correlation inflated).
    t0 : float
        The start of the fit, s.
    rms : float
        RMS residual, rad.
    samples : int
        Samples fitted.
    correlation : float
        Lag-one correlation of the residuals, dimensionless.
    converged : bool
        True when converged with no parameter at a bound.
    message : str
        Why not, '' when converged.
    """

    params: np.ndarray
    cov: np.ndarray
    t0: float
    rms: float
    samples: int
    correlation: float
    converged: bool
    message: str = ''

    NAMES = ('omega0', 'zeta', 'q', 'phi0', 'dphi0', 'offset', 'drift')

    @property
    def omega0(self) -> float:
        """Undamped natural frequency, rad/s."""
        return float(self.params[0])

    @property
    def zeta(self) -> float:
        """Linear damping ratio, fraction of critical."""
        return float(self.params[1])

    @property
    def q(self) -> float:
        """Quadratic damping B44q / (I44 + A44), 1/rad."""
        return float(self.params[2])

    def sigma(self, name: str) -> float:
        """One sigma of the parameter ``name`` (one of ``NAMES``), in its unit.

        Parameters
        ----------
        name : str
            'omega0', 'zeta', 'q', 'phi0', 'dphi0', 'offset' or 'drift'.

        Returns
        -------
        float
            Its standard deviation (rad/s, -, 1/rad, rad, rad/s, rad, rad/s).
        """
        i = self.NAMES.index(name)
        return float(math.sqrt(max(self.cov[i, i], 0.0)))

    @property
    def damped_period(self) -> float:
        """Damped natural period 2 pi / (w0 sqrt(1 - zeta^2)), s; NaN for |zeta| >= 1."""
        z = self.zeta
        return 2 * math.pi / (self.omega0 * math.sqrt(1 - z * z)) if abs(z) < 1 else math.nan

    def zeta_eq(self, amplitude: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(zeta_eq, sigma) at roll amplitude(s) ``amplitude`` (rad): zeta + (4 / 3 pi) q amplitude.

        Parameters
        ----------
        amplitude : array_like
            Roll amplitudes, rad.

        Returns
        -------
        zeta_eq, sigma : numpy.ndarray
            The equivalent linear damping ratio and its one sigma, fraction of critical.
        """
        amp = np.asarray(amplitude, float)
        c = self.cov[1:3, 1:3]
        value = self.zeta + HARMONIC_Q * self.q * amp
        var = c[0, 0] + 2 * HARMONIC_Q * amp * c[0, 1] + (HARMONIC_Q * amp) ** 2 * c[1, 1]
        return value, np.sqrt(np.maximum(var, 0.0))


@dataclass
class CubicFit:
    """The cubic model fitted to the whole record, with an offset and a drift.

    phi'' + 2 zeta w0 phi' + q |phi'| phi' + q3 phi'^3 + w0^2 (phi + k3 phi^3) = 0. ``free`` says which parameters
    were fitted; a cubic term the data did not resolve is fixed at 0 (``terms`` lists those kept, ``message`` those
    dropped and why).

    Attributes
    ----------
    params : numpy.ndarray
        (w0 rad/s, zeta, q 1/rad, q3 s/rad^2, k3 1/rad^2, phi0 rad, dphi0 rad/s, offset rad, drift rad/s),
        shape (9,).
    free : numpy.ndarray
        Which were fitted, bool, shape (9,).
    cov : numpy.ndarray
        Their covariance, shape (9, 9) (residual correlation inflated; zero rows for fixed parameters).
    t0 : float
        The start of the fit, s.
    rms : float
        RMS residual, rad.
    samples : int
        Samples fitted.
    correlation : float
        Lag-one correlation of the residuals, dimensionless.
    converged : bool
        True when converged with no parameter at a bound.
    delta_bic : float
        BIC minus the two-term record fit's, with the samples counted as n (1 - rho) / (1 + rho) (rho the two-term
        fit's residual correlation), dimensionless; negative: the cubic terms are supported.
    terms : tuple
        The cubic terms kept: 'q3' (cubic damping) and/or 'k3' (cubic restoring).
    message : str
        What was dropped and why, or why not converged.
    period_model : float
        Mean full period between the fitted model's zero crossings over the fitted record, s (NaN: not computed).
    """

    params: np.ndarray
    free: np.ndarray
    cov: np.ndarray
    t0: float
    rms: float
    samples: int
    correlation: float
    converged: bool
    delta_bic: float = math.nan
    terms: tuple = ()
    message: str = ''
    period_model: float = math.nan

    NAMES = ('omega0', 'zeta', 'q', 'q3', 'k3', 'phi0', 'dphi0', 'offset', 'drift')

    def value(self, name: str) -> float:
        """The parameter ``name`` (one of ``NAMES``), in its unit.

        Parameters
        ----------
        name : str
            'omega0', 'zeta', 'q', 'q3', 'k3', 'phi0', 'dphi0', 'offset' or 'drift'.

        Returns
        -------
        float
            Its value (rad/s, -, 1/rad, s/rad^2, 1/rad^2, rad, rad/s, rad, rad/s).
        """
        return float(self.params[self.NAMES.index(name)])

    def sigma(self, name: str) -> float:
        """One sigma of the parameter ``name`` (one of ``NAMES``), in its unit; 0 when it was not fitted.

        Parameters
        ----------
        name : str
            'omega0', 'zeta', 'q', 'q3', 'k3', 'phi0', 'dphi0', 'offset' or 'drift'.

        Returns
        -------
        float
            Its standard deviation (rad/s, -, 1/rad, s/rad^2, 1/rad^2, rad, rad/s, rad, rad/s).
        """
        i = self.NAMES.index(name)
        return float(math.sqrt(max(self.cov[i, i], 0.0)))

    def resolved(self, name: str) -> bool:
        """True when the parameter ``name`` was fitted and is more than 3 sigma from zero.

        Parameters
        ----------
        name : str
            One of ``NAMES``.

        Returns
        -------
        bool
            Whether the data resolve it.
        """
        i = self.NAMES.index(name)
        sd = self.sigma(name)
        return bool(self.free[i]) and math.isfinite(sd) and abs(self.params[i]) > RESOLVED_SIGMAS * sd

    def zeta_eq(self, amplitude: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(zeta_eq, sigma) at roll amplitude(s) ``amplitude`` (rad): zeta + (4/3pi) q phi_a + (3/8) q3 w0 phi_a^2.

        Parameters
        ----------
        amplitude : array_like
            Roll amplitudes, rad.

        Returns
        -------
        zeta_eq, sigma : numpy.ndarray
            The equivalent linear damping ratio and its one sigma, fraction of critical.
        """
        amp = np.asarray(amplitude, float)
        w0 = self.params[0]
        g = np.stack([np.ones_like(amp), HARMONIC_Q * amp, HARMONIC_Q3 * w0 * amp ** 2])
        value = self.params[1] + HARMONIC_Q * self.params[2] * amp + HARMONIC_Q3 * self.params[3] * w0 * amp ** 2
        var = np.einsum('i...,ij,j...->...', g, self.cov[1:4, 1:4], g)
        return value, np.sqrt(np.maximum(var, 0.0))

    def period(self, amplitude: ArrayLike) -> np.ndarray:
        """Damped roll period at amplitude(s) ``amplitude`` (rad), s.

        2 pi / (w0 (1 + (3/8) k3 phi_a^2) sqrt(1 - zeta_eq^2)), first order in k3 phi_a^2.

        Parameters
        ----------
        amplitude : array_like
            Roll amplitudes, rad.

        Returns
        -------
        numpy.ndarray
            The period, s.
        """
        amp = np.asarray(amplitude, float)
        ze = np.minimum(np.abs(self.zeta_eq(amp)[0]), 0.99)
        return 2 * math.pi / (self.params[0] * (1 + BACKBONE_K3 * self.params[4] * amp ** 2) * np.sqrt(1 - ze ** 2))

    def simulate(self, tt: ArrayLike) -> tuple[np.ndarray, bool]:
        """The fitted model's roll with its offset and drift at times ``tt`` from ``t0``.

        Parameters
        ----------
        tt : array_like
            Times from ``t0``, s, increasing from 0.

        Returns
        -------
        tuple
            (roll rad, ok); ``ok`` False when the integration failed.
        """
        tt = np.asarray(tt, float)
        p = self.params
        phi, ok = simulate_cubic(tt, *p[:7])
        return phi + p[7] + p[8] * tt, ok


# --- the whole-record fit --------------------------------------------------------------------------------------

def _rhs(y, _t, w0, z, q):
    """The equation phi'' = -2 z w0 phi' - q |phi'| phi' - w0^2 phi with the sensitivities to (w0, z, q, phi0, v0):
    y = [phi, v, dphi/dtheta (5), dv/dtheta (5)]. Plain floats: LSODA calls it thousands of times.
    """
    phi, v, s0, s1, s2, s3, s4, r0, r1, r2, r3, r4 = y.tolist()
    av = abs(v)
    w2 = w0 * w0
    damp = 2 * z * w0 + 2 * q * av          # d(-acc)/dv
    return [v, -2 * z * w0 * v - q * av * v - w2 * phi, r0, r1, r2, r3, r4,
            -w2 * s0 - damp * r0 - 2 * z * v - 2 * w0 * phi, -w2 * s1 - damp * r1 - 2 * w0 * v,
            -w2 * s2 - damp * r2 - av * v, -w2 * s3 - damp * r3, -w2 * s4 - damp * r4]


def simulate_model(tt: np.ndarray, w0: float, z: float, q: float, phi0: float, v0: float,
                   sensitivities: bool = False) -> tuple:
    """The fitted model's roll (and with ``sensitivities`` its Jacobian (n, 5)) at times ``tt`` from 0.

    Parameters
    ----------
    tt : numpy.ndarray
        Times from the start, s, increasing from 0.
    w0 : float
        Undamped natural frequency, rad/s.
    z : float
        Linear damping ratio.
    q : float
        Quadratic damping, 1/rad.
    phi0 : float
        Initial roll, rad.
    v0 : float
        Initial roll rate, rad/s.
    sensitivities : bool
        Return the Jacobian to (w0, z, q, phi0, v0) too.

    Returns
    -------
    tuple
        (roll rad, ok) or, with ``sensitivities``, (roll, Jacobian (n, 5), ok); ``ok`` False when the
        integration failed.
    """
    return _integrate(_rhs, (w0, z, q), 5, tt, w0, phi0, v0, sensitivities)


def _integrate(rhs, args, n, tt, w0, phi0, v0, sensitivities):
    """Integrate a decay equation ``rhs`` (odeint) from (phi0, v0) with the sensitivities to its ``n`` parameters.

    The last two parameters are phi0 and v0. Returns (roll, ok) or (roll, Jacobian (len(tt), n), ok), as
    :func:`simulate_model` returns them.
    """
    y0 = np.zeros(2 + 2 * n)
    y0[0], y0[1] = phi0, v0
    y0[2 + n - 2], y0[2 + 2 * n - 1] = 1.0, 1.0             # d phi / d phi0 and d v / d v0 at the start
    scale = max(abs(phi0), abs(v0) / max(w0, 1e-9), 1e-9)
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')
        sol, info = integrate.odeint(rhs, y0, tt, args=args, rtol=1e-9, atol=1e-12 * scale,
                                     mxstep=200_000, full_output=True)
    ok = info.get('message', '') == 'Integration successful.' and np.all(np.isfinite(sol))
    if sensitivities:
        return sol[:, 0], sol[:, 2:2 + n], ok
    return sol[:, 0], ok


def fit_record(t: np.ndarray, roll: np.ndarray, t0: float, x0: ArrayLike, max_samples: int = 40_000) -> RecordFit:
    """Least-squares fit of the equation of motion to ``roll`` (rad) at ``t`` (s) from ``t0``.

    ``x0``: the start (w0, zeta, q, phi0, dphi0, offset, drift). Returns a :class:`RecordFit`.

    Parameters
    ----------
    t : numpy.ndarray
        Times, s.
    roll : numpy.ndarray
        Roll, rad; NaN: missing.
    t0 : float
        Start of the fit, s.
    x0 : array_like
        Start (w0 rad/s, zeta, q 1/rad, phi0 rad, dphi0 rad/s, offset rad, drift rad/s).
    max_samples : int
        The record is decimated beyond this many samples.

    Returns
    -------
    RecordFit
        The fit.
    """
    def scales(x0, span):
        amp = max(abs(x0[3]), 1e-6)
        return np.array([x0[0], max(abs(x0[1]), 0.01), max(abs(x0[2]), 0.02 / amp), amp, amp * x0[0], amp,
                         amp / max(span, 1e-9)])
    x, cov, rms, n, rho, ok, message = _fit_equation(t, roll, t0, x0, None, simulate_model, scales, max_samples)
    return RecordFit(x, cov, float(t0), rms, n, rho, ok, message)


def _fit_equation(t, roll, t0, x0, free, simulate, scales, max_samples):
    """Least squares of a decay equation to ``roll`` from ``t0``: the engine of :func:`fit_record` and
    :func:`fit_cubic_record`.

    ``x0``: the equation's parameters for ``simulate`` (the last two phi0 and dphi0), then the offset and the
    drift; only the ``free`` ones are fitted (None: all), in units of
    ``scales(x0, span of the record)``. Returns (x, cov with
    zeros where fixed, rms rad, samples, lag-one residual correlation, ok, message); the covariance inflated for
    that correlation, (1 + rho) / (1 - rho).
    """
    sel = t >= t0
    tt, y = t[sel] - t0, roll[sel]
    if tt.size > max_samples:
        step = int(math.ceil(tt.size / max_samples))
        tt, y = tt[::step], y[::step]
    x0 = np.asarray(x0, float)
    k = x0.size
    free = np.ones(k, bool) if free is None else np.asarray(free, bool)
    m = k - 2                                                 # the equation's parameters; then offset, drift
    amp = max(abs(x0[m - 2]), 1e-6)
    scale = scales(x0, tt[-1])
    if tt[0] > 0:
        tt = np.concatenate([[0.0], tt])
        y = np.concatenate([[math.nan], y])
    keep = np.isfinite(y)
    idx = np.nonzero(free)[0]
    failure = {'flag': False}
    cache = {}

    def full(u):
        x = x0.copy()
        x[idx] = u * scale[idx]
        return x

    def model(u):
        key = u.tobytes()
        if key not in cache:
            x = full(u)
            phi, sens, ok = simulate(tt, *x[:m], sensitivities=True)
            if not ok:
                failure['flag'] = True
            cache.clear()
            cache[key] = (x, phi, sens)
        return cache[key]

    def residual(u):
        x, phi, _ = model(u)
        r = (phi + x[m] + x[m + 1] * tt - y)[keep]
        return np.where(np.isfinite(r), r, 1e3 * amp)

    def jacobian(u):
        _, _, sens = model(u)
        J = np.column_stack([sens, np.ones_like(tt), tt])[keep][:, idx]
        return np.where(np.isfinite(J), J, 0.0) * scale[idx]
    lower = (np.array([0.3 * x0[0], -0.5] + [-np.inf] * (k - 2)) / scale)[idx]
    upper = (np.array([3.0 * x0[0], 2.0] + [np.inf] * (k - 2)) / scale)[idx]
    u0 = np.clip(x0[idx] / scale[idx], lower + 1e-9, upper - 1e-9)
    res = optimize.least_squares(residual, u0, jac=jacobian, bounds=(lower, upper), method='trf',
                                 x_scale=1.0, xtol=1e-10, ftol=1e-12, gtol=1e-10, max_nfev=200)
    x = full(res.x)
    r = res.fun
    n, p = r.size, idx.size
    rms = float(np.sqrt(np.mean(r ** 2)))
    rho = float(np.corrcoef(r[:-1], r[1:])[0, 1]) if n > 3 and np.std(r) > 0 else 0.0
    rho = min(max(rho, 0.0), 0.999)
    inflate = (1 + rho) / (1 - rho)
    J = res.jac / scale[idx]
    cov = np.zeros((k, k))
    try:
        cov[np.ix_(idx, idx)] = np.linalg.inv(J.T @ J) * float(r @ r) / max(n - p, 1) * inflate
    except np.linalg.LinAlgError:
        cov[np.ix_(idx, idx)] = math.nan
    converged = bool(res.success) and not failure['flag'] and bool(np.all(np.isfinite(x)))
    at_bound = bool(np.any(np.isclose(res.x, lower)) or np.any(np.isclose(res.x, upper)))
    message = '' if converged and not at_bound else (
        'a parameter reached its bound' if at_bound else f'not converged: {res.message}')
    return x, cov, rms, int(n), rho, converged and not at_bound, message


# --- the cubic model: cubic damping and a cubic (amplitude-dependent) restoring ------------------------------

def _rhs_cubic(y, _t, w0, z, q, q3, k3):
    """The equation phi'' = -2 z w0 phi' - q |phi'| phi' - q3 phi'^3 - w0^2 (phi + k3 phi^3) with the sensitivities to
    (w0, z, q, q3, k3, phi0, v0): y = [phi, v, dphi/dtheta (7), dv/dtheta (7)]. Plain floats, as :func:`_rhs`.
    """
    phi, v, s0, s1, s2, s3, s4, s5, s6, r0, r1, r2, r3, r4, r5, r6 = y.tolist()
    av = abs(v)
    w2 = w0 * w0
    phi3 = phi * phi * phi
    restoring = phi + k3 * phi3
    dphi = -w2 * (1.0 + 3.0 * k3 * phi * phi)                 # d(acc)/d(phi)
    dv = -2 * z * w0 - 2 * q * av - 3 * q3 * v * v             # d(acc)/d(v)
    acc = -2 * z * w0 * v - q * av * v - q3 * v * v * v - w2 * restoring
    return [v, acc, r0, r1, r2, r3, r4, r5, r6,                # + the direct terms d(acc)/d(w0, z, q, q3, k3)
            dphi * s0 + dv * r0 + (-2 * z * v - 2 * w0 * restoring), dphi * s1 + dv * r1 + -2 * w0 * v,
            dphi * s2 + dv * r2 + -av * v, dphi * s3 + dv * r3 + -v * v * v, dphi * s4 + dv * r4 + -w2 * phi3,
            dphi * s5 + dv * r5 + 0.0, dphi * s6 + dv * r6 + 0.0]


def simulate_cubic(tt: np.ndarray, w0: float, z: float, q: float, q3: float, k3: float, phi0: float, v0: float,
                   sensitivities: bool = False) -> tuple:
    """The cubic model's roll (and with ``sensitivities`` its Jacobian (n, 7)) at times ``tt`` from 0.

    phi'' + 2 zeta w0 phi' + q |phi'| phi' + q3 phi'^3 + w0^2 (phi + k3 phi^3) = 0 (q3 = B44c / (I44 + A44),
    k3 = C44c / C44).

    Parameters
    ----------
    tt : numpy.ndarray
        Times from the start, s, increasing from 0.
    w0 : float
        Undamped small-amplitude natural frequency, rad/s.
    z : float
        Linear damping ratio.
    q : float
        Quadratic damping, 1/rad.
    q3 : float
        Cubic damping B44c / (I44 + A44), s/rad^2.
    k3 : float
        Cubic restoring C44c / C44, 1/rad^2 (positive: the period shortens with amplitude).
    phi0 : float
        Initial roll, rad.
    v0 : float
        Initial roll rate, rad/s.
    sensitivities : bool
        Return the Jacobian to (w0, z, q, q3, k3, phi0, v0) too.

    Returns
    -------
    tuple
        (roll rad, ok) or, with ``sensitivities``, (roll, Jacobian (n, 7), ok); ``ok`` False when the
        integration failed.
    """
    return _integrate(_rhs_cubic, (w0, z, q, q3, k3), 7, tt, w0, phi0, v0, sensitivities)


def fit_cubic_record(t: np.ndarray, roll: np.ndarray, t0: float, x0: ArrayLike, free: ArrayLike,
                     max_samples: int = 40_000) -> CubicFit:
    """Least-squares fit of the cubic model to ``roll`` (rad) at ``t`` (s) from ``t0``.

    As :func:`fit_record`, with the parameters of :class:`CubicFit`; those not ``free`` stay at ``x0``.

    Parameters
    ----------
    t : numpy.ndarray
        Times, s.
    roll : numpy.ndarray
        Roll, rad; NaN: missing.
    t0 : float
        Start of the fit, s.
    x0 : array_like
        Start (w0 rad/s, zeta, q 1/rad, q3 s/rad^2, k3 1/rad^2, phi0 rad, dphi0 rad/s, offset rad, drift rad/s).
    free : array_like
        Which of the nine are fitted, bool.
    max_samples : int
        The record is decimated beyond this many samples.

    Returns
    -------
    CubicFit
        The fit (``delta_bic`` and ``terms`` not set).
    """
    def scales(x0, span):
        amp, w0 = max(abs(x0[5]), 1e-6), x0[0]
        return np.array([w0, max(abs(x0[1]), 0.01), max(abs(x0[2]), 0.02 / amp),
                         max(abs(x0[3]), 0.01 / (HARMONIC_Q3 * w0 * amp * amp)), max(abs(x0[4]), 0.01 / (amp * amp)),
                         amp, amp * w0, amp, amp / max(span, 1e-9)])
    free = np.asarray(free, bool)
    x, cov, rms, n, rho, ok, message = _fit_equation(t, roll, t0, x0, free, simulate_cubic, scales, max_samples)
    return CubicFit(x, free, cov, float(t0), rms, n, rho, ok, message=message)


def fit_cubic_model(t: np.ndarray, roll: np.ndarray, reference: RecordFit, x0: ArrayLike,
                    max_samples: int = 40_000) -> CubicFit:
    """The cubic model of the record with only the cubic terms the data resolve.

    Fits both cubic terms (q3, k3) from ``x0``; a term within 3 sigma of zero is fixed at 0 and the rest refitted;
    the model is kept only if its BIC (samples counted as n (1 - rho) / (1 + rho), rho the two-term fit's residual
    correlation) is lower than the two-term ``reference`` fit's; otherwise it is the reference with no cubic term.

    Parameters
    ----------
    t : numpy.ndarray
        Times, s.
    roll : numpy.ndarray
        Roll, rad; NaN: missing.
    reference : RecordFit
        The two-term whole-record fit (its start ``t0`` is used).
    x0 : array_like
        Start (w0 rad/s, zeta, q 1/rad, q3 s/rad^2, k3 1/rad^2, phi0 rad, dphi0 rad/s, offset rad, drift rad/s).
    max_samples : int
        The record is decimated beyond this many samples.

    Returns
    -------
    CubicFit
        The selected model.
    """
    rho = min(max(reference.correlation, 0.0), 0.999)
    n_eff = max(reference.samples * (1 - rho) / (1 + rho), 2.0)

    def bic_delta(fit):
        k_extra = int(np.count_nonzero(fit.free[3:5]))
        return n_eff * math.log(max(fit.rms, 1e-300) ** 2 / max(reference.rms, 1e-300) ** 2) + k_extra * math.log(n_eff)

    cubic_names = ('q3', 'k3')
    free = np.ones(9, bool)
    notes = []
    fit = None
    x0 = np.asarray(x0, float)
    for attempt in range(3):
        fit = fit_cubic_record(t, roll, reference.t0, x0, free, max_samples)
        if not fit.converged and attempt == 0:
            # once more from the two-term fit's damping and start, with no cubic damping
            p = reference.params
            x0 = np.array([x0[0], p[1], p[2], 0.0, x0[4], p[3], p[4], p[5], p[6]])
            fit = fit_cubic_record(t, roll, reference.t0, x0, free, max_samples)
        if not fit.converged:
            break
        dropped = [nm for nm in cubic_names if free[CubicFit.NAMES.index(nm)] and not fit.resolved(nm)]
        if not dropped:
            break
        for nm in dropped:
            i = CubicFit.NAMES.index(nm)
            notes.append(f'{nm} not resolved ({fit.params[i]:.3g} +- {fit.sigma(nm):.2g}): dropped')
            free[i] = False
        x0 = np.array(fit.params)
        x0[3:5] = np.where(free[3:5], x0[3:5], 0.0)
        if not np.any(free[3:5]):
            fit = None
            break
    if fit is not None and fit.converged:
        fit.delta_bic = bic_delta(fit)
        fit.terms = tuple(nm for nm in cubic_names if fit.free[CubicFit.NAMES.index(nm)])
        if fit.delta_bic < 0:
            fit.message = '; '.join(notes)
            return fit
        notes.append(f'BIC not lower than the two-term fit\'s (delta {fit.delta_bic:.3g}): no cubic term')
    elif fit is not None:
        notes.append(fit.message)
    # the two-term record fit, as a cubic model without its cubic terms
    p = reference.params
    params = np.array([p[0], p[1], p[2], 0.0, 0.0, p[3], p[4], p[5], p[6]])
    keep = np.array([0, 1, 2, 5, 6, 7, 8])
    cov = np.zeros((9, 9))
    cov[np.ix_(keep, keep)] = reference.cov
    free = np.zeros(9, bool)
    free[keep] = True
    return CubicFit(params, free, cov, reference.t0, reference.rms, reference.samples, reference.correlation,
                    reference.converged, 0.0, (), '; '.join(notes))
