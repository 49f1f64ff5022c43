"""Recorded inputs of the node as time-ordered events (``rollyaw replay``, ``rollyaw seastate``): a CSV of
decoded samples or a rosbag2 of the node's own topics. SI units; columns name them.

CSV: ``t_s``, ``roll_rad`` (ENU roll), ``yaw_rad`` (the heading; optional: a motion unit that logs no heading
gives the roll alone, with a note), optional ``pitch_rad`` (ENU/FLU, bow down positive) — each angle may be
given in degrees instead, as ``roll_deg``, ``yaw_deg``, ``pitch_deg`` (not both) —, optional sea-state
columns ``omega_rad_per_s`` (the regular wave's frequency; the old name ``omega_rad_s`` is still read, with a
note), ``amplitude_m``, ``hs_m``, ``tp_s``, the ship underway
``speed_m_per_s`` (through the water) and ``wave_direction_rad`` (where the waves come from, in the
parameters' ``wave_direction_convention``), and truth columns ``roll_true_rad``, ``yaw_true_rad``; an empty
cell is no message at that time; a column not read is named in a note. Header names may carry blanks after the
commas. rosbag2 (MCAP or sqlite3, read with ``rosbags``): topics ending in
``wave/frequency``, ``wave/amplitude``, ``wave/significant_height`` (or ``wave/hs``), ``wave/peak_period`` (or
``wave/tp``), ``wave/spectrum`` (Float64MultiArray), ``wave/direction``, ``imu``, ``velocity``
(TwistStamped) and ``odom`` (Odometry); time = the recorded receive time.
"""
from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..core.errors import InputError
from .files import MAX_DATA_BYTES, keys_text, path_text, quote, read_text_limited

SEA_COLUMNS = {'omega_rad_per_s': 'frequency', 'amplitude_m': 'amplitude', 'hs_m': 'significant_height',
               'tp_s': 'peak_period', 'speed_m_per_s': 'velocity', 'wave_direction_rad': 'wave_direction'}
OLD_COLUMNS = {'omega_rad_s': 'omega_rad_per_s'}       # read with a note (units rule: `_per_` divides)
ANGLES = ('roll', 'yaw', 'pitch')        # read from <name>_rad, or <name>_deg in degrees
READ_COLUMNS = {'t_s', 'roll_true_rad', 'yaw_true_rad', *(f'{a}_{u}' for a in ANGLES for u in ('rad', 'deg'))}
ROLL_RMS_IMPLAUSIBLE_RAD = 0.5             # rad (29 deg RMS): no ship rolls so; a _rad column in degrees does
HEADING_IMPLAUSIBLE_RAD = 7.0              # rad: beyond [-pi, 2 pi) with a margin; a heading in degrees is there
SPARSE_IMU_S = 10.0                        # s: IMU rows this far apart (median) are most likely stamped in ms
BAG_TOPICS = {'wave/frequency': 'frequency', 'wave/amplitude': 'amplitude', 'wave/significant_height':
              'significant_height', 'wave/peak_period': 'peak_period', 'wave/hs': 'significant_height',
              'wave/tp': 'peak_period', 'wave/spectrum': 'spectrum', 'wave/direction': 'wave_direction', 'imu': 'imu',
              'velocity': 'velocity', 'odom': 'odom'}


@dataclass
class Event:
    """One recorded input at one time.

    Attributes
    ----------
    t : float
        Time, s (a CSV's ``t_s``, a bag's receive time).
    kind : str
        A wave input name ('frequency', 'amplitude', 'significant_height', 'peak_period', 'spectrum',
        'wave_direction'), 'velocity' or 'odom' (the speed), or 'imu'.
    value : object
        The input in SI (rad/s, m, s, rad, m/s; a spectrum as (data, labels, sizes)); for 'imu' (roll, yaw,
        pitch) in rad, pitch NaN when not recorded, or ('raw', orientation x, y, z, w, 9-element
        orientation_covariance) from a bag.
    truth : tuple
        (roll_true, yaw_true) in rad of a CSV row that has them, else None.
    """

    t: float
    kind: str
    value: object
    truth: tuple = None


@dataclass
class Recording:
    """The events of a file, in file order, and notes for the user (e.g. an old column name).

    Attributes
    ----------
    events : list of Event
        The events.
    notes : list of str
        Notes for the user.
    """

    events: list
    notes: list = field(default_factory=list)


def _number(text):
    text = text.strip()
    return None if text == '' else float(text)


def _angle(row, column, unit):
    value = _number(row[column])
    return None if value is None else value * unit


