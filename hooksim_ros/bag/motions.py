"""The ship's motions, lifts and true sea states of a bag, for ``hooksim estimate``.

- ``ship/pose`` (geometry_msgs/PoseStamped, frame ``world``, ENU): heave = ``pose.position.z``; roll, pitch
  and yaw from the orientation's Z-Y-X decomposition (REP-103); stamps from the header (the simulation time
  in a simulator's bag), not the log time;
- ``lift/config`` (hooksim_msgs/LiftConfig, latched): each configuration from its header stamp on;
- ``sea_state/true`` (hooksim_msgs/SeaState, the simulator's truth), stamped by its header.

Messages are decoded from the bag's own schemas (:func:`hooksim_ros.bag.reader.decoded_messages`), so a bag
written with older message definitions reads too; the fields become core values through
:mod:`hooksim_ros.conversions`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from hooksim_core.onboard.estimate_log import StampedLift
from hooksim_core.onboard.motion_records import MotionRecord
from hooksim_core.waves.sea_state import EarthSeaState
from hooksim_ros.bag.layout import BagError
from hooksim_ros.bag.reader import BagFile, decoded_messages, open_bag
from hooksim_ros.common import stamp_to_s
from hooksim_ros.conversions import earth_sea_state, lift_config, pose_motion

POSE_TOPIC = "ship/pose"
LIFT_TOPIC = "lift/config"
TRUTH_TOPIC = "sea_state/true"


@dataclass(frozen=True, eq=False)
class BagMotions:
    """What ``hooksim estimate`` reads from a bag.

    Attributes
    ----------
    record : MotionRecord
        The ship's motions from ``ship/pose``, in log order.
    lifts : list of StampedLift
        Valid ``lift/config`` messages in stamp order (empty: the bag has none).
    invalid_lifts : int
        ``lift/config`` messages left out because their configuration is invalid.
    truths : list of EarthSeaState
        ``sea_state/true`` in stamp order (empty: the bag has none).
    """

    record: MotionRecord
    lifts: list[StampedLift]
    invalid_lifts: int
    truths: list[EarthSeaState]


def _topic_name(bag: BagFile, name: str) -> str | None:
    """The bag's topic ``name`` with or without its leading slash (rosbag2 records ``/ship/pose``)."""
    for topic in bag.topics():
        if topic.lstrip("/") == name:
            return topic
    return None


def read_bag_motions(path: str | os.PathLike[str]) -> BagMotions:
    """The motions, lifts and truths of the bag at ``path``.  BagError (one line) for a missing or
    non-MCAP file, and for a bag without ``ship/pose`` (naming the topics it has)."""
    bag = open_bag(path)
    pose_topic = _topic_name(bag, POSE_TOPIC)
    if pose_topic is None:
        known = ", ".join(bag.topics()) or "none"
        raise BagError(
            f"{bag.path} has no {POSE_TOPIC} (geometry_msgs/PoseStamped) to estimate from (topics: {known})"
        )
    rows = [pose_motion(msg) for _, msg in decoded_messages(bag, pose_topic)]
    if not rows:
        raise BagError(f"{bag.path}: {pose_topic} has no messages")
    time_s, heave_m, roll, pitch, yaw = np.array(rows, dtype=np.float64).T
    lifts, invalid = [], 0
    lift_topic = _topic_name(bag, LIFT_TOPIC)
    for _, msg in decoded_messages(bag, lift_topic) if lift_topic else ():
        config = lift_config(msg)
        if config.valid:
            lifts.append(StampedLift(stamp_to_s(msg.header.stamp), config))
        else:
            invalid += 1
    truth_topic = _topic_name(bag, TRUTH_TOPIC)
    truths = [earth_sea_state(msg) for _, msg in decoded_messages(bag, truth_topic)] if truth_topic else []
    return BagMotions(
        record=MotionRecord(time_s, heave_m, roll, pitch, yaw),
        lifts=sorted(lifts, key=lambda lift: lift.stamp_s),
        invalid_lifts=invalid,
        truths=sorted(truths, key=lambda sea: sea.stamp_s),
    )
