"""rollyaw_node over real DDS (localhost) beside a bare rclpy relay node measured in the same run (issues 6, 16).

* latency, wave/frequency in -> the first output reflecting it (rollyaw/rao carrying that omega; the relay's
  echo), median and p99, on a new omega (cache miss) and a repeated one (cache hit), the two measured
  alternately so they never compete for the CPU;
* the highest wave/frequency rate sustained without loss (every input yields its output at the measuring
  node), over a ladder of rates;
* the IMU path: latency imu in -> the next rollyaw/state (the state is published by the update timer, so
  this is the wait for the next tick plus the tick; its baseline is the relay's imu echo plus half the
  update period), the tick -> state delivery (header stamp to receipt, against the relay's latency), and the
  highest IMU rate the node takes without loss (its imu_received count) against the relay's echo count;
* CPU share of one core at a typical load (IMU 100 Hz carrying the ship's roll and yaw at the wave, update
  20 Hz, sea state 1 Hz), rollyaw_node against a BARE NODE (``bench/bare_node.py``: exactly the node's
  subscriptions and publications, state and a 30-row forecast at 20 Hz, the latched tables, /diagnostics at
  1 Hz with five statuses of the node's size, no computation), side by side in two windows of the same run
  after a warm-up that fills the node's IMU sea-state window to ``sea_min_window`` (so its estimator does its
  full work in the windows);
* resident memory (VmRSS) of rollyaw_node after 10 min at the lossless rate (with a 50 Hz IMU) against 1 min.

The nodes are separate processes started the way ``ros2 run`` starts them (the venv's Python); the
measuring node is this process. ``--quick`` shortens everything (memory 20 s vs 5 s) and says so in the rows.
"""
from __future__ import annotations

import math
import os
import struct
import subprocess
import sys
import threading
import time

import numpy as np
from run import Row

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, 'test'))
from ros_domain import claim_domain  # noqa: E402 - the one domain lock, shared with test/conftest.py

RELAY = r'''
import sys
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.qos import QoSProfile, qos_profile_sensor_data
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64
rclpy.init(args=sys.argv)
node = rclpy.create_node('relay')
pub = node.create_publisher(Float64, 'relay/out', QoSProfile(depth=10))
node.create_subscription(Float64, 'wave/frequency', pub.publish, QoSProfile(depth=10))
imu = node.create_publisher(Imu, 'relay/imu', QoSProfile(depth=10))
node.create_subscription(Imu, 'imu', imu.publish, qos_profile_sensor_data)
try:
    rclpy.spin(node)
except (KeyboardInterrupt, ExternalShutdownException):
    pass
'''
RATES = (50, 100, 200, 500, 1000, 2000, 4000)
IMU_RATES = (100, 200, 500, 1000, 2000)
UPDATE_RATE = 20.0
VESSEL_MAX_BYTES = 256 * 1024      # the node's default vessel_max_bytes
RAO_DEPTH = int(os.environ.get('BENCH_RAO_DEPTH', '10'))
BARE = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'bare_node.py')
SEA_MIN_WINDOW = 300.0             # s: the node's default sea_min_window (the estimator's full work after it)
CPU_WINDOW = 60.0                  # s: each of the two CPU windows
CPU_OMEGA = 0.42                   # rad/s: the wave of the CPU rows (a measured frequency jittering about it)
CPU_AMPLITUDE = 0.5                # m
LATENCY_AMPLITUDE = 0.5            # m: the partner of each omega of the latency rows (the value the node holds)


def _rss_kib(pid):
    with open(f'/proc/{pid}/status') as handle:
        for line in handle:
            if line.startswith('VmRSS:'):
                return int(line.split()[1])
    return 0


