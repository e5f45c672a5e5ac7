"""Simulated sensors: what the robot's sensors would see of the twin (no rclpy).

* :mod:`.signals`: the physical quantity each sensor measures, from the twin's state (the
  load cell's wrench at the clamp, the IMU's specific force and rates);
* :mod:`.filters`: the signal chain's parts (Butterworth low-pass, fractional delay);
* :mod:`.model`: :class:`SensorModel`, one sensor's chain (low-pass, latency, bias,
  seeded noise) fed one sample per twin step, and the builders from ``sensors.yaml``.

The ROS sensors stage (:mod:`fishtail_twin.ros.sensors`) and the twin's predictions of a
recording (:mod:`fishtail_twin.core.drive`) call the same code, so a prediction is the
published sensor without its noise.
"""

from fishtail_twin.core.sensors.model import (
    SENSOR_CHANNELS,
    SensorModel,
    sensor_model,
)

__all__ = ["SensorModel", "sensor_model", "SENSOR_CHANNELS"]
