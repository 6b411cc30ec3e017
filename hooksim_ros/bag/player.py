"""The MCAP player: publishes the messages of a bag with their recorded timing.

- Messages go out in log-time order, each at ``(log_time - first log_time) / rate`` after the start,
  as the CDR bytes recorded: any type works that is installed here (the publisher needs its type
  support). A type that is not installed is skipped with one warning naming it. A topic whose recorded
  schema defines other fields than the installed type (a bag recorded before the message changed, e.g. a
  SeaState without its standard deviations) is converted: each message decoded with the bag's schema
  (``mcap_ros2``), copied field by field into the installed type (new fields keep their defaults, removed
  ones are dropped) and published as that; one line says which topics.
- QoS per topic: the recorded ``offered_qos_profiles`` (reliability, durability, deadline, lifespan,
  liveliness) when all recorded publishers agreed on them; history keep-last with the recorded depth
  when there was one (DDS discovery usually reports none), else ``qos_depth``. Without recorded QoS:
  reliable, volatile, keep-last ``qos_depth``.
- ``clock``: publish ``/clock`` (rosgraph_msgs/Clock) at ``clock_hz`` with the bag time (the log time the
  playback has reached); a ``/clock`` topic in the bag is then not played.
- ``topics`` (names in the bag), ``start_offset_s`` (skip the first seconds of the bag), ``remap``
  (recorded name -> published name), ``loop`` (start over at the end until stopped).
"""

from __future__ import annotations

import os
import signal
import threading
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

import rclpy
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy

from hooksim_core.errors import HooksimError
from hooksim_ros.bag.layout import MESSAGE_ENCODING, NS_PER_S
from hooksim_ros.bag.qos import INFINITE_DURATION_NS, duration_from_yaml
from hooksim_ros.bag.reader import BagFile, BagMessage, open_bag
from hooksim_ros.bag.recorder import CLOCK_TOPIC, normalize_topic
from hooksim_ros.bag.schema import (
    MessageTypeError,
    import_message_class,
    rewrite_ros2msg,
    ros2msg_definition,
    same_fields,
)

DEFAULT_QOS_DEPTH = 100
_COMPATIBILITY_KEYS = ("reliability", "durability", "deadline", "liveliness", "liveliness_lease_duration")


class PlayerError(HooksimError):
    """The player was asked for something it cannot do (bad rate, remap, no topic left to play)."""


def _policy(enum_type: Any, value: Any, fallback: Any) -> Any:
    """A policy from rosbag2's YAML: a name (metadata version 9) or a number (older versions)."""
    try:
        policy = enum_type(int(value)) if isinstance(value, int) else enum_type[str(value).upper()]
    except (KeyError, ValueError):
        return fallback
    return fallback if policy.name == "UNKNOWN" else policy


def _duration(value: Any) -> Duration:
    ns = duration_from_yaml(value)
    return Duration(nanoseconds=INFINITE_DURATION_NS if ns >= INFINITE_DURATION_NS else ns)


def qos_from_rosbag2(
    profiles: Sequence[Mapping[str, Any]],
    depth: int = DEFAULT_QOS_DEPTH,
    warn: Callable[[str], None] | None = None,
) -> QoSProfile:
    """The QoS to offer when replaying a topic recorded with ``profiles`` (see the module docstring)."""
    if not profiles:
        return QoSProfile(depth=depth)
    first = profiles[0]
    if any(any(p.get(k) != first.get(k) for k in _COMPATIBILITY_KEYS) for p in profiles[1:]):
        if warn:
            warn("the recorded publishers offered different QoS; replaying with reliable, volatile")
        return QoSProfile(depth=depth)
    history = _policy(HistoryPolicy, first.get("history"), HistoryPolicy.KEEP_LAST)
    recorded_depth = int(first.get("depth") or 0)
    if history == HistoryPolicy.KEEP_ALL:
        history_kwargs: dict[str, Any] = {"history": HistoryPolicy.KEEP_ALL}
    else:
        history_kwargs = {"history": HistoryPolicy.KEEP_LAST, "depth": recorded_depth or depth}
    return QoSProfile(
        **history_kwargs,
        reliability=_policy(ReliabilityPolicy, first.get("reliability"), ReliabilityPolicy.RELIABLE),
        durability=_policy(DurabilityPolicy, first.get("durability"), DurabilityPolicy.VOLATILE),
        deadline=_duration(first.get("deadline")),
        lifespan=_duration(first.get("lifespan")),
        liveliness=_policy(LivelinessPolicy, first.get("liveliness"), LivelinessPolicy.AUTOMATIC),
        liveliness_lease_duration=_duration(first.get("liveliness_lease_duration")),
        avoid_ros_namespace_conventions=bool(first.get("avoid_ros_namespace_conventions", False)),
    )


