"""The node's model at the current sea state (no ROS): equivalent linear roll damping and, for a spectral
sea, the response statistics, computed off the executor thread.

With quadratic viscous roll damping B44q in the vessel file the RAO depends on the sea state. For each sea
state the node uses :func:`rollyaw_ros.core.damping.equivalent_vessel`: harmonic linearization at
(omega, D) for a regular wave, stochastic linearization for a spectral sea. Its equivalent damping dB44 is
added to B44 for the published RAO, the natural frequencies, the group classification and the resonance
rule (:class:`~.response.ResponseCache` with ``extra_b44``), and the equivalent vessel is the filter's
model. A vessel without B44q has dB44 = 0: every number is the linear table's, unchanged.

Cost and caching (docs/node.md, *Sea state*): the harmonic fixed point takes ~1.5 ms and is done in the
callback, LRU-cached per (omega rounded to 1e-9 rad/s, D rounded to 1e-6 m; the amplitude is evaluated at
its rounded value), so repeated identical inputs cost a dictionary look-up. A spectral sea needs the
stochastic fixed point and :func:`~rollyaw_ros.core.statistics.response_statistics` (~20 ms, more on a busy
machine): :meth:`SeaModel.submit` runs them in one worker thread and :meth:`SeaModel.poll` (the node's
timers) returns the result of the latest submitted sea; a superseded request that has not started is
cancelled, one that runs finishes unused, so a sea state changing at the input rate queues at most one job.
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from ..core.damping import equivalent_vessel
from ..core.seastate import RegularWave
from ..core.statistics import response_statistics
from ..estimation.motion_filter import rao_frequency
from .workers import WORKER_DUTY, ThreadWorker

if TYPE_CHECKING:
    from ..core.damping import Linearization
    from ..core.seastate import SpectralSea, TabulatedSpectrum
    from ..core.vessel import Vessel

AMPLITUDE_DECIMALS = 6      # cache key: D rounded to 1e-6 m (and linearized there)
REST = (0.0, 0.5 * math.pi)  # (speed m/s, relative heading beta rad): a ship at rest, beam-on to the waves
OMEGA_DECIMALS = 9

# The one-row rollyaw/sea_statistics table: names of core.statistics.ResponseStatistics.columns(degrees=False)
SEA_STATISTICS_FIELDS = (
    'hs_m', 'tp_s', 'gamma', 'wave_moment0_m2', 'wave_below_table_fraction', 'wave_above_table_fraction',
    'roll_std_rad', 'roll_rate_std_rad_per_s', 'roll_significant_amplitude_rad', 'roll_tz_s', 'roll_mpm_rad',
    'roll_upcrossing_rate_per_s', 'roll_exceedance_probability', 'roll_exceedance_probability_one_side',
    'yaw_std_rad', 'yaw_significant_amplitude_rad', 'yaw_tz_s', 'yaw_mpm_rad', 'duration_s', 'angle_rad',
    'B44_eq_kg_m2_per_s', 'linearization_iterations', 'linearization_converged')


@dataclass(frozen=True)
class SeaResult:
    """The model at one sea state (SI).

    Attributes
    ----------
    sea : RegularWave, SpectralSea or TabulatedSpectrum
        The sea state.
    omega : float
        Where the RAO is evaluated, rad/s (the wave's, or the spectral peak clamped to the table).
    vessel : rollyaw_ros.core.vessel.Vessel
        The equivalent vessel (the filter's model).
    b44_eq : float
        Equivalent linear roll damping, kg m^2/s.
    linearization : rollyaw_ros.core.damping.Linearization
        The core's record of the linearization.
    statistics : dict or None
        {field: value} in the order of :data:`SEA_STATISTICS_FIELDS`, units as the names say (spectral seas
        only, else None).
    underway : tuple or None
        (speed m/s, relative heading beta rad) the statistics were computed at (``REST``: at rest, beam seas).
    """

    sea: RegularWave | SpectralSea | TabulatedSpectrum
    omega: float
    vessel: Vessel
    b44_eq: float
    linearization: Linearization
    statistics: dict | None = None
    underway: tuple | None = None

    @property
    def spectral(self) -> bool:
        """True for a spectral sea (statistics computed)."""
        return self.statistics is not None


def peak_in_table(sea: SpectralSea | TabulatedSpectrum, vessel: Vessel) -> float:
    """The spectral peak 2 pi / Tp clamped to the vessel's table (rad/s).

    Where the node evaluates the RAO of a spectral sea (the filters' own rule,
    :func:`rollyaw_ros.estimation.motion_filter.rao_frequency`).

    Parameters
    ----------
    sea : SpectralSea or TabulatedSpectrum
        The sea state.
    vessel : rollyaw_ros.core.vessel.Vessel
        The model.

    Returns
    -------
    float
        The frequency, rad/s.
    """
    return rao_frequency(sea, vessel)


def spectral_result(vessel: Vessel, sea: SpectralSea | TabulatedSpectrum, duration: float, angle: float,
                    underway: tuple[float, float] = REST) -> SeaResult:
    """:class:`SeaResult` of a spectral sea (the heavy part: stochastic linearization and statistics).

    The statistics at ``underway`` = (speed m/s, relative heading beta rad): at the encounter frequency; at
    rest in beam seas exactly the statistics without them. The equivalent vessel (the filter's model) is the
    one at rest.

    Parameters
    ----------
    vessel : rollyaw_ros.core.vessel.Vessel
        The vessel file's model.
    sea : SpectralSea or TabulatedSpectrum
        The sea state.
    duration : float
        Duration of the exceedance probability, s.
    angle : float
        Roll angle of the exceedance probability, rad (<= 0: none).
    underway : tuple of float
        (speed m/s, relative heading beta rad).

    Returns
    -------
    SeaResult
        With statistics.
    """
    eq, info = equivalent_vessel(vessel, sea)
    if sea.m0 > 0:
        speed, beta = underway
        stats = response_statistics(vessel, sea, duration=duration, angle=angle if angle > 0 else None,
                                    **({} if underway == REST else {'speed': speed, 'heading': beta})
                                    ).columns(degrees=False)
        row = {name: float(stats[name]) for name in SEA_STATISTICS_FIELDS}
    else:                       # calm: no roll, no exceedance; periods undefined
        row = dict.fromkeys(SEA_STATISTICS_FIELDS, 0.0)
        for name in ('roll_tz_s', 'roll_mpm_rad', 'yaw_tz_s', 'yaw_mpm_rad'):
            row[name] = math.nan
        row.update(hs_m=sea.hs, tp_s=sea.tp, gamma=float(getattr(sea, 'gamma', math.nan)), duration_s=duration,
                   angle_rad=angle, linearization_converged=1.0)
    return SeaResult(sea=sea, omega=peak_in_table(sea, vessel), vessel=eq, b44_eq=info.B44_eq,
                     linearization=info, statistics=row, underway=tuple(underway))


class SeaModel:
    """Equivalent damping and statistics per sea state for one vessel.

    Parameters
    ----------
    vessel : rollyaw_ros.core.vessel.Vessel
        The model.
    duration : float
        Duration of the exceedance probability, s.
    angle : float
        Roll angle of the exceedance probability, rad.
    worker : callable
        (thread name, duty=) -> the worker that runs the spectral results (:mod:`.workers`; duty
        :data:`~.workers.WORKER_DUTY`).
    """

    def __init__(self, vessel: Vessel, duration: float, angle: float,
                 worker: Callable[..., ThreadWorker] = ThreadWorker) -> None:
        self.vessel, self.duration, self.angle = vessel, float(duration), float(angle)
        self._regular = lru_cache(maxsize=256)(self._harmonic)
        self._worker = worker('rollyaw_sea', duty=WORKER_DUTY)   # a flood of seas: app/workers.py
        self.computed = 0           # spectral results computed (for the model status)
        self.last_error = ''

    def regular(self, wave: RegularWave) -> SeaResult:
        """:class:`SeaResult` of a :class:`RegularWave` (cached; fast when repeated).

        Parameters
        ----------
        wave : RegularWave
            The wave (omega rad/s rounded to 1e-9, amplitude m rounded to 1e-6).

        Returns
        -------
        SeaResult
            Without statistics.
        """
        return self._regular(round(wave.omega, OMEGA_DECIMALS), round(wave.amplitude, AMPLITUDE_DECIMALS))

    def _harmonic(self, omega, amplitude):
        wave = RegularWave(omega, amplitude)
        eq, info = equivalent_vessel(self.vessel, wave)
        return SeaResult(sea=wave, omega=omega, vessel=eq, b44_eq=info.B44_eq, linearization=info)

    def submit(self, sea: SpectralSea | TabulatedSpectrum, underway: tuple[float, float] = REST) -> None:
        """Start the spectral result of ``sea`` at ``underway`` (speed m/s, beta rad) in the worker thread.

        It replaces any earlier request.

        Parameters
        ----------
        sea : SpectralSea or TabulatedSpectrum
            The sea state.
        underway : tuple of float
            (speed m/s, relative heading beta rad).
        """
        self._worker.submit(sea, spectral_result, self.vessel, sea, self.duration, self.angle, underway)

    def busy(self) -> bool:
        """A spectral result was submitted and not taken yet."""
        return self._worker.pending()

    def working(self) -> bool:
        """A spectral result is still being computed."""
        return self._worker.running()

    def poll(self) -> SeaResult | None:
        """The finished :class:`SeaResult` of the latest submitted sea, once (None while it runs or if none).

        A failure is kept in :attr:`last_error` (bounded) and gives None.
        """
        return self._worker.collect(self, lambda sea: sea.describe())

    def wait(self, timeout: float) -> bool:
        """Wait up to ``timeout`` s for the running job (offline replay); True when it is done.

        Parameters
        ----------
        timeout : float
            Longest wait, s.

        Returns
        -------
        bool
            True when done.
        """
        return self._worker.wait(timeout)

    def shutdown(self) -> None:
        """Stop the worker thread."""
        self._worker.shutdown()


def statistics_row(result: SeaResult) -> np.ndarray:
    """The statistics of a spectral :class:`SeaResult` as a float64 row of :data:`SEA_STATISTICS_FIELDS`.

    Parameters
    ----------
    result : SeaResult
        A spectral result.

    Returns
    -------
    numpy.ndarray
        Shape (len(SEA_STATISTICS_FIELDS),), units as the names say.
    """
    return np.array([result.statistics[name] for name in SEA_STATISTICS_FIELDS], dtype=float)
