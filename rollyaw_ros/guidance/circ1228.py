"""The screening rules of IMO MSC.1/Circ.1228 (Revised guidance to the master for avoiding dangerous situations
in adverse weather and sea conditions, 11 January 2007), section 4.2, as pure vectorized functions.

Conventions (docs/underway.md): the encounter angle alpha of the circular (0 deg head sea, 90 deg waves from
starboard, 180 deg following sea), ship speed V in knots, ship length L in metres (between perpendiculars), the
wave period T_W and wave length lambda, the encounter period T_E and the natural roll period T_R in seconds.
Each rule, its source text and the bands this project states where the circular gives no figure are quoted in
docs/underway.md (*The Circ.1228 hazards*):

* 4.2.1 surf-riding and broaching-to: 135 deg < alpha < 225 deg and V > 1.8 sqrt(L) / cos(180 deg - alpha) kn
  (``rule='circular'``; ``rule='sector'``: V > 1.8 sqrt(L) kn in the same sector, the form the issue quotes);
* 4.2.2 successive high-wave attack: lambda > 0.8 L and H_s > 0.04 L, and T_E "nearly equal to double (i.e.,
  about 1.8-3.0 times)" T_W: 1.8 <= T_E / T_W <= 3.0 (the circular's own figures);
* 4.2.3.1 synchronous rolling: T_E "nearly equal to" T_R: |T_E / T_R - 1| <= ``band`` (no figure in the
  circular; 0.3 here, stated);
* 4.2.3.2 parametric rolling: T_E near T_R / 2 with a wave length near the ship's length:
  |T_E / (T_R / 2) - 1| <= ``band`` (0.3) and 0.8 <= lambda / L <= 1.2 (no figures in the circular; stated).

Every function takes numbers or arrays (broadcast) and returns booleans of the broadcast shape.
"""
from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError

SURF_RIDING_FACTOR = 1.8            # kn per sqrt(m), 4.2.1
SURF_SECTOR_DEG = (135.0, 225.0)    # 4.2.1, open interval
HIGH_WAVE_LENGTH_FRACTION = 0.8     # lambda > 0.8 L, 4.2.2.1
HIGH_WAVE_HEIGHT_FRACTION = 0.04    # H_s > 0.04 L, 4.2.2.1
HIGH_WAVE_PERIOD_RATIO = (1.8, 3.0)  # T_E / T_W, 4.2.2.2
SYNCHRONOUS_BAND = 0.3              # |T_E / T_R - 1|: ours (the circular: "nearly equal")
PARAMETRIC_BAND = 0.3               # |T_E / (T_R / 2) - 1|: ours
PARAMETRIC_WAVELENGTH = (0.8, 1.2)  # lambda / L: ours ("wave length near the ship's length")
RULES = ('circular', 'sector')


def _alpha(alpha_deg):
    return np.mod(np.asarray(alpha_deg, dtype=float), 360.0)


def surf_riding_speed(alpha_deg: ArrayLike, length_m: float, rule: str = 'circular') -> np.ndarray:
    """The speed above which 4.2.1 flags surf-riding and broaching-to at an encounter angle.

    1.8 sqrt(L) / cos(180 - alpha) (``'circular'``) or 1.8 sqrt(L) (``'sector'``) inside 135 < alpha < 225 deg;
    inf outside the sector.

    Parameters
    ----------
    alpha_deg : array_like
        Encounter angle of the circular, deg (0 head sea, 180 following sea).
    length_m : float
        Ship length between perpendiculars, m.
    rule : str
        ``'circular'`` or ``'sector'``.

    Returns
    -------
    numpy.ndarray
        The threshold speed, kn (inf outside the sector), the shape of ``alpha_deg``.

    Raises
    ------
    InputError
        When ``rule`` is not one of :data:`RULES`.
    """
    if rule not in RULES:
        raise InputError(f"surf-riding rule must be one of {', '.join(RULES)}, not {rule!r}")
    a = _alpha(alpha_deg)
    inside = (a > SURF_SECTOR_DEG[0]) & (a < SURF_SECTOR_DEG[1])
    base = SURF_RIDING_FACTOR * math.sqrt(float(length_m))
    if rule == 'sector':
        return np.where(inside, base, np.inf)
    c = np.cos(np.radians(180.0 - a))
    with np.errstate(divide='ignore'):
        return np.where(inside, base / np.where(inside, c, 1.0), np.inf)


