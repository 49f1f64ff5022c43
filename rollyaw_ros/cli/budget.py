"""Work budgets of the command line: work estimated past a time or memory budget is refused before it starts.

Every command that can be asked for unbounded work (a frequency grid, a simulation length, a Monte Carlo,
a strip-theory run) estimates its time and peak memory from the size of the request and the per-unit costs
below, and refuses with one ``rollyaw: error:`` line that gives the estimate, the budget and what to change.
The costs were measured on the development machine (2 shared cores; ``bench/bench_budget.py`` measures
them again and compares estimate with measurement) for the most expensive output format, and rounded up;
a faster machine only makes the estimate pessimistic. The budgets are far above what a naval architect's
real work needs (README, "Work budgets"); ``ROLLYAW_TIME_BUDGET_S`` and ``ROLLYAW_MEMORY_BUDGET_MIB`` raise
(or lower) them for one run.
"""
from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass

from ..core.errors import excerpt
from .common import CliError

TIME_BUDGET_S = 3600.0                     # 1 hour
MEMORY_BUDGET_BYTES = 2 * 1024 ** 3        # 2 GiB
ENV_TIME = 'ROLLYAW_TIME_BUDGET_S'
ENV_MEMORY = 'ROLLYAW_MEMORY_BUDGET_MIB'

# (seconds, bytes) per output row: one frequency of a table command, one sample of a simulation (measured:
# rao json 128 us and csv 3.5 kB per row; natfreq 25 us, 1.4 kB; coefficients 53 us, 2.3 kB; groups json
# 444 us, table 3.2 kB; plot rao 23 us, 0.7 kB; simulate json 40 us, csv 1.1 kB; plot simulate 11 us, 0.3 kB).
PER_ROW = {
    'rao': (140e-6, 3600.0),
    'natfreq': (30e-6, 1500.0),
    'coefficients': (60e-6, 2400.0),
    'groups': (480e-6, 3400.0),
    'plot rao': (30e-6, 800.0),
    'simulate': (45e-6, 1200.0),
    'plot simulate': (15e-6, 350.0),
    'rao --wave-amplitude': (10e-3, 4000.0),   # a harmonic-linearization fixed point per frequency: 8 ms
}
# kf-eval (analysis/kfeval.py): per filter step (predict + update, one model, one run) 20-35 us; per forecast
# 175 us + 1 us per horizon; 30 ms to set up one filter for one run; the truth simulation 5 us per step (all
# runs at once). Peak memory, one wave
# frequency at a time: 150 B per step and run (truth, measurements, estimates), 120 B per forecast value
# (origin x horizon x run: the error arrays of every model and baseline).
KF_STEP_S = 40e-6
KF_SETUP_S = 0.04
KF_FORECAST_S = 200e-6
KF_FORECAST_HORIZON_S = 1.2e-6
KF_TRUTH_STEP_S = 5e-6
KF_STEP_RUN_BYTES = 160.0
KF_FORECAST_VALUE_BYTES = 130.0
# strip: one section at one frequency, Frank close-fit with P panels per half section: about 2.5 us P^2 + 15 ns
# P^3 (2.5 ms at 32 panels, 36 ms at 128, 1.2 s at 400); Lewis 0.5 ms. Each section also costs about two
# frequencies' worth of set-up (panels, infinite-frequency added mass). Memory: the complex influence
# matrices and Green-function work arrays of one solve, about 32 of (3 P)^2 x 16 B (measured: 100 MB at P = 128).
STRIP_FRANK_P2_S = 4e-6
STRIP_FRANK_P3_S = 1.5e-8
STRIP_LEWIS_S = 0.6e-3
STRIP_SETUP_FREQUENCIES = 2
BASE_BYTES = 200 * 1024 ** 2               # the interpreter, numpy, scipy, the vessel


@dataclass(frozen=True)
class Estimate:
    """The estimated cost of a request.

    Attributes
    ----------
    seconds : float
        Time, s.
    bytes : float
        Peak memory, bytes.
    what : str
        The size of the request, e.g. '9000001 frequencies'.
    hint : str
        What to change.
    """

    seconds: float
    bytes: float
    what: str          # the size of the request, e.g. '9000001 frequencies'
    hint: str          # what to change


def _env_budget(name, default, scale):
    text = os.environ.get(name)
    if text is None or not text.strip():
        return default
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise CliError(f'{name}={excerpt(text)}: expected a finite number > 0')
    return value * scale


