"""The IMU sea-state estimator at any IMU rate from 1 Hz up and with irregular timing (issue 23 item 1).

The samples are binned at most at 2 Hz and resampled at the data's own rate (identification/imu_spectra.py):
a 1 Hz IMU is analysed at 1 Hz, a gap is time without a sample (not an empty bin). Closed forms of the
resampling first, then one independent truth (truth/periodic_truth.py: quadratic roll damping on the table's
frequency-dependent coefficients, evaluated exactly at any sample time from its harmonics) sampled at 1, 2 and
10 Hz, with jittered timestamps and with dropped samples: the same estimates within their sigmas.
"""
import math

import numpy as np
import pytest

from rollyaw_ros.identification import SeaStateEstimator, estimate_sea_state
from rollyaw_ros.identification.imu_spectra import SampleBins, uniform_record
from rollyaw_ros.io.vessel_file import load_vessel, resolve_vessel_path
from rollyaw_ros.truth.periodic_truth import simulate_periodic
from rollyaw_ros.truth.rk4_truth import Scenario

DURATION = 1200.0
NOISE = math.radians(0.1)


@pytest.fixture(scope='module')
def vessel():
    return load_vessel(resolve_vessel_path('baghfalaki2012_150m_viscous.yaml'))


@pytest.fixture(scope='module')
def truth(vessel):
    """A function (times s) -> (roll, yaw) rad of one periodic truth realization, exact at any time."""
    sc = Scenario('rates', sea='jonswap', hs=2.5, omega=2 * math.pi / 10.0, quad_zeta=0.10, gm_factor=0.9)
    run = simulate_periodic(vessel, sc, DURATION, 2.0, 1, np.random.default_rng(5), 0.0, 0.0)
    spec, omega = run.info['spectrum'][0], run.info['omega_rad_per_s']
    n = 2 * (omega.size - 1)                       # the truth's rfft length
    band = omega <= 6.0                            # the roll's harmonics beyond 6 rad/s carry nothing
    assert np.sum(np.abs(spec[~band, 0]) ** 2) < 1e-8 * np.sum(np.abs(spec[band, 0]) ** 2)
    spec, omega = spec[band], omega[band]
    weight = np.full(omega.size, 2.0)
    weight[0] = 1.0

    def at(t):
        out = (np.exp(1j * np.outer(t, omega)) @ (spec * weight[:, None])).real / n
        return out[:, 0], out[:, 1]
    return at


def measured(truth, times, rng):
    roll, yaw = truth(times)
    heading = (yaw + 2.0 + NOISE * rng.standard_normal(times.size) + math.pi) % (2 * math.pi) - math.pi
    return roll + NOISE * rng.standard_normal(times.size), heading


def test_uniform_record_gaps_are_time_not_empty_bins():
    t = np.arange(0.0, 600.0, 1.0)                    # a 1 Hz IMU: every other 2 Hz bin is empty
    keep = np.ones(t.size, dtype=bool)
    keep[[10, 50, 51, 300]] = False                   # single and double drops: no gap (<= 3 intervals)
    keep[400:450] = False                             # a 50-sample hole: 51 s between samples, 50 s missing
    x = np.sin(0.5 * t)
    rec = uniform_record(t[keep], x[keep], np.where(t[keep] > 100, x[keep], np.nan), np.ones(keep.sum()), 2.0)
    assert rec.rate == pytest.approx(1.0) and rec.interval == pytest.approx(1.0)
    assert rec.roll_missing == pytest.approx(50.0)
    assert rec.yaw_missing == pytest.approx(50.0 + 101.0)     # its first 101 samples have no yaw either
    assert rec.t.size == 600 and np.allclose(rec.t, t)        # the grid is aligned with the samples
    assert np.allclose(rec.roll[keep], x[keep])               # the samples themselves are kept exactly
    # a 10 Hz IMU in 2 Hz bins: the rate is the bins', each bin the mean of 5 samples
    bins = SampleBins(2.0, 1000.0)
    for ti in np.arange(0.0, 100.0, 0.1):
        bins.add(ti, math.cos(ti), 0.0)
    tm, roll, yaw, count = bins.occupied()
    rec = uniform_record(tm, roll, yaw, count, 2.0)
    assert rec.rate == pytest.approx(2.0) and rec.per_bin == 5 and rec.roll_missing == 0.0


