"""``rollyaw kf-eval`` and ``rollyaw plot kf-eval``: Monte Carlo evaluation of the roll/yaw Kalman filter."""
from __future__ import annotations

import argparse
import json
import math

from ..core.errors import excerpt
from ..io.kfeval_json import MAX_FREQUENCIES, read_kfeval_json
from ..io.progress import add_progress_options, progress_choice
from . import budget
from .common import (
    CliError,
    add_format_option,
    add_plot_output,
    add_vessel_options,
    nonnegative_float,
    number,
    parse_grid,
    parse_omega,
    positive_float,
    refuse_unused,
    vessel_from_args,
    write_columns,
)

SIGMA_DEG = number(0.0, 180.0, low_open=True)
PSD = number(0.0, 100.0)             # the node's range of the same parameters (README)
_PARSERS: dict[str, argparse.ArgumentParser] = {}   # 'kf-eval', 'plot kf-eval': their defaults (refuse_unused)
# the single-frequency evaluation's options, which the two other modes do not read
SINGLE_ONLY = ('omega', 'amplitude', 'imu_rate', 'horizon', 'forecast_every', 'truth', 'filters', 'roll_accel_psd',
               'yaw_accel_psd', 'wave_psd', 'heading_time_constant')
SHIPS_UNUSED = SINGLE_ONLY + ('burn_in', 'roll_sigma_deg', 'yaw_sigma_deg', 'gate_probability', 'scenario_filters')


def _horizons(text):
    """'START:STOP:STEP' (s, STOP included when on the grid) or a comma list of seconds >= 0."""
    return parse_grid(text, '--horizon', 's', allow_zero=True, max_count=10_000)


def _filters(text):
    from ..analysis.kfeval import EXTRA_FILTERS, FILTER_MODELS
    names = tuple(dict.fromkeys(n.strip() for n in text.split(',') if n.strip()))
    bad = [n for n in names if n not in FILTER_MODELS + EXTRA_FILTERS]
    if not names or bad:
        raise argparse.ArgumentTypeError(f"--filters {excerpt(text)}: expected a comma list of "
                                         f"{', '.join(FILTER_MODELS + EXTRA_FILTERS)}")
    return names


