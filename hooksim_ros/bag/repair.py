"""``hooksim bag repair``: complete an MCAP file cut short (its complete chunks are kept), and bring the
schemas an older hooksim wrote into rosbag2's layout."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

from hooksim_core import __version__ as HOOKSIM_VERSION
from hooksim_ros.bag.layout import SCHEMA_ENCODING, BagError
from hooksim_ros.bag.reader import scan
from hooksim_ros.bag.schema import MessageTypeError, rewrite_ros2msg
from hooksim_ros.bag.writer import BagWriter


def repair(
    path: str | os.PathLike[str], out: str | os.PathLike[str] | None = None, *, force: bool = False
) -> dict[str, Any]:
    """Rewrite an MCAP file that was cut short (or damaged) into a complete one: every record before the
    first incomplete or damaged one is kept (schemas, channels, messages in file order, metadata,
    attachments), and a fresh ``rosbag2`` metadata record, summary and footer are written. A ``ros2msg``
    schema in the layout older hooksim versions wrote is rewritten in rosbag2's (from its own definitions,
    :func:`hooksim_ros.bag.schema.rewrite_ros2msg`); the messages are kept byte for byte.

    Without ``out`` the file is replaced (through a temporary file in the same folder). A complete file with
    current schemas is left alone unless ``force``.
    """
    import yaml

    path = Path(path)
    target = Path(out) if out is not None else path
    state, messages = scan(path)
    # The scan fills in state while it runs: read it to the end first.
    records = list(messages)
    if not state.has_header:
        raise BagError(f"{path}: nothing to repair: {state.problem or 'no header record'}")
    schema_data = {sid: _current_schema(s.name, s.encoding, s.data) for sid, s in state.schemas.items()}
    rewritten = sorted(s.name for sid, s in state.schemas.items() if schema_data[sid] != s.data)
    if state.complete and not rewritten and not force:
        return {
            "path": str(path),
            "repaired": False,
            "reason": "the file is complete already and its schemas are in rosbag2's layout",
            "out": None,
        }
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
                sid: writer.register_schema(s.name, s.encoding, schema_data[sid])
                for sid, s in state.schemas.items()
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
    reasons = [state.problem] if state.problem else []
    if rewritten:
        reasons.append(f"{len(rewritten)} schemas in an older hooksim's layout")
    return {
        "path": str(path),
        "repaired": True,
        "reason": "; ".join(reasons) or "rewritten on request",
        "schemas_rewritten": rewritten,
        "out": str(target),
        "messages": kept,
        "topics": len(state.channels),
        "dropped_bytes": state.size - state.readable_bytes,
    }


def _current_schema(name: str, encoding: str, data: bytes) -> bytes:
    """A schema's data in rosbag2's layout: a ros2msg text rewritten if an older hooksim wrote it, anything
    else (another encoding, a text that cannot be read) as it is."""
    if encoding != SCHEMA_ENCODING:
        return data
    try:
        text = rewrite_ros2msg(name, data.decode("utf-8"))
    except (UnicodeDecodeError, MessageTypeError):
        return data
    return data if text is None else text.encode("utf-8")
