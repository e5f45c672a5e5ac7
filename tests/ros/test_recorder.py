"""The recorder as a real process: clean stop (SIGINT/SIGTERM) keeps every message, SIGKILL
loses at most the open chunk, bad output paths fail at start-up.

The recorder starts before the test publisher exists, so every test also checks that
topics appearing later are picked up. The publisher (tests/ros/bag_publisher.py) waits
until the recorder's subscriptions match and, at the end, until every message is
acknowledged by the recorder's reader.
"""

from __future__ import annotations

import json
import math
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader, AnyReaderError
from rosbags.typesys import Stores, get_typestore

from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.bag.recover import recover_bag
from fishtail_twin.ros.shm import cleanup_fastdds_shm

pytestmark = pytest.mark.ros

PUBLISHER = str(Path(__file__).with_name("bag_publisher.py"))
TOPICS = ["/fishtail/hydro/wrench", "/fishtail/joint_states", "/fishtail/pump/pressure"]
TS = get_typestore(Stores.ROS2_JAZZY)
NODE = f"test_recorder_{os.getpid()}"  # the publisher waits for this node's subscriptions


def start_recorder(bag: Path, *extra: str, **popen) -> subprocess.Popen:
    cmd = [sys.executable, "-m", "fishtail_twin", "record", "-o", str(bag), *extra]
    cmd += ["--node-name", NODE]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **popen)


def publish(count: int, rate: float = 150.0) -> None:
    out = subprocess.run(
        [sys.executable, PUBLISHER, "--count", str(count), "--rate", str(rate)]
        + ["--subscriber-node", NODE],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout.strip().splitlines()[-1]) == {"sent": count}


