"""``rollyaw strip``: strip theory from a hull file to a vessel file (issue 7, docs/strip_theory.md)."""
from __future__ import annotations

import argparse
import csv
import math
from typing import TYPE_CHECKING

import numpy as np

from ..core.errors import excerpt
from ..core.viscous_estimates import fraction_of_critical, ikeda
from ..io.files import MAX_G_M_PER_S2, MAX_LENGTH_M, MAX_RHO_KG_PER_M3
from ..io.hull_file import MAX_I46_KG_M2, load_hull
from ..io.vessel_file import load_vessel, write_vessel
from ..strip.integrate import build_vessel, integrate, panel_summary
from . import budget
from .common import CliError, add_format_option, number, parse_grid, parse_omega, write_columns

if TYPE_CHECKING:
    from ..core.hull import Hull

DEFAULT_RHO = 1025.0
DEFAULT_G = 9.81
RADIUS = number(0.0, MAX_LENGTH_M, low_open=True)


def x_ref_option(text: str) -> float | str:
    """--x-ref: 'lcb' or the station x of the yaw axis, m.

    Parameters
    ----------
    text : str
        The argument.

    Returns
    -------
    float or str
        x, m, or 'lcb'.

    Raises
    ------
    argparse.ArgumentTypeError
        When it is neither 'lcb' nor a finite number within the largest length.
    """
    if text == 'lcb':
        return text
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--x-ref {excerpt(text)}: expected 'lcb' or a station x in m") from None
    if not (math.isfinite(value) and abs(value) <= MAX_LENGTH_M):
        raise argparse.ArgumentTypeError(f'--x-ref must be finite and at most {MAX_LENGTH_M:g} m in magnitude')
    return value


DEFAULT_HEADINGS = '0:180:15'


def headings_option(text: str) -> np.ndarray | None:
    """--headings: 'none', or relative headings in degrees (START:STOP:STEP or a list) in [0, 180].

    Parameters
    ----------
    text : str
        The argument.

    Returns
    -------
    numpy.ndarray or None
        At least 2 distinct headings, deg, ascending; None for 'none'.

    Raises
    ------
    argparse.ArgumentTypeError
        For a heading above 180 deg or fewer than 2 headings.
    """
    if text.strip() == 'none':
        return None
    values = parse_grid(text, '--headings', 'deg', allow_zero=True, max_count=361)
    if np.any(values > 180):
        raise argparse.ArgumentTypeError('--headings: relative headings must be in [0, 180] deg (the port side is '
                                         'the mirror image)')
    values = np.unique(values)
    if values.size < 2:
        raise argparse.ArgumentTypeError('--headings: give at least 2 headings, or none')
    return values


def panels_option(text: str) -> int | str:
    """--panels: 'auto' or a whole number of Frank panels per half section in [4, 400].

    Parameters
    ----------
    text : str
        The argument.

    Returns
    -------
    int or str
        The number, or 'auto'.
    """
    if text == 'auto':
        return text
    return number(4, 400, integer=True)(text)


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
        'strip', help='strip theory (Salvesen-Tuck-Faltinsen; Frank close-fit or Lewis sections): '
        'a hull file to a vessel file')
    p.add_argument('hull', metavar='HULL', help='hull file: YAML (rollyaw_hull/1) or CSV of offsets / Lewis '
                   'sections, lengths in m (docs/strip_theory.md)')
    p.add_argument('--omega', type=parse_omega, required=True, metavar='START:STOP:STEP|W1,W2,...',
                   help='wave frequencies of the coefficient table, rad/s (strictly increasing)')
    p.add_argument('--out', required=True, metavar='VESSEL.yaml', help='vessel file to write (SI)')
    p.add_argument('--kg', type=number(-MAX_LENGTH_M, MAX_LENGTH_M), metavar='M', help='KG, centre of gravity '
                   'above the keel, m (or mass_properties.kg in HULL)')
    p.add_argument('--r44', type=RADIUS, metavar='M', help='roll radius of gyration about the x axis, m')
    p.add_argument('--r66', type=RADIUS, metavar='M', help='yaw radius of gyration about the yaw axis, m')
    p.add_argument('--i46', type=number(-MAX_I46_KG_M2, MAX_I46_KG_M2), metavar='KG_M2',
                   help='roll-yaw product of inertia, kg m^2 (enters M as -I46, Eq. 7); required, write 0 if none')
    p.add_argument('--method', choices=('frank', 'lewis'), default='frank',
                   help='2-D sections: frank (close-fit panels, default) or lewis (Lewis form of each '
                   "section's B, T, area; Ursell-Tasai multipoles)")
    p.add_argument('--panels', type=panels_option, default='auto', metavar='N|auto',
                   help='Frank panels per half section, or auto (default): doubled from 32 until the 2-D '
                   'coefficients change by <= 1 %% at every requested frequency (at most 256)')
    p.add_argument('--no-lid', action='store_true',
                   help='Frank without the interior lid (irregular frequencies are then not removed)')
    p.add_argument('--rho', type=number(0.0, MAX_RHO_KG_PER_M3, low_open=True), metavar='KG_M3',
                   help=f'water density, kg/m^3 (default: HULL rho, else {DEFAULT_RHO:g})')
    p.add_argument('--g', type=number(0.0, MAX_G_M_PER_S2, low_open=True), metavar='M_S2',
                   help=f'gravity, m/s^2 (default: HULL g, else {DEFAULT_G:g})')
    p.add_argument('--x-ref', type=x_ref_option, default='lcb', metavar='lcb|X',
                   help='x of the yaw axis in the hull frame, m, or lcb (default: the centre of buoyancy)')
    visc = p.add_mutually_exclusive_group()
    visc.add_argument('--b44-visc-fraction', type=number(0.0, 1.0, high_open=True), metavar='ZETA',
                      help='viscous roll damping B44* as a fraction of critical at the roll natural frequency')
    visc.add_argument('--b44-visc-ikeda', type=number(0.0, 90.0, low_open=True), metavar='PHI_A_DEG',
                      help='viscous roll damping B44* by Ikeda (friction + eddy making, zero speed, naked '
                      'hull) linearised at this roll amplitude, degrees')
    p.add_argument('--headings', type=headings_option, default=DEFAULT_HEADINGS,
                   metavar='START:STOP:STEP|B1,B2,..|none',
                   help='relative headings beta of the heading table written into the vessel file, deg in [0, 180] '
                   '(180 head, 90 beam from starboard, 0 following; docs/underway.md); default '
                   f'{DEFAULT_HEADINGS}; none: beam seas only')
    p.add_argument('--sections-out', metavar='FILE.csv', help='also write the 2-D sectional coefficients (SI)')
    add_format_option(p)
    p.set_defaults(func=cmd_strip)


