"""``rollyaw vessel``: a complete vessel file from the main particulars (issue 23, item 3;
docs/vessel_from_particulars.md). A hull of that form (:mod:`rollyaw_ros.strip.hullform`), its mass properties,
the strip theory of ``rollyaw strip`` (or with ``--bem`` the panel method of ``rollyaw bem``), Ikeda's roll
damping with bilge keels, the vessel file, a summary and optionally the hull file and a figure.
"""
from __future__ import annotations

import argparse
import math
import sys

import numpy as np

from ..core.errors import excerpt
from ..io.files import MAX_G_M_PER_S2, MAX_LENGTH_M, MAX_RHO_KG_PER_M3
from ..io.hull_file import MAX_I46_KG_M2
from . import budget
from .common import CliError, json_value, number, parse_grid, parse_omega, roll_amplitudes, write_columns
from .strip_cmd import panels_option

LENGTH = number(0.0, MAX_LENGTH_M, low_open=True)


def _bilge_keel(text):
    parts = text.split(',')
    if len(parts) != 2:
        raise argparse.ArgumentTypeError(f'--bilge-keel {excerpt(text)}: expected LENGTH,HEIGHT in m (e.g. 40,0.45)')
    try:
        length, height = (float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f'--bilge-keel {excerpt(text)}: LENGTH and HEIGHT must be numbers (m)') \
            from None
    if not all(math.isfinite(v) and 0 < v <= MAX_LENGTH_M for v in (length, height)):
        raise argparse.ArgumentTypeError(f'--bilge-keel {excerpt(text)}: LENGTH and HEIGHT must be finite and in '
                                         f'(0, {MAX_LENGTH_M:g}] m')
    return length, height


def _degrees_pair(text):
    values = parse_grid(text, '--fit-range', 'deg', max_count=3)
    if len(values) != 2 or not 0 < values[0] < values[1] <= 60:
        raise argparse.ArgumentTypeError(f'--fit-range {excerpt(text)}: expected LOW,HIGH in deg, 0 < LOW < HIGH <= 60')
    return float(values[0]), float(values[1])


