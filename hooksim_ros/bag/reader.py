"""Reading an MCAP bag: a linear, tolerant scan (a file cut short is read up to its last complete record),
and a reader on top of it."""

from __future__ import annotations

import io
import os
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hooksim_ros.bag.layout import MCAP_MAGIC, RECORD_HEADER, BagError
from hooksim_ros.bag.writer import ChannelInfo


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
                head = stream.read(RECORD_HEADER.size)
                if not head:
                    stop(f"the file ends at byte {offset} without a footer: it was cut short", False)
                    return
                if len(head) < RECORD_HEADER.size:
                    stop(f"the record at byte {offset} is cut short", False)
                    return
                opcode, length = RECORD_HEADER.unpack(head)
                end = offset + RECORD_HEADER.size + length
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
                except Exception as exc:  # any parse failure means damaged data here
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


def topic_channel(bag: BagFile, topic: str) -> ChannelInfo:
    """The (first) channel of ``topic``; BagError naming the topics the bag has if there is none."""
    channel = next((c for c in bag.channels.values() if c.topic == topic), None)
    if channel is None:
        known = ", ".join(bag.topics()) or "none"
        raise BagError(f"{bag.path} has no topic {topic!r} (topics: {known})")
    return channel


def decoded_messages(bag: BagFile, topic: str) -> Iterator[tuple[BagMessage, Any]]:
    """The messages of ``topic`` in log-time order with their decoded values, decoded with ``mcap_ros2``
    from the bag's own schema (the type need not be installed; an older definition in an old bag still
    reads).  BagError, raised before the first message, if the bag has no such topic (the message names
    the topics it has) or its schema is not ros2msg/cdr or does not parse; on a message that does not
    decode, while iterating."""
    from mcap_ros2.decoder import DecoderFactory

    from hooksim_ros.bag.layout import MESSAGE_ENCODING, SCHEMA_ENCODING

    channel = topic_channel(bag, topic)
    schema = next((s for s in bag.state.schemas.values() if s.name == channel.type_name), None)
    if schema is None or schema.encoding != SCHEMA_ENCODING or channel.message_encoding != MESSAGE_ENCODING:
        raise BagError(f"{topic}: only ros2msg schemas with cdr messages can be decoded")
    try:
        decode = DecoderFactory().decoder_for(MESSAGE_ENCODING, schema)
    except Exception as exc:  # mcap_ros2 raises several kinds on a bad schema
        raise BagError(f"{topic}: the schema of {schema.name} in the bag does not parse: {exc}") from None
    assert decode is not None

    def messages() -> Iterator[tuple[BagMessage, Any]]:
        for m in bag.iter_messages([topic]):
            try:
                yield m, decode(m.data)
            except Exception as exc:
                raise BagError(
                    f"{topic}: message at log time {m.log_time_ns} ns does not decode: {exc}"
                ) from None

    return messages()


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
