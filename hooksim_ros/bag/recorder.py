"""The MCAP recorder: a node with serialized (raw) subscriptions that writes a bag in rosbag2's layout.

- Topics: the ones named, or all (``all_topics``; hidden ``/_...`` topics and ``exclude`` matches left
  out). The graph is polled every ``discovery_period_s``, so topics that appear later are picked up; a
  topic is subscribed once it has a publisher (whose QoS is then recorded).
- Subscriptions are raw (the CDR bytes as they came over DDS, never deserialized) with the QoS adapted to
  the publishers like rosbag2 does: reliable if every publisher is reliable, else best effort;
  transient-local if every publisher is, else volatile; keep-last ``qos_depth``.
- The recorded topics (and ``/clock``) are drained through a wait set of the recorder's own
  (:func:`hooksim_ros.draining.spin_draining`): each wake-up writes everything waiting on every topic (rclpy's
  executor would rebuild its wait set, some 0.4 ms, for each message; this is what lets the recorder keep up
  with fast publishers). After a wake-up that found only a few messages the recorder pauses
  ``batch_wait_s`` (5 ms) so that the next one finds more. The executor runs the timers (discovery,
  flushes) every 0.1 s.
- Timestamps [ns]: log time = receive time. ``time_source="wall"``: the middleware's receive time (Unix
  epoch). ``"sim"``: the latest ``/clock`` value (messages that arrive before the first ``/clock`` message
  are logged at its time). ``"auto"`` (default) decides at the first message: sim if ``/clock`` has a
  publisher or a clock message has arrived, else wall. Publish time = the ``std_msgs/Header`` stamp of
  messages whose first field is a header (with a stamp that is set: not zero, not negative), else
  the log time.
- Crash safety: the chunk in progress is written every ``flush_interval_s``; Ctrl-C and SIGTERM finish
  the file (metadata record, summary); after SIGKILL the chunks written so far stay readable and
  ``hooksim bag repair`` completes the file.
"""

from __future__ import annotations

import bisect
import os
import re
import signal
import struct
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import rclpy
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy
from rclpy.topic_or_service_is_hidden import topic_or_service_is_hidden

from hooksim_core.errors import HooksimError
from hooksim_ros.bag.layout import DEFAULT_CHUNK_SIZE, NS_PER_S
from hooksim_ros.bag.qos import duration_to_yaml
from hooksim_ros.bag.schema import (
    MessageTypeError,
    header_is_first_field,
    import_message_class,
    installed_type_hash,
    ros2msg_definition,
)
from hooksim_ros.bag.writer import BagWriter
from hooksim_ros.draining import DrainedGroup, drained_subscription, spin_draining, take_waiting

TIME_SOURCES = ("auto", "wall", "sim")
CLOCK_TOPIC = "/clock"
DEFAULT_QOS_DEPTH = 1000

_STAMP_LE = struct.Struct("<iI")
_STAMP_BE = struct.Struct(">iI")


class RecorderError(HooksimError):
    """The recorder was asked for something it cannot do (no topics chosen, bad option)."""


def _policy_name(enum_type: Any, value: Any) -> str:
    try:
        return enum_type(int(value)).name.lower()
    except (ValueError, TypeError):
        return "unknown"


def qos_to_rosbag2(qos: QoSProfile) -> dict[str, Any]:
    """A QoS profile as rosbag2 (metadata version 9) writes it into ``offered_qos_profiles``."""
    return {
        "history": _policy_name(HistoryPolicy, qos.history),
        "depth": int(qos.depth),
        "reliability": _policy_name(ReliabilityPolicy, qos.reliability),
        "durability": _policy_name(DurabilityPolicy, qos.durability),
        "deadline": duration_to_yaml(qos.deadline.nanoseconds),
        "lifespan": duration_to_yaml(qos.lifespan.nanoseconds),
        "liveliness": _policy_name(LivelinessPolicy, qos.liveliness),
        "liveliness_lease_duration": duration_to_yaml(qos.liveliness_lease_duration.nanoseconds),
        "avoid_ros_namespace_conventions": bool(qos.avoid_ros_namespace_conventions),
    }


