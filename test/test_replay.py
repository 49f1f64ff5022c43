"""rollyaw replay (issue 12): the node's estimator offline. The DDS test feeds the node the messages of a
simulated CSV under simulated time and checks that `rollyaw replay` on that CSV gives the same estimates and
forecasts, sample for sample; the others check the CSV / rosbag2 readers, the parameters file and --score.
"""
import csv
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import yaml
from test_node_harness import FAST, Probe, make_executor, spin_until
from test_support import run_cli

from rollyaw_ros.app.frames import quaternion_from_roll_yaw
from rollyaw_ros.app.parameters import load_params
from rollyaw_ros.app.replay import WATCH_COLUMNS, Replay, columns, score, watch_values
from rollyaw_ros.core.damping import equivalent_vessel
from rollyaw_ros.core.errors import InputError
from rollyaw_ros.core.seastate import SpectralSea
from rollyaw_ros.io.recording import Event, read_bag, read_csv
from rollyaw_ros.truth.rk4_truth import Scenario, simulate

HORIZONS = (1.0, 5.0)
CONFIG = str(Path(__file__).resolve().parent.parent / 'config' / 'rollyaw.yaml')


def pitch_of(t):
    """The pitch (rad) of the replay CSVs here: a 1.5 deg, 7 s oscillation (the detector's input)."""
    return math.radians(1.5) * math.sin(2 * math.pi * float(t) / 7.0)