def _name(text):
    if len(text) > 200 or not text.isprintable():
        raise argparse.ArgumentTypeError('--name must be printable text of at most 200 characters')
    return text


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
        'vessel', help='a vessel file from the main particulars: a hull of that form, strip theory (or the panel '
        'method) and Ikeda roll damping with bilge keels')
    g = p.add_argument_group('form (m)')
    g.add_argument('--length', type=LENGTH, required=True, metavar='M', help='length between perpendiculars, m')
    g.add_argument('--beam', type=LENGTH, required=True, metavar='M', help='moulded beam, m')
    g.add_argument('--draught', type=LENGTH, required=True, metavar='M', help='draught (level keel), m')
    g.add_argument('--block-coefficient', type=number(0.3, 1.0), required=True, metavar='CB',
                   help='block coefficient V / (L B T), in [0.3, 1] (1 with --midship-coefficient 1: a box)')
    cm = g.add_mutually_exclusive_group()
    cm.add_argument('--midship-coefficient', type=number(0.5, 1.0), metavar='CM',
                    help='midship section coefficient (default: HSVA, C_M = 1 / (1 + (1 - C_B)^3.5))')
    cm.add_argument('--prismatic-coefficient', type=number(0.3, 1.0), metavar='CP',
                    help='prismatic coefficient instead of C_M (C_M = C_B / C_P)')
    g.add_argument('--waterplane-coefficient', type=number(0.3, 1.0), metavar='CWP',
                   help='waterplane coefficient (default: Schneekluth, C_WP = (1 + 2 C_B) / 3)')
    g.add_argument('--lcb', type=number(-MAX_LENGTH_M, MAX_LENGTH_M), default=0.0, metavar='M',
                   help='longitudinal centre of buoyancy, m forward of the mid-length (default 0: fore-aft '
                   'symmetric; within 10 %% of L)')
    g.add_argument('--stations', type=number(5, 401, integer=True), default=21, metavar='N',
                   help='stations, odd (one amidships; default 21)')
    m = p.add_argument_group('mass properties')
    gk = m.add_mutually_exclusive_group(required=True)
    gk.add_argument('--gm', type=number(0.0, MAX_LENGTH_M, low_open=True), metavar='M',
                    help='transverse metacentric height GM, m')
    gk.add_argument('--kg', type=number(0.0, MAX_LENGTH_M, low_open=True), metavar='M',
                    help='centre of gravity above the keel, m (GM = KB + BM - KG of the generated hull)')
    m.add_argument('--roll-radius', type=LENGTH, metavar='M',
                   help='roll radius of gyration, m (default 0.35 B; used as I44 = m r44^2 about the model\'s roll '
                   'axis, as rollyaw strip --r44)')
    m.add_argument('--yaw-radius', type=LENGTH, metavar='M', help='yaw radius of gyration about the LCB, m '
                   '(default 0.25 L)')
    m.add_argument('--i46', type=number(-MAX_I46_KG_M2, MAX_I46_KG_M2), default=0.0, metavar='KG_M2',
                   help='roll-yaw product of inertia, kg m^2 (enters M as -I46, Eq. 7; default 0)')
    h = p.add_argument_group('hydrodynamics')
    h.add_argument('--omega', type=parse_omega, metavar='START:STOP:STEP|W1,W2,...',
                   help='table frequencies, rad/s (default: --points from min(0.35 w0, sqrt(g/L)) to max(2 w0, '
                   '5 sqrt(g/L)), w0 = sqrt(g GM)/r44)')
    h.add_argument('--points', type=number(2, 400, integer=True), default=30, metavar='N',
                   help='frequencies of the default table (default 30)')
    h.add_argument('--method', choices=('frank', 'lewis'), default='frank',
                   help='strip theory 2-D sections: frank (close-fit panels, default) or lewis (multipoles)')
    h.add_argument('--panels', type=panels_option, default='auto', metavar='N|auto',
                   help='Frank panels per half section, or auto (default; as rollyaw strip)')
    h.add_argument('--bem', action='store_true', help='coefficients by the 3-D panel method (Capytaine) instead of '
                   'strip theory: minutes, not seconds (docs/bem.md)')
    h.add_argument('--panel-size', type=LENGTH, metavar='M', help='--bem panel size, m (default as rollyaw bem)')
    h.add_argument('--rho', type=number(0.0, MAX_RHO_KG_PER_M3, low_open=True), default=1025.0, metavar='KG_M3',
                   help='water density, kg/m^3 (default 1025)')
    h.add_argument('--g', type=number(0.0, MAX_G_M_PER_S2, low_open=True), default=9.81, metavar='M_S2',
                   help='gravity, m/s^2 (default 9.81)')
    d = p.add_argument_group('roll damping')
    d.add_argument('--viscous', choices=('ikeda', 'none'), default='ikeda',
                   help="viscous roll damping: Ikeda's components at zero speed (default) or none")
    d.add_argument('--bilge-keel', type=_bilge_keel, metavar='LENGTH,HEIGHT',
                   help='a pair of bilge keels at the bilge, each LENGTH long and HEIGHT high, m')
    d.add_argument('--fit-range', type=_degrees_pair, default=(5.0, 15.0), metavar='LOW,HIGH',
                   help="roll amplitudes over which the bilge keels' damping is fitted by the vessel file's linear "
                   'plus quadratic terms, deg (default 5,15)')
    d.add_argument('--amplitudes', type=roll_amplitudes, default=np.array([5.0, 10.0, 15.0]), metavar='DEG,...',
                   help='roll amplitudes of the damping table, deg (default 5,10,15)')
    d.add_argument('--wave-amplitude', type=number(0.0, 30.0, low_open=True), default=1.0, metavar='M',
                   help='wave amplitude of the summary\'s RAO peak with the quadratic damping linearized, m '
                   '(default 1)')
    o = p.add_argument_group('output')
    o.add_argument('--out', required=True, metavar='VESSEL.yaml', help='vessel file to write (SI, rollyaw_vessel/1)')
    o.add_argument('--hull-out', metavar='HULL.yaml', help='also write the generated hull (rollyaw_hull/1, with its '
                   'mass properties) for rollyaw strip or rollyaw bem')
    o.add_argument('--plot', metavar='FILE.png', help='figure: body plan, area curve and waterline, roll RAO')
    o.add_argument('--name', type=_name, metavar='TEXT', help='name of the vessel')
    o.add_argument('--format', choices=('table', 'csv', 'json'), default='table',
                   help='output format of the summary and the damping table (default: table)')
    o.add_argument('--no-progress', action='store_true', help='no progress display on stderr')
    p.set_defaults(func=cmd_vessel)


class _Progress:
    """A rich spinner with the stage on stderr (nothing with --no-progress); paused while the panel method
    draws its own bar.
    """

    def __init__(self, enabled):
        self.bar = None
        if enabled:
            from rich.console import Console
            from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn
            self.bar = Progress(SpinnerColumn(), TextColumn('rollyaw vessel: {task.description}'),
                                TimeElapsedColumn(), console=Console(file=sys.stderr), transient=True)
            self.bar.start()
            self.task = self.bar.add_task('hull form', total=None)

    def __call__(self, stage):
        if self.bar is not None:
            self.bar.update(self.task, description=stage)

    def pause(self):
        if self.bar is not None:
            self.bar.stop()

    def resume(self):
        if self.bar is not None:
            self.bar.start()

    def stop(self):
        if self.bar is not None:
            self.bar.stop()
            self.bar = None


