"""The stability verdict: does the GM the ship's roll implies still match the vessel file.

With d = GM_est / GM_file - 1 (the fractional change), s its standard deviation, tol the tolerance (default
0.10) and k the confidence half-width in sigmas (default 2, about 95 % two-sided):

* ``unknown``: no usable estimate, or k s > tol: the window cannot tell a change of the tolerance from none;
* ``warn``: |d| > k s (the change is significant: no change is excluded at level k) AND |d| + k s >= tol
  (a change of at least the tolerance lies inside, or below, the confidence interval): the data are
  consistent with the GM having moved by the tolerance or more, and not with no change;
* ``ok``: otherwise.

A bare |d| > tol would fire only about half the time when the GM has moved by exactly the tolerance; this rule
fires for a true change of +-tol whenever the interval covers the truth and s < tol / (2 k), and at 0 % only on
a k-sigma excursion that also reaches within k s of the tolerance (false-alarm rate below the two-sided k-sigma
tail, 4.6 % at k = 2, if the sigmas are right: the evaluation measures it, docs/seastate.md). Changes much
smaller than the tolerance but significant (|d| + k s < tol) stay ``ok``.
"""
from __future__ import annotations

import math


def verdict(gm: float, gm_sigma: float, gm_file: float, tolerance: float = 0.10, sigmas: float = 2.0,
            window_s: float = math.nan, usable: bool = True, why: str = '', source: str = 'roll',
            doubt: str = '') -> tuple[str, str]:
    """The GM verdict (status, message) of one estimate against the vessel file (rules in the module docstring).

    Status 'ok' | 'warn' | 'unknown', message with the evidence (``source``: what the GM was read from, e.g.
    'roll (Whittle fit)' or 'roll and yaw (transfer function)'). ``doubt``: why the estimate cannot be trusted
    whatever its sigma (a model-adequacy rule, docs/seastate.md): 'unknown'.

    Parameters
    ----------
    gm, gm_sigma : float
        Estimated metacentric height and its one sigma, m (NaN: not estimated).
    gm_file : float
        The vessel file's metacentric height, m.
    tolerance : float
        Relative GM change the verdict judges, dimensionless (0.10: 10 %).
    sigmas : float
        Confidence half-width k in sigmas.
    window_s : float
        Span of data the estimate came from, s (for the message).
    usable : bool
        False: no usable estimate ('unknown').
    why : str
        Why there is no usable estimate (for the message).
    source : str
        What the GM was read from (for the message).
    doubt : str
        Why the estimate cannot be judged whatever its sigma, or ''.

    Returns
    -------
    status : str
        'ok' | 'warn' | 'unknown'.
    message : str
        The evidence, one line (GM in m, changes in %).
    """
    if not usable or not (math.isfinite(gm) and math.isfinite(gm_sigma) and gm_file > 0):
        return 'unknown', f'GM not estimated ({why or "no usable fit"}); vessel file GM {gm_file:.3g} m'
    d, s = gm / gm_file - 1.0, gm_sigma / gm_file
    evidence = (f'GM {gm:.3g} +/- {gm_sigma:.2g} m (1 sigma) from {window_s:.0f} s of {source} vs the vessel '
                f'file {gm_file:.3g} m: change {100 * d:+.1f} % +/- {100 * s:.1f} %')
    if doubt:
        return 'unknown', f'{evidence}; cannot judge: {doubt}'
    if sigmas * s > tolerance:
        return 'unknown', (f'{evidence}; too uncertain to judge a {100 * tolerance:.0f} % tolerance '
                           f'({sigmas:g} sigma = {100 * sigmas * s:.1f} %)')
    if abs(d) > sigmas * s and abs(d) + sigmas * s >= tolerance:
        return 'warn', (f'{evidence}; significant ({abs(d) / s:.1f} sigma) and a change of '
                        f'{100 * tolerance:.0f} % or more is within its {sigmas:g}-sigma interval')
    return 'ok', f'{evidence}; within the {100 * tolerance:.0f} % tolerance'
