"""Roll-decay records as CSV (``rollyaw decay --input``): columns ``t_s`` and ``roll_rad`` (or ``roll_deg``).

``#`` lines are comments; other columns are allowed and ignored (a test log with more channels). Times are
seconds, finite, strictly increasing; roll is radians (``roll_rad``) or degrees (``roll_deg``, converted), and
within +/- 90 deg (a larger value is almost always a unit slip). An empty roll cell or ``nan`` is a missing
sample (a gap, handled by :mod:`rollyaw_ros.identification.roll_decay`). Faults name the file, column and
line, never echo the file's content beyond a short excerpt.
"""
from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError
from .files import MAX_FILE_BYTES, path_text, read_text_limited

MAX_DECAY_BYTES = 16 * MAX_FILE_BYTES          # 64 MiB: about 1.5 million rows of two numbers
MAX_ROWS = 2_000_000
MIN_ROWS = 20
MAX_TIME_S = 1e9
MAX_ROLL_RAD = math.pi / 2
ROLL_COLUMNS = {'roll_rad': 1.0, 'roll_deg': math.pi / 180.0}


class DecayFileError(InputError):
    """A roll-decay CSV is unusable; the message names file, column and line."""


@dataclass(frozen=True)
class DecayRecord:
    """A roll-decay record: times, roll and where it came from.

    Attributes
    ----------
    t : numpy.ndarray
        Times, s, strictly increasing.
    roll : numpy.ndarray
        Roll, rad (NaN = missing).
    source : str
        The file it was read from.
    roll_column : str
        The column the roll came from ('roll_rad' or 'roll_deg').
    """

    t: np.ndarray
    roll: np.ndarray
    source: str = ''
    roll_column: str = 'roll_rad'


def _value(text, shown, column, line, allow_missing):
    text = text.strip()
    if allow_missing and text.lower() in ('', 'nan'):
        return math.nan
    try:
        if len(text) > 100:
            raise ValueError
        value = float(text)
    except ValueError:
        raise DecayFileError(f'{shown}: column {column} line {line}: not a number') from None
    if not math.isfinite(value):
        raise DecayFileError(f'{shown}: column {column} line {line}: must be finite'
                             + (' (leave the cell empty for a missing sample)' if allow_missing else ''))
    return value


def load_decay_csv(path: str | os.PathLike, max_bytes: int = MAX_DECAY_BYTES) -> DecayRecord:
    """A :class:`DecayRecord` from a CSV file (see the module docstring).

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file.
    max_bytes : int
        Largest file read, bytes.

    Returns
    -------
    DecayRecord
        Times (s) and roll (rad).

    Raises
    ------
    DecayFileError
        Naming file, column and line: a missing header or column, a value that is not a finite number, too many
        or too few rows, times not increasing, |roll| above 90 deg, or a file that is not CSV.
    """
    shown = path_text(path)
    text = read_text_limited(path, DecayFileError, 'roll-decay CSV', max_bytes)
    lines = [(i, ln) for i, ln in enumerate(text.splitlines(), start=1)
             if ln.strip() and not ln.lstrip().startswith('#')]
    if not lines:
        raise DecayFileError(f'{shown}: no header and no rows (expected columns t_s and roll_rad or roll_deg)')
    if len(lines) - 1 > MAX_ROWS:
        raise DecayFileError(f'{shown}: {len(lines) - 1} rows, more than the limit of {MAX_ROWS}')
    reader = csv.reader(ln for _, ln in lines)
    try:
        head = [c.strip() for c in next(reader)]
        rolls = [c for c in ROLL_COLUMNS if c in head]
        if 't_s' not in head or len(rolls) != 1:
            raise DecayFileError(f'{shown}: the header must name t_s and one of roll_rad, roll_deg (found '
                                 f'{len(head)} column(s){", none of them t_s" if "t_s" not in head else ""}'
                                 f'{", both roll_rad and roll_deg" if len(rolls) > 1 else ""})')
        if len(set(head)) != len(head):
            raise DecayFileError(f'{shown}: the header names a column twice')
        it, ir = head.index('t_s'), head.index(rolls[0])
        scale = ROLL_COLUMNS[rolls[0]]
        t = np.empty(len(lines) - 1)
        roll = np.empty(len(lines) - 1)
        for k, row in enumerate(reader):
            line = lines[k + 1][0]
            if len(row) != len(head):
                raise DecayFileError(f'{shown}: line {line} has {len(row)} values, the header {len(head)}')
            t[k] = _value(row[it], shown, 't_s', line, False)
            roll[k] = _value(row[ir], shown, rolls[0], line, True) * scale
            if abs(t[k]) > MAX_TIME_S:
                raise DecayFileError(f'{shown}: column t_s line {line}: |t| must be at most {MAX_TIME_S:g} s')
            if abs(roll[k]) > MAX_ROLL_RAD:
                raise DecayFileError(f'{shown}: column {rolls[0]} line {line}: |roll| {math.degrees(abs(roll[k])):.4g}'
                                     f' deg is more than 90 deg (check the unit: {rolls[0]})')
            if k and not t[k] > t[k - 1]:
                raise DecayFileError(f'{shown}: column t_s line {line}: times must be strictly increasing')
    except csv.Error:
        raise DecayFileError(f'{shown}: not a valid CSV file (at data line {reader.line_num})') from None
    if t.size < MIN_ROWS:
        raise DecayFileError(f'{shown}: {t.size} rows; a roll decay needs at least {MIN_ROWS}')
    if np.count_nonzero(np.isfinite(roll)) < MIN_ROWS:
        raise DecayFileError(f'{shown}: fewer than {MIN_ROWS} rows have a roll value')
    return DecayRecord(t, roll, str(path), rolls[0])


def write_decay_csv(path: str | os.PathLike, t: ArrayLike, roll_rad: ArrayLike,
                    header: str = '') -> str | os.PathLike:
    """Write a record that :func:`load_decay_csv` reads back (``t_s, roll_rad``; NaN as an empty cell).

    Parameters
    ----------
    path : str or os.PathLike
        The file to write.
    t : array_like
        Times, s.
    roll_rad : array_like
        Roll, rad.
    header : str
        Comment lines written first (``#``).

    Returns
    -------
    str or os.PathLike
        ``path``.
    """
    out = [f'# {line}' for line in header.splitlines()] if header else []
    out.append('t_s,roll_rad')
    out += [f'{a!r},{"" if not math.isfinite(b) else repr(b)}' for a, b in zip(map(float, t), map(float, roll_rad))]
    with open(path, 'w') as handle:
        handle.write('\n'.join(out) + '\n')
    return path
