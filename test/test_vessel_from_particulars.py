"""``rollyaw vessel`` (issue 23, item 3): a hull from its main particulars, Ikeda's roll damping with bilge
keels, and the complete vessel file (docs/vessel_from_particulars.md).
"""
import math

import numpy as np
import pytest

from rollyaw_ros.core.hull import Hull, Section, validate_offsets
from rollyaw_ros.core.viscous_estimates import ikeda


def _semicircle_hull(radius=5.0, length=40.0, points=400):
    th = np.linspace(-0.5 * math.pi, 0.0, points + 1)
    y, z = validate_offsets(radius * np.cos(th), radius * np.sin(th), 'semicircle')
    secs = tuple(Section(x=x, y=y, z=z, label=f'x={x:g}') for x in (-0.5 * length, 0.0, 0.5 * length))
    return Hull(name='semicircle', provenance='', source='semicircle', sections=secs)


def test_kato_friction_has_the_roll_period_in_its_reynolds_number():
    """Kato (1958): B_F = (4/3pi) rho S r_f^3 phi_a w C_f, C_f = 1.328 (3.22 r_f^2 phi_a^2 / (T nu))^-1/2, T = 2pi/w.
    A semicircular cylinder rolling about its centre: r_f = R, S = pi R L, and no eddy making.
    """
    radius, length, rho, nu = 5.0, 40.0, 1025.0, 1.19e-6
    omega = np.array([0.3, 0.8, 1.5])
    phi = math.radians(8.0)
    _, parts = ikeda(_semicircle_hull(radius, length), omega, rho, phi, 0.0, nu=nu)
    period = 2 * math.pi / omega
    cf = 1.328 * (3.22 * radius ** 2 * phi ** 2 / (period * nu)) ** -0.5
    expected = 4 / (3 * math.pi) * rho * (math.pi * radius * length) * radius ** 3 * phi * omega * cf
    assert parts['r_f_m'] == pytest.approx(radius, rel=1e-5)          # chord midpoints of the polygon
    assert parts['wetted_surface_m2'] == pytest.approx(math.pi * radius * length, rel=1e-4)
    np.testing.assert_allclose(parts['friction'], expected, rtol=1e-4)
    np.testing.assert_allclose(parts['eddy'], 0.0, atol=1e-3 * expected.max())     # C_R of a circle: ~0


# ----------------------------------------------------------------------------------------------------- hull form

from test_support import ROOT, read_paper_tables, run_cli  # noqa: E402

from rollyaw_ros.core.lewis_form import lewis_contour, lewis_parameters  # noqa: E402
from rollyaw_ros.io.hull_file import load_hull  # noqa: E402
from rollyaw_ros.io.hull_writer import write_hull  # noqa: E402
from rollyaw_ros.io.vessel_file import load_vessel, resolve_vessel_path  # noqa: E402
from rollyaw_ros.strip.hullform import (  # noqa: E402
    HullFormError,
    MainParticulars,
    bilge_contour,
    bilge_radius,
    bilge_radius_for_area,
    generate_hull,
    midship_coefficient_hsva,
    midship_coefficient_kerlen,
)

PAPER_CB = 19190.0 / 1.025 / (150.0 * 20.06 * 9.88)       # the paper's mass on its L, B, T (SPEC section 8)
FORMS = {
    'paper vessel': MainParticulars(150.0, 20.06, 9.88, PAPER_CB),
    'fishing vessel': MainParticulars(60.0, 11.0, 4.5, 0.55),
    'container ship, LCB aft': MainParticulars(250.0, 32.2, 12.0, 0.65, lcb=-4.0),
    'tanker, parallel middle body': MainParticulars(320.0, 58.0, 20.8, 0.82),
    'fine hull, LCB forward, 11 stations': MainParticulars(100.0, 14.0, 5.0, 0.48, lcb=1.5, stations=11),
    'given C_M and C_WP': MainParticulars(120.0, 18.0, 7.0, 0.7, cm=0.98, cwp=0.85),
    'box': MainParticulars(150.0, 20.0, 10.0, 1.0, cm=1.0),
}


def _polygon_area(y, z):
    py, pz = np.concatenate([y, [0.0]]), np.concatenate([z, [0.0]])
    return float(np.sum(py * np.roll(pz, -1) - np.roll(py, -1) * pz))


