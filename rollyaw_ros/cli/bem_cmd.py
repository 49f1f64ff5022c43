"""``rollyaw bem``: 3-D panel-method (Capytaine) coefficients from a hull file or a mesh file to a vessel
file (issue 14, docs/bem.md). Capytaine is imported only when the command runs.
"""
from __future__ import annotations

import argparse
import math
from collections.abc import Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike

from ..io.progress import add_progress_options, progress_choice
from ..io.vessel_file import load_vessel, write_vessel
from . import budget
from .common import (
    CliError,
    add_format_option,
    add_plot_output,
    finite_float,
    parse_omega,
    positive_float,
    write_columns,
)
from .strip_cmd import DEFAULT_G, DEFAULT_HEADINGS, DEFAULT_RHO, headings_option, mass_property, x_ref_option

COMPARED = ('A44', 'A66', 'B44', 'B66', 'F4')


def register(commands: argparse._SubParsersAction, plots: argparse._SubParsersAction) -> None:
    """Add this module's sub-commands to ``commands`` and its figures to ``plots``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The top-level sub-parser set.
    plots : argparse._SubParsersAction
        The sub-parser set under ``rollyaw plot``.
    """
    p = commands.add_parser(
        'bem', help='3-D panel method (Capytaine): sway, roll and yaw coefficients of a hull file (or a mesh '
        'file) in beam seas, to a vessel file')
    p.add_argument('hull', metavar='HULL', nargs='?', help='hull file (YAML rollyaw_hull/1 or CSV, as for '
                   'rollyaw strip); the panel mesh is generated from its stations')
    p.add_argument('--mesh', metavar='FILE', help='instead of HULL: a mesh file Capytaine reads (STL, GDF, Nemoh '
                   '.dat, ...), in the ship frame (x forward, y to port, z up, z = 0 the waterline, m)')
    p.add_argument('--omega', type=parse_omega, required=True, metavar='START:STOP:STEP|W1,W2,...',
                   help='wave frequencies of the coefficient table, rad/s (strictly increasing)')
    p.add_argument('--out', required=True, metavar='VESSEL.yaml', help='vessel file to write (SI)')
    p.add_argument('--kg', type=finite_float, metavar='M', help='KG, centre of gravity above the keel, m '
                   '(or mass_properties.kg in HULL)')
    p.add_argument('--r44', type=positive_float, metavar='M', help='roll radius of gyration about the x axis, m')
    p.add_argument('--r66', type=positive_float, metavar='M', help='yaw radius of gyration about the yaw axis, m')
    p.add_argument('--i46', type=finite_float, metavar='KG_M2', help='roll-yaw product of inertia, kg m^2 '
                   '(enters M as -I46, Eq. 7); required, write 0 if none')
    p.add_argument('--panel-size', type=positive_float, metavar='M',
                   help='panel size, m (default: the smallest of draught/8, beam/16 and the shortest '
                   'wavelength/8; docs/bem.md gives the measured convergence)')
    p.add_argument('--convergence', action='store_true',
                   help='also solve on a mesh with panels sqrt(2) times larger and report the change of A44, '
                   'A66, B44, B66, |F4| (an estimate of the mesh error)')
    p.add_argument('--headings', type=headings_option, default=DEFAULT_HEADINGS,
                   metavar='START:STOP:STEP|B1,B2,..|none',
                   help='relative headings beta of the heading table written into the vessel file, deg in [0, 180] '
                   '(180 head, 90 beam from starboard, 0 following; Capytaine wave directions; docs/underway.md); '
                   f'default {DEFAULT_HEADINGS}; none: beam seas only')
    p.add_argument('--water-depth', type=positive_float, metavar='M', help='finite water depth, m (default: deep)')
    p.add_argument('--lid', choices=('auto', 'on', 'off'), default='auto',
                   help='interior lid against irregular frequencies: auto (default: only when the highest '
                   'frequency reaches 0.8 of the first irregular frequency of sway, roll and yaw, estimated from '
                   'the beam and draught; below it the lid only adds its own mesh error: docs/bem.md), on, off')
    p.add_argument('--no-lid', action='store_true', help='no interior lid (the same as --lid off)')
    p.add_argument('--no-symmetry', action='store_true', help='solve the whole mesh (symmetry not used)')
    p.add_argument('--x-ref', type=x_ref_option, default='lcb', metavar='lcb|X',
                   help='x of the yaw axis in the hull frame, m, or lcb (default: the centre of buoyancy)')
    p.add_argument('--rho', type=positive_float, metavar='KG_M3',
                   help=f'water density, kg/m^3 (default: HULL rho, else {DEFAULT_RHO:g})')
    p.add_argument('--g', type=positive_float, metavar='M_S2',
                   help=f'gravity, m/s^2 (default: HULL g, else {DEFAULT_G:g})')
    p.add_argument('--b44-visc-fraction', type=finite_float, metavar='ZETA',
                   help='viscous roll damping B44* as a fraction of critical at the roll natural frequency')
    p.add_argument('--dataset-out', metavar='FILE.nc', help="also save Capytaine's own dataset (NetCDF, "
                   "Capytaine's conventions; rollyaw import capytaine reads it back)")
    add_progress_options(p)
    add_format_option(p)
    p.set_defaults(func=cmd_bem)

    p = plots.add_parser('coefficients', help='A44, B44, A66, B66, |F4|, arg F4 of one or more vessel files '
                         'against omega (e.g. rollyaw strip against rollyaw bem of the same hull)')
    p.add_argument('--vessel', action='append', required=True, metavar='FILE',
                   help='vessel file; repeat for more (each is drawn at its own table frequencies)')
    p.add_argument('--label', action='append', metavar='TEXT', help='legend label per --vessel (in order)')
    add_plot_output(p)
    p.set_defaults(func=cmd_plot_coefficients)


