"""Panel-method cost: step time vs N and N_w, numba vs NumPy, long-run cost, wake bound.

Protocol: every kernel is compiled (or loaded from numba's disk cache) on a tiny case
before anything is timed; the cold compile is measured on its own in a child process with
an empty ``NUMBA_CACHE_DIR``. Each timing is the median over repeated steps; the machine
is shared by several jobs, so repeated runs vary (up to 1.6x, docs/toolchain.md §8).

* step time vs body panels N: rectangular wings of growing lattice, full influence rebuild
  every step (as for a deforming body), 20 prescribed wake rows; exponent fitted on log-log;
* step time vs wake panels N_w: the default fish, free wake, wake_max_rows varied;
* numba vs the NumPy reference (:mod:`fishtail_twin.core.hydro.reference`);
* the default fish at 50 steps per tail-beat cycle: step cost in cycle 3 and cycle 20
  (target ratio <= 1.2, bounded by ``wake_max_rows``), 1 and 2 numba threads;
* what the wake bound costs in accuracy: mean thrust and side-force amplitude in cycle 2
  for wake_max_rows = 15, 30, 60, 100 (100 rows = 2 cycles, i.e. the whole wake). Longer
  free wakes of the tail beating in still water stay near the fin and, beyond about 1.5
  cycles of wake, have diverged (the solver then raises HydroError): the bound is also
  what keeps the free wake stable;
* where the default fish's step goes (:mod:`fishtail_twin.core.hydro.profile`), for this
  code and for the code before issue 10's optimization (``BASELINE``, unpacked from git
  into a temporary directory and run in child processes that alternate with this code's).
"""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

NAME = "hydro"

#: the last commit before issue 10's panel-step optimization (the profile's "before")
BASELINE = "c7abb51"

_COLD = """
import time, numpy as np
t0 = time.perf_counter()
from fishtail_twin.config import load_config
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.core.hydro.fish import FishHydro
cfg = load_config(); chain = Chain(cfg.robot, cfg.chain); w = FishHydro(cfg.robot, cfg.hydro)
z = np.zeros(4)
for k in range(3):
    w.step(chain.kinematics(ChainState(0.02 * k, z + 0.01 * k, z + 0.5, z, z, z)))
print(time.perf_counter() - t0)
"""


def _cold_compile_s() -> float:
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        out = subprocess.run(
            [sys.executable, "-c", _COLD], env=env, capture_output=True, text=True, check=True
        )
    return float(out.stdout.strip().splitlines()[-1])


def _fish(robot, hydro, chain, steps_per_cycle=50, freq=1.0, density="default"):
    from fishtail_twin.core.chain import ChainState
    from fishtail_twin.core.hydro.fish import FishHydro
    from fishtail_twin.core.hydro.profile import travelling_wave

    water = FishHydro(robot, hydro, density)

    def step(k: int):
        t = k / (steps_per_cycle * freq)
        q, qd, qdd = travelling_wave(t, freq)
        kin = chain.kinematics(ChainState(t, q, qd, qdd, qdd, np.zeros(4)))
        t0, c0 = time.perf_counter(), time.thread_time()
        loads = water.step(kin)
        step.cpu.append(time.thread_time() - c0)  # this thread's CPU time: robust to load
        return time.perf_counter() - t0, loads

    step.cpu = []
    return water, step


