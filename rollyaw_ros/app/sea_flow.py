"""Which sea state the application core runs on, and the model at it (no ROS; docs/node.md, *Sea state*).

:class:`SeaFlow` owns the sea-state side of :class:`~rollyaw_ros.app.rollyaw_core.RollYawCore`:

* the ``wave/*`` inputs with the pair rule and ``sea_mode`` (:class:`~.sea_inputs.SeaInputs`);
* the IMU sea-state estimate and the ``sea_state_source`` rule (:class:`~.sea_estimate_worker.EstimateWorker`,
  :class:`~.sea_source.SeaSource`);
* the model at the sea in use (:class:`~.sea_model.SeaModel`): a regular wave's harmonic linearization at once,
  a spectral sea's stochastic linearization and statistics in a worker.

It hands the core :class:`~.sea_model.SeaResult` objects to use; what the ship then does (RAO, filter,
resonance) is the core's. Every input it is given has passed its check (:mod:`.inputs`, :mod:`.sea_inputs`).
"""
from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Set
from typing import TYPE_CHECKING, Any

from ..core.seastate import RegularWave, SpectralSea
from .sea_estimate_worker import EstimateWorker
from .sea_inputs import SEA_TIMEOUTS, from_params
from .sea_model import REST, SeaModel
from .sea_source import SeaSource

if TYPE_CHECKING:
    from ..core.seastate import TabulatedSpectrum
    from ..core.vessel import Vessel
    from ..identification import SeaStateEstimate
    from .inputs import InputClock
    from .sea_model import SeaResult
    from .workers import ThreadWorker

SEA_PARAMETERS = {'sea_mode', 'gamma', 'sea_pair_timeout', *(f'{n}_timeout' for n in SEA_TIMEOUTS)}
MODEL_PARAMETERS = {'exceedance_duration', 'roll_limit_angle', 'vessel', 'gamma', 'sea_mode'}  # a new SeaModel
ESTIMATOR_PARAMETERS = {'sea_window', 'vessel'}                      # a new estimator (the window restarts)
WORKER_PARAMETERS = {'sea_min_window', 'gm_tolerance', 'sea_estimate_period'}
SOURCE_PARAMETERS = {'sea_state_source', 'sea_mode', 'gamma', 'sea_window', *(f'{n}_timeout' for n in SEA_TIMEOUTS)}


def _timeouts(p):
    return {n: p[f'{n}_timeout'] for n in SEA_TIMEOUTS}


