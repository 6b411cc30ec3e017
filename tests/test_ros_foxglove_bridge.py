"""``hooksim node foxglove-bridge``: the live graph on a Foxglove WebSocket server, read by a client that
speaks the published protocol with the ``websockets`` package, decoded with mcap_ros2 from the advertised
schema text, compared with what a plain rclpy subscriber receives.

Subprotocol: the client offers ``foxglove.sdk.v1`` and ``foxglove.websocket.v1``. foxglove-sdk 0.30's server
accepts only the first (the protocol's new name, same messages): a client that offers only
``foxglove.websocket.v1`` gets HTTP 400 "Missing expected sec-websocket-protocol header".

The protocol as the client here implements it (github.com/foxglove/ws-protocol, docs/spec.md): text frames
are JSON (``serverInfo``, ``advertise``, ``unadvertise``, ``status``; the client sends ``subscribe``);
binary frames start with an opcode byte: 1 = message data (uint32 subscription id, uint64 log time [ns],
payload), 2 = time (uint64 [ns]); integers little-endian.
"""

from __future__ import annotations

import contextlib
import json
import re
import socket
import struct
import threading
import time
from collections import defaultdict
from collections.abc import Iterator
from typing import Any

import pytest
from ros_helpers import node_child, python_child, ros2msg_schema, ros_node, run_python

from hooksim_ros.nodes.foxglove_bridge import GraphTopic, bind_warning, bridge_arguments, topic_changes

CLI = "import sys; from hooksim_core.cli import main; sys.exit(main(sys.argv[1:]))"
SIMULATOR = "hooksim_ros.nodes.simulator"
# The simulator at twice real time (so it publishes /clock), 10 Hz.
SIM_ARGS = ["-p", "time_scale:=2.0", "-p", "output_rate_hz:=10.0", "-p", "duration_s:=120.0"]
SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]
MESSAGE_DATA, TIME = 1, 2
LISTENING = r"Foxglove WebSocket server on ws://127\.0\.0\.1:(\d+)"


# ------------------------------------------------------------------------------------- pure bookkeeping


def test_topic_changes_follow_the_graph() -> None:
    graph = [
        GraphTopic("/ship/pose", "geometry_msgs/msg/PoseStamped", 1),
        GraphTopic("/only_subscribed", "std_msgs/msg/String", 0),
        GraphTopic("/_hidden", "std_msgs/msg/String", 1),
        GraphTopic("/tf", "tf2_msgs/msg/TFMessage", 1),
        GraphTopic("/retyped", "std_msgs/msg/Int32", 2),
        GraphTopic("/debug/x", "std_msgs/msg/String", 1),
    ]
    bridged = {
        "/gone": "std_msgs/msg/String",
        "/retyped": "std_msgs/msg/String",
        "/ship/pose": graph[0].type_name,
    }
    add, remove = topic_changes(
        graph, bridged, skipped={("/tf", "tf2_msgs/msg/TFMessage")}, exclude="^/debug"
    )
    assert [t.name for t in add] == ["/retyped"]
    assert remove == ["/gone", "/retyped"]
    add, remove = topic_changes(graph, {}, exclude="")
    assert [t.name for t in add] == ["/debug/x", "/retyped", "/ship/pose", "/tf"]
    assert remove == []


def test_bind_warning_only_off_loopback() -> None:
    assert bind_warning("127.0.0.1", 8765) is None and bind_warning("localhost", 1) is None
    warning = bind_warning("0.0.0.0", 8765)
    assert warning is not None and "network" in warning and "authentication" in warning


def test_bridge_arguments_become_ros_parameters() -> None:
    assert bridge_arguments(["prog", "--bind", "0.0.0.0", "--port", "9000"]) == [
        "prog",
        "--ros-args",
        "-p",
        "host:=0.0.0.0",
        "-p",
        "port:=9000",
    ]
    assert bridge_arguments(["prog", "--ros-args", "-p", "qos_depth:=5"]) == [
        "prog",
        "--ros-args",
        "-p",
        "qos_depth:=5",
    ]


# --------------------------------------------------------------------------------------- a real client


