"""Roll-decay analysis (issue 23, item 5; docs/decay.md): the naval architect's free-decay test.

A record of roll after the ship (or its model) is heeled and released in calm water is analysed for

* the release (the largest excursion, or the end of a held heel) and the free-decay extrema after it, on a
  zero-phase low-passed record, each placed to a fraction of a sample by a local parabola;
* the equilibrium (a static heel and a slow drift): a line through the levels c that make three successive
  extrema decay geometrically, (p[k-1] - c)(p[k+1] - c) = (p[k] - c)^2 (exact for linear damping);
* the damped natural period from the zero crossings (mean of the full periods and their spread) and from
  the peak spacing;
* the decrement curve of successive half-cycle extrema, dphi = |phi_n| - |phi_n+1| against the mean amplitude
  phi_m = (|phi_n| + |phi_n+1|) / 2, fitted dphi = a phi_m + b phi_m^2 by generalised least squares (one
  extremum's noise enters two successive decrements with opposite signs: the tridiagonal covariance
  [2, -1] is used, and the residual sets its scale);
* a whole-record fit of the equation of motion, phi'' + 2 zeta w0 phi' + q |phi'| phi' + w0^2 phi = 0
  (q = B44q / (I44 + A44)), integrated from the first free extremum with its sensitivity equations (an exact
  Jacobian), least squares on the record with a fitted offset and drift, started from the decrement fit.

Relations (derived by the energy balance over a half cycle at w ~ w0, and checked on exact decays in the
tests): the energy lost, pi w B1 phi_m^2 / 2 + (4/3) w^2 B2 phi_m^3, equals C44 phi_m dphi, so for the
*half-cycle* decrement a = pi zeta and b = (4/3) q. The harmonic (equivalent linear) damping at amplitude
phi_a, B_eq = B1 + (8 / 3 pi) w phi_a B2, is zeta_eq(phi_a) = zeta + (4 / 3 pi) q phi_a = (a + b phi_a) / pi.
Dimensional, with the restoring C44 = rho g V GM: I44 + A44 = C44 / w0^2, B1 = 2 zeta w0 (I44 + A44),
B44q = q (I44 + A44) (N m s^2).

SI inside (s, rad); pure numpy/scipy. The analysis refuses, with one line that says why, a record it cannot
read as a decay (too few extrema, gaps longer than a tenth of a period, no oscillation).
"""
from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike
from scipy import integrate, optimize, signal

from ..core.errors import InputError

HALF_CYCLE_ZETA = math.pi                 # a = pi zeta (half-cycle decrement)
QUADRATIC_B = 4.0 / 3.0                   # b = (4/3) q
HARMONIC_Q = 4.0 / (3.0 * math.pi)        # zeta_eq = zeta + (4 / 3 pi) q phi_a
MIN_PEAKS = 4                             # three decrements: two coefficients and a residual
MAX_GAP_PERIODS = 0.1                     # a gap longer than this fraction of the period is refused
PLATEAU_PERIODS = 0.15                    # a release peak flat (within 2 %) this long was a held heel
DEFAULT_AMPLITUDES_DEG = (5.0, 10.0, 15.0)


class DecayError(InputError):
    """The record cannot be analysed as a roll decay; the message says why."""


@dataclass(frozen=True)
class DecayOptions:
    """Options of :func:`analyze_decay`.

    ``cutoff`` is the low-pass cutoff in multiples of the roll frequency (0: none); ``min_amplitude_rad`` the smallest
    extremum used (None: 10 noise standard deviations or 5 % of the release amplitude, the larger); ``skip_peaks`` free
    extrema dropped after the release; ``record_fit`` runs the whole-record fit.

    Attributes
    ----------
    cutoff : float
        Low-pass cutoff in multiples of the roll frequency, dimensionless (0: none).
    min_amplitude_rad : float or None
        Smallest extremum used, rad; None: 10 noise standard deviations or 5 % of the release amplitude.
    skip_peaks : int
        Free extrema dropped after the release.
    record_fit : bool
        Run the whole-record fit.
    max_fit_samples : int
        At most this many samples enter the whole-record fit (the record is decimated beyond).
    """

    cutoff: float = 4.0
    min_amplitude_rad: float | None = None
    skip_peaks: int = 0
    record_fit: bool = True
    max_fit_samples: int = 40_000


