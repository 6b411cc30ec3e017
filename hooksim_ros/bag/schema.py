"""Message type definitions for MCAP schemas: ``ros2msg`` text in rosbag2's layout, type hashes, classes.

No rclpy import here (the message classes are imported only by :func:`import_message_class`).

The wheels set no ``AMENT_PREFIX_PATH``, so ``ament_index_python`` cannot find packages; the interface
definitions are installed as ``<prefix>/share/<pkg>/msg/<Type>.msg`` (and ``<Type>.json`` with the type
description and its RIHS01 hash) under the venv prefix ``sys.prefix``. Prefixes in ``AMENT_PREFIX_PATH``
are searched after it when the variable is set.

Schema layout (what rosbag2's MCAP storage plugin writes, and what ``mcap_ros2`` and Foxglove read): the
type's own ``.msg`` text, then for each message type it depends on, recursively and each once, a line of 80
``=``, a line ``MSG: pkg/msg/Type`` and that type's ``.msg`` text.
"""

from __future__ import annotations

import functools
import importlib
import json
import os
import re
import sys
from pathlib import Path
from typing import Any

from hooksim_core.errors import HooksimError

# The primitive field types of the .msg format (rosidl); everything else names a message type.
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
    path = find_interface_file(type_name)
    if path is None:
        searched = ", ".join(str(d) for d in share_dirs())
        raise MessageTypeError(f"no .msg definition installed for {type_name} (searched {searched})")
    text = path.read_text(encoding="utf-8")
    return text if text.endswith("\n") else text + "\n"


def field_types(msg_text: str, package: str) -> list[str]:
    """The message types (``pkg/msg/Type``) used by the fields of a ``.msg`` text, in order of appearance.

    A field line is ``<type>[array] <name> [default]`` or a constant ``<type> <NAME>=<value>``; ``<type>``
    may carry an array (``[]``, ``[N]``, ``[<=N]``) or string bound (``string<=N``). A type without a
    package (``Foo``) belongs to ``package``, the package of the file.
    """
    found: list[str] = []
    for raw in msg_text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        base = re.split(r"[\[<]", line.split()[0], maxsplit=1)[0]
        if base in PRIMITIVE_TYPES:
            continue
        parts = base.split("/")
        if len(parts) == 1:
            name = f"{package}/msg/{parts[0]}"
        elif len(parts) == 2:
            name = f"{parts[0]}/msg/{parts[1]}"
        else:
            name = normalize_type_name(base)
        if name not in found:
            found.append(name)
    return found


def dependencies(type_name: str) -> list[str]:
    """Every message type ``type_name`` depends on, depth first in field order, each once."""
    root = normalize_type_name(type_name)
    order: list[str] = []

    def visit(name: str, depth: int) -> None:
        if depth > 50:  # rosbag2's limit; a .msg cannot really nest this deep
            raise MessageTypeError(f"definition of {root} nests deeper than 50 levels")
        for dep in field_types(_read_msg(name), name.split("/")[0]):
            if dep != root and dep not in order:
                order.append(dep)
                visit(dep, depth + 1)

    visit(root, 0)
    return order


@functools.cache
def ros2msg_definition(type_name: str) -> str:
    """The complete ``ros2msg`` schema text of ``type_name`` in rosbag2's layout (see the module docstring).

    MessageTypeError if the type's .msg file, or one of its dependencies', is not installed.
    """
    root = normalize_type_name(type_name)
    parts = [_read_msg(root)]
    for dep in dependencies(root):
        parts.append(f"{ROS2MSG_DELIMITER}\nMSG: {dep}\n{_read_msg(dep)}")
    return "".join(parts)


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
