"""WAMIT readers: a round trip through Capytaine's own exporter, the conventions (conjugate, ULEN, origin),
and malformed files."""

import math
import shutil

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.errors import InputError
from hooksim_core.hydro.database import shift_reference_point, wavenumber
from hooksim_core.io.wamit import (
    motions_at_cg,
    read_wamit,
    read_wamit_1,
    read_wamit_3,
    read_wamit_4,
    read_wamit_hst,
)


@pytest.fixture(scope="module")
def db():
    full = case_study.hydro_database()
    # a few frequencies and headings keep the files small
    return full.replace(
        omega_rad_s=full.omega_rad_s[::8],
        added_mass=full.added_mass[::8],
        radiation_damping=full.radiation_damping[::8],
        excitation=full.excitation[::8][:, ::3],
        heading_rad=full.heading_rad[::3],
    )


def n_rot(*modes):
    return sum(1 for m in modes if m >= 4)


def write_wamit(db, stem, *, ulen=1.0, origin=(0.0, 0.0, 0.0), motions=None):
    """Our own minimal WAMIT writer (WAMIT's definitions: I = force mode, J = motion mode, e^{+i w t})."""
    moved = shift_reference_point(db, np.asarray(origin, dtype=float))
    with open(f"{stem}.1", "w") as f:
        for w, a, b in zip(moved.omega_rad_s, moved.added_mass, moved.radiation_damping, strict=True):
            for i in range(1, 7):
                for j in range(1, 7):
                    norm = moved.rho * ulen ** (3 + n_rot(i, j))
                    f.write(
                        f"{2 * math.pi / w:14.7e} {i:5d} {j:5d} {a[i - 1, j - 1] / norm:14.7e} "
                        f"{b[i - 1, j - 1] / (norm * w):14.7e}\n"
                    )
    rows = [(moved.excitation, 2, "3")]
    if motions is not None:
        rows.append((motions, None, "4"))
    for values, m0, ext in rows:
        with open(f"{stem}.{ext}", "w") as f:
            for iw, w in enumerate(moved.omega_rad_s):
                for ih, mu in enumerate(moved.heading_rad):
                    for i in range(1, 7):
                        if m0 is None:
                            x = np.conj(values[iw, ih, i - 1]) * ulen ** n_rot(i)
                        else:
                            x = np.conj(values[iw, ih, i - 1]) / (
                                moved.rho * moved.g * ulen ** (m0 + n_rot(i))
                            )
                        f.write(
                            f"{2 * math.pi / w:14.7e} {math.degrees(mu):12.6f} {i:5d} {abs(x):14.7e} "
                            f"{math.degrees(np.angle(x)):12.5f} {x.real:14.7e} {x.imag:14.7e}\n"
                        )
    with open(f"{stem}.hst", "w") as f:
        for i in range(1, 7):
            for j in range(1, 7):
                c = moved.hydrostatic_stiffness[i - 1, j - 1] / (
                    moved.rho * moved.g * ulen ** (2 + n_rot(i, j))
                )
                f.write(f"{i:5d} {j:5d} {c:14.7e}\n")
    return moved


def assert_same(back, db, rtol=2e-6):
    assert np.allclose(back.omega_rad_s, db.omega_rad_s, rtol=1e-6, atol=0)
    assert np.allclose(back.heading_rad, db.heading_rad, rtol=0, atol=1e-7)
    for name in ("added_mass", "radiation_damping", "hydrostatic_stiffness", "mass_matrix"):
        a, b = getattr(back, name), getattr(db, name)
        assert np.allclose(a, b, rtol=rtol, atol=rtol * np.abs(b).max()), name
    scale = np.abs(db.excitation).max(axis=(0, 1))
    assert np.all(np.abs(back.excitation - db.excitation).max(axis=(0, 1)) <= rtol * scale)


def test_our_writer_and_reader_agree_with_an_offset_origin_and_ulen(db, tmp_path):
    origin = (2.0, 0.0, 0.31)  # WAMIT's origin on the waterline, 2 m forward of the CG
    write_wamit(db, tmp_path / "ship", ulen=7.5, origin=origin)
    back = read_wamit(tmp_path / "ship", mass_matrix=db.mass_matrix, origin_m=origin, ulen=7.5)
    assert_same(back, db)
    assert np.array_equal(back.reference_point_m, np.zeros(3))


