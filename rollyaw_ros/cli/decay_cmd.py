"""``rollyaw decay``: roll-decay analysis of a free-decay record (issue 23, item 5; docs/decay.md).

The release, the extrema, the damped natural period (zero crossings, peak spacing), the decrement curve
dphi = a phi_m + b phi_m^2 and a whole-record fit of phi'' + 2 zeta w0 phi' + q |phi'| phi' + w0^2 phi = 0,
the equivalent linear damping ratio at stated amplitudes with 1-sigma uncertainties, dimensional B44 with a
restoring C44 (``--vessel``, ``--c44`` or ``--gm`` with ``--volume``), a figure and the vessel file's
``viscous_roll_damping`` block. Beside that two-term model, the cubic model (cubic damping q3 phi'^3 and a cubic
restoring w0^2 k3 phi^3: the decrement curve with a cubic term, the period against amplitude, and the whole
record), each cubic term kept only where the data resolve it (``--no-cubic``: not fitted).
"""
from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from . import budget
from .common import CliError, json_value, number, roll_amplitudes, write_columns


def register(commands: argparse._SubParsersAction, plots: argparse._SubParsersAction) -> None:
    """Add this module's sub-commands to ``commands`` and its figures to ``plots``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The top-level sub-parser set.
    plots : argparse._SubParsersAction
        The sub-parser set under ``rollyaw plot``.
    """
    p = commands.add_parser('decay', help='roll-decay analysis: release, extrema, natural period, linear and '
                            'quadratic damping (decrement curve and whole-record fit), equivalent linear damping '
                            'at stated amplitudes, the vessel file\'s viscous block')
    p.add_argument('--input', required=True, metavar='DECAY.csv',
                   help='CSV with columns t_s (s) and roll_rad (rad) or roll_deg (deg); "#" lines are comments, '
                   'other columns ignored, an empty roll cell is a missing sample')
    p.add_argument('--format', choices=('table', 'csv', 'json'), default='table',
                   help='output format (default: the summary and an aligned table); json has everything')
    p.add_argument('--rows', choices=('amplitudes', 'peaks'), default='amplitudes',
                   help='the table (and csv) rows: the report at --amplitudes (default), or the extrema used')
    p.add_argument('--amplitudes', type=roll_amplitudes, default=np.array([5.0, 10.0, 15.0]), metavar='DEG,...',
                   help='roll amplitudes of the report, deg (comma list or START:STOP:STEP; default 5,10,15)')
    p.add_argument('--plot', metavar='FILE.png', help='figure: record, extrema and fits; decrement curve; '
                   'equivalent damping against amplitude (png, pdf or svg)')
    p.add_argument('--out-viscous', metavar='FILE.yaml',
                   help='write the vessel file\'s viscous_roll_damping block (SI; docs/vessel_format.md): '
                   'quadratic = B44q, linear = the decay\'s linear B44 minus the --vessel table\'s B44 '
                   '(radiation and B44_visc) at the natural frequency; needs --vessel')
    p.add_argument('--vessel', metavar='FILE', help='vessel file: C44 = rho g V GM for dimensional damping, and '
                   'its table B44 for --out-viscous (a file name or one of config/vessels)')
    p.add_argument('--c44', type=number(0.0, 1e30, low_open=True), metavar='N_M_PER_RAD',
                   help='roll restoring C44 (N m/rad) for dimensional damping, instead of --vessel')
    p.add_argument('--gm', type=number(0.0, 1e4, low_open=True), metavar='M',
                   help='metacentric height GM (m); with --volume gives C44 = rho g V GM')
    p.add_argument('--volume', type=number(0.0, 1e12, low_open=True), metavar='M3',
                   help='displaced volume V (m^3), with --gm')
    p.add_argument('--rho', type=number(1.0, 1e4), default=1025.0, metavar='KG_M3',
                   help='water density with --gm/--volume (kg/m^3, default 1025)')
    p.add_argument('--g', type=number(0.1, 100.0), default=9.81, metavar='M_S2',
                   help='gravity with --gm/--volume (m/s^2, default 9.81)')
    p.add_argument('--scale', type=number(1.0, 1e4), default=1.0, metavar='LAMBDA',
                   help='Froude scale of a model-scale record (times x sqrt(LAMBDA); angles and damping ratios '
                   'unchanged): the results are at full scale (default 1: the record is full scale)')
    p.add_argument('--cutoff', type=number(0.0, 100.0), default=4.0, metavar='FACTOR',
                   help='low-pass cutoff of the extremum search, multiples of the roll frequency (default 4; '
                   '0: no filter)')
    p.add_argument('--min-amplitude', type=number(0.0, 90.0, low_open=True), metavar='DEG',
                   help='smallest extremum used, deg (default: 10 noise sigmas or 5 %% of the release '
                   'amplitude, the larger)')
    p.add_argument('--skip-peaks', type=number(0, 1000, integer=True), default=0, metavar='N',
                   help='free-decay extrema dropped after the release (default 0)')
    p.add_argument('--no-record-fit', action='store_true', help='decrement analysis only (no whole-record fit)')
    p.add_argument('--no-cubic', action='store_true', help='no cubic model (cubic damping and cubic restoring): '
                   'the two-term analysis only, about half the time')
    p.add_argument('--no-progress', action='store_true', help='no progress display on stderr')
    p.set_defaults(func=cmd_decay)


