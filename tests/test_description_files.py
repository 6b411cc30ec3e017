"""The TOML description files: the embedded case study and every validation of the loaders."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.errors import InputError
from hooksim_core.io.toml import (
    LIFT_KEYS,
    VESSEL_KEYS,
    check_lift_fits_vessel,
    load_lift,
    load_vessel,
)
from hooksim_core.model.description import GRAVITY_M_S2, Lift, Vessel

REPO = Path(__file__).resolve().parent.parent
VESSEL_TEXT = resources.files("hooksim_core").joinpath("data", "case_study_vessel.toml").read_text("utf-8")
LIFT_TEXT = resources.files("hooksim_core").joinpath("data", "case_study_lift.toml").read_text("utf-8")


# --------------------------------------------------------------------------------------------------------
# Editing a description file the way a user would
# --------------------------------------------------------------------------------------------------------


def _key_pattern(key: str) -> re.Pattern[str]:
    # a value on one line, or a (possibly multi-line) array
    return re.compile(rf"^{re.escape(key)} = (\[[^\]]*\]|[^\n]*)$", re.MULTILINE)


def set_key(text: str, key: str, value: str) -> str:
    new, n = _key_pattern(key).subn(lambda m: f"{key} = {value}", text)
    assert n == 1, key
    return new


def drop_key(text: str, key: str) -> str:
    new, n = _key_pattern(key).subn("", text)
    assert n == 1, key
    return new


def add_after(text: str, anchor: str, line: str) -> str:
    assert text.count(anchor) == 1, anchor
    return text.replace(anchor, f"{anchor}\n{line}")


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


# --------------------------------------------------------------------------------------------------------
# The case study
# --------------------------------------------------------------------------------------------------------


def test_case_study_vessel_si_values() -> None:
    v = case_study.vessel()
    assert isinstance(v, Vessel)
    assert v.mass_kg == pytest.approx(24.0e6)
    assert v.kg_m == pytest.approx(8.4818)  # KM of the case-study hull - GM (tools/make_case_study_gz.py)
    assert v.roll_inertia_kgm2 == pytest.approx(24.0e6 * (1.05 * 12.36) ** 2, rel=1e-12)
    assert v.product_inertia_xy_kgm2 == 0.0 and v.product_inertia_xz_kgm2 == 0.0
    assert v.gm_m == pytest.approx(2.71)
    assert (v.length_pp_m, v.breadth_m, v.draught_m) == pytest.approx((150.0, 27.5, 9.01))
    critical = 2.0 * math.sqrt(24.0e6 * GRAVITY_M_S2 * 2.71 * v.roll_inertia_kgm2)
    assert v.roll_damping_linear_nms == pytest.approx(0.03 * critical, rel=1e-12)
    assert v.roll_damping_quadratic_nms2 == pytest.approx(4.0e9)
    assert isinstance(v.roll_inertia_kgm2, float)


def test_case_study_natural_frequencies() -> None:
    v, lift = case_study.vessel(), case_study.lift()
    assert math.sqrt(v.mass_kg * GRAVITY_M_S2 * v.gm_m / v.roll_inertia_kgm2) == pytest.approx(
        0.397, abs=1e-3
    )
    assert v.roll_natural_frequency_rad_s == pytest.approx(0.397, abs=1e-3)
    assert lift.pendulum_frequency_rad_s == pytest.approx(0.563, abs=1e-3)


def test_case_study_righting_lever_is_the_hull_curve() -> None:
    from hooksim_core.hydro.hydrostatics import gz_curve

    v = case_study.vessel()
    heel = v.heel_table_rad
    assert heel.shape == v.gz_table_m.shape == (25,)
    np.testing.assert_allclose(np.rad2deg(heel), np.arange(25) * 2.5, atol=1e-12)
    curve = gz_curve(case_study.hull(), v, heel_max_deg=60.0, heel_step_deg=2.5)
    np.testing.assert_allclose(v.gz_table_m, curve.gz_m, atol=0.5e-4 + 1e-12)
    # initial slope of the GZ curve is GM
    assert v.gz_table_m[1] / heel[1] == pytest.approx(v.gm_m, rel=0.01)


def test_case_study_gz_table_is_current() -> None:
    result = subprocess.run(
        [sys.executable, str(REPO / "tools" / "make_case_study_gz.py"), "--check"],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_case_study_lift_si_values() -> None:
    lift = case_study.lift()
    assert isinstance(lift, Lift)
    np.testing.assert_array_equal(lift.crane_tip_ship_m, [-46.0, 1.0, 50.1])
    np.testing.assert_array_equal(lift.crane_foundation_ship_m, [-34.45, 10.18, 3.44])
    assert lift.rope_length_m == 31.0
    assert lift.load_mass_kg == pytest.approx(85.0e3)
    assert lift.tugger_damping_ratio == pytest.approx(0.30)
    check_lift_fits_vessel(lift, case_study.vessel())


def test_loaded_arrays_are_read_only() -> None:
    v, lift = case_study.vessel(), case_study.lift()
    for a in (v.heel_table_rad, v.gz_table_m, lift.crane_tip_ship_m, lift.crane_foundation_ship_m):
        with pytest.raises(ValueError):
            a[0] = 1.0


def test_shipped_files_comment_every_key() -> None:
    for text, keys in ((VESSEL_TEXT, VESSEL_KEYS), (LIFT_TEXT, LIFT_KEYS)):
        lines = text.splitlines()
        comments = "\n".join(line for line in lines if line.startswith("#"))
        for key in keys:
            bare = key.rsplit(".", 1)[-1]
            idx = [i for i, line in enumerate(lines) if line.startswith(f"{bare} = ")]
            if bare in comments:
                continue
            assert idx, key
            j = idx[0] - 1  # a comment right above, or above a group of keys it explains
            while j > 0 and " = " in lines[j] and not lines[j].startswith("#"):
                j -= 1
            assert lines[j].startswith("#"), key


# --------------------------------------------------------------------------------------------------------
# User-written files that are fine
# --------------------------------------------------------------------------------------------------------


def test_user_lift_differing_in_rope_length_loads(tmp_path: Path) -> None:
    path = write(tmp_path, "my_lift.toml", set_key(LIFT_TEXT, "rope_length_m", "25.0"))
    lift, ref = load_lift(path), case_study.lift()
    assert lift.rope_length_m == 25.0
    assert lift.load_mass_kg == ref.load_mass_kg
    np.testing.assert_array_equal(lift.crane_tip_ship_m, ref.crane_tip_ship_m)
    np.testing.assert_array_equal(lift.crane_foundation_ship_m, ref.crane_foundation_ship_m)
    assert lift.tugger_damping_ratio == ref.tugger_damping_ratio
    assert lift.pendulum_frequency_rad_s == pytest.approx(math.sqrt(GRAVITY_M_S2 / 25.0))
    # also as a plain string path
    assert load_lift(str(path)).rope_length_m == 25.0


def test_user_lift_defaults_and_zero_load(tmp_path: Path) -> None:
    text = drop_key(drop_key(LIFT_TEXT, "tugger_damping_fraction_of_critical"), "name")
    text = set_key(text, "load_mass_t", "0")
    lift = load_lift(write(tmp_path, "empty_hook.toml", text))
    assert lift.tugger_damping_ratio == 0.30
    assert lift.load_mass_kg == 0.0
    assert lift.name == "empty_hook"


def test_user_vessel_alternative_inertia_and_damping(tmp_path: Path) -> None:
    text = drop_key(VESSEL_TEXT, "added_roll_radius_factor")
    text = drop_key(text, "radii_of_gyration_m")
    text = add_after(text, "[mass]", "roll_inertia_t_m2 = 4.0e6")
    text = drop_key(text, "linear_fraction_of_critical")
    text = add_after(text, "[roll_damping]", "linear_nms = 1.0e8")
    text = drop_key(text, "product_inertia_xz_t_m2")
    v = load_vessel(write(tmp_path, "alt.toml", text))
    assert v.roll_inertia_kgm2 == pytest.approx(4.0e9)
    assert v.roll_damping_linear_nms == pytest.approx(1.0e8)
    assert v.product_inertia_xz_kgm2 == 0.0


def test_integers_are_accepted_as_numbers(tmp_path: Path) -> None:
    text = set_key(VESSEL_TEXT, "displacement_t", "24000")
    text = set_key(text, "heel_deg", "[0, 10, 20]")
    text = set_key(text, "gz_m", "[0, 0.47, 0.93]")
    v = load_vessel(write(tmp_path, "ints.toml", text))
    assert v.mass_kg == 24.0e6
    np.testing.assert_allclose(np.rad2deg(v.heel_table_rad), [0.0, 10.0, 20.0])


# --------------------------------------------------------------------------------------------------------
# Defects: every one raises InputError naming the file, the key and the allowed range
# --------------------------------------------------------------------------------------------------------

V = VESSEL_TEXT
VESSEL_DEFECTS = [
    ("missing key", drop_key(V, "displacement_t"), ["mass.displacement_t", "missing", "> 0 [t]"]),
    (
        "missing table",
        V.replace("[hydrostatics]", "[hydrostatics_removed]"),
        ["hydrostatics", "did you mean"],
    ),
    (
        "unknown key",
        V.replace("displacement_t =", "displacemnt_t ="),
        ["mass.displacemnt_t", "not a known key", "did you mean mass.displacement_t"],
    ),
    (
        "key in the wrong table",
        add_after(drop_key(V, "gm_m"), "[mass]", "gm_m = 2.71"),
        ["mass.gm_m", "did you mean hydrostatics.gm_m"],
    ),
    ("unknown top-level key", "colour = 'blue'\n" + V, ["colour", "not a known key", "valid keys"]),
    (
        "string where number",
        set_key(V, "gm_m", '"2.71"'),
        ["hydrostatics.gm_m", '"2.71"', "wrong type", "> 0 [m]"],
    ),
    ("bool where number", set_key(V, "draught_m", "true"), ["hydrostatics.draught_m = true", "wrong type"]),
    (
        "table where number",
        V.replace("gm_m = 2.71", "gm_m = { value = 2.71 }"),
        ["hydrostatics.gm_m", "wrong type"],
    ),
    (
        "number where table",
        'format = "hooksim-vessel/1"\nmass = 5\n',
        ["mass = 5", "wrong type", "table"],
    ),
    (
        "list of wrong length",
        set_key(V, "radii_of_gyration_m", "[12.36, 44.02]"),
        ["mass.radii_of_gyration_m = [12.36, 44.02]", "has 2 values", "3 numbers", "> 0 [m]"],
    ),
    (
        "number where list",
        set_key(V, "radii_of_gyration_m", "12.36"),
        ["mass.radii_of_gyration_m = 12.36", "wrong type", "list of 3 numbers"],
    ),
    (
        "string in list",
        set_key(V, "radii_of_gyration_m", '[12.36, "x", 44.34]'),
        ["radii_of_gyration_m[1]", '"x"'],
    ),
    ("nan", set_key(V, "gm_m", "nan"), ["hydrostatics.gm_m = nan", "not a finite number", "> 0 [m]"]),
    (
        "inf",
        set_key(V, "quadratic_nms2", "inf"),
        ["roll_damping.quadratic_nms2 = inf", "finite", "[N m s^2]"],
    ),
    (
        "inf in a list",
        set_key(set_key(V, "heel_deg", "[0.0, 2.5, 5.0]"), "gz_m", "[0.0, 0.118, -inf]"),
        ["righting_lever.gz_m[2] = -inf", "finite", "[m]"],
    ),
    (
        "nan product of inertia",
        set_key(V, "product_inertia_xy_t_m2", "nan"),
        ["mass.product_inertia_xy_t_m2 = nan", "[t m^2]"],
    ),
    (
        "zero displacement",
        set_key(V, "displacement_t", "0.0"),
        ["mass.displacement_t = 0.0", "must be > 0 [t]"],
    ),
    (
        "negative displacement",
        set_key(V, "displacement_t", "-24000.0"),
        ["mass.displacement_t = -24000.0", "out of range", "must be > 0 [t]"],
    ),
    ("zero KG", set_key(V, "kg_m", "0.0"), ["mass.kg_m = 0.0", "must be > 0"]),
    (
        "zero radius",
        set_key(V, "radii_of_gyration_m", "[0.0, 44.02, 44.34]"),
        ["mass.radii_of_gyration_m[0] = 0.0", "must be > 0 [m]"],
    ),
    (
        "negative radius",
        set_key(V, "radii_of_gyration_m", "[12.36, -44.02, 44.34]"),
        ["mass.radii_of_gyration_m[1] = -44.02", "must be > 0 [m]"],
    ),
    (
        "added factor below 1",
        set_key(V, "added_roll_radius_factor", "0.05"),
        ["mass.added_roll_radius_factor = 0.05", "must be >= 1 [-]"],
    ),
    (
        "both roll inertia ways",
        add_after(V, "[mass]", "roll_inertia_t_m2 = 4.0e6"),
        ["mass.added_roll_radius_factor", "mass.roll_inertia_t_m2", "exactly one"],
    ),
    (
        "no roll inertia",
        drop_key(V, "added_roll_radius_factor"),
        ["missing", "mass.added_roll_radius_factor or mass.roll_inertia_t_m2"],
    ),
    (
        "factor without radii",
        drop_key(V, "radii_of_gyration_m"),
        ["missing", "mass.radii_of_gyration_m", "> 0 [m]"],
    ),
    (
        "zero roll inertia",
        add_after(drop_key(V, "added_roll_radius_factor"), "[mass]", "roll_inertia_t_m2 = 0.0"),
        ["mass.roll_inertia_t_m2 = 0.0", "must be > 0 [t m^2]"],
    ),
    ("zero GM", set_key(V, "gm_m", "0.0"), ["hydrostatics.gm_m = 0.0", "must be > 0 [m]"]),
    ("negative GM", set_key(V, "gm_m", "-0.5"), ["hydrostatics.gm_m = -0.5", "must be > 0 [m]"]),
    ("zero length", set_key(V, "length_pp_m", "0.0"), ["hydrostatics.length_pp_m = 0.0", "must be > 0 [m]"]),
    ("negative breadth", set_key(V, "breadth_m", "-27.5"), ["hydrostatics.breadth_m = -27.5", "> 0 [m]"]),
    ("zero draught", set_key(V, "draught_m", "0"), ["hydrostatics.draught_m = 0", "> 0 [m]"]),
    (
        "negative quadratic damping",
        set_key(V, "quadratic_nms2", "-4.0e9"),
        ["roll_damping.quadratic_nms2 = -4000000000.0", "must be >= 0 [N m s^2]"],
    ),
    (
        "negative linear damping fraction",
        set_key(V, "linear_fraction_of_critical", "-0.03"),
        ["roll_damping.linear_fraction_of_critical = -0.03", "must be in [0, 1] [-]"],
    ),
    (
        "linear damping given in percent",
        set_key(V, "linear_fraction_of_critical", "3.0"),
        ["roll_damping.linear_fraction_of_critical = 3.0", "must be in [0, 1] [-]"],
    ),
    (
        "negative linear damping",
        add_after(drop_key(V, "linear_fraction_of_critical"), "[roll_damping]", "linear_nms = -1.0"),
        ["roll_damping.linear_nms = -1.0", "must be >= 0 [N m s]"],
    ),
    (
        "both linear damping ways",
        add_after(V, "[roll_damping]", "linear_nms = 1.0e8"),
        ["roll_damping.linear_fraction_of_critical", "roll_damping.linear_nms", "exactly one"],
    ),
    (
        "missing quadratic damping",
        drop_key(V, "quadratic_nms2"),
        ["roll_damping.quadratic_nms2", ">= 0 [N m s^2]"],
    ),
    (
        "heel not ascending",
        set_key(set_key(V, "heel_deg", "[0.0, 10.0, 5.0]"), "gz_m", "[0.0, 0.4, 0.2]"),
        ["righting_lever.heel_deg", "not strictly ascending", "heel_deg[2] = 5.0", "[deg]"],
    ),
    (
        "heel repeated",
        set_key(set_key(V, "heel_deg", "[0.0, 5.0, 5.0]"), "gz_m", "[0.0, 0.2, 0.2]"),
        ["righting_lever.heel_deg", "not strictly ascending", "[deg]"],
    ),
    (
        "heel not starting at 0",
        set_key(set_key(V, "heel_deg", "[2.5, 5.0, 7.5]"), "gz_m", "[0.0, 0.2, 0.4]"),
        ["righting_lever.heel_deg[0] = 2.5", "must start at 0 [deg]"],
    ),
    (
        "negative heel",
        set_key(set_key(V, "heel_deg", "[-5.0, 0.0, 5.0]"), "gz_m", "[-0.2, 0.0, 0.2]"),
        ["righting_lever.heel_deg[0] = -5.0", "must be in [0, 180] [deg]"],
    ),
    (
        "heel beyond 180",
        set_key(set_key(V, "heel_deg", "[0.0, 90.0, 200.0]"), "gz_m", "[0.0, 1.0, -1.0]"),
        ["righting_lever.heel_deg[2] = 200.0", "must be in [0, 180] [deg]"],
    ),
    (
        "heel and GZ lengths differ",
        set_key(V, "gz_m", "[0.0, 0.118, 0.238]"),
        ["righting_lever.gz_m has 3 values", "righting_lever.heel_deg has 25", "same length"],
    ),
    (
        "fewer than 2 points",
        set_key(set_key(V, "heel_deg", "[0.0]"), "gz_m", "[0.0]"),
        ["righting_lever.heel_deg = [0.0]", "has 1 value", "at least 2 numbers", "[deg]"],
    ),
    (
        "GZ at 0 not 0",
        set_key(set_key(V, "heel_deg", "[0.0, 5.0]"), "gz_m", "[0.1, 0.3]"),
        ["righting_lever.gz_m[0] = 0.1", "must be 0 [m]"],
    ),
    (
        "missing format",
        V.replace('format = "hooksim-vessel/1"', ""),
        ["missing required key format", "hooksim-vessel/1"],
    ),
    (
        "unknown format version",
        V.replace("hooksim-vessel/1", "hooksim-vessel/2"),
        ['format = "hooksim-vessel/2"', "unknown format version", '"hooksim-vessel/1"'],
    ),
    (
        "lift file given as vessel",
        LIFT_TEXT,
        ['format = "hooksim-lift/1"', "is a lift file, not a vessel file", "hooksim-vessel/1"],
    ),
    (
        "not a hooksim format",
        V.replace("hooksim-vessel/1", "capytaine"),
        ['format = "capytaine"', "hooksim-vessel/1"],
    ),
    ("format not a string", V.replace('format = "hooksim-vessel/1"', "format = 1"), ["format = 1", "string"]),
    (
        "TOML syntax error",
        V.replace("gm_m = 2.71", "gm_m = 2.71 m"),
        ["TOML syntax error", f"line {V.splitlines().index('gm_m = 2.71') + 1}"],
    ),
    ("duplicate key", add_after(V, "[hydrostatics]", "gm_m = 3.0"), ["TOML syntax error", "line"]),
]


@pytest.mark.parametrize(("text", "expected"), [pytest.param(t, e, id=d) for d, t, e in VESSEL_DEFECTS])
def test_vessel_defect(tmp_path: Path, text: str, expected: list[str]) -> None:
    path = write(tmp_path, "vessel.toml", text)
    with pytest.raises(InputError) as info:
        load_vessel(path)
    message = str(info.value)
    assert message.startswith(f"{path}: "), message
    for part in expected:
        assert part in message, f"{part!r} not in {message!r}"
    assert "\n" not in message


L = LIFT_TEXT
LIFT_DEFECTS = [
    ("missing key", drop_key(L, "rope_length_m"), ["missing required key rope_length_m", "> 0 [m]"]),
    (
        "unknown key",
        L.replace("rope_length_m =", "rope_lenght_m ="),
        ["rope_lenght_m", "not a known key", "did you mean rope_length_m"],
    ),
    ("unknown table", L + "\n[crane]\nboom_m = 3.0\n", ["[crane] is not a known table"]),
    (
        "string where number",
        set_key(L, "rope_length_m", '"31 m"'),
        ['rope_length_m = "31 m"', "wrong type", "> 0 [m]"],
    ),
    (
        "tip with 2 coordinates",
        set_key(L, "crane_tip_ship_m", "[-46.0, 50.1]"),
        ["crane_tip_ship_m = [-46.0, 50.1]", "has 2 values", "3 numbers", "x fwd, y port, z up"],
    ),
    (
        "tip with 4 coordinates",
        set_key(L, "crane_tip_ship_m", "[-46.0, 1.0, 50.1, 0.0]"),
        ["crane_tip_ship_m", "has 4 values", "3 numbers", "[m]"],
    ),
    (
        "foundation as a string",
        set_key(L, "crane_foundation_ship_m", '"port side"'),
        ['crane_foundation_ship_m = "port side"', "wrong type", "list of 3 numbers"],
    ),
    (
        "nan in foundation",
        set_key(L, "crane_foundation_ship_m", "[-34.45, nan, 3.44]"),
        ["crane_foundation_ship_m[1] = nan", "not a finite number", "[m]"],
    ),
    (
        "inf rope",
        set_key(L, "rope_length_m", "inf"),
        ["rope_length_m = inf", "not a finite number", "> 0 [m]"],
    ),
    ("zero rope", set_key(L, "rope_length_m", "0.0"), ["rope_length_m = 0.0", "must be > 0 [m]"]),
    ("negative load mass", set_key(L, "load_mass_t", "-85.0"), ["load_mass_t = -85.0", "must be >= 0 [t]"]),
    (
        "negative tugger",
        set_key(L, "tugger_damping_fraction_of_critical", "-0.1"),
        ["tugger_damping_fraction_of_critical = -0.1", "must be in [0, 2] [-]"],
    ),
    (
        "tugger above 2",
        set_key(L, "tugger_damping_fraction_of_critical", "30.0"),
        ["tugger_damping_fraction_of_critical = 30.0", "must be in [0, 2] [-]"],
    ),
    ("name not a string", set_key(L, "name", "3"), ["name = 3", "wrong type", "string"]),
    (
        "unknown format version",
        L.replace("hooksim-lift/1", "hooksim-lift/7"),
        ['format = "hooksim-lift/7"', "unknown format version", '"hooksim-lift/1"'],
    ),
    ("vessel file given as lift", V, ["is a vessel file, not a lift file", "hooksim-lift/1"]),
    (
        "TOML syntax error",
        L.replace("rope_length_m = 31.0", "rope_length_m = "),
        ["TOML syntax error", "line"],
    ),
]


@pytest.mark.parametrize(("text", "expected"), [pytest.param(t, e, id=d) for d, t, e in LIFT_DEFECTS])
def test_lift_defect(tmp_path: Path, text: str, expected: list[str]) -> None:
    path = write(tmp_path, "lift.toml", text)
    with pytest.raises(InputError) as info:
        load_lift(path)
    message = str(info.value)
    assert message.startswith(f"{path}: "), message
    for part in expected:
        assert part in message, f"{part!r} not in {message!r}"


def test_negative_rope_message_is_exact(tmp_path: Path) -> None:
    path = write(tmp_path, "lift.toml", set_key(LIFT_TEXT, "rope_length_m", "-3.0"))
    with pytest.raises(InputError) as info:
        load_lift(path)
    assert str(info.value) == f"{path}: rope_length_m = -3.0 is out of range: must be > 0 [m]"


@pytest.mark.parametrize("loader", [load_vessel, load_lift])
def test_file_not_found(tmp_path: Path, loader) -> None:
    path = tmp_path / "nowhere.toml"
    with pytest.raises(InputError, match="nowhere.toml: file not found"):
        loader(path)


@pytest.mark.parametrize("loader", [load_vessel, load_lift])
def test_directory_and_binary_file(tmp_path: Path, loader) -> None:
    with pytest.raises(InputError, match="is a directory"):
        loader(tmp_path)
    path = tmp_path / "binary.toml"
    path.write_bytes(b"\xff\xfe\x00rope")
    with pytest.raises(InputError, match="binary.toml: not a UTF-8 text file"):
        loader(path)


@pytest.mark.parametrize(
    ("key", "z", "expected"),
    [
        (
            "crane_tip_ship_m",
            "[-46.0, 1.0, -10.0]",
            ["crane_tip_ship_m[2] = -10.0", "below the keel", ">= -8.4818 [m]"],
        ),
        (
            "crane_foundation_ship_m",
            "[-34.45, 10.18, -9.0]",
            ["crane_foundation_ship_m[2] = -9.0", "below the keel", "mass.kg_m = 8.4818", ">= -8.4818 [m]"],
        ),
    ],
)
def test_lift_below_the_keel(tmp_path: Path, key: str, z: str, expected: list[str]) -> None:
    path = write(tmp_path, "low_lift.toml", set_key(LIFT_TEXT, key, z))
    lift = load_lift(path)  # fine on its own
    with pytest.raises(InputError) as info:
        check_lift_fits_vessel(lift, case_study.vessel(), path, vessel_source="ship.toml")
    message = str(info.value)
    assert message.startswith(f"{path}: ")
    for part in [*expected, "ship.toml"]:
        assert part in message, f"{part!r} not in {message!r}"


def test_lift_at_the_keel_fits(tmp_path: Path) -> None:
    lift = load_lift(
        write(tmp_path, "keel.toml", set_key(LIFT_TEXT, "crane_foundation_ship_m", "[0.0, 0.0, -8.4818]"))
    )
    check_lift_fits_vessel(lift, case_study.vessel(), "keel.toml")


BAD_VALUES = ['"x"', "true", "[]", "{}", "nan", "-inf", "-1.0", "0", "[1.0, 2.0, 3.0]", '["a", "b", "c"]']


@pytest.mark.parametrize(
    ("text", "key", "loader"),
    [pytest.param(VESSEL_TEXT, k.rsplit(".", 1)[-1], load_vessel, id=f"vessel-{k}") for k in VESSEL_KEYS]
    + [pytest.param(LIFT_TEXT, k, load_lift, id=f"lift-{k}") for k in LIFT_KEYS],
)
def test_any_bad_value_gives_input_error_only(tmp_path: Path, text: str, key: str, loader) -> None:
    """Never a traceback for bad input: every value in every key either loads or raises InputError."""
    if not _key_pattern(key).search(text):
        text = add_after(text, "[mass]" if "inertia" in key else "[roll_damping]", f"{key} = 1.0")
    for value in BAD_VALUES:
        path = write(tmp_path, "sweep.toml", set_key(text, key, value))
        try:
            loader(path)
        except InputError as exc:
            assert str(exc).startswith(f"{path}: ")
