"""Recorder and player over real DDS (rclpy nodes on loopback, the hooksim CLI in child processes, real MCAP
files), read back with the independent mcap / mcap_ros2 readers.

- record -> read back: every message equal to what was published, counts, schemas, QoS, type hashes,
  header stamps as publish times;
- record -> replay -> record again: the same messages with the same timing;
- replay --rate 10 takes a tenth of the recorded time; --clock publishes /clock; a type that is not
  installed is skipped with one warning;
- a recorder killed with SIGKILL leaves a file readable up to its last complete chunk; repair completes it;
- sim time from /clock, --all picking up a topic that appears later, and record() in-process.
"""

from __future__ import annotations

import json
import re
import threading
import time
from pathlib import Path
from typing import Any

import pytest
import yaml
from ros_helpers import (
    SHM_DIR,
    fastdds_shm_clean,
    python_child,
    ros2msg_schema,
    ros_node,
    shm_base,
    shm_segments,
    shm_segments_in_use,
)

from hooksim_core.cli import main as hooksim_main

# The MCAP commands of the hooksim CLI without the rest of it (quicker to start; test_mcap_files runs the
# full `hooksim` command line).
HOOKSIM = "import sys\nfrom hooksim_ros.commands.bag import main\nsys.exit(main(sys.argv[1:]))\n"
SEA, POSE, TEXT = "/mcap_test/sea_state", "/mcap_test/pose", "/mcap_test/text"
TYPES = {SEA: "hooksim_msgs/msg/SeaState", POSE: "geometry_msgs/msg/PoseStamped", TEXT: "std_msgs/msg/String"}
N = 25


def _qos(reliable: bool, transient: bool, depth: int = 10) -> Any:
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    return QoSProfile(
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if transient else DurabilityPolicy.VOLATILE,
    )


def _values(msg: Any) -> dict[str, Any]:
    """The fields of a SeaState / PoseStamped / String (rclpy message or mcap_ros2's decoded object)."""

    def flat(value: Any, prefix: str, out: dict[str, Any]) -> None:
        names = value.__slots__ if not hasattr(value, "get_fields_and_field_types") else None
        if names is None:
            names = list(value.get_fields_and_field_types())
        elif not all(isinstance(n, str) for n in names):  # pragma: no cover - defensive
            raise TypeError(value)
        for name in names:
            name = name.lstrip("_")
            item = getattr(value, name)
            if hasattr(item, "__slots__") and not isinstance(item, str | bytes | float | int):
                flat(item, f"{prefix}{name}.", out)
            else:
                out[prefix + name] = item

    out: dict[str, Any] = {}
    flat(msg, "", out)
    return out


def _make(topic: str, i: int) -> Any:
    from geometry_msgs.msg import PoseStamped
    from hooksim_msgs.msg import SeaState
    from std_msgs.msg import String

    if topic == SEA:
        msg = SeaState()
        msg.header.stamp.sec, msg.header.stamp.nanosec = 1_700_000_000 + i, 123_456_789
        msg.header.frame_id = "world"
        msg.significant_wave_height_m = 1.5 + i / 7
        msg.peak_period_s = 9.0 + i / 11
        msg.mean_direction_from_rad = -2.0 + i / 13
        msg.spreading_exponent = 12.5
        msg.jonswap_gamma = 3.3
        msg.source = f"scénario {i}"
        return msg
    if topic == POSE:
        msg = PoseStamped()
        msg.header.stamp.sec, msg.header.stamp.nanosec = 42, 1000 * i + 1
        msg.header.frame_id = "base_link"
        msg.pose.position.x, msg.pose.position.y = i * 0.1, -i / 3
        msg.pose.orientation.z, msg.pose.orientation.w = 0.6, 0.8
        return msg
    return String(data=f"message {i} ✓")


