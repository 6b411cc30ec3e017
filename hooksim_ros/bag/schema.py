"""Message type definitions for MCAP schemas: ``ros2msg`` text in rosbag2's layout, type hashes, classes.

No rclpy import here (the message classes are imported only by :func:`import_message_class`).

The wheels set no ``AMENT_PREFIX_PATH``, so ``ament_index_python`` cannot find packages; the interface
definitions are installed as ``<prefix>/share/<pkg>/msg/<Type>.msg`` (and ``<Type>.json`` with the type
description and its RIHS01 hash) under the venv prefix ``sys.prefix``. Prefixes in ``AMENT_PREFIX_PATH``
are searched after it when the variable is set.

Schema layout: byte for byte what rosbag2 Jazzy writes (``rosbag2_cpp``'s LocalMessageDefinitionSource), and
what ``mcap_ros2``, ``rosbags`` and Foxglove (``@foxglove/rosmsg``) read. The type's own ``.msg`` file as it
is installed; then, walking depth first, for each message type a definition uses (field types in sorted
order, named as written in the field: ``std_msgs/Header``, a same-package ``Pose`` as ``geometry_msgs/Pose``;
each name once in the whole text) a newline, a line of 80 ``=``, a line ``MSG: <name>`` and that type's
``.msg`` file, then its own dependencies. docs/mcap.md has the rule and a worked example.
"""

from __future__ import annotations

import functools
import importlib
import json
import os
import re
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from hooksim_core.errors import HooksimError

# The types rosbag2 does not look up as messages. rosbag2's own list lacks ``wstring`` (a wstring field
# makes it fall back to the IDL text); here it is primitive, so such a type still gets a .msg schema.
PRIMITIVE_TYPES = frozenset(
    {
        "bool",
        "byte",
        "char",
        "float32",
        "float64",
        "int8",
        "uint8",
        "int16",
        "uint16",
        "int32",
        "uint32",
        "int64",
        "uint64",
        "string",
        "wstring",
    }
)
ROS2MSG_DELIMITER = "=" * 80

_TYPE_NAME = re.compile(r"^([A-Za-z][A-Za-z0-9_]*)/(?:(msg)/)?([A-Za-z][A-Za-z0-9_]*)$")
# rosbag2's pattern for the type of a field, matched over the whole text: a word at the start of a line (after
# any white space, blank lines included), an optional array suffix, then white space. Comment lines start
# with "#" and never match; a bounded string ("string<=8") does not match either (and is primitive).
_MSG_FIELD_TYPE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+", re.ASCII)
# The line that starts a dependency's section, in rosbag2's layout and in the one older hooksim wrote.
_SECTION_START = re.compile(r"^={80}\nMSG: (\S+)\n", re.MULTILINE)
# rosbag2's ROSBAG2_CPP_LOCAL_MESSAGE_DEFINITION_SOURCE_MAX_RECURSION_DEPTH.
_MAX_DEPTH = 50


class MessageTypeError(HooksimError):
    """A message type name is malformed, or its definition or Python class is not installed."""


def share_dirs() -> list[Path]:
    """The ``share`` folders searched for interface definitions: the venv's, then AMENT_PREFIX_PATH's."""
    dirs = [Path(sys.prefix) / "share"]
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        if prefix and (Path(prefix) / "share") not in dirs:
            dirs.append(Path(prefix) / "share")
    return dirs


def normalize_type_name(type_name: str) -> str:
    """``pkg/Type`` or ``pkg/msg/Type`` -> ``pkg/msg/Type``; MessageTypeError for anything else."""
    match = _TYPE_NAME.match(type_name.strip())
    if match is None:
        raise MessageTypeError(f"not a message type name: {type_name!r} (expected pkg/msg/Type)")
    return f"{match.group(1)}/msg/{match.group(3)}"


def _split(type_name: str) -> tuple[str, str]:
    pkg, _, name = normalize_type_name(type_name).split("/")
    return pkg, name


def find_interface_file(type_name: str, suffix: str = ".msg") -> Path | None:
    """The installed ``share/<pkg>/msg/<Type><suffix>`` of a message type, or None."""
    pkg, name = _split(type_name)
    for share in share_dirs():
        path = share / pkg / "msg" / f"{name}{suffix}"
        if path.is_file():
            return path
    return None


def _read_msg(type_name: str) -> str:
    """The installed .msg file of a type, as it is (rosbag2 adds and removes nothing, not even a newline)."""
    path = find_interface_file(type_name)
    if path is None:
        searched = ", ".join(str(d) for d in share_dirs())
        raise MessageTypeError(f"no .msg definition installed for {type_name} (searched {searched})")
    return path.read_bytes().decode("utf-8")


def field_types(msg_text: str, package: str) -> list[str]:
    """The message types used by the fields of a ``.msg`` text as rosbag2 names them: as written
    (``std_msgs/Header``, ``builtin_interfaces/msg/Time``), a type without a package (``Foo``) prefixed with
    ``package`` (``package/Foo``); each once, sorted (rosbag2 keeps them in a ``std::set``)."""
    found = set()
    for match in _MSG_FIELD_TYPE.finditer(msg_text):
        name = match.group(1)
        if name not in PRIMITIVE_TYPES:
            found.add(name if "/" in name else f"{package}/{name}")
    return sorted(found)


