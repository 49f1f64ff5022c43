"""Hull geometry: stations as half contours or Lewis forms, their validation, the hull's hydrostatics.

Also the contour helpers both panel methods share (:func:`contour_corners`, :func:`graded_points`). Reading hull
files is :mod:`rollyaw_ros.io.hull_file`; strip theory (:mod:`rollyaw_ros.strip`), the 3-D panel method
(:mod:`rollyaw_ros.bem`) and Ikeda's roll damping (:mod:`.viscous_estimates`) take a :class:`Hull`.

A half contour whose first point is off the centreline gets a flat bottom to the centreline at its
first z (half-breadth tables start at the keel). Faults name the station and the point.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .errors import InputError
from .lewis_form import LewisError, lewis_area, lewis_contour, lewis_parameters

LEWIS_SAMPLES = 96          # points of a Lewis contour handed to the panel method


class HullError(InputError):
    """A hull file or section is invalid; the message names the file, station and point."""


@dataclass(frozen=True)
class Section:
    """One station: x and the port half contour y, z from keel (y = 0) to waterline (z = 0).

    An empty section has no points. A ``thin`` section is a vertical plate of zero beam on the centreline,
    ``y = [0, 0]``, ``z = [-T, 0]``: the full-draught end of a hull (a Wigley hull's stem and stern), whose
    sway and roll coefficients are far from zero although it has no area.

    Attributes
    ----------
    x : float
        Longitudinal position, m.
    y, z : numpy.ndarray
        The half contour, m (y >= 0 to port, z <= 0 below the waterline).
    lewis : tuple
        (a1, a3, M) when the section was given as a Lewis form (``y``/``z`` are then its sampled contour;
        M in m), else None.
    label : str
        The station's name in messages.
    thin : bool
        A zero-beam plate.
    """

    x: float
    y: np.ndarray
    z: np.ndarray
    lewis: tuple = None
    label: str = ''
    thin: bool = False

    @property
    def empty(self) -> bool:
        """True when the section has no points."""
        return len(self.y) == 0

    @property
    def half_breadth(self) -> float:
        """Waterline half-breadth b, m."""
        return 0.0 if self.empty else float(self.y[-1])

    @property
    def draught(self) -> float:
        """Draught T of the section (depth of its lowest point), m; 0 when empty."""
        return 0.0 if self.empty else float(-np.min(self.z))

    @property
    def area(self) -> float:
        """Full-section immersed area, m^2 (exact for a Lewis form)."""
        if self.empty:
            return 0.0
        if self.lewis is not None:
            return lewis_area(*self.lewis)
        return 2.0 * _polygon(self.y, self.z)[0]

    @property
    def centroid_z(self) -> float:
        """Z of the centre of the immersed area (m, negative), 0 for an empty section."""
        if self.empty:
            return 0.0
        return _polygon(self.y, self.z)[1]

    @property
    def girth(self) -> float:
        """Wetted girth of the full section, m."""
        return 0.0 if self.empty else 2.0 * float(np.sum(np.hypot(np.diff(self.y), np.diff(self.z))))

    @property
    def area_coefficient(self) -> float:
        """Section area coefficient sigma = area / (B T), dimensionless; 0 without beam or draught."""
        b, t = 2.0 * self.half_breadth, self.draught
        return self.area / (b * t) if b > 0 and t > 0 else 0.0

    def lewis_fit(self) -> tuple[float, float, float]:
        """The Lewis form with this section's B, T and area (the section's own if it is one).

        Returns
        -------
        a1, a3 : float
            Lewis coefficients, dimensionless.
        M : float
            Scale factor, m.

        Raises
        ------
        LewisError
            For a thin section, or when no Lewis form has this section's proportions.
        """
        if self.thin:
            raise LewisError('a thin (zero-beam) section has no Lewis form')
        if self.lewis is not None:
            return self.lewis
        return lewis_parameters(2.0 * self.half_breadth, self.draught, self.area_coefficient)


def _polygon(y, z):
    """(area, centroid z) of the half polygon keel -> ... -> waterline -> centre (0, 0)."""
    py = np.concatenate([y, [0.0]])
    pz = np.concatenate([z, [0.0]])
    cross = py * np.roll(pz, -1) - np.roll(py, -1) * pz
    a = 0.5 * np.sum(cross)
    cz = np.sum((pz + np.roll(pz, -1)) * cross) / (6.0 * a) if a != 0 else 0.0
    return a, cz


def _segments_intersect(p, q):
    """Boolean matrix: segment i of polyline-closed polygon p crosses segment j (proper crossings or
    touching), for non-adjacent pairs. p: (n, 2) closed polygon vertices.
    """
    a, b = p, np.roll(p, -1, axis=0)
    n = len(p)

    def orient(u, v, w):
        return (v[..., 0] - u[..., 0]) * (w[..., 1] - u[..., 1]) - (v[..., 1] - u[..., 1]) * (w[..., 0] - u[..., 0])

    A, B = a[:, None, :], b[:, None, :]
    C, D = a[None, :, :], b[None, :, :]
    d1, d2 = orient(C, D, A), orient(C, D, B)
    d3, d4 = orient(A, B, C), orient(A, B, D)
    scale = q
    eps = 1e-12 * scale * scale
    cross = (((d1 > eps) & (d2 < -eps) | (d1 < -eps) & (d2 > eps))
             & ((d3 > eps) & (d4 < -eps) | (d3 < -eps) & (d4 > eps)))
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing='ij')
    adjacent = (np.abs(i - j) <= 1) | (np.abs(i - j) == n - 1)
    return cross & ~adjacent


def validate_offsets(y: ArrayLike, z: ArrayLike, where: str) -> tuple[np.ndarray, np.ndarray]:
    """Check and normalise one half contour.

    Parameters
    ----------
    y, z : array_like
        The port half contour from keel to waterline, m (y >= 0, z <= 0, the last point at z = 0).
    where : str
        The station's name in messages.

    Returns
    -------
    y, z : numpy.ndarray
        The contour, m, with a flat bottom to the centreline added when the first point is off it.

    Raises
    ------
    HullError
        For fewer than 2 points, a non-finite offset, points above the waterline, to starboard, in
        waterline-to-keel order, touching the waterline or centreline twice, coinciding, a self-intersecting
        contour or one without immersed area.
    """
    y, z = np.asarray(y, float), np.asarray(z, float)
    if len(y) < 2:
        raise HullError(f'{where}: needs at least 2 offset points (keel to waterline), got {len(y)}')
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        raise HullError(f'{where}: offsets must be finite numbers')
    scale = max(float(np.max(np.abs(y))), float(np.max(np.abs(z))), 1e-9)
    tol = 1e-9 * scale
    if abs(z[0]) <= tol and z[-1] < -tol:
        raise HullError(f'{where}: points run from the waterline down; give them from the keel to the '
                        'waterline (z increasing towards z = 0 at the last point)')
    above = np.flatnonzero(z > tol)
    if above.size:
        i = int(above[0])
        raise HullError(f'{where}: point {i + 1} (y={y[i]:g}, z={z[i]:g} m) is above the waterline; '
                        'offsets are the immersed contour, z <= 0')
    starboard = np.flatnonzero(y < -tol)
    if starboard.size:
        i = int(starboard[0])
        raise HullError(f'{where}: point {i + 1} has y = {y[i]:g} m < 0: give the port half (y >= 0)')
    if abs(z[-1]) > tol:
        raise HullError(f'{where}: the last point (z = {z[-1]:g} m) must be on the waterline z = 0')
    z = z.copy()
    z[-1] = 0.0
    if y[-1] <= tol:
        raise HullError(f'{where}: the waterline point must have a half-breadth > 0 (got y = {y[-1]:g} m)')
    at_wl = np.flatnonzero(np.abs(z[:-1]) <= tol)
    if at_wl.size:
        raise HullError(f'{where}: point {int(at_wl[0]) + 1} already touches the waterline; only the last '
                        'point may be at z = 0')
    if y[0] > tol:      # half-breadth table: flat bottom from the centreline
        y, z = np.concatenate([[0.0], y]), np.concatenate([[z[0]], z])
    y = y.copy()
    y[0] = 0.0
    on_cl = np.flatnonzero(y[1:] <= tol)
    if on_cl.size:
        raise HullError(f'{where}: point {int(on_cl[0]) + 2} touches the centreline again; only the keel '
                        'point may have y = 0 (a section must be one piece)')
    seg = np.hypot(np.diff(y), np.diff(z))
    dup = np.flatnonzero(seg <= tol)
    if dup.size:
        raise HullError(f'{where}: points {int(dup[0]) + 1} and {int(dup[0]) + 2} coincide')
    poly = np.column_stack([np.concatenate([y, [0.0]]), np.concatenate([z, [0.0]])])
    hits = _segments_intersect(poly, scale)
    if np.any(hits):
        i, j = np.argwhere(hits)[0]
        raise HullError(f'{where}: the contour intersects itself (segment {min(i, j) + 1} crosses segment '
                        f'{max(i, j) + 1}, counting the waterline and centreline as closing segments)')
    area, _ = _polygon(y, z)
    if area <= 0:
        raise HullError(f'{where}: the contour encloses no immersed area in keel-to-waterline order '
                        '(it folds back over itself)')
    return y, z


@dataclass(frozen=True)
class Hydrostatics:
    """Hydrostatic particulars of the hull in the hull file's frame.

    Attributes
    ----------
    volume : float
        Displaced volume, m^3.
    lcb : float
        x of the centre of buoyancy, m.
    zb : float
        z of the centre of buoyancy, m (negative, below the waterline).
    keel_z : float
        z of the lowest point, m.
    it : float
        Transverse second moment of the waterplane about the centreline, m^4.
    waterplane_area : float
        Waterplane area, m^2.
    wetted_surface : float
        Wetted surface (girth integrated over the length), m^2.
    length : float
        Span of the stations, m.
    beam : float
        Largest waterline beam, m.
    draught : float
        Largest draught, m.
    """

    volume: float
    lcb: float          # x of the centre of buoyancy
    zb: float           # z of the centre of buoyancy (negative, below the waterline)
    keel_z: float       # z of the lowest point
    it: float           # transverse second moment of the waterplane about the centreline
    waterplane_area: float
    wetted_surface: float
    length: float       # span of the stations
    beam: float         # largest waterline beam
    draught: float      # largest draught

    @property
    def kb(self) -> float:
        """KB, the centre of buoyancy above the keel, m."""
        return self.zb - self.keel_z

    @property
    def bm(self) -> float:
        """BM = I_T / volume, the transverse metacentric radius, m."""
        return self.it / self.volume

    @property
    def km(self) -> float:
        """KM = KB + BM, the metacentre above the keel, m."""
        return self.kb + self.bm

    def gm(self, kg: float) -> float:
        """The metacentric height GM = KM - KG.

        Parameters
        ----------
        kg : float
            KG, the centre of gravity above the keel, m.

        Returns
        -------
        float
            GM, m.
        """
        return self.km - kg

    @property
    def block_coefficient(self) -> float:
        """Block coefficient C_B = volume / (L B T), dimensionless."""
        return self.volume / (self.length * self.beam * self.draught)


@dataclass(frozen=True)
class Hull:
    """A hull: its stations, its physical constants and its mass properties, SI.

    Attributes
    ----------
    name : str
        The hull's name.
    provenance : str
        Where its offsets come from.
    source : str
        The file (or description) it was read from, for messages.
    sections : tuple of Section
        The stations, in increasing x.
    rho : float
        Water density, kg/m^3 (None: not given).
    g : float
        Acceleration of gravity, m/s^2 (None: not given).
    mass_properties : dict
        Optional ``kg`` (KG, m above the keel), ``r44``, ``r66`` (radii of gyration, m), ``i46`` (kg m^2).
    fore_aft_symmetric : bool
        Declared mirror-symmetric about mid-length (checked on reading).
    """

    name: str
    provenance: str
    source: str
    sections: tuple
    rho: float = None
    g: float = None
    mass_properties: dict = field(default_factory=dict)
    fore_aft_symmetric: bool = False

    @property
    def x(self) -> np.ndarray:
        """The stations' x, m."""
        return np.array([s.x for s in self.sections])

    def hydrostatics(self) -> Hydrostatics:
        """The hull's :class:`Hydrostatics`, by the trapezoidal rule over the stations.

        Returns
        -------
        Hydrostatics
            Volume, centre of buoyancy, waterplane and main dimensions (m, m^2, m^3, m^4).

        Raises
        ------
        HullError
            When the hull has no displaced volume.
        """
        x = self.x
        area = np.array([s.area for s in self.sections])
        zc = np.array([s.centroid_z for s in self.sections])
        b = np.array([s.half_breadth for s in self.sections])
        girth = np.array([s.girth for s in self.sections])
        vol = float(np.trapezoid(area, x))
        if vol <= 0:
            raise HullError(f'{self.source}: the hull has no displaced volume')
        lcb = float(np.trapezoid(area * x, x)) / vol
        zb = float(np.trapezoid(area * zc, x)) / vol
        keel = min(float(np.min(s.z)) for s in self.sections if not s.empty)
        return Hydrostatics(volume=vol, lcb=lcb, zb=zb, keel_z=keel,
                            it=float(np.trapezoid(2.0 / 3.0 * b ** 3, x)),
                            waterplane_area=float(np.trapezoid(2 * b, x)),
                            wetted_surface=float(np.trapezoid(girth, x)),
                            length=float(x[-1] - x[0]), beam=float(2 * b.max()), draught=-keel)

    def is_fore_aft_symmetric(self, rtol: float = 1e-9) -> bool:
        """True if mirroring the stations about the mid-length gives the same sections.

        Parameters
        ----------
        rtol : float
            Relative tolerance, of the stations' span for positions and offsets.

        Returns
        -------
        bool
            Whether the hull is its own mirror image.
        """
        x = self.x
        mid = 0.5 * (x[0] + x[-1])
        scale = max(np.ptp(x), 1e-9)
        for s, t in zip(self.sections, reversed(self.sections)):
            if abs((s.x - mid) + (t.x - mid)) > rtol * scale or len(s.y) != len(t.y):
                return False
            if len(s.y) and not (np.allclose(s.y, t.y, rtol=rtol, atol=rtol * scale)
                                 and np.allclose(s.z, t.z, rtol=rtol, atol=rtol * scale)):
                return False
        return True


