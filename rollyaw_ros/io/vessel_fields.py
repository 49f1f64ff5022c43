"""The field checks of a vessel file (``rollyaw_vessel/1``), shared by its reader (:mod:`.vessel_file`) and its
optional blocks (:mod:`.viscous_block`), so that neither imports the other's helpers: a fault names the file,
the key path and the rule (never the file's content unquoted); numbers are finite floats; mappings have known
keys; the magnitude bounds of the table columns are in SI, far beyond any ship.
"""
from __future__ import annotations

import math
from collections.abc import Iterable

from ..core.errors import bounded
from ..core.vessel import VesselError
from .files import MAX_G_M_PER_S2, MAX_INERTIA_KG_M2, MAX_LENGTH_M, MAX_MASS_KG, keys_text, kind_of, quote
from .safe_yaml import MAX_NUMBER_CHARS

# (bound in SI, unit) per kind of table column: added inertia as the inertia; damping up to 100 rad/s times
# that; exciting moment up to a 10 km hull's restoring (MAX_MASS_KG g MAX_LENGTH_M) times a wave slope 1e4 rad/m.
TABLE_LIMITS = {'inertia': (MAX_INERTIA_KG_M2, 'kg m^2'), 'damping': (100 * MAX_INERTIA_KG_M2, 'kg m^2/s'),
                'moment': (1e4 * MAX_MASS_KG * MAX_G_M_PER_S2 * MAX_LENGTH_M, 'N m per m'),
                'sway_mass': (10 * MAX_MASS_KG, 'kg'), 'sway_damping': (1000 * MAX_MASS_KG, 'kg/s'),
                'coupling_mass': (10 * MAX_MASS_KG * MAX_LENGTH_M, 'kg m'),
                'coupling_damping': (1000 * MAX_MASS_KG * MAX_LENGTH_M, 'kg m/s')}


def field_fault(source: str, fieldname: str, message: str, row: int | None = None) -> VesselError:
    """A VesselError naming the file, the key path and the rule.

    Anything from the file in ``message`` must already be a :func:`~.files.quote`.

    Parameters
    ----------
    source : str
        The file's name.
    fieldname : str
        The key path, built from known keys.
    message : str
        The rule broken.
    row : int, optional
        The table row.

    Returns
    -------
    VesselError
        The error (bounded), for the caller to raise.
    """
    where = f'{source}: field {fieldname!r}'
    if row is not None:
        where += f' row {row}'
    return VesselError(bounded(f'{where}: {message}'))


def check_number(source: str, fieldname: str, value: object, *, positive: bool = False, nonnegative: bool = False,
                 row: int | None = None) -> float:
    """A finite float from a YAML number or numeric string (at most MAX_NUMBER_CHARS), else a field fault.

    Parameters
    ----------
    source : str
        The file's name.
    fieldname : str
        The key path.
    value : object
        The value read.
    positive, nonnegative : bool
        Require > 0, >= 0.
    row : int, optional
        The table row.

    Returns
    -------
    float
        The number, in the file's units.

    Raises
    ------
    VesselError
        When it is not a number, not finite, or breaks the sign rule.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        try:
            if not isinstance(value, str) or len(value) > MAX_NUMBER_CHARS:
                raise ValueError
            value = float(value.strip())
        except ValueError:
            raise field_fault(source, fieldname, f'expected a number, got {quote(value)}', row) from None
    try:
        value = float(value)
    except OverflowError:                           # an int beyond the float range
        raise field_fault(source, fieldname, 'must be finite, got a whole number beyond the float range', row) from None
    if not math.isfinite(value):
        raise field_fault(source, fieldname, f'must be finite, got {value!r}', row)
    if positive and value <= 0:
        raise field_fault(source, fieldname, f'must be > 0, got {value:g}', row)
    if nonnegative and value < 0:
        raise field_fault(source, fieldname, f'must be >= 0, got {value:g}', row)
    return value


def check_mapping(source: str, fieldname: str, value: object, allowed: Iterable[str],
                  required: Iterable[str] = ()) -> dict:
    """``value`` if it is a mapping with only ``allowed`` keys and every ``required`` one, else a field fault.

    Parameters
    ----------
    source : str
        The file's name.
    fieldname : str
        The key path.
    value : object
        The value read.
    allowed : iterable of str
        The keys allowed.
    required : iterable of str
        The keys required.

    Returns
    -------
    dict
        ``value``.

    Raises
    ------
    VesselError
        For something other than a mapping, an unknown key or a missing one.
    """
    if not isinstance(value, dict):
        raise field_fault(source, fieldname, f'expected a mapping, got {kind_of(value)}')
    unknown = sorted(set(value) - set(allowed), key=str)
    if unknown:
        raise field_fault(source, fieldname, f'unknown key(s) {keys_text(unknown)}; '
                          f'allowed: {", ".join(sorted(allowed))}')
    missing = [k for k in required if k not in value]
    if missing:
        raise field_fault(source, fieldname, f'missing required key(s) {", ".join(missing)}')
    return value
