"""The contents of the node's four diagnostic statuses (resonance, inputs, model, stability), built without ROS.

Each builder returns a :class:`Status` (level, message, key/values); the ROS shell only turns it into a
``diagnostic_msgs/DiagnosticStatus`` (name, hardware id) and publishes it. Values keep their Python types
(float, int, bool, str); the shell formats them.
"""
from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..core.errors import bounded
from ..core.groups import TERMS
from .levels import OK, STALE, WARN

if TYPE_CHECKING:
    from ..core.groups import Group
    from ..core.vessel import Vessel
    from ..estimation.estimator import Estimator
    from ..identification.result import SeaStateEstimate
    from .inputs import InputCounters
    from .resonance import Resonance
    from .response import Response, ResponseCache
    from .sea_model import SeaResult

STATUS_KINDS = ('resonance', 'inputs', 'model', 'stability', 'guidance', 'parametric_roll', 'quiescence')


def status_name(fully_qualified_name: str, kind: str) -> str:
    """Diagnostic status name: the node's fully qualified name without the leading '/', ': ', the kind.

    'rollyaw_node: resonance' at the root, 'ship1/rollyaw_node: stability' in namespace /ship1.

    Parameters
    ----------
    fully_qualified_name : str
        The node's fully qualified name ('/ship1/rollyaw_node').
    kind : str
        One of :data:`STATUS_KINDS`.

    Returns
    -------
    str
        The status name.
    """
    return f'{fully_qualified_name.lstrip("/")}: {kind}'


@dataclass(frozen=True)
class Status:
    """One diagnostic status: ``level`` (levels.OK ... STALE), a one-line ``message`` and ``values``.

    Attributes
    ----------
    level : int
        levels.OK, WARN, ERROR or STALE.
    message : str
        One line.
    values : tuple
        (key, value) pairs whose keys carry their unit (``_s``, ``_rad``, ``_m``, ...).
    """

    level: int
    message: str
    values: tuple


def with_sea_error(status: Status, error: str) -> Status:
    """``status`` (the model status) with the sea model's last failure, if any.

    At least WARN, saying the sea state was not applied, and the error as ``sea_statistics_error``. The next
    success clears it.

    Parameters
    ----------
    status : Status
        The model status.
    error : str
        The sea model's last failure ('' for none).

    Returns
    -------
    Status
        ``status`` itself without an error, else the amended status.
    """
    if not error:
        return status
    return Status(max(status.level, WARN), bounded(f'sea state not applied ({error}); {status.message}'),
                  status.values + (('sea_statistics_error', error),))     # STALE (3) stays STALE


def resonance_status(res: Resonance | None, response: Response | None, amplitude: float, band: float,
                     warning_angle: float, limit_angle: float, wave_stale: bool) -> Status:
    """The resonance status of the current regular sea.

    ``res`` a :class:`~.resonance.Resonance` or None before the first valid sea state; ``response`` the
    :class:`~.response.Response` at its frequency.

    Parameters
    ----------
    res : Resonance or None
        The rule's verdict (None: no sea state yet).
    response : Response or None
        The response at the wave frequency (rad/s, rad/m).
    amplitude : float
        Wave amplitude, m.
    band : float
        Resonance band in omega/wn, dimensionless.
    warning_angle, limit_angle : float
        The rule's roll angles, rad.
    wave_stale : bool
        The wave inputs are stale (the message says so).

    Returns
    -------
    Status
        The status, STALE before a sea state.
    """
    limits = (('resonance_band', band), ('roll_warning_angle_rad', warning_angle),
              ('roll_limit_angle_rad', limit_angle))
    if res is None:
        return Status(STALE, 'no valid wave/frequency and wave/amplitude yet', limits)
    values = (('omega_rad_per_s', response.omega), ('wn_rad_per_s', response.wn), ('omega_over_wn', res.ratio),
              ('amplitude_m', amplitude), ('Z4c_abs_rad_per_m', abs(response.Z4c)),
              ('predicted_roll_amplitude_rad', res.roll_amplitude),
              ('predicted_roll_amplitude_deg', math.degrees(res.roll_amplitude)),
              ('in_band', abs(res.ratio - 1.0) < band)) + limits
    message = res.message
    if wave_stale:
        message += ' (wave inputs stale: judged on the last good values)'
    return Status(res.level, message, values)


