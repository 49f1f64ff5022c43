"""One window of binned IMU roll and yaw -> :class:`~rollyaw_ros.identification.result.SeaStateEstimate`.

The checks, in order, each with its reason (``valid`` False): window too short; too many gaps; sampling too slow
for a noise floor; too few frequency bins in the table; too little signal above the noise; energy at
out-of-table frequencies; fit not converged; response dominated by the natural frequency (the wave peak not
separable). The plain roll-response peak is reported whenever there is a spectrum; GM and its verdict
whenever the fit converged (the natural frequency is what a resonance-dominated window measures best).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..core.damping import equivalent_vessel
from ..core.seastate import SpectralSea
from ..core.wave_spectra import jonswap_cumulative
from .fit import WhittleFit, from_x, run_fit
from .imu_spectra import (
    GAP_INTERVALS,
    KERNEL_HALF_BINS,
    MIN_RATE_HZ,
    segment_length,
    smoothing_kernel,
    uniform_record,
    welch_cross,
    welch_spectra,
    welch_statistics,
)
from .response_model import ROLL_PERIOD_RANGE_S, gm_from_natural_frequency, jonswap_any_gamma
from .result import SeaStateEstimate
from .stability import verdict
from .transfer import fit_transfer

if TYPE_CHECKING:
    from ..core.vessel import Vessel

GM_METHODS = ('whittle', 'transfer', 'combined', 'auto')
# Model-adequacy rules of the GM verdict (gm_doubts; docs/seastate.md, 'When the GM says unknown').
CONSISTENCY_SIGMAS = 3.0      # Whittle and transfer GM further apart than this x hypot(sigmas): unknown
RESONANCE_SNR_MIN = 3.0       # the measured roll at wn must exceed this x the noise floor
TRANSFER_CHI2_MAX = 3.0       # the transfer fit's chi^2 per dof above this: its model does not describe the ship
# What the stability message says the GM was read from ('auto' resolves to the method it took).
GM_SOURCES = {'whittle': 'roll (Whittle fit)', 'transfer': 'roll and yaw (transfer function)',
              'combined': 'roll and yaw (Whittle fit and transfer function)',
              'auto': 'roll and yaw (transfer function)'}


@dataclass(frozen=True)
class Options:
    """Analysis options (SI). See :class:`~rollyaw_ros.identification.sea_state_estimator.SeaStateEstimator`.

    Attributes
    ----------
    window : float
        Length of the analysed window, s.
    min_window : float
        Shortest span of IMU data that gives an estimate, s.
    gm_tolerance : float
        Relative GM change beyond which the verdict warns, dimensionless (0.10: 10 %).
    gm_sigmas : float
        How many sigmas the GM change must be from the tolerance for a decided verdict.
    segment : float
        Welch segment length asked for, s.
    rate_hz : float
        Resampling rate when the data's own cannot be told, Hz.
    gamma : float or None
        JONSWAP peak enhancement held fixed; None: fitted in [1, 7].
    use_yaw : bool
        Use the yaw spectrum in the fit (and the transfer GM).
    cross : bool
        True: bivariate likelihood with the roll-yaw cross spectrum.
    max_gap_fraction : float
        Largest fraction of the window without samples, dimensionless.
    min_snr : float
        Smallest roll signal-to-noise ratio in the table band, dimensionless.
    out_of_table_max : float
        Largest response energy outside the table as a fraction of that inside, dimensionless.
    noise_band_factor : float
        The noise floor is read at omega > this x the table's top frequency, dimensionless.
    resonance_tp_sigma : float
        Relative Tp sigma beyond which a wave peak near wn is 'not separable', dimensionless.
    resonance_band : float
        |wp - wn| / wn within which a wave peak counts as 'at resonance', dimensionless.
    gm_method : str
        One of ``GM_METHODS`` ('whittle', 'transfer', 'combined', 'auto'; docs/seastate.md).
    """

    window: float = 1200.0
    min_window: float = 300.0
    gm_tolerance: float = 0.10
    gm_sigmas: float = 2.0
    segment: float = 256.0
    rate_hz: float = 2.0
    gamma: float | None = None           # None: fitted in [1, 7]; a number: held fixed
    use_yaw: bool = True
    cross: bool = False                  # True: bivariate likelihood with the roll-yaw cross spectrum
    max_gap_fraction: float = 0.2
    min_snr: float = 1.0
    out_of_table_max: float = 0.2
    noise_band_factor: float = 1.5       # noise floor from omega > factor x the table's top
    resonance_tp_sigma: float = 0.2      # Tp relative sigma beyond which a wave peak near wn is 'not separable'
    resonance_band: float = 0.15         # |wp - wn| / wn within which a wave peak counts as 'at resonance'
    gm_method: str = 'auto'              # one of GM_METHODS (identification/transfer.py; docs/seastate.md)


def _peak(omega, s, mask):
    """The peak frequency of ``s`` inside ``mask``, refined by a parabola through log s (rad/s)."""
    idx = np.flatnonzero(mask)
    if idx.size < 3:
        return math.nan
    i = idx[int(np.argmax(s[idx]))]
    if i in (idx[0], idx[-1]) or np.any(s[i - 1:i + 2] <= 0):
        return float(omega[i])
    a, b, c = np.log(s[i - 1:i + 2])
    den = a - 2.0 * b + c
    shift = 0.5 * (a - c) / den if den < 0 else 0.0
    return float(omega[i] + np.clip(shift, -0.5, 0.5) * (omega[1] - omega[0]))


def _derived(vessel, fit_model, p):
    """[hs, tp, gamma, gm, wn, zeta_total] of parameters ``p``."""
    zeta, wn = fit_model.natural.damping_ratio(p['gm_factor'], p['zeta_added'], fit_model.b_ref)
    return np.array([p['hs'], p['tp'], p['gamma'], vessel.gm * p['gm_factor'], wn, zeta])


def _sigmas(vessel, res, fit_model):
    """One-sigma of the derived quantities by the delta method on the free parameters' covariance."""
    fixed = {k: v for k, v in res.params.items() if k not in res.free}
    base = _derived(vessel, fit_model, res.params)
    jac = np.zeros((base.size, res.x.size))
    for i in range(res.x.size):
        d = np.zeros_like(res.x)
        d[i] = 1e-4
        jac[:, i] = (_derived(vessel, fit_model, from_x(res.x + d, res.free, fixed))
                     - _derived(vessel, fit_model, from_x(res.x - d, res.free, fixed))) / 2e-4
    var = np.einsum('ij,jk,ik->i', jac, res.cov_x, jac)
    return base, np.sqrt(np.where(var >= 0, var, np.nan))


