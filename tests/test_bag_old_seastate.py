"""A bag recorded before SeaState had its standard deviations and quality: ``hooksim bag info``, ``export``
and ``repair`` read every SeaState with the schema recorded in it (repair keeps that definition), and
``hooksim bag replay`` delivers the old messages to a subscriber of today's type with the new fields at their
defaults.

The old messages are encoded by mcap_ros2 from the old definition (independent of rclpy and of our writer's
encoding), the repaired file is read back by mcap_ros2, the replay is received by a real rclpy subscriber.
"""

from __future__ import annotations

import csv
import math
import threading
from pathlib import Path
from typing import Any

from ros_helpers import ros_node

from hooksim_core.cli import main as hooksim_main

TYPE = "hooksim_msgs/msg/SeaState"
TOPIC = "/old_bag/sea_state"
# SeaState.msg before the standard deviations and the quality (its fields; comments do not matter).
OLD_FIELDS = """std_msgs/Header header
float64 significant_wave_height_m
float64 peak_period_s
float64 mean_direction_from_rad
float64 spreading_exponent
float64 jonswap_gamma
string source
"""
NEW_FIELDS = (
    "significant_wave_height_sigma_m",
    "peak_period_sigma_s",
    "mean_direction_sigma_rad",
    "spreading_exponent_sigma",
    "jonswap_gamma_sigma",
)
N = 6
T0_NS = 1_765_000_000 * 10**9


def old_definition() -> str:
    from hooksim_ros.bag.schema import ROS2MSG_DELIMITER, ros2msg_definition

    header = ros2msg_definition("std_msgs/msg/Header")
    return f"{OLD_FIELDS}\n{ROS2MSG_DELIMITER}\nMSG: std_msgs/Header\n{header}"


def old_values(k: int) -> dict[str, Any]:
    return {
        "header": {"stamp": {"sec": 1_765_000_000 + k, "nanosec": 0}, "frame_id": "world"},
        "significant_wave_height_m": 1.0 + k / 8,
        "peak_period_s": 8.0 + k / 4,
        "mean_direction_from_rad": -math.pi / 2,
        "spreading_exponent": 10.0,
        "jonswap_gamma": 3.3,
        "source": "wave_radar",
    }


def write_old_bag(path: Path) -> None:
    from mcap_ros2._dynamic import serialize_dynamic

    from hooksim_ros.bag.writer import BagWriter

    encode = serialize_dynamic(TYPE, old_definition())[TYPE]
    with BagWriter(path) as writer:
        channel = writer.add_topic(TOPIC, TYPE, old_definition())
        for k in range(N):
            writer.write(channel, encode(old_values(k)), T0_NS + k * 10**8)


def decoded_with_mcap_ros2(path: Path) -> list[tuple[str, Any]]:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        return [(schema.data.decode(), msg) for schema, _, _, msg in reader.iter_decoded_messages()]


def test_info_export_and_repair_read_every_old_seastate(tmp_path: Path, capsys: Any) -> None:
    from hooksim_ros.bag.schema import same_fields

    path = tmp_path / "old.mcap"
    write_old_bag(path)
    assert hooksim_main(["bag", "info", str(path)]) == 0
    assert f"Topic: {TOPIC} | Type: {TYPE} | Count: {N} " in capsys.readouterr().out

    out_csv = tmp_path / "old.csv"
    assert hooksim_main(["bag", "export", str(path), "--topic", TOPIC, "--csv", str(out_csv)]) == 0
    with open(out_csv, newline="", encoding="utf-8") as stream:
        rows = list(csv.DictReader(stream))
    assert [float(r["significant_wave_height_m"]) for r in rows] == [1.0 + k / 8 for k in range(N)]
    assert not any(name in rows[0] for name in NEW_FIELDS)  # the bag's own definition, not today's

    repaired = tmp_path / "repaired.mcap"
    assert hooksim_main(["bag", "repair", str(path), "--out", str(repaired), "--force"]) == 0
    read = decoded_with_mcap_ros2(repaired)
    assert len(read) == N
    assert all(same_fields(text, old_definition()) for text, _ in read)  # the old definition kept
    assert [msg.peak_period_s for _, msg in read] == [8.0 + k / 4 for k in range(N)]
    assert [msg.source for _, msg in read] == ["wave_radar"] * N


def test_replay_converts_old_seastates_to_the_installed_type(tmp_path: Path) -> None:
    from hooksim_msgs.msg import SeaState

    from hooksim_ros.bag.player import replay

    path = tmp_path / "old.mcap"
    write_old_bag(path)
    received: list[Any] = []
    lines: list[str] = []
    with ros_node("old_bag_listener") as ros:
        ros.node.create_subscription(SeaState, TOPIC, received.append, 100)
        player = threading.Thread(
            target=replay,
            args=(path,),
            kwargs={
                "rate": 10.0,
                "wait_for_subscribers_s": 10.0,
                "delay_s": 0.2,
                "handle_signals": False,
                "log": lines.append,
            },
        )
        player.start()
        try:
            assert ros.spin_until(lambda: len(received) == N, timeout=20), (len(received), lines)
        finally:
            player.join(timeout=20)
    assert any("converted to the installed one" in line and TOPIC in line for line in lines), lines
    for k, msg in enumerate(received):
        old = old_values(k)
        assert msg.header.stamp.sec == old["header"]["stamp"]["sec"] and msg.header.frame_id == "world"
        for name in ("significant_wave_height_m", "peak_period_s", "mean_direction_from_rad", "source"):
            assert getattr(msg, name) == old[name], name
        assert [getattr(msg, name) for name in NEW_FIELDS] == [0.0] * 5
        assert msg.quality == ""