@dataclass
class DecrementFit:
    """dphi = a phi_m + b phi_m^2 per half cycle (a dimensionless, b 1/rad), covariance of (a, b).

    Attributes
    ----------
    a : float
        Linear decrement coefficient, dimensionless (pi zeta).
    b : float
        Quadratic decrement coefficient, 1/rad ((4/3) q).
    cov : numpy.ndarray
        Covariance of (a, b), shape (2, 2).
    phi_m : numpy.ndarray
        Mean amplitudes of the successive half cycles, rad.
    dphi : numpy.ndarray
        Their decrements, rad.
    dof : int
        Degrees of freedom of the residual.
    """

    a: float
    b: float
    cov: np.ndarray
    phi_m: np.ndarray
    dphi: np.ndarray
    dof: int

    @property
    def zeta(self) -> float:
        """Linear damping ratio a / pi, fraction of critical."""
        return self.a / HALF_CYCLE_ZETA

    @property
    def q(self) -> float:
        """Quadratic damping B44q / (I44 + A44) = (3/4) b, 1/rad."""
        return self.b / QUADRATIC_B

    def zeta_eq(self, amplitude: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(zeta_eq, sigma) at roll amplitude(s) ``amplitude`` (rad).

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
        value = (self.a + self.b * amp) / math.pi
        var = (self.cov[0, 0] + 2 * amp * self.cov[0, 1] + amp ** 2 * self.cov[1, 1]) / math.pi ** 2
        return value, np.sqrt(np.maximum(var, 0.0))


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
class DecayAnalysis:
    """Everything :func:`analyze_decay` found; times in s, angles in rad.

    Angles relative to the equilibrium where said. ``peaks_t``, ``peaks_phi``: the free-decay extrema used
    (signed, about the equilibrium line).

    Attributes
    ----------
    t : numpy.ndarray
        Uniform time grid of the analysis, s.
    roll : numpy.ndarray
        The record on it, rad.
    filtered : numpy.ndarray
        The low-passed record, rad.
    offset : tuple
        (c0 rad, c1 rad/s, t_ref s): the equilibrium c0 + c1 (t - t_ref).
    release_t : float
        Time of the release, s.
    held_release : bool
        True when the release was the end of a held heel.
    peaks_t, peaks_phi : numpy.ndarray
        Times (s) and signed roll about the equilibrium (rad) of the free-decay extrema used.
    crossings_t : numpy.ndarray
        Zero-crossing times, s.
    period_zc, period_zc_std : float
        Damped period from the zero crossings and the spread of the full periods, s.
    periods_zc : numpy.ndarray
        The full periods between zero crossings, s.
    period_peaks, period_peaks_std : float
        Damped period from the peak spacing and its spread, s.
    decrement : DecrementFit
        The decrement fit.
    record : RecordFit or None
        The whole-record fit; None when not run.
    noise_std : float
        Standard deviation of the record's noise, rad.
    min_amplitude : float
        Smallest extremum used, rad.
    resampled : bool
        True when the record was resampled to a uniform grid.
    max_gap : float
        Longest gap between samples, s.
    cutoff_hz : float
        Low-pass cutoff, Hz.
    peak_errors : dict
        {model: relative amplitude errors per peak}, dimensionless.
    source : str
        Where the record came from (for reports).
    """

    t: np.ndarray                  # uniform time grid of the analysis (s)
    roll: np.ndarray               # the record on it (rad)
    filtered: np.ndarray           # low-passed (rad)
    offset: tuple                  # (c0 rad, c1 rad/s, t_ref s): equilibrium c0 + c1 (t - t_ref)
    release_t: float
    held_release: bool
    peaks_t: np.ndarray
    peaks_phi: np.ndarray
    crossings_t: np.ndarray
    period_zc: float
    period_zc_std: float
    periods_zc: np.ndarray
    period_peaks: float
    period_peaks_std: float
    decrement: DecrementFit
    record: RecordFit | None
    noise_std: float
    min_amplitude: float
    resampled: bool
    max_gap: float
    cutoff_hz: float
    peak_errors: dict = field(default_factory=dict)    # model -> relative amplitude errors per peak
    source: str = ''

    def equilibrium(self, t: ArrayLike) -> np.ndarray:
        """The equilibrium line c0 + c1 (t - t_ref) at ``t``.

        Parameters
        ----------
        t : array_like
            Times, s.

        Returns
        -------
        numpy.ndarray
            The equilibrium roll, rad.
        """
        c0, c1, tr = self.offset
        return c0 + c1 * (np.asarray(t, float) - tr)

    @property
    def amplitudes(self) -> np.ndarray:
        """Amplitudes |peaks_phi| of the extrema used, rad."""
        return np.abs(self.peaks_phi)

    def decrement_model(self) -> tuple[float, float, float]:
        """(w0, zeta, q) of the decrement fit, w0 from the zero-crossing period and zeta_eq at the mean amplitude."""
        ze = float(self.decrement.zeta_eq(np.mean(self.amplitudes))[0])
        w0 = 2 * math.pi / self.period_zc / math.sqrt(max(1e-12, 1 - min(ze * ze, 0.99)))
        return w0, self.decrement.zeta, self.decrement.q

    def best(self) -> tuple[float, float, float, np.ndarray | None, str]:
        """(w0, zeta, q, cov of (zeta, q) or None, which): the record fit when it converged, else the decrement."""
        if self.record is not None and self.record.converged:
            return self.record.omega0, self.record.zeta, self.record.q, self.record.cov[1:3, 1:3], 'record'
        w0, z, q = self.decrement_model()
        c = self.decrement.cov
        cov = np.array([[c[0, 0] / math.pi ** 2, c[0, 1] / (math.pi * QUADRATIC_B)],
                        [c[0, 1] / (math.pi * QUADRATIC_B), c[1, 1] / QUADRATIC_B ** 2]])
        return w0, z, q, cov, 'decrement'


# --- the record on a uniform grid ---------------------------------------------------------------------------

def _uniform(t, roll):
    """(t_u, roll_u, resampled, max_gap s, dt): the finite samples, linearly resampled to their median step
    when the sampling is uneven (spread > 1 %) or has missing samples.
    """
    ok = np.isfinite(roll)
    tf, rf = t[ok], roll[ok]
    steps = np.diff(tf)
    dt = float(np.median(np.diff(t)))
    if not dt > 0:
        raise DecayError('the time step is zero')
    max_gap = float(np.max(steps)) if steps.size else 0.0
    uneven = bool(np.any(np.abs(steps - dt) > 0.01 * dt))
    if not uneven and ok.all():
        return tf, rf, False, max_gap, dt
    n = int(math.floor((tf[-1] - tf[0]) / dt + 1e-9)) + 1
    tu = tf[0] + dt * np.arange(n)
    return tu, np.interp(tu, tf, rf), True, max_gap, dt


def _dominant_frequency(x, dt):
    """The frequency (Hz) of the largest peak of the record's spectrum (Hann window, zero-padded), above
    two cycles per record.
    """
    n = x.size
    y = (x - np.mean(x)) * np.hanning(n)
    nfft = 1 << int(math.ceil(math.log2(max(8 * n, 256))))
    power = np.abs(np.fft.rfft(y, nfft)) ** 2
    f = np.fft.rfftfreq(nfft, dt)
    band = f >= 2.0 / (n * dt)
    if not np.any(band) or not np.max(power[band]) > 0:
        raise DecayError('the record does not oscillate (no spectral peak)')
    return float(f[band][np.argmax(power[band])])


def _lowpass(x, dt, f_roll, cutoff):
    """Zero-phase 4th-order Butterworth at ``cutoff`` x the roll frequency (Hz returned; nan: not filtered)."""
    fc = cutoff * f_roll
    nyquist = 0.5 / dt
    if cutoff <= 0 or fc >= 0.8 * nyquist or x.size < 64:
        return x.copy(), math.nan
    sos = signal.butter(4, fc, fs=1.0 / dt, output='sos')
    # even padding over three periods: a record that starts (or ends) at an extremum keeps it unbiased
    padlen = min(x.size - 1, int(3.0 / (f_roll * dt)))
    return signal.sosfiltfilt(sos, x, padtype='even', padlen=padlen), fc


def _extrema(y, dt, period, prominence):
    """Alternating extrema of ``y``: (indices, sub-sample times offset in samples, values)."""
    distance = max(1, int(0.3 * period / dt))
    hi, _ = signal.find_peaks(y, distance=distance, prominence=prominence)
    lo, _ = signal.find_peaks(-y, distance=distance, prominence=prominence)
    idx = np.concatenate([hi, lo])
    kind = np.concatenate([np.ones(hi.size), -np.ones(lo.size)])
    order = np.argsort(idx)
    idx, kind = idx[order], kind[order]
    keep_i, keep_k = [], []
    for i, k in zip(idx, kind):               # a run of one kind keeps its most extreme member
        if keep_k and keep_k[-1] == k:
            if k * y[i] > k * y[keep_i[-1]]:
                keep_i[-1] = i
            continue
        keep_i.append(i)
        keep_k.append(k)
    idx = np.asarray(keep_i, int)
    frac = np.zeros(idx.size)
    val = y[idx].astype(float)
    inner = (idx > 0) & (idx < y.size - 1)
    i = idx[inner]
    ym, y0, yp = y[i - 1], y[i], y[i + 1]
    den = ym - 2 * y0 + yp
    with np.errstate(divide='ignore', invalid='ignore'):
        d = np.where(den != 0, 0.5 * (ym - yp) / den, 0.0)
    d = np.clip(d, -0.5, 0.5)
    frac[inner] = d
    val[inner] = y0 - 0.25 * (ym - yp) * d
    return idx, frac, val


def _midlevels(tk, pk):
    """Equilibrium estimates at t[k] from three alternating extrema about a geometric (linearly damped)
    envelope: (p[k-1] - c)(p[k+1] - c) = (p[k] - c)^2, c = (p[k-1] p[k+1] - p[k]^2) / (p[k-1] + p[k+1] - 2 p[k]).
    """
    if pk.size < 3:
        return tk[:0], pk[:0]
    a, b, c = pk[:-2], pk[1:-1], pk[2:]
    den = a + c - 2 * b
    with np.errstate(divide='ignore', invalid='ignore'):
        mid = np.where(np.abs(den) > 0, (a * c - b * b) / den, 0.25 * (a + 2 * b + c))
    return tk[1:-1], mid


def _line(tm, m, t_ref):
    """(c0, c1) of a least-squares line through the mid-levels (a constant with fewer than 4)."""
    if m.size == 0:
        return 0.0, 0.0
    if m.size < 4:
        return float(np.mean(m)), 0.0
    c1, c0 = np.polyfit(tm - t_ref, m, 1)
    return float(c0), float(c1)


def _crossings(t, x):
    """Times where ``x`` changes sign (linear interpolation)."""
    s = np.signbit(x)
    i = np.nonzero(s[1:] != s[:-1])[0]
    x0, x1 = x[i], x[i + 1]
    with np.errstate(divide='ignore', invalid='ignore'):
        frac = np.where(x1 != x0, x0 / (x0 - x1), 0.0)
    return t[i] + frac * (t[i + 1] - t[i])


# --- the decrement fit ---------------------------------------------------------------------------------------

def _gls(X, y):
    """GLS of y = X beta with the tridiagonal [2, -1] noise covariance of successive decrements:
    (beta, covariance scaled by the residual, dof).
    """
    n = y.size
    S = 2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)       # one extremum's noise in two decrements
    W = np.linalg.inv(S)
    A = X.T @ W @ X
    beta = np.linalg.solve(A, X.T @ W @ y)
    r = y - X @ beta
    dof = n - X.shape[1]
    s2 = float(r @ W @ r / dof) if dof > 0 else math.nan
    return beta, s2 * np.linalg.inv(A), dof


