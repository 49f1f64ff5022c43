"""Imports of 3-D results to vessel files and the NetCDF export (issue 14).

- a Capytaine dataset written here by Capytaine itself (``capytaine.export_dataset``) goes through
  ``rollyaw import capytaine`` to the same RAO as the in-memory dataset, within 1e-9;
- a WAMIT file set written here from known dimensional coefficients with WAMIT's non-dimensionalization
  (coded below from the manual's table, independently of the reader) goes through ``rollyaw import wamit``
  to the RAO of those coefficients within 1e-9, from .3 and from .2;
- Capytaine's own WAMIT writer (its e^{-i omega t} to WAMIT's e^{+i omega t} conversion) read back equals
  our conversion of the same dataset;
- ``rollyaw coefficients --format netcdf`` is read by xarray with named dimensions, units and conventions.
"""
import math

import numpy as np
import pytest
from test_support import run_cli

from rollyaw_ros.bem.assemble import build_vessel, particulars_from_hull
from rollyaw_ros.bem.convention import MODES, from_capytaine
from rollyaw_ros.bem.solve import body_from_hull, solve
from rollyaw_ros.core.rao import compute_rao
from rollyaw_ros.io.hull_file import hull_from_dict
from rollyaw_ros.io.vessel_file import default_vessel, load_vessel
from rollyaw_ros.io.wamit import read_wamit

RHO, G = 1025.0, 9.81
MASS = {'kg': 2.0, 'r44': 3.5, 'r66': 11.0, 'i46': 1.0e5}


def rao_rel_diff(a, b):
    ra, rb = compute_rao(a.table_coefficients()), compute_rao(b.table_coefficients())
    out = 0.0
    for name in ('Z4', 'Z6', 'Z4c', 'Z6c'):
        x, y = getattr(ra, name), getattr(rb, name)
        out = max(out, float(np.max(np.abs(x - y) / np.abs(y))))
    return out


@pytest.fixture(scope='module')
def case():
    """A Capytaine dataset of a fore-aft asymmetric 40 m barge (so A46, B46, F6 are not zero)."""
    secs = [{'x': -20.0, 'offsets': [[4.0, -4.0], [4.0, 0.0]]}, {'x': 0.0, 'offsets': [[5.0, -5.0], [5.0, 0.0]]},
            {'x': 20.0, 'offsets': [[5.0, -3.0], [5.0, 0.0]]}]
    hull = hull_from_dict({'format': 'rollyaw_hull/1', 'sections': secs, 'mass_properties': MASS}, '<barge>')
    lcb = hull.hydrostatics().lcb
    body, _, _ = body_from_hull(hull, 2.5, lcb)
    ds, _ = solve(body, [0.5, 0.8, 1.1], RHO, G, progress=False)
    part = particulars_from_hull(hull, RHO, *MASS.values())
    vessel, _ = build_vessel(from_capytaine(ds), part, name='barge')
    return hull, ds, part, vessel


def test_capytaine_netcdf_written_by_capytaine_round_trips_to_the_same_rao(case, tmp_path):
    import capytaine as cpt
    hull, ds, part, vessel = case
    path = tmp_path / 'barge.nc'
    cpt.export_dataset(str(path), ds)                     # Capytaine's own writer, nothing of ours
    out = tmp_path / 'v.yaml'
    status, _, err = run_cli('import', 'capytaine', path, '--out', out, '--length', part.length, '--beam',
                             part.beam, '--draught', part.draught, '--mass', part.mass, '--kg', MASS['kg'],
                             '--gm', part.gm, '--r44', MASS['r44'], '--r66', MASS['r66'], '--i46', MASS['i46'])
    assert status == 0, err
    got = load_vessel(out)
    assert rao_rel_diff(got, vessel) < 1e-9
    assert got.I46 == MASS['i46'] and abs(got.table['A46']).max() > 0


def test_rollyaw_bem_dataset_out_imports_without_options(tmp_path):
    hull = tmp_path / 'b.yaml'
    hull.write_text('format: rollyaw_hull/1\nmass_properties: {kg: 2.0, r44: 3.5, r66: 11.0, i46: 0.0}\n'
                    'sections:\n  - {x: -15, offsets: [[4, -4], [4, 0]]}\n  - {x: 15, offsets: [[4, -4], [4, 0]]}\n')
    v1, v2, nc = tmp_path / 'v1.yaml', tmp_path / 'v2.yaml', tmp_path / 'd.nc'
    status, _, err = run_cli('bem', hull, '--omega', '0.6,1.0', '--panel-size', '4', '--no-progress', '--out', v1,
                             '--dataset-out', nc)
    assert status == 0, err
    status, _, err = run_cli('import', 'capytaine', nc, '--out', v2)
    assert status == 0, err
    assert rao_rel_diff(load_vessel(v2), load_vessel(v1)) < 1e-9
    # a stored particular given alone would be ignored: refused, nothing written
    status, out, err = run_cli('import', 'capytaine', nc, '--out', tmp_path / 'v3.yaml', '--length', '40')
    assert status == 2 and out == '' and '--length' in err and 'stores its particulars' in err, err
    assert not (tmp_path / 'v3.yaml').exists()