def subscription_qos(offered: Sequence[QoSProfile], depth: int) -> QoSProfile:
    """The QoS to request from publishers offering ``offered`` (rosbag2's adapt_request_to_offers)."""
    reliable = bool(offered) and all(q.reliability == ReliabilityPolicy.RELIABLE for q in offered)
    transient = bool(offered) and all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offered)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if transient else DurabilityPolicy.VOLATILE,
    )


def cdr_time_ns(data: bytes) -> int | None:
    """The builtin_interfaces/Time [ns] at the start of a message's CDR bytes (the stamp of a leading
    std_msgs/Header, the time of a rosgraph_msgs/Clock), or None (unknown encapsulation, negative or
    malformed time)."""
    if len(data) < 12 or data[0] != 0 or data[1] not in (0, 1, 6, 7):  # CDR / plain CDR2, BE or LE
        return None
    sec, nanosec = (_STAMP_LE if data[1] & 1 else _STAMP_BE).unpack_from(data, 4)
    if sec < 0 or nanosec >= NS_PER_S:
        return None
    return sec * NS_PER_S + nanosec


def header_stamp_ns(data: bytes) -> int | None:
    """The header stamp [ns] from the CDR bytes of a message whose first field is a std_msgs/Header, or
    None (unknown encapsulation; a zero, negative or malformed stamp: zero means it was never set)."""
    stamp = cdr_time_ns(data)
    return stamp or None


def normalize_topic(name: str) -> str:
    name = name.strip()
    return name if name.startswith("/") else "/" + name