def _message_class_of(slot: Any) -> Any:
    """The message class of a rosidl slot type (a NamespacedType), else None."""
    namespaces = getattr(slot, "namespaces", None)
    return import_message_class("/".join([*namespaces, slot.name])) if namespaces else None


def copy_fields(source: Any, target: Any) -> Any:
    """``target`` (an rclpy message) with every field that ``source`` (a decoded message of another
    definition of the same type) has under the same name and a fitting type; the others as they were."""
    for (name, _), slot in zip(target.get_fields_and_field_types().items(), target.SLOT_TYPES, strict=True):
        if not hasattr(source, name):
            continue
        value = getattr(source, name)
        element = _message_class_of(getattr(slot, "value_type", None))
        try:
            if _message_class_of(slot) is not None:
                copy_fields(value, getattr(target, name))
            elif element is not None:
                setattr(target, name, [copy_fields(v, element()) for v in value])
            else:
                setattr(target, name, value)
        except (AssertionError, TypeError, ValueError, AttributeError):
            pass  # the field's type changed: it keeps its default
    return target


def recorded_converter(bag: BagFile, channel_id: int, msg_class: Any) -> Callable[[bytes], Any] | None:
    """None when the channel's recorded schema defines the installed type's fields; else a function from a
    recorded message's CDR bytes to an installed-type message (module docstring)."""
    from mcap_ros2.decoder import DecoderFactory

    record = bag.state.channels.get(channel_id)
    schema = bag.state.schemas.get(record.schema_id) if record is not None else None
    if schema is None:
        return None
    try:
        text = schema.data.decode("utf-8")
        installed = ros2msg_definition(schema.name)
    except (UnicodeDecodeError, MessageTypeError):
        return None
    if same_fields(rewrite_ros2msg(schema.name, text) or text, installed):
        return None
    decode = DecoderFactory().decoder_for(MESSAGE_ENCODING, schema)
    if decode is None:
        return None
    return lambda data: copy_fields(decode(data), msg_class())


def parse_remaps(items: Iterable[str]) -> dict[str, str]:
    """``["OLD:=NEW", ...]`` -> {"/OLD": "/NEW"}; PlayerError for a malformed item."""
    remap: dict[str, str] = {}
    for item in items:
        old, sep, new = item.partition(":=")
        if not sep or not old.strip() or not new.strip():
            raise PlayerError(f"--remap wants OLD:=NEW (topic names), got {item!r}")
        remap[normalize_topic(old)] = normalize_topic(new)
    return remap