def read_csv(path: str | os.PathLike, max_events: int | None = None) -> Recording:
    """The :class:`Recording` of a replay CSV (module docstring), in row order.

    A row's sea-state inputs come before its IMU sample.

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file, at most :data:`~rollyaw_ros.io.files.MAX_DATA_BYTES`.
    max_events : int, optional
        Most events read (None: no limit).

    Returns
    -------
    Recording
        The events, SI.

    Raises
    ------
    InputError
        For an unreadable or oversized file, a missing column, a cell that is not a number, a time that is not
        finite, more than ``max_events`` events, or a file that is not CSV.
    """
    shown = path_text(path)
    events, notes = [], []
    text = read_text_limited(path, InputError, 'replay CSV', MAX_DATA_BYTES)
    reader = csv.DictReader(text.splitlines())
    try:
        reader.fieldnames = [name.strip() for name in (reader.fieldnames or ())]   # blanks after the commas
        cols = set(reader.fieldnames)
        angle = {}                                  # roll, yaw, pitch: (column, its unit in rad)
        for name in ANGLES:
            both = [c for c in (f'{name}_rad', f'{name}_deg') if c in cols]
            if len(both) == 2:
                raise InputError(f'{shown}: both {name}_rad and {name}_deg: one {name} column, please')
            if both:
                angle[name] = (both[0], 1.0 if both[0].endswith('_rad') else math.pi / 180.0)
        missing = [c for c, ok in (('t_s', 't_s' in cols), ('roll_rad (or roll_deg)', 'roll' in angle)) if not ok]
        if missing:
            raise InputError(f'{shown}: missing column(s) {", ".join(missing)}')
        has_yaw = 'yaw' in angle
        if not has_yaw:
            notes.append(f'{shown}: no yaw_rad column: the roll alone (no heading is estimated or forecast)')
        names = {}                                  # CSV column -> column it is read as, in SEA_COLUMNS order
        old_of = {new: old for old, new in OLD_COLUMNS.items()}
        for new in SEA_COLUMNS:
            if new in cols:
                names[new] = new
            elif old_of.get(new) in cols:
                names[old_of[new]] = new
                notes.append(f'{shown}: column {old_of[new]} is read as {new} (the old name; please rename it)')
        truth = {'roll_true_rad', 'yaw_true_rad'} <= cols
        unread = sorted(cols - READ_COLUMNS - set(SEA_COLUMNS) - set(OLD_COLUMNS) - {''})
        if unread:                                  # e.g. speed_kn for speed_m_per_s: say so, not silently
            notes.append(f'{shown}: column(s) {keys_text(unread, 5, quote)} not read (the columns read: '
                         f'{", ".join(sorted(READ_COLUMNS | set(SEA_COLUMNS)))})')
        for i, row in enumerate(reader, start=2):
            if max_events is not None and len(events) > max_events:
                raise InputError(f'{shown}: more than {max_events} events by line {i} (the memory budget; '
                                 'ROLLYAW_MEMORY_BUDGET_MIB)')
            try:
                t = _number(row['t_s'])
                sea = {SEA_COLUMNS[new]: _number(row[col]) for col, new in names.items()}
                roll, yaw, pitch = (_angle(row, *angle[a]) if a in angle else None for a in ANGLES)
                tr = (_number(row['roll_true_rad']), _number(row['yaw_true_rad'])) if truth else None
            except (ValueError, TypeError, AttributeError):
                raise InputError(f'{shown}: line {i}: not a number') from None
            if t is None or not math.isfinite(t):
                raise InputError(f'{shown}: line {i}: t_s must be a finite number')
            for kind, value in sea.items():
                if value is not None:
                    events.append(Event(t, kind, value))
            if roll is not None or yaw is not None:
                events.append(Event(t, 'imu', tuple(math.nan if v is None else v for v in (roll, yaw, pitch)), tr))
    except csv.Error:
        raise InputError(f'{shown}: not a valid CSV file (at line {reader.line_num})') from None
    notes += _unit_notes(shown, angle, [(e.t, *e.value[:2]) for e in events if e.kind == 'imu'])
    return Recording(events, notes)


