"""Linearised modes of the coupled roll-load system against the paper's numbers and the limits."""

import dataclasses
import math

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.model.description import GRAVITY_M_S2
from hooksim_core.model.dynamics import P_HEEL_STEP, build_model
from hooksim_core.model.linear import eigen_summary, eq22_frequencies, natural_modes


@pytest.fixture(scope="module")
def case():
    return case_study.vessel(), case_study.lift()


@pytest.fixture(scope="module")
def linear_lever_case(case):
    """The case study with a linear righting lever h = GM phi, as Eq. 22 assumes."""
    vessel, lift = case
    heel = np.array([0.0, 1.0])
    return dataclasses.replace(vessel, heel_table_rad=heel, gz_table_m=vessel.gm_m * heel), lift


def test_case_study_frequencies_match_the_paper(case):
    summary = eigen_summary(*case)
    # Paper (Fig. 5, Eq. 20-22) as reconstructed in docs/case-study.md.
    assert summary["with_load"] == pytest.approx([0.368, 0.563, 0.588], abs=0.002)
    assert summary["without_load"] == pytest.approx([0.397], abs=0.002)
    assert summary["pendulum"] == pytest.approx(0.563, abs=0.001)


def test_eq22_agrees_with_the_3dof_linearisation_on_the_centreline(linear_lever_case):
    vessel, lift = linear_lever_case
    centred = dataclasses.replace(lift, crane_tip_ship_m=np.array([0.0, 0.0, lift.crane_tip_ship_m[2]]))
    modes = natural_modes(build_model(vessel, centred))
    eq22 = eq22_frequencies(vessel, centred)
    coupled = [w for w in modes.frequencies_rad_s if abs(w - centred.pendulum_frequency_rad_s) > 1e-6]
    assert coupled == pytest.approx(eq22, rel=1e-6)
    # The remaining mode is the longitudinal pendulum (beta) at sqrt(g/l).
    assert modes.frequencies_rad_s[1] == pytest.approx(centred.pendulum_frequency_rad_s, rel=1e-6)


def test_large_roll_inertia_gives_the_pendulum_frequency(case):
    vessel, lift = case
    heavy = dataclasses.replace(vessel, roll_inertia_kgm2=vessel.roll_inertia_kgm2 * 1e8)
    modes = natural_modes(build_model(heavy, lift))
    pendulum = math.sqrt(GRAVITY_M_S2 / lift.rope_length_m)
    # Both load modes tend to sqrt(g/l); the roll mode goes to zero.
    assert modes.frequencies_rad_s[1:] == pytest.approx([pendulum, pendulum], rel=1e-4)
    assert modes.frequencies_rad_s[0] < 0.01


def test_short_rope_gives_the_ship_with_a_fixed_load(linear_lever_case):
    vessel, lift = linear_lever_case
    centred = dataclasses.replace(lift, crane_tip_ship_m=np.array([0.0, 0.0, 20.0]), rope_length_m=1e-3)
    m, z = centred.load_mass_kg, 20.0
    expected = math.sqrt(
        (vessel.roll_stiffness_nm_per_rad - m * GRAVITY_M_S2 * z) / (vessel.roll_inertia_kgm2 + m * z**2)
    )
    assert eq22_frequencies(vessel, centred)[0] == pytest.approx(expected, rel=1e-4)
    assert natural_modes(build_model(vessel, centred)).frequencies_rad_s[0] == pytest.approx(
        expected, rel=1e-4
    )


def test_without_load_the_roll_frequency_is_eq20(case):
    vessel, lift = case
    model = build_model(vessel, lift.without_load())
    modes = natural_modes(model)
    table_slope = model.lever_table_m[1, 0, 0] / model.params[P_HEEL_STEP]
    stiffness = vessel.mass_kg * GRAVITY_M_S2 * table_slope
    assert modes.frequencies_rad_s == pytest.approx(
        [math.sqrt(stiffness / vessel.roll_inertia_kgm2)], rel=1e-6
    )
    # The case-study GZ table rises at GM (wall-sided curve, 0.1 mm rounding): Eq. 20 holds to 0.05 %.
    assert modes.frequencies_rad_s == pytest.approx([vessel.roll_natural_frequency_rad_s], rel=5e-4)
    assert modes.equilibrium_rad == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)


def test_static_heel_from_the_off_centre_crane_tip(linear_lever_case):
    vessel, lift = linear_lever_case
    modes = natural_modes(build_model(vessel, lift))
    # Small-angle hand calculation: m g y_st = m_s g GM (-phi) - m g z_st phi (tip raised; load hangs).
    m, y, z = lift.load_mass_kg, lift.crane_tip_ship_m[1], lift.crane_tip_ship_m[2]
    expected = -m * y / (vessel.mass_kg * vessel.gm_m - m * z)
    assert modes.equilibrium_rad[0] == pytest.approx(expected, rel=1e-3)
    # The load hangs plumb: alpha = -phi in the ship frame.
    assert modes.equilibrium_rad[1] == pytest.approx(-modes.equilibrium_rad[0], rel=1e-9)
