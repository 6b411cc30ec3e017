"""The simulator node over real DDS: topics, types, frames and rates; best-effort subscribers; parameter
validation; a sea-state change without a jump; time_scale with /clock; divergence reported and survived."""

from __future__ import annotations

import math
import time
from collections import defaultdict
from typing import Any

import numpy as np
import pytest
from ros_helpers import node_child, ros_node, set_parameters

SIMULATOR = "hooksim_ros.nodes.simulator"

# topic -> (type, frame_id); the streams at output_rate_hz.
STREAMS = {
    "/ship/pose": ("geometry_msgs/msg/PoseStamped", "world"),
    "/ship/twist": ("geometry_msgs/msg/TwistStamped", "base_link"),
    "/ship/imu": ("sensor_msgs/msg/Imu", "base_link"),
    "/load/state": ("hooksim_msgs/msg/LoadState", "world"),
    "/load/position": ("geometry_msgs/msg/PointStamped", "world"),
    "/crane/moment": ("geometry_msgs/msg/WrenchStamped", "crane_foundation"),
}
LATCHED = {
    "/sea_state/true": ("hooksim_msgs/msg/SeaState", "world"),
    "/lift/config": ("hooksim_msgs/msg/LiftConfig", "base_link"),
}


def message_class(type_name: str) -> Any:
    import importlib

    package, _, name = type_name.split("/")
    return getattr(importlib.import_module(f"{package}.msg"), name)


def stamp(msg: Any) -> float:
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


def qos():
    from hooksim_ros.common import LATCHED_QOS, SENSOR_SUB_QOS

    return LATCHED_QOS, SENSOR_SUB_QOS