def _cpu_s(pid):
    """User + system CPU seconds of ``pid`` so far."""
    with open(f'/proc/{pid}/stat') as handle:
        fields = handle.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def _rao_reader():
    """omega_rad_per_s of a serialized rollyaw/rao (frame base_link): the first double of its rows."""
    from rollyaw_ros.ros.convert import RAO_FIELDS, Table
    offset = Table(RAO_FIELDS, 1, 'base_link').data_offset
    return lambda raw: struct.unpack_from('<d', raw, offset)[0]


def _float64(raw):
    """The value of a serialized std_msgs/Float64 (4 bytes CDR encapsulation, then the double)."""
    return struct.unpack_from('<d', raw, 4)[0]


class Meter:
    """The measuring side: publishes to both nodes, records their outputs from a spinning thread."""

    def __init__(self, rclpy, context):
        from diagnostic_msgs.msg import DiagnosticArray
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import DurabilityPolicy, QoSProfile, qos_profile_sensor_data
        from sensor_msgs.msg import Imu, PointCloud2
        from std_msgs.msg import Float64
        self.Float64, self.Imu = Float64, Imu
        self.pub_node = rclpy.create_node('bench_pub', context=context)
        self.sub_node = rclpy.create_node('bench_sub', context=context)
        deep = QoSProfile(depth=10000)
        latched = QoSProfile(depth=10000, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.pubs = {who: self.pub_node.create_publisher(Float64, f'/bench_{who}/wave/frequency', 10)
                     for who in ('node', 'relay', 'bare')}
        self.amps = {who: self.pub_node.create_publisher(Float64, f'/bench_{who}/wave/amplitude', 10)
                     for who in ('node', 'bare')}
        self.amp = self.amps['node']
        self.imus = {who: self.pub_node.create_publisher(Imu, f'/bench_{who}/imu', qos_profile_sensor_data)
                     for who in ('node', 'relay', 'bare')}
        self.lock = threading.Lock()
        self.got = {'node': {}, 'relay': {}}
        self.states, self.imu_echo, self.imu_received = [], [], 0
        # Both outputs are taken serialized (raw) and their first double read from the CDR bytes: the
        # latency is the nodes', not this process's message conversion (a PointCloud2 with 10 field
        # descriptions costs more to build in Python than a Float64).
        rao_omega = _rao_reader()
        self.sub_node.create_subscription(PointCloud2, '/bench_node/rollyaw/rao',
                                          lambda m: self._seen('node', round(rao_omega(m), 9)), latched, raw=True)
        self.sub_node.create_subscription(Float64, '/bench_relay/relay/out',
                                          lambda m: self._seen('relay', round(_float64(m), 9)), deep, raw=True)
        self.sub_node.create_subscription(Imu, '/bench_node/rollyaw/state', self._state, deep)
        self.sub_node.create_subscription(Imu, '/bench_relay/relay/imu', self._imu_echo, deep)
        self.sub_node.create_subscription(DiagnosticArray, '/diagnostics', self._diagnostics, 100)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.sub_node)
        self._stop = False
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()

    def _seen(self, who, value):
        t = time.perf_counter()
        with self.lock:
            self.got[who].setdefault(value, t)

    def _state(self, msg):
        t, wall = time.perf_counter(), time.time()
        with self.lock:
            self.states.append((t, wall - (msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec)))

    def _imu_echo(self, msg):
        t = time.perf_counter()
        with self.lock:
            self.imu_echo.append((t, msg.header.stamp.nanosec))

    def _diagnostics(self, msg):
        for s in msg.status:
            if s.name == 'bench_node/rollyaw_node: inputs':
                for kv in s.values:
                    if kv.key == 'imu_received':
                        self.imu_received = int(kv.value)

    def _spin(self):
        while not self._stop:
            self.executor.spin_once(timeout_sec=0.01)

    def connected(self):
        return all(p.get_subscription_count() for p in (*self.pubs.values(), *self.imus.values(),
                                                         *self.amps.values()))

    def send(self, who, value):
        self.pubs[who].publish(self.Float64(data=float(value)))
        return time.perf_counter()

    def imu_message(self, k=0, roll=0.0, yaw=0.1):
        from rollyaw_ros.app.frames import quaternion_from_roll_yaw
        msg = self.Imu()
        msg.header.stamp.nanosec = k % 1_000_000_000
        msg.orientation_covariance[0] = 1e-4
        o = msg.orientation
        o.x, o.y, o.z, o.w = quaternion_from_roll_yaw(roll, yaw)
        return msg

    def wait_for(self, who, value, timeout=2.0):
        deadline = time.perf_counter() + timeout
        key = round(value, 9)
        while time.perf_counter() < deadline:
            with self.lock:
                if key in self.got[who]:
                    return self.got[who][key]
            time.sleep(0.0001)
        return None

    def wait_until(self, predicate, timeout=2.0):
        deadline = time.perf_counter() + timeout
        while time.perf_counter() < deadline:
            with self.lock:
                if predicate():
                    return time.perf_counter()
            time.sleep(0.0001)
        return None

    def reset(self):
        with self.lock:
            self.got = {'node': {}, 'relay': {}}

    def close(self):
        self._stop = True
        self.thread.join(timeout=2.0)
        self.executor.shutdown(timeout_sec=1.0)
        self.pub_node.destroy_node()
        self.sub_node.destroy_node()


