"""Benchmark of the MCAP recorder (issue 9): the message rate and MB/s it sustains with no message dropped.

Real processes over real DDS on loopback: a publisher process sends the simulator's six stream topics
(ship/pose, ship/twist, ship/imu, load/state, load/position, crane/moment; the real message types) round
robin at a set total rate for a few seconds; the recorder (``hooksim record`` as a child process, started
with ``hooksim_ros.bag.recorder.start_recorder_process``) writes them; the bag is then read back and every
message is accounted for by its header stamp (a sequence number per topic). The rate grows by ``--factor``
from run to run until a message is missing or the publisher cannot reach the rate; the highest rate with
every message recorded is reported, with

- payload MB/s (CDR bytes of the messages) and file MB/s (zstd chunks, as written),
- the recorder's CPU time per message [us] (utime + stime from /proc over the publishing window) and the
  rate that CPU time would allow on one core,
- what the demo needs: six stream topics at 2 Hz of simulated time at 400x = 4800 messages/s.

Publishers are reliable keep-last 1000 (the recorder subscribes reliable keep-last 1000), so a missing
message means the recorder fell behind, not that a short publisher history overflowed. The machine is
shared: the load average before the runs is printed with the numbers.

With rmw_fastrtps's default asynchronous publishing, the publisher's one sending thread tops out at about
20000 messages/s here, below the recorder; ``--sync-publisher`` publishes synchronously to find the
recorder's own limit.

Run: .venv/bin/python benchmarks/bench_mcap.py [--seconds 3] [--start-rate 5000] [--factor 1.5]
[--sync-publisher]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _ros_common import cpu_seconds, isolate_ros

TOPICS = {
    "/bench/ship/pose": "geometry_msgs/msg/PoseStamped",
    "/bench/ship/twist": "geometry_msgs/msg/TwistStamped",
    "/bench/ship/imu": "sensor_msgs/msg/Imu",
    "/bench/load/state": "hooksim_msgs/msg/LoadState",
    "/bench/load/position": "geometry_msgs/msg/PointStamped",
    "/bench/crane/moment": "geometry_msgs/msg/WrenchStamped",
}
PUBLISHER_ENV: dict[str, str] = {}  # --sync-publisher: RMW_FASTRTPS_PUBLICATION_MODE=SYNCHRONOUS
DEMO_RATE = 6 * 2 * 400  # six stream topics at 2 Hz of simulated time, 400x real time

# The publisher process: argv = rate [msg/s, all topics], seconds, topics as JSON. Header stamp of the k-th
# message of a topic: sec 1000, nanosec k. Prints one JSON line with what it sent.
PUBLISHER = r"""
import importlib, json, math, sys, time
import rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy
rate, seconds, topics = float(sys.argv[1]), float(sys.argv[2]), json.loads(sys.argv[3])
rclpy.init()
node = rclpy.create_node("hooksim_bench_publisher")
qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
pubs, msgs = [], []
for topic, type_name in topics.items():
    pkg, _, name = type_name.split("/")
    cls = getattr(importlib.import_module(pkg + ".msg"), name)
    pubs.append(node.create_publisher(cls, topic, qos))
    msg = cls()
    msg.header.frame_id = "world"
    msg.header.stamp.sec = 1000
    msgs.append(msg)
deadline = time.monotonic() + 30
while any(p.get_subscription_count() == 0 for p in pubs) and time.monotonic() < deadline:
    time.sleep(0.01)
time.sleep(0.5)
print("START", flush=True)
total = int(rate * seconds)
tick = 0.005
per_tick = max(1, int(round(rate * tick)))
sent = [0] * len(pubs)
t0 = time.monotonic()
k = 0
while k < total:
    for _ in range(min(per_tick, total - k)):
        i = k % len(pubs)
        msg = msgs[i]
        msg.header.stamp.nanosec = sent[i]
        pubs[i].publish(msg)
        sent[i] += 1
        k += 1
    ahead = t0 + k / rate - time.monotonic()
    if ahead > 0:
        time.sleep(ahead)
elapsed = time.monotonic() - t0
print(json.dumps({"sent": sent, "seconds": elapsed}), flush=True)
for p in pubs:
    p.wait_for_all_acked(rclpy.duration.Duration(seconds=5))
