"""Spectra, moments, period definitions and directional spreading (hooksim_core.waves.spectra, seaway)."""

import math

import numpy as np
import pytest
from scipy import integrate

from hooksim_core.errors import InputError
from hooksim_core.waves import spectra
from hooksim_core.waves.seaway import directional_weights, sample_directions, spreading_density
from hooksim_core.waves.spectra import SpectrumTable

FINE = np.linspace(1e-3, 40.0, 400_001)


@pytest.mark.parametrize(
    "hs, tp, gamma", [(2.0, 9.0, 3.3), (4.0, 12.0, 1.0), (1.0, 5.0, 7.0), (3.0, 10.0, None)]
)
def test_jonswap_round_trip_hs_and_tp(hs, tp, gamma):
    s = spectra.jonswap_spectrum(FINE, hs, tp, gamma)
    assert 4.0 * math.sqrt(spectra.spectral_moment(FINE, s, 0)) == pytest.approx(hs, rel=1e-3)
    assert 2.0 * math.pi / FINE[np.argmax(s)] == pytest.approx(tp, rel=1e-3)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
def test_jonswap_is_normalised_exactly_and_close_to_the_dnv_factor(gamma):
    def s(w):
        return spectra.jonswap_spectrum(np.array([w]), 2.0, 8.0, gamma)[0]

    m0 = (
        integrate.quad(s, 0.0, 2.0, limit=400, points=[0.5, 0.785, 1.0])[0]
        + integrate.quad(s, 2.0, np.inf)[0]
    )
    assert m0 == pytest.approx(0.25, rel=1e-6)
    assert spectra.jonswap_normalisation(gamma) == pytest.approx(1 - 0.287 * math.log(gamma), rel=0.02)


@pytest.mark.parametrize("gamma", [1.0, 3.3])
def test_moments_against_the_tabulated_integral(gamma):
    hs, tp = 2.5, 10.0
    s = spectra.jonswap_spectrum(FINE, hs, tp, gamma)
    wp, top = 2.0 * math.pi / tp, FINE[-1]
    for order in (0, 1, 2):
        # beyond the table's end: the tail A_gamma (5/16) Hs^2 wp^4 w^-5 (the peak factor is 1 there)
        tail = (
            spectra.jonswap_normalisation(gamma)
            * (5.0 / 16.0)
            * hs**2
            * wp**4
            * top ** (order - 4)
            / (4 - order)
        )
        tabulated = spectra.spectral_moment(FINE, s, order) + tail
        assert spectra.jonswap_moment(order, hs, tp, gamma) == pytest.approx(tabulated, rel=1e-6)


def test_pierson_moskowitz_closed_form_periods_and_ittc_constants():
    # PM: T1/Tp = 1 / (1.25^(1/4) Gamma(3/4)), Tz/Tp = 1 / (1.25^(1/4) sqrt(pi)^(1/2))
    assert spectra.period_ratio("t1", 1.0) == pytest.approx(1 / (1.25**0.25 * math.gamma(0.75)), rel=1e-12)
    assert spectra.period_ratio("tz", 1.0) == pytest.approx(1 / (1.25**0.25 * math.sqrt(math.gamma(0.5))))
    hs, t1 = 3.0, 8.0
    w = np.linspace(0.5, 3.0, 50)  # (at lower frequencies the rounding of 691 shows)
    ittc = 173.0 * hs**2 / (t1**4 * w**5) * np.exp(-691.0 / (t1**4 * w**4))  # ITTC 1978, rounded constants
    np.testing.assert_allclose(spectra.ittc_spectrum(w, hs, t1), ittc, rtol=4e-3)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
def test_period_ratios_against_the_dnv_polynomials(gamma):
    t1 = 0.7303 + 0.04936 * gamma - 0.006556 * gamma**2 + 0.0003610 * gamma**3  # DNV-RP-C205 3.5.5
    tz = 0.6673 + 0.05037 * gamma - 0.006230 * gamma**2 + 0.0003341 * gamma**3
    assert spectra.period_ratio("t1", gamma) == pytest.approx(t1, rel=3e-3)
    assert spectra.period_ratio("tz", gamma) == pytest.approx(tz, rel=3e-3)


def test_gamma_from_tp_over_sqrt_hs():
    assert spectra.jonswap_gamma_dnv(4.0, 7.0) == 5.0  # 3.5 <= 3.6
    assert spectra.jonswap_gamma_dnv(1.0, 4.2) == pytest.approx(math.exp(5.75 - 1.15 * 4.2))
    assert spectra.jonswap_gamma_dnv(1.0, 6.0) == 1.0
    for ratio in (3.6, 5.0):  # continuous at both corners (to the rounding of DNV's constants)
        lo, hi = spectra.jonswap_gamma_dnv(1.0, ratio - 1e-9), spectra.jonswap_gamma_dnv(1.0, ratio + 1e-9)
        assert lo == pytest.approx(hi, abs=3e-3)