def budgets() -> tuple[float, float]:
    """(time budget s, memory budget bytes) of this run: the defaults or the environment's."""
    return (_env_budget(ENV_TIME, TIME_BUDGET_S, 1.0),
            _env_budget(ENV_MEMORY, MEMORY_BUDGET_BYTES, 1024.0 ** 2))


def count_text(x: float) -> str:
    """A count for a message: its whole part up to 10^12, else 3 significant digits ('inf' stays 'inf').

    Parameters
    ----------
    x : float
        The count.

    Returns
    -------
    str
        The text.
    """
    return f'{int(x)}' if math.isfinite(x) and abs(x) < 1e12 else f'{x:.3g}'


def _duration(seconds):
    if not math.isfinite(seconds) or seconds > 1e12:
        return 'unbounded time'
    for unit, size, least in (('days', 86400.0, 2), ('h', 3600.0, 1), ('min', 60.0, 2)):
        if seconds >= least * size:
            return f'{seconds / size:.3g} {unit}'
    return f'{seconds:.3g} s'


def _size(nbytes):
    if not math.isfinite(nbytes) or nbytes > 1e30:
        return 'unbounded memory'
    for unit, size in (('TiB', 1024.0 ** 4), ('GiB', 1024.0 ** 3), ('MiB', 1024.0 ** 2)):
        if nbytes >= size:
            return f'{nbytes / size:.3g} {unit}'
    return f'{nbytes / 1024:.3g} KiB'


def check(command: str, estimate: Estimate) -> None:
    """Raise :class:`~rollyaw_ros.cli.common.CliError` when ``estimate`` is over this run's time or memory budget.

    Parameters
    ----------
    command : str
        The command, for the message.
    estimate : Estimate
        Its estimated cost.

    Raises
    ------
    CliError
        With the estimate, the budget and what to change.
    """
    time_budget, memory_budget = budgets()
    seconds, nbytes = estimate.seconds, estimate.bytes + BASE_BYTES
    if seconds <= time_budget and nbytes <= memory_budget:
        return
    over = ' and '.join(what for what, bad in (('time', not seconds <= time_budget),
                                               ('memory', not nbytes <= memory_budget)) if bad)
    raise CliError(f'{command}: {estimate.what} would take about {_duration(seconds)} and {_size(nbytes)} '
                   f'(estimate), over the {over} budget of {_duration(time_budget)} and {_size(memory_budget)}: '
                   f'{estimate.hint} (budgets: {ENV_TIME}, {ENV_MEMORY})')


def rows(command: str, count: float, unit: str, hint: str) -> Estimate:
    """Estimate of a command whose work is ``count`` rows (``PER_ROW[command]``).

    Parameters
    ----------
    command : str
        A key of ``PER_ROW``.
    count : float
        Rows.
    unit : str
        What a row is, for the message.
    hint : str
        What to change.

    Returns
    -------
    Estimate
        Time (s) and peak memory (bytes).
    """
    seconds, nbytes = PER_ROW[command]
    return Estimate(count * seconds, count * nbytes, f'{count_text(count)} {unit}', hint)


def check_rows(command: str, count: float, unit: str = 'frequencies',
               hint: str = 'use a coarser --omega step or split the range') -> None:
    """:func:`check` of :func:`rows`.

    Parameters
    ----------
    command : str
        A key of ``PER_ROW``.
    count : float
        Rows.
    unit : str
        What a row is, for the message.
    hint : str
        What to change.
    """
    check(command, rows(command, count, unit, hint))


def simulation_samples(t_end: float, dt: float) -> float:
    """Samples of ``time_grid(t_end, dt)``, as a float (inf when it would not fit).

    Parameters
    ----------
    t_end, dt : float
        End time and step, s.

    Returns
    -------
    float
        The number of samples.
    """
    ratio = t_end / dt if dt > 0 else math.inf
    return math.floor(ratio + 1e-9) + 1.0 if math.isfinite(ratio) else math.inf


