"""Settings of the roll-yaw filters, one class per filter (issue 22; docs/kalman.md, "Configuration"), all SI.

* :class:`GroupFilterConfig` -- :class:`~rollyaw_ros.estimation.group_filter.GroupFilter` (issue 5);
* :class:`SpectralFilterConfig` -- :class:`~rollyaw_ros.estimation.spectral_filter.SpectralFilter` (issue 12);
* both inherit the fields they share from :class:`FilterConfigBase` (measurement noise, gate, heading prior).

Each field's unit, meaning and bounds are written once, in its dataclass metadata (:func:`setting`), and one
validator (:meth:`FilterConfigBase.validated`) checks every field of every class against them: a number,
finite, inside its bounds, a whole number where the field is an ``int``; the message names the class and the
field. :func:`config_bounds` gives the bounds as text (the docs table).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import TYPE_CHECKING, Any, ClassVar

from ..core.errors import InputError, excerpt

if TYPE_CHECKING:
    from dataclasses import Field
    from typing import TypeVar

    _Config = TypeVar('_Config', bound='FilterConfigBase')


def setting(default: float, unit: str, doc: str, lo: float | None = None, hi: float | None = None,
            lo_open: bool = False, hi_open: bool = False) -> Any:
    """A configuration field with its unit, meaning and bounds in its metadata.

    ``default``, ``unit``, ``doc``, bounds ``lo`` / ``hi`` (None: unbounded; ``*_open``: the bound itself is
    excluded). An ``int`` default makes it a whole-number field.

    Parameters
    ----------
    default : float or int
        The default value, in ``unit``; an ``int`` makes a whole-number field.
    unit : str
        The unit ('rad', 's', 'rad^2/s^3', ...; '-' dimensionless).
    doc : str
        What the field means (the docs table).
    lo, hi : float or None
        Bounds, in ``unit``; None: unbounded.
    lo_open, hi_open : bool
        True: the bound itself is excluded.

    Returns
    -------
    dataclasses.Field
        The field (typed ``Any`` so that it can stand for the default in a dataclass body).
    """
    return field(default=default, metadata=dict(unit=unit, doc=doc, lo=lo, hi=hi, lo_open=lo_open, hi_open=hi_open,
                                                integer=isinstance(default, int) and not isinstance(default, bool)))


def _bounds_text(meta):
    lo, hi = meta['lo'], meta['hi']
    if meta['integer']:
        return f'a whole number in [{lo:g}, {hi:g}]'
    if lo is not None and hi is not None:
        return f"in {'(' if meta['lo_open'] else '['}{lo:g}, {hi:g}{')' if meta['hi_open'] else ']'}"
    if lo is not None:
        return f"{'>' if meta['lo_open'] else '>='} {lo:g}"
    if hi is not None:
        return f"{'<' if meta['hi_open'] else '<='} {hi:g}"
    return 'finite'


def _inside(value, meta):
    lo, hi = meta['lo'], meta['hi']
    if lo is not None and (value <= lo if meta['lo_open'] else value < lo):
        return False
    return not (hi is not None and (value >= hi if meta['hi_open'] else value > hi))


def check_setting(owner: str, f: Field, value: object) -> float | int:
    """``value`` of field ``f`` of class ``owner`` checked against its bounds and converted.

    ``f`` is a dataclass field made by :func:`setting`; the value becomes a float, or an int for a whole-number
    field; InputError naming ``owner.field`` otherwise.

    Parameters
    ----------
    owner : str
        The class name, for the message.
    f : dataclasses.Field
        A field made by :func:`setting`.
    value : object
        The value to check, in the field's unit.

    Returns
    -------
    float or int
        The value converted.

    Raises
    ------
    InputError
        When the value is not a number, not finite, not whole for a whole-number field, or out of its bounds.
    """
    name, meta = f'{owner}.{f.name}', f.metadata
    if isinstance(value, bool):
        raise InputError(f'{name} must be a number, got {value!r}')
    try:
        number = float(value)
    except (TypeError, ValueError, OverflowError):
        raise InputError(f'{name} must be a number, got {excerpt(value)}') from None
    if not math.isfinite(number):
        raise InputError(f'{name} must be finite, got {number!r}')
    if meta['integer'] and number != int(number):
        raise InputError(f'{name} must be {_bounds_text(meta)}, got {number:g}')
    if not _inside(number, meta):
        raise InputError(f'{name} must be {_bounds_text(meta)}, got {number:g}')
    return int(number) if meta['integer'] else number


@dataclass
class FilterConfigBase:
    """The settings both filters use: measurement noise, the innovation gate, the mean heading's prior.

    Attributes
    ----------
    roll_sigma : float
        Roll measurement noise std, rad; > 0.
    yaw_sigma : float
        Heading measurement noise std, rad; > 0.
    gate_probability : float
        Innovations with NIS > chi2(k).ppf(p) are rejected (1: no gate), dimensionless; in (0, 1].
    initial_heading_sigma : float
        (diffuse) prior std of the mean heading at the first fix, rad; > 0.
    """

    kind: ClassVar[str] = ''

    roll_sigma: float = setting(math.radians(0.5), 'rad', 'roll measurement noise std', lo=0.0, lo_open=True)
    yaw_sigma: float = setting(math.radians(0.5), 'rad', 'heading measurement noise std', lo=0.0, lo_open=True)
    gate_probability: float = setting(0.999, '-', 'innovations with NIS > chi2(k).ppf(p) are rejected (1: no gate)',
                                      lo=0.0, hi=1.0, lo_open=True)
    initial_heading_sigma: float = setting(1.0, 'rad', '(diffuse) prior std of the mean heading at the first fix',
                                           lo=0.0, lo_open=True)

    def validated(self: _Config) -> _Config:
        """A copy with every field checked and converted (InputError, a ValueError, naming the field)."""
        out = replace(self)
        for f in fields(self):
            setattr(out, f.name, check_setting(type(self).__name__, f, getattr(self, f.name)))
        return out


@dataclass
class GroupFilterConfig(FilterConfigBase):
    """Settings of :class:`~rollyaw_ros.estimation.group_filter.GroupFilter` (the group model, issue 5).

    Attributes
    ----------
    roll_sigma, yaw_sigma, gate_probability, initial_heading_sigma : float
        The shared settings of :class:`FilterConfigBase` (rad, dimensionless, rad).
    roll_accel_psd : float
        White noise on roll acceleration X4'', rad^2/s^3; >= 0.
    yaw_accel_psd : float
        White noise on yaw acceleration X6'', rad^2/s^3; >= 0.
    wave_psd : float
        Diffusion of each wave state (slow phase/amplitude drift), m^2/s; >= 0.
    heading_time_constant : float
        Low-pass time constant that defines the mean heading, s; > 0.
    initial_window : float
        The initial covariance holds the noise response of this window, s; >= 0.
    """

    kind: ClassVar[str] = 'group'

    roll_accel_psd: float = setting(1e-6, 'rad^2/s^3', 'white noise on roll acceleration X4\'\'', lo=0.0)
    yaw_accel_psd: float = setting(1e-8, 'rad^2/s^3', 'white noise on yaw acceleration X6\'\'', lo=0.0)
    wave_psd: float = setting(1e-6, 'm^2/s', 'diffusion of each wave state (slow phase/amplitude drift)', lo=0.0)
    heading_time_constant: float = setting(120.0, 's', 'low-pass time constant that defines the mean heading',
                                           lo=0.0, lo_open=True)
    initial_window: float = setting(60.0, 's', 'the initial covariance holds the noise response of this window',
                                    lo=0.0)


@dataclass
class SpectralFilterConfig(FilterConfigBase):
    """Settings of :class:`~rollyaw_ros.estimation.spectral_filter.SpectralFilter` (issue 12).

    Attributes
    ----------
    roll_sigma, yaw_sigma, gate_probability, initial_heading_sigma : float
        The shared settings of :class:`FilterConfigBase` (rad, dimensionless, rad).
    components : int
        Wave components of a spectral sea (a regular wave has one), dimensionless; a whole number in [1, 16].
    placement_power : float
        Cells at equal quantiles of (response spectrum)^this, dimensionless; > 0.
    cell_bandwidth : float
        Bandwidth of a spectral-sea component / the width of its cell, dimensionless; > 0.
    wave_bandwidth : float
        Bandwidth of a regular-wave component (slow phase drift), 1/s; > 0.
    free_mode_damping : float
        Bandwidth of the free roll-mode component / its frequency, and the roll damping ratio added to the prior
        RAO, dimensionless; > 0.
    free_mode_sigma : float
        Prior std of the free roll mode, rad; > 0.
    max_roll_std : float
        Cap on a component's prior roll std (linear RAO at resonance), rad; > 0.
    variance_floor : float
        Lowest variance a component adapts to, rad^2; > 0.
    heel_psd : float
        Random walk of the roll bias (static heel), rad^2/s; >= 0.
    initial_heel_sigma : float
        Prior std of the heel, rad; > 0.
    turn_accel_psd : float
        White noise on the heading acceleration (course changes), rad^2/s^3; >= 0.
    initial_turn_sigma : float
        Prior std of the turn rate, rad/s; > 0.
    yaw_freedom : float
        Yaw variance of its own, per unit of the RAO-coupled yaw variance, dimensionless; >= 0.
    adapt_time : float
        Time constant of the component-variance adaptation (0: off), s; >= 0.
    nis_time : float
        Time constant of the innovation-matching noise scales (0: off), s; >= 0.
    frequency_time : float
        Time constant of the component-frequency tracking (0: off), s; >= 0.
    frequency_range : float
        A regular-wave component tracks within +-this of its frequency (the free mode within twice it); spectral
        ones within their cell, dimensionless; >= 0.
    adapt_horizon : float
        The noise scales calibrate the forecast this far ahead, s; >= 0.
    adapt_max : float
        Noise scales stay in [1/adapt_max, adapt_max], dimensionless; >= 1.
    nis_clip : float
        Innovations enter the adaptation clipped to this NIS, dimensionless; >= 1.
    inflate_after : int
        Gated updates in a row before the covariance is inflated, dimensionless; a whole number in [1, 1000].
    inflation_factor : float
        Covariance inflation per further gated update, dimensionless; >= 1.
    reset_after : int
        Gated updates in a row that reset the filter (last resort), dimensionless; a whole number in [1, 1e+06].
    estimate_calibration_time : float
        Averaging time of the innovations that scale the published estimate's variance (0: off), s; >= 0.
    heading_hold_weight : float
        The published mean heading's variance: the turn model's (0) to a held heading's actual (1), geometrically,
        dimensionless; in [0, 1].
    """

    kind: ClassVar[str] = 'spectral'

    components: int = setting(14, '-', 'wave components of a spectral sea (a regular wave has one)', lo=1, hi=16)
    placement_power: float = setting(0.3, '-', 'cells at equal quantiles of (response spectrum)^this',
                                     lo=0.0, lo_open=True)
    cell_bandwidth: float = setting(0.5, '-', 'bandwidth of a spectral-sea component / the width of its cell',
                                    lo=0.0, lo_open=True)
    wave_bandwidth: float = setting(5e-4, '1/s', 'bandwidth of a regular-wave component (slow phase drift)',
                                    lo=0.0, lo_open=True)
    free_mode_damping: float = setting(0.1, '-', 'bandwidth of the free roll-mode component / its frequency, and '
                                       'the roll damping ratio added to the prior RAO', lo=0.0, lo_open=True)
    free_mode_sigma: float = setting(math.radians(1.0), 'rad', 'prior std of the free roll mode',
                                     lo=0.0, lo_open=True)
    max_roll_std: float = setting(0.35, 'rad', "cap on a component's prior roll std (linear RAO at resonance)",
                                  lo=0.0, lo_open=True)
    variance_floor: float = setting(1e-10, 'rad^2', 'lowest variance a component adapts to', lo=0.0, lo_open=True)
    heel_psd: float = setting(1e-8, 'rad^2/s', 'random walk of the roll bias (static heel)', lo=0.0)
    initial_heel_sigma: float = setting(0.2, 'rad', 'prior std of the heel', lo=0.0, lo_open=True)
    turn_accel_psd: float = setting(1e-7, 'rad^2/s^3', 'white noise on the heading acceleration (course changes)',
                                    lo=0.0)
    initial_turn_sigma: float = setting(0.01, 'rad/s', 'prior std of the turn rate', lo=0.0, lo_open=True)
    yaw_freedom: float = setting(1.0, '-', 'yaw variance of its own, per unit of the RAO-coupled yaw variance',
                                 lo=0.0)
    adapt_time: float = setting(60.0, 's', 'time constant of the component-variance adaptation (0: off)', lo=0.0)
    nis_time: float = setting(60.0, 's', 'time constant of the innovation-matching noise scales (0: off)', lo=0.0)
    frequency_time: float = setting(30.0, 's', 'time constant of the component-frequency tracking (0: off)',
                                    lo=0.0)
    frequency_range: float = setting(0.1, '-', 'a regular-wave component tracks within +-this of its frequency '
                                     '(the free mode within twice it); spectral ones within their cell', lo=0.0)
    adapt_horizon: float = setting(5.0, 's', 'the noise scales calibrate the forecast this far ahead', lo=0.0)
    adapt_max: float = setting(100.0, '-', 'noise scales stay in [1/adapt_max, adapt_max]', lo=1.0)
    nis_clip: float = setting(25.0, '-', 'innovations enter the adaptation clipped to this NIS', lo=1.0)
    inflate_after: int = setting(2, '-', 'gated updates in a row before the covariance is inflated', lo=1, hi=1000)
    inflation_factor: float = setting(4.0, '-', 'covariance inflation per further gated update', lo=1.0)
    reset_after: int = setting(50, '-', 'gated updates in a row that reset the filter (last resort)',
                               lo=1, hi=1_000_000)
    estimate_calibration_time: float = setting(300.0, 's', "averaging time of the innovations that scale the "
                                               "published estimate's variance (0: off)", lo=0.0)
    heading_hold_weight: float = setting(0.5, '-', "the published mean heading's variance: the turn model's (0) "
                                         "to a held heading's actual (1), geometrically", lo=0.0, hi=1.0)


CONFIG_TYPES = {c.kind: c for c in (SpectralFilterConfig, GroupFilterConfig)}


def config_bounds(config_type: type[FilterConfigBase]) -> dict[str, tuple[str, str, str]]:
    """{field: (unit, bounds text, doc)} of a configuration class, in field order (the docs tables).

    Parameters
    ----------
    config_type : type
        A configuration class (:class:`GroupFilterConfig`, :class:`SpectralFilterConfig`).

    Returns
    -------
    dict
        {field name: (unit, bounds as text, meaning)}.
    """
    return {f.name: (f.metadata['unit'], _bounds_text(f.metadata), f.metadata['doc']) for f in fields(config_type)}


def own_config(config: FilterConfigBase | None, config_type: type[_Config]) -> _Config:
    """``config`` (None: the defaults) validated, if it is a ``config_type``; InputError otherwise.

    A filter never runs on another filter's settings.

    Parameters
    ----------
    config : FilterConfigBase or None
        The settings; None: the defaults of ``config_type``.
    config_type : type
        The configuration class the filter takes.

    Returns
    -------
    FilterConfigBase
        A validated copy, of type ``config_type``.

    Raises
    ------
    InputError
        When ``config`` is another class, or a field is out of its bounds.
    """
    if config is None:
        config = config_type()
    if not isinstance(config, config_type):
        raise InputError(f'the {config_type.kind} filter takes a {config_type.__name__}, got '
                         f'{type(config).__name__}')
    return config.validated()
