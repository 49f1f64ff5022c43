"""A hull from its main particulars (issue 23, item 3; docs/vessel_from_particulars.md).

Given L, B, T and the block coefficient C_B (optionally the midship coefficient C_M, the waterplane coefficient
C_WP and the LCB), :func:`generate_hull` builds a :class:`~rollyaw_ros.core.hull.Hull` of stations whose strip-theory
hydrostatics (the trapezoidal rule over the stations, exactly what :mod:`.integrate` integrates) reproduce L, B,
T, C_B, C_M and the LCB to solver precision:

- **C_M** default: HSVA's relation C_M = 1 / (1 + (1 - C_B)^3.5) (as listed by Schneekluth & Bertram, *Ship
  Design for Efficiency and Economy*, 2nd ed., Butterworth-Heinemann 1998); Kerlen's C_M = 1.006 - 0.0056
  C_B^-3.56 (same source) is within 1.1 % of it for 0.6 <= C_B <= 1 and 2.3 % above it at C_B = 0.5, but
  exceeds 1 near C_B = 1. C_P = C_B / C_M.
- **C_WP** default: C_WP = (1 + 2 C_B) / 3 (Schneekluth's formula, same source), at least C_P (a waterplane
  never thinner than the area curve: the area coefficient of a station then stays <= C_M).
- **Sectional area curve** a(x) = A(x)/A_M, per half body (fore and aft of the mid-length) the power curve
  a = 1 - s^n of a "parabolic" area curve (n = 2 is the parabola), s the distance into the entrance or run,
  after a parallel middle body of length p (fraction of the half length). The ends of the area curve are at
  most ``END_FULLNESS`` full (the half-body prismatic of 1 - s^n is n / (n + 1)); a fuller half body keeps
  that end shape (n = 7/3) and gets the rest as parallel middle body; a half body fuller than the stations
  can hold with a zero-area end (C_P above about 0.95 with 21 stations) gets an end station with area (a
  transom; the box of C_B = 1 has all stations equal). n and p are solved on the stations (trapezoidal rule),
  so the discrete hull has exactly C_P; the LCB is met by splitting C_P between the fore and aft half bodies
  (Lackenby's idea of fore and aft prismatic coefficients, here solved for directly).
- **Waterline** b(x)/(B/2): the same family with the same parallel middle body, the exponent solved for C_WP;
  the half-body waterplane coefficients are split like the area curve's, (1 - C_WPh)/(1 - C_WP) =
  (1 - C_Ph)/(1 - C_P), which keeps the waterline fuller than the area curve at every station.
- **Sections**: constant draught T (a level keel; zero-area ends are thin full-draught plates, a stem and a
  sternpost). A station whose area coefficient sigma = A / (b T) is at least that of the largest bilge radius
  min(T, b/2) is a flat-bottomed, wall-sided section with a circular bilge: the midship section (its radius R
  from C_M, A_M = B T - (2 - pi/2) R^2, the section Ikeda's bilge-keel formulas assume; R is solved on the
  sampled arc so the polygon has exactly that area) and the fuller stations beside it. Every other station is
  the Lewis form of its beam, draught and sigma (Journee & Massie, *Offshore Hydromechanics*, 2001, sec. 3.2).
  Where sigma is below the smallest Lewis area coefficient at that beam-draught ratio (about 0.58 for slender
  sections, 0.30 at B/T = 2), or the Lewis form would bulge below the keel or past the beam (high sigma at
  B/T above 4 or below 0.5), the station's beam is narrowed, its area kept, until a form fits (volume, C_B
  and LCB unchanged; the waterplane loses a little): each such station is reported.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from ..core.errors import InputError
from ..core.hull import Hull, Section, lewis_section, thin_section, validate_offsets
from ..core.lewis_form import LewisError, lewis_contour, lewis_parameters

END_FULLNESS = 0.7                  # largest half-body prismatic coefficient of the entrance / run shape
END_EXPONENT = END_FULLNESS / (1.0 - END_FULLNESS)
MIN_EXPONENT, MAX_EXPONENT = 0.05, 200.0
MIN_HALF_PRISMATIC = 0.3           # below this a half body is not a ship's
BILGE_ARC_POINTS = 24               # points of the quarter-circle bilge (a 3.75 deg turn per vertex)
LEWIS_MARGIN = 2e-3                 # sigma kept this far inside the Lewis range
DEFAULT_STATIONS = 21


class HullFormError(InputError):
    """Main particulars no hull of this family can have (one line, with the numbers)."""


def midship_coefficient_hsva(cb: ArrayLike) -> float | np.ndarray:
    """C_M(C_B) = 1 / (1 + (1 - C_B)^3.5) (HSVA; Schneekluth & Bertram 1998).

    Parameters
    ----------
    cb : array_like
        Block coefficient, dimensionless.

    Returns
    -------
    float or numpy.ndarray
        Midship coefficient, dimensionless, the shape of ``cb``.
    """
    return 1.0 / (1.0 + (1.0 - cb) ** 3.5)


def midship_coefficient_kerlen(cb: ArrayLike) -> float | np.ndarray:
    """C_M(C_B) = 1.006 - 0.0056 C_B^-3.56 (Kerlen 1970; > 1 above C_B = 0.92), for comparison only.

    Parameters
    ----------
    cb : array_like
        Block coefficient, dimensionless.

    Returns
    -------
    float or numpy.ndarray
        Midship coefficient, dimensionless, the shape of ``cb``.
    """
    return 1.006 - 0.0056 * cb ** -3.56


def waterplane_coefficient_schneekluth(cb: ArrayLike) -> float | np.ndarray:
    """C_WP(C_B) = (1 + 2 C_B) / 3 (Schneekluth; Schneekluth & Bertram 1998).

    Parameters
    ----------
    cb : array_like
        Block coefficient, dimensionless.

    Returns
    -------
    float or numpy.ndarray
        Waterplane coefficient, dimensionless, the shape of ``cb``.
    """
    return (1.0 + 2.0 * cb) / 3.0


def bilge_radius(beam: float, draught: float, cm: float) -> float:
    """Radius of the circular bilge of a flat-bottomed, wall-sided section of area C_M B T.

    A = B T - (2 - pi/2) R^2, so R = sqrt((1 - C_M) B T / (2 - pi/2)).

    Parameters
    ----------
    beam, draught : float
        B and T, m.
    cm : float
        Midship coefficient, dimensionless.

    Returns
    -------
    float
        R, m.
    """
    return math.sqrt(max(1.0 - cm, 0.0) * beam * draught / (2.0 - 0.5 * math.pi))


def bilge_contour(half_breadth: float, draught: float, radius: float, arc_points: int = BILGE_ARC_POINTS
                  ) -> tuple[np.ndarray, np.ndarray]:
    """(y, z) of the port half of the bilge section, keel (0, -T) -> bilge -> waterline (b, 0).

    Parameters
    ----------
    half_breadth, draught, radius : float
        b, T and the bilge radius, m.
    arc_points : int
        Points on the bilge arc.

    Returns
    -------
    tuple of numpy.ndarray
        y and z, m.
    """
    if radius <= 0:
        return np.array([0.0, half_breadth, half_breadth]), np.array([-draught, -draught, 0.0])
    th = np.linspace(-0.5 * math.pi, 0.0, arc_points + 1)
    cy, cz = half_breadth - radius, -draught + radius
    ay, az = cy + radius * np.cos(th), cz + radius * np.sin(th)
    y = np.concatenate([[0.0], ay, [half_breadth]])
    z = np.concatenate([[-draught], az, [0.0]])
    keep = np.concatenate([[True], np.hypot(np.diff(y), np.diff(z)) > 1e-9 * max(draught, half_breadth)])
    return y[keep], z[keep]


def bilge_section(x: float, beam: float, draught: float, radius: float, label: str = '') -> Section:
    """A :class:`~rollyaw_ros.core.hull.Section`: flat bottom, vertical sides, circular bilge of ``radius``.

    Parameters
    ----------
    x : float
        Station position, m.
    beam, draught, radius : float
        B, T and the bilge radius, m.
    label : str
        The station's label.

    Returns
    -------
    Section
        The section, m.
    """
    y, z = validate_offsets(*bilge_contour(0.5 * beam, draught, radius), label)
    return Section(x=float(x), y=y, z=z, label=label)


def _polygon_area(y, z):
    """Full-section area (m^2) of the port half contour closed along the waterline and the centreline."""
    py, pz = np.concatenate([y, [0.0]]), np.concatenate([z, [0.0]])
    return float(np.sum(py * np.roll(pz, -1) - np.roll(py, -1) * pz))


def bilge_radius_for_area(beam: float, draught: float, area: float) -> float | None:
    """The bilge radius whose sampled section has exactly ``area``.

    The sampled section is :func:`bilge_contour`, the polygon the strip theory and the hydrostatics see.

    Parameters
    ----------
    beam, draught : float
        B and T, m.
    area : float
        Section area, m^2.

    Returns
    -------
    float or None
        The radius, m; None if even the largest radius, min(T, B/2), leaves more area.
    """
    r_max = min(draught, 0.5 * beam)

    def gap(r):
        return _polygon_area(*bilge_contour(0.5 * beam, draught, r)) - area
    if area >= beam * draught * (1 - 1e-14):
        return 0.0
    if gap(r_max) > 0:
        return None
    return brentq(gap, 0.0, r_max, xtol=1e-13 * r_max, rtol=1e-14)


def _lewis_ok(beam, draught, sigma):
    try:
        lewis_parameters(beam, draught, sigma)
        return True
    except LewisError:
        return False


def lewis_sigma_range(beam: float, draught: float, high: bool = True) -> tuple[float, float]:
    """(lowest, highest) area coefficient of a valid Lewis form of this beam and draught.

    Found by bisection on :func:`~rollyaw_ros.core.lewis_form.lewis_parameters` (the code's own validity rule;
    the valid set is one interval).

    Parameters
    ----------
    beam, draught : float
        B and T, m.
    high : bool
        False skips the upper end (returned as NaN).

    Returns
    -------
    tuple of float
        Lowest and highest sigma, dimensionless.

    Raises
    ------
    HullFormError
        When no Lewis form exists for this B/T.
    """
    inside = next((s for s in (math.pi / 4, 0.7, 0.9, 0.6, 1.0) if _lewis_ok(beam, draught, s)), None)
    if inside is None:
        raise HullFormError(f'no Lewis form exists for B/T = {beam / draught:.3g}')

    def edge(good, bad):
        for _ in range(42):
            mid = 0.5 * (good + bad)
            if _lewis_ok(beam, draught, mid):
                good = mid
            else:
                bad = mid
        return good
    low = 1e-6 if _lewis_ok(beam, draught, 1e-6) else edge(inside, 1e-6)
    if not high:
        return low, math.nan
    return low, (1.499 if _lewis_ok(beam, draught, 1.499) else edge(inside, 1.499))


def _trapezoid_weights(u):
    w = np.zeros_like(u)
    d = np.diff(u)
    w[:-1] += 0.5 * d
    w[1:] += 0.5 * d
    return w


def power_curve(u: ArrayLike, p: float, n: float, end: float = 0.0) -> np.ndarray:
    """The half-body curve on u in [0, 1] (0 amidships, 1 at the end): 1 on [0, p], then 1 - (1 - end) s^n.

    s = (u - p) / (1 - p).

    Parameters
    ----------
    u : array_like
        Position, fraction of the half length.
    p : float
        Parallel part, fraction of the half length.
    n : float
        Exponent.
    end : float
        Value at the end, fraction of the midship value.

    Returns
    -------
    numpy.ndarray
        The curve, fraction of the midship value.
    """
    u = np.asarray(u, float)
    if p >= 1.0:
        return np.ones_like(u)
    s = np.clip((u - p) / (1.0 - p), 0.0, 1.0)
    return 1.0 - (1.0 - end) * s ** n


@dataclass(frozen=True)
class HalfCurve:
    """One half body's curve (:func:`power_curve`).

    Attributes
    ----------
    p : float
        Parallel part, fraction of the half length.
    n : float
        Exponent.
    end : float
        End value, fraction of the midship value.
    """

    p: float
    n: float
    end: float = 0.0

    def __call__(self, u):
        return power_curve(u, self.p, self.n, self.end)


def _mean(u, curve):
    return float(np.dot(_trapezoid_weights(u), curve(u)))


def solve_half_curve(u: np.ndarray, target: float) -> HalfCurve:
    """The area :class:`HalfCurve` whose trapezoidal mean over the stations ``u`` is ``target``.

    No parallel middle body while the end shape alone can be that full (``END_FULLNESS``), else the end shape
    n = END_EXPONENT after a parallel middle body, else (fuller than a zero-area end allows) every station full
    but the end one, which keeps an area (a transom).

    Parameters
    ----------
    u : numpy.ndarray
        Stations, fraction of the half length (0 ... 1).
    target : float
        Half-body prismatic coefficient, dimensionless.

    Returns
    -------
    HalfCurve
        The curve.

    Raises
    ------
    HullFormError
        When ``target`` is outside what the family can reach.
    """
    if not MIN_HALF_PRISMATIC <= target <= 1 + 1e-12:
        raise HullFormError(f'a half-body prismatic coefficient of {target:.4g} is outside '
                            f'[{MIN_HALF_PRISMATIC:g}, 1]')
    if target >= 1 - 1e-12:
        return HalfCurve(1.0, 1.0)
    if target <= _mean(u, HalfCurve(0.0, END_EXPONENT)):
        n = brentq(lambda k: _mean(u, HalfCurve(0.0, k)) - target, MIN_EXPONENT, END_EXPONENT, xtol=1e-13,
                   rtol=1e-13)
        return HalfCurve(0.0, n)
    if target <= _mean(u, HalfCurve(u[-2], END_EXPONENT)):
        p = brentq(lambda q: _mean(u, HalfCurve(q, END_EXPONENT)) - target, 0.0, u[-2], xtol=1e-14, rtol=1e-14)
        return HalfCurve(p, END_EXPONENT)
    w = _trapezoid_weights(u)
    return HalfCurve(u[-2], 1.0, (target - (1.0 - w[-1])) / w[-1])


def solve_waterline(u: np.ndarray, target: float, area: HalfCurve) -> tuple[HalfCurve, float]:
    """The waterline :class:`HalfCurve` for a half-body waterplane coefficient, and its mean.

    It keeps the parallel middle body of the ``area`` curve; never thinner than the area curve, and capped at
    the fullest waterline that still ends where the area curve ends (a zero-area end has zero beam).

    Parameters
    ----------
    u : numpy.ndarray
        Stations, fraction of the half length (0 ... 1).
    target : float
        Half-body waterplane coefficient, dimensionless.
    area : HalfCurve
        The area curve.

    Returns
    -------
    tuple of (HalfCurve, float)
        The waterline and its mean, dimensionless.
    """
    if area.p >= 1:
        return area, 1.0
    if area.end > 0:                            # a transom: only the end station's beam is free
        w = _trapezoid_weights(u)
        end = min(1.0, max(area.end, (target - (1.0 - w[-1])) / w[-1]))
        curve = HalfCurve(area.p, area.n, end)
        return curve, _mean(u, curve)
    lo, hi = max(area.n, MIN_EXPONENT), MAX_EXPONENT
    cap = _mean(u, HalfCurve(area.p, hi))
    if target >= cap:
        curve = HalfCurve(area.p, hi)
        return curve, cap
    if target <= _mean(u, HalfCurve(area.p, lo)):
        return HalfCurve(area.p, lo), _mean(u, HalfCurve(area.p, lo))
    n = brentq(lambda k: _mean(u, HalfCurve(area.p, k)) - target, lo, hi, xtol=1e-13, rtol=1e-13)
    return HalfCurve(area.p, n), target


@dataclass(frozen=True)
class MainParticulars:
    """What :func:`generate_hull` needs, SI.

    Attributes
    ----------
    length, beam, draught : float
        L, B and T, m.
    cb : float
        Block coefficient, dimensionless.
    cm, cwp : float or None
        Midship and waterplane coefficients (None: the default relations).
    lcb : float
        x of the centre of buoyancy, m forward of the mid-length (0: a fore-aft symmetric hull).
    stations : int
        Stations, odd (one amidships).
    name : str
        The hull's name.
    """

    length: float
    beam: float
    draught: float
    cb: float
    cm: float | None = None
    cwp: float | None = None
    lcb: float = 0.0
    stations: int = DEFAULT_STATIONS
    name: str = ''


@dataclass(frozen=True)
class Station:
    """One generated station.

    Attributes
    ----------
    x : float
        Position, m.
    kind : str
        'bilge', 'lewis', 'thin' or 'transom'.
    beam, draught : float
        m.
    area : float
        m^2.
    sigma_wanted, sigma : float
        The area coefficient the curves asked for and the one built (they differ where the beam was narrowed to
        reach a Lewis form).
    beam_wanted : float
        The beam the curves asked for, m.
    radius : float
        The bilge radius of a bilge section, m.
    """

    x: float
    kind: str
    beam: float
    draught: float
    area: float
    sigma_wanted: float
    sigma: float
    beam_wanted: float
    radius: float = 0.0


@dataclass(frozen=True)
class HullForm:
    """A generated hull: the :class:`~rollyaw_ros.core.hull.Hull`, its stations, the curves and the facts.

    Attributes
    ----------
    particulars : MainParticulars
        What it was generated from.
    cm, cp, cwp_wanted : float
        Midship, prismatic and the waterplane coefficient asked for.
    hull : Hull
        The hull.
    stations : tuple of Station
        The stations.
    area_curves : tuple of HalfCurve
        (aft, fore) area curves.
    waterlines : tuple of HalfCurve
        (aft, fore) waterlines.
    bilge_radius : float
        Midship bilge radius, m.
    warnings : tuple of str
        What was changed to make the hull.
    notes : dict
        Facts to report.
    """

    particulars: MainParticulars
    cm: float
    cp: float
    cwp_wanted: float
    hull: Hull
    stations: tuple[Station, ...]
    area_curves: tuple[HalfCurve, HalfCurve]   # (aft, fore)
    waterlines: tuple[HalfCurve, HalfCurve]
    bilge_radius: float
    warnings: tuple[str, ...] = ()
    notes: dict = field(default_factory=dict)

    def achieved(self) -> dict[str, float]:
        """The hull's own L, B, T, C_B, C_M, C_P, C_WP, LCB (m forward of the mid-length), volume (m^3)."""
        hs = self.hull.hydrostatics()
        p = self.particulars
        mid = min(self.stations, key=lambda s: abs(s.x))
        am = mid.area
        return {'length_m': hs.length, 'beam_m': hs.beam, 'draught_m': hs.draught,
                'cb': hs.volume / (hs.length * hs.beam * hs.draught), 'cm': am / (hs.beam * hs.draught),
                'cp': hs.volume / (am * hs.length), 'cwp': hs.waterplane_area / (hs.length * hs.beam),
                'lcb_m': hs.lcb if abs(hs.lcb) > 1e-12 * hs.length else 0.0, 'volume_m3': hs.volume,
                'volume_wanted_m3': p.cb * p.length * p.beam * p.draught}


