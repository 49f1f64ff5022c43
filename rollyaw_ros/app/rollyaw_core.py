"""The application core: the whole decision flow of ``rollyaw_node`` without ROS (docs/architecture.md).

:class:`RollYawCore` is the one object both the node (:mod:`rollyaw_ros.ros.node`, which turns messages,
parameters and timers into calls of it and its outputs back into messages) and ``rollyaw replay``
(:mod:`rollyaw_ros.app.replay`, a loop over recorded events) drive. Times are the caller's clock in s.

* inputs: :meth:`~RollYawCore.on_wave` (``wave/*`` values), :meth:`~RollYawCore.on_imu` (an IMU orientation) or
  :meth:`~RollYawCore.on_imu_angles` (roll and heading already decoded); each is checked before any arithmetic
  (:mod:`.inputs`, :mod:`.sea_inputs`), a rejection counted and logged;
* :meth:`~RollYawCore.tick`: the update timer -- finished heavy work is taken, pending sea-state and model
  changes applied, the filter predicted; returns the state and the forecast rows (:mod:`.published_forecast`:
  the roll forecast blended with a linear predictor learnt online from the IMU roll where the scores say it
  helps);
* :meth:`~RollYawCore.statuses` and :meth:`~RollYawCore.summary`: the diagnostics and the log line;
* the decision support of issue 25: every IMU sample with a pitch feeds the parametric-roll detector
  (:mod:`.parametric_watch`), and the published forecast's joint Gaussian gives quiet-window probabilities at the ticks
  (:mod:`.quiet_flow`);
* :meth:`~RollYawCore.validate` and :meth:`~RollYawCore.apply`: parameter changes (the vessel file and the model
  vessel with its self-calibration, :mod:`.vessel_flow`; a new file parsed off the caller's thread);
* :meth:`~RollYawCore.drain`: the outputs since the last call, in order (:class:`Output`).

Heavy work (a spectral sea's statistics, the IMU sea-state estimate) runs in workers of the class the caller
chooses (:mod:`.workers`): threads in the node, inline in the replay; results are taken at ticks only.
"""
from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.encounter import compass_heading_from_enu_yaw, encounter_angle_from_compass
from ..core.errors import bounded
from ..core.seastate import RegularWave
from ..estimation.motion_filter import rao_frequency
from . import parameters as P
from . import reports
from . import status as st
from .frames import mounting
from .guidance_flow import TABLE_PARAMETERS, GuidanceFlow
from .inputs import (
    INPUTS,
    InputClock,
    InputCounters,
    check_amplitude,
    check_angles,
    check_frequency,
    check_imu,
    check_speed,
    check_wave_direction,
)
from .levels import ERROR, LEVEL_NAMES, WARN
from .log_throttle import LogThrottle
from .model_arbiter import HORIZONS as ARBITER_HORIZONS
from .model_choice import PARAMETERS as MOTION_PARAMETERS
from .model_choice import ModelChoice
from .parametric_watch import ParametricWatch
from .published_forecast import PublishedForecast
from .quiet_flow import QuietFlow
from .resonance import encounter_resonance, measured_resonance, resonance, spectral_resonance, underway_wave
from .runner import FilterRunner
from .sea_estimate_worker import estimate_row
from .sea_flow import SeaFlow
from .sea_inputs import check_peak_period, check_significant_height, parse_spectrum
from .sea_model import REST, statistics_row
from .vessel_flow import VesselFlow
from .workers import WORKERS

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from ..estimation.estimator import Estimator
    from ..estimation.forecast_blend import ForecastBlend
    from ..estimation.motion_filter import FilterState
    from .measured_sea import ResponseTracker
    from .model_arbiter import ModelArbiter
    from .response import ResponseCache
    from .sea_model import SeaResult

IMU_QUEUE_MAX = 64         # queued IMU messages (queue_imu) delivered at once when this many wait
THROTTLE_S = 2.0           # s: a repeated log line (per key) at most this often, with the count suppressed
MODEL_PARAMETERS = {'vessel', 'case', 'threshold'}
MOUNTING = ('imu_mounting_roll', 'imu_mounting_pitch', 'imu_mounting_yaw')
RESONANCE_PARAMETERS = MODEL_PARAMETERS | {'resonance_band', 'roll_warning_angle', 'roll_limit_angle',
                                           'exceedance_warning_probability', 'exceedance_error_probability'}


def _imu_first(method):
    """Deliver the queued IMU messages (:meth:`RollYawCore.queue_imu`) before ``method`` runs."""
    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        if self._imu_queue:
            self._deliver_imu()
        return method(self, *args, **kwargs)
    return wrapper


