"""MCAP bags in rosbag2's layout: writing, tolerant reading, ``info``, ``export`` to CSV and ``repair``.

No rclpy here: this module works on files only (the recorder and the player add the ROS side).

Layout written (the ``ros2`` MCAP profile as rosbag2's MCAP storage plugin writes it in Jazzy):

- one Schema per message type: name ``pkg/msg/Type``, encoding ``ros2msg``, data = the full definition
  (:func:`hooksim_ros.bag.schema.ros2msg_definition`);
- one Channel per topic: message encoding ``cdr``, metadata ``offered_qos_profiles`` (YAML list of the
  publishers' QoS profiles, rosbag2 metadata version 9: policy names as strings, durations as sec/nsec)
  and ``topic_type_hash`` (``RIHS01_...``, empty when unknown);
- messages in zstd-compressed chunks, each chunk followed by its message indexes;
- at the end a Metadata record ``rosbag2`` with key ``serialized_metadata`` (the YAML of rosbag2's
  BagMetadata: version 9, storage ``mcap``, duration, start, counts per topic, ros_distro), then the
  summary section (schemas, channels, statistics, chunk/metadata indexes, summary offsets) and the footer.

Crash safety: the writer hands every finished chunk straight to the operating system (no user-space
buffer), so a process killed at any moment leaves a file whose complete chunks are readable;
:func:`repair` turns such a file into a complete one.
"""

from __future__ import annotations

import csv
import datetime as _dt
import io
import json
import math
import os
import re
import struct
import tempfile
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hooksim_core import __version__ as HOOKSIM_VERSION
from hooksim_core.errors import HooksimError

ROS_DISTRO = "jazzy"
ROSBAG2_METADATA_VERSION = 9  # Jazzy: QoS policies as strings
DEFAULT_CHUNK_SIZE = 1024 * 1024  # [bytes] uncompressed; rosbag2's MCAP default is 768 KiB
MCAP_MAGIC = b"\x89MCAP0\r\n"
NS_PER_S = 1_000_000_000
_RECORD_HEADER = struct.Struct("<BQ")  # opcode, record length


class BagError(HooksimError):
    """An MCAP file is missing, not an MCAP file, corrupt, or cannot be written."""


# ---------------------------------------------------------------------------------------------------------
# QoS profiles as rosbag2 writes them (YAML, metadata version 9)
# ---------------------------------------------------------------------------------------------------------

INFINITE_DURATION_NS = 2**63 - 1  # RMW_DURATION_INFINITE
# Durations that older RMWs reported for "infinite" (rosbag2 maps them to infinite on reading).
_LEGACY_INFINITE = {(0x7FFFFFFF, 0xFFFFFFFF), (0x7FFFFFFF, 0x7FFFFFFF), (9223372036, 854775807)}


