"""The one place where Capytaine's conventions become this project's (issue 14): :func:`from_capytaine`.

This project (SPEC sections 1-2, ``docs/bem.md``): x forward, y to port, z up, origin at the still-water
level; time factor e^{+i omega t}, a complex amplitude X meaning x(t) = Re(X e^{i omega t}); the equation
of motion of the paper's Eq. (1), [-omega^2 (M + A) + i omega B + C] X = D F; roll (4) about the x axis
through the waterline centre (y = z = 0), yaw (6) about the vertical axis at x = x_ref; beam seas are waves
travelling towards +y (from starboard to port), elevation Re(e^{i(omega t - K y)}), and an exciting load
is per metre of wave amplitude with its phase against the elevation at the origin.

Capytaine (3.0): the same right-handed axes with z up and z = 0 the free surface, but the time factor
e^{-i omega t} (x(t) = Re(X e^{-i omega t})); its incident wave of direction beta travels towards
(cos beta, sin beta) with elevation Re(e^{i(k(x cos beta + y sin beta) - omega t)}), unit amplitude and
phase 0 at the origin; its rotation dofs turn about ``rotation_center``; ``added_mass`` and
``radiation_damping`` are indexed (radiating_dof, influenced_dof), the force on the influenced dof being
omega^2 A + i omega B per unit (e^{-i omega t}) displacement of the radiating one.

Hence, in :func:`from_capytaine`:

1. beam seas are Capytaine's beta = pi/2 (the same physical wave: Re(e^{i(ky - omega t)}) equals
   Re(e^{i(omega t - ky)})), required; the relative heading beta of the ship underway (docs/underway.md: the
   direction the waves travel to, from +x towards +y) IS Capytaine's wave direction, so other directions in
   [0, pi] become the heading table (``headings``, ``excitation_h``); Capytaine's incident wave has phase 0 at
   its origin while this project's loads refer to the yaw axis (x_ref, 0, 0) of the dataset's frame, so each
   heading's load is multiplied by e^{+i K x_ref cos(beta)} after the conjugation (K the dataset's wave number,
   omega^2 / g in deep water); directions in (pi, 2 pi) (waves from port) are ignored, the mirror of the
   starboard ones;
2. complex amplitudes are complex conjugated (e^{-i omega t} -> e^{+i omega t}); the real A and B are the
   same physical coefficients (force = -A x'' - B x' in either convention) and are not changed;
3. A_jk (this project: load in mode j from motion k) = Capytaine added_mass[radiating=k, influenced=j];
4. the modes Sway, Roll, Yaw are moved to this project's axes when Capytaine's rotation centre c is
   elsewhere: a rotation theta about the x axis through c moves the body as a rotation about the x axis
   through the origin plus a sway theta c_z (and a heave -theta c_y, zero for a hull symmetric about
   y = 0); a yaw about the vertical through c is a yaw about the vertical through x_ref plus a sway
   -theta (c_x - x_ref). So the target amplitudes are q' = S q with S = [[1, c_z, -(c_x - x_ref)], [0, 1, 0],
   [0, 0, 1]] (sway, roll, yaw), the loads (same power) F' = T F with T = S^-T, and A' = T A T^T,
   B' = T B T^T.

The inverse, :func:`to_capytaine_arrays`, exists only to test the round trip.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..core.errors import InputError
from ..core.hydro_coefficients import MODES, HydroCoefficients

if TYPE_CHECKING:
    import xarray

CAPYTAINE_DOFS = {2: 'Sway', 4: 'Roll', 6: 'Yaw'}
BEAM_SEAS_CAPYTAINE_RAD = np.pi / 2
FREQUENCY_DIMS = ('omega', 'freq', 'period', 'wavelength', 'wavenumber')


class ConventionError(InputError):
    """A dataset that cannot be expressed in this project's conventions (missing dof, direction, ...)."""


def _scalar(ds, name, default=None):
    if name not in ds.coords and name not in ds:
        if default is None:
            raise ConventionError(f'the dataset has no {name!r}')
        return default
    values = np.unique(np.asarray(ds[name].values, dtype=float).ravel())
    if len(values) != 1:
        raise ConventionError(f'the dataset has {len(values)} values of {name!r} ({values}); select one '
                              '(this project needs one water depth, density and gravity)')
    return float(values[0])


def _frequency_dim(da):
    dims = [d for d in da.dims if d in FREQUENCY_DIMS]
    if len(dims) != 1:
        raise ConventionError(f'expected one frequency dimension among {FREQUENCY_DIMS}, found {da.dims}')
    return dims[0]


def _squeeze(da, keep):
    for d in da.dims:
        if d not in keep:
            if da.sizes[d] != 1:
                raise ConventionError(f'the dataset varies along {d!r} ({da.sizes[d]} values); select one')
            da = da.isel({d: 0})
    return da.transpose(*keep)


def _dof_index(values):
    names = [str(v) for v in np.asarray(values).ravel()]
    return {name: i for i, name in enumerate(names)}