def test_topics_rates_latched_state_and_parameter_validation() -> None:
    """One simulator at time_scale 1: every topic with its type and frame; the streams at 20 Hz to
    best-effort subscribers; the latched lift configuration and true sea state for a late subscriber;
    bad parameters refused with a reason while the node runs on; a good one taken."""
    latched, best_effort = qos()
    got: dict[str, list[tuple[float, Any]]] = defaultdict(list)

    def subscribe(ros, topic: str, type_name: str, profile) -> None:
        ros.node.create_subscription(
            message_class(type_name), topic, lambda m, t=topic: got[t].append((time.monotonic(), m)), profile
        )

    with ros_node("simulator_topics_test") as ros:
        for topic, (type_name, _) in {
            **STREAMS,
            "/diagnostics": ("diagnostic_msgs/msg/DiagnosticArray", ""),
        }.items():
            subscribe(ros, topic, type_name, best_effort)
        with node_child(SIMULATOR, ["-p", "hs_m:=1.5", "-p", "output_rate_hz:=20.0"]) as child:
            assert ros.spin_until(lambda: len(got["/ship/pose"]) >= 5, 30), child.describe()
            # Late subscribers to the latched topics.
            for topic, (type_name, _) in LATCHED.items():
                subscribe(ros, topic, type_name, latched)
            for t in STREAMS:
                got[t].clear()
            ros.spin_for(2.0)
            types = dict(ros.node.get_topic_names_and_types())

            for topic, (type_name, _) in {**STREAMS, **LATCHED}.items():
                assert types.get(topic) == [type_name], topic
            for topic, (_, frame) in STREAMS.items():
                samples = got[topic]
                # 20 Hz in real time: about 40 in 2 s (best effort on loopback loses nothing in practice).
                assert 30 <= len(samples) <= 50, (topic, len(samples))
                stamps = np.array([stamp(m) for _, m in samples])
                np.testing.assert_allclose(np.diff(stamps), 0.05, atol=2e-6, err_msg=topic)
                assert abs(stamps[-1] - time.time()) < 5.0  # wall-clock stamps at time_scale 1
                assert all(m.header.frame_id == frame for _, m in samples), topic
            for topic, (_, frame) in LATCHED.items():
                assert len(got[topic]) == 1 and got[topic][0][1].header.frame_id == frame, topic
            config, sea = got["/lift/config"][0][1], got["/sea_state/true"][0][1]
            assert config.rope_length_m == pytest.approx(31.0)
            assert list(config.crane_tip_ship_m) == pytest.approx([-46.0, 1.0, 50.1])
            assert sea.significant_wave_height_m == pytest.approx(1.5) and sea.source == "simulator"
            assert sea.mean_direction_from_rad == pytest.approx(math.radians(-75.0))

            # Bad values: refused with the reason; the node keeps its values and runs on.
            results = set_parameters(ros, "simulator", {"rope_length_m": -5.0})
            assert not results[0].successful
            assert "rope_length_m" in results[0].reason and "out of range" in results[0].reason
            steep = set_parameters(ros, "simulator", {"tp_s": 2.5})  # Hs 1.5 m: Hs / lambda_p = 0.15
            assert not steep[0].successful and "steep" in steep[0].reason
            below_keel = set_parameters(ros, "simulator", {"crane_tip_ship_m": [-46.0, 1.0, -30.0]})
            assert not below_keel[0].successful and "keel" in below_keel[0].reason
            got["/ship/pose"].clear()
            assert ros.spin_until(lambda: len(got["/ship/pose"]) >= 10, 5), child.describe()
            assert len(got["/lift/config"]) == 1 and len(got["/sea_state/true"]) == 1
            # A good value is taken and the latched configuration follows.
            ok = set_parameters(ros, "simulator", {"rope_length_m": 25.0})
            assert ok[0].successful, ok[0].reason
            assert ros.spin_until(lambda: len(got["/lift/config"]) == 2, 5)
            assert got["/lift/config"][-1][1].rope_length_m == pytest.approx(25.0)
            # ... and so does the load: 6 m shorter rope, 6 m higher (swinging on from where it was).
            assert ros.spin_until(
                lambda: got["/load/state"][-1][1].position_world_m[2] > 50.1 - 25.0 - 3.0, 5
            )
            assert child.process.poll() is None, child.describe()

    pose = got["/ship/pose"][-1][1]
    q = pose.pose.orientation
    assert q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w == pytest.approx(1.0)
    imu = got["/ship/imu"][-1][1]
    assert imu.linear_acceleration.z == pytest.approx(9.8, abs=1.0)
    load = got["/load/state"][-1][1]
    assert load.position_world_m[2] == pytest.approx(50.1 - 25.0, abs=3.0)
    assert load.rope_tension_n == pytest.approx(85_000 * 9.81, rel=0.2)
    points = {stamp(m): m for _, m in got["/load/position"]}
    same = [(m, points[stamp(m)]) for _, m in got["/load/state"] if stamp(m) in points]
    assert same and all(p.point.x == pytest.approx(m.position_world_m[0]) for m, p in same)
    wrench = got["/crane/moment"][-1][1]
    force = math.hypot(wrench.wrench.force.x, wrench.wrench.force.y, wrench.wrench.force.z)
    assert force == pytest.approx(load.rope_tension_n, rel=0.2)
    values = {kv.key: kv.value for kv in got["/diagnostics"][-1][1].status[0].values}
    assert float(values["real_time_factor"]) == pytest.approx(1.0, abs=0.2)
    assert values["overruns"] == "0" and values["divergences"] == "0"


