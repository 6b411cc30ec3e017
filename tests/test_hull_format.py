"""The hooksim-offsets/1 hull format: a valid file, each defect with its own message, the vessel's [hull]."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hooksim_core import case_study
from hooksim_core.errors import InputError
from hooksim_core.hydro.hull import make_hull
from hooksim_core.io.offsets import format_offsets, load_hull, parse_offsets
from hooksim_core.io.toml import load_vessel, vessel_hull

REPO = Path(__file__).resolve().parent.parent

BOX = """\
# a box barge 100 m x 20 m x 10 m
hooksim-offsets/1
name box barge
units m
sections symmetric
station 0.0
  0.0 0.0    # keel on the centreline
  10.0 0.0
  10.0 10.0  # deck edge
station 50.0
  0.0 0.0
  10.0 0.0
  10.0 10.0
station 100.0
  0.0 0.0
  10.0 0.0
  10.0 10.0
"""

FULL = """\
hooksim-offsets/1
units mm
sections full
station 0
  -10000 0
  10000 0
  10000 10000
  -10000 10000
  -10000 0
station 100000
  -10000 0
  -10000 10000
  10000 10000
  10000 0
  -10000 0
"""


def write(tmp_path: Path, text: str, name: str = "hull.offsets") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_box_file_loads(tmp_path: Path) -> None:
    hull = load_hull(write(tmp_path, BOX))
    assert hull.name == "box barge"
    assert hull.symmetric
    np.testing.assert_array_equal(hull.x_m, [0.0, 50.0, 100.0])
    np.testing.assert_array_equal(hull.sections_yz_m[1], [[0, 0], [10, 0], [10, 10]])
    # closed counter-clockwise polygon: starboard deck edge, down, keel, port side up, back across the deck
    np.testing.assert_array_equal(
        hull.polygons_yz_m[0], [[-10, 10], [-10, 0], [0, 0], [10, 0], [10, 10], [-10, 10]]
    )
    np.testing.assert_array_equal(hull.deck_edges_yz_m[0], [[-10, 10], [10, 10]])
    assert (hull.length_m, hull.depth_m, hull.max_breadth_m) == (100.0, 10.0, 20.0)
    with pytest.raises(ValueError):
        hull.x_m[0] = 1.0


def test_full_sections_in_mm_either_orientation(tmp_path: Path) -> None:
    hull = load_hull(write(tmp_path, FULL))
    box = load_hull(write(tmp_path, BOX, "box.offsets"))
    assert not hull.symmetric
    np.testing.assert_array_equal(hull.x_m, [0.0, 100.0])
    for poly in hull.polygons_yz_m:  # both counter-clockwise after loading
        y, z = poly[:, 0], poly[:, 1]
        assert 0.5 * np.sum(y[:-1] * z[1:] - y[1:] * z[:-1]) == pytest.approx(200.0)
    np.testing.assert_array_equal(hull.deck_edges_yz_m[0], box.deck_edges_yz_m[0])


def test_format_round_trip(tmp_path: Path) -> None:
    hull = load_hull(write(tmp_path, BOX))
    again = parse_offsets(format_offsets(hull, header_comment="round trip"), "again")
    np.testing.assert_array_equal(again.x_m, hull.x_m)
    np.testing.assert_array_equal(again.polygons_yz_m, hull.polygons_yz_m)


def test_the_case_study_hull_is_the_vessels_hull() -> None:
    embedded = case_study.hull()
    from_vessel = vessel_hull(case_study.vessel())
    assert embedded.source == "hooksim_core/data/case_study_hull.offsets"
    np.testing.assert_array_equal(embedded.polygons_yz_m, from_vessel.polygons_yz_m)
    assert embedded.n_stations == 41 and embedded.symmetric


def _replace(text: str, old: str, new: str, count: int = 1) -> str:
    assert old in text, old
    return text.replace(old, new, count)


B = BOX
DEFECTS = [
    ("empty file", "# nothing\n\n", ["empty file", "hooksim-offsets/1"]),
    (
        "no header",
        B.replace("hooksim-offsets/1\n", ""),
        ["line 2", "expected the header line", "'name box barge'"],
    ),
    (
        "unknown version",
        _replace(B, "hooksim-offsets/1", "hooksim-offsets/2"),
        ["line 2", "unknown format version"],
    ),
    ("unknown units", _replace(B, "units m", "units ft"), ["line 4", "unknown units 'ft'", "'m', 'mm'"]),
    ("missing units", _replace(B, "units m\n", ""), ["line 5", "'station' before the 'units' line"]),
    ("unknown section kind", _replace(B, "sections symmetric", "sections half"), ["line 5", "'half'"]),
    ("missing sections line", _replace(B, "sections symmetric\n", ""), ["'sections' line"]),
    ("unknown keyword", _replace(B, "name box barge", "frames 3"), ["line 3", "unknown keyword 'frames'"]),
    ("three columns", _replace(B, "  10.0 0.0\n", "  10.0 0.0 1.0\n"), ["line 8", "3 columns", "expected 2"]),
    ("one column", _replace(B, "  10.0 0.0\n", "  10.0\n"), ["line 8", "1 column", "expected 2"]),
    (
        "not a number",
        _replace(B, "  10.0 10.0  # deck edge", "  10.0 ten"),
        ["line 9", "'ten' is not a number"],
    ),
    (
        "nan",
        _replace(B, "  10.0 10.0  # deck edge", "  nan 10.0"),
        ["line 9", "'nan' is not a finite number"],
    ),
    ("inf station", _replace(B, "station 50.0", "station inf"), ["line 10", "'inf' is not a finite number"]),
    ("row before station", _replace(B, "station 0.0\n", ""), ["line 6", "before the first 'station'"]),
    (
        "stations not ascending",
        _replace(B, "station 100.0", "station 40.0"),
        ["line 14", "station 40.0 does not follow station 50.0 (line 10)", "strictly ascending"],
    ),
    ("repeated station", _replace(B, "station 100.0", "station 50.0"), ["line 14", "does not follow"]),
    (
        "too few stations",
        B[: B.index("station 50.0")],
        ["1 station", "at least 2 'station' blocks"],
    ),
    (
        "too few points",
        _replace(B, "station 50.0\n  0.0 0.0\n  10.0 0.0\n  10.0 10.0\n", "station 50.0\n  0.0 0.0\n"),
        ["line 11", "station 50.0 has 1 point", "at least 2 points"],
    ),
    (
        "station without points",
        _replace(B, "station 50.0\n  0.0 0.0\n  10.0 0.0\n  10.0 10.0\n", "station 50.0\n"),
        ["line 10", "station 50.0 has 0 points"],
    ),
    (
        "not on the centreline",
        _replace(B, "station 50.0\n  0.0 0.0", "station 50.0\n  0.5 0.0"),
        ["line 11", "station 50.0 does not start on the centreline", "y = 0.5"],
    ),
    (
        "negative half-breadth",
        _replace(B, "station 50.0\n  0.0 0.0\n  10.0 0.0", "station 50.0\n  0.0 0.0\n  -10.0 0.0"),
        ["line 12", "half-breadth y = -10.0 is negative", "sections full"],
    ),
    (
        "self-intersecting half section",
        _replace(
            B,
            "station 50.0\n  0.0 0.0\n  10.0 0.0\n  10.0 10.0",
            "station 50.0\n  0.0 0.0\n  10.0 5.0\n  10.0 0.0\n  5.0 4.0\n  8.0 10.0",
        ),
        ["station 50.0 crosses itself", "(line 11) to (line 12)"],
    ),
    (
        "half section folding back",
        _replace(B, "station 50.0\n  0.0 0.0\n  10.0 0.0", "station 50.0\n  0.0 0.0\n  10.0 0.0\n  5.0 0.0"),
        ["station 50.0 crosses itself"],
    ),
    (
        "half section through the deck",
        _replace(
            B,
            "station 50.0\n  0.0 0.0\n  10.0 0.0\n  10.0 10.0",
            "station 50.0\n  0.0 0.0\n  10.0 0.0\n  5.0 12.0\n  9.0 8.0",
        ),
        ["station 50.0 crosses itself", "the deck line"],
    ),
    (
        "full section not closed",
        _replace(FULL, "  -10000 10000\n  -10000 0\n", "  -10000 10000\n  -10000 1000\n"),
        ["line 9", "station 0.0 is not closed", "(-10000.0, 1000.0) is 1000 mm from its first"],
    ),
    (
        "full section crossing itself",
        _replace(FULL, "  10000 10000\n  -10000 10000", "  -10000 10000\n  10000 10000"),
        ["station 0.0 crosses itself", "simple closed contour"],
    ),
    (
        "full section too few points",
        FULL.replace(
            "station 0\n  -10000 0\n  10000 0\n  10000 10000\n  -10000 10000\n",
            "station 0\n  -10000 0\n  10000 0\n",
        ),
        ["has 3 points", "at least 4 points"],
    ),
]


@pytest.mark.parametrize(("text", "expected"), [pytest.param(t, e, id=d) for d, t, e in DEFECTS])
def test_defect_has_its_own_message(tmp_path: Path, text: str, expected: list[str]) -> None:
    path = write(tmp_path, text)
    with pytest.raises(InputError) as info:
        load_hull(path)
    message = str(info.value)
    assert message.startswith(f"{path}: "), message
    for part in expected:
        assert part in message, f"{part!r} not in {message!r}"
    assert "\n" not in message


def test_defect_messages_are_distinct(tmp_path: Path) -> None:
    messages = set()
    for _, text, _ in DEFECTS:
        with pytest.raises(InputError) as info:
            load_hull(write(tmp_path, text))
        messages.add(str(info.value).split(": ", 1)[1])
    assert len(messages) == len(DEFECTS)


def test_file_problems(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="nowhere.offsets: file not found"):
        load_hull(tmp_path / "nowhere.offsets")
    with pytest.raises(InputError, match="is a directory"):
        load_hull(tmp_path)
    path = tmp_path / "binary.offsets"
    path.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(InputError, match="not a UTF-8 text file"):
        load_hull(path)


def test_make_hull_validates_like_the_loader() -> None:
    box = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]]
    with pytest.raises(InputError, match="station 1 at x = 0.0 does not follow station 0"):
        make_hull([0.0, 0.0], [box, box])
    with pytest.raises(InputError, match="station 1 .* does not start on the centreline"):
        make_hull([0.0, 1.0], [box, [[1.0, 0.0], [10.0, 0.0]]])
    with pytest.raises(InputError, match="2 columns"):
        make_hull([0.0, 1.0], [box, [[0.0, 0.0, 1.0]]])
    with pytest.raises(InputError, match="at least 2 stations"):
        make_hull([0.0], [box])


# ------------------------------------------------------------------------------------------- vessel [hull]


def vessel_text(offsets_line: str) -> str:
    text = (REPO / "hooksim_core" / "data" / "case_study_vessel.toml").read_text(encoding="utf-8")
    old = 'offsets_file = "case_study_hull.offsets"'
    assert old in text
    return text.replace(old, offsets_line)


def test_vessel_hull_path_is_relative_to_the_vessel_file(tmp_path: Path) -> None:
    (tmp_path / "hulls").mkdir()
    write(tmp_path / "hulls", BOX, "barge.offsets")
    path = write(tmp_path, vessel_text('offsets_file = "hulls/barge.offsets"'), "ship.toml")
    vessel = load_vessel(path)
    assert vessel.kg_m == case_study.vessel().kg_m
    assert vessel.hull_file == tmp_path / "hulls" / "barge.offsets"
    assert vessel_hull(vessel).name == "box barge"


def test_vessel_hull_file_missing(tmp_path: Path) -> None:
    path = write(tmp_path, vessel_text('offsets_file = "lost.offsets"'), "ship.toml")
    vessel = load_vessel(path)  # a simulation does not need the hull
    with pytest.raises(InputError) as info:
        vessel_hull(vessel)
    message = str(info.value)
    assert message.startswith(
        f"{tmp_path / 'lost.offsets'}: file not found: the hull.offsets_file of vessel "
    )
    assert "relative to the vessel file" in message


def test_vessel_without_hull(tmp_path: Path) -> None:
    text = vessel_text("").replace("[hull]", "")
    path = write(tmp_path, text, "ship.toml")
    vessel = load_vessel(path)
    assert vessel.hull_file is None and vessel_hull(vessel) is None


@pytest.mark.parametrize(
    ("line", "expected"),
    [
        ("offsets_file = 3", ["hull.offsets_file = 3", "wrong type", "string"]),
        ('offsets_file = ""', ['hull.offsets_file = ""', "empty"]),
        ('offset_file = "x.offsets"', ["hull.offset_file", "did you mean hull.offsets_file"]),
    ],
)
def test_vessel_hull_key_is_validated_on_load(tmp_path: Path, line: str, expected: list[str]) -> None:
    path = write(tmp_path, vessel_text(line), "ship.toml")
    with pytest.raises(InputError) as info:
        load_vessel(path)
    for part in expected:
        assert part in str(info.value)


def test_vessel_hull_with_a_bad_offsets_file_names_the_offsets_file(tmp_path: Path) -> None:
    write(tmp_path, _replace(BOX, "units m", "units yards"), "bad.offsets")
    path = write(tmp_path, vessel_text('offsets_file = "bad.offsets"'), "ship.toml")
    with pytest.raises(InputError, match=r"bad.offsets: line 4: unknown units 'yards'"):
        vessel_hull(load_vessel(path))
