"""rollyaw_node's sea-state inputs through real topics: the pair rule, the spectral sea (JONSWAP and a
tabulated spectrum) with rollyaw/sea_statistics and the exceedance rule, equivalent linear roll damping on
the default (viscous) vessel, and bad spectral inputs (docs/node.md, "Sea state").
"""
import math

import numpy as np
import pytest
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float64, Float64MultiArray, MultiArrayDimension
from test_node_harness import LATCHED, rao_fields, spin_for, values

from rollyaw_ros.app.sea_model import SEA_STATISTICS_FIELDS
from rollyaw_ros.core.damping import equivalent_vessel
from rollyaw_ros.core.rao import compute_rao
from rollyaw_ros.core.seastate import RegularWave, SpectralSea, TabulatedSpectrum
from rollyaw_ros.core.statistics import response_statistics
from rollyaw_ros.io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path
from rollyaw_ros.ros.convert import level_of, table_columns

VISCOUS = {'vessel': NODE_VESSEL_FILE}


@pytest.fixture(scope='module')
def viscous():
    return load_vessel(resolve_vessel_path(NODE_VESSEL_FILE))


def spectral_publishers(rig):
    n = rig.probe.node
    pubs = {'hs': n.create_publisher(Float64, 'wave/significant_height', 10),
            'tp': n.create_publisher(Float64, 'wave/peak_period', 10),
            'spectrum': n.create_publisher(Float64MultiArray, 'wave/spectrum', 10)}
    rig.probe.listen(PointCloud2, 'rollyaw/sea_statistics', 'sea_statistics', LATCHED)
    assert rig.until(lambda: all(p.get_subscription_count() for p in pubs.values()))
    return pubs


def spectrum_message(omega, density, labels=('omega_rad_per_s', 'density_m2_s_per_rad')):
    msg = Float64MultiArray()
    n = len(omega)
    msg.layout.dim = [MultiArrayDimension(label=lab, size=n, stride=n * (2 - i)) for i, lab in enumerate(labels)]
    msg.data = [float(x) for x in (*omega, *density)]
    return msg


def statistics(msg):
    return {name: float(col[0]) for name, col in table_columns(msg).items()}


@pytest.mark.parametrize('rig', [{'sea_pair_timeout': 5.0}], indirect=True)
def test_a_frequency_change_waits_for_its_amplitude_and_the_flag_never_flips(rig):
    # (1.1 rad/s, 1.0 m): 5.9 deg, OK. (0.6 rad/s, 0.1 m): 3.8 deg, OK. The half-updated (0.6, 1.0): 38 deg,
    # an ERROR that would latch rollyaw/resonance True for the second between the two messages.
    rig.sea(1.1, 1.0)
    assert level_of(rig.fresh_status('resonance', lambda s: level_of(s) != 3)) == 0
    rig.probe.freq.publish(Float64(data=0.6))
    spin_for(rig.executor, 1.0)
    flags = [m.data for _, m in rig.probe.got['resonance']]
    assert flags == [False], f'the half-updated sea flipped the latched flag: {flags}'
    assert rig.node.core.response.omega == 1.1                         # waiting for the amplitude
    rig.probe.amp.publish(Float64(data=0.1))
    assert rig.until(lambda: rig.node.core.response.omega == 0.6 and rig.node.core.resonance.level == 0)
    spin_for(rig.executor, 0.3)
    assert [m.data for _, m in rig.probe.got['resonance']] == [False]
    # A repeated value is the partner's confirmation: the next frequency change goes with it, long before
    # the 5 s timeout.
    rig.probe.freq.publish(Float64(data=0.4))
    rig.probe.amp.publish(Float64(data=0.1))
    assert rig.until(lambda: rig.node.core.response.omega == 0.4, timeout=2.0)


@pytest.mark.parametrize('rig', [{'sea_pair_timeout': 5.0}], indirect=True)
def test_a_sensor_that_sends_the_amplitude_first_gets_its_frequency_applied_at_once(rig):
    # The amplitude (unchanged) just before the changed frequency is that frequency's partner of the same
    # cycle: applied with it, not held for the next cycle's amplitude or the 5 s timeout.
    rig.sea(1.1, 1.0)
    spin_for(rig.executor, 0.3)
    arrived = rig.node.core.sea.inputs.regular.arrived
    before = arrived['amplitude']
    rig.probe.amp.publish(Float64(data=1.0))
    # taken before the frequency is sent (sent together, the executor may take the frequency first)
    assert rig.until(lambda: arrived['amplitude'] != before)
    rig.probe.freq.publish(Float64(data=0.9))
    assert rig.until(lambda: rig.node.core.response.omega == 0.9, timeout=1.0)
    assert rig.until(lambda: rig.probe.count('rao') and rao_fields(rig.probe.last('rao'))['omega_rad_per_s'] == 0.9,
                     timeout=1.0)


