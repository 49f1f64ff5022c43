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


def plot_simulation(runs, path, title=''):
    """The paper's Figs. 5-7 layout: roll X4 (top) and yaw X6 (bottom) against time, one curve per run.

    ``runs`` is a list of (label, :class:`~rollyaw_ros.timedomain.Trajectory`), e.g. I.C.1 and I.C.2."""
    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for label, traj in runs:
        axes[0].plot(traj.t, traj.x[:, 0], label=label)
        axes[1].plot(traj.t, traj.x[:, 2], label=label)
    for ax, name in zip(axes, ('roll amplitude X4 (rad)', 'yaw amplitude X6 (rad)')):
        ax.axhline(0.0, color='0.6', lw=0.6)
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[1].set_xlabel('time t (s)')
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)
