"""Launcher supervision: a killed node is named and the launch fails; SIGINT; CLI."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys

import pytest

from fishtail_twin.config import config_variant
from fishtail_twin.ros.launch import TwinLaunch

pytestmark = pytest.mark.ros


@pytest.fixture(scope="module")
def standin(tmp_path_factory):
    """Stand-in water (cheap): these tests are about supervision, not physics."""
    return config_variant(tmp_path_factory.mktemp("standin"), hydro={"model": "standin"})


@pytest.mark.parametrize("victim", ["hydro", "pump"])
def test_killed_node_is_detected(victim, standin, capfd):
    killed = []

    def kill_once(t: float) -> None:
        if t >= 0.2 and not killed:
            os.kill(twin.procs[victim].pid, signal.SIGKILL)
            killed.append(t)

    with TwinLaunch(standin) as twin:
        twin.start()
        result = twin.run_until(60.0, on_progress=kill_once)
    assert killed, "the run never reached t = 0.2 s"
    assert not result.ok
    assert result.failed_node == victim
    assert result.nodes[victim].status == "died"
    assert result.nodes[victim].exit_code == -signal.SIGKILL
    others = [n for n in result.nodes if n != victim]
    assert all(result.nodes[n].status in ("stopped", "killed") for n in others)
    assert all(twin.procs[n].poll() is not None for n in result.nodes)
    assert result.sim_time_s < 60.0
    err = capfd.readouterr().err
    assert f"node '{victim}' died" in err and "log lines" in err


def test_launch_cli_json_and_bad_arguments(standin):
    cmd = [sys.executable, "-m", "fishtail_twin", "launch", "--config", str(standin)]
    proc = subprocess.run(
        [*cmd, "--duration", "0.2", "--json"], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    out = json.loads(proc.stdout)
    for key in ("sim_time_s", "wall_time_s", "real_time_factor", "steps", "mean_thrust_n"):
        assert key in out
    assert out["steps"] == 10 and out["sim_time_s"] == pytest.approx(0.2, rel=1e-12)
    assert set(out["nodes"]) == {"pump", "dynamics", "hydro"}
    # The nodes reported their physics time (parsed from their logs): one call per step
    # for the dynamics, one per state (t_0..t_10) for the water.
    assert out["nodes"]["dynamics"]["physics_calls"] == 10
    assert out["nodes"]["hydro"]["physics_calls"] == 11
    assert 0 < out["physics_s_per_step"] and out["messaging_share"] < 1
    assert all(n["status"] == "stopped" and n["exit_code"] == 0 for n in out["nodes"].values())
    bad = subprocess.run([*cmd, "--duration", "-1"], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "--duration" in bad.stderr and "Traceback" not in bad.stderr


def test_sigint_stops_every_node_cleanly(standin):
    """Ctrl-C on the launcher is forwarded: every node exits 0, the launcher exits 130."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "fishtail_twin", "launch", "--config", str(standin)]
        + ["--duration", "600", "--json"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    # The launcher says on stderr when sim time starts; readline blocks until then.
    seen = []
    for line in proc.stderr:
        seen.append(line)
        if "sim time running" in line:
            break
    assert proc.poll() is None, "".join(seen)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    result = json.loads(out)
    assert result["interrupted"] and result["sim_time_s"] < 600
    assert all(n["status"] == "stopped" and n["exit_code"] == 0 for n in result["nodes"].values())


def test_launch_record_keeps_every_step(standin, tmp_path):
    """--record starts the recorder and sim time waits for it: no step is missing."""
    bag = tmp_path / "run"
    cmd = [sys.executable, "-m", "fishtail_twin"]
    proc = subprocess.run(
        [*cmd, "launch", "--config", str(standin), "--duration", "0.4", "--record", str(bag)]
        + ["--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    launched = json.loads(proc.stdout)
    assert launched["nodes"]["recorder"]["exit_code"] == 0
    info = subprocess.run(
        [*cmd, "bag", "info", str(bag), "--json"], capture_output=True, text=True, timeout=60
    )
    assert info.returncode == 0, info.stderr
    counts = {t["name"]: t["count"] for t in json.loads(info.stdout)["topics"]}
    steps = launched["steps"]
    assert steps == 20
    # States t_0..t_20 and their wrenches (volatile QoS: only there if the recorder was
    # subscribed before sim time started); pressures and clocks t_1..t_20.
    assert counts["/fishtail/joint_states"] == steps + 1
    assert counts["/fishtail/hydro/wrench"] == steps + 1
    assert counts["/fishtail/pump/pressure"] == steps
    assert counts["/clock"] == steps
    # The launcher says what it recorded (it used not to), and that nothing is missing.
    rec = launched["recording"]
    assert rec["messages"] == rec["expected_messages"] == sum(counts.values())
    assert rec["path"] == str(bag) and rec["topics"] == len(counts) and not rec["damage"]
    assert launched["log_dir"] and "recorded" not in proc.stdout  # --json: JSON only


def test_clamped_and_rejected_commands_are_logged_counted_and_summarized(standin):
    """Direct mode: over-range commands are clamped and non-finite ones rejected; the pump
    logs both and reports the counts, which the launcher's summary and JSON show (before:
    clamps were silent and a NaN's warning was only in the pump's log file)."""
    from fishtail_twin.cli.launch import summary_lines, warning_lines
    from fishtail_twin.config import load_config
    from fishtail_twin.ros import convert, topics

    cfg = load_config(standin)
    with TwinLaunch(standin, node_args={"pump": ["-p", "mode:=direct"]}) as twin:
        twin.start()
        pub = topics.publisher(twin.node, cfg.topics.pressure_command)
        twin.wait_for(lambda: pub.get_subscription_count() >= 1, 30.0, "the pump's command sub")
        for p in (4e5, -5e5, float("nan"), 1e5, 6e5, float("inf")):
            pub.publish(convert.pressure_msg(0, p))
        assert twin.run_until(1.0).ok
    result = twin.result
    assert result.pump_commands == {"received": 6, "clamped": 3, "rejected": 2}
    assert result.to_json()["pump_commands"] == result.pump_commands
    assert "  pump commands: 6 received, 3 clamped to the rated range, 2 rejected (not finite)" in (
        summary_lines(result)
    )
    assert any("clamped 3 and rejected 2 of 6" in w for w in warning_lines(result))
    log = open(result.nodes["pump"].log).read()
    assert "clamped a pressure command of 400000 Pa" in log and "rejected a non-finite" in log
