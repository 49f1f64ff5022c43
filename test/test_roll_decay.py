"""Roll-decay analysis (issue 23, item 5; docs/decay.md) against an independent truth.

The synthetic decays come from ``rollyaw_ros.truth.roll_decay_truth`` (scipy solve_ivp, DOP853, of
I phi'' + B1 phi' + B2 |phi'| phi' + C (phi - phi_eq) = M), which shares no code with the analysis (LSODA
with sensitivity equations, its own extremum search and fits). Every record is seeded; each test runs in a
few seconds.
"""
import json
import math

import numpy as np
import pytest
from test_support import run_cli
from test_unit_names import dimension, split_unit

from rollyaw_ros.identification.roll_decay import DecayOptions, analyze_decay, summary
from rollyaw_ros.identification.roll_decay_fits import HARMONIC_Q, DecayError, fit_decrement
from rollyaw_ros.io.decay_file import DecayFileError, load_decay_csv, write_decay_csv
from rollyaw_ros.truth.roll_decay_truth import DecayTruth, simulate

DEG = math.pi / 180.0

# (undamped period s, linear zeta, q = B2/I 1/rad, noise deg, release, offset deg, drift deg/s, release deg)
CASES = {
    'model-instant': (1.2, 0.02, 0.6, 0.02, 'instant', 0.3, 0.0, 15.0),
    'model-ramp-drift': (2.0, 0.01, 1.2, 0.03, 'ramp', -0.5, 0.004, 12.0),
    'model-forced': (3.0, 0.04, 0.3, 0.02, 'forced', 0.0, 0.0, 15.0),
    'full-scale-ramp': (12.0, 0.03, 0.8, 0.05, 'ramp', 1.0, -0.002, 18.0),
    'full-scale-lightly-damped': (18.0, 0.008, 0.25, 0.02, 'instant', -0.2, 0.001, 10.0),
}


def _record(case, seed=1, samples_per_period=50, cycles=None):
    T, zeta, q, noise, release, offset, drift, phi0 = CASES[case]
    truth = DecayTruth.from_nondimensional(T, zeta, q, inertia=2.0e9)
    zeq = zeta + HARMONIC_Q * q * phi0 * DEG
    cycles = cycles or min(30.0, max(12.0, 2.2 / zeq))
    t, measured, true = simulate(truth, phi0 * DEG, cycles * T, T / samples_per_period, release=release,
                                 hold=1.5 * T, release_time=0.2 * T, forced_cycles=4, offset=offset * DEG,
                                 drift=drift * DEG, noise_std=noise * DEG, quantum=0.01 * DEG, seed=seed)
    return truth, t, measured


@pytest.mark.parametrize('case', sorted(CASES))
def test_synthetic_decays_recover_linear_and_quadratic_damping(case):
    truth, t, roll = _record(case)
    # the two-term model (the cubic one on these decays: test_quadratic_decays_keep_no_cubic_term)
    a = analyze_decay(t, roll, DecayOptions(cubic=False))
    w0 = truth.omega0
    q_true = truth.b2 / truth.inertia
    rec = a.record
    assert rec.converged, rec.message
    # the whole-record fit: B1 (through zeta) and B2 (through q) within 5 %, w0 within 0.2 %
    assert rec.zeta == pytest.approx(truth.zeta, rel=0.05)
    assert rec.q == pytest.approx(q_true, rel=0.05)
    assert rec.omega0 == pytest.approx(w0, rel=2e-3)
    # and the decrement curve: a = pi zeta, b = (4/3) q (half cycle)
    assert a.decrement.zeta == pytest.approx(truth.zeta, rel=0.05)
    assert a.decrement.q == pytest.approx(q_true, rel=0.05)
    # the natural period: the fit's damped period within 1 % of the zero-crossing period, both of the truth's
    td_true = 2 * math.pi / (w0 * math.sqrt(1 - truth.zeta ** 2))
    assert rec.damped_period == pytest.approx(a.period_zc, rel=0.01)
    assert a.period_zc == pytest.approx(td_true, rel=0.01)
    assert a.period_peaks == pytest.approx(td_true, rel=0.01)
    # both fitted models reproduce the measured peaks within 5 %
    assert np.nanmax(np.abs(a.peak_errors['record'])) < 0.05
    assert np.nanmax(np.abs(a.peak_errors['decrement'])) < 0.05
    assert np.count_nonzero(np.isfinite(a.peak_errors['record'])) == a.peaks_t.size
    # the equilibrium (static heel, drift) is found
    c0, c1, t_ref = a.offset
    _, _, _, _, _, offset, drift, _ = CASES[case]
    assert c0 + c1 * (0 - t_ref) == pytest.approx(offset * DEG, abs=0.05 * DEG + abs(drift) * DEG * 2)


