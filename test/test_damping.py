"""Viscous roll damping: the vessel-file block, the equivalent-linear fixed points and the harmonic
linearization against a time-domain model with the TRUE quadratic moment.
"""
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.integrate import solve_ivp

from rollyaw_ros.analysis.model_simulation import FrozenShip
from rollyaw_ros.core.damping import (
    HARMONIC_FACTOR,
    STOCHASTIC_FACTOR,
    equivalent_vessel,
    equivalent_vessels,
    illinois,
    roll_natural_frequency,
    solve_fixed_points,
)
from rollyaw_ros.core.groups import classify, normalize
from rollyaw_ros.core.natfreq import natural_frequencies
from rollyaw_ros.core.rao import coupled_rao
from rollyaw_ros.core.response_spectra import SpectralGrid
from rollyaw_ros.core.seastate import RegularWave, SpectralSea
from rollyaw_ros.core.timedomain import fit_harmonic
from rollyaw_ros.core.vessel import VesselError
from rollyaw_ros.io.vessel_file import load_vessel, resolve_vessel_path, vessel_from_dict, write_vessel

VESSELS = Path(__file__).resolve().parent.parent / 'config' / 'vessels'
HULLS = Path(__file__).resolve().parent.parent / 'config' / 'hulls'


@pytest.fixture(scope='module')
def viscous():
    return load_vessel(resolve_vessel_path('baghfalaki2012_150m_viscous.yaml'))


def paper_doc(**block):
    doc = yaml.safe_load((VESSELS / 'baghfalaki2012_150m.yaml').read_text())
    if block:
        doc['viscous_roll_damping'] = block
    return doc


def build(**block):
    return vessel_from_dict(paper_doc(**block), source='test.yaml', base_dir=VESSELS)


def test_a_vessel_without_the_block_is_returned_unchanged(vessel):
    for sea in (RegularWave(0.74, 0.5), SpectralSea(4.0, 8.5)):
        eq, info = equivalent_vessel(vessel, sea)
        assert eq is vessel and info.kind == 'none' and info.B44_eq == 0 and info.iterations == 0
    assert vessel.viscous is None and vessel.linearized is None


def test_block_options_and_their_closed_forms(vessel):
    wn = roll_natural_frequency(vessel)
    m44 = float(vessel.coefficients(np.atleast_1d(wn)).m44[0])
    assert m44 * wn ** 2 == pytest.approx(vessel.C44, rel=1e-9)           # wn is the fixed point
    crit = 2 * math.sqrt(vessel.C44 * m44)
    # quadratic in kN m s^2 (the file's tonne units) -> N m s^2
    assert build(quadratic=1.5e6).viscous.B44q == pytest.approx(1.5e9)
    # quadratic from a fraction of critical at an amplitude: (8/3pi) wn X4a B44q = zeta * critical
    q = build(quadratic_from_fraction_of_critical={'fraction': 0.1, 'roll_amplitude_deg': 10}).viscous.B44q
    assert HARMONIC_FACTOR * wn * math.radians(10) * q == pytest.approx(0.1 * crit, rel=1e-12)
    # linear parts go into the B44_visc column, at every row
    lin = build(linear=2e4, linear_fraction_of_critical=0.02)
    np.testing.assert_allclose(lin.table['B44_visc'], 2e7 + 0.02 * crit, rtol=1e-12)
    assert lin.viscous.B44q == 0 and [c[0] for c in lin.viscous.components] == ['linear',
                                                                              'linear_fraction_of_critical']
    # the components add
    both = build(quadratic=1e6, quadratic_from_fraction_of_critical={'fraction': 0.1, 'roll_amplitude_deg': 10})
    assert both.viscous.B44q == pytest.approx(1e9 + q)


