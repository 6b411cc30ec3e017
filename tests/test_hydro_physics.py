"""Physics limits of the shipped case-study database (hooksim_core/data/case_study_hydro.npz).

Long waves: the ship follows the surface (heave -> 1, pitch -> wave slope in head seas, roll -> wave slope in
beam seas, with the phases of the e^{-i w t} convention: the slope of A e^{i k x cos mu} is i k A).  The roll
resonance is where w^2 (I_44 + A_44(w)) = C_44; symmetric hull: no sway, roll or yaw in head or following
seas; n_e,sy is what the time-domain roll equation needs to reproduce the 6-DOF roll.
"""

import math

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.hydro.database import (
    HEAVE,
    PITCH,
    ROLL,
    SWAY,
    YAW,
    equivalent_roll_damping,
    frequency_response,
    interpolate_radiation,
    linear_transfer,
    roll_natural_frequency,
    shift_reference_point,
    wavenumber,
)

HEAD, BEAM, FOLLOWING = math.pi, math.pi / 2, 0.0


@pytest.fixture(scope="module")
def db():
    return case_study.hydro_database()


@pytest.fixture(scope="module")
def vessel():
    return case_study.vessel()


@pytest.fixture(scope="module")
def low(db, vessel):
    """The response at the lowest frequency of the database and at 1.5 times it."""
    omega = db.omega_rad_s[0] * np.array([1.0, 1.5])
    return frequency_response(db, vessel, omega, np.array([FOLLOWING, BEAM, HEAD]))


def at_zero_frequency(omega, values):
    """Richardson extrapolation in w^2 (the long-wave responses approach their limits as w^2) to w = 0."""
    (w1, w2), (v1, v2) = omega, values
    return v1 - (v2 - v1) * w1**2 / (w2**2 - w1**2)


def test_the_grid_reaches_long_waves(db):
    assert db.omega_rad_s[0] <= 0.1 + 1e-12 and db.omega_rad_s[-1] >= 2.0 - 1e-12
    assert np.allclose(np.degrees(db.heading_rad), np.arange(0.0, 360.0, 15.0))


def test_heave_follows_long_head_waves(low):
    heave = low.motion[:, 2, HEAVE]
    assert heave[0] == pytest.approx(1.0, abs=0.005)
    assert at_zero_frequency(low.omega_rad_s, heave) == pytest.approx(1.0, abs=0.003)


def test_pitch_follows_the_wave_slope_in_long_head_waves(low):
    k = wavenumber(low.omega_rad_s)
    # head seas: elevation A e^{-i k x}; slope -i k A; the bow goes down (pitch > 0) where the surface falls
    ratio = low.motion[:, 2, PITCH] / (1j * k)
    assert ratio[0] == pytest.approx(1.0, abs=0.01)
    assert at_zero_frequency(low.omega_rad_s, ratio) == pytest.approx(1.0, abs=0.003)


def test_roll_follows_the_wave_slope_in_long_beam_waves(low):
    k = wavenumber(low.omega_rad_s)
    # beam seas from starboard: elevation A e^{i k y}; slope i k A; positive roll lifts the port side
    ratio = low.motion[:, 1, ROLL] / (1j * k)
    # at 0.1 rad/s still raised by the roll dynamics ((w / w_roll)^2 = 6 %); the limit is the wave slope
    assert abs(ratio[0]) == pytest.approx(1.0, abs=0.08)
    assert at_zero_frequency(low.omega_rad_s, ratio) == pytest.approx(1.0, abs=0.015)
    assert abs(np.angle(ratio[0])) < math.radians(2.0)


def test_roll_resonance_is_at_sqrt_c44_over_i44_plus_a44(db, vessel):
    w_n = roll_natural_frequency(db)
    at_cg = shift_reference_point(db)
    a44 = interpolate_radiation(at_cg, np.array([w_n]))[0][0, ROLL, ROLL]
    expected = math.sqrt(at_cg.hydrostatic_stiffness[ROLL, ROLL] / (at_cg.mass_matrix[ROLL, ROLL] + a44))
    assert w_n == pytest.approx(expected, rel=1e-9)
    omega = np.linspace(0.3, 0.5, 2001)
    roll = np.abs(frequency_response(db, vessel, omega, np.array([BEAM])).motion[:, 0, ROLL])
    peak = omega[np.argmax(roll)]
    assert peak == pytest.approx(w_n, rel=0.02)
    # the paper's roll frequency of the ship alone (0.40 1/s, reconstructed 0.397 with I_xx = m (1.05 r_xx)^2)
    assert w_n == pytest.approx(vessel.roll_natural_frequency_rad_s, rel=0.02)


