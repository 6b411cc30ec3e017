"""LinearResponse: interpolation, mirroring, 0/360 wrap, frequency range; the provisional closed forms."""

import math
import warnings

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.errors import InputError
from hooksim_core.model.description import GRAVITY_M_S2, SEAWATER_DENSITY_KG_M3
from hooksim_core.waves.linear_response import (
    MIRROR_SIGN,
    FrequencyRangeWarning,
    LinearResponse,
    check_frequency_range,
    closed_form_response,
    closed_form_transfer,
)
from hooksim_core.waves.seaway import SeaState, TimeGrid
from hooksim_core.waves.synthesis import BatchSynthesis

OMEGA = np.linspace(0.2, 2.0, 19)


def full_circle_response(step_deg=15.0):
    """A made-up full-circle table: smooth, periodic, not symmetric."""
    mu = np.radians(np.arange(0.0, 360.0, step_deg))
    w = OMEGA[:, None]
    base = (1.0 + 0.3 * np.cos(mu) + 0.2 * np.sin(2 * mu)) * np.exp(1j * (w + np.sin(mu)))
    transfer = np.stack([base * (c + 1) for c in range(6)])
    return LinearResponse(OMEGA, mu, transfer, source="test")


@pytest.fixture(scope="module")
def vessel():
    return case_study.vessel()


@pytest.fixture(scope="module")
def provisional(vessel):
    return closed_form_response(vessel)


def test_interpolation_is_exact_at_the_nodes_and_linear_between(provisional):
    r = provisional
    np.testing.assert_array_equal(r.evaluate(r.omega_rad_s[:, None], r.heading_rad[None, :]), r.transfer)
    w0, w1 = r.omega_rad_s[40], r.omega_rad_s[41]
    mid = r.evaluate(0.5 * (w0 + w1), r.heading_rad[3])
    np.testing.assert_allclose(mid, 0.5 * (r.transfer[:, 40, 3] + r.transfer[:, 41, 3]), rtol=1e-12)


def test_mirroring_of_a_symmetric_table(provisional):
    mu = np.radians([10.0, 37.5, 90.0, 133.0, 179.0])
    w = np.array([0.3, 0.55, 0.8, 1.1, 1.7])
    here = provisional.evaluate(w, mu)
    there = provisional.evaluate(w, 2 * math.pi - mu)
    np.testing.assert_allclose(there, MIRROR_SIGN[:, None] * here, rtol=1e-12, atol=1e-300)
    assert provisional.symmetric
    # sway, yaw and the roll moment change sign; surge, heave, pitch keep it
    assert MIRROR_SIGN.tolist() == [1, -1, 1, 1, -1, -1]


def test_periodic_in_heading_without_wraparound_error():
    r = full_circle_response()
    w = np.array([0.5, 1.3])
    for mu in (0.0, 0.1, math.radians(352.5), 3.0):
        for shift in (-2 * math.pi, 2 * math.pi, 4 * math.pi):
            np.testing.assert_allclose(r.evaluate(w, mu + shift), r.evaluate(w, mu), rtol=1e-12)
    # between 345 and 360 (= 0) deg: linear between the last column and the first
    mid = r.evaluate(OMEGA[5], math.radians(352.5))
    np.testing.assert_allclose(mid, 0.5 * (r.transfer[:, 5, -1] + r.transfer[:, 5, 0]), rtol=1e-12)
    # continuous across 0: left and right limits agree
    eps = 1e-9
    np.testing.assert_allclose(r.evaluate(1.0, -eps), r.evaluate(1.0, eps), rtol=1e-7)


def test_zero_outside_the_frequency_range_and_the_energy_warning():
    r = full_circle_response()
    assert np.all(r.evaluate([0.1, 2.5], [1.0, 1.0]) == 0)
    sea = SeaState(2.0, 30.0, 0.0, None, gamma=3.3)  # peak at 0.21 rad/s: much energy below 0.2 rad/s
    w = np.linspace(0.01, 5.0, 20_000)
    s = sea.density(w)
    expected = (np.trapezoid(s[w < 0.2], w[w < 0.2]) + np.trapezoid(s[w > 2.0], w[w > 2.0])) / sea.m0_m2
    with pytest.warns(FrequencyRangeWarning, match=r"% of the wave energy of the sea state") as record:
        fraction = check_frequency_range(r, w, s)
    assert float(str(record[0].message).split("%")[0]) == pytest.approx(100 * expected, rel=0.01)
    assert fraction == pytest.approx(expected, rel=0.01)
    with pytest.warns(FrequencyRangeWarning, match="outside the frequency range 0.2 .. 2 rad/s"):
        BatchSynthesis(r, sea, 150.0, 0, TimeGrid.for_duration(600.0, 0.2))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # inside the range: no warning
        check_frequency_range(r, w, SeaState(1.0, 9.0, 0.0, None, gamma=3.3).density(w), threshold=0.05)


