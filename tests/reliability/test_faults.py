"""Faults: kill -9 of each node and of the recorder in both time modes, and SIGINT /
SIGTERM to every long-running command. After each: what the launcher reported, whether the
recording is readable (or recoverable), and that no process and no Fast DDS shared-memory
file of the test is left behind. Every wait polls a condition (graph, output, /proc) with
a deadline; nothing sleeps a fixed time.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
import rclpy
from campaign import CLI, Watched, alive, descendants, wait_gone
from rclpy.context import Context
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from fishtail_twin.config import config_variant
from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.launch import TwinLaunch
from fishtail_twin.ros.shm import fastdds_shm_files, orphaned_fastdds_shm

pytestmark = [pytest.mark.reliability, pytest.mark.ros]

TS = get_typestore(Stores.ROS2_JAZZY)
STOP_BOUND_S = 15.0  # functional: a command stops in about a second; generous for load


@pytest.fixture(scope="module")
def small_chunks(standin, tmp_path_factory) -> Path:
    """Stand-in water and 4 KiB chunks: a recorder killed after half a second of sim time
    has complete chunks on disk to recover."""
    return config_variant(
        tmp_path_factory.mktemp("faults"), standin, recorder={"chunk_size_bytes": 4096}
    )


def _readable_by_rosbags(bag: Path) -> int:
    with AnyReader([bag], default_typestore=TS) as reader:
        return sum(1 for _ in reader.messages())


# ------------------------------------------------------------------ kill -9
@pytest.mark.parametrize("mode", ["lockstep", "realtime"])
@pytest.mark.parametrize("victim", ["pump", "dynamics", "hydro", "recorder"])
def test_kill_9(small_chunks, tmp_path, capfd, mode, victim):
    bag = tmp_path / "bag"
    held: set[str] = set()
    with TwinLaunch(small_chunks, mode=mode, record=bag) as twin:
        twin.start()
        pids = {st.pid for st in twin.result.nodes.values()}

        def kill_once(t: float) -> None:
            if t >= 0.5 and not held:
                pid = twin.procs[victim].pid
                held.update(fastdds_shm_files(pid) or {"(none)"})
                os.kill(pid, signal.SIGKILL)

        result = twin.run_until(60.0, on_progress=kill_once)
    assert held, "the run never reached t = 0.5 s"
    # The launcher names the victim, stops the others and fails the run.
    assert not result.ok and result.failed_node == victim
    assert result.nodes[victim].status == "died"
    assert result.nodes[victim].exit_code == -signal.SIGKILL
    others = [n for n in result.nodes if n != victim]
    assert all(result.nodes[n].status in ("stopped", "killed") for n in others)
    assert f"node '{victim}' died" in capfd.readouterr().err
    assert result.sim_time_s < 60.0
    # Nothing left: no process, no shared-memory file of the killed one.
    assert wait_gone(pids) == set()
    assert orphaned_fastdds_shm(held - {"(none)"}) == set()
    # The recording: finished by a surviving recorder, or recoverable from a killed one.
    if victim != "recorder":
        reader = BagReader(bag)
        reader.topics()  # scans the files: fills reader.damage
        assert not reader.damage and all(reader.is_indexed(f) for f in reader.files)
        assert result.nodes["recorder"].status == "stopped"  # it finished its bag
        assert _readable_by_rosbags(bag) == result.recording["messages"] > 0
        return
    assert result.recording["damage"] or not BagReader(bag).is_indexed(BagReader(bag).files[0])
    out = subprocess.run(
        [*CLI, "bag", "recover", str(bag), "--json"], capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0, out.stderr
    fixed = tmp_path / "bag_recovered"
    assert bag.is_dir() and fixed.is_dir()  # the original is kept
    assert _readable_by_rosbags(fixed) > 0


# ------------------------------------------------------------------ SIGINT / SIGTERM
@pytest.fixture(scope="module")
def graph():
    """A node of the test's own to watch the ROS graph."""
    ctx = Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node("fault_probe", context=ctx)
    yield node
    node.destroy_node()
    rclpy.try_shutdown(context=ctx)