def _combined(a, b, sigmas=2.0):
    """Inverse-variance mean of two (gm, sigma) if they agree within ``sigmas`` of their difference, else the
    transfer one (b; the less model-dependent).
    """
    (ga, sa), (gb, sb) = a, b
    if not (math.isfinite(sa) and sa > 0 and math.isfinite(ga)):
        return b
    if abs(ga - gb) > sigmas * math.hypot(sa, sb):
        return b
    wa, wb = 1.0 / sa ** 2, 1.0 / sb ** 2
    return (wa * ga + wb * gb) / (wa + wb), 1.0 / math.sqrt(wa + wb)


def _excess(s, noise, mask, d_omega):
    return float(np.sum(s[mask] - noise) * d_omega)


def analyze(vessel: Vessel, t: np.ndarray, roll: np.ndarray, yaw: np.ndarray, now: float, opt: Options,
            count: ArrayLike | None = None) -> SeaStateEstimate:
    """The estimate of the window (now - opt.window, now] of IMU samples or occupied bins.

    The samples or bins (t s their mean sample times, increasing and possibly irregular; roll rad, yaw rad,
    NaN = missing; ``count`` IMU samples per bin, None: one each) are resampled at the data's own rate
    (:func:`~.imu_spectra.uniform_record`).

    Parameters
    ----------
    vessel : Vessel
        The ship (its coefficient table, GM and damping).
    t : numpy.ndarray
        Sample or bin times, s, increasing, shape (N,).
    roll, yaw : numpy.ndarray
        Roll and yaw angles, rad, shape (N,); NaN = missing.
    now : float
        End of the window, s.
    opt : Options
        The analysis options.
    count : array_like or None
        IMU samples per bin, shape (N,); None: one each.

    Returns
    -------
    SeaStateEstimate
        The estimate; ``valid`` False with its ``reason`` when a check of the module docstring fails.
    """
    keep = (t > now - opt.window) & (t <= now)
    t, roll, yaw = t[keep], roll[keep], yaw[keep]
    count = np.asarray(count)[keep] if count is not None else np.ones(t.size, dtype=int)
    rec = uniform_record(t, roll, yaw, count, opt.rate_hz)
    rate = rec.rate if rec is not None else opt.rate_hz
    span = rec.span if rec is not None else 0.0
    samples = int(np.sum(count))
    out = {'time_s': float(now), 'window_s': span, 'samples': samples, 'gm_file_m': vessel.gm,
           'sample_interval_s': rec.interval if rec is not None else math.nan}

    def fail(reason, **more):
        why = reason.split(':')[0]
        status, msg = verdict(math.nan, math.nan, vessel.gm, opt.gm_tolerance, opt.gm_sigmas, span, False, why)
        return SeaStateEstimate(valid=False, reason=reason, stability=status, stability_message=msg,
                                **{**out, **more})

    if span < opt.min_window:
        return fail(f'window too short: {span:.0f} s of IMU data, {opt.min_window:.0f} s needed')
    if rate < MIN_RATE_HZ:
        return fail(f'sampling too slow: a sample every {rec.interval:.3g} s, at most {1 / MIN_RATE_HZ:g} s needed '
                    'to resolve a 5 s roll period')
    roll, yaw = rec.roll, rec.yaw
    roll_gap, yaw_gap = rec.roll_missing / span, rec.yaw_missing / span
    out.update(missing_time_s=rec.roll_missing)
    if roll_gap > opt.max_gap_fraction:
        return fail(f'too many gaps: {100 * roll_gap:.0f} % of the window has no roll sample (time without a '
                    f'sample for more than {GAP_INTERVALS:g} sample intervals of {rec.interval:.3g} s)')
    use_yaw = opt.use_yaw and yaw_gap <= opt.max_gap_fraction and bool(np.all(np.isfinite(yaw)))
    out['heading_used'] = use_yaw
    nper = segment_length(span, opt.segment, rate)
    w, s_roll = welch_spectra(roll, rate, nper, gain=lambda f: rec.power_gain(f, 0))
    _, s_yaw = welch_spectra(yaw, rate, nper, gain=lambda f: rec.power_gain(f, 1)) if use_yaw else (w, None)
    _, nu, r = welch_statistics(roll.size, nper)
    dw = float(w[1] - w[0])
    detrended = roll - np.polyval(np.polyfit(np.arange(roll.size), roll, 1), np.arange(roll.size))
    out.update(heel_rad=float(np.mean(roll)), roll_std_rad=float(np.std(detrended)), degrees_of_freedom=nu,
               segment_s=nper / rate)
    lo, hi = vessel.omega_range
    table = (w >= lo) & (w <= hi)
    out['response_peak_omega_rad_per_s'] = _peak(w, s_roll, table)
    if use_yaw:
        out['yaw_response_peak_omega_rad_per_s'] = _peak(w, s_yaw, table)
    noise_band = (w > opt.noise_band_factor * hi) & (w < 0.8 * math.pi * rate)
    floor = np.mean
    if np.count_nonzero(noise_band) < 4:
        # A slow IMU on a small ship (1 Hz, a table up to 1.9 rad/s): the floor from what lies above the table up
        # to 0.95 x Nyquist, its lower quartile (below the mean of white noise's Welch estimate: never a response
        # skirt read as noise).
        noise_band = (w > hi + 2 * KERNEL_HALF_BINS * dw) & (w < 0.95 * math.pi * rate)
        floor = lambda x: np.percentile(x, 25.0)  # noqa: E731
    if np.count_nonzero(noise_band) < 4:
        return fail(f'sampling too slow for a noise floor: {rate:.3g} Hz, IMU rate at least '
                    f'{(hi + 3 * KERNEL_HALF_BINS * dw) / (0.95 * math.pi):.2g} Hz needed')
    noise = [float(floor(s_roll[noise_band]))] + ([float(floor(s_yaw[noise_band]))] if use_yaw else [])
    out['roll_noise_std_rad'] = math.sqrt(noise[0] * math.pi * rate)
    # The roll's own statistics (no vessel needed): 2 sqrt(m0) and Tz = 2 pi sqrt(m0 / m2) of the measured roll
    # spectrum less its noise floor, below the noise band.
    below = (w > 0) & (w <= opt.noise_band_factor * hi)
    excess_s = np.maximum(s_roll[below] - noise[0], 0.0)
    m0, m2 = float(np.sum(excess_s) * dw), float(np.sum(excess_s * w[below] ** 2) * dw)
    out.update(roll_significant_amplitude_rad=2.0 * math.sqrt(m0),
               roll_tz_s=2.0 * math.pi * math.sqrt(m0 / m2) if m2 > 0 else math.nan)
    band = (w >= lo + KERNEL_HALF_BINS * dw - 1e-9) & (w <= hi - KERNEL_HALF_BINS * dw + 1e-9)
    if np.count_nonzero(band) < 6:
        return fail(f'window too short for the frequency resolution: {np.count_nonzero(band)} frequency bins '
                    'inside the table, 6 needed')
    excess = _excess(s_roll, noise[0], band, dw)
    snr = excess / max(noise[0] * np.count_nonzero(band) * dw, 1e-300)      # a constant roll: 0, not 0/0
    out['signal_to_noise'] = snr
    if not snr >= opt.min_snr:
        return fail(f'too little signal above the noise: roll signal-to-noise {snr:.2g} in the table band, '
                    f'{opt.min_snr:g} needed')
    # Response energy just outside the table (beyond the kernel margin), significant against the noise.
    fractions = []
    for s, n in zip((s_roll, s_yaw) if use_yaw else (s_roll,), noise):
        outside = ((w > hi + KERNEL_HALF_BINS * dw) & (w < opt.noise_band_factor * hi)) | \
            ((w < lo - KERNEL_HALF_BINS * dw) & (w >= 0.5 * lo))
        ex_out = _excess(s, n, outside, dw)
        se = n * dw * math.sqrt(3.0 * np.count_nonzero(outside) * 2.0 / nu)
        fractions.append(ex_out / max(_excess(s, n, band, dw), 1e-300) if ex_out > 3.0 * se else 0.0)
    out['out_of_table_fraction'] = max(fractions)
    if max(fractions) > opt.out_of_table_max:
        return fail(f'energy at out-of-table frequencies: {100 * max(fractions):.0f} % of the in-table response '
                    f'outside [{lo:g}, {hi:g}] rad/s')
    both = lambda f: np.sqrt(rec.power_gain(f, 0) * rec.power_gain(f, 1))  # noqa: E731
    cross_all = welch_cross(roll, yaw, rate, nper, gain=both) if use_yaw else None
    s_cross = cross_all[band] if (use_yaw and opt.cross) else None
    kernel = smoothing_kernel(nper)
    fit = WhittleFit(vessel, w[band], dw, kernel, s_roll[band],
                     s_yaw[band] if use_yaw else None, noise, nu, r, s_cross)
    peaks = (out['response_peak_omega_rad_per_s'], out.get('yaw_response_peak_omega_rad_per_s', math.nan))
    res = run_fit(fit, peaks, opt.gamma)
    out['fit_evaluations'] = res.evaluations
    spectra = {'omega_rad_per_s': res.omega, 'roll_measured': res.measured[0], 'roll_model': res.expected[0],
               'wave_model': res.wave, 'roll_rao2': res.rao2[0], 'yaw_rao2': res.rao2[1], 'noise': noise,
               'yaw_measured': res.measured[1] if use_yaw else None,
               'yaw_model': res.expected[1] if use_yaw else None, 'coherence': res.coherence}
    if not res.converged:
        return fail(f'fit not converged: {res.message}', spectra=spectra)
    p = res.params
    vals, sig = _sigmas(vessel, res, fit.model)
    hs, tp, gamma, gm, wn, zeta = vals
    frac_in = float(np.diff(jonswap_cumulative(np.array([lo, hi]), tp, gamma))[0])
    extra = _extra_damping(vessel, gm, hs, tp, gamma, p, fit)
    gm_c = gm_from_natural_frequency(vessel, wn)      # equals gm: C44 = rho g V GM = wn^2 (I44 + A44(wn))
    whittle_wn = float(wn)
    whittle_bound = 'gm_factor' in res.at_bound
    cands = {'whittle': (gm_c, math.nan if whittle_bound else float(sig[3]))}
    tf = None
    if use_yaw:
        tf = fit_transfer(vessel, w[table], s_roll[table], s_yaw[table], cross_all[table], noise[1], nu, r,
                          fit.model.natural, fit.model.b_ref, gm_factor0=p['gm_factor'],
                          kernel=kernel, d_omega=dw,
                          wave=lambda om: jonswap_any_gamma(om, hs, tp, gamma),
                          more_starts=_transfer_starts(fit.model.natural, p['gm_factor'], out))
        if tf.converged:
            cands['transfer'] = (vessel.gm * tf.gm_factor, vessel.gm * tf.gm_factor_sigma)
            cands['combined'] = _combined(cands['whittle'], cands['transfer'])
    # Each candidate's own plausibility (its natural frequency inside the resolved band, the resonance above the
    # noise; docs/seastate.md, 'When the GM says unknown').
    check = lambda c: _implausible(cands[c], fit, res, vessel, w, s_roll, noise[0])  # noqa: E731
    doubts = {c: check(c) for c in cands}
    if whittle_bound:
        doubts['whittle'] = _bound_reason(fit.model.natural, p['gm_factor'])
    implausible = dict(doubts)          # not a reading of the resonance at all (rules 1, 2, a bound)
    if 'transfer' in doubts and not doubts['transfer'] and tf.chi2_per_dof > TRANSFER_CHI2_MAX:
        doubts['transfer'] = (f"the vessel's roll/yaw transfer function does not fit the measured one: chi^2 per "
                              f'dof {tf.chi2_per_dof:.2g}, at most {TRANSFER_CHI2_MAX:g} (a model error, not noise)')
    # auto: the Whittle fit's GM where its verdict can decide and it is plausible, else the transfer GM; the
    # Whittle fit's (and its verdict) when there is no transfer GM (no yaw, or no coherent resonance).
    decided = verdict(*cands['whittle'], vessel.gm, opt.gm_tolerance, opt.gm_sigmas)[0] != 'unknown' \
        and not doubts['whittle']
    cands['auto'] = cands['whittle'] if decided or 'transfer' not in cands else cands['transfer']
    gm_sel, gm_sig = cands.get(opt.gm_method, (math.nan, math.nan))
    why = '' if opt.gm_method in cands else f'{opt.gm_method} GM not estimated (no yaw, or no coherent resonance)'
    chosen = 'whittle' if opt.gm_method == 'auto' and cands.get('auto') is cands['whittle'] else opt.gm_method
    resolved = {c: ('whittle' if c == 'whittle' or (c == 'auto' and cands['auto'] is cands['whittle'])
                    else 'transfer') for c in cands}
    all_doubts = {c: doubts.get(b, '') or _inconsistent(cands, implausible, tf, vessel, b)
                  for c, b in resolved.items()}
    base = resolved.get(opt.gm_method, 'whittle' if chosen == 'whittle' else 'transfer')
    doubt = all_doubts.get(opt.gm_method, '')
    if whittle_bound and base == 'whittle':
        why, doubt = doubts['whittle'], ''
    refitted = False
    if doubts['whittle'] and base == 'transfer' and not doubt and math.isfinite(gm_sel):
        # The Whittle optimum's resonance is not the ship's but the transfer GM is plausible: the sea state is
        # refitted with the GM held there (its RAO, hence Hs, then has the resonance the roll/yaw phase shows).
        held = run_fit(fit, peaks, opt.gamma, gm_factor=gm_sel / vessel.gm)
        if held.converged:
            res, p, refitted = held, held.params, True
            vals, sig = _sigmas(vessel, res, fit.model)
            hs, tp, gamma, _, wn, zeta = vals
            out['fit_evaluations'] = res.evaluations
            spectra.update(roll_model=res.expected[0], wave_model=res.wave, roll_rao2=res.rao2[0],
                           yaw_rao2=res.rao2[1], yaw_model=res.expected[1] if use_yaw else None,
                           coherence=res.coherence)
            frac_in = float(np.diff(jonswap_cumulative(np.array([lo, hi]), tp, gamma))[0])
            extra = _extra_damping(vessel, gm_sel, hs, tp, gamma, p, fit)
    status, msg = verdict(gm_sel, gm_sig, vessel.gm, opt.gm_tolerance, opt.gm_sigmas, span, why=why,
                          source=GM_SOURCES[chosen], doubt=doubt if not why else '')
    if opt.gm_method != 'whittle' and math.isfinite(gm_sel):
        tf_f = gm_sel / vessel.gm
        wn_t = fit.model.natural(tf_f)
        dwn = (fit.model.natural(tf_f * 1.001) - fit.model.natural(tf_f / 1.001)) / (tf_f * 0.002)
        wn, sig[4] = wn_t, abs(dwn) * gm_sig / vessel.gm
    elif whittle_bound:
        sig[4] = math.nan
    out.update(hs_m=hs, hs_sigma_m=sig[0], tp_s=tp, tp_sigma_s=sig[1], gamma=gamma,
               gamma_sigma=sig[2] if 'gamma' in res.free else math.nan, hs_in_table_m=hs * math.sqrt(frac_in),
               roll_natural_omega_rad_per_s=wn, roll_natural_omega_sigma_rad_per_s=sig[4],
               roll_natural_period_s=2.0 * math.pi / wn, roll_natural_period_sigma_s=2.0 * math.pi * sig[4] / wn ** 2,
               roll_damping_ratio=zeta, roll_damping_ratio_sigma=sig[5], roll_damping_extra_ratio=extra,
               gm_m=gm_sel, gm_sigma_m=gm_sig, gm_change=gm_sel / vessel.gm - 1.0,
               gm_change_sigma=gm_sig / vessel.gm, stability=status, stability_message=msg, spectra=spectra,
               gm_candidates=cands, gm_doubts=all_doubts,
               diagnostics={'transfer_chi2_per_dof': tf.chi2_per_dof if tf is not None else math.nan,
                            'transfer_bins': tf.bins if tf is not None else 0,
                            'whittle_wn_rad_per_s': whittle_wn, 'sea_state_refitted': refitted})
    wp = 2.0 * math.pi / tp
    if sig[1] / tp > opt.resonance_tp_sigma and abs(wp - wn) < opt.resonance_band * wn:
        return SeaStateEstimate(valid=False, reason=(
            f'response dominated by the natural frequency: the wave peak ({wp:.3g} rad/s) is not separable from '
            f'the roll resonance ({wn:.3g} rad/s), Tp +/- {100 * sig[1] / tp:.0f} %'), **out)
    if whittle_bound and not refitted:
        bound = _bound_reason(fit.model.natural, p['gm_factor'])
        return SeaStateEstimate(valid=False, reason=f'fit not converged: {bound} (the RAO, hence Hs, depends on it)',
                                **out)
    if not np.all(np.isfinite(sig[[0, 1, 3]])):
        return SeaStateEstimate(valid=False, reason='fit not converged: no finite uncertainty', **out)
    return SeaStateEstimate(valid=True, reason='', **out)