def kf_eval(n_omega: int, runs: int, n_models: int, duration: float, rate: float, burn_in: float,
            horizons: Sequence[float], forecast_every: float) -> Estimate:
    """Estimate of ``analysis.kfeval.evaluate`` for these options.

    Parameters
    ----------
    n_omega : int
        Wave frequencies.
    runs : int
        Monte Carlo runs.
    n_models : int
        Filters.
    duration : float
        Record length, s.
    rate : float
        Sample rate, Hz.
    burn_in : float
        Time before scoring, s.
    horizons : sequence of float
        Forecast horizons, s.
    forecast_every : float
        Time between forecast origins, s.

    Returns
    -------
    Estimate
        Time (s) and peak memory (bytes).
    """
    steps = duration * rate
    h_max = max(horizons) if len(horizons) else 0.0
    every = max(1.0, round(forecast_every * rate)) if math.isfinite(forecast_every * rate) else math.inf
    origins = max(0.0, (steps - burn_in * rate - h_max * rate) / every + 1.0)
    n_h = len(horizons)
    seconds = n_omega * (steps * KF_TRUTH_STEP_S + runs * n_models * (
        KF_SETUP_S + steps * KF_STEP_S + origins * (KF_FORECAST_S + n_h * KF_FORECAST_HORIZON_S)))
    nbytes = runs * (steps * KF_STEP_RUN_BYTES + origins * n_h * KF_FORECAST_VALUE_BYTES)
    what = (f'{n_omega} frequencies x {count_text(runs)} runs x {n_models} filters x {count_text(steps)} steps '
            f'({count_text(origins)} forecast origins x {n_h} horizons)')
    return Estimate(seconds, nbytes, what, 'lower --duration, --imu-rate, --runs or the number of frequencies, '
                    'or raise --forecast-every')


def _frank(panels):
    return STRIP_FRANK_P2_S * panels ** 2 + STRIP_FRANK_P3_S * panels ** 3


def strip(n_sections: int, n_omega: int, method: str, panels: int | str) -> Estimate:
    """Estimate of ``strip.integrate.integrate`` over ``n_sections`` non-empty sections.

    ``panels='auto'`` is estimated as the usual doubling 32, 64, 128 (its memory at the 256 it may reach).

    Parameters
    ----------
    n_sections, n_omega : int
        Distinct sections and frequencies.
    method : str
        'frank' or 'lewis'.
    panels : int or str
        Frank panels per half section, or 'auto'.

    Returns
    -------
    Estimate
        Time (s) and peak memory (bytes).
    """
    if method == 'frank':
        auto = panels == 'auto'
        per = sum(_frank(n) for n in (32, 64, 128)) if auto else _frank(panels)
        largest = 256 if auto else panels
        nbytes = 32 * (3 * largest) ** 2 * 16.0 + n_sections * n_omega * 1000.0
        what = 'automatic panels, estimated as 32 + 64 + 128' if auto else f'{panels} panels'
    else:
        per = STRIP_LEWIS_S
        nbytes = n_sections * n_omega * 1000.0
    seconds = n_sections * (n_omega + STRIP_SETUP_FREQUENCIES) * per
    return Estimate(seconds, nbytes, f'{n_sections} sections x {n_omega} frequencies ({method}'
                    + (f', {what})' if method == 'frank' else ')'), 'use fewer frequencies, stations or --panels')


# bem (Capytaine, dense): per frequency about 0.5 us per pair of panels (hull + lid; docs/bem.md: 6,288 panels
# 14 s, 3,920 panels 8 s per frequency) and a peak of about 100 B per pair (12,500 panels took 13 GB).
BEM_PAIR_S = 0.6e-6
BEM_PAIR_BYTES = 110.0


def bem_panels(wetted_surface_m2: float, waterplane_m2: float, panel_size_m: float, lid: bool) -> float:
    """Panels of a mesh of square panels of side ``panel_size_m`` on the hull (and the lid), as a float.

    Parameters
    ----------
    wetted_surface_m2, waterplane_m2 : float
        Areas, m^2.
    panel_size_m : float
        Panel side, m.
    lid : bool
        Count a lid over the waterplane.

    Returns
    -------
    float
        The number of panels.
    """
    area = wetted_surface_m2 + (waterplane_m2 if lid else 0.0)
    return area / panel_size_m ** 2 if panel_size_m > 0 else math.inf


def bem(n_panels: float, n_omega: int, convergence: bool = False) -> Estimate:
    """Estimate of a ``rollyaw bem`` run on ``n_panels`` (hull + lid) panels.

    Parameters
    ----------
    n_panels : float
        Panels, hull + lid.
    n_omega : int
        Frequencies.
    convergence : bool
        ``--convergence``: a run with panels sqrt(2) larger (half the panels) too.

    Returns
    -------
    Estimate
        Time (s) and peak memory (bytes).
    """
    pairs = n_panels ** 2 * (1.25 if convergence else 1.0)
    return Estimate(pairs * n_omega * BEM_PAIR_S, n_panels ** 2 * BEM_PAIR_BYTES,
                    f'{count_text(n_panels)} panels x '
                    f'{n_omega} frequencies', 'raise --panel-size or use fewer frequencies')