def _wait_in_graph(graph, name: str, cmd: Watched, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while (name, "/fishtail") not in graph.get_node_names_and_namespaces():
        assert cmd.proc.poll() is None, cmd.text
        assert time.monotonic() < deadline, f"node {name} never appeared:\n{cmd.text}"
        time.sleep(0.05)  # polling the graph


def _stop(cmd: Watched, sig: int) -> tuple[int, str, str, float, set[int], set[str]]:
    """Send ``sig``; return (code, stdout, stderr, seconds to exit, processes left, shm
    files of the command's processes left unheld)."""
    family = {cmd.proc.pid} | descendants(cmd.proc.pid)
    shm = set().union(*(fastdds_shm_files(p) for p in family))
    t0 = time.monotonic()
    cmd.proc.send_signal(sig)
    try:
        code, out, err = cmd.finish(timeout_s=120)
    finally:
        cmd.kill()
    elapsed = time.monotonic() - t0
    return code, out, err, elapsed, wait_gone(family, 30.0), orphaned_fastdds_shm(shm)


SIGNALS = [signal.SIGINT, signal.SIGTERM]


@pytest.mark.parametrize("sig", SIGNALS, ids=["SIGINT", "SIGTERM"])
def test_signal_to_launch_with_recorder(standin, tmp_path, sig):
    bag = tmp_path / "bag"
    cmd = Watched(["launch", "--config", str(standin), "--duration", "600", "--record", str(bag)])
    cmd.wait_for(lambda text: "sim time running" in text, 120, "sim time")
    code, out, err, elapsed, left, shm = _stop(cmd, sig)
    assert code == 130 and "Traceback" not in err, err
    assert elapsed < STOP_BOUND_S and not left and not shm
    reader = BagReader(bag)
    assert not reader.damage and _readable_by_rosbags(bag) > 0
    assert "recorded" in out and "node logs:" in out


@pytest.mark.parametrize("sig", SIGNALS, ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("node", ["pump", "dynamics", "hydro", "recorder"])
def test_signal_to_node(standin, graph, tmp_path, node, sig):
    extra = ["-o", str(tmp_path / "bag"), "-a"] if node == "recorder" else []
    cmd = Watched(["node", node, "--config", str(standin), *extra])
    _wait_in_graph(graph, node, cmd)
    code, _, err, elapsed, left, shm = _stop(cmd, sig)
    assert code == 0 and "Traceback" not in err, err
    assert elapsed < STOP_BOUND_S and not left and not shm
    if node == "recorder":
        assert BagReader(tmp_path / "bag").is_indexed(tmp_path / "bag" / "bag_0.mcap")


@pytest.mark.parametrize("sig", SIGNALS, ids=["SIGINT", "SIGTERM"])
def test_signal_to_record(standin, tmp_path, sig):
    bag = tmp_path / "bag"
    cmd = Watched(["record", "-o", str(bag), "-a", "--config", str(standin)])
    cmd.wait_for(lambda text: "recording all twin topics" in text, 60, "the recorder")
    code, _, err, elapsed, left, shm = _stop(cmd, sig)
    assert code == 0 and "Traceback" not in err, err
    assert elapsed < STOP_BOUND_S and not left and not shm
    assert (bag / "metadata.yaml").is_file() and BagReader(bag).is_indexed(bag / "bag_0.mcap")


@pytest.mark.parametrize("sig", SIGNALS, ids=["SIGINT", "SIGTERM"])
def test_signal_to_replay(tmp_path, sig):
    sample = Path(__file__).resolve().parents[2] / "bags" / "sample"
    cmd = Watched(["replay", str(sample), "--loop", "--wait-for-subscribers", "0"], tty=True)
    cmd.wait_for(lambda text: "replay:" in text and "msg" in text, 60, "the replay's progress")
    code, _, err, elapsed, left, shm = _stop(cmd, sig)
    assert code == 0 and "Traceback" not in err, err
    assert elapsed < STOP_BOUND_S and not left and not shm


def _steps_done(text: str) -> bool:
    import re

    return any(int(n) > 0 for n in re.findall(r"\| *(\d+)/\d+ ", text))


@pytest.mark.parametrize("sig", SIGNALS, ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize(
    "args",
    [
        ["simulate", "--cycles", "500", "--water", "standin"],
        ["sweep", "--pressures", "1e5,2e5,3e5", "--cycles", "200", "--jobs", "2", "--no-cache"],
        ["study", "steps", "--cycles", "50", "--jobs", "2"],
    ],
    ids=["simulate", "sweep", "study"],
)
def test_signal_to_offline_commands(tmp_path, sig, args):
    """Stopped while stepping (for sweep and study: in their worker processes, which must
    not be left computing)."""
    cmd = Watched([*args, "--out", str(tmp_path / "out")], tty=True, cwd=tmp_path)
    if args[0] == "sweep":  # the Dask cluster is up and has the cases
        cmd.wait_for(lambda text: "engine: Dask" in text, 120, "the sweep's engine")
    elif args[0] == "study":  # while its workers start (a signal then is held until up)
        deadline = time.monotonic() + 120
        while len(alive(descendants(cmd.proc.pid))) < 2:
            assert cmd.proc.poll() is None and time.monotonic() < deadline, cmd.text
            time.sleep(0.05)  # polling /proc
    else:
        cmd.wait_for(_steps_done, 120, "the first steps")
    code, _, err, elapsed, left, _ = _stop(cmd, sig)
    assert code == (130 if sig == signal.SIGINT else 143), err
    assert "Traceback" not in err and ("interrupted" in err or "terminated" in err), err
    assert elapsed < STOP_BOUND_S and not left


def test_record_of_a_running_twin_stops_at_its_duration(standin, tmp_path):
    """The issue's reproduction: `record -a --duration 3` of a real-time twin that runs
    for 25 s used to return only when the twin ended (about 23 s)."""
    twin = Watched(["launch", "--config", str(standin), "--duration", "25", "--mode", "realtime"])
    try:
        twin.wait_for(lambda text: "sim time running" in text, 120, "sim time")
        t0 = time.monotonic()
        out = subprocess.run(
            [*CLI, "record", "-o", str(tmp_path / "r"), "-a", "--duration", "3", "--json"],
            capture_output=True,
            text=True,
            timeout=60,
        )
        elapsed = time.monotonic() - t0
        assert twin.proc.poll() is None  # the twin was still publishing all along
    finally:
        _stop(twin, signal.SIGINT)
    assert out.returncode == 0, out.stderr
    # 3 s, plus the recorder's start-up and discovery; the old behaviour took ~22 s more.
    assert elapsed < 3.0 + STOP_BOUND_S / 2, elapsed
    reader = BagReader(tmp_path / "r")
    assert not reader.damage and _readable_by_rosbags(tmp_path / "r") > 0
