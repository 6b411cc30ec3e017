"""``hooksim up``: the suite as separate processes; they exchange messages; Ctrl-C (SIGINT) ends all of them
cleanly and leaves no Fast DDS shared memory behind."""

from __future__ import annotations

import os
import re
import signal
import time
from typing import Any

import pytest
from cli_helpers import hooksim
from ros_helpers import python_child, ros_node, shm_base, shm_segments, shm_segments_in_use

UP = "import sys; from hooksim_core.cli import main; sys.exit(main(sys.argv[1:]))"

PARAMS = """\
simulator:
  ros__parameters:
    hs_m: 0.5
    tp_s: 8.0
    wave_direction_from_deg: -90.0
    output_rate_hz: 10.0
sea_state_source:
  ros__parameters:
    source: simulator
    period_s: 0.5
capability_advisor:
  ros__parameters:
    publish_period_s: 0.5
"""


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def test_up_starts_the_suite_exchanges_and_stops_cleanly_on_sigint(tmp_path) -> None:
    from hooksim_msgs.msg import CapabilityAdvice

    from hooksim_ros.common import LATCHED_QOS

    params = tmp_path / "suite.yaml"
    params.write_text(PARAMS, encoding="utf-8")
    shm_before = shm_segments()
    advice: list[Any] = []
    with ros_node("up_test") as ros:
        ros.node.create_subscription(CapabilityAdvice, "advice", advice.append, LATCHED_QOS)
        with python_child(UP, ["up", "--params", str(params)], name="hooksim up") as up:
            pids = {}
            for name in ("simulator", "sea-state", "advisor"):
                m = up.wait_for_line(rf"\[up\] started {name} \(pid (\d+)\)", 20)
                pids[name] = int(m.group(1))

            # The chain works across the processes: simulator (sea_state/true, ship/pose) -> sea-state
            # source (sea_state/estimate) -> advisor (advice).  Hs 0.5 m in beam seas from starboard
            # (waves from the South, ship heading East), Tp 8 s: within the case-study table's limit (0.86 m).
            # (The first advice may still lack the ship's heading: the heartbeat brings the next.)
            def answered() -> bool:
                return any(
                    m.measured_hs_m == pytest.approx(0.5) and m.status == CapabilityAdvice.GO for m in advice
                )

            assert ros.spin_until(answered, 30), up.describe() + "\n" + "\n".join(m.reason for m in advice)
            last = next(m for m in reversed(advice) if m.measured_hs_m == pytest.approx(0.5))
            assert last.status == CapabilityAdvice.GO, last.reason
            assert last.encounter_angle_rad == pytest.approx(1.5708, abs=0.05)
            assert all(alive(pid) for pid in pids.values())

            start = time.monotonic()
            up.process.send_signal(signal.SIGINT)
            assert up.wait(20) == 0, up.describe()
            stopped_in = time.monotonic() - start
            output = up.output()
    assert "[up] stopping (signal)" in output
    assert re.search(r"exit codes: simulator 0, sea-state 0, advisor 0", output), output
    assert "fastdds shm clean: done" in output
    assert stopped_in < 15.0
    assert not any(alive(pid) for pid in pids.values())
    # No shared memory of the suite's processes left: every new segment still there is in use by a live
    # process (this test's own node has gone too, so in practice none is left).
    in_use = shm_segments_in_use()
    left = {n for n in shm_segments() - shm_before if shm_base(n) not in in_use}
    assert not left, left


def test_up_refuses_a_missing_parameter_file(tmp_path) -> None:
    with python_child(UP, ["up", "--params", str(tmp_path / "nope.yaml")], name="hooksim up") as up:
        assert up.wait(20) == 2
        assert "parameter file not found" in up.output()


def test_demo_runs_the_suite_and_prints_the_advice_timeline() -> None:
    """A short ``hooksim demo`` (the first 10 simulated minutes: the weather is still fine)."""
    with python_child(UP, ["demo", "--duration", "600", "--time-scale", "400"], name="hooksim demo") as demo:
        assert demo.wait(60) == 0, demo.describe()
        output = demo.output()
    # (The advisor's first advice, UNKNOWN before any estimate, is seen only if this process matched it
    # before the first estimate came.)
    assert re.search(r"00:0\d  GO       GO: Hs 0\.\d\d m within limit", output), output
    assert re.search(r"00:10  end      600 s simulated", output), output
    assert re.search(r"advice went (UNKNOWN -> )?GO$", output, re.M), output
    assert "recording: off" in output


@pytest.mark.parametrize(
    "name, words", [("exists.mcap", "exists already"), ("no/such/dir/x.mcap", "does not exist")]
)
def test_demo_refuses_a_record_file_it_cannot_write_before_starting(
    tmp_path: Any, name: str, words: str
) -> None:
    (tmp_path / "exists.mcap").write_bytes(b"")
    result = hooksim("demo", "--record", str(tmp_path / name), check=False)
    assert result.returncode == 2, result.stderr
    assert words in result.stderr and "Traceback" not in result.stderr
    assert "sim time" not in result.stdout  # no suite was started