def test_sea_state_change_does_not_make_the_load_jump() -> None:
    """Hs 1 -> 3 m while running (at 40x, 20 Hz, blend 15 s): the largest change of the load position between
    consecutive samples during the blend is of the size of those in the steady seas before and after."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    PointStamped = message_class("geometry_msgs/msg/PointStamped")
    points: list[tuple[float, np.ndarray]] = []
    reliable = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE)
    args = ["-p", "hs_m:=1.0", "-p", "tp_s:=8.0", "-p", "time_scale:=40.0", "-p", "blend_time_s:=15.0"]
    with ros_node("simulator_blend_test") as ros:
        ros.node.create_subscription(
            PointStamped,
            "load/position",
            lambda m: points.append((stamp(m), np.array([m.point.x, m.point.y, m.point.z]))),
            reliable,
        )
        with node_child(SIMULATOR, args) as child:
            assert ros.spin_until(lambda: len(points) >= 20 * 40, 40), child.describe()  # 40 s simulated
            changed_at = points[-1][0]
            result = set_parameters(ros, "simulator", {"hs_m": 3.0, "tp_s": 10.0})
            assert result[0].successful, result[0].reason
            assert ros.spin_until(lambda: points[-1][0] > changed_at + 60.0, 20), child.describe()
    t = np.array([p[0] for p in points])
    xyz = np.array([p[1] for p in points])
    consecutive = np.isclose(np.diff(t), 0.05, atol=1e-5)
    assert consecutive.mean() > 0.99  # reliable: (almost) no sample lost
    steps = np.linalg.norm(np.diff(xyz, axis=0), axis=1)
    steps[~consecutive] = 0.0
    t_step = t[1:]
    before = steps[t_step < changed_at].max()
    during = steps[(t_step >= changed_at) & (t_step < changed_at + 20.0)].max()
    after = steps[t_step >= changed_at + 20.0].max()
    # Blending independent seas keeps the variance, not every peak: allow 50 % on the largest step of a
    # steady sea (a switch without blending jumps by about 1 m, 15 times the largest step).
    assert during <= 1.5 * max(before, after), (before, during, after)

    # The bigger sea did arrive (Hs x 3; 40 s windows, so only a loose factor).
    def spread(window: np.ndarray) -> float:
        return float(np.sqrt(np.sum(np.var(window, axis=0))))

    assert spread(xyz[t > changed_at + 20.0]) > 1.3 * spread(xyz[(t < changed_at) & (t > t[0] + 10.0)])


def test_time_scale_100_with_clock_and_a_divergence_survived() -> None:
    """time_scale 100: /clock runs 100x faster than the wall clock, and so does a use_sim_time node's clock.
    The same run has a swing limit of 0.01 deg, so the integration "diverges" again and again: reported on
    /diagnostics (ERROR) and in the log, the simulator re-initialises and runs on at full speed."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from rclpy.parameter import Parameter
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock

    _, best_effort = qos()
    clocks: list[tuple[float, float]] = []
    diagnostics: list[Any] = []
    args = ["-p", "time_scale:=100.0", "-p", "output_rate_hz:=10.0", "-p", "swing_limit_deg:=0.01"]
    with ros_node("sim_time_test", parameter_overrides=[Parameter("use_sim_time", value=True)]) as ros:
        ros.node.create_subscription(
            Clock,
            "/clock",
            lambda m: clocks.append((time.monotonic(), m.clock.sec + 1e-9 * m.clock.nanosec)),
            QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT),
        )
        ros.node.create_subscription(DiagnosticArray, "/diagnostics", diagnostics.append, best_effort)
        with node_child(SIMULATOR, args) as child:
            assert ros.spin_until(lambda: len(clocks) >= 10, 30), child.describe()
            first_wall, first_sim = clocks[-1]
            node_first = ros.node.get_clock().now().nanoseconds * 1e-9
            ros.spin_for(2.0)
            last_wall, last_sim = clocks[-1]
            node_last = ros.node.get_clock().now().nanoseconds * 1e-9
            assert ros.spin_until(
                lambda: any(d.status[0].level == DiagnosticStatus.ERROR for d in diagnostics), 5
            )
            child.wait_for_line(r"divergence \d+ .*swing.*re-initialised", 5)
            assert child.process.poll() is None, child.describe()
    ratio = (last_sim - first_sim) / (last_wall - first_wall)
    assert ratio == pytest.approx(100.0, rel=0.2)
    assert (node_last - node_first) / (last_wall - first_wall) == pytest.approx(100.0, rel=0.25)
    status = next(d.status[0] for d in diagnostics if d.status[0].level == DiagnosticStatus.ERROR)
    assert "divergence" in status.message
    assert int({kv.key: kv.value for kv in status.values}["divergences"]) >= 10
