"""Issue 22: the two filters behind one interface (MotionFilter), the joint forecast covariance of roll, typed
sea states end to end, and the per-filter configurations (seeded, each test well under 5 s).
"""
import inspect
import math
from dataclasses import FrozenInstanceError, fields

import numpy as np
import pytest

from rollyaw_ros.app import parameters as P
from rollyaw_ros.app.inputs import InputCounters
from rollyaw_ros.app.runner import FilterRunner
from rollyaw_ros.core.errors import InputError
from rollyaw_ros.core.groups import group_model
from rollyaw_ros.core.seastate import RegularWave, SpectralSea, TabulatedSpectrum
from rollyaw_ros.estimation.estimator import FILTERS, Estimator, config_for
from rollyaw_ros.estimation.filter_config import (
    FilterConfigBase,
    GroupFilterConfig,
    SpectralFilterConfig,
    config_bounds,
)
from rollyaw_ros.estimation.group_filter import GroupFilter
from rollyaw_ros.estimation.group_state_space import ROLL
from rollyaw_ros.estimation.motion_filter import FilterState, MotionFilter
from rollyaw_ros.estimation.spectral_filter import SpectralFilter
from rollyaw_ros.estimation.waveband import build_bank, damped_rao

SIG = math.radians(0.5)
PROTOCOL_MEMBERS = sorted(n for n in vars(MotionFilter) if not n.startswith('_')) + ['kind']
PROTOCOL_METHODS = ('predict', 'update', 'forecast', 'forecast_covariance', 'state', 'reset', 'set_sea',
                    'set_config', 'finite')


def _filters(vessel):
    """Both filters, each with some state and covariance structure (updates on a rolling, yawing ship)."""
    out = [GroupFilter(vessel, RegularWave(0.9, 0.5)), SpectralFilter(vessel, SpectralSea(2.0, 8.0))]
    rng = np.random.default_rng(3)
    for f in out:
        for k in range(1, 120):
            f.predict(0.1)
            f.update(0.05 * math.sin(0.9 * 0.1 * k) + SIG * rng.standard_normal(), 0.3 + SIG * rng.standard_normal())
    return out


# ------------------------------------------------------------------------------------------ the interface

@pytest.mark.parametrize('cls', [GroupFilter, SpectralFilter])
def test_both_filters_implement_the_protocol(vessel, cls):
    f = cls(vessel, RegularWave(0.8, 0.5))
    assert isinstance(f, MotionFilter)
    assert 'set_sea' in PROTOCOL_MEMBERS and 'lockout_after' in PROTOCOL_MEMBERS and len(PROTOCOL_MEMBERS) >= 22
    for name in PROTOCOL_MEMBERS:
        assert hasattr(f, name), name
    for name in PROTOCOL_METHODS:          # the same parameters, in the same order, with the same defaults
        want = inspect.signature(getattr(MotionFilter, name)).parameters
        got = inspect.signature(getattr(cls, name)).parameters
        assert [(p.name, p.default) for p in got.values()] == [(p.name, p.default) for p in want.values()], name
    assert FILTERS[f.kind] is cls and cls.config_type.kind == f.kind and isinstance(f.config, cls.config_type)
    st = f.state()
    assert isinstance(st, FilterState) and len(tuple(st)) == 6 and tuple(st)[0] == st.roll
    with pytest.raises(FrozenInstanceError):
        st.roll = 1.0
    assert isinstance(f.lockout_after, int) and isinstance(f.ungated_after_lockout, int)
    assert f.finite() and f.gated_in_a_row == 0 and f.inflations == 0


def test_an_object_missing_a_member_is_not_a_motion_filter(vessel):
    class Partial:
        def __init__(self, inner):
            self._inner = inner

        def __getattr__(self, name):
            if name == 'forecast_covariance':
                raise AttributeError(name)
            return getattr(self._inner, name)
    f = GroupFilter(vessel, RegularWave(0.8, 0.5))
    assert isinstance(f, MotionFilter) and not isinstance(Partial(f), MotionFilter)


