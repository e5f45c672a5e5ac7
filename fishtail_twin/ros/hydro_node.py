"""``/fishtail/hydro``: the water model as a ROS node (thin adapter).

For each chain state it receives (``joint_states`` q, qd and ``joint_accelerations`` qdd,
paired by stamp; see :mod:`fishtail_twin.ros.dynamics_node`) it rebuilds the link
kinematics with :meth:`Chain.kinematics`, calls the model's ``step(kin)`` once and
publishes, all stamped with that state's sim time:

* ``hydro/added_mass``: M_a (N x N, kg*m^2) plus, as a last row, the acceleration its
  reaction in the torques uses (``convert.added_mass_msg``) and ``hydro/joint_torques``
  (JointState, effort = generalized hydro torques Q_h incl. -M_a qdd, N*m): the lockstep
  answer the dynamics node waits for;
* ``hydro/link_wrenches/link_i``: force on link i and moment about its joint (this and the
  markers only while subscribed, :func:`fishtail_twin.ros.topics.wanted`);
* ``hydro/markers`` (at most ``markers_rate_hz`` in sim time): a line list of the tail
  (``tail``) and, for the panel method, triangle lists of its body panels (``panels``,
  coloured by the pressure coefficient Cp = (p - p_inf) / (rho U_ref^2 / 2), U_ref =
  ``markers_reference_speed_m_s``) and of its wake panels (``wakes``, coloured by the
  doublet strength mu), blue < 0 < red, saturating at ``markers_cp_limit`` and
  ``markers_mu_limit_m2_s`` (``convert.diverging_colors``). RViz and Foxglove draw them as
  they are; the Foxglove bridge (:mod:`fishtail_twin.ros.foxglove`) turns them into a
  ``foxglove.SceneUpdate``;
* ``hydro/wrench``, always last: total force and moment on the fish, frame ``fish_body``
  (force.x = thrust N, force.y = side force N, torque.z = yaw moment about the body origin
  N*m). Once it is out, every message of that step is (the launcher relies on it).

A free fish (the dynamics node's ``mode: free``; its ``joint_accelerations`` have 3 + N
components) is solved with the body's motion: :mod:`fishtail_twin.ros.free_swim` pairs
``dynamics/body_state`` with the joint messages and answers in the 3 + N coordinates.

The model is chosen by ``model`` in ``hydro.yaml``: ``panel`` (the panel method) or
``standin`` (the strip-theory stand-in, :mod:`fishtail_twin.core.hydro.standin`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from visualization_msgs.msg import MarkerArray

from fishtail_twin.config import HydroConfig, RobotConfig, TopicsConfig, TwinConfig, load_config
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.core.hydro.loads import HydroLoads, HydroModel
from fishtail_twin.core.kinematics import LinkKinematics
from fishtail_twin.core.scenario import make_water
from fishtail_twin.core.sensors.signals import load_cell
from fishtail_twin.ros import convert, prebuilt, topics
from fishtail_twin.ros.free_swim import FreeWater
from fishtail_twin.ros.params import ConfigParameters
from fishtail_twin.ros.sensors import SensorStage
from fishtail_twin.ros.spin import run_node
from fishtail_twin.ros.splits import Splits
from fishtail_twin.ros.timing import StepTimer

__all__ = ["HydroNode", "tail_segments", "main"]


def tail_segments(kin: LinkKinematics) -> np.ndarray:
    """Centre line of the tail at z = 0: joint i to joint i+1, the last to the fin tip;
    (N, 2, 3) segments, m."""
    pts = np.vstack([kin.joint_xy, kin.tip_xy[None, :]])
    seg = np.zeros((pts.shape[0] - 1, 2, 3))
    seg[:, 0, :2] = pts[:-1]
    seg[:, 1, :2] = pts[1:]
    return seg


class HydroNode(Node):
    """Hydro node.

    Args:
        base: the config directory's full config; only its ``chain`` section is used (for
            the kinematics), the rest comes from this node's parameters.
        namespace: node namespace (``topics.yaml``'s).
    """

    def __init__(self, base: TwinConfig, namespace: str = "/fishtail", **kwargs: Any):
        super().__init__("hydro", namespace=namespace, **kwargs)
        self.topics = ConfigParameters(self, TopicsConfig).config
        robot = ConfigParameters(self, RobotConfig).config
        hydro = ConfigParameters(self, HydroConfig).config
        cfg = dataclasses.replace(base, robot=robot, hydro=hydro, topics=self.topics)
        self.chain = Chain(cfg.robot, cfg.chain)
        self.rho = robot.water_density_kg_m3
        water = make_water(cfg, hydro.model)
        assert water is not None  # hydro.model is one of HYDRO_MODELS (panel, standin)
        self.water: HydroModel = water
        self.get_logger().info(f"water model: {hydro.model} ({type(self.water).__name__})")
        self.steps = 0
        self.step_timer = StepTimer()  # wall time of each water-model step
        self.splits = Splits()  # where the time per step goes (bench `ros`)
        self._q: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._qdd: dict[int, tuple[float, np.ndarray]] = {}
        self._done_ns = -1
        self._marker_period_ns = int(round(1e9 / self.topics.markers_rate_hz))
        self._marker_ns = -self._marker_period_ns
        t = self.topics
        self._pub_added = topics.publisher(self, t.hydro_added_mass)
        self._pub_torques = topics.publisher(self, t.hydro_joint_torques)
        self._pub_wrench = topics.publisher(self, t.hydro_wrench)
        self._pub_links = [
            topics.publisher(self, t.hydro_link_wrench, f"{t.hydro_link_wrench.name}/link_{i + 1}")
            for i in range(robot.n_links)
        ]
        self._pub_markers = topics.publisher(self, t.hydro_markers)
        self._answer = (self._pub_added, self._pub_torques)
        n = robot.n_links
        self._out_added = prebuilt.StampedArrayOut((n + 1, n), ["row", "col"])
        self._out_torques = prebuilt.JointStateOut(n)
        self._out_links = [prebuilt.WrenchOut() for _ in range(n)]
        self._out_wrench = prebuilt.WrenchOut()
        topics.subscription(self, t.joint_states, self._on_joint_states)
        topics.subscription(self, t.joint_accelerations, self._on_qdd)
        self.free = FreeWater(self, cfg, self._try_solve)  # used if the fish is free
        self.sensors = SensorStage(self, "hydro", base, cfg.chain.dt_s, n)  # launch --sensors

    def _on_joint_states(self, msg: JointState) -> None:
        with self.splits.section("callback"):
            with self.splits.section("convert"):
                ns, q, qd, _ = convert.joint_state_arrays(msg)
            if ns > self._done_ns:
                self._q[ns] = (q, qd)
                self._try_solve(ns)

    def _on_qdd(self, msg: Float64MultiArray) -> None:
        with self.splits.section("callback"):
            with self.splits.section("convert"):
                t, qdd = convert.stamped_array_from_msg(msg)
                ns = convert.seconds_to_ns(t)
            if ns > self._done_ns:
                self._qdd[ns] = (t, qdd)
                self._try_solve(ns)

    def _try_solve(self, ns: int) -> None:
        if ns not in self._q or ns not in self._qdd:
            return
        free = self.free.is_free(self._qdd[ns][1])
        if free and not self.free.ready(ns):
            return
        (q, qd), (t, qdd) = self._q.pop(ns), self._qdd.pop(ns)
        self._done_ns = ns
        for pending in (self._q, self._qdd):  # drop older unpaired replays
            for old in [k for k in pending if k <= ns]:
                del pending[old]
        sp = self.splits
        if free:
            with self.step_timer, sp.section("physics"):
                kin, swim_loads = self.free.solve(ns, t, q, qd, qdd)
            self.water = self.free.water
            loads: HydroLoads = swim_loads
            with sp.section("build"):
                answer = tuple(self.free.answer_msgs(ns, t, swim_loads))
        else:
            with sp.section("physics"):
                state = ChainState(t, q, qd, qdd, qdd.copy(), np.zeros_like(q))
                kin = self.chain.kinematics(state)
                with self.step_timer:
                    loads = self.water.step(kin)
            a = loads.added_mass_acceleration if loads.added_mass_acceleration is not None else qdd
            with sp.section("build"):
                answer = (
                    self._out_added.fill(t, loads.added_mass, a),
                    self._out_torques.fill(ns, effort=loads.joint_torques),
                )
        sp.step()
        self.steps += 1
        with sp.section("publish"):
            for msg, pub in zip(answer, self._answer, strict=True):
                pub.publish(msg)
        for i, (pub, out) in enumerate(zip(self._pub_links, self._out_links, strict=True)):
            if topics.wanted(pub):  # link wrenches and markers are not handshake topics
                with sp.section("build"):
                    link = out.fill(ns, loads.link_forces[i], loads.link_moments[i])
                with sp.section("publish"):
                    pub.publish(link)
        if ns - self._marker_ns >= self._marker_period_ns:
            self._marker_ns = ns
            if topics.wanted(self._pub_markers):
                self._publish_markers(ns, kin)
        if self.sensors and not free and self.sensors.wants("wrench"):
            x = self.sensors.load_cell_x_m
            cell = load_cell(self.chain.inertia, kin, loads.force, loads.moment, x)
            self.sensors.publish("wrench", ns, cell)
        # Last: whoever sees the wrench of state k knows that all of step k is published.
        with sp.section("build"):
            wrench = self._out_wrench.fill(ns, loads.force, loads.moment)
        with sp.section("publish"):
            self._pub_wrench.publish(wrench)

    def _publish_markers(self, ns: int, kin: LinkKinematics) -> None:
        with self.splits.section("build"):
            msg = self._markers_msg(ns, kin)
        with self.splits.section("publish"):
            self._pub_markers.publish(msg)

    def _markers_msg(self, ns: int, kin: LinkKinematics) -> MarkerArray:
        msg = convert.line_markers_msg(ns, {"tail": tail_segments(kin)})
        t = self.topics
        q_ref = 0.5 * self.rho * t.markers_reference_speed_m_s**2
        surfaces = (  # the panel method's meshes and values, if the model has them
            ("panels", "panel_vertices", "panel_pressures", q_ref * t.markers_cp_limit),
            ("wakes", "wake_vertices", "wake_strengths", t.markers_mu_limit_m2_s),
        )
        for name, corners, values, limit in surfaces:
            if callable(getattr(self.water, corners, None)):
                quads, vals = getattr(self.water, corners)(), getattr(self.water, values)()
                colors = convert.diverging_colors(vals, limit)
                msg.markers.append(
                    convert.triangle_marker(ns, name, len(msg.markers), quads, colors)
                )
        return msg


def main(args: Sequence[str] | None = None, cfg: TwinConfig | None = None) -> int:
    """Run the hydro node (``args``: ROS arguments)."""
    base = cfg or load_config()
    return run_node(lambda: HydroNode(base, base.topics.namespace), args)
