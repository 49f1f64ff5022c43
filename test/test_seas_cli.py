"""``rollyaw spectrum``, ``rollyaw plot spectrum`` and ``rollyaw rao --wave-amplitude``."""
import csv
import io
import json
import math

import numpy as np
import pytest
from test_support import run_cli

from rollyaw_ros.core.damping import equivalent_vessel
from rollyaw_ros.core.rao import coupled_rao
from rollyaw_ros.core.seastate import RegularWave, SpectralSea
from rollyaw_ros.core.statistics import response_statistics
from rollyaw_ros.io.spectrum_file import load_spectrum, write_spectrum
from rollyaw_ros.io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path, write_vessel


@pytest.fixture(scope='module')
def viscous():
    return load_vessel(resolve_vessel_path(NODE_VESSEL_FILE))


def rows(*argv):
    status, out, err = run_cli(*argv, '--format', 'json')
    assert status == 0, err
    return json.loads(out)


def test_spectrum_json_is_the_core_statistics(viscous):
    doc = rows('spectrum', '--vessel', NODE_VESSEL_FILE, '--hs', '4', '--tp', '8.5', '--angle', '25',
               '--duration', '1800')
    (row,) = doc['rows']
    st = response_statistics(viscous, SpectralSea(4.0, 8.5, 3.3), duration=1800, angle=math.radians(25))
    for key, value in st.columns().items():
        assert row[key] == pytest.approx(value, rel=1e-9), key
    assert row['roll_significant_amplitude_deg'] == pytest.approx(math.degrees(st.roll_significant_amplitude))
    assert 'single amplitude' in doc['meta']['definitions'] and 'B44q' in doc['meta']['viscous_roll_damping']


def test_spectrum_grid_of_sea_states_and_without_angle(viscous):
    status, out, err = run_cli('spectrum', '--vessel', NODE_VESSEL_FILE, '--hs', '1:3:1', '--tp', '7,9',
                               '--gamma', '1', '--format', 'csv')
    assert status == 0, err
    table = list(csv.DictReader(io.StringIO(out)))
    assert [(float(r['hs_m']), float(r['tp_s'])) for r in table] == [(h, t) for h in (1, 2, 3) for t in (7, 9)]
    assert 'roll_exceedance_probability' not in table[0] and float(table[0]['gamma']) == 1.0
    st = response_statistics(viscous, SpectralSea(2.0, 9.0, 1.0))
    assert float(table[3]['roll_moment0_rad2']) == pytest.approx(st.roll_m0, rel=1e-9)


def test_spectrum_from_a_tabulated_file(tmp_path, viscous):
    w = np.linspace(0.1, 8.0, 8000)
    sea = SpectralSea(3.0, 9.0, 3.3)
    path = write_spectrum(tmp_path / 's.csv', w, sea.spectrum(w), header='JONSWAP Hs 3 m Tp 9 s')
    assert load_spectrum(path).hs == pytest.approx(3.0, rel=1e-4)
    (row,) = rows('spectrum', '--vessel', NODE_VESSEL_FILE, '--spectrum', path)['rows']
    st = response_statistics(viscous, sea)
    assert row['roll_moment0_rad2'] == pytest.approx(st.roll_m0, rel=2e-3)
    assert row['hs_m'] == pytest.approx(3.0, rel=1e-4) and row['gamma'] is None


def test_spectrum_table_is_one_name_value_line_each():
    status, out, err = run_cli('spectrum', '--hs', '2', '--tp', '8', '--vessel', NODE_VESSEL_FILE, '--angle', '20')
    assert status == 0, err
    lines = {ln.split()[0]: ln.split()[1] for ln in out.splitlines() if ln and not ln.startswith('#')}
    assert float(lines['hs_m']) == 2 and 'roll_exceedance_probability' in lines and 'roll_mpm_deg' in lines


@pytest.mark.parametrize('argv, match', [
    (('--hs', '2'), 'give --hs and --tp'),
    (('--hs', '2', '--tp', '8', '--spectrum', 'x.csv'), 'do not combine'),
    (('--hs', '2', '--tp', '8', '--gamma', '0.5'), 'gamma'),
    (('--hs', '-1', '--tp', '8'), '--hs'),
    (('--spectrum', '/nonexistent/s.csv'), 'cannot read spectrum file'),
    (('--hs', '2', '--tp', '8', '--duration', '0'), 'must be'),
])
def test_spectrum_errors_are_one_line(argv, match):
    status, out, err = run_cli('spectrum', *argv)
    assert status == 2 and match in err and len(err.strip().splitlines()) == 1, err


def test_bad_spectrum_file_names_file_and_row(tmp_path):
    bad = tmp_path / 'bad.csv'
    bad.write_text('omega_rad_per_s,S_m2_s_per_rad\n0.5,1.0\n0.6,secret\n')
    status, _, err = run_cli('spectrum', '--spectrum', bad)
    assert status == 2 and 'bad.csv' in err and 'row 2' in err and 'secret' not in err
    bad.write_text('w,S\n0.5,1\n')
    status, _, err = run_cli('spectrum', '--spectrum', bad)
    assert status == 2 and 'omega_rad_per_s' in err
    bad.write_text('omega_rad_per_s,S_m2_s_per_rad\n0.3,1e300\n0.8,1e300\n')      # the units slip of a file
    status, _, err = run_cli('spectrum', '--spectrum', bad)                           # (before: Hs 3e150 m)
    assert status == 2 and 'Hs = 4 sqrt(m0) is above the physical maximum 30 m' in err


