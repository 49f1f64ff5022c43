"""Vessel files (YAML, format ``rollyaw_vessel/1``, documented in ``docs/vessel_format.md``): read and write.

A vessel file declares its unit system; :func:`load_vessel` validates every field, names the file, field and
row of any fault, and converts everything to SI (kg, N, m, s, rad) in a :class:`~rollyaw_ros.core.vessel.Vessel`.
"""
from __future__ import annotations

import csv
import os
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import yaml

from ..core.errors import bounded
from ..core.rao import nonfinite_terms
from ..core.vessel import (
    EXCITATION_COLUMNS,
    OPTIONAL_COLUMNS,
    REQUIRED_COLUMNS,
    SPEED_COLUMNS,
    HeadingTable,
    Vessel,
    VesselError,
    damping_warnings,
)
from .files import (
    MAX_FILE_BYTES,
    MAX_G_M_PER_S2,
    MAX_INERTIA_KG_M2,
    MAX_LENGTH_M,
    MAX_MASS_KG,
    MAX_RHO_KG_PER_M3,
    keys_text,
    kind_of,
    path_text,
    quote,
    read_text_limited,
)
from .safe_yaml import load_yaml

# The shared field checks, under the short private names this module has always used for them.
from .vessel_fields import TABLE_LIMITS
from .vessel_fields import check_mapping as _mapping
from .vessel_fields import check_number as _number
from .vessel_fields import field_fault as _fault

FORMAT = 'rollyaw_vessel/1'
DEFAULT_VESSEL_FILE = 'baghfalaki2012_150m.yaml'            # the CLI's default: the paper's data exactly
NODE_VESSEL_FILE = 'baghfalaki2012_150m_viscous.yaml'       # the node's and the demo's: plus viscous roll damping

# Factor from the file's unit to SI, per kind of quantity.
UNIT_SYSTEMS = {
    'SI': {'mass': 1.0, 'inertia': 1.0, 'damping': 1.0, 'moment': 1.0, 'density': 1.0, 'sway_mass': 1.0,
           'sway_damping': 1.0, 'coupling_mass': 1.0, 'coupling_damping': 1.0},
    'tonne': {'mass': 1e3, 'inertia': 1e3, 'damping': 1e3, 'moment': 1e3, 'density': 1e3, 'sway_mass': 1e3,
              'sway_damping': 1e3, 'coupling_mass': 1e3, 'coupling_damping': 1e3},
}
TOP_KEYS = {'format', 'name', 'provenance', 'units', 'particulars', 'inertia', 'coefficients', 'excitation',
            'viscous_roll_damping', 'excitation_headings'}
HEADING_COLUMNS = ('omega', 'beta_deg', 'F4_amp', 'F4_phase_deg', 'F6_amp', 'F6_phase_deg')
HEAD_FOLLOWING_RTOL = 1e-3     # |F| at beta 0 and 180 deg, relative to the table's largest: zero for a symmetric hull
BEAM_RTOL = 1e-6               # the heading table at 90 deg against the beam-sea columns, relative to max |F|
PARTICULAR_KEYS = {'length', 'beam', 'draught', 'mass', 'zg', 'kg', 'gm', 'rho', 'g'}
INERTIA_KEYS = {'i44', 'i66', 'i46', 'r44', 'r66'}
# (bound in SI, unit) of every particular: far beyond any ship, so the equations of motion stay finite.
PARTICULAR_LIMITS = {**{k: (MAX_LENGTH_M, 'm') for k in ('length', 'beam', 'draught', 'zg', 'kg', 'gm')},
                     'mass': (MAX_MASS_KG, 'kg'), 'rho': (MAX_RHO_KG_PER_M3, 'kg/m^3'), 'g': (MAX_G_M_PER_S2, 'm/s^2')}
MAX_OMEGA_RAD_S = 100.0        # table frequencies, rad/s: deep-water wavelength 2 pi g / omega^2 = 6 mm


MAX_NAME_CHARS = 200           # characters of a vessel's name
MAX_PROVENANCE_CHARS = 20_000  # characters of its provenance


