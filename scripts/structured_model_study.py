"""Issue 26, *Closing the gap*: how much of the forecast's distance to the best linear predictor is the shape of
the wave components (docs/kalman.md). A study, not the product: none of the package's filters or models is used
(numpy and scipy; ``--package-truth`` takes the package's independent truth simulator and its vessel data).

On a LINEAR roll truth -- phi'' + 2 zeta w0 phi' + w0^2 phi = f, f with the spectrum w^4 S_JONSWAP (the roll
moment of long beam waves goes with the wave slope), a sum of 3000 random-phase sines, IMU noise 0.5 deg at
2 Hz, roll 5 deg RMS -- three Kalman filters are given the same exact knowledge (w0, zeta, the excitation
spectrum) and compared with the best linear predictor of the same noisy samples:

* ``phasorK``: K independent phasor components placed at the quantiles of the exact response spectrum, each
  with the power of its cell and a decay of half its width (the package's spectral filter's component shape,
  without its adaptation);
* ``structN``: the roll's own second-order mechanics driven by an N-th order rational wave-shaping filter
  (N / 2 cascaded band-pass sections s / (s^2 + 2 l w s + w^2)) fitted to the excitation spectrum by least
  squares on its logarithm;
* ``blp``: the direct h-step least-squares predictor on the last 64 samples (32 s), fitted on an independent
  20,000 s record of the same sea (the limit of issue 26).

Scored like kf-eval: against the noisy sample at the target, origins from 128 s of each 600 s run.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python scripts/structured_model_study.py [--peaks 0.5,0.74,1.0]
        [--seed 0] [--runs 4] [--orders 2,4,6] [--components 14,24]
        [--package-truth jonswap-0.75 [--sections 0,2,3] [--spectrum truth|model]]
"""
from __future__ import annotations

import argparse

import numpy as np
import scipy.linalg as sl
import scipy.optimize as so

W0, ZETA = 0.74, 0.06            # the truth's roll natural frequency (rad/s) and damping ratio
GAMMA = 3.3
DT = 0.5                         # s: the samples (2 Hz)
NOISE = np.radians(0.5)          # rad: the IMU's noise
ROLL_STD = np.radians(5.0)       # rad
LAGS = 64                        # the BLP's samples
HORIZONS = {5.0: 10, 10.0: 20}   # s -> samples
GRID = np.linspace(0.2, 2.5, 4000)


def jonswap_shape(w, wp):
    """The JONSWAP shape (peak ``wp`` rad/s, gamma 3.3), unnormalized."""
    s = np.where(w < wp, 0.07, 0.09)
    r = np.exp(-(w - wp) ** 2 / (2 * s ** 2 * wp ** 2))
    return w ** -5.0 * np.exp(-1.25 * (wp / w) ** 4) * GAMMA ** r


def spectra(wp):
    """(excitation, roll response) spectra on GRID, scaled to the roll's ROLL_STD."""
    sf = jonswap_shape(GRID, wp) * GRID ** 4
    sr = np.abs(1.0 / (W0 ** 2 - GRID ** 2 + 2j * ZETA * W0 * GRID)) ** 2 * sf
    scale = ROLL_STD ** 2 / np.trapezoid(sr, GRID)
    return sf * scale, sr * scale


def simulate(sr, duration, rng, sines=3000):
    """The true roll at DT from the response spectrum ``sr``: random-phase sines, random frequencies."""
    w = np.sort(rng.uniform(GRID[0], GRID[-1], sines))
    amp = np.sqrt(2 * np.interp(w, GRID, sr) * (GRID[-1] - GRID[0]) / sines)
    phase = rng.uniform(0, 2 * np.pi, sines)
    t = np.arange(0, duration, DT)
    x = np.zeros_like(t)
    for k in range(0, sines, 500):
        x += (amp[k:k + 500, None] * np.cos(np.outer(w[k:k + 500], t) + phase[k:k + 500, None])).sum(0)
    return x


def lagged(z, h):
    """(regressors (N, LAGS), target indices) of the h-step predictor."""
    x = np.stack([z[LAGS - 1 - j: len(z) - h - j] for j in range(LAGS)], 1)
    return x, np.arange(LAGS - 1 + h, len(z))


