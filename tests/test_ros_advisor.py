"""The capability advisor node over real DDS: decisions for a table of cases, latched advice for a late
subscriber, a lift without a table (none computable, and computed in the background), parameter
validation."""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
import pytest
from ros_helpers import node_child, ros_node, set_parameters

from hooksim_core.analyses.capability_table import CapabilityTable
from hooksim_core.io.capability_table import write_capability_table
from hooksim_core.model.description import LiftConfig

ADVISOR = "hooksim_ros.nodes.advisor"
LIFT = LiftConfig((-46.0, 1.0, 50.1), 31.0, 85_000.0)
# Ship heading East (yaw 0): waves from the South (-90 deg ENU) are beam seas from starboard (mu 90 deg).
FROM_SOUTH = -math.pi / 2


@pytest.fixture(scope="module")
def table_file(tmp_path_factory) -> str:
    """relative: 2.0 m in beam seas, 3.0 m following/head; absolute 3.5 m; Tp 6 to 10 s; and a "limit
    below" cell for relative at Tp 10 s, mu 270 deg."""
    relative = np.tile([3.0, 2.0, 3.0, 2.0], (3, 1))
    notes = [[[""] * 4 for _ in range(3)] for _ in range(2)]
    relative[2, 3] = math.nan
    notes[0][2][3] = "limit below 0.1 m"
    table = CapabilityTable(
        criteria=(("relative", 0.2), ("absolute", 0.2)),
        peak_period_s=np.array([6.0, 8.0, 10.0]),
        encounter_angle_rad=np.radians([0.0, 90.0, 180.0, 270.0]),
        limiting_hs_m=np.stack([relative, np.full((3, 4), 3.5)]),
        notes=tuple(tuple(tuple(r) for r in c) for c in notes),
        lift_config=LIFT,
    )
    path = tmp_path_factory.mktemp("advisor") / "table.json"
    write_capability_table(table, path)
    return str(path)


def messages():
    from geometry_msgs.msg import PoseStamped
    from hooksim_msgs.msg import CapabilityAdvice, LiftConfig, SeaState

    return CapabilityAdvice, LiftConfig, SeaState, PoseStamped


def qos():
    from hooksim_ros.common import LATCHED_QOS, SENSOR_SUB_QOS, STREAM_QOS

    return LATCHED_QOS, SENSOR_SUB_QOS, STREAM_QOS


def sea_state(hs: float, tp: float, direction: float, stamp_s: float) -> Any:
    from hooksim_ros.common import s_to_stamp

    SeaState = messages()[2]
    msg = SeaState()
    msg.header.stamp = s_to_stamp(stamp_s)
    msg.header.frame_id = "world"
    msg.significant_wave_height_m = hs
    msg.peak_period_s = tp
    msg.mean_direction_from_rad = direction
    msg.spreading_exponent = 10.0
    msg.jonswap_gamma = 3.3
    msg.source = "test"
    return msg


def pose(yaw: float, stamp_s: float | None = None) -> Any:
    """A ship pose with yaw [rad] stamped ``stamp_s`` [s] (default: now)."""
    from hooksim_ros.common import s_to_stamp

    PoseStamped = messages()[3]
    msg = PoseStamped()
    msg.header.stamp = s_to_stamp(time.time() if stamp_s is None else stamp_s)
    msg.header.frame_id = "world"
    msg.pose.orientation.z = math.sin(yaw / 2)
    msg.pose.orientation.w = math.cos(yaw / 2)
    return msg


def lift_config(rope_length_m: float) -> Any:
    LiftConfig = messages()[1]
    msg = LiftConfig()
    msg.header.frame_id = "base_link"
    msg.crane_tip_ship_m = list(LIFT.crane_tip_ship_m)
    msg.rope_length_m = rope_length_m
    msg.load_mass_kg = LIFT.load_mass_kg
    return msg