def duration_to_yaml(ns: int) -> dict[str, int]:
    """A duration [ns] as rosbag2's ``{sec, nsec}``."""
    ns = min(max(int(ns), 0), INFINITE_DURATION_NS)
    return {"sec": ns // NS_PER_S, "nsec": ns % NS_PER_S}


def duration_from_yaml(value: Any) -> int:
    """rosbag2's ``{sec, nsec}`` -> nanoseconds (:data:`INFINITE_DURATION_NS` for the infinite values)."""
    if not isinstance(value, Mapping):
        return INFINITE_DURATION_NS
    sec, nsec = int(value.get("sec", 0)), int(value.get("nsec", 0))
    if (sec, nsec) in _LEGACY_INFINITE:
        return INFINITE_DURATION_NS
    return min(sec * NS_PER_S + nsec, INFINITE_DURATION_NS)


def qos_profiles_yaml(profiles: Sequence[Mapping[str, Any]]) -> str:
    """The ``offered_qos_profiles`` channel metadata: a YAML list of profile dicts (``[]`` when empty)."""
    import yaml

    if not profiles:
        return "[]"
    return yaml.safe_dump([dict(p) for p in profiles], sort_keys=False, default_flow_style=False).rstrip("\n")


def parse_qos_profiles(text: str) -> list[dict[str, Any]]:
    """Parse ``offered_qos_profiles`` (YAML list; empty or unreadable -> [])."""
    import yaml

    if not text or not text.strip():
        return []
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        return []
    return [dict(p) for p in value if isinstance(p, Mapping)] if isinstance(value, list) else []


# ---------------------------------------------------------------------------------------------------------
# Writing
# ---------------------------------------------------------------------------------------------------------


class _UnbufferedSink:
    """A write-only file without a user-space buffer, for ``mcap.writer.Writer``.

    The Writer wraps a ``RawIOBase`` in a ``BufferedWriter``; this class is not one, so each ``write`` (a
    whole chunk, its message indexes, a metadata record, the summary) goes straight to the kernel, where it
    survives the process being killed.
    """

    def __init__(self, path: Path) -> None:
        self._file = open(path, "wb", buffering=0)  # noqa: SIM115 - closed by close()
        self._position = 0

    def write(self, data: bytes | bytearray | memoryview) -> int:
        view = memoryview(data)
        while view:
            written = self._file.write(view)
            view = view[written:]
        self._position += len(data)
        return len(data)

    def tell(self) -> int:
        return self._position

    def flush(self) -> None:
        pass

    def fsync(self) -> None:
        os.fsync(self._file.fileno())

    def close(self) -> None:
        self._file.close()


@dataclass
class ChannelInfo:
    """A channel of a bag and what was written on it."""

    id: int
    topic: str
    type_name: str  # the schema name, pkg/msg/Type ("" without a schema)
    message_encoding: str
    metadata: dict[str, str]
    count: int = 0
    bytes: int = 0  # [bytes] message payloads
    first_log_ns: int | None = None
    last_log_ns: int | None = None

    @property
    def offered_qos_profiles(self) -> list[dict[str, Any]]:
        return parse_qos_profiles(self.metadata.get("offered_qos_profiles", ""))

    @property
    def type_hash(self) -> str:
        return self.metadata.get("topic_type_hash", "")

    def count_message(self, log_ns: int, size: int) -> None:
        self.count += 1
        self.bytes += size
        if self.first_log_ns is None or log_ns < self.first_log_ns:
            self.first_log_ns = log_ns
        if self.last_log_ns is None or log_ns > self.last_log_ns:
            self.last_log_ns = log_ns


def rosbag2_metadata(
    file_name: str, channels: Iterable[ChannelInfo], custom_data: Mapping[str, str] | None = None
) -> dict[str, Any]:
    """rosbag2's BagMetadata (version 9) for one MCAP file, as a dict (what ``serialized_metadata`` holds)."""
    channels = list(channels)
    firsts = [c.first_log_ns for c in channels if c.first_log_ns is not None]
    lasts = [c.last_log_ns for c in channels if c.last_log_ns is not None]
    start = min(firsts) if firsts else 0
    duration = (max(lasts) - start) if lasts else 0
    count = sum(c.count for c in channels)
    return {
        "version": ROSBAG2_METADATA_VERSION,
        "storage_identifier": "mcap",
        "duration": {"nanoseconds": duration},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": count,
        "topics_with_message_count": [
            {
                "topic_metadata": {
                    "name": c.topic,
                    "type": c.type_name,
                    "serialization_format": c.message_encoding,
                    "offered_qos_profiles": c.offered_qos_profiles,
                    "type_description_hash": c.type_hash,
                },
                "message_count": c.count,
            }
            for c in channels
        ],
        "compression_format": "",  # rosbag2's file/message compression; chunk compression is MCAP's own
        "compression_mode": "",
        "relative_file_paths": [file_name],
        "files": [
            {
                "path": file_name,
                "starting_time": {"nanoseconds_since_epoch": start},
                "duration": {"nanoseconds": duration},
                "message_count": count,
            }
        ],
        "custom_data": dict(custom_data or {}),
        "ros_distro": ROS_DISTRO,
    }


def library_string() -> str:
    from mcap.writer import LIBRARY_IDENTIFIER

    return f"hooksim {HOOKSIM_VERSION}; {LIBRARY_IDENTIFIER}"


class BagWriter:
    """Write an MCAP file in rosbag2's layout (see the module docstring). Use it as a context manager: the
    file is finished (metadata record, summary, footer) on leaving the block, also after an exception.

    ``chunk_size`` [bytes] is the uncompressed size at which a chunk is compressed and written;
    :meth:`flush` writes the chunk in progress earlier (the recorder does so every second, so a crash
    loses at most that much).
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        chunk_size: int = DEFAULT_CHUNK_SIZE,
        compression: str = "zstd",
        overwrite: bool = False,
        custom_data: Mapping[str, str] | None = None,
    ) -> None:
        from mcap.writer import CompressionType, Writer

        self.path = Path(path)
        if self.path.exists() and not overwrite:
            raise BagError(f"{self.path} exists already (choose another name, or remove it first)")
        if not self.path.parent.is_dir():
            raise BagError(f"cannot write {self.path}: folder {self.path.parent} does not exist")
        kinds = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}
        if compression not in kinds:
            raise BagError(f"unknown chunk compression {compression!r} (choose from {', '.join(kinds)})")
        try:
            self._sink = _UnbufferedSink(self.path)
        except OSError as exc:
            raise BagError(f"cannot write {self.path}: {exc.strerror}") from None
        self._writer = Writer(self._sink, chunk_size=chunk_size, compression=kinds[compression])
        self._writer.start(profile="ros2", library=library_string())
        self._schema_ids: dict[tuple[str, str, bytes], int] = {}
        self._channel_by_topic: dict[str, int] = {}
        self.channels: dict[int, ChannelInfo] = {}
        self.custom_data = dict(custom_data or {"recorded_by": f"hooksim {HOOKSIM_VERSION}"})
        self._unflushed = 0
        self.finished = False

    # -- schemas and channels ------------------------------------------------------------------------------

    def register_schema(self, name: str, encoding: str, data: bytes) -> int:
        """A schema id for (name, encoding, data); the same triple is registered once."""
        key = (name, encoding, bytes(data))
        if key not in self._schema_ids:
            self._schema_ids[key] = self._writer.register_schema(name=name, encoding=encoding, data=key[2])
        return self._schema_ids[key]

    def register_channel(
        self, topic: str, message_encoding: str, schema_id: int, metadata: Mapping[str, str], type_name: str
    ) -> int:
        channel_id = self._writer.register_channel(
            topic=topic, message_encoding=message_encoding, schema_id=schema_id, metadata=dict(metadata)
        )
        self.channels[channel_id] = ChannelInfo(
            channel_id, topic, type_name, message_encoding, dict(metadata)
        )
        self._channel_by_topic.setdefault(topic, channel_id)
        return channel_id

    def add_topic(
        self,
        topic: str,
        type_name: str,
        definition: str,
        *,
        offered_qos_profiles: Sequence[Mapping[str, Any]] = (),
        type_hash: str | None = None,
    ) -> int:
        """Add a ROS 2 topic (one schema per type, one channel per topic); returns its channel id."""
        if topic in self._channel_by_topic:
            return self._channel_by_topic[topic]
        schema_id = self.register_schema(type_name, "ros2msg", definition.encode("utf-8"))
        metadata = {
            "offered_qos_profiles": qos_profiles_yaml(offered_qos_profiles),
            "topic_type_hash": type_hash or "",
        }
        return self.register_channel(topic, "cdr", schema_id, metadata, type_name)

    def channel_for(self, topic: str) -> int | None:
        return self._channel_by_topic.get(topic)

    # -- data ---------------------------------------------------------------------------------------------

    def write(
        self, channel_id: int, data: bytes, log_time_ns: int, publish_time_ns: int | None = None
    ) -> None:
        """Add one message; ``publish_time_ns`` defaults to the log time."""
        info = self.channels[channel_id]
        self._writer.add_message(
            channel_id=channel_id,
            log_time=log_time_ns,
            data=data,
            publish_time=log_time_ns if publish_time_ns is None else publish_time_ns,
            sequence=info.count & 0xFFFFFFFF,
        )
        info.count_message(log_time_ns, len(data))
        self._unflushed += 1

    def add_metadata(self, name: str, data: Mapping[str, str]) -> None:
        self._writer.add_metadata(name, dict(data))

    def add_attachment(
        self, create_time: int, log_time: int, name: str, media_type: str, data: bytes
    ) -> None:
        self._writer.add_attachment(create_time, log_time, name, media_type, data)

    @property
    def message_count(self) -> int:
        return sum(c.count for c in self.channels.values())

    @property
    def unflushed(self) -> int:
        """Messages added since the last chunk was written."""
        return self._unflushed

    def flush(self) -> None:
        """Compress and write the chunk in progress now (nothing if it holds no message)."""
        if self._unflushed:
            self._writer.flush()
            self._unflushed = 0

    def finish(self) -> None:
        """Write the ``rosbag2`` metadata record, the summary and the footer, and close the file."""
        if self.finished:
            return
        import yaml

        self.finished = True
        try:
            meta = rosbag2_metadata(self.path.name, self.channels.values(), self.custom_data)
            self._writer.flush()  # the last chunk first, so that the metadata record follows every message
            self._writer.add_metadata(
                "rosbag2", {"serialized_metadata": yaml.safe_dump(meta, sort_keys=False, allow_unicode=True)}
            )
            self._writer.finish()
        finally:
            self._sink.close()

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.finish()


# ---------------------------------------------------------------------------------------------------------
# Reading: a linear, tolerant scan, and a reader on top of it
# ---------------------------------------------------------------------------------------------------------


@dataclass
class ScanState:
    """What a linear scan of an MCAP file found besides its messages."""

    path: Path
    size: int
    profile: str = ""
    library: str = ""
    schemas: dict[int, Any] = field(default_factory=dict)  # id -> mcap.records.Schema
    channels: dict[int, Any] = field(default_factory=dict)  # id -> mcap.records.Channel
    metadata: list[Any] = field(default_factory=list)  # mcap.records.Metadata
    attachments: list[Any] = field(default_factory=list)  # mcap.records.Attachment
    statistics: Any = None
    chunks: int = 0
    chunk_compression: set[str] = field(default_factory=set)
    has_header: bool = False  # the Header record (the first record of every MCAP file) was read
    complete: bool = False  # the footer and the closing magic were read
    problem: str = ""  # why the scan stopped early ("" for a complete file)
    corrupt: bool = False  # True: damaged data; False with a problem: the file is cut short
    readable_bytes: int = 0  # [bytes] offset after the last complete record


def _check_magic(path: Path) -> int:
    try:
        size = path.stat().st_size
        with open(path, "rb") as stream:
            head = stream.read(len(MCAP_MAGIC))
    except FileNotFoundError:
        raise BagError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise BagError(f"{path} is a folder, not an MCAP file") from None
    except OSError as exc:
        raise BagError(f"cannot read {path}: {exc.strerror}") from None
    if head != MCAP_MAGIC:
        what = "an empty file" if size == 0 else "no MCAP magic at its start"
        raise BagError(f"{path} is not an MCAP file ({what})")
    return size


def _ends_with_magic(path: Path, size: int) -> bool:
    if size < 2 * len(MCAP_MAGIC):
        return False
    with open(path, "rb") as stream:
        stream.seek(size - len(MCAP_MAGIC))
        return stream.read() == MCAP_MAGIC


def scan(path: str | os.PathLike[str]) -> tuple[ScanState, Iterator[Any]]:
    """Scan an MCAP file record by record, without its summary: (state, messages).

    ``messages`` yields ``mcap.records.Message`` records in file order; ``state`` fills in while it runs
    (schemas and channels are known before the first message that uses them). The scan stops at the end
    of the file, at a record cut short (``state.problem``, ``corrupt=False``) or at damaged data
    (``corrupt=True``), keeping everything before. BagError if the file is not an MCAP file.
    """
    from mcap.data_stream import ReadDataStream
    from mcap.opcode import Opcode
    from mcap.records import (
        Attachment,
        Channel,
        Chunk,
        DataEnd,
        Footer,
        Header,
        Message,
        Metadata,
        Schema,
        Statistics,
    )
    from mcap.stream_reader import breakup_chunk

    path = Path(path)
    size = _check_magic(path)
    state = ScanState(path=path, size=size, readable_bytes=len(MCAP_MAGIC))
    ends_with_magic = _ends_with_magic(path, size)
    in_summary = False

    def stop(problem: str, corrupt: bool) -> None:
        state.problem = problem
        state.corrupt = corrupt

    def messages() -> Iterator[Any]:
        nonlocal in_summary
        with open(path, "rb") as stream:
            stream.seek(len(MCAP_MAGIC))
            offset = len(MCAP_MAGIC)
            while True:
                head = stream.read(_RECORD_HEADER.size)
                if not head:
                    stop(f"the file ends at byte {offset} without a footer: it was cut short", False)
                    return
                if len(head) < _RECORD_HEADER.size:
                    stop(f"the record at byte {offset} is cut short", False)
                    return
                opcode, length = _RECORD_HEADER.unpack(head)
                end = offset + _RECORD_HEADER.size + length
                if opcode != Opcode.HEADER and not state.has_header:
                    stop(f"the first record (byte {offset}, opcode {opcode}) is not a header", True)
                    return
                if opcode == 0 or (end > size and ends_with_magic):
                    stop(f"damaged record at byte {offset} (opcode {opcode}, length {length})", True)
                    return
                if end > size:
                    stop(f"the record at byte {offset} is cut short (the file ends at byte {size})", False)
                    return
                body = stream.read(length)
                body_stream = ReadDataStream(io.BytesIO(body))
                try:
                    if opcode == Opcode.HEADER:
                        header = Header.read(body_stream)
                        state.profile, state.library = header.profile, header.library
                        state.has_header = True
                    elif opcode == Opcode.SCHEMA:
                        schema = Schema.read(body_stream)
                        state.schemas.setdefault(schema.id, schema)
                    elif opcode == Opcode.CHANNEL:
                        channel = Channel.read(body_stream)
                        state.channels.setdefault(channel.id, channel)
                    elif opcode == Opcode.MESSAGE:
                        yield Message.read(body_stream, length)
                    elif opcode == Opcode.CHUNK:
                        chunk = Chunk.read(body_stream)
                        records = breakup_chunk(chunk, validate_crc=True)
                        state.chunks += 1
                        state.chunk_compression.add(chunk.compression or "none")
                        for record in records:
                            if isinstance(record, Schema):
                                state.schemas.setdefault(record.id, record)
                            elif isinstance(record, Channel):
                                state.channels.setdefault(record.id, record)
                            else:
                                yield record
                    elif opcode == Opcode.METADATA and not in_summary:
                        state.metadata.append(Metadata.read(body_stream))
                    elif opcode == Opcode.ATTACHMENT and not in_summary:
                        state.attachments.append(Attachment.read(body_stream))
                    elif opcode == Opcode.DATA_END:
                        DataEnd.read(body_stream)
                        in_summary = True
                    elif opcode == Opcode.STATISTICS:
                        state.statistics = Statistics.read(body_stream)
                    elif opcode == Opcode.FOOTER:
                        Footer.read(body_stream)
                        state.readable_bytes = end
                        tail = stream.read(len(MCAP_MAGIC))
                        if tail == MCAP_MAGIC and end + len(MCAP_MAGIC) == size:
                            state.complete = True
                            state.readable_bytes = size
                        elif MCAP_MAGIC.startswith(tail) and end + len(tail) == size:
                            stop(f"the closing magic after the footer at byte {offset} is cut short", False)
                        else:
                            stop(f"bytes after the footer at byte {offset} are not the closing magic", True)
                        return
                except Exception as exc:  # noqa: BLE001 - any parse failure means damaged data here
                    what = Opcode(opcode).name.lower() if opcode in Opcode._value2member_map_ else opcode
                    stop(f"damaged {what} record at byte {offset}: {exc or type(exc).__name__}", True)
                    return
                offset = end
                if not in_summary:
                    state.readable_bytes = end

    return state, messages()


@dataclass
class BagMessage:
    """One message of a bag, with its channel."""

    channel: ChannelInfo
    log_time_ns: int
    publish_time_ns: int
    data: bytes


class BagFile:
    """An MCAP file opened for reading: its channels (with counts and times), and its messages.

    Opening reads the whole file once (linear scan, checking chunk CRCs). ``strict`` (the default) makes
    damaged data a BagError; a file that was only cut short opens with ``complete=False`` and the messages
    of its complete chunks. BagError for a missing or non-MCAP file.
    """

    def __init__(self, path: str | os.PathLike[str], *, strict: bool = True) -> None:
        self.path = Path(path)
        state, messages = scan(self.path)
        channels: dict[int, ChannelInfo] = {}
        kept: list[Any] | None = []
        for message in messages:
            info = channels.get(message.channel_id)
            if info is None:
                record = state.channels.get(message.channel_id)
                if record is None:
                    continue  # a message without its channel cannot be interpreted
                info = channels[message.channel_id] = _channel_info(record, state.schemas)
            info.count_message(message.log_time, len(message.data))
            if kept is not None:
                kept.append(message)
                if len(kept) > 200_000:
                    kept = None  # large: read again on demand instead of holding everything
        for channel_id, record in state.channels.items():
            channels.setdefault(channel_id, _channel_info(record, state.schemas))
        if not state.has_header:
            raise BagError(f"{self.path} is not a usable MCAP file: {state.problem or 'no header record'}")
        if strict and state.corrupt:
            raise BagError(
                f"{self.path} is corrupt: {state.problem}. 'hooksim bag repair {self.path}' keeps what "
                "comes before the damage."
            )
        self.state = state
        self.channels = dict(sorted(channels.items()))
        self._messages = kept

    @property
    def complete(self) -> bool:
        return self.state.complete

    @property
    def message_count(self) -> int:
        return sum(c.count for c in self.channels.values())

    @property
    def start_ns(self) -> int | None:
        firsts = [c.first_log_ns for c in self.channels.values() if c.first_log_ns is not None]
        return min(firsts) if firsts else None

    @property
    def end_ns(self) -> int | None:
        lasts = [c.last_log_ns for c in self.channels.values() if c.last_log_ns is not None]
        return max(lasts) if lasts else None

    def rosbag2_metadata(self) -> dict[str, Any] | None:
        """The ``rosbag2`` metadata record's ``serialized_metadata``, parsed (None if absent)."""
        import yaml

        for record in self.state.metadata:
            if record.name == "rosbag2" and "serialized_metadata" in record.metadata:
                try:
                    return yaml.safe_load(record.metadata["serialized_metadata"])
                except yaml.YAMLError:
                    return None
        return None

    def topics(self) -> list[str]:
        return [c.topic for c in self.channels.values()]

    def iter_messages(
        self, topics: Iterable[str] | None = None, start_ns: int | None = None
    ) -> Iterator[BagMessage]:
        """Messages in log-time order (file order among equal times), optionally only ``topics`` and only
        from ``start_ns`` on."""
        wanted = None if topics is None else set(topics)
        if self._messages is not None:
            records: Iterable[Any] = self._messages
        else:
            _, records = scan(self.path)
        chosen = [
            m
            for m in records
            if m.channel_id in self.channels
            and (wanted is None or self.channels[m.channel_id].topic in wanted)
            and (start_ns is None or m.log_time >= start_ns)
        ]
        chosen.sort(key=lambda m: m.log_time)  # stable: keeps file order among equal log times
        for m in chosen:
            yield BagMessage(self.channels[m.channel_id], m.log_time, m.publish_time, m.data)


def _channel_info(record: Any, schemas: Mapping[int, Any]) -> ChannelInfo:
    schema = schemas.get(record.schema_id)
    return ChannelInfo(
        id=record.id,
        topic=record.topic,
        type_name=schema.name if schema is not None else "",
        message_encoding=record.message_encoding,
        metadata=dict(record.metadata),
    )


def open_bag(path: str | os.PathLike[str], *, strict: bool = True) -> BagFile:
    return BagFile(path, strict=strict)


# ---------------------------------------------------------------------------------------------------------
# info
# ---------------------------------------------------------------------------------------------------------


def rate_hz(channel: ChannelInfo) -> float | None:
    """Mean message rate [Hz] of a channel: (count - 1) / (last - first); None below two messages."""
    if channel.count < 2 or channel.first_log_ns is None or channel.last_log_ns is None:
        return None
    span = channel.last_log_ns - channel.first_log_ns
    return (channel.count - 1) * NS_PER_S / span if span > 0 else None


def bag_info(path: str | os.PathLike[str]) -> dict[str, Any]:
    """What ``hooksim bag info --json`` prints: file, times [ns, s], counts, and per topic its type,
    count, rate [Hz], QoS and type hash."""
    bag = open_bag(path)
    state = bag.state
    start, end = bag.start_ns, bag.end_ns
    meta = bag.rosbag2_metadata() or {}
    return {
        "path": str(bag.path),
        "size_bytes": state.size,
        "storage_identifier": "mcap",
        "profile": state.profile,
        "library": state.library,
        "ros_distro": meta.get("ros_distro") if isinstance(meta, Mapping) else None,
        "complete": state.complete,
        "problem": state.problem or None,
        "readable_bytes": state.readable_bytes,
        "start_ns": start,
        "end_ns": end,
        "duration_s": (end - start) / NS_PER_S if start is not None and end is not None else 0.0,
        "message_count": bag.message_count,
        "chunk_count": state.chunks,
        "chunk_compression": sorted(state.chunk_compression),
        "schema_count": len(state.schemas),
        "has_rosbag2_metadata": bool(meta),
        "topics": [
            {
                "topic": c.topic,
                "type": c.type_name,
                "serialization_format": c.message_encoding,
                "count": c.count,
                "rate_hz": rate_hz(c),
                "first_ns": c.first_log_ns,
                "last_ns": c.last_log_ns,
                "bytes": c.bytes,
                "type_hash": c.type_hash or None,
                "offered_qos_profiles": c.offered_qos_profiles,
            }
            for c in bag.channels.values()
        ],
    }


def _human_size(n: int) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024  # type: ignore[assignment]
    return str(n)


def _human_time(ns: int | None) -> str:
    if ns is None:
        return "-"
    seconds = f"{ns // NS_PER_S}.{ns % NS_PER_S:09d}"
    if ns < 10 * 365 * 86400 * NS_PER_S:  # before 1980: a simulation clock, not a date
        return f"{seconds} s (sim time)"
    date = _dt.datetime.fromtimestamp(ns / NS_PER_S, tz=_dt.UTC)
    return f"{date:%b %d %Y %H:%M:%S}.{(ns % NS_PER_S) // 1000:06d} UTC ({seconds})"


def format_info(info: Mapping[str, Any]) -> str:
    """``hooksim bag info`` as text, in the shape of ``ros2 bag info``, plus rates."""
    width = 19
    lines = [
        f"{'Files:':{width}}{Path(info['path']).name}",
        f"{'Bag size:':{width}}{_human_size(info['size_bytes'])}",
        f"{'Storage id:':{width}}{info['storage_identifier']}",
        f"{'ROS Distro:':{width}}{info['ros_distro'] or 'unknown'}",
        f"{'Duration:':{width}}{info['duration_s']:.3f}s",
        f"{'Start:':{width}}{_human_time(info['start_ns'])}",
        f"{'End:':{width}}{_human_time(info['end_ns'])}",
        f"{'Messages:':{width}}{info['message_count']}",
        f"{'Chunks:':{width}}{info['chunk_count']} ({', '.join(info['chunk_compression']) or '-'})",
    ]
    topics = info["topics"]
    if not topics:
        lines.append(f"{'Topic information:':{width}}(none)")
    for i, t in enumerate(topics):
        rate = f"{t['rate_hz']:.2f} Hz" if t["rate_hz"] is not None else "-"
        label = "Topic information:" if i == 0 else ""
        lines.append(
            f"{label:{width}}Topic: {t['topic']} | Type: {t['type']} | Count: {t['count']} | "
            f"Rate: {rate} | Serialization Format: {t['serialization_format']}"
        )
    if not info["complete"]:
        lines.append(
            f"WARNING: {info['problem']}; shown is what its complete chunks hold "
            f"({info['readable_bytes']} of {info['size_bytes']} bytes). "
            f"'hooksim bag repair {info['path']}' makes it a complete file."
        )
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------------------
# export
# ---------------------------------------------------------------------------------------------------------


def _cell(value: Any) -> str:
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else str(value).lower()
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, bytes | bytearray):
        return bytes(value).hex()
    return str(value)


