"""Sea-state scenarios and the wave-radar model (hooksim_core.onboard.sea_state_source), without ROS."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hooksim_core.errors import InputError
from hooksim_core.onboard.sea_state_source import (
    DelayLine,
    RadarModel,
    demo_scenario,
    load_scenario,
    parse_scenario,
    read_scenario,
)
from hooksim_core.waves.sea_state import EarthSeaState


def test_demo_scenario_builds_up_over_two_hours() -> None:
    s = demo_scenario()
    assert s.duration_s == 7200.0
    hs = [s.at(t).hs_m for t in range(0, 7201, 600)]
    assert hs[0] < 1.0 < 2.5 < hs[-1]
    assert all(b >= a for a, b in zip(hs, hs[1:], strict=False))
    assert s.at(-5.0) == s.at(0.0) and s.at(1e6) == s.at(7200.0)
    assert s.at(900.0).hs_m == pytest.approx(1.0)
    assert load_scenario("").name == load_scenario("demo").name == "demo"
    assert np.array_equal(load_scenario("").hs_m, s.hs_m)


def test_scenario_file_and_direction_along_the_shorter_arc(tmp_path) -> None:
    path = tmp_path / "s.csv"
    path.write_text("# comment\ntime_s,hs_m,tp_s,direction_from_enu_deg\n0,1,8,170 # from W\n100,2,9,-170\n")
    s = read_scenario(path)
    mid = s.at(50.0)
    assert mid.hs_m == pytest.approx(1.5) and mid.tp_s == pytest.approx(8.5)
    assert abs(mid.direction_from_rad) == pytest.approx(math.pi)  # through 180, not through 0
    assert mid.spreading_exponent == 10.0 and mid.gamma == 3.3


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("", "empty"),
        ("time_s,hs_m,tp_s\n0,1,8\n", "missing ['direction_from_enu_deg']"),
        ("time_s,hs_m,tp_s,direction_from_enu_deg,wind\n", "unknown ['wind']"),
        ("time_s,hs_m,tp_s,direction_from_enu_deg\n", "no rows"),
        ("time_s,hs_m,tp_s,direction_from_enu_deg\n0,1,8\n", ":2: 3 values"),
        ("time_s,hs_m,tp_s,direction_from_enu_deg\n0,x,8,0\n", ":2: hs_m = 'x' is not a number"),
        ("time_s,hs_m,tp_s,direction_from_enu_deg\n0,nan,8,0\n", "must be finite"),
        ("time_s,hs_m,tp_s,direction_from_enu_deg\n5,1,8,0\n", "time_s = 0"),
        ("time_s,hs_m,tp_s,direction_from_enu_deg\n0,1,8,0\n0,1,8,0\n", "strictly ascending"),
        ("time_s,hs_m,tp_s,direction_from_enu_deg\n0,-1,8,0\n", "hs_m must be >= 0"),
        ("time_s,hs_m,tp_s,direction_from_enu_deg\n0,1,0,0\n", "tp_s must be > 0"),
    ],
)
def test_bad_scenarios_say_what_is_wrong(text: str, words: str) -> None:
    with pytest.raises(InputError, match=None) as info:
        parse_scenario(text, "bad.csv")
    assert words in str(info.value) and "bad.csv" in str(info.value)


def test_missing_file(tmp_path) -> None:
    with pytest.raises(InputError, match="not found"):
        read_scenario("/nonexistent/scenario.csv")
    with pytest.raises(InputError, match="is a directory, not a scenario file"):
        read_scenario(tmp_path)


def test_radar_noise_bias_and_dropouts() -> None:
    true = EarthSeaState(2.0, 9.0, -1.0)
    assert RadarModel().measure(true, np.random.default_rng(0)) == true
    model = RadarModel(hs_noise_fraction=0.05, hs_bias_m=0.1, tp_bias_s=-0.5, dropout_probability=0.25)
    rng = np.random.default_rng(1)
    results = [model.measure(true, rng) for _ in range(4000)]
    kept = [r for r in results if r is not None]
    assert len(kept) / len(results) == pytest.approx(0.75, abs=0.03)
    hs = np.array([r.hs_m for r in kept])
    assert hs.mean() == pytest.approx(2.1, abs=0.01)
    assert hs.std() == pytest.approx(0.1, rel=0.1)
    assert all(r.tp_s == pytest.approx(8.5) for r in kept)
    assert RadarModel(hs_bias_m=-5.0).measure(true, rng).hs_m == 0.0


@pytest.mark.parametrize(
    "bad", [{"hs_noise_fraction": -0.1}, {"tp_bias_s": math.nan}, {"dropout_probability": 1.5}]
)
def test_radar_model_validation(bad) -> None:
    with pytest.raises(InputError, match=next(iter(bad))):
        RadarModel(**bad)


def test_delay_line() -> None:
    line = DelayLine(30.0)
    line.push(0.0, "a")
    line.push(10.0, "b")
    assert line.pop_due(29.0) == []
    assert line.pop_due(35.0) == [(0.0, "a")]
    assert line.pop_due(100.0) == [(10.0, "b")] and len(line) == 0
    assert DelayLine(0.0).pop_due(0.0) == []
    with pytest.raises(InputError):
        DelayLine(-1.0)