# (id, Hs [m], Tp [s], direction from (ENU) [rad], age [s], ship yaw [rad], expected status, reason words)
CASES = [
    ("within", 1.0, 8.0, FROM_SOUTH, 1.0, 0.0, "GO", ["GO: Hs 1.00 m within limit 2.00 m", "'relative'"]),
    ("above", 2.5, 8.0, FROM_SOUTH, 1.0, 0.0, "NO_GO", ["exceeds limit 2.00 m", "criterion 'relative'"]),
    # Hysteresis: after NO_GO, 1.95 m (within 2.0 m but not by 0.1 m) stays NO_GO ...
    ("hysteresis-holds", 1.95, 8.0, FROM_SOUTH, 1.0, 0.0, "NO_GO", ["hysteresis margin 0.1 m"]),
    # ... and 1.85 m goes back to GO.
    ("back-to-go", 1.85, 8.0, FROM_SOUTH, 1.0, 0.0, "GO", ["within"]),
    ("head-seas", 2.5, 8.0, 0.0, 1.0, 0.0, "GO", ["limit 3.00 m", "encounter angle 180 deg"]),
    ("stale", 1.0, 8.0, FROM_SOUTH, 400.0, 0.0, "UNKNOWN", ["stale", "limit 300 s"]),
    ("nan", math.nan, 8.0, FROM_SOUTH, 1.0, 0.0, "UNKNOWN", ["not finite"]),
    ("negative", -1.0, 8.0, FROM_SOUTH, 1.0, 0.0, "UNKNOWN", ["negative Hs"]),
    (
        "tp-out-of-range",
        1.0,
        12.0,
        FROM_SOUTH,
        1.0,
        0.0,
        "UNKNOWN",
        ["outside the capability table's periods"],
    ),
    ("limit-below", 0.5, 10.0, math.pi / 2, 1.0, 0.0, "NO_GO", ["limit below 0.1 m"]),
    # Heading West, waves from the South are beam seas from port (mu 270 deg): the same limit-below cell.
    ("yaw-from-pose", 0.5, 10.0, FROM_SOUTH, 1.0, math.pi, "NO_GO", ["encounter angle 270 deg"]),
]


def test_advisor_over_dds(table_file: str) -> None:
    """One advisor (heartbeat 60 s, so that every advice answers something we did; heading window 0: the
    heading is the yaw of the pose at the estimate's stamp; a table function that does not exist):

    1. the decisions for the table of cases, each from an estimate published over DDS;
    2. a late subscriber gets the latched advice at once;
    3. a lift configuration without a table: not GO, saying it cannot compute one; back to the table's lift;
    4. bad parameters are refused with the reason and the advisor runs on; a good one is taken.
    """
    CapabilityAdvice, LiftConfig, SeaState, PoseStamped = messages()
    latched, sensor, stream = qos()
    names = {CapabilityAdvice.UNKNOWN: "UNKNOWN", CapabilityAdvice.GO: "GO", CapabilityAdvice.NO_GO: "NO_GO"}
    received: list[Any] = []
    args = ["-p", f"table_file:={table_file}", "-p", "publish_period_s:=60.0", "-p", "heading_window_s:=0."]
    args += ["-p", "table_function:=hooksim_no_such_module:capability_table"]
    with ros_node("advisor_test") as ros:
        ros.node.create_subscription(CapabilityAdvice, "advice", received.append, latched)
        estimates = ros.node.create_publisher(SeaState, "sea_state/estimate", stream)
        poses = ros.node.create_publisher(PoseStamped, "ship/pose", stream)
        configs = ros.node.create_publisher(LiftConfig, "lift/config", latched)
        with node_child(ADVISOR, args) as child:
            # The advisor publishes at once: no estimate yet.
            assert ros.spin_until(lambda: bool(received), 20), child.describe()
            assert received[0].status == CapabilityAdvice.UNKNOWN
            assert "no sea-state estimate" in received[0].reason
            assert ros.spin_until(lambda: estimates.get_subscription_count() > 0, 10), child.describe()
            assert ros.spin_until(lambda: poses.get_subscription_count() > 0, 10), child.describe()

            # 1. Decisions.
            for case_id, hs, tp, direction, age, yaw, status, words in CASES:
                # The pose at the estimate's stamp (the advisor takes the heading at that time), then the
                # estimate; the advice that answers it carries its Hs (NaN compares unequal: match by isnan).
                stamp = time.time() - age
                for _ in range(3):
                    poses.publish(pose(yaw, stamp))
                    ros.spin_for(0.05)
                received.clear()
                estimates.publish(sea_state(hs, tp, direction, stamp))

                def answers(m: Any, hs: float = hs) -> bool:
                    return (math.isnan(m.measured_hs_m) and math.isnan(hs)) or m.measured_hs_m == hs

                assert ros.spin_until(lambda: any(answers(m) for m in received), 10), (
                    f"{case_id}: no advice for Hs {hs}\n{child.describe()}"
                )
                advice = next(m for m in received if answers(m))
                assert names[advice.status] == status, f"{case_id}: {advice.reason}"
                for word in words:
                    assert word in advice.reason, f"{case_id}: {advice.reason}"
                assert list(advice.criteria) == ["relative", "absolute"]
                if case_id == "within":
                    assert list(advice.limiting_hs_m) == pytest.approx([2.0, 3.5])
                    assert advice.utilisation == pytest.approx(0.5)
                    assert advice.governing_criterion == "relative"
                    assert advice.encounter_angle_rad == pytest.approx(math.pi / 2)
                    assert advice.best_limiting_hs_m == pytest.approx(3.0)
                    assert advice.header.frame_id == "world"

            # 2. A late subscriber gets the last advice at once (latched), with no new publication.
            time.sleep(0.5)
            late: list[Any] = []
            ros.node.create_subscription(CapabilityAdvice, "advice", late.append, latched)
            assert ros.spin_until(lambda: bool(late), 5), child.describe()
            assert late[0].reason == received[-1].reason and len(late) == 1

            # 3. A lift configuration without a table: the advisor cannot compute one (its table function
            # does not exist) and says so; not GO.  Then the table's lift again.
            late.clear()
            configs.publish(lift_config(20.0))
            assert ros.spin_until(lambda: any("rope 20.0 m" in m.reason for m in late), 10), child.describe()
            advice = next(m for m in late if "rope 20.0 m" in m.reason)
            assert advice.status == CapabilityAdvice.UNKNOWN
            assert "none can be computed" in advice.reason and "hooksim_no_such_module" in advice.reason
            late.clear()
            configs.publish(lift_config(31.0))
            assert ros.spin_until(lambda: any("rope" not in m.reason for m in late), 10), child.describe()

            # 4. Parameters.
            bad = set_parameters(ros, "capability_advisor", {"alpha_factor": 1.5, "hysteresis_m": -1.0})
            assert [r.successful for r in bad] == [False, False]
            assert "alpha_factor" in bad[0].reason and "out of range" in bad[0].reason
            good = set_parameters(ros, "capability_advisor", {"alpha_factor": 0.5})
            assert good[0].successful, good[0].reason
            received.clear()
            estimates.publish(sea_state(1.5, 8.0, FROM_SOUTH, time.time()))
            assert ros.spin_until(lambda: any(m.measured_hs_m == 1.5 for m in received), 10), child.describe()
            advice = next(m for m in received if m.measured_hs_m == 1.5)
            assert (
                advice.status == CapabilityAdvice.NO_GO
                and "alpha 0.5 x limit 2.00 m = 1.00 m" in advice.reason
            )
            assert child.process.poll() is None


