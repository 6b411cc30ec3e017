"""``hooksim estimate``: the sea state over a log of the ship's motions, from a CSV and from a bag.

The logs hold 40 minutes of the coupled simulation (nonlinear roll, the load hanging) with MRU noise in a
known sea: two 20-minute windows, each estimated within a few per cent.  The bag is written with the
project's bag writer and rclpy's serialiser (no DDS), as the simulator publishes: ship/pose, and the latched
lift/config and sea_state/true.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest
from cli_helpers import in_process

from hooksim_core.case_study import load_descriptions
from hooksim_core.model.description import LiftConfig
from hooksim_core.onboard.live import quaternion_zyx
from hooksim_core.onboard.motion_records import MOTION_COLUMNS, MotionRecord, SensorNoise, simulated_motions
from hooksim_core.onboard.wave_estimation import EstimatorSettings
from hooksim_core.waves.headings import ship_yaw_for_encounter_angle
from hooksim_core.waves.sea_state import EarthSeaState

TRUTH = EarthSeaState(2.0, 10.0, math.radians(-135.0), 5.0, 3.3)  # from the South-West (225 deg nautical)
WINDOW = ("--window-s", "1200", "--step-s", "1200", "--quiet")
BAG_START_S = 5000.0  # the simulation clock of the bag's stamps: windows end at 6200 and 7400 s
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def record() -> MotionRecord:
    vessel_data, lift = load_descriptions(None, None)
    yaw = ship_yaw_for_encounter_angle(TRUTH.direction_from_rad, math.radians(60.0))
    model, response = vessel_data.model(lift), vessel_data.linear_response()
    (motions,) = simulated_motions(model, response, TRUTH, yaw, 2400.0, [11], noise=SensorNoise())
    return motions


@pytest.fixture(scope="module")
def csv_file(record: MotionRecord, tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("estimate") / "motions.csv"
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(MOTION_COLUMNS)
        writer.writerows(zip(*(getattr(record, name).tolist() for name in MOTION_COLUMNS), strict=True))
    return path


def _write_bag(
    path: Path, record: MotionRecord | None, lift: LiftConfig | None, truth: bool, truth_schema: str = ""
) -> None:
    """ship/pose at 5 Hz (every other sample of ``record``: quicker to write and read), and the latched
    lift/config and sea_state/true (TRUTH; with ``truth_schema``, encoded with that SeaState definition)
    once at the start."""
    from geometry_msgs.msg import PoseStamped
    from rclpy.serialization import serialize_message

    from hooksim_ros.bag.schema import ros2msg_definition
    from hooksim_ros.bag.writer import BagWriter
    from hooksim_ros.common import s_to_stamp
    from hooksim_ros.conversions import lift_config_msg, sea_state_msg

    ns = 1_000_000_000
    with BagWriter(path) as writer:

        def topic(name: str, type_name: str) -> int:
            return writer.add_topic(name, type_name, ros2msg_definition(type_name))

        if lift is not None:
            channel = topic("/lift/config", "hooksim_msgs/msg/LiftConfig")
            writer.write(channel, serialize_message(lift_config_msg(lift, BAG_START_S, "base_link")), 1)
        if truth and truth_schema:
            from mcap_ros2._dynamic import serialize_dynamic

            name = "hooksim_msgs/msg/SeaState"
            encode = serialize_dynamic(name, truth_schema)[name]
            fields = dict(significant_wave_height_m=TRUTH.hs_m, peak_period_s=TRUTH.tp_s, jonswap_gamma=3.3)
            fields.update(mean_direction_from_rad=TRUTH.direction_from_rad, spreading_exponent=5.0)
            msg = {
                "header": {"stamp": {"sec": int(BAG_START_S), "nanosec": 0}, "frame_id": "world"},
                **fields,
            }
            writer.write(writer.add_topic("/sea_state/true", name, truth_schema), encode(msg), 1)
        elif truth:
            channel = topic("/sea_state/true", "hooksim_msgs/msg/SeaState")
            msg = sea_state_msg(TRUTH, BAG_START_S, "world", "simulator")
            writer.write(channel, serialize_message(msg), 1)
        if record is not None:
            channel = topic("/ship/pose", "geometry_msgs/msg/PoseStamped")
            msg = PoseStamped()
            msg.header.frame_id = "world"
            for t, z, roll, pitch, yaw in zip(
                *(getattr(record, name)[::2].tolist() for name in MOTION_COLUMNS), strict=True
            ):
                stamp_s = BAG_START_S + t
                msg.header.stamp = s_to_stamp(stamp_s)
                msg.pose.position.z = z
                o = msg.pose.orientation
                o.x, o.y, o.z, o.w = quaternion_zyx(roll, pitch, yaw)
                writer.write(channel, serialize_message(msg), int(stamp_s * ns) + 2)


@pytest.fixture(scope="module")
def bag_file(record: MotionRecord, tmp_path_factory: pytest.TempPathFactory) -> Path:
    _, lift = load_descriptions(None, None)
    path = tmp_path_factory.mktemp("estimate") / "sim.mcap"
    _write_bag(path, record, LiftConfig.of(lift), truth=True)
    return path


def _check_estimates(estimates: list[dict], ends_s: list[float]) -> None:
    assert [e["time_s"] for e in estimates] == pytest.approx(ends_s)
    for e in estimates:
        assert e["quality"] == "ok" and e["usable"], e["reason"]
        sea = e["estimate"]
        assert sea["hs_m"] == pytest.approx(TRUTH.hs_m, rel=0.12)
        assert sea["tp_s"] == pytest.approx(TRUTH.tp_s, rel=0.08)
        assert abs((sea["nautical_from_deg"] - 225.0 + 180.0) % 360.0 - 180.0) < 20.0
        assert (sea["direction_from_deg"] + 90.0 + sea["nautical_from_deg"]) % 360.0 == pytest.approx(180.0)
        assert all(value > 0 for value in sea["sigma"].values())


def test_estimates_from_a_csv_of_motions_and_the_plot(
    csv_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plot = tmp_path / "estimates.png"
    code, out, err = in_process(
        capsys, "estimate", "--csv", str(csv_file), *WINDOW, "--json", "--plot", str(plot)
    )
    assert code == 0, err
    result = json.loads(out)
    _check_estimates(result["estimates"], [1200.0, 2400.0])
    assert all(e["truth"] is None and e["error"] is None for e in result["estimates"])
    assert all(e["lift"]["source"] == "default" for e in result["estimates"])
    assert result["model"]["response_kind"] == "database" and result["samples"] == 24000
    assert "a CSV holds no lift" in err
    assert plot.read_bytes().startswith(PNG_MAGIC) and plot.stat().st_size > 50_000


def test_estimates_from_a_bag_with_the_truth_and_the_lift(
    bag_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    plot = tmp_path / "estimates.png"
    code, out, err = in_process(
        capsys, "estimate", "--bag", str(bag_file), *WINDOW, "--json", "--plot", str(plot)
    )
    assert code == 0, err
    estimates = json.loads(out)["estimates"]
    _check_estimates(estimates, [BAG_START_S + 1200.0, BAG_START_S + 2400.0])
    _, lift = load_descriptions(None, None)
    for e in estimates:
        assert e["lift"] == {**LiftConfig.of(lift).to_dict(), "source": "lift/config"}
        assert e["truth"]["hs_m"] == TRUTH.hs_m and e["truth"]["nautical_from_deg"] == pytest.approx(225.0)
        sea, error = e["estimate"], e["error"]
        assert error["hs_percent"] == pytest.approx(100.0 * (sea["hs_m"] / 2.0 - 1.0))
        assert error["tp_percent"] == pytest.approx(100.0 * (sea["tp_s"] / 10.0 - 1.0))
        assert error["direction_deg"] == pytest.approx(sea["direction_from_deg"] + 135.0)
    assert plot.read_bytes().startswith(PNG_MAGIC)

    code, out, err = in_process(capsys, "estimate", "--bag", str(bag_file), "--window-s", "2400", "--quiet")
    assert code == 0, err
    *_, line, overall = out.splitlines()
    assert line.strip().startswith("7400 s  ok") and "| truth Hs 2.00 m Tp 10.0 s from 225 deg N" in line
    assert overall.startswith("1 windows: 1 ok, 0 flagged, 0 without an estimate; against the truth")


def test_windows_run_from_the_first_full_window_to_the_end(
    csv_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from hooksim_core.onboard.estimate_log import window_ends

    ends = window_ends(np.arange(0.0, 2400.0, 0.1), 1200.0, 60.0)
    assert ends[0] == pytest.approx(1200.0) and ends[-1] == pytest.approx(2400.0) and len(ends) == 21
    code, _, err = in_process(capsys, "estimate", "--csv", str(csv_file), "--window-s", "2500")
    assert code == 2 and "a window of 2500 s is longer than the log (2400 s of samples)" in err


OLD_SEA_STATE = """std_msgs/Header header
float64 significant_wave_height_m
float64 peak_period_s
float64 mean_direction_from_rad
float64 spreading_exponent
float64 jonswap_gamma
string source"""  # hooksim_msgs/SeaState before it carried standard deviations and a quality


def test_a_bag_with_the_older_sea_state_schema_reads(record: MotionRecord, tmp_path: Path) -> None:
    """The truth of a bag recorded before SeaState carried uncertainties, decoded from its own schema."""
    from hooksim_ros.bag.motions import read_bag_motions
    from hooksim_ros.bag.schema import ros2msg_definition

    current = ros2msg_definition("hooksim_msgs/msg/SeaState")
    old_schema = OLD_SEA_STATE + current[current.index("\n===") :]  # with the Header and Time sections
    short = MotionRecord(*(getattr(record, name)[:100] for name in MOTION_COLUMNS))
    _write_bag(tmp_path / "old.mcap", short, None, truth=True, truth_schema=old_schema)
    motions = read_bag_motions(tmp_path / "old.mcap")
    (truth,) = motions.truths
    assert (truth.hs_m, truth.tp_s, truth.stamp_s, truth.uncertainty) == (2.0, 10.0, BAG_START_S, None)
    assert len(motions.record) == 50 and motions.lifts == []


def test_windows_without_an_estimate_say_why_and_still_plot(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A log of frozen motions (a sensor that stopped): every window refused with its reason."""
    path, plot = tmp_path / "frozen.csv", tmp_path / "frozen.png"
    t = np.arange(0.0, 2400.0, 0.5)
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(MOTION_COLUMNS)
        writer.writerows((time_s, 0.1, 0.01, 0.0, 1.0) for time_s in t)
    code, out, err = in_process(capsys, "estimate", "--csv", str(path), *WINDOW, "--plot", str(plot))
    assert code == 0, err
    *_, first, second, overall = out.splitlines()
    assert first.split()[:3] == ["1200", "s", "missing"] and "heave_m does not move" in first
    assert second.split()[:3] == ["2400", "s", "missing"]
    assert overall == "2 windows: 0 ok, 0 flagged, 2 without an estimate"
    assert plot.read_bytes().startswith(PNG_MAGIC)


