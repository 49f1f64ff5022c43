"""The ship's measured response spectrum from its own IMU (issue 23 item 2; docs/kalman.md, "The data-driven model").

:func:`measured_response` turns IMU samples (times s, ENU roll and heading rad, NaN = missing; any rate >= 1 Hz,
irregular timing, gaps) over a window into a :class:`~rollyaw_ros.core.seastate.MeasuredResponse`: the one-sided
spectral densities of roll and yaw and their cross spectrum -- a sea known only by its effect on this ship, on
which the spectral filter places its components when no vessel model or sea state can be trusted.

Method (usable from 60 s of data, where Welch's method with a few segments would resolve nothing at a 15 s roll
period):

1. resampling on a uniform grid of ``dt_r`` = max(0.5 s, the median sample interval): means of the samples in each
   cell when there are at least two per cell (anti-aliasing and noise averaging; the cell mean's sinc^2 response
   is divided out of the spectrum), linear interpolation otherwise; the heading unwrapped first; cells without a
   sample interpolated; a window whose intervals longer than 3 median intervals add up to more than
   ``max_gap_fraction`` of it is refused;
2. roll minus its mean (the heel), heading minus its least-squares line (the mean course and a steady turn);
3. the autoregressive spectrum of each by Burg's method (maximum entropy, Burg 1967; order ``n // 6`` clipped to
   [4, 24], n the resampled length): S(w) = E dt_r / (pi |1 + sum_k a_k e^{-i w k dt_r}|^2), one-sided, rad^2 s/rad,
   whose integral over [0, pi/dt_r] is the variance. Its resolution is set by the poles, not by the window length
   (a 60 s record of a 15 s roll gives a peak a few hundredths of a rad/s wide, the Fourier limit 2 pi / 60 s =
   0.10 rad/s);
4. the IMU noise removed: the AR density's median over the top 30 % of the band below the Nyquist frequency (no
   ship rolls or yaws at 2-6 s periods) is subtracted, clipped at 0;
5. the cross spectrum from the yaw/roll transfer H(w) = <Y conj(R)> / <|R|^2> of the Hann-tapered Fourier
   transforms smoothed over a Daniell window of +-1.5 times the taper's resolution (4 pi / T), times the AR roll
   density, its magnitude clipped to coherence 1 (|cross|^2 <= roll yaw).

Cost: linear in the samples; 10 min at 10 Hz well under 0.1 s (tested).
"""
from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ..core.autoregression import burg
from ..core.errors import InputError
from ..core.seastate import MeasuredResponse

MIN_DT_S = 0.5             # s: the resampling interval (at least the median sample interval)
MAX_INTERVAL_S = 1.0 + 1e-6  # s: the IMU must report at >= 1 Hz (median interval)
OMEGA_LO = 0.05            # rad/s: the spectral grid
OMEGA_HI = 3.0             # rad/s
POINTS = 600
MIN_ROLL_STD = 1e-4        # rad: below this the roll has no variance to place components on
NOISE_BAND = 0.7           # the noise floor is read above this fraction of the Nyquist frequency


def ar_density(a: np.ndarray, e: float, dt: float, omega: ArrayLike) -> np.ndarray:
    """One-sided AR spectral density (units of x^2 s/rad) at ``omega`` rad/s for sampling interval ``dt`` s.

    Parameters
    ----------
    a : numpy.ndarray
        AR coefficients, a[0] = 1 (:func:`burg`).
    e : float
        Innovation variance, units of x^2.
    dt : float
        Sampling interval, s.
    omega : array_like
        Frequencies, rad/s.

    Returns
    -------
    numpy.ndarray
        The density at ``omega``, units of x^2 s/rad.
    """
    z = np.exp(-1j * np.outer(omega, np.arange(a.size)) * dt) @ a
    return e * dt / (math.pi * np.abs(z) ** 2)


