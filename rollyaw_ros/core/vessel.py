"""The vessel model: particulars and the frequency-dependent coefficient table in SI (SPEC sections 2, 3, 8).

:class:`Vessel` holds a validated vessel in SI units (kg, N, m, s, rad); :meth:`Vessel.coefficients`
interpolates its table in wave frequency with a shape-preserving PCHIP and an explicit out-of-range policy:
never a silent extrapolation. :meth:`Vessel.excitation` gives the exciting moments at any relative heading
(docs/underway.md): from the vessel's multi-heading table (:class:`HeadingTable`) when it has one, else from the
beam-sea table by the slender-body approximation of :func:`oblique_factor`. Reading and writing vessel files is
:mod:`rollyaw_ros.io.vessel_file`.
"""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import CubicSpline, PchipInterpolator, PPoly

from .errors import InputError

# Table columns: name -> kind of quantity ('omega' and 'phase' are unit-system independent).
REQUIRED_COLUMNS = {'omega': 'omega', 'A44': 'inertia', 'A46': 'inertia', 'A66': 'inertia',
                    'B44': 'damping', 'B46': 'damping', 'B66': 'damping'}
OPTIONAL_COLUMNS = {'B44_visc': 'damping', 'F4_amp': 'moment', 'F4_phase_deg': 'phase',
                    'F6_amp': 'moment', 'F6_phase_deg': 'phase'}
EXCITATION_COLUMNS = ('F4_amp', 'F4_phase_deg', 'F6_amp', 'F6_phase_deg')
# The zero-speed sway integrals of strip theory that the forward-speed terms of Salvesen, Tuck & Faltinsen (1970)
# need for roll and yaw (core/underway.py): A22 = int a22 dxi (kg), B22 (kg/s), A24 = int a24 dxi (kg m), B24
# (kg m/s). Optional, as a set.
SPEED_COLUMNS = {'A22': 'sway_mass', 'B22': 'sway_damping', 'A24': 'coupling_mass', 'B24': 'coupling_damping'}


class VesselError(InputError):
    """A vessel file or vessel definition is invalid; the message names file, field and row."""


class OutOfRangeError(InputError):
    """A wave frequency lies outside the vessel's coefficient table and the policy is 'error'."""


@dataclass(frozen=True)
class ViscousRollDamping:
    """The amplitude-dependent (quadratic) viscous roll damping of a vessel, SI.

    The roll equation gains the moment ``B44q |dX4/dt| dX4/dt``, which :mod:`rollyaw_ros.core.damping`
    replaces by an equivalent linear damping at each sea state. Amplitude-independent viscous parts (a linear
    coefficient, a fraction of critical, Ikeda's friction) are already in the vessel's ``B44_visc`` column.

    Attributes
    ----------
    B44q : float
        The quadratic coefficient, N m s^2 (kg m^2 per rad), >= 0.
    linear : numpy.ndarray
        Per table row, how much of the ``B44_visc`` column the vessel file's viscous block contributed,
        kg m^2/s (None: none).
    components : tuple
        (name, value, unit, note) of each part of the block, for reports.
    source : str
        Where the numbers come from.
    """

    B44q: float = 0.0
    linear: np.ndarray = None
    components: tuple = ()
    source: str = ''

    def __post_init__(self):
        q = float(self.B44q)
        if not (np.isfinite(q) and q >= 0):
            raise VesselError(f'quadratic roll damping B44q must be a finite number >= 0 N*m*s^2, got {q!r}')
        object.__setattr__(self, 'B44q', q)


def damping_warnings(where: str, omega: np.ndarray, b44: ArrayLike, b46: ArrayLike, b66: ArrayLike) -> tuple[str, ...]:
    """One message per table row where the damping matrix [[B44, B46], [B46, B66]] is indefinite.

    Parameters
    ----------
    where : str
        The vessel's source, first in each message.
    omega : numpy.ndarray
        Table frequencies, rad/s.
    b44, b46, b66 : array_like
        The damping coefficients at the rows, kg m^2/s.

    Returns
    -------
    tuple of str
        The messages (empty when the matrix is positive semi-definite at every row).
    """
    det_b = np.asarray(b44) * np.asarray(b66) - np.asarray(b46) ** 2
    return tuple(f'{where} row {i + 1}: damping matrix is indefinite at omega {omega[i]:g} rad/s '
                 f'(B44*B66 - B46^2 = {det_b[i]:.3g} < 0): some roll-yaw motions would draw energy '
                 'from the water' for i in np.flatnonzero(det_b < 0))


