"""The committed sample (made by the launched twin, bags/README.md) reads back the same with
the mcap reader + mcap_ros2 decoder (no rclpy), rosbags, and our reader + rclpy."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rclpy.serialization import deserialize_message
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.recorder import import_message_type

SAMPLE = Path(__file__).resolve().parents[2] / "bags" / "sample"
pytestmark = pytest.mark.skipif(not SAMPLE.is_dir(), reason="bags/sample not made yet")

JS, WR, P = "/fishtail/joint_states", "/fishtail/hydro/wrench", "/fishtail/pump/pressure"


@pytest.fixture(scope="module")
def readings():
    """Per reader: topic -> [(log_time_ns, fields)], fields picked from the decoded message."""

    def pick(topic, m):
        if topic == JS:
            return (m.header.stamp.sec, m.header.stamp.nanosec, *m.position, *m.velocity)
        if topic == WR:
            return (m.wrench.force.x, m.wrench.force.y, m.wrench.torque.z)
        if topic == P:
            return (m.fluid_pressure,)
        return ()

    out = {"mcap_ros2": {}, "rosbags": {}, "rclpy": {}}
    (mcap_file,) = sorted(SAMPLE.glob("*.mcap"))
    with open(mcap_file, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        for _, channel, msg, dec in reader.iter_decoded_messages(log_time_order=True):
            out["mcap_ros2"].setdefault(channel.topic, []).append(
                (msg.log_time, pick(channel.topic, dec))
            )
    with AnyReader([SAMPLE], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as ar:
        for conn, t, raw in ar.messages():
            m = ar.deserialize(raw, conn.msgtype)
            out["rosbags"].setdefault(conn.topic, []).append((t, pick(conn.topic, m)))
    for m in BagReader(SAMPLE).messages():
        dec = deserialize_message(m.data, import_message_type(m.type))
        out["rclpy"].setdefault(m.topic, []).append((m.log_time_ns, pick(m.topic, dec)))
    return out


def test_sample_is_small_and_has_the_twin_topics():
    assert sum(f.stat().st_size for f in SAMPLE.iterdir()) < 2_000_000
    meta = yaml.safe_load((SAMPLE / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    topics = {t["topic_metadata"]["name"] for t in meta["topics_with_message_count"]}
    assert {JS, WR, P, "/clock", "/fishtail/hydro/markers"} <= topics


def test_three_readers_same_counts_and_values(readings):
    counts = {k: {t: len(v) for t, v in r.items()} for k, r in readings.items()}
    assert counts["mcap_ros2"] == counts["rosbags"] == counts["rclpy"]
    meta = yaml.safe_load((SAMPLE / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    listed = {
        t["topic_metadata"]["name"]: t["message_count"] for t in meta["topics_with_message_count"]
    }
    assert counts["rclpy"] == listed
    for topic in (JS, WR, P):
        series = [readings[k][topic] for k in ("mcap_ros2", "rosbags", "rclpy")]
        n = len(series[0])
        for i in (0, 1, n // 2, n - 1):
            assert series[0][i] == series[1][i] == series[2][i]  # same time, same floats


def test_log_time_is_the_sim_stamp_and_the_pump_runs_at_150_kpa(readings):
    for t, (sec, nanosec, *_) in readings["rclpy"][JS]:
        assert t == sec * 1_000_000_000 + nanosec
    p = np.array([v for _, (v,) in readings["rclpy"][P]])
    # The sample was made with amplitude_pa = 150 kPa (bags/README.md), not the default 300.
    # The pump's first-order lag (tau = 0.02 s) attenuates the 1 Hz amplitude by
    # 1/sqrt(1 + (2 pi f tau)^2) = 0.992, the 50 Hz sampling of a peak loses up to
    # 1 - cos(pi f dt) = 0.2 %, and only two cycles follow the ramp: the peak must lie
    # between 98 % and 100 % of 150 kPa (measured when made: 148.35 kPa).
    peak = float(np.max(np.abs(p)))
    assert 0.98 * 150_000.0 < peak <= 150_000.0