def _profile_section(quick: bool) -> list[str]:
    """The step's profile before and after (alternating child processes) and the step
    time at 1 and 2 threads."""
    from fishtail_twin.core.hydro.profile import baseline_tree, profile_in_tree

    repeats, steps = (1, 40) if quick else (3, 100)
    with tempfile.TemporaryDirectory(prefix="hydro_baseline_") as tmp:
        base = baseline_tree(BASELINE, tmp)
        trees = {"before": base, "after": None} if base else {"after": None}
        runs: dict[tuple[str, int], list[dict]] = {}
        for _ in range(repeats):
            for threads in (1, 2):
                for name, tree in trees.items():
                    runs.setdefault((name, threads), []).append(
                        profile_in_tree(tree, threads, steps)
                    )
    load = os.getloadavg()

    def merged(name, threads, key):
        return [x for r in runs[(name, threads)] for x in r[key]]

    def section_medians(name):
        per_step = merged(name, 1, "steps")
        labels = {k for st in per_step for k in st}
        return {k: 1e3 * float(np.median([st.get(k, 0.0) for st in per_step])) for k in labels}

    after = section_medians("after")
    before = section_medians("before") if base else {}
    order = sorted(set(after) | set(before), key=lambda k: -before.get(k, after.get(k, 0.0)))
    lines = [
        "**Where the step goes** (default fish, 50 steps per cycle, 1 thread; thread CPU "
        "time per step, the median over "
        f"{repeats} x {steps} steps after a 60-step warm-up; each section's time excludes "
        "the sections called inside it; `fishtail_twin.core.hydro.profile`). Before: commit "
        f"{BASELINE} (issue 9, before issue 10), run in child processes that alternate "
        "with this code's, so both saw the same load:",
        "",
        "| section | before, CPU ms | after, CPU ms | after / before |",
        "|---|---|---|---|",
    ]
    if not base:
        lines[0] += " (the baseline commit is not in this checkout: after only)"
    for k in order:
        b, a = before.get(k), after.get(k, 0.0)
        ratio = f"{a / b:.2f}" if b else "-"
        lines.append(f"| {k} | {'-' if b is None else f'{b:.2f}'} | {a:.2f} | {ratio} |")
    lines += [
        "",
        "**The step** (same runs; wall time is what a caller waits, thread CPU time what "
        "the step itself costs on a shared machine; with 2 threads the CPU column is the "
        "calling thread's only):",
        "",
        "| threads | before: CPU ms, median (min) | before: wall ms | after: CPU ms, median "
        "(min) | after: wall ms, median (min) | after / before (CPU) | target (idle machine) |",
        "|---|---|---|---|---|---|---|",
    ]
    for threads, target in ((1, "<= 5 ms"), (2, "<= 4 ms")):
        cells = []
        meds = {}
        for name in ("before", "after"):
            if name not in trees:
                cells += ["-", "-"]
                continue
            cpu = 1e3 * np.array(merged(name, threads, "cpu"))
            wall = 1e3 * np.array(merged(name, threads, "wall"))
            meds[name] = float(np.median(cpu))
            cells += [
                f"{np.median(cpu):.2f} ({cpu.min():.2f})",
                f"{np.median(wall):.2f} ({wall.min():.2f})",
            ]
        ratio = f"{meds['after'] / meds['before']:.2f}" if len(meds) == 2 else "-"
        lines.append(f"| {threads} | " + " | ".join(cells) + f" | {ratio} | {target} |")
    lines += [
        "",
        f"Load average {load[0]:.1f} (1 min) at the end of these runs, on 2 cores shared "
        "with other work: the machine was not idle, so wall times (and the 2-thread rows "
        "most) are above an idle machine's; the CPU columns and the ratios are the numbers "
        "to compare.",
        "",
    ]
    return lines


def _wing_step_ms(
    n_chord: int, n_span: int, rows: int = 20, repeats: int = 15
) -> tuple[int, float]:
    from fishtail_twin.core.hydro.shapes import rectangular_wing
    from fishtail_twin.core.hydro.solver import PanelSolver, StepInput

    mesh = rectangular_wing(1.0, 6.0, n_chord, n_span)
    solver = PanelSolver(mesh, rho=1000.0, free_stream=(-1.0, 0, 0), free_wake=False)
    wake, times = None, []
    zero = np.zeros_like(mesh.vertices)
    for k in range(rows + repeats):
        vel = zero.copy()
        vel[:, 1] = 0.1 * np.cos(0.3 * k)
        t0 = time.perf_counter()
        wake = solver.solve(StepInput(0.05 * k, mesh.vertices, vel), wake).wake
        if k >= rows:
            times.append(time.perf_counter() - t0)
    return mesh.n_panels, 1e3 * float(np.median(times))


def _fit(x, y) -> float:
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def _numpy_ratio() -> list[str]:
    from fishtail_twin.core.hydro import _kernels as K
    from fishtail_twin.core.hydro import _velocity_kernels as VK
    from fishtail_twin.core.hydro.reference import (
        influence_matrices_numpy,
        segment_velocity_numpy,
    )
    from fishtail_twin.core.hydro.shapes import rectangular_wing

    mesh = rectangular_wing(1.0, 6.0, 10, 20)
    c = mesh.corners()
    pd = np.empty((c.shape[0], 8))
    K.panel_data(c, pd)
    pts = np.ascontiguousarray(pd[:, :3])
    n = mesh.n_panels
    s, d = np.empty((n, n)), np.empty((n, n))
    groups = np.full(n, -1)

    def best(fn, reps=5):
        out = []
        for _ in range(reps):
            t0 = time.perf_counter()
            fn()
            out.append(time.perf_counter() - t0)
        return min(out)

    t_nb = best(lambda: K.influence_matrices(c, pd, pts, True, 5.0, groups, s, d))
    t_np = best(lambda: influence_matrices_numpy(c, pd, pts, True, 5.0), reps=2)
    rng = np.random.default_rng(0)
    ends = rng.normal(size=(800, 2, 3))
    gam, core = rng.normal(size=800), np.full(800, 0.01)
    p = rng.normal(size=(400, 3))
    v = np.empty_like(p)
    t_nb2 = best(lambda: VK.segment_velocity(ends, gam, core, p, 1e30, v))
    t_np2 = best(lambda: segment_velocity_numpy(ends, gam, core, p), reps=2)
    return [
        f"| influence matrices (source + doublet), N = {n} | {1e3 * t_nb:.2f} | "
        f"{1e3 * t_np:.1f} | {t_np / t_nb:.0f}x |",
        f"| vortex segments, 800 segments x 400 points | {1e3 * t_nb2:.2f} | "
        f"{1e3 * t_np2:.1f} | {t_np2 / t_nb2:.0f}x |",
    ]


