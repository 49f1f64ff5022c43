"""``rollyaw import capytaine FILE.nc`` and ``rollyaw import wamit BASE``: 3-D panel-code results to a
``rollyaw_vessel/1`` file (issue 14, docs/bem.md). Roll and yaw coefficients and the beam-sea exciting
moments come from the file; the particulars and mass properties from the options, a hull file (``--hull``)
or, for files written by ``rollyaw bem --dataset-out``, the file itself.
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

from ..io.vessel_file import load_vessel, write_vessel
from .common import CliError, add_format_option, finite_float, positive_float, write_columns
from .strip_cmd import DEFAULT_RHO


def _particular_options(p):
    p.add_argument('--out', required=True, metavar='VESSEL.yaml', help='vessel file to write (SI)')
    p.add_argument('--hull', metavar='HULL', help='hull file for the particulars (length, beam, draught, '
                   'displacement, KM) and mass_properties')
    p.add_argument('--kg', type=finite_float, metavar='M', help='KG, centre of gravity above the keel, m')
    p.add_argument('--r44', type=positive_float, metavar='M', help='roll radius of gyration, m')
    p.add_argument('--r66', type=positive_float, metavar='M', help='yaw radius of gyration about the yaw axis, m')
    p.add_argument('--i46', type=finite_float, metavar='KG_M2', help='roll-yaw product of inertia, kg m^2')
    p.add_argument('--length', type=positive_float, metavar='M', help='length, m (without --hull)')
    p.add_argument('--beam', type=positive_float, metavar='M', help='beam, m (without --hull)')
    p.add_argument('--draught', type=positive_float, metavar='M', help='draught, m (without --hull)')
    p.add_argument('--mass', type=positive_float, metavar='KG', help='displacement, kg (without --hull; default: '
                   'rho times the displaced volume when the file has it)')
    p.add_argument('--gm', type=positive_float, metavar='M', help='transverse GM, m (default: from --hull and '
                   '--kg, or C44 / (mass g) from the file)')
    p.add_argument('--name', help='vessel name (default: the file name)')
    add_format_option(p)


def register(commands: argparse._SubParsersAction, plots: argparse._SubParsersAction) -> None:
    """Add this module's sub-commands to ``commands`` and its figures to ``plots``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The top-level sub-parser set.
    plots : argparse._SubParsersAction
        The sub-parser set under ``rollyaw plot``.
    """
    imp = commands.add_parser('import', help='3-D panel-code results (Capytaine NetCDF, WAMIT .1/.3/.hst) to a '
                              'vessel file')
    kinds = imp.add_subparsers(dest='import_kind', metavar='KIND')
    kinds.required = True
    p = kinds.add_parser('capytaine', help="a Capytaine dataset saved as NetCDF (capytaine.export_dataset): "
                         "Sway/Roll/Yaw dofs, beam-sea direction pi/2")
    p.add_argument('dataset', metavar='FILE.nc')
    p.add_argument('--x-ref', type=finite_float, metavar='X', help="yaw axis x, m (default: the dataset's "
                   'rotation centre)')
    _particular_options(p)
    p.set_defaults(func=cmd_import_capytaine)
    p = kinds.add_parser('wamit', help='WAMIT numeric output BASE.1, BASE.3 (or BASE.2), BASE.hst, '
                         "non-dimensionalization undone")
    p.add_argument('base', metavar='BASE', help='path without extension (BASE.1, BASE.3 or BASE.2, BASE.hst)')
    p.add_argument('--excitation', choices=('3', '2'), default='3', help='diffraction (.3, default) or Haskind '
                   '(.2) exciting loads')
    p.add_argument('--ulen', type=positive_float, default=1.0, metavar='M', help="WAMIT's length scale ULEN, m "
                   '(default 1)')
    p.add_argument('--rho', type=positive_float, default=DEFAULT_RHO, metavar='KG_M3',
                   help=f'water density of the non-dimensionalization, kg/m^3 (default {DEFAULT_RHO:g})')
    p.add_argument('--g', type=positive_float, default=9.80665, metavar='M_S2',
                   help="gravity of the non-dimensionalization, m/s^2 (default WAMIT's 9.80665)")
    p.add_argument('--frequency', choices=('period', 'omega'), default='period',
                   help="what WAMIT's PER column holds: period in s (IPEROUT 1, default) or omega in rad/s")
    _particular_options(p)
    p.set_defaults(func=cmd_import_wamit)


def _particulars(args, rho, g, stored=None, volume=None, c44=None):
    """Particulars from --hull + mass properties, or the file's rollyaw_* attributes, or the options."""
    from ..bem.assemble import Particulars, particulars_from_hull
    if args.hull:
        from ..io.hull_file import load_hull
        from .strip_cmd import mass_property
        hull = load_hull(args.hull)
        vals = [mass_property(args, hull, k, k) for k in ('kg', 'r44', 'r66', 'i46')]
        part = particulars_from_hull(hull, rho, *vals)
        return part if args.gm is None else Particulars(**{**part.__dict__, 'gm': args.gm})
    if stored is not None and all(getattr(args, k) is None for k in ('kg', 'r44', 'r66', 'i46', 'mass', 'gm')):
        given = [k for k in ('length', 'beam', 'draught') if getattr(args, k) is not None]
        if given:
            raise CliError(f'--{given[0]}: the file stores its particulars (rollyaw_* attributes), which are used '
                           'as they are; give all of them (--kg, --r44, --r66, --mass, --gm ...) to replace them')
        return Particulars(**stored)

    def need(key, what):
        value = getattr(args, key)
        if value is None:
            raise CliError(f'missing --{key} ({what}); or give --hull')
        return float(value)
    length, beam, draught = (need(k, k + ', m') for k in ('length', 'beam', 'draught'))
    mass = args.mass if args.mass is not None else (rho * volume if volume else None)
    if mass is None:
        raise CliError('missing --mass (displacement, kg): the file has no displaced volume')
    kg = need('kg', 'KG above the keel, m')
    gm = args.gm if args.gm is not None else (c44 / (mass * g) if c44 else None)
    if gm is None:
        raise CliError('missing --gm (m): the file has no roll restoring C44')
    r44, r66 = need('r44', 'roll radius of gyration, m'), need('r66', 'yaw radius of gyration, m')
    i46 = need('i46', 'roll-yaw product of inertia, kg m^2; write 0 if none')
    return Particulars(length=length, beam=beam, draught=draught, mass=float(mass), zg=kg - draught, gm=float(gm),
                       I44=mass * r44 ** 2, I66=mass * r66 ** 2, I46=i46)