def _to_jsonable(value: Any) -> Any:
    if hasattr(value, "__slots__") and not isinstance(value, bytes | str):
        return {name: _to_jsonable(getattr(value, name)) for name in value.__slots__}
    if isinstance(value, list | tuple):
        return [_to_jsonable(v) for v in value]
    if isinstance(value, bytes | bytearray):
        return bytes(value).hex()
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


_INDEX = re.compile(r"\[\d+\]")


def _walk(
    value: Any, prefix: str, out: dict[str, Any], long_arrays: set[str], lengths: dict[str, int]
) -> None:
    """Flatten a decoded message into ``out`` (column -> value). Arrays become ``name[i]`` columns, except
    those in ``long_arrays`` (by pattern, indices as ``[]``), which become one JSON cell."""
    if hasattr(value, "__slots__") and not isinstance(value, bytes | str):
        for name in value.__slots__:
            _walk(getattr(value, name), f"{prefix}.{name}" if prefix else name, out, long_arrays, lengths)
        return
    if isinstance(value, list | tuple):
        pattern = _INDEX.sub("[]", prefix)
        lengths[pattern] = max(lengths.get(pattern, 0), len(value))
        if pattern in long_arrays:
            out[prefix] = json.dumps(_to_jsonable(value), separators=(",", ":"))
            return
        for i, item in enumerate(value):
            _walk(item, f"{prefix}[{i}]", out, long_arrays, lengths)
        return
    out[prefix] = value


