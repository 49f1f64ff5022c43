"""Figures (matplotlib, drawn off-screen with the Agg backend). Each function writes a file and returns its path."""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402

from ..core.errors import InputError

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..core.rao import RAO
    from ..core.seastate import SpectralSea, TabulatedSpectrum
    from ..core.statistics import ResponseStatistics
    from ..core.timedomain import Trajectory
    from ..core.vessel import Vessel
    from ..identification.result import SeaStateEstimate


def save_figure(fig: Figure, path: str | Path) -> Path:
    """Save ``fig`` to a PNG, PDF or SVG file and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or pathlib.Path
        The file, ending in .png, .pdf or .svg.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    InputError
        For another suffix.
    """
    path = Path(path)
    if path.suffix.lower() not in ('.png', '.pdf', '.svg'):
        raise InputError(f'{path}: plot file must end in .png, .pdf or .svg')
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_rao(rao: RAO, path: str | Path, title: str = '') -> Path:
    """The paper's Fig. 4 layout: real part, imaginary part and norm against wave frequency.

    (a) uncoupled roll, (b) uncoupled yaw, (c) coupled roll, (d) coupled yaw.

    Parameters
    ----------
    rao : RAO
        The RAO, rad/m against rad/s.
    path : str or pathlib.Path
        The image file (:func:`save_figure`).
    title : str
        The figure title.

    Returns
    -------
    pathlib.Path
        The file written.
    """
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
    return save_figure(fig, path)


def plot_simulation(runs: Sequence[tuple[str, Trajectory]], path: str | Path, title: str = '') -> Path:
    """The paper's Figs. 5-7 layout: roll X4 (top) and yaw X6 (bottom) against time, one curve per run.

    Parameters
    ----------
    runs : sequence of (str, Trajectory)
        (label, :class:`~rollyaw_ros.core.timedomain.Trajectory`), e.g. I.C.1 and I.C.2; rad against s.
    path : str or pathlib.Path
        The image file.
    title : str
        The figure title.

    Returns
    -------
    pathlib.Path
        The file written.
    """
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
    return save_figure(fig, path)


