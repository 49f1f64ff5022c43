"""Which model forecasts this ship better, scored online (issue 23 item 2: a vessel model the data contradict).

While the filter runs and the data-driven model can (``motion_model`` auto, a measured response identified),
a *shadow* filter runs the other model on the same IMU samples: the data-driven one beside the vessel model,
or the vessel model (at its latest sea state) beside the data-driven one once the arbiter has put that in use.
Every :data:`SCORE_EVERY_S` both filters' roll forecasts :data:`HORIZON_S` ahead are kept and scored when the
IMU roll of that instant arrives (linear between the two samples around it: the same noisy samples for both).
Their squared errors are averaged with exponential forgetting over ``window`` s.

The rule: the shadow takes over when its RMS error is below the model in use's by more than ``margin``
(RMS_in_use > (1 + margin) RMS_shadow), once at least :data:`MIN_SCORED` forecasts of both have been scored
since the shadow started (so also a dwell time after each switch), :data:`MIN_SCORED_VESSEL` for the vessel
model's shadow (back to a model the data set aside: 60 correlated forecasts decide a 10 % margin by chance too
often, which made the models alternate). The shadow takes at most
:data:`SHADOW_RATE_HZ` IMU samples a second (its cost: a sparser feed can only handicap the shadow, never make it
win unfairly) and starts warm, on the last :data:`WARM_S` s of the samples the motion tracker keeps. A shadow
that fails is dropped (the reason in :attr:`ModelArbiter.note`; one that cannot start is tried again
:data:`RETRY_S` later); the filter in use is never touched here.

The published roll forecast (:meth:`ModelArbiter.published`) follows the scores, not the switch rule: the model in
use is chosen for the RAO-based outputs too (the vessel model first, the margin and the dwell before a switch),
but the forecast comes from whichever of the two filters has forecast better since the shadow started
(:data:`MIN_SCORED` scored, :data:`MIN_SCORED_VESSEL` to move to the vessel model; by :data:`PUBLISH_HYSTERESIS`;
at most once every :data:`PUBLISH_DWELL` scored: each move is a step in the published forecast), and until then
from the one published before. So the vessel model that goes into use at the first IMU sea-state estimate does
not publish its forecast before it has shown that it forecasts this ship better than the data-driven model it
replaced.
"""
from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..estimation.estimator import Estimator

HORIZON_S = 5.0          # s: the forecast horizon scored (the product's headline horizon)
SCORE_EVERY_S = 1.0      # s between kept forecast pairs
MIN_SCORED = 60          # scored pairs since the shadow started before the data-driven shadow may take over
MIN_SCORED_VESSEL = 180  # ... and before the vessel model's: back to a model the data once set aside, more evidence
SHADOW_RATE_HZ = 10.0    # IMU samples a second the shadow takes at most
WARM_S = 120.0           # s of the tracker's samples the shadow starts on
RETRY_S = 60.0           # s before a shadow that could not start is tried again
PUBLISH_HYSTERESIS = 0.02  # the published forecast moves to the other filter when its RMS is this much lower
PUBLISH_DWELL = 30         # ... and this many forecasts have been scored since it last moved
HORIZONS = np.array([HORIZON_S])