def test_release_is_found_after_a_hold_and_after_a_forced_build_up():
    truth, t, roll = _record('model-ramp-drift')
    a = analyze_decay(t, roll, DecayOptions(cubic=False))    # the release only: no cubic model needed
    T = 2 * math.pi / truth.omega0
    assert a.held_release
    assert a.release_t == pytest.approx(1.5 * T, abs=0.3 * T)          # the heel was held 1.5 T, then removed
    assert a.peaks_t[0] > 1.5 * T
    truth, t, roll = _record('model-forced')
    a = analyze_decay(t, roll, DecayOptions(cubic=False))
    T = 2 * math.pi / truth.omega0
    assert not a.held_release
    assert a.release_t >= 3.5 * T                                     # the forcing ran 4 periods


def test_exact_relations_on_linear_and_quadratic_decays():
    """A = pi zeta for a linear decay; and zeta_eq(phi_a) = zeta + (4 / 3 pi) q phi_a is the local half-cycle
    decrement dphi / (pi phi_m) of the truth's own peaks (no fit involved) within 3 % (first order in the damping).
    """
    for zeta, q in ((0.03, 0.0), (0.005, 0.5), (0.02, 1.0)):
        truth = DecayTruth.from_nondimensional(2.0, zeta, q)
        t, roll, _ = simulate(truth, 15 * DEG, 40.0, 0.01)
        a = analyze_decay(t, roll, DecayOptions(record_fit=False))
        d = a.decrement
        local = d.dphi / (math.pi * d.phi_m)
        assert local == pytest.approx(zeta + HARMONIC_Q * q * d.phi_m, rel=0.03)
        if q == 0:
            assert d.a == pytest.approx(math.pi * zeta, rel=0.01)
            assert abs(d.b) < 0.05 * d.a / (15 * DEG)


def test_decrement_fit_closed_form_and_covariance():
    """Amplitudes that follow dphi = a phi_m + b phi_m^2 exactly give a, b back; with noise on the peaks the
    GLS sigmas match the Monte Carlo spread within a factor 1.5.
    """
    a_true, b_true = 0.06, 0.4
    amp = [0.25]
    for _ in range(25):                        # solve A1 = A0 - a m - b m^2 with m = (A0 + A1) / 2
        a0 = amp[-1]
        amp.append(optimize_next(a0, a_true, b_true))
    amp = np.array(amp)
    fit = fit_decrement(amp)
    assert fit.a == pytest.approx(a_true, rel=1e-9)
    assert fit.b == pytest.approx(b_true, rel=1e-9)
    rng = np.random.default_rng(7)
    est, sig = [], []
    for _ in range(300):
        f = fit_decrement(amp + 2e-4 * rng.standard_normal(amp.size))
        est.append((f.a, f.b))
        sig.append(np.sqrt(np.diag(f.cov)))
    spread = np.std(np.array(est), axis=0)
    reported = np.sqrt(np.mean(np.array(sig) ** 2, axis=0))
    assert np.all(reported / spread > 1 / 1.5) and np.all(reported / spread < 1.5)


def optimize_next(a0, a, b):
    """A1 with A0 - A1 = a m + b m^2, m = (A0 + A1) / 2 (the root near A0)."""
    # m = (A0 + A1)/2 -> A1 = 2m - A0; A0 - (2m - A0) = a m + b m^2 -> b m^2 + (a + 2) m - 2 A0 = 0
    m = (-(a + 2) + math.sqrt((a + 2) ** 2 + 8 * b * a0)) / (2 * b)
    return 2 * m - a0


