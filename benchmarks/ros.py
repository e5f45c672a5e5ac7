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

from benchmarks._ros_realtime import HEAD as REALTIME_HEAD
from benchmarks._ros_realtime import realtime_rows
from benchmarks._ros_splits import TABLE_HEAD, Run, measure, table
from fishtail_twin.config import config_variant, load_config
from fishtail_twin.core.scenario import make_water
from fishtail_twin.core.twin import Twin
from fishtail_twin.errors import FishtailError

NAME = "ros"


def _offline(config: Path, steps: int) -> float:
    cfg = load_config(config)
    twin = Twin(cfg, water=make_water(cfg, cfg.hydro.model))
    twin.step()  # compile / cache load and the first solve are start-up
    t0 = time.perf_counter()
    for _ in range(steps):
        twin.step()
    return (time.perf_counter() - t0) / steps


def run(quick: bool = False) -> str:
    duration = 1.0 if quick else 5.0
    # A domain of its own, so that no other twin on this machine (domain 0) joins in.
    domain = 1 + os.getpid() % 100
    load0 = os.getloadavg()[0]
    rows = []
    failed: list[str] = []
    bare_rows: list[str] = []
    runs: dict[str, tuple[Run, Run, Run]] = {}
    profiled: tuple[Run, Run] | None = None
    realtime: list[tuple[str, bool, str]] = []
    realtime_s = 10.0 if quick else 60.0
    with tempfile.TemporaryDirectory(prefix="fishtail_bench_ros_") as tmp:
        work = Path(tmp)
        for model in ("panel", "standin"):
            config = config_variant(work / f"config_{model}", hydro={"model": model})
            dt = load_config(config).chain.dt_s
            steps = int(round(duration / dt))
            try:
                off = _offline(config, steps)
                launched = measure(config, duration, record=work / f"bag_{model}", domain_id=domain)
                composed = measure(config, duration, composed=True, domain_id=domain)
                bare = measure(config, duration, domain_id=domain)  # no recorder
            except (FishtailError, RuntimeError) as exc:
                failed.append(f"- {model}: not measured, the run failed: {exc}")
                continue
            rows.append((model, dt, off, launched, composed))
            runs[model] = (launched, composed, bare)
            if model == "standin":  # the sections cost 20-40 us a step: runs of their own
                profiled = (
                    measure(config, duration, True, record=work / "bag_prof", domain_id=domain),
                    measure(config, duration, True, composed=True, domain_id=domain),
                )
            realtime.append(realtime_rows(config, model, realtime_s, domain))
            bare_rows.append(
                f"- {model}: 3 node processes without the recorder: {bare.wall * 1e3:.2f} ms/step, "
                f"RTF {bare.rtf:.2f}, messaging {1 - bare.physics / bare.wall:.0%}, "
                f"ROS {bare.overhead * 1e3:.2f} ms/step"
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
    for model, dt, off, launched, composed in rows:
        p_step, p_rtf, p_phys = launched.wall, launched.rtf, launched.physics
        c_step, c_rtf, c_phys = composed.wall, composed.rtf, composed.physics
        lines.append(
            f"| {model} | {off * 1e3:.2f} ({dt / off:.2f}) | {p_step * 1e3:.2f} | {p_rtf:.2f} | "
            f"{p_phys * 1e3:.2f} | {1 - p_phys / p_step:.0%} | {c_step * 1e3:.2f} | "
            f"{c_rtf:.2f} | {c_phys * 1e3:.2f} | {1 - c_phys / c_step:.0%} |"
        )
    lines += ["", *bare_rows] if bare_rows else []
    lines += _targets(runs, realtime, profiled)
    lines += _split_section(profiled)
    lines += [
        "",
        f"**Real-time mode**, {realtime_s:g} s, launched (3 node processes + the recorder), "
        "panel and stand-in water:",
        "",
        *REALTIME_HEAD,
        *(row for row, _, _ in realtime),
    ]
    lines += ["", *failed] if failed else []
    lines += [
        "",
        "The stand-in row shows the messaging cost alone (its physics is under 1 ms per "
        "step). The machine has 2 cores shared with other work, so timings vary by up to ~2x "
        "between runs; the physics and messaging columns come from the same run.",
        "",
        f"_Load average (1 min) {load0:.1f} at the start, {os.getloadavg()[0]:.1f} at the end "
        "(2 cores)._",
    ]
    return "\n".join(lines)


def _met(ok: bool) -> str:
    return "met" if ok else "**not met**"


def _targets(
    runs: dict[str, tuple[Run, Run, Run]],
    realtime: list[tuple[str, bool, str]],
    profiled: tuple[Run, Run] | None,
) -> list[str]:
    """The issue-10 targets that this suite measures, with their measured values."""
    rows: list[tuple[str, str, bool]] = []
    if "panel" in runs:
        launched, composed, _ = runs["panel"]
        rows += [
            ("launched (3 procs + recorder) >= 3x real time", f"{launched.rtf:.2f}x",
             launched.rtf >= 3),
            ("composed >= 3.5x real time", f"{composed.rtf:.2f}x", composed.rtf >= 3.5),
        ]  # fmt: skip
    if "standin" in runs:
        launched, composed, _ = runs["standin"]
        rows += [
            ("ROS per step, launched (stand-in) <= 1.0 ms", f"{launched.overhead * 1e3:.2f} ms",
             launched.overhead <= 1e-3),
            ("ROS per step, composed (stand-in) <= 0.5 ms", f"{composed.overhead * 1e3:.2f} ms",
             composed.overhead <= 0.5e-3),
        ]  # fmt: skip
    for run, limit in zip(profiled or (), (1e-3, 0.5e-3), strict=False):
        # A proxy of the wall-time targets that load inflates less: the CPU of every process
        # minus the physics' CPU, both from the same profiled run (which pays the sections'
        # ~50 us a step: an upper bound).
        cpu = run.overhead_cpu
        if cpu is not None:
            what = "composed" if run.composed else "launched"
            rows.append((f"(proxy) ROS CPU per step, {what} (stand-in) <= {limit * 1e3:g} ms",
                         f"{cpu * 1e3:.2f} ms (all processes)", cpu <= limit))  # fmt: skip
    if realtime:  # the first row: the default water model
        _, ok, summary = realtime[0]
        rows.append(("real time, default water: largest lag < 1 step, no report", summary, ok))
    head = ["", "| target (issue 10) | measured | |", "|---|---|---|"]
    return head + [f"| {what} | {value} | {_met(ok)} |" for what, value, ok in rows]


def _split_section(profiled: tuple[Run, Run] | None) -> list[str]:
    """Where the ROS time per step goes (the stand-in runs, whose physics is ~0.6 ms)."""
    if profiled is None:
        return []
    launched, composed = profiled
    return [
        "",
        "**Where the time per step goes** (stand-in water; ms per lockstep step; two more "
        "runs with the sections switched on, FISHTAIL_SPLITS=1, which costs some 20-40 us a "
        "step). Sections are the main thread's CPU time inside the nodes' callbacks "
        "(fishtail_twin/ros/splits.py): physics = the core calls; convert in = message to "
        "arrays; build msgs = arrays to messages (incl. the kinematics of the poses); "
        "publish = the rclpy publish calls (serialization and the hand-over to Fast DDS); "
        "executor = the node's main-thread CPU outside its callbacks (waits, takes, "
        "deserialization); middleware threads = its other threads' CPU (Fast DDS). "
        "In 'all, per step', wall and physics are wall time (physics: the nodes' own "
        "timers), 'ROS' = wall - physics; 'ROS CPU' = the CPU of every process minus the "
        "physics sections' CPU, which a loaded machine does not inflate.",
        "",
        *TABLE_HEAD,
        *table("launched", launched),
        *table("composed", composed),
    ]
