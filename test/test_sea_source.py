"""The sea_state_source rule without ROS (app/sea_source.py), the stability status (app/status.py),
the estimate table and the worker's schedule (app/sea_estimate_worker.py), the new parameters' rules.
"""
import math
from dataclasses import replace

from rollyaw_ros.app import parameters as P
from rollyaw_ros.app.levels import OK, STALE, WARN
from rollyaw_ros.app.sea_estimate_worker import ESTIMATE_FIELDS, EstimateWorker, estimate_row
from rollyaw_ros.app.sea_inputs import SeaInputs
from rollyaw_ros.app.sea_source import SeaSource, usable
from rollyaw_ros.app.status import STATUS_KINDS, stability_status, status_name
from rollyaw_ros.app.workers import InlineWorker
from rollyaw_ros.core.seastate import SpectralSea
from rollyaw_ros.identification import SeaStateEstimate

TIMEOUTS = {'frequency': 5.0, 'amplitude': 5.0, 'significant_height': 5.0, 'peak_period': 5.0, 'spectrum': 60.0}


def estimate(t, valid=True, hs=2.0, tp=10.0, gamma=2.5, stability='unknown', reason=''):
    return SeaStateEstimate(time_s=t, valid=valid, reason=reason if not valid else '', window_s=600.0, hs_m=hs,
                            hs_sigma_m=0.2, tp_s=tp, tp_sigma_s=0.3, gamma=gamma, gm_m=3.2, gm_sigma_m=0.1,
                            gm_file_m=4.0, gm_change=-0.2, gm_change_sigma=0.025, stability=stability,
                            stability_message='GM 3.2 +/- 0.1 m ...')


def rule(source, **kw):
    inputs = SeaInputs('auto', 3.3, 0.0, TIMEOUTS)
    return SeaSource(source, TIMEOUTS, 'auto', 3.3, kw.get('hold', 1200.0)), inputs


def offer_topic(src, inputs, name, value, t):
    src.seen(name, t)
    if src.takes_topics():
        inputs.offer(name, value, t)


def test_imu_has_no_sea_before_the_first_valid_estimate_then_runs_on_it(vessel):
    src, inputs = rule('imu')
    assert not src.apply(10.0, inputs) and inputs.sea(10.0) is None
    offer_topic(src, inputs, 'significant_height', 3.0, 11.0)          # wave topics are not used in imu
    offer_topic(src, inputs, 'peak_period', 9.0, 11.0)
    assert inputs.sea(11.0) is None and src.in_use(11.0) == 'imu'
    assert not src.offer(estimate(300.0, valid=False, reason='window too short: 290 s'), vessel)
    assert not src.apply(301.0, inputs) and inputs.sea(301.0) is None
    assert 'none valid yet (window too short' in src.describe(301.0) and 'no sea state' in src.describe(301.0)
    assert src.offer(estimate(330.0), vessel)
    assert src.apply(331.0, inputs)
    assert inputs.sea(331.0) == SpectralSea(2.0, 10.0, 2.5) and inputs.source == 'imu'
    # Fed at every update, so the estimate stays fresh past the spectral inputs' 5 s timeouts.
    assert src.apply(400.0, inputs) and inputs.sea(400.0) == SpectralSea(2.0, 10.0, 2.5)