def _extra_damping(vessel, gm, hs, tp, gamma, p, fit):
    """The fitted roll damping beyond the vessel file's, its quadratic part linearized at the sea (of critical)."""
    try:
        _, lin = equivalent_vessel(dataclasses.replace(vessel, gm=gm), SpectralSea(hs, tp, gamma))
        return p['zeta_added'] - lin.B44_eq / fit.model.b_ref
    except (ValueError, ArithmeticError):
        return math.nan


def _transfer_starts(natural, gm_factor, out):
    """Further starts of the transfer fit, independent of the Whittle fit: the GM factors that put wn at the
    roll and the yaw response peaks and the vessel file's (1), where they differ from ``gm_factor``.
    """
    f_lo, f_hi = natural.factor_bounds()
    fs = [1.0] + [natural.factor(w) for w in (out.get('response_peak_omega_rad_per_s', math.nan),
                                              out.get('yaw_response_peak_omega_rad_per_s', math.nan))
                  if math.isfinite(w)]
    return tuple(min(max(f, f_lo * 1.01), f_hi / 1.01) for f in fs if abs(math.log(f / gm_factor)) > 0.1)


def _bound_reason(natural, gm_factor):
    lo, hi = ROLL_PERIOD_RANGE_S
    period = 2.0 * math.pi / natural(gm_factor)
    return (f'the roll natural frequency at the bound of its search range (roll period {period:.3g} s, searched '
            f'{lo:g}-{hi:g} s)')


