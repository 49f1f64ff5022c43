"""The optional ``viscous_roll_damping`` block of a vessel file (docs/vessel_format.md), to SI.

Quadratic parts (``quadratic``, ``quadratic_from_fraction_of_critical``, Ikeda's eddy making from
``ikeda_hull``) add up to ``Vessel.viscous.B44q`` (N m s^2); linear parts (``linear``,
``linear_fraction_of_critical``, Ikeda's friction) are added to the ``B44_visc`` column (kg m^2/s).
"""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from ..core.vessel import ViscousRollDamping, damping_warnings
from .vessel_file import TABLE_LIMITS, _fault, _mapping, _number

VISCOUS_KEYS = {'source', 'quadratic', 'quadratic_from_fraction_of_critical', 'linear',
                'linear_fraction_of_critical', 'ikeda_hull'}
# |B44q| bound, N m s^2: 100 times the damping bound, i.e. that damping at a roll rate of 0.01 rad/s.
MAX_QUADRATIC = 100 * TABLE_LIMITS['damping'][0]


def with_viscous(vessel, spec, source, where, base_dir, fac):
    """The vessel with its ``viscous_roll_damping`` block: quadratic parts in ``viscous.B44q``, linear parts
    added to the ``B44_visc`` column (see docs/vessel_format.md).
    """
    from ..core.damping import HARMONIC_FACTOR, roll_natural_frequency
    name = 'viscous_roll_damping'
    spec = _mapping(source, name, spec, VISCOUS_KEYS)
    if not set(spec) - {'source'}:
        raise _fault(source, name, 'give at least one of ' + ', '.join(sorted(VISCOUS_KEYS - {'source'})))
    parts, b44q = [], 0.0
    linear = np.zeros_like(vessel.omega)
    wn = roll_natural_frequency(vessel)
    m44n = float(vessel.coefficients(np.atleast_1d(wn), out_of_range='clamp').m44[0])
    if 'quadratic' in spec:
        q = _number(source, f'{name}.quadratic', spec['quadratic'], nonnegative=True) * fac['inertia']
        b44q += q
        parts.append(('quadratic', q, 'N m s^2', 'B44q as given'))
    if 'quadratic_from_fraction_of_critical' in spec:
        key = f'{name}.quadratic_from_fraction_of_critical'
        sub = _mapping(source, key, spec['quadratic_from_fraction_of_critical'], {'fraction', 'roll_amplitude_deg'},
                       required=('fraction', 'roll_amplitude_deg'))
        zeta = _number(source, f'{key}.fraction', sub['fraction'], nonnegative=True)
        phi = _number(source, f'{key}.roll_amplitude_deg', sub['roll_amplitude_deg'], positive=True)
        if zeta >= 1:
            raise _fault(source, f'{key}.fraction', f'must be < 1 (a fraction of critical), got {zeta:g}')
        q = 2.0 * zeta * wn * m44n / (HARMONIC_FACTOR * wn * math.radians(phi))
        b44q += q
        parts.append(('quadratic_from_fraction_of_critical', q, 'N m s^2',
                      f'(8/3pi) wn X4a B44q = {zeta:g} of critical at X4a = {phi:g} deg, wn = {wn:.4g} rad/s'))
    if 'linear' in spec:
        b = _number(source, f'{name}.linear', spec['linear'], nonnegative=True) * fac['damping']
        linear += b
        parts.append(('linear', b, 'kg m^2/s', 'as given'))
    if 'linear_fraction_of_critical' in spec:
        zeta = _number(source, f'{name}.linear_fraction_of_critical', spec['linear_fraction_of_critical'],
                       nonnegative=True)
        if zeta >= 1:
            raise _fault(source, f'{name}.linear_fraction_of_critical', f'must be < 1, got {zeta:g}')
        b = 2.0 * zeta * math.sqrt(vessel.C44 * m44n)
        linear += b
        parts.append(('linear_fraction_of_critical', b, 'kg m^2/s', f'{zeta:g} of critical at wn = {wn:.4g} rad/s'))
    extra_warn = ()
    if 'ikeda_hull' in spec:
        q, fric, extra_warn = _ikeda_parts(vessel, spec['ikeda_hull'], source, base_dir)
        b44q += q
        linear += fric
        parts.append(('ikeda_eddy', q, 'N m s^2', f'Ikeda eddy making from {spec["ikeda_hull"]}'))
        parts.append(('ikeda_friction', fric, 'kg m^2/s', 'Kato friction (Ikeda), per table row'))
    if not b44q <= MAX_QUADRATIC:           # also NaN
        raise _fault(source, name, f'the quadratic parts add up to B44q = {b44q:g} N m s^2; at most '
                     f'{MAX_QUADRATIC:g} N m s^2 (SI): far beyond any vessel (check the units)')
    limit = TABLE_LIMITS['damping'][0]
    if not np.all(linear <= limit):
        raise _fault(source, name, f'the linear parts add up to {np.max(linear):g} kg m^2/s; at most {limit:g} '
                     'kg m^2/s (SI): far beyond any vessel (check the units)')
    table = dict(vessel.table)
    table['B44_visc'] = vessel.table['B44_visc'] + linear
    viscous = ViscousRollDamping(B44q=b44q, linear=linear, components=tuple(parts),
                                 source=str(spec.get('source', '')).strip())
    kept = tuple(w for w in vessel.warnings if 'damping matrix is indefinite' not in w)
    warn = kept + damping_warnings(where, vessel.omega, table['B44'] + table['B44_visc'], table['B46'],
                                   table['B66']) + extra_warn
    return dataclasses.replace(vessel, table=table, viscous=viscous, warnings=warn)


def _ikeda_parts(vessel, hull_name, source, base_dir):
    """(B44q of Ikeda's eddy making, friction per table row, warnings) from a hull file (SI).

    :func:`rollyaw_ros.strip.viscous.ikeda` gives both linearized at a roll amplitude phi_a: the eddy part
    is (4/3pi) rho w phi_a int d^4 C_R, the harmonic linearization of B44q = (rho/2) int d^4 C_R; the
    friction part does not depend on phi_a (Kato's C_f goes as 1/phi_a) and stays linear.
    """
    from ..core.damping import HARMONIC_FACTOR
    from ..strip.hull import HullError
    from ..strip.viscous import ikeda
    from .files import path_text, quote
    from .hull_file import load_hull
    if not isinstance(hull_name, str) or not hull_name.strip():
        raise _fault(source, 'viscous_roll_damping.ikeda_hull', f'expected a hull file name, got {quote(hull_name)}')
    path = Path(base_dir) / hull_name
    try:
        hull = load_hull(path)
        phi = 0.1
        _, parts = ikeda(hull, vessel.omega, vessel.rho, phi, vessel.zg)
    except (HullError, ValueError, OSError) as exc:
        raise _fault(source, 'viscous_roll_damping.ikeda_hull', f'{exc}') from None
    q = float(np.mean(parts['eddy'] / (HARMONIC_FACTOR * vessel.omega * phi)))
    warn = ()
    volume = hull.hydrostatics().volume
    if abs(volume / vessel.volume - 1.0) > 0.1:
        warn = (f'{source}: viscous_roll_damping.ikeda_hull {path_text(hull_name)}: the hull displaces '
                f'{volume:.4g} m^3, the vessel {vessel.volume:.4g} m^3 (differ by more than 10 %)',)
    return q, np.asarray(parts['friction'], float) * np.ones_like(vessel.omega), warn
