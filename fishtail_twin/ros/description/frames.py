"""The transforms of the URDF's tree (:mod:`.urdf`) from the twin's messages (pure).

* :func:`joint_transforms`: one ``joint_i`` transform per joint angle q_i, parent ->
  child as the URDF has them: ``fish_body -> link_1``, ``link_{i-1} -> link_i`` at
  (-L_{i-1}, 0, 0), rotated by q_i about +z (what ``robot_state_publisher`` would put on
  ``/tf`` from the same ``JointState``).
* :func:`static_transforms`: the fixed joints (``link_N -> fin``), for ``/tf_static``.
* :func:`odometry_transform`: ``world -> fish_body`` from the free fish's odometry.

Composed, the joint transforms give the link poses of ``link_poses`` (the tests check it).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from fishtail_twin.config import RobotConfig
from fishtail_twin.ros.description.tfmsg import Transform
from fishtail_twin.ros.description.urdf import BODY_LINK, FIN_LINK, joint_name, link_name

__all__ = [
    "joint_transforms",
    "joint_state_transforms",
    "static_transforms",
    "odometry_transform",
]


def _yaw(angle: float) -> tuple[float, float, float, float]:
    """Quaternion (x, y, z, w) of a rotation by ``angle`` about +z."""
    return (0.0, 0.0, math.sin(0.5 * angle), math.cos(0.5 * angle))


def joint_transforms(
    robot: RobotConfig, positions: Sequence[float], stamp_ns: int
) -> list[Transform]:
    """The N joint transforms at joint angles ``positions`` (rad, root first).

    Raises:
        ValueError: not one angle per link.
    """
    n = robot.n_links
    if len(positions) != n:
        raise ValueError(f"expected {n} joint positions, got {len(positions)}")
    out = []
    for i, q in enumerate(positions):
        parent = BODY_LINK if i == 0 else link_name(i - 1)
        x = 0.0 if i == 0 else -float(robot.link_length_m[i - 1])
        out.append(Transform(stamp_ns, parent, link_name(i), (x, 0.0, 0.0), _yaw(float(q))))
    return out


def joint_state_transforms(robot: RobotConfig, msg: Any) -> list[Transform]:
    """:func:`joint_transforms` of a ``sensor_msgs/JointState`` (positions by name, at
    its stamp).

    Raises:
        KeyError: a joint of the URDF is not in the message.
    """
    by_name = dict(zip(msg.name, msg.position, strict=False))
    names = [joint_name(i) for i in range(robot.n_links)]
    missing = [n for n in names if n not in by_name]
    if missing:
        raise KeyError(f"the joint state lacks {missing}")
    stamp = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
    return joint_transforms(robot, [by_name[n] for n in names], stamp)


def static_transforms(robot: RobotConfig, stamp_ns: int = 0) -> list[Transform]:
    """The fixed joint ``link_N -> fin`` (the fin's root, at the end of bar N)."""
    n = robot.n_links
    x = -float(robot.link_length_m[-1])
    return [Transform(stamp_ns, link_name(n - 1), FIN_LINK, (x, 0.0, 0.0), _yaw(0.0))]


def odometry_transform(
    stamp_ns: int,
    parent: str,
    child: str,
    position: Sequence[float],
    orientation: Sequence[float],
) -> Transform:
    """``parent -> child`` (``world -> fish_body``) from an odometry pose (m; x, y, z, w)."""
    x, y, z = (float(v) for v in position)
    qx, qy, qz, qw = (float(v) for v in orientation)
    return Transform(stamp_ns, parent, child, (x, y, z), (qx, qy, qz, qw))
