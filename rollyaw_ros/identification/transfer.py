"""GM from the roll/yaw transfer function near the roll resonance: no wave spectrum needed.

In a long-crested linear sea roll and yaw are both linear in the same wave elevation, so the H1 estimate
R(w) = S_46(w) / (S_66(w) - N_6) (Welch cross spectrum of roll and yaw over the yaw auto spectrum less its
white noise floor) estimates Z4c / Z6c = (h22 F4 - h12 F6) / (h11 F6 - h12 F4) whatever the sea spectrum
(:func:`rollyaw_ros.core.rao.coupled_rao`'s notation; h11 = f C44 - w^2 m44 + i w (B44 + zeta_a B_ref) carries
the GM factor f). Its phase swings through the roll resonance largely independently of the damping magnitude.

The fit: (log f, zeta_a) by weighted least squares of the complex R over the bins of the resonance's
half-power band w in wn (1 -+ zeta) (zeta the fitted total roll damping ratio; the half-width clipped to
[``HALF_WIDTH_MIN``, ``HALF_WIDTH_MAX``]: enough bins at light damping, and no farther from wn than where
the table's frequency dependence stays small; iterated from the starting wn), where constant and frequency-
dependent coefficients of an equivalent-linear roll agree best. Each real and imaginary part of R has the
classical H1 variance |R|^2 (1 - coh^2) / (coh^2 nu) (Bendat & Piersol; coh^2 the roll-yaw coherence, nu the
Welch dof of :func:`~rollyaw_ros.identification.imu_spectra.welch_statistics`): a non-linear roll lowers the
coherence and so widens the uncertainty. The covariance is the Gauss-Newton sandwich with the Hann bin
correlations r_1, r_2 of the same function (the errors of neighbouring bins are correlated as the spectra are),
scaled by the Birge ratio sqrt(chi^2 / dof) when above 1 (a lack of fit the weights do not explain: model
error, e.g. a non-linear roll's equivalent-linear reading, widens the uncertainty instead of hiding).

Given the Welch window and a wave spectrum (the analysis passes the Whittle fit's JONSWAP) the model is the
window-smoothed ratio E[S_46] / E[S_66] that the H1 estimate of Welch spectra expects (:class:`TransferModel`),
not the point ratio: the sea's shape only weights the bins, the GM comes from the phase and shape of R.
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..core.rao import ScaledRao

if TYPE_CHECKING:
    from ..core.vessel import Vessel
    from .response_model import NaturalFrequency

HALF_WIDTH_MIN = 0.15       # band half-width floor (fraction of wn): a few bins at light damping
HALF_WIDTH_MAX = 0.20       # and ceiling: beyond it the equivalent-linear constant-coefficient reading differs
START_HALF_WIDTH = 0.30     # the first pass, around the starting wn
MIN_BINS = 5
ALTERNATIVE_CHI2 = 1.5       # another start's fit within this factor of the best chi^2 per dof is 'as good'
COHERENCE_MIN = 0.05        # bins with less coherence carry no usable phase (weights would be ~0 anyway)


@dataclass(frozen=True)
class TransferFit:
    """Result of :func:`fit_transfer` (``converged`` False with a ``message`` when it could not fit).

    Attributes
    ----------
    converged : bool
        True when the fit converged.
    message : str
        Why not, '' when converged.
    gm_factor, gm_factor_sigma : float
        The fitted GM over the vessel file's and its one sigma, dimensionless.
    zeta_added : float
        The fitted added roll damping, fraction of B_ref.
    bins : int
        Frequency bins fitted.
    omega_lo, omega_hi : float
        The fitted band, rad/s.
    chi2_per_dof : float
        Chi^2 per degree of freedom of the fit, dimensionless.
    alternative : float
        The GM factor of another start's fit, as good, that disagrees (or NaN).
    """

    converged: bool
    message: str = ''
    gm_factor: float = math.nan
    gm_factor_sigma: float = math.nan
    zeta_added: float = math.nan
    bins: int = 0
    omega_lo: float = math.nan
    omega_hi: float = math.nan
    chi2_per_dof: float = math.nan
    alternative: float = math.nan     # the GM factor of another start's fit, as good, that disagrees (or NaN)


def measured_transfer(s_roll: np.ndarray, s_yaw: np.ndarray, s_cross: np.ndarray,
                      noise_yaw: float) -> tuple[np.ndarray, np.ndarray]:
    """(R, coh^2): the H1 roll/yaw transfer estimate and the roll-yaw coherence, on the Welch bins.

    Parameters
    ----------
    s_roll, s_yaw : numpy.ndarray
        Welch spectra of roll and yaw, rad^2 s/rad.
    s_cross : numpy.ndarray
        Their complex cross spectrum, rad^2 s/rad.
    noise_yaw : float
        The yaw's white noise floor, rad^2 s/rad.

    Returns
    -------
    r : numpy.ndarray
        The complex transfer estimate S_46 / (S_66 - N_6), rad/rad.
    coh2 : numpy.ndarray
        The squared coherence, in [0, 1).
    """
    s66 = np.maximum(s_yaw - noise_yaw, 0.5 * s_yaw)
    coh = np.clip(np.abs(s_cross) ** 2 / np.maximum(s_roll * s_yaw, 1e-300), 0.0, 1.0 - 1e-9)
    return s_cross / np.maximum(s66, 1e-300), coh


class TransferModel:
    """Z4c / Z6c of the vessel's table coefficients on ``omega`` with C44 x f and B44 + zeta_a B_ref.

    With ``kernel`` = (offsets in bins, weights) of the Welch segment's spectral window, ``d_omega`` the bin
    spacing and ``wave`` a wave spectrum (a function of omega, its scale irrelevant), the model is what the H1
    estimate of Welch spectra expects: the ratio of the window-smoothed cross spectrum Z4c Z6c* S to the smoothed
    yaw spectrum |Z6c|^2 S, E[S_46] / E[S_66]. The point ratio Z4c / Z6c differs from it where R varies over the
    window's width while S_66 does (a sharp resonance, a peaked sea): each bin then leans towards the neighbours
    with more yaw energy, i.e. the resonance is read shifted towards the wave peak (2.6 % in GM on the linear
    truth at Hs 1.5 m, Tp 9 s, GM -20 %; docs/seastate.md).

    Parameters
    ----------
    vessel : Vessel
        The ship.
    omega : array_like
        The bins, rad/s.
    b_ref : float
        Reference roll damping B_ref, N m s/rad.
    kernel : tuple of numpy.ndarray or None
        (offsets in bins, weights) of the Welch segment's spectral window (with ``wave``).
    d_omega : float or None
        Bin spacing, rad/s (with ``wave``).
    wave : callable or None
        ``wave(omega)``, a wave spectrum (its scale irrelevant); None: the point ratio Z4c / Z6c.
    """

    def __init__(self, vessel: Vessel, omega: ArrayLike, b_ref: float,
                 kernel: tuple[np.ndarray, np.ndarray] | None = None, d_omega: float | None = None,
                 wave: Callable[[np.ndarray], np.ndarray] | None = None) -> None:
        self.vessel, self.b_ref = vessel, float(b_ref)
        omega = np.asarray(omega, dtype=float)
        if wave is None:
            self.coef, self.weights = vessel.coefficients(omega), None
            self.scaled = ScaledRao(self.coef, vessel.C44, self.b_ref)
            return
        offsets, self.weights = kernel
        self.shape = (omega.size, offsets.size)
        fine = (omega[:, None] + offsets[None, :] * d_omega).ravel()
        self.coef = vessel.coefficients(np.maximum(fine, 1e-6), out_of_range='clamp')
        self.scaled = ScaledRao(self.coef, vessel.C44, self.b_ref)
        s = np.asarray(wave(np.maximum(fine, 1e-6)), dtype=float)
        s = np.where(np.isfinite(s) & (s > 0), s, 0.0)
        # A floor keeps the ratio defined where the sea has (numerically) no energy: there the bins weigh alike.
        self.wave = s + 1e-9 * (float(s.max()) if s.max() > 0 else 1.0)

    def rao(self, gm_factor: float, zeta_added: float) -> tuple[np.ndarray, np.ndarray]:
        """The coupled roll and yaw RAOs of the model's coefficients at a GM factor and an added damping.

        Parameters
        ----------
        gm_factor : float
            C44 x this (the GM factor), -.
        zeta_added : float
            Added roll damping, B44 + ``zeta_added`` B_ref (fraction of critical).

        Returns
        -------
        tuple of np.ndarray
            (Z4c rad/m, Z6c rad/m), complex, on the model's fine frequency grid: coupled_rao of those
            coefficients, bit for bit (:class:`~rollyaw_ros.core.rao.ScaledRao`).
        """
        return self.scaled(gm_factor, zeta_added)

    def __call__(self, gm_factor, zeta_added):
        z4, z6 = self.rao(gm_factor, zeta_added)
        if self.weights is None:
            return z4 / z6
        num = (z4 * np.conj(z6) * self.wave).reshape(self.shape) @ self.weights
        den = ((z6.real ** 2 + z6.imag ** 2) * self.wave).reshape(self.shape) @ self.weights
        return num / den

    def derivatives(self, gm_factor: float, zeta_added: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The model and its exact derivatives with respect to log(gm_factor) and zeta_added.

        Only h11 depends on the two parameters (dh11/dlog f = f C44, dh11/dzeta_a = i w B_ref); with
        det = h11 h22 - h12^2, dZ4c/dh11 = -Z4c h22 / det and dZ6c/dh11 = (F6 - Z6c h22) / det, and the smoothed
        ratio's quotient rule follows. The fit's Jacobian (issue 22: the finite differences cost two model
        evaluations per iteration; test_core_cost checks these against them).

        Parameters
        ----------
        gm_factor : float
            C44 x this (the GM factor), -.
        zeta_added : float
            Added roll damping, fraction of B_ref.

        Returns
        -------
        tuple of np.ndarray
            (R, dR/dlog f, dR/dzeta_a) on the model's bins, complex, rad/rad.
        """
        sr = self.scaled
        h11, h22, f6 = sr.h11(gm_factor, zeta_added), sr.h22, sr.f6
        det = h11 * h22 - sr.h12h12
        z4 = sr.z4_numerator / det
        z6 = (h11 * f6 - sr.h12f4) / det
        g4, g6 = -z4 * h22 / det, (f6 - z6 * h22) / det               # dZ/dh11
        dh = (self.vessel.C44 * gm_factor, 1j * sr.omega * self.b_ref)
        if self.weights is None:
            r = z4 / z6
            return (r, *((g4 - r * g6) * d / z6 for d in dh))
        smooth = lambda a: (a * self.wave).reshape(self.shape) @ self.weights   # noqa: E731
        num, den = smooth(z4 * np.conj(z6)), smooth(z6.real ** 2 + z6.imag ** 2)
        r = num / den
        out = [r]
        for d in dh:
            dz4, dz6 = g4 * d, g6 * d
            d_num = smooth(dz4 * np.conj(z6) + z4 * np.conj(dz6))
            d_den = smooth(2.0 * (z6.real * dz6.real + z6.imag * dz6.imag))
            out.append((d_num - r * d_den) / den)
        return tuple(out)


