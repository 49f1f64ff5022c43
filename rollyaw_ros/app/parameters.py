"""The node's parameters without ROS: one table of specs (name, default, unit, range, meaning) and
validation that gives reasons.

:mod:`rollyaw_ros.ros.parameter_descriptors` declares each spec on the node with a ParameterDescriptor; rclpy enforces
types and ranges itself. :func:`check` repeats those checks (so the rules live here, testable without ROS)
and adds what a descriptor cannot say: allowed strings, frame id syntax, cross-parameter rules and whether a
vessel file loads. ``config/rollyaw.yaml`` sets every one of them with a comment; the README tables them.
"""
from __future__ import annotations

import math
import os
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, fields, replace
from typing import TYPE_CHECKING, Any

from ..core.errors import bounded, excerpt
from ..core.groups import CASE_THRESHOLDS
from ..core.vessel import VesselError
from ..estimation.estimator import FILTER_KINDS, config_for
from ..estimation.filter_config import GroupFilterConfig, SpectralFilterConfig
from ..io.files import path_text
from ..io.vessel_file import NODE_VESSEL_FILE, load_vessel, package_roots, resolve_vessel_path
from .frames import CONVENTIONS
from .sea_inputs import SEA_MODES
from .sea_source import SEA_STATE_SOURCES

if TYPE_CHECKING:
    from ..core.vessel import Vessel

DEFAULT_VESSEL_MAX_BYTES = 256 * 1024     # a 1000-row table; parsing it takes ~1.6 s at most (docs/node.md)

CASES = (*CASE_THRESHOLDS, 'full', 'custom')
MAX_FORECAST_ROWS = 600
# ros2 param load re-reads every value through str(): a double printed without a decimal point (1e-05,
# 1e+16) comes back as a string and is refused. Non-zero doubles below this magnitude print that way, so the
# node takes doubles that are 0 or at least this large (every range below ends inside [1e-4, 1e16)).
MIN_DOUBLE_MAGNITUDE = 1e-4
MAX_TEXT = 200              # characters of a string parameter (hardware_id)


def _square(v):
    return v * v


# Parameters that set a filter configuration field: {parameter: (field, value -> field value)}; a parameter
# sets the field of that name in the configuration of each filter that has it (GroupFilterConfig,
# SpectralFilterConfig). The process noises are parameters as noise densities (the square root of the PSD):
# their defaults and usual values print with a decimal point (0.001), which the PSDs (1e-06) do not.
FILTER_FIELDS = {'roll_accel_noise': ('roll_accel_psd', _square), 'yaw_accel_noise': ('yaw_accel_psd', _square),
                 'wave_noise': ('wave_psd', _square), 'heel_noise': ('heel_psd', _square),
                 'turn_accel_noise': ('turn_accel_psd', _square),
                 **{name: (name, float) for name in ('roll_sigma', 'yaw_sigma', 'gate_probability',
                                                     'heading_time_constant', 'adapt_time', 'nis_time',
                                                     'adapt_horizon', 'frequency_time', 'heading_hold_weight')},
                 **{name: (name, int) for name in ('components', 'inflate_after', 'reset_after')}}


@dataclass(frozen=True)
class Spec:
    """One node parameter: name, default, unit, range or allowed strings, meaning.

    Attributes
    ----------
    name : str
        The ROS parameter name.
    default : object
        Its default value (its type is the parameter's type: bool, int, float, str or a list of str).
    unit : str
        Its unit ('-' dimensionless, 'file', 'dirs', 's', 'rad', 'Hz', 'm/s', ...).
    description : str
        What it does (the ParameterDescriptor's description, without the unit).
    lo, hi : float or None
        Inclusive numeric range, in ``unit`` (None: not numeric).
    choices : tuple of str or None
        The allowed strings (None: any).
    read_only : bool
        Set at start-up only (a params file, --ros-args -p), never at runtime.
    """

    name: str
    default: object
    unit: str
    description: str
    lo: float | None = None          # numeric range, inclusive
    hi: float | None = None
    choices: tuple | None = None     # allowed strings
    read_only: bool = False   # set at start-up only (a params file, --ros-args -p), never at runtime


def _noise(psd):
    """The noise density (sqrt of a PSD) rounded to 12 significant digits, so it prints like 0.001."""
    return float(f'{math.sqrt(psd):.12g}')


