"""The ``ros2`` MCAP profile as rosbag2's MCAP storage plugin writes it in Jazzy: the layout, its constants
and the error type of the bag modules.

No rclpy in the file modules (layout, qos, writer, reader, info, export, repair): the recorder and the
player add the ROS side.

Layout written (the ``ros2`` MCAP profile as rosbag2's MCAP storage plugin writes it in Jazzy):

- one Schema per message type: name ``pkg/msg/Type``, encoding ``ros2msg``, data = the full definition
  (:func:`hooksim_ros.bag.schema.ros2msg_definition`);
- one Channel per topic: message encoding ``cdr``, metadata ``offered_qos_profiles`` (YAML list of the
  publishers' QoS profiles, rosbag2 metadata version 9: policy names as strings, durations as sec/nsec)
  and ``topic_type_hash`` (``RIHS01_...``, empty when unknown);
- messages in zstd-compressed chunks, each chunk followed by its message indexes;
- at the end a Metadata record ``rosbag2`` with key ``serialized_metadata`` (the YAML of rosbag2's
  BagMetadata: version 9, storage ``mcap``, duration, start, counts per topic, ros_distro), then the
  summary section (schemas, channels, statistics, chunk/metadata indexes, summary offsets) and the footer.

Crash safety: the writer hands every finished chunk straight to the operating system (no user-space
buffer), so a process killed at any moment leaves a file whose complete chunks are readable;
:func:`hooksim_ros.bag.repair.repair` turns such a file into a complete one.
"""

from __future__ import annotations

import struct

from hooksim_core.errors import HooksimError

ROS_DISTRO = "jazzy"
SCHEMA_ENCODING = "ros2msg"  # a Schema's data: the concatenated .msg definitions
MESSAGE_ENCODING = "cdr"  # a Channel's messages: serialised as rclpy publishes them
ROSBAG2_METADATA_VERSION = 9  # Jazzy: QoS policies as strings
DEFAULT_CHUNK_SIZE = 1024 * 1024  # [bytes] uncompressed; rosbag2's MCAP default is 768 KiB
MCAP_MAGIC = b"\x89MCAP0\r\n"
NS_PER_S = 1_000_000_000
RECORD_HEADER = struct.Struct("<BQ")  # opcode, record length


class BagError(HooksimError):
    """An MCAP file is missing, not an MCAP file, corrupt, or cannot be written."""