@pytest.mark.parametrize('name', list(FORMS))
def test_the_generated_hull_has_its_particulars(name):
    p = FORMS[name]
    form = generate_hull(p)
    hs = form.hull.hydrostatics()
    cm = p.cm if p.cm is not None else midship_coefficient_hsva(p.cb)
    assert hs.length == pytest.approx(p.length, rel=1e-14)
    assert hs.beam == pytest.approx(p.beam, rel=1e-14)
    assert hs.draught == pytest.approx(p.draught, rel=1e-14)                  # no section below the keel line
    assert hs.volume == pytest.approx(p.cb * p.length * p.beam * p.draught, rel=1e-9)
    assert hs.lcb == pytest.approx(p.lcb, abs=1e-7 * p.length)
    a = form.achieved()
    assert a['cb'] == pytest.approx(p.cb, rel=1e-9) and a['cm'] == pytest.approx(cm, rel=1e-9)
    assert a['cp'] == pytest.approx(p.cb / cm, rel=1e-9)
    if not any('waterplane' in w for w in form.warnings):
        assert a['cwp'] == pytest.approx(p.cwp or (1 + 2 * p.cb) / 3, rel=1e-6)
    for st, sec in zip(form.stations, form.hull.sections):
        if st.kind == 'thin':
            assert sec.thin and st.x in (-0.5 * p.length, 0.5 * p.length)
            continue
        assert st.sigma <= cm + 1e-12 and sec.area == pytest.approx(st.area, rel=1e-9)
        assert np.max(sec.y) <= 0.5 * p.beam * (1 + 1e-3) and -np.min(sec.z) <= p.draught * (1 + 1e-12)
        if st.kind == 'lewis':
            lewis_parameters(st.beam, st.draught, st.sigma)                    # a valid Lewis form (raises if not)
            y, z = lewis_contour(*sec.lewis, 720)
            assert -z.min() <= p.draught * 1.001 and y.max() <= 0.5 * st.beam * 1.001


def test_the_midship_section_has_the_midship_coefficient_exactly():
    for beam, draught, cm in ((20.06, 9.88, 0.97), (32.2, 12.0, 0.99), (11.0, 4.5, 0.9), (10.0, 10.0, 0.9)):
        r = bilge_radius_for_area(beam, draught, cm * beam * draught)
        assert _polygon_area(*bilge_contour(0.5 * beam, draught, r)) == pytest.approx(cm * beam * draught, rel=1e-12)
        assert r == pytest.approx(bilge_radius(beam, draught, cm), rel=2e-3)      # the sampled arc vs the circle
    assert bilge_radius_for_area(20.0, 10.0, 200.0) == 0.0
    y, z = bilge_contour(10.0, 10.0, 0.0)                    # C_M = 1: exactly the shipped box file's offsets
    box = load_hull(ROOT / 'config' / 'hulls' / 'box_150x20x10.yaml')
    np.testing.assert_array_equal(y, box.sections[5].y)
    np.testing.assert_array_equal(z, box.sections[5].z)


def test_the_default_midship_coefficient_is_hsvas_and_stays_below_one():
    cb = np.linspace(0.3, 1.0, 71)
    cm = midship_coefficient_hsva(cb)
    np.testing.assert_allclose(cm, 1 / (1 + (1 - cb) ** 3.5), rtol=1e-15)
    assert np.all(np.diff(cm) > 0) and np.all(cm <= 1) and cm[-1] == 1.0 and np.all(cb / cm <= 1 + 1e-15)
    hi = cb >= 0.6                           # the docstring's claim: Kerlen within 1.1 % from C_B 0.6 up
    assert np.max(np.abs(midship_coefficient_kerlen(cb[hi]) / cm[hi] - 1)) < 0.011


def test_a_station_without_a_lewis_form_is_narrowed_with_its_area_kept():
    p = MainParticulars(80.0, 16.0, 4.0, 0.5, cwp=0.9)     # fine area curve, full waterline: low sigma at the ends
    form = generate_hull(p)
    narrowed = [w for w in form.warnings if 'narrowed' in w]
    assert narrowed, form.warnings
    assert all('station x=' in w and 'area kept' in w for w in narrowed)
    changed = [s for s in form.stations if s.beam < s.beam_wanted * (1 - 1e-9)]
    assert len(changed) == len(narrowed)
    for s in changed:
        assert s.area == pytest.approx(s.beam * s.draught * s.sigma, rel=1e-12)
        lewis_parameters(s.beam, s.draught, s.sigma)
    assert form.hull.hydrostatics().volume == pytest.approx(p.cb * p.length * p.beam * p.draught, rel=1e-9)
    assert form.achieved()['cwp'] < 0.9                      # the waterplane paid for it