def test_record_fit_sigmas_cover_the_truth_over_seeds():
    """Monte Carlo over noise seeds: the whole-record fit's 1-sigma of zeta and q is not smaller than the
    spread of the estimates (the residual-correlation inflation keeps it honest), and the estimates centre
    on the truth within 2 %.
    """
    T, zeta, q = 1.5, 0.015, 0.8
    truth = DecayTruth.from_nondimensional(T, zeta, q)
    z_est, q_est, z_sig, q_sig = [], [], [], []
    for seed in range(5):
        t, roll, _ = simulate(truth, 12 * DEG, 12 * T, T / 25, noise_std=0.05 * DEG, seed=seed)
        rec = analyze_decay(t, roll, DecayOptions(cubic=False)).record
        z_est.append(rec.zeta)
        q_est.append(rec.q)
        z_sig.append(rec.sigma('zeta'))
        q_sig.append(rec.sigma('q'))
    assert np.mean(z_est) == pytest.approx(zeta, rel=0.02)
    assert np.mean(q_est) == pytest.approx(q, rel=0.02)
    assert np.mean(z_sig) >= 0.7 * np.std(z_est, ddof=1)
    assert np.mean(q_sig) >= 0.7 * np.std(q_est, ddof=1)


def test_uneven_sampling_and_short_gaps_are_handled_long_gaps_refused():
    truth, t, roll = _record('model-instant')
    rng = np.random.default_rng(3)
    keep = np.sort(rng.choice(t.size, int(0.8 * t.size), replace=False))     # uneven sampling
    tt, rr = t[keep], roll[keep].copy()
    rr[200:203] = np.nan                                                     # a short NaN gap
    a = analyze_decay(tt, rr)
    assert a.resampled
    assert a.record.zeta == pytest.approx(truth.zeta, rel=0.05)
    assert a.record.q == pytest.approx(truth.b2 / truth.inertia, rel=0.05)
    rr = roll.copy()
    rr[300:340] = np.nan                                                     # 0.8 of a period
    with pytest.raises(DecayError, match='gap of .* longer than a tenth of the roll period'):
        analyze_decay(t, rr)


def test_too_few_peaks_and_no_oscillation_are_refused():
    truth = DecayTruth.from_nondimensional(2.0, 0.3, 2.0)                    # dead in two swings
    t, roll, _ = simulate(truth, 10 * DEG, 20.0, 0.02, noise_std=0.05 * DEG)
    with pytest.raises(DecayError, match='too few free-decay extrema|only .* extrema'):
        analyze_decay(t, roll)
    with pytest.raises(DecayError, match='constant|does not oscillate'):
        analyze_decay(np.arange(100.0), np.zeros(100))


def _write(tmp_path, case='full-scale-ramp', name='decay.csv', **kw):
    truth, t, roll = _record(case, **kw)
    path = tmp_path / name
    write_decay_csv(path, t, roll, header='synthetic decay (test)')
    return truth, path


