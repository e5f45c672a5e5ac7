"""Check a node's ROS parameters before rclpy starts it (no rclpy import).

rcl is lenient in ways that hide mistakes: a value of the wrong type in a later params
file (``-p amplitude_pa:=abc``, or ``200000`` for a float) is silently dropped in favour of
the earlier file's, an unknown key is ignored, and an unreadable ``--params-file`` is an
``RCLError`` traceback. :func:`check_node_parameters` reads the same sources as rcl, in
the same order (the node's default params files, then every ``--params-file`` and ``-p``
given after ``--ros-args``), and refuses with a one-line
:class:`~fishtail_twin.errors.ConfigError` naming the file (or ``-p``) and the key, as
``fishtail-twin config`` does for the defaults:

* a params file that is missing, unreadable, not YAML or not in params-file form;
* a key under this node's own name that the node does not have, or a key under a
  wildcard (``/**``) that no twin node has (a key another twin node has is left to it);
* a value whose ROS type differs from the parameter's (rcl would drop it), or that the
  config dataclass refuses (range, choices, cross-field rules).

Params-file node keys follow rcl: a fully qualified name, ``/**`` (any node) and ``*``
(one name token), or nested namespaces (``fishtail: pump: ros__parameters: ...``).
"""

from __future__ import annotations

import difflib
import functools
import re
import typing
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import yaml

from fishtail_twin.config import (
    SECTIONS,
    TwinConfig,
    flatten,
    from_params,
    leaf_fields,
    load_named_section,
    nest_dotted,
    section_of_file,
    to_params,
    type_name,
    yaml_error_where,
)
from fishtail_twin.errors import ConfigError, InputError
from fishtail_twin.ros.args import ros_sources
from fishtail_twin.ros.registry import NODE_EXTRA_PARAMETERS, NODES

__all__ = ["check_node_parameters", "parse_overrides", "node_parameter_types", "read_params_file"]


def node_parameter_types(name: str) -> dict[str, Any]:
    """Every parameter of twin node ``name`` (dotted name -> Python annotation)."""
    types: dict[str, Any] = {}
    for _, cls, _ in _sections(name):
        types.update(((n, tp) for n, tp, _ in leaf_fields(cls)))
    types.update(NODE_EXTRA_PARAMETERS.get(name, {}))
    types.update(NODE_EXTRA_PARAMETERS["*"])
    return types


def _sections(name: str) -> list[tuple[str, type, Callable[[TwinConfig], Any]]]:
    """``(file, dataclass, cfg -> its default values)`` of each params file the node reads
    (:data:`fishtail_twin.config.SECTIONS`: the twin's and the optional ones)."""
    out: list[tuple[str, type, Callable[[TwinConfig], Any]]] = []
    for fname in NODES[name][1]:
        section = section_of_file(fname)
        if section is None:
            raise TypeError(f"{fname} of node {name} is not in config.SECTIONS")  # programming
        s = SECTIONS[section]
        out.append((fname, s.cls, functools.partial(_defaults, section, s.in_twin)))
    return out


def _defaults(section: str, in_twin: bool, cfg: TwinConfig) -> Any:
    """The default values of ``section``: from ``cfg``, or its optional file."""
    return getattr(cfg, section) if in_twin else load_named_section(section, cfg.directory)


def _as_rcl(value: Any, tp: Any) -> Any:
    """``value`` as rcl types it for annotation ``tp``: rcl reads ``inf``, ``3e5`` and
    ``1e-3`` as doubles where YAML 1.1 (PyYAML) sees strings."""
    if typing.get_origin(tp) is tuple and isinstance(value, list):
        (elem,) = typing.get_args(tp)[:1]
        return [_as_rcl(v, elem) for v in value]
    if tp is float and isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return value
    return value


def _ros_type_ok(value: Any, tp: Any) -> bool:
    """Whether rcl would give ``value`` the ROS type of annotation ``tp``."""
    if typing.get_origin(tp) is tuple:
        (elem,) = typing.get_args(tp)[:1]
        return isinstance(value, list) and bool(value) and all(_ros_type_ok(v, elem) for v in value)
    if tp is float:
        return type(value) is float
    if tp is int:
        return type(value) is int
    return type(value) is tp


def _pattern(key: str) -> re.Pattern:
    """rcl's node-name matching: ``/**`` any number of tokens, ``*`` one token."""
    key = key if key.startswith("/") else "/" + key
    parts = []
    for token in key.strip("/").split("/"):
        one = "/" + re.escape(token).replace(r"\*", "[^/]*")
        parts.append("(/[^/]+)*" if token == "**" else one)
    return re.compile("".join(parts))


