"""``hooksim bag repair``: complete an MCAP file cut short (its complete chunks are kept)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

from hooksim_core import __version__ as HOOKSIM_VERSION
from hooksim_ros.bag.layout import BagError
from hooksim_ros.bag.reader import scan
from hooksim_ros.bag.writer import BagWriter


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
