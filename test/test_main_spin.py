"""The executables' spin loop (:func:`rollyaw_ros.ros.main.spin_until_stopped`): it keeps nothing per wake-up,
and it ends promptly when the stop future is set from another thread (a signal) or the context shuts down.

rclpy's own ``Executor.spin_until_future_complete`` (Jazzy) appends a done-callback to the future at every
wake-up and keeps them all until the future completes; the first test shows that growth on rclpy itself, so
that a later rclpy that fixes it is noticed, and the loop's absence of it.
"""
import threading
import time

import pytest

WAKEUPS_PER_S = 500.0        # a fast timer: 500 executor wake-ups a second
SPIN_S = 0.6


def _spinning_node(ctx, name):
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    node = Node(name, context=ctx)
    ticks = [0]
    node.create_timer(1.0 / WAKEUPS_PER_S, lambda: ticks.__setitem__(0, ticks[0] + 1))
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    return node, executor, ticks


def _spin_in_thread(spin, stop):
    thread = threading.Thread(target=spin, daemon=True)
    thread.start()
    time.sleep(SPIN_S)
    kept = len(stop._callbacks)          # rclpy's private list: exactly what grows
    stop.set_result(0)
    t0 = time.monotonic()
    thread.join(5.0)
    return kept, time.monotonic() - t0, thread.is_alive()


@pytest.mark.parametrize('loop', ['rclpy', 'rollyaw'])
def test_spin_keeps_nothing_per_wakeup_and_stops_promptly(ros_context, loop):
    from rclpy.task import Future

    from rollyaw_ros.ros.main import spin_until_stopped
    node, executor, ticks = _spinning_node(ros_context, f'spin_{loop}')
    stop = Future()
    try:
        if loop == 'rclpy':
            kept, took, alive = _spin_in_thread(lambda: executor.spin_until_future_complete(stop), stop)
        else:
            kept, took, alive = _spin_in_thread(lambda: spin_until_stopped(executor, stop), stop)
    finally:
        executor.shutdown()
        node.destroy_node()
    assert not alive and took < 1.0
    assert ticks[0] > 0.3 * WAKEUPS_PER_S * SPIN_S            # it did spin (at least 30 % of the timer's rate)
    if loop == 'rclpy':
        assert kept > 0.5 * ticks[0]                           # one kept callback per wake-up: the defect
    else:
        assert kept == 1                                       # the one wake-up callback, whatever the wake-ups


def test_spin_ends_when_the_context_shuts_down():
    import rclpy
    from rclpy.task import Future

    from rollyaw_ros.ros.main import spin_until_stopped
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node, executor, _ = _spinning_node(ctx, 'spin_context')
    stop = Future()
    thread = threading.Thread(target=lambda: _spin_catching(executor, stop, spin_until_stopped), daemon=True)
    thread.start()
    time.sleep(0.2)
    rclpy.shutdown(context=ctx)
    thread.join(5.0)
    assert not thread.is_alive()
    executor.shutdown()
    node.destroy_node()


def _spin_catching(executor, stop, spin):
    from rclpy.executors import ExternalShutdownException
    try:
        spin(executor, stop)
    except ExternalShutdownException:       # what main's caller takes as the normal end
        pass


@pytest.mark.parametrize('sim_time', [False, True])
def test_spin_stops_when_no_callback_is_ever_ready(ros_context, sim_time):
    """A node whose timers never fire -- on ``use_sim_time`` with no ``/clock`` (a bag paused or played to its
    end), or none at all -- and no input: the stop future still ends the loop at once. ``Executor.wake()``
    alone did not (rclpy waits on until a callback is ready): the node outlived SIGINT and SIGTERM.
    """
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from rclpy.task import Future

    from rollyaw_ros.ros.main import spin_until_stopped
    node = Node(f'spin_idle_{int(sim_time)}', context=ros_context,
                parameter_overrides=[Parameter('use_sim_time', value=sim_time)])
    fired = []
    if sim_time:
        node.create_timer(0.01, lambda: fired.append(1))      # on the ROS clock: never fires without /clock
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    stop = Future()
    try:
        thread = threading.Thread(target=lambda: spin_until_stopped(executor, stop), daemon=True)
        thread.start()
        time.sleep(0.3)
        assert thread.is_alive()                                # waiting, nothing to do
        stop.set_result(0)
        t0 = time.monotonic()
        thread.join(5.0)
        took = time.monotonic() - t0
    finally:
        executor.shutdown()
        node.destroy_node()
    assert not thread.is_alive() and took < 1.0, took
    assert not fired                                            # the timer was indeed idle
