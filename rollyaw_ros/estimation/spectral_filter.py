"""The spectral roll-yaw filter (issue 12; docs/kalman.md, "Spectral filter"): a multi-frequency wave
excitation state, adaptive process noise, a heel state, a turning heading, and covariance inflation on
gate lock-out. Bare numpy (the state is 3 + 4 K); one
:class:`~rollyaw_ros.estimation.motion_filter.MotionFilter`, driven by the node's
:class:`~rollyaw_ros.estimation.estimator.Estimator`.

State, in this order::

    x = [b, h, r, (c_k, s_k, u_k, v_k) for each component k]

``b`` roll bias (static heel, rad), ``h`` heading relative to the reference fixed at the first yaw fix (rad),
``r`` turn rate (rad/s); ``c_k + i s_k`` the roll response phasor of component k (rad), ``u_k + i v_k`` its yaw
response phasor (rad). Roll = b + sum c_k + noise; heading = reference + h + sum u_k + noise; the yaw about the
mean heading (forecast rows) is sum u_k. Each component (frequency w_k, bandwidth beta_k) is::

    d/dt [c, s] = [[-a beta, -w], [w, -a beta]] [c, s] + w_roll      (the same for [u, v])

with stationary covariance [[V I, V G'], [V G, (V |g|^2 + ay W) I]]: V the roll variance, g = Z6c/Z4c at w_k
(G its 2x2 real form), W = yaw_freedom V |g|^2 the yaw's own variance. The noise is exactly discretized in
closed form (the rotation commutes with G): Q = (1 - e^{-2 a beta dt}) Sigma.

Adaptation (bounded, documented in docs/kalman.md):

* V_k, per component: exponential moving average (time constant ``adapt_time``) of the estimated power
  (|x_k|^2 + tr P_kk) / 2 after each update -- the M step of EM on the stationary variance;
* ``a`` (roll) and ``ay`` (yaw): d log a = (dt / nis_time) (NIS_roll - 1), NIS clipped at ``nis_clip``, both in
  [1/adapt_max, adapt_max]: innovation-based covariance matching of the bandwidth (roll) and of the yaw's own
  and the heading's noise (yaw);
* a gated update after ``inflate_after - 1`` gated ones in a row inflates P by ``inflation_factor`` and tries
  the same measurement again (``inflations`` counts it).
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..core.angles import unwrap_near, wrap_angle
from ..core.errors import InputError
from ..core.groups import threshold_of
from ..core.seastate import MeasuredResponse, RegularWave
from .estimate_calibration import EstimateCalibration, heading_hold_ratio
from .filter_config import SpectralFilterConfig, own_config
from .group_state_space import gate_threshold
from .motion_filter import (
    FilterState,
    Forecast,
    check_horizons,
    checked_sea,
    covariance_rows,
    rao_frequency,
    wave_amplitude,
)
from .spectral_adaptation import Adaptation
from .spectral_readout import Readout
from .waveband import build_bank, natural_frequency

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from .motion_filter import Sea

BIAS, HEADING, TURN = 0, 1, 2
FIRST = 3
BANK_FIELDS = ('components', 'placement_power', 'cell_bandwidth', 'wave_bandwidth', 'free_mode_damping',
               'free_mode_sigma', 'max_roll_std', 'variance_floor', 'frequency_range')
MAX_ESTIMATE_ROLL_RAD = 0.5 * math.pi  # a roll estimate beyond +/-90 deg: the Estimator resets the filter (counted)
DENSE_MAX = 40          # states: up to this many the dense Phi P Phi' is cheaper than the 2x2 blocks (measured)
NO_VESSEL = object()    # set_sea(measured_response, vessel=NO_VESSEL): drop the vessel model, run on the data alone


def _check_sea(sea, vessel, out_of_range):
    """The sea, with its RAO frequency inside the vessel's table (a regular wave's is checked; a spectral peak is
    clamped to the table); without a vessel only a MeasuredResponse.
    """
    sea = checked_sea(sea)
    if isinstance(sea, MeasuredResponse):
        return sea
    if vessel is None:
        raise InputError('a vessel is required for a model sea state (its RAO places the components); without one '
                         'the spectral filter runs on a MeasuredResponse')
    vessel.coefficients(rao_frequency(sea, vessel), out_of_range=out_of_range)
    return sea


def shared_noise(t: np.ndarray, beta: np.ndarray, w: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The wave components' forecast noise shared between horizons.

    sum_k v_k (1 - e^{-2 beta_k min(t_i, t_j)}) e^{-beta_k |t_i - t_j|} cos(w_k (t_i - t_j)): each component's
    noise accumulated up to the earlier horizon and carried on by its decaying rotation. For t_i <= t_j the term
    is Re v_k e^{a_k t_j} (e^{-a_k t_i} - e^{conj(a_k) t_i}) with a_k = -beta_k + i w_k: one (H, K) x (K, H)
    product instead of H^2 K exponentials and cosines. Where e^{beta t} could overflow (beta t > 300) the terms
    are summed directly.

    Parameters
    ----------
    t : np.ndarray
        (H,) horizons, s (any order).
    beta : np.ndarray
        (K,) the components' decay rates, 1/s.
    w : np.ndarray
        (K,) their frequencies, rad/s.
    v : np.ndarray
        (K,) their stationary variances, rad^2.

    Returns
    -------
    np.ndarray
        (H, H) the covariance, rad^2.
    """
    if float(np.max(beta, initial=0.0)) * float(np.max(t, initial=0.0)) < 300.0:
        a = -beta + 1j * w
        later = np.exp(np.outer(t, a)) * v
        up = (later @ (np.exp(-np.outer(t, a)) - np.exp(np.outer(t, np.conj(a)))).T).real   # [later, earlier]
        return np.where(t[:, None] >= t[None, :], up, up.T)
    lag = np.abs(np.subtract.outer(t, t))[..., None]
    early = np.minimum.outer(t, t)[..., None]
    return ((1.0 - np.exp(-2.0 * early * beta)) * np.exp(-lag * beta) * np.cos(lag * w)) @ v


