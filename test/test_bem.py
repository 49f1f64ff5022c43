"""3-D panel method (issue 14): Capytaine's conventions converted by bem.convention.from_capytaine, tested
on the long-wave limits (Froude-Krylov sway force and roll moment, sign of A24), the Froude-Krylov loads
recomputed in this project's convention, Haskind's relation with this project's incident potential,
reciprocity, the move of the rotation centre, and the small ``rollyaw bem`` case (coarse mesh, two
frequencies) that runs here in seconds.
"""
import numpy as np
import pytest
from test_support import ROOT, run_cli

from rollyaw_ros.bem.assemble import build_vessel, particulars_from_hull
from rollyaw_ros.bem.convention import ConventionError, from_capytaine
from rollyaw_ros.bem.mesh import hull_half_mesh
from rollyaw_ros.bem.solve import body_from_hull, solve
from rollyaw_ros.io.hull_file import hull_from_dict, load_hull
from rollyaw_ros.io.vessel_file import load_vessel
from rollyaw_ros.strip.integrate import integrate

RHO, G = 1025.0, 9.81
L, B, T = 40.0, 10.0, 5.0
W = np.array([0.1, 1.0])          # a long wave (K T = 0.005) and one of about 1.5 L


def box(length=L, beam=B, draught=T, n=2):
    secs = [{'x': float(x), 'offsets': [[beam / 2, -draught], [beam / 2, 0.0]]}
            for x in np.linspace(-length / 2, length / 2, n)]
    return hull_from_dict({'format': 'rollyaw_hull/1', 'sections': secs,
                           'mass_properties': {'kg': 2.5, 'r44': 3.5, 'r66': 11.0, 'i46': 0.0}}, '<box>')


@pytest.fixture(scope='module')
def small():
    """The small BEM case: a 40 x 10 x 5 m box, 1.25 m panels (with symmetry), two frequencies."""
    hull = box()
    body, shift, sym = body_from_hull(hull, 1.25, 0.0)
    ds, results = solve(body, W, RHO, G, progress=False, keep_details=True)
    return hull, body, ds, results


def test_the_mesh_closes_the_box_and_keeps_its_volume_and_area():
    m = hull_half_mesh(box(), 2.5)
    assert m.fore_aft
    assert m.volume() == pytest.approx(L * B * T, rel=1e-12)
    _, n, a = m.face_geometry()
    assert 4 * a.sum() == pytest.approx(L * B + 2 * L * T + 2 * B * T, rel=1e-12)
    w = load_hull(ROOT / 'config' / 'hulls' / 'wigley_150x20x10.yaml')
    vols = [hull_half_mesh(w, h).volume() for h in (5.0, 2.5, 1.25)]
    exact = 4.0 / 9.0 * 150 * 20 * 10
    assert abs(vols[2] / exact - 1) < abs(vols[1] / exact - 1) < abs(vols[0] / exact - 1) < 0.03


def test_froude_krylov_loads_tend_to_the_hydrostatic_long_wave_limits(small):
    hull, _, ds, _ = small
    c = from_capytaine(ds)
    hs = hull.hydrostatics()
    k = W[0] ** 2 / G
    # e^{+i omega t}, waves towards +y: F2_FK -> i rho g K V, F4_FK -> -i rho g K (I_T + V z_B)
    f2 = c.froude_krylov[0, c.mode(2)]
    f4 = c.froude_krylov[0, c.mode(4)]
    want2 = 1j * RHO * G * k * hs.volume
    want4 = -1j * RHO * G * k * (hs.it + hs.volume * hs.zb)
    assert abs(f2 - want2) < 0.01 * abs(want2)
    # I_T + V z_B = 3333 - 5000 m^4 cancels: the 1-2 % error of the panel-centre quadrature of y^2 on
    # the 1.25 m bottom panels becomes 5 % of the difference (the 2-D exact value is 17083 N m per m)
    assert abs(f4 - want4) < 0.06 * abs(want4)
    assert f4.imag > 0            # I_T + V z_B < 0 for this box (BM < |z_B|): the phase is +90 deg
    assert abs(f4.real) < 1e-6 * abs(f4) and abs(f2.real) < 1e-6 * abs(f2)
    # the strip theory of the same box has the same long-wave loads, sign and phase
    s = integrate(hull, W, RHO, G, x_ref=0.0, n_panels=32)
    fk4 = np.trapezoid(np.stack([sec.fk4 for sec in s.sections]), s.x, axis=0)
    assert abs(fk4[0] - f4) < 0.06 * abs(f4)        # the same 5 % of the panel quadrature


