"""FE stage: both tables at the default and at the coarse test mesh; dofs, Newton steps,
time per Newton step (assembly + factorization + solve)."""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

NAME = "fe"
#: the coarse mesh the tests use (tests/fe/test_tables.py)
COARSE_MESH_M = 0.015


def run(quick: bool = False) -> str:
    import dataclasses

    from fishtail_twin.config import load_config, load_fe_config
    from fishtail_twin.fe.tables import run_tables

    cfg = load_config()
    fe = load_fe_config()
    rows = []
    meshes = [("coarse (tests)", COARSE_MESH_M)]
    if not quick:
        meshes.append(("default (fe.yaml)", fe.mesh_size_m))
    load0 = os.getloadavg()[0]
    for label, size in meshes:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            s, _ = run_tables(
                cfg.robot,
                dataclasses.replace(fe),
                cfg.pump.rated_pressure_pa,
                Path(tmp),
                size,
                fe.element_order,
                "fishtail-twin bench fe",
                vtu=False,
            )
            wall = time.perf_counter() - t0
        rows.append((label, size, s, wall))
    load1 = os.getloadavg()[0]
    lines = [
        "### FE tables (`fishtail-twin fe tables`, both tables, no VTU)",
        "",
        "| mesh | maxh (m) | tetrahedra | dofs | Newton steps (tip / pressure) | s per Newton "
        "step | pressure reached (kPa) | wall time (s) | target |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for label, size, s, wall in rows:
        per = s["newton_steps_per_table"]
        target = "<= 60 s" if "coarse" in label else "<= 600 s"
        lines.append(
            f"| {label} | {size:g} | {s['elements']} | {s['dofs']} | {per['tip_force']} / "
            f"{per['pressure']} | {s['seconds_per_newton_step']:.2f} | "
            f"{s['max_load_reached']['pressure'] / 1e3:.1f} | {wall:.0f} | {target} |"
        )
    lines += [
        "",
        f"Threads: {fe.threads} (NGSolve TaskManager). Machine load average "
        f"{load0:.1f} at the start and {load1:.1f} at the end (2 cores, shared): the times "
        "are upper bounds of an idle machine's. The pressure table stops where Newton fails "
        "(the chambers' ballooning limit, docs/fe_model.md), after its step bisections.",
    ]
    return "\n".join(lines)
