"""Issue 15 over DDS: no input may stop rollyaw_node. The amplitude sequence that stopped rollyaw/state for
good (frequency 0.40, amplitudes 0.5, 5e-324, 1e308), a poisoned filter, and pending inputs after a fault.
"""
import math
import time

import numpy as np
import pytest
from fuzz_inputs import TOPICS, fuzz_messages, make_message
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64
from test_node_harness import rao_fields, values


def _stamps(rig, key, n0):
    return [m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for _, m in rig.probe.got[key][n0:]]


def _state_keeps_coming(rig, count=10):
    n0 = rig.probe.count('state')
    assert rig.until(lambda: rig.probe.count('state') >= n0 + count, timeout=10.0), 'rollyaw/state stopped'
    for _, m in rig.probe.got['state'][n0:]:
        assert all(math.isfinite(c) for c in m.orientation_covariance), m.orientation_covariance
        assert all(math.isfinite(c) for c in (m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w))
    return np.diff(_stamps(rig, 'state', n0))


def test_tiny_then_huge_amplitude_does_not_stop_the_state(rig):
    p = rig.probe
    rig.sea(0.40, 0.5)
    for value in (5e-324, 1e308):
        p.amp.publish(Float64(data=value))
    _state_keeps_coming(rig)
    assert rig.node.core.counters.faults == 0, rig.node.core.counters.last_fault
    # A later valid amplitude is used.
    p.amp.publish(Float64(data=0.4))
    assert rig.until(lambda: rig.node.core.estimator.filter.amplitude == 0.4)
    _state_keeps_coming(rig)
    std = float(values(rig.fresh_status('model', lambda s: 'roll_std_rad' in values(s)))['roll_std_rad'])
    assert math.isfinite(std) and std > 0
    assert rig.node.core.counters.faults == 0, rig.node.core.counters.last_fault


def test_tiny_then_largest_valid_amplitude_keeps_a_finite_filter(rig):
    p = rig.probe
    rig.sea(0.40, 0.5)
    for value in (5e-324, 30.0, 5e-324, 0.0, 30.0):
        p.amp.publish(Float64(data=value))
        _state_keeps_coming(rig, 2)
    assert rig.until(lambda: rig.node.core.estimator.filter.amplitude == 30.0)
    assert np.all(np.isfinite(rig.node.core.estimator.filter.P))
    assert rig.node.core.counters.faults == 0, rig.node.core.counters.last_fault


@pytest.mark.parametrize('rig', [{'filter_model': 'spectral'}, {'filter_model': 'group'}], indirect=True,
                         ids=['spectral', 'group'])
def test_a_non_finite_covariance_is_recovered_on_the_next_tick(rig):
    rig.sea(0.40, 0.5)
    _state_keeps_coming(rig, 2)
    f = rig.node.core.estimator.filter                         # what an arithmetic fault would leave behind:
    (f._kf.P if hasattr(f, '_kf') else f._P)[0, 0] = math.nan     # (group filter, spectral filter)
    _state_keeps_coming(rig)
    assert np.all(np.isfinite(rig.node.core.estimator.filter.P))
    model = values(rig.fresh_status('model', lambda s: 'filter_recoveries' in values(s)))
    assert int(model['filter_resets']) + int(model['filter_recoveries']) == 1     # counted once
    assert math.isfinite(float(model['roll_std_rad']))


def test_a_failing_filter_is_rebuilt_counted_and_pending_inputs_applied(rig):
    """The issue's failure mode: every prediction raised (OverflowError) and the pending valid amplitude was
    never applied. Now the filter is rebuilt from the latest valid sea state, the fault is counted as a
    recovery (not an internal fault) and the state keeps coming.
    """
    rig.sea(0.40, 0.5)
    _state_keeps_coming(rig, 2)
    est = rig.node.core.estimator

    def overflow(now):
        raise OverflowError('Numerical result out of range')
    est.advance = overflow                                # this estimator can no longer predict
    rig.probe.amp.publish(Float64(data=0.7))              # applied alone after sea_pair_timeout (pair rule)
    _state_keeps_coming(rig)
    assert rig.until(lambda: rig.node.core.estimator.filter.amplitude == 0.7)
    assert rig.node.core.estimator is not est and rig.node.core.estimator.filter.amplitude == 0.7
    assert int(values(rig.fresh_status('inputs'))['internal_faults']) == 0
    model = values(rig.fresh_status('model', lambda s: 'filter_recoveries' in values(s)))
    assert int(model['filter_recoveries']) == 1
    assert model['last_filter_recovery'] == 'prediction failed: OverflowError: Numerical result out of range'


