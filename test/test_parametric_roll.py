"""The online parametric-roll detector (rollyaw_ros/identification/parametric_roll.py): its evidence on
signals whose answer is known (a locked 2:1 pair, an unrelated pair, exponential growth), irregular timing,
rate independence, bad input, batch = scalar, the false-alarm design's threshold against a closed form, and
the detector on the independent truth (rollyaw_ros/truth/parametric_truth.py).
"""
import math

import numpy as np
import pytest

from rollyaw_ros.core.errors import InputError
from rollyaw_ros.identification.parametric_roll import (
    ParametricRollDetector,
    ParametricRollOptions,
    design_at,
    design_threshold,
    excursion_maxima,
)
from rollyaw_ros.truth import parametric_truth as pt

DEG = math.pi / 180.0


def feed(det, t, roll, pitch):
    for k in range(t.size):
        det.add(t[k], roll[k], pitch[k])
    return det


def pair(period=20.0, ratio=2.0, duration=600.0, rate=10.0, growth=0.0, grow_from=None, noise=0.0, seed=0,
         roll_amp=2 * DEG, pitch_amp=1.5 * DEG):
    t = np.arange(0.0, duration, 1.0 / rate)
    w = 2 * math.pi / period
    amp = roll_amp * (np.exp(growth * np.maximum(t - grow_from, 0.0)) if grow_from is not None else 1.0)
    rng = np.random.default_rng(seed)
    roll = amp * np.cos(w * t + 0.4) + noise * rng.standard_normal(t.size)
    pitch = pitch_amp * np.cos(ratio * w * t - 1.1) + noise * rng.standard_normal(t.size)
    return t, roll, pitch


def test_a_locked_two_to_one_pair_reads_ratio_2_full_lock_and_its_amplitude():
    t, roll, pitch = pair()
    st = feed(ParametricRollDetector(), t, roll, pitch).state()
    assert st.frequency_ratio == pytest.approx(2.0, rel=0.02)
    assert st.phase_lock > 0.99
    assert st.roll_period_s == pytest.approx(20.0, rel=0.02)
    assert st.roll_amplitude_rad == pytest.approx(2 * DEG, rel=0.03)
    assert st.pitch_amplitude_rad == pytest.approx(1.5 * DEG, rel=0.03)
    assert st.amplitude_ratio == pytest.approx(1.0, abs=0.02)
    assert abs(st.growth_rate_per_s) < 1e-3
    assert not st.alarm and st.level == 'OK' and st.reason.startswith('no parametric roll')


def test_exponential_growth_locked_to_pitch_raises_the_alarm_and_measures_the_growth():
    sigma = 0.02                                        # 1/s: 0.4 per 20 s period
    t, roll, pitch = pair(duration=560.0, growth=sigma, grow_from=400.0, noise=0.5 * DEG, seed=2)
    det = ParametricRollDetector()
    alarm_at = None
    for k in range(t.size):
        det.add(t[k], roll[k], pitch[k])
        if alarm_at is None and det.state().alarm:
            alarm_at = t[k]
    st = det.state()
    assert st.growth_rate_per_s == pytest.approx(sigma, rel=0.15)
    assert alarm_at is not None and 400.0 < alarm_at < 400.0 + math.log(4.0) / sigma   # before it quadruples
    assert st.level == 'ERROR' and st.reason.startswith('parametric roll:') and st.indicator >= 1.0


def test_a_fast_onset_raises_the_score_alarm_before_the_cusum_has_integrated_it():
    # 1.0 per 20 s period (the model basin's 4 -> 26 deg in a minute at 32 s is about that): the Shewhart chart on
    # the score answers when the score crosses its threshold; the CUSUM alone (score_threshold out of reach) later.
    sigma = 0.05
    t, roll, pitch = pair(duration=520.0, growth=sigma, grow_from=400.0, noise=0.5 * DEG, seed=5)
    first = {}
    for name, opts in (('both', ParametricRollOptions(by_rate=False)),
                       ('cusum', ParametricRollOptions(score_threshold=1e6, by_rate=False)),
                       ('score', ParametricRollOptions(threshold=1e6, by_rate=False))):
        det = ParametricRollDetector(opts)
        for k in range(t.size):
            det.add(t[k], roll[k], pitch[k])
            snap = det.snapshot()
            if snap['alarm'][0]:
                first[name] = (t[k], float(snap['score'][0]), float(snap['cusum'][0]))
                break
    o = ParametricRollOptions()
    t_score, score, cusum = first['score']
    assert score >= o.score_threshold and cusum < o.threshold       # raised by the score, the CUSUM still below
    assert first['both'][0] == min(t_score, first['cusum'][0]) and t_score < first['cusum'][0] - 5.0
    # the score's threshold 1.24 is a roll 3.5 x its reference with full lock, read through the band-pass's delay
    assert 400.0 < t_score < 400.0 + math.log(6.0) / sigma
    # the indicator: the score's excess over the allowance over the threshold's (1 at the score's alarm)
    det = ParametricRollDetector(ParametricRollOptions(threshold=1e6, by_rate=False))
    for k in range(t.size):
        det.add(t[k], roll[k], pitch[k])
    snap = det.snapshot()
    assert det.indicator == pytest.approx((snap['score'][0] - o.allowance) / (o.score_threshold - o.allowance))
    with pytest.raises(InputError, match='above allowance'):
        ParametricRollOptions(score_threshold=0.5).validated()