def kalman_forecasts(z, a, qc, hrow, steps):
    """{steps: forecasts aligned with their targets} of the filter (A, Qc) on the samples ``z``."""
    n = len(a)
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n], m[:n, n:], m[n:, n:] = -a, qc, a.T
    e = sl.expm(m * DT)                        # Van Loan
    phi = e[n:, n:].T
    q = phi @ e[:n, n:]
    q = 0.5 * (q + q.T)
    p = sl.solve_continuous_lyapunov(a, -qc)   # the stationary prior
    x = np.zeros(n)
    ahead = {s: hrow @ np.linalg.matrix_power(phi, s) for s in steps}
    out = {s: np.full(len(z), np.nan) for s in steps}
    for i, zi in enumerate(z):
        x, p = phi @ x, phi @ p @ phi.T + q
        ph = p @ hrow
        k = ph / (hrow @ ph + NOISE ** 2)
        x = x + k * (zi - hrow @ x)
        p = p - np.outer(k, ph)
        for s in steps:
            if i + s < len(z):
                out[s][i + s] = ahead[s] @ x
    return out


def phasor_bank(sr, k):
    """(A, Qc, H) of ``k`` phasor components on the response spectrum's quantiles."""
    cdf = np.cumsum(sr)
    edges = np.interp(np.linspace(0, 1, k + 1), cdf / cdf[-1], GRID)
    wk, bk = 0.5 * (edges[1:] + edges[:-1]), 0.5 * (edges[1:] - edges[:-1])
    vk = [np.trapezoid(sr[(GRID >= lo) & (GRID < hi)], GRID[(GRID >= lo) & (GRID < hi)])
          for lo, hi in zip(edges[:-1], edges[1:])]
    a, qc, hrow = np.zeros((2 * k, 2 * k)), np.zeros((2 * k, 2 * k)), np.zeros(2 * k)
    for j in range(k):
        i = 2 * j
        a[i:i + 2, i:i + 2] = [[-bk[j], -wk[j]], [wk[j], -bk[j]]]
        qc[i, i] = qc[i + 1, i + 1] = 2 * bk[j] * vk[j]
        hrow[i] = 1.0
    return a, qc, hrow