def _c44(args):
    """(C44 N m/rad or None, vessel or None, where it came from)."""
    given = [name for name, v in (('--vessel', args.vessel), ('--c44', args.c44)) if v is not None]
    if args.gm is not None or args.volume is not None:
        if args.gm is None or args.volume is None:
            raise CliError('--gm and --volume go together (C44 = rho g V GM)')
        given.append('--gm/--volume')
    if len(given) > 1:
        raise CliError(f'give one of --vessel, --c44, --gm with --volume (got {", ".join(given)})')
    if args.out_viscous and args.vessel is None:
        raise CliError('--out-viscous needs --vessel: the viscous block is what the decay adds to the vessel '
                       "table's radiation damping B44")
    if args.vessel is not None:
        from ..io.vessel_file import load_vessel, resolve_vessel_path
        vessel = load_vessel(resolve_vessel_path(args.vessel))
        return vessel.C44, vessel, f'vessel {vessel.name}'
    if args.c44 is not None:
        return args.c44, None, '--c44'
    if args.gm is not None:
        return args.rho * args.g * args.volume * args.gm, None, 'rho g V GM'
    return None, None, ''


class _Progress:
    """A rich progress display on stderr (nothing with --no-progress)."""

    def __init__(self, enabled):
        self.bar = None
        if enabled:
            from rich.console import Console
            from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn
            self.bar = Progress(SpinnerColumn(), TextColumn('rollyaw decay: {task.description}'),
                                TimeElapsedColumn(), console=Console(file=sys.stderr), transient=True)
            self.bar.start()
            self.task = self.bar.add_task('reading', total=None)

    def __call__(self, stage):
        if self.bar is not None:
            self.bar.update(self.task, description=stage)

    def stop(self):
        if self.bar is not None:
            self.bar.stop()


def cmd_decay(args: argparse.Namespace) -> None:
    """Run ``rollyaw decay``.

    Roll-decay analysis: release, extrema, natural period, linear and quadratic damping (decrement curve and
    whole-record fit), equivalent linear damping at stated amplitudes, the vessel file's viscous block.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw decay`` (see its ``--help``, units there).
    """
    from ..identification.roll_decay import DecayOptions, amplitude_rows, analyze_decay, peak_rows, summary
    from ..io.decay_file import load_decay_csv
    c44, vessel, c44_from = _c44(args)
    progress = _Progress(not args.no_progress)
    try:
        record = load_decay_csv(args.input)
        budget.check('decay', budget.decay(record.t.size, cubic=not args.no_cubic and not args.no_record_fit))
        progress('extrema, periods and decrement')
        min_amp = None if args.min_amplitude is None else math.radians(args.min_amplitude)
        options = DecayOptions(cutoff=args.cutoff, skip_peaks=int(args.skip_peaks),
                               record_fit=not args.no_record_fit, min_amplitude_rad=min_amp,
                               cubic=not args.no_cubic)
        t = record.t * math.sqrt(args.scale)
        analysis = analyze_decay(t, record.roll, options, source=str(args.input), progress=progress)
        if args.plot:
            progress('plot')
            from ..analysis.decay_plots import plot_decay
            plot_decay(analysis, args.plot, title=f'rollyaw decay {args.input}'
                       + (f' (model scale 1:{args.scale:g}, shown at full scale)' if args.scale != 1 else ''))
    finally:
        progress.stop()
    amps = np.radians(args.amplitudes)
    summ = summary(analysis, c44)
    if c44 is not None:
        summ['C44_from'] = c44_from
    warnings = []
    if vessel is not None:
        warnings += _vessel_check(analysis, vessel, summ)
    meta = {'input': str(args.input), 'roll_column': record.roll_column, 'samples': int(record.t.size),
            'scale': args.scale, 'decrement': 'half cycle: dphi_n = |phi_n| - |phi_n+1| against phi_m',
            'zeta_eq': 'zeta + (4/(3 pi)) q phi_a = (a + b phi_a) / pi'}
    if not args.no_cubic:
        meta['cubic_model'] = ("phi'' + 2 zeta w0 phi' + q |phi'| phi' + q3 phi'^3 + w0^2 (phi + k3 phi^3) = 0; "
                               'dphi = a phi_m + b phi_m^2 + c phi_m^3, c = (3 pi/8) q3 w0; zeta_eq = zeta + '
                               '(4/(3 pi)) q phi_a + (3/8) q3 w0 phi_a^2; the viscous block stays two-term')
    amp_cols = amplitude_rows(analysis, amps, c44)
    pk_cols = peak_rows(analysis)
    if args.out_viscous:
        warnings += _write_viscous(analysis, vessel, args, summ)
    if args.format == 'json':
        doc = {'meta': meta, 'summary': {k: json_value(v) for k, v in summ.items()},
               'amplitudes': _records(amp_cols), 'peaks': _records(pk_cols)}
        json.dump(doc, sys.stdout, indent=1)
        sys.stdout.write('\n')
    else:
        cols = amp_cols if args.rows == 'amplitudes' else pk_cols
        write_columns(cols, args.format, meta={**meta, **summ} if args.format == 'table' else None)
    for line in warnings:
        print(f'rollyaw decay: warning: {line}', file=sys.stderr)
    if args.plot:
        print(f'rollyaw decay: wrote {args.plot}', file=sys.stderr)


