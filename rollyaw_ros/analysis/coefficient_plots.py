"""Coefficient tables of several vessel files side by side (``rollyaw plot coefficients``): strip theory
against the 3-D panel method, or two meshes, on one figure (matplotlib, Agg).
"""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .plots import plt, save_figure

if TYPE_CHECKING:
    from ..core.vessel import Vessel

PANELS = (('A44', 'A44 (kg m^2)'), ('B44', 'B44 (kg m^2/s)'), ('A66', 'A66 (kg m^2)'),
          ('B66', 'B66 (kg m^2/s)'), ('F4_abs', '|F4| (N m per m)'), ('F4_arg', 'arg F4 (deg)'))


def plot_coefficients(vessels: Sequence[Vessel], path: str | Path, labels: Sequence[str] | None = None,
                      title: str = '') -> Path:
    """A44, B44, A66, B66, |F4| and arg F4 against omega at each vessel's table rows, one line per vessel.

    Parameters
    ----------
    vessels : sequence of Vessel
        The vessels (SI tables).
    path : str or pathlib.Path
        The image file (:func:`~rollyaw_ros.analysis.plots.save_figure`).
    labels : sequence of str or None
        Legend labels (None: the vessels' names).
    title : str
        The figure title.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    labels = labels or [v.name for v in vessels]
    fig, axes = plt.subplots(3, 2, figsize=(11, 10), sharex=True)
    for v, label in zip(vessels, labels):
        c = v.table_coefficients()
        values = {'A44': c.A44, 'B44': c.B44, 'A66': c.A66, 'B66': c.B66, 'F4_abs': np.abs(c.F4),
                  'F4_arg': np.degrees(np.angle(c.F4))}
        for ax, (key, _) in zip(axes.flat, PANELS):
            ax.plot(c.omega, values[key], marker='o' if c.omega.size <= 40 else None, label=label)
    for ax, (_, name) in zip(axes.flat, PANELS):
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel('wave frequency omega (rad/s)')
    axes.flat[0].legend(fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return save_figure(fig, path)
