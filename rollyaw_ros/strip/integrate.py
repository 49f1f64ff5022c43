"""Strip integration (Salvesen, Tuck & Faltinsen 1970; SPEC section 3, Eq. 8 and 11) to a vessel.

With xi = x - x_ref the longitudinal distance from the yaw axis and the sectional coefficients of
:mod:`.sectional` (beam seas, zero speed: every section sees the same incident wave):

    A44 = int a44 dxi     A46 = int xi a24 dxi     A66 = int xi^2 a22 dxi     (B alike)
    F4  = int (fk4 + dif4) dxi                      F6 = int xi (fk2 + dif2) dxi

(per metre of wave amplitude; the paper's F4A = alpha rho int (f4 + h4) dxi with f = fk/rho, h = dif/rho).
The integrals use the trapezoidal rule over the stations. C44 = rho g V GM with V, KB, BM from the
hull (:meth:`~rollyaw_ros.core.hull.Hull.hydrostatics`).

Oblique seas (``headings``, docs/underway.md): each station's loads of the oblique wave (:mod:`.sectional`) carry
the phase of the wave at that station, e^{-i K xi cos(beta)} (phase reference: the yaw axis x_ref on the
centreline), and

    F4(beta) = int (fk4 + dif4)(xi; beta) e^{-i K xi cos beta} dxi,
    F6(beta) = int xi (fk2 + dif2)(xi; beta) e^{-i K xi cos beta} dxi,

integrated with the loads linear between stations and the exponential exact (Filon's idea: the trapezoidal rule
where K xi cos beta = 0, exact for the oscillation however coarse the stations). The forward-speed terms of
core/underway.py need the lever-free integrals A22 = int a22, B22, A24 = int a24, B24, returned too.

Checks that keep the 2-D coefficients honest (issue 14; each was a silent error before):

- ``n_panels='auto'`` (the default) doubles the Frank panel count from 32 until the coefficients change by
  at most ``AUTO_TOLERANCE`` at every requested frequency (constant panels converge as 1/n, so the change
  from n to 2n estimates the error left at 2n); at most ``MAX_PANELS``;
- a thin (zero-beam, full-draught) section is solved as a rectangle of half-breadth T/(4n), n >= 64;
- with ``method='lewis'`` every distinct section is also solved by Frank on the same contour (64 panels):
  a section deviating by more than ``LEWIS_WARN`` is a warning with the number, and so is the effect of
  those sections on the hull's A44 ... F6; a hull effect above ``LEWIS_REFUSE`` is a refusal (the
  multipoles cannot meet the body condition on slender sections although the Lewis map is valid);
- an empty end station beside a (nearly) full-draught station is reported: such an end is a thin plate.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError
from ..core.hull import Hull, HullError, Section
from ..core.lewis_form import lewis_contour
from ..core.vessel import Vessel
from .frank import FrankSection, panelize
from .lewis import LewisSection
from .sectional import SectionCoefficients

if TYPE_CHECKING:
    from ..core.vessel import HeadingTable

METHODS = ('frank', 'lewis')
AUTO_START, MAX_PANELS = 32, 256
AUTO_TOLERANCE = 0.01        # largest change from n to 2n panels accepted by the automatic panel count
THIN_PANELS = 64             # panels of a thin section (at least)
LEWIS_WARN, LEWIS_REFUSE = 0.05, 0.5
CHECKED = ('a22', 'b22', 'a24', 'b24', 'a44', 'b44', 'f2', 'f4')


@dataclass(frozen=True)
class StripResult:
    """The strip integrals of a hull at ``omega`` about the yaw axis ``x_ref`` (SI).

    Attributes
    ----------
    omega : numpy.ndarray
        Frequencies, rad/s.
    x : numpy.ndarray
        Station x in the hull frame, m.
    x_ref : float
        x of the yaw axis, m.
    sections : tuple of SectionCoefficients
        Per station.
    A44, A46, A66 : numpy.ndarray
        Added inertias, kg m^2.
    B44, B46, B66 : numpy.ndarray
        Damping, kg m^2/s.
    F4, F6 : numpy.ndarray
        Complex exciting moments, N m per m of wave amplitude.
    method : str
        The 2-D method.
    warnings : tuple of str
        Facts the user must see (printed by the CLI, kept in the provenance).
    A22, B22, A24, B24 : numpy.ndarray or None
        int a22 dxi (kg), B22 (kg/s), A24 = int a24 dxi (kg m), B24 (kg m/s).
    headings : numpy.ndarray or None
        Relative headings of F4_h, F6_h, rad.
    F4_h, F6_h : numpy.ndarray or None
        (omega, headings) complex, N m per m, phase at the yaw axis.
    """

    omega: np.ndarray
    x: np.ndarray                 # station x in the hull frame, m
    x_ref: float                  # x of the yaw axis, m
    sections: tuple[SectionCoefficients, ...]
    A44: np.ndarray
    A46: np.ndarray
    A66: np.ndarray
    B44: np.ndarray
    B46: np.ndarray
    B66: np.ndarray
    F4: np.ndarray                # complex, N m per m of wave amplitude
    F6: np.ndarray
    method: str
    warnings: tuple[str, ...] = ()  # facts the user must see (printed by the CLI, kept in the provenance)
    A22: np.ndarray | None = None        # int a22 dxi (kg), B22 (kg/s), A24 = int a24 dxi (kg m), B24 (kg m/s)
    B22: np.ndarray | None = None
    A24: np.ndarray | None = None
    B24: np.ndarray | None = None
    headings: np.ndarray | None = None   # relative headings of F4_h, F6_h (rad)
    F4_h: np.ndarray | None = None       # (omega, headings) complex, N m per m, phase at the yaw axis
    F6_h: np.ndarray | None = None


def deviation(got: SectionCoefficients, ref: SectionCoefficients, names: Sequence[str] = CHECKED
              ) -> tuple[float, str, float]:
    """The largest relative difference of two :class:`SectionCoefficients` at the same frequencies.

    Each difference is relative to max(|ref(omega)|, 0.1 max over omega |ref|), so a coefficient that crosses
    zero is judged against its size, and |F| is compared for the loads.

    Parameters
    ----------
    got, ref : SectionCoefficients
        The coefficients compared, and the reference.
    names : sequence of str
        The coefficients compared.

    Returns
    -------
    tuple of (float, str, float)
        (largest relative difference, coefficient name, omega rad/s).
    """
    worst = (0.0, names[0], float(ref.omega[0]))
    for k in names:
        a, b = getattr(got, k), getattr(ref, k)
        if k in ('f2', 'f4'):
            a, b = np.abs(a), np.abs(b)
        top = np.max(np.abs(b))
        if top == 0:
            continue
        err = np.abs(a - b) / np.maximum(np.abs(b), 0.1 * top)
        i = int(np.argmax(err))
        if err[i] > worst[0]:
            worst = (float(err[i]), k, float(ref.omega[i]))
    return worst


def _frank_auto(y, z, omega, rho, g, lid, headings=None):
    """Frank coefficients with the panel count doubled until they change by <= AUTO_TOLERANCE."""
    n = AUTO_START
    prev = FrankSection(panelize(y, z, n), lid=lid).solve(omega, rho, g)
    while True:
        n *= 2
        cur = FrankSection(panelize(y, z, n), lid=lid).solve(omega, rho, g, headings)
        change = deviation(prev, cur)
        if change[0] <= AUTO_TOLERANCE or n >= MAX_PANELS:
            info = dict(cur.info, panels_auto=n, panel_change=change)
            return replace(cur, info=info)
        prev = cur


def _thin(section, omega, rho, g, n_panels, lid, headings=None):
    n = max(THIN_PANELS, n_panels if isinstance(n_panels, int) else 0)
    t = section.draught
    h = 0.25 * t / n
    c = FrankSection(panelize(np.array([0.0, h, h]), np.array([-t, -t, 0.0]), n), lid=lid).solve(omega, rho, g,
                                                                                                 headings)
    return replace(c, method='frank thin section', info=dict(c.info, thin_half_breadth=h))


def section_coefficients(section: Section, omega: ArrayLike, rho: float, g: float, method: str = 'frank',
                         n_panels: int | str = 'auto', lid: bool = True, n_terms: int = 24,
                         headings: ArrayLike | None = None) -> SectionCoefficients:
    """2-D coefficients of one :class:`~rollyaw_ros.core.hull.Section`.

    A thin section is always solved by Frank.

    Parameters
    ----------
    section : Section
        The section.
    omega : array_like
        Frequencies, rad/s.
    rho : float
        Water density, kg/m^3.
    g : float
        Gravity, m/s^2.
    method : str
        'frank', or 'lewis': the section's Lewis form, or for offsets the Lewis form with the same beam,
        draught and area.
    n_panels : int or str
        Frank panels per half section, or ``'auto'`` (see the module docstring).
    lid : bool
        Frank's interior free-surface points.
    n_terms : int
        Multipoles of the Lewis method.
    headings : array_like or None
        Also the loads of oblique waves (:mod:`.sectional`), rad.

    Returns
    -------
    SectionCoefficients
        Per metre of section, SI.

    Raises
    ------
    HullError
        When no Lewis form fits the section.
    InputError
        For an unknown method.
    """
    omega = np.atleast_1d(np.asarray(omega, float))
    if section.empty:
        return SectionCoefficients.zero(omega, headings=headings)
    if section.thin:
        return _thin(section, omega, rho, g, n_panels, lid, headings)
    if method == 'frank':
        if n_panels == 'auto':
            return _frank_auto(section.y, section.z, omega, rho, g, lid, headings)
        return FrankSection(panelize(section.y, section.z, n_panels), lid=lid).solve(omega, rho, g, headings)
    if method == 'lewis':
        try:
            a1, a3, m = section.lewis_fit()
        except ValueError as exc:
            raise HullError(f'{section.label}: no Lewis form fits it ({exc}); use the Frank method') from None
        return LewisSection(a1, a3, m, n_terms).solve(omega, rho, g, headings)
    raise InputError(f'unknown section method {method!r}; known: {", ".join(METHODS)}')


def lewis_check(section: Section, lewis: SectionCoefficients, omega: ArrayLike, rho: float, g: float,
                lid: bool = True) -> tuple[str | None, SectionCoefficients]:
    """The deviation of the Lewis result from Frank (64 panels) on the Lewis contour, when above LEWIS_WARN.

    Parameters
    ----------
    section : Section
        The section.
    lewis : SectionCoefficients
        Its Lewis-method coefficients.
    omega : array_like
        Frequencies, rad/s.
    rho : float
        Water density, kg/m^3.
    g : float
        Gravity, m/s^2.
    lid : bool
        Frank's interior free-surface points.

    Returns
    -------
    tuple
        (None or a sentence with the deviation, the Frank coefficients).
    """
    if section.lewis is not None:
        y, z = lewis_contour(*section.lewis, 96)
    else:
        y, z = section.y, section.z
    frank = FrankSection(panelize(y, z, 64), lid=lid).solve(omega, rho, g)
    dev, name, w = deviation(lewis, frank)
    if dev <= LEWIS_WARN:
        return None, frank
    ratio = 2.0 * section.half_breadth / section.draught
    return (f'{section.label}: the Lewis result (B/T = {ratio:.2g}, area coefficient '
            f'{section.area_coefficient:.3g}) differs from Frank by {100 * dev:.0f} % in {name} at omega '
            f'{w:g} rad/s: the multipoles cannot meet the body condition on so slender a section'), frank


def _hull_deviation(x, xi, got, ref):
    """Largest relative difference of the integrated A44 ... F6 between two lists of sections; A46, B46
    relative to sqrt(A44 A66), sqrt(B44 B66) and F6 to |F4| sqrt(A66/A44) (they vanish on symmetric hulls).
    """
    def hull(secs):
        def itg(coef, power):
            return np.trapezoid(np.stack([getattr(c, coef) for c in secs]) * xi ** power, x, axis=0)
        return {'A44': itg('a44', 0), 'B44': itg('b44', 0), 'A46': itg('a24', 1), 'B46': itg('b24', 1),
                'A66': itg('a22', 2), 'B66': itg('b22', 2), 'F4': np.abs(itg('f4', 0)), 'F6': np.abs(itg('f2', 1))}
    a, b = hull(got), hull(ref)
    scales = {'A46': np.sqrt(np.abs(b['A44'] * b['A66'])), 'B46': np.sqrt(np.abs(b['B44'] * b['B66'])),
              'F6': b['F4'] * np.sqrt(np.abs(b['A66'] / b['A44']))}
    worst = (0.0, '', 0.0)
    for name in a:
        top = np.max(np.abs(b[name]))
        scale = scales.get(name, np.maximum(np.abs(b[name]), 0.1 * top))
        if not np.max(scale) > 0:
            continue
        err = np.abs(a[name] - b[name]) / np.maximum(scale, 1e-300)
        i = int(np.argmax(err))
        if err[i] > worst[0]:
            worst = (float(err[i]), name, float(got[0].omega[i]))
    return worst


def _end_warnings(hull):
    out = []
    secs = hull.sections
    depth = max(s.draught for s in secs)
    for end, nxt in ((secs[0], secs[1]), (secs[-1], secs[-2])):
        if end.empty and not nxt.empty and nxt.draught >= 0.9 * depth:
            out.append(f'station x={end.x:g} m is empty, but the station beside it (x={nxt.x:g} m) has '
                       f'{100 * nxt.draught / depth:.0f} % of the hull\'s draught: a full-draught end (stem or '
                       'sternpost) is a thin plate, write it as thin: {draught: T}; an empty end there makes '
                       'the coefficients converge only linearly in the station spacing (docs/strip_theory.md)')
    return out


def phase_weights(xi: np.ndarray, q: ArrayLike) -> np.ndarray:
    """Weights W with sum_i W_i g(xi_i) = int g(xi) e^{-i q xi} dxi for g linear between the stations.

    Exact for the exponential; the trapezoidal weights where q = 0 (exactly: I0 = 1, I1 = 1/2 there).

    Parameters
    ----------
    xi : numpy.ndarray
        The stations, m, increasing.
    q : array_like
        Wave numbers, rad/m, any shape.

    Returns
    -------
    numpy.ndarray
        Complex W, q.shape + (stations,), m.
    """
    xi = np.asarray(xi, float)
    h = np.diff(xi)
    q = np.asarray(q, float)[..., None]
    theta = q * h
    small = np.abs(theta) < 1.0
    # I0 = int_0^1 e^{-i theta t} dt, I1 = int_0^1 t e^{-i theta t} dt: series below 1, closed forms above
    ts = np.where(small, theta, 0.0)
    i0s = np.zeros(theta.shape, complex)
    i1s = np.zeros(theta.shape, complex)
    term = np.ones(theta.shape, complex)
    for k in range(25):
        i0s += term / (k + 1)
        i1s += term / (k + 2)
        term = term * (-1j * ts) / (k + 1)
    tl = np.where(small, 1.0, theta)
    e = np.exp(-1j * tl)
    i0l = (1.0 - e) / (1j * tl)
    i1l = e * (1j / tl + 1.0 / tl ** 2) - 1.0 / tl ** 2
    i0 = np.where(small, i0s, i0l)
    i1 = np.where(small, i1s, i1l)
    seg = h * np.exp(-1j * q * xi[:-1])
    w = np.zeros(q.shape[:-1] + (xi.size,), complex)
    w[..., :-1] += seg * (i0 - i1)
    w[..., 1:] += seg * i1
    return w


def integrate(hull: Hull, omega: ArrayLike, rho: float, g: float, x_ref: str | float = 'lcb', method: str = 'frank',
              n_panels: int | str = 'auto', lid: bool = True, headings: ArrayLike | None = None) -> StripResult:
    """Strip-theory A, B, F of the hull at ``omega`` about the yaw axis at ``x_ref``.

    Parameters
    ----------
    hull : Hull
        The hull.
    omega : array_like
        Frequencies, rad/s, strictly increasing.
    rho : float
        Water density, kg/m^3.
    g : float
        Gravity, m/s^2.
    x_ref : str or float
        'lcb' or x of the yaw axis in the hull frame, m.
    method : str
        The 2-D method (:func:`section_coefficients`).
    n_panels : int or str
        Frank panels per half section or 'auto'.
    lid : bool
        Frank's interior free-surface points.
    headings : array_like or None
        Relative headings, rad: also F4_h, F6_h of oblique seas (module docstring).

    Returns
    -------
    StripResult
        The integrals, SI.

    Raises
    ------
    InputError
        When the frequencies are not strictly increasing.
    HullError
        When the Lewis method differs from Frank beyond LEWIS_REFUSE.
    """
    omega = np.atleast_1d(np.asarray(omega, float))
    if omega.ndim != 1 or np.any(np.diff(omega) <= 0):
        raise InputError('strip: --omega must be strictly increasing')
    x = hull.x
    xr = hull.hydrostatics().lcb if x_ref == 'lcb' else float(x_ref)
    cache = {}          # identical sections (a parallel middle body) are solved once
    warnings = _end_warnings(hull)

    def solve(s):
        key = (s.y.tobytes(), s.z.tobytes(), s.lewis, s.thin)
        if key not in cache:
            cache[key] = section_coefficients(s, omega, rho, g, method, n_panels, lid, headings=headings)
            change = cache[key].info.get('panel_change')
            if change and change[0] > AUTO_TOLERANCE:
                warnings.append(f'{s.label}: Frank coefficients still change by {100 * change[0]:.1f} % in '
                                f'{change[1]} at omega {change[2]:g} rad/s from {MAX_PANELS // 2} to '
                                f'{MAX_PANELS} panels (not converged to {100 * AUTO_TOLERANCE:g} %)')
            if method == 'lewis' and not s.empty and not s.thin:
                note, frank = lewis_check(s, cache[key], omega, rho, g, lid)
                if note:
                    warnings.append(note)
                    frank_for[key] = frank
        return cache[key]

    frank_for = {}
    secs = tuple(solve(s) for s in hull.sections)
    xi = (x - xr)[:, None]
    if frank_for:       # what the deviating Lewis sections do to the hull's coefficients
        keys = [(s.y.tobytes(), s.z.tobytes(), s.lewis, s.thin) for s in hull.sections]
        alt = [frank_for.get(k, c) for k, c in zip(keys, secs)]
        dev, name, w = _hull_deviation(x, xi, secs, alt)
        text = (f'{hull.source}: with Frank on those {len(frank_for)} section(s) the hull\'s {name} would differ '
                f'by {100 * dev:.0f} % at omega {w:g} rad/s')
        if dev > LEWIS_REFUSE:
            raise HullError(f'{warnings[-1]}; {text}: the Lewis method differs from Frank by {100 * dev:.0f} % '
                            'for this hull; use --method frank')
        warnings.append(text + ('; use --method frank' if dev > LEWIS_WARN else ''))

    def integral(name, power=0):
        vals = np.stack([getattr(c, name) for c in secs])        # (stations, freqs)
        return np.trapezoid(vals * xi ** power, x, axis=0)

    f2 = np.stack([c.f2 for c in secs])
    f4 = np.stack([c.f4 for c in secs])
    oblique = {}
    if headings is not None:
        from ..core.encounter import clean_cos_sin
        h = np.atleast_1d(np.asarray(headings, float))
        cos_b, _ = clean_cos_sin(h)
        weights = phase_weights(x - xr, (omega ** 2 / g)[:, None] * cos_b[None, :])       # (F, H, stations)
        f2h = np.stack([c.f2_h for c in secs], axis=-1)                                 # (F, H, stations)
        f4h = np.stack([c.f4_h for c in secs], axis=-1)
        oblique = dict(headings=h, F4_h=np.sum(weights * f4h, axis=-1),
                       F6_h=np.sum(weights * f2h * (x - xr), axis=-1))
    return StripResult(
        omega=omega, x=x, x_ref=xr, sections=secs,
        A44=integral('a44'), A46=integral('a24', 1), A66=integral('a22', 2),
        B44=integral('b44'), B46=integral('b24', 1), B66=integral('b22', 2),
        F4=np.trapezoid(f4, x, axis=0), F6=np.trapezoid(f2 * xi, x, axis=0), method=secs[0].method
        if not hull.sections[0].empty else secs[1].method, warnings=tuple(warnings),
        A22=integral('a22'), B22=integral('b22'), A24=integral('a24'), B24=integral('b24'), **oblique)


def panel_summary(result: StripResult) -> str:
    """Panel counts used per distinct section (auto choice), e.g. '64-128 (auto)', or '' if fixed.

    Parameters
    ----------
    result : StripResult
        The strip result.

    Returns
    -------
    str
        The summary.
    """
    counts = sorted({c.info['panels_auto'] for c in result.sections if 'panels_auto' in c.info})
    if not counts:
        return ''
    return (f'{counts[0]}' if len(counts) == 1 else f'{counts[0]}-{counts[-1]}') + ' (auto)'



def build_vessel(hull: Hull, result: StripResult, rho: float, g: float, kg: float, r44: float, r66: float,
                 i46: float, b44_visc: ArrayLike | None = None, source: str = '', provenance: str = '') -> Vessel:
    """A :class:`~rollyaw_ros.core.vessel.Vessel` (SI) from the strip result and the mass properties.

    Parameters
    ----------
    hull : Hull
        The hull.
    result : StripResult
        Its strip integrals.
    rho : float
        Water density, kg/m^3.
    g : float
        Gravity, m/s^2.
    kg : float
        Height of G above the keel, m.
    r44, r66 : float
        Radii of gyration about the roll and yaw axes, m.
    i46 : float
        Product of inertia I46, kg m^2.
    b44_visc : array_like or None
        Viscous roll damping on the frequency grid, kg m^2/s.
    source, provenance : str
        The vessel's source file and provenance text.

    Returns
    -------
    Vessel
        The vessel.

    Raises
    ------
    HullError
        When GM = KM - KG is not > 0.
    """
    hs = hull.hydrostatics()
    gm = hs.gm(kg)
    if not gm > 0:
        raise HullError(f'{hull.source}: GM = KM - KG = {hs.km:.4g} - {kg:.4g} = {gm:.4g} m is not > 0: '
                        'the hull is unstable at this KG')
    mass = rho * hs.volume
    visc = np.zeros_like(result.omega) if b44_visc is None else np.broadcast_to(b44_visc, result.omega.shape)
    table = {'omega': result.omega, 'A44': result.A44, 'A46': result.A46, 'A66': result.A66,
             'B44': result.B44, 'B46': result.B46, 'B66': result.B66, 'B44_visc': np.array(visc, float)}
    if result.A22 is not None:
        table.update(A22=result.A22, B22=result.B22, A24=result.A24, B24=result.B24)
    return Vessel(name=hull.name, provenance=provenance, source=source, length=hs.length, beam=hs.beam,
                  draught=hs.draught, mass=mass, zg=hs.keel_z + kg, gm=gm, rho=rho, g=g,
                  I44=mass * r44 ** 2, I66=mass * r66 ** 2, I46=float(i46), omega=result.omega, table=table,
                  F4=result.F4, F6=result.F6, headings=heading_table(result))


def heading_table(result: StripResult) -> HeadingTable | None:
    """The :class:`~rollyaw_ros.core.vessel.HeadingTable` of a strip result computed with headings in [0, pi].

    The beam-sea column is replaced by the beam-sea F4, F6 (the same numbers to round-off), head and following
    seas are exactly 0.

    Parameters
    ----------
    result : StripResult
        The strip result.

    Returns
    -------
    HeadingTable or None
        The table, or None without headings.
    """
    from ..core.encounter import clean_cos_sin
    from ..core.vessel import HeadingTable
    if result.headings is None:
        return None
    beta = np.asarray(result.headings, float)
    keep = (beta >= 0) & (beta <= np.pi)
    if np.count_nonzero(keep) < 2:
        return None
    order = np.argsort(beta[keep])
    beta = beta[keep][order]
    f4, f6 = result.F4_h[:, keep][:, order].copy(), result.F6_h[:, keep][:, order].copy()
    c, s = clean_cos_sin(beta)
    beam = (c == 0) & (s == 1)
    f4[:, beam], f6[:, beam] = result.F4[:, None], result.F6[:, None]
    f4[:, s == 0], f6[:, s == 0] = 0.0, 0.0
    return HeadingTable(beta=beta, F4=f4, F6=f6, source='strip theory')
