"""What the node reports: its diagnostics (:func:`statuses`) and its one-line summary (:func:`summary`), read
from the application core's state (:class:`~rollyaw_ros.app.rollyaw_core.RollYawCore`). Nothing here changes
that state except the inputs status's "since the last report" counters, which :func:`statuses` clears.

The core is annotated ``Any``: rollyaw_core imports this module, and an import of RollYawCore here, even under
TYPE_CHECKING, would be an import cycle to the layers contract (.importlinter); the docstrings name its class.
"""
from __future__ import annotations

import math
from typing import Any

from . import status as st
from .inputs import TIMEOUTS
from .levels import LEVEL_NAMES, OK
from .sea_model import REST


def statuses(core: Any, t: float) -> list[tuple[str, st.Status]]:
    """[(kind, .status.Status)] of the statuses (:data:`.status.STATUS_KINDS`) at ``t`` s.

    The rejections since the last call are reported once (the inputs status's "since the last report"): this
    call clears them.

    Parameters
    ----------
    core : RollYawCore
        The application core.
    t : float
        The time now, s.

    Returns
    -------
    list of (str, Status)
        One per kind, in :data:`.status.STATUS_KINDS` order.
    """
    p, clock = core.values, core.input_clock
    roles = core.sea.input_roles(t) | underway_roles()
    inputs = {name: st.InputState(core.topics[name], clock.age(name, t), p[TIMEOUTS[name]], clock.count[name],
                                  required=required, used=used, absent=absent)
              for name, (required, used, absent) in roles.items()}
    est = core.runner if core.runner.estimator is not None else None
    source = core.sea.source
    model_extra = vessel_values(core) + st.sea_estimate_values(source.describe(t), source.latest,
                                                                 core.sea.estimates.last_error) \
        + underway_values(core, t) + calibration_values(core) + motion_values(core)
    model = st.model_status(core.vessel, p['case'], core.cache, core.response, est, core.counters, p['use_imu'],
                            extra=model_extra)
    if core.runner.measured:        # the data-driven model: a filter and a forecast, no vessel model yet
        f = core.runner.filter
        why = core.choice.contradiction or 'no sea state yet'
        model = st.Status(OK, f'data-driven model: the spectral filter on the measured response '
                              f'({core.runner.sea.describe()}), no vessel model in use: {why}',
                          model.values + (('roll_std_rad', math.sqrt(max(f.roll_var, 0.0))),
                                          ('filter_model', 'spectral (measured response)'),
                                          ('imu_updates_accepted', core.counters.imu_accepted)))
    out = [
        ('resonance', resonance_status(core, t)),
        ('inputs', st.inputs_status(inputs, core.counters, p['use_imu'], p['imu_required'])),
        ('model', st.with_sea_error(model, core.sea.model.last_error)),
        ('stability', st.stability_status(source.latest, core.vessel.gm, p['gm_tolerance'], p['sea_window'],
                                          p['sea_estimate_period'], p['use_imu'])),
        ('guidance', guidance_status(core)),
        ('parametric_roll', core.parametric.status(t)),
        ('quiescence', core.quiet.status(t)),
    ]
    core.counters.clear_recent()
    return out



def underway_roles() -> dict[str, tuple[bool, bool, str]]:
    """{input: (required, used, absence)} of the speed and wave-direction inputs.

    Optional, their absence not a note of the inputs status (the model status says what is assumed: at rest,
    beam seas).
    """
    return {'velocity': (False, True, ''), 'odom': (False, True, ''), 'wave_direction': (False, True, '')}



def underway_values(core: Any, t: float) -> tuple[tuple[str, object], ...]:
    """Model-status values of the ship underway: speed, wave direction, the encounter angle.

    The encounter angle as Circ.1228 has it (0 head sea, 90 deg waves from starboard, 180 following), and
    what is assumed where an input is missing.

    Parameters
    ----------
    core : RollYawCore
        The application core (read only).
    t : float
        The time now, s.

    Returns
    -------
    tuple
        (key, value) pairs, keys with their unit (m/s, rad, deg).
    """
    out = (('speed_m_per_s', core.speed if core.speed is not None else 0.0),
           ('speed_source', 'measured' if core.speed is not None else 'none: 0 assumed'),
           ('wave_direction_rad', core.wave_direction if core.wave_direction is not None else math.nan))
    alpha = core.encounter_angle()
    if alpha is None:
        return out + (('encounter_angle_deg', 90.0), ('encounter_angle_source', 'beam seas assumed'))
    return out + (('encounter_angle_deg', math.degrees(alpha)),
                  ('encounter_angle_source', 'heading and wave/direction'))



def guidance_status(core: Any) -> st.Status:
    """The guidance status at the present speed and encounter angle (beam seas when unknown).

    Parameters
    ----------
    core : RollYawCore
        The application core (read only).

    Returns
    -------
    Status
        :meth:`.guidance_flow.GuidanceFlow.status`'s.
    """
    alpha = core.encounter_angle()
    speed = core.speed if core.speed is not None else 0.0
    sea = core.result.sea if core.result is not None else None
    return core.guidance.status(speed, alpha if alpha is not None else math.pi / 2, sea, alpha is not None)