def package_roots() -> list[Path]:
    """The package's data roots, in look-up order.

    The installed share/rollyaw_ros (ament index, then this interpreter's prefix), then the source tree (a
    checkout or an editable install).

    Returns
    -------
    list of pathlib.Path
        The roots (not all need exist).
    """
    roots = []
    try:
        from ament_index_python.packages import get_package_share_directory
        roots.append(Path(get_package_share_directory('rollyaw_ros')))
    except Exception:  # noqa: BLE001 - ament index absent or package not installed there: fine
        pass
    roots.append(Path(sys.prefix) / 'share' / 'rollyaw_ros')
    roots.append(Path(__file__).resolve().parents[2])
    return roots


def vessel_search_paths() -> list[Path]:
    """Directories searched for vessel files given by bare name: installed share/, then the source tree."""
    return [root / 'config' / 'vessels' for root in package_roots()]


def resolve_vessel_path(name: str | os.PathLike) -> Path:
    """A path as given if it exists, else a bare file name looked up in :func:`vessel_search_paths`.

    Something that exists but is no file (a directory, a FIFO, a dangling or looping link) is returned too, for
    :func:`load_vessel` to refuse with the reason.

    Parameters
    ----------
    name : str or os.PathLike
        A path or a bare file name (``~`` expanded).

    Returns
    -------
    pathlib.Path
        The path found.

    Raises
    ------
    VesselError
        When nothing is found, naming the directories searched.
    """
    path = Path(os.path.expanduser(str(name)))
    if path.is_file() or path.exists() or path.is_symlink():
        return path
    if path.parent == Path('.'):
        for base in vessel_search_paths():
            if (base / path).is_file():
                return base / path
    raise VesselError(bounded(f'{path_text(name)}: vessel file not found (searched the path as given and '
                              f'{", ".join(path_text(p) for p in vessel_search_paths())})'))


def default_vessel() -> Vessel:
    """The paper's 150 m vessel (SPEC section 8), the embedded default of the command line."""
    return load_vessel(resolve_vessel_path(DEFAULT_VESSEL_FILE))


def node_vessel() -> Vessel:
    """The node's and the demo's default: the paper's vessel plus its documented viscous roll damping.

    See docs/seas.md: its roll at resonance is tens of degrees instead of the linear table's thousands.

    Returns
    -------
    Vessel
        The vessel with its quadratic roll damping (``viscous``).
    """
    return load_vessel(resolve_vessel_path(NODE_VESSEL_FILE))


def _read_rows(source, spec, base_dir, max_bytes=MAX_FILE_BYTES, key='coefficients', what='coefficient table',
               allow=None):
    """The table under ``key`` as (column names, list of row lists, display name of the table); ``allow`` as
    for :func:`load_vessel`.
    """
    spec = _mapping(source, key, spec, {'csv', 'columns', 'rows'})
    if 'csv' in spec:
        if 'rows' in spec or 'columns' in spec:
            raise _fault(source, key, "give either 'csv' or 'columns' + 'rows', not both")
        if not isinstance(spec['csv'], str) or not spec['csv'].strip():
            raise _fault(source, f'{key}.csv', f'expected a file name, got {quote(spec["csv"])}')
        path = Path(base_dir) / spec['csv']
        shown = path_text(path)
        refusal = allow(path) if allow is not None else None
        if refusal:
            raise _fault(source, f'{key}.csv', refusal)
        try:
            text = read_text_limited(path, VesselError, what, max_bytes)
        except VesselError as exc:
            raise _fault(source, f'{key}.csv', str(exc)) from None
        lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith('#')]
        parser = csv.reader(lines)
        try:
            reader = list(parser)
        except csv.Error:
            raise _fault(shown, key, f'not a valid CSV table (at data line {parser.line_num})') from None
        if not reader:
            raise _fault(source, f'{key}.csv', f'{shown} has no header and no rows')
        return [c.strip() for c in reader[0]], reader[1:], shown
    if 'columns' not in spec or 'rows' not in spec:
        raise _fault(source, key, "needs 'csv', or both 'columns' and 'rows'")
    columns, rows = spec['columns'], spec['rows']
    if not isinstance(columns, list) or not isinstance(rows, list) or not all(isinstance(r, list) for r in rows):
        raise _fault(source, key, "'columns' must be a list and 'rows' a list of lists")
    if not all(isinstance(c, str) for c in columns):
        raise _fault(source, f'{key}.columns', 'every column name must be a string')
    return [c.strip() for c in columns], rows, source