def _sig(value, digits=6):
    return float(f'{value:.{digits}g}') if isinstance(value, float) and math.isfinite(value) else value


def cmd_vessel(args: argparse.Namespace) -> None:
    """Run ``rollyaw vessel``.

    A vessel file from the main particulars: a hull of that form, strip theory (or the panel method) and Ikeda
    roll damping with bilge keels.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of ``rollyaw vessel`` (see its ``--help``, units there).

    Raises
    ------
    CliError
        On a bad argument or input (printed as one line, exit status 2).
    """
    from ..bem.solve import default_panel_size
    from ..design.particulars import distinct_sections, summarize, vessel_from_particulars
    from ..io.vessel_file import load_vessel, write_vessel
    from ..strip.bilge_keel import BilgeKeels
    from ..strip.hullform import MainParticulars, generate_hull
    if args.plot and not str(args.plot).lower().endswith(('.png', '.pdf', '.svg')):
        raise CliError(f'--plot {excerpt(str(args.plot))}: the figure file must end in .png, .pdf or .svg')
    if args.stations % 2 == 0:
        raise CliError(f'--stations {args.stations}: must be odd (one station amidships)')
    if args.omega is not None and (len(args.omega) < 2 or np.any(np.diff(args.omega) <= 0)):
        raise CliError('--omega needs at least 2 strictly increasing frequencies (the table is interpolated)')
    if args.panel_size is not None and not args.bem:
        raise CliError('--panel-size is for --bem')
    if args.bem and args.method != 'frank':
        raise CliError('--method is the strip theory\'s; --bem solves the 3-D panel method')
    if args.bem and args.panels != 'auto':
        raise CliError('--panels is the strip theory\'s (panels per section); with --bem give --panel-size')
    if args.bilge_keel is not None and args.viscous == 'none':
        raise CliError('--bilge-keel adds Ikeda damping: it needs --viscous ikeda')
    if args.bilge_keel is not None and args.bilge_keel[0] > args.length:
        raise CliError(f'--bilge-keel length {args.bilge_keel[0]:g} m is longer than the ship ({args.length:g} m)')
    cm = args.midship_coefficient
    if args.prismatic_coefficient is not None:
        cm = args.block_coefficient / args.prismatic_coefficient
        if not 0.5 <= cm <= 1.0:
            raise CliError(f'--prismatic-coefficient {args.prismatic_coefficient:g} with --block-coefficient '
                           f'{args.block_coefficient:g} gives C_M = C_B / C_P = {cm:.4g}, outside [0.5, 1]')
    particulars = MainParticulars(length=args.length, beam=args.beam, draught=args.draught,
                                  cb=args.block_coefficient, cm=cm,
                                  cwp=args.waterplane_coefficient, lcb=args.lcb, stations=int(args.stations),
                                  name=args.name or '')
    keels = BilgeKeels(*args.bilge_keel) if args.bilge_keel else None
    n_omega = len(args.omega) if args.omega is not None else int(args.points)
    if not args.bem:         # before the hull: at most one distinct section per station (half that if symmetric)
        bound = int(args.stations) // 2 + 1 if args.lcb == 0 else int(args.stations)
        budget.check('vessel', budget.vessel(bound, n_omega, args.method, args.panels))
    progress = _Progress(not args.no_progress)
    try:
        progress('hull form')
        form = generate_hull(particulars)
        if args.bem:
            hs = form.hull.hydrostatics()
            top = float(args.omega[-1]) if args.omega is not None else 5.0 * math.sqrt(args.g / args.length)
            size = args.panel_size or default_panel_size(form.hull, top, args.g)
            estimate = budget.vessel(0, n_omega, 'frank', 'auto',
                                     bem_panels=budget.bem_panels(hs.wetted_surface, hs.waterplane_area, size, True))
        else:
            estimate = budget.vessel(distinct_sections(form.hull), n_omega, args.method, args.panels)
        budget.check('vessel', estimate)
        run = vessel_from_particulars(
            particulars, gm=args.gm, kg=args.kg, roll_radius=args.roll_radius, yaw_radius=args.yaw_radius,
            i46=args.i46, bilge_keels=keels, omega=args.omega, points=int(args.points), rho=args.rho, g=args.g,
            method=args.method, panels=args.panels, viscous=args.viscous == 'ikeda', bem=args.bem,
            panel_size=args.panel_size, fit_amplitudes_deg=args.fit_range, progress=progress, form=form,
            source=str(args.out), bem_progress=not args.no_progress)
        progress('summary')
        summ = summarize(run, args.amplitudes, args.wave_amplitude)
        write_vessel(run.vessel, args.out, header='written by rollyaw vessel from main particulars')
        check = load_vessel(args.out)           # the core must read back what was written
        if args.hull_out:
            from ..io.hull_writer import write_hull
            write_hull(form, args.hull_out, header='written by rollyaw vessel (the hull of ' + str(args.out) + ')',
                       rho=args.rho, g=args.g, mass_properties={'kg': run.kg, 'r44': run.r44, 'r66': run.r66,
                                                                'i46': run.i46})
        if args.plot:
            progress('plot')
            from ..analysis.particulars_plots import plot_particulars
            plot_particulars(run, summ, args.plot)
    finally:
        progress.stop()
    meta = _meta(args, run, summ)
    write_columns(summ.damping_rows, args.format, meta=meta if args.format != 'csv' else None)
    for w in (*run.warnings, *check.warnings):
        print(f'rollyaw vessel: warning: {w}', file=sys.stderr)
    for path in filter(None, (args.hull_out, args.plot)):
        print(f'rollyaw vessel: wrote {path}', file=sys.stderr)


