"""Benchmark ``ros``: real-time factor of the launched twin and its messaging overhead.

For each water model (the panel method, and the strip-theory stand-in whose physics is so
cheap that the cost left is almost all messaging) it measures the wall time per step of:

* the offline twin (:class:`~fishtail_twin.core.twin.Twin`, same config, one process);
* the launched twin in lockstep: 3 node processes plus the recorder;
* the same launched in composed mode (one process, one executor, no recorder).

The messaging fraction is (launched - offline) / launched wall time per step: the
lockstep results are bit-identical to the offline twin (tests/ros/test_nodes.py), so
the difference is the cost of ROS messaging, serialization and scheduling. Start-up
(process launch, imports, discovery, numba cache load, first step) is excluded: the
launched rows time the run from ``run_until`` on, the offline row from its second step.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from fishtail_twin.config import load_config
from fishtail_twin.core.scenario import make_water
from fishtail_twin.core.twin import Twin
from fishtail_twin.errors import FishtailError
from fishtail_twin.ros.launch import TwinLaunch, config_variant

NAME = "ros"


def _offline(config: Path, steps: int) -> float:
    cfg = load_config(config)
    twin = Twin(cfg, water=make_water(cfg, cfg.hydro.model))
    twin.step()  # compile / cache load and the first solve are start-up
    t0 = time.perf_counter()
    for _ in range(steps):
        twin.step()
    return (time.perf_counter() - t0) / steps


def _launched(config: Path, duration: float, work: Path, **kw) -> tuple[float, float]:
    """(wall s per step, real-time factor), from a warm start (first second excluded)."""
    with TwinLaunch(config, **kw) as twin:
        twin.start()
        warm = twin.run_until(0.2)
        if not warm.ok:
            raise RuntimeError(warm.message)
        # run_until returns the same (updated) result object: keep the warm-up numbers.
        s0, w0, t0 = warm.steps, warm.wall_time_s, warm.sim_time_s
        res = twin.run_until(0.2 + duration)
        if not res.ok:
            raise RuntimeError(res.message)
    per_step = (res.wall_time_s - w0) / (res.steps - s0)
    return per_step, (res.sim_time_s - t0) / (res.wall_time_s - w0)


def run(quick: bool = False) -> str:
    duration = 1.0 if quick else 5.0
    rows = []
    failed: list[str] = []
    with tempfile.TemporaryDirectory(prefix="fishtail_bench_ros_") as tmp:
        work = Path(tmp)
        for model in ("panel", "standin"):
            config = config_variant(work / f"config_{model}", hydro={"model": model})
            dt = load_config(config).chain.dt_s
            steps = int(round(duration / dt))
            try:
                off = _offline(config, steps)
                proc, rtf_proc = _launched(config, duration, work, record=work / f"bag_{model}")
                comp, rtf_comp = _launched(config, duration, work, composed=True)
            except (FishtailError, RuntimeError) as exc:
                failed.append(f"- {model}: not measured, the run failed: {exc}")
                continue
            rows.append((model, dt, off, proc, rtf_proc, comp, rtf_comp))
    lines = [
        f"Lockstep, default config, {duration:g} s of sim time after a 0.2 s warm-up "
        f"(dt = {load_config().chain.dt_s:g} s). Real-time factor = sim time / wall time; "
        "messaging = "
        "(launched - offline) / launched, per step.",
        "",
        "| water model | offline ms/step | offline RTF | launched (3 procs + recorder) "
        "ms/step | RTF | messaging | composed ms/step | RTF | messaging |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for model, dt, off, proc, rtf_p, comp, rtf_c in rows:
        lines.append(
            f"| {model} | {off * 1e3:.2f} | {dt / off:.2f} | {proc * 1e3:.2f} | {rtf_p:.2f} | "
            f"{(proc - off) / proc:+.0%} | {comp * 1e3:.2f} | {rtf_c:.2f} | "
            f"{(comp - off) / comp:+.0%} |"
        )
    lines += ["", *failed] if failed else []
    lines += [
        "",
        "Targets (issue 5): launched RTF >= 2 with the default mesh; messaging <= 10 % of the "
        "step. The stand-in row isolates the messaging cost (its physics is under 1 ms/step). "
        "A negative messaging share means the launched twin beat the offline one (the pump "
        "and the hydro node work in parallel processes).",
    ]
    return "\n".join(lines)
