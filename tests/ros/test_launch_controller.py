"""examples/thrust_controller.py against the launched twin: the mean thrust converges.

The twin runs with the strip-theory STAND-IN water model (``model: standin``), not the
panel method: the controller needs ~16 simulated seconds, which the panel method (about
40 ms per step here) would make a minute-long test. The controller logic does not depend
on the water model.

The convergence test runs the twin in real time, as hardware-in-the-loop does: in lockstep
the twin steps as fast as the CPU allows and does not wait for an outside controller, so on
a loaded machine the controller's once-a-cycle update lands a varying number of sim steps
late and the loop's convergence in 16 cycles became a matter of luck (a last-cycle mean of
13.8 mN against 12 was seen at load 8).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
from rclpy.serialization import deserialize_message

from fishtail_twin.config import config_variant, load_config
from fishtail_twin.ros import convert
from fishtail_twin.ros.env import ros_environment
from fishtail_twin.ros.launch import TwinLaunch
from fishtail_twin.ros.topics import message_class

pytestmark = pytest.mark.ros

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "thrust_controller.py"
TARGET_N = 0.012  # below the ~0.026 N the stand-in gives at the default 300 kPa


@pytest.fixture
def standin_config(tmp_path):
    return config_variant(tmp_path / "config", hydro={"model": "standin"})


def cycle_means(payloads, period_s):
    """Mean thrust of each whole cycle n (samples with n T < t <= (n + 1) T)."""
    sums: dict[int, list[float]] = {}
    for b in payloads:
        ns, f, _ = convert.wrench_arrays(deserialize_message(b, message_class(T_WRENCH)))
        if ns == 0:
            continue
        n = math.ceil(ns * 1e-9 / period_s - 1e-9) - 1
        sums.setdefault(n, []).append(float(f[0]))
    return {n: sum(v) / len(v) for n, v in sorted(sums.items())}


T_WRENCH = load_config().topics.hydro_wrench


def test_controller_converges_to_target_thrust(standin_config):
    cfg = load_config(standin_config)
    period = 1.0 / cfg.pump.frequency_hz
    duration = 16 * period
    with TwinLaunch(
        standin_config, mode="realtime", collect=[cfg.topics.hydro_wrench.name]
    ) as twin:
        twin.start()
        ctrl = subprocess.Popen(
            [sys.executable, str(EXAMPLE), str(TARGET_N), "--config", str(standin_config)],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            env=ros_environment(),
        )
        try:
            # The launcher has 2 wrench subscriptions; the controller's makes 3.
            twin.wait_for(
                lambda: (
                    twin.node.count_subscribers(cfg.topics.hydro_wrench.name) >= 3
                    and twin.node.count_publishers(f"{cfg.topics.namespace}/pump/set_parameters")
                    >= 0
                ),
                60.0,
                "the controller",
            )
            result = twin.run_until(duration)
        finally:
            ctrl.terminate()
            out, _ = ctrl.communicate(timeout=30)
    assert result.ok, result.message
    lines = [json.loads(s) for s in out.splitlines() if s.startswith("{")]
    assert lines, out
    amplitudes = [ln["amplitude_pa"] for ln in lines]
    assert min(amplitudes) < cfg.pump.amplitude_pa  # it did command the pump
    means = cycle_means(result.messages[cfg.topics.hydro_wrench.name], period)
    # At the start (cycle 1, after the ramp) the thrust is far from the target...
    assert means[1] > 1.5 * TARGET_N
    # ...and the last two cycles are within 5 % of it (target from the command line).
    print("cycle means", means, "amplitudes", amplitudes)
    last = [means[n] for n in sorted(means)[-2:]]
    for m in last:
        assert m == pytest.approx(TARGET_N, rel=0.05), (str(list(means.values())), str(amplitudes))


def test_controller_exits_with_a_message_once_the_twin_has_stopped(standin_config):
    """It used to spin forever after the twin ended; now it notices that the pump left the
    graph and exits 1. The bound (60 s) is generous: a clean stop leaves the graph at once;
    without the fix the controller never exits."""
    cfg = load_config(standin_config)
    with TwinLaunch(standin_config) as twin:
        twin.start()
        ctrl = subprocess.Popen(
            [sys.executable, str(EXAMPLE), str(TARGET_N), "--config", str(standin_config)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=ros_environment(),
        )
        try:
            twin.wait_for(
                lambda: twin.node.count_subscribers(cfg.topics.hydro_wrench.name) >= 2,
                60.0,
                "the controller",
            )
            # its first log line says it read the pump's parameters: it has seen the twin
            # (otherwise a twin that stops at once was, correctly, never found)
            first = ""
            while "pump:" not in first:
                line = ctrl.stderr.readline()
                assert line, f"the controller exited before it saw the twin: {first}"
                first += line
            assert twin.run_until(1.0).ok
            twin.stop()
            _, err = ctrl.communicate(timeout=60)
            err = first + err
        finally:
            if ctrl.poll() is None:
                ctrl.kill()
                ctrl.wait()
    assert ctrl.returncode == 1
    # Normally the graph says so first; /clock stopping (10 s) is the fallback.
    assert "the twin left the ROS graph" in err or "/clock has not advanced" in err, err
    assert "Traceback" not in err


def test_controller_started_before_the_twin_waits_for_it(standin_config):
    """Started first, as the README's one-liner does: the pump can answer its parameter
    service before /clock has a publisher, and the controller used to take that gap for
    'the twin left the ROS graph' (4 of 10 runs exited 1 within 3 s). It must wait for the
    twin, keep running while the twin runs, and exit 1 with a message once it stops."""
    cfg = load_config(standin_config)
    ctrl = subprocess.Popen(
        [sys.executable, str(EXAMPLE), str(TARGET_N), "--config", str(standin_config)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=ros_environment(),
    )
    try:
        with TwinLaunch(standin_config) as twin:
            twin.start()
            twin.wait_for(
                lambda: twin.node.count_subscribers(cfg.topics.hydro_wrench.name) >= 2,
                60.0,
                "the controller",
            )
            assert twin.run_until(3.0).ok
            assert ctrl.poll() is None, ctrl.communicate()[1]  # still there while the twin runs
            twin.stop()
            _, err = ctrl.communicate(timeout=60)
    finally:
        if ctrl.poll() is None:
            ctrl.kill()
            ctrl.wait()
    assert ctrl.returncode == 1
    assert "pump:" in err, err  # it did find the twin
    assert "the twin left the ROS graph" in err or "/clock has not advanced" in err, err
    assert "Traceback" not in err
