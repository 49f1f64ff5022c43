"""A complete vessel from the main particulars (issue 23, item 3; ``rollyaw vessel``,
docs/vessel_from_particulars.md): the hull of :mod:`~rollyaw_ros.strip.hullform`, its mass properties, the
coefficient table by strip theory (the code of ``rollyaw strip``) or the panel method (the code of ``rollyaw bem``),
Ikeda's roll damping (:mod:`~rollyaw_ros.strip.roll_damping`) as the vessel file's viscous block, and the facts a
summary reports.

Mass properties: mass = rho V of the generated hull; GM given, or KG given and GM = KB + BM - KG from the
hull's own hydrostatics; the roll radius of gyration ``roll_radius`` (m) default ``DEFAULT_ROLL_RADIUS`` x B,
the yaw radius default ``DEFAULT_YAW_RADIUS`` x L, I46 = 0 unless given. The model (SPEC section 2) rolls about
the x axis in the waterplane and has no sway: the radius is used as I44 = m r44^2 (``rollyaw strip --r44``'s
meaning), i.e. the radius about G is taken for the model's roll axis, as the paper's 2-DOF model does.
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..core.damping import HARMONIC_FACTOR, quadratic_coefficient, roll_natural_frequency, solve_fixed_points
from ..core.errors import InputError
from ..core.hull import Hull, Hydrostatics
from ..core.natfreq import peak_response_frequency, resonance_frequency
from ..core.response_spectra import RollYawResponse
from ..core.vessel import Vessel
from ..strip.bilge_keel import BilgeKeels, KeelSection
from ..strip.hullform import HullForm, MainParticulars, generate_hull
from ..strip.integrate import StripResult, build_vessel, integrate, panel_summary
from ..strip.roll_damping import FIT_AMPLITUDES_DEG, RollDamping, roll_damping

DEFAULT_ROLL_RADIUS = 0.35      # x B: a conventional dry roll radius of gyration (usual range 0.30-0.40 B)
DEFAULT_YAW_RADIUS = 0.25       # x L: the conventional yaw (and pitch) radius of gyration
DEFAULT_POINTS = 30
DEFAULT_RHO, DEFAULT_G = 1025.0, 9.81


class ParticularsError(InputError):
    """Particulars that give no vessel (an unstable KG, a roll resonance outside the table, ...)."""


def imo_roll_period(length: float, beam: float, draught: float, gm: float) -> float:
    """The IMO 2008 IS Code (MSC.267(85), Part A 2.3.4) roll period T = 2 C B / sqrt(GM).

    C = 0.373 + 0.023 B/d - 0.043 L_WL/100 (L_WL taken as L).

    Parameters
    ----------
    length, beam, draught : float
        L, B and d, m.
    gm : float
        Metacentric height, m.

    Returns
    -------
    float
        Roll period, s.
    """
    c = 0.373 + 0.023 * beam / draught - 0.043 * length / 100.0
    return 2.0 * c * beam / math.sqrt(gm)


def default_frequencies(length: float, gm: float, roll_radius: float, g: float = DEFAULT_G,
                        points: int = DEFAULT_POINTS) -> np.ndarray:
    """A uniform frequency table that holds the roll resonance and the waves that matter for the hull.

    [min(0.35 w0, sqrt(g/L)), max(2 w0, 5 sqrt(g/L))] with w0 = sqrt(g GM) / r44 the natural frequency without
    added inertia (the resonance is below it: A44 > 0); sqrt(g/L) to 5 sqrt(g/L) are waves of 2 pi L to L/4.

    Parameters
    ----------
    length : float
        Ship length L, m.
    gm : float
        Metacentric height, m.
    roll_radius : float
        Roll radius of gyration r44, m.
    g : float
        Gravity, m/s^2.
    points : int
        Number of frequencies.

    Returns
    -------
    numpy.ndarray
        The frequencies, rad/s, ascending.
    """
    w0 = math.sqrt(g * gm) / roll_radius
    wl = math.sqrt(g / length)
    lo, hi = min(0.35 * w0, wl), max(2.0 * w0, 5.0 * wl)
    return np.round(np.linspace(lo, hi, int(points)), 12)


@dataclass(frozen=True)
class ParticularsRun:
    """Everything ``rollyaw vessel`` computed (SI).

    Attributes
    ----------
    form : HullForm
        The generated hull form.
    hydrostatics : Hydrostatics
        Its hydrostatics.
    rho, g : float
        Water density (kg/m^3) and gravity (m/s^2).
    kg, gm, r44, r66 : float
        KG, GM and the radii of gyration, m.
    i46 : float
        Roll-yaw product of inertia, kg m^2.
    omega : numpy.ndarray
        Table frequencies, rad/s.
    vessel : Vessel
        The vessel written: coefficients + the viscous block (if any).
    potential : Vessel
        The same without viscous damping.
    damping : RollDamping or None
        Ikeda's component damping.
    method : str
        What computed the coefficients, for the provenance.
    strip : StripResult or None
        The strip-theory result, or None with the panel method.
    bem : dict or None
        {'panels', 'lid_panels', 'panel_size_m', 'seconds'} with the panel method.
    warnings : tuple of str
        What the hull form and the solvers warned about.
    """

    form: HullForm
    hydrostatics: Hydrostatics
    rho: float
    g: float
    kg: float
    gm: float
    r44: float
    r66: float
    i46: float
    omega: np.ndarray
    vessel: Vessel              # the vessel written: coefficients + the viscous block (if any)
    potential: Vessel           # the same without viscous damping
    damping: RollDamping | None
    method: str                 # what computed the coefficients, for the provenance
    strip: StripResult | None = None
    bem: dict | None = None     # {'panels', 'lid_panels', 'panel_size_m', 'seconds'} with the panel method
    warnings: tuple[str, ...] = ()


def mass_properties(form: HullForm, hs: Hydrostatics, gm: float | None = None, kg: float | None = None,
                    roll_radius: float | None = None, yaw_radius: float | None = None
                    ) -> tuple[float, float, float, float]:
    """(KG, GM, r44, r66) from GM or KG and the radii (defaults when None).

    Parameters
    ----------
    form : HullForm
        The generated hull form.
    hs : Hydrostatics
        Its hydrostatics.
    gm, kg : float or None
        Exactly one of the metacentric height and the height of G above the keel, m.
    roll_radius, yaw_radius : float or None
        Radii of gyration, m (None: 0.35 B and 0.25 L).

    Returns
    -------
    tuple of float
        KG, GM, r44, r66, m.

    Raises
    ------
    ParticularsError
        When both or neither of GM and KG are given, or GM is not > 0 (an unstable hull).
    """
    if (gm is None) == (kg is None):
        raise ParticularsError('give exactly one of GM and KG (m)')
    if gm is not None:
        kg = hs.km - gm
    gm = hs.gm(kg)
    if not gm > 0:
        raise ParticularsError(f'GM = KB + BM - KG = {hs.kb:.4g} + {hs.bm:.4g} - {kg:.4g} = {gm:.4g} m is not > 0: '
                               'the hull is unstable at this KG')
    p = form.particulars
    r44 = DEFAULT_ROLL_RADIUS * p.beam if roll_radius is None else float(roll_radius)
    r66 = DEFAULT_YAW_RADIUS * p.length if yaw_radius is None else float(yaw_radius)
    return float(kg), float(gm), r44, r66


def keel_section(form: HullForm, zg: float) -> KeelSection:
    """The :class:`~rollyaw_ros.strip.bilge_keel.KeelSection` of the midship section, roll axis at G.

    Parameters
    ----------
    form : HullForm
        The generated hull form.
    zg : float
        z of G (the roll axis), m, waterline 0, up positive.

    Returns
    -------
    KeelSection
        The midship section for the bilge-keel damping.
    """
    p = form.particulars
    return KeelSection(half_breadth=0.5 * p.beam, draught=p.draught, radius=form.bilge_radius, sigma=form.cm,
                       og=-zg)


def distinct_sections(hull: Hull) -> int:
    """How many stations strip theory solves (identical sections, a parallel middle body, are solved once).

    Parameters
    ----------
    hull : Hull
        The hull.

    Returns
    -------
    int
        The number of distinct non-empty sections.
    """
    return len({(s.y.tobytes(), s.z.tobytes(), s.lewis, s.thin) for s in hull.sections if not s.empty})


def vessel_from_particulars(particulars: MainParticulars, *, gm: float | None = None, kg: float | None = None,
                            roll_radius: float | None = None, yaw_radius: float | None = None, i46: float = 0.0,
                            bilge_keels: BilgeKeels | None = None, omega: ArrayLike | None = None,
                            points: int = DEFAULT_POINTS, rho: float = DEFAULT_RHO, g: float = DEFAULT_G,
                            method: str = 'frank', panels: int | str = 'auto', viscous: bool = True,
                            bem: bool = False, panel_size: float | None = None,
                            fit_amplitudes_deg: Sequence[float] = FIT_AMPLITUDES_DEG,
                            progress: Callable[[str], object] | None = None, form: HullForm | None = None,
                            source: str = '', bem_progress: bool = True) -> ParticularsRun:
    """A :class:`ParticularsRun` from :class:`~rollyaw_ros.strip.hullform.MainParticulars` (module docstring).

    Parameters
    ----------
    particulars : MainParticulars
        The main particulars.
    gm, kg : float or None
        Exactly one of GM and KG, m (:func:`mass_properties`).
    roll_radius, yaw_radius : float or None
        Radii of gyration r44, r66, m (None: the defaults).
    i46 : float
        Roll-yaw product of inertia, kg m^2.
    bilge_keels : BilgeKeels or None
        With ``viscous``: the bilge keels of Ikeda's damping.
    omega : array_like or None
        Table frequencies, rad/s (None: :func:`default_frequencies` with ``points``).
    points : int
        Number of default frequencies.
    rho, g : float
        Water density (kg/m^3) and gravity (m/s^2).
    method, panels : str, int or str
        The strip theory's 2-D method and Frank panels (``rollyaw strip``).
    viscous : bool
        Add Ikeda's damping.
    bem : bool
        The panel method instead of strip theory.
    panel_size : float or None
        Its panel size, m (None: the package default).
    fit_amplitudes_deg : sequence of float
        Roll amplitudes of the linear + quadratic damping fit, deg.
    progress : callable or None
        ``progress(stage)`` is told what runs (and, if it has ``pause``/``resume``, paused while the panel method
        draws its own bar).
    form : HullForm or None
        An already generated :class:`~rollyaw_ros.strip.hullform.HullForm` of these particulars.
    source : str
        The vessel's source, for messages.
    bem_progress : bool
        The panel method's progress bar on stderr.

    Returns
    -------
    ParticularsRun
        Everything computed, SI.

    Raises
    ------
    ParticularsError
        On bad mass properties, a frequency table that is not >= 2 increasing values > 0, or a roll natural
        frequency outside the table.
    """
    say = progress or (lambda stage: None)
    say('hull form')
    form = form or generate_hull(particulars)
    hull = form.hull
    hs = hull.hydrostatics()
    kg, gm, r44, r66 = mass_properties(form, hs, gm, kg, roll_radius, yaw_radius)
    p = form.particulars
    omega = default_frequencies(p.length, gm, r44, g, points) if omega is None else np.asarray(omega, float)
    if omega.ndim != 1 or len(omega) < 2 or np.any(np.diff(omega) <= 0) or np.any(omega <= 0):
        raise ParticularsError('the frequencies must be at least 2, > 0 and strictly increasing (rad/s)')
    warnings = list(form.warnings)
    zg = hs.keel_z + kg
    strip = bem_info = None
    if bem:
        vessel0, bem_info, method_text = _bem_vessel(form, hs, omega, rho, g, kg, r44, r66, i46, panel_size, say,
                                                     bem_progress)
    else:
        say(f'strip theory: {distinct_sections(hull)} distinct sections x {len(omega)} frequencies')
        strip = integrate(hull, omega, rho, g, x_ref='lcb', method=method, n_panels=panels)
        warnings += list(strip.warnings)
        panels_text = panel_summary(strip) or str(panels)
        method_text = (f'strip theory (Salvesen, Tuck & Faltinsen 1970), Frank close-fit, {panels_text} panels per '
                       'half section, interior lid' if method == 'frank'
                       else 'strip theory (Salvesen, Tuck & Faltinsen 1970), Lewis forms (Ursell-Tasai multipoles)')
        vessel0 = build_vessel(hull, strip, rho, g, kg, r44, r66, i46, source='', provenance='')
    damping = None
    vessel = vessel0
    if viscous:
        say('Ikeda roll damping')
        keels = bilge_keels
        damping = roll_damping(hull, omega, rho, zg, keels=keels, section=keel_section(form, zg) if keels else None,
                               fit_amplitudes_deg=fit_amplitudes_deg)
        if keels is not None:
            if keels.length > 0.6 * p.length:
                warnings.append(f'bilge keels of {keels.length:g} m are longer than 60 % of the length: Ikeda\'s '
                                'formulas take the midship section along their whole length (an over-estimate)')
            if keels.height > 0.25 * min(p.draught, 0.5 * p.beam):
                warnings.append(f'bilge keels of {keels.height:g} m height are far beyond the usual (a few per cent '
                                'of the beam): Ikeda\'s regressions were fitted to ordinary keels')
        table = dict(vessel0.table)
        table['B44_visc'] = vessel0.table['B44_visc'] + damping.linear
        vessel = dataclasses.replace(vessel0, table=table, viscous=damping.viscous_block())
    provenance = _provenance(form, hs, rho, g, kg, gm, r44, r66, i46, method_text, damping, bilge_keels, warnings)
    name = p.name or hull.name
    vessel = dataclasses.replace(vessel, name=name, provenance=provenance, source=source)
    potential = dataclasses.replace(vessel0, name=name, provenance=provenance, source=source)
    wn = roll_natural_frequency(vessel)
    if not vessel.in_range(wn):
        raise ParticularsError(f'the roll natural frequency {wn:.4g} rad/s is outside the table '
                               f'[{omega[0]:g}, {omega[-1]:g}] rad/s: give --omega covering it')
    return ParticularsRun(form=form, hydrostatics=hs, rho=rho, g=g, kg=kg, gm=gm, r44=r44, r66=r66, i46=float(i46),
                          omega=omega, vessel=vessel, potential=potential, damping=damping, method=method_text,
                          strip=strip, bem=bem_info, warnings=tuple(warnings))


def _bem_vessel(form, hs, omega, rho, g, kg, r44, r66, i46, panel_size, say, bar):
    import time

    from ..bem.assemble import build_vessel as bem_build
    from ..bem.assemble import particulars_from_hull
    from ..bem.convention import from_capytaine
    from ..bem.solve import body_from_hull, default_panel_size, solve
    size = panel_size or default_panel_size(form.hull, float(omega[-1]), g)
    say(f'panel method: meshing at {size:.3g} m')
    t0 = time.perf_counter()
    body, _, symmetry = body_from_hull(form.hull, size, hs.lcb)
    say(f'panel method: {int(body.mesh.nb_faces)} panels x {len(omega)} frequencies')
    getattr(say, 'pause', lambda: None)()
    try:
        ds, _ = solve(body, omega, rho, g, progress=bar)
    finally:
        getattr(say, 'resume', lambda: None)()
    coef = from_capytaine(ds)
    part = particulars_from_hull(form.hull, rho, kg, r44, r66, i46)
    vessel, notes = bem_build(coef, part, name=form.hull.name)
    n_lid = int(body.lid_mesh.nb_faces) if body.lid_mesh is not None else 0
    info = {'panels': int(body.mesh.nb_faces), 'lid_panels': n_lid, 'panel_size_m': size, 'symmetry': symmetry,
            'seconds': time.perf_counter() - t0, 'notes': tuple(notes)}
    text = (f'3-D panel method (Capytaine) of the generated hull: {info["panels"]} hull panels of about {size:.3g} m, '
            f'interior lid of {n_lid} panels, symmetry {symmetry}')
    return vessel, info, text


def _provenance(form, hs, rho, g, kg, gm, r44, r66, i46, method_text, damping, keels, warnings):
    a = form.achieved()
    visc = 'none (potential damping only)'
    if damping is not None:
        visc = (f'Ikeda at zero speed: friction (linear, in B44_visc), eddy making B44q {damping.eddy_q:.5g} N m s^2'
                + (f', bilge keels {keels.length:g} m x {keels.height:g} m (linear part in B44_visc, quadratic '
                   f'{damping.keel_q:.5g} N m s^2)' if keels else ', no bilge keels'))
    text = (f'rollyaw vessel: {form.hull.provenance} Achieved: C_B {a["cb"]:.5f}, C_M {a["cm"]:.5f}, '
            f'C_P {a["cp"]:.5f}, C_WP {a["cwp"]:.5f}, LCB {a["lcb_m"]:.4g} m, V {a["volume_m3"]:.6g} m^3. '
            f'Coefficients: {method_text}; '
            f'beam seas, zero speed, deep water, waves travelling to port; rho {rho:g} kg/m^3, g {g:g} m/s^2; yaw '
            f'axis at the LCB. Hydrostatics: KB {hs.kb:.5g} m, BM {hs.bm:.5g} m, KG {kg:.5g} m, GM {gm:.5g} m. '
            f'Inertia: r44 {r44:.4g} m, r66 {r66:.4g} m, I46 {i46:g} kg m^2. Viscous roll damping: {visc}.')
    if warnings:
        text += ' Warnings: ' + '; '.join(warnings) + '.'
    return text[:19_000]


@dataclass(frozen=True)
class Summary:
    """The facts ``rollyaw vessel`` prints (SI; angles in rad unless named).

    Attributes
    ----------
    omega_n : float
        Coupled undamped natural frequency, fixed point w = wn(w) (Table 2's wn), rad/s.
    omega_n4 : float
        Uncoupled roll natural frequency sqrt(C44 / (I44 + A44)), rad/s.
    period_imo : float
        IMO roll period, s.
    peak_omega, peak_z4c : float
        Frequency (rad/s) and value (rad/m) of the largest |Z4c| of the vessel without its quadratic damping.
    peak_omega_potential, peak_z4c_potential : float
        The same with no viscous damping at all.
    wave_amplitude : float
        D of the viscous peak, m.
    peak_omega_viscous, peak_z4c_viscous : float
        The largest |Z4c| with the quadratic damping linearized at D (NaN without), rad/s and rad/m.
    damping_rows : dict
        Columns at the report amplitudes, at omega_n4 (units in the names).
    """

    omega_n: float              # coupled undamped natural frequency, fixed point w = wn(w) (Table 2's wn)
    omega_n4: float             # uncoupled roll natural frequency sqrt(C44 / (I44 + A44))
    period_imo: float           # IMO roll period, s
    peak_omega: float           # largest |Z4c| of the vessel without its quadratic damping
    peak_z4c: float
    peak_omega_potential: float  # ... and with no viscous damping at all
    peak_z4c_potential: float
    wave_amplitude: float       # D of the viscous peak, m
    peak_omega_viscous: float   # largest |Z4c| with the quadratic damping linearized at D (NaN without)
    peak_z4c_viscous: float
    damping_rows: dict          # columns at the report amplitudes, at omega_n4


def viscous_roll_rao(vessel: Vessel, omega: ArrayLike, amplitude: float) -> np.ndarray:
    """|Z4c| with the vessel's quadratic roll damping harmonically linearized at a wave amplitude.

    At each frequency the fixed point X4a = D |Z4c(B44 + (8/3pi) w X4a B44q)| of
    :func:`~rollyaw_ros.core.damping.harmonic_fixed_point` (the same bracketed solver,
    :func:`~rollyaw_ros.core.damping.solve_fixed_points`, batched over the frequencies), divided by D.

    Parameters
    ----------
    vessel : Vessel
        The vessel, with its viscous block.
    omega : array_like
        Wave frequencies, rad/s.
    amplitude : float
        Wave amplitude D, m.

    Returns
    -------
    numpy.ndarray
        |Z4c|, rad/m, at ``omega``.
    """
    omega = np.atleast_1d(np.asarray(omega, float))
    resp = RollYawResponse.from_coefficients(vessel.coefficients(omega))
    gain = HARMONIC_FACTOR * omega * quadratic_coefficient(vessel)

    def h(x):
        return amplitude * np.abs(resp.roll(gain * np.asarray(x, float)))

    x_lin = h(np.zeros_like(omega))
    fp = solve_fixed_points(h, x_lin, x_max=amplitude * np.abs(resp.num4) / resp.min_denominator())
    return fp['x'] / amplitude


def _viscous_peak(vessel, wn, amplitude, samples=121):
    lo, hi = vessel.omega_range
    grid = np.linspace(max(lo, 0.6 * wn), min(hi, 1.4 * wn), samples)
    z = viscous_roll_rao(vessel, grid, amplitude)
    i = int(np.argmax(z))
    return float(grid[i]), float(z[i])


def summarize(run: ParticularsRun, amplitudes_deg: Sequence[float] = (5.0, 10.0, 15.0),
              wave_amplitude: float = 1.0) -> Summary:
    """A :class:`Summary` of a :class:`ParticularsRun`: natural frequencies, RAO peaks and the roll damping.

    Parameters
    ----------
    run : ParticularsRun
        What :func:`vessel_from_particulars` computed.
    amplitudes_deg : sequence of float
        Roll amplitudes of the damping rows, deg (at the uncoupled roll natural frequency, where a fraction of
        critical is defined).
    wave_amplitude : float
        Wave amplitude of the viscous RAO peak, m.

    Returns
    -------
    Summary
        The facts ``rollyaw vessel`` prints.
    """
    v = run.vessel
    wn = resonance_frequency(v)
    wn4 = roll_natural_frequency(v)
    p = run.form.particulars
    pk = peak_response_frequency(v)
    pk0 = peak_response_frequency(run.potential)
    pkv = (math.nan, math.nan)
    if v.viscous is not None and v.viscous.B44q > 0:
        pkv = _viscous_peak(v, wn4, wave_amplitude)
    c = run.potential.coefficients(np.atleast_1d(wn4), out_of_range='clamp')
    wave = float(c.B44[0])
    crit = 2.0 * math.sqrt(v.C44 * float(c.m44[0]))
    amps = np.radians(np.asarray(amplitudes_deg, float))
    cols = {'roll_amplitude_deg': np.asarray(amplitudes_deg, float), 'B44_wave_kg_m2_per_s': np.full(len(amps), wave)}
    names = ('friction', 'eddy', 'bilge_keel_normal', 'bilge_keel_hull')
    for n in names:
        cols[f'B44_{n}_kg_m2_per_s'] = np.zeros(len(amps))
    # the vessel file's model at each amplitude: its table B44 + B44_visc (as interpolated on load) plus the
    # harmonic linearization of its B44q
    table_b44 = float(v.coefficients(np.atleast_1d(wn4), out_of_range='clamp').B44[0])
    b44q = v.viscous.B44q if v.viscous is not None else 0.0
    model = table_b44 + HARMONIC_FACTOR * wn4 * amps * b44q
    if run.damping is not None:
        for i, a in enumerate(amps):
            comp = run.damping.components_at(wn4, a)
            for n in names:
                cols[f'B44_{n}_kg_m2_per_s'][i] = float(comp[n][0])
    total = cols['B44_wave_kg_m2_per_s'] + sum(cols[f'B44_{n}_kg_m2_per_s'] for n in names)
    cols['B44_total_kg_m2_per_s'] = total
    cols['B44_vessel_file_kg_m2_per_s'] = model
    cols['zeta_total'] = total / crit
    cols['zeta_vessel_file'] = model / crit
    return Summary(omega_n=wn, omega_n4=wn4, period_imo=imo_roll_period(p.length, p.beam, p.draught, run.gm),
                   peak_omega=pk[0], peak_z4c=pk[1], peak_omega_potential=pk0[0], peak_z4c_potential=pk0[1],
                   wave_amplitude=wave_amplitude, peak_omega_viscous=pkv[0], peak_z4c_viscous=pkv[1],
                   damping_rows=cols)