# spectrum: the batched statistics cost about 2.8 us and 110 B per sea state and grid point (100 seas x 4001
# points: 1.1 s, 45 MiB).
SPECTRUM_POINT_S = 3.5e-6
SPECTRUM_POINT_BYTES = 250.0


def spectrum(n_seas: float, points: int) -> Estimate:
    """Estimate of ``rollyaw spectrum`` over ``n_seas`` sea states.

    Parameters
    ----------
    n_seas : float
        Sea states.
    points : int
        Frequency points per sea.

    Returns
    -------
    Estimate
        Time (s) and peak memory (bytes).
    """
    return Estimate(n_seas * points * SPECTRUM_POINT_S, n_seas * points * SPECTRUM_POINT_BYTES,
                    f'{count_text(n_seas)} sea states x {points} points', 'use fewer --hs / --tp values or --points')


# polar: one speed x encounter-angle cell (the port side is the starboard side's mirror, not computed again) is one
# response_statistics at speed and heading: 40-80 ms at the 4001-point grid (measured, 2 shared cores; up to
# 1 s where a sharp roll peak makes the grid refine to 65537 points); 2 kB per output row, 60 MB for the grid arrays.
POLAR_CELL_S = 0.25
POLAR_CELL_BYTES = 2000.0
POLAR_GRID_BYTES = 60 * 1024 ** 2


def polar(n_cells: int) -> Estimate:
    """Estimate of ``rollyaw polar`` computing ``n_cells`` distinct speed x encounter-angle cells.

    Parameters
    ----------
    n_cells : int
        Cells.

    Returns
    -------
    Estimate
        Time (s) and peak memory (bytes).
    """
    return Estimate(n_cells * POLAR_CELL_S, POLAR_GRID_BYTES + n_cells * POLAR_CELL_BYTES,
                    f'{count_text(n_cells)} speed x encounter-angle cells',
                    'use a coarser --speeds or --angles step')


# kf-eval --scenarios: about 5 ms per run, filter and simulated second (regular-0.5, spectral filter).
SCENARIO_SECOND_S = 7e-3
SCENARIO_SECOND_BYTES = 4000.0


def scenarios(n_scenarios: int, runs: float, duration: float, n_filters: int) -> Estimate:
    """Estimate of ``rollyaw kf-eval --scenarios``.

    Parameters
    ----------
    n_scenarios : int
        Scenarios.
    runs : float
        Runs per scenario.
    duration : float
        Record length, s.
    n_filters : int
        Filters.

    Returns
    -------
    Estimate
        Time (s) and peak memory (bytes).
    """
    seconds = n_scenarios * runs * n_filters * duration * SCENARIO_SECOND_S
    return Estimate(seconds, runs * duration * SCENARIO_SECOND_BYTES,
                    f'{n_scenarios} scenarios x {count_text(runs)} runs x {n_filters} filters x {duration:g} s',
                    'lower --runs or --duration, or name fewer scenarios')


# replay: 30 us per timer tick of the node (update_rate over the recording's span), 70 us per IMU row plus
# 10 us per forecast horizon; 1.3 kB per output row at 3 horizons; 300 B per input event.
REPLAY_TICK_S = 40e-6
REPLAY_ROW_S = 100e-6
REPLAY_HORIZON_S = 10e-6
REPLAY_ROW_BYTES = 600.0
REPLAY_HORIZON_BYTES = 250.0
REPLAY_EVENT_BYTES = 300.0


def replay_max_events() -> int:
    """Input events a replay may hold within this run's memory budget."""
    return int(max(0.0, budgets()[1] - BASE_BYTES) / REPLAY_EVENT_BYTES)


