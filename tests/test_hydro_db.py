"""The hydrodynamic database: validation, our npz format, reference-point shifts, heading mirroring and
interpolation (periodic across 0/360 deg), all without Capytaine."""

import math

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.errors import InputError
from hooksim_core.hydro.database import (
    MIRROR_SIGN,
    ROLL,
    SWAY,
    HydroDatabase,
    full_circle,
    interpolate_excitation,
    interpolate_radiation,
    is_port_starboard_symmetric,
    rigid_body_mass_matrix,
    shift_reference_point,
    wavenumber,
)
from hooksim_core.io.hydro_npz import load_database, save_database


@pytest.fixture(scope="module")
def db():
    return case_study.hydro_database()


def tiny(**changes):
    """A small symmetric database with made-up but well-formed numbers."""
    omega = np.array([0.3, 0.6, 0.9, 1.2])
    heading = np.radians([0.0, 90.0, 180.0])
    a = np.tile(np.diag([1e6, 2e6, 3e6, 4e7, 5e8, 6e8]), (4, 1, 1)) * (1 + omega)[:, None, None]
    a[:, 1, 3] = a[:, 3, 1] = 1e6
    b = 0.1 * a
    x = np.zeros((4, 3, 6), dtype=complex)
    x[:, :, 2] = 1e6 * np.exp(0.1j * omega)[:, None]
    x[:, 1, 1] = x[:, 1, 3] = 2e5j
    c = np.diag([0.0, 0.0, 3e7, 6e8, 4e10, 0.0])
    fields = dict(
        omega_rad_s=omega,
        heading_rad=heading,
        added_mass=a,
        radiation_damping=b,
        excitation=x,
        hydrostatic_stiffness=c,
        mass_matrix=rigid_body_mass_matrix(2.4e7, (12.0, 40.0, 40.0)),
        reference_point_m=np.zeros(3),
        provenance={"source": "tiny"},
    )
    fields.update(changes)
    return HydroDatabase(**fields)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"omega_rad_s": np.array([0.3, 0.2, 0.9, 1.2])}, "strictly ascending"),
        ({"heading_rad": np.radians([0.0, 90.0, 360.0])}, "[0, 2 pi)"),
        ({"added_mass": np.zeros((3, 6, 6))}, "added_mass has shape (3, 6, 6), expected (4, 6, 6)"),
        ({"excitation": np.full((4, 3, 6), np.nan + 0j)}, "excitation contains NaN"),
        ({"water_depth_m": -5.0}, "water_depth_m = -5.0 must be > 0"),
        ({"time_convention": "exp(+i omega t)"}, "complex conjugates"),
        ({"provenance": {"source": "tiny", "bad": object()}}, "JSON-serialisable"),
    ],
)
def test_invalid_databases_are_refused_with_a_reason(changes, message):
    with pytest.raises(InputError, match="tiny|hydrodynamic") as err:
        tiny(**changes)
    assert message in str(err.value)


def test_npz_round_trip_keeps_every_number(tmp_path):
    original = tiny(water_depth_m=200.0, provenance={"source": "tiny", "tool": "made up", "n": [1, 2]})
    path = save_database(original, tmp_path / "tiny")
    assert path.name == "tiny.npz"
    back = load_database(path)
    for name in (
        "omega_rad_s",
        "heading_rad",
        "added_mass",
        "excitation",
        "hydrostatic_stiffness",
        "mass_matrix",
    ):
        assert np.array_equal(getattr(back, name), getattr(original, name)), name
    assert back.water_depth_m == 200.0 and back.provenance["n"] == [1, 2]
    assert back.provenance["source"] == str(path)


def test_a_deep_water_database_round_trips_inf(tmp_path):
    back = load_database(save_database(tiny(), tmp_path / "deep.npz"))
    assert math.isinf(back.water_depth_m)