def export_csv(
    path: str | os.PathLike[str], topic: str, out: str | os.PathLike[str], *, max_array: int = 64
) -> dict[str, Any]:
    """Write the messages of ``topic`` to CSV, one row per message, decoded with ``mcap_ros2`` from the
    bag's own schema (so the type need not be installed).

    Columns: ``log_time_ns``, ``publish_time_ns``, ``time_s`` (log time since the bag's first message
    [s]), then every field flattened with dots (``pose.position.x``). Arrays are spread over columns
    ``name[i]`` (empty cells where a message has fewer elements); an array longer than ``max_array`` in
    any message becomes one JSON cell instead, and ``uint8[]``/``byte[]`` data one hex cell. Floats are
    written with all their digits.
    """
    from mcap_ros2.decoder import DecoderFactory

    bag = open_bag(path)
    channels = [c for c in bag.channels.values() if c.topic == topic]
    if not channels:
        known = ", ".join(bag.topics()) or "none"
        raise BagError(f"{bag.path} has no topic {topic!r} (topics: {known})")
    channel = channels[0]
    schema = next((s for s in bag.state.schemas.values() if s.name == channel.type_name), None)
    if schema is None or schema.encoding != "ros2msg" or channel.message_encoding != "cdr":
        raise BagError(f"{topic}: only ros2msg schemas with cdr messages can be exported")
    try:
        decode = DecoderFactory().decoder_for("cdr", schema)
    except Exception as exc:  # noqa: BLE001 - mcap_ros2 raises several kinds on a bad schema
        raise BagError(f"{topic}: the schema of {schema.name} in the bag does not parse: {exc}") from None
    assert decode is not None
    start = bag.start_ns or 0

    def decoded() -> Iterator[tuple[BagMessage, Any]]:
        for m in bag.iter_messages([topic]):
            try:
                yield m, decode(m.data)
            except Exception as exc:  # noqa: BLE001
                raise BagError(
                    f"{topic}: message at log time {m.log_time_ns} ns does not decode: {exc}"
                ) from None

    # Pass 1: array lengths; pass 2: the columns; pass 3: the rows.
    lengths: dict[str, int] = {}
    for _, msg in decoded():
        _walk(msg, "", {}, set(), lengths)
    long_arrays = {pattern for pattern, n in lengths.items() if n > max_array}
    columns: dict[str, None] = {}
    for _, msg in decoded():
        row: dict[str, Any] = {}
        _walk(msg, "", row, long_arrays, {})
        columns.update(dict.fromkeys(row))
    out = Path(out)
    try:
        handle = open(out, "w", newline="", encoding="utf-8")  # noqa: SIM115
    except OSError as exc:
        raise BagError(f"cannot write {out}: {exc.strerror}") from None
    rows = 0
    with handle:
        writer = csv.writer(handle)
        writer.writerow(["log_time_ns", "publish_time_ns", "time_s", *columns])
        for m, msg in decoded():
            row = {}
            _walk(msg, "", row, long_arrays, {})
            writer.writerow(
                [m.log_time_ns, m.publish_time_ns, repr((m.log_time_ns - start) / NS_PER_S)]
                + [_cell(row[c]) if c in row else "" for c in columns]
            )
            rows += 1
    return {
        "topic": topic,
        "type": channel.type_name,
        "rows": rows,
        "columns": 3 + len(columns),
        "csv": str(out),
    }