class RecorderNode(Node):
    """Subscribes raw to the chosen topics and writes what arrives to a :class:`BagWriter`."""

    def __init__(
        self,
        writer: BagWriter,
        *,
        topics: Iterable[str] | None = None,
        all_topics: bool = False,
        exclude: str | None = None,
        time_source: str = "auto",
        qos_depth: int = DEFAULT_QOS_DEPTH,
        discovery_period_s: float = 0.2,
        flush_interval_s: float = 1.0,
        node_name: str = "hooksim_recorder",
        context: Any = None,
        log: Callable[[str], None] | None = None,
    ) -> None:
        if time_source not in TIME_SOURCES:
            raise RecorderError(f"time source must be one of {', '.join(TIME_SOURCES)}, got {time_source!r}")
        super().__init__(node_name, context=context, start_parameter_services=False)
        self.writer = writer
        self._topics = {normalize_topic(t) for t in topics} if topics else set()
        self._all = all_topics
        self._exclude = re.compile(exclude) if exclude else None
        self._depth = qos_depth
        self._log = log or (lambda line: print(line, flush=True))
        self._recorded: dict[str, Any] = {}
        self._sources: list[tuple[Any, int, bool, bool]] = []  # (subscription, channel, stamped, is /clock)
        self._skipped: set[str] = set()
        self._warned_types: set[str] = set()
        self._mode: str | None = None if time_source == "auto" else time_source
        # Sim time: the middleware receive times [ns, wall clock] and values [ns] of the /clock messages, in
        # the order received; a message is logged at the value of the last /clock received before it.
        self._clock_received_ns: list[int] = []
        self._clock_value_ns: list[int] = []
        self._pending: list[tuple[int, bytes, int | None]] = []  # sim mode, before the first /clock
        self.messages_taken = 0
        self.drained = DrainedGroup()  # /clock and the recorded topics: taken by spin_draining
        self._clock_sub = None
        if time_source in ("auto", "sim"):
            from rosgraph_msgs.msg import Clock

            self._clock_sub = drained_subscription(
                self,
                self.drained,
                Clock,
                CLOCK_TOPIC,
                QoSProfile(depth=100, reliability=ReliabilityPolicy.BEST_EFFORT),
                raw=False,
            )
        self.create_timer(discovery_period_s, self.discover)
        self.create_timer(flush_interval_s, self.writer.flush)
        self.discover()

    # -- topics -------------------------------------------------------------------------------------------

    @property
    def time_mode(self) -> str | None:
        """The time mode, "wall" or "sim", once decided (at the first message in "auto"); else None."""
        return self._mode

    def _wanted(self, topic: str) -> bool:
        if topic in self._topics:
            return True
        if not self._all or topic_or_service_is_hidden(topic):
            return False
        return not (self._exclude and self._exclude.search(topic))

    def discover(self) -> None:
        """Subscribe to every wanted topic that has appeared on the graph since the last look."""
        for topic, types in self.get_topic_names_and_types():
            if topic in self._recorded or topic in self._skipped or not self._wanted(topic):
                continue
            self._subscribe(topic, types)

    def _subscribe(self, topic: str, types: Sequence[str]) -> None:
        type_name = types[0]
        if len(types) > 1 and topic not in self._warned_types:
            self._warned_types.add(topic)
            self._log(
                f"hooksim record: warning: {topic} has several types ({', '.join(types)}); using {type_name}"
            )
        try:
            msg_class = import_message_class(type_name)
        except MessageTypeError:
            self._skipped.add(topic)
            self._log(f"hooksim record: warning: skipping {topic}: message type {type_name} is not installed")
            return
        publishers = [p for p in self.get_publishers_info_by_topic(topic) if p.topic_type == type_name]
        if not publishers:
            return  # only subscribers so far: wait for a publisher, whose QoS we record
        try:
            definition = ros2msg_definition(type_name)
        except MessageTypeError as exc:
            definition = ""
            self._log(f"hooksim record: warning: {topic}: {exc}; its schema is left empty")
        hashes = [str(p.topic_type_hash) for p in publishers if str(p.topic_type_hash).startswith("RIHS")]
        type_hash = hashes[0] if hashes else (installed_type_hash(type_name) or "")
        offered = [p.qos_profile for p in publishers]
        channel_id = self.writer.add_topic(
            topic,
            type_name,
            definition,
            offered_qos_profiles=[qos_to_rosbag2(q) for q in offered],
            type_hash=type_hash,
        )
        stamped = header_is_first_field(msg_class)
        is_clock = topic == CLOCK_TOPIC
        subscription = drained_subscription(
            self, self.drained, msg_class, topic, subscription_qos(offered, self._depth), raw=True
        )
        self._recorded[topic] = subscription
        self._sources.append((subscription, channel_id, stamped, is_clock))
        self._log(f"hooksim record: recording {topic} [{type_name}]")

    def drain(self) -> int:
        """Take what is waiting on /clock (first, so that every message finds the /clock received before
        it), then write what is waiting on every recorded topic. Returns how many messages were written."""
        before = self.messages_taken
        self._take_clocks()
        self._take_all()
        return self.messages_taken - before

    def _take_all(self) -> None:
        for subscription, channel_id, stamped, is_clock in self._sources:
            for data, info in take_waiting(subscription, raw=True):
                self._store(channel_id, data, info, stamped, is_clock)

    # -- time ---------------------------------------------------------------------------------------------

    def _on_clock(self, msg: Any, info: Mapping[str, Any]) -> None:
        value = msg.clock.sec * NS_PER_S + msg.clock.nanosec
        received = info.get("received_timestamp") or time.time_ns()
        index = bisect.bisect_right(self._clock_received_ns, received)
        self._clock_received_ns.insert(index, received)
        self._clock_value_ns.insert(index, value)
        if len(self._clock_received_ns) > 20_000:  # keep the last 10000 (many seconds of any backlog)
            del self._clock_received_ns[:10_000], self._clock_value_ns[:10_000]
        if self._pending and self._mode == "sim":
            pending, self._pending = self._pending, []
            for channel_id, data, stamp in pending:
                self.writer.write(channel_id, data, self._clock_value_ns[0], stamp)

    def _take_clocks(self) -> None:
        subscription = self._clock_sub
        if subscription is None or self._mode == "wall":
            return
        for msg, info in take_waiting(subscription, raw=False):
            self._on_clock(msg, info)

    def _sim_time_ns(self, received_ns: int) -> int | None:
        """The /clock value [ns] at middleware receive time ``received_ns``: of the last /clock received
        before; the first /clock's value for anything received earlier; None before any /clock."""
        if not self._clock_received_ns:
            return None
        index = bisect.bisect_right(self._clock_received_ns, received_ns) - 1
        return self._clock_value_ns[max(index, 0)]

    def _decide_time_mode(self) -> str:
        if self._clock_received_ns or self.count_publishers(CLOCK_TOPIC) > 0:
            mode = "sim"
        else:
            mode = "wall"
        self._log(f"hooksim record: log time is {'the /clock time' if mode == 'sim' else 'wall-clock time'}")
        return mode

    def _store(
        self, channel_id: int, data: bytes, info: Mapping[str, Any], stamped: bool, is_clock: bool
    ) -> None:
        self.messages_taken += 1
        if self._mode is None:
            self._mode = self._decide_time_mode()
        stamp = header_stamp_ns(data) if stamped else None
        received_ns = info.get("received_timestamp") or time.time_ns()
        if self._mode == "wall":
            log_ns: int | None = received_ns
        elif is_clock:
            log_ns = cdr_time_ns(data)  # a /clock message is logged at its own time
        else:
            log_ns = self._sim_time_ns(received_ns)
        if log_ns is None:
            self._pending.append((channel_id, data, stamp))
            return
        self.writer.write(channel_id, data, log_ns, stamp)

    # -- end ----------------------------------------------------------------------------------------------

    def close(self) -> None:
        """Stop subscribing and finish the file."""
        for subscription in list(self._recorded.values()):
            self.destroy_subscription(subscription)
        self._recorded.clear()
        self._sources.clear()
        if self._pending:
            self._log(
                f"hooksim record: warning: {len(self._pending)} message(s) arrived but no /clock message "
                "ever did; they are logged at time 0"
            )
            for channel_id, data, stamp in self._pending:
                self.writer.write(channel_id, data, 0, stamp)
            self._pending = []
        self.writer.finish()


