"""The recorder stops on SIGINT, SIGTERM or ``--duration`` while messages keep arriving.

Before the fix its drain waited for 0.1 s without a message, which never came while a
twin kept publishing: a 3 s recording of a running twin returned only when the twin
ended (about 20 s later). The requirement is "within 1 s of the signal or the duration";
the bound asserted here is a generous 5 s, because the machine is shared (a functional
bound, not a performance measurement: the old behaviour takes as long as the publisher
runs, here 100 s).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from fishtail_twin.ros.bag.reader import BagReader

pytestmark = pytest.mark.ros

PUBLISHER = str(Path(__file__).with_name("bag_publisher.py"))
TOPICS = ("/fishtail/hydro/wrench", "/fishtail/joint_states", "/fishtail/pump/pressure")
NODE = f"test_recorder_stop_{os.getpid()}"
STOP_BOUND_S = 5.0  # required: 1 s; generous for a loaded machine


def _wait_until_recording(rec: subprocess.Popen, timeout_s: float = 60.0) -> list[str]:
    """Read the recorder's log until it subscribed to every test topic."""
    seen, lines = set(), []
    deadline = time.monotonic() + timeout_s
    while seen != set(TOPICS):
        assert time.monotonic() < deadline, "".join(lines)
        line = rec.stderr.readline()
        assert line, "recorder exited early:\n" + "".join(lines)
        lines.append(line)
        seen |= {t for t in TOPICS if f"recording {t} [" in line}
    return lines


@pytest.mark.parametrize("how", ["SIGINT", "SIGTERM", "duration"])
def test_record_stops_promptly_while_messages_arrive(tmp_path, how):
    bag = tmp_path / "r"
    cmd = [sys.executable, "-m", "fishtail_twin", "record", "-o", str(bag), "-a"]
    cmd += ["--node-name", NODE] + (["--duration", "2"] if how == "duration" else [])
    rec = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # 100 s of messages at 200 Hz: they keep arriving for the whole test.
    pub = subprocess.Popen(
        [sys.executable, PUBLISHER, "--count", "20000", "--rate", "200"]
        + ["--subscriber-node", NODE, "--timeout", "60"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        _wait_until_recording(rec)
        t0 = time.monotonic()
        if how != "duration":
            rec.send_signal(getattr(signal, how))
        rec.communicate(timeout=120)
        elapsed = time.monotonic() - t0
    finally:
        for p in (rec, pub):
            if p.poll() is None:
                p.terminate()
                p.wait(timeout=30)
    assert rec.returncode == 0
    limit = STOP_BOUND_S + (2.0 if how == "duration" else 0.0)
    assert elapsed < limit, f"stopped {elapsed:.1f} s after the {how}"
    # Everything received is written and indexed: three readers agree, no hole.
    reader = BagReader(bag)
    counts = {name: t.count for name, t in reader.topics().items()}
    assert not reader.damage and all(reader.is_indexed(f) for f in reader.files)
    derived = {"/robot_description", "/tf", "/tf_static"}  # in every bag (bag_frames.py)
    assert set(counts) == set(TOPICS) | derived and min(counts.values()) > 0
    ts = get_typestore(Stores.ROS2_JAZZY)
    with AnyReader([bag], default_typestore=ts) as ar:
        pressures = [
            ar.deserialize(raw, c.msgtype).fluid_pressure
            for c, _, raw in ar.messages()
            if c.topic == "/fishtail/pump/pressure"
        ]
    assert pressures == [1000.0 * i for i in range(len(pressures))]
