"""The figure of ``rollyaw decay --plot``: the record with its extrema and fitted models, the decrement curve,
and the equivalent linear damping against amplitude (docs/decay.md).
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..identification.roll_decay_fits import HARMONIC_Q
from ..identification.roll_decay_records import simulate_model
from .plots import plt, save_figure

if TYPE_CHECKING:
    from ..identification.roll_decay import DecayAnalysis


def plot_decay(analysis: DecayAnalysis, path: str | Path, title: str = '') -> Path:
    """Three panels of a roll-decay analysis: the record, the decrement and the damping ratio.

    (a) roll (deg) against time (s): the record, the low-passed record, the equilibrium line, the release, the
    extrema used, the fitted whole-record model and the decrement model; (b) the half-cycle decrement (deg)
    against the mean amplitude (deg) with the fitted curve and the record fit's; (c) the equivalent linear
    damping ratio against amplitude (deg) of both fits, 1-sigma bands, extrapolation dashed.

    Parameters
    ----------
    analysis : DecayAnalysis
        What :func:`~rollyaw_ros.identification.roll_decay.analyze_decay` found.
    path : str or pathlib.Path
        The image file.
    title : str
        The figure title.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    a = analysis
    fig, axes = plt.subplots(3, 1, figsize=(10, 11))
    ax = axes[0]
    ax.plot(a.t, np.degrees(a.roll), color='0.7', lw=0.8, label='record')
    ax.plot(a.t, np.degrees(a.filtered), color='C0', lw=0.9, label='low-passed' if np.isfinite(a.cutoff_hz)
            else 'record (not filtered)')
    ax.plot(a.t, np.degrees(a.equilibrium(a.t)), color='0.3', lw=0.6, ls=':', label='equilibrium')
    ax.plot(a.peaks_t, np.degrees(a.peaks_phi + a.equilibrium(a.peaks_t)), 'o', ms=3.5, color='C3',
            label=f'{a.peaks_t.size} extrema used')
    ax.axvline(a.release_t, color='C2', lw=1.0, ls='--', label='release')
    t0 = a.peaks_t[0]
    tt = np.linspace(0.0, a.peaks_t[-1] - t0, max(400, int(60 * (a.peaks_t[-1] - t0) / a.period_zc)))
    w0, z, q = a.decrement_model()
    phi_d, ok = simulate_model(tt, w0, z, q, float(a.peaks_phi[0]), 0.0)
    if ok:
        ax.plot(tt + t0, np.degrees(phi_d + a.equilibrium(tt + t0)), color='C1', lw=0.8, ls='--',
                label='decrement model')
    if a.record is not None and a.record.converged:
        p = a.record.params
        phi_r, ok = simulate_model(tt, *p[:5])
        if ok:
            ax.plot(tt + t0, np.degrees(phi_r + p[5] + p[6] * tt), color='C4', lw=0.8,
                    label=f'record fit (rms {math.degrees(a.record.rms):.3g} deg)')
    r3 = a.record3
    if r3 is not None and r3.converged and r3.terms:
        phi_3, ok = r3.simulate(tt)
        if ok:
            ax.plot(tt + t0, np.degrees(phi_3), color='C5', lw=0.8,
                    label=f'cubic model {"+".join(r3.terms)} (rms {math.degrees(r3.rms):.3g} deg)')
    ax.set_xlabel('time t (s)')
    ax.set_ylabel('roll (deg)')
    ax.set_title(f'(a) roll decay: T = {a.period_zc:.4g} s from zero crossings')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=3)

    ax = axes[1]
    d = a.decrement
    ax.plot(np.degrees(d.phi_m), np.degrees(d.dphi), 'o', ms=3.5, color='C3', label='measured')
    grid = np.linspace(0.0, float(np.max(d.phi_m)) * 1.1, 200)
    ax.plot(np.degrees(grid), np.degrees(d.a * grid + d.b * grid ** 2), color='C1',
            label=f'fit: a = {d.a:.4g}, b = {d.b:.4g} 1/rad')
    if a.record is not None and a.record.converged:
        r = a.record
        ax.plot(np.degrees(grid), np.degrees(math.pi * r.zeta * grid + (4.0 / 3.0) * r.q * grid ** 2), color='C4',
                ls='--', label='record fit')
    d3 = a.decrement3
    if d3 is not None and d3.resolved:
        ax.plot(np.degrees(grid), np.degrees(d3.a * grid + d3.b * grid ** 2 + d3.c * grid ** 3), color='C5',
                label=f'cubic curve: c = {d3.c:.4g} 1/rad^2')
    ax.set_xlabel('mean amplitude phi_m (deg)')
    ax.set_ylabel('half-cycle decrement (deg)')
    ax.set_title('(b) decrement curve dphi = a phi_m + b phi_m^2 (+ c phi_m^3 where resolved)')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)

    ax = axes[2]
    amp_max = max(float(np.max(a.amplitudes)), math.radians(15.0))
    grid = np.linspace(0.0, 1.1 * amp_max, 200)
    inside = (grid >= a.amplitudes.min()) & (grid <= a.amplitudes.max())
    curves = [('decrement', d.zeta_eq(grid), 'C1')]
    if a.record is not None and a.record.converged:
        curves.append(('record fit', a.record.zeta_eq(grid), 'C4'))
    if a.record3 is not None and a.record3.converged and a.record3.terms:
        curves.append(('cubic model', a.record3.zeta_eq(grid), 'C5'))
    for label, (value, sigma), colour in curves:
        ax.plot(np.degrees(grid), np.where(inside, value, np.nan), color=colour, label=label)
        ax.plot(np.degrees(grid), np.where(inside, np.nan, value), color=colour, ls='--', lw=0.8)
        ax.fill_between(np.degrees(grid), value - sigma, value + sigma, color=colour, alpha=0.2)
    ax.plot(np.degrees(d.phi_m), d.dphi / (math.pi * d.phi_m), '.', color='C3', ms=4,
            label='dphi / (pi phi_m) per half cycle')
    ax.set_xlabel('roll amplitude (deg)')
    ax.set_ylabel('equivalent linear damping ratio zeta_eq')
    ax.set_title(f'(c) zeta_eq = zeta + (4 / 3 pi) q phi_a (dashed: outside the fitted range; q = '
                 f'{(a.record.q if a.record is not None and a.record.converged else d.q):.3g} 1/rad, '
                 f'{HARMONIC_Q:.3f} = 4/3pi)', fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)
