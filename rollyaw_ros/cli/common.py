"""Shared pieces of the command line: frequency grids, vessel option, table/csv/json output."""
from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys

import numpy as np

from ..vessel import DEFAULT_VESSEL_FILE, load_vessel, resolve_vessel_path


class CliError(Exception):
    """A user error: printed as one line, exit status 2."""


def parse_omega(text):
    """'START:STOP:STEP' (STOP included when it falls on the grid) or a comma list, rad/s -> array."""
    text = text.strip()
    try:
        if ':' in text:
            parts = [float(p) for p in text.split(':')]
            if len(parts) != 3:
                raise ValueError
            start, stop, step = parts
            if not all(map(math.isfinite, parts)) or step <= 0 or stop < start:
                raise argparse.ArgumentTypeError(
                    f'--omega {text!r}: need finite START <= STOP and STEP > 0 (rad/s)')
            n = int(math.floor((stop - start) / step + 1e-9)) + 1
            if n > 10_000_000:
                raise argparse.ArgumentTypeError(f'--omega {text!r}: {n} frequencies is too many (max 1e7)')
            values = start + step * np.arange(n)
        else:
            values = np.array([float(p) for p in text.split(',') if p.strip()])
    except ValueError:
        raise argparse.ArgumentTypeError(
            f'--omega {text!r}: expected START:STOP:STEP or a comma list of frequencies in rad/s') from None
    if values.size == 0:
        raise argparse.ArgumentTypeError('--omega: no frequencies given')
    if not np.all(np.isfinite(values)):
        raise argparse.ArgumentTypeError(f'--omega {text!r}: frequencies must be finite')
    if np.any(values <= 0):
        raise argparse.ArgumentTypeError(f'--omega {text!r}: frequencies must be > 0 rad/s')
    return values


def positive_float(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not a number') from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f'{text!r} must be a finite number > 0')
    return value


def add_vessel_options(parser, omega=True):
    parser.add_argument('--vessel', default=DEFAULT_VESSEL_FILE, metavar='FILE',
                        help='vessel file (YAML, see docs/vessel_format.md); default: the paper\'s 150 m vessel')
    if omega:
        parser.add_argument('--omega', type=parse_omega, metavar='START:STOP:STEP|W1,W2,...',
                            help='wave frequencies in rad/s; default: the vessel table\'s frequencies')
        parser.add_argument('--out-of-range', choices=('error', 'clamp'), default='error',
                            help='frequencies outside the vessel table: error (default), or clamp to the '
                                 'nearest table end and flag the row (column "clamped")')


def add_format_option(parser):
    parser.add_argument('--format', choices=('table', 'csv', 'json'), default='table',
                        help='output format (default: an aligned table)')


def vessel_from_args(args):
    return load_vessel(resolve_vessel_path(args.vessel))


def omega_from_args(args, vessel):
    return vessel.omega if getattr(args, 'omega', None) is None else args.omega


def _cell(value):
    if isinstance(value, (bool, np.bool_)):
        return 'true' if value else 'false'
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return 'nan' if math.isnan(value) else f'{float(value):.6g}'
    return '' if value is None else str(value)


def _json_value(value):
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return None if not math.isfinite(value) else float(value)
    return value


def write_columns(columns, fmt, out=None, meta=None):
    """Write named, equal-length columns as an aligned table, CSV or JSON (records plus ``meta``)."""
    out = out or sys.stdout
    names = list(columns)
    n = len(next(iter(columns.values()))) if columns else 0
    rows = [[columns[k][i] for k in names] for i in range(n)]
    if fmt == 'json':
        doc = {'meta': meta or {}, 'rows': [{k: _json_value(v) for k, v in zip(names, r)} for r in rows]}
        json.dump(doc, out, indent=1)
        out.write('\n')
    elif fmt == 'csv':
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator='\n')
        writer.writerow(names)
        writer.writerows([[_cell(v) if not isinstance(v, (float, np.floating)) else repr(float(v)) for v in r]
                          for r in rows])
        out.write(buf.getvalue())
    else:
        cells = [[_cell(v) for v in r] for r in rows]
        widths = [max([len(h)] + [len(r[j]) for r in cells]) for j, h in enumerate(names)]
        if meta:
            for key, value in meta.items():
                out.write(f'# {key}: {value}\n')
        out.write('  '.join(h.rjust(w) for h, w in zip(names, widths)) + '\n')
        for r in cells:
            out.write('  '.join(c.rjust(w) for c, w in zip(r, widths)) + '\n')
