"""rollyaw_node parameters at runtime: valid changes are accepted and take effect without a restart, invalid
ones are refused with a reason and leave the old value; both directly and over the parameter service (the
path ``ros2 param set`` takes).
"""
import math

import numpy as np
import pytest
import yaml
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from test_node_harness import values

from rollyaw_ros.io.vessel_file import vessel_from_dict, vessel_to_dict, write_vessel
from rollyaw_ros.ros.convert import level_of, table_columns


def _set(rig, **changes):
    return rig.node.set_parameters([Parameter(k, value=v) for k, v in changes.items()])


def _period(rig, key, samples=12):
    """Median spacing (s) of the header stamps of the next ``samples`` messages on ``key``: the publisher's own
    period, robust to when this process happens to receive them on a busy machine.
    """
    n0 = rig.probe.count(key)
    assert rig.until(lambda: rig.probe.count(key) >= n0 + samples + 1, timeout=10.0)
    stamps = [m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for _, m in rig.probe.got[key][n0 + 1:]]
    return float(np.median(np.diff(stamps)))


def _narrow_vessel(tmp_path, vessel, keep_from):
    """A copy of ``vessel`` whose table starts at ``keep_from`` rad/s, written as a vessel file."""
    doc = vessel_to_dict(vessel)
    cols = doc['coefficients']['columns']
    doc['coefficients']['rows'] = [r for r in doc['coefficients']['rows'] if r[cols.index('omega')] >= keep_from]
    doc['name'] = f'narrow {keep_from}'
    return write_vessel(vessel_from_dict(doc, source='narrow'), tmp_path / f'narrow_{keep_from}.yaml')


def test_valid_changes_take_effect_without_restart(rig, vessel, tmp_path):
    rig.sea(0.40, 0.5)
    p = rig.probe
    # Timing: the state rate follows update_rate.
    assert _set(rig, update_rate=5.0)[0].successful
    slow = _period(rig, 'state', samples=4)
    assert _set(rig, update_rate=50.0)[0].successful
    fast = _period(rig, 'state')
    assert 0.1 < slow < 0.4 and 0.01 < fast < 0.04, (slow, fast)          # 5 Hz, then 50 Hz: a factor 10
    # Forecast layout follows horizon and step.
    assert all(r.successful for r in _set(rig, forecast_horizon=10.0, forecast_step=0.5))
    assert rig.until(lambda: p.last('forecast').width == 20)
    np.testing.assert_allclose(table_columns(p.last('forecast'))['t_offset_s'], 0.5 * np.arange(1, 21))
    # frame_id: the state, the forecast and the RAO.
    assert _set(rig, frame_id='hull')[0].successful
    assert rig.until(lambda: p.last('state').header.frame_id == 'hull' and p.last('forecast').header.frame_id
                     == 'hull')
    p.sea(0.41)
    assert rig.until(lambda: p.last('rao').header.frame_id == 'hull')
    # Case A keeps fewer terms; custom uses the threshold (set atomically with the case).
    assert _set(rig, case='A')[0].successful
    st = rig.fresh_status('model', lambda s: values(s)['case'] == 'A')
    assert float(values(st)['threshold']) == 1.0
    assert set(values(st)['present_terms'].split()) < {'b44', 'c44', 'a46', 'b46', 'a64', 'b64', 'b66'}
    assert rig.node.core.estimator.filter.threshold == 1.0
    result = rig.node.set_parameters_atomically([Parameter('case', value='custom'),
                                                 Parameter('threshold', value=0.05)])
    assert result.successful
    st = rig.fresh_status('model', lambda s: values(s)['case'] == 'custom')
    assert float(values(st)['threshold']) == 0.05 and rig.node.core.estimator.filter.threshold == 0.05
    # Resonance thresholds: a 0.5 deg warning angle turns 0.40 rad/s (8.4 deg predicted) into WARN.
    assert _set(rig, roll_warning_angle=0.01)[0].successful
    st = rig.fresh_status('resonance', lambda s: level_of(s) == 1)
    assert 'warning angle' in st.message
    assert rig.until(lambda: p.last('resonance').data is True)
    assert _set(rig, roll_warning_angle=0.2618)[0].successful
    assert rig.until(lambda: p.last('resonance').data is False)
    # Filter noise: applied to the running filter.
    assert _set(rig, roll_sigma=0.02)[0].successful
    assert rig.node.core.estimator.filter.config.roll_sigma == 0.02
    # Which filter: a change restarts it from its prior; spectral-filter settings reach it; a fraction of a
    # component is refused.
    assert rig.node.core.estimator.kind == 'spectral'
    assert _set(rig, filter_model='group')[0].successful and rig.node.core.estimator.kind == 'group'
    assert _set(rig, filter_model='spectral')[0].successful and rig.node.core.estimator.kind == 'spectral'
    assert _set(rig, components=6)[0].successful and rig.node.core.estimator.filter.config.components == 6
    assert not _set(rig, components=6.5)[0].successful
    # Another vessel file (here: the default's table from 0.35 rad/s) is loaded and used.
    narrow = _narrow_vessel(tmp_path, vessel, 0.35)
    assert _set(rig, vessel=str(narrow))[0].successful
    st = rig.fresh_status('model', lambda s: values(s)['vessel'] == 'narrow 0.35')
    assert rig.node.core.estimator.filter.vessel.omega_range[0] == pytest.approx(0.4)


