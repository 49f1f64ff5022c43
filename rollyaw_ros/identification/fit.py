"""Maximum-likelihood fit of the model response spectra to Welch's estimates (Whittle), and its uncertainty.

For each channel c (roll, yaw) and frequency bin k of the fit band, Welch's estimate is approximately
E_ck chi^2_nu / nu with E_ck the model spectrum smoothed by the segment's spectral window
(:func:`~rollyaw_ros.identification.imu_spectra.smoothing_kernel`) plus the channel's noise floor. The fit
minimizes the composite (marginal) Whittle negative log-likelihood

    l(x) = nu/2 sum_c sum_k [log E_ck(x) + S^_ck / E_ck(x)]

over x = (log Hs, log Tp, gamma, log f, log zeta_a) (L-BFGS-B within bounds, several starts). Neither the
bins (neighbouring Hann bins are 44 % correlated) nor the channels (roll and yaw are driven by the same waves:
the periodograms correlate as the squared coherence of the model) are independent, so the covariance is
Godambe's sandwich, not the inverse Hessian alone: with G_ck = d log E_ck / dx,

    H = G^T G,  J = G^T R G,  cov(x) = (2 / nu) H^-1 J H^-1,

R_(ck),(c'k') = r_|k-k'| (1 for c = c', else sqrt(coh_k coh_k')), r_j the Hann bin correlation and nu the
overlap-corrected degrees of freedom (:func:`~rollyaw_ros.identification.imu_spectra.welch_statistics`). It is
the Fisher information of the Whittle likelihood corrected for those correlations, with nothing tuned:
evaluation coverage is measured and reported as it is (docs/seastate.md).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import toeplitz
from scipy.optimize import minimize

from .imu_spectra import KERNEL_HALF_BINS, KERNEL_OVERSAMPLE
from .response_model import BOUNDS, PARAMS, ResponseModel, jonswap_any_gamma

if TYPE_CHECKING:
    from ..core.vessel import Vessel

FD_STEP = 1e-4
FLOORS = ('floor_roll', 'floor_yaw')
FLOOR_BOUNDS = (1e-7, 0.1)      # of the channel's largest measured bin
LOG_PARAMS = ('hs', 'tp', 'gm_factor', 'zeta_added') + FLOORS


@dataclass(frozen=True)
class FitResult:
    """A fit's parameters, the covariance of its free ones, the band's spectra and diagnostics.

    The parameters (dict over PARAMS), covariance of x (free parameters only, ``free`` their names), the band's
    spectra (omega, measured and model roll/yaw, the wave spectrum at the bins), and diagnostics.

    Attributes
    ----------
    params : dict
        {name: value} of PARAMS and the noise floors (hs m, tp s, gamma, gm_factor, zeta_added, floors).
    x : numpy.ndarray
        The free parameters in the fit's coordinates (logarithms of LOG_PARAMS).
    free : tuple
        Names of the free parameters (not at a bound).
    cov_x : numpy.ndarray
        Covariance of ``x`` (Godambe sandwich), shape (len(free), len(free)).
    converged : bool
        True when the fit converged with a finite, positive covariance.
    message : str
        Why not, '' when converged.
    nll : float
        Negative log-likelihood at the optimum (without nu/2 and constants).
    omega : numpy.ndarray
        The fit band's bins, rad/s.
    measured, expected : tuple
        Measured and model spectra (roll, yaw) at the bins, rad^2 s/rad.
    wave : numpy.ndarray
        The fitted wave spectrum at the bins, m^2 s/rad.
    rao2 : tuple
        (|Z4c|^2, |Z6c|^2) at the bins, rad^2/m^2.
    coherence : numpy.ndarray
        The model's roll-yaw squared coherence at the bins, dimensionless.
    evaluations : int
        Likelihood evaluations.
    at_bound : tuple
        Names of the parameters at a bound.
    """

    params: dict
    x: np.ndarray
    free: tuple
    cov_x: np.ndarray
    converged: bool
    message: str
    nll: float
    omega: np.ndarray
    measured: tuple
    expected: tuple
    wave: np.ndarray
    rao2: tuple
    coherence: np.ndarray
    evaluations: int
    at_bound: tuple = ()


def to_x(p: dict[str, float], names: Sequence[str]) -> np.ndarray:
    """The fit's coordinates of parameters ``p``: the logarithm of LOG_PARAMS, the others as they are.

    Parameters
    ----------
    p : dict
        {name: value} (SI).
    names : sequence of str
        The parameters, in order.

    Returns
    -------
    numpy.ndarray
        x, shape (len(names),).
    """
    return np.array([math.log(p[n]) if n in LOG_PARAMS else p[n] for n in names])


def from_x(x: ArrayLike, names: Sequence[str], fixed: dict[str, float]) -> dict[str, float]:
    """The parameters of coordinates ``x`` (the inverse of :func:`to_x`), with the ``fixed`` ones.

    Parameters
    ----------
    x : array_like
        The coordinates of ``names``.
    names : sequence of str
        The free parameters, in order.
    fixed : dict
        {name: value} of the parameters held fixed (SI).

    Returns
    -------
    dict
        {name: value} of every parameter (SI).
    """
    p = dict(fixed)
    for n, v in zip(names, x):
        p[n] = math.exp(v) if n in LOG_PARAMS else float(v)
    return p


def x_bounds(names: Sequence[str], gm_bounds: tuple[float, float] | None = None) -> list[tuple[float, float]]:
    """Bounds of x; ``gm_bounds`` the GM factor's (the vessel's roll period range, NaturalFrequency).

    Parameters
    ----------
    names : sequence of str
        The free parameters, in order.
    gm_bounds : tuple of float or None
        (f_lo, f_hi) of the GM factor; None: BOUNDS'.

    Returns
    -------
    list of tuple
        (lo, hi) of each coordinate of x (logarithms for LOG_PARAMS).
    """
    bounds = {**BOUNDS, **{f: FLOOR_BOUNDS for f in FLOORS}}
    if gm_bounds is not None:
        bounds['gm_factor'] = tuple(gm_bounds)
    return [tuple(math.log(b) for b in bounds[n]) if n in LOG_PARAMS else bounds[n] for n in names]


class WhittleFit:
    """The Whittle likelihood of one window's measured spectra.

    Measured bins ``omega`` (uniform, spacing ``d_omega``, all with their kernel support inside the table), Welch
    estimates ``s_roll``, ``s_yaw`` (None: roll only) and the cross spectrum ``s_cross`` (None: the composite likelihood
    of the two marginals; given: the bivariate one), noise floors, degrees of freedom ``nu`` and bin correlations ``r``.

    Parameters
    ----------
    vessel : Vessel
        The ship.
    omega : array_like
        The fit band's bins, rad/s, uniform.
    d_omega : float
        Their spacing, rad/s.
    kernel : tuple of numpy.ndarray
        (offsets in bins, weights) of :func:`~rollyaw_ros.identification.imu_spectra.smoothing_kernel`.
    s_roll : array_like
        Welch estimate of roll at the bins, rad^2 s/rad.
    s_yaw : array_like or None
        Welch estimate of yaw, rad^2 s/rad; None: roll only.
    noise : sequence of float
        Noise floors of roll (and yaw), rad^2 s/rad.
    nu : float
        Equivalent degrees of freedom of the Welch estimate.
    r : array_like
        Periodogram correlation at 1, 2, ... bins apart.
    s_cross : array_like or None
        Welch cross spectrum of roll and yaw, rad^2 s/rad, complex; None: the composite likelihood.
    """

    def __init__(self, vessel: Vessel, omega: ArrayLike, d_omega: float, kernel: tuple[np.ndarray, np.ndarray],
                 s_roll: ArrayLike, s_yaw: ArrayLike | None, noise: Sequence[float], nu: float, r: ArrayLike,
                 s_cross: ArrayLike | None = None) -> None:
        self.omega = np.asarray(omega, dtype=float)
        self.nb = self.omega.size
        offsets, self.weights = kernel
        half = KERNEL_HALF_BINS * KERNEL_OVERSAMPLE
        fine = self.omega[0] + d_omega * np.arange(-half, (self.nb - 1) * KERNEL_OVERSAMPLE + half + 1) \
            / KERNEL_OVERSAMPLE
        self.model = ResponseModel(vessel, fine)
        self.index = KERNEL_OVERSAMPLE * np.arange(self.nb)[:, None] + np.arange(offsets.size)[None, :]
        self.centre = KERNEL_OVERSAMPLE * np.arange(self.nb) + half
        self.meas = [np.asarray(s_roll, dtype=float)] + ([] if s_yaw is None else [np.asarray(s_yaw, dtype=float)])
        self.cross = None if (s_cross is None or s_yaw is None) else np.asarray(s_cross, dtype=complex)
        self.noise = list(noise[:len(self.meas)])
        self.peak = [float(np.max(m)) for m in self.meas]
        self.floors = FLOORS[:len(self.meas)]
        self.nu, self.r = float(nu), np.asarray(r, dtype=float)
        self.evaluations = 0
        self._rao_key = self._wave_key = None          # the last evaluation's RAOs and wave spectrum (_rao, _wave)

    def smooth(self, s: np.ndarray) -> np.ndarray:
        """``s`` on the fine grid smoothed by the segment's spectral window, at the bins.

        Parameters
        ----------
        s : numpy.ndarray
            A spectrum on the model's fine grid (any unit).

        Returns
        -------
        numpy.ndarray
            Its expected Welch estimate at the bins, shape (nb,), same unit.
        """
        return s[self.index] @ self.weights

    def expected(self, p: dict[str, float], extra: bool = False) -> list | tuple:
        """[E_roll, E_yaw] (and E_cross with the bivariate likelihood) at the bins, rad^2 s/rad.

        With ``extra`` also the wave spectrum and |Z4c|^2, |Z6c|^2 at the bin centres and the model's squared
        coherence.

        Parameters
        ----------
        p : dict
            {name: value} of every parameter (SI).
        extra : bool
            True: return the extras too.

        Returns
        -------
        list or tuple
            The expected spectra (list of arrays, rad^2 s/rad); with ``extra`` the tuple (spectra, wave
            m^2 s/rad, (|Z4c|^2, |Z6c|^2) rad^2/m^2, squared coherence).
        """
        self.evaluations += 1
        z4, z6 = self._rao(p['gm_factor'], p['zeta_added'])
        s = self._wave(p['hs'], p['tp'], p['gamma'])
        out = [self.smooth((z4.real ** 2 + z4.imag ** 2) * s) + self.noise[0] + p['floor_roll'] * self.peak[0]]
        if len(self.meas) > 1:
            out.append(self.smooth((z6.real ** 2 + z6.imag ** 2) * s) + self.noise[1]
                       + p['floor_yaw'] * self.peak[1])
        if self.cross is not None or extra:
            cross = self.smooth(z4 * np.conj(z6) * s)
            if self.cross is not None:
                out.append(cross)
        if not extra:
            return out
        coh = np.abs(cross) ** 2 / (out[0] * out[1]) if len(self.meas) > 1 else np.zeros(self.nb)
        c = self.centre
        return out, s[c], (np.abs(z4[c]) ** 2, np.abs(z6[c]) ** 2), np.clip(coh, 0.0, 1.0)

    def _rao(self, gm_factor, zeta_added):
        """The RAOs of the last (gm_factor, zeta_added) kept: a finite-difference gradient changes one parameter at a
        time, so most of its evaluations repeat either the RAOs or the wave spectrum (the same numbers, computed once).
        """
        key = (gm_factor, zeta_added)
        if self._rao_key != key:
            self._rao_key, self._rao_value = key, self.model.rao(gm_factor, zeta_added)
        return self._rao_value

    def _wave(self, hs, tp, gamma):
        """The wave spectrum of the last (hs, tp, gamma) kept (see :meth:`_rao`)."""
        key = (hs, tp, gamma)
        if self._wave_key != key:
            self._wave_key, self._wave_value = key, jonswap_any_gamma(self.model.omega, hs, tp, gamma)
        return self._wave_value

    def nll(self, p: dict[str, float]) -> float:
        """The negative log-likelihood (without nu/2 and constants); 1e300 where the model is not finite.

        Parameters
        ----------
        p : dict
            {name: value} of every parameter (SI).

        Returns
        -------
        float
            The negative log-likelihood.
        """
        value = self._nll(p)
        return value if math.isfinite(value) else 1e300

    def _nll(self, p):
        return float(np.sum(self.terms(p)))

    def terms(self, p: dict[str, float]) -> np.ndarray:
        """The likelihood's term of each bin (roll and yaw together), shape (nb,).

        Parameters
        ----------
        p : dict
            {name: value} of every parameter (SI).

        Returns
        -------
        numpy.ndarray
            The terms, shape (nb,); inf where the bivariate model matrix is not positive definite.
        """
        e = self.expected(p)
        if self.cross is None:
            return sum(np.log(x) + m / x for x, m in zip(e, self.meas))
        er, ey, ec = e
        det = er * ey - (ec.real ** 2 + ec.imag ** 2)
        if np.any(det <= 0):
            return np.full(self.nb, math.inf)
        tr = (ey * self.meas[0] + er * self.meas[1] - 2.0 * (ec * np.conj(self.cross)).real) / det
        return np.log(det) + tr

    def scale_hs(self, p: dict[str, float]) -> dict[str, float]:
        """``p`` with Hs set to the Whittle optimum of a pure scale factor of the wave part (noise kept).

        Parameters
        ----------
        p : dict
            {name: value} of every parameter (SI).

        Returns
        -------
        dict
            A copy with ``hs`` (m) rescaled.
        """
        q = dict(p, hs=1.0)
        e = self.expected(dict(q, floor_roll=0.0, floor_yaw=0.0))
        ratios = [np.sum(np.maximum(m - n, 0.0)) / max(np.sum(x - n), 1e-300)
                  for m, x, n in zip(self.meas, e, self.noise)]
        q['hs'] = min(max(math.sqrt(max(float(np.mean(ratios)), 1e-8)), BOUNDS['hs'][0] * 1.01), BOUNDS['hs'][1])
        return q

    def _matrices(self, p):
        """Model spectral matrices (nb, 2, 2) of the bivariate likelihood."""
        er, ey, ec = self.expected(p)
        m = np.empty((self.nb, 2, 2), dtype=complex)
        m[:, 0, 0], m[:, 1, 1], m[:, 0, 1], m[:, 1, 0] = er, ey, ec, np.conj(ec)
        return m

    def jacobian(self, x: np.ndarray, names: Sequence[str],
                 fixed: dict[str, float]) -> np.ndarray | list[np.ndarray]:
        """The Jacobian of the likelihood's per-bin terms (central differences).

        d log E / dx, rows roll bins then yaw bins (composite); the whitened derivatives M^-1/2 dM M^-1/2 as
        (nb, 4) complex per column (bivariate).

        Parameters
        ----------
        x : numpy.ndarray
            The free parameters' coordinates.
        names : sequence of str
            Their names.
        fixed : dict
            {name: value} of the others (SI).

        Returns
        -------
        numpy.ndarray or list of numpy.ndarray
            Composite: shape (channels x nb, len(x)); bivariate: one (nb, 4) complex array per coordinate.
        """
        cols = []
        if self.cross is not None:
            lam, vec = np.linalg.eigh(self._matrices(from_x(x, names, fixed)))
            w = (vec * lam[:, None, :] ** -0.5) @ np.conj(np.swapaxes(vec, 1, 2))
        for i in range(x.size):
            d = np.zeros_like(x)
            d[i] = FD_STEP
            if self.cross is not None:
                dm = (self._matrices(from_x(x + d, names, fixed)) - self._matrices(from_x(x - d, names, fixed))) \
                    / (2.0 * FD_STEP)
                cols.append((w @ dm @ w).reshape(self.nb, 4))
                continue
            up = np.concatenate(self.expected(from_x(x + d, names, fixed)))
            dn = np.concatenate(self.expected(from_x(x - d, names, fixed)))
            cols.append((np.log(up) - np.log(dn)) / (2.0 * FD_STEP))
        return cols if self.cross is not None else np.stack(cols, axis=1)

    def bins_correlation(self) -> np.ndarray:
        """The (nb, nb) Toeplitz correlation of the periodogram between bins, dimensionless."""
        row = np.zeros(self.nb)
        row[0] = 1.0
        row[1:1 + self.r.size] = self.r[:max(0, self.nb - 1)]
        return toeplitz(row)

    def correlation(self, coh: np.ndarray) -> np.ndarray:
        """R of the module docstring: bins x channels (composite likelihood).

        Parameters
        ----------
        coh : numpy.ndarray
            The model's roll-yaw squared coherence at the bins, dimensionless.

        Returns
        -------
        numpy.ndarray
            R, shape (channels x nb, channels x nb).
        """
        t = self.bins_correlation()
        if len(self.meas) == 1:
            return t
        c = np.sqrt(np.outer(coh, coh)) * t
        return np.block([[t, c], [c, t]])

    def covariance(self, x: np.ndarray, names: Sequence[str], fixed: dict[str, float],
                   coh: np.ndarray) -> tuple[np.ndarray, bool]:
        """(cov(x), ok): the sandwich of the module docstring; ok False when H is singular.

        Parameters
        ----------
        x : numpy.ndarray
            The free parameters' coordinates at the optimum.
        names : sequence of str
            Their names.
        fixed : dict
            {name: value} of the others (SI).
        coh : numpy.ndarray
            The model's squared coherence at the bins.

        Returns
        -------
        cov : numpy.ndarray
            Covariance of x, shape (len(x), len(x)); NaN when H is singular.
        ok : bool
            False when H is singular or a variance is not positive.
        """
        g = self.jacobian(x, names, fixed)
        if self.cross is not None:
            t = self.bins_correlation()
            n = len(g)
            h, j = np.empty((n, n)), np.empty((n, n))
            for a in range(n):
                for b in range(n):
                    h[a, b] = np.sum((g[a] * np.conj(g[b])).real)
                    j[a, b] = np.sum((g[a].T @ t @ np.conj(g[b])).real.diagonal())
            scale = 2.0 / self.nu          # complex Wishart with nu / 2 degrees of freedom
        else:
            h = g.T @ g
            j = g.T @ self.correlation(coh) @ g
            scale = 2.0 / self.nu
        try:
            hinv = np.linalg.inv(h)
        except np.linalg.LinAlgError:
            return np.full((x.size, x.size), np.nan), False
        if not np.all(np.isfinite(hinv)) or np.linalg.cond(h) > 1e14:
            return np.full((x.size, x.size), np.nan), False
        cov = scale * hinv @ j @ hinv
        return 0.5 * (cov + cov.T), bool(np.all(np.diag(cov) > 0))


def starts(fit: WhittleFit, wn_file: float, peaks: Sequence[float], gamma: float,
           gm_bounds: tuple[float, float] | None = None) -> list[dict[str, float]]:
    """Starting points of the fit.

    Wave peaks at the measured roll and yaw peaks and across the table; GM factor 1, the one that puts the roll natural
    frequency at the roll peak and, within ``gm_bounds``, those that put it across the fit band (a ship unlike its
    vessel file rolls anywhere in 5-30 s).

    Parameters
    ----------
    fit : WhittleFit
        The likelihood.
    wn_file : float
        The vessel file's roll natural frequency, rad/s (not used by the rule above).
    peaks : sequence of float
        The measured roll and yaw response peaks, rad/s (NaN: none).
    gamma : float
        The JONSWAP peak enhancement of the starts.
    gm_bounds : tuple of float or None
        (f_lo, f_hi) of the GM factor; None: (0.4, 2.5).

    Returns
    -------
    list of dict
        The starting parameters (SI), Hs scaled to each (:meth:`WhittleFit.scale_hs`).
    """
    lo, hi = fit.omega[0], fit.omega[-1]
    wps = sorted({float(w) for w in (*peaks, lo + 0.2 * (hi - lo), 0.5 * (lo + hi), lo + 0.8 * (hi - lo))
                  if math.isfinite(w)})
    natural = fit.model.natural
    f_lo, f_hi = gm_bounds if gm_bounds is not None else (0.4, 2.5)
    inside = lambda f: min(max(f, f_lo * 1.01), f_hi / 1.01)  # noqa: E731
    fs = {1.0} if f_lo < 1.0 < f_hi else set()
    if math.isfinite(peaks[0]):
        fs.add(inside(natural.factor(peaks[0])))
    fs.update(inside(natural.factor(w)) for w in (lo + 0.1 * (hi - lo), lo + 0.4 * (hi - lo), lo + 0.7 * (hi - lo)))
    out = []
    for wp in wps:
        for f in sorted(fs):
            for z in (0.01, 0.05):
                p = {'hs': 1.0, 'tp': 2.0 * math.pi / wp, 'gamma': gamma, 'gm_factor': f, 'zeta_added': z,
                     'floor_roll': 1e-4, 'floor_yaw': 1e-4}
                out.append(fit.scale_hs(p))
    return out


def _minimize(fit, x0, names, fixed, bounds):
    return minimize(lambda x: fit.nll(from_x(x, names, fixed)), x0, method='L-BFGS-B', bounds=bounds,
                    options={'maxiter': 300, 'ftol': 1e-10, 'gtol': 1e-6})


def run_fit(fit: WhittleFit, peaks: Sequence[float], gamma: float | None = None, n_best: int = 2,
            gm_factor: float | None = None) -> FitResult:
    """Fit (free gamma unless ``gamma`` is given, free GM factor unless ``gm_factor`` is); a :class:`FitResult`.

    The starts and their fits use the composite likelihood (robust far from the optimum); with a cross
    spectrum, the bivariate likelihood is then maximized from the composite optimum.

    Parameters
    ----------
    fit : WhittleFit
        The likelihood.
    peaks : sequence of float
        The measured roll and yaw response peaks, rad/s (NaN: none).
    gamma : float or None
        JONSWAP peak enhancement held fixed; None: fitted.
    n_best : int
        How many of the best starts are optimized.
    gm_factor : float or None
        GM factor held fixed; None: fitted.

    Returns
    -------
    FitResult
        The fit.
    """
    names = tuple(n for n in PARAMS if not (n == 'gamma' and gamma is not None)
                  and not (n == 'gm_factor' and gm_factor is not None)) + fit.floors
    fixed = {'gamma': gamma if gamma is not None else 3.3, 'floor_roll': 0.0, 'floor_yaw': 0.0}
    cross, fit.cross = fit.cross, None
    gm_bounds = fit.model.natural.factor_bounds()
    points = starts(fit, fit.model.wn_file, peaks, fixed['gamma'], gm_bounds)
    if gm_factor is not None:
        fixed['gm_factor'] = float(gm_factor)
        points = [fit.scale_hs(dict(q, gm_factor=float(gm_factor))) for q in points]
    cands = sorted(points, key=fit.nll)[:n_best]
    best = None
    bounds = x_bounds(names, gm_bounds)
    for p0 in cands:
        x0 = np.clip(to_x(p0, names), [b[0] for b in bounds], [b[1] for b in bounds])
        res = _minimize(fit, x0, names, fixed, bounds)
        if best is None or res.fun < best.fun:
            best = res
    fit.cross = cross
    if cross is not None:
        best = _minimize(fit, best.x, names, fixed, bounds)
    x = best.x
    at_bound = [n for n, v, b in zip(names, x, bounds) if min(v - b[0], b[1] - v) < 1e-3]
    fatal = [n for n in at_bound if n in ('hs', 'tp')]      # gm_factor at its bound: the GM verdict's matter
    converged = (best.success or float(np.max(np.abs(best.jac))) < 1e-2 * fit.nb) and not fatal \
        and best.fun < 1e299
    message = '' if converged else (f'{", ".join(fatal)} at its bound' if fatal else str(best.message)[:80])
    free = tuple(n for n in names if n not in at_bound)
    p = from_x(x, names, fixed)
    expected, wave, rao2, coh = fit.expected(p, extra=True)
    cov, ok = fit.covariance(to_x(p, free), free, {k: v for k, v in p.items() if k not in free}, coh) if free \
        else (np.zeros((0, 0)), False)
    if not ok and converged:
        converged, message = False, 'the likelihood is flat in some direction (singular Fisher information)'
    return FitResult(params=p, x=to_x(p, free), free=free, cov_x=cov, converged=converged, message=message,
                     nll=float(best.fun), omega=fit.omega, measured=tuple(fit.meas), expected=tuple(expected[:2]),
                     wave=wave, rao2=rao2, coherence=coh, evaluations=fit.evaluations,
                     at_bound=tuple(at_bound))
