"""The simulated sensors' config section (``sensors.yaml``; :mod:`fishtail_twin.core.sensors`).

One nested section per sensor, each with the same signal chain (the core's
:class:`~fishtail_twin.core.sensors.model.SensorModel`)::

    y(t_k) = lowpass(x)(t_k - latency_s) + bias + noise_k,   noise_k ~ N(0, noise_std^2)

``filter_order`` 0 is no filter, 1 a first-order low-pass, 2 a second-order Butterworth
low-pass, both at ``cutoff_hz`` (which must lie below the Nyquist frequency of the twin's
step, 1 / (2 dt_s), a rule checked when a model is built). Each sensor draws its noise from
its own generator seeded with ``seed``, so a run repeats exactly; ``enabled: false``
switches one off. An optional section: only the sensors stage (``launch --sensors``) and
``fit`` / ``compare`` / ``launch --follow`` read it (``load_named_section("sensors", dir)``).
"""

from __future__ import annotations

from dataclasses import dataclass

from fishtail_twin.config.schema import Section, param, require
from fishtail_twin.config.sections import TopicSpec

__all__ = [
    "SensorSpec",
    "PressureSensorConfig",
    "JointSensorConfig",
    "LoadCellConfig",
    "ImuConfig",
    "SensorsConfig",
    "SENSOR_FILTER_ORDERS",
]

#: 0: no filter; 1: first-order low-pass; 2: second-order Butterworth low-pass.
SENSOR_FILTER_ORDERS = (0, 1, 2)


@dataclass(frozen=True)
class SensorSpec(Section):
    """What every sensor has: its switch, topic, seed, bandwidth and latency."""

    enabled: bool = param("", "publish this sensor (the stage itself: launch --sensors)")
    topic: TopicSpec = param("", "where it publishes")
    seed: int = param("1", "seed of its noise generator (a run repeats exactly)", ge=0)
    filter_order: int = param("1", "0: none; 1: first-order; 2: Butterworth low-pass", ge=0, le=2)
    cutoff_hz: float = param("Hz", "-3 dB frequency of the low-pass", gt=0)
    latency_s: float = param("s", "delay between the physical value and its message", ge=0)


@dataclass(frozen=True)
class PressureSensorConfig(SensorSpec):
    """A pressure transducer on the chambers, or the pump command as the robot logs it
    (``sensor_msgs/FluidPressure``, differential pressure, Pa)."""

    noise_std_pa: float = param("Pa", "standard deviation of the white noise", ge=0)
    bias_pa: float = param("Pa", "constant offset")


@dataclass(frozen=True)
class JointSensorConfig(SensorSpec):
    """Bend of every joint (``sensor_msgs/JointState``, position only, rad), e.g. from
    markers tracked by a camera."""

    noise_std_rad: float = param("rad", "standard deviation of the white noise", ge=0)
    bias_rad: float = param("rad", "constant offset, every joint")


@dataclass(frozen=True)
class LoadCellConfig(SensorSpec):
    """The load cell between the clamp and the fore body (``geometry_msgs/WrenchStamped``,
    frame ``fish_body``): the force and moment the fish puts on the clamp, moment about the
    point (``position_x_m``, 0, 0); see :func:`fishtail_twin.core.sensors.signals.load_cell`."""

    force_noise_std_n: float = param("N", "standard deviation of force.x, force.y noise", ge=0)
    torque_noise_std_nm: float = param("N*m", "standard deviation of torque.z noise", ge=0)
    force_bias_n: tuple[float, ...] = param("N", "offsets of force x, y, z")
    torque_bias_nm: tuple[float, ...] = param("N*m", "offsets of torque x, y, z")
    position_x_m: float = param("m", "x of the cell's reference point on the body axis")

    def rules(self) -> None:
        for key in ("force_bias_n", "torque_bias_nm"):
            n = len(getattr(self, key))
            require(n == 3, key, f"expected 3 values (x, y, z), got {n}")


@dataclass(frozen=True)
class ImuConfig(SensorSpec):
    """An IMU on the fore body of the free fish (``sensor_msgs/Imu``, frame ``fish_body``):
    heading, yaw rate and specific force at (``position_x_m``, 0, 0); see
    :func:`fishtail_twin.core.sensors.signals.imu`."""

    accel_noise_std_m_s2: float = param("m/s^2", "accelerometer noise, each axis", ge=0)
    gyro_noise_std_rad_s: float = param("rad/s", "gyroscope noise, each axis", ge=0)
    yaw_noise_std_rad: float = param("rad", "noise of the heading (orientation)", ge=0)
    accel_bias_m_s2: tuple[float, ...] = param("m/s^2", "accelerometer offsets x, y, z")
    gyro_bias_rad_s: tuple[float, ...] = param("rad/s", "gyroscope offsets x, y, z")
    position_x_m: float = param("m", "x of the IMU on the body axis")
    gravity_m_s2: float = param("m/s^2", "g; an accelerometer at rest reads +g along +z", ge=0)

    def rules(self) -> None:
        for key in ("accel_bias_m_s2", "gyro_bias_rad_s"):
            n = len(getattr(self, key))
            require(n == 3, key, f"expected 3 values (x, y, z), got {n}")


@dataclass(frozen=True)
class SensorsConfig(Section):
    """The simulated sensors (``sensors.yaml``); see the module docstring.

    ``pressure`` measures the chamber pressure, ``command`` logs the pump's command before
    its hydraulic lag (what a robot's controller sends; a clean input for ``fit`` of the
    lag), ``joint_states`` the tail's bend, ``wrench`` the load cell at the clamp (clamped
    fish only) and ``imu`` the fore body's motion (free fish only).
    """

    pressure: PressureSensorConfig = param("", "chamber pressure transducer")
    command: PressureSensorConfig = param("", "the pump command as logged")
    joint_states: JointSensorConfig = param("", "bend per joint")
    wrench: LoadCellConfig = param("", "load cell at the clamp")
    imu: ImuConfig = param("", "IMU on the fore body (free swimming)")

    def specs(self) -> dict[str, SensorSpec]:
        """Every sensor by name (``pressure``, ``command``, ...), in the file's order."""
        return {
            "pressure": self.pressure,
            "command": self.command,
            "joint_states": self.joint_states,
            "wrench": self.wrench,
            "imu": self.imu,
        }
