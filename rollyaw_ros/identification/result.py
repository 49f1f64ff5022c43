"""The estimate one window gives: :class:`SeaStateEstimate` (frozen; scalars with units in their names)."""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

NAN = math.nan

# field -> column name with its unit suffix (test/test_unit_names.py); dimensionless names have none.
COLUMNS = {
    'time_s': 't_s', 'valid': 'valid', 'reason': 'reason', 'window_s': 'window_s', 'samples': 'samples',
    'hs_m': 'hs_m', 'hs_sigma_m': 'hs_sigma_m', 'tp_s': 'tp_s', 'tp_sigma_s': 'tp_sigma_s',
    'gamma': 'gamma', 'gamma_sigma': 'gamma_sigma', 'hs_in_table_m': 'hs_in_table_m',
    'response_peak_omega_rad_per_s': 'response_peak_omega_rad_per_s',
    'yaw_response_peak_omega_rad_per_s': 'yaw_response_peak_omega_rad_per_s',
    'roll_natural_omega_rad_per_s': 'roll_natural_omega_rad_per_s',
    'roll_natural_omega_sigma_rad_per_s': 'roll_natural_omega_sigma_rad_per_s',
    'roll_damping_ratio': 'roll_damping_ratio', 'roll_damping_ratio_sigma': 'roll_damping_ratio_sigma',
    'roll_damping_extra_ratio': 'roll_damping_extra_ratio',
    'gm_m': 'gm_m', 'gm_sigma_m': 'gm_sigma_m', 'gm_file_m': 'gm_file_m', 'gm_change': 'gm_change',
    'gm_change_sigma': 'gm_change_sigma', 'stability': 'stability', 'stability_message': 'stability_message',
    'roll_std_rad': 'roll_std_rad', 'heel_rad': 'heel_rad', 'roll_noise_std_rad': 'roll_noise_std_rad',
    'signal_to_noise': 'signal_to_noise', 'out_of_table_fraction': 'out_of_table_fraction',
    'degrees_of_freedom': 'degrees_of_freedom', 'segment_s': 'segment_s', 'fit_evaluations': 'fit_evaluations',
    'sample_interval_s': 'sample_interval_s', 'missing_time_s': 'missing_time_s',
    'roll_natural_period_s': 'roll_natural_period_s', 'roll_natural_period_sigma_s': 'roll_natural_period_sigma_s',
    'roll_significant_amplitude_rad': 'roll_significant_amplitude_rad', 'roll_tz_s': 'roll_tz_s',
}

# The columns that need no vessel file (the roll's own statistics and the acquisition); every other estimate
# (hs, tp, gamma, the natural frequency and damping, GM) is read through the vessel's RAO (docs/seastate.md,
# 'A ship with no vessel file').
VESSEL_FREE = ('t_s', 'window_s', 'samples', 'response_peak_omega_rad_per_s', 'yaw_response_peak_omega_rad_per_s',
               'roll_std_rad', 'heel_rad', 'roll_noise_std_rad', 'signal_to_noise', 'degrees_of_freedom', 'segment_s',
               'sample_interval_s', 'missing_time_s', 'roll_significant_amplitude_rad', 'roll_tz_s')