def test_ikeda_block_is_the_harmonic_linearization_of_the_strip_modules_eddy_making(vessel):
    from rollyaw_ros.core.viscous_estimates import ikeda
    from rollyaw_ros.io.hull_file import load_hull
    v = build(ikeda_hull='../hulls/lewis_symmetric_150m.yaml')
    hull = load_hull(HULLS / 'lewis_symmetric_150m.yaml')
    for phi in (0.05, 0.3):
        _, parts = ikeda(hull, v.omega, v.rho, phi, v.zg)
        np.testing.assert_allclose(HARMONIC_FACTOR * v.omega * phi * v.viscous.B44q, parts['eddy'], rtol=1e-9)
        np.testing.assert_allclose(v.table['B44_visc'], parts['friction'], rtol=1e-12)   # friction: no phi_a
    # the Lewis hull displaces more than the paper's vessel (block coefficient 0.74 vs 0.63): warned
    assert any('displaces' in w for w in v.warnings)
    # Ikeda's naked-hull eddy making is small for this hull: ~0.3 % of critical at 10 deg (docs/seas.md)
    wn = roll_natural_frequency(v)
    crit = 2 * math.sqrt(v.C44 * float(v.coefficients(np.atleast_1d(wn)).m44[0]))
    assert 0.002 < HARMONIC_FACTOR * wn * math.radians(10) * v.viscous.B44q / crit < 0.005


@pytest.mark.parametrize('block, match', [
    ({}, 'give at least one of'),
    ({'source': 'x'}, 'give at least one of'),
    ({'quadratic': -1}, 'must be >= 0'),
    ({'quadratic': 'a'}, 'expected a number'),
    ({'cubic': 1}, 'unknown key'),
    ({'linear_fraction_of_critical': 1.0}, 'must be < 1'),
    ({'quadratic_from_fraction_of_critical': {'fraction': 0.1}}, 'missing required'),
    ({'quadratic_from_fraction_of_critical': {'fraction': 0.1, 'roll_amplitude_deg': 0}}, 'must be > 0'),
    ({'ikeda_hull': 'no_such_hull.yaml'}, 'ikeda_hull'),
])
def test_block_errors_name_the_field(block, match):
    doc = paper_doc()
    doc['viscous_roll_damping'] = block
    with pytest.raises(VesselError, match=match) as err:
        vessel_from_dict(doc, source='test.yaml', base_dir=VESSELS)
    assert 'test.yaml' in str(err.value)


def test_round_trip_keeps_the_quadratic_and_the_linear_parts(tmp_path):
    v = build(quadratic=2e6, linear_fraction_of_critical=0.01, source='a test estimate')
    back = load_vessel(write_vessel(v, tmp_path / 'v.yaml'))
    assert back.viscous.B44q == pytest.approx(v.viscous.B44q, rel=1e-12)
    np.testing.assert_allclose(back.table['B44_visc'], v.table['B44_visc'], rtol=1e-9)
    assert 'a test estimate' in back.viscous.source
    w = np.linspace(0.3, 1.2, 7)
    for sea in (RegularWave(0.7, 0.8), SpectralSea(3.0, 9.0)):
        assert equivalent_vessel(back, sea)[1].B44_eq == pytest.approx(equivalent_vessel(v, sea)[1].B44_eq,
                                                                       rel=1e-8)
    np.testing.assert_allclose(np.abs(coupled_rao(back.coefficients(w))[0]),
                               np.abs(coupled_rao(v.coefficients(w))[0]), rtol=1e-8)


@pytest.mark.parametrize('omega', [0.35, 0.5, 0.64, 0.7, 0.74, 0.9, 1.2])
@pytest.mark.parametrize('amplitude', [0.05, 0.5, 1.0, 3.0])
def test_harmonic_fixed_point_solves_its_equation(viscous, omega, amplitude):
    eq, info = equivalent_vessel(viscous, RegularWave(omega, amplitude))
    z4 = abs(complex(coupled_rao(eq.coefficients(np.atleast_1d(omega)))[0][0]))
    assert info.kind == 'harmonic' and info.converged and info.roots == 1
    assert 1 <= info.iterations <= 20
    assert info.value == pytest.approx(amplitude * z4, rel=1e-9)               # X4a = D |Z4c(B44 + dB44)|
    assert info.B44_eq == pytest.approx(HARMONIC_FACTOR * omega * info.value * viscous.viscous.B44q, rel=1e-12)
    assert info.bracket[0] <= info.value <= info.bracket[1]
    assert info.value <= info.linear_value                       # damping only lowers the response here
    np.testing.assert_allclose(eq.table['B44_visc'], viscous.table['B44_visc'] + info.B44_eq)
    assert eq.viscous is None and eq.linearized is info
    assert equivalent_vessel(eq, RegularWave(omega, amplitude))[0] is eq          # idempotent