def fit_decrement(amplitudes: ArrayLike) -> DecrementFit:
    """GLS fit of dphi = a phi_m + b phi_m^2 to successive half-cycle amplitudes (rad): a :class:`DecrementFit`.

    Parameters
    ----------
    amplitudes : array_like
        Successive half-cycle amplitudes, rad.

    Returns
    -------
    DecrementFit
        The fit.

    Raises
    ------
    DecayError
        With fewer than 4 amplitudes (3 decrements).
    """
    amp = np.asarray(amplitudes, float)
    dphi = amp[:-1] - amp[1:]
    phi_m = 0.5 * (amp[:-1] + amp[1:])
    if dphi.size < 3:
        raise DecayError(f'{amp.size} free-decay extrema give {dphi.size} decrement(s); the fit needs at least 3')
    beta, cov, dof = _gls(np.column_stack([phi_m, phi_m ** 2]), dphi)
    return DecrementFit(float(beta[0]), float(beta[1]), cov, phi_m, dphi, dof)


def fit_decrement_offset(tk: np.ndarray, pk: np.ndarray, t_ref: float,
                         drift: bool = True) -> tuple[DecrementFit, float, float]:
    """The decrement fit with the equilibrium c0 + c1 (t - t_ref) fitted with it.

    From the signed extrema ``pk`` at ``tk``: with s_k = sign(p_k - c), |p_k - c_k| - |p_k+1 - c_k+1| = s_k (p_k +
    p_k+1) - s_k (c_k + c_k+1), linear in (a, b, c0, c1). Returns (:class:`DecrementFit` on the amplitudes about the
    fitted line, c0, c1).

    Parameters
    ----------
    tk : numpy.ndarray
        Times of the extrema, s.
    pk : numpy.ndarray
        Signed extrema, rad.
    t_ref : float
        Reference time of the equilibrium line, s.
    drift : bool
        Fit a drift c1 too (with at least 7 extrema).

    Returns
    -------
    fit : DecrementFit
        The decrement fit about the fitted line.
    c0 : float
        Equilibrium at ``t_ref``, rad.
    c1 : float
        Its drift, rad/s.
    """
    c0, c1 = 0.0, 0.0
    n = pk.size - 1
    use_drift = drift and n >= 6
    if n < 3 + (1 if use_drift else 0) + 1:
        amp = np.abs(pk)
        return fit_decrement(amp), c0, c1
    sk = np.sign(pk[:-1] - np.mean(pk))
    sk = sk[0] * (-1.0) ** np.arange(n)
    for _ in range(3):                  # phi_m about the current line, then refit
        ck = c0 + c1 * (tk - t_ref)
        amp = np.abs(pk - ck)
        phi_m = 0.5 * (amp[:-1] + amp[1:])
        y = sk * (pk[:-1] + pk[1:])
        cols = [phi_m, phi_m ** 2, 2 * sk]
        if use_drift:
            cols.append(sk * (tk[:-1] + tk[1:] - 2 * t_ref))
        beta, cov, dof = _gls(np.column_stack(cols), y)
        c0 = float(beta[2])
        c1 = float(beta[3]) if use_drift else 0.0
    amp = np.abs(pk - (c0 + c1 * (tk - t_ref)))
    dphi = amp[:-1] - amp[1:]
    phi_m = 0.5 * (amp[:-1] + amp[1:])
    return DecrementFit(float(beta[0]), float(beta[1]), cov[:2, :2], phi_m, dphi, dof), c0, c1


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
    y0 = np.zeros(12)
    y0[0], y0[1] = phi0, v0
    y0[2 + 3], y0[2 + 5 + 4] = 1.0, 1.0
    scale = max(abs(phi0), abs(v0) / max(w0, 1e-9), 1e-9)
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')
        sol, info = integrate.odeint(_rhs, y0, tt, args=(w0, z, q), rtol=1e-9, atol=1e-12 * scale,
                                     mxstep=200_000, full_output=True)
    ok = info.get('message', '') == 'Integration successful.' and np.all(np.isfinite(sol))
    if sensitivities:
        return sol[:, 0], sol[:, 2:7], ok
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
    sel = t >= t0
    tt, y = t[sel] - t0, roll[sel]
    if tt.size > max_samples:
        step = int(math.ceil(tt.size / max_samples))
        tt, y = tt[::step], y[::step]
    x0 = np.asarray(x0, float)
    amp = max(abs(x0[3]), 1e-6)
    scale = np.array([x0[0], max(abs(x0[1]), 0.01), max(abs(x0[2]), 0.02 / amp), amp, amp * x0[0], amp,
                      amp / max(tt[-1], 1e-9)])
    if tt[0] > 0:
        tt = np.concatenate([[0.0], tt])
        y = np.concatenate([[math.nan], y])
    keep = np.isfinite(y)
    failure = {'flag': False}
    cache = {}

    def model(u):
        key = u.tobytes()
        if key not in cache:
            x = u * scale
            phi, sens, ok = simulate_model(tt, *x[:5], sensitivities=True)
            if not ok:
                failure['flag'] = True
            cache.clear()
            cache[key] = (x, phi, sens)
        return cache[key]

    def residual(u):
        x, phi, _ = model(u)
        r = phi + x[5] + x[6] * tt - y
        r = r[keep]
        return np.where(np.isfinite(r), r, 1e3 * amp)

    def jacobian(u):
        _, _, sens = model(u)
        J = np.column_stack([sens, np.ones_like(tt), tt])[keep]
        return np.where(np.isfinite(J), J, 0.0) * scale

    lower = np.array([0.3 * x0[0], -0.5, -np.inf, -np.inf, -np.inf, -np.inf, -np.inf]) / scale
    upper = np.array([3.0 * x0[0], 2.0, np.inf, np.inf, np.inf, np.inf, np.inf]) / scale
    u0 = np.clip(x0 / scale, lower + 1e-9, upper - 1e-9)
    res = optimize.least_squares(residual, u0, jac=jacobian, bounds=(lower, upper), method='trf',
                                 x_scale=1.0, xtol=1e-10, ftol=1e-12, gtol=1e-10, max_nfev=200)
    x = res.x * scale
    r = res.fun
    n, p = r.size, x.size
    rms = float(np.sqrt(np.mean(r ** 2)))
    rho = float(np.corrcoef(r[:-1], r[1:])[0, 1]) if n > 3 and np.std(r) > 0 else 0.0
    rho = min(max(rho, 0.0), 0.999)
    inflate = (1 + rho) / (1 - rho)
    J = res.jac / scale
    try:
        cov = np.linalg.inv(J.T @ J) * float(r @ r) / max(n - p, 1) * inflate
    except np.linalg.LinAlgError:
        cov = np.full((p, p), math.nan)
    converged = bool(res.success) and not failure['flag'] and bool(np.all(np.isfinite(x)))
    at_bound = bool(np.any(np.isclose(res.x, lower)) or np.any(np.isclose(res.x, upper)))
    message = '' if converged and not at_bound else (
        'a parameter reached its bound' if at_bound else f'not converged: {res.message}')
    return RecordFit(x, cov, float(t0), rms, int(n), rho, converged and not at_bound, message)