def write_sim_csv(path, vessel, seconds=4.0, seed=3, sea='regular'):
    """A truth record as a replay CSV: the sea-state columns on the first row only (a regular wave 0.9 rad/s,
    0.5 m, or a JONSWAP sea Hs 1.5 m, Tp 9 s).
    """
    if sea == 'regular':
        sc = Scenario('replay', omega=0.9, amplitude=0.5, quad_zeta=0.3)
        names, first = ['omega_rad_per_s', 'amplitude_m'], [0.9, 0.5]
    else:
        sc = Scenario('replay', sea='jonswap', hs=1.5, omega=2 * math.pi / 9.0, quad_zeta=0.3)
        names, first = ['hs_m', 'tp_s'], [1.5, 9.0]
    tr = simulate(vessel, sc, seconds, 10.0, 1, np.random.default_rng(seed), math.radians(0.5), math.radians(0.5))
    with open(path, 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(['t_s', 'roll_rad', 'yaw_rad', 'pitch_rad', *names, 'roll_true_rad', 'yaw_true_rad'])
        for k in range(1, tr.t.size):
            sea_cells = first if k == 1 else ['', '']
            w.writerow([repr(float(tr.t[k])), repr(float(tr.roll_meas[k, 0])), repr(float(tr.yaw_meas[k, 0])),
                        repr(pitch_of(tr.t[k])), *sea_cells, repr(float(tr.roll[k, 0])), repr(float(tr.yaw[k, 0]))])
    return tr


def write_params(path, **values):
    path.write_text(yaml.safe_dump({'rollyaw_node': {'ros__parameters': values}}))
    return path


@pytest.mark.parametrize('sea', ['regular', 'spectral'])
@pytest.mark.parametrize('vessel_file', ['baghfalaki2012_150m.yaml', 'baghfalaki2012_150m_viscous.yaml'])
def test_replay_equals_the_node_fed_over_dds(ros_context, vessel, tmp_path, vessel_file, sea):
    """Rollyaw replay and rollyaw_node run the same RollYawCore: fed the same messages at the same (simulated)
    times, they give the same estimates and forecasts, sample for sample. The worker's timing is explicit: the
    node's update timer fires at every tick of the replay (the clock is stepped through each), and before the
    next tick the test lets the node's worker thread finish the spectral sea it was given -- the replay's
    inline worker has it at once -- so both take the result at the same tick.
    """
    from rclpy.parameter import Parameter
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import Float64

    from rollyaw_ros.app.rollyaw_core import RollYawCore
    from rollyaw_ros.ros.node import RollYawNode
    csv_path = tmp_path / 'sim.csv'
    write_sim_csv(csv_path, vessel, sea=sea)
    params = dict(FAST, vessel=vessel_file)            # the viscous one: equivalent damping on both sides
    values, v = load_params(write_params(tmp_path / 'p.yaml', **params))
    replay = Replay(values, v)
    offline = replay.run(read_csv(csv_path).events, HORIZONS)
    replay.close()

    node = RollYawNode(context=ros_context, parameter_overrides=[
        Parameter(k, value=v) for k, v in dict(params, use_sim_time=True).items()])
    assert type(node.core) is type(replay.core) is RollYawCore
    probe = Probe(ros_context)
    hs_pub = probe.node.create_publisher(Float64, 'wave/significant_height', 10)
    tp_pub = probe.node.create_publisher(Float64, 'wave/peak_period', 10)
    executor = make_executor(ros_context, node, probe.node)
    period_ns = int(round(1e9 / params['update_rate']))
    try:
        clock = probe.node.create_publisher(Clock, '/clock', 10)
        assert spin_until(executor, lambda: probe.freq.get_subscription_count() and probe.amp.get_subscription_count()
                          and probe.imu.get_subscription_count() and clock.get_subscription_count()
                          and hs_pub.get_subscription_count() and tp_pub.get_subscription_count())

        def set_time(ns):
            msg = Clock()
            msg.clock.sec, msg.clock.nanosec = ns // 10 ** 9, ns % 10 ** 9
            clock.publish(msg)
            assert spin_until(executor, lambda: node.get_clock().now().nanoseconds == ns)
            assert spin_until(executor, lambda: node.update_timer.time_until_next_call() > 0)   # it has fired

        online, tick_ns = [], None
        with open(csv_path) as f:
            for row in csv.DictReader(f):
                t = float(row['t_s'])
                t_ns = int(round(t * 1e9))
                tick_ns = t_ns if tick_ns is None else tick_ns
                while tick_ns <= t_ns:                      # the replay's ticks: t_first + k / update_rate
                    set_time(tick_ns)
                    tick_ns += period_ns
                if node.get_clock().now().nanoseconds != t_ns:
                    set_time(t_ns)
                if row.get('omega_rad_per_s'):
                    probe.sea(float(row['omega_rad_per_s']), float(row['amplitude_m']))
                    assert spin_until(executor, lambda: node.core.estimator is not None)
                if row.get('hs_m'):
                    seen = node.core.input_clock.count['peak_period']
                    hs_pub.publish(Float64(data=float(row['hs_m'])))
                    tp_pub.publish(Float64(data=float(row['tp_s'])))
                    assert spin_until(executor, lambda: node.core.input_clock.count['peak_period'] > seen)
                    assert spin_until(executor, lambda: not node.core.working(), timeout=10)
                seen = node.core.input_clock.count['imu'] + node.core.imu_queued
                roll, yaw = float(row['roll_rad']), float(row['yaw_rad'])
                probe.publish_imu(roll, yaw, raw=quaternion_from_roll_yaw(roll, yaw, float(row['pitch_rad'])))
                # received: taken, or queued for the next tick (read below through core.estimator, which takes it)
                assert spin_until(executor, lambda: node.core.input_clock.count['imu'] + node.core.imu_queued > seen)
                est = node.core.estimator
                if est is None:                              # before the first sea state: no row (as offline)
                    continue
                r, y, _, _, cov, _ = est.state()
                fr, frv, fy, fyv = est.forecast_at(np.array(HORIZONS))
                online.append([t, r, math.sqrt(cov[0][0]), y, math.sqrt(cov[1][1]),
                               *np.ravel(np.stack([fr, np.sqrt(frv), fy, np.sqrt(fyv)], axis=1)),
                               *watch_values(node.core)])
        assert node.core.estimator.kind == 'spectral' and node.core.result.spectral == (sea == 'spectral')
    finally:
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        probe.destroy()
    a, b = np.array(offline)[:, :-2], np.array(online)
    assert a.shape == b.shape and a.shape[1] == 5 + 4 * len(HORIZONS) + len(WATCH_COLUMNS)
    assert a.shape[0] >= (40 if sea == 'regular' else 38)
    np.testing.assert_array_equal(a[:, 0], b[:, 0])
    # the same core on the same messages at the same ticks: equal to round-off
    np.testing.assert_allclose(a[:, 1:], b[:, 1:], rtol=1e-9, atol=1e-12)


def test_replay_cli_writes_the_columns_and_scores(vessel, tmp_path):
    csv_path = tmp_path / 'sim.csv'
    write_sim_csv(csv_path, vessel, seconds=30.0)
    out = tmp_path / 'out.csv'
    status, _, err = run_cli('replay', str(csv_path), '--params', CONFIG, '--horizons', '1,5', '--out', str(out),
                             '--score')
    assert status == 0, err
    with open(out) as f:
        rows = list(csv.reader(f))
    assert rows[0] == columns([1.0, 5.0]) == ['t_s', 'roll_rad', 'roll_std_rad', 'yaw_rad', 'yaw_std_rad',
                                              'roll_fc_1_rad', 'roll_fc_1_std_rad', 'yaw_fc_1_rad',
                                              'yaw_fc_1_std_rad', 'roll_fc_5_rad', 'roll_fc_5_std_rad',
                                              'yaw_fc_5_rad', 'yaw_fc_5_std_rad', 'parametric_roll_indicator',
                                              'parametric_roll', 'quiescent_probability', 'quiescent_wait_s']
    assert len(rows) == 301
    assert 'accepted 300' in err or 'accepted 29' in err
    assert 'inflations' in err and 'lockout_resets 0' in err
    line = [s for s in err.splitlines() if 'score' in s][0]
    sc = yaml.safe_load(line.split('score', 1)[1])
    assert sc['roll_rms_rad'] < math.radians(0.5)            # better than the raw IMU
    assert sc['roll_fc_5_rms_rad'] < 0.5 * np.std([float(r[1]) for r in rows[1:]])


def test_replay_params_file_is_the_node_format_and_checked(tmp_path):
    values, _ = load_params(write_params(tmp_path / 'a.yaml', filter_model='group', update_rate=5.0))
    assert values['filter_model'] == 'group' and values['update_rate'] == 5.0
    with pytest.raises(ValueError, match='unknown parameters'):
        load_params(write_params(tmp_path / 'b.yaml', no_such=1.0))
    with pytest.raises(ValueError, match='update_rate'):
        load_params(write_params(tmp_path / 'c.yaml', update_rate=1e6))
    status, _, err = run_cli('replay', str(tmp_path / 'missing.csv'))
    assert status == 2 and 'error' in err


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
def test_replay_reads_rosbag2(vessel, tmp_path, storage):
    """A bag written with rosbags (node topics, receive times) replays like the CSV of the same samples."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    from rollyaw_ros.ros.convert import quaternion_from_roll_yaw
    csv_path = tmp_path / 'sim.csv'
    write_sim_csv(csv_path, vessel, seconds=3.0)
    store = get_typestore(Stores.ROS2_JAZZY)
    Float64, Imu = store.types['std_msgs/msg/Float64'], store.types['sensor_msgs/msg/Imu']
    Header, Time = store.types['std_msgs/msg/Header'], store.types['builtin_interfaces/msg/Time']
    Quat, Vec = store.types['geometry_msgs/msg/Quaternion'], store.types['geometry_msgs/msg/Vector3']
    bag = tmp_path / 'bag'
    plugin = StoragePlugin.MCAP if storage == 'mcap' else StoragePlugin.SQLITE3
    with Writer(bag, version=8, storage_plugin=plugin) as w:
        cf = w.add_connection('/wave/frequency', 'std_msgs/msg/Float64', typestore=store)
        ca = w.add_connection('/wave/amplitude', 'std_msgs/msg/Float64', typestore=store)
        ci = w.add_connection('/imu', 'sensor_msgs/msg/Imu', typestore=store)
        with open(csv_path) as f:
            for row in csv.DictReader(f):
                ns = int(round(float(row['t_s']) * 1e9))
                if row['omega_rad_per_s']:
                    w.write(cf, ns, store.serialize_cdr(Float64(data=0.9), 'std_msgs/msg/Float64'))
                    w.write(ca, ns, store.serialize_cdr(Float64(data=0.5), 'std_msgs/msg/Float64'))
                q = quaternion_from_roll_yaw(float(row['roll_rad']), float(row['yaw_rad']), float(row['pitch_rad']))
                cov = np.zeros(9)
                cov[0] = 1e-4
                msg = Imu(header=Header(stamp=Time(sec=ns // 10 ** 9, nanosec=ns % 10 ** 9), frame_id='imu'),
                          orientation=Quat(x=q[0], y=q[1], z=q[2], w=q[3]), orientation_covariance=cov,
                          angular_velocity=Vec(x=0.0, y=0.0, z=0.0), angular_velocity_covariance=np.zeros(9),
                          linear_acceleration=Vec(x=0.0, y=0.0, z=0.0),
                          linear_acceleration_covariance=np.zeros(9))
                w.write(ci, ns, store.serialize_cdr(msg, 'sensor_msgs/msg/Imu'))
    values, v = load_params(None)
    from_bag = np.array(Replay(values, v).run(read_bag(bag).events, HORIZONS))[:, :-2]
    from_csv = np.array(Replay(values, v).run(read_csv(csv_path).events, HORIZONS))[:, :-2]
    assert from_bag.shape == from_csv.shape == (30, 13 + len(WATCH_COLUMNS))
    np.testing.assert_allclose(from_bag, from_csv, rtol=1e-9, atol=1e-12)
    assert score([list(r) + [math.nan, math.nan] for r in from_bag], HORIZONS) is None


def _imu_bag(path, topics, seconds=90.0):
    """A bag with the same 10 Hz IMU samples (roll 0.1 sin t and noise) on each of ``topics``, a Float64 '/depth'."""
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore

    from rollyaw_ros.ros.convert import quaternion_from_roll_yaw
    store = get_typestore(Stores.ROS2_JAZZY)
    Float64, Imu = store.types['std_msgs/msg/Float64'], store.types['sensor_msgs/msg/Imu']
    Header, Time = store.types['std_msgs/msg/Header'], store.types['builtin_interfaces/msg/Time']
    Quat, Vec = store.types['geometry_msgs/msg/Quaternion'], store.types['geometry_msgs/msg/Vector3']
    rng = np.random.default_rng(5)
    with Writer(path, version=8) as w:
        conns = [w.add_connection(t, 'sensor_msgs/msg/Imu', typestore=store) for t in topics]
        depth = w.add_connection('/depth', 'std_msgs/msg/Float64', typestore=store)
        for k in range(int(seconds * 10)):
            ns = (k + 1) * 10 ** 8
            q = quaternion_from_roll_yaw(0.1 * math.sin(k / 10) + 0.01 * rng.standard_normal(), 0.3, 0.0)
            msg = Imu(header=Header(stamp=Time(sec=ns // 10 ** 9, nanosec=ns % 10 ** 9), frame_id='imu'),
                      orientation=Quat(x=q[0], y=q[1], z=q[2], w=q[3]), orientation_covariance=np.zeros(9),
                      angular_velocity=Vec(x=0.0, y=0.0, z=0.0), angular_velocity_covariance=np.zeros(9),
                      linear_acceleration=Vec(x=0.0, y=0.0, z=0.0), linear_acceleration_covariance=np.zeros(9))
            for c in conns:
                w.write(c, ns, store.serialize_cdr(msg, 'sensor_msgs/msg/Imu'))
            w.write(depth, ns, store.serialize_cdr(Float64(data=50.0), 'std_msgs/msg/Float64'))


def test_a_bag_s_imu_under_another_name_is_found_by_its_type_or_remapped(tmp_path):
    """Before: a bag of a driver's /imu/data gave no IMU event and replay wrote nothing, without a word."""
    from rollyaw_ros.io.recording import parse_remap, read_recording
    one = tmp_path / 'one'
    _imu_bag(one, ['/imu/data'])
    rec = read_bag(one)
    assert sum(e.kind == 'imu' for e in rec.events) == 900
    assert any("'/imu/data' read as the IMU" in n for n in rec.notes)
    assert any("'/depth' not read" in n for n in rec.notes)
    status, out, err = run_cli('replay', str(one), '--horizons', '1')
    assert status == 0 and "'/imu/data' read as the IMU" in err and len(out.splitlines()) > 10
    two = tmp_path / 'two'
    _imu_bag(two, ['/imu/data', '/imu/data_raw'])
    with pytest.raises(InputError, match='2 sensor_msgs/msg/Imu topics .* --remap imu:=TOPIC'):
        read_bag(two)
    rec = read_recording(two, remap=parse_remap(['imu:=/imu/data_raw']))
    assert sum(e.kind == 'imu' for e in rec.events) == 900 and any("'/imu/data' not read" in n for n in rec.notes)
    status, out, err = run_cli('replay', str(two), '--remap', 'imu:=imu/data', '--horizons', '1')   # the slash
    assert status == 0 and len(out.splitlines()) > 10
    for bad, why in ((['imu=/imu/data'], 'expected NAME:=TOPIC'), (['gyro:=/imu/data'], 'not an input'),
                     (['imu:=/a', 'imu:=/b'], 'given twice')):
        with pytest.raises(InputError, match=why):
            parse_remap(bad)
    with pytest.raises(InputError, match='the bag has no such topic'):
        read_bag(two, remap={'imu': '/nothing'})
    csv_path = tmp_path / 'r.csv'
    csv_path.write_text('t_s,roll_rad\n0,0.1\n')
    status, out, err = run_cli('replay', str(csv_path), '--remap', 'imu:=/imu/data')
    assert status != 0 and 'applies to a rosbag2' in err


def test_replay_takes_the_spectral_inputs_with_the_node_rules():
    values, vessel = load_params(None)                 # the node's defaults: the viscous vessel, sea_mode auto
    events = [Event(0.0, 'frequency', 0.6), Event(0.0, 'amplitude', 1.0), Event(0.0, 'significant_height', 4.0),
              Event(0.0, 'peak_period', 8.5), Event(0.1, 'significant_height', -1.0), Event(0.1, 'peak_period', 0.5)]
    rep = Replay(values, vessel)
    rep.run(events, HORIZONS)
    f = rep.core.estimator.filter
    assert (f.hs, f.tp) == (4.0, 8.5)                                   # auto: the fresh spectral sea
    eq, info = equivalent_vessel(vessel, SpectralSea(4.0, 8.5, values['gamma']))
    assert info.B44_eq > 0 and np.array_equal(f._vessel.table['B44_visc'], eq.table['B44_visc'])
    assert rep.rejected['significant_height'] == 1 and rep.rejected['peak_period'] == 1


def test_replay_reads_wave_spectrum_from_a_bag(vessel, tmp_path):
    """A bag with wave/spectrum (the node's Float64MultiArray layout) and the IMU only: the filter runs on the
    tabulated spectrum itself (its Hs and Tp; the components on its shape), as the node does; a malformed
    spectrum is counted and ignored.
    """
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import Stores, get_typestore

    from rollyaw_ros.app.sea_inputs import DENSITY_LABEL, OMEGA_LABEL
    from rollyaw_ros.core.wave_spectra import jonswap
    from rollyaw_ros.ros.convert import quaternion_from_roll_yaw
    store = get_typestore(Stores.ROS2_JAZZY)
    T = store.types
    Arr, Layout, Dim = T['std_msgs/msg/Float64MultiArray'], T['std_msgs/msg/MultiArrayLayout'], \
        T['std_msgs/msg/MultiArrayDimension']
    Imu, Header, Time = T['sensor_msgs/msg/Imu'], T['std_msgs/msg/Header'], T['builtin_interfaces/msg/Time']
    Quat, Vec = T['geometry_msgs/msg/Quaternion'], T['geometry_msgs/msg/Vector3']
    w = np.linspace(0.3, 1.5, 60)
    s = jonswap(w, 3.0, 9.0)
    good = Arr(layout=Layout(dim=[Dim(label=OMEGA_LABEL, size=60, stride=120), Dim(label=DENSITY_LABEL, size=60,
                                                                                  stride=60)], data_offset=0),
               data=np.concatenate([w, s]))
    bad = Arr(layout=Layout(dim=[], data_offset=0), data=np.array([1.0, 2.0, 3.0]))
    bag = tmp_path / 'bag'
    with Writer(bag, version=8) as wr:
        cs = wr.add_connection('/wave/spectrum', 'std_msgs/msg/Float64MultiArray', typestore=store)
        ci = wr.add_connection('/imu', 'sensor_msgs/msg/Imu', typestore=store)
        for k in range(40):
            ns = k * 100_000_000
            if k in (0, 5):
                wr.write(cs, ns, store.serialize_cdr(good if k == 0 else bad, 'std_msgs/msg/Float64MultiArray'))
            q = quaternion_from_roll_yaw(0.01 * math.sin(0.1 * k), 0.2)
            msg = Imu(header=Header(stamp=Time(sec=ns // 10 ** 9, nanosec=ns % 10 ** 9), frame_id='imu'),
                      orientation=Quat(x=q[0], y=q[1], z=q[2], w=q[3]), orientation_covariance=np.eye(3).ravel() * 1e-4,
                      angular_velocity=Vec(x=0.0, y=0.0, z=0.0), angular_velocity_covariance=np.zeros(9),
                      linear_acceleration=Vec(x=0.0, y=0.0, z=0.0), linear_acceleration_covariance=np.zeros(9))
            wr.write(ci, ns, store.serialize_cdr(msg, 'sensor_msgs/msg/Imu'))
    values, v = load_params(None)
    rep = Replay(values, v)
    rows = rep.run(read_bag(bag).events, HORIZONS)
    assert len(rows) > 30                                   # the filter ran (before: no sea, no rows)
    sea = rep.core.result.sea
    assert sea.hs == pytest.approx(float(4 * np.sqrt(np.trapezoid(s, w))))
    f = rep.core.estimator.filter
    assert (f.hs, f.tp) == (sea.hs, sea.tp) and f.sea is sea
    assert rep.rejected['spectrum'] == 1
    # rollyaw plot seastate takes the recorded spectrum as the input's true sea (the node's checks)
    from rollyaw_ros.cli.seastate_cmd import _samples
    samples, true_sea, _ = _samples(SimpleNamespace(input=str(bag)), v)
    assert len(samples) == 40 and np.array_equal(true_sea.density, s)


def test_the_old_omega_column_is_read_with_a_note(vessel, tmp_path):
    """omega_rad_per_s is the column (units rule: `_per_` divides); omega_rad_s is still read, with a note."""
    new = tmp_path / 'new.csv'
    write_sim_csv(new, vessel, seconds=2.0)
    old = tmp_path / 'old.csv'
    old.write_text(new.read_text().replace('omega_rad_per_s', 'omega_rad_s', 1))
    rec_new, rec_old = read_csv(new), read_csv(old)
    assert rec_new.notes == [] and len(rec_old.notes) == 1 and 'omega_rad_s' in rec_old.notes[0]
    assert [(e.t, e.kind, e.value) for e in rec_new.events] == [(e.t, e.kind, e.value) for e in rec_old.events]
    status, out, err = run_cli('replay', str(old), '--horizons', '1')
    assert status == 0 and 'note:' in err and 'omega_rad_per_s' in err
    assert len(out.splitlines()) > 10


def test_a_spreadsheet_s_csv_reads_as_the_plain_one(vessel, tmp_path):
    """A byte-order mark, blanks after the commas and CRLF line ends (a spreadsheet's export) read the same events.
    Before: 'missing column(s) roll_rad' for a header 't_s, roll_rad, yaw_rad', 't_s' for one with a BOM.
    """
    plain = tmp_path / 'plain.csv'
    write_sim_csv(plain, vessel, seconds=2.0)
    lines = plain.read_text().splitlines()
    sheet = tmp_path / 'sheet.csv'
    sheet.write_bytes(('\ufeff' + '\r\n'.join(', '.join(line.split(',')) for line in lines) + '\r\n').encode())
    a, b = read_csv(plain), read_csv(sheet)
    assert len(a.events) > 10 and b.notes == a.notes
    assert [(e.t, e.kind, e.value) for e in a.events] == [(e.t, e.kind, e.value) for e in b.events]
    # a column the replay does not read (speed in knots, not speed_m_per_s) is named in a note, not ignored
    extra = tmp_path / 'extra.csv'
    extra.write_text('\n'.join([lines[0] + ',speed_kn'] + [line + ',12.0' for line in lines[1:]]) + '\n')
    c = read_csv(extra)
    assert len(c.notes) == 1 and "'speed_kn' not read" in c.notes[0] and 'speed_m_per_s' in c.notes[0]
    assert [(e.t, e.kind, e.value) for e in a.events] == [(e.t, e.kind, e.value) for e in c.events]
    # angles in degrees, named so (a motion unit's log): the same events to rounding; both units of one: refused
    head = lines[0].split(',')
    deg = [c.replace('_rad', '_deg') if c in ('roll_rad', 'yaw_rad', 'pitch_rad') else c for c in head]
    conv = [math.degrees if c.endswith('_deg') else (lambda v: v) for c in deg]
    body = [','.join(v if v == '' else repr(f(float(v))) for f, v in zip(conv, line.split(',')))
            for line in lines[1:]]
    (tmp_path / 'deg.csv').write_text('\n'.join([','.join(deg)] + body) + '\n')
    d = read_csv(tmp_path / 'deg.csv')
    assert d.notes == a.notes and [(e.t, e.kind) for e in d.events] == [(e.t, e.kind) for e in a.events]
    for ea, ed in zip(a.events, d.events):
        assert np.allclose(np.asarray(ed.value, float), np.asarray(ea.value, float), rtol=1e-12, atol=1e-15,
                           equal_nan=True)
    (tmp_path / 'both.csv').write_text('t_s,roll_rad,roll_deg\n0,0.1,5.7\n')
    with pytest.raises(InputError, match='both roll_rad and roll_deg'):
        read_csv(tmp_path / 'both.csv')


def test_score_of_rows_without_a_heading_is_nan_for_the_yaw_only():
    """A record of the roll alone: the yaw columns are NaN, so their scores are NaN (no warning), the roll's not."""
    import warnings
    cols = len(columns([1.0]))
    rows = []
    for k in range(10):
        row = [float(k), 0.1 * k, 0.01, math.nan, math.nan, 0.1 * (k + 1) + 0.02, 0.01, math.nan, math.nan]
        rows.append(row + [math.nan] * (cols - len(row)) + [0.1 * k, 0.3])
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        sc = score(rows, [1.0])
    assert sc['roll_rms_rad'] == pytest.approx(0.0) and sc['roll_fc_1_rms_rad'] == pytest.approx(0.02)
    assert math.isnan(sc['yaw_rms_rad']) and math.isnan(sc['yaw_fc_1_rms_rad'])


def test_the_node_is_wiring_only():
    """ros/node.py's node derives from rclpy's Node alone and stays a short module (issue 22)."""
    from rclpy.node import Node

    from rollyaw_ros.ros import node
    assert node.RollYawNode.__bases__ == (Node,)
    assert len(Path(node.__file__).read_text().splitlines()) <= 260


def test_replay_reads_pitch_speed_and_wave_direction_columns(vessel, tmp_path):
    """The replay CSV's optional pitch_rad, speed_m_per_s and wave_direction_rad reach the core as the node's
    imu pitch, velocity and wave/direction do (bad values counted, as the node).
    """
    path = tmp_path / 'underway.csv'
    rows = ['t_s,roll_rad,yaw_rad,pitch_rad,omega_rad_per_s,amplitude_m,speed_m_per_s,wave_direction_rad']
    rows += [f'{0.1 * k:.1f},0.01,0.3,0.02,{"0.6" if k == 0 else ""},{"0.5" if k == 0 else ""},'
             f'{"5.0" if k == 1 else ("nan" if k == 2 else "")},{"1.2" if k == 1 else ""}' for k in range(10)]
    path.write_text('\n'.join(rows) + '\n')
    values, v = load_params(None)
    rep = Replay(values, v)
    out = rep.run(read_csv(path).events, HORIZONS)
    assert len(out) == 10 and rep.core.pitch == pytest.approx(0.02)
    assert rep.core.speed == 5.0 and rep.core.wave_direction == pytest.approx(1.2)
    assert rep.core.counters.rejected['speed_nonfinite'] == 1


def test_ticks_at_epoch_times_keep_to_the_update_period_without_drift():
    # A recording stamped with epoch times (1.7e9 s): the ticks are the first + k / update_rate. Before, the period
    # was added tick by tick, and at that magnitude each addition of 0.05 s rounds the same way: 0.1 ms behind
    # after 2 min, 80 ms after a day.
    values, vessel = load_params(None)
    t0 = 1.7e9
    ticks = []
    rep = Replay(values, vessel, on_tick=lambda t, core: ticks.append(t))
    events = [Event(t0 + 0.1 * k, 'imu', (0.01 * math.sin(0.5 * 0.1 * k), 0.0, 0.0)) for k in range(1201)]
    rep.run(events, HORIZONS)
    k = np.arange(len(ticks))
    assert len(ticks) == 2401 and np.array_equal(np.asarray(ticks), t0 + k / values['update_rate'])


def test_a_record_at_negative_times_replays_as_the_same_record_shifted():
    # Times are the caller's clock: a record stamped relative to an event (-200 ... 0 s) is no error. Before, the
    # data-driven model's identification refused its window end: "t_end must be a finite number >= 0 s".
    values, vessel = load_params(None)
    rng = np.random.default_rng(5)
    roll = 0.1 * np.sin(0.6 * np.arange(201.0)) + 0.005 * rng.standard_normal(201)
    out = []
    for shift in (-200.0, 0.0):
        events = [Event(shift + k, 'imu', (float(roll[k]), 0.1, math.nan)) for k in range(201)]
        out.append(np.asarray(Replay(values, vessel).run(events, HORIZONS), dtype=float))
    neg, pos = out
    assert len(neg) > 100 and neg.shape == pos.shape
    assert np.array_equal(neg[:, 0] + 200.0, pos[:, 0])
    assert np.allclose(neg[:, 1:], pos[:, 1:], rtol=0, atol=1e-12, equal_nan=True)


def test_a_replay_without_rows_says_why(tmp_path):
    # Before: "rows 0" and nothing else for a record too short for the data-driven model, or one whose roll is all
    # missing.
    short, empty = tmp_path / 'short.csv', tmp_path / 'empty.csv'
    short.write_text('t_s,roll_rad,yaw_rad\n' + ''.join(f'{k},0.01,0.2\n' for k in range(20)))
    empty.write_text('t_s,roll_rad,yaw_rad\n' + ''.join(f'{k},nan,0.2\n' for k in range(200)))
    status, _, err = run_cli('replay', short, '--out', tmp_path / 'o1.csv', '--no-progress')
    assert status == 0 and 'rows 0' in err
    assert ('no row written (20 IMU samples over 19 s): no sea state in the input; the data-driven model: 19 s of '
            'IMU samples taken, of the motion_min_window 50 s it needs') in err
    status, _, err = run_cli('replay', empty, '--out', tmp_path / 'o2.csv')
    assert status == 0 and 'not identified: too short: 0 roll samples' in err


def test_a_record_in_degrees_under_rad_columns_gets_a_hint(tmp_path):
    # Found by replaying a record whose angles were degrees in roll_rad / yaw_rad: 524 of 600 samples refused as
    # beyond their bounds, no row, and the only reason given was the survivors' "the IMU reports every 5 s".
    path = tmp_path / 'degrees.csv'
    path.write_text('t_s,roll_rad,yaw_rad\n' + ''.join(f'{k},{8 * math.sin(0.6 * k)},{120 + 2 * math.sin(0.6 * k)}\n'
                                                       for k in range(600)))
    status, _, err = run_cli('replay', path, '--out', tmp_path / 'o.csv')
    assert status == 0 and 'roll_rad has an RMS of 5.65 rad (324 deg), more than any ship rolls' in err
    assert 'name its columns roll_deg, yaw_deg' in err and 'IMU samples refused' in err
    small = tmp_path / 'small.csv'                       # 1.2 "rad" = 69 deg amplitude: accepted, but said
    small.write_text('t_s,roll_rad,yaw_rad\n' + ''.join(f'{k},{1.2 * math.sin(0.6 * k)},0.5\n' for k in range(200)))
    assert any('more than any ship rolls' in n for n in read_csv(small).notes)
    fine = tmp_path / 'fine.csv'                         # a heavy but real roll (20 deg amplitude): no note
    fine.write_text('t_s,roll_rad,yaw_rad\n' + ''.join(f'{k},{0.35 * math.sin(0.6 * k)},0.5\n' for k in range(200)))
    deg = tmp_path / 'deg.csv'                           # the same in roll_deg: read as degrees, no note
    deg.write_text('t_s,roll_deg,yaw_deg\n' + ''.join(f'{k},{8 * math.sin(0.6 * k)},120\n' for k in range(200)))
    assert read_csv(fine).notes == [] and read_csv(deg).notes == []
    heading = tmp_path / 'heading.csv'                   # a heading of 120 deg in yaw_rad
    heading.write_text('t_s,roll_rad,yaw_rad\n' + ''.join(f'{k},0.01,120\n' for k in range(20)))
    assert [n for n in read_csv(heading).notes if 'yaw_rad reaches 120 rad, more than a turn' in n]
    ms = tmp_path / 'ms.csv'                             # times in milliseconds under t_s
    ms.write_text('t_s,roll_rad,yaw_rad\n' + ''.join(f'{1000 * k},0.01,0.5\n' for k in range(20)))
    assert [n for n in read_csv(ms).notes if 'the IMU rows are 1000 s apart (median)' in n]


def test_replay_reports_its_progress_in_record_time():
    # A record stamped in milliseconds under t_s replayed for minutes without a sign of life (899,000 s of
    # record at 20 Hz ticks); the CLI now draws a bar from these calls (--no-progress: none).
    values, vessel = load_params(None)
    seen = []
    events = [Event(10.0 * k, 'imu', (0.01, 0.2, math.nan)) for k in range(30)]
    Replay(values, vessel).run(events, HORIZONS, progress=seen.append)
    assert seen == [0.0, 100.0, 200.0]          # the first event, then every 2000 ticks (100 s at 20 Hz)


def test_the_replay_command_draws_its_bar_when_asked(tmp_path):
    path = tmp_path / 'r.csv'
    path.write_text('t_s,roll_rad,yaw_rad\n' + ''.join(f'{10 * k},0.01,0.2\n' for k in range(30)))
    status, _, err = run_cli('replay', path, '--out', tmp_path / 'o.csv', '--progress')
    assert status == 0 and 'rollyaw replay: record time' in err and '290/290' in err
    status, _, err = run_cli('replay', path, '--out', tmp_path / 'o.csv', '--no-progress')
    assert status == 0 and 'record time' not in err