def spectral_resonance_status(res: Resonance, response: Response, result: SeaResult, warning_probability: float,
                              error_probability: float, wave_stale: bool) -> Status:
    """The resonance status of a spectral sea: ``result`` the :class:`~.sea_model.SeaResult` (statistics).

    Parameters
    ----------
    res : Resonance
        The spectral rule's verdict.
    response : Response
        The response at the spectral peak (rad/s).
    result : SeaResult
        The sea model's result (statistics with unit-suffixed keys, B44_eq kg m^2/s).
    warning_probability, error_probability : float
        The rule's exceedance probabilities, dimensionless.
    wave_stale : bool
        The spectral inputs are stale (the message says so).

    Returns
    -------
    Status
        The status.
    """
    st = result.statistics
    values = (('sea', result.sea.describe()), ('significant_height_m', st['hs_m']), ('peak_period_s', st['tp_s']),
              ('gamma', st['gamma']), ('peak_omega_rad_per_s', response.omega), ('wn_rad_per_s', response.wn),
              ('peak_omega_over_wn', res.ratio),
              ('roll_significant_amplitude_rad', st['roll_significant_amplitude_rad']),
              ('roll_significant_amplitude_deg', math.degrees(st['roll_significant_amplitude_rad'])),
              ('roll_exceedance_probability', st['roll_exceedance_probability']),
              ('exceedance_duration_s', st['duration_s']), ('roll_limit_angle_rad', st['angle_rad']),
              ('roll_mpm_rad', st['roll_mpm_rad']), ('B44_eq_kg_m2_per_s', result.b44_eq),
              ('wave_outside_table_fraction', st['wave_below_table_fraction'] + st['wave_above_table_fraction']),
              ('exceedance_warning_probability', warning_probability),
              ('exceedance_error_probability', error_probability))
    message = res.message
    if wave_stale:
        message += ' (spectral inputs stale: judged on the last good values)'
    return Status(res.level, message, values)


@dataclass(frozen=True)
class InputState:
    """What the inputs status needs to know about one input.

    Attributes
    ----------
    topic : str
        The name shown in messages (as resolved: namespace and remapping applied).
    age : float
        Time since the last message, s (inf before the first).
    timeout : float
        Silence after which it is stale, s.
    received : int
        Messages received.
    required : bool
        Never receiving it is a problem (the wave inputs; the IMU when imu_required).
    used : bool
        The node uses it (the IMU only when use_imu); an unused input is never a problem.
    absent : str
        What never receiving it (not required) means ('': say nothing).
    """

    topic: str           # the name shown in messages (as resolved: namespace and remapping applied)
    age: float           # s since the last message (inf before the first)
    timeout: float       # s
    received: int        # messages received
    required: bool       # never receiving it is a problem (the wave inputs; the IMU when imu_required)
    used: bool = True    # the node uses it (the IMU only when use_imu); an unused input is never a problem
    absent: str = 'model-only estimate'     # what never receiving it (not required) means ('': say nothing)


def inputs_status(inputs: Mapping[str, InputState], counters: InputCounters, use_imu: bool,
                  imu_required: bool = False) -> Status:
    """The inputs status: ``inputs`` {name: :class:`InputState`}, ``counters`` the node's counters.

    ``counters`` is the node's :class:`~.inputs.InputCounters`.

    WARN for a required input never received, a used input received once and now silent past its timeout,
    and for rejections since the last report (with their reasons); otherwise OK, and the message says how the
    IMU is used: fused, not received and not required (a model-only estimate), or not used.

    Parameters
    ----------
    inputs : mapping
        {input name: :class:`InputState`}.
    counters : InputCounters
        Rejections (recent and total), internal faults.
    use_imu, imu_required : bool
        The parameters of those names.

    Returns
    -------
    Status
        WARN with the problems, else OK (ages in s).
    """
    problems, values, notes = [], [], []
    for name, s in inputs.items():
        values += [(f'{name}_age_s', s.age), (f'{name}_received', s.received)]
        if not s.used:
            notes.append(f'{s.topic} not used')
        elif s.received == 0:
            if s.required:
                problems.append(f'{s.topic} never received')
            elif s.absent:
                notes.append(f'no {s.topic} received (not required): {s.absent}')
        elif s.age > s.timeout:
            problems.append(f'{s.topic} stale ({s.age:.1f} s > {s.timeout:g} s)')
    for cls, (count, reason) in sorted(counters.recent.items()):
        problems.append(f'rejected {count}x: {reason}')
    values += [(f'rejected_{cls}', n) for cls, n in counters.rejected.items()]
    values += [('use_imu', use_imu), ('imu_required', imu_required), ('internal_faults', counters.faults)]
    if counters.last_fault:
        values.append(('last_internal_fault', counters.last_fault))
    if problems:
        return Status(WARN, bounded('; '.join(problems)), tuple(values))
    return Status(OK, '; '.join(['all inputs fresh'] + notes), tuple(values))


