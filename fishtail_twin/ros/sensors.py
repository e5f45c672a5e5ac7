"""The sensors stage in ROS: what the robot's sensors would publish, from the nodes that
own the data (``launch --sensors``; ``sensors.yaml``).

Each twin node that owns a sensor's quantity hosts that sensor (:class:`SensorStage`)
and publishes it right after the ground truth it derives from, stamped with the same
sim time, through the core's :class:`~fishtail_twin.core.sensors.model.SensorModel`
(filter, latency, bias, seeded noise; so the numbers are those of the offline
:func:`fishtail_twin.core.drive.predict` with ``noise=True``, bit for bit):

* the pump node: ``pressure`` (the chamber pressure p(t_k)) and ``command`` (the pump's
  command c(t_k) before its lag), at t_1..t_N;
* the dynamics node: ``joint_states`` (positions only) at t_0..t_N, and in free mode
  ``imu``;
* the hydro node: ``wrench``, the load cell at the clamp
  (:func:`fishtail_twin.core.sensors.signals.load_cell`), clamped mode, at t_0..t_N.

Hosting them there, rather than in a node of their own that subscribes to the ground
truth, costs less per lockstep step (BENCHMARKS.md, ``bench sensors``). The stage is off
unless the node parameter ``sensors`` is true (``launch --sensors`` sets it); its settings
are read from ``sensors.yaml`` in the node's config directory; ``enabled: false`` leaves
one sensor out. The ground-truth topics do not change either way.
"""

from __future__ import annotations

import array
from collections.abc import Collection, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from geometry_msgs.msg import WrenchStamped
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, Imu, JointState

from fishtail_twin.config import (
    ImuConfig,
    SensorsConfig,
    TopicSpec,
    TwinConfig,
    load_config,
    load_named_section,
)
from fishtail_twin.core.sensors.model import SensorModel, sensor_model
from fishtail_twin.core.sensors.signals import heading_quaternion
from fishtail_twin.ros import topics
from fishtail_twin.ros.convert import BODY_FRAME, joint_names

__all__ = [
    "SensorStage",
    "SensorMessages",
    "OWNERS",
    "RESIDUAL_NAMES",
    "residual_topic",
    "sensor_topics",
    "sensor_counts",
    "observed_topics",
]

#: Which node hosts which sensor.
OWNERS: dict[str, tuple[str, ...]] = {
    "pump": ("pressure", "command"),
    "dynamics": ("joint_states", "imu"),
    "hydro": ("wrench",),
}


#: What ``launch --follow`` can publish a residual of, with its message type.
RESIDUAL_NAMES = {
    "joint_states": "sensor_msgs/msg/JointState",
    "wrench": "geometry_msgs/msg/WrenchStamped",
    "imu": "sensor_msgs/msg/Imu",
}


def residual_topic(namespace: str, name: str) -> str:
    """``/fishtail/residual/NAME``: measured minus predicted (:mod:`.follow_node`)."""
    return f"{namespace.rstrip('/')}/residual/{name}"


def observed_topics(cfg: TwinConfig) -> dict[str, TopicSpec]:
    """The topics of the twin meeting its robot, by name: the sensors stage's (from
    ``sensors.yaml``, if the config directory has it) and the residuals; the Foxglove
    bridge offers them beside ``topics.yaml``'s."""
    out = {
        residual_topic(cfg.topics.namespace, name): TopicSpec(
            residual_topic(cfg.topics.namespace, name), kind, "reliable", "volatile", 50
        )
        for name, kind in RESIDUAL_NAMES.items()
    }
    if (Path(cfg.directory) / "sensors.yaml").exists():
        sensors: SensorsConfig = load_named_section("sensors", cfg.directory)
        out.update({spec.topic.name: spec.topic for spec in sensors.specs().values()})
    return out


def _stamp(header: Any, ns: int) -> None:
    header.stamp.sec, header.stamp.nanosec = divmod(int(ns), 1_000_000_000)


