"""The application core's work per input (issue 26, item 4): what runs at the IMU and update rates, counted, not
timed (speed is measured in bench/bench_node.py and bench/bench_spectral.py). A measured wave frequency is never a
round number: held, it must not rebuild the filter at every tick, and the filter must run exactly as on the same
wave given at the model's rounding.
"""
import math

import numpy as np

from rollyaw_ros.app import parameters as P
from rollyaw_ros.app.rollyaw_core import RollYawCore
from rollyaw_ros.estimation.spectral_filter import SpectralFilter

OMEGA = 0.4123456789123456          # rad/s, as a wave sensor gives it (more digits than the model's 1e-9 key)


def _core():
    values = P.defaults()
    reasons, vessel = P.check(values)
    assert not reasons
    return RollYawCore(values, vessel, worker='inline')


def _run(omega, seconds=20.0, seed=5):
    """Feed a regular wave ``omega`` rad/s, 0.5 m once a second, IMU 100 Hz, ticks 20 Hz; the states at each tick."""
    core = _core()
    rng = np.random.default_rng(seed)
    states = []
    for k in range(int(seconds * 100)):
        t = k / 100.0
        if k % 100 == 0:
            core.on_wave('frequency', t, omega)
            core.on_wave('amplitude', t, 0.5)
        core.on_imu_angles(t, 0.05 * math.sin(OMEGA * t) + 0.005 * rng.standard_normal(),
                           0.3 + 0.02 * math.cos(OMEGA * t) + 0.005 * rng.standard_normal())
        if k % 5 == 0:
            out = core.tick(t)
            if out is not None:
                states.append(np.array([float(v) for v in list(out[0])[:4]]))
        core.drain()
    return core, np.array(states)


def test_a_held_measured_frequency_does_not_rebuild_the_filter_at_each_tick(monkeypatch):
    switches = []
    original = SpectralFilter.set_sea
    monkeypatch.setattr(SpectralFilter, 'set_sea', lambda self, *a, **k: (switches.append(1), original(self, *a,
                                                                                                          **k))[1])
    core, states = _run(OMEGA, seconds=10.0)
    assert len(states) > 150
    # The same wave every second: the filter started on it, and no tick since switched its sea (before the fix:
    # one switch per tick, 20 Hz, each a new bank and the frequency tracking and noise adaptation undone).
    assert switches == []
    assert core.runner.estimator.filter.t > 9.0


def test_a_measured_frequency_runs_the_filter_as_its_rounded_value():
    # The model takes the wave at its cache key (1e-9 rad/s): the filter must run the same, sample for sample, on
    # the raw sensor value and on that key (it did not when each tick re-installed the bank from the raw value).
    _, raw = _run(OMEGA)
    _, key = _run(round(OMEGA, 9))
    assert raw.shape == key.shape and len(raw) > 300
    assert np.array_equal(raw, key)


def test_a_new_frequency_still_switches_the_filter():
    core = _core()
    for k, omega in enumerate((OMEGA, OMEGA, OMEGA * 1.01)):
        core.on_wave('frequency', float(k), omega)
        core.on_wave('amplitude', float(k), 0.5)
        core.tick(float(k) + 0.5)
        if k == 1:
            held = core.runner.estimator.filter.bank
    assert core.runner.estimator.filter.bank is not held
    assert core.runner.estimator.filter.sea.omega == round(OMEGA * 1.01, 9)


def test_the_equivalent_vessel_reuses_the_interpolants_of_its_unchanged_columns():
    import dataclasses

    from rollyaw_ros.core.damping import equivalent_vessel
    from rollyaw_ros.core.seastate import RegularWave
    from rollyaw_ros.io.vessel_file import node_vessel

    base = node_vessel()
    w = np.linspace(*base.omega_range, 301)
    base.coefficients(w)                                  # the base vessel's interpolants are built
    eq, info = equivalent_vessel(base, RegularWave(0.42, 0.5))
    assert info.B44_eq > 0
    got = eq.coefficients(w)
    shared = eq.interpolants()
    assert shared['A44'] is base.interpolants()['A44'] and shared['F4_arg'] is base.interpolants()['F4_arg']
    assert shared['B44_visc'] is not base.interpolants()['B44_visc']       # the replaced column: its own
    fresh = dataclasses.replace(eq)                        # the same tables, nothing shared: built from scratch
    assert fresh._interp is None and fresh._interp_shared is None
    want = fresh.coefficients(w)
    for name in ('A44', 'A46', 'A66', 'B44', 'B46', 'B66', 'B44_visc', 'F4', 'F6'):
        assert np.array_equal(getattr(got, name), getattr(want, name)), name
    np.testing.assert_allclose(got.B44_visc - base.coefficients(w).B44_visc, info.B44_eq, rtol=1e-9)
    # a vessel with another table column replaced takes nothing of that column
    other = dataclasses.replace(base, table=dict(base.table, A44=base.table['A44'] * 2.0))
    other.share_interpolants(base, changed=())
    assert 'A44' not in other._interp_shared and 'B44' in other._interp_shared
    np.testing.assert_allclose(other.coefficients(w).A44, 2.0 * base.coefficients(w).A44, rtol=1e-12)


