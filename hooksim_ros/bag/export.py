"""``hooksim bag export``: one topic's messages as CSV, one row per message, fields flattened."""

from __future__ import annotations

import csv
import json
import math
import os
import re
from pathlib import Path
from typing import Any

from hooksim_ros.bag.layout import NS_PER_S, BagError
from hooksim_ros.bag.reader import decoded_messages, open_bag, topic_channel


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
    bag = open_bag(path)
    channel = topic_channel(bag, topic)
    start = bag.start_ns or 0
    # Pass 1: array lengths; pass 2: the columns; pass 3: the rows.
    lengths: dict[str, int] = {}
    for _, msg in decoded_messages(bag, topic):
        _walk(msg, "", {}, set(), lengths)
    long_arrays = {pattern for pattern, n in lengths.items() if n > max_array}
    columns: dict[str, None] = {}
    for _, msg in decoded_messages(bag, topic):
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
        for m, msg in decoded_messages(bag, topic):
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
