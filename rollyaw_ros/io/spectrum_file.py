"""Tabulated wave spectra as CSV: columns ``omega_rad_per_s`` and ``S_m2_s_per_rad`` (one-sided).

``#`` lines are comments; other columns are not allowed. Faults name the file, column and row, never echo
the file's content beyond a number. Hs = 4 sqrt(m0) must be at most 30 m, the bound of the node's wave topics.
"""
from __future__ import annotations

import csv
import math
import os
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError
from ..core.seastate import MAX_SIGNIFICANT_HEIGHT_M, TabulatedSpectrum
from .files import path_text, read_text_limited

COLUMNS = ('omega_rad_per_s', 'S_m2_s_per_rad')


class SpectrumError(InputError):
    """A spectrum file is invalid; the message names file, column and row."""


def load_spectrum(path: str | os.PathLike) -> TabulatedSpectrum:
    """A :class:`~rollyaw_ros.core.seastate.TabulatedSpectrum` from a CSV file (see the module docstring).

    Parameters
    ----------
    path : str or os.PathLike
        The CSV file (columns ``omega_rad_per_s``, ``S_m2_s_per_rad``).

    Returns
    -------
    TabulatedSpectrum
        Frequencies in rad/s, densities in m^2 s/rad.

    Raises
    ------
    SpectrumError
        Naming file, column and row: an unreadable file, a bad header, a value that is not a finite number, a
        spectrum :class:`~rollyaw_ros.core.seastate.TabulatedSpectrum` refuses, or Hs above
        :data:`~rollyaw_ros.core.seastate.MAX_SIGNIFICANT_HEIGHT_M`.
    """
    path = Path(path)
    shown = path_text(path)
    text = read_text_limited(path, SpectrumError, 'spectrum file')
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith('#')]
    parser = csv.reader(lines)
    try:
        rows = list(parser)
    except csv.Error:
        raise SpectrumError(f'{shown}: not a valid CSV file (at data line {parser.line_num})') from None
    if not rows:
        raise SpectrumError(f'{shown}: no header and no rows (expected columns {", ".join(COLUMNS)})')
    head = [c.strip() for c in rows[0]]
    if sorted(head) != sorted(COLUMNS):
        raise SpectrumError(f'{shown}: header must name exactly the columns {", ".join(COLUMNS)}')
    index = [head.index(c) for c in COLUMNS]
    values = np.empty((len(rows) - 1, 2))
    for i, row in enumerate(rows[1:], start=1):
        if len(row) != len(head):
            raise SpectrumError(f'{shown}: row {i} has {len(row)} values, the header {len(head)}')
        for j, col in enumerate(index):
            try:
                if len(row[col]) > 100:
                    raise ValueError
                v = float(row[col])
            except ValueError:
                raise SpectrumError(f'{shown}: column {COLUMNS[j]!r} row {i}: not a number') from None
            if not math.isfinite(v):
                raise SpectrumError(f'{shown}: column {COLUMNS[j]!r} row {i}: must be finite')
            values[i - 1, j] = v
    try:
        sea = TabulatedSpectrum(values[:, 0], values[:, 1], name=str(path))
    except ValueError as exc:
        raise SpectrumError(str(exc)) from None
    if not sea.m0 <= (MAX_SIGNIFICANT_HEIGHT_M / 4.0) ** 2:        # the bound of the node's wave topics
        raise SpectrumError(f'{shown}: Hs = 4 sqrt(m0) is above the physical maximum {MAX_SIGNIFICANT_HEIGHT_M:g} '
                            f'm (m0 {sea.m0:.3g} m^2; check the units: m^2 s/rad)')
    return sea


def write_spectrum(path: str | os.PathLike, omega: ArrayLike, density: ArrayLike, header: str = '') -> Path:
    """Write a spectrum CSV that :func:`load_spectrum` reads back.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write.
    omega : array_like
        Frequencies, rad/s.
    density : array_like
        One-sided densities, m^2 s/rad.
    header : str
        Comment lines written first (``#``).

    Returns
    -------
    pathlib.Path
        The path written.
    """
    lines = [f'# {line}' for line in header.splitlines()] if header else []
    lines.append(','.join(COLUMNS))
    lines += [f'{w!r},{s!r}' for w, s in zip(map(float, omega), map(float, density))]
    Path(path).write_text('\n'.join(lines) + '\n')
    return Path(path)
