"""``rollyaw groups``, ``rollyaw simulate`` and ``rollyaw plot simulate`` (SPEC sections 6, 7)."""
from __future__ import annotations

import argparse
import math

import numpy as np

from ..core.closedform import family, solve_closed
from ..core.errors import excerpt
from ..core.groups import classify, normalize, reduced_model, threshold_of
from ..core.timedomain import initial_state, make_forcing, simulate, time_grid
from . import budget
from .common import (
    CliError,
    add_format_option,
    add_plot_output,
    add_vessel_options,
    finite_float,
    nonnegative_float,
    number,
    omega_from_args,
    parse_omega,
    positive_float,
    vessel_from_args,
    write_columns,
)

# Table-3 column order, with the unit of each normalized term in its column name.
TABLE_COLUMNS = (('b44', 'b44_per_s'), ('c44', 'c44_per_s2'), ('a46', 'a46'), ('b46', 'b46_per_s'),
                 ('f4', 'f4_rad_per_s2_m'), ('a64', 'a64'), ('b64', 'b64_per_s'), ('b66', 'b66_per_s'),
                 ('f6', 'f6_rad_per_s2_m'))


def _case(text):
    try:
        threshold_of(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'--case {excerpt(text)}: expected A, B, C or full') from None
    return text.strip().upper() if text.strip().lower() != 'full' else 'full'


def _threshold(text):
    try:
        return threshold_of(None, text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'--threshold {excerpt(text)}: expected a finite number >= 0') from None


def _ic(text):
    try:
        initial_state(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'--ic {excerpt(text)}: expected 1, 2 (I.C.1, I.C.2) or four finite '
                                         "numbers p0,p1,q0,q1 (X4 rad, X4' rad/s, X6 rad, X6' rad/s)") from None
    return text


def _add_case_options(parser, required):
    group = parser.add_mutually_exclusive_group(required=required)
    group.add_argument('--case', type=_case, metavar='A|B|C|full',
                       help='the paper\'s Case A (|HC| > 1.0), B (> 0.1), C (> 0.01), or full (keep every term)')
    group.add_argument('--threshold', type=_threshold, metavar='X',
                       help='keep the normalized terms with |value| > X')


def _add_simulation_options(parser, plot):
    add_vessel_options(parser, omega=False)
    if plot:
        parser.add_argument('--omega', type=parse_omega, required=True, metavar='W1,W2,...',
                            help='wave frequencies, rad/s (one curve per frequency and initial condition)')
    else:
        parser.add_argument('--omega', type=positive_float, required=True, metavar='W',
                            help='wave frequency, rad/s (coefficients interpolated in the vessel table)')
    parser.add_argument('--out-of-range', choices=('error', 'clamp'), default='error',
                        help='omega outside the vessel table: error (default) or clamp to the table end')
    _add_case_options(parser, required=False)
    parser.add_argument('--t-end', type=nonnegative_float, default=60.0, metavar='S', help='end time, s (default 60)')
    parser.add_argument('--dt', type=positive_float, default=0.05, metavar='S', help='output step, s (default 0.05)')
    parser.add_argument('--forcing', choices=('constant', 'harmonic', 'none'), default='constant',
                        help='constant D f (the paper\'s Appendix, default), harmonic D Re(f e^{i(wt+eps)}), '
                             'or none (free response)')
    parser.add_argument('--method', choices=('numeric', 'closed'), default='numeric',
                        help='numeric: exact matrix-exponential solver (any group, default); closed: the '
                             'Appendix closed form (A.2)-(A.8), constant forcing, groups that have one')
    parser.add_argument('--wave-amplitude', type=number(0.0, 100.0), default=1.0, metavar='M',
                        help='wave amplitude D, m, in [0, 100] (default 1.0: responses per metre of wave amplitude)')
    parser.add_argument('--phase-deg', type=finite_float, default=0.0, metavar='DEG',
                        help='phase eps of the harmonic forcing, degrees (default 0; the paper\'s '
                             'sin(wt + eps_p) form is eps = eps_p - 90)')


