"""Vessel file loading, validation, unit conversion and interpolation policy."""
import shutil
import warnings

import numpy as np
import pytest
import yaml
from test_support import ROOT, run_cli

from rollyaw_ros.core.vessel import OutOfRangeError, VesselError
from rollyaw_ros.io.vessel_file import load_vessel, resolve_vessel_path, write_vessel

VESSELS = ROOT / 'config' / 'vessels'


def test_default_vessel_in_si(vessel, paper_tables):
    assert vessel.mass == pytest.approx(19_190e3)
    assert vessel.C44 == pytest.approx(19_190e3 * 9.81 * 4.0)          # Eq. (9): 753,016 kN m/rad
    assert vessel.I44 == pytest.approx(9.048e8) and vessel.I66 == pytest.approx(3.504e10)
    assert vessel.I46 == pytest.approx(6.46e7)
    assert vessel.volume == pytest.approx(19_190 / 1.025)
    t1 = paper_tables['table1']
    coef = vessel.table_coefficients()
    for name in ('A44', 'A46', 'A66', 'B44', 'B46', 'B66'):
        np.testing.assert_allclose(getattr(coef, name), t1[name] * 1e3, rtol=1e-12)  # t -> kg
    assert coef.A46[0] == pytest.approx(-10_698_750e3)  # the corrected misprint of Table 1
    # The paper prints only f4 = F4/m44, f6 = F6/m66 (Table 3 Case C): F = f m at each row.
    assert coef.F4[0] == pytest.approx(0.01 * coef.m44[0]) and coef.F6[-1] == pytest.approx(0.02 * coef.m66[-1])
    assert not coef.clamped.any()
    assert any('indefinite at omega 0.7' in w for w in vessel.warnings)


def test_interpolation_is_shape_preserving(vessel):
    w = np.linspace(*vessel.omega_range, 2001)
    coef = vessel.coefficients(w)
    table = vessel.table_coefficients()
    for name in ('A44', 'A66', 'B44', 'B66', 'B46'):
        y, yt = getattr(coef, name), getattr(table, name)
        for i in range(len(table.omega) - 1):
            seg = (w >= table.omega[i]) & (w <= table.omega[i + 1])
            lo, hi = sorted((yt[i], yt[i + 1]))
            assert np.all(y[seg] >= lo - 1e-6 * abs(hi)) and np.all(y[seg] <= hi + 1e-6 * abs(hi)), name


def test_coefficients_are_each_columns_own_interpolant(vessel):
    """The columns evaluated together (one PPoly) are every column's own PCHIP, to the bit, at any shape."""
    interp = vessel.interpolants()
    lo, hi = vessel.omega_range
    for w in (0.5, np.array(0.61), np.random.default_rng(3).uniform(lo, hi, (3, 4)), np.linspace(lo, hi, 401)):
        coef = vessel.coefficients(w)
        own = {name: p(w) for name, p in interp.items()}
        for name in ('A44', 'A46', 'A66', 'B46', 'B66', 'B44_visc'):
            assert np.shape(getattr(coef, name)) == np.shape(w) and np.array_equal(getattr(coef, name), own[name])
        assert np.array_equal(coef.B44, own['B44'] + own['B44_visc'])
        assert np.array_equal(coef.F4, own['F4_abs'] * np.exp(1j * own['F4_arg']))
        assert np.array_equal(coef.F6, own['F6_abs'] * np.exp(1j * own['F6_arg']))


def test_out_of_range_policy(vessel):
    with pytest.raises(OutOfRangeError, match=r'1\.5 rad/s is outside .* \[0\.3, 1\.2\]'):
        vessel.coefficients([0.5, 1.5])
    coef = vessel.coefficients([0.2, 0.5, 1.5], out_of_range='clamp')
    assert coef.clamped.tolist() == [True, False, True]
    end = vessel.coefficients([0.3, 1.2])
    assert coef.A44[0] == end.A44[0] and coef.A44[2] == end.A44[1]
    with pytest.raises(ValueError, match='out_of_range'):
        vessel.coefficients(0.5, out_of_range='extrapolate')


def test_round_trip_through_si_file(vessel, tmp_path):
    path = write_vessel(vessel, tmp_path / 'copy.yaml', header='round trip')
    again = load_vessel(path)
    w = np.linspace(*vessel.omega_range, 37)
    a, b = vessel.coefficients(w), again.coefficients(w)
    for name in ('A44', 'A46', 'A66', 'B44', 'B46', 'B66', 'F4', 'F6'):
        np.testing.assert_allclose(getattr(b, name), getattr(a, name), rtol=1e-9)
    assert again.C44 == pytest.approx(vessel.C44)


