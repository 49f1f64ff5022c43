"""The node's input rules without ROS, in one place: which topic values are usable, and when each input was
last seen.

Every check runs before any arithmetic on the value (comparisons only, then the conversion) and returns
``(value, None)`` for a usable input, the value the node should use, or ``(None, (class, reason))``; the
classes are :data:`REJECT_CLASSES`, counted by the node and reported in its inputs diagnostic. Reasons name
the topic as the node resolved it (after namespaces and remapping) and are bounded in length.

Physical bounds (README, topic table):

* wave frequency: finite, > 0 and inside the vessel's coefficient table (the RAO is not extrapolated);
* wave amplitude D (half the wave height): finite, 0 <= D <= :data:`MAX_AMPLITUDE_M`; below
  :data:`CALM_AMPLITUDE_M` the sea is taken as calm (D = 0), so no ratio of amplitudes is ever taken between
  a sub-micrometre wave and a real one;
* IMU orientation: finite, a unit quaternion (norm within :data:`QUATERNION_NORM_TOLERANCE` of 1, not zero),
  ``orientation_covariance`` finite with a non-negative diagonal (``[0] = -1`` means no orientation), roll
  within +/- :data:`MAX_ROLL_RAD` and pitch within +/- :data:`MAX_PITCH_RAD` after conversion to ENU.
"""
from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..core.errors import bounded, excerpt
from .frames import roll_pitch_yaw, to_enu, unmount  # noqa: F401 - roll_pitch_yaw re-exported

if TYPE_CHECKING:
    from ..core.vessel import Vessel

MAX_AMPLITUDE_M = 30.0          # a 60 m wave height: twice the highest wave reliably measured at sea (~26-29 m)
CALM_AMPLITUDE_M = 1e-6         # m: amplitudes below this are a calm sea (D = 0)
MAX_ROLL_RAD = 0.5 * math.pi    # 90 deg: beyond it the ship has capsized or the IMU is mounted wrong
MAX_PITCH_RAD = 0.25 * math.pi  # 45 deg: no ship pitches so far; the roll-yaw model has no pitch at all
QUATERNION_NORM_TOLERANCE = 0.1
# {input: its default topic name} and {input: the parameter of its timeout, s}
INPUTS = {'frequency': 'wave/frequency', 'amplitude': 'wave/amplitude', 'significant_height': 'wave/significant_height',
          'peak_period': 'wave/peak_period', 'spectrum': 'wave/spectrum', 'imu': 'imu', 'velocity': 'velocity',
          'odom': 'odom', 'wave_direction': 'wave/direction'}
TIMEOUTS = {name: f'{name}_timeout' for name in INPUTS} | {'velocity': 'speed_timeout', 'odom': 'speed_timeout'}
OMEGA_TOLERANCE = 1e-9         # rad/s, as core.vessel.Vessel.in_range


# The spectral sea-state inputs' classes (checked in app.sea_inputs, which re-exports this tuple).
SEA_REJECT_CLASSES = ('significant_height_nonfinite', 'significant_height_negative', 'significant_height_too_large',
                      'peak_period_nonfinite', 'peak_period_out_of_range', 'peak_period_out_of_table',
                      'spectrum_malformed', 'spectrum_nonfinite', 'spectrum_not_increasing', 'spectrum_negative',
                      'spectrum_outside_table', 'spectrum_too_large')
# The ship underway: speed through the water and the waves' direction (issue 24).
UNDERWAY_REJECT_CLASSES = ('speed_nonfinite', 'speed_too_large', 'wave_direction_nonfinite')
REJECT_CLASSES = ('frequency_nonfinite', 'frequency_nonpositive', 'frequency_out_of_table',
                  'amplitude_nonfinite', 'amplitude_negative', 'amplitude_too_large',
                  'imu_invalid', 'imu_out_of_bounds', 'imu_gated') + SEA_REJECT_CLASSES + UNDERWAY_REJECT_CLASSES
MAX_SPEED_M_S = 30.0            # 58 kn: beyond any displacement ship's speed through the water


def is_float(value: object) -> bool:
    """True for a float or an int that is not a bool (what a Float64 field may hold).

    Parameters
    ----------
    value : object
        A topic value.

    Returns
    -------
    bool
        Whether it is a number to check further.
    """
    return isinstance(value, float) or (isinstance(value, int) and not isinstance(value, bool))