@dataclass(frozen=True)
class Solution:
    """Result of :func:`levenberg_marquardt`.

    Attributes
    ----------
    x : numpy.ndarray
        The parameters at the end.
    cost : float
        Half the sum of squared residuals there.
    jac : numpy.ndarray
        The residuals' Jacobian there.
    success : bool
        True when a convergence test was met.
    message : str
        Why it stopped.
    """

    x: np.ndarray
    cost: float
    jac: np.ndarray
    success: bool
    message: str


def levenberg_marquardt(residuals: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]], x0: ArrayLike,
                        lower: ArrayLike, upper: ArrayLike, ftol: float = 1e-10, xtol: float = 1e-10,
                        max_iter: int = 200) -> Solution:
    """Bounded least squares of a few parameters: projected Levenberg-Marquardt.

    Marquardt's diagonal scaling, each step projected on the box. For the transfer fit's two parameters it
    replaces scipy's ``least_squares(method='trf')``, whose per-iteration overhead was most of the fit's cost
    (issue 22); both end at the same optimum (agreement to 1e-6 in GM factor and chi^2 checked on twelve windows
    when it replaced it; test_seastate's recoveries).

    Parameters
    ----------
    residuals : callable
        ``residuals(x) -> (r, J)``: the residual vector and its Jacobian (len(r), len(x)).
    x0 : array_like
        Start, clipped into the box.
    lower, upper : array_like
        The box.
    ftol : float
        Stop when a step lowers the cost by less than this fraction of it.
    xtol : float
        Stop when no parameter moves by more than xtol (xtol + |x|).
    max_iter : int
        Iteration limit (``success`` False when reached).

    Returns
    -------
    Solution
        The end point, its cost and Jacobian, and whether it converged.
    """
    lo, hi = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    x = np.clip(np.asarray(x0, dtype=float), lo, hi)
    r, j = residuals(x)
    cost = 0.5 * float(r @ r)
    if not math.isfinite(cost):
        return Solution(x, cost, j, False, 'the residuals are not finite at the start')
    lam = 1e-3
    for _ in range(max_iter):
        g, a = j.T @ r, j.T @ j
        scale = np.diag(np.maximum(np.diag(a), 1e-12 * max(float(np.max(np.diag(a))), 1e-300)))
        while True:
            try:
                step = np.linalg.solve(a + lam * scale, -g)
            except np.linalg.LinAlgError:
                step = None
            if step is not None:
                x_new = np.clip(x + step, lo, hi)
                r_new, j_new = residuals(x_new)
                cost_new = 0.5 * float(r_new @ r_new)
                if math.isfinite(cost_new) and cost_new <= cost:
                    break
            lam *= 4.0
            if lam > 1e16:
                return Solution(x, cost, j, True, 'no step lowers the cost')
        moved, gain = np.abs(x_new - x), cost - cost_new
        x, r, j, cost = x_new, r_new, j_new, cost_new
        lam = max(lam / 3.0, 1e-12)
        if gain <= ftol * cost or bool(np.all(moved <= xtol * (xtol + np.abs(x)))):
            return Solution(x, cost, j, True, 'converged')
    return Solution(x, cost, j, False, f'no convergence in {max_iter} iterations')


