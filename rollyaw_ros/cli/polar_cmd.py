"""``rollyaw polar``: the speed x heading guidance table of IMO MSC.1/Circ.1228 in one sea state (issue 24,
docs/underway.md), with its polar diagram.
"""
from __future__ import annotations

import argparse
import sys

import numpy as np

from ..core.seastate import SpectralSea
from ..core.statistics import DEFAULT_DURATION
from ..guidance import circ1228
from ..guidance.polar import DEFAULT_ROLL_LIMIT_DEG, polar_table
from ..io.vessel_file import NODE_VESSEL_FILE
from . import budget
from .common import CliError, add_format_option, number, parse_grid, positive_float, vessel_from_args, write_columns

DEFAULT_SPEEDS = '0:20:2'
DEFAULT_ANGLES = '0:350:10'


def _grid(option, unit, high):
    def convert(text):
        values = parse_grid(text, option, unit, allow_zero=True, max_count=100_000)
        if np.any(values > high):
            import argparse
            raise argparse.ArgumentTypeError(f'{option}: values must be at most {high:g} {unit}')
        return values
    return convert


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
        'polar', help='IMO MSC.1/Circ.1228 guidance: roll statistics and the synchronous-roll, parametric-roll, '
        'successive-high-wave and surf-riding hazards per speed and encounter angle in one sea state')
    p.add_argument('--vessel', default=NODE_VESSEL_FILE, metavar='FILE',
                   help=f'vessel file (docs/vessel_format.md); default the node\'s, {NODE_VESSEL_FILE}')
    p.add_argument('--hs', type=number(0.0, 30.0), required=True, metavar='M', help='significant wave height Hs, m')
    p.add_argument('--tp', type=number(1.0, 40.0), required=True, metavar='S', help='peak period Tp, s')
    p.add_argument('--gamma', type=number(1.0, 20.0), default=3.3, metavar='G',
                   help='JONSWAP peak enhancement, [1, 20] (default 3.3; 1 Pierson-Moskowitz)')
    p.add_argument('--wave-direction', type=number(-360.0, 720.0), required=True, metavar='DEG',
                   help='compass direction the waves come FROM, deg (clockwise from north); the course column and '
                        'the plot follow from it: course = wave direction - encounter angle')
    p.add_argument('--speeds', type=_grid('--speeds', 'kn', 60.0), default=DEFAULT_SPEEDS, metavar='START:STOP:STEP',
                   help=f'ship speeds through the water, kn (or a comma list; default {DEFAULT_SPEEDS})')
    p.add_argument('--angles', type=_grid('--angles', 'deg', 360.0), default=DEFAULT_ANGLES,
                   metavar='START:STOP:STEP',
                   help='encounter angles alpha (Circ.1228: 0 head sea, 90 waves from starboard, 180 following), '
                        f'deg (or a comma list; default {DEFAULT_ANGLES})')
    p.add_argument('--duration', type=positive_float, default=DEFAULT_DURATION, metavar='S',
                   help='exposure time of the roll exceedance probability, s (default 3600)')
    p.add_argument('--roll-limit', type=number(0.0, 180.0, low_open=True), default=DEFAULT_ROLL_LIMIT_DEG,
                   metavar='DEG', help='roll angle whose exceedance (|roll| > it, at least once) is reported, deg '
                   f'(default {DEFAULT_ROLL_LIMIT_DEG:g}, the node\'s roll_limit_angle)')
    p.add_argument('--roll-period', type=number(0.5, 100.0), default=None, metavar='S',
                   help='natural roll period T_R, s (default: the vessel\'s, 2 pi / the coupled roll resonance)')
    p.add_argument('--synchronous-band', type=number(0.0, 1.0), default=circ1228.SYNCHRONOUS_BAND, metavar='F',
                   help='synchronous roll where |T_E/T_R - 1| <= F (default 0.3; the circular: "nearly equal")')
    p.add_argument('--parametric-band', type=number(0.0, 1.0), default=circ1228.PARAMETRIC_BAND, metavar='F',
                   help='parametric roll where |T_E/(T_R/2) - 1| <= F and 0.8 <= wave length / L <= 1.2 '
                        '(default 0.3)')
    p.add_argument('--surf-riding-rule', choices=circ1228.RULES, default='circular',
                   help='4.2.1 as the circular writes it, V > 1.8 sqrt(L)/cos(180 - alpha) kn (circular, default), '
                        'or V > 1.8 sqrt(L) kn in the whole 135-225 deg sector (sector)')
    p.add_argument('--plot', metavar='FILE.png', help='also draw the polar diagram (png, pdf or svg)')
    p.add_argument('--present', type=_present, default=None, metavar='KN,DEG',
                   help='present speed (kn) and compass course (deg), marked on the plot')
    p.add_argument('--no-progress', action='store_true', help='no progress bar on stderr')
    add_format_option(p)
    p.set_defaults(func=cmd_polar)


def _present(text):
    import argparse
    parts = text.split(',')
    try:
        speed, course = (float(x) for x in parts)
    except ValueError:
        raise argparse.ArgumentTypeError('--present: expected SPEED_KN,COURSE_DEG') from None
    if not (np.isfinite(speed) and np.isfinite(course) and 0 <= speed <= 60):
        raise argparse.ArgumentTypeError('--present: speed in [0, 60] kn and a finite course in deg')
    return speed, course


def cmd_polar(args: argparse.Namespace) -> None:
    """Run ``rollyaw polar``.

    IMO MSC.1/Circ.1228 guidance: roll statistics and the synchronous-roll, parametric-roll,
    successive-high-wave and surf-riding hazards per speed and encounter angle in one sea state.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw polar`` (see its ``--help``, units there).

    Raises
    ------
    CliError
        On a bad argument or input (printed as one line, exit status 2).
    """
    if args.hs <= 0:
        raise CliError('--hs must be > 0 m (a calm sea has no hazards to map)')
    vessel = vessel_from_args(args)
    speeds, angles = np.unique(args.speeds), np.unique(np.mod(args.angles, 360.0))
    unique = speeds.size * np.unique(np.minimum(angles, 360.0 - angles)).size
    budget.check('polar', budget.polar(unique))
    sea = SpectralSea(args.hs, args.tp, args.gamma)
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
    with Progress(TextColumn('{task.description}'), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  console=Console(file=sys.stderr), disable=args.no_progress, transient=False) as bar:
        task = bar.add_task('polar cells', total=unique)
        table = polar_table(vessel, sea, args.wave_direction, speeds, angles, duration=args.duration,
                            roll_limit_deg=args.roll_limit, roll_period_s=args.roll_period,
                            synchronous_band=args.synchronous_band, parametric_band=args.parametric_band,
                            surf_riding_rule=args.surf_riding_rule, progress=lambda: bar.advance(task))
    meta = dict(table.meta)
    meta['conventions'] = ('encounter angle alpha: 0 head sea, 90 waves from starboard, 180 following (Circ.1228); '
                           'course = wave direction - alpha (compass); roll statistics at the encounter frequency; '
                           'significant amplitude 2 sqrt(m0) single amplitude; hazards 1/0 (docs/underway.md)')
    meta['parametric_wavelength_band'] = '0.8-1.2 of L'
    write_columns(table.columns, args.format, meta=meta)
    if args.plot:
        from ..analysis.polar_plot import plot_polar
        path = plot_polar(table, args.plot, present=args.present, title=vessel.name)
        print(f'wrote {path}', file=sys.stderr)