def test_advisor_with_a_missing_table_function_says_so(tmp_path) -> None:
    CapabilityAdvice = messages()[0]
    latched = qos()[0]
    with ros_node("advisor_compute_test") as ros:
        received: list[Any] = []
        ros.node.create_subscription(CapabilityAdvice, "advice", received.append, latched)
        args = ["-p", "table_file:=''", "-p", "table_function:=hooksim_no_such_module:capability_table"]
        with node_child(ADVISOR, args) as child:
            assert ros.spin_until(lambda: bool(received), 20), child.describe()
            assert received[-1].status == CapabilityAdvice.UNKNOWN
            assert "none can be computed" in received[-1].reason
            assert "hooksim_no_such_module" in received[-1].reason


def test_advisor_computes_a_table_for_a_new_lift_in_the_background(table_file: str) -> None:
    """A lift without a table: UNKNOWN while the table function runs (with its progress), then the new
    table is used (here a flat 2.5 m, so Hs 2.2 m goes from NO_GO on the 2.0 m table to GO)."""
    from ros_helpers import REPO_ROOT

    CapabilityAdvice, LiftConfig, SeaState, PoseStamped = messages()
    latched, _, stream = qos()
    received: list[Any] = []
    args = [
        "-p",
        f"table_file:={table_file}",
        "-p",
        "table_function:=advisor_fake_table:capability_table",
        "-p",
        "publish_period_s:=0.1",
    ]
    env = {"PYTHONPATH": str(REPO_ROOT / "tests")}
    with ros_node("advisor_background_test") as ros:
        ros.node.create_subscription(CapabilityAdvice, "advice", received.append, latched)
        estimates = ros.node.create_publisher(SeaState, "sea_state/estimate", stream)
        poses = ros.node.create_publisher(PoseStamped, "ship/pose", stream)
        configs = ros.node.create_publisher(LiftConfig, "lift/config", latched)
        with node_child(ADVISOR, args, env=env) as child:
            assert ros.spin_until(lambda: estimates.get_subscription_count() > 0, 20), child.describe()
            assert ros.spin_until(lambda: poses.get_subscription_count() > 0, 10), child.describe()
            ros.node.create_timer(0.1, lambda: poses.publish(pose(0.0)))  # heading East, all along
            ros.spin_for(0.5)
            estimates.publish(sea_state(2.2, 8.0, FROM_SOUTH, time.time()))
            assert ros.spin_until(lambda: received and received[-1].status == CapabilityAdvice.NO_GO, 10)
            configs.publish(lift_config(20.0))
            assert ros.spin_until(lambda: "computing" in received[-1].reason, 10), child.describe()
            assert received[-1].status == CapabilityAdvice.UNKNOWN
            assert ros.spin_until(lambda: received[-1].status == CapabilityAdvice.GO, 10), child.describe()
            seen = [m.reason for m in received]
            assert any(r.endswith("%") and "background" in r for r in seen)
            assert "limit 2.50 m" in received[-1].reason
            child.wait_for_line(r"capability table computed in", 5)


