"""Node parameters driven by the config dataclasses of :mod:`fishtail_twin.config`.

:class:`ConfigParameters` declares one ROS parameter per dataclass field (nested dataclasses
become dotted names, as in the params files), reads the values given with
``--ros-args --params-file`` (the YAML files in ``msgs_config/`` are the only defaults) and
validates them through the dataclass, so a node refuses a bad value at start-up with the
same one-line :class:`~fishtail_twin.errors.ConfigError` text as ``load_config``. For a
mutable section, a change made at run time through the parameter services is validated the
same way in an ``on_set_parameters`` callback and refused with that text as the reason; an
accepted change is passed to ``on_change`` after it is set.
"""

from __future__ import annotations

import typing
from collections.abc import Callable
from typing import Any, Generic, TypeVar

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.exceptions import InvalidParameterTypeException, ParameterUninitializedException
from rclpy.node import Node
from rclpy.parameter import Parameter

from fishtail_twin.config import describe, flatten, from_params, leaf_fields, nest_dotted, to_params
from fishtail_twin.errors import ConfigError

__all__ = ["ConfigParameters", "parameter_type"]

C = TypeVar("C")

_SCALAR_TYPES = {
    float: Parameter.Type.DOUBLE,
    int: Parameter.Type.INTEGER,
    str: Parameter.Type.STRING,
    bool: Parameter.Type.BOOL,
}
_ARRAY_TYPES = {
    float: Parameter.Type.DOUBLE_ARRAY,
    int: Parameter.Type.INTEGER_ARRAY,
    str: Parameter.Type.STRING_ARRAY,
    bool: Parameter.Type.BOOL_ARRAY,
}


def parameter_type(annotation: Any) -> Parameter.Type:
    """The ROS parameter type of a config field annotation (scalars and tuples of them)."""
    if typing.get_origin(annotation) is tuple:
        return _ARRAY_TYPES[typing.get_args(annotation)[0]]
    return _SCALAR_TYPES[annotation]


def _plain(value: Any) -> Any:
    """Parameter value as a plain Python value (arrays -> lists)."""
    if isinstance(value, (str, bytes)) or value is None:
        return value
    try:
        return list(value)
    except TypeError:
        return value


class ConfigParameters(Generic[C]):
    """The parameters of one config section on a node.

    Args:
        node: the node to declare them on.
        cls: the config dataclass (e.g. :class:`~fishtail_twin.config.PumpConfig`).
        mutable: whether the values may change at run time (else they are read-only).
        on_change: called as ``on_change(new_config, changes)`` after an accepted change,
            with ``changes`` the changed top-level field names and new values.
        defaults: values for parameters that no params file gives (a node built from
            Python, such as the recorder of :func:`fishtail_twin.ros.recorder.record`);
            by default every value must come from ``--params-file``.

    Each parameter's descriptor carries the field's doc, unit and allowed range from the
    schema (:func:`fishtail_twin.config.describe`); the checks are the dataclass's.

    Raises:
        ConfigError: at construction, if a parameter is missing or has a bad value.
    """

    def __init__(
        self,
        node: Node,
        cls: type[C],
        *,
        mutable: bool = False,
        on_change: Callable[[C, dict[str, Any]], None] | None = None,
        defaults: C | None = None,
    ):
        self._node = node
        self._cls = cls
        self._on_change = on_change
        self._names: dict[str, Any] = {}
        initial = dict(flatten(to_params(defaults))) if defaults is not None else {}
        for name, tp, f in leaf_fields(cls):
            description, constraints = describe(f)
            descriptor = ParameterDescriptor(
                description=description,
                additional_constraints=constraints,
                read_only=not mutable,
            )
            value = initial.get(name, parameter_type(tp))
            try:
                node.declare_parameter(name, value, descriptor)
            except InvalidParameterTypeException:
                kind = parameter_type(tp).name.lower().replace("_", " ")
                raise ConfigError(
                    f"expected a {kind} value (write floats with a decimal point)", key=name
                ) from None
            self._names[name] = tp
        self.config: C = self._build({})
        if mutable:
            node.add_on_set_parameters_callback(self._validate)
            node.add_post_set_parameters_callback(self._apply)

    def _values(self) -> dict[str, Any]:
        values = {}
        for name in self._names:
            try:
                values[name] = _plain(self._node.get_parameter(name).value)
            except ParameterUninitializedException:
                raise ConfigError(
                    "missing parameter; start the node with --ros-args --params-file FILE",
                    key=name,
                ) from None
        return values

    def _build(self, changes: dict[str, Any]) -> C:
        values = self._values()
        values.update(changes)
        return from_params(self._cls, nest_dotted(values))

    def _own(self, params: list[Parameter]) -> dict[str, Any]:
        return {p.name: _plain(p.value) for p in params if p.name in self._names}

    def _validate(self, params: list[Parameter]) -> SetParametersResult:
        changes = self._own(params)
        if not changes:
            return SetParametersResult(successful=True)
        try:
            self._build(changes)
        except ConfigError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _apply(self, params: list[Parameter]) -> None:
        changes = self._own(params)
        if not changes:
            return
        self.config = self._build({})
        top = {name.split(".")[0] for name in changes}
        if self._on_change is not None:
            self._on_change(self.config, {k: getattr(self.config, k) for k in sorted(top)})
