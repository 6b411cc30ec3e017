"""Benchmark of the ROS 2 suite (issue 8): real processes over real DDS on loopback.

Reports
-------
1. CPU share of the simulator at 20 Hz in real time (time_scale 1): its process CPU time over wall time,
   with a best-effort subscriber to every stream, without and with /tf subscribed too (the simulator
   publishes /tf only while someone subscribes).  Target: < 5 % of a core.
2. The highest time_scale it sustains at 20 Hz output: first flat out (time_scale 10000, the achieved
   real-time factor is its throughput): without subscribers (it then skips the messages), with ship/pose
   taken by a Python subscriber (as the advisor does), and with a passive subscriber to every stream (DDS
   delivers everything; no Python callback competes); then confirmation runs with every stream subscribed
   at 90 % of that, at 100x, and at 300x (the demo's highest time scale) without and with /tf, with the
   overrun count (0 = sustained); and the demo's 400x at 2 Hz output, without and with /tf.  Target: >= 100x.
3. The advisor's latency from a sea-state message to the advice: one process publishes an estimate and
   receives the advice it causes (two DDS hops plus the decision).  Target: < 20 ms.

The ROS domain is taken like the test suite does (a free domain 1..100 with the same lock files), discovery
stays on localhost, logs go to build/ros_log.

Run: .venv/bin/python benchmarks/bench_ros.py [--json] [--seconds 10]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import statistics
import subprocess
import sys
import time

from _ros_common import child_process, cpu_seconds, isolate_ros


def node_process(module: str, *params: str):
    args = [sys.executable, "-m", module, "--ros-args"]
    for p in params:
        args += ["-p", p]
    return child_process(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


class Probe:
    """An rclpy node in this process with best-effort subscribers to the simulator's streams and its
    diagnostics."""

    def __init__(self, name: str) -> None:
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray

        from hooksim_ros.common import SENSOR_SUB_QOS

        self.rclpy = rclpy
        self.node = rclpy.create_node(name)
        self.counts: dict[str, int] = {}
        self.diagnostics: dict[str, dict[str, str]] = {}
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diag, SENSOR_SUB_QOS)

    def subscribe_streams(self, only: tuple[str, ...] | None = None, tf: bool = False) -> None:
        from hooksim_ros.common import SENSOR_SUB_QOS

        for topic, kind in stream_types(tf):
            if only is not None and topic not in only:
                continue
            self.counts[topic] = 0
            self.node.create_subscription(kind, topic, lambda _m, t=topic: self._count(t), SENSOR_SUB_QOS)

    def _count(self, topic: str) -> None:
        self.counts[topic] += 1

    def _on_diag(self, msg) -> None:
        for status in msg.status:
            self.diagnostics[status.name.split(":")[0]] = {kv.key: kv.value for kv in status.values}

    def spin(self, seconds: float, until=None) -> bool:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.rclpy.spin_once(self.node, timeout_sec=0.02)
            if until is not None and until():
                return True
        return until is None

    def close(self) -> None:
        self.node.destroy_node()


def stream_types(tf: bool) -> list[tuple[str, type]]:
    """(topic, message class) of the simulator's six streams, and /tf with ``tf``."""
    from geometry_msgs.msg import PointStamped, PoseStamped, TwistStamped, WrenchStamped
    from hooksim_msgs.msg import LoadState
    from sensor_msgs.msg import Imu
    from tf2_msgs.msg import TFMessage

    streams: list[tuple[str, type]] = [
        ("ship/pose", PoseStamped),
        ("ship/twist", TwistStamped),
        ("ship/imu", Imu),
        ("load/state", LoadState),
        ("load/position", PointStamped),
        ("crane/moment", WrenchStamped),
    ]
    return streams + [("/tf", TFMessage)] if tf else streams


def simulator_values(probe: Probe) -> dict[str, str]:
    return probe.diagnostics.get("simulator", {})


def bench_cpu_real_time(seconds: float, tf: bool) -> dict:
    probe = Probe("bench_cpu")
    probe.subscribe_streams(tf=tf)
    try:
        with node_process("hooksim_ros.nodes.simulator", "time_scale:=1.0", "output_rate_hz:=20.0") as sim:
            assert probe.spin(60, lambda: probe.counts["ship/pose"] > 40), "no ship/pose from the simulator"
            probe.spin(2.0)  # settle
            c0, t0, n0 = cpu_seconds(sim.pid), time.monotonic(), probe.counts["ship/pose"]
            probe.spin(seconds)
            c1, t1, n1 = cpu_seconds(sim.pid), time.monotonic(), probe.counts["ship/pose"]
    finally:
        probe.close()
    return {
        "cpu_fraction_of_a_core": (c1 - c0) / (t1 - t0),
        "received_pose_rate_hz": (n1 - n0) / (t1 - t0),
        "wall_s": t1 - t0,
    }