@dataclass(frozen=True)
class Coefficients:
    """Hydrodynamic coefficients at an array of wave frequencies, all SI, shapes equal to ``omega``.

    Paper notation (Eq. 7): ``m44 = I44 + A44``, ``m46 = m64 = -I46 + A46``, ``m66 = I66 + A66``.

    Attributes
    ----------
    omega : numpy.ndarray
        Wave frequencies, rad/s.
    A44, A46, A66 : numpy.ndarray
        Added inertia, kg m^2.
    B44, B46, B66 : numpy.ndarray
        Damping, kg m^2/s; ``B44`` includes the viscous part ``B44_visc``.
    B44_visc : numpy.ndarray
        The viscous (linear) roll damping in ``B44``, kg m^2/s.
    F4, F6 : numpy.ndarray
        Exciting moments, complex amplitudes, N m per m of wave amplitude, with the phase epsilon of Eq. (10).
    I44, I66, I46 : float
        Moments and product of inertia of the ship, kg m^2.
    C44 : float
        Roll restoring, N m per rad.
    clamped : numpy.ndarray
        Boolean: frequencies that were outside the table and evaluated at its nearest end (only with
        ``out_of_range='clamp'``).
    """

    omega: np.ndarray
    A44: np.ndarray
    A46: np.ndarray
    A66: np.ndarray
    B44: np.ndarray
    B46: np.ndarray
    B66: np.ndarray
    B44_visc: np.ndarray
    F4: np.ndarray
    F6: np.ndarray
    I44: float
    I66: float
    I46: float
    C44: float
    clamped: np.ndarray

    @property
    def m44(self) -> np.ndarray:
        """Roll inertia I44 + A44, kg m^2."""
        return self.I44 + self.A44

    @property
    def m66(self) -> np.ndarray:
        """Yaw inertia I66 + A66, kg m^2."""
        return self.I66 + self.A66

    @property
    def m46(self) -> np.ndarray:
        """Roll-yaw inertia coupling -I46 + A46 (= m64), kg m^2."""
        return -self.I46 + self.A46

    def matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The mass, damping and restoring matrices in the mode order (roll, yaw).

        Returns
        -------
        mass, damping, restoring : numpy.ndarray
            M + A (kg m^2), B (kg m^2/s) and C (N m per rad), each of shape omega.shape + (2, 2).
        """
        shape = np.shape(self.omega) + (2, 2)
        mass = np.empty(shape)
        mass[..., 0, 0], mass[..., 0, 1], mass[..., 1, 0], mass[..., 1, 1] = self.m44, self.m46, self.m46, self.m66
        damp = np.empty(shape)
        damp[..., 0, 0], damp[..., 0, 1], damp[..., 1, 0], damp[..., 1, 1] = self.B44, self.B46, self.B46, self.B66
        restoring = np.zeros(shape)
        restoring[..., 0, 0] = self.C44
        return mass, damp, restoring


def oblique_factor(omega: ArrayLike, beta: ArrayLike, length: float, g: float) -> np.ndarray:
    """The slender-body factor that turns a beam-sea exciting moment into the one at relative heading ``beta``.

    sin(beta) sinc(K L cos(beta) / 2), K = omega^2 / g, sinc(u) = sin(u) / u, used when nothing but the
    beam-sea table is known (docs/underway.md, *Exciting moments in oblique seas*). Each section of a slender
    hull sees the incident wave with the transverse wave number K sin(beta) and the phase e^{-i K xi cos(beta)}
    of its station; in waves long against the beam its sectional roll moment and sway force are linear in the
    transverse slope, so scale with sin(beta); averaging the phase over a hull whose sectional loads are uniform
    over its length L about the reference point gives sinc(K L cos beta / 2). Exactly 1 in beam seas
    (beta = pi/2), 0 in head and following seas.

    Parameters
    ----------
    omega : array_like
        Wave frequencies, rad/s.
    beta : array_like
        Relative heading, rad.
    length : float
        Ship length L, m.
    g : float
        Acceleration of gravity, m/s^2.

    Returns
    -------
    numpy.ndarray
        The factor, real, dimensionless, of the broadcast shape.
    """
    from .encounter import clean_cos_sin
    c, s = clean_cos_sin(beta)
    u = 0.5 * np.asarray(omega, dtype=float) ** 2 / float(g) * float(length) * c
    return s * np.sinc(u / np.pi)


@dataclass(frozen=True)
class HeadingTable:
    """Exciting moments at several relative headings on the vessel's table frequencies, SI.

    Headings in (pi, 2 pi) (waves from port) are the mirror image F(beta) = -F(2 pi - beta) of a hull
    symmetric about its centre plane (the paper's assumption); so F vanishes at 0 and pi.

    Attributes
    ----------
    beta : numpy.ndarray
        Relative headings, rad, strictly increasing, in [0, pi]: following 0, beam from starboard pi/2, head pi.
    F4, F6 : numpy.ndarray
        Complex, N m per m of wave amplitude, phase against the incident elevation at the origin of the vessel
        frame, shape (table rows, headings).
    source : str
        Where the numbers come from.
    """

    beta: np.ndarray
    F4: np.ndarray
    F6: np.ndarray
    source: str = ''

    def spline_weights(self, beta: float) -> np.ndarray:
        """Weights W (headings,) with F(omega, beta) = sum_j W_j F_j(omega).

        The periodic cubic spline over one period of the headings and their mirror images (F(-beta) = -F(beta)),
        evaluated at ``beta`` and folded back onto the tabulated headings. At a tabulated heading exactly its one-hot
        vector.

        Parameters
        ----------
        beta : float
            Relative heading, rad, in [0, pi].

        Returns
        -------
        numpy.ndarray
            The weights, dimensionless.
        """
        b = self.beta
        lo = b > 0
        nodes = np.concatenate([-b[lo][::-1], b])
        index = np.concatenate([np.flatnonzero(lo)[::-1], np.arange(b.size)])
        sign = np.concatenate([-np.ones(int(lo.sum())), np.ones(b.size)])
        if b[-1] < np.pi:                                   # close the period
            nodes = np.append(nodes, 2 * np.pi - b[-1])
            index = np.append(index, b.size - 1)
            sign = np.append(sign, -1.0)
        eye = np.eye(nodes.size)
        eye[-1] = eye[0]                # periodic: the last node (first + 2 pi) is the first node's value
        x = nodes[0] + float(np.mod(float(beta) - nodes[0], 2.0 * np.pi))
        hit = np.flatnonzero(b == float(beta))
        if hit.size:
            w = np.zeros(b.size)
            w[hit[0]] = 1.0
            return w
        ext = CubicSpline(nodes, eye, axis=0, bc_type='periodic')(x)
        w = np.zeros(b.size)
        np.add.at(w, index, sign * ext)
        return w


@dataclass(frozen=True)
class Vessel:
    """A vessel in SI units: particulars, inertia and the frequency-dependent coefficient table.

    Build it with :func:`~rollyaw_ros.io.vessel_file.load_vessel` or
    :func:`~rollyaw_ros.io.vessel_file.default_vessel`.

    Attributes
    ----------
    name, provenance : str
        The vessel's name and where its numbers come from.
    source : str
        The file it was read from, for messages.
    length, beam, draught : float
        Main dimensions, m.
    mass : float
        Displacement mass, kg.
    zg : float
        Centre of gravity above the still-water level, m (SPEC section 1).
    gm : float
        Metacentric height, m.
    rho : float
        Water density, kg/m^3.
    g : float
        Acceleration of gravity, m/s^2.
    I44, I66, I46 : float
        Roll and yaw moments of inertia and their product, kg m^2.
    omega : numpy.ndarray
        Table frequencies, rad/s, strictly increasing.
    table : dict
        Column name -> SI array over ``omega`` (A44 ... B66 kg m^2 and kg m^2/s, B44_visc, optional A22, B22,
        A24, B24 of :data:`SPEED_COLUMNS`).
    F4, F6 : numpy.ndarray
        Complex exciting roll and yaw moments at the table rows, N m per m of wave amplitude.
    warnings : tuple
        Physically doubtful but loadable facts (e.g. an indefinite damping matrix).
    viscous : ViscousRollDamping
        Quadratic viscous roll damping (None: the linear table only).
    linearized : Linearization
        Set on the vessel :func:`~rollyaw_ros.core.damping.equivalent_vessel` returns: what was linearized,
        how (None otherwise).
    headings : HeadingTable
        Exciting moments at other headings (None: the beam-sea approximation).
    """

    name: str
    provenance: str
    source: str
    length: float
    beam: float
    draught: float
    mass: float
    zg: float
    gm: float
    rho: float
    g: float
    I44: float
    I66: float
    I46: float
    omega: np.ndarray            # table frequencies, rad/s, strictly increasing
    table: dict                  # column name -> SI array over omega (A44 ... B66, B44_visc)
    F4: np.ndarray               # complex exciting roll moment per m wave amplitude at the table rows, N*m/m
    F6: np.ndarray               # complex exciting yaw moment per m wave amplitude at the table rows, N*m/m
    warnings: tuple = ()         # physically doubtful but loadable facts (e.g. an indefinite damping matrix)
    viscous: ViscousRollDamping = None   # quadratic viscous roll damping (None: the linear table only)
    linearized: object = None    # set on the vessel equivalent_vessel() returns: what was linearized, how
    headings: HeadingTable = None    # exciting moments at other headings (None: the beam-sea approximation)
    # PCHIP interpolants, built on first use; not an init field, so dataclasses.replace() (a new table,
    # excitation or frequencies) starts without them instead of reusing the old ones.
    _interp: dict = field(default=None, init=False, repr=False, compare=False)
    _heading_interp: dict = field(default=None, init=False, repr=False, compare=False)
    _interp_shared: dict = field(default=None, init=False, repr=False, compare=False)
    _stacked: tuple = field(default=None, init=False, repr=False, compare=False)

    @property
    def C44(self) -> float:
        """Roll restoring coefficient, Eq. (9): rho g V GM = mass g GM, N*m/rad."""
        return self.mass * self.g * self.gm

    @property
    def volume(self) -> float:
        """Displaced volume mass / rho, m^3."""
        return self.mass / self.rho

    @property
    def omega_range(self) -> tuple[float, float]:
        """(first, last) table frequency, rad/s."""
        return float(self.omega[0]), float(self.omega[-1])

    def in_range(self, omega: ArrayLike) -> np.ndarray:
        """True where ``omega`` lies inside the coefficient table (a 1e-9 rad/s tolerance).

        Parameters
        ----------
        omega : array_like
            Wave frequencies, rad/s.

        Returns
        -------
        numpy.ndarray
            Boolean, shape of ``omega``.
        """
        lo, hi = self.omega_range
        omega = np.asarray(omega, dtype=float)
        return (omega >= lo - 1e-9) & (omega <= hi + 1e-9)

    def interpolants(self) -> dict[str, PchipInterpolator]:
        """The interpolants the coefficients are evaluated with (PCHIP over the table, no extrapolation).

        Built once per vessel; callers must not modify them.

        Returns
        -------
        dict of str to scipy.interpolate.PchipInterpolator
            The table columns A44 ... B66, B44_visc (SI) and F4_abs, F4_arg, F6_abs, F6_arg (N m/m; unwrapped
            phase, rad), over omega in rad/s.
        """
        return self._interpolants()

    def _interpolants(self):
        if self._interp is None:
            cols = {name: self.table[name] for name in (*REQUIRED_COLUMNS, 'B44_visc') if name != 'omega'}
            for name, value in (('F4', self.F4), ('F6', self.F6)):
                cols[name + '_abs'] = np.abs(value)
                cols[name + '_arg'] = np.unwrap(np.angle(value))
            shared = self._interp_shared or {}
            object.__setattr__(self, '_interp', {k: shared[k] if k in shared else
                                                 PchipInterpolator(self.omega, v, extrapolate=False)
                                                 for k, v in cols.items()})
        return self._interp

    def _stacked_interpolant(self):
        # Every column's piecewise cubic in one PPoly (the same breakpoints and coefficients): one evaluation
        # for all columns instead of one per column (at one frequency 0.13 ms -> 0.02 ms), the same numbers.
        if self._stacked is None:
            interp = self._interpolants()
            first = next(iter(interp.values()))
            stacked = PPoly(np.stack([p.c for p in interp.values()], axis=-1), first.x, extrapolate=False)
            object.__setattr__(self, '_stacked', (tuple(interp), stacked))
        return self._stacked

    def share_interpolants(self, other: Vessel, changed: Iterable[str] = ()) -> None:
        """Take ``other``'s interpolants, already built, of every column but ``changed``.

        For a vessel derived from ``other`` with only those table columns replaced (e.g. the equivalent linear
        damping's B44_visc): the same PCHIP on the same arrays, so the same numbers, without rebuilding 12 of
        them per new sea state (7 ms of the node's 1 Hz filter switch, measured; issue 26). Nothing is shared
        unless ``other``'s table holds the very same arrays, F4 and F6 included.

        Parameters
        ----------
        other : Vessel
            The vessel this one was derived from.
        changed : iterable of str
            The table columns that differ (their interpolants are built anew).
        """
        theirs = other._interp
        if theirs is None or self._interp is not None or self.omega is not other.omega:
            return
        same = {name for name, value in self.table.items() if value is other.table.get(name)} - set(changed)
        same |= {f'{name}_{part}' for name in ('F4', 'F6') if getattr(self, name) is getattr(other, name)
                 for part in ('abs', 'arg')}
        keep = {k: v for k, v in theirs.items() if k in same}
        if keep:
            object.__setattr__(self, '_interp_shared', keep)

    def coefficients(self, omega: ArrayLike, out_of_range: str = 'error') -> Coefficients:
        """Coefficients at wave frequencies ``omega``.

        Parameters
        ----------
        omega : array_like
            Wave frequencies, rad/s, scalar or array.
        out_of_range : str
            ``'error'`` raises :class:`OutOfRangeError` for any frequency outside the table; ``'clamp'`` evaluates
            such frequencies at the nearest table end and flags them in ``clamped``.

        Returns
        -------
        Coefficients
            The coefficients, SI, of the shape of ``omega``.

        Raises
        ------
        InputError
            For a non-finite or non-positive frequency (always; InputError is a ValueError) or an unknown policy.
        OutOfRangeError
            For a frequency outside the table under 'error'.
        """
        w = np.asarray(omega, dtype=float)
        if not np.all(np.isfinite(w)):
            raise InputError('wave frequency must be finite (got NaN or inf)')
        if np.any(w <= 0):
            raise InputError(f'wave frequency must be > 0 rad/s (got {np.min(w):g})')
        lo, hi = self.omega_range
        outside = ~self.in_range(w)
        if out_of_range == 'error':
            if np.any(outside):
                bad = w[outside].flat[0]
                raise OutOfRangeError(f'omega {bad:g} rad/s is outside the coefficient table of '
                                      f'{self.source} [{lo:g}, {hi:g}] rad/s')
        elif out_of_range != 'clamp':
            raise InputError(f"out_of_range must be 'error' or 'clamp', not {out_of_range!r}")
        wc = np.clip(w, lo, hi)
        names, columns = self._stacked_interpolant()
        values = columns(wc)
        f = {k: values[..., i] for i, k in enumerate(names)}
        return Coefficients(
            omega=w, A44=f['A44'], A46=f['A46'], A66=f['A66'], B44=f['B44'] + f['B44_visc'], B46=f['B46'],
            B66=f['B66'], B44_visc=f['B44_visc'], F4=f['F4_abs'] * np.exp(1j * f['F4_arg']),
            F6=f['F6_abs'] * np.exp(1j * f['F6_arg']), I44=self.I44, I66=self.I66, I46=self.I46, C44=self.C44,
            clamped=outside)

    def table_coefficients(self) -> Coefficients:
        """Coefficients exactly at the table rows (no interpolation).

        Returns
        -------
        Coefficients
            The coefficients at ``omega``, SI.
        """
        return self.coefficients(self.omega)

    @property
    def has_speed_terms(self) -> bool:
        """True when the table carries the sway integrals A22, B22, A24, B24 of the forward-speed terms."""
        return all(k in self.table for k in SPEED_COLUMNS)

    def _heading_interpolants(self):
        """{'F4', 'F6': [(PCHIP of |F|, PCHIP of unwrapped arg F) per tabulated heading]}, built once."""
        if self._heading_interp is None:
            h = self.headings
            out = {name: [(PchipInterpolator(self.omega, np.abs(f[:, j]), extrapolate=False),
                           PchipInterpolator(self.omega, np.unwrap(np.angle(f[:, j])), extrapolate=False))
                          for j in range(h.beta.size)] for name, f in (('F4', h.F4), ('F6', h.F6))}
            object.__setattr__(self, '_heading_interp', out)
        return self._heading_interp

    def excitation(self, omega: ArrayLike, beta: float, out_of_range: str = 'error') -> tuple[np.ndarray, np.ndarray]:
        """The complex exciting roll and yaw moments at wave frequencies ``omega`` and one relative heading ``beta``.

        In beam seas (beta = pi/2 within 1e-12) they are exactly :meth:`coefficients`' F4, F6 (today's
        numbers). Otherwise, with a :class:`HeadingTable`: each tabulated heading interpolated in omega as the
        beam-sea columns are (PCHIP of |F| and of the unwrapped arg F), combined by the weights of a periodic
        cubic spline over the headings and their port/starboard mirror images
        (:meth:`HeadingTable.spline_weights`; at a tabulated heading exactly its column); a port sea is exactly
        minus its starboard mirror; without one: the beam-sea moments times
        :func:`oblique_factor` (F6 then misses the yaw moment the wave's longitudinal phase puts on a fore-aft
        symmetric hull: docs/underway.md).

        Parameters
        ----------
        omega : array_like
            Wave frequencies, rad/s.
        beta : float
            Relative heading, rad (docs/underway.md: pi/2 beam sea from starboard, pi head, 0 following).
        out_of_range : str
            As for :meth:`coefficients`.

        Returns
        -------
        F4, F6 : numpy.ndarray
            N m per m of wave amplitude, phase against the incident elevation at the origin.

        Raises
        ------
        InputError
            For a non-finite heading, or as :meth:`coefficients`.
        """
        from .encounter import clean_cos_sin
        b = float(beta)
        if not np.isfinite(b):
            raise InputError(f'relative heading must be finite, got {beta!r}')
        coef = self.coefficients(omega, out_of_range)
        c, s = clean_cos_sin(b)
        if c == 0.0 and s == 1.0:
            return coef.F4, coef.F6
        if self.headings is None:
            factor = oblique_factor(coef.omega, b, self.length, self.g)
            return coef.F4 * factor, coef.F6 * factor
        lo, hi = self.omega_range
        wc = np.clip(np.asarray(coef.omega, dtype=float), lo, hi)
        interp = self._heading_interpolants()
        bw = float(np.mod(b, 2.0 * np.pi))
        mirror = bw > np.pi                      # waves from port: the mirror image of a starboard sea
        weights = self.headings.spline_weights(2.0 * np.pi - bw if mirror else bw)
        out = []
        for name in ('F4', 'F6'):
            total = np.zeros(wc.shape, complex)
            for wj, (amp, arg) in zip(weights, interp[name]):
                if wj != 0.0:
                    total += wj * (amp(wc) * np.exp(1j * arg(wc)))
            out.append(-total if mirror else total)
        return out[0], out[1]
