"""Sway, roll and yaw hydrodynamic coefficients of a 3-D solution in this project's conventions (SI).

The one data type that the panel method (:mod:`rollyaw_ros.bem`: Capytaine's results through
:func:`~rollyaw_ros.bem.convention.from_capytaine`) and the file readers (:mod:`rollyaw_ros.io.wamit`) both
produce and :func:`rollyaw_ros.bem.assemble.roll_yaw_table` turns into a vessel's table. Conventions
(time factor e^{+i omega t}, axes, beam seas): :mod:`rollyaw_ros.bem.convention` and ``docs/bem.md``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

MODES = (2, 4, 6)          # sway, roll, yaw: the order of the mode axes below


@dataclass(frozen=True)
class HydroCoefficients:
    """Sway, roll and yaw (modes 2, 4, 6) coefficients in this project's conventions, SI.

    NaN rows where a mode was not in the dataset.

    Attributes
    ----------
    omega : numpy.ndarray
        Wave frequencies (F,), rad/s.
    added_mass, damping : numpy.ndarray
        (F, 3, 3), [j, k] the load in mode j from motion in mode k (kg, kg m, kg m^2; per s for damping).
    froude_krylov, diffraction : numpy.ndarray
        (F, 3) complex loads per metre of wave amplitude (N/m for sway, N m/m for roll and yaw), e^{+i omega t},
        beam seas.
    rho : float
        Water density, kg/m^3.
    g : float
        Acceleration of gravity, m/s^2.
    water_depth : float
        Water depth, m (inf: deep water).
    x_ref : float
        x of the yaw axis the loads refer to, m.
    info : dict
        Provenance of the numbers (source, rotation centre, ...), for reports.
    headings : numpy.ndarray
        Relative headings of ``excitation_h``, rad in [0, pi], or None.
    excitation_h : numpy.ndarray
        (F, headings, 3) total exciting loads at those headings (phase against the incident elevation at the
        yaw axis), or None.
    """

    omega: np.ndarray
    added_mass: np.ndarray
    damping: np.ndarray
    froude_krylov: np.ndarray
    diffraction: np.ndarray
    rho: float
    g: float
    water_depth: float
    x_ref: float
    info: dict = field(default_factory=dict)
    headings: np.ndarray = None
    excitation_h: np.ndarray = None

    @property
    def excitation(self) -> np.ndarray:
        """The beam-sea exciting loads, Froude-Krylov plus diffraction, (F, 3) complex, N/m and N m/m."""
        return self.froude_krylov + self.diffraction

    def mode(self, j: int) -> int:
        """The index of a mode on the mode axes.

        Parameters
        ----------
        j : int
            Mode number, 2 (sway), 4 (roll) or 6 (yaw).

        Returns
        -------
        int
            Its position in :data:`MODES`.
        """
        return MODES.index(j)
