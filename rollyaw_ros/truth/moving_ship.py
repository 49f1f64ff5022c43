"""An independent Monte Carlo truth of a ship moving through an irregular sea (issue 24, docs/underway.md).

It shares no code with the core's spectral calculus (``rollyaw_ros.core.encounter``, ``core.underway``,
``core.statistics``, ``core.wave_spectra``): it reads the vessel's DATA only -- the coefficient table through
``Vessel.coefficients`` (clamped outside the table, as any user of the table must) and the exciting moments through
``Vessel.excitation`` (the heading table or the beam-sea approximation: what the vessel says its moments are) --
and writes everything about the moving ship itself:

* its own JONSWAP (``jonswap`` below: the DNV shape, normalized numerically so that m0 = Hs^2/16);
* one realization of the long-crested sea per run: ``components`` wave components on the vessel's table band,
  one per equal frequency bin at a uniformly random frequency inside it, amplitude sqrt(2 S(w) dw), a uniformly
  random phase; the sea at a point moving with the ship (x = x0 + U t cos(chi) ...) is, in the ship's axes,
  eta(t) = Re sum_k a_k e^{i(w_k t - K_k U t cos(beta) + phi_k)}: the encounter phase of each component is its own
  sum, with its own SIGNED encounter frequency w_k - K_k U cos(beta), K_k = w_k^2 / g;
* the steady response to each component from its own 2x2 solve at that signed frequency,
  [-we^2 (M + A(|we|)) + i we B(|we|) + C] X = a F(w, beta) (the physical equations at the frequency the ship
  sees; no conjugation rule: a negative we is simply a negative frequency), with the Salvesen-Tuck-Faltinsen
  speed terms written out again here from the table's A22, B22, A24, B24 when ``speed_terms`` (scipy's PCHIP of
  the columns, at |we| clamped to the table);
* time series of roll (and its rate, differentiated analytically) sampled every ``dt`` s over ``duration`` s
  per run, as the sum over the components (in chunks of time: e^{i we (t0 + k dt)} = e^{i we t0} e^{i we k dt});
* statistics from the samples: the roll variance (m0), the roll-rate variance (m2), the zero upcrossings counted
  in the record (its rate against Rice's sqrt(m2/m0) / 2 pi at the encounter frequency), each with the standard
  error from the spread between runs.

The sea is stationary and the ship linear (a vessel with quadratic roll damping: give its equivalent linear
vessel; the truth of the nonlinear damping at zero speed is :mod:`.rk4_truth`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import PchipInterpolator

if TYPE_CHECKING:
    from ..core.vessel import Vessel


def jonswap(omega: ArrayLike, hs: float, tp: float, gamma: float = 3.3) -> np.ndarray:
    """One-sided JONSWAP spectrum, sigma 0.07 / 0.09, normalized numerically on its own fine grid (m0 = Hs^2 / 16).

    Parameters
    ----------
    omega : array_like
        Wave frequencies, rad/s.
    hs : float
        Significant wave height, m.
    tp : float
        Peak period, s.
    gamma : float
        Peak enhancement factor, dimensionless.

    Returns
    -------
    numpy.ndarray
        S(omega), m^2 s/rad.
    """
    wp = 2.0 * math.pi / tp

    def shape(w):
        w = np.asarray(w, dtype=float)
        with np.errstate(divide='ignore', over='ignore', invalid='ignore', under='ignore'):
            pm = np.where(w > 0, w ** -5.0 * np.exp(-1.25 * (wp / np.where(w > 0, w, 1.0)) ** 4), 0.0)
        sig = np.where(w <= wp, 0.07, 0.09)
        return pm * gamma ** np.exp(-(w - wp) ** 2 / (2.0 * sig ** 2 * wp ** 2))

    grid = np.linspace(0.05 * wp, 12.0 * wp, 200001)
    area = float(np.sum(0.5 * (shape(grid[1:]) + shape(grid[:-1])) * np.diff(grid)))
    tail = 0.25 * (12.0 * wp) ** -4          # int_{12 wp}^inf w^-5 dw (the exponential and gamma^r are 1 there)
    return hs ** 2 / 16.0 * shape(omega) / (area + tail)


@dataclass(frozen=True)
class MovingShipRun:
    """Sample statistics of the Monte Carlo (SI): per-run arrays and their means with standard errors.

    Attributes
    ----------
    roll_m0_runs : numpy.ndarray
        Roll variance, one per run, rad^2.
    roll_m2_runs : numpy.ndarray
        Roll-rate variance, one per run, rad^2/s^2.
    roll_upcrossings_runs : numpy.ndarray
        Zero upcrossings of roll counted per run.
    duration, dt : float
        Record length and sample interval, s.
    components : int
        Wave components per run.
    encounter_frequencies : numpy.ndarray
        The signed encounter frequencies of the last run's components, rad/s.
    """

    roll_m0_runs: np.ndarray          # rad^2, one per run
    roll_m2_runs: np.ndarray          # rad^2/s^2
    roll_upcrossings_runs: np.ndarray  # zero upcrossings counted per run
    duration: float
    dt: float
    components: int
    encounter_frequencies: np.ndarray  # the signed encounter frequencies of the last run's components, rad/s

    @property
    def runs(self) -> int:
        """The number of runs."""
        return self.roll_m0_runs.size

    @staticmethod
    def _mean_se(x):
        return float(np.mean(x)), float(np.std(x, ddof=1) / math.sqrt(x.size)) if x.size > 1 else math.nan

    @property
    def roll_m0(self) -> tuple[float, float]:
        """(mean, standard error) of the roll variance, rad^2."""
        return self._mean_se(self.roll_m0_runs)

    @property
    def roll_m2(self) -> tuple[float, float]:
        """(mean, standard error) of the roll-rate variance, rad^2/s^2."""
        return self._mean_se(self.roll_m2_runs)

    @property
    def roll_upcrossing_rate(self) -> tuple[float, float]:
        """(mean, standard error) of the counted zero-upcrossing rate of roll, 1/s."""
        return self._mean_se(self.roll_upcrossings_runs / self.duration)


def _speed_terms(vessel, w_abs, speed):
    """The STF forward-speed additions (dm46, dm64, dm66, dB46, dB64, dB66) at |we| clamped to the table."""
    lo, hi = float(vessel.omega[0]), float(vessel.omega[-1])
    wc = np.clip(w_abs, lo, hi)
    col = {k: PchipInterpolator(vessel.omega, vessel.table[k])(wc) for k in ('A22', 'B22', 'A24', 'B24')}
    u = speed
    return (u / wc ** 2 * col['B24'], -u / wc ** 2 * col['B24'], u * u / wc ** 2 * col['A22'],
            -u * col['A24'], u * col['A24'], u * u / wc ** 2 * col['B22'])


def component_response(vessel: Vessel, omega: ArrayLike, speed: float, beta: float, speed_terms: bool = True
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The signed encounter frequencies of wave components and the roll and yaw from the 2x2 solve there.

    Parameters
    ----------
    vessel : Vessel
        The vessel (its data only).
    omega : array_like
        Wave frequencies of the components, rad/s.
    speed : float
        Ship speed, m/s.
    beta : float
        Relative heading, rad (module docstring).
    speed_terms : bool
        Include the STF forward-speed additions.

    Returns
    -------
    tuple of numpy.ndarray
        (we, X4, X6): signed encounter frequencies (rad/s) and the complex roll and yaw per metre of wave
        amplitude (rad/m).
    """
    w = np.asarray(omega, dtype=float)
    g = vessel.g
    we = w - w * w / g * speed * math.cos(beta)
    wa = np.maximum(np.abs(we), 1e-9)
    c = vessel.coefficients(wa, out_of_range='clamp')
    m44, m46, m64, m66 = c.I44 + c.A44, -c.I46 + c.A46, -c.I46 + c.A46, c.I66 + c.A66
    b44, b46, b64, b66 = c.B44, c.B46, c.B46, c.B66
    if speed_terms and speed > 0 and all(k in vessel.table for k in ('A22', 'B22', 'A24', 'B24')):
        d = _speed_terms(vessel, wa, speed)
        m46, m64, m66 = m46 + d[0], m64 + d[1], m66 + d[2]
        b46, b64, b66 = b46 + d[3], b64 + d[4], b66 + d[5]
    s = np.where(we < 0, -wa, wa)                 # the signed frequency the ship sees (|we| >= 1e-9)
    h11 = -s * s * m44 + 1j * s * b44 + c.C44
    h12 = -s * s * m46 + 1j * s * b46
    h21 = -s * s * m64 + 1j * s * b64
    h22 = -s * s * m66 + 1j * s * b66
    f4, f6 = vessel.excitation(w, beta)
    det = h11 * h22 - h12 * h21
    return s, (h22 * f4 - h12 * f6) / det, (h11 * f6 - h21 * f4) / det