class SpectralFilter(Adaptation, Readout):
    """The spectral roll-yaw filter (see the module docstring).

    ``vessel`` a :class:`~rollyaw_ros.core.vessel.Vessel`; ``sea`` a
    :class:`~rollyaw_ros.core.seastate.RegularWave` (one component at its frequency) or a spectral sea
    (:class:`~rollyaw_ros.core.seastate.SpectralSea`, :class:`~rollyaw_ros.core.seastate.TabulatedSpectrum`:
    components placed on its own response spectrum, :func:`~rollyaw_ros.estimation.waveband.build_bank`);
    ``config`` a :class:`~rollyaw_ros.estimation.filter_config.SpectralFilterConfig`. ``case``/``threshold``
    are kept for the node's reports (this filter does not use the group model).

    ``sea`` may also be a :class:`~rollyaw_ros.core.seastate.MeasuredResponse` (the ship's own measured roll/yaw
    spectra), with ``vessel`` None (no model: components, yaw ratios and the yaw's own part from the measured
    spectra, the free mode at the measured roll peak) or with a vessel (the same, the free mode at the vessel's
    natural frequency); ``set_sea(sea, vessel=NO_VESSEL)`` drops a vessel the data contradict.

    Parameters
    ----------
    vessel : Vessel or None
        The ship; None only with a MeasuredResponse.
    sea : Sea
        The sea state (SI).
    case : str or None
        The coupling case, kept for the node's reports.
    threshold : float or None
        A numeric coupling threshold, kept for the node's reports.
    config : SpectralFilterConfig or None
        The settings; None: the defaults.
    out_of_range : str
        What the vessel's coefficient table does outside its frequencies ('error' or 'clamp').

    Raises
    ------
    InputError
        On a bad sea, vessel, configuration or a frequency outside the table.
    """

    kind = 'spectral'
    config_type = SpectralFilterConfig

    def __init__(self, vessel: Vessel | None, sea: Sea, case: str | None = 'C', threshold: float | None = None,
                 config: SpectralFilterConfig | None = None, out_of_range: str = 'error') -> None:
        self._config = own_config(config, SpectralFilterConfig)
        self._out_of_range = out_of_range
        self._vessel = vessel
        self._case, self._threshold = (None, threshold_of(None, threshold)) if threshold is not None else \
            (case, threshold_of(case))
        self._sea = _check_sea(sea, vessel, out_of_range)
        self._wn = None if vessel is None else natural_frequency(vessel)
        self._t = 0.0
        self._pending_dt = 0.0
        self._accepted = self._rejected = self.inflations = 0
        self._inflated_at = -math.inf           # self._accepted at the last inflation
        self.gated_in_a_row = 0
        self._install(build_bank(vessel, self._config, self._sea, wn=self._wn))
        cal = self._config.estimate_calibration_time
        self._calibration = EstimateCalibration(cal) if cal > 0 else None
        self.reset()

    # ---------------------------------------------------------------------------------------- structure
    def _install(self, bank):
        self._bank = bank
        k = bank.size
        self._n = n = FIRST + 4 * k
        self._v = bank.variance.copy()                 # adapted roll variances
        self._v0 = bank.variance.copy()                # their priors
        self._w = bank.omega.copy()                    # tracked frequencies
        self._alpha = 1.0
        self._alpha_y = 1.0
        g = bank.ratio
        self._G = np.zeros((k, 2, 2))
        self._G[:, 0, 0] = self._G[:, 1, 1] = g.real
        self._G[:, 0, 1], self._G[:, 1, 0] = -g.imag, g.imag
        self._g2 = np.abs(g) ** 2
        self._yown = bank.yaw_own                      # the yaw's own variance per unit roll variance, or None
        base = FIRST + 4 * np.arange(k)
        self._c, self._s, self._u, self._vv = base, base + 1, base + 2, base + 3
        self._H = np.zeros((2, n))
        self._H[0, BIAS] = 1.0
        self._H[0, self._c] = 1.0
        self._H[1, HEADING] = 1.0
        self._H[1, self._u] = 1.0
        # scatter indices of the 2x2 rotation blocks and of the 4x4 component blocks
        blk2 = np.concatenate([base, base + 2])
        self._rot_r = np.concatenate([blk2, blk2, blk2 + 1, blk2 + 1])
        self._rot_c = np.concatenate([blk2, blk2 + 1, blk2, blk2 + 1])
        ii = base[:, None, None] + np.arange(4)[None, :, None]
        jj = base[:, None, None] + np.arange(4)[None, None, :]
        self._blk_r = np.broadcast_to(ii, (k, 4, 4)).ravel()
        self._blk_c = np.broadcast_to(jj, (k, 4, 4)).ravel()
        self._transitions = {}                         # dt -> (Phi, Q, Phi's 2x2 blocks) until the adaptation moves
        self._phi = np.eye(n)                          # in-place work arrays of predict
        self._q = np.zeros((n, n))
        self._phi_idx = np.ravel_multi_index((self._rot_r, self._rot_c), (n, n))
        self._q_idx = np.ravel_multi_index((self._blk_r, self._blk_c), (n, n))
        a = np.zeros((k, 4, 4))                        # Sigma_k / v_k = A_k + |g_k|^2 (1 + ay kappa) E
        a[:, 0, 0] = a[:, 1, 1] = 1.0
        a[:, 2:, :2] = self._G
        a[:, :2, 2:] = np.swapaxes(self._G, 1, 2)
        self._a_flat = a.reshape(k, 16)
        self._e_flat = np.diag([0.0, 0.0, 1.0, 1.0]).ravel()
        self._g_rows = np.zeros((2, n))                # the adaptation-horizon forecast rows
        self._g_rows[0, BIAS] = self._g_rows[1, HEADING] = 1.0
        self._ht = np.ascontiguousarray(self._H.T)
        self._r = np.array([self._config.roll_sigma ** 2, self._config.yaw_sigma ** 2])
        self._gate = {d: gate_threshold(d, self._config.gate_probability) for d in (1, 2)}

    def _yaw_factor(self):
        """(K,) each component's yaw variance per unit roll variance: |g|^2 (1 + ay yaw_freedom) on a model bank,
        |g|^2 + ay (measured own part) on a measured bank.
        """
        if self._yown is None:
            return self._g2 * (1.0 + self._alpha_y * self._config.yaw_freedom)
        return self._g2 + self._alpha_y * self._yown

    def _sigma_flat(self):
        """(K, 16) stationary covariance of each component, flattened (see the module docstring)."""
        c = self._yaw_factor()
        return self._v[:, None] * (self._a_flat + c[:, None] * self._e_flat)

    def _sigma(self):
        """(K, 4, 4) stationary covariance of each component."""
        return self._sigma_flat().reshape(-1, 4, 4)

    def reset(self) -> None:
        """Restart from the prior of the current sea (adapted variances back to their priors)."""
        c = self._config
        self._v = self._v0.copy()
        self._w = self._bank.omega.copy()
        self._alpha = self._alpha_y = 1.0
        self._x = np.zeros(self._n)
        p = np.zeros((self._n, self._n))
        p[BIAS, BIAS] = c.initial_heel_sigma ** 2
        p[HEADING, HEADING] = c.initial_heading_sigma ** 2
        p[TURN, TURN] = c.initial_turn_sigma ** 2
        p.flat[self._q_idx] = self._sigma_flat().ravel()
        self._P = p
        self._yaw_ref = None
        self._yaw_dt = math.nan                 # mean interval of the heading updates, s (the heading's claim)
        self._last_nis = math.nan
        self.gated_in_a_row = 0
        if self._calibration is not None:
            self._calibration.reset()
        self._pending = deque()
        self._next_remember = -math.inf
        self._then = None
        self._transitions.clear()

    def set_config(self, config: SpectralFilterConfig) -> None:
        """New settings (a SpectralFilterConfig); the state carries over.

        A new bank if a bank field changed, as on a sea switch. Raises InputError (nothing changed) on a bad value.

        Parameters
        ----------
        config : SpectralFilterConfig
            The new settings.
        """
        config = own_config(config, SpectralFilterConfig)
        old = self._config
        self._config = config
        self._transitions.clear()
        if any(getattr(config, f) != getattr(old, f) for f in BANK_FIELDS):
            self._switch(build_bank(self._vessel, config, self._sea, wn=self._wn))
        self._r = np.array([config.roll_sigma ** 2, config.yaw_sigma ** 2])
        self._gate = {d: gate_threshold(d, config.gate_probability) for d in (1, 2)}

    def set_sea(self, sea: Sea | None = None, vessel: Vessel | object | None = None, case: str | None = None,
                threshold: float | None = None) -> None:
        """New sea state and/or vessel, case or threshold (None: unchanged); the state carries over.

        A RegularWave, SpectralSea or TabulatedSpectrum, or a MeasuredResponse (with ``vessel=NO_VESSEL``: without the
        vessel from now on); the heel, heading and turn carry over, the roll and yaw oscillation carry over component by
        component (each old component's phasors shared among the new components nearest in frequency, mean and
        covariance: the roll and yaw estimates and their variances do not move), each component's learned variance kept
        as a ratio to its prior (a measured bank starts from its measured variances). Raises InputError (nothing
        changed) on a bad value.

        Parameters
        ----------
        sea : Sea or None
            The new sea state; None: unchanged.
        vessel : Vessel, NO_VESSEL or None
            The new vessel; ``NO_VESSEL``: run without one from now on; None: unchanged.
        case : str or None
            The new coupling case; None: unchanged.
        threshold : float or None
            The new numeric threshold; None: unchanged.

        Raises
        ------
        InputError
            On a bad value (nothing changed).
        """
        if case is not None and threshold is not None:
            raise InputError('give a case or a threshold, not both')
        vessel = None if vessel is NO_VESSEL else self._vessel if vessel is None else vessel
        sea = _check_sea(self._sea if sea is None else sea, vessel, self._out_of_range)
        wn = self._wn if vessel is self._vessel else None if vessel is None else natural_frequency(vessel)
        bank = build_bank(vessel, self._config, sea, wn=wn)
        if case is not None:
            self._case, self._threshold = case, threshold_of(case)
        elif threshold is not None:
            self._case, self._threshold = None, threshold_of(None, threshold)
        self._vessel, self._sea, self._wn = vessel, sea, wn
        self._switch(bank)

    def _switch(self, bank):
        old_bank, x, p = self._bank, self._x, self._P
        ratio = self._v / self._v0
        alpha, alpha_y = self._alpha, self._alpha_y
        old_c, old_w, old_n = self._c, self._w, self._n
        self._install(bank)
        near = np.abs(old_bank.omega[None, :] - bank.omega[:, None]).argmin(axis=1)
        if bank.kind == 'measured':        # measured variances are the data's own: no learned ratio on them
            ratio = np.ones_like(ratio)
        self._v = np.clip(self._v0 * ratio[near], self._config.variance_floor, self._config.max_roll_std ** 2)
        self._alpha, self._alpha_y = alpha, alpha_y
        t = np.zeros((self._n, old_n))     # x_new = T x_old: the motion carries over, mean and covariance
        for i in (BIAS, HEADING, TURN):
            t[i, i] = 1.0
        for j, k, wgt in _carry(old_w, old_bank.free, bank.omega, bank.free, self._v):
            t[self._c[k] + np.arange(4), old_c[j] + np.arange(4)] = wgt
        nx = t @ x
        npp = t @ p @ t.T
        self._x, self._P = nx, 0.5 * (npp + npp.T)
        self._pending = deque()
        self._next_remember = -math.inf
        self._then = None
        self._transitions.clear()

    # ------------------------------------------------------------------------------------------ propagation
    def _fill_q(self, dt, d):
        """Q over dt (decay factors d = e^{-a beta dt}) into the work array (in place)."""
        q = self._q
        c = self._config
        q[BIAS, BIAS] = c.heel_psd * dt
        qt = self._alpha_y * c.turn_accel_psd
        q[HEADING, HEADING], q[TURN, TURN] = qt * dt ** 3 / 3.0, qt * dt
        q[HEADING, TURN] = q[TURN, HEADING] = qt * dt ** 2 / 2.0
        q.flat[self._q_idx] = ((1.0 - d * d)[:, None] * self._sigma_flat()).ravel()
        return q

    def _fill(self, dt):
        """Phi and Q over dt into the work arrays (in place)."""
        phi, q, _ = self._fill_rotations(dt)
        return phi, q

    def _fill_rotations(self, dt):
        """Phi, Q over dt (the work arrays, in place) and Phi's 2x2 diagonal blocks after the bias ((m, 2, 2), m =
        (n - 1) / 2: Phi is block diagonal, the state being [b, (h, r), (c_k, s_k), (u_k, v_k)...]).
        """
        d = np.exp(-self._alpha * self._bank.beta * dt)
        wdt = self._w * dt
        co, si = d * np.cos(wdt), d * np.sin(wdt)
        phi = self._phi
        phi[HEADING, TURN] = dt
        phi.flat[self._phi_idx] = np.concatenate([co, co, -si, -si, si, si, co, co])
        blocks = np.empty((1 + 2 * co.size, 2, 2))        # Phi's 2x2 diagonal blocks after the bias: (h, r), then
        blocks[0] = ((1.0, dt), (0.0, 1.0))                 # each component's (c, s) and (u, v) rotations
        rot = blocks[1:].reshape(co.size, 2, 2, 2)
        rot[:, :, 0, 0] = rot[:, :, 1, 1] = co[:, None]
        rot[:, :, 0, 1] = -si[:, None]
        rot[:, :, 1, 0] = si[:, None]
        return phi, self._fill_q(dt, d), blocks

    def _propagate(self, phi, q, blocks):
        """P <- Phi P Phi' + Q. Phi is block diagonal (the bias, then 2x2 blocks: the heading and turn, each
        component's two decaying rotations): on more than :data:`DENSE_MAX` states P is multiplied block by block,
        rows then columns (two batched 2x2 products, O(n^2); the dense product is O(n^3)), else densely (cheaper
        there). The two differ by rounding only (the dense product adds the same two terms and exact zeros).
        """
        p = self._P
        n = self._n
        if n <= DENSE_MAX:
            self._P = phi @ p @ phi.T + q
            return
        m = blocks.shape[0]
        half = np.empty_like(p)                               # Phi P
        half[BIAS] = p[BIAS]
        np.matmul(blocks, p[1:].reshape(m, 2, n), out=half[1:].reshape(m, 2, n))
        out = np.empty_like(p)                                # (Phi (Phi P)')' = Phi P Phi'
        out[:, BIAS] = half[:, BIAS]
        np.matmul(blocks, half.T[1:].reshape(m, 2, n), out=out.T[1:].reshape(m, 2, n))
        out += q
        self._P = out

    def transition(self, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """(Phi, Q) over dt seconds at the current adaptation (copies).

        Parameters
        ----------
        dt : float
            Step, s.

        Returns
        -------
        phi, q : numpy.ndarray
            Transition and process-noise covariance, shape (n, n).
        """
        phi, q = self._fill(float(dt))
        return phi.copy(), q.copy()

    def predict(self, dt: float) -> None:
        """Propagate by ``dt`` seconds (finite, >= 0), the adaptation included.

        Parameters
        ----------
        dt : float
            Step, s.

        Raises
        ------
        InputError
            When ``dt`` is not finite or negative.
        """
        dt = float(dt)
        if not math.isfinite(dt) or dt < 0:
            raise InputError(f'dt must be a finite number >= 0 s, got {dt!r}')
        if dt == 0.0:
            return
        cached = self._transitions.get(dt)
        if cached is None:
            if len(self._transitions) > 8:
                self._transitions.clear()
            phi, q, blocks = self._fill_rotations(dt)
            cached = self._transitions[dt] = (phi.copy(), q.copy(), blocks)
        phi, q, blocks = cached
        self._x = phi @ self._x
        self._propagate(phi, q, blocks)
        self._t += dt
        self._pending_dt += dt

    def _innovation(self, roll, yaw):
        zr = math.nan if roll is None else float(roll)
        zy = math.nan if yaw is None else float(yaw)
        if math.isinf(zr) or math.isinf(zy):
            raise InputError(f'measurements must be finite or NaN (missing), got roll={roll!r}, yaw={yaw!r}')
        rows = []
        nu = []
        ref = None
        hx = self._H @ self._x
        if not math.isnan(zr):
            rows.append(0)
            nu.append(zr - hx[0])
        if not math.isnan(zy):
            ref = zy - hx[1] if self._yaw_ref is None else self._yaw_ref
            rows.append(1)
            nu.append(unwrap_near(zy - ref, hx[1]) - hx[1])
        return rows, np.array(nu), ref, hx

    def nis(self, roll: float | None, yaw: float | None) -> tuple[float, int]:
        """(normalized innovation squared, degrees of freedom) the measurement would have; no side effects.

        Parameters
        ----------
        roll : float or None
            Measured roll, rad; None/NaN: missing.
        yaw : float or None
            Measured raw heading, rad; None/NaN: missing.

        Returns
        -------
        nis : float
            Normalized innovation squared, dimensionless (NaN when both are missing).
        dof : int
            Measurements in it.
        """
        rows, nu, _, _ = self._innovation(roll, yaw)
        if not rows:
            return math.nan, 0
        h = self._H[rows]
        s = h @ self._P @ h.T + np.diag(self._r[rows])
        return float(nu @ np.linalg.solve(s, nu)), len(rows)

    def update(self, roll: float | None, yaw: float | None, gate: bool = True) -> bool:
        """Measurement update (rad; None/NaN = missing); True if accepted.

        Gated-out updates after ``inflate_after - 1`` in a row inflate the covariance and are tried again.

        Parameters
        ----------
        roll : float or None
            Measured roll, rad; None/NaN: missing.
        yaw : float or None
            Measured raw heading, rad; None/NaN: missing.
        gate : bool
            False: take the measurement regardless of the gate.

        Returns
        -------
        bool
            True if accepted.
        """
        rows, nu, ref, hx = self._innovation(roll, yaw)
        if not rows:
            return False
        h = self._H if len(rows) == 2 else self._H[rows]
        pht, s, sinv, nis = self._gain_terms(h, rows, nu)
        dt, self._pending_dt = self._pending_dt, 0.0
        self._adapt_noise(rows, nu + hx[rows], dt)
        cfg = self._config
        if gate and nis > self._gate[len(rows)]:
            if self.gated_in_a_row + 1 < cfg.inflate_after:
                return self._reject(nis)
            if not self._inflate():
                return self._reject(nis)
            pht, s, sinv, nis = self._gain_terms(h, rows, nu)
            if nis > self._gate[len(rows)]:
                return self._reject(nis)
        self._last_nis = nis
        if ref is not None:
            self._yaw_ref = ref
        if rows[-1] == 1 and dt > 0.0:             # the heading's update interval, for its published variance
            self._yaw_dt = dt if math.isnan(self._yaw_dt) else self._yaw_dt + 0.1 * (dt - self._yaw_dt)
        cal = self._calibration
        if cal is not None and rows[0] == 0:       # roll only: the heading's stays the filter's (docs/kalman.md)
            r = self._r[0]
            cal.update(float(s[0, 0]) - r, float(nu[0]), r, dt)
        k = pht @ sinv
        self._x = self._x + k @ nu
        p = self._P
        p -= k @ pht.T                    # P - K S K' (P H' = K S); re-symmetrized every 16th update, and
        # on each of the 16 after an inflation: an inflated, badly conditioned P accumulates asymmetry in this
        # subtraction fast enough to lose positive definiteness within 16 updates (measured: the roll variance
        # went from 3e-4 to 6.4 rad^2 in one update under a contradictory measurement stream)
        if self._accepted % 16 == 0 or self._accepted - self._inflated_at < 16:
            p += p.T
            p *= 0.5
        self._accepted += 1
        self.gated_in_a_row = 0
        self._adapt_step()
        return True

    def _gain_terms(self, h, rows, nu):
        """P H', S = H P H' + R, S^-1 (closed form, 1x1 or 2x2) and the NIS."""
        pht = self._P @ (self._ht if len(rows) == 2 else h.T)
        s = h @ pht
        if len(rows) == 2:
            s[0, 0] += self._r[0]
            s[1, 1] += self._r[1]
            det = s[0, 0] * s[1, 1] - s[0, 1] * s[1, 0]
            sinv = np.array([[s[1, 1], -s[0, 1]], [-s[1, 0], s[0, 0]]]) / det
        else:
            s[0, 0] += self._r[rows[0]]
            sinv = np.array([[1.0 / s[0, 0]]])
        return pht, s, sinv, float(nu @ sinv @ nu)

    def _reject(self, nis):
        self._last_nis = nis
        self._rejected += 1
        self.gated_in_a_row += 1
        return False

    # ---------------------------------------------------------------------------------------------- forecast
    def forecast_rows(self, horizons: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(G, q): the forecast rows of roll, yaw and full heading at ``horizons`` and their noise variances.

        G (H, 3, n) the rows of Phi(h) for roll, yaw about the mean heading and the full heading (relative to the
        reference), q (H, 3) the process-noise variance each accumulates over h.

        Parameters
        ----------
        horizons : array_like
            Horizons, s.

        Returns
        -------
        g : numpy.ndarray
            Rows of Phi(h), shape (H, 3, n).
        q : numpy.ndarray
            Accumulated process-noise variances, rad^2, shape (H, 3).
        """
        t = np.asarray(horizons, dtype=float).reshape(-1)
        b, cfg = self._bank, self._config
        beta = self._alpha * b.beta
        d = np.exp(-np.outer(t, beta))
        co, si = d * np.cos(np.outer(t, self._w)), d * np.sin(np.outer(t, self._w))
        g = np.zeros((t.size, 3, self._n))
        g[:, 0, BIAS] = 1.0
        g[:, 0, self._c], g[:, 0, self._s] = co, -si
        g[:, 1, self._u], g[:, 1, self._vv] = co, -si
        g[:, 2] = g[:, 1]
        g[:, 2, HEADING] = 1.0
        g[:, 2, TURN] = t
        grow = 1.0 - d * d
        q = np.empty((t.size, 3))
        q[:, 0] = grow @ self._v + cfg.heel_psd * t
        q[:, 1] = grow @ (self._v * self._yaw_factor())
        q[:, 2] = q[:, 1] + self._alpha_y * cfg.turn_accel_psd * t ** 3 / 3.0
        return g, q

    def forecast(self, horizons: ArrayLike, full_heading: bool = False) -> Forecast:
        """Mean and variance of roll and yaw about the mean heading ``horizons`` s ahead.

        Or, with ``full_heading``, the full heading: reference + h + sum u_k, not wrapped; 0 for the reference
        before the first yaw fix.

        Parameters
        ----------
        horizons : array_like
            Horizons, s.
        full_heading : bool
            True: the yaw is the full heading.

        Returns
        -------
        Forecast
            Means (rad) and variances (rad^2).
        """
        t = check_horizons(horizons)
        key = (t.tobytes(), bool(full_heading))
        cached = self._transitions.get(key)         # dropped with the transitions when the adaptation moves
        if cached is None:
            g, q = self.forecast_rows(t)
            cols = [0, 2 if full_heading else 1]
            g2 = np.ascontiguousarray(g[:, cols].reshape(-1, self._n))
            cached = self._transitions[key] = (g2, q[:, cols])
        g2, q = cached
        mean = (g2 @ self._x).reshape(q.shape)
        var = ((g2 @ self._P) * g2).sum(axis=1).reshape(q.shape) + q
        yaw = mean[:, 1] + (self._yaw_ref or 0.0) if full_heading else mean[:, 1]
        return Forecast(t_s=t, roll_rad=mean[:, 0], roll_var=var[:, 0], yaw_rad=yaw, yaw_var=var[:, 1])

    def forecast_covariance(self, horizons: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(mean (H,), cov (H, H)): the joint Gaussian of roll (rad, rad^2) ``horizons`` s ahead.

        On the filter's model at its current adaptation, in closed form: Cov(roll(h_i), roll(h_j)) = G_i P G_j' +
        heel_psd min(h_i, h_j) + sum_k V_k (1 - e^{-2 a beta_k min}) e^{-a beta_k |h_i - h_j|} cos(w_k (h_i - h_j))
        (each component's noise accumulated up to the earlier horizon, carried on by the component's decaying
        rotation; docs/kalman.md). Its diagonal is :meth:`forecast`'s roll variance.

        Parameters
        ----------
        horizons : array_like
            Horizons, s.

        Returns
        -------
        mean : numpy.ndarray
            Mean roll, rad, shape (H,).
        cov : numpy.ndarray
            Joint covariance, rad^2, shape (H, H).
        """
        t = check_horizons(horizons)
        g = self.forecast_rows(t)[0][:, 0]            # (H, n) roll rows of Phi(h)
        beta = self._alpha * self._bank.beta
        early = np.minimum.outer(t, t)
        cov = g @ self._P @ g.T + shared_noise(t, beta, self._w, self._v) + self._config.heel_psd * early
        return g @ self._x, 0.5 * (cov + cov.T)

    def state(self) -> FilterState:
        """The :class:`~rollyaw_ros.estimation.motion_filter.FilterState` of the filter now.

        Yaw the full heading (reference + h + sum u_k; the yaw about the mean heading before the first yaw fix),
        wrapped. Its variance takes the mean heading's as rho^heading_hold_weight of the filter's (rho
        :func:`~.estimate_calibration.heading_hold_ratio`, what a heading that does not turn actually has over the
        turn model's claim): the error read as s e_h + e_wave, s = rho^(weight / 2).
        """
        roll, yaw, cov = self.orientation()
        hold = self._config.heading_hold_weight
        if hold > 0.0 and self._yaw_dt > 0.0:
            rho = heading_hold_ratio(self._alpha_y * self._config.turn_accel_psd, self._r[1], self._yaw_dt)
            if rho < 1.0:
                rows = self._H.copy()
                rows[1, HEADING] = rho ** (0.5 * hold)
                cov = rows @ self._P @ rows.T
        if self._calibration is not None:          # the published roll variance (.estimate_calibration)
            d = math.sqrt(self._calibration.scale)
            cov[0, 0] *= d * d
            cov[0, 1] *= d
            cov[1, 0] *= d
        ref = self._yaw_ref
        yaw = yaw + ref if ref is not None else self.yaw
        return FilterState(roll=roll, yaw=wrap_angle(yaw), roll_rate=self.roll_rate, yaw_rate=self.yaw_rate,
                           orientation_cov=covariance_rows(cov), rate_cov=covariance_rows(self.rate_covariance()))

    def finite(self) -> bool:
        """True when the state and its covariance are all finite."""
        return bool(np.isfinite(self._x).all() and np.isfinite(self._P).all())   # the methods: 3x cheaper than np.all

    # --------------------------------------------------------------------------------------------- read-only
    @property
    def config(self) -> SpectralFilterConfig:
        """A copy of the filter's configuration."""
        return replace(self._config)

    @property
    def estimate_scale(self) -> float:
        """The published roll estimate's variance over the filter's (:mod:`.estimate_calibration`; 1: off)."""
        return 1.0 if self._calibration is None else float(self._calibration.scale)

    @property
    def accepted(self) -> int:
        """IMU updates taken."""
        return self._accepted

    @property
    def rejected(self) -> int:
        """IMU updates gated out."""
        return self._rejected

    @property
    def last_nis(self) -> float:
        """The last update's normalized innovation squared, -."""
        return self._last_nis

    @property
    def sea(self) -> Sea:
        """The sea state the filter runs on."""
        return self._sea

    @property
    def omega(self) -> float:
        """The regular wave's frequency, or the spectral peak clamped to the table (rad/s)."""
        return rao_frequency(self._sea, self._vessel)

    @property
    def amplitude(self) -> float:
        """The regular wave's amplitude, or Hs / 2 (m)."""
        return wave_amplitude(self._sea)

    @property
    def hs(self) -> float | None:
        """The spectral sea's significant height (m); None for a regular wave or a measured response."""
        return None if isinstance(self._sea, (RegularWave, MeasuredResponse)) else self._sea.hs

    @property
    def tp(self) -> float | None:
        """The spectral sea's peak period (s); None for a regular wave or a measured response."""
        return None if isinstance(self._sea, (RegularWave, MeasuredResponse)) else self._sea.tp

    @property
    def gamma(self) -> float | None:
        """The sea's JONSWAP peak enhancement, -, or None."""
        return getattr(self._sea, 'gamma', None)

    @property
    def case(self) -> str | None:
        """The group model's term-selection case."""
        return self._case

    @property
    def threshold(self) -> float | None:
        """The group model's classification threshold, -."""
        return self._threshold

    @property
    def vessel(self) -> Vessel:
        """The vessel model the filter runs on."""
        return self._vessel

    @property
    def t(self) -> float | None:
        """The filter's time (s), None before the first step."""
        return self._t

    @property
    def lockout_after(self) -> int:
        """Gated updates in a row that make the Estimator reset the filter (reset_after)."""
        return self._config.reset_after

    @property
    def ungated_after_lockout(self) -> int:
        """Updates taken without the gate after such a reset."""
        return 0

    @property
    def max_roll_estimate(self) -> float:
        """A roll estimate beyond this (rad) makes the Estimator reset the filter."""
        return MAX_ESTIMATE_ROLL_RAD


def _carry(old_w, old_free, new_w, new_free, new_v):
    """(old j, new k, weight) triples of a switch: the old free mode goes to the new free mode; every other new
    component takes from the old wave component nearest in frequency (the old free mode if there is none), and an
    old component no new one chose goes to the new wave component nearest to it; an old component's phasors are
    shared among its recipients in proportion to their variances (weights sum to 1, so the roll and yaw sums, their
    means and variances, are unchanged).
    """
    old_wave = [j for j in range(old_w.size) if j != old_free]
    new_wave = [k for k in range(new_w.size) if k != new_free]
    to = {j: set() for j in range(old_w.size)}
    to[old_free].add(new_free)
    for k in new_wave:
        j = min(old_wave, key=lambda j: abs(old_w[j] - new_w[k])) if old_wave else old_free
        to[j].add(k)
    for j in old_wave:
        if not to[j]:
            to[j].add(min(new_wave, key=lambda k: abs(new_w[k] - old_w[j])) if new_wave else new_free)
    out = []
    for j, ks in to.items():
        ks = sorted(ks)
        v = np.asarray([new_v[k] for k in ks], dtype=float)
        wgt = v / v.sum() if v.sum() > 0 else np.full(v.size, 1.0 / v.size)
        out += [(j, k, float(a)) for k, a in zip(ks, wgt)]
    return out
