"""A preview of the Foxglove layout ``docs/foxglove/hooksim.json``, drawn with matplotlib from a bag.

The Foxglove app is not needed (nor available offline): this reads the bag with ``mcap_ros2`` and the layout
itself, and draws

* every Plot panel of the layout, in the layout's order, each series evaluated from its own message path
  (field access, ``.@rpy.roll|pitch|yaw`` of a quaternion, ``.@degrees``; a number is a reference line),
  against the log time (the panels' ``receiveTime``; in a demo bag the simulated time);
* the advice over time in the colours of the layout's Indicator panel;
* a top view (world x East, y North) of the 3D panel's markers at the end of the bag: the hull of
  ``scene/hull`` and the crane, rope, load (coloured by the advice), water plane and wave arrow of
  ``scene/markers``, placed with the bag's ``/tf`` and ``/tf_static`` as Foxglove's 3D panel places them.

It is a preview, not a Foxglove screenshot (docs/foxglove.md says so).

    python tools/foxglove_preview.py [BAG] [--layout JSON] [--out PNG]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import PolyCollection
from mcap_ros2.reader import read_ros2_messages

REPO = Path(__file__).resolve().parent.parent
SCENE_TOPICS = ("/scene/hull", "/scene/markers", "/tf", "/tf_static", "/advice")


def panel_order(node: Any) -> list[str]:
    """The panels of a layout tree, first to last."""
    return [node] if isinstance(node, str) else panel_order(node["first"]) + panel_order(node["second"])


def rpy(q: Any) -> dict[str, float]:
    """Roll, pitch, yaw [rad] of a unit quaternion (x, y, z, w), the Z-Y-X decomposition of REP-103."""
    x, y, z, w = q.x, q.y, q.z, q.w
    return {
        "roll": math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
        "pitch": math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x)))),
        "yaw": math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)),
    }


def evaluate(message: Any, fields: list[str]) -> float:
    """A message path's value after its topic (``pose.orientation.@rpy.roll.@degrees``)."""
    value: Any = message
    for part in fields:
        if part == "@rpy":
            value = rpy(value)
        elif part == "@degrees":
            value = math.degrees(value)
        elif isinstance(value, dict):
            value = value[part]
        else:
            value = getattr(value, part)
    return float(value)


def read(bag: Path, topics: set[str]) -> dict[str, list[tuple[float, Any]]]:
    """topic -> [(log time [s], message)] of the bag."""
    out: dict[str, list[tuple[float, Any]]] = defaultdict(list)
    for m in read_ros2_messages(str(bag), topics=sorted(topics)):
        out[m.channel.topic].append((m.log_time_ns * 1e-9, m.ros_msg))
    return out


def rotate(q: Any, v: np.ndarray) -> np.ndarray:
    """v (shape (..., 3)) rotated by the unit quaternion q (parent <- child)."""
    u = np.array([q.x, q.y, q.z])
    t = 2.0 * np.cross(u, v)
    return v + q.w * t + np.cross(u, t)


def transforms_at(messages: dict[str, list[tuple[float, Any]]], t_s: float) -> dict[str, tuple[str, Any]]:
    """child frame -> (parent, transform) from the last /tf_static and the /tf up to ``t_s``."""
    frames: dict[str, tuple[str, Any]] = {}
    for topic in ("/tf_static", "/tf"):
        for stamp, msg in messages.get(topic, []):
            if stamp <= t_s or topic == "/tf_static":
                for tf in msg.transforms:
                    frames[tf.child_frame_id] = (tf.header.frame_id, tf.transform)
    return frames


def to_world(frames: dict[str, tuple[str, Any]], frame: str, points: np.ndarray) -> np.ndarray:
    """Points [m] of ``frame`` in ``world``, up the tf tree."""
    while frame != "world":
        parent, tf = frames[frame]
        t = tf.translation
        points = rotate(tf.rotation, points) + np.array([t.x, t.y, t.z])
        frame = parent
    return points


def marker_points(marker: Any) -> np.ndarray:
    if marker.points:
        return np.array([[p.x, p.y, p.z] for p in marker.points])
    p = marker.pose.position
    return np.array([[p.x, p.y, p.z]])


def top_view(ax: Any, messages: dict[str, list[tuple[float, Any]]]) -> None:
    end_s = max(stamp for series in messages.values() for stamp, _ in series)
    frames = transforms_at(messages, end_s)
    markers = [m for _, array in messages.get("/scene/hull", [])[-1:] for m in array.markers]
    markers += [m for _, array in messages.get("/scene/markers", [])[-1:] for m in array.markers]
    for m in markers:
        colour = (m.color.r, m.color.g, m.color.b, m.color.a)
        points = to_world(frames, m.header.frame_id, marker_points(m))
        if m.ns == "water":
            half = 0.5 * m.scale.x
            ((cx, cy, _),) = points
            ax.add_patch(plt.Rectangle((cx - half, cy - half), 2 * half, 2 * half, color=colour, zorder=0))
        elif m.ns == "hull":
            tri = points[:, :2].reshape(-1, 3, 2)
            ax.add_collection(PolyCollection(tri, facecolors=[colour], edgecolors="none", zorder=1))
        elif m.ns in ("crane", "rope"):
            ax.plot(points[:, 0], points[:, 1], color=colour[:3], lw=3 if m.ns == "crane" else 1, zorder=3)
        elif m.ns == "load":
            ((x, y, _),) = points
            side = m.scale.x
            ax.add_patch(plt.Rectangle((x - side / 2, y - side / 2), side, side, color=colour, zorder=4))
        elif m.ns == "waves":
            (tx, ty, _), (hx, hy, _) = points
            ax.annotate("", (hx, hy), (tx, ty), arrowprops={"color": colour[:3], "width": 3, "headwidth": 10})
        elif m.ns in ("waves_text", "advice"):
            ((x, y, _),) = points
            ax.text(x, y + 8, m.text, ha="center", fontsize=8, color="black", zorder=5)
    ax.set_aspect("equal")
    ax.set_xlim(-130, 130)
    ax.set_ylim(-130, 130)
    ax.set_xlabel("world x (East) [m]")
    ax.set_ylabel("world y (North) [m]")
    ax.set_title(f"3D panel, seen from above, at {end_s - start_of(messages):.0f} s", fontsize=9)