def _records(cols):
    names = list(cols)
    n = len(cols[names[0]]) if names else 0
    return [{k: json_value(cols[k][i]) for k in names} for i in range(n)]


def _vessel_check(analysis, vessel, summ):
    """Compare the decay's I44 + A44 with the vessel file's at the measured natural frequency."""
    w0 = analysis.best()[0]
    coef = vessel.coefficients(np.atleast_1d(w0), out_of_range='clamp')
    m44 = float(coef.m44[0])
    summ['I44_plus_A44_file_kg_m2'] = m44
    summ['I44_plus_A44_decay_vs_file'] = summ['I44_plus_A44_kg_m2'] / m44 - 1
    summ['B44_table_kg_m2_per_s'] = float(coef.B44[0])
    out = []
    if bool(coef.clamped[0]):
        out.append(f'the natural frequency {w0:.4g} rad/s is outside the vessel table '
                   f'[{vessel.omega_range[0]:g}, {vessel.omega_range[1]:g}] rad/s: its ends were used (a model-scale '
                   'record needs --scale)')
    if abs(summ['I44_plus_A44_decay_vs_file']) > 0.2:
        out.append(f'I44 + A44 = C44 / w0^2 from the decay differs from the vessel file\'s by '
                   f'{100 * summ["I44_plus_A44_decay_vs_file"]:+.0f} % (check GM, --scale or the vessel)')
    return out


def _write_viscous(analysis, vessel, args, summ):
    from ..identification.roll_decay import dimensional
    from ..io.files import path_text
    inertia, b1, b2, w0, which = dimensional(analysis, vessel.C44)
    coef = vessel.coefficients(np.atleast_1d(w0), out_of_range='clamp')
    table_b44 = float(coef.B44[0])
    if vessel.viscous is not None and vessel.viscous.linear is not None:
        table_b44 -= float(np.interp(w0, vessel.omega, vessel.viscous.linear))   # the block this one replaces
    if not (math.isfinite(b1) and math.isfinite(b2)):
        raise CliError(f'the {which} fit gave no finite damping: no viscous block written')
    if not b2 >= 0:
        raise CliError(f'the fitted quadratic damping is negative (B44q = {b2:.4g} N m s^2, {which} fit): not a '
                       'viscous block; use a record with a wider amplitude range or --skip-peaks')
    linear = b1 - table_b44
    out = []
    if linear < 0:
        out.append(f'the decay\'s linear damping {b1:.4g} kg m^2/s is below the table\'s B44 {table_b44:.4g} '
                   f'kg m^2/s at {w0:.4g} rad/s: the block\'s linear part is written as 0')
        linear = 0.0
    amps = analysis.amplitudes
    source = (f'rollyaw decay of {path_text(args.input)}: {which} fit, w0 {w0:.5g} rad/s, B1 {b1:.5g} kg m^2/s '
              f'(table B44 {table_b44:.5g} at w0 subtracted), B44q {b2:.5g} N m s^2, C44 {vessel.C44:.5g} N m/rad, '
              f'amplitudes {math.degrees(amps.min()):.3g}-{math.degrees(amps.max()):.3g} deg'
              + (f', Froude scale 1:{args.scale:g}' if args.scale != 1 else ''))
    text = ('# viscous_roll_damping block written by rollyaw decay (SI units: linear kg m^2/s, quadratic N m s^2;\n'
            '# in a vessel file with units: tonne divide both by 1000). docs/decay.md, docs/vessel_format.md\n'
            'viscous_roll_damping:\n'
            f'  source: {json.dumps(source)}\n'
            f'  quadratic: {b2!r}\n'
            f'  linear: {linear!r}\n')
    with open(args.out_viscous, 'w') as handle:
        handle.write(text)
    summ['viscous_quadratic_N_m_s2'] = b2
    summ['viscous_linear_kg_m2_per_s'] = linear
    print(f'rollyaw decay: wrote {args.out_viscous}', file=sys.stderr)
    return out
