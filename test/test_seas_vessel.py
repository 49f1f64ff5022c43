"""The node's default vessel (the paper's data plus a viscous roll damping block) and the demo's truth
simulators: the paper's numbers are untouched, and the predicted and simulated roll is physical.
"""
import dataclasses
import math

import numpy as np
import pytest

from rollyaw_ros.analysis.model_simulation import FrozenShip, IrregularSeaSimulator, SeaSimulator
from rollyaw_ros.core.damping import equivalent_vessel
from rollyaw_ros.core.rao import coupled_rao
from rollyaw_ros.core.seastate import RegularWave, SpectralSea
from rollyaw_ros.core.statistics import response_statistics
from rollyaw_ros.core.timedomain import fit_harmonic
from rollyaw_ros.core.vessel import ViscousRollDamping
from rollyaw_ros.io.vessel_file import DEFAULT_VESSEL_FILE, NODE_VESSEL_FILE, load_vessel, resolve_vessel_path


@pytest.fixture(scope='module')
def viscous():
    return load_vessel(resolve_vessel_path(NODE_VESSEL_FILE))


def test_the_cli_default_is_still_the_papers_data_and_the_node_file_only_adds_the_block(vessel, viscous):
    assert DEFAULT_VESSEL_FILE == 'baghfalaki2012_150m.yaml' and vessel.viscous is None
    assert viscous.viscous is not None and viscous.viscous.B44q > 0
    for f in dataclasses.fields(vessel):
        if f.name in ('name', 'source', 'viscous', '_interp', '_stacked'):      # the caches: built on first use
            continue
        a, b = getattr(vessel, f.name), getattr(viscous, f.name)
        if isinstance(a, dict):
            assert a.keys() == b.keys()
            for k in a:
                np.testing.assert_array_equal(a[k], b[k], err_msg=k)
        elif isinstance(a, np.ndarray):
            np.testing.assert_array_equal(a, b, err_msg=f.name)
        else:
            assert a == b, f.name
    # without a sea state (the linear table only) the two give the same RAO, to the last bit
    w = np.linspace(0.3, 1.2, 91)
    for za, zb in zip(coupled_rao(vessel.coefficients(w)), coupled_rao(viscous.coefficients(w))):
        np.testing.assert_array_equal(za, zb)


def test_the_block_is_what_its_comment_says(viscous):
    """0.10 of critical at 10 deg at the uncoupled roll natural frequency: 2.31e9 N m s^2."""
    assert viscous.viscous.B44q == pytest.approx(2.31e9, rel=1e-3)
    assert 'Engineering estimate' in viscous.viscous.source


def test_predicted_regular_wave_roll_is_physical_for_wave_amplitudes_up_to_1_m(vessel, viscous):
    """Done-when: tens of degrees at most for D <= 1 m (paper data alone: thousands of degrees)."""
    grid = np.linspace(*viscous.omega_range, 181)
    worst = {}
    for d in (0.25, 0.5, 1.0):
        amp = [equivalent_vessel(viscous, RegularWave(w, d))[1].value for w in grid]
        worst[d] = max(amp)
        assert math.degrees(worst[d]) < 30.0
    assert worst[0.25] < worst[0.5] < worst[1.0]
    assert math.degrees(worst[1.0]) == pytest.approx(26.7, abs=0.5)          # docs/seas.md
    paper = np.abs(coupled_rao(vessel.coefficients(grid))[0]).max() * 0.5
    assert math.degrees(paper) > 1000