class PlayerNode(Node):
    """Publishers for the playable topics of a bag (one per recorded topic), and ``/clock``."""

    def __init__(
        self,
        bag: BagFile,
        *,
        topics: Iterable[str] | None = None,
        remap: Mapping[str, str] | None = None,
        clock: bool = False,
        qos_depth: int = DEFAULT_QOS_DEPTH,
        node_name: str = "hooksim_player",
        context: Any = None,
        log: Callable[[str], None] | None = None,
    ) -> None:
        super().__init__(node_name, context=context, start_parameter_services=False)
        self._log = log or (lambda line: print(line, flush=True))
        remap = dict(remap or {})
        wanted = None if topics is None else {normalize_topic(t) for t in topics}
        if wanted is not None:
            missing = sorted(wanted - set(bag.topics()))
            if missing:
                self._log(f"hooksim replay: warning: not in the bag: {', '.join(missing)}")
        self.publishers_by_channel: dict[int, Any] = {}
        self.published_topic: dict[int, str] = {}
        self.converters: dict[int, Callable[[bytes], Any]] = {}  # channels recorded with another definition
        skipped_types: dict[str, list[str]] = {}
        for channel in bag.channels.values():
            if wanted is not None and channel.topic not in wanted:
                continue
            if clock and channel.topic == CLOCK_TOPIC:
                self._log(
                    "hooksim replay: warning: the bag's own /clock is not played (--clock publishes one)"
                )
                continue
            if channel.message_encoding != MESSAGE_ENCODING or not channel.type_name:
                self._log(f"hooksim replay: warning: skipping {channel.topic}: not a ROS 2 (cdr) topic")
                continue
            try:
                msg_class = import_message_class(channel.type_name)
            except MessageTypeError:
                skipped_types.setdefault(channel.type_name, []).append(channel.topic)
                continue
            name = remap.get(channel.topic, channel.topic)

            def warn(text: str, topic: str = channel.topic) -> None:
                self._log(f"hooksim replay: warning: {topic}: {text}")

            qos = qos_from_rosbag2(channel.offered_qos_profiles, qos_depth, warn)
            self.publishers_by_channel[channel.id] = self.create_publisher(msg_class, name, qos)
            self.published_topic[channel.id] = name
            converter = recorded_converter(bag, channel.id, msg_class)
            if converter is not None:
                self.converters[channel.id] = converter
        if self.converters:
            converted = sorted({self.published_topic[c] for c in self.converters})
            self._log(
                "hooksim replay: recorded with an older definition of their type, converted to the installed "
                f"one (new fields at their defaults): {', '.join(converted)}"
            )
        for type_name, names in sorted(skipped_types.items()):
            self._log(
                f"hooksim replay: warning: message type {type_name} is not installed; "
                f"skipping {', '.join(names)}"
            )
        self.clock_publisher = None
        if clock:
            from rosgraph_msgs.msg import Clock

            self._clock_msg = Clock()
            self.clock_publisher = self.create_publisher(Clock, CLOCK_TOPIC, QoSProfile(depth=10))

    def publish(self, message: BagMessage) -> bool:
        publisher = self.publishers_by_channel.get(message.channel.id)
        if publisher is None:
            return False
        convert = self.converters.get(message.channel.id)
        publisher.publish(message.data if convert is None else convert(message.data))
        return True

    def publish_clock(self, time_ns: int) -> None:
        """Publish /clock at ``time_ns`` [ns]."""
        if self.clock_publisher is not None:
            self._clock_msg.clock.sec, self._clock_msg.clock.nanosec = divmod(int(time_ns), NS_PER_S)
            self.clock_publisher.publish(self._clock_msg)

    def all_matched(self) -> bool:
        """Every topic played (and /clock, when it is published) has a subscriber."""
        publishers = [*self.publishers_by_channel.values()]
        if self.clock_publisher is not None:
            publishers.append(self.clock_publisher)
        return all(p.get_subscription_count() > 0 for p in publishers)

    def wait_for_acks(self, timeout_s: float) -> None:
        """Give reliable subscribers ``timeout_s`` [s] in all to acknowledge what was published."""
        deadline = time.monotonic() + timeout_s
        for publisher in self.publishers_by_channel.values():
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                break
            publisher.wait_for_all_acked(Duration(nanoseconds=int(remaining * NS_PER_S)))


