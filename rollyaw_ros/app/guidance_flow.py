"""The master's guidance in the application core (issue 24; docs/underway.md, docs/node.md *Guidance*): the
IMO MSC.1/Circ.1228 polar table for the current spectral sea (:func:`rollyaw_ros.guidance.polar.polar_table`,
computed in a worker, re-done when the sea or the model changes and at most every ``guidance_period`` s), and
the guidance status at the present speed and encounter angle: which hazards hold and the nearest course or
speed change that clears them (:func:`rollyaw_ros.guidance.polar.nearest_clearing_change`).
"""
from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.encounter import KNOT
from ..core.seastate import RegularWave
from ..guidance import circ1228
from ..guidance.polar import COLUMNS, nearest_clearing_change, polar_table
from .levels import OK, STALE, WARN
from .status import Status

if TYPE_CHECKING:
    from ..core.seastate import MeasuredResponse, SpectralSea, TabulatedSpectrum
    from ..core.vessel import Vessel
    from .workers import ThreadWorker

GUIDANCE_FIELDS = COLUMNS


def speed_grid(p: Mapping[str, Any]) -> np.ndarray:
    """The table's speeds (kn) of a parameter set (``guidance_max_speed``, ``guidance_speed_step``: m/s).

    Parameters
    ----------
    p : mapping
        The node's parameters (``guidance_max_speed``, ``guidance_speed_step``, m/s).

    Returns
    -------
    numpy.ndarray
        Speeds from 0 to the highest, kn, rounded to 1e-6.
    """
    top, step = p['guidance_max_speed'] / KNOT, p['guidance_speed_step'] / KNOT
    return np.round(np.arange(0.0, top + 0.5 * step, step), 6)


def angle_grid(p: Mapping[str, Any]) -> np.ndarray:
    """The table's encounter angles (deg) of a parameter set (``guidance_angle_step``: rad), 0 to < 360.

    Parameters
    ----------
    p : mapping
        The node's parameters (``guidance_angle_step``, rad).

    Returns
    -------
    numpy.ndarray
        Encounter angles, deg, rounded to 1e-6.
    """
    step = math.degrees(p['guidance_angle_step'])
    return np.round(np.arange(0.0, 360.0 - 0.5 * step, step), 6)


TABLE_PARAMETERS = frozenset({'guidance_max_speed', 'guidance_speed_step', 'guidance_angle_step',
                              'exceedance_duration', 'roll_limit_angle'})   # what a table is computed with


def _table(vessel, sea, p, checkpoint):
    return polar_table(vessel, sea, 0.0, speed_grid(p), angle_grid(p), duration=p['exceedance_duration'],
                       roll_limit_deg=math.degrees(p['roll_limit_angle']), progress=checkpoint)


