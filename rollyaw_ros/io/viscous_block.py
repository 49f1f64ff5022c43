"""The optional ``viscous_roll_damping`` block of a vessel file (docs/vessel_format.md): parsed, validated, to SI.

Quadratic parts (``quadratic``, ``quadratic_from_fraction_of_critical``, Ikeda's eddy making from
``ikeda_hull``) add up to ``Vessel.viscous.B44q`` (N m s^2); linear parts (``linear``,
``linear_fraction_of_critical``, Ikeda's friction) are added to the ``B44_visc`` column (kg m^2/s).

This module reads and checks the block (and the hull file it may name) into a
:class:`~rollyaw_ros.core.viscous_estimates.ViscousBlock`; the physics it declares (the natural frequency a
fraction of critical refers to, Ikeda's method) is :func:`rollyaw_ros.core.viscous_estimates.block_damping`.
"""
from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path

import numpy as np

from ..core.hull import HullError
from ..core.vessel import Vessel, ViscousRollDamping, damping_warnings
from ..core.viscous_estimates import ViscousBlock, block_damping
from .files import path_text, quote
from .hull_file import load_hull
from .vessel_fields import TABLE_LIMITS, check_mapping, check_number, field_fault

VISCOUS_KEYS = {'source', 'quadratic', 'quadratic_from_fraction_of_critical', 'linear',
                'linear_fraction_of_critical', 'ikeda_hull'}
# |B44q| bound, N m s^2: 100 times the damping bound, i.e. that damping at a roll rate of 0.01 rad/s.
MAX_QUADRATIC = 100 * TABLE_LIMITS['damping'][0]
NAME = 'viscous_roll_damping'


def parse_viscous(spec: object, source: str, base_dir: str | os.PathLike, fac: dict[str, float]) -> ViscousBlock:
    """The :class:`~rollyaw_ros.core.viscous_estimates.ViscousBlock` of a ``viscous_roll_damping`` mapping.

    Parameters
    ----------
    spec : object
        The block as read (a mapping, checked).
    source : str
        The vessel file's name in messages.
    base_dir : str or os.PathLike
        The directory hull file names are relative to.
    fac : dict of str to float
        Factors from the file's units to SI per kind of quantity (``inertia``, ``damping``, ...).

    Returns
    -------
    ViscousBlock
        What the block declares, SI (N m s^2, kg m^2/s, rad), every value checked.

    Raises
    ------
    VesselError
        For an unknown or missing key, a bad number or fraction, or an Ikeda hull file that does not load.
    """
    spec = check_mapping(source, NAME, spec, VISCOUS_KEYS)
    if not set(spec) - {'source'}:
        raise field_fault(source, NAME, 'give at least one of ' + ', '.join(sorted(VISCOUS_KEYS - {'source'})))
    given = {}
    if 'quadratic' in spec:
        given['quadratic'] = check_number(source, f'{NAME}.quadratic', spec['quadratic'],
                                          nonnegative=True) * fac['inertia']
    if 'quadratic_from_fraction_of_critical' in spec:
        key = f'{NAME}.quadratic_from_fraction_of_critical'
        sub = check_mapping(source, key, spec['quadratic_from_fraction_of_critical'],
                            {'fraction', 'roll_amplitude_deg'}, required=('fraction', 'roll_amplitude_deg'))
        zeta = check_number(source, f'{key}.fraction', sub['fraction'], nonnegative=True)
        phi = check_number(source, f'{key}.roll_amplitude_deg', sub['roll_amplitude_deg'], positive=True)
        if zeta >= 1:
            raise field_fault(source, f'{key}.fraction', f'must be < 1 (a fraction of critical), got {zeta:g}')
        given.update(quadratic_fraction=zeta, quadratic_amplitude=math.radians(phi))
    if 'linear' in spec:
        given['linear'] = check_number(source, f'{NAME}.linear', spec['linear'], nonnegative=True) * fac['damping']
    if 'linear_fraction_of_critical' in spec:
        zeta = check_number(source, f'{NAME}.linear_fraction_of_critical', spec['linear_fraction_of_critical'],
                            nonnegative=True)
        if zeta >= 1:
            raise field_fault(source, f'{NAME}.linear_fraction_of_critical', f'must be < 1, got {zeta:g}')
        given['linear_fraction'] = zeta
    if 'ikeda_hull' in spec:
        name = spec['ikeda_hull']
        if not isinstance(name, str) or not name.strip():
            raise field_fault(source, f'{NAME}.ikeda_hull', f'expected a hull file name, got {quote(name)}')
        try:
            given['ikeda_hull'] = load_hull(Path(base_dir) / name)
        except (HullError, ValueError, OSError) as exc:
            raise field_fault(source, f'{NAME}.ikeda_hull', f'{exc}') from None
        given['ikeda_name'] = name
    return ViscousBlock(**given)


