"""``rollyaw spectrum`` (roll and yaw statistics in a spectral sea) and ``rollyaw plot spectrum``."""
from __future__ import annotations

import argparse
import itertools
import math

import numpy as np

from ..core.seastate import SpectralSea
from ..core.statistics import DEFAULT_DURATION, response_spectra, response_statistics
from ..io.spectrum_file import COLUMNS, load_spectrum
from . import budget
from .common import (
    CliError,
    add_format_option,
    add_plot_output,
    add_vessel_options,
    number,
    parse_grid,
    positive_float,
    vessel_from_args,
    write_columns,
)


def _grid(option, unit):
    """An argparse type: one value, a comma list or START:STOP:STEP, each > 0."""
    return lambda text: parse_grid(text, option, unit)


def _add_sea_options(parser):
    parser.add_argument('--hs', type=_grid('--hs', 'm'), metavar='M|M1,M2,..|START:STOP:STEP',
                        help='significant wave height Hs, m (several values: one row per sea state)')
    parser.add_argument('--tp', type=_grid('--tp', 's'), metavar='S|S1,S2,..|START:STOP:STEP',
                        help='peak period Tp, s (several values: every Hs with every Tp)')
    parser.add_argument('--gamma', type=number(1.0, 20.0), default=None, metavar='G',
                        help='JONSWAP peak enhancement, [1, 20]; 1 is Pierson-Moskowitz (default 3.3)')
    parser.add_argument('--normalization', choices=('exact', 'dnv'), default='exact',
                        help="JONSWAP scaling: exact (m0 = Hs^2/16, default) or dnv (1 - 0.287 ln gamma)")
    parser.add_argument('--spectrum', metavar='FILE.csv',
                        help=f'a tabulated one-sided wave spectrum instead of JONSWAP: CSV with columns '
                             f'{", ".join(COLUMNS)} (then no --hs, --tp, --gamma)')
    parser.add_argument('--points', type=number(101, 65537, integer=True), default=4001, metavar='N',
                        help='starting frequency grid over the vessel table (refined automatically; default 4001)')


def register(commands: argparse._SubParsersAction, plots: argparse._SubParsersAction) -> None:
    """Add this module's sub-commands to ``commands`` and its figures to ``plots``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The top-level sub-parser set.
    plots : argparse._SubParsersAction
        The sub-parser set under ``rollyaw plot``.
    """
    p = commands.add_parser('spectrum', help='roll and yaw statistics in an irregular sea (JONSWAP or a '
                            'tabulated spectrum): moments, significant amplitudes, Tz, most probable maximum '
                            'and exceedance probability in a duration')
    add_vessel_options(p, omega=False)
    _add_sea_options(p)
    p.add_argument('--duration', type=positive_float, default=DEFAULT_DURATION, metavar='S',
                   help='exposure time for the most probable maximum and the exceedance probability, s '
                        '(default 3600)')
    p.add_argument('--angle', type=number(0.0, 180.0, low_open=True), default=None, metavar='DEG',
                   help='roll angle whose exceedance is reported, degrees (|roll| > angle either side, and '
                        'roll > angle one side)')
    add_format_option(p)
    p.set_defaults(func=cmd_spectrum)

    p = plots.add_parser('spectrum', help='wave spectrum and the roll and yaw response spectra')
    add_vessel_options(p, omega=False)
    _add_sea_options(p)
    add_plot_output(p)
    p.set_defaults(func=cmd_plot_spectrum)


def _seas(args):
    if args.spectrum is not None:
        if args.hs is not None or args.tp is not None or args.gamma is not None or args.normalization != 'exact':
            raise CliError('--spectrum gives the whole sea: do not combine it with --hs, --tp, --gamma or '
                           '--normalization')
        return [load_spectrum(args.spectrum)]
    if args.hs is None or args.tp is None:
        raise CliError('give --hs and --tp (a JONSWAP sea), or --spectrum FILE.csv')
    gamma = 3.3 if args.gamma is None else args.gamma
    budget.check('spectrum' if args.command == 'spectrum' else 'plot spectrum',
                 budget.spectrum(len(args.hs) * len(args.tp), args.points))
    return [SpectralSea(float(h), float(t), gamma, args.normalization) for h, t in itertools.product(args.hs, args.tp)]