def record(
    out: str | os.PathLike[str],
    topics: Iterable[str] | None = None,
    *,
    all_topics: bool = False,
    exclude: str | None = None,
    duration_s: float | None = None,
    time_source: str = "auto",
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    compression: str = "zstd",
    flush_interval_s: float = 1.0,
    qos_depth: int = DEFAULT_QOS_DEPTH,
    overwrite: bool = False,
    batch_wait_s: float = 0.005,
    stop_event: threading.Event | None = None,
    handle_signals: bool = True,
    domain_id: int | None = None,
    log: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Record to ``out`` until ``duration_s`` [s, wall clock] has passed, ``stop_event`` is set, or (with
    ``handle_signals``, in the main thread) SIGINT/SIGTERM arrives; then finish the file. Returns a summary
    (path, messages, per-topic counts, duration). It prints ``hooksim record: writing <out> ...`` once it
    is subscribing (to ``log``, default stdout).

    ``batch_wait_s`` [s]: after a wake-up that took only a few messages, wait this long before the next, so
    that messages gather (their queues hold ``qos_depth`` each; wall-clock log times are the middleware's
    receive times, so this costs no timing accuracy).

    The recorder runs in an rclpy context of its own, so it can run in a thread of a process that has ROS
    nodes of its own (pass ``stop_event`` and ``handle_signals=False`` there).
    """
    from rclpy.context import Context
    from rclpy.signals import SignalHandlerOptions

    topics = [t for t in (topics or []) if t.strip()]
    if not topics and not all_topics:
        raise RecorderError("choose what to record: --topics T [T ...] or --all")
    if duration_s is not None and not duration_s > 0:
        raise RecorderError(f"duration must be > 0 s, got {duration_s}")
    say = log or (lambda line: print(line, flush=True))
    stop = stop_event or threading.Event()
    previous: dict[signal.Signals, Any] = {}
    if handle_signals and threading.current_thread() is threading.main_thread():
        for sig in (signal.SIGINT, signal.SIGTERM):
            previous[sig] = signal.signal(sig, lambda *_: stop.set())
    try:
        writer = BagWriter(out, chunk_size=chunk_size, compression=compression, overwrite=overwrite)
    except BaseException:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        raise
    context = Context()
    node = None
    started = time.monotonic()
    try:
        rclpy.init(context=context, domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
        node = RecorderNode(
            writer,
            topics=topics,
            all_topics=all_topics,
            exclude=exclude,
            time_source=time_source,
            qos_depth=qos_depth,
            flush_interval_s=flush_interval_s,
            context=context,
            log=say,
        )
        chosen = "all topics" if all_topics else ", ".join(sorted(normalize_topic(t) for t in topics))
        say(f"hooksim record: writing {writer.path} ({chosen}); Ctrl-C to stop")
        spin_draining(
            node,
            node.drained,
            node.drain,
            batch_wait_s=batch_wait_s,
            gather=max(1, qos_depth // 4),  # a pause cannot overflow a queue of qos_depth
            until=stop.is_set,
            deadline=None if duration_s is None else started + duration_s,
        )
    finally:
        try:
            if node is not None:
                for timer in list(node.timers):
                    timer.cancel()
                    node.destroy_timer(timer)
                node.close()
            else:
                writer.finish()
        finally:
            if node is not None:
                node.destroy_node()
            context.try_shutdown()
            for sig, handler in previous.items():
                signal.signal(sig, handler)
    elapsed = time.monotonic() - started
    counts = {c.topic: c.count for c in writer.channels.values()}
    summary = {
        "path": str(writer.path),
        "messages": sum(counts.values()),
        "topics": counts,
        "wall_time_s": elapsed,
        "time_source": node.time_mode if node is not None else None,
    }
    say(f"hooksim record: wrote {summary['messages']} messages on {len(counts)} topics to {writer.path}")
    return summary


def recorder_command(
    out: str | os.PathLike[str],
    topics: Iterable[str] | None = None,
    *,
    duration_s: float | None = None,
    time_source: str = "auto",
    exclude: str | None = None,
    extra_args: Sequence[str] = (),
) -> list[str]:
    """The command line of a recorder child process (``topics=None``: all topics)."""
    cmd = [
        sys.executable,
        "-m",
        "hooksim_ros.commands.bag",
        "record",
        "--out",
        str(out),
        "--time-source",
        time_source,
    ]
    topics = list(topics or [])
    cmd += ["--topics", *topics] if topics else ["--all"]
    if duration_s is not None:
        cmd += ["--duration", repr(float(duration_s))]
    if exclude:
        cmd += ["--exclude", exclude]
    return cmd + list(extra_args)


def demo_command(path: str | os.PathLike[str]) -> list[str]:
    """The recorder process of ``hooksim demo --record FILE.mcap``: every topic, log time = the /clock time
    of the simulator (messages before its first /clock are logged at that first time); stops cleanly on
    SIGINT."""
    return recorder_command(path, None, time_source="sim")


def start_recorder_process(
    out: str | os.PathLike[str],
    topics: Iterable[str] | None = None,
    *,
    duration_s: float | None = None,
    time_source: str = "auto",
    exclude: str | None = None,
    extra_args: Sequence[str] = (),
    env: Mapping[str, str] | None = None,
    **popen_kwargs: Any,
) -> subprocess.Popen[Any]:
    """Start ``hooksim record`` as a child process (``topics=None``: all topics) with this interpreter and
    environment (or ``env``). Stop it with :func:`stop_recorder_process` (SIGINT: the file is finished).
    It is recording once it has printed ``hooksim record: writing ...``; a SIGINT that comes earlier, while
    Python is still starting, is lost if the parent ignores SIGINT (a background job of a shell), so
    :func:`stop_recorder_process` falls back to SIGTERM.

    ``popen_kwargs`` go to ``subprocess.Popen`` (e.g. ``stdout=subprocess.PIPE, text=True``).
    """
    popen_kwargs.setdefault("stdin", subprocess.DEVNULL)
    return subprocess.Popen(
        recorder_command(
            Path(out),
            topics,
            duration_s=duration_s,
            time_source=time_source,
            exclude=exclude,
            extra_args=extra_args,
        ),
        env=dict(env) if env is not None else None,
        **popen_kwargs,
    )


def stop_recorder_process(process: subprocess.Popen[Any], timeout_s: float = 10.0) -> int:
    """Stop a recorder child: SIGINT (it finishes its file), then SIGTERM, then SIGKILL if it hangs
    (each after ``timeout_s``). Returns its exit code."""
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        if process.poll() is not None:
            break
        process.send_signal(sig)
        try:
            process.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            continue
    return process.wait()