class ProtocolOnly:
    """A view of a filter that exposes the MotionFilter members and nothing else."""

    def __init__(self, inner):
        object.__setattr__(self, '_inner', inner)

    def __getattr__(self, name):
        if name not in PROTOCOL_MEMBERS:
            raise AttributeError(f'{name} is not part of the MotionFilter protocol')
        return getattr(self._inner, name)


@pytest.mark.parametrize('kind', ['spectral', 'group'])
def test_the_estimator_uses_only_the_interface(vessel, kind):
    """The same event stream (a roll step that locks the gate out, so the divergence policy acts) through an
    Estimator whose filter is seen only through the protocol gives exactly the same numbers.
    """
    sea = RegularWave(0.4, 0.5)
    plain = Estimator(vessel, sea, 'C', None, None, 0.0, kind=kind)
    viewed = Estimator(vessel, sea, 'C', None, None, 0.0, kind=kind)
    viewed.filter = ProtocolOnly(viewed.filter)
    rng = np.random.default_rng(5)
    for k in range(1, 400):
        t = 0.05 * k
        roll = (0.3 if k > 200 else 0.0) + 0.01 * math.sin(0.4 * t) + SIG * rng.standard_normal()
        yaw = 0.2 + SIG * rng.standard_normal()
        assert plain.measure(t, roll, yaw) == viewed.measure(t, roll, yaw)
    assert plain.lockouts + plain.inflations > 0                    # the policy was exercised
    assert (plain.lockouts, plain.resets, plain.inflations) == (viewed.lockouts, viewed.resets, viewed.inflations)
    assert tuple(plain.state()) == tuple(viewed.state())
    for a, b in zip(plain.forecast(1.0, 10), viewed.forecast(1.0, 10)):
        np.testing.assert_array_equal(a, b)


def test_divergence_numbers_come_from_the_filter(vessel):
    g, s = GroupFilter(vessel, RegularWave(0.4, 0.5)), SpectralFilter(vessel, RegularWave(0.4, 0.5))
    assert (g.lockout_after, g.ungated_after_lockout, g.max_roll_estimate) == (10, 9, None)
    assert (s.lockout_after, s.ungated_after_lockout, s.max_roll_estimate) == (50, 0, 0.5 * math.pi)
    # the spectral filter's reset_after is its lock-out: after it, no ungated updates (the group filter's 9)
    cfg = SpectralFilterConfig(inflate_after=1000, reset_after=3)
    est = Estimator(vessel, RegularWave(0.4, 0.5), 'C', None, cfg, 0.0)
    assert est.kind == 'spectral' and est.lockout_after == 3
    for k in range(1, 60):
        est.measure(0.05 * k, 0.0, 0.0)
    assert [est.measure(3.0 + 0.05 * k, 0.5, 0.0) for k in range(3)] == [False, False, True]
    assert est.lockouts == 1 and est.ungated_left == 0 and est.gated_in_a_row == 0 and est.inflations == 0


# ------------------------------------------------------------------------------------------ joint forecast

HORIZONS = np.array([0.5, 2.0, 5.0, 9.5, 15.0])


def _roll_row(f):
    if isinstance(f, GroupFilter):
        row = np.zeros(f.x.size)
        row[ROLL] = 1.0
        return row
    return f._H[0].copy()


def _sqrt_psd(m):
    lam, vec = np.linalg.eigh(0.5 * (m + m.T))
    return vec * np.sqrt(np.maximum(lam, 0.0))


