"""The resonance rule: how close the sea is to the ship's natural frequency and how large a roll it predicts."""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .levels import ERROR, OK, WARN

if TYPE_CHECKING:
    from ..core.seastate import MeasuredResponse
    from ..core.vessel import Vessel
    from .response import Response


@dataclass(frozen=True)
class Resonance:
    """The resonance rule's verdict.

    Attributes
    ----------
    level : int
        OK, WARN or ERROR (:mod:`.levels`).
    message : str
        The reason, one line (angles in deg).
    ratio : float
        omega / wn (at speed omega_e / wn; NaN for the data-driven model), dimensionless.
    roll_amplitude : float
        The predicted steady roll amplitude |Z4c| D (a spectral sea: the significant amplitude), rad.
    """

    level: int               # OK, WARN, ERROR
    message: str
    ratio: float             # omega / wn
    roll_amplitude: float    # predicted steady roll amplitude |Z4c| D, rad


def resonance(response: Response, amplitude: float, band: float, warning_angle: float,
              limit_angle: float) -> Resonance:
    """The resonance rule of a regular wave at rest: the band around wn and the predicted roll amplitude.

    WARN inside the band |omega/wn - 1| < band or when |Z4c| D > warning_angle, ERROR when
    |Z4c| D > limit_angle.

    Parameters
    ----------
    response : Response
        The response at the wave frequency (omega, wn rad/s; Z4c rad/m).
    amplitude : float
        Wave amplitude D, m.
    band : float
        Half-width of the resonance band in omega/wn, dimensionless.
    warning_angle, limit_angle : float
        Roll amplitudes of WARN and ERROR, rad.

    Returns
    -------
    Resonance
        The verdict.
    """
    ratio = response.omega / response.wn
    roll = abs(response.Z4c) * amplitude
    in_band = abs(ratio - 1.0) < band
    deg = math.degrees(roll)
    if roll > limit_angle:
        return Resonance(ERROR, f'predicted roll amplitude {deg:.1f} deg exceeds the limit '
                                f'{math.degrees(limit_angle):.1f} deg (omega/wn = {ratio:.3f})', ratio, roll)
    if roll > warning_angle:
        return Resonance(WARN, f'predicted roll amplitude {deg:.1f} deg exceeds the warning angle '
                               f'{math.degrees(warning_angle):.1f} deg (omega/wn = {ratio:.3f})', ratio, roll)
    if in_band:
        return Resonance(WARN, f'near resonance: omega/wn = {ratio:.3f} within +/-{band:g}; predicted roll '
                               f'amplitude {deg:.1f} deg', ratio, roll)
    return Resonance(OK, f'omega/wn = {ratio:.3f}; predicted roll amplitude {deg:.1f} deg', ratio, roll)


def spectral_resonance(response: Response, statistics: Mapping[str, float], warning_probability: float,
                       error_probability: float) -> Resonance:
    """The spectral-sea rule: the probability that |roll| exceeds the limit angle within the duration.

    ERROR when the probability that |roll| exceeds the limit angle at least once in the duration
    (``statistics['roll_exceedance_probability']``, Rice/Poisson, core.statistics) reaches
    ``error_probability``, WARN when it reaches ``warning_probability``. ``roll_amplitude`` is the significant
    roll amplitude 2 sqrt(m0); ``ratio`` the spectral peak (clamped to the table) over wn.

    Parameters
    ----------
    response : Response
        The response at the spectral peak (omega, wn rad/s).
    statistics : mapping
        ``roll_exceedance_probability`` (dimensionless), ``roll_significant_amplitude_rad`` (rad),
        ``angle_rad`` (rad), ``duration_s`` (s).
    warning_probability, error_probability : float
        Exceedance probabilities of WARN and ERROR, dimensionless.

    Returns
    -------
    Resonance
        The verdict (WARN when the probability is not finite).
    """
    ratio = response.omega / response.wn
    p = statistics['roll_exceedance_probability']
    sig = statistics['roll_significant_amplitude_rad']
    text = (f'P(|roll| > {math.degrees(statistics["angle_rad"]):.1f} deg within {statistics["duration_s"]:g} s) '
            f'= {p:.3g}; significant roll amplitude {math.degrees(sig):.1f} deg (peak omega/wn = {ratio:.3f})')
    if not math.isfinite(p):
        return Resonance(WARN, 'exceedance probability undefined: ' + text, ratio, sig)
    if p >= error_probability:
        return Resonance(ERROR, f'{text} reaches {error_probability:g}', ratio, sig)
    if p >= warning_probability:
        return Resonance(WARN, f'{text} reaches {warning_probability:g}', ratio, sig)
    return Resonance(OK, text, ratio, sig)