def _correlation(n, r):
    c = np.eye(n)
    for lag, rho in enumerate(r, start=1):
        c += rho * (np.eye(n, k=lag) + np.eye(n, k=-lag))
    return c


def _fit_band(vessel, omega, meas, coh, nu, r, b_ref, x0, natural, smoothing, restarts=True):
    model = TransferModel(vessel, omega, b_ref, *smoothing)
    rel = np.sqrt((1.0 - coh) / (coh * nu))
    zmin = -0.9 * natural.damping_ratio(math.exp(x0[0]), 0.0, b_ref)[0]
    f_lo, f_hi = natural.factor_bounds()                  # the roll period range of response_model
    lower, upper = [math.log(f_lo), zmin], [math.log(f_hi), 1.5]
    best, x = None, np.array(x0, dtype=float)
    x[0] = float(np.clip(x[0], lower[0] + 1e-9, upper[0] - 1e-9))     # a start at the GM bound stays feasible
    # Iteratively reweighted: the H1 variance scales with the model's |R| (the measured |R| in the weights
    # would favour bins where it came out low, a bias).
    for k in range(2):
        sig = np.abs(model(math.exp(x[0]), x[1])) * rel

        def residuals(y, sig=sig):
            r, d_f, d_z = model.derivatives(math.exp(y[0]), y[1])
            d, d_f, d_z = (meas - r) / sig, -d_f / sig, -d_z / sig
            return (np.concatenate([d.real, d.imag]),
                    np.column_stack([np.concatenate([d_f.real, d_f.imag]), np.concatenate([d_z.real, d_z.imag])]))

        best = None
        # A few damping starts in the first pass (the phase slope fixes it, the level may not); the reweighted
        # pass starts from the first's optimum only (the weights move it by little: the other starts were found
        # to end at the same point to 1e-6, and cost a third of an estimate).
        for z0 in (x[1], 0.05, 0.2) if restarts and k == 0 else (x[1],):
            z0 = float(np.clip(z0, zmin + 1e-3, 1.4))
            sol = levenberg_marquardt(residuals, [x[0], z0], lower, upper)
            if best is None or sol.cost < best.cost:
                best = sol
        x = best.x
    j = best.jac
    n = omega.size
    c = _correlation(n, r)
    cc = np.block([[c, np.zeros((n, n))], [np.zeros((n, n)), c]])
    try:
        bread = np.linalg.inv(j.T @ j)
    except np.linalg.LinAlgError:
        return best, np.full((2, 2), np.nan)
    cov = bread @ (j.T @ cc @ j) @ bread
    return best, cov


