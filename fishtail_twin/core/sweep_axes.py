"""The ``--set`` grammar of sweeps: one config key and its values per :class:`Axis`.

``KEY`` is ``section.field`` (or ``section.field.sub`` in a nested mapping such as
``topics.pressure.depth``), checked against the config's own ``ros__parameters`` mapping
(:func:`fishtail_twin.config.to_params`):

- ``KEY=a,b,c`` or ``KEY=start:stop:step`` (stop included when on the grid): scalar keys;
  strings and booleans as in YAML (``hydro.model=panel,standin``, ``hydro.free_wake=true``).
- ``KEY[i]=...``: element ``i`` (0-based) of a list-valued key, the others unchanged, e.g.
  ``chain.stiffness_nm_per_rad[3]=0.1:0.3:0.05``.
- ``KEY*=f1,f2``: every element of a real-valued key (scalar or list) times the factor,
  e.g. ``chain.stiffness_nm_per_rad*=0.8:1.2:0.1``. A list key given as ``KEY=`` alone is
  refused with a message that names these two forms.

Values are only parsed here; whether they are valid is decided by the config's own checks
when the cases are built (:func:`fishtail_twin.core.sweep.expand_cases`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation
from typing import Any

import yaml

from fishtail_twin.config import CONFIG_FILES
from fishtail_twin.errors import InputError

__all__ = ["Axis", "parse_list", "parse_set", "check_axis", "apply_axis"]


def parse_list(text: str, what: str) -> list[float]:
    """``"a,b,c"`` or ``"start:stop:step"`` (stop included when on the grid) as floats.

    Ranges are stepped in decimal, so ``0.8:1.2:0.1`` gives 0.8, 0.9, ..., 1.2 exactly as
    typed rather than 1.2000000000000002.
    """
    return [float(v) for v in _parse_numbers(text, what)]


def _parse_numbers(text: str, what: str) -> list[int | float]:
    """Like :func:`parse_list`, but a range of integers stays integers."""
    try:
        if ":" in text:
            parts = [Decimal(x.strip()) for x in text.split(":")]
            if len(parts) != 3 or not all(p.is_finite() for p in parts):
                raise ValueError
            start, stop, step = parts
            if step <= 0 or stop < start:
                raise InputError(
                    f"{what}: expected start:stop:step with step > 0 and "
                    f"stop >= start, got {text!r}"
                )
            n = int((stop - start) / step) + 1
            grid = [start + i * step for i in range(n)]
            if all(v == v.to_integral_value() for v in parts):
                return [int(v) for v in grid]
            return [float(v) for v in grid]
        values = [float(x) for x in text.split(",") if x.strip()]
    except (ValueError, InvalidOperation):
        raise InputError(f"{what}: expected 'a,b,c' or 'start:stop:step', got {text!r}") from None
    if not values or not all(math.isfinite(v) for v in values):
        raise InputError(f"{what}: expected finite numbers, got {text!r}")
    return values


def _parse_token(token: str) -> Any:
    """One value of ``KEY=a,b``: an integer, a real, or a YAML scalar (bool, string)."""
    token = token.strip()
    if re.fullmatch(r"[+-]?\d+", token):
        return int(token)
    try:
        return float(token)
    except ValueError:
        return yaml.safe_load(token) if token else token


_SET_RE = re.compile(
    r"^(?P<key>[A-Za-z_]\w*(?:\.[A-Za-z_]\w*)+)(?:\[(?P<index>\d+)\])?(?P<op>\*?=)(?P<values>.*)$"
)


@dataclass(frozen=True)
class Axis:
    """One swept config key and its values.

    Attributes:
        key: ``section.field`` (or ``section.field.sub``).
        values: the values (factors for ``scale``), in the order given.
        index: element of a list-valued key, or None.
        scale: the values multiply the base value (every element of a list).
        source: the option as typed, for error messages.
    """

    key: str
    values: tuple
    index: int | None = None
    scale: bool = False
    source: str = ""

    @property
    def name(self) -> str:
        """Column name in the results: the key, with ``[i]`` or a trailing ``*``."""
        if self.index is not None:
            return f"{self.key}[{self.index}]"
        return f"{self.key}*" if self.scale else self.key

    @property
    def section(self) -> str:
        return self.key.split(".", 1)[0]

    @property
    def path(self) -> tuple[str, ...]:
        return tuple(self.key.split(".")[1:])


def parse_set(text: str) -> Axis:
    """Parse one ``--set`` option: ``KEY=VALUES``, ``KEY[i]=VALUES`` or ``KEY*=FACTORS``."""
    m = _SET_RE.match(text.strip())
    if not m:
        raise InputError(
            f"--set {text!r}: expected section.key=VALUES, section.key[i]=VALUES or "
            "section.key*=FACTORS (e.g. hydro.free_stream_speed_m_s=0,0.05,0.1)"
        )
    raw = m["values"]
    scale = m["op"] == "*="
    if scale or ":" in raw:
        values = _parse_numbers(raw, f"--set {text}")
    else:
        values = [_parse_token(t) for t in raw.split(",")]
        if not raw.strip() or any(isinstance(v, str) and not v for v in values):
            raise InputError(f"--set {text!r}: expected comma-separated values after '='")
    index = int(m["index"]) if m["index"] is not None else None
    return Axis(m["key"], tuple(values), index, scale, source=f"--set {text}")


def check_axis(base: Mapping[str, dict], axis: Axis) -> None:
    """Refuse an unknown key, a misused index or scale, naming the option."""
    if axis.section not in CONFIG_FILES:
        raise InputError(
            f"{axis.source}: unknown section {axis.section!r}; expected one of "
            f"{', '.join(CONFIG_FILES)}"
        )
    node: Any = base[axis.section]
    for i, part in enumerate(axis.path):
        if not isinstance(node, dict) or part not in node:
            where = ".".join((axis.section, *axis.path[:i])) or axis.section
            known = ", ".join(sorted(node)) if isinstance(node, dict) else "(not a mapping)"
            raise InputError(f"{axis.source}: {where} has no key {part!r}; it has: {known}")
        node = node[part]
    is_list = isinstance(node, list)
    if isinstance(node, dict):
        raise InputError(f"{axis.source}: {axis.key} is a mapping; sweep one of its keys")
    if axis.index is not None:
        if not is_list:
            raise InputError(f"{axis.source}: {axis.key} is not a list; drop the [index]")
        if axis.index >= len(node):
            raise InputError(
                f"{axis.source}: index {axis.index} is out of range; {axis.key} has "
                f"{len(node)} values (0..{len(node) - 1})"
            )
    elif is_list and not axis.scale:
        raise InputError(
            f"{axis.source}: {axis.key} is a list of {len(node)} values; sweep one element "
            f"with {axis.key}[i]=... (i = 0..{len(node) - 1}) or scale them all with "
            f"{axis.key}*=0.8:1.2:0.1"
        )
    if axis.scale:
        elems = node if is_list else [node]
        if not all(isinstance(v, float) for v in elems):
            raise InputError(
                f"{axis.source}: {axis.key} is not real-valued (a scale factor needs reals);"
                f" sweep its values with {axis.key}=a,b,c"
            )


def apply_axis(params: dict[str, dict], axis: Axis, value: Any) -> None:
    """Set ``axis`` to ``value`` in ``params`` (section -> ros__parameters), in place."""
    node = params[axis.section]
    for part in axis.path[:-1]:
        node = node[part]
    leaf = axis.path[-1]
    if axis.scale:
        old = node[leaf]
        node[leaf] = [v * value for v in old] if isinstance(old, list) else old * value
    elif axis.index is not None:
        node[leaf] = list(node[leaf])
        node[leaf][axis.index] = value
    else:
        node[leaf] = value