def _read(path: Path) -> tuple[Any, dict[str, list[tuple[Any, Any]]], dict[str, dict[str, str]]]:
    """(summary, {topic: [(message record, decoded)]} in log-time order, {name: metadata}) via mcap."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        summary = reader.get_summary()
        messages: dict[str, list[tuple[Any, Any]]] = {}
        for _, channel, message, decoded in reader.iter_decoded_messages(log_time_order=True):
            messages.setdefault(channel.topic, []).append((message, decoded))
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
    return summary, messages, metadata


def _channel(summary: Any, topic: str) -> Any:
    return next(c for c in summary.channels.values() if c.topic == topic)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """Record N messages on each of three topics (different QoS) published by a node in this process."""
    path = tmp_path_factory.mktemp("record") / "first.mcap"
    qos = {SEA: _qos(True, True, 5), POSE: _qos(False, False), TEXT: _qos(True, False)}
    with ros_node("mcap_test_publisher") as ros:
        pubs = {t: ros.node.create_publisher(type(_make(t, 0)), t, qos[t]) for t in TYPES}
        args = ["record", "--topics", *TYPES, "--out", str(path), "--flush-interval", "0.2"]
        with python_child(HOOKSIM, args, name="recorder") as recorder:
            for topic in TYPES:
                recorder.wait_for_line(
                    rf"recording {re.escape(topic)} \[{re.escape(TYPES[topic])}\]", timeout=30
                )
            assert ros.spin_until(lambda: all(p.get_subscription_count() for p in pubs.values()), 10)
            hashes = {t: str(ros.node.get_publishers_info_by_topic(t)[0].topic_type_hash) for t in TYPES}
            before = time.time_ns()
            for i in range(N):
                for topic, pub in pubs.items():
                    pub.publish(_make(topic, i))
                ros.spin_for(0.02)
            after = time.time_ns()
            ros.spin_for(0.5)
            assert recorder.stop() == 0, recorder.describe()
            output = recorder.output()
    return {"path": path, "hashes": hashes, "window": (before, after), "output": output}


def test_recorded_messages_read_back_with_mcap_equal_what_was_published(recorded: dict[str, Any]) -> None:
    summary, messages, metadata = _read(recorded["path"])
    assert f"wrote {3 * N} messages on 3 topics" in recorded["output"]
    assert sorted(messages) == sorted(TYPES)
    for topic in TYPES:
        got = [_values(decoded) for _, decoded in messages[topic]]
        assert got == [_values(_make(topic, i)) for i in range(N)], topic
    counts = {summary.channels[cid].topic: n for cid, n in summary.statistics.channel_message_counts.items()}
    assert counts == dict.fromkeys(TYPES, N)
    # Schemas: one per type, the full definition, parseable (the decoding above used them).
    assert sorted(s.name for s in summary.schemas.values()) == sorted(TYPES.values())
    for schema in summary.schemas.values():
        assert schema.encoding == "ros2msg" and schema.data.decode() == ros2msg_schema(schema.name)
    # Channels: cdr, the publishers' type hash and offered QoS.
    offered = {
        SEA: ("reliable", "transient_local"),
        POSE: ("best_effort", "volatile"),
        TEXT: ("reliable", "volatile"),
    }
    for topic in TYPES:
        channel = _channel(summary, topic)
        assert channel.message_encoding == "cdr"
        assert channel.metadata["topic_type_hash"] == recorded["hashes"][topic]
        assert recorded["hashes"][topic].startswith("RIHS01_")
        (profile,) = yaml.safe_load(channel.metadata["offered_qos_profiles"])
        assert (profile["reliability"], profile["durability"]) == offered[topic]
        assert profile["deadline"] == {"sec": 9223372036, "nsec": 854775807}  # infinite
    # Times: log time = receive time on the wall clock; publish time = header stamp where there is one.
    before, after = recorded["window"]
    for topic in TYPES:
        log_times = [m.log_time for m, _ in messages[topic]]
        assert before <= log_times[0] and log_times[-1] <= after + 500_000_000
        assert log_times == sorted(log_times)
    for m, decoded in messages[SEA] + messages[POSE]:
        assert m.publish_time == decoded.header.stamp.sec * 1_000_000_000 + decoded.header.stamp.nanosec
    assert all(m.publish_time == m.log_time for m, _ in messages[TEXT])
    # The rosbag2 metadata record.
    info = yaml.safe_load(metadata["rosbag2"]["serialized_metadata"])
    assert info["version"] == 9 and info["message_count"] == 3 * N
    topics = {t["topic_metadata"]["name"]: t for t in info["topics_with_message_count"]}
    assert {t: topics[t]["message_count"] for t in TYPES} == dict.fromkeys(TYPES, N)
    assert topics[SEA]["topic_metadata"]["type_description_hash"] == recorded["hashes"][SEA]


def test_replay_then_record_again_gives_the_same_messages(recorded: dict[str, Any], tmp_path: Path) -> None:
    second = tmp_path / "second.mcap"
    record_args = ["record", "--topics", *TYPES, "--out", str(second), "--flush-interval", "0.2"]
    play_args = ["replay", str(recorded["path"]), "--wait-for-subscribers", "30", "--delay", "0.3", "--json"]
    # Both start at once: the player waits until the recorder has subscribed to each of its topics.
    with python_child(HOOKSIM, record_args, name="recorder") as recorder:
        with python_child(HOOKSIM, play_args, name="player") as player:
            assert player.wait(timeout=60) == 0, player.describe() + recorder.describe()
            played = player.output()
        time.sleep(0.2)
        assert recorder.stop() == 0, recorder.describe()
    summary_json = json.loads(played[played.index("{") :])
    assert summary_json["topics"] == dict.fromkeys(TYPES, N)
    first_summary, first, _ = _read(recorded["path"])
    second_summary, again, _ = _read(second)
    for topic in TYPES:
        assert [m.data for m, _ in again[topic]] == [m.data for m, _ in first[topic]], topic
        if topic != TEXT:  # header stamps; String has none, its publish time is its (new) log time
            assert [m.publish_time for m, _ in again[topic]] == [m.publish_time for m, _ in first[topic]]
        # The same timing: the log times of the second recording are those of the first plus one shift
        # (the median difference), within 0.1 s; one message may come later (DDS sometimes delivers the
        # first sample after a new match late), but by no more than 0.5 s.
        shifts = [b.log_time - a.log_time for (a, _), (b, _) in zip(first[topic], again[topic], strict=True)]
        shift = sorted(shifts)[len(shifts) // 2]
        off = sorted(abs(s - shift) for s in shifts)
        assert off[-2] < 100_000_000 and off[-1] < 500_000_000, (topic, off[-3:])
        # The player offers the recorded QoS again.
        assert (
            yaml.safe_load(_channel(second_summary, topic).metadata["offered_qos_profiles"])[0]["durability"]
            == yaml.safe_load(_channel(first_summary, topic).metadata["offered_qos_profiles"])[0][
                "durability"
            ]
        )


def _synthetic_bag(path: Path, topics: dict[str, tuple[str, list[tuple[int, Any]]]]) -> None:
    """A bag written directly: {topic: (type, [(log time ns, message or raw bytes)])}."""
    from rclpy.serialization import serialize_message

    from hooksim_ros.bag.schema import ros2msg_definition
    from hooksim_ros.bag.writer import BagWriter

    with BagWriter(path) as writer:
        for topic, (type_name, items) in topics.items():
            definition = ros2msg_definition(type_name) if not type_name.startswith("nope_") else "int32 x\n"
            channel = writer.add_topic(topic, type_name, definition)
            for log_ns, msg in items:
                writer.write(channel, msg if isinstance(msg, bytes) else serialize_message(msg), log_ns)


def test_replay_rate_10_takes_a_tenth_of_the_recorded_time(tmp_path: Path) -> None:
    from std_msgs.msg import String

    topic = "/mcap_rate/text"
    path = tmp_path / "three_seconds.mcap"
    t0 = 1_765_000_000 * 10**9
    _synthetic_bag(
        path, {topic: ("std_msgs/msg/String", [(t0 + k * 10**8, String(data=str(k))) for k in range(31)])}
    )
    arrivals: list[tuple[float, str]] = []
    with ros_node("mcap_rate_listener") as ros:
        ros.node.create_subscription(
            String, topic, lambda m: arrivals.append((time.monotonic(), m.data)), 100
        )
        args = [
            "replay",
            str(path),
            "--rate",
            "10",
            "--wait-for-subscribers",
            "20",
            "--delay",
            "0.2",
            "--json",
        ]
        with python_child(HOOKSIM, args, name="player") as player:
            assert ros.spin_until(lambda: len(arrivals) == 31, timeout=30), player.describe()
            assert player.wait(timeout=20) == 0, player.describe()
            result = json.loads(player.output()[player.output().index("{") :])
    assert [data for _, data in arrivals] == [str(k) for k in range(31)]
    # The player's own clock: 3.0 s of bag time in 0.3 s.
    assert result["play_time_s"] == pytest.approx(0.3, abs=0.05)
    # What the subscriber saw: messages 0.1 s apart in the bag arrive 0.01 s apart (the median, so that
    # one late delivery does not decide), and all of them within well under the recorded 3 s.
    gaps = sorted(b[0] - a[0] for a, b in zip(arrivals[:-1], arrivals[1:], strict=True))
    assert 0.007 < gaps[len(gaps) // 2] < 0.014, gaps
    assert arrivals[-1][0] - arrivals[0][0] < 0.45


def test_replay_clock_publishes_clock_and_skips_an_uninstalled_type(tmp_path: Path) -> None:
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import String

    topic = "/mcap_clock/text"
    path = tmp_path / "sim.mcap"
    t0 = 1000 * 10**9  # a simulation clock
    _synthetic_bag(
        path,
        {
            topic: ("std_msgs/msg/String", [(t0 + k * 10**8, String(data=str(k))) for k in range(11)]),
            "/mcap_clock/ghost": (
                "nope_msgs/msg/Ghost",
                [(t0 + k * 10**8, b"\x00\x01\x00\x00\x07\x00\x00\x00") for k in range(3)],
            ),
        },
    )
    clocks: list[int] = []
    texts: list[str] = []
    with ros_node("mcap_clock_listener") as ros:
        ros.node.create_subscription(
            Clock, "/clock", lambda m: clocks.append(m.clock.sec * 10**9 + m.clock.nanosec), 100
        )
        ros.node.create_subscription(String, topic, lambda m: texts.append(m.data), 100)
        args = [
            "replay",
            str(path),
            "--clock",
            "--rate",
            "2",
            "--wait-for-subscribers",
            "20",
            "--delay",
            "0.3",
        ]
        with python_child(HOOKSIM, args, name="player") as player:
            assert ros.spin_until(lambda: len(texts) == 11, timeout=30), player.describe()
            assert player.wait(timeout=20) == 0, player.describe()
            ros.spin_for(0.2)
            output = player.output()
    assert texts == [str(k) for k in range(11)]
    assert len(clocks) >= 15, clocks  # 0.5 s of playing at 40 Hz, plus one before each message
    assert clocks == sorted(clocks) and t0 <= clocks[0] and clocks[-1] == t0 + 10**9
    ghost_lines = [line for line in output.splitlines() if "nope_msgs/msg/Ghost" in line]
    assert len(ghost_lines) == 1 and "not installed" in ghost_lines[0], output


def _stream_read(path: Path) -> list[Any]:
    """Decode the messages of a (possibly cut short) file with mcap's sequential reader, stopping where
    the file stops making sense, as any MCAP tool reading a crashed recording would."""
    from mcap.records import Channel, Message, Schema
    from mcap.stream_reader import StreamReader
    from mcap_ros2.decoder import DecoderFactory

    schemas: dict[int, Any] = {}
    channels: dict[int, Any] = {}
    decoded = []
    factory = DecoderFactory()
    with open(path, "rb") as stream:
        try:
            for record in StreamReader(stream, validate_crcs=True).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Message):
                    channel = channels[record.channel_id]
                    decode = factory.decoder_for(channel.message_encoding, schemas[channel.schema_id])
                    decoded.append(decode(record.data))
        except Exception:  # the end of a file cut short
            pass
    return decoded


def _shm_of(pid: int) -> set[str]:
    """The Fast DDS segments (see ros_helpers.shm_base) process ``pid`` has mapped or open."""
    used: set[str] = set()
    prefix = str(SHM_DIR) + "/"
    for line in Path(f"/proc/{pid}/maps").read_text().splitlines():
        parts = line.split(maxsplit=5)
        if len(parts) == 6 and parts[5].startswith(prefix):
            used.add(shm_base(parts[5][len(prefix) :].removesuffix(" (deleted)")))
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = str(fd.readlink())
        except OSError:
            continue
        if target.startswith(prefix):
            used.add(shm_base(target[len(prefix) :].removesuffix(" (deleted)")))
    return used


def _remove_dead_shm(segments: set[str]) -> None:
    """Remove what a SIGKILLed process leaves in /dev/shm: of ``segments`` (the ones it used), those that
    no live process uses now. ``fastdds shm clean`` leaves a port segment whose lock file went with the
    process (seen with Fast DDS 2.14.5), and conftest would then fail the run."""
    fastdds_shm_clean()
    in_use = shm_segments_in_use()
    for name in shm_segments():
        if shm_base(name) in segments and shm_base(name) not in in_use:
            (SHM_DIR / name).unlink(missing_ok=True)


def test_sigkill_leaves_a_file_readable_up_to_its_last_chunk_and_repair_completes_it(tmp_path: Path) -> None:
    from mcap.reader import make_reader

    path = tmp_path / "killed.mcap"
    sent = [_values(_make(POSE, i)) for i in range(80)]
    with ros_node("mcap_kill_publisher") as ros:
        pub = ros.node.create_publisher(type(_make(POSE, 0)), POSE, _qos(True, False, 100))
        args = ["record", "--topics", POSE, "--out", str(path), "--flush-interval", "0.2"]
        with python_child(HOOKSIM, args, name="recorder") as recorder:
            recorder.wait_for_line(rf"recording {re.escape(POSE)} ", timeout=30)
            assert ros.spin_until(lambda: pub.get_subscription_count() > 0, 10)
            for i in range(40):
                pub.publish(_make(POSE, i))
            deadline = time.monotonic() + 10
            while len(_stream_read(path)) < 40 and time.monotonic() < deadline:
                time.sleep(0.05)
            assert len(_stream_read(path)) == 40, "the first 40 messages never reached the file"
            for i in range(40, 80):
                pub.publish(_make(POSE, i))
            segments = _shm_of(recorder.process.pid)
            recorder.process.kill()  # SIGKILL: no chance to finish the file
            recorder.process.wait(timeout=10)
    _remove_dead_shm(segments)
    readable = [_values(m) for m in _stream_read(path)]
    assert 40 <= len(readable) <= 80
    assert readable == sent[: len(readable)]
    with open(path, "rb") as stream, pytest.raises(Exception):  # noqa: B017 - no footer: mcap cannot seek
        make_reader(stream).get_summary()
    assert hooksim_main(["bag", "repair", str(path)]) == 0
    summary, messages, metadata = _read(path)
    assert summary.statistics.message_count == len(readable)
    assert [_values(d) for _, d in messages[POSE]] == readable
    assert yaml.safe_load(metadata["rosbag2"]["serialized_metadata"])["message_count"] == len(readable)


def test_record_in_process_with_sim_time_and_a_topic_that_appears_later(tmp_path: Path) -> None:
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import String

    from hooksim_ros.bag.recorder import record

    path = tmp_path / "sim.mcap"
    topic = "/mcap_sim/late_text"
    lines: list[str] = []
    result: dict[str, Any] = {}
    stop = threading.Event()

    def run() -> None:
        result.update(
            record(
                path,
                all_topics=True,
                exclude=r"^/(rosout|parameter_events)$",
                stop_event=stop,
                handle_signals=False,
                flush_interval_s=0.2,
                log=lines.append,
            )
        )

    def saw(pattern: str) -> bool:
        return any(re.search(pattern, line) for line in lines)

    thread = threading.Thread(target=run, name="recorder")
    with ros_node("mcap_sim_publisher") as ros:
        clock_pub = ros.node.create_publisher(Clock, "/clock", 10)
        clock = Clock()
        clock.clock.sec = 5
        clock_pub.publish(clock)
        thread.start()
        try:
            assert ros.spin_until(lambda: saw(r"recording /clock "), 20), lines
            text_pub = ros.node.create_publisher(String, topic, 10)  # appears after the recorder started
            assert ros.spin_until(lambda: saw(rf"recording {topic} "), 20), lines
            assert ros.spin_until(lambda: text_pub.get_subscription_count() > 0, 10)
            for k in range(5):
                clock.clock.sec = 5 + k
                clock_pub.publish(clock)
                ros.spin_for(0.1)
                text_pub.publish(String(data=f"at {5 + k} s"))
                ros.spin_for(0.1)
        finally:
            stop.set()
            thread.join(timeout=20)
    assert not thread.is_alive()
    assert result["time_source"] == "sim" and saw("log time is the /clock time")
    _, messages, _ = _read(path)
    assert [(m.log_time, d.data) for m, d in messages[topic]] == [
        ((5 + k) * 10**9, f"at {5 + k} s") for k in range(5)
    ]
    assert {"/clock", topic} <= set(messages) and not {"/rosout", "/parameter_events"} & set(messages)


def test_replay_topics_remap_start_offset_and_loop(tmp_path: Path) -> None:
    from std_msgs.msg import String

    path = tmp_path / "two_topics.mcap"
    t0 = 1_765_000_000 * 10**9
    _synthetic_bag(
        path,
        {
            "/mcap_loop/a": (
                "std_msgs/msg/String",
                [(t0 + k * 10**8, String(data=f"a{k}")) for k in range(10)],
            ),
            "/mcap_loop/b": (
                "std_msgs/msg/String",
                [(t0 + k * 10**8, String(data=f"b{k}")) for k in range(10)],
            ),
        },
    )
    got: list[str] = []
    other: list[str] = []
    with ros_node("mcap_loop_listener") as ros:
        ros.node.create_subscription(String, "/mcap_loop/renamed", lambda m: got.append(m.data), 100)
        ros.node.create_subscription(String, "/mcap_loop/b", lambda m: other.append(m.data), 100)
        args = [
            "replay",
            str(path),
            "--topics",
            "/mcap_loop/a",
            "--remap",
            "/mcap_loop/a:=/mcap_loop/renamed",
        ]
        args += ["--start-offset", "0.5", "--loop", "--rate", "5", "--wait-for-subscribers", "20"]
        with python_child(HOOKSIM, args, name="player") as player:
            assert ros.spin_until(lambda: len(got) >= 12, timeout=30), player.describe()
            assert player.stop() == 0, player.describe()  # SIGINT ends the loop cleanly
    assert got[:12] == [f"a{k}" for k in range(5, 10)] * 2 + ["a5", "a6"]
    assert other == []  # not chosen with --topics