@dataclass(frozen=True)
class Output:
    """Something to publish or do (one of the core's outputs, :meth:`RollYawCore.drain`).

    ``topic`` 'rao' (a row of :data:`rollyaw_ros.ros.convert.RAO_FIELDS`),
    'sea_statistics', 'sea_state_estimate' and 'quiescence' (table rows), 'resonance' and 'parametric_roll'
    (bool: the latched alarms), 'log' ((level, text), level 'debug' ... 'error'), 'set_parameter' ((name,
    value): the core asks for a parameter to be set back); ``t`` a stamp of its own in s (the estimate's window
    end, the quiet windows' forecast origin), else None: stamped when published.

    Attributes
    ----------
    topic : str
        What it is (above).
    value : object
        Its content (a row in the units of its field names, a bool, (level, text), (name, value)).
    t : float or None
        Its own stamp, s (None: stamped when published).
    """

    topic: str
    value: object
    t: float | None = None


def encounter_angle(heading: float, wave_from: float) -> float:
    """Circ.1228's encounter angle alpha in [0, 2 pi) (rad): 0 head sea, pi/2 waves from starboard, pi following.

    From the ship's ENU heading and the ENU direction the waves come from (the compass rule of
    :func:`rollyaw_ros.core.encounter.encounter_angle_from_compass`).

    Parameters
    ----------
    heading : float
        The ship's ENU heading, rad.
    wave_from : float
        The ENU direction the waves come from, rad.

    Returns
    -------
    float
        alpha, rad.
    """
    return float(encounter_angle_from_compass(compass_heading_from_enu_yaw(wave_from),
                                              compass_heading_from_enu_yaw(heading)))