def _check(p):
    for name in ('length', 'beam', 'draught'):
        v = getattr(p, name)
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise HullFormError(f'{name} must be a finite number > 0 m, got {v!r}')
    if not 0.3 <= p.cb <= 1.0:
        raise HullFormError(f'block coefficient {p.cb:g} is outside [0.3, 1] (ships: about 0.35-0.87; 1 is a box)')
    if p.cm is not None and not 0.5 <= p.cm <= 1.0:
        raise HullFormError(f'midship coefficient {p.cm:g} is outside [0.5, 1]')
    if p.cwp is not None and not 0.3 <= p.cwp <= 1.0:
        raise HullFormError(f'waterplane coefficient {p.cwp:g} is outside [0.3, 1]')
    if not (isinstance(p.stations, int) and p.stations >= 5 and p.stations % 2 == 1 and p.stations <= 401):
        raise HullFormError(f'stations must be an odd whole number in [5, 401] (one amidships), got {p.stations!r}')
    if not (math.isfinite(p.lcb) and abs(p.lcb) <= 0.1 * p.length):
        raise HullFormError(f'LCB {p.lcb:g} m is not within 10 % of the length of the mid-length')


def _split(u, cp, lcb_u):
    """(aft, fore, d): area :class:`HalfCurve` of half-body prismatics cp - d and cp + d whose centroid is at
    lcb_u (fraction of the half length, forward positive) on the stations.
    """
    w = _trapezoid_weights(u)

    def centroid(d):
        aft, fore = solve_half_curve(u, cp - d), solve_half_curve(u, cp + d)
        a, f = aft(u), fore(u)
        return (np.dot(w, f * u) - np.dot(w, a * u)) / (np.dot(w, f) + np.dot(w, a)) - lcb_u

    if lcb_u == 0:
        c = solve_half_curve(u, cp)
        return c, c, 0.0
    span = min(cp - MIN_HALF_PRISMATIC, 1.0 - cp) * (1 - 1e-9)
    if span <= 0 or not centroid(-span) <= 0 <= centroid(span):
        raise HullFormError(f'no area curve of this family has C_P = {cp:.4g} with the LCB {lcb_u:+.4g} of the '
                            'half length from the mid-length (a full or very fine hull has little room to move its '
                            'LCB): give an LCB nearer the mid-length')
    d = brentq(centroid, -span, span, xtol=1e-14, rtol=1e-13)
    return solve_half_curve(u, cp - d), solve_half_curve(u, cp + d), d


