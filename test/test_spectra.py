"""Wave spectra against their closed forms: m0 = Hs^2/16, peak at wp, the PM identities, tabulated spectra."""
import math

import numpy as np
import pytest
from scipy.integrate import quad

from rollyaw_ros.core.seastate import RegularWave, SpectralSea, TabulatedSpectrum
from rollyaw_ros.core.wave_spectra import (
    jonswap,
    jonswap_cumulative,
    jonswap_normalization,
    pierson_moskowitz,
    pierson_moskowitz_wind,
    pm_wind_sea_state,
)


def m0_by_quadrature(f, wp):
    """int_0^inf f dw split at the peak region (adaptive, 1e-12 relative)."""
    edges = [0.0, 0.5 * wp, 0.9 * wp, wp, 1.1 * wp, 1.5 * wp, 3 * wp, 10 * wp]
    parts = [quad(f, a, b, limit=400, epsabs=0, epsrel=1e-12)[0] for a, b in zip(edges[:-1], edges[1:])]
    return sum(parts) + quad(f, edges[-1], np.inf, limit=400, epsabs=0, epsrel=1e-12)[0]


@pytest.mark.parametrize('gamma', [1.0, 2.0, 3.3, 5.0])
@pytest.mark.parametrize('hs, tp', [(1.0, 5.0), (4.0, 8.5), (12.0, 16.0)])
def test_jonswap_m0_is_hs2_over_16_and_the_peak_is_at_wp(gamma, hs, tp):
    wp = 2 * math.pi / tp
    exact = m0_by_quadrature(lambda w: float(jonswap(w, hs, tp, gamma)), wp)
    assert exact == pytest.approx(hs ** 2 / 16, rel=1e-9)
    dnv = m0_by_quadrature(lambda w: float(jonswap(w, hs, tp, gamma, 'dnv')), wp)
    assert dnv == pytest.approx(hs ** 2 / 16, rel=5e-3)            # DNV's closed-form A_gamma: within 0.5 %
    w = np.linspace(0.5 * wp, 1.5 * wp, 200001)
    assert w[np.argmax(jonswap(w, hs, tp, gamma))] == pytest.approx(wp, abs=1e-5 * wp)
    assert SpectralSea(hs, tp, gamma).m0 == pytest.approx(hs ** 2 / 16, rel=1e-12)


def test_dnv_normalization_drifts_beyond_gamma_5():
    for gamma in (1.0, 1.5, 2.0, 3.3, 5.0):
        assert jonswap_normalization(gamma, 'dnv') == pytest.approx(jonswap_normalization(gamma), rel=3.5e-3)
    assert jonswap_normalization(7.0, 'dnv') / jonswap_normalization(7.0) < 0.99


def test_pierson_moskowitz_is_jonswap_gamma_one_and_the_closed_form():
    hs, tp = 3.0, 9.0
    wp = 2 * math.pi / tp
    w = np.linspace(0.05, 4.0, 500)
    closed = 5 / 16 * hs ** 2 * wp ** 4 * w ** -5 * np.exp(-1.25 * (w / wp) ** -4)
    np.testing.assert_allclose(pierson_moskowitz(w, hs, tp), closed, rtol=1e-13)
    np.testing.assert_allclose(jonswap(w, hs, tp, 1.0), closed, rtol=1e-13)
    # its cumulative distribution is exp(-1.25 (w/wp)^-4) exactly
    for x in (0.7, 1.0, 1.3, 2.0):
        part = quad(lambda v: float(pierson_moskowitz(v, hs, tp)), 0.0, x * wp, epsrel=1e-12)[0]
        assert part / (hs ** 2 / 16) == pytest.approx(math.exp(-1.25 * x ** -4), rel=1e-9)
        assert float(jonswap_cumulative(x * wp, tp, 1.0)) == pytest.approx(math.exp(-1.25 * x ** -4), rel=1e-12)


def test_pm_wind_spectrum_is_bretschneider_at_its_hs_and_tp():
    for u in (5.0, 10.0, 20.0):
        hs, tp = pm_wind_sea_state(u)
        w = np.linspace(0.1, 3.0, 300)
        np.testing.assert_allclose(pierson_moskowitz_wind(w, u), pierson_moskowitz(w, hs, tp), rtol=1e-12)
    # the classic numbers: Hs = 0.21 U^2 / g, wp = 0.877 g / U
    hs, tp = pm_wind_sea_state(10.0)
    assert hs == pytest.approx(0.2092 * 100 / 9.81, rel=1e-3)
    assert 2 * math.pi / tp == pytest.approx(0.8772 * 9.81 / 10, rel=1e-3)


def test_jonswap_cumulative_against_quadrature():
    hs, tp, gamma = 2.0, 10.0, 3.3
    wp = 2 * math.pi / tp
    for x in (0.8, 1.0, 1.6):
        part = quad(lambda v: float(jonswap(v, hs, tp, gamma)), 0.0, x * wp, epsrel=1e-12, limit=200)[0]
        assert float(jonswap_cumulative(x * wp, tp, gamma)) == pytest.approx(part / (hs ** 2 / 16), rel=1e-8)


