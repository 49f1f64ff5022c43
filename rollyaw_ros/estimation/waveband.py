"""The wave-excitation components of the spectral filter (issue 12; docs/kalman.md, "Spectral filter").

A sea state becomes a small bank of narrow-band components, each a stochastic oscillator of frequency w_k
and bandwidth beta_k (a second-order shaping filter, Triantafyllou, Bodson & Athans 1983), whose roll
response is the wave component seen through the coupled roll RAO at w_k, and whose yaw response is
Z6c(w_k)/Z4c(w_k) times it plus a part of its own:

* regular wave (frequency w, amplitude D): one component at w, prior roll variance (|Z4c(w)| D)^2 / 2;
* spectral sea (:class:`~rollyaw_ros.core.seastate.SpectralSea`, a JONSWAP, or a
  :class:`~rollyaw_ros.core.seastate.TabulatedSpectrum`, any shape): ``components`` frequencies at quantiles of
  the roll response spectrum |Z4c|^2 S(w) of that sea's own S over the vessel's table (a tabulated spectrum's
  points inside the table join the integration grid), each carrying its cell's response variance and a
  bandwidth of half its cell; a spectral sea with no energy inside the table (Hs 0 included) is a calm
  regular wave at its clamped peak;
* always, the ship's free roll mode at the coupled natural frequency (transients, start from rest), with the
  bandwidth ``free_mode_damping`` * w_n.

Prior variances are capped at ``max_roll_std``^2 (the linear RAO near an almost undamped resonance is tens of
radians per metre, which no ship rolls); the filter's adaptation rescales each component online.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..core.natfreq import natural_frequencies, resonance_frequency
from ..core.rao import coupled_rao
from ..core.seastate import MeasuredResponse, TabulatedSpectrum, is_spectral
from .motion_filter import checked_sea, rao_frequency, wave_amplitude

if TYPE_CHECKING:
    from ..core.seastate import RegularWave, SpectralSea
    from ..core.vessel import Vessel
    from .filter_config import SpectralFilterConfig

YAW_RATIO_MAX = 1.0     # |Z6c / Z4c| used for the coupled yaw prior, capped (a roll RAO zero would blow it up)


@dataclass(frozen=True)
class Bank:
    """The components of the spectral filter's wave excitation, each field an array of one length.

    Frequency (rad/s), bandwidth (1/s), prior roll variance (rad^2), complex yaw/roll ratio, each an array of the
    same length; ``free`` the index of the free roll mode.

    Attributes
    ----------
    omega : numpy.ndarray
        Component frequencies, rad/s, shape (K,).
    beta : numpy.ndarray
        Component bandwidths, 1/s.
    variance : numpy.ndarray
        Prior roll variance of each component, rad^2.
    ratio : numpy.ndarray
        Complex yaw/roll ratio of each component, dimensionless (rad/rad).
    free : int
        Index of the free roll mode.
    kind : str
        'regular', 'spectral' or 'measured'.
    lo, hi : numpy.ndarray or None
        The band, rad/s, the frequency adaptation keeps each component inside.
    yaw_own : numpy.ndarray or None
        The yaw's own variance per unit roll variance, dimensionless; None: yaw_freedom |ratio|^2.
    """

    omega: np.ndarray
    beta: np.ndarray
    variance: np.ndarray
    ratio: np.ndarray
    free: int
    kind: str                 # 'regular', 'spectral' or 'measured'
    lo: np.ndarray | None = None     # rad/s: the frequency adaptation keeps each component inside [lo, hi]
    hi: np.ndarray | None = None
    yaw_own: np.ndarray | None = None  # the yaw's own variance per unit roll variance (None: yaw_freedom |ratio|^2)

    @property
    def size(self) -> int:
        """The number of components (the free roll mode included)."""
        return int(self.omega.size)


def _ratio(z4, z6):
    r = np.where(np.abs(z4) > 0, z6 / np.where(np.abs(z4) > 0, z4, 1.0), 0.0)
    big = np.abs(r) > YAW_RATIO_MAX
    return np.where(big, r / np.abs(np.where(big, r, 1.0)) * YAW_RATIO_MAX, r)


def natural_frequency(vessel: Vessel) -> float:
    """The coupled roll natural frequency w = wn(w) (Eq. 31 fixed point), or the table's middle if none.

    Parameters
    ----------
    vessel : Vessel
        The ship.

    Returns
    -------
    float
        The natural frequency, rad/s.
    """
    wn = resonance_frequency(vessel, 'wn')
    if not math.isfinite(wn):
        lo, hi = vessel.omega_range
        wn = float(natural_frequencies(vessel.coefficients(0.5 * (lo + hi))).wn)
    return wn


def damped_rao(vessel: Vessel, omega: ArrayLike, zeta: float) -> tuple[np.ndarray, np.ndarray]:
    """(Z4c, Z6c) at ``omega`` with ``zeta`` of critical roll damping added to B44 (clamped to the table).

    The filter's prior of what the ship does, since the potential-flow B44 alone leaves the roll resonance
    almost undamped (|Z4c| tens of rad/m on the default vessel) while real ships roll far less.

    Parameters
    ----------
    vessel : Vessel
        The ship.
    omega : array_like
        Wave frequencies, rad/s (clamped to the table).
    zeta : float
        Added roll damping, fraction of critical.

    Returns
    -------
    z4c, z6c : numpy.ndarray
        Complex roll and yaw RAOs, rad/m, shape of ``omega`` (at least 1-D).
    """
    c = vessel.coefficients(np.atleast_1d(omega), out_of_range='clamp')
    extra = 2.0 * zeta * np.sqrt(c.C44 * c.m44)
    return coupled_rao(replace(c, B44=c.B44 + extra))


def build_bank(vessel: Vessel, config: SpectralFilterConfig,
               sea: RegularWave | SpectralSea | TabulatedSpectrum | MeasuredResponse,
               wn: float | None = None) -> Bank:
    """The component bank of ``sea`` (module docstring).

    A :class:`~rollyaw_ros.core.seastate.RegularWave` (one component), or a spectral sea (SpectralSea or
    TabulatedSpectrum) whose components are placed on its response spectrum |Z4c|^2 ``sea.spectrum(omega)``, or a
    :class:`~rollyaw_ros.core.seastate.MeasuredResponse` (:func:`measured_bank`). ``config`` a SpectralFilterConfig.

    Parameters
    ----------
    vessel : Vessel
        The ship.
    config : SpectralFilterConfig
        The filter's configuration (components, bandwidths, caps).
    sea : RegularWave, SpectralSea, TabulatedSpectrum or MeasuredResponse
        The sea state (SI: m, s, rad/s).
    wn : float or None
        Frequency of the free roll mode, rad/s; None: :func:`natural_frequency`.

    Returns
    -------
    Bank
        The components, the free roll mode last.

    Raises
    ------
    InputError
        When ``sea`` is not a sea state (through :func:`~.motion_filter.checked_sea`).
    """
    sea = checked_sea(sea)
    if isinstance(sea, MeasuredResponse):
        return measured_bank(sea, config, vessel, wn)
    lo, hi = vessel.omega_range
    cap = config.max_roll_std ** 2
    wn = natural_frequency(vessel) if wn is None else wn
    spectral = is_spectral(sea) and sea.hs > 0
    if spectral:
        grid = np.linspace(lo, hi, 400)
        if isinstance(sea, TabulatedSpectrum):      # its own points: the interpolant's kinks, narrow peaks
            grid = np.union1d(grid, sea.omega[(sea.omega > lo) & (sea.omega < hi)])
        z4, z6 = damped_rao(vessel, grid, config.free_mode_damping)
        dens = np.abs(z4) ** 2 * sea.spectrum(grid)
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (dens[1:] + dens[:-1]) * np.diff(grid))])
        spectral = cum[-1] > 0              # else no energy inside the table: a calm sea for the filter
    if spectral:
        # cells at equal quantiles of dens^placement_power: 1 = equal energy, < 1 spreads cells into the tails
        flat = dens ** config.placement_power
        fcum = np.concatenate([[0.0], np.cumsum(0.5 * (flat[1:] + flat[:-1]) * np.diff(grid))])
        n = max(1, int(config.components))
        total = fcum[-1] if fcum[-1] > 0 else 1.0
        edges = np.interp(np.linspace(0.0, total, n + 1), fcum, grid)
        w = np.interp(np.linspace(0.0, total, 2 * n + 1)[1::2], fcum, grid)
        lo_w, hi_w = edges[:-1], edges[1:]
        beta = np.clip(config.cell_bandwidth * np.diff(edges), config.wave_bandwidth, 0.05 * w)
        var = np.diff(np.interp(edges, grid, cum))
        var = var * min(1.0, cap / max(var.sum(), 1e-30))
        kind = 'spectral'
    else:
        w = np.array([rao_frequency(sea, vessel)])
        beta = np.array([config.wave_bandwidth])
        z4 = damped_rao(vessel, w, config.free_mode_damping)[0]
        amplitude = wave_amplitude(sea) if not is_spectral(sea) else 0.0
        var = np.minimum(0.5 * (np.abs(z4) * amplitude) ** 2, cap)
        kind = 'regular'
        lo_w, hi_w = w * (1.0 - config.frequency_range), w * (1.0 + config.frequency_range)
    z4, z6 = damped_rao(vessel, w, config.free_mode_damping)
    zf4, zf6 = damped_rao(vessel, [wn], config.free_mode_damping)
    omega_all = np.concatenate([w, [wn]])
    beta_all = np.concatenate([beta, [config.free_mode_damping * wn]])
    var_all = np.maximum(np.concatenate([var, [config.free_mode_sigma ** 2]]), config.variance_floor)
    ratio = np.concatenate([_ratio(z4, z6), _ratio(zf4, zf6)])
    r = config.frequency_range
    return Bank(omega=omega_all, beta=beta_all, variance=var_all, ratio=ratio, free=int(w.size), kind=kind,
                lo=np.concatenate([lo_w, [wn * (1.0 - 2.0 * r)]]), hi=np.concatenate([hi_w, [wn * (1.0 + 2.0 * r)]]))


MEASURED_TAIL = 1e-3     # the measured bank covers the band between these quantiles of the roll variance


def _cells(grid, dens, config):
    """Edges and medians of ``components`` cells at equal quantiles of dens^placement_power on ``grid``."""
    flat = dens ** config.placement_power
    fcum = np.concatenate([[0.0], np.cumsum(0.5 * (flat[1:] + flat[:-1]) * np.diff(grid))])
    n = max(1, int(config.components))
    total = fcum[-1] if fcum[-1] > 0 else 1.0
    edges = np.interp(np.linspace(0.0, total, n + 1), fcum, grid)
    w = np.interp(np.linspace(0.0, total, 2 * n + 1)[1::2], fcum, grid)
    return edges, w


def _cell_integral(grid, cum, edges):
    return np.diff(np.interp(edges, grid, cum))


def measured_bank(sea: MeasuredResponse, config: SpectralFilterConfig, vessel: Vessel | None = None,
                  wn: float | None = None) -> Bank:
    """The bank of a :class:`~rollyaw_ros.core.seastate.MeasuredResponse`.

    ``components`` cells at equal quantiles of (measured roll density)^placement_power over the band holding all but
    ``MEASURED_TAIL`` of the roll variance at each end, each component at its cell's median with the cell's measured
    roll variance and a bandwidth of ``cell_bandwidth`` times the cell; its yaw/roll ratio the measured cross / roll
    density at its frequency, its own yaw variance the cell's yaw variance not explained by roll (S_yy - |S_yr|^2 /
    S_rr); the free roll mode at the vessel's natural frequency ``wn`` (with a vessel) or at the measured roll peak
    (without).

    Parameters
    ----------
    sea : MeasuredResponse
        The measured roll and yaw spectra (omega rad/s, densities rad^2 s/rad).
    config : SpectralFilterConfig
        The filter's configuration.
    vessel : Vessel or None
        The ship, if known.
    wn : float or None
        The vessel's roll natural frequency, rad/s (used with a vessel).

    Returns
    -------
    Bank
        The components (kind 'measured'), the free roll mode last.
    """
    grid, dens = sea.omega, sea.roll
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (dens[1:] + dens[:-1]) * np.diff(grid))])
    band = np.interp([MEASURED_TAIL * cum[-1], (1.0 - MEASURED_TAIL) * cum[-1]], cum, grid)
    inside = (grid > band[0]) & (grid < band[1])
    g = np.concatenate([[band[0]], grid[inside], [band[1]]])
    d = np.interp(g, grid, dens)
    edges, w = _cells(g, d, config)
    var = _cell_integral(grid, cum, edges)
    cap = config.max_roll_std ** 2
    var = var * min(1.0, cap / max(var.sum(), 1e-30))
    beta = np.clip(config.cell_bandwidth * np.diff(edges), config.wave_bandwidth, 0.05 * w)
    ratio = _measured_ratio(sea, w)
    own = np.maximum(sea.yaw - np.abs(sea.ratio(grid)) ** 2 * dens, 0.0) if sea.cross is not None else sea.yaw
    ocum = np.concatenate([[0.0], np.cumsum(0.5 * (own[1:] + own[:-1]) * np.diff(grid))])
    own_cell = _cell_integral(grid, ocum, edges)
    floor = config.variance_floor
    yaw_own = own_cell / np.maximum(var, floor)
    wf = float(wn) if vessel is not None and wn is not None else float(sea.omega_peak)
    near = int(np.clip(np.searchsorted(edges, wf) - 1, 0, w.size - 1))
    r = config.frequency_range
    return Bank(omega=np.concatenate([w, [wf]]), beta=np.concatenate([beta, [config.free_mode_damping * wf]]),
                variance=np.maximum(np.concatenate([var, [config.free_mode_sigma ** 2]]), floor),
                ratio=np.concatenate([ratio, _measured_ratio(sea, [wf])]), free=int(w.size), kind='measured',
                lo=np.concatenate([edges[:-1], [wf * (1.0 - 2.0 * r)]]),
                hi=np.concatenate([edges[1:], [wf * (1.0 + 2.0 * r)]]),
                yaw_own=np.concatenate([yaw_own, [yaw_own[near]]]))


def _measured_ratio(sea, omega):
    r = sea.ratio(np.asarray(omega, dtype=float))
    big = np.abs(r) > YAW_RATIO_MAX
    return np.where(big, r / np.abs(np.where(big, r, 1.0)) * YAW_RATIO_MAX, r)
