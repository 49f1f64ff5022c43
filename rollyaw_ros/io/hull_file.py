"""Hull files for strip theory (``rollyaw strip``, ``rollyaw bem``): read and validate.

Two file formats (all lengths in metres, SI; documented in ``docs/strip_theory.md``):

- YAML, ``format: rollyaw_hull/1``: ``sections`` is a list of stations, each ``x`` (m, forward positive)
  and one of ``offsets: [[y, z], ...]`` (the port half contour, m, from the keel to the waterline),
  ``lewis: {beam, draught, area_coefficient}``, ``thin: {draught}`` (a zero-beam vertical plate of that
  draught, m: the full-draught end of a hull such as a Wigley hull's stem) or ``empty: true`` (a zero-area
  end station that vanishes at the waterline). Optional
  ``name``, ``provenance``, ``rho`` (kg/m^3), ``g`` (m/s^2), ``mass_properties: {kg, r44, r66, i46}``
  (KG in m above the keel, radii of gyration in m, I46 in kg m^2), ``fore_aft_symmetric`` (bool, checked).
- CSV: either columns ``x_m, y_m, z_m`` (offsets; rows of one station together, keel to waterline,
  stations in increasing x; a station whose points all have y = 0 is a thin section) or
  ``x_m, beam_m, draught_m, area_coefficient`` (Lewis sections; ``x,0,0,0`` an empty station,
  ``x,0,T,0`` a thin one). ``#`` lines are comments.

Faults name the file, the station and the point.
"""
from __future__ import annotations

import csv
import math
import os
from pathlib import Path

import numpy as np

from ..core.errors import bounded
from ..core.hull import Hull, HullError, Section, lewis_section, thin_section, validate_offsets
from .files import (
    MAX_FILE_BYTES,
    MAX_G_M_PER_S2,
    MAX_LENGTH_M,
    MAX_RHO_KG_PER_M3,
    keys_text,
    kind_of,
    path_text,
    quote,
    read_text_limited,
)
from .safe_yaml import load_yaml

FORMAT = 'rollyaw_hull/1'
TOP_KEYS = {'format', 'name', 'provenance', 'units', 'rho', 'g', 'mass_properties', 'sections',
            'fore_aft_symmetric'}
SECTION_KEYS = {'x', 'offsets', 'lewis', 'thin', 'empty'}
LEWIS_KEYS = {'beam', 'draught', 'area_coefficient'}
MASS_KEYS = {'kg', 'r44', 'r66', 'i46'}
MAX_TEXT_CHARS = 20_000     # characters of the name or provenance
MAX_I46_KG_M2 = 1e16        # |I46| of a hull file, kg m^2 (the other magnitude bounds: files.MAX_*)


def _fault(message):
    """A HullError with a bounded message; anything from the file in it must already be a :func:`~.files.quote`."""
    return HullError(bounded(message))


def _num(where, key, value, positive=False, nonneg=False, limit=MAX_LENGTH_M):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _fault(f'{where}: {key} must be a number, got {quote(value)}')
    try:
        value = float(value)
    except OverflowError:
        raise _fault(f'{where}: {key} must be finite, got a whole number beyond the float range') from None
    if not math.isfinite(value):
        raise _fault(f'{where}: {key} must be finite')
    if abs(value) > limit:
        raise _fault(f'{where}: {key} must be at most {limit:g} in magnitude, got {value:g}')
    if positive and value <= 0:
        raise HullError(f'{where}: {key} must be > 0, got {value:g}')
    if nonneg and value < 0:
        raise HullError(f'{where}: {key} must be >= 0, got {value:g}')
    return value


def _check_keys(where, mapping, allowed):
    unknown = sorted(set(mapping) - set(allowed), key=str)
    if unknown:
        raise _fault(f'{where}: unknown key(s) {keys_text(unknown)}; allowed: {", ".join(sorted(allowed))}')