def fit_transfer(vessel: Vessel, omega: np.ndarray, s_roll: np.ndarray, s_yaw: np.ndarray, s_cross: np.ndarray,
                 noise_yaw: float, nu: float, r: ArrayLike, natural: NaturalFrequency, b_ref: float,
                 gm_factor0: float = 1.0, iterations: int = 3, kernel: tuple[np.ndarray, np.ndarray] | None = None,
                 d_omega: float | None = None, wave: Callable[[np.ndarray], np.ndarray] | None = None,
                 more_starts: Sequence[float] = ()) -> TransferFit:
    """The :class:`TransferFit` of the measured Welch spectra (on bins ``omega`` inside the table).

    Starting from ``gm_factor0`` and each of ``more_starts`` (GM factors; the fit of lowest chi^2 per dof is kept, and
    ``alternative`` records another acceptable fit whose GM disagrees with it); ``natural`` the vessel's
    :class:`~rollyaw_ros.identification.response_model.NaturalFrequency`.
    ``kernel``, ``d_omega``, ``wave``: the Welch window and a wave spectrum for the smoothed model of
    :class:`TransferModel` (None: the point ratio).

    Parameters
    ----------
    vessel : Vessel
        The ship.
    omega : numpy.ndarray
        The Welch bins inside the table, rad/s.
    s_roll, s_yaw : numpy.ndarray
        Welch spectra of roll and yaw at the bins, rad^2 s/rad.
    s_cross : numpy.ndarray
        Their complex cross spectrum, rad^2 s/rad.
    noise_yaw : float
        The yaw's white noise floor, rad^2 s/rad.
    nu : float
        Equivalent degrees of freedom of the Welch estimate.
    r : array_like
        Periodogram correlation at 1, 2, ... bins apart.
    natural : NaturalFrequency
        The vessel's roll natural frequency of a GM factor.
    b_ref : float
        Reference roll damping B_ref, N m s/rad.
    gm_factor0 : float
        The first starting GM factor, dimensionless.
    iterations : int
        Band iterations around the fitted wn.
    kernel : tuple of numpy.ndarray or None
        (offsets in bins, weights) of the Welch window.
    d_omega : float or None
        Bin spacing, rad/s.
    wave : callable or None
        ``wave(omega)``, a wave spectrum, m^2 s/rad; None: the point ratio.
    more_starts : sequence of float
        Further starting GM factors.

    Returns
    -------
    TransferFit
        The fit of lowest chi^2 per dof (``converged`` False with a message when none converged).
    """
    smoothing = (kernel, d_omega, wave)
    meas, coh = measured_transfer(s_roll, s_yaw, s_cross, noise_yaw)
    fits = []
    for f0 in (gm_factor0, *more_starts):
        fit = _fit_from(vessel, omega, meas, coh, nu, r, natural, b_ref, f0, iterations, smoothing)
        if fit.converged and all(abs(math.log(fit.gm_factor / g.gm_factor)) > 1e-3 for g in fits):
            fits.append(fit)
        elif not fits and fit is not None and not more_starts:
            return fit
    if not fits:
        return _fit_from(vessel, omega, meas, coh, nu, r, natural, b_ref, gm_factor0, iterations, smoothing)
    fits.sort(key=lambda g: g.chi2_per_dof)
    best = fits[0]
    for g in fits[1:]:
        if g.chi2_per_dof <= ALTERNATIVE_CHI2 * max(best.chi2_per_dof, 1.0) and \
                abs(g.gm_factor - best.gm_factor) > 3.0 * math.hypot(g.gm_factor_sigma, best.gm_factor_sigma):
            return dataclasses.replace(best, alternative=g.gm_factor)
    return best


