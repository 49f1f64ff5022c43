"""The figure of ``rollyaw vessel --plot`` (docs/vessel_from_particulars.md): the generated hull's body plan,
its sectional area curve and waterline, and the roll RAO with and without the viscous damping.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..core.rao import compute_rao
from ..design.particulars import viscous_roll_rao
from .plots import plt, save_figure

if TYPE_CHECKING:
    from ..design.particulars import ParticularsRun, Summary


def plot_particulars(run: ParticularsRun, summary: Summary, path: str | Path, title: str = '') -> Path:
    """Three panels of a vessel from particulars: body plan, area and waterline curves, and |Z4c|.

    (a) body plan (m): the aft half's sections on the left, the fore half's on the right, as a lines plan
    draws them; (b) A(x)/A_M and b(x)/(B/2) against x (m) with the stations; (c) |Z4c| (deg per m of wave
    amplitude) against omega (rad/s): no viscous damping, the vessel file's linear parts, and the quadratic
    part linearized at the summary's wave amplitude; the natural frequency marked.

    Parameters
    ----------
    run : ParticularsRun
        What :func:`~rollyaw_ros.design.particulars.vessel_from_particulars` computed.
    summary : Summary
        Its :func:`~rollyaw_ros.design.particulars.summarize`.
    path : str or pathlib.Path
        The image file.
    title : str
        The figure title.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    form = run.form
    p = form.particulars
    fig = plt.figure(figsize=(12, 9))
    grid = fig.add_gridspec(2, 2, height_ratios=(1.0, 1.0))
    ax = fig.add_subplot(grid[0, 0])
    for st, sec in zip(form.stations, form.hull.sections):
        if sec.empty:
            continue
        sign = 1.0 if st.x > 0 else -1.0
        color = 'C0' if st.x > 0 else 'C3'
        if abs(st.x) < 1e-9 * p.length:
            ax.plot(sec.y, sec.z, color='k', lw=1.3)
            ax.plot(-sec.y, sec.z, color='k', lw=1.3)
            continue
        ax.plot(sign * sec.y, sec.z, color=color, lw=0.8)
    ax.axhline(0.0, color='0.5', lw=0.6)
    ax.axvline(0.0, color='0.5', lw=0.6)
    ax.set_aspect('equal')
    ax.set_xlabel('y (m): aft half left, fore half right, midship black')
    ax.set_ylabel('z (m)')
    ax.set_title(f'(a) body plan, bilge radius {form.bilge_radius:.3g} m')
    ax = fig.add_subplot(grid[0, 1])
    x = np.array([s.x for s in form.stations])
    am = form.cm * p.beam * p.draught
    ax.plot(x, [s.area / am for s in form.stations], 'o-', ms=3, label='sectional area A/A_M')
    ax.plot(x, [s.beam / p.beam for s in form.stations], 's-', ms=3, label='waterline beam b/B')
    ax.plot(x, [s.sigma if s.kind != 'thin' else np.nan for s in form.stations], '^:', ms=3,
            label='area coefficient A/(b T)')
    lcb = run.hydrostatics.lcb if abs(run.hydrostatics.lcb) > 1e-9 * p.length else 0.0
    ax.axvline(lcb, color='0.4', lw=0.8, ls='--', label=f'LCB {lcb:.3g} m')
    ax.set_xlabel('x (m, forward)')
    ax.set_ylim(0.0, 1.08)
    a = form.achieved()
    ax.set_title(f'(b) C_B {a["cb"]:.3f}, C_M {a["cm"]:.3f}, C_P {a["cp"]:.3f}, C_WP {a["cwp"]:.3f}')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc='lower center')
    ax = fig.add_subplot(grid[1, :])
    lo, hi = run.vessel.omega_range
    w = np.linspace(lo, hi, 600)
    z0 = np.abs(compute_rao(run.potential.coefficients(w)).Z4c)
    z1 = np.abs(compute_rao(run.vessel.coefficients(w)).Z4c)
    if run.damping is not None:
        ax.plot(w, np.degrees(z1), color='C0', lw=1.2, label='with the linear viscous parts')
    ax.plot(w, np.degrees(z0), color='0.3', lw=1.0, ls=':', label='no viscous damping')
    if run.damping is not None:
        if run.vessel.viscous is not None and run.vessel.viscous.B44q > 0:
            d = summary.wave_amplitude
            wv = np.linspace(max(lo, 0.5 * summary.omega_n4), min(hi, 1.6 * summary.omega_n4), 161)
            zv = viscous_roll_rao(run.vessel, wv, d)
            ax.plot(wv, np.degrees(zv), color='C1', lw=1.4, ls='--',
                    label=f'and the quadratic part linearized at D = {d:g} m')
    ax.axvline(summary.omega_n, color='C3', lw=0.8, ls=':', label=f'roll natural frequency {summary.omega_n:.3f} '
               f'rad/s (T = {2 * math.pi / summary.omega_n:.2f} s)')
    ax.set_xlabel('wave frequency omega (rad/s)')
    ax.set_ylabel('|Z4c| (deg per m of wave amplitude)')
    ax.set_yscale('log')
    ax.grid(alpha=0.3, which='both')
    ax.legend(fontsize=8)
    ax.set_title('(c) coupled roll RAO, beam seas, zero speed')
    fig.suptitle(title or f'rollyaw vessel: {run.vessel.name}', fontsize=11)
    fig.tight_layout()
    return save_figure(fig, path)
