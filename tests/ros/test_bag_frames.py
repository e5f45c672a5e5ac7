"""Every recording holds the tail's URDF and its frames: ``/robot_description``, ``/tf``
and ``/tf_static``, decoded by rosbags from the schemas in the file."""

from __future__ import annotations

import math

import pytest
from rclpy.serialization import serialize_message
from rosbags.highlevel import AnyReader
from sensor_msgs.msg import JointState
from urdf_parser_py.urdf import URDF

from fishtail_twin.config import config_variant, load_config
from fishtail_twin.ros.bag.qos import qos_dict
from fishtail_twin.ros.bag.writer import BagWriter
from fishtail_twin.ros.description.bag_frames import BagFrames
from fishtail_twin.ros.description.urdf import tail_urdf
from fishtail_twin.ros.expected import expected_counts
from fishtail_twin.ros.launch import launch_twin


def _read(path):
    """topic -> [(log time, decoded message)] through rosbags' own typestore, built from
    the definitions stored in the bag."""
    out: dict[str, list] = {}
    with AnyReader([path]) as reader:
        for conn, t, raw in reader.messages():
            out.setdefault(conn.topic, []).append((t, reader.deserialize(raw, conn.msgtype)))
        types = {c.topic: c.msgtype for c in reader.connections}
    return out, types


@pytest.mark.ros
def test_a_launched_recording_holds_the_urdf_and_the_frames(tmp_path):
    config = config_variant(tmp_path / "cfg", hydro={"model": "standin"})
    cfg = load_config(config)
    bag = tmp_path / "run"
    result = launch_twin(config, duration_s=0.5, record=bag)
    assert result.ok, result.message
    counts = expected_counts(cfg, result.steps)
    msgs, types = _read(bag)
    assert {k: len(v) for k, v in msgs.items()} == counts
    assert types["/tf"] == types["/tf_static"] == "tf2_msgs/msg/TFMessage"
    ((_, desc),) = msgs["/robot_description"]
    assert desc.data == tail_urdf(cfg)
    assert [j.name for j in URDF.from_xml_string(desc.data).joints][:4] == [
        f"joint_{i}" for i in range(1, 5)
    ]
    ((_, static),) = msgs["/tf_static"]
    assert [(t.header.frame_id, t.child_frame_id) for t in static.transforms] == [("link_4", "fin")]
    joints = msgs[cfg.topics.joint_states.name]
    for (t_js, js), (t_tf, tf) in zip(joints, msgs["/tf"], strict=True):
        assert t_js == t_tf  # logged at the joint state's time
        parents = ["fish_body", "link_1", "link_2", "link_3"]
        assert [x.header.frame_id for x in tf.transforms] == parents
        assert [x.child_frame_id for x in tf.transforms] == ["link_1", "link_2", "link_3", "link_4"]
        for q, x in zip(js.position, tf.transforms, strict=True):
            assert x.header.stamp == js.header.stamp
            assert 2 * math.atan2(x.transform.rotation.z, x.transform.rotation.w) == pytest.approx(
                q
            )


def _joint_state(i: int) -> bytes:
    # every array filled: rclpy's serializer pads an empty float64 array with stray bytes
    # (docs/toolchain.md), which rosbags refuses
    msg = JointState(
        name=[f"joint_{k}" for k in range(1, 5)],
        position=[0.01 * i] * 4,
        velocity=[0.0] * 4,
        effort=[0.0] * 4,
    )
    msg.header.stamp.sec, msg.header.frame_id = i, "fish_body"
    return serialize_message(msg)


def test_a_bag_without_a_published_urdf_gets_the_configs(tmp_path):
    cfg = load_config()
    warnings: list[str] = []
    with BagWriter(tmp_path / "b") as w:
        frames = BagFrames(w, cfg, warnings.append)
        w.add_topic("/fishtail/joint_states", "sensor_msgs/msg/JointState", [qos_dict()])
        for i in range(1, 4):
            data = _joint_state(i)
            w.write("/fishtail/joint_states", data, i * 10**9)
            frames.on_message("/fishtail/joint_states", data, i * 10**9, i * 10**9)
        # a joint state without the URDF's names gives no frames, and one warning
        bad = serialize_message(JointState(name=["a"], position=[0.0]))
        frames.on_message("/fishtail/joint_states", bad, 4 * 10**9, 0)
        frames.on_message("/fishtail/joint_states", bad, 5 * 10**9, 0)
        assert frames.close()
    assert len(warnings) == 1 and "lacks ['joint_1'" in warnings[0]
    msgs, _ = _read(tmp_path / "b")
    ((t, desc),) = msgs["/robot_description"]
    assert desc.data == tail_urdf(cfg) and t == 10**9  # at the bag's first log time
    assert len(msgs["/tf"]) == 3 and len(msgs["/tf_static"]) == 1
