"""The hooksim-capability/1 table: round trip, interpolation, refusal to extrapolate, malformed files."""

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from hooksim_core.analyses.capability_table import CapabilityTable
from hooksim_core.errors import InputError
from hooksim_core.io.capability_table import read_capability_table, write_capability_table
from hooksim_core.model.description import LiftConfig


def small_table() -> CapabilityTable:
    periods = np.array([7.0, 9.5, 12.0])
    angles = np.radians(np.arange(0.0, 360.0, 90.0))
    limits = np.empty((2, 3, 4))
    for c in range(2):
        for t in range(3):
            limits[c, t] = [3.0 + c, 1.0 + 0.1 * t, 2.5, 1.5]
    limits[1, 2, 3] = math.nan
    notes = np.full(limits.shape, "").tolist()
    notes[1][2][3] = "limit below 0.1 m"
    return CapabilityTable(
        criteria=(("relative", 0.2), ("absolute", 0.2)),
        peak_period_s=periods,
        encounter_angle_rad=angles,
        limiting_hs_m=limits,
        notes=tuple(tuple(tuple(row) for row in c) for c in notes),
        vessel="test vessel",
        lift="test lift",
        lift_config=LiftConfig((-46.0, 1.0, 50.1), 31.0, 85000.0),
        provenance={"command": "test"},
    )


def test_round_trip(tmp_path):
    table = small_table()
    path = tmp_path / "table.json"
    write_capability_table(table, path)
    back = read_capability_table(path)
    assert back.criteria == table.criteria
    assert np.array_equal(back.peak_period_s, table.peak_period_s)
    assert np.allclose(back.encounter_angle_rad, table.encounter_angle_rad)
    assert np.array_equal(np.isnan(back.limiting_hs_m), np.isnan(table.limiting_hs_m))
    assert np.allclose(
        back.limiting_hs_m[~np.isnan(back.limiting_hs_m)], table.limiting_hs_m[~np.isnan(table.limiting_hs_m)]
    )
    assert back.notes[1][2][3] == "limit below 0.1 m"
    assert back.lift_config == table.lift_config
    data = json.loads(path.read_text())
    assert data["format"] == "hooksim-capability/1"
    assert data["lift_config"] == {
        "crane_tip_ship_m": [-46.0, 1.0, 50.1],
        "rope_length_m": 31.0,
        "load_mass_kg": 85000.0,
    }
    # A table without a lift configuration holds for any lift: written as {}, read as None.
    write_capability_table(replace(table, lift_config=None), path)
    assert json.loads(path.read_text())["lift_config"] == {}
    assert read_capability_table(path).lift_config is None


def test_interpolation_in_period_and_periodic_angle():
    table = small_table()
    assert table.hs_limits(7.0, 0.0) == pytest.approx([3.0, 4.0])
    assert table.hs_limits(8.25, math.radians(90.0))[0] == pytest.approx(1.05)
    # Between 270 deg and 360 = 0 deg: wraps round.
    assert table.hs_limits(7.0, math.radians(315.0))[0] == pytest.approx(0.5 * (1.5 + 3.0))
    assert table.hs_limits(7.0, math.radians(-45.0))[0] == pytest.approx(0.5 * (1.5 + 3.0))
    assert math.isnan(table.hs_limits(12.0, math.radians(300.0))[1])  # next to a cell without a limit


def test_no_extrapolation_outside_the_periods():
    table = small_table()
    assert table.hs_limits(6.9, 0.0) is None
    assert table.hs_limits(12.1, 0.0) is None
    assert table.hs_limits(math.nan, 0.0) is None


@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("not json", "invalid JSON"),
        ('{"format": "other/1"}', "expected 'hooksim-capability/1'"),
        ('{"format": "hooksim-capability/1"}', "malformed capability table"),
        (
            '{"format": "hooksim-capability/1", "criteria": [{"name": "relative", "limit_m_s": 0.2}], '
            '"peak_period_s": [9.0, 7.0], "encounter_angle_deg": [0.0], "limiting_hs_m": [[[1.0], [1.0]]]}',
            "strictly ascending",
        ),
        (
            '{"format": "hooksim-capability/1", "criteria": [{"name": "relative", "limit_m_s": 0.2}], '
            '"peak_period_s": [7.0], "encounter_angle_deg": [0.0], "limiting_hs_m": [[[1.0, 2.0]]]}',
            r"expected \(1, 1, 1\)",
        ),
        (
            '{"format": "hooksim-capability/1", "criteria": [{"name": "relative", "limit_m_s": 0.2}], '
            '"peak_period_s": [7.0], "encounter_angle_deg": [0.0], "limiting_hs_m": [[[1.0]]], '
            '"lift_config": {"rope_length_m": 31.0}}',
            "a lift configuration must be",
        ),
    ],
)
def test_malformed_files(tmp_path, content, message):
    path = tmp_path / "bad.json"
    path.write_text(content)
    with pytest.raises(InputError, match=message) as info:
        read_capability_table(path)
    assert str(path) in str(info.value)


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        read_capability_table(tmp_path / "nope.json")
    with pytest.raises(InputError, match="is a directory, not a capability table"):
        read_capability_table(tmp_path)
    binary = tmp_path / "binary.json"
    binary.write_bytes(b"\xff\xfe{}")
    with pytest.raises(InputError, match="binary.json: not a UTF-8 text file"):
        read_capability_table(binary)