def test_bare_names_resolve_to_the_config_directory():
    assert resolve_vessel_path('baghfalaki2012_150m.yaml').is_file()
    with pytest.raises(VesselError, match='not found'):
        resolve_vessel_path('no_such_vessel.yaml')


@pytest.fixture
def variant(tmp_path):
    """Write a modified copy of the default vessel file; returns its path."""
    def make(edit=None, csv_edit=None, text=None):
        shutil.copy(VESSELS / 'baghfalaki2012_table1.csv', tmp_path / 'baghfalaki2012_table1.csv')
        if csv_edit:
            lines = (tmp_path / 'baghfalaki2012_table1.csv').read_text().splitlines()
            (tmp_path / 'baghfalaki2012_table1.csv').write_text('\n'.join(csv_edit(lines)) + '\n')
        path = tmp_path / 'v.yaml'
        if text is not None:
            path.write_text(text)
            return path
        doc = yaml.safe_load((VESSELS / 'baghfalaki2012_150m.yaml').read_text())
        edit(doc)
        path.write_text(yaml.safe_dump(doc))
        return path
    return make


def _data_row(lines, omega):
    return next(i for i, ln in enumerate(lines) if ln.startswith(f'{omega},'))


BAD_DOCS = [
    (lambda d: d.pop('units'), r"missing required key\(s\) units"),
    (lambda d: d.update(units='imperial'), "field 'units'.*unknown unit system 'imperial'"),
    (lambda d: d['particulars'].pop('gm'), r"field 'particulars'.*missing required key\(s\) gm"),
    (lambda d: d['particulars'].update(mass=-5.0), r"field 'particulars.mass'.*must be > 0"),
    (lambda d: d['particulars'].update(beam='wide'), r"field 'particulars.beam'.*expected a number"),
    (lambda d: d['particulars'].update(kg=5.0), "exactly one of 'zg'"),
    (lambda d: d['inertia'].update(i44=-1.0), r"field 'inertia.i44'.*must be > 0"),
    (lambda d: d['inertia'].pop('i46'), "missing 'i46'"),
    (lambda d: d['inertia'].update(r44=6.9), "exactly one of 'i44'"),
    (lambda d: d.update(colour='red'), r"unknown key\(s\) colour"),
    (lambda d: d.update(format='rollyaw_vessel/9'), "field 'format'"),
    (lambda d: d['excitation']['normalized']['f4'].pop(), "one value per table row"),
    (lambda d: d.pop('excitation'), "field 'excitation'.*missing"),
    (lambda d: d['coefficients'].update(csv='missing.csv'), "cannot read"),
]


@pytest.mark.parametrize('edit,message', BAD_DOCS)
def test_loader_names_the_fault(variant, edit, message):
    path = variant(edit)
    with pytest.raises(VesselError, match=message) as info:
        load_vessel(path)
    assert str(path.parent) in str(info.value)


BAD_TABLES = [
    (lambda ls: ls[:_data_row(ls, '0.50')] + [ls[_data_row(ls, '0.40')]] + ls[_data_row(ls, '0.50'):],
     r"row 3: duplicate frequency 0.4"),
    (lambda ls: [ln.replace('0.56,', '0.45,', 1) if ln.startswith('0.56,') else ln for ln in ls],
     r"row 4: decreasing frequency 0.45"),
    (lambda ls: [ln.replace('0.60,839804', '0.60,nan') for ln in ls], r"'A44' row 5: must be finite"),
    (lambda ls: [ln.replace(',2295000', ',-2295000') for ln in ls], r"'B66' row 1: must be >= 0"),
    (lambda ls: [ln.replace('0.70,777597,', '0.70,') for ln in ls], r"row 6: has 6 values, header has 7"),
    (lambda ls: [ln.replace('omega,', 'freq,') for ln in ls], r"unknown column\(s\) freq"),
    (lambda ls: [ln.replace(',B66', ',B99') for ln in ls], r"unknown column\(s\) B99"),
]