class _Masses:
    """Mass properties from the options, falling back on a hull file's mass_properties."""

    def __init__(self, args, hull):
        self.args, self.hull = args, hull

    def get(self, key, what):
        if self.hull is not None:
            return mass_property(self.args, self.hull, key, what)
        value = getattr(self.args, key)
        if value is None:
            raise CliError(f'missing --{key} ({what})')
        return float(value)


def mesh_hydrostatics(vertices: ArrayLike, faces: Iterable[Sequence[int]]) -> tuple[float, float, float]:
    """(volume, z_B, I_T) of a wetted mesh closed by the waterplane z = 0, from the divergence theorem.

    With a quadrature exact for quadratics on each triangle (edge midpoints): V = int z n_z dS,
    V z_B = int z^2/2 n_z dS, I_T = -int y^2 n_z dS over the hull (normals out of the body).

    Parameters
    ----------
    vertices : array_like
        (n, 3) vertices, m.
    faces : iterable of sequence of int
        Vertex indices of each face (3 or more, fanned into triangles).

    Returns
    -------
    tuple of float
        Volume (m^3), z_B (m), I_T (m^4).
    """
    v = np.asarray(vertices, float)
    vol = mom = it = 0.0
    for f in faces:
        f = [int(i) for i in f]
        for a, b, c in [(f[0], f[i], f[i + 1]) for i in range(1, len(f) - 1)]:
            pa, pb, pc = v[a], v[b], v[c]
            cross = 0.5 * np.cross(pb - pa, pc - pa)           # area times the unit normal
            mids = (0.5 * (pa + pb), 0.5 * (pb + pc), 0.5 * (pc + pa))
            vol += cross[2] * sum(m[2] for m in mids) / 3.0
            mom += cross[2] * sum(0.5 * m[2] ** 2 for m in mids) / 3.0
            it -= cross[2] * sum(m[1] ** 2 for m in mids) / 3.0
    return vol, mom / vol, it


def _mesh_particulars(body, rho, kg, r44, r66, i46):
    from ..bem.assemble import Particulars
    mesh = body.mesh
    merged = mesh.merged() if hasattr(mesh, 'merged') else mesh
    v = merged.vertices
    volume, zb, it = mesh_hydrostatics(v, merged.faces)
    keel = float(v[:, 2].min())
    bm = it / volume
    gm = (zb - keel) + bm - kg
    mass = rho * volume
    return Particulars(length=float(np.ptp(v[:, 0])), beam=float(np.ptp(v[:, 1])), draught=-keel, mass=mass,
                       zg=keel + kg, gm=gm, I44=mass * r44 ** 2, I66=mass * r66 ** 2, I46=i46), (zb - keel, bm)


