"""``fishtail-twin replay`` as a real process against subscribers in this test process."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import rclpy
from bag_publisher import TOPICS, make
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile
from rclpy.serialization import serialize_message
from rclpy.signals import SignalHandlerOptions

from fishtail_twin.ros.bag.qos import qos_dict
from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.bag.writer import BagWriter

pytestmark = pytest.mark.ros

SAMPLE = Path(__file__).resolve().parents[2] / "bags" / "sample"
RATE = 100.0


def write_test_bag(path: Path, n: int) -> Path:
    """n steps of the three test topics at 100 Hz sim time, serialized by rclpy (every
    array non-empty, so the bytes are deterministic, docs/toolchain.md §6)."""
    types = {t: f"{c.__module__.split('.')[0]}/msg/{c.__name__}" for t, c in TOPICS.items()}
    with BagWriter(path, chunk_size=4096) as w:
        for topic, type_name in types.items():
            w.add_topic(topic, type_name, [qos_dict(depth=10)])
        for i in range(n):
            for topic, msg in make(i, RATE).items():
                w.write(topic, serialize_message(msg), round(i * 1e9 / RATE))
    return path


@pytest.fixture
def ros():
    ctx = Context()
    rclpy.init(context=ctx, signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("replay_test_subscriber", context=ctx)
    yield node
    node.destroy_node()
    ctx.try_shutdown()


def raw_subscription(node, topic: str, msg_type, sink: list):
    return node.create_subscription(msg_type, topic, sink.append, QoSProfile(depth=1000), raw=True)


def replay(*args: str) -> subprocess.Popen:
    cmd = [sys.executable, "-m", "fishtail_twin", "replay", *args]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def spin_until(
    node, done, proc: subprocess.Popen, timeout: float = 20.0, wait_exit: bool = True
) -> None:
    """Spin ``node`` (its subscriptions made already) until ``done()`` and (if
    ``wait_exit``) the player has exited, or the deadline."""
    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    deadline = time.monotonic() + timeout
    try:
        while time.monotonic() < deadline and not (
            done() and (proc.poll() is not None or not wait_exit)
        ):
            executor.spin_once(timeout_sec=0.05)
    finally:
        executor.remove_node(node)
        executor.shutdown(timeout_sec=0)


def test_replay_publishes_the_recorded_bytes_with_remap_and_topic_filter(ros, tmp_path):
    node = ros
    n = 60
    bag = write_test_bag(tmp_path / "b", n)
    js, wr = [], []
    raw_subscription(node, "/replayed/joint_states", TOPICS["/fishtail/joint_states"], js)
    raw_subscription(node, "/fishtail/hydro/wrench", TOPICS["/fishtail/hydro/wrench"], wr)
    proc = replay(
        str(bag), "-r", "3", "--json", "--wait-for-subscribers", "15",
        "--topics", "/fishtail/joint_states", "/fishtail/hydro/wrench",
        "--remap", "/fishtail/joint_states:=/replayed/joint_states",
    )  # fmt: skip
    spin_until(node, lambda: len(js) == n and len(wr) == n, proc)
    out, err = proc.communicate(timeout=10)
    assert proc.returncode == 0, err
    result = json.loads(out)
    assert result["published"] == 2 * n and result["matched"]
    recorded = {
        t: [m.data for m in BagReader(bag).messages([t])]
        for t in ("/fishtail/joint_states", "/fishtail/hydro/wrench")
    }
    assert (len(js), len(wr)) == (n, n)
    assert js == recorded["/fishtail/joint_states"]  # byte for byte, in order
    assert wr == recorded["/fishtail/hydro/wrench"]


def test_replay_clock_follows_log_times(ros, tmp_path):
    from rosgraph_msgs.msg import Clock

    node = ros
    n = 40
    bag = write_test_bag(tmp_path / "c", n)
    clocks, pressures = [], []
    raw_subscription(node, "/fishtail/pump/pressure", TOPICS["/fishtail/pump/pressure"], pressures)
    node.create_subscription(
        Clock, "/clock", lambda m: clocks.append(m.clock.sec * 10**9 + m.clock.nanosec), 100
    )
    proc = replay(
        str(bag), "--clock", "-r", "2", "--start-offset", "0.1",
        "--topics", "/fishtail/pump/pressure", "--wait-for-subscribers", "15",
    )  # fmt: skip
    spin_until(node, lambda: len(clocks) >= n - 10 and len(pressures) >= n - 10, proc)
    _, err = proc.communicate(timeout=10)
    assert proc.returncode == 0, err
    # start offset 0.1 s skips steps 0..9; one clock per remaining log time
    assert clocks == [round(i * 1e9 / RATE) for i in range(10, n)]
    assert len(pressures) == n - 10


def test_truncated_recording_plays_its_readable_part_then_exit_3(ros, tmp_path):
    node = ros
    bag = write_test_bag(tmp_path / "t", 200)
    f = bag / "t_0.mcap"
    data = f.read_bytes()
    f.write_bytes(data[: len(data) // 2])
    readable = sum(1 for _ in BagReader(bag).messages(["/fishtail/pump/pressure"]))
    got = []
    raw_subscription(node, "/fishtail/pump/pressure", TOPICS["/fishtail/pump/pressure"], got)
    proc = replay(
        str(bag), "-r", "5", "--topics", "/fishtail/pump/pressure",
        "--wait-for-subscribers", "15",
    )  # fmt: skip
    spin_until(node, lambda: len(got) == readable, proc)
    _, err = proc.communicate(timeout=10)
    assert proc.returncode == 3
    assert "stopped at byte" in err and "Traceback" not in err
    assert 0 < readable < 200 and len(got) == readable


@pytest.mark.parametrize("kind", ["missing", "not_mcap"])
def test_bad_path_is_exit_2(tmp_path, kind):
    path = tmp_path / "x.mcap"
    if kind == "not_mcap":
        path.write_text("hello")
    proc = replay(str(path), "--wait-for-subscribers", "0")
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 2
    assert ("no such bag" if kind == "missing" else "not an MCAP file") in err


@pytest.mark.skipif(not SAMPLE.is_dir(), reason="bags/sample not made yet (bags/README.md)")
def test_sample_bag_replays_to_a_subscriber(ros):
    from sensor_msgs.msg import JointState

    node = ros
    expected = BagReader(SAMPLE).topics()["/fishtail/joint_states"].count
    got = []
    raw_subscription(node, "/fishtail/joint_states", JointState, got)
    proc = replay(
        str(SAMPLE), "-r", "4", "--topics", "/fishtail/joint_states",
        "--wait-for-subscribers", "15",
    )  # fmt: skip
    spin_until(node, lambda: len(got) == expected, proc, timeout=30)
    _, err = proc.communicate(timeout=10)
    assert proc.returncode == 0, err
    assert len(got) == expected > 0


def test_loop_repeats_until_sigint_then_exits_cleanly(ros, tmp_path):
    node = ros
    n = 20
    bag = write_test_bag(tmp_path / "l", n)
    got = []
    raw_subscription(node, "/fishtail/pump/pressure", TOPICS["/fishtail/pump/pressure"], got)
    proc = replay(
        str(bag), "-l", "-r", "4", "--json", "--topics", "/fishtail/pump/pressure",
        "--wait-for-subscribers", "15",
    )  # fmt: skip
    spin_until(node, lambda: len(got) >= 2 * n + 1, proc, wait_exit=False)  # third pass
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=10)
    assert proc.returncode == 0, err
    result = json.loads(out)
    assert result["stopped"] and result["loops"] >= 3
    recorded = [m.data for m in BagReader(bag).messages(["/fishtail/pump/pressure"])]
    assert got[: 2 * n] == recorded + recorded  # the recording, twice over, in order


@pytest.mark.skipif(not SAMPLE.is_dir(), reason="bags/sample not made yet (bags/README.md)")
def test_replay_says_what_it_waits_for_and_why_clock_changes_the_count():
    """Before: 2 s of silence at the start (waiting for subscribers), `median
    0.21945099999999998 ms`, and 1667 messages with --clock against 1817 without, unexplained."""
    import re

    topics = BagReader(SAMPLE).topics()
    recorded = sum(t.count for t in topics.values())
    clocks = topics["/clock"].count
    proc = replay(str(SAMPLE), "-r", "10", "--clock", "--wait-for-subscribers", "0.3")
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err
    assert "waiting up to 0.3 s for subscribers" in err and "replaying anyway" in err
    (line,) = out.strip().splitlines()
    assert f"published {recorded - clocks} messages" in line
    assert f"replace the {clocks} recorded /clock messages (not replayed, not counted)" in line
    assert re.search(r"--clock: \d+ /clock ticks made from the log times", line)
    for number in re.findall(r"(?:median|p99) ([0-9.e+-]+) ms", line):
        assert len(number.replace(".", "").lstrip("0")) <= 3, line  # 3 significant digits