def underway_wave(vessel: Vessel, omega: float, amplitude: float, speed: float,
                  beta: float) -> tuple[float, float]:
    """(omega_e, predicted roll amplitude rad) of a regular wave met underway.

    A regular wave (``omega`` rad/s, ``amplitude`` m) met at ``speed`` (m/s) and relative heading ``beta``
    (rad): the encounter frequency |omega_e| and |Z4| D of the coupled RAO at speed and heading
    (:func:`rollyaw_ros.core.underway.underway_rao`; the coefficients held at the table's end beyond it).

    Parameters
    ----------
    vessel : rollyaw_ros.core.vessel.Vessel
        The model.
    omega : float
        Wave frequency, rad/s.
    amplitude : float
        Wave amplitude D, m.
    speed : float
        Speed through the water, m/s.
    beta : float
        Relative wave heading, rad.

    Returns
    -------
    tuple of float
        (|omega_e| rad/s, |Z4| D rad).
    """
    from ..core.underway import underway_rao
    z4, _, we = underway_rao(vessel, np.atleast_1d(float(omega)), speed, beta, out_of_range='clamp')
    return abs(float(we[0])), abs(complex(z4[0])) * amplitude


def encounter_resonance(omega_e: float, wn: float, roll: float, band: float, warning_angle: float,
                        limit_angle: float) -> Resonance:
    """The resonance rule of a regular wave met underway: synchronous roll and the predicted roll amplitude.

    The encounter frequency ``omega_e`` against the roll natural frequency ``wn`` (synchronous roll: WARN
    inside |omega_e/wn - 1| < band) and the predicted roll amplitude ``roll`` (rad) at speed against the two
    angles, as :func:`resonance` at rest.

    Parameters
    ----------
    omega_e, wn : float
        Encounter frequency and roll natural frequency, rad/s.
    roll : float
        Predicted roll amplitude at speed, rad.
    band : float
        Half-width of the band in omega_e/wn, dimensionless.
    warning_angle, limit_angle : float
        Roll amplitudes of WARN and ERROR, rad.

    Returns
    -------
    Resonance
        The verdict.
    """
    ratio = omega_e / wn
    deg = math.degrees(roll)
    if roll > limit_angle:
        return Resonance(ERROR, f'predicted roll amplitude {deg:.1f} deg exceeds the limit '
                                f'{math.degrees(limit_angle):.1f} deg (omega_e/wn = {ratio:.3f}, underway)', ratio,
                         roll)
    if roll > warning_angle:
        return Resonance(WARN, f'predicted roll amplitude {deg:.1f} deg exceeds the warning angle '
                               f'{math.degrees(warning_angle):.1f} deg (omega_e/wn = {ratio:.3f}, underway)', ratio,
                         roll)
    if abs(ratio - 1.0) < band:
        return Resonance(WARN, f'synchronous roll: encounter omega_e/wn = {ratio:.3f} within +/-{band:g}; predicted '
                               f'roll amplitude {deg:.1f} deg', ratio, roll)
    return Resonance(OK, f'omega_e/wn = {ratio:.3f} underway; predicted roll amplitude {deg:.1f} deg', ratio, roll)


def measured_resonance(response: MeasuredResponse, warning_angle: float, limit_angle: float) -> Resonance:
    """The resonance rule of the data-driven model (no sea state, no vessel model).

    The significant roll amplitude 2 sqrt(m0) of the measured roll response against the two angles; ``ratio``
    is NaN (no natural frequency is known without a model).

    Parameters
    ----------
    response : rollyaw_ros.core.seastate.MeasuredResponse
        The measured roll and yaw response (m0 rad^2, window_s s).
    warning_angle, limit_angle : float
        Roll amplitudes of WARN and ERROR, rad.

    Returns
    -------
    Resonance
        The verdict.
    """
    sig = 2.0 * math.sqrt(max(response.m0, 0.0))
    text = (f'significant roll amplitude {math.degrees(sig):.1f} deg measured over the last '
            f'{response.window_s:.0f} s (no sea state: the data-driven model)')
    if sig > limit_angle:
        return Resonance(ERROR, f'{text} exceeds the limit {math.degrees(limit_angle):.1f} deg', math.nan, sig)
    if sig > warning_angle:
        return Resonance(WARN, f'{text} exceeds the warning angle {math.degrees(warning_angle):.1f} deg', math.nan,
                         sig)
    return Resonance(OK, text, math.nan, sig)
