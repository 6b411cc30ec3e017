"""The Foxglove layout docs/foxglove/hooksim.json against a recorded bag: valid JSON in the layout format
(configById, layout tree, no panel missing or left over), and every topic and message path it names exists
in the bag with a field of the right kind, by the bag's own ros2msg schema text parsed here (not with our
code), so the layout cannot drift from the messages.  The plot's static moment lines are the case-study
lift's weight times its lever, from the lift file.

The bag: bags/demo.mcap when it has every topic the layout names, otherwise a short demo recorded here."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import tomllib
from pathlib import Path
from typing import Any

import pytest
from mcap.reader import make_reader
from ros_helpers import REPO_ROOT, child_env

LAYOUT = REPO_ROOT / "docs" / "foxglove" / "hooksim.json"
DEMO_BAG = REPO_ROOT / "bags" / "demo.mcap"
LIFT = tomllib.loads(
    (REPO_ROOT / "hooksim_core" / "data" / "case_study_lift.toml").read_text(encoding="utf-8")
)
NUMERIC = {"bool", "byte", "char", "float32", "float64"} | {
    f"{s}int{n}" for s in ("", "u") for n in (8, 16, 32, 64)
}
SCALAR_FUNCTIONS = {"@degrees", "@radians", "@abs", "@negative", "@sqrt"}
RPY = {"roll", "pitch", "yaw"}


def layout() -> dict[str, Any]:
    return json.loads(LAYOUT.read_text(encoding="utf-8"))


def panel_ids(node: Any) -> list[str]:
    """The panels of a layout tree (a panel id, or a split with first and second)."""
    if isinstance(node, str):
        return [node]
    assert set(node) >= {"direction", "first", "second"}, node
    assert node["direction"] in ("row", "column"), node
    return panel_ids(node["first"]) + panel_ids(node["second"])


# -- the bag's schemas, parsed --------------------------------------------------------------------------


def parse_ros2msg(name: str, text: str) -> dict[str, dict[str, str]]:
    """Concatenated ros2msg text -> {full type name: {field: field type}}; field types resolved to full
    names (``Pose`` in geometry_msgs -> ``geometry_msgs/Pose``), arrays keep their ``[...]``."""
    types: dict[str, dict[str, str]] = {}
    blocks = re.split(r"\n=+\nMSG: (\S+)\n", "\n" + text)
    names = [name] + blocks[1::2]
    for type_name, body in zip(names, blocks[0::2], strict=True):
        package = type_name.split("/")[0]
        fields: dict[str, str] = {}
        for line in body.splitlines():
            line = line.split("#")[0].strip()
            if not line or "=" in line.split()[1] or (len(line.split()) > 2 and line.split()[2] == "="):
                continue  # blank, comment or constant
            field_type, field_name = line.split()[:2]
            base = re.sub(r"\[.*\]$", "", field_type)
            suffix = field_type[len(base) :]
            if base not in NUMERIC and base != "string" and "/" not in base:
                base = f"{package}/{base}"
            fields[field_name] = base + suffix
        types[type_name.replace("/msg/", "/")] = fields
    return types


def bag_topics(path: Path) -> dict[str, tuple[str, dict[str, dict[str, str]]]]:
    """topic -> (type, its parsed schema) of a bag."""
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None
    out = {}
    for channel in summary.channels.values():
        schema = summary.schemas[channel.schema_id]
        assert schema.encoding == "ros2msg", channel.topic
        out[channel.topic] = (schema.name, parse_ros2msg(schema.name, schema.data.decode()))
    return out


def named_topics() -> set[str]:
    """Every topic the layout names (in a message path, a topic setting or the 3D panel's topics)."""
    topics: set[str] = set()
    for panel, config in layout()["configById"].items():
        kind = panel.split("!")[0]
        if kind == "Plot":
            topics |= {p["value"].split(".")[0] for p in config["paths"] if p["value"].startswith("/")}
        elif kind == "Indicator":
            topics.add(config["path"].split(".")[0])
        elif kind == "RawMessages":
            topics.add(config["topicPath"].split(".")[0])
        elif kind == "DiagnosticSummary":
            topics.add(config["topicToRender"])
        elif kind == "3D":
            topics |= set(config["topics"])
    return topics


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[str, dict[str, dict[str, str]]]]:
    topics = bag_topics(DEMO_BAG)
    if named_topics() <= set(topics):
        return topics
    bag = tmp_path_factory.mktemp("layout") / "demo.mcap"
    run = subprocess.run(
        [sys.executable, "-m", "hooksim_core.cli", "demo", "--duration", "120", "--record", str(bag)],
        capture_output=True,
        text=True,
        timeout=180,
        env=child_env(),
    )
    assert run.returncode == 0, run.stdout + run.stderr
    return bag_topics(bag)


