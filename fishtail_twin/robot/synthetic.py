"""A "robot" recording made by the twin itself, offline: its sensors' readings as the
sensors stage publishes them (``launch --sensors``), without ROS.

:func:`synthetic_recording` runs the twin on its own pump with the noisy sensor models of
``sensors.yaml`` (:func:`fishtail_twin.core.drive.predict` with ``noise=True``: the same
code and seeds as the ROS stage, so the same numbers) and returns them as a
:class:`~fishtail_twin.robot.recording.Recording`: test data for ``fit`` and ``compare``
when there is no robot. ``launch --sensors --record`` makes the same data as a bag.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from fishtail_twin.config import SensorsConfig, TwinConfig
from fishtail_twin.core.drive import predict
from fishtail_twin.core.sensors.model import channel_names
from fishtail_twin.robot.recording import Recording, Series

__all__ = ["synthetic_recording"]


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
