"""Capytaine at the edge: NetCDF round trip through Capytaine's writer, dataset checks, the hull mesh (numpy
only), and one real BEM solve (slow, opt-in)."""

import math
import os

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.errors import HooksimError, InputError
from hooksim_core.io.capytaine import (
    HullSections,
    half_mesh_volume,
    mesh_hull,
    parametric_hull,
    parse_headings_deg,
    require,
    vector_areas,
)


@pytest.fixture(scope="module")
def db():
    full = case_study.hydro_database()
    return full.replace(
        omega_rad_s=full.omega_rad_s[::10],
        added_mass=full.added_mass[::10],
        radiation_damping=full.radiation_damping[::10],
        excitation=full.excitation[::10],
    )


def test_netcdf_round_trip_through_capytaines_writer(db, tmp_path):
    cpt = pytest.importorskip("capytaine")
    pytest.importorskip("netCDF4")
    from hooksim_core.io.capytaine import dataset_from_database, read_netcdf

    ds = dataset_from_database(db, cg_m=(-2.0, 0.0, -0.4))
    path = tmp_path / "ship.nc"
    cpt.export_dataset(str(path), ds)
    back = read_netcdf(path)
    for name in (
        "omega_rad_s",
        "heading_rad",
        "added_mass",
        "radiation_damping",
        "hydrostatic_stiffness",
        "mass_matrix",
    ):
        a, b = getattr(back, name), getattr(db, name)
        assert np.allclose(a, b, rtol=1e-12, atol=1e-12 * np.abs(b).max()), name
    assert np.allclose(back.excitation, db.excitation, rtol=1e-12, atol=1e-9 * np.abs(db.excitation).max())
    assert np.allclose(back.reference_point_m, 0.0, atol=1e-12)


def dataset(db, **changes):
    pytest.importorskip("xarray")
    from hooksim_core.io.capytaine import dataset_from_database

    ds = dataset_from_database(db)
    for name, value in changes.items():
        if value is None:
            ds = ds.drop_vars(name)
        else:
            ds = ds.assign_coords({name: value})
    return ds


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"excitation_force": None}, "no 'excitation_force'"),
        ({"added_mass": None}, "no 'added_mass'"),
        ({"forward_speed": 2.0}, "forward_speed = 2.0 m/s"),
        ({"rotation_center": None}, "no 'rotation_center'"),
        ({"inertia_matrix": None}, "no 'inertia_matrix'"),
    ],
)
def test_incomplete_datasets_are_refused(db, changes, message):
    from hooksim_core.io.capytaine import database_from_dataset

    with pytest.raises(InputError, match="my.nc") as err:
        database_from_dataset(dataset(db, **changes), source="my.nc")
    assert message in str(err.value)


def test_several_densities_are_refused(db):
    xr = pytest.importorskip("xarray")
    from hooksim_core.io.capytaine import database_from_dataset

    ds = dataset(db)
    two = xr.concat([ds, ds.assign_coords(rho=1000.0)], dim="rho")
    with pytest.raises(InputError, match="2 values of 'rho'"):
        database_from_dataset(two, source="two.nc")


def test_a_dataset_with_0_and_360_deg_keeps_one(db):
    from hooksim_core.io.capytaine import database_from_dataset

    ds = dataset(db)
    ds = ds.assign_coords(
        wave_direction=np.where(ds.wave_direction.values == 0.0, 2 * math.pi, ds.wave_direction.values)
    )
    back = database_from_dataset(ds)
    assert np.allclose(back.heading_rad, db.heading_rad)


def test_missing_optional_dependency_says_how_to_install(monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "capytaine", None)
    with pytest.raises(HooksimError, match=r"pip install 'hooksim\[hydro\]'"):
        require("capytaine")


# --------------------------------------------------------------------------------------------------------
# The mesh (numpy only)
# --------------------------------------------------------------------------------------------------------


def box_sections(length=40.0, half_breadth=5.0, depth=6.0, n=5):
    section = np.array([[0.0, 0.0], [half_breadth, 0.0], [half_breadth, depth]])
    return HullSections(x_m=np.linspace(0.0, length, n), sections_yz_m=(section,) * n)


def test_a_box_barge_mesh_is_closed_by_end_caps_and_holds_its_volume():
    draught = 4.0
    mesh = mesh_hull(box_sections(), draught, panel_size_m=1.0)
    # the arc-length resampling cuts the two bottom corners by less than a panel
    assert half_mesh_volume(mesh) == pytest.approx(40.0 * 10.0 * draught, rel=0.01)
    s, _ = vector_areas(mesh.hull_vertices, mesh.hull_faces)
    closed = 2.0 * s.sum(axis=0)  # the mirrored half doubles x and z and cancels y
    closed[1] = 0.0
    lid, _ = vector_areas(mesh.lid_vertices, mesh.lid_faces)
    closed -= 2.0 * lid.sum(axis=0) * [1.0, 0.0, 1.0]
    # the hull and the lid close the body (the lid's normal points down, into the body, as Capytaine wants)
    assert np.allclose(closed, 0.0, atol=1e-6 * np.abs(s).sum())
    assert mesh.hull_vertices[:, 2].min() == pytest.approx(-draught)
    assert mesh.hull_vertices[:, 2].max() == pytest.approx(0.0)
    assert 2.0 * lid.sum(axis=0)[2] == pytest.approx(-40.0 * 10.0)


