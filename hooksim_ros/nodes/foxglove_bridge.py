"""The live bridge: every topic of the ROS 2 graph on a Foxglove WebSocket server (``foxglove-sdk``).

    hooksim node foxglove-bridge [--bind HOST] [--port N] [--ros-args -p name:=value ...]

- Server: ``foxglove.start_server`` on ``host:port`` (127.0.0.1:8765 by default: only this machine). Any
  other host (``--bind 0.0.0.0``) is said in a WARN line: the graph is then readable from the network, and
  the Foxglove WebSocket protocol has no authentication. A port that cannot be opened ends the node with a
  one-line reason (exit code 2).
- Channels: one per topic that has a publisher, with the ``ros2msg`` schema text of the bag writer
  (:func:`hooksim_ros.bag.schema.ros2msg_definition`: rosbag2's layout) and message encoding ``cdr``. The
  messages are forwarded as they came over DDS (raw subscriptions: never deserialized). The QoS is adapted
  to the publishers like the recorder's (:func:`hooksim_ros.bag.recorder.subscription_qos`).
- Discovery: the graph is polled every ``discovery_period_s``; topics that appear get a channel, topics
  without publishers any more (or whose type changed) lose theirs (clients see an ``unadvertise``). Hidden
  topics (``/_...``) and ``exclude`` matches are left out. A type that is not installed here, or has no
  ``.msg`` definition (IDL-only), is skipped with a one-line warning.
- Latched topics (every publisher transient-local: ``/tf_static``, ``lift/config``, ...): the last message
  of each is kept and sent again when a client subscribes, as a late ROS subscriber would get it.
- Time: the server advertises the ``time`` capability. While ``/clock`` has a publisher, the server time
  and the log time of the messages are its latest value; otherwise the wall clock (log time = receive time).
- Forwarding: the bridged topics and ``/clock`` are drained through a wait set of the node's own
  (:func:`hooksim_ros.draining.spin_draining`, as the recorder's), with a pause of ``batch_wait_s`` after a
  wake-up that found only a trickle; rclpy's executor runs the rest (graph poll, parameters) every 0.1 s.

The topic bookkeeping is pure functions (:func:`topic_changes`, :func:`bind_warning`), testable without DDS.
"""

from __future__ import annotations

import re
import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import foxglove
import foxglove.websocket
from rclpy.clock import Clock as RclpyClock
from rclpy.clock import ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.topic_or_service_is_hidden import topic_or_service_is_hidden
from rosgraph_msgs.msg import Clock

from hooksim_core.errors import HooksimError, InputError
from hooksim_ros.bag.recorder import CLOCK_TOPIC, subscription_qos
from hooksim_ros.bag.schema import MessageTypeError, import_message_class, ros2msg_definition
from hooksim_ros.common import ParameterSpec, declare_all, run_node
from hooksim_ros.draining import DrainedGroup, drained_subscription, spin_draining, take_waiting

NODE_NAME = "foxglove_bridge"
LOCAL_HOSTS = ("127.0.0.1", "localhost", "::1")
WALL_TIME_PERIOD_S = 0.1  # server time broadcast from the wall clock while there is no /clock

PARAMETERS = (
    ParameterSpec("host", "127.0.0.1", "address the WebSocket server binds to", read_only=True),
    ParameterSpec(
        "port", 8765, "TCP port of the WebSocket server (0 = any free port)", 0, 65535, read_only=True
    ),
    ParameterSpec(
        "discovery_period_s", 1.0, "graph poll period [s] (wall clock)", 0.05, 60.0, read_only=True
    ),
    ParameterSpec("qos_depth", 10, "keep-last depth of the subscriptions", 1, 10000, read_only=True),
    ParameterSpec("exclude", "", "regular expression of topics not to bridge ('' = none)", read_only=True),
    ParameterSpec(
        "batch_wait_s",
        0.005,
        "pause [s] after a wake-up that forwarded fewer than qos_depth/4 messages, so that the next "
        "forwards a whole sample (a message's extra latency is at most this)",
        0.0,
        0.02,
        read_only=True,
    ),
)


@dataclass(frozen=True)
class GraphTopic:
    """A topic as seen on the graph: its first advertised type and how many publishers it has."""

    name: str
    type_name: str
    publishers: int