DEEP = {f'qos_overrides./{name}.subscription.depth': 200 for _, name in TOPICS.values()}


# The guidance worker runs under the fuzz too, on a coarse polar table (3 speeds x 4 angles, not 11 x 24: the
# default table's 4 s of CPU in a worker thread would only slow the test; test_node_underway checks its advice).
COARSE_GUIDANCE = dict(guidance_max_speed=4.0, guidance_speed_step=2.0, guidance_angle_step=math.pi / 2)


@pytest.mark.parametrize('rig', [dict(DEEP, update_rate=20.0, **COARSE_GUIDANCE)], indirect=True)
def test_topic_fuzz_ten_thousand_mixed_messages(rig):
    """10,000 mixed valid / invalid messages on the nine input topics over DDS (seeded, every rejection class,
    the issue's amplitude sequences, spectral seas in sea_mode auto): no internal fault, no filter recovery,
    the state still at its rate afterwards (from header stamps), and the same RAO for a valid regular sea
    state as before.
    """
    p, node = rig.probe, rig.node
    rig.sea(0.55, 0.5)
    assert rig.until(lambda: p.count('rao') and rao_fields(p.last('rao'))['omega_rad_per_s'] == 0.55)
    before = rao_fields(p.last('rao'))
    c = node.core.counters

    def seen():                                  # messages that reached the node's checks
        return sum(node.core.input_clock.count.values()) + sum(c.rejected.values()) - c.rejected['imu_gated']
    deep, best_effort = QoSProfile(depth=200), QoSProfile(depth=200, reliability=ReliabilityPolicy.BEST_EFFORT)
    quiet = PublisherEventCallbacks(use_default_callbacks=False)       # as the probe's subscriptions
    pubs = {t: p.node.create_publisher(kind, name, best_effort if t in ('imu', 'velocity', 'odom') else deep,
                                       event_callbacks=quiet) for t, (kind, name) in TOPICS.items()}
    assert rig.until(lambda: all(pub.get_subscription_count() for pub in pubs.values()))
    t0 = time.monotonic()
    start, sent = seen(), 0
    for topic, value in fuzz_messages(seed=15, n=10_000, underway=True):
        pubs[topic].publish(make_message(topic, value, p.node.get_clock().now().to_msg()))
        sent += 1
        if sent % 100 == 0:                      # bursts the (overridden, depth 200) reader queues hold
            rig.until(lambda: seen() - start >= sent, timeout=2.0)
    rig.until(lambda: seen() - start >= sent, timeout=2.0)
    elapsed = time.monotonic() - t0
    assert seen() - start >= 9_900, seen() - start          # (a best-effort IMU message may be dropped)
    fuzzed = [k for k in c.rejected if k not in ('imu_gated', 'frequency_nonpositive')]
    assert all(c.rejected[k] > 0 for k in fuzzed), c.rejected
    assert c.faults == 0, c.last_fault
    assert c.recoveries == 0, c.last_recovery
    assert node.core.sea.model.last_error == '', node.core.sea.model.last_error
    periods = _state_keeps_coming(rig)                        # 10 states: 0.5 s at 20 Hz
    assert float(np.median(periods)) == pytest.approx(0.05, rel=0.1), periods
    assert node.set_parameters([Parameter('sea_mode', value='regular')])[0].successful
    rig.sea(0.55, 0.5)
    p.sea(0.55)
    assert rig.until(lambda: rao_fields(p.last('rao'))['omega_rad_per_s'] == 0.55)
    assert rao_fields(p.last('rao')) == before
    assert elapsed < 60.0, elapsed
