"""The node's pieces without DDS: quaternion conversion, IMU checks, parameter rules and the params file,
the per-frequency response cache, the resonance rule and the estimator clock.
"""
import math
import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import Imu

from rollyaw_ros.app import parameters as P
from rollyaw_ros.app.frames import mounting, to_enu
from rollyaw_ros.app.inputs import InputClock, check_amplitude, check_frequency, check_imu
from rollyaw_ros.app.levels import ERROR, OK, WARN
from rollyaw_ros.app.resonance import resonance
from rollyaw_ros.app.response import ResponseCache
from rollyaw_ros.core.groups import classify, group_model, normalize
from rollyaw_ros.core.natfreq import natural_frequencies
from rollyaw_ros.core.rao import compute_rao
from rollyaw_ros.core.seastate import RegularWave
from rollyaw_ros.estimation.estimator import LOCKOUT, Estimator
from rollyaw_ros.estimation.filter_config import GroupFilterConfig, SpectralFilterConfig
from rollyaw_ros.ros.convert import (
    fill_state,
    imu_roll_yaw,
    new_state_message,
    quaternion_from_roll_yaw,
    roll_pitch_yaw,
)

ROOT = Path(__file__).resolve().parent.parent


# ------------------------------------------------------------------------------------------ conversion

def test_quaternions_match_scipy_zyx_and_round_trip():
    rng = np.random.default_rng(3)
    for roll, pitch, yaw in rng.uniform([-3, -1.5, -3], [3, 1.5, 3], size=(200, 3)):
        q = quaternion_from_roll_yaw(roll, yaw, pitch)
        ref = Rotation.from_euler('ZYX', [yaw, pitch, roll]).as_quat()      # (x, y, z, w)
        assert np.allclose(q, ref) or np.allclose(q, -ref)
        assert roll_pitch_yaw(*q) == pytest.approx((roll, pitch, yaw), abs=1e-9)


def test_imu_orientation_checks():
    msg = Imu()
    o = msg.orientation
    o.x, o.y, o.z, o.w = quaternion_from_roll_yaw(0.1, -2.0)
    angles, bad = imu_roll_yaw(msg)
    assert bad is None and angles == pytest.approx((0.1, -2.0))

    def reason(**kw):
        angles, bad = imu_roll_yaw(msg, **kw)
        assert angles is None
        return bad
    o.x, o.y, o.z, o.w = (2 * c for c in quaternion_from_roll_yaw(0.1, -2.0))
    assert reason(topic='/ship/imu') == ('imu_invalid', '/ship/imu: orientation quaternion norm 2 is not 1')
    o.x = math.nan
    assert 'NaN' in reason()[1]
    o.x, o.y, o.z, o.w = 0.0, 0.0, 0.0, 1.0
    msg.orientation_covariance[0] = -1.0
    assert 'no orientation' in reason()[1]
    msg.orientation_covariance[0] = 0.0
    msg.orientation_covariance[8] = -0.5
    assert 'negative variance' in reason()[1]
    msg.orientation_covariance[8] = 0.0
    o.x, o.y, o.z, o.w = quaternion_from_roll_yaw(1.7, 0.0)          # 97 deg: capsized or mis-mounted
    assert reason() == ('imu_out_of_bounds', 'imu: roll 97.4 deg is beyond +/-90 deg (capsized, or a mis-mounted '
                                             'IMU)')
    o.x, o.y, o.z, o.w = quaternion_from_roll_yaw(0.0, 0.0, pitch=0.9)
    assert reason()[0] == 'imu_out_of_bounds' and 'pitch 51.6 deg' in reason()[1]


def _matrix(q):
    return Rotation.from_quat(q).as_matrix()


