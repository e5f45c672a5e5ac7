"""Markers and link poses -> Foxglove's SceneUpdate / FrameTransforms (no ROS graph).

The results are encoded with foxglove-sdk and decoded again with protobuf from the schema
the SDK gives for each type, so the test reads what a Foxglove client would read.
"""

from __future__ import annotations

import numpy as np
import pytest
from foxglove.messages import FrameTransforms, SceneUpdate
from geometry_msgs.msg import PoseArray
from visualization_msgs.msg import Marker, MarkerArray

from fishtail_twin.config import load_config
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.ros import convert
from fishtail_twin.ros.foxglove import scene
from fishtail_twin.ros.foxglove.client import decoder_from_schema

QUADS = np.array(
    [
        [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]],
        [[1, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0]],
    ],
    dtype=float,
)


def decode(msg, cls):
    schema = cls.get_schema()
    assert schema.encoding == "protobuf"
    return decoder_from_schema(schema.name, schema.data)(msg.encode())


def test_markers_become_entities_with_their_geometry_and_colours():
    tail = np.zeros((2, 2, 3))
    tail[:, 1, 0] = [-0.03, -0.06]
    markers = convert.line_markers_msg(40_000_000, {"tail": tail})
    colors = convert.diverging_colors(np.array([-1.0, 2.0]), 1.0)
    markers.markers.append(convert.triangle_marker(40_000_000, "panels", 1, QUADS, colors))
    update, skipped = scene.scene_update(markers)
    assert skipped == []
    out = decode(update, SceneUpdate)
    assert [e.id for e in out.entities] == ["tail:0", "panels:1"]
    line, tri = out.entities
    assert {e.frame_id for e in out.entities} == {"fish_body"}
    assert (line.timestamp.seconds, line.timestamp.nanos) == (0, 40_000_000)
    # The tail: one LINE_LIST primitive with the segments' end points, the marker's width.
    assert len(line.lines) == 1 and len(line.triangles) == 0
    assert line.lines[0].type == 2  # LINE_LIST
    assert line.lines[0].thickness == pytest.approx(0.001)
    pts = np.array([[p.x, p.y, p.z] for p in line.lines[0].points])
    np.testing.assert_array_equal(pts, tail.reshape(-1, 3))
    # The panels: 2 triangles per quad, each vertex in its quad's colour (blue, red).
    (t,) = tri.triangles
    pts = np.array([[p.x, p.y, p.z] for p in t.points])
    np.testing.assert_array_equal(pts, QUADS[:, [0, 1, 2, 0, 2, 3]].reshape(-1, 3))
    cols = np.array([[c.r, c.g, c.b, c.a] for c in t.colors])
    np.testing.assert_array_equal(cols[:6], [[0, 0, 1, 1]] * 6)
    np.testing.assert_array_equal(cols[6:], [[1, 0, 0, 1]] * 6)
    assert t.pose.orientation.w == 1.0


def test_deletions_and_unsupported_markers():
    arr = MarkerArray()
    arr.markers = [
        Marker(ns="wakes", id=2, action=Marker.DELETE),
        Marker(action=Marker.DELETEALL),
        Marker(ns="x", id=3, type=Marker.SPHERE, action=Marker.ADD),
    ]
    update, skipped = scene.scene_update(arr)
    out = decode(update, SceneUpdate)
    assert skipped == [Marker.SPHERE] and len(out.entities) == 0
    assert [(d.type, d.id) for d in out.deletions] == [(0, "wakes:2"), (1, "")]


def test_joint_states_become_the_urdf_frames():
    """fish_body -> link_1 -> ... -> link_N -> fin; composed, they are the link poses."""
    from fishtail_twin.ros.description import frames

    cfg = load_config()
    chain = Chain(cfg.robot, cfg.chain)
    n = cfg.robot.n_links
    q = np.array([0.1, -0.2, 0.3, 0.05])[:n]
    kin = chain.kinematics(ChainState(0.5, q, np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)))
    js = convert.joint_state_msg(500_000_000, q, np.zeros(n), np.zeros(n))
    tree = frames.joint_state_transforms(cfg.robot, js) + frames.static_transforms(cfg.robot)
    out = decode(scene.frame_transforms(tree), FrameTransforms)
    links = [f"link_{i + 1}" for i in range(n)]
    assert [t.child_frame_id for t in out.transforms] == [*links, "fin"]
    assert [t.parent_frame_id for t in out.transforms] == ["fish_body", *links]
    poses: PoseArray = convert.link_poses_msg(500_000_000, kin)
    x, y, a = 0.0, 0.0, 0.0
    for t, pose in zip(out.transforms, poses.poses, strict=False):
        x, y = x + np.cos(a) * t.translation.x, y + np.sin(a) * t.translation.x
        a += 2 * np.arctan2(t.rotation.z, t.rotation.w)
        assert (x, y) == pytest.approx((pose.position.x, pose.position.y), abs=1e-15)
        assert 2 * np.arctan2(pose.orientation.z, pose.orientation.w) == pytest.approx(a)


def test_odometry_becomes_the_world_to_fish_body_transform():
    """Free swimming: a 3D panel in ``world`` follows the fish through this transform."""
    from fishtail_twin.ros import odometry

    msg = odometry.odometry_msg(20_000_000, [0.5, 0.25, -0.3], [0.1, 0.0, 0.0])
    out = decode(scene.odometry_transforms(msg), FrameTransforms)
    (tf,) = out.transforms
    assert (tf.parent_frame_id, tf.child_frame_id) == ("world", "fish_body")
    assert (tf.translation.x, tf.translation.y, tf.translation.z) == (0.5, 0.25, 0.0)
    assert 2 * np.arctan2(tf.rotation.z, tf.rotation.w) == pytest.approx(-0.3)
