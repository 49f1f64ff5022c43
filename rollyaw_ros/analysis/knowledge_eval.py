"""What each piece of knowledge about the ship buys (issue 23 item 6; docs/any_ship.md).

One realization of an independent truth (:mod:`rollyaw_ros.truth.rk4_truth`: quadratic roll damping, a JONSWAP
beam sea) of a ship the package has no vessel file for (:mod:`rollyaw_ros.truth.ship_variants`: the default
vessel Froude-scaled to 60 m with an 8 s roll or 250 m with 14 s), its IMU at ``rate`` Hz, replayed through the
node's application core (:class:`~rollyaw_ros.app.replay.Replay`, the default parameters otherwise) with more
and more known:

* ``imu only``: the node as installed -- the default vessel file (the paper's 150 m ship, not this one), no sea
  state on any topic;
* ``particulars``: a vessel file made by ``rollyaw vessel`` from the ship's length, beam, draught, block
  coefficient, GM and roll radius (:func:`~rollyaw_ros.design.particulars.vessel_from_particulars`, strip
  theory and Ikeda's damping of a generated hull -- not the truth's coefficients);
* ``vessel file``: the truth's own coefficient table (a vessel file made by BEM or model tests of this ship);
* ``told sea``: that vessel file and the true Hs and Tp on ``wave/significant_height`` and ``wave/peak_period``
  every second.

Scored on the same realization after ``burn_in``: the 5 s and 10 s roll forecast RMS made every second, the +-2
sigma coverage of the 5 s forecast, the first forecast's time, which model ran at the end, with the zero forecast,
persistence, the model-free AR(16) of kf-eval and the best linear predictor (:mod:`.blp`, leave-one-out: each
realization predicted by the regression trained on the others and on ``blp_extra`` more records of the same sea)
in the same run.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..app import parameters as P
from ..app.replay import Replay
from ..design.particulars import vessel_from_particulars
from ..io.recording import Event
from ..strip.hullform import MainParticulars
from ..truth.rk4_truth import Scenario, simulate
from ..truth.ship_variants import froude_scaled, variants
from .arpredict import forecasts_at as ar_forecasts_at
from .blp import leave_one_out

if TYPE_CHECKING:
    from ..core.vessel import Vessel

HORIZONS = (5.0, 10.0)
LEVELS = ('imu only', 'particulars', 'vessel file', 'told sea')
RHO = 1025.0


@dataclass
class KnowledgeEvalConfig:
    """The options of the knowledge evaluation (SI but the IMU rate, Hz).

    Attributes
    ----------
    ships : tuple
        ((ship, peak frequency / roll frequency, Hs m), ...): the ship is a key of
        :func:`~rollyaw_ros.truth.ship_variants.variants` ('60m-8s': its roll period, s, after the dash) or any
        '<length>m-<period>s' (the default vessel Froude-scaled to that length and roll period, :func:`ship_for`).
    levels : tuple
        The knowledge levels replayed, a subset of :data:`LEVELS` (the baselines are always scored).
    runs : int
        Realizations per ship replayed and scored.
    blp_extra : int
        More realizations of the same sea, only to train the best linear predictor.
    duration : float
        Record length scored, s (the truth runs the longest horizon longer).
    burn_in : float
        Time before the first scored forecast origin, s.
    rate : float
        IMU sample rate, Hz.
    quad_zeta : float
        The truth's quadratic roll damping, as a fraction of critical at 10 deg roll amplitude (dimensionless).
    seed : int
        Random seed (with the ship's length and Hs).
    overrides : tuple
        ((parameter, value), ...) on top of the node's defaults (:mod:`rollyaw_ros.app.parameters`).
    """

    ships: tuple = (('60m-8s', 1.4, 1.5), ('250m-14s', 1.0, 4.0))   # (ship, peak / roll frequency, Hs m)
    levels: tuple = LEVELS            # the knowledge levels replayed
    runs: int = 3                     # realizations per ship replayed and scored
    blp_extra: int = 4                # more realizations of the same sea, only to train the BLP
    duration: float = 900.0           # s
    burn_in: float = 180.0            # s
    rate: float = 1.0                 # IMU Hz
    quad_zeta: float = 0.10
    seed: int = 23
    overrides: tuple = ()             # ((parameter, value), ...) on top of the node's defaults


def particulars_of(ship: Vessel) -> tuple[MainParticulars, dict[str, float]]:
    """The ship's main particulars and mass radii as a naval architect would give them (SI).

    Parameters
    ----------
    ship : Vessel
        The truth's ship (its length, beam, draught, mass, GM and inertias, SI).

    Returns
    -------
    tuple of (MainParticulars, dict)
        Length, beam, draught (m) and block coefficient (capped at 0.99); {``gm``, ``roll_radius``,
        ``yaw_radius``}, m, the keyword arguments of
        :func:`~rollyaw_ros.design.particulars.vessel_from_particulars`.
    """
    cb = ship.mass / (RHO * ship.length * ship.beam * ship.draught)
    return (MainParticulars(ship.length, ship.beam, ship.draught, min(cb, 0.99), name=f'{ship.name} (particulars)'),
            dict(gm=ship.gm, roll_radius=math.sqrt(ship.I44 / ship.mass), yaw_radius=math.sqrt(ship.I66 / ship.mass)))


def imu_events(t: np.ndarray, roll_meas: np.ndarray, yaw_meas: np.ndarray, roll: np.ndarray, yaw: np.ndarray,
               told: tuple[float, float] | None = None,
               told_names: tuple[str, str] = ('significant_height', 'peak_period')) -> list[Event]:
    """A record of one realization as the node's events: an IMU sample per time, Hs and Tp every second if told.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times, s, uniform.
    roll_meas, yaw_meas : numpy.ndarray
        The IMU's roll and heading, rad.
    roll, yaw : numpy.ndarray
        The truth (carried with each IMU event for scoring), rad.
    told : tuple of float or None
        (Hs m, Tp s) published on ``wave/significant_height`` and ``wave/peak_period`` every second; None: none.
    told_names : tuple of str
        The two inputs ``told`` goes to (('frequency', 'amplitude'): a regular wave's rad/s and m).

    Returns
    -------
    list of Event
        In time order (:mod:`rollyaw_ros.io.recording`).
    """
    out = []
    for k in range(t.size):
        if told is not None and k % max(1, int(round(1.0 / (t[1] - t[0])))) == 0:
            out += [Event(float(t[k]), told_names[0], told[0]), Event(float(t[k]), told_names[1], told[1])]
        out.append(Event(float(t[k]), 'imu', (float(roll_meas[k]), float(yaw_meas[k])),
                         (float(roll[k]), float(yaw[k]))))
    return out


def _scored(rows, t_end, burn_in, truth_t, truth_roll):
    """{horizon: (rms rad, coverage)} and the first row's time from Replay rows (the truth read at t + H)."""
    if not rows:
        return {h: (math.nan, math.nan) for h in HORIZONS}, math.nan
    a = np.array(rows, dtype=float)
    out = {}
    dt = truth_t[1] - truth_t[0]
    for i, h in enumerate(HORIZONS):
        keep = (a[:, 0] >= burn_in - 1e-9) & (a[:, 0] + h <= t_end + 1e-9)
        k = np.round((a[keep, 0] + h - truth_t[0]) / dt).astype(int)
        err = a[keep, 5 + 4 * i] - truth_roll[k]
        sd = a[keep, 6 + 4 * i]
        out[h] = (float(np.sqrt(np.mean(err ** 2))), float(np.mean(np.abs(err) <= 2.0 * sd)))
    return out, float(a[0, 0])


def baselines(truth: object, rate: float, burn_in: float, duration: float, horizons: Sequence[float], runs: int
              ) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    """The scored origins, the truth at each horizon, and the baselines' forecasts on the same samples.

    Origins every second from ``burn_in`` to ``duration``; zero, persistence, the sliding AR(16) of kf-eval and
    the best linear predictor (leave-one-out over every record of ``truth``: each scored run predicted from all
    the others).

    Parameters
    ----------
    truth : TruthRun
        :func:`~rollyaw_ros.truth.rk4_truth.simulate`'s records (``roll``, ``roll_meas``: (K+1, N) rad).
    rate : float
        IMU rate, Hz.
    burn_in, duration : float
        The first and the last origin, s.
    horizons : sequence of float
        Horizons, s.
    runs : int
        The first ``runs`` records are scored (the rest only train the BLP).

    Returns
    -------
    origins : numpy.ndarray
        Sample indices.
    target : numpy.ndarray
        (J, H, runs) true roll at origin + horizon, rad.
    base : dict
        {'zero', 'persistence', 'AR(16)', 'best linear predictor': (J, H, runs) forecasts, rad}.
    """
    origins = np.arange(int(math.ceil(burn_in * rate)), int(round(duration * rate)) + 1, max(1, int(round(rate))))
    hidx = [int(round(h * rate)) for h in horizons]
    target = np.stack([truth.roll[origins + k, :runs] for k in hidx], axis=1)            # (J, H, N)
    meas = truth.roll_meas[:, :runs]
    base = {'zero': np.zeros_like(target),
            'persistence': np.repeat(meas[origins][:, None, :], len(horizons), axis=1),
            'AR(16)': ar_forecasts_at(meas, rate, origins, list(horizons)),
            'best linear predictor': leave_one_out(truth.roll_meas, rate, list(horizons), origins)[:, :, :runs]}
    return origins, target, base


def evaluate_ship(default_vessel: Vessel, ship: Vessel, roll_period: float, peak_ratio: float, hs: float,
                  cfg: KnowledgeEvalConfig, particulars_vessel: Vessel | None = None,
                  progress: Callable[[str], object] | None = None) -> list[dict[str, object]]:
    """Rows (one per knowledge level and baseline) for one ship in one sea.

    For one ship with its roll period (s) in a sea of peak frequency ``peak_ratio`` x the roll frequency and
    ``hs`` m: dicts of the module docstring's scores.

    Parameters
    ----------
    default_vessel : Vessel
        The vessel file of the node as installed (the ``imu only`` level).
    ship : Vessel
        The truth's ship (also the ``vessel file`` and ``told sea`` levels' model).
    roll_period : float
        The ship's natural roll period, s.
    peak_ratio : float
        The sea's peak frequency over the roll frequency (dimensionless).
    hs : float
        Significant wave height, m.
    cfg : KnowledgeEvalConfig
        Runs, duration (s), burn-in (s), IMU rate (Hz), damping, seed and parameter overrides.
    particulars_vessel : Vessel or None
        The ``particulars`` level's vessel; None: made from :func:`particulars_of` by
        :func:`~rollyaw_ros.design.particulars.vessel_from_particulars`.
    progress : callable or None
        Called with a one-line description after every replay.

    Returns
    -------
    list of dict
        One row per level of :data:`LEVELS` and per baseline: ``ship``, ``hs_m`` (m), ``tp_s`` (s),
        ``imu_rate_hz`` (Hz), ``runs``, ``roll_std_deg`` (deg), ``predictor``, ``rms_5_deg``, ``rms_10_deg``
        (deg), ``coverage_5`` (fraction; NaN for a baseline), ``first_forecast_s`` (s), ``model_at_end``.
    """
    name = ship.name
    w_roll = 2.0 * math.pi / roll_period
    sc = Scenario(f'{name} Hs {hs:g}', sea='jonswap', hs=hs, omega=peak_ratio * w_roll, quad_zeta=cfg.quad_zeta)
    values = dict(P.defaults(), **dict(cfg.overrides))
    rng = np.random.default_rng([cfg.seed, int(round(ship.length)), int(round(100 * hs))])
    horizon = max(HORIZONS)
    truth = simulate(ship, sc, cfg.duration + horizon, cfg.rate, cfg.runs + cfg.blp_extra, rng,
                     values['roll_sigma'], values['yaw_sigma'])
    t = np.asarray(truth.t, dtype=float)
    if particulars_vessel is None and 'particulars' in cfg.levels:
        main, mass = particulars_of(ship)
        particulars_vessel = vessel_from_particulars(main, **mass).vessel
    models = {'imu only': default_vessel, 'particulars': particulars_vessel, 'vessel file': ship, 'told sea': ship}
    told = (hs, 2.0 * math.pi / sc.omega)
    rows = []
    levels = [lvl for lvl in LEVELS if lvl in cfg.levels]
    per_level = {lvl: [] for lvl in levels}
    firsts = {lvl: [] for lvl in levels}
    in_use = {lvl: [] for lvl in levels}
    for r in range(cfg.runs):
        for lvl in levels:
            ev = imu_events(t, truth.roll_meas[:, r], truth.yaw_meas[:, r], truth.roll[:, r], truth.yaw[:, r],
                         told if lvl == 'told sea' else None)
            rep = Replay(dict(values, sea_state_source='topics' if lvl == 'told sea' else values['sea_state_source']),
                         models[lvl])
            got = rep.run(ev, list(HORIZONS), every=1.0)
            per_level[lvl].append(_scored(got, cfg.duration + horizon, cfg.burn_in, t, truth.roll[:, r])[0])
            firsts[lvl].append(float(got[0][0] - t[0]) if got else math.nan)
            core = rep.core
            in_use[lvl].append('data-driven' if core.runner.measured else
                               'vessel model' if core.result is not None else 'none')
            rep.close()
            if progress is not None:
                progress(f'{name} run {r} {lvl}')
    origins, target, base = baselines(truth, cfg.rate, cfg.burn_in, cfg.duration, HORIZONS, cfg.runs)
    common = dict(ship=name, hs_m=hs, tp_s=told[1], imu_rate_hz=cfg.rate, runs=cfg.runs,
                  roll_std_deg=math.degrees(float(np.std(truth.roll[origins]))))
    for lvl in levels:
        rms = {h: math.sqrt(np.nanmean([s[h][0] ** 2 for s in per_level[lvl]])) for h in HORIZONS}
        cov = {h: float(np.nanmean([s[h][1] for s in per_level[lvl]])) for h in HORIZONS}
        rows.append(dict(common, predictor=lvl, rms_5_deg=math.degrees(rms[5.0]), rms_10_deg=math.degrees(rms[10.0]),
                         coverage_5=cov[5.0], first_forecast_s=float(np.nanmax(firsts[lvl])),
                         model_at_end=', '.join(sorted(set(in_use[lvl])))))
    for key, fc in base.items():
        err = fc - target
        rms = np.sqrt(np.nanmean(err ** 2, axis=(0, 2)))
        rows.append(dict(common, predictor=key, rms_5_deg=math.degrees(rms[0]), rms_10_deg=math.degrees(rms[1]),
                         coverage_5=math.nan, first_forecast_s=math.nan, model_at_end=''))
    return rows


def evaluate(default_vessel: Vessel, cfg: KnowledgeEvalConfig,
             progress: Callable[[str], object] | None = None) -> list[dict[str, object]]:
    """Every ship of ``cfg``: the rows of :func:`evaluate_ship`, in order.

    Parameters
    ----------
    default_vessel : Vessel
        The default vessel file: the node's as installed, and the one the ships are Froude-scaled from.
    cfg : KnowledgeEvalConfig
        The ships, seas and options.
    progress : callable or None
        Called with a one-line description after every replay.

    Returns
    -------
    list of dict
        The rows of :func:`evaluate_ship` for every ship (angles in deg, times in s, Hs in m).
    """
    ships = variants(default_vessel)
    rows = []
    for key, ratio, hs in cfg.ships:
        ship, period = ship_for(default_vessel, key, ships)
        rows += evaluate_ship(default_vessel, ship, period, ratio, hs, cfg, progress=progress)
    return rows


def ship_for(default_vessel: Vessel, key: str, known: dict[str, Vessel] | None = None) -> tuple[Vessel, float]:
    """The truth's ship of a key '<length>m-<period>s' and its roll period.

    Parameters
    ----------
    default_vessel : Vessel
        The vessel Froude-scaled (the default vessel).
    key : str
        '120m-11s': 120 m long, an 11 s uncoupled roll period; a key of ``known`` is taken from it.
    known : dict or None
        {key: Vessel} already built (:func:`~rollyaw_ros.truth.ship_variants.variants`).

    Returns
    -------
    tuple of (Vessel, float)
        The ship (SI; ``default_vessel`` Froude-scaled, :func:`~rollyaw_ros.truth.ship_variants.froude_scaled`)
        and its roll period, s.

    Raises
    ------
    ValueError
        When the key is not '<length>m-<period>s'.
    """
    length, _, period = key.partition('-')
    if not (length.endswith('m') and period.endswith('s')):
        raise ValueError(f'a ship is <length>m-<period>s, e.g. 120m-11s; got {key!r}')
    roll_period = float(period[:-1])
    if known is not None and key in known:
        return known[key], roll_period
    lam = float(length[:-1]) / default_vessel.length
    return (froude_scaled(default_vessel, float(length[:-1]), roll_period,
                          f'default x {lam:.3g} ({length[:-1]} m), roll {period[:-1]} s'), roll_period)


def markdown(rows: list[dict[str, object]]) -> str:
    """The table of docs/any_ship.md.

    Parameters
    ----------
    rows : list of dict
        The rows of :func:`evaluate` (angles in deg, times in s, Hs in m, rate in Hz).

    Returns
    -------
    str
        A Markdown table (RMS in deg, coverage in %, first forecast in s).
    """
    lines = ['| ship, sea | IMU | knows | 5 s roll RMS (deg) | 10 s (deg) | ±2σ 5 s | first forecast (s) | '
             'model at the end |',
             '|---|---|---|---|---|---|---|---|']
    for r in rows:
        cov = f"{100 * r['coverage_5']:.1f} %" if math.isfinite(r['coverage_5']) else ''
        first = f"{r['first_forecast_s']:.0f}" if math.isfinite(r['first_forecast_s']) else ''
        lines.append(f"| {r['ship']}, Hs {r['hs_m']:g} m Tp {r['tp_s']:.1f} s | {r['imu_rate_hz']:g} Hz | "
                     f"{r['predictor']} | {r['rms_5_deg']:.2f} | {r['rms_10_deg']:.2f} | {cov} | {first} | "
                     f"{r['model_at_end']} |")
    return '\n'.join(lines)
