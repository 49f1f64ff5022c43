"""Capytaine set-up and solution: the floating body (symmetric mesh, interior lid, sway/roll/yaw dofs) and
the radiation and beam-sea diffraction problems, frequency by frequency with a progress bar.

Capytaine (and xarray, rich) are imported inside the functions: importing this module costs nothing, so
``rollyaw --help`` and the node stay fast and free of them.
"""
from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError
from ..io.progress import progress_bar
from .convention import BEAM_SEAS_CAPYTAINE_RAD, CAPYTAINE_DOFS, MODES
from .mesh import hull_half_mesh

if TYPE_CHECKING:
    import capytaine as cpt
    import xarray

    from ..core.hull import Hull

DEFAULT_LID_FRACTION = 0.01     # the lid sits 1 % of the draught below the free surface


class BemError(InputError):
    """A BEM set-up that cannot be solved (no mesh, a mesh file Capytaine cannot read, ...)."""


@dataclass
class BemRun:
    """A solved case: the Capytaine dataset, the body, and facts for the provenance.

    Attributes
    ----------
    dataset : xarray.Dataset
        Capytaine's own dataset (its conventions).
    body : capytaine.FloatingBody
        The solved body.
    x_ref : float
        Yaw axis in the hull (or mesh file) frame, m.
    shift : float
        The mesh was moved by -shift in x (to centre a fore-aft symmetry plane), m.
    n_panels : int
        Hull panels, both halves.
    n_lid_panels : int
        Lid panels.
    symmetry : str
        The symmetries used.
    lid_z : float
        z of the lid, m.
    seconds : float
        Wall time of the solve, s.
    info : dict
        Further facts for the provenance.
    """

    dataset: object
    body: object
    x_ref: float                 # yaw axis in the hull (or mesh file) frame, m
    shift: float                 # the mesh was moved by -shift in x (to centre a fore-aft symmetry plane)
    n_panels: int                # hull panels, both halves
    n_lid_panels: int
    symmetry: str
    lid_z: float
    seconds: float
    info: dict = field(default_factory=dict)


LID_AUTO_FRACTION = 0.8         # --lid auto: a lid when omega_max reaches this fraction of the first irregular one


def first_irregular_frequency(beam: float, draught: float, g: float = 9.81) -> float:
    """A lower estimate of the first irregular frequency of the sway, roll and yaw problems of a hull.

    The first antisymmetric eigenfrequency of the interior Dirichlet problem of the box that contains its
    sections, K = k coth(k T), k = 2 pi / B (1.76 rad/s for B = 20 m, T = 10 m; a finer section has a smaller
    interior and higher eigenfrequencies).

    Parameters
    ----------
    beam, draught : float
        Waterline beam and draught, m.
    g : float
        Gravity, m/s^2.

    Returns
    -------
    float
        The frequency, rad/s.
    """
    k = 2.0 * math.pi / float(beam)
    return math.sqrt(float(g) * k / math.tanh(k * float(draught)))


def lid_needed(omega_max: float, beam: float, draught: float, g: float = 9.81) -> bool:
    """``--lid auto``: True when the highest frequency reaches 0.8 of :func:`first_irregular_frequency`.

    Below that the source formulation is unique and the lid only adds its own discretization error (docs/bem.md:
    A66 of the 150 x 20 x 10 m box at 1.3 rad/s 4.6 % off the converged value with it at 1.25 m panels,
    0.9 % without).

    Parameters
    ----------
    omega_max : float
        Highest frequency, rad/s.
    beam, draught : float
        Waterline beam and draught, m.
    g : float
        Gravity, m/s^2.

    Returns
    -------
    bool
        Whether a lid is needed.
    """
    return float(omega_max) >= LID_AUTO_FRACTION * first_irregular_frequency(beam, draught, g)


