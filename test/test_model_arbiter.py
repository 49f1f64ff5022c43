"""The model arbiter (app/model_arbiter.py): the online score of the model in use and its shadow, the rule, and
the shadow's cost and failures; on filters that know a signal exactly or with a known error.
"""
import math

import numpy as np
import pytest

from rollyaw_ros.app.model_arbiter import (
    HORIZON_S,
    MIN_SCORED,
    MIN_SCORED_VESSEL,
    PUBLISH_DWELL,
    PUBLISH_HYSTERESIS,
    RETRY_S,
    SHADOW_RATE_HZ,
    ModelArbiter,
)


def signal(t):
    return 0.1 * math.sin(0.7 * t) + 0.05 * math.sin(1.3 * t + 0.4)


class Oracle:
    """An Estimator stand-in whose forecast is the signal plus ``bias`` (rad); counts what it was given."""

    def __init__(self, bias=0.0, fail_at=None):
        self.bias, self.fail_at, self.t, self.fed = bias, fail_at, None, []

    def measure(self, t, roll, yaw):
        if self.fail_at is not None and t >= self.fail_at:
            raise FloatingPointError('a broken filter')
        self.fed.append(t)

    def advance(self, t):
        self.t = t

    def forecast_at(self, horizons):
        h = np.asarray(horizons, dtype=float)
        return (np.array([signal(self.t + x) + self.bias for x in h]), np.ones(h.size), np.zeros(h.size),
                np.ones(h.size))


def run(arb, in_use_bias, t_end, rate=1.0, t0=0.0):
    """IMU samples of the signal at ``rate`` Hz; every second the model in use forecasts it with a bias."""
    for k in range(int(round((t_end - t0) * rate)) + 1):
        t = t0 + k / rate
        arb.measure(t, signal(t), 0.0)
        if arb.due(t):
            arb.keep(t, signal(t + HORIZON_S) + in_use_bias)


def test_a_shadow_that_forecasts_better_takes_over_only_after_enough_scored_forecasts():
    arb = ModelArbiter(window=300.0, margin=0.10)
    arb.start(0.0, 'data', lambda t0: Oracle(bias=0.001), key='r1')
    run(arb, 0.02, MIN_SCORED - 10.0)
    assert arb.scored < MIN_SCORED and not arb.shadow_wins()
    run(arb, 0.02, 200.0, t0=MIN_SCORED - 9.0)
    assert arb.scored >= MIN_SCORED and arb.shadow_wins()
    in_use, shadow = arb.rms()
    assert in_use == pytest.approx(0.02, rel=1e-6) and shadow == pytest.approx(0.001, rel=1e-6)
    assert 'in use' in arb.summary() and 'data-driven model' in arb.summary()


def test_the_vessel_model_needs_more_scored_forecasts_to_come_back():
    arb = ModelArbiter(window=300.0, margin=0.10)
    arb.start(0.0, 'vessel', lambda t0: Oracle(bias=0.001), key='result')
    run(arb, 0.02, MIN_SCORED + 20.0)
    assert MIN_SCORED < arb.scored < MIN_SCORED_VESSEL and not arb.shadow_wins()
    run(arb, 0.02, MIN_SCORED_VESSEL + 20.0, t0=MIN_SCORED + 21.0)
    assert arb.shadow_wins()


@pytest.mark.parametrize('shadow_bias, wins', [(0.0095, False), (0.0085, True), (0.02, False)])
def test_the_margin_decides(shadow_bias, wins):
    # in use 0.01 rad off; margin 0.10: the shadow must be below 0.01 / 1.1 = 0.00909
    arb = ModelArbiter(window=300.0, margin=0.10)
    arb.start(0.0, 'vessel', lambda t0: Oracle(bias=shadow_bias), key='result')
    run(arb, 0.01, 300.0)
    assert arb.shadow_wins() is wins


def test_one_hz_samples_score_between_them_and_a_fast_imu_feeds_the_shadow_at_most_its_rate():
    arb = ModelArbiter(window=300.0, margin=0.10)
    shadow = Oracle(bias=0.0)
    arb.start(0.0, 'data', lambda t0: shadow, key='r')
    run(arb, 0.0, 120.0, rate=1.0)
    # the IMU at 1 Hz, targets 5 s ahead of each origin: the measured roll at the target is interpolated, so a
    # perfect forecaster's error is that of the linear interpolation of a 0.7 rad/s signal at 1 Hz, small
    assert arb.scored >= 100 and arb.rms()[1] < 0.01
    arb2 = ModelArbiter(window=300.0, margin=0.10)
    fast = Oracle()
    arb2.start(0.0, 'data', lambda t0: fast, key='r')
    run(arb2, 0.0, 10.0, rate=100.0)
    assert len(fast.fed) <= SHADOW_RATE_HZ * 10.0 + 1 and len(fast.fed) >= SHADOW_RATE_HZ * 10.0 - 1


