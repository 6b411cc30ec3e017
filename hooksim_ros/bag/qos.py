"""QoS profiles as rosbag2 writes them into a channel's ``offered_qos_profiles`` (YAML,
metadata version 9)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from hooksim_ros.bag.layout import NS_PER_S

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