def path_kind(path: str, topics: dict[str, tuple[str, dict[str, dict[str, str]]]]) -> str:
    """What a message path leads to: a numeric type, "string", a message type; fails on a missing
    topic or field.  Functions: @rpy on a quaternion (then roll, pitch or yaw), scalar ones on numbers."""
    topic, *parts = path.split(".")
    assert topic in topics, f"{path}: no topic {topic} in the bag"
    current, types = topics[topic][0].replace("/msg/", "/"), topics[topic][1]
    parts_iter = iter(parts)
    for part in parts_iter:
        if part == "@rpy":
            assert set(types[current]) == {"x", "y", "z", "w"}, f"{path}: @rpy of a {current}"
            assert next(parts_iter) in RPY, path
            current = "float64"
        elif part in SCALAR_FUNCTIONS:
            assert current in NUMERIC, f"{path}: {part} of a {current}"
        else:
            assert current in types, f"{path}: {current} has no fields"
            assert part in types[current], f"{path}: {current} has no field {part!r}"
            current = types[current][part]
    return current


# -- the tests ------------------------------------------------------------------------------------------


def test_layout_is_a_foxglove_layout() -> None:
    data = layout()
    assert set(data) >= {"configById", "globalVariables", "userNodes", "layout"}
    panels = panel_ids(data["layout"])
    assert sorted(panels) == sorted(data["configById"]), "a panel in the tree without a config, or left over"
    assert len(panels) == len(set(panels))
    assert all(re.fullmatch(r"[A-Za-z0-9]+![A-Za-z0-9_-]+", p) for p in panels)
    kinds = {p.split("!")[0] for p in panels}
    assert kinds >= {"3D", "Plot", "Indicator", "RawMessages", "DiagnosticSummary"}
    scene = next(c for p, c in data["configById"].items() if p.startswith("3D!"))
    assert scene["followTf"] == "world"


def test_every_topic_and_path_exists_in_a_recorded_bag(recorded: dict[str, Any]) -> None:
    for panel, config in layout()["configById"].items():
        kind = panel.split("!")[0]
        if kind == "Plot":
            for series in config["paths"]:
                value = series["value"]
                if re.fullmatch(r"-?[0-9.]+(e-?\d+)?", value):
                    continue  # a reference line
                assert path_kind(value, recorded) in NUMERIC, f"{panel}: {value} is not a number"
        elif kind == "Indicator":
            assert path_kind(config["path"], recorded) in NUMERIC, panel
        elif kind == "RawMessages":
            path_kind(config["topicPath"], recorded)
        elif kind == "DiagnosticSummary":
            assert recorded[config["topicToRender"]][0] == "diagnostic_msgs/msg/DiagnosticArray"
        elif kind == "3D":
            for topic in config["topics"]:
                assert recorded[topic][0] == "visualization_msgs/msg/MarkerArray", topic
    assert recorded["/tf"][0] == "tf2_msgs/msg/TFMessage"  # the 3D panel's frames


def test_the_static_moment_lines_are_the_case_study_lift_at_rest() -> None:
    """The rope pulls the tip down with the load's weight: M = (tip - foundation) x (0, 0, -m g)."""
    (rx, ry, _), weight = (
        [t - f for t, f in zip(LIFT["crane_tip_ship_m"], LIFT["crane_foundation_ship_m"], strict=True)],
        LIFT["load_mass_t"] * 1000.0 * 9.80665,
    )
    plot = layout()["configById"]["Plot!moment"]
    constants = [float(p["value"]) for p in plot["paths"] if not p["value"].startswith("/")]
    assert constants == pytest.approx([-ry * weight, rx * weight], abs=1.0)
