"""Equivalent linear roll damping of a vessel with quadratic viscous roll damping, at a sea state (SPEC §10).

The roll moment ``B44q |X4'| X4'`` is replaced by a linear ``dB44 X4'`` that dissipates the same energy:

* regular wave (harmonic linearization, the Fourier fundamental of the quadratic moment for
  X4 = X4a cos(w t)): dB44 = (8 / 3 pi) w X4a B44q, with X4a = D |Z4c(w; B44 + dB44)|;
* irregular sea (stochastic linearization for a Gaussian roll rate of standard deviation s_v, Roberts &
  Spanos 2003): dB44 = sqrt(8 / pi) s_v B44q, with s_v^2 = int w^2 |Z4c(w; B44 + dB44)|^2 S(w) dw over the
  vessel's table (energy outside it is reported by :mod:`rollyaw_ros.core.statistics`).

Each is a fixed point x = h(x) in x = X4a or s_v. h(0) is the linear response (no quadratic damping) and
h is bounded: |Z4c| = |num4| / |det0 + i w dB44 h22| is largest at the dB44 >= 0 nearest to a zero of the
denominator, which gives h <= x_max in closed form, so every root lies in [0, x_max] and g(x) = h(x) - x
is >= 0 at 0 and < 0 at x_max. g is scanned on a geometric grid for every sign change (|Z4c| can first rise
with damping where the table's damping matrix is indefinite, so more than one root is possible), each change is
refined
by the Illinois (modified regula falsi) method, batched over sea states, to |dx| <= 1e-10 x + 1e-15, and the
largest root is used (the one a fixed-point iteration from above converges to; its count is reported).

:func:`equivalent_vessel` is the one entry point: the node, the CLI and the filter take the returned vessel
(the table's ``B44_visc`` column plus dB44 at every row, no quadratic term left) for the RAO, natural
frequencies, group classification and the filter's model at that sea state.
"""
from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .response_spectra import DEFAULT_POINTS, RollYawResponse, SpectralGrid
from .seastate import RegularWave, SpectralSea, TabulatedSpectrum, is_spectral
from .vessel import Vessel, damping_warnings

HARMONIC_FACTOR = 8.0 / (3.0 * math.pi)
STOCHASTIC_FACTOR = math.sqrt(8.0 / math.pi)
SCAN_POINTS = 60          # geometric scan of (0, x_hi]: 1e-6 x_hi to x_hi, a factor 1.26 per step
XTOL_REL, XTOL_ABS = 1e-10, 1e-15
MAX_ITER = 200


@dataclass(frozen=True)
class Linearization:
    """How a vessel's quadratic roll damping was linearized at one sea state (SI).

    Attributes
    ----------
    kind : str
        'harmonic' (regular wave), 'stochastic' (spectral sea) or 'none' (no quadratic damping).
    sea : object
        The sea state it was linearized at (:mod:`rollyaw_ros.core.seastate`).
    B44q : float
        The quadratic roll damping, N m s^2.
    B44_eq : float
        The added linear damping dB44, kg m^2/s.
    value : float
        The fixed point: roll amplitude X4a (rad, single amplitude) or roll-rate std s_v (rad/s).
    linear_value : float
        The same without the quadratic damping.
    bracket : tuple
        The sign-change interval (low, high) the root was refined in, unit of ``value``.
    iterations : int
        Illinois steps.
    scan_evaluations : int
        Evaluations of the scan.
    roots : int
        Number of sign changes found.
    converged : bool
        True when the bracket is within tolerance.
    residual : float
        h(x) - x at the result, unit of ``value``.
    """

    kind: str
    sea: object
    B44q: float
    B44_eq: float
    value: float
    linear_value: float
    bracket: tuple
    iterations: int
    scan_evaluations: int
    roots: int
    converged: bool
    residual: float

    @property
    def value_name(self) -> str:
        """The name with unit of ``value``: 'roll_amplitude_rad', 'roll_rate_std_rad_per_s' or 'none'."""
        return {'harmonic': 'roll_amplitude_rad', 'stochastic': 'roll_rate_std_rad_per_s'}.get(self.kind, 'none')

    def as_dict(self) -> dict[str, object]:
        """Named values with units, the form the CLI and the node report."""
        return {'linearization': self.kind, 'B44q_N_m_s2': self.B44q, 'B44_eq_kg_m2_per_s': self.B44_eq,
                f'fixed_point_{self.value_name}': self.value, f'linear_{self.value_name}': self.linear_value,
                'bracket_low': self.bracket[0], 'bracket_high': self.bracket[1], 'iterations': self.iterations,
                'scan_evaluations': self.scan_evaluations, 'fixed_points_found': self.roots,
                'converged': self.converged, 'residual': self.residual}