def _true_quadratic_rhs(vessel, omega, amplitude, b44q):
    """The equations of motion at omega with the quadratic moment, written here from the matrices."""
    coef = vessel.coefficients(np.atleast_1d(omega))
    mass, damp, rest = (m[0] for m in coef.matrices())
    minv = np.linalg.inv(mass)
    force = amplitude * np.array([complex(coef.F4[0]), complex(coef.F6[0])])

    def rhs(t, y):
        x, v = y[[0, 2]], y[[1, 3]]
        q = np.array([b44q * abs(v[0]) * v[0], 0.0])
        acc = minv @ ((force * np.exp(1j * omega * t)).real - damp @ v - rest @ x - q)
        return [v[0], acc[0], v[1], acc[1]]
    return rhs


@pytest.mark.parametrize('omega', [0.5, 0.74, 1.0])
@pytest.mark.parametrize('amplitude', [0.5, 1.0])
def test_harmonic_linearization_equals_the_true_quadratic_time_domain_amplitude(viscous, omega, amplitude):
    """Done-when: the settled roll amplitude with TRUE quadratic damping equals the equivalent-linear RAO
    amplitude within 3 % (measured: within 1 %, docs/seas.md). The integration starts at rest at 0.74 rad/s
    and D = 1 m (45 periods), elsewhere at the linearization's state (25 periods: a shorter transient, the
    same attractor; the fit's residual shows it has settled).
    """
    from rollyaw_ros.analysis.model_simulation import SeaSimulator
    from rollyaw_ros.core.groups import group_model
    eq, info = equivalent_vessel(viscous, RegularWave(omega, amplitude))
    z_eq = abs(complex(coupled_rao(eq.coefficients(np.atleast_1d(omega)))[0][0])) * amplitude
    period = 2 * math.pi / omega
    rhs = _true_quadratic_rhs(viscous, omega, amplitude, viscous.viscous.B44q)
    from_rest = omega == 0.74 and amplitude == 1.0
    y0 = np.zeros(4) if from_rest else SeaSimulator.steady_state(group_model(eq, omega, case='full'), amplitude)
    end = (45 if from_rest else 25) * period
    sol = solve_ivp(rhs, (0, end), y0, method='DOP853', rtol=1e-9, atol=1e-12, dense_output=True)
    t = np.linspace(end - 8 * period, end, 1601)
    roll, resid = fit_harmonic(t, sol.sol(t)[0], omega)
    assert abs(roll) == pytest.approx(z_eq, rel=0.03)
    assert resid < 0.02 * abs(roll)                     # the settled roll is (nearly) one harmonic
    # and the core's FrozenShip is the same equation
    ship = FrozenShip(viscous, omega)
    y = np.array([0.1, -0.02, 0.03, 0.004])
    u = (amplitude * ship.F * np.exp(1j * 0.3)).real
    rhs_t = 0.3 / omega
    np.testing.assert_allclose(ship.derivative(y, u), rhs(rhs_t, y), rtol=1e-12)


