"""``rollyaw replay``: the node's estimator over recorded data (CSV or rosbag2), estimates and forecasts."""
from __future__ import annotations

import argparse
import csv
import json
import math
import sys

from ..core.errors import excerpt
from ..io.progress import add_progress_options, progress_bar, progress_choice
from . import budget
from .common import CliError, add_remap_option, read_recording_args


def _horizons(text):
    try:
        values = [float(v) for v in text.split(',') if v.strip()]
    except ValueError:
        raise CliError(f'--horizons {excerpt(text)}: expected a comma list of seconds, e.g. 1,5,10') from None
    if not values or len(values) > 100 or any(not (0 < v <= 600) for v in values):
        raise CliError(f'--horizons {excerpt(text)}: 1 to 100 horizons, each in (0, 600] s')
    return values


def register(commands: argparse._SubParsersAction, plots: argparse._SubParsersAction) -> None:
    """Add this module's sub-commands to ``commands`` and its figures to ``plots``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The top-level sub-parser set.
    plots : argparse._SubParsersAction
        The sub-parser set under ``rollyaw plot``.
    """
    p = commands.add_parser('replay', help="run the node's estimator (same code, same parameters file) over a "
                            'recorded CSV or rosbag2 and write estimates and forecasts')
    p.add_argument('input', help='CSV (t_s, roll_rad [, yaw_rad (without it the roll alone, the yaw columns '
                   'empty), pitch_rad, omega_rad_per_s, amplitude_m, hs_m, tp_s, speed_m_per_s, wave_direction_rad, '
                   'roll_true_rad, yaw_true_rad]) or a rosbag2 directory / .mcap / .db3 file; writes the estimates, '
                   'the forecasts and the parametric-roll and quiet-window columns')
    add_remap_option(p)
    p.add_argument('--params', metavar='FILE', help="the node's parameters file (config/rollyaw.yaml format; "
                   'default: the node defaults)')
    p.add_argument('--horizons', default='1,5,10', help='forecast horizons, s, comma list (default 1,5,10)')
    p.add_argument('--out', metavar='FILE.csv', help='output CSV (default: standard output)')
    p.add_argument('--score', action='store_true', help='add RMS errors against roll_true_rad, yaw_true_rad '
                   '(stderr, JSON) when the input has them')
    add_progress_options(p)
    p.set_defaults(func=cmd_replay)


def cmd_replay(args: argparse.Namespace) -> None:
    """Run ``rollyaw replay``.

    Run the node's estimator (same code, same parameters file) over a recorded CSV or rosbag2 and write
    estimates and forecasts.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw replay`` (see its ``--help``, units there).
    """
    from ..app.parameters import load_params
    from ..app.replay import Replay, columns, score
    horizons = _horizons(args.horizons)
    values, vessel = load_params(args.params)
    recording = read_recording_args(args, 'replay', budget.replay_max_events())
    events = recording.events
    times = [e.t for e in events]
    span = max(times) - min(times) if times else 0.0
    budget.check('replay', budget.replay(len(events), sum(e.kind == 'imu' for e in events), span,
                                         values['update_rate'], len(horizons)))
    rep = Replay(values, vessel)
    t0, done, total = (min(times) if times else 0.0), [0], max(1, math.ceil(span))
    try:
        with progress_bar('rollyaw replay: record time', total, progress_choice(args), unit='s') as bar:
            def seen(t):                     # the bar counts whole seconds of the record
                step = int(t - t0) - done[0]
                if step > 0:
                    bar.advance(step)
                    done[0] += step
            rows = rep.run(events, horizons, progress=seen)
            bar.advance(total - done[0])     # the last event's ticks are done
    finally:
        rep.close()
    out = open(args.out, 'w', newline='') if args.out else sys.stdout
    try:
        writer = csv.writer(out, lineterminator='\n')
        writer.writerow(columns(horizons))
        for r in rows:
            writer.writerow([repr(float(v)) for v in r[:-2]])
    finally:
        if args.out:
            out.close()
    s = rep.summary()
    print('rollyaw replay: ' + ', '.join(f'{k} {v}' for k, v in s.items()) + f', rows {len(rows)}', file=sys.stderr)
    if not rows:
        imu = sum(e.kind == 'imu' for e in events)
        print(f'rollyaw replay: no row written ({imu} IMU sample{"s" if imu != 1 else ""} over {span:g} s): '
              f'{rep.silence()}', file=sys.stderr)
    if args.score:
        sc = score(rows, horizons)
        if sc is None:
            print('rollyaw replay: --score: the input has no roll_true_rad, yaw_true_rad columns', file=sys.stderr)
        else:
            print('rollyaw replay: score ' + json.dumps(sc), file=sys.stderr)

