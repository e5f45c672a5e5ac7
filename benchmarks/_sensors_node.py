"""Helper of the ``sensors`` suite: the sensors stage as a node of its own (the placement
the product does not use; it is measured against the one it does).

``python -m benchmarks._sensors_node CONFIG_DIR`` runs ``/fishtail/sensors``: it
subscribes to the twin's ground truth (``pump/pressure``, ``joint_states``,
``dynamics/joint_accelerations``, ``hydro/wrench``), pairs them by stamp and publishes the
pressure, joint and load-cell sensors of ``sensors.yaml`` through the product's own models
and messages (:mod:`fishtail_twin.ros.sensors`), as the nodes that own the data do with
``launch --sensors``. It cannot log the pump command (the pump publishes only its output),
so the suite leaves that sensor out of both placements.
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np
from rclpy.node import Node

from fishtail_twin.config import TwinConfig, load_config, load_named_section
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.core.sensors.model import sensor_model
from fishtail_twin.core.sensors.signals import load_cell
from fishtail_twin.ros import convert, topics
from fishtail_twin.ros.sensors import SensorMessages
from fishtail_twin.ros.spin import run_node

SENSORS = ("pressure", "joint_states", "wrench")


class SensorsNode(Node):
    """The sensors stage as its own node (see the module docstring)."""

    def __init__(self, cfg: TwinConfig):
        super().__init__("sensors", namespace=cfg.topics.namespace)
        self.cfg = cfg
        sensors = load_named_section("sensors", cfg.directory)
        self.sensors = sensors
        self.chain = Chain(cfg.robot, cfg.chain)
        n, dt = cfg.chain.n_joints, cfg.chain.dt_s
        self.models = {g: sensor_model(sensors, g, dt, n) for g in SENSORS}
        self.msgs = SensorMessages(sensors, n)
        specs = sensors.specs()
        self.pubs = {g: topics.publisher(self, specs[g].topic) for g in SENSORS}
        self.parts: dict[int, dict[str, Any]] = {}
        t = cfg.topics
        topics.subscription(self, t.pressure, self._on_pressure)
        topics.subscription(self, t.joint_states, self._on_joints)
        topics.subscription(self, t.joint_accelerations, self._on_qdd)
        topics.subscription(self, t.hydro_wrench, self._on_wrench)

    def _publish(self, g: str, ns: int, x: np.ndarray) -> None:
        y = self.models[g].push(x)
        self.pubs[g].publish(self.msgs.message(g, ns, y))

    def _on_pressure(self, msg: Any) -> None:
        ns, p = convert.pressure_from_msg(msg)
        self._publish("pressure", ns, np.array([p]))

    def _on_joints(self, msg: Any) -> None:
        ns, q, qd, _ = convert.joint_state_arrays(msg)
        self._publish("joint_states", ns, q)
        self._add(ns, "q", (q, qd))

    def _on_qdd(self, msg: Any) -> None:
        t, qdd = convert.stamped_array_from_msg(msg)
        self._add(convert.seconds_to_ns(t), "qdd", qdd)

    def _on_wrench(self, msg: Any) -> None:
        ns, f, m = convert.wrench_arrays(msg)
        self._add(ns, "wrench", (f, m))

    def _add(self, ns: int, part: str, value: Any) -> None:
        parts = self.parts.setdefault(ns, {})
        parts[part] = value
        if len(parts) < 3:
            return
        del self.parts[ns]
        for old in [k for k in self.parts if k < ns]:
            del self.parts[old]
        (q, qd), qdd, (force, moment) = parts["q"], parts["qdd"], parts["wrench"]
        kin = self.chain.kinematics(ChainState(ns * 1e-9, q, qd, qdd, qdd, qdd * 0.0))
        x = self.sensors.wrench.position_x_m
        self._publish("wrench", ns, load_cell(self.chain.inertia, kin, force, moment, x))


def main() -> int:
    cfg = load_config(sys.argv[1])
    return run_node(lambda: SensorsNode(cfg), [])


if __name__ == "__main__":
    sys.exit(main())