def mass_property(args: argparse.Namespace, hull: Hull, key: str, what: str) -> float:
    """A mass property from its option, else from the hull file's ``mass_properties``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments.
    hull : Hull
        The hull read.
    key : str
        The option and mass-property name (``kg``, ``r44``, ...).
    what : str
        What it is, with its unit, for the message.

    Returns
    -------
    float
        The value, in the unit of the option (m, kg m^2).

    Raises
    ------
    CliError
        When neither gives it.
    """
    value = getattr(args, key)
    if value is None:
        value = hull.mass_properties.get(key)
    if value is None:
        raise CliError(f'missing --{key} ({what}) and no mass_properties.{key} in {hull.source}')
    return float(value)


def cmd_strip(args: argparse.Namespace) -> None:
    """Run ``rollyaw strip``.

    Strip theory (Salvesen-Tuck-Faltinsen; Frank close-fit or Lewis sections): a hull file to a vessel file.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw strip`` (see its ``--help``, units there).

    Raises
    ------
    CliError
        On a bad argument or input (printed as one line, exit status 2).
    """
    hull = load_hull(args.hull)
    rho = args.rho or hull.rho or DEFAULT_RHO
    g = args.g or hull.g or DEFAULT_G
    kg = mass_property(args, hull, 'kg', 'KG above the keel, m')
    r44 = mass_property(args, hull, 'r44', 'roll radius of gyration, m')
    r66 = mass_property(args, hull, 'r66', 'yaw radius of gyration, m')
    i46 = mass_property(args, hull, 'i46', 'roll-yaw product of inertia, kg m^2; write 0 if none')
    if np.any(np.diff(args.omega) <= 0):
        raise CliError('--omega must be strictly increasing')
    if len(args.omega) < 2:
        raise CliError('--omega needs at least 2 frequencies (the vessel table is interpolated)')
    budget.check('strip', budget.strip(sum(not s.empty for s in hull.sections), len(args.omega), args.method,
                                       args.panels))
    hs = hull.hydrostatics()
    if not hs.gm(kg) > 0:
        raise CliError(f'GM = KM - KG = {hs.km:.4g} - {kg:.4g} = {hs.gm(kg):.4g} m is not > 0 (unstable)')
    headings = args.headings
    if isinstance(headings, str):
        headings = headings_option(headings)
    res = integrate(hull, args.omega, rho, g, x_ref=args.x_ref, method=args.method, n_panels=args.panels,
                    lid=not args.no_lid, headings=None if headings is None else np.radians(headings))
    mass = rho * hs.volume
    i44 = mass * r44 ** 2
    c44 = mass * g * hs.gm(kg)
    visc, visc_note = None, 'none'
    if args.b44_visc_fraction is not None:
        b, wn, inside = fraction_of_critical(args.b44_visc_fraction, res.omega, res.A44, i44, c44)
        visc = np.full_like(res.omega, b)
        visc_note = (f'{args.b44_visc_fraction:g} of critical at omega_n = {wn:.4g} rad/s'
                     + ('' if inside else ' (outside the table: A44 clamped to its end)'))
    elif args.b44_visc_ikeda is not None:
        visc, parts = ikeda(hull, res.omega, rho, math.radians(args.b44_visc_ikeda), hs.keel_z + kg)
        visc_note = f'Ikeda friction + eddy making at roll amplitude {args.b44_visc_ikeda:g} deg'
    panels = panel_summary(res) or str(args.panels)
    method = (f'Frank close-fit, {panels} panels per half section'
              + (', no lid' if args.no_lid else ', interior lid') if args.method == 'frank'
              else 'Lewis forms (Ursell-Tasai multipoles)')
    if any(s.thin for s in hull.sections):
        method += '; thin end sections as plates (Frank)'
    for w in res.warnings:
        print(f'# warning: {w}')
    warned = ''.join(f' Warning: {w}.' for w in res.warnings)
    provenance = (f'Strip theory (Salvesen, Tuck & Faltinsen 1970) of {hull.source}: {len(hull.sections)} stations, '
                  f'{method}; zero speed, deep water; beam seas are waves travelling to port'
                  + ('' if headings is None else f', heading table at beta {_deg_list(headings)} deg (slender-body '
                     'oblique waves, Filon phase integration; docs/underway.md)')
                  + f'; forward-speed integrals A22, B22, A24, B24. rho {rho:g} kg/m^3, '
                  f'g {g:g} m/s^2. Yaw axis at x = {res.x_ref:.6g} m (hull frame). Hydrostatics: '
                  f'V {hs.volume:.6g} m^3, '
                  f'KB {hs.kb:.5g} m, BM {hs.bm:.5g} m, KG {kg:.5g} m, GM {hs.gm(kg):.5g} m. Inertia: r44 {r44:g} m, '
                  f'r66 {r66:g} m, I46 {i46:g} kg m^2. B44*: {visc_note}.{warned} ' + hull.provenance).strip()
    vessel = build_vessel(hull, res, rho, g, kg, r44, r66, i46, b44_visc=visc, source=str(args.out),
                          provenance=provenance)
    write_vessel(vessel, args.out, header=f'written by rollyaw strip from {hull.source}')
    check = load_vessel(args.out)        # the core must read back what was written
    for w in check.warnings:
        print(f'# warning: {w}')
    if args.sections_out:
        _write_sections(args.sections_out, res)
    columns = {'omega_rad_per_s': res.omega, 'A44_kg_m2': res.A44, 'A46_kg_m2': res.A46, 'A66_kg_m2': res.A66,
               'B44_kg_m2_per_s': res.B44, 'B44_visc_kg_m2_per_s': vessel.table['B44_visc'], 'B46_kg_m2_per_s': res.B46,
               'B66_kg_m2_per_s': res.B66, 'F4_abs_N_m_per_m': np.abs(res.F4),
               'F4_arg_deg': np.degrees(np.angle(res.F4)), 'F6_abs_N_m_per_m': np.abs(res.F6),
               'F6_arg_deg': np.degrees(np.angle(res.F6))}
    meta = {'hull': hull.source, 'vessel_file': str(args.out), 'method': method,
            'volume_m3': round(hs.volume, 6), 'KB_m': round(hs.kb, 6), 'BM_m': round(hs.bm, 6),
            'GM_m': round(hs.gm(kg), 6), 'C44_N_m_per_rad': round(c44, 3), 'x_ref_m': round(res.x_ref, 6),
            'B44_visc': visc_note}
    write_columns(columns, args.format, meta=meta)


