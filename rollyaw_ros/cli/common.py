"""Shared pieces of the command line: frequency grids, vessel option, table/csv/json output."""
from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, TextIO

import numpy as np

from ..core.errors import RollyawError, excerpt
from ..io.vessel_file import DEFAULT_VESSEL_FILE, load_vessel, resolve_vessel_path

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from ..io.recording import Recording


class CliError(RollyawError):
    """A user error found by the command line itself: printed as one line, exit status 2."""


def _same(value: object, default: object) -> bool:
    if isinstance(value, (np.ndarray, list, tuple)) or isinstance(default, (np.ndarray, list, tuple)):
        try:
            return bool(np.array_equal(np.asarray(value, dtype=object), np.asarray(default, dtype=object)))
        except ValueError:
            return False
    return value == default


def refuse_unused(args: argparse.Namespace, parser: argparse.ArgumentParser, dests: Sequence[str],
                  where: str) -> None:
    """Refuse an option a mode would ignore: one given a value other than its default.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments.
    parser : argparse.ArgumentParser
        The (sub-)parser that parsed them (its defaults).
    dests : sequence of str
        The options' destinations (``imu_rate`` for ``--imu-rate``).
    where : str
        The mode, completing 'does not apply ...' (for example 'to --scenarios (10 Hz IMU)').

    Raises
    ------
    CliError
        Naming the first such option.
    """
    for dest in dests:
        if not _same(getattr(args, dest), parser.get_default(dest)):
            raise CliError(f"--{dest.replace('_', '-')} does not apply {where}")


def parse_grid(text: str, option: str, unit: str, *, allow_zero: bool = False, max_count: int = 10_000_000
               ) -> np.ndarray:
    """'START:STOP:STEP' (STOP included when it falls on the grid) or a comma list -> array.

    Parameters
    ----------
    text : str
        The argument.
    option, unit : str
        The option and the unit of its values, named in errors.
    allow_zero : bool
        Accept 0 (values >= 0 instead of > 0).
    max_count : int
        Largest number of values.

    Returns
    -------
    numpy.ndarray
        The values, in ``unit``.

    Raises
    ------
    argparse.ArgumentTypeError
        For a malformed grid or list, too many values, or values that are not finite and > 0 (>= 0).
    """
    text = text.strip()
    shown = excerpt(text)
    bound = '>= 0' if allow_zero else '> 0'
    try:
        if ':' in text:
            parts = [float(p) for p in text.split(':')]
            if len(parts) != 3:
                raise ValueError
            start, stop, step = parts
            if not all(map(math.isfinite, parts)) or step <= 0 or stop < start:
                raise argparse.ArgumentTypeError(
                    f'{option} {shown}: need finite START <= STOP and STEP > 0 ({unit})')
            count = (stop - start) / step + 1e-9
            if not count < max_count:           # also inf, when STEP is tiny against STOP - START
                raise argparse.ArgumentTypeError(f'{option} {shown}: {count:.6g} values is too many '
                                                 f'(max {max_count:g})')
            n = int(math.floor(count)) + 1
            values = np.round(start + step * np.arange(n), 12)
        else:
            parts = text.split(',')
            if len(parts) > max_count:
                raise argparse.ArgumentTypeError(f'{option}: {len(parts)} values is too many (max {max_count:g})')
            values = np.array([float(p) for p in parts if p.strip()])
    except ValueError:
        raise argparse.ArgumentTypeError(
            f'{option} {shown}: expected START:STOP:STEP or a comma list of values in {unit}') from None
    if values.size == 0:
        raise argparse.ArgumentTypeError(f'{option}: no values given')
    if not np.all(np.isfinite(values)):
        raise argparse.ArgumentTypeError(f'{option} {shown}: values must be finite')
    if np.any(values < 0) or (not allow_zero and np.any(values == 0)):
        raise argparse.ArgumentTypeError(f'{option} {shown}: values must be {bound} {unit}')
    return values



def roll_amplitudes(text: str) -> np.ndarray:
    """``--amplitudes``: roll amplitudes, deg, a comma list or START:STOP:STEP, each in (0, 90].

    Parameters
    ----------
    text : str
        The argument.

    Returns
    -------
    numpy.ndarray
        The amplitudes, deg.

    Raises
    ------
    argparse.ArgumentTypeError
        For a malformed list or a value not in (0, 90] deg.
    """
    values = parse_grid(text, '--amplitudes', 'deg', max_count=1000)
    if np.any(values > 90):
        raise argparse.ArgumentTypeError('--amplitudes must be at most 90 deg')
    return values


