"""Issue 16 over DDS: what a ROS integrator relies on. Per-node diagnostics, resolved topic names in messages,
the IMU's optional role, stamped rao / forecast, the NED IMU convention, the '/**' params file and the
``ros2 param dump`` -> ``ros2 param load`` round trip, and QoS chosen by configuration alone.
"""
import math

import numpy as np
import pytest
import yaml
from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import QoSProfile, ReliabilityPolicy
from scipy.spatial.transform import Rotation
from std_msgs.msg import Float64
from test_node_harness import ROOT_CONFIG, Rig, make_executor, rao_fields, spin_for, spin_until, stamp_s, values

from rollyaw_ros.analysis.model_simulation import SeaSimulator
from rollyaw_ros.app import parameters as P
from rollyaw_ros.app.frames import quaternion_from_roll_yaw, roll_pitch_yaw
from rollyaw_ros.app.status import STATUS_KINDS
from rollyaw_ros.ros.convert import level_of

# ------------------------------------------------------------------------------------------ 1. diagnostics

def test_two_namespaced_nodes_give_distinguishable_diagnostics(ros_context):
    one = Rig(ros_context, namespace='ship1', hardware_id='MV One')
    two = Rig(ros_context, namespace='ship2')
    try:
        assert one.name('inputs') == 'ship1/rollyaw_node: inputs'
        assert two.name('resonance') == 'ship2/rollyaw_node: resonance'
        one.sea(0.40, 0.5)                                   # a sea state for ship1 only
        # Both publish on /diagnostics: one listener hears both, each under its own names.
        both = make_executor(ros_context, one.node, two.node, one.probe.node)   # (moves the nodes over)
        p = one.probe
        start = p.count('diagnostics')

        def latest(ship, kind):
            found = p.statuses(f'{ship}/rollyaw_node: {kind}', since=start)
            return found[-1] if found else None
        assert spin_until(both, lambda: all(latest(ship, kind) for ship in ('ship1', 'ship2')
                                            for kind in STATUS_KINDS)
                          and level_of(latest('ship1', 'resonance')) == 0)      # (older messages may be queued)
        assert {latest('ship1', k).hardware_id for k in STATUS_KINDS} == {'MV One'}
        vessel_name = two.node.core.vessel.name                  # the default: the vessel's name
        assert {latest('ship2', k).hardware_id for k in STATUS_KINDS} == {vessel_name}
        assert level_of(latest('ship1', 'resonance')) == 0 and level_of(latest('ship2', 'resonance')) == 3
        both.shutdown(timeout_sec=1.0)
    finally:
        one.close()
        two.close()


def test_renamed_node_names_its_statuses(ros_context):
    rig = Rig(ros_context, cli_args=['--ros-args', '-r', '__node:=roll_monitor'])
    try:
        assert rig.node.get_fully_qualified_name() == '/roll_monitor'
        st = rig.fresh_status('roll_monitor: inputs')
        assert st.name == 'roll_monitor: inputs'
    finally:
        rig.close()


# ------------------------------------------------------------------------------------------ 2. resolved names

def test_messages_name_the_topics_as_remapped(ros_context):
    rig = Rig(ros_context, namespace='ship3', connect=False,
              cli_args=['--ros-args', '-r', 'wave/frequency:=/sea/omega', '-r', 'imu:=sensors/imu'],
              imu_required=True)
    try:
        assert rig.node.topics == {'frequency': '/sea/omega', 'amplitude': '/ship3/wave/amplitude',
                                   'significant_height': '/ship3/wave/significant_height',
                                   'peak_period': '/ship3/wave/peak_period', 'spectrum': '/ship3/wave/spectrum',
                                   'imu': '/ship3/sensors/imu', 'velocity': '/ship3/velocity',
                                   'odom': '/ship3/odom', 'wave_direction': '/ship3/wave/direction'}
        st = rig.fresh_status('inputs')
        assert '/sea/omega never received' in st.message and '/ship3/sensors/imu never received' in st.message
        assert '/ship3/wave/amplitude never received' in st.message
        pub = rig.probe.node.create_publisher(Float64, '/sea/omega', 10)
        assert rig.until(lambda: pub.get_subscription_count() > 0)
        pub.publish(Float64(data=5.0))
        st = rig.fresh_status('inputs', lambda s: int(values(s)['rejected_frequency_out_of_table']) == 1)
        assert '/sea/omega 5 rad/s is outside the table' in st.message
    finally:
        rig.close()


# ------------------------------------------------------------------------------------------ 3. no IMU