def test_the_thresholds_are_the_design_at_the_imu_rate_it_measures():
    assert design_at(1.0) == (0.48, 1.24) and design_at(10.0) == (0.48, 1.14)
    assert design_at(math.sqrt(10.0)) == pytest.approx((0.48, 1.19))           # log-linear between
    assert design_at(5.0, ((1.0, 0.2, 1.0), (10.0, 0.4, 2.0)))[0] == pytest.approx(0.2 + 0.2 * math.log10(5.0))
    assert design_at(100.0) == design_at(10.0) and design_at(0.5) == design_at(1.0)
    assert design_at(math.nan) == (0.48, 1.24) == (ParametricRollOptions().threshold,
                                                   ParametricRollOptions().score_threshold)
    for rate in (1.0, 2.0, 10.0, 50.0):
        t, roll, pitch = pair(rate=rate, duration=200.0)
        rng = np.random.default_rng(3)
        t = t + 0.3 / rate * rng.uniform(-1, 1, t.size)                        # irregular timing: its mean rate
        det = ParametricRollDetector()
        assert det.thresholds == design_at(math.nan) and math.isnan(det.rate_hz)
        feed(det, t, roll, pitch)
        assert det.rate_hz == pytest.approx(rate, rel=0.01)
        assert det.thresholds == pytest.approx(design_at(rate), abs=0.002)
        fixed = feed(ParametricRollDetector(ParametricRollOptions(threshold=0.7, score_threshold=2.0,
                                                                  by_rate=False)), t, roll, pitch)
        assert fixed.thresholds == (0.7, 2.0)
    with pytest.raises(InputError, match='by_rate'):
        ParametricRollOptions(by_rate=1).validated()


def test_growth_without_the_two_to_one_relation_is_not_parametric_roll():
    for ratio in (1.0, 2.7):
        t, roll, pitch = pair(duration=560.0, ratio=ratio, growth=0.02, grow_from=400.0, noise=0.5 * DEG, seed=3)
        det = ParametricRollDetector()
        alarms = 0
        for k in range(t.size):
            det.add(t[k], roll[k], pitch[k])
            alarms += det.state().alarm
        assert alarms == 0, ratio
        assert abs(det.state().frequency_ratio - ratio) < 0.1 * ratio


def test_irregular_timing_and_rates_from_1_to_100_hz_read_the_same():
    states = {}
    for rate, jitter, drop in ((1.0, 0.0, 0.0), (10.0, 0.0, 0.0), (10.0, 0.4, 0.2), (100.0, 0.3, 0.1)):
        t, roll, pitch = pair(rate=rate, duration=500.0, period=16.0)
        rng = np.random.default_rng(7)
        tj = t + jitter / rate * rng.uniform(-1, 1, t.size)
        keep = rng.uniform(size=t.size) >= drop
        order = np.argsort(tj[keep])
        w = 2 * math.pi / 16.0
        tk = tj[keep][order]
        det = feed(ParametricRollDetector(), tk, 2 * DEG * np.cos(w * tk + 0.4), 1.5 * DEG * np.cos(2 * w * tk - 1.1))
        states[(rate, jitter)] = det.state()
        assert det.blocks <= tk.size and det.blocks / tk[-1] <= 1.01 / det.options.step_s   # O(1) work per step
    ref = states[(10.0, 0.0)]
    for key, st in states.items():
        assert st.frequency_ratio == pytest.approx(ref.frequency_ratio, rel=0.02), key
        assert st.roll_amplitude_rad == pytest.approx(ref.roll_amplitude_rad, rel=0.04), key
        assert st.phase_lock > 0.98, key


def test_bad_samples_are_skipped_and_a_gap_restarts_the_detector():
    det = ParametricRollDetector()
    t, roll, pitch = pair(duration=100.0, rate=2.0)
    feed(det, t, roll, pitch)
    before = det.blocks
    for bad in ((math.nan, 0.0, 0.0), (200.0, math.inf, 0.0), (200.0, 0.0, math.nan), (50.0, 0.0, 0.0),
                (t[-1], 0.0, 0.0)):
        det.add(*bad)
    det.add(t[-1] + 0.5, 0.0, None)                     # no pitch: a missing sample
    det.add(t[-1] + 0.6, 'x', 0.0)                      # not a number
    assert det.skipped == 7 and det.blocks == before
    det.add(t[-1] + 60.0, 0.0, 0.0)                     # a gap longer than max_gap_s
    st = det.state()
    assert det.restarts == 1 and st.reason.startswith('warming up') and 'restarted' in st.reason
    assert not st.alarm


@pytest.mark.parametrize('field, value', [('threshold', 0.0), ('score_threshold', -1.0), ('lock_floor', 1.0),
                                          ('bank_size', 3.5), ('step_s', math.nan), ('min_roll_period_s', 50.0),
                                          ('ratio_tolerance', True)])