@pytest.mark.parametrize('change, words', [
    ({'roll_limit_angle': 0.1}, 'must be >= roll_warning_angle'),
    ({'case': 'D'}, 'expected one of'),
    ({'frame_id': '/base_link'}, "not start with '/'"),
    ({'frame_id': ''}, 'non-empty'),
    ({'vessel': 'no_such_vessel.yaml'}, 'vessel file not found'),
    ({'update_rate': 1000.0}, 'out of range'),
    ({'resonance_band': float('nan')}, 'out of range'),
    ({'forecast_step': 0.01}, 'more than 600 rows'),
    ({'update_rate': 'thirty'}, 'Wrong parameter type'),  # a string for a double (one rcl reads as a number is taken)
])
def test_invalid_changes_are_refused_with_a_reason(rig, change, words):
    rig.sea(0.40, 0.5)
    name, value = next(iter(change.items()))
    before = rig.node.get_parameter(name).value
    result = _set(rig, **change)[0]
    assert not result.successful and words in result.reason, result.reason
    assert rig.node.get_parameter(name).value == before
    assert rig.node.core.values[name] == before
    n = rig.probe.count('state')
    assert rig.until(lambda: rig.probe.count('state') > n + 2)        # still running as before


def test_vessel_whose_table_excludes_the_current_frequency_is_refused(rig, vessel, tmp_path):
    rig.sea(0.40, 0.5)
    before = rig.node.core.vessel
    narrow = _narrow_vessel(tmp_path, vessel, 0.5)
    result = _set(rig, vessel=str(narrow))[0]
    assert not result.successful
    assert 'current wave frequency 0.4 rad/s is outside the table' in result.reason
    assert rig.node.core.vessel is before and rig.node.core.estimator.filter.vessel is before   # nothing changed


def test_parameter_service_path(rig):
    """What ``ros2 param set /rollyaw_node ...`` does: the SetParameters service."""
    client = AsyncParameterClient(rig.probe.node, 'rollyaw_node')
    assert rig.until(lambda: client.services_are_ready(), timeout=5.0)

    def call(**changes):
        future = client.set_parameters([Parameter(k, value=v) for k, v in changes.items()])
        assert rig.until(future.done, timeout=5.0)
        return future.result().results

    ok = call(resonance_band=0.2)
    assert ok[0].successful and rig.node.core.values['resonance_band'] == 0.2
    bad = call(roll_warning_angle=1.0)          # above the 0.5236 rad limit
    assert not bad[0].successful and 'roll_limit_angle' in bad[0].reason
    assert rig.node.core.values['roll_warning_angle'] == pytest.approx(0.2618)


def test_declared_with_descriptors_and_ranges(rig):
    d = rig.node.describe_parameters(['update_rate', 'case', 'roll_warning_angle'])
    assert d[0].floating_point_range[0].from_value == 0.1 and d[0].floating_point_range[0].to_value == 200.0
    assert 'Hz' in d[0].description
    assert 'A, B, C, full, custom' in d[1].additional_constraints
    assert d[2].floating_point_range[0].to_value == pytest.approx(math.pi)