def _parse_table(source, spec, base_dir, units, max_bytes=MAX_FILE_BYTES, allow=None):
    columns, rows, where = _read_rows(source, spec, base_dir, max_bytes, allow=allow)
    allowed = {**REQUIRED_COLUMNS, **OPTIONAL_COLUMNS, **SPEED_COLUMNS}
    unknown = [c for c in columns if c not in allowed]
    if unknown:
        raise _fault(where, 'coefficients.columns', f'unknown column(s) {keys_text(unknown)}; '
                     f'allowed: {", ".join(allowed)}')
    dup = sorted({c for c in columns if columns.count(c) > 1})
    if dup:
        raise _fault(where, 'coefficients.columns', f'duplicate column(s) {keys_text(dup)}')
    missing = [c for c in REQUIRED_COLUMNS if c not in columns]
    if missing:
        raise _fault(where, 'coefficients.columns', f'missing required column(s) {", ".join(missing)}')
    if len(rows) < 2:
        raise _fault(where, 'coefficients', f'needs at least 2 rows to interpolate, found {len(rows)}')
    data = {c: np.empty(len(rows)) for c in columns}
    for i, row in enumerate(rows, start=1):
        if len(row) != len(columns):
            raise _fault(where, 'coefficients', f'has {len(row)} values, header has {len(columns)}', row=i)
        for c, value in zip(columns, row):
            data[c][i - 1] = _number(where, c, value, row=i)
    omega = data['omega']
    for i in range(len(omega)):
        if omega[i] <= 0:
            raise _fault(where, 'omega', f'must be > 0 rad/s, got {omega[i]:g}', row=i + 1)
        if omega[i] > MAX_OMEGA_RAD_S:
            raise _fault(where, 'omega', f'must be at most {MAX_OMEGA_RAD_S:g} rad/s (a 6 mm wave), got '
                         f'{omega[i]:g}', row=i + 1)
        if i and omega[i] <= omega[i - 1]:
            kind = 'duplicate' if omega[i] == omega[i - 1] else 'decreasing'
            raise _fault(where, 'omega', f'{kind} frequency {omega[i]:g} after {omega[i - 1]:g}: '
                         'omega must be strictly increasing', row=i + 1)
    for c in ('B44', 'B66', 'B44_visc', 'F4_amp', 'F6_amp'):
        if c in data and np.any(data[c] < 0):
            i = int(np.argmax(data[c] < 0))
            raise _fault(where, c, f'must be >= 0, got {data[c][i]:g}', row=i + 1)
    for group, what in ((EXCITATION_COLUMNS, 'excitation'), (tuple(SPEED_COLUMNS), 'forward-speed')):
        present = [c for c in group if c in data]
        if present and len(present) != len(group):
            raise _fault(where, 'coefficients.columns', f'{what} columns come as a set: '
                         f'{", ".join(group)} (found only {", ".join(present)})')
    for c in ('B22',):
        if c in data and np.any(data[c] < 0):
            i = int(np.argmax(data[c] < 0))
            raise _fault(where, c, f'must be >= 0, got {data[c][i]:g}', row=i + 1)
    factors = UNIT_SYSTEMS[units]
    si = {}
    for c, values in data.items():
        kind = allowed[c]
        with np.errstate(over='ignore'):           # a finite cell beyond a float once in SI: refused below
            si[c] = values * factors[kind] if kind in factors else values
        if not np.all(np.isfinite(si[c])):
            i = int(np.argmax(~np.isfinite(si[c])))
            raise _fault(where, c, f'{values[i]:g} {units} units is beyond a floating-point number in SI: far beyond '
                         'any vessel (check the units)', row=i + 1)
        if kind in TABLE_LIMITS:
            _check_limit(where, c, si[c], *TABLE_LIMITS[kind])
    return si, where


