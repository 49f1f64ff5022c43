"""The node's table topics: ``sensor_msgs/PointCloud2`` messages laid out as a table of named FLOAT64 columns
(little-endian, dense, height 1; the column names carry their units), and :func:`table_columns` to read one.

Each :class:`Table` keeps one message per layout and fills its stamp and rows before each publish; rclpy
serializes it. Patching a serialized template instead would save about 30 us per message
(``bench/bench_ros_shortcuts.py``), 0.6 ms per second at the default 20 Hz forecast: not worth a bypass of
rclpy's conversion, so there is none.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from rclpy.serialization import serialize_message
from sensor_msgs.msg import PointCloud2, PointField

_F8 = np.dtype('<f8')


def new_table_message(fields: Sequence[str], rows: int, frame_id: str) -> PointCloud2:
    """A PointCloud2 laid out as ``rows`` x ``fields`` FLOAT64 columns (little-endian, dense, height 1).

    Parameters
    ----------
    fields : sequence of str
        Column names (with their unit suffixes).
    rows : int
        Number of rows (the message's width).
    frame_id : str
        header.frame_id.

    Returns
    -------
    sensor_msgs.msg.PointCloud2
        The message, its data zero-filled.
    """
    msg = PointCloud2()
    msg.header.frame_id = frame_id
    msg.fields = [PointField(name=name, offset=8 * i, datatype=PointField.FLOAT64, count=1)
                  for i, name in enumerate(fields)]
    msg.is_bigendian = False                 # the data is always written little-endian ('<f8')
    msg.point_step = 8 * len(fields)
    msg.is_dense = True
    msg.height, msg.width = 1, int(rows)
    msg.row_step = msg.point_step * msg.width
    msg.data = bytes(msg.row_step)
    return msg


class Table:
    """The message of one table topic: ``fields`` (column names), ``rows``, ``frame_id``.

    Parameters
    ----------
    fields : sequence of str
        Column names (with their unit suffixes).
    rows : int
        Number of rows.
    frame_id : str
        header.frame_id.
    """

    def __init__(self, fields: Sequence[str], rows: int, frame_id: str) -> None:
        self.fields, self.frame_id = tuple(fields), frame_id
        self.resize(rows)

    def resize(self, rows: int, frame_id: str | None = None) -> None:
        """Lay the message out for ``rows`` rows (and a new ``frame_id``).

        Parameters
        ----------
        rows : int
            Number of rows.
        frame_id : str, optional
            A new header.frame_id (None: keep it).
        """
        if frame_id is not None:
            self.frame_id = frame_id
        self.rows = int(rows)
        self.msg = new_table_message(self.fields, self.rows, self.frame_id)
        self.nbytes = self.msg.row_step

    def message(self, stamp: tuple[int, int], table: np.ndarray) -> PointCloud2:
        """The message stamped ``stamp`` = (sec, nanosec) with rows ``table`` (float64, rows x fields).

        Parameters
        ----------
        stamp : tuple of int
            (sec, nanosec) of header.stamp.
        table : numpy.ndarray
            Shape (rows, fields), in the units the column names say.

        Returns
        -------
        sensor_msgs.msg.PointCloud2
            The table's message (the same object at every call), filled.

        Raises
        ------
        ValueError
            When ``table`` does not have the layout's size.
        """
        data = np.ascontiguousarray(table, dtype=_F8).tobytes()
        if len(data) != self.nbytes:
            raise ValueError(f'table has {len(data)} bytes, the layout {self.nbytes}')
        msg = self.msg
        msg.header.stamp.sec, msg.header.stamp.nanosec = int(stamp[0]), int(stamp[1])
        msg.data = data
        return msg

    @property
    def data_offset(self) -> int:
        """Byte offset of the rows in the serialized message (CDR, as rclpy writes it).

        Where a raw subscriber finds them (the transport may pad the end of the buffer, so count from the start).
        """
        return len(serialize_message(self.msg)) - 1 - self.nbytes      # the rows, then one byte is_dense


def table_columns(msg: PointCloud2) -> dict[str, np.ndarray]:
    """{field name: float64 array of its rows} of a table made by :func:`new_table_message` (for consumers).

    Parameters
    ----------
    msg : sensor_msgs.msg.PointCloud2
        A table message.

    Returns
    -------
    dict
        {column name: float64 array of shape (rows,)}, in the units the names say.
    """
    names = [f.name for f in msg.fields]
    dtype = np.dtype({'names': names, 'formats': [_F8] * len(names), 'offsets': [f.offset for f in msg.fields],
                      'itemsize': msg.point_step})
    rows = np.frombuffer(bytes(msg.data), dtype=dtype, count=msg.width * msg.height)
    return {name: np.array(rows[name]) for name in names}