def structured(sf, wp, order, rng):
    """(A, Qc, H, the log-spectrum fit's RMS) of the roll mechanics driven by an ``order`` shaping filter."""
    return fit_chain(sf, GRID, order // 2, wp, rng, resonator=(W0, ZETA), restarts=6, spacing=0.1, damping=0.1)


def realize(w, lam, bands, gain):
    """(A, Qc, H) of white noise of intensity gain^2 -> the band-pass sections ``bands`` [(w_j, l_j)] -> the
    low-pass resonator (w, lam), whose position is the output: states [x, x', (y_j, y_j') per section].
    """
    n = 2 + 2 * len(bands)
    a, b = np.zeros((n, n)), np.zeros(n)
    a[0, 1], a[1, 0], a[1, 1] = 1.0, -w ** 2, -2 * lam * w
    for j, (wj, lj) in enumerate(bands):
        i = 2 + 2 * j
        a[i, i + 1], a[i + 1, i], a[i + 1, i + 1] = 1.0, -wj ** 2, -2 * lj * wj
        if j == 0:
            b[i + 1] = gain                    # white noise into the first section
        else:
            a[i + 1, i - 1] = 1.0              # the previous section's output (its velocity state)
    if bands:
        a[1, n - 1] = 1.0                      # the last section's output drives the resonator
    else:
        b[1] = gain
    hrow = np.zeros(n)
    hrow[0] = 1.0
    return a, np.outer(b, b), hrow


def fit_chain(spectrum, grid, sections, w_start, rng, resonator=None, restarts=8, spacing=0.15, damping=0.15):
    """(A, Qc, H, log-fit RMS) of :func:`realize`'s chain, fitted to ``spectrum`` on ``grid`` by least squares on
    the logarithm, the best of ``restarts`` random starts (band-pass sections started ``spacing`` apart about
    ``w_start`` with damping ``damping``). With ``resonator`` (w, lam) fixed, the fit is of the band-pass sections
    alone (the excitation) and the resonator is put after them; without, the resonator is fitted too, and the
    spectrum is the chain's output's.
    """
    keep = spectrum > 1e-3 * spectrum.max()
    free = resonator is None
    first = 3 if free else 1                       # params: gain [, log w, log lam], (log w_j, log l_j) per section

    def model(params):
        if free:
            w, lam = np.exp(params[1]), np.exp(params[2])
            g = np.exp(params[0]) / (w ** 2 - grid ** 2 + 2j * lam * w * grid)
        else:
            g = np.full(len(grid), np.exp(params[0]), complex)
        for j in range(sections):
            wj, lj = np.exp(params[first + 2 * j]), np.exp(params[first + 1 + 2 * j])
            g = g * (1j * grid / (wj ** 2 - grid ** 2 + 2j * lj * wj * grid))
        return np.abs(g) ** 2

    def residual(params):
        return np.log(model(params)[keep]) - np.log(spectrum[keep])

    best = None
    for _ in range(restarts):
        start = [np.log(np.sqrt(spectrum.max())) + rng.normal(0, 1)]
        if free:
            start += [np.log(w_start) + rng.normal(0, 0.05), np.log(0.06) + rng.normal(0, 0.3)]
        for j in range(sections):
            start += [np.log(w_start * (1 + spacing * (j - (sections - 1) / 2))) + rng.normal(0, 0.05),
                      np.log(damping) + rng.normal(0, 0.3)]
        fit = so.least_squares(residual, start)
        best = fit if best is None or fit.cost < best.cost else best
    params = best.x
    bands = [(np.exp(params[first + 2 * j]), np.exp(params[first + 1 + 2 * j])) for j in range(sections)]
    w, lam = (np.exp(params[1]), np.exp(params[2])) if free else resonator
    a, qc, hrow = realize(w, lam, bands, np.exp(params[0]))
    return a, qc, hrow, float(np.sqrt(np.mean(residual(params) ** 2)))


def package_truth_study(name, seed, runs, sections, components, spectrum='truth'):
    """The same comparison on the package's own kf-eval truth ``name`` (truth/rk4_truth.py: the coupled roll
    and yaw of the default vessel, quadratic roll damping): every filter is given the truth's roll spectrum
    estimated from a 20,000 s noise-free record (Welch), as the BLP is given that record's noisy samples.
    """
    from scipy.signal import welch

    from rollyaw_ros.analysis.scenarios import SCENARIOS, simulate_scenario
    from rollyaw_ros.io.vessel_file import default_vessel, node_vessel
    rng = np.random.default_rng(seed)
    vessel, sc = default_vessel(), SCENARIOS[name]
    model_vessel = node_vessel()                  # the paper vessel with its viscous block: the node's model
    long = simulate_scenario(vessel, sc, 20000.0, 1.0 / DT, 1, rng, NOISE, NOISE, 1)
    roll, z_long = long.roll[:, 0], long.roll_meas[:, 0]
    f, pxx = welch(roll - roll.mean(), fs=1.0 / DT, nperseg=1024)
    grid = 2 * np.pi * f[1:]
    sr = pxx[1:] / (2 * np.pi)                      # one-sided, per rad/s
    sr = np.interp(GRID, grid, sr)                  # on the fine grid (the bank's cells are narrower than Welch's)
    grid = GRID
    if spectrum == 'model':                         # what the package's model says instead: |Z4c|^2 S of the told sea
        import rollyaw_ros.core as ry
        _, hs, tp, gamma = sc.told(0.0)
        sea = ry.SpectralSea(hs=hs, tp=tp, gamma=gamma)
        lo, hi = vessel.omega_range
        inside = (grid >= lo) & (grid <= hi)
        eq, _ = ry.equivalent_vessel(model_vessel, sea)
        rao = ry.compute_rao(eq.coefficients(grid[inside]))
        sr = np.full(len(grid), 1e-12 * float(sr.max()))
        sr[inside] = np.maximum(np.abs(rao.Z4c) ** 2 * sea.spectrum(grid[inside]), 1e-12 * float(sr.max()))
    coef = {h: np.linalg.lstsq(lagged(z_long, s)[0], z_long[LAGS - 1 + s:], rcond=None)[0]
            for h, s in HORIZONS.items()}
    models = {f'phasor{k}': phasor_bank(sr, k) for k in components}
    fits = {}
    peak = float(grid[np.argmax(sr)])
    for m in sections:
        a, qc, hrow, fits[m] = fit_chain(sr, grid, m, peak, rng)
        models[f'cascade{2 + 2 * m}'] = (a, qc, hrow)
    errors = {k: {h: [] for h in HORIZONS} for k in [*models, 'blp', 'zero']}
    first = int(128.0 / DT)
    test = simulate_scenario(vessel, sc, 600.0, 1.0 / DT, runs, rng, NOISE, NOISE, 1)
    for r in range(runs):
        z = test.roll_meas[:, r]
        for h, s in HORIZONS.items():
            x, idx = lagged(z, s)
            keep = idx >= first
            errors['blp'][h].append(x[keep] @ coef[h] - z[idx[keep]])
            errors['zero'][h].append(z[first:] - z_long.mean())
        for k, (a, qc, hrow) in models.items():
            out = kalman_forecasts(z - z_long.mean(), a, qc, hrow, list(HORIZONS.values()))
            for h, s in HORIZONS.items():
                e = out[s][first:] + z_long.mean() - z[first:]
                errors[k][h].append(e[np.isfinite(e)])
    rms = {k: {h: float(np.degrees(np.sqrt(np.mean(np.concatenate(v) ** 2)))) for h, v in d.items()}
           for k, d in errors.items()}
    return rms, fits


def study(wp, seed, runs, orders, components):
    """RMS errors (deg) per model and horizon for the sea peaked at ``wp`` rad/s."""
    rng = np.random.default_rng(seed)
    sf, sr = spectra(wp)
    z_long = simulate(sr, 20000.0, rng)
    z_long = z_long + rng.normal(0, NOISE, len(z_long))
    coef = {h: np.linalg.lstsq(lagged(z_long, s)[0], z_long[LAGS - 1 + s:], rcond=None)[0]
            for h, s in HORIZONS.items()}
    models = {f'phasor{k}': phasor_bank(sr, k) for k in components}
    fits = {}
    for order in orders:
        a, qc, hrow, fits[order] = structured(sf, wp, order, rng)
        models[f'struct{order}'] = (a, qc, hrow)
    errors = {name: {h: [] for h in HORIZONS} for name in [*models, 'blp', 'zero']}
    first = int(128.0 / DT)
    for _ in range(runs):
        z = simulate(sr, 600.0, rng)
        z = z + rng.normal(0, NOISE, len(z))
        for h, s in HORIZONS.items():
            x, idx = lagged(z, s)
            use = idx >= first
            errors['blp'][h].append(x[use] @ coef[h] - z[idx[use]])
            errors['zero'][h].append(z[first:])
        for name, (a, qc, hrow) in models.items():
            out = kalman_forecasts(z, a, qc, hrow, list(HORIZONS.values()))
            for h, s in HORIZONS.items():
                e = out[s][first:] - z[first:]
                errors[name][h].append(e[np.isfinite(e)])
    rms = {name: {h: float(np.degrees(np.sqrt(np.mean(np.concatenate(v) ** 2)))) for h, v in d.items()}
           for name, d in errors.items()}
    return rms, fits


def main():
    """Print one table per sea: each model's 5 s and 10 s RMS and its ratio to the BLP."""
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--peaks', default='0.5,0.74,1.0', help='sea peak frequencies, rad/s')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--runs', type=int, default=4, help='600 s runs per sea')
    ap.add_argument('--orders', default='2,4,6', help='shaping-filter orders (even)')
    ap.add_argument('--components', default='14,24', help='phasor bank sizes')
    ap.add_argument('--package-truth', default='', help="kf-eval scenarios of the package's own truth "
                    "(e.g. jonswap-0.5,jonswap-0.75,jonswap-1.0) instead of the linear one")
    ap.add_argument('--sections', default='0,2,3', help='band-pass sections after the resonator (package truth)')
    ap.add_argument('--spectrum', choices=('truth', 'model'), default='truth',
                    help="package truth: the filters' roll spectrum from the truth's long record, or the node's "
                         "model (|Z4c|^2 S of the told sea, the viscous vessel linearized at it)")
    args = ap.parse_args()
    components = [int(v) for v in args.components.split(',')]
    if args.package_truth:
        for i, name in enumerate(args.package_truth.split(',')):
            rms, fits = package_truth_study(name, args.seed + i, args.runs,
                                            [int(v) for v in args.sections.split(',')], components, args.spectrum)
            print(f'# {name} (rollyaw_ros.truth.rk4_truth, default vessel), seed {args.seed + i}, {args.runs} x 600 s '
                  'from 128 s; cascade fits (log-spectrum RMS): '
                  + ', '.join(f'{2 + 2 * m} states {f:.3f}' for m, f in fits.items()))
            _table(rms)
        return
    for i, wp in enumerate(float(v) for v in args.peaks.split(',')):
        rms, fits = study(wp, args.seed + i, args.runs, [int(v) for v in args.orders.split(',')],
                          [int(v) for v in args.components.split(',')])
        print(f'# sea peak {wp:g} rad/s (roll natural frequency {W0:g}), seed {args.seed + i}, '
              f'{args.runs} x 600 s from 128 s; shaping fits (log-spectrum RMS): '
              + ', '.join(f'order {o} {f:.3f}' for o, f in fits.items()))
        _table(rms)


def _table(rms):
    print('model      | 5 s deg | / BLP | 10 s deg | / BLP')
    for name, d in rms.items():
        print(f'{name:10s} | {d[5.0]:7.3f} | {d[5.0] / rms["blp"][5.0]:5.3f} | {d[10.0]:8.3f} | '
              f'{d[10.0] / rms["blp"][10.0]:5.3f}')


if __name__ == '__main__':
    main()
