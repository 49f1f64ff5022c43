"""A 3-D panel mesh of the wetted hull from the stations of a ``rollyaw_hull/1`` file (numpy only).

Frame (SPEC section 1): x forward, y to port, z up, z = 0 the still-water level. Only the port half
(y >= 0) is built; the starboard half is its mirror image (the solver uses the symmetry).

- **Girth**: every station's half contour (keel -> waterline) is resampled at the same normalized arc
  lengths, so neighbouring stations join by quadrilaterals. The distribution is that of the station with
  the longest girth: its corners (turns > 15 degrees) are kept and the points clustered towards the
  waterline and the corners (cosine law), as for the 2-D Frank panels; on the other stations the point
  nearest each of their own corners is moved onto it, so a box stays a box.
- **Length**: each girth line is interpolated between the stations by PCHIP in x (monotone, no overshoot;
  a prismatic body stays prismatic), at a spacing of about the panel size, clustered towards the ends.
- **Ends**: a thin end station (zero beam, full draught: a stem) closes the hull on the centreline plane;
  an empty end station closes it to the point (x_end, 0, 0) at the waterline; an end station with area (a
  transom, the end of a box) gets a flat end cap, meshed in rings towards the centroid of the section.

Faces are ordered so that the normals point out of the body into the water (checked by the volume).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator

from ..core.hull import Hull, HullError, contour_corners, graded_points

CORNER_DEG = 15.0


@dataclass(frozen=True)
class HalfMesh:
    """The port half of the wetted hull.

    Attributes
    ----------
    vertices : numpy.ndarray
        (n, 3) vertices, m.
    faces : list
        Lists of 3 or 4 vertex indices.
    x_mid : float
        The hull is fore-aft symmetric about this x (m) when ``fore_aft`` is True.
    fore_aft : bool
        Only the aft half (x <= x_mid) is in the mesh, to be mirrored.
    panel_size : float
        The panel size asked for, m.
    """

    vertices: np.ndarray
    faces: list
    x_mid: float                  # the hull is fore-aft symmetric about this x when ``fore_aft`` is True
    fore_aft: bool                # only the aft half (x <= x_mid) is in the mesh, to be mirrored
    panel_size: float

    @property
    def n_faces(self) -> int:
        """The number of faces."""
        return len(self.faces)

    def face_geometry(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(centres m, unit normals out of the body, areas m^2) of the faces (quads split into 2 triangles)."""
        cen, nor, area = [], [], []
        v = self.vertices
        for f in self.faces:
            tris = [(f[0], f[1], f[2])] + ([(f[0], f[2], f[3])] if len(f) == 4 else [])
            n_sum, c_sum, a_sum = np.zeros(3), np.zeros(3), 0.0
            for a, b, c in tris:
                cr = 0.5 * np.cross(v[b] - v[a], v[c] - v[a])
                ar = np.linalg.norm(cr)
                n_sum += cr
                c_sum += ar * (v[a] + v[b] + v[c]) / 3.0
                a_sum += ar
            cen.append(c_sum / a_sum if a_sum > 0 else v[list(f)].mean(axis=0))
            nor.append(n_sum / np.linalg.norm(n_sum) if np.linalg.norm(n_sum) > 0 else n_sum)
            area.append(np.linalg.norm(n_sum))
        return np.array(cen), np.array(nor), np.array(area)

    def volume(self) -> float:
        """Displaced volume of the whole (both halves, whole length) hull, m^3, from the divergence theorem."""
        c, n, a = self.face_geometry()
        half = float(np.sum(c[:, 2] * n[:, 2] * a))
        return 2.0 * half * (2.0 if self.fore_aft else 1.0)


