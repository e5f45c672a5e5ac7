"""Writing run results: CSV time series, wake snapshots for plots, sweep tables."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["write_csv", "write_columns_csv", "wake_snapshot", "write_table"]

_UNITS = {
    "t": "t_s",
    "pressure_pa": "pressure_pa",
    "tip_y_m": "tip_y_m",
    "thrust_n": "thrust_n",
    "side_force_n": "side_force_n",
    "yaw_moment_nm": "yaw_moment_nm",
    "power_w": "power_w",
}


def write_csv(arrays: dict[str, np.ndarray], path: str | Path) -> Path:
    """Write a :class:`~fishtail_twin.core.twin.TwinRecord`'s arrays as a CSV with units."""
    path = Path(path)
    q = np.atleast_2d(arrays["q"])
    cols = [(_UNITS[k], arrays[k]) for k in _UNITS]
    cols[2:2] = [(f"q{i + 1}_rad", q[:, i]) for i in range(q.shape[1])]
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([name for name, _ in cols])
        for row in zip(*(c for _, c in cols), strict=True):
            w.writerow([f"{v:.9g}" for v in row])
    return path


def write_columns_csv(arrays: dict[str, np.ndarray], path: str | Path) -> Path:
    """Write time-series columns whose names carry their units (``x_m``, ``u_m_s``) as a
    CSV; a 2-D column ``q`` becomes ``q1_rad``, ``q2_rad``, ..."""
    path = Path(path)
    cols = []
    for name, values in arrays.items():
        v = np.asarray(values)
        if v.ndim == 2:
            cols += [(f"{name}{i + 1}_rad", v[:, i]) for i in range(v.shape[1])]
        else:
            cols.append(("t_s" if name == "t" else name, v))
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([name for name, _ in cols])
        for row in zip(*(c for _, c in cols), strict=True):
            w.writerow([f"{v:.9g}" for v in row])
    return path


def wake_snapshot(water: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray | None] | None:
    """(body panel corners (P,4,3), wake panel corners (W,4,3), wake strengths) or None."""
    if water is None or not hasattr(water, "panel_vertices"):
        return None
    body = np.asarray(water.panel_vertices())
    wake = (
        np.asarray(water.wake_vertices())
        if hasattr(water, "wake_vertices")
        else np.empty((0, 4, 3))
    )
    mu = np.asarray(water.wake_strengths()) if hasattr(water, "wake_strengths") else None
    return body, wake, mu


def write_table(rows: list[dict[str, Any]], out: str | Path, stem: str) -> list[Path]:
    """One row per case as ``<stem>.parquet`` and ``<stem>.csv`` (pyarrow); missing = null.

    Columns are the union of the rows' keys, in first-seen order.
    """
    import pyarrow as pa
    import pyarrow.csv
    import pyarrow.parquet

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    columns = list(dict.fromkeys(k for r in rows for k in r))
    table = pa.Table.from_pylist([{k: r.get(k) for k in columns} for r in rows])
    parquet, csv_path = out / f"{stem}.parquet", out / f"{stem}.csv"
    pyarrow.parquet.write_table(table, parquet)
    pyarrow.csv.write_csv(table, csv_path)
    return [parquet, csv_path]
