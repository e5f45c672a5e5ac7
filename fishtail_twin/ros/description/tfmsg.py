"""``tf2_msgs/msg/TFMessage`` without a ``tf2_msgs`` package: definition, hash and CDR.

There is no ``tf2_msgs`` wheel, so no rclpy class for it and no ``/tf`` on DDS; but a bag
can hold ``/tf`` and ``/tf_static`` for a replay in a Foxglove-compatible app or
``ros2 bag play`` on a full ROS install. What rosbag2 writes for a type is its ``.msg``
text (with its dependencies) and its type-description hash, read by
:mod:`fishtail_twin.ros.bag.msgdefs` from ``share/<pkg>/msg/``; this package ships that
pair for ``tf2_msgs/msg/TFMessage`` in its own ``share/`` (:data:`SHARE_DIR`):

* ``TFMessage.msg``: ``geometry_msgs/TransformStamped[] transforms``, the definition of
  ROS 2's ``tf2_msgs``;
* ``TFMessage.json``: its type description (REP 2011: one field, an unbounded sequence
  of ``geometry_msgs/msg/TransformStamped``, with that type's references from the
  installed ``geometry_msgs``) and the RIHS01 hash of it, computed by
  ``rosidl_generator_type_description.calculate_type_hash`` (:func:`type_description`
  rebuilds both; the tests check the shipped file against it).

:func:`encode` and :func:`decode` are the CDR (XCDR1, little endian) of the message: a
uint32 count, then per transform the header (int32 sec, uint32 nanosec, string
frame_id), string child_frame_id, translation (3 float64) and rotation (x, y, z, w
float64), each aligned to its size from the start of the payload after the 4-byte
encapsulation header. The tests check them against ``rosbags``' own CDR codec.
"""

from __future__ import annotations

import json
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = [
    "TYPE_NAME",
    "SHARE_DIR",
    "Transform",
    "encode",
    "decode",
    "type_description",
]

TYPE_NAME = "tf2_msgs/msg/TFMessage"
#: The ``share`` directory holding ``tf2_msgs/msg/TFMessage.{msg,json}``.
SHARE_DIR = Path(__file__).with_name("share")
_ELEMENT = "geometry_msgs/msg/TransformStamped"
_UNBOUNDED_SEQUENCE_OF_NESTED = 145  # type_description_interfaces/FieldType


@dataclass(frozen=True)
class Transform:
    """One ``geometry_msgs/TransformStamped``: ``parent`` -> ``child`` at ``stamp_ns``,
    translation (m) and rotation quaternion (x, y, z, w)."""

    stamp_ns: int
    parent: str
    child: str
    translation: tuple[float, float, float]
    rotation: tuple[float, float, float, float]


class _Writer:
    def __init__(self) -> None:
        self.body = bytearray()

    def align(self, n: int) -> None:
        self.body += b"\0" * (-len(self.body) % n)

    def pack(self, fmt: str, size: int, *values: Any) -> None:
        self.align(size)
        self.body += struct.pack("<" + fmt, *values)

    def string(self, text: str) -> None:
        data = text.encode() + b"\0"
        self.pack("I", 4, len(data))
        self.body += data


def encode(transforms: list[Transform]) -> bytes:
    """The CDR payload (with its encapsulation header) of a TFMessage."""
    w = _Writer()
    w.pack("I", 4, len(transforms))
    for t in transforms:
        sec, nsec = divmod(int(t.stamp_ns), 1_000_000_000)
        w.pack("iI", 4, sec, nsec)
        w.string(t.parent)
        w.string(t.child)
        w.pack("3d", 8, *t.translation)
        w.pack("4d", 8, *t.rotation)
    return b"\x00\x01\x00\x00" + bytes(w.body)


def decode(data: bytes) -> list[Transform]:
    """The transforms of a TFMessage's CDR payload (little or big endian).

    Raises:
        ValueError: a truncated or malformed payload.
    """
    if len(data) < 8:
        raise ValueError(f"a TFMessage needs at least 8 bytes, got {len(data)}")
    order = "<" if data[1] & 1 else ">"
    body = memoryview(data)[4:]
    pos = 0

    def take(fmt: str, size: int) -> tuple:
        nonlocal pos
        pos += -pos % size
        values = struct.unpack_from(order + fmt, body, pos)
        pos += struct.calcsize(order + fmt)
        return values

    def string() -> str:
        nonlocal pos
        (n,) = take("I", 4)
        raw = bytes(body[pos : pos + n])
        if len(raw) != n:
            raise ValueError("truncated string in a TFMessage")
        pos += n
        return raw.rstrip(b"\0").decode()

    try:
        (count,) = take("I", 4)
        out = []
        for _ in range(count):
            sec, nsec = take("iI", 4)
            parent, child = string(), string()
            xyz, quat = take("3d", 8), take("4d", 8)
            out.append(Transform(sec * 1_000_000_000 + nsec, parent, child, xyz, quat))
    except struct.error as exc:
        raise ValueError(f"truncated TFMessage: {exc}") from None
    return out


def type_description() -> dict[str, Any]:
    """The ``TFMessage.json`` document: its type description (references taken from the
    installed ``geometry_msgs/msg/TransformStamped.json``) and the type hashes."""
    from rosidl_generator_type_description import calculate_type_hash

    from fishtail_twin.ros.bag import msgdefs

    pkg, name = msgdefs.split_type(_ELEMENT)
    element = None
    for share in msgdefs.share_dirs():
        path = share / pkg / "msg" / f"{name}.json"
        if path.is_file():
            element = json.loads(path.read_text())
            break
    if element is None:
        raise FileNotFoundError(f"no type description of {_ELEMENT} installed")
    td = element["type_description_msg"]
    refs = {r["type_name"]: r for r in td["referenced_type_descriptions"]}
    refs[_ELEMENT] = td["type_description"]
    msg = {
        "type_description": {
            "type_name": TYPE_NAME,
            "fields": [
                {
                    "name": "transforms",
                    "type": {
                        "type_id": _UNBOUNDED_SEQUENCE_OF_NESTED,
                        "capacity": 0,
                        "string_capacity": 0,
                        "nested_type_name": _ELEMENT,
                    },
                    "default_value": "",
                }
            ],
        },
        "referenced_type_descriptions": [refs[k] for k in sorted(refs)],
    }
    hashes = [{"type_name": TYPE_NAME, "hash_string": calculate_type_hash(msg)}]
    hashes += [h for h in element["type_hashes"]]
    hashes.sort(key=lambda h: (h["type_name"] != TYPE_NAME, h["type_name"]))
    return {"type_description_msg": msg, "type_hashes": hashes}