def model_peaks(w0: float, z: float, q: float, phi0: float, v0: float, times: ArrayLike) -> np.ndarray:
    """|roll| of the model started at (phi0, v0) at t = 0 at its extrema nearest each of ``times``.

    ``times`` s from the start; NaN where it has none within a quarter period.

    Parameters
    ----------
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
    times : array_like
        Times from the start, s, increasing.

    Returns
    -------
    numpy.ndarray
        The model's |roll| at its extrema nearest ``times``, rad.
    """
    period = 2 * math.pi / w0
    times = np.asarray(times, float)
    t_end = float(times[-1]) + 0.5 * period
    n = int(max(64, 200 * t_end / period)) + 1
    tt = np.linspace(0.0, t_end, n)
    phi, ok = simulate_model(tt, w0, z, q, phi0, v0)
    out = np.full(times.size, math.nan)
    if not ok:
        return out
    idx, frac, val = _extrema(phi, tt[1] - tt[0], period, prominence=0.0)
    tk = tt[idx] + frac * (tt[1] - tt[0])
    if abs(phi[0]) >= abs(phi[1]):              # started at (or just after) an extremum
        tk, val = np.concatenate([[0.0], tk]), np.concatenate([[phi[0]], val])
    if not tk.size:
        return out
    j = np.abs(times[:, None] - tk[None, :]).argmin(axis=1)
    near = np.abs(times - tk[j]) <= 0.25 * period
    out[near] = np.abs(val[j[near]])
    return out