class SensorMessages:
    """Pre-built messages of the sensors, refilled per sample (as
    :mod:`fishtail_twin.ros.prebuilt`); variances from the configured noise."""

    def __init__(self, sensors: SensorsConfig, n_joints: int):
        p, c = sensors.pressure, sensors.command
        self.pressure_msg = FluidPressure(variance=p.noise_std_pa**2)
        self.command_msg = FluidPressure(variance=c.noise_std_pa**2)
        self.joints_msg = JointState(name=joint_names(n_joints))
        self.wrench_msg = WrenchStamped()
        self.imu_msg = Imu()
        imu = sensors.imu
        cov = np.zeros(9)
        cov[8] = imu.yaw_noise_std_rad**2  # roll and pitch are exact: the fish stays level
        self.imu_msg.orientation_covariance = array.array("d", cov.tobytes())
        cov = np.eye(3).ravel() * imu.gyro_noise_std_rad_s**2
        self.imu_msg.angular_velocity_covariance = array.array("d", cov.tobytes())
        cov = np.eye(3).ravel() * imu.accel_noise_std_m_s2**2
        self.imu_msg.linear_acceleration_covariance = array.array("d", cov.tobytes())
        for m in (self.pressure_msg, self.command_msg, self.joints_msg, self.wrench_msg):
            m.header.frame_id = BODY_FRAME
        self.imu_msg.header.frame_id = BODY_FRAME

    def message(self, name: str, ns: int, y: np.ndarray) -> Any:
        """The message of sensor ``name`` at ``ns`` holding its reading ``y``."""
        if name in ("pressure", "command"):
            m = self.pressure_msg if name == "pressure" else self.command_msg
            m.fluid_pressure = float(y[0])
        elif name == "joint_states":
            m = self.joints_msg
            m.position = array.array("d", np.ascontiguousarray(y, dtype=np.float64).tobytes())
        elif name == "wrench":
            m = self.wrench_msg
            f, t = m.wrench.force, m.wrench.torque
            f.x, f.y, f.z, t.x, t.y, t.z = (float(v) for v in y)
        elif name == "imu":
            m = self.imu_msg
            o = m.orientation
            o.x, o.y, o.z, o.w = heading_quaternion(float(y[0]))
            w, a = m.angular_velocity, m.linear_acceleration
            w.x, w.y, w.z, a.x, a.y, a.z = (float(v) for v in y[1:])
        else:
            raise ValueError(f"unknown sensor {name!r}")
        _stamp(m.header, ns)
        return m


def sensor_topics(sensors: SensorsConfig, free: bool = False) -> list[str]:
    """The topics an enabled stage publishes (the IMU free, the load cell clamped)."""
    return list(sensor_counts(sensors, 0, free))


def sensor_counts(sensors: SensorsConfig, steps: int, free: bool = False) -> dict[str, int]:
    """Topic -> messages the stage publishes in a run of ``steps`` steps: the pressure and
    the command answer each clock (t_1..t_N), the others each state (t_0..t_N)."""
    skip = "wrench" if free else "imu"
    return {
        spec.topic.name: steps if name in OWNERS["pump"] else steps + 1
        for name, spec in sensors.specs().items()
        if spec.enabled and name != skip
    }


class SensorStage:
    """The sensors one node hosts (``owner``: ``pump``, ``dynamics`` or ``hydro``).

    Declares the node parameter ``sensors`` (bool, default false); when it is true, reads
    ``sensors.yaml`` from the config directory and makes a publisher and a model per
    enabled sensor of :data:`OWNERS` [owner].

    Args:
        node: the hosting node.
        owner: its role.
        twin_cfg: the node's config (its directory holds ``sensors.yaml``); None: the
            default params files.
        dt_s: the twin's step, one sample per step (default ``chain.yaml``'s).
        n_joints: the chain's joints (default ``chain.yaml``'s).
        skip: sensors this node leaves out (the IMU of a clamped fish).
    """

    def __init__(
        self,
        node: Node,
        owner: str,
        twin_cfg: TwinConfig | None,
        dt_s: float | None = None,
        n_joints: int | None = None,
        skip: Collection[str] = (),
    ):
        on = node.declare_parameter(
            "sensors",
            False,
            ParameterDescriptor(
                description="publish the simulated sensors of sensors.yaml this node owns",
                read_only=True,
            ),
        ).value
        self.models: dict[str, SensorModel] = {}
        self._pubs: dict[str, Any] = {}
        if not on:
            return
        twin = twin_cfg or load_config()
        cfg: SensorsConfig = load_named_section("sensors", twin.directory)
        self.config = cfg
        dt = twin.chain.dt_s if dt_s is None else dt_s
        n = twin.chain.n_joints if n_joints is None else n_joints
        self._msgs = SensorMessages(cfg, n)
        for name in OWNERS[owner]:
            spec = cfg.specs()[name]
            if spec.enabled and name not in skip:
                self.models[name] = sensor_model(cfg, name, dt, n)
                self._pubs[name] = topics.publisher(node, spec.topic)

    def __bool__(self) -> bool:
        return bool(self.models)

    def wants(self, name: str) -> bool:
        """Whether this node publishes sensor ``name``."""
        return name in self.models

    @property
    def imu_config(self) -> ImuConfig:
        return self.config.imu

    @property
    def load_cell_x_m(self) -> float:
        return self.config.wrench.position_x_m

    def publish(self, name: str, ns: int, x: np.ndarray | Sequence[float]) -> None:
        """Feed sensor ``name`` the physical value ``x`` at ``ns`` and publish its reading."""
        y = self.models[name].push(np.asarray(x, dtype=float))
        self._pubs[name].publish(self._msgs.message(name, ns, y))
