"""Evaluation of the IMU sea-state and GM estimation (issue 13; docs/seastate.md) against the independent truth.

The truth is :mod:`rollyaw_ros.truth.rk4_truth` (its own time-domain integration of the coupled roll-yaw
equations with JONSWAP components on the table band, quadratic roll damping ``quad_zeta``, linear ``lin_zeta``,
``gm_factor``); it shares no code with :mod:`rollyaw_ros.identification` and this module only feeds one's
output to the other. Beam seas (the truth's and the model's only heading). Per case: ``seeds`` independent
realizations of ``duration`` s, IMU noise ``imu_sigma`` rad on roll and yaw at ``rate`` Hz.

Reported per case, with baselines from the same realizations:

* sea state: median |relative error| of Tp and Hs (Hs against the nominal JONSWAP Hs, of which the truth
  simulates the in-table part only), the fraction of |error| <= 1 and 2 reported sigmas (68 % / 95 % if the
  sigmas are right), the valid fraction; baselines Tp = 2 pi / (raw roll-spectrum peak) and Hs = 4 sigma_roll /
  |Z4c(peak)| (the regular-wave reading of the response with the file's RAO);
* GM: median |relative error|, the fraction within 5 %, warn / unknown rates, sigma coverage; baselines the
  file's GM (persistence) and GM from the raw roll-spectrum peak taken as the natural frequency.
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..core.rao import coupled_rao
from ..identification import estimate_sea_state
from ..identification.response_model import gm_from_natural_frequency
from ..identification.sea_state_estimator import without_spectra
from ..identification.stability import verdict
from ..truth.periodic_truth import simulate_periodic
from ..truth.rk4_truth import Scenario, simulate
from ..truth.ship_variants import froude_scaled

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from ..identification.result import SeaStateEstimate

# 'quadratic' integrates in time with constant coefficients (truth/rk4_truth.py); 'quadratic-fd' is the periodic
# steady state with the table's frequency-dependent coefficients (truth/periodic_truth.py). Seed offsets per
# truth: a truth's seeds are the same whether it runs alone or with the others.
TRUTHS = {'linear': {'quad_zeta': 0.0}, 'quadratic': {'quad_zeta': 0.10},
          'quadratic-fd': {'quad_zeta': 0.10, 'solver': 'periodic'},
          # not designed on: three times the vessel's viscous roll damping (a broad, overdamped resonance)
          'heavy-fd': {'quad_zeta': 0.30, 'solver': 'periodic'}}
SEED_OFFSET = {'linear': 0, 'quadratic': 100, 'quadratic-fd': 200, 'heavy-fd': 300}
# 'composite' runs the default estimator (gm_method auto: its sea state is the default's); its GM rows are the
# Whittle fit's own GM, a DERIVED row like 'transfer', 'combined' and 'auto' below. 'bivariate': the Whittle GM
# of the bivariate likelihood.
METHODS = {'composite': {'cross': False},
           'bivariate': {'cross': True, 'gm_method': 'whittle'}}
# GM rows read from the composite run's ``gm_candidates`` (same window, same fit; verdict re-applied with the
# estimator's own model-adequacy doubts of that candidate, ``gm_doubts``).
DERIVED = {'composite': 'whittle', 'transfer': 'transfer', 'combined': 'combined', 'auto': 'auto'}


@dataclass
class EvalConfig:
    """The cases of the sea-state and GM evaluation (module docstring).

    Attributes
    ----------
    seeds : int
        Realizations per case.
    duration : float
        Record length, s.
    rate : float
        IMU rate, Hz.
    imu_sigma : float
        IMU noise on roll and yaw, rad.
    components : int
        Wave components of the truth.
    gamma : float
        JONSWAP peak enhancement, dimensionless.
    seed : int
        Base seed.
    hs : tuple of float
        Significant wave heights of the sea-state cases, m.
    tp : tuple of float
        Peak periods of the sea-state cases, s.
    gm_factors : tuple of float
        True GM / the file's GM of the GM cases, dimensionless.
    gm_seas : tuple of (float, float)
        (Hs m, Tp s) of the GM cases.
    truths : tuple of str
        Keys of :data:`TRUTHS`.
    sea_methods, gm_methods : tuple of str
        Keys of :data:`METHODS` (and :data:`DERIVED` for GM).
    gm_only : bool
        Skip the sea-state cases (the GM cases keep their seeds).
    ships : tuple
        Other ships (issue 23): (name, vessel, hs m, tp s) cases, see :func:`other_ships`.
    """

    seeds: int = 20
    duration: float = 1200.0
    rate: float = 2.0
    imu_sigma: float = math.radians(0.1)
    components: int = 200
    gamma: float = 3.3
    seed: int = 13
    hs: tuple[float, ...] = (1.0, 2.5, 4.0)
    tp: tuple[float, ...] = (7.0, 10.0, 14.0)
    gm_factors: tuple[float, ...] = (0.8, 0.9, 1.0, 1.1)
    gm_seas: tuple[tuple[float, float], ...] = ((1.5, 9.0), (3.0, 11.0))
    truths: tuple[str, ...] = ('linear', 'quadratic')
    sea_methods: tuple[str, ...] = ('composite',)
    gm_methods: tuple[str, ...] = ('composite', 'bivariate')
    gm_only: bool = False       # skip the sea-state cases (the GM cases keep their seeds)
    ships: tuple = field(default=())    # other ships (issue 23): (name, vessel, hs, tp) cases, see other_ships()


def _runs(vessel, cfg, truth, hs, tp, gm_factor, index, methods, progress=None, truth_vessel=None):
    """Per method, [(estimate, baselines)] of ``cfg.seeds`` realizations; the truth simulates
    ``truth_vessel`` (default: the estimator's ``vessel``).
    """
    spec = dict(TRUTHS[truth])
    solver = simulate_periodic if spec.pop('solver', None) == 'periodic' else simulate
    sc = Scenario(f'{truth} Hs {hs:g} Tp {tp:g} GM x{gm_factor:g}', sea='jonswap', hs=hs, omega=2 * math.pi / tp,
                  gamma=cfg.gamma, components=cfg.components, gm_factor=gm_factor, **spec)
    rng = np.random.default_rng([cfg.seed, index])
    run = solver(truth_vessel or vessel, sc, cfg.duration, cfg.rate, cfg.seeds, rng, cfg.imu_sigma, cfg.imu_sigma)
    out = {m: [] for m in methods}
    for i in range(cfg.seeds):
        done = {}
        for m in methods:
            base = 'composite' if m in DERIVED else m
            if base not in done:
                done[base] = without_spectra(estimate_sea_state(
                    vessel, run.t, run.roll_meas[:, i], run.yaw_meas[:, i], window=cfg.duration,
                    min_window=min(300.0, cfg.duration), **METHODS[base]))
            e = _derived(vessel, done[base], DERIVED[m]) if m in DERIVED else done[base]
            out[m].append((e, _baselines(vessel, e)))
        if progress:
            progress(sc.name, i + 1, cfg.seeds)
    return out


def _derived(vessel, e, key):
    """The estimate ``e`` with its GM and verdict replaced by its ``key`` candidate (default verdict options)."""
    gm, sig = (e.gm_candidates or {}).get(key, (math.nan, math.nan))
    doubt = (e.gm_doubts or {}).get(key, '')      # the estimator's model-adequacy rules for that candidate
    status, msg = verdict(gm, sig, vessel.gm, window_s=e.window_s, why=f'no {key} GM', doubt=doubt)
    wn = _ship_wn(vessel, gm / vessel.gm) if math.isfinite(gm) else math.nan
    return dataclasses.replace(e, gm_m=gm, gm_sigma_m=sig, gm_change=gm / vessel.gm - 1.0,
                               gm_change_sigma=sig / vessel.gm, stability=status, stability_message=msg,
                               roll_natural_omega_rad_per_s=wn)


def _baselines(vessel, e):
    """Tp, Hs and GM a naive reading of the raw roll spectrum gives."""
    wpk = e.response_peak_omega_rad_per_s
    if not (math.isfinite(wpk) and vessel.in_range(wpk)):
        return {'tp': math.nan, 'hs': math.nan, 'gm': math.nan}
    z4, _ = coupled_rao(vessel.coefficients(np.atleast_1d(wpk)))
    return {'tp': 2 * math.pi / wpk, 'hs': 4.0 * e.roll_std_rad / float(abs(z4[0])),
            'gm': gm_from_natural_frequency(vessel, wpk)}


def _median_abs(x):
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    return float(np.median(np.abs(x))) if x.size else math.nan


def _cover(err, sig, k):
    err, sig = np.asarray(err, dtype=float), np.asarray(sig, dtype=float)
    ok = np.isfinite(err) & np.isfinite(sig)
    return float(np.mean(np.abs(err[ok]) <= k * sig[ok])) if ok.any() else math.nan


def sea_row(truth: str, method: str, hs: float, tp: float, results: Sequence[tuple[SeaStateEstimate, dict]]
            ) -> dict:
    """The sea-state row of one case: median errors, sigma coverage, valid share and the baselines.

    Parameters
    ----------
    truth, method : str
        The truth and the estimator method.
    hs : float
        Nominal significant wave height, m.
    tp : float
        Peak period, s.
    results : sequence of (SeaStateEstimate, dict)
        Per realization the estimate and its baselines ({'hs' m, 'tp' s, 'gm' m}).

    Returns
    -------
    dict
        The row: relative errors and fractions dimensionless, the rest with units in the keys.
    """
    valid = [e.valid for e, _ in results]
    est = [(e, b) for e, b in results if e.valid]
    tp_err = [(e.tp_s - tp) / tp for e, _ in est]
    hs_err = [(e.hs_m - hs) / hs for e, _ in est]
    return {'truth': truth, 'method': method, 'hs_m': hs, 'tp_s': tp, 'valid': float(np.mean(valid)),
            'tp_err': _median_abs(tp_err), 'hs_err': _median_abs(hs_err),
            'tp_cover1': _cover([e.tp_s - tp for e, _ in est], [e.tp_sigma_s for e, _ in est], 1),
            'tp_cover2': _cover([e.tp_s - tp for e, _ in est], [e.tp_sigma_s for e, _ in est], 2),
            'hs_cover1': _cover([e.hs_m - hs for e, _ in est], [e.hs_sigma_m for e, _ in est], 1),
            'hs_cover2': _cover([e.hs_m - hs for e, _ in est], [e.hs_sigma_m for e, _ in est], 2),
            'tp_err_peak': _median_abs([(b['tp'] - tp) / tp for _, b in results]),
            'hs_err_peak': _median_abs([(b['hs'] - hs) / hs for _, b in results]),
            'reasons': sorted({e.reason.split(':')[0] for e, _ in results if not e.valid})}


def gm_row(truth: str, method: str, hs: float, tp: float, factor: float, gm_file: float,
           results: Sequence[tuple[SeaStateEstimate, dict]], ship: str = '', wn_true: float = math.nan
           ) -> dict:
    """The GM row of one case: median errors, verdict rates, sigma coverage and the baselines.

    Parameters
    ----------
    truth, method : str
        The truth and the estimator method.
    hs : float
        Significant wave height, m.
    tp : float
        Peak period, s.
    factor : float
        True GM / the file's GM, dimensionless.
    gm_file : float
        The vessel file's GM, m.
    results : sequence of (SeaStateEstimate, dict)
        Per realization the estimate and its baselines.
    ship : str
        The ship's name (other ships).
    wn_true : float
        The true roll natural frequency, rad/s.

    Returns
    -------
    dict
        The row: relative errors and fractions dimensionless, the rest with units in the keys.
    """
    gm_true = gm_file * factor
    fitted = [e for e, _ in results if math.isfinite(e.gm_m)]
    err = [(e.gm_m - gm_true) / gm_true for e in fitted]
    status = [e.stability for e, _ in results]
    decided = [abs(e.gm_m / gm_true - 1.0) for e, _ in results if e.stability != 'unknown']
    return {'truth': truth, 'method': method, 'hs_m': hs, 'tp_s': tp, 'gm_change': factor - 1.0, 'ship': ship,
            'valid': float(np.mean([e.valid for e, _ in results])),
            'hs_err': _median_abs([(e.hs_m - hs) / hs for e, _ in results if e.valid]),
            'tp_err': _median_abs([(e.tp_s - tp) / tp for e, _ in results if e.valid]),
            'decided_within_10pct': float(np.mean(np.array(decided) <= 0.10)) if decided else math.nan,
            'decided_worst': float(np.max(decided)) if decided else math.nan,
            'wn_err': _median_abs([e.roll_natural_omega_rad_per_s / wn_true - 1.0 for e, _ in results]),
            'gm_err': _median_abs(err), 'within_5pct': float(np.mean(np.abs(err) <= 0.05)) if err else math.nan,
            'warn': float(np.mean([s == 'warn' for s in status])),
            'unknown': float(np.mean([s == 'unknown' for s in status])),
            'gm_cover1': _cover([e.gm_m - gm_true for e in fitted], [e.gm_sigma_m for e in fitted], 1),
            'gm_cover2': _cover([e.gm_m - gm_true for e in fitted], [e.gm_sigma_m for e in fitted], 2),
            'gm_err_file': abs(gm_file - gm_true) / gm_true,
            'gm_err_peak': _median_abs([(b['gm'] - gm_true) / gm_true for _, b in results])}


def with_roll_period(vessel: Vessel, period: float) -> Vessel:
    """The vessel with the GM that puts its undamped roll natural period at ``period`` (same hull).

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    period : float
        Roll natural period, s.

    Returns
    -------
    Vessel
        The vessel with the new GM.
    """
    from ..identification.response_model import NaturalFrequency
    f = NaturalFrequency(vessel).factor(2.0 * math.pi / period)
    return dataclasses.replace(vessel, name=f'{vessel.name}, GM for a {period:g} s roll period', gm=vessel.gm * f)


def other_ships(vessel: Vessel) -> tuple[tuple[str, Vessel, float, float], ...]:
    """The issue-23 ships: the vessel at 60 m and 250 m (Froude), and at 150 m with the GM of a 15 s roll period.

    Seas are scaled with the ship (Tp x sqrt(lambda), Hs x lambda) from Hs 3 m, Tp 10 s.

    Parameters
    ----------
    vessel : Vessel
        The 150 m vessel.

    Returns
    -------
    tuple
        (name, vessel, hs m, tp s) per ship.
    """
    out = []
    for length in (60.0, 250.0):
        lam = length / vessel.length
        ship = froude_scaled(vessel, length, name=f'{vessel.name}, Froude-scaled to {length:g} m')
        out.append((f'{length:g} m', ship, 3.0 * lam, 10.0 * math.sqrt(lam)))
    out.append(('150 m, 15 s roll', with_roll_period(vessel, 15.0), 3.0, 11.0))
    return tuple(out)


def evaluate_ships(cfg: EvalConfig, ships: Sequence[tuple[str, Vessel, float, float]], truths: Sequence[str],
                   gm_factors: Sequence[float] = (0.8, 1.0), methods: Sequence[str] = ('auto',),
                   progress: Callable[[str, int, int], object] | None = None, estimator_vessel: Vessel | None = None
                   ) -> list[dict]:
    """GM rows of each ship on each truth, the estimator given the ship's own vessel.

    Parameters
    ----------
    cfg : EvalConfig
        The evaluation's settings.
    ships : sequence of tuple
        (name, vessel, hs m, tp s) per ship (:func:`other_ships`).
    truths : sequence of str
        Keys of :data:`TRUTHS`.
    gm_factors : sequence of float
        True GM / the file's GM, dimensionless.
    methods : sequence of str
        GM methods.
    progress : callable or None
        ``progress(case, done, seeds)`` after each realization.
    estimator_vessel : Vessel or None
        A vessel for the estimator instead (a ship the package has no file for).

    Returns
    -------
    list of dict
        :func:`gm_row` rows.
    """
    rows = []
    for k, (name, ship, hs, tp) in enumerate(ships):
        for truth in truths:
            for j, f in enumerate(gm_factors):
                index = 1000 + 100 * k + 10 * list(TRUTHS).index(truth) + j
                est_vessel = estimator_vessel or ship
                res = _runs(est_vessel, cfg, truth, hs, tp, f, index, methods, progress, truth_vessel=ship)
                wn = _ship_wn(ship, f)
                rows += [gm_row(truth, m, hs, tp, f * ship.gm / est_vessel.gm, est_vessel.gm, res[m], name, wn)
                         for m in methods]
    return rows


def _ship_wn(ship, gm_factor):
    from ..identification.response_model import NaturalFrequency
    return NaturalFrequency(ship)(gm_factor)


def evaluate(vessel: Vessel, cfg: EvalConfig | None = None, progress: Callable[[str, int, int], object] | None = None
             ) -> dict:
    """Every case of ``cfg`` (see the module docstring).

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    cfg : EvalConfig or None
        The settings (None: the defaults).
    progress : callable or None
        ``progress(case, done, seeds)`` after each realization.

    Returns
    -------
    dict
        {'sea': :func:`sea_row` rows, 'gm': :func:`gm_row` rows, 'config': the settings}.
    """
    cfg = cfg or EvalConfig()
    sea, gm = [], []
    for truth in cfg.truths:
        index = SEED_OFFSET[truth]
        for hs in cfg.hs:
            for tp in cfg.tp:
                index += 1
                if cfg.gm_only:
                    continue
                res = _runs(vessel, cfg, truth, hs, tp, 1.0, index, cfg.sea_methods, progress)
                sea += [sea_row(truth, m, hs, tp, res[m]) for m in cfg.sea_methods]
        for hs, tp in cfg.gm_seas:
            for f in cfg.gm_factors:
                index += 1
                res = _runs(vessel, cfg, truth, hs, tp, f, index, cfg.gm_methods, progress)
                wn = _ship_wn(vessel, f)
                gm += [gm_row(truth, m, hs, tp, f, vessel.gm, res[m], wn_true=wn) for m in cfg.gm_methods]
    return {'sea': sea, 'gm': gm, 'config': dict(cfg.__dict__)}


def summary(result: dict) -> dict:
    """Pooled numbers per truth: the done-when's medians and coverages, warning and false-alarm rates.

    Parameters
    ----------
    result : dict
        What :func:`evaluate` returned.

    Returns
    -------
    dict
        {truth: pooled numbers}, dimensionless.
    """
    out = {}
    keys = sorted({(r['truth'], r['method']) for r in result['sea'] + result['gm']})
    for truth, method in keys:
        rows = [r for r in result['sea'] if (r['truth'], r['method']) == (truth, method)]
        g = [r for r in result['gm'] if (r['truth'], r['method']) == (truth, method)]
        mean = lambda key, rs: float(np.nanmean([r[key] for r in rs])) if rs else math.nan  # noqa: E731
        out[f'{truth} {method}'] = {
            'tp_err_median_of_cases': float(np.nanmedian([r['tp_err'] for r in rows])) if rows else math.nan,
            'hs_err_median_of_cases': float(np.nanmedian([r['hs_err'] for r in rows])) if rows else math.nan,
            **{k: mean(k, rows) for k in ('valid', 'tp_cover1', 'tp_cover2', 'hs_cover1', 'hs_cover2')},
            'false_alarm': mean('warn', [r for r in g if r['gm_change'] == 0.0]),
            'warn_at_change': mean('warn', [r for r in g if r['gm_change'] != 0.0]),
            'gm_within_5pct': mean('within_5pct', g), 'gm_cover1': mean('gm_cover1', g),
            'gm_cover2': mean('gm_cover2', g)}
    return out


def _f(x, pct=True):
    return '-' if x is None or (isinstance(x, float) and not math.isfinite(x)) else (
        f'{100 * x:.1f} %' if pct else f'{x:g}')


def markdown(result: dict) -> str:
    """The measured tables as Markdown (docs/seastate.md).

    Parameters
    ----------
    result : dict
        What :func:`evaluate` returned.

    Returns
    -------
    str
        Markdown tables.
    """
    lines = ['| truth | method | Hs m | Tp s | valid | Tp err | Hs err | Tp in 1σ / 2σ | Hs in 1σ / 2σ | '
             'Tp err, roll peak | Hs err, RAO at peak | not valid because |', '|' + '---|' * 12]
    for r in result['sea']:
        lines.append(f"| {r['truth']} | {r['method']} | {r['hs_m']:g} | {r['tp_s']:g} | {_f(r['valid'])} | "
                     f"{_f(r['tp_err'])} | "
                     f"{_f(r['hs_err'])} | {_f(r['tp_cover1'])} / {_f(r['tp_cover2'])} | {_f(r['hs_cover1'])} / "
                     f"{_f(r['hs_cover2'])} | {_f(r['tp_err_peak'])} | {_f(r['hs_err_peak'])} | "
                     f"{', '.join(r['reasons'])} |")
    lines += ['', '| truth | method | Hs m | Tp s | GM change | GM err | within 5 % | warn | unknown | GM in 1σ / 2σ | '
              'GM err, file | GM err, roll peak |', '|' + '---|' * 12]
    for r in result['gm']:
        lines.append(f"| {r['truth']} | {r['method']} | {r['hs_m']:g} | {r['tp_s']:g} | "
                     f"{100 * r['gm_change']:+.0f} % | "
                     f"{_f(r['gm_err'])} | {_f(r['within_5pct'])} | {_f(r['warn'])} | {_f(r['unknown'])} | "
                     f"{_f(r['gm_cover1'])} / {_f(r['gm_cover2'])} | {_f(r['gm_err_file'])} | "
                     f"{_f(r['gm_err_peak'])} |")
    return '\n'.join(lines)


def evaluate_gm_loss(vessel: Vessel, cfg: EvalConfig, truths: Sequence[str] = ('quadratic', 'quadratic-fd', 'heavy-fd'),
                     seas: Sequence[tuple[float, float]] = ((3.0, 9.5),), gm_factors: Sequence[float] = (0.8, 1.0),
                     methods: Sequence[str] = ('auto',), progress: Callable[[str, int, int], object] | None = None
                     ) -> list[dict]:
    """GM rows of the issue-23 GM-loss case on each truth.

    GM 4.0 -> 3.2 m, Hs 3 m, Tp 9.5 s: gm_factor 0.8 on the vessel; 1.0 for the false alarms; seeds
    [cfg.seed, 2000 + ...], apart from every other case's.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    cfg : EvalConfig
        The evaluation's settings.
    truths : sequence of str
        Keys of :data:`TRUTHS`.
    seas : sequence of (float, float)
        (Hs m, Tp s).
    gm_factors : sequence of float
        True GM / the file's GM, dimensionless.
    methods : sequence of str
        GM methods.
    progress : callable or None
        ``progress(case, done, seeds)`` after each realization.

    Returns
    -------
    list of dict
        :func:`gm_row` rows.
    """
    rows = []
    for a, truth in enumerate(truths):
        for b, (hs, tp) in enumerate(seas):
            for c, f in enumerate(gm_factors):
                index = 2000 + 100 * list(TRUTHS).index(truth) + 10 * b + c
                res = _runs(vessel, cfg, truth, hs, tp, f, index, methods, progress)
                rows += [gm_row(truth, m, hs, tp, f, vessel.gm, res[m], wn_true=_ship_wn(vessel, f))
                         for m in methods]
    return rows


def markdown_gm(rows: Sequence[dict]) -> str:
    """GM rows as Markdown with the issue-23 columns.

    The share of decided verdicts (ok / warn) within 10 %, the worst decided error, the natural-frequency
    error, and the sea state's errors in the same windows.

    Parameters
    ----------
    rows : sequence of dict
        :func:`gm_row` rows.

    Returns
    -------
    str
        A Markdown table.
    """
    lines = ['| ship | truth | method | Hs m | Tp s | GM change | valid | Hs err | Tp err | wn err | GM err | '
             'within 5 % | warn | unknown | decided within 10 % | worst decided | GM in 1σ / 2σ |', '|' + '---|' * 17]
    for r in rows:
        lines.append(f"| {r.get('ship') or 'file'} | {r['truth']} | {r['method']} | {r['hs_m']:.3g} | "
                     f"{r['tp_s']:.3g} | {100 * r['gm_change']:+.0f} % | {_f(r['valid'])} | {_f(r['hs_err'])} | "
                     f"{_f(r['tp_err'])} | {_f(r['wn_err'])} | {_f(r['gm_err'])} | {_f(r['within_5pct'])} | "
                     f"{_f(r['warn'])} | {_f(r['unknown'])} | {_f(r['decided_within_10pct'])} | "
                     f"{_f(r['decided_worst'])} | {_f(r['gm_cover1'])} / {_f(r['gm_cover2'])} |")
    return '\n'.join(lines)


# Sampling schemes of evaluate_rates: (name, sample interval s, timestamp jitter (uniform +-, s), dropped fraction)
SAMPLINGS = (('10 Hz', 0.1, 0.0, 0.0), ('2 Hz', 0.5, 0.0, 0.0), ('1 Hz', 1.0, 0.0, 0.0),
             ('1 Hz, jitter +-0.2 s', 1.0, 0.2, 0.0), ('1 Hz, 5 % dropped', 1.0, 0.0, 0.05),
             ('1.3 Hz, jitter +-0.1 s', 1.0 / 1.3, 0.1, 0.0))


def evaluate_rates(vessel: Vessel, cfg: EvalConfig, hs: float = 2.5, tp: float = 10.0, gm_factor: float = 0.9,
                   truth: str = 'quadratic-fd', samplings: Sequence[tuple[str, float, float, float]] = SAMPLINGS,
                   progress: Callable[[str, int, int], object] | None = None) -> list[dict]:
    """Issue 23 item 1: one periodic-truth realization per seed sampled every way of ``samplings``.

    Its harmonics are evaluated exactly at each sample time, IMU noise ``cfg.imu_sigma``: per sampling the
    median |error| of Hs, Tp and GM, the valid share, and the median |difference| from the 2 Hz estimate of the
    same realization in units of that estimate's sigma.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    cfg : EvalConfig
        The evaluation's settings.
    hs : float
        Significant wave height, m.
    tp : float
        Peak period, s.
    gm_factor : float
        True GM / the file's GM, dimensionless.
    truth : str
        A key of :data:`TRUTHS`.
    samplings : sequence of tuple
        (name, interval s, jitter s, dropped fraction) of :data:`SAMPLINGS`.
    progress : callable or None
        ``progress(case, done, seeds)`` after each realization.

    Returns
    -------
    list of dict
        One row per sampling.
    """
    spec = dict(TRUTHS[truth])
    assert spec.pop('solver', None) == 'periodic', 'evaluate_rates needs the periodic truth (any sample time)'
    sc = Scenario(f'rates {truth}', sea='jonswap', hs=hs, omega=2 * math.pi / tp, gamma=cfg.gamma,
                  gm_factor=gm_factor, **spec)
    rng = np.random.default_rng([cfg.seed, 3000])
    run = simulate_periodic(vessel, sc, cfg.duration, 2.0, cfg.seeds, rng, 0.0, 0.0)
    omega = run.info['omega_rad_per_s']
    band = omega <= 6.0
    n = 2 * (omega.size - 1)
    weight = np.where(np.arange(omega.size) == 0, 1.0, 2.0)[band]
    est = {name: [] for name, *_ in samplings}
    for i in range(cfg.seeds):
        coef = run.info['spectrum'][i][band] * weight[:, None] / n
        for name, dt, jitter, dropped in samplings:
            t = np.arange(0.0, cfg.duration, dt)
            t = np.sort(t + rng.uniform(-jitter, jitter, t.size)) if jitter else t
            if dropped:
                t = np.sort(rng.choice(t, int(round((1.0 - dropped) * t.size)), replace=False))
            xy = (np.exp(1j * np.outer(t, omega[band])) @ coef).real
            roll = xy[:, 0] + cfg.imu_sigma * rng.standard_normal(t.size)
            yaw = xy[:, 1] + cfg.imu_sigma * rng.standard_normal(t.size)
            est[name].append(without_spectra(estimate_sea_state(vessel, t, roll, yaw, window=cfg.duration + 10.0)))
        if progress:
            progress(sc.name, i + 1, cfg.seeds)
    ref = est['2 Hz']
    rows = []
    for name, dt, jitter, dropped in samplings:
        es = est[name]
        diff = lambda key, sig: _median_abs([(getattr(e, key) - getattr(r, key)) / getattr(r, sig)  # noqa: E731
                                             for e, r in zip(es, ref)])
        rows.append({'sampling': name, 'valid': float(np.mean([e.valid for e in es])),
                     'interval_s': float(np.median([e.sample_interval_s for e in es])),
                     'hs_err': _median_abs([e.hs_m / hs - 1 for e in es if e.valid]),
                     'tp_err': _median_abs([e.tp_s / tp - 1 for e in es if e.valid]),
                     'gm_err': _median_abs([e.gm_m / (gm_factor * vessel.gm) - 1 for e in es]),
                     'warn': float(np.mean([e.stability == 'warn' for e in es])),
                     'hs_diff': diff('hs_m', 'hs_sigma_m'), 'tp_diff': diff('tp_s', 'tp_sigma_s'),
                     'gm_diff': diff('gm_m', 'gm_sigma_m')})
    return rows


def markdown_rates(rows: Sequence[dict]) -> str:
    """:func:`evaluate_rates` rows as a Markdown table.

    Parameters
    ----------
    rows : sequence of dict
        The rows.

    Returns
    -------
    str
        A Markdown table.
    """
    lines = ['| sampling | interval used | valid | Hs err | Tp err | GM err | warn (GM −10 %) | vs 2 Hz: Hs / Tp / GM '
             '(median, in σ) |', '|' + '---|' * 8]
    for r in rows:
        lines.append(f"| {r['sampling']} | {r['interval_s']:.3g} s | {_f(r['valid'])} | {_f(r['hs_err'])} | "
                     f"{_f(r['tp_err'])} | {_f(r['gm_err'])} | {_f(r['warn'])} | {r['hs_diff']:.2f} / "
                     f"{r['tp_diff']:.2f} / {r['gm_diff']:.2f} |")
    return '\n'.join(lines)