def plot_kf_eval(doc: dict, path: str | Path, title: str = '') -> Path:
    """Forecast RMS error of roll and yaw (deg) against horizon (s) for each model of a kf-eval document.

    One row of panels per wave frequency.

    Parameters
    ----------
    doc : dict
        A ``rollyaw kf-eval`` JSON document.
    path : str or pathlib.Path
        The image file.
    title : str
        The figure title.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    import math
    rows = doc['forecast']
    omegas = list(dict.fromkeys(r['omega_rad_per_s'] for r in rows))
    models = list(dict.fromkeys(r['model'] for r in rows))
    styles = {'C': ('C0', '-'), 'B': ('C1', '-'), 'A': ('C3', '-'), 'persistence': ('0.4', '--'),
              'rao': ('C2', ':'), 'paper-C': ('C4', '-.'), 'full': ('C5', '-.')}
    fig, axes = plt.subplots(len(omegas), 2, figsize=(11, 3.2 * len(omegas) + 0.6), squeeze=False, sharex=True)
    for i, w in enumerate(omegas):
        for j, q in enumerate(('roll', 'yaw')):
            ax = axes[i, j]
            for m in models:
                pts = sorted((r['horizon_s'], r[f'{q}_rms_rad']) for r in rows
                             if r['omega_rad_per_s'] == w and r['model'] == m)
                h = [p[0] for p in pts]
                e = [math.degrees(p[1]) if p[1] is not None else float('nan') for p in pts]
                color, ls = styles.get(m, (None, '-'))
                label = {'C': 'KF, truth model', 'B': 'KF, Case B', 'A': 'KF, Case A'}.get(m, m)
                ax.plot(h, e, color=color, ls=ls, label=label)
            ax.set_yscale('log')
            ax.set_title(f'{q} forecast, wave frequency {w:g} rad/s', fontsize=10)
            ax.set_ylabel('RMS error (deg)')
            ax.grid(alpha=0.3, which='both')
            if i == 0 and j == 0:
                ax.legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel('forecast horizon (s)')
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)


def plot_spectrum(curves: tuple, stats: ResponseStatistics, path: str | Path, title: str = '',
                  linear: tuple | None = None, table: tuple[float, float] | None = None,
                  full_wave: SpectralSea | TabulatedSpectrum | None = None) -> Path:
    """Wave spectrum (top) and the roll and yaw response spectra (middle, bottom) against wave frequency.

    Parameters
    ----------
    curves : tuple
        (omega rad/s, S_wave m^2 s/rad, S_roll rad^2 s/rad, S_yaw rad^2 s/rad, B44_eq kg m^2/s) from
        :func:`rollyaw_ros.core.statistics.response_spectra` (with the equivalent linear damping at this sea).
    stats : ResponseStatistics
        The :class:`~rollyaw_ros.core.statistics.ResponseStatistics` written in the legend.
    path : str or pathlib.Path
        The image file.
    title : str
        The figure title.
    linear : tuple or None
        ``curves`` without the quadratic damping (dashed).
    table : tuple of float or None
        The vessel table's (lo, hi), rad/s.
    full_wave : SpectralSea or TabulatedSpectrum or None
        The sea (its ``spectrum(omega)``, m^2 s/rad), drawn beyond the table.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    import math

    import numpy as np
    omega, s_wave, s_roll, s_yaw, b44_eq = curves
    fig, axes = plt.subplots(3, 1, figsize=(9, 10), sharex=True)
    if full_wave is not None and table is not None:
        w = np.linspace(0.05, max(2.5, 1.5 * table[1]), 800)
        axes[0].plot(w, full_wave.spectrum(w), color='0.6', lw=1, label='wave spectrum outside the table')
    below, above = stats.wave_below_table_fraction, stats.wave_above_table_fraction
    axes[0].plot(omega, s_wave, color='C0', label=f'inside the table: {100 * (1 - below - above):.1f} % of m0 '
                 f'(below {100 * below:.2g} %, above {100 * above:.2g} %)')
    axes[0].set_ylabel('wave S (m² s/rad)')
    deg2 = (180.0 / math.pi) ** 2
    for ax, s, lin, name, sig in ((axes[1], s_roll, None if linear is None else linear[2], 'roll',
                                   stats.roll_significant_amplitude),
                                  (axes[2], s_yaw, None if linear is None else linear[3], 'yaw',
                                   stats.yaw_significant_amplitude)):
        label = f'{name}, significant amplitude {math.degrees(sig):.3g} deg'
        if b44_eq:
            label += f' (B44_eq {b44_eq:.3g} kg m²/s)'
        ax.plot(omega, s * deg2, color='C1', label=label)
        if lin is not None:
            ax.plot(omega, lin * deg2, color='C3', ls='--', lw=1,
                    label=f'{name}, linear table only (no quadratic damping)')
            ax.set_ylim(0, 1.3 * float(np.max(s * deg2)) if np.max(s) > 0 else 1)
        ax.set_ylabel(f'{name} S (deg² s/rad)')
    for ax in axes:
        if table is not None:
            ax.axvspan(table[0], table[1], color='C2', alpha=0.06)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1].set_xlabel('wave frequency (rad/s)')
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)