def _section_from_mapping(source, i, item):
    where = f'{source}: sections[{i}]'
    if not isinstance(item, dict):
        raise HullError(f'{where}: expected a mapping with x and offsets, lewis or empty')
    _check_keys(where, item, SECTION_KEYS)
    if 'x' not in item:
        raise HullError(f'{where}: missing x (station, m)')
    x = _num(where, 'x', item['x'])
    where = f'{source}: station x={x:g} m (sections[{i}])'
    kinds = [k for k in ('offsets', 'lewis', 'thin', 'empty') if k in item]
    if len(kinds) != 1:
        raise HullError(f'{where}: give exactly one of offsets, lewis, thin, empty')
    if kinds[0] == 'empty':
        if item['empty'] is not True:
            raise HullError(f'{where}: empty must be true')
        return Section(x=x, y=np.zeros(0), z=np.zeros(0), label=where)
    if kinds[0] == 'thin':
        th = item['thin']
        if not isinstance(th, dict) or set(th) != {'draught'}:
            raise HullError(f'{where}: thin needs exactly draught (m)')
        return thin_section(x, _num(where, 'thin.draught', th['draught'], positive=True), label=where)
    if kinds[0] == 'lewis':
        lw = item['lewis']
        if not isinstance(lw, dict) or set(lw) != LEWIS_KEYS:
            raise HullError(f'{where}: lewis needs exactly beam, draught (m) and area_coefficient')
        return lewis_section(x, _num(where, 'lewis.beam', lw['beam'], positive=True),
                             _num(where, 'lewis.draught', lw['draught'], positive=True),
                             _num(where, 'lewis.area_coefficient', lw['area_coefficient'], positive=True),
                             label=where)
    pts = item['offsets']
    if not isinstance(pts, list) or not all(isinstance(p, list) and len(p) == 2 for p in pts):
        raise HullError(f'{where}: offsets must be a list of [y, z] pairs (m)')
    yz = np.array([[_num(where, f'offsets[{j}]', v) for v in p] for j, p in enumerate(pts)]).reshape(-1, 2)
    y, z = validate_offsets(yz[:, 0], yz[:, 1], where)
    return Section(x=x, y=y, z=z, label=where)


def _check_stations(source, sections):
    if len(sections) < 2:
        raise HullError(f'{source}: needs at least 2 stations, got {len(sections)}')
    x = np.array([s.x for s in sections])
    for i in range(1, len(x)):
        if x[i] <= x[i - 1]:
            kind = 'duplicate' if x[i] == x[i - 1] else 'unordered'
            raise HullError(f'{source}: {kind} station x={x[i]:g} m after x={x[i - 1]:g} m: stations must be '
                            'in strictly increasing x')
    inner = [s for s in sections[1:-1] if s.empty]
    if inner:
        raise HullError(f'{inner[0].label}: only the end stations may be empty')
    inner = [s for s in sections[1:-1] if s.thin]
    if inner:
        raise HullError(f'{inner[0].label}: only the end stations may be thin (a zero-beam plate inside the '
                        'hull would cut it in two)')
    if sum(not s.empty for s in sections) < 2:
        raise HullError(f'{source}: needs at least 2 non-empty sections')


CSV_LAYOUTS = {('x_m', 'y_m', 'z_m'): 'offsets', ('x_m', 'beam_m', 'draught_m', 'area_coefficient'): 'Lewis sections'}
MAX_CELL_CHARS = 100        # characters of one CSV number


def _cell(path, row, column, text):
    text = text.strip()
    try:
        if len(text) > MAX_CELL_CHARS:
            raise ValueError
        value = float(text)
    except ValueError:
        raise _fault(f'{path}: data row {row}, column {column}: expected a number, got {quote(text)}') from None
    if not math.isfinite(value):
        raise _fault(f'{path}: data row {row}, column {column}: must be finite, got {value!r}')
    if abs(value) > MAX_LENGTH_M:
        raise _fault(f'{path}: data row {row}, column {column}: must be at most {MAX_LENGTH_M:g} in magnitude, '
                     f'got {value:g}')
    return value