@pytest.mark.parametrize(
    "headings, transfer_fix, message",
    [
        (np.radians([0, 90, 200]), None, "gap of 160.0 deg"),
        (np.radians([-10, 90, 180]), None, "headings must lie in"),
        (np.radians([0, 90, 180]), "sway_at_zero", "sway_m must vanish at mu = 0"),
        (np.radians([0, 90, 90]), None, "strictly ascending"),
    ],
)
def test_bad_tables_are_refused(headings, transfer_fix, message):
    transfer = np.zeros((6, len(OMEGA), len(headings)), complex)
    if transfer_fix == "sway_at_zero":
        transfer[1, :, :] = 1.0
    with pytest.raises(InputError, match=message):
        LinearResponse(OMEGA, headings, transfer)
    with pytest.raises(InputError, match="transfer must have shape"):
        LinearResponse(OMEGA, np.radians([0, 90, 180]), np.zeros((5, len(OMEGA), 3)))


def test_provisional_low_frequency_limits(vessel):
    w = 0.005  # k = 2.5e-6 rad/m: k T, k L << 1
    k = w**2 / GRAVITY_M_S2
    mu = np.radians([0.0, 30.0, 90.0, 150.0, 180.0])
    h = closed_form_transfer(w, mu, vessel)
    np.testing.assert_allclose(h[2, -1], 1.0, atol=1e-4)  # heave follows the wave in head seas
    np.testing.assert_allclose(h[2], 1.0, atol=1e-4)  # ... and in any direction in long waves
    np.testing.assert_allclose(h[3], -1j * k * np.cos(mu), rtol=1e-4, atol=1e-12)  # follows the slope
    np.testing.assert_allclose(h[1], 1j * np.sin(mu), atol=1e-4)  # water-particle sway
    np.testing.assert_allclose(h[0], 1j * np.cos(mu), atol=1e-4)
    c44 = vessel.mass_kg * GRAVITY_M_S2 * vessel.gm_m
    a = 1.0
    np.testing.assert_allclose(h[5] * a, 1j * c44 * k * np.sin(mu) * a, rtol=1e-4, atol=1e-6 * c44 * k)
    assert np.all(h[4] == 0)


def test_provisional_heave_and_pitch_amplitudes_are_the_jmo_closed_forms(vessel):
    """|heave| and |pitch| against Jensen, Mansour & Olsen (2004) Eq. for Fn = 0, written out separately."""
    length, breadth, draught = vessel.length_pp_m, vessel.breadth_m, vessel.draught_m
    cb = vessel.mass_kg / (SEAWATER_DENSITY_KG_M3 * length * breadth * draught)
    assert cb == pytest.approx(0.63, abs=0.005)
    b = cb * breadth
    w = np.linspace(0.2, 1.6, 15)[:, None]
    mu = np.radians([120.0, 150.0, 180.0])[None, :]
    k = w**2 / GRAVITY_M_S2
    ke = np.abs(k * np.cos(mu))
    a = 2 * np.sin(w**2 * b / (2 * GRAVITY_M_S2)) * np.exp(-(w**2) * draught / GRAVITY_M_S2)
    f = np.sqrt((1 - k * draught) ** 2 + (a**2 / (k * b)) ** 2)
    kappa = np.exp(-k * draught)
    eta = 1 / np.sqrt((1 - 2 * k * draught) ** 2 + (a**2 / (k * b)) ** 2)
    heave = eta * np.abs(kappa * f * 2 / (ke * length) * np.sin(ke * length / 2))
    pitch = eta * np.abs(
        kappa
        * f
        * 24
        / ((ke * length) ** 2 * length)
        * (np.sin(ke * length / 2) - ke * length / 2 * np.cos(ke * length / 2))
    )
    h = closed_form_transfer(w, mu, vessel)
    np.testing.assert_allclose(np.abs(h[2]), heave, rtol=1e-9)
    np.testing.assert_allclose(np.abs(h[3]), pitch, rtol=1e-7)