def _walk(root: str, msg_text_of: Callable[[str], str]) -> list[tuple[str, str]]:
    """``[(name, .msg text)]``: the root (``pkg/msg/Type``), then every dependency in rosbag2's order.

    ``msg_text_of(pkg/msg/Type)`` gives a type's .msg text. Depth first, each name as written once.
    """
    sections: list[tuple[str, str]] = []
    seen: set[str] = set()

    def visit(name: str, depth: int) -> None:
        if depth > _MAX_DEPTH:
            raise MessageTypeError(f"definition of {root} nests deeper than {_MAX_DEPTH} levels")
        text = msg_text_of(normalize_type_name(name))
        sections.append((name, text))
        for dep in field_types(text, name.split("/")[0]):
            if dep not in seen:
                seen.add(dep)
                visit(dep, depth + 1)

    visit(root, 1)
    return sections


def dependencies(type_name: str) -> list[str]:
    """The names of the ``MSG:`` sections of ``type_name``'s schema, in order (see the module docstring)."""
    return [name for name, _ in _walk(normalize_type_name(type_name), _read_msg)[1:]]


def _assemble(root: str, msg_text_of: Callable[[str], str]) -> str:
    """The concatenated ros2msg text of ``root`` from the .msg texts ``msg_text_of`` gives."""
    own, *deps = _walk(root, msg_text_of)
    return own[1] + "".join(f"\n{ROS2MSG_DELIMITER}\nMSG: {name}\n{text}" for name, text in deps)


@functools.cache
def ros2msg_definition(type_name: str) -> str:
    """The complete ``ros2msg`` schema text of ``type_name`` as rosbag2 Jazzy writes it (module docstring).

    MessageTypeError if the type's .msg file, or one of its dependencies', is not installed.
    """
    return _assemble(normalize_type_name(type_name), _read_msg)


def _sections(text: str, rosbag2_layout: bool) -> dict[str, str]:
    """The .msg texts in a ros2msg schema text, by ``pkg/msg/Type`` (the root's under ``""``).

    In rosbag2's layout each section before a delimiter ends with the newline written before the delimiter;
    in older hooksim's it does not.
    """
    parts = _SECTION_START.split(text)
    names = [""] + parts[1::2]
    texts = parts[0::2]
    if rosbag2_layout:
        if not all(t.endswith("\n") for t in texts[:-1]):
            return {}
        texts = [t[:-1] for t in texts[:-1]] + texts[-1:]
    found: dict[str, str] = {}
    for name, body in zip(names, texts, strict=True):
        try:
            found.setdefault(normalize_type_name(name) if name else "", body)
        except MessageTypeError:
            return {}
    return found


def rewrite_ros2msg(type_name: str, text: str) -> str | None:
    """A ``ros2msg`` schema text in rosbag2's layout, rebuilt from the definitions ``text`` holds (so the
    type need not be installed); ``text`` itself when it is in that layout already; None when it cannot be
    read (a section missing, or not a ros2msg text). Reads the layout older hooksim versions wrote
    (``MSG: pkg/msg/Type``, no newline before a delimiter, dependencies in field order).
    """
    root = normalize_type_name(type_name)
    for rosbag2_layout in (True, False):
        found = _sections(text, rosbag2_layout)
        if "" not in found:
            continue
        found[root] = found.pop("")

        def lookup(name: str, found: dict[str, str] = found) -> str:
            if name not in found:
                raise MessageTypeError(f"{name} is not in the schema")
            return found[name]

        try:
            rebuilt = _assemble(root, lookup)
        except MessageTypeError:
            continue
        if rebuilt == text or not rosbag2_layout:
            return rebuilt
    return None


def _field_lines(text: str) -> list[str]:
    """The definition lines of a ros2msg text without comments, blank lines and spacing differences."""
    lines = (" ".join(line.split("#", 1)[0].split()) for line in text.splitlines())
    return [line for line in lines if line]


def same_fields(recorded: str, installed: str) -> bool:
    """True when two ros2msg schema texts define the same fields, constants and dependencies (comments and
    spacing aside, both in the same layout: :func:`rewrite_ros2msg`): messages recorded with ``recorded``
    then decode with the ``installed`` type as they are."""
    return _field_lines(recorded) == _field_lines(installed)


@functools.cache
def installed_type_hash(type_name: str) -> str | None:
    """The RIHS01 type hash (``RIHS01_<64 hex>``) from the installed ``<Type>.json``, or None.

    rosidl writes the JSON type description next to the .msg file; its ``type_hashes`` list starts with
    the type itself. (The generated Python classes do not expose the hash.)
    """
    root = normalize_type_name(type_name)
    path = find_interface_file(root, ".json")
    if path is None:
        return None
    try:
        hashes = json.loads(path.read_text(encoding="utf-8")).get("type_hashes", [])
    except (OSError, ValueError):
        return None
    for entry in hashes:
        if entry.get("type_name") == root and str(entry.get("hash_string", "")).startswith("RIHS"):
            return str(entry["hash_string"])
    return None


def import_message_class(type_name: str) -> Any:
    """The generated Python class of ``pkg/msg/Type``; MessageTypeError if it is not installed."""
    pkg, name = _split(type_name)
    try:
        module = importlib.import_module(f"{pkg}.msg")
        return getattr(module, name)
    except (ImportError, AttributeError) as exc:
        raise MessageTypeError(f"message type {pkg}/msg/{name} is not installed ({exc})") from None


def header_is_first_field(msg_class: Any) -> bool:
    """True if the first field of the message class is a ``std_msgs/Header`` (so the CDR bytes start with
    its stamp: int32 sec, uint32 nanosec right after the 4-byte encapsulation header)."""
    fields = list(msg_class.get_fields_and_field_types().values())
    return bool(fields) and fields[0] in ("std_msgs/Header", "std_msgs/msg/Header")
