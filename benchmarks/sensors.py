"""Benchmark ``sensors``: what the sensors stage costs in lockstep, by where it runs.

Three launched lockstep runs (3 node processes + the recorder, the stand-in water whose
physics is so cheap that the messaging is most of a step, then the panel method), each
``duration`` s of sim time after a 0.2 s warm-up, interleaved and repeated:

* **off**: no sensors (the ground truth alone);
* **in the owning nodes** (the product, ``launch --sensors``): the pump node publishes
  the pressure sensor, the dynamics node the joint sensor, the hydro node the load cell,
  each right after the ground truth it comes from;
* **a node of its own** (``benchmarks/_sensors_node.py``): one more process subscribing
  to the ground truth and publishing the same three sensors with the same code.

The pump command (``sensors.yaml`` ``command``) is off in all three: a node of its own
could not see it. The recorder records every sensor topic in both placements. Cost per
step = the run's wall time per step (and CPU of every process per step: the nodes'
clocks, the recorder's and the sensors node's ``/proc``, the launcher's own) minus the
off run's, medians over the repeats.
"""

from __future__ import annotations

import dataclasses
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from benchmarks._ros_splits import Beside, Run, measure
from fishtail_twin.config import SECTIONS, config_variant, load_named_section, write_params_file
from fishtail_twin.ros.sensors import sensor_topics

NAME = "sensors"
ROOT = Path(__file__).resolve().parents[1]
VARIANTS = ("off", "nodes", "node")


def _config(work: Path, model: str) -> Path:
    out = config_variant(work / f"config_{model}", hydro={"model": model})
    sensors = load_named_section("sensors", out)
    off = dataclasses.replace(sensors, command=dataclasses.replace(sensors.command, enabled=False))
    write_params_file(off, out / "sensors.yaml", SECTIONS["sensors"].key)
    return out


def _run(variant: str, config: Path, duration: float, work: Path, domain: int) -> Run:
    bag = work / f"bag_{variant}_{time.monotonic_ns()}"
    if variant == "off":
        return measure(config, duration, record=bag, domain_id=domain)
    if variant == "nodes":
        return measure(config, duration, record=bag, domain_id=domain, sensors=True)
    topics = sensor_topics(load_named_section("sensors", config))
    node = Beside(
        "sensors node", [sys.executable, "-m", "benchmarks._sensors_node", str(config)], topics
    )
    return measure(config, duration, record=bag, domain_id=domain, beside=node)


def run(quick: bool = False) -> str:
    duration = 1.0 if quick else 8.0
    repeats = 1 if quick else 3
    domain = 1 + os.getpid() % 100
    load0 = os.getloadavg()[0]
    lines = [
        f"Lockstep, launched (3 node processes + the recorder), {duration:g} s of sim time "
        f"after a 0.2 s warm-up, {repeats} interleaved repeat(s), medians. Sensors: the "
        "pressure transducer, the joint sensor and the load cell (the pump command off). "
        "Cost = wall (CPU of every process) per step minus the run without sensors.",
        "",
        "| water | sensors | wall ms/step | RTF | CPU ms/step, all processes | cost, wall ms/step "
        "| cost, CPU ms/step |",
        "|---|---|---|---|---|---|---|",
    ]
    verdicts = []
    with tempfile.TemporaryDirectory(prefix="fishtail_bench_sensors_") as tmp:
        work = Path(tmp)
        for model in ("standin", "panel"):
            config = _config(work, model)
            runs: dict[str, list[Run]] = {v: [] for v in VARIANTS}
            for _ in range(repeats):
                for v in VARIANTS:
                    runs[v].append(_run(v, config, duration, work, domain))
            med = {
                v: (
                    statistics.median(r.wall for r in rs),
                    statistics.median(r.rtf for r in rs),
                    statistics.median(r.cpu_total for r in rs),
                )
                for v, rs in runs.items()
            }
            label = {"off": "off", "nodes": "in the owning nodes", "node": "a node of its own"}
            for v in VARIANTS:
                wall, rtf, cpu = med[v]
                dw = "" if v == "off" else f"{(wall - med['off'][0]) * 1e3:+.3f}"
                dc = "" if v == "off" else f"{(cpu - med['off'][2]) * 1e3:+.3f}"
                lines.append(
                    f"| {model} | {label[v]} | {wall * 1e3:.3f} | {rtf:.2f} | {cpu * 1e3:.3f} "
                    f"| {dw} | {dc} |"
                )
            cheaper = "owning nodes" if med["nodes"][2] <= med["node"][2] else "own node"
            verdicts.append(f"- {model}: the {cheaper} cost less CPU per step")
    lines += ["", *verdicts, "", f"_Load average (1 min) {load0:.1f} at the start, "
              f"{os.getloadavg()[0]:.1f} at the end (2 cores)._"]  # fmt: skip
    return "\n".join(lines)