def _unit_notes(shown, angle, imu):
    """Notes on a record whose numbers look like other units than its columns say: a roll column in rad with an
    RMS (about zero) above :data:`ROLL_RMS_IMPLAUSIBLE_RAD`, which no ship rolls (degrees; the node refuses |roll|
    above 90 deg outright), a heading in rad beyond :data:`HEADING_IMPLAUSIBLE_RAD` (degrees), IMU rows
    :data:`SPARSE_IMU_S` or more apart (milliseconds under ``t_s``). ``imu``: the (t, roll, yaw) of the IMU rows.
    """
    if not imu:
        return []
    t, roll, yaw = np.asarray(imu, dtype=float).T
    notes = []
    roll = roll[np.isfinite(roll)]
    if angle['roll'][1] == 1.0 and roll.size:
        rms = float(np.sqrt(np.mean(roll * roll)))
        if rms > ROLL_RMS_IMPLAUSIBLE_RAD:
            notes.append(f'{shown}: {angle["roll"][0]} has an RMS of {rms:.3g} rad ({math.degrees(rms):.0f} deg), '
                         'more than any ship rolls: if the record is in degrees, name its columns roll_deg, yaw_deg '
                         '(and pitch_deg)')
    stamps = np.unique(t)
    if stamps.size > 2 and (step := float(np.median(np.diff(stamps)))) >= SPARSE_IMU_S:
        notes.append(f'{shown}: the IMU rows are {step:.4g} s apart (median) and t_s is in seconds: if the times '
                     'are milliseconds, divide them by 1000 (the data-driven model needs 1 Hz or faster)')
    yaw = yaw[np.isfinite(yaw)]
    if 'yaw' in angle and angle['yaw'][1] == 1.0 and yaw.size:
        top = float(np.max(np.abs(yaw)))
        if top > HEADING_IMPLAUSIBLE_RAD:
            notes.append(f'{shown}: {angle["yaw"][0]} reaches {top:.4g} rad, more than a turn: if the heading is in '
                         'degrees, name the column yaw_deg (a heading unwrapped over several turns is read as it is)')
    return notes


def read_bag(path: str | os.PathLike, max_events: int | None = None,
             remap: dict[str, str] | None = None) -> Recording:
    """The :class:`Recording` of a rosbag2 directory or file (MCAP or sqlite3), by receive time.

    A topic is read by its name (:func:`bag_kind`), or as ``remap`` says (``{'imu': '/imu/data'}``: the node's
    topic name to the bag's, as a ROS remapping ``imu:=/imu/data``). A bag without an IMU topic of the node's
    name but with exactly one ``sensor_msgs/msg/Imu`` topic reads that one as the IMU, with a note; with several,
    none is guessed (an error naming them). Topics not read are named in a note.

    Parameters
    ----------
    path : str or os.PathLike
        The bag.
    max_events : int, optional
        Most messages (None: no limit), counted from the bag's index before any message is read.
    remap : dict, optional
        {node topic name (a key of :data:`BAG_TOPICS`): the bag's topic}.

    Returns
    -------
    Recording
        The events of the topics read, SI, and the notes.

    Raises
    ------
    InputError
        For more than ``max_events`` messages, a remapped topic the bag does not have, several IMU topics and
        none of the node's name, or a bag rosbags cannot read (one line naming the file).
    """
    from rosbags.highlevel import AnyReader
    shown = path_text(path)
    remap = dict(remap or {})
    bad = sorted(set(remap) - set(BAG_TOPICS))
    if bad:
        raise InputError(f'--remap {quote(bad[0])}: not an input of the node (one of {", ".join(BAG_TOPICS)})')
    events, notes = [], []
    try:
        with AnyReader([Path(path)]) as reader:
            kinds = _bag_kinds(reader.connections, remap, shown, notes)
            conns = [c for c in reader.connections if c.topic in kinds]
            count = sum(int(getattr(c, 'msgcount', 0) or 0) for c in conns)
            if max_events is not None and count > max_events:
                raise InputError(f'{shown}: {count} messages, more than {max_events} (the memory '
                                 'budget; ROLLYAW_MEMORY_BUDGET_MIB)')
            for conn, stamp, raw in reader.messages(connections=conns):
                kind = kinds[conn.topic]
                msg = reader.deserialize(raw, conn.msgtype)
                t = stamp * 1e-9
                if kind == 'imu':
                    q = msg.orientation
                    events.append(Event(t, 'imu', ('raw', q.x, q.y, q.z, q.w,
                                                   tuple(float(c) for c in msg.orientation_covariance))))
                elif kind == 'velocity':                 # TwistStamped: the body-frame forward speed
                    events.append(Event(t, kind, float(msg.twist.linear.x)))
                elif kind == 'odom':                     # Odometry: twist in the child (body) frame
                    events.append(Event(t, kind, float(msg.twist.twist.linear.x)))
                elif kind == 'spectrum':                 # Float64MultiArray: data and its layout, as the node
                    dims = msg.layout.dim
                    events.append(Event(t, kind, (np.asarray(msg.data, dtype=float), [d.label for d in dims],
                                                  [int(d.size) for d in dims])))
                else:
                    events.append(Event(t, kind, float(msg.data)))
    except Exception as exc:  # noqa: BLE001 - rosbags raises many types; one line names the file
        if isinstance(exc, InputError):
            raise
        raise InputError(f'{shown}: cannot read the rosbag2 ({type(exc).__name__}: {quote(str(exc))})') \
            from None
    return Recording(events, notes)


