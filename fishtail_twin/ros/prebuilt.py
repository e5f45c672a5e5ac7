"""Pre-built outgoing messages of the lockstep nodes: built once, refilled every step.

Building a message from scratch costs 8-16 us in rclpy (the constructor, the per-field
checks of the generated Python classes, the nested header and time objects); refilling one
costs about 1 us: the names, frame, layout and nested objects stay, and the float64
arrays go in as ``array.array('d')`` made from the NumPy buffer (the generated setters
take those without looping over the values). rclpy serializes a message inside
``publish``, so the same object can be refilled for the next step.

The contents are those of the :mod:`fishtail_twin.ros.convert` functions of the same
names (tests/ros/test_prebuilt.py checks the CDR bytes are identical).
"""

from __future__ import annotations

import array
from collections.abc import Sequence

import numpy as np
from geometry_msgs.msg import Pose, PoseArray, WrenchStamped
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64MultiArray, Header, MultiArrayDimension

from fishtail_twin.ros.convert import BODY_FRAME, joint_names

__all__ = [
    "float64_array",
    "JointStateOut",
    "StampedArrayOut",
    "WrenchOut",
    "PressureOut",
    "ClockOut",
    "PosesOut",
]


def float64_array(values: np.ndarray) -> array.array:
    """A float64 NumPy array (any shape, row-major) as ``array.array('d')``."""
    return array.array("d", np.ascontiguousarray(values, dtype=np.float64).tobytes())


def _stamp(header: Header, ns: int) -> None:
    sec, nanosec = divmod(ns, 1_000_000_000)
    header.stamp.sec = sec
    header.stamp.nanosec = nanosec


class JointStateOut:
    """A JointState of ``joint_1..joint_n`` (:func:`convert.joint_state_msg`)."""

    def __init__(self, n: int, frame_id: str = BODY_FRAME):
        self.msg = JointState(name=joint_names(n))
        self.msg.header.frame_id = frame_id

    def fill(
        self,
        ns: int,
        position: np.ndarray | None = None,
        velocity: np.ndarray | None = None,
        effort: np.ndarray | None = None,
    ) -> JointState:
        """The message at ``ns`` with these arrays (None: left empty)."""
        m = self.msg
        _stamp(m.header, ns)
        if position is not None:
            m.position = float64_array(position)
        if velocity is not None:
            m.velocity = float64_array(velocity)
        if effort is not None:
            m.effort = float64_array(effort)
        return m


class StampedArrayOut:
    """A stamped Float64MultiArray of a fixed shape (:func:`convert.stamped_array_msg`)."""

    def __init__(self, shape: Sequence[int], labels: Sequence[str]):
        if len(labels) != len(shape):
            raise ValueError(f"expected {len(shape)} labels, got {len(labels)}")
        self.msg = Float64MultiArray()
        self._buf = np.zeros(1 + int(np.prod(shape)))
        stride = self._buf.size - 1
        for label, size in zip(labels, shape, strict=True):
            self.msg.layout.dim.append(MultiArrayDimension(label=label, size=size, stride=stride))
            stride //= max(size, 1)
        self.msg.layout.data_offset = 1
        self.shape = tuple(shape)

    def fill(self, t: float, *rows: np.ndarray) -> Float64MultiArray:
        """The message for time ``t`` (s, exact float64 in ``data[0]``) holding ``rows``
        stacked row-major (their sizes add up to the shape's)."""
        buf = self._buf
        buf[0] = t
        i = 1
        for r in rows:
            flat = np.ravel(r)
            buf[i : i + flat.size] = flat
            i += flat.size
        if i != buf.size:
            raise ValueError(f"expected {buf.size - 1} values for shape {self.shape}, got {i - 1}")
        self.msg.data = array.array("d", buf.tobytes())
        return self.msg


class WrenchOut:
    """A WrenchStamped (:func:`convert.wrench_msg`)."""

    def __init__(self, frame_id: str = BODY_FRAME):
        self.msg = WrenchStamped()
        self.msg.header.frame_id = frame_id

    def fill(self, ns: int, force: np.ndarray, torque: np.ndarray) -> WrenchStamped:
        m = self.msg
        _stamp(m.header, ns)
        f, tq = m.wrench.force, m.wrench.torque
        f.x, f.y, f.z = np.asarray(force, dtype=np.float64).tolist()
        tq.x, tq.y, tq.z = np.asarray(torque, dtype=np.float64).tolist()
        return m


class PressureOut:
    """A FluidPressure, variance 0 (:func:`convert.pressure_msg`)."""

    def __init__(self, frame_id: str = BODY_FRAME):
        self.msg = FluidPressure(variance=0.0)
        self.msg.header.frame_id = frame_id

    def fill(self, ns: int, pressure_pa: float) -> FluidPressure:
        _stamp(self.msg.header, ns)
        self.msg.fluid_pressure = float(pressure_pa)
        return self.msg


class ClockOut:
    """A ``/clock`` message (:func:`convert.clock_msg`)."""

    def __init__(self) -> None:
        self.msg = Clock()

    def fill(self, ns: int) -> Clock:
        sec, nanosec = divmod(ns, 1_000_000_000)
        self.msg.clock.sec = sec
        self.msg.clock.nanosec = nanosec
        return self.msg


class PosesOut:
    """A PoseArray of ``n`` link poses (:func:`convert.link_poses_msg`): origin at the
    joint (z = 0), rotated by phi_i about +z; the quaternions for all links in one NumPy
    call."""

    def __init__(self, n: int, frame_id: str = BODY_FRAME):
        self.msg = PoseArray(poses=[Pose() for _ in range(n)])
        self.msg.header.frame_id = frame_id

    def fill(self, ns: int, joint_xy: np.ndarray, angle: np.ndarray) -> PoseArray:
        m = self.msg
        _stamp(m.header, ns)
        half = 0.5 * np.asarray(angle, dtype=np.float64)
        rows = zip(
            np.asarray(joint_xy, dtype=np.float64).tolist(),
            np.sin(half).tolist(),
            np.cos(half).tolist(),
            strict=True,
        )
        for pose, ((x, y), s, c) in zip(m.poses, rows, strict=True):
            pose.position.x, pose.position.y = x, y
            pose.orientation.z, pose.orientation.w = s, c
        return m
