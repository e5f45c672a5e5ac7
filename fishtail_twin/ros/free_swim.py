"""Free swimming in the ROS twin (the dynamics node's ``mode: free``): the two nodes' sides
of the lockstep step for the free fish, kept out of the node modules.

The handshake is the clamped one (:mod:`fishtail_twin.ros.dynamics_node`) on the free
fish's 3 + N coordinates Q = (X, Y, psi, q) of :mod:`fishtail_twin.core.swim`, stepped by
the same core calls as the offline :class:`~fishtail_twin.core.swim.twin.SwimTwin`, so the
launched free twin equals it to the last bit (tests/ros/test_free_swim.py):

1. the dynamics node publishes, with state_k at t_k: ``joint_accelerations`` with all
   3 + N components of Qddot (world X, Y, psi, then the joints; so the hydro node knows
   the run is free), ``dynamics/body_state`` (X, Y, psi and their rates,
   :func:`~fishtail_twin.ros.odometry.body_state_msg`), ``joint_states`` (the tail's
   joints only, as clamped), ``/clock``, ``link_poses`` (in ``fish_body``) and last
   ``odom`` (``nav_msgs/Odometry``, world -> fish_body);
2. the hydro node rebuilds the free state from those three, calls the free-swimming water
   (:func:`~fishtail_twin.core.swim.water.make_swim_water`: the body's motion in the
   kinematic velocities, the wake left in the world) and answers with
   ``hydro/added_mass`` = the (3 + N)^2 M_a in nu = (u, v, r, qdot) plus its acceleration
   alpha as the last row, and ``hydro/joint_torques`` with effort = the 3 + N generalized
   loads in nu (names ``surge``, ``sway``, ``yaw`` (N, N, N*m, body frame), then
   ``joint_1..N``); the link wrenches, markers and the wrench as clamped;
3. the dynamics node calls :func:`~fishtail_twin.core.swim.twin.swim_step` (surge held
   before ``swim.yaml release_time_s``), checks the divergence guards, and goes on.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from rclpy.node import Node
from std_msgs.msg import Float64MultiArray

from fishtail_twin.config import ChainConfig, RobotConfig, SwimConfig, TopicsConfig, TwinConfig
from fishtail_twin.core.chain import ChainState
from fishtail_twin.core.kinematics import LinkKinematics
from fishtail_twin.core.swim.multibody import FreeFish
from fishtail_twin.core.swim.twin import check_divergence, is_surge_held, swim_step
from fishtail_twin.core.swim.water import SwimLoads, make_swim_water
from fishtail_twin.core.twin import CouplingMemory
from fishtail_twin.ros import convert, odometry, topics

__all__ = ["DYNAMICS_MODES", "FreeDynamics", "FreeWater", "BODY_DOF_NAMES"]

#: The dynamics node's ``mode``: the fore body held (still water or towed) or free.
DYNAMICS_MODES = ("clamped", "free")
#: Names of the body components in the free fish's generalized loads.
BODY_DOF_NAMES = ("surge", "sway", "yaw")


def _tail(s: ChainState) -> ChainState:
    """The tail's joints of a free state, as the clamped chain's state."""
    return ChainState(s.t, s.q[3:], s.qd[3:], s.qdd[3:], s.acc_aux[3:], s.force[3:])


class FreeDynamics:
    """The dynamics node's free fish: its state, its step and its extra publications.

    Args:
        node: the dynamics node (publishers are created on it).
        robot, chain, swim: the node's config sections.
        topic_cfg: topics.yaml (``odom``, ``body_state``).
        dt_ns: the node's step, ns.
    """

    def __init__(
        self,
        node: Node,
        robot: RobotConfig,
        chain: ChainConfig,
        swim: SwimConfig,
        topic_cfg: TopicsConfig,
        dt_ns: int,
    ):
        self.fish = FreeFish(robot, chain, swim)
        self.swim = swim
        self.dt_ns = dt_ns
        self.state = self.fish.initial_state(0.0, swim.initial_speed_m_s, swim.release_time_s > 0.0)
        self.memory: CouplingMemory | None = None
        self._pub_body = topics.publisher(node, topic_cfg.body_state)
        self._pub_odom = topics.publisher(node, topic_cfg.odom)

    @property
    def tail_state(self) -> ChainState:
        """The tail's joints (what ``joint_states`` and ``link_poses`` show)."""
        return _tail(self.state)

    def step(
        self,
        k: int,
        pressure_pa: float,
        generalized: np.ndarray,
        m_a: np.ndarray,
        alpha: np.ndarray,
    ) -> ChainState:
        """Step k -> k + 1 under p_{k+1} and the water's loads at t_k (in nu); returns the
        tail's new state. Raises SimulationError as the offline twin does."""
        n = self.fish.n
        zeros3 = np.zeros(3)
        loads = SwimLoads(
            t=self.state.t,
            joint_torques=generalized[3:],
            added_mass=m_a[3:, 3:],
            force=zeros3,
            moment=zeros3,
            link_forces=np.zeros((n - 3, 3)),
            link_moments=np.zeros((n - 3, 3)),
            power=0.0,
            added_mass_acceleration=alpha[3:],
            generalized=generalized,
            generalized_added_mass=m_a,
            generalized_acceleration=alpha,
        )
        held = is_surge_held(self.swim, k, self.dt_ns)
        dt = self.dt_ns * 1e-9
        self.state, self.memory = swim_step(
            self.fish, self.state, pressure_pa, loads, self.memory, dt, held
        )
        check_divergence(self.swim, self.state)
        return self.tail_state

    def accelerations_msg(self) -> Float64MultiArray:
        """``joint_accelerations`` of the free fish: all 3 + N components of Qddot."""
        s = self.state
        return convert.stamped_array_msg(s.t, s.qdd, ["coordinate"])

    def publish_body_state(self) -> None:
        """``dynamics/body_state`` at t_k (before ``joint_states``: the hydro node needs it)."""
        s = self.state
        self._pub_body.publish(odometry.body_state_msg(s.t, s.q[:3], s.qd[:3]))

    def publish_odometry(self, ns: int) -> None:
        """``odom`` at t_k: world -> fish_body pose, body-frame twist."""
        body = self.fish.body_motion(self.state)
        self._pub_odom.publish(odometry.odometry_msg(ns, body.pose, body.velocity))