def parse_omega(text: str) -> np.ndarray:
    """Wave frequencies in rad/s: 'START:STOP:STEP' or a comma list, every one > 0.

    Parameters
    ----------
    text : str
        The ``--omega`` argument.

    Returns
    -------
    numpy.ndarray
        Frequencies, rad/s.
    """
    return parse_grid(text, '--omega', 'rad/s')


def number(low: float | None = None, high: float | None = None, *, integer: bool = False, low_open: bool = False,
           high_open: bool = False) -> Callable[[str], float]:
    """An argparse type: a finite number (a whole number with ``integer``) within [low, high].

    Parameters
    ----------
    low, high : float or None
        The bounds, in the option's unit (None leaves that side unbounded).
    integer : bool
        Whole numbers only.
    low_open, high_open : bool
        Exclude that end.

    Returns
    -------
    callable
        ``convert(text)``: the number, or argparse.ArgumentTypeError naming the bounds.
    """
    lo_sign, hi_sign = ('>' if low_open else '>='), ('<' if high_open else '<=')
    if low is not None and high is not None:
        need = f"in {'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
    elif low is not None:
        need = f'{lo_sign} {low:g}'
    elif high is not None:
        need = f'{hi_sign} {high:g}'
    else:
        need = ''

    def convert(text: str) -> float:
        """The number of an option's argument, within the bounds of :func:`number`.

        Parameters
        ----------
        text : str
            The argument.

        Returns
        -------
        float
            The value (an int with ``integer``), in the option's unit.

        Raises
        ------
        argparse.ArgumentTypeError
            When it is not a finite (whole) number within the bounds.
        """
        try:
            value = int(text) if integer else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{excerpt(text)} is not {'a whole number' if integer else 'a number'}") from None
        ok = math.isfinite(value)
        if ok and low is not None:
            ok = value > low if low_open else value >= low
        if ok and high is not None:
            ok = value < high if high_open else value <= high
        if not ok:
            kind = 'whole number' if integer else 'finite number'
            raise argparse.ArgumentTypeError(f'{excerpt(text)} must be a {kind} {need}'.rstrip())
        return value
    return convert


positive_float = number(0.0, low_open=True)
nonnegative_float = number(0.0)
finite_float = number()


def add_vessel_options(parser: argparse.ArgumentParser, omega: bool = True) -> None:
    """Add ``--vessel`` and, with ``omega``, ``--omega`` (rad/s) and ``--out-of-range``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The sub-command's parser.
    omega : bool
        Also the frequency options.
    """
    parser.add_argument('--vessel', default=DEFAULT_VESSEL_FILE, metavar='FILE',
                        help='vessel file (YAML, see docs/vessel_format.md); default: the paper\'s 150 m vessel')
    if omega:
        parser.add_argument('--omega', type=parse_omega, metavar='START:STOP:STEP|W1,W2,...',
                            help='wave frequencies in rad/s; default: the vessel table\'s frequencies')
        parser.add_argument('--out-of-range', choices=('error', 'clamp'), default='error',
                            help='frequencies outside the vessel table: error (default), or clamp to the '
                                 'nearest table end and flag the row (column "clamped")')


def add_plot_output(parser: argparse.ArgumentParser) -> None:
    """Add the required ``--out FILE.png`` (png, pdf or svg).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The figure's parser.
    """
    parser.add_argument('--out', required=True, metavar='FILE.png', help='output image (png, pdf or svg)')


def add_format_option(parser: argparse.ArgumentParser, extra: Sequence[str] = ()) -> None:
    """Add ``--format`` (table, csv, json and ``extra``).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The sub-command's parser.
    extra : sequence of str
        Further formats (they need ``--out FILE``).
    """
    parser.add_argument('--format', choices=('table', 'csv', 'json', *extra), default='table',
                        help='output format (default: an aligned table)'
                        + (f'; {", ".join(extra)} needs --out FILE' if extra else ''))


