"""Decode a recording with rclpy and write one CSV per topic: :func:`export_csv`.

Topics whose message package is not installed (``/tf`` and ``/tf_static``:
``tf2_msgs``, which the recorder derives from the joint states) are left out.

Columns: ``log_time_ns``, then every numeric field of the message flattened to a dotted
path (``header.stamp.sec``, ``wrench.force.x``), sequences element by element
(``position[0]``). Strings are left out. A column that is missing from a message (a
shorter array) is left empty in that row.
"""

from __future__ import annotations

import csv
import os
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import Any

from fishtail_twin.ros.bag.reader import BagReader

__all__ = ["decoded_messages", "flatten", "export_csv", "csv_name"]


def decoded_messages(
    reader: BagReader, topics: Iterable[str] | None = None
) -> Iterator[tuple[str, int, Any]]:
    """``(topic, log_time_ns, message)`` decoded with ``rclpy.serialization``."""
    from rclpy.serialization import deserialize_message

    from fishtail_twin.errors import InputError
    from fishtail_twin.ros.recorder import import_message_type

    types: dict[str, Any] = {}
    for m in reader.messages(topics):
        if m.type not in types:
            try:
                types[m.type] = import_message_type(m.type)
            except InputError:  # no rclpy class (tf2_msgs: derived from the joint states)
                types[m.type] = None
        if types[m.type] is not None:
            yield m.topic, m.log_time_ns, deserialize_message(m.data, types[m.type])


def flatten(msg: Any, prefix: str = "") -> dict[str, float | int]:
    """Numeric leaves of an rclpy message (or sequence of them) by dotted path."""
    out: dict[str, float | int] = {}
    if hasattr(msg, "get_fields_and_field_types"):
        for name in msg.get_fields_and_field_types():
            out.update(flatten(getattr(msg, name), f"{prefix}{name}."))
        return out
    key = prefix.rstrip(".")
    if isinstance(msg, bool):
        out[key] = int(msg)
    elif isinstance(msg, (int, float)):
        out[key] = msg
    elif isinstance(msg, (str, bytes)):
        pass
    elif hasattr(msg, "__len__") and hasattr(msg, "__getitem__"):
        for i in range(len(msg)):
            out.update(flatten(msg[i], f"{key}[{i}]."))
    elif hasattr(msg, "item"):  # numpy scalar
        out[key] = msg.item()
    return out


def csv_name(topic: str) -> str:
    """File name of a topic's CSV: ``/fishtail/joint_states`` -> ``fishtail__joint_states.csv``."""
    return topic.strip("/").replace("/", "__") + ".csv"


def export_csv(
    path: str | os.PathLike,
    out_dir: str | os.PathLike,
    progress: Callable[[int], object] | None = None,
) -> dict[str, Any]:
    """Write ``<out_dir>/<topic>.csv`` for every topic of the bag at ``path``;
    ``progress(n)`` is called with each message decoded.

    A damaged file is exported up to its last readable chunk; ``"damage"`` then says
    where reading stopped (the CLI turns it into exit code 3, as ``replay`` does).

    Returns:
        ``{"files": {topic: csv path}, "rows": {topic: n}, "damage": [str, ...]}``.
    """
    reader = BagReader(path)
    out = Path(out_dir)
    rows: dict[str, list[dict[str, Any]]] = {}
    for topic, t, msg in decoded_messages(reader):
        row: dict[str, Any] = {"log_time_ns": t}
        row.update(flatten(msg))
        rows.setdefault(topic, []).append(row)
        if progress is not None:
            progress(1)
    files = {}
    if rows or not reader.damage:  # nothing readable: leave no empty directory behind
        out.mkdir(parents=True, exist_ok=True)
    for topic, items in rows.items():
        columns: dict[str, None] = {}
        for r in items:
            columns.update(dict.fromkeys(r))
        file = out / csv_name(topic)
        with open(file, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(columns), restval="")
            w.writeheader()
            w.writerows(items)
        files[topic] = str(file)
    return {
        "files": files,
        "rows": {k: len(v) for k, v in rows.items()},
        "damage": [d.describe() for d in reader.damage],
    }