@pytest.mark.parametrize("gamma, hs", [(3.3, None), (None, 2.0), (None, 6.0)])
def test_period_conversions_round_trip(gamma, hs):
    for kind in ("t1", "tz", "tp"):
        tp = spectra.tp_from_period(7.5, kind, gamma, hs)
        assert spectra.period_from_tp(tp, kind, gamma, hs) == pytest.approx(7.5, rel=1e-10)
    ts = 9.5
    tp = spectra.tp_from_significant_period(ts, gamma, hs)
    assert spectra.SIGNIFICANT_PERIOD_KIND == "t1"
    assert spectra.significant_period_from_tp(tp, gamma, hs) == pytest.approx(ts, rel=1e-10)
    assert tp > ts  # T1 < Tp for every JONSWAP spectrum


def test_derived_gamma_needs_hs():
    with pytest.raises(InputError, match="Hs"):
        spectra.tp_from_period(8.0, "t1")
    with pytest.raises(InputError, match="gamma must be in"):
        spectra.jonswap_spectrum(FINE, 2.0, 8.0, gamma=0.5)


def test_spectrum_table_interpolates_and_reports_hs_tp():
    w = np.linspace(0.2, 6.0, 581)
    s = spectra.jonswap_spectrum(w, 2.0, 9.0, 3.3)
    table = SpectrumTable(w, s)
    assert table.hs_m == pytest.approx(2.0, rel=2e-3)  # the tail beyond 6 rad/s holds 0.05 % of m0
    assert table.tp_s == pytest.approx(9.0, rel=0.01)
    assert table.density([0.1, 6.5]).tolist() == [0.0, 0.0]
    assert table.density(0.5 * (w[10] + w[11])) == pytest.approx(0.5 * (s[10] + s[11]))


@pytest.mark.parametrize(
    "omega, density, message",
    [
        ([0.1, 0.3, 0.2], [0.0, 1.0, 0.0], "ascend strictly"),
        ([0.1, 0.2, 0.3], [0.0, -1.0, 0.0], r"density_m2_s_rad\[1\] = -1.0 must be finite and >= 0"),
        ([0.1, 0.2, 0.3], [0.0, np.nan, 0.0], "must be finite"),
        ([-0.1, 0.2, 0.3], [0.0, 1.0, 0.0], r"omega_rad_s\[0\] = -0.1"),
        ([0.1, 0.2], [0.0, 1.0], "at least 3 points"),
        ([0.1, 0.2, 0.3], [0.0, 0.0, 0.0], "zero everywhere"),
        ([0.1, 0.2, 0.3], [0.0, 1.0], "same length"),
    ],
)
def test_spectrum_table_validation(omega, density, message):
    with pytest.raises(InputError, match=message):
        SpectrumTable(np.array(omega), np.array(density))


@pytest.mark.parametrize("kind, s", [("cos2s", 0.0), ("cos2s", 1.0), ("cos2s", 10.0), ("cos2s", 1000.0),
                                     ("cosn", 0.0), ("cosn", 2.0), ("cosn", 4.0)])  # fmt: skip
def test_spreading_is_normalised_and_sampled_faithfully(kind, s):
    total = integrate.quad(lambda d: spreading_density(np.array([d]), s, kind)[0], -math.pi, math.pi,
                           points=[0.0], limit=400)[0]  # fmt: skip
    assert total == pytest.approx(1.0, rel=1e-6)
    _, weights = directional_weights(36, s, kind)
    assert weights.sum() == pytest.approx(1.0, rel=1e-12)
    mean_cos = integrate.quad(lambda d: math.cos(d) * spreading_density(np.array([d]), s, kind)[0],
                              -math.pi, math.pi, points=[0.0], limit=400)[0]  # fmt: skip
    if kind == "cos2s":
        assert mean_cos == pytest.approx(s / (s + 1.0), abs=1e-6)  # first circular moment of cos-2s
    u = (np.arange(20_000) + 0.5) / 20_000  # stratified uniforms: the inverse CDF itself is checked
    theta = sample_directions(u, 0.3, s, kind)
    assert np.mean(np.cos(theta - 0.3)) == pytest.approx(mean_cos, abs=2e-3)
    assert np.mean(np.sin(theta - 0.3)) == pytest.approx(0.0, abs=1e-9)


def test_long_crested_directions_are_the_mean():
    assert np.all(sample_directions(np.random.default_rng(0).random(10), 1.2, None) == 1.2)
    delta, weights = directional_weights(36, None)
    assert delta.tolist() == [0.0] and weights.tolist() == [1.0]