# ------------------------------------------------------------------------------------------------- WAMIT

# WAMIT manual, nondimensional quantities: exponent k of L for added mass / damping by mode pair, m for forces
K_ADDED = {(i, j): (3 if i <= 3 and j <= 3 else 5 if i >= 4 and j >= 4 else 4) for i in range(1, 7)
           for j in range(1, 7)}
M_FORCE = {1: 2, 2: 2, 3: 2, 4: 3, 5: 3, 6: 3}


def write_wamit_set(base, omega, added, damping, force, c44, ulen, rho, g, haskind=False):
    """WAMIT files from dimensional data: added[(i, j)], damping[(i, j)], force[i] arrays over omega."""
    one, exc = [], []
    for n, w in enumerate(omega):
        w = float(w)
        per = 2 * math.pi / w
        for (i, j), a in added.items():
            k = K_ADDED[(i, j)]
            one.append(f'{per!r}  {i}  {j}  {float(a[n] / (rho * ulen ** k))!r}  '
                       f'{float(damping[(i, j)][n] / (rho * ulen ** k * w))!r}')
        one.append(f'{per!r} 3 3 0.52 0.11')                                 # heave: read and ignored
        for i, f in force.items():
            x = complex(f[n] / (rho * g * ulen ** M_FORCE[i]))
            exc.append(f'{per!r}  90.0  {i}  {abs(x)!r}  {math.degrees(np.angle(x))!r}  {x.real!r}  {x.imag!r}')
        exc.append(f'{per!r}  0.0  4  1.0E+00  0.0  1.0D+00  0.0')           # head seas: ignored
    base.with_suffix('.1').write_text('-1.0 4 4 0.2\n0.0 4 4 0.1\n' + '\n'.join(one) + '\n')
    base.with_suffix('.2' if haskind else '.3').write_text('\n'.join(exc) + '\n')
    base.with_suffix('.hst').write_text(f'3 3 3.0\n4 4 {float(c44 / (rho * g * ulen ** 4))!r}\n5 5 1.0\n')


@pytest.mark.parametrize('haskind', [False, True])
def test_wamit_files_from_known_coefficients_round_trip_to_the_same_rao(tmp_path, haskind):
    v = default_vessel()
    rng = np.random.default_rng(14)
    w = v.omega
    added = {(4, 4): v.table['A44'], (4, 6): v.table['A46'], (6, 4): v.table['A46'], (6, 6): v.table['A66'],
             (2, 2): rng.uniform(1e6, 2e6, len(w)), (2, 4): rng.uniform(1e6, 2e6, len(w))}
    damping = {(4, 4): v.table['B44'], (4, 6): v.table['B46'], (6, 4): v.table['B46'], (6, 6): v.table['B66'],
               (2, 2): rng.uniform(1e5, 2e5, len(w)), (2, 4): rng.uniform(1e5, 2e5, len(w))}
    force = {2: rng.uniform(1e5, 1e6, len(w)) * np.exp(1j * rng.uniform(-3, 3, len(w))), 4: v.F4, 6: v.F6}
    ulen, rho, g = 7.5, 1025.0, 9.80665
    base = tmp_path / 'ship'
    write_wamit_set(base, w, added, damping, force, v.C44, ulen, rho, g, haskind=haskind)
    out = tmp_path / 'v.yaml'
    status, _, err = run_cli('import', 'wamit', base, '--excitation', '2' if haskind else '3', '--ulen', ulen,
                             '--rho', rho, '--g', g, '--out', out, '--length', v.length, '--beam', v.beam,
                             '--draught', v.draught, '--mass', v.mass, '--kg', v.zg + v.draught,
                             '--r44', math.sqrt(v.I44 / v.mass), '--r66', math.sqrt(v.I66 / v.mass), '--i46', v.I46)
    assert status == 0, err
    got = load_vessel(out)
    assert got.C44 == pytest.approx(v.C44, rel=1e-12)            # GM from the .hst C44
    assert rao_rel_diff(got, v) < 1e-9
    np.testing.assert_allclose(got.table['A44'], v.table['A44'], rtol=1e-12)


