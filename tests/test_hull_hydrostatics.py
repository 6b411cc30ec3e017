"""Hydrostatics against closed forms: box barge (upright, trim, wall-sided GZ), cylinder, GZ slope = GM."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.hydro.hull import make_hull
from hooksim_core.hydro.hydrostatics import (
    draught_for_mass,
    floating_condition,
    gz_curve,
    station_weights,
    upright_hydrostatics,
)
from hooksim_core.model.description import SEAWATER_DENSITY_KG_M3

RHO = SEAWATER_DENSITY_KG_M3
L, B, D, T, KG = 100.0, 20.0, 10.0, 4.0, 5.0  # box barge [m]
REL = 0.005  # the tolerance for closed forms (0.5 %); the box results are exact to rounding


def box(n_stations: int = 3) -> object:
    section = [[0.0, 0.0], [B / 2, 0.0], [B / 2, D]]
    return make_hull(np.linspace(0.0, L, n_stations), [section] * n_stations, name="box barge")


def vessel_for(hull, mass_kg: float, kg_m: float, length_m: float):
    return dataclasses.replace(case_study.vessel(), mass_kg=mass_kg, kg_m=kg_m, length_pp_m=length_m)


@pytest.fixture(scope="module")
def case():
    return case_study.hull(), case_study.vessel()


def test_station_weights_integrate_quadratics_exactly() -> None:
    rng = np.random.default_rng(3)
    for n in (2, 3, 4, 7, 8, 41):
        x = np.sort(rng.uniform(0.0, 10.0, n)) if n > 3 else np.linspace(0.0, 10.0, n)
        q = station_weights(x)
        a, b = x[0], x[-1]
        assert q.sum() == pytest.approx(b - a, rel=1e-12)
        assert q @ x == pytest.approx((b**2 - a**2) / 2, rel=1e-12)
        if n >= 3:
            assert q @ x**2 == pytest.approx((b**3 - a**3) / 3, rel=1e-12)


def test_box_upright_closed_forms() -> None:
    up = upright_hydrostatics(box(), T)
    assert up.volume_m3 == pytest.approx(L * B * T, rel=REL)
    assert up.displacement_t == pytest.approx(L * B * T * RHO / 1000.0, rel=REL)
    assert up.kb_m == pytest.approx(T / 2, rel=REL)
    assert up.bm_m == pytest.approx(B**2 / (12 * T), rel=REL)
    assert up.km_m == pytest.approx(T / 2 + B**2 / (12 * T), rel=REL)
    assert up.gm_m(KG) == pytest.approx(T / 2 + B**2 / (12 * T) - KG, rel=REL)
    assert up.bml_m == pytest.approx(L**2 / (12 * T), rel=REL)
    assert up.waterplane_area_m2 == pytest.approx(L * B, rel=REL)
    assert up.lcb_m == pytest.approx(L / 2, rel=1e-12) and up.lcf_m == pytest.approx(L / 2, rel=1e-12)
    assert up.tcb_m == pytest.approx(0.0, abs=1e-12)
    assert up.block_coefficient == pytest.approx(1.0, rel=1e-12)


def test_box_trimmed_by_the_stern() -> None:
    trim = 1.0  # draught aft - draught forward [m]
    up = upright_hydrostatics(box(5), T, trim)
    assert up.volume_m3 == pytest.approx(L * B * T, rel=1e-12)
    assert up.lcb_m == pytest.approx(L / 2 - trim * L / (12 * T), rel=1e-9)  # volume moves aft
    assert up.kb_m == pytest.approx((T**2 + trim**2 / 12) / (2 * T), rel=1e-9)


def test_draught_for_mass_inverts_the_displacement() -> None:
    assert draught_for_mass(box(), L * B * T * RHO) == pytest.approx(T, rel=1e-12)
    up = upright_hydrostatics(case_study.hull(), 8.3)
    assert draught_for_mass(case_study.hull(), up.volume_m3 * RHO) == pytest.approx(8.3, rel=1e-10)


@pytest.mark.parametrize("free_trim", [True, False])
def test_box_gz_is_the_wall_sided_formula(free_trim: bool) -> None:
    hull = box()
    vessel = vessel_for(hull, L * B * T * RHO, KG, L)
    curve = gz_curve(hull, vessel, heel_max_deg=60.0, heel_step_deg=1.0, free_trim=free_trim)
    gm, bm = T / 2 + B**2 / (12 * T) - KG, B**2 / (12 * T)
    phi = curve.heel_rad
    # wall-sided while neither the deck edge immerses nor the bilge emerges: tan(phi) <= 2 min(D - T, T) / B
    wall = np.tan(phi) <= 2 * min(D - T, T) / B + 1e-12
    assert wall.sum() > 10
    expected = np.sin(phi) * (gm + 0.5 * bm * np.tan(phi) ** 2)
    np.testing.assert_allclose(curve.gz_m[wall][1:], expected[wall][1:], rtol=REL)
    np.testing.assert_allclose(curve.gz_m[wall], expected[wall], atol=1e-10)
    # the box rotates about the centreline waterline point: its CG rises by (T - KG)(1 - cos phi) < 0 here
    np.testing.assert_allclose(curve.sinkage_m[wall], -(KG - T) * (np.cos(phi[wall]) - 1.0), atol=1e-9)
    np.testing.assert_allclose(curve.trim_rad, 0.0, atol=1e-12)
    # beyond: well below the formula (it would go on rising)
    assert curve.gz_m[-1] < 0.5 * expected[-1]
    # at T = 4 m the bilge emerges first (21.8 deg); deeper, at 6 m, the deck edge immerses first, at
    # tan(phi) = 2 (D - T) / B (the waterline still passes through the centreline point)
    deep = gz_curve(hull, vessel_for(hull, L * B * 6.0 * RHO, KG, L), 40.0, 1.0, free_trim=free_trim)
    assert math.degrees(deep.deck_edge_immersion_rad) == pytest.approx(math.degrees(math.atan(0.4)), abs=0.01)


def test_cylinder_has_no_righting_lever_about_its_centre() -> None:
    radius, n = 5.0, 720
    t = np.linspace(-0.5 * np.pi, 0.5 * np.pi, n // 2 + 1)
    half = np.column_stack([radius * np.cos(t), radius + radius * np.sin(t)])
    half[[0, -1], 0] = 0.0  # keel and top on the centreline
    hull = make_hull([0.0, 50.0, 100.0], [half] * 3, name="cylinder")
    for fill in (0.3, 0.5, 0.8):
        area = radius**2 * (np.arccos(1 - 2 * fill) - (1 - 2 * fill) * np.sqrt(1 - (1 - 2 * fill) ** 2))
        vessel = vessel_for(hull, area * 100.0 * RHO, radius, 100.0)
        curve = gz_curve(hull, vessel, heel_max_deg=73.0, heel_step_deg=7.3)
        assert np.max(np.abs(curve.gz_m)) < 2e-5 * radius
        # KM = centre of the circle: GM = 0 about the centre (to the polygon's accuracy)
        assert floating_condition(hull, vessel).gm_m == pytest.approx(0.0, abs=1e-4)


def test_gz_slope_at_zero_is_gm_for_the_box_and_the_case_study(case) -> None:
    hull, vessel = case
    for h, v in ((box(), vessel_for(box(), L * B * T * RHO, KG, L)), (hull, vessel)):
        gm = floating_condition(h, v).gm_m
        curve = gz_curve(h, v, heel_max_deg=0.2, heel_step_deg=0.1)
        slope = (curve.gz_m[2] - (-curve.gz_m[2])) / (2 * curve.heel_rad[2])  # odd: central difference
        assert slope == pytest.approx(gm, rel=1e-3)
        assert curve.gz_m[1] / curve.heel_rad[1] == pytest.approx(gm, rel=1e-4)


def test_case_study_displacement_and_gm(case) -> None:
    hull, vessel = case
    up = upright_hydrostatics(hull, 9.0)
    assert up.displacement_t == pytest.approx(24000.0, rel=0.03)
    assert up.block_coefficient == pytest.approx(0.63, abs=0.01)
    fc = floating_condition(hull, vessel)
    assert fc.upright.displacement_t == pytest.approx(vessel.mass_kg / 1000.0, rel=1e-10)
    assert fc.upright.draught_m == pytest.approx(vessel.draught_m, abs=0.005)  # 9.01 m, Table 2
    assert fc.gm_m == pytest.approx(2.71, abs=0.001)  # with the vessel file's KG
    assert fc.gm_m == pytest.approx(vessel.gm_m, abs=0.001)
    assert fc.lcg_m == pytest.approx(up.lcb_m, abs=0.05)


def test_case_study_gz_curve(case) -> None:
    hull, vessel = case
    curve = gz_curve(hull, vessel)
    assert 20.0 < math.degrees(curve.deck_edge_immersion_rad) < 25.0
    gz_max, at = curve.maximum()
    assert 1.5 < gz_max < 2.5 and 30.0 < math.degrees(at) < 45.0
    assert np.all(curve.gz_m[1:] > 0.0)  # positive to 60 deg
    # free trim changes GZ a little (the hull is not symmetric fore and aft)
    fixed = gz_curve(hull, vessel, free_trim=False)
    assert np.max(np.abs(fixed.gz_m - curve.gz_m)) < 0.02
    assert np.max(np.abs(curve.trim_rad)) > 1e-4 and np.all(fixed.trim_rad == 0.0)
