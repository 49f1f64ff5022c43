"""Is the quiet-window probability calibrated? (issue 25 item 3; docs/parametric_roll.md, *Quiet windows*).

Realizations of an independent truth (:mod:`rollyaw_ros.truth.rk4_truth`: quadratic roll damping, a JONSWAP
beam sea; it shares no code with the filter) of the node's default vessel (or, with ``ship``, that vessel
Froude-scaled to another length and roll period, the node still on its own file) in several sea states, the IMU
at ``rate`` Hz with the node's noise, replayed through the node's application core
(:class:`~rollyaw_ros.app.replay.Replay`, the default parameters, the sea state told on the topics or, with
``told`` false, none: the data-driven model, ticks at ``update_rate``). At
forecast origins every ``spacing`` s after ``burn_in`` (the quiet-window evaluation at that tick), the
predicted ``quiescent_probability`` -- P(|roll| < ``quiescence_roll_limit`` over the next ``quiescence_window``
s) from the published forecast's joint Gaussian -- is compared with what the truth did: was |true roll| below the
limit at every truth sample of the window?

Reported for the node (``node``) and two baselines on the same origins:

* ``persistence of quiet``: quiet predicted (p = 1) when the measured IMU roll was below the limit over the
  last window, else p = 0;
* ``climatology``: the fraction of quiet windows in the measured IMU roll of the same record before the origin
  (windows ending every second; 0.5 before the first).

For each: a reliability table (the observed fraction of quiet windows among origins whose predicted probability
lies in a bin, against the bin's mean probability; bins 0-0.2, 0.2-0.8, 0.8-1 and tenths), the Brier score, and
at p >= ``decision`` the hit rate (quiet windows predicted quiet, over all quiet windows) and the false-quiet
rate (origins predicted quiet whose window was not, over all predicted quiet).
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..app import parameters as P
from ..app.replay import Replay
from ..io.recording import Event
from ..truth.rk4_truth import Scenario, simulate
from .knowledge_eval import ship_for

if TYPE_CHECKING:
    from ..core.vessel import Vessel

COARSE_BINS = (0.0, 0.2, 0.8, 1.0)
TRUTH_RATE = 10.0        # Hz: the truth's sampling below it (a 1 Hz IMU's truth runs at 10 Hz, the outcome on it)
FINE_BINS = tuple(np.round(np.linspace(0.0, 1.0, 11), 6))
PREDICTORS = ('node', 'persistence of quiet', 'climatology')   # node: its quiescent_probability


@dataclass
class QuiescenceEvalConfig:
    """The options of the quiet-window reliability evaluation (SI but the rates, Hz, and the limits, deg).

    Attributes
    ----------
    seas : tuple
        ((Hs m, Tp s, roll limit deg), ...): the seas and the |roll| limit of their quiet windows.
    runs : int
        Realizations per sea.
    duration : float
        Record length, s (the truth runs a quiet window longer).
    burn_in : float
        Time before the first forecast origin, s.
    spacing : float
        Time between forecast origins, s.
    rate : float
        IMU sample rate, Hz (the truth at :data:`TRUTH_RATE` or faster, the outcome judged on every truth sample).
    update_rate : float
        Rate of the core's ticks, Hz (the quiet windows are evaluated at ticks).
    quad_zeta : float
        The truth's quadratic roll damping, a fraction of critical at 10 deg roll amplitude (dimensionless).
    decision : float
        The probability at or above which a window is called quiet.
    seed : int
        Random seed (with Hs and Tp).
    overrides : tuple
        ((parameter, value), ...) on top of the node's defaults (:mod:`rollyaw_ros.app.parameters`).
    told : bool
        The true Hs and Tp on the topics; False: no sea state at all (the node's data-driven model, as on a ship
        without wave sensors).
    ship : str
        '' (the truth's ship is the node's vessel) or '<length>m-<period>s': the truth's ship is the node's vessel
        Froude-scaled to that length and roll period (:func:`~.knowledge_eval.ship_for`), the node still on its
        own vessel file, and every sea scaled with the length (Hs x the scale, Tp x its root); limits unchanged.
    rate_limit_factor : float
        0: roll limits only; > 0: a quiet window also keeps |roll rate| below this times the roll limit times
        the sea's peak frequency 2 pi / Tp (``quiescence_roll_rate_limit``; the truth's own roll rate judges it,
        the baselines the IMU roll's differences over 1 s).
    """

    # (Hs m, Tp s, roll limit deg): the default vessel rolls 1.2 deg (std) in 5 cm of sea at 8 s and 6 deg in
    # 1 m at 16 s; a crew sets its own limit, so the cases pair seas with limits that leave windows quiet
    # sometimes (roll std / limit from about 0.3 to 1)
    seas: tuple = ((0.05, 8.0, 2.5), (0.1, 8.0, 2.5), (0.3, 14.0, 2.5), (0.3, 14.0, 5.0), (0.6, 14.0, 5.0),
                   (1.0, 16.0, 8.0), (1.0, 16.0, 12.0), (2.0, 16.0, 15.0), (1.0, 6.0, 5.0), (2.0, 6.0, 10.0))
    runs: int = 3                     # realizations per sea
    duration: float = 600.0           # s
    burn_in: float = 120.0            # s
    spacing: float = 10.0             # s between forecast origins
    rate: float = 10.0                # IMU Hz
    update_rate: float = 2.0          # Hz of the core's ticks (the quiet windows are evaluated at ticks)
    quad_zeta: float = 0.10
    decision: float = 0.9             # p at or above which a window is called quiet
    seed: int = 25
    overrides: tuple = ()             # ((parameter, value), ...) on top of the node's defaults
    told: bool = True                 # the sea state (Hs, Tp) on the topics; False: none (the data-driven model)
    ship: str = ''                    # '<length>m-<period>s': the truth's ship, the node's vessel Froude-scaled
    rate_limit_factor: float = 0.0    # > 0: also |roll rate| < factor x limit x 2 pi / Tp (the node's rate limit)


def _events(t, roll_meas, yaw_meas, told):
    out = [] if told is None else [Event(float(t[0]), 'significant_height', told[0]),
                                   Event(float(t[0]), 'peak_period', told[1])]
    out += [Event(float(t[k]), 'imu', (float(roll_meas[k]), float(yaw_meas[k])), None) for k in range(t.size)]
    return out


def _quiet_after(t, x, origins, window, limit):
    """For each origin: |x| < limit at every sample of [origin, origin + window] (NaN past the record)."""
    bad = np.concatenate([[0], np.cumsum(np.abs(x) >= limit)])
    lo = np.searchsorted(t, origins - 1e-9, side='left')
    hi = np.searchsorted(t, origins + window + 1e-9, side='right')
    out = ((bad[hi] - bad[lo]) == 0).astype(float)
    out[origins + window > t[-1] + 1e-9] = math.nan
    return out


def _differenced(t, x, span=1.0):
    """The rate of ``x`` by central differences over about ``span`` s (one-sided at the ends)."""
    n = max(1, int(round(0.5 * span / float(np.median(np.diff(t))))))
    k = np.arange(t.size)
    lo, hi = np.maximum(k - n, 0), np.minimum(k + n, t.size - 1)
    return (x[hi] - x[lo]) / (t[hi] - t[lo])


def _climatology(t, meas, origins, window, limit):
    """The fraction of quiet windows (ending every second) in ``meas`` before each origin (0.5 before any)."""
    ends = np.arange(t[0] + window, t[-1] + 1e-9, 1.0)
    quiet = _quiet_after(t, meas, ends - window, window, limit)
    csum = np.concatenate([[0.0], np.cumsum(np.nan_to_num(quiet))])
    n = np.searchsorted(ends, origins + 1e-9, side='right')
    return np.where(n > 0, csum[n] / np.maximum(n, 1), 0.5)


def _cat(arrays):
    return np.concatenate(arrays) if arrays else np.zeros(0)


def evaluate_sea(vessel: Vessel, hs: float, tp: float, limit_deg: float, cfg: QuiescenceEvalConfig,
                 progress: Callable[[str], object] | None = None) -> dict[str, object]:
    """Predicted quiet probabilities and the truth's outcomes over the origins of one sea.

    {'p': {predictor: (M,)}, 'quiet': (M,), 'roll_std_deg'} over the origins of every realization of one sea
    (Hs m, Tp s) with the roll limit ``limit_deg``.

    Parameters
    ----------
    vessel : Vessel
        The ship of the truth and of the node.
    hs : float
        Significant wave height, m.
    tp : float
        Peak period, s.
    limit_deg : float
        The |roll| limit of a quiet window, deg.
    cfg : QuiescenceEvalConfig
        Runs, duration (s), burn-in (s), origin spacing (s), rates (Hz), damping, seed and overrides.
    progress : callable or None
        Called with a one-line description after every realization.

    Returns
    -------
    dict
        ``p``: {predictor of :data:`PREDICTORS`: (M,) predicted probabilities}; ``quiet``: (M,) 1.0 where the
        truth's |roll| stayed below the limit over the window, else 0.0; ``roll_std_deg``: the truth's roll
        standard deviation after the burn-in, deg; ``hs_m``, ``tp_s``: the sea the truth ran (m, s; scaled with
        ``cfg.ship``).
    """
    values = dict(P.defaults(), sea_state_source='topics', update_rate=cfg.update_rate,
                  quiescence_roll_limit=math.radians(limit_deg), **dict(cfg.overrides))
    limit, window = values['quiescence_roll_limit'], values['quiescence_window']
    rate_limit = None
    rng = np.random.default_rng([cfg.seed, int(round(100 * hs)), int(round(100 * tp))])
    ship = vessel
    if cfg.ship:
        ship, _ = ship_for(vessel, cfg.ship)
        scale = ship.length / vessel.length
        hs, tp = hs * scale, tp * math.sqrt(scale)
    if cfg.rate_limit_factor > 0:
        rate_limit = values['quiescence_roll_rate_limit'] = cfg.rate_limit_factor * limit * 2.0 * math.pi / tp
    sc = Scenario(f'Hs {hs:g} Tp {tp:g}', sea='jonswap', hs=hs, omega=2.0 * math.pi / tp, quad_zeta=cfg.quad_zeta)
    every = max(1, int(round(TRUTH_RATE / cfg.rate)))     # a slow IMU samples a truth that runs at 10 Hz
    truth = simulate(ship, sc, cfg.duration + window, cfg.rate * every, cfg.runs, rng, values['roll_sigma'],
                     values['yaw_sigma'])
    t = np.asarray(truth.t, dtype=float)
    ti = t[::every]
    p = {k: [] for k in PREDICTORS}
    quiet = []
    for r in range(cfg.runs):
        taken = {}

        def probe(tick, core, taken=taken):
            q = core.quiet
            if q.latest is not None and q.latest_t == tick and tick >= t[0] + cfg.burn_in - 1e-9:
                slot = int(math.floor((tick - t[0] - cfg.burn_in) / cfg.spacing + 1e-9))
                taken.setdefault(slot, (tick, q.probability))

        rep = Replay(values, vessel, on_tick=probe)
        rep.run(_events(ti, truth.roll_meas[::every, r], truth.yaw_meas[::every, r], (hs, tp) if cfg.told else None),
                [])
        rep.close()
        if not taken:
            continue
        origins = np.array([v[0] for _, v in sorted(taken.items())])
        outcome = _quiet_after(t, truth.roll[:, r], origins, window, limit)
        meas = truth.roll_meas[::every, r]                   # what the IMU gave
        past = _quiet_after(ti, meas, origins - window, window, limit)
        before = _climatology(ti, meas, origins, window, limit)
        if rate_limit is not None:                           # the truth's own rate; the IMU's over 1 s
            outcome = np.fmin(outcome, _quiet_after(t, truth.roll_rate[:, r], origins, window, rate_limit))
            rate = _differenced(ti, meas)
            past = np.fmin(past, _quiet_after(ti, rate, origins - window, window, rate_limit))
            before = _climatology(ti, np.where(np.abs(rate) < rate_limit, meas, np.inf), origins, window, limit)
        keep = np.isfinite(outcome)
        p['node'].append(np.array([v[1] for _, v in sorted(taken.items())])[keep])
        p['persistence of quiet'].append(np.nan_to_num(past[keep]))
        p['climatology'].append(before[keep])
        quiet.append(outcome[keep])
        if progress is not None:
            progress(f'Hs {hs:g} m Tp {tp:g} s limit {limit_deg:g} deg run {r}')
    return {'p': {k: _cat(v) for k, v in p.items()}, 'quiet': _cat(quiet), 'hs_m': hs, 'tp_s': tp,
            'roll_std_deg': math.degrees(float(np.std(truth.roll[t >= t[0] + cfg.burn_in])))}


def reliability(p: np.ndarray, quiet: np.ndarray, edges: Sequence[float]) -> list[dict[str, object]]:
    """The reliability table: one row per probability bin.

    Rows per bin [lo, hi) (the last closed): count, mean predicted probability, observed quiet fraction and
    its binomial standard error.

    Parameters
    ----------
    p : numpy.ndarray
        (M,) predicted probabilities of a quiet window.
    quiet : numpy.ndarray
        (M,) outcomes, 1.0 quiet, 0.0 not.
    edges : sequence of float
        Increasing bin edges in [0, 1] (:data:`COARSE_BINS`, :data:`FINE_BINS`).

    Returns
    -------
    list of dict
        ``bin`` ('lo-hi'), ``cases``, ``mean_probability``, ``observed_fraction``, ``observed_se`` (NaN for an
        empty bin).
    """
    rows = []
    for i in range(len(edges) - 1):
        lo, hi = edges[i], edges[i + 1]
        sel = (p >= lo) & ((p < hi) if i < len(edges) - 2 else (p <= hi))
        n = int(sel.sum())
        obs = float(quiet[sel].mean()) if n else math.nan
        rows.append(dict(bin=f'{lo:g}-{hi:g}', cases=n, mean_probability=float(p[sel].mean()) if n else math.nan,
                         observed_fraction=obs,
                         observed_se=math.sqrt(obs * (1 - obs) / n) if n else math.nan))
    return rows


def scores(p: np.ndarray, quiet: np.ndarray, decision: float) -> dict[str, object]:
    """Brier score, hit rate and false-quiet rate at p >= ``decision``.

    Parameters
    ----------
    p : numpy.ndarray
        (M,) predicted probabilities of a quiet window.
    quiet : numpy.ndarray
        (M,) outcomes, 1.0 quiet, 0.0 not.
    decision : float
        The probability at or above which a window is called quiet.

    Returns
    -------
    dict
        ``cases``, ``quiet_fraction``, ``brier``, ``called_quiet``, ``hit_rate`` (quiet windows called quiet,
        over all quiet windows), ``false_quiet_rate`` (called quiet but not, over all called quiet); fractions,
        NaN when undefined.
    """
    called = p >= decision
    n_quiet = quiet.sum()
    return dict(cases=int(p.size), quiet_fraction=float(quiet.mean()) if p.size else math.nan,
                brier=float(np.mean((p - quiet) ** 2)) if p.size else math.nan,
                called_quiet=int(called.sum()),
                hit_rate=float((called & (quiet == 1)).sum() / n_quiet) if n_quiet else math.nan,
                false_quiet_rate=float((called & (quiet == 0)).sum() / called.sum()) if called.any() else math.nan)


def evaluate(vessel: Vessel, cfg: QuiescenceEvalConfig,
             progress: Callable[[str], object] | None = None) -> dict[str, object]:
    """Every sea of ``cfg``: {'seas': [per-sea summary], 'predictors': {name: {'scores', 'coarse', 'fine'}}}.

    Parameters
    ----------
    vessel : Vessel
        The ship of the truth and of the node.
    cfg : QuiescenceEvalConfig
        The seas, limits (deg) and options.
    progress : callable or None
        Called with a one-line description after every realization.

    Returns
    -------
    dict
        ``seas``: per sea ``hs_m`` (m), ``tp_s`` (s), ``roll_limit_deg`` (deg), ``cases``, ``roll_std_deg``
        (deg), ``quiet_fraction``, ``mean_probability``; ``predictors``: {name: {``scores`` (:func:`scores`),
        ``coarse``, ``fine`` (:func:`reliability`)}}; ``probabilities``: {name: list of p}; ``quiet``: the
        outcomes (lists, for JSON).
    """
    seas, ps, qs = [], {k: [] for k in PREDICTORS}, []
    for hs, tp, limit in cfg.seas:
        got = evaluate_sea(vessel, hs, tp, limit, cfg, progress)
        seas.append(dict(hs_m=got['hs_m'], tp_s=got['tp_s'], roll_limit_deg=limit, cases=int(got['quiet'].size),
                         roll_std_deg=got['roll_std_deg'],
                         quiet_fraction=float(got['quiet'].mean()) if got['quiet'].size else math.nan,
                         mean_probability=float(got['p']['node'].mean()) if got['quiet'].size else math.nan))
        for k in PREDICTORS:
            ps[k].append(got['p'][k])
        qs.append(got['quiet'])
    quiet = np.concatenate(qs)
    out = {}
    for k in PREDICTORS:
        p = np.concatenate(ps[k])
        out[k] = dict(scores=scores(p, quiet, cfg.decision), coarse=reliability(p, quiet, COARSE_BINS),
                      fine=reliability(p, quiet, FINE_BINS))
    return {'seas': seas, 'predictors': out, 'probabilities': {k: np.concatenate(ps[k]).tolist() for k in PREDICTORS},
            'quiet': quiet.tolist()}


def markdown(result: dict[str, object], decision: float = 0.9) -> str:
    """The tables of docs/parametric_roll.md, *Quiet windows*.

    Parameters
    ----------
    result : dict
        The result of :func:`evaluate`.
    decision : float
        The probability at or above which a window is called quiet (the header's).

    Returns
    -------
    str
        Two Markdown tables: per predictor (Brier, coarse reliability, rates in %), per sea (m, s, deg).
    """
    lines = ['| predictor | cases | Brier | bin 0-0.2: mean p / observed (n) | 0.2-0.8 | 0.8-1 | '
             f'hit rate at p ≥ {decision:g} | false-quiet rate |', '|---|---|---|---|---|---|---|---|']
    for k, r in result['predictors'].items():
        s = r['scores']
        bins = ' | '.join(f"{b['mean_probability']:.3f} / {b['observed_fraction']:.3f} ({b['cases']})"
                          if b['cases'] else '— (0)' for b in r['coarse'])
        lines.append(f"| {k} | {s['cases']} | {s['brier']:.3f} | {bins} | {100 * s['hit_rate']:.1f} % | "
                     f"{100 * s['false_quiet_rate']:.1f} % |")
    lines += ['', '| Hs (m) | Tp (s) | roll std (deg) | limit (deg) | cases | observed quiet | mean predicted p |',
              '|---|---|---|---|---|---|---|']
    for s in result['seas']:
        lines.append(f"| {s['hs_m']:g} | {s['tp_s']:g} | {s['roll_std_deg']:.2f} | {s['roll_limit_deg']:g} | "
                     f"{s['cases']} | "
                     f"{s['quiet_fraction']:.3f} | {s['mean_probability']:.3f} |")
    return '\n'.join(lines)


def reliability_plot(result: dict[str, object], path: str | Path) -> None:
    """The reliability diagram (tenths) of every predictor, with the diagonal, to ``path`` (PNG).

    Parameters
    ----------
    result : dict
        The result of :func:`evaluate`.
    path : str or pathlib.Path
        The image file to write.
    """
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 5.0))
    ax.plot([0, 1], [0, 1], color='0.6', lw=1, label='perfect')
    ax.fill_between([0, 1], [-0.1, 0.9], [0.1, 1.1], color='0.9', label='±0.1')
    for k, r in result['predictors'].items():
        rows = [b for b in r['fine'] if b['cases']]
        ax.plot([b['mean_probability'] for b in rows], [b['observed_fraction'] for b in rows], 'o-', label=k)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_xlabel('predicted quiescent probability')
    ax.set_ylabel('observed fraction of quiet windows')
    ax.set_title('Quiet windows: reliability')
    ax.legend(loc='upper left', fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
