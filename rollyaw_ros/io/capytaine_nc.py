"""Capytaine datasets saved as NetCDF (``capytaine.export_dataset(path, ds)``): read and write.

Capytaine stores each complex variable as a real one with a leading ``complex`` dimension (re, im) and the
dof names as strings; :func:`read_capytaine_dataset` undoes that (as Capytaine's own
``merge_complex_values``) without importing Capytaine, so an import needs only xarray and h5netcdf.
The values stay in Capytaine's conventions: :func:`rollyaw_ros.bem.convention.from_capytaine` converts them.

``rollyaw bem --dataset-out`` adds the vessel's particulars as global attributes ``rollyaw_*`` (SI, names
with units), so ``rollyaw import capytaine`` needs no other input for such a file.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..core.errors import InputError
from .files import MAX_DATA_BYTES, check_regular_file, path_text

if TYPE_CHECKING:
    import xarray as xr

PARTICULAR_ATTRS = {'length': 'rollyaw_length_m', 'beam': 'rollyaw_beam_m', 'draught': 'rollyaw_draught_m',
                    'mass': 'rollyaw_mass_kg', 'zg': 'rollyaw_zg_m', 'gm': 'rollyaw_gm_m',
                    'I44': 'rollyaw_I44_kg_m2', 'I66': 'rollyaw_I66_kg_m2', 'I46': 'rollyaw_I46_kg_m2'}


class CapytaineFileError(InputError):
    """A NetCDF file that is not a readable Capytaine dataset."""


def read_capytaine_dataset(path: str | os.PathLike) -> xr.Dataset:
    """The dataset of a Capytaine NetCDF file with complex values merged, loaded into memory.

    Parameters
    ----------
    path : str or os.PathLike
        The NetCDF file (at most :data:`~rollyaw_ros.io.files.MAX_DATA_BYTES`).

    Returns
    -------
    xarray.Dataset
        The dataset, complex variables merged and dof names as str, in Capytaine's conventions.

    Raises
    ------
    CapytaineFileError
        When the file is missing, not a regular file, too large, not readable NetCDF, or has no added_mass.
    """
    import xarray as xr
    path = Path(path)
    if not path.exists():
        raise CapytaineFileError(f'{path_text(path)}: file not found')
    check_regular_file(path, CapytaineFileError, 'NetCDF file', MAX_DATA_BYTES)
    try:
        with xr.open_dataset(path) as handle:
            ds = handle.load()
    except Exception as exc:  # noqa: BLE001 - any reader failure: not a NetCDF file we can read
        raise CapytaineFileError(f'{path}: not a readable NetCDF file ({type(exc).__name__})') from None
    if 'complex' in ds.dims:
        merged = ds.copy()
        for name in list(ds.data_vars):
            da = ds[name]
            if 'complex' in da.dims:
                merged[name] = da.sel(complex='re', drop=True) + 1j * da.sel(complex='im', drop=True)
        ds = merged.drop_vars('complex')
    for dof in ('radiating_dof', 'influenced_dof'):
        if dof in ds.coords:
            ds = ds.assign_coords({dof: [v.decode() if isinstance(v, bytes) else str(v) for v in ds[dof].values]})
    if 'added_mass' not in ds:
        raise CapytaineFileError(f'{path}: no added_mass variable (not a Capytaine hydrodynamic dataset)')
    return ds


def write_capytaine_dataset(ds: xr.Dataset, path: str | os.PathLike, particulars: object | None = None,
                            x_ref: float | None = None, name: str | None = None) -> Path:
    """Save a Capytaine dataset with Capytaine's own NetCDF writer, plus rollyaw_* attributes.

    Parameters
    ----------
    ds : xarray.Dataset
        The Capytaine dataset.
    path : str or os.PathLike
        The file to write.
    particulars : object, optional
        Anything with the fields of :data:`PARTICULAR_ATTRS` (length, beam, draught, zg, gm m; mass kg; I44,
        I66, I46 kg m^2), stored as ``rollyaw_*`` attributes.
    x_ref : float, optional
        x of the yaw axis, m (``rollyaw_x_ref_m``).
    name : str, optional
        The vessel's name (``rollyaw_name``).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    import capytaine as cpt
    ds = ds.copy()
    attrs = dict(ds.attrs)
    if particulars is not None:
        attrs.update({key: float(getattr(particulars, field)) for field, key in PARTICULAR_ATTRS.items()})
    if x_ref is not None:
        attrs['rollyaw_x_ref_m'] = float(x_ref)
    if name is not None:
        attrs['rollyaw_name'] = str(name)
    attrs['rollyaw_conventions'] = ("Capytaine's: exp(-i omega t); convert with "
                                    'rollyaw_ros.bem.convention.from_capytaine')
    ds.attrs = {k: (v if isinstance(v, (str, int, float, np.integer, np.floating)) else str(v))
                for k, v in attrs.items()}
    cpt.export_dataset(str(path), ds)
    return Path(path)


def particulars_from_attrs(ds: xr.Dataset) -> dict[str, float] | None:
    """The particulars stored as rollyaw_* attributes (all of them), or None if the file has none.

    Parameters
    ----------
    ds : xarray.Dataset
        A dataset read by :func:`read_capytaine_dataset`.

    Returns
    -------
    dict of str to float or None
        {'length': ..., ...} in SI (the keys of :data:`PARTICULAR_ATTRS`).
    """
    if not all(key in ds.attrs for key in PARTICULAR_ATTRS.values()):
        return None
    return {field: float(ds.attrs[key]) for field, key in PARTICULAR_ATTRS.items()}