def replay(n_events: int, n_rows: int, span_s: float, update_rate: float, n_horizons: int) -> Estimate:
    """Estimate of ``rollyaw replay`` over a recording.

    Parameters
    ----------
    n_events : int
        Input events.
    n_rows : int
        IMU rows (output rows).
    span_s : float
        Time spanned, s.
    update_rate : float
        The node's timer rate, Hz.
    n_horizons : int
        Forecast horizons.

    Returns
    -------
    Estimate
        Time (s) and peak memory (bytes).
    """
    ticks = span_s * update_rate
    seconds = ticks * REPLAY_TICK_S + n_rows * (REPLAY_ROW_S + n_horizons * REPLAY_HORIZON_S)
    nbytes = n_events * REPLAY_EVENT_BYTES + n_rows * (REPLAY_ROW_BYTES + n_horizons * REPLAY_HORIZON_BYTES)
    return Estimate(seconds, nbytes, f'{n_rows} IMU rows, {count_text(ticks)} timer ticks ({span_s:.6g} s at '
                    f'{update_rate:g} Hz)',
                    'replay a shorter recording (the span between the first and last time counts)')


# seastate: one estimate (Welch, the fit, its sandwich) took 0.2-1.5 s on the 2 shared cores for a 1200 s window
# at 2 Hz (bivariate likelihood the slower); 3 us per IMU sample added; 300 B per input event (as replay) and
# 2 kB per output row.
SEASTATE_ESTIMATE_S = 2.0
SEASTATE_SAMPLE_S = 5e-6
SEASTATE_ROW_BYTES = 2000.0


def seastate(n_samples: int, n_estimates: int) -> Estimate:
    """Estimate of ``rollyaw seastate`` over a recording.

    Parameters
    ----------
    n_samples : int
        IMU samples.
    n_estimates : int
        Estimation windows.

    Returns
    -------
    Estimate
        Time (s) and peak memory (bytes).
    """
    return Estimate(n_estimates * SEASTATE_ESTIMATE_S + n_samples * SEASTATE_SAMPLE_S,
                    n_samples * REPLAY_EVENT_BYTES + n_estimates * SEASTATE_ROW_BYTES,
                    f'{count_text(n_estimates)} estimates over {count_text(n_samples)} IMU samples',
                    'raise --step or use a shorter recording')


# decay: the whole-record fit dominates, about 0.5 ms per sample of the free decay on the 2 shared cores (KVLCC2
# run 21338, 19,464 samples at 100 Hz: 7-10 s), capped at DecayOptions.max_fit_samples (40,000) fitted samples;
# reading and the extrema 20 us per row; 2 kB per row (record, filter, the 12-state sensitivity solution).
DECAY_ROW_S = 2e-5
DECAY_FIT_SAMPLE_S = 1e-3
DECAY_FIT_MAX_SAMPLES = 40_000
DECAY_ROW_BYTES = 2000.0
DECAY_CUBIC_FACTOR = 1.5          # the cubic model: one to three more fits, 16 states (KVLCC2: x 1.3 to 2)


def decay(n_samples: int, cubic: bool = False) -> Estimate:
    """Estimate of ``rollyaw decay`` over a record.

    Parameters
    ----------
    n_samples : int
        Samples.
    cubic : bool
        With the cubic model's whole-record fits (up to three more, 16-state sensitivities).

    Returns
    -------
    Estimate
        Time (s) and peak memory (bytes).
    """
    fit = min(n_samples, DECAY_FIT_MAX_SAMPLES) * (1.0 + (DECAY_CUBIC_FACTOR if cubic else 0.0))
    return Estimate(n_samples * DECAY_ROW_S + fit * DECAY_FIT_SAMPLE_S, n_samples * DECAY_ROW_BYTES,
                    f'{count_text(n_samples)} samples', 'analyse a shorter record')


# vessel: the hull form (a Lewis-range search per station, about 0.5 s), Ikeda's damping and the summary's RAO peak
# with the viscous damping linearized at 121 frequencies (about 1.5 s together), then the strip theory of the hull's
# distinct sections as strip() (with --method lewis also the Frank 64-panel check of every section) or, with
# --bem, the panel method as bem().
VESSEL_SETUP_S = 3.0