_F, _G = SpectralFilterConfig(), GroupFilterConfig()
SPECS = (
    Spec('vessel', NODE_VESSEL_FILE, 'file',
         'Vessel file (rollyaw_vessel/1 YAML): a path, or a bare name looked up in the installed '
         'share/rollyaw_ros/config/vessels; it must lie inside one of vessel_dirs (a file elsewhere is '
         'refused without being read)'),
    Spec('vessel_dirs', ['config/vessels'], 'dirs', 'Directories the vessel parameter may load from '
         '(read-only: set at start-up); a relative entry is relative to the package\'s share directory '
         '(share/rollyaw_ros, installed or the source tree)', read_only=True),
    Spec('vessel_max_bytes', DEFAULT_VESSEL_MAX_BYTES, 'bytes', 'Largest vessel file the node reads (a larger '
         'one is refused before it is read, so loading never blocks the node for long)', 1024, 64 * 1024 * 1024),
    Spec('case', 'C', '-', "Term-selection case of the group model: A (threshold 1.0), B (0.1), C (0.01), "
         "full (keep every term) or custom (use 'threshold')", choices=CASES),
    Spec('threshold', 0.01, '-', "Classification threshold on the normalized coefficients, used only when "
         "case is 'custom'", 0.0, 10.0),
    Spec('update_rate', 20.0, 'Hz', 'Rate of the timer that propagates the filter and publishes state and '
         'forecast', 0.1, 200.0),
    Spec('forecast_horizon', 30.0, 's', 'Longest forecast offset (0: no forecast rows)', 0.0, 600.0),
    Spec('forecast_step', 1.0, 's', 'Spacing of forecast rows; rows at step, 2 step, ... <= horizon '
         f'(at most {MAX_FORECAST_ROWS} rows)', 0.01, 60.0),
    Spec('filter_model', 'spectral', '-', 'Which filter the node runs: spectral (multi-frequency wave state, '
         'adaptive noise, heel and turn states; issue 12) or group (the issue-5 filter on the group model); '
         'a change restarts the filter from its prior', choices=FILTER_KINDS),
    Spec('components', int(_F.components), '-', 'Spectral filter: wave components of a spectral sea (a '
         'regular wave has one, plus the free roll mode)', 1, 16),
    Spec('heel_noise', _noise(_F.heel_psd), 'rad/s^0.5', 'Spectral filter: density of the random walk of the '
         'roll bias, static heel (square root of its PSD in rad^2/s)', 0.0, 1.0),
    Spec('turn_accel_noise', _noise(_F.turn_accel_psd), 'rad/s^1.5', 'Spectral filter: density of the white '
         'noise on the heading acceleration, course changes, before adaptation (square root of its PSD in '
         'rad^2/s^3)', 0.0, 1.0),
    Spec('heading_hold_weight', _F.heading_hold_weight, '-', "Spectral filter: the published heading's variance, "
         "from the turn model's claim (0: right for a ship that turns as modelled) to a held heading's actual "
         "variance (1), geometrically; 0.5 keeps +-2 sigma within 93.8-96.8 % in both limits", 0.0, 1.0),
    Spec('adapt_time', _F.adapt_time, 's', 'Spectral filter: time constant of the component-variance '
         'adaptation (0: off)', 0.0, 3600.0),
    Spec('nis_time', _F.nis_time, 's', 'Spectral filter: time constant of the innovation-matching noise '
         'scales (0: off)', 0.0, 3600.0),
    Spec('adapt_horizon', _F.adapt_horizon, 's', 'Spectral filter: the noise scales calibrate the forecast '
         'this far ahead', 0.0, 60.0),
    Spec('frequency_time', _F.frequency_time, 's', 'Spectral filter: time constant of the component-frequency '
         'tracking (0: off)', 0.0, 3600.0),
    Spec('inflate_after', int(_F.inflate_after), '-', 'Spectral filter: gated IMU updates in a row before the '
         'covariance is inflated', 1, 1000),
    Spec('reset_after', int(_F.reset_after), '-', 'Spectral filter: gated IMU updates in a row that reset the '
         'filter to its prior, the last resort', 1, 1_000_000),
    Spec('roll_accel_noise', _noise(_G.roll_accel_psd), 'rad/s^1.5', 'Group filter (filter_model group '
         'only): process noise, density of the unmodelled roll acceleration (square root of its PSD in '
         'rad^2/s^3)', 0.0, 10.0),
    Spec('yaw_accel_noise', _noise(_G.yaw_accel_psd), 'rad/s^1.5', 'Group filter (filter_model group '
         'only): process noise, density of the unmodelled yaw acceleration (square root of its PSD in '
         'rad^2/s^3)', 0.0, 10.0),
    Spec('wave_noise', _noise(_G.wave_psd), 'm/s^0.5', 'Group filter (filter_model group only): density of '
         'the wave-state random walk (square root of its PSD in m^2/s)', 0.0, 10.0),
    Spec('roll_sigma', _F.roll_sigma, 'rad', 'Measurement noise: standard deviation of IMU roll', 1e-4, 1.0),
    Spec('yaw_sigma', _F.yaw_sigma, 'rad', 'Measurement noise: standard deviation of IMU heading', 1e-4, 1.0),
    Spec('gate_probability', _F.gate_probability, '-', 'Chi-square gate on IMU updates: an update whose '
         'normalized innovation squared exceeds the chi2 quantile of this probability is rejected (1: no '
         'gate)', 0.5, 1.0),
    Spec('heading_time_constant', _G.heading_time_constant, 's', 'Group filter (filter_model group only): '
         'low-pass time constant that defines the mean heading; yaw is reported about it in the forecast',
         1.0, 36000.0),
    Spec('resonance_band', 0.1, '-', 'Resonance WARN when |omega/wn - 1| is below this', 0.0, 1.0),
    Spec('roll_warning_angle', 0.2618, 'rad', 'Resonance WARN when the predicted roll amplitude '
         '|Z4c| D exceeds this (0.2618 rad = 15 deg)', 0.0, math.pi),
    Spec('roll_limit_angle', 0.5236, 'rad', 'Resonance ERROR when the predicted roll amplitude exceeds this '
         '(0.5236 rad = 30 deg); must be >= roll_warning_angle', 0.0, math.pi),
    Spec('sea_mode', 'auto', '-', 'Which sea-state inputs the node uses: regular (wave/frequency and '
         'wave/amplitude), spectral (wave/significant_height and wave/peak_period, JONSWAP, or wave/spectrum), '
         'or auto (the spectral sea while its inputs are fresh, else the regular wave)', choices=SEA_MODES),
    Spec('gamma', 3.3, '-', 'JONSWAP peak enhancement factor of the spectral sea given by '
         'wave/significant_height and wave/peak_period (1.0: Pierson-Moskowitz)', 1.0, 20.0),
    Spec('sea_pair_timeout', 2.0, 's', 'A change of one input of a pair (frequency and amplitude; '
         'significant height and peak period) waits this long for its partner\'s next message, then is '
         'applied alone (0: at once); a partner message just before it (< 0.1 s and half a cycle) is its '
         'partner', 0.0, 60.0),
    Spec('exceedance_duration', 3600.0, 's', 'Spectral sea: the duration of the probability that the roll '
         'exceeds roll_limit_angle at least once (the resonance rule and rollyaw/sea_statistics)', 1.0, 86400.0),
    Spec('exceedance_warning_probability', 0.01, '-', 'Spectral sea: resonance WARN when the exceedance '
         'probability of roll_limit_angle within exceedance_duration reaches this', 1e-4, 1.0),
    Spec('exceedance_error_probability', 0.1, '-', 'Spectral sea: resonance ERROR when the exceedance '
         'probability reaches this; must be >= exceedance_warning_probability', 1e-4, 1.0),
    Spec('sea_state_source', 'auto', '-', 'Where the sea state comes from: topics (the wave/* inputs), imu '
         '(estimated from the IMU roll and yaw, issue 13) or auto (the wave/* topics while fresh, else the IMU '
         'estimate; with sea_mode regular the topics only); imu needs sea_mode auto or spectral',
         choices=SEA_STATE_SOURCES),
    Spec('sea_window', 1200.0, 's', 'IMU window the sea state and GM are estimated from (a change restarts the '
         'window); also the age after which a held estimate is reported stale', 60.0, 7200.0),
    Spec('sea_min_window', 300.0, 's', 'IMU data needed before an estimate can be valid; must be <= '
         'sea_window', 60.0, 7200.0),
    Spec('sea_estimate_period', 30.0, 's', 'How often the worker thread re-estimates the sea state and GM from '
         'the IMU window (0: never; the stability status then stays unknown)', 0.0, 3600.0),
    Spec('gm_tolerance', 0.10, '-', 'Stability WARN when the GM estimated from the roll differs from the vessel '
         "file's by more than this fraction (the estimator's 2-sigma verdict)", 0.01, 0.9),
    Spec('motion_model', 'auto', '-', 'The data-driven model (issue 23): auto runs the spectral filter on the roll '
         'and yaw response measured by the IMU (no vessel model, no sea state) until a sea state arrives, so a '
         'ship the node knows nothing about gets a filtered state and a forecast from the first minute; off: '
         'nothing is published before a sea state', choices=('auto', 'off')),
    Spec('motion_window', 600.0, 's', 'Data-driven model: the IMU window its response is identified on',
         60.0, 7200.0),
    Spec('motion_min_window', 50.0, 's', 'Data-driven model: the IMU data needed for the first identification '
         '(the first forecast); must be <= motion_window', 20.0, 3600.0),
    Spec('motion_period', 30.0, 's', 'Data-driven model: how often the response is re-identified', 1.0, 3600.0),
    Spec('motion_arbiter_window', 300.0, 's', 'Model arbiter (issue 23), while the sea state in use is the IMU '
         'estimate: the model not in use (the data-driven one beside the vessel model, or back) runs as a shadow '
         'filter on the same IMU samples and both 5 s roll forecasts are scored against the IMU, forgotten over '
         'this time; 0: no arbiter (the vessel model runs whenever a sea state is in use)', 0.0, 7200.0),
    Spec('motion_arbiter_margin', 0.10, '-', 'Model arbiter: the shadow takes over when the model in use\'s 5 s '
         'roll forecast RMS error exceeds the shadow\'s by more than this fraction (after 60 scored forecasts '
         'since the shadow started, 180 for the vessel model\'s)', 0.0, 1.0),
    Spec('forecast_blend_window', 600.0, 's', 'Forecast blend (issues 23, 26): the roll forecast published is the '
         "filter's blended with a linear predictor learnt online from the IMU roll alone (a direct regression and "
         'an iterated AR), by the least-squares weights of the three forecasts scored against the IMU (forgotten '
         "over this time, after 60 scored), and its variance calibrated on the same scores (after 120); 0: the "
         "filter's forecast alone", 0.0, 7200.0),
    Spec('guidance_period', 300.0, 's', 'Guidance (IMO MSC.1/Circ.1228): the polar table of the current '
         'spectral sea over speed and encounter angle is recomputed when the sea or the model changes, at most '
         'this often (0: no guidance)', 0.0, 86400.0),
    Spec('guidance_max_speed', 10.0, 'm/s', 'Guidance: the highest speed of the polar table (10 m/s = 19.4 kn)',
         0.5, 30.0),
    Spec('guidance_speed_step', 1.0, 'm/s', 'Guidance: the speed step of the polar table (1 m/s = 1.94 kn)',
         0.1, 10.0),
    Spec('guidance_angle_step', 0.2618, 'rad', 'Guidance: the encounter-angle step of the polar table (0.2618 rad '
         '= 15 deg)', 0.0175, 1.5708),
    Spec('parametric_roll_by_rate', True, '-', 'Parametric roll (issue 25; docs/parametric_roll.md): the alarm '
         'thresholds are the false-alarm design at the IMU rate the detector measures (CUSUM 0.48; score 1.24 at 1 Hz, '
         '1.14 at 10 Hz and above, log-linear between; a mean time between false alarms of 100 h on the '
         'calibration seas); false: parametric_roll_threshold and parametric_roll_score_threshold'),
    Spec('parametric_roll_threshold', 0.48, '-', 'Parametric roll, with parametric_roll_by_rate false: the alarm '
         'threshold of the CUSUM on the roll/pitch 2:1 phase-lock score (0.48: the largest design, 200 h at every '
         'designed rate, 100 h with the score threshold beside it); WARN from half of it (or at the score\'s WARN '
         'level, see parametric_roll_score_threshold)', 0.05, 100.0),
    Spec('parametric_roll_score_threshold', 1.24, '-', 'Parametric roll, with parametric_roll_by_rate false: the '
         'alarm threshold of the score itself (ln of the roll amplitude over its reference, weighted by the phase '
         'lock and the 2:1 ratio: a fast onset raises it before the CUSUM has integrated; 1.24: the largest design, '
         '200 h at every designed rate); WARN from half-way from the CUSUM\'s allowance 0.55 to the score threshold '
         'in use (0.895 at 1.24)', 0.6, 100.0),
    Spec('quiescence_roll_limit', 0.0436, 'rad', 'Quiet windows: the roll limit, |roll| below it for '
         'quiescence_window s is a quiet window (0.0436 rad = 2.5 deg, the STANAG 4154 figure)', 0.001, 1.0),
    Spec('quiescence_roll_rate_limit', 0.0, 'rad/s', 'Quiet windows: also |roll rate| below this throughout the '
         'window (the rate of the forecast roll paths by differences on the 0.5 s grid; 0.0175 rad/s = 1 deg/s); 0: '
         'no rate limit', 0.0, 1.0),
    Spec('quiescence_window', 10.0, 's', 'Quiet windows: the length of the window that must stay below '
         'quiescence_roll_limit; must be <= quiescence_horizon', 0.5, 300.0),
    Spec('quiescence_horizon', 60.0, 's', 'Quiet windows: how far ahead windows are looked for (the wait to the '
         'first quiet one; the online forecast skill up to this horizon)', 1.0, 600.0),
    Spec('quiescence_period', 1.0, 's', 'Quiet windows: how often the probabilities are computed from the '
         "published forecast's joint Gaussian and rollyaw/quiescence published (0: never)", 0.0, 3600.0),
    Spec('self_calibration', True, '-', 'Adjust the model (RAO, natural frequencies, resonance rule, filter) to '
         'the GM and roll damping the IMU estimate shows when the evidence is clear (the rule: '
         'docs/node.md, Self-calibration); the stability status still compares with the vessel file'),
    Spec('calibration_gm_sigma', 0.05, '-', 'Self-calibration: the estimated GM is used only when its sigma is at '
         'most this fraction of it', 0.005, 0.5),
    Spec('calibration_max_change', 0.5, '-', 'Self-calibration: largest |GM / GM of the vessel file - 1| applied '
         '(a larger difference is reported, not applied: the file is wrong in more than its GM)', 0.05, 0.9),
    Spec('frequency_timeout', 5.0, 's', 'wave/frequency is reported stale after this silence', 0.1, 3600.0),
    Spec('amplitude_timeout', 5.0, 's', 'wave/amplitude is reported stale after this silence', 0.1, 3600.0),
    Spec('significant_height_timeout', 5.0, 's', 'wave/significant_height is reported stale after this '
         'silence (sea_mode auto: the spectral sea is used while it and wave/peak_period are fresh)', 0.1, 3600.0),
    Spec('peak_period_timeout', 5.0, 's', 'wave/peak_period is reported stale after this silence', 0.1, 3600.0),
    Spec('spectrum_timeout', 60.0, 's', 'wave/spectrum is reported stale after this silence (sea_mode auto: '
         'used while fresh)', 0.1, 36000.0),
    Spec('imu_timeout', 1.0, 's', 'imu is reported stale after this silence (a WARN only if use_imu)',
         0.01, 3600.0),
    Spec('speed_timeout', 10.0, 's', 'velocity (TwistStamped) and odom (Odometry), the speed through the water, '
         'are reported stale after this silence (the last speed is kept)', 0.1, 3600.0),
    Spec('wave_direction_timeout', 60.0, 's', 'wave/direction is reported stale after this silence (the last '
         'direction is kept)', 0.1, 36000.0),
    Spec('wave_direction_convention', 'enu', '-', 'Angle convention of wave/direction, the direction the waves '
         'come FROM, in rad: enu (counter-clockwise from east, like the heading of rollyaw/state; REP 103) or '
         'compass (clockwise from north)', choices=('enu', 'compass')),
    Spec('use_imu', True, '-', 'Fuse imu roll and heading into the filter when it arrives (false: ignore the '
         'imu, model-only propagation)'),
    Spec('imu_required', False, '-', 'The ship has an IMU on the imu topic: never receiving one is a WARN '
         '(false: no imu is a normal model-only setup; an imu that was received and went silent is a WARN '
         'either way)'),
    Spec('imu_convention', 'enu', '-', 'Frame convention of the imu orientation: enu (REP 103/105: body x '
         'forward y left z up, in an east-north-up world, yaw counter-clockwise from east) or ned (body x '
         'forward y right z down, in a north-east-down world, heading clockwise from north)',
         choices=CONVENTIONS),
    Spec('imu_mounting_roll', 0.0, 'rad', 'The imu mounted rotated in the ship: its body axes are the ship\'s '
         'turned by Rz(imu_mounting_yaw) Ry(imu_mounting_pitch) Rx(imu_mounting_roll), in imu_convention\'s body '
         'frame; the node takes the ship\'s attitude from the imu\'s (3.1416: mounted upside down)',
         -math.pi, math.pi),
    Spec('imu_mounting_pitch', 0.0, 'rad', 'The imu\'s mounting pitch in the ship (imu_mounting_roll)',
         -0.5 * math.pi, 0.5 * math.pi),
    Spec('imu_mounting_yaw', 0.0, 'rad', 'The imu\'s mounting yaw in the ship (imu_mounting_roll; 1.5708: its x '
         'axis to port in enu)', -math.pi, math.pi),
    Spec('frame_id', 'base_link', '-', 'header.frame_id of rollyaw/state, rollyaw/forecast and rollyaw/rao'),
    Spec('hardware_id', '', '-', 'hardware_id of the diagnostic statuses: the unit (ship) this node serves '
         "(empty: the vessel's name)"),
    Spec('diagnostic_period', 1.0, 's', 'Period of /diagnostics', 0.05, 60.0),
    Spec('summary_period', 5.0, 's', 'Period of the one-line INFO summary in the log (0: off)', 0.0, 3600.0),
)
BY_NAME = {s.name: s for s in SPECS}
_FRAME = re.compile(r'^[A-Za-z0-9_][A-Za-z0-9_/.\-]*$')