def test_mesh_normals_point_into_the_water():
    mesh = mesh_hull(box_sections(), 4.0, panel_size_m=2.0)
    s, c = vector_areas(mesh.hull_vertices, mesh.hull_faces)
    side = c[:, 1] > 4.99
    bottom = c[:, 2] < -3.99
    assert np.all(s[side, 1] > 0.0) and np.all(s[bottom, 2] < 0.0)
    lid, _ = vector_areas(mesh.lid_vertices, mesh.lid_faces)
    assert np.all(lid[:, 2] <= 0.0)


def test_the_parametric_hull_has_the_displacement_and_km_asked_for():
    hull = parametric_hull(150.0, 27.5, 9.01, 23414.6, 11.19)
    d = hull.description
    assert d["volume_m3"] == pytest.approx(23414.6, rel=1e-6)
    assert d["km_m"] == pytest.approx(11.19, abs=1e-6)
    assert d["block_coefficient"] == pytest.approx(0.63, abs=0.005)
    mesh = mesh_hull(hull, 9.01, 2.0)
    assert half_mesh_volume(mesh) == pytest.approx(23414.6, rel=0.01)


def test_an_impossible_parametric_hull_is_refused():
    with pytest.raises(InputError, match="KM = 20.000 m is out of reach"):
        parametric_hull(150.0, 27.5, 9.01, 23414.6, 20.0)
    with pytest.raises(InputError, match="prismatic|displaces"):
        parametric_hull(150.0, 27.5, 9.01, 40000.0)


def test_a_hull_dry_in_the_middle_is_refused():
    sections = box_sections()
    raised = list(sections.sections_yz_m)
    raised[2] = raised[2] + [0.0, 5.0]
    with pytest.raises(InputError, match="no dry station between"):
        mesh_hull(HullSections(sections.x_m, tuple(raised)), 4.0)


def test_heading_lists():
    assert np.allclose(np.degrees(parse_headings_deg("0:360:15")), np.arange(0, 360, 15))
    assert np.allclose(np.degrees(parse_headings_deg("0:181:45")), [0, 45, 90, 135, 180])
    assert np.allclose(np.degrees(parse_headings_deg("90, 0,180")), [0, 90, 180])
    for bad, message in (("0:360", "start:stop:step"), ("0:360:0", "step must be > 0"), ("400", "[0, 360)")):
        with pytest.raises(InputError, match=message.replace("[", r"\[").replace(")", r"\)")):
            parse_headings_deg(bad)


# --------------------------------------------------------------------------------------------------------
# A real solve (opt-in: HOOKSIM_SLOW=1)
# --------------------------------------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.skipif(not os.environ.get("HOOKSIM_SLOW"), reason="a BEM solve; set HOOKSIM_SLOW=1")
def test_a_small_barge_solved_with_capytaine_is_symmetric_and_follows_long_waves(tmp_path):
    pytest.importorskip("capytaine")
    from hooksim_core.hydro.database import HEAVE, SWAY, frequency_response, rigid_body_mass_matrix
    from hooksim_core.io.capytaine import compute_database

    mass = 1025.0 * 30.0 * 10.0 * 3.0 * 0.7
    hull = parametric_hull(30.0, 10.0, 3.0, mass / 1025.0, bilge_radius_m=1.0)
    db = compute_database(
        hull,
        draught_m=3.0,
        mass_kg=mass,
        mass_matrix=rigid_body_mass_matrix(mass, (3.5, 8.0, 8.0)),
        gm_m=1.0,
        kg_m=3.0,
        omega_rad_s=np.array([0.2, 0.6, 1.0, 1.4]),
        heading_rad=parse_headings_deg("0:360:45"),
        panel_size_m=2.0,
    )
    assert db.provenance["mesh"]["lid_panels"] > 0
    assert db.hydrostatic_stiffness[3, 3] == pytest.approx(mass * 9.80665 * 1.0, rel=1e-6)
    response = frequency_response(db, case_study.vessel(), db.omega_rad_s, np.radians([0.0, 180.0]))
    assert abs(response.motion[0, 1, HEAVE]) == pytest.approx(1.0, abs=0.01)
    assert np.abs(response.motion[:, :, SWAY]).max() < 1e-9