def test_froude_krylov_recomputed_in_this_projects_convention(small):
    """The conversion (conjugate, beta = pi/2) equals i omega rho int phi0 n_j dS with this project's
    incident potential phi0 = (i g / omega) e^{Kz} e^{-iKy} (elevation e^{i(omega t - K y)}).
    """
    _, body, ds, _ = small
    c = from_capytaine(ds)
    mesh = body.mesh
    x, y, z = mesh.faces_centers.T
    nx, ny, nz = mesh.faces_normals.T
    area = mesh.faces_areas
    n_modes = {2: ny, 4: y * nz - z * ny, 6: x * ny - y * nx}
    for i, w in enumerate(W):
        k = w ** 2 / G
        phi0 = 1j * G / w * np.exp(k * z) * np.exp(-1j * k * y)
        for mode, nj in n_modes.items():
            fk = 1j * w * RHO * np.sum(phi0 * nj * area)
            scale = abs(c.froude_krylov[i, c.mode(2 if mode == 2 else 4)]) * (1 if mode != 6 else L)
            assert abs(fk - c.froude_krylov[i, c.mode(mode)]) < 1e-6 * scale, (w, mode)


def test_haskind_loads_from_the_converted_radiation_potentials(small):
    """F_j = F_FK,j - i omega rho int phi_j dphi0/dn dS (this project's convention, phi_j per unit velocity:
    conj(Capytaine's per unit displacement) / (i omega)) equals the converted direct diffraction loads.
    """
    _, body, ds, results = small
    c = from_capytaine(ds)
    mesh = body.mesh
    x, y, z = mesh.faces_centers.T
    nz, ny = mesh.faces_normals[:, 2], mesh.faces_normals[:, 1]
    area = mesh.faces_areas
    rad = {(float(r.omega), r.radiating_dof): r for r in results if hasattr(r, 'radiating_dof')}
    for i, w in enumerate(W):
        if w < 0.5:
            continue              # long waves: the diffraction part is too small to judge a relative error
        k = w ** 2 / G
        phi0 = 1j * G / w * np.exp(k * z) * np.exp(-1j * k * y)
        dphi0_dn = phi0 * k * (nz - 1j * ny)
        for mode, dof in ((2, 'Sway'), (4, 'Roll')):
            pot = rad[(float(w), dof)].potential[body.hull_mask]
            phi_j = np.conj(pot) / (1j * w)
            haskind = c.froude_krylov[i, c.mode(mode)] - 1j * w * RHO * np.sum(phi_j * dphi0_dn * area)
            direct = c.excitation[i, c.mode(mode)]
            assert abs(haskind - direct) < 0.03 * abs(direct), (w, mode, haskind, direct)


