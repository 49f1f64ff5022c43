"""Measured response spectra of a window of IMU roll and yaw: bins, a uniform record at the data's own rate,
detrending, Welch, its statistics.

* :class:`SampleBins` averages IMU samples at any (irregular) rate into bins of at most ``1 / rate_hz`` s (O(1)
  per sample; memory the window's bins whatever the IMU rate), keeping each bin's mean sample time, with yaw
  unwrapped on the fly;
* :func:`uniform_record` turns those bins into a uniform record at the data's own rate (the median interval
  between occupied bins: 1 Hz for a 1 Hz IMU, ``rate_hz`` for anything faster) by linear interpolation at a grid
  aligned with the first sample; a gap is time without a sample longer than ``GAP_INTERVALS`` sample intervals
  (not an empty bin), and the missing time is reported per channel. Its :meth:`UniformRecord.power_gain` is the
  expected power transfer of the acquisition, divided out of the spectra: the bin average of ``n`` samples
  (the discrete boxcar |sin(n pi f / R) / (n sin(pi f / R))|^2, R = n x the bin rate; 1 for one sample per bin)
  times the linear interpolation at the grid's fractional offsets u (E|1 - u + u e^{i w dt}|^2 =
  1 - 2 E[u (1 - u)] (1 - cos w dt));
* :func:`welch_spectra` detrends the window linearly (heel and mean heading, and a slow turn) and forms Welch's
  averaged periodogram (Hann, 50 % overlap) of roll and yaw in rad^2 s/rad over omega rad/s;
* :func:`welch_statistics` gives the equivalent degrees of freedom of that average (Welch 1967; Percival &
  Walden 1993, eq. 292b: nu = 2 K / (1 + 2 sum_m (1 - m/K) rho_m^2), rho_m the window's overlap correlation,
  0.167 for Hann at 50 %: nu = 1.89 K - ... for K segments) and the correlation of the periodogram at
  neighbouring frequency bins (for a locally white spectrum |sum w_t^2 e^{-2 pi i j t / n}|^2 / (sum w_t^2)^2:
  0.444 at one bin and 0.028 at two for Hann): the fit treats neither the segments nor the bins as independent;
* :func:`smoothing_kernel`: the spectral window of one Hann segment on a fine frequency grid, so that the
  model is compared with what Welch's estimate expects (the 'debiased Whittle' idea of Sykulski et al. 2019)
  instead of the raw spectrum at the bin centre.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

KERNEL_HALF_BINS = 2      # the main lobe of the Hann window: 99.95 % of its energy
KERNEL_OVERSAMPLE = 4     # fine-grid points per frequency bin


GAP_INTERVALS = 3.0       # a stretch without a sample longer than this many sample intervals is a gap
MIN_RATE_HZ = 0.5         # below it no roll period of 5 s is resolved (Nyquist 1.57 rad/s): too slow


class SampleBins:
    """Running bin means of (roll, yaw) and of the sample times in bins of ``1 / rate_hz`` s.

    Oldest bins dropped beyond ``keep_s`` (not thread-safe: the estimator holds a lock around it). ``rate_hz`` is the
    highest rate kept: a faster IMU is averaged (the anti-alias filter), a slower one has one sample per
    occupied bin and :func:`uniform_record` works at its own rate.

    Parameters
    ----------
    rate_hz : float
        Bin rate, Hz (bins of ``1 / rate_hz`` s).
    keep_s : float
        How long bins are kept, s.
    """

    def __init__(self, rate_hz: float, keep_s: float) -> None:
        self.rate, self.keep = float(rate_hz), float(keep_s)
        self.clear()

    def clear(self) -> None:
        """Forget every bin and sample."""
        self.index, self.time, self.roll, self.yaw, self.count = [], [], [], [], []
        self.cur = None                         # [bin, roll_sum, roll_n, yaw_sum, yaw_n, n, t_sum]
        self.last_yaw = math.nan
        self.samples = 0

    def add(self, t: float, roll: float, yaw: float) -> bool:
        """Accumulate one sample; False if it was refused (older than the current bin, or not finite t).

        Parameters
        ----------
        t : float
            Sample time, s.
        roll : float
            Roll, rad; NaN: missing.
        yaw : float
            ENU heading, rad, any wrap (unwrapped here); NaN: missing.

        Returns
        -------
        bool
            True when accumulated.
        """
        if not math.isfinite(t):
            return False
        k = math.floor(t * self.rate)
        cur = self.cur
        if cur is not None and k < cur[0]:
            if cur[0] - k > self.keep * self.rate:      # a jump back in time (a new recording): start again
                self.clear()
                cur = None
            else:
                return False
        if cur is None or k > cur[0]:
            self._flush()
            cur = self.cur = [k, 0.0, 0, 0.0, 0, 0, 0.0]
        if math.isfinite(roll):
            cur[1] += roll
            cur[2] += 1
        if math.isfinite(yaw):
            if math.isfinite(self.last_yaw):            # unwrap against the previous sample
                yaw = self.last_yaw + (yaw - self.last_yaw + math.pi) % (2.0 * math.pi) - math.pi
            self.last_yaw = yaw
            cur[3] += yaw
            cur[4] += 1
        cur[5] += 1
        cur[6] += t
        self.samples += 1
        return True

    @staticmethod
    def _means(cur):
        return (cur[0], cur[6] / cur[5], cur[1] / cur[2] if cur[2] else math.nan,
                cur[3] / cur[4] if cur[4] else math.nan, cur[5])

    def _flush(self):
        cur = self.cur
        if cur is None:
            return
        k, tm, r, y, n = self._means(cur)
        self.index.append(k)
        self.time.append(tm)
        self.roll.append(r)
        self.yaw.append(y)
        self.count.append(n)
        self.cur = None
        drop = 0
        first = cur[0] - self.keep * self.rate
        while drop < len(self.index) and self.index[drop] < first:
            drop += 1
        if drop > 64 or (drop and drop * 8 > len(self.index)):     # amortized O(1)
            del self.index[:drop], self.time[:drop], self.roll[:drop], self.yaw[:drop], self.count[:drop]

    def _lists(self):
        idx, tm, roll, yaw, count = (list(self.index), list(self.time), list(self.roll), list(self.yaw),
                                     list(self.count))
        if self.cur is not None:
            k, t, r, y, n = self._means(self.cur)
            idx.append(k)
            tm.append(t)
            roll.append(r)
            yaw.append(y)
            count.append(n)
        return idx, tm, roll, yaw, count

    def snapshot(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(t, roll, yaw, samples) arrays of the bins (bin centres, s; NaN where empty; IMU samples per bin)."""
        idx, _, roll, yaw, count = self._lists()
        if not idx:
            return np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0, dtype=int)
        idx = np.asarray(idx, dtype=np.int64)
        full = np.arange(idx[0], idx[-1] + 1)
        r = np.full(full.size, np.nan)
        y = np.full(full.size, np.nan)
        n = np.zeros(full.size, dtype=int)
        r[idx - idx[0]] = roll
        y[idx - idx[0]] = yaw
        n[idx - idx[0]] = count
        return (full + 0.5) / self.rate, r, y, n

    def occupied(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(t, roll, yaw, samples) arrays of the occupied bins only.

        t their mean sample time (s), roll and yaw their sample means (rad; NaN where a bin had no finite value
        of that channel), samples the IMU samples per bin.
        """
        _, tm, roll, yaw, count = self._lists()
        return (np.asarray(tm, dtype=float), np.asarray(roll, dtype=float), np.asarray(yaw, dtype=float),
                np.asarray(count, dtype=int))


@dataclass(frozen=True)
class UniformRecord:
    """A window resampled onto a uniform grid at the data's own rate (:func:`uniform_record`).

    Attributes
    ----------
    t : numpy.ndarray
        Grid times, s.
    roll, yaw : numpy.ndarray
        Roll and yaw on the grid, rad (NaN only when the channel has no sample at all).
    rate : float
        The grid's rate, Hz.
    interval : float
        The median interval between occupied bins (the data's sample interval), s.
    per_bin : float
        IMU samples per occupied bin (median).
    roll_missing, yaw_missing : float
        Time of the window without a roll (yaw) sample, gaps only, s.
    u_spread : tuple
        (roll, yaw): mean u (1 - u) of the interpolation offsets outside gaps, dimensionless.
    """

    t: np.ndarray                 # grid times, s
    roll: np.ndarray              # rad (NaN only when the channel has no sample at all)
    yaw: np.ndarray               # rad
    rate: float                   # Hz, the grid's rate
    interval: float               # s, the median interval between occupied bins (the data's sample interval)
    per_bin: float                # IMU samples per occupied bin (median)
    roll_missing: float           # s of the window without a roll sample (gaps only)
    yaw_missing: float            # s, the same for yaw
    u_spread: tuple               # (roll, yaw): mean u (1 - u) of the interpolation offsets outside gaps

    @property
    def span(self) -> float:
        """The record's length, s."""
        return self.t.size / self.rate if self.rate > 0 else 0.0

    def power_gain(self, f_hz: ArrayLike, channel: int = 0) -> np.ndarray:
        """Expected power transfer of the acquisition at ``f_hz`` (module docstring).

        Bin average x interpolation; ``channel`` 0 roll, 1 yaw.

        Parameters
        ----------
        f_hz : array_like
            Frequencies, Hz.
        channel : int
            0 roll, 1 yaw.

        Returns
        -------
        numpy.ndarray
            The power gain at ``f_hz``, dimensionless, at least 1e-6.
        """
        f = np.asarray(f_hz, dtype=float)
        n = max(1, int(round(self.per_bin)))
        gain = np.ones_like(f)
        if n > 1:
            x = math.pi * f / (n * self.rate)                  # the IMU's own rate is n x the bin rate
            with np.errstate(invalid='ignore', divide='ignore'):
                d = np.where(x > 1e-12, np.sin(n * x) / (n * np.sin(x)), 1.0)
            gain = gain * d * d
        u = self.u_spread[channel]
        gain = gain * (1.0 - 2.0 * u * (1.0 - np.cos(2.0 * math.pi * f / self.rate)))
        return np.maximum(gain, 1e-6)


def _resample(t, x, grid, interval):
    """(values on ``grid`` (linear in time, ends held), missing s in gaps, mean u(1-u) outside gaps)."""
    ok = np.isfinite(x)
    if np.count_nonzero(ok) < 2:
        return np.full(grid.size, np.nan), grid.size * interval, 0.0
    tt, xx = t[ok], x[ok]
    out = np.interp(grid, tt, xx)
    steps = np.diff(tt)
    long = steps > GAP_INTERVALS * interval
    missing = float(np.sum(steps[long] - interval))
    for end in (tt[0] - grid[0], grid[-1] - tt[-1]):          # no sample at the window's start or end
        missing += end if end > GAP_INTERVALS * interval else 0.0
    j = np.clip(np.searchsorted(tt, grid, side='right') - 1, 0, tt.size - 2)
    width = tt[j + 1] - tt[j]
    u = np.clip((grid - tt[j]) / np.where(width > 0, width, 1.0), 0.0, 1.0)
    inside = (width <= GAP_INTERVALS * interval) & (grid >= tt[0]) & (grid <= tt[-1])
    spread = float(np.mean(u[inside] * (1.0 - u[inside]))) if inside.any() else 0.0
    return out, missing, spread


def uniform_record(t: ArrayLike, roll: ArrayLike, yaw: ArrayLike, count: ArrayLike | None,
                   max_rate_hz: float) -> UniformRecord | None:
    """The :class:`UniformRecord` of occupied bins at rate min(``max_rate_hz``, 1 / median interval).

    Mean sample times ``t`` s, increasing; ``roll``, ``yaw`` rad, NaN = missing; ``count`` samples per bin; None
    when there are fewer than 3 bins.

    Parameters
    ----------
    t : array_like
        Mean sample times of the bins, s, increasing.
    roll, yaw : array_like
        Bin means, rad; NaN: missing.
    count : array_like or None
        IMU samples per bin; None: one each.
    max_rate_hz : float
        Highest grid rate, Hz.

    Returns
    -------
    UniformRecord or None
        The record, None for fewer than 3 bins.
    """
    t = np.asarray(t, dtype=float)
    if t.size < 3:
        return None
    interval = max(float(np.median(np.diff(t))), 1.0 / max_rate_hz)
    rate = 1.0 / interval
    n = int(math.floor((t[-1] - t[0]) * rate + 1e-6)) + 1
    grid = t[0] + np.arange(n) * interval
    r, r_miss, r_u = _resample(t, np.asarray(roll, dtype=float), grid, interval)
    y, y_miss, y_u = _resample(t, np.asarray(yaw, dtype=float), grid, interval)
    per_bin = float(np.median(count)) if count is not None and len(count) else 1.0
    return UniformRecord(grid, r, y, rate, interval, per_bin, r_miss, y_miss, (r_u, y_u))


def fill_gaps(x: ArrayLike) -> tuple[np.ndarray, float]:
    """``x`` with NaN runs filled linearly (ends held); the fraction that was missing.

    Parameters
    ----------
    x : array_like
        A uniformly sampled series, any unit; NaN: missing.

    Returns
    -------
    filled : numpy.ndarray
        The series with gaps filled, unit of ``x``.
    missing : float
        The fraction that was missing, dimensionless.
    """
    x = np.asarray(x, dtype=float)
    bad = ~np.isfinite(x)
    if not bad.any():
        return x, 0.0
    if bad.all():
        return x, 1.0
    i = np.arange(x.size)
    out = x.copy()
    out[bad] = np.interp(i[bad], i[~bad], x[~bad])
    return out, float(bad.mean())


def segment_length(span_s: float, segment_s: float, rate_hz: float, min_segments: int = 3) -> int:
    """Samples per Welch segment: ``segment_s`` or less, an even number.

    Short enough that the window holds at least ``min_segments`` half-overlapping segments.

    Parameters
    ----------
    span_s : float
        Window length, s.
    segment_s : float
        Segment length asked for, s.
    rate_hz : float
        Sample rate, Hz.
    min_segments : int
        Fewest half-overlapping segments in the window.

    Returns
    -------
    int
        Samples per segment (even, at least 16).
    """
    seg = min(float(segment_s), 2.0 * float(span_s) / (min_segments + 1))
    return max(16, 2 * int(seg * rate_hz / 2.0))


def welch_spectra(x: ArrayLike, rate_hz: float, nperseg: int, boxcar: bool = True,
                  gain: Callable[[np.ndarray], np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(omega rad/s, S rad^2 s/rad) of Welch's estimate of the linearly detrended ``x`` (Hann, 50 % overlap).

    Divided by ``gain(f_hz)`` (the acquisition's power transfer, :meth:`UniformRecord.power_gain`) when given,
    else by a continuous boxcar bin average's sinc^2 when ``boxcar``.

    Parameters
    ----------
    x : array_like
        The uniform record, rad.
    rate_hz : float
        Its sample rate, Hz.
    nperseg : int
        Samples per segment.
    boxcar : bool
        Divide out a continuous boxcar's sinc^2 (when no ``gain``).
    gain : callable or None
        ``gain(f_hz)``, the acquisition's power transfer, dimensionless.

    Returns
    -------
    omega : numpy.ndarray
        Frequencies, rad/s.
    s : numpy.ndarray
        One-sided spectral density, rad^2 s/rad.
    """
    from scipy.signal import welch  # here, not at import: scipy.signal costs the node's start-up ~0.1 s
    f, p = welch(x, fs=rate_hz, window='hann', nperseg=nperseg, noverlap=nperseg // 2, detrend='linear',
                 scaling='density')
    s = p / (2.0 * math.pi)
    if gain is not None:
        s = s / gain(f)
    elif boxcar:
        s = s / np.maximum(np.sinc(f / rate_hz) ** 2, 1e-6)
    return 2.0 * math.pi * f, s


def welch_cross(x: ArrayLike, y: ArrayLike, rate_hz: float, nperseg: int, boxcar: bool = True,
                gain: Callable[[np.ndarray], np.ndarray] | None = None) -> np.ndarray:
    """Welch's cross-spectrum E[X conj(Y)] (rad^2 s/rad, complex) of the detrended ``x``, ``y``.

    The convention in which a response Re(Z e^{iwt}) has X proportional to Z; as :func:`welch_spectra`
    (``gain(f_hz)``: the geometric mean of the two channels' power transfers).

    Parameters
    ----------
    x, y : array_like
        The uniform records, rad.
    rate_hz : float
        Their sample rate, Hz.
    nperseg : int
        Samples per segment.
    boxcar : bool
        Divide out a continuous boxcar's sinc^2 (when no ``gain``).
    gain : callable or None
        ``gain(f_hz)``, the geometric mean of the two channels' power transfers.

    Returns
    -------
    numpy.ndarray
        The complex cross-spectral density on the frequencies of :func:`welch_spectra`, rad^2 s/rad.
    """
    from scipy.signal import csd  # here, not at import (as in welch_spectra)
    f, p = csd(x, y, fs=rate_hz, window='hann', nperseg=nperseg, noverlap=nperseg // 2, detrend='linear',
               scaling='density')
    s = np.conj(p) / (2.0 * math.pi)
    if gain is not None:
        s = s / gain(f)
    elif boxcar:
        s = s / np.maximum(np.sinc(f / rate_hz) ** 2, 1e-6)
    return s


def welch_statistics(n_samples: int, nperseg: int) -> tuple[int, float, np.ndarray]:
    """(segments K, equivalent degrees of freedom nu, bin correlations r_1, r_2, ...) of a Hann Welch estimate.

    At 50 % overlap; see the module docstring.

    Parameters
    ----------
    n_samples : int
        Samples in the record.
    nperseg : int
        Samples per segment.

    Returns
    -------
    k : int
        Segments.
    nu : float
        Equivalent degrees of freedom.
    r : numpy.ndarray
        Periodogram correlation at 1 .. KERNEL_HALF_BINS bins apart, dimensionless.
    """
    step = nperseg - nperseg // 2
    k = 1 + (n_samples - nperseg) // step
    from scipy.signal.windows import hann  # here, not at import (as in welch_spectra)
    w = hann(nperseg, sym=False)
    norm = float(np.sum(w * w))
    total = 0.0
    for m in range(1, k):
        shift = m * step
        if shift >= nperseg:
            break
        rho = float(np.sum(w[:nperseg - shift] * w[shift:])) / norm
        total += (1.0 - m / k) * rho * rho
    nu = 2.0 * k / (1.0 + 2.0 * total)
    w2 = w * w
    lags = np.arange(1, KERNEL_HALF_BINS + 1)
    phase = np.exp(-2j * math.pi * np.outer(lags, np.arange(nperseg)) / nperseg)
    r = np.abs(phase @ w2) ** 2 / float(np.sum(w2)) ** 2
    return int(k), float(nu), r


def smoothing_kernel(nperseg: int) -> tuple[np.ndarray, np.ndarray]:
    """Offsets (in frequency bins) and weights (summing to 1) of one Hann segment's spectral window.

    Over +-KERNEL_HALF_BINS bins, KERNEL_OVERSAMPLE points per bin: E[S_welch(w_k)] = sum_j K_j S(w_k + o_j dw).

    Parameters
    ----------
    nperseg : int
        Samples per segment.

    Returns
    -------
    offsets : numpy.ndarray
        Offsets, frequency bins.
    weights : numpy.ndarray
        Weights, summing to 1.
    """
    from scipy.signal.windows import hann  # here, not at import (as in welch_spectra)
    w = hann(nperseg, sym=False)
    n_fft = nperseg * KERNEL_OVERSAMPLE
    spec = np.abs(np.fft.fft(w, n_fft)) ** 2
    half = KERNEL_HALF_BINS * KERNEL_OVERSAMPLE
    vals = np.concatenate([spec[-half:], spec[:half + 1]])
    offsets = np.arange(-half, half + 1) / KERNEL_OVERSAMPLE
    return offsets, vals / vals.sum()