@pytest.mark.parametrize('kwargs, words', [
    (dict(cb=0.7, cm=0.6), 'prismatic'),
    (dict(cb=0.4, cm=0.5), 'bilge radius'),
    (dict(cb=0.65, stations=20), 'odd'),
    (dict(cb=0.65, lcb=20.0), '10 %'),
    (dict(cb=0.95, lcb=5.0), 'LCB'),
    (dict(cb=0.2), 'block coefficient'),
])
def test_particulars_no_hull_can_have_are_refused(kwargs, words):
    with pytest.raises(HullFormError, match=words):
        generate_hull(MainParticulars(150.0, 20.0, 10.0, **kwargs))


def test_the_hull_file_reads_back_to_the_same_sections(tmp_path):
    form = generate_hull(FORMS['container ship, LCB aft'])
    path = write_hull(form, tmp_path / 'h.yaml', rho=1025.0, g=9.81, mass_properties={'kg': 12.0, 'r44': 11.3,
                                                                                       'r66': 62.5, 'i46': 0.0})
    back = load_hull(path)
    assert len(back.sections) == len(form.hull.sections)
    for a, b in zip(form.hull.sections, back.sections):
        assert a.x == b.x and a.thin == b.thin and a.lewis == b.lewis
        np.testing.assert_array_equal(a.y, b.y)
        np.testing.assert_array_equal(a.z, b.z)
    assert back.mass_properties == {'kg': 12.0, 'r44': 11.3, 'r66': 62.5, 'i46': 0.0}
    assert back.hydrostatics() == form.hull.hydrostatics()


# -------------------------------------------------------------------------------------------------- bilge keels

from rollyaw_ros.core.damping import HARMONIC_FACTOR  # noqa: E402
from rollyaw_ros.strip.bilge_keel import BilgeKeels, KeelSection, bilge_keel_damping, pressure_integrals  # noqa: E402


def _ikeda_closed_form(sec, s0):
    """Ikeda's closed form of the hull-pressure moments (Himeno 1981; ITTC 7.5-02-07-04.5 eq. 2.30): d^2 A and d^2 B
    with m1 = R/d, m2 = OG/d, m3 = 1 - m1 - m2, m4 = H0 - m1 and the regressions m5, m6 for the bilge arc.
    """
    d, h0, r = sec.draught, sec.half_breadth / sec.draught, sec.radius
    m1, m2 = r / d, sec.og / d
    m3, m4 = 1 - m1 - m2, h0 - m1
    den = (h0 - 0.215 * m1) * (1 - 0.215 * m1)
    m5 = (0.414 * h0 + 0.0651 * m1 ** 2 - (0.382 * h0 + 0.0106) * m1) / den
    m6 = (0.414 * h0 + 0.0651 * m1 ** 2 - (0.382 + 0.0106 * h0) * m1) / den
    if s0 > 0.25 * math.pi * r:
        m7 = s0 / d - 0.25 * math.pi * m1
        m8 = m7 + 0.414 * m1
    else:
        m7, m8 = 0.0, 1.414 * m1 * (1 - math.cos(s0 / r))
    a = (m3 + m4) * m8 - m7 ** 2
    b = (m4 ** 3 / (3 * (h0 - 0.215 * m1)) + (1 - m1) ** 2 * (2 * m3 - m2) / (6 * (1 - 0.215 * m1))
         + m1 * (m3 * m5 + m4 * m6))
    return a * d * d, b * d * d


@pytest.mark.parametrize('radius', [0.0, 1.0, 3.7, 6.0])
def test_the_hull_pressure_moments_are_ikedas_closed_form(radius):
    """The pressure model integrated on the section itself against Ikeda's closed form: exact without a bilge
    arc (R = 0, where the closed form has no regression), within 0.3 % with one (its m5, m6 regressions).
    """
    tol = 1e-6 if radius == 0 else 3e-3
    for og in (-3.0, 0.0, 3.83, 5.2):
        for s0 in (0.5, 2.0, 4.0, 7.0):
            sec = KeelSection(10.03, 9.88, radius, 0.97, og)
            got, want = pressure_integrals(sec, s0), _ikeda_closed_form(sec, s0)
            assert got[0] == pytest.approx(want[0], rel=tol) and got[1] == pytest.approx(want[1], rel=tol)