def test_joint_forecast_matches_the_diagonal_and_the_direct_transitions(vessel):
    """Mean and diagonal = forecast(); every element = e' Phi(h_i) P Phi(h_j)' e + e' Q(h_i) Phi(h_j - h_i)' e
    computed from the filter's own transition matrices at each horizon (h_i <= h_j), in any horizon order.
    """
    h = np.array([3.0, 0.0, 7.25, 1.0, 12.0, 3.0])             # unsorted, a duplicate, a zero
    for f in _filters(vessel):
        mean, cov = f.forecast_covariance(h)
        fc = f.forecast(h)
        np.testing.assert_allclose(mean, fc.roll_rad, rtol=1e-10, atol=1e-14)
        np.testing.assert_allclose(np.diag(cov), fc.roll_var, rtol=1e-9)
        x, p, e = f.x, f.P, _roll_row(f)
        for i in range(h.size):
            for j in range(h.size):
                lo, hi = sorted((h[i], h[j]))
                phi_lo, q_lo = f.transition(lo) if lo > 0 else (np.eye(x.size), np.zeros_like(p))
                phi_hi = f.transition(hi)[0] if hi > 0 else np.eye(x.size)
                phi_d = f.transition(hi - lo)[0] if hi > lo else np.eye(x.size)
                want = e @ phi_lo @ p @ phi_hi.T @ e + e @ q_lo @ phi_d.T @ e
                assert cov[i, j] == pytest.approx(want, rel=1e-8, abs=1e-16), (f.kind, i, j)
        assert np.allclose(cov, cov.T) and np.all(np.linalg.eigvalsh(cov) > -1e-12 * np.abs(cov).max())
        assert f.forecast_covariance([])[1].shape == (0, 0)
        with pytest.raises(ValueError, match='horizons'):
            f.forecast_covariance([-1.0])


def test_joint_forecast_covariance_against_a_monte_carlo_of_the_filters_own_model(vessel):
    """Sample the state from N(x, P) and propagate it with the filter's own (Phi, Q) over 0.5 s steps: the
    sample mean and covariance of roll at the horizons agree with forecast_covariance within 4.5 standard
    errors. The test can tell: the cross terms are resolved (many exceed 10 standard errors), and the same
    answer with the process noise left off the cross terms (G P G' plus the noise on the diagonal only) is
    refused.
    """
    rng = np.random.default_rng(11)
    n_samples, dt = 12000, 0.5
    steps = np.round(HORIZONS / dt).astype(int)
    for f in _filters(vessel):
        mean, cov = f.forecast_covariance(HORIZONS)
        phi, q = f.transition(dt)
        lq, e = _sqrt_psd(q), _roll_row(f)
        xs = f.x + rng.standard_normal((n_samples, f.x.size)) @ _sqrt_psd(f.P).T
        rolls = np.empty((n_samples, HORIZONS.size))
        k = 0
        for step in range(1, steps.max() + 1):
            xs = xs @ phi.T + rng.standard_normal((n_samples, f.x.size)) @ lq.T
            if step in steps:
                rolls[:, k] = xs @ e
                k += 1
        s_mean, s_cov = rolls.mean(axis=0), np.cov(rolls, rowvar=False)
        sd = np.sqrt(np.diag(cov))
        assert np.all(np.abs(s_mean - mean) < 4.5 * sd / math.sqrt(n_samples)), f.kind
        se = np.sqrt((np.outer(np.diag(cov), np.diag(cov)) + cov ** 2) / n_samples)
        assert np.all(np.abs(s_cov - cov) < 4.5 * se), (f.kind, np.max(np.abs(s_cov - cov) / se))
        off = ~np.eye(HORIZONS.size, dtype=bool)
        assert np.sum(np.abs(cov[off]) > 10 * se[off]) >= 6, f.kind
        g = np.array([e @ f.transition(h)[0] for h in HORIZONS])
        unshared = g @ f.P @ g.T + np.diag(np.diag(cov) - np.diag(g @ f.P @ g.T))
        assert np.max(np.abs(s_cov - unshared) / se) > 10.0, f.kind


# ------------------------------------------------------------------------------------------ typed seas

def _bimodal(omega_max=2.0):
    """Swell (Hs 1 m, peak 0.45 rad/s, gamma 5) plus wind sea (Hs 2 m, peak 1.05 rad/s), tabulated."""
    w = np.linspace(0.2, omega_max, 901)
    s = SpectralSea(1.0, 2 * math.pi / 0.45, 5.0).spectrum(w) + SpectralSea(2.0, 2 * math.pi / 1.05).spectrum(w)
    return TabulatedSpectrum(w, s, name='bimodal')