# A process subscribed (best effort) to every stream that never takes a message: DDS still delivers every
# sample into its reader caches, so the simulator pays the full cost of publishing all streams, while no
# Python callback in a subscriber competes for the CPU.
PASSIVE_SUBSCRIBER = """
import sys, time, rclpy
sys.path.insert(0, sys.argv[2])
from bench_ros import stream_types
from hooksim_ros.common import SENSOR_SUB_QOS
rclpy.init()
node = rclpy.create_node("bench_passive_subscriber")
for topic, kind in stream_types(sys.argv[1] == "tf"):
    node.create_subscription(kind, topic, lambda m: None, SENSOR_SUB_QOS)
try:
    while True:
        time.sleep(1.0)
except KeyboardInterrupt:
    pass
finally:
    node.destroy_node()
    rclpy.try_shutdown()
"""


@contextlib.contextmanager
def passive_subscriber(enabled: bool, tf: bool):
    if not enabled:
        yield None
        return
    here = os.path.dirname(os.path.abspath(__file__))  # for the child's import of stream_types
    args = [sys.executable, "-c", PASSIVE_SUBSCRIBER, "tf" if tf else "streams", here]
    with child_process(args) as process:
        yield process


def run_at(time_scale: float, seconds: float, subscribers: str, output_rate_hz: float = 20.0) -> dict:
    """subscribers: "none" (the simulator then skips building the messages), "pose" (ship/pose taken in
    this process, as the advisor does), "all" (a passive subscriber to every stream), "all+tf" (and /tf)."""
    probe = Probe("bench_rtf")
    if subscribers == "pose":
        probe.subscribe_streams(only=("ship/pose",))
    try:
        params = (f"time_scale:={time_scale}", f"output_rate_hz:={output_rate_hz}")
        with (
            passive_subscriber(subscribers.startswith("all"), subscribers == "all+tf"),
            node_process("hooksim_ros.nodes.simulator", *params) as sim,
        ):
            assert probe.spin(60, lambda: "real_time_factor" in simulator_values(probe)), "no diagnostics"
            probe.spin(2.0)
            first = dict(simulator_values(probe))
            c0, t0 = cpu_seconds(sim.pid), time.monotonic()
            probe.spin(seconds)
            last = dict(simulator_values(probe))
            c1, t1 = cpu_seconds(sim.pid), time.monotonic()
    finally:
        probe.close()
    sim_advance = float(last["sim_time_s"]) - float(first["sim_time_s"])
    return {
        "time_scale": time_scale,
        "output_rate_hz": output_rate_hz,
        "achieved_real_time_factor": sim_advance / (t1 - t0),
        "overruns_during": int(last["overruns"]) - int(first["overruns"]),
        "cpu_fraction_of_a_core": (c1 - c0) / (t1 - t0),
        "subscribers": subscribers,
    }