class ModelArbiter:
    """The shadow filter of the other model and the online score of both (module docstring).

    Parameters
    ----------
    window : float
        Forgetting time of the scores, s (> 0).
    margin : float
        Fraction by which the shadow's RMS error must be lower for it to take over (>= 0).
    """

    def __init__(self, window: float, margin: float) -> None:
        self.window, self.margin = float(window), float(margin)
        self.shadow = None               # Estimator of the model not in use
        self.shadow_model = None         # 'data' or 'vessel'
        self.key = None                  # the response or result the shadow runs on
        self.switches = 0
        self.note = 'no shadow model yet'
        self.publishing = None           # the model whose roll forecast is published: 'data', 'vessel' or None
        self._retry_at = -math.inf
        self._reset_scores()

    def _reset_scores(self):
        self._kept = deque()             # (target time s, in-use forecast rad, shadow forecast rad)
        self._prev = None                # (t, roll) of the last IMU sample
        self.err = np.zeros(2)           # forgotten sums of squared errors: in use, shadow (rad^2)
        self.count = 0.0
        self.scored = 0
        self._published_from = 0         # self.scored when the published model last moved
        self._t = None
        self._next_keep = -math.inf
        self._last_feed = -math.inf

    # ------------------------------------------------------------------------------------------ the shadow
    def start(self, now: float, model: str, build: Callable[[float], Estimator], key: object,
              samples: Sequence[tuple[float, float, float]] = ()) -> None:
        """A new shadow of ``model`` ('data' or 'vessel'), built by ``build()`` and warmed on ``samples``.

        Parameters
        ----------
        now : float
            The time now, s (the start without samples).
        model : str
            'data' (the data-driven model) or 'vessel' (the vessel model at a sea state).
        build : callable
            (t0 s) -> Estimator started at ``t0``, the first warm-up sample's time.
        key : object
            What the shadow runs on (a response or a sea result; :meth:`follow` compares it).
        samples : sequence of (float, float, float)
            (t s, roll rad, yaw rad), oldest first; the last :data:`WARM_S` s are replayed.
        """
        if now < self._retry_at:
            return
        self._reset_scores()
        self.shadow, self.shadow_model, self.key = None, model, key
        try:
            warm = [s for s in samples if s[0] >= samples[-1][0] - WARM_S] if samples else []
            shadow = build(warm[0][0] if warm else now)
            for t, roll, yaw in warm:
                self._feed(shadow, t, roll, yaw)
        except Exception as exc:  # noqa: BLE001 - a failed shadow is dropped, the filter in use runs on
            self.stop(f'the {model} shadow could not start: {type(exc).__name__}: {exc}'[:200])
            self._retry_at = now + RETRY_S
            return
        self.shadow = shadow
        self.note = f'scoring the {_name(model)} beside the model in use'

    def follow(self, key: object, apply: Callable[[Estimator], None]) -> None:
        """The shadow's model moved on (a new response or sea state): ``apply(shadow)``, state and scores kept.

        Parameters
        ----------
        key : object
            The new response or result.
        apply : callable
            (shadow Estimator) -> None, e.g. its ``set_sea``.
        """
        if self.shadow is None or key is self.key:
            return
        self.key = key
        try:
            apply(self.shadow)
        except Exception as exc:  # noqa: BLE001
            self._failed(exc)

    def reconfigure(self, config: object) -> None:
        """New settings of the shadow's (spectral) filter, state and scores kept; a refusal drops the shadow.

        Parameters
        ----------
        config : SpectralFilterConfig
            The configuration (``app.parameters.filter_config(values, 'spectral')``).
        """
        if self.shadow is None:
            return
        try:
            self.shadow.reconfigure(config)
        except Exception as exc:  # noqa: BLE001 - a failed shadow is dropped, the filter in use runs on
            self._failed(exc)

    def stop(self, why: str) -> None:
        """No shadow (``why`` kept as the note).

        Parameters
        ----------
        why : str
            Why there is none, one line.
        """
        if self.shadow is None and self.shadow_model is None and self.note == why:
            return                       # already stopped for that reason (the core asks at every tick)
        self.shadow = self.shadow_model = self.key = None
        self._reset_scores()
        self.note = why

    def _failed(self, exc):
        """Drop the shadow that raised ``exc``, the reason as the note (bounded)."""
        self.stop(f'the {self.shadow_model} shadow failed: {type(exc).__name__}: {exc}'[:200])

    def _feed(self, shadow, t, roll, yaw):
        if t - self._last_feed >= 1.0 / SHADOW_RATE_HZ - 1e-9:
            shadow.measure(t, roll, yaw)
            self._last_feed = t

    # ------------------------------------------------------------------------------------------ scores
    def measure(self, t: float, roll: float, yaw: float) -> None:
        """One validated IMU sample (s, rad, rad): score the kept forecasts it reaches, feed the shadow.

        Parameters
        ----------
        t : float
            Sample time, s.
        roll, yaw : float
            ENU roll and heading, rad (NaN: missing).
        """
        if self.shadow is None:
            return
        if math.isfinite(roll):
            prev = self._prev
            while self._kept and self._kept[0][0] <= t:
                target, in_use, shadow = self._kept.popleft()
                if prev is None or target < prev[0] or t - prev[0] > 2.0 * HORIZON_S:
                    continue                                   # no sample before it, or a gap
                f = (target - prev[0]) / (t - prev[0]) if t > prev[0] else 1.0
                self._score(target, prev[1] + f * (roll - prev[1]), in_use, shadow)
            self._prev = (t, roll)
        try:
            self._feed(self.shadow, t, roll, yaw)
        except Exception as exc:  # noqa: BLE001
            self._failed(exc)

    def _score(self, t, measured, in_use, shadow):
        if self._t is not None and t > self._t:
            forget = math.exp(-(t - self._t) / self.window)
            self.err *= forget
            self.count *= forget
        self._t = t if self._t is None else max(self._t, t)
        self.err += ((in_use - measured) ** 2, (shadow - measured) ** 2)
        self.count += 1.0
        self.scored += 1

    def due(self, t: float) -> bool:
        """True when a forecast pair is to be kept at ``t`` s (a shadow runs, :data:`SCORE_EVERY_S` passed).

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        bool
            Whether to call :meth:`keep`.
        """
        return self.shadow is not None and t >= self._next_keep

    def keep(self, t: float, in_use: float) -> None:
        """Keep the model in use's roll forecast ``in_use`` (rad, :data:`HORIZON_S` ahead of ``t``) and the shadow's.

        Parameters
        ----------
        t : float
            The forecast's origin, s.
        in_use : float
            The filter in use's roll forecast at t + HORIZON_S, rad.
        """
        self._next_keep = t + SCORE_EVERY_S - 1e-9
        try:
            self.shadow.advance(t)
            shadow = float(self.shadow.forecast_at(HORIZONS)[0][0])
        except Exception as exc:  # noqa: BLE001
            self._failed(exc)
            return
        if math.isfinite(in_use) and math.isfinite(shadow):
            self._kept.append((t + HORIZON_S, float(in_use), shadow))

    def rms(self) -> tuple[float, float]:
        """(in use, shadow) RMS errors of the forecasts scored, rad (NaN before any)."""
        if self.count <= 0:
            return math.nan, math.nan
        return math.sqrt(self.err[0] / self.count), math.sqrt(self.err[1] / self.count)

    def shadow_wins(self) -> bool:
        """True when the shadow forecasts better than the model in use by more than ``margin``."""
        if self.shadow is None or self.scored < (MIN_SCORED_VESSEL if self.shadow_model == 'vessel' else MIN_SCORED):
            return False
        in_use, shadow = self.rms()
        return in_use > (1.0 + self.margin) * shadow

    def published(self, in_use: str) -> Estimator | None:
        """The shadow when the published roll forecast is to be its, else None (the filter in use's).

        The model published stays the one published before until :data:`MIN_SCORED` forecasts of both have been
        scored since the shadow started (:data:`MIN_SCORED_VESSEL` to move to the vessel model, as for the
        arbiter's switch to it); then it is the one with the lower RMS error, by
        :data:`PUBLISH_HYSTERESIS` to move and :data:`PUBLISH_DWELL` scored forecasts after a move before the next
        (module docstring). Without a shadow it is the model in use.

        Parameters
        ----------
        in_use : str
            The model in use: 'data' or 'vessel'.

        Returns
        -------
        Estimator or None
            The shadow filter, or None for the filter in use.
        """
        if self.shadow is None or self.publishing not in (in_use, self.shadow_model):
            self.publishing = in_use
        if self.shadow is None:
            return None
        target = self.shadow_model if self.publishing == in_use else in_use
        needed = MIN_SCORED_VESSEL if target == 'vessel' else MIN_SCORED
        if self.scored >= max(needed, self._published_from + PUBLISH_DWELL):
            mine, other = self.rms() if self.publishing == in_use else self.rms()[::-1]
            if other < (1.0 - PUBLISH_HYSTERESIS) * mine:
                self.publishing, self._published_from = target, self.scored
        return self.shadow if self.publishing != in_use else None

    def published_forecast(self, t: float, in_use: str, call: Callable[[Estimator], tuple]) -> tuple | None:
        """``call(shadow)`` at ``t`` when the published roll forecast is the shadow's (:meth:`published`), else None.

        The shadow is predicted to ``t`` first; one that raises or gives a non-finite forecast is dropped (the
        reason as the note) and None returned, so the filter in use publishes.

        Parameters
        ----------
        t : float
            The time now, s.
        in_use : str
            The model in use: 'data' or 'vessel'.
        call : callable
            (Estimator) -> tuple of arrays: the forecast wanted.

        Returns
        -------
        tuple or None
            The shadow's forecast, or None for the filter in use's.
        """
        shadow = self.published(in_use)
        if shadow is None:
            return None
        try:
            with np.errstate(all='ignore'):
                shadow.advance(t)
                out = call(shadow)
        except Exception as exc:  # noqa: BLE001 - a failed shadow is dropped, the filter in use publishes
            self._failed(exc)
            return None
        if all(np.isfinite(v).all() for v in out):
            return out
        self.stop(f'the {self.shadow_model} shadow gave a non-finite forecast')
        return None

    def summary(self) -> str:
        """One line for the model status: both RMS errors and how many forecasts were scored."""
        if self.shadow is None:
            return self.note
        in_use, shadow = self.rms()
        if not math.isfinite(in_use):
            return self.note
        other = _name(self.shadow_model)
        published = (f'; the roll forecast published is the {other}\'s' if self.publishing == self.shadow_model
                     else '')
        return (f'{HORIZON_S:g} s roll forecast RMS {math.degrees(in_use):.2f} deg in use, {math.degrees(shadow):.2f}'
                f' deg the {other} ({self.scored} scored, forgetting {self.window:g} s; switches {self.switches})'
                + published)


def _name(model):
    return 'data-driven model' if model == 'data' else 'vessel model'