def test_the_lift_of_a_window_is_the_one_in_force_at_its_start() -> None:
    from hooksim_core.onboard.estimate_log import StampedLift, lift_in_force

    a, b = (
        StampedLift(stamp, LiftConfig((0.0, 0.0, 40.0), rope, 1e4))
        for stamp, rope in ((10.0, 20.0), (500.0, 30.0))
    )
    assert lift_in_force([a, b], 0.0, 1200.0) is a  # none before the start: the first inside the window
    assert (
        lift_in_force([a, b], 400.0, 1600.0) is a
    )  # b arrives inside the window: a is in force at its start
    assert lift_in_force([a, b], 500.0, 1700.0) is b
    assert lift_in_force([a, b], -1300.0, -100.0) is None and lift_in_force([], 0.0, 1.0) is None


def test_the_options_default_to_the_estimators_settings(capsys: pytest.CaptureFixture[str]) -> None:
    from hooksim_ros.commands.estimate import ATTITUDE_NOISE_DEG, ESTIMATOR_OPTIONS, HEAVE_NOISE_M

    settings = EstimatorSettings()
    assert {field: default for _, field, _, default, *_ in ESTIMATOR_OPTIONS} == {
        f.name: getattr(settings, f.name)
        for f in fields(settings)
        if f.name in {o[1] for o in ESTIMATOR_OPTIONS}
    }
    assert (HEAVE_NOISE_M, math.radians(ATTITUDE_NOISE_DEG)) == (
        settings.noise.heave_m,
        settings.noise.roll_rad,
    )
    code, out, _ = in_process(capsys, "estimate", "--help")
    assert code == 0 and all(option in out for option, *_ in ESTIMATOR_OPTIONS)


