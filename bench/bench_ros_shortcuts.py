"""The two places the node does something rclpy offers a way for, each against rclpy's own way in the same run
(issue 22, item 8): keep a shortcut only where its row shows it pays.

* table topics: patching a serialized PointCloud2 template (stamp and rows; what the node did before issue 22)
  against filling a ``PointCloud2`` message and letting rclpy serialize it (what ``Publisher.publish(msg)``
  does, and what ``ros/tables.Table`` does now), for the 30-row forecast published at every tick and the
  one-row RAO: about 30 us per message, 0.6 ms/s at 20 Hz -- not worth the bypass;
* repeated log lines: the application core's throttle (``RollYawCore._log`` with a key: a dictionary look-up
  and the count of lines suppressed, also in ``rollyaw replay``), against rclpy's
  ``logger.warning(..., throttle_duration_sec=2)`` for a line that is suppressed.
"""
from __future__ import annotations

import os
import sys

import numpy as np
from run import Row, best_of

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))


def _table_rows(rows, quick):
    import struct

    from rclpy.serialization import serialize_message

    from rollyaw_ros.ros.convert import FORECAST_FIELDS
    from rollyaw_ros.ros.tables import Table
    table = Table(FORECAST_FIELDS, rows, 'base_link')
    data = np.random.default_rng(0).normal(size=(rows, len(FORECAST_FIELDS)))
    buf = serialize_message(table.message((7, 9), data))          # the template: its bytes around the rows
    n_data = table.nbytes
    head, mid, tail = buf[:4], buf[12:len(buf) - 1 - n_data], buf[-1:]
    stamp = struct.Struct('<iI')

    def template():
        return b''.join((head, stamp.pack(7, 9), mid, np.ascontiguousarray(data, dtype='<f8').tobytes(), tail))

    assert template() == buf
    n = 200 if quick else 2000
    patched = best_of(template, repeat=5, number=n)
    rclpy_way = best_of(lambda: serialize_message(table.message((7, 9), data)), repeat=5, number=n)
    return Row(f'table topic publish payload, {rows} rows: rclpy serializes the message (used)', rclpy_way * 1e6,
               'a patched serialized template (not used)', patched * 1e6, 'us',
               'per message; the forecast goes out at every tick (20 Hz default)')


def _log_rows(quick):
    import rclpy
    from rclpy.logging import get_logger

    from rollyaw_ros.app.parameters import defaults
    from rollyaw_ros.app.rollyaw_core import RollYawCore
    from rollyaw_ros.io.vessel_file import default_vessel
    rclpy.logging.set_logger_level('bench_shortcuts', rclpy.logging.LoggingSeverity.INFO)
    logger = get_logger('bench_shortcuts')
    values = dict(defaults(), vessel='baghfalaki2012_150m.yaml')
    core = RollYawCore(values, default_vessel(), worker='inline')
    core.log('warning', 'first', key='bench')        # the first goes out; the ones timed are suppressed
    logger.warning('first', throttle_duration_sec=3600.0)
    n = 200 if quick else 2000
    ours = best_of(lambda: core.log('warning', 'rejected wave/frequency: ...', key='bench'), repeat=5, number=n)
    os.environ['RCUTILS_CONSOLE_OUTPUT_FORMAT'] = '{message}'
    stderr = os.dup(2)
    os.dup2(os.open(os.devnull, os.O_WRONLY), 2)
    try:
        theirs = best_of(lambda: logger.warning('rejected wave/frequency: ...', throttle_duration_sec=3600.0),
                         repeat=5, number=n)
    finally:
        os.dup2(stderr, 2)
    core.drain()
    core.shutdown()
    return Row('suppressed repeated log line: the core\'s throttle', ours * 1e6,
               'rclpy logger.warning(throttle_duration_sec=...)', theirs * 1e6, 'us',
               'per rejected input of a flood (a topic fuzzed at 1 kHz); the core also counts what it suppressed')


def rows(quick):
    return [_table_rows(30, quick), _table_rows(1, quick), _log_rows(quick)]


if __name__ == '__main__':
    for row in rows('--quick' in sys.argv):
        print(row)
