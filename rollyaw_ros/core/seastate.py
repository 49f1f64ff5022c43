"""Sea states, SI: a regular wave, a JONSWAP / Pierson-Moskowitz sea, or a tabulated spectrum.

These are the inputs of :func:`rollyaw_ros.core.damping.equivalent_vessel` and
:func:`rollyaw_ros.core.statistics.response_statistics`. Spectra are one-sided, m^2 s/rad, over omega rad/s.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .errors import InputError
from .wave_spectra import MAX_SIGNIFICANT_HEIGHT_M, check_sea, jonswap, jonswap_normalization  # noqa: F401 - re-exported


@dataclass(frozen=True)
class RegularWave:
    """One regular wave: frequency ``omega`` (rad/s, > 0) and amplitude ``amplitude`` (m, half the height).

    Attributes
    ----------
    omega : float
        Wave frequency, rad/s (> 0).
    amplitude : float
        Wave amplitude D, half the wave height, m (>= 0).

    Raises
    ------
    InputError
        On construction, for a frequency that is not finite and > 0 or an amplitude that is not finite and >= 0.
    """

    omega: float
    amplitude: float

    def __post_init__(self):
        w, d = float(self.omega), float(self.amplitude)
        if not (math.isfinite(w) and w > 0):
            raise InputError(f'wave frequency must be a finite number > 0 rad/s, got {self.omega!r}')
        if not (math.isfinite(d) and d >= 0):
            raise InputError(f'wave amplitude must be a finite number >= 0 m, got {self.amplitude!r}')
        object.__setattr__(self, 'omega', w)
        object.__setattr__(self, 'amplitude', d)

    def describe(self) -> str:
        """One line for reports: the frequency (rad/s) and amplitude (m)."""
        return f'regular wave {self.omega:g} rad/s, amplitude {self.amplitude:g} m'


@dataclass(frozen=True)
class SpectralSea:
    """A JONSWAP sea: significant wave height, peak period, peak enhancement and normalization.

    Attributes
    ----------
    hs : float
        Significant wave height Hs, m (>= 0).
    tp : float
        Peak period Tp, s (> 0).
    gamma : float
        Peak enhancement (1 = Pierson-Moskowitz / Bretschneider; 3.3 the mean JONSWAP value).
    normalization : str
        'exact' (m0 = Hs^2/16) or 'dnv' (A_gamma = 1 - 0.287 ln gamma), see
        :mod:`rollyaw_ros.core.wave_spectra`.

    Raises
    ------
    InputError
        On construction, for a bad value (:func:`~rollyaw_ros.core.wave_spectra.check_sea`) or normalization.
    """

    hs: float
    tp: float
    gamma: float = 3.3
    normalization: str = 'exact'

    def __post_init__(self):
        hs, tp, gamma = check_sea(self.hs, self.tp, self.gamma)
        jonswap_normalization(gamma, self.normalization)          # validates the normalization name
        object.__setattr__(self, 'hs', hs)
        object.__setattr__(self, 'tp', tp)
        object.__setattr__(self, 'gamma', gamma)

    @property
    def omega_peak(self) -> float:
        """Peak frequency 2 pi / Tp, rad/s."""
        return 2.0 * math.pi / self.tp

    @property
    def m0(self) -> float:
        """Zeroth moment of the whole spectrum (0 to infinity), m^2: Hs^2/16 with the exact normalization."""
        ratio = jonswap_normalization(self.gamma, self.normalization) / jonswap_normalization(self.gamma)
        return ratio * self.hs ** 2 / 16.0

    def spectrum(self, omega: ArrayLike) -> np.ndarray:
        """The sea's one-sided spectrum S(omega).

        Parameters
        ----------
        omega : array_like
            Wave frequency, rad/s.

        Returns
        -------
        numpy.ndarray
            S, m^2 s/rad.
        """
        return jonswap(omega, self.hs, self.tp, self.gamma, self.normalization)

    def describe(self) -> str:
        """One line for reports: the kind of spectrum, Hs (m) and Tp (s)."""
        kind = 'Pierson-Moskowitz' if self.gamma == 1.0 else f'JONSWAP gamma {self.gamma:g}'
        return f'{kind}, Hs {self.hs:g} m, Tp {self.tp:g} s'


@dataclass(frozen=True, eq=False)
class TabulatedSpectrum:
    """A user-given one-sided spectrum, linear between the points and zero outside them (nothing extrapolated).

    Attributes
    ----------
    omega : numpy.ndarray
        Frequencies, rad/s, strictly increasing, > 0 (at least 2).
    density : numpy.ndarray
        S at them, m^2 s/rad, >= 0.
    name : str
        Its name in messages.

    Raises
    ------
    InputError
        On construction, for sizes that differ, fewer than 2 points, a non-finite value, a frequency <= 0 or not
        increasing, or a negative density.
    """

    omega: np.ndarray
    density: np.ndarray
    name: str = 'tabulated spectrum'
    _m0: float = field(default=0.0, init=False, repr=False)

    def __post_init__(self):
        w = np.asarray(self.omega, dtype=float).ravel()
        s = np.asarray(self.density, dtype=float).ravel()
        if w.size != s.size:
            raise InputError(f'{self.name}: omega has {w.size} values, density {s.size}')
        if w.size < 2:
            raise InputError(f'{self.name}: needs at least 2 points, got {w.size}')
        if not (np.all(np.isfinite(w)) and np.all(np.isfinite(s))):
            raise InputError(f'{self.name}: omega and density must be finite')
        if np.any(w <= 0):
            raise InputError(f'{self.name}: omega must be > 0 rad/s (got {w.min():g})')
        if np.any(np.diff(w) <= 0):
            i = int(np.argmax(np.diff(w) <= 0)) + 1
            raise InputError(f'{self.name}: omega must be strictly increasing (point {i + 1}: {w[i]:g} after '
                             f'{w[i - 1]:g} rad/s)')
        if np.any(s < 0):
            raise InputError(f'{self.name}: density must be >= 0 m^2 s/rad (got {s.min():g})')
        w.flags.writeable = False
        s.flags.writeable = False
        object.__setattr__(self, 'omega', w)
        object.__setattr__(self, 'density', s)
        # the trapezoid rule on densities scaled by their maximum: no overflow for any finite input but a sum
        # beyond the float range, which is inf (callers refuse Hs above MAX_SIGNIFICANT_HEIGHT_M)
        peak = float(s.max())
        with np.errstate(over='ignore'):
            m0 = peak * float(np.trapezoid(s / peak, w)) if peak > 0 else 0.0
        object.__setattr__(self, '_m0', m0)

    @property
    def m0(self) -> float:
        """Zeroth moment of the tabulated spectrum (the integral of the linear interpolant), m^2."""
        return self._m0

    @property
    def hs(self) -> float:
        """Significant wave height 4 sqrt(m0), m."""
        return 4.0 * math.sqrt(self._m0)

    @property
    def omega_peak(self) -> float:
        """Frequency of the largest density, rad/s."""
        return float(self.omega[int(np.argmax(self.density))])

    @property
    def tp(self) -> float:
        """Peak period 2 pi / omega_peak, s."""
        return 2.0 * math.pi / self.omega_peak

    def spectrum(self, omega: ArrayLike) -> np.ndarray:
        """S(omega): linear interpolation, 0 outside [omega[0], omega[-1]].

        Parameters
        ----------
        omega : array_like
            Wave frequency, rad/s.

        Returns
        -------
        numpy.ndarray
            S, m^2 s/rad.
        """
        return np.interp(np.asarray(omega, dtype=float), self.omega, self.density, left=0.0, right=0.0)

    def describe(self) -> str:
        """One line for reports: name, points, frequency span (rad/s) and Hs (m)."""
        return (f'{self.name} ({self.omega.size} points, {self.omega[0]:g}-{self.omega[-1]:g} rad/s, '
                f'Hs {self.hs:.4g} m)')


SPECTRAL_SEAS = (SpectralSea, TabulatedSpectrum)


def is_spectral(sea: object) -> bool:
    """True for a spectral sea (:data:`SPECTRAL_SEAS`: SpectralSea, TabulatedSpectrum).

    Parameters
    ----------
    sea : object
        A sea state.

    Returns
    -------
    bool
        Whether it is spectral.
    """
    return isinstance(sea, SPECTRAL_SEAS)


@dataclass(frozen=True, eq=False)
class MeasuredResponse:
    """A sea known only by its effect on this ship: the spectral densities of the ship's own roll and yaw motion.

    Identified from its IMU (:func:`rollyaw_ros.identification.measured_response.measured_response`). The roll
    variance is :attr:`m0` (rad^2). Linear between the points, zero outside.

    Attributes
    ----------
    omega : numpy.ndarray
        Frequencies, rad/s (strictly increasing, > 0).
    roll, yaw : numpy.ndarray
        One-sided densities, rad^2 s/rad (>= 0, the IMU noise floor removed).
    cross : numpy.ndarray
        The complex roll-yaw cross spectral density, rad^2 s/rad, E[Y conj(R)] one-sided, so that
        ``cross / roll`` is the complex yaw/roll ratio of the motion at each frequency (None: unknown).
    t_s : float
        The end of the window, s.
    window_s : float
        Its length, s.
    samples : int
        The IMU samples in it.
    name : str
        Its name in messages.

    Raises
    ------
    InputError
        On construction, for values that are not finite, sizes that differ or frequencies not increasing.
    """

    omega: np.ndarray
    roll: np.ndarray
    yaw: np.ndarray
    cross: np.ndarray = None
    t_s: float = 0.0
    window_s: float = 0.0
    samples: int = 0
    name: str = 'measured response'
    _m0: float = field(default=0.0, init=False, repr=False)

    def __post_init__(self):
        w = np.asarray(self.omega, dtype=float).ravel()
        arrays = {'roll': np.asarray(self.roll, dtype=float).ravel(), 'yaw': np.asarray(self.yaw, dtype=float).ravel()}
        if w.size < 2 or not np.all(np.isfinite(w)) or np.any(w <= 0) or np.any(np.diff(w) <= 0):
            raise InputError(f'{self.name}: omega must be at least 2 finite, strictly increasing values > 0 rad/s')
        for key, a in arrays.items():
            if a.size != w.size or not np.all(np.isfinite(a)) or np.any(a < 0):
                raise InputError(f'{self.name}: {key} must be {w.size} finite densities >= 0 rad^2 s/rad')
        cross = None
        if self.cross is not None:
            cross = np.asarray(self.cross, dtype=complex).ravel()
            if cross.size != w.size or not np.all(np.isfinite(cross)):
                raise InputError(f'{self.name}: cross must be {w.size} finite complex densities rad^2 s/rad')
            cross.flags.writeable = False
        for key in ('t_s', 'window_s'):
            v = float(getattr(self, key))
            if not math.isfinite(v):
                raise InputError(f'{self.name}: {key} must be finite, got {v!r}')
            object.__setattr__(self, key, v)
        w.flags.writeable = False
        for a in arrays.values():
            a.flags.writeable = False
        object.__setattr__(self, 'omega', w)
        object.__setattr__(self, 'roll', arrays['roll'])
        object.__setattr__(self, 'yaw', arrays['yaw'])
        object.__setattr__(self, 'cross', cross)
        object.__setattr__(self, 'samples', int(self.samples))
        object.__setattr__(self, '_m0', float(np.trapezoid(arrays['roll'], w)))

    @property
    def m0(self) -> float:
        """Roll variance: the integral of the roll density, rad^2."""
        return self._m0

    @property
    def omega_peak(self) -> float:
        """Frequency of the roll density's maximum, rad/s."""
        return float(self.omega[int(np.argmax(self.roll))])

    def ratio(self, omega: ArrayLike) -> np.ndarray:
        """The complex yaw/roll ratio cross/roll at ``omega``.

        Parameters
        ----------
        omega : array_like
            Frequency, rad/s.

        Returns
        -------
        numpy.ndarray
            Complex, rad/rad (0 where unknown or no roll).
        """
        w = np.asarray(omega, dtype=float)
        if self.cross is None:
            return np.zeros(w.shape, dtype=complex)
        r = np.interp(w, self.omega, self.roll, left=0.0, right=0.0)
        c = np.interp(w, self.omega, self.cross.real, left=0.0, right=0.0) + \
            1j * np.interp(w, self.omega, self.cross.imag, left=0.0, right=0.0)
        return np.where(r > 0, c / np.where(r > 0, r, 1.0), 0.0)

    def describe(self) -> str:
        """One line for reports: RMS roll (deg), peak frequency (rad/s) and the window (s)."""
        return (f'{self.name}: roll {math.degrees(math.sqrt(self._m0)):.3g} deg RMS, peak '
                f'{self.omega_peak:.3g} rad/s, {self.window_s:g} s window ending at {self.t_s:g} s, '
                f'{self.samples} samples')
