"""The node's per-wave-frequency results: RAO, natural frequencies and reduced model, LRU-cached.

Pure numerics (no ROS): the ROS shell asks :class:`ResponseCache` for the :class:`Response` at each new
wave frequency and publishes it. ``extra_b44`` (kg m^2/s) is linear roll damping added to the table's
B44 at every frequency: the equivalent linear damping of the vessel's quadratic roll damping at the current
sea state (:func:`rollyaw_ros.core.damping.equivalent_vessel` adds the same constant to the table's
``B44_visc`` column, so the results equal the core's on the equivalent vessel; :mod:`.sea_model`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property, lru_cache
from typing import TYPE_CHECKING

import numpy as np

from ..core.groups import classify, normalize, reduced_model, threshold_of

if TYPE_CHECKING:
    from ..core.groups import Group, ReducedModel
    from ..core.vessel import Vessel

OMEGA_DECIMALS = 9          # cache key: omega rounded to 1e-9 rad/s (and evaluated there)


@dataclass(frozen=True)
class Response:
    """Everything the node reports about one wave frequency (SI: rad/s, rad/m).

    The reduced model and its group are derived on first use (the diagnostics, at most once per frequency):
    the RAO is published first.

    Attributes
    ----------
    omega : float
        Wave frequency, rad/s.
    Z4c, Z6c : complex
        Coupled roll and yaw RAO (Eqs. 12, 13), rad/m.
    Z4, Z6 : complex
        Uncoupled roll and yaw RAO, rad/m.
    wn, wnR, wnI, wn4 : float
        Natural frequencies (Eqs. 28, 29, 31, 32), rad/s.
    rao_row : tuple
        The RAO row in the order of rollyaw_ros.ros.convert.RAO_FIELDS (rad/s, rad/m, rad).
    derive : callable or None
        (omega, extra_b44) -> (ReducedModel, group label), called on first use.
    extra_b44 : float
        Equivalent linear roll damping added to the table's B44, kg m^2/s.
    """

    omega: float
    Z4c: complex
    Z6c: complex
    Z4: complex
    Z6: complex
    wn: float
    wnR: float
    wnI: float
    wn4: float
    rao_row: tuple           # RAO row in the order of rollyaw_ros.ros.convert.RAO_FIELDS
    derive: object = field(default=None, repr=False, compare=False)   # (omega, extra) -> (ReducedModel, label)
    extra_b44: float = 0.0   # kg m^2/s: equivalent linear roll damping added to the table's B44

    @cached_property
    def _model_and_group(self):
        return self.derive(self.omega, self.extra_b44)

    @property
    def model(self) -> ReducedModel:
        """groups.ReducedModel at omega."""
        return self._model_and_group[0]

    @property
    def group(self) -> str:
        """Label of the table group with the same terms ('none' if no table row has them)."""
        return self._model_and_group[1]

    @property
    def terms(self) -> tuple:
        """The reduced model's terms (``ReducedModel.terms``)."""
        return self.model.terms

    @property
    def stability(self) -> str:
        """The reduced model's stability verdict (``ReducedModel.stability``)."""
        return self.model.stability

    @cached_property
    def character(self) -> tuple[str, ...]:
        """The model's plain-language facts (``ReducedModel.character``), computed once per frequency."""
        return tuple(self.model.character())


class _ScalarPath:
    """RAO (Eqs. 12, 13) and natural frequencies (Eqs. 28, 29, 31, 32) at one frequency, in plain floats.

    The same formulas as :func:`rollyaw_ros.core.rao.compute_rao` and
    :func:`rollyaw_ros.core.natfreq.natural_frequencies` on the same piecewise-cubic (PCHIP) interpolants as
    :meth:`rollyaw_ros.core.vessel.Vessel.coefficients`, evaluated for one frequency without numpy's per-call
    overhead on 1-element arrays (0.03 ms instead of 0.4 ms); the 2x2 system is solved by Cramer's rule.
    ``test_node_units`` checks it against the core to 1e-12 over the whole table.
    """

    def __init__(self, vessel):
        interp = vessel.interpolants()           # the core's own interpolants (one PPoly per column)
        self.names = tuple(interp)
        first = interp[self.names[0]]
        self.x = np.asarray(first.x, dtype=float)
        self.c = np.stack([interp[n].c for n in self.names], axis=-1)      # (4, intervals, columns)
        self.I44, self.I66, self.I46, self.C44 = (float(getattr(vessel, n)) for n in ('I44', 'I66', 'I46', 'C44'))
        self.lo, self.hi = float(self.x[0]), float(self.x[-1])

    def row(self, omega, extra_b44=0.0):
        w = min(max(omega, self.lo), self.hi)
        i = min(max(int(np.searchsorted(self.x, w, side='right')) - 1, 0), self.x.size - 2)
        dx = w - self.x[i]
        c = self.c[:, i, :]
        v = dict(zip(self.names, (((c[0] * dx + c[1]) * dx + c[2]) * dx + c[3]).tolist()))
        m44, m66, m46 = self.I44 + v['A44'], self.I66 + v['A66'], -self.I46 + v['A46']
        b44, b46, b66, c44 = v['B44'] + v['B44_visc'] + extra_b44, v['B46'], v['B66'], self.C44
        f4 = v['F4_abs'] * complex(math.cos(v['F4_arg']), math.sin(v['F4_arg']))
        f6 = v['F6_abs'] * complex(math.cos(v['F6_arg']), math.sin(v['F6_arg']))
        w2 = omega * omega
        h00 = complex(-w2 * m44 + c44, omega * b44)
        h01 = complex(-w2 * m46, omega * b46)
        h11 = complex(-w2 * m66, omega * b66)
        det = h00 * h11 - h01 * h01
        z4c, z6c = (f4 * h11 - h01 * f6) / det, (h00 * f6 - h01 * f4) / det
        z4, z6 = f4 / h00, f6 / h11
        det_m = m44 * m66 - m46 * m46
        wn = math.sqrt(c44 * m66 / det_m)
        wnr = math.sqrt((c44 * m66 + b44 * b66 - b46 * b46) / det_m)
        wni = math.sqrt(abs(b66 * c44 / (b66 * m44 + b44 * m66 - 2.0 * b46 * m46)))
        wn4 = math.sqrt(c44 / m44)
        return z4c, z6c, z4, z6, wn, wnr, wni, wn4