def replay(
    path: str | os.PathLike[str],
    *,
    rate: float = 1.0,
    loop: bool = False,
    clock: bool = False,
    clock_hz: float = 40.0,
    topics: Iterable[str] | None = None,
    start_offset_s: float = 0.0,
    remap: Mapping[str, str] | None = None,
    qos_depth: int = DEFAULT_QOS_DEPTH,
    delay_s: float = 0.0,
    wait_for_subscribers_s: float = 0.0,
    ack_timeout_s: float = 0.5,
    stop_event: threading.Event | None = None,
    handle_signals: bool = True,
    domain_id: int | None = None,
    log: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Play the bag at ``path`` (see the module docstring) until its end (or, with ``loop``, until
    ``stop_event`` is set or SIGINT/SIGTERM arrives). Returns a summary: messages published per topic,
    the wall time from the first to the last message [s], the loops played.

    ``delay_s`` [s]: wait after creating the publishers, before the first message (for subscribers to
    discover them). ``wait_for_subscribers_s`` [s]: before that, wait up to this long until every
    publisher has matched a subscriber. ``ack_timeout_s`` [s]: at the end, wait up to this long for reliable
    subscribers to acknowledge everything (Fast DDS asks for acknowledgements with its heartbeat, every
    few seconds: a longer wait only matters when messages were lost and must be sent again).
    """
    from rclpy.context import Context
    from rclpy.signals import SignalHandlerOptions

    if not (rate > 0 and rate < float("inf")):
        raise PlayerError(f"rate must be a finite number > 0, got {rate}")
    if clock and not clock_hz > 0:
        raise PlayerError(f"clock rate must be > 0 Hz, got {clock_hz}")
    if start_offset_s < 0:
        raise PlayerError(f"start offset must be >= 0 s, got {start_offset_s}")
    say = log or (lambda line: print(line, flush=True))
    bag = open_bag(path)
    if not bag.complete:
        say(
            f"hooksim replay: warning: {bag.state.problem}; playing the {bag.message_count} messages of its "
            f"complete chunks ('hooksim bag repair {bag.path}' completes the file)"
        )
    stop = stop_event or threading.Event()
    context = Context()
    node = None
    previous: dict[signal.Signals, Any] = {}
    counts: dict[str, int] = {}
    loops = 0
    first_wall = last_wall = None
    if handle_signals and threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGINT, signal.SIGTERM):
            previous[sig] = signal.signal(sig, lambda *_: stop.set())
    try:
        rclpy.init(context=context, domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
        node = PlayerNode(
            bag, topics=topics, remap=remap, clock=clock, qos_depth=qos_depth, context=context, log=say
        )
        channels = list(node.publishers_by_channel)
        if not channels and not clock:
            raise PlayerError(f"nothing to play in {bag.path} (no topic left to publish)")
        bag_start = bag.start_ns or 0
        start_ns = bag_start + int(round(start_offset_s * NS_PER_S))
        selected = [bag.channels[c].topic for c in channels]
        if wait_for_subscribers_s > 0:
            deadline = time.monotonic() + wait_for_subscribers_s
            while not node.all_matched() and time.monotonic() < deadline and not stop.is_set():
                stop.wait(0.02)
            if not node.all_matched():
                say(
                    "hooksim replay: warning: not every topic has a subscriber after "
                    f"{wait_for_subscribers_s} s"
                )
        if delay_s > 0:
            stop.wait(delay_s)
        duration = ((bag.end_ns or 0) - start_ns) / NS_PER_S
        say(
            f"hooksim replay: playing {len(selected)} topics from {bag.path} "
            f"({max(duration, 0.0):.3f} s of bag time at rate {rate:g})"
        )
        period = 1.0 / clock_hz if clock else None
        while not stop.is_set():
            messages = bag.iter_messages(selected, start_ns=start_ns)
            wall0 = time.monotonic()
            t0 = None
            next_clock = wall0
            for message in messages:
                if t0 is None:
                    t0 = message.log_time_ns
                target = wall0 + (message.log_time_ns - t0) / NS_PER_S / rate
                while not stop.is_set():
                    now = time.monotonic()
                    if period is not None and now >= next_clock:
                        # Bag time runs with the wall clock, but not past the message waiting to go out.
                        bag_now = t0 + int((now - wall0) * rate * NS_PER_S)
                        node.publish_clock(min(bag_now, message.log_time_ns))
                        next_clock = max(next_clock + period, now)
                    remaining = target - now
                    if remaining <= 0:
                        break
                    stop.wait(remaining if period is None else max(0.0, min(remaining, next_clock - now)))
                if stop.is_set():
                    break
                if period is not None:
                    node.publish_clock(message.log_time_ns)
                if node.publish(message):
                    topic = node.published_topic[message.channel.id]
                    counts[topic] = counts.get(topic, 0) + 1
                    last_wall = time.monotonic()
                    if first_wall is None:
                        first_wall = last_wall
            if t0 is None:
                say("hooksim replay: warning: no message to play (check --topics and --start-offset)")
                break
            loops += 1
            if not loop:
                break
        if ack_timeout_s > 0:
            node.wait_for_acks(ack_timeout_s)
    finally:
        if node is not None:
            node.destroy_node()
        context.try_shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    summary = {
        "path": str(bag.path),
        "messages": sum(counts.values()),
        "topics": counts,
        "play_time_s": (last_wall - first_wall) if first_wall is not None and last_wall is not None else 0.0,
        "loops": loops,
        "rate": rate,
    }
    say(f"hooksim replay: published {summary['messages']} messages in {summary['play_time_s']:.3f} s")
    return summary
