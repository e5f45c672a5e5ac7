"""Record helpers shared by the validation cases (the ``validate --json`` shape)."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["record", "series"]


def record(case: str, params: dict, computed: float, reference: float | None, **extra) -> dict:
    """One validation record: case, params, computed, reference, rel_error, extra keys."""
    rel = None if reference in (None, 0) else float(computed / reference - 1.0)
    out = {
        "case": case,
        "params": params,
        "computed": float(computed),
        "reference": None if reference is None else float(reference),
        "rel_error": rel,
    }
    out.update(
        {k: (float(v) if isinstance(v, (float, np.floating)) else v) for k, v in extra.items()}
    )
    return out


def series(**arrays: Any) -> dict[str, list[float]]:
    """Time series for plots, under the record key ``_series`` (not part of the JSON)."""
    return {k: np.asarray(v, dtype=float).tolist() for k, v in arrays.items()}