# --- the analysis ----------------------------------------------------------------------------------------------

def analyze_decay(t: ArrayLike, roll: ArrayLike, options: DecayOptions = DecayOptions(), source: str = '',
                  progress: Callable[[str], object] | None = None) -> DecayAnalysis:
    """Analyse a roll-decay record (times s, roll rad; NaN = missing): a :class:`DecayAnalysis`.

    Or a :class:`DecayError` that says why the record cannot be analysed. ``progress(stage)`` is called before
    the whole-record fit, the slow part.

    Parameters
    ----------
    t : array_like
        Times, s, 1-D.
    roll : array_like
        Roll, rad, same shape; NaN: missing.
    options : DecayOptions
        The analysis options.
    source : str
        Where the record came from (kept in the analysis).
    progress : callable or None
        ``progress(stage)`` before the whole-record fit.

    Returns
    -------
    DecayAnalysis
        What the analysis found.

    Raises
    ------
    DecayError
        When the record cannot be read as a decay (shapes, too few samples or extrema, gaps, no oscillation).
    """
    t = np.asarray(t, float)
    roll = np.asarray(roll, float)
    if t.shape != roll.shape or t.ndim != 1:
        raise DecayError('times and roll must be 1-D arrays of the same length')
    if np.count_nonzero(np.isfinite(roll)) < 20:
        raise DecayError('fewer than 20 roll samples')
    tu, ru, resampled, max_gap, dt = _uniform(t, roll)
    f_roll = _dominant_frequency(ru, dt)
    period0 = 1.0 / f_roll
    if max_gap > MAX_GAP_PERIODS * period0 + dt * 1.5:
        raise DecayError(f'a gap of {max_gap:.4g} s in the samples is longer than a tenth of the roll period '
                         f'({period0:.4g} s): the extrema cannot be placed; cut the record or fill the gap')
    if period0 < 8 * dt:
        raise DecayError(f'the roll period {period0:.4g} s is shorter than 8 samples ({dt:.4g} s each): sample '
                         'faster')
    filt, fc = _lowpass(ru, dt, f_roll, options.cutoff)
    resid = ru - filt
    noise = float(np.std(resid)) if np.isfinite(fc) else float(np.median(np.abs(np.diff(ru)))) / 0.6745 / math.sqrt(2)
    span = float(np.max(filt) - np.min(filt))
    if not span > 0:
        raise DecayError('the roll record is constant')
    idx, frac, val = _extrema(filt, dt, period0, prominence=max(3 * noise, 1e-6 * span))
    inside = tu[idx] < tu[-1] - 0.3 * period0          # the filter's end effects: no extremum near the end
    idx, frac, val = idx[inside], frac[inside], val[inside]
    if idx.size < MIN_PEAKS:
        raise DecayError(f'only {idx.size} extrema in the record; a decay needs at least {MIN_PEAKS}')
    tk = tu[idx] + frac * dt
    tm, m = _midlevels(tk, val)
    c0 = float(np.median(m)) if m.size else 0.0
    if np.sign(filt[0] - c0) != np.sign(val[0] - c0) and abs(filt[0] - c0) > abs(val[0] - c0):
        idx, frac, val = np.concatenate([[0], idx]), np.concatenate([[0.0], frac]), np.concatenate([[filt[0]], val])
        tk = tu[idx] + frac * dt                # the record starts at the held heel: a release extremum
    amp = np.abs(val - c0)
    k0 = int(np.argmax(amp))
    min_amp = options.min_amplitude_rad
    if min_amp is None:
        min_amp = max(10 * noise, 0.05 * amp[k0])
    # held heel: the release extremum is flat for a large part of a period
    level = 0.02 * amp[k0]
    i0 = idx[k0]
    near = np.abs(filt - val[k0]) <= level
    lo = i0
    while lo > 0 and near[lo - 1]:
        lo -= 1
    hi = i0
    while hi < filt.size - 1 and near[hi + 1]:
        hi += 1
    held = (hi - lo) * dt > PLATEAU_PERIODS * period0
    release_t = float(tu[hi]) if held else float(tk[k0])
    start = k0 + (1 if held else 0) + int(options.skip_peaks)
    # the free decay: extrema while they shrink and stay above the floor; the equilibrium first from the
    # geometric mid-levels, then fitted with the decrement curve, and the extent found again about it
    t_ref = float(tk[start]) if start < tk.size else float(tk[-1])
    dec = None
    for attempt in range(3):
        end = _decay_end(amp, start, min_amp, noise)
        if start >= idx.size or amp[start] < min_amp or end + 1 - start < MIN_PEAKS:
            break
        if attempt == 0:
            tm, m = _midlevels(tk[start:end + 1], val[start:end + 1])
            c0, c1 = _line(tm, m, t_ref)
        else:
            dec, c0, c1 = fit_decrement_offset(tk[start:end + 1], val[start:end + 1], t_ref)
        amp = np.abs(val - (c0 + c1 * (tk - t_ref)))
    used = np.arange(start, end + 1)
    if dec is None or start >= idx.size or amp[start] < min_amp or used.size < MIN_PEAKS:
        n_used = used.size if start < idx.size and amp[start] >= min_amp else 0
        raise DecayError(f'too few free-decay extrema: {n_used} above {math.degrees(min_amp):.3g} deg after the '
                         f'release at t = {release_t:.4g} s (need at least {MIN_PEAKS}; a longer record, a larger '
                         'release angle, or a lower --min-amplitude)')
    peaks_t = tk[used]
    eq_peaks = c0 + c1 * (peaks_t - t_ref)
    peaks_phi = val[used] - eq_peaks
    if not np.all(np.sign(peaks_phi[1:]) != np.sign(peaks_phi[:-1])):
        raise DecayError('the extrema after the release do not alternate about the equilibrium: not a free decay')
    # periods
    win = (tu >= peaks_t[0]) & (tu <= peaks_t[-1])
    zc = _crossings(tu[win], filt[win] - (c0 + c1 * (tu[win] - t_ref)))
    periods = zc[2:] - zc[:-2]
    if periods.size < 1:
        raise DecayError('fewer than three zero crossings in the free decay')
    period_zc = float(np.mean(periods))
    period_zc_std = float(np.std(periods, ddof=1)) if periods.size > 1 else math.nan
    pp = peaks_t[2:] - peaks_t[:-2]
    period_pk = float(np.mean(pp)) if pp.size else math.nan
    period_pk_std = float(np.std(pp, ddof=1)) if pp.size > 1 else math.nan
    if dec.phi_m.size != used.size - 1:
        dec, c0, c1 = fit_decrement_offset(peaks_t, val[used], t_ref)
        peaks_phi = val[used] - (c0 + c1 * (peaks_t - t_ref))
    analysis = DecayAnalysis(tu, ru, filt, (c0, c1, t_ref), release_t, bool(held), peaks_t, peaks_phi, zc,
                             period_zc, period_zc_std, periods, period_pk, period_pk_std, dec, None, noise,
                             float(min_amp), resampled, max_gap, fc, source=source)
    w0d, zd, qd = analysis.decrement_model()
    analysis.peak_errors['decrement'] = _peak_errors(analysis, w0d, zd, qd, float(peaks_phi[0]), 0.0)
    if options.record_fit:
        if progress is not None:
            progress('whole-record fit')
        ok = np.isfinite(roll) & (t >= peaks_t[0]) & (t <= peaks_t[-1])
        x0 = (w0d, zd, qd, float(peaks_phi[0]), 0.0, float(eq_peaks[0]), c1)
        fit = fit_record(t[ok], roll[ok], float(peaks_t[0]), x0, options.max_fit_samples)
        analysis.record = fit
        p = fit.params
        analysis.peak_errors['record'] = _peak_errors(analysis, p[0], p[1], p[2], p[3], p[4])
    return analysis


