"""The forecast blend per horizon (issues 23 and 26; docs/kalman.md, "The forecast blend").

The node's application core (:class:`~rollyaw_ros.app.replay.Replay`, default parameters) replayed twice on the
same realizations of an independent truth (:mod:`rollyaw_ros.truth.rk4_truth`: quadratic roll damping, a JONSWAP
beam sea), with the forecast blend (``forecast_blend_window`` as installed) and without it (0: the filter's
forecast alone), on a ship of :func:`~rollyaw_ros.analysis.knowledge_eval.ship_for` that either knows nothing
(``imu only``: the default vessel file, no sea state) or has its own vessel file and the sea state told
(``told sea``). Scored at every horizon of ``horizons`` on forecasts made every second after ``burn_in``: the
roll RMS of both, of zero, persistence, the sliding AR(16), the linear predictor alone and the best linear
predictor (:mod:`.blp`, leave-one-out; :func:`~.knowledge_eval.baselines`) on the same samples, and the +-2 sigma
coverage of both.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.special import ndtr

from ..app import parameters as P
from ..app.replay import Replay
from ..estimation.linear_predictor import OnlinePredictor
from ..truth.rk4_truth import Scenario, simulate
from .knowledge_eval import baselines, imu_events, ship_for

PIT_BINS = 10             # the PIT's bins (flat: 1 / PIT_BINS in each)

if TYPE_CHECKING:
    from ..core.vessel import Vessel


@dataclass
class BlendEvalConfig:
    """The options of the per-horizon evaluation (SI but the IMU rate, Hz).

    Attributes
    ----------
    ship : str
        '<length>m-<period>s' (:func:`~rollyaw_ros.analysis.knowledge_eval.ship_for`).
    peak_ratio : float
        The sea's peak frequency over the roll frequency (dimensionless).
    hs : float
        Significant wave height, m (a regular wave: its height, twice the amplitude).
    sea : str
        'jonswap' or 'regular' (at ``peak_ratio`` x the roll frequency; told on ``wave/frequency`` and
        ``wave/amplitude``).
    level : str
        'told sea' (the ship's own file, Hs and Tp on the topics) or 'imu only' (the default file, nothing told).
    horizons : tuple
        Scored horizons, s.
    runs : int
        Realizations replayed and scored.
    blp_extra : int
        More realizations, only to train the best linear predictor.
    duration : float
        Record length scored, s.
    burn_in : float
        Time before the first scored origin, s.
    rate : float
        IMU sample rate, Hz.
    quad_zeta : float
        The truth's quadratic roll damping, fraction of critical at 10 deg (dimensionless).
    seed : int
        Random seed.
    overrides : tuple
        ((parameter, value), ...) on top of the node's defaults (:mod:`rollyaw_ros.app.parameters`).
    """

    ship: str = '150m-8.5s'
    peak_ratio: float = 1.0
    hs: float = 2.0                   # m
    sea: str = 'jonswap'
    level: str = 'told sea'
    horizons: tuple = (1.0, 2.0, 3.0, 5.0, 10.0, 15.0, 20.0, 30.0)   # s
    runs: int = 2
    blp_extra: int = 4
    duration: float = 900.0           # s
    burn_in: float = 180.0            # s
    rate: float = 10.0                # Hz
    quad_zeta: float = 0.10
    seed: int = 23
    overrides: tuple = ()             # ((parameter, value), ...) on top of the node's defaults


def evaluate(default_vessel: Vessel, cfg: BlendEvalConfig,
             progress: Callable[[str], object] | None = None) -> list[dict[str, float]]:
    """One row per horizon: RMS (deg) of the blend, the filter alone and the baselines, and both coverages.

    Parameters
    ----------
    default_vessel : Vessel
        The vessel file of the node as installed (Froude-scaled to the ship; the ``imu only`` level's model).
    cfg : BlendEvalConfig
        The ship, the sea and the options.
    progress : callable or None
        Called with a one-line description after every replay.

    Returns
    -------
    list of dict
        ``horizon_s`` (s), ``blend_deg``, ``filter_deg``, ``zero_deg``, ``persistence_deg``, ``ar_deg``,
        ``predictor_deg`` (the linear predictor alone), ``blp_deg`` (deg),
        ``blend_coverage``, ``filter_coverage`` (fractions of +-2 sigma), ``blend_pit``, ``filter_pit`` (the
        probability integral transform Phi((truth - mean) / sigma) in :data:`PIT_BINS` equal bins: the largest
        deviation of a bin's fraction from 1 / PIT_BINS; 0 for a flat one).

    Raises
    ------
    ValueError
        For an unknown level or sea.
    """
    if cfg.level not in ('told sea', 'imu only') or cfg.sea not in ('jonswap', 'regular'):
        raise ValueError(f"level is 'told sea' or 'imu only' and sea 'jonswap' or 'regular', not {cfg.level!r}, "
                         f"{cfg.sea!r}")
    ship, period = ship_for(default_vessel, cfg.ship)
    omega = cfg.peak_ratio * 2 * math.pi / period
    sc = Scenario(f'{cfg.ship} {cfg.sea} {cfg.hs:g} m', sea=cfg.sea, hs=cfg.hs, amplitude=cfg.hs / 2, omega=omega,
                  quad_zeta=cfg.quad_zeta)
    told_values, told_names = (((omega, cfg.hs / 2), ('frequency', 'amplitude')) if cfg.sea == 'regular' else
                               ((cfg.hs, 2 * math.pi / omega), ('significant_height', 'peak_period')))
    told = cfg.level == 'told sea'
    values = dict(P.defaults(), **dict(cfg.overrides))
    if told:
        values['sea_state_source'] = 'topics'
    rng = np.random.default_rng([cfg.seed, int(round(ship.length)), int(round(100 * cfg.hs))])
    hz = np.asarray(cfg.horizons, dtype=float)
    truth = simulate(ship, sc, cfg.duration + hz.max(), cfg.rate, cfg.runs + cfg.blp_extra, rng,
                     values['roll_sigma'], values['yaw_sigma'])
    t = np.asarray(truth.t, dtype=float)
    origins, target, known = baselines(truth, cfg.rate, cfg.burn_in, cfg.duration, hz, cfg.runs)
    got = {}
    for name, window in (('blend', values['forecast_blend_window']), ('filter', 0.0)):
        mean, sd = np.full(target.shape, np.nan), np.full(target.shape, np.nan)
        for r in range(cfg.runs):
            ev = imu_events(t, truth.roll_meas[:, r], truth.yaw_meas[:, r], truth.roll[:, r], truth.yaw[:, r],
                            told_values if told else None, told_names)
            rep = Replay(dict(values, forecast_blend_window=window), ship if told else default_vessel)
            rows = np.array(rep.run(ev, list(hz), every=1.0))
            rep.close()
            k = np.round((rows[:, 0] - t[0]) * cfg.rate).astype(int)
            at = np.searchsorted(k, origins)
            ok = (at < k.size) & (k[np.minimum(at, k.size - 1)] == origins)
            for i in range(hz.size):
                mean[ok, i, r] = rows[at[ok], 5 + 4 * i]
                sd[ok, i, r] = rows[at[ok], 6 + 4 * i]
            if progress is not None:
                progress(f'{cfg.ship} run {r} {name}')
        got[name] = (mean, sd)
    base = {'zero': known['zero'], 'persistence': known['persistence'], 'ar': known['AR(16)'],
            'predictor': predictor_alone(t, truth.roll_meas[:, :cfg.runs], origins, hz),
            'blp': known['best linear predictor']}
    out = []
    for i, h in enumerate(hz):
        row = {'horizon_s': float(h)}
        for name, fc in [(n, m) for n, (m, _) in got.items()] + list(base.items()):
            row[f'{name}_deg'] = math.degrees(math.sqrt(np.nanmean((fc[:, i] - target[:, i]) ** 2)))
        for name, (m, s) in got.items():
            hit = np.abs(m[:, i] - target[:, i]) <= 2.0 * s[:, i]
            row[f'{name}_coverage'] = float(np.mean(hit[np.isfinite(m[:, i])]))
            row[f'{name}_pit'] = pit_deviation((target[:, i] - m[:, i]) / s[:, i])
        out.append(row)
    return out


def pit_deviation(z: np.ndarray) -> float:
    """The largest deviation from flat of the PIT of standardized errors, in :data:`PIT_BINS` equal bins.

    Parameters
    ----------
    z : numpy.ndarray
        (truth - mean) / sigma, dimensionless (non-finite entries left out).

    Returns
    -------
    float
        max |fraction in a bin - 1 / PIT_BINS|, dimensionless (NaN without finite entries).
    """
    z = np.asarray(z, dtype=float).ravel()
    z = z[np.isfinite(z)]
    if not z.size:
        return math.nan
    counts = np.bincount(np.minimum((ndtr(z) * PIT_BINS).astype(int), PIT_BINS - 1), minlength=PIT_BINS)
    return float(np.max(np.abs(counts / z.size - 1.0 / PIT_BINS)))


def predictor_alone(t: np.ndarray, measured: np.ndarray, origins: np.ndarray, horizons: np.ndarray) -> np.ndarray:
    """The blend's linear predictor alone on the same samples, forecasting at the same origins.

    :class:`~rollyaw_ros.estimation.linear_predictor.OnlinePredictor` with its defaults (its horizon the longest).

    Parameters
    ----------
    t : numpy.ndarray
        Sample times, s.
    measured : numpy.ndarray
        (K+1, N) IMU roll, rad.
    origins : numpy.ndarray
        Sample indices of the forecasts, increasing.
    horizons : numpy.ndarray
        Horizons, s.

    Returns
    -------
    numpy.ndarray
        (J, H, N) forecasts, rad (NaN before its first fit).
    """
    out = np.full((origins.size, horizons.size, measured.shape[1]), np.nan)
    for r in range(measured.shape[1]):
        pred = OnlinePredictor(horizon_s=float(max(horizons.max(), 1.0)))
        j = 0
        for k in range(int(origins[-1]) + 1 if origins.size else 0):
            pred.add(float(t[k]), float(measured[k, r]))
            if j < origins.size and origins[j] == k:
                out[j, :, r] = pred.forecast(float(t[k]), horizons)
                j += 1
    return out


def markdown(rows: list[dict[str, float]]) -> str:
    """The per-horizon table of docs/kalman.md.

    Parameters
    ----------
    rows : list of dict
        The rows of :func:`evaluate` (deg, s, fractions).

    Returns
    -------
    str
        A Markdown table (RMS in deg, coverage in %).
    """
    lines = ['| horizon (s) | blend | filter alone | linear predictor alone | AR(16) | BLP | zero | blend / BLP | '
             'filter / BLP | ±2σ blend | ±2σ filter | PIT blend / filter |',
             '|---|---|---|---|---|---|---|---|---|---|---|---|']
    for r in rows:
        lines.append(f"| {r['horizon_s']:g} | {r['blend_deg']:.2f} | {r['filter_deg']:.2f} | "
                     f"{r['predictor_deg']:.2f} | {r['ar_deg']:.2f} | "
                     f"{r['blp_deg']:.2f} | {r['zero_deg']:.2f} | {r['blend_deg'] / r['blp_deg']:.2f} | "
                     f"{r['filter_deg'] / r['blp_deg']:.2f} | {100 * r['blend_coverage']:.1f} % | "
                     f"{100 * r['filter_coverage']:.1f} % | {r['blend_pit']:.3f} / {r['filter_pit']:.3f} |")
    return '\n'.join(lines)