def _relative_change(a, b):
    """Largest |a - b| / max(|b|, 0.1 max|b|) over the table, per compared coefficient."""
    out = {}
    for name in COMPARED:
        x, y = (np.abs(a[name]), np.abs(b[name]))
        scale = np.maximum(y, 0.1 * np.max(y))
        out[name] = float(np.max(np.abs(x - y) / scale))
    return out


def _summary(coef):
    r, y = coef.mode(4), coef.mode(6)
    return {'A44': coef.added_mass[:, r, r], 'A66': coef.added_mass[:, y, y], 'B44': coef.damping[:, r, r],
            'B66': coef.damping[:, y, y], 'F4': coef.excitation[:, r]}


def cmd_bem(args: argparse.Namespace) -> None:
    """Run ``rollyaw bem``.

    3-D panel method (Capytaine): sway, roll and yaw coefficients of a hull file (or a mesh file) in beam seas,
    to a vessel file.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw bem`` (see its ``--help``, units there).

    Raises
    ------
    CliError
        On a bad argument or input (printed as one line, exit status 2).
    """
    from ..bem.assemble import build_vessel, particulars_from_hull
    from ..bem.convention import ConventionError, from_capytaine
    from ..bem.solve import BemError, body_from_hull, body_from_mesh_file, default_panel_size, solve
    from ..io.hull_file import load_hull
    if (args.hull is None) == (args.mesh is None):
        raise CliError('give a HULL file or --mesh FILE (one of them)')
    omega = args.omega
    if len(omega) < 2 or np.any(np.diff(omega) <= 0):
        raise CliError('--omega needs at least 2 strictly increasing frequencies')
    if args.convergence and args.mesh:
        raise CliError('--convergence needs a HULL file: the panels of a --mesh file are fixed')
    if args.no_symmetry and args.mesh:
        raise CliError('--no-symmetry is for a HULL file: a --mesh file is solved with the symmetry it stores')
    if args.mesh:
        from ..io.files import MAX_DATA_BYTES, check_regular_file
        check_regular_file(args.mesh, CliError, 'mesh file', MAX_DATA_BYTES)
    hull = load_hull(args.hull) if args.hull else None
    rho = args.rho or (hull.rho if hull else None) or DEFAULT_RHO
    g = args.g or (hull.g if hull else None) or DEFAULT_G
    masses = _Masses(args, hull)
    kg = masses.get('kg', 'KG above the keel, m')
    r44 = masses.get('r44', 'roll radius of gyration, m')
    r66 = masses.get('r66', 'yaw radius of gyration, m')
    i46 = masses.get('i46', 'roll-yaw product of inertia, kg m^2; write 0 if none')
    depth = args.water_depth or math.inf
    from ..bem.solve import first_irregular_frequency, lid_needed
    lid_mode = 'off' if args.no_lid else args.lid
    if hull is not None:
        hs = hull.hydrostatics()
        if not hs.gm(kg) > 0:
            raise CliError(f'GM = KM - KG = {hs.km:.4g} - {kg:.4g} = {hs.gm(kg):.4g} m is not > 0 (unstable)')
        x_ref = hs.lcb if args.x_ref == 'lcb' else float(args.x_ref)
        lid = lid_needed(float(omega[-1]), hs.beam, hs.draught, g) if lid_mode == 'auto' else lid_mode == 'on'
        irregular = first_irregular_frequency(hs.beam, hs.draught, g)
        size = args.panel_size or default_panel_size(hull, float(omega[-1]), g)
        budget.check('bem', budget.bem(budget.bem_panels(hs.wetted_surface, hs.waterplane_area, size, lid),
                                       len(omega), args.convergence))

        def make(h):
            return body_from_hull(hull, h, x_ref, lid=lid, use_symmetry=not args.no_symmetry)
    else:
        size = args.panel_size
        x_ref = None if args.x_ref == 'lcb' else float(args.x_ref)
        lid = 'auto' if lid_mode == 'auto' else lid_mode == 'on'
        irregular = None

        def make(h):
            return body_from_mesh_file(args.mesh, x_ref, lid=lid, panel_size=h, omega_max=float(omega[-1]), g=g,
                                       check_panels=lambda n: budget.check('bem', budget.bem(n, len(omega))))
    import time
    t0 = time.perf_counter()
    try:
        body, shift, symmetry = make(size)
        n_built = int(body.mesh.nb_faces) + (int(body.lid_mesh.nb_faces) if body.lid_mesh is not None else 0)
        budget.check('bem', budget.bem(n_built, len(omega), args.convergence))
        headings = args.headings if not isinstance(args.headings, str) else headings_option(args.headings)
        ds, _ = solve(body, omega, rho, g, depth, progress=progress_choice(args),
                      headings=None if headings is None else np.radians(headings))
        x_rot = float(body.dofs['Roll'].rotation_center[0]) if hasattr(body.dofs['Roll'], 'rotation_center') \
            else x_ref - shift
        coef = from_capytaine(ds)
    except (BemError, ConventionError) as exc:
        raise CliError(str(exc)) from None
    seconds = time.perf_counter() - t0
    if x_ref is None:
        x_ref = x_rot
    if hull is not None:
        part = particulars_from_hull(hull, rho, kg, r44, r66, i46)
        hydro = f'V {hs.volume:.6g} m^3, KB {hs.kb:.5g} m, BM {hs.bm:.5g} m, GM {part.gm:.5g} m (from the stations)'
    else:
        part, (kb, bm) = _mesh_particulars(body, rho, kg, r44, r66, i46)
        hydro = f'V {part.mass / rho:.6g} m^3, KB {kb:.5g} m, BM {bm:.5g} m, GM {part.gm:.5g} m (from the mesh)'
        if not part.gm > 0:
            raise CliError(f'GM = {part.gm:.4g} m is not > 0 at KG {kg:g} m (unstable)')
    n_panels = int(body.mesh.nb_faces)
    n_lid = int(body.lid_mesh.nb_faces) if body.lid_mesh is not None else 0
    lid_note = (f' (--lid {lid_mode}' + (f': the highest frequency {float(omega[-1]):g} rad/s against the first '
                                         f'irregular frequency, about {irregular:.3g} rad/s' if irregular and
                                         lid_mode == 'auto' else '') + ')')
    conv_note = ''
    meta_conv = {}
    if args.convergence:
        coarse_size = (size or float(np.mean(body.mesh.faces_radiuses)) * math.sqrt(2)) * math.sqrt(2)
        try:
            body2, _, _ = make(coarse_size)
            ds2, _ = solve(body2, omega, rho, g, depth, progress=progress_choice(args))
        except (BemError, ConventionError) as exc:
            raise CliError(str(exc)) from None
        change = _relative_change(_summary(from_capytaine(ds2)), _summary(coef))
        conv_note = (f' Mesh check: {int(body2.mesh.nb_faces)} panels ({coarse_size:.3g} m) change '
                     + ', '.join(f'{k} {100 * v:.1f} %' for k, v in change.items())
                     + ' (first-order panels: the error of the finer mesh is about 2.4 times that).')
        meta_conv = {f'mesh_change_{k}_percent': round(100 * v, 2) for k, v in change.items()}
    visc = None
    visc_note = 'none'
    if args.b44_visc_fraction is not None:
        from ..core.viscous_estimates import fraction_of_critical
        b, wn, _ = fraction_of_critical(args.b44_visc_fraction, coef.omega, coef.added_mass[:, 1, 1], part.I44,
                                        part.mass * g * part.gm)
        visc = np.full(len(coef.omega), b)
        visc_note = f'{args.b44_visc_fraction:g} of critical at omega_n = {wn:.4g} rad/s'
    source = args.hull or args.mesh
    depth_text = 'deep water' if math.isinf(depth) else f'water depth {depth:g} m'
    provenance = (f'3-D panel method (Capytaine, indirect BEM, Delhommeau Green function) of {source}: '
                  f'{n_panels} hull panels of about {size:.3g} m' if size else
                  f'3-D panel method (Capytaine) of {source}: {n_panels} hull panels')
    provenance += (f', {"interior lid of " + str(n_lid) + " panels" if n_lid else "no lid"}{lid_note}, '
                   f'symmetry: {symmetry}; '
                   f'zero speed, {depth_text}; beam seas are waves travelling to port'
                   + ('' if headings is None else ', heading table at beta '
                      + ', '.join(f'{b:g}' for b in headings) + ' deg (Capytaine wave directions)')
                   + '; conventions converted by '
                   f'rollyaw_ros.bem.convention.from_capytaine. rho {rho:g} kg/m^3, g {g:g} m/s^2. Yaw axis at '
                   f'x = {x_ref:.6g} m. Hydrostatics: {hydro}. Inertia: r44 {r44:g} m, r66 {r66:g} m, '
                   f'I46 {i46:g} kg m^2. B44*: {visc_note}. Solved in {seconds:.1f} s.{conv_note}')
    try:
        vessel, notes = build_vessel(coef, part, name=(hull.name if hull else str(args.mesh)), source=str(args.out),
                                     provenance=provenance, b44_visc=visc)
    except ValueError as exc:
        raise CliError(str(exc)) from None
    if notes:
        vessel = _with_provenance(vessel, provenance + ' Note: ' + '; '.join(notes) + '.')
    write_vessel(vessel, args.out, header=f'written by rollyaw bem from {source}')
    check = load_vessel(args.out)
    for w in (*notes, *check.warnings):
        print(f'# warning: {w}')
    if args.dataset_out:
        from ..io.capytaine_nc import write_capytaine_dataset
        # the yaw axis in the dataset's own frame (the mesh of a fore-aft symmetric hull is centred on its middle)
        write_capytaine_dataset(ds, args.dataset_out, particulars=part, x_ref=x_rot, name=vessel.name)
    f4, f6 = vessel.F4, vessel.F6
    columns = {'omega_rad_per_s': vessel.omega, 'A44_kg_m2': vessel.table['A44'], 'A46_kg_m2': vessel.table['A46'],
               'A66_kg_m2': vessel.table['A66'], 'B44_kg_m2_per_s': vessel.table['B44'],
               'B44_visc_kg_m2_per_s': vessel.table['B44_visc'], 'B46_kg_m2_per_s': vessel.table['B46'],
               'B66_kg_m2_per_s': vessel.table['B66'], 'F4_abs_N_m_per_m': np.abs(f4),
               'F4_arg_deg': np.degrees(np.angle(f4)), 'F6_abs_N_m_per_m': np.abs(f6),
               'F6_arg_deg': np.degrees(np.angle(f6))}
    meta = {'source': str(source), 'vessel_file': str(args.out), 'hull_panels': n_panels, 'lid_panels': n_lid,
            'panel_size_m': round(size, 4) if size else 'from the mesh file', 'symmetry': symmetry,
            'water_depth_m': 'inf' if math.isinf(depth) else depth, 'x_ref_m': round(x_ref, 6),
            'GM_m': round(part.gm, 6), 'seconds': round(seconds, 2), **meta_conv,
            'convergence': 'see docs/bem.md; --convergence measures it on this hull' if not args.convergence
            else 'measured (mesh_change_*)'}
    write_columns(columns, args.format, meta=meta)


def cmd_plot_coefficients(args: argparse.Namespace) -> None:
    """Run ``rollyaw plot coefficients``.

    A44, B44, A66, B66, |F4|, arg F4 of one or more vessel files against omega (e.g. rollyaw strip against
    rollyaw bem of the same hull).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw plot coefficients`` (see its ``--help``, units there).

    Raises
    ------
    CliError
        On a bad argument or input (printed as one line, exit status 2).
    """
    from ..analysis.coefficient_plots import plot_coefficients
    from ..io.vessel_file import resolve_vessel_path
    vessels = [load_vessel(resolve_vessel_path(v)) for v in args.vessel]
    if args.label and len(args.label) != len(vessels):
        raise CliError(f'{len(args.label)} --label for {len(vessels)} --vessel')
    print(f'wrote {plot_coefficients(vessels, args.out, labels=args.label)}')


def _with_provenance(vessel, text):
    from dataclasses import replace
    return replace(vessel, provenance=text)