class FreeWater:
    """The hydro node's free-swimming water: pairs ``dynamics/body_state`` with the joint
    messages and solves with the body's motion.

    Args:
        node: the hydro node (the subscription is created on it).
        cfg: its config (robot, hydro, chain; swim for the model's coordinates).
        on_body: called with the stamp (ns) when a body state arrives (the node then
            tries to solve that step).
    """

    def __init__(self, node: Node, cfg: TwinConfig, on_body: Callable[[int], None]):
        self.cfg = cfg
        self.fish = FreeFish(cfg.robot, cfg.chain, cfg.swim)
        self.water: Any = None  # built at the first free step: a clamped run never needs it
        self._body: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._on_body = on_body
        topics.subscription(node, cfg.topics.body_state, self._on_body_state)

    def is_free(self, qdd: np.ndarray) -> bool:
        """Whether ``joint_accelerations`` came from a free fish (3 + N components)."""
        return qdd.shape[0] == self.fish.n

    def _on_body_state(self, msg: Float64MultiArray) -> None:
        t, pos, vel = odometry.body_state_from_msg(msg)
        ns = convert.seconds_to_ns(t)
        self._body[ns] = (pos, vel)
        self._on_body(ns)

    def ready(self, ns: int) -> bool:
        """Whether the body state of step ``ns`` is in."""
        return ns in self._body

    def solve(
        self, ns: int, t: float, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
    ) -> tuple[LinkKinematics, SwimLoads]:
        """The water's loads at the free state of step ``ns`` (q, qd: the tail's joints;
        qdd: all 3 + N); returns the tail's kinematics (body frame) and the loads."""
        pos, vel = self._body.pop(ns)
        for old in [k for k in self._body if k < ns]:
            del self._body[old]
        if self.water is None:
            self.water = make_swim_water(self.cfg.robot, self.cfg.hydro, self.cfg.hydro.model)
        z = np.concatenate([pos, q])
        zd = np.concatenate([vel, qd])
        state = ChainState(t, z, zd, qdd, qdd.copy(), np.zeros_like(z))
        kin = self.fish.link_kinematics(state)
        loads = self.water.step(kin, self.fish.body_motion(state))
        return kin, loads

    def answer_msgs(self, ns: int, t: float, loads: SwimLoads) -> tuple[Float64MultiArray, object]:
        """``hydro/added_mass`` and ``hydro/joint_torques`` of the free fish (see above)."""
        assert loads.generalized_added_mass is not None
        assert loads.generalized_acceleration is not None
        added = convert.added_mass_msg(
            t, loads.generalized_added_mass, loads.generalized_acceleration
        )
        torques = convert.joint_state_msg(ns, effort=loads.generalized)
        torques.name = [*BODY_DOF_NAMES, *convert.joint_names(self.fish.n - 3)]
        return added, torques