def table_groups_text(groups: Iterable[Group]) -> str:
    """'I: 0.3 rad/s, II: 0.4-0.56 rad/s, ...' for the groups of the vessel's table.

    Parameters
    ----------
    groups : iterable of Group
        The table's groups (label, omega rad/s).

    Returns
    -------
    str
        One line.
    """
    parts = []
    for g in groups:
        lo, hi = float(g.omega.min()), float(g.omega.max())
        parts.append(f'{g.label}: {lo:g}' + (f'-{hi:g}' if hi > lo else '') + ' rad/s')
    return ', '.join(parts)


def model_status(vessel: Vessel, case: str | None, cache: ResponseCache, response: Response | None,
                 estimator: Estimator | None, counters: InputCounters, use_imu: bool,
                 extra: Sequence[tuple[str, object]] = ()) -> Status:
    """The model status: the vessel and case always; with a sea state the group model and the filter.

    With a sea state (``response`` and ``estimator`` not None) the group model at its frequency, its stability
    and the filter's figures. WARN for an unstable model, saying what bounds the estimate. The table groups
    are those at the response's equivalent damping.

    Parameters
    ----------
    vessel : rollyaw_ros.core.vessel.Vessel
        The model in use.
    case : str or None
        The term-selection case.
    cache : ResponseCache
        The response cache (threshold, groups, hits).
    response : Response or None
        The response at the sea's frequency (None: no sea state).
    estimator : Estimator or None
        The filter (None: not running).
    counters : InputCounters
        IMU updates accepted and gated, recoveries.
    use_imu : bool
        The parameter of that name.
    extra : sequence of (str, object)
        More key/values, appended after the vessel's.

    Returns
    -------
    Status
        STALE without a sea state, WARN for an unstable model, else OK (rad/s, rad, 1/s, kg m^2/s).
    """
    groups = cache.groups_at(response.extra_b44) if response is not None else cache.groups
    values = (('vessel', vessel.name), ('vessel_file', vessel.source), ('case', case),
              ('threshold', cache.threshold), ('table_groups', table_groups_text(groups)))
    values += tuple((f'vessel_warning_{i + 1}', w) for i, w in enumerate(vessel.warnings)) + tuple(extra)
    if response is None or estimator is None:
        return Status(STALE, 'no sea state yet', values)
    model, f = response.model, estimator.filter
    roll_eq, yaw_eq = model.equations()
    growth = model.growth_rate
    values += (('omega_rad_per_s', response.omega), ('group', response.group),
               ('present_terms', ' '.join(model.terms)),
               ('absent_terms', ' '.join(t for t in TERMS if t not in model.terms)),
               ('stability', model.stability), ('growth_rate_per_s', growth), ('roll_equation', roll_eq),
               ('yaw_equation', yaw_eq), ('character', '; '.join(response.character)),
               ('roll_std_rad', math.sqrt(max(f.roll_var, 0.0))), ('yaw_std_rad', math.sqrt(max(f.yaw_var, 0.0))),
               ('imu_updates_accepted', counters.imu_accepted),
               ('imu_updates_gated', counters.rejected['imu_gated']), ('last_nis', estimator.last_nis),
               ('filter_resets', estimator.resets), ('filter_lockout_restarts', estimator.lockouts),
               ('filter_model', estimator.kind), ('filter_inflations', estimator.inflations),
               ('filter_recoveries', counters.recoveries), ('B44_eq_kg_m2_per_s', response.extra_b44),
               ('cache_hits', cache.hits),
               ('cache_misses', cache.misses))
    if counters.last_recovery:
        values += (('last_filter_recovery', counters.last_recovery),)
    if model.stability != 'unstable':
        return Status(OK, f'group {response.group} [{" ".join(model.terms)}], {model.stability}', values)
    if not use_imu:
        bound = "use_imu is false: nothing bounds the estimate's variance"
    elif counters.imu_accepted == 0:
        bound = 'no IMU update accepted yet: nothing bounds the estimate yet'
    else:
        bound = 'IMU updates bound the estimate'
    text = (f'case {case} model at {response.omega:g} rad/s is UNSTABLE (growth rate {growth:+.3g} 1/s, '
            f'doubling every {math.log(2) / growth:.0f} s): its free oscillation grows, so forecasts lose '
            f'confidence exponentially; {bound}')
    return Status(WARN, text, values)


