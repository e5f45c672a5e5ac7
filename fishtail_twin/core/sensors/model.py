"""One sensor's signal chain, fed the physical quantity once per twin step.

y_k = D(L(x))_k + bias + sigma * n_k: the low-pass L (:class:`~.filters.LowPass`, or none
for ``filter_order: 0``), the latency D (:class:`~.filters.Delay`), the constant bias and
white Gaussian noise n_k ~ N(0, 1) per channel from the sensor's own
``numpy.random.Generator`` (PCG64) seeded with its ``seed``: the same seed gives the same
noise, sample for sample, in the ROS nodes and offline. ``noise=False`` gives the
deterministic part alone, which is what the twin predicts a sensor reads.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from fishtail_twin.config import (
    ImuConfig,
    JointSensorConfig,
    LoadCellConfig,
    PressureSensorConfig,
    SensorsConfig,
    SensorSpec,
)
from fishtail_twin.core.sensors.filters import Delay, LowPass
from fishtail_twin.core.sensors.signals import IMU_CHANNELS, LOAD_CELL_CHANNELS
from fishtail_twin.errors import ConfigError

__all__ = ["SensorModel", "sensor_model", "channel_names", "SENSOR_CHANNELS", "noise_and_bias"]

#: Channels of each sensor (``joint_states``: one per joint, see :func:`channel_names`).
SENSOR_CHANNELS: dict[str, tuple[str, ...]] = {
    "pressure": ("fluid_pressure",),
    "command": ("fluid_pressure",),
    "wrench": LOAD_CELL_CHANNELS,
    "imu": IMU_CHANNELS,
}


def channel_names(sensor: str, n_joints: int) -> tuple[str, ...]:
    """The channels of ``sensor`` (``joint_states``: ``joint_1 .. joint_n``)."""
    if sensor == "joint_states":
        return tuple(f"joint_{i + 1}" for i in range(n_joints))
    return SENSOR_CHANNELS[sensor]


class SensorModel:
    """The chain of one sensor over ``n`` channels, sampled every ``dt_s``.

    Args:
        spec: the sensor's section of ``sensors.yaml`` (filter, cutoff, latency, seed).
        dt_s: the twin's step (one sample per step).
        noise_std: per-channel noise standard deviation (n,).
        bias: per-channel offset (n,).
        noise: add the noise (False: the deterministic part, the twin's prediction).
        where: the key prefix of config errors (``sensors.yaml`` ``wrench``).

    Raises:
        ConfigError: a cutoff at or above the Nyquist frequency of the step.
    """

    def __init__(
        self,
        spec: SensorSpec,
        dt_s: float,
        noise_std: Sequence[float],
        bias: Sequence[float],
        noise: bool = True,
        where: str = "",
    ):
        self.spec = spec
        self.noise_std = np.asarray(noise_std, dtype=float)
        self.bias = np.asarray(bias, dtype=float)
        n = self.noise_std.size
        self.n = n
        self.lowpass: LowPass | None = None
        if spec.filter_order > 0:
            try:
                self.lowpass = LowPass(spec.filter_order, spec.cutoff_hz, dt_s, n)
            except ValueError as exc:
                raise ConfigError(
                    f"{exc} of the twin's step (chain.yaml dt_s = {dt_s:g} s); lower it or "
                    "set filter_order: 0",
                    file="sensors.yaml",
                    key=f"{where}.cutoff_hz" if where else "cutoff_hz",
                ) from None
        self.delay = Delay(spec.latency_s, dt_s)
        self.rng = np.random.default_rng(spec.seed) if noise else None

    def push(self, x: np.ndarray) -> np.ndarray:
        """The sensor's reading at this step for the physical value ``x`` (n,)."""
        y = np.asarray(x, dtype=float)
        if self.lowpass is not None:
            y = self.lowpass.push(y)
        y = self.delay.push(y) + self.bias
        if self.rng is not None:
            y = y + self.noise_std * self.rng.standard_normal(self.n)
        return y


def noise_and_bias(name: str, spec: SensorSpec, n_joints: int) -> tuple[list[float], list[float]]:
    """Per-channel noise standard deviations and offsets of sensor ``name``."""
    if isinstance(spec, PressureSensorConfig):
        return [spec.noise_std_pa], [spec.bias_pa]
    if isinstance(spec, JointSensorConfig):
        return [spec.noise_std_rad] * n_joints, [spec.bias_rad] * n_joints
    if isinstance(spec, LoadCellConfig):
        f, t = spec.force_noise_std_n, spec.torque_noise_std_nm
        return [f, f, f, t, t, t], [*spec.force_bias_n, *spec.torque_bias_nm]
    if isinstance(spec, ImuConfig):
        a, g = spec.accel_noise_std_m_s2, spec.gyro_noise_std_rad_s
        return (
            [spec.yaw_noise_std_rad, g, g, g, a, a, a],
            [0.0, *spec.gyro_bias_rad_s, *spec.accel_bias_m_s2],
        )
    raise TypeError(f"unknown sensor section {type(spec).__name__} ({name})")


def sensor_model(
    sensors: SensorsConfig, name: str, dt_s: float, n_joints: int, noise: bool = True
) -> SensorModel:
    """The model of sensor ``name`` (``pressure``, ``command``, ``joint_states``,
    ``wrench``, ``imu``) of ``sensors.yaml``."""
    spec = sensors.specs()[name]
    std, bias = noise_and_bias(name, spec, n_joints)
    return SensorModel(spec, dt_s, std, bias, noise=noise, where=name)