def _parse_excitation(source, spec, table, units, m44, m66):
    """Complex F4, F6 at the table rows (SI), from table columns or the normalized form of Eq. (35)."""
    n = len(table['omega'])
    if 'F4_amp' in table:
        if spec is not None:
            raise _fault(source, 'excitation', 'the table already has F4/F6 columns; give one source only')
        f4 = table['F4_amp'] * np.exp(1j * np.radians(table['F4_phase_deg']))
        f6 = table['F6_amp'] * np.exp(1j * np.radians(table['F6_phase_deg']))
        return f4, f6
    if spec is None:
        raise _fault(source, 'excitation', 'missing: give F4_amp, F4_phase_deg, F6_amp, F6_phase_deg '
                     "table columns or an 'excitation: normalized:' block")
    spec = _mapping(source, 'excitation', spec, {'normalized'}, required=('normalized',))
    norm = _mapping(source, 'excitation.normalized', spec['normalized'], {'f4', 'f6', 'phase_deg'},
                    required=('f4', 'f6', 'phase_deg'))
    out = []
    for key, m in (('f4', m44), ('f6', m66)):
        values = norm[key]
        if not isinstance(values, list) or len(values) != n:
            raise _fault(source, f'excitation.normalized.{key}',
                         f'must be a list with one value per table row ({n})')
        arr = np.array([_number(source, f'excitation.normalized.{key}', v, row=i + 1)
                        for i, v in enumerate(values)])
        with np.errstate(over='ignore'):            # inf: refused just below
            moment = arr * m
        limit, unit = TABLE_LIMITS['moment']
        if not np.all(np.abs(moment) <= limit):
            i = int(np.argmin(np.abs(moment) <= limit))
            raise _fault(source, f'excitation.normalized.{key}', f'gives an exciting moment of {moment[i]:g} {unit}; '
                         f'at most {limit:g} {unit} (SI): far beyond any vessel (check the units)', row=i + 1)
        out.append(moment)
    phase = np.radians(_number(source, 'excitation.normalized.phase_deg', norm['phase_deg']))
    return out[0] * np.exp(1j * phase), out[1] * np.exp(1j * phase)


