"""Frames and angle conventions of the node's attitude input and output, without ROS.

Output (``rollyaw/state``) follows REP 103 / REP 105: body axes x forward, y left (port), z up (FLU);
orientation of that body frame in an ENU world frame (x east, y north, z up) as the ZYX quaternion
Rz(yaw) Ry(pitch) Rx(roll). Roll is positive starboard-down, yaw is counter-clockwise from east (ENU heading).

Input (``imu``) is either that ENU/FLU convention or the marine / aerospace NED convention: body x forward,
y right (starboard), z down (FRD), orientation in a NED world (x north, y east, z down), heading clockwise
from north. The two describe the same physical attitude with
``roll_ENU = roll_NED``, ``pitch_ENU = -pitch_NED``, ``yaw_ENU = pi/2 - heading_NED`` (wrapped),
because R_ENU_FLU = T R_NED_FRD S with T the NED->ENU axis swap [[0,1,0],[1,0,0],[0,0,-1]] and S the
FLU->FRD flip diag(1, -1, -1); ``test_node_units`` checks this identity against rotation matrices.
"""
from __future__ import annotations

import math

from ..core.angles import wrap_angle

CONVENTIONS = ('enu', 'ned')


def quaternion_from_roll_yaw(roll: float, yaw: float, pitch: float = 0.0) -> tuple[float, float, float, float]:
    """(x, y, z, w) of the ZYX rotation Rz(yaw) Ry(pitch) Rx(roll), angles in rad.

    Parameters
    ----------
    roll, yaw, pitch : float
        Euler angles, rad.

    Returns
    -------
    tuple of float
        The unit quaternion (x, y, z, w).
    """
    cr, sr = math.cos(0.5 * roll), math.sin(0.5 * roll)
    cp, sp = math.cos(0.5 * pitch), math.sin(0.5 * pitch)
    cy, sy = math.cos(0.5 * yaw), math.sin(0.5 * yaw)
    return (sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def roll_pitch_yaw(x: float, y: float, z: float, w: float) -> tuple[float, float, float]:
    """ZYX Euler angles (roll, pitch, yaw), rad, of a quaternion (normalized here; must not be zero).

    Parameters
    ----------
    x, y, z, w : float
        Quaternion components (any norm but zero).

    Returns
    -------
    tuple of float
        (roll, pitch, yaw), rad; pitch in [-pi/2, pi/2], roll and yaw in (-pi, pi].
    """
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


def mounting(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float] | None:
    """The correction for an IMU mounted rotated in the ship, or None when it is aligned (all three 0).

    The IMU's body axes relative to the ship's body axes (both of the IMU's convention: FLU for 'enu', FRD for
    'ned') as ZYX Euler angles: the IMU frame is the ship frame turned by Rz(yaw) Ry(pitch) Rx(roll). The
    returned quaternion q_SI* turns a measured orientation q_WI (world <- IMU) into the ship's, q_WS = q_WI q_SI*
    (:func:`unmount`).

    Parameters
    ----------
    roll, pitch, yaw : float
        The mounting angles, rad.

    Returns
    -------
    tuple of float or None
        (x, y, z, w) of q_SI*, None for an aligned IMU.
    """
    if roll == 0.0 and pitch == 0.0 and yaw == 0.0:
        return None
    x, y, z, w = quaternion_from_roll_yaw(roll, yaw, pitch)
    return -x, -y, -z, w


def unmount(x: float, y: float, z: float, w: float,
            correction: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
    """The ship's orientation q_WI q_SI* from the IMU's (x, y, z, w) and :func:`mounting`'s correction.

    Parameters
    ----------
    x, y, z, w : float
        The IMU's orientation quaternion.
    correction : tuple of float
        (x, y, z, w) of q_SI*.

    Returns
    -------
    tuple of float
        (x, y, z, w) of the ship's orientation (the norm of the input's).
    """
    bx, by, bz, bw = correction
    return (w * bx + x * bw + y * bz - z * by,
            w * by - x * bz + y * bw + z * bx,
            w * bz + x * by - y * bx + z * bw,
            w * bw - x * bx - y * by - z * bz)


def to_enu(roll: float, pitch: float, yaw: float, convention: str) -> tuple[float, float, float]:
    """(roll, pitch, yaw) of the ENU/FLU convention from Euler angles given in ``convention`` ('enu' or 'ned').

    Parameters
    ----------
    roll, pitch, yaw : float
        Euler angles in ``convention``, rad (yaw: the NED heading, clockwise from north, for 'ned').
    convention : str
        'enu' (returned unchanged) or 'ned'.

    Returns
    -------
    tuple of float
        (roll, pitch, yaw) in ENU/FLU, rad; yaw counter-clockwise from east.
    """
    if convention == 'ned':
        return roll, -pitch, wrap_angle(0.5 * math.pi - yaw)
    return roll, pitch, yaw