def test_cli_formats_plot_and_units(tmp_path):
    truth, path = _write(tmp_path)
    status, out, err = run_cli('decay', '--input', path, '--no-progress', '--c44', truth.c44, '--no-record-fit')
    assert status == 0, err
    assert '# period_zero_crossing_s:' in out and 'zeta_eq_decrement' in out and 'B44_eq_kg_m2_per_s' in out
    lines = [ln for ln in out.splitlines() if not ln.startswith('#')]
    assert len(lines) == 4                                                   # header + 5, 10, 15 deg
    status, out, err = run_cli('decay', '--input', path, '--format', 'csv', '--no-progress', '--amplitudes', '4,8',
                               '--no-record-fit')
    assert status == 0, err
    head, *rows = out.strip().splitlines()
    assert len(rows) == 2 and head.startswith('amplitude_deg,amplitude_rad')
    status, out, err = run_cli('decay', '--input', path, '--format', 'csv', '--rows', 'peaks', '--no-progress',
                               '--no-record-fit')
    assert status == 0, err
    assert out.splitlines()[0].startswith('t_s,roll_rad,roll_deg,amplitude_rad,decrement_rad')
    plot = tmp_path / 'decay.png'
    status, out, err = run_cli('decay', '--input', path, '--format', 'json', '--no-progress', '--plot', plot,
                               '--gm', 2.0, '--volume', truth.c44 / (1025 * 9.81 * 2.0))
    assert status == 0, err
    doc = json.loads(out)
    assert plot.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and plot.stat().st_size > 20_000
    s = doc['summary']
    assert s['C44_N_m_per_rad'] == pytest.approx(truth.c44, rel=1e-9)
    assert s['B44_linear_kg_m2_per_s'] == pytest.approx(truth.b1, rel=0.05)
    assert s['B44q_N_m_s2'] == pytest.approx(truth.b2, rel=0.05)
    assert s['I44_plus_A44_kg_m2'] == pytest.approx(truth.inertia, rel=0.005)
    assert len(doc['peaks']) == s['peaks'] and len(doc['amplitudes']) == 3
    expected = {'t': {'s': 1}, 'roll': {'rad': 1}, 'amplitude': {'rad': 1}, 'decrement': {'rad': 1},
                'B44_eq': {'kg': 1, 'm': 2, 's': -1}, 'B44_eq_sigma': {'kg': 1, 'm': 2, 's': -1},
                'B44_linear': {'kg': 1, 'm': 2, 's': -1}, 'B44q': {'kg': 1, 'm': 2},
                'C44': {'kg': 1, 'm': 2, 's': -2, 'rad': -1}, 'I44_plus_A44': {'kg': 1, 'm': 2},
                'period_zero_crossing': {'s': 1}, 'omega0': {'rad': 1, 's': -1}, 'drift': {'rad': 1, 's': -1},
                'decrement_b': {'rad': -1}, 'record_q': {'rad': -1}, 'release_t': {'s': 1},
                'decrement3_c': {'rad': -2}, 'record3_q3': {'s': 1, 'rad': -2}, 'record3_k3': {'rad': -2},
                'backbone_k3': {'rad': -2}, 'B44_cubic': {'kg': 1, 'm': 2, 's': 1},
                'C44_cubic': {'kg': 1, 'm': 2, 's': -2, 'rad': -3}, 'period_record3': {'s': 1}}
    names = list(s) + list(doc['peaks'][0]) + list(doc['amplitudes'][0])
    checked = 0
    for name in names:
        quantity, dim = split_unit(name)
        quantity = quantity.removesuffix('_sigma') if quantity not in expected else quantity
        if quantity in expected:
            assert dim == expected[quantity], name
            checked += 1
    assert checked >= 20
    status, out, err = run_cli('decay', '--input', path, '--no-progress', '--no-cubic', '--no-record-fit')
    assert status == 0, err
    assert '# decrement_a:' in out and 'decrement3' not in out and 'zeta_eq_record3' not in out
    assert dimension('N_m_s2') == {'kg': 1, 'm': 2}


def test_cli_model_scale_and_out_viscous_loads_into_a_vessel(tmp_path, vessel):
    """A full-scale decay of the default vessel (its C44, I44 + A44(wn) and table B44 at wn, plus a known extra
    linear and quadratic viscous damping), written at model scale 1:25: the written block loads with the
    vessel file's reader and holds the extra damping within 5 %.
    """
    import yaml

    from rollyaw_ros.core.damping import roll_natural_frequency
    from rollyaw_ros.io.vessel_file import vessel_from_dict, vessel_to_dict
    wn = roll_natural_frequency(vessel)
    coef = vessel.coefficients(np.atleast_1d(wn), out_of_range='clamp')
    m44, b44 = float(coef.m44[0]), float(coef.B44[0])
    extra_linear = 0.02 * 2 * math.sqrt(vessel.C44 * m44)
    b2 = 0.8 * m44
    truth = DecayTruth(m44, b44 + extra_linear, b2, vessel.C44)
    T = 2 * math.pi / truth.omega0
    t, roll, _ = simulate(truth, 15 * DEG, 14 * T, T / 40, noise_std=0.02 * DEG, seed=4)
    lam = 25.0
    path = tmp_path / 'model.csv'
    write_decay_csv(path, t / math.sqrt(lam), roll)
    block = tmp_path / 'viscous.yaml'
    status, out, err = run_cli('decay', '--input', path, '--scale', lam, '--vessel', 'baghfalaki2012_150m.yaml',
                               '--out-viscous', block, '--format', 'json', '--no-progress')
    assert status == 0, err
    s = json.loads(out)['summary']
    assert s['period_zero_crossing_s'] == pytest.approx(T / math.sqrt(1 - truth.zeta ** 2), rel=0.01)
    assert abs(s['I44_plus_A44_decay_vs_file']) < 0.01
    doc = yaml.safe_load(block.read_text())
    spec = doc['viscous_roll_damping']
    assert spec['quadratic'] == pytest.approx(b2, rel=0.05)
    assert spec['linear'] == pytest.approx(extra_linear, rel=0.05)
    base = vessel_to_dict(vessel)
    loaded = vessel_from_dict({**base, 'viscous_roll_damping': spec}, source='test')
    assert loaded.viscous.B44q == pytest.approx(spec['quadratic'], rel=1e-12)
    assert np.allclose(loaded.table['B44_visc'] - vessel.table['B44_visc'], spec['linear'])


