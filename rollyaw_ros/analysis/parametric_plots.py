"""``rollyaw parametric-eval --plot``: the parametric-roll evaluation's figure (matplotlib, Agg)."""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .parametric_eval import Evaluation


def plot_parametric_eval(ev: Evaluation, path: str | Path) -> None:
    """The parametric-roll evaluation's three-panel figure, written to ``path``.

    (a) the distribution of the alarm delay after the roll envelope doubles (roll periods; a missed onset
    counts as never) per rate and detector; (b) the detector's hit rate within one period per growth and roll
    period; (c) false alarms per hour per family with their 95 % upper bounds.

    Parameters
    ----------
    ev : Evaluation
        The result of :func:`rollyaw_ros.analysis.parametric_eval.evaluate` (delays in roll periods, rates in
        Hz, roll periods in s, false alarms per hour).
    path : str or pathlib.Path
        The image file to write (its suffix picks the format).
    """
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    names = ('detector', *ev.meta['baselines'])
    rates = ev.meta['rates_Hz']
    fig, axes = plt.subplots(1, 3, figsize=(17, 5.2))
    ax = axes[0]
    for i, name in enumerate(names):
        for j, rate in enumerate(rates):
            d = ev.delays.get(f'{rate:g} Hz/{name}', np.array([]))
            if not d.size:
                continue
            x = np.sort(np.where(np.isfinite(d), d, 1e9))
            y = np.arange(1, x.size + 1) / x.size
            ax.step(x, y, where='post', color=f'C{i}', ls=('-', '--', ':', '-.')[j % 4],
                    label=f'{name}, {rate:g} Hz')
    ax.axvline(1.0, color='k', lw=0.8)
    ax.set_xlim(-3, 10)
    ax.set_ylim(0, 1)
    ax.set_xlabel('alarm delay after the envelope doubles (roll periods)')
    ax.set_ylabel('fraction of onsets alarmed')
    ax.set_title('(a) delay after doubling (the target: within 1 period)')
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc='lower right')
    else:
        ax.text(0.5, 0.5, 'no onset doubled', transform=ax.transAxes, ha='center')
    ax = axes[1]
    growths = ev.meta['growths']
    periods = ev.meta['periods_s']
    width = 0.8 / max(1, len(periods) * len(rates))
    for i, rate in enumerate(rates):
        for j, period in enumerate(periods):
            rows = [r for r in ev.onsets if r['detector'] == 'detector' and r['rate_Hz'] == rate
                    and r['period_s'] == period]
            hr = []
            for g in growths:
                sel = [r for r in rows if r['growth_per_period'] == g]
                n = sum(r['onsets'] for r in sel)
                hr.append(sum(r['hits'] for r in sel) / n if n else np.nan)
            ax.bar(np.arange(len(growths)) + (i * len(periods) + j) * width, hr, width,
                   label=f'T0 {period:g} s, {rate:g} Hz')
    ax.axhline(0.9, color='k', lw=0.8)
    ax.set_xticks(np.arange(len(growths)) + 0.4 - width / 2, [f'{g:g}' for g in growths])
    ax.set_xlabel('nominal growth sigma T0 per roll period')
    ax.set_ylabel('hit rate (alarm within 1 period of doubling)')
    ax.set_ylim(0, 1)
    ax.set_title('(b) the detector: hit rate (the target: 0.9)')
    ax.legend(fontsize=7)
    ax = axes[2]
    fams = ev.meta['families']
    width = 0.8 / max(1, len(names) * len(rates))
    for i, name in enumerate(names):
        for j, rate in enumerate(rates):
            rows = {r['family']: r for r in ev.nulls if r['detector'] == name and r['rate_Hz'] == rate}
            x = np.arange(len(fams)) + (i * len(rates) + j) * width
            rate_h = [rows[f]['false_alarms_per_h'] if f in rows else np.nan for f in fams]
            up = [rows[f]['false_alarms_per_h_upper95'] if f in rows else np.nan for f in fams]
            ax.bar(x, rate_h, width, color=f'C{i}', alpha=0.5 + 0.5 * (j == 0), label=f'{name}, {rate:g} Hz')
            ax.plot(x, up, 'v', color=f'C{i}', ms=4)
    ax.axhline(0.1, color='k', lw=0.8)
    ax.set_yscale('symlog', linthresh=0.01)
    ax.set_xticks(np.arange(len(fams)) + 0.4 - width / 2, fams)
    ax.set_ylabel('false alarms per hour (bars; 95 % upper bound: triangles)')
    ax.set_title('(c) false alarms (the target: <= 0.1 per hour)')
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