def generate_hull(p: MainParticulars) -> HullForm:
    """A :class:`HullForm` from :class:`MainParticulars` (see the module docstring for every rule).

    Parameters
    ----------
    p : MainParticulars
        The main particulars.

    Returns
    -------
    HullForm
        The generated hull.

    Raises
    ------
    HullFormError
        For particulars no hull of this family can have (one line, with the numbers).
    """
    _check(p)
    L, B, T, cb = float(p.length), float(p.beam), float(p.draught), float(p.cb)
    cm = midship_coefficient_hsva(cb) if p.cm is None else float(p.cm)
    cp = cb / cm
    if cp > 1 + 1e-12:
        raise HullFormError(f'C_B = {cb:g} > C_M = {cm:g}: the prismatic coefficient C_B/C_M would exceed 1')
    cp = min(cp, 1.0)
    cwp_wanted = waterplane_coefficient_schneekluth(cb) if p.cwp is None else float(p.cwp)
    warnings = []
    if cwp_wanted < cp:
        warnings.append(f'waterplane coefficient {cwp_wanted:.4g} < C_P {cp:.4g}: raised to C_P (the area '
                        'coefficient of a station would exceed C_M)')
        cwp_wanted = cp
    radius = bilge_radius(B, T, cm)
    if radius > min(T, 0.5 * B) * (1 + 1e-12):
        raise HullFormError(f'C_M = {cm:.4g} needs a bilge radius of {radius:.4g} m, more than the draught '
                            f'{T:g} m or half the beam {0.5 * B:g} m: no flat-bottomed, wall-sided midship section '
                            'has so little area; give a larger --midship-coefficient')
    radius = bilge_radius_for_area(B, T, cm * B * T)
    if radius is None:
        raise HullFormError(f'C_M = {cm:.4g} is below what the largest bilge radius, {min(T, 0.5 * B):g} m, gives '
                            'on the sampled midship section; give a larger --midship-coefficient')
    half = p.stations // 2
    u = np.linspace(0.0, 1.0, half + 1)
    aft, fore, delta = _split(u, cp, p.lcb / (0.5 * L))
    # waterline halves: (1 - cwp_h)/(1 - cwp) = (1 - cp_h)/(1 - cp)
    wl = []
    for curve, which in ((aft, 'aft'), (fore, 'fore')):
        cph = _mean(u, curve)
        cwh = 1.0 - (1.0 - cph) * (1.0 - cwp_wanted) / (1.0 - cp) if cp < 1 else 1.0
        line, got = solve_waterline(u, cwh, curve)
        if got < cwh - 1e-9:
            warnings.append(f'{which} body: waterplane coefficient {cwh:.4g} is fuller than a waterline ending '
                            f'in a stem can be on {p.stations} stations; {got:.4g} used')
        wl.append(line)
    am = cm * B * T
    stations = []
    sections = []
    x_all = np.linspace(-0.5 * L, 0.5 * L, p.stations)
    label0 = p.name or 'generated hull'
    for i, x in enumerate(x_all):
        side = 1 if x > 0 else 0
        uu = abs(x) / (0.5 * L)
        a = float((fore if side else aft)(np.array([uu]))[0])
        beta = float(wl[side](np.array([uu]))[0])
        label = f'{label0}: station x={x:g} m'
        area = a * am
        if a <= 1e-12 or beta <= 1e-12:
            sections.append(thin_section(x, T, label=label))
            stations.append(Station(float(x), 'thin', 0.0, T, 0.0, 0.0, 0.0, 0.0))
            continue
        section, station, note = station_section(x, beta * B, T, area, label)
        sections.append(section)
        stations.append(dataclasses.replace(station, kind='transom') if station.kind == 'bilge' and
                        i in (0, p.stations - 1) else station)
        if note:
            warnings.append(note)
    hull = Hull(name=p.name or f'hull {L:g} x {B:g} x {T:g} m, C_B {cb:g}',
                provenance=_provenance(p, cm, cp, cwp_wanted, radius), source=label0, sections=tuple(sections),
                fore_aft_symmetric=abs(p.lcb) < 1e-15)
    notes = {'prismatic_split': delta, 'parallel_middle_body_m': 0.5 * L * (aft.p + fore.p)
             if aft.p < 1 else L}
    return HullForm(particulars=p, cm=cm, cp=cp, cwp_wanted=cwp_wanted, hull=hull, stations=tuple(stations),
                    area_curves=(aft, fore), waterlines=tuple(wl), bilge_radius=radius, warnings=tuple(warnings),
                    notes=notes)


