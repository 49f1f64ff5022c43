"""`rollyaw polar` and guidance/ (issue 24 "done when"): on the default (node's) vessel the surf-riding flag is
exactly Circ.1228 4.2.1, the synchronous-roll cells are where the encounter period is within the stated band of
the roll natural period, at zero speed and alpha = 90 deg the roll statistics are `rollyaw spectrum`'s; the other
rules against their closed forms, the nearest clearing change, the plot, formats and refusals.
"""
import csv
import io
import json
import math

import numpy as np
import pytest
from test_support import run_cli

from rollyaw_ros.core.encounter import KNOT
from rollyaw_ros.core.natfreq import resonance_frequency
from rollyaw_ros.core.seastate import SpectralSea
from rollyaw_ros.guidance import circ1228
from rollyaw_ros.guidance.polar import COLUMNS, PolarTable, nearest_clearing_change, polar_table
from rollyaw_ros.io.vessel_file import NODE_VESSEL_FILE, load_vessel, resolve_vessel_path

G = 9.81


@pytest.fixture(scope='module')
def vessel():
    return load_vessel(resolve_vessel_path(NODE_VESSEL_FILE))


@pytest.fixture(scope='module')
def table(vessel):
    """Hs 7 m, Tp 12 s from 250 deg: every hazard but parametric roll somewhere on the grid."""
    return polar_table(vessel, SpectralSea(7.0, 12.0, 3.3), 250.0, np.arange(0.0, 29.0, 4.0),
                       np.arange(0.0, 360.0, 15.0))


def test_the_table_has_the_columns_and_the_mirror(table):
    assert tuple(table.columns) == COLUMNS
    a = table.grid('encounter_angle_deg')
    assert np.allclose(table.grid('course_deg'), np.mod(250.0 - a, 360.0))
    sig = table.grid('roll_significant_amplitude_deg')
    for j, alpha in enumerate(table.angles_deg):
        k = int(np.flatnonzero(table.angles_deg == (360.0 - alpha) % 360.0)[0])
        assert np.array_equal(sig[:, j], sig[:, k])
    assert np.all(sig[:, table.angles_deg == 0.0] == 0) and np.all(sig[:, table.angles_deg == 180.0] == 0)
    assert np.all(table.grid('roll_exceedance_probability') >= 0)


def test_surf_riding_is_exactly_circ1228_4_2_1(vessel, table):
    v = np.asarray(table.columns['speed_kn'])
    a = np.asarray(table.columns['encounter_angle_deg'])
    length = vessel.length
    expect = (a > 135) & (a < 225) & (v > 1.8 * math.sqrt(length) / np.cos(np.radians(180 - a)))
    assert np.array_equal(np.asarray(table.columns['surf_riding'], bool), expect)
    assert expect.any() and not expect.all()
    # the sector form of the issue: V > 1.8 sqrt(L) kn anywhere in 135 < alpha < 225
    sector = circ1228.surf_riding(v, a, length, rule='sector')
    assert np.array_equal(sector, (a > 135) & (a < 225) & (v > 1.8 * math.sqrt(length)))
    assert np.count_nonzero(sector) > np.count_nonzero(expect)
    # the edges: 135 and 225 deg are outside (open interval), 180 deg is 1.8 sqrt(L)
    assert not circ1228.surf_riding(99.0, 135.0, 150.0) and not circ1228.surf_riding(99.0, 225.0, 150.0)
    assert circ1228.surf_riding_speed(180.0, 150.0) == pytest.approx(1.8 * math.sqrt(150.0))


def test_synchronous_roll_cells_are_the_stated_band(vessel, table):
    tr = table.meta['roll_period_s']
    assert tr == pytest.approx(2 * math.pi / resonance_frequency(vessel), rel=1e-12)
    v = np.asarray(table.columns['speed_kn']) * KNOT
    beta = np.radians(180.0 - np.asarray(table.columns['encounter_angle_deg']))
    wp = 2 * math.pi / 12.0
    te = 2 * math.pi / np.abs(wp - wp ** 2 * v * np.cos(beta) / vessel.g)      # the peak's encounter period
    np.testing.assert_allclose(table.columns['encounter_period_s'], te, rtol=1e-12)
    expect = np.abs(te / tr - 1) <= 0.3
    assert np.array_equal(np.asarray(table.columns['synchronous_roll'], bool), expect)
    assert expect.any() and not expect.all()