def test_power_gain_closed_forms():
    t = np.arange(0.0, 100.0, 1.0)
    x = np.zeros(t.size)
    aligned = uniform_record(t, x, x, np.ones(t.size), 2.0)
    assert aligned.u_spread == (0.0, 0.0)
    f = np.array([0.0, 0.1, 0.25])
    assert np.allclose(aligned.power_gain(f), 1.0)               # point samples on the grid: no filter
    half = uniform_record(np.concatenate([[0.0], t[1:] + 0.5]), x, x, np.ones(t.size), 2.0)
    # the grid falls half-way between the samples: u (1 - u) = 1/4, gain = 1 - (1 - cos w dt) / 2
    u = half.u_spread[0]
    assert 0.2 < u <= 0.25
    assert np.allclose(half.power_gain(f), 1.0 - 2.0 * u * (1.0 - np.cos(2 * math.pi * f / half.rate)))
    five = uniform_record(np.arange(0.0, 100.0, 0.5), np.zeros(200), np.zeros(200), np.full(200, 5), 2.0)
    # the mean of 5 samples at 10 Hz: the discrete boxcar |sin(5 pi f / 10) / (5 sin(pi f / 10))|^2
    assert five.power_gain(np.array([0.3]))[0] == pytest.approx(
        (math.sin(5 * math.pi * 0.3 / 10) / (5 * math.sin(math.pi * 0.3 / 10))) ** 2, rel=1e-12)


def test_one_two_and_ten_hz_give_the_same_estimates(vessel, truth):
    rng = np.random.default_rng(11)
    est = {}
    for rate in (1.0, 2.0, 10.0):
        times = np.arange(0.0, DURATION, 1.0 / rate)
        e = est[rate] = estimate_sea_state(vessel, times, *measured(truth, times, rng), window=DURATION + 10)
        assert e.valid, (rate, e.reason)
        assert e.sample_interval_s == pytest.approx(1.0 / min(rate, 2.0))
        assert e.window_s == pytest.approx(DURATION, abs=1.0) and e.missing_time_s == 0.0
    ref = est[2.0]
    for rate in (1.0, 10.0):
        e = est[rate]
        for key, sig in (('hs_m', 'hs_sigma_m'), ('tp_s', 'tp_sigma_s'), ('gm_m', 'gm_sigma_m')):
            assert abs(getattr(e, key) - getattr(ref, key)) < 1.0 * getattr(ref, sig), (rate, key)
    assert ref.gm_m == pytest.approx(0.9 * vessel.gm, rel=0.05) and ref.stability == 'warn'


def test_jittered_timestamps_and_dropped_samples_at_one_hz(vessel, truth):
    rng = np.random.default_rng(12)
    base = np.arange(0.0, DURATION, 1.0)
    ref = estimate_sea_state(vessel, base, *measured(truth, base, rng), window=DURATION + 10)
    jittered = base + rng.uniform(-0.2, 0.2, base.size)
    dropped = np.sort(rng.choice(base, int(0.95 * base.size), replace=False))      # 5 % of the samples lost
    for times in (jittered, dropped):
        est = SeaStateEstimator(vessel, window=DURATION + 10)       # the node's usage: one add per sample
        for row in zip(times, *measured(truth, times, rng)):
            est.add(*row)
        e = est.estimate(float(times[-1]))
        assert e.valid, e.reason
        assert e.sample_interval_s == pytest.approx(1.0, abs=0.02) and e.missing_time_s < 30.0
        for key, sig in (('hs_m', 'hs_sigma_m'), ('tp_s', 'tp_sigma_s'), ('gm_m', 'gm_sigma_m')):
            assert abs(getattr(e, key) - getattr(ref, key)) < 1.5 * getattr(ref, sig), key


