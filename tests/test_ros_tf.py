"""/tf and /tf_static of the simulator over real DDS, recorded to a real MCAP file and read back with rosbags
(its own tf2_msgs/msg/TFMessage definition of ROS 2 Jazzy, not ours), and replayed.

- a late TRANSIENT_LOCAL subscriber gets /tf_static (base_link -> crane_foundation, base_link -> crane_tip);
  a lift change republishes it, and a subscriber joining after that gets only the new one;
- each /tf (world -> base_link, crane_tip -> load) equals ship/pose, and the chain world -> base_link ->
  crane_tip -> load puts the load at load/position, with the same stamp; the load frame's attitude is the
  swing of load/state;
- the type hash on the wire is rosbags' RIHS01 of tf2_msgs/msg/TFMessage;
- the recorded bag decodes with rosbags and the values match; the player replays /tf_static latched.

The expectations use only the messages, the lift file and rosbags (quaternions are turned into matrices
here, not with the code under test).
"""

from __future__ import annotations

import math
import threading
import tomllib
from typing import Any

import numpy as np
import pytest
from ros_helpers import REPO_ROOT, node_child, ros_node, set_parameters

SIMULATOR = "hooksim_ros.nodes.simulator"
LIFT_FILE = REPO_ROOT / "hooksim_core" / "data" / "case_study_lift.toml"
RECORDED = ("/tf", "/tf_static", "/ship/pose", "/load/position", "/load/state")
NEW_TIP = [-46.0, 1.0, 45.0]
TF_TYPE = "tf2_msgs/msg/TFMessage"
LIFT = tomllib.loads(LIFT_FILE.read_text(encoding="utf-8"))
ROPE_TOLERANCE_M = 0.05


def rotation(q: Any) -> np.ndarray:
    """The matrix of a unit quaternion with fields x, y, z, w."""
    x, y, z, w = q.x, q.y, q.z, q.w
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def vector(v: Any) -> np.ndarray:
    return np.array([v.x, v.y, v.z])


def stamp_ns(header: Any) -> int:
    return header.stamp.sec * 10**9 + header.stamp.nanosec


def swing(alpha: float, beta: float) -> np.ndarray:
    """R_ST = Ry(beta) Rx(alpha) (docs/conventions.md)."""
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    return ry @ rx


def static_offsets(msg: Any) -> dict[str, list[float]]:
    """child frame -> translation of a /tf_static message, checking parent and attitude."""
    out = {}
    for t in msg.transforms:
        assert t.header.frame_id == "base_link"
        np.testing.assert_allclose(rotation(t.transform.rotation), np.eye(3), atol=1e-12)
        out[t.child_frame_id] = vector(t.transform.translation).tolist()
    return out


