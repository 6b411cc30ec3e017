"""MCAP files in rosbag2's layout without a ROS graph: the writer read back with the independent mcap and
mcap_ros2 readers, bag info / export / repair, files cut short at any byte, and clear errors for files that
are not MCAP or are damaged."""

from __future__ import annotations

import csv
import json
import struct
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml
from ros_helpers import REPO_ROOT, child_env, ros2msg_schema

from hooksim_core.cli import main as hooksim_main
from hooksim_ros.bag.layout import BagError
from hooksim_ros.bag.reader import open_bag, scan
from hooksim_ros.bag.repair import repair
from hooksim_ros.bag.writer import BagWriter

START_NS = 1_765_680_000_000_000_000  # Dec 2025, on the wall clock
N = 21  # messages per topic, 0.1 s apart: 2.0 s


def _seastate(i: int) -> Any:
    from hooksim_msgs.msg import SeaState

    msg = SeaState()
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(START_NS + i * 100_000_000 - 7, 1_000_000_000)
    msg.header.frame_id = "map"
    msg.significant_wave_height_m = 1.0 + i / 3
    msg.peak_period_s = 8.0 + i / 7
    msg.mean_direction_from_rad = -0.1 * i
    msg.spreading_exponent = 10.0
    msg.jonswap_gamma = 3.3
    msg.source = f"scenario é{i}"
    return msg


def _joints(i: int) -> Any:
    from sensor_msgs.msg import JointState

    msg = JointState()
    msg.name = [f"j{k}" for k in range(i % 3)]  # 0, 1 or 2 joints: columns vary
    msg.position = [k + i / 10 for k in range(i % 3)]
    return msg


def _imu(i: int) -> Any:
    from sensor_msgs.msg import Imu

    msg = Imu()
    msg.orientation_covariance = [i + k / 9 for k in range(9)]
    msg.linear_acceleration.z = -9.81 + i * 1e-3
    return msg


def _image(i: int) -> Any:
    from sensor_msgs.msg import Image

    msg = Image()
    msg.height, msg.width, msg.encoding = 1, 100, "mono8"
    msg.data = bytes((i + k) % 256 for k in range(100))
    return msg


TOPICS = {
    "/sea_state": ("hooksim_msgs/msg/SeaState", _seastate),
    "/sea_state_copy": ("hooksim_msgs/msg/SeaState", _seastate),  # same type: one schema for both
    "/joints": ("sensor_msgs/msg/JointState", _joints),
    "/imu": ("sensor_msgs/msg/Imu", _imu),
    "/camera": ("sensor_msgs/msg/Image", _image),
}


def write_test_bag(path: Path, chunk_size: int = 1 << 20) -> dict[str, list[bytes]]:
    """A bag with N messages on each of TOPICS (0.1 s apart, interleaved); returns the bytes per topic."""
    from rclpy.serialization import serialize_message

    from hooksim_ros.bag.schema import ros2msg_definition

    sent: dict[str, list[bytes]] = {t: [] for t in TOPICS}
    qos = [{"history": "keep_last", "depth": 5, "reliability": "best_effort", "durability": "volatile"}]
    with BagWriter(path, chunk_size=chunk_size) as writer:
        ids = {
            topic: writer.add_topic(topic, type_name, ros2msg_definition(type_name), offered_qos_profiles=qos)
            for topic, (type_name, _) in TOPICS.items()
        }
        for i in range(N):
            for topic, (_, make) in TOPICS.items():
                data = serialize_message(make(i))
                writer.write(ids[topic], data, START_NS + i * 100_000_000)
                sent[topic].append(data)
    return sent


@pytest.fixture(scope="module")
def bag(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, list[bytes]]]:
    path = tmp_path_factory.mktemp("bags") / "test.mcap"
    return path, write_test_bag(path)


