"""``fishtail-twin param list|get|set|dump``: ``ros2 param`` through the nodes' own
parameter services (rclpy's ``AsyncParameterClient``), so every check a node applies to a
change (:class:`fishtail_twin.ros.params.ConfigParameters`: ranges, cross-field rules,
read-only values) holds, and its refusal is the one-line error.

Output as ``ros2 param``: ``list`` prints ``NODE:`` and the names indented (``--param-type``:
with ``(type: double)``), ``get`` prints ``Double value is: 300000.0`` (``--hide-type``: the
value), ``set`` prints ``Set parameter successful``, ``dump`` prints the node's params file
(``NODE: ros__parameters: ...``, dotted names nested).

``set`` reads VALUE as YAML, as ros2 does (``200000`` is an integer, ``[1.0, 2.0]`` a list),
then matches it to the parameter's declared type: an integer for a double parameter is
taken as that double (the twin's params files convention, ``-p amplitude_pa:=200000``);
any other mismatch is refused here, naming both types, before the node is asked.
"""

from __future__ import annotations

import sys
from typing import Any

import yaml

from fishtail_twin.errors import InputError
from fishtail_twin.ros.cli_tools.graph import GraphSession, close_matches

__all__ = ["param_list", "param_get", "param_set", "param_dump", "coerce_value", "TYPE_NAMES"]

#: rcl_interfaces/ParameterType -> (ros2's type name, ``get``'s label)
TYPE_NAMES: dict[int, tuple[str, str]] = {
    0: ("not set", "Parameter not set."),
    1: ("boolean", "Boolean value is:"),
    2: ("integer", "Integer value is:"),
    3: ("double", "Double value is:"),
    4: ("string", "String value is:"),
    5: ("byte array", "Byte values are:"),
    6: ("boolean array", "Boolean values are:"),
    7: ("integer array", "Integer values are:"),
    8: ("double array", "Double values are:"),
    9: ("string array", "String values are:"),
}


class _Client:
    """A parameter client of one node, spun on the session's executor."""

    def __init__(self, s: GraphSession, node: str):
        from rclpy.parameter_client import AsyncParameterClient

        self.s = s
        self.node = s.node_name(node)
        if not s.spin_until(lambda: s.has_parameter_services(self.node), s.timeout_s):
            raise InputError(f"{self.node} has no parameter services")
        self.client = AsyncParameterClient(s.node, self.node)
        if not self.client.wait_for_services(timeout_sec=s.timeout_s):
            raise InputError(
                f"the parameter services of {self.node} did not answer within {s.timeout_s:g} s"
            )

    def call(self, future: Any, what: str) -> Any:
        if not self.s.spin_until(future.done, self.s.timeout_s):
            raise InputError(f"{self.node} did not answer {what} within {self.s.timeout_s:g} s")
        result = future.result()
        if result is None:
            raise InputError(f"{self.node}: {what} failed: {future.exception()}")
        return result

    def names(self) -> list[str]:
        return sorted(self.call(self.client.list_parameters(), "list_parameters").result.names)

    def describe(self, names: list[str]) -> list[Any]:
        return list(
            self.call(self.client.describe_parameters(names), "describe_parameters").descriptors
        )

    def values(self, names: list[str]) -> list[Any]:
        return list(self.call(self.client.get_parameters(names), "get_parameters").values)

    def known(self, name: str) -> None:
        names = self.names()
        if name not in names:
            raise InputError(f"{self.node} has no parameter {name!r}{close_matches(name, names)}")


def _python(value: Any) -> Any:
    """A ParameterValue as a plain Python value (arrays as lists)."""
    from rclpy.parameter import parameter_value_to_python

    v = parameter_value_to_python(value)
    return v.tolist() if hasattr(v, "tolist") else (list(v) if isinstance(v, tuple) else v)


def param_list(s: GraphSession, node: str | None = None, param_type: bool = False) -> None:
    """Print the parameters of ``node`` (or of every node with parameter services)."""
    nodes = [s.node_name(node)] if node else [n for n in s.nodes() if s.has_parameter_services(n)]
    for full in nodes:
        c = _Client(s, full)
        names = c.names()
        if not node and names:
            print(f"{full}:")
        types = {}
        if param_type and names:
            types = {d.name: TYPE_NAMES.get(d.type, ("unknown", ""))[0] for d in c.describe(names)}
        for name in names:
            print(f"  {name} (type: {types[name]})" if param_type else f"  {name}")


def param_get(s: GraphSession, node: str, name: str, hide_type: bool = False) -> Any:
    """Print one parameter, as ``ros2 param get``; returns its value."""
    c = _Client(s, node)
    c.known(name)
    (value,) = c.values([name])
    v = _python(value)
    label = TYPE_NAMES.get(value.type, ("unknown", "Unknown value:"))[1]
    if hide_type:
        print(v)
    else:
        print(label if v is None else f"{label} {v}")
    return v


def coerce_value(text: str, declared: int, name: str, node: str) -> Any:
    """VALUE (YAML text) as the declared parameter type (see the module docstring).

    Raises:
        InputError: a value of another type than the parameter's.
    """
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        value = text
    kind = TYPE_NAMES.get(declared, ("unknown", ""))[0]

    def refuse() -> InputError:
        return InputError(f"{name} of {node} is a {kind}; got {text!r}")

    scalar = {1: bool, 2: int, 3: float, 4: str}
    if declared in scalar:
        want = scalar[declared]
        if declared == 3 and isinstance(value, int) and not isinstance(value, bool):
            return float(value)
        if declared == 4 and not isinstance(value, str):
            return text  # ros2: a string parameter takes the text as given
        if type(value) is not want:
            raise refuse()
        return value
    arrays = {6: bool, 7: int, 8: float, 9: str}
    if declared in arrays:
        want = arrays[declared]
        if not isinstance(value, list):
            raise refuse()
        out = []
        for item in value:
            if want is float and isinstance(item, int) and not isinstance(item, bool):
                item = float(item)
            if type(item) is not want:
                raise refuse()
            out.append(item)
        return out
    raise InputError(f"{name} of {node} is a {kind} parameter; this tool does not set those")


def param_set(s: GraphSession, node: str, name: str, text: str) -> None:
    """Set one parameter through the node's service, as ``ros2 param set``.

    Raises:
        InputError: unknown parameter, wrong type, or the node refused (its reason).
    """
    from rclpy.parameter import Parameter

    c = _Client(s, node)
    c.known(name)
    (descriptor,) = c.describe([name])
    value = coerce_value(text, descriptor.type, name, c.node)
    (result,) = c.call(
        c.client.set_parameters([Parameter(name, value=value)]), "set_parameters"
    ).results
    if not result.successful:
        reason = f": {result.reason}" if result.reason else ""
        raise InputError(f"setting {name} of {c.node} failed{reason}")
    print("Set parameter successful" + (f": {result.reason}" if result.reason else ""))


def param_dump(s: GraphSession, node: str) -> dict[str, Any]:
    """Print the node's parameters as a params file, as ``ros2 param dump``; returns it."""
    c = _Client(s, node)
    names = c.names()
    tree: dict[str, Any] = {}
    for name, value in zip(names, c.values(names), strict=True):
        *parents, leaf = name.split(".")
        d = tree
        for p in parents:
            d = d.setdefault(p, {})
        d[leaf] = _python(value)
    doc = {c.node: {"ros__parameters": tree}}
    sys.stdout.write(yaml.safe_dump(doc, default_flow_style=False) + "\n")
    return doc