def test_roll_deg_column_is_read(tmp_path):
    truth, t, roll = _record('model-instant')
    path = tmp_path / 'deg.csv'
    rows = ''.join(f'{a!r},{math.degrees(b)!r},x\n' for a, b in zip(t.tolist(), roll.tolist()))
    path.write_text('t_s,roll_deg,other\n' + rows)
    rec = load_decay_csv(path)
    assert rec.roll_column == 'roll_deg' and np.allclose(rec.roll, roll)


SECRET = 'hunter2secret'


@pytest.mark.parametrize('text, message', [
    ('', 'no header and no rows'),
    ('time,phi\n1,2\n', 'header must name t_s and one of roll_rad, roll_deg'),
    ('t_s,roll_rad,roll_deg\n0,0,0\n', 'both roll_rad and roll_deg'),
    (f't_s,roll_rad\n0,0.1\n1,{SECRET}\n', 'column roll_rad line 3: not a number'),
    ('t_s,roll_rad\n0,0.1\n1,inf\n', 'must be finite'),
    ('t_s,roll_rad\n0,0.1\n2,0.1\n1,0.1\n', 'line 4: times must be strictly increasing'),
    ('t_s,roll_rad\n0,15\n', 'more than 90 deg (check the unit: roll_rad)'),
    ('t_s,roll_rad\n0,0.1\n1,0.2,3\n', 'line 3 has 3 values, the header 2'),
    ('t_s,roll_rad\n' + ''.join(f'{i},0.1\n' for i in range(5)), 'a roll decay needs at least 20'),
])
def test_bad_files_get_one_line_without_content(tmp_path, text, message):
    path = tmp_path / 'bad.csv'
    path.write_text(text)
    with pytest.raises(DecayFileError, match=message.replace('(', r'\(').replace(')', r'\)')):
        load_decay_csv(path)
    status, out, err = run_cli('decay', '--input', path, '--no-progress')
    assert status == 2 and out == ''
    assert err.startswith('rollyaw: error:') and err.count('\n') == 1 and SECRET not in err


def test_bad_arguments_are_refused(tmp_path):
    _, path = _write(tmp_path)
    for argv, message in ((('--out-viscous', tmp_path / 'v.yaml'), '--out-viscous needs --vessel'),
                          (('--c44', '1e9', '--vessel', 'baghfalaki2012_150m.yaml'), 'give one of'),
                          (('--gm', '2'), '--gm and --volume go together'),
                          (('--amplitudes', '-5'), 'values must be > 0 deg'),
                          (('--amplitudes', '1e308'), 'must be at most 90 deg'),    # before: inf and NaN rows
                          (('--scale', '0.5'), 'must be a finite number in'),
                          (('--plot', tmp_path / 'x.txt'), 'plot file must end in .png, .pdf or .svg')):
        status, out, err = run_cli('decay', '--input', path, '--no-progress', *argv)
        assert status == 2, argv
        assert message in err and err.count('\n') == 1, err
    status, _, err = run_cli('decay', '--input', tmp_path / 'missing.csv')
    assert status == 2 and 'cannot read roll-decay CSV' in err
    truth = DecayTruth.from_nondimensional(2.0, 0.3, 2.0)
    t, roll, _ = simulate(truth, 10 * DEG, 20.0, 0.02, noise_std=0.05 * DEG)
    write_decay_csv(tmp_path / 'dead.csv', t, roll)
    status, _, err = run_cli('decay', '--input', tmp_path / 'dead.csv', '--no-progress')
    assert status == 2 and ('too few free-decay extrema' in err or 'extrema in the record' in err)