def _decay_end(amp, start, min_amp, noise):
    """Index of the last extremum of the free decay from ``start``: the amplitudes stay above ``min_amp``, do
    not grow (beyond 3 noise sigmas), and no decrement jumps past 3 times the median of the six before it
    (plus 4 noise sigmas: the model stopped, hit a wall, or was touched).
    """
    end = start
    while end + 1 < amp.size and amp[end + 1] >= min_amp and amp[end + 1] <= amp[end] + 3 * noise:
        d = amp[start:end + 1][-7:]
        steps = d[:-1] - d[1:]
        if steps.size >= 3 and amp[end] - amp[end + 1] > 3 * max(float(np.median(steps)), 0.0) + 4 * noise:
            break
        end += 1
    return end


def _peak_errors(analysis, w0, z, q, phi0, v0):
    measured = analysis.amplitudes
    model = model_peaks(w0, z, q, phi0, v0, analysis.peaks_t - analysis.peaks_t[0])
    return (model - measured) / measured


# --- reports ---------------------------------------------------------------------------------------------------

def amplitude_rows(analysis: DecayAnalysis, amplitudes_rad: ArrayLike,
                   c44: float | None = None) -> dict[str, list]:
    """Columns of the report at stated amplitudes (rad).

    zeta_eq of both fits with sigmas, and with the restoring ``c44`` (N m/rad) the equivalent linear B44
    (kg m^2/s).

    Parameters
    ----------
    analysis : DecayAnalysis
        The analysis.
    amplitudes_rad : array_like
        Roll amplitudes, rad.
    c44 : float or None
        Roll restoring, N m/rad; None: no dimensional columns.

    Returns
    -------
    dict
        {column name with its unit: values}.
    """
    amp = np.asarray(amplitudes_rad, float)
    zd, sd = analysis.decrement.zeta_eq(amp)
    A = analysis.amplitudes
    cols = {'amplitude_deg': np.degrees(amp), 'amplitude_rad': amp,
            'in_fitted_range': (amp >= A.min() * (1 - 1e-9)) & (amp <= A.max() * (1 + 1e-9)),
            'zeta_eq_decrement': zd, 'zeta_eq_decrement_sigma': sd}
    rec = analysis.record
    if rec is not None:
        zr, sr = rec.zeta_eq(amp) if rec.converged else (np.full(amp.size, math.nan),) * 2
        cols['zeta_eq_record'] = zr
        cols['zeta_eq_record_sigma'] = sr
    if c44 is not None:
        w0, z, q, cov, which = analysis.best()
        inertia = c44 / w0 ** 2
        ze = z + HARMONIC_Q * q * amp
        var = cov[0, 0] + 2 * HARMONIC_Q * amp * cov[0, 1] + (HARMONIC_Q * amp) ** 2 * cov[1, 1]
        cols['B44_eq_kg_m2_per_s'] = 2 * ze * w0 * inertia
        cols['B44_eq_sigma_kg_m2_per_s'] = 2 * np.sqrt(np.maximum(var, 0)) * w0 * inertia
    return {k: list(v) for k, v in cols.items()}