def _cell_variances(vessel, cfg, sea, bank):
    """The response variance inside each spectral cell, integrated independently on a fine grid."""
    g = np.linspace(*vessel.omega_range, 40001)
    dens = np.abs(damped_rao(vessel, g, cfg.free_mode_damping)[0]) ** 2 * sea.spectrum(g)
    k = bank.free
    out = []
    for lo, hi in zip(bank.lo[:k], bank.hi[:k]):
        m = (g >= lo) & (g <= hi)
        out.append(np.trapezoid(dens[m], g[m]))
    return np.array(out)


def test_a_bimodal_tabulated_spectrum_gets_components_on_its_own_shape(vessel):
    cfg, sea = SpectralFilterConfig(), _bimodal()
    bank = build_bank(vessel, cfg, sea)
    k = bank.free
    assert bank.kind == 'spectral' and k == cfg.components
    w = bank.omega[:k]
    assert np.min(np.abs(w - 0.45)) < 0.02 and np.min(np.abs(w - 1.05)) < 0.02     # near both peaks
    np.testing.assert_allclose(bank.variance[:k], _cell_variances(vessel, cfg, sea, bank), rtol=5e-3)
    # What the filter ran on before: a JONSWAP with the tabulated Hs and Tp, one peak, no swell at all
    old = build_bank(vessel, cfg, SpectralSea(sea.hs, sea.tp))
    assert np.min(np.abs(old.omega[:k] - 0.45)) > 0.15
    assert np.max(np.abs(old.variance[:k] / _cell_variances(vessel, cfg, sea, old) - 1.0)) > 0.5
    # the filter itself runs on it, and its sea is the spectrum itself (no JONSWAP on the way)
    f = SpectralFilter(vessel, sea)
    assert f.sea is sea and np.array_equal(f.bank.omega, bank.omega) and (f.hs, f.tp) == (sea.hs, sea.tp)


def test_a_jonswap_and_the_same_spectrum_tabulated_give_the_same_bank(vessel):
    cfg, sea = SpectralFilterConfig(), SpectralSea(2.0, 8.0, 2.0)
    w = np.linspace(0.1, 3.0, 2901)
    a, b = build_bank(vessel, cfg, sea), build_bank(vessel, cfg, TabulatedSpectrum(w, sea.spectrum(w)))
    assert a.kind == b.kind == 'spectral' and a.size == b.size
    for name, rtol in (('omega', 1e-4), ('variance', 2e-3), ('beta', 2e-3), ('lo', 1e-4), ('hi', 1e-4)):
        np.testing.assert_allclose(getattr(b, name), getattr(a, name), rtol=rtol, err_msg=name)
    np.testing.assert_array_equal(a.ratio[-1], b.ratio[-1])


def test_calm_and_out_of_table_spectral_seas_are_a_calm_regular_bank(vessel):
    cfg = SpectralFilterConfig()
    calm = build_bank(vessel, cfg, SpectralSea(0.0, 8.0))
    assert calm.kind == 'regular' and calm.omega[0] == pytest.approx(2 * math.pi / 8.0)
    assert calm.variance[0] == cfg.variance_floor
    outside = TabulatedSpectrum([1.5, 1.6, 1.7], [0.0, 1.0, 0.0])          # all its energy above the table
    bank = build_bank(vessel, cfg, outside)
    assert bank.kind == 'regular' and bank.omega[0] == vessel.omega_range[1] and bank.variance[0] == cfg.variance_floor


def test_the_group_filter_runs_a_spectral_sea_at_its_clamped_peak_with_hs_over_2(vessel):
    for sea, omega in ((SpectralSea(3.0, 10.0), 2 * math.pi / 10.0), (SpectralSea(3.0, 30.0), 0.3),
                       (_bimodal(), 1.05)):
        f = GroupFilter(vessel, sea, case='C')
        assert f.omega == pytest.approx(omega) and f.amplitude == pytest.approx(sea.hs / 2) and f.sea is sea
        want = group_model(vessel, omega, case='C')
        assert f.model.terms == want.terms and np.allclose(f.model.A, want.A)
        assert (f.hs, f.tp) == (sea.hs, sea.tp)
    f.set_sea(RegularWave(0.8, 0.4))
    assert (f.omega, f.amplitude, f.hs, f.tp) == (0.8, 0.4, None, None)