def test_wamit_values_are_the_complex_conjugates(db, tmp_path):
    write_wamit(db, tmp_path / "ship")
    omega, heading, x = read_wamit_3(tmp_path / "ship.3")
    raw = np.loadtxt(tmp_path / "ship.3")
    heave = raw[raw[:, 2] == 3]
    assert np.allclose(x[:, :, 2].ravel(), (heave[:, 5] - 1j * heave[:, 6]) * db.rho * db.g)


def test_round_trip_through_capytaines_wamit_exporter(db, tmp_path):
    pytest.importorskip("capytaine")
    from capytaine.io.wamit import export_to_wamit

    from hooksim_core.io.capytaine import dataset_from_database

    cg = (3.0, 0.0, -0.5)  # CG 3 m forward of Capytaine's origin, 0.5 m below the waterline
    ds = dataset_from_database(db, cg_m=cg)
    export_to_wamit(ds, str(tmp_path / "cpt"), exports=("1", "3", "hst"))
    back = read_wamit(
        tmp_path / "cpt",
        mass_matrix=db.mass_matrix,
        origin_m=(0.0, 0.0, 0.0),  # the rotation centre is the CG
        phase_origin_m=(-cg[0], -cg[1]),  # Capytaine refers phases to its origin
    )
    # Capytaine 3.0 writes the .1 rows as (radiating, influenced), WAMIT's (I = force, J = motion) transposed:
    # at zero speed A and B are symmetric, up to the BEM's discretisation error, so compare symmetric parts
    for name in ("added_mass", "radiation_damping"):
        a, b = getattr(back, name), getattr(db, name)
        sym_a, sym_b = a + np.swapaxes(a, 1, 2), b + np.swapaxes(b, 1, 2)
        assert np.allclose(sym_a, sym_b, rtol=2e-6, atol=2e-6 * np.abs(sym_b).max()), name
        assert np.abs(a - b).max() <= 0.02 * np.abs(b).max()
    back = back.replace(added_mass=db.added_mass, radiation_damping=db.radiation_damping)
    assert_same(back, db)


def test_the_4_file_gives_motions_at_the_cg(db, tmp_path):
    from hooksim_core.hydro.database import frequency_response

    response = frequency_response(db, case_study.vessel(), db.omega_rad_s, db.heading_rad)
    origin = np.array([-4.0, 0.0, 0.31])
    # motions of the origin, phase at the origin: what WAMIT would write with XBODY = 0
    from hooksim_core.hydro.database import rigid_body_transform

    at_origin = np.einsum("ij,wmj->wmi", rigid_body_transform(origin), response.motion)
    k = wavenumber(db.omega_rad_s)
    at_origin = at_origin * np.exp(-1j * k[:, None] * origin[0] * np.cos(db.heading_rad))[:, :, None]
    write_wamit(db, tmp_path / "ship", ulen=3.0, motions=at_origin)
    omega, heading, motion = read_wamit_4(tmp_path / "ship.4", ulen=3.0)
    back = motions_at_cg(omega, heading, motion, origin_m=origin)
    assert np.allclose(back, response.motion, rtol=0, atol=2e-6 * np.abs(response.motion).max())


# --------------------------------------------------------------------------------------------------------
# Malformed files
# --------------------------------------------------------------------------------------------------------


@pytest.fixture()
def files(db, tmp_path):
    write_wamit(db, tmp_path / "ship")
    return tmp_path / "ship"


def edit(path, change):
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(change(lines)))


def read_all(stem, db):
    return read_wamit(stem, mass_matrix=db.mass_matrix)


def test_the_valid_files_read(files, db):
    assert_same(read_all(files, db), db)