def thin_section(x: float, draught: float, label: str = '') -> Section:
    """A zero-beam section: a vertical plate of draught ``draught`` on the centreline at ``x``.

    Parameters
    ----------
    x : float
        Longitudinal position, m.
    draught : float
        Draught, m (> 0).
    label : str
        The station's name in messages.

    Returns
    -------
    Section
        The thin section.

    Raises
    ------
    HullError
        When the draught is not a finite number > 0.
    """
    if not (np.isfinite(draught) and draught > 0):
        raise HullError(f'{label}: a thin section needs a draught > 0 m (got {draught!r})')
    return Section(x=float(x), y=np.zeros(2), z=np.array([-float(draught), 0.0]), label=label, thin=True)


def lewis_section(x: float, beam: float, draught: float, sigma: float, label: str = '') -> Section:
    """A section given as a Lewis form of beam, draught and area coefficient.

    Parameters
    ----------
    x : float
        Longitudinal position, m.
    beam : float
        Waterline beam B, m.
    draught : float
        Draught T, m.
    sigma : float
        Area coefficient area / (B T).
    label : str
        The station's name in messages.

    Returns
    -------
    Section
        Its contour sampled at :data:`LEWIS_SAMPLES` points, with ``lewis`` = (a1, a3, M).

    Raises
    ------
    HullError
        When no Lewis form has these proportions.
    """
    try:
        a1, a3, m = lewis_parameters(beam, draught, sigma)
    except LewisError as exc:
        raise HullError(f'{label}: {exc}') from None
    y, z = lewis_contour(a1, a3, m, LEWIS_SAMPLES)
    return Section(x=float(x), y=y, z=z, lewis=(a1, a3, m), label=label)