def plot_scenarios(doc: dict, path: str | Path) -> Path:
    """Roll forecast RMS error (deg) against horizon (s) for each predictor, one panel per scenario.

    The predictors are the filters and the zero, persistence and AR baselines.

    Parameters
    ----------
    doc : dict
        A ``rollyaw kf-eval --scenarios`` JSON document.
    path : str or pathlib.Path
        The image file.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    import math
    rows = doc['forecast']
    names = list(dict.fromkeys(r['scenario'] for r in rows))
    models = list(dict.fromkeys(r['model'] for r in rows))
    styles = {'spectral': ('C0', '-'), 'group': ('C3', '-'), 'zero': ('0.6', ':'), 'persistence': ('0.4', '--'),
              'ar': ('C2', '-.'), 'blp': ('k', '-'), 'blp+heading': ('k', '--')}
    cols = min(3, len(names))
    nrow = int(math.ceil(len(names) / cols))
    fig, axes = plt.subplots(nrow, cols, figsize=(4.2 * cols, 3.0 * nrow + 0.5), squeeze=False, sharex=True)
    for i, name in enumerate(names):
        ax = axes[i // cols, i % cols]
        for m in models:
            pts = sorted((r['horizon_s'], r['roll_rms_rad']) for r in rows if r['scenario'] == name and r['model'] == m)
            color, ls = styles.get(m, (None, '-'))
            ax.plot([p[0] for p in pts], [math.degrees(p[1]) for p in pts], color=color, ls=ls, label=m)
        ax.set_yscale('log')
        ax.set_title(name, fontsize=9)
        ax.grid(alpha=0.3, which='both')
        if i == 0:
            ax.legend(fontsize=7)
        if i % cols == 0:
            ax.set_ylabel('roll forecast RMS (deg)')
    for j in range(len(names), nrow * cols):
        axes[j // cols, j % cols].axis('off')
    for ax in axes[-1]:
        ax.set_xlabel('horizon (s)')
    fig.tight_layout()
    return save_figure(fig, path)


def plot_seastate(estimate: SeaStateEstimate, vessel: Vessel, path: str | Path, true_sea: object = None) -> Path:
    """One window's estimate (issue 13) against the spectra it came from.

    (a) the fitted JONSWAP and the wave spectrum the measured roll and yaw spectra imply through |Z|^2 (where
    the RAO signal is above the noise floor), and the true spectrum when given; (b) measured vs model roll and
    (c) yaw response spectra (log scale).

    Parameters
    ----------
    estimate : SeaStateEstimate
        The estimate.
    vessel : Vessel
        The vessel it used.
    path : str or pathlib.Path
        The image file.
    true_sea : tuple, spectrum or None
        (Hs m, Tp s), or a recorded spectrum with ``spectrum(omega)``.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    import numpy as np

    from ..core.wave_spectra import jonswap
    sp = estimate.spectra
    w = sp['omega_rad_per_s']
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    ax = axes[0]
    ax.plot(w, sp['wave_model'], lw=2, label=f'fitted JONSWAP: Hs {estimate.hs_m:.2f} m, Tp {estimate.tp_s:.1f} s')
    for key, rao, name in (('roll_measured', 'roll_rao2', 'from roll'), ('yaw_measured', 'yaw_rao2', 'from yaw')):
        meas = sp.get(key)
        if meas is None:
            continue
        noise = sp['noise'][0 if key.startswith('roll') else 1]
        ok = sp[rao] * sp['wave_model'] > noise
        inv = np.where(ok, (meas - noise) / np.maximum(sp[rao], 1e-300), np.nan)
        ax.plot(w, inv, '.', label=f'measured / |Z|^2, {name}')
    if hasattr(true_sea, 'spectrum'):                     # a recorded wave/spectrum (TabulatedSpectrum)
        ax.plot(w, true_sea.spectrum(w), 'k--', label=f'input: {true_sea.describe()}')
    elif true_sea is not None:
        ax.plot(w, jonswap(w, true_sea[0], true_sea[1], 3.3), 'k--', label=f'input: Hs {true_sea[0]:g} m, '
                f'Tp {true_sea[1]:g} s (gamma 3.3 assumed)')
    ax.set_xlabel('wave frequency (rad/s)')
    ax.set_ylabel('wave spectrum (m^2 s/rad)')
    ax.set_title('(a) wave spectrum')
    ax.legend(fontsize=7)
    for ax, key, label in ((axes[1], 'roll', '(b) roll'), (axes[2], 'yaw', '(c) yaw')):
        if sp.get(f'{key}_measured') is None:
            ax.set_visible(False)
            continue
        ax.semilogy(w, sp[f'{key}_measured'], '.', label='measured (Welch)')
        ax.semilogy(w, sp[f'{key}_model'], label='model (fit)')
        ax.set_xlabel('frequency (rad/s)')
        ax.set_ylabel(f'{key} spectrum (rad^2 s/rad)')
        ax.set_title(label + (f': wn {estimate.roll_natural_omega_rad_per_s:.3f} rad/s, GM {estimate.gm_m:.2f} '
                              f'+/- {estimate.gm_sigma_m:.2f} m' if key == 'roll' else ''))
        ax.legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(f'{vessel.name}: window {estimate.window_s:.0f} s ending {estimate.time_s:.0f} s; stability '
                 f'{estimate.stability}' + ('' if estimate.valid else f'; not valid: {estimate.reason[:60]}'),
                 fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path)