def test_successive_high_waves_and_parametric_roll_rules(vessel, table):
    te = np.asarray(table.columns['encounter_period_s'])
    lam = G * 12.0 ** 2 / (2 * math.pi) * (vessel.g / G)
    big = lam > 0.8 * vessel.length and 7.0 > 0.04 * vessel.length
    expect = big & (te / 12.0 >= 1.8) & (te / 12.0 <= 3.0)
    assert np.array_equal(np.asarray(table.columns['successive_high_waves'], bool), expect)
    assert expect.any()
    # lambda = 225 m is 1.5 L: no parametric roll whatever T_E
    assert not np.any(table.columns['parametric_roll'])
    tr = 8.5
    assert circ1228.parametric_roll(4.25, tr, 150.0, 150.0)
    assert not circ1228.parametric_roll(4.25, tr, 200.0, 150.0)
    assert circ1228.parametric_roll(4.25 * 1.29, tr, 150.0, 150.0)
    assert not circ1228.parametric_roll(4.25 * 1.31, tr, 150.0, 150.0)
    assert not circ1228.successive_high_waves(25.0, 10.0, 150.0, 5.0, 150.0)      # Hs 5 m < 0.04 L = 6 m


def test_zero_speed_beam_sea_equals_rollyaw_spectrum():
    status, out, err = run_cli('polar', '--hs', '4', '--tp', '9', '--wave-direction', '30', '--speeds', '0',
                               '--angles', '90', '--roll-limit', '20', '--duration', '1800', '--format', 'json',
                               '--no-progress')
    assert status == 0, err
    row = json.loads(out)['rows'][0]
    status, out, err = run_cli('spectrum', '--hs', '4', '--tp', '9', '--angle', '20', '--duration', '1800',
                               '--vessel', NODE_VESSEL_FILE, '--format', 'json')
    assert status == 0, err
    ref = json.loads(out)['rows'][0]
    assert row['roll_significant_amplitude_deg'] == ref['roll_significant_amplitude_deg']
    assert row['roll_exceedance_probability'] == ref['roll_exceedance_probability']
    assert row['roll_tz_s'] == ref['roll_tz_s']
    assert row['encounter_period_s'] == pytest.approx(9.0, rel=1e-12) and row['course_deg'] == 300.0


def _toy(flags, speeds=(0.0, 5.0, 10.0), angles=(0.0, 90.0, 180.0, 270.0)):
    v, a = np.meshgrid(speeds, angles, indexing='ij')
    cols = {name: np.zeros(v.size) for name in COLUMNS}
    cols.update(speed_kn=v.ravel(), encounter_angle_deg=a.ravel(), course_deg=np.mod(100.0 - a.ravel(), 360))
    for (i, j), name in flags.items():
        cols[name][i * len(angles) + j] = 1
    return PolarTable(columns=cols, speeds_kn=np.array(speeds), angles_deg=np.array(angles))


def test_nearest_clearing_change():
    t = _toy({(1, 1): 'synchronous_roll', (1, 0): 'surf_riding', (1, 2): 'parametric_roll'})
    assert nearest_clearing_change(t, 5.0, 270.0)[:2] == (5.0, 270.0)
    speed, alpha, why = nearest_clearing_change(t, 5.0, 90.0)
    assert (speed, alpha) == (5.0, 270.0) or (speed, alpha) in ((0.0, 90.0), (10.0, 90.0))
    # with a knot worth 10 deg, a 5 kn change (cost 50) beats a 180 deg turn
    assert (speed, alpha) in ((0.0, 90.0), (10.0, 90.0)) and 'synchronous_roll' in why and 'speed' in why
    speed, alpha, why = nearest_clearing_change(t, 5.0, 90.0, deg_per_knot=100.0)
    assert (speed, alpha) == (5.0, 270.0) and 'course 10 -> 190 deg' in why
    everything = _toy({(i, j): 'surf_riding' for i in range(3) for j in range(4)})
    speed, alpha, why = nearest_clearing_change(everything, 5.0, 90.0)
    assert math.isnan(speed) and math.isnan(alpha) and 'no speed and course' in why