def test_bilge_keel_damping_is_the_energy_of_its_quadratic_moments_per_cycle():
    """Harmonic linearization: over a cycle of phi = phi_a sin(wt), the moment K |phi'| phi' dissipates what a
    linear damping B = (8/3pi) w phi_a K does. K of the normal force is 2 (rho/2) C_D f^2 r^3 l b (the drag
    (rho/2) C_D (f r phi')^2 b l of each of the two keels at the lever r), of the hull pressure (rho/2) f^2 r^2 l I
    (I the moment of both keels' pressure); the energy is time-integrated here.
    """
    sec = KeelSection(16.1, 12.0, 4.7, 0.975, 5.0)
    keels = BilgeKeels(75.0, 0.45)
    rho, w, phi_a = 1025.0, 0.32, math.radians(12.0)
    r, f = sec.lever(), sec.speed_up()
    cd = 22.5 * keels.height / (math.pi * r * phi_a * f) + 2.4
    i_minus, i_plus = pressure_integrals(sec, 0.3 * math.pi * f * r * phi_a + 1.95 * keels.height)
    cp_minus = -22.5 * keels.height / (math.pi * r * phi_a * f) - 1.2
    k_normal = 2 * 0.5 * rho * cd * f ** 2 * r ** 3 * keels.length * keels.height
    k_hull = 0.5 * rho * f ** 2 * r ** 2 * keels.length * (-cp_minus * i_minus + 1.2 * i_plus)
    t = np.linspace(0.0, 2 * math.pi / w, 200_001)
    rate = phi_a * w * np.cos(w * t)
    cycle = np.trapezoid(np.abs(rate) ** 3, t)            # int K |phi'| phi' phi' dt / K
    got = bilge_keel_damping(np.array([w]), phi_a, keels, sec, rho)
    for name, k in (('normal', k_normal), ('hull', k_hull)):
        b_energy = k * cycle / (math.pi * w * phi_a ** 2)   # E = pi w phi_a^2 B
        assert got[name][0] == pytest.approx(b_energy, rel=1e-8)
        assert got[name][0] == pytest.approx(HARMONIC_FACTOR * w * phi_a * k, rel=1e-12)


def test_the_keel_sits_on_the_bilge_and_the_lever_is_measured_from_g():
    sec = KeelSection(10.0, 10.0, 4.0, 0.96, 3.0)
    y, z = sec.keel_point()
    cy, cz = 10.0 - 4.0, -10.0 + 4.0
    assert math.hypot(y - cy, z - cz) == pytest.approx(4.0, rel=1e-14)               # on the arc
    assert math.atan2(z - cz, y - cy) == pytest.approx(-math.pi / 4, rel=1e-14)     # its 45 degree point
    assert sec.lever() == pytest.approx(math.hypot(y, z + 3.0), rel=1e-14)
    assert KeelSection(10.0, 10.0, 0.0, 1.0, 0.0).keel_point() == (10.0, -10.0)       # no arc: the corner


# --------------------------------------------------------------------------------------- damping split, pipeline

from rollyaw_ros.core.damping import equivalent_vessel, roll_natural_frequency  # noqa: E402
from rollyaw_ros.core.natfreq import resonance_frequency  # noqa: E402
from rollyaw_ros.core.rao import compute_rao  # noqa: E402
from rollyaw_ros.core.seastate import RegularWave  # noqa: E402
from rollyaw_ros.design.particulars import (  # noqa: E402
    ParticularsError,
    default_frequencies,
    imo_roll_period,
    keel_section,
    summarize,
    vessel_from_particulars,
)
from rollyaw_ros.strip.roll_damping import roll_damping  # noqa: E402

FAST = {'panels': 32}
PAPER_MASS = {'gm': 4.0, 'roll_radius': 6.87, 'yaw_radius': 42.7, 'i46': 6.46e7}   # SPEC section 8, SI


