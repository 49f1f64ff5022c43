"""The forecast blend (issues 23, 26): its cost per IMU sample, per second of operation (ten samples, an origin
kept and the horizons its targets complete scored), per published forecast and per refit at 10 Hz, each against
the default spectral filter's predict+update step (63 states) in the same run. The refit runs every 10 s; the
add and the apply run per IMU sample and per tick (20 Hz).
"""
import math

import numpy as np
from run import Row, best_of

from rollyaw_ros.core.seastate import SpectralSea
from rollyaw_ros.estimation.forecast_blend import ForecastBlend
from rollyaw_ros.estimation.spectral_filter import SpectralFilter
from rollyaw_ros.io.vessel_file import default_vessel


def _filled_blend(seconds, rate=10.0):
    rng = np.random.default_rng(0)
    blend = ForecastBlend(math.radians(0.5) ** 2)
    t = np.arange(0.0, seconds, 1.0 / rate)
    roll = 0.1 * np.sin(0.7 * t) + 0.01 * rng.standard_normal(t.size)
    zeros, ones = np.zeros(blend.grid.size), np.ones(blend.grid.size)
    for tk, rk in zip(t, roll):
        blend.add(float(tk), float(rk))
        if blend.due(tk):
            blend.keep(float(tk), zeros, ones)
    return blend, float(t[-1])


def rows(quick):
    rng = np.random.default_rng(1)
    number = 200 if quick else 2000
    filt = SpectralFilter(default_vessel(), SpectralSea(2.0, 2 * math.pi / 0.75))
    for _ in range(200):
        filt.predict(0.1)
        filt.update(0.05 * rng.standard_normal(), 0.3)

    def step():
        filt.predict(0.1)
        filt.update(0.01 * rng.standard_normal(), 0.3)
    t_step = best_of(step, repeat=5, number=number)
    blend, t_end = _filled_blend(300.0 if quick else 1000.0)
    pred = blend.predictor
    pred.refit_s = math.inf                      # the add alone (no refit inside the timing)
    pred._next_fit = math.inf
    state = {'t': t_end}

    def add():
        state['t'] += 0.1
        blend.add(state['t'], 0.1 * math.sin(0.7 * state['t']) + 0.01 * rng.standard_normal())
    t_add = best_of(add, repeat=5, number=number)
    zeros, ones = np.zeros(blend.grid.size), np.ones(blend.grid.size)

    def second():                                # ten samples and one kept origin: the scoring included
        for _ in range(10):
            add()
        blend.keep(state['t'], zeros, ones)
    t_second = best_of(second, repeat=5, number=max(20, number // 10))
    horizons = np.arange(1.0, 31.0)
    f, v = np.zeros(horizons.size), np.ones(horizons.size)
    t_apply = best_of(lambda: blend.apply(state['t'], horizons, f, v), repeat=5, number=number)
    t_fit = best_of(pred.fit, repeat=3, number=1)
    note = (f'{pred.rows} rows x {pred.m} regressors, {pred.steps} steps; quote it with OPENBLAS_NUM_THREADS=1 '
            '(as the node runs): a BLAS pool on loaded cores made it 100 x slower')
    return [Row('blend add per IMU sample (10 Hz)', t_add * 1e6, 'spectral filter step', t_step * 1e6, 'us'),
            Row('blend per second of operation (10 samples, 1 origin)', t_second * 1e6, 'spectral filter step',
                t_step * 1e6, 'us', 'its 13 horizons scored as their targets come, one vectorized update a sample'),
            Row('blend apply per tick (30 rows)', t_apply * 1e6, 'spectral filter step', t_step * 1e6, 'us'),
            Row('linear predictor refit (every 10 s)', t_fit * 1e6, 'spectral filter step', t_step * 1e6, 'us',
                note)]