def _wait_until(target):
    """Sleep to just before ``target`` (perf_counter s), then spin: precise pacing without hogging a core
    the measured node needs (these machines have two).
    """
    while True:
        left = target - time.perf_counter()
        if left <= 0:
            return
        if left > 0.0006:
            time.sleep(left - 0.0004)


def _idle_cpu(pids, seconds):
    """CPU seconds per second of each pid with no input (its timers, DDS housekeeping)."""
    c0, t0 = {w: _cpu_s(p) for w, p in pids.items()}, time.perf_counter()
    time.sleep(seconds)
    wall = time.perf_counter() - t0
    return {w: (_cpu_s(p) - c0[w]) / wall for w, p in pids.items()}


def _latency(meter, n, distinct, pids):
    """Latency of node and relay, alternating, ``n`` samples each: ({who: (median s, p99 s, samples)},
    the node's omega followed at once by its amplitude (the node's pair rule applies a changed omega when its
    partner comes, else after ``sea_pair_timeout``; the relay gets the omega alone), timed from the omega;
    {who: CPU s per message, idle share removed}, (lowest, highest) node/relay median ratio of 5 blocks).
    """
    idle = _idle_cpu(pids, 2.0)
    out = {'node': [], 'relay': []}
    c0, t_start = {w: _cpu_s(p) for w, p in pids.items()}, time.perf_counter()
    for k in range(n):
        value = (0.35 + 1e-6 * k) if distinct else (0.40 if k % 2 else 0.50)
        for who in ('node', 'relay'):
            if not distinct:
                meter.reset()
            t0 = meter.send(who, value)
            if who == 'node':        # the pair rule holds a new omega for its amplitude: the pair, as a sensor sends it
                meter.amp.publish(meter.Float64(data=LATENCY_AMPLITUDE))
            t1 = meter.wait_for(who, value)
            out[who].append(t1 - t0 if t1 is not None else np.nan)
            time.sleep(0.002)
    wall = time.perf_counter() - t_start
    cpu = {w: (_cpu_s(p) - c0[w] - idle[w] * wall) / n for w, p in pids.items()}
    node, relay = np.array(out['node']), np.array(out['relay'])
    blocks = [np.nanmedian(a) / np.nanmedian(b) for a, b in zip(np.array_split(node, 5), np.array_split(relay, 5))]
    stats = {who: (float(np.nanmedian(v)), float(np.nanpercentile(v, 99)), int(np.isfinite(v).sum()))
             for who, v in (('node', node), ('relay', relay))}
    return stats, cpu, (float(min(blocks)), float(max(blocks)))


