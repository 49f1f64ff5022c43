"""Short-term statistics of roll and yaw in a spectral sea (SPEC section 10), batched over sea states.

For each sea the vessel's quadratic roll damping (if any) is stochastically linearized
(:func:`rollyaw_ros.core.damping.equivalent_vessels`), then on a uniform grid over the coefficient table:

* response spectra S_R = |Z(w)|^2 S(w) of roll (Z4c) and yaw (Z6c), one-sided, rad^2 s/rad;
* moments m_n = int w^n S_R dw (n = 0, 2, 4), trapezoidal; the grid is doubled until m0 and m2 of roll
  change by less than 1e-4 relative between a grid and its every-other point (or 65537 points);
* standard deviation sqrt(m0); significant amplitude 2 sqrt(m0) (SINGLE amplitude, mean to crest: the mean
  of the highest third of the Rayleigh-distributed amplitudes of a narrow-band Gaussian process; the
  significant double amplitude, crest to trough, is 4 sqrt(m0)); mean zero-upcrossing period
  Tz = 2 pi sqrt(m0/m2); mean crest period 2 pi sqrt(m2/m4); bandwidth eps = sqrt(1 - m2^2/(m0 m4));
* Rice's rate of upcrossings of a level a (one-sided: X crossing +a upwards, Rice 1944, Newland 1993
  eq. 8.23): nu+(a) = (1/2pi) sqrt(m2/m0) exp(-a^2/(2 m0)); with the crossings a Poisson process, the
  probability that |X| exceeds a (either sign: +a upwards or -a downwards) at least once in T is
  1 - exp(-2 nu+(a) T), and that X exceeds +a, 1 - exp(-nu+(a) T);
* most probable largest amplitude in T: sqrt(2 m0 ln N), N = T / Tz zero upcrossings (Ochi 1998, for a
  narrow-band process; the one-sided exceedance probability of this level is then 1 - 1/e).

Wave energy outside the table is reported as fractions of the wave m0 (below and above the table); the
response to it is unknown (no coefficients there) and not part of the moments.

The ship underway (``speed`` > 0 or another ``heading``; docs/underway.md): the response at each wave frequency
is that of :mod:`rollyaw_ros.core.underway` (radiation coefficients at the encounter frequency, exciting moments
at the wave frequency and heading) and every moment is taken in the encounter domain as an integral over the
wave frequency, m_n = int |omega_e(w)|^n |Z(w)|^2 S(w) dw (no singular point: the three following-sea branches
are summed by the change of variables itself). Periods, upcrossing rates, maxima and exceedance are then those
of the motion the crew sees, at the encounter frequency; the roll-rate variance of the stochastic linearization
too. :attr:`ResponseStatistics.encounter` says what was computed at speed (None at rest in beam seas).
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import ArrayLike

from .damping import equivalent_vessels
from .errors import InputError
from .response_spectra import (
    DEFAULT_POINTS,
    MAX_POINTS,
    REFINE_RTOL,
    RollYawResponse,
    SpectralGrid,
    tabulated_integral,
    wave_energy_split,
)
from .seastate import SpectralSea, TabulatedSpectrum, is_spectral
from .underway import (
    growth_rates_underway,
    is_beam_at_rest,
    underway_matrices,
    underway_response,
    yaw_unbounded,
)
from .vessel import Coefficients, Vessel

DEFAULT_DURATION = 3600.0     # s
# A tabulated sea's m0 inside the table, on the grid, must match the exact integral of its interpolant to this
# (relative, or 1e-6 of its whole m0, at least CALM_M0): a spike narrower than the grid is refined for, or
# refused, never missed.
WAVE_RTOL = 1e-2
CALM_M0 = 1e-13               # m^2 (Hs 1.3e-6 m): an absolute floor of that tolerance, a calm sea


@dataclass(frozen=True)
class ResponseStatistics:
    """Roll and yaw statistics at one sea state (floats) or K sea states (arrays of shape (K,)), SI.

    Angles in rad, rates in rad/s, moments in rad^2 s^-n, periods and durations in s, probabilities and
    fractions dimensionless. :meth:`columns` names every field with its unit. Moments are over the vessel's
    table (at speed: in the encounter domain, module docstring).

    Attributes
    ----------
    hs, tp, gamma : float or numpy.ndarray
        The sea: significant wave height (m), peak period (s), peak enhancement (NaN for a tabulated spectrum).
    wave_m0, wave_m0_in_table : float or numpy.ndarray
        Wave variance of the whole spectrum and inside the table, m^2.
    wave_below_table_fraction, wave_above_table_fraction : float or numpy.ndarray
        Fractions of the wave m0 below and above the table (no response computed there).
    roll_m0, roll_m2, roll_m4 : float or numpy.ndarray
        Roll moments, rad^2, rad^2/s^2, rad^2/s^4.
    roll_std, roll_rate_std : float or numpy.ndarray
        sqrt(m0) (rad) and sqrt(m2) (rad/s).
    roll_significant_amplitude, roll_significant_double_amplitude : float or numpy.ndarray
        2 sqrt(m0) (single amplitude) and 4 sqrt(m0) (crest to trough), rad.
    roll_tz, roll_crest_period : float or numpy.ndarray
        Mean zero-upcrossing period 2 pi sqrt(m0/m2) and crest period 2 pi sqrt(m2/m4), s.
    roll_bandwidth : float or numpy.ndarray
        eps = sqrt(1 - m2^2/(m0 m4)).
    roll_mpm : float or numpy.ndarray
        Most probable largest amplitude in ``duration``, rad (NaN for less than one cycle).
    roll_upcrossing_rate : float or numpy.ndarray
        Rice's upcrossing rate of +``angle``, 1/s.
    roll_exceedance_probability, roll_exceedance_probability_one_side : float or numpy.ndarray
        Probability that |roll| (either sign), or roll (+``angle`` only), exceeds ``angle`` in ``duration``.
    yaw_m0, yaw_m2, yaw_m4 : float or numpy.ndarray
        Yaw moments, rad^2, rad^2/s^2, rad^2/s^4 (inf m0 when the yaw is unbounded at speed).
    yaw_std, yaw_significant_amplitude : float or numpy.ndarray
        sqrt(m0) and 2 sqrt(m0), rad.
    yaw_tz : float or numpy.ndarray
        Yaw mean zero-upcrossing period, s.
    yaw_mpm : float or numpy.ndarray
        Yaw most probable largest amplitude in ``duration``, rad.
    duration : float or numpy.ndarray
        The exposure time, s.
    angle : float or numpy.ndarray
        The roll level of the upcrossing rate and exceedance, rad (NaN: not asked).
    B44_eq : float or numpy.ndarray
        Equivalent linear roll damping added at the sea, kg m^2/s.
    linearization_iterations, linearization_converged : int, bool or numpy.ndarray
        The stochastic linearization's Illinois steps and whether it converged.
    roll_m0_unstable_fraction : float or numpy.ndarray
        Fraction of the roll variance at frequencies where the full model is unstable.
    grid_points : int or numpy.ndarray
        Points of the final frequency grid.
    quadrature_rel_change : float or numpy.ndarray
        Relative change of roll m0 and m2 between the final grid and its every-other point.
    encounter : EncounterInfo
        What was computed at speed (not a column); None at rest in beam seas.
    """

    hs: object
    tp: object
    gamma: object
    wave_m0: object
    wave_m0_in_table: object
    wave_below_table_fraction: object
    wave_above_table_fraction: object
    roll_m0: object
    roll_m2: object
    roll_m4: object
    roll_std: object
    roll_rate_std: object
    roll_significant_amplitude: object
    roll_significant_double_amplitude: object
    roll_tz: object
    roll_crest_period: object
    roll_bandwidth: object
    roll_mpm: object
    roll_upcrossing_rate: object
    roll_exceedance_probability: object
    roll_exceedance_probability_one_side: object
    yaw_m0: object
    yaw_m2: object
    yaw_m4: object
    yaw_std: object
    yaw_significant_amplitude: object
    yaw_tz: object
    yaw_mpm: object
    duration: object
    angle: object
    B44_eq: object
    linearization_iterations: object
    linearization_converged: object
    roll_m0_unstable_fraction: object
    grid_points: object
    quadrature_rel_change: object
    encounter: object = None     # EncounterInfo of a ship underway (not a column); None at rest in beam seas

    UNITS = {
        'hs': 'hs_m', 'tp': 'tp_s', 'gamma': 'gamma', 'wave_m0': 'wave_moment0_m2',
        'wave_m0_in_table': 'wave_moment0_in_table_m2', 'wave_below_table_fraction': 'wave_below_table_fraction',
        'wave_above_table_fraction': 'wave_above_table_fraction',
        'roll_m0': 'roll_moment0_rad2', 'roll_m2': 'roll_moment2_rad2_per_s2', 'roll_m4': 'roll_moment4_rad2_per_s4',
        'roll_std': 'roll_std_rad', 'roll_rate_std': 'roll_rate_std_rad_per_s',
        'roll_significant_amplitude': 'roll_significant_amplitude_rad',
        'roll_significant_double_amplitude': 'roll_significant_double_amplitude_rad', 'roll_tz': 'roll_tz_s',
        'roll_crest_period': 'roll_crest_period_s', 'roll_bandwidth': 'roll_bandwidth', 'roll_mpm': 'roll_mpm_rad',
        'roll_upcrossing_rate': 'roll_upcrossing_rate_per_s',
        'roll_exceedance_probability': 'roll_exceedance_probability',
        'roll_exceedance_probability_one_side': 'roll_exceedance_probability_one_side',
        'yaw_m0': 'yaw_moment0_rad2', 'yaw_m2': 'yaw_moment2_rad2_per_s2', 'yaw_m4': 'yaw_moment4_rad2_per_s4',
        'yaw_std': 'yaw_std_rad', 'yaw_significant_amplitude': 'yaw_significant_amplitude_rad', 'yaw_tz': 'yaw_tz_s',
        'yaw_mpm': 'yaw_mpm_rad', 'duration': 'duration_s', 'angle': 'angle_rad', 'B44_eq': 'B44_eq_kg_m2_per_s',
        'linearization_iterations': 'linearization_iterations', 'linearization_converged': 'linearization_converged',
        'roll_m0_unstable_fraction': 'roll_variance_unstable_fraction', 'grid_points': 'grid_points',
        'quadrature_rel_change': 'quadrature_rel_change',
    }
    DEGREES = ('roll_std', 'roll_significant_amplitude', 'roll_mpm', 'angle', 'yaw_significant_amplitude', 'yaw_mpm')

    def columns(self, degrees: bool = True) -> dict[str, object]:
        """Every field (but ``encounter``) by its name with unit (:attr:`UNITS`).

        Parameters
        ----------
        degrees : bool
            Also ``*_deg`` copies of the main angles (:attr:`DEGREES`).

        Returns
        -------
        dict
            {name_with_unit: value}, floats or (K,) arrays.
        """
        out = {}
        for f in fields(self):
            if f.name == 'encounter':
                continue
            out[self.UNITS[f.name]] = getattr(self, f.name)
            if degrees and f.name in self.DEGREES:
                out[self.UNITS[f.name][:-4] + '_deg'] = np.degrees(getattr(self, f.name))
        return out

    def at(self, i: int) -> ResponseStatistics:
        """The statistics of one sea of a batch, as floats.

        Parameters
        ----------
        i : int
            Index of the sea.

        Returns
        -------
        ResponseStatistics
            Its statistics (``encounter`` shared).
        """
        return ResponseStatistics(**{f.name: (getattr(self, f.name) if f.name == 'encounter' else
                                              _scalar(np.asarray(getattr(self, f.name))[i])) for f in fields(self)})


@dataclass(frozen=True)
class EncounterInfo:
    """What the statistics of a ship underway rest on.

    Attributes
    ----------
    speed : float
        Ship speed, m/s.
    heading : float
        Relative heading beta, rad.
    speed_terms : bool
        True when the STF speed terms were applied.
    roll_m0_clamped_fraction : float or numpy.ndarray
        Per sea: the fraction of the roll variance from wave frequencies whose encounter frequency lies outside
        the coefficient table, where the coefficients were held at the table's end.
    yaw_unbounded : bool
        The encounter frequency passes through zero inside the table's band: the yaw angle's variance is
        unbounded without yaw restoring, reported as inf.
    """

    speed: float
    heading: float
    speed_terms: bool
    roll_m0_clamped_fraction: object
    yaw_unbounded: bool


def _scalar(x):
    x = np.asarray(x)
    if x.dtype == bool:
        return bool(x)
    if np.issubdtype(x.dtype, np.integer):
        return int(x)
    return float(x)


def _moments(grid, s):
    return grid.moment(s, 0), grid.moment(s, 2), grid.moment(s, 4)


def _spectra(resp, b44_eq, wave):
    z4, z6 = resp.both(b44_eq[:, None])
    return np.abs(z4) ** 2 * wave, np.abs(z6) ** 2 * wave


def growth_rates(coef: Coefficients, extra_b44: ArrayLike) -> np.ndarray:
    """The largest real part of the eigenvalues of the full model (every term) at each frequency of ``coef``.

    Parameters
    ----------
    coef : Coefficients
        Coefficients at N wave frequencies, SI.
    extra_b44 : array_like
        Extra roll damping, kg m^2/s, shape (K, 1).

    Returns
    -------
    numpy.ndarray
        (K, N), 1/s.
    """
    m44, m46, m66 = (np.broadcast_to(x, coef.omega.shape) for x in (coef.m44, coef.m46, coef.m66))
    k = np.asarray(extra_b44, dtype=float).shape[0]
    n = coef.omega.size
    mass = np.empty((k, n, 2, 2))
    mass[..., 0, 0], mass[..., 0, 1], mass[..., 1, 0], mass[..., 1, 1] = m44, m46, m46, m66
    damp = np.empty((k, n, 2, 2))
    damp[..., 0, 0] = coef.B44 + extra_b44
    damp[..., 0, 1] = damp[..., 1, 0] = coef.B46
    damp[..., 1, 1] = coef.B66
    minv = np.linalg.inv(mass)
    a = np.zeros((k, n, 4, 4))
    a[..., 0, 1] = a[..., 2, 3] = 1.0
    acc_v = -minv @ damp
    a[..., 1, 1], a[..., 1, 3], a[..., 3, 1], a[..., 3, 3] = acc_v[..., 0, 0], acc_v[..., 0, 1], acc_v[..., 1, 0], \
        acc_v[..., 1, 1]
    a[..., 1, 0], a[..., 3, 0] = -minv[..., 0, 0] * coef.C44, -minv[..., 1, 0] * coef.C44
    ev = np.linalg.eigvals(a)
    nonzero = np.where(np.abs(ev) >= 1e-9, ev.real, -np.inf)
    return nonzero.max(axis=-1)


def _sea_numbers(sea):
    if isinstance(sea, SpectralSea):
        return sea.hs, sea.tp, sea.gamma
    if isinstance(sea, TabulatedSpectrum):
        return sea.hs, sea.tp, float('nan')
    raise TypeError(f'response statistics need a spectral sea, not {type(sea).__name__}')


class _Setting:
    """The response on a grid: at rest in beam seas exactly as before issue 24, else underway."""

    def __init__(self, vessel, speed, heading, speed_terms):
        self.vessel = vessel
        self.speed = float(speed)
        self.heading = 0.5 * math.pi if heading is None else float(heading)
        self.speed_terms = speed_terms
        self.at_rest = is_beam_at_rest(self.speed, self.heading)

    def response(self, grid):
        """(RollYawResponse, motion frequencies or None, clamped mask or None)."""
        if self.at_rest:
            return RollYawResponse.from_coefficients(self.vessel.coefficients(grid.omega)), None, None
        r = underway_response(self.vessel, grid.omega, self.speed, self.heading, self.speed_terms)
        self.applied = r.speed_terms
        return r.response, r.omega_motion, r.clamped

    def moment(self, grid, spectrum, n, rate):
        if rate is None:
            return grid.moment(spectrum, n)
        return np.asarray(spectrum) @ (grid.weights * rate ** n)

    def change(self, coarse, fine):
        """|coarse / fine - 1| per sea (as before issue 24 at rest; underway a moment that is 0 on both grids, as
        roll in head or following seas, has converged).
        """
        ratio = np.abs(coarse / np.where(fine > 0, fine, 1.0) - 1.0)
        if self.at_rest:
            return ratio
        return np.where((fine == 0) & (coarse == 0), 0.0, ratio)

    def growth(self, omega, extra):
        if self.at_rest:
            return growth_rates(self.vessel.coefficients(omega), extra)
        r = underway_response(self.vessel, omega, self.speed, self.heading, self.speed_terms)
        mats = underway_matrices(self.vessel, r.omega_motion, self.speed, self.speed_terms)
        return growth_rates_underway(mats, self.vessel.C44, extra, r.omega_motion)


def response_statistics(vessel: Vessel, sea: SpectralSea | TabulatedSpectrum | Sequence,
                        duration: float = DEFAULT_DURATION, angle: float | None = None, points: int = DEFAULT_POINTS,
                        speed: float = 0.0, heading: float | None = None,
                        speed_terms: bool = True) -> ResponseStatistics:
    """:class:`ResponseStatistics` of roll and yaw for one spectral sea (floats) or a list of them (arrays).

    At speed 0 in beam seas the numbers are exactly those without ``speed`` and ``heading``.

    Parameters
    ----------
    vessel : Vessel
        The vessel (its quadratic roll damping is linearized at each sea).
    sea : SpectralSea, TabulatedSpectrum, or a list or tuple of them
        The spectral sea(s).
    duration : float
        Exposure time for the most probable maximum and the exceedance probabilities, s (> 0).
    angle : float, optional
        The roll level of the upcrossing rate and exceedance probabilities, rad (> 0; None: those are NaN).
    points : int
        The starting grid (odd, over the vessel's table; refined automatically).
    speed : float
        Ship speed, m/s (>= 0): the ship underway (module docstring).
    heading : float, optional
        Relative heading beta, rad; None: beam seas from starboard, pi/2.
    speed_terms : bool
        Apply the STF forward-speed terms when the vessel carries them.

    Returns
    -------
    ResponseStatistics
        Floats for one sea, (K,) arrays for a list.

    Raises
    ------
    InputError
        For no sea, a duration or angle that is not finite and > 0, or a tabulated sea narrower than the finest
        grid.
    TypeError
        When a sea is not spectral (a regular wave has the RAO instead).
    """
    single = not isinstance(sea, (list, tuple))
    seas = [sea] if single else list(sea)
    if not seas:
        raise InputError('no sea states given')
    for s in seas:
        if not is_spectral(s):
            raise TypeError(f'response statistics need a spectral sea (SpectralSea, TabulatedSpectrum), not '
                            f'{type(s).__name__}; a regular wave has the RAO instead')
    duration = float(duration)
    if not (math.isfinite(duration) and duration > 0):
        raise InputError(f'duration must be a finite number > 0 s, got {duration!r}')
    a = float('nan') if angle is None else float(angle)
    if angle is not None and not (math.isfinite(a) and a > 0):
        raise InputError(f'angle must be a finite number > 0 rad, got {angle!r}')
    points = int(points) | 1
    setting = _Setting(vessel, speed, heading, speed_terms)
    grid = SpectralGrid.over(vessel, points)
    lo, hi = vessel.omega_range
    exact = np.array([tabulated_integral(s, lo, hi) if isinstance(s, TabulatedSpectrum) else np.nan for s in seas])
    tolerance = np.maximum(WAVE_RTOL * np.maximum(exact, 1e-6 * np.array([s.m0 for s in seas])), CALM_M0)
    while True:
        resp, rate, clamped = setting.response(grid)
        if setting.at_rest:
            pairs = equivalent_vessels(vessel, seas, grid)
        else:
            pairs = equivalent_vessels(vessel, seas, grid, response=resp, rate_omega=rate)
        b44_eq = np.array([info.B44_eq for _, info in pairs])
        wave = np.stack([s.spectrum(grid.omega) for s in seas])
        s_roll, s_yaw = _spectra(resp, b44_eq, wave)
        coarse = grid.coarser()
        c_roll = s_roll[:, ::2]
        c_rate = None if rate is None else rate[::2]
        change = max(float(np.max(setting.change(setting.moment(coarse, c_roll, n, c_rate),
                                                 setting.moment(grid, s_roll, n, rate)))) for n in (0, 2))
        seen = grid.moment(wave, 0)
        unresolved = np.abs(seen - exact) > tolerance                      # NaN (not tabulated): False
        if (change <= REFINE_RTOL and not unresolved.any()) or grid.points * 2 - 1 > MAX_POINTS:
            break
        grid = grid.finer()
    if unresolved.any():
        k = int(np.argmax(unresolved))
        step = float(grid.omega[1] - grid.omega[0])
        raise InputError(f'{seas[k].name}: narrower than the finest frequency grid ({step:.3g} rad/s): its m0 '
                         f'inside the table is {exact[k]:.4g} m^2, the grid sees {float(seen[k]):.4g} m^2; '
                         'tabulate it at that resolution or coarser')
    if setting.at_rest:
        r0, r2, r4 = _moments(grid, s_roll)
        y0, y2, y4 = _moments(grid, s_yaw)
        encounter = None
    else:
        r0, r2, r4 = (setting.moment(grid, s_roll, n, rate) for n in (0, 2, 4))
        y0, y2, y4 = (setting.moment(grid, s_yaw, n, rate) for n in (0, 2, 4))
        unbounded = yaw_unbounded(vessel, grid.omega, setting.speed, setting.heading)
        if unbounded:
            y0 = np.full_like(y0, np.inf)
        inside = setting.moment(grid, s_roll * ~clamped, 0, rate)
        encounter = EncounterInfo(speed=setting.speed, heading=setting.heading,
                                  speed_terms=bool(getattr(setting, 'applied', False)),
                                  roll_m0_clamped_fraction=np.where(r0 > 0, 1.0 - inside / np.where(r0 > 0, r0, 1.0),
                                                                    0.0),
                                  yaw_unbounded=unbounded)
    split = [wave_energy_split(s, grid) for s in seas]
    numbers = np.array([_sea_numbers(s) for s in seas])
    unstable = setting.growth(grid.coarser().coarser().omega, b44_eq[:, None]) > 1e-9
    roll_coarse = s_roll[:, ::4]
    total = roll_coarse.sum(axis=1)
    unstable_fraction = np.where(total > 0, (roll_coarse * unstable).sum(axis=1) / np.where(total > 0, total, 1), 0)
    with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
        tz = 2 * np.pi * np.sqrt(r0 / r2)
        crest = 2 * np.pi * np.sqrt(r2 / r4)
        eps = np.sqrt(np.clip(1.0 - r2 ** 2 / (r0 * r4), 0.0, 1.0))
        n_cycles = duration / tz
        mpm = np.where(n_cycles > 1, np.sqrt(2 * r0 * np.log(np.maximum(n_cycles, 1.0))), np.nan)
        # Rice's rate in log form: a near-calm sea (r0 a denormal) gives 0, not inf * 0 = NaN
        log_nu = 0.5 * (np.log(r2) - np.log(r0)) - a ** 2 / (2 * r0)
        nu = np.where((r0 > 0) & (r2 > 0), np.exp(log_nu) / (2 * np.pi), 0.0)
        y_tz = 2 * np.pi * np.sqrt(y0 / y2)
        y_n = duration / y_tz
        y_mpm = np.where(y_n > 1, np.sqrt(2 * y0 * np.log(np.maximum(y_n, 1.0))), np.nan)
    stats = ResponseStatistics(
        hs=numbers[:, 0], tp=numbers[:, 1], gamma=numbers[:, 2], wave_m0=np.array([x[1] for x in split]),
        wave_m0_in_table=np.array([x[0] for x in split]), wave_below_table_fraction=np.array([x[2] for x in split]),
        wave_above_table_fraction=np.array([x[3] for x in split]),
        roll_m0=r0, roll_m2=r2, roll_m4=r4, roll_std=np.sqrt(r0), roll_rate_std=np.sqrt(r2),
        roll_significant_amplitude=2 * np.sqrt(r0), roll_significant_double_amplitude=4 * np.sqrt(r0),
        roll_tz=tz, roll_crest_period=crest, roll_bandwidth=eps, roll_mpm=mpm, roll_upcrossing_rate=nu,
        roll_exceedance_probability=-np.expm1(-2 * nu * duration),
        roll_exceedance_probability_one_side=-np.expm1(-nu * duration),
        yaw_m0=y0, yaw_m2=y2, yaw_m4=y4, yaw_std=np.sqrt(y0), yaw_significant_amplitude=2 * np.sqrt(y0), yaw_tz=y_tz,
        yaw_mpm=y_mpm, duration=np.full(len(seas), duration), angle=np.full(len(seas), a), B44_eq=b44_eq,
        linearization_iterations=np.array([info.iterations for _, info in pairs]),
        linearization_converged=np.array([info.converged for _, info in pairs]),
        roll_m0_unstable_fraction=unstable_fraction, grid_points=np.full(len(seas), grid.points),
        quadrature_rel_change=np.full(len(seas), change), encounter=encounter)
    if single and encounter is not None:
        stats = dataclasses.replace(stats, encounter=dataclasses.replace(
            encounter, roll_m0_clamped_fraction=float(np.asarray(encounter.roll_m0_clamped_fraction)[0])))
    return stats.at(0) if single else stats


def response_spectra(vessel: Vessel, sea: SpectralSea | TabulatedSpectrum,
                     points: int = DEFAULT_POINTS) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """The wave, roll and yaw spectra on a grid over the table, with the equivalent linear damping of ``sea``.

    For plots.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    sea : SpectralSea or TabulatedSpectrum
        The spectral sea.
    points : int
        Points of the grid (made odd).

    Returns
    -------
    omega : numpy.ndarray
        The grid, rad/s.
    wave : numpy.ndarray
        Wave spectrum, m^2 s/rad.
    roll, yaw : numpy.ndarray
        Response spectra, rad^2 s/rad.
    B44_eq : float
        Equivalent linear roll damping, kg m^2/s.
    """
    grid = SpectralGrid.over(vessel, int(points) | 1)
    (_, info), = equivalent_vessels(vessel, [sea], grid)
    resp = RollYawResponse.from_coefficients(vessel.coefficients(grid.omega))
    wave = sea.spectrum(grid.omega)[None]
    s_roll, s_yaw = _spectra(resp, np.array([info.B44_eq]), wave)
    return grid.omega, wave[0], s_roll[0], s_yaw[0], info.B44_eq