def register(commands: argparse._SubParsersAction, plots: argparse._SubParsersAction) -> None:
    """Add this module's sub-commands to ``commands`` and its figures to ``plots``.

    Parameters
    ----------
    commands : argparse._SubParsersAction
        The top-level sub-parser set.
    plots : argparse._SubParsersAction
        The sub-parser set under ``rollyaw plot``.
    """
    p = commands.add_parser('groups', help="normalized coefficients (Eq. 35), present/absent per case and the "
                            'derived frequency groups (a Table-3-like table)')
    add_vessel_options(p)
    _add_case_options(p, required=True)
    add_format_option(p)
    p.set_defaults(func=cmd_groups)

    p = commands.add_parser('simulate', help='time-domain solution of the group model at one wave frequency '
                            '(CSV: t_s, X4_rad, X4dot_rad_per_s, X6_rad, X6dot_rad_per_s)')
    _add_simulation_options(p, plot=False)
    p.add_argument('--ic', type=_ic, default='1', metavar='1|2|p0,p1,q0,q1',
                   help='initial condition: I.C.1, I.C.2 of Eq. (44), or X4 rad, X4\' rad/s, X6 rad, X6\' rad/s')
    add_format_option(p)
    p.set_defaults(func=cmd_simulate, format='csv')

    p = plots.add_parser('simulate', help="roll and yaw time histories, both initial conditions on one plot "
                         "(the paper's Figs. 5-7)")
    _add_simulation_options(p, plot=True)
    p.add_argument('--ic', type=_ic, action='append', metavar='1|2|p0,p1,q0,q1',
                   help='initial condition to draw (repeatable; default: I.C.1 and I.C.2)')
    add_plot_output(p)
    p.set_defaults(func=cmd_plot_simulate)


def _threshold_of_args(args, default='full'):
    if args.threshold is not None:
        return args.threshold, f'threshold {args.threshold:g}'
    case = args.case or default
    return threshold_of(case), (f'Case {case}' if case != 'full' else 'full model')


# ------------------------------------------------------------------------------------------------ groups

def cmd_groups(args: argparse.Namespace) -> None:
    """Run ``rollyaw groups``.

    Normalized coefficients (Eq. 35), present/absent per case and the derived frequency groups (a Table-3-like
    table).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw groups`` (see its ``--help``, units there).
    """
    vessel = vessel_from_args(args)
    omega = omega_from_args(args, vessel)
    budget.check_rows('groups', omega.size)
    coef = vessel.coefficients(omega, out_of_range=args.out_of_range)
    norm = normalize(coef)
    thr, label = _threshold_of_args(args)
    labels, groups = classify(norm, thr)
    models = [reduced_model(norm, i, thr) for i in range(omega.size)]
    columns = {'omega_rad_per_s': norm.omega}
    for term, name in TABLE_COLUMNS:
        values = getattr(norm, term)
        if term in ('f4', 'f6'):
            columns[name] = np.abs(values)
            if np.any(np.abs(np.angle(values)) > 1e-12):
                columns[f'{term}_arg_deg'] = np.degrees(np.angle(values))
        else:
            columns[name] = [float(values[i]) if term in models[i].terms else None for i in range(omega.size)]
    columns['group'] = labels
    columns['closed_form'] = [family(m.terms) or '' for m in models]
    columns['stability'] = [m.stability for m in models]
    columns['growth_rate_per_s'] = [m.growth_rate for m in models]
    if np.any(coef.clamped):
        columns['clamped'] = coef.clamped
    summary = []
    for g in groups:
        first = models[labels.index(g.label)]
        roll, yaw = first.equations()
        drift = first.drift_orders()
        summary.append({'group': g.label, 'omega_rad_per_s': [float(w) for w in g.omega], 'terms': list(g.terms),
                        'roll_equation': roll, 'yaw_equation': yaw, 'closed_form': family(g.terms),
                        'drift_order_constant_forcing': drift,
                        'stability': sorted({m.stability for m, lab in zip(models, labels) if lab == g.label})})
    meta = {'vessel': vessel.name, 'vessel_file': vessel.source, 'classification': label, 'threshold': thr,
            'units': 'b 1/s, c44 1/s^2, a dimensionless, f rad/s^2 per m of wave amplitude; empty = Absent'}
    if args.format == 'json':
        meta['groups'] = summary
    elif args.format == 'table':
        for s in summary:
            ws = ', '.join(f'{w:g}' for w in s['omega_rad_per_s'])
            meta[f"group {s['group']}"] = (f"omega {ws} rad/s | {s['roll_equation']} | {s['yaw_equation']} | "
                                           f"closed form {s['closed_form'] or 'none (numeric)'} | under constant "
                                           f"forcing X4 ~ t^{s['drift_order_constant_forcing']['X4']}, X6 ~ "
                                           f"t^{s['drift_order_constant_forcing']['X6']} | "
                                           f"{'/'.join(s['stability'])}")
    write_columns(columns, args.format, meta=meta)