def default_panel_size(hull_or_dims: Hull | tuple[float, float, float], omega_max: float, g: float = 9.81) -> float:
    """A sensible panel size: the smallest of T/8, B/16 and an eighth of the shortest wavelength asked for.

    Capytaine's own resolution warning. Measured at the shortest wavelength, 1.3 rad/s (docs/bem.md): with the
    lid only where it is needed (:func:`lid_needed`) A44, A66, B66 and |F4| of the 150 x 20 x 10 m box are within
    1 % and B44 within 2 % of the converged value; with the lid at 1.3 rad/s A66 is 4.6 % off.

    Parameters
    ----------
    hull_or_dims : Hull or tuple of float
        A hull, or (length, beam, draught) in m.
    omega_max : float
        Highest frequency, rad/s.
    g : float
        Gravity, m/s^2.

    Returns
    -------
    float
        Panel size, m.
    """
    if hasattr(hull_or_dims, 'hydrostatics'):
        hs = hull_or_dims.hydrostatics()
        beam, draught = hs.beam, hs.draught
    else:
        _, beam, draught = hull_or_dims
    wavelength = 2.0 * math.pi * g / omega_max ** 2
    return float(min(draught / 8.0, beam / 16.0, wavelength / 8.0))


def _capytaine():
    import logging

    import capytaine as cpt
    logging.getLogger('capytaine').setLevel(logging.ERROR)   # its warnings become our messages
    return cpt


def body_from_hull(hull: Hull, panel_size: float, x_ref: float, lid: bool = True, use_symmetry: bool = True
                   ) -> tuple[cpt.FloatingBody, float, str]:
    """A Capytaine FloatingBody from the hull's stations.

    The port half mesh mirrored (plane y = 0), also about the mid-length when the hull is fore-aft symmetric,
    dofs Sway, Roll (about the x axis at the waterline) and Yaw (about the vertical at ``x_ref``).

    Parameters
    ----------
    hull : Hull
        The hull.
    panel_size : float
        Panel size, m.
    x_ref : float
        Yaw axis x in the hull frame, m.
    lid : bool
        Add an interior lid (irregular frequencies).
    use_symmetry : bool
        Use the port/starboard (and fore-aft) symmetry.

    Returns
    -------
    tuple
        (body, shift m, symmetry).
    """
    cpt = _capytaine()
    from capytaine.meshes.symmetric_meshes import ReflectionSymmetricMesh
    half = hull_half_mesh(hull, panel_size, use_fore_aft_symmetry=use_symmetry)
    shift = half.x_mid if half.fore_aft else 0.0
    verts = half.vertices - np.array([shift, 0.0, 0.0])
    mesh = cpt.Mesh(verts, [list(f) for f in half.faces], name=hull.name, auto_clean=False, auto_check=False)
    symmetry = 'none'
    if use_symmetry:
        if half.fore_aft:
            mesh = ReflectionSymmetricMesh(mesh, plane='yOz')
        mesh = ReflectionSymmetricMesh(mesh, plane='xOz', name=hull.name)
        symmetry = 'port-starboard and fore-aft' if half.fore_aft else 'port-starboard'
    else:
        mirrored = mesh.mirrored('xOz')
        mesh = mesh.join_meshes(mirrored, name=hull.name)
    return _finish_body(cpt, mesh, x_ref - shift, lid, hull.hydrostatics().draught, panel_size), shift, symmetry