def defaults() -> dict[str, Any]:
    """{name: default value} of every parameter (a fresh list for ``vessel_dirs``), in the parameters' units."""
    return {s.name: (list(s.default) if isinstance(s.default, list) else s.default) for s in SPECS}


def vessel_directories(entries: Iterable[str]) -> list[str]:
    """The absolute directories of ``vessel_dirs`` entries.

    An absolute path as given (``~`` expanded), a relative one under each of the package's roots
    (:func:`~rollyaw_ros.io.vessel_file.package_roots`).

    Parameters
    ----------
    entries : iterable of str
        The ``vessel_dirs`` entries (directory paths).

    Returns
    -------
    list of str
        The directories, absolute.
    """
    out = []
    for entry in entries:
        path = os.path.expanduser(entry)
        out += [path] if os.path.isabs(path) else [str(root / path) for root in package_roots()]
    return out

def _check_one(spec, value):
    if spec.name == 'vessel_dirs':
        if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
            return 'vessel_dirs must be a list of directory paths'
        if not value or len(value) > 32 or any(not v or len(v) > 4096 or '\0' in v for v in value):
            return 'vessel_dirs must name 1 to 32 directories, each a usable path'
        return None
    if isinstance(spec.default, bool):
        return None if isinstance(value, bool) else f'{spec.name} must be a bool'
    if isinstance(spec.default, int):
        if isinstance(value, bool) or not isinstance(value, int):
            return f'{spec.name} must be an integer ({spec.unit})'
        if not spec.lo <= value <= spec.hi:
            return f'{spec.name} = {value} {spec.unit} is outside [{spec.lo}, {spec.hi}]'
        return None
    if isinstance(spec.default, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return f'{spec.name} must be a number ({spec.unit})'
        if not math.isfinite(value) or not spec.lo <= value <= spec.hi:
            return f'{spec.name} = {excerpt(value)} {spec.unit} is outside [{spec.lo:g}, {spec.hi:g}]'
        if value != 0 and abs(value) < MIN_DOUBLE_MAGNITUDE:
            return (f'{spec.name} = {value:g} {spec.unit}: a double parameter is 0 or at least '
                    f'{MIN_DOUBLE_MAGNITUDE:g} in magnitude (smaller values do not survive ros2 param dump / load)')
        return None
    if not isinstance(value, str):
        return f'{spec.name} must be a string'
    if spec.choices and value not in spec.choices:
        return f'{spec.name} = {excerpt(value)}: expected one of {", ".join(spec.choices)}'
    if spec.name == 'frame_id' and not _FRAME.match(value):
        return f"frame_id {excerpt(value)} must be non-empty, without spaces and not start with '/'"
    if spec.name == 'hardware_id' and (len(value) > MAX_TEXT or not value.isprintable()):
        return f'hardware_id {excerpt(value)} must be printable text of at most {MAX_TEXT} characters'
    if spec.name == 'vessel' and (len(value) > 4096 or '\0' in value):
        return f'vessel {excerpt(value)} is not a usable path'
    return None


def check(values: Mapping[str, Any], changed: Iterable[str] | None = None,
          load: bool = True) -> tuple[list[str], Vessel | None]:
    """Reasons (list of str, empty if valid) why the full parameter set ``values`` is invalid.

    ``changed``: names being set now (default: all); only those are checked one by one, the cross-parameter
    rules always. The vessel file is loaded only when 'vessel' is among ``changed`` and ``load`` is true
    (the running node loads it off its executor thread instead, :mod:`.vessel_loader`); the loaded vessel is
    returned so the caller need not load it twice: (reasons, vessel or None).

    Parameters
    ----------
    values : mapping
        {parameter name: value}, every parameter, in its unit (:data:`SPECS`).
    changed : iterable of str, optional
        The names being set now (None: all).
    load : bool
        Load the vessel file when 'vessel' is among ``changed``.

    Returns
    -------
    reasons : list of str
        One bounded line per fault (empty: valid).
    vessel : rollyaw_ros.core.vessel.Vessel or None
        The loaded vessel, when it was loaded.
    """
    changed = set(values) if changed is None else set(changed)
    reasons = []
    for name in sorted(changed):
        if name not in BY_NAME:
            continue
        reason = _check_one(BY_NAME[name], values[name])
        if reason:
            reasons.append(reason)
    if reasons:
        return [bounded(r) for r in reasons], None
    if values['roll_limit_angle'] < values['roll_warning_angle']:
        reasons.append(f'roll_limit_angle {values["roll_limit_angle"]:g} rad must be >= roll_warning_angle '
                       f'{values["roll_warning_angle"]:g} rad')
    if values['exceedance_error_probability'] < values['exceedance_warning_probability']:
        reasons.append(f'exceedance_error_probability {values["exceedance_error_probability"]:g} must be >= '
                       f'exceedance_warning_probability {values["exceedance_warning_probability"]:g}')
    if values['motion_min_window'] > values['motion_window']:
        reasons.append(f'motion_min_window {values["motion_min_window"]:g} s must be <= motion_window '
                       f'{values["motion_window"]:g} s')
    if values['sea_min_window'] > values['sea_window']:
        reasons.append(f'sea_min_window {values["sea_min_window"]:g} s must be <= sea_window '
                       f'{values["sea_window"]:g} s')
    if values['quiescence_window'] > values['quiescence_horizon']:
        reasons.append(f'quiescence_window {values["quiescence_window"]:g} s must be <= quiescence_horizon '
                       f'{values["quiescence_horizon"]:g} s')
    if values['sea_state_source'] == 'imu' and values['sea_mode'] == 'regular':
        reasons.append('sea_state_source imu needs sea_mode auto or spectral (the IMU estimate is a spectral sea)')
    if forecast_rows(values['forecast_horizon'], values['forecast_step']) > MAX_FORECAST_ROWS:
        reasons.append(f'forecast_horizon / forecast_step gives more than {MAX_FORECAST_ROWS} rows')
    vessel = None
    if not reasons and changed & {'vessel', 'vessel_dirs'}:
        why = outside_vessel_dirs(values['vessel'], values['vessel_dirs'])
        if why:
            reasons.append(why)
    if 'vessel' in changed and not reasons and load:
        try:
            vessel = load_vessel(resolve_vessel_path(values['vessel']), max_bytes=values['vessel_max_bytes'],
                                 allow=vessel_dirs_rule(values['vessel_dirs']))
        except VesselError as exc:
            reasons.append(f'vessel: {exc}')
    return [bounded(r) for r in reasons], vessel


def vessel_dirs_rule(dirs: Sequence[str]) -> Callable[[str], str | None]:
    """The ``allow`` check of :func:`~rollyaw_ros.io.vessel_file.load_vessel` for ``vessel_dirs``.

    Every file a vessel file reads (itself, its coefficient CSV) must lie inside them.

    Parameters
    ----------
    dirs : sequence of str
        The ``vessel_dirs`` entries.

    Returns
    -------
    callable
        path -> None when it is inside one of ``dirs``, else the reason (:func:`outside_vessel_dirs`).
    """
    return lambda path: outside_vessel_dirs(path, dirs)


def outside_vessel_dirs(value: str, dirs: Sequence[str]) -> str | None:
    """None when the vessel file ``value`` resolves inside one of ``dirs``, else the reason.

    Symbolic links are followed; the file itself is never opened here. A name that resolves nowhere gives the
    not-found reason of :func:`~rollyaw_ros.io.vessel_file.resolve_vessel_path`.

    Parameters
    ----------
    value : str
        The ``vessel`` parameter: a path or a bare name.
    dirs : sequence of str
        The ``vessel_dirs`` entries.

    Returns
    -------
    str or None
        None when inside, else a bounded reason that names the paths, never the file's content.
    """
    try:
        path = os.path.realpath(resolve_vessel_path(value))
    except VesselError as exc:
        return f'vessel: {exc}'
    if os.path.isabs(str(value)) or os.path.exists(str(value)):
        shown = value
    else:
        shown = path
    for d in vessel_directories(dirs):
        base = os.path.realpath(d)
        if os.path.commonpath([path, base]) == base:
            return None
    return (f'vessel {path_text(shown)}: outside vessel_dirs ({", ".join(path_text(d) for d in dirs)}); the node '
            'loads vessel files only from those directories (vessel_dirs is set at start-up)')


def forecast_rows(horizon: float, step: float) -> int:
    """The number of forecast rows at step, 2 step, ... <= horizon.

    Parameters
    ----------
    horizon, step : float
        Longest forecast offset and the rows' spacing, s (step <= 0: no rows).

    Returns
    -------
    int
        The row count.
    """
    return int(math.floor(horizon / step + 1e-9)) if step > 0 else 0


def case_and_threshold(values: Mapping[str, Any]) -> tuple[str | None, float | None]:
    """(case, threshold) for the core: ('C', None) for a lettered case, (None, 0.05) for custom.

    Parameters
    ----------
    values : mapping
        The parameter set (``case``, ``threshold``, dimensionless).

    Returns
    -------
    tuple
        (case or None, threshold or None).
    """
    return (None, float(values['threshold'])) if values['case'] == 'custom' else (values['case'], None)


def filter_config(values: Mapping[str, Any],
                  kind: str | None = None) -> SpectralFilterConfig | GroupFilterConfig:
    """The configuration of the filter ``kind`` (default ``values['filter_model']``) from a parameter set.

    Its own class (SpectralFilterConfig or GroupFilterConfig), validated; the parameters that set one of its
    fields do (:data:`FILTER_FIELDS`: noise densities squared to PSDs), every other field keeps the class's
    default.

    Parameters
    ----------
    values : mapping
        The parameter set, in the parameters' units.
    kind : str, optional
        'spectral' or 'group' (None: ``values['filter_model']``).

    Returns
    -------
    SpectralFilterConfig or GroupFilterConfig
        The validated configuration (SI).
    """
    config = config_for(values['filter_model'] if kind is None else kind)
    own = {f.name for f in fields(config)}
    return replace(config, **{field: convert(values[name]) for name, (field, convert) in FILTER_FIELDS.items()
                              if field in own}).validated()


def load_params(path: str | None) -> tuple[dict[str, Any], Vessel | None]:
    """The node's parameter values from a ROS 2 params file, defaults for the rest, checked.

    The file's ``rollyaw_node: ros__parameters:``, ``/**``, or any single node's block (None: the defaults);
    checked by :func:`check` (the vessel loaded). Returns (values, vessel); InputError with the reason.

    Parameters
    ----------
    path : str or None
        The params file (None: the defaults).

    Returns
    -------
    values : dict
        {parameter name: value}, in the parameters' units.
    vessel : rollyaw_ros.core.vessel.Vessel or None
        The loaded vessel.

    Raises
    ------
    InputError
        Unreadable, not a parameters file, unknown or invalid parameters (one bounded line).
    """
    from ..core.errors import InputError
    from ..io.files import keys_text, read_text_limited
    from ..io.safe_yaml import ROS_LOADERS, load_yaml
    shown = path_text(path) if path else 'defaults'
    text = read_text_limited(path, InputError, 'parameters file') if path else ''
    doc = load_yaml(text, shown, InputError, ROS_LOADERS[0]) if path else {}    # typed as the node's rcl types it
    values = defaults()
    if doc:
        if not isinstance(doc, dict):
            raise InputError(f'{shown}: not a ROS 2 parameters file')
        block = doc.get('rollyaw_node') or doc.get('/**') or next(iter(doc.values()))
        given = (block or {}).get('ros__parameters', {}) if isinstance(block, dict) else {}
        if not isinstance(given, dict):
            raise InputError(f'{shown}: ros__parameters must be a mapping')
        unknown = sorted(set(given) - set(values) - {'use_sim_time'}, key=str)
        if unknown:
            raise InputError(bounded(f'{shown}: unknown parameters {keys_text(unknown)}'))
        values.update({k: v for k, v in given.items() if k in values})
    reasons, vessel = check(values)
    if reasons:
        raise InputError(bounded(f'{shown}: invalid parameters: ' + '; '.join(reasons)))
    return values, vessel