def test_the_blockwise_prediction_equals_the_dense_product(monkeypatch):
    from rollyaw_ros.core.seastate import SpectralSea
    from rollyaw_ros.estimation import spectral_filter as sf
    from rollyaw_ros.io.vessel_file import node_vessel

    vessel = node_vessel()
    runs = {}
    for dense_max in (10 ** 6, 0):                       # every bank dense, then every bank by 2x2 blocks
        monkeypatch.setattr(sf, 'DENSE_MAX', dense_max)
        f = sf.SpectralFilter(vessel, SpectralSea(2.0, 2 * math.pi / 0.42))
        assert f.x.size == 63
        rng = np.random.default_rng(11)
        phi, q, blocks = (a.copy() for a in f._fill_rotations(0.37))     # (the work arrays are reused)
        p0 = f.P
        f._propagate(phi, q, blocks)
        one = f.P
        f._P = p0
        out = []
        for k in range(1500):                            # the filter's own run: adaptation, frequency tracking
            f.predict(0.01 if k % 7 else 0.05)
            f.update(0.05 * math.sin(0.42 * k / 100) + 0.005 * rng.standard_normal(), 0.3 + 0.005
                     * rng.standard_normal())
            out.append(f.x)
        runs[dense_max] = (p0, phi, q, one, np.array(out), f.P)
    p0, phi, q, one, xs, p_end = runs[0]
    want = phi @ p0 @ phi.T + q                            # Phi P Phi' + Q by the definition
    np.testing.assert_allclose(one, want, rtol=0, atol=1e-14 * np.abs(want).max())
    np.testing.assert_allclose(xs, runs[10 ** 6][4], rtol=0, atol=1e-12)
    np.testing.assert_allclose(p_end, runs[10 ** 6][5], rtol=0, atol=1e-12 * np.abs(p_end).max())


def test_the_transfer_model_gives_coupled_rao_bit_for_bit():
    import dataclasses

    from rollyaw_ros.core.rao import coupled_rao
    from rollyaw_ros.identification.transfer import TransferModel
    from rollyaw_ros.io.vessel_file import node_vessel

    vessel = node_vessel()
    omega = np.linspace(0.3, 0.8, 41)
    b_ref = 2.0e7
    offsets, weights = np.arange(-3, 4, dtype=float), np.array([0.05, 0.1, 0.2, 0.3, 0.2, 0.1, 0.05])
    for model in (TransferModel(vessel, omega, b_ref),
                  TransferModel(vessel, omega, b_ref, (offsets, weights), 0.004, lambda w: np.exp(-(w - 0.5) ** 2))):
        for f, zeta in ((1.0, 0.0), (0.83, 0.07), (1.21, -0.02)):
            c = dataclasses.replace(model.coef, C44=vessel.C44 * f, B44=model.coef.B44 + zeta * b_ref)
            want = coupled_rao(c)
            got = model.rao(f, zeta)
            assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
        assert np.all(np.isfinite(model(0.9, 0.05)))


def test_transfer_model_derivatives_are_the_central_differences():
    """The transfer fit's analytic Jacobian (TransferModel.derivatives, with respect to log GM factor and the
    added damping) equals central differences of the model itself, point ratio and window-smoothed.
    """
    import math

    from rollyaw_ros.identification.transfer import TransferModel
    from rollyaw_ros.io.vessel_file import node_vessel

    vessel = node_vessel()
    omega = np.linspace(0.45, 0.85, 17)
    offsets, weights = np.arange(-3, 4, dtype=float), np.array([0.05, 0.1, 0.2, 0.3, 0.2, 0.1, 0.05])
    for model in (TransferModel(vessel, omega, 2.0e7),
                  TransferModel(vessel, omega, 2.0e7, (offsets, weights), 0.004, lambda w: np.exp(-(w - 0.6) ** 2))):
        for f, zeta in ((1.0, 0.0), (0.8, 0.07), (1.2, 0.3)):
            r, d_logf, d_zeta = model.derivatives(f, zeta)
            np.testing.assert_allclose(r, model(f, zeta), rtol=1e-12)
            h = 1e-6
            num_f = (model(f * math.exp(h), zeta) - model(f * math.exp(-h), zeta)) / (2 * h)
            num_z = (model(f, zeta + h) - model(f, zeta - h)) / (2 * h)
            assert np.max(np.abs(d_logf - num_f)) <= 1e-6 * np.max(np.abs(num_f))
            assert np.max(np.abs(d_zeta - num_z)) <= 1e-6 * np.max(np.abs(num_z))