def _add_run_options(p):
    from ..estimation.filter_config import GroupFilterConfig
    d = GroupFilterConfig()
    add_vessel_options(p, omega=False)
    p.add_argument('--omega', type=parse_omega, default=parse_omega('0.5,0.74,1.0'),
                   metavar='W1,W2,...|START:STOP:STEP', help='wave frequencies, rad/s (default 0.5,0.74,1.0)')
    p.add_argument('--amplitude', type=number(0.0, 100.0, low_open=True), default=0.5,
                   help='wave amplitude D, m, in (0, 100] (default 0.5)')
    p.add_argument('--seed', type=number(0, integer=True), default=0, help='random seed, >= 0 (default 0)')
    p.add_argument('--duration', type=positive_float, default=300.0, help='length of each run, s (default 300)')
    p.add_argument('--imu-rate', type=number(0.0, 1e4, low_open=True), default=10.0,
                   help='IMU rate, Hz, in (0, 1e4] (default 10)')
    p.add_argument('--runs', type=number(1, integer=True), default=10,
                   help='Monte Carlo runs per frequency (default 10)')
    p.add_argument('--burn-in', type=nonnegative_float, default=60.0,
                   help='seconds excluded from RMS errors and forecast origins (default 60)')
    p.add_argument('--horizon', type=_horizons, default=_horizons('0:30:0.5'), metavar='START:STOP:STEP',
                   help='forecast horizons, s, multiples of the IMU period (default 0:30:0.5)')
    p.add_argument('--forecast-every', type=positive_float, default=1.0,
                   help='interval between forecast origins, s (default 1)')
    p.add_argument('--truth', choices=('full', 'C'), default='full',
                   help="truth model, also the 'C' filter's model: full (every term, default) or Case C "
                        '(threshold 0.01)')
    p.add_argument('--filters', type=_filters, default=('C', 'B', 'A'), metavar='C,B,A',
                   help="filters to evaluate (default C,B,A): C = on the truth model, B, A = the paper's cases; "
                        "also paper-C (threshold 0.01 even where it differs from the full model) and full")
    p.add_argument('--roll-sigma-deg', type=SIGMA_DEG, default=math.degrees(d.roll_sigma),
                   help='roll measurement noise std, deg, in (0, 180] (default 0.5)')
    p.add_argument('--yaw-sigma-deg', type=SIGMA_DEG, default=math.degrees(d.yaw_sigma),
                   help='yaw measurement noise std, deg, in (0, 180] (default 0.5)')
    p.add_argument('--roll-accel-psd', type=PSD, default=d.roll_accel_psd,
                   help=f'roll acceleration noise PSD, rad^2/s^3 (truth and filters; default {d.roll_accel_psd:g})')
    p.add_argument('--yaw-accel-psd', type=PSD, default=d.yaw_accel_psd,
                   help=f'yaw acceleration noise PSD, rad^2/s^3 (default {d.yaw_accel_psd:g})')
    p.add_argument('--wave-psd', type=PSD, default=d.wave_psd,
                   help=f'filter wave-state diffusion PSD, m^2/s (the truth wave is harmonic; default {d.wave_psd:g})')
    p.add_argument('--gate-probability', type=number(0.5, 1.0), default=d.gate_probability,
                   help=f'innovation gate probability in [0.5, 1] (default {d.gate_probability:g}; 1 = no gate)')
    p.add_argument('--heading-time-constant', type=number(0.0, 1e6, low_open=True), default=d.heading_time_constant,
                   help=f'mean-heading low-pass time constant, s (default {d.heading_time_constant:g})')
    p.add_argument('--scenarios', metavar='NAMES', default=None,
                   help='run the issue-12 scenarios instead (independent truth simulator, the node\'s '
                        'Estimator, baselines zero/persistence/AR/best linear predictor): all, regular, '
                        'irregular, robust, heading or names '
                        '(regular-0.5, jonswap-0.75, mismatch-gm, rest, heel, turn, autopilot, ...); --runs, '
                        '--duration, --seed, --burn-in (scored from it, s), --vessel, --scenario-filters, the two '
                        'sigmas and --gate-probability apply (the IMU is 10 Hz; the single-frequency options are '
                        'refused); progress on stderr')
    p.add_argument('--ships', action='store_true',
                   help='run the data-driven model on other ships instead (issue 23: Froude-scaled 60 m / 250 m '
                        'ships, roll periods 8-20 s, 10 Hz and 1 Hz IMUs, no vessel and no sea state, from the first '
                        'sample; forecasts scored after 180 s against AR, zero, persistence and the best linear '
                        'predictor); --runs, --duration (s), --seed and --vessel apply, the other run options are '
                        'refused')
    p.add_argument('--scenario-filters', default='spectral', metavar='spectral,group',
                   help="filters run in --scenarios (default spectral; group = the issue-5 filter; measured = the "
                        "spectral filter on the measured response, no vessel and no sea state, from the first sample; "
                        "spectral-measured = the spectral filter handed the measured response every 30 s, vessel kept; "
                        "spectral+blend = the spectral filter with the roll forecast blended as the node publishes it, "
                        "forecast_blend_window 600 s)")
    add_progress_options(p)


def register(commands: argparse._SubParsersAction, plots: argparse._SubParsersAction) -> None:
    """Add this module's sub-commands to ``commands`` and its figures to ``plots``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The top-level sub-parser set.
    plots : argparse._SubParsersAction
        The sub-parser set under ``rollyaw plot``.
    """
    p = commands.add_parser('kf-eval', help='Monte Carlo evaluation of the roll/yaw Kalman filter on the full '
                            'model, Case B and Case A, against persistence and the RAO predictor')
    _add_run_options(p)
    add_format_option(p)
    p.set_defaults(func=cmd_kf_eval)
    _PARSERS['kf-eval'] = p

    p = plots.add_parser('kf-eval', help='forecast RMS error of roll and yaw against horizon for each model')
    p.add_argument('--input', metavar='FILE.json', help='plot a saved `rollyaw kf-eval --format json` output '
                   'instead of running the evaluation')
    _add_run_options(p)
    add_plot_output(p)
    p.set_defaults(func=cmd_plot_kf_eval)
    _PARSERS['plot kf-eval'] = p


def _refuse_unused(args, parser):
    """The options the chosen mode (single frequency, --scenarios, --ships) would ignore, refused."""
    if args.ships and args.scenarios:
        raise CliError('--ships and --scenarios are two evaluations: choose one')
    if args.ships:
        refuse_unused(args, parser, SHIPS_UNUSED, 'to --ships (its IMUs, noise and scoring are fixed: 10 and 1 Hz, '
                      '0.5 deg, from 180 s; --runs, --duration, --seed and --vessel apply)')
    elif args.scenarios:
        refuse_unused(args, parser, SINGLE_ONLY, 'to --scenarios (a 10 Hz IMU, the horizons 0-30 s and each filter\'s '
                      'own configuration; --runs, --duration, --seed, --burn-in, --vessel, --scenario-filters, '
                      '--roll-sigma-deg, --yaw-sigma-deg and --gate-probability apply)')
    else:
        refuse_unused(args, parser, ('scenario_filters',), 'without --scenarios')


