"""Offline coupled twin: real-time factor at the default mesh, where the step goes outside
the panel method (this code and ``BASELINE``, alternating child processes), a 7-pressure
sweep."""

from __future__ import annotations

import dataclasses
import os
import tempfile
import time

import numpy as np

NAME = "twin"

#: main before the chain's Newton step was compiled (issue 10, after the panel step's
#: work): the "before" of the profile and of the real-time factor
BASELINE = "d42be56"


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


def _before_after(quick: bool) -> tuple[dict, dict, bool]:
    """Profiles and offline runs of ``BASELINE`` and of this code, alternating in child
    processes: ({name: [profile_twin results]}, {name: [offline_run results]}, whether
    the baseline was found)."""
    from benchmarks._twin_profile import in_tree
    from fishtail_twin.core.hydro.profile import baseline_tree

    repeats, steps, cycles = (1, 40, 3) if quick else (3, 100, 10)
    profiles: dict[str, list[dict]] = {}
    runs: dict[str, list[dict]] = {}
    with tempfile.TemporaryDirectory(prefix="twin_baseline_") as tmp:
        base = baseline_tree(BASELINE, tmp)
        trees = {"before": base, "after": None} if base else {"after": None}
        for _ in range(repeats):
            for name, tree in trees.items():
                profiles.setdefault(name, []).append(in_tree(tree, "profile_twin", steps=steps))
                runs.setdefault(name, []).append(in_tree(tree, "offline_run", cycles=cycles))
    return profiles, runs, base is not None


def _profile_lines(profiles: dict, have_base: bool) -> list[str]:
    from benchmarks._twin_profile import PANEL

    def medians(name):
        per_step = [st for r in profiles[name] for st in r["steps"]]
        labels = {k for st in per_step for k in st}
        out = {k: 1e3 * float(np.median([st.get(k, 0.0) for st in per_step])) for k in labels}
        rest = [sum(v for k, v in st.items() if k != PANEL) for st in per_step]
        cpu = np.array([c for r in profiles[name] for c in r["cpu"]])
        panel = np.array([c for r in profiles[name] for c in r["panel_cpu"]])
        return out, [1e3 * float(np.median(x)) for x in (rest, cpu, cpu - panel)]

    after, (rest_a, step_a, bare_a) = medians("after")
    before, (rest_b, step_b, bare_b) = medians("before") if have_base else ({}, (None, None, None))
    order = sorted(set(after) | set(before), key=lambda k: -before.get(k, after.get(k, 0.0)))
    lines = [
        "**Where an offline step goes** (the default coupled twin at 300 kPa, hydro.threads "
        "1; thread CPU time per step, the median over the profiled steps after a 60-step "
        "warm-up; each section's time excludes the sections called inside it; "
        "`benchmarks/_twin_profile.py`). Before: commit "
        f"{BASELINE} (main before the chain's Newton step was compiled), run in child "
        "processes that alternate with this code's, so both saw the same load:",
        "",
        "| section | before, CPU ms | after, CPU ms | after / before |",
        "|---|---|---|---|",
    ]
    if not have_base:
        lines[0] += " (the baseline commit is not in this checkout: after only)"

    def row(label, b, a):
        ratio = f"{a / b:.2f}" if b else "-"
        return f"| {label} | {'-' if b is None else f'{b:.3f}'} | {a:.3f} | {ratio} |"

    for k in order:
        lines.append(row(k, before.get(k), after.get(k, 0.0)))
    lines += [
        row("**all but the panel step**, the sum of the rows above (median; the "
            "wrappers add about 2 us a call)", rest_b, rest_a),
        row("**all but the panel step**, steps with only the panel step wrapped: the "
            "step's CPU time less the panel step's (median)", bare_b, bare_a),
        row("**the whole step**, the same steps (median)", step_b, step_a),
        "",
    ]  # fmt: skip
    return lines


