"""Other ships for the evaluation of the data-driven model (issue 23 item 2): the default vessel Froude-scaled to
another length, its GM set for a chosen roll period (docs/kalman.md, "The data-driven model").

Froude scaling by lambda = L' / L keeps g and rho: lengths x lambda, mass x lambda^3, moments of inertia and added
moments of inertia x lambda^5, frequencies x lambda^-1/2, radiation damping (kg m^2 / s) x lambda^4.5, exciting
moments per metre of wave amplitude (N m / m) x lambda^3, a viscous block's quadratic roll damping B44q
(N m s^2) x lambda^5 and its linear part (kg m^2 / s) x lambda^4.5. The GM is then chosen so that the uncoupled
roll natural frequency w = sqrt(m g GM / (I44 + A44(w))) gives the period asked for (the truth's own w_ref). Only
core.vessel is used; the truths that simulate these ships share no code with the filters.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..core.errors import InputError
from ..core.vessel import Vessel

INERTIA = ('A44', 'A46', 'A66')
DAMPING = ('B44', 'B46', 'B66', 'B44_visc')


def froude_scaled(vessel: Vessel, length_m: float, roll_period_s: float | None = None, name: str | None = None
                  ) -> Vessel:
    """``vessel`` Froude-scaled to ``length_m``, with its GM set for an uncoupled roll period.

    Parameters
    ----------
    vessel : Vessel
        The vessel.
    length_m : float
        The new length, m.
    roll_period_s : float or None
        The uncoupled roll period, s (None keeps the scaled GM).
    name : str or None
        The new vessel's name (None: from the scale).

    Returns
    -------
    Vessel
        The scaled vessel, SI.

    Raises
    ------
    InputError
        When the length is not finite and > 0, or no positive GM gives that period inside the scaled table.
    """
    lam = float(length_m) / vessel.length
    if not (math.isfinite(lam) and lam > 0):
        raise InputError(f'length must be a finite number > 0 m, got {length_m!r}')
    table = {'omega': vessel.omega / math.sqrt(lam)}
    for key, col in vessel.table.items():
        if key == 'omega':
            continue
        table[key] = np.asarray(col) * (lam ** 5 if key in INERTIA else lam ** 4.5 if key in DAMPING else 1.0)
    viscous = vessel.viscous
    if viscous is not None:          # a model run on this ship must see its damping scaled too
        viscous = replace(viscous, B44q=viscous.B44q * lam ** 5,
                          linear=None if viscous.linear is None else np.asarray(viscous.linear) * lam ** 4.5,
                          source=f'{viscous.source} (Froude-scaled by {lam:.4g})'.strip())
    out = replace(vessel, name=name or f'{vessel.name} scaled to {length_m:g} m', length=vessel.length * lam,
                  beam=vessel.beam * lam, draught=vessel.draught * lam, mass=vessel.mass * lam ** 3,
                  zg=vessel.zg * lam, gm=vessel.gm * lam, I44=vessel.I44 * lam ** 5, I66=vessel.I66 * lam ** 5,
                  I46=vessel.I46 * lam ** 5, omega=table['omega'], table=table, F4=vessel.F4 * lam ** 3,
                  F6=vessel.F6 * lam ** 3, viscous=viscous)
    if roll_period_s is None:
        return out
    w = 2.0 * math.pi / float(roll_period_s)
    lo, hi = out.omega_range
    if not lo <= w <= hi:
        raise InputError(f'a {roll_period_s:g} s roll period ({w:.3g} rad/s) is outside the scaled table '
                         f'[{lo:.3g}, {hi:.3g}] rad/s')
    a44 = float(out.coefficients(w).A44)
    gm = w * w * (out.I44 + a44) / (out.mass * out.g)
    return replace(out, gm=gm)


def variants(vessel: Vessel) -> dict[str, Vessel]:
    """The ships of the data-driven evaluation (60 m with an 8 s roll, 250 m with 14 s and 20 s).

    Parameters
    ----------
    vessel : Vessel
        The vessel to scale (the default vessel).

    Returns
    -------
    dict
        {name: vessel}.
    """
    return {'60m-8s': froude_scaled(vessel, 60.0, 8.0, 'default x 0.4 (60 m), roll 8 s'),
            '250m-14s': froude_scaled(vessel, 250.0, 14.0, 'default x 1.67 (250 m), roll 14 s'),
            '250m-20s': froude_scaled(vessel, 250.0, 20.0, 'default x 1.67 (250 m), roll 20 s')}
