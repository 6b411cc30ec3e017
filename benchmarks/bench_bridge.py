"""Benchmark of the Foxglove bridge (issue 15): real processes over real DDS on loopback, a real WebSocket
client.

The demo's suite at its live rate (simulator at 20 Hz in real time, time_scale 1, so no /clock; sea-state
source; capability advisor) and ``hooksim_ros.nodes.foxglove_bridge`` as processes. In this process: a
plain rclpy node with a raw subscription to every topic (the reference: what DDS delivers), and a client of
the Foxglove WebSocket protocol (``websockets``) subscribed to every channel.

Reports, over ``--seconds`` of wall time after everything is connected:

1. Messages per second forwarded (received by the WebSocket client), per topic and in total, and the loss:
   the messages the rclpy reference got that never came over the WebSocket (matched by their CDR bytes;
   the last second of the window is not counted, it may still be in flight). Target: no loss.
2. The bridge's CPU: process CPU time over wall time (share of a core; target < 10 %), and per message.
3. Latency to the WebSocket client, median and p95 [ms]: from the header stamp (the simulator stamps a
   sample with the wall clock when it is due and publishes it then) and from the reference subscriber's
   receive time (the bridge's own hop: one more DDS delivery, the SDK, the WebSocket). Both receivers
   share this process's GIL, which adds its own scheduling delay to either.

Run: .venv/bin/python benchmarks/bench_bridge.py [--seconds 20] [--json]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import socket
import statistics
import struct
import subprocess
import sys
import threading
import time
from collections import Counter

from _ros_common import child_process, cpu_seconds, isolate_ros

SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]
SUITE = (
    ("hooksim_ros.nodes.simulator", ["output_rate_hz:=20.0", "time_scale:=1.0"]),
    ("hooksim_ros.nodes.sea_state", ["period_s:=5.0"]),
    ("hooksim_ros.nodes.advisor", []),
)


def node_process(module: str, params: list[str]) -> contextlib.AbstractContextManager[subprocess.Popen]:
    """The node ``module`` with these ``-p`` parameters, its output dropped."""
    args = [sys.executable, "-m", module, "--ros-args"] + [a for p in params for a in ("-p", p)]
    return child_process(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(int(q * len(ordered)), len(ordered) - 1)] if ordered else float("nan")


def header_stamp_ns(data: bytes) -> int | None:
    """The stamp [ns] of a leading std_msgs/Header (little-endian CDR: encapsulation, int32 s, uint32 ns)."""
    if len(data) < 12:
        return None
    sec, nanosec = struct.unpack_from("<iI", data, 4)
    return sec * 1_000_000_000 + nanosec if sec > 1_000_000_000 else None


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=20.0, help="measurement window [s] (default 20)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args()
    isolate_ros()

    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from websockets.sync.client import connect

    from hooksim_ros.bag.schema import import_message_class

    rclpy.init()
    node = rclpy.create_node("bench_bridge_reference")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    reference: dict[bytes, tuple[str, int]] = {}  # CDR bytes -> (topic, receive time [ns])
    lock = threading.Lock()
    port = free_port()
    with contextlib.ExitStack() as stack:
        for module, params in SUITE:
            stack.enter_context(node_process(module, params))
        bridge = stack.enter_context(
            node_process("hooksim_ros.nodes.foxglove_bridge", [f"port:={port}", "discovery_period_s:=0.5"])
        )
        # Wait for the suite's topics, then subscribe the reference to each.
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.2)
            topics = {n: t[0] for n, t in node.get_topic_names_and_types() if node.count_publishers(n) > 0}
            if {"/advice", "/ship/pose", "/sea_state/estimate", "/tf"} <= set(topics):
                break
        else:
            raise SystemExit("the suite's topics did not appear within 60 s")
        for name, type_name in topics.items():
            latched = all(
                p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                for p in node.get_publishers_info_by_topic(name)
            )
            qos = QoSProfile(
                depth=1000,
                reliability=ReliabilityPolicy.RELIABLE if latched else ReliabilityPolicy.BEST_EFFORT,
                durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
            )

            def on_message(data: bytes, topic: str = name) -> None:
                with lock:
                    reference[data] = (topic, time.time_ns())

            node.create_subscription(import_message_class(type_name), name, on_message, qos, raw=True)
        stop = threading.Event()

        def spin() -> None:
            while not stop.is_set():
                executor.spin_once(timeout_sec=0.05)

        spinner = threading.Thread(target=spin)
        spinner.start()

        received: list[tuple[int, int, bytes]] = []  # (channel id, receive time [ns], payload)
        channels: dict[int, str] = {}
        for _ in range(100):
            with contextlib.suppress(OSError):
                ws = stack.enter_context(connect(f"ws://127.0.0.1:{port}", subprotocols=SUBPROTOCOLS))  # type: ignore[arg-type]
                break
            time.sleep(0.2)
        end_discovery = time.monotonic() + 5
        while time.monotonic() < end_discovery and not set(topics) <= set(channels.values()):
            with contextlib.suppress(TimeoutError):
                frame = ws.recv(timeout=0.5)
                if isinstance(frame, str) and json.loads(frame)["op"] == "advertise":
                    channels.update({c["id"]: c["topic"] for c in json.loads(frame)["channels"]})

        def subscribe(channel_ids: list[int]) -> None:
            subscriptions = [{"id": c, "channelId": c} for c in channel_ids]
            ws.send(json.dumps({"op": "subscribe", "subscriptions": subscriptions}))

        subscribe(list(channels))
        time.sleep(1.0)  # the latched messages and the first of each stream
        with contextlib.suppress(TimeoutError):
            while True:
                ws.recv(timeout=0.0)
        with lock:
            reference.clear()
        cpu_start, wall_start = cpu_seconds(bridge.pid), time.monotonic()
        while time.monotonic() - wall_start < args.seconds:
            with contextlib.suppress(TimeoutError):
                frame = ws.recv(timeout=0.5)
                if isinstance(frame, bytes) and frame[0] == 1:
                    received.append((struct.unpack_from("<I", frame, 1)[0], time.time_ns(), frame[13:]))
                elif isinstance(frame, str) and json.loads(frame)["op"] == "advertise":
                    # A channel the bridge found late (a slow node's topic): a client subscribes to it too.
                    new = {c["id"]: c["topic"] for c in json.loads(frame)["channels"]}
                    channels.update(new)
                    subscribe(list(new))
        wall = time.monotonic() - wall_start
        cpu = cpu_seconds(bridge.pid) - cpu_start
        stop.set()
        spinner.join()
        window_end_ns = time.time_ns() - 1_000_000_000

    node.destroy_node()
    rclpy.try_shutdown()
    if not received or not reference:
        raise SystemExit(
            f"bench_bridge: nothing received (WebSocket {len(received)}, reference {len(reference)})"
        )
    with lock:
        counted = {data: v for data, v in reference.items() if v[1] < window_end_ns}
    by_payload = {payload: t for _, t, payload in received}
    lost = Counter(topic for data, (topic, _) in counted.items() if data not in by_payload)
    forwarded = Counter(channels.get(c, "?") for c, _, _ in received)
    hop_ms = [(by_payload[d] - t) / 1e6 for d, (_, t) in counted.items() if d in by_payload]
    stamp_ms = [(t - s) / 1e6 for _, t, p in received if (s := header_stamp_ns(p)) is not None]
    figures = {
        "seconds": round(wall, 1),
        "messages_per_s": round(len(received) / wall, 1),
        "per_topic_per_s": {t: round(n / wall, 1) for t, n in sorted(forwarded.items())},
        "reference_messages": len(counted),
        "lost": dict(lost),
        "bridge_cpu_share_of_a_core": round(cpu / wall, 4),
        "bridge_cpu_us_per_message": round(1e6 * cpu / max(len(received), 1), 1),
        "latency_from_stamp_ms": {
            "median": round(statistics.median(stamp_ms), 2),
            "p95": round(percentile(stamp_ms, 0.95), 2),
        },
        "latency_bridge_hop_ms": {
            "median": round(statistics.median(hop_ms), 2),
            "p95": round(percentile(hop_ms, 0.95), 2),
        },
    }
    if args.json:
        print(json.dumps(figures, indent=2))
        return 0
    print(f"Foxglove bridge, the demo's suite at 20 Hz in real time, {figures['seconds']} s:")
    print(f"  forwarded {figures['messages_per_s']} messages/s ({len(received)}), per topic:")
    for topic, rate in figures["per_topic_per_s"].items():
        print(f"    {topic:24s} {rate:7.1f} /s")
    print(
        f"  lost: {sum(lost.values())} of {len(counted)} the reference subscriber received {dict(lost) or ''}"
    )
    print(
        f"  bridge CPU: {100 * figures['bridge_cpu_share_of_a_core']:.1f} % of a core (target < 10 %), "
        f"{figures['bridge_cpu_us_per_message']} us per message"
    )
    for label, key in (
        ("header stamp", "latency_from_stamp_ms"),
        ("reference receive", "latency_bridge_hop_ms"),
    ):
        print(
            f"  latency from {label} to the WebSocket client: "
            f"median {figures[key]['median']} ms, p95 {figures[key]['p95']} ms"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