def contour_corners(y: np.ndarray, z: np.ndarray, angle_deg: float) -> np.ndarray:
    """Indices of the interior vertices of the polyline (y, z) where it turns by more than ``angle_deg``.

    Parameters
    ----------
    y, z : numpy.ndarray
        The polyline, m.
    angle_deg : float
        Turning angle, deg.

    Returns
    -------
    numpy.ndarray
        Vertex indices (int).
    """
    ty, tz = np.diff(y), np.diff(z)
    ang = np.abs(np.angle((ty[1:] + 1j * tz[1:]) / (ty[:-1] + 1j * tz[:-1])))
    return np.flatnonzero(ang > np.radians(angle_deg)) + 1


def graded_points(n: int, fine_start: bool, fine_end: bool) -> np.ndarray:
    """N + 1 points in [0, 1], clustered (cosine law) towards the ends that are flagged.

    Parameters
    ----------
    n : int
        Number of intervals.
    fine_start, fine_end : bool
        Cluster towards 0, towards 1.

    Returns
    -------
    numpy.ndarray
        The n + 1 points, dimensionless.
    """
    t = np.linspace(0.0, 1.0, n + 1)
    if fine_start and fine_end:
        return 0.5 * (1.0 - np.cos(np.pi * t))
    if fine_end:
        return np.sin(0.5 * np.pi * t)
    if fine_start:
        return 1.0 - np.cos(0.5 * np.pi * t)
    return t