def _imu_latency(meter, n):
    """(node imu -> next state median s, relay imu echo median s, state delivery median s), alternating."""
    node, relay = [], []
    for k in range(n):
        with meter.lock:
            n_states, n_echo = len(meter.states), len(meter.imu_echo)
        t0 = time.perf_counter()
        meter.imus['node'].publish(meter.imu_message(k, 0.01 * np.sin(0.3 * k)))
        t1 = meter.wait_until(lambda c=n_states: len(meter.states) > c, timeout=1.0)
        if t1 is not None:
            node.append(t1 - t0)
        t0 = time.perf_counter()
        meter.imus['relay'].publish(meter.imu_message(k))
        t1 = meter.wait_until(lambda c=n_echo: len(meter.imu_echo) > c, timeout=1.0)
        if t1 is not None:
            relay.append(t1 - t0)
        time.sleep(0.013 * (1 + k % 3))                     # spread over the tick phase
    with meter.lock:
        delivery = [d for _, d in meter.states[-200:]]
    return float(np.median(node)), float(np.median(relay)), float(np.median(delivery)), len(node), len(relay)


def _burst(meter, who, rate, seconds, base):
    """Publish at ``rate`` Hz for ``seconds``; (fraction received, achieved send rate Hz)."""
    meter.reset()
    n = int(rate * seconds)
    values = [base + 1e-6 * k for k in range(n)]
    t0 = time.perf_counter()
    for k, value in enumerate(values):
        _wait_until(t0 + k / rate)
        meter.send(who, value)
    sent_rate = n / (time.perf_counter() - t0)
    deadline = time.perf_counter() + 2.0
    keys = {round(v, 9) for v in values}
    while time.perf_counter() < deadline:
        with meter.lock:
            if keys <= set(meter.got[who]):
                break
        time.sleep(0.01)
    with meter.lock:
        received = len(keys & set(meter.got[who]))
    return received / n, sent_rate


def _max_rate(meter, who, seconds):
    """(highest lossless rate of the ladder, what happened at the next rung); each rung gets two tries."""
    best, failed = 0, 'none failed'
    for i, rate in enumerate(RATES):
        ok = False
        for attempt in range(2):
            fraction, achieved = _burst(meter, who, rate, seconds, base=0.31 + 0.1 * ((2 * i + attempt) % 8))
            if fraction == 1.0 and achieved >= 0.95 * rate:
                ok = True
                break
        if not ok:
            failed = f'{rate} Hz: {100 * fraction:.1f} % received, sent at {achieved:.0f} Hz'
            break
        best = rate
    return best, failed


def _imu_burst(meter, who, rate, seconds):
    """Fraction of ``rate`` Hz IMU messages the node took (imu_received) or the relay echoed."""
    n = int(rate * seconds)
    msg = meter.imu_message()
    with meter.lock:
        before = meter.imu_received if who == 'node' else len(meter.imu_echo)
    t0 = time.perf_counter()
    for k in range(n):
        _wait_until(t0 + k / rate)
        meter.imus[who].publish(msg)
    time.sleep(2.5)                                          # the next diagnostics report (1 s period)
    with meter.lock:
        after = meter.imu_received if who == 'node' else len(meter.imu_echo)
    return (after - before) / n


def _max_imu_rate(meter, who, seconds):
    best, failed = 0, 'none failed'
    for rate in IMU_RATES:
        fraction = max(_imu_burst(meter, who, rate, seconds) for _ in range(1))
        if fraction < 1.0:
            failed = f'{rate} Hz: {100 * fraction:.1f} %'
            break
        best = rate
    return best, failed