def test_stochastic_fixed_point_solves_its_equation_batched(viscous):
    grid = SpectralGrid.over(viscous)
    seas = [SpectralSea(h, t, g) for h, t, g in ((0.5, 6.0, 1.0), (2.0, 8.5, 3.3), (4.0, 8.5, 3.3), (8.0, 12.0, 2.0))]
    pairs = equivalent_vessels(viscous, seas, grid)
    for sea, (eq, info) in zip(seas, pairs):
        z4 = coupled_rao(eq.coefficients(grid.omega))[0]
        sigma_v = math.sqrt(np.trapezoid(grid.omega ** 2 * np.abs(z4) ** 2 * sea.spectrum(grid.omega), grid.omega))
        assert info.kind == 'stochastic' and info.converged and 1 <= info.iterations <= 20
        assert info.value == pytest.approx(sigma_v, rel=1e-8)
        assert info.B44_eq == pytest.approx(STOCHASTIC_FACTOR * sigma_v * viscous.viscous.B44q, rel=1e-8)
        single = equivalent_vessel(viscous, sea, grid)[1]
        assert single.B44_eq == pytest.approx(info.B44_eq, rel=1e-9)
    # a bigger sea needs more damping
    assert np.all(np.diff([info.B44_eq for _, info in pairs[1:3]]) > 0)


def test_the_equivalent_vessel_feeds_rao_natural_frequencies_and_groups(viscous):
    eq, info = equivalent_vessel(viscous, SpectralSea(4.0, 8.5))
    lin = dataclasses.replace(viscous, viscous=None)
    c_eq, c_lin = eq.table_coefficients(), lin.table_coefficients()
    np.testing.assert_allclose(c_eq.B44 - c_lin.B44, info.B44_eq)
    n_eq, n_lin = natural_frequencies(c_eq), natural_frequencies(c_lin)
    np.testing.assert_allclose(n_eq.wn, n_lin.wn)                   # undamped: unchanged
    assert np.all(n_eq.wnR > n_lin.wnR)                             # Eq. (28) has B44 B66
    labels_eq, _ = classify(normalize(c_eq), 0.1)
    labels_lin, _ = classify(normalize(c_lin), 0.1)
    assert labels_eq != labels_lin                                  # b44 now above Case B's 0.1 everywhere
    assert np.all(normalize(c_eq).b44 > 0.1)
    # the paper's indefinite damping matrix at 0.70 rad/s is no longer indefinite at this sea
    assert any('indefinite' in w for w in viscous.warnings)
    assert not any('indefinite' in w for w in eq.warnings)


def test_illinois_and_the_root_scan():
    x, its, conv = illinois(lambda p: np.cos(p) - p, np.array([0.0]), np.array([1.0]),
                            np.array([1.0]), np.array([math.cos(1) - 1]))
    assert x[0] == pytest.approx(0.7390851332151607, rel=1e-12) and conv[0] and its[0] < 15
    # h with three fixed points (0.2, 0.5, 1.5): the largest is taken and all three are counted
    roots = np.array([0.2, 0.5, 1.5])

    def h(p):
        p = np.asarray(p, dtype=float)
        return p + 0.3 * np.prod([r - p for r in roots], axis=0) * np.exp(-p)
    out = solve_fixed_points(h, h(np.zeros(1)), x_max=np.array([3.0]))
    assert out['x'][0] == pytest.approx(1.5, rel=1e-9) and out['roots'][0] == 3 and out['converged'][0]
    # the scan in one call of a broadcasting h: the same numbers, every output, to the bit
    once = solve_fixed_points(h, h(np.zeros(1)), x_max=np.array([3.0]), scan_at_once=True)
    assert once.keys() == out.keys() and all(np.array_equal(once[k], out[k]) for k in out)


def test_the_filter_takes_the_equivalent_vessel(viscous):
    """The filter's model at a sea state is the group model of the equivalent vessel (no filter change)."""
    from rollyaw_ros.core.groups import group_model
    from rollyaw_ros.estimation.group_filter import GroupFilter
    eq, info = equivalent_vessel(viscous, RegularWave(0.74, 0.5))
    kf = GroupFilter(eq, RegularWave(0.74, 0.5), case='full')
    c = eq.coefficients(np.atleast_1d(0.74))
    assert kf.model.coefficients['b44'] == pytest.approx(float(c.B44[0] / c.m44[0]), rel=1e-12)
    assert kf.model.coefficients['b44'] > group_model(viscous, 0.74, case='full').coefficients['b44']
    assert kf.model.stability == 'marginal' and kf.model.growth_rate < 0      # yaw's free integrator only