def test_capytaines_own_wamit_export_reads_back_to_our_conversion(case, tmp_path):
    from capytaine.io.wamit import export_wamit_1, export_wamit_3
    _, ds, _, _ = case
    export_wamit_1(ds, str(tmp_path / 'c.1'))
    export_wamit_3(ds, str(tmp_path / 'c.3'))
    got, _ = read_wamit(tmp_path / 'c.1', tmp_path / 'c.3', rho=RHO, g=G)
    want = from_capytaine(ds)
    np.testing.assert_allclose(got.omega, want.omega, rtol=1e-6)
    # Capytaine 3.0 writes the radiating dof in column I (we read I as the mode the load acts on); the
    # matrices are symmetric up to the mesh's reciprocity error, so compare their symmetric parts
    for p, i in enumerate(MODES):
        for q, _ in enumerate(MODES):
            for name in ('added_mass', 'damping'):
                g_, w_ = getattr(got, name), getattr(want, name)
                scale = np.sqrt(np.abs(w_[:, p, p] * w_[:, q, q]))
                sym_g, sym_w = g_[:, p, q] + g_[:, q, p], w_[:, p, q] + w_[:, q, p]
                assert np.max(np.abs(sym_g - sym_w) / scale) < 2e-5, (name, i)
        # Capytaine conjugates to WAMIT's e^{+i omega t} itself: the same complex loads as ours
        top = np.max(np.abs(want.excitation[:, p]))
        assert np.max(np.abs(got.excitation[:, p] - want.excitation[:, p])) < 1e-5 * top


def test_wamit_faults_are_one_line_errors(tmp_path):
    base = tmp_path / 'x'
    base.with_suffix('.1').write_text('10.0 4 4 abc 0.1\n')
    base.with_suffix('.3').write_text('10.0 90.0 4 1 0 1 0\n')
    status, _, err = run_cli('import', 'wamit', base, '--out', tmp_path / 'v.yaml')
    assert status == 2 and 'line 1' in err and 'Traceback' not in err


# ------------------------------------------------------------------------------------------------- NetCDF

def test_coefficients_netcdf_export_is_read_by_xarray(tmp_path):
    import json

    import xarray as xr
    out = tmp_path / 'c.nc'
    status, _, err = run_cli('coefficients', '--format', 'netcdf', '--out', out, '--omega', '0.3:1.2:0.05')
    assert status == 0, err
    status, text, _ = run_cli('coefficients', '--format', 'json', '--omega', '0.3:1.2:0.05')
    rows = json.loads(text)['rows']
    with xr.open_dataset(out) as ds:
        assert ds['added_mass'].dims == ('omega', 'mode', 'radiating_mode')
        assert ds['excitation_re'].dims == ('omega', 'mode')
        assert list(ds['mode'].values) == [4, 6]
        assert ds['omega'].attrs['units'] == 'rad s-1' and ds['added_mass'].attrs['units'] == 'kg m2'
        assert 'exp(+i omega t)' in ds.attrs['time_convention'] and 'towards +y' in ds.attrs['waves']
        np.testing.assert_allclose(ds['omega'].values, [r['omega_rad_per_s'] for r in rows])
        np.testing.assert_allclose(ds['added_mass'].sel(mode=4, radiating_mode=6).values,
                                   [r['A46_kg_m2'] for r in rows], rtol=1e-12)
        b44 = ds['radiation_damping'].sel(mode=4, radiating_mode=4) + ds['viscous_roll_damping']
        np.testing.assert_allclose(b44.values, [r['B44_kg_m2_per_s'] for r in rows], rtol=1e-12)
        f4 = ds['excitation_re'].sel(mode=4) + 1j * ds['excitation_im'].sel(mode=4)
        np.testing.assert_allclose(np.abs(f4.values), [r['F4_abs_N_m_per_m'] for r in rows], rtol=1e-12)
    status, _, err = run_cli('coefficients', '--format', 'netcdf')
    assert status == 2 and '--out' in err


def test_plot_coefficients_of_two_vessels(tmp_path):
    out = tmp_path / 'c.png'
    status, text, err = run_cli('plot', 'coefficients', '--vessel', 'baghfalaki2012_150m.yaml', '--vessel',
                                'baghfalaki2012_150m.yaml', '--label', 'a', '--label', 'b', '--out', out)
    assert status == 0, err
    assert out.stat().st_size > 10_000 and out.read_bytes()[:4] == b'\x89PNG'
    status, _, err = run_cli('plot', 'coefficients', '--vessel', 'baghfalaki2012_150m.yaml', '--label', 'a',
                             '--label', 'b', '--out', out)
    assert status == 2 and '--label' in err