def body_from_mesh_file(path: str | Path, x_ref: float | None, lid: bool | str = True, panel_size: float | None = None,
                        check_panels: Callable[[float], object] | None = None, omega_max: float | None = None,
                        g: float = 9.81) -> tuple[cpt.FloatingBody, float, str]:
    """A Capytaine FloatingBody from a mesh file Capytaine can read (STL, GDF, Nemoh .dat, ...).

    In this project's frame (x forward, y to port, z up, z = 0 the waterline); only the part below z = 0 is
    kept. The body's ``rollyaw_lid`` attribute says whether it has a lid.

    Parameters
    ----------
    path : str or pathlib.Path
        The mesh file.
    x_ref : float or None
        Yaw axis x, m, or None for the centre of buoyancy.
    lid : bool or str
        Add a lid; ``'auto'``: :func:`lid_needed` at ``omega_max`` with the mesh's beam and draught.
    panel_size : float or None
        Lid panel size, m (None: the mean panel size of the file).
    check_panels : callable or None
        Called with an upper bound of the panel count (the file's panels plus a lid over the bounding rectangle
        of the waterplane) before the lid is built, so that a budget can refuse a tiny ``panel_size`` first.
    omega_max : float or None
        Highest frequency, rad/s (for ``lid='auto'``).
    g : float
        Gravity, m/s^2.

    Returns
    -------
    tuple
        (body, shift m (0), symmetry).

    Raises
    ------
    BemError
        When Capytaine cannot read the file or no panel lies below the waterline.
    """
    cpt = _capytaine()
    try:
        mesh = cpt.load_mesh(str(path))
    except Exception as exc:  # noqa: BLE001 - any reader failure is the user's file
        raise BemError(f'{path}: Capytaine cannot read this mesh ({type(exc).__name__})') from None
    mesh = mesh.immersed_part()
    if mesh.nb_faces == 0:
        raise BemError(f'{path}: no panel below the waterline z = 0 (the mesh must be in the ship frame)')
    probe = cpt.FloatingBody(mesh)
    if x_ref is None:
        x_ref = float(probe.center_of_buoyancy[0])
    draught = -float(mesh.vertices[:, 2].min())
    h = panel_size or float(np.mean(mesh.faces_radiuses) * math.sqrt(2))
    if check_panels is not None:             # with lid='auto' the bound counts a lid (pessimistic, as budgets are)
        v = mesh.vertices
        waterplane_bound = float(np.ptp(v[:, 0])) * 2.0 * float(np.max(np.abs(v[:, 1])))
        check_panels(int(mesh.nb_faces) + (waterplane_bound / h ** 2 if lid else 0.0))
    if lid == 'auto':
        v = np.asarray(mesh.vertices)
        lid = lid_needed(omega_max, float(np.ptp(v[:, 1])), -float(v[:, 2].min()), g)
    from capytaine.meshes.symmetric_meshes import ReflectionSymmetricMesh
    symmetry = 'none (mesh file)'
    if isinstance(mesh, ReflectionSymmetricMesh):
        symmetry = 'from the mesh file: ' + ' and '.join(
            {'xOz': 'port-starboard', 'yOz': 'fore-aft'}[m.plane]
            for m in (mesh, mesh.half) if isinstance(m, ReflectionSymmetricMesh))
    return _finish_body(cpt, mesh, x_ref, lid, draught, h), 0.0, symmetry


def _finish_body(cpt, mesh, x_rot, lid, draught, panel_size):
    lid_mesh = None
    if lid:
        lid_mesh = mesh.generate_lid(z=-DEFAULT_LID_FRACTION * draught, faces_max_radius=panel_size / math.sqrt(2))
        if lid_mesh.nb_faces == 0:
            lid_mesh = None
    dofs = cpt.rigid_body_dofs(only=[CAPYTAINE_DOFS[m] for m in MODES], rotation_center=(x_rot, 0.0, 0.0))
    return cpt.FloatingBody(mesh=mesh, lid_mesh=lid_mesh, dofs=dofs, name=mesh.name or 'hull')