def simulate(vessel: Vessel, hs: float, tp: float, gamma: float, speed: float, beta: float,
             rng: np.random.Generator, runs: int = 20, duration: float = 3600.0, dt: float = 0.5,
             components: int = 400, speed_terms: bool = True, chunk: int = 2048) -> MovingShipRun:
    """Monte Carlo of the moving ship (module docstring): ``runs`` independent seas, each sampled every ``dt``.

    Parameters
    ----------
    vessel : Vessel
        The vessel (its data only).
    hs : float
        Significant wave height, m.
    tp : float
        Peak period, s.
    gamma : float
        JONSWAP peak enhancement, dimensionless.
    speed : float
        Ship speed, m/s.
    beta : float
        Relative heading, rad.
    rng : numpy.random.Generator
        The random source (seeded by the caller).
    runs : int
        Independent seas.
    duration, dt : float
        Record length and sample interval, s.
    components : int
        Wave components per run.
    speed_terms : bool
        Include the STF forward-speed additions.
    chunk : int
        Samples per vectorized block (memory, not results).

    Returns
    -------
    MovingShipRun
        The sample statistics.
    """
    lo, hi = float(vessel.omega[0]), float(vessel.omega[-1])
    edges = np.linspace(lo, hi, components + 1)
    dw = edges[1] - edges[0]
    n = int(round(duration / dt))
    t_all = np.arange(n) * dt
    m0 = np.empty(runs)
    m2 = np.empty(runs)
    ups = np.empty(runs)
    we = None
    for r in range(runs):
        w = edges[:-1] + dw * rng.uniform(0.0, 1.0, components)
        amp = np.sqrt(2.0 * jonswap(w, hs, tp, gamma) * dw)
        phase = np.exp(1j * rng.uniform(0.0, 2.0 * math.pi, components))
        we, x4, _ = component_response(vessel, w, speed, beta, speed_terms)
        b = x4 * amp * phase                       # complex roll amplitude of each component
        sq, sq_rate, count, prev = 0.0, 0.0, 0, None
        base = np.exp(1j * np.outer(t_all[:chunk], we))           # e^{i we (k dt)} within a chunk
        for start in range(0, n, chunk):
            rows = min(chunk, n - start)
            shift = np.exp(1j * we * t_all[start])                  # e^{i we t0}: the chunk's start
            z = base[:rows] @ (b * shift)
            roll = z.real
            rate = (base[:rows] @ (1j * we * b * shift)).real
            sq += float(np.dot(roll, roll))
            sq_rate += float(np.dot(rate, rate))
            series = roll if prev is None else np.concatenate([[prev], roll])
            count += int(np.count_nonzero((series[:-1] < 0) & (series[1:] >= 0)))
            prev = roll[-1]
        m0[r] = sq / n
        m2[r] = sq_rate / n
        ups[r] = count
    return MovingShipRun(roll_m0_runs=m0, roll_m2_runs=m2, roll_upcrossings_runs=ups, duration=n * dt, dt=dt,
                         components=components, encounter_frequencies=we)