def _evaluate(args):
    from ..analysis.kfeval import evaluate
    from ..estimation.filter_config import GroupFilterConfig
    vessel = vessel_from_args(args)
    vessel.coefficients(args.omega)  # OutOfRangeError names the frequency and the table's range
    config = GroupFilterConfig(roll_accel_psd=args.roll_accel_psd, yaw_accel_psd=args.yaw_accel_psd,
                          wave_psd=args.wave_psd, roll_sigma=math.radians(args.roll_sigma_deg),
                          yaw_sigma=math.radians(args.yaw_sigma_deg), gate_probability=args.gate_probability,
                          heading_time_constant=args.heading_time_constant)
    if args.burn_in >= args.duration:
        raise CliError(f'--burn-in {args.burn_in:g} s must be shorter than --duration {args.duration:g} s')
    budget.check(args.command if args.command != 'plot' else 'plot kf-eval',
                 budget.kf_eval(len(args.omega), args.runs, len(args.filters), args.duration, args.imu_rate,
                                args.burn_in, args.horizon, args.forecast_every))
    try:
        return evaluate(vessel, args.omega, amplitude=args.amplitude, config=config, duration=args.duration,
                        rate=args.imu_rate, runs=args.runs, seed=args.seed, burn_in=args.burn_in,
                        horizons=args.horizon, forecast_every=args.forecast_every, truth_case=args.truth,
                        models=args.filters)
    except ValueError as exc:
        raise CliError(str(exc)) from None


def _scenario_doc(args):
    from dataclasses import replace

    from ..analysis.scenarios import EVAL_FILTERS, HORIZONS, SPECTRAL_KINDS, evaluate_scenarios, select
    from ..estimation.estimator import config_for
    filters = tuple(n.strip() for n in args.scenario_filters.split(',') if n.strip())
    if not filters or any(f not in EVAL_FILTERS for f in filters):
        raise CliError(f"--scenario-filters {excerpt(args.scenario_filters)}: expected a comma list of "
                       f"{', '.join(EVAL_FILTERS)}")
    chosen = select(args.scenarios)
    if args.burn_in + max(HORIZONS) >= args.duration:
        raise CliError(f'--burn-in {args.burn_in:g} s leaves no forecast origin in --duration {args.duration:g} s '
                       f'(the scenarios forecast {max(HORIZONS):g} s ahead)')
    budget.check('kf-eval --scenarios', budget.scenarios(len(chosen), args.runs, args.duration, len(filters)))
    vessel = vessel_from_args(args)
    configs = {kind: replace(config_for('spectral' if kind in SPECTRAL_KINDS else kind),
                             roll_sigma=math.radians(args.roll_sigma_deg), yaw_sigma=math.radians(args.yaw_sigma_deg),
                             gate_probability=args.gate_probability)
               for kind in filters}
    return evaluate_scenarios(vessel, chosen, configs, runs=args.runs, duration=args.duration,
                              seed=args.seed, filters=filters, show_progress=progress_choice(args),
                              burn_in=args.burn_in)


def print_scenarios(doc: dict, fmt: str) -> None:
    """Print the scenario rows of a ``kf-eval --scenarios`` document as a table (units in the column names).

    Parameters
    ----------
    doc : dict
        The kf-eval document ({'scenarios': rows, 'meta': ...}).
    fmt : str
        'json' (the whole document) or a table format of :func:`~rollyaw_ros.cli.common.write_columns`.
    """
    rows = doc['scenarios']
    if fmt == 'json':
        print(json.dumps(doc, indent=1))
        return
    keys = ['scenario', 'model', 'roll_true_rms_rad', 'roll_fc5_rms_rad', 'roll_fc10_rms_rad', 'roll_fc5_over_blp',
            'roll_fc10_over_blp', 'roll_fc5_over_blp_heading', 'roll_fc10_over_blp_heading', 'yaw_fc5_rms_rad',
            'roll_est_rms_rad',
            'yaw_est_rms_rad', 'roll_est_cover', 'roll_fc5_cover', 'yaw_est_cover', 'roll_rate_est_rms_rad_per_s',
            'yaw_rate_est_rms_rad_per_s', 'roll_rate_est_cover', 'yaw_rate_est_cover', 'gated_fraction',
            'inflations', 'lockouts', 'resets']
    write_columns({k: [r.get(k, float('nan')) for r in rows] for k in keys}, fmt,
                  meta={k: v for k, v in doc['meta'].items() if k != 'truth'})