# ---------------------------------------------------------------------------------------------- simulate

def _model(vessel, omega, args):
    thr, label = _threshold_of_args(args)
    coef = vessel.coefficients(np.atleast_1d(float(omega)), out_of_range=args.out_of_range)
    model = reduced_model(normalize(coef), 0, thr)
    table_norm = normalize(vessel.table_coefficients())
    labels, groups = classify(table_norm, thr)
    group = next((g.label for g in groups if g.terms == model.terms), 'a term set no table frequency has')
    return model, label, group


def _run(model, args, ic):
    t = time_grid(args.t_end, args.dt)
    forcing = make_forcing(model, args.forcing, args.wave_amplitude, math.radians(args.phase_deg))
    if args.method == 'closed':
        if family(model.terms) is None:
            raise CliError(f'no closed form for the terms {", ".join(model.terms)} at omega {model.omega:g} '
                           'rad/s (yaw coupled back to roll): use --method numeric')
        if args.forcing == 'harmonic':
            raise CliError('the closed forms (A.2)-(A.8) hold D f constant: use --forcing constant or '
                           '--method numeric')
        return solve_closed(model, t, ic, forcing)
    return simulate(model, t, ic, forcing)


def _check_samples(command, args, curves=1):
    samples = budget.simulation_samples(args.t_end, args.dt)
    unit = 'samples' if curves == 1 else f'samples ({curves} curves of {budget.count_text(samples)})'
    budget.check_rows(command, curves * samples, unit=unit, hint='raise --dt or lower --t-end')


def cmd_simulate(args: argparse.Namespace) -> None:
    """Run ``rollyaw simulate``.

    Time-domain solution of the group model at one wave frequency (CSV: t_s, X4_rad, X4dot_rad_per_s, X6_rad,
    X6dot_rad_per_s).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw simulate`` (see its ``--help``, units there).
    """
    _check_samples('simulate', args)
    vessel = vessel_from_args(args)
    model, label, group = _model(vessel, args.omega, args)
    traj = _run(model, args, args.ic)
    roll, yaw = model.equations()
    meta = {'vessel': vessel.name, 'omega_rad_per_s': model.omega, 'classification': label, 'group': group,
            'terms': ' '.join(model.terms), 'roll_equation': roll, 'yaw_equation': yaw,
            'stability': model.stability, 'forcing': args.forcing, 'wave_amplitude_m': args.wave_amplitude,
            'method': traj.method, 'initial_state': [float(v) for v in initial_state(args.ic)]}
    write_columns(traj.columns(), args.format, meta=meta)


def cmd_plot_simulate(args: argparse.Namespace) -> None:
    """Run ``rollyaw plot simulate``.

    Roll and yaw time histories, both initial conditions on one plot (the paper's Figs. 5-7).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw plot simulate`` (see its ``--help``, units there).
    """
    from ..analysis.plots import plot_simulation
    vessel = vessel_from_args(args)
    omegas = [float(w) for w in args.omega]
    ics = args.ic or ['1', '2']
    _check_samples('plot simulate', args, curves=len(omegas) * len(ics))
    runs = []
    for w in omegas:
        model, label, group = _model(vessel, w, args)
        for ic in ics:
            name = {'1': 'I.C.1', '2': 'I.C.2'}.get(ic.strip(), f'x0=({ic})')
            runs.append((f'w={w:g} rad/s, {name}' if len(omegas) > 1 else name, _run(model, args, ic)))
    if len(omegas) == 1:
        title = f'{label}, group {group}, omega = {omegas[0]:g} rad/s, {args.forcing} forcing'
    else:
        title = f'{label}, {args.forcing} forcing'
    path = plot_simulation(runs, args.out, title=f'{vessel.name}\n{title}')
    print(f'wrote {path}')
