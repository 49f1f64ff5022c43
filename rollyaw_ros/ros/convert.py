"""Conversions between ROS messages and the numerical core: the one place where the node's outputs are built
(and where the IMU message is taken apart for :func:`rollyaw_ros.app.inputs.check_imu`).

Angles follow REP 103 / REP 105 (:mod:`rollyaw_ros.app.frames`): radians, body x forward, y left, z up,
orientation in an ENU world as a ZYX quaternion. The roll-yaw model has no pitch: published orientations
have pitch 0 and a pitch variance of :data:`UNMODELLED_VARIANCE` ("not estimated").

``rollyaw/forecast``, ``rollyaw/rao`` and the other table topics are ``sensor_msgs/PointCloud2`` tables
(:mod:`.tables`): a header (stamp, frame_id), one row ("point") per record, named FLOAT64 columns whose
names carry their units (docs/node.md says why this type). :func:`table_columns` reads one back.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from sensor_msgs.msg import Imu

from ..app.frames import quaternion_from_roll_yaw, roll_pitch_yaw  # noqa: F401 - re-exported for callers
from ..app.inputs import check_imu
from ..app.published_forecast import FORECAST_FIELDS  # noqa: F401 - re-exported: the forecast table's columns
from ..core.errors import bounded
from .tables import Table, new_table_message, table_columns  # noqa: F401 - re-exported: the table topics

if TYPE_CHECKING:
    from builtin_interfaces.msg import Time
    from std_msgs.msg import Header

    from ..app.status import Status

# Variance (rad^2, rad^2/s^2) published for pitch and pitch rate, which the roll-yaw model does not estimate:
# large enough that any fusion node (e.g. robot_localization) gives it no weight.
UNMODELLED_VARIANCE = 1.0e6

RAO_FIELDS = ('omega_rad_per_s', 'Z4c_abs_rad_per_m', 'Z4c_arg_rad', 'Z6c_abs_rad_per_m', 'Z6c_arg_rad',
              'Z4_abs_rad_per_m', 'Z6_abs_rad_per_m', 'wn_rad_per_s', 'wnR_rad_per_s', 'wnI_rad_per_s')

LEVEL_BYTES = (DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR, DiagnosticStatus.STALE)


# ------------------------------------------------------------------------------------------ inputs

def imu_roll_yaw(msg: Imu, convention: str = 'enu',
                 topic: str = 'imu') -> tuple[tuple[float, ...] | None, tuple[str, str] | None]:
    """``((roll, yaw), None)`` (rad, ENU) from an Imu message's orientation, or (None, (class, reason)).

    :func:`rollyaw_ros.app.inputs.check_imu` on its fields.

    Parameters
    ----------
    msg : sensor_msgs.msg.Imu
        The message.
    convention : str
        'enu' or 'ned'.
    topic : str
        The topic's resolved name, for the reason.

    Returns
    -------
    tuple
        ((roll, yaw) rad, None) or (None, (reject class, bounded reason)).
    """
    q = msg.orientation
    return check_imu((q.x, q.y, q.z, q.w), msg.orientation_covariance, convention, topic)


# ------------------------------------------------------------------------------------------ state

def new_state_message(frame_id: str) -> Imu:
    """An Imu message prepared for :func:`fill_state`: no linear acceleration (covariance[0] = -1).

    Parameters
    ----------
    frame_id : str
        header.frame_id.

    Returns
    -------
    sensor_msgs.msg.Imu
        The message.
    """
    msg = Imu()
    msg.header.frame_id = frame_id
    msg.linear_acceleration_covariance[0] = -1.0
    return msg


def fill_state(msg: Imu, stamp: Time, roll: float, yaw: float, roll_rate: float, yaw_rate: float,
               orientation_cov: Sequence[Sequence[float]], rate_cov: Sequence[Sequence[float]]) -> Imu:
    """Write the filtered state into ``msg`` (reused between publishes).

    ``orientation_cov`` and ``rate_cov`` are 2x2 (roll, yaw) covariances, rad^2 and rad^2/s^2; they go on the
    x and z axes of the 3x3 row-major Imu covariances, pitch gets :data:`UNMODELLED_VARIANCE`. The rates are
    the Euler-angle rates d(roll)/dt and d(yaw)/dt on x and z (equal to the body rates p, r to first order in
    roll, the order of the linear model).

    Parameters
    ----------
    msg : sensor_msgs.msg.Imu
        The state message (from :func:`new_state_message`).
    stamp : builtin_interfaces.msg.Time
        header.stamp.
    roll, yaw : float
        ENU roll and heading, rad.
    roll_rate, yaw_rate : float
        Their rates, rad/s.
    orientation_cov : sequence of sequence of float
        2x2 (roll, yaw) covariance, rad^2.
    rate_cov : sequence of sequence of float
        2x2 (roll rate, yaw rate) covariance, rad^2/s^2.

    Returns
    -------
    sensor_msgs.msg.Imu
        ``msg``, filled.
    """
    msg.header.stamp = stamp
    qx, qy, qz, qw = quaternion_from_roll_yaw(roll, yaw)
    o = msg.orientation
    o.x, o.y, o.z, o.w = qx, qy, qz, qw
    v = msg.angular_velocity
    v.x, v.y, v.z = roll_rate, 0.0, yaw_rate
    for cov, src in ((msg.orientation_covariance, orientation_cov), (msg.angular_velocity_covariance, rate_cov)):
        cov[0], cov[2], cov[6], cov[8] = src[0][0], src[0][1], src[1][0], src[1][1]
        cov[1] = cov[3] = cov[5] = cov[7] = 0.0
        cov[4] = UNMODELLED_VARIANCE
    return msg


# ------------------------------------------------------------------------------------------ tables

def stamp_of(t: float) -> tuple[int, int]:
    """(sec, nanosec) of a node-clock time in s.

    Parameters
    ----------
    t : float
        Node-clock time, s.

    Returns
    -------
    tuple of int
        (sec, nanosec), nanosec at most 999999999.
    """
    sec = math.floor(t)
    return int(sec), min(int(round((t - sec) * 1e9)), 999_999_999)


def stamp_seconds(header: Header) -> float:
    """The time of a message header, s.

    Parameters
    ----------
    header : std_msgs.msg.Header
        The header.

    Returns
    -------
    float
        stamp.sec + 1e-9 stamp.nanosec, s.
    """
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


# ------------------------------------------------------------------------------------------ diagnostics

def status(name: str, content: Status, hardware_id: str) -> DiagnosticStatus:
    """A DiagnosticStatus from a :class:`~rollyaw_ros.app.status.Status`.

    Level 0..3 = OK, WARN, ERROR, STALE; key/value pairs formatted by :func:`format_value`. Every text is
    bounded in length.

    Parameters
    ----------
    name : str
        The status name (:func:`rollyaw_ros.app.status.status_name`).
    content : rollyaw_ros.app.status.Status
        Level, message, key/values.
    hardware_id : str
        The hardware id.

    Returns
    -------
    diagnostic_msgs.msg.DiagnosticStatus
        The message.
    """
    out = DiagnosticStatus()
    out.name, out.message, out.hardware_id = bounded(name), bounded(content.message), bounded(hardware_id)
    out.level = LEVEL_BYTES[content.level]
    out.values = [KeyValue(key=bounded(k), value=bounded(v if isinstance(v, str) else format_value(v)))
                  for k, v in content.values]
    return out


def format_value(value: object) -> str:
    """A key/value's text: 'true'/'false' for a bool, 6 significant digits for a float, else ``str``.

    Parameters
    ----------
    value : object
        The value.

    Returns
    -------
    str
        Its text.
    """
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        return f'{value:.6g}'
    return str(value)


def level_of(status_msg: DiagnosticStatus) -> int:
    """The level of a DiagnosticStatus as an int 0..3.

    Parameters
    ----------
    status_msg : diagnostic_msgs.msg.DiagnosticStatus
        The message (its level a byte).

    Returns
    -------
    int
        0 OK, 1 WARN, 2 ERROR, 3 STALE.
    """
    lvl = status_msg.level
    return lvl[0] if isinstance(lvl, (bytes, bytearray)) else int(lvl)