def test_advisor_on_sim_time_waits_for_the_clock(table_file: str) -> None:
    """use_sim_time without /clock yet: UNKNOWN saying so (not "stamped in the future"); with /clock the
    estimate is judged on it."""
    from rosgraph_msgs.msg import Clock

    from hooksim_ros.common import s_to_stamp

    CapabilityAdvice, _, SeaState, PoseStamped = messages()
    latched, _, stream = qos()
    received: list[Any] = []
    args = ["-p", f"table_file:={table_file}", "-p", "use_sim_time:=true", "-p", "heading_window_s:=0."]
    with ros_node("advisor_sim_time_test") as ros:
        ros.node.create_subscription(CapabilityAdvice, "advice", received.append, latched)
        estimates = ros.node.create_publisher(SeaState, "sea_state/estimate", stream)
        poses = ros.node.create_publisher(PoseStamped, "ship/pose", stream)
        clock = ros.node.create_publisher(Clock, "/clock", 10)
        with node_child(ADVISOR, args) as child:
            assert ros.spin_until(lambda: estimates.get_subscription_count() > 0, 20), child.describe()
            assert ros.spin_until(lambda: clock.get_subscription_count() > 0, 10), child.describe()
            assert ros.spin_until(lambda: poses.get_subscription_count() > 0, 10), child.describe()
            sim_s = 1000.0
            for _ in range(3):
                poses.publish(pose(0.0, sim_s))
                ros.spin_for(0.05)
            estimates.publish(sea_state(1.0, 8.0, FROM_SOUTH, sim_s))
            assert ros.spin_until(lambda: any(m.measured_hs_m == 1.0 for m in received), 10)
            waiting = [m for m in received if "waiting for /clock" in m.reason]
            assert waiting and all(m.status == CapabilityAdvice.UNKNOWN for m in waiting)
            assert not any("future" in m.reason for m in received)

            def tick() -> None:
                message = Clock()
                message.clock = s_to_stamp(sim_s + 1.0)
                clock.publish(message)

            ros.node.create_timer(0.05, tick)
            assert ros.spin_until(lambda: received[-1].status == CapabilityAdvice.GO, 10), received[-1].reason
            assert received[-1].header.stamp.sec == int(sim_s + 1.0)


def test_a_table_marked_placeholder_is_used_with_a_warning_on_diagnostics(table_file: str, tmp_path) -> None:
    import dataclasses

    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

    from hooksim_core.io.capability_table import read_capability_table

    table = read_capability_table(table_file)
    marked = tmp_path / "placeholder.json"
    write_capability_table(dataclasses.replace(table, provenance={"placeholder": True}), marked)
    statuses: list[Any] = []
    with ros_node("advisor_placeholder_test") as ros:
        ros.node.create_subscription(
            DiagnosticArray, "/diagnostics", lambda m: statuses.extend(m.status), qos()[2]
        )
        with node_child(ADVISOR, ["-p", f"table_file:={marked}"]) as child:
            assert ros.spin_until(lambda: any("advisor" in s.name for s in statuses), 20), child.describe()
            status = next(s for s in statuses if "advisor" in s.name)
            assert status.level == DiagnosticStatus.WARN
            assert "PLACEHOLDER" in status.message and "not for real lifts" in status.message
            assert child.wait_for_line("is a hand-made PLACEHOLDER", 10)