def topic_changes(
    graph: Iterable[GraphTopic],
    bridged: Mapping[str, str],
    skipped: Iterable[tuple[str, str]] = (),
    exclude: str = "",
) -> tuple[list[GraphTopic], list[str]]:
    """What to change so that the bridged topics follow the graph.

    Parameters
    ----------
    graph : the topics on the graph now
    bridged : topic -> type name of the topics that have a channel
    skipped : (topic, type name) pairs that cannot be bridged (type not installed): not tried again
    exclude : regular expression of topic names to leave out ('' = none)

    Returns
    -------
    (topics to add, topic names to remove), each sorted by name. A topic is added when it has a publisher,
    is not hidden, excluded or skipped; removed when it is gone, has no publisher or changed its type
    (then it is also added again with the new type).
    """
    pattern = re.compile(exclude) if exclude else None
    skip = set(skipped)
    wanted = {
        t.name: t
        for t in graph
        if t.publishers > 0
        and not topic_or_service_is_hidden(t.name)
        and not (pattern and pattern.search(t.name))
        and (t.name, t.type_name) not in skip
    }
    remove = sorted(
        name
        for name, type_name in bridged.items()
        if getattr(wanted.get(name), "type_name", None) != type_name
    )
    add = [wanted[name] for name in sorted(wanted) if name not in bridged or name in remove]
    return add, remove


def bind_warning(host: str, port: int) -> str | None:
    """The warning to log when the server is reachable from other machines (host not loopback), else None."""
    if host in LOCAL_HOSTS or host.startswith("127."):
        return None
    return (
        f"the Foxglove WebSocket server listens on {host}:{port}: the whole ROS graph is now readable from "
        "the network, without authentication"
    )


def bridge_arguments(argv: Sequence[str]) -> list[str]:
    """``argv`` with ``--bind HOST`` and ``--port N`` turned into ROS parameters (``-p host:=HOST``)."""
    args, ros = [], []
    items = iter(argv)
    for item in items:
        if item in ("--bind", "--port"):
            value = next(items, None)
            if value is None:
                raise InputError(f"{item} needs a value")
            ros += ["-p", f"{'host' if item == '--bind' else 'port'}:={value}"]
        else:
            args.append(item)
    return args + (["--ros-args", *ros] if ros else [])


