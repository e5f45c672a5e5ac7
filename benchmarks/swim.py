"""Free swimming: the cost of a free-swimming step against a clamped step at the same mesh.

Target (issue 16): a free-swimming step costs at most 1.2 x a clamped step. Measured as a
ratio within one run: the two twins are stepped alternately, step by step, and each step's
**thread CPU time** is taken (``time.thread_time``: robust to other processes on a shared
machine, unlike wall time); the ratio is of the medians over the measured steps, after a
warm-up that compiles (or loads) the numba kernels and fills the wake to its bound
(``wake_max_rows``). Each step's water call is timed on its own too, so that the split
structure / water shows where any extra cost goes.

Pairs (default mesh, 300 kPa, 1 Hz):

* from rest: the free fish (surge, sway, yaw) against the clamped twin in still water;
* cruising: the free fish started at its cruising speed and let go after the start-up,
  against the clamped twin towed at that speed (both wakes then stream away behind).
"""

from __future__ import annotations

import dataclasses
import os
import time

import numpy as np

NAME = "swim"

#: the default fish's cruising speed at 300 kPa (docs/free_swimming.md), m/s
CRUISE_300_KPA = 0.0744


class _Timed:
    """A water model whose ``step`` calls are timed (thread CPU time)."""

    def __init__(self, inner):
        self.inner, self.cpu = inner, []

    def step(self, *args):
        c0 = time.thread_time()
        out = self.inner.step(*args)
        self.cpu.append(time.thread_time() - c0)
        return out

    def __getattr__(self, name):
        return getattr(self.inner, name)


def _pair(cfg, speed: float):
    from fishtail_twin.core.hydro.fish import FishHydro
    from fishtail_twin.core.swim.twin import SwimTwin
    from fishtail_twin.core.swim.water import SwimmingHydro
    from fishtail_twin.core.twin import Twin

    swim_cfg = dataclasses.replace(
        cfg,
        swim=dataclasses.replace(
            cfg.swim, initial_speed_m_s=speed, release_time_s=3.0 if speed else 0.0
        ),
    )
    free_water = _Timed(SwimmingHydro(cfg.robot, cfg.hydro))
    towed = dataclasses.replace(cfg.hydro, free_stream_speed_m_s=speed)
    clamped_water = _Timed(FishHydro(cfg.robot, towed))
    free = SwimTwin(swim_cfg, free_water)
    clamped = Twin(dataclasses.replace(cfg, hydro=towed), clamped_water)
    return (free, free_water), (clamped, clamped_water)


def _measure(cfg, speed: float, warm: int, steps: int) -> dict[str, float]:
    (free, fw), (clamped, cw) = _pair(cfg, speed)
    t_free, t_clamped = [], []
    for k in range(warm + steps):
        nf, nc = len(fw.cpu), len(cw.cpu)
        c0 = time.thread_time()
        free.step()
        c1 = time.thread_time()
        clamped.step()
        c2 = time.thread_time()
        if k >= warm:
            t_free.append((c1 - c0, sum(fw.cpu[nf:])))
            t_clamped.append((c2 - c1, sum(cw.cpu[nc:])))
    f, c = np.array(t_free), np.array(t_clamped)
    return {
        "free_ms": 1e3 * float(np.median(f[:, 0])),
        "clamped_ms": 1e3 * float(np.median(c[:, 0])),
        "free_water_ms": 1e3 * float(np.median(f[:, 1])),
        "clamped_water_ms": 1e3 * float(np.median(c[:, 1])),
        "ratio": float(np.median(f[:, 0]) / np.median(c[:, 0])),
        "speed": float(free.state.fish.qd[0]),
    }


def run(quick: bool = False) -> str:
    from fishtail_twin.config import load_config

    cfg = load_config()
    load0 = os.getloadavg()[0]
    t0 = time.perf_counter()
    warm, steps = (60, 60) if quick else (200, 200)
    rows = [
        ("from rest (still water)", _measure(cfg, 0.0, warm, steps)),
        (f"cruising at {CRUISE_300_KPA} m/s (towed)", _measure(cfg, CRUISE_300_KPA, warm, steps)),
    ]
    load1 = os.getloadavg()[0]
    lines = [
        "### Free-swimming step against a clamped step (panel method, default mesh)",
        "",
        f"300 kPa, 1 Hz, dt = {cfg.chain.dt_s * 1e3:g} ms; the two twins stepped alternately "
        f"in one process, medians of {steps} steps after {warm} warm-up steps, thread CPU "
        "time; 'water' is the water model's call within the step, the rest is the structure "
        "step, the coupling and the kinematics.",
        "",
        "| pair | free step [ms] | clamped step [ms] | free: water [ms] | clamped: water [ms] "
        "| ratio free / clamped | target |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, r in rows:
        ok = "met" if r["ratio"] <= 1.2 else "**not met**"
        lines.append(
            f"| {name} | {r['free_ms']:.2f} | {r['clamped_ms']:.2f} | {r['free_water_ms']:.2f} "
            f"| {r['clamped_water_ms']:.2f} | {r['ratio']:.3f} | <= 1.2 ({ok}) |"
        )
    lines += [
        "",
        f"Shared machine: load average {load0:.1f} at the start and {load1:.1f} at the end "
        f"({time.perf_counter() - t0:.0f} s for the suite); the ratio is taken within one run "
        "and in thread CPU time, which other processes inflate far less than wall time.",
    ]
    return "\n".join(lines)
