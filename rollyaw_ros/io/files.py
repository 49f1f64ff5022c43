"""Reading a file a user named (a parameter or a CLI argument): bounded in size, errors without content.

Every reader of the project (vessel, hull, coefficient CSV, kf-eval JSON) reads through
:func:`read_text_limited` and words its faults with the helpers below, so that a refusal names the file,
the key path and the rule but never the file's content: a value the user wrote appears only as a short,
escaped excerpt (:func:`quote`, at most :data:`FILE_EXCERPT` characters) and a collection only by its
kind and size.
"""
from __future__ import annotations

import os
import re
import stat
from collections.abc import Callable, Iterable

from ..core.errors import excerpt

MAX_FILE_BYTES = 4 * 1024 * 1024     # default size limit of a vessel, hull or spectrum file, bytes
MAX_DATA_BYTES = 256 * 1024 * 1024   # a recording to replay, a mesh or NetCDF dataset another library parses
FILE_EXCERPT = 24                    # characters of a value from a file quoted in an error (repr, quotes included)
MAX_PATH_TEXT = 160                  # a longer (or unprintable) path is shown as an excerpt
# Magnitude bounds far beyond any ship (a 10 km hull) that keep the hydrostatics, the equations of motion and
# the panel method finite; the hull and vessel files share them (SI units).
MAX_LENGTH_M = 1e4                   # |x|, |y|, |z|, length, beam, draught, KG, zg, GM, radii of gyration, m
MAX_RHO_KG_PER_M3 = 1e4              # rho, kg/m^3
MAX_G_M_PER_S2 = 100.0               # g, m/s^2
MAX_MASS_KG = 1e16                   # displacement: (10 km)^3 of water ten times denser than the sea, kg
MAX_INERTIA_KG_M2 = 1e24             # |I44|, |I66|, |I46| of a vessel file: MAX_MASS_KG * MAX_LENGTH_M^2, kg m^2
_NAME = re.compile(r'[A-Za-z_][A-Za-z0-9_]{0,19}')       # shown as is: shorter than FILE_EXCERPT


def path_text(path: str | os.PathLike) -> str:
    """``path`` for an error message: as given when short and printable, else an escaped excerpt.

    Parameters
    ----------
    path : str or os.PathLike
        The path.

    Returns
    -------
    str
        The path, or at most 80 characters of its escaped repr.
    """
    text = os.fspath(path) if isinstance(path, os.PathLike) else str(path)
    if len(text) <= MAX_PATH_TEXT and text.isprintable():
        return text
    return excerpt(text, 80)


def _many(n, noun):
    return f'{n} {noun}' + ('' if n == 1 else 's')


def kind_of(value: object) -> str:
    """What ``value`` is, without its content: 'a string of 12 characters', 'a list of 3 items', ...

    Parameters
    ----------
    value : object
        A value read from a file.

    Returns
    -------
    str
        Its kind and size.
    """
    if value is None:
        return 'nothing (null)'
    if isinstance(value, bool):
        return 'a boolean'
    if isinstance(value, (int, float)):
        return 'a number'
    if isinstance(value, str):
        return f'a string of {_many(len(value), "character")}'
    if isinstance(value, (bytes, bytearray)):
        return f'binary data of {_many(len(value), "byte")}'
    if isinstance(value, dict):
        return f'a mapping of {_many(len(value), "key")}'
    if isinstance(value, (list, tuple)):
        return f'a list of {_many(len(value), "item")}'
    return f'a {type(value).__name__}'


def quote(value: object) -> str:
    """A value read from a file, for an error message.

    Parameters
    ----------
    value : object
        The value.

    Returns
    -------
    str
        A scalar as a short escaped excerpt (at most :data:`FILE_EXCERPT` characters of its repr), anything else
        by its kind and size only.
    """
    if value is None:
        return kind_of(value)
    if isinstance(value, (bool, float)):
        return repr(value)
    if isinstance(value, int):
        return repr(value) if value.bit_length() <= 64 else f'a whole number of {value.bit_length()} bits'
    if isinstance(value, str):
        return excerpt(value, FILE_EXCERPT)
    return kind_of(value)