def test_without_an_imu_the_inputs_are_ok_unless_one_is_required(ros_context):
    rig = Rig(ros_context)
    try:
        rig.sea(0.40, 0.5)
        st = rig.fresh_status('inputs', lambda s: 'never' not in s.message)
        assert level_of(st) == 0
        assert st.message == 'all inputs fresh; no /imu received (not required): model-only estimate'
        assert values(st)['imu_required'] == 'false'
        model = rig.fresh_status('model')
        assert level_of(model) == 0 and int(values(model)['imu_updates_accepted']) == 0
        # Required: never receiving it is a WARN.
        assert rig.node.set_parameters([Parameter('imu_required', value=True)])[0].successful
        st = rig.fresh_status('inputs', lambda s: level_of(s) == 1)
        assert st.message == '/imu never received'
        # Received, then silent: a lost sensor is a WARN whether required or not.
        assert rig.node.set_parameters([Parameter('imu_required', value=False),
                                        Parameter('imu_timeout', value=0.2)])[0].successful
        rig.probe.publish_imu(0.0, 0.0)
        assert rig.fresh_status('inputs', lambda s: s.message.startswith('/imu stale'))
    finally:
        rig.close()


# ------------------------------------------------------------------------------------------ 4. stamps

def test_rao_and_forecast_are_stamped_and_the_forecast_origin_is_the_state_stamp(rig):
    rig.sea(0.40, 0.5)
    p = rig.probe
    t_before = rig.node.get_clock().now().nanoseconds * 1e-9
    p.sea(0.45)
    assert rig.until(lambda: p.count('rao') and rao_fields(p.last('rao'))['omega_rad_per_s'] == 0.45)
    t_after = rig.node.get_clock().now().nanoseconds * 1e-9
    assert t_before <= stamp_s(p.last('rao')) <= t_after          # stamped when its wave/frequency arrived
    assert p.last('rao').header.frame_id == 'base_link'
    n_state, n_fc = p.count('state'), p.count('forecast')
    assert rig.until(lambda: p.count('forecast') >= n_fc + 20 and p.count('state') >= n_state + 20)
    states = {stamp_s(m) for _, m in p.got['state'][n_state:]}
    forecasts = [stamp_s(m) for _, m in p.got['forecast'][n_fc:]]
    assert all(s in states for s in forecasts[:-1])              # every forecast's origin is a state's stamp
    assert len(set(forecasts)) == len(forecasts)                  # one forecast per tick


# ------------------------------------------------------------------------------------------ 5. NED IMU

def _feed(rigs, vessel):
    """A simulated ship's roll and heading as IMU messages at 20 Hz, in each rig's convention (``rigs``: {rig:
    'enu' or 'ned'}; both fed in the same loop, each spun half of each 50 ms step); returns the angles each
    node's filter was given.
    """
    measured = {rig: [] for rig in rigs}
    for rig, got in measured.items():
        run = rig.node.core.runner
        original = run.measure

        def spy(now, roll, yaw, got=got, original=original):
            got.append((roll, yaw))
            return original(now, roll, yaw)
        run.measure = spy
    sim = SeaSimulator(vessel)
    for _ in range(30):
        x = sim.step(0.40, 0.5, 0.05)
        roll, heading = x[0], 0.3 + x[2]                          # ENU yaw
        for rig, convention in rigs.items():
            if convention == 'ned':                              # the same attitude as a NED/FRD orientation
                q = quaternion_from_roll_yaw(roll, 0.5 * math.pi - heading)
            elif convention != 'enu':                            # an ENU IMU mounted turned by (r, p, y)
                r, p, y = convention
                q = tuple((Rotation.from_euler('ZYX', [heading, 0.0, roll])
                           * Rotation.from_euler('ZYX', [y, p, r])).as_quat())
            else:
                q = quaternion_from_roll_yaw(roll, heading)
            rig.probe.publish_imu(0.0, 0.0, raw=q)
        for rig in rigs:
            spin_for(rig.executor, 0.025)
    for rig, got in measured.items():
        rig.until(lambda got=got: len(got) >= 30, timeout=2.0)
    return [np.array(got) for got in measured.values()]


def test_an_ned_imu_gives_the_same_estimate_as_the_enu_one(ros_context, vessel):
    enu = Rig(ros_context, namespace='enu')
    ned = Rig(ros_context, namespace='ned', imu_convention='ned')
    try:
        for rig in (enu, ned):
            rig.sea(0.40, 0.5)
        a, b = _feed({enu: 'enu', ned: 'ned'}, vessel)
        assert len(a) == len(b) >= 25
        np.testing.assert_allclose(a, b, atol=1e-12)              # the same angles reach the filter
        fa, fb = enu.node.core.estimator.filter, ned.node.core.estimator.filter
        assert fa.accepted == fb.accepted >= 25
        assert fb.roll == pytest.approx(fa.roll, abs=math.radians(0.5))
        assert math.remainder(fb.heading - fa.heading, 2 * math.pi) == pytest.approx(0.0, abs=math.radians(0.5))
        assert fb.heading == pytest.approx(0.3, abs=math.radians(3))
        # Both publish the ENU attitude (REP 103).
        o = ned.probe.last('state').orientation
        assert roll_pitch_yaw(o.x, o.y, o.z, o.w)[2] == pytest.approx(0.3, abs=math.radians(5))
    finally:
        enu.close()
        ned.close()


