"""app.sea_inputs without ROS: the spectral checks, the wave/spectrum parser (property-tested), the pair
rule and the mode choice; app.sea_model's equivalent damping against the core.
"""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rollyaw_ros.app.response import ResponseCache
from rollyaw_ros.app.sea_inputs import (
    DENSITY_LABEL,
    MAX_SIGNIFICANT_HEIGHT_M,
    MAX_SPECTRUM_POINTS,
    OMEGA_LABEL,
    SEA_REJECT_CLASSES,
    Pair,
    SeaInputs,
    check_peak_period,
    check_significant_height,
    parse_spectrum,
)
from rollyaw_ros.app.sea_model import SeaModel
from rollyaw_ros.core.damping import equivalent_vessel
from rollyaw_ros.core.seastate import RegularWave, SpectralSea, TabulatedSpectrum


def test_significant_height_and_peak_period_bounds(vessel):
    assert check_significant_height(4.0) == (4.0, None)
    assert check_significant_height(1e-9) == (0.0, None)                   # calm
    for value, cls in ((math.nan, 'significant_height_nonfinite'), (-0.1, 'significant_height_negative'),
                       (30.5, 'significant_height_too_large'), ('4', 'significant_height_nonfinite')):
        assert check_significant_height(value)[1][0] == cls
    assert check_peak_period(8.5, vessel) == (8.5, None)
    for value, cls in ((math.inf, 'peak_period_nonfinite'), (0.9, 'peak_period_out_of_range'),
                       (41.0, 'peak_period_out_of_range'), (30.0, 'peak_period_out_of_table'),
                       (4.0, 'peak_period_out_of_table')):                    # 1.57 rad/s > 1.2
        assert check_peak_period(value, vessel)[1][0] == cls


FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=64)


@settings(max_examples=300, deadline=None)
@given(data=st.lists(FLOATS, max_size=40), labelled=st.booleans())
def test_the_spectrum_parser_accepts_exactly_the_documented_layout(vessel, data, labelled):
    n = len(data) // 2
    labels, sizes = ([OMEGA_LABEL, DENSITY_LABEL], [n, n]) if labelled else ([], [])
    sea, bad = parse_spectrum(data, labels, sizes, vessel)
    assert (sea is None) != (bad is None)
    if bad:
        assert bad[0] in SEA_REJECT_CLASSES and len(bad[1]) <= 2000
        return
    w, s = np.asarray(data[:n]), np.asarray(data[n:])
    assert len(data) % 2 == 0 and 2 <= n <= MAX_SPECTRUM_POINTS
    assert np.all(np.isfinite(data)) and w[0] > 0 and np.all(np.diff(w) > 0) and np.all(s >= 0)
    assert isinstance(sea, TabulatedSpectrum) and np.array_equal(sea.omega, w) and np.array_equal(sea.density, s)
    lo, hi = vessel.omega_range
    assert w[0] < hi and w[-1] > lo                                          # overlaps the table


@settings(max_examples=100, deadline=None)
@given(n=st.integers(2, 60), lo=st.floats(0.05, 1.0), span=st.floats(0.4, 3.0))   # overlaps 0.3-1.2 rad/s
def test_valid_spectra_parse_back_exactly(vessel, n, lo, span):
    w = np.linspace(lo, lo + span, n)
    s = SpectralSea(2.0, 9.0).spectrum(w) + 1e-3
    sea, bad = parse_spectrum([*w, *s], [OMEGA_LABEL, DENSITY_LABEL], [n, n], vessel)
    assert bad is None and np.array_equal(sea.density, s)


def test_layout_labels_must_name_the_halves(vessel):
    w, s = [0.5, 0.6], [1.0, 1.0]
    assert parse_spectrum(w + s, [DENSITY_LABEL, OMEGA_LABEL], [2, 2], vessel)[1][0] == 'spectrum_malformed'
    assert parse_spectrum(w + s, [OMEGA_LABEL, DENSITY_LABEL], [3, 1], vessel)[1][0] == 'spectrum_malformed'
    big = [0.5 + 1e-3 * i for i in range(MAX_SPECTRUM_POINTS + 1)]
    assert parse_spectrum(big + [1.0] * len(big), [], [], vessel)[1][0] == 'spectrum_malformed'