def _ship_motion(omega, amplitude):
    """(roll(t), yaw(t)) rad of the ship in the regular wave (``omega`` rad/s, ``amplitude`` m) on the node's
    default vessel at its equivalent damping, with 0.5 deg measurement noise: what a real IMU shows, so that the
    node's sea-state estimator goes through its whole fit (an IMU without the wave's response is refused early).
    """
    from rollyaw_ros.core.damping import equivalent_vessel
    from rollyaw_ros.core.rao import coupled_rao
    from rollyaw_ros.core.seastate import RegularWave
    from rollyaw_ros.io.vessel_file import node_vessel
    eq, _ = equivalent_vessel(node_vessel(), RegularWave(omega, amplitude))
    z4, z6 = (complex(z) for z in coupled_rao(eq.coefficients(omega)))
    rng = np.random.default_rng(26)
    noise = np.radians(0.5)

    def motion(t):
        turn = complex(math.cos(omega * t), math.sin(omega * t))
        return ((amplitude * z4 * turn).imag + noise * rng.standard_normal(),
                0.1 + (amplitude * z6 * turn).imag + noise * rng.standard_normal())
    return motion


def _cpu_share(meter, pids, warmup, windows, seconds):
    """CPU share (% of one core) of each pid in ``windows`` consecutive windows of ``seconds`` after ``warmup``
    s of the same load: IMU 100 Hz (the ship's motion) and the sea state 1 Hz (wave/frequency jittering about
    CPU_OMEGA, each message a new value as from a wave sensor, and wave/amplitude), the same to every node.
    Returns [{who: %}] per window.
    """
    motion = _ship_motion(CPU_OMEGA, CPU_AMPLITUDE)
    rng = np.random.default_rng(4)
    t0 = time.perf_counter()
    marks = [t0 + warmup + i * seconds for i in range(windows + 1)]
    cpu = []
    k = 0
    while True:
        _wait_until(t0 + k / 100.0)
        now = time.perf_counter()
        if len(cpu) < len(marks) and now >= marks[len(cpu)]:
            cpu.append(({who: _cpu_s(pid) for who, pid in pids.items()}, now))
            if len(cpu) == len(marks):
                break
        roll, yaw = motion(k / 100.0)
        msg = meter.imu_message(k, roll, yaw)
        for who in pids:
            meter.imus[who].publish(msg)
        if k % 100 == 0:
            omega = CPU_OMEGA * (1.0 + 0.01 * rng.standard_normal())
            for who in pids:
                meter.send(who, omega)
                meter.amps[who].publish(meter.Float64(data=CPU_AMPLITUDE))
        k += 1
    return [{who: 100.0 * (b[who] - a[who]) / (tb - ta) for who in pids}
            for (a, ta), (b, tb) in zip(cpu[:-1], cpu[1:])]


def _same_entities(node, names):
    """'' when the bare node has exactly rollyaw_node's publications and subscriptions (relative names, types),
    else what differs. ``names`` {who: (node name, namespace)}.
    """
    def entities(name, ns):
        pubs = node.get_publisher_names_and_types_by_node(name, ns)
        subs = node.get_subscriber_names_and_types_by_node(name, ns)
        rel = lambda topic: topic[len(ns):] if topic.startswith(ns + '/') else topic  # noqa: E731
        skip = {'/rosout', '/parameter_events'}
        return ({(rel(t), tuple(k)) for t, k in pubs if t not in skip}, {(rel(t), tuple(k)) for t, k in subs
                                                                        if t not in skip})
    deadline = time.time() + 20.0
    got = {}
    while True:
        try:
            got = {who: entities(*names[who]) for who in ('node', 'bare')}
        except Exception:  # noqa: BLE001 - rclpy's NodeNameNonExistentError: not discovered yet
            got = {}
        if (got and got['node'] == got['bare']) or time.time() > deadline:
            break
        time.sleep(0.2)
    if not got:
        return 'bare node: not found on the graph'
    if got['node'] == got['bare']:
        return ''
    diff = [f'{kind} {sorted(a ^ b)}' for kind, a, b in zip(('publications', 'subscriptions'), got['node'], got['bare'])
            if a != b]
    return 'bare node differs from rollyaw_node: ' + '; '.join(diff)