def test_the_real_table_gives_a_clearing_change(table):
    haz = table.hazard
    i = int(np.flatnonzero(haz)[0])
    v, a = table.columns['speed_kn'][i], table.columns['encounter_angle_deg'][i]
    speed, alpha, why = nearest_clearing_change(table, v, a)
    j = int(np.flatnonzero((table.columns['speed_kn'] == speed) & (table.columns['encounter_angle_deg'] == alpha))[0])
    assert not haz[j]
    cost = np.abs(table.columns['speed_kn'] - v) * 10 + np.abs((table.columns['encounter_angle_deg'] - a + 180) % 360
                                                                - 180)
    assert cost[j] == np.min(np.where(haz, np.inf, cost))


def test_cli_formats_plot_and_refusals(tmp_path):
    png = tmp_path / 'polar.png'
    status, out, err = run_cli('polar', '--hs', '6', '--tp', '11', '--wave-direction', '0', '--speeds', '0,10,20',
                               '--angles', '0:180:90', '--format', 'csv', '--plot', png, '--present', '10,350',
                               '--no-progress')
    assert status == 0, err
    rows = list(csv.DictReader(io.StringIO(out)))
    assert len(rows) == 9 and set(COLUMNS) <= set(rows[0])
    assert png.stat().st_size > 20_000
    status, out, err = run_cli('polar', '--hs', '6', '--tp', '11', '--wave-direction', '0', '--speeds', '5',
                               '--angles', '45', '--no-progress')
    assert status == 0 and 'surf_riding' in out and '# roll_period_s' in out
    for argv, needle in (
            (('--hs', '6', '--tp', '11'), 'wave-direction'),
            (('--hs', '6', '--tp', '11', '--wave-direction', 'x'), 'not a number'),
            (('--hs', '6', '--tp', '11', '--wave-direction', '0', '--speeds', '0:99:1'), 'at most 60'),
            (('--hs', '0', '--tp', '11', '--wave-direction', '0'), 'calm sea'),
            (('--hs', '6', '--tp', '11', '--wave-direction', '0', '--speeds', '0:60:0.001', '--angles',
              '0:359:0.1'), 'would take about'),
            (('--hs', '6', '--tp', '11', '--wave-direction', '0', '--present', '5'), 'SPEED_KN,COURSE_DEG')):
        status, out, err = run_cli('polar', *argv)
        assert status == 2 and needle in err and err.count('\n') == 1, (argv, err)


def test_the_nodes_guidance_table_follows_its_parameters_at_runtime(vessel):
    """GuidanceFlow (the node's guidance table): a change of a parameter the table is computed with
    (guidance_max_speed here) gives a new table at the next update, without waiting for guidance_period or a new
    sea (until stop 35 the old table stayed until the sea or the model changed).
    """
    from rollyaw_ros.app.guidance_flow import TABLE_PARAMETERS, GuidanceFlow
    from rollyaw_ros.app.parameters import defaults
    from rollyaw_ros.app.workers import WORKERS
    from rollyaw_ros.core.seastate import SpectralSea
    p = dict(defaults(), guidance_max_speed=4.0, guidance_speed_step=2.0, guidance_angle_step=math.radians(45.0))
    flow = GuidanceFlow(p, WORKERS['inline'])
    sea = SpectralSea(2.0, 9.0, 3.3)
    for t in (0.0, 0.1):
        flow.update(t, sea, vessel)
    assert flow.table is not None
    first = max(flow.table.columns['speed_kn'])
    p['guidance_max_speed'] = 8.0
    flow.update(0.2, sea, vessel)
    assert max(flow.table.columns['speed_kn']) == first          # the same sea: no new table by itself
    assert 'guidance_max_speed' in TABLE_PARAMETERS
    flow.invalidate()
    for t in (0.3, 0.4):
        flow.update(t, sea, vessel)
    assert max(flow.table.columns['speed_kn']) > first
