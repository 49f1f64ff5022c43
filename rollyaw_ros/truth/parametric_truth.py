"""An independent truth for parametric roll (issue 25; docs/parametric_roll.md).

It shares no code with the detector (:mod:`rollyaw_ros.identification.parametric_roll`) or the package's
roll model: the equations are written here from the physics and integrated by a fixed-step RK4 of its own.
One degree of freedom, per unit roll inertia (I44 + A44)::

    phi'' + 2 zeta w0 phi' + q |phi'| phi' + w0^2 [1 + h(t)] (phi + c3 phi^3) = m(t)

* ``w0 = 2 pi / T0`` the undamped natural roll frequency, ``zeta`` the linear damping (fraction of critical),
  ``q`` (1/rad) the quadratic damping B44q / (I44 + A44), ``c3`` (1/rad^2) a hardening restoring (the GZ
  curve's cubic term: it detunes large roll from the excitation and, with ``q``, bounds parametric roll);
* ``h(t) = Delta GM / GM``, the restoring's variation as waves from ahead or astern pass along the hull;
* ``m(t)`` the roll moment of a beam wave system (wind sea from the side: the ordinary, "direct" roll).

**Waves from ahead or astern** (:class:`LongitudinalSea`): long-crested JONSWAP waves (its own spectrum,
:func:`jonswap`) of Hs and peak frequency ``w_w``, met at speed U; each component (a_k, w_k, k_k = w_k^2/g,
random phase) is met at the encounter frequency ``w_e = w + k U`` (head) or ``w - k U`` (following; negative
when the ship overtakes the wave). In the ship's frame (x forward from midship, L the ship's length) the
elevation is eta(x, t) = sum a_k cos(d k_k x + w_e,k t + eps_k) with d = +1 from ahead, -1 from astern, and
the hull follows it quasi-statically (no vertical-plane dynamics), kappa = k L / 2:

* heave (mean elevation over the length): ``a sin(kappa) / kappa cos(Phi)``;
* pitch (bow up positive: the least-squares slope of the waterline, a uniform waterplane):
  ``-d a k 3 (sin kappa - kappa cos kappa) / kappa^3 sin(Phi)`` (the wave slope ``a k`` for long waves);
* the GM variation follows the elevation amidships against the ends (a crest amidships with troughs at the
  ends lifts the flared ends out: GM falls): ``h_lin(t) = -g_h sum a_k (1 - cos kappa_k) cos(Phi_k)``,
  saturated smoothly, ``h = 0.8 tanh(h_lin / 0.8)``, so that the restoring never vanishes (a real hull's
  waterplane change is bounded).

The peak wave frequency is the one whose encounter frequency is ``encounter_ratio * w0`` (2: the
principal parametric resonance). ``g_h`` (1/m) is set from a nominal growth rate sigma (1/s): for a
harmonic h of amplitude h_a at exactly 2 w0 the Mathieu equation grows at sigma = h_a w0 / 4 - zeta_eq w0
(first order in h_a), so h_a = 4 (sigma / w0 + zeta_eq) with zeta_eq = zeta + (4 / 3 pi) q phi_a at the
background roll amplitude phi_a = sqrt(2) std; h_a is taken as sqrt(2) times the standard deviation of h.
The realised growth of a narrow-band irregular h differs; the labels below are measured, not nominal.

**Beam waves** (:class:`BeamSea`): JONSWAP components at ``peak_ratio * w0``, roll moment per unit inertia
w0^2 k a (the wave slope times the restoring), scaled so that the linear roll response has the standard
deviation ``roll_std_rad`` (the quadratic damping makes the real one a little smaller).

**Onsets** (:class:`Onset`) switch the parametric excitation on at ``time_s`` over ``ramp_periods`` T0 (a raised
cosine): ``'gm'`` multiplies h by the ramp (the pitch does not change: the hardest case for a detector);
``'group'`` multiplies the whole longitudinal sea by ``pre_fraction + (1 - pre_fraction) ramp`` (a wave group
arrives: pitch and h grow together; before it the sea is below the Mathieu threshold). Without an onset there
is no GM variation (a non-parametric sea, with its pitch).

**Labels** (:func:`envelope`, :func:`labels`): the roll's amplitude is the modulus of the analytic signal of
the true roll (Hilbert transform over the whole simulated record, warm-up included), its envelope that
amplitude averaged over one natural period T0 (a centred moving average); the pre-onset level is the RMS of
the amplitude over the 10 T0 before the onset (sqrt(2) times the roll's standard deviation: a level a
Rayleigh envelope exceeds twice only 1.8 % of the time); the doubling time is the first time after the onset
at which the envelope reaches twice that level. The same waves are integrated again without GM variation
(the counterfactual): its doubling time says when the background alone would have doubled.

The IMU (:func:`simulate`) samples roll and pitch at ``rate_hz`` (optionally with timing jitter and dropped
samples), adds white Gaussian noise of ``noise_rad`` (0.5 deg by default) to each. The integrator's step is
T0 / 100; samples between steps are cubic Hermite interpolations with the exact rate.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, TypeVar

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError

if TYPE_CHECKING:
    from ..core.vessel import Vessel

_T = TypeVar('_T')

G = 9.81
HALF_DEG = math.radians(0.5)
H_MAX = 0.8              # |Delta GM / GM| saturates smoothly at 0.8 (tanh)
PRE_PERIODS = 10.0       # the pre-onset level: the RMS roll amplitude over [t_on - 10 T0, t_on)


def jonswap(omega: ArrayLike, hs: float, wp: float, gamma: float = 3.3) -> np.ndarray:
    """One-sided JONSWAP spectrum (m^2 s/rad) at ``omega`` rad/s for Hs (m) and peak ``wp`` (rad/s).

    Normalized numerically to m0 = Hs^2 / 16 (sigma 0.07 below the peak, 0.09 above). Written here again on
    purpose: the truth shares no code with the package's spectra.

    Parameters
    ----------
    omega : array_like
        Wave frequencies, rad/s (0 and below: 0).
    hs : float
        Significant wave height, m.
    wp : float
        Peak frequency, rad/s.
    gamma : float
        Peak enhancement factor (dimensionless).

    Returns
    -------
    numpy.ndarray
        Spectral density at ``omega``, m^2 s/rad (the shape of ``omega``).
    """
    def shape(w):
        w = np.asarray(w, dtype=float)
        with np.errstate(divide='ignore', over='ignore', invalid='ignore'):
            pm = np.where(w > 0, w ** -5.0 * np.exp(-1.25 * (w / wp) ** -4.0), 0.0)
        sig = np.where(w <= wp, 0.07, 0.09)
        return pm * gamma ** np.exp(-(w - wp) ** 2 / (2.0 * sig ** 2 * wp ** 2))
    grid = np.linspace(0.2 * wp, 8.0 * wp, 8000)
    vals = shape(grid)
    m0 = float(np.sum(0.5 * (vals[1:] + vals[:-1]) * np.diff(grid)))
    return hs ** 2 / 16.0 * shape(omega) / m0


@dataclass(frozen=True)
class RollShip:
    """The truth's ship: its roll in one degree of freedom and the length the waves act along.

    Natural roll period ``period_s`` (s, undamped), ``zeta`` (fraction of critical), ``q_per_rad`` =
    B44q / (I44 + A44) (1/rad), ``c3_per_rad2`` (the restoring C44 (phi + c3 phi^3)) and the waterline length
    ``length_m`` (m) the waves act along.

    Attributes
    ----------
    period_s : float
        Undamped natural roll period T0, s (>= 0.5).
    zeta : float
        Linear roll damping, fraction of critical (>= 0).
    q_per_rad : float
        Quadratic roll damping B44q / (I44 + A44), 1/rad (>= 0).
    c3_per_rad2 : float
        Cubic (hardening) restoring coefficient, 1/rad^2 (>= 0).
    length_m : float
        Waterline length, m (>= 1).

    Raises
    ------
    InputError
        On construction, for a field out of those ranges or not finite.
    """

    period_s: float = 20.0
    zeta: float = 0.03
    q_per_rad: float = 0.4
    c3_per_rad2: float = 3.0
    length_m: float = 250.0

    def __post_init__(self):
        for name, low in (('period_s', 0.5), ('length_m', 1.0)):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= low):
                raise InputError(f'{name} must be a finite number >= {low:g}, got {value!r}')
        for name in ('zeta', 'q_per_rad', 'c3_per_rad2'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise InputError(f'{name} must be a finite number >= 0, got {value!r}')

    @property
    def omega0(self) -> float:
        """The undamped natural roll frequency 2 pi / ``period_s``, rad/s."""
        return 2.0 * math.pi / self.period_s

    @classmethod
    def from_vessel(cls, vessel: Vessel, length_m: float | None = None, q_per_rad: float = 0.3,
                    c3_per_rad2: float = 2.0, extra_zeta: float = 0.0) -> RollShip:
        """The ship of a :class:`~rollyaw_ros.core.vessel.Vessel` (its data only).

        w0 the fixed point of w^2 = C44 / (I44 + A44(w)) (clamped to the table), zeta = B44(w0) / (2 sqrt(C44
        (I44 + A44))) plus ``extra_zeta``, the vessel's length unless ``length_m`` is given.

        Parameters
        ----------
        vessel : Vessel
            The vessel (C44 N m/rad, I44 kg m^2, its A44 and B44 table, length m).
        length_m : float or None
            Waterline length, m; None: the vessel's.
        q_per_rad : float
            Quadratic roll damping, 1/rad.
        c3_per_rad2 : float
            Cubic restoring coefficient, 1/rad^2.
        extra_zeta : float
            Linear damping added to the vessel's radiation damping, fraction of critical.

        Returns
        -------
        RollShip
            The truth's ship.
        """
        lo, hi = vessel.omega_range
        w = math.sqrt(vessel.C44 / vessel.I44)
        for _ in range(80):
            c = vessel.coefficients(np.atleast_1d(min(max(w, lo), hi)))
            w = math.sqrt(vessel.C44 / (vessel.I44 + float(c.A44[0])))
        c = vessel.coefficients(np.atleast_1d(min(max(w, lo), hi)))
        m44 = vessel.I44 + float(c.A44[0])
        zeta = float(c.B44[0]) / (2.0 * math.sqrt(vessel.C44 * m44)) + extra_zeta
        return cls(period_s=2.0 * math.pi / w, zeta=zeta, q_per_rad=q_per_rad, c3_per_rad2=c3_per_rad2,
                   length_m=float(length_m if length_m is not None else vessel.length))


@dataclass(frozen=True)
class LongitudinalSea:
    """Long-crested JONSWAP waves from ahead or astern, their peak met at a multiple of the ship's w0.

    From ahead (``heading='head'``) or astern (``'following'``) of significant height ``hs_m`` (m), met at
    ``speed_m_per_s``, whose peak is met at ``encounter_ratio`` times the ship's w0; ``gamma`` the peak
    enhancement (the larger, the narrower the band). ``components=1``: a regular wave of height ``hs_m`` met
    at exactly that frequency (the model basin's case).

    Attributes
    ----------
    hs_m : float
        Significant wave height (a regular wave's height), m.
    encounter_ratio : float
        The peak's encounter frequency over the ship's w0 (dimensionless; 2: principal parametric resonance).
    heading : str
        'head' or 'following'.
    speed_m_per_s : float
        Ship speed, m/s.
    gamma : float
        JONSWAP peak enhancement (dimensionless).
    components : int
        Wave components (1: a regular wave).
    """

    hs_m: float = 4.0
    encounter_ratio: float = 2.0
    heading: str = 'head'
    speed_m_per_s: float = 6.0
    gamma: float = 5.0
    components: int = 60

    def wave_peak(self, omega0: float) -> float:
        """The wave frequency (rad/s) met at ``encounter_ratio * omega0``.

        Head: w + w^2 U / g; following: w - w^2 U / g on the branch where the waves overtake the ship.

        Parameters
        ----------
        omega0 : float
            The ship's natural roll frequency, rad/s.

        Returns
        -------
        float
            The wave frequency, rad/s (the encounter frequency itself at zero speed).

        Raises
        ------
        InputError
            For a heading other than 'head' or 'following', a non-positive encounter frequency, a negative
            speed, or following waves too fast to be met at that frequency (above g / 4U).
        """
        we = self.encounter_ratio * omega0
        u = self.speed_m_per_s
        if self.heading not in ('head', 'following'):
            raise InputError(f"heading must be 'head' or 'following', got {self.heading!r}")
        if not (math.isfinite(we) and we > 0 and math.isfinite(u) and u >= 0):
            raise InputError('encounter_ratio must be > 0 and speed_m_per_s >= 0 (finite)')
        if u == 0:
            return we
        c = 4.0 * u * we / G
        if self.heading == 'head':
            return (math.sqrt(1.0 + c) - 1.0) * G / (2.0 * u)
        if c > 1.0:
            raise InputError(f'following waves cannot be met at {we:.4g} rad/s at {u:g} m/s (at most g / 4U = '
                             f'{G / (4.0 * u):.4g} rad/s): lower the speed')
        return (1.0 - math.sqrt(1.0 - c)) * G / (2.0 * u)


@dataclass(frozen=True)
class BeamSea:
    """Waves from the side: JONSWAP at ``peak_ratio`` times w0, scaled to a linear roll standard deviation.

    The standard deviation is ``roll_std_rad`` (rad).

    Attributes
    ----------
    roll_std_rad : float
        The linear roll response's standard deviation, rad.
    peak_ratio : float
        The peak frequency over the ship's w0 (dimensionless).
    gamma : float
        JONSWAP peak enhancement (dimensionless).
    components : int
        Wave components.
    """

    roll_std_rad: float = math.radians(1.5)
    peak_ratio: float = 1.0
    gamma: float = 3.3
    components: int = 60


@dataclass(frozen=True)
class Onset:
    """Parametric excitation switched on at ``time_s`` (s) over ``ramp_periods`` natural periods.

    Sized for a nominal growth of ``growth_per_period`` (sigma T0) of the roll envelope; ``kind`` 'gm' or
    'group' (see the module docstring).

    Attributes
    ----------
    time_s : float
        Start of the ramp, s.
    growth_per_period : float
        Nominal growth rate sigma T0 of the roll envelope per natural period (dimensionless).
    kind : str
        'gm' (the GM variation ramps up) or 'group' (the whole longitudinal sea ramps up).
    ramp_periods : float
        Length of the raised-cosine ramp, natural periods.
    pre_fraction : float
        A 'group' onset's longitudinal sea before it, a fraction of the full sea (dimensionless).
    """

    time_s: float
    growth_per_period: float = 0.4
    kind: str = 'gm'
    ramp_periods: float = 0.5
    pre_fraction: float = 0.1


@dataclass(frozen=True)
class Case:
    """One simulated situation: a ship, its seas and an optional parametric onset.

    A ship, its longitudinal and beam seas (either may be None) and an optional parametric onset (None: no GM
    variation at all).

    Attributes
    ----------
    ship : RollShip
        The ship.
    longitudinal : LongitudinalSea or None
        Waves from ahead or astern (pitch, heave and the GM variation); None: none.
    beam : BeamSea or None
        Waves from the side (the direct roll); None: none.
    onset : Onset or None
        The parametric excitation's onset; None: no GM variation.
    name : str
        A label.
    """

    ship: RollShip = field(default_factory=RollShip)
    longitudinal: LongitudinalSea | None = None
    beam: BeamSea | None = None
    onset: Onset | None = None
    name: str = ''


@dataclass
class Record:
    """The IMU record of ``runs`` realizations and the truth's labels (SI: s, rad).

    ``t`` (S,) sample times; ``roll``, ``pitch`` (S, N) measured; ``roll_true``, ``pitch_true``, ``heave_m``,
    ``gm_variation`` (Delta GM / GM) (S, N) noise-free; per run (N,): ``pre_level_rad`` (the envelope's
    pre-onset level), ``doubling_s`` (the time the envelope reaches twice it; NaN if never or no onset),
    ``background_doubling_s`` (the same for the counterfactual: the same waves without GM variation; a
    doubling the background alone would have made), ``peak_envelope_rad`` (after the onset, or over the
    record). ``info``: the case's derived numbers.

    Attributes
    ----------
    t : numpy.ndarray
        (S,) sample times, s.
    roll, pitch : numpy.ndarray
        (S, N) measured roll and pitch, rad.
    roll_true, pitch_true : numpy.ndarray
        (S, N) noise-free roll and pitch, rad.
    heave_m : numpy.ndarray
        (S, N) heave, m.
    gm_variation : numpy.ndarray
        (S, N) Delta GM / GM (dimensionless).
    onset_s : float
        The onset's time, s (NaN: no onset).
    pre_level_rad : numpy.ndarray
        (N,) the envelope's pre-onset level, rad.
    doubling_s : numpy.ndarray
        (N,) the time the envelope reaches twice it, s (NaN if never or no onset).
    background_doubling_s : numpy.ndarray
        (N,) the same for the counterfactual without GM variation, s.
    peak_envelope_rad : numpy.ndarray
        (N,) the largest envelope after the onset, or over the record, rad.
    info : dict
        The case's derived numbers (``omega0_rad_per_s``, ``period_s``, ``gm_gain_per_m``, ``gm_variation_std``,
        ``roll_std_rad``, ``pitch_std_rad``, ``wave_peak_rad_per_s``, ``integration_step_s``).
    """

    t: np.ndarray
    roll: np.ndarray
    pitch: np.ndarray
    roll_true: np.ndarray
    pitch_true: np.ndarray
    heave_m: np.ndarray
    gm_variation: np.ndarray
    onset_s: float
    pre_level_rad: np.ndarray
    doubling_s: np.ndarray
    background_doubling_s: np.ndarray
    peak_envelope_rad: np.ndarray
    info: dict


def _bounded(h):
    """Delta GM / GM saturated smoothly at +-H_MAX (tanh): the restoring never vanishes or reverses."""
    return H_MAX * np.tanh(h / H_MAX)


def _smooth_ramp(x):
    x = np.clip(x, 0.0, 1.0)
    return 0.5 - 0.5 * np.cos(math.pi * x)


class _Waves:
    """The components of one realization set of a case: frequencies, amplitudes, phases per run."""

    def __init__(self, case, runs, rng):
        ship = case.ship
        w0 = ship.omega0
        self.w0 = w0
        self.long = None
        self.beam = None
        if case.longitudinal is not None:
            sea = case.longitudinal
            wp = sea.wave_peak(w0)
            if sea.components == 1:                       # a regular wave of height Hs at the peak
                w = np.full((runs, 1), wp)
                a = np.full((runs, 1), 0.5 * sea.hs_m)
            else:
                edges = np.linspace(0.6 * wp, 2.2 * wp, sea.components + 1)
                dw = edges[1] - edges[0]
                w = edges[:-1] + dw * rng.uniform(0.0, 1.0, (runs, sea.components))
                a = np.sqrt(2.0 * jonswap(w, sea.hs_m, wp, sea.gamma) * dw)
            k = w * w / G
            d = 1.0 if sea.heading == 'head' else -1.0
            we = w + d * k * sea.speed_m_per_s
            kappa = 0.5 * k * ship.length_m
            with np.errstate(invalid='ignore', divide='ignore'):
                heave = np.where(kappa > 1e-6, np.sin(kappa) / kappa, 1.0)
                slope = np.where(kappa > 1e-3, 3.0 * (np.sin(kappa) - kappa * np.cos(kappa)) / kappa ** 3,
                                 1.0 - kappa ** 2 / 10.0)
            eps = rng.uniform(-math.pi, math.pi, w.shape)
            self.long = dict(w=w, we=we, a=a, eps=eps, heave=a * heave, pitch=-d * a * k * slope,
                             gm=a * (1.0 - np.cos(kappa)), wave_peak=wp)
        if case.beam is not None:
            sea = case.beam
            wp = sea.peak_ratio * w0
            edges = np.linspace(0.5 * wp, 2.5 * wp, sea.components + 1)
            dw = edges[1] - edges[0]
            w = edges[:-1] + dw * rng.uniform(0.0, 1.0, (runs, sea.components))
            a = np.sqrt(2.0 * jonswap(w, 1.0, wp, sea.gamma) * dw)
            moment = w0 * w0 * (w * w / G) * a
            resp = moment / np.abs(w0 * w0 - w * w + 2j * ship.zeta * w0 * w)
            std = np.sqrt(0.5 * np.sum(resp ** 2, axis=1, keepdims=True))
            scale = sea.roll_std_rad / np.maximum(std, 1e-300)
            self.beam = dict(w=w, b=moment * scale, eps=rng.uniform(-math.pi, math.pi, w.shape))

    @staticmethod
    def _sum(t, w, amp, eps, chunk=4096):
        """sum_k amp[n, k] cos(w[n, k] t + eps[n, k]) at times t (M,) -> (M, N)."""
        out = np.empty((t.size, w.shape[0]))
        for i in range(0, t.size, chunk):
            tt = t[i:i + chunk, None, None]
            out[i:i + chunk] = np.sum(amp[None] * np.cos(w[None] * tt + eps[None]), axis=2)
        return out

    def longitudinal(self, t, name):
        """(M, N) heave (m), pitch (rad) or the GM elevation (m) of the longitudinal sea at times t."""
        if self.long is None:
            return np.zeros((t.size, 1))
        lg = self.long
        if name == 'pitch':       # the pitch is in quadrature with the elevation: sin(Phi) = cos(Phi - pi/2)
            return self._sum(t, lg['we'], lg['pitch'], lg['eps'] - 0.5 * math.pi)
        return self._sum(t, lg['we'], lg[name], lg['eps'])

    def moment(self, t):
        if self.beam is None:
            return np.zeros((t.size, 1))
        bm = self.beam
        return self._sum(t, bm['w'], bm['b'], bm['eps'])


def _schedule(case, t):
    """(longitudinal sea factor, GM factor) at times t (M,)."""
    on = case.onset
    if on is None:
        return np.ones_like(t), np.zeros_like(t)
    ramp = _smooth_ramp((t - on.time_s) / max(on.ramp_periods * case.ship.period_s, 1e-9))
    if on.kind == 'gm':
        return np.ones_like(t), ramp
    if on.kind == 'group':
        return on.pre_fraction + (1.0 - on.pre_fraction) * ramp, np.ones_like(t)
    raise InputError(f"onset kind must be 'gm' or 'group', got {on.kind!r}")


def gm_gain(case: Case, waves: _Waves) -> float:
    """g_h (1/m): the GM variation per m of the 'GM elevation' that gives the onset's nominal growth.

    Parameters
    ----------
    case : Case
        The case (its onset's nominal growth, its ship's damping and its beam sea's roll).
    waves : _Waves
        The case's wave components.

    Returns
    -------
    float
        g_h, 1/m (0 without an onset or a longitudinal sea).
    """
    on, ship = case.onset, case.ship
    if on is None or waves.long is None:
        return 0.0
    std_eta = math.sqrt(float(np.mean(0.5 * np.sum(waves.long['gm'] ** 2, axis=1))))
    phi_a = math.sqrt(2.0) * (case.beam.roll_std_rad if case.beam is not None else 0.0)
    zeta_eq = ship.zeta + 4.0 / (3.0 * math.pi) * ship.q_per_rad * phi_a
    h_a = 4.0 * (on.growth_per_period / ship.period_s / ship.omega0 + zeta_eq)
    return h_a / (math.sqrt(2.0) * max(std_eta, 1e-300))


def envelope(t: np.ndarray, roll: np.ndarray, period_s: float) -> tuple[np.ndarray, np.ndarray]:
    """(envelope, amplitude) (M, N) rad on a uniform grid ``t`` (M,).

    The amplitude is |analytic signal| of ``roll`` (M, N) about its mean, the envelope that amplitude averaged
    over one ``period_s`` (a centred moving average, shorter at the ends).

    Parameters
    ----------
    t : numpy.ndarray
        (M,) uniform sample times, s.
    roll : numpy.ndarray
        (M, N) roll, rad.
    period_s : float
        The averaging length (the natural roll period), s.

    Returns
    -------
    envelope : numpy.ndarray
        (M, N) the averaged amplitude, rad.
    amplitude : numpy.ndarray
        (M, N) the analytic signal's modulus, rad.
    """
    dt = float(t[1] - t[0])
    n = roll.shape[0]
    pad = 1 << int(math.ceil(math.log2(2 * n)))      # zero padding: no wrap-around of a growing record's end
    from scipy.signal import hilbert  # here, not at import: scipy.signal costs every `rollyaw` command
    amp = np.abs(hilbert(roll - roll.mean(axis=0), N=pad, axis=0)[:n])
    half = max(1, int(round(0.5 * period_s / dt)))
    c = np.concatenate([np.zeros((1, amp.shape[1])), np.cumsum(amp, axis=0)])
    idx = np.arange(t.size)
    lo, hi = np.maximum(idx - half, 0), np.minimum(idx + half + 1, t.size)
    return (c[hi] - c[lo]) / (hi - lo)[:, None], amp


def labels(t: np.ndarray, env: np.ndarray, amp: np.ndarray, onset_s: float | None,
           period_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(pre-onset level (N,), doubling time (N,), peak envelope after the onset (N,)).

    From the envelope ``env`` and the analytic signal's amplitude ``amp`` on ``t``: the level is the RMS of
    ``amp`` over the ``PRE_PERIODS`` natural periods before the onset (sqrt(2) times the roll's standard
    deviation there).

    Parameters
    ----------
    t : numpy.ndarray
        (M,) sample times, s.
    env, amp : numpy.ndarray
        (M, N) envelope and amplitude of :func:`envelope`, rad.
    onset_s : float or None
        The onset's time, s; None or NaN: no onset.
    period_s : float
        The natural roll period, s.

    Returns
    -------
    level : numpy.ndarray
        (N,) pre-onset level, rad (NaN without an onset).
    doubling : numpy.ndarray
        (N,) first time after the onset the envelope reaches twice the level, s (NaN: never, or no onset).
    peak : numpy.ndarray
        (N,) largest envelope after the onset (over the record without one), rad.
    """
    if onset_s is None or not math.isfinite(onset_s):
        return np.full(env.shape[1], np.nan), np.full(env.shape[1], np.nan), env.max(axis=0)
    pre = (t >= onset_s - PRE_PERIODS * period_s) & (t < onset_s)
    level = np.sqrt(np.mean(amp[pre] ** 2, axis=0))
    after = t >= onset_s
    above = (env >= 2.0 * level) & after[:, None]
    first = np.argmax(above, axis=0)
    doubling = np.where(above.any(axis=0), t[first], np.nan)
    return level, doubling, env[after].max(axis=0)


def simulate(case: Case, duration_s: float, rate_hz: float, runs: int, rng: np.random.Generator,
             noise_rad: float = HALF_DEG, pitch_noise_rad: float | None = None, jitter: float = 0.0,
             dropout: float = 0.0, warmup_periods: float = 20.0) -> Record:
    """``runs`` realizations of ``case`` sampled at ``rate_hz`` for ``duration_s`` s (times from 0).

    See the module docstring. ``jitter`` (a fraction of the sample period, uniform +-) and ``dropout`` (a
    probability per sample) make the timing irregular (the same sample times for every run).

    Parameters
    ----------
    case : Case
        The ship, seas and onset.
    duration_s : float
        Record length, s (> 0).
    rate_hz : float
        IMU sample rate, Hz (> 0).
    runs : int
        Realizations (independent wave phases and frequencies).
    rng : numpy.random.Generator
        The waves', timing's and noise's random generator.
    noise_rad : float
        Roll noise standard deviation, rad.
    pitch_noise_rad : float or None
        Pitch noise standard deviation, rad; None: ``noise_rad``.
    jitter : float
        Timing jitter, a fraction of the sample period (uniform +-).
    dropout : float
        Probability that a sample is dropped.
    warmup_periods : float
        Integration before time 0, natural periods (not sampled; in the envelope's Hilbert transform).

    Returns
    -------
    Record
        The IMU record (s, rad) and the truth's labels.

    Raises
    ------
    InputError
        For a non-finite or non-positive duration or rate, a bad onset kind or heading, or a roll beyond
        1.2 rad (69 deg), where the truth leaves its range.
    """
    ship = case.ship
    w0 = ship.omega0
    if not (math.isfinite(duration_s) and duration_s > 0 and math.isfinite(rate_hz) and rate_hz > 0):
        raise InputError('duration_s and rate_hz must be finite and > 0')
    pitch_noise_rad = noise_rad if pitch_noise_rad is None else pitch_noise_rad
    waves = _Waves(case, runs, rng)
    gain = gm_gain(case, waves)
    dt = ship.period_s / 100.0
    t0 = -warmup_periods * ship.period_s
    n = int(math.ceil((duration_s - t0) / dt)) + 1
    grid = t0 + dt * np.arange(n)
    half = t0 + 0.5 * dt * np.arange(2 * n - 1)
    sea_f, gm_f = _schedule(case, half)
    force = waves.moment(half)
    h = _bounded(-gain * waves.longitudinal(half, 'gm') * (sea_f * gm_f)[:, None]) if gain > 0 else \
        np.zeros((half.size, 1))
    force = np.broadcast_to(force, (half.size, runs))
    h = np.broadcast_to(h, (half.size, runs))
    cf = case.onset is not None and gain > 0          # the counterfactual: the same waves without GM variation
    if cf:
        force = np.concatenate([force, force], axis=1)
        h = np.concatenate([h, np.zeros_like(h)], axis=1)
    cols = force.shape[1]
    z, q, c3, w2 = ship.zeta, ship.q_per_rad, ship.c3_per_rad2, w0 * w0

    def acc(x, v, m, hh):
        return m - 2.0 * z * w0 * v - q * np.abs(v) * v - w2 * (1.0 + hh) * (x + c3 * x * x * x)

    phi = np.empty((n, cols))
    rate = np.empty((n, cols))
    x, v = np.zeros(cols), np.zeros(cols)
    phi[0], rate[0] = x, v
    for i in range(n - 1):
        m0, m1, m2 = force[2 * i], force[2 * i + 1], force[2 * i + 2]
        h0, h1, h2 = h[2 * i], h[2 * i + 1], h[2 * i + 2]
        k1x, k1v = v, acc(x, v, m0, h0)
        k2x, k2v = v + 0.5 * dt * k1v, acc(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v, m1, h1)
        k3x, k3v = v + 0.5 * dt * k2v, acc(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v, m1, h1)
        k4x, k4v = v + dt * k3v, acc(x + dt * k3x, v + dt * k3v, m2, h2)
        x = x + dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
        v = v + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
        phi[i + 1], rate[i + 1] = x, v
    if not np.all(np.isfinite(phi)) or np.abs(phi).max() > 1.2:
        raise InputError('the parametric-roll truth left its range (|roll| > 69 deg): lower the growth, raise '
                         'the damping or c3')
    env, amp = envelope(grid, phi, ship.period_s)
    onset_s = case.onset.time_s if case.onset is not None else math.nan
    keep = grid >= -1e-9
    level, doubling, peak = labels(grid[keep], env[keep, :runs], amp[keep, :runs],
                                   onset_s if case.onset is not None else None, ship.period_s)
    background = np.full(runs, np.nan)
    if cf:
        after = grid[keep] >= onset_s
        above = (env[keep, runs:] >= 2.0 * level) & after[:, None]
        background = np.where(above.any(axis=0), grid[keep][np.argmax(above, axis=0)], np.nan)
        phi, rate = phi[:, :runs], rate[:, :runs]
    # the IMU's sample times
    count = int(math.floor(duration_s * rate_hz + 1e-9)) + 1
    ts = np.arange(count) / rate_hz
    if jitter > 0:
        ts = ts + jitter / rate_hz * rng.uniform(-1.0, 1.0, count)
        ts = np.sort(np.clip(ts, 0.0, duration_s))
    if dropout > 0:
        ts = ts[rng.uniform(0.0, 1.0, ts.size) >= dropout]
    # cubic Hermite interpolation of the integrated roll at the sample times
    j = np.clip(((ts - t0) / dt).astype(int), 0, n - 2)
    s = ((ts - t0) / dt - j)[:, None]
    h00, h10, h01, h11 = 2 * s ** 3 - 3 * s ** 2 + 1, s ** 3 - 2 * s ** 2 + s, -2 * s ** 3 + 3 * s ** 2, s ** 3 - s ** 2
    roll_true = h00 * phi[j] + h10 * dt * rate[j] + h01 * phi[j + 1] + h11 * dt * rate[j + 1]
    sea_s, gm_s = _schedule(case, ts)
    pitch_true = np.broadcast_to(waves.longitudinal(ts, 'pitch') * sea_s[:, None], roll_true.shape).copy()
    heave = np.broadcast_to(waves.longitudinal(ts, 'heave') * sea_s[:, None], roll_true.shape).copy()
    gmv = np.broadcast_to(_bounded(-gain * waves.longitudinal(ts, 'gm') * (sea_s * gm_s)[:, None]),
                          roll_true.shape).copy()
    roll = roll_true + noise_rad * rng.standard_normal(roll_true.shape)
    pitch = pitch_true + pitch_noise_rad * rng.standard_normal(roll_true.shape)
    info = {'omega0_rad_per_s': w0, 'period_s': ship.period_s, 'gm_gain_per_m': gain,
            'gm_variation_std': float(np.std(gmv[ts >= (onset_s if math.isfinite(onset_s) else 0.0)]))
            if gain > 0 else 0.0,
            'roll_std_rad': float(np.std(roll_true)), 'pitch_std_rad': float(np.std(pitch_true)),
            'wave_peak_rad_per_s': waves.long['wave_peak'] if waves.long is not None else math.nan,
            'integration_step_s': dt}
    return Record(t=ts, roll=roll, pitch=pitch, roll_true=roll_true, pitch_true=pitch_true, heave_m=heave,
                  gm_variation=gmv, onset_s=onset_s, pre_level_rad=level, doubling_s=doubling,
                  background_doubling_s=background, peak_envelope_rad=peak, info=info)


def pitch_only(sea: LongitudinalSea, length_m: float, omega0: float, t: ArrayLike, runs: int,
               rng: np.random.Generator, noise_rad: float = HALF_DEG) -> tuple[np.ndarray, np.ndarray]:
    """(true pitch, measured pitch) (M, N) rad of a longitudinal ``sea``, to go with another truth's roll.

    Met by a ship of ``length_m`` whose roll natural frequency is ``omega0`` (the peak met at
    ``sea.encounter_ratio * omega0``), at times ``t``: the pitch to go with another truth's roll (e.g.
    :mod:`.rk4_truth`, which has none).

    Parameters
    ----------
    sea : LongitudinalSea
        Waves from ahead or astern.
    length_m : float
        The ship's waterline length, m.
    omega0 : float
        The ship's natural roll frequency, rad/s.
    t : array_like
        (M,) sample times, s.
    runs : int
        Realizations N.
    rng : numpy.random.Generator
        The waves' and noise's random generator.
    noise_rad : float
        Pitch noise standard deviation, rad.

    Returns
    -------
    true : numpy.ndarray
        (M, N) noise-free pitch, rad (bow up positive).
    measured : numpy.ndarray
        (M, N) with the noise, rad.
    """
    ship = RollShip(period_s=2.0 * math.pi / omega0, length_m=length_m)
    waves = _Waves(Case(ship=ship, longitudinal=sea), runs, rng)
    true = waves.longitudinal(np.asarray(t, dtype=float), 'pitch')
    return true, true + noise_rad * rng.standard_normal(true.shape)


def with_changes(obj: _T, **kw: object) -> _T:
    """A copy of the frozen dataclass ``obj`` with the fields ``kw`` changed (:func:`dataclasses.replace`).

    Parameters
    ----------
    obj : dataclass instance
        A :class:`RollShip`, :class:`LongitudinalSea`, :class:`BeamSea`, :class:`Onset` or :class:`Case`.
    **kw : object
        New field values, in the fields' units.

    Returns
    -------
    dataclass instance
        The copy (validated again where the class validates).
    """
    return replace(obj, **kw)