def _fractions(y, z, n):
    """The n + 1 normalized arc lengths in [0, 1] along the half contour, kept at corners, clustered towards
    the waterline and the corners (the reference distribution).
    """
    seg = np.hypot(np.diff(y), np.diff(z))
    s = np.concatenate(([0.0], np.cumsum(seg)))
    keep = np.concatenate(([0], contour_corners(y, z, CORNER_DEG), [len(y) - 1]))
    stretches = np.diff(s[keep])
    counts = np.maximum(1, np.round(n * stretches / s[-1]).astype(int))
    while counts.sum() > n and counts.max() > 1:           # keep exactly n panels
        counts[np.argmax(counts)] -= 1
    while counts.sum() < n:
        counts[np.argmax(stretches / counts)] += 1
    v_keel = abs(z[1] - z[0]) > np.tan(np.radians(CORNER_DEG)) * abs(y[1] - y[0])
    parts = []
    for i, m in enumerate(counts):
        t = graded_points(int(m), fine_start=(i > 0 or v_keel), fine_end=True)
        parts.append(s[keep[i]] + t[:-1] * stretches[i])
    return np.concatenate(parts + [[s[-1]]]) / s[-1]


def _resample(y, z, frac):
    """Points of the half contour (y, z) at the normalized arc lengths ``frac``, the nearest point moved
    onto each corner of this contour.
    """
    seg = np.hypot(np.diff(y), np.diff(z))
    s = np.concatenate(([0.0], np.cumsum(seg)))
    t = frac.copy()
    for c in contour_corners(y, z, CORNER_DEG):
        fc = s[c] / s[-1]
        i = int(np.argmin(np.abs(t[1:-1] - fc))) + 1
        if t[i - 1] < fc < t[i + 1]:
            t[i] = fc
    return np.interp(t * s[-1], s, y), np.interp(t * s[-1], s, z)


def _x_nodes(x0, x1, h, cluster_start, cluster_end):
    """Nodes from x0 to x1 at a spacing of about h, half-cosine clustered towards the flagged ends."""
    n = max(2, int(np.ceil((x1 - x0) / h)))
    t = np.linspace(0.0, 1.0, n + 1)
    if cluster_start and cluster_end:
        g = 0.5 * (1.0 - np.cos(np.pi * t))
    elif cluster_end:
        g = np.sin(0.5 * np.pi * t)
    elif cluster_start:
        g = 1.0 - np.cos(0.5 * np.pi * t)
    else:
        g = t
    g = 0.5 * (t + g)                   # half clustering: end panels about half the size of the middle ones
    return x0 + (x1 - x0) * g


def _cap(contour_y, contour_z, x, h, index0):
    """Vertices and faces of a flat end cap at ``x`` (the section's port half), in rings to its centroid."""
    b = contour_y[-1]
    zk = contour_z[0]
    n_top = max(1, int(np.ceil(b / h)))
    n_cl = max(1, int(np.ceil(-zk / h)))
    top = np.linspace(b, 0.0, n_top + 1)[1:]                 # waterline from the side to the centre
    cl = np.linspace(0.0, zk, n_cl + 1)[1:-1]                # centreline down, without the keel point
    ring_y = np.concatenate([contour_y, top, np.zeros(len(cl))])
    ring_z = np.concatenate([contour_z, np.zeros(len(top)), cl])
    area2 = ring_y * np.roll(ring_z, -1) - np.roll(ring_y, -1) * ring_z
    a = 0.5 * np.sum(area2)
    cy = np.sum((ring_y + np.roll(ring_y, -1)) * area2) / (6 * a)
    cz = np.sum((ring_z + np.roll(ring_z, -1)) * area2) / (6 * a)
    reach = float(np.max(np.hypot(ring_y - cy, ring_z - cz)))
    n_rings = max(1, int(np.ceil(reach / h)))
    m = len(ring_y)
    verts = []
    for r in range(n_rings):
        f = 1.0 - r / n_rings
        verts.extend(zip(np.full(m, x), cy + f * (ring_y - cy), cz + f * (ring_z - cz)))
    verts.append((x, cy, cz))
    centre = index0 + n_rings * m
    faces = []
    for r in range(n_rings):
        for j in range(m):
            a0, a1 = index0 + r * m + j, index0 + r * m + (j + 1) % m
            if r + 1 < n_rings:
                b0, b1 = a0 + m, a1 + m
                faces.append([a0, a1, b1, b0])
            else:
                faces.append([a0, a1, centre])
    return np.array(verts), faces


