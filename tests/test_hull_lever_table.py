"""The lever table h(phi, H, x_c) in the equivalent wave: closed forms, classic results, the kernel lookup."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.hydro.hull import make_hull
from hooksim_core.hydro.hydrostatics import (
    equivalent_wave_elevation,
    floating_condition,
    gz_curve,
    lever_in_wave,
    lever_table,
    station_weights,
)
from hooksim_core.model import dynamics
from hooksim_core.model.description import GRAVITY_M_S2, SEAWATER_DENSITY_KG_M3

L, B, D, T, KG = 100.0, 20.0, 10.0, 5.0, 4.0  # box barge [m]

# A coarse table for the tests (13 x 4 x 8, 0.2 s); the default one (25 x 10 x 16) takes about 2 s.
SMALL = {"heel_step_deg": 5.0, "height_max_m": 6.0, "height_step_m": 2.0, "n_crest": 8}


@pytest.fixture(scope="module")
def case():
    return case_study.hull(), case_study.vessel()


@pytest.fixture(scope="module")
def small_table(case):
    return lever_table(*case, **SMALL)


def box_and_vessel():
    section = [[0.0, 0.0], [B / 2, 0.0], [B / 2, D]]
    hull = make_hull(np.linspace(0.0, L, 41), [section] * 41, name="box barge")
    vessel = dataclasses.replace(
        case_study.vessel(), mass_kg=L * B * T * SEAWATER_DENSITY_KG_M3, kg_m=KG, length_pp_m=L
    )
    return hull, vessel


def test_elevation_is_the_equivalent_wave_parametrisation() -> None:
    x = np.array([-30.0, 0.0, 12.5, 40.0])
    zeta = equivalent_wave_elevation(x, 4.0, 12.5, 100.0)
    np.testing.assert_allclose(zeta, 2.0 * np.cos(2 * np.pi * (x - 12.5) / 100.0))
    assert zeta[2] == 2.0  # crest at x_c, trough half a length away
    assert equivalent_wave_elevation(np.array([62.5]), 4.0, 12.5, 100.0)[0] == pytest.approx(-2.0)


@pytest.mark.parametrize(("crest_m", "free_trim"), [(0.0, True), (50.0, True), (20.0, False), (71.0, False)])
def test_box_in_a_wave_is_wall_sided_with_a_raised_kb(crest_m: float, free_trim: bool) -> None:
    """Each wall-sided section has the local draught T + zeta / cos(phi) (sinkage zero: the wave has zero mean
    over the ship's length); summing the sections' wall-sided levers gives
    GZ = sin(phi) (GM + BM tan^2(phi) / 2 + H^2 / (16 T cos^2 phi)).  With free trim only for a crest or a
    trough at the middle (no trim moment by symmetry)."""
    hull, vessel = box_and_vessel()
    height = 2.0
    phi = np.deg2rad(np.arange(0.0, 21.0, 2.0))  # deck edge and bilge stay out of the water up to 21.8 deg
    h = lever_in_wave(hull, vessel, phi, height, crest_m, free_trim=free_trim)
    x = hull.x_m - floating_condition(hull, vessel).lcg_m
    zeta = equivalent_wave_elevation(x, height, crest_m, L)
    mean_sq = station_weights(hull.x_m) @ zeta**2 / L  # <zeta^2> integrated on the hull's stations
    gm, bm = T / 2 + B**2 / (12 * T) - KG, B**2 / (12 * T)
    expected = np.sin(phi) * (gm + 0.5 * bm * np.tan(phi) ** 2 + mean_sq / (2 * T * np.cos(phi) ** 2))
    np.testing.assert_allclose(h, expected, rtol=1e-9, atol=1e-12)
    assert mean_sq == pytest.approx(height**2 / 8, rel=1e-3)  # H^2 / 8 for 41 stations per wave length


def test_calm_water_is_the_zero_height_slice(case, small_table) -> None:
    curve = gz_curve(*case, heel_max_deg=60.0, heel_step_deg=5.0)
    table = small_table.table_m
    assert table.shape == (13, 4, 8)
    np.testing.assert_allclose(table[:, 0, :], np.repeat(curve.gz_m[:, None], 8, axis=1), atol=1e-12)
    calm = lever_table(*case, heel_step_deg=5.0, height_max_m=0.0)
    assert calm.table_m.shape == (13, 1, 1)
    np.testing.assert_allclose(calm.table_m[:, 0, 0], curve.gz_m, atol=1e-12)


def test_table_grids_and_build_time(case, small_table) -> None:
    t = small_table
    hull, vessel = case
    assert t.heel_step_rad == pytest.approx(math.radians(5.0))
    assert t.height_step_m == 2.0
    assert t.crest_step_m == pytest.approx(vessel.length_pp_m / 8)
    np.testing.assert_allclose(t.crest_m, np.arange(8) * vessel.length_pp_m / 8)
    assert 0.0 < t.build_time_s < 10.0
    with pytest.raises(ValueError):
        t.table_m[0, 0, 0] = 1.0


def test_upright_in_any_wave_no_lever(small_table) -> None:
    """The equivalent wave is uniform across the ship: no roll moment at zero heel (nothing n_e,sy has)."""
    np.testing.assert_allclose(small_table.table_m[0], 0.0, atol=1e-12)


def test_crest_amidships_lowers_and_trough_raises_the_lever(case) -> None:
    hull, vessel = case
    fc = floating_condition(hull, vessel)
    amidships = 0.5 * (hull.x_m[0] + hull.x_m[-1]) - fc.lcg_m
    half = 0.5 * vessel.length_pp_m
    phi = np.deg2rad(np.arange(2.5, 60.1, 2.5))
    calm = lever_in_wave(hull, vessel, phi, 0.0, 0.0)
    for height in (1.5, 3.0, vessel.length_pp_m / 25.0):  # up to a steepness of 1/25
        crest = lever_in_wave(hull, vessel, phi, height, amidships)
        trough = lever_in_wave(hull, vessel, phi, height, amidships + half)
        assert np.all(crest < calm), height
        assert np.all(trough > calm), height
    # the maximum lever and the area under the curve too, in a steeper wave
    height = 9.0
    crest = lever_in_wave(hull, vessel, phi, height, amidships)
    trough = lever_in_wave(hull, vessel, phi, height, amidships + half)
    assert crest.max() < 0.8 * calm.max() < 0.8 * trough.max()
    assert crest.sum() < calm.sum() < trough.sum()


def test_crest_position_is_periodic_over_the_wave_length(case) -> None:
    hull, vessel = case
    a = lever_in_wave(hull, vessel, math.radians(20.0), 4.0, 10.0)
    b = lever_in_wave(hull, vessel, math.radians(20.0), 4.0, 10.0 + vessel.length_pp_m)
    assert a == pytest.approx(b, abs=1e-12)


def _kernel_lever(model, phi, height, crest) -> np.ndarray:
    """h from the kernel's own interpolation: without a load, phi'' = -m_s g h / I_xx at rest."""
    out = []
    for a, b, c in zip(phi, height, crest, strict=True):
        u = np.zeros(dynamics.N_INPUTS)
        u[dynamics.I_WAVE_HEIGHT], u[dynamics.I_WAVE_CREST] = b, c
        y = np.zeros(6)
        y[0] = a
        acc = dynamics.accelerations_py(model, y, u)[0]
        out.append(-acc * model.vessel.roll_inertia_kgm2 / (model.vessel.mass_kg * GRAVITY_M_S2))
    return np.array(out)


def _multilinear(table, phi, height, crest) -> np.ndarray:
    """The documented lookup: linear in |heel| (odd), bilinear in (H, x_c), x_c periodic, H clamped."""
    t = table.table_m
    u = np.abs(phi) / table.heel_step_rad
    i = np.minimum(u.astype(int), t.shape[0] - 2)
    fi = u - i
    v = np.clip(height / table.height_step_m, 0.0, t.shape[1] - 1)
    j = np.minimum(v.astype(int), t.shape[1] - 2)
    fj = v - j
    w = (crest / table.crest_step_m) % t.shape[2]
    k = w.astype(int)
    fk = w - k
    k1 = (k + 1) % t.shape[2]

    def heel(jj, kk):
        return t[i, jj, kk] * (1 - fi) + t[i + 1, jj, kk] * fi

    h = (heel(j, k) * (1 - fk) + heel(j, k1) * fk) * (1 - fj) + (
        heel(j + 1, k) * (1 - fk) + heel(j + 1, k1) * fk
    ) * fj
    return np.sign(phi) * h


def test_kernel_interpolates_the_table(case, small_table) -> None:
    """The kernel's lookup is the table's multilinear interpolation (axes, steps, periodicity), and at
    off-grid points it reproduces the direct computation within the table's resolution.

    Stated tolerance for this coarse table (5 deg x 2 m x L/8): max 6 cm, rms 2 cm (measured 3.9 / 1.3 cm).
    The default table (2.5 deg x 1.5 m x L/16) measures 3.0 cm max, 0.6 cm rms (docs/hydrostatics.md)."""
    hull, vessel = case
    model = dynamics.build_model(vessel, case_study.lift().without_load(), **small_table.model_kwargs())
    rng = np.random.default_rng(7)
    n = 120
    phi = rng.uniform(-math.radians(60.0), math.radians(60.0), n)
    height = rng.uniform(0.0, 6.0, n)
    crest = rng.uniform(-vessel.length_pp_m, 2 * vessel.length_pp_m, n)
    kernel = _kernel_lever(model, phi, height, crest)
    np.testing.assert_allclose(kernel, _multilinear(small_table, phi, height, crest), rtol=1e-9, atol=1e-12)
    direct = lever_in_wave(hull, vessel, phi, height, crest)
    error = np.abs(kernel - direct)
    assert error.max() < 0.06
    assert np.sqrt(np.mean(error**2)) < 0.02
    # on the grid the kernel returns the table (no interpolation error)
    on_grid = _kernel_lever(model, small_table.heel_rad[[3, 7]], [2.0, 4.0], small_table.crest_m[[1, 5]])
    np.testing.assert_allclose(on_grid, small_table.table_m[[3, 7], [1, 2], [1, 5]], rtol=1e-9)


def test_kernel_accepts_the_hull_calm_water_curve(case) -> None:
    """The vessel file's GZ table (from the hull) passes the kernel's GM-slope check; the kernel's calm lever
    follows the hull's GZ curve between the table's points within 5 mm (linear interpolation, 2.5 deg)."""
    hull, vessel = case
    model = dynamics.build_model(vessel, case_study.lift().without_load())
    phi = np.deg2rad([1.3, 11.1, 21.7, 33.3, 47.9, 58.8])
    kernel = _kernel_lever(model, phi, np.zeros(6), np.zeros(6))
    np.testing.assert_allclose(kernel, lever_in_wave(hull, vessel, phi, 0.0, 0.0), atol=0.005)