@pytest.mark.parametrize('rig', [{'sea_pair_timeout': 0.5}], indirect=True)
def test_a_change_without_its_partner_is_applied_alone_after_the_pair_timeout(rig):
    rig.sea(0.4, 0.2)
    rig.probe.freq.publish(Float64(data=0.5))
    assert rig.until(lambda: rig.node.core.response.omega == 0.5)
    assert rig.node.core.runner.amplitude == 0.2


@pytest.mark.parametrize('rig', [VISCOUS], indirect=True)
def test_equivalent_damping_makes_the_resonant_roll_physical_and_equals_the_core(rig, viscous):
    omega, amp = 0.74, 1.0
    rig.sea(omega, amp)
    eq, info = equivalent_vessel(viscous, RegularWave(omega, amp))
    rao = compute_rao(eq.coefficients(omega))
    lin = compute_rao(viscous.coefficients(omega))
    assert rig.until(lambda: rig.probe.count('rao') and rao_fields(rig.probe.last('rao'))['omega_rad_per_s'] == omega)
    got = rao_fields(rig.probe.last('rao'))
    assert got['Z4c_abs_rad_per_m'] == pytest.approx(abs(rao.Z4c), rel=1e-9)
    res = values(rig.fresh_status('resonance', lambda s: level_of(s) != 3))
    roll = float(res['predicted_roll_amplitude_rad'])
    assert roll == pytest.approx(info.value, rel=1e-5)            # the harmonic fixed point X4a
    assert math.degrees(roll) < 40 and math.degrees(abs(lin.Z4c) * amp) > 1000   # linear: 3100 deg
    model = values(rig.fresh_status('model', lambda s: level_of(s) != 3))
    assert float(model['B44_eq_kg_m2_per_s']) == pytest.approx(info.B44_eq, rel=1e-5)
    assert rig.node.core.estimator.filter._vessel is rig.node.core.result.vessel     # the filter's model: eq vessel


@pytest.mark.parametrize('rig', [dict(VISCOUS, sea_mode='auto', exceedance_duration=3600.0)], indirect=True)
def test_spectral_sea_statistics_and_the_exceedance_rule(rig, viscous):
    pubs = spectral_publishers(rig)
    pubs['hs'].publish(Float64(data=4.0))
    pubs['tp'].publish(Float64(data=8.5))
    p = rig.probe
    assert rig.until(lambda: p.count('sea_statistics'), timeout=10.0)
    got = statistics(p.last('sea_statistics'))
    assert list(got) == list(SEA_STATISTICS_FIELDS)
    want = response_statistics(viscous, SpectralSea(4.0, 8.5, 3.3), 3600.0, 0.5236).columns(degrees=False)
    for name in SEA_STATISTICS_FIELDS:
        assert got[name] == pytest.approx(float(want[name]), rel=1e-9, nan_ok=True), name
    sig = got['roll_significant_amplitude_rad']
    assert 0.05 < sig < 1.0                                        # tens of degrees, not thousands
    res = rig.fresh_status('resonance', lambda s: 'roll_exceedance_probability' in values(s))
    v = values(res)
    assert float(v['roll_significant_amplitude_rad']) == pytest.approx(sig, rel=1e-5)
    prob = float(v['roll_exceedance_probability'])
    assert prob == pytest.approx(got['roll_exceedance_probability'], rel=1e-5)
    assert level_of(res) == (2 if prob >= 0.1 else 1 if prob >= 0.01 else 0)
    # A milder sea: a lower exceedance probability, judged again (the worker's result replaces the last).
    pubs['hs'].publish(Float64(data=1.0))
    pubs['tp'].publish(Float64(data=12.0))
    assert rig.until(lambda: statistics(p.last('sea_statistics'))['hs_m'] == 1.0, timeout=10.0)
    mild = statistics(p.last('sea_statistics'))
    assert mild['roll_exceedance_probability'] < prob
    # the filter takes the new sea at the node's next timer tick after the statistics are published
    assert rig.until(lambda: rig.node.core.estimator.filter.hs == 1.0 and rig.node.core.estimator.filter.tp == 12.0,
                     timeout=5.0)