def _deg_list(values):
    return ', '.join(f'{v:g}' for v in values)


SECTION_COLUMNS = ['x_m', 'omega_rad_per_s', 'a22_kg_per_m', 'b22_kg_per_m_s', 'a24_kg', 'b24_kg_per_s',
                   'a44_kg_m', 'b44_kg_m_per_s', 'F2_re_N_per_m2', 'F2_im_N_per_m2', 'F4_re_N_m_per_m2',
                   'F4_im_N_m_per_m2', 'F2_FK_re_N_per_m2', 'F2_FK_im_N_per_m2', 'F2_dif_re_N_per_m2',
                   'F2_dif_im_N_per_m2', 'F4_FK_re_N_m_per_m2', 'F4_FK_im_N_m_per_m2', 'F4_dif_re_N_m_per_m2',
                   'F4_dif_im_N_m_per_m2']


def _write_sections(path, res):
    """Per station and frequency: the 2-D coefficients and the loads, total and their Froude-Krylov (FK)
    and diffraction (dif) parts, per m of length and per m of wave amplitude.
    """
    with open(path, 'w', newline='') as handle:
        out = csv.writer(handle, lineterminator='\n')
        out.writerow(SECTION_COLUMNS)
        for x, c in zip(res.x, res.sections):
            for i in range(len(c.omega)):
                loads = (c.f2[i], c.f4[i], c.fk2[i], c.dif2[i], c.fk4[i], c.dif4[i])
                parts = [v for f in (loads[0], loads[1], loads[2], loads[3], loads[4], loads[5])
                         for v in (f.real, f.imag)]
                out.writerow([repr(float(v)) for v in (x, c.omega[i], c.a22[i], c.b22[i], c.a24[i], c.b24[i],
                                                       c.a44[i], c.b44[i], *parts)])