# ---------------------------------------------------------------------------------------------------------
# repair
# ---------------------------------------------------------------------------------------------------------


def repair(
    path: str | os.PathLike[str], out: str | os.PathLike[str] | None = None, *, force: bool = False
) -> dict[str, Any]:
    """Rewrite an MCAP file that was cut short (or damaged) into a complete one: every record before the
    first incomplete or damaged one is kept (schemas, channels, messages in file order, metadata,
    attachments), and a fresh ``rosbag2`` metadata record, summary and footer are written.

    Without ``out`` the file is replaced (through a temporary file in the same folder). A complete file is
    left alone unless ``force``.
    """
    import yaml

    path = Path(path)
    target = Path(out) if out is not None else path
    state, messages = scan(path)
    # The scan fills in state while it runs: read it to the end first.
    records = list(messages)
    if not state.has_header:
        raise BagError(f"{path}: nothing to repair: {state.problem or 'no header record'}")
    if state.complete and not force:
        return {"path": str(path), "repaired": False, "reason": "the file is complete already", "out": None}
    if out is not None and target.exists() and target.resolve() != path.resolve() and not force:
        raise BagError(f"{target} exists already (choose another name, or remove it first)")
    tmp_dir = target.parent if target.parent.is_dir() else None
    if tmp_dir is None:
        raise BagError(f"cannot write {target}: folder {target.parent} does not exist")
    fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=tmp_dir)
    os.close(fd)
    kept = 0
    try:
        custom: dict[str, str] = {}
        for record in state.metadata:
            if record.name == "rosbag2":
                try:
                    old = yaml.safe_load(record.metadata.get("serialized_metadata", "")) or {}
                    custom = {str(k): str(v) for k, v in (old.get("custom_data") or {}).items()}
                except (yaml.YAMLError, AttributeError):
                    pass
        custom["repaired_by"] = f"hooksim {HOOKSIM_VERSION}"
        writer = BagWriter(tmp_name, overwrite=True, custom_data=custom)
        try:
            schema_ids = {
                sid: writer.register_schema(s.name, s.encoding, s.data) for sid, s in state.schemas.items()
            }
            channel_ids: dict[int, int] = {}
            for cid, c in state.channels.items():
                schema = state.schemas.get(c.schema_id)
                channel_ids[cid] = writer.register_channel(
                    c.topic,
                    c.message_encoding,
                    schema_ids.get(c.schema_id, 0),
                    c.metadata,
                    schema.name if schema is not None else "",
                )
            for m in records:
                if m.channel_id in channel_ids:
                    writer.write(channel_ids[m.channel_id], m.data, m.log_time, m.publish_time)
                    kept += 1
            for record in state.metadata:
                if record.name != "rosbag2":
                    writer.add_metadata(record.name, record.metadata)
            for a in state.attachments:
                writer.add_attachment(a.create_time, a.log_time, a.name, a.media_type, a.data)
        finally:
            writer.finish()
        os.replace(tmp_name, target)
    except BaseException:
        if os.path.exists(tmp_name):
            os.unlink(tmp_name)
        raise
    return {
        "path": str(path),
        "repaired": True,
        "reason": state.problem or "rewritten on request",
        "out": str(target),
        "messages": kept,
        "topics": len(state.channels),
        "dropped_bytes": state.size - state.readable_bytes,
    }
