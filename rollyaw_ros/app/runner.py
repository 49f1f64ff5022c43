"""The node's filter, kept alive whatever happens (no ROS): validated sea-state changes are queued and
applied at the next tick, and a filter that fails or holds a non-finite state or covariance is rebuilt.

The node hands :class:`FilterRunner` only validated values (:mod:`.inputs`). On every tick
(:meth:`FilterRunner.tick`) it applies the pending sea state and model, predicts to the tick's time and
checks the result; on an exception or a non-finite state / covariance it rebuilds the
:class:`~rollyaw_ros.estimation.estimator.Estimator` from the latest valid sea state and model at that time
(its prior: the random-phase wave), counts a recovery with its reason and goes on. Pending inputs are
therefore applied even when the step that was to apply them failed: the rebuilt filter starts from them.
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..core.errors import InputError
from ..estimation.estimator import Estimator, config_for
from ..estimation.motion_filter import checked_sea, rao_frequency, wave_amplitude
from ..estimation.spectral_filter import NO_VESSEL

if TYPE_CHECKING:
    from ..core.seastate import MeasuredResponse, RegularWave, SpectralSea, TabulatedSpectrum
    from ..core.vessel import Vessel
    from ..estimation.filter_config import GroupFilterConfig, SpectralFilterConfig
    from ..estimation.group_filter import GroupFilter
    from ..estimation.motion_filter import FilterState
    from ..estimation.spectral_filter import SpectralFilter
    from .inputs import InputCounters


def _finite(est):
    return est.filter.finite()


class FilterRunner:
    """The estimator of the current sea state and model, with recovery.

    ``counters`` is the node's :class:`~.inputs.InputCounters` (recoveries are counted there).
    ``model`` is (vessel, case, threshold), ``config`` the configuration of the filter ``kind`` (the
    Estimator's filter, 'spectral' or 'group'; None: its defaults). :attr:`estimator` is None until a sea
    state has been given.

    Parameters
    ----------
    counters : InputCounters
        The node's counters.
    model : tuple
        (vessel, case, threshold): the Vessel, the term-selection case (str or None), the threshold (float or
        None).
    config : SpectralFilterConfig, GroupFilterConfig or None
        The configuration of the filter ``kind``.
    kind : str
        'spectral' or 'group'.

    Raises
    ------
    InputError
        When ``config`` is not a configuration of the filter ``kind``.
    """

    def __init__(self, counters: InputCounters, model: tuple[Vessel, str | None, float | None],
                 config: SpectralFilterConfig | GroupFilterConfig | None, kind: str = 'spectral') -> None:
        self.counters = counters
        self.model = model
        self.kind = kind
        self.configs = {kind: config if config is not None else config_for(kind)}   # filter kind -> its config
        if getattr(self.configs[kind], 'kind', None) != kind:
            raise InputError(f'the {kind} filter needs its own configuration, got {type(config).__name__}')
        self.sea = None                 # the sea state (RegularWave, SpectralSea, TabulatedSpectrum, MeasuredResponse)
        self.omega = None               # rad/s: its RAO frequency (the wave's, or the clamped spectral peak)
        self.measured = False           # the filter runs on the measured response alone (no vessel, no sea state)
        self.estimator = None
        self._pending = {}
        self.lost_resets = self.lost_lockouts = self.lost_inflations = 0   # of estimators replaced by a recovery

    @property
    def amplitude(self) -> float | None:
        """m: the wave amplitude of the sea state (a regular wave's, Hs / 2 of a spectral sea), None before one."""
        return None if self.sea is None else wave_amplitude(self.sea)

    @property
    def config(self) -> SpectralFilterConfig | GroupFilterConfig:
        """The configuration of the running filter kind."""
        return self.configs.get(self.kind) or config_for(self.kind)

    # ------------------------------------------------------------------------------------------ inputs
    def set_measured(self, now: float, response: MeasuredResponse,
                     samples: Sequence[tuple[float, float, float]] = ()) -> bool:
        """The data-driven model (issue 23): the spectral filter on a MeasuredResponse, no vessel.

        Before any filter it starts at the first of ``samples`` ((t, roll, yaw) the response was identified on)
        and takes them, so its first forecast has seen the whole window; later the filter switches to the new response,
        keeping its state. Only while no sea state has been given (a sea state takes over for good).

        Parameters
        ----------
        now : float
            The time now, s.
        response : MeasuredResponse
            The measured response.
        samples : sequence of (float, float, float)
            (t s, roll rad, yaw rad) the response was identified on.

        Returns
        -------
        bool
            True when this started the filter.
        """
        if self.estimator is not None and not self.measured:
            return False
        self.sea, self.omega = checked_sea(response), None
        if self.estimator is None:
            self.measured = True
            start = samples[0][0] if samples else now
            self._guard_build(start)
            for t, roll, yaw in samples:
                self.measure(t, roll, yaw)
            return True
        self._pending['sea'] = self.sea
        self._pending['vessel'] = NO_VESSEL
        return False

    def back_to_measured(self, now: float, response: MeasuredResponse) -> None:
        """From the vessel model back to the data-driven one (the vessel file contradicted by the data).

        The spectral filter switches keeping its state; the group filter is rebuilt as the spectral one.

        Parameters
        ----------
        now : float
            The time now, s.
        response : MeasuredResponse
            The measured response.
        """
        self.sea, self.omega, self.measured = checked_sea(response), None, True
        if self.estimator is not None and self.estimator.kind == 'spectral':
            self._pending = {'sea': self.sea, 'vessel': NO_VESSEL}
        else:
            self._guard_build(now)

    def stop_measured(self) -> bool:
        """Stop the data-driven filter (``motion_model`` turned off): no filter until a sea state is told.

        Returns
        -------
        bool
            True when one was running.
        """
        if self.estimator is None or not self.measured:
            return False
        self.estimator, self.sea, self.omega, self.measured, self._pending = None, None, None, False, {}
        return True

    def _guard_build(self, now):
        self.estimator = self.spectral_estimator(None, self.sea, now)

    def spectral_estimator(self, vessel: Vessel | None,
                           sea: RegularWave | SpectralSea | TabulatedSpectrum | MeasuredResponse,
                           now: float) -> Estimator:
        """A new spectral-filter Estimator on ``vessel`` (None: the data-driven model) at ``sea``, started at ``now``.

        With the runner's term selection and spectral configuration: the data-driven filter here, and the model
        arbiter's shadow filters (:mod:`.model_arbiter`).

        Parameters
        ----------
        vessel : rollyaw_ros.core.vessel.Vessel or None
            The model; None: no vessel (a MeasuredResponse ``sea``).
        sea : RegularWave, SpectralSea, TabulatedSpectrum or MeasuredResponse
            The sea state.
        now : float
            The start time, s.

        Returns
        -------
        Estimator
            The filter, not attached to the runner.
        """
        return Estimator(vessel, sea, *self.model[1:], self.configs.get('spectral') or config_for('spectral'), now,
                         kind='spectral')

    def set_sea(self, now: float, sea: RegularWave | SpectralSea | TabulatedSpectrum | None = None,
                vessel: Vessel | None = None) -> bool:
        """A validated sea state; ``vessel`` the model at this sea state. Applied at the next tick.

        The sea (RegularWave, SpectralSea or TabulatedSpectrum); ``vessel`` the model at this sea state (the
        equivalent vessel, :mod:`.sea_model`). True when this starts the filter (or hands the data-driven one
        over to the model: the spectral filter keeps its state, the group filter starts from its prior).

        Parameters
        ----------
        now : float
            The time now, s.
        sea : RegularWave, SpectralSea or TabulatedSpectrum, optional
            The sea state (None: unchanged).
        vessel : rollyaw_ros.core.vessel.Vessel, optional
            The model at it (None: unchanged).

        Returns
        -------
        bool
            True when this started the filter or handed the data-driven one over.
        """
        if self.measured and sea is not None:
            self.measured = False
            self.sea = checked_sea(sea)
            self.model = (vessel if vessel is not None else self.model[0], *self.model[1:])
            self.omega = rao_frequency(self.sea, self.model[0])
            if self.kind == 'spectral':
                self._pending.update(sea=self.sea, vessel=self.model[0])
            else:
                self._rebuild(now)
            return True
        if vessel is not None and vessel is not self.model[0]:
            self.model = (vessel, *self.model[1:])
            self._pending['vessel'] = vessel
        if sea is not None:
            self.sea = checked_sea(sea)
            self.omega = rao_frequency(self.sea, self.model[0])
            self._pending['sea'] = self.sea
        if self.estimator is None and self.sea is not None:
            self._rebuild(now)
            return True
        return False

    def set_model(self, now: float, vessel: Vessel, case: str | None, threshold: float | None) -> None:
        """A new vessel and/or term selection, applied at once (the filter keeps its state).

        Parameters
        ----------
        now : float
            The time now, s.
        vessel : rollyaw_ros.core.vessel.Vessel
            The model.
        case : str or None
            The term-selection case.
        threshold : float or None
            The classification threshold (with ``case`` None).
        """
        self.model = (vessel, case, threshold)
        if self.estimator is not None and not self.measured:
            self._pending.update(vessel=vessel, case=case, threshold=threshold)
            self.tick(now)

    def set_kind(self, now: float, kind: str) -> None:
        """Another filter model ('spectral' or 'group'): it starts from its prior at the current sea state.

        Parameters
        ----------
        now : float
            The time now, s.
        kind : str
            'spectral' or 'group'.
        """
        if kind != self.kind:
            self.kind = kind
            if self.estimator is not None and not self.measured:
                self._rebuild(now)

    def reconfigure(self, config: SpectralFilterConfig | GroupFilterConfig) -> None:
        """New settings of one filter kind (``config.kind``): applied now if a filter of that kind runs (state kept).

        Else kept for when it runs (:meth:`set_kind`; the data-driven filter and :meth:`spectral_estimator` are
        spectral whatever the runner's kind).

        Parameters
        ----------
        config : SpectralFilterConfig or GroupFilterConfig
            The configuration.
        """
        self.configs[config.kind] = config
        if self.estimator is not None and config.kind == self.estimator.kind:
            self._guard(lambda: self.estimator.reconfigure(config), self.estimator.t, 'reconfigure')

    def measure(self, now: float, roll: float, yaw: float) -> bool | None:
        """IMU roll and heading (rad, validated): True accepted, False gated, None not used.

        None: no filter yet, or the update failed and the filter was rebuilt.

        Parameters
        ----------
        now : float
            Sample time, s.
        roll, yaw : float
            ENU roll and heading, rad.

        Returns
        -------
        bool or None
            True accepted, False gated, None not used.
        """
        if self.estimator is None:
            return None
        return self._guard(lambda: self.estimator.measure(now, roll, yaw), now, 'imu update')

    # ------------------------------------------------------------------------------------------ ticks
    def tick(self, now: float) -> None:
        """Apply pending changes, predict to ``now`` (s); the filter is finite afterwards.

        Parameters
        ----------
        now : float
            The time now, s.
        """
        if self.estimator is None:
            return
        self._guard(lambda: self._step(now), now, 'prediction')

    def state(self, now: float) -> FilterState:
        """``Estimator.state()``, finite (rebuilt first if it would not be).

        Parameters
        ----------
        now : float
            The time now, s (of a recovery).

        Returns
        -------
        FilterState
            The filter's state (rad, rad/s; covariances rad^2, rad^2/s^2).
        """
        out = self._guard(self.estimator.state, now, 'state')
        if out is None or not all(np.isfinite(np.asarray(v, dtype=float)).all() for v in out):
            self._recover(now, 'non-finite state output')
            out = self.estimator.state()
        return out

    def forecast(self, now: float, step: float, rows: int) -> tuple[np.ndarray, ...]:
        """``Estimator.forecast`` with finite rows (rebuilt first if they would not be).

        Parameters
        ----------
        now : float
            The time now, s.
        step : float
            Row spacing, s.
        rows : int
            Number of rows.

        Returns
        -------
        tuple of numpy.ndarray
            (roll, roll_var, yaw, yaw_var): rad, rad^2.
        """
        out = self._guard(lambda: self.estimator.forecast(step, rows), now, 'forecast')
        if out is None or not all(np.isfinite(v).all() for v in out):
            self._recover(now, 'non-finite forecast')
            out = self.estimator.forecast(step, rows)
        return out

    def forecast_at(self, now: float, horizons: np.ndarray) -> tuple[np.ndarray, ...]:
        """``Estimator.forecast_at`` (yaw the full heading) with finite values (rebuilt first if they would not be).

        Parameters
        ----------
        now : float
            The time now, s.
        horizons : numpy.ndarray
            Horizons, s.

        Returns
        -------
        tuple of numpy.ndarray
            (roll, roll_var, yaw, yaw_var): rad, rad^2.
        """
        out = self._guard(lambda: self.estimator.forecast_at(horizons), now, 'forecast')
        if out is None or not all(np.isfinite(v).all() for v in out):
            self._recover(now, 'non-finite forecast')
            out = self.estimator.forecast_at(horizons)
        return out

    # ------------------------------------------------------------------------------------------ recovery
    def _step(self, now):
        """Predict to ``now`` on the current model, then switch to the pending one (state kept)."""
        self.estimator.advance(now)
        if self._pending:
            change, self._pending = self._pending, {}
            self.estimator.set_sea(**change)

    def _guard(self, step, now, what):
        try:
            with np.errstate(all='ignore'):
                out = step()
        except Exception as exc:  # noqa: BLE001 - any failure of the numerics is recovered from, and counted
            self._recover(now, f'{what} failed: {type(exc).__name__}: {exc}')
            return None
        if not _finite(self.estimator):
            self._recover(now, f'non-finite state or covariance after {what}')
            return None
        return out

    def _recover(self, now, why):
        self.counters.recovered(why)
        if self.estimator is not None:
            self.lost_resets += self.estimator.resets
            self.lost_lockouts += self.estimator.lockouts
            self.lost_inflations += self.estimator.inflations
        self._rebuild(now)

    def _rebuild(self, now):
        vessel, case, threshold = self.model
        self._pending = {}
        if self.measured:
            self._guard_build(now)
            return
        self.estimator = Estimator(vessel, self.sea, case, threshold, self.config, now, kind=self.kind)

    # ------------------------------------------------------------------------------------------ read-only
    @property
    def filter(self) -> SpectralFilter | GroupFilter:
        """The running filter."""
        return self.estimator.filter

    @property
    def lockout_after(self) -> int:
        """Gated IMU updates in a row that restart the running filter from its prior."""
        return self.estimator.lockout_after

    @property
    def last_nis(self) -> float:
        """The last IMU update's normalized innovation squared, dimensionless."""
        return self.estimator.last_nis

    @property
    def resets(self) -> int:
        """Filter resets, over every estimator of the run."""
        return self.lost_resets + (self.estimator.resets if self.estimator else 0)

    @property
    def inflations(self) -> int:
        """Covariance inflations, over every estimator of the run."""
        return self.lost_inflations + (self.estimator.inflations if self.estimator else 0)

    @property
    def lockouts(self) -> int:
        """Lock-out restarts, over every estimator of the run."""
        return self.lost_lockouts + (self.estimator.lockouts if self.estimator else 0)