def verdict_not_judged(estimate: SeaStateEstimate) -> bool:
    """Whether the estimator's GM verdict is not passed on: it gave one ('ok' or 'warn') from the roll alone.

    Parameters
    ----------
    estimate : SeaStateEstimate
        The IMU estimate.

    Returns
    -------
    bool
        True when :func:`stability_status` reports it STALE, 'GM not judged'.
    """
    return estimate.from_roll_alone and estimate.stability != 'unknown'


def stability_status(estimate: SeaStateEstimate | None, gm_file: float, tolerance: float, window: float,
                     period: float, use_imu: bool) -> Status:
    """The stability status: does the GM the roll implies match the vessel file's (issue 13).

    ``estimate`` the latest :class:`~rollyaw_ros.identification.SeaStateEstimate` (None before the first);
    the verdict is the estimator's (:mod:`rollyaw_ros.identification.stability`): WARN for 'warn', OK for
    'ok', STALE for 'unknown' (the window cannot tell: too short, too uncertain, no converged fit) and for a
    verdict fitted from the roll alone (no heading: measured wrong on independent truths). STALE, not
    OK (which would claim a check that was not made) and not WARN (a warning that means "cannot tell" for
    hours would teach the crew to ignore this status); the message says why it cannot tell.

    Parameters
    ----------
    estimate : SeaStateEstimate or None
        The latest IMU estimate.
    gm_file : float
        The vessel file's GM, m.
    tolerance : float
        ``gm_tolerance``, a fraction of the GM.
    window, period : float
        ``sea_window`` and ``sea_estimate_period``, s.
    use_imu : bool
        The parameter of that name.

    Returns
    -------
    Status
        WARN, OK or STALE as above (m, rad/s, s).
    """
    values = (('gm_file_m', gm_file), ('gm_tolerance', tolerance), ('sea_window_s', window),
              ('sea_estimate_period_s', period))
    if not use_imu:
        return Status(STALE, 'GM not estimated: use_imu is false', values)
    if period <= 0:
        return Status(STALE, 'GM not estimated: sea_estimate_period is 0', values)
    if estimate is None:
        return Status(STALE, 'GM unknown: no estimate yet (the first comes sea_estimate_period s after the '
                             'first IMU message)', values)
    values = (('gm_m', estimate.gm_m), ('gm_sigma_m', estimate.gm_sigma_m), ('gm_change', estimate.gm_change),
              ('gm_change_sigma', estimate.gm_change_sigma),
              ('roll_natural_omega_rad_per_s', estimate.roll_natural_omega_rad_per_s),
              ('roll_natural_omega_sigma_rad_per_s', estimate.roll_natural_omega_sigma_rad_per_s),
              ('window_s', estimate.window_s), ('estimate_time_s', estimate.time_s), ('verdict', estimate.stability)
              ) + values
    if verdict_not_judged(estimate):
        return Status(STALE, bounded('GM not judged: fitted from the roll alone (no heading), whose spectrum trades '
                                     f'the sea against the ship; the fit says: {estimate.stability_message}'),
                      values)
    if estimate.stability == 'warn':
        return Status(WARN, bounded(f'GM differs from the vessel file: {estimate.stability_message}'), values)
    if estimate.stability == 'ok':
        return Status(OK, bounded(f'GM consistent with the vessel file: {estimate.stability_message}'), values)
    return Status(STALE, bounded(f'GM unknown: {estimate.stability_message}'), values)


def sea_estimate_values(source_line: str, estimate: SeaStateEstimate | None,
                        worker_error: str = '') -> tuple[tuple[str, object], ...]:
    """Model-status key/values of the IMU sea-state estimate.

    The source in use, Hs and Tp with sigma, window, validity and reason.

    Parameters
    ----------
    source_line : str
        The sea-state source in use, one line.
    estimate : SeaStateEstimate or None
        The latest IMU estimate.
    worker_error : str
        The estimator worker's last failure ('' for none).

    Returns
    -------
    tuple
        (key, value) pairs, keys with their unit (m, s).
    """
    out = (('sea_state_source', source_line),)
    if estimate is not None:
        out += (('sea_estimate_valid', estimate.valid), ('sea_estimate_reason', estimate.reason or 'valid'),
                ('sea_estimate_hs_m', estimate.hs_m), ('sea_estimate_hs_sigma_m', estimate.hs_sigma_m),
                ('sea_estimate_tp_s', estimate.tp_s), ('sea_estimate_tp_sigma_s', estimate.tp_sigma_s),
                ('sea_estimate_gamma', estimate.gamma), ('sea_estimate_window_s', estimate.window_s),
                ('sea_estimate_time_s', estimate.time_s))
    if worker_error:
        out += (('sea_estimate_error', worker_error),)
    return out