def test_plot_spectrum(tmp_path):
    out = tmp_path / 'spectrum.png'
    status, text, err = run_cli('plot', 'spectrum', '--vessel', NODE_VESSEL_FILE, '--hs', '4', '--tp', '8.5',
                                '--out', out)
    assert status == 0, err
    assert out.stat().st_size > 20000 and str(out) in text
    status, _, err = run_cli('plot', 'spectrum', '--hs', '2,3', '--tp', '8', '--out', out)
    assert status == 2 and 'one sea state' in err


def test_rao_with_wave_amplitude(viscous, vessel):
    omega = (0.5, 0.74, 1.0)
    doc = rows('rao', '--vessel', NODE_VESSEL_FILE, '--omega', ','.join(map(str, omega)), '--wave-amplitude', '1')
    for w, row in zip(omega, doc['rows']):
        eq, info = equivalent_vessel(viscous, RegularWave(w, 1.0))
        z4 = complex(coupled_rao(eq.coefficients(np.atleast_1d(w)))[0][0])
        assert row['Z4c_abs_rad_per_m'] == pytest.approx(abs(z4), rel=1e-9)
        assert row['roll_amplitude_rad'] == pytest.approx(info.value, rel=1e-9)
        assert row['B44_eq_kg_m2_per_s'] == pytest.approx(info.B44_eq, rel=1e-9) and row['converged']
    assert math.degrees(max(r['roll_amplitude_rad'] for r in doc['rows'])) < 30
    # the paper's vessel: the linear RAO, times D
    plain = rows('rao', '--omega', '0.74')['rows'][0]
    amp = rows('rao', '--omega', '0.74', '--wave-amplitude', '0.5')['rows'][0]
    assert amp['Z4c_abs_rad_per_m'] == plain['Z4c_abs_rad_per_m']
    assert amp['roll_amplitude_rad'] == pytest.approx(0.5 * plain['Z4c_abs_rad_per_m'])
    # without --wave-amplitude the viscous vessel's RAO is the linear table's, and says so
    doc = rows('rao', '--vessel', NODE_VESSEL_FILE, '--omega', '0.74')
    assert doc['rows'][0]['Z4c_abs_rad_per_m'] == plain['Z4c_abs_rad_per_m']
    assert 'NOT included' in doc['meta']['viscous_roll_damping']


def test_rao_warns_once_when_the_linear_roll_is_not_physical(tmp_path):
    # The paper's vessel has no viscous roll damping: at 0.74 rad/s and D = 1 m |Z4c| D is 54.8 rad (3142 deg).
    status, out, err = run_cli('rao', '--omega', '0.74', '--wave-amplitude', '1.0', '--format', 'json')
    assert status == 0
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('rollyaw rao: warning: ')
    assert '3142 deg' in lines[0] and 'not physical' in lines[0] and '30 deg' in lines[0]
    assert f'--vessel {NODE_VESSEL_FILE}' in lines[0] and 'rollyaw spectrum' in lines[0]
    row = json.loads(out)['rows'][0]                                   # the table itself is unchanged
    assert math.degrees(row['roll_amplitude_rad']) == pytest.approx(3142, abs=1)
    quiet = run_cli('rao', '--omega', '0.74', '--wave-amplitude', '1.0', '--format', 'json', '--vessel',
                    NODE_VESSEL_FILE)
    assert quiet[0] == 0 and quiet[2] == ''                            # viscous damping: about 24 deg, no word
    # within the bound (30 deg): no word either; the table is the same with or without a warning
    small = run_cli('rao', '--omega', '0.3,0.5', '--wave-amplitude', '0.1', '--format', 'json')
    assert small[0] == 0 and small[2] == ''
    assert max(math.degrees(r['roll_amplitude_rad']) for r in json.loads(small[1])['rows']) < 30
    # without --wave-amplitude there is no amplitude to judge
    assert run_cli('rao', '--omega', '0.74')[2] == ''
    # another vessel without the block: pointed to the block, not to the paper's ship's file alone
    other = write_vessel(load_vessel(resolve_vessel_path('baghfalaki2012_150m.yaml')), tmp_path / 'my_ship.yaml')
    err = run_cli('rao', '--vessel', other, '--omega', '0.74', '--wave-amplitude', '1')[2]
    assert 'viscous_roll_damping block' in err and len(err.strip().splitlines()) == 1


def test_spectrum_of_an_impossible_sea_is_one_error_line():
    # Before: an OverflowError traceback (m0 = Hs^2 / 16 beyond the float range).
    status, _, err = run_cli('spectrum', '--hs', '1e308', '--tp', '8')
    assert status == 2 and 'Traceback' not in err and 'in [0, 30] m' in err and len(err.splitlines()) == 1