@pytest.mark.parametrize('csv_edit,message', BAD_TABLES)
def test_loader_names_the_row(variant, csv_edit, message):
    path = variant(lambda d: None, csv_edit=csv_edit)
    with pytest.raises(VesselError, match=message) as info:
        load_vessel(path)
    assert 'baghfalaki2012_table1.csv' in str(info.value)


# Finite but absurd numbers (a units slip, a fuzzed file): before, each of these loaded and gave NaN RAOs
# (or raised a RuntimeWarning from the positive-definiteness check) instead of a named refusal.
ABSURD_DOCS = [
    (lambda d: d['particulars'].update(mass=1e300), r"'particulars.mass'.*at most 1e\+16 kg"),
    (lambda d: d['particulars'].update(gm=1e300), r"'particulars.gm'.*at most 10000 m"),
    (lambda d: d['particulars'].update(g=1e300), r"'particulars.g'.*at most 100 m/s\^2"),
    (lambda d: d['particulars'].update(length=1e300), r"'particulars.length'.*at most 10000 m"),
    (lambda d: d['inertia'].update(i44=1e300), r"'inertia.i44'.*at most 1e\+24 kg m\^2"),
    (lambda d: d['inertia'].update(i46=-1e300), r"'inertia.i46'.*at most 1e\+24 kg m\^2"),
    (lambda d: (d['inertia'].pop('i66'), d['inertia'].update(r66=1e200)), r"'inertia.r66'.*at most 10000 m"),
    (lambda d: d['excitation']['normalized'].update(f4=[1e300] * 12), r"'excitation.normalized.f4' row 1: gives an"),
    (lambda d: d.update(viscous_roll_damping={'quadratic': 1e300}), r"'viscous_roll_damping'.*B44q = 1e\+303"),
    (lambda d: d.update(viscous_roll_damping={'linear': 1e300}), r"'viscous_roll_damping'.*the linear parts"),
]
ABSURD_TABLES = [
    (lambda ls: [ln.replace('0.60,839804', '0.60,1e300') for ln in ls], r"'A44' row 5: must be at most 1e\+24"),
    (lambda ls: [ln.replace(',2295000', ',1e150') for ln in ls], r"'B66' row 1: must be at most 1e\+26"),
    (lambda ls: [ln.replace('1.20,', '1e300,') for ln in ls], r"'omega' row 12: must be at most 100 rad/s"),
]


@pytest.mark.parametrize('edit,csv_edit,message', [(e, None, m) for e, m in ABSURD_DOCS]
                         + [(lambda d: None, c, m) for c, m in ABSURD_TABLES])
def test_numbers_far_beyond_any_vessel_are_refused_by_name(variant, edit, csv_edit, message):
    path = variant(edit, csv_edit=csv_edit)
    with warnings.catch_warnings():
        warnings.simplefilter('error')          # no overflow RuntimeWarning on the way to the refusal
        with pytest.raises(VesselError, match=message):
            load_vessel(path)


def test_the_finite_backstop_names_what_overflowed(vessel):
    # Past every per-field bound (not reachable from a file with the bounds above; a hand-built Vessel can):
    # what is not finite in the equations of motion is named, never returned as NaN RAOs.
    import dataclasses

    from rollyaw_ros.io.vessel_file import _check_finite
    _check_finite(vessel, 'v.yaml')                                    # the default passes
    with pytest.raises(VesselError, match=r"'particulars': C44 = mass g GM is not finite"):
        _check_finite(dataclasses.replace(vessel, gm=float('inf')), 'v.yaml')
    # Undamped, uncoupled by mass (I46 = A46 at row 4) and exactly at resonance there (mass = g = 1 so that
    # C44 = GM = w^2 m44 in floating point): the determinant is 0 and the RAO not finite.
    zero = np.zeros_like(vessel.omega)
    undamped = dataclasses.replace(vessel, table=dict(vessel.table, B44=zero, B46=zero, B66=zero), mass=1.0, g=1.0,
                                   I46=float(vessel.table['A46'][4]))
    coef = undamped.table_coefficients()
    w = float(coef.omega[4])
    resonant = dataclasses.replace(undamped, gm=float((w * w) * coef.m44[4]))
    with pytest.raises(VesselError, match=r"'coefficients': the coupled RAO Z4c, Z6c is not finite"):
        _check_finite(resonant, 'v.yaml')


def test_loader_rejects_bad_yaml(variant):
    with pytest.raises(VesselError, match=r'not valid YAML at line 3'):
        load_vessel(variant(text='format: rollyaw_vessel/1\nunits: [SI\n'))
    with pytest.raises(VesselError, match='expected a mapping'):
        load_vessel(variant(text='- just a list\n'))


