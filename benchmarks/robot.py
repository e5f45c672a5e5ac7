"""Benchmark ``robot``: ``fit`` of a synthetic robot with each water model, and
``launch --follow`` in real time.

**Fit.** The robot is the twin with stiffness x 1.15, damping x 0.80, pressure torque
x 1.12 and a pump lag of 40 ms (the twin's: 20 ms), a 250 kPa square wave at 1 Hz, 20 s,
its sensors noisy at 2 % of their signals and delayed as ``sensors.yaml`` says
(:func:`fishtail_twin.robot.synthetic.robot_config`; the recording is the offline sensor
model, which is what ``launch --sensors --record`` records, bit for bit:
tests/ros/test_sensors_stage.py). ``fit`` of the three scaled keys runs on a local Dask
cluster of 2 workers (``--jobs 2``), as the command does, with the stand-in water and
with the panel method, each against a recording made with the same water; then the lag
with the three, driven by the (logged, noise-free) pump command, with each water. Wall
time from the start of the engine to the result, numba warm-up included.

**Follow.** A 32 s recording of the twin's own parameters is replayed on ``/robot/...``
in real time (``fishtail-twin replay``) while ``launch --follow`` runs the twin beside it
for 22 s, with each water model: the largest lag behind the wall clock after the first
2 s (the start-up steps), and the residuals' RMS against the sensors' noise.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from fishtail_twin.config import load_config, load_named_section
from fishtail_twin.robot.fit import FitOptions, FitResult, Runner, fit
from fishtail_twin.robot.synthetic import robot_config, synthetic_recording
from fishtail_twin.sweep_engine import DaskEngine

NAME = "robot"

TRUTH = {
    "chain.stiffness_nm_per_rad*": 1.15,
    "chain.damping_nms_per_rad*": 0.80,
    "chain.torque_poly_coeffs*": 1.12,
}
LAG_S = 0.04
PUMP = {"waveform": "square", "amplitude_pa": 250000.0, "lag_time_constant_s": LAG_S}


def _fit(work: Path, water: str, keys: str, duration: float) -> tuple[dict, float, FitResult]:
    scale = {k.rstrip("*"): v for k, v in TRUTH.items()}
    config = robot_config(
        work / f"robot_{water}", scale=scale, noise_fraction=0.02, duration_s=duration,
        hydro={"model": water}, pump=PUMP,
    )  # fmt: skip
    robot = load_config(config)
    sensors = load_named_section("sensors", config)
    groups = ("pressure", "command", "joint_states", "wrench")
    rec = synthetic_recording(robot, sensors, duration, groups, water)
    twin = load_config(robot_config(work / f"twin_{water}", hydro={"model": water}))
    t0 = time.perf_counter()
    with Runner(DaskEngine(jobs=2)) as runner:
        res = fit(rec, twin, sensors, keys, FitOptions(water=water), runner)
    wall = time.perf_counter() - t0
    truth = {**TRUTH, "pump.lag_time_constant_s": LAG_S}
    rows = {}
    se = res.stats.std_error if res.stats is not None else [float("nan")] * len(res.params)
    for p, v, e in zip(res.params, res.values, se, strict=True):
        rows[p.key] = (float(v), float(e), truth[p.key])
    return rows, wall, res


def _follow(work: Path, follow_s: float, water: str) -> str:
    from fishtail_twin.config import config_variant
    from fishtail_twin.ros.launch import launch_twin

    config = config_variant(work / f"follow_config_{water}", hydro={"model": water})
    robot = work / f"robot_bag_{water}"
    r = launch_twin(config, follow_s + 10.0, record=str(robot), sensors=True, echo=False)
    if not r.ok:
        return f"- follow: not measured, the robot recording failed: {r.message}"
    remap = {
        "/fishtail/sensors/pressure": "/robot/pressure",
        "/fishtail/sensors/joint_states": "/robot/joint_states",
    }
    cmd = [sys.executable, "-m", "fishtail_twin", "replay", str(robot), "--topics", *remap,
           "--wait-for-subscribers", "60"]  # fmt: skip
    for a, b in remap.items():
        cmd += ["--remap", f"{a}:={b}"]
    player = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    lags: list[tuple[float, float]] = []
    try:
        from fishtail_twin.ros.launch import TwinLaunch

        with TwinLaunch(
            config,
            follow="/robot/pressure",
            follow_map={"joint_states": "/robot/joint_states"},
            record=str(work / f"followed_{water}"),
            echo=False,
        ) as twin:
            twin.start()
            twin.run_until(2.0)
            lag_start = twin.result.max_lag_s
            w0, s0 = time.monotonic(), twin.result.sim_time_s
            res = twin.run_until(follow_s, on_progress=lambda t: lags.append((time.monotonic(), t)))
            wall = time.monotonic() - w0
            ok, message = res.ok, res.message
    finally:
        player.terminate()
        player.communicate(timeout=30)
    if not ok:
        return f"- follow: the run failed: {message}"
    # lag after the start-up: how far sim time fell behind the wall clock of the first
    # progress after 2 s
    w_ref, t_ref = lags[0] if lags else (w0, s0)
    after = max((w - w_ref) - (t - t_ref) for w, t in lags) if lags else float("nan")
    rms = _residual_rms(work / f"followed_{water}")
    sigma = load_named_section("sensors", config).joint_states.noise_std_rad
    return (
        f"- follow ({water}, 3 node processes + the recorder, the robot replayed at 1x): "
        f"{follow_s - 2.0:g} s of sim time in {wall:.2f} s of wall time after the first 2 s "
        f"(real-time factor {(follow_s - s0) / wall:.3f}); largest lag behind the wall clock "
        f"{1e3 * max(after, 0.0):.0f} ms after the first 2 s ({1e3 * lag_start:.0f} ms in "
        f"them, the start-up steps); residual RMS of the joint angles "
        f"{', '.join(f'{1e3 * v:.2f}' for v in rms)} mrad against the sensor's noise "
        f"{1e3 * sigma:.2f} mrad"
    )


def _residual_rms(bag: Path) -> list[float]:
    from rclpy.serialization import deserialize_message

    from fishtail_twin.ros.bag.reader import BagReader
    from fishtail_twin.ros.recorder import import_message_type

    rows = []
    for m in BagReader(bag).messages(["/fishtail/residual/joint_states"]):
        msg = deserialize_message(m.data, import_message_type(m.type))
        t = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        if t > 2.0:
            rows.append(list(msg.position))
    return np.sqrt(np.mean(np.square(rows), axis=0)).tolist() if rows else []


def run(quick: bool = False) -> str:
    duration = 6.0 if quick else 20.0
    load0 = os.getloadavg()[0]
    three = ",".join(TRUTH)
    lines = [
        f"Synthetic robot, {duration:g} s, 2 % sensor noise (see benchmarks/robot.py); "
        "`fit` on a local Dask cluster of 2 workers (`--jobs 2`); wall time includes the "
        "engine's start and the numba warm-up.",
        "",
        "| water | keys | fitted | truth | error | standard error | within 2 SE | runs | wall s |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    with tempfile.TemporaryDirectory(prefix="fishtail_bench_robot_") as tmp:
        work = Path(tmp)
        with_lag = f"pump.lag_time_constant_s,{three}"  # driven by the command: no input noise
        cases = [("standin", three), ("panel", three), ("standin", with_lag), ("panel", with_lag)]
        for water, keys in cases:
            rows, wall, res = _fit(work, water, keys, duration)
            for i, (key, (v, se, truth)) in enumerate(rows.items()):
                lag = key.startswith("pump.")
                err = f"{1e3 * (v - truth):+.2f} ms" if lag else f"{100 * (v / truth - 1):+.2f} %"
                sef = f"{1e3 * se:.2f} ms" if lag else f"{100 * se / v:.2f} %"
                tail = f"| {res.runs} | {wall:.0f} |" if i == 0 else "| | |"
                lines.append(
                    f"| {water if i == 0 else ''} | `{key}` | {v:.5g} | {truth:g} | {err} | {sef} "
                    f"| {'yes' if abs(v - truth) <= 2 * se else '**no**'} {tail}"
                )
        lines += [""]
        for water in ("standin", "panel"):
            lines.append(_follow(work, 8.0 if quick else 22.0, water))
    lines += ["", f"_Load average (1 min) {load0:.1f} at the start, {os.getloadavg()[0]:.1f} "
              "at the end (2 cores)._"]  # fmt: skip
    return "\n".join(lines)
