"""Offline coupled twin: real-time factor at the default mesh, and a 7-pressure sweep."""

from __future__ import annotations

import dataclasses
import os
import time

NAME = "twin"


def _timed(cfg, cycles: int) -> tuple[float, float, float, float]:
    """(wall-clock real-time factor, wall ms per step, CPU-time factor, CPU ms per step)
    of one offline run; CPU time is this process's, all its threads."""
    from fishtail_twin.core.scenario import Case, run_case

    c0 = time.process_time()
    res = run_case(cfg, Case(cycles=cycles, water="panel"))
    cpu_s = time.process_time() - c0
    s = res.stats
    sim_s = s["steps"] * cfg.chain.dt_s
    return (
        s["real_time_factor"],
        1e3 * s["wall_time_s"] / s["steps"],
        sim_s / cpu_s,
        1e3 * cpu_s / s["steps"],
    )


def run(quick: bool = False) -> str:
    from fishtail_twin.config import load_config
    from fishtail_twin.core.scenario import Case, run_case
    from fishtail_twin.core.sweep import run_sweep

    cfg = load_config()
    cfg2 = dataclasses.replace(cfg, hydro=dataclasses.replace(cfg.hydro, threads=2))
    # Warm-up: compile the numba kernels (cached on disk) outside the measured runs.
    t0 = time.perf_counter()
    run_case(cfg, Case(cycles=3, water="panel"))
    warm = time.perf_counter() - t0
    cycles = 3 if quick else 10
    one = _timed(cfg, cycles)
    two = _timed(cfg2, cycles)
    dt_ms = cfg.chain.dt_s * 1e3
    pressures = [0, 50e3, 100e3, 150e3, 200e3, 250e3, 300e3]
    t0 = time.perf_counter()
    rows = run_sweep(cfg, pressures, [cfg.pump.frequency_hz], jobs=2, cycles=5, water="panel")
    sweep_s = time.perf_counter() - t0
    lines = [
        "### Offline coupled twin (panel method, default mesh)",
        "",
        "| quantity | measured | target |",
        "|---|---|---|",
        f"| real-time factor, {cycles} cycles at {cfg.pump.amplitude_pa / 1e3:.0f} kPa, "
        f"hydro.threads 1 (default) | {one[0]:.2f}x ({one[1]:.1f} ms per {dt_ms:g} ms step) "
        "| >= 4x (issue 10, idle machine) |",
        f"| the same run on CPU time: sim time / the process's CPU time | {one[2]:.2f}x "
        f"({one[3]:.1f} ms CPU per step) | - |",
        f"| real-time factor, the same with hydro.threads 2 | {two[0]:.2f}x ({two[1]:.1f} ms "
        "per step) | >= 4x (issue 10, idle machine) |",
        f"| sweep 7 pressures x 5 cycles, --jobs 2 | {sweep_s:.1f} s | <= 60 s |",
        f"| first run incl. numba load/compile (3 cycles) | {warm:.1f} s | - |",
        "",
        f"Load average {os.getloadavg()[0]:.1f} (1 min) at the end, on 2 cores: on a "
        "shared machine the wall-clock factor is below an idle machine's; the CPU-time "
        "factor is what the 1-thread run itself costs, which an idle core comes close to.",
        "",
        "Mean thrust of the sweep: "
        + ", ".join(
            f"{r['pressure_pa'] / 1e3:.0f} kPa: {r['mean_thrust_n'] * 1e3:.2f} mN" for r in rows
        ),
    ]
    return "\n".join(lines)
