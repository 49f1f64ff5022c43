"""Spectral filter (issue 12): predict+update of the larger state (3 + 4 (components + 1) states: 63 with
the default 14 components of a spectral sea, 11 for a regular wave), against today's 7-state group filter
step in the same run. Target: <= 100 us per step. Issue 26: the step with Phi P Phi' by Phi's 2x2 blocks
against the dense product, same filter, same run.
"""
import math

import numpy as np
from run import Row, best_of

from rollyaw_ros.core.seastate import RegularWave, SpectralSea
from rollyaw_ros.estimation import spectral_filter as sf
from rollyaw_ros.estimation.group_filter import GroupFilter
from rollyaw_ros.estimation.spectral_filter import SpectralFilter
from rollyaw_ros.identification.measured_response import measured_response
from rollyaw_ros.io.vessel_file import default_vessel


def _stepper(filt, rng, number, dt=0.1):
    for _ in range(200):                 # settle, as in the node's steady state
        filt.predict(dt)
        filt.update(0.05 * rng.standard_normal(), 0.3 + 0.01 * rng.standard_normal())
    meas = math.radians(0.5) * rng.standard_normal((number + 1, 2))
    state = {'i': 0}

    def step():
        i = state['i'] = (state['i'] + 1) % number
        filt.predict(dt)
        filt.update(meas[i, 0], 0.3 + meas[i, 1])
    return step


def _blocks_against_dense(vessel, number):
    """Best step time (s) of the default spectral filter with the blockwise prediction and with the dense one."""
    out = []
    saved = sf.DENSE_MAX
    try:
        for dense_max in (saved, 10 ** 9):
            sf.DENSE_MAX = dense_max
            filt = SpectralFilter(vessel, SpectralSea(2.0, 2 * math.pi / 0.75))
            out.append(best_of(_stepper(filt, np.random.default_rng(0), number), repeat=5, number=number))
    finally:
        sf.DENSE_MAX = saved
    return out


def rows(quick):
    vessel = default_vessel()
    rng = np.random.default_rng(0)
    number = 200 if quick else 2000
    group = GroupFilter(vessel, RegularWave(0.75, 0.5), case='C')
    spectral = SpectralFilter(vessel, SpectralSea(2.0, 2 * math.pi / 0.75))
    regular = SpectralFilter(vessel, RegularWave(0.75, 0.5))
    t_group = best_of(_stepper(group, rng, number), repeat=5, number=number)
    t_spec = best_of(_stepper(spectral, rng, number), repeat=5, number=number)
    t_reg = best_of(_stepper(regular, rng, number), repeat=5, number=number)
    horizons = np.arange(1, 31) * 1.0
    t_fc = best_of(lambda: spectral.forecast(horizons), repeat=5, number=number // 4)
    # the joint Gaussian of roll over the same 30 horizons (closed form), and the group filter's (propagated on
    # its exact discretization; one cached transition per distinct gap)
    t_joint = best_of(lambda: spectral.forecast_covariance(horizons), repeat=5, number=number // 4)
    t_joint_g = best_of(lambda: group.forecast_covariance(horizons), repeat=5, number=number // 4)
    t_fc_g = best_of(lambda: group.forecast(horizons), repeat=5, number=number // 4)
    n = spectral.x.size
    # the data-driven model (issue 23): identification of 10 min at 10 Hz, and the step on the measured bank
    t10 = np.arange(6000) * 0.1
    roll = 0.2 * np.sin(0.45 * t10) * np.cos(0.05 * t10) + math.radians(0.5) * rng.standard_normal(t10.size)
    yaw = 0.3 * roll + 0.001 * t10
    t_id = best_of(lambda: measured_response(t10, roll, yaw, t10[-1], 600.0), repeat=5, number=max(2, number // 200))
    measured = SpectralFilter(None, measured_response(t10, roll, yaw, t10[-1], 600.0)[0])
    t_meas = best_of(_stepper(measured, rng, number), repeat=5, number=number)
    # issue 26: the step at the default bank (14 wave components + the free mode, 63 states) with Phi P Phi' by
    # its 2x2 blocks (the filter's path above DENSE_MAX states) against the dense product, same filter, same run
    t_blocks, t_dense = _blocks_against_dense(vessel, number)
    return [
        Row(f'spectral KF predict+update, {n} states, Phi P Phi\' by 2x2 blocks (issue 26)', t_blocks * 1e6,
            'the same step with the dense Phi P Phi\'', t_dense * 1e6, 'us',
            f'default 14 components + free mode; blocks above DENSE_MAX {sf.DENSE_MAX} states'),
        Row('measured_response, 10 min at 10 Hz (Burg spectra + cross)', t_id * 1e6,
            'spectral predict+update', t_spec * 1e6, 'us', 'target well under 0.1 s'),
        Row(f'spectral KF predict+update on a measured response, {measured.x.size} states', t_meas * 1e6,
            'spectral KF on a spectral sea', t_spec * 1e6, 'us', 'target <= 100 us'),
        Row(f'spectral KF predict+update, {n} states (spectral sea), 2 meas + adaptation', t_spec * 1e6,
            'group KF predict+update, 7 states (today)', t_group * 1e6, 'us', 'target <= 100 us'),
        Row(f'spectral KF predict+update, {regular.x.size} states (regular wave)', t_reg * 1e6,
            'group KF predict+update, 7 states (today)', t_group * 1e6, 'us', 'target <= 100 us'),
        Row('spectral KF forecast, 30 horizons', t_fc * 1e6, 'spectral predict+update', t_spec * 1e6, 'us',
            'per node tick'),
        Row('spectral KF joint roll forecast covariance, 30 horizons', t_joint * 1e6, 'spectral forecast, 30 horizons',
            t_fc * 1e6, 'us', '30x30 covariance'),
        Row('group KF joint roll forecast covariance, 30 horizons', t_joint_g * 1e6, 'group forecast, 30 horizons',
            t_fc_g * 1e6, 'us', '30x30 covariance'),
    ]