def test_tabulated_spectrum_is_linear_inside_and_zero_outside():
    sea = TabulatedSpectrum([0.4, 0.6, 1.0], [0.0, 2.0, 1.0])
    assert sea.m0 == pytest.approx(0.5 * 0.2 * 2.0 + 0.5 * 0.4 * 3.0)
    assert sea.hs == pytest.approx(4 * math.sqrt(sea.m0))
    assert sea.omega_peak == 0.6 and sea.tp == pytest.approx(2 * math.pi / 0.6)
    np.testing.assert_allclose(sea.spectrum([0.3, 0.5, 0.8, 1.1]), [0.0, 1.0, 1.5, 0.0])
    # a JONSWAP sea sampled finely integrates back to Hs^2/16
    w = np.linspace(0.05, 6.0, 20001)
    tab = TabulatedSpectrum(w, jonswap(w, 4.0, 8.5, 3.3))
    assert tab.hs == pytest.approx(4.0, rel=1e-4)


@pytest.mark.parametrize('bad, match', [
    (dict(omega=[0.4, 0.4], density=[1, 1]), 'strictly increasing'),
    (dict(omega=[0.4, 0.5], density=[1, -1]), '>= 0'),
    (dict(omega=[0.0, 0.5], density=[1, 1]), '> 0 rad/s'),
    (dict(omega=[0.4], density=[1]), 'at least 2'),
    (dict(omega=[0.4, 0.5], density=[1, np.nan]), 'finite'),
    (dict(omega=[0.4, 0.5, 0.6], density=[1, 1]), 'density 2'),
])
def test_tabulated_spectrum_rejects(bad, match):
    with pytest.raises(ValueError, match=match):
        TabulatedSpectrum(**bad)


def test_sea_states_validate():
    with pytest.raises(ValueError, match='Hs'):
        SpectralSea(-1.0, 8.0)
    with pytest.raises(ValueError, match='Tp'):
        SpectralSea(1.0, 0.0)
    with pytest.raises(ValueError, match='gamma'):
        SpectralSea(1.0, 8.0, 0.5)
    with pytest.raises(ValueError, match='normalization'):
        SpectralSea(1.0, 8.0, 3.3, 'other')
    with pytest.raises(ValueError, match='frequency'):
        RegularWave(0.0, 1.0)
    with pytest.raises(ValueError, match='amplitude'):
        RegularWave(0.5, -1.0)
    assert SpectralSea(2.0, 8.0).omega_peak == pytest.approx(2 * math.pi / 8.0)


def test_the_quadratures_scalar_shape_is_the_array_shape_to_the_last_bits():
    """core.wave_spectra._shape_at (the float integrand of shape_integral and jonswap_cumulative) is
    jonswap_shape at one point within a few units in the last place (1e-15 relative), on both sides of the peak,
    far in the tails, and exactly 0 at x <= 0. Not bit for bit: numpy's SIMD exp (AVX-512 on some machines of
    this kind) and libm's differ by an ulp at some points (2.9e-16 measured), and the two agree to the bit elsewhere.
    """
    from rollyaw_ros.core.wave_spectra import _shape_at, jonswap_shape
    xs = np.concatenate([[-1.0, 0.0, 1e-3, 0.05, 1.0], np.linspace(0.2, 6.0, 97), [50.0, 1e4]])
    for gamma in (1.0, 1.7, 3.3, 7.0):
        want = jonswap_shape(xs, gamma)
        got = np.array([_shape_at(float(x), gamma) for x in xs])
        np.testing.assert_allclose(got, want, rtol=1e-15, atol=0, err_msg=str(gamma))
        assert np.array_equal(got[xs <= 0], np.zeros((xs <= 0).sum()))


def test_extreme_sea_states_are_refused_or_exactly_zero_never_nan():
    # Found from the command line: `rollyaw spectrum --hs 1e308 --tp 8` ended in an OverflowError traceback (m0 =
    # Hs^2/16), and `--tp 1e-300` printed NaN moments (x^-5 overflowing times exp(-1.25 x^-4) underflowing).
    from rollyaw_ros.core.wave_spectra import MAX_SIGNIFICANT_HEIGHT_M, check_sea, jonswap_shape
    for hs in (MAX_SIGNIFICANT_HEIGHT_M * 1.001, 1e308):
        with pytest.raises(ValueError, match=r'in \[0, 30\] m'):
            check_sea(hs, 8.0)
        with pytest.raises(ValueError, match=r'in \[0, 30\] m'):
            SpectralSea(hs, 8.0)
    assert check_sea(MAX_SIGNIFICANT_HEIGHT_M, 8.0)[0] == MAX_SIGNIFICANT_HEIGHT_M
    x = np.array([1e-300, 1e-80, 1e-60, 1e-20, 0.1, 1.0, 1e300])
    shape = jonswap_shape(x, 3.3)
    assert np.all(np.isfinite(shape)) and np.all(shape[:4] == 0.0) and shape[5] > 0
    sea = SpectralSea(2.0, 1e-300, 3.3)
    assert np.all(np.isfinite(sea.spectrum(np.linspace(0.3, 1.2, 50))))
