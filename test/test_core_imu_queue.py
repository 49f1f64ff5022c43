"""IMU messages queued in the application core (:meth:`RollYawCore.queue_imu`, what rollyaw_node does with a
tick timer) give exactly what the same messages taken one by one (:meth:`RollYawCore.on_imu`) give: they are
taken in order, with their own times, before the core's next call of any kind.
"""
import math

import numpy as np

from rollyaw_ros.app import parameters as P
from rollyaw_ros.app.frames import quaternion_from_roll_yaw
from rollyaw_ros.app.rollyaw_core import IMU_QUEUE_MAX, RollYawCore

COV = [1e-4] + [0.0] * 8


def _run(queued, seconds=20.0, imu_rate=100.0, tick_rate=20.0):
    values = P.defaults()
    _, vessel = P.check(values)
    core = RollYawCore(values, vessel, worker='inline')
    rng = np.random.default_rng(5)
    rows, logs = [], []
    per_tick = int(round(imu_rate / tick_rate))
    for k in range(int(seconds * imu_rate)):
        t = k / imu_rate
        if k % int(imu_rate) == 0:       # the sea state once a second, a new frequency each time
            core.on_wave('frequency', t, 0.6 + 0.01 * math.sin(k))
            core.on_wave('amplitude', t, 0.5)
        roll = 0.05 * math.sin(0.6 * t) + 0.01 * rng.standard_normal()
        yaw = 0.1 + 0.02 * math.sin(0.6 * t + 1.0)
        q = quaternion_from_roll_yaw(roll, yaw)
        if k == 777:
            q = (float('nan'), 0.0, 0.0, 1.0)            # a bad message: refused in its place in the order
        (core.queue_imu if queued else core.on_imu)(t, q, COV)
        if k % per_tick == per_tick - 1:
            out = core.tick(t)
            if out is not None:
                state, forecast = out
                rows.append(np.concatenate([[state.roll, state.yaw, state.roll_rate], forecast.ravel()]))
        logs.extend(o for o in core.drain() if o.topic != 'log')
    stats = core.statuses(seconds)
    return core, np.array(rows), logs, stats


def test_queued_imu_gives_the_results_of_imu_taken_one_by_one():
    a, rows_a, out_a, st_a = _run(queued=False)
    b, rows_b, out_b, st_b = _run(queued=True)
    assert rows_a.shape == rows_b.shape and rows_a.shape[0] > 300
    np.testing.assert_array_equal(rows_a, rows_b)
    assert [o.topic for o in out_a] == [o.topic for o in out_b]
    assert a.counters.imu_accepted == b.counters.imu_accepted > 0
    assert a.input_clock.count['imu'] == b.input_clock.count['imu']
    assert [s for _, s in st_a] == [s for _, s in st_b]
    assert b.imu_queued == 0


def test_the_queue_is_bounded_and_taken_before_any_other_call():
    values = P.defaults()
    _, vessel = P.check(values)
    core = RollYawCore(values, vessel, worker='inline')
    for k in range(IMU_QUEUE_MAX - 1):
        core.queue_imu(k * 0.01, quaternion_from_roll_yaw(0.01, 0.1), COV)
    assert core.imu_queued == IMU_QUEUE_MAX - 1 and core.input_clock.count['imu'] == 0
    core.queue_imu(1.0, quaternion_from_roll_yaw(0.01, 0.1), COV)
    assert core.imu_queued == 0 and core.input_clock.count['imu'] == IMU_QUEUE_MAX     # full: taken at once
    core.queue_imu(1.01, quaternion_from_roll_yaw(0.01, 0.1), COV)
    core.on_wave('frequency', 1.02, 0.6)                          # another input takes the queue first
    assert core.imu_queued == 0 and core.input_clock.count['imu'] == IMU_QUEUE_MAX + 1
    core.queue_imu(1.03, quaternion_from_roll_yaw(0.01, 0.1), COV)
    core.statuses(1.04)
    assert core.imu_queued == 0


def test_a_queued_message_that_raises_is_a_fault_not_the_loss_of_the_others_or_the_tick(monkeypatch):
    values = P.defaults()
    _, vessel = P.check(values)
    core = RollYawCore(values, vessel, worker='inline')
    core.on_wave('frequency', 0.0, 0.6)
    core.on_wave('amplitude', 0.0, 0.5)
    real = core._imu_sample
    calls = []

    def flaky(t, *angles):
        calls.append(t)
        if len(calls) == 2:
            raise RuntimeError('boom')
        return real(t, *angles)
    monkeypatch.setattr(core, '_imu_sample', flaky)
    for k in range(4):
        core.queue_imu(0.01 * (k + 1), quaternion_from_roll_yaw(0.01, 0.1), COV)
    assert core.tick(0.05) is not None                       # the tick ran
    assert calls == [0.01, 0.02, 0.03, 0.04] and core.input_clock.count['imu'] == 3
    assert core.counters.faults == 1
    assert any('internal fault' in o.value[1] for o in core.drain() if o.topic == 'log')