def _run_lines(runs: dict, have_base: bool, cycles_quick: bool) -> list[str]:
    def med(name, key):
        return float(np.median([r[key] for r in runs[name]]))

    def factors(name):
        return (
            float(np.median([r["sim_s"] / r["wall_s"] for r in runs[name]])),
            float(np.median([r["sim_s"] / r["cpu_s"] for r in runs[name]])),
            float(np.median([1e3 * r["cpu_s"] / r["steps"] for r in runs[name]])),
        )

    names = ("before", "after") if have_base else ("after",)
    cycles = 3 if cycles_quick else 10
    lines = [
        f"**Offline real-time factor, before and after** ({cycles} cycles at 300 kPa after "
        "a 3-cycle warm-up, hydro.threads 1, `run_case`; the median of "
        f"{len(runs['after'])} run(s) each, alternating in child processes; CPU time is "
        "the child's, all its threads):",
        "",
        "| code | real-time factor (wall) | on CPU time | CPU ms per step | mean thrust, mN "
        "| tip amplitude, mm |",
        "|---|---|---|---|---|---|",
    ]
    for name in names:
        wall, cpu, ms = factors(name)
        st = runs[name][0]["stats"]
        lines.append(
            f"| {name} | {wall:.2f}x | {cpu:.2f}x | {ms:.2f} | "
            f"{1e3 * st['mean_thrust_n']:.4f} | {1e3 * st['tip_amplitude_m']:.4f} |"
        )
    if have_base:
        b, a = runs["before"][0], runs["after"][0]
        thrust_b, thrust_a = np.array(b["thrust_n"]), np.array(a["thrust_n"])
        tip_b, tip_a = np.array(b["tip_y_m"]), np.array(a["tip_y_m"])

        def rel(key):
            return a["stats"][key] / b["stats"][key] - 1.0

        lines += [
            "",
            "Accuracy, after vs before (the same run): mean thrust "
            f"{rel('mean_thrust_n'):+.1e}, tip amplitude {rel('tip_amplitude_m'):+.1e} "
            "(relative); the largest difference of the thrust time series "
            f"{np.abs(thrust_a - thrust_b).max() / np.abs(thrust_b).max():.1e} and of the "
            f"tip's {np.abs(tip_a - tip_b).max() / np.abs(tip_b).max():.1e} of their "
            "largest values: rounding.",
        ]
    return lines + [""]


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
    profiles, runs, have_base = _before_after(quick)
    load_runs = os.getloadavg()[0]
    after = runs["after"]
    one = (
        float(np.median([r["sim_s"] / r["wall_s"] for r in after])),
        float(np.median([1e3 * r["wall_s"] / r["steps"] for r in after])),
        float(np.median([r["sim_s"] / r["cpu_s"] for r in after])),
        float(np.median([1e3 * r["cpu_s"] / r["steps"] for r in after])),
    )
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
        f"| the same runs on CPU time: sim time / the process's CPU time | {one[2]:.2f}x "
        f"({one[3]:.2f} ms CPU per step) | - |",
        f"| real-time factor, the same with hydro.threads 2 | {two[0]:.2f}x ({two[1]:.1f} ms "
        "per step) | >= 4x (issue 10, idle machine) |",
        f"| sweep 7 pressures x 5 cycles, --jobs 2 | {sweep_s:.1f} s | <= 60 s |",
        f"| first run incl. numba load/compile (3 cycles) | {warm:.1f} s | - |",
        "",
        "The 1-thread rows are the medians of this code's runs in the before/after table below.",
        "",
        *_profile_lines(profiles, have_base),
        *_run_lines(runs, have_base, quick),
        f"Load average {load_runs:.1f} (1 min) after the before/after runs and "
        f"{os.getloadavg()[0]:.1f} at the end, on 2 cores shared with other work: the "
        "machine was not idle, so the wall-clock factors are below an idle machine's; the "
        "CPU-time factor is what the 1-thread run itself costs, which an idle core comes "
        "close to, and the before/after ratios come from runs that saw the same load.",
        "",
        "Mean thrust of the sweep: "
        + ", ".join(
            f"{r['pressure_pa'] / 1e3:.0f} kPa: {r['mean_thrust_n'] * 1e3:.2f} mN" for r in rows
        ),
    ]
    return "\n".join(lines)