def test_written_bag_reads_back_with_mcap_in_rosbag2_layout(bag: tuple[Path, dict[str, list[bytes]]]) -> None:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from rclpy.serialization import deserialize_message

    from hooksim_ros.bag.schema import import_message_class

    path, sent = bag
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        header, summary = reader.get_header(), reader.get_summary()
        assert header.profile == "ros2"
        assert summary is not None and summary.statistics is not None
        assert sorted(s.name for s in summary.schemas.values()) == sorted({t for t, _ in TOPICS.values()})
        for schema in summary.schemas.values():
            assert schema.encoding == "ros2msg" and schema.data.decode() == ros2msg_schema(schema.name)
        assert {c.topic for c in summary.channels.values()} == set(TOPICS)
        for channel in summary.channels.values():
            assert channel.message_encoding == "cdr"
            assert set(channel.metadata) == {"offered_qos_profiles", "topic_type_hash"}
            assert yaml.safe_load(channel.metadata["offered_qos_profiles"])[0]["reliability"] == "best_effort"
        assert {ci.compression for ci in summary.chunk_indexes} == {"zstd"}
        assert summary.statistics.message_count == N * len(TOPICS)
        got: dict[str, list[bytes]] = {t: [] for t in TOPICS}
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            got[channel.topic].append(message.data)
            original = deserialize_message(message.data, import_message_class(schema.name))
            if schema.name.endswith("SeaState"):
                assert (decoded.source, decoded.significant_wave_height_m) == (
                    original.source,
                    original.significant_wave_height_m,
                )
        assert got == sent
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    info = yaml.safe_load(meta["rosbag2"]["serialized_metadata"])
    assert info["version"] == 9 and info["storage_identifier"] == "mcap" and info["ros_distro"] == "jazzy"
    assert info["message_count"] == N * len(TOPICS)
    assert info["duration"]["nanoseconds"] == (N - 1) * 100_000_000
    assert info["starting_time"]["nanoseconds_since_epoch"] == START_NS
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in info["topics_with_message_count"]}
    assert counts == dict.fromkeys(TOPICS, N)
    assert info["relative_file_paths"] == [path.name]


