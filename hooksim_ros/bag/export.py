"""``hooksim bag export``: one topic's messages as CSV, one row per message, fields flattened."""

from __future__ import annotations

import csv
import json
import math
import os
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from hooksim_ros.bag.layout import MESSAGE_ENCODING, NS_PER_S, SCHEMA_ENCODING, BagError
from hooksim_ros.bag.reader import BagMessage, open_bag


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
    if schema is None or schema.encoding != SCHEMA_ENCODING or channel.message_encoding != MESSAGE_ENCODING:
        raise BagError(f"{topic}: only ros2msg schemas with cdr messages can be exported")
    try:
        decode = DecoderFactory().decoder_for(MESSAGE_ENCODING, schema)
    except Exception as exc:  # mcap_ros2 raises several kinds on a bad schema
        raise BagError(f"{topic}: the schema of {schema.name} in the bag does not parse: {exc}") from None
    assert decode is not None
    start = bag.start_ns or 0

    def decoded() -> Iterator[tuple[BagMessage, Any]]:
        for m in bag.iter_messages([topic]):
            try:
                yield m, decode(m.data)
            except Exception as exc:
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
        handle = open(out, "w", newline="", encoding="utf-8")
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
