"""Pure conversions between the twin's ROS messages and NumPy arrays (no graph needed).

Every message is stamped with simulation time. Times travel two ways:

* ``header.stamp`` / ``Clock.clock`` carry integer nanoseconds, ``round(t * 1e9)``
  (:func:`seconds_to_ns`); every node pairs messages of one lockstep step by this stamp.
* The two lockstep extras (joint accelerations, added-mass matrix) are
  ``std_msgs/msg/Float64MultiArray``, which has no header. They carry the sender's exact
  float64 time in ``data[0]`` and set ``layout.data_offset = 1``, so that a consumer that
  honours the MultiArray layout skips it ("stamped array", :func:`stamped_array_msg`).
  Passing the float time itself keeps the ROS twin bit-identical to the offline one.

Units are SI and the frame is the fish body frame of :mod:`fishtail_twin.core.kinematics`:
positions rad, rates rad/s, efforts N*m, pressure Pa (differential chamber pressure, may be
negative), forces N, moments N*m.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Pose, PoseArray, Quaternion, WrenchStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import ColorRGBA, Float64MultiArray, MultiArrayDimension
from visualization_msgs.msg import Marker, MarkerArray

from fishtail_twin.core.kinematics import LinkKinematics

__all__ = [
    "BODY_FRAME",
    "joint_names",
    "seconds_to_ns",
    "ns_to_time",
    "time_to_ns",
    "clock_msg",
    "pressure_msg",
    "pressure_from_msg",
    "joint_state_msg",
    "joint_state_arrays",
    "stamped_array_msg",
    "stamped_array_from_msg",
    "added_mass_msg",
    "added_mass_from_msg",
    "wrench_msg",
    "wrench_arrays",
    "link_poses_msg",
    "link_poses_arrays",
    "line_markers_msg",
    "diverging_colors",
    "triangle_marker",
]

#: frame_id of every message (the fish body frame).
BODY_FRAME = "fish_body"


def joint_names(n: int) -> list[str]:
    """``joint_1 .. joint_n`` (root first)."""
    return [f"joint_{i + 1}" for i in range(n)]


# --------------------------------------------------------------------------- time
def seconds_to_ns(t: float) -> int:
    """Simulation time ``t`` (s) as integer nanoseconds, rounded to nearest."""
    return int(round(t * 1e9))


def ns_to_time(ns: int) -> Time:
    """Integer nanoseconds (>= 0) as a ``builtin_interfaces/msg/Time``."""
    sec, nanosec = divmod(int(ns), 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


def time_to_ns(stamp: Time) -> int:
    """A ``builtin_interfaces/msg/Time`` as integer nanoseconds."""
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def clock_msg(ns: int) -> Clock:
    """``/clock`` message at ``ns``."""
    return Clock(clock=ns_to_time(ns))


# --------------------------------------------------------------------------- pressure
def pressure_msg(ns: int, pressure_pa: float, frame_id: str = BODY_FRAME) -> FluidPressure:
    """Pump pressure (Pa, differential: > 0 fills the left chambers), variance 0."""
    msg = FluidPressure(fluid_pressure=float(pressure_pa), variance=0.0)
    msg.header.stamp = ns_to_time(ns)
    msg.header.frame_id = frame_id
    return msg


def pressure_from_msg(msg: FluidPressure) -> tuple[int, float]:
    """``(stamp_ns, pressure_pa)``."""
    return time_to_ns(msg.header.stamp), float(msg.fluid_pressure)


# --------------------------------------------------------------------------- joints
def joint_state_msg(
    ns: int,
    position: np.ndarray | None = None,
    velocity: np.ndarray | None = None,
    effort: np.ndarray | None = None,
    frame_id: str = BODY_FRAME,
) -> JointState:
    """A JointState for ``joint_1..joint_N``; fields given as None are left empty.

    Raises:
        ValueError: if the given arrays differ in length or none is given.
    """
    given = [np.asarray(a, dtype=np.float64) for a in (position, velocity, effort) if a is not None]
    if not given:
        raise ValueError("joint_state_msg needs at least one of position, velocity, effort")
    n = given[0].shape[0]
    if any(a.shape != (n,) for a in given):
        raise ValueError(f"joint arrays must all have shape ({n},)")
    msg = JointState(name=joint_names(n))
    msg.header.stamp = ns_to_time(ns)
    msg.header.frame_id = frame_id
    if position is not None:
        msg.position = np.asarray(position, dtype=np.float64).tolist()
    if velocity is not None:
        msg.velocity = np.asarray(velocity, dtype=np.float64).tolist()
    if effort is not None:
        msg.effort = np.asarray(effort, dtype=np.float64).tolist()
    return msg


def joint_state_arrays(msg: JointState) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """``(stamp_ns, position, velocity, effort)`` as float64 arrays (empty if not sent)."""
    return (
        time_to_ns(msg.header.stamp),
        np.array(msg.position, dtype=np.float64),
        np.array(msg.velocity, dtype=np.float64),
        np.array(msg.effort, dtype=np.float64),
    )


# --------------------------------------------------------------------------- stamped arrays
def stamped_array_msg(t: float, array: np.ndarray, labels: Sequence[str]) -> Float64MultiArray:
    """A Float64MultiArray holding ``array`` (row-major) after one padding element ``t``.

    Args:
        t: the sender's simulation time, s (exact float64, in ``data[0]``).
        array: 1-D or 2-D float64 array.
        labels: one label per dimension of ``array``.
    """
    a = np.ascontiguousarray(array, dtype=np.float64)
    if len(labels) != a.ndim:
        raise ValueError(f"expected {a.ndim} labels, got {len(labels)}")
    msg = Float64MultiArray()
    stride = a.size
    for label, size in zip(labels, a.shape, strict=True):
        msg.layout.dim.append(MultiArrayDimension(label=label, size=size, stride=stride))
        stride //= max(size, 1)
    msg.layout.data_offset = 1
    msg.data = [float(t), *a.ravel().tolist()]
    return msg


def stamped_array_from_msg(msg: Float64MultiArray) -> tuple[float, np.ndarray]:
    """``(t, array)`` from a :func:`stamped_array_msg` message.

    Raises:
        ValueError: if the layout is not the stamped form (offset 1, sizes match the data).
    """
    shape = tuple(int(d.size) for d in msg.layout.dim)
    data = np.array(msg.data, dtype=np.float64)
    if msg.layout.data_offset != 1 or data.size != 1 + math.prod(shape):
        raise ValueError(
            f"not a stamped array: data_offset {msg.layout.data_offset}, {data.size} values"
            f" for shape {shape}"
        )
    return float(data[0]), data[1:].reshape(shape)


def added_mass_msg(t: float, added_mass: np.ndarray, acceleration: np.ndarray) -> Float64MultiArray:
    """The lockstep added-mass message: M_a (N x N, kg*m^2) and, as an extra last row, the
    acceleration a (rad/s^2) whose -M_a a is inside the hydro joint torques
    (``HydroLoads.added_mass_acceleration``), as one stamped (N + 1) x N array."""
    a = np.asarray(acceleration, dtype=np.float64)
    return stamped_array_msg(t, np.vstack([added_mass, a[None, :]]), ["row", "col"])


def added_mass_from_msg(msg: Float64MultiArray) -> tuple[float, np.ndarray, np.ndarray]:
    """``(t, M_a, a)`` from an :func:`added_mass_msg` message."""
    t, data = stamped_array_from_msg(msg)
    if data.ndim != 2 or data.shape[0] != data.shape[1] + 1:
        raise ValueError(f"not an added-mass message: shape {data.shape}, expected (N+1, N)")
    return t, data[:-1], data[-1]


# --------------------------------------------------------------------------- wrenches
def wrench_msg(
    ns: int, force: np.ndarray, torque: np.ndarray, frame_id: str = BODY_FRAME
) -> WrenchStamped:
    """WrenchStamped from a force (3,) in N and a moment (3,) in N*m."""
    f = np.asarray(force, dtype=np.float64)
    m = np.asarray(torque, dtype=np.float64)
    msg = WrenchStamped()
    msg.header.stamp = ns_to_time(ns)
    msg.header.frame_id = frame_id
    msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z = (float(v) for v in f)
    msg.wrench.torque.x, msg.wrench.torque.y, msg.wrench.torque.z = (float(v) for v in m)
    return msg


def wrench_arrays(msg: WrenchStamped) -> tuple[int, np.ndarray, np.ndarray]:
    """``(stamp_ns, force (3,), torque (3,))``."""
    f, m = msg.wrench.force, msg.wrench.torque
    return (
        time_to_ns(msg.header.stamp),
        np.array([f.x, f.y, f.z], dtype=np.float64),
        np.array([m.x, m.y, m.z], dtype=np.float64),
    )


# --------------------------------------------------------------------------- link poses
def link_poses_msg(ns: int, kin: LinkKinematics, frame_id: str = BODY_FRAME) -> PoseArray:
    """One pose per link: origin at its joint (z = 0), rotated by phi_i about +z."""
    msg = PoseArray()
    msg.header.stamp = ns_to_time(ns)
    msg.header.frame_id = frame_id
    for (x, y), phi in zip(kin.joint_xy, kin.angle, strict=True):
        half = 0.5 * float(phi)
        msg.poses.append(
            Pose(
                position=Point(x=float(x), y=float(y), z=0.0),
                orientation=Quaternion(x=0.0, y=0.0, z=math.sin(half), w=math.cos(half)),
            )
        )
    return msg


def link_poses_arrays(msg: PoseArray) -> tuple[int, np.ndarray, np.ndarray]:
    """``(stamp_ns, joint_xy (N, 2), angle (N,))``; the angle is the rotation about +z."""
    xy = np.array([[p.position.x, p.position.y] for p in msg.poses], dtype=np.float64)
    ang = np.array(
        [2.0 * math.atan2(p.orientation.z, p.orientation.w) for p in msg.poses], dtype=np.float64
    )
    return time_to_ns(msg.header.stamp), xy.reshape(-1, 2), ang


# --------------------------------------------------------------------------- markers
def line_markers_msg(
    ns: int,
    segments: dict[str, np.ndarray],
    width_m: float = 0.001,
    frame_id: str = BODY_FRAME,
) -> MarkerArray:
    """A MarkerArray with one LINE_LIST marker per entry of ``segments``.

    Args:
        ns: stamp, ns.
        segments: marker namespace -> (M, 2, 3) array of line segments (start, end), m.
        width_m: line width, m.
        frame_id: frame of the points.
    """
    palette = [(0.1, 0.4, 0.9), (0.9, 0.4, 0.1), (0.2, 0.7, 0.3), (0.6, 0.2, 0.7)]
    out = MarkerArray()
    for i, (name, seg) in enumerate(segments.items()):
        seg = np.asarray(seg, dtype=np.float64).reshape(-1, 3)
        r, g, b = palette[i % len(palette)]
        m = Marker(ns=name, id=i, type=Marker.LINE_LIST, action=Marker.ADD)
        m.header.stamp = ns_to_time(ns)
        m.header.frame_id = frame_id
        m.pose.orientation.w = 1.0
        m.scale.x = float(width_m)
        m.color = ColorRGBA(r=r, g=g, b=b, a=1.0)
        m.points = [Point(x=float(x), y=float(y), z=float(z)) for x, y, z in seg]
        out.markers.append(m)
    return out


def diverging_colors(values: np.ndarray, limit: float) -> np.ndarray:
    """RGBA colours (N, 4) in [0, 1]: blue at -limit, white at 0, red at +limit (clipped)."""
    v = np.clip(np.asarray(values, dtype=np.float64) / float(limit), -1.0, 1.0)
    rgba = np.ones((v.size, 4))
    neg, pos = v < 0, v > 0
    rgba[neg, 0] = rgba[neg, 1] = 1.0 + v[neg]  # toward (0, 0, 1)
    rgba[pos, 1] = rgba[pos, 2] = 1.0 - v[pos]  # toward (1, 0, 0)
    return rgba


def triangle_marker(
    ns: int,
    name: str,
    marker_id: int,
    quads: np.ndarray,
    colors: np.ndarray,
    frame_id: str = BODY_FRAME,
) -> Marker:
    """A TRIANGLE_LIST marker of quadrilaterals, each split into (0, 1, 2) and (0, 2, 3).

    Args:
        ns: stamp, ns.
        name: marker namespace.
        marker_id: marker id.
        quads: (M, 4, 3) corners, m.
        colors: (M, 4) RGBA of each quad in [0, 1] (its six vertices take it).
        frame_id: frame of the corners.
    """
    q = np.asarray(quads, dtype=np.float64).reshape(-1, 4, 3)
    c = np.asarray(colors, dtype=np.float64).reshape(-1, 4)
    if c.shape[0] != q.shape[0]:
        raise ValueError(f"expected {q.shape[0]} colours, got {c.shape[0]}")
    # check_fields=False: the arrays are float64 by construction, and the per-field checks
    # of rosidl's Python classes would double the build time of a few thousand points.
    m = Marker(ns=name, id=marker_id, type=Marker.TRIANGLE_LIST, action=Marker.ADD)
    m.header.stamp = ns_to_time(ns)
    m.header.frame_id = frame_id
    m.pose.orientation.w = 1.0
    m.scale.x = m.scale.y = m.scale.z = 1.0
    m.color = ColorRGBA(r=1.0, g=1.0, b=1.0, a=1.0)
    tri = q[:, [0, 1, 2, 0, 2, 3]].reshape(-1, 3).tolist()
    m.points = [Point(x=x, y=y, z=z, check_fields=False) for x, y, z in tri]
    m.colors = [
        ColorRGBA(r=r, g=g, b=b, a=a, check_fields=False)
        for r, g, b, a in np.repeat(c, 6, 0).tolist()
    ]
    return m