def check_tf_against_streams(
    tfs: list[Any], poses: list[Any], points: list[Any], loads: list[Any], tip_at: Any
) -> int:
    """Every /tf whose stamp also has a pose, a load position and a load state: equal to them. ``tip_at``:
    stamp [ns] -> the crane tip [m] in force then. Returns how many were compared."""
    by_stamp = [{stamp_ns(m.header): m for m in stream} for stream in (poses, points, loads)]
    compared = 0
    for msg in tfs:
        ship, load = msg.transforms
        assert (ship.header.frame_id, ship.child_frame_id) == ("world", "base_link")
        assert (load.header.frame_id, load.child_frame_id) == ("crane_tip", "load")
        stamp = stamp_ns(ship.header)
        assert stamp_ns(load.header) == stamp
        if not all(stamp in s for s in by_stamp):
            continue
        pose, point, state = (s[stamp] for s in by_stamp)
        np.testing.assert_array_equal(vector(ship.transform.translation), vector(pose.pose.position))
        q, p = ship.transform.rotation, pose.pose.orientation
        assert (q.x, q.y, q.z, q.w) == (p.x, p.y, p.z, p.w)
        r_world_ship = rotation(ship.transform.rotation)
        load_world = vector(ship.transform.translation) + r_world_ship @ (
            np.asarray(tip_at(stamp)) + vector(load.transform.translation)
        )
        np.testing.assert_allclose(load_world, vector(point.point), atol=1e-9)
        np.testing.assert_allclose(
            rotation(load.transform.rotation), swing(state.alpha_rad, state.beta_rad), atol=1e-12
        )
        # The rope from the tip to the load runs along the load frame's -z, one rope length long (to the
        # model's linearisation of pitch and yaw: the pose's attitude is not linearised).
        rope = vector(load.transform.translation)
        along = swing(state.alpha_rad, state.beta_rad) @ [0.0, 0.0, -LIFT["rope_length_m"]]
        np.testing.assert_allclose(rope, along, atol=ROPE_TOLERANCE_M)
        compared += 1
    return compared


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """A simulator at real time with a recorder (in this process) and subscribers; a lift change midway."""
    from geometry_msgs.msg import PointStamped, PoseStamped
    from hooksim_msgs.msg import LoadState
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from tf2_msgs.msg import TFMessage

    from hooksim_ros.bag.recorder import record

    # As tf2_ros's listener subscribes: /tf reliable volatile 100, /tf_static reliable transient local 100.
    dynamic_qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    static_qos = QoSProfile(
        depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
    )
    path = tmp_path_factory.mktemp("tf") / "tf.mcap"
    lines: list[str] = []
    stop = threading.Event()
    recorder = threading.Thread(
        target=record,
        args=(path, RECORDED),
        kwargs={"stop_event": stop, "handle_signals": False, "flush_interval_s": 0.2, "log": lines.append},
        name="recorder",
    )
    got: dict[str, list[Any]] = {name: [] for name in ("tf", "pose", "point", "load", "late1", "late2")}
    out: dict[str, Any] = {"path": path, "got": got}
    with ros_node("tf_test") as ros:
        node = ros.node
        node.create_subscription(TFMessage, "/tf", got["tf"].append, dynamic_qos)
        node.create_subscription(PoseStamped, "/ship/pose", got["pose"].append, dynamic_qos)
        node.create_subscription(PointStamped, "/load/position", got["point"].append, dynamic_qos)
        node.create_subscription(LoadState, "/load/state", got["load"].append, dynamic_qos)
        recorder.start()
        try:
            with node_child(SIMULATOR, ["-p", "hs_m:=3.0", "-p", "tp_s:=8.0"]) as sim:
                recording = lambda: all(any(f"recording {t} " in line for line in lines) for t in RECORDED)  # noqa: E731
                assert ros.spin_until(lambda: len(got["tf"]) >= 20 and recording(), 60), sim.describe()
                node.create_subscription(TFMessage, "/tf_static", got["late1"].append, static_qos)
                assert ros.spin_until(lambda: got["late1"], 10), sim.describe()
                ros.spin_for(0.3)
                out["late1_before_change"] = len(got["late1"])
                out["hashes"] = {
                    t: {str(p.topic_type_hash) for p in node.get_publishers_info_by_topic(t)}
                    for t in ("/tf", "/tf_static")
                }
                results = set_parameters(ros, "simulator", {"crane_tip_ship_m": NEW_TIP})
                assert results[0].successful, results[0].reason
                assert ros.spin_until(lambda: len(got["late1"]) >= 2, 10), sim.describe()
                node.create_subscription(TFMessage, "/tf_static", got["late2"].append, static_qos)
                n_tf = len(got["tf"])
                assert ros.spin_until(lambda: got["late2"] and len(got["tf"]) >= n_tf + 20, 10)
                ros.spin_for(0.5)  # the recorder takes the last samples
        finally:
            stop.set()
            recorder.join(timeout=20)
    assert not recorder.is_alive()
    return out


def test_a_late_subscriber_gets_tf_static_and_a_lift_change_republishes_it(run: dict[str, Any]) -> None:
    got = run["got"]
    assert run["late1_before_change"] == 1
    first, second = got["late1"][:2]
    foundation = LIFT["crane_foundation_ship_m"]
    assert static_offsets(first) == {"crane_foundation": foundation, "crane_tip": LIFT["crane_tip_ship_m"]}
    assert static_offsets(second) == {"crane_foundation": foundation, "crane_tip": NEW_TIP}
    # Joining after the change: only the latest (publisher history depth 1).
    assert [static_offsets(m) for m in got["late2"]] == [static_offsets(second)]


