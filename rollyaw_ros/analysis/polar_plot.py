"""The polar diagram of `rollyaw polar` (matplotlib, Agg): the ship's compass course around the rose (north up,
clockwise), its speed out along the radius, the significant roll amplitude as colour, each Circ.1228 hazard as a
hatched area with its own colour and outline, the waves' direction as an arrow, and optionally the present course
and speed as a marker. This is the layout of onboard guidance polars (speed rings, course rose, danger sectors).
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from .plots import save_figure  # noqa: E402

if TYPE_CHECKING:
    from ..guidance.polar import PolarTable

HAZARD_STYLE = {   # column: (label, colour, hatch)
    'synchronous_roll': ('synchronous roll (T_E near T_R)', 'tab:red', '//'),
    'parametric_roll': ('parametric roll (T_E near T_R/2, wave length near L)', 'tab:purple', '\\\\'),
    'successive_high_waves': ('successive high waves (T_E 1.8-3.0 T_W)', 'tab:orange', '..'),
    'surf_riding': ('surf-riding / broaching (4.2.1)', 'black', 'xx'),
}


def _edges(values, period=None):
    v = np.asarray(values, dtype=float)
    if v.size == 1:
        step = 10.0 if period else 1.0
        return np.array([v[0] - step / 2, v[0] + step / 2])
    mids = 0.5 * (v[1:] + v[:-1])
    if period:
        gap = (v[0] + period - v[-1]) / 2
        return np.concatenate([[v[0] - gap], mids, [v[-1] + gap]])
    return np.concatenate([[max(0.0, v[0] - (mids[0] - v[0]))], mids, [v[-1] + (v[-1] - mids[-1])]])


def plot_polar(table: PolarTable, path: str | Path, present: tuple[float, float] | None = None, title: str = ''
               ) -> Path:
    """Draw a :class:`~rollyaw_ros.guidance.polar.PolarTable` to ``path``.

    Parameters
    ----------
    table : PolarTable
        The polar table.
    path : str or pathlib.Path
        The image file.
    present : tuple of float or None
        (speed kn, course deg) marked on the chart, or None.
    title : str
        The figure title.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    meta = table.meta
    speeds, angles = table.speeds_kn, table.angles_deg
    chi = float(meta['wave_direction_deg'])
    # cells in course order: course = chi - alpha; edges in compass radians
    course = np.mod(chi - angles, 360.0)
    order = np.argsort(course)
    c_sorted = course[order]
    c_edges = np.radians(_edges(c_sorted, period=360.0 if angles.size > 1 else None))
    r_edges = _edges(speeds)
    fig = plt.figure(figsize=(9.5, 9.5))
    ax = fig.add_subplot(111, projection='polar')
    ax.set_theta_zero_location('N')
    ax.set_theta_direction(-1)
    sig = table.grid('roll_significant_amplitude_deg')[:, order]
    mesh = ax.pcolormesh(c_edges, r_edges, sig, cmap='Blues', shading='flat')
    cbar = fig.colorbar(mesh, ax=ax, pad=0.1, shrink=0.75)
    cbar.set_label('significant roll amplitude 2 sqrt(m0), deg')
    handles = []
    for name, (label, colour, hatch) in HAZARD_STYLE.items():
        flag = table.grid(name)[:, order].astype(float)
        if not np.any(flag):
            continue
        ax.pcolor(c_edges, r_edges, np.ma.masked_equal(flag, 0.0), hatch=hatch, facecolor='none',
                  edgecolor=colour, linewidth=0.0, alpha=0.9)
        handles.append(Patch(facecolor='none', edgecolor=colour, hatch=hatch, label=label))
    top = r_edges[-1]
    ax.set_ylim(0, top)
    ax.annotate('', xy=(math.radians(chi), 0.15 * top), xytext=(math.radians(chi), 1.12 * top),
                arrowprops=dict(arrowstyle='-|>', color='tab:green', lw=2.5), annotation_clip=False)
    handles.append(Patch(facecolor='tab:green', label=f'waves from {chi:g} deg'))
    if present is not None:
        ax.plot([math.radians(float(present[1]))], [float(present[0])], marker='o', ms=11, mfc='yellow', mec='k',
                zorder=5)
        handles.append(plt.Line2D([], [], marker='o', ls='', mfc='yellow', mec='k', label='present course and speed'))
    ax.set_rlabel_position(22.5)
    ax.set_xlabel('course (deg, compass); radius: speed (kn)')
    ax.legend(handles=handles, loc='upper center', bbox_to_anchor=(0.5, -0.08), ncol=2, fontsize=8, framealpha=0.9)
    ax.set_title((title + '\n' if title else '') + f"{meta['sea']}; T_R {meta['roll_period_s']:.3g} s, L "
                 f"{meta['length_m']:g} m; roll exceedance of {meta['roll_limit_deg']:g} deg in "
                 f"{meta['duration_s']:g} s in the table", fontsize=9, pad=30)
    fig.tight_layout()
    return save_figure(fig, path)