def test_the_cli_on_a_one_hz_record_of_a_ship_with_no_vessel_file(tmp_path, vessel):
    """Issue 23: a 1 Hz record (t_s, roll_rad, yaw_rad; 15 min) of a ship the package has no file for (the hull
    of the default vessel loaded to a 15 s roll period, GM 1.7 m) through ``rollyaw seastate``: estimates, not
    'too many gaps'; the natural roll period the ship's own; with --unknown-ship the columns that need a vessel
    file empty and the roll's own statistics equal to the truth's (closed forms of its exact harmonics).
    """
    import csv
    import io

    from test_support import run_cli

    from rollyaw_ros.analysis.seastate_eval import with_roll_period
    ship = with_roll_period(vessel, 15.0)
    sc = Scenario('cli', sea='jonswap', hs=1.5, omega=2 * math.pi / 11.0, quad_zeta=0.10)
    run = simulate_periodic(ship, sc, 900.0, 1.0, 1, np.random.default_rng(23), NOISE, NOISE)
    path = tmp_path / 'rec.csv'
    rows = [f'{t!r},{r!r},{y!r}' for t, r, y in zip(run.t.tolist(), run.roll_meas[:, 0].tolist(),
                                                    run.yaw_meas[:, 0].tolist())]
    path.write_text('t_s,roll_rad,yaw_rad\n' + '\n'.join(rows) + '\n')
    spec, omega = run.info['spectrum'][0, :, 0], run.info['omega_rad_per_s']
    power = 2.0 * np.abs(spec / (2 * (omega.size - 1))) ** 2          # each harmonic's mean square, rad^2
    m0, m2 = float(power[1:].sum()), float((power * omega ** 2)[1:].sum())
    for unknown in (False, True):
        status, out, err = run_cli('seastate', '--input', path, '--step', '450', '--format', 'csv',
                                   *(['--unknown-ship'] if unknown else []))
        assert status == 0, err
        table = list(csv.DictReader(io.StringIO(out)))
        assert not any(r['reason'].startswith('too many gaps') for r in table)
        last = table[-1]
        assert last['valid'] == 'true', last['reason']
        assert float(last['sample_interval_s']) == pytest.approx(1.0)
        period, sigma = float(last['roll_natural_period_s']), float(last['roll_natural_period_sigma_s'])
        assert abs(period - 15.0) < 3.0 * sigma < 0.15 * 15.0          # the ship's own, within its sigma
        assert float(last['roll_significant_amplitude_rad']) == pytest.approx(2 * math.sqrt(m0), rel=0.10)
        assert float(last['roll_tz_s']) == pytest.approx(2 * math.pi * math.sqrt(m0 / m2), rel=0.05)
        if unknown:
            assert all(last[k] == 'nan' for k in ('hs_m', 'tp_s', 'gm_m', 'gm_change', 'gm_file_m')), last
            assert last['stability'] == 'unknown' and 'no vessel file' in last['stability_message']
        else:
            assert float(last['hs_m']) > 0 and float(last['gm_m']) > 0
        assert 'no heading' not in err
    # the same record without its heading column: read, estimated from the roll alone, and said so
    alone = tmp_path / 'roll_only.csv'
    alone.write_text('t_s,roll_rad\n' + '\n'.join(r.rsplit(',', 1)[0] for r in rows) + '\n')
    status, out, err = run_cli('seastate', '--input', alone, '--step', '450', '--format', 'csv')
    assert status == 0, err
    assert 'no yaw_rad column' in err and "estimates are the roll spectrum's alone" in err
    assert len(list(csv.DictReader(io.StringIO(out)))) == len(table)
