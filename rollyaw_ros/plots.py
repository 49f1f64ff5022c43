"""Figures (matplotlib, drawn off-screen with the Agg backend). Each function writes a file and returns its path."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402


def _save(fig, path):
    path = Path(path)
    if path.suffix.lower() not in ('.png', '.pdf', '.svg'):
        raise ValueError(f'{path}: plot file must end in .png, .pdf or .svg')
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_rao(rao, path, title=''):
    """The paper's Fig. 4 layout: (a) uncoupled roll, (b) uncoupled yaw, (c) coupled roll, (d) coupled yaw;
    real part, imaginary part and norm against wave frequency."""
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), sharex=True)
    panels = (('Z4', '(a) uncoupled roll'), ('Z6', '(b) uncoupled yaw'),
              ('Z4c', '(c) coupled roll'), ('Z6c', '(d) coupled yaw'))
    marker = 'o' if rao.omega.size <= 40 else None
    for ax, (name, label) in zip(axes.flat, panels):
        z = getattr(rao, name)
        ax.plot(rao.omega, z.real, marker=marker, label='real part')
        ax.plot(rao.omega, z.imag, marker=marker, label='imaginary part')
        ax.plot(rao.omega, abs(z), marker=marker, label='norm')
        ax.axhline(0.0, color='0.6', lw=0.6)
        ax.set_title(f'{label} {name}')
        ax.set_ylabel('transfer function (rad/m)')
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel('wave frequency (rad/s)')
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)
