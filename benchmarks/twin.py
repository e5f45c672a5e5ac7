"""Offline coupled twin: real-time factor at the default mesh, and a 7-pressure sweep."""

from __future__ import annotations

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
    res = run_case(cfg, Case(cycles=cycles, water="panel"))
    s = res.stats
    per_step_ms = 1e3 * s["wall_time_s"] / s["steps"]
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
        f"step) | >= 2x |",
        f"| sweep 7 pressures x 5 cycles, --jobs 2 | {sweep_s:.1f} s | <= 60 s |",
        f"| first run incl. numba load/compile (3 cycles) | {warm:.1f} s | - |",
        "",
        "Mean thrust of the sweep: "
        + ", ".join(
            f"{r['pressure_pa'] / 1e3:.0f} kPa: {r['mean_thrust_n'] * 1e3:.2f} mN" for r in rows
        ),
    ]
    return "\n".join(lines)
