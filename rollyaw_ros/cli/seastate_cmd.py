"""``rollyaw seastate`` and ``rollyaw plot seastate``: sea state, roll natural frequency and GM from the IMU of a
recording (the inputs of ``rollyaw replay``: CSV or rosbag2), with the node's estimator
(:class:`rollyaw_ros.identification.SeaStateEstimator`); docs/seastate.md.
"""
from __future__ import annotations

import argparse
import math
import sys
from typing import TYPE_CHECKING

from ..identification.analyze import GM_METHODS
from ..io.progress import add_progress_options, progress_bar, progress_choice
from ..io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path
from . import budget
from .common import (
    CliError,
    add_format_option,
    add_plot_output,
    add_remap_option,
    number,
    read_recording_args,
    write_columns,
)

if TYPE_CHECKING:
    from ..identification.result import SeaStateEstimate

MAX_ESTIMATES = 100_000


def _add_options(p):
    p.add_argument('--input', required=True, metavar='FILE.csv|BAG',
                   help='CSV (t_s, roll_rad [, yaw_rad, hs_m, tp_s, ...], as rollyaw replay) or a rosbag2 '
                   '(directory / .mcap / .db3; the .../imu topic, and the sea-state topics replay reads, '
                   'if recorded, for the plot)')
    add_remap_option(p)
    p.add_argument('--window', type=number(60.0, 86400.0), default=1200.0, metavar='S',
                   help='analysis window, s (default 1200)')
    p.add_argument('--min-window', type=number(60.0, 86400.0), default=300.0, metavar='S',
                   help='shortest window an estimate is attempted on, s (default 300)')
    p.add_argument('--gm-tolerance', type=number(0.0, 1.0, low_open=True, high_open=True), default=0.10,
                   metavar='FRACTION', help='GM change the stability verdict judges (default 0.10)')
    p.add_argument('--gamma', type=number(1.0, 7.0), default=None,
                   help='hold the JONSWAP peak enhancement fixed (default: fitted in [1, 7])')
    p.add_argument('--cross', action='store_true',
                   help='bivariate likelihood with the roll-yaw cross spectrum (sharper, more sensitive to '
                   'model error; docs/seastate.md)')
    p.add_argument('--gm-method', choices=GM_METHODS, default=None,
                   help='where GM and the stability verdict come from: the Whittle fit, the roll/yaw transfer '
                   'function near the roll resonance, or their consistent combination (default: the '
                   "estimator's; docs/seastate.md)")
    p.add_argument('--vessel', default=NODE_VESSEL_FILE, metavar='FILE',
                   help=f'vessel file (default: the node\'s, {NODE_VESSEL_FILE})')
    p.add_argument('--unknown-ship', action='store_true',
                   help='the ship has no vessel file: fill only what its roll tells without one (significant roll '
                   'amplitude, rad; Tz, s; the roll peak, rad/s; the natural roll period, s, read through the '
                   '--vessel RAO as a stand-in, approximate); Hs, Tp, gamma and GM are NaN; '
                   'docs/seastate.md')


def register(commands: argparse._SubParsersAction, plots: argparse._SubParsersAction) -> None:
    """Add this module's sub-commands to ``commands`` and its figures to ``plots``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The top-level sub-parser set.
    plots : argparse._SubParsersAction
        The sub-parser set under ``rollyaw plot``.
    """
    p = commands.add_parser('seastate', help='sea state (Hs, Tp), roll natural frequency, damping and GM '
                            'estimated from the IMU roll and yaw of a recording, over time')
    _add_options(p)
    p.add_argument('--step', type=number(1.0, 86400.0), default=60.0, metavar='S',
                   help='time between estimates, s (default 60)')
    add_progress_options(p)
    add_format_option(p)
    p.set_defaults(func=cmd_seastate)
    q = plots.add_parser('seastate', help='estimated vs true (when the input has it) wave spectrum and '
                         'estimated vs measured roll (and yaw) response spectrum of one window')
    _add_options(q)
    q.add_argument('--at', type=number(), default=None, metavar='S',
                   help='end of the window, s (default: the end of the recording)')
    add_plot_output(q)
    q.set_defaults(func=cmd_plot_seastate)


def _samples(args, vessel=None):
    """(imu samples [(t, roll, yaw)], the true sea or None, span s) of the input: the last valid recorded
    ``wave/spectrum`` (checked as the node does, against ``vessel``) if any, else the last (hs, tp).
    """
    from ..app.inputs import check_imu
    from ..app.sea_inputs import parse_spectrum
    recording = read_recording_args(args, 'seastate', budget.replay_max_events())
    samples, sea, spectrum = [], {}, None
    for ev in sorted(recording.events, key=lambda e: e.t):
        if ev.kind == 'imu':
            if ev.value[0] == 'raw':
                angles, bad = check_imu(ev.value[1:5], ev.value[5])
                if bad:
                    continue
                roll, yaw = angles
            else:
                roll, yaw = ev.value[:2]
            samples.append((ev.t, roll, yaw))
        elif ev.kind in ('significant_height', 'peak_period') and math.isfinite(ev.value) and ev.value > 0:
            sea[ev.kind] = ev.value
        elif ev.kind == 'spectrum' and vessel is not None:
            spectrum = parse_spectrum(*ev.value, vessel)[0] or spectrum
    if not samples:
        raise CliError('the input has no IMU samples (roll_rad, yaw_rad or an .../imu topic)')
    span = samples[-1][0] - samples[0][0]
    true_sea = spectrum or ((sea['significant_height'], sea['peak_period'])
                            if {'significant_height', 'peak_period'} <= set(sea) else None)
    return samples, true_sea, span