def _read_csv(path, text=None):
    shown = path_text(path)
    text = read_text_limited(path, HullError, 'hull file') if text is None else text
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith('#')]
    parser = csv.reader(lines)
    try:
        rows = list(parser)
    except csv.Error:
        raise _fault(f'{shown}: not a valid CSV file (at data line {parser.line_num})') from None
    if not rows:
        raise _fault(f'{shown}: empty CSV (no header, no rows)')
    head = tuple(c.strip() for c in rows[0])
    if head not in CSV_LAYOUTS:
        expected = ' or '.join(f'{",".join(h)} ({what})' for h, what in CSV_LAYOUTS.items())
        if 'x_m' not in head:
            raise _fault(f'{shown}: not a hull CSV: the header line should be {expected}')
        raise _fault(f'{shown}: unknown CSV header of {len(head)} columns ({keys_text(head)}); expected {expected}')
    if len(rows) < 2:
        raise _fault(f'{shown}: the CSV has a header but no data rows (at least 2 stations are needed)')
    data = []
    for i, r in enumerate(rows[1:], start=1):
        if len(r) != len(head):
            raise _fault(f'{shown}: data row {i} has {len(r)} values, header has {len(head)}')
        data.append([_cell(shown, i, head[j], v) for j, v in enumerate(r)])
    return list(head), np.array(data).reshape(-1, len(head))


def sections_from_csv(path: str | os.PathLike, text: str | None = None) -> list[Section]:
    """The sections of a hull CSV file (offsets or Lewis columns, see the module docstring).

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file.
    text : str, optional
        Its content, if already read.

    Returns
    -------
    list of Section
        The stations in file order (lengths in m).

    Raises
    ------
    HullError
        Naming the file, station and point: a bad header, cell, station or contour.
    AssertionError
        Never: only if the CSV reader accepted a header this function does not know (a bug).
    """
    head, data = _read_csv(path, text)
    source = path_text(path)
    if head == ['x_m', 'y_m', 'z_m']:
        sections = []
        xs = data[:, 0]
        starts = np.flatnonzero(np.concatenate([[True], np.diff(xs) != 0]))
        seen = set()
        for a, b in zip(starts, list(starts[1:]) + [len(xs)]):
            x = float(xs[a])
            where = f'{source}: station x={x:g} m (rows {a + 1}-{b})'
            if x in seen:
                raise _fault(f'{where}: station appears twice (rows of one station must be together)')
            seen.add(x)
            if np.all(data[a:b, 1] == 0.0):
                sections.append(thin_section(x, -float(np.min(data[a:b, 2])), label=where))
                continue
            y, z = validate_offsets(data[a:b, 1], data[a:b, 2], where)
            sections.append(Section(x=x, y=y, z=z, label=where))
        return sections
    if head == ['x_m', 'beam_m', 'draught_m', 'area_coefficient']:
        out = []
        for i, (x, bm, tm, sg) in enumerate(data, start=1):
            where = f'{source}: row {i} (x={x:g} m)'
            if bm == 0 and tm == 0:
                out.append(Section(x=float(x), y=np.zeros(0), z=np.zeros(0), label=where))
                continue
            if bm == 0 and sg == 0:
                out.append(thin_section(x, _num(where, 'draught_m', tm, positive=True), label=where))
                continue
            out.append(lewis_section(x, _num(where, 'beam_m', bm, positive=True),
                                     _num(where, 'draught_m', tm, positive=True),
                                     _num(where, 'area_coefficient', sg, positive=True), label=where))
        return out
    raise AssertionError(f'{source}: header {head} passed _read_csv')      # _read_csv knows only these two


def _check_format(source, doc):
    """``format: rollyaw_hull/1`` must be there before anything else is looked at: a file that does not
    declare it is refused without a word of its content.
    """
    if not isinstance(doc, dict):
        raise _fault(f'{source}: expected a YAML mapping, got {kind_of(doc)}: not a {FORMAT} file')
    value = doc.get('format')
    if value == FORMAT:
        return
    if 'format' not in doc:
        raise _fault(f'{source}: format missing: not a {FORMAT} file')
    shown = quote(value) if isinstance(value, str) and value.startswith('rollyaw_') else kind_of(value)
    raise _fault(f'{source}: format must be {FORMAT!r}, got {shown}')