def _uniform(t, x, dt, n):
    """Resample (t, x) (t from 0, increasing) onto n cells of dt: cell means with >= 2 samples per cell on average,
    else linear interpolation at the cell centres; empty cells interpolated. Returns (values, averaged).
    """
    centres = (np.arange(n) + 0.5) * dt
    if x.size >= 2 * n:
        idx = np.minimum((t / dt).astype(int), n - 1)
        cnt = np.bincount(idx, minlength=n)
        tot = np.bincount(idx, weights=x, minlength=n)
        full = cnt > 0
        vals = np.interp(centres, centres[full], tot[full] / cnt[full])
        return vals, True
    return np.interp(centres, t, x), False


def _prepare(t, x, t0, dt, n, heading):
    ok = np.isfinite(x)
    tt, xx = t[ok] - t0, x[ok]
    if heading:
        xx = np.unwrap(xx)
    return _uniform(tt, xx, dt, n)


def _spectrum(x, dt, omega, averaged):
    """Burg AR density of x on omega, the noise floor removed, the cell mean's response divided out."""
    order = int(min(24, max(4, x.size // 6)))
    a, e = burg(x, order)
    nyq = math.pi / dt
    dens = ar_density(a, e, dt, omega)
    top = np.linspace(NOISE_BAND * nyq, nyq, 64)
    dens = np.maximum(dens - float(np.median(ar_density(a, e, dt, top))), 0.0)
    if averaged:
        u = 0.5 * omega * dt
        gain = np.sinc(u / math.pi) ** 2
        dens = dens / np.maximum(gain, 0.5)
    return dens


def _transfer(roll, yaw, dt, omega):
    """Complex yaw/roll transfer from smoothed Hann-tapered cross and auto periodograms, on omega."""
    n = roll.size
    w = np.hanning(n)
    nfft = 4 * (1 << int(math.ceil(math.log2(n))))
    r = np.fft.rfft(roll * w, nfft)
    y = np.fft.rfft(yaw * w, nfft)
    freq = 2.0 * math.pi * np.fft.rfftfreq(nfft, dt)
    half = max(1, int(round(1.5 * (4.0 * math.pi / (n * dt)) / freq[1])))
    kernel = np.ones(2 * half + 1)
    yr = np.convolve(y * np.conj(r), kernel, mode='same')
    rr = np.convolve(np.abs(r) ** 2, kernel, mode='same')
    h = np.where(rr > 0, yr / np.where(rr > 0, rr, 1.0), 0.0)
    return np.interp(omega, freq, h.real) + 1j * np.interp(omega, freq, h.imag)


def measured_response(t: ArrayLike, roll: ArrayLike, yaw: ArrayLike, t_end: float, window_s: float,
                      min_window_s: float = 60.0,
                      max_gap_fraction: float = 0.2) -> tuple[MeasuredResponse | None, str]:
    """The response spectra of the IMU samples in [t_end - window_s, t_end] (module docstring).

    ``t`` s, ``roll`` and ``yaw`` (ENU roll and heading) rad, NaN = missing; None with a one-line reason when the
    window cannot give one (too short, too many gaps, an IMU slower than 1 Hz, no roll variance); reason '' on
    success.

    Parameters
    ----------
    t : array_like
        Sample times, s, shape (N,), any order and rate.
    roll, yaw : array_like
        ENU roll and heading, rad, shape (N,); NaN = missing.
    t_end : float
        End of the window, s.
    window_s : float
        Length of the window, s.
    min_window_s : float
        Shortest span of roll that gives spectra, s.
    max_gap_fraction : float
        Largest fraction of the span in intervals longer than 3 median intervals, dimensionless.

    Returns
    -------
    response : MeasuredResponse or None
        The spectra (omega rad/s, densities rad^2 s/rad), None when the window cannot give them.
    reason : str
        Why not (one line), '' on success.

    Raises
    ------
    InputError
        When t, roll and yaw differ in length, t_end is not finite, or window_s or min_window_s is not a finite
        number >= 0.
    """
    t = np.asarray(t, dtype=float).ravel()
    roll = np.asarray(roll, dtype=float).ravel()
    yaw = np.asarray(yaw, dtype=float).ravel()
    if not (t.size == roll.size == yaw.size):
        raise InputError(f'measured_response: t, roll and yaw must have one value per sample, got {t.size}, '
                         f'{roll.size}, {yaw.size}')
    for name, v, low in (('t_end', t_end, -math.inf), ('window_s', window_s, 0.0),
                         ('min_window_s', min_window_s, 0.0)):   # t_end a time on the caller's clock: any sign
        if not (isinstance(v, (int, float, np.floating, np.integer)) and math.isfinite(v) and v >= low):
            raise InputError(f'measured_response: {name} must be a finite number' + (' >= 0 s' if low == 0 else
                             ' (s)') + f', got {v!r}')
    t_end, window_s = float(t_end), float(window_s)
    keep = np.isfinite(t) & (t >= t_end - window_s) & (t <= t_end)
    order = np.argsort(t[keep], kind='stable')
    t, roll, yaw = t[keep][order], roll[keep][order], yaw[keep][order]
    uniq = np.concatenate([[True], np.diff(t) > 0]) if t.size else np.zeros(0, bool)
    t, roll, yaw = t[uniq], roll[uniq], yaw[uniq]
    good = np.isfinite(roll) & (np.abs(roll) < math.pi)
    tr = t[good]
    if tr.size < 8:
        return None, f'too short: {tr.size} roll samples in the {window_s:g} s window'
    steps = np.diff(tr)
    med = float(np.median(steps))
    span = float(tr[-1] - tr[0]) + med
    if span < min_window_s - 1e-9:
        return None, f'too short: {span:.3g} s of roll in the window, needs {min_window_s:g} s'
    if med > MAX_INTERVAL_S:
        return None, f'the IMU reports every {med:.3g} s (median), needs at least 1 Hz'
    gaps = float(steps[steps > 3.0 * med].sum())
    if gaps > max_gap_fraction * span:
        return None, f'too many gaps: {gaps:.3g} s of {span:.3g} s without roll (limit {max_gap_fraction:.0%})'
    dt = max(MIN_DT_S, med)
    n = int(span / dt + 1e-9)
    t0 = tr[0] - 0.5 * med
    r, averaged = _prepare(t, np.where(good, roll, np.nan), t0, dt, n, heading=False)
    r = r - r.mean()
    if float(np.std(r)) < MIN_ROLL_STD:
        return None, f'no roll variance: {math.degrees(float(np.std(r))):.2g} deg RMS'
    nyq = math.pi / dt
    omega = np.linspace(OMEGA_LO, min(OMEGA_HI, 0.95 * nyq), POINTS)
    s_roll = _spectrum(r, dt, omega, averaged)
    gy = np.isfinite(yaw)
    s_yaw, cross = np.zeros_like(omega), None
    if gy.sum() >= 0.5 * good.sum() and np.ptp(t[gy]) >= 0.5 * span:
        y, _ = _prepare(t, yaw, t0, dt, n, heading=True)
        k = np.arange(n) - 0.5 * (n - 1)
        y = y - y.mean() - k * (k @ y) / (k @ k)
        s_yaw = _spectrum(y, dt, omega, averaged)
        cross = _transfer(r, y, dt, omega) * s_roll
        lim = np.sqrt(s_roll * s_yaw)
        mag = np.abs(cross)
        cross = np.where(mag > lim, cross * lim / np.where(mag > 0, mag, 1.0), cross)
    if float(np.trapezoid(s_roll, omega)) <= 0:
        return None, 'no roll variance above the IMU noise'
    mr = MeasuredResponse(omega=omega, roll=s_roll, yaw=s_yaw, cross=cross, t_s=t_end, window_s=window_s,
                          samples=int(good.sum()))
    return mr, ''