def test_sign_and_size_of_a24_and_the_2d_limit(small):
    hull, _, ds, _ = small
    c = from_capytaine(ds)
    s = integrate(hull, W, RHO, G, x_ref=0.0, n_panels=32)
    a24 = np.trapezoid(np.stack([sec.a24 for sec in s.sections]), s.x, axis=0)
    bem24 = c.added_mass[:, c.mode(2), c.mode(4)]
    # rolling about the waterline moves the submerged box to port (+y) for a positive roll: A24 > 0
    assert np.all(bem24 > 0) and np.all(a24 > 0)
    assert 0.6 < bem24[0] / a24[0] < 1.1          # 3-D end effects of a 40 m box reduce it
    # reciprocity A24 = A42, B24 = B42 of the converted matrices: what is left is the error of the coarse
    # mesh (the indirect method does not impose it): 1.7 % for A, 3.6 % for B at 1 rad/s (B ~ 0 at 0.1)
    for m, tol in ((c.added_mass, 0.025), (c.damping[1:], 0.045)):
        scale = np.sqrt(np.abs(m[:, 0, 0] * m[:, 1, 1]))
        assert np.max(np.abs(m[:, 0, 1] - m[:, 1, 0]) / scale) < tol


def test_reciprocity_and_coupling_of_an_asymmetric_hull():
    hull = load_hull(ROOT / 'config' / 'hulls' / 'lewis_asymmetric_150m.yaml')
    body, _, sym = body_from_hull(hull, 6.0, hull.hydrostatics().lcb)
    assert sym == 'port-starboard'
    ds, _ = solve(body, [0.5, 0.9], RHO, G, progress=False)
    c = from_capytaine(ds)
    r, y = c.mode(4), c.mode(6)
    for m in (c.added_mass, c.damping):
        scale = np.sqrt(m[:, r, r] * m[:, y, y])
        assert np.all(np.abs(m[:, r, y]) > 0.02 * scale)                        # real coupling
        assert np.max(np.abs(m[:, r, y] - m[:, y, r]) / scale) < 0.01            # A46 = A64
    assert np.all(np.abs(c.excitation[:, y]) > 0)


def test_moving_the_rotation_centre_is_exact(small):
    """Capytaine solved about (5, 0, -2); converted to the waterline roll axis and x_ref = 0 it equals the
    solution about the origin (the BEM is linear in the body condition).
    """
    import capytaine as cpt
    hull, body0, ds0, _ = small
    body, _, _ = body_from_hull(hull, 1.25, 0.0)
    moved = cpt.FloatingBody(mesh=body.mesh, lid_mesh=body.lid_mesh,
                             dofs=cpt.rigid_body_dofs(only=['Sway', 'Roll', 'Yaw'], rotation_center=(5.0, 0.0, -2.0)))
    ds, _ = solve(moved, W, RHO, G, progress=False)
    a, b = from_capytaine(ds, x_ref=0.0), from_capytaine(ds0)
    for name in ('added_mass', 'damping', 'froude_krylov', 'diffraction'):
        x, y = getattr(a, name), getattr(b, name)
        assert np.max(np.abs(x - y)) < 1e-6 * np.max(np.abs(y)), name
    without_sway = ds.sel(radiating_dof=['Roll', 'Yaw'], influenced_dof=['Roll', 'Yaw'])
    with pytest.raises(ConventionError, match='needs the Sway dof'):
        from_capytaine(without_sway, x_ref=0.0)


def test_only_beam_seas_are_accepted(small):
    ds = small[2].assign_coords(wave_direction=[0.0])
    with pytest.raises(ConventionError, match='beam-sea'):
        from_capytaine(ds)


def test_rollyaw_bem_on_a_hull_file_writes_a_vessel(tmp_path):
    hull = tmp_path / 'box.yaml'
    hull.write_text('format: rollyaw_hull/1\nmass_properties: {kg: 2.5, r44: 3.5, r66: 11.0, i46: 0.0}\n'
                    'sections:\n  - {x: -20, offsets: [[5, -5], [5, 0]]}\n  - {x: 20, offsets: [[5, -5], [5, 0]]}\n')
    out = tmp_path / 'v.yaml'
    status, text, err = run_cli('bem', hull, '--omega', '0.6,1.0', '--panel-size', '2.5', '--no-progress',
                                '--out', out, '--format', 'json')
    assert status == 0, err
    v = load_vessel(out)
    assert 'Capytaine' in v.provenance and 'lid' in v.provenance
    part = particulars_from_hull(box(), RHO, 2.5, 3.5, 11.0, 0.0)
    assert v.gm == pytest.approx(part.gm) and v.I44 == pytest.approx(part.I44)
    status, _, err = run_cli('rao', '--vessel', out)
    assert status == 0, err
    status, _, err = run_cli('bem', hull, '--omega', '0.6,1.0', '--mesh', hull, '--out', out)
    assert status == 2 and 'one of them' in err