class RollYawCore:
    """The node's decision flow for parameter values ``values`` and the vessel they name.

    ``values`` checked (:func:`.parameters.check`). ``worker`` 'thread' (the node) or 'inline' (replay);
    ``topics`` {input: resolved topic name} for messages; ``monotonic`` the clock of the log throttle.

    Parameters
    ----------
    values : mapping
        The node's parameters, in their units.
    vessel : rollyaw_ros.core.vessel.Vessel
        The vessel file's vessel.
    worker : str
        'thread' or 'inline' (:data:`.workers.WORKERS`).
    topics : mapping, optional
        {input: resolved topic name} (None: the default names).
    monotonic : callable
        The log throttle's clock, s.
    """

    def __init__(self, values: Mapping[str, Any], vessel: Vessel, worker: str = 'thread',
                 topics: Mapping[str, str] | None = None, monotonic: Callable[[], float] = time.monotonic) -> None:
        self.values = dict(values)
        self.topics = dict(INPUTS, **(topics or {}))
        self._worker = WORKERS[worker]
        self._outbox = []
        self._imu_queue = []          # (t, orientation, covariance) of queued IMU messages (queue_imu)
        self._mount = mounting(*(values[k] for k in MOUNTING))     # None: the IMU is aligned with the ship
        self._throttle = LogThrottle(THROTTLE_S, monotonic)
        self.counters = InputCounters()
        self.input_clock = InputClock(INPUTS)
        case, threshold = P.case_and_threshold(values)
        self.ship = VesselFlow(self.values, vessel)     # the vessel file, a new one loading, the calibration
        self.runner = FilterRunner(self.counters, (vessel, case, threshold), P.filter_config(values),
                                   kind=values['filter_model'])
        self._reconfigure_filters(values)   # both kinds: the data-driven filter is spectral under any filter_model
        self.sea = SeaFlow(vessel, self.values, self._worker)
        self.guidance = GuidanceFlow(self.values, self._worker)
        self.parametric = ParametricWatch.from_parameters(values)
        self.quiet = QuietFlow(self.values)
        self.last_roll = None         # (t s, roll rad) of the latest decoded IMU sample
        self.response = None          # .response.Response at the current wave frequency
        self.resonance = None         # .resonance.Resonance of the current sea state
        self._flag = None             # the last rollyaw/resonance value
        self._rao_sent = False        # the RAO was published while handling the current frequency message
        self._result_in_use = None    # .sea_model.SeaResult the filter runs on
        self._last_use = self._last_verdict = None
        self.speed = None             # m/s through the water (the latest of velocity / odom), None: never given
        self.wave_direction = None    # rad, ENU: where the waves come from, None: never given (beam seas)
        self.pitch = None             # rad, ENU/FLU (bow down positive): the latest IMU pitch
        self.choice = ModelChoice(self.values)    # which model runs (data-driven or vessel) and why
        self.forecast = PublishedForecast(self.values, self.runner, lambda: self.arbiter)
        self._set_flag(False)
        self._emit('parametric_roll', False)
        lo, hi = vessel.omega_range
        self.log('info', f'{vessel.name}: table {lo:g}-{hi:g} rad/s, case {values["case"]} (threshold '
                          f'{self.cache.threshold:g}), table groups {st.table_groups_text(self.cache.groups)}; '
                          f'waiting for {self.topics["frequency"]} and {self.topics["amplitude"]}')
        if self.parametric.unused:
            self.log('warning', self.parametric.unused)

    # ------------------------------------------------------------------------------------------ outputs
    def drain(self) -> list[Output]:
        """The outputs since the last call, in order."""
        out, self._outbox = self._outbox, []
        return out

    def _emit(self, topic, value, t=None):
        self._outbox.append(Output(topic, value, t))

    def log(self, level: str, text: str, key: object = None) -> None:
        """A log line (an Output 'log'); with ``key`` at most once per THROTTLE_S per key.

        The count suppressed since the last is added to the line.

        Parameters
        ----------
        level : str
            'debug', 'info', 'warning' or 'error'.
        text : str
            The line.
        key : hashable, optional
            The throttle's key (None: never throttled).
        """
        if key is not None:
            more = self._throttle.due(key)
            if more is None:
                return
            text += more
        self._emit('log', (level, text))

    def _reject(self, cls, reason, keeping='the last good sea state', quiet=False):
        """Count a rejected input; log it (WARN, throttled per class), or with ``quiet`` at DEBUG only (a single
        gated IMU update is the filter working: counted and shown in the inputs diagnostic).
        """
        self.counters.reject(cls, reason)
        if quiet:
            self.log('debug', f'rejected {reason}; keeping {keeping}')
        else:
            self.log('warning', f'rejected {reason}; keeping {keeping}', key=cls)

    def fault(self, where: str, exc: BaseException) -> None:
        """Count and log an internal fault of the caller's callback ``where`` (never fatal).

        Parameters
        ----------
        where : str
            The callback.
        exc : BaseException
            What it raised.
        """
        text = self.counters.fault(where, exc)
        self.log('error', f'internal fault in {text}', key=('fault', where))

    # ------------------------------------------------------------------------------------------ inputs
    @_imu_first
    def on_wave(self, name: str, t: float, value: object) -> None:
        """A ``wave/*`` message at ``t`` s, checked, then applied under the pair rule and ``sea_mode``.

        ``name`` 'frequency' (rad/s), 'amplitude' (m), 'significant_height' (m), 'peak_period' (s) -- each a
        float -- or 'spectrum', ``(data, layout labels, layout sizes)`` of the Float64MultiArray.

        Parameters
        ----------
        name : str
            The wave input.
        t : float
            Receive time, s.
        value : object
            The message's value (above).
        """
        topic = self.topics[name]
        if name == 'spectrum':
            value, bad = parse_spectrum(*value, self.vessel, topic)
        elif name == 'frequency':
            value, bad = check_frequency(value, self.vessel, topic)
        elif name == 'amplitude':
            value, bad = check_amplitude(value, topic)
        elif name == 'significant_height':
            value, bad = check_significant_height(value, topic)
        else:
            value, bad = check_peak_period(value, self.vessel, topic)
        if bad:
            return self._reject(*bad)
        self._rao_sent = False
        self.input_clock.seen(name, t)
        result = self.sea.offer(name, value, t)
        if result is not None:
            self.use_result(t, result)
        if name == 'frequency' and self.response is not None and not self._rao_sent:
            self._emit('rao', self.response.rao_row)       # the RAO in use, once per frequency message
        return None

    @_imu_first
    def on_speed(self, name: str, t: float, value: object) -> None:
        """The speed through the water (m/s, forward positive) from ``name`` 'velocity' or 'odom' at ``t`` s.

        Parameters
        ----------
        name : str
            'velocity' or 'odom'.
        t : float
            Receive time, s.
        value : object
            The speed, m/s.
        """
        speed, bad = check_speed(value, self.topics[name])
        if bad:
            return self._reject(*bad, keeping='the last good speed')
        self.input_clock.seen(name, t)
        self.speed = speed
        return None

    @_imu_first
    def on_wave_direction(self, t: float, value: object) -> None:
        """The direction the waves come from (rad, ``wave_direction_convention``) at ``t`` s.

        Parameters
        ----------
        t : float
            Receive time, s.
        value : object
            The direction, rad.
        """
        direction, bad = check_wave_direction(value, self.values['wave_direction_convention'],
                                              self.topics['wave_direction'])
        if bad:
            return self._reject(*bad, keeping='the last good direction')
        self.input_clock.seen('wave_direction', t)
        self.wave_direction = direction
        return None

    def queue_imu(self, t: float, orientation: Sequence[float], covariance: Sequence[float]) -> None:
        """An IMU message at ``t`` s, taken as :meth:`on_imu` takes it just before the core's next call.

        The node's way of taking a fast IMU (docs/node.md, "IMU messages in batches"): the messages are
        processed in order, with their own times, before the next tick, input, status or parameter change
        (or once :data:`IMU_QUEUE_MAX` wait), so every result is the one :meth:`on_imu` at once would give;
        a batch of them runs faster than the same messages one by one between other work.

        Parameters
        ----------
        t : float
            Receive time, s.
        orientation : sequence of float
            The quaternion (x, y, z, w).
        covariance : sequence of float
            Its 9-element row-major covariance, rad^2.
        """
        self._imu_queue.append((t, orientation, covariance))
        if len(self._imu_queue) >= IMU_QUEUE_MAX:
            self._deliver_imu()

    def _deliver_imu(self):
        queue, self._imu_queue = self._imu_queue, []
        take = self._take_imu
        for t, orientation, covariance in queue:
            try:
                take(t, orientation, covariance)
            except Exception as exc:  # noqa: BLE001 - as the node's IMU callback would: one message, not the call
                self.fault('imu', exc)

    @_imu_first
    def on_imu(self, t: float, orientation: Sequence[float], covariance: Sequence[float]) -> bool | None:
        """An IMU message at ``t`` s; True accepted by the filter, False gated, None not used.

        ``orientation`` (x, y, z, w) in ``imu_convention`` and its 9-element ``orientation_covariance``.

        Parameters
        ----------
        t : float
            Receive time, s.
        orientation : sequence of float
            The quaternion (x, y, z, w).
        covariance : sequence of float
            Its 9-element row-major covariance, rad^2.

        Returns
        -------
        bool or None
            True accepted, False gated, None not used.
        """
        return self._take_imu(t, orientation, covariance)

    def _take_imu(self, t, orientation, covariance):
        angles, bad = check_imu(orientation, covariance, self.values['imu_convention'], self.topics['imu'],
                                with_pitch=True, mount=self._mount)
        if bad:
            self._reject(*bad, keeping='the last good state')
            return None
        return self._imu_sample(t, *angles)         # check_imu checked the angles too

    @_imu_first
    def on_imu_angles(self, t: float, roll: float, yaw: float, pitch: float = math.nan) -> bool | None:
        """A decoded IMU sample at ``t`` s: ENU roll, heading and pitch (rad; NaN: not measured).

        Parameters
        ----------
        t : float
            Sample time, s.
        roll, yaw, pitch : float
            ENU roll, heading and pitch, rad.

        Returns
        -------
        bool or None
            True accepted by the filter, False gated, None not used (or refused: inf, a roll or pitch beyond
            its bound, as :meth:`on_imu` refuses).
        """
        why = check_angles(roll, yaw, pitch, self.topics['imu'])
        if why is not None:
            self._reject(*why, keeping='the last good state')
            return None
        return self._imu_sample(t, roll, yaw, pitch)

    def _imu_sample(self, t, roll, yaw, pitch):
        """A checked IMU sample to every estimator (True accepted by the filter, False gated, None not used)."""
        self.input_clock.seen('imu', t)
        if math.isfinite(roll):
            self.last_roll = (t, roll)
        if math.isfinite(pitch):
            self.pitch = pitch
            if self.parametric.add(t, roll, pitch):
                self._parametric_changed(t)
        if not self.values['use_imu']:
            return None
        self.sea.add_imu(t, roll, yaw)
        motion = self.choice.motion
        if motion is not None:
            motion.add(t, roll, yaw)
        run = self.runner
        lockouts, inflations, resets = run.lockouts, run.inflations, run.resets
        accepted = run.measure(t, roll, yaw)
        blend = self.forecast.blend
        if blend is not None and accepted is not False:     # not a sample the filter gated out
            blend.add(t, roll)
        if accepted is None:
            return None
        if self.arbiter is not None:
            self.arbiter.measure(t, roll, yaw)
        if run.inflations > inflations or run.resets > resets:
            self.log('warning', f'filter covariance inflated or reset after IMU updates gated in a row '
                                 f'(inflations {run.inflations}, resets {run.resets})', key='inflation')
        if run.lockouts > lockouts:
            self.log('warning', f'filter diverged ({run.lockout_after} IMU updates in a row gated out): '
                                 'restarted from its prior', key='lockout')
        if accepted:
            self.counters.imu_accepted += 1
        else:
            self._reject('imu_gated', f'{self.topics["imu"]}: roll {roll:.4g} rad, yaw {yaw:.4g} rad gated out '
                                      f'by the filter (NIS {run.last_nis:.3g})', keeping='the filter state',
                         quiet=True)
        return accepted

    # ------------------------------------------------------------------------------------------ ticks
    @_imu_first
    def tick(self, t: float, outputs: bool = True) -> tuple[FilterState, np.ndarray] | None:
        """The update timer at ``t`` s: take finished work, apply pending changes, predict.

        Returns None before the first sea state, else ``(state, forecast)``: the filter's ``Estimator.state()``
        tuple and the forecast rows (an array of :data:`.published_forecast.FORECAST_FIELDS` columns,
        ``forecast_step`` apart; reused). Without ``outputs`` (the replay, which reads the state at its IMU rows)
        neither is computed and None returned.

        Parameters
        ----------
        t : float
            The time now, s.
        outputs : bool
            Compute the state and the forecast rows.

        Returns
        -------
        tuple or None
            (state, forecast rows: rad, rad^2, s), or None.
        """
        self._poll(t)
        run = self.runner
        if run.estimator is None:
            self.quiet.clear()
            return None
        run.tick(t)
        if self.arbiter is not None and self.arbiter.due(t):
            self.arbiter.keep(t, float(run.forecast_at(t, ARBITER_HORIZONS)[0][0]))
        forecast = self.forecast
        forecast.keep(t)
        if self.quiet.due(t):
            rows = self.quiet.update(t, lambda h: forecast.joint(t, h), self.last_roll)
            if rows is not None:
                self._emit('quiescence', rows, t=t)
        if not outputs:
            return None
        return run.state(t), forecast.fill(t)

    @_imu_first
    def state(self, t: float) -> FilterState | None:
        """The filter's state at ``t`` (``Estimator.state()``: roll, full heading, rates, covariances) or None.

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        FilterState or None
            rad, rad/s, rad^2, rad^2/s^2; None before the first sea state.
        """
        return self.runner.state(t) if self.runner.estimator is not None else None

    @_imu_first
    def forecast_at(self, t: float, horizons: np.ndarray) -> tuple[np.ndarray, ...] | None:
        """(roll, roll_var, yaw, yaw_var) at ``horizons`` s ahead of ``t`` (yaw the full heading) or None.

        The roll as published: the filter's, blended with the online linear predictor (:attr:`blend`,
        ``forecast_blend_window``; docs/kalman.md, "The forecast blend").

        Parameters
        ----------
        t : float
            The time now, s.
        horizons : numpy.ndarray
            Horizons, s.

        Returns
        -------
        tuple of numpy.ndarray or None
            rad, rad^2; None before the first sea state.
        """
        return self.forecast.at(t, horizons) if self.runner.estimator is not None else None

    def _poll(self, t):
        self._poll_vessel(t)
        before = self.sea.underway
        self.sea.set_underway(*self.underway_state())
        if self.sea.underway != before and self.result is not None and not self.result.spectral:
            self.use_result(t, self.result)              # a regular wave met at another encounter frequency
        self.choice.poll_motion(self, t)
        estimate, results, error = self.sea.poll(t)
        if estimate is not None:
            self._emit('sea_state_estimate', estimate_row(estimate, self.sea.estimate_in_use(estimate, t)),
                       t=estimate.time_s)
            self._log_estimate(t, estimate)
            self._calibrate(t, estimate)
        self.choice.take(self, t, results)
        if error:                                          # once per failure; the model status keeps it
            self.log('warning', f'sea state not applied: {error}')
        sea = self.result.sea if self.result is not None else None
        if self.guidance.update(t, sea, self.model):
            self._emit('guidance', self.guidance.rows(self._wave_direction_compass()))

    def _wave_direction_compass(self):
        """Where the waves come from, compass deg (NaN without wave/direction)."""
        if self.wave_direction is None:
            return math.nan
        return math.degrees(compass_heading_from_enu_yaw(self.wave_direction))

    def encounter_angle(self) -> float | None:
        """Circ.1228's encounter angle alpha (rad) from the filter's heading and wave/direction, or None."""
        if self.wave_direction is None:            # before the filter's heading: no state read at each tick
            return None
        heading = self._heading()
        if heading is None:
            return None
        return encounter_angle(heading, self.wave_direction)

    def working(self) -> bool:
        """Heavy work still being computed: a worker thread's job not finished, a vessel file still parsing.

        A test that steps the node's clock waits for this to end before the next tick (:mod:`.workers`).
        """
        loading = self.ship.loading
        return self.sea.working() or self.guidance.busy() or (loading is not None and not loading.done())

    def use_result(self, t: float, result: SeaResult) -> None:
        """Run the filter, the RAO in use and the resonance rule on the sea result ``result`` from ``t`` s.

        Parameters
        ----------
        t : float
            The time now, s.
        result : SeaResult
            A result of the sea state (:mod:`.sea_flow`).
        """
        # Logged at the start, on a change between regular and spectral, and per spectral sea (a sweeping
        # regular wave changes at the input rate: the summary line reports it instead).
        previous = self._result_in_use
        new = previous is None or previous.spectral != result.spectral or result.spectral
        self._result_in_use = result
        response = self.cache.get(result.omega, result.b44_eq)
        if self.response is None or self.response != response or self.response.extra_b44 != response.extra_b44:
            self.response = response
            self._emit('rao', response.rao_row)
            self._rao_sent = True
        sea = self.filter_sea(result)
        started = self.runner.set_sea(t, sea=sea, vessel=result.vessel)
        omega = rao_frequency(sea, result.vessel)
        if self.blend is not None and self.blend.on_sea(omega):
            # debug, throttled: a sweeping wave restarts it every few seconds; the model status counts them
            self.log('debug', f'forecast blend restarted: the sea moved to {omega:.3g} rad/s (the filter\'s '
                               'forecast is published until the new sea is scored)', key='blend_restart')
        if result.spectral:
            self._emit('sea_statistics', statistics_row(result)[None])
        if started or new:
            self.log('info', f'sea state: {result.sea.describe()}, equivalent roll damping {result.b44_eq:.4g} '
                              f'kg m^2/s; {self.runner.kind} filter running')
        self.update_resonance()

    def filter_sea(self, result: SeaResult) -> object:
        """The sea the filter runs on for ``result``: its own, or its regular wave met underway.

        Underway, a regular wave becomes one at its encounter frequency (clamped to the table) with the amplitude
        that gives the roll amplitude at speed and heading.

        Parameters
        ----------
        result : SeaResult
            A result of the sea state.

        Returns
        -------
        object
            The sea (a :mod:`rollyaw_ros.core.seastate` sea state).
        """
        sea = result.sea
        if result.spectral or self.sea.underway == REST or sea.amplitude == 0:
            return sea
        we, roll = underway_wave(result.vessel, sea.omega, sea.amplitude, *self.sea.underway)
        lo, hi = result.vessel.omega_range
        w = min(max(we, lo), hi)
        z4 = abs(self.cache.get(w, result.b44_eq).Z4c)
        return RegularWave(w, roll / z4 if z4 > 0 else sea.amplitude)

    @property
    def result(self) -> SeaResult | None:
        """The :class:`~.sea_model.SeaResult` the filter runs on (None before the first sea state)."""
        return self._result_in_use

    def release_result(self) -> SeaResult | None:
        """Stop running on the sea result in use (the data-driven model takes over); returns it.

        Returns
        -------
        SeaResult or None
            The result that was in use.
        """
        held, self._result_in_use = self._result_in_use, None
        self.sea.result = None
        self.response = None
        return held

    @property
    def motion(self) -> ResponseTracker | None:
        """The data-driven model's tracker (:attr:`.model_choice.ModelChoice.motion`)."""
        return self.choice.motion

    @property
    def arbiter(self) -> ModelArbiter | None:
        """The model arbiter (:attr:`.model_choice.ModelChoice.arbiter`)."""
        return self.choice.arbiter

    # ------------------------------------------------------------------------------------------ resonance
    def update_resonance(self) -> None:
        """The resonance verdict (and the latched flag) of the sea and the model in use, logged on a change."""
        result, p = self.result, self.values
        if result is None and self.runner.measured:
            new = measured_resonance(self.runner.sea, p['roll_warning_angle'], p['roll_limit_angle'])
            self._set_resonance(new, 'the measured response')
            return
        if self.response is None or result is None:
            return
        if result.spectral:
            new = spectral_resonance(self.response, result.statistics, p['exceedance_warning_probability'],
                                     p['exceedance_error_probability'])
        elif self.sea.underway != REST:
            we, roll = underway_wave(result.vessel, result.sea.omega, result.sea.amplitude, *self.sea.underway)
            lo, hi = result.vessel.omega_range
            wn = self.cache.get(min(max(we, lo), hi), result.b44_eq).wn
            new = encounter_resonance(we, wn, roll, p['resonance_band'], p['roll_warning_angle'],
                                      p['roll_limit_angle'])
        else:
            new = resonance(self.response, result.sea.amplitude, p['resonance_band'], p['roll_warning_angle'],
                            p['roll_limit_angle'])
        self._set_resonance(new, f'omega {self.response.omega:g} rad/s')

    def _set_resonance(self, new, where):
        old, self.resonance = self.resonance, new
        # A level change is logged at once; a sea state flapping across a threshold logs each level at most
        # once per THROTTLE_S (with the count of changes in between), not at the input rate.
        if old is None or old.level != new.level:
            level = {ERROR: 'error', WARN: 'warning'}.get(new.level, 'info')
            self.log(level, f'resonance {LEVEL_NAMES[new.level]}: {new.message} at {where}',
                      key=('resonance', new.level))
        self._set_flag(new.level in (WARN, ERROR))

    def _parametric_changed(self, t):
        alarm = self.parametric.alarm
        self._emit('parametric_roll', alarm)
        s = self.parametric.state(t)
        self.log('error' if alarm else 'info', ('parametric roll alarm: ' if alarm else
                                                 'parametric roll alarm cleared: ') + s.reason)

    def _set_flag(self, flag):
        if flag != self._flag:
            self._flag = flag
            self._emit('resonance', flag)

    # ------------------------------------------------------------------------------------------ reports
    @_imu_first
    def statuses(self, t: float) -> list[tuple[str, st.Status]]:
        """[(kind, .status.Status)] of the statuses at ``t`` s (:func:`.reports.statuses`).

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        list of (str, Status)
            One per kind.
        """
        return reports.statuses(self, t)

    @_imu_first
    def summary(self, t: float) -> str:
        """The one-line INFO summary of the current state (:func:`.reports.summary`).

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        str
            One line.
        """
        return reports.summary(self, t)

    # ------------------------------------------------------------------------------------------ underway
    def underway_state(self) -> tuple[float, float]:
        """(speed m/s, relative heading beta rad) the model takes.

        0 without a speed (and astern, which is not modelled), beam seas (pi/2) without wave/direction.
        """
        alpha = self.encounter_angle()
        speed = self.speed if self.speed is not None and self.speed > 0 else 0.0
        return speed, (math.pi - alpha) % (2.0 * math.pi) if alpha is not None else 0.5 * math.pi

    def _heading(self):
        """The ship's ENU heading (rad): the filter's, else None."""
        if self.runner.estimator is None:
            return None
        return float(self.runner.estimator.state().yaw)

    def _log_estimate(self, t, est):
        source = self.sea.source
        use = (source.in_use(t), source.held is not None, est.valid)
        if use != self._last_use:               # a change of the source in use or of the estimate's validity
            self._last_use = use
            self.log('info', f'{source.describe(t)}; latest estimate: {est.reason or "valid"}')
        alone = st.verdict_not_judged(est)                 # as the stability status: not passed on
        verdict = 'unknown' if alone else est.stability
        if verdict != self._last_verdict:
            self._last_verdict = verdict
            level = 'warning' if verdict == 'warn' else 'info'
            self.log(level, f'stability {verdict.upper() if level == "warning" else verdict}: '
                             + ('GM not judged from the roll alone (no heading): ' if alone else '')
                             + est.stability_message)

    # ------------------------------------------------------------------------------------------ parameters
    @_imu_first
    def validate(self, changes: Mapping[str, Any]) -> str:
        """The reason ('' if none) why setting ``changes`` ({name: value}) is refused.

        The whole new set must be valid. A new vessel file is parsed in the loader thread; one parsed within
        SYNC_WAIT_S is checked now, a slower one finishes at a later tick (applied, or set back with an Output
        and reported).

        Parameters
        ----------
        changes : mapping
            {parameter name: new value}, in the parameters' units.

        Returns
        -------
        str
            The bounded reason, '' when accepted.
        """
        try:
            changes = {k: v for k, v in changes.items() if k in P.BY_NAME}
            if not changes:
                return ''
            merged = dict(self.values, **changes)
            reasons, _ = P.check(merged, changes, load=False)
            error = self.ship.check(merged, changes, self.runner.omega, refused=bool(reasons))
            return bounded('; '.join(reasons + ([error] if error else [])))
        except Exception as exc:  # noqa: BLE001 - refuse rather than fail: the reason goes back to the caller
            return bounded(f'validation failed: {exc}')

    @_imu_first
    def apply(self, t: float, changes: Mapping[str, Any]) -> set[str]:
        """Make accepted ``changes`` ({name: value}) effective at ``t`` s; returns the names that changed.

        Parameters
        ----------
        t : float
            The time now, s.
        changes : mapping
            {parameter name: new value} (accepted by :meth:`validate`).

        Returns
        -------
        set of str
            The names among ``changes`` that are node parameters.
        """
        changed = {k for k in changes if k in P.BY_NAME}
        self.values.update({k: changes[k] for k in changed})
        p = self.values
        vessel_changed = self.ship.switching
        if vessel_changed:
            self._emit_calibration(self.ship.take_pending())
        sea_changed = changed - ({'vessel'} if not vessel_changed else set())
        if changed & {'case', 'threshold'} or vessel_changed:
            self._apply_model(t)
        self._configure_sea(sea_changed, t)
        if 'filter_model' in changed and self.runner.kind != p['filter_model']:
            self._reconfigure_filters(p)
            self.runner.set_kind(t, p['filter_model'])
            self.log('info', f"filter_model {p['filter_model']}: the filter restarts from its prior")
        elif changed & set(P.FILTER_FIELDS):
            self._reconfigure_filters(p)
            self.log('info', 'filter noise/gate settings changed; the filter keeps its state')
        if changed & {'forecast_horizon', 'forecast_step'}:
            self.forecast.configure()
        if changed & MOTION_PARAMETERS:
            self.choice = self.choice.renewed(p)
            if p['motion_model'] != 'auto' and self.runner.stop_measured():
                self.log('info', 'motion_model off: the data-driven filter stops; nothing is published before a '
                          'sea state')
        if changed & set(MOUNTING):
            self._mount = mounting(*(p[k] for k in MOUNTING))
            self.log('info', 'imu mounting changed: the ship\'s attitude from the next imu message on')
        if changed & TABLE_PARAMETERS:
            self.guidance.invalidate()
        why = self.ship.disallowed() if changed & {'self_calibration', 'calibration_max_change'} else None
        if why:
            self._emit_calibration(self.ship.reset_calibration(f'dropped: {why}'))
            self.log('info', f'self-calibration dropped ({why}): the vessel file\'s model again')
            self._use_model_vessel(t)
        if 'forecast_blend_window' in changed:
            self.forecast.new_blend()
        elif 'roll_sigma' in changed and self.blend is not None:
            self.blend.noise_var = p['roll_sigma'] ** 2
        if changed & RESONANCE_PARAMETERS:
            self.update_resonance()
        if changed & {'parametric_roll_threshold', 'parametric_roll_score_threshold', 'parametric_roll_by_rate'}:
            alarm = self.parametric.alarm
            self.parametric = ParametricWatch.from_parameters(p)
            self.log('info', 'parametric-roll threshold changed: the detector restarts (warm-up)')
            if self.parametric.unused:
                self.log('warning', self.parametric.unused)
            if alarm:
                self._emit('parametric_roll', False)
        if changed & {'quiescence_roll_limit', 'quiescence_roll_rate_limit', 'quiescence_window', 'quiescence_horizon',
                       'quiescence_period'}:
            self.quiet.configure()
        return changed

    def _poll_vessel(self, t):
        """Finish a vessel file loaded behind: apply it, or ask for the parameter back and report why not."""
        switched, row, error = self.ship.poll(self.runner.omega)
        if error:
            self.log('error', f'{error}; keeping {self.vessel.name}')
            self._emit('set_parameter', ('vessel', self.ship.value))
        if not switched:
            return
        self._emit_calibration(row)
        self._apply_model(t)
        self._configure_sea({'vessel'}, t)
        self.update_resonance()

    def _calibrate(self, t, estimate):
        """Self-calibration from a new IMU estimate (the rule: :mod:`.self_calibration`)."""
        new = self.ship.calibrate(estimate)
        if new is not None:
            self.log('info', f'self-calibration: {new.describe()}')
            self._emit('calibration', new.row()[None], t=new.t_s)
            self._use_model_vessel(t)

    def _emit_calibration(self, row):
        if row is not None:
            self._emit('calibration', row)

    def _use_model_vessel(self, t):
        """The model vessel (the file's, or its self-calibration) applied to the filter and the sea state in use."""
        self._apply_model(t)
        result = self.sea.set_model_vessel(self.model, t)
        if result is not None:
            self.use_result(t, result)

    def _reconfigure_filters(self, values):
        """Both filter kinds' configurations from ``values``: the kind in use and the spectral one, which the
        data-driven filter and the model arbiter's shadow run whatever ``filter_model`` says.
        """
        for kind in ('spectral', 'group'):
            self.runner.reconfigure(P.filter_config(values, kind))
        choice = getattr(self, 'choice', None)       # None before the model choice is built
        if choice is not None and choice.arbiter is not None:
            choice.arbiter.reconfigure(P.filter_config(values, 'spectral'))

    def _apply_model(self, t):
        p = self.values
        self.ship.rebuild()
        self.runner.set_model(t, self.model, *P.case_and_threshold(p))
        if self.result is not None:            # the RAO in use, on the new cache (the sea side re-linearizes)
            self.response = self.cache.get(self.result.omega, self.result.b44_eq)
            self._emit('rao', self.response.rao_row)
        self.log('info', f'model: {self.model.name}, case {p["case"]} (threshold {self.cache.threshold:g}), '
                          f'table groups {st.table_groups_text(self.cache.groups)}')

    def _configure_sea(self, changed, t):
        result, restarted = self.sea.configure(changed, self.values, self.vessel, t)
        if restarted:
            names = ', '.join(sorted(changed & {'sea_window', 'vessel'}))
            self.log('info', f'sea-state estimator restarted ({names} changed): a new '
                              f'{self.values["sea_window"]:g} s window')
        if result is not None:
            self.use_result(t, result)

    # ------------------------------------------------------------------------------------------ read-only
    @property
    @_imu_first
    def estimator(self) -> Estimator | None:
        """The running :class:`~rollyaw_ros.estimation.estimator.Estimator` (None before the first sea state),
        with every queued IMU message (:meth:`queue_imu`) taken.
        """
        return self.runner.estimator

    @property
    def vessel(self) -> Vessel:
        """The vessel file's vessel in use (:class:`.vessel_flow.VesselFlow`)."""
        return self.ship.vessel

    @property
    def model(self) -> Vessel:
        """The model vessel in use: the file's or its self-calibration (:attr:`.vessel_flow.VesselFlow.model`)."""
        return self.ship.model

    @property
    def cache(self) -> ResponseCache:
        """The model's responses per wave frequency (:attr:`.vessel_flow.VesselFlow.cache`)."""
        return self.ship.cache

    @property
    def blend(self) -> ForecastBlend | None:
        """The published forecast's roll blend (:attr:`.published_forecast.PublishedForecast.blend`)."""
        return self.forecast.blend

    @property
    def forecast_buf(self) -> np.ndarray:
        """The published forecast rows' buffer (:attr:`.published_forecast.PublishedForecast.rows`)."""
        return self.forecast.rows

    @property
    def imu_queued(self) -> int:
        """IMU messages queued (:meth:`queue_imu`) and not yet taken."""
        return len(self._imu_queue)

    def shutdown(self) -> None:
        """Stop the vessel loader and every worker."""
        self.ship.shutdown()
        self.sea.shutdown()
        self.guidance.shutdown()