def cmd_spectrum(args: argparse.Namespace) -> None:
    """Run ``rollyaw spectrum``.

    Roll and yaw statistics in an irregular sea (JONSWAP or a tabulated spectrum): moments, significant
    amplitudes, Tz, most probable maximum and exceedance probability in a duration.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw spectrum`` (see its ``--help``, units there).
    """
    vessel = vessel_from_args(args)
    seas = _seas(args)
    angle = None if args.angle is None else math.radians(args.angle)
    stats = response_statistics(vessel, seas, duration=args.duration, angle=angle, points=args.points)
    columns = {k: np.asarray(v) for k, v in stats.columns().items()}
    if angle is None:
        for key in ('angle_rad', 'angle_deg', 'roll_upcrossing_rate_per_s', 'roll_exceedance_probability',
                    'roll_exceedance_probability_one_side'):
            columns.pop(key)
    lo, hi = vessel.omega_range
    meta = {'vessel': vessel.name, 'vessel_file': vessel.source,
            'sea': '; '.join(s.describe() for s in seas) if len(seas) <= 4 else f'{len(seas)} sea states',
            'table_rad_per_s': f'{lo:g}-{hi:g} (response computed only inside; wave energy outside in the '
                               'wave_below/above_table_fraction columns)',
            'definitions': 'significant amplitude = 2 sqrt(m0) single amplitude (double: 4 sqrt(m0)); '
                           'Tz = 2 pi sqrt(m0/m2); mpm = sqrt(2 m0 ln(duration/Tz)); exceedance_probability '
                           '= 1 - exp(-2 nu T) for |roll| > angle (either side), _one_side = 1 - exp(-nu T); '
                           'nu = Rice upcrossing rate of +angle',
            'viscous_roll_damping': ('B44q %.6g N m s^2, stochastic linearization B44_eq = sqrt(8/pi) '
                                     'sigma_rollrate B44q' % vessel.viscous.B44q) if vessel.viscous else 'none'}
    if args.format == 'table' and len(seas) == 1:
        _write_vertical(columns, meta)
    else:
        write_columns(columns, args.format, meta=meta)


def _write_vertical(columns, meta):
    """One sea state as 'name  value' lines (the table format of a single row)."""
    from .common import format_cell
    for key, value in meta.items():
        print(f'# {key}: {value}')
    width = max(len(k) for k in columns)
    for key, value in columns.items():
        print(f'{key.ljust(width)}  {format_cell(np.asarray(value).ravel()[0])}')


def cmd_plot_spectrum(args: argparse.Namespace) -> None:
    """``rollyaw plot spectrum``: wave spectrum and the roll and yaw response spectra.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw plot spectrum`` (see its ``--help``, units there).

    Raises
    ------
    CliError
        On a bad argument or input (printed as one line, exit status 2).
    """
    from ..analysis.plots import plot_spectrum
    vessel = vessel_from_args(args)
    seas = _seas(args)
    if len(seas) != 1:
        raise CliError('plot spectrum draws one sea state: give one --hs and one --tp')
    sea = seas[0]
    curves = response_spectra(vessel, sea, points=args.points)
    linear = None
    if vessel.viscous is not None:
        import dataclasses
        linear = response_spectra(dataclasses.replace(vessel, viscous=None), sea, points=args.points)
    stats = response_statistics(vessel, sea, points=args.points)
    path = plot_spectrum(curves, stats, args.out, title=f'{vessel.name}\n{sea.describe()}', linear=linear,
                         table=vessel.omega_range, full_wave=sea)
    print(f'wrote {path}')
