"""Issue 23's self-calibration criterion, measured: "on your own truth with a vessel file whose GM is 30 % off,
the self-calibrated model's 5 s forecast is within 1.2x of the correct model's".

Each case is one realization of an independent truth (:mod:`rollyaw_ros.truth.periodic_truth`, quadratic roll
damping, frequency-dependent coefficients; or :mod:`rollyaw_ros.truth.rk4_truth`) of the ship with its true GM,
replayed through the node's application core (:class:`~rollyaw_ros.app.replay.Replay`) three ways, the true sea
state given on the topics every second (Hs, Tp) and the IMU at ``rate`` Hz:

* ``correct``: the vessel file with the true GM;
* ``calibrated``: a vessel file whose GM is ``gm_error`` off, ``self_calibration`` on (the default);
* ``uncalibrated``: the same wrong file, ``self_calibration`` off;

plus the zero forecast and the model-free AR(16) of kf-eval on the same realization. Scored: the 5 s roll
forecast made every second over the last ``score_last`` s, against the true roll (RMS, rad).
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from ..app import parameters as P
from ..app.replay import Replay, score
from ..io.recording import Event
from ..truth.periodic_truth import simulate_periodic
from ..truth.rk4_truth import Scenario, simulate
from .arpredict import forecasts_at as ar_forecasts_at

if TYPE_CHECKING:
    from ..core.vessel import Vessel

HORIZON = 5.0
MODES = ('correct', 'calibrated', 'uncalibrated')


@dataclass
class CalibrationEvalConfig:
    """The cases of the self-calibration evaluation.

    Attributes
    ----------
    seeds : int
        Seeds per sea and GM error.
    duration : float
        Record length, s.
    score_last : float
        The scored end of the record, s.
    rate : float
        IMU rate, Hz.
    seas : tuple of (float, float)
        (Hs m, Tp s) of each sea.
    gm_errors : tuple of float
        The vessel file's GM / the true GM - 1, dimensionless.
    quad_zeta : float
        The truth's quadratic roll damping, fraction of critical at 10 deg.
    truth : str
        'periodic' or 'time-domain'.
    seed : int
        Base seed.
    """

    seeds: int = 3
    duration: float = 1500.0
    score_last: float = 600.0
    rate: float = 5.0
    seas: tuple[tuple[float, float], ...] = ((2.0, 9.0), (3.0, 11.0))     # (Hs m, Tp s)
    gm_errors: tuple[float, ...] = (0.3, -0.3)  # the vessel file's GM / the true GM - 1
    quad_zeta: float = 0.10
    truth: str = 'periodic'                     # or 'time-domain'
    seed: int = 31


def _events(truth, hs, tp, rate):
    out, every = [], max(1, int(round(rate)))
    for k, t in enumerate(truth.t):
        if k % every == 0:
            out += [Event(float(t), 'significant_height', hs), Event(float(t), 'peak_period', tp)]
        out.append(Event(float(t), 'imu', (float(truth.roll_meas[k, 0]), float(truth.yaw_meas[k, 0])),
                         (float(truth.roll[k, 0]), float(truth.yaw[k, 0]))))
    return out


def run_case(vessel: Vessel, cfg: CalibrationEvalConfig, hs: float, tp: float, gm_error: float, seed: int
             ) -> dict[str, float]:
    """One sea, GM error and seed: the 5 s roll forecast RMS of each mode and of the baselines.

    Parameters
    ----------
    vessel : Vessel
        The true vessel.
    cfg : CalibrationEvalConfig
        The evaluation's settings.
    hs : float
        Significant wave height, m.
    tp : float
        Peak period, s.
    gm_error : float
        The vessel file's GM / the true GM - 1, dimensionless.
    seed : int
        Seed of the truth.

    Returns
    -------
    dict
        {mode: 5 s roll forecast RMS (rad), 'zero', 'ar', 'calibrated_gm_m', ...}.
    """
    sc = Scenario(f'Hs {hs:g} Tp {tp:g}', sea='jonswap', hs=hs, omega=2.0 * math.pi / tp, quad_zeta=cfg.quad_zeta)
    values = dict(P.defaults(), vessel='baghfalaki2012_150m_viscous.yaml', sea_state_source='topics',
                  sea_estimate_period=60.0)
    rng = np.random.default_rng([cfg.seed, int(round(100 * hs)), int(round(10 * tp)), seed])
    solver = simulate_periodic if cfg.truth == 'periodic' else simulate
    truth = solver(vessel, sc, cfg.duration + HORIZON, cfg.rate, 1, rng, values['roll_sigma'], values['yaw_sigma'])
    events = _events(truth, hs, tp, cfg.rate)
    start = cfg.duration - cfg.score_last
    wrong = replace(vessel, gm=vessel.gm * (1.0 + gm_error), name=f'{vessel.name} (GM {gm_error:+.0%})')
    out = {'hs_m': hs, 'tp_s': tp, 'gm_error': gm_error, 'seed': seed, 'gm_true_m': vessel.gm}
    origins = None
    for mode in MODES:
        model = vessel if mode == 'correct' else wrong
        rep = Replay(dict(values, self_calibration=mode != 'uncalibrated'), model)
        rows = rep.run(events, [HORIZON], every=1.0, after=start)
        got = score(rows, [HORIZON]) if rows else None
        out[mode] = got['roll_fc_5_rms_rad'] if got else math.nan
        if mode == 'calibrated':
            cal = rep.core.ship.calibration
            out['calibrated_gm_m'] = cal.gm_m if cal is not None else math.nan
            out['calibration_note'] = rep.core.ship.note
        if origins is None and rows:
            t = np.array([r[0] for r in rows])
            origins = np.round(t[t <= cfg.duration + 1e-6] * cfg.rate).astype(int)
        rep.close()
    h = int(round(HORIZON * cfg.rate))
    target = truth.roll[origins + h, 0]
    fc = ar_forecasts_at(truth.roll_meas[:, :1], cfg.rate, origins, [HORIZON])[:, 0, 0]
    out['zero'] = float(np.sqrt(np.mean(target ** 2)))
    out['ar'] = float(np.sqrt(np.nanmean((fc - target) ** 2)))
    out['ratio'] = out['calibrated'] / out['correct']
    out['ratio_uncalibrated'] = out['uncalibrated'] / out['correct']
    return out


def evaluate(vessel: Vessel, cfg: CalibrationEvalConfig, progress: Callable[[dict], object] | None = None
             ) -> list[dict[str, float]]:
    """Every sea, GM error and seed: a list of :func:`run_case` dicts.

    Parameters
    ----------
    vessel : Vessel
        The true vessel.
    cfg : CalibrationEvalConfig
        The evaluation's settings.
    progress : callable or None
        Called with each finished row.

    Returns
    -------
    list of dict
        The :func:`run_case` rows.
    """
    rows = []
    for hs, tp in cfg.seas:
        for err in cfg.gm_errors:
            for seed in range(cfg.seeds):
                rows.append(run_case(vessel, cfg, hs, tp, err, seed))
                if progress is not None:
                    progress(rows[-1])
    return rows


def markdown(rows: Sequence[dict[str, float]]) -> str:
    """The table of docs/node.md, *Self-calibration*.

    Parameters
    ----------
    rows : sequence of dict
        :func:`evaluate`'s rows.

    Returns
    -------
    str
        A Markdown table, angles in deg.
    """
    lines = ['| sea | vessel file GM | seed | correct (deg) | calibrated (deg) | ratio | uncalibrated (deg) | ratio | '
             'calibrated GM (m) | zero (deg) | AR(16) (deg) |',
             '|---|---|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        lines.append(f"| Hs {r['hs_m']:g} m, Tp {r['tp_s']:g} s | {r['gm_error']:+.0%} | {r['seed']} | "
                     f"{math.degrees(r['correct']):.2f} | {math.degrees(r['calibrated']):.2f} | {r['ratio']:.2f} | "
                     f"{math.degrees(r['uncalibrated']):.2f} | {r['ratio_uncalibrated']:.2f} | "
                     f"{r['calibrated_gm_m']:.2f} (true {r['gm_true_m']:.2f}) | {math.degrees(r['zero']):.2f} | "
                     f"{math.degrees(r['ar']):.2f} |")
    return '\n'.join(lines)