@pytest.fixture(scope="module")
def bad_files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("bad")
    text = folder / "notes.mcap"
    text.write_text("not a bag\n")
    no_pose = folder / "no_pose.mcap"
    _write_bag(no_pose, None, None, truth=True)
    return {"text": text, "no_pose": no_pose, "missing": folder / "missing.mcap"}


BAD = [
    (("--bag", "{missing}"), "missing.mcap: no such file"),
    (("--csv", "{missing}"), "cannot read motions"),
    (("--bag", "{text}"), "is not an MCAP file"),
    (
        ("--bag", "{no_pose}"),
        "has no ship/pose (geometry_msgs/PoseStamped) to estimate from (topics: /sea_state/true)",
    ),
    (("--bag", "{no_pose}", "--window-s", "-1"), "--window-s: must be > 0"),
    (("--bag", "{no_pose}", "--step-s", "nan"), "--step-s: must be finite"),
    (("--bag", "{no_pose}", "--segment-s", "0"), "--segment-s: must be > 0"),
    (("--bag", "{no_pose}", "--overlap", "1"), "--overlap: must be in [0, 0.95]"),
    (("--bag", "{no_pose}", "--heave-noise-m", "-1"), "--heave-noise-m: must be in [0, 1] [m]"),
    (("--bag", "{no_pose}", "--plot-window", "inf"), "--plot-window: must be finite"),
    (
        ("--bag", "{no_pose}", "--min-duration-s", "300"),
        "--min-duration-s 300 s must be at least two --segment-s",
    ),
    (("--bag", "{no_pose}", "--window-s", "500"), "--window-s 500 s is shorter than --min-duration-s 600 s"),
    (("--bag", "{no_pose}", "--csv", "{missing}"), "not allowed with argument"),
]


@pytest.mark.parametrize(("argv", "message"), BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_input_is_one_line_and_exit_code_2(
    argv: tuple[str, ...], message: str, bad_files: dict[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = in_process(capsys, "estimate", *(a.format(**bad_files) for a in argv))
    assert code == 2 and out == ""
    assert err.startswith("hooksim: error: ") and err.count("\n") == 1 and message in err, err