def illinois(g: Callable[[np.ndarray], np.ndarray], lo: ArrayLike, hi: ArrayLike, glo: ArrayLike, ghi: ArrayLike,
             xtol_rel: float = XTOL_REL, xtol_abs: float = XTOL_ABS,
             maxiter: int = MAX_ITER) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Roots of g in the brackets [lo, hi], batched, by Illinois' modified regula falsi.

    Illinois keeps a bracket at every step and converges superlinearly; a bracket whose width is within
    xtol_rel * |x| + xtol_abs, or a point with g exactly 0, has converged.

    Parameters
    ----------
    g : callable
        Takes an array of points (one per bracket) and returns g there.
    lo, hi : array_like
        The brackets, with g(lo) >= 0 >= g(hi); any unit x has.
    glo, ghi : array_like
        g at ``lo`` and ``hi``.
    xtol_rel, xtol_abs : float
        Relative and absolute (unit of x) bracket tolerances.
    maxiter : int
        Most steps.

    Returns
    -------
    x : numpy.ndarray
        The roots, unit of ``lo``.
    iterations : numpy.ndarray
        Steps taken per bracket.
    converged : numpy.ndarray
        Boolean per bracket.
    """
    a, b = np.array(lo, dtype=float), np.array(hi, dtype=float)
    fa, fb = np.array(glo, dtype=float), np.array(ghi, dtype=float)
    its = np.zeros(a.shape, dtype=int)
    done = (fa == 0) | (fb == 0) | (np.abs(b - a) <= xtol_rel * np.maximum(np.abs(a), np.abs(b)) + xtol_abs)
    x = np.where(fb == 0, b, a)
    for _ in range(maxiter):
        if np.all(done):
            break
        active = ~done
        with np.errstate(invalid='ignore', divide='ignore'):
            c = b - fb * (b - a) / (fb - fa)
        bad = ~np.isfinite(c) | (c <= np.minimum(a, b)) | (c >= np.maximum(a, b))
        c = np.where(bad, 0.5 * (a + b), c)
        fc = np.where(active, g(np.where(active, c, x)), 0.0)
        its += active
        switch = active & (fc * fb < 0)
        keep = active & ~switch
        a = np.where(switch, b, a)
        fa = np.where(switch, fb, np.where(keep, 0.5 * fa, fa))
        b = np.where(active, c, b)
        fb = np.where(active, fc, fb)
        x = np.where(active, c, x)
        done = done | (active & ((fc == 0) | (np.abs(b - a) <= xtol_rel * np.maximum(np.abs(a), np.abs(b))
                                                + xtol_abs)))
    return x, its, done


@functools.lru_cache(maxsize=8)
def _scan_fractions(scan_points):
    """0 and ``scan_points`` fractions geometric from 1e-6 to 1 (read only: shared by every call)."""
    frac = np.concatenate([[0.0], np.geomspace(1e-6, 1.0, scan_points)])
    frac.flags.writeable = False
    return frac


def solve_fixed_points(h: Callable[[np.ndarray], np.ndarray], x_lin: ArrayLike, x_max: ArrayLike | None = None,
                       scan_points: int = SCAN_POINTS, scan_at_once: bool = False) -> dict[str, np.ndarray]:
    """The largest root of g(x) = h(x) - x on [0, x_hi] for each of K problems (arrays of shape (K,)).

    Parameters
    ----------
    h : callable
        Maps an array of K points to K values (with ``scan_at_once``, also (K, S) points to (K, S) values).
    x_lin : array_like
        h(0), (K,), any unit x has (rad or rad/s here).
    x_max : array_like, optional
        An upper bound of h: then every root lies in [0, x_max] and x_hi = x_max; without it x_hi doubles from
        x_lin until g(x_hi) < 0.
    scan_points : int
        Points of the geometric scan of (0, x_hi] for sign changes.
    scan_at_once : bool
        Evaluate the scan in one call of ``h`` on (K, scan_points - 1) points instead of one call per point (the
        same numbers; for an ``h`` that broadcasts, e.g. the harmonic linearization's: half its cost per new
        frequency, measured in docs/node.md).

    Returns
    -------
    dict of str to numpy.ndarray
        (K,) arrays: ``x``, ``lo``, ``hi`` (the final sign-change bracket), ``iterations``,
        ``scan_evaluations``, ``roots``, ``converged``, ``residual``.
    """
    x_lin = np.asarray(x_lin, dtype=float)
    k = x_lin.shape
    zero = x_lin <= 0
    hi = np.where(zero, 1.0, x_lin)
    if x_max is not None:
        hi = np.where(zero, 1.0, np.maximum(hi, np.asarray(x_max, dtype=float)) * (1.0 + 1e-9) + XTOL_ABS)
    ghi = h(hi) - hi
    evals = np.ones(k, dtype=int)
    for _ in range(200):
        grow = (ghi > 0) & ~zero
        if not np.any(grow):
            break
        hi = np.where(grow, 2.0 * hi, hi)
        ghi = np.where(grow, h(hi) - hi, ghi)
        evals += grow
    # Scan (0, hi] geometrically for every sign change of g; g(0) = x_lin >= 0.
    frac = _scan_fractions(scan_points)
    xs = hi[..., None] * frac
    gs = np.empty(k + (frac.size,))
    gs[..., 0] = x_lin
    if scan_at_once:
        gs[..., 1:-1] = h(xs[..., 1:-1]) - xs[..., 1:-1]
    else:
        for j in range(1, frac.size - 1):
            gs[..., j] = h(xs[..., j]) - xs[..., j]
    gs[..., -1] = ghi
    evals += scan_points - 1
    change = (gs[..., :-1] > 0) & (gs[..., 1:] <= 0)
    roots = np.sum(change, axis=-1) + np.sum((gs[..., :-1] < 0) & (gs[..., 1:] >= 0), axis=-1)
    last = frac.size - 2 - np.argmax(change[..., ::-1], axis=-1)      # the largest + -> - change
    idx = np.expand_dims(last, -1)
    lo_x = np.take_along_axis(xs, idx, -1)[..., 0]
    hi_x = np.take_along_axis(xs, idx + 1, -1)[..., 0]
    lo_g = np.take_along_axis(gs, idx, -1)[..., 0]
    hi_g = np.take_along_axis(gs, idx + 1, -1)[..., 0]
    x, its, conv = illinois(lambda p: h(p) - p, lo_x, hi_x, lo_g, hi_g)
    x = np.where(zero, 0.0, x)
    resid = np.where(zero, 0.0, h(x) - x)
    return {'x': x, 'lo': np.where(zero, 0.0, lo_x), 'hi': np.where(zero, 0.0, hi_x),
            'iterations': np.where(zero, 0, its), 'scan_evaluations': np.where(zero, 0, evals),
            'roots': np.where(zero, 0, roots), 'converged': conv | zero, 'residual': resid}


def quadratic_coefficient(vessel: Vessel) -> float:
    """B44q of the vessel, 0 when it has no quadratic viscous roll damping.

    Parameters
    ----------
    vessel : Vessel
        The vessel.

    Returns
    -------
    float
        B44q, N m s^2.
    """
    return float(vessel.viscous.B44q) if vessel.viscous is not None else 0.0


def harmonic_fixed_point(vessel: Vessel, wave: RegularWave) -> tuple[dict[str, object], float, float]:
    """The harmonic-linearization fixed point at a :class:`~rollyaw_ros.core.seastate.RegularWave`.

    Parameters
    ----------
    vessel : Vessel
        The vessel with its quadratic roll damping.
    wave : RegularWave
        The wave; its frequency must lie inside the table.

    Returns
    -------
    fixed_point : dict
        The scalars of :func:`solve_fixed_points` for the roll amplitude X4a, rad.
    x_lin : float
        The roll amplitude without the quadratic damping, rad.
    gain : float
        dB44 per rad of roll amplitude, (8 / 3 pi) w B44q, kg m^2/s per rad.
    """
    resp = RollYawResponse.from_coefficients(vessel.coefficients(np.atleast_1d(wave.omega)))
    b44q = quadratic_coefficient(vessel)
    k = HARMONIC_FACTOR * wave.omega * b44q
    d = wave.amplitude

    def h(x):                           # (1,) or (1, S) roll amplitudes -> the same shape
        return d * np.abs(resp.roll(k * np.asarray(x, dtype=float)))

    x_lin = h(np.zeros(1))
    bound = d * np.abs(resp.num4) / resp.min_denominator()
    out = solve_fixed_points(h, x_lin, x_max=bound, scan_at_once=True)
    return {key: val[0] for key, val in out.items()}, x_lin[0], k


def stochastic_fixed_points(vessel: Vessel, seas: Sequence[SpectralSea | TabulatedSpectrum],
                            grid: SpectralGrid | None = None, response: RollYawResponse | None = None,
                            rate_omega: ArrayLike | None = None) -> tuple[dict[str, np.ndarray], np.ndarray, float]:
    """Stochastic-linearization fixed points for K spectral seas on a common grid.

    Parameters
    ----------
    vessel : Vessel
        The vessel with its quadratic roll damping.
    seas : sequence of SpectralSea or TabulatedSpectrum
        The K seas.
    grid : SpectralGrid, optional
        The integration grid; default :data:`~rollyaw_ros.core.response_spectra.DEFAULT_POINTS` over the table.
    response : RollYawResponse, optional
        The response on the grid's wave frequencies, replacing the zero-speed beam-sea one: the ship underway
        (:mod:`rollyaw_ros.core.underway`).
    rate_omega : array_like, optional
        The frequency of the roll motion at each grid frequency, rad/s (underway: the encounter frequency).

    Returns
    -------
    fixed_points : dict of str to numpy.ndarray
        :func:`solve_fixed_points` for the roll-rate std s_v, (K,) arrays, rad/s.
    x_lin : numpy.ndarray
        s_v without the quadratic damping, (K,), rad/s.
    gain : float
        dB44 per rad/s of s_v, sqrt(8 / pi) B44q, kg m^2.
    """
    grid = grid or SpectralGrid.over(vessel, DEFAULT_POINTS)
    resp = RollYawResponse.from_coefficients(vessel.coefficients(grid.omega)) if response is None else response
    spectra = np.stack([sea.spectrum(grid.omega) for sea in seas])            # (K, N)
    w2s = spectra * (grid.weights * (grid.omega if rate_omega is None else np.asarray(rate_omega, float)) ** 2)
    c = STOCHASTIC_FACTOR * quadratic_coefficient(vessel)

    def h(sigma):
        sigma = np.asarray(sigma, dtype=float)
        z = resp.roll(c * sigma[:, None])
        return np.sqrt(np.einsum('kn,kn->k', np.abs(z) ** 2, w2s))

    x_lin = h(np.zeros(len(seas)))
    bound = np.sqrt(w2s @ (np.abs(resp.num4) / resp.min_denominator()) ** 2)
    out = solve_fixed_points(h, x_lin, x_max=bound)
    return out, x_lin, c


def _linearized_vessel(vessel, b44_eq, info):
    table = dict(vessel.table)
    table['B44_visc'] = vessel.table['B44_visc'] + b44_eq
    kept = tuple(w for w in vessel.warnings if 'damping matrix is indefinite' not in w)
    warn = kept + damping_warnings(vessel.source, vessel.omega, table['B44'] + table['B44_visc'], table['B46'],
                                   table['B66'])
    out = dataclasses.replace(vessel, table=table, viscous=None, linearized=info, warnings=warn)
    out.share_interpolants(vessel, changed=('B44_visc',))
    return out


def _info(kind, sea, b44q, gain, fp, x_lin):
    return Linearization(kind=kind, sea=sea, B44q=b44q, B44_eq=float(gain * fp['x']), value=float(fp['x']),
                         linear_value=float(x_lin), bracket=(float(fp['lo']), float(fp['hi'])),
                         iterations=int(fp['iterations']), scan_evaluations=int(fp['scan_evaluations']),
                         roots=int(fp['roots']), converged=bool(fp['converged']), residual=float(fp['residual']))


def equivalent_vessel(vessel: Vessel, sea: RegularWave | SpectralSea | TabulatedSpectrum,
                      grid: SpectralGrid | None = None) -> tuple[Vessel, Linearization]:
    """The vessel with the equivalent linear roll damping at ``sea``, and how it was linearized.

    A vessel without quadratic damping is returned unchanged (kind 'none'). The returned vessel has no
    quadratic term left (``viscous=None``; calling this again is a no-op), ``linearized`` holds the
    :class:`Linearization`, and its damping warnings are recomputed.

    Parameters
    ----------
    vessel : Vessel
        The vessel, with or without quadratic viscous roll damping.
    sea : RegularWave, SpectralSea or TabulatedSpectrum
        A :class:`~rollyaw_ros.core.seastate.RegularWave` (harmonic linearization at its frequency, which
        must lie inside the table) or a spectral sea (:class:`~rollyaw_ros.core.seastate.SpectralSea`,
        :class:`~rollyaw_ros.core.seastate.TabulatedSpectrum`; stochastic linearization on ``grid``).
    grid : SpectralGrid, optional
        The integration grid of a spectral sea, default a uniform grid of 4001 points over the table.

    Returns
    -------
    vessel : Vessel
        The table's ``B44_visc`` column plus dB44 (kg m^2/s) at every row.
    linearization : Linearization
        The fixed point and its diagnostics.

    Raises
    ------
    TypeError
        When ``sea`` is not one of the three sea types.
    """
    b44q = quadratic_coefficient(vessel)
    if isinstance(sea, RegularWave):
        if b44q == 0:
            return vessel, _none(sea, vessel, sea)
        fp, x_lin, gain = harmonic_fixed_point(vessel, sea)
        info = _info('harmonic', sea, b44q, gain, fp, x_lin)
    elif is_spectral(sea):
        if b44q == 0:
            return vessel, _none(sea, vessel, sea)
        fp, x_lin, gain = stochastic_fixed_points(vessel, [sea], grid)
        info = _info('stochastic', sea, b44q, gain, {k: v[0] for k, v in fp.items()}, x_lin[0])
    else:
        raise TypeError(f'sea must be a RegularWave, SpectralSea or TabulatedSpectrum, not {type(sea).__name__}')
    return _linearized_vessel(vessel, info.B44_eq, info), info


def equivalent_vessels(vessel: Vessel, seas: Iterable[SpectralSea | TabulatedSpectrum],
                       grid: SpectralGrid | None = None, response: RollYawResponse | None = None,
                       rate_omega: ArrayLike | None = None) -> list[tuple[Vessel, Linearization]]:
    """:func:`equivalent_vessel` for many spectral seas at once (one batched fixed point).

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    seas : iterable of SpectralSea or TabulatedSpectrum
        The spectral seas.
    grid : SpectralGrid, optional
        The integration grid (:func:`stochastic_fixed_points`).
    response : RollYawResponse, optional
        The ship underway's response on the grid (:func:`stochastic_fixed_points`).
    rate_omega : array_like, optional
        The roll motion's frequency at each grid frequency, rad/s.

    Returns
    -------
    list of (Vessel, Linearization)
        One pair per sea, in order.

    Raises
    ------
    TypeError
        When a sea is not spectral.
    """
    seas = list(seas)
    if not all(is_spectral(s) for s in seas):
        raise TypeError('equivalent_vessels takes spectral seas only (SpectralSea, TabulatedSpectrum)')
    b44q = quadratic_coefficient(vessel)
    if b44q == 0 or not seas:
        return [(vessel, _none(s, vessel, s)) for s in seas]
    fp, x_lin, gain = stochastic_fixed_points(vessel, seas, grid, response, rate_omega)
    out = []
    for i, sea in enumerate(seas):
        info = _info('stochastic', sea, b44q, gain, {k: v[i] for k, v in fp.items()}, x_lin[i])
        out.append((_linearized_vessel(vessel, info.B44_eq, info), info))
    return out


def _none(sea, vessel, _):
    return Linearization(kind='none', sea=sea, B44q=0.0, B44_eq=0.0, value=0.0, linear_value=0.0,
                         bracket=(0.0, 0.0), iterations=0, scan_evaluations=0, roots=0, converged=True,
                         residual=0.0)


def equivalent_damping_ratio(vessel: Vessel, b44: float, omega: float | None = None) -> float:
    """A roll damping as a fraction of critical, b44 / (2 sqrt(C44 (I44 + A44(wn)))).

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    b44 : float
        A roll damping, kg m^2/s.
    omega : float, optional
        Frequency of the added inertia, rad/s; default the undamped uncoupled roll natural frequency
        wn = sqrt(C44 / (I44 + A44(wn))) (:func:`roll_natural_frequency`). Clamped to the table.

    Returns
    -------
    float
        The damping ratio, dimensionless.
    """
    if omega is None:
        omega = roll_natural_frequency(vessel)
    coef = vessel.coefficients(np.atleast_1d(float(omega)), out_of_range='clamp')
    return float(b44 / (2.0 * math.sqrt(vessel.C44 * float(coef.m44[0]))))


def roll_natural_frequency(vessel: Vessel) -> float:
    """The undamped uncoupled roll natural frequency wn = sqrt(C44 / (I44 + A44(wn))).

    Found by bisection on the interpolated table (clamped to the table ends outside it).

    Parameters
    ----------
    vessel : Vessel
        The vessel.

    Returns
    -------
    float
        wn, rad/s.
    """
    lo, hi = vessel.omega_range

    def gap(w):
        m44 = float(vessel.coefficients(np.atleast_1d(w), out_of_range='clamp').m44[0])
        return math.sqrt(vessel.C44 / m44) - w

    a, b = 0.5 * lo, 2.0 * hi
    if gap(a) <= 0 or gap(b) >= 0:
        return math.sqrt(vessel.C44 / float(vessel.coefficients(np.atleast_1d(0.5 * (lo + hi))).m44[0]))
    for _ in range(100):
        m = 0.5 * (a + b)
        if gap(m) > 0:
            a = m
        else:
            b = m
    return 0.5 * (a + b)