class Client:
    """A Foxglove WebSocket client (module docstring) on a connection of ``websockets``' synchronous API."""

    def __init__(self, ws: Any) -> None:
        self.ws = ws
        assert ws.subprotocol in SUBPROTOCOLS
        self.server_info: dict[str, Any] = {}
        self.channels: dict[int, dict[str, Any]] = {}  # advertised, not unadvertised: id -> channel
        self.statuses: list[dict[str, Any]] = []
        self.messages: dict[int, list[tuple[int, bytes]]] = defaultdict(
            list
        )  # subscription id -> (time, data)
        self.times: list[int] = []

    def receive(self, seconds: float, until: Any = None) -> None:
        """Handle what the server sends for ``seconds`` (or until ``until()`` is true)."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline and not (until and until()):
            try:
                frame = self.ws.recv(timeout=max(deadline - time.monotonic(), 0.01))
            except TimeoutError:
                break
            if isinstance(frame, bytes):
                if frame[0] == MESSAGE_DATA:
                    subscription, log_time = struct.unpack_from("<IQ", frame, 1)
                    self.messages[subscription].append((log_time, frame[13:]))
                elif frame[0] == TIME:
                    self.times.append(struct.unpack_from("<Q", frame, 1)[0])
                continue
            message = json.loads(frame)
            if message["op"] == "serverInfo":
                self.server_info = message
            elif message["op"] == "advertise":
                self.channels.update({c["id"]: c for c in message["channels"]})
            elif message["op"] == "unadvertise":
                for channel_id in message["channelIds"]:
                    self.channels.pop(channel_id, None)
            elif message["op"] == "status":
                self.statuses.append(message)

    def topics(self) -> dict[str, dict[str, Any]]:
        return {c["topic"]: c for c in self.channels.values()}

    def subscribe(self, channel_ids: list[int]) -> None:
        """Subscribe to the channels; the subscription id of a channel is its channel id here."""
        subscriptions = [{"id": channel_id, "channelId": channel_id} for channel_id in channel_ids]
        self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subscriptions}))


@contextlib.contextmanager
def client(port: int) -> Iterator[Client]:
    from websockets.sync.client import connect

    with connect(f"ws://127.0.0.1:{port}", subprotocols=SUBPROTOCOLS, open_timeout=10) as ws:
        yield Client(ws)


def leaves(message: Any, decoded: Any) -> Iterator[tuple[Any, Any]]:
    """Pairs (rclpy value, decoded value) of every leaf field, walking the rclpy message's own fields."""
    fields = getattr(type(message), "get_fields_and_field_types", None)
    if fields is None:
        if isinstance(message, (list, tuple)) or hasattr(message, "tolist"):
            items = message.tolist() if hasattr(message, "tolist") else list(message)
            if len(items) != len(decoded):
                yield len(items), len(decoded)
                return
            for a, b in zip(items, decoded, strict=True):
                yield from leaves(a, b)
        else:
            yield message, decoded
        return
    for name in fields():
        yield from leaves(getattr(message, name), getattr(decoded, name))


def plain(value: Any) -> Any:
    """A ``byte`` field: rclpy gives bytes of length 1, mcap_ros2 an int."""
    return value[0] if isinstance(value, bytes) and len(value) == 1 else value


def same(message: Any, decoded: Any) -> bool:
    return all(plain(a) == plain(b) for a, b in leaves(message, decoded))


@pytest.fixture()
def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def spin_in_background(ros: Any) -> tuple[threading.Event, threading.Thread]:
    stop = threading.Event()

    def spin() -> None:
        while not stop.is_set():
            ros.executor.spin_once(timeout_sec=0.02)

    thread = threading.Thread(target=spin, daemon=True)
    thread.start()
    return stop, thread


def test_bridge_forwards_every_topic_of_the_simulator(free_port: int) -> None:
    from mcap_ros2._dynamic import generate_dynamic
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    from hooksim_ros.bag.schema import import_message_class

    bridge_args = [
        "node",
        "foxglove-bridge",
        "--port",
        str(free_port),
        "--ros-args",
        "-p",
        "discovery_period_s:=0.2",
    ]
    received: dict[str, list[Any]] = defaultdict(list)
    with ros_node("bridge_reference") as ros, node_child(SIMULATOR, SIM_ARGS) as sim:
        # The simulator's topics, and a plain rclpy subscriber on each (latched ones transient-local).
        def simulator_topics() -> dict[str, str]:
            return {
                name: types[0]
                for name, types in ros.node.get_topic_names_and_types()
                if any(p.node_name == "simulator" for p in ros.node.get_publishers_info_by_topic(name))
            }

        assert ros.spin_until(lambda: len(simulator_topics()) >= 10 and "/clock" in simulator_topics(), 30), (
            sim.describe()
        )
        topics = simulator_topics()
        for name, type_name in topics.items():
            latched = all(
                p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                for p in ros.node.get_publishers_info_by_topic(name)
            )
            qos = QoSProfile(
                depth=1000,
                # (a late subscriber gets the latched message only when it is reliable)
                reliability=ReliabilityPolicy.RELIABLE if latched else ReliabilityPolicy.BEST_EFFORT,
                durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE,
            )
            ros.node.create_subscription(import_message_class(type_name), name, received[name].append, qos)
        stop, spinner = spin_in_background(ros)
        try:
            with python_child(CLI, bridge_args, name="foxglove bridge") as bridge:
                bridge.wait_for_line(LISTENING, 60)
                with client(free_port) as fox:
                    fox.receive(20, until=lambda: set(topics) <= set(fox.topics()))
                    assert set(topics) <= set(fox.topics()), bridge.describe()
                    assert "time" in fox.server_info["capabilities"]
                    fox.subscribe(list(fox.channels))
                    fox.receive(4.0)
                output = bridge.output()
        finally:
            stop.set()
            spinner.join(5)
    assert "WARN" not in output, output
    channels = fox.topics()
    streams = {name: t for name, t in topics.items() if name not in ("/rosout", "/parameter_events")}
    for name, type_name in streams.items():  # the simulator's own topics (every node has the other two)
        channel = channels[name]
        assert (channel["encoding"], channel["schemaEncoding"], channel["schemaName"]) == (
            "cdr",
            "ros2msg",
            type_name,
        )
        assert channel["schema"] == ros2msg_schema(type_name), name
        decode = generate_dynamic(type_name, channel["schema"])[type_name]
        payloads = fox.messages[channel["id"]]
        assert payloads, f"no message on {name}"
        decoded = [decode(data) for _, data in payloads]
        # Each topic: a message the client decoded equals, field for field, one the rclpy subscriber got.
        assert any(same(m, d) for m in received[name] for d in decoded[-20:]), name
    # Server time and log times: the simulator's /clock (simulated time since its start at the wall clock).
    clocks = [c.clock.sec * 10**9 + c.clock.nanosec for c in received["/clock"]]
    assert fox.times and min(clocks) <= max(fox.times) <= max(clocks)
    pose_times = [t for t, _ in fox.messages[channels["/ship/pose"]["id"]]]
    assert min(clocks) <= min(pose_times) and max(pose_times) <= max(clocks)