def test_load_refuses_other_files(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        load_database(tmp_path / "missing.npz")
    junk = tmp_path / "junk.npz"
    junk.write_text("not a zip")
    with pytest.raises(InputError, match="not a hooksim-hydro/1 npz"):
        load_database(junk)
    other = tmp_path / "other.npz"
    np.savez(other, format=np.array("something/else"))
    with pytest.raises(InputError, match="format 'something/else'"):
        load_database(other)
    partial = tmp_path / "partial.npz"
    np.savez(partial, format=np.array("hooksim-hydro/1"), omega_rad_s=np.ones(2))
    with pytest.raises(InputError, match="missing field"):
        load_database(partial)


def test_the_shipped_database_is_small_and_at_the_cg(db):
    from importlib import resources

    size = resources.files("hooksim_core").joinpath("data", "case_study_hydro.npz").stat().st_size
    assert size < 1_000_000
    assert np.array_equal(db.reference_point_m, np.zeros(3))
    assert db.provenance["tool"] == "capytaine" and "hooksim hydro compute" in db.provenance["command"]


def test_a_shift_and_back_is_the_identity(db):
    there = shift_reference_point(db, np.array([5.0, -2.0, 3.0]))
    assert not np.allclose(there.added_mass, db.added_mass)
    back = shift_reference_point(there, np.zeros(3))
    for name in ("added_mass", "radiation_damping", "hydrostatic_stiffness", "mass_matrix", "excitation"):
        scale = np.abs(getattr(db, name)).max()
        assert np.allclose(getattr(back, name), getattr(db, name), rtol=0, atol=1e-9 * scale), name


def test_a_shift_moves_moments_and_inertia_like_a_rigid_body():
    """A point mass m at the CG seen from a point r away: M_44 gains m (r_y^2 + r_z^2), forces keep, moments
    about the new point are M - r x F; the phase moves with the wave (k r cos mu)."""
    r = np.array([10.0, 4.0, -3.0])
    base = tiny()
    moved = shift_reference_point(base, r)
    m = 2.4e7
    assert moved.mass_matrix[3, 3] == pytest.approx(base.mass_matrix[3, 3] + m * (r[1] ** 2 + r[2] ** 2))
    assert moved.mass_matrix[1, 5] == pytest.approx(-m * r[0])  # sway force from yaw acceleration about N
    k = wavenumber(base.omega_rad_s)
    for h, mu in enumerate(base.heading_rad):
        phase = np.exp(-1j * k * (r[0] * math.cos(mu) + r[1] * math.sin(mu)))
        force = base.excitation[:, h, :3]
        moment = base.excitation[:, h, 3:] - np.cross(r, force)
        assert np.allclose(moved.excitation[:, h, :3], force * phase[:, None])
        assert np.allclose(moved.excitation[:, h, 3:], moment * phase[:, None])


def test_wavenumber_solves_the_dispersion_relation():
    w = np.array([0.2, 0.8, 2.0])
    assert np.allclose(wavenumber(w), w**2 / 9.80665)
    k = wavenumber(w, 30.0)
    assert np.allclose(9.80665 * k * np.tanh(30.0 * k), w**2, rtol=1e-12)
    assert np.all(k > w**2 / 9.80665)


def test_mirroring_0_to_180_reproduces_the_computed_far_side(db):
    """The shipped database was solved for 0-345 deg; mirroring its 0-180 deg half must give the others."""
    half = db.heading_rad <= math.pi + 1e-9
    assert is_port_starboard_symmetric(db)
    mirrored_db = db.replace(heading_rad=db.heading_rad[half], excitation=db.excitation[:, half])
    heading, x = full_circle(mirrored_db)
    assert np.allclose(heading, db.heading_rad)
    scale = np.abs(db.excitation).max(axis=(0, 1))
    assert np.all(np.abs(x - db.excitation).max(axis=(0, 1)) <= 1e-4 * scale)
    assert np.array_equal(MIRROR_SIGN, [1, -1, 1, -1, 1, -1])


def test_mirroring_refuses_an_asymmetric_hull():
    a = tiny().added_mass.copy()
    a[:, 2, 1] = a[:, 1, 2] = 1e5  # heave-sway coupling: not port/starboard symmetric
    with pytest.raises(InputError, match="not port/starboard symmetric"):
        full_circle(tiny(added_mass=a))


def test_heading_interpolation_is_periodic_across_zero(db):
    w = db.omega_rad_s[[5, 30]]
    near = interpolate_excitation(db, w, np.radians([359.999, 0.0, 0.001, 360.0]))
    assert np.allclose(near[:, 0], near[:, 1], rtol=0, atol=1e-4 * np.abs(near).max())
    assert np.allclose(near[:, 2], near[:, 1], rtol=0, atol=1e-4 * np.abs(near).max())
    assert np.array_equal(near[:, 3], near[:, 1])
    # no seam: a periodic spline does not depend on where the circle is cut; rotating the same data by one
    # heading step puts 0 deg inside the grid and must give the same values around it
    step = db.heading_rad[1]
    rotated = db.replace(
        heading_rad=np.mod(db.heading_rad + step, 2 * math.pi)[np.r_[-1, 0 : db.n_heading - 1]],
        excitation=db.excitation[:, np.r_[-1, 0 : db.n_heading - 1]],
    )
    mu = np.radians(np.linspace(-10.0, 10.0, 41))
    assert np.allclose(
        interpolate_excitation(db, w, mu),
        interpolate_excitation(rotated, w, mu + step),
        rtol=0,
        atol=1e-9 * np.abs(db.excitation).max(),
    )


def test_interpolation_returns_the_grid_values_at_the_nodes(db):
    x = interpolate_excitation(db, db.omega_rad_s, db.heading_rad)
    assert np.allclose(x, db.excitation, rtol=1e-10, atol=1e-6)
    a, b = interpolate_radiation(db, db.omega_rad_s)
    assert np.allclose(a, db.added_mass) and np.allclose(b, db.radiation_damping)


def test_interpolation_does_not_extrapolate_in_frequency(db):
    with pytest.raises(InputError, match="outside the database's range"):
        interpolate_radiation(db, np.array([0.05]))
    with pytest.raises(InputError, match="outside the database's range"):
        interpolate_excitation(db, np.array([3.0]), np.array([0.0]))


def test_mirrored_interpolation_changes_the_sign_of_sway_and_roll(db):
    half = db.heading_rad <= math.pi + 1e-9
    half_db = db.replace(heading_rad=db.heading_rad[half], excitation=db.excitation[:, half])
    w = np.array([0.5, 0.77])
    mu = np.radians([37.0, 323.0])
    x = interpolate_excitation(half_db, w, mu)
    assert np.allclose(x[:, 1, [SWAY, ROLL]], -x[:, 0, [SWAY, ROLL]])
    assert np.allclose(x[:, 1, 2], x[:, 0, 2])


def test_sparse_headings_are_refused():
    sparse = tiny().replace(heading_rad=np.radians([0.0, 180.0]), excitation=tiny().excitation[:, [0, 2]])
    with pytest.raises(InputError, match="gap of 180.0 deg"):
        full_circle(sparse)