MOUNT = (math.pi, 0.2, 0.5 * math.pi)       # upside down, pitched up 0.2 rad, x axis to port


def test_a_rotated_imu_with_its_mounting_gives_the_same_estimate_as_an_aligned_one(ros_context, vessel):
    """An IMU mounted upside down, pitched and turned 90 deg: with imu_mounting_* set (here at runtime, as ros2
    param set does) the node's filter gets the ship's angles, the aligned IMU's to rounding.
    """
    aligned = Rig(ros_context, namespace='aligned')
    mounted = Rig(ros_context, namespace='mounted')
    try:
        result = mounted.node.set_parameters([Parameter('imu_mounting_roll', value=MOUNT[0]),
                                              Parameter('imu_mounting_pitch', value=MOUNT[1]),
                                              Parameter('imu_mounting_yaw', value=MOUNT[2])])
        assert all(r.successful for r in result)
        for rig in (aligned, mounted):
            rig.sea(0.40, 0.5)
        a, b = _feed({aligned: 'enu', mounted: MOUNT}, vessel)
        assert len(a) == len(b) >= 25
        np.testing.assert_allclose(b, a, atol=1e-9)
        assert mounted.node.core.counters.imu_accepted == aligned.node.core.counters.imu_accepted >= 25
    finally:
        aligned.close()
        mounted.close()


# ------------------------------------------------------------------------------------------ 6. params file

def test_the_shipped_params_file_applies_under_any_namespace(ros_context, tmp_path):
    doc = yaml.safe_load(ROOT_CONFIG.read_text())
    assert list(doc) == ['/**']
    doc['/**']['ros__parameters'].update(frequency_timeout=7.0, hardware_id='from the file')
    path = tmp_path / 'rollyaw.yaml'
    path.write_text(yaml.safe_dump(doc))
    for ns in ('ship9', 'fleet/ship10'):
        rig = Rig(ros_context, namespace=ns, connect=False, cli_args=['--ros-args', '--params-file', str(path)])
        try:
            got = {name: rig.node.get_parameter(name).value for name in P.BY_NAME}
            want = dict(P.defaults(), frequency_timeout=7.0, hardware_id='from the file')
            assert got['frequency_timeout'] == 7.0 and got['hardware_id'] == 'from the file'
            for name in P.BY_NAME:
                if name not in ('diagnostic_period', 'summary_period', 'update_rate', 'vessel', 'vessel_dirs',
                                'sea_pair_timeout', 'sea_state_source'):           # the rig's overrides win
                    assert got[name] == pytest.approx(want[name]) if isinstance(want[name], float) \
                        else got[name] == want[name], name
        finally:
            rig.close()


def _dump(rig, client, path):
    """What ``ros2 param dump`` (Jazzy) writes: list, get, nest by '.', ``yaml.dump`` under the node's fully
    qualified name.
    """
    future = client.list_parameters()
    assert rig.until(future.done)
    names = sorted(future.result().result.names)
    future = client.get_parameters(names)
    assert rig.until(future.done)
    params = {}
    for name, value in zip(names, future.result().values):
        node = params
        *parents, leaf = name.split('.')
        for part in parents:
            node = node.setdefault(part, {})
        node[leaf] = parameter_value_to_python(value)
    path.write_text(yaml.dump({rig.node.get_fully_qualified_name(): {'ros__parameters': params}},
                              default_flow_style=False))
    return names