def test_bag_info_json(bag: tuple[Path, dict[str, list[bytes]]], capsys: pytest.CaptureFixture[str]) -> None:
    path, _ = bag
    assert hooksim_main(["bag", "info", str(path), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["complete"] is True and info["message_count"] == N * len(TOPICS)
    assert info["duration_s"] == pytest.approx(2.0)
    assert info["start_ns"] == START_NS and info["ros_distro"] == "jazzy"
    by_topic = {t["topic"]: t for t in info["topics"]}
    assert set(by_topic) == set(TOPICS)
    for topic, (type_name, _) in TOPICS.items():
        assert by_topic[topic]["type"] == type_name
        assert by_topic[topic]["count"] == N
        assert by_topic[topic]["rate_hz"] == pytest.approx(10.0)


def test_bag_info_text_reads_like_ros2_bag_info(
    bag: tuple[Path, dict[str, list[bytes]]], capsys: pytest.CaptureFixture[str]
) -> None:
    path, _ = bag
    assert hooksim_main(["bag", "info", str(path)]) == 0
    text = capsys.readouterr().out
    assert "Duration:          2.000s" in text
    assert f"Messages:          {N * len(TOPICS)}" in text
    assert "Topic: /imu | Type: sensor_msgs/msg/Imu | Count: 21 | Rate: 10.00 Hz" in text


def _read_csv(path: Path) -> list[dict[str, str]]:
    with open(path, newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def test_export_csv_flattens_fields(bag: tuple[Path, dict[str, list[bytes]]], tmp_path: Path) -> None:
    path, _ = bag
    out = tmp_path / "sea.csv"
    assert hooksim_main(["bag", "export", str(path), "--topic", "/sea_state", "--csv", str(out)]) == 0
    rows = _read_csv(out)
    assert len(rows) == N
    for i, row in enumerate(rows):
        msg = _seastate(i)
        assert int(row["log_time_ns"]) == START_NS + i * 100_000_000
        assert int(row["publish_time_ns"]) == START_NS + i * 100_000_000  # written without a publish time
        assert float(row["time_s"]) == pytest.approx(i / 10)
        assert int(row["header.stamp.sec"]) == msg.header.stamp.sec
        assert int(row["header.stamp.nanosec"]) == msg.header.stamp.nanosec
        assert float(row["significant_wave_height_m"]) == msg.significant_wave_height_m  # all digits
        assert float(row["mean_direction_from_rad"]) == msg.mean_direction_from_rad
        assert row["source"] == msg.source

    out = tmp_path / "imu.csv"
    assert hooksim_main(["bag", "export", str(path), "--topic", "/imu", "--csv", str(out)]) == 0
    rows = _read_csv(out)
    assert [float(rows[4][f"orientation_covariance[{k}]"]) for k in range(9)] == [4 + k / 9 for k in range(9)]
    assert float(rows[4]["linear_acceleration.z"]) == -9.81 + 4 * 1e-3

    out = tmp_path / "joints.csv"
    assert hooksim_main(["bag", "export", str(path), "--topic", "/joints", "--csv", str(out)]) == 0
    rows = _read_csv(out)
    assert rows[0]["name[0]"] == "" and rows[1]["name[0]"] == "j0" and rows[2]["name[1]"] == "j1"
    assert float(rows[2]["position[1]"]) == 1 + 2 / 10

    out = tmp_path / "camera.csv"
    assert hooksim_main(["bag", "export", str(path), "--topic", "/camera", "--csv", str(out)]) == 0
    rows = _read_csv(out)
    assert bytes.fromhex(rows[3]["data"]) == bytes(_image(3).data)
    assert (
        hooksim_main(
            ["bag", "export", str(path), "--topic", "/joints", "--csv", str(out), "--max-array", "1"]
        )
        == 0
    )
    assert json.loads(_read_csv(out)[2]["name"]) == ["j0", "j1"]


def test_export_of_an_unknown_topic_names_the_topics(
    bag: tuple[Path, dict[str, list[bytes]]], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path, _ = bag
    assert (
        hooksim_main(["bag", "export", str(path), "--topic", "/nope", "--csv", str(tmp_path / "x.csv")]) == 2
    )
    err = capsys.readouterr().err
    assert "has no topic '/nope'" in err and "/sea_state" in err


def _messages_with_mcap(path: Path) -> list[tuple[str, bytes]]:
    from mcap.reader import make_reader

    with open(path, "rb") as stream:
        return [(c.topic, m.data) for _, c, m in make_reader(stream).iter_messages(log_time_order=False)]


def test_a_file_cut_anywhere_reads_up_to_its_last_complete_chunk_and_repairs(tmp_path: Path) -> None:
    full = tmp_path / "full.mcap"
    write_test_bag(full, chunk_size=1500)  # many small chunks
    data = full.read_bytes()
    in_file_order = _messages_with_mcap(full)
    state, messages = scan(full)
    assert len(list(messages)) == len(in_file_order) and state.complete and state.chunks > 10
    header_end = 8 + 9 + struct.unpack_from("<Q", data, 9)[0]  # magic, then the header record
    cuts = {8, 9, header_end - 1, header_end, header_end + 1, len(data) - 200, len(data) - 1}
    previous = -1
    for cut in sorted(cuts | set(range(header_end, len(data), 397))):
        cut_file = tmp_path / f"cut{cut}.mcap"
        cut_file.write_bytes(data[:cut])
        if cut < header_end:
            with pytest.raises(BagError, match="is not a usable MCAP file: .* cut short"):
                open_bag(cut_file)
            with pytest.raises(BagError, match="nothing to repair"):
                repair(cut_file)
            continue
        bag = open_bag(cut_file)  # strict: a file cut short is not an error
        assert not bag.complete and "cut short" in bag.state.problem
        kept = [(m.channel.topic, m.data) for m in bag.iter_messages()]
        assert len(kept) >= previous or cut > len(data) - 1000  # the summary section holds no message
        previous = len(kept)
        prefix = in_file_order[: bag.message_count]
        assert sorted(kept, key=repr) == sorted(prefix, key=repr)  # exactly the first messages of the file
        result = repair(cut_file)
        assert result["repaired"] and result["messages"] == len(prefix)
        assert _messages_with_mcap(cut_file) == prefix
        assert open_bag(cut_file).complete
    assert previous == len(in_file_order)  # cut in the summary: every message is still there


def test_repair_leaves_a_complete_file_alone_unless_forced(tmp_path: Path) -> None:
    path = tmp_path / "ok.mcap"
    write_test_bag(path)
    before = path.read_bytes()
    assert repair(path)["repaired"] is False and path.read_bytes() == before
    out = tmp_path / "copy.mcap"
    result = repair(path, out, force=True)
    assert result["repaired"] and _messages_with_mcap(out) == _messages_with_mcap(path)


def _damage(path: Path, chunk: int = 0) -> Path:
    """Flip bytes inside the compressed data of a chunk."""
    from mcap.reader import make_reader

    with open(path, "rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None
    start = summary.chunk_indexes[chunk].chunk_start_offset + 100
    data = bytearray(path.read_bytes())
    for k in range(start, start + 20):
        data[k] ^= 0x5A
    bad = path.with_name("damaged.mcap")
    bad.write_bytes(bytes(data))
    return bad


def test_damaged_file_is_a_clear_error_and_repair_salvages_what_comes_before(tmp_path: Path) -> None:
    path = tmp_path / "ok.mcap"
    write_test_bag(path, chunk_size=1500)
    bad = _damage(path, chunk=10)
    with pytest.raises(BagError, match="is corrupt: damaged"):
        open_bag(bad)
    result = repair(bad, tmp_path / "salvaged.mcap")
    salvaged = _messages_with_mcap(tmp_path / "salvaged.mcap")
    assert 0 < result["messages"] == len(salvaged) < len(_messages_with_mcap(path))
    assert salvaged == _messages_with_mcap(path)[: len(salvaged)]


@pytest.mark.parametrize("kind", ["text", "empty", "missing", "folder", "damaged", "magic-only"])
@pytest.mark.parametrize("command", ["info", "export", "replay"])
def test_not_an_mcap_file_gives_a_clear_error(
    kind: str, command: str, bag: tuple[Path, dict[str, list[bytes]]], tmp_path: Path, capsys: Any
) -> None:
    path = tmp_path / f"{kind}.mcap"
    if kind == "text":
        path.write_text("topic,value\n/sea_state,2.5\n")
    elif kind == "empty":
        path.write_bytes(b"")
    elif kind == "folder":
        path.mkdir()
    elif kind == "damaged":
        path = _damage(bag[0])
    elif kind == "magic-only":
        path.write_bytes(
            b"\x89MCAP0\r\n\x01\xff\xff\xff\xff\xff\xff\xff\x7f"
        )  # a header record of absurd length
    argv = {
        "info": ["bag", "info", str(path)],
        "export": ["bag", "export", str(path), "--topic", "/sea_state", "--csv", str(tmp_path / "o.csv")],
        "replay": ["replay", str(path)],
    }[command]
    assert hooksim_main(argv) == 2
    err = capsys.readouterr().err
    expected = {
        "text": "is not an MCAP file (no MCAP magic at its start)",
        "empty": "is not an MCAP file (an empty file)",
        "missing": "no such file",
        "folder": "is a folder, not an MCAP file",
        "damaged": "is corrupt: damaged chunk record",
        "magic-only": "is not a usable MCAP file: the record at byte 8 is cut short",
    }[kind]
    assert err.startswith("hooksim: error: ") and expected in err, err


def test_command_line_prints_no_traceback_for_a_bad_file(tmp_path: Path) -> None:
    bad = tmp_path / "notes.mcap"
    bad.write_text("not a bag")
    result = subprocess.run(
        [sys.executable, "-m", "hooksim_core.cli", "bag", "info", str(bad)],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=REPO_ROOT,
        env=child_env(),
    )
    assert result.returncode == 2
    assert result.stderr.strip() == f"hooksim: error: {bad} is not an MCAP file (no MCAP magic at its start)"
