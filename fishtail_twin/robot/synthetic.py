"""Synthetic "robot" data made by the twin itself: recordings offline, and the params
directory of a robot whose parameters and sensors differ from the twin's.

:func:`synthetic_recording` runs the twin on its own pump with the noisy sensor models of
``sensors.yaml`` (:func:`fishtail_twin.core.drive.predict` with ``noise=True``: the same
code and seeds as the ROS stage, so the same numbers) and returns them as a
:class:`~fishtail_twin.robot.recording.Recording`: test data for ``fit`` and ``compare``
when there is no robot. ``launch --sensors --record`` makes the same data as a bag.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from fishtail_twin.config import SensorsConfig, TwinConfig
from fishtail_twin.core.drive import predict
from fishtail_twin.core.sensors.model import channel_names
from fishtail_twin.robot.recording import Recording, Series

__all__ = ["synthetic_recording", "noise_levels", "robot_config"]


def synthetic_recording(
    cfg: TwinConfig,
    sensors: SensorsConfig,
    duration_s: float,
    groups: Sequence[str] = ("pressure", "command", "joint_states", "wrench"),
    water: str | None = None,
    free: bool = False,
) -> Recording:
    """The sensors ``groups`` of a run of ``cfg`` for ``duration_s``, stamped with sim
    time as the launched twin stamps them."""
    pred = predict(cfg, sensors, None, duration_s, groups, water, free, noise=True)
    specs = sensors.specs()
    n = cfg.chain.n_joints
    series = {}
    for name, (t, y) in pred.series.items():
        t_ns = np.round(t * 1e9).astype(np.int64)
        series[name] = Series(name, specs[name].topic.name, t_ns, y, channel_names(name, n))
    return Recording("<synthetic>", series)


def noise_levels(
    cfg: TwinConfig,
    sensors: SensorsConfig,
    fraction: float,
    duration_s: float,
    water: str | None = None,
) -> SensorsConfig:
    """``sensors`` with the clamped fish's noise levels set to ``fraction`` of the peak
    amplitude (half the peak-to-peak range) of what each measures in a run of ``cfg``:
    the pressure's; the largest joint's for the joint sensor; the larger of the thrust's
    and the side force's for the load cell's forces, the yaw moment's for its torques.
    The pump command (a log, not a measurement) keeps its own."""
    groups = ["pressure", "joint_states", "wrench"]
    pred = predict(cfg, sensors, None, duration_s, groups, water, raw=groups)

    def amp(name: str) -> np.ndarray:
        y = pred.series[name][1]
        return 0.5 * (y.max(axis=0) - y.min(axis=0))

    aw = amp("wrench")
    joints = dataclasses.replace(
        sensors.joint_states, noise_std_rad=fraction * float(amp("joint_states").max())
    )
    cell = dataclasses.replace(
        sensors.wrench,
        force_noise_std_n=fraction * float(aw[:2].max()),
        torque_noise_std_nm=fraction * float(aw[5]),
    )
    pressure = dataclasses.replace(
        sensors.pressure, noise_std_pa=fraction * float(amp("pressure")[0])
    )
    return dataclasses.replace(sensors, pressure=pressure, joint_states=joints, wrench=cell)


def robot_config(
    dst: str | os.PathLike,
    base: str | os.PathLike | None = None,
    scale: Mapping[str, float] | None = None,
    noise_fraction: float | None = None,
    duration_s: float = 20.0,
    **sections: dict[str, Any],
) -> Path:
    """Write the params directory of a synthetic "robot": ``base`` (default the shipped
    params files) with the keys of ``scale`` (``chain.stiffness_nm_per_rad``: every element
    times the factor), the fields of ``sections`` replaced (``pump={"waveform": "square"}``)
    and, with ``noise_fraction``, its sensors' noise at that fraction of their signals'
    amplitudes (:func:`noise_levels`, from a run of ``duration_s``). Returns ``dst``."""
    from fishtail_twin.config import (
        SECTIONS,
        config_variant,
        load_config,
        load_named_section,
        write_params_file,
    )

    cfg = load_config(base)
    changes: dict[str, dict[str, Any]] = {k: dict(v) for k, v in sections.items()}
    for key, factor in (scale or {}).items():
        section, field = key.split(".", 1)
        value = getattr(getattr(cfg, section), field)
        scaled = tuple(v * factor for v in value) if isinstance(value, tuple) else value * factor
        changes.setdefault(section, {})[field] = scaled
    out = config_variant(dst, base, **changes)
    if noise_fraction is not None:
        robot = load_config(out)
        sensors = load_named_section("sensors", out)
        noisy = noise_levels(robot, sensors, noise_fraction, duration_s)
        header = f"sensors of a synthetic robot: noise {100 * noise_fraction:g} % of each signal"
        write_params_file(noisy, out / "sensors.yaml", SECTIONS["sensors"].key, header=header)
    return Path(out)