def test_build_vessel_keeps_the_table(small):
    hull, _, ds, _ = small
    c = from_capytaine(ds)
    v, notes = build_vessel(c, particulars_from_hull(hull, RHO, 2.5, 3.5, 11.0, 0.0), name='box')
    assert np.allclose(v.table['A44'], c.added_mass[:, 1, 1]) and np.allclose(v.F4, c.excitation[:, 1])
    assert v.C44 == pytest.approx(RHO * L * B * T * G * (T / 2 + B * B / (12 * T) - 2.5))


def _write_gdf(path, half):
    """The port half mesh as a WAMIT GDF file with ISY = 1 (mirror in y = 0), triangles as degenerate quads."""
    lines = ['box from rollyaw_ros.bem.mesh', '1.0 9.81', '0 1', str(half.n_faces)]
    for f in half.faces:
        for i in (list(f) + [f[-1]])[:4]:
            lines.append(' '.join(repr(float(c)) for c in half.vertices[i]))
    path.write_text('\n'.join(lines) + '\n')


def test_rollyaw_bem_on_a_mesh_file_matches_the_hull_file(tmp_path):
    hull_file = tmp_path / 'box.yaml'
    hull_file.write_text('format: rollyaw_hull/1\nsections:\n  - {x: -20, offsets: [[5, -5], [5, 0]]}\n'
                         '  - {x: 20, offsets: [[5, -5], [5, 0]]}\n')
    half = hull_half_mesh(load_hull(hull_file), 2.5, use_fore_aft_symmetry=False)
    gdf = tmp_path / 'box.gdf'
    _write_gdf(gdf, half)
    common = ['--omega', '0.6,1.0', '--kg', '2.5', '--r44', '3.5', '--r66', '11', '--i46', '0', '--no-progress',
              '--x-ref', '0']
    status, _, err = run_cli('bem', hull_file, '--panel-size', '2.5', '--out', tmp_path / 'a.yaml', *common)
    assert status == 0, err
    status, text, err = run_cli('bem', '--mesh', gdf, '--panel-size', '2.5', '--out', tmp_path / 'b.yaml',
                                '--format', 'json', *common)
    assert status == 0, err
    import json
    assert 'port-starboard' in json.loads(text)['meta']['symmetry']
    a, b = load_vessel(tmp_path / 'a.yaml'), load_vessel(tmp_path / 'b.yaml')
    assert b.gm == pytest.approx(a.gm, rel=1e-9) and b.mass == pytest.approx(a.mass, rel=1e-9)
    for name in ('A44', 'A66', 'B44', 'B66'):
        np.testing.assert_allclose(b.table[name], a.table[name], rtol=0.02, err_msg=name)
    np.testing.assert_allclose(np.abs(b.F4), np.abs(a.F4), rtol=0.02)
    # an STL (through meshio): the whole hull, triangles, no symmetry
    import meshio
    tris = []
    for f in half.faces:
        tris.append([f[0], f[1], f[2]])
        if len(f) == 4:
            tris.append([f[0], f[2], f[3]])
    v = half.vertices
    mirrored = v * np.array([1.0, -1.0, 1.0])
    cells = np.array(tris + [[t[0] + len(v), t[2] + len(v), t[1] + len(v)] for t in tris])
    stl = tmp_path / 'box.stl'
    meshio.write(stl, meshio.Mesh(np.concatenate([v, mirrored]), [('triangle', cells)]), binary=True)
    status, _, err = run_cli('bem', '--mesh', stl, '--out', tmp_path / 'c.yaml', *common)
    assert status == 0, err
    c = load_vessel(tmp_path / 'c.yaml')
    np.testing.assert_allclose(c.table['A44'], a.table['A44'], rtol=0.03)
    status, _, err = run_cli('bem', '--mesh', tmp_path / 'missing.gdf', '--out', tmp_path / 'd.yaml', *common)
    assert status == 2 and 'Traceback' not in err