def check_frequency(value: object, vessel: Vessel,
                    topic: str = 'wave/frequency') -> tuple[float | None, tuple[str, str] | None]:
    """``(omega, None)`` if ``value`` (rad/s) is a usable wave frequency for ``vessel``, else (None, (cls, why)).

    Parameters
    ----------
    value : object
        The topic value, rad/s.
    vessel : rollyaw_ros.core.vessel.Vessel
        The model (its table's frequency range).
    topic : str
        The topic's resolved name, for the reason.

    Returns
    -------
    tuple
        (omega rad/s, None) or (None, (reject class, bounded reason)).
    """
    if not is_float(value) or not math.isfinite(value):
        return None, ('frequency_nonfinite', bounded(f'{topic} {excerpt(value)} is not finite'))
    if value <= 0.0:
        return None, ('frequency_nonpositive', bounded(f'{topic} {value:g} rad/s is not > 0'))
    lo, hi = vessel.omega_range
    if not lo - OMEGA_TOLERANCE <= value <= hi + OMEGA_TOLERANCE:      # Vessel.in_range, without numpy
        return None, ('frequency_out_of_table', bounded(f'{topic} {value:g} rad/s is outside the table of '
                                                        f'{vessel.name} [{lo:g}, {hi:g}] rad/s'))
    return float(value), None


def check_amplitude(value: object, topic: str = 'wave/amplitude') -> tuple[float | None, tuple[str, str] | None]:
    """``(D, None)`` if ``value`` (m) is a usable wave amplitude, else (None, (class, reason)).

    D = 0 below :data:`CALM_AMPLITUDE_M`.

    Parameters
    ----------
    value : object
        The topic value, m.
    topic : str
        The topic's resolved name, for the reason.

    Returns
    -------
    tuple
        (D m, None) or (None, (reject class, bounded reason)).
    """
    return check_wave_height(value, topic, 'amplitude', MAX_AMPLITUDE_M, CALM_AMPLITUDE_M)


def check_wave_height(value: object, topic: str, name: str, maximum: float,
                      calm: float) -> tuple[float | None, tuple[str, str] | None]:
    """``(h, None)`` for a usable wave height or amplitude ``value`` (m) in [0, ``maximum``], 0 below ``calm``.

    Else (None, (``name``_nonfinite | _negative | _too_large, reason)). Shared by wave/amplitude and
    wave/significant_height.

    Parameters
    ----------
    value : object
        The topic value, m.
    topic : str
        The topic's resolved name, for the reason.
    name : str
        The reject classes' prefix ('amplitude', 'significant_height').
    maximum, calm : float
        The physical maximum and the calm threshold, m.

    Returns
    -------
    tuple
        (h m, None) or (None, (reject class, bounded reason)).
    """
    if not is_float(value) or not math.isfinite(value):
        return None, (f'{name}_nonfinite', bounded(f'{topic} {excerpt(value)} is not finite'))
    if value < 0.0:
        return None, (f'{name}_negative', bounded(f'{topic} {value:g} m is negative'))
    if value > maximum:
        return None, (f'{name}_too_large', bounded(f'{topic} {value:g} m is above the physical maximum '
                                                   f'{maximum:g} m'))
    return (0.0 if value < calm else float(value)), None


def check_speed(value: object, topic: str = 'velocity') -> tuple[float | None, tuple[str, str] | None]:
    """``(U, None)`` for a usable speed through the water (m/s, forward positive), else (None, (class, reason)).

    Astern is negative; usable: finite and at most :data:`MAX_SPEED_M_S` in magnitude.

    Parameters
    ----------
    value : object
        The speed, m/s.
    topic : str
        The topic's resolved name, for the reason.

    Returns
    -------
    tuple
        (U m/s, None) or (None, (reject class, bounded reason)).
    """
    if not is_float(value) or not math.isfinite(value):
        return None, ('speed_nonfinite', bounded(f'{topic} speed {excerpt(value)} is not finite'))
    if abs(value) > MAX_SPEED_M_S:
        return None, ('speed_too_large', bounded(f'{topic} speed {value:g} m/s is beyond +/-{MAX_SPEED_M_S:g} m/s '
                                                 '(no displacement ship goes that fast: check the units)'))
    return float(value), None


def check_wave_direction(value: object, convention: str = 'enu',
                         topic: str = 'wave/direction') -> tuple[float | None, tuple[str, str] | None]:
    """``(direction, None)``: the direction the waves come FROM as an ENU angle, else (None, (class, reason)).

    ENU: rad, counter-clockwise from east, like the ship's heading in rollyaw/state, wrapped to (-pi, pi]; from
    ``value`` given in ``convention`` ('enu', or 'compass': rad clockwise from north).

    Parameters
    ----------
    value : object
        The direction, rad in ``convention``.
    convention : str
        'enu' or 'compass'.
    topic : str
        The topic's resolved name, for the reason.

    Returns
    -------
    tuple
        (direction rad ENU, None) or (None, (reject class, bounded reason)).
    """
    if not is_float(value) or not math.isfinite(value):
        return None, ('wave_direction_nonfinite', bounded(f'{topic} {excerpt(value)} is not finite'))
    enu = 0.5 * math.pi - value if convention == 'compass' else value
    return math.remainder(float(enu), 2.0 * math.pi), None


