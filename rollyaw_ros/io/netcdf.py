"""``rollyaw coefficients --format netcdf``: a vessel's roll-yaw coefficients as a NetCDF-4 file (xarray,
h5netcdf engine), readable by ``xarray.open_dataset``.

Dimensions ``omega`` (rad/s) and ``mode`` (4 roll, 6 yaw: the mode a load acts on) and, for the 2 x 2
matrices, ``radiating_mode`` (the mode whose motion causes it). Every variable has ``units`` (UDUNITS
spelling) and ``long_name``; the global attributes state the conventions (frame, time factor, wave
direction, equation of motion), so the file can be read without this package.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..core.vessel import Coefficients, Vessel

if TYPE_CHECKING:
    import xarray as xr

FORMAT = 'rollyaw_coefficients/1'
CONVENTIONS = {
    'frame': 'x forward, y to port, z up, origin at the still-water level (SPEC section 1); roll about the x '
             'axis through the waterline centre, yaw about the vertical axis at x_ref',
    'time_convention': 'x(t) = Re(X exp(+i omega t)); phases relative to the incident wave elevation at the '
                       'origin',
    'waves': 'beam seas: regular waves travelling towards +y (from starboard to port), elevation '
             'Re(exp(i (omega t - K y))), loads per metre of wave amplitude',
    'equation_of_motion': '[-omega^2 (M + A) + i omega (B + B_visc) + C] X = D F (Baghfalaki, Das & Das 2012, '
                          'Eq. 1); M = [[I44, -I46], [-I46, I66]]',
}


def coefficients_dataset(vessel: Vessel, coef: Coefficients) -> xr.Dataset:
    """The coefficients of a vessel as an ``xarray.Dataset`` with units and conventions (module docstring).

    Parameters
    ----------
    vessel : Vessel
        The vessel (particulars, inertia, restoring).
    coef : Coefficients
        Its :class:`~rollyaw_ros.core.vessel.Coefficients` at the frequencies to write.

    Returns
    -------
    xarray.Dataset
        Dimensions ``omega`` (rad/s), ``mode``, ``radiating_mode``; every variable with UDUNITS ``units``.
    """
    import xarray as xr
    w = np.asarray(coef.omega, float)
    n = len(w)
    a = np.empty((n, 2, 2))
    b = np.empty((n, 2, 2))
    a[:, 0, 0], a[:, 0, 1], a[:, 1, 0], a[:, 1, 1] = coef.A44, coef.A46, coef.A46, coef.A66
    b44 = coef.B44 - coef.B44_visc
    b[:, 0, 0], b[:, 0, 1], b[:, 1, 0], b[:, 1, 1] = b44, coef.B46, coef.B46, coef.B66
    f = np.stack([np.broadcast_to(coef.F4, w.shape), np.broadcast_to(coef.F6, w.shape)], axis=1)
    mats = ('omega', 'mode', 'radiating_mode')
    ds = xr.Dataset(
        data_vars={
            'added_mass': (mats, a, {'units': 'kg m2', 'long_name': 'added mass (moment of inertia) A_jk'}),
            'radiation_damping': (mats, b, {'units': 'kg m2 s-1', 'long_name': 'potential (wave) damping B_jk'}),
            'viscous_roll_damping': (('omega',), np.asarray(coef.B44_visc, float) * np.ones(n),
                                     {'units': 'kg m2 s-1', 'long_name': 'viscous roll damping B44* (added to B44)'}),
            'excitation_re': (('omega', 'mode'), f.real, {'units': 'N m m-1', 'long_name':
                              'exciting moment F_j per metre of wave amplitude, real part'}),
            'excitation_im': (('omega', 'mode'), f.imag, {'units': 'N m m-1', 'long_name':
                              'exciting moment F_j per metre of wave amplitude, imaginary part'}),
            'excitation_abs': (('omega', 'mode'), np.abs(f), {'units': 'N m m-1', 'long_name': '|F_j|'}),
            'excitation_arg': (('omega', 'mode'), np.degrees(np.angle(f)), {'units': 'degree',
                               'long_name': 'phase of F_j against the wave elevation at the origin'}),
            'inertia_matrix': (('mode', 'radiating_mode'), np.array([[vessel.I44, -vessel.I46],
                                                                     [-vessel.I46, vessel.I66]]),
                               {'units': 'kg m2', 'long_name': 'rigid-body inertia M (Eq. 7)'}),
            'hydrostatic_stiffness': (('mode', 'radiating_mode'), np.array([[vessel.C44, 0.0], [0.0, 0.0]]),
                                      {'units': 'N m rad-1', 'long_name': 'restoring C (C44 = rho g V GM)'}),
        },
        coords={'omega': ('omega', w, {'units': 'rad s-1', 'long_name': 'wave frequency'}),
                'mode': ('mode', np.array([4, 6], dtype=np.int32), {'long_name': 'mode acted on: 4 roll, 6 yaw'}),
                'radiating_mode': ('radiating_mode', np.array([4, 6], dtype=np.int32),
                                   {'long_name': 'mode whose motion causes the load: 4 roll, 6 yaw'}),
                'mode_name': ('mode', np.array(['roll', 'yaw']))},
        attrs={'format': FORMAT, 'vessel': vessel.name, 'vessel_file': str(vessel.source),
               'provenance': vessel.provenance or '', **CONVENTIONS,
               'rho_kg_per_m3': vessel.rho, 'g_m_per_s2': vessel.g, 'mass_kg': vessel.mass,
               'length_m': vessel.length, 'beam_m': vessel.beam, 'draught_m': vessel.draught,
               'zg_m': vessel.zg, 'gm_m': vessel.gm, 'I44_kg_m2': vessel.I44, 'I66_kg_m2': vessel.I66,
               'I46_kg_m2': vessel.I46, 'C44_N_m_per_rad': vessel.C44,
               'clamped_frequencies': int(np.count_nonzero(coef.clamped))})
    return ds


def write_coefficients_netcdf(vessel: Vessel, coef: Coefficients, path: str | os.PathLike) -> Path:
    """Write :func:`coefficients_dataset` to ``path`` (NetCDF-4 via h5netcdf).

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    coef : Coefficients
        Its coefficients.
    path : str or os.PathLike
        The file to write.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    ds = coefficients_dataset(vessel, coef)
    ds.to_netcdf(Path(path), engine='h5netcdf')
    return Path(path)