def vessel(n_sections: int, n_omega: int, method: str, panels: int | str, bem_panels: float | None = None
           ) -> Estimate:
    """Estimate of ``rollyaw vessel``: strip theory, or the panel method with ``bem_panels``.

    Parameters
    ----------
    n_sections, n_omega : int
        Distinct sections and frequencies.
    method : str
        The strip theory's 2-D method.
    panels : int or str
        Frank panels per half section, or 'auto'.
    bem_panels : float or None
        Panels (hull + lid) of the panel method, None for strip theory.

    Returns
    -------
    Estimate
        Time (s) and peak memory (bytes).
    """
    if bem_panels is not None:
        est = bem(bem_panels, n_omega)
    else:
        est = strip(n_sections, n_omega, method, panels)
        if method == 'frank':           # the Frank solve holds about 4 (3P)^2 complex arrays per frequency at once
            largest = 256 if panels == 'auto' else panels      # (measured: 1.25 GB at 256 panels, 30 frequencies)
            est = Estimate(est.seconds, est.bytes + n_omega * 4 * (3 * largest) ** 2 * 16.0, est.what, est.hint)
        if method == 'lewis':
            check = n_sections * (n_omega + STRIP_SETUP_FREQUENCIES) * _frank(64)
            est = Estimate(est.seconds + check, est.bytes + 32 * (3 * 64) ** 2 * 16.0, est.what, est.hint)
    return Estimate(est.seconds + VESSEL_SETUP_S, est.bytes, est.what,
                    est.hint.replace('stations', '--stations').replace('frequencies', '--points or --omega values'))


# parametric-eval (analysis/parametric_eval.py): the truth integrates 100 steps per natural period (twice: with
# and without the GM variation) over the record and its 20-period warm-up, about 50 us per step and run
# (an onset record of 37 periods: 0.3 s) including its wave sums; the detector costs about 90 us
# per IMU sample and batch of records plus 4 us per sample and record; the kf-eval scenarios run the package's
# truth (rk4_truth at 2 Hz x 5 substeps) at about 8 s per simulated hour. Memory: 80 B per sample and record
# (truth, noise, decimation) at the highest rate.
PARAM_TRUTH_STEP_S = 50e-6
PARAM_DET_SAMPLE_S = 90e-6
PARAM_DET_RECORD_SAMPLE_S = 4e-6
PARAM_RK4_HOUR_S = 8.0
PARAM_SAMPLE_BYTES = 80.0
PARAM_ONSET_PERIODS = 37.0 + 20.0


def parametric_eval(n_conditions: int, runs: int, rates: Sequence[float], periods: Sequence[float],
                    null_hours: float, families: Sequence[str]) -> Estimate:
    """Estimate of ``rollyaw parametric-eval`` for these options.

    Parameters
    ----------
    n_conditions : int
        Onset conditions (roll periods x growths x seas).
    runs : int
        Seeds per onset condition.
    rates : sequence of float
        IMU sample rates, Hz.
    periods : sequence of float
        Natural roll periods, s.
    null_hours : float
        Simulated hours per false-alarm family, h.
    families : sequence of str
        False-alarm families (``kf-eval`` costs an RK4 truth hour per hour).

    Returns
    -------
    Estimate
        Time (s) and peak memory (bytes).
    """
    n_period = max(1, len(periods))
    mean_period = sum(periods) / n_period if periods else 20.0
    onset_runs = n_conditions * runs
    seconds = onset_runs * PARAM_ONSET_PERIODS * 100 * PARAM_TRUTH_STEP_S
    onset_samples = sum(37.0 * p * r for p in periods for r in rates) / n_period * n_conditions
    seconds += onset_samples * (PARAM_DET_SAMPLE_S + runs * PARAM_DET_RECORD_SAMPLE_S)
    fams = [f for f in families if f != 'kf-eval']
    null_steps = len(fams) * null_hours * 3600.0 * 100.0 / mean_period
    seconds += null_steps * PARAM_TRUTH_STEP_S
    if 'kf-eval' in families:
        seconds += null_hours * PARAM_RK4_HOUR_S
    null_samples = len(families) * null_hours * 3600.0 * sum(rates)
    runs_per_batch = max(1.0, null_hours / max(1, n_period))
    seconds += null_samples * (PARAM_DET_SAMPLE_S / runs_per_batch + PARAM_DET_RECORD_SAMPLE_S)
    top = max(10.0, max(rates)) if rates else 10.0
    nbytes = PARAM_SAMPLE_BYTES * max(runs * 37.0 * max(periods or (20.0,)) * top,
                                      3600.0 * max(1.0, null_hours / n_period) * top,
                                      null_hours * 3600.0 * top if 'kf-eval' in families else 0.0)
    what = (f'{n_conditions} onset conditions x {count_text(runs)} seeds and {len(families)} families x '
            f'{null_hours:g} h at {",".join(f"{r:g}" for r in rates)} Hz')
    return Estimate(seconds, nbytes, what, 'lower --seeds, --false-alarm-hours, or name fewer --periods, --growths, '
                    '--families or --rates')