def _fit_from(vessel, omega, meas, coh, nu, r, natural, b_ref, gm_factor0, iterations, smoothing):
    # Start: the widest band around the starting wn, a few GM starts on that same band (comparable costs).
    best = None
    for f in gm_factor0 * np.array([0.85, 1.0, 1.15]):
        res = _band_once(vessel, omega, meas, coh, nu, r, natural, b_ref, np.array([math.log(f), 0.05]),
                         smoothing, half=START_HALF_WIDTH, centre=natural(gm_factor0))
        if res is not None and (best is None or res[0].cost < best[0].cost):
            best = res
    if best is None:
        return TransferFit(False, 'too few coherent bins at the roll resonance')
    x = best[0].x
    for _ in range(iterations):
        res = _band_once(vessel, omega, meas, coh, nu, r, natural, b_ref, x, smoothing, restarts=False)
        if res is None:
            return TransferFit(False, 'too few coherent bins at the roll resonance')
        sol, cov, chi2, band = res
        if np.allclose(sol.x, x, atol=1e-4):
            x = sol.x
            break
        x = sol.x
    var = cov[0, 0] * max(1.0, chi2)
    f = math.exp(x[0])
    f_lo, f_hi = natural.factor_bounds()
    if min(f / f_lo, f_hi / f) < 1.001:
        return TransferFit(False, 'the roll natural frequency at the bound of its search range')
    return TransferFit(bool(sol.success) and math.isfinite(var), sol.message if not sol.success else '', f,
                       f * math.sqrt(var) if var >= 0 else math.nan, float(x[1]), int(np.count_nonzero(band)),
                       float(omega[band][0]), float(omega[band][-1]), chi2)


def _band_once(vessel, omega, meas, coh, nu, r, natural, b_ref, x, smoothing, half=None, centre=None, restarts=True):
    """(solution, covariance, chi^2 per dof, band mask) of one fit in the half-power band of ``x`` (or of
    ``half`` around ``centre``), or None.
    """
    zeta, wn = natural.damping_ratio(math.exp(x[0]), x[1], b_ref)
    half = float(np.clip(zeta, HALF_WIDTH_MIN, HALF_WIDTH_MAX)) if half is None else half
    wn = wn if centre is None else centre
    band = (omega >= wn * (1 - half)) & (omega <= wn * (1 + half)) & (coh > COHERENCE_MIN) & np.isfinite(meas)
    if np.count_nonzero(band) < MIN_BINS:
        return None
    sol, cov = _fit_band(vessel, omega[band], meas[band], coh[band], nu, r, b_ref, x, natural, smoothing, restarts)
    dof = max(2 * np.count_nonzero(band) - 2, 1)
    return sol, cov, 2.0 * sol.cost / dof, band
