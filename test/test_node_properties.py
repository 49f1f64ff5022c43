"""Property tests (hypothesis) of the node-side validators: every Float64 value, IMU message and parameter
value either is refused with a short reason or yields a value inside its documented physical bounds; and a
filter fed any sequence of accepted sea states stays finite (issue 15: no input may stop the node).
"""
import math

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as hs
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64

from rollyaw_ros.app import parameters as P
from rollyaw_ros.app.frames import quaternion_from_roll_yaw
from rollyaw_ros.app.inputs import (
    MAX_AMPLITUDE_M,
    MAX_PITCH_RAD,
    MAX_ROLL_RAD,
    REJECT_CLASSES,
    InputCounters,
    check_amplitude,
    check_frequency,
    check_imu,
)
from rollyaw_ros.app.response import ResponseCache
from rollyaw_ros.app.runner import FilterRunner
from rollyaw_ros.core.errors import MAX_MESSAGE
from rollyaw_ros.core.seastate import RegularWave
from rollyaw_ros.estimation.filter_config import SpectralFilterConfig
from rollyaw_ros.io.vessel_file import default_vessel
from rollyaw_ros.ros.convert import imu_roll_yaw

VESSEL = default_vessel()
CACHE = ResponseCache(VESSEL, 'C')
ANY_FLOAT = hs.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True, width=64)
# Floats a fuzzer would send: anything, plus the interesting edges.
EDGES = hs.sampled_from([0.0, -0.0, 5e-324, -5e-324, 1e-300, 1e308, -1e308, 1.7976931348623157e308, 0.3, 1.2,
                         1.2 + 1e-9, 0.3 - 2e-9, 30.0, 30.000000001, math.nan, math.inf, -math.inf])
FLOATS = hs.one_of(ANY_FLOAT, EDGES)


def _refusal(bad):
    cls, reason = bad
    assert cls in REJECT_CLASSES and isinstance(reason, str) and 0 < len(reason) <= MAX_MESSAGE
    return cls


@given(FLOATS)
def test_frequency_is_refused_or_inside_the_table_and_usable(x):
    value, bad = check_frequency(Float64(data=x).data, VESSEL, '/a/very/long/remapped/topic/name')
    if bad:
        assert value is None and _refusal(bad).startswith('frequency_')
        return
    lo, hi = VESSEL.omega_range
    assert math.isfinite(value) and lo - 1e-9 <= value <= hi + 1e-9
    r = CACHE.get(value)
    assert all(math.isfinite(v) for v in r.rao_row)


@given(FLOATS)
def test_amplitude_is_refused_or_physical(x):
    value, bad = check_amplitude(Float64(data=x).data)
    if bad:
        assert value is None and _refusal(bad).startswith('amplitude_')
        return
    assert value == 0.0 or 1e-6 <= value <= MAX_AMPLITUDE_M
    assert value == (0.0 if x < 1e-6 else x)


QUATERNION = hs.tuples(FLOATS, FLOATS, FLOATS, FLOATS)
COVARIANCE = hs.lists(hs.one_of(FLOATS, hs.just(-1.0), hs.just(0.0)), min_size=9, max_size=9)


@given(QUATERNION, COVARIANCE, hs.sampled_from(['enu', 'ned']))
def test_any_imu_message_is_refused_or_gives_bounded_angles(q, cov, convention):
    msg = Imu()
    o = msg.orientation
    o.x, o.y, o.z, o.w = q
    msg.orientation_covariance = [float(c) for c in cov]
    angles, bad = imu_roll_yaw(msg, convention, '/ship/imu')
    if bad:
        assert angles is None and _refusal(bad).startswith('imu_')
        return
    roll, yaw = angles
    assert math.isfinite(roll) and math.isfinite(yaw)
    assert abs(roll) <= MAX_ROLL_RAD and -math.pi <= yaw <= math.pi


@given(hs.floats(-1.5, 1.5), hs.floats(-0.75, 0.75), hs.floats(-3.14, 3.14), hs.floats(0.0, 1.0),
       hs.sampled_from([1.0, -1.0]), hs.floats(0.95, 1.05))