def _parse_headings(source, spec, base_dir, units, omega, f4, f6, max_bytes=MAX_FILE_BYTES, allow=None):
    """The optional ``excitation_headings`` table (docs/vessel_format.md) as a :class:`HeadingTable`, or None.

    Rows ``omega, beta_deg, F4_amp, F4_phase_deg, F6_amp, F6_phase_deg``: every table frequency at every heading
    exactly once; headings in [0, 180] deg (the port side is the mirror image); at 0 and 180 deg the moments of a
    hull symmetric about its centre plane vanish (within 1e-3 of the largest, then set to 0); at 90 deg the rows
    must equal the beam-sea columns (within 1e-6 of the largest moment).
    """
    if spec is None:
        return None
    key = 'excitation_headings'
    columns, rows, where = _read_rows(source, spec, base_dir, max_bytes, key=key, what='heading table',
                                      allow=allow)
    if sorted(columns) != sorted(HEADING_COLUMNS) or len(columns) != len(HEADING_COLUMNS):
        raise _fault(where, f'{key}.columns', f'expected the columns {", ".join(HEADING_COLUMNS)}')
    data = {c: np.empty(len(rows)) for c in columns}
    for i, row in enumerate(rows, start=1):
        if not isinstance(row, list) or len(row) != len(columns):
            raise _fault(where, key, f'has {len(row) if isinstance(row, list) else 0} values, header has '
                         f'{len(columns)}', row=i)
        for c, value in zip(columns, row):
            data[c][i - 1] = _number(where, f'{key}.{c}', value, row=i)
    beta_deg = data['beta_deg']
    for c in ('F4_amp', 'F6_amp'):
        if np.any(data[c] < 0):
            i = int(np.argmax(data[c] < 0))
            raise _fault(where, f'{key}.{c}', f'must be >= 0, got {data[c][i]:g}', row=i + 1)
    bad = (beta_deg < 0) | (beta_deg > 180)
    if np.any(bad):
        i = int(np.argmax(bad))
        raise _fault(where, f'{key}.beta_deg', f'must be in [0, 180] deg (the port side is the mirror image), got '
                     f'{beta_deg[i]:g}', row=i + 1)
    headings = np.unique(beta_deg)
    if headings.size < 2:
        raise _fault(where, key, f'needs at least 2 distinct headings, found {headings.size}')
    n, m = omega.size, headings.size
    if len(rows) != n * m:
        raise _fault(where, key, f'needs every one of the {n} table frequencies at every one of the {m} headings '
                     f'({n * m} rows), found {len(rows)}')
    w_index = np.searchsorted(omega, data['omega'])
    w_index = np.clip(w_index, 0, n - 1)
    near = np.abs(omega[w_index] - data['omega']) <= 1e-9 * np.maximum(1.0, omega[w_index])
    alt = np.clip(w_index - 1, 0, n - 1)
    near_alt = np.abs(omega[alt] - data['omega']) <= 1e-9 * np.maximum(1.0, omega[alt])
    w_index = np.where(near, w_index, alt)
    if not np.all(near | near_alt):
        i = int(np.argmin(near | near_alt))
        raise _fault(where, f'{key}.omega', f'{data["omega"][i]:g} rad/s is not a frequency of the coefficient '
                     'table', row=i + 1)
    b_index = np.searchsorted(headings, beta_deg)
    cell = w_index * m + b_index
    counts = np.bincount(cell, minlength=n * m)
    if np.any(counts != 1):
        k = int(np.argmax(counts != 1))
        raise _fault(where, key, f'omega {omega[k // m]:g} rad/s at beta {headings[k % m]:g} deg appears '
                     f'{counts[k]} times (needs exactly once)')
    fac = UNIT_SYSTEMS[units]['moment']
    tables = []
    for name in ('F4', 'F6'):
        with np.errstate(over='ignore'):           # beyond a float in SI: inf, refused by the limit
            amp = data[f'{name}_amp'] * fac
        _check_limit(where, f'{key}.{name}_amp', amp, *TABLE_LIMITS['moment'])
        grid = np.zeros(n * m, dtype=complex)
        grid[cell] = amp * np.exp(1j * np.radians(data[f'{name}_phase_deg']))
        tables.append(grid.reshape(n, m))
    scale = max(float(np.max(np.abs(tables[0]))), float(np.max(np.abs(f4))), 1e-300)
    scale6 = max(float(np.max(np.abs(tables[1]))), float(np.max(np.abs(f6))), 1e-300)
    for j, b in enumerate(headings):
        if b in (0.0, 180.0):
            for name, t, sc in (('F4', tables[0], scale), ('F6', tables[1], scale6)):
                if np.max(np.abs(t[:, j])) > HEAD_FOLLOWING_RTOL * sc:
                    raise _fault(where, f'{key}.{name}_amp', f'must vanish at beta {b:g} deg (head or following '
                                 'seas: a hull symmetric about its centre plane has no roll or yaw moment there), '
                                 f'got {np.max(np.abs(t[:, j])):.4g} N m per m')
                t[:, j] = 0.0
        if b == 90.0:
            for name, t, beam, sc in (('F4', tables[0], f4, scale), ('F6', tables[1], f6, scale6)):
                if np.max(np.abs(t[:, j] - beam)) > BEAM_RTOL * sc:
                    raise _fault(where, f'{key}.{name}_amp', 'at beta 90 deg must equal the beam-sea '
                                 f'{name} of the coefficient table (they differ by '
                                 f'{np.max(np.abs(t[:, j] - beam)):.4g} N m per m)')
                t[:, j] = beam                  # the beam-sea columns are the reference, exactly
    return HeadingTable(beta=np.radians(headings), F4=tables[0], F6=tables[1], source=where)


def load_vessel(path: str | os.PathLike, max_bytes: int = MAX_FILE_BYTES,
                allow: Callable[[Path], str | None] | None = None) -> Vessel:
    """Load, validate and convert to SI a vessel file (``rollyaw_vessel/1``, docs/vessel_format.md).

    Parameters
    ----------
    path : str or os.PathLike
        The vessel file.
    max_bytes : int
        Largest file read (the vessel file and its coefficient CSV), bytes.
    allow : callable, optional
        ``allow(path)`` is asked before each file is opened (the vessel file, its coefficient CSV) and returns
        the reason to refuse it, or None (the node's ``vessel_dirs``).

    Returns
    -------
    Vessel
        The vessel, SI.

    Raises
    ------
    VesselError
        Naming the fault (file, field, row), never the file's content.
    """
    path = Path(path)
    source = path_text(path)
    refusal = allow(path) if allow is not None else None
    if refusal:
        raise VesselError(bounded(refusal))
    text = read_text_limited(path, VesselError, 'vessel file', max_bytes)
    doc = load_yaml(text, source, VesselError)
    return vessel_from_dict(doc, source=source, base_dir=path.parent, max_bytes=max_bytes, allow=allow)