def peak_rows(analysis: DecayAnalysis) -> dict[str, list]:
    """Columns of the extrema used: time, signed roll about the equilibrium, and each model's relative error.

    Parameters
    ----------
    analysis : DecayAnalysis
        The analysis.

    Returns
    -------
    dict
        {column name with its unit: values}.
    """
    cols = {'t_s': analysis.peaks_t, 'roll_rad': analysis.peaks_phi, 'roll_deg': np.degrees(analysis.peaks_phi),
            'amplitude_rad': analysis.amplitudes}
    n = analysis.peaks_t.size
    dphi = np.full(n, math.nan)
    dphi[:-1] = analysis.decrement.dphi
    cols['decrement_rad'] = dphi
    for name, err in analysis.peak_errors.items():
        cols[f'{name}_model_error'] = err
    return {k: list(v) for k, v in cols.items()}


def _sd(var):
    return math.sqrt(max(float(var), 0.0)) if np.isfinite(var) else math.nan


def summary(analysis: DecayAnalysis, c44: float | None = None) -> dict[str, float | int | bool | str]:
    """The scalar results, keys with their units (SI; ``_sigma`` = 1 sigma).

    Parameters
    ----------
    analysis : DecayAnalysis
        The analysis.
    c44 : float or None
        Roll restoring, N m/rad; None: no dimensional results.

    Returns
    -------
    dict
        {key with its unit: value}.
    """
    d, r = analysis.decrement, analysis.record
    c0, c1, _ = analysis.offset
    out = {
        'release_t_s': analysis.release_t, 'held_release': analysis.held_release,
        'first_peak_t_s': float(analysis.peaks_t[0]), 'last_peak_t_s': float(analysis.peaks_t[-1]),
        'peaks': int(analysis.peaks_t.size), 'release_amplitude_deg': float(math.degrees(analysis.amplitudes[0])),
        'last_amplitude_deg': float(math.degrees(analysis.amplitudes[-1])),
        'min_amplitude_deg': math.degrees(analysis.min_amplitude),
        'period_zero_crossing_s': analysis.period_zc, 'period_zero_crossing_std_s': analysis.period_zc_std,
        'full_periods': int(analysis.periods_zc.size),
        'period_peaks_s': analysis.period_peaks, 'period_peaks_std_s': analysis.period_peaks_std,
        'offset_deg': math.degrees(c0), 'drift_deg_per_s': math.degrees(c1),
        'noise_std_deg': math.degrees(analysis.noise_std),
        'lowpass_cutoff_Hz': analysis.cutoff_hz, 'resampled': analysis.resampled, 'max_gap_s': analysis.max_gap,
        'decrement_a': d.a, 'decrement_a_sigma': _sd(d.cov[0, 0]),
        'decrement_b_per_rad': d.b, 'decrement_b_sigma_per_rad': _sd(d.cov[1, 1]),
        'decrement_zeta': d.zeta, 'decrement_q_per_rad': d.q,
        'decrement_peak_error_max': float(np.nanmax(np.abs(analysis.peak_errors['decrement']))),
    }
    if r is not None:
        out.update({
            'record_fit_converged': r.converged, 'record_fit_message': r.message,
            'omega0_rad_per_s': r.omega0, 'omega0_sigma_rad_per_s': r.sigma('omega0'),
            'natural_period_undamped_s': 2 * math.pi / r.omega0, 'period_fit_s': r.damped_period,
            'period_fit_vs_zero_crossing': r.damped_period / analysis.period_zc - 1,
            'record_zeta': r.zeta, 'record_zeta_sigma': r.sigma('zeta'),
            'record_q_per_rad': r.q, 'record_q_sigma_per_rad': r.sigma('q'),
            'record_rms_deg': math.degrees(r.rms), 'record_residual_correlation': r.correlation,
            'record_peak_error_max': float(np.nanmax(np.abs(analysis.peak_errors['record']))),
        })
    if c44 is not None:
        w0, z, q, cov, which = analysis.best()
        inertia = c44 / w0 ** 2
        out.update({
            'dimensional_from': which, 'C44_N_m_per_rad': c44, 'I44_plus_A44_kg_m2': inertia,
            'B44_linear_kg_m2_per_s': 2 * z * w0 * inertia,
            'B44_linear_sigma_kg_m2_per_s': 2 * math.sqrt(max(cov[0, 0], 0)) * w0 * inertia,
            'B44q_N_m_s2': q * inertia, 'B44q_sigma_N_m_s2': math.sqrt(max(cov[1, 1], 0)) * inertia,
        })
    return out


def dimensional(analysis: DecayAnalysis, c44: float) -> tuple[float, float, float, float, str]:
    """(I44 + A44 kg m^2, B1 kg m^2/s, B44q N m s^2, w0 rad/s, which fit) with the restoring ``c44`` (N m/rad).

    Parameters
    ----------
    analysis : DecayAnalysis
        The analysis.
    c44 : float
        Roll restoring, N m/rad.

    Returns
    -------
    tuple
        (I44 + A44 kg m^2, B1 kg m^2/s, B44q N m s^2, w0 rad/s, 'record' or 'decrement').
    """
    w0, z, q, _, which = analysis.best()
    inertia = c44 / w0 ** 2
    return inertia, 2 * z * w0 * inertia, q * inertia, w0, which