def bench_advisor_latency(samples: int) -> dict:
    import math

    from hooksim_msgs.msg import CapabilityAdvice, SeaState

    from hooksim_ros.common import LATCHED_QOS, STREAM_QOS, s_to_stamp

    probe = Probe("bench_advisor")
    received: list[tuple[float, float]] = []  # (arrival, measured_hs_m)
    probe.node.create_subscription(
        CapabilityAdvice,
        "advice",
        lambda m: received.append((time.perf_counter(), m.measured_hs_m)),
        LATCHED_QOS,
    )
    publisher = probe.node.create_publisher(SeaState, "sea_state/estimate", STREAM_QOS)
    latencies, compute = [], []
    try:
        with node_process("hooksim_ros.nodes.advisor", "publish_period_s:=60.0"):
            assert probe.spin(60, lambda: publisher.get_subscription_count() > 0 and received), (
                "advisor not up"
            )
            probe.spin(1.0)
            for i in range(samples):
                hs = 1.0 + 0.001 * i
                msg = SeaState()
                msg.header.stamp = s_to_stamp(time.time())
                msg.significant_wave_height_m, msg.peak_period_s = hs, 9.0
                msg.mean_direction_from_rad = -math.pi / 2
                msg.spreading_exponent, msg.jonswap_gamma = 10.0, 3.3
                sent = time.perf_counter()
                publisher.publish(msg)
                assert probe.spin(5, lambda hs=hs: any(abs(v - hs) < 1e-9 for _, v in received)), "no advice"
                arrival = next(t for t, v in received if abs(v - hs) < 1e-9)
                latencies.append(arrival - sent)
                probe.spin(0.05)
            probe.spin(1.5)  # one more diagnostics message
            values = probe.diagnostics.get("capability_advisor", {})
            if "advice_compute_ms" in values:
                compute.append(float(values["advice_compute_ms"]))
    finally:
        probe.close()
    latencies.sort()
    return {
        "samples": samples,
        "median_ms": 1e3 * statistics.median(latencies),
        "p95_ms": 1e3 * latencies[int(0.95 * (len(latencies) - 1))],
        "max_ms": 1e3 * latencies[-1],
        "advisor_compute_ms": compute[-1] if compute else None,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="measurement window per run [s]")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    domain = isolate_ros()
    import rclpy

    rclpy.init()
    try:
        load = os.getloadavg()
        results = {"ros_domain": domain, "cpus": os.cpu_count(), "load_average_1min_at_start": load[0]}
        results["real_time_20hz"] = bench_cpu_real_time(args.seconds, tf=False)
        results["real_time_20hz_with_tf"] = bench_cpu_real_time(args.seconds, tf=True)
        results["flat_out_no_subscriber"] = run_at(10000.0, args.seconds / 2, "none")
        results["flat_out_pose_subscriber"] = run_at(10000.0, args.seconds / 2, "pose")
        results["flat_out_all_streams"] = run_at(10000.0, args.seconds / 2, "all")
        sustained = 0.9 * results["flat_out_all_streams"]["achieved_real_time_factor"]
        results["confirm_at_90_percent"] = run_at(round(sustained, -1), args.seconds, "all")
        results["confirm_at_100x"] = run_at(100.0, args.seconds, "all")
        results["confirm_at_300x"] = run_at(300.0, args.seconds, "all")
        results["confirm_at_300x_with_tf"] = run_at(300.0, args.seconds, "all+tf")
        results["demo_400x_2hz"] = run_at(400.0, args.seconds, "all", output_rate_hz=2.0)
        results["demo_400x_2hz_with_tf"] = run_at(400.0, args.seconds, "all+tf", output_rate_hz=2.0)
        results["advisor_latency"] = bench_advisor_latency(50)
        results["load_average_1min_at_end"] = os.getloadavg()[0]
    finally:
        rclpy.try_shutdown()
    if args.json:
        print(json.dumps(results, indent=1))
        return 0
    print(f"ROS suite benchmark (domain {domain}, {results['cpus']} cpus, load {load[0]:.2f} at start)")
    for key, label in (("real_time_20hz", "streams"), ("real_time_20hz_with_tf", "streams + /tf")):
        rt = results[key]
        print(
            f"  simulator, 20 Hz, real time, {label}: {100 * rt['cpu_fraction_of_a_core']:.1f} % of a core "
            f"(target < 5 %); subscriber got {rt['received_pose_rate_hz']:.1f} Hz of ship/pose"
        )
    for key, label in (
        ("flat_out_no_subscriber", "flat out, no subscriber      "),
        ("flat_out_pose_subscriber", "flat out, ship/pose taken    "),
        ("flat_out_all_streams", "flat out, all streams subscr."),
        ("confirm_at_90_percent", "at 90 % of that, all streams "),
        ("confirm_at_100x", "at 100x, all streams         "),
        ("confirm_at_300x", "at 300x, all streams         "),
        ("confirm_at_300x_with_tf", "at 300x, all streams and /tf "),
        ("demo_400x_2hz", "demo's 400x at 2 Hz, streams"),
        ("demo_400x_2hz_with_tf", "demo's 400x at 2 Hz, and /tf"),
    ):
        r = results[key]
        print(
            f"  simulator {r['output_rate_hz']:g} Hz {label}: time_scale {r['time_scale']:g} -> achieved "
            f"{r['achieved_real_time_factor']:.0f}x, {r['overruns_during']} overrun(s), "
            f"{100 * r['cpu_fraction_of_a_core']:.0f} % of a core"
        )
    lat = results["advisor_latency"]
    print(
        f"  advisor latency, estimate -> advice ({lat['samples']} samples): "
        f"median {lat['median_ms']:.2f} ms, p95 {lat['p95_ms']:.2f} ms, "
        f"max {lat['max_ms']:.2f} ms (target < 20 ms); decision "
        f"{lat['advisor_compute_ms']} ms"
    )
    print(f"  load average at the end: {results['load_average_1min_at_end']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