def _ships(args):
    from ..analysis.ships_eval import CASES, RATES, evaluate_ships
    budget.check('kf-eval --ships', budget.scenarios(len(CASES) * len(RATES), args.runs, args.duration, 1))
    if args.duration <= 200.0:
        raise CliError(f'--duration {args.duration:g} s: the ships are scored after 180 s, give more than 200 s')
    rows = evaluate_ships(vessel_from_args(args), runs=args.runs, duration=args.duration, seed=args.seed)
    keys = ['ship', 'scenario', 'imu_rate_hz', 'model', 'roll_true_rms_rad', 'roll_fc5_rms_rad', 'roll_fc10_rms_rad',
            'roll_fc5_over_blp', 'roll_fc10_over_blp', 'roll_fc5_cover', 'roll_est_cover', 'yaw_est_cover',
            'first_forecast_s', 'resets', 'lockouts']
    return rows, keys


def cmd_kf_eval(args: argparse.Namespace) -> None:
    """Run ``rollyaw kf-eval``.

    Monte Carlo evaluation of the roll/yaw Kalman filter on the full model, Case B and Case A, against
    persistence and the RAO predictor.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw kf-eval`` (see its ``--help``, units there).
    """
    _refuse_unused(args, _PARSERS['kf-eval'])
    if args.ships:
        rows, keys = _ships(args)
        if args.format == 'json':
            print(json.dumps({'ships': rows}, indent=1))
        else:
            write_columns({k: [r.get(k, float('nan')) for r in rows] for k in keys}, args.format)
        return
    if args.scenarios:
        print_scenarios(_scenario_doc(args), args.format)
        return
    ev = _evaluate(args)
    doc = ev.to_json()
    if args.format == 'json':
        print(json.dumps(doc, indent=1))
        return
    rows = doc['forecast']
    if args.format == 'csv':
        write_columns({k: [r[k] for r in rows] for k in rows[0]}, 'csv')
        return
    n = doc['nees']
    meta = dict(doc['meta'])
    if n:
        meta['nees (C, at end of run)'] = (f"mean {n['mean']:.3f}, 95% bounds [{n['lower']:.3f}, "
                                           f"{n['upper']:.3f}] for {n['runs']} runs x {n['dof']} states")
    est = doc['estimation']
    write_columns({'model': [e['model'] for e in est], 'omega_rad_per_s': [e['omega_rad_per_s'] for e in est],
                   'roll_rms_rad': [e['roll_rms_rad'] for e in est], 'yaw_rms_rad': [e['yaw_rms_rad'] for e in est],
                   'nees_mean': [e['nees_mean'] for e in est], 'accepted': [e['accepted'] for e in est],
                   'rejected': [e['rejected'] for e in est], 'terms': [e['group_terms'] for e in est]},
                  'table', meta=meta)
    print()
    print('# forecast RMS error against horizon, rad')
    models = list(dict.fromkeys(r['model'] for r in rows))
    keys = list(dict.fromkeys((r['omega_rad_per_s'], r['horizon_s']) for r in rows))
    table = {(r['omega_rad_per_s'], r['horizon_s'], r['model']): r for r in rows}
    cols = {'omega_rad_per_s': [k[0] for k in keys], 'horizon_s': [k[1] for k in keys]}
    for q in ('roll', 'yaw'):
        for m in models:
            cols[f'{q}_{m}'] = [table[(k[0], k[1], m)][f'{q}_rms_rad'] for k in keys]
    write_columns(cols, 'table')


def cmd_plot_kf_eval(args: argparse.Namespace) -> None:
    """``rollyaw plot kf-eval``: forecast RMS error of roll and yaw against horizon for each model.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw plot kf-eval`` (see its ``--help``, units there).

    Raises
    ------
    CliError
        On a bad argument or input (printed as one line, exit status 2).
    """
    from ..analysis.plots import plot_kf_eval
    if args.ships:
        raise CliError('plot kf-eval has no --ships figure (rollyaw kf-eval --ships prints its table)')
    if args.input:
        doc = read_kfeval_json(args.input)
    elif args.scenarios:
        from ..analysis.plots import plot_scenarios
        _refuse_unused(args, _PARSERS['plot kf-eval'])
        doc = _scenario_doc(args)
        print(f'wrote {plot_scenarios(doc, args.out)}')
        return
    else:
        _refuse_unused(args, _PARSERS['plot kf-eval'])
        if len(args.omega) > MAX_FREQUENCIES:
            raise CliError(f'--omega: {len(args.omega)} wave frequencies, a figure takes at most {MAX_FREQUENCIES}')
        doc = _evaluate(args).to_json()
    if 'scenarios' in doc:
        from ..analysis.plots import plot_scenarios
        print(f'wrote {plot_scenarios(doc, args.out)}')
        return
    path = plot_kf_eval(doc, args.out, title=doc.get('meta', {}).get('vessel', ''))
    print(f'wrote {path}')