def _big_vessel(tmp_path, vessel, rows, name='fine table'):
    """The default vessel's table interpolated onto ``rows`` frequencies: a large, valid vessel file."""
    doc = vessel_to_dict(vessel)
    old = np.array(doc['coefficients']['rows'], dtype=float)
    omega = np.linspace(0.3, 1.2, rows)
    table = np.column_stack([omega] + [np.interp(omega, old[:, 0], old[:, i]) for i in range(1, old.shape[1])])
    doc['coefficients']['rows'] = table.tolist()
    doc['name'] = name
    path = tmp_path / f'fine_{rows}.yaml'
    path.write_text(yaml.dump(doc, Dumper=getattr(yaml, 'CSafeDumper', yaml.SafeDumper)))   # libyaml: 10x faster
    return path


def test_a_slow_vessel_file_loads_behind_while_the_state_keeps_coming(rig, vessel, tmp_path):
    rig.sea(0.40, 0.5)
    path = _big_vessel(tmp_path, vessel, 8000)                 # ~2 MB: about 0.9 s of YAML parsing here
    assert _set(rig, vessel_max_bytes=4 * 1024 * 1024)[0].successful
    active = rig.node.core.vessel
    result = _set(rig, vessel=str(path))[0]
    assert result.successful, result.reason                   # accepted at once (the load goes on behind)
    assert rig.node.core.vessel is active                         # the old vessel stays active meanwhile
    n0 = rig.probe.count('state')
    loading = rig.fresh_status('model', lambda s: 'vessel_loading' in values(s) or values(s)['vessel'] ==
                               'fine table', timeout=20)
    assert values(loading)['vessel_loading'] == str(path)     # reported while it loads
    assert rig.until(lambda: rig.probe.count('state') >= n0 + 5 or rig.node.core.ship.loading is None, timeout=20)
    assert rig.node.core.ship.loading is not None                      # 5 states published while the file was parsed
    st = rig.fresh_status('model', lambda s: values(s)['vessel'] == 'fine table', timeout=20)
    assert 'vessel_loading' not in values(st) and 'vessel_load_error' not in values(st)
    assert rig.node.core.estimator.filter.vessel.name == 'fine table'
    assert rig.node.get_parameter('vessel').value == str(path)


def test_a_slow_vessel_file_that_fails_is_set_back_and_reported(rig, vessel, tmp_path):
    rig.sea(0.40, 0.5)
    before, active = rig.node.get_parameter('vessel').value, rig.node.core.vessel
    junk = tmp_path / 'junk.yaml'
    junk.write_text('values: [' + ', '.join(['1.5'] * 40_000) + ']\n')     # 200 kB of valid YAML, not a vessel
    assert _set(rig, vessel=str(junk))[0].successful
    st = rig.fresh_status('model', lambda s: 'vessel_load_error' in values(s), timeout=20)
    error = values(st)['vessel_load_error']
    assert error.startswith('vessel: ') and len(error) <= 400
    assert rig.until(lambda: rig.node.get_parameter('vessel').value == before)
    assert rig.node.core.vessel is active and int(values(st)['filter_recoveries']) == 0
    # A file above vessel_max_bytes is refused before it is read, at once.
    assert _set(rig, vessel_max_bytes=100_000)[0].successful
    result = _set(rig, vessel=str(junk))[0]
    assert not result.successful and 'more than the limit of 100000 bytes' in result.reason


def test_refusal_reasons_are_bounded_and_quote_only_an_excerpt(rig):
    """Issue 15: `case` set to 100,000 x 'A' echoed a 100 kB reason."""
    for name, value in (('case', 'A' * 100_000), ('frame_id', 'x y' * 30_000), ('hardware_id', 'h' * 100_000),
                        ('vessel', '/nonexistent/' + 'v' * 100_000)):
        result = _set(rig, **{name: value})[0]
        assert not result.successful and len(result.reason) <= 400, (name, len(result.reason))
        assert value[:100] not in result.reason                      # at most a short excerpt of it
    st = rig.fresh_status('inputs')
    assert all(len(kv.value) <= 400 for kv in st.values) and len(st.message) <= 400


