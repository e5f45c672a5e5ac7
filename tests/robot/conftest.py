"""Synthetic "robot" recordings made by the twin itself (``launch --sensors --record``).

The robot is the twin with its chain perturbed (stiffness x 1.15, damping x 0.80, pressure
torque x 1.12) and a slower pump (lag 40 ms against the twin's 20 ms), driven by a square
wave at 1 Hz and 250 kPa (a switching pump: it rings the tail's wet mode, which carries the
damping),
its sensors noisy at 2 % of their signals' amplitudes and delayed as ``sensors.yaml``
says (joint sensor 40 ms, load cell 10 Hz second-order + 5 ms). The stand-in water keeps
the tests fast and independent of the panel method's numbers.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from fishtail_twin.robot.synthetic import robot_config
from fishtail_twin.ros.launch import launch_twin

#: The robot's truth against the twin's defaults.
TRUTH = {
    "chain.stiffness_nm_per_rad*": 1.15,
    "chain.damping_nms_per_rad*": 0.80,
    "chain.torque_poly_coeffs*": 1.12,
}
LAG_S = 0.04
#: Below the rated 300 kPa, so that the noisy measured pressure is never clipped.
AMPLITUDE_PA = 250000.0
DURATION_S = 20.0


def record(config: Path, bag: Path, duration_s: float, **options) -> Path:
    """``launch --sensors --record bag`` for ``duration_s`` of sim time (lockstep)."""
    result = launch_twin(config, duration_s, record=str(bag), sensors=True, **options)
    assert result.ok, result.message
    rec = result.recording
    assert rec is not None and rec["messages"] == rec["expected_messages"], rec
    return bag


@pytest.fixture(scope="session")
def twin_config(tmp_path_factory) -> Path:
    """The twin's own params: the defaults with the stand-in water."""
    return robot_config(tmp_path_factory.mktemp("twin"), hydro={"model": "standin"})


@pytest.fixture(scope="session")
def robot_bag(tmp_path_factory) -> Path:
    """20 s of the perturbed robot (see the module docstring)."""
    work = tmp_path_factory.mktemp("robot")
    scale = {k.rstrip("*"): v for k, v in TRUTH.items()}
    config = robot_config(
        work / "config",
        scale=scale,
        noise_fraction=0.02,
        duration_s=DURATION_S,
        hydro={"model": "standin"},
        pump={"waveform": "square", "amplitude_pa": AMPLITUDE_PA, "lag_time_constant_s": LAG_S},
    )
    return record(config, work / "bag", DURATION_S)
