"""Messages as text, the way ``ros2 topic echo`` prints them (``rosidl_runtime_py``'s
``message_to_yaml`` / ``message_to_csv``, which the PyPI wheels lack; same rules).

* YAML: block style, fields in definition order; arrays, byte strings and strings longer
  than ``truncate_length`` are cut there and get a ``'...'`` element / suffix (None: no
  limit); ``no_arr`` replaces an array by ``<sequence type: T, length: n>`` (``<array
  type: T[N]>`` for a fixed one), ``no_str`` a string by ``<string length: <n>>``.
* CSV: every leaf value in definition order, arrays element by element, joined by commas.
"""

from __future__ import annotations

import array
import re
import sys
from collections import OrderedDict
from typing import Any

import numpy as np
import yaml

__all__ = ["message_to_ordereddict", "message_to_yaml", "message_to_csv", "field_value"]


class _Dumper(yaml.SafeDumper):
    """Writes OrderedDicts as plain mappings, in their order."""


_Dumper.add_representer(
    OrderedDict, lambda d, data: d.represent_mapping("tag:yaml.org,2002:map", data.items())
)
_SEQ = re.compile(r"^sequence<([^,>]+)(?:, (\d+))?>$")
_ARR = re.compile(r"^(.+)\[(\d+)\]$")


def _is_message(value: Any) -> bool:
    return hasattr(value, "get_fields_and_field_types")


def _array_info(value: Any, type_text: str) -> str:
    """The ``no_arr`` placeholder of an array field of type ``type_text``."""
    m = _SEQ.match(type_text)
    if m and m.group(2):
        return f"<sequence type: {m.group(1)}[{m.group(2)}], length: {len(value)}>"
    if m:
        return f"<sequence type: {m.group(1)}, length: {len(value)}>"
    m = _ARR.match(type_text)
    if m:
        return f"<array type: {m.group(1)}[{m.group(2)}]>"
    return "unknown"


def _value(value: Any, type_text: str | None, limit: int | None, no_arr: bool, no_str: bool):
    if isinstance(value, bytes):
        text = "".join(chr(c) for c in value[: limit if limit is not None else len(value)])
        return text + ("..." if limit is not None and len(value) > limit else "")
    if isinstance(value, str):
        if no_str:
            return f"<string length: <{len(value)}>>"
        if limit is not None and len(value) > limit:
            return value[:limit] + "..."
        return value
    if isinstance(value, (list, tuple, array.array, np.ndarray)):
        if no_arr and type_text is not None:
            return _array_info(value, type_text)
        items = list(value)
        cut = limit is not None and len(items) > limit
        out = [_value(v, None, limit, no_arr, no_str) for v in items[: limit if cut else None]]
        out = out + ["..."] if cut else out
        return tuple(out) if isinstance(value, tuple) else out
    if isinstance(value, np.generic):
        return value.item()
    if _is_message(value):
        return message_to_ordereddict(value, truncate_length=limit, no_arr=no_arr, no_str=no_str)
    return value


def message_to_ordereddict(
    msg: Any, *, truncate_length: int | None = None, no_arr: bool = False, no_str: bool = False
) -> OrderedDict:
    """A message as an OrderedDict of its fields (nested messages likewise)."""
    return OrderedDict(
        (name, _value(getattr(msg, name), t, truncate_length, no_arr, no_str))
        for name, t in msg.get_fields_and_field_types().items()
    )


def message_to_yaml(
    msg: Any,
    *,
    truncate_length: int | None = None,
    no_arr: bool = False,
    no_str: bool = False,
    flow_style: bool = False,
) -> str:
    """The YAML text of a message (no trailing ``---``)."""
    data = message_to_ordereddict(
        msg, truncate_length=truncate_length, no_arr=no_arr, no_str=no_str
    )
    return yaml.dump(
        data,
        Dumper=_Dumper,
        allow_unicode=True,
        width=sys.maxsize,
        default_flow_style=flow_style,
        sort_keys=False,
    )


def _csv(value: Any, type_text: str | None, limit: int | None, no_arr: bool, no_str: bool) -> str:
    if isinstance(value, (list, tuple, array.array, np.ndarray)):
        if no_arr and type_text is not None:
            return _array_info(value, type_text)
        parts = []
        for i, v in enumerate(value):
            if limit is not None and i >= limit:
                parts.append("...")
                break
            parts.append(_csv(v, None, limit, no_arr, no_str))
        return ",".join(parts)
    if _is_message(value):
        return message_to_csv(value, truncate_length=limit, no_arr=no_arr, no_str=no_str)
    if isinstance(value, str):
        if no_str:
            return f"<string length: <{len(value)}>>"
        return value[:limit] + "..." if limit is not None and len(value) > limit else value
    if isinstance(value, np.generic):
        value = value.item()
    return str(value)


def message_to_csv(
    msg: Any, *, truncate_length: int | None = None, no_arr: bool = False, no_str: bool = False
) -> str:
    """The message's leaf values in definition order, comma-separated."""
    return ",".join(
        _csv(getattr(msg, name), t, truncate_length, no_arr, no_str)
        for name, t in msg.get_fields_and_field_types().items()
    )


def field_value(msg: Any, path: list[str]) -> Any:
    """``msg.a.b`` for ``path == ['a', 'b']``; a sequence index may follow a name
    (``position[2]``)."""
    value = msg
    for part in path:
        m = re.fullmatch(r"([A-Za-z_][A-Za-z0-9_]*)(?:\[(-?\d+)\])?", part)
        if m is None or not _is_message(value) or not hasattr(value, m.group(1)):
            fields = list(value.get_fields_and_field_types()) if _is_message(value) else []
            known = f"; fields here: {', '.join(fields)}" if fields else ""
            raise KeyError(f"no field {part!r}{known}")
        value = getattr(value, m.group(1))
        if m.group(2) is not None:
            try:
                value = value[int(m.group(2))]
            except (IndexError, TypeError):
                raise KeyError(f"{part}: index out of range") from None
    return value
