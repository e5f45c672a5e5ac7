"""Message definitions and type hashes read from the installed message packages (no rclpy).

The ``.msg`` files and the type-description ``.json`` files of every installed interface
package sit in ``<prefix>/share/<pkg>/msg/`` (docs/toolchain.md §1). This module builds from them
what rosbag2's MCAP storage writes into a schema record (``ros2msg`` encoding): the root
type's ``.msg`` text followed by every dependency once, depth-first in sorted order, each
introduced by a line of 80 ``=`` and ``MSG: pkg/Type``. Nothing is copied by hand.
"""

from __future__ import annotations

import functools
import json
import os
import re
import sys
from pathlib import Path

from fishtail_twin.errors import InputError

__all__ = [
    "share_dirs",
    "split_type",
    "message_definition",
    "type_hash",
    "has_leading_stamp",
]

_TYPE_RE = re.compile(r"^([A-Za-z][A-Za-z0-9_]*)/(?:msg/)?([A-Za-z][A-Za-z0-9_]*)$")
# A field's type at the start of a line ("std_msgs/Header header", "Point[] points").
_FIELD_TYPE_RE = re.compile(r"(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+")
_PRIMITIVES = frozenset(
    "bool byte char float32 float64 int8 uint8 int16 uint16 int32 uint32 int64 uint64 string"
    " wstring".split()
)
_SEPARATOR = "=" * 80 + "\n"
# Types whose CDR payload starts with a builtin_interfaces/Time (sec, nanosec).
_STAMP_TYPES = frozenset({"std_msgs/Header", "builtin_interfaces/Time"})


#: This package's own ``share``: definitions of types no wheel installs (``tf2_msgs``'s
#: ``TFMessage``, :mod:`fishtail_twin.ros.description.tfmsg`).
OWN_SHARE = Path(__file__).resolve().parents[1] / "description" / "share"


def share_dirs() -> list[Path]:
    """``share`` directories searched, in order: ``$AMENT_PREFIX_PATH`` entries, the venv,
    then this package's own (:data:`OWN_SHARE`)."""
    prefixes = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    prefixes.append(sys.prefix)
    out: list[Path] = []
    for share in [Path(prefix) / "share" for prefix in prefixes] + [OWN_SHARE]:
        if share.is_dir() and share not in out:
            out.append(share)
    return out


def split_type(type_name: str) -> tuple[str, str]:
    """``'sensor_msgs/msg/JointState'`` (or ``'sensor_msgs/JointState'``) -> package, name.

    Raises:
        InputError: the name is not of the form ``pkg/msg/Type``.
    """
    m = _TYPE_RE.match(type_name)
    if not m:
        raise InputError(f"expected a message type 'pkg/msg/Type', got {type_name!r}")
    return m.group(1), m.group(2)


def _interface_file(type_name: str, suffix: str) -> Path:
    pkg, name = split_type(type_name)
    for share in share_dirs():
        path = share / pkg / "msg" / f"{name}{suffix}"
        if path.is_file():
            return path
    raise InputError(
        f"no {suffix} file for {type_name!r} in {[str(s) for s in share_dirs()]}; "
        f"is the package {pkg!r} installed?"
    )


@functools.cache
def _msg_text(type_name: str) -> str:
    return _interface_file(type_name, ".msg").read_text()


def _dependencies(text: str, package: str) -> list[str]:
    """Sorted ``pkg/Type`` names of the non-primitive field types in a ``.msg`` text."""
    deps = set()
    for m in _FIELD_TYPE_RE.finditer(text):
        typ = m.group(1)
        if typ in _PRIMITIVES:
            continue
        if "/" not in typ:
            typ = f"{package}/{typ}"
        deps.add(typ)
    return sorted(deps)


@functools.cache
def message_definition(type_name: str) -> str:
    """Full ``ros2msg`` text of ``type_name`` with its dependencies, rosbag2's form.

    Args:
        type_name: ``pkg/msg/Type``.

    Raises:
        InputError: unknown type, or a dependency is missing.
    """
    seen: set[str] = set()

    def append(name: str, depth: int) -> str:
        if depth > 50:
            raise InputError(f"message definition of {type_name!r} nests deeper than 50")
        pkg, _ = split_type(name)
        text = _msg_text(name)
        out = text
        for dep in _dependencies(text, pkg):
            if dep not in seen:
                seen.add(dep)
                out += "\n" + _SEPARATOR + f"MSG: {dep}\n" + append(dep, depth + 1)
        return out

    return append(type_name, 0)


@functools.cache
def type_hash(type_name: str) -> str:
    """The ``RIHS01_...`` type-description hash of ``type_name`` from its ``.json`` file."""
    pkg, name = split_type(type_name)
    full = f"{pkg}/msg/{name}"
    doc = json.loads(_interface_file(type_name, ".json").read_text())
    for entry in doc.get("type_hashes", []):
        if entry.get("type_name") == full:
            return str(entry["hash_string"])
    raise InputError(f"no type hash for {full!r} in its .json file")


@functools.cache
def has_leading_stamp(type_name: str) -> bool:
    """Whether the CDR payload of ``type_name`` starts with a time stamp (sec, nanosec).

    True when the first field is a ``std_msgs/Header`` or a ``builtin_interfaces/Time``
    (e.g. ``rosgraph_msgs/msg/Clock``), so the stamp sits at bytes 4..12 after the CDR
    encapsulation header, whatever follows.
    """
    pkg, _ = split_type(type_name)
    for line in _msg_text(type_name).splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        if "=" in line:
            continue  # a constant, "uint8 NAME=1"
        typ = line.split()[0]
        if "/" not in typ and typ not in _PRIMITIVES:
            typ = f"{pkg}/{typ}"
        return typ in _STAMP_TYPES
    return False
