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

* beside that two-term model (the form of the vessel file's viscous block), the cubic model: the decrement curve
  with a cubic term c phi_m^3, the damped frequency against amplitude from the half periods between zero crossings
  (the backbone, w = w_d (1 + (3/8) k3 phi_a^2)), and the whole record fitted with a cubic damping q3 phi'^3 and a
  cubic restoring w0^2 k3 phi^3; each cubic term is kept only when it is more than 3 sigma from zero and the
  Bayesian information criterion (samples counted as n (1 - rho) / (1 + rho)) drops.

Relations (derived by the energy balance over a half cycle at w ~ w0, and checked on exact decays in the
tests): the energy lost, pi w B1 phi_m^2 / 2 + (4/3) w^2 B2 phi_m^3, equals C44 phi_m dphi, so for the
*half-cycle* decrement a = pi zeta and b = (4/3) q. The harmonic (equivalent linear) damping at amplitude
phi_a, B_eq = B1 + (8 / 3 pi) w phi_a B2, is zeta_eq(phi_a) = zeta + (4 / 3 pi) q phi_a = (a + b phi_a) / pi.
Dimensional, with the restoring C44 = rho g V GM: I44 + A44 = C44 / w0^2, B1 = 2 zeta w0 (I44 + A44),
B44q = q (I44 + A44) (N m s^2). A cubic damping loses (3 pi / 8) w^3 B3 phi_m^4 per half cycle: c = (3 pi / 8) q3 w0
(q3 = B3 / (I44 + A44), s/rad^2) and zeta_eq gains (3/8) q3 w0 phi_a^2; a restoring C44 (phi + k3 phi^3) (Duffing)
rolls at w0 (1 + (3/8) k3 phi_a^2) at amplitude phi_a.

SI inside (s, rad); pure numpy/scipy. The analysis refuses, with one line that says why, a record it cannot
read as a decay (too few extrema, gaps longer than a tenth of a period, no oscillation).
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike
from scipy import signal

from .roll_decay_fits import (
    CUBIC_C,
    HALF_CYCLE_ZETA,
    HARMONIC_Q,
    QUADRATIC_B,
    Backbone,
    CubicDecrementFit,
    DecayError,
    DecrementFit,
    fit_backbone,
    fit_decrement_cubic,
    fit_decrement_offset,
)
from .roll_decay_records import (
    CubicFit,
    RecordFit,
    fit_cubic_model,
    fit_record,
    simulate_cubic,
    simulate_model,
)

MIN_PEAKS = 4                             # three decrements: two coefficients and a residual
MAX_GAP_PERIODS = 0.1                     # a gap longer than this fraction of the period is refused
PLATEAU_PERIODS = 0.15                    # a release peak flat (within 2 %) this long was a held heel
DEFAULT_AMPLITUDES_DEG = (5.0, 10.0, 15.0)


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
    cubic : bool
        Also fit the cubic model (cubic damping and cubic restoring; kept only where the data resolve them).
    max_fit_samples : int
        At most this many samples enter the whole-record fit (the record is decimated beyond).
    """

    cutoff: float = 4.0
    min_amplitude_rad: float | None = None
    skip_peaks: int = 0
    record_fit: bool = True
    cubic: bool = True
    max_fit_samples: int = 40_000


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
    decrement3 : CubicDecrementFit or None
        The decrement curve with a cubic term; None when not fitted.
    backbone : Backbone or None
        The roll frequency against amplitude from the zero crossings; None when not fitted.
    record3 : CubicFit or None
        The cubic model fitted to the whole record; None when not run.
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
    decrement3: CubicDecrementFit | None = None
    backbone: Backbone | None = None
    record3: CubicFit | None = None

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

    def cubic_decrement_model(self) -> tuple[float, float, float, float, float]:
        """(w0 rad/s, zeta, q 1/rad, q3 s/rad^2, k3 1/rad^2) of the cubic decrement curve and the backbone.

        The curve's terms where it is resolved (else the two-term curve's, q3 = 0); w0 and k3 from the backbone
        where k3 is resolved (else w0 from the zero-crossing period, k3 = 0).
        """
        w0, z, q = self.decrement_model()
        q3, k3 = 0.0, 0.0
        bb = self.backbone
        if bb is not None and bb.resolved:
            k3 = bb.k3
            ze = float(self.decrement.zeta_eq(np.mean(self.amplitudes))[0])
            w0 = bb.omega_d / math.sqrt(max(1e-12, 1 - min(ze * ze, 0.99)))
        d3 = self.decrement3
        if d3 is not None and d3.resolved:
            z, q, q3 = d3.a / HALF_CYCLE_ZETA, d3.b / QUADRATIC_B, d3.c / (CUBIC_C * w0)
        return w0, z, q, q3, k3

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


def model_peaks(w0: float, z: float, q: float, phi0: float, v0: float, times: ArrayLike, q3: float = 0.0,
                k3: float = 0.0) -> np.ndarray:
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
    q3 : float
        Cubic damping, s/rad^2 (the cubic model, :func:`simulate_cubic`).
    k3 : float
        Cubic restoring C44c / C44, 1/rad^2.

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
    if q3 == 0.0 and k3 == 0.0:
        phi, ok = simulate_model(tt, w0, z, q, phi0, v0)
    else:
        phi, ok = simulate_cubic(tt, w0, z, q, q3, k3, phi0, v0)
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
    cubic = None
    if options.cubic:
        if analysis.amplitudes.size >= 5:
            analysis.decrement3 = fit_decrement_cubic(analysis.amplitudes)
        analysis.backbone = fit_backbone(zc, peaks_t, analysis.amplitudes)
        cubic = analysis.cubic_decrement_model()
        w3, z3, q3, c3, k3 = cubic
        analysis.peak_errors['decrement3'] = _peak_errors(analysis, w3, z3, q3, float(peaks_phi[0]), 0.0, c3, k3)
    if options.record_fit:
        if progress is not None:
            progress('whole-record fit')
        ok = np.isfinite(roll) & (t >= peaks_t[0]) & (t <= peaks_t[-1])
        x0 = (w0d, zd, qd, float(peaks_phi[0]), 0.0, float(eq_peaks[0]), c1)
        fit = fit_record(t[ok], roll[ok], float(peaks_t[0]), x0, options.max_fit_samples)
        analysis.record = fit
        p = fit.params
        analysis.peak_errors['record'] = _peak_errors(analysis, p[0], p[1], p[2], p[3], p[4])
        if cubic is not None and fit.converged:
            if progress is not None:
                progress('cubic model')
            w3, z3, q3, c3, k3 = cubic
            x0 = (w3, z3, q3, c3, k3, p[3], p[4], p[5], p[6])
            fit3 = fit_cubic_model(t[ok], roll[ok], fit, x0, options.max_fit_samples)
            analysis.record3 = fit3
            r = fit3.params
            tt = np.arange(0.0, float(peaks_t[-1] - peaks_t[0]), min(dt, period_zc / 50))
            phi3, ok3 = simulate_cubic(tt, *r[:7])
            z3c = _crossings(tt, phi3)
            if ok3 and z3c.size >= 3:
                fit3.period_model = float(np.mean(z3c[2:] - z3c[:-2]))
            analysis.peak_errors['record3'] = _peak_errors(analysis, r[0], r[1], r[2], r[5], r[6], r[3], r[4])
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


def _peak_errors(analysis, w0, z, q, phi0, v0, q3=0.0, k3=0.0):
    measured = analysis.amplitudes
    model = model_peaks(w0, z, q, phi0, v0, analysis.peaks_t - analysis.peaks_t[0], q3, k3)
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
    d3 = analysis.decrement3
    if d3 is not None:
        zd3, sd3 = d3.zeta_eq(amp)
        cols['zeta_eq_decrement3'] = zd3
        cols['zeta_eq_decrement3_sigma'] = sd3
    if analysis.backbone is not None:
        cols['period_backbone_s'] = analysis.backbone.period(amp)
    r3 = analysis.record3
    if r3 is not None:
        zr3, sr3 = r3.zeta_eq(amp) if r3.converged else (np.full(amp.size, math.nan),) * 2
        cols['zeta_eq_record3'] = zr3
        cols['zeta_eq_record3_sigma'] = sr3
        cols['period_record3_s'] = r3.period(amp) if r3.converged else np.full(amp.size, math.nan)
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
    out.update(_cubic_summary(analysis, c44))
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


def _cubic_summary(analysis, c44):
    """The summary keys of the cubic decrement curve, the backbone and the cubic record model."""
    out = {}
    d3, bb, r3 = analysis.decrement3, analysis.backbone, analysis.record3
    if d3 is not None:
        w0 = analysis.cubic_decrement_model()[0]
        out.update({
            'decrement3_a': d3.a, 'decrement3_a_sigma': _sd(d3.cov[0, 0]),
            'decrement3_b_per_rad': d3.b, 'decrement3_b_sigma_per_rad': _sd(d3.cov[1, 1]),
            'decrement3_c_per_rad2': d3.c, 'decrement3_c_sigma_per_rad2': _sd(d3.cov[2, 2]),
            'decrement3_q3_s_per_rad2': d3.c / (CUBIC_C * w0),
            'decrement3_delta_bic': d3.delta_bic, 'decrement3_resolved': d3.resolved,
        })
    if bb is not None:
        out.update({
            'backbone_omega_d_rad_per_s': bb.omega_d, 'backbone_omega_d_sigma_rad_per_s': _sd(bb.cov[0, 0]),
            'backbone_k3_per_rad2': bb.k3, 'backbone_k3_sigma_per_rad2': _sd(bb.cov[1, 1]),
            'backbone_resolved': bb.resolved, 'backbone_half_periods': bb.half_periods,
        })
    if 'decrement3' in analysis.peak_errors:
        out['decrement3_peak_error_max'] = float(np.nanmax(np.abs(analysis.peak_errors['decrement3'])))
    if r3 is None:
        return out

    def kept(name):
        return r3.value(name) if name in r3.terms else math.nan

    def kept_sigma(name):
        return r3.sigma(name) if name in r3.terms else math.nan

    amps = np.linspace(float(analysis.amplitudes.min()), float(analysis.amplitudes.max()), 50)
    out.update({
        'record3_converged': r3.converged, 'record3_terms': ','.join(r3.terms) or 'none',
        'record3_message': r3.message,
        'record3_omega0_rad_per_s': r3.value('omega0'), 'record3_omega0_sigma_rad_per_s': r3.sigma('omega0'),
        'record3_natural_period_undamped_s': 2 * math.pi / r3.value('omega0'),
        'record3_period_model_s': r3.period_model,
        'record3_period_model_vs_zero_crossing': r3.period_model / analysis.period_zc - 1,
        'record3_zeta': r3.value('zeta'), 'record3_zeta_sigma': r3.sigma('zeta'),
        'record3_q_per_rad': r3.value('q'), 'record3_q_sigma_per_rad': r3.sigma('q'),
        'record3_q3_s_per_rad2': kept('q3'), 'record3_q3_sigma_s_per_rad2': kept_sigma('q3'),
        'record3_k3_per_rad2': kept('k3'), 'record3_k3_sigma_per_rad2': kept_sigma('k3'),
        'record3_zeta_eq_min': float(np.min(r3.zeta_eq(amps)[0])),
        'record3_rms_deg': math.degrees(r3.rms), 'record3_residual_correlation': r3.correlation,
        'record3_delta_bic': r3.delta_bic,
        'record3_peak_error_max': float(np.nanmax(np.abs(analysis.peak_errors['record3']))),
    })
    if c44 is not None and r3.converged:
        inertia = c44 / r3.value('omega0') ** 2
        out.update({
            'I44_plus_A44_record3_kg_m2': inertia,
            'B44_cubic_N_m_s3': kept('q3') * inertia, 'B44_cubic_sigma_N_m_s3': kept_sigma('q3') * inertia,
            'C44_cubic_N_m_per_rad3': kept('k3') * c44, 'C44_cubic_sigma_N_m_per_rad3': kept_sigma('k3') * c44,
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