def run(quick: bool = False) -> str:
    import numba

    from fishtail_twin.config import load_config
    from fishtail_twin.core.chain import Chain
    from fishtail_twin.errors import HydroError

    cfg = load_config()
    chain = Chain(cfg.robot, cfg.chain)
    cold = _cold_compile_s()
    t0 = time.perf_counter()
    _wing_step_ms(3, 3, rows=2, repeats=1)
    _fish(cfg.robot, cfg.hydro, chain)[1](0)
    warm = time.perf_counter() - t0
    threads0 = cfg.hydro.threads
    profile = _profile_section(quick)
    lines = [
        "### Panel method (fishtail_twin.core.hydro)",
        "",
        f"Cold numba compile + first 3 fish steps (empty cache, child process): {cold:.1f} s; "
        f"warm start (disk cache) {warm:.2f} s. Threads (numba and BLAS): {threads0} "
        f"(hydro.yaml) unless stated; NUMBA_NUM_THREADS = {numba.config.NUMBA_NUM_THREADS}.",
        "",
        *profile,
        "**Step time vs body panels N** (wing lattices, full rebuild each step, 20 wake rows "
        "prescribed):",
        "",
        "| N | ms/step |",
        "|---|---|",
    ]
    lattices = (
        [(4, 10), (6, 16), (8, 24), (12, 30)]
        if quick
        else [(4, 10), (6, 16), (8, 24), (12, 30), (16, 36)]
    )
    ns, ms = [], []
    for nc, nsp in lattices:
        n, t = _wing_step_ms(nc, nsp)
        ns.append(n)
        ms.append(t)
        lines.append(f"| {n} | {t:.1f} |")
    lines += ["", f"Fitted exponent: time ~ N^{_fit(ns, ms):.2f}.", ""]

    # ---- N_w at the default fish
    lines += [
        "**Step time vs wake panels N_w** (default fish, free wake, 50 steps/cycle, median "
        "of the steps after the wake is full):",
        "",
        "| wake_max_rows | N_w | ms/step |",
        "|---|---|---|",
    ]
    nws, tws = [], []
    for rows in [15, 60] if quick else [15, 30, 45, 60, 90]:
        hyd = dataclasses.replace(cfg.hydro, wake_max_rows=rows)
        water, step = _fish(cfg.robot, hyd, chain)
        try:
            times = [step(k)[0] for k in range(rows + 20)]
        except HydroError as exc:
            lines.append(f"| {rows} | - | diverged: {exc} |")
            continue
        t_med = 1e3 * float(np.median(times[rows:]))
        nw = water.wake.mu.size
        nws.append(nw)
        tws.append(t_med)
        lines.append(f"| {rows} | {nw} | {t_med:.1f} |")
    lines += [
        "",
        f"Fitted exponent: time ~ N_w^{_fit(nws, tws):.2f} (N = {water.n_panels} body panels).",
        "",
    ]

    # ---- long run: cycle 20 vs cycle 3, threads
    lines += [
        "**Default fish, 50 steps per cycle** (hydro.yaml: "
        f"{water.n_panels} panels, wake_max_rows = {cfg.hydro.wake_max_rows}, free wake):",
        "",
        "| threads | ms/step, cycle 3: median (min) | cycle 20: median (min) | ratio of medians "
        "(of minima) | CPU ms/step of this thread, median (min) | target |",
        "|---|---|---|---|---|---|",
    ]
    cycles = 8 if quick else 20
    for nthreads in sorted({1, min(2, numba.config.NUMBA_NUM_THREADS)}):
        hyd = dataclasses.replace(cfg.hydro, threads=nthreads)
        _, step = _fish(cfg.robot, hyd, chain)
        times = [step(k)[0] for k in range(cycles * 50)]
        a, b = np.array(times[100:150]), np.array(times[(cycles - 1) * 50 :])
        c3, cl = 1e3 * float(np.median(a)), 1e3 * float(np.median(b))
        m3, ml = 1e3 * float(a.min()), 1e3 * float(b.min())
        cpu = 1e3 * np.array(step.cpu[100:])
        cpu_note = f"{np.median(cpu):.1f} ({cpu.min():.1f})" if nthreads == 1 else "-"
        lines.append(
            f"| {nthreads} | {c3:.1f} ({m3:.1f}) | {cl:.1f} ({ml:.1f}), cycle {cycles} | "
            f"{cl / c3:.2f} ({ml / m3:.2f}) | {cpu_note} | <= 10 ms, ratio <= 1.2 |"
        )
    _fish(cfg.robot, cfg.hydro, chain)  # back to the configured threads

    # ---- accuracy of the wake bound
    lines += [
        "",
        "The work per step is constant once the wake is full (wake_max_rows steps), so "
        "differences between cycles are the shared machine's load; the minima are the "
        "least disturbed steps.",
        "",
        "**What the wake bound costs** (default fish, cycle 2; 100 rows keep the whole wake):",
        "",
        "| wake_max_rows | mean thrust, N | side-force amplitude, N | vs 100 rows |",
        "|---|---|---|---|",
    ]
    results = {}
    for rows in [30, 100] if quick else [15, 30, 60, 100]:
        hyd = dataclasses.replace(cfg.hydro, wake_max_rows=rows)
        _, step = _fish(cfg.robot, hyd, chain)
        try:
            loads = [step(k)[1] for k in range(2 * 50 + 1)]
        except HydroError as exc:
            lines.append(f"| {rows} | diverged: {exc} | - | - |")
            continue
        last = loads[50 + 1 :]
        thrust = float(np.mean([ld.force[0] for ld in last]))
        side = float(np.ptp([ld.force[1] for ld in last]) / 2)
        results[rows] = (thrust, side)
    ref = results.get(100, (float("nan"), float("nan")))
    for rows, (thrust, side) in results.items():
        lines.append(
            f"| {rows} | {thrust:.4f} | {side:.4f} | thrust {100 * (thrust / ref[0] - 1):+.1f} %, "
            f"side {100 * (side / ref[1] - 1):+.1f} % |"
        )
    # ---- the cost of accuracy: finer meshes
    from fishtail_twin.core.studies import scale_mesh

    lines += [
        "",
        "**The cost of accuracy** (mesh scale: every panel count of hydro.yaml times s; "
        "cycle 2; the convergence of the loads is in docs/mesh_convergence_notes.md):",
        "",
        "| mesh scale | panels | mean thrust, N | side-force amplitude, N | ms/step | "
        "CPU ms/step | vs scale 1 (CPU) |",
        "|---|---|---|---|---|---|---|",
    ]
    base = None
    for scale in (1.0, 1.5) if quick else (1.0, 1.5, 2.0):
        cfg_s = scale_mesh(cfg, scale)
        water, step = _fish(cfg_s.robot, cfg_s.hydro, chain)
        out = [step(k) for k in range(2 * 50 + 1)]
        last = [ld for _, ld in out[51:]]
        thrust = float(np.mean([ld.force[0] for ld in last]))
        side = float(np.ptp([ld.force[1] for ld in last]) / 2)
        ms = 1e3 * float(np.median([t for t, _ in out[51:]]))
        cpu = 1e3 * float(np.median(step.cpu[51:]))
        base = base or cpu
        lines.append(
            f"| {scale:g} | {water.n_panels} | {thrust:.4f} | {side:.4f} | {ms:.1f} | {cpu:.1f} "
            f"| {cpu / base:.2f}x |"
        )
    # ---- numba vs numpy
    lines += [
        "",
        "**numba kernels vs the NumPy reference** (same formulas, best of repeats):",
        "",
        "| kernel | numba, ms | NumPy, ms | speed-up |",
        "|---|---|---|---|",
        *_numpy_ratio(),
        "",
        "Motion: travelling wave q_i = A_i sin(2 pi t - 0.5 i), A = (0.08, 0.12, 0.16, 0.2) rad "
        "(tip swing +-5.3 cm), 1 Hz, still water. The Ptera Software comparison is the "
        "`ptera` suite.",
    ]
    return "\n".join(lines)