class FoxgloveBridge(Node):
    """Forwards every topic of the graph to a Foxglove WebSocket server (see the module docstring)."""

    def __init__(self) -> None:
        super().__init__(NODE_NAME)
        p = declare_all(self, PARAMETERS)
        self.host, self.qos_depth, self.exclude = p["host"], p["qos_depth"], p["exclude"]
        self.batch_wait_s = p["batch_wait_s"]
        if self.exclude:
            try:
                re.compile(self.exclude)
            except re.error as exc:
                raise InputError(f"parameter exclude is not a regular expression: {exc}") from None
        self.latched: dict[str, tuple[bytes, int]] = {}  # topic -> (its last message, log time [ns])
        try:
            self.server = foxglove.start_server(
                name="hooksim",
                host=self.host,
                port=p["port"],
                capabilities=[foxglove.Capability.Time],
                server_listener=_ReplayLatched(self),
            )
        except RuntimeError as exc:
            reason = str(exc).removeprefix("FoxgloveError: ")
            raise HooksimError(
                f"cannot open the Foxglove WebSocket server on {self.host}:{p['port']}: {reason}"
            ) from None
        self.port = self.server.port
        self.channels: dict[
            str, tuple[str, foxglove.Channel, Any]
        ] = {}  # topic -> (type, channel, subscription)
        self.forwarders: dict[
            str, tuple[Any, Callable[[bytes], None]]
        ] = {}  # topic -> (subscription, forward)
        self.skipped: set[tuple[str, str]] = set()
        self.clock_ns: int | None = None  # the latest /clock value while /clock has a publisher
        self.next_wall_time = 0.0  # when to broadcast the wall clock next [s, time.monotonic]
        self.drained = DrainedGroup()  # /clock and the bridged topics: taken by spin_draining
        self.clock_subscription = drained_subscription(
            self,
            self.drained,
            Clock,
            CLOCK_TOPIC,
            QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT),
            raw=False,
        )
        wall = RclpyClock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(p["discovery_period_s"], self.discover, clock=wall)
        log = self.get_logger()
        log.info(f"Foxglove WebSocket server on ws://{self.host}:{self.port} (Foxglove: Open connection)")
        warning = bind_warning(self.host, self.port)
        if warning:
            log.warning(warning)
        self.discover()

    # ---------------------------------------------------------------------------------------- topics

    def graph(self) -> list[GraphTopic]:
        return [
            GraphTopic(name, types[0], self.count_publishers(name))
            for name, types in self.get_topic_names_and_types()
            if types
        ]

    def discover(self) -> None:
        bridged = {topic: entry[0] for topic, entry in self.channels.items()}
        add, remove = topic_changes(self.graph(), bridged, self.skipped, self.exclude)
        for name in remove:
            self._remove(name)
        for topic in add:
            self._add(topic)
        if self.count_publishers(CLOCK_TOPIC) == 0:
            self.clock_ns = None  # back to the wall clock

    def _add(self, topic: GraphTopic) -> None:
        try:
            msg_class = import_message_class(topic.type_name)
            schema = ros2msg_definition(topic.type_name)
        except MessageTypeError as exc:
            self.skipped.add((topic.name, topic.type_name))
            self.get_logger().warning(f"skipping {topic.name}: {exc}")
            return
        channel = foxglove.Channel(
            topic.name,
            schema=foxglove.Schema(name=topic.type_name, encoding="ros2msg", data=schema.encode()),
            message_encoding="cdr",
        )
        offered = [info.qos_profile for info in self.get_publishers_info_by_topic(topic.name)]

        qos = subscription_qos(offered, self.qos_depth)
        latched = qos.durability == DurabilityPolicy.TRANSIENT_LOCAL

        def forward(data: bytes) -> None:
            log_time = self.clock_ns if self.clock_ns is not None else time.time_ns()
            channel.log(data, log_time=log_time)
            if latched:
                self.latched[topic.name] = (data, log_time)

        subscription = drained_subscription(self, self.drained, msg_class, topic.name, qos, raw=True)
        self.channels[topic.name] = (topic.type_name, channel, subscription)
        self.forwarders[topic.name] = (subscription, forward)
        self.get_logger().info(f"bridging {topic.name} [{topic.type_name}]")

    def spin(self) -> None:
        """Forward until shutdown (what ``run_node`` runs): :func:`hooksim_ros.draining.spin_draining`."""
        gather = max(1, self.qos_depth // 4)  # the recorder's rule: a pause cannot overflow a queue
        spin_draining(self, self.drained, self._drain, batch_wait_s=self.batch_wait_s, gather=gather)

    def _drain(self) -> int:
        """Take what is waiting on /clock (first: the log time of what came after it), then forward what is
        waiting on every bridged topic. Returns how many messages were taken."""
        clocks = take_waiting(self.clock_subscription, raw=False)
        for msg, _ in clocks:
            self._on_clock(msg)
        taken = len(clocks)
        for subscription, forward in self.forwarders.values():
            for data, _ in take_waiting(subscription, raw=True):
                forward(data)
                taken += 1
        self._broadcast_wall_time()
        return taken

    def _remove(self, name: str) -> None:
        del self.forwarders[name]
        _, channel, subscription = self.channels.pop(name)
        self.destroy_subscription(subscription)
        self.latched.pop(name, None)
        channel.close()
        self.get_logger().info(f"{name} has no publisher any more: channel closed")

    # ------------------------------------------------------------------------------------------ time

    def _on_clock(self, msg: Clock) -> None:
        self.clock_ns = msg.clock.sec * 1_000_000_000 + msg.clock.nanosec
        self.server.broadcast_time(self.clock_ns)

    def _broadcast_wall_time(self) -> None:
        """The server time from the wall clock while there is no /clock, every ``WALL_TIME_PERIOD_S`` (the
        drain that calls this runs at least every 0.1 s: spin_draining's poll period; no timer to wake it)."""
        now = time.monotonic()
        if self.clock_ns is None and now >= self.next_wall_time:
            self.server.broadcast_time(time.time_ns())
            self.next_wall_time = now + WALL_TIME_PERIOD_S

    def replay_latched(self, topic: str) -> None:
        """Send the last message of a latched topic again (a client has just subscribed to it)."""
        entry, last = self.channels.get(topic), self.latched.get(topic)
        if entry is not None and last is not None:
            entry[1].log(last[0], log_time=last[1])

    def close(self) -> None:
        for _, channel, _ in self.channels.values():
            channel.close()
        self.server.stop()


class _ReplayLatched(foxglove.websocket.ServerListener):
    """Server callbacks (on the server's thread): a new subscriber of a latched topic gets its last one."""

    def __init__(self, bridge: FoxgloveBridge) -> None:
        self.bridge = bridge

    def on_subscribe(
        self, client: foxglove.websocket.Client, channel: foxglove.websocket.ChannelView
    ) -> None:
        self.bridge.replay_latched(channel.topic)


def main(args: list[str] | None = None) -> int:
    argv = list(sys.argv if args is None else args)
    if any(a in ("-h", "--help") for a in argv[1:]):
        print(__doc__.split("\n\n", 2)[1].strip())
        print("Parameters: docs/ros.md (foxglove bridge).")
        return 0
    try:
        ros_argv = bridge_arguments(argv)
    except InputError as exc:
        print(f"hooksim: error: {exc}", file=sys.stderr)
        return 2
    return run_node(FoxgloveBridge, ros_argv)


if __name__ == "__main__":
    sys.exit(main())
