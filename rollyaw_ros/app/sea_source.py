"""Where the node's sea state comes from (no ROS): the ``wave/*`` topics or the IMU estimate (issue 13).

``sea_state_source`` (docs/node.md, *Sea state from the IMU*):

* ``topics``: the ``wave/*`` topics only (:class:`~.sea_inputs.SeaInputs`, as before); the IMU is still
  analysed (the stability check and rollyaw/sea_state_estimate) but its estimate never drives the filter;
* ``imu``: the estimate only; ``wave/*`` messages are checked and counted but not used;
* ``auto``: the topics while they are fresh (a complete pair, or wave/spectrum, inside their ``*_timeout``,
  under ``sea_mode``), else the estimate.

The estimate goes into the node as a JONSWAP sea through :meth:`SeaInputs.set_spectral
<rollyaw_ros.app.sea_inputs.SeaInputs.set_spectral>` (Hs, Tp and the fitted gamma) at every sea update
(IMU-driven timer ticks and callbacks) while the estimate is in use, so the spectral pair stays fresh; the
spectral rules then apply unchanged (equivalent damping, statistics, the exceedance rule, the filter).

* **Before the first valid estimate**: ``imu`` has no sea state (no filter, resonance and model statuses
  STALE, exactly as a node that has not heard its wave topics); ``auto`` keeps the last sea the topics gave
  (if any: judged on the last good values, as with stale topics) until the first valid estimate.
* **An estimate that turns invalid** (``valid`` false, fitted from the roll alone without a heading, Hs / Tp
  failing the node's own checks of ``wave/significant_height`` and ``wave/peak_period``, or a sea steeper than
  any sea, Hs over the peak wavelength above :data:`MAX_STEEPNESS`: read through a vessel file that is not this
  ship) never replaces a valid one: the last valid estimate
  stays in use (the sea changes over hours; the window it describes is at most ``sea_window`` old) and the
  diagnostics say so, with the current reason and the held estimate's age. Once that age exceeds
  ``sea_window`` the held estimate is reported stale (the sea is judged on the last good values, as with
  stale topics); nothing else changes, since a stale sea state is still the best the node has.
* **Topics coming back** in ``auto``: their messages go to SeaInputs at once (the pair rule applies: the
  estimate's Hs/Tp are the applied pair until the topics' pair replaces them) and the estimate stops being
  fed; the ``gamma`` parameter applies again to the topics' Hs/Tp.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING

from .sea_inputs import check_peak_period, check_significant_height

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from ..identification import SeaStateEstimate
    from .sea_inputs import SeaInputs

SEA_STATE_SOURCES = ('topics', 'imu', 'auto')
MAX_STEEPNESS = 0.1     # an estimated sea's Hs over its peak wavelength g Tp^2 / (2 pi): 1.5 x DNV-RP-C205's 1/15
TOPIC_PAIRS = (('frequency', 'amplitude'), ('significant_height', 'peak_period'), ('spectrum',))
IMU_SOURCE = 'imu'


def usable(estimate: SeaStateEstimate | None,
           vessel: Vessel) -> tuple[float | None, float | None, float | None, str | None]:
    """(hs, tp, gamma, None) of a valid estimate the node can run on, else (None, None, None, reason).

    Parameters
    ----------
    estimate : SeaStateEstimate or None
        The IMU estimate.
    vessel : rollyaw_ros.core.vessel.Vessel
        The model (the Tp check's table range).

    Returns
    -------
    tuple
        (Hs m, Tp s, gamma or None, None), or (None, None, None, reason).
    """
    if estimate is None:
        return None, None, None, 'no estimate yet'
    if not estimate.valid:
        return None, None, None, estimate.reason or 'not valid'
    if estimate.from_roll_alone:
        return None, None, None, ('from the roll alone (no heading): its spectrum trades the sea against the ship, '
                                  'so it is reported, not run on')
    hs, bad = check_significant_height(estimate.hs_m, 'estimated Hs')
    if bad is None:
        tp, bad = check_peak_period(estimate.tp_s, vessel, 'estimated Tp')
    if bad is not None:
        return None, None, None, bad[1]
    steepness = 2.0 * math.pi * hs / (vessel.g * tp * tp)
    if steepness > MAX_STEEPNESS:
        return None, None, None, (f'estimated Hs {hs:.3g} m at Tp {tp:.3g} s is steeper than any sea (Hs over the '
                                  f'peak wavelength {steepness:.2f} > {MAX_STEEPNESS:g}): the vessel file does not '
                                  "describe this ship's response")
    gamma = float(estimate.gamma) if math.isfinite(estimate.gamma) else None
    return hs, tp, gamma, None


class SeaSource:
    """The ``sea_state_source`` rule (module docstring).

    ``timeouts`` {wave input name: s}; ``sea_mode`` of :class:`~.sea_inputs.SeaInputs`; ``gamma`` the
    parameter (for the topics' Hs/Tp); ``hold`` s (sea_window) after which a held estimate is reported stale.

    Parameters
    ----------
    source : str
        One of :data:`SEA_STATE_SOURCES`.
    timeouts : mapping, optional
        {wave input name: timeout s}.
    sea_mode : str
        The ``sea_mode`` parameter.
    gamma : float
        The ``gamma`` parameter, dimensionless.
    hold : float
        Age after which a held estimate is stale, s.
    """

    def __init__(self, source: str = 'topics', timeouts: Mapping[str, float] | None = None, sea_mode: str = 'auto',
                 gamma: float = 3.3, hold: float = 1200.0) -> None:
        self.source, self.sea_mode, self.gamma, self.hold = source, sea_mode, float(gamma), float(hold)
        self.timeouts = dict(timeouts or {})
        self.topic_last = {}          # wave input name -> time (s) of its last accepted topic message
        self.latest = None            # the latest SeaStateEstimate (valid or not)
        self.held = None              # (hs, tp, gamma, estimate) of the latest usable estimate
        self.latest_reason = 'no estimate yet'
        self.feeding = False          # the estimate was fed into SeaInputs at the last update

    def configure(self, source: str | None = None, timeouts: Mapping[str, float] | None = None,
                  sea_mode: str | None = None, gamma: float | None = None, hold: float | None = None) -> None:
        """Change the rule's settings (None: unchanged).

        Parameters
        ----------
        source : str, optional
            One of :data:`SEA_STATE_SOURCES`.
        timeouts : mapping, optional
            {wave input name: timeout s}, merged.
        sea_mode : str, optional
            The ``sea_mode`` parameter.
        gamma : float, optional
            The ``gamma`` parameter.
        hold : float, optional
            s.
        """
        if source is not None:
            self.source = source
        if timeouts:
            self.timeouts.update(timeouts)
        if sea_mode is not None:
            self.sea_mode = sea_mode
        if gamma is not None:
            self.gamma = float(gamma)
        if hold is not None:
            self.hold = float(hold)

    # ------------------------------------------------------------------------------------------ inputs
    def takes_topics(self) -> bool:
        """True when wave/* messages go to SeaInputs (not in ``imu``)."""
        return self.source != IMU_SOURCE

    def seen(self, name: str, t: float) -> None:
        """A validated wave/* message ``name`` at ``t`` s (called whatever the source).

        Parameters
        ----------
        name : str
            The wave input.
        t : float
            Receive time, s.
        """
        self.topic_last[name] = t

    def offer(self, estimate: SeaStateEstimate, vessel: Vessel) -> bool:
        """A new :class:`~rollyaw_ros.identification.SeaStateEstimate`; True when it is usable (held).

        Parameters
        ----------
        estimate : SeaStateEstimate
            The estimate.
        vessel : rollyaw_ros.core.vessel.Vessel
            The model (:func:`usable`).

        Returns
        -------
        bool
            True when held.
        """
        self.latest = estimate
        hs, tp, gamma, why = usable(estimate, vessel)
        self.latest_reason = why or ''
        if why is None:
            self.held = (hs, tp, gamma, estimate)
        return why is None

    def forget(self) -> None:
        """Drop every estimate (a new estimator: another vessel or window)."""
        self.latest, self.held, self.latest_reason = None, None, 'no estimate yet'

    # ------------------------------------------------------------------------------------------ the rule
    def _fresh(self, name, t):
        last = self.topic_last.get(name)
        return last is not None and t - last <= self.timeouts.get(name, math.inf)

    def topics_fresh(self, t: float) -> bool:
        """A complete wave/* input the sea mode uses is fresh at ``t``.

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        bool
            Whether one is.
        """
        pairs = {'regular': TOPIC_PAIRS[:1], 'spectral': TOPIC_PAIRS[1:]}.get(self.sea_mode, TOPIC_PAIRS)
        return any(all(self._fresh(n, t) for n in pair) for pair in pairs)

    def in_use(self, t: float) -> str:
        """'topics' or 'imu': which source the rule selects at ``t`` (the estimate may not exist yet).

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        str
            'topics' or 'imu'.
        """
        if self.source == 'auto':       # (the estimate is a spectral sea: sea_mode regular keeps the topics)
            return 'topics' if self.sea_mode == 'regular' or self.topics_fresh(t) else IMU_SOURCE
        return self.source

    def held_age(self, t: float) -> float:
        """Seconds since the window end of the held estimate (inf without one).

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        float
            The age, s.
        """
        return math.inf if self.held is None else t - self.held[3].time_s

    def held_stale(self, t: float) -> bool:
        """True when the held estimate is older than ``hold`` (or there is none).

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        bool
            Whether it is stale.
        """
        return self.held_age(t) > self.hold

    def apply(self, t: float, inputs: SeaInputs) -> bool:
        """Feed the held estimate into ``inputs`` (a SeaInputs) when the rule selects the IMU; True if fed.

        When the topics take over again, the ``gamma`` parameter is restored for their Hs/Tp.

        Parameters
        ----------
        t : float
            The time now, s.
        inputs : SeaInputs
            The node's sea inputs.

        Returns
        -------
        bool
            True when fed.
        """
        feed = self.in_use(t) == IMU_SOURCE and self.held is not None
        if feed:
            hs, tp, gamma, _ = self.held
            inputs.set_spectral(t, hs, tp, gamma, source=IMU_SOURCE)
        elif self.feeding:
            inputs.configure(gamma=self.gamma)
        self.feeding = feed
        return feed

    def describe(self, t: float) -> str:
        """One line: the source in use and the estimate's state (for the model status and the log).

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        str
            The line (m, s).
        """
        use = self.in_use(t)
        if use == 'topics':
            return f'sea_state_source {self.source}: wave topics'
        if self.held is None:
            keep = ('keeping the last topic sea state' if self.source == 'auto' else 'no sea state')
            return f'sea_state_source {self.source}: IMU estimate, none valid yet ({self.latest_reason}); {keep}'
        hs, tp, _, est = self.held
        text = (f'sea_state_source {self.source}: IMU estimate Hs {hs:.3g} +/- {est.hs_sigma_m:.2g} m, Tp '
                f'{tp:.3g} +/- {est.tp_sigma_s:.2g} s from {est.window_s:.0f} s')
        age = self.held_age(t)
        if self.latest is not est:
            text += f'; holding it ({age:.0f} s old): the latest is not usable ({self.latest_reason})'
        if self.held_stale(t):
            text += f'; stale (older than sea_window {self.hold:g} s)'
        return text