class GuidanceFlow:
    """The polar table of the current spectral sea and the guidance at the present speed and heading.

    Parameters
    ----------
    p : mapping
        The node's parameters (``guidance_*``, ``exceedance_duration`` s, ``roll_limit_angle`` rad); read at
        every call, so a change applies at the next table.
    worker : callable
        Thread name -> the worker the tables are computed in (:class:`~.workers.ThreadWorker` or
        :class:`~.workers.InlineWorker`).
    """

    def __init__(self, p: Mapping[str, Any], worker: Callable[[str], ThreadWorker]) -> None:
        self.p = p
        self._worker = worker('rollyaw_guidance')
        self.table = None             # the PolarTable of ``self.key`` (None before the first)
        self.key = None               # (sea, vessel) of the table
        self._requested = None        # (sea, vessel) submitted
        self._next = -math.inf        # s: the earliest time of the next table
        self.computed = 0
        self.last_error = ''

    def update(self, t: float, sea: RegularWave | SpectralSea | TabulatedSpectrum | MeasuredResponse | None,
               vessel: Vessel) -> bool:
        """At a tick: submit the table of a changed sea or model when the period allows; take a finished one.

        The table of ``sea`` (the sea in use; guidance needs a spectral one) and the model ``vessel`` is
        submitted when it changed and the period allows; a finished table is taken. True when a new table was
        taken.

        Parameters
        ----------
        t : float
            The time now, s.
        sea : RegularWave, SpectralSea, TabulatedSpectrum, MeasuredResponse or None
            The sea state in use (no table for a regular wave or None).
        vessel : rollyaw_ros.core.vessel.Vessel
            The model in use.

        Returns
        -------
        bool
            True when a new table was taken.
        """
        p = self.p
        new = None
        if self._worker.pending() and not self._worker.running():
            new = self._worker.collect(self, lambda key: f'guidance table of {key[0].describe()}')
        if new is not None:
            self.table, self.key = new, self._requested
        key = None if sea is None or isinstance(sea, RegularWave) or p['guidance_period'] <= 0 else (sea, vessel)
        if key is not None and key != self._requested and t >= self._next and not self._worker.running():
            self._requested, self._next = key, t + p['guidance_period']
            self._worker.submit(key, _table, vessel, sea, dict(p), self._worker.checkpoint)   # stops at shutdown
        return new is not None

    def invalidate(self) -> None:
        """Compute a new table at the next update: a parameter of :data:`TABLE_PARAMETERS` changed.

        Without waiting for ``guidance_period``; the old table is published until the new one is there.
        """
        self._requested, self._next = None, -math.inf

    def rows(self, wave_direction_deg: float) -> np.ndarray:
        """The table as a float64 array (cells x :data:`GUIDANCE_FIELDS`), with the compass course of each cell.

        ``course_deg`` is the compass course of each cell for waves from ``wave_direction_deg`` (compass; NaN
        when unknown).

        Parameters
        ----------
        wave_direction_deg : float
            Compass direction the waves come from, deg (NaN: unknown).

        Returns
        -------
        numpy.ndarray
            Shape (cells, len(GUIDANCE_FIELDS)), in the units the field names say.
        """
        cols = dict(self.table.columns)
        cols['course_deg'] = np.mod(wave_direction_deg - np.asarray(cols['encounter_angle_deg'], dtype=float),
                                    360.0)
        return np.stack([np.asarray(cols[name], dtype=float) for name in GUIDANCE_FIELDS], axis=1)

    def status(self, speed: float, alpha: float,
               sea_in_use: RegularWave | SpectralSea | TabulatedSpectrum | MeasuredResponse | None,
               wave_direction_known: bool) -> Status:
        """The guidance :class:`~.status.Status` at ``speed`` (m/s) and encounter angle ``alpha`` (rad).

        Parameters
        ----------
        speed : float
            Speed through the water, m/s.
        alpha : float
            Circ.1228 encounter angle, rad (0 head seas).
        sea_in_use : RegularWave, SpectralSea, TabulatedSpectrum, MeasuredResponse or None
            The sea state in use.
        wave_direction_known : bool
            Whether wave/direction has been received.

        Returns
        -------
        Status
            STALE without a table of this sea, WARN with a Circ.1228 hazard (and the nearest clearing change),
            else OK; values in kn, deg, s.
        """
        p = self.p
        values = (('guidance_period_s', p['guidance_period']),)
        if p['guidance_period'] <= 0:
            return Status(STALE, 'guidance off (guidance_period 0)', values)
        if sea_in_use is None or isinstance(sea_in_use, RegularWave):
            return Status(STALE, 'no guidance: it needs a spectral sea state (Hs and Tp, or a spectrum)', values)
        if not wave_direction_known:
            return Status(STALE, 'no guidance: it needs wave/direction (where the waves come from)', values)
        if self.table is None or self.key is None or self.key[0] != sea_in_use:
            text = self.last_error or 'the polar table of this sea is being computed'
            return Status(STALE, f'no guidance yet: {text}', values)
        kn, deg = max(speed, 0.0) / KNOT, math.degrees(alpha)
        cols = self.table.columns
        here = int(np.argmin(np.abs(cols['speed_kn'] - kn) * 10.0 + np.abs((cols['encounter_angle_deg'] - deg
                                                                             + 180.0) % 360.0 - 180.0)))
        hazards = [h for h in circ1228.HAZARDS if cols[h][here]]
        new_speed, new_angle, why = nearest_clearing_change(self.table, kn, deg)
        values += (('speed_kn', kn), ('encounter_angle_deg', deg),
                   ('encounter_period_s', float(cols['encounter_period_s'][here])),
                   ('roll_period_s', float(self.table.meta['roll_period_s'])),
                   ('roll_significant_amplitude_deg', float(cols['roll_significant_amplitude_deg'][here])),
                   ('roll_exceedance_probability', float(cols['roll_exceedance_probability'][here])),
                   *((h, bool(cols[h][here])) for h in circ1228.HAZARDS),
                   ('clearing_speed_kn', new_speed), ('clearing_encounter_angle_deg', new_angle),
                   ('clearing_course_change_deg', _turn(deg, new_angle)))
        if hazards:
            return Status(WARN, f'Circ.1228 {", ".join(hazards)}: {why}', values)
        return Status(OK, f'no Circ.1228 hazard at {kn:.1f} kn, encounter angle {deg:.0f} deg', values)

    def busy(self) -> bool:
        """True while a table is being computed."""
        return self._worker.running()

    def shutdown(self) -> None:
        """Stop the worker (a table being computed is abandoned)."""
        self._worker.shutdown()


def _turn(alpha_now, alpha_new):
    """The course change (compass deg, positive clockwise: to starboard) from the present encounter angle to the
    new one: course = chi - alpha, so -(new - now), wrapped to (-180, 180].
    """
    if not math.isfinite(alpha_new):
        return math.nan
    return -(((alpha_new - alpha_now) + 180.0) % 360.0 - 180.0)