def test_bad_options_are_refused_with_their_name(field, value):
    with pytest.raises(InputError, match=field if field != 'min_roll_period_s' else 'below'):
        ParametricRollDetector(ParametricRollOptions(**{field: value}))


def test_batch_mode_equals_scalar_mode():
    t, roll, pitch = pair(duration=400.0, growth=0.01, grow_from=250.0, noise=0.5 * DEG, seed=4)
    scalar = feed(ParametricRollDetector(), t, roll, pitch).snapshot()
    batch = ParametricRollDetector(batch=2)
    for k in range(t.size):
        batch.add(t[k], np.array([roll[k], roll[k]]), np.array([pitch[k], pitch[k]]))
    snap = batch.snapshot()
    for key, value in scalar.items():
        assert np.allclose(snap[key], value[0], rtol=1e-12, atol=1e-15), key
    with pytest.raises(InputError, match='snapshot'):
        batch.state()


def test_design_threshold_recovers_the_closed_form_of_exponential_excursions():
    """Excursion maxima exponential with scale s at r per hour: P(M > h) = exp(-h / s), so a mean time between
    false alarms T needs h = s ln(r T).
    """
    rng = np.random.default_rng(0)
    s, r, hours = 0.3, 20.0, 2000.0
    maxima = rng.exponential(s, int(r * hours))
    d = design_threshold(maxima, hours, 100.0)
    assert d['threshold'] == pytest.approx(s * math.log(r * 100.0), rel=0.05)
    assert d['rate_per_h'] == pytest.approx(r) and not d['extrapolated']
    with pytest.raises(InputError):
        design_threshold(maxima[:5], hours, 100.0)


def test_excursion_maxima_of_a_trace():
    c = np.array([0, 1, 3, 0, 0, 2, 0, 5, 4])[:, None].astype(float)
    assert excursion_maxima(c).tolist() == [3.0, 2.0, 5.0]


def test_on_the_truth_regular_wave_onsets_are_alarmed_and_a_head_sea_without_gm_variation_is_not():
    period = 10.0
    ship = pt.RollShip(period_s=period, zeta=0.04, q_per_rad=0.4, c3_per_rad2=3.0, length_m=110.0)
    sea = pt.LongitudinalSea(hs_m=2.5, encounter_ratio=2.0, speed_m_per_s=5.0, components=1)
    onset = pt.Case(ship=ship, longitudinal=sea, beam=pt.BeamSea(roll_std_rad=1.0 * DEG),
                    onset=pt.Onset(time_s=150.0, growth_per_period=0.8))
    rec = pt.simulate(onset, 400.0, 2.0, 4, np.random.default_rng(11))
    det = ParametricRollDetector(batch=4)
    first = np.full(4, np.nan)
    for k in range(rec.t.size):
        det.add(rec.t[k], rec.roll[k], rec.pitch[k])
        now = det.snapshot()['alarm'] & np.isnan(first)
        first[now] = rec.t[k]
    # every onset is alarmed, none before it (how soon after the doubling: rollyaw parametric-eval)
    assert np.all(first > 150.0) and np.all(first >= rec.doubling_s - period)
    for j in range(4):                                             # and only once the roll has grown
        last_period = (rec.t > first[j] - period) & (rec.t <= first[j])
        assert np.abs(rec.roll_true[last_period, j]).max() > 1.5 * rec.pre_level_rad[j]
    calm = pt.Case(ship=ship, longitudinal=pt.LongitudinalSea(hs_m=2.5, encounter_ratio=3.0, speed_m_per_s=5.0),
                   beam=pt.BeamSea(roll_std_rad=2.0 * DEG))
    rec = pt.simulate(calm, 1800.0, 1.0, 4, np.random.default_rng(12))
    det = ParametricRollDetector(batch=4)
    alarms = 0
    for k in range(rec.t.size):
        det.add(rec.t[k], rec.roll[k], rec.pitch[k])
        alarms += int(det.snapshot()['alarm'].sum())
    assert alarms == 0


def test_a_threshold_set_while_the_design_by_rate_is_on_is_named_in_a_warning():
    from rollyaw_ros.app.parameters import defaults
    from rollyaw_ros.app.parametric_watch import unused_thresholds
    from rollyaw_ros.app.rollyaw_core import RollYawCore
    from rollyaw_ros.io.vessel_file import node_vessel
    d = defaults()
    assert unused_thresholds(d, d) is None
    assert unused_thresholds(dict(d, parametric_roll_threshold=0.4, parametric_roll_by_rate=False), d) is None
    core = RollYawCore(dict(d, parametric_roll_threshold=0.4), node_vessel(), worker='inline')
    try:
        logs = [out.value for out in core.drain() if out.topic == 'log']
        assert any(level == 'warning' and 'parametric_roll_threshold set but not used' in text for level, text in logs)
        assert core.parametric.detector.thresholds == (0.48, 1.24)          # the design (no rate measured yet)
    finally:
        core.shutdown()
