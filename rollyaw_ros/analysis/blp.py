"""The best linear predictor (BLP) of a truth's roll: the forecast-skill limit of any linear filter (issue 26 item 1;
docs/kalman.md, "Best linear predictor").

For a stationary process y (the roll) observed in white noise v, z_k = y_k + v_k, the minimum mean-square linear
predictor of y(t + h) from the past observations z(s), s <= t, is the Wiener-Kolmogorov predictor. Since v is white
and independent of everything before, E[y(t+h) | past] = E[z(t+h) | past] for h > 0, so the predictor of y(t+h)
is the linear regression of the *noisy* z(t+h) on the past z: it can be learnt from noisy records alone. Two ways
here:

* :func:`fit_direct` / :class:`DirectPredictor`: the regression itself on a long record of the same sea (a separate
  realization of the same truth), one set of coefficients per horizon (direct, not an iterated AR: the iterated
  AR is the BLP only when the process is exactly AR of that order). The regressors are the means of the noisy
  samples over ``order`` consecutive blocks of ``step`` s before the origin (``order`` x ``step`` s of history, 25.6 s
  by default) and an intercept; every sample of those blocks enters, so nothing of the IMU's information in the
  window is dropped but the within-block shape;
* :func:`wiener_coefficients`: the same predictor from a known autocovariance (Toeplitz normal equations with the
  noise variance on the diagonal) and its exact mean-square error: the closed form the regression is tested
  against.

The regression on a finite window is the BLP restricted to that window; with 25.6 s of history (almost two roll
periods of a 15 s roll) the truncation costs less than the estimation error of the filters compared with it
(measured in docs/kalman.md). Nothing of the filters enters.

That is the limit issue 26 names: the best linear predictor from the roll alone. The IMU also measures the
heading, whose wave-frequency part is another noisy view of the same waves; :func:`leave_one_out` with
``heading`` adds :func:`heading_features` (the heading's block means over the last :data:`HEADING_BLOCKS` s, each
about the newest, so the course itself does not enter) to the regressors: the best linear predictor of the roll
from everything the IMU gives, a lower bar (docs/kalman.md, *The heading's information*).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..core.errors import InputError

ORDER = 128         # blocks of history: 25.6 s at 0.2 s
STEP_S = 0.2        # s per block (at least one IMU sample)


SLOW_ORDER = 64     # blocks when the IMU is slower than one sample per block (a 1 Hz IMU: 64 s of samples)
HEADING_BLOCKS = 16     # heading regressors: block means over the HEADING_BLOCKS blocks before the newest,
HEADING_STEP_S = 1.0    # of this length (s), each about the newest block's


def _block(rate, step):
    d = max(1, int(round(float(step) * float(rate))))
    return d


def default_order(rate: float, step: float = STEP_S) -> int:
    """Blocks of history: ORDER (25.6 s at 0.2 s) when a block holds an IMU sample, else SLOW_ORDER samples.

    SLOW_ORDER is 64 s at 1 Hz: the issue's AR(64).

    Parameters
    ----------
    rate : float
        IMU sample rate, Hz.
    step : float
        Block length, s.

    Returns
    -------
    int
        The order.
    """
    return ORDER if float(step) * float(rate) >= 1.0 - 1e-9 else SLOW_ORDER


def features(measured: np.ndarray, rate: float, origins: np.ndarray, order: int = ORDER, step: float = STEP_S
             ) -> np.ndarray:
    """The regressors at sample indices ``origins``: block means of the history, newest first, then 1.

    The means of the ``order`` blocks of ``step`` s ending at each origin, then 1 (the intercept); NaN rows where
    the history does not reach back far enough.

    Parameters
    ----------
    measured : numpy.ndarray
        (K+1, N) roll samples, rad.
    rate : float
        Sample rate, Hz.
    origins : numpy.ndarray
        Sample indices.
    order : int
        Blocks.
    step : float
        Block length, s.

    Returns
    -------
    numpy.ndarray
        (J, N, order + 1), rad (the intercept 1).
    """
    z = np.asarray(measured, dtype=float)
    if z.ndim == 1:
        z = z[:, None]
    d = _block(rate, step)
    c = np.concatenate([np.zeros((1, z.shape[1])), np.cumsum(z, axis=0)])   # c[i] = sum z[:i]
    o = np.asarray(origins, dtype=int)
    ends = o[:, None] + 1 - d * np.arange(order)[None, :]                    # (J, order): block j is [end - d, end)
    starts = ends - d
    ok = starts[:, -1] >= 0
    ends, starts = np.clip(ends, 0, None), np.clip(starts, 0, None)
    f = np.empty((o.size, z.shape[1], order + 1))
    f[..., :order] = np.transpose((c[ends] - c[starts]) / d, (0, 2, 1))
    f[..., order] = 1.0
    f[~ok] = np.nan
    return f


def heading_features(heading: np.ndarray, rate: float, origins: np.ndarray, blocks: int = HEADING_BLOCKS,
                     step: float = HEADING_STEP_S) -> np.ndarray:
    """The heading's regressors at sample indices ``origins``: its recent motion about the newest block.

    The heading is unwrapped along time; the means over ``blocks`` + 1 blocks of ``step`` s ending at each origin
    are taken, and each of the older ``blocks`` minus the newest is a regressor (newest first), so a steady course
    gives zeros whatever it is. NaN rows where the history does not reach back far enough.

    Parameters
    ----------
    heading : numpy.ndarray
        (K+1, N) measured headings, rad.
    rate : float
        Sample rate, Hz.
    origins : numpy.ndarray
        Sample indices.
    blocks : int
        Regressors.
    step : float
        Block length, s.

    Returns
    -------
    numpy.ndarray
        (J, N, blocks), rad.
    """
    psi = np.unwrap(np.asarray(heading, dtype=float), axis=0)
    f = features(psi, rate, origins, blocks + 1, step)[..., :blocks + 1]
    return f[..., 1:] - f[..., :1]


def _heading_span(rate):
    """Samples of history the heading regressors need before an origin (less one)."""
    return (HEADING_BLOCKS + 1) * _block(rate, HEADING_STEP_S) - 1


@dataclass(frozen=True)
class DirectPredictor:
    """Per-horizon regression coefficients on :func:`features` (the direct linear predictor).

    Attributes
    ----------
    horizons : numpy.ndarray
        Horizons, s.
    coef : numpy.ndarray
        (H, order + 1) regression coefficients (the last one rad, the others dimensionless).
    rate : float
        Sample rate, Hz.
    order : int
        Blocks of history.
    step : float
        Block length, s.
    mse : numpy.ndarray
        The residual mean square of each horizon on the training record, rad^2 (noisy target: the forecast MSE
        plus the IMU noise variance).
    rows : int
        The training size.
    """

    horizons: np.ndarray
    coef: np.ndarray
    rate: float
    order: int
    step: float
    mse: np.ndarray
    rows: int

    def forecasts_at(self, measured: np.ndarray, origins: np.ndarray) -> np.ndarray:
        """Forecasts of the roll at ``origins`` + each horizon, NaN without enough history.

        Parameters
        ----------
        measured : numpy.ndarray
            (K+1, N) roll samples, rad.
        origins : numpy.ndarray
            Sample indices.

        Returns
        -------
        numpy.ndarray
            (J, H, N), rad.
        """
        f = features(measured, self.rate, origins, self.order, self.step)    # (J, N, p + 1)
        return np.einsum('jnp,hp->jhn', f, self.coef)


def _design(z, rate, hidx, order, step, first, heading=None):
    d = _block(rate, step)
    lo = max(int(first), order * d - 1, _heading_span(rate) if heading is not None else 0)
    origins = np.arange(lo, z.shape[0] - int(hidx.max()))
    p = order + 1 + (HEADING_BLOCKS if heading is not None else 0)
    if origins.size * z.shape[1] < 4 * p:
        raise InputError(f'the best linear predictor needs more training data than {origins.size} origins x '
                         f'{z.shape[1]} runs for {p} coefficients')
    a = features(z, rate, origins, order, step)                               # (J, N, p + 1)
    if heading is not None:
        a = np.concatenate([a, heading_features(heading, rate, origins)], axis=-1)
    y = np.stack([z[origins + k] for k in hidx], axis=-1)                      # (J, N, H)
    return a, y, d


def fit_direct(measured: np.ndarray, rate: float, horizons: ArrayLike, order: int = ORDER, step: float = STEP_S,
               first: int = 0) -> DirectPredictor:
    """The direct linear predictor of ``measured`` ``horizons`` ahead, least squares pooled over every origin.

    The targets are the noisy samples: their noise is independent of the past, so the regression converges to
    the predictor of the noise-free roll.

    Parameters
    ----------
    measured : numpy.ndarray
        A long (K+1, N) record, rad: N independent runs of the same sea.
    rate : float
        Sample rate, Hz.
    horizons : array_like
        Horizons, s, >= 0.
    order : int
        Blocks of history.
    step : float
        Block length, s.
    first : int
        First sample index of an origin.

    Returns
    -------
    DirectPredictor
        The fitted predictor.

    Raises
    ------
    InputError
        For non-finite samples, a negative horizon or too little training data.
    """
    z = np.asarray(measured, dtype=float)
    if z.ndim == 1:
        z = z[:, None]
    h = np.asarray(horizons, dtype=float).reshape(-1)
    hidx = np.round(h * rate).astype(int)
    if np.any(hidx < 0) or not np.all(np.isfinite(z)):
        raise InputError('the best linear predictor needs finite training samples and horizons >= 0 s')
    a, y, d = _design(z, rate, hidx, order, step, first)
    a, y = a.reshape(-1, order + 1), y.reshape(-1, hidx.size)
    scale = np.sqrt(np.mean(a * a, axis=0))                                   # equilibrate, then solve
    scale[scale == 0] = 1.0
    coef, *_ = np.linalg.lstsq(a / scale, y, rcond=None)
    coef = (coef / scale[:, None]).T
    resid = y - a @ coef.T
    return DirectPredictor(horizons=h, coef=coef, rate=float(rate), order=int(order), step=d / float(rate),
                           mse=np.mean(resid * resid, axis=0), rows=int(a.shape[0]))


def wiener_coefficients(acov: ArrayLike, noise_var: float, order: int, h: int) -> tuple[np.ndarray, float]:
    """The best linear predictor of y(k + h) from z(k), z(k-1), ..., z(k - order + 1), z = y + v.

    For a stationary y with autocovariance ``acov`` and white v of variance ``noise_var``:
    (R + noise_var I) a = r, R_ij = acov(|i - j|), r_i = acov(h + i); mse = acov(0) - a . r, the error of
    y(k + h) (not of z).

    Parameters
    ----------
    acov : array_like
        Autocovariance at lags 0, 1, ... samples (at least order + h of them), rad^2.
    noise_var : float
        Variance of v, rad^2.
    order : int
        Samples of history.
    h : int
        Horizon, samples.

    Returns
    -------
    tuple of (numpy.ndarray, float)
        a (order,), dimensionless, and mse, rad^2.

    Raises
    ------
    InputError
        When ``acov`` has fewer than order + h lags.
    """
    r = np.asarray(acov, dtype=float)
    if r.size < order + h:
        raise InputError(f'the autocovariance needs at least {order + h} lags, got {r.size}')
    idx = np.abs(np.subtract.outer(np.arange(order), np.arange(order)))
    big = r[idx] + float(noise_var) * np.eye(order)
    rhs = r[h + np.arange(order)]
    a = np.linalg.solve(big, rhs)
    return a, float(r[0] - a @ rhs)


def leave_one_out(measured: np.ndarray, rate: float, horizons: ArrayLike, origins: np.ndarray,
                  extra: np.ndarray | None = None, order: int | None = None, step: float = STEP_S, first: int = 0,
                  heading: np.ndarray | None = None, extra_heading: np.ndarray | None = None) -> np.ndarray:
    """Forecasts of each run of ``measured`` by the direct predictor fitted on every *other* run.

    And on the runs of ``extra``: each run is predicted by a predictor that never saw it (normal equations
    summed per run, the run's own share removed). With ``heading`` the regressors include
    :func:`heading_features` (the predictor from the IMU's roll and heading).

    Parameters
    ----------
    measured : numpy.ndarray
        (K+1, N) roll samples, rad.
    rate : float
        Sample rate, Hz.
    horizons : array_like
        Horizons, s, >= 0.
    origins : numpy.ndarray
        Sample indices of the forecasts.
    extra : numpy.ndarray or None
        More realizations of the same sea, (K'+1, N') rad, or None.
    order : int or None
        Blocks of history (None: :func:`default_order`).
    step : float
        Block length, s.
    first : int
        First sample index of a training origin.
    heading : numpy.ndarray or None
        (K+1, N) measured headings of the same runs, rad, or None (the roll alone).
    extra_heading : numpy.ndarray or None
        The headings of ``extra`` (required with ``heading`` and ``extra``), rad.

    Returns
    -------
    numpy.ndarray
        (J, H, N) forecasts, rad (NaN where an origin's history is too short).

    Raises
    ------
    InputError
        For non-finite samples, a negative horizon, too little training data, or headings missing or not
        of the roll's shape.
    """
    z = np.asarray(measured, dtype=float)
    h = np.asarray(horizons, dtype=float).reshape(-1)
    hidx = np.round(h * rate).astype(int)
    order = default_order(rate, step) if order is None else int(order)
    if np.any(hidx < 0) or not np.all(np.isfinite(z)):
        raise InputError('the best linear predictor needs finite training samples and horizons >= 0 s')
    if heading is not None:
        heading = np.asarray(heading, dtype=float)
        if heading.shape != z.shape or not np.all(np.isfinite(heading)):
            raise InputError("the headings must be finite and of the roll samples' shape")
        if extra is not None and (extra_heading is None or np.shape(extra_heading) != np.shape(extra)):
            raise InputError("the extra runs need their headings, of their roll samples' shape")
    a, y, _ = _design(z, rate, hidx, order, step, first, heading)
    scale = np.sqrt(np.mean(a * a, axis=(0, 1)))
    scale[scale == 0] = 1.0
    a = a / scale
    gram = np.einsum('jnp,jnq->npq', a, a)                                     # per run
    cross = np.einsum('jnp,jnh->nph', a, y)
    tot_g, tot_c = gram.sum(axis=0), cross.sum(axis=0)
    if extra is not None:
        ea, ey, _ = _design(np.asarray(extra, dtype=float), rate, hidx, order, step, first,
                            None if heading is None else np.asarray(extra_heading, dtype=float))
        ea = ea / scale
        tot_g = tot_g + np.einsum('jnp,jnq->pq', ea, ea)
        tot_c = tot_c + np.einsum('jnp,jnh->ph', ea, ey)
    f = features(z, rate, origins, order, step)                                # (J, N, p + 1)
    if heading is not None:
        f = np.concatenate([f, heading_features(heading, rate, origins)], axis=-1)
    f = f / scale
    out = np.empty((len(origins), h.size, z.shape[1]))
    for r in range(z.shape[1]):
        coef = np.linalg.solve(tot_g - gram[r], tot_c - cross[r])              # (p + 1, H)
        out[:, :, r] = f[:, r] @ coef
    return out