def _vessel_load(meter, context, size):
    """(longest state gap before s, longest gap while a ``size``-byte YAML file parses s, set_parameters
    response time s, parse time s): a worst case at the size limit, a file of valid YAML that is no vessel.
    """
    import tempfile

    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(meter.pub_node)
    path = os.path.join(tempfile.mkdtemp(), 'junk.yaml')
    with open(path, 'w') as handle:
        handle.write('values: [' + ', '.join(['1.5'] * (size // 5 - 4)) + ']\n')
    client = AsyncParameterClient(meter.pub_node, '/bench_node/rollyaw_node')
    client.wait_for_services(timeout_sec=10.0)

    def gaps(t_from, t_to):
        with meter.lock:
            stamps = sorted(t - d for t, d in meter.states if t_from <= t <= t_to)
        return max(np.diff(stamps)) if len(stamps) > 1 else float('inf')
    t0 = time.perf_counter()
    time.sleep(3.0)
    before = gaps(t0, time.perf_counter())
    t1 = time.perf_counter()
    future = client.set_parameters([Parameter('vessel', value=path)])
    while not future.done():
        executor.spin_once(timeout_sec=0.001)
    answered = time.perf_counter() - t1
    with meter.lock:
        start = len(meter.states)
    # Loading ends when the parameter is set back (the file is no vessel): poll it.
    while True:
        got = client.get_parameters(['vessel'])
        while not got.done():
            executor.spin_once(timeout_sec=0.001)
        if got.result().values[0].string_value != path or time.perf_counter() - t1 > 120:
            break
        time.sleep(0.2)
    parse = time.perf_counter() - t1
    during = gaps(t1, time.perf_counter())
    with meter.lock:
        n = len(meter.states) - start
    os.remove(path)
    executor.remove_node(meter.pub_node)
    return before, during, answered, parse, n


def _memory(meter, pid, rate, early_s, total_s):
    """RSS (KiB) of ``pid`` after ``early_s`` and ``total_s`` seconds of wave input at ``rate`` Hz + 50 Hz IMU."""
    t0 = time.perf_counter()
    k, next_imu, early = 0, t0, None
    while True:
        now = time.perf_counter()
        if now - t0 >= total_s:
            break
        if early is None and now - t0 >= early_s:
            early = _rss_kib(pid)
        target = t0 + k / rate
        if now < target:
            _wait_until(min(target, t0 + total_s))
            continue
        meter.send('node', 0.35 + 1e-6 * (k % 400_000))          # distinct values: the LRU churns
        if now >= next_imu:
            meter.imus['node'].publish(meter.imu_message(k, 0.05 * np.sin(0.4 * (now - t0))))
            next_imu += 0.02
        k += 1
    return early, _rss_kib(pid)


def _start(env):
    # rollyaw/rao is latched with depth 1 by default (late joiners get the current value): a burst of outputs
    # may then supersede samples not yet acknowledged. For the lossless-rate rows it gets the relay output's
    # depth 10 by configuration (qos_overrides), so both are measured with the same output queue.
    node = [sys.executable, '-m', 'rollyaw_ros.ros.node', '--ros-args', '-r', '__ns:=/bench_node',
            '-p', 'summary_period:=0.0', '-p', f'update_rate:={UPDATE_RATE}',
            '-p', f'qos_overrides./bench_node/rollyaw/rao.publisher.depth:={RAO_DEPTH}',
            *os.environ.get('BENCH_NODE_ARGS', '').split()]                # a development aid
    quiet = dict(env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return {'node': subprocess.Popen(node, **quiet),
            'relay': subprocess.Popen([sys.executable, '-c', RELAY, '--ros-args', '-r', '__ns:=/bench_relay'], **quiet),
            'bare': subprocess.Popen([sys.executable, BARE, '--ros-args', '-r', '__ns:=/bench_bare'], **quiet)}


def rows(quick):
    import rclpy
    domain, lock = claim_domain()
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    prefixes = [p for p in env.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    env['AMENT_PREFIX_PATH'] = os.pathsep.join(prefixes + [sys.prefix])
    os.environ.update(ROS_DOMAIN_ID=env['ROS_DOMAIN_ID'], ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
                      AMENT_PREFIX_PATH=env['AMENT_PREFIX_PATH'])
    procs = _start(env)
    context = rclpy.Context()
    rclpy.init(context=context)
    meter = Meter(rclpy, context)
    only = os.environ.get('BENCH_NODE_ONLY', '')           # a development aid: 'latency', 'imu', ...
    def want(part):
        return (not only or part in only.split(','))
    out = {}
    try:
        deadline = time.time() + 60
        while not meter.connected():
            if time.time() > deadline:
                raise RuntimeError('bench nodes never connected')
            time.sleep(0.1)
        out['entities'] = _same_entities(meter.sub_node, {'node': ('rollyaw_node', '/bench_node'),
                                                          'bare': ('bare_node', '/bench_bare')})
        meter.send('node', 0.5)                      # the node needs a sea state before it runs the filter
        time.sleep(1.0)
        meter.amp.publish(meter.Float64(data=0.5))
        time.sleep(0.5)
        n = 100 if quick else 1000
        if want('latency'):
            pids = {who: procs[who].pid for who in ('node', 'relay')}
            _latency(meter, n // 10, True, pids)           # warm-up (first calls, caches), not reported
            out['miss'] = _latency(meter, n, True, pids)
            out['hit'] = _latency(meter, n, False, pids)
        # Before any other IMU input (the latency rows run without IMU, as before): the warm-up is the node's first
        # continuous IMU record, so its sea-state window holds no gaps from the bursts of the IMU rows.
        if want('cpu'):
            warmup = float(os.environ.get('BENCH_CPU_WARMUP', 10.0 if quick else SEA_MIN_WINDOW + 30.0))
            window = 10.0 if quick else CPU_WINDOW
            out['cpu'] = (_cpu_share(meter, {who: procs[who].pid for who in ('node', 'bare')}, warmup, 2, window),
                          warmup, window)
        seconds = 1.0 if quick else 3.0
        if want('rate'):
            out['rate'] = {who: _max_rate(meter, who, seconds) for who in ('node', 'relay')}
        if want('imu'):
            out['imu'] = _imu_latency(meter, n // 2)
            out['imu_rate'] = {who: _max_imu_rate(meter, who, seconds) for who in ('node', 'relay')}
        if want('vessel'):
            out['vessel'] = _vessel_load(meter, context, VESSEL_MAX_BYTES - 64)
        if want('memory'):
            early_s, total_s = (5.0, 20.0) if quick else (60.0, 600.0)
            mem_rate = max(out.get('rate', {'node': (RATES[0],)})['node'][0], RATES[0])
            out['memory'] = (mem_rate, *_memory(meter, procs['node'].pid, mem_rate, early_s, total_s),
                             _rss_kib(procs['relay'].pid), early_s, total_s)
    finally:
        meter.close()
        rclpy.try_shutdown(context=context)
        for proc in procs.values():
            proc.send_signal(2)
        codes = {who: proc.wait(timeout=15) for who, proc in procs.items()}
        lock.close()
    return _rows(out, n, seconds, codes)


def _rows(out, n, seconds, codes):
    ms = 1e3
    rows = []
    if 'miss' in out:
        us = 1e6
        for label, key, note in (('new omega (cache miss)', 'miss', 'wave/frequency -> rollyaw/rao'),
                                 ('repeated omega (cache hit)', 'hit', 'omega alternating 0.40 / 0.50 rad/s')):
            note += '; to the node with its amplitude (the pair)'
            stats, cpu, (lo, hi) = out[key]
            node, relay = stats['node'], stats['relay']
            rows += [
                Row(f'node latency median, {label}', node[0] * ms, 'bare relay median', relay[0] * ms, 'ms',
                    f'{node[2]}/{n} samples; {note}; goal ratio <= 1.2; ratio of 5 blocks {lo:.2f}-{hi:.2f}'),
                Row(f'node latency p99, {label}', node[1] * ms, 'bare relay p99', relay[1] * ms, 'ms',
                    'alternating with the relay, one process each, 2 cores'),
                Row(f'node CPU per message, {label}', cpu['node'] * us, 'bare relay', cpu['relay'] * us, 'us',
                    'process CPU time over the samples, less its idle rate (timers)'),
            ]
    if 'rate' in out:
        rate = out['rate']
        rows.append(Row('highest lossless wave/frequency rate, node', float(rate['node'][0]), 'bare relay',
                        float(rate['relay'][0]), 'Hz', f'ladder {",".join(map(str, RATES))} Hz, {seconds:g} s '
                        f'each, distinct omega per message; rollyaw/rao depth {RAO_DEPTH} (relay output 10); '
                        f'next rung: node {rate["node"][1]}; relay {rate["relay"][1]}'))
    if 'imu' in out:
        node, relay, delivery, n_node, n_relay = out['imu']
        half = 0.5 / UPDATE_RATE
        rows += [
            Row('imu -> next rollyaw/state, median', node * ms, 'relay imu echo + half the update period',
                (relay + half) * ms, 'ms', f'{n_node}/{n_relay} samples; update_rate {UPDATE_RATE:g} Hz: the '
                f'state waits for the next tick (mean {half * ms:.0f} ms)'),
            Row('tick -> rollyaw/state received (stamp to receipt), median', delivery * ms, 'bare relay imu echo',
                relay * ms, 'ms', 'the state path itself: predict, forecast, publish, DDS'),
        ]
        ir = out['imu_rate']
        rows.append(Row('highest lossless imu rate, node', float(ir['node'][0]), 'bare relay (imu echo)',
                        float(ir['relay'][0]), 'Hz', f'ladder {",".join(map(str, IMU_RATES))} Hz, {seconds:g} s '
                        f'each, counted by imu_received; next rung: node {ir["node"][1]}; relay {ir["relay"][1]}'))
    if 'cpu' in out:
        windows, warmup, window = out['cpu']
        for i, cpu in enumerate(windows, 1):
            rows.append(Row(f'node CPU share, typical load, window {i} of {len(windows)}', cpu['node'],
                            'bare node (the same topics), same inputs', cpu['bare'], '% of a core',
                            f'goal ratio <= 1.2; IMU 100 Hz (ship motion), update {UPDATE_RATE:g} Hz, sea state 1 Hz '
                            f'(a new omega each message); {window:g} s each after {warmup:g} s of the same load; '
                            f'{out.get("entities") or "same publications and subscriptions"}'))
    if 'vessel' in out:
        before, during, answered, parse, n = out['vessel']
        rows += [
            Row('longest rollyaw/state gap while a 256 KiB YAML file parses', during * ms, 'longest gap before',
                before * ms, 'ms', f'vessel_max_bytes default; parsed off the executor in {parse:.1f} s, '
                f'{n} states meanwhile ({n / parse:.1f} Hz of {UPDATE_RATE:g})'),
            Row('ros2 param set vessel answered after', answered * ms, 'SYNC_WAIT_S', 50.0, 'ms',
                'accepted, loaded behind, then set back (the file is no vessel)'),
        ]
    if 'memory' in out:
        mem_rate, rss_early, rss_late, relay_rss, early_s, total_s = out['memory']
        rows.append(Row('node RSS after the long run', rss_late / 1024, 'node RSS after the short run',
                        rss_early / 1024, 'MiB', f'{mem_rate} Hz distinct omega + 50 Hz imu; {total_s:g} s vs '
                        f'{early_s:g} s; growth {rss_late - rss_early:+d} KiB; relay RSS {relay_rss / 1024:.0f} '
                        f'MiB; exit codes {codes["node"]}/{codes["relay"]}/{codes["bare"]} on SIGINT'))
    return rows


if __name__ == '__main__':
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    for row in rows('--quick' in sys.argv):
        print(row)
