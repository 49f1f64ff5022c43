"""Which model the filter runs, and why: the data-driven model or the vessel model (docs/any_ship.md).

The data-driven model (:mod:`.measured_sea`: the roll and yaw response identified on the IMU window) runs while
no sea state is in use, and again when the vessel file is not this ship: the IMU sea-state estimate finds a GM
beyond ``calibration_max_change`` of the file's (the *contradiction*), or the model arbiter
(:mod:`.model_arbiter`), which keeps a shadow filter of the model not in use while the sea state is the IMU
estimate, finds it forecasts this ship better by its margin. :class:`ModelChoice` holds that state -- the
tracker, the arbiter, the reasons, the vessel model's sea result held while it is not used -- and takes its
decisions at the core's ticks; :class:`~.rollyaw_core.RollYawCore` owns the filter and the sea state they act
on and passes itself to each call (what it needs of the core: :class:`Core`).
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, Protocol

from .measured_sea import ResponseTracker
from .model_arbiter import ModelArbiter

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from .runner import FilterRunner
    from .sea_flow import SeaFlow
    from .sea_model import SeaResult

PARAMETERS = frozenset({'motion_model', 'motion_window', 'motion_min_window', 'motion_period',
                        'motion_arbiter_window', 'motion_arbiter_margin'})
RETRY_S = 1.0              # s: a failed identification is tried again after this


class Core(Protocol):
    """What :class:`ModelChoice` uses of :class:`~.rollyaw_core.RollYawCore` (the names are the core's)."""

    values: dict
    vessel: Vessel
    runner: FilterRunner
    sea: SeaFlow

    @property
    def result(self) -> SeaResult | None:
        """The sea result the filter runs on."""

    def use_result(self, t: float, result: SeaResult) -> None:
        """Run on ``result`` from ``t`` s.

        Parameters
        ----------
        t : float
            The time now, s.
        result : SeaResult
            A result of the sea state.
        """

    def release_result(self) -> SeaResult | None:
        """Stop running on the sea result in use; returns it."""

    def filter_sea(self, result: SeaResult) -> object:
        """The sea the filter runs on for ``result``.

        Parameters
        ----------
        result : SeaResult
            A result of the sea state.

        Returns
        -------
        object
            The sea state.
        """

    def update_resonance(self) -> None:
        """The resonance verdict of the sea and model in use."""

    def log(self, level: str, text: str, key: object = None) -> None:
        """A log line.

        Parameters
        ----------
        level : str
            'debug', 'info', 'warning' or 'error'.
        text : str
            The line.
        key : hashable, optional
            The throttle's key.
        """


class ModelChoice:
    """The data-driven model's tracker, the model arbiter and the reasons for the model in use.

    Built from the node's parameters ``values`` (``motion_*``); None tracker with ``motion_model`` off.

    Parameters
    ----------
    values : mapping
        The node's parameters, in their units.

    Attributes
    ----------
    motion : ResponseTracker or None
        The data-driven model's identification on the IMU window (None: ``motion_model`` off).
    arbiter : ModelArbiter or None
        The shadow filter and its scores (None: ``motion_arbiter_window`` 0 or no tracker).
    note : str
        What the data-driven model does, for the model status.
    contradiction : str
        Why the vessel file is not this ship ('' if nothing says so).
    arbiter_reason : str
        Why the arbiter keeps the data-driven model ('' if it does not).
    held : SeaResult or None
        The vessel model's latest sea result while the data-driven model is in use.
    """

    def __init__(self, values: Mapping[str, Any]) -> None:
        self.motion = (ResponseTracker(values['motion_window'], values['motion_period'], values['motion_min_window'])
                       if values['motion_model'] == 'auto' else None)
        self.note = 'no IMU data yet' if self.motion is not None else 'motion_model off'
        self.arbiter = (ModelArbiter(values['motion_arbiter_window'], values['motion_arbiter_margin'])
                        if self.motion is not None and values['motion_arbiter_window'] > 0 else None)
        self.contradiction = ''
        self.arbiter_reason = ''
        self.held = None
        self._retry = -math.inf

    def renewed(self, values: Mapping[str, Any]) -> ModelChoice:
        """A new tracker and arbiter for changed ``motion_*`` parameters.

        The contradiction and the held result are kept, the arbiter's verdict goes with it.

        Parameters
        ----------
        values : mapping
            The node's parameters, in their units.

        Returns
        -------
        ModelChoice
            The new choice.
        """
        new = ModelChoice(values)
        new.contradiction, new.held = self.contradiction, self.held
        return new

    # ------------------------------------------------------------------------------------------ the tick
    def poll_motion(self, core: Core, t: float) -> None:
        """Identify the data-driven model's response when due, and run the filter on it while no sea is in use.

        The measured response is identified on the IMU window every ``motion_period`` (the first after
        ``motion_min_window``); with a sea state in use only for the arbiter's shadow.

        Parameters
        ----------
        core : Core
            The core it decides for.
        t : float
            The time now, s.
        """
        tracker = self.motion
        if tracker is None or t < self._retry:
            return
        if not tracker.due(t):
            if (core.result is None and tracker.identifications == 0
                    and math.isfinite(first := tracker.first_time())):        # what the start-up waits for
                self.note = (f'collecting the IMU window: {max(t - first, 0.0):.0f} s of the motion_min_window '
                             f'{tracker.min_window_s:g} s')
            return
        if core.result is not None and (self.arbiter is None or core.sea.source.in_use(t) != 'imu'):
            return                           # the vessel model runs and nothing scores the data-driven one
        response, why = tracker.identify(t)
        if response is None:
            self.note = f'not identified: {why}'
            self._retry = t + RETRY_S
            return
        if core.result is not None:          # identified for the arbiter's shadow (arbitrate)
            self.note = f'identified {response.describe()} (the shadow of the vessel model)'
            return
        first = core.runner.estimator is None
        core.runner.set_measured(t, response, tracker.samples() if first else ())
        self.note = f'running on {response.describe()}' + (f'; {self.contradiction}' if self.contradiction
                                                           else '')
        if first:
            core.log('info', f'no sea state yet: the data-driven model runs on the measured response '
                             f'({response.describe()}); it hands over when a sea state arrives')
        core.update_resonance()

    def take(self, core: Core, t: float, results: Sequence[SeaResult]) -> None:
        """Take the sea results of this tick: use them, or hold them while the vessel file is contradicted.

        The contradiction is judged first; the arbiter runs last.

        Parameters
        ----------
        core : Core
            The core it decides for.
        t : float
            The time now, s.
        results : sequence of SeaResult
            The sea state's new results, in order.
        """
        previous, self.contradiction = self.contradiction, self.vessel_contradicted(core, t)
        if (previous and not self.contradiction and self.arbiter is not None and core.runner.measured
                and core.sea.source.in_use(t) == 'imu'):
            # One estimate no longer contradicting the file does not make it this ship: the vessel model runs as
            # the arbiter's shadow and comes back when it forecasts better (no flicker between estimates).
            self.arbiter_reason = self.contradiction = (f'the vessel file was contradicted ({previous}); its model '
                                                        'runs as the shadow until it forecasts better')
        for result in results:
            if self.contradiction and self.motion is not None:
                self.held = result    # the vessel model is not this ship: its sea state is not used
                continue
            core.use_result(t, result)
        if self.contradiction and self.motion is not None and core.result is not None and not core.runner.measured:
            self.back_to_measured(core, t)
        self.arbitrate(core, t)

    def vessel_contradicted(self, core: Core, t: float) -> str:
        """Why the vessel file is not this ship ('' if nothing says so).

        The IMU estimate the sea state comes from finds the roll natural frequency so far from the file's that
        the GM it implies differs by more than ``calibration_max_change`` (a verdict, not 'unknown'). The
        data-driven model then stays (or comes back): the file's RAO, sea-state estimate and statistics would
        describe another ship.

        Parameters
        ----------
        core : Core
            The core it decides for.
        t : float
            The time now, s.

        Returns
        -------
        str
            The reason, or ''.
        """
        if self.arbiter_reason:
            return self.arbiter_reason
        source = core.sea.source
        est = source.latest
        if source.in_use(t) != 'imu' or est is None or not est.valid or est.stability != 'warn':
            return ''
        change = float(est.gm_change)
        if not (math.isfinite(change) and abs(change) > core.values['calibration_max_change']):
            return ''
        return (f'the IMU estimate gives GM {est.gm_m:.3g} m against the vessel file\'s {core.vessel.gm:.3g} m '
                f'({change:+.0%}): the vessel file does not describe this ship')

    def back_to_measured(self, core: Core, t: float) -> None:
        """The data-driven model in place of the vessel model's sea result (held), on the latest response.

        Parameters
        ----------
        core : Core
            The core it decides for.
        t : float
            The time now, s.
        """
        response = self.motion.last if self.motion is not None else None
        if response is None:
            return
        self.held = core.release_result()
        core.runner.back_to_measured(t, response)
        self.note = f'back on {response.describe()}: {self.contradiction}'
        core.log('warning', f'data-driven model again: {self.contradiction}')
        core.update_resonance()

    def arbitrate(self, core: Core, t: float) -> None:
        """The model arbiter while the sea state in use is the IMU estimate.

        That sea state is the vessel file's reading of the IMU: the case where the vessel model can be another
        ship's without the GM rule seeing it (a sea state on the topics keeps the vessel model). Keep the shadow
        of the model not in use, and switch when it forecasts better by the margin. The data-driven model in use
        because of a GM contradiction gets no vessel shadow: that rule says the vessel file is another ship.

        Parameters
        ----------
        core : Core
            The core it decides for.
        t : float
            The time now, s.
        """
        arb, run = self.arbiter, core.runner
        if arb is None:
            return
        if run.estimator is None:
            arb.stop('no filter yet')
            return
        if core.sea.source.in_use(t) != 'imu':
            if self.arbiter_reason:          # a sea state on the topics: the vessel model takes it (next result)
                self.arbiter_reason = self.contradiction = ''
            arb.stop('the sea state is not the IMU estimate: the vessel model runs on it')
            return
        if not run.measured:
            response = self.motion.last
            if response is None:
                arb.stop('no measured response yet')
                return
            if arb.shadow_model != 'data':
                arb.start(t, 'data', lambda t0: run.spectral_estimator(None, response, t0), response,
                          self.motion.samples())
            arb.follow(response, lambda shadow: shadow.set_sea(response))
            if arb.shadow_wins():
                arb.switches += 1
                self.arbiter_reason = f'the data-driven model forecasts this ship better: {arb.summary()}'
                self.contradiction = self.arbiter_reason
                self.back_to_measured(core, t)
                arb.stop('switched to the data-driven model')
            return
        held = self.held if self.arbiter_reason else None
        if held is None:
            arb.stop('the data-driven model runs: no vessel model to score' if not self.contradiction
                     else 'the data-driven model runs: the vessel file is contradicted')
            return
        sea = core.filter_sea(held)
        if arb.shadow_model != 'vessel':
            arb.start(t, 'vessel', lambda t0: run.spectral_estimator(held.vessel, sea, t0), held,
                      self.motion.samples())
        arb.follow(held, lambda shadow: shadow.set_sea(sea, held.vessel))
        if arb.shadow_wins():
            self.arbiter_reason = ''
            arb.switches += 1
            self.contradiction = self.vessel_contradicted(core, t)
            if not self.contradiction:
                core.log('info', f'the vessel model again: it forecasts better ({arb.summary()})')
                self.held = None
                core.use_result(t, held)
            arb.stop('switched to the vessel model')