def test_an_invalid_estimate_never_replaces_a_valid_one_and_the_held_one_goes_stale(vessel):
    src, inputs = rule('imu', hold=600.0)
    src.offer(estimate(330.0, hs=2.0), vessel)
    src.offer(estimate(360.0, valid=False, reason='fit not converged: x'), vessel)
    assert src.apply(361.0, inputs) and inputs.sea(361.0).hs == 2.0
    text = src.describe(361.0)
    assert 'holding it (31 s old)' in text and 'fit not converged' in text and 'stale' not in text
    assert not src.held_stale(930.0) and src.held_stale(931.0)
    assert 'stale (older than sea_window 600 s)' in src.describe(931.0)
    assert src.apply(931.0, inputs) and inputs.sea(931.0).hs == 2.0           # still the best the node has
    # An estimate outside the node's own checks (Tp whose peak is outside the table) is not usable.
    assert usable(estimate(0.0, tp=30.0), vessel)[3].startswith('estimated Tp 30 s: its peak frequency')
    assert usable(estimate(0.0, hs=45.0), vessel)[3].startswith('estimated Hs 45 m is above')
    # nor a sea steeper than any sea (Hs over the peak wavelength above 0.1): 7.9 m at 7 s is 0.103, 7.5 m 0.098
    assert 'steeper than any sea (Hs over the peak wavelength 0.10 > 0.1)' in usable(estimate(0.0, hs=7.9, tp=7.0),
                                                                                      vessel)[3]
    assert usable(estimate(0.0, hs=7.5, tp=7.0), vessel)[3] is None
    src.forget()
    assert src.held is None and not src.apply(1000.0, SeaInputs('auto', 3.3, 0.0, TIMEOUTS))


def test_auto_uses_fresh_topics_falls_back_to_the_estimate_and_returns(vessel):
    src, inputs = rule('auto')
    src.offer(estimate(300.0, hs=2.0, tp=10.0, gamma=2.0), vessel)
    for t in (300.0, 301.0):
        offer_topic(src, inputs, 'significant_height', 3.0, t)
        offer_topic(src, inputs, 'peak_period', 11.0, t)
        assert not src.apply(t, inputs) and src.in_use(t) == 'topics'
    assert inputs.sea(301.0) == SpectralSea(3.0, 11.0, 3.3)
    assert src.apply(306.5, inputs) and src.in_use(306.5) == 'imu'           # 5.5 s after the last Hs/Tp
    assert inputs.sea(306.5) == SpectralSea(2.0, 10.0, 2.0) and 'IMU estimate Hs 2' in src.describe(306.5)
    offer_topic(src, inputs, 'significant_height', 3.5, 320.0)             # back: the pair rule applies
    offer_topic(src, inputs, 'peak_period', 12.0, 320.0)
    assert not src.apply(320.0, inputs) and src.in_use(320.0) == 'topics'
    assert inputs.sea(320.0) == SpectralSea(3.5, 12.0, 3.3)                # the gamma parameter again
    # The regular pair counts as fresh topics too (sea_mode auto), a lone half of a pair does not.
    src2, inputs2 = rule('auto')
    offer_topic(src2, inputs2, 'frequency', 0.6, 0.0)
    assert src2.in_use(0.0) == 'imu'
    offer_topic(src2, inputs2, 'amplitude', 0.5, 0.0)
    assert src2.in_use(0.0) == 'topics' and src2.in_use(5.1) == 'imu'
    src2.configure(sea_mode='spectral')
    assert src2.in_use(0.0) == 'imu'                                       # spectral mode ignores the regular pair
    src2.configure(sea_mode='regular')
    assert src2.in_use(1e6) == 'topics'        # the estimate is a spectral sea: regular mode keeps the topics


def test_topics_source_never_feeds_the_estimate(vessel):
    src, inputs = rule('topics')
    src.offer(estimate(300.0), vessel)
    assert not src.apply(301.0, inputs) and inputs.sea(301.0) is None and src.in_use(301.0) == 'topics'


