"""The sea-state source node over real DDS: estimates from the built-in scenario at the period, and from
the simulator's latched true sea state with bias and latency."""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
import pytest
from ros_helpers import node_child, ros_node
from test_ros_advisor import messages, qos, sea_state

SEA_STATE = "hooksim_ros.nodes.sea_state"


def test_sea_state_source_from_the_scenario_and_from_the_true_sea_state() -> None:
    """Scenario mode: estimates at the period, values of the built-in scenario at its start.  True mode:
    the latched true sea state plus the configured bias, delayed by the latency."""
    _, _, SeaState, _ = messages()
    latched, sensor, _ = qos()
    got: list[tuple[float, Any]] = []
    with ros_node("sea_state_test") as ros:
        ros.node.create_subscription(
            SeaState, "sea_state/estimate", lambda m: got.append((time.monotonic(), m)), sensor
        )
        with node_child(SEA_STATE, ["-p", "period_s:=0.25"]) as child:
            assert ros.spin_until(lambda: len(got) >= 6, 20), child.describe()
        first = got[0][1]
        assert first.significant_wave_height_m == pytest.approx(0.8, abs=0.01)
        assert first.peak_period_s == pytest.approx(7.0, abs=0.01)
        assert first.mean_direction_from_rad == pytest.approx(math.radians(-80), abs=0.01)
        assert first.header.frame_id == "world" and "scenario" in first.source
        gaps = np.diff([t for t, _ in got[1:]])
        assert np.median(gaps) == pytest.approx(0.25, abs=0.08)

        got.clear()
        true_pub = ros.node.create_publisher(SeaState, "sea_state/true", latched)
        true_pub.publish(sea_state(2.0, 9.0, 1.0, time.time()))
        args = [
            "-p",
            "source:=simulator",
            "-p",
            "period_s:=0.2",
            "-p",
            "latency_s:=1.0",
            "-p",
            "hs_bias_m:=0.25",
        ]
        with node_child(SEA_STATE, args) as child:
            child.wait_for_line(r"sea-state estimates from sea_state/true", 20)
            started = time.monotonic()
            assert ros.spin_until(lambda: len(got) >= 3, 20), child.describe()
        first_at, msg = got[0]
        assert first_at - started >= 0.9  # the latency
        assert msg.significant_wave_height_m == pytest.approx(2.25)
        assert msg.peak_period_s == pytest.approx(9.0)
        age = time.time() - (msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec)
        assert age > 0.9  # stamped at the measurement, published a second later


def test_a_clock_that_jumps_over_several_periods_gets_an_estimate_for_each() -> None:
    """With use_sim_time, /clock jumps by 5 periods at once (a coarse /clock on a busy machine): the source
    measures every period it passed, each stamped at its own time, not only the last."""
    from rclpy.qos import QoSProfile
    from rosgraph_msgs.msg import Clock

    _, _, SeaState, _ = messages()
    _, sensor, _ = qos()
    stamps: list[float] = []
    with ros_node("sea_state_clock_test") as ros:
        estimates = ros.node.create_subscription(
            SeaState,
            "sea_state/estimate",
            lambda m: stamps.append(m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec),
            sensor,
        )
        clock = ros.node.create_publisher(Clock, "/clock", QoSProfile(depth=10))

        def tick(t_s: float) -> None:
            msg = Clock()
            msg.clock.sec = int(t_s)
            clock.publish(msg)

        args = ["-p", "use_sim_time:=true", "-p", "period_s:=60.0"]
        with node_child(SEA_STATE, args) as child:
            child.wait_for_line(r"sea-state estimates from", 20)

            # The clock stands still at 1000 s until the estimate comes: its one estimate is lost if it is
            # published before this subscription is matched (best effort), so wait for both matches first.
            def matched() -> bool:
                return estimates.get_publisher_count() > 0 and clock.get_subscription_count() > 0

            assert ros.spin_until(matched, 20), child.describe()
            assert ros.spin_until(lambda: (tick(1000.0), bool(stamps))[1], 20), child.describe()
            tick(1300.0)
            assert ros.spin_until(lambda: (tick(1300.0), len(stamps) >= 6)[1], 10), child.describe()
    assert stamps[:6] == pytest.approx([1000.0, 1060.0, 1120.0, 1180.0, 1240.0, 1300.0])
