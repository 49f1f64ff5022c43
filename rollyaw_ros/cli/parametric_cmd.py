"""``rollyaw parametric-eval``: the parametric-roll detector on independent truths (issue 25; docs/parametric_roll.md).

Detection delay after the roll envelope doubles and the hit rate within one roll period, in simulated onsets
(roll periods, nominal growth rates, regular and irregular waves, 1 and 10 Hz IMUs with 0.5 deg noise), and
false alarms per hour in seas without parametric excitation, with every baseline in the same run.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from typing import TYPE_CHECKING

import numpy as np

from ..core.errors import excerpt
from . import budget
from .common import json_value, number, parse_grid, write_columns

if TYPE_CHECKING:
    from ..analysis.parametric_eval import Evaluation

ROWS = ('summary', 'onsets', 'false-alarms')


def _rates(text):
    values = parse_grid(text, '--rates', 'Hz', max_count=8)
    base = max(10.0, float(values.max()))
    bad = [v for v in values if not (1.0 <= v <= 100.0) or abs(base / v - round(base / v)) > 1e-9]
    if bad:
        raise argparse.ArgumentTypeError(f'--rates {excerpt(text)}: IMU rates in [1, 100] Hz that divide the '
                                         f'highest of them and 10 Hz (e.g. 1,10 or 1,5,10)')
    return tuple(float(v) for v in values)


def _periods(text):
    values = parse_grid(text, '--periods', 's', max_count=20)
    if np.any(values < 4.0) or np.any(values > 40.0):
        raise argparse.ArgumentTypeError(f'--periods {excerpt(text)}: roll periods in [4, 40] s')
    return tuple(float(v) for v in values)


def _growths(text):
    values = parse_grid(text, '--growths', 'per roll period', max_count=20)
    if np.any(values > 1.5):
        raise argparse.ArgumentTypeError(f'--growths {excerpt(text)}: nominal growth rates sigma T0 in (0, 1.5] '
                                         'per roll period')
    return tuple(float(v) for v in values)


def _choices(option, allowed):
    def parse(text):
        names = tuple(dict.fromkeys(n.strip() for n in text.split(',') if n.strip()))
        bad = [n for n in names if n not in allowed]
        if not names or bad:
            raise argparse.ArgumentTypeError(f'{option} {excerpt(text)}: expected a comma list of '
                                             f'{", ".join(allowed)}')
        return names
    return parse


def register(commands: argparse._SubParsersAction, plots: argparse._SubParsersAction) -> None:
    """Add this module's sub-commands to ``commands`` and its figures to ``plots``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The top-level sub-parser set.
    plots : argparse._SubParsersAction
        The sub-parser set under ``rollyaw plot`` (``parametric-eval`` has its figure in ``--plot``).
    """
    from ..analysis.parametric_eval import GROWTHS, NULL_FAMILIES, PERIODS_S, SEAS
    p = commands.add_parser(
        'parametric-eval', help='parametric-roll detector on its independent truth: detection delay after the '
        'roll envelope doubles, hit rate within one roll period, false alarms per hour in seas without '
        'parametric excitation, baselines in the same run')
    p.add_argument('--seeds', type=number(1, 1000, integer=True), default=10, metavar='N',
                   help='simulated onsets per roll period, growth and sea (default 10)')
    p.add_argument('--rates', type=_rates, default=(1.0, 10.0), metavar='HZ,...',
                   help='IMU rates, Hz (default 1,10; each in [1, 100] Hz and dividing the highest and 10 Hz)')
    p.add_argument('--periods', type=_periods, default=PERIODS_S, metavar='S,...',
                   help='natural roll periods T0 of the onsets and of the seas without parametric excitation, s, '
                   'in [4, 40] (default 10,20,32)')
    p.add_argument('--growths', type=_growths, default=GROWTHS, metavar='SIGMA_T0,...',
                   help='nominal growth rates of the onsets, sigma T0 per roll period, in (0, 1.5] '
                   '(default 0.2,0.4,0.8)')
    p.add_argument('--seas', type=_choices('--seas', SEAS), default=SEAS, metavar='KIND,...',
                   help='onset seas: regular (a regular wave, as in a model basin) and/or irregular (default both)')
    p.add_argument('--false-alarm-hours', type=number(0.0, 10_000.0, low_open=True), default=10.0, metavar='H',
                   help='simulated hours per family of seas without parametric excitation, per rate, h '
                   '(default 10)')
    p.add_argument('--families', type=_choices('--families', NULL_FAMILIES), default=NULL_FAMILIES,
                   metavar='NAME,...', help='seas without parametric excitation: beam, head, following (encounter '
                   '0.5-3.5 w0), kf-eval (the kf-eval scenarios on the package truth, with pitch), tuned '
                   '(1.8-2.2 w0: the 2:1 condition without GM variation, a stress case) (default all)')
    p.add_argument('--seed', type=number(0, 2 ** 32 - 1, integer=True), default=0, help='random seed (default 0)')
    p.add_argument('--rows', choices=ROWS, default='summary',
                   help='table/csv rows: summary (per rate and detector, default), onsets (per condition) or '
                   'false-alarms (per family); json has all three')
    p.add_argument('--format', choices=('table', 'csv', 'json'), default='table', help='output format')
    p.add_argument('--plot', metavar='FILE.png', help='figure: delay after doubling (CDF), hit rate per growth '
                   'and period, false alarms per hour with 95 %% bounds (png, pdf or svg)')
    p.add_argument('--no-progress', action='store_true', help='no progress display on stderr')
    p.set_defaults(func=cmd_parametric_eval)


class _Progress:
    """A rich progress bar on stderr (nothing with --no-progress)."""

    def __init__(self, enabled):
        self.bar = None
        if enabled:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
            self.bar = Progress(TextColumn('rollyaw parametric-eval: {task.description}'), BarColumn(),
                                MofNCompleteColumn(), TimeElapsedColumn(), console=Console(file=sys.stderr),
                                transient=True)
            self.bar.start()
            self.task = self.bar.add_task('simulating', total=None)

    def __call__(self, step, total, what):
        if self.bar is not None:
            self.bar.update(self.task, completed=step, total=total, description=what)

    def stop(self):
        if self.bar is not None:
            self.bar.stop()


def summary_rows(ev: Evaluation) -> list[dict[str, object]]:
    """The summary rows of ``rollyaw parametric-eval``, one per rate and detector.

    Per rate and detector: onsets, hits, hit rate, delay quantiles (roll periods after the doubling),
    false alarms over all families but 'tuned' and in 'tuned'.

    Parameters
    ----------
    ev : Evaluation
        The result of :func:`rollyaw_ros.analysis.parametric_eval.evaluate`.

    Returns
    -------
    list of dict
        {column: value} rows: ``rate_Hz`` (Hz), ``detector``, ``onsets``, ``hits``, ``hit_rate``,
        ``within_2_periods``, ``within_3_periods`` (fractions), ``missed``, ``delay_p10_periods``,
        ``delay_median_periods``, ``delay_p90_periods`` (roll periods after the doubling), ``exposure_h`` (h),
        ``false_alarms``, ``false_alarms_per_h``, ``false_alarms_per_h_upper95`` (1/h, the 95 % Poisson upper
        bound), ``tuned_exposure_h`` (h), ``tuned_false_alarms``.
    """
    out = []
    for rate in ev.meta['rates_Hz']:
        for name in ('detector', *ev.meta['baselines']):
            rows = [r for r in ev.onsets if r['rate_Hz'] == rate and r['detector'] == name]
            onsets = sum(r['onsets'] for r in rows)
            hits = sum(r['hits'] for r in rows)
            d = ev.delays.get(f'{rate:g} Hz/{name}', np.array([]))
            finite = d[np.isfinite(d)] if d.size else d
            nulls = [r for r in ev.nulls if r['rate_Hz'] == rate and r['detector'] == name]
            main = [r for r in nulls if r['family'] != 'tuned']
            tuned = [r for r in nulls if r['family'] == 'tuned']
            hours = sum(r['exposure_h'] for r in main)
            alarms = sum(r['false_alarms'] for r in main)
            from ..analysis.parametric_eval import poisson_upper
            out.append({
                'rate_Hz': rate, 'detector': name, 'onsets': onsets, 'hits': hits,
                'hit_rate': hits / onsets if onsets else math.nan,
                'within_2_periods': float(np.mean(d <= 2.0)) if d.size else math.nan,
                'within_3_periods': float(np.mean(d <= 3.0)) if d.size else math.nan,
                'missed': int(np.sum(~np.isfinite(d))) if d.size else 0,
                'delay_p10_periods': float(np.percentile(finite, 10)) if finite.size else math.nan,
                'delay_median_periods': float(np.median(finite)) if finite.size else math.nan,
                'delay_p90_periods': float(np.percentile(finite, 90)) if finite.size else math.nan,
                'exposure_h': hours, 'false_alarms': alarms,
                'false_alarms_per_h': alarms / hours if hours else math.nan,
                'false_alarms_per_h_upper95': poisson_upper(alarms, hours) if hours else math.nan,
                'tuned_exposure_h': sum(r['exposure_h'] for r in tuned),
                'tuned_false_alarms': sum(r['false_alarms'] for r in tuned),
            })
    return out


def _columns(rows):
    if not rows:
        return {}
    return {k: [r[k] for r in rows] for k in rows[0]}


def cmd_parametric_eval(args: argparse.Namespace) -> None:
    """Run ``rollyaw parametric-eval``.

    The parametric-roll detector and its baselines on independent truths: detection delay after the roll
    envelope doubles (roll periods), hit rate within one roll period, false alarms per hour; a table, CSV or
    JSON on stdout and the figure with ``--plot``.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw parametric-eval`` (see its ``--help``, units there).
    """
    from ..analysis.parametric_eval import evaluate
    budget.check('parametric-eval', budget.parametric_eval(
        len(args.periods) * len(args.growths) * len(args.seas), args.seeds, args.rates, args.periods,
        args.false_alarm_hours, args.families))
    progress = _Progress(not args.no_progress)
    try:
        ev = evaluate(runs=int(args.seeds), rates=args.rates, periods=args.periods, growths=args.growths,
                      seas=args.seas, null_hours=args.false_alarm_hours, families=args.families,
                      seed=int(args.seed), progress=progress)
        if args.plot:
            progress(1, 1, 'plot')
            from ..analysis.parametric_plots import plot_parametric_eval
            plot_parametric_eval(ev, args.plot)
    finally:
        progress.stop()
    summary = summary_rows(ev)
    meta = dict(ev.meta)
    meta['hit'] = 'alarm no later than one natural roll period T0 after the roll envelope doubles'
    if args.format == 'json':
        doc = {'meta': {k: json_value(v) if not isinstance(v, (list, dict)) else v for k, v in meta.items()},
               'summary': [{k: json_value(v) for k, v in r.items()} for r in summary],
               'onsets': [{k: json_value(v) for k, v in r.items()} for r in ev.onsets],
               'false_alarms': [{k: json_value(v) for k, v in r.items()} for r in ev.nulls]}
        json.dump(doc, sys.stdout, indent=1)
        sys.stdout.write('\n')
    else:
        rows = {'summary': summary, 'onsets': ev.onsets, 'false-alarms': ev.nulls}[args.rows]
        write_columns(_columns(rows), args.format, meta=meta if args.format == 'table' else None)
    if args.plot:
        print(f'rollyaw parametric-eval: wrote {args.plot}', file=sys.stderr)
