"""The config schema: field metadata declared once, and the one walker over it.

A config section is a frozen dataclass deriving from :class:`Section` whose fields are
declared with :func:`param`: the type annotation, the SI unit, a one-line doc and the
allowed range or choices, once. From that declaration come

* the checks (:func:`check_fields`, run by ``Section.__post_init__`` before the section's
  own cross-field :meth:`Section.rules`), each failure a
  :class:`~fishtail_twin.errors.ConfigError` naming the key;
* the conversion of a ``ros__parameters`` mapping into the dataclass and back
  (:func:`from_params`, :func:`to_params`), with the same one-line messages for a
  missing, unknown or mistyped key;
* the ROS view (:func:`leaf_fields`: nested sections flattened to dotted names as ROS
  flattens them, :func:`describe`: the description and constraints of a parameter
  descriptor), which :mod:`fishtail_twin.ros.params` and :mod:`fishtail_twin.ros.param_check`
  use.

Why plain dataclasses and not pydantic or attrs + cattrs: the sections are small, the
walker is the ~100 lines below, and the error texts (``expected a number, got 'abc'``,
file and key named) are ROS-params-file oriented and asserted by the bad-input suite;
a library would add a dependency and an error translation layer of about the same size.
"""

from __future__ import annotations

import dataclasses
import math
import typing
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, TypeVar

from fishtail_twin.errors import ConfigError

__all__ = [
    "Param",
    "param",
    "Section",
    "require",
    "check_fields",
    "fields_of",
    "leaf_fields",
    "describe",
    "from_params",
    "to_params",
    "nest_dotted",
    "flatten",
    "type_name",
]

T = TypeVar("T")


@dataclass(frozen=True)
class Param:
    """The metadata of one config field (kept in ``dataclasses.Field.metadata["param"]``).

    Attributes:
        unit: SI unit (``"1"`` for a pure number, ``""`` for strings and flags).
        doc: one line for ``fishtail-twin config`` and the ROS parameter description.
        gt, ge, le: bounds (exclusive lower, inclusive lower, inclusive upper); for a list
            field they apply to every element.
        choices: the allowed values of a string field.
    """

    unit: str = ""
    doc: str = ""
    gt: float | None = None
    ge: float | None = None
    le: float | None = None
    choices: tuple[str, ...] = ()

    def constraint(self) -> str:
        """The allowed values in words (``a value > 0``, ``a value in [0, 1]``), or ''."""
        if self.ge is not None and self.le is not None:
            return f"a value in [{self.ge:g}, {self.le:g}]"
        if self.gt is not None:
            return f"a value > {self.gt:g}"
        if self.ge is not None:
            return f"a value >= {self.ge:g}"
        if self.le is not None:
            return f"a value <= {self.le:g}"
        return ""

    def allows(self, v: Any) -> bool:
        """Whether the value ``v`` (one element of a list field) is in range."""
        return (
            (self.gt is None or v > self.gt)
            and (self.ge is None or v >= self.ge)
            and (self.le is None or v <= self.le)
        )


def param(
    unit: str = "",
    doc: str = "",
    *,
    gt: float | None = None,
    ge: float | None = None,
    le: float | None = None,
    choices: tuple[str, ...] = (),
) -> Any:
    """A config field: ``amplitude_pa: float = param("Pa", "peak", ge=0)``.

    The dataclasses have no defaults: the params files are the only source of values.
    """
    meta = Param(unit=unit, doc=doc, gt=gt, ge=ge, le=le, choices=tuple(choices))
    return field(metadata={"param": meta})


def _meta(f: dataclasses.Field) -> Param:
    return f.metadata.get("param", Param())


def check_fields(obj: Any) -> None:
    """Check every field of a section against its :class:`Param` (finite, range, choices)."""
    for f in dataclasses.fields(obj):
        meta = _meta(f)
        value = getattr(obj, f.name)
        for v in value if isinstance(value, tuple) else (value,):
            if isinstance(v, float) and not math.isfinite(v):
                raise ConfigError(f"expected a finite number, got {v!r}", key=f.name)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or meta.allows(v):
                pass
            else:
                unit = f" (in {meta.unit})" if meta.unit not in ("", "1") else ""
                raise ConfigError(f"expected {meta.constraint()}{unit}, got {v!r}", key=f.name)
            if meta.choices and v not in meta.choices:
                raise ConfigError(f"expected one of {list(meta.choices)}, got {v!r}", key=f.name)


def require(cond: bool, key: str, message: str) -> None:
    """A cross-field rule of :meth:`Section.rules`: ConfigError(message, key) unless ``cond``."""
    if not cond:
        raise ConfigError(message, key=key)


@dataclass(frozen=True)
class Section:
    """Base of the config sections: checks the fields, then the section's own rules."""

    def __post_init__(self) -> None:
        check_fields(self)
        self.rules()

    def rules(self) -> None:
        """Cross-field rules (override; use :func:`require`)."""