def key_text(key: object) -> str:
    """A mapping key from a file: a short plain name as it is (``colour``), anything else quoted.

    Parameters
    ----------
    key : object
        The key.

    Returns
    -------
    str
        The name, or :func:`quote` of the key.
    """
    if isinstance(key, str) and _NAME.fullmatch(key):
        return key
    return quote(key)


def keys_text(keys: Iterable[object], shown: int = 3, name: Callable[[object], str] = key_text) -> str:
    """Up to ``shown`` keys (each by ``name``: :func:`key_text`, or e.g. :func:`quote`) and how many more.

    Parameters
    ----------
    keys : iterable
        The keys.
    shown : int
        Most keys named.
    name : callable
        How a key is written.

    Returns
    -------
    str
        'a, b, c and 4 more'.
    """
    keys = list(keys)
    text = ', '.join(name(k) for k in keys[:shown])
    return text + (f' and {len(keys) - shown} more' if len(keys) > shown else '')


def _open_regular(path, error_type, what, max_bytes):
    """A descriptor of ``path`` opened without blocking, checked to be a regular file of at most ``max_bytes``."""
    shown = path_text(path)
    flags = os.O_RDONLY | getattr(os, 'O_NONBLOCK', 0) | getattr(os, 'O_NOCTTY', 0)
    try:
        fd = os.open(os.fspath(path), flags)
    except OSError as exc:
        raise error_type(f'{shown}: cannot read {what}: {exc.strerror}') from None
    except (ValueError, TypeError):                # a NUL character in the path, or not a path at all
        raise error_type(f'{shown}: cannot read {what}: not a valid path') from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise error_type(f'{shown}: {what} is not a regular file')
        if info.st_size > max_bytes:
            raise error_type(f'{shown}: {what} is {info.st_size} bytes, more than the limit of {max_bytes} bytes')
    except BaseException:
        os.close(fd)
        raise
    return fd


def check_regular_file(path: str | os.PathLike, error_type: type[Exception], what: str, max_bytes: int) -> None:
    """Refuse ``path`` unless it is a regular file of at most ``max_bytes``: for files another library reads.

    A mesh or a NetCDF dataset, checked before the library opens it.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    error_type : type
        The exception raised on a fault.
    what : str
        What the file is, in the message ('mesh file').
    max_bytes : int
        Largest size accepted, bytes.

    Raises
    ------
    Exception
        ``error_type``, with a message without content: the file cannot be opened, is not a regular file or is
        too large.
    """
    os.close(_open_regular(path, error_type, what, max_bytes))


def read_text_limited(path: str | os.PathLike, error_type: type[Exception], what: str,
                      max_bytes: int = MAX_FILE_BYTES) -> str:
    """The UTF-8 text of ``path``, refusing a file larger than ``max_bytes`` before reading it.

    The file is opened without blocking (a FIFO or device named as a file cannot stall the caller) and
    checked on the open descriptor, so it cannot be swapped for something else between check and read.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    error_type : type
        The exception raised on a fault.
    what : str
        What the file is, in the message ('vessel file').
    max_bytes : int
        Largest size accepted, bytes.

    Returns
    -------
    str
        The file's text.

    Raises
    ------
    Exception
        ``error_type``, with a message that names the file and the rule, never its content: the file cannot be
        opened or read, is not a regular file, is too large (or grew while read), or is not UTF-8.
    """
    shown = path_text(path)
    fd = _open_regular(path, error_type, what, max_bytes)
    try:
        chunks, size = [], 0
        while size <= max_bytes:
            chunk = os.read(fd, max_bytes + 1 - size)
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as exc:
        raise error_type(f'{shown}: cannot read {what}: {exc.strerror}') from None
    finally:
        os.close(fd)
    data = b''.join(chunks)
    if len(data) > max_bytes:                      # grew while being read
        raise error_type(f'{shown}: {what} is more than the limit of {max_bytes} bytes')
    try:
        return data.decode('utf-8-sig')            # a leading byte-order mark (a spreadsheet's export) dropped
    except UnicodeDecodeError as exc:
        raise error_type(f'{shown}: {what} is not UTF-8 text (byte {exc.start})') from None