def test_inline_table_and_si_units(tmp_path):
    doc = {'format': 'rollyaw_vessel/1', 'units': 'SI',
           'particulars': {'length': 100, 'beam': 15, 'draught': 5, 'mass': 5e6, 'kg': 6.0, 'gm': 1.5,
                           'rho': 1025, 'g': 9.81},
           'inertia': {'r44': 5.0, 'r66': 25.0, 'i46': 0.0},
           'coefficients': {'columns': ['omega', 'A44', 'A46', 'A66', 'B44', 'B46', 'B66', 'F4_amp',
                                        'F4_phase_deg', 'F6_amp', 'F6_phase_deg'],
                            'rows': [[0.4, 1e7, 0, 1e9, 1e6, 0, 1e8, 1e6, 90, 1e7, 0],
                                     [0.8, 1e7, 0, 1e9, 1e6, 0, 1e8, 2e6, 90, 1e7, 0]]}}
    path = tmp_path / 'si.yaml'
    path.write_text(yaml.safe_dump(doc))
    v = load_vessel(path)
    assert v.zg == pytest.approx(1.0) and v.I44 == pytest.approx(5e6 * 25)
    coef = v.coefficients(0.6)
    assert complex(coef.F4) == pytest.approx(1.5e6j)


def test_cli_bad_input_is_one_line_exit_2(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('format: rollyaw_vessel/1\n')
    cases = [('rao', '--omega', '0.1'), ('rao', '--omega', 'abc'), ('rao', '--omega', '1:0.5:0.1'),
             ('natfreq', '--omega', 'nan'), ('rao', '--omega', '-1'), ('rao', '--vessel', bad),
             ('rao', '--vessel', tmp_path / 'absent.yaml'), ('coefficients', '--format', 'xml'),
             ('plot', 'rao', '--out', tmp_path / 'x.bmp')]
    for argv in cases:
        status, out, err = run_cli(*argv)
        assert status == 2, argv
        assert len(err.strip().splitlines()) == 1 and 'error' in err and 'Traceback' not in err, (argv, err)


def test_cli_tables(tmp_path):
    status, out, _ = run_cli('rao', '--omega', '0.3:0.5:0.1', '--format', 'csv')
    assert status == 0
    header, *rows = out.strip().splitlines()
    assert header.split(',')[0] == 'omega_rad_per_s' and 'Z4c_abs_rad_per_m' in header and len(rows) == 3
    status, out, _ = run_cli('rao', '--omega', '0.2,0.74', '--out-of-range', 'clamp', '--format', 'csv')
    assert status == 0 and out.splitlines()[0].endswith(',clamped') and out.splitlines()[1].endswith(',true')
    status, out, _ = run_cli('natfreq', '--format', 'json')
    import json
    doc = json.loads(out)
    assert len(doc['rows']) == 12 and 'wn_rad_per_s' in doc['rows'][0]
    assert 0.74 < doc['meta']['resonance_wn_fixed_point_rad_per_s'] < 0.75
    status, out, _ = run_cli('coefficients', '--omega', '0.5')
    assert status == 0 and 'A44_kg_m2' in out
    status, out, _ = run_cli('plot', 'rao', '--out', tmp_path / 'fig4.png')
    assert status == 0 and (tmp_path / 'fig4.png').stat().st_size > 10_000


def test_a_replaced_table_gives_the_new_coefficients(vessel):
    """dataclasses.replace with a new table, excitation or frequencies must not reuse the old interpolants."""
    import dataclasses
    vessel.coefficients(0.5)                        # build (and cache) the interpolants of the original
    table = {k: v.copy() for k, v in vessel.table.items()}
    table['B44'] = table['B44'] * 2.0
    doubled = dataclasses.replace(vessel, table=table)
    assert doubled.coefficients(0.5).B44 == pytest.approx(2.0 * vessel.coefficients(0.5).B44, rel=1e-12)
    louder = dataclasses.replace(vessel, F4=vessel.F4 * 3.0)
    assert abs(louder.coefficients(0.62).F4) == pytest.approx(3.0 * abs(vessel.coefficients(0.62).F4), rel=1e-12)
    assert vessel.coefficients(0.5).B44 == pytest.approx(vessel.table_coefficients().B44[2], rel=1e-12)