def start_of(messages: dict[str, list[tuple[float, Any]]]) -> float:
    return min(series[0][0] for series in messages.values() if series)


def advice_strip(ax: Any, messages: dict[str, list[tuple[float, Any]]], indicator: dict[str, Any]) -> None:
    """The Indicator panel's colour over time."""
    rules = {int(r["rawValue"]): (r["color"], r["label"]) for r in indicator["rules"]}
    fallback = (indicator["fallbackColor"], indicator["fallbackLabel"])
    fields = indicator["path"].split(".")[1:]
    series = messages.get(indicator["path"].split(".")[0], [])
    t0 = start_of(messages)
    end = max(s for ser in messages.values() for s, _ in ser) - t0
    for i, (stamp, msg) in enumerate(series):
        colour, _ = rules.get(int(evaluate(msg, fields)), fallback)
        nxt = series[i + 1][0] - t0 if i + 1 < len(series) else end
        ax.axvspan((stamp - t0) / 60, nxt / 60, color=colour, lw=0)
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c, _ in [*rules.values(), fallback]]
    ax.legend(
        handles, [label for _, label in [*rules.values(), fallback]], loc="upper left", fontsize=7, ncol=3
    )
    ax.set_yticks([])
    ax.set_xlim(0, end / 60)
    ax.set_title(f"advice ({indicator['path']})", fontsize=9)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "bag",
        nargs="?",
        default=str(REPO / "bags" / "demo.mcap"),
        help="an MCAP bag (default: bags/demo.mcap)",
    )
    parser.add_argument(
        "--layout", default=str(REPO / "docs" / "foxglove" / "hooksim.json"), help="the Foxglove layout"
    )
    parser.add_argument("--out", default=str(REPO / "docs" / "foxglove" / "preview.png"), help="the PNG")
    args = parser.parse_args(argv)
    bag = Path(args.bag)
    layout = json.loads(Path(args.layout).read_text(encoding="utf-8"))
    config = layout["configById"]
    panels = panel_order(layout["layout"])
    plots = [p for p in panels if p.startswith("Plot!")]
    indicator = next(config[p] for p in panels if p.startswith("Indicator!"))
    topics = set(SCENE_TOPICS) | {indicator["path"].split(".")[0]}
    topics |= {
        s["value"].split(".")[0] for p in plots for s in config[p]["paths"] if s["value"].startswith("/")
    }
    messages = read(bag, topics)
    missing = sorted(t for t in topics if t not in messages)
    if missing:
        print(f"foxglove_preview: error: {bag} has no messages on {', '.join(missing)}", file=sys.stderr)
        return 2
    t0 = start_of(messages)

    fig = plt.figure(figsize=(13, 9.5), dpi=72)
    grid = fig.add_gridspec(len(plots), 2, width_ratios=[1.1, 1.0], hspace=0.6, wspace=0.2)
    top_view(fig.add_subplot(grid[: len(plots) - 1, 0]), messages)
    advice_strip(fig.add_subplot(grid[len(plots) - 1, 0]), messages, indicator)
    for row, panel in enumerate(plots):
        ax = fig.add_subplot(grid[row, 1])
        for series in config[panel]["paths"]:
            value = series["value"]
            if not value.startswith("/"):  # a reference line
                ax.axhline(float(value), color=series.get("color"), ls="--", lw=1, label=series["label"])
                continue
            topic, *fields = value.split(".")
            stamps, values = zip(*[(s - t0, evaluate(m, fields)) for s, m in messages[topic]], strict=True)
            ax.plot(np.array(stamps) / 60, values, color=series.get("color"), lw=0.8, label=series["label"])
        ax.set_title(config[panel].get("foxglovePanelTitle", panel), fontsize=9)
        ax.legend(fontsize=7, loc="upper left", ncol=4)
        ax.tick_params(labelsize=7)
        ax.yaxis.get_offset_text().set_fontsize(7)
    ax.set_xlabel("log time [min]")
    fig.suptitle(
        f"Preview of docs/foxglove/hooksim.json drawn by tools/foxglove_preview.py from {bag.name} "
        "(matplotlib, not a Foxglove screenshot)",
        fontsize=10,
    )
    fig.savefig(args.out)
    print(f"wrote {args.out} ({Path(args.out).stat().st_size / 1000:.0f} kB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