def test_the_damping_split_reproduces_ikedas_components():
    form = generate_hull(MainParticulars(250.0, 32.2, 12.0, 0.65, stations=11))
    hs = form.hull.hydrostatics()
    zg = hs.keel_z + (hs.km - 1.5)
    omega = np.linspace(0.2, 0.6, 5)
    keels = BilgeKeels(75.0, 0.45)
    d = roll_damping(form.hull, omega, 1025.0, zg, keels=keels, section=keel_section(form, zg))
    for deg in (3.0, 7.0, 15.0):
        phi = math.radians(deg)
        _, parts = ikeda(form.hull, omega, 1025.0, phi, zg)
        comp = d.components_at(omega, phi)
        np.testing.assert_allclose(comp['eddy'], parts['eddy'], rtol=1e-12)        # exactly quadratic
        np.testing.assert_allclose(comp['friction'], parts['friction'], rtol=1e-12)  # amplitude independent
        direct = bilge_keel_damping(omega, phi, keels, keel_section(form, zg), 1025.0)
        np.testing.assert_allclose(comp['bilge_keel_normal'], direct['normal'], rtol=1e-12)
        np.testing.assert_allclose(comp['bilge_keel_hull'], direct['hull'], rtol=1e-12)
        keel_total = direct['normal'] + direct['hull']
        model_keel = d.model_at(omega, phi) - parts['friction'] - parts['eddy']
        if 5.0 <= deg <= 15.0:                                       # inside the fit range: its stated error
            np.testing.assert_array_less(np.abs(model_keel / keel_total - 1), d.keel_fit_error + 1e-9)
    assert 0 < d.keel_fit_error < 0.15 and d.keel_q > 0 and np.all(d.keel_linear >= 0)
    np.testing.assert_allclose(d.components_at(omega, 0.1)['friction'], d.friction, rtol=1e-12)   # ~ sqrt(w)


def test_the_vessel_file_is_complete_and_holds_the_damping(tmp_path):
    out, hull_out = tmp_path / 'v.yaml', tmp_path / 'h.yaml'
    status, stdout, err = run_cli('vessel', '--length', 60, '--beam', 11, '--draught', 4.5, '--block-coefficient',
                                  0.55, '--gm', 0.9, '--bilge-keel', '18,0.35', '--stations', 11, '--panels', 32,
                                  '--points', 12, '--out', out, '--hull-out', hull_out, '--no-progress',
                                  '--format', 'json')
    assert status == 0, err
    import json
    doc = json.loads(stdout)
    meta, rows = doc['meta'], doc['rows']
    v = load_vessel(out)
    assert v.mass == pytest.approx(1025.0 * 0.55 * 60 * 11 * 4.5, rel=1e-9) and v.gm == pytest.approx(0.9, rel=1e-12)
    assert v.I44 == pytest.approx(v.mass * (0.35 * 11) ** 2, rel=1e-12)
    assert v.I66 == pytest.approx(v.mass * (0.25 * 60) ** 2, rel=1e-12)
    assert v.viscous.B44q == pytest.approx(meta['B44q_N_m_s2'], rel=1e-12) and v.viscous.B44q > 0
    assert np.all(v.table['B44_visc'] > 0)                             # friction + the keels' linear part
    wn = roll_natural_frequency(v)
    assert meta['roll_natural_omega_uncoupled_rad_per_s'] == pytest.approx(wn, rel=1e-9)
    assert v.omega[0] < wn < v.omega[-1]
    # the table's 'vessel file' column is what the loaded file gives at that amplitude
    c = v.coefficients(np.atleast_1d(wn))
    crit = 2 * math.sqrt(v.C44 * float(c.m44[0]))
    for row in rows:
        phi = math.radians(row['roll_amplitude_deg'])
        b = float(c.B44[0]) + 8 / (3 * math.pi) * wn * phi * v.viscous.B44q
        assert row['B44_vessel_file_kg_m2_per_s'] == pytest.approx(b, rel=1e-6)
        assert row['zeta_vessel_file'] == pytest.approx(b / crit, rel=1e-6)
        parts = sum(row[k] for k in row if k.startswith('B44_') and k not in ('B44_total_kg_m2_per_s',
                                                                             'B44_vessel_file_kg_m2_per_s'))
        assert row['B44_total_kg_m2_per_s'] == pytest.approx(parts, rel=1e-12)
        ratio = row['B44_vessel_file_kg_m2_per_s'] / row['B44_total_kg_m2_per_s']
        assert abs(ratio - 1) <= meta['bilge_keel_fit_error']           # the keels' fit is the only approximation
    ev, info = equivalent_vessel(v, RegularWave(omega=wn, amplitude=1.0))
    assert info.converged and info.B44_eq > 0
    status, _, err = run_cli('rao', '--vessel', out, '--omega', f'{wn:.6f}', '--wave-amplitude', 1)
    assert status == 0, err
    assert load_hull(hull_out).mass_properties['r44'] == pytest.approx(0.35 * 11)


def test_the_figure_is_drawn(tmp_path):
    plot = tmp_path / 'v.png'
    status, _, err = run_cli('vessel', *PAPER_ARGS, '--gm', 4, '--stations', 11, '--panels', 16, '--points', 10,
                             '--bilge-keel', '45,0.4', '--no-progress', '--out', tmp_path / 'v.yaml', '--plot', plot)
    assert status == 0, err
    assert plot.stat().st_size > 10_000 and f'wrote {plot}' in err
    status, _, err = run_cli('vessel', *PAPER_ARGS, '--gm', 4, '--stations', 11, '--panels', 16, '--points', 10,
                             '--no-progress', '--out', tmp_path / 'w.yaml', '--plot', tmp_path / 'v.gif')
    assert status == 2 and 'must end in .png' in err


