"""The parameters ``fit`` identifies, in the key syntax of ``sweep --set``.

``KEY`` is ``section.field`` (a real scalar: its value is fitted, e.g.
``pump.lag_time_constant_s``), ``section.field[i]`` (one element of a real list) or
``section.field*`` (one factor on every element of a real list or scalar, e.g.
``chain.stiffness_nm_per_rad*``). The keys are checked against the config as the sweep
checks its axes (:func:`fishtail_twin.core.sweep_axes.check_axis`); the bounds come from
the field's declared range (``stiffness_nm_per_rad`` > 0: its factor > 0).
"""

from __future__ import annotations

import copy
import dataclasses
import math
import typing
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from fishtail_twin.config import CONFIG_FILES, Param
from fishtail_twin.core.sweep_axes import Axis, apply_axis, check_axis, parse_set
from fishtail_twin.errors import InputError

__all__ = ["FitParameter", "parse_keys", "apply_values"]


@dataclass(frozen=True)
class FitParameter:
    """One fitted key.

    Attributes:
        key: as given (``chain.stiffness_nm_per_rad*``).
        axis: the sweep axis it sets.
        start: its value in the base config (a factor of 1 for ``*``).
        lower, upper: bounds from the field's range (-inf / inf where it has none).
        scale: the size the optimizer normalises it by (|start|, or 1 for a start at 0).
    """

    key: str
    axis: Axis
    start: float
    lower: float
    upper: float
    scale: float


def _meta(section: str, path: Sequence[str]) -> Param:
    cls: Any = CONFIG_FILES[section][2]
    meta = Param()
    for part in path:
        f = {f.name: f for f in dataclasses.fields(cls)}[part]
        meta = f.metadata.get("param", Param())
        cls = typing.get_type_hints(cls)[part]
    return meta


def _bounds(meta: Param, base: Any, scale: bool) -> tuple[float, float]:
    lo = meta.gt if meta.gt is not None else meta.ge
    hi = meta.le
    if not scale:
        return (-math.inf if lo is None else lo), (math.inf if hi is None else hi)
    elems = base if isinstance(base, list) else [base]
    if lo is not None and lo >= 0 and all(v > 0 for v in elems):
        return 0.0, (math.inf if hi is None else hi / max(elems))
    return -math.inf, math.inf


def parse_keys(text: str, base: Mapping[str, dict]) -> list[FitParameter]:
    """``--params KEY[,KEY...]`` as fit parameters on the base config's
    ``ros__parameters`` mappings (section -> params).

    Raises:
        InputError: an empty list, a malformed or unknown key, a key given twice, or a
            key that is not real-valued.
    """
    keys = [k.strip() for k in text.split(",") if k.strip()]
    if not keys:
        raise InputError("--params: expected KEY[,KEY...], e.g. 'chain.stiffness_nm_per_rad*'")
    out: list[FitParameter] = []
    for key in keys:
        if "=" in key:
            raise InputError(f"--params {key}: give the key alone (fit finds its value)")
        try:
            axis = parse_set(f"{key}=1")
        except InputError:
            raise InputError(
                f"--params {key}: expected section.key, section.key[i] or section.key* "
                "(e.g. chain.stiffness_nm_per_rad*, pump.lag_time_constant_s)"
            ) from None
        axis = dataclasses.replace(axis, source=f"--params {key}")
        check_axis(base, axis)
        node: Any = base[axis.section]
        for part in axis.path:
            node = node[part]
        value = node[axis.index] if axis.index is not None else node
        if not axis.scale and not isinstance(value, float):
            raise InputError(
                f"--params {key}: {axis.key} is {type(value).__name__}-valued; fit takes real "
                "numbers (a factor on a list: KEY*, one element: KEY[i])"
            )
        for p in out:
            if p.axis.key == axis.key and (
                p.axis.scale
                or axis.scale
                or p.axis.index == axis.index
                or None in (p.axis.index, axis.index)
            ):
                what = "given twice" if p.axis.name == axis.name else f"overlaps {p.key}"
                raise InputError(f"--params {key}: {what} (each element once)")
        start = 1.0 if axis.scale else float(value)
        lo, hi = _bounds(_meta(axis.section, axis.path), node if axis.scale else value, axis.scale)
        out.append(FitParameter(key, axis, start, lo, hi, abs(start) if start else 1.0))
    return out


def apply_values(
    base: Mapping[str, dict], params: Sequence[FitParameter], values: Sequence[float] | np.ndarray
) -> dict[str, dict]:
    """A copy of the config mappings with every parameter set to its value."""
    config = copy.deepcopy(dict(base))
    for p, v in zip(params, values, strict=True):
        apply_axis(config, p.axis, float(v))
    return config
