"""The scene node over real DDS: it latches the hull on scene/hull, and scene/markers follows lift/config,
advice and sea_state/estimate published by this test: the load's colour is the advice's (GO green, NO_GO red,
UNKNOWN grey), the rope runs up the load frame's z axis for the rope length, the crane from the lift file's
foundation to the tip, the wave arrow from the side the waves come from.  Expectations from the lift file and
the messages this test sends."""

from __future__ import annotations

import math
import tomllib
from typing import Any

import pytest
from ros_helpers import REPO_ROOT, node_child, ros_node

SCENE = "hooksim_ros.nodes.scene"
LIFT = tomllib.loads(
    (REPO_ROOT / "hooksim_core" / "data" / "case_study_lift.toml").read_text(encoding="utf-8")
)
TIP = [-40.0, 2.0, 48.0]
ROPE_M, MASS_KG = 25.0, 27_000.0  # a 3 m cube at 1000 kg/m^3


def by_ns(array: Any) -> dict[str, Any]:
    return {m.ns: m for m in array.markers}


def points(m: Any) -> list[list[float]]:
    return [[p.x, p.y, p.z] for p in m.points]


def colour_name(m: Any) -> str:
    c = m.color
    if c.g > 0.5 and c.r < 0.5:
        return "green"
    if c.r > 0.5 and c.g < 0.5:
        return "red"
    return "grey" if abs(c.r - c.g) < 0.1 and abs(c.g - c.b) < 0.1 else "other"


def test_scene_markers_follow_lift_advice_and_sea_state() -> None:
    from hooksim_msgs.msg import CapabilityAdvice, LiftConfig, SeaState
    from visualization_msgs.msg import Marker, MarkerArray

    from hooksim_ros.common import LATCHED_QOS, STREAM_QOS

    hulls: list[Any] = []
    scenes: list[Any] = []
    with ros_node("scene_test") as ros:
        configs = ros.node.create_publisher(LiftConfig, "lift/config", LATCHED_QOS)
        advice = ros.node.create_publisher(CapabilityAdvice, "advice", LATCHED_QOS)
        seas = ros.node.create_publisher(SeaState, "sea_state/estimate", STREAM_QOS)
        with node_child(SCENE) as child:
            # Late joiners: subscribed after the node started, and still get both (TRANSIENT_LOCAL).
            assert ros.spin_until(lambda: configs.get_subscription_count() > 0, 20), child.describe()
            ros.node.create_subscription(MarkerArray, "scene/hull", hulls.append, LATCHED_QOS)
            ros.node.create_subscription(MarkerArray, "scene/markers", scenes.append, LATCHED_QOS)
            assert ros.spin_until(lambda: bool(hulls) and bool(scenes), 10), child.describe()
            hull = hulls[0].markers[0]
            assert (hull.type, hull.header.frame_id, hull.frame_locked) == (
                Marker.TRIANGLE_LIST,
                "base_link",
                True,
            )
            assert len(hull.points) % 3 == 0 and len(hull.points) > 1000
            first = by_ns(scenes[-1])
            assert colour_name(first["load"]) == "grey"  # no advice yet
            assert "waves" not in first  # no estimate yet
            assert points(first["crane"])[0] == LIFT["crane_foundation_ship_m"]

            config = LiftConfig(crane_tip_ship_m=TIP, rope_length_m=ROPE_M, load_mass_kg=MASS_KG)
            configs.publish(config)
            assert ros.spin_until(lambda: points(by_ns(scenes[-1])["crane"])[-1] == TIP, 10), child.describe()
            latest = by_ns(scenes[-1])
            assert latest["rope"].header.frame_id == "load"
            assert points(latest["rope"]) == [[0.0, 0.0, 0.0], [0.0, 0.0, ROPE_M]]  # load -> tip
            load = latest["load"]
            assert (load.type, load.header.frame_id) == (Marker.CUBE, "load")
            assert [load.scale.x, load.scale.y, load.scale.z] == [3.0, 3.0, 3.0]

            for status, expected in (
                (CapabilityAdvice.GO, "green"),
                (CapabilityAdvice.NO_GO, "red"),
                (CapabilityAdvice.UNKNOWN, "grey"),
                (CapabilityAdvice.GO, "green"),
            ):
                advice.publish(CapabilityAdvice(status=status, measured_hs_m=1.5))
                assert ros.spin_until(lambda e=expected: colour_name(by_ns(scenes[-1])["load"]) == e, 10), (
                    expected,
                    child.describe(),
                )

            direction = math.radians(-75.0)
            seas.publish(
                SeaState(significant_wave_height_m=2.0, peak_period_s=9.0, mean_direction_from_rad=direction)
            )
            assert ros.spin_until(lambda: "waves" in by_ns(scenes[-1]), 10), child.describe()
            arrow = by_ns(scenes[-1])["waves"]
            (tx, ty, _), (hx, hy, _) = points(arrow)
            assert arrow.header.frame_id == "world" and arrow.type == Marker.ARROW
            assert math.atan2(ty, tx) == pytest.approx(
                direction, abs=1e-6
            )  # the tail on the side they come from
            assert math.atan2(hy - ty, hx - tx) == pytest.approx(direction + math.pi, abs=1e-6)
            assert "Hs 2.0 m" in by_ns(scenes[-1])["waves_text"].text
            assert colour_name(by_ns(scenes[-1])["load"]) == "green"  # unchanged by the estimate