def test_bridge_survives_unknown_types_vanished_channels_and_dropped_clients(free_port: int) -> None:
    from rcl_interfaces.srv import GetParameters
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from std_msgs.msg import String

    # The bridge's own process cannot import tf2_msgs (as on a machine without that package).
    no_tf2 = (
        "import sys; sys.modules['tf2_msgs'] = None; from hooksim_ros.nodes.foxglove_bridge import main; "
        "sys.exit(main(sys.argv))"
    )
    args = ["--ros-args", "-p", f"port:={free_port}", "-p", "discovery_period_s:=0.2"]
    with ros_node("bridge_bad_input") as ros, node_child(SIMULATOR, SIM_ARGS):
        publisher = ros.node.create_publisher(String, "/vanishing", 10)
        stop, spinner = spin_in_background(ros)
        try:
            with python_child(no_tf2, args, name="foxglove bridge") as bridge:
                bridge.wait_for_line(LISTENING, 60)
                skipped = bridge.wait_for_line(r"skipping /tf: (.*)", 20)
                assert "tf2_msgs/msg/TFMessage" in skipped.group(1) and "\n" not in skipped.group(0)
                # The bridge spins a wait set of its own for the topics; rclpy's executor still serves
                # the rest of the node: its parameter services, the QoS events (rclpy's warning).
                answer = ros.node.create_client(GetParameters, "/foxglove_bridge/get_parameters")
                assert answer.wait_for_service(timeout_sec=10), bridge.describe()
                values = answer.call_async(GetParameters.Request(names=["batch_wait_s"]))
                deadline = time.monotonic() + 10
                while not values.done() and time.monotonic() < deadline:
                    time.sleep(0.02)
                assert values.result().values[0].double_value == 0.005, bridge.describe()
                ros.node.create_publisher(
                    String, "/mixed", QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
                )
                bridge.wait_for_line(r"bridging /mixed ", 20)
                ros.node.create_publisher(
                    String, "/mixed", QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
                )
                bridge.wait_for_line(r"topic '/mixed', offering incompatible QoS", 20)
                with client(free_port) as fox:
                    fox.receive(20, until=lambda: {"/vanishing", "/ship/pose"} <= set(fox.topics()))
                    vanishing = fox.topics()["/vanishing"]["id"]
                    pose = fox.topics()["/ship/pose"]["id"]
                    ros.node.destroy_publisher(publisher)
                    fox.receive(10, until=lambda: vanishing not in fox.channels)
                    assert vanishing not in fox.channels, bridge.describe()
                    # Subscribing to the channel that is gone: the server says so; the pose still flows.
                    fox.subscribe([vanishing, pose])
                    fox.receive(2.0)
                    assert fox.messages[pose], bridge.describe()
                    assert any(str(vanishing) in s["message"] for s in fox.statuses), fox.statuses
                    # The client drops its TCP connection mid-stream.
                    fox.ws.socket.close()
                with client(free_port) as second:
                    second.receive(5, until=lambda: "/ship/pose" in second.topics())
                    second.subscribe([second.topics()["/ship/pose"]["id"]])
                    second.receive(2.0)
                    assert second.messages[second.topics()["/ship/pose"]["id"]], bridge.describe()
                assert bridge.process.poll() is None, bridge.describe()
                output = bridge.output()
        finally:
            stop.set()
            spinner.join(5)
    assert len(re.findall(r"skipping /tf:", output)) == 1, output


def test_port_in_use_ends_the_bridge_with_a_one_line_reason() -> None:
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        result = run_python(CLI, ["node", "foxglove-bridge", "--port", str(port)], check=False, timeout=30)
    assert result.returncode == 2, result
    errors = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(errors) == 1, result.stderr
    assert errors[0].startswith(
        f"hooksim: error: cannot open the Foxglove WebSocket server on 127.0.0.1:{port}: "
    )
    assert "in use" in errors[0] and "Traceback" not in result.stdout
