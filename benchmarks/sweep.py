"""Sweeps on Dask: scaling with 1 and 2 local workers, Dask's overhead per case, the paper's
study (7 pressures x 5 frequencies at the default mesh) as one command.

Protocol, all in one run so that the ratios share the machine's load:

1. Scaling: the same panel-method cases (default mesh) on a LocalCluster of 1 worker, then
   of 2. Each cluster is started and warmed up (numba kernels compiled or loaded) before the
   clock starts; the time is from submitting the cases to the last result.
2. Overhead per case, 1 worker: (sweep wall time - sum of the cases' own times) / cases,
   where a case's own time is :func:`fishtail_twin.core.sweep.run_spec` on the worker
   (config, water model, run, statistics). It covers scheduling, serialization and the
   transfer of the results (time series and wake) to the client. Also the round trip of a
   no-op task, Dask's floor.
3. The paper's study through :func:`fishtail_twin.sweep_engine.execute` with an empty
   cache, exactly what ``fishtail-twin sweep --pressures 0:300000:50000 --frequencies
   0.5,0.75,1,1.5,2 --jobs 2`` runs: wall time including the cluster's start and warm-up.
"""

from __future__ import annotations

import os
import statistics
import tempfile
import time

NAME = "sweep"

PAPER_PRESSURES = (0.0, 50e3, 100e3, 150e3, 200e3, 250e3, 300e3)
PAPER_FREQUENCIES = (0.5, 0.75, 1.0, 1.5, 2.0)


def _noop(x: int) -> int:
    return x


def _timed_run(engine, specs) -> tuple[float, list[dict]]:
    t0 = time.perf_counter()
    out = dict(engine.run(specs))
    return time.perf_counter() - t0, [out[i] for i in range(len(specs))]


def _physics(outcomes: list[dict]) -> list[dict]:
    from fishtail_twin.core.sweep import RESULT_KEYS

    return [{k: o["stats"][k] for k in RESULT_KEYS} for o in outcomes]


def run(quick: bool = False) -> str:
    from fishtail_twin.config import load_config
    from fishtail_twin.core.scenario import Case
    from fishtail_twin.core.sweep import Axis, expand_cases
    from fishtail_twin.core.sweep_cache import ResultCache
    from fishtail_twin.sweep_engine import DaskEngine, execute

    cfg = load_config()
    load0 = os.getloadavg()
    n, cycles = (4, 3) if quick else (8, 4)
    pressures = tuple(300e3 * (i + 1) / n for i in range(n))
    specs = [
        c.spec
        for c in expand_cases(cfg, [Axis("pump.amplitude_pa", pressures)], Case(cycles=cycles))
    ]
    walls, results, starts = {}, {}, {}
    for jobs in (1, 2):
        t0 = time.perf_counter()
        with DaskEngine(jobs=jobs) as engine:
            engine.prepare(specs)
            starts[jobs] = time.perf_counter() - t0
            walls[jobs], results[jobs] = _timed_run(engine, specs)
            if jobs == 1:
                t1 = time.perf_counter()
                engine.client.gather(engine.client.map(_noop, range(200), pure=False))
                noop_ms = 1e3 * (time.perf_counter() - t1) / 200
    task = [o["task_time_s"] for o in results[1]]
    overhead = (walls[1] - sum(task)) / n
    mean_task = statistics.mean(task)
    identical = _physics(results[1]) == _physics(results[2])

    grid = [
        Axis("pump.frequency_hz", PAPER_FREQUENCIES),
        Axis("pump.amplitude_pa", PAPER_PRESSURES),
    ]
    paper_cycles = 3 if quick else 6
    paper = expand_cases(cfg, grid, Case(cycles=paper_cycles))
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        with DaskEngine(jobs=2) as engine:
            done = execute(paper, engine, ResultCache(tmp))
        paper_s = time.perf_counter() - t0
    paper_task = sum(e["task_time_s"] for e in done["entries"].values())
    load1 = os.getloadavg()

    lines = [
        "### Sweeps on Dask (`fishtail-twin sweep`)",
        "",
        f"Panel method, default mesh, {n} pressures at {cfg.pump.frequency_hz:g} Hz, "
        f"{cycles} cycles each; LocalCluster workers of 1 thread; clusters started and "
        "warmed up before the clock starts.",
        "",
        "| workers | sweep wall [s] | sum of case times [s] | mean case [s] | case wall / CPU |"
        " speed-up vs 1 | start + warm-up [s] |",
        "|---|---|---|---|---|---|---|",
    ]
    for jobs in (1, 2):
        t = [o["task_time_s"] for o in results[jobs]]
        cpu = [o["task_cpu_s"] for o in results[jobs]]
        lines.append(
            f"| {jobs} | {walls[jobs]:.2f} | {sum(t):.2f} | {statistics.mean(t):.2f} | "
            f"{sum(t) / sum(cpu):.2f} | {walls[1] / walls[jobs]:.2f}x | {starts[jobs]:.1f} |"
        )
    lines += [
        "",
        "| quantity | measured | target |",
        "|---|---|---|",
        f"| Dask overhead per case, 1 worker (wall - case times) / cases | {1e3 * overhead:.1f} ms"
        f" = {100 * overhead / mean_task:.2f} % of a case | well under 1 % |",
        f"| round trip of a no-op task (Dask's floor) | {noop_ms:.2f} ms | - |",
        f"| 1 and 2 workers give identical numbers | {'yes' if identical else '**no**'} | yes |",
        f"| the paper's study: {len(PAPER_PRESSURES)} pressures x {len(PAPER_FREQUENCIES)} "
        f"frequencies ({len(paper)} cases, {paper_cycles} cycles, default mesh), --jobs 2, "
        f"incl. cluster start | {paper_s:.0f} s ({paper_task:.0f} s of case time, "
        f"{done['failed']} failed) | - |",
        "",
        f"The paper's study is `fishtail-twin sweep --pressures 0:300000:50000 --frequencies "
        f"0.5,0.75,1,1.5,2 --cycles {paper_cycles} --jobs 2` (on average "
        f"{paper_task / paper_s:.2f} cases ran at once). 'Case wall / CPU' is 1.0 when each "
        "case has a core to itself; above 1 the cases waited for the CPU. "
        f"Load average (1 min) {load0[0]:.1f} at the start, {load1[0]:.1f} at the end: "
        "the 2-core machine is shared, so the speed-up is below 2x whenever other work "
        "runs, and absolute times vary by up to ~2x between runs; the ratios above come from "
        "one run.",
    ]
    return "\n".join(lines)
