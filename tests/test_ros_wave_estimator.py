"""The wave-estimator node over real DDS on simulation time: a ship/pose stream of simulated MRU motions gives
an estimate on sea_state/estimate (source "motions", with its standard deviations) near the true sea state; a
frozen pose gives no estimate, only a diagnostics reason."""

from __future__ import annotations

import math
import time
from typing import Any

import pytest
from ros_helpers import node_child, ros_node
from test_ros_advisor import messages, qos

from hooksim_core.case_study import load_descriptions
from hooksim_core.model.description import LiftConfig
from hooksim_core.onboard.live import quaternion_zyx
from hooksim_core.onboard.motion_records import simulated_motions
from hooksim_core.waves.headings import ship_yaw_for_encounter_angle, wrap_pi
from hooksim_core.waves.sea_state import EarthSeaState

WAVE_ESTIMATOR = "hooksim_ros.nodes.wave_estimator"
FROM_SOUTH_WEST = math.radians(-135.0)  # ENU "from"
TRUTH = EarthSeaState(2.0, 10.0, FROM_SOUTH_WEST, 5.0, 3.3)
# Each estimate's window and period: the first sees only the frozen poses, the second only the motions.
WINDOW_S = 620.0
# 2 Hz poses (the estimator resamples to 2 Hz): a pose lost on the way (best effort) leaves no gap over 1 s;
# the frozen ones at 1.1 Hz (fewer to send, still no gap).
DT_S, FROZEN_DT_S = 0.5, 0.9
T0_S = 1000.0


def pose_msg(t_s: float, heave: float, roll: float, pitch: float, yaw: float) -> Any:
    from hooksim_ros.common import s_to_stamp

    msg = messages()[3]()
    msg.header.stamp = s_to_stamp(t_s)
    msg.header.frame_id = "world"
    msg.pose.position.z = heave
    q = msg.pose.orientation
    q.x, q.y, q.z, q.w = quaternion_zyx(roll, pitch, yaw)
    return msg


def test_estimates_from_simulated_motions_and_none_from_a_frozen_pose() -> None:
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.qos import QoSProfile
    from rosgraph_msgs.msg import Clock

    from hooksim_ros.common import s_to_stamp
    from hooksim_ros.conversions import lift_config_msg

    _, LiftConfigMsg, SeaState, PoseStamped = messages()
    latched, sensor, stream = qos()
    vessel_data, lift = load_descriptions(None, None)
    yaw = ship_yaw_for_encounter_angle(FROM_SOUTH_WEST, math.radians(60.0))
    (record,) = simulated_motions(
        vessel_data.model(lift), vessel_data.linear_response(), TRUTH, yaw, WINDOW_S, [13], dt_s=DT_S / 2
    )
    estimates: list[Any] = []
    statuses: list[Any] = []

    def on_diagnostics(msg: Any) -> None:
        statuses.extend(s for s in msg.status if s.name.startswith("wave_estimator"))

    with ros_node("wave_estimator_test") as ros:
        ros.node.create_subscription(SeaState, "sea_state/estimate", estimates.append, sensor)
        ros.node.create_subscription(DiagnosticArray, "/diagnostics", on_diagnostics, sensor)
        clock = ros.node.create_publisher(Clock, "/clock", QoSProfile(depth=10))
        poses = ros.node.create_publisher(PoseStamped, "ship/pose", stream)
        lift_pub = ros.node.create_publisher(LiftConfigMsg, "lift/config", latched)
        lift_pub.publish(lift_config_msg(LiftConfig.of(lift), T0_S, "base_link"))

        def tick(t_s: float) -> None:
            clock.publish(Clock(clock=s_to_stamp(t_s)))

        def stream_poses(samples: list[tuple[float, float, float, float, float]]) -> None:
            """Publish at about 2000 poses per wall second, the clock at each batch's first stamp."""
            for start in range(0, len(samples), 100):
                batch = samples[start : start + 100]
                tick(batch[0][0])
                for sample in batch:
                    poses.publish(pose_msg(*sample))
                ros.spin_for(0.05)

        def saw(text: str) -> bool:
            return any(text in s.message for s in statuses)

        def caught_up(last_s: float) -> bool:
            """The node's diagnostics say it has the pose stamped ``last_s`` (it has caught up)."""
            newest = [
                float(kv.value) for s in statuses[-1:] for kv in s.values if kv.key == "newest_sample_s"
            ]
            return bool(newest) and newest[0] >= last_s - 1.0

        args = ["-p", "use_sim_time:=true", "-p", f"window_s:={WINDOW_S}", "-p", f"period_s:={WINDOW_S}"]
        with node_child(WAVE_ESTIMATOR, args) as child:
            child.wait_for_line(r"wave estimates from ship/pose", 30)

            def ready() -> bool:
                tick(T0_S)
                return saw("no ship/pose received yet") and poses.get_subscription_count() > 0

            assert ros.spin_until(ready, 20), child.describe()
            n = int(WINDOW_S / FROZEN_DT_S)
            frozen = [(T0_S + k * FROZEN_DT_S, 0.0, 0.01, -0.005, yaw) for k in range(1, n + 1)]
            stream_poses(frozen)
            assert ros.spin_until(lambda: caught_up(frozen[-1][0]), 20), child.describe()
            tick(T0_S + WINDOW_S)  # due: one period after the first /clock
            assert ros.spin_until(lambda: saw("missing"), 20), child.describe()
            refusal = next(s for s in statuses if "missing" in s.message)
            assert refusal.level == b"\x02"  # ERROR: the motion data are bad
            assert not estimates

            start = T0_S + WINDOW_S
            columns = (record.time_s, record.heave_m, record.roll_rad, record.pitch_rad, record.yaw_rad)
            moving = [(start + DT_S + t, *rest) for t, *rest in zip(*(c[::2] for c in columns), strict=True)]
            stream_poses(moving)
            assert ros.spin_until(lambda: caught_up(moving[-1][0]), 20), child.describe()
            tick(start + WINDOW_S)
            began = time.monotonic()
            assert ros.spin_until(lambda: bool(estimates), 60), child.describe()
            waited = time.monotonic() - began
            assert ros.spin_until(lambda: saw("ok: "), 5), child.describe()
    (msg,) = estimates
    assert msg.source == "motions" and msg.quality == "ok" and msg.header.frame_id == "world"
    assert msg.header.stamp.sec == pytest.approx(start + WINDOW_S, abs=2.0)  # the window's last sample
    assert msg.significant_wave_height_m == pytest.approx(TRUTH.hs_m, rel=0.15)
    assert msg.peak_period_s == pytest.approx(TRUTH.tp_s, rel=0.1)
    assert abs(math.degrees(wrap_pi(msg.mean_direction_from_rad - FROM_SOUTH_WEST))) < 20.0
    sigmas = [msg.significant_wave_height_sigma_m, msg.peak_period_sigma_s, msg.mean_direction_sigma_rad]
    assert all(0.0 < s < 1.0 for s in sigmas), sigmas
    assert waited < 15.0
