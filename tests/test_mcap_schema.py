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
    # The same text as the tests' own transcription of rosbag2's algorithm.
    assert text == ros2msg_schema(type_name)
    own = (SHARE_DIR / type_name.split("/")[0] / "msg" / f"{type_name.split('/')[-1]}.msg").read_bytes()
    assert text.encode().startswith(own)
    sections = text.split("\n" + ROS2MSG_DELIMITER + "\n")
    names = [s.splitlines()[0] for s in sections[1:]]
    assert all(re.fullmatch(r"MSG: [a-z_]+/[A-Za-z0-9]+", n) for n in names), names
    assert len(names) == len(set(names)), "each dependency once"
    assert type_name in generate_dynamic(type_name, text)


# geometry_msgs/msg/PoseStamped as a rosbag2 Jazzy recording holds it (the Jazzy .msg files, comments too):
# each section after a blank line, names as the fields write them, Pose's own Point and Quaternion before
# std_msgs/Header (sorted), Time last (Header's dependency).
POSE_STAMPED = (
    "# A Pose with reference coordinate frame and timestamp\n\nstd_msgs/Header header\nPose pose\n"
    "\n" + "=" * 80 + "\nMSG: geometry_msgs/Pose\n"
    "# A representation of pose in free space, composed of position and orientation.\n\n"
    "Point position\nQuaternion orientation\n"
    "\n" + "=" * 80 + "\nMSG: geometry_msgs/Point\n"
    "# This contains the position of a point in free space\nfloat64 x\nfloat64 y\nfloat64 z\n"
    "\n" + "=" * 80 + "\nMSG: geometry_msgs/Quaternion\n"
    "# This represents an orientation in free space in quaternion form.\n\n"
    "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"
    "\n" + "=" * 80 + "\nMSG: std_msgs/Header\n"
    "# Standard metadata for higher-level stamped data types.\n"
    "# This is generally used to communicate timestamped data\n"
    "# in a particular coordinate frame.\n\n"
    "# Two-integer timestamp that is expressed as seconds and nanoseconds.\n"
    "builtin_interfaces/Time stamp\n\n"
    "# Transform frame with which this data is associated.\n"
    "string frame_id\n"
    "\n" + "=" * 80 + "\nMSG: builtin_interfaces/Time\n"
    "# This message communicates ROS Time defined here:\n"
    "# https://design.ros2.org/articles/clock_and_time.html\n\n"
    "# The seconds component, valid over all int32 values.\n"
    "int32 sec\n\n"
    "# The nanoseconds component, valid in the range [0, 1e9), to be added to the seconds component. \n"
    "# e.g.\n"
    "# The time -1.7 seconds is represented as {sec: -2, nanosec: 3e8}\n"
    "# The time 1.7 seconds is represented as {sec: 1, nanosec: 7e8}\n"
    "uint32 nanosec\n"
)


def test_pose_stamped_is_byte_for_byte_rosbag2s() -> None:
    assert schema.ros2msg_definition("geometry_msgs/msg/PoseStamped") == POSE_STAMPED


def test_a_file_without_final_newline_is_kept_as_it_is() -> None:
    """sensor_msgs/MagneticField.msg ends without a newline: rosbag2 adds none (its own "\n" before the next
    delimiter is then the only one)."""
    own = (SHARE_DIR / "sensor_msgs" / "msg" / "MagneticField.msg").read_bytes()
    assert not own.endswith(b"\n")
    text = schema.ros2msg_definition("sensor_msgs/msg/MagneticField")
    assert text.startswith(own.decode() + "\n" + "=" * 80)


def test_seastate_definition_includes_header_and_time() -> None:
    assert schema.dependencies("hooksim_msgs/SeaState") == ["std_msgs/Header", "builtin_interfaces/Time"]


def test_older_hooksim_schemas_are_rewritten_from_their_own_text() -> None:
    """The layout hooksim wrote before (``MSG: pkg/msg/Type``, no blank line, field order) is rebuilt into
    rosbag2's from the definitions it holds; a text in rosbag2's layout comes back as it is."""
    pose, header, time = (
        "std_msgs/Header header\ngeometry_msgs/Pose pose\n",
        "builtin_interfaces/Time stamp\nstring frame_id\n",
        "int32 sec\nuint32 nanosec\n",
    )
    point_quat = "Point position\nQuaternion orientation\n"
    line = "=" * 80
    old = (
        f"{pose}{line}\nMSG: std_msgs/msg/Header\n{header}{line}\nMSG: builtin_interfaces/msg/Time\n{time}"
        f"{line}\nMSG: geometry_msgs/msg/Pose\n{point_quat}"
        f"{line}\nMSG: geometry_msgs/msg/Point\nfloat64 x\n"
        f"{line}\nMSG: geometry_msgs/msg/Quaternion\nfloat64 w\n"
    )
    new = (
        f"{pose}\n{line}\nMSG: geometry_msgs/Pose\n{point_quat}"
        f"\n{line}\nMSG: geometry_msgs/Point\nfloat64 x\n\n{line}\nMSG: geometry_msgs/Quaternion\nfloat64 w\n"
        f"\n{line}\nMSG: std_msgs/Header\n{header}\n{line}\nMSG: builtin_interfaces/Time\n{time}"
    )
    assert schema.rewrite_ros2msg("geometry_msgs/msg/PoseStamped", old) == new
    assert schema.rewrite_ros2msg("geometry_msgs/msg/PoseStamped", new) == new
    assert schema.rewrite_ros2msg("std_msgs/msg/String", "string data\n") == "string data\n"
    assert schema.rewrite_ros2msg("geometry_msgs/msg/PoseStamped", pose) is None  # the dependencies missing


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
    # As written, sorted, each once (rosbag2's std::set); a same-package type with the package in front.
    assert schema.field_types(text, "mypkg") == [
        "builtin_interfaces/msg/Time",
        "geometry_msgs/Point",
        "mypkg/Local",
    ]


def test_bad_and_missing_types_are_clear_errors() -> None:
    with pytest.raises(schema.MessageTypeError, match="not a message type name"):
        schema.normalize_type_name("no slash")
    with pytest.raises(schema.MessageTypeError, match="no .msg definition installed for nope_msgs/msg/X"):
        schema.ros2msg_definition("nope_msgs/msg/X")
    with pytest.raises(schema.MessageTypeError, match="not installed"):
        schema.import_message_class("nope_msgs/msg/X")
    assert schema.installed_type_hash("nope_msgs/msg/X") is None