def solve(body: cpt.FloatingBody, omega: ArrayLike, rho: float = 1025.0, g: float = 9.81,
          water_depth: float = math.inf, progress: bool | None = None, keep_details: bool = False,
          headings: ArrayLike | None = None) -> tuple[xarray.Dataset, list]:
    """Solve radiation (Sway, Roll, Yaw) and beam-sea diffraction at each ``omega`` with Capytaine.

    ``headings`` adds a diffraction problem per heading (cheap: the matrices are factorized once per
    frequency).

    Parameters
    ----------
    body : capytaine.FloatingBody
        The body.
    omega : array_like
        Wave frequencies, rad/s.
    rho : float
        Water density, kg/m^3.
    g : float
        Gravity, m/s^2.
    water_depth : float
        Water depth, m (inf: deep water).
    progress : bool or None
        A progress bar on stderr, one step per frequency (None: only when stderr is a terminal;
        :func:`rollyaw_ros.io.progress.progress_bar`).
    keep_details : bool
        Keep the potentials in the results.
    headings : array_like or None
        Relative headings beta, rad (docs/underway.md; Capytaine's wave directions are the same angles).

    Returns
    -------
    tuple
        (dataset, results): Capytaine's own dataset (its conventions; convert it with
        :func:`.convention.from_capytaine`) and the result objects.

    Raises
    ------
    BemError
        For frequencies not finite and > 0 rad/s, or when Capytaine fails at a frequency.
    """
    cpt = _capytaine()
    omega = np.atleast_1d(np.asarray(omega, float))
    if np.any(omega <= 0) or not np.all(np.isfinite(omega)):
        raise BemError('frequencies must be finite and > 0 rad/s')
    solver = cpt.BEMSolver()
    depth = float(water_depth)
    directions = [BEAM_SEAS_CAPYTAINE_RAD]
    for b in ([] if headings is None else np.atleast_1d(np.asarray(headings, float))):
        if abs(float(b) - BEAM_SEAS_CAPYTAINE_RAD) > 1e-12 and float(b) not in directions:
            directions.append(float(b))
    results = []
    with progress_bar(f'BEM {body.mesh.nb_faces} panels', len(omega), progress) as bar:
        for w in omega:
            problems = [cpt.RadiationProblem(body=body, omega=float(w), radiating_dof=d, rho=rho, g=g,
                                             water_depth=depth) for d in body.dofs]
            problems += [cpt.DiffractionProblem(body=body, omega=float(w), wave_direction=d, rho=rho, g=g,
                                                water_depth=depth) for d in directions]
            res = solver.solve_all(problems, progress_bar=False, keep_details=keep_details, _check_wavelength=False)
            failed = [r for r in res if type(r).__name__.startswith('Failed')]
            if failed:
                raise BemError(f'Capytaine failed at omega {w:g} rad/s: {failed[0].exception}')
            results.extend(res)
            bar.advance()
    dataset = cpt.assemble_dataset(results, hydrostatics=False)
    return dataset, results


def run_hull(hull: Hull, omega: ArrayLike, panel_size: float, x_ref: float, rho: float = 1025.0, g: float = 9.81,
             water_depth: float = math.inf, lid: bool = True, use_symmetry: bool = True, progress: bool | None = None,
             keep_details: bool = False, headings: ArrayLike | None = None) -> BemRun:
    """Mesh ``hull``, solve, and return a :class:`BemRun`.

    Parameters
    ----------
    hull : Hull
        The hull.
    omega : array_like
        Wave frequencies, rad/s.
    panel_size : float
        Panel size, m.
    x_ref : float
        Yaw axis x in the hull frame, m.
    rho, g, water_depth : float
        Water density (kg/m^3), gravity (m/s^2), depth (m).
    lid, use_symmetry : bool
        As :func:`body_from_hull`.
    progress, keep_details : bool or None, bool
        As :func:`solve`.
    headings : array_like or None
        Relative headings, rad.

    Returns
    -------
    BemRun
        The solved case.
    """
    t0 = time.perf_counter()
    body, shift, symmetry = body_from_hull(hull, panel_size, x_ref, lid=lid, use_symmetry=use_symmetry)
    ds, results = solve(body, omega, rho, g, water_depth, progress, keep_details, headings)
    return BemRun(ds, body, x_ref, shift, int(body.mesh.nb_faces),
                  int(body.lid_mesh.nb_faces) if body.lid_mesh is not None else 0, symmetry,
                  -DEFAULT_LID_FRACTION * hull.hydrostatics().draught if lid else float('nan'),
                  time.perf_counter() - t0, {'results': results if keep_details else None})