def test_a_box_gives_the_strip_theory_of_the_same_sections(tmp_path):
    """C_B = C_M = 1: every station is the shipped box file's rectangle, and rollyaw vessel's table equals
    rollyaw strip's of that file number for number.
    """
    common = ('--omega', '0.3,0.5,0.74,1.0', '--panels', 16)
    status, _, err = run_cli('vessel', '--length', 150, '--beam', 20, '--draught', 10, '--block-coefficient', 1,
                             '--midship-coefficient', 1, '--kg', 7, '--roll-radius', 7, '--yaw-radius', 42.7,
                             '--viscous', 'none', '--no-progress', '--out', tmp_path / 'a.yaml',
                             '--hull-out', tmp_path / 'h.yaml', *common)
    assert status == 0, err
    status, _, err = run_cli('strip', ROOT / 'config' / 'hulls' / 'box_150x20x10.yaml', '--kg', 7, '--r44', 7,
                             '--r66', 42.7, '--i46', 0, '--out', tmp_path / 'b.yaml', *common)
    assert status == 0, err
    status, _, err = run_cli('strip', tmp_path / 'h.yaml', '--out', tmp_path / 'c.yaml', *common)
    assert status == 0, err
    a, b, c = (load_vessel(tmp_path / f'{n}.yaml') for n in 'abc')
    for other in (b, c):
        for k in ('A44', 'A46', 'A66', 'B44', 'B46', 'B66', 'B44_visc'):
            np.testing.assert_allclose(a.table[k], other.table[k], rtol=1e-13,
                                       atol=1e-13 * np.max(np.abs(other.table[k])))
        np.testing.assert_allclose(a.F4, other.F4, rtol=1e-13)
        np.testing.assert_allclose(a.F6, other.F6, rtol=1e-13, atol=1e-13 * np.max(np.abs(b.F4)))
        for k in ('mass', 'gm', 'zg', 'I44', 'I66', 'I46', 'length', 'beam', 'draught'):
            assert getattr(a, k) == pytest.approx(getattr(other, k), rel=1e-13, abs=1e-9)


def _paper_run(**kw):
    omega = np.linspace(0.6, 1.1, 11)            # around the resonance: 21 stations at 48 panels in about 2 s
    return vessel_from_particulars(MainParticulars(150.0, 20.06, 9.88, PAPER_CB), **PAPER_MASS, viscous=False,
                                   omega=omega, panels=48, **kw)


def test_the_paper_vessels_particulars_carry_over():
    run = _paper_run()
    ref = load_vessel(resolve_vessel_path('baghfalaki2012_150m.yaml'))
    for k in ('mass', 'gm', 'I44', 'I46', 'C44', 'length', 'beam', 'draught'):
        assert getattr(run.vessel, k) == pytest.approx(getattr(ref, k), rel=2e-3), k
    # the roll period is that of a real ship of these particulars (the IMO 2008 IS Code formula, an independent
    # regression over ships), not the paper's: its Table 1 roll coefficients are a box's (docs/strip_theory.md)
    t = 2 * math.pi / resonance_frequency(run.vessel)
    assert t == pytest.approx(imo_roll_period(150.0, 20.06, 9.88, 4.0), rel=0.10)


def test_the_paper_vessels_roll_rao_peak_is_within_20_percent():
    """Like with like: no viscous damping on either side (the paper's vessel has none) and the uncoupled roll RAO
    Z4 on both (the paper's coupled Z4c peak of 147 rad/m is its near-singular A46 coupling, which a hull with
    the LCB amidships does not have). Measured -19.7 % (docs/vessel_from_particulars.md).
    """
    run = _paper_run()
    ref = load_vessel(resolve_vessel_path('baghfalaki2012_150m.yaml'))
    w = np.linspace(0.3, 1.2, 9001)
    paper = float(np.max(np.abs(compute_rao(ref.coefficients(w)).Z4)))
    w = np.linspace(*run.vessel.omega_range, 5001)
    ours = float(np.max(np.abs(compute_rao(run.vessel.coefficients(w)).Z4)))
    assert abs(ours / paper - 1) < 0.20, (ours, paper)