def _meta(args, run, summ):
    form, hs, v = run.form, run.hydrostatics, run.vessel
    a = form.achieved()
    two_pi = 2.0 * math.pi
    meta = {'vessel_file': str(args.out), 'name': v.name, 'coefficients': run.method,
            'length_m': a['length_m'], 'beam_m': a['beam_m'], 'draught_m': a['draught_m'],
            'block_coefficient': a['cb'], 'midship_coefficient': a['cm'], 'prismatic_coefficient': a['cp'],
            'waterplane_coefficient': a['cwp'], 'lcb_m': a['lcb_m'], 'volume_m3': a['volume_m3'], 'mass_kg': v.mass,
            'bilge_radius_m': form.bilge_radius, 'parallel_middle_body_m': form.notes['parallel_middle_body_m'],
            'stations': len(form.stations), 'KB_m': hs.kb, 'BM_m': hs.bm, 'KG_m': run.kg, 'GM_m': run.gm,
            'r44_m': run.r44, 'r66_m': run.r66, 'I44_kg_m2': v.I44, 'I66_kg_m2': v.I66, 'I46_kg_m2': v.I46,
            'C44_N_m_per_rad': v.C44, 'omega_min_rad_per_s': float(v.omega[0]), 'omega_max_rad_per_s':
            float(v.omega[-1]), 'frequencies': len(v.omega),
            'roll_natural_omega_rad_per_s': summ.omega_n, 'roll_natural_period_s': two_pi / summ.omega_n,
            'roll_natural_omega_uncoupled_rad_per_s': summ.omega_n4, 'roll_period_imo_s': summ.period_imo,
            'roll_period_vs_imo': two_pi / summ.omega_n / summ.period_imo - 1.0,
            'rao_peak_omega_rad_per_s': summ.peak_omega, 'rao_peak_Z4c_abs_rad_per_m': summ.peak_z4c,
            'rao_peak_potential_omega_rad_per_s': summ.peak_omega_potential,
            'rao_peak_potential_Z4c_abs_rad_per_m': summ.peak_z4c_potential}
    if v.viscous is not None:
        meta.update({'B44q_N_m_s2': v.viscous.B44q, 'rao_peak_viscous_wave_amplitude_m': summ.wave_amplitude,
                     'rao_peak_viscous_omega_rad_per_s': summ.peak_omega_viscous,
                     'rao_peak_viscous_Z4c_abs_rad_per_m': summ.peak_z4c_viscous,
                     'roll_amplitude_deg_at_rao_peak_viscous':
                     math.degrees(summ.peak_z4c_viscous * summ.wave_amplitude)})
        if run.damping.keels is not None:
            meta['bilge_keel_fit_error'] = run.damping.keel_fit_error
    if run.bem:
        meta.update({'bem_panels': run.bem['panels'], 'bem_lid_panels': run.bem['lid_panels'],
                     'bem_panel_size_m': run.bem['panel_size_m'], 'bem_seconds': run.bem['seconds']})
    meta['damping_table'] = f'at the uncoupled roll natural frequency {summ.omega_n4:.5g} rad/s; zeta = B44 / ' \
                            '(2 sqrt(C44 (I44 + A44)))'
    if args.format == 'json':
        return {k: json_value(val) for k, val in meta.items()}
    return {k: _sig(val) for k, val in meta.items()}
