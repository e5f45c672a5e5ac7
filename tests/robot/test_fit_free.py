"""``fit`` of the free-swimming fish from its IMU and joint sensors (offline recording:
the sensors stage's numbers without ROS, tests/ros/test_sensors_stage.py)."""

from __future__ import annotations

import pytest

from fishtail_twin.config import load_config, load_named_section
from fishtail_twin.robot.fit import FitOptions, Runner, fit
from fishtail_twin.robot.synthetic import robot_config, synthetic_recording
from fishtail_twin.sweep_engine import SerialEngine

pytestmark = pytest.mark.slow


def test_free_fish_stiffness_from_imu_and_joints(tmp_path):
    robot = robot_config(
        tmp_path / "robot", scale={"chain.stiffness_nm_per_rad": 1.15}, hydro={"model": "standin"}
    )
    cfg, sensors = load_config(robot), load_named_section("sensors", robot)
    rec = synthetic_recording(cfg, sensors, 10.0, ("pressure", "joint_states", "imu"), free=True)
    twin = load_config(robot_config(tmp_path / "twin", hydro={"model": "standin"}))
    with Runner(SerialEngine()) as runner:
        res = fit(rec, twin, sensors, "chain.stiffness_nm_per_rad*", FitOptions(), runner)
    assert res.setup.free and "imu" in res.setup.outputs  # a recording with an IMU, no clamp
    assert {"imu.angular_velocity_z", "imu.linear_acceleration_y"} <= set(res.rms_after)
    assert res.stats is not None
    (value,), (se,) = res.values, res.stats.std_error
    assert abs(value / 1.15 - 1) < 0.03 and abs(value - 1.15) <= 2 * se