def _implausible(cand, fit, res, vessel, omega, s_roll, noise):
    """Why the GM ``cand`` (gm, sigma) cannot be the ship's whatever its sigma ('' when it can): its natural
    frequency outside the band the window resolves in the table, or the measured roll there not above the noise.
    """
    gm, sig = cand
    if not (math.isfinite(gm) and math.isfinite(sig)):
        return ''
    natural = fit.model.natural
    wn = natural(gm / vessel.gm)
    lo, hi = fit.omega[0], fit.omega[-1]
    if not (lo <= wn <= hi):
        return (f'its natural frequency {wn:.3g} rad/s lies outside the band the window resolves in the table '
                f'[{lo:.3g}, {hi:.3g}] rad/s')
    zeta = natural.damping_ratio(gm / vessel.gm, res.params['zeta_added'], fit.model.b_ref)[0]
    near = np.abs(omega - wn) <= max(min(zeta, 0.3), 0.05) * wn
    level = float(np.mean(s_roll[near])) if near.any() else 0.0
    if not level > RESONANCE_SNR_MIN * noise:
        ratio = level / max(noise, 1e-300)
        return (f'the roll at its natural frequency {wn:.3g} rad/s is not above the noise ({ratio:.2g} x the noise '
                f'floor, {RESONANCE_SNR_MIN:g} needed)')
    return ''