def hull_half_mesh(hull: Hull, panel_size: float, use_fore_aft_symmetry: bool = True) -> HalfMesh:
    """The port half of the wetted surface of ``hull`` with panels of about ``panel_size``.

    With ``use_fore_aft_symmetry`` and a fore-aft symmetric hull only the aft half (x <= the mid-length) is
    meshed and ``fore_aft`` is set.

    Parameters
    ----------
    hull : Hull
        A :class:`~rollyaw_ros.core.hull.Hull`.
    panel_size : float
        Panel size, m.
    use_fore_aft_symmetry : bool
        Mesh only the aft half of a fore-aft symmetric hull.

    Returns
    -------
    HalfMesh
        The half mesh, m.

    Raises
    ------
    HullError
        When the panel size is not > 0 or no station has area.
    """
    h = float(panel_size)
    if not h > 0:
        raise HullError(f'panel size must be > 0 m, got {panel_size!r}')
    secs = list(hull.sections)
    x = hull.x
    full = [s for s in secs if not s.empty and not s.thin]
    if not full:
        raise HullError(f'{hull.source}: no station with area to mesh')
    ref = max(full, key=lambda s: s.girth)
    n_girth = max(4, int(np.ceil(0.5 * ref.girth / h)))
    frac = _fractions(ref.y, ref.z, n_girth)
    ys, zs = [], []
    for s in secs:
        if s.empty:
            ys.append(np.zeros(n_girth + 1))
            zs.append(np.zeros(n_girth + 1))
        elif s.thin:
            ys.append(np.zeros(n_girth + 1))
            zs.append(-s.draught * (1.0 - frac))
        else:
            yy, zz = _resample(s.y, s.z, frac)
            ys.append(yy)
            zs.append(zz)
    ys, zs = np.array(ys), np.array(zs)                       # (stations, girth points)
    fore_aft = bool(use_fore_aft_symmetry and hull.is_fore_aft_symmetric())
    x_mid = 0.5 * (x[0] + x[-1])
    closed = (secs[0].empty or secs[0].thin, secs[-1].empty or secs[-1].thin)
    if fore_aft:
        xn = _x_nodes(x[0], x_mid, h, True, False)
    else:
        xn = _x_nodes(x[0], x[-1], h, True, True)
    if len(x) == 2:
        yn = ys[0][None, :] + (xn[:, None] - x[0]) / (x[1] - x[0]) * (ys[1] - ys[0])[None, :]
        zn = zs[0][None, :] + (xn[:, None] - x[0]) / (x[1] - x[0]) * (zs[1] - zs[0])[None, :]
    else:
        yn = PchipInterpolator(x, ys, axis=0)(xn)
        zn = PchipInterpolator(x, zs, axis=0)(xn)
    yn = np.maximum(yn, 0.0)
    yn[:, 0] = 0.0                                            # the keel line stays on the centreline
    zn[:, -1] = 0.0                                           # the waterline stays on the still-water level
    nx, ng = yn.shape
    verts = np.column_stack([np.repeat(xn, ng), yn.ravel(), zn.ravel()])
    faces = []
    for k in range(nx - 1):
        for i in range(ng - 1):
            a, b = k * ng + i, k * ng + i + 1
            c, d = (k + 1) * ng + i + 1, (k + 1) * ng + i
            quad = [a, b, c, d]
            pts = verts[quad]
            if np.linalg.norm(np.cross(pts[2] - pts[0], pts[3] - pts[1])) < 1e-12 * h * h:
                continue                                      # collapsed (at a pointed end)
            faces.append(quad)
    verts = [verts]
    n_v = len(verts[0])
    ends = [(0, closed[0])] if fore_aft else [(0, closed[0]), (nx - 1, closed[1])]
    for k, is_closed in ends:
        if is_closed:
            continue
        cv, cf = _cap(yn[k], zn[k], xn[k], h, n_v)
        if k == 0:
            cf = [f[::-1] for f in cf]
        verts.append(cv)
        faces.extend(cf)
        n_v += len(cv)
    mesh = HalfMesh(np.concatenate(verts), faces, float(x_mid), fore_aft, h)
    if mesh.volume() < 0:
        mesh = HalfMesh(mesh.vertices, [f[::-1] for f in faces], mesh.x_mid, fore_aft, h)
    return mesh