def check_imu(quaternion: Sequence[float], orientation_covariance: Sequence[float], convention: str = 'enu',
              topic: str = 'imu', with_pitch: bool = False,
              mount: tuple[float, float, float, float] | None = None,
              ) -> tuple[tuple[float, ...] | None, tuple[str, str] | None]:
    """``((roll, yaw), None)`` in rad, ENU (REP 103), from an IMU orientation, or (None, (class, reason)).

    The orientation (x, y, z, w) and its 9-element row-major covariance given in ``convention`` ('enu' or
    'ned', see :mod:`.frames`), of the IMU's own axes: ``mount`` turns it into the ship's (an IMU mounted
    rotated, :func:`.frames.mounting`). With ``with_pitch``, ``((roll, yaw, pitch), None)`` (ENU/FLU pitch:
    positive bow down).

    Parameters
    ----------
    quaternion : sequence of float
        (x, y, z, w).
    orientation_covariance : sequence of float
        9 elements, row-major, rad^2 (``[0] = -1``: no orientation).
    convention : str
        'enu' or 'ned'.
    topic : str
        The topic's resolved name, for the reason.
    with_pitch : bool
        Also return the pitch.
    mount : tuple of float, optional
        :func:`.frames.mounting`'s correction (None: the IMU is aligned with the ship).

    Returns
    -------
    tuple
        ((roll, yaw[, pitch]) rad, None) or (None, (reject class, bounded reason)).
    """
    def bad(cls, why):
        return None, (cls, bounded(f'{topic}: {why}'))
    comps = _finite_floats(quaternion, 4)
    if comps is None:
        return bad('imu_invalid', 'orientation has NaN or inf')
    cov = _finite_floats(orientation_covariance, 9)
    if cov is None:
        return bad('imu_invalid', 'orientation_covariance has NaN or inf')
    if cov[0] == -1.0:
        return bad('imu_invalid', 'orientation_covariance[0] is -1: the IMU gives no orientation')
    if cov[0] < 0.0 or cov[4] < 0.0 or cov[8] < 0.0:
        return bad('imu_invalid', 'orientation_covariance has a negative variance on its diagonal')
    # Each component is finite and checked below to be at most ~1.1 in norm: the squares cannot overflow.
    x, y, z, w = comps
    if max(abs(x), abs(y), abs(z), abs(w)) > 2.0:
        return bad('imu_invalid', 'orientation quaternion norm is not 1')
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    if norm < 1e-6:
        return bad('imu_invalid', 'orientation is the zero quaternion')
    if abs(norm - 1.0) > QUATERNION_NORM_TOLERANCE:
        return bad('imu_invalid', f'orientation quaternion norm {norm:.3g} is not 1')
    if mount is not None:
        x, y, z, w = unmount(x, y, z, w, mount)
    roll, pitch, yaw = to_enu(*roll_pitch_yaw(x, y, z, w), convention)
    why = check_angles(roll, yaw, pitch, topic)
    if why is not None:
        return None, why
    return ((roll, yaw, pitch) if with_pitch else (roll, yaw)), None


def _finite_floats(values: Sequence[float], n: int) -> tuple[float, ...] | None:
    """``values`` as a tuple of ``n`` finite numbers (:func:`is_float`: no bool), or None.

    A message's float64 array (rclpy's fixed-size fields) and a tuple of Python floats (the node's quaternion)
    take a fast path with the same answer: neither can hold a bool or a non-number.
    """
    if type(values) is np.ndarray and values.dtype == np.float64:
        vals = tuple(values.tolist())
        return vals if len(vals) == n and all(map(math.isfinite, vals)) else None
    vals = tuple(values)
    if len(vals) != n:
        return None
    if all(type(c) is float for c in vals):
        return vals if all(map(math.isfinite, vals)) else None
    return vals if all(is_float(c) and math.isfinite(c) for c in vals) else None