def test_summary_without_record_fit():
    truth, t, roll = _record('model-forced')
    a = analyze_decay(t, roll, DecayOptions(record_fit=False))
    s = summary(a, c44=truth.c44)
    assert a.record is None and s['dimensional_from'] == 'decrement'
    assert s['B44q_N_m_s2'] == pytest.approx(truth.b2, rel=0.06)


# the cubic model: (undamped small-amplitude period s, zeta, q 1/rad, q3 = B3/I s/rad^2, k3 = C3/C 1/rad^2,
# noise deg, release, release deg, cycles, samples per period)
CUBIC_CASES = {
    'model-hardening': (2.55, 0.005, 0.05, 0.35, 0.8, 0.01, 'instant', 10.0, 40, 25),
    'full-scale-softening': (15.0, 0.01, 0.1, 1.5, -0.6, 0.01, 'ramp', 15.0, 30, 30),
}


def _cubic_record(case, seed=1):
    T, zeta, q, q3, k3, noise, release, phi0, cycles, spp = CUBIC_CASES[case]
    truth = DecayTruth.from_nondimensional(T, zeta, q, inertia=2.0e9, q3_s_per_rad2=q3, k3_per_rad2=k3)
    t, measured, true = simulate(truth, phi0 * DEG, cycles * T, T / spp, release=release, hold=1.5 * T,
                                 release_time=0.2 * T, noise_std=noise * DEG, quantum=0.01 * DEG, seed=seed)
    return truth, t, measured, true


def _truth_extrema(t, x):
    """Times and |x| of the extrema of a smooth record (parabola through three samples), written here."""
    i = np.nonzero((np.abs(x[1:-1]) >= np.abs(x[:-2])) & (np.abs(x[1:-1]) > np.abs(x[2:])))[0] + 1
    ym, y0, yp = np.abs(x[i - 1]), np.abs(x[i]), np.abs(x[i + 1])
    d = 0.5 * (ym - yp) / (ym - 2 * y0 + yp)
    return t[i] + d * (t[1] - t[0]), y0 - 0.25 * (ym - yp) * d


def _truth_crossings(t, x):
    i = np.nonzero(np.signbit(x[1:]) != np.signbit(x[:-1]))[0]
    return t[i] + x[i] / (x[i] - x[i + 1]) * (t[1] - t[0])