def _check_format(source, doc):
    """The file must declare ``format: rollyaw_vessel/1`` before anything else is looked at: a file that does
    not (a file named by mistake, or on purpose) is refused without a word of its content.
    """
    if not isinstance(doc, dict):
        raise _fault(source, '<top level>', f'expected a mapping, got {kind_of(doc)}: not a {FORMAT} file')
    value = doc.get('format')
    if value == FORMAT:
        return
    if 'format' not in doc:
        raise _fault(source, 'format', f'missing: not a {FORMAT} file')
    shown = quote(value) if isinstance(value, str) and value.startswith('rollyaw_') else kind_of(value)
    raise _fault(source, 'format', f'expected {FORMAT!r}, got {shown}')


def _text(source, fieldname, value, limit):
    if isinstance(value, bool) or not isinstance(value, (str, int, float)):
        raise _fault(source, fieldname, f'expected text, got {kind_of(value)}')
    value = str(value)
    if len(value) > limit:
        raise _fault(source, fieldname, f'at most {limit} characters, got {len(value)}')
    return value


def vessel_from_dict(doc: object, source: str = '<vessel>', base_dir: str | os.PathLike = '.',
                     max_bytes: int = MAX_FILE_BYTES, allow: Callable[[Path], str | None] | None = None) -> Vessel:
    """Build a :class:`~rollyaw_ros.core.vessel.Vessel` from the parsed YAML mapping of a vessel file.

    Parameters
    ----------
    doc : object
        The parsed document (a mapping, checked).
    source : str
        The file's name in messages.
    base_dir : str or os.PathLike
        The directory a coefficient CSV or hull file is relative to.
    max_bytes : int
        Largest file read, bytes.
    allow : callable, optional
        As for :func:`load_vessel`.

    Returns
    -------
    Vessel
        The vessel, converted to SI.

    Raises
    ------
    VesselError
        Naming the fault: a missing or wrong format, an unknown unit system or key, a bad particular, inertia,
        table, excitation or viscous block, or a term not finite in double precision.
    """
    _check_format(source, doc)
    doc = _mapping(source, '<top level>', doc, TOP_KEYS,
                   required=('format', 'units', 'particulars', 'inertia', 'coefficients'))
    units = doc['units']
    if not isinstance(units, str) or units not in UNIT_SYSTEMS:
        raise _fault(source, 'units', f'unknown unit system {quote(units)}; known: {", ".join(UNIT_SYSTEMS)}')
    fac = UNIT_SYSTEMS[units]

    part = _mapping(source, 'particulars', doc['particulars'], PARTICULAR_KEYS,
                    required=('length', 'beam', 'draught', 'mass', 'gm', 'rho', 'g'))
    num = {k: _number(source, f'particulars.{k}', v) for k, v in part.items()}
    for k in ('length', 'beam', 'draught', 'mass', 'rho', 'g'):
        if num[k] <= 0:
            raise _fault(source, f'particulars.{k}', f'must be > 0, got {num[k]:g}')
    if num['gm'] <= 0:
        raise _fault(source, 'particulars.gm', f'must be > 0 (an unstable or neutral vessel has no roll '
                     f'restoring), got {num["gm"]:g}')
    if ('zg' in num) == ('kg' in num):
        raise _fault(source, 'particulars', "give exactly one of 'zg' (m above the waterline) or 'kg' "
                     "(m above the keel)")
    zg = num['zg'] if 'zg' in num else num['kg'] - num['draught']
    mass = num['mass'] * fac['mass']
    rho = num['rho'] * fac['density']
    si = dict(num, mass=mass, rho=rho)
    for k in part:
        _check_limit(source, f'particulars.{k}', si[k], *PARTICULAR_LIMITS[k])

    inert = _mapping(source, 'inertia', doc['inertia'], INERTIA_KEYS)
    inertia = {}
    for axis in ('44', '66'):
        has_i, has_r = f'i{axis}' in inert, f'r{axis}' in inert
        if has_i == has_r:
            raise _fault(source, 'inertia', f"give exactly one of 'i{axis}' (moment of inertia) or "
                         f"'r{axis}' (radius of gyration, m)")
        if has_i:
            key = f'i{axis}'
            inertia[axis] = _number(source, f'inertia.{key}', inert[key], positive=True) * fac['inertia']
        else:
            key = f'r{axis}'
            radius = _number(source, f'inertia.{key}', inert[key], positive=True)
            _check_limit(source, f'inertia.{key}', radius, MAX_LENGTH_M, 'm')
            inertia[axis] = mass * radius ** 2
        _check_inertia(source, f'inertia.{key}', inertia[axis])
    if 'i46' not in inert:
        raise _fault(source, 'inertia', "missing 'i46' (roll-yaw product of inertia; write 0 if none)")
    i46 = _number(source, 'inertia.i46', inert['i46']) * fac['inertia']
    _check_inertia(source, 'inertia.i46', i46)

    table, where = _parse_table(source, doc['coefficients'], base_dir, units, max_bytes, allow)
    table.setdefault('B44_visc', np.zeros_like(table['omega']))
    m44, m66 = inertia['44'] + table['A44'], inertia['66'] + table['A66']
    m46 = -i46 + table['A46']
    with np.errstate(over='ignore', invalid='ignore'):      # an overflow is inf (or NaN): refused here or below
        det = m44 * m66 - m46 ** 2
    for i in range(len(m44)):
        if not (m44[i] > 0 and m66[i] > 0 and det[i] > 0):
            raise _fault(where, 'A44/A46/A66', 'the virtual-mass matrix M + A is not positive definite '
                         f'at omega {table["omega"][i]:g} rad/s', row=i + 1)
    f4, f6 = _parse_excitation(source, doc.get('excitation'), table, units, m44, m66)
    name = _text(source, 'name', doc.get('name', Path(source).stem), MAX_NAME_CHARS)
    provenance = _text(source, 'provenance', doc.get('provenance', ''), MAX_PROVENANCE_CHARS).strip()

    warn = damping_warnings(where, table['omega'], table['B44'] + table['B44_visc'], table['B46'], table['B66'])
    vessel = Vessel(
        name=name, provenance=provenance,
        source=source, length=num['length'], beam=num['beam'], draught=num['draught'], mass=mass, zg=zg,
        gm=num['gm'], rho=rho, g=num['g'], I44=inertia['44'], I66=inertia['66'], I46=i46,
        omega=table['omega'],
        table={k: v for k, v in table.items() if k in REQUIRED_COLUMNS or k == 'B44_visc' or k in SPEED_COLUMNS},
        F4=f4, F6=f6, warnings=warn,
        headings=_parse_headings(source, doc.get('excitation_headings'), base_dir, units, table['omega'], f4, f6,
                                 max_bytes, allow))
    if 'viscous_roll_damping' in doc:
        from .viscous_block import with_viscous
        vessel = with_viscous(vessel, doc['viscous_roll_damping'], source, where, base_dir, fac)
    _check_finite(vessel, source)
    return vessel