def _inconsistent(cands, implausible, tf, vessel, chosen):
    """Why two readings of the resonance in the same window contradict each other ('' when they do not). A
    transfer fit with a lack of fit (rule 3) still reads the resonance and so still counts against a Whittle GM
    it contradicts; an implausible candidate (its resonance outside the band, not above the noise, at a bound)
    does not.
    """
    if chosen != 'whittle' and tf is not None and tf.converged and math.isfinite(tf.alternative):
        return (f'the roll/yaw transfer function fits two resonances equally well (GM {vessel.gm * tf.gm_factor:.3g} '
                f'm and {vessel.gm * tf.alternative:.3g} m)')
    if 'transfer' in cands and not implausible.get('whittle') and not implausible.get('transfer') and \
            math.isfinite(cands['whittle'][1]):
        (gw, sw), (gt, st) = cands['whittle'], cands['transfer']
        if abs(gw - gt) > CONSISTENCY_SIGMAS * math.hypot(sw, st):
            return (f'the Whittle fit ({gw:.3g} +/- {sw:.2g} m) and the roll/yaw transfer function ({gt:.3g} +/- '
                    f'{st:.2g} m) disagree by more than {CONSISTENCY_SIGMAS:g} sigma: the vessel model does not '
                    'describe this roll')
    return ''
