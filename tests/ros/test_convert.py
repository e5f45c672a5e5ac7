"""Message <-> array conversions (pure functions, no ROS graph)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.ros import convert


def test_time_round_trip():
    for ns in (0, 1, 999_999_999, 1_000_000_000, 123_456_789_012):
        assert convert.time_to_ns(convert.ns_to_time(ns)) == ns
    assert convert.seconds_to_ns(0.02 * 3) == 60_000_000
    assert convert.time_to_ns(convert.clock_msg(1_500_000_000).clock) == 1_500_000_000


def test_joint_state_round_trip_is_exact():
    rng = np.random.default_rng(1)
    q, qd, eff = rng.normal(size=(3, 4))
    msg = convert.joint_state_msg(40_000_000, q, qd, eff)
    assert list(msg.name) == ["joint_1", "joint_2", "joint_3", "joint_4"]
    assert msg.header.frame_id == convert.BODY_FRAME
    ns, q2, qd2, eff2 = convert.joint_state_arrays(msg)
    assert ns == 40_000_000
    # float64 -> message -> float64 must be bit-exact (lockstep equality relies on it).
    assert np.array_equal(q, q2) and np.array_equal(qd, qd2) and np.array_equal(eff, eff2)
    only_effort = convert.joint_state_msg(0, effort=eff)
    assert len(only_effort.position) == 0 and len(only_effort.effort) == 4
    with pytest.raises(ValueError):
        convert.joint_state_msg(0, q, qd[:3])


def test_stamped_array_round_trip_and_layout():
    m = np.arange(16, dtype=float).reshape(4, 4) / 7.0
    msg = convert.stamped_array_msg(0.06000000000000001, m, ["row", "col"])
    assert msg.layout.data_offset == 1
    assert [d.size for d in msg.layout.dim] == [4, 4]
    # MultiArray strides: dim[0].stride = 16 (whole array), dim[1].stride = 4 (one row).
    assert [d.stride for d in msg.layout.dim] == [16, 4]
    t, m2 = convert.stamped_array_from_msg(msg)
    assert t == 0.06000000000000001
    assert np.array_equal(m, m2)
    msg.layout.data_offset = 0
    with pytest.raises(ValueError, match="not a stamped array"):
        convert.stamped_array_from_msg(msg)


def test_pressure_and_wrench():
    msg = convert.pressure_msg(20_000_000, -1.5e5)
    assert convert.pressure_from_msg(msg) == (20_000_000, -1.5e5)
    w = convert.wrench_msg(5, [0.01, -0.2, 0.0], [0.0, 0.0, 0.003])
    ns, f, m = convert.wrench_arrays(w)
    assert ns == 5 and w.header.frame_id == "fish_body"
    assert np.array_equal(f, [0.01, -0.2, 0.0]) and np.array_equal(m, [0.0, 0.0, 0.003])


def test_link_poses_match_chain_kinematics():
    cfg = load_config()
    chain = Chain(cfg.robot, cfg.chain)
    q = np.array([0.1, -0.2, 0.3, 0.05])
    kin = chain.kinematics(ChainState(0.0, q, q * 0, q * 0, q * 0, q * 0))
    ns, xy, ang = convert.link_poses_arrays(convert.link_poses_msg(7, kin))
    assert ns == 7
    # Reference: the chain's own kinematics; quaternion z/w round trip is exact to ~1 ulp.
    np.testing.assert_allclose(xy, kin.joint_xy, rtol=0, atol=1e-15)
    np.testing.assert_allclose(ang, np.cumsum(q), rtol=1e-14)
    # Link 1 sits at the body origin rotated by q_1 about +z.
    assert xy[0].tolist() == [0.0, 0.0]
    assert math.isclose(ang[0], 0.1, rel_tol=1e-14)


def test_line_markers():
    seg = np.zeros((3, 2, 3))
    seg[:, 1, 0] = 1.0
    out = convert.line_markers_msg(9, {"tail": seg, "wake": seg[:1]})
    assert [m.ns for m in out.markers] == ["tail", "wake"]
    assert len(out.markers[0].points) == 6 and len(out.markers[1].points) == 2


def test_diverging_colors():
    rgba = convert.diverging_colors(np.array([-4.0, -1.0, 0.0, 1.0, 2.0]), 2.0)
    # -limit and beyond: blue; half way: light blue; 0: white; +limit and beyond: red.
    np.testing.assert_array_equal(rgba[:, 3], 1.0)
    np.testing.assert_allclose(
        rgba[:, :3],
        [[0, 0, 1], [0.5, 0.5, 1], [1, 1, 1], [1, 0.5, 0.5], [1, 0, 0]],
        rtol=0,
        atol=1e-15,
    )


def test_triangle_marker_splits_each_quad_in_two():
    quads = np.array(
        [
            [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]],
            [[1, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0]],
        ],
        dtype=float,
    )
    colors = np.array([[1, 0, 0, 1], [0, 0, 1, 0.5]], dtype=float)
    m = convert.triangle_marker(7, "panels", 3, quads, colors)
    assert (m.type, m.ns, m.id, m.header.frame_id) == (m.TRIANGLE_LIST, "panels", 3, "fish_body")
    pts = np.array([[p.x, p.y, p.z] for p in m.points])
    np.testing.assert_array_equal(pts[:6], quads[0][[0, 1, 2, 0, 2, 3]])
    np.testing.assert_array_equal(pts[6:], quads[1][[0, 1, 2, 0, 2, 3]])
    cols = np.array([[c.r, c.g, c.b, c.a] for c in m.colors])
    np.testing.assert_array_equal(cols, np.repeat(colors, 6, axis=0))
    with pytest.raises(ValueError, match="colours"):
        convert.triangle_marker(7, "panels", 3, quads, colors[:1])