def test_a_valid_attitude_is_accepted_and_read_back(roll, pitch, yaw, var, sign, scale):
    q = tuple(sign * scale * c for c in quaternion_from_roll_yaw(roll, yaw, pitch))
    angles, bad = check_imu(q, [var, 0, 0, 0, var, 0, 0, 0, var])
    assert bad is None
    assert angles[0] == pytest.approx(roll, abs=1e-9)
    assert math.remainder(angles[1] - yaw, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    assert abs(pitch) <= MAX_PITCH_RAD


class _Float(float):
    """A float that is not of type float: check_imu takes it by the element-by-element path (is_float)."""


def _generic(values):
    """The values as a list that only the generic, element-by-element path of check_imu takes."""
    return [_Float(v) if type(v) is float else v for v in values]


@settings(max_examples=300)
@given(hs.lists(hs.one_of(FLOATS, hs.booleans(), hs.integers(-3, 3)), min_size=3, max_size=10),
       hs.lists(hs.one_of(FLOATS, hs.booleans(), hs.integers(-3, 3)), min_size=8, max_size=10),
       hs.sampled_from(['enu', 'ned']))
def test_the_fast_paths_of_check_imu_answer_as_the_generic_one(quaternion, covariance, convention):
    """A float64 array (rclpy's fixed-size fields) and a tuple of floats (the node's quaternion) are checked as a
    list of the same values is, bools and ints included: the same angles or the same refusal.
    """
    expect = check_imu(_generic(quaternion), _generic(covariance), convention, with_pitch=True)
    tup = tuple(quaternion)
    floats = all(type(c) is float for c in covariance)
    as_array = np.array(covariance, dtype=np.float64) if floats else covariance
    got = check_imu(tup, as_array, convention, with_pitch=True)
    assert got == expect or (got[0] is not None and expect[0] is not None and
                             all(a == b or (math.isnan(a) and math.isnan(b)) for a, b in zip(got[0], expect[0])))


def _values_for(spec):
    if isinstance(spec.default, bool):
        return hs.one_of(hs.booleans(), hs.integers(), hs.text(max_size=5))
    if isinstance(spec.default, int):
        return hs.one_of(hs.integers(), FLOATS, hs.booleans())
    if isinstance(spec.default, float):
        return hs.one_of(FLOATS, hs.floats(spec.lo, spec.hi), hs.integers(-10, 10), hs.booleans(), hs.text(max_size=3))
    return hs.one_of(hs.text(max_size=300), hs.sampled_from(list(spec.choices or ()) + ['A' * 100_000, 'x\n' * 50]),
                     hs.integers())


@settings(max_examples=300, suppress_health_check=[HealthCheck.too_slow])
@given(hs.data())
def test_parameter_values_are_refused_with_a_short_reason_or_round_trip(data):
    spec = data.draw(hs.sampled_from([s for s in P.SPECS if s.name != 'vessel']))
    value = data.draw(_values_for(spec))
    reasons, vessel = P.check(dict(P.defaults(), **{spec.name: value}), [spec.name])
    assert vessel is None
    if reasons:
        assert all(isinstance(r, str) and len(r) <= MAX_MESSAGE for r in reasons)
        return
    assert type(value) is type(spec.default) or (isinstance(spec.default, float) and type(value) is int)
    if isinstance(value, float):
        # What ros2 param load does with a dumped value: re-read str(value) as YAML. It must stay a double.
        assert isinstance(yaml.safe_load(str(value)), float), value
        assert spec.lo <= value <= spec.hi


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(hs.lists(hs.tuples(hs.sampled_from(['omega', 'amplitude', 'tick', 'imu']), FLOATS, FLOATS),
                min_size=1, max_size=25))
def test_a_filter_fed_only_validated_inputs_stays_finite(events):
    counters = InputCounters()
    run = FilterRunner(counters, (VESSEL, 'C', None), SpectralFilterConfig())
    t = 0.0
    omega, amplitude = 0.4, 0.5
    run.set_sea(t, RegularWave(omega, amplitude))
    for kind, a, b in events:
        t += 0.05
        if kind == 'omega':
            value, bad = check_frequency(a, VESSEL)
            if not bad:
                omega = CACHE.get(value).omega
                run.set_sea(t, RegularWave(omega, amplitude))
        elif kind == 'amplitude':
            value, bad = check_amplitude(a)
            if not bad:
                amplitude = value
                run.set_sea(t, RegularWave(omega, amplitude))
        elif kind == 'imu':
            angles, bad = check_imu(quaternion_from_roll_yaw(math.remainder(a, 1.0) if math.isfinite(a) else 0.0,
                                                             b if math.isfinite(b) and abs(b) < 1e6 else 0.0),
                                    [1e-4] * 9)
            if not bad:
                run.measure(t, *angles)
        else:
            run.tick(t)
        state = run.state(t)
        assert all(math.isfinite(v) for v in (state.roll, state.yaw, state.roll_rate, state.yaw_rate))
        assert all(math.isfinite(v) for row in state.orientation_cov + state.rate_cov for v in row)
    assert counters.recoveries == 0, counters.last_recovery     # validated inputs never need a recovery