def check_angles(roll: float, yaw: float, pitch: float = math.nan, topic: str = 'imu') -> tuple[str, str] | None:
    """None when decoded IMU angles can be used, else (class, reason): inf, or roll or pitch beyond its bound.

    Parameters
    ----------
    roll, yaw, pitch : float
        ENU roll, heading and pitch, rad (NaN: not measured).
    topic : str
        The input's name for the reason.

    Returns
    -------
    tuple of (str, str) or None
        ('imu_invalid' or 'imu_out_of_bounds', reason), or None.
    """
    if (type(roll) is float and type(yaw) is float and type(pitch) is float and abs(roll) <= MAX_ROLL_RAD
            and not math.isinf(yaw) and not abs(pitch) > MAX_PITCH_RAD):
        return None                                    # the usual case, decided as below, without the loop
    for name, value in (('roll', roll), ('yaw', yaw), ('pitch', pitch)):
        if not is_float(value) or math.isinf(value):
            return 'imu_invalid', bounded(f'{topic}: {name} is not a finite number or NaN')
    if abs(roll) > MAX_ROLL_RAD:
        return 'imu_out_of_bounds', bounded(f'{topic}: roll {math.degrees(roll):.1f} deg is beyond +/-'
                                            f'{math.degrees(MAX_ROLL_RAD):.0f} deg (capsized, or a mis-mounted IMU)')
    if abs(pitch) > MAX_PITCH_RAD:
        return 'imu_out_of_bounds', bounded(f'{topic}: pitch {math.degrees(pitch):.1f} deg is beyond +/-'
                                            f'{math.degrees(MAX_PITCH_RAD):.0f} deg (a mis-mounted IMU, or the wrong '
                                            'imu_convention)')
    return None


class InputClock:
    """Last receive time (s) of each input; ``age`` is inf before the first message.

    Parameters
    ----------
    names : iterable of str
        The inputs.
    """

    def __init__(self, names: Iterable[str]) -> None:
        self.last = {n: None for n in names}
        self.count = {n: 0 for n in names}

    def seen(self, name: str, now: float) -> None:
        """Record a message of ``name`` at ``now``.

        Parameters
        ----------
        name : str
            The input.
        now : float
            Receive time, s.
        """
        self.last[name] = now
        self.count[name] += 1

    def age(self, name: str, now: float) -> float:
        """Time since the last message of ``name``, s (inf before the first; never negative).

        Parameters
        ----------
        name : str
            The input.
        now : float
            The time now, s.

        Returns
        -------
        float
            The age, s.
        """
        t = self.last[name]
        return math.inf if t is None else max(0.0, now - t)

    def stale(self, name: str, now: float, timeout: float) -> bool:
        """True when ``name`` is older than ``timeout`` (never received: stale).

        Parameters
        ----------
        name : str
            The input.
        now, timeout : float
            The time now and the input's timeout, s.

        Returns
        -------
        bool
            Whether it is stale.
        """
        return self.age(name, now) > timeout


class InputCounters:
    """The node's tallies: rejected inputs, accepted IMU updates, internal faults and filter recoveries.

    Rejected inputs per class (cumulative and since the last report, with the last reason), accepted IMU
    updates, internal faults and filter recoveries with the last one's description. Every stored text is
    bounded in length (:func:`~rollyaw_ros.core.errors.bounded`).
    """

    def __init__(self) -> None:
        self.rejected = dict.fromkeys(REJECT_CLASSES, 0)
        self.recent = {}                 # class -> (count, last reason) since the last clear_recent()
        self.imu_accepted = 0
        self.faults = 0
        self.last_fault = ''
        self.recoveries = 0
        self.last_recovery = ''

    def reject(self, cls: str, reason: str) -> None:
        """Count a rejected input of class ``cls`` (one of :data:`REJECT_CLASSES`) with its reason.

        Parameters
        ----------
        reason : str
            One line (bounded here).
        """
        self.rejected[cls] += 1
        count, _ = self.recent.get(cls, (0, ''))
        self.recent[cls] = (count + 1, bounded(reason))

    def fault(self, where: str, exc: BaseException) -> str:
        """Count an internal fault; returns its one-line description.

        Parameters
        ----------
        where : str
            The callback or step that failed.
        exc : BaseException
            The exception.

        Returns
        -------
        str
            The bounded description.
        """
        self.faults += 1
        self.last_fault = bounded(f'{where}: {type(exc).__name__}: {exc}')
        return self.last_fault

    def recovered(self, why: str) -> str:
        """Count a filter recovery (a non-finite or failing filter rebuilt); returns its description.

        Parameters
        ----------
        why : str
            What happened.

        Returns
        -------
        str
            The bounded description.
        """
        self.recoveries += 1
        self.last_recovery = bounded(why)
        return self.last_recovery

    def clear_recent(self) -> None:
        """Start a new reporting period (after the inputs status was published)."""
        self.recent = {}