def _text(source, key, value):
    if isinstance(value, bool) or not isinstance(value, (str, int, float)):
        raise _fault(f'{source}: {key} must be text, got {kind_of(value)}')
    if len(str(value)) > MAX_TEXT_CHARS:
        raise _fault(f'{source}: {key} has more than {MAX_TEXT_CHARS} characters')
    return str(value)


def hull_from_dict(doc: object, source: str = '<hull>') -> Hull:
    """A :class:`~rollyaw_ros.core.hull.Hull` from a parsed ``rollyaw_hull/1`` document.

    Parameters
    ----------
    doc : object
        The parsed YAML (a mapping, checked).
    source : str
        The file's name in messages.

    Returns
    -------
    Hull
        The hull, SI (m, kg/m^3, m/s^2, kg m^2).

    Raises
    ------
    HullError
        For a missing or wrong ``format``, unknown keys, units other than SI, bad sections, mass properties or
        constants, or a declared fore-aft symmetry the sections do not have.
    """
    _check_format(source, doc)
    _check_keys(source, doc, TOP_KEYS)
    if doc.get('units', 'SI') != 'SI':
        raise HullError(f'{source}: units must be SI (m, kg/m^3, kg m^2)')
    if not isinstance(doc.get('sections'), list):
        raise HullError(f'{source}: missing sections (a list of stations)')
    sections = [_section_from_mapping(source, i, item) for i, item in enumerate(doc['sections'])]
    _check_stations(source, sections)
    mp = doc.get('mass_properties') or {}
    if not isinstance(mp, dict) or set(mp) - MASS_KEYS:
        raise HullError(f'{source}: mass_properties may have only {", ".join(sorted(MASS_KEYS))}')
    mass = {k: _num(source, f'mass_properties.{k}', v, positive=k in ('r44', 'r66'), nonneg=k == 'kg',
                    limit=MAX_I46_KG_M2 if k == 'i46' else MAX_LENGTH_M) for k, v in mp.items()}
    rho = _num(source, 'rho', doc['rho'], positive=True, limit=MAX_RHO_KG_PER_M3) if 'rho' in doc else None
    g = _num(source, 'g', doc['g'], positive=True, limit=MAX_G_M_PER_S2) if 'g' in doc else None
    symmetric = doc.get('fore_aft_symmetric', False)
    if not isinstance(symmetric, bool):
        raise _fault(f'{source}: fore_aft_symmetric must be true or false, got {kind_of(symmetric)}')
    hull = Hull(name=_text(source, 'name', doc.get('name', Path(source).stem)),
                provenance=_text(source, 'provenance', doc.get('provenance', '')).strip(),
                source=source, sections=tuple(sections), rho=rho, g=g, mass_properties=mass,
                fore_aft_symmetric=symmetric)
    if hull.fore_aft_symmetric and not hull.is_fore_aft_symmetric():
        raise HullError(f'{source}: declared fore_aft_symmetric but the sections are not mirror images '
                        'about the mid-length')
    return hull


def load_hull(path: str | os.PathLike, max_bytes: int = MAX_FILE_BYTES) -> Hull:
    """A :class:`~rollyaw_ros.core.hull.Hull` from a YAML (``rollyaw_hull/1``) or CSV file.

    Parameters
    ----------
    path : str or os.PathLike
        The hull file (``.csv`` for CSV, anything else YAML).
    max_bytes : int
        Largest file read, bytes.

    Returns
    -------
    Hull
        The hull, SI.

    Raises
    ------
    HullError
        For a missing, unreadable or oversized file, or any fault of its content (naming the file, station and
        point, never the content).
    """
    path = Path(path)
    source = path_text(path)
    if not path.exists():
        raise _fault(f'{source}: hull file not found')
    text = read_text_limited(path, HullError, 'hull file', max_bytes)
    if path.suffix.lower() == '.csv':
        sections = sections_from_csv(path, text)
        _check_stations(source, sections)
        return Hull(name=path.stem, provenance=f'sections from {path_text(path.name)}', source=source,
                    sections=tuple(sections))
    return hull_from_dict(load_yaml(text, source, HullError), source)