def test_the_pair_rule():
    pair = Pair('frequency', 'amplitude')
    assert pair.offer('frequency', 0.5, 0.0) and pair.offer('amplitude', 1.0, 0.0)      # start-up: at once
    assert not pair.offer('frequency', 0.6, 1.0) and pair.values['frequency'] == 0.5       # waits
    assert not pair.poll(2.0, 2.0)
    assert pair.offer('amplitude', 1.0, 2.5)                                              # confirmed by a repeat
    assert pair.values == {'frequency': 0.6, 'amplitude': 1.0}
    assert not pair.offer('amplitude', 2.0, 3.0)
    assert not pair.offer('amplitude', 1.0, 3.1) and not pair.pending                    # changed back
    assert not pair.offer('frequency', 0.7, 4.0)
    assert pair.poll(6.0, 2.0) and pair.values == {'frequency': 0.7, 'amplitude': 1.0}     # alone, after timeout
    assert not pair.offer('frequency', 0.7, 7.0)                                          # a repeat: nothing


def test_a_partner_sent_just_before_is_this_cycles():
    """A sensor that publishes the amplitude first, then the frequency, every cycle: a changed frequency goes
    with the amplitude just received, not one cycle later; one that publishes the frequency first is held.
    """
    amp_first = Pair('frequency', 'amplitude')
    for k, w in enumerate((0.5, 0.5, 0.6, 0.6, 0.7)):            # 1 Hz, the amplitude 1 ms before
        amp_first.offer('amplitude', 1.0, k)
        amp_first.offer('frequency', w, k + 0.001)
        assert amp_first.values == {'frequency': w, 'amplitude': 1.0} and not amp_first.pending
    freq_first = Pair('frequency', 'amplitude')
    for k, w in enumerate((0.5, 0.5, 0.6)):                       # 10 Hz, the amplitude 1 ms after
        t = 0.1 * k
        freq_first.offer('frequency', w, t)
        if w == 0.6:                                              # the last amplitude 0.099 s before: the old cycle's
            assert freq_first.values['frequency'] == 0.5 and freq_first.pending == {'frequency': 0.6}
        freq_first.offer('amplitude', 1.0, t + 0.001)
    assert freq_first.values == {'frequency': 0.6, 'amplitude': 1.0}
    slow = Pair('frequency', 'amplitude')                         # inside half a cycle but beyond the window
    slow.offer('frequency', 0.5, 0.0), slow.offer('amplitude', 1.0, 9.85)
    assert not slow.offer('frequency', 0.6, 10.0) and slow.pending == {'frequency': 0.6}
    both = Pair('significant_height', 'peak_period')              # both changed, the partner first: as before
    both.offer('significant_height', 2.0, 0.0), both.offer('peak_period', 8.0, 0.0)
    assert not both.offer('peak_period', 9.0, 1.0) and both.offer('significant_height', 3.0, 1.001)
    assert both.values == {'significant_height': 3.0, 'peak_period': 9.0}


def test_mode_choice_and_an_external_spectral_source():
    sea = SeaInputs('auto', gamma=2.0, pair_timeout=1.0, timeouts={'significant_height': 5.0, 'peak_period': 5.0,
                                                                   'spectrum': 5.0})
    assert sea.sea(0.0) is None
    sea.offer('frequency', 0.5, 0.0)
    sea.offer('amplitude', 1.0, 0.0)
    assert sea.sea(0.0) == RegularWave(0.5, 1.0)
    sea.offer('significant_height', 3.0, 1.0)
    sea.offer('peak_period', 9.0, 1.0)
    assert sea.sea(1.0) == SpectralSea(3.0, 9.0, 2.0)                       # spectral preferred when fresh
    assert sea.sea(7.0) == RegularWave(0.5, 1.0)                            # stale: the regular wave again
    sea.configure(mode='regular')
    assert sea.sea(1.0) == RegularWave(0.5, 1.0)
    sea.configure(mode='spectral')
    assert sea.sea(7.0) == SpectralSea(3.0, 9.0, 2.0)                       # forced: the last good one
    sea.set_spectral(8.0, 5.0, 10.0, gamma=3.3, source='imu')
    assert sea.sea(8.0) == SpectralSea(5.0, 10.0, 3.3) and sea.source == 'imu'
    tab = TabulatedSpectrum([0.4, 0.8], [1.0, 1.0])
    sea.offer('spectrum', tab, 9.0)
    assert sea.sea(9.0) is tab                                              # a fresh spectrum wins
    assert not sea.offer('spectrum', TabulatedSpectrum([0.4, 0.8], [1.0, 1.0]), 9.5) and sea.sea(9.5) is tab


