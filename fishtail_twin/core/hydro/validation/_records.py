"""Record helpers shared by the validation cases (the ``validate --json`` shape)."""

from __future__ import annotations

from typing import Any, TypedDict

import numpy as np

__all__ = ["ValidationRecord", "record", "series"]


class ValidationRecord(TypedDict, total=False):
    """One validation result (``validate --json``); the first five keys are always there,
    the others are case-specific (``phase_error_deg``, ``ct``, ...; ``_series``: the time
    series for plots, not part of the JSON)."""

    case: str
    params: dict[str, Any]
    computed: float
    reference: float | None
    rel_error: float | None
    _series: dict[str, list[float]]


def record(
    case: str, params: dict, computed: float, reference: float | None, **extra: Any
) -> ValidationRecord:
    """One validation record: case, params, computed, reference, rel_error, extra keys."""
    rel = None if reference in (None, 0) else float(computed / reference - 1.0)
    out: dict[str, Any] = {
        "case": case,
        "params": params,
        "computed": float(computed),
        "reference": None if reference is None else float(reference),
        "rel_error": rel,
    }
    out.update(
        {k: (float(v) if isinstance(v, (float, np.floating)) else v) for k, v in extra.items()}
    )
    return ValidationRecord(**out)  # type: ignore[typeddict-item]  # the extra keys


def series(**arrays: Any) -> dict[str, list[float]]:
    """Time series for plots, under the record key ``_series`` (not part of the JSON)."""
    return {k: np.asarray(v, dtype=float).tolist() for k, v in arrays.items()}