def _finish(args, coef, part, name, provenance):
    from ..bem.assemble import build_vessel
    try:
        vessel, notes = build_vessel(coef, part, name=name, source=str(args.out), provenance=provenance)
    except ValueError as exc:
        raise CliError(str(exc)) from None
    write_vessel(vessel, args.out, header=f'written by rollyaw import from {name}')
    check = load_vessel(args.out)
    for w in (*notes, *check.warnings):
        print(f'# warning: {w}')
    write_columns({'omega_rad_per_s': vessel.omega, 'A44_kg_m2': vessel.table['A44'],
                   'A66_kg_m2': vessel.table['A66'], 'B44_kg_m2_per_s': vessel.table['B44'],
                   'B66_kg_m2_per_s': vessel.table['B66']}, args.format,
                  meta={'vessel_file': str(args.out), 'GM_m': round(part.gm, 6), 'rows': len(vessel.omega)})


def cmd_import_capytaine(args: argparse.Namespace) -> None:
    """Run ``rollyaw import capytaine``.

    A Capytaine dataset saved as NetCDF (capytaine.export_dataset): Sway/Roll/Yaw dofs, beam-sea direction pi/2.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw import capytaine`` (see its ``--help``, units there).

    Raises
    ------
    CliError
        On a bad argument or input (printed as one line, exit status 2).
    """
    from ..bem.convention import ConventionError, from_capytaine
    from ..io.capytaine_nc import CapytaineFileError, particulars_from_attrs, read_capytaine_dataset
    try:
        ds = read_capytaine_dataset(args.dataset)
        x_ref = args.x_ref if args.x_ref is not None else ds.attrs.get('rollyaw_x_ref_m')
        coef = from_capytaine(ds, x_ref=x_ref)
    except (CapytaineFileError, ConventionError) as exc:
        raise CliError(str(exc)) from None
    volume = float(ds['disp_volume'].values.ravel()[0]) if 'disp_volume' in ds else None
    c44 = None
    if 'hydrostatic_stiffness' in ds:
        hs = ds['hydrostatic_stiffness']
        try:
            c44 = float(hs.sel(influenced_dof='Roll', radiating_dof='Roll').values.ravel()[0])
        except (KeyError, ValueError):
            c44 = None
    part = _particulars(args, coef.rho, coef.g, stored=particulars_from_attrs(ds), volume=volume, c44=c44)
    name = args.name or str(ds.attrs.get('rollyaw_name', Path(args.dataset).stem))
    depth = 'deep water' if math.isinf(coef.water_depth) else f'water depth {coef.water_depth:g} m'
    provenance = (f'Imported from the Capytaine dataset {args.dataset} (Capytaine '
                  f'{ds.attrs.get("capytaine_version", "?")}): beam seas, {depth}, rho {coef.rho:g} kg/m^3, '
                  f'g {coef.g:g} m/s^2; conventions converted by rollyaw_ros.bem.convention.from_capytaine; '
                  f'yaw axis at x = {coef.x_ref:.6g} m.')
    _finish(args, coef, part, name, provenance)


def cmd_import_wamit(args: argparse.Namespace) -> None:
    """Run ``rollyaw import wamit``.

    WAMIT numeric output BASE.1, BASE.3 (or BASE.2), BASE.hst, non-dimensionalization undone.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw import wamit`` (see its ``--help``, units there).

    Raises
    ------
    CliError
        On a bad argument or input (printed as one line, exit status 2).
    """
    from ..io.wamit import WamitError, read_wamit
    base = Path(args.base)
    hst = base.with_suffix('.hst')
    try:
        coef, c44 = read_wamit(base.with_suffix('.1'), base.with_suffix('.' + args.excitation),
                               hst if hst.is_file() else None, ulen=args.ulen, rho=args.rho, g=args.g,
                               frequency=args.frequency)
    except WamitError as exc:
        raise CliError(str(exc)) from None
    part = _particulars(args, args.rho, args.g, c44=c44)
    name = args.name or base.name
    provenance = (f'Imported from WAMIT output {base}.1, .{args.excitation}'
                  + (', .hst' if hst.is_file() else '') + f': ULEN {args.ulen:g} m, rho {args.rho:g} kg/m^3, '
                  f'g {args.g:g} m/s^2, beam seas (BETA 90 deg), PER as {args.frequency}; '
                  'non-dimensionalization undone by rollyaw_ros.io.wamit.read_wamit.')
    _finish(args, coef, part, name, provenance)