def test_stability_status_levels_and_evidence(vessel):
    assert STATUS_KINDS == ('resonance', 'inputs', 'model', 'stability', 'guidance', 'parametric_roll', 'quiescence')
    assert status_name('/ship1/rollyaw_node', 'stability') == 'ship1/rollyaw_node: stability'
    warn = stability_status(estimate(600.0, stability='warn'), 4.0, 0.1, 1200.0, 30.0, True)
    assert warn.level == WARN and warn.message.startswith('GM differs from the vessel file: GM 3.2 +/- 0.1 m')
    values = dict(warn.values)
    assert values['gm_m'] == 3.2 and values['gm_sigma_m'] == 0.1 and values['gm_file_m'] == 4.0
    assert values['window_s'] == 600.0 and values['verdict'] == 'warn' and values['gm_tolerance'] == 0.1
    assert stability_status(estimate(600.0, stability='ok'), 4.0, 0.1, 1200.0, 30.0, True).level == OK
    unknown = stability_status(estimate(600.0), 4.0, 0.1, 1200.0, 30.0, True)
    assert unknown.level == STALE and unknown.message.startswith('GM unknown: ')
    assert stability_status(None, 4.0, 0.1, 1200.0, 30.0, True).level == STALE
    assert 'use_imu is false' in stability_status(estimate(1.0), 4.0, 0.1, 1200.0, 30.0, False).message
    assert 'sea_estimate_period is 0' in stability_status(None, 4.0, 0.1, 1200.0, 0.0, True).message
    # fitted from the roll alone (no heading): a verdict the status does not pass on, an estimate not run on
    alone = replace(estimate(600.0, stability='warn'), heading_used=False)
    judged = stability_status(alone, 4.0, 0.1, 1200.0, 30.0, True)
    assert judged.level == STALE and judged.message.startswith('GM not judged: fitted from the roll alone')
    assert dict(judged.values)['verdict'] == 'warn' and alone.from_roll_alone
    assert not replace(alone, valid=False).from_roll_alone
    hs, tp, gamma, why = usable(alone, vessel)
    assert hs is None and 'from the roll alone' in why
    src, _ = rule('imu')
    assert not src.offer(alone, vessel) and src.offer(estimate(630.0), vessel)


def test_the_estimate_table_row():
    row = estimate_row(estimate(600.0, stability='warn'), True)
    got = dict(zip(ESTIMATE_FIELDS, row))
    assert len(row) == len(ESTIMATE_FIELDS) and not {'reason', 'stability', 'stability_message'} & set(got)
    assert got['t_s'] == 600.0 and got['valid'] == 1.0 and got['hs_m'] == 2.0 and got['gm_sigma_m'] == 0.1
    assert got['stability_level'] == 1.0 and got['in_use'] == 1.0
    assert math.isnan(dict(zip(ESTIMATE_FIELDS, estimate_row(SeaStateEstimate(), False)))['hs_m'])


def test_worker_schedule(vessel):
    p = dict(P.defaults(), sea_estimate_period=30.0)
    w = EstimateWorker(vessel, p, worker=InlineWorker)
    assert not w.due(0.0)                                   # no samples yet
    w.add(0.0, 0.01, 0.2)
    assert not w.due(0.5) and not w.due(30.4) and w.due(30.5)
    assert w.submit(30.5) and w.busy() is False
    est = w.poll()
    assert not est.valid and est.reason.startswith('window too short') and not w.due(60.0) and w.due(60.5)
    w.configure(dict(p, sea_estimate_period=0.0, gm_tolerance=0.2))
    assert not w.due(1000.0) and w.estimator.options.gm_tolerance == 0.2
    w.shutdown()


def test_parameter_rules():
    d = P.defaults()
    assert d['sea_state_source'] == 'auto' and d['sea_window'] == 1200.0 and d['sea_min_window'] == 300.0
    assert d['sea_estimate_period'] == 30.0 and d['gm_tolerance'] == 0.1
    assert P.check(dict(d, sea_state_source='auto'), ['sea_state_source'], load=False)[0] == []
    assert 'needs sea_mode auto or spectral' in P.check(dict(d, sea_state_source='imu', sea_mode='regular'),
                                                         ['sea_mode'], load=False)[0][0]
    assert P.check(dict(d, sea_state_source='auto', sea_mode='regular'), ['sea_mode'], load=False)[0] == []
    assert 'must be <= sea_window' in P.check(dict(d, sea_min_window=600.0, sea_window=400.0),
                                              ['sea_window'], load=False)[0][0]
    assert 'expected one of topics, imu, auto' in P.check(dict(d, sea_state_source='radar'),
                                                          ['sea_state_source'], load=False)[0][0]