def motion_values(core: Any) -> tuple[tuple[str, object], ...]:
    """Model-status values of the data-driven model: which model runs and why.

    Parameters
    ----------
    core : RollYawCore
        The application core (read only).

    Returns
    -------
    tuple
        (key, text) pairs.
    """
    if core.runner.measured:
        in_use = 'measured response (the data-driven model): ' + (core.choice.contradiction or 'no sea state yet')
    elif core.result is not None:
        in_use = 'vessel model at the sea state'
    else:
        in_use = 'none yet'
    arbiter = core.arbiter.summary() if core.arbiter is not None else 'off (motion_arbiter_window 0 or no motion_model)'
    blend = core.blend.summary() if core.blend is not None else 'off (forecast_blend_window 0)'
    est = core.runner.estimator
    scale = getattr(est.filter, 'estimate_scale', None) if est is not None else None
    calibration = (f"roll variance x {scale:.3g} (the filter's, matched to its innovations)" if scale is not None
                   else 'none (no filter, or the group filter)')
    return (('model_in_use', in_use), ('motion_model', core.choice.note),
            ('vessel_contradicted', core.choice.contradiction or 'no'), ('model_arbiter', arbiter),
            ('forecast_blend', blend),
            ('estimate_calibration', calibration))



def resonance_status(core: Any, t: float) -> st.Status:
    """The resonance status of the model in use: the measured response, a spectral sea or a regular wave.

    Parameters
    ----------
    core : RollYawCore
        The application core (read only).
    t : float
        The time now, s.

    Returns
    -------
    Status
        The status (rad, deg, rad/s, m/s).
    """
    p, result, stale = core.values, core.result, core.sea.stale(t, core.input_clock)
    if result is None and core.runner.measured and core.resonance is not None:
        r = core.resonance
        # the spectral status's key names, and the names this status had first (kept for the clients reading them)
        return st.Status(r.level, r.message, (('roll_significant_amplitude_rad', r.roll_amplitude),
                                              ('roll_significant_amplitude_deg', math.degrees(r.roll_amplitude)),
                                              ('significant_roll_amplitude_rad', r.roll_amplitude),
                                              ('significant_roll_amplitude_deg', math.degrees(r.roll_amplitude)),
                                              ('roll_warning_angle_rad', p['roll_warning_angle']),
                                              ('roll_limit_angle_rad', p['roll_limit_angle']),
                                              ('basis', 'measured response (no sea state)')))
    if result is not None and result.spectral and core.resonance is not None:
        return st.spectral_resonance_status(core.resonance, core.response, result,
                                            p['exceedance_warning_probability'],
                                            p['exceedance_error_probability'], stale)
    amplitude = result.sea.amplitude if result is not None else None
    status = st.resonance_status(core.resonance, core.response, amplitude, p['resonance_band'],
                                 p['roll_warning_angle'], p['roll_limit_angle'], stale)
    if result is not None and core.sea.underway != REST:
        speed, beta = core.sea.underway
        status = st.Status(status.level, status.message, status.values + (
            ('underway_speed_m_per_s', speed), ('underway_relative_heading_deg', math.degrees(beta)),
            ('omega_e_over_wn', core.resonance.ratio)))
    return status



def vessel_values(core: Any) -> tuple[tuple[str, object], ...]:
    """Extra model-status values: a vessel file loading behind, the last one that failed.

    Parameters
    ----------
    core : RollYawCore
        The application core (read only).

    Returns
    -------
    tuple
        (key, text) pairs (empty when neither).
    """
    out = ()
    if core.ship.loading is not None:
        out += (('vessel_loading', core.ship.loading.value),)
    if core.ship.load_error:
        out += (('vessel_load_error', core.ship.load_error),)
    return out



def summary(core: Any, t: float) -> str:
    """The one-line INFO summary of the current state.

    Parameters
    ----------
    core : RollYawCore
        The application core (read only).
    t : float
        The time now, s.

    Returns
    -------
    str
        One line (angles in deg, frequencies in rad/s, amplitude in m).
    """
    if core.runner.measured and core.resonance is not None:
        f = core.runner.filter
        return (f'data-driven model (no sea state yet): {core.resonance.message}; filtered roll '
                f'{math.degrees(f.roll):+.1f} deg (std {math.degrees(math.sqrt(max(f.roll_var, 0))):.1f})')
    if core.runner.estimator is None or core.resonance is None:
        if core.values['sea_state_source'] == 'topics':
            return f'waiting for a valid {core.topics["frequency"]} and {core.topics["amplitude"]}'
        return f'waiting for a sea state: {core.sea.source.describe(t)}'
    resp, f, r, result = core.response, core.runner.filter, core.resonance, core.result
    if result.spectral:
        s = result.statistics
        return (f'{result.sea.describe()}: significant roll amplitude {math.degrees(r.roll_amplitude):.1f} deg, '
                f'P(|roll| > {math.degrees(s["angle_rad"]):.1f} deg in {s["duration_s"]:g} s) '
                f'{s["roll_exceedance_probability"]:.3g}, peak omega/wn {r.ratio:.3f}, group {resp.group}, '
                f'filtered roll {math.degrees(f.roll):+.1f} deg, resonance {LEVEL_NAMES[r.level]}')
    return (f'omega {resp.omega:.3f} rad/s (omega/wn {r.ratio:.3f}), D {result.sea.amplitude:.2f} m, group '
            f'{resp.group} {resp.stability}, predicted roll amplitude {math.degrees(r.roll_amplitude):.1f} deg, '
            f'filtered roll {math.degrees(f.roll):+.1f} deg '
            f'(std {math.degrees(math.sqrt(max(f.roll_var, 0))):.1f}), resonance {LEVEL_NAMES[r.level]}')



def calibration_values(core: Any) -> tuple[tuple[str, object], ...]:
    """Model-status values of the self-calibration.

    Parameters
    ----------
    core : RollYawCore
        The application core (read only).

    Returns
    -------
    tuple
        (key, value) pairs (``model_gm_m`` in m).
    """
    text = core.ship.calibration.describe() if core.ship.calibration is not None else 'none'
    return (('self_calibration', text), ('self_calibration_note', core.ship.note),
            ('model_gm_m', core.model.gm))