def _check_limit(source, fieldname, value, limit, unit):
    """Refuse a number (or the first of an array of table rows) above ``limit`` in magnitude (SI, ``unit``)."""
    over = np.abs(np.atleast_1d(value)) > limit
    if np.any(over):
        i = int(np.argmax(over))
        raise _fault(source, fieldname, f'must be at most {limit:g} {unit} in magnitude (SI), got '
                     f'{np.atleast_1d(value)[i]:g}: far beyond any vessel (check the units)',
                     row=i + 1 if np.ndim(value) else None)


def _check_inertia(source, fieldname, value):
    if abs(value) > MAX_INERTIA_KG_M2:
        raise _fault(source, fieldname, f'gives an inertia of {value:g} kg m^2; at most {MAX_INERTIA_KG_M2:g} '
                     'kg m^2 in magnitude (SI): far beyond any vessel (check the units)')


# The terms of core.rao.nonfinite_terms, as (what, the field of the file that sets them).
NONFINITE_FIELDS = {'C44': ('C44 = mass g GM', 'particulars'), 'm44': ('m44 = I44 + A44', 'inertia.i44'),
                    'm66': ('m66 = I66 + A66', 'inertia.i66'), 'F': ('the exciting moments F4, F6', 'excitation'),
                    'Z_coupled': ('the coupled RAO Z4c, Z6c', 'coefficients'),
                    'Z_uncoupled': ('the uncoupled RAO Z4, Z6', 'coefficients')}


