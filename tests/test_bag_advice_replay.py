"""The sample bag as a regression test of the advisor: replay the recorded sea-state estimates, ship poses and
lift configuration of ``bags/demo.mcap`` (with its /clock) into a fresh capability advisor over real DDS and
get the recorded advice back, message for message.

The advisor answers every estimate at once and then, as a heartbeat, once a second of wall time.  How many
heartbeats fall between two estimates depends on the machine's speed, and so does the first answer when
the advisor's clock lags (UNKNOWN until its first /clock: in the demo's recording, with older code, "stamped
in the future").  What the
advisor settles on for an estimate does not: its heading is taken at the estimate's stamp.  So both
sequences are reduced to the last advice on each estimate (an advice carries its estimate's Hs and Tp) and
compared field for field, bit for bit.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from ros_helpers import REPO_ROOT, node_child, python_child, ros_node

from hooksim_ros.demo import demo_parameters

BAG = REPO_ROOT / "bags" / "demo.mcap"
INPUTS = ("/sea_state/estimate", "/ship/pose", "/lift/config")
PLAYER = "import sys\nfrom hooksim_ros.commands.bag import main\nsys.exit(main(sys.argv[1:]))\n"
# A quarter of the demo's speed: the demo's stale_after_s (600 s) is then 6 s of wall time (at 800x a loaded
# machine made estimates stale before they were answered), and the 2 Hz poses come at 200 per second.  At
# 400x a cold CI machine's advisor lost an answer (109 of 110), and at 200x a machine busy with a benchmark
# beside the tests did too: the advisor takes the estimates best effort (REP-2003), and under a flood of
# poses Fast DDS dropped one.
RATE = 100.0


def _key(advice: Any) -> tuple[float | None, float | None]:
    """The estimate an advice answers (None for NaN: before the first estimate)."""
    hs, tp = advice.measured_hs_m, advice.measured_tp_s
    return (None if math.isnan(hs) else hs, None if math.isnan(tp) else tp)


def answers_to_estimates(advice: list[Any]) -> list[Any]:
    """The last advice on each estimate, in order (one per run of advice with the same Hs and Tp).  The
    advice from before the first estimate is left out: it tells how the replaying graph started (before
    its /clock: "waiting for /clock"), not what the log holds."""
    out: list[Any] = []
    for message in advice:
        if _key(message) == (None, None):
            continue
        if out and _key(message) == _key(out[-1]):
            out[-1] = message
        else:
            out.append(message)
    return out


def _fields(advice: Any) -> dict[str, Any]:
    """Everything but the header stamp (the advisor's clock at publication), NaN as None."""

    def plain(value: Any) -> Any:
        if isinstance(value, float):
            return None if math.isnan(value) else value
        if not isinstance(value, str) and hasattr(value, "__len__"):
            return [plain(v) for v in value]
        return value

    names = (
        "status",
        "measured_hs_m",
        "measured_tp_s",
        "criteria",
        "limiting_hs_m",
        "utilisation",
        "governing_criterion",
        "encounter_angle_rad",
        "best_ship_yaw_rad",
        "best_encounter_angle_rad",
        "best_limiting_hs_m",
        "reason",
    )
    return {name: plain(getattr(advice, name)) for name in names} | {"frame_id": advice.header.frame_id}


def recorded_advice() -> list[Any]:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    with BAG.open("rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        # File order is the order the recorder received them in: the advisor's publication order.
        return [m for *_, m in reader.iter_decoded_messages(topics=["/advice"], log_time_order=False)]


def test_replaying_the_demo_bag_into_a_fresh_advisor_gives_the_recorded_advice(tmp_path: Path) -> None:
    from hooksim_msgs.msg import CapabilityAdvice
    from rclpy.qos import QoSProfile

    from hooksim_ros.common import LATCHED_QOS

    expected = answers_to_estimates(recorded_advice())
    assert len(expected) > 50, "the demo bag should hold many answered estimates"
    assert [m.status for m in expected[:1]] == [CapabilityAdvice.GO]
    assert {m.status for m in expected} == {CapabilityAdvice.GO, CapabilityAdvice.NO_GO}

    # The demo's advisor parameters (its section of the demo's parameter file).
    params = tmp_path / "demo.yaml"
    params.write_text(demo_parameters(RATE, 7200.0, 2.0, 0.0), encoding="utf-8")
    received: list[Any] = []
    with ros_node("bag_advice_replay_test") as ros:
        # Latched, with room for a burst of answers while this process is busy.
        history = QoSProfile(
            depth=1000, reliability=LATCHED_QOS.reliability, durability=LATCHED_QOS.durability
        )
        ros.node.create_subscription(CapabilityAdvice, "advice", received.append, history)
        with node_child("hooksim_ros.nodes.advisor", ["--params-file", str(params)]) as advisor:
            assert ros.spin_until(lambda: bool(received), 30), advisor.describe()
            args = ["replay", str(BAG), "--clock", "--rate", str(RATE), "--topics", *INPUTS]
            args += ["--wait-for-subscribers", "20", "--delay", "0.5"]
            with python_child(PLAYER, args, name="player") as player:
                assert ros.spin_until(lambda: player.process.poll() is not None, 120), player.describe()
                assert player.wait(10) == 0, player.describe()
            # The last answers (a busy advisor lags behind the player).
            ros.spin_until(lambda: len(answers_to_estimates(received)) >= len(expected), 10)
            assert advisor.process.poll() is None, advisor.describe()

    assert received[0].status == CapabilityAdvice.UNKNOWN  # a fresh advisor: no estimate yet
    replayed = answers_to_estimates(received)
    assert len(replayed) == len(expected), (len(replayed), len(expected))
    for i, (want, got) in enumerate(zip(expected, replayed, strict=True)):
        assert _fields(got) == _fields(want), f"answer {i} differs"