OVERSHOOT = 1e-3        # a Lewis contour deeper or wider than its draught or beam by more than this is not used


def _lewis_overshoots(beam, draught, sigma):
    a1, a3, m = lewis_parameters(beam, draught, sigma)
    y, z = lewis_contour(a1, a3, m, 720)
    return -z.min() > draught * (1 + OVERSHOOT) or y.max() > 0.5 * beam * (1 + OVERSHOOT)


def _lewis_fits(beam, draught, sigma):
    """A Lewis form of (beam, draught, sigma) exists with ``LEWIS_MARGIN`` to spare and stays inside the beam
    and the draught.
    """
    return (_lewis_ok(beam, draught, sigma - LEWIS_MARGIN) and _lewis_ok(beam, draught, sigma + LEWIS_MARGIN)
            and not _lewis_overshoots(beam, draught, sigma))


def _widest(lo, hi, fits, rel=1e-10):
    """The largest b in [lo, hi] with fits(b), fits monotone (true at lo), by bisection to ``rel``."""
    while hi - lo > rel * hi:
        mid = 0.5 * (lo + hi)
        if fits(mid):
            lo = mid
        else:
            hi = mid
    return lo


def station_section(x: float, beam: float, draught: float, area: float, label: str = ''
                    ) -> tuple[Section, Station, str | None]:
    """(Section, Station, note) of one station of a beam, draught and area.

    The bilge section when its area coefficient is at least that of the largest bilge radius, else the Lewis
    form; a Lewis form that does not exist or bulges past the beam or the draught gets the beam narrowed (area
    kept) until a form fits, and the note says so.

    Parameters
    ----------
    x : float
        Station position, m.
    beam, draught : float
        m.
    area : float
        m^2.
    label : str
        The station's label.

    Returns
    -------
    tuple
        (Section, Station, note or None).
    """
    sigma_w = area / (beam * draught)

    def bilge_fits(b):
        return bilge_radius_for_area(b, draught, area) is not None

    note = None
    b = beam
    if not bilge_fits(b) and not _lewis_fits(b, draught, sigma_w):
        narrowest = area / (draught * 0.999)           # sigma 0.999 there: the bilge section (a box) fits
        low = lewis_sigma_range(b, draught, high=False)[0]
        if sigma_w < low + LEWIS_MARGIN:
            def gap(bb):
                return area / (bb * draught) - (lewis_sigma_range(bb, draught, high=False)[0] + LEWIS_MARGIN)
            b = brentq(gap, narrowest, beam, xtol=1e-10 * beam, rtol=1e-12)
            b *= 1 - 1e-9                                  # on the valid side of the root
            why = f'is below the smallest Lewis area coefficient {low:.3g}'
        else:
            why = 'gives a Lewis form deeper or wider than the station'
        if not (bilge_fits(b) or _lewis_fits(b, draught, area / (b * draught))):
            b = _widest(narrowest, b, bilge_fits)
        note = (f'{label}: area coefficient {sigma_w:.3g} at B/T {beam / draught:.3g} {why}; beam narrowed from '
                f'{beam:.4g} to {b:.4g} m (area kept, area coefficient {area / (b * draught):.3g})')
    sigma = area / (b * draught)
    radius = bilge_radius_for_area(b, draught, area)
    if radius is not None:
        return (bilge_section(x, b, draught, radius, label),
                Station(float(x), 'bilge', b, draught, area, sigma_w, sigma, beam, radius), note)
    return (lewis_section(x, b, draught, sigma, label),
            Station(float(x), 'lewis', b, draught, area, sigma_w, sigma, beam), note)


def _provenance(p, cm, cp, cwp, radius):
    return (f'Hull generated from main particulars by rollyaw_ros.strip.hullform: L {p.length:g} m, B {p.beam:g} m, '
            f'T {p.draught:g} m, C_B {p.cb:g}, C_M {cm:.5g}' + (' (HSVA relation)' if p.cm is None else '')
            + f', C_P {cp:.5g}, C_WP {cwp:.5g}' + (' (Schneekluth relation)' if p.cwp is None else '')
            + f', LCB {p.lcb:g} m forward of the mid-length, {p.stations} stations; power-law sectional area '
            f'curve and waterline with a parallel middle body, Lewis sections, midship section with a '
            f'{radius:.4g} m bilge radius (docs/vessel_from_particulars.md).')