@pytest.mark.parametrize('rig', [{'vessel_dirs': ['config/vessels']}], indirect=True)
def test_vessel_outside_vessel_dirs_is_refused_without_reading_it(rig, vessel, tmp_path):
    """The remotely settable ``vessel`` loads only from ``vessel_dirs`` (read-only): a file elsewhere, or a
    link inside pointing out, is refused before it is opened -- a FIFO, which blocks whoever opens it, is
    refused at once.
    """
    import os
    rig.sea(0.40, 0.5)
    fifo = tmp_path / 'not_read.yaml'
    os.mkfifo(fifo)
    good = _narrow_vessel(tmp_path, vessel, 0.35)           # a valid vessel file, but outside vessel_dirs
    for path in (fifo, good):
        result = _set(rig, vessel=str(path))[0]
        assert not result.successful and 'outside vessel_dirs' in result.reason, result.reason
    assert rig.node.core.vessel.name == vessel.name and rig.node.core.ship.loading is None
    refused = _set(rig, vessel_dirs=[str(tmp_path)])[0]
    assert not refused.successful and 'read-only' in refused.reason
    assert rig.node.get_parameter('vessel_dirs').value == ['config/vessels']
    # a bare name of the shipped files is inside the default directories
    assert _set(rig, vessel='baghfalaki2012_150m_viscous.yaml')[0].successful
    assert rig.until(lambda: rig.node.core.vessel.viscous is not None)


def test_whole_number_parameters_are_integers(rig):
    d = {p.name: p for p in rig.node.describe_parameters(['components', 'inflate_after', 'reset_after',
                                                          'vessel_max_bytes'])}
    for name in ('components', 'inflate_after', 'reset_after', 'vessel_max_bytes'):
        assert d[name].type == Parameter.Type.INTEGER.value and d[name].integer_range, name
        assert isinstance(rig.node.get_parameter(name).value, int)
    assert not _set(rig, components=6.0)[0].successful              # a double for an integer: refused by rclpy


def test_a_number_for_a_double_parameter_is_that_number(tmp_path):
    """``update_rate: 10`` in a params file is rcl's INTEGER: rclpy alone refused it and the node did not start
    ("Trying to set parameter 'update_rate' to '10' of type 'INTEGER', expecting type 'DOUBLE'"); so did
    ``ros2 param set ... forecast_horizon 20`` at run time, and ``ros2 param set ... threshold 1e-3`` (a STRING
    after ros2cli's YAML 1.1). The replay read the same file's 10 as 10.0.
    """
    import rclpy

    from rollyaw_ros.ros.node import RollYawNode
    path = tmp_path / 'params.yaml'
    path.write_text('rollyaw_node:\n  ros__parameters:\n    update_rate: 10\n    forecast_horizon: 3e1\n'
                    '    forecast_step: 1\n    diagnostic_period: 2\n')
    ctx = rclpy.Context()
    rclpy.init(args=['--ros-args', '--params-file', str(path)], context=ctx)
    try:
        node = RollYawNode(context=ctx)
        try:
            for name, want in (('update_rate', 10.0), ('forecast_horizon', 30.0), ('forecast_step', 1.0)):
                p = node.get_parameter(name)
                assert p.type_ == Parameter.Type.DOUBLE and p.value == want and node.core.values[name] == want
            result = node.set_parameters([Parameter('forecast_horizon', value=20)])[0]
            assert result.successful, result.reason
            assert node.get_parameter('forecast_horizon').value == 20.0
            assert isinstance(node.core.values['forecast_horizon'], float)
            assert not node.set_parameters([Parameter('forecast_horizon', value=2000)])[0].successful  # range
            # ros2 param set reads its value as YAML 1.1: `... threshold 1e-3` arrives as the STRING '1e-3'
            assert node.set_parameters([Parameter('threshold', value='1e-3')])[0].successful
            assert node.get_parameter('threshold').value == 0.001 and node.core.values['threshold'] == 0.001
            result = node.set_parameters_atomically([Parameter('forecast_step', value=2),
                                                     Parameter('threshold', value='2e-2')])    # SetParametersAtomically
            assert result.successful and node.core.values['forecast_step'] == 2.0
            assert node.core.values['threshold'] == 0.02
            for text in ('abc', 'nan', 'true', ''):
                result = node.set_parameters([Parameter('forecast_horizon', value=text)])[0]
                assert not result.successful and node.get_parameter('forecast_horizon').value == 20.0, text
        finally:
            node.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)