class SeaFlow:
    """The sea state in use and the model at it, for one vessel and parameter set (module docstring).

    ``worker`` is the class that runs heavy work (:mod:`.workers`). :attr:`result` is the
    :class:`~.sea_model.SeaResult` in use (None before the first sea state); ``source.latest`` the latest
    IMU estimate, valid or not (:mod:`.sea_source`).

    Parameters
    ----------
    vessel : rollyaw_ros.core.vessel.Vessel
        The vessel file's vessel.
    p : mapping
        The node's parameters, in their units.
    worker : callable
        Thread name -> the worker of the heavy work (:class:`~.workers.ThreadWorker` or
        :class:`~.workers.InlineWorker`).
    """

    def __init__(self, vessel: Vessel, p: Mapping[str, Any], worker: Callable[[str], ThreadWorker]) -> None:
        self.vessel, self.p, self._worker_class = vessel, p, worker
        self.model_vessel = vessel     # the model at the sea: the vessel file's, or its self-calibration
        self.inputs = from_params(p)
        self.source = SeaSource(p['sea_state_source'], _timeouts(p), p['sea_mode'], p['gamma'], p['sea_window'])
        self.model = self._new_model()
        self.estimates = EstimateWorker(vessel, p, worker=worker)
        self.result = None
        self.underway = REST          # (speed m/s, relative heading beta rad), quantized: the statistics' state
        self._requested = None        # (spectral sea, underway) submitted to the model's worker last
        self._error_reported = ''     # the model worker's last failure, once reported

    def _new_model(self):
        return SeaModel(self.model_vessel, self.p['exceedance_duration'], self.p['roll_limit_angle'],
                        self._worker_class)

    # ------------------------------------------------------------------------------------------ inputs
    def offer(self, name: str, value: float | TabulatedSpectrum, t: float) -> SeaResult | None:
        """A validated wave input at ``t`` s; the sea result to use now (a regular wave), or None.

        ``name`` one of :data:`~.sea_inputs.SEA_TIMEOUTS`.

        Parameters
        ----------
        name : str
            The wave input.
        value : float or TabulatedSpectrum
            Its validated value (rad/s, m, s; a spectrum for 'spectrum').
        t : float
            Receive time, s.

        Returns
        -------
        SeaResult or None
            A regular wave's result to use now.
        """
        self.source.seen(name, t)
        if self.source.takes_topics():          # sea_state_source imu: checked and counted, not used
            self.inputs.offer(name, value, t)
        return self.update(t)

    def add_imu(self, t: float, roll: float, yaw: float) -> None:
        """A validated IMU sample (ENU roll and heading, rad) for the sea-state estimator (O(1)).

        Parameters
        ----------
        t : float
            Sample time, s.
        roll, yaw : float
            ENU roll and heading, rad.
        """
        self.estimates.add(t, roll, yaw)

    def update(self, t: float, force: bool = False) -> SeaResult | None:
        """Apply what the sea inputs say at ``t``: a regular wave's result now, a spectral sea to the worker.

        A regular wave's result is returned at once (harmonic linearization, cached); a spectral sea goes to
        the model's worker (its result comes from :meth:`poll`).

        Parameters
        ----------
        t : float
            The time now, s.
        force : bool
            Recompute even when the sea is unchanged.

        Returns
        -------
        SeaResult or None
            A regular wave's result to use now.
        """
        self.source.apply(t, self.inputs)       # the IMU estimate, while sea_state_source selects it
        self.inputs.poll(t)
        sea = self.inputs.sea(t)
        if sea is None:
            return None
        if isinstance(sea, RegularWave):
            self._requested = None
            self.model.last_error = ''          # a failed spectral sea is no longer the one in question
            if force or self.result is None or self.result.sea != sea:
                # The result's wave is the input rounded to the model's cache key (1e-9 rad/s, 1e-6 m): a measured
                # frequency (never such a round number) must be compared there too, or the same wave would be
                # handed back as new at every tick, rebuilding the filter's bank at the update rate.
                result = self.model.regular(sea)
                if force or self.result is None or result.sea != self.result.sea:
                    self.result = result
                    return result
        elif force or (sea, self.underway) != self._requested:
            self._requested = (sea, self.underway)
            if force or self.result is None or (self.result.sea, self.result.underway) != self._requested:
                self.model.submit(sea, self.underway)
        return None

    def set_underway(self, speed: float, beta: float) -> None:
        """The ship's speed (m/s) and relative heading beta (rad) the spectral statistics are computed at.

        Quantized (0.25 m/s, 5 deg) so that a wandering heading does not resubmit them at every tick.

        Parameters
        ----------
        speed : float
            Speed through the water, m/s.
        beta : float
            Relative wave heading, rad.
        """
        if speed <= 0.0 and abs(math.remainder(beta - 0.5 * math.pi, 2 * math.pi)) < 1e-12:
            self.underway = REST
            return
        step = math.radians(5.0)
        self.underway = (round(max(speed, 0.0) * 4.0) / 4.0, round(beta / step) * step % (2.0 * math.pi))

    def poll(self, t: float) -> tuple[SeaStateEstimate | None, list[SeaResult], str]:
        """At a tick: ``(estimate, results, error)`` of the estimator and the model's worker.

        A finished IMU estimate (or None; the next is started when due), the sea results to use in order (a
        regular wave the estimate selected, a finished spectral sea), and a model failure not reported before
        ('' if none).

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        estimate : SeaStateEstimate or None
            A finished IMU estimate.
        results : list of SeaResult
            The sea results to use, in order.
        error : str
            A model failure not reported before ('' if none).
        """
        results = []
        estimate = self.estimates.poll()
        if estimate is not None:
            self.source.offer(estimate, self.vessel)
        if self.estimates.due(t):
            self.estimates.submit(t)
        first = self.update(t)
        if first is not None:
            results.append(first)
        done = self.model.poll()
        if done is not None and (done.sea, done.underway) == self._requested:
            self.result = done
            results.append(done)
        error = self.model.last_error
        new_error = error if error and error != self._error_reported else ''
        self._error_reported = error
        return estimate, results, new_error

    def estimate_in_use(self, estimate: SeaStateEstimate, t: float) -> bool:
        """True when the filter runs on ``estimate`` (the held one, while the rule selects the IMU).

        Parameters
        ----------
        estimate : SeaStateEstimate
            An IMU estimate.
        t : float
            The time now, s.

        Returns
        -------
        bool
            Whether it is in use.
        """
        held = self.source.held
        return self.source.in_use(t) == 'imu' and held is not None and held[3] is estimate

    # ------------------------------------------------------------------------------------------ changes
    def configure(self, changed: Set[str], p: Mapping[str, Any], vessel: Vessel,
                  t: float) -> tuple[SeaResult | None, bool]:
        """Runtime parameter changes ``changed`` (names) at ``t`` s with the new values ``p`` and the vessel.

        ``vessel`` the active one; returns (a sea result to use now, a regular wave after a forced update, or
        None; whether the IMU estimator restarted).

        Parameters
        ----------
        changed : set of str
            The names of the parameters that changed.
        p : mapping
            The new parameter values, in their units.
        vessel : rollyaw_ros.core.vessel.Vessel
            The active vessel file's vessel.
        t : float
            The time now, s.

        Returns
        -------
        result : SeaResult or None
            A regular wave's result to use now.
        restarted : bool
            Whether the IMU estimator restarted.
        """
        if vessel is not self.vessel:
            self.model_vessel = vessel
        self.p, self.vessel = p, vessel
        if changed & SEA_PARAMETERS:
            self.inputs.configure(p['sea_mode'], p['gamma'], p['sea_pair_timeout'], _timeouts(p))
        if changed & SOURCE_PARAMETERS:
            self.source.configure(p['sea_state_source'], _timeouts(p), p['sea_mode'], p['gamma'], p['sea_window'])
        restarted = bool(changed & ESTIMATOR_PARAMETERS)
        if restarted:
            self.estimates.shutdown()
            self.estimates = EstimateWorker(vessel, p, worker=self._worker_class)
            self.source.forget()
        elif changed & WORKER_PARAMETERS:
            self.estimates.configure(p)
        result = None
        if changed & MODEL_PARAMETERS:
            self.model.shutdown()
            self.model = self._new_model()
            self._requested = None
            result = self.update(t, force=True)
        return result, restarted

    def set_model_vessel(self, vessel: Vessel, t: float) -> SeaResult | None:
        """The model at the sea becomes ``vessel``; returns a sea result to use now (a regular wave) or None.

        ``vessel`` is a self-calibration of the vessel file's; the IMU estimator keeps the file's vessel.

        Parameters
        ----------
        vessel : rollyaw_ros.core.vessel.Vessel
            The model.
        t : float
            The time now, s.

        Returns
        -------
        SeaResult or None
            A regular wave's result to use now.
        """
        self.model_vessel = vessel
        self.model.shutdown()
        self.model = self._new_model()
        self._requested = None
        return self.update(t, force=True)

    def working(self) -> bool:
        """A heavy job (a spectral sea's model, an estimate) is still being computed."""
        return self.model.working() or self.estimates.busy()

    def shutdown(self) -> None:
        """Stop the model's and the estimator's workers."""
        self.model.shutdown()
        self.estimates.shutdown()

    # ------------------------------------------------------------------------------------------ reports
    def stale(self, t: float, clock: InputClock) -> bool:
        """The inputs of the sea in use are past their timeouts (``clock`` the core's InputClock).

        Parameters
        ----------
        t : float
            The time now, s.
        clock : InputClock
            The core's input clock.

        Returns
        -------
        bool
            Whether they are stale.
        """
        p, result = self.p, self.result
        if result is not None and result.spectral:
            if isinstance(result.sea, SpectralSea):
                return (clock.stale('significant_height', t, p['significant_height_timeout'])
                        or clock.stale('peak_period', t, p['peak_period_timeout']))
            return clock.stale('spectrum', t, p['spectrum_timeout'])
        return clock.stale('frequency', t, p['frequency_timeout']) or clock.stale('amplitude', t,
                                                                                   p['amplitude_timeout'])

    def input_roles(self, t: float) -> dict[str, tuple[bool, bool, str]]:
        """{input: (required, used, what its absence means)} under the sea mode at ``t``.

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        dict
            {input name: (required, used, absence text)}.
        """
        mode, source = self.p['sea_mode'], self.p['sea_state_source']
        topics = source == 'topics' or source == 'auto' and mode == 'regular'   # (auto: the estimate is spectral)
        used = self.source.takes_topics()       # imu: the wave topics are not used; auto: optional
        regular = (topics and (mode == 'regular' or mode == 'auto' and self.inputs.kind(t) != 'spectral'),
                   used and mode != 'spectral', '' if topics else 'the IMU sea-state estimate is used')
        spectral = (topics and mode == 'spectral', used and mode != 'regular', regular[2])
        spectrum = (False, used and mode != 'regular', regular[2])
        imu = (self.p['imu_required'], self.p['use_imu'], 'model-only estimate')
        return {'frequency': regular, 'amplitude': regular, 'significant_height': spectral, 'peak_period': spectral,
                'spectrum': spectrum, 'imu': imu}