def test_ned_imu_convention_is_the_same_attitude_as_enu():
    """A NED/FRD orientation converts to the ENU/FLU one of the same physical attitude: R_ENU_FLU =
    T R_NED_FRD S (T the NED->ENU axis swap, S the FLU->FRD flip), checked on rotation matrices (scipy).
    """
    T = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    S = np.diag([1.0, -1.0, -1.0])
    rng = np.random.default_rng(7)
    msg = Imu()
    for roll, pitch, heading in rng.uniform([-1.5, -0.7, -3.1], [1.5, 0.7, 3.1], size=(200, 3)):
        q_ned = Rotation.from_euler('ZYX', [heading, pitch, roll]).as_quat()
        r_enu = T @ _matrix(q_ned) @ S
        yaw_e, pitch_e, roll_e = Rotation.from_matrix(r_enu).as_euler('ZYX')
        o = msg.orientation
        o.x, o.y, o.z, o.w = q_ned
        (r, y), bad = imu_roll_yaw(msg, convention='ned')
        assert bad is None
        assert r == pytest.approx(roll_e, abs=1e-9) and r == pytest.approx(roll, abs=1e-9)
        assert math.remainder(y - yaw_e, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
        assert pitch_e == pytest.approx(-pitch, abs=1e-9)
    # Heading 0 (north) is ENU yaw +pi/2, heading east (pi/2) is ENU yaw 0.
    for heading, yaw in ((0.0, 0.5 * math.pi), (0.5 * math.pi, 0.0), (math.pi, -0.5 * math.pi)):
        o.x, o.y, o.z, o.w = quaternion_from_roll_yaw(0.0, heading)
        got = imu_roll_yaw(msg, convention='ned')[0][1]
        assert math.remainder(got - yaw, 2 * math.pi) == pytest.approx(0, abs=1e-12)


@pytest.mark.parametrize('convention', ['enu', 'ned'])
def test_a_rotated_imu_gives_the_ships_attitude(convention):
    """An IMU mounted with its axes turned by R_SI (ZYX mounting angles, scipy as the independent reference)
    measures R_WI = R_WS R_SI; with the mounting given, check_imu returns the ship's roll, heading and pitch, in
    either convention, for random attitudes and mountings (upside down and 90 deg yaw among them).
    """
    rng = np.random.default_rng(11)
    mounts = [(math.pi, 0.0, 0.0), (0.0, 0.0, 0.5 * math.pi), (0.0, 0.0, -math.pi)]
    mounts += [tuple(m) for m in rng.uniform([-math.pi, -1.5, -math.pi], [math.pi, 1.5, math.pi], size=(30, 3))]
    for mount in mounts:
        correction = mounting(*mount)
        r_si = Rotation.from_euler('ZYX', [mount[2], mount[1], mount[0]])
        for roll, pitch, yaw in rng.uniform([-1.2, -0.6, -3.1], [1.2, 0.6, 3.1], size=(20, 3)):
            r_ws = Rotation.from_euler('ZYX', [yaw, pitch, roll])
            q_wi = (r_ws * r_si).as_quat()                                   # what the rotated IMU reports
            got, bad = check_imu(q_wi, [0.0] * 9, convention, with_pitch=True, mount=correction)
            assert bad is None, bad
            r_e, p_e, y_e = to_enu(roll, pitch, yaw, convention)
            want = (r_e, y_e, p_e)                                           # check_imu's order
            assert got[0] == pytest.approx(r_e, abs=1e-9) and got[2] == pytest.approx(p_e, abs=1e-9)
            assert math.remainder(got[1] - y_e, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
            aligned, refused = check_imu(q_wi, [0.0] * 9, convention, with_pitch=True)   # not the ship's
            assert refused is not None or max(abs(math.remainder(a - b, 2 * math.pi))
                                              for a, b in zip(aligned, want)) > 1e-3
    assert mounting(0.0, 0.0, 0.0) is None                             # aligned: the orientation as it is
    # 90 deg of mounting yaw (x axis to port): the ship's roll is the IMU's pitch, sign and all
    q = Rotation.from_euler('ZYX', [0.5 * math.pi, 0.0, 0.0])
    ship = Rotation.from_euler('ZYX', [0.0, 0.0, 0.1])                # 0.1 rad of roll, heading east
    (r_raw, _, p_raw), _ = check_imu((ship * q).as_quat(), [0.0] * 9, 'enu', with_pitch=True)
    (r, y, p), _ = check_imu((ship * q).as_quat(), [0.0] * 9, 'enu', with_pitch=True,
                             mount=mounting(0.0, 0.0, 0.5 * math.pi))
    assert abs(r_raw) < 1e-9 and p_raw == pytest.approx(-0.1, abs=1e-9)
    assert (r, y, p) == pytest.approx((0.1, 0.0, 0.0), abs=1e-9)


def test_state_message_fills_roll_yaw_axes_and_marks_unused_fields():
    msg = new_state_message('base_link')
    fill_state(msg, msg.header.stamp, 0.1, 1.0, 0.01, 0.02, ((4.0, 0.5), (0.5, 9.0)), ((1.0, 0.1), (0.1, 2.0)))
    assert list(msg.orientation_covariance) == [4.0, 0, 0.5, 0, 1e6, 0, 0.5, 0, 9.0]
    assert list(msg.angular_velocity_covariance) == [1.0, 0, 0.1, 0, 1e6, 0, 0.1, 0, 2.0]
    assert (msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z) == (0.01, 0.0, 0.02)
    assert msg.linear_acceleration_covariance[0] == -1.0


# ------------------------------------------------------------------------------------------ parameters

def test_defaults_are_valid_and_rules_give_reasons():
    values = P.defaults()
    reasons, vessel = P.check(values)
    assert reasons == [] and vessel.omega_range == (0.3, 1.2)
    bad = dict(values, roll_limit_angle=0.1)
    assert 'must be >= roll_warning_angle' in P.check(bad, ['roll_limit_angle'])[0][0]
    assert 'outside [0.1, 200]' in P.check(dict(values, update_rate=0.0), ['update_rate'])[0][0]
    assert 'must be a number' in P.check(dict(values, update_rate='fast'), ['update_rate'])[0][0]
    assert P.case_and_threshold(dict(values, case='custom', threshold=0.2)) == (None, 0.2)
    assert P.case_and_threshold(values) == ('C', None)
    assert P.filter_config(dict(values, roll_sigma=0.1)).roll_sigma == 0.1
    group = dict(values, filter_model='group')
    assert P.filter_config(group).initial_window == GroupFilterConfig().initial_window
    # Process noises are parameters as densities; the filter gets their squares, the PSDs.
    cfg = P.filter_config(group)
    for name, psd in (('roll_accel_psd', 1e-6), ('yaw_accel_psd', 1e-8), ('wave_psd', 1e-6)):
        assert getattr(cfg, name) == pytest.approx(psd, rel=1e-12) == getattr(GroupFilterConfig(), name)
    assert P.filter_config(dict(group, wave_noise=0.01)).wave_psd == pytest.approx(1e-4)
    # A non-zero double below 1e-4 is refused (ros2 param load would read 1e-05 back as a string).
    assert 'at least 0.0001' in P.check(dict(values, threshold=5e-5), ['threshold'])[0][0]
    assert P.check(dict(values, threshold=0.0), ['threshold'])[0] == []
    assert 'expected one of' in P.check(dict(values, case='A' * 100_000), ['case'])[0][0]
    assert len(P.check(dict(values, case='A' * 100_000), ['case'])[0][0]) < 200


def test_params_file_sets_every_parameter_documented_with_unit_or_range():
    path = ROOT / 'config' / 'rollyaw.yaml'
    doc = yaml.safe_load(path.read_text())
    assert list(doc) == ['/**']                       # applies under any node name and namespace
    got = doc['/**']['ros__parameters']
    assert set(got) == set(P.BY_NAME)
    for name, value in got.items():
        default = P.BY_NAME[name].default
        assert type(value) is type(default), f'{name}: {value!r} is not a {type(default).__name__}'
        assert value == pytest.approx(default) if isinstance(default, float) else value == default, name
    # Every parameter line has a comment block right above it (or shares the block of the line above).
    lines = path.read_text().splitlines()
    for i, line in enumerate(lines):
        m = re.match(r'^    (\w+):', line)
        if m:
            j = i - 1
            while j >= 0 and re.match(r'^    \w+:', lines[j]):
                j -= 1
            assert lines[j].strip().startswith('#'), f'{m.group(1)} is not documented where it is set'
    assert P.check(dict(P.defaults(), **got))[0] == []


# ------------------------------------------------------------------------------------------ response cache

def test_response_cache_equals_core_and_is_lru(vessel):
    cache = ResponseCache(vessel, case='C', maxsize=3)
    labels, _ = classify(normalize(vessel.table_coefficients()), 0.01)
    for i, w in enumerate(vessel.omega):
        r = cache.get(float(w))
        assert r.group == labels[i]
    r = cache.get(0.55)
    coef = vessel.coefficients(0.55)
    assert r.Z4c == pytest.approx(complex(compute_rao(coef).Z4c))
    assert r.wn == pytest.approx(float(natural_frequencies(coef).wn))
    assert r.terms == group_model(vessel, 0.55, case='C').terms
    hits = cache.hits
    assert cache.get(0.55 + 1e-12) is r and cache.hits == hits + 1        # same key at 1e-9 rad/s
    for w in (0.6, 0.7, 0.8):
        cache.get(w)
    misses = cache.misses
    cache.get(0.55)                                                         # evicted
    assert cache.misses == misses + 1


def test_response_cache_scalar_path_equals_the_core_everywhere(vessel):
    """The cache's one-frequency evaluation (plain floats, Cramer's rule) against the core's vectorized RAO
    and natural frequencies on 2000 frequencies across the table and every table row.
    """
    cache = ResponseCache(vessel, case='C', maxsize=0)
    w = np.round(np.concatenate([np.linspace(*vessel.omega_range, 2000), vessel.omega]), 9)   # the cache key
    coef = vessel.coefficients(w)
    rao, nat = compute_rao(coef), natural_frequencies(coef)
    for i, omega in enumerate(w):
        r = cache.get(float(omega))
        for got, want in ((r.Z4c, rao.Z4c[i]), (r.Z6c, rao.Z6c[i]), (r.Z4, rao.Z4[i]), (r.Z6, rao.Z6[i]),
                          (r.wn, nat.wn[i]), (r.wnR, nat.wnR[i]), (r.wnI, nat.wnI[i]), (r.wn4, nat.wn4[i])):
            assert abs(got - want) <= 1e-12 * abs(want), (omega, got, want)
    assert cache.get(0.7).model.terms == group_model(vessel, 0.7, case='C').terms


def test_input_rules(vessel):
    assert check_frequency(0.5, vessel) == (0.5, None)
    assert check_frequency(math.nan, vessel)[1][0] == 'frequency_nonfinite'
    assert check_frequency(0.0, vessel)[1][0] == 'frequency_nonpositive'
    assert check_frequency(1.3, vessel, '/sea/omega')[1] == (
        'frequency_out_of_table', '/sea/omega 1.3 rad/s is outside the table of '
        'Baghfalaki, Das & Das (2012) 150 m floating body [0.3, 1.2] rad/s')
    assert check_amplitude(0.0) == (0.0, None) and check_amplitude(30.0) == (30.0, None)
    assert check_amplitude(5e-324) == (0.0, None) and check_amplitude(9.9e-7) == (0.0, None)   # calm
    assert check_amplitude(1e-6) == (1e-6, None)
    assert check_amplitude(-1e-9)[1][0] == 'amplitude_negative'
    assert check_amplitude(math.inf)[1][0] == 'amplitude_nonfinite'
    assert check_amplitude(1e308)[1] == ('amplitude_too_large', 'wave/amplitude 1e+308 m is above the physical '
                                                                'maximum 30 m')
    clock = InputClock(('a',))
    assert clock.age('a', 5.0) == math.inf and clock.stale('a', 5.0, 1.0)
    clock.seen('a', 4.5)
    assert clock.age('a', 5.0) == 0.5 and not clock.stale('a', 5.0, 1.0)


def test_resonance_rule(vessel):
    cache = ResponseCache(vessel, case='C')
    assert resonance(cache.get(0.40), 0.5, 0.1, 0.2618, 0.5236).level == OK
    assert resonance(cache.get(0.40), 1.0, 0.1, 0.2618, 0.5236).level == WARN     # 16.7 deg > 15 deg
    assert resonance(cache.get(0.74), 0.5, 0.1, 0.2618, 0.5236).level == ERROR
    near = resonance(cache.get(0.74), 1e-3, 0.1, 0.2618, 0.5236)
    assert near.level == WARN and 'near resonance' in near.message
    assert resonance(cache.get(0.74), 1e-3, 0.0, 0.2618, 0.5236).level == OK       # band 0: ratio ignored


# ------------------------------------------------------------------------------------------ estimator

def test_estimator_steps_whole_milliseconds_and_survives_clock_jumps(vessel):
    est = Estimator(vessel, RegularWave(0.4, 0.5), 'C', None, SpectralFilterConfig(), now=100.0)
    est.advance(100.0504)
    assert est.filter.t == pytest.approx(0.050) and est.t == pytest.approx(100.050)
    est.advance(100.1006)
    assert est.filter.t == pytest.approx(0.101)                              # remainder carried over
    est.advance(50.0)                                                         # clock went back
    assert est.t == 50.0 and est.filter.t == pytest.approx(0.101)
    assert est.measure(50.05, 0.0, 0.3) is True


def test_estimator_restarts_a_filter_that_overflowed_on_the_unstable_model(vessel):
    est = Estimator(vessel, RegularWave(0.70, 0.5), 'C', None, GroupFilterConfig(), now=0.0, kind='group')
    assert est.filter.model.stability == 'unstable'
    with np.errstate(all='ignore'):
        est.advance(1e6)                      # exp(2 * 0.0065 * 1e6): the covariance overflows
    assert est.resets == 1
    assert np.all(np.isfinite(est.filter.P)) and np.all(np.isfinite(est.state().orientation_cov))


def test_estimator_restarts_after_a_gate_lockout(vessel):
    est = Estimator(vessel, RegularWave(0.40, 0.5), 'C', None, GroupFilterConfig(), now=0.0, kind='group')
    for k in range(20):
        assert est.measure(0.05 * (k + 1), 0.0, 0.0)
    for k in range(LOCKOUT - 1):                      # a confident filter meets a roll of 0.3 rad
        assert not est.measure(1.0 + 0.05 * k, 0.3, 0.0)
    assert est.lockouts == 0 and est.gated_in_a_row == LOCKOUT - 1
    assert est.measure(1.5, 0.3, 0.0)                 # the 10th: restart from the prior, then accepted
    assert est.lockouts == 1 and est.gated_in_a_row == 0 and est.ungated_left == LOCKOUT - 1
    assert est.filter.roll == pytest.approx(0.3, abs=0.02)


@pytest.mark.parametrize('omega, step, rows', [(0.40, 1.0, 30), (0.70, 0.5, 600), (0.74, 2.0, 300), (1.1, 0.05, 20)])
def test_estimator_forecast_rows_are_exact(vessel, omega, step, rows):
    """The published rows (powers of the one-step transition, up to 600 rows, the unstable 0.70 rad/s
    included) equal one independent matrix exponential per horizon; a model switch is picked up.
    """
    est = Estimator(vessel, RegularWave(omega, 0.5), 'C', None, GroupFilterConfig(), now=0.0, kind='group')
    for k in range(1, 30):                                 # some state and covariance structure first
        est.measure(0.05 * k, 0.02 * math.sin(omega * 0.05 * k), 0.1)
    grid = step * np.arange(1, rows + 1)
    want = est.filter.forecast(np.append(grid, grid[-1] + step / 3))   # irregular grid: per-horizon expm
    got = est.forecast(step, rows)
    for g, w in zip(got, (want.roll_rad, want.roll_var, want.yaw_rad, want.yaw_var)):
        np.testing.assert_allclose(g, w[:-1], rtol=1e-8, atol=1e-14)
    est.set_sea(RegularWave(omega + 0.01, 0.5))
    want = est.filter.forecast(np.append(grid, grid[-1] + step / 3))
    np.testing.assert_allclose(est.forecast(step, rows)[1], want.roll_var[:-1], rtol=1e-8)


def test_vessel_dirs_admit_only_files_inside_them(tmp_path):
    """P.check refuses a vessel outside vessel_dirs without opening it (a FIFO would block an open), follows
    symbolic links, and resolves relative entries under the package's share directory.
    """
    import os
    inside, outside = tmp_path / 'ship', tmp_path / 'elsewhere'
    inside.mkdir()
    outside.mkdir()
    src = ROOT / 'config' / 'vessels'
    (inside / 'ship.yaml').write_text((src / 'baghfalaki2012_150m.yaml').read_text())
    (inside / 'baghfalaki2012_table1.csv').write_text((src / 'baghfalaki2012_table1.csv').read_text())
    (inside / 'table_out.yaml').write_text((src / 'baghfalaki2012_150m.yaml').read_text().replace(
        'baghfalaki2012_table1.csv', str(outside / 'table.csv')))
    (outside / 'table.csv').write_text((src / 'baghfalaki2012_table1.csv').read_text())
    os.mkfifo(outside / 'fifo.yaml')
    (inside / 'link.yaml').symlink_to(outside / 'fifo.yaml')
    base = dict(P.defaults(), vessel_dirs=['config/vessels', str(inside)])
    reasons, vessel = P.check(dict(base, vessel=str(inside / 'ship.yaml')))
    assert reasons == [] and vessel is not None
    for path in (outside / 'fifo.yaml', inside / 'link.yaml'):
        reasons, vessel = P.check(dict(base, vessel=str(path)))
        assert vessel is None and len(reasons) == 1 and 'outside vessel_dirs' in reasons[0], reasons
    reasons, vessel = P.check(dict(base, vessel=str(inside / 'table_out.yaml')))   # its CSV lies outside
    assert vessel is None and 'coefficients.csv' in reasons[0] and 'outside vessel_dirs' in reasons[0], reasons
    assert P.check(dict(base, vessel='baghfalaki2012_150m.yaml'))[0] == []      # relative entry: the share dir
    assert 'outside vessel_dirs' in P.check(dict(P.defaults(), vessel=str(inside / 'ship.yaml')))[0][0]
    assert 'vessel_dirs must' in P.check(dict(base, vessel_dirs='config/vessels'))[0][0]


def test_the_log_throttle_lets_one_line_per_period_through_and_counts_the_rest():
    from rollyaw_ros.app.log_throttle import LogThrottle
    now = [0.0]
    throttle = LogThrottle(2.0, clock=lambda: now[0])
    assert throttle.due('a') == '' and throttle.due('b') == ''        # keys are independent
    for t in (0.5, 1.0, 1.999):
        now[0] = t
        assert throttle.due('a') is None
    now[0] = 2.0
    assert throttle.due('a') == ' (3 more since the last report)' and throttle.due('a') is None
    now[0] = 10.0
    assert throttle.due('a') == ' (1 more since the last report)' and throttle.due('b') == ''


def test_the_readme_parameter_table_matches_the_parameters():
    """Every parameter is in the README's table with its type and default, and the table has no other row."""
    text = (ROOT / 'README.md').read_text()
    table = text[text.index('| Parameter | Type | Default |'):]
    table = table[:table.index('\n\n')]
    rows = {}
    for line in table.splitlines()[2:]:
        cells = [c.strip() for c in line.strip().strip('|').split('|')]
        rows[cells[0].strip('`')] = cells
    assert set(rows) == set(P.BY_NAME), set(rows) ^ set(P.BY_NAME)
    kinds = {bool: 'bool', int: 'integer', float: 'double', str: 'string', list: 'string array'}
    for name, spec in P.BY_NAME.items():
        kind, default = rows[name][1], rows[name][2].strip('`')
        assert kind.startswith(kinds[type(spec.default)]), (name, kind)
        if isinstance(spec.default, bool):
            assert default == str(spec.default).lower(), name
        elif isinstance(spec.default, (int, float)):
            assert float(default) == pytest.approx(spec.default, rel=1e-4), name      # as printed
        elif isinstance(spec.default, str) and spec.default:
            assert default == spec.default, name
