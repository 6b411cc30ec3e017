"""hooksim_msgs/msg/SeaState: built into the venv, carried over real DDS between processes, and encoded so
that an independent CDR decoder (mcap_ros2, as used for MCAP bags) reads the same values."""

from __future__ import annotations

import json
import math
from typing import Any

import pytest
from ros_helpers import SHARE_DIR, python_child, ros2msg_dependencies, ros2msg_schema, ros_node, run_python

TYPE_NAME = "hooksim_msgs/msg/SeaState"
TOPIC = "/hooksim_test/sea_state"

# Values chosen to be distinct and not exactly representable in fewer bits, so a swapped or truncated field
# shows. Waves from the south-west: -3/4 pi in ENU.
TYPICAL: dict[str, Any] = {
    "sec": 1_765_680_000,
    "nanosec": 123_456_789,
    "frame_id": "map",
    "significant_wave_height_m": 2.75,
    "peak_period_s": 9.1,
    "mean_direction_from_rad": -0.75 * math.pi,
    "spreading_exponent": 12.5,
    "jonswap_gamma": 3.3,
    "source": "motions",
    "significant_wave_height_sigma_m": 0.125,
    "peak_period_sigma_s": 0.4,
    "mean_direction_sigma_rad": 0.1,
    "spreading_exponent_sigma": 3.7,
    "jonswap_gamma_sigma": 0.9,
    "quality": "misfit",
}
# Edges: calm sea, long-crested (large s), Pierson-Moskowitz, negative time, empty and non-ASCII strings.
EDGE: dict[str, Any] = {
    "sec": -2_147_483_648,
    "nanosec": 999_999_999,
    "frame_id": "",
    "significant_wave_height_m": 0.0,
    "peak_period_s": 1e-3,
    "mean_direction_from_rad": math.pi - 1e-12,
    "spreading_exponent": 1000.0,
    "jonswap_gamma": 1.0,
    "source": "scénario Nordsee",
    "significant_wave_height_sigma_m": 0.0,
    "peak_period_sigma_s": 0.0,
    "mean_direction_sigma_rad": 0.0,
    "spreading_exponent_sigma": 0.0,
    "jonswap_gamma_sigma": 0.0,
    "quality": "",
}
FLOAT_FIELDS = (
    "significant_wave_height_m",
    "peak_period_s",
    "mean_direction_from_rad",
    "spreading_exponent",
    "jonswap_gamma",
    "significant_wave_height_sigma_m",
    "peak_period_sigma_s",
    "mean_direction_sigma_rad",
    "spreading_exponent_sigma",
    "jonswap_gamma_sigma",
)


def make_msg(values: dict[str, Any]) -> Any:
    from hooksim_msgs.msg import SeaState

    msg = SeaState()
    msg.header.stamp.sec = values["sec"]
    msg.header.stamp.nanosec = values["nanosec"]
    msg.header.frame_id = values["frame_id"]
    for name in FLOAT_FIELDS:
        setattr(msg, name, values[name])
    msg.source, msg.quality = values["source"], values["quality"]
    return msg


def as_values(msg: Any) -> dict[str, Any]:
    """The fields of a SeaState (rclpy message or mcap_ros2's decoded namespace) as a flat dict."""
    out = {
        "sec": msg.header.stamp.sec,
        "nanosec": msg.header.stamp.nanosec,
        "frame_id": msg.header.frame_id,
        "source": msg.source,
        "quality": msg.quality,
    }
    out.update({name: getattr(msg, name) for name in FLOAT_FIELDS})
    return out


def test_installed_definition_has_the_documented_fields() -> None:
    from hooksim_msgs.msg import SeaState

    assert SeaState.get_fields_and_field_types() == {
        "header": "std_msgs/Header",
        "significant_wave_height_m": "double",
        "peak_period_s": "double",
        "mean_direction_from_rad": "double",
        "spreading_exponent": "double",
        "jonswap_gamma": "double",
        "source": "string",
        "significant_wave_height_sigma_m": "double",
        "peak_period_sigma_s": "double",
        "mean_direction_sigma_rad": "double",
        "spreading_exponent_sigma": "double",
        "jonswap_gamma_sigma": "double",
        "quality": "string",
    }
    assert (SHARE_DIR / "hooksim_msgs" / "msg" / "SeaState.msg").is_file()


# A publisher in another process: waits for a subscriber, publishes every 50 ms while one is matched, and
# exits by itself (code 0) once the subscriber has gone, or with code 3 after 20 s.
PUBLISHER = r"""
import json, os, sys, time
import rclpy
from hooksim_msgs.msg import SeaState

values = json.loads(sys.argv[1])
print("CHILD domain=%s bootstrap=%s" % (os.environ.get("ROS_DOMAIN_ID"),
      os.environ.get("_ROS_WHEELS_BOOTSTRAP_COMPLETE")), flush=True)
rclpy.init()
node = rclpy.create_node("seastate_test_publisher")
pub = node.create_publisher(SeaState, sys.argv[2], 10)
msg = SeaState()
msg.header.stamp.sec = values["sec"]
msg.header.stamp.nanosec = values["nanosec"]
msg.header.frame_id = values["frame_id"]
for name in ("significant_wave_height_m", "peak_period_s", "mean_direction_from_rad",
             "spreading_exponent", "jonswap_gamma", "significant_wave_height_sigma_m", "peak_period_sigma_s",
             "mean_direction_sigma_rad", "spreading_exponent_sigma", "jonswap_gamma_sigma"):
    setattr(msg, name, values[name])
msg.source, msg.quality = values["source"], values["quality"]
print("READY", flush=True)
code, matched, deadline = 3, False, time.monotonic() + 20.0
try:
    while time.monotonic() < deadline:
        if pub.get_subscription_count() > 0:
            if not matched:
                print("MATCHED", flush=True)
            matched = True
            pub.publish(msg)
        elif matched:
            code = 0
            break
        time.sleep(0.05)
finally:
    node.destroy_node()
    rclpy.try_shutdown()
print("DONE code=%d" % code, flush=True)
sys.exit(code)
"""