@dataclass(frozen=True)
class SeaStateEstimate:
    """What a window of IMU roll (and yaw) tells about the sea and the ship's stability (SI).

    ``valid`` (bool) and ``reason`` (why not, or '') are about the sea state (hs_m, tp_s, gamma); the GM
    has its own verdict ``stability`` ('ok' | 'warn' | 'unknown') with the evidence in ``stability_message``
    (:mod:`~rollyaw_ros.identification.stability`). Sigmas are one standard deviation (Godambe/Fisher of the
    Whittle likelihood, :mod:`~rollyaw_ros.identification.fit`); NaN where not estimated. ``gm_change`` is the
    fraction GM / GM_file - 1. ``hs_in_table_m`` is 4 sqrt(m0) of the fitted JONSWAP inside the vessel's table
    (what the ship can see), ``hs_m`` the whole spectrum's. ``roll_damping_ratio`` is the total linear-equivalent
    roll damping at the natural frequency as a fraction of critical, ``roll_damping_extra_ratio`` the part
    beyond the vessel file's (its quadratic damping linearized stochastically at the estimated sea).
    ``response_peak_omega_rad_per_s``: the plain peak of the measured roll spectrum inside the table (the
    regular-wave mode). ``spectra``: arrays for plots (omega, measured and model spectra), not a column.
    ``gm_candidates``: {method: (gm_m, gm_sigma_m)} of every GM estimate the window gave ('whittle', 'transfer',
    'combined'; the one of the ``gm_method`` option is ``gm_m``), not a column; ``gm_doubts``: {method: why its
    GM cannot be judged whatever its sigma, or ''} (the model-adequacy rules of docs/seastate.md), not a column.

    Attributes
    ----------
    time_s : float
        Time of the estimate (the window's end), s.
    valid : bool
        True when the sea state (hs_m, tp_s, gamma) was estimated.
    reason : str
        Why not (one line), '' when valid.
    window_s : float
        Span of IMU data in the window, s.
    samples : int
        IMU samples in the window.
    hs_m, hs_sigma_m : float
        Significant wave height of the fitted JONSWAP and its one sigma, m.
    tp_s, tp_sigma_s : float
        Peak period and its one sigma, s.
    gamma, gamma_sigma : float
        JONSWAP peak enhancement and its one sigma (NaN when held fixed), dimensionless.
    hs_in_table_m : float
        4 sqrt(m0) of the fitted spectrum inside the vessel's frequency table, m.
    response_peak_omega_rad_per_s, yaw_response_peak_omega_rad_per_s : float
        Peak of the measured roll (yaw) spectrum inside the table, rad/s.
    roll_natural_omega_rad_per_s, roll_natural_omega_sigma_rad_per_s : float
        Roll natural frequency and its one sigma, rad/s.
    roll_damping_ratio, roll_damping_ratio_sigma : float
        Total linear-equivalent roll damping at the natural frequency and its one sigma, fraction of critical.
    roll_damping_extra_ratio : float
        The part of the roll damping beyond the vessel file's, fraction of critical.
    gm_m, gm_sigma_m : float
        Estimated metacentric height and its one sigma, m.
    gm_file_m : float
        The vessel file's metacentric height, m.
    gm_change, gm_change_sigma : float
        GM / GM_file - 1 and its one sigma, dimensionless.
    stability : str
        The GM verdict, 'ok' | 'warn' | 'unknown'.
    stability_message : str
        The evidence of the verdict (one line).
    roll_std_rad : float
        Standard deviation of the detrended roll, rad.
    heel_rad : float
        Mean roll (heel) over the window, rad.
    roll_noise_std_rad : float
        Standard deviation of the roll sensor noise from the noise floor, rad.
    signal_to_noise : float
        Roll response energy above the noise over the noise's in the table band, dimensionless.
    out_of_table_fraction : float
        Response energy just outside the table over that inside, dimensionless.
    degrees_of_freedom : float
        Equivalent degrees of freedom of the Welch estimate, dimensionless.
    segment_s : float
        Welch segment length, s.
    fit_evaluations : int
        Likelihood evaluations of the fit.
    sample_interval_s : float
        Interval of the uniform record the window was resampled to, s.
    missing_time_s : float
        Time of the window without a roll sample, s.
    roll_natural_period_s, roll_natural_period_sigma_s : float
        Roll natural period 2 pi / wn and its one sigma, s.
    roll_significant_amplitude_rad : float
        2 sqrt(m0) of the measured roll spectrum less its noise floor (single amplitude), rad.
    roll_tz_s : float
        Mean zero-upcrossing period 2 pi sqrt(m0 / m2) of the measured roll, s.
    spectra : dict or None
        Arrays for plots (omega in rad/s, measured and model spectra in rad^2 s/rad), not a column.
    gm_candidates : dict or None
        {method: (gm_m, gm_sigma_m)} of every GM estimate of the window, m; not a column.
    gm_doubts : dict or None
        {method: why its GM cannot be judged, or ''}; not a column.
    diagnostics : dict or None
        Fit diagnostics (transfer chi^2 per dof, transfer bins, the Whittle fit's wn in rad/s, whether the sea
        state was refitted); not a column.
    heading_used : bool
        The fit had the heading (yaw) as well as the roll; False: the roll alone (no yaw in the window, too many
        gaps in it, or ``use_yaw`` off); not a column.
    """

    time_s: float = NAN
    valid: bool = False
    reason: str = ''
    window_s: float = 0.0
    samples: int = 0
    hs_m: float = NAN
    hs_sigma_m: float = NAN
    tp_s: float = NAN
    tp_sigma_s: float = NAN
    gamma: float = NAN
    gamma_sigma: float = NAN
    hs_in_table_m: float = NAN
    response_peak_omega_rad_per_s: float = NAN
    yaw_response_peak_omega_rad_per_s: float = NAN
    roll_natural_omega_rad_per_s: float = NAN
    roll_natural_omega_sigma_rad_per_s: float = NAN
    roll_damping_ratio: float = NAN
    roll_damping_ratio_sigma: float = NAN
    roll_damping_extra_ratio: float = NAN
    gm_m: float = NAN
    gm_sigma_m: float = NAN
    gm_file_m: float = NAN
    gm_change: float = NAN
    gm_change_sigma: float = NAN
    stability: str = 'unknown'
    stability_message: str = ''
    roll_std_rad: float = NAN
    heel_rad: float = NAN
    roll_noise_std_rad: float = NAN
    signal_to_noise: float = NAN
    out_of_table_fraction: float = NAN
    degrees_of_freedom: float = NAN
    segment_s: float = NAN
    fit_evaluations: int = 0
    sample_interval_s: float = NAN
    missing_time_s: float = NAN
    roll_natural_period_s: float = NAN
    roll_natural_period_sigma_s: float = NAN
    roll_significant_amplitude_rad: float = NAN
    roll_tz_s: float = NAN
    spectra: dict = None
    gm_candidates: dict = None
    gm_doubts: dict = None
    diagnostics: dict = None
    heading_used: bool = True

    @property
    def from_roll_alone(self) -> bool:
        """Whether a valid fit had no heading (:attr:`heading_used` False): the roll spectrum alone.

        Alone it trades the sea against the ship (Hs, Tp and GM), so the node reports such an estimate but does
        not run on it or calibrate from it (docs/any_ship.md, *A record of the roll alone*).
        """
        return self.valid and not self.heading_used

    def columns(self) -> dict[str, float | int | bool | str]:
        """{name_with_unit: value} of every scalar field (the CLI's columns, the node's diagnostic keys)."""
        return {COLUMNS[f.name]: getattr(self, f.name) for f in fields(self) if f.name in COLUMNS}


def column_names() -> list[str]:
    """The names :meth:`SeaStateEstimate.columns` returns, in order."""
    return [COLUMNS[f.name] for f in fields(SeaStateEstimate) if f.name in COLUMNS]