def test_sea_model_regular_equals_the_core_and_is_cached(vessel):
    from rollyaw_ros.io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path
    viscous = load_vessel(resolve_vessel_path(NODE_VESSEL_FILE))
    model = SeaModel(viscous, 3600.0, 0.5236)
    res = model.regular(RegularWave(0.74, 1.0))
    assert model.regular(RegularWave(0.74, 1.0)) is res
    eq, info = equivalent_vessel(viscous, RegularWave(0.74, 1.0))
    assert res.b44_eq == info.B44_eq
    r_node = ResponseCache(viscous, 'C').get(0.74, res.b44_eq)
    r_core = ResponseCache(eq, 'C').get(0.74)
    assert r_node.Z4c == pytest.approx(r_core.Z4c, rel=1e-12) and r_node.wnR == pytest.approx(r_core.wnR, rel=1e-12)
    assert abs(r_node.Z4c) * 1.0 == pytest.approx(info.value, rel=1e-8)
    # The paper's vessel (no quadratic damping): nothing added, the linear numbers unchanged.
    plain = SeaModel(vessel, 3600.0, 0.5236).regular(RegularWave(0.74, 1.0))
    assert plain.b44_eq == 0.0 and plain.vessel is vessel
    model.submit(SpectralSea(4.0, 8.5))
    assert model.wait(30.0)
    out = model.poll()
    assert out.spectral and out.statistics['roll_significant_amplitude_rad'] > 0
    model.shutdown()


def test_sea_model_keeps_at_most_one_job_behind(vessel):
    from rollyaw_ros.io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path
    model = SeaModel(load_vessel(resolve_vessel_path(NODE_VESSEL_FILE)), 3600.0, 0.5236)
    for hs in (1.0, 2.0, 3.0, 4.0, 5.0):                  # faster than the worker computes them
        model.submit(SpectralSea(hs, 9.0))
    assert model.wait(30.0)
    out = model.poll()
    assert out.sea == SpectralSea(5.0, 9.0) and model.computed == 1 and model.poll() is None
    model.shutdown()


def test_a_calm_spectral_sea_has_no_roll_and_no_exceedance(vessel):
    from rollyaw_ros.app.sea_model import spectral_result
    out = spectral_result(vessel, SpectralSea(0.0, 9.0), 3600.0, 0.5236)
    st_ = out.statistics
    assert st_['roll_significant_amplitude_rad'] == 0.0 and st_['roll_exceedance_probability'] == 0.0
    assert math.isnan(st_['roll_tz_s']) and out.b44_eq == 0.0


@pytest.mark.parametrize('scale', [1e300, 1.7e308])
def test_a_spectrum_above_the_physical_maximum_is_refused(vessel, scale):
    # Before: accepted (finite values) although its m0 overflows or means Hs of 1e150 m: NaN statistics.
    w = [0.5, 0.6, 0.7]
    sea, bad = parse_spectrum([*w, scale, scale, scale], [], [], vessel)
    assert sea is None and bad[0] == 'spectrum_too_large' and 'Hs' in bad[1] and len(bad[1]) < 300


def test_a_spectrum_at_the_physical_maximum_is_accepted(vessel):
    w = np.linspace(0.4, 1.0, 7)
    s = np.full(7, (MAX_SIGNIFICANT_HEIGHT_M / 4.0) ** 2 / 0.6 * 0.999)       # Hs just under 30 m
    sea, bad = parse_spectrum([*w, *s], [], [], vessel)
    assert bad is None and sea.hs == pytest.approx(0.999 ** 0.5 * MAX_SIGNIFICANT_HEIGHT_M)
