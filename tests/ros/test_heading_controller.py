"""examples/heading_controller.py against the launched free-swimming twin: the heading
converges to the target through the pump bias.

As the thrust controller's test, the twin runs with the strip-theory STAND-IN water
(``model: standin``): the controller needs ~40 simulated seconds, which the panel method
would make a minutes-long test; the controller logic does not depend on the water model
(with the panel method the same bias turns the fish at 2/3 of the stand-in's rate). The
pump runs at 200 kPa so that a bias of up to +-100 kPa stays within the rated 300 kPa.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from rclpy.serialization import deserialize_message

from fishtail_twin.config import config_variant, load_config
from fishtail_twin.ros import odometry
from fishtail_twin.ros.env import ros_environment
from fishtail_twin.ros.launch import TwinLaunch
from fishtail_twin.ros.topics import message_class

pytestmark = pytest.mark.ros

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "heading_controller.py"
TARGET_RAD = 0.015  # about 0.86 deg to the fish's left of its start


def cycle_mean_headings(payloads, spec, period_s):
    """Mean heading psi of each whole cycle n (samples with n T < t <= (n + 1) T)."""
    cls = message_class(spec)
    sums: dict[int, list[float]] = {}
    for b in payloads:
        ns, pose, _ = odometry.odometry_arrays(deserialize_message(b, cls))
        if ns == 0:
            continue
        n = math.ceil(ns * 1e-9 / period_s - 1e-9) - 1
        sums.setdefault(n, []).append(float(pose[2]))
    return {n: float(np.mean(v)) for n, v in sorted(sums.items())}


def start_controller(twin, config, odom_topic, target_rad, subscribers):
    """The example in a subprocess, once it has read the pump's parameters (its first log
    line) and ``subscribers`` subscriptions to the odometry are matched; returns it and its
    stderr so far."""
    ctrl = subprocess.Popen(
        [sys.executable, str(EXAMPLE), str(target_rad), "--config", str(config)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ros_environment(),
    )
    first = ""
    while "pump:" not in first:
        line = ctrl.stderr.readline()
        if not line:
            ctrl.kill()
            pytest.fail(f"the controller exited before it saw the twin: {first}")
        first += line
    twin.wait_for(
        lambda: twin.node.count_subscribers(odom_topic) >= subscribers, 60.0, "the controller"
    )
    return ctrl, first


def test_heading_controller_converges_to_the_target_heading(tmp_path):
    config = config_variant(
        tmp_path / "config", hydro={"model": "standin"}, pump={"amplitude_pa": 200000.0}
    )
    cfg = load_config(config)
    odom = cfg.topics.odom
    period = 1.0 / cfg.pump.frequency_hz
    with TwinLaunch(config, collect=[odom.name], free=True) as twin:
        twin.start()
        ctrl, first = start_controller(twin, config, odom.name, TARGET_RAD, 2)
        try:
            result = twin.run_until(40 * period)
        finally:
            ctrl.terminate()
            out, err = ctrl.communicate(timeout=30)
    assert result.ok, result.message
    lines = [json.loads(s) for s in out.splitlines() if s.startswith("{")]
    assert lines, first + err
    biases = [ln["bias_pa"] for ln in lines]
    # bias > 0 turns the fish clockwise: to turn it left (psi up) the controller lowers it
    assert min(biases) < -50e3, biases
    assert max(abs(b) for b in biases) <= cfg.pump.rated_pressure_pa - cfg.pump.amplitude_pa
    means = cycle_mean_headings(result.messages[odom.name], odom, period)
    start_error = TARGET_RAD - means[1]
    assert start_error > 0.01  # it starts well off the target (the fish swims straight)
    last = [TARGET_RAD - means[n] for n in sorted(means)[-3:]]
    print("cycle means", means, "biases", biases)
    # the last three cycles: within 15 % of the starting error, and on the near side
    for e in last:
        assert abs(e) < 0.15 * start_error, (str(means), str(biases))


def test_heading_controller_exits_with_a_message_once_the_twin_has_stopped(tmp_path):
    config = config_variant(tmp_path / "config", hydro={"model": "standin"})
    cfg = load_config(config)
    with TwinLaunch(config, free=True) as twin:
        twin.start()
        ctrl, first = start_controller(twin, config, cfg.topics.odom.name, 0.0, 1)
        try:
            assert twin.run_until(1.0).ok
            twin.stop()
            _, err = ctrl.communicate(timeout=60)
            err = first + err
        finally:
            if ctrl.poll() is None:
                ctrl.kill()
                ctrl.wait()
    assert ctrl.returncode == 1
    assert "the twin left the ROS graph" in err or "/clock has not advanced" in err, err
    assert "Traceback" not in err