def fields_of(cls: Any) -> list[dataclasses.Field]:
    """The fields of a section that come from its params file (``init`` fields)."""
    return [f for f in dataclasses.fields(cls) if f.init and f.name != "directory"]


def leaf_fields(cls: type, prefix: str = "") -> Iterator[tuple[str, Any, dataclasses.Field]]:
    """``(dotted name, annotation, field)`` of every scalar/array field of a section,
    nested sections flattened as ROS flattens them (``pressure.depth``)."""
    hints = typing.get_type_hints(cls)
    for f in fields_of(cls):
        tp = hints[f.name]
        if dataclasses.is_dataclass(tp):
            yield from leaf_fields(typing.cast(type, tp), f"{prefix}{f.name}.")
        else:
            yield f"{prefix}{f.name}", tp, f


def describe(f: dataclasses.Field) -> tuple[str, str]:
    """``(description, additional constraints)`` of a field's ROS parameter descriptor."""
    meta = _meta(f)
    description = f"{meta.doc} [{meta.unit}]" if meta.unit else meta.doc
    constraints = meta.constraint()
    if meta.choices:
        constraints = "one of " + ", ".join(meta.choices)
    return description, constraints


def type_name(tp: Any) -> str:
    """How an error message names the type of a config field (``a number``, ...)."""
    origin = typing.get_origin(tp)
    if origin is tuple:
        return f"a list of {type_name(typing.get_args(tp)[0])}"
    names: dict[Any, str] = {float: "a number", int: "an integer", str: "a string"}
    names[bool] = "true/false"
    return names.get(tp, getattr(tp, "__name__", str(tp)))


def _coerce(value: Any, tp: Any, key: str) -> Any:
    """Check ``value`` against the annotation ``tp`` and convert it (lists -> tuples)."""
    origin = typing.get_origin(tp)
    bad = ConfigError(f"expected {type_name(tp)}, got {value!r}", key=key)
    if origin is tuple:
        if not isinstance(value, (list, tuple)) or not value:
            raise bad
        (elem,) = typing.get_args(tp)[:1]
        return tuple(_coerce(v, elem, key) for v in value)
    if dataclasses.is_dataclass(tp):
        section = typing.cast(type, tp)
        if not isinstance(value, Mapping):
            raise ConfigError(f"expected a mapping of {section.__name__} fields", key=key)
        return from_params(section, value, prefix=f"{key}.")
    ok = {
        bool: lambda v: isinstance(v, bool),
        int: lambda v: isinstance(v, int) and not isinstance(v, bool),
        float: lambda v: isinstance(v, (int, float)) and not isinstance(v, bool),
        str: lambda v: isinstance(v, str),
    }
    if tp not in ok:
        raise TypeError(f"unsupported config field type {tp!r}")  # programming error
    if not ok[tp](value):
        raise bad
    return float(value) if tp is float else value


def from_params(cls: type[T], params: Mapping[str, Any], prefix: str = "") -> T:
    """Build the section ``cls`` from a ``ros__parameters`` mapping, checking every key."""
    hints = typing.get_type_hints(cls)
    names = [f.name for f in fields_of(cls)]
    unknown = sorted(set(params) - set(names))
    if unknown:
        raise ConfigError(
            f"unknown key; expected one of: {', '.join(sorted(names))}",
            key=prefix + str(unknown[0]),
        )
    missing = [name for name in names if name not in params]
    if missing:
        raise ConfigError(
            f"missing key ({type_name(hints[missing[0]])} expected)", key=prefix + missing[0]
        )
    values = {name: _coerce(params[name], hints[name], prefix + name) for name in names}
    try:
        return cls(**values)
    except ConfigError as exc:
        if exc.key and prefix and not exc.key.startswith(prefix):
            raise ConfigError(exc.message, file=exc.file, key=prefix + exc.key) from None
        raise


def to_params(obj: Any) -> dict[str, Any]:
    """The inverse of :func:`from_params`: a plain, YAML-ready ``ros__parameters`` mapping."""
    out: dict[str, Any] = {}
    for f in fields_of(obj):
        v = getattr(obj, f.name)
        if dataclasses.is_dataclass(v):
            out[f.name] = to_params(v)
        elif isinstance(v, tuple):
            out[f.name] = list(v)
        else:
            out[f.name] = v
    return out


def flatten(params: Mapping[str, Any], prefix: str = "") -> Iterator[tuple[str, Any]]:
    """``{"a": {"b": 1}}`` -> ``("a.b", 1)``: a params mapping as ROS names its parameters."""
    for key, value in params.items():
        if isinstance(value, Mapping):
            yield from flatten(value, f"{prefix}{key}.")
        else:
            yield prefix + str(key), value


def nest_dotted(flat: Mapping[str, Any]) -> dict[str, Any]:
    """``{"a.b": 1}`` -> ``{"a": {"b": 1}}`` (the inverse of :func:`flatten`)."""
    out: dict[str, Any] = {}
    for name, value in flat.items():
        *parents, leaf = name.split(".")
        d = out
        for p in parents:
            d = d.setdefault(p, {})
        d[leaf] = value
    return out