@pytest.mark.parametrize('case', sorted(CUBIC_CASES))
def test_synthetic_cubic_decays_recover_cubic_damping_and_restoring(case):
    """A decay with cubic damping B3 phi'^3 and a cubic restoring C3 phi^3 (stiffening or softening) and noise:
    the cubic model keeps both terms and recovers q3 = B3/I and k3 = C3/C within 5 %; it reproduces the peaks
    within 5 % and its period the truth's zero-crossing period within 1 %.
    """
    truth, t, roll, true = _cubic_record(case)
    a = analyze_decay(t, roll)
    f = a.record3
    w0 = truth.omega0
    q_true, q3_true, k3_true = truth.b2 / truth.inertia, truth.b3 / truth.inertia, truth.c3 / truth.c44
    assert f.converged and f.terms == ('q3', 'k3'), f.message
    assert f.value('q3') == pytest.approx(q3_true, rel=0.05)
    assert f.value('k3') == pytest.approx(k3_true, rel=0.05)
    assert f.value('zeta') == pytest.approx(truth.zeta, rel=0.05)
    assert f.value('omega0') == pytest.approx(w0, rel=2e-3)
    assert f.resolved('q3') and f.resolved('k3') and f.delta_bic < 0
    # the equivalent linear damping by harmonic balance, zeta + (4 / 3 pi) q A + (3/8) q3 w0 A^2, over the range
    amps = np.linspace(a.amplitudes.min(), a.amplitudes.max(), 20)
    zeq = truth.zeta + 4 / (3 * math.pi) * q_true * amps + 3 / 8 * q3_true * w0 * amps ** 2
    assert f.zeta_eq(amps)[0] == pytest.approx(zeq, rel=0.03)
    # the decrement curve's cubic term, c = (3 pi / 8) q3 w0, and the backbone's k3 (first order: 10 %)
    assert a.decrement3.resolved and a.backbone.resolved
    assert a.decrement3.c == pytest.approx(3 * math.pi / 8 * q3_true * w0, rel=0.1)
    assert a.backbone.k3 == pytest.approx(k3_true, rel=0.1)
    # peaks within 5 %; the model's period within 1 % of the zero-crossing period and of the truth's own
    assert np.nanmax(np.abs(a.peak_errors['record3'])) < min(0.05, np.nanmax(np.abs(a.peak_errors['record'])))
    assert np.count_nonzero(np.isfinite(a.peak_errors['record3'])) == a.peaks_t.size
    assert f.period_model == pytest.approx(a.period_zc, rel=0.01)
    zc = _truth_crossings(t, true)
    zc = zc[(zc >= a.peaks_t[0]) & (zc <= a.peaks_t[-1])]
    assert a.period_zc == pytest.approx(np.mean(zc[2:] - zc[:-2]), rel=0.01)
    s = summary(a, c44=truth.c44)
    assert s['record3_terms'] == 'q3,k3'
    assert s['B44_cubic_N_m_s3'] == pytest.approx(truth.b3, rel=0.05)
    assert s['C44_cubic_N_m_per_rad3'] == pytest.approx(truth.c3, rel=0.05)
    assert s['B44q_N_m_s2'] > 0                              # the vessel block's two-term fit is still written


@pytest.mark.parametrize('case', ['model-instant', 'full-scale-ramp'])
def test_quadratic_decays_keep_no_cubic_term(case):
    """Linear plus quadratic damping and a linear restoring: the cubic terms are not resolved and are dropped."""
    _, t, roll = _record(case)
    a = analyze_decay(t, roll)
    assert a.record3.terms == () and 'not resolved' in a.record3.message
    assert not a.decrement3.resolved and not a.backbone.resolved
    s = summary(a)
    assert s['record3_terms'] == 'none' and math.isnan(s['record3_q3_s_per_rad2'])
    assert s['record3_zeta'] == s['record_zeta']


def test_cubic_relations_on_the_truths_own_extrema():
    """No fit: on the truth's own extrema (found here), the half-cycle decrement dphi / (pi phi_m) of a decay with
    cubic damping is zeta + (4 / 3 pi) q phi_m + (3/8) q3 w0 phi_m^2 within 3 %, and with a cubic restoring the
    frequency pi / (half period) rises by (3/8) k3 phi_a^2 within 5 % of the rise.
    """
    truth = DecayTruth.from_nondimensional(2.0, 0.005, 0.2, q3_s_per_rad2=0.5)
    t, roll, _ = simulate(truth, 15 * DEG, 60.0, 0.005)
    _, amp = _truth_extrema(t, roll)
    dphi, phi_m = amp[:-1] - amp[1:], 0.5 * (amp[:-1] + amp[1:])
    w0 = truth.omega0
    assert dphi / (math.pi * phi_m) == pytest.approx(0.005 + 4 / (3 * math.pi) * 0.2 * phi_m
                                                     + 3 / 8 * 0.5 * w0 * phi_m ** 2, rel=0.03)
    truth = DecayTruth.from_nondimensional(2.0, 0.002, 0.0, k3_per_rad2=0.8)
    t, roll, _ = simulate(truth, 15 * DEG, 40.0, 0.005)
    tk, amp = _truth_extrema(t, roll)
    zc = _truth_crossings(t, roll)
    mid = 0.5 * (zc[1:] + zc[:-1])
    k = np.abs(mid[:, None] - tk[None, :]).argmin(axis=1)
    rise = math.pi / np.diff(zc) / (w0 * math.sqrt(1 - 0.002 ** 2)) - 1
    assert rise == pytest.approx(3 / 8 * 0.8 * amp[k] ** 2, rel=0.05)
