"""Mesh study of the FE tables: joint angles at the largest force and a common pressure
against the mesh size (``fishtail-twin fe mesh-study``, written to docs/fe_mesh_study.md).
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np

from fishtail_twin.config import FeConfig, RobotConfig
from fishtail_twin.fe.geometry import mesh_tail
from fishtail_twin.fe.tables import run_table

__all__ = ["run_mesh_study", "write_mesh_study"]


def run_mesh_study(
    robot: RobotConfig,
    fe: FeConfig,
    sizes: list[float],
    pressure_pa: float,
    pressure_steps: int,
    order: int,
    progress=None,
) -> list[dict]:
    """One row per mesh size: dofs, angles at ``fe.tip_force_max_n`` and ``pressure_pa``."""
    rows = []
    for size in sizes:
        t0 = time.perf_counter()
        mesh = mesh_tail(robot, size, fe.mesh_grading)
        row = {"mesh_size_m": size, "elements": mesh.ne}
        for kind, top, steps in (
            ("tip_force", fe.tip_force_max_n, fe.tip_force_levels),
            ("pressure", pressure_pa, pressure_steps),
        ):
            levels = np.linspace(0.0, top, steps + 1)
            res = run_table(robot, fe, mesh, kind, levels, order, None, progress)
            row[kind] = {
                "load": res.load[-1],
                "theta_rad": np.asarray(res.theta[-1]).tolist(),
                "error": res.error,
                "newton_steps": res.stats.newton_steps,
            }
        from fishtail_twin.fe.tables import tail_problem

        row["dofs"] = tail_problem(robot, mesh, order, "tip_force").ndof
        row["seconds"] = time.perf_counter() - t0
        rows.append(row)
    return rows


def write_mesh_study(rows: list[dict], path: Path, command: str, order: int) -> Path:
    """A Markdown table with the change of each joint angle between successive meshes."""
    lines = [
        "# FE mesh study",
        "",
        f"Written by `{command}`. Order {order} (Taylor-Hood), netgen grading fixed; joint "
        "angles by the midline rule (fishtail_twin/fe/reduction.py). Criterion (issue 11): "
        "the angles at the largest force and pressure change by < 2 % between the two "
        "finest meshes.",
        "",
        "| maxh (m) | tets | dofs | load | theta_1..4 (mrad) | total (mrad) | change vs "
        "previous (max over joints) | time (s) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for kind, unit, scale in (("tip_force", "N", 1.0), ("pressure", "kPa", 1e-3)):
        prev = None
        for row in rows:
            r = row[kind]
            th = np.asarray(r["theta_rad"])
            change = "-"
            if prev is not None and r["error"] is None:
                change = f"{100 * np.max(np.abs(th - prev) / np.abs(th)):.2f} %"
            load = f"{kind} {r['load'] * scale:g} {unit}" + (
                " (Newton failed)" if r["error"] else ""
            )
            lines.append(
                f"| {row['mesh_size_m']:g} | {row['elements']} | {row['dofs']} | {load} | "
                + ", ".join(f"{1e3 * v:.2f}" for v in th)
                + f" | {1e3 * th.sum():.2f} | {change} | {row['seconds']:.0f} |"
            )
            prev = th
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path


def with_threads(fe: FeConfig, threads: int) -> FeConfig:
    """``fe`` with another TaskManager thread count."""
    return dataclasses.replace(fe, threads=threads)