def add_remap_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--remap NAME:=TOPIC`` (repeatable) for a recording read by :func:`read_recording_args`.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The sub-command's parser.
    """
    parser.add_argument('--remap', action='append', metavar='NAME:=TOPIC',
                        help="a rosbag2's topic read as the node's input NAME, as a ROS remapping (e.g. "
                        'imu:=/imu/data; repeatable; without it a bag whose only sensor_msgs/Imu topic has another '
                        'name is read as the IMU, with a note)')


def read_recording_args(args: argparse.Namespace, command: str, max_events: int | None) -> Recording:
    """The recording of ``args.input`` with ``args.remap`` (if any); its notes printed on stderr.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments (``input``, and ``remap`` from :func:`add_remap_option`).
    command : str
        The sub-command, for the notes (``'replay'``).
    max_events : int or None
        Most events read (the memory budget).

    Returns
    -------
    Recording
        The events and notes.
    """
    from ..io.recording import parse_remap, read_recording
    recording = read_recording(args.input, max_events, parse_remap(getattr(args, 'remap', None)))
    for note in recording.notes:
        print(f'rollyaw {command}: note: {note}', file=sys.stderr)
    return recording


def vessel_from_args(args: argparse.Namespace) -> Vessel:
    """The vessel of ``--vessel`` (a file, or a name of the package's vessels).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments.

    Returns
    -------
    Vessel
        The vessel, SI.
    """
    return load_vessel(resolve_vessel_path(args.vessel))


def omega_from_args(args: argparse.Namespace, vessel: Vessel) -> np.ndarray:
    """The frequencies of ``--omega``, else the vessel table's.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments.
    vessel : Vessel
        The vessel.

    Returns
    -------
    numpy.ndarray
        Frequencies, rad/s.
    """
    return vessel.omega if getattr(args, 'omega', None) is None else args.omega


def format_cell(value: object) -> str:
    """A table cell: true/false, a whole number, 6 significant digits or 'nan', '' for None, else ``str``.

    Parameters
    ----------
    value : object
        The value.

    Returns
    -------
    str
        The cell.
    """
    if isinstance(value, (bool, np.bool_)):
        return 'true' if value else 'false'
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return 'nan' if math.isnan(value) else f'{float(value):.6g}'
    return '' if value is None else str(value)


def json_value(value: object) -> object:
    """A JSON-ready value: numpy scalars as Python ones, a non-finite float as None (null).

    Parameters
    ----------
    value : object
        The value.

    Returns
    -------
    object
        bool, int, float, None or ``value`` unchanged.
    """
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return None if not math.isfinite(value) else float(value)
    return value


def write_columns(columns: Mapping[str, Sequence | np.ndarray], fmt: str, out: TextIO | None = None,
                  meta: dict | None = None) -> None:
    """Write named, equal-length columns as an aligned table, CSV or JSON (records plus ``meta``).

    Parameters
    ----------
    columns : dict
        {name with its unit suffix: values}.
    fmt : str
        'table', 'csv' or 'json'.
    out : text file or None
        Where to write (None: standard output).
    meta : dict or None
        What the table rests on: JSON 'meta', '# key: value' lines of the table.
    """
    out = out or sys.stdout
    names = list(columns)
    n = len(next(iter(columns.values()))) if columns else 0
    rows = [[columns[k][i] for k in names] for i in range(n)]
    if fmt == 'json':
        doc = {'meta': meta or {}, 'rows': [{k: json_value(v) for k, v in zip(names, r)} for r in rows]}
        json.dump(doc, out, indent=1)
        out.write('\n')
    elif fmt == 'csv':
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator='\n')
        writer.writerow(names)
        writer.writerows([[format_cell(v) if not isinstance(v, (float, np.floating)) else repr(float(v)) for v in r]
                          for r in rows])
        out.write(buf.getvalue())
    else:
        cells = [[format_cell(v) for v in r] for r in rows]
        widths = [max([len(h)] + [len(r[j]) for r in cells]) for j, h in enumerate(names)]
        if meta:
            for key, value in meta.items():
                out.write(f'# {key}: {value}\n')
        out.write('  '.join(h.rjust(w) for h, w in zip(names, widths)) + '\n')
        for r in cells:
            out.write('  '.join(c.rjust(w) for c, w in zip(r, widths)) + '\n')