def test_ros2_param_dump_then_load_round_trips_every_parameter(rig, tmp_path):
    client = AsyncParameterClient(rig.probe.node, rig.node.get_fully_qualified_name())
    assert rig.until(client.services_are_ready)
    changed = {'roll_accel_noise': 0.002, 'yaw_accel_noise': 0.0001, 'wave_noise': 0.0005, 'roll_sigma': 0.0001,
               'threshold': 0.0001, 'case': 'custom', 'imu_convention': 'ned', 'hardware_id': 'Ship 7',
               'vessel_max_bytes': 2048 * 1024, 'use_imu': False}
    assert all(r.successful for r in rig.node.set_parameters([Parameter(k, value=v) for k, v in changed.items()]))
    dumped = {name: rig.node.get_parameter(name).value for name in P.BY_NAME}
    path = tmp_path / 'dump.yaml'
    names = _dump(rig, client, path)
    assert set(P.BY_NAME) <= set(names)
    # Back to the defaults, then `ros2 param load` (AsyncParameterClient.load_parameter_file, as ros2param).
    assert all(r.successful for r in rig.node.set_parameters([Parameter(k, value=P.BY_NAME[k].default)
                                                              for k in changed]))
    future = client.load_parameter_file(str(path))
    assert rig.until(future.done)
    results = dict(zip(names, future.result().results))
    for name in (n for n, spec in P.BY_NAME.items() if not spec.read_only):
        assert results[name].successful, (name, results[name].reason)
        got = rig.node.get_parameter(name)
        assert got.value == dumped[name] and type(got.value) is type(P.BY_NAME[name].default), name
    # Only read-only parameters are refused (rclpy's qos_overrides.*, start_type_description_service, and the
    # node's vessel_dirs), as for any node that has them; ros2 param load reports them and goes on.
    refused = {n for n, r in results.items() if not r.successful}
    assert 'vessel_dirs' in refused and rig.node.get_parameter('vessel_dirs').value == dumped['vessel_dirs']
    assert all(n.startswith('qos_overrides.') or n in ('start_type_description_service', 'vessel_dirs')
               for n in refused)
    assert all('read-only' in results[n].reason for n in refused)
    # The shipped file's values are printed the same way: each survives str() -> yaml, as load re-reads them.
    for name, value in yaml.safe_load(ROOT_CONFIG.read_text())['/**']['ros__parameters'].items():
        assert type(yaml.safe_load(str(value))) is type(value) or value == '', name


# ------------------------------------------------------------------------------------------ 7. QoS

BEST_EFFORT = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)


def test_a_best_effort_wave_publisher_is_matched_by_configuration_alone(ros_context):
    overrides = {f'qos_overrides./wave/{t}.subscription.reliability': 'best_effort' for t in ('frequency', 'amplitude')}
    rig = Rig(ros_context, **overrides)
    plain = Rig(ros_context, namespace='plain', connect=False)
    try:
        n = rig.probe.node
        freq, amp = (n.create_publisher(Float64, f'wave/{t}', BEST_EFFORT) for t in ('frequency', 'amplitude'))
        assert rig.until(lambda: freq.get_subscription_count() and amp.get_subscription_count())
        desc = rig.node.describe_parameters(['qos_overrides./wave/frequency.subscription.reliability'])[0]
        assert desc.read_only
        freq.publish(Float64(data=0.40))
        amp.publish(Float64(data=0.5))
        assert rig.until(lambda: rig.node.core.estimator is not None and rig.node.core.response.omega == 0.40)
        # Without the override the node's reliable subscription does not match a best-effort publisher.
        other = plain.probe.node.create_publisher(Float64, 'wave/frequency', BEST_EFFORT)
        executor = make_executor(ros_context, plain.node, plain.probe.node)
        spin_until(executor, lambda: False, timeout=0.5)
        assert other.get_subscription_count() == 0
        executor.shutdown(timeout_sec=1.0)
    finally:
        rig.close()
        plain.close()


def test_publisher_qos_can_be_overridden_too(ros_context):
    rig = Rig(ros_context, **{'qos_overrides./rollyaw/rao.publisher.depth': 5,
                              'qos_overrides./rollyaw/state.publisher.reliability': 'best_effort'})
    try:
        assert rig.node.pubs['rao'].qos_profile.depth == 5          # DDS endpoint info does not carry the depth
        info = [i for i in rig.node.get_publishers_info_by_topic('/rollyaw/state') if i.node_name == 'rollyaw_node']
        assert info[0].qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT
    finally:
        rig.close()


def test_a_raw_subscriber_reads_the_rao_rows_at_the_documented_offset(rig):
    """A raw (serialized) subscriber finds the rows at ``Table.data_offset``, and the deserialized message
    equals what the fields say.
    """
    import struct

    from sensor_msgs.msg import PointCloud2
    from test_node_harness import LATCHED

    from rollyaw_ros.ros.convert import RAO_FIELDS, Table
    got = []
    rig.probe.node.create_subscription(PointCloud2, 'rollyaw/rao', got.append, LATCHED, raw=True)
    rig.sea(0.61, 0.5)
    offset = Table(RAO_FIELDS, 1, 'base_link').data_offset
    # Two subscriptions, two deliveries: wait for both (the deserialized one may arrive later).
    assert rig.until(lambda: got and struct.unpack_from('<d', got[-1], offset)[0] == 0.61 and rig.probe.count('rao')
                     and rao_fields(rig.probe.last('rao'))['omega_rad_per_s'] == 0.61)
    row = struct.unpack_from('<10d', got[-1], offset)
    assert rao_fields(rig.probe.last('rao')) == dict(zip(RAO_FIELDS, row))
