"""Bag writer/reader/recover without ROS: layout, interop with mcap, mcap_ros2 and rosbags,
splitting, damaged files, bad paths and a full disk."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader, AnyReaderError
from rosbags.typesys import Stores, get_typestore

from fishtail_twin.errors import InputError
from fishtail_twin.ros.bag import msgdefs
from fishtail_twin.ros.bag.errors import TruncatedBagError
from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.bag.recover import recover_bag
from fishtail_twin.ros.bag.writer import BagWriter

TS = get_typestore(Stores.ROS2_JAZZY)
JS = "sensor_msgs/msg/JointState"
WR = "geometry_msgs/msg/WrenchStamped"
TWIN_TYPES = [
    JS,
    WR,
    "sensor_msgs/msg/FluidPressure",
    "geometry_msgs/msg/PoseArray",
    "rosgraph_msgs/msg/Clock",
    "visualization_msgs/msg/MarkerArray",
]


# ----------------------------------------------------------------------------- schemas
@pytest.mark.parametrize("type_name", TWIN_TYPES)
def test_type_hash_matches_rosbags(type_name):
    # rosbags computes RIHS01 from its own type store: an independent implementation.
    assert msgdefs.type_hash(type_name) == TS.hash_rihs01(type_name)


def test_message_definition_has_every_dependency_once_in_rosbag2_order():
    text = msgdefs.message_definition(WR)
    share = next(d for d in msgdefs.share_dirs() if (d / "geometry_msgs").is_dir())
    root = (Path(share) / "geometry_msgs/msg/WrenchStamped.msg").read_text()
    assert text.startswith(root)
    sep = "=" * 80 + "\nMSG: "
    deps = [block.split("\n", 1)[0] for block in text.split(sep)[1:]]
    # Depth-first, dependencies of each type in sorted order (rosbag2's
    # message_definition_cache): Wrench -> Vector3, then Header -> Time.
    assert deps == [
        "geometry_msgs/Wrench",
        "geometry_msgs/Vector3",
        "std_msgs/Header",
        "builtin_interfaces/Time",
    ]


def test_leading_stamp_detection():
    assert msgdefs.has_leading_stamp(JS)
    assert msgdefs.has_leading_stamp("rosgraph_msgs/msg/Clock")
    assert not msgdefs.has_leading_stamp("visualization_msgs/msg/MarkerArray")
    assert not msgdefs.has_leading_stamp("geometry_msgs/msg/Pose")


def test_unknown_type_is_a_clear_error():
    with pytest.raises(InputError, match="no .msg file"):
        msgdefs.message_definition("nonexistent_msgs/msg/Thing")
    with pytest.raises(InputError, match="pkg/msg/Type"):
        msgdefs.type_hash("JointState")


# ----------------------------------------------------------------------------- interop
@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_three_readers_agree(tmp_path, compression, write_bag, joint_state_cdr):
    bag = write_bag(tmp_path / "run", n=150, chunk_size=8192, compression=compression)
    assert sorted(p.name for p in bag.iterdir()) == ["metadata.yaml", "run_0.mcap"]

    # 1. mcap reader + mcap_ros2 decoder (no rclpy)
    with open(bag / "run_0.mcap", "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        assert {s.encoding for s in summary.schemas.values()} == {"ros2msg"}
        assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
        for c in summary.channels.values():
            assert c.metadata["topic_type_hash"].startswith("RIHS01_")
            assert yaml.safe_load(c.metadata["offered_qos_profiles"])[0]["depth"] == 10
        assert {ci.compression for ci in summary.chunk_indexes} == {
            "" if compression == "none" else compression
        }
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
        assert yaml.safe_load(meta["rosbag2"]["serialized_metadata"])["ros_distro"] == "jazzy"
        m_js = {}
        for _, channel, msg, dec in reader.iter_decoded_messages():
            if channel.topic == "/fishtail/joint_states":
                m_js[msg.sequence] = (msg.log_time, list(dec.position), list(dec.effort))
    # 2. rosbags AnyReader on the directory
    r_js, r_wr = {}, {}
    with AnyReader([bag], default_typestore=TS) as ar:
        for conn, t, raw in ar.messages():
            msg = ar.deserialize(raw, conn.msgtype)
            i = msg.header.stamp.sec * 100 + msg.header.stamp.nanosec // 10_000_000
            if conn.topic == "/fishtail/joint_states":
                r_js[i] = (t, list(msg.position), list(msg.effort))
            else:
                r_wr[i] = msg.wrench.force.x
        qos = {c.topic: c.ext.offered_qos_profiles[0].reliability.name for c in ar.connections}
    assert qos == {"/fishtail/joint_states": "RELIABLE", "/fishtail/hydro/wrench": "BEST_EFFORT"}
    # 3. our reader: raw bytes as written
    ours = [m for m in BagReader(bag).messages() if m.topic == "/fishtail/joint_states"]

    assert len(m_js) == len(r_js) == len(ours) == 150
    assert len(r_wr) == 150
    for i in (0, 1, 77, 149):
        expected_pos = [i + k / 10 for k in range(4)]
        np.testing.assert_allclose(m_js[i][1], expected_pos, rtol=0)  # exact float64 copy
        assert m_js[i] == r_js[i]
        assert ours[i].data == joint_state_cdr(i)
        assert ours[i].log_time_ns == i * 10_000_000 == m_js[i][0]
        np.testing.assert_allclose(r_wr[i], i / 1000, rtol=0)


def test_metadata_yaml_is_rosbag2_version_9(tmp_path, write_bag):
    bag = write_bag(tmp_path / "m", n=10)
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert info["version"] == 9
    assert info["storage_identifier"] == "mcap"
    assert info["relative_file_paths"] == ["m_0.mcap"]
    assert info["message_count"] == 20
    assert info["duration"]["nanoseconds"] == 90_000_000
    topics = {t["topic_metadata"]["name"]: t for t in info["topics_with_message_count"]}
    js = topics["/fishtail/joint_states"]
    assert js["message_count"] == 10
    assert js["topic_metadata"]["type_description_hash"] == TS.hash_rihs01(JS)
    assert js["topic_metadata"]["offered_qos_profiles"][0]["reliability"] == "reliable"


@pytest.mark.parametrize(
    "options", [{"max_bag_size": 6000}, {"max_bag_duration_s": 0.5}], ids=["size", "duration"]
)
def test_split_files_read_back_whole(tmp_path, options, write_bag):
    bag = write_bag(tmp_path / "s", n=200, chunk_size=2048, **options)
    files = sorted(p.name for p in bag.glob("*.mcap"))
    assert len(files) > 1
    info = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert sorted(info["relative_file_paths"]) == files
    assert sum(f["message_count"] for f in info["files"]) == 400
    if "max_bag_duration_s" in options:
        assert all(f["duration"]["nanoseconds"] < 500_000_000 for f in info["files"])
    with AnyReader([bag], default_typestore=TS) as ar:
        assert sum(1 for _ in ar.messages()) == 400
    times = [m.log_time_ns for m in BagReader(bag).messages(["/fishtail/hydro/wrench"])]
    assert times == [i * 10_000_000 for i in range(200)]


# ----------------------------------------------------------------------------- damage
def _cut(src: Path, dst: Path, fraction: float) -> Path:
    data = src.read_bytes()
    dst.write_bytes(data[: int(len(data) * fraction)])
    return dst


def test_truncated_file_gives_its_complete_chunks_and_recovers(
    tmp_path, write_bag, joint_state_cdr
):
    bag = write_bag(tmp_path / "t", n=300, chunk_size=4096)
    cut = _cut(bag / "t_0.mcap", tmp_path / "cut.mcap", 0.6)
    reader = BagReader(cut)
    got = [m for m in reader.messages() if m.topic == "/fishtail/joint_states"]
    assert len(reader.damage) == 1 and 0 < reader.damage[0].offset <= cut.stat().st_size
    # an exact prefix of what was written, no holes
    assert len(got) > 100
    assert [m.data for m in got] == [joint_state_cdr(i) for i in range(len(got))]
    with pytest.raises(TruncatedBagError, match="stopped at byte") as exc:
        reader.raise_if_damaged()
    assert exc.value.exit_code == 3

    with pytest.raises(AnyReaderError, match="magic"):  # rosbags refuses an unindexed file
        with AnyReader([cut], default_typestore=TS) as ar:
            list(ar.messages())
    before = cut.read_bytes()
    report = recover_bag(cut)
    assert report["messages"] == sum(1 for _ in BagReader(cut).messages()) >= 2 * len(got) - 1
    assert cut.read_bytes() == before  # the input is never changed
    fixed = Path(report["path"])
    assert fixed == tmp_path / "cut_recovered" and BagReader(fixed).is_indexed(
        fixed / "cut_recovered_0.mcap"
    )
    with AnyReader([fixed], default_typestore=TS) as ar:
        n = sum(1 for c, _, _ in ar.messages() if c.topic == "/fishtail/joint_states")
    assert n == len(got)


def test_corrupt_chunk_stops_reading_there(tmp_path, write_bag):
    bag = write_bag(tmp_path / "c", n=300, chunk_size=4096, compression="none")
    f = bag / "c_0.mcap"
    data = bytearray(f.read_bytes())
    mid = len(data) // 2
    data[mid : mid + 16] = b"\xff" * 16  # inside some chunk: CRC mismatch or bad record
    f.write_bytes(bytes(data))
    reader = BagReader(bag)
    n = sum(1 for _ in reader.messages())
    assert 0 < n < 600
    assert reader.damage


def test_missing_and_non_mcap_paths(tmp_path):
    with pytest.raises(InputError, match="no such bag"):
        BagReader(tmp_path / "nope")
    (tmp_path / "x.mcap").write_text("not an mcap file")
    with pytest.raises(InputError, match="not an MCAP file"):
        BagReader(tmp_path / "x.mcap")
    (tmp_path / "empty").mkdir()
    with pytest.raises(InputError, match="no .mcap file"):
        BagReader(tmp_path / "empty")


# ----------------------------------------------------------------------------- bad output
def test_existing_or_unwritable_output_is_refused_at_start(tmp_path, write_bag):
    write_bag(tmp_path / "b", n=1)
    with pytest.raises(InputError, match="already exists"):
        BagWriter(tmp_path / "b")
    (tmp_path / "file").write_text("")
    with pytest.raises(InputError, match="cannot create the bag directory"):
        BagWriter(tmp_path / "file" / "bag")


def test_full_disk_is_reported_when_it_happens(tmp_path):
    # RLIMIT_FSIZE makes write() fail with EFBIG past 64 KiB, as a full disk fails with
    # ENOSPC: both reach the same OSError path. Python ignores SIGXFSZ, so write() returns
    # the error instead of killing the process.
    script = textwrap.dedent(
        f"""
        import resource, sys
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        resource.setrlimit(resource.RLIMIT_FSIZE, (65536, 65536))
        from conftest import make_bag
        from fishtail_twin.ros.bag.errors import BagWriteError
        try:
            make_bag(__import__("pathlib").Path({str(tmp_path / "full")!r}), n=3000,
                      chunk_size=4096, compression="none")
        except BagWriteError as exc:
            print("ERR", exc.exit_code, exc)
        """
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert out.stdout.startswith("ERR 1 "), out.stdout + out.stderr
    assert "write failed" in out.stdout and "File too large" in out.stdout