IMU_TYPE = 'sensor_msgs/msg/Imu'


def _bag_kinds(connections, remap, shown, notes):
    """{bag topic: event kind} of the topics read (see :func:`read_bag`); notes appended."""
    topics = {c.topic: c.msgtype for c in connections}
    kinds = {}
    for name, topic in remap.items():
        if topic not in topics and '/' + topic in topics:     # imu:=imu/data for the bag's /imu/data
            topic = '/' + topic
        if topic not in topics:
            raise InputError(f'{shown}: --remap {name}:={quote(topic)}: the bag has no such topic')
        kinds[topic] = BAG_TOPICS[name]
    remapped = {BAG_TOPICS[name] for name in remap}
    for topic in topics:
        kind = bag_kind(topic)
        if topic not in kinds and kind is not None and kind not in remapped:
            kinds[topic] = kind
    if 'imu' not in kinds.values():
        imus = sorted(t for t, ty in topics.items() if ty == IMU_TYPE and t not in kinds)
        if len(imus) == 1:
            kinds[imus[0]] = 'imu'
            notes.append(f'{shown}: {quote(imus[0])} read as the IMU (the bag\'s one {IMU_TYPE} topic; '
                         '--remap imu:=TOPIC to choose)')
        elif imus:
            raise InputError(f'{shown}: no topic named imu and {len(imus)} {IMU_TYPE} topics '
                             f'({keys_text(imus, 5, quote)}): choose one with --remap imu:=TOPIC')
    unread = sorted(set(topics) - set(kinds))
    if unread:
        notes.append(f'{shown}: topic(s) {keys_text(unread, 5, quote)} not read (--remap NAME:=TOPIC reads one as '
                     'the node\'s NAME)')
    return kinds


def bag_kind(topic: str) -> str | None:
    """The input a bag topic carries (by its last name components, any namespace), or None.

    Parameters
    ----------
    topic : str
        The topic name.

    Returns
    -------
    str or None
        The event kind of :data:`BAG_TOPICS`.
    """
    name = topic.lstrip('/')
    for suffix, kind in BAG_TOPICS.items():
        if name == suffix or name.endswith('/' + suffix):
            return kind
    return None


def is_bag(path: str | os.PathLike) -> bool:
    """A rosbag2 (a directory, .mcap or .db3) rather than a CSV.

    Parameters
    ----------
    path : str or os.PathLike
        The recording.

    Returns
    -------
    bool
        Whether it is read as a bag.
    """
    p = Path(path)
    return p.is_dir() or p.suffix in ('.mcap', '.db3')


def read_recording(path: str | os.PathLike, max_events: int | None = None,
                   remap: dict[str, str] | None = None) -> Recording:
    """:func:`read_bag` or :func:`read_csv` by the path's kind (:func:`is_bag`).

    Parameters
    ----------
    path : str or os.PathLike
        The recording.
    max_events : int, optional
        Most events (None: no limit).
    remap : dict, optional
        A bag's topic remapping (:func:`read_bag`); a CSV refuses one.

    Returns
    -------
    Recording
        The events, SI.

    Raises
    ------
    InputError
        As the reader raises, or for a remapping of a CSV.
    """
    if is_bag(path):
        return read_bag(path, max_events, remap)
    if remap:
        raise InputError(f'{path_text(path)}: --remap applies to a rosbag2, not to a CSV (its columns name the '
                         'inputs)')
    return read_csv(path, max_events)


def parse_remap(items: list[str] | None) -> dict[str, str]:
    """{node topic name: bag topic} of ``--remap NAME:=TOPIC`` arguments.

    Parameters
    ----------
    items : list of str or None
        The arguments, each ``NAME:=TOPIC`` (NAME a key of :data:`BAG_TOPICS`, e.g. ``imu:=/imu/data``).

    Returns
    -------
    dict
        The remapping.

    Raises
    ------
    InputError
        For an argument not of that form, an unknown NAME or a NAME given twice.
    """
    out = {}
    for item in items or ():
        name, sep, topic = str(item).partition(':=')
        name, topic = name.strip().lstrip('/'), topic.strip()
        if not sep or not name or not topic:
            raise InputError(f'--remap {quote(item)}: expected NAME:=TOPIC, e.g. imu:=/imu/data')
        if name not in BAG_TOPICS:
            raise InputError(f'--remap {quote(name)}: not an input of the node (one of {", ".join(BAG_TOPICS)})')
        if name in out:
            raise InputError(f'--remap {quote(name)}: given twice')
        out[name] = topic
    return out