@pytest.mark.parametrize('bad', [1.0, (0.8, 0.5), None, float('nan'), 'jonswap'])
def test_a_sea_that_is_not_a_sea_state_object_is_refused(vessel, bad):
    for cls in (GroupFilter, SpectralFilter):
        with pytest.raises(InputError, match='RegularWave, SpectralSea or TabulatedSpectrum'):
            cls(vessel, bad)
        f = cls(vessel, RegularWave(0.8, 0.5))
        if bad is not None:                                    # None: keep the current sea
            with pytest.raises(InputError, match='RegularWave'):
                f.set_sea(bad)
        assert f.sea == RegularWave(0.8, 0.5)
    run = FilterRunner(InputCounters(), (vessel, 'C', None), None)
    if bad is not None:
        with pytest.raises(InputError, match='RegularWave'):
            run.set_sea(0.0, bad)
    assert run.estimator is None


def test_the_runner_hands_typed_seas_to_the_filter(vessel):
    run = FilterRunner(InputCounters(), (vessel, 'C', None), SpectralFilterConfig())
    sea = _bimodal()
    assert run.set_sea(0.0, sea) and run.filter.sea is sea and run.omega == pytest.approx(1.05)
    run.set_sea(0.5, RegularWave(0.7, 0.3))
    assert run.filter.sea is sea                               # applied at the next tick
    run.tick(0.6)
    assert run.filter.sea == RegularWave(0.7, 0.3) and run.filter.bank.kind == 'regular' and run.omega == 0.7
    # a group configuration waits for the group filter; the running spectral filter keeps its own
    run.reconfigure(GroupFilterConfig(roll_sigma=0.02))
    assert run.filter.config == SpectralFilterConfig().validated()
    run.set_kind(1.0, 'group')
    assert run.estimator.kind == 'group' and run.filter.config.roll_sigma == 0.02 and run.filter.omega == 0.7
    with pytest.raises(InputError, match='GroupFilterConfig'):
        FilterRunner(InputCounters(), (vessel, 'C', None), GroupFilterConfig())        # kind spectral


# ------------------------------------------------------------------------------------------ configuration

# Today's rules, written out independently of the field metadata: (field, lowest ok, refused values)
RULES = {
    'roll_sigma': (1e-9, [0.0, -1.0]), 'yaw_sigma': (1e-9, [0.0]), 'initial_heading_sigma': (1e-9, [0.0]),
    'gate_probability': (1.0, [0.0, 1.0000001, -0.5]),
    'roll_accel_psd': (0.0, [-1e-12]), 'yaw_accel_psd': (0.0, [-1.0]), 'wave_psd': (0.0, [-1.0]),
    'heading_time_constant': (1e-9, [0.0]), 'initial_window': (0.0, [-1.0]),
    'components': (1, [0, 17, 2.5]), 'inflate_after': (1000, [0, 1001, 1.5]),
    'reset_after': (10 ** 6, [0, 1e6 + 1, 7.5]),
    'placement_power': (1e-9, [0.0]), 'cell_bandwidth': (1e-9, [0.0]), 'wave_bandwidth': (1e-9, [0.0]),
    'free_mode_damping': (1e-9, [0.0]), 'free_mode_sigma': (1e-9, [0.0]), 'max_roll_std': (1e-9, [0.0]),
    'variance_floor': (1e-30, [0.0]), 'initial_heel_sigma': (1e-9, [0.0]), 'initial_turn_sigma': (1e-9, [0.0]),
    'heel_psd': (0.0, [-1.0]), 'turn_accel_psd': (0.0, [-1.0]), 'yaw_freedom': (0.0, [-1.0]),
    'adapt_time': (0.0, [-1.0]), 'nis_time': (0.0, [-1.0]), 'adapt_horizon': (0.0, [-1.0]),
    'frequency_time': (0.0, [-1.0]), 'frequency_range': (0.0, [-1.0]),
    'adapt_max': (1.0, [0.999]), 'inflation_factor': (1.0, [0.5]), 'nis_clip': (1.0, [0.0]),
    'estimate_calibration_time': (0.0, [-1.0]), 'heading_hold_weight': (1.0, [-0.1, 1.1]),
}
ALL_FIELDS = [(cls, f.name) for cls in (GroupFilterConfig, SpectralFilterConfig) for f in fields(cls)]


