"""The node's sea-state inputs without ROS: the spectral checks, the pair rule and the mode choice.

Two ways to give the sea (docs/node.md, *Sea state*):

* regular: ``wave/frequency`` (rad/s) and ``wave/amplitude`` D (m), checked by :mod:`.inputs`;
* spectral: ``wave/significant_height`` Hs (m) and ``wave/peak_period`` Tp (s), a JONSWAP sea with the
  ``gamma`` parameter; or ``wave/spectrum``, a tabulated one-sided spectrum (:func:`parse_spectrum`).

Pair rule (:class:`Pair`): the two inputs of a pair (frequency and amplitude; Hs and Tp) are applied
together. A changed value waits for its partner's next message (a repeated value is the partner's
confirmation) at most ``sea_pair_timeout`` s, then it is applied alone -- unless the partner has just sent
this cycle's value: its latest message came less than :data:`PAIR_WINDOW_S` and less than half of this input's
own message interval before (a sensor that publishes the amplitude first, then the frequency); then the two are
applied at once. Before both of a pair are known each value is taken at once (nothing is judged on half a pair
anyway).

Mode (``sea_mode``): ``regular`` uses the regular pair only, ``spectral`` the spectral inputs only, ``auto``
the spectral sea while its inputs are fresh (inside their timeouts), else the regular wave. Within the
spectral inputs a fresh ``wave/spectrum`` wins over Hs/Tp. :meth:`SeaInputs.set_spectral` sets a JONSWAP sea
from any other source (issue 13: the sea state estimated from the ship's motion).

Every check returns ``(value, None)`` or ``(None, (class, reason))`` like :mod:`.inputs`; the classes are
:data:`SEA_REJECT_CLASSES`, counted in :class:`~.inputs.InputCounters`.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.errors import bounded, excerpt
from ..core.response_spectra import tabulated_integral
from ..core.seastate import MAX_SIGNIFICANT_HEIGHT_M, RegularWave, SpectralSea, TabulatedSpectrum
from .inputs import SEA_REJECT_CLASSES, check_wave_height, is_float  # noqa: F401 - SEA_REJECT_CLASSES re-exported

if TYPE_CHECKING:
    from ..core.vessel import Vessel

CALM_SIGNIFICANT_HEIGHT_M = 1e-6  # m: below this the sea is calm (Hs = 0)
MIN_PEAK_PERIOD_S = 1.0           # s: shorter peaks are ripples, not a sea a ship rolls in
MAX_PEAK_PERIOD_S = 40.0          # s: longer than any swell peak period observed (~25-30 s)
MAX_SPECTRUM_POINTS = 1024        # frequencies of a wave/spectrum message
OMEGA_LABEL, DENSITY_LABEL = 'omega_rad_per_s', 'density_m2_s_per_rad'
SEA_MODES = ('auto', 'regular', 'spectral')


def check_significant_height(value: object,
                             topic: str = 'wave/significant_height') -> tuple[float | None, tuple[str, str] | None]:
    """``(Hs, None)`` for a usable significant wave height (m; 0 below :data:`CALM_SIGNIFICANT_HEIGHT_M`).

    Parameters
    ----------
    value : object
        The topic value, m.
    topic : str
        The topic's resolved name, for the reason.

    Returns
    -------
    tuple
        (Hs m, None) or (None, (reject class, bounded reason)).
    """
    return check_wave_height(value, topic, 'significant_height', MAX_SIGNIFICANT_HEIGHT_M, CALM_SIGNIFICANT_HEIGHT_M)


def check_peak_period(value: object, vessel: Vessel,
                      topic: str = 'wave/peak_period') -> tuple[float | None, tuple[str, str] | None]:
    """``(Tp, None)`` for a usable peak period (s), else (None, (class, reason)).

    Usable: in [:data:`MIN_PEAK_PERIOD_S`, :data:`MAX_PEAK_PERIOD_S`] and its peak frequency 2 pi / Tp inside
    the vessel's table (the sea's most energetic part is modelled).

    Parameters
    ----------
    value : object
        The topic value, s.
    vessel : rollyaw_ros.core.vessel.Vessel
        The model (its table's frequency range).
    topic : str
        The topic's resolved name, for the reason.

    Returns
    -------
    tuple
        (Tp s, None) or (None, (reject class, bounded reason)).
    """
    if not is_float(value) or not math.isfinite(value):
        return None, ('peak_period_nonfinite', bounded(f'{topic} {excerpt(value)} is not finite'))
    if not MIN_PEAK_PERIOD_S <= value <= MAX_PEAK_PERIOD_S:
        return None, ('peak_period_out_of_range', bounded(f'{topic} {value:g} s is outside the physical range '
                                                          f'[{MIN_PEAK_PERIOD_S:g}, {MAX_PEAK_PERIOD_S:g}] s'))
    wp = 2.0 * math.pi / value
    lo, hi = vessel.omega_range
    if not lo - 1e-9 <= wp <= hi + 1e-9:
        return None, ('peak_period_out_of_table', bounded(
            f'{topic} {value:g} s: its peak frequency {wp:.4g} rad/s is outside the table of {vessel.name} '
            f'[{lo:g}, {hi:g}] rad/s'))
    return float(value), None


def parse_spectrum(data: Sequence[float], labels: Sequence[str], sizes: Sequence[int], vessel: Vessel,
                   topic: str = 'wave/spectrum') -> tuple[TabulatedSpectrum | None, tuple[str, str] | None]:
    """``(TabulatedSpectrum, None)`` from a ``wave/spectrum`` Float64MultiArray, or (None, (class, reason)).

    Layout: ``data`` = N frequencies (rad/s, strictly increasing, > 0), then N densities (m^2 s/rad, >= 0),
    2 <= N <= :data:`MAX_SPECTRUM_POINTS`; ``labels``/``sizes`` are ``layout.dim``'s: either empty or two
    dimensions labelled :data:`OMEGA_LABEL` and :data:`DENSITY_LABEL`, each of size N. The spectrum must
    carry energy inside the vessel's table (m0 of the part inside it > 0) and its significant height 4 sqrt(m0)
    must not exceed :data:`MAX_SIGNIFICANT_HEIGHT_M`, the bound of ``wave/significant_height``.

    Parameters
    ----------
    data : sequence of float
        N frequencies (rad/s), then N densities (m^2 s/rad).
    labels, sizes : sequence
        ``layout.dim``'s labels and sizes (empty, or the two dimensions).
    vessel : rollyaw_ros.core.vessel.Vessel
        The model (its table's frequency range).
    topic : str
        The topic's resolved name, for the reason.

    Returns
    -------
    tuple
        (TabulatedSpectrum, None) or (None, (reject class, bounded reason)).
    """
    def bad(cls, why):
        return None, (cls, bounded(f'{topic}: {why}'))
    n2 = len(data)
    if n2 % 2 or not 4 <= n2 <= 2 * MAX_SPECTRUM_POINTS:
        return bad('spectrum_malformed', f'{n2} values: expected 2 N with 2 <= N <= {MAX_SPECTRUM_POINTS} '
                                         '(N frequencies then N densities)')
    n = n2 // 2
    labels, sizes = list(labels), list(sizes)
    if labels or sizes:
        if labels != [OMEGA_LABEL, DENSITY_LABEL] or sizes != [n, n]:
            return bad('spectrum_malformed', f'layout.dim must be [{OMEGA_LABEL} size N, {DENSITY_LABEL} size '
                                             f'N] (N = {n}) or empty')
    arr = np.asarray(data, dtype=float)
    if not np.all(np.isfinite(arr)):
        return bad('spectrum_nonfinite', 'a frequency or density is NaN or inf')
    w, s = arr[:n], arr[n:]
    if w[0] <= 0.0:
        return bad('spectrum_negative', f'frequency {w[0]:g} rad/s is not > 0')
    if np.any(np.diff(w) <= 0.0):
        i = int(np.argmax(np.diff(w) <= 0.0)) + 1
        return bad('spectrum_not_increasing', f'frequencies must increase strictly (point {i + 1}: {w[i]:g} '
                                              f'after {w[i - 1]:g} rad/s)')
    if np.any(s < 0.0):
        return bad('spectrum_negative', f'density {float(s.min()):g} m^2 s/rad is negative')
    sea = TabulatedSpectrum(w, s, name=topic)
    if not sea.m0 <= (MAX_SIGNIFICANT_HEIGHT_M / 4.0) ** 2:          # m0 is inf beyond the float range
        return bad('spectrum_too_large', f'Hs = 4 sqrt(m0) is above the physical maximum '
                                         f'{MAX_SIGNIFICANT_HEIGHT_M:g} m (m0 {sea.m0:.3g} m^2)')
    lo, hi = vessel.omega_range
    if not tabulated_integral(sea, lo, hi) > 0.0:            # exact: a narrow peak is not missed
        return bad('spectrum_outside_table', f'no energy inside the table of {vessel.name} [{lo:g}, {hi:g}] '
                                             'rad/s')
    return sea, None


SEA_TIMEOUTS = ('frequency', 'amplitude', 'significant_height', 'peak_period', 'spectrum')


def from_params(values: Mapping[str, Any]) -> SeaInputs:
    """The :class:`SeaInputs` of a node parameter set.

    ``sea_mode``, ``gamma``, ``sea_pair_timeout`` (s), the ``*_timeout`` (s) of each sea input.

    Parameters
    ----------
    values : mapping
        The node's parameters.

    Returns
    -------
    SeaInputs
        The sea inputs, empty.
    """
    return SeaInputs(values['sea_mode'], values['gamma'], values['sea_pair_timeout'],
                     {n: values[f'{n}_timeout'] for n in SEA_TIMEOUTS})


PAIR_WINDOW_S = 0.1     # s: a partner message at most this long (and half a cycle) before is this cycle's


class Pair:
    """Two inputs applied together (see the module docstring): ``values`` the applied ones.

    Parameters
    ----------
    first, second : str
        The two inputs' names.
    """

    def __init__(self, first: str, second: str) -> None:
        self.names = (first, second)
        self.values = {first: None, second: None}
        self.pending = {}
        self.since = None          # s: when the oldest pending change arrived
        self.arrived = {}          # name -> s: the receive time of its latest message

    def partner(self, name: str) -> str:
        """The other input of the pair.

        Parameters
        ----------
        name : str
            One input of the pair.

        Returns
        -------
        str
            The other.
        """
        return self.names[1] if name == self.names[0] else self.names[0]

    @property
    def complete(self) -> bool:
        """True when both values are known."""
        return None not in self.values.values()

    def offer(self, name: str, value: float, t: float) -> bool:
        """A validated message at time ``t`` (s); True when the applied pair changed.

        Parameters
        ----------
        name : str
            The input.
        value : float
            Its validated value, in its unit (rad/s, m, s).
        t : float
            Receive time, s.

        Returns
        -------
        bool
            True when the applied pair changed.
        """
        other = self.partner(name)
        previous, self.arrived[name] = self.arrived.get(name), t
        if self.values[name] is None or self.values[other] is None:
            changed = self.values[name] != value
            self.values[name] = value
            return changed
        if other in self.pending:                      # the partner's change: both go together now
            self.pending[name] = value
            return self._apply()
        if value != self.values[name]:
            self.pending[name] = value
            if self._partner_sent_first(t, previous, self.arrived.get(other)):
                return self._apply()                   # the partner's message of this cycle came just before
            self.since = t if self.since is None else self.since
        elif name in self.pending:                     # back to the applied value before the partner came
            del self.pending[name]
            self.since = None
        return False

    @staticmethod
    def _partner_sent_first(t, previous, partner):
        """The partner's latest message (at ``partner`` s) is this cycle's, sent just before this one at ``t``:
        less than PAIR_WINDOW_S and less than half this input's own interval (from ``previous``) earlier.
        """
        if previous is None or partner is None:
            return False
        return 0.0 <= t - partner < min(PAIR_WINDOW_S, 0.5 * (t - previous))

    def poll(self, t: float, timeout: float) -> bool:
        """Apply a change that waited ``timeout`` s for its partner, alone; True when applied.

        Parameters
        ----------
        t : float
            The time now, s.
        timeout : float
            The pair timeout, s.

        Returns
        -------
        bool
            True when a change was applied.
        """
        if self.pending and t - self.since >= timeout:
            return self._apply()
        return False

    def _apply(self):
        old = dict(self.values)
        self.values.update(self.pending)
        self.pending, self.since = {}, None
        return self.values != old


class SeaInputs:
    """The sea state the node uses: the regular and spectral pairs, a tabulated spectrum, the mode.

    ``timeouts`` {name: s} for 'frequency', 'amplitude', 'significant_height', 'peak_period', 'spectrum'
    (freshness in ``auto`` mode); ``gamma`` the JONSWAP peak enhancement; ``pair_timeout`` s.

    Parameters
    ----------
    mode : str
        One of :data:`SEA_MODES`.
    gamma : float
        JONSWAP peak enhancement, dimensionless.
    pair_timeout : float
        How long a change waits for its partner, s.
    timeouts : mapping, optional
        {input name: timeout s}.
    """

    def __init__(self, mode: str = 'auto', gamma: float = 3.3, pair_timeout: float = 2.0,
                 timeouts: Mapping[str, float] | None = None) -> None:
        self.mode, self.gamma, self.pair_timeout = mode, float(gamma), float(pair_timeout)
        self.timeouts = dict(timeouts or {})
        self.regular = Pair('frequency', 'amplitude')
        self.spectral = Pair('significant_height', 'peak_period')
        self.spectrum = None          # TabulatedSpectrum of the last wave/spectrum
        self.last = {}                # name -> time (s) of its last accepted message
        self.source = 'topics'        # where the spectral pair came from (set_spectral's source)

    def configure(self, mode: str | None = None, gamma: float | None = None, pair_timeout: float | None = None,
                  timeouts: Mapping[str, float] | None = None) -> None:
        """Change the mode, gamma, pair timeout or input timeouts (None: unchanged).

        Parameters
        ----------
        mode : str, optional
            One of :data:`SEA_MODES`.
        gamma : float, optional
            JONSWAP peak enhancement.
        pair_timeout : float, optional
            s.
        timeouts : mapping, optional
            {input name: timeout s}, merged.
        """
        if mode is not None:
            self.mode = mode
        if gamma is not None:
            self.gamma = float(gamma)
        if pair_timeout is not None:
            self.pair_timeout = float(pair_timeout)
        if timeouts:
            self.timeouts.update(timeouts)

    def offer(self, name: str, value: float | TabulatedSpectrum, t: float) -> bool:
        """A validated message of ``name`` at ``t`` s; True when an applied value changed.

        ``name`` is 'frequency', 'amplitude', 'significant_height', 'peak_period' or 'spectrum'.

        Parameters
        ----------
        name : str
            The input.
        value : float or TabulatedSpectrum
            Its validated value (rad/s, m, s; a spectrum for 'spectrum').
        t : float
            Receive time, s.

        Returns
        -------
        bool
            True when an applied value changed.
        """
        self.last[name] = t
        if name == 'spectrum':
            same = (self.spectrum is not None and np.array_equal(self.spectrum.omega, value.omega)
                    and np.array_equal(self.spectrum.density, value.density))
            if not same:
                self.spectrum = value
            return not same
        pair = self.regular if name in self.regular.names else self.spectral
        if pair is self.spectral:
            self.source = 'topics'
        return pair.offer(name, value, t)

    def set_spectral(self, t: float, hs: float, tp: float, gamma: float | None = None,
                     source: str = 'external') -> None:
        """A JONSWAP sea (Hs m, Tp s, gamma) from another source, applied at once as a pair (fresh at ``t``).

        Parameters
        ----------
        t : float
            The time now, s.
        hs : float
            Significant wave height, m.
        tp : float
            Peak period, s.
        gamma : float, optional
            JONSWAP peak enhancement (None: unchanged).
        source : str
            Where it came from (shown as :attr:`source`).
        """
        self.spectral.values.update(significant_height=float(hs), peak_period=float(tp))
        self.spectral.pending, self.spectral.since = {}, None
        if gamma is not None:
            self.gamma = float(gamma)
        self.last['significant_height'] = self.last['peak_period'] = t
        self.source = source

    def poll(self, t: float) -> bool:
        """Apply pair changes that waited past ``pair_timeout``; True when any was applied.

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        bool
            True when any was applied.
        """
        a = self.regular.poll(t, self.pair_timeout)
        b = self.spectral.poll(t, self.pair_timeout)
        return a or b

    def fresh(self, name: str, t: float) -> bool:
        """True when ``name`` was received within its timeout before ``t``.

        Parameters
        ----------
        name : str
            The input.
        t : float
            The time now, s.

        Returns
        -------
        bool
            Whether it is fresh.
        """
        last = self.last.get(name)
        return last is not None and t - last <= self.timeouts.get(name, math.inf)

    def pending(self) -> tuple[str, ...]:
        """Names of changes waiting for their partner."""
        return tuple(self.regular.pending) + tuple(self.spectral.pending)

    def kind(self, t: float) -> str | None:
        """'spectral', 'regular' or None: which sea is used at ``t`` under the mode.

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        str or None
            The kind of sea in use.
        """
        spectral_ok = (self.spectrum is not None and (self.mode == 'spectral' or self.fresh('spectrum', t))) or (
            self.spectral.complete and (self.mode == 'spectral' or (self.fresh('significant_height', t)
                                                                    and self.fresh('peak_period', t))))
        if self.mode != 'regular' and spectral_ok:
            return 'spectral'
        if self.mode != 'spectral' and self.regular.complete:
            return 'regular'
        return None

    def sea(self, t: float) -> RegularWave | SpectralSea | TabulatedSpectrum | None:
        """The sea in use at ``t``: a RegularWave, SpectralSea, TabulatedSpectrum, or None.

        Parameters
        ----------
        t : float
            The time now, s.

        Returns
        -------
        RegularWave, SpectralSea, TabulatedSpectrum or None
            The sea state (SI).
        """
        kind = self.kind(t)
        if kind == 'regular':
            v = self.regular.values
            return RegularWave(v['frequency'], v['amplitude'])
        if kind == 'spectral':
            if self.spectrum is not None and (self.mode == 'spectral' and not self.spectral.complete
                                              or self.fresh('spectrum', t)):
                return self.spectrum
            v = self.spectral.values
            return SpectralSea(v['significant_height'], v['peak_period'], self.gamma)
        return None
