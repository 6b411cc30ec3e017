"""``hooksim bag info``: what a bag holds, like ``ros2 bag info``, with rates."""

from __future__ import annotations

import datetime as _dt
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from hooksim_ros.bag.layout import NS_PER_S
from hooksim_ros.bag.reader import open_bag
from hooksim_ros.bag.writer import ChannelInfo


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
