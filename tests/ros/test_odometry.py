"""The free fish's odometry and lockstep body state (pure conversions, no graph)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from nav_msgs.msg import Odometry
from rclpy.serialization import deserialize_message, serialize_message

from fishtail_twin.ros import odometry


def test_odometry_is_world_to_fish_body_with_the_twist_in_the_body_frame():
    pose = np.array([0.12, -0.03, 0.4])
    vel = np.array([0.07, -0.002, 0.13])
    msg = odometry.odometry_msg(1_500_000_000, pose, vel)
    assert (msg.header.frame_id, msg.child_frame_id) == ("world", "fish_body")
    q = msg.pose.pose.orientation
    assert (q.x, q.y) == (0.0, 0.0) and q.z == pytest.approx(math.sin(0.2))
    assert q.w == pytest.approx(math.cos(0.2))
    back = deserialize_message(serialize_message(msg), Odometry)
    ns, pose2, vel2 = odometry.odometry_arrays(back)
    assert ns == 1_500_000_000
    np.testing.assert_allclose(pose2, pose, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(vel2, vel)
    assert list(back.pose.covariance) == [0.0] * 36  # exact state: no covariance


def test_odometry_heading_beyond_pi_comes_back_wrapped():
    _, pose, _ = odometry.odometry_arrays(odometry.odometry_msg(0, [0, 0, 3.5], [0, 0, 0]))
    assert pose[2] == pytest.approx(3.5 - 2 * math.pi)


def test_body_state_round_trip_is_exact_and_checks_its_shape():
    pos, vel = np.array([1e-3 / 3, 2.0 / 7, -0.1]), np.array([0.07, 1e-9, -0.2])
    t, p2, v2 = odometry.body_state_from_msg(odometry.body_state_msg(0.1 * 3, pos, vel))
    assert t == 0.1 * 3
    np.testing.assert_array_equal(p2, pos)
    np.testing.assert_array_equal(v2, vel)
    from fishtail_twin.ros.convert import stamped_array_msg

    with pytest.raises(ValueError, match="not a body state"):
        odometry.body_state_from_msg(stamped_array_msg(0.0, np.zeros(4), ["joint"]))
