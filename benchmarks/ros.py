"""Benchmark ``ros``: real-time factor of the launched twin and its messaging overhead.

For each water model (the panel method, and the strip-theory stand-in whose physics is so
cheap that the cost left is almost all messaging) it measures the wall time per step of:

* the offline twin (:class:`~fishtail_twin.core.twin.Twin`, same config, one process);
* the launched twin in lockstep: 3 node processes plus the recorder;
* the same launched in composed mode (one process, one executor, no recorder).

The messaging share is 1 - physics / wall time per step, both from the same launched run:
the nodes time their own core calls (:mod:`fishtail_twin.ros.timing`). The lockstep
results are bit-identical to the offline twin (tests/ros/test_nodes.py), so the rest of
the step is ROS messaging, message conversion and scheduling. Start-up (process launch,
imports, discovery, numba cache load, first step) is excluded: the launched rows time
the run after a 0.2 s warm-up, the offline row from its second step.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

from fishtail_twin.config import config_variant, load_config
from fishtail_twin.core.scenario import make_water
from fishtail_twin.core.twin import Twin
from fishtail_twin.errors import FishtailError
from fishtail_twin.ros.launch import TwinLaunch

NAME = "ros"


def _offline(config: Path, steps: int) -> float:
    cfg = load_config(config)
    twin = Twin(cfg, water=make_water(cfg, cfg.hydro.model))
    twin.step()  # compile / cache load and the first solve are start-up
    t0 = time.perf_counter()
    for _ in range(steps):
        twin.step()
    return (time.perf_counter() - t0) / steps


def _launched(config: Path, duration: float, **kw) -> tuple[float, float, float]:
    """(wall s per step, real-time factor, physics s per step), after a 0.2 s warm-up.

    Physics per step is the mean time of the hydro node's water-model call plus the
    dynamics node's structure step (the two run one after the other in lockstep), as the
    nodes themselves measured it in this run.
    """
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
    res = twin.result  # after stop(): with the nodes' physics timings
    physics = 0.0
    for name in ("hydro", "dynamics"):
        st = res.nodes[name]
        if not st.physics_calls or st.physics_calls < 2:
            raise RuntimeError(f"the {name} node reported no physics timing")
        physics += st.physics_rest_s / (st.physics_calls - 1)
    per_step = (res.wall_time_s - w0) / (res.steps - s0)
    return per_step, (res.sim_time_s - t0) / (res.wall_time_s - w0), physics


def run(quick: bool = False) -> str:
    duration = 1.0 if quick else 5.0
    # A domain of its own, so that no other twin on this machine (domain 0) joins in.
    domain = 1 + os.getpid() % 100
    rows = []
    failed: list[str] = []
    bare_rows: list[str] = []
    with tempfile.TemporaryDirectory(prefix="fishtail_bench_ros_") as tmp:
        work = Path(tmp)
        for model in ("panel", "standin"):
            config = config_variant(work / f"config_{model}", hydro={"model": model})
            dt = load_config(config).chain.dt_s
            steps = int(round(duration / dt))
            try:
                off = _offline(config, steps)
                launched = _launched(
                    config, duration, record=work / f"bag_{model}", domain_id=domain
                )
                composed = _launched(config, duration, composed=True, domain_id=domain)
                bare = _launched(config, duration, domain_id=domain)  # no recorder
            except (FishtailError, RuntimeError) as exc:
                failed.append(f"- {model}: not measured, the run failed: {exc}")
                continue
            rows.append((model, dt, off, launched, composed))
            bare_rows.append(
                f"- {model}: 3 node processes without the recorder: {bare[0] * 1e3:.2f} ms/step, "
                f"RTF {bare[1]:.2f}, messaging {1 - bare[2] / bare[0]:.0%}"
            )
    lines = [
        f"Lockstep, default config, {duration:g} s of sim time after a 0.2 s warm-up "
        f"(dt = {load_config().chain.dt_s:g} s). RTF = sim time / wall time. Physics = the "
        "water-model call + the structure step per step, as the nodes timed them in the "
        "same run; messaging = 1 - physics / wall time per step (ROS transport, executor, "
        "message conversion, scheduling).",
        "",
        "| water model | offline ms/step (RTF) | launched, 3 procs + recorder: ms/step | RTF "
        "| physics ms | messaging | composed: ms/step | RTF | physics ms | messaging |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for model, dt, off, (p_step, p_rtf, p_phys), (c_step, c_rtf, c_phys) in rows:
        lines.append(
            f"| {model} | {off * 1e3:.2f} ({dt / off:.2f}) | {p_step * 1e3:.2f} | {p_rtf:.2f} | "
            f"{p_phys * 1e3:.2f} | {1 - p_phys / p_step:.0%} | {c_step * 1e3:.2f} | "
            f"{c_rtf:.2f} | {c_phys * 1e3:.2f} | {1 - c_phys / c_step:.0%} |"
        )
    lines += ["", *bare_rows] if bare_rows else []
    for model, _, _, (p_step, p_rtf, p_phys), _ in rows:
        if model == "panel":
            share = 1 - p_phys / p_step
            lines += [
                "",
                f"Default mesh, launched: RTF {p_rtf:.2f} (target >= 2: "
                f"{'met' if p_rtf >= 2 else 'not met'}), messaging {share:.0%} of the step "
                f"(target <= 10 %: {'met' if share <= 0.10 else 'not met'}).",
            ]
    lines += ["", *failed] if failed else []
    lines += [
        "",
        "Targets (issue 5): launched RTF >= 2 with the default mesh; messaging <= 10 % of the "
        "step. The stand-in row shows the messaging cost alone (its physics is under 1 ms "
        "per step). The machine has 2 cores shared with other work, so timings vary by up "
        "to ~2x between runs; the physics and messaging columns come from the same run.",
    ]
    return "\n".join(lines)
