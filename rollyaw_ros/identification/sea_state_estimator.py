"""The node's entry point: :class:`SeaStateEstimator` (samples in at the IMU rate, an estimate on demand) and
:func:`estimate_sea_state` (the same on arrays, offline).
"""
from __future__ import annotations

import dataclasses
import math
import threading
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError
from .analyze import GM_METHODS, Options, analyze
from .imu_spectra import SampleBins

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from .result import SeaStateEstimate


class SeaStateEstimator:
    """Sea state, roll natural frequency, damping and GM from the ship's own roll and yaw.

    ``vessel``: a :class:`~rollyaw_ros.core.vessel.Vessel` (its file's GM is the stability reference);
    ``window`` s analysed, ``min_window`` s needed before an estimate is attempted, ``gm_tolerance`` the
    fractional GM change the verdict judges (:mod:`~rollyaw_ros.identification.stability`); the rest are the
    :class:`~rollyaw_ros.identification.analyze.Options` (``gm_sigmas`` 2, ``segment`` 256 s Welch segments,
    ``rate_hz`` 2 Hz bins, ``gamma`` None = fitted, ``use_yaw`` True, ...).

    :meth:`add` is O(1) (a bin mean at ``rate_hz``, yaw unwrapped) and takes a lock for microseconds; it can be
    called from the IMU callback while :meth:`estimate` runs in a worker thread: :meth:`estimate` copies the
    window under the lock and computes outside it. Its cost (2 shared cores, 1200 s window at 2 Hz): 0.3-0.7 s
    (Welch, about 10 to 20 likelihood starts, three L-BFGS-B fits of 4-5 parameters on 30-40 bins x 2
    channels, a sandwich covariance, one stochastic linearization and the transfer fit's bands; 1.8 x less than
    before issue 22's speed-ups, the same estimates); memory: the window's bins (~2400 x 3
    floats), independent of the IMU rate.

    Parameters
    ----------
    vessel : Vessel
        The ship; its file's GM is the stability reference.
    window : float
        Length of the analysed window, s.
    min_window : float
        Span of IMU data needed before an estimate is attempted, s.
    gm_tolerance : float
        Fractional GM change the verdict judges, in (0, 1).
    **options
        The other fields of :class:`~rollyaw_ros.identification.analyze.Options`, SI.

    Raises
    ------
    InputError
        When an option is out of its range (through ``_check``).
    """

    def __init__(self, vessel: Vessel, window: float = 1200.0, min_window: float = 300.0,
                 gm_tolerance: float = 0.10, **options: float | bool | str | None) -> None:
        opt = Options(window=float(window), min_window=float(min_window), gm_tolerance=float(gm_tolerance),
                      **options)
        _check(opt)
        self.vessel, self.options = vessel, opt
        self._lock = threading.Lock()
        self._bins = SampleBins(opt.rate_hz, opt.window + 2.0 / opt.rate_hz)

    def add(self, t: float, roll: float, yaw: float) -> bool:
        """One IMU sample: time ``t`` s, ``roll`` rad, ``yaw`` rad (ENU heading, any wrap; NaN: missing).

        Parameters
        ----------
        t : float
            Sample time, s.
        roll : float
            Roll, rad; NaN: missing.
        yaw : float
            ENU heading, rad, any wrap; NaN: missing.

        Returns
        -------
        bool
            False when refused (not finite time, or older than the newest bin).
        """
        with self._lock:
            return self._bins.add(float(t), float(roll), float(yaw))

    def reset(self) -> None:
        """Forget every sample (e.g. after a jump in time)."""
        with self._lock:
            self._bins.clear()

    def estimate(self, now: float | None = None) -> SeaStateEstimate:
        """The :class:`~rollyaw_ros.identification.result.SeaStateEstimate` of the window ending at ``now`` s.

        Parameters
        ----------
        now : float or None
            End of the window, s; None: the newest sample.

        Returns
        -------
        SeaStateEstimate
            The estimate (``valid`` False with its reason when the window cannot give one).
        """
        with self._lock:
            t, roll, yaw, count = self._bins.occupied()
        if now is None:
            now = float(t[-1]) if t.size else 0.0
        return analyze(self.vessel, t, roll, yaw, float(now), self.options, count)


def _check(opt):
    for name in ('window', 'min_window', 'segment', 'rate_hz', 'gm_sigmas'):
        v = getattr(opt, name)
        if not (math.isfinite(v) and v > 0):
            raise InputError(f'{name} must be a finite number > 0, got {v!r}')
    if not (0 < opt.gm_tolerance < 1):
        raise InputError(f'gm_tolerance must be in (0, 1), got {opt.gm_tolerance!r}')
    if opt.min_window > opt.window:
        raise InputError(f'min_window {opt.min_window:g} s must not exceed window {opt.window:g} s')
    if opt.gm_method not in GM_METHODS:
        raise InputError(f"gm_method must be one of {', '.join(GM_METHODS)}, got {opt.gm_method!r}")
    if opt.gamma is not None and not (1.0 <= opt.gamma <= 7.0):
        raise InputError(f'gamma must be None (fitted) or in [1, 7], got {opt.gamma!r}')


def estimate_sea_state(vessel: Vessel, t: ArrayLike, roll: ArrayLike, yaw: ArrayLike | None = None,
                       now: float | None = None, **options: float | bool | str | None) -> SeaStateEstimate:
    """Offline: the estimate of the last ``window`` s of arrays of IMU samples.

    Arrays ``t`` (s, increasing), ``roll`` (rad), ``yaw`` (rad, optional); keyword options as
    :class:`SeaStateEstimator`.

    Parameters
    ----------
    vessel : Vessel
        The ship.
    t : array_like
        Sample times, s, increasing, shape (N,).
    roll : array_like
        Roll, rad, shape (N,); NaN: missing.
    yaw : array_like or None
        ENU heading, rad, shape (N,); None: no yaw.
    now : float or None
        End of the window, s; None: the newest sample.
    **options
        Keyword options of :class:`SeaStateEstimator` (``window`` s, ``min_window`` s, ...).

    Returns
    -------
    SeaStateEstimate
        The estimate of the window.

    Raises
    ------
    InputError
        When t, roll and yaw are not 1-D arrays of one length, or an option is out of its range.
    """
    est = SeaStateEstimator(vessel, **options)
    t = np.asarray(t, dtype=float)
    roll = np.asarray(roll, dtype=float)
    yaw = np.full(t.shape, np.nan) if yaw is None else np.asarray(yaw, dtype=float)
    if not (t.shape == roll.shape == yaw.shape and t.ndim == 1):
        raise InputError('t, roll and yaw must be 1-D arrays of one length')
    for row in zip(t.tolist(), roll.tolist(), yaw.tolist()):
        est.add(*row)
    return est.estimate(now)


def without_spectra(estimate: SeaStateEstimate) -> SeaStateEstimate:
    """The estimate without its plot arrays (smaller to keep).

    Parameters
    ----------
    estimate : SeaStateEstimate
        An estimate.

    Returns
    -------
    SeaStateEstimate
        A copy with ``spectra`` None.
    """
    return dataclasses.replace(estimate, spectra=None)