@pytest.mark.xfail(strict=True, reason='not met: +14.6 % (0.850 against 0.742 rad/s). The paper\'s Table 1 A44 '
                   '(6.6e8 kg m^2 at 0.74 rad/s) is a B/T = 2 box\'s; a hull with the paper\'s C_B 0.63 has 1.4e8 '
                   '(strip theory; the panel method 1.2e8), so with the paper\'s I44 and GM it rolls faster. '
                   'docs/vessel_from_particulars.md')
def test_the_paper_vessels_roll_natural_frequency_is_within_10_percent_of_table_2():
    run = _paper_run()
    t2 = read_paper_tables()['table2']
    table2 = float(np.interp(0.74, t2['omega'], t2['wn']))           # at the resonance, omega = wn = 0.742
    assert resonance_frequency(run.vessel) == pytest.approx(table2, rel=0.10)


@pytest.mark.parametrize('form, gm, keels, rel', [
    (MainParticulars(60.0, 11.0, 4.5, 0.55, stations=11), 0.9, (18.0, 0.35), 0.15),
    (MainParticulars(250.0, 32.2, 12.0, 0.65, stations=11), 1.5, (75.0, 0.45), 0.15),
])
def test_other_ship_types_roll_near_the_imo_period(form, gm, keels, rel):
    """IMO 2008 IS Code: T = 2 C B / sqrt(GM), C = 0.373 + 0.023 B/d - 0.043 L/100, a regression over ships;
    measured -8 % (fishing vessel) and +13 % (container ship); the tanker's +31 % is in the docs (its C of 0.30
    implies a wetted roll radius below the default dry 0.35 B).
    """
    run = vessel_from_particulars(form, gm=gm, bilge_keels=BilgeKeels(*keels), points=14, **FAST)
    s = summarize(run)
    assert 2 * math.pi / s.omega_n == pytest.approx(s.period_imo, rel=rel)
    assert np.all(np.diff(s.damping_rows['zeta_vessel_file']) > 0)       # more damping at larger amplitudes
    assert s.peak_z4c_viscous < s.peak_z4c                               # the quadratic part bounds the peak


def test_the_default_table_holds_the_roll_resonance():
    for length, beam, gm in ((60.0, 11.0, 0.5), (150.0, 20.06, 4.0), (320.0, 58.0, 8.0), (30.0, 9.0, 3.0)):
        r44 = 0.35 * beam
        w = default_frequencies(length, gm, r44)
        w0 = math.sqrt(9.81 * gm) / r44                      # undamped, no added inertia: above the resonance
        assert w[0] <= 0.35 * w0 * (1 + 1e-9) and w[-1] >= 2 * w0 * (1 - 1e-9)
        assert len(w) == 30 and np.all(np.diff(w) > 0)
        assert w[0] <= math.sqrt(9.81 / length) * (1 + 1e-9) and w[-1] >= 5 * math.sqrt(9.81 / length) * (1 - 1e-9)


def test_an_unstable_kg_and_a_table_without_the_resonance_are_refused():
    p = MainParticulars(150.0, 20.06, 9.88, PAPER_CB, stations=11)
    with pytest.raises(ParticularsError, match='not > 0'):
        vessel_from_particulars(p, kg=12.0, **FAST)
    with pytest.raises(ParticularsError, match='outside the table'):
        vessel_from_particulars(p, gm=4.0, omega=np.array([1.2, 1.5]), **FAST)
    with pytest.raises(ParticularsError, match='exactly one'):
        vessel_from_particulars(p, gm=4.0, kg=6.0, **FAST)


# ------------------------------------------------------------------------------------------ the command line

from test_unit_names import EXPECTED, check  # noqa: E402

PAPER_ARGS = ('--length', 150, '--beam', 20.06, '--draught', 9.88, '--block-coefficient', 0.63)


def test_the_columns_carry_their_units(tmp_path):
    status, out, err = run_cli('vessel', *PAPER_ARGS, '--gm', 4, '--stations', 11, '--panels', 16, '--points', 10,
                               '--bilge-keel', '45,0.4', '--no-progress', '--format', 'csv',
                               '--out', tmp_path / 'v.yaml')
    assert status == 0, err
    names = out.splitlines()[0].split(',')
    b44 = [n for n in names if n.startswith('B44_')]
    assert len(b44) == 7 and 'roll_amplitude_deg' in names
    check(names, {n.rsplit('_kg', 1)[0]: 'B44' for n in b44})
    assert all(n.endswith('_kg_m2_per_s') for n in b44) and EXPECTED['roll_amplitude'] == {'rad': 1}