@pytest.mark.parametrize(
    ("sig", "selection"),
    [(signal.SIGINT, ["-a"]), (signal.SIGTERM, ["--topics", *TOPICS])],
    ids=["SIGINT-all", "SIGTERM-named"],
)
def test_clean_stop_keeps_every_message_and_three_readers_agree(tmp_path, sig, selection):
    bag, n, rate = tmp_path / "run", 150, 150.0
    rec = start_recorder(bag, *selection, "--chunk-size", "4096")
    try:
        publish(n, rate)
        rec.send_signal(sig)
        _, err = rec.communicate(timeout=20)
    finally:
        if rec.poll() is None:
            rec.kill()
    assert rec.returncode == 0, err

    # mcap + mcap_ros2 (no rclpy in the loop)
    by_topic: dict[str, list] = {t: [] for t in TOPICS}
    with open(bag / "run_0.mcap", "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        for _, channel, msg, dec in reader.iter_decoded_messages(log_time_order=True):
            by_topic.setdefault(channel.topic, []).append((msg.log_time, dec))
    # and what every bag gets: the URDF (the config's: no launcher here) and the frames of
    # each joint state
    derived = {"/robot_description": 1, "/tf": n, "/tf_static": 1}
    assert {t: len(v) for t, v in by_topic.items()} == {**dict.fromkeys(TOPICS, n), **derived}
    for i in (0, 1, n // 2, n - 1):
        stamp = round(i * 1e9 / rate)  # the publisher stamps step i at i / rate s
        t, p = by_topic["/fishtail/pump/pressure"][i]
        assert t == stamp and p.fluid_pressure == 1000.0 * i  # log time = sim stamp
        t, j = by_topic["/fishtail/joint_states"][i]
        assert t == stamp and list(j.position) == [i + k / 10 for k in range(4)]
        assert list(j.effort) == [0.5 * i + k for k in range(4)]
        t, w = by_topic["/fishtail/hydro/wrench"][i]
        assert t == stamp and w.wrench.force.x == i / 1000 and w.header.frame_id == "fish_body"

    # rosbags on the directory: same counts, same values
    with AnyReader([bag], default_typestore=TS) as ar:
        counts = {c.topic: c.msgcount for c in ar.connections}
        js = [
            ar.deserialize(raw, c.msgtype)
            for c, _, raw in ar.messages()
            if c.topic == "/fishtail/joint_states"
        ]
    assert counts == {**dict.fromkeys(TOPICS, n), **derived}
    for i in (0, n // 2, n - 1):
        assert list(js[i].position) == list(by_topic["/fishtail/joint_states"][i][1].position)


def test_sigkill_loses_at_most_the_open_chunk_and_recover_indexes_the_rest(tmp_path):
    bag, n, chunk = tmp_path / "killed", 300, 4096
    rec = start_recorder(bag, "-a", "--chunk-size", str(chunk))
    try:
        publish(n, 200.0)
        total = 3 * n
        # Bound on the messages one chunk can hold: the smallest record here is a
        # FluidPressure (CDR >= 36 B + 31 B of MCAP message header).
        per_chunk = math.ceil(chunk / 67) + 1
        deadline, readable = time.monotonic() + 15, 0
        while time.monotonic() < deadline:
            readable = sum(1 for _ in BagReader(bag).messages())
            if readable >= total - per_chunk:
                break
            time.sleep(0.05)  # polling the file, not waiting for a fixed time
        assert readable >= total - per_chunk, f"only {readable} of {total} in complete chunks"
        rec.send_signal(signal.SIGKILL)
        rec.wait(timeout=10)
    finally:
        if rec.poll() is None:
            rec.kill()
        cleanup_fastdds_shm()

    with pytest.raises(AnyReaderError, match="magic"):  # never finished: no index for rosbags
        with AnyReader([bag], default_typestore=TS) as ar:
            list(ar.messages())
    report = recover_bag(bag)
    assert report["messages"] >= readable
    assert total - report["messages"] <= per_chunk
    assert (bag / "killed_0.mcap").is_file()  # the original is kept
    fixed = Path(report["path"])
    with AnyReader([fixed], default_typestore=TS) as ar:
        pressures = [
            ar.deserialize(raw, c.msgtype).fluid_pressure
            for c, _, raw in ar.messages()
            if c.topic == "/fishtail/pump/pressure"
        ]
    assert pressures == [1000.0 * i for i in range(len(pressures))]  # a prefix, no holes
    with open(fixed / f"{fixed.name}_0.mcap", "rb") as fh:
        assert make_reader(fh).get_summary().statistics.message_count == report["messages"]


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ([], "cannot create the bag directory: Not a directory"),
        (["--ros-args", "-p", "compression:=brotli"], "key 'compression': expected one of"),
    ],
    ids=["unwritable", "bad-parameter"],
)
def test_bad_start_up_is_one_line_exit_2(tmp_path, extra, message):
    (tmp_path / "file").write_text("")
    bag = tmp_path / "file" / "bag" if not extra else tmp_path / "bag"
    cmd = [sys.executable, "-m", "fishtail_twin", "node", "recorder", "-o", str(bag), "-a"]
    out = subprocess.run([*cmd, *extra], capture_output=True, text=True, timeout=30)
    assert out.returncode == 2
    assert message in out.stderr
    assert "Traceback" not in out.stderr
    assert not bag.exists()  # nothing written before the parameters are checked


def test_full_disk_stops_the_recorder_at_once_with_a_clear_error(tmp_path):
    # RLIMIT_FSIZE (64 KiB) makes write() fail with EFBIG, as a full disk fails with
    # ENOSPC; both are the same OSError path in the writer.
    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (65536, 65536))

    rec = start_recorder(
        tmp_path / "full", "-a", "--chunk-size", "4096", "--compression", "none", preexec_fn=limit
    )
    pub = subprocess.Popen(
        [sys.executable, PUBLISHER, "--count", "400", "--rate", "200", "--subscriber-node", NODE],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        _, err = rec.communicate(timeout=30)  # it must stop by itself
    finally:
        for p in (rec, pub):
            if p.poll() is None:
                p.kill()
        pub.wait(timeout=10)
    assert rec.returncode == 1, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("fishtail-twin record: error: ") and "write failed" in last
    assert "File too large" in last and "Traceback" not in err