def test_bem_roll_inertia_agrees_with_the_vessels_added_inertia(db, vessel):
    """The vessel's I_xx = m (1.05 r_xx)^2 contains the added inertia; the BEM mass matrix is dry."""
    w_n = roll_natural_frequency(db)
    at_cg = shift_reference_point(db)
    a44 = interpolate_radiation(at_cg, np.array([w_n]))[0][0, ROLL, ROLL]
    assert at_cg.mass_matrix[ROLL, ROLL] == pytest.approx(vessel.mass_kg * 12.36**2)
    assert at_cg.mass_matrix[ROLL, ROLL] + a44 == pytest.approx(vessel.roll_inertia_kgm2, rel=0.05)
    assert at_cg.hydrostatic_stiffness[ROLL, ROLL] == pytest.approx(
        vessel.roll_stiffness_nm_per_rad, rel=1e-6
    )


@pytest.mark.parametrize("heading", [FOLLOWING, HEAD])
def test_no_sway_roll_or_yaw_in_head_and_following_seas(db, vessel, heading):
    response = frequency_response(db, vessel, None, np.array([heading, BEAM]))
    along, beam = response.motion[:, 0], response.motion[:, 1]
    for dof in (SWAY, ROLL, YAW):
        assert np.abs(along[:, dof]).max() <= 1e-9 * np.abs(beam[:, dof]).max()
    assert (
        np.abs(response.roll_exciting_moment[:, 0]).max()
        <= 1e-9 * np.abs(response.roll_exciting_moment[:, 1]).max()
    )
    assert np.abs(along[:, HEAVE]).max() > 0.5


def test_the_exciting_roll_moment_reproduces_the_6dof_roll_in_the_roll_equation(db, vessel):
    """Fed into the roll row alone (I_44 + A_44, B_44 + B_visc, C_44), n_e,sy gives back the coupled roll."""
    response = frequency_response(db, vessel, None, np.radians([30.0, 90.0, 150.0]))
    w = response.omega_rad_s
    at_cg = shift_reference_point(db)
    a, b = interpolate_radiation(at_cg, w)
    z44 = (
        -(w**2) * (at_cg.mass_matrix[ROLL, ROLL] + a[:, ROLL, ROLL])
        - 1j * w * (b[:, ROLL, ROLL] + equivalent_roll_damping(vessel, w))
        + at_cg.hydrostatic_stiffness[ROLL, ROLL]
    )
    roll = response.roll_exciting_moment / z44[:, None]
    scale = np.abs(response.motion[:, :, ROLL]).max()
    # exact as long as the hydrostatic and mass couplings of roll vanish (symmetric hull, CG above the LCB)
    assert np.abs(roll - response.motion[:, :, ROLL]).max() <= 1e-6 * scale


def test_the_exciting_roll_moment_tends_to_c44_times_the_wave_slope(low, vessel):
    """In long beam waves the time-domain roll equation (I_xx, GM) heels the ship by n_e / C_44 = k A."""
    k = wavenumber(low.omega_rad_s)
    ratio = low.roll_exciting_moment[:, 1] / (1j * k * vessel.roll_stiffness_nm_per_rad)
    assert ratio[0] == pytest.approx(1.0, abs=0.03)
    assert at_zero_frequency(low.omega_rad_s, ratio) == pytest.approx(1.0, abs=0.005)


def test_linear_transfer_has_the_channels_of_linear_response(db, vessel):
    response = frequency_response(db, vessel, db.omega_rad_s[:5], np.radians([0.0, 90.0]))
    transfer = linear_transfer(response)
    assert transfer.shape == (6, 5, 2)
    for row, dof in enumerate((0, SWAY, HEAVE, PITCH, YAW)):
        assert np.array_equal(transfer[row], response.motion[:, :, dof])
    assert np.array_equal(transfer[5], response.roll_exciting_moment)


def test_linear_response_builds_the_seaways_object(db, vessel):
    lr_module = pytest.importorskip("hooksim_core.waves.linear_response")
    from hooksim_core.hydro.database import linear_response

    response = linear_response(db, vessel)
    assert isinstance(response, lr_module.LinearResponse)
    assert response.transfer.shape == (6, 4 * (db.n_omega - 1) + 1, db.n_heading)
    assert np.allclose(np.degrees(response.heading_rad), np.arange(0.0, 360.0, 15.0))