def _estimator(args):
    from ..identification import SeaStateEstimator
    if args.min_window > args.window:
        raise CliError(f'--min-window {args.min_window:g} s is longer than --window {args.window:g} s')
    vessel = load_vessel(resolve_vessel_path(args.vessel))
    more = {} if args.gm_method is None else {'gm_method': args.gm_method}
    return SeaStateEstimator(vessel, window=args.window, min_window=args.min_window,
                             gm_tolerance=args.gm_tolerance, gamma=args.gamma, cross=args.cross, **more)


def cmd_seastate(args: argparse.Namespace) -> None:
    """Run ``rollyaw seastate``.

    Sea state (Hs, Tp), roll natural frequency, damping and GM estimated from the IMU roll and yaw of a
    recording, over time.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw seastate`` (see its ``--help``, units there).

    Raises
    ------
    CliError
        On a bad argument or input (printed as one line, exit status 2).
    """
    from ..identification import column_names
    samples, _, span = _samples(args)
    n_est = math.floor(span / args.step) + 1
    if n_est > MAX_ESTIMATES:
        raise CliError(f'--step {args.step:g} s over {span:.6g} s is {n_est} estimates (max {MAX_ESTIMATES})')
    budget.check('seastate', budget.seastate(len(samples), n_est))
    est = _estimator(args)
    t0 = samples[0][0]
    rows = []
    next_t = t0 + args.step
    with progress_bar('rollyaw seastate', n_est, progress_choice(args), unit='estimates') as bar:
        for t, roll, yaw in samples:
            while t > next_t:
                rows.append(est.estimate(next_t))
                bar.advance()
                next_t += args.step
            est.add(t, roll, yaw)
        rows.append(est.estimate(samples[-1][0]))
        bar.advance()
    if any(r.from_roll_alone for r in rows):
        print('rollyaw seastate: note: the input has no heading (yaw) in some windows: their estimates are the roll '
              "spectrum's alone, where Hs, Tp and GM trade off (on independent truths wrong by tens of per cent); the "
              'node reports such an estimate but does not run on it (docs/any_ship.md)', file=sys.stderr)
    names = column_names()
    table = [unknown_ship_columns(r) if args.unknown_ship else r.columns() for r in rows]
    cols = {n: [c[n] for c in table] for n in names}
    meta = {'vessel': est.vessel.name, 'window_s': args.window, 'step_s': args.step,
            'gm_file_m': est.vessel.gm, 'likelihood': 'bivariate' if args.cross else 'composite',
            'gm_method': est.options.gm_method}
    if args.unknown_ship:
        meta.update(vessel=f'none (no vessel file; stand-in RAO for the natural period: {est.vessel.name})',
                    gm_file_m=math.nan)
    write_columns(cols, args.format, meta=meta)


# Without the ship's own vessel file these are the stand-in vessel's, not the ship's: left empty.
NEEDS_VESSEL = ('hs_m', 'hs_sigma_m', 'tp_s', 'tp_sigma_s', 'gamma', 'gamma_sigma', 'hs_in_table_m',
                'roll_damping_extra_ratio', 'gm_m', 'gm_sigma_m', 'gm_file_m', 'gm_change', 'gm_change_sigma')


def unknown_ship_columns(estimate: SeaStateEstimate) -> dict[str, object]:
    """The columns of ``estimate`` for a ship with no vessel file (--unknown-ship).

    The vessel-dependent ones (:data:`NEEDS_VESSEL`) NaN, the verdict 'unknown'; ``valid`` and ``reason`` are
    the fit's (the natural period's), the roll's own statistics are filled whenever the window had a spectrum.

    Parameters
    ----------
    estimate : SeaStateEstimate
        The IMU sea-state estimate.

    Returns
    -------
    dict
        {column: value}, units in the names.
    """
    cols = estimate.columns()
    for name in NEEDS_VESSEL:
        cols[name] = math.nan
    cols.update(stability='unknown', stability_message='GM not estimated: the ship has no vessel file (its '
                'inertia is unknown)')
    return cols


def cmd_plot_seastate(args: argparse.Namespace) -> None:
    """Run ``rollyaw plot seastate``.

    Estimated vs true (when the input has it) wave spectrum and estimated vs measured roll (and yaw) response
    spectrum of one window.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw plot seastate`` (see its ``--help``, units there).

    Raises
    ------
    CliError
        On a bad argument or input (printed as one line, exit status 2).
    """
    from ..analysis.plots import plot_seastate
    if args.unknown_ship:
        raise CliError('--unknown-ship: the figure is the wave spectrum estimated through the vessel\'s RAO, which '
                       'a ship without a vessel file does not have (rollyaw seastate --unknown-ship gives its columns)')
    est = _estimator(args)
    samples, true_sea, _ = _samples(args, est.vessel)
    budget.check('plot seastate', budget.seastate(len(samples), 1))
    for row in samples:
        est.add(*row)
    at = samples[-1][0] if args.at is None else args.at
    e = est.estimate(at)
    if e.spectra is None:
        raise CliError(f'no spectrum to plot at t = {at:g} s: {e.reason}')
    path = plot_seastate(e, est.vessel, args.out, true_sea=true_sea)
    print(f'rollyaw plot seastate: wrote {path}' + ('' if e.valid else f' (estimate not valid: {e.reason})'),
          file=sys.stderr)