def test_simulated_ship_with_quadratic_damping_settles_on_the_predicted_amplitude(viscous):
    """The demo's regular-wave truth held at the worst frequency from rest: bounded and on the prediction."""
    omega, d, dt = 0.69, 1.0, 0.05
    sim = SeaSimulator(viscous)
    assert sim.nonlinear
    x = np.array([sim.step(omega, d, dt)[0] for _ in range(int(400 / dt))])
    t = dt * np.arange(1, x.size + 1)
    assert math.degrees(np.max(np.abs(x))) < 30.0
    tail = t > 300
    roll, _ = fit_harmonic(t[tail], x[tail], omega)
    assert abs(roll) == pytest.approx(equivalent_vessel(viscous, RegularWave(omega, d))[1].value, rel=0.03)
    # started at sea it is there at once
    sim.start(0.74, 0.5)
    first = np.array([sim.step(0.74, 0.5, dt)[0] for _ in range(200)])
    assert np.max(np.abs(first)) == pytest.approx(equivalent_vessel(viscous, RegularWave(0.74, 0.5))[1].value,
                                                  rel=0.03)


def test_irregular_simulator_is_the_superposition_without_quadratic_damping(vessel):
    sea = SpectralSea(2.0, 8.5)
    sim = IrregularSeaSimulator(vessel, sea, n_components=120, seed=1)
    assert sim.omega.size == 120 and np.all(np.diff(sim.omega) > 0) and sim._ship is None
    lo, hi = vessel.omega_range
    assert sim.omega.min() >= lo and sim.omega.max() <= hi
    # each component through the coupled RAO at its own frequency
    z4 = coupled_rao(vessel.coefficients(sim.omega))[0]
    for _ in range(7):
        x = sim.step(0.37)
    expected = np.sum(sim.amplitude * np.abs(z4) * np.cos(sim.omega * sim.t + sim.phase + np.angle(z4)))
    assert x[0] == pytest.approx(expected, rel=1e-10)
    assert sim.outside_fraction == pytest.approx(0.108, abs=2e-3)
    with pytest.raises(ValueError, match='at least 100'):
        IrregularSeaSimulator(vessel, sea, n_components=50)


def test_irregular_simulator_solves_the_nonlinear_equation_exactly_for_constant_coefficients(viscous):
    c = viscous.coefficients(np.atleast_1d(0.8))
    table = {k: np.full(viscous.omega.size, float(getattr(c, k)[0])) for k in ('A44', 'A46', 'A66', 'B46', 'B66')}
    table.update(omega=viscous.omega, B44=np.full(viscous.omega.size, float(c.B44[0])),
                 B44_visc=np.zeros(viscous.omega.size))
    cv = dataclasses.replace(viscous, table=table, viscous=ViscousRollDamping(B44q=2.31e9))
    sea = SpectralSea(4.0, 8.5)
    sim = IrregularSeaSimulator(cv, sea, n_components=100, seed=3)
    ship = FrozenShip(cv, 0.8)
    g = np.stack([cv.coefficients(sim.omega).F4, cv.coefficients(sim.omega).F6]) * sim.amplitude * np.exp(
        1j * sim.phase)

    def u(t):
        return (g * np.exp(1j * sim.omega * t)).sum(axis=1).real
    y, t, dt = sim.linear_state(0.0).copy(), 0.0, 0.05
    worst, big = 0.0, 0.0
    for _ in range(3000):
        y = ship.rk4(y, dt, u(t), u(t + dt / 2), u(t + dt))
        t += dt
        x = sim.step(dt)
        worst, big = max(worst, abs(x[0] - y[0])), max(big, abs(y[0]))
    assert worst < 1e-6 * big
    assert np.max(np.abs(sim.d)) > 0.01 * big            # the nonlinear part is not negligible here


def test_irregular_simulator_on_the_default_vessel_is_physical_and_near_the_statistics(viscous):
    sea = SpectralSea(2.0, 8.5)
    sim = IrregularSeaSimulator(viscous, sea, n_components=200, seed=7)
    assert sim.omega_ref == pytest.approx(0.72, abs=0.03)
    x = np.array([sim.step(0.1)[0] for _ in range(8000)])[1000:]
    st = response_statistics(viscous, sea)
    assert math.degrees(np.max(np.abs(x))) < 45.0
    # stochastic linearization underestimates the variance of quadratically damped roll (docs/seas.md):
    # the simulated std is a few per cent to 15 % above it
    assert 0.9 < x.std() / st.roll_std < 1.25          # 12 seeds of 1100 s: 0.98-1.12, mean 1.07