@pytest.mark.parametrize('argv, words', [
    (('--gm', 4, '--kg', 6), 'not allowed with'),
    ((), 'one of the arguments --gm --kg is required'),
    (('--gm', 4, '--stations', 20), 'must be odd'),
    (('--gm', 4, '--bilge-keel', '40'), 'LENGTH,HEIGHT'),
    (('--gm', 4, '--bilge-keel', '40,-1'), 'finite and in'),
    (('--gm', 4, '--bilge-keel', '400,0.4'), 'longer than the ship'),
    (('--gm', 4, '--bilge-keel', '40,0.4', '--viscous', 'none'), 'needs --viscous ikeda'),
    (('--kg', 12), 'unstable'),
    (('--gm', 4, '--omega', '1.5,1.8'), 'outside the table'),
    (('--gm', 4, '--midship-coefficient', 0.6), 'prismatic coefficient'),
    (('--gm', 4, '--midship-coefficient', 0.98, '--prismatic-coefficient', 0.64), 'not allowed with'),
    (('--gm', 4, '--prismatic-coefficient', 0.55), 'C_M = C_B / C_P'),
    (('--gm', 4, '--lcb', 40), 'within 10 %'),
    (('--gm', 4, '--fit-range', '20,5'), '0 < LOW < HIGH'),
    (('--gm', 4, '--panel-size', 2), 'is for --bem'),
    (('--gm', 4, '--bem'), "--panels is the strip theory's"),          # the base arguments give --panels 16
    (('--gm', 'nan'), 'must be a finite number'),
    (('--gm', 4, '--name', 'a\x1b[2Jb'), 'printable'),
])
def test_bad_arguments_get_one_line(tmp_path, argv, words):
    status, out, err = run_cli('vessel', *PAPER_ARGS, '--stations', 11, '--panels', 16, '--points', 8,
                               '--no-progress', '--out', tmp_path / 'v.yaml', *argv)
    assert status == 2 and out == '' and err.count('\n') == 1, err
    assert 'error:' in err and words in err and 'Traceback' not in err, err
    assert not (tmp_path / 'v.yaml').exists()


def test_the_work_budget_refuses_a_huge_run_before_it_starts(tmp_path):
    import time
    t0 = time.perf_counter()
    status, _, err = run_cli('vessel', *PAPER_ARGS, '--gm', 4, '--stations', 401, '--points', 400, '--panels', 400,
                             '--no-progress', '--out', tmp_path / 'v.yaml')
    assert status == 2 and 'over the time' in err and '--stations' in err, err
    assert time.perf_counter() - t0 < 10 and not (tmp_path / 'v.yaml').exists()


def test_the_panel_method_path_writes_a_vessel(tmp_path):
    """A small hull on a coarse mesh (the comparison on a real one is in docs and bench: minutes)."""
    pytest.importorskip('capytaine')
    out = tmp_path / 'v.yaml'
    status, stdout, err = run_cli('vessel', '--length', 40, '--beam', 10, '--draught', 4, '--block-coefficient', 0.7,
                                  '--gm', 2.0, '--stations', 7, '--bem', '--panel-size', 2, '--omega', '0.9,1.2,1.5',
                                  '--no-progress', '--out', out, '--format', 'json')
    assert status == 0, err
    import json
    meta = json.loads(stdout)['meta']
    assert meta['bem_panels'] > 0 and 'panel method' in meta['coefficients']
    v = load_vessel(out)
    assert 'Capytaine' in v.provenance and v.viscous.B44q > 0 and np.all(v.table['B44'] > 0)
    assert v.omega[0] < roll_natural_frequency(v) < v.omega[-1]


def test_the_viscous_rao_is_the_harmonic_linearization_of_the_vessel():
    """The summary's batched fixed point equals core.damping.equivalent_vessel's RAO, frequency by frequency."""
    from rollyaw_ros.design.particulars import viscous_roll_rao
    v = load_vessel(resolve_vessel_path('baghfalaki2012_150m_viscous.yaml'))
    w = np.array([0.55, 0.68, 0.74, 0.9])
    for d in (0.5, 2.0):
        got = viscous_roll_rao(v, w, d)
        for wi, zi in zip(w, got):
            ev, info = equivalent_vessel(v, RegularWave(omega=float(wi), amplitude=d))
            want = abs(compute_rao(ev.coefficients(np.atleast_1d(wi))).Z4c[0])
            assert info.converged and zi == pytest.approx(want, rel=1e-9)