@pytest.mark.parametrize(
    ("ext", "change", "message"),
    [
        (".1", lambda ls: ls[:5] + [" ".join(ls[5].split()[:4]) + "\n"] + ls[6:], "line 6: 4 columns at PER"),
        (
            ".1",
            lambda ls: ls[:5] + [" ".join(ls[5].split()[:3]) + "\n"] + ls[6:],
            "line 6: 3 columns, a WAMIT .1 row has 5",
        ),
        (
            ".3",
            lambda ls: ls[:2] + [ls[2].rstrip() + " 1.0\n"] + ls[3:],
            "line 3: 8 columns, a WAMIT .3 row has 7",
        ),
        (
            ".1",
            lambda ls: ls[:7] + [ls[7].replace(ls[7].split()[3], "NaN", 1)] + ls[8:],
            "line 8: column 4 is NaN",
        ),
        (
            ".3",
            lambda ls: ls[:4] + [ls[4].replace(ls[4].split()[5], "abc", 1)] + ls[5:],
            "line 5: column 6 'abc' is not a number",
        ),
        (".1", lambda ls: ls[:-3], "lacks 3 of the 36 (I, J) records"),
        (".3", lambda ls: [ln for k, ln in enumerate(ls) if not (6 <= k < 12)], "lacks heading(s) 45 deg"),
        (".3", lambda ls: ls[:-2], "has modes [1, 2, 3, 4], the others [1, 2, 3, 4, 5, 6]"),
        (".3", lambda ls: ls[: -6 * 8], "ship.1 and ship.3 have different periods"),
        (".1", lambda ls: ls + [ls[3]], "is given twice (also line 4)"),
        (".hst", lambda ls: ["    7     1 1.0\n"] + ls, "line 1: I = 7 is not a rigid-body mode 1-6"),
        (".3", lambda ls: [ls[0].replace(ls[0].split()[4], "10.0", 1)] + ls[1:], "Mod/Pha"),
        (".1", lambda ls: [], "no WAMIT .1 rows (empty file)"),
        (
            ".1",
            lambda ls: [ln for ln in ls if ln.split()[1:3] != ["4", "4"]],
            "no diagonal entry (I, J) = (4, 4) (roll)",
        ),
    ],
)
def test_malformed_files_give_clear_errors(files, db, ext, change, message):
    edit(files.with_name(files.name + ext), change)
    with pytest.raises(InputError) as err:
        read_all(files, db)
    assert message in str(err.value)
    assert str(files) in str(err.value)


def test_a_missing_hst_needs_the_stiffness_given(files, db):
    files.with_name("ship.hst").unlink()
    with pytest.raises(InputError, match="ship.hst: file not found, and no hydrostatic stiffness"):
        read_all(files, db)
    back = read_wamit(files, mass_matrix=db.mass_matrix, hydrostatic_stiffness=db.hydrostatic_stiffness)
    assert np.allclose(back.hydrostatic_stiffness, db.hydrostatic_stiffness)


def test_zero_and_infinite_frequency_rows_are_skipped_and_absent_pairs_are_zero(files, db):
    path = files.with_name("ship.1")
    lines = [ln for ln in path.read_text().splitlines(keepends=True) if ln.split()[1:3] != ["1", "5"]]
    path.write_text("-1.0 1 1 5.0\n0.0 1 1 4.0\n" + "".join(lines))
    omega, a, b = read_wamit_1(path)
    assert omega.size == db.n_omega
    assert np.all(a[:, 0, 4] == 0.0) and np.all(b[:, 0, 4] == 0.0)


def test_period_column_as_frequency(files, db):
    path = files.with_name("ship.1")
    edit(
        path,
        lambda ls: [
            f"{2 * math.pi / float(ln.split()[0]):.9e} " + " ".join(ln.split()[1:]) + "\n" for ln in ls
        ],
    )
    omega, _, _ = read_wamit_1(path, period_column="omega")
    assert np.allclose(omega, db.omega_rad_s, rtol=1e-6)


def test_missing_files(tmp_path, db):
    with pytest.raises(InputError, match="nothing.1: file not found"):
        read_all(tmp_path / "nothing", db)
    with pytest.raises(InputError, match="file not found"):
        read_wamit_hst(tmp_path / "nothing.hst")


def test_capytaine_exporter_output_reads_without_capytaine(db, tmp_path):
    """A copy of files as Capytaine writes them (tab separated, PER = -1 rows first) reads with numpy only."""
    write_wamit(db, tmp_path / "ship")
    text = (tmp_path / "ship.1").read_text().replace(" ", "\t")
    (tmp_path / "tabs.1").write_text("-1.000000e+00\t1\t1\t2.0e4\n" + text)
    shutil.copy(tmp_path / "ship.3", tmp_path / "tabs.3")
    shutil.copy(tmp_path / "ship.hst", tmp_path / "tabs.hst")
    assert_same(read_all(tmp_path / "tabs", db), db)
