"""Offline coupled twin: real-time factor at the default mesh, and a 7-pressure sweep."""

from __future__ import annotations

import os
import time

NAME = "twin"


def run(quick: bool = False) -> str:
    from fishtail_twin.config import load_config
    from fishtail_twin.core.scenario import Case, run_case
    from fishtail_twin.core.sweep import run_sweep

    cfg = load_config()
    # Warm-up: compile the numba kernels (cached on disk) outside the measured runs.
    t0 = time.perf_counter()
    run_case(cfg, Case(cycles=3, water="panel"))
    warm = time.perf_counter() - t0
    cycles = 3 if quick else 10
    c0 = time.process_time()
    res = run_case(cfg, Case(cycles=cycles, water="panel"))
    cpu_s = time.process_time() - c0  # all of this process's threads
    s = res.stats
    per_step_ms = 1e3 * s["wall_time_s"] / s["steps"]
    cpu_ms = 1e3 * cpu_s / s["steps"]
    sim_s = s["steps"] * cfg.chain.dt_s
    pressures = [0, 50e3, 100e3, 150e3, 200e3, 250e3, 300e3]
    t0 = time.perf_counter()
    rows = run_sweep(cfg, pressures, [cfg.pump.frequency_hz], jobs=2, cycles=5, water="panel")
    sweep_s = time.perf_counter() - t0
    lines = [
        "### Offline coupled twin (panel method, default mesh)",
        "",
        "| quantity | measured | target |",
        "|---|---|---|",
        f"| real-time factor, {cycles} cycles at {cfg.pump.amplitude_pa / 1e3:.0f} kPa "
        f"| {s['real_time_factor']:.2f}x ({per_step_ms:.1f} ms per {cfg.chain.dt_s * 1e3:g} ms "
        f"step) | >= 4x (issue 10, idle machine) |",
        f"| the same run on CPU time: sim time / the process's CPU time | "
        f"{sim_s / cpu_s:.2f}x ({cpu_ms:.1f} ms CPU per step) | - |",
        f"| sweep 7 pressures x 5 cycles, --jobs 2 | {sweep_s:.1f} s | <= 60 s |",
        f"| first run incl. numba load/compile (3 cycles) | {warm:.1f} s | - |",
        "",
        f"Load average {os.getloadavg()[0]:.1f} (1 min) at the end, on 2 cores: on a "
        "shared machine the wall-clock factor is below an idle machine's; the CPU-time "
        "factor is what one free core would give (an idle machine's wall-clock factor is "
        "close to it, a little below: the process waits on nothing but its own work).",
        "",
        "Mean thrust of the sweep: "
        + ", ".join(
            f"{r['pressure_pa'] / 1e3:.0f} kPa: {r['mean_thrust_n'] * 1e3:.2f} mN" for r in rows
        ),
    ]
    return "\n".join(lines)