def test_child_python_inherits_a_working_ros_environment() -> None:
    """A child of the venv's Python inherits _ROS_WHEELS_BOOTSTRAP_COMPLETE=1 and LD_LIBRARY_PATH from the
    start-up hook; both are right for the same venv, so rclpy and our messages load without a re-exec."""
    import os

    result = run_python(
        "import os, rclpy, hooksim_msgs.msg; "
        "print(os.environ['ROS_DOMAIN_ID'], os.environ.get('_ROS_WHEELS_BOOTSTRAP_COMPLETE'))",
        timeout=30,
    )
    assert result.stdout.split() == [os.environ["ROS_DOMAIN_ID"], "1"]


def test_seastate_from_another_process_arrives_unchanged() -> None:
    received: list[Any] = []
    with ros_node("seastate_test_subscriber") as ros:
        sub = ros.node.create_subscription(make_msg(TYPICAL).__class__, TOPIC, received.append, 10)
        with python_child(PUBLISHER, [json.dumps(TYPICAL), TOPIC], name="publisher") as child:
            child.wait_for_line(r"^READY$", timeout=20)
            assert ros.spin_until(lambda: bool(received), timeout=10), (
                f"no SeaState within 10 s of the publisher starting\n{child.describe()}"
            )
            # Unsubscribe; the publisher sees that and exits by itself, cleanly.
            ros.node.destroy_subscription(sub)
            assert child.wait(timeout=10) == 0, child.describe()
            assert f"CHILD domain={ros.context.get_domain_id()} bootstrap=1" in child.output()
    assert as_values(received[0]) == TYPICAL
    assert received[0] == make_msg(TYPICAL)


@pytest.mark.parametrize("values", [TYPICAL, EDGE], ids=["typical", "edge"])
def test_seastate_serialization_round_trip(values: dict[str, Any]) -> None:
    from hooksim_msgs.msg import SeaState
    from rclpy.serialization import deserialize_message, serialize_message

    data = serialize_message(make_msg(values))
    assert data[:4] == b"\x00\x01\x00\x00"  # CDR, little-endian encapsulation header
    back = deserialize_message(data, SeaState)
    assert as_values(back) == values
    assert back == make_msg(values)


def test_schema_text_follows_the_rosbag2_layout() -> None:
    assert ros2msg_dependencies(TYPE_NAME) == ["std_msgs/Header", "builtin_interfaces/Time"]
    schema = ros2msg_schema(TYPE_NAME)
    own = (SHARE_DIR / "hooksim_msgs" / "msg" / "SeaState.msg").read_text(encoding="utf-8")
    assert schema.startswith(own + "\n")
    sections = schema.split("\n" + "=" * 80 + "\n")
    assert [s.splitlines()[0] for s in sections[1:]] == [
        "MSG: std_msgs/Header",
        "MSG: builtin_interfaces/Time",
    ]


@pytest.mark.parametrize("values", [TYPICAL, EDGE], ids=["typical", "edge"])
def test_seastate_bytes_decode_with_mcap_ros2(values: dict[str, Any]) -> None:
    """The CDR bytes from rclpy decode with mcap_ros2's own decoder, built from the installed .msg text."""
    from mcap.records import Schema
    from mcap_ros2.decoder import DecoderFactory
    from rclpy.serialization import serialize_message

    data = serialize_message(make_msg(values))
    schema = Schema(id=1, name=TYPE_NAME, encoding="ros2msg", data=ros2msg_schema(TYPE_NAME).encode())
    decode = DecoderFactory().decoder_for("cdr", schema)
    assert decode is not None
    assert as_values(decode(data)) == values


def test_seastate_mcap_file_round_trip(tmp_path: Any) -> None:
    """The same bytes written to an MCAP file (ros2msg schema, cdr messages) read back with mcap_ros2."""
    from mcap.reader import make_reader
    from mcap.writer import Writer
    from mcap_ros2.decoder import DecoderFactory
    from rclpy.serialization import serialize_message

    path = tmp_path / "seastate.mcap"
    with open(path, "wb") as stream:
        writer = Writer(stream)
        writer.start(profile="ros2", library="hooksim tests")
        schema_id = writer.register_schema(
            name=TYPE_NAME, encoding="ros2msg", data=ros2msg_schema(TYPE_NAME).encode()
        )
        channel_id = writer.register_channel(topic=TOPIC, message_encoding="cdr", schema_id=schema_id)
        for i, values in enumerate((TYPICAL, EDGE)):
            writer.add_message(
                channel_id=channel_id,
                log_time=i,
                publish_time=i,
                sequence=i,
                data=serialize_message(make_msg(values)),
            )
        writer.finish()
    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        read = [(schema.name, as_values(msg)) for schema, _, _, msg in reader.iter_decoded_messages()]
    assert read == [(TYPE_NAME, TYPICAL), (TYPE_NAME, EDGE)]