def _check_finite(vessel, source):
    """Refuse a vessel whose equations of motion are not finite at a table row (:func:`core.rao.nonfinite_terms
    <rollyaw_ros.core.rao.nonfinite_terms>`), naming the first such term and the field that sets it.

    The per-field bounds keep every number far from overflow; this is the backstop for what they cannot see. Before
    the bounds, a mass of 1e300 t loaded and gave NaN RAOs everywhere downstream: a silently wrong number.
    """
    bad = nonfinite_terms(vessel)
    if bad:
        what, fieldname = NONFINITE_FIELDS[bad[0]]
        raise _fault(source, fieldname, f'{what} is not finite in double precision: a number in the file '
                     'is many orders of magnitude beyond any vessel (check its units)')


def vessel_to_dict(vessel: Vessel) -> dict[str, object]:
    """The vessel as a ``rollyaw_vessel/1`` mapping in SI units, table inline with F4/F6 columns.

    Parameters
    ----------
    vessel : Vessel
        The vessel.

    Returns
    -------
    dict
        The document; every float in its shortest repr, so it reads back exactly.
    """
    cols = ['omega', 'A44', 'A46', 'A66', 'B44', 'B46', 'B66', 'B44_visc', *EXCITATION_COLUMNS]
    values = [vessel.omega, *(vessel.table[c] for c in cols[1:8]), np.abs(vessel.F4),
              np.degrees(np.angle(vessel.F4)), np.abs(vessel.F6), np.degrees(np.angle(vessel.F6))]
    if vessel.has_speed_terms:
        cols += list(SPEED_COLUMNS)
        values += [vessel.table[c] for c in SPEED_COLUMNS]
    rows = [[float(v) for v in row] for row in zip(*values)]     # shortest repr: reads back exactly
    headings = {}
    if vessel.headings is not None:
        h = vessel.headings
        deg = np.round(np.degrees(h.beta), 9)
        hrows = [[float(w), float(deg[j]), float(abs(h.F4[i, j])), float(np.degrees(np.angle(h.F4[i, j]))),
                  float(abs(h.F6[i, j])), float(np.degrees(np.angle(h.F6[i, j])))]
                 for i, w in enumerate(vessel.omega) for j in range(deg.size)]
        headings = {'excitation_headings': {'columns': list(HEADING_COLUMNS), 'rows': hrows}}
    return {
        'format': FORMAT, 'name': vessel.name, 'provenance': vessel.provenance, 'units': 'SI',
        'particulars': {'length': vessel.length, 'beam': vessel.beam, 'draught': vessel.draught,
                        'mass': vessel.mass, 'zg': vessel.zg, 'gm': vessel.gm, 'rho': vessel.rho, 'g': vessel.g},
        'inertia': {'i44': vessel.I44, 'i66': vessel.I66, 'i46': vessel.I46},
        'coefficients': {'columns': cols, 'rows': rows},
        **({'viscous_roll_damping': {'source': _viscous_note(vessel.viscous), 'quadratic': vessel.viscous.B44q}}
           if vessel.viscous is not None else {}),
        **headings,
    }


def _viscous_note(viscous):
    parts = '; '.join(f'{name} {np.max(value):.6g} {unit} ({note})' for name, value, unit, note in viscous.components)
    text = viscous.source + (f' [components: {parts}; linear parts are in the B44_visc column]' if parts else '')
    return text.strip()


def write_vessel(vessel: Vessel, path: str | os.PathLike, header: str = '') -> Path:
    """Write ``vessel`` as a vessel file that :func:`load_vessel` reads back to the same numbers.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    path : str or os.PathLike
        The file to write.
    header : str
        Comment lines written first (``#``).

    Returns
    -------
    pathlib.Path
        The path written.
    """
    doc = vessel_to_dict(vessel)
    lines = [f'# {line}'.rstrip() for line in header.splitlines()] if header else []
    lines.append('# rollyaw_ros vessel file; units SI: kg, kg*m^2, kg*m^2/s, N*m per m of wave amplitude, '
                 'kg/m^3, rad/s, degrees for phases.')
    text = '\n'.join(lines) + '\n' + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=120)
    Path(path).write_text(text)
    return Path(path)
