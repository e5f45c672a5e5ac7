"""The free fish's body in ROS messages (pure conversions, no graph): odometry and the
lockstep body state.

* ``/fishtail/odom`` (``nav_msgs/Odometry``, REP 105 conventions): ``header.frame_id`` =
  ``world`` (fixed in the still water, +z up; at t = 0 it coincides with the fish body
  frame), ``child_frame_id`` = ``fish_body`` (origin at the first tail joint, +x to the
  nose, +y to the fish's left; :mod:`fishtail_twin.core.kinematics`). The pose is the
  body origin's world position (m, z = 0) and the heading psi (rad, counter-clockwise
  about +z) as a quaternion; the twist is in the child frame, as REP 105 and nav_msgs
  say: linear.x = surge u, linear.y = sway v (m/s), angular.z = yaw rate r (rad/s). The
  covariances are zero: the twin's state is exact (a simulation, not an estimate).
* ``dynamics/body_state`` (stamped ``Float64MultiArray``, as the other lockstep extras,
  :func:`fishtail_twin.ros.convert.stamped_array_msg`): the body coordinates in the world
  as the integrator holds them, a 2 x 3 array [[X, Y, psi], [Xdot, Ydot, psidot]] (m, rad,
  m/s, rad/s). The hydro node rebuilds the free fish's state from it bit for bit, which
  the quaternion of the odometry would not allow.

Link poses stay in ``fish_body``; with world -> fish_body from the odometry (the Foxglove
bridge sends it as a frame transform) the 3-D views follow the swimming fish.
"""

from __future__ import annotations

import math

import numpy as np
from geometry_msgs.msg import Quaternion
from nav_msgs.msg import Odometry
from std_msgs.msg import Float64MultiArray

from fishtail_twin.ros.convert import (
    BODY_FRAME,
    ns_to_time,
    stamped_array_from_msg,
    stamped_array_msg,
    time_to_ns,
)

__all__ = [
    "WORLD_FRAME",
    "odometry_msg",
    "odometry_arrays",
    "body_state_msg",
    "body_state_from_msg",
]

#: The fixed frame of the free fish's odometry.
WORLD_FRAME = "world"


def odometry_msg(ns: int, pose: np.ndarray, velocity: np.ndarray) -> Odometry:
    """``world`` -> ``fish_body`` odometry at sim time ``ns``.

    Args:
        ns: sim time, ns.
        pose: (3,) world X, Y (m) of the body origin and the heading psi (rad).
        velocity: (3,) body-frame surge u, sway v (m/s) and yaw rate r (rad/s).
    """
    x, y, psi = (float(v) for v in pose)
    msg = Odometry()
    msg.header.stamp = ns_to_time(ns)
    msg.header.frame_id = WORLD_FRAME
    msg.child_frame_id = BODY_FRAME
    msg.pose.pose.position.x, msg.pose.pose.position.y = x, y
    msg.pose.pose.orientation = Quaternion(z=math.sin(0.5 * psi), w=math.cos(0.5 * psi))
    tw = msg.twist.twist
    tw.linear.x, tw.linear.y, tw.angular.z = (float(v) for v in velocity)
    return msg


def odometry_arrays(msg: Odometry) -> tuple[int, np.ndarray, np.ndarray]:
    """``(stamp_ns, pose (3,), velocity (3,))`` of an :func:`odometry_msg` message; psi in
    (-pi, pi] (the quaternion does not keep whole turns)."""
    p, q, tw = msg.pose.pose.position, msg.pose.pose.orientation, msg.twist.twist
    psi = 2.0 * math.atan2(q.z, q.w)
    psi = math.atan2(math.sin(psi), math.cos(psi))
    pose = np.array([p.x, p.y, psi], dtype=np.float64)
    vel = np.array([tw.linear.x, tw.linear.y, tw.angular.z], dtype=np.float64)
    return time_to_ns(msg.header.stamp), pose, vel


def body_state_msg(t: float, position: np.ndarray, velocity: np.ndarray) -> Float64MultiArray:
    """The lockstep body state: world (X, Y, psi) and their rates, exact float time ``t``."""
    rows = np.vstack([np.asarray(position, float)[:3], np.asarray(velocity, float)[:3]])
    return stamped_array_msg(t, rows, ["row", "coordinate"])


def body_state_from_msg(msg: Float64MultiArray) -> tuple[float, np.ndarray, np.ndarray]:
    """``(t, position (3,), velocity (3,))`` from a :func:`body_state_msg` message.

    Raises:
        ValueError: if it is not a 2 x 3 stamped array.
    """
    t, data = stamped_array_from_msg(msg)
    if data.shape != (2, 3):
        raise ValueError(f"not a body state: shape {data.shape}, expected (2, 3)")
    return t, data[0].copy(), data[1].copy()