def test_finite_depth_tends_to_deep_water_and_shallow_water_differs(small):
    hull, body, ds_deep, _ = small
    deep = from_capytaine(ds_deep)
    far, _ = solve(body, W[1:], RHO, G, water_depth=400.0, progress=False)
    near, _ = solve(body, W[1:], RHO, G, water_depth=7.5, progress=False)
    far, near = from_capytaine(far), from_capytaine(near)
    assert far.water_depth == 400.0
    np.testing.assert_allclose(far.added_mass[0, 1, 1], deep.added_mass[1, 1, 1], rtol=1e-3)
    np.testing.assert_allclose(abs(far.excitation[0, 1]), abs(deep.excitation[1, 1]), rtol=1e-3)
    # 2.5 m under the keel: depth matters (the coefficients change by far more than the mesh error)
    for name in ('added_mass', 'damping'):
        x, y = getattr(near, name)[0], getattr(deep, name)[1]
        assert abs(x[1, 1] / y[1, 1] - 1) > 0.05 and np.all(np.isfinite(x)), name
    assert near.damping[0, 0, 0] > 0 and near.damping[0, 1, 1] > 0


def test_the_progress_bar_goes_to_stderr_not_into_the_table(tmp_path):
    import json
    hull = tmp_path / 'box.yaml'
    hull.write_text('format: rollyaw_hull/1\nmass_properties: {kg: 2.5, r44: 3.5, r66: 11.0, i46: 0.0}\n'
                    'sections:\n  - {x: -20, offsets: [[5, -5], [5, 0]]}\n  - {x: 20, offsets: [[5, -5], [5, 0]]}\n')
    import contextlib
    import io

    from rollyaw_ros.cli import main
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        import rich.console
        old = rich.console.Console.is_terminal
        rich.console.Console.is_terminal = property(lambda self: True)     # as on a terminal
        try:
            status = main(['bem', str(hull), '--omega', '0.6,1.0', '--panel-size', '5', '--out',
                           str(tmp_path / 'v.yaml'), '--format', 'json'])
        finally:
            rich.console.Console.is_terminal = old
    assert status == 0
    assert len(json.loads(out.getvalue())['rows']) == 2
    assert 'BEM' in err.getvalue() and '2/2' in err.getvalue()


def test_a_tiny_panel_size_on_a_mesh_file_is_refused_before_the_lid_is_built(tmp_path):
    # Before: the interior lid of 1e6 panels was generated before the budget check (9.5 GB, > 2 min).
    hull_file = tmp_path / 'box.yaml'
    hull_file.write_text('format: rollyaw_hull/1\nsections:\n  - {x: -20, offsets: [[5, -5], [5, 0]]}\n'
                         '  - {x: 20, offsets: [[5, -5], [5, 0]]}\n')
    gdf = tmp_path / 'box.gdf'
    _write_gdf(gdf, hull_half_mesh(load_hull(hull_file), 2.5, use_fore_aft_symmetry=False))
    status, _, err = run_cli('bem', '--mesh', gdf, '--panel-size', '0.02', '--omega', '0.6,1.0', '--kg', '2.5',
                             '--r44', '3.5', '--r66', '11', '--i46', '0', '--no-progress', '--x-ref', '0',
                             '--out', tmp_path / 'o.yaml')
    assert status == 2 and 'budget' in err and 'panels' in err and 'Traceback' not in err
    assert not (tmp_path / 'o.yaml').exists()