node.destroy_node()
rclpy.try_shutdown()
"""


def wait_for(process: subprocess.Popen[str], text: str, timeout_s: float) -> list[str]:
    lines = []
    deadline = time.monotonic() + timeout_s
    assert process.stdout is not None
    while time.monotonic() < deadline:
        line = process.stdout.readline()
        if not line:
            break
        lines.append(line.rstrip("\n"))
        if text in line:
            return lines
    raise RuntimeError(f"no line with {text!r} within {timeout_s} s:\n" + "\n".join(lines))


def one_run(rate: float, seconds: float, workdir: Path) -> dict:
    from hooksim_ros.bag.reader import open_bag
    from hooksim_ros.bag.recorder import start_recorder_process, stop_recorder_process

    out = workdir / f"bench_{int(rate)}.mcap"
    out.unlink(missing_ok=True)
    recorder = start_recorder_process(
        out,
        list(TOPICS),
        time_source="wall",
        extra_args=["--qos-depth", "1000"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        wait_for(recorder, "hooksim record: writing", 60)
        publisher = subprocess.Popen(
            [sys.executable, "-c", PUBLISHER, repr(rate), repr(seconds), json.dumps(TOPICS)],
            env=dict(os.environ, **PUBLISHER_ENV),
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            text=True,
        )
        wait_for(publisher, "START", 60)
        cpu0, wall0 = cpu_seconds(recorder.pid), time.monotonic()
        result_line = wait_for(publisher, '"sent"', seconds * 10 + 60)[-1]
        publisher.wait(timeout=60)
        time.sleep(0.5)  # let the recorder take the last messages
        cpu1, wall1 = cpu_seconds(recorder.pid), time.monotonic()
    finally:
        stop_recorder_process(recorder)
    sent_info = json.loads(result_line)
    sent = dict(zip(TOPICS, sent_info["sent"], strict=True))
    bag = open_bag(out)
    recorded = {t: 0 for t in TOPICS}
    missing = 0
    payload = 0
    for channel in bag.channels.values():
        stamps = sorted(m.publish_time_ns - 1000 * 10**9 for m in bag.iter_messages([channel.topic]))
        recorded[channel.topic] = len(stamps)
        missing += sent[channel.topic] - len(set(stamps) & set(range(sent[channel.topic])))
        payload += channel.bytes
    for topic in TOPICS:
        if topic not in {c.topic for c in bag.channels.values()}:
            missing += sent[topic]
    n_sent = sum(sent.values())
    span_s = ((bag.end_ns or 0) - (bag.start_ns or 0)) / 1e9 or sent_info["seconds"]
    cpu = cpu1 - cpu0
    return {
        "target_rate_msg_s": rate,
        "published": n_sent,
        "publish_rate_msg_s": round(n_sent / sent_info["seconds"]),
        "recorded": sum(recorded.values()),
        "missing": missing,
        "recorded_rate_msg_s": round(sum(recorded.values()) / span_s),
        "payload_MB_s": round(payload / span_s / 1e6, 3),
        "file_MB_s": round(out.stat().st_size / span_s / 1e6, 3),
        "mean_message_bytes": round(payload / max(1, sum(recorded.values()))),
        "recorder_cpu_s": round(cpu, 3),
        "recorder_cpu_share": round(cpu / (wall1 - wall0), 3),
        "recorder_cpu_us_per_msg": round(cpu / max(1, sum(recorded.values())) * 1e6, 2),
        "file_bytes": out.stat().st_size,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=3.0, help="publishing time per run [s]")
    parser.add_argument("--start-rate", type=float, default=5000.0, help="first total rate [msg/s]")
    parser.add_argument("--max-rate", type=float, default=160000.0, help="stop increasing here [msg/s]")
    parser.add_argument("--factor", type=float, default=1.5, help="rate factor from run to run [-]")
    parser.add_argument(
        "--sync-publisher",
        action="store_true",
        help="publish synchronously (RMW_FASTRTPS_PUBLICATION_MODE=SYNCHRONOUS): rmw_fastrtps's default "
        "asynchronous publishing has one sending thread per process, which is then the limit",
    )
    args = parser.parse_args()
    if args.sync_publisher:
        PUBLISHER_ENV["RMW_FASTRTPS_PUBLICATION_MODE"] = "SYNCHRONOUS"
    domain = isolate_ros()
    load_before = os.getloadavg()
    runs = []
    with tempfile.TemporaryDirectory(prefix="hooksim-bench-mcap-") as tmp:
        rate = args.start_rate
        while rate <= args.max_rate:
            run = one_run(rate, args.seconds, Path(tmp))
            runs.append(run)
            print(json.dumps(run), file=sys.stderr, flush=True)
            publisher_limited = run["publish_rate_msg_s"] < 0.9 * rate
            if run["missing"] or publisher_limited:
                break
            rate *= args.factor
    clean = [r for r in runs if r["missing"] == 0]
    best = max(clean, key=lambda r: r["recorded_rate_msg_s"]) if clean else None
    last = runs[-1]
    if best is None:
        limit = "a message was missing already at the lowest rate"
    elif last["missing"]:
        limit = f"the recorder missed {last['missing']} messages at {last['target_rate_msg_s']:.0f} msg/s"
    elif last["publish_rate_msg_s"] < 0.9 * last["target_rate_msg_s"]:
        limit = f"the publisher reached only {last['publish_rate_msg_s']} msg/s (it shares the cores)"
    else:
        limit = "the highest rate tried"
    summary = {
        "benchmark": "mcap recorder (issue 9)",
        "ros_domain": domain,
        "cpus": os.cpu_count(),
        "load_average_before": [round(x, 2) for x in load_before],
        "seconds_per_run": args.seconds,
        "publisher": "synchronous" if args.sync_publisher else "asynchronous (rmw_fastrtps default)",
        "topics": TOPICS,
        "runs": runs,
        "sustained_no_drop": best,
        "stopped_because": limit,
        "demo_needs_msg_s": DEMO_RATE,
        "headroom_over_demo": round(best["recorded_rate_msg_s"] / DEMO_RATE, 1) if best else None,
        "cpu_bound_estimate_msg_s": round(1e6 / best["recorder_cpu_us_per_msg"]) if best else None,
    }
    print(json.dumps(summary, indent=2))


if __name__ == "__main__":
    main()