def test_the_shadow_warms_up_on_the_last_samples_and_follows_a_new_model_keeping_its_scores():
    arb = ModelArbiter(window=300.0, margin=0.10)
    samples = [(float(t), signal(t), 0.0) for t in range(0, 600)]
    made = []
    arb.start(600.0, 'data', lambda t0: made.append(t0) or Oracle(), key='r1', samples=samples)
    assert made == [599.0 - 120.0] and min(arb.shadow.fed) == 479.0       # WARM_S of the tracker's samples
    run(arb, 0.05, 700.0, t0=600.0)
    scored = arb.scored
    moved = []
    arb.follow('r2', lambda shadow: moved.append(shadow))
    assert moved == [arb.shadow] and arb.scored == scored and arb.key == 'r2'
    arb.follow('r2', lambda shadow: moved.append(shadow))                 # the same model: nothing to do
    assert len(moved) == 1


def test_a_failing_shadow_is_dropped_with_its_reason_and_never_raises():
    arb = ModelArbiter(window=300.0, margin=0.10)
    arb.start(0.0, 'data', lambda t0: Oracle(fail_at=30.0), key='r')
    run(arb, 0.0, 60.0)
    assert arb.shadow is None and 'FloatingPointError' in arb.note and not arb.shadow_wins()
    tries = []
    arb.start(100.0, 'vessel', lambda t0: tries.append(t0) or 1 / 0, key='x')
    assert arb.shadow is None and 'could not start' in arb.note and not arb.due(100.0)
    arb.start(130.0, 'vessel', lambda t0: tries.append(t0) or 1 / 0, key='x')     # not before RETRY_S
    assert tries == [100.0]
    arb.start(100.0 + RETRY_S, 'vessel', lambda t0: Oracle(), key='x')
    assert arb.shadow is not None


def test_scores_are_forgotten_over_the_window():
    arb = ModelArbiter(window=60.0, margin=0.10)
    arb.start(0.0, 'data', lambda t0: Oracle(bias=0.005), key='r')
    run(arb, 0.05, 200.0)              # the model in use bad for 200 s ...
    assert arb.shadow_wins()
    for k in range(201, 800):          # ... then perfect: within a few windows it is the better one again
        arb.measure(float(k), signal(k), 0.0)
        if arb.due(float(k)):
            arb.keep(float(k), signal(k + HORIZON_S))
    in_use, shadow = arb.rms()
    assert in_use < shadow and not arb.shadow_wins()


def test_the_published_forecast_follows_the_scores_and_stays_with_the_model_published_before():
    """The data-driven model in use (no shadow) publishes; the vessel model goes into use with the data-driven one
    as its shadow: the shadow's forecast stays published until MIN_SCORED scores say which forecasts better; a
    difference inside the hysteresis does not move it; without a shadow the model in use publishes.
    """
    arb = ModelArbiter(window=300.0, margin=0.10)
    assert arb.published('data') is None and arb.publishing == 'data'
    shadow = Oracle(bias=0.005)
    arb.start(0.0, 'data', lambda t0: shadow, key='r1')          # the vessel model now in use
    assert arb.published('vessel') is shadow                      # nothing scored: the one published before
    run(arb, 0.02, MIN_SCORED - 10.0)
    assert arb.published('vessel') is shadow
    run(arb, 0.02, 200.0, t0=MIN_SCORED - 9.0)                    # the vessel model worse: still the shadow's
    assert arb.published('vessel') is shadow and arb.shadow_wins()    # (the rule would switch back, too)
    assert "published is the data-driven model's" in arb.summary()

    arb = ModelArbiter(window=300.0, margin=0.10)
    arb.published('data')
    arb.start(0.0, 'data', lambda t0: Oracle(bias=0.02), key='r1')
    run(arb, 0.005, 200.0)                                        # the vessel model in use forecasts better
    assert arb.published('vessel') is None and arb.publishing == 'vessel'
    assert 'published is' not in arb.summary()

    arb = ModelArbiter(window=300.0, margin=0.10)
    arb.published('vessel')                                       # the vessel model published, a data shadow
    arb.start(0.0, 'data', lambda t0: Oracle(bias=0.01 * (1 - PUBLISH_HYSTERESIS / 2)), key='r1')
    run(arb, 0.01, 200.0)                                         # better by less than the hysteresis
    assert arb.published('vessel') is None
    arb.stop('switched')
    assert arb.published('data') is None and arb.publishing == 'data'


def test_the_published_forecast_moves_at_most_once_per_dwell():
    """Scores that swap which filter is better every few seconds move the published forecast at most once every
    PUBLISH_DWELL scored forecasts (each move is a step in it).
    """
    arb = ModelArbiter(window=20.0, margin=10.0)                  # short memory: the scores follow the biases
    arb.published('vessel')
    shadow = Oracle(bias=0.0)
    arb.start(0.0, 'data', lambda t0: shadow, key='r1')
    moves, last, t = [], arb.publishing, 0.0
    for block in range(40):                                       # 10 s blocks, the better filter alternating
        shadow.bias, in_use = (0.001, 0.02) if block % 2 else (0.02, 0.001)
        for _ in range(10):
            t += 1.0
            arb.measure(t, signal(t), 0.0)
            if arb.due(t):
                arb.keep(t, signal(t + HORIZON_S) + in_use)
            arb.published('vessel')
            if arb.publishing != last:
                moves.append(arb.scored)
                last = arb.publishing
    assert len(moves) >= 3 and moves[0] >= MIN_SCORED
    assert all(b - a >= PUBLISH_DWELL for a, b in zip(moves, moves[1:]))