def _transform(center, x_ref, present):
    """T = S^-T (3 x 3, module docstring): row j gives the load on target mode j as a combination of the
    loads on the source modes; ``present``: which of Sway, Roll, Yaw the dataset has.
    """
    cx, cy, cz = center
    t = np.eye(3)
    # source roll = target roll + c_z * sway  =>  load on target roll = load on source roll - c_z * sway load
    t[1, 0] = -cz
    # source yaw = target yaw - (c_x - x_ref) * sway => load on target yaw = source yaw + (c_x - x_ref) sway
    t[2, 0] = cx - x_ref
    if abs(cy) > 1e-9 * (1.0 + abs(cx) + abs(cz)):
        raise ConventionError(f'rotation centre y = {cy:g} m: roll and yaw must turn about axes in the '
                              'centre plane y = 0')
    needs_sway = (abs(t[1, 0]) > 0 and present[1]) or (abs(t[2, 0]) > 0 and present[2])
    if needs_sway and not present[0]:
        raise ConventionError(f'rotation centre ({cx:g}, {cy:g}, {cz:g}) m: moving roll to the waterline '
                              f'axis and yaw to x = {x_ref:g} m needs the Sway dof, which the dataset lacks')
    return t


def from_capytaine(ds: xarray.Dataset, x_ref: float | None = None) -> HydroCoefficients:
    """Sway/roll/yaw coefficients of a Capytaine dataset in this project's conventions (module docstring).

    Parameters
    ----------
    ds : xarray.Dataset
        As Capytaine's ``assemble_dataset``/``fill_dataset`` returns it (complex values merged), with dofs named
        Sway, Roll, Yaw (Roll and Yaw required) and the beam-sea direction pi/2 among its wave directions.
    x_ref : float or None
        x of the yaw axis wanted, m; default: the x of the dataset's rotation centre.

    Returns
    -------
    HydroCoefficients
        :class:`~rollyaw_ros.core.hydro_coefficients.HydroCoefficients`, SI.

    Raises
    ------
    ConventionError
        For a dataset that is not a Capytaine radiation and diffraction dataset with Roll, Yaw and beam seas, that
        varies along another dimension, or whose rotation centre cannot be moved to the project's axes.
    """
    if 'added_mass' not in ds or 'radiation_damping' not in ds:
        raise ConventionError('the dataset has no added_mass / radiation_damping (not a radiation dataset)')
    for name in ('radiating_dof', 'influenced_dof'):
        if name not in ds.coords:
            raise ConventionError(f'the dataset has no {name!r} coordinate (not a Capytaine dataset)')
    fdim = _frequency_dim(ds['added_mass'])
    omega = np.asarray(ds['omega'].values, float).ravel() if 'omega' in ds.coords else None
    if omega is None or omega.shape != (ds.sizes[fdim],):
        raise ConventionError('the dataset has no omega coordinate along its frequency dimension')
    order = np.argsort(omega)
    rad = _dof_index(ds['radiating_dof'].values)
    inf = _dof_index(ds['influenced_dof'].values)
    present = [CAPYTAINE_DOFS[m] in rad and CAPYTAINE_DOFS[m] in inf for m in MODES]
    if not (present[1] and present[2]):
        raise ConventionError(f'the dataset needs the dofs Roll and Yaw (found {", ".join(rad)})')
    nf = len(omega)
    a = np.full((nf, 3, 3), np.nan)
    b = np.full((nf, 3, 3), np.nan)
    am = _squeeze(ds['added_mass'], (fdim, 'radiating_dof', 'influenced_dof')).values
    bm = _squeeze(ds['radiation_damping'], (fdim, 'radiating_dof', 'influenced_dof')).values
    for j, mj in enumerate(MODES):
        for k, mk in enumerate(MODES):
            if present[j] and present[k]:
                a[:, j, k] = am[:, rad[CAPYTAINE_DOFS[mk]], inf[CAPYTAINE_DOFS[mj]]]
                b[:, j, k] = bm[:, rad[CAPYTAINE_DOFS[mk]], inf[CAPYTAINE_DOFS[mj]]]
    loads = {}
    by_heading = {}
    for name in ('Froude_Krylov_force', 'diffraction_force'):
        if name not in ds:
            raise ConventionError(f'the dataset has no {name} (solve the diffraction problem too)')
        da = ds[name]
        beta = np.asarray(da['wave_direction'].values, float).ravel()
        hit = np.flatnonzero(np.abs(np.angle(np.exp(1j * (beta - BEAM_SEAS_CAPYTAINE_RAD)))) < 1e-6)
        if not len(hit):
            raise ConventionError(f'the dataset has no beam-sea wave direction pi/2 rad (waves towards +y); '
                                  f'it has {", ".join(f"{v:.4g}" for v in beta)} rad')
        dof = _dof_index(da['influenced_dof'].values)

        def converted(one):
            vals = _squeeze(one, (fdim, 'influenced_dof')).values
            f = np.full((nf, 3), np.nan + 0j)
            for j, mj in enumerate(MODES):
                if CAPYTAINE_DOFS[mj] in dof:
                    f[:, j] = np.conj(vals[:, dof[CAPYTAINE_DOFS[mj]]])        # e^{-i w t} -> e^{+i w t}
            return f
        loads[name] = converted(da.isel(wave_direction=int(hit[0])) if 'wave_direction' in da.dims else da)
        if 'wave_direction' in da.dims:
            wrapped = np.mod(beta, 2 * np.pi)
            wrapped = np.where(np.abs(wrapped - 2 * np.pi) < 1e-9, 0.0, wrapped)
            for i in np.flatnonzero(wrapped <= np.pi + 1e-9):
                key = round(float(min(wrapped[i], np.pi)), 12)
                by_heading.setdefault(key, {})[name] = converted(da.isel(wave_direction=int(i)))
    center = np.zeros(3)
    if 'rotation_center' in ds:
        center = np.asarray(ds['rotation_center'].values, float).reshape(-1, 3)[0]
    xr_ = float(center[0]) if x_ref is None else float(x_ref)
    t = _transform(center, xr_, present)
    tz = np.where(np.isnan(a), 0.0, a)
    a2 = np.einsum('jk,fkl,ml->fjm', t, tz, t)
    b2 = np.einsum('jk,fkl,ml->fjm', t, np.where(np.isnan(b), 0.0, b), t)
    fk = np.einsum('jk,fk->fj', t, np.where(np.isnan(loads['Froude_Krylov_force']), 0, loads['Froude_Krylov_force']))
    dif = np.einsum('jk,fk->fj', t, np.where(np.isnan(loads['diffraction_force']), 0, loads['diffraction_force']))
    missing = [j for j in range(3) if not present[j]]
    for j in missing:
        a2[:, j, :] = a2[:, :, j] = np.nan
        b2[:, j, :] = b2[:, :, j] = np.nan
        fk[:, j] = dif[:, j] = np.nan
    headings, exc_h = _headings(ds, by_heading, omega, t, xr_, missing)
    return HydroCoefficients(
        omega=omega[order], added_mass=a2[order], damping=b2[order], froude_krylov=fk[order],
        diffraction=dif[order], rho=_scalar(ds, 'rho'), g=_scalar(ds, 'g'),
        water_depth=_scalar(ds, 'water_depth', np.inf), x_ref=xr_,
        info={'rotation_center_m': tuple(float(c) for c in center), 'frequency_dim': fdim,
              'dofs': tuple(CAPYTAINE_DOFS[m] for m, p in zip(MODES, present) if p)},
        headings=headings, excitation_h=None if exc_h is None else exc_h[order])


