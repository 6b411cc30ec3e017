"""hooksim_ros.bag.schema: full ros2msg definitions from the installed .msg files, in rosbag2's layout, that
mcap_ros2's own parser accepts and decodes rclpy's bytes with; type hashes; type names."""

from __future__ import annotations

import re

import pytest
from ros_helpers import ROS2MSG_DELIMITER, SHARE_DIR, ros2msg_schema

from hooksim_ros.bag import schema

TYPES = [
    "hooksim_msgs/msg/SeaState",
    "geometry_msgs/msg/PoseStamped",
    "std_msgs/msg/String",
    "sensor_msgs/msg/Imu",
    "nav_msgs/msg/Odometry",
    "diagnostic_msgs/msg/DiagnosticArray",
    "visualization_msgs/msg/MarkerArray",
    "rosgraph_msgs/msg/Clock",
    "rcl_interfaces/msg/Log",
]


@pytest.mark.parametrize("type_name", TYPES)
def test_definition_matches_the_rosbag2_layout_and_parses(type_name: str) -> None:
    from mcap_ros2._dynamic import generate_dynamic

    text = schema.ros2msg_definition(type_name)
    # The same text as the tests' own, independent builder of rosbag2's layout.
    assert text == ros2msg_schema(type_name)
    own = (SHARE_DIR / type_name.split("/")[0] / "msg" / f"{type_name.split('/')[-1]}.msg").read_text()
    assert text.startswith(own)
    sections = text.split(ROS2MSG_DELIMITER + "\n")
    names = [s.splitlines()[0] for s in sections[1:]]
    assert all(re.fullmatch(r"MSG: [a-z_]+/msg/[A-Za-z0-9]+", n) for n in names), names
    assert len(names) == len(set(names)), "each dependency once"
    assert type_name in generate_dynamic(type_name, text)


def test_seastate_definition_includes_header_and_time() -> None:
    assert schema.dependencies("hooksim_msgs/SeaState") == [
        "std_msgs/msg/Header",
        "builtin_interfaces/msg/Time",
    ]


@pytest.mark.parametrize(
    "type_name", ["hooksim_msgs/msg/SeaState", "sensor_msgs/msg/Imu", "std_msgs/msg/String"]
)
def test_definition_decodes_rclpy_bytes_like_rclpy(type_name: str) -> None:
    """Bytes serialized by rclpy decode with mcap_ros2 from our schema into the same field values."""
    from mcap_ros2._dynamic import generate_dynamic
    from rclpy.serialization import serialize_message

    cls = schema.import_message_class(type_name)
    msg = cls()
    fields = cls.get_fields_and_field_types()
    if "source" in fields:
        msg.source, msg.significant_wave_height_m, msg.peak_period_s = "radar", 2.5, 9.25
    if "orientation_covariance" in fields:
        msg.orientation_covariance = [float(i) / 7 for i in range(9)]
        msg.linear_acceleration.z = -9.81
    if "data" in fields:
        msg.data = "Grüße"
    decode = generate_dynamic(type_name, schema.ros2msg_definition(type_name))[type_name]
    decoded = decode(serialize_message(msg))
    for name in fields:
        value = getattr(msg, name)
        if hasattr(value, "get_fields_and_field_types"):
            continue  # nested messages: their own fields are covered by the types that are top level here
        assert _plain(getattr(decoded, name)) == _plain(value), name


def _plain(value: object) -> object:
    """Arrays (numpy, array.array, list) as lists; anything else as it is."""
    if isinstance(value, str | bytes) or not hasattr(value, "__len__"):
        return value
    return [float(v) for v in value]  # type: ignore[union-attr]


def test_type_hash_comes_from_the_installed_description() -> None:
    value = schema.installed_type_hash("hooksim_msgs/msg/SeaState")
    assert value is not None and re.fullmatch(r"RIHS01_[0-9a-f]{64}", value)
    # The published hash of std_msgs/String in Jazzy.
    assert (
        schema.installed_type_hash("std_msgs/String")
        == "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18"
    )


def test_field_types_of_a_msg_text() -> None:
    text = """# comment std_msgs/Header
int32 A_CONSTANT=3
string<=8 bounded
geometry_msgs/Point[] points   # trailing comment
geometry_msgs/Point[<=4] few
Local[3] locals
float64[36] covariance
builtin_interfaces/msg/Time stamp
string name "default # not a comment"
"""
    assert schema.field_types(text, "mypkg") == [
        "geometry_msgs/msg/Point",
        "mypkg/msg/Local",
        "builtin_interfaces/msg/Time",
    ]


def test_bad_and_missing_types_are_clear_errors() -> None:
    with pytest.raises(schema.MessageTypeError, match="not a message type name"):
        schema.normalize_type_name("no slash")
    with pytest.raises(schema.MessageTypeError, match="no .msg definition installed for nope_msgs/msg/X"):
        schema.ros2msg_definition("nope_msgs/msg/X")
    with pytest.raises(schema.MessageTypeError, match="not installed"):
        schema.import_message_class("nope_msgs/msg/X")
    assert schema.installed_type_hash("nope_msgs/msg/X") is None
