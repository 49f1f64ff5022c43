"""``rollyaw replay``: the application core run over recorded events (issue 12, 22; docs/kalman.md).

:class:`Replay` drives the node's own :class:`~rollyaw_ros.app.rollyaw_core.RollYawCore` -- the same object
``rollyaw_node`` wraps -- with the node's parameters (a ``config/rollyaw.yaml``-format file,
:func:`~rollyaw_ros.app.parameters.load_params`): ticks at t_first + k / ``update_rate`` (the node's update
timer), every recorded input at its time, heavy work inline (:class:`~rollyaw_ros.app.workers.InlineWorker`:
a spectral sea's model or an estimate submitted at a tick or an input is taken at the next tick, as the node
takes a worker thread that has finished). Rows at the IMU events once the filter runs. The Circ.1228 guidance
table is computed only with ``guidance=True`` (nothing the replay writes reads it, and inline it costs about 7 s
per spectral sea: ``guidance_period`` is set to 0 otherwise); every other decision is the node's.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.angles import wrap_angle
from .rollyaw_core import RollYawCore

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from ..io.recording import Event

# The replay summary's rejection counts, per input: the core's reject classes by their prefix.
# The decision support (issue 25) after the forecasts: the parametric-roll CUSUM over its threshold (the alarm
# at 1) and the alarm, P(|roll| < quiescence_roll_limit for quiescence_window s from now), the expected wait.
WATCH_COLUMNS = ('parametric_roll_indicator', 'parametric_roll', 'quiescent_probability', 'quiescent_wait_s')
REJECTED = ('frequency', 'amplitude', 'significant_height', 'peak_period', 'spectrum', 'imu_invalid')
PROGRESS_TICKS = 2000      # a progress call every this many ticks (100 s of record at 20 Hz) ...
PROGRESS_EVENTS = 1000     # ... and every this many events


class Replay:
    """The core over events (module docstring); :attr:`estimates` every IMU sea-state estimate taken, in order.

    ``on_tick(t, core)`` is called after each tick (an evaluation's probe); ``guidance`` computes the polar table.

    Parameters
    ----------
    values : mapping
        The node's parameters (:func:`~rollyaw_ros.app.parameters.load_params`), in their units.
    vessel : rollyaw_ros.core.vessel.Vessel
        The vessel file's vessel.
    log : callable, optional
        (level, text) -> None for the core's log lines.
    on_tick : callable, optional
        (t s, core) -> None after each tick.
    guidance : bool
        Compute the Circ.1228 polar table (else ``guidance_period`` is set to 0).
    """

    def __init__(self, values: Mapping[str, Any], vessel: Vessel, log: Callable[[str, str], None] | None = None,
                 on_tick: Callable[[float, RollYawCore], None] | None = None, guidance: bool = False) -> None:
        if not guidance:               # the polar table (7 s of inline work per sea) feeds no replay output
            values = dict(values, guidance_period=0.0)
        self.core = RollYawCore(values, vessel, worker='inline')
        self.period = 1.0 / values['update_rate']
        self._first_tick, self._ticks = None, 0     # ticks at first + k period (no drift from adding the period)
        self.estimates = []
        self.log = log                 # callable(level, text) for the core's log lines, or None
        self.on_tick = on_tick         # callable(t, core) after each tick (an evaluation's probe), or None
        self._progress = None          # callable(t) of the run in progress, or None

    def _tick(self, t):
        self.core.tick(t, outputs=False)
        latest = self.core.sea.source.latest
        if latest is not None and (not self.estimates or self.estimates[-1] is not latest):
            self.estimates.append(latest)
        self._drain()
        if self.on_tick is not None:
            self.on_tick(t, self.core)

    def _drain(self):
        for out in self.core.drain():
            if out.topic == 'log' and self.log is not None:
                self.log(*out.value)

    def _ticks_until(self, t):
        if self._first_tick is None:
            self._first_tick = t
        while (tick := self._first_tick + self._ticks * self.period) <= t:
            self._tick(tick)
            self._ticks += 1
            if self._progress is not None and not self._ticks % PROGRESS_TICKS:
                self._progress(self._first_tick + self._ticks * self.period)

    def run(self, events: Iterable[Event], horizons: Sequence[float], every: float = 0.0,
            after: float = -math.inf, progress: Callable[[float], None] | None = None) -> list[list[float]]:
        """The rows of the run: the state, the forecasts and the decision support at each usable IMU event.

        Rows (t, roll, roll_std, yaw, yaw_std, then per horizon roll_fc, roll_fc_std, yaw_fc, yaw_fc_std,
        then the decision support of :data:`WATCH_COLUMNS`, then roll_true, yaw_true) at each usable IMU event
        once the filter runs; yaw is the full heading, NaN until a heading has been measured (a record of the
        roll alone).
        ``every`` > 0 (s): rows only at the first IMU event at or after each multiple of it, from ``after`` s
        (an evaluation's forecast origins; every event is processed the same either way).

        Parameters
        ----------
        events : iterable of Event
            The recorded events (:mod:`rollyaw_ros.io.recording`), processed in time order.
        horizons : sequence of float
            Forecast horizons, s.
        every : float
            Row spacing, s (0: a row at every usable IMU event).
        after : float
            The first row's earliest time, s.
        progress : callable, optional
            Called with the record time reached (s) every :data:`PROGRESS_TICKS` ticks and
            :data:`PROGRESS_EVENTS` events.

        Returns
        -------
        list of list of float
            The rows (s, rad; the columns of :func:`columns`, then roll_true, yaw_true rad).
        """
        horizons = np.asarray(horizons, dtype=float)
        core = self.core
        out = []
        next_row = after
        heading = False                  # a heading measured yet (a record of the roll alone has none)
        self._progress = progress
        for k, ev in enumerate(sorted(events, key=lambda e: e.t)):   # stable: a row's sea inputs before its IMU
            if progress is not None and not k % PROGRESS_EVENTS:
                progress(ev.t)
            self._ticks_until(ev.t)
            if ev.kind != 'imu':
                if ev.kind in ('velocity', 'odom'):
                    core.on_speed(ev.kind, ev.t, ev.value)
                elif ev.kind == 'wave_direction':
                    core.on_wave_direction(ev.t, ev.value)
                else:
                    core.on_wave(ev.kind, ev.t, ev.value)
                self._drain()
                continue
            if ev.value[0] == 'raw':
                accepted = core.on_imu(ev.t, ev.value[1:5], ev.value[5])
                heading = True
            else:
                accepted = core.on_imu_angles(ev.t, *ev.value)
                heading = heading or math.isfinite(ev.value[1])
            self._drain()
            if accepted is None or ev.t < next_row - 1e-9:
                continue
            if every > 0:
                next_row = (math.floor(ev.t / every + 1e-9) + 1) * every
            r, y, _, _, cov, _ = core.state(ev.t)
            no = 1.0 if heading else math.nan              # no heading measured: the yaw columns empty (NaN)
            row = [ev.t, r, math.sqrt(max(cov[0][0], 0.0)), no * y, no * math.sqrt(max(cov[1][1], 0.0))]
            if horizons.size:
                fr, frv, fy, fyv = core.forecast_at(ev.t, horizons)
                for i in range(horizons.size):
                    row += [fr[i], math.sqrt(max(frv[i], 0.0)), no * fy[i], no * math.sqrt(max(fyv[i], 0.0))]
            row += watch_values(core)
            row += list(ev.truth) if ev.truth else [math.nan, math.nan]
            out.append(row)
        return out

    @property
    def rejected(self) -> dict[str, int]:
        """{input: rejected messages} (imu_invalid: bad orientations, out-of-bounds ones included)."""
        counts = self.core.counters.rejected
        out = {name: sum(n for cls, n in counts.items() if cls.startswith(name + '_')) for name in REJECTED[:-1]}
        out['imu_invalid'] = counts['imu_invalid'] + counts['imu_out_of_bounds']
        return out

    def silence(self) -> str:
        """Why no filter ran (for a run that wrote no row): the sea state and the data-driven model's note.

        Returns
        -------
        str
            One line.
        """
        core = self.core
        if core.runner.estimator is not None:
            return 'a filter ran, but no IMU sample came after its start'
        sea = 'no sea state in the input' if core.result is None else 'a sea state but no filter'
        note, tracker = core.choice.note, core.choice.motion
        if tracker is not None and tracker.identifications == 0 and (kept := tracker.samples()):
            span = kept[-1][0] - kept[0][0]
            if span < tracker.min_window_s:
                note = f'{span:g} s of IMU samples taken, of the motion_min_window {tracker.min_window_s:g} s it needs'
        refused = self.rejected['imu_invalid']
        return f'{sea}; the data-driven model: {note}' + (f' ({refused} IMU samples refused: not finite or beyond '
                                                         'their bounds)' if refused else '')

    def summary(self) -> dict[str, int]:
        """Counts of the run: IMU updates accepted and gated, inflations, resets, recoveries, rejections."""
        run, c = self.core.runner, self.core.counters
        return {'accepted': c.imu_accepted, 'gated': c.rejected['imu_gated'], 'inflations': run.inflations,
                'lockout_resets': run.lockouts, 'resets': run.resets, 'recoveries': c.recoveries,
                **{f'rejected_{k}': v for k, v in self.rejected.items()}}

    def close(self) -> None:
        """Shut the core down (its workers)."""
        self.core.shutdown()


def watch_values(core: RollYawCore) -> list[float]:
    """The :data:`WATCH_COLUMNS` of the core now.

    The parametric-roll indicator (NaN without a pitch) and alarm (0/1), the quiet-window probability and
    expected wait (s) of the last evaluation (NaN before one).

    Parameters
    ----------
    core : RollYawCore
        The application core.

    Returns
    -------
    list of float
        The four values.
    """
    return [core.parametric.indicator(), float(core.parametric.alarm), core.quiet.probability, core.quiet.wait_s]


def columns(horizons: Iterable[float]) -> list[str]:
    """The CSV columns of :meth:`Replay.run`'s rows without the truth (their units in their names).

    Parameters
    ----------
    horizons : iterable of float
        Forecast horizons, s.

    Returns
    -------
    list of str
        The column names.
    """
    names = ['t_s', 'roll_rad', 'roll_std_rad', 'yaw_rad', 'yaw_std_rad']
    for h in horizons:
        tag = f'{h:g}'.replace('.', 'p')
        names += [f'roll_fc_{tag}_rad', f'roll_fc_{tag}_std_rad', f'yaw_fc_{tag}_rad', f'yaw_fc_{tag}_std_rad']
    return names + list(WATCH_COLUMNS)


def score(rows: Sequence[Sequence[float]], horizons: Sequence[float]) -> dict[str, float] | None:
    """RMS errors (rad) of the estimates and of each forecast against the truth columns; None without truth.

    A forecast made at t is scored against the truth at t + H, matched by time to 1 ms.

    Parameters
    ----------
    rows : sequence of sequence of float
        :meth:`Replay.run`'s rows.
    horizons : sequence of float
        Their forecast horizons, s.

    Returns
    -------
    dict or None
        {name_rms_rad: RMS error, rad}; None when the rows have no truth.
    """
    a = np.array(rows, dtype=float)
    if a.size == 0 or np.all(np.isnan(a[:, -2])):
        return None
    t, rt, yt = a[:, 0], a[:, -2], a[:, -1]
    out = {'roll_rms_rad': _rms(a[:, 1] - rt), 'yaw_rms_rad': _rms(wrap_angle(a[:, 3] - yt))}
    for i, h in enumerate(horizons):
        j = np.searchsorted(t, t + h - 1e-3)
        ok = (j < t.size) & (np.abs(t[np.minimum(j, t.size - 1)] - (t + h)) < 1e-3)
        k = j[ok]
        tag = f'{h:g}'.replace('.', 'p')
        out[f'roll_fc_{tag}_rms_rad'] = _rms(a[ok, 5 + 4 * i] - rt[k])
        out[f'yaw_fc_{tag}_rms_rad'] = _rms(wrap_angle(a[ok, 7 + 4 * i] - yt[k]))
    return out


def _rms(e):
    """The RMS of the finite values of ``e``, NaN when there are none (no truth, no heading measured)."""
    e = e[np.isfinite(e)]
    return float(np.sqrt(np.mean(e * e))) if e.size else math.nan
