"""FE stage: both tables at the default and at the coarse test mesh; dofs, Newton steps,
time per Newton step (assembly + factorization + solve)."""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

NAME = "fe"
#: the coarse mesh the tests use (tests/fe/test_fe_tables.py): 3 + 3 rows, pressure to 90 kPa
COARSE_MESH_M = 0.015
COARSE_LEVELS = 3
COARSE_PRESSURE_PA = 9.0e4
SUMMARY = Path(__file__).resolve().parents[1] / "docs" / "fe" / "tables_summary.json"


def run(quick: bool = False) -> str:
    import dataclasses

    from fishtail_twin.config import load_config, load_named_section
    from fishtail_twin.fe.tables import run_tables

    cfg = load_config()
    fe = load_named_section("fe")
    rows = []
    coarse = dataclasses.replace(fe, tip_force_levels=COARSE_LEVELS, pressure_levels=COARSE_LEVELS)
    meshes = [("coarse (tests)", COARSE_MESH_M, coarse, COARSE_PRESSURE_PA)]
    if not quick:
        meshes.append(("default (fe.yaml)", fe.mesh_size_m, fe, fe.pressure_max_pa))
    load0 = os.getloadavg()[0]
    for label, size, settings, p_top in meshes:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            s, _ = run_tables(
                cfg.robot,
                settings,
                p_top,
                Path(tmp),
                size,
                fe.element_order,
                "fishtail-twin bench fe",
                vtu=False,
            )
            wall = time.perf_counter() - t0
        rows.append((label, size, s, wall))
    load1 = os.getloadavg()[0]
    if quick and SUMMARY.exists():  # the committed full run (docs/fe/), not re-measured
        s = json.loads(SUMMARY.read_text())
        rows.append(("default, committed run (docs/fe)", s["mesh_size_m"], s, s["wall_time_s"]))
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
        "are upper bounds of an idle machine's. The default-mesh pressure table runs to "
        f"fe.yaml pressure_max_pa = {fe.pressure_max_pa / 1e3:g} kPa, the tail's rated "
        "pressure below its ballooning limit (docs/fe_model.md). "
        "The coarse row is the tests' run (3 + 3 rows, pressure to 90 kPa). With --quick "
        "the default-mesh row is the committed run's own summary (docs/fe/"
        "tables_summary.json, machine load 5-8 during it), not a new measurement.",
    ]
    return "\n".join(lines)