def surf_riding(speed_kn: ArrayLike, alpha_deg: ArrayLike, length_m: float, rule: str = 'circular') -> np.ndarray:
    """4.2.1: True where the ship may surf-ride and broach (135 < alpha < 225 deg, V > :func:`surf_riding_speed`).

    Parameters
    ----------
    speed_kn : array_like
        Ship speed, kn.
    alpha_deg : array_like
        Encounter angle of the circular, deg.
    length_m : float
        Ship length between perpendiculars, m.
    rule : str
        ``'circular'`` or ``'sector'`` (:func:`surf_riding_speed`).

    Returns
    -------
    numpy.ndarray
        Booleans of the broadcast shape.
    """
    return np.asarray(speed_kn, dtype=float) > surf_riding_speed(alpha_deg, length_m, rule)


def successive_high_waves(encounter_period_s: ArrayLike, wave_period_s: ArrayLike, wavelength_m: ArrayLike,
                          hs_m: ArrayLike, length_m: float) -> np.ndarray:
    """4.2.2: True where lambda > 0.8 L, H_s > 0.04 L and 1.8 <= T_E / T_W <= 3.0.

    Parameters
    ----------
    encounter_period_s : array_like
        Encounter period T_E, s.
    wave_period_s : array_like
        Wave period T_W, s.
    wavelength_m : array_like
        Wave length lambda, m.
    hs_m : array_like
        Significant wave height H_s, m.
    length_m : float
        Ship length L, m.

    Returns
    -------
    numpy.ndarray
        Booleans of the broadcast shape.
    """
    te = np.asarray(encounter_period_s, dtype=float)
    ratio = te / np.asarray(wave_period_s, dtype=float)
    big = (np.asarray(wavelength_m, dtype=float) > HIGH_WAVE_LENGTH_FRACTION * length_m) & \
        (np.asarray(hs_m, dtype=float) > HIGH_WAVE_HEIGHT_FRACTION * length_m)
    return big & (ratio >= HIGH_WAVE_PERIOD_RATIO[0]) & (ratio <= HIGH_WAVE_PERIOD_RATIO[1])


def synchronous_roll(encounter_period_s: ArrayLike, roll_period_s: float, band: float = SYNCHRONOUS_BAND
                     ) -> np.ndarray:
    """4.2.3.1: True where |T_E / T_R - 1| <= ``band``.

    Parameters
    ----------
    encounter_period_s : array_like
        Encounter period T_E, s.
    roll_period_s : float
        Natural roll period T_R, s.
    band : float
        Relative band, dimensionless.

    Returns
    -------
    numpy.ndarray
        Booleans of the shape of ``encounter_period_s``.
    """
    return np.abs(np.asarray(encounter_period_s, dtype=float) / float(roll_period_s) - 1.0) <= float(band)


def parametric_roll(encounter_period_s: ArrayLike, roll_period_s: float, wavelength_m: ArrayLike, length_m: float,
                    band: float = PARAMETRIC_BAND, wavelength_band: tuple[float, float] = PARAMETRIC_WAVELENGTH
                    ) -> np.ndarray:
    """4.2.3.2: True where |T_E / (T_R / 2) - 1| <= ``band`` and lambda / L lies in ``wavelength_band``.

    Parameters
    ----------
    encounter_period_s : array_like
        Encounter period T_E, s.
    roll_period_s : float
        Natural roll period T_R, s.
    wavelength_m : array_like
        Wave length lambda, m.
    length_m : float
        Ship length L, m.
    band : float
        Relative band about T_R / 2, dimensionless.
    wavelength_band : tuple of float
        (low, high) of lambda / L, dimensionless.

    Returns
    -------
    numpy.ndarray
        Booleans of the broadcast shape.
    """
    te = np.asarray(encounter_period_s, dtype=float)
    near = np.abs(te / (0.5 * float(roll_period_s)) - 1.0) <= float(band)
    ratio = np.asarray(wavelength_m, dtype=float) / float(length_m)
    return near & (ratio >= wavelength_band[0]) & (ratio <= wavelength_band[1])


HAZARDS = ('synchronous_roll', 'parametric_roll', 'successive_high_waves', 'surf_riding')
