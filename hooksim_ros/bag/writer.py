"""Writing an MCAP bag in rosbag2's layout (:mod:`hooksim_ros.bag.layout`), crash-safe chunk by chunk."""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hooksim_core import __version__ as HOOKSIM_VERSION
from hooksim_ros.bag.layout import (
    DEFAULT_CHUNK_SIZE,
    MESSAGE_ENCODING,
    ROS_DISTRO,
    ROSBAG2_METADATA_VERSION,
    SCHEMA_ENCODING,
    BagError,
)
from hooksim_ros.bag.qos import parse_qos_profiles, qos_profiles_yaml


class _UnbufferedSink:
    """A write-only file without a user-space buffer, for ``mcap.writer.Writer``.

    The Writer wraps a ``RawIOBase`` in a ``BufferedWriter``; this class is not one, so each ``write`` (a
    whole chunk, its message indexes, a metadata record, the summary) goes straight to the kernel, where it
    survives the process being killed.
    """

    def __init__(self, path: Path) -> None:
        self._file = open(path, "wb", buffering=0)  # closed by close()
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


def check_new_bag_path(path: str | os.PathLike[str], overwrite: bool = False) -> None:
    """BagError unless a new bag can be written at ``path``: it must not exist (unless ``overwrite``) and its
    folder must."""
    path = Path(path)
    if path.exists() and not overwrite:
        raise BagError(f"{path} exists already (choose another name, or remove it first)")
    if not path.parent.is_dir():
        raise BagError(f"cannot write {path}: folder {path.parent} does not exist")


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
        check_new_bag_path(self.path, overwrite)
        kinds = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4, "none": CompressionType.NONE}
        if compression not in kinds:
            raise BagError(f"unknown chunk compression {compression!r} (choose from {', '.join(kinds)})")
        try:
            self._sink = _UnbufferedSink(self.path)
        except OSError as exc:
            raise BagError(f"cannot write {self.path}: {exc.strerror}") from None
        # The Writer only writes, tells and flushes: any file-like sink does, but its hint names file types.
        self._writer = Writer(
            self._sink,  # type: ignore[arg-type]
            chunk_size=chunk_size,
            compression=kinds[compression],
        )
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
        schema_id = self.register_schema(type_name, SCHEMA_ENCODING, definition.encode("utf-8"))
        metadata = {
            "offered_qos_profiles": qos_profiles_yaml(offered_qos_profiles),
            "topic_type_hash": type_hash or "",
        }
        return self.register_channel(topic, MESSAGE_ENCODING, schema_id, metadata, type_name)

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