class ResponseCache:
    """RAO, natural frequencies and reduced model per wave frequency, LRU-cached per (vessel, threshold).

    Group labels are relative to a set of frequencies; here they are the labels over the vessel's table
    frequencies (classified once), and a frequency's group is the table group with its present terms.

    Parameters
    ----------
    vessel : rollyaw_ros.core.vessel.Vessel
        The model.
    case : str, optional
        Term-selection case ('A', 'B', 'C', 'full'; None: ``threshold``).
    threshold : float, optional
        Classification threshold on the normalized coefficients, dimensionless (with ``case`` None).
    maxsize : int
        Frequencies kept in the LRU cache.
    """

    def __init__(self, vessel: Vessel, case: str | None = None, threshold: float | None = None,
                 maxsize: int = 256) -> None:
        self.vessel = vessel
        self.case = case
        self.threshold = threshold_of(case, threshold)
        self.maxsize = int(maxsize)
        self._cached = lru_cache(maxsize=self.maxsize)(self._compute)
        self._classified = lru_cache(maxsize=32)(self._classify)
        self.table_labels, self.groups, _ = self._classified(0.0)
        self._scalar = _ScalarPath(vessel)

    def get(self, omega: float, extra_b44: float = 0.0) -> Response:
        """The :class:`Response` at ``omega`` (rad/s, validated: inside the table) with ``extra_b44``.

        Parameters
        ----------
        omega : float
            Wave frequency, rad/s (rounded to 1e-9 rad/s, the cache key).
        extra_b44 : float
            Linear roll damping added to B44, kg m^2/s.

        Returns
        -------
        Response
            The cached or computed response.
        """
        return self._cached(round(float(omega), OMEGA_DECIMALS), float(extra_b44))

    def groups_at(self, extra_b44: float = 0.0) -> tuple[Group, ...]:
        """The table's groups with ``extra_b44`` added to B44 (classified once per value).

        Parameters
        ----------
        extra_b44 : float
            Linear roll damping added to B44, kg m^2/s.

        Returns
        -------
        tuple of Group
            The groups of :func:`rollyaw_ros.core.groups.classify`.
        """
        return self._classified(float(extra_b44))[1]

    def _coefficients(self, omega, extra):
        coef = self.vessel.coefficients(omega)
        return replace(coef, B44=coef.B44 + extra, B44_visc=coef.B44_visc + extra) if extra else coef

    def _classify(self, extra):
        labels, groups = classify(normalize(self._coefficients(self.vessel.omega, extra)), self.threshold)
        return tuple(labels), tuple(groups), {g.terms: g.label for g in groups}

    @property
    def hits(self) -> int:
        """Cache hits so far."""
        return self._cached.cache_info().hits

    @property
    def misses(self) -> int:
        """Cache misses so far."""
        return self._cached.cache_info().misses

    def _derive(self, omega, extra=0.0):
        model = reduced_model(normalize(self._coefficients(np.atleast_1d(omega), extra)), 0, self.threshold)
        return model, self._classified(extra)[2].get(model.terms, 'none')

    def _compute(self, omega, extra=0.0):
        z4c, z6c, z4, z6, wn, wnr, wni, wn4 = self._scalar.row(omega, extra)
        row = (omega, abs(z4c), math.atan2(z4c.imag, z4c.real), abs(z6c), math.atan2(z6c.imag, z6c.real),
               abs(z4), abs(z6), wn, wnr, wni)
        return Response(omega=omega, Z4c=z4c, Z6c=z6c, Z4=z4, Z6=z6, wn=wn, wnR=wnr, wnI=wni, wn4=wn4,
                        rao_row=row, derive=self._derive, extra_b44=extra)