def _node_entries(doc: Any, file: str, prefix: str = "") -> Iterator[tuple[str, dict]]:
    """``(node key, ros__parameters)`` of a params file, nested namespaces joined."""
    if not isinstance(doc, dict):
        raise ConfigError("expected a '<node>: {ros__parameters: {...}}' mapping", file=file)
    for key, body in doc.items():
        name = f"{prefix}/{key}" if prefix else str(key)
        if not isinstance(body, dict):
            raise ConfigError("expected a mapping under the node name", file=file, key=name)
        if "ros__parameters" in body:
            params = body["ros__parameters"]
            if not isinstance(params, dict):
                raise ConfigError("expected a 'ros__parameters' mapping", file=file, key=name)
            yield name, params
        else:
            yield from _node_entries(body, file, name)


def read_params_file(path: str) -> Any:
    """The YAML of a ``--params-file`` (ConfigError naming it if missing or broken)."""
    try:
        text = Path(path).read_text()
    except FileNotFoundError:
        raise ConfigError("params file not found (--params-file)", file=path) from None
    except OSError as exc:
        raise ConfigError(f"cannot read the params file: {exc.strerror}", file=path) from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"YAML syntax error{yaml_error_where(exc)}", file=path) from None


def parse_overrides(items: Sequence[str], types: dict[str, Any]) -> dict[str, Any]:
    """``-p name:=value`` items as a dict (values parsed as YAML, as rcl does); an integer
    given for a float parameter (``-p amplitude_pa:=200000``) becomes a float."""
    out: dict[str, Any] = {}
    for item in items:
        name, sep, text = item.partition(":=")
        if not sep or not name:
            raise InputError(f"expected -p name:=value, got {item!r}")
        try:
            value = yaml.safe_load(text)
        except yaml.YAMLError:
            raise InputError(f"cannot parse the value of -p {item!r}") from None
        tp = types.get(name)
        value = _as_rcl(value, tp)
        if tp is float and type(value) is int:
            value = float(value)
        elif typing.get_origin(tp) is tuple and typing.get_args(tp)[0] is float:
            if isinstance(value, list) and all(type(v) in (int, float) for v in value):
                value = [float(v) for v in value]
        out[name] = value
    return out


def check_node_parameters(
    name: str, cfg: TwinConfig, ros_args: Sequence[str], fqn: str | None = None
) -> dict[str, Any]:
    """Check what rcl would give twin node ``name`` (see the module docstring).

    Args:
        name: ``pump``, ``dynamics``, ``hydro`` or ``recorder``.
        cfg: the loaded default config (its sections are the node's defaults).
        ros_args: the user's ROS arguments (after the node's default params files).
        fqn: the node's fully qualified name (default ``<namespace>/<name>``).

    Returns:
        The ``-p`` overrides, parsed (``parse_overrides``).

    Raises:
        ConfigError: naming the file (or ``-p name:=value``) and the key.
        InputError: a malformed ``--params-file`` / ``-p`` argument.
    """
    fqn = fqn or f"{cfg.topics.namespace.rstrip('/')}/{name}"
    own = node_parameter_types(name)
    every = {}
    for other in NODES:
        every.update(node_parameter_types(other))
    values: dict[str, Any] = {}
    origin: dict[str, str] = {}
    for _, _, defaults in _sections(name):
        for key, value in flatten(to_params(defaults(cfg))):
            values[key] = value
    sources = ros_sources(ros_args)
    params = [s for kind, s in sources if kind == "param"]
    overrides = parse_overrides(params, own)
    for kind, source in sources:
        if kind == "file":
            for key, body in _node_entries(read_params_file(source), source):
                if not _pattern(key).fullmatch(fqn):
                    continue
                exact = "*" not in key
                for pname, value in flatten(body):
                    value = _as_rcl(value, own.get(pname))
                    _check_one(pname, value, own, every, exact, source)
                    if pname in own:
                        values[pname], origin[pname] = value, source
        else:
            pname = source.partition(":=")[0]
            where = f"-p {source}"
            _check_one(pname, overrides[pname], own, every, True, where)
            values[pname], origin[pname] = overrides[pname], where
    for fname, cls, _ in _sections(name):
        mine = {k: values[k] for k, _, _ in leaf_fields(cls)}
        try:
            from_params(cls, nest_dotted(mine))
        except ConfigError as exc:
            raise exc.in_file(origin.get(exc.key or "", fname)) from None
    return overrides


def _check_one(
    pname: str, value: Any, own: dict[str, Any], every: dict[str, Any], exact: bool, where: str
) -> None:
    if pname not in own:
        if exact or pname not in every:
            close = difflib.get_close_matches(pname, list(own), n=1)
            what = "this node has no such parameter" if exact else "no twin node has it"
            hint = f"; did you mean '{close[0]}'?" if close else ""
            raise ConfigError(f"unknown parameter ({what}){hint}", file=where, key=pname)
        return
    tp = own[pname]
    if tp is float and type(value) is int:
        raise ConfigError(
            f"expected a floating-point number, got the integer {value!r} (write {value!r}.0: "
            "ROS keeps the type of the value)",
            file=where,
            key=pname,
        )
    if not _ros_type_ok(value, tp):
        raise ConfigError(f"expected {type_name(tp)}, got {value!r}", file=where, key=pname)