def test_each_config_has_only_its_filters_fields():
    group, spectral = {f.name for f in fields(GroupFilterConfig)}, {f.name for f in fields(SpectralFilterConfig)}
    shared = {f.name for f in fields(FilterConfigBase)}
    assert shared == {'roll_sigma', 'yaw_sigma', 'gate_probability', 'initial_heading_sigma'} == group & spectral
    assert group - shared == {'roll_accel_psd', 'yaw_accel_psd', 'wave_psd', 'heading_time_constant', 'initial_window'}
    assert len(spectral - shared) == 25 and 'components' in spectral and 'wave_psd' not in spectral
    assert set(RULES) == group | spectral
    for cls in (GroupFilterConfig, SpectralFilterConfig):
        assert all(unit for unit, _, _ in config_bounds(cls).values())
        cfg = cls().validated()
        for name in ('components', 'inflate_after', 'reset_after'):
            if hasattr(cfg, name):
                assert type(getattr(cfg, name)) is int


@pytest.mark.parametrize('cls, name', ALL_FIELDS, ids=[f'{c.__name__}.{n}' for c, n in ALL_FIELDS])
def test_validation_refuses_each_bad_field_naming_it(cls, name):
    ok, bad = RULES[name]
    assert getattr(cls(**{name: ok}).validated(), name) == ok
    for value in bad + [float('nan'), float('inf'), 'x', None, True, [1.0]]:
        with pytest.raises(InputError, match=rf'^{cls.__name__}\.{name} must be ') as info:
            cls(**{name: value}).validated()
        assert len(str(info.value)) < 200


def test_a_filter_refuses_the_other_filters_config(vessel):
    with pytest.raises(InputError, match='the group filter takes a GroupFilterConfig, got SpectralFilterConfig'):
        GroupFilter(vessel, RegularWave(0.8, 0.5), config=SpectralFilterConfig())
    f = SpectralFilter(vessel, RegularWave(0.8, 0.5))
    with pytest.raises(InputError, match='SpectralFilterConfig, got GroupFilterConfig'):
        f.set_config(GroupFilterConfig())
    with pytest.raises(InputError, match='SpectralFilterConfig'):
        Estimator(vessel, RegularWave(0.8, 0.5), 'C', None, GroupFilterConfig(), 0.0, kind='spectral')
    assert Estimator(vessel, RegularWave(0.8, 0.5), 'C', None, GroupFilterConfig(), 0.0).kind == 'group'
    with pytest.raises(InputError, match='filter kind must be one of spectral, group'):
        Estimator(vessel, RegularWave(0.8, 0.5), 'C', None, None, 0.0, kind='neural')


def test_the_node_parameters_give_the_running_filters_config():
    values = P.defaults()
    assert type(P.filter_config(values)) is SpectralFilterConfig                 # filter_model spectral
    group = P.filter_config(dict(values, filter_model='group', roll_sigma=0.02, heading_time_constant=30.0))
    assert type(group) is GroupFilterConfig and group.roll_sigma == 0.02 and group.heading_time_constant == 30.0
    spectral = P.filter_config(dict(values, components=6, heel_noise=0.001), kind='spectral')
    assert spectral.components == 6 and type(spectral.components) is int and spectral.heel_psd == pytest.approx(1e-6)
    assert P.filter_config(dict(values, heading_hold_weight=1.0)).heading_hold_weight == 1.0
    for kind in ('spectral', 'group'):                                           # the defaults are the classes'
        got, want = P.filter_config(values, kind=kind), config_for(kind)
        for f in fields(want):
            assert getattr(got, f.name) == pytest.approx(getattr(want, f.name), rel=1e-12), f.name
    # the whole-number settings are integer parameters, as the configurations' fields
    for name in ('components', 'inflate_after', 'reset_after'):
        assert type(P.BY_NAME[name].default) is int and type(getattr(spectral, name)) is int
