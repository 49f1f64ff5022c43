"""``rollyaw rao``, ``rollyaw natfreq``, ``rollyaw coefficients`` and ``rollyaw plot rao``."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..core.natfreq import natural_frequencies, peak_response_frequency, resonance_frequency
from ..core.rao import compute_rao
from ..io.vessel_file import DEFAULT_VESSEL_FILE, NODE_VESSEL_FILE
from . import budget
from .common import (
    CliError,
    add_format_option,
    add_plot_output,
    add_vessel_options,
    nonnegative_float,
    omega_from_args,
    vessel_from_args,
    write_columns,
)

if TYPE_CHECKING:
    from ..core.vessel import Vessel

# Largest roll amplitude, deg, that `rollyaw rao --wave-amplitude` passes without a word on a vessel without viscous
# roll damping: beyond it the linear model (small angles, no viscous damping) is not a roll a ship can have.
LINEAR_ROLL_LIMIT_DEG = 30.0


def register(commands: argparse._SubParsersAction, plots: argparse._SubParsersAction) -> None:
    """Add this module's sub-commands to ``commands`` and its figures to ``plots``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The top-level sub-parser set.
    plots : argparse._SubParsersAction
        The sub-parser set under ``rollyaw plot``.
    """
    p = commands.add_parser('rao', help='uncoupled (Eq. 12) and coupled (Eq. 13) roll/yaw RAO table')
    add_vessel_options(p)
    p.add_argument('--wave-amplitude', type=nonnegative_float, default=None, metavar='M',
                   help='wave amplitude D, m: with a vessel that has quadratic viscous roll damping, the RAO '
                        'with its harmonic linearization at each frequency (columns B44_eq_kg_m2_per_s, '
                        'roll_amplitude_rad, iterations); without, only adds roll_amplitude_rad = |Z4c| D')
    add_format_option(p)
    p.set_defaults(func=cmd_rao)

    p = commands.add_parser('natfreq', help='natural frequencies wn, wnR, wnI, wnRI, wn4 (Eqs. 28-32) '
                            'and the resonance fixed point')
    add_vessel_options(p)
    add_format_option(p)
    p.set_defaults(func=cmd_natfreq)

    p = commands.add_parser('coefficients', help='interpolated added mass, damping and exciting moments (SI); '
                            '--format netcdf writes them with their units and conventions (xarray-readable)')
    add_vessel_options(p)
    add_format_option(p, extra=('netcdf',))
    p.add_argument('--out', metavar='FILE.nc', help='output file of --format netcdf')
    p.set_defaults(func=cmd_coefficients)

    p = plots.add_parser('rao', help="the paper's Fig. 4: real, imaginary part and norm of the uncoupled "
                         'and coupled roll and yaw RAO')
    add_vessel_options(p)
    add_plot_output(p)
    p.set_defaults(func=cmd_plot_rao)


def _coefficients(args):
    vessel = vessel_from_args(args)
    omega = omega_from_args(args, vessel)
    linearized = args.command == 'rao' and getattr(args, 'wave_amplitude', None) is not None
    budget.check_rows('rao --wave-amplitude' if linearized else args.command, omega.size)
    coef = vessel.coefficients(omega, out_of_range=args.out_of_range)
    return vessel, coef


def _with_clamped(columns, coef):
    if np.any(coef.clamped):
        columns['clamped'] = coef.clamped
    return columns


def _meta(vessel, **extra):
    return {'vessel': vessel.name, 'vessel_file': vessel.source, **extra}


def cmd_rao(args: argparse.Namespace) -> None:
    """``rollyaw rao``: uncoupled (Eq. 12) and coupled (Eq. 13) roll/yaw RAO table.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw rao`` (see its ``--help``, units there).
    """
    vessel, coef = _coefficients(args)
    meta = _meta(vessel, units='RAO per m of wave amplitude (rad/m)')
    if args.wave_amplitude is None:
        columns = _with_clamped(compute_rao(coef).columns(), coef)
        if vessel.viscous is not None:
            meta['viscous_roll_damping'] = (f'B44q {vessel.viscous.B44q:.6g} N m s^2 NOT included (linear table '
                                            'only); give --wave-amplitude M for the amplitude-dependent RAO')
        write_columns(columns, args.format, meta=meta)
        return
    columns = _amplitude_rao(vessel, coef, args.wave_amplitude, meta)
    write_columns(columns, args.format, meta=meta)
    warning = linear_amplitude_warning(vessel, columns, args.vessel)
    if warning:
        print(f'rollyaw rao: warning: {warning}', file=sys.stderr)


def linear_amplitude_warning(vessel: Vessel, columns: dict[str, ArrayLike], vessel_arg: str | Path) -> str:
    """The one-line warning (or '') for a vessel without viscous roll damping whose roll amplitude is too large.

    When the predicted roll amplitude |Z4c| D exceeds :data:`LINEAR_ROLL_LIMIT_DEG` somewhere: the linear RAO,
    undamped but for the wave damping, is not a physical roll angle there (the node's ERROR limit,
    ``roll_limit_angle``, is the same 30 deg).

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    columns : dict
        The RAO table's columns (``roll_amplitude_deg``, ``omega_rad_per_s``).
    vessel_arg : str or pathlib.Path
        The ``--vessel`` argument (to suggest the fix).

    Returns
    -------
    str
        The warning, or ''.
    """
    if vessel.viscous is not None:
        return ''
    deg = np.asarray(columns['roll_amplitude_deg'], float)
    if not deg.size or not np.nanmax(deg) > LINEAR_ROLL_LIMIT_DEG:
        return ''
    i = int(np.nanargmax(deg))
    w = float(np.asarray(columns['omega_rad_per_s'])[i])
    if Path(str(vessel_arg)).name == DEFAULT_VESSEL_FILE:
        fix = f'--vessel {NODE_VESSEL_FILE} (the same ship with viscous roll damping)'
    else:
        fix = ('a vessel file with a viscous_roll_damping block (docs/vessel_format.md; e.g. '
               f'{NODE_VESSEL_FILE} for the paper\'s ship)')
    return (f'roll amplitude |Z4c| D up to {deg[i]:.4g} deg (at {w:g} rad/s) is beyond {LINEAR_ROLL_LIMIT_DEG:g} '
            'deg: the linear RAO without viscous roll damping is not physical at that amplitude; use '
            f'{fix}, or rollyaw spectrum for an irregular sea')


def _amplitude_rao(vessel, coef, amplitude, meta):
    """RAO columns at each frequency of ``coef`` with the equivalent linear damping of a regular wave of
    ``amplitude`` m there (harmonic linearization), plus the fixed point's numbers.
    """
    from ..core.damping import equivalent_vessel
    from ..core.seastate import RegularWave
    rows, extra = [], {'B44_eq_kg_m2_per_s': [], 'roll_amplitude_rad': [], 'roll_amplitude_deg': [],
                       'iterations': [], 'converged': []}
    for w, clamped in zip(np.atleast_1d(coef.omega), np.atleast_1d(coef.clamped)):
        w_eval = float(np.clip(w, *vessel.omega_range)) if clamped else float(w)
        eq, info = equivalent_vessel(vessel, RegularWave(w_eval, amplitude))
        rao = compute_rao(eq.coefficients(np.atleast_1d(w_eval)))
        rows.append(rao)
        z = abs(complex(rao.Z4c[0]))
        for key, value in (('B44_eq_kg_m2_per_s', info.B44_eq), ('roll_amplitude_rad', z * amplitude),
                           ('roll_amplitude_deg', np.degrees(z * amplitude)), ('iterations', info.iterations),
                           ('converged', info.converged)):
            extra[key].append(value)
    columns = {k: np.concatenate([np.atleast_1d(r.columns()[k]) for r in rows]) for k in rows[0].columns()}
    columns['omega_rad_per_s'] = np.atleast_1d(coef.omega)
    columns.update({k: np.array(v) for k, v in extra.items()})
    meta['wave_amplitude_m'] = amplitude
    meta['viscous_roll_damping'] = ('none: the linear RAO' if vessel.viscous is None else
                                    f'B44q {vessel.viscous.B44q:.6g} N m s^2, harmonic linearization '
                                    'B44_eq = (8/3pi) omega X4a B44q at each omega (a fixed point in X4a)')
    return _with_clamped(columns, coef)


def cmd_natfreq(args: argparse.Namespace) -> None:
    """``rollyaw natfreq``: natural frequencies wn, wnR, wnI, wnRI, wn4 (Eqs. 28-32) and the resonance fixed point.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw natfreq`` (see its ``--help``, units there).
    """
    vessel, coef = _coefficients(args)
    columns = _with_clamped(natural_frequencies(coef).columns(), coef)
    w_peak, z_peak = peak_response_frequency(vessel)
    meta = _meta(vessel, resonance_wn_fixed_point_rad_per_s=round(resonance_frequency(vessel, 'wn'), 6),
                 resonance_wnR_fixed_point_rad_per_s=round(resonance_frequency(vessel, 'wnR'), 6),
                 peak_Z4c_omega_rad_per_s=round(w_peak, 6), peak_Z4c_abs_rad_per_m=round(z_peak, 6))
    write_columns(columns, args.format, meta=meta)


def cmd_coefficients(args: argparse.Namespace) -> None:
    """Run ``rollyaw coefficients``.

    Interpolated added mass, damping and exciting moments (SI); --format netcdf writes them with their units and
    conventions (xarray-readable).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw coefficients`` (see its ``--help``, units there).

    Raises
    ------
    CliError
        On a bad argument or input (printed as one line, exit status 2).
    """
    vessel, coef = _coefficients(args)
    if args.format == 'netcdf':
        if not args.out:
            raise CliError('--format netcdf needs --out FILE.nc (NetCDF is binary)')
        from ..io.netcdf import write_coefficients_netcdf
        path = write_coefficients_netcdf(vessel, coef, args.out)
        print(f'wrote {path}')
        return
    if args.out:
        raise CliError('--out is for --format netcdf; table, csv and json go to stdout')
    columns = {'omega_rad_per_s': coef.omega, 'A44_kg_m2': coef.A44, 'A46_kg_m2': coef.A46, 'A66_kg_m2': coef.A66,
               'B44_kg_m2_per_s': coef.B44, 'B44_visc_kg_m2_per_s': coef.B44_visc, 'B46_kg_m2_per_s': coef.B46,
               'B66_kg_m2_per_s': coef.B66, 'F4_abs_N_m_per_m': np.abs(coef.F4),
               'F4_arg_deg': np.degrees(np.angle(coef.F4)), 'F6_abs_N_m_per_m': np.abs(coef.F6),
               'F6_arg_deg': np.degrees(np.angle(coef.F6))}
    meta = _meta(vessel, I44_kg_m2=vessel.I44, I66_kg_m2=vessel.I66, I46_kg_m2=vessel.I46,
                 C44_N_m_per_rad=vessel.C44)
    if vessel.viscous is not None:
        meta['B44q_N_m_s2'] = vessel.viscous.B44q         # quadratic roll damping, not in the columns
    write_columns(_with_clamped(columns, coef), args.format, meta=meta)


def cmd_plot_rao(args: argparse.Namespace) -> None:
    """Run ``rollyaw plot rao``.

    The paper's Fig. 4: real, imaginary part and norm of the uncoupled and coupled roll and yaw RAO.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw plot rao`` (see its ``--help``, units there).
    """
    from ..analysis.plots import plot_rao
    vessel = vessel_from_args(args)
    omega = omega_from_args(args, vessel)
    budget.check_rows('plot rao', omega.size)
    coef = vessel.coefficients(omega, out_of_range=args.out_of_range)
    path = plot_rao(compute_rao(coef), args.out, title=vessel.name)
    print(f'wrote {path}')
