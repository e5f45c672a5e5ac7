"""Helpers shared by the ROS tests: synthetic bags written without ROS.

``make_bag`` (and the ``write_bag`` fixture that hands it out) writes a bag of JointState
and WrenchStamped messages whose CDR bytes come from rosbags, an independent serializer.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from fishtail_twin.ros.bag.qos import qos_dict
from fishtail_twin.ros.bag.writer import BagWriter

TS = get_typestore(Stores.ROS2_JAZZY)
JS = "sensor_msgs/msg/JointState"
WR = "geometry_msgs/msg/WrenchStamped"


def _stamp(i: int):
    T = TS.types["builtin_interfaces/msg/Time"]
    return T(sec=i // 100, nanosec=(i % 100) * 10_000_000)


def _joint_state_cdr(i: int) -> bytes:
    """CDR of a 4-joint JointState for step i, made by rosbags (no rclpy)."""
    H, M = TS.types["std_msgs/msg/Header"], TS.types[JS]
    k = np.arange(4.0)
    msg = M(
        header=H(stamp=_stamp(i), frame_id="fish_body"),
        name=[f"joint_{j + 1}" for j in range(4)],
        position=i + k / 10,
        velocity=-(i + k / 10),
        effort=0.5 * i + k,
    )
    return bytes(TS.serialize_cdr(msg, JS))


def _wrench_cdr(i: int) -> bytes:
    H, W = TS.types["std_msgs/msg/Header"], TS.types[WR]
    V, Wr = TS.types["geometry_msgs/msg/Vector3"], TS.types["geometry_msgs/msg/Wrench"]
    msg = W(
        header=H(stamp=_stamp(i), frame_id="fish_body"),
        wrench=Wr(force=V(x=i / 1000, y=-i / 1000, z=0.0), torque=V(x=0.0, y=0.0, z=2.0 * i)),
    )
    return bytes(TS.serialize_cdr(msg, WR))


def make_bag(path: Path, n: int = 200, **options) -> Path:
    """n JointState + n WrenchStamped at 100 Hz log time (10 ms apart)."""
    with BagWriter(path, **options) as w:
        w.add_topic("/fishtail/joint_states", JS, [qos_dict(depth=10)])
        w.add_topic("/fishtail/hydro/wrench", WR, [qos_dict(reliability="best_effort")])
        for i in range(n):
            t = i * 10_000_000
            w.write("/fishtail/joint_states", _joint_state_cdr(i), t, t + 1, sequence=i)
            w.write("/fishtail/hydro/wrench", _wrench_cdr(i), t, t + 1, sequence=i)
    return path


@pytest.fixture(scope="session")
def write_bag():
    """``write_bag(path, n=200, **BagWriter options) -> path``: see :func:`make_bag`."""
    return make_bag


@pytest.fixture(scope="session")
def joint_state_cdr():
    """``joint_state_cdr(i) -> bytes``: the JointState of step i that ``write_bag`` writes."""
    return _joint_state_cdr
