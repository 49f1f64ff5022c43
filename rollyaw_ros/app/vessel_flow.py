"""The ship model the node runs: the vessel file in use, a new one loading behind it, its self-calibration.

:class:`VesselFlow` holds the vessel file's vessel and the parameter value it came from, a new ``vessel``
parameter's file while it is parsed in the loader thread (:mod:`.vessel_loader`), the self-calibration held
from the IMU estimates (:mod:`.self_calibration`: the rule), and the *model vessel* they make -- the file's, or
its calibration -- with its :class:`~.response.ResponseCache` (RAO, natural frequencies, groups per wave
frequency). It takes no decision about the filter or the sea state: :class:`~.rollyaw_core.RollYawCore` asks it,
applies what changed to them, and publishes and logs what it returns.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from . import parameters as P
from .response import ResponseCache
from .self_calibration import evidence, replaces
from .vessel_loader import SYNC_WAIT_S, VesselLoader

if TYPE_CHECKING:
    import numpy as np

    from ..core.vessel import Vessel
    from ..identification.result import SeaStateEstimate
    from .self_calibration import Calibration
    from .vessel_loader import Job


def out_of_table(vessel: Vessel, omega: float | None) -> str | None:
    """Why ``vessel`` cannot take over at the wave frequency ``omega`` (rad/s; None: none yet), or None.

    Parameters
    ----------
    vessel : Vessel
        A newly loaded vessel.
    omega : float or None
        The filter's current wave frequency, rad/s.

    Returns
    -------
    str or None
        The reason, None when it can.
    """
    if omega is None or bool(vessel.in_range(omega)):
        return None
    lo, hi = vessel.omega_range
    return (f'vessel: the current wave frequency {omega:g} rad/s is outside the table of {vessel.name} '
            f'[{lo:g}, {hi:g}] rad/s')


class VesselFlow:
    """The vessel file's ``vessel`` (from the parameter value in ``values``) and the model made of it.

    Parameters
    ----------
    values : mapping
        The node's parameters (``vessel``, ``case``, ``threshold``, ``self_calibration``,
        ``calibration_gm_sigma``, ``calibration_max_change``), read at each call.
    vessel : Vessel
        The vessel file's vessel.

    Attributes
    ----------
    vessel : Vessel
        The vessel file's vessel in use.
    value : str
        The ``vessel`` parameter value it came from.
    model : Vessel
        The model vessel in use (:attr:`model_vessel` when :meth:`rebuild` last ran).
    cache : ResponseCache
        The model's responses per wave frequency.
    calibration : Calibration or None
        The self-calibration the model runs on (None: the vessel file as is).
    note : str
        Why the latest IMU estimate did or did not calibrate.
    loading : Job or None
        A vessel file still being parsed.
    load_error : str
        Why the last file loaded behind was refused ('' if none).
    """

    def __init__(self, values: Mapping[str, Any], vessel: Vessel) -> None:
        self.values = values
        self.vessel, self.value = vessel, values['vessel']
        self.model = vessel
        self.cache = ResponseCache(vessel, *P.case_and_threshold(values))
        self.calibration: Calibration | None = None
        self.note = 'no IMU estimate yet'
        self.loader = VesselLoader()
        self.loading: Job | None = None
        self.load_error = ''
        self._pending = None          # loaded by check(), taken by take_pending()

    @property
    def model_vessel(self) -> Vessel:
        """The vessel the model runs on: the vessel file's, or its self-calibration."""
        return self.calibration.vessel(self.vessel) if self.calibration is not None else self.vessel

    def rebuild(self) -> None:
        """The model vessel and its response cache made again (a new file, calibration, case or threshold)."""
        self.model = self.model_vessel
        self.cache = ResponseCache(self.model, *P.case_and_threshold(self.values))

    # ------------------------------------------------------------------------------------------ a new file
    def check(self, merged: Mapping[str, Any], changes: Mapping[str, Any], omega: float | None,
              refused: bool = False) -> str | None:
        """Start loading the file a parameter change names; the reason it is refused now, or None.

        A file parsed within SYNC_WAIT_S is checked now (and kept for :meth:`take_pending`); a slower one goes
        on loading (:attr:`loading`, finished by :meth:`poll`). Setting the parameter back to the file in use,
        or a change refused for another reason, cancels a load under way.

        Parameters
        ----------
        merged : mapping
            The whole new parameter set.
        changes : mapping
            The changed parameters.
        omega : float or None
            The filter's current wave frequency, rad/s.
        refused : bool
            The change is refused already (nothing is loaded).

        Returns
        -------
        str or None
            Why the new file is refused, None when it is not (yet).
        """
        self._pending = None
        if 'vessel' not in changes:
            return None
        if refused or merged['vessel'] == self.value:
            self.loading = None                  # a load under way is moot
            return None
        job = self.loader.submit(merged['vessel'], merged['vessel_max_bytes'],
                                 P.vessel_dirs_rule(merged['vessel_dirs']))
        if not job.wait(SYNC_WAIT_S):
            self.loading = job
            return None
        self.loading = None
        vessel, error = job.result()
        error = error or out_of_table(vessel, omega)
        if error is None:
            self._pending = vessel
        return error

    def take_pending(self) -> np.ndarray | None:
        """Switch to the file :meth:`check` loaded, if any; returns the calibration row to publish (or None).

        Returns
        -------
        numpy.ndarray or None
            The dropped calibration's row (inactive), when one was held; call :meth:`rebuild` after a switch.
        """
        vessel, self._pending = self._pending, None
        if vessel is None:
            return None
        return self._switch(vessel, self.values['vessel'])

    @property
    def switching(self) -> bool:
        """A file :meth:`check` loaded waits for :meth:`take_pending`."""
        return self._pending is not None

    def poll(self, omega: float | None) -> tuple[bool, np.ndarray | None, str]:
        """Finish a file loaded behind.

        Parameters
        ----------
        omega : float or None
            The filter's current wave frequency, rad/s.

        Returns
        -------
        tuple
            (switched, the dropped calibration's row or None, the error: '' if none). On an error the
            ``vessel`` parameter is to be set back to :attr:`value`.
        """
        job = self.loading
        if job is None or not job.done():
            return False, None, ''
        self.loading = None
        vessel, error = job.result()
        error = error or out_of_table(vessel, omega)
        self.load_error = error or ''
        if error:
            return False, None, error
        return True, self._switch(vessel, job.value), ''

    def _switch(self, vessel, value):
        self.vessel, self.value = vessel, value
        return self.reset_calibration('reset: a new vessel file')

    # ------------------------------------------------------------------------------------------ calibration
    def calibrate(self, estimate: SeaStateEstimate) -> Calibration | None:
        """The new self-calibration an IMU estimate gives (held; call :meth:`rebuild`), or None (:attr:`note` why).

        Parameters
        ----------
        estimate : SeaStateEstimate
            A new IMU sea-state estimate.

        Returns
        -------
        Calibration or None
            The new calibration, None when the model stays.
        """
        p = self.values
        if not p['self_calibration']:
            self.note = 'self_calibration is off'
            return None
        new, why = evidence(estimate, self.vessel.gm, self.model.gm, p['calibration_gm_sigma'],
                            p['calibration_max_change'])
        if new is None or not replaces(new, self.calibration):
            self.note = why or 'the held calibration agrees within one sigma'
            return None
        self.calibration, self.note = new, 'applied'
        return new

    def disallowed(self) -> str | None:
        """Why the held calibration is no longer allowed by the parameters, or None (also when none is held)."""
        if self.calibration is None:
            return None
        p = self.values
        held = abs(self.calibration.gm_factor - 1.0)
        if not p['self_calibration']:
            return 'self_calibration is off'
        if held > p['calibration_max_change']:
            return f'the held change {held:.3g} is beyond calibration_max_change'
        return None

    def reset_calibration(self, note: str) -> np.ndarray | None:
        """Drop the held calibration (call :meth:`rebuild`); returns its row, inactive, or None if none was held.

        Parameters
        ----------
        note : str
            The new :attr:`note`.

        Returns
        -------
        numpy.ndarray or None
            The calibration topic's row.
        """
        row = self.calibration.row(active=False)[None] if self.calibration is not None else None
        self.calibration, self.note = None, note
        return row

    def shutdown(self) -> None:
        """Stop the loader thread."""
        self.loader.shutdown()