def with_viscous(vessel: Vessel, spec: object, source: str, where: str, base_dir: str | os.PathLike,
                 fac: dict[str, float]) -> Vessel:
    """The vessel with its ``viscous_roll_damping`` block applied.

    Quadratic parts go into ``viscous.B44q``, linear parts are added to the ``B44_visc`` column (see
    docs/vessel_format.md).

    Parameters
    ----------
    vessel : Vessel
        The vessel without the block.
    spec : object
        The block as read.
    source : str
        The vessel file's name in messages.
    where : str
        Names the coefficient table in the damping-matrix warnings.
    base_dir : str or os.PathLike
        The directory hull file names are relative to.
    fac : dict of str to float
        Factors from the file's units to SI.

    Returns
    -------
    Vessel
        With ``viscous`` (B44q in N m s^2), the new ``B44_visc`` column (kg m^2/s) and its warnings.

    Raises
    ------
    VesselError
        For a bad block, an Ikeda estimate that fails, or parts beyond the magnitude bounds.
    """
    block = parse_viscous(spec, source, base_dir, fac)
    try:
        damping = block_damping(vessel, block)
    except (HullError, ValueError) as exc:          # only Ikeda's part raises (block_damping)
        raise field_fault(source, f'{NAME}.ikeda_hull', f'{exc}') from None
    b44q, linear = damping.B44q, damping.linear
    if not b44q <= MAX_QUADRATIC:           # also NaN
        raise field_fault(source, NAME, f'the quadratic parts add up to B44q = {b44q:g} N m s^2; at most '
                          f'{MAX_QUADRATIC:g} N m s^2 (SI): far beyond any vessel (check the units)')
    limit = TABLE_LIMITS['damping'][0]
    if not np.all(linear <= limit):
        raise field_fault(source, NAME, f'the linear parts add up to {np.max(linear):g} kg m^2/s; at most '
                          f'{limit:g} kg m^2/s (SI): far beyond any vessel (check the units)')
    extra_warn = ()
    if damping.hull_volume is not None and abs(damping.hull_volume / vessel.volume - 1.0) > 0.1:
        extra_warn = (f'{source}: {NAME}.ikeda_hull {path_text(block.ikeda_name)}: the hull displaces '
                      f'{damping.hull_volume:.4g} m^3, the vessel {vessel.volume:.4g} m^3 (differ by more than '
                      '10 %)',)
    table = dict(vessel.table)
    table['B44_visc'] = vessel.table['B44_visc'] + linear
    viscous = ViscousRollDamping(B44q=b44q, linear=linear, components=damping.components,
                                 source=str(spec.get('source', '')).strip())
    kept = tuple(w for w in vessel.warnings if 'damping matrix is indefinite' not in w)
    warn = kept + damping_warnings(where, vessel.omega, table['B44'] + table['B44_visc'], table['B46'],
                                   table['B66']) + extra_warn
    return dataclasses.replace(vessel, table=table, viscous=viscous, warnings=warn)