def _wavenumber(ds, omega):
    """The dataset's wave numbers along its frequency dimension (rad/m), else the deep-water omega^2 / g."""
    if 'wavenumber' in ds.coords:
        k = np.asarray(ds['wavenumber'].values, float).ravel()
        if k.shape == omega.shape and np.all(np.isfinite(k)):
            return k
    return omega ** 2 / _scalar(ds, 'g')


def _headings(ds, by_heading, omega, t, x_ref, missing):
    """(headings rad, loads (F, H, 3)) of the dataset's wave directions in [0, pi] other than only beam seas,
    phase moved to the yaw axis and modes transformed like the beam-sea loads; (None, None) with fewer than 2.
    """
    from ..core.encounter import clean_cos_sin
    if len(by_heading) < 2:
        return None, None
    heads = np.array(sorted(by_heading))
    k = _wavenumber(ds, omega)
    out = np.empty((omega.size, heads.size, 3), complex)
    for h, b in enumerate(heads):
        parts = by_heading[float(b)]
        total = sum(np.where(np.isnan(parts[name]), 0, parts[name]) for name in ('Froude_Krylov_force',
                                                                                  'diffraction_force'))
        c, _ = clean_cos_sin(b)
        shift = np.exp(1j * k * x_ref * c) if c != 0.0 else 1.0
        out[:, h, :] = np.einsum('jk,fk->fj', t, total) * (shift[:, None] if np.ndim(shift) else shift)
    for j in missing:
        out[:, :, j] = np.nan
    return heads, out


def to_capytaine_arrays(coef: HydroCoefficients) -> dict[str, np.ndarray]:
    """The inverse of :func:`from_capytaine` for a rotation centre at (x_ref, 0, 0), for tests of the round trip.

    Parameters
    ----------
    coef : HydroCoefficients
        3-D coefficients, SI.

    Returns
    -------
    dict
        Capytaine-convention arrays {'added_mass': (F, rad, inf), 'radiation_damping', 'Froude_Krylov_force':
        (F, inf), 'diffraction_force'} in the dof order Sway, Roll, Yaw, SI.
    """
    return {'added_mass': np.swapaxes(coef.added_mass, 1, 2), 'radiation_damping': np.swapaxes(coef.damping, 1, 2),
            'Froude_Krylov_force': np.conj(coef.froude_krylov), 'diffraction_force': np.conj(coef.diffraction)}