def test_tf_equals_the_pose_and_the_load_position_with_the_same_stamp(run: dict[str, Any]) -> None:
    from rosbags.typesys import Stores, get_typestore

    got = run["got"]
    tips = [(stamp_ns(m.transforms[1].header), static_offsets(m)["crane_tip"]) for m in got["late1"]]

    def tip_at(stamp: int) -> list[float]:
        return [tip for since, tip in tips if since <= stamp][-1]

    compared = check_tf_against_streams(got["tf"], got["pose"], got["point"], got["load"], tip_at)
    assert compared >= 30, compared
    official = get_typestore(Stores.ROS2_JAZZY).hash_rihs01(TF_TYPE)
    assert run["hashes"] == {"/tf": {official}, "/tf_static": {official}}


def test_the_bag_decodes_with_rosbags_own_tfmessage_and_matches(run: dict[str, Any]) -> None:
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    typestore = get_typestore(Stores.ROS2_JAZZY)  # tf2_msgs, geometry_msgs: rosbags' own definitions
    load_state = REPO_ROOT / "msg_schemas" / "hooksim_msgs" / "msg" / "LoadState.msg"  # ours from the source
    typestore.register(
        get_types_from_msg(load_state.read_text(encoding="utf-8"), "hooksim_msgs/msg/LoadState")
    )
    decoded: dict[str, list[Any]] = {t: [] for t in RECORDED}
    with Reader(run["path"]) as reader:
        connections = {c.topic: c for c in reader.connections}
        assert connections["/tf"].msgtype == connections["/tf_static"].msgtype == TF_TYPE
        offered = connections["/tf_static"].ext.offered_qos_profiles  # as rosbags reads them
        assert [q.durability.name for q in offered] == ["TRANSIENT_LOCAL"]
        for connection, _, raw in reader.messages():
            decoded[connection.topic].append(typestore.deserialize_cdr(raw, connection.msgtype))
    assert len(decoded["/tf_static"]) == 2
    tips = [(stamp_ns(m.transforms[1].header), static_offsets(m)["crane_tip"]) for m in decoded["/tf_static"]]

    def tip_at(stamp: int) -> list[float]:
        return [tip for since, tip in tips if since <= stamp][-1]

    streams = [decoded[t] for t in ("/ship/pose", "/load/position", "/load/state")]
    compared = check_tf_against_streams(decoded["/tf"], *streams, tip_at)
    assert compared >= 0.9 * len(decoded["/tf"]) >= 0.9 * len(run["got"]["tf"]) - 5
    # The same values as the live subscriber got.
    live = {stamp_ns(m.transforms[0].header): m for m in run["got"]["tf"]}
    for msg in decoded["/tf"]:
        twin = live.get(stamp_ns(msg.transforms[0].header))
        if twin is not None:
            for a, b in zip(msg.transforms, twin.transforms, strict=True):
                assert vector(a.transform.translation).tolist() == vector(b.transform.translation).tolist()


def test_the_player_replays_tf_static_latched(run: dict[str, Any]) -> None:
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from tf2_msgs.msg import TFMessage

    from hooksim_ros.bag.player import replay

    stop = threading.Event()
    player = threading.Thread(
        target=replay,
        args=(run["path"],),
        kwargs={
            "topics": ["/tf_static"],
            "rate": 0.2,  # the lift change, a second or two after the first message, is 5 to 10 s later here
            "loop": True,
            "wait_for_subscribers_s": 10.0,  # the probe below gets the first message
            "stop_event": stop,
            "handle_signals": False,
            "log": lambda line: None,
        },
        name="player",
    )
    probe: list[Any] = []
    late: list[Any] = []
    with ros_node("tf_replay_test") as ros:
        ros.node.create_subscription(TFMessage, "/tf_static", probe.append, 10)  # volatile
        player.start()
        try:
            assert ros.spin_until(lambda: probe, 20)
            static_qos = QoSProfile(
                depth=100, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
            )
            ros.node.create_subscription(TFMessage, "/tf_static", late.append, static_qos)
            assert ros.spin_until(lambda: late, 3)
            assert len(probe) == 1  # nothing new was published: the late subscriber got the stored one
            assert static_offsets(late[0]) == static_offsets(probe[0])
        finally:
            stop.set()
            player.join(timeout=20)
    assert not player.is_alive()