@pytest.mark.parametrize('rig', [dict(VISCOUS, sea_mode='spectral')], indirect=True)
def test_a_tabulated_spectrum_is_used_and_its_statistics_equal_the_core(rig, viscous):
    pubs = spectral_publishers(rig)
    w = np.linspace(0.3, 1.5, 61)
    s = SpectralSea(3.0, 10.0, 2.0).spectrum(w)
    pubs['spectrum'].publish(spectrum_message(w, s))
    p = rig.probe
    assert rig.until(lambda: p.count('sea_statistics'), timeout=10.0)
    got = statistics(p.last('sea_statistics'))
    want = response_statistics(viscous, TabulatedSpectrum(w, s), 3600.0, 0.5236).columns(degrees=False)
    for name in ('roll_significant_amplitude_rad', 'roll_exceedance_probability', 'B44_eq_kg_m2_per_s'):
        assert got[name] == pytest.approx(float(want[name]), rel=1e-9), name
    assert got['wave_above_table_fraction'] > 0                   # 1.2-1.5 rad/s is outside the table: reported


@pytest.mark.parametrize('rig', [dict(VISCOUS, sea_mode='spectral')], indirect=True)
def test_a_spectrum_the_statistics_cannot_resolve_is_a_warning_not_a_silent_calm(rig, viscous):
    # A peak 2 nrad/s wide plus a little energy at 1.0-1.1 rad/s: a valid message, but narrower than the finest
    # statistics grid. Before: read as a calm sea (roll 0) and applied without a word.
    pubs = spectral_publishers(rig)
    w = float(viscous.omega[3])
    pubs['spectrum'].publish(spectrum_message([w - 1e-9, w, w + 1e-9, 1.0, 1.1], [0.0, 1e9, 0.0, 0.0, 1e-3]))
    st = rig.fresh_status('model', lambda s: 'sea_statistics_error' in values(s), timeout=20.0)
    assert level_of(st) in (1, 3) and st.message.startswith('sea state not applied (')
    assert 'narrower than the finest frequency grid' in values(st)['sea_statistics_error']
    assert rig.probe.count('sea_statistics') == 0 and rig.node.core.result is None       # nothing was applied
    good = np.linspace(0.3, 1.2, 46)
    pubs['spectrum'].publish(spectrum_message(good, SpectralSea(2.0, 9.0).spectrum(good)))
    assert rig.until(lambda: rig.probe.count('sea_statistics'), timeout=20.0)
    st = rig.fresh_status('model', lambda s: level_of(s) != 3)
    assert 'sea_statistics_error' not in values(st) and not st.message.startswith('sea state not applied')


BAD_SPECTRAL = [
    ('hs', math.nan, 'significant_height_nonfinite', 'not finite'),
    ('hs', -1.0, 'significant_height_negative', 'negative'),
    ('hs', 31.0, 'significant_height_too_large', 'physical maximum'),
    ('tp', math.inf, 'peak_period_nonfinite', 'not finite'),
    ('tp', 0.5, 'peak_period_out_of_range', 'physical range'),
    ('tp', 30.0, 'peak_period_out_of_table', 'outside the table'),
    ('spectrum', ([0.5, 0.6, 0.7], [1.0, 2.0]), 'spectrum_malformed', 'expected 2 N'),
    ('spectrum', ([0.5, math.nan], [1.0, 2.0]), 'spectrum_nonfinite', 'NaN or inf'),
    ('spectrum', ([0.6, 0.5], [1.0, 2.0]), 'spectrum_not_increasing', 'increase strictly'),
    ('spectrum', ([0.5, 0.6], [1.0, -2.0]), 'spectrum_negative', 'negative'),
    ('spectrum', ([2.0, 3.0], [1.0, 2.0]), 'spectrum_outside_table', 'no energy inside'),
]


def test_bad_spectral_inputs_are_rejected_with_bounded_reasons(rig):
    pubs = spectral_publishers(rig)
    for key, value, cls, text in BAD_SPECTRAL:
        if key == 'spectrum':
            w, s = value
            msg = Float64MultiArray()
            msg.data = [*w, *s]
            pubs[key].publish(msg)
        else:
            pubs[key].publish(Float64(data=value))
        status = rig.fresh_status('inputs', lambda st, c=cls: f'rejected_{c}' in values(st)
                                  and values(st)[f'rejected_{c}'] == '1')
        assert text in status.message and len(status.message) <= 2000, cls
    assert rig.node.core.counters.faults == 0 and rig.node.core.result is None     # nothing was applied
