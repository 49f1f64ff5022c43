"""Issue 13's node criterion, measured: the filter on the IMU sea-state estimate vs on the true sea state.

"The node in ``auto`` with no ``wave/*`` publisher runs the filter on the IMU estimate and its 5 s roll forecast
is within 1.5x of what it achieves with the true sea state given on the topics." Both runs are the node's code
path offline (:class:`~rollyaw_ros.app.replay.Replay`: the node's own application core, parameters and
rules, event for event) on the same realization of the independent truth (:mod:`rollyaw_ros.truth.rk4_truth`:
JONSWAP, beam seas, quadratic roll damping ``quad_zeta`` as the kf-eval scenarios; IMU roll and heading with the node's
``roll_sigma`` / ``yaw_sigma`` noise at ``rate`` Hz):

* ``topics``: ``sea_state_source: topics``, the truth's Hs, Tp and gamma on wave/significant_height and
  wave/peak_period every second (a wave radar); the IMU estimator is off (``sea_estimate_period: 0``: in
  ``topics`` it never drives the filter, so the forecast is the same);
* ``auto``: ``sea_state_source: auto`` and no wave/* message: the filter starts on the first valid IMU
  estimate (after ``sea_min_window``) and follows the estimate every ``sea_estimate_period``;
* baselines on the same realization and forecast origins: ``zero`` (the roll's own RMS), ``persistence``
  (the true roll at the origin held) and ``ar`` (:class:`~rollyaw_ros.analysis.arpredict.OnlineAR`, AR(16) on
  the measured roll at 2 Hz, as kf-eval).

Scored: the 5 s roll forecast made every second over the last ``score_last`` s of each ``duration`` s record,
against the true roll (RMS, rad). Nothing is tuned to a seed; the seeds are independent realizations.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..app import parameters as P
from ..app.replay import Replay, score
from ..io.recording import Event
from ..truth.periodic_truth import simulate_periodic
from ..truth.rk4_truth import Scenario, TruthRun, simulate
from .arpredict import forecasts_at as ar_forecasts_at

if TYPE_CHECKING:
    from ..core.vessel import Vessel

HORIZON = 5.0
MODES = ('topics', 'auto')


@dataclass
class NodeEvalConfig:
    """The cases of the node evaluation (module docstring).

    Attributes
    ----------
    seeds : int
        Realizations per sea state.
    duration : float
        Record length, s.
    score_last : float
        The scored end of the record, s.
    rate : float
        IMU rate, Hz.
    seas : tuple of (float, float)
        (Hs m, Tp s) of each sea state.
    gamma : float
        JONSWAP peak enhancement, dimensionless.
    quad_zeta : float
        The truth's quadratic roll damping, fraction of critical at 10 deg.
    components : int
        Wave components of the truth.
    seed : int
        Base seed.
    truth : str
        'time-domain' or 'periodic': truth/periodic_truth.py (frequency-dependent coefficients).
    params : dict
        Node parameter overrides for both runs.
    """

    seeds: int = 3
    duration: float = 2400.0
    score_last: float = 1200.0
    rate: float = 10.0
    seas: tuple[tuple[float, float], ...] = ((1.0, 7.0), (2.0, 9.0), (2.5, 11.0), (4.0, 14.0))     # (Hs m, Tp s)
    gamma: float = 3.3
    quad_zeta: float = 0.10
    components: int = 80
    seed: int = 13
    truth: str = 'time-domain'      # or 'periodic': truth/periodic_truth.py (frequency-dependent coefficients)
    params: dict = field(default_factory=dict)       # node parameter overrides for both runs


def node_values(mode: str, overrides: dict | None = None) -> tuple[dict, Vessel]:
    """The node's parameters (defaults + ``overrides``) of one mode, checked.

    Parameters
    ----------
    mode : str
        'topics' or 'auto' (``sea_state_source``).
    overrides : dict or None
        Parameter overrides.

    Returns
    -------
    tuple of (dict, Vessel)
        The parameter values and the vessel they name.

    Raises
    ------
    ValueError
        When the parameters do not pass the node's checks.
    """
    values = dict(P.defaults(), **(overrides or {}))
    values['sea_state_source'] = mode
    if mode == 'topics':
        values['sea_estimate_period'] = 0.0
    reasons, vessel = P.check(values)
    if reasons:
        raise ValueError('; '.join(reasons))
    return values, vessel


def events_of(truth: TruthRun, run: int, mode: str, hs: float, tp: float, rate: float) -> list[Event]:
    """Replay events of one truth run: IMU (with the true roll and heading) at every sample.

    In ``topics`` also Hs and Tp every second.

    Parameters
    ----------
    truth : TruthRun
        The truth.
    run : int
        Which realization.
    mode : str
        'topics' or 'auto'.
    hs : float
        Significant wave height, m.
    tp : float
        Peak period, s.
    rate : float
        IMU rate, Hz.

    Returns
    -------
    list of Event
        The events, in time order.
    """
    out, every = [], max(1, int(round(rate)))
    for k, t in enumerate(truth.t):
        if mode == 'topics' and k % every == 0:
            out += [Event(float(t), 'significant_height', hs), Event(float(t), 'peak_period', tp)]
        out.append(Event(float(t), 'imu', (float(truth.roll_meas[k, run]), float(truth.yaw_meas[k, run])),
                         (float(truth.roll[k, run]), float(truth.yaw[k, run]))))
    return out


def _baselines(truth, run, origins, rate):
    """{name: 5 s roll forecast RMS (rad)} of zero, persistence and AR at the origin indices."""
    h = int(round(HORIZON * rate))
    target = truth.roll[origins + h, run]
    fc = ar_forecasts_at(truth.roll_meas[:, run:run + 1], rate, origins, [HORIZON])[:, 0, 0]
    rms = lambda e: float(np.sqrt(np.nanmean(np.square(e))))  # noqa: E731
    return {'zero': rms(target), 'persistence': rms(truth.roll[origins, run] - target), 'ar': rms(fc - target)}


def run_case(vessel: Vessel, cfg: NodeEvalConfig, index: int, hs: float, tp: float, seed: int) -> dict:
    """One sea state and seed: the 5 s roll forecast RMS of each mode and baseline.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    cfg : NodeEvalConfig
        The evaluation's settings.
    index : int
        The sea state's index in ``cfg.seas``.
    hs : float
        Significant wave height, m.
    tp : float
        Peak period, s.
    seed : int
        Seed.

    Returns
    -------
    dict
        {mode or baseline: RMS rad, 'estimates': [...], ...}.
    """
    sc = Scenario(f'Hs {hs:g} Tp {tp:g}', sea='jonswap', hs=hs, omega=2.0 * math.pi / tp, gamma=cfg.gamma,
                  quad_zeta=cfg.quad_zeta, components=cfg.components)
    values, _ = node_values('topics', cfg.params)
    rng = np.random.default_rng([cfg.seed, index, seed])
    solver = simulate_periodic if cfg.truth == 'periodic' else simulate
    truth = solver(vessel, sc, cfg.duration + HORIZON, cfg.rate, 1, rng, values['roll_sigma'], values['yaw_sigma'])
    start = cfg.duration - cfg.score_last
    out = {'hs_m': hs, 'tp_s': tp, 'seed': seed}
    origins = None
    for mode in MODES:
        values, _ = node_values(mode, cfg.params)
        rep = Replay(values, vessel)
        rows = rep.run(events_of(truth, 0, mode, hs, tp, cfg.rate), [HORIZON], every=1.0, after=start)
        rep.close()
        got = score(rows, [HORIZON]) if rows else None
        out[mode] = got['roll_fc_5_rms_rad'] if got else math.nan
        if mode == 'auto':
            valid = [e for e in rep.estimates if e.valid]
            out['estimates'] = len(rep.estimates)
            out['valid_estimates'] = len(valid)
            out['first_valid_s'] = valid[0].time_s if valid else math.nan
            late = [e for e in valid if e.time_s >= start]
            out['hs_est_m'] = float(np.median([e.hs_m for e in late])) if late else math.nan
            out['tp_est_s'] = float(np.median([e.tp_s for e in late])) if late else math.nan
            out['gamma_est'] = float(np.median([e.gamma for e in late])) if late else math.nan
        if origins is None and rows:
            t = np.array([r[0] for r in rows])
            origins = np.round(t[t <= cfg.duration + 1e-6] * cfg.rate).astype(int)
    out.update(_baselines(truth, 0, origins, cfg.rate))
    out['ratio'] = out['auto'] / out['topics']
    return out


def evaluate(vessel: Vessel, cfg: NodeEvalConfig, jobs: int = 1, progress: Callable[[dict], object] | None = None
             ) -> list[dict]:
    """Every (sea state, seed) of ``cfg``: a list of :func:`run_case` dicts.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    cfg : NodeEvalConfig
        The evaluation's settings.
    jobs : int
        Worker processes.
    progress : callable or None
        Called with each finished case.

    Returns
    -------
    list of dict
        The :func:`run_case` rows, in task order.
    """
    tasks = [(i, hs, tp, s) for i, (hs, tp) in enumerate(cfg.seas) for s in range(cfg.seeds)]
    if jobs <= 1:
        out = []
        for task in tasks:
            out.append(run_case(vessel, cfg, *task))
            if progress:
                progress(out[-1])
        return out
    from concurrent.futures import ProcessPoolExecutor
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(run_case, vessel, cfg, *task) for task in tasks]
        out = []
        for f in futures:
            out.append(f.result())
            if progress:
                progress(out[-1])
    return out


def markdown(results: Sequence[dict], cfg: NodeEvalConfig) -> str:
    """The table of docs/node.md: per sea state, 5 s roll forecast RMS (deg, pooled over seeds) per method.

    Parameters
    ----------
    results : sequence of dict
        :func:`evaluate`'s rows.
    cfg : NodeEvalConfig
        The evaluation's settings.

    Returns
    -------
    str
        A Markdown table.
    """
    names = ('topics', 'auto', 'zero', 'persistence', 'ar')
    lines = [f'| Hs (m) | Tp (s) | seeds | true sea on topics | auto, IMU estimate | ratio auto/topics (per seed) | '
             f'zero | persistence | AR | estimated Hs / Tp / gamma (median, last {cfg.score_last:g} s) | '
             'first valid estimate (s) |', '|---|---|---|---|---|---|---|---|---|---|---|']
    for hs, tp in cfg.seas:
        rs = [r for r in results if r['hs_m'] == hs and r['tp_s'] == tp]
        if not rs:
            continue
        pooled = {n: math.degrees(math.sqrt(np.nanmean([r[n] ** 2 for r in rs]))) for n in names}
        ratios = ', '.join(f'{r["ratio"]:.2f}' for r in rs)
        est = (f'{np.nanmedian([r["hs_est_m"] for r in rs]):.2f} m / {np.nanmedian([r["tp_est_s"] for r in rs]):.2f}'
               f' s / {np.nanmedian([r["gamma_est"] for r in rs]):.1f}')
        first = ', '.join(f'{r["first_valid_s"]:.0f}' for r in rs)
        lines.append(f'| {hs:g} | {tp:g} | {len(rs)} | {pooled["topics"]:.2f}° | {pooled["auto"]:.2f}° | '
                     f'{pooled["auto"] / pooled["topics"]:.2f} ({ratios}) | {pooled["zero"]:.2f}° | '
                     f'{pooled["persistence"]:.2f}° | {pooled["ar"]:.2f}° | {est} | {first} |')
    ratios = [r['ratio'] for r in results]
    lines.append('')
    lines.append(f'All {len(results)} runs: ratio auto/topics median {np.nanmedian(ratios):.2f}, max '
                 f'{np.nanmax(ratios):.2f}; within 1.5x in {sum(x <= 1.5 for x in ratios)} of {len(ratios)}.')
    return '\n'.join(lines)
