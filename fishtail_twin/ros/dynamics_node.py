"""``/fishtail/dynamics``: the spring chain as a ROS node; the only node that advances sim time.

Lockstep handshake (one step in flight; every message stamped with sim time; topics from
``topics.yaml``, reliable + transient_local so a late match never loses the step in flight):

1. with state_k at t_k it publishes, if t_{k+1} <= the run limit, ``/clock`` = t_{k+1},
   then ``joint_accelerations`` (qdd rad/s^2 as a stamped array, exact float t_k in
   data[0]; see :mod:`fishtail_twin.ros.convert`), ``joint_states`` (q rad, qd rad/s,
   effort = pressure torque tau_p(p_k) N*m), and last ``link_poses`` (only while
   subscribed, :func:`fishtail_twin.ros.topics.wanted`); the messages are pre-built
   (:mod:`fishtail_twin.ros.prebuilt`) and refilled each step;
2. the pump answers the clock with p_{k+1} (stamp t_{k+1}); the hydro node answers the
   joint state with loads_k: ``hydro/joint_torques`` (effort = Q_h, stamp t_k) and
   ``hydro/added_mass`` (M_a, stamped array with t_k);
3. with p_{k+1}, Q_h,k and M_a,k it calls :func:`fishtail_twin.core.twin.structure_step`
   (added mass on the structure side, the rest extrapolated from steps k and k-1, exactly
   as the offline twin) and goes back to 1 with k + 1.

Sim time starts when a ``run_until`` message (std_msgs/Float64, s) arrives: the launcher
sends it once the graph is up; a later one extends or shortens the run. Without the
launcher (nodes started by hand, e.g. on several machines), ``-p run_until_s:=60.0`` (or
``inf``) starts it at once: the handshake topics are transient_local, so nodes that come
up later still get the step in flight.

``mode`` (node parameter, ``clamped`` default): ``free`` frees the fore body in the plane
(the free fish of :mod:`fishtail_twin.core.swim`, ``swim.yaml``); the step is the same
handshake on 3 + N coordinates plus the body state and the odometry, see
:mod:`fishtail_twin.ros.free_swim`.

``time_mode`` (node parameter, ``lockstep`` default): ``realtime`` paces step 1 so that t_k is
published no earlier than t_k after the start on the wall clock (steady clock). Only a
lag that lasts is logged (:class:`~fishtail_twin.ros.pacing.LagMonitor`: more than one step
late for 0.5 s without catching up, or still late at the end of the run), with the amount,
at most once a second; the largest lag and the count of reports are in the node's
end-of-run report. In both modes ``/clock`` announces the step being computed, so it
leads the last published state by one step (dt); it goes out first, so that the pump's
answer travels while the hydro node solves.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64, Float64MultiArray

from fishtail_twin.config import (
    ChainConfig,
    RobotConfig,
    SwimConfig,
    TopicsConfig,
    TwinConfig,
    load_config,
)
from fishtail_twin.core.chain import Chain
from fishtail_twin.core.hydro.loads import HydroLoads
from fishtail_twin.core.sensors.signals import imu
from fishtail_twin.core.twin import CouplingMemory, structure_step
from fishtail_twin.errors import ConfigError
from fishtail_twin.ros import convert, prebuilt, topics
from fishtail_twin.ros.free_swim import DYNAMICS_MODES, FreeDynamics
from fishtail_twin.ros.pacing import LagMonitor
from fishtail_twin.ros.params import ConfigParameters
from fishtail_twin.ros.registry import TIME_MODES
from fishtail_twin.ros.sensors import SensorStage
from fishtail_twin.ros.spin import run_node
from fishtail_twin.ros.splits import Splits
from fishtail_twin.ros.timing import StepTimer

__all__ = ["DynamicsNode", "main"]


class DynamicsNode(Node):
    """Chain dynamics node; see the module docstring for the step handshake."""

    def __init__(
        self, namespace: str = "/fishtail", twin_cfg: TwinConfig | None = None, **kwargs: Any
    ):
        super().__init__("dynamics", namespace=namespace, **kwargs)
        self.topics = ConfigParameters(self, TopicsConfig).config
        robot = ConfigParameters(self, RobotConfig).config
        chain_cfg = ConfigParameters(self, ChainConfig).config
        self.mode = self.declare_parameter(
            "time_mode",
            "lockstep",
            ParameterDescriptor(description="lockstep | realtime", read_only=True),
        ).value
        if self.mode not in TIME_MODES:
            raise ConfigError(
                f"expected one of {list(TIME_MODES)}, got {self.mode!r}", key="time_mode"
            )
        swim_cfg = ConfigParameters(self, SwimConfig).config
        dynamics_mode = self.declare_parameter(
            "mode",
            "clamped",
            ParameterDescriptor(description="clamped | free (free swimming)", read_only=True),
        ).value
        if dynamics_mode not in DYNAMICS_MODES:
            raise ConfigError(
                f"expected one of {list(DYNAMICS_MODES)}, got {dynamics_mode!r}", key="mode"
            )
        self.chain = Chain(robot, chain_cfg)
        self.dt_ns = int(round(chain_cfg.dt_s * 1e9))
        if self.dt_ns < 1:
            raise ConfigError("expected a step of at least 1 ns", key="dt_s")
        self.dt = self.dt_ns * 1e-9
        self.state = self.chain.initial_state(0.0)
        self.free: FreeDynamics | None = None  # mode free: the free fish (state in 3 + N)
        if dynamics_mode == "free":
            self.free = FreeDynamics(self, robot, chain_cfg, swim_cfg, self.topics, self.dt_ns)
            self.chain, self.state = self.free.fish.chain, self.free.tail_state
        self.k = 0
        self.pressure_pa = 0.0
        self._rest: CouplingMemory | None = None  # what structure_step carries to the next step
        self.run_until_ns: int | None = None
        self._pressure: dict[int, float] = {}
        self._torques: dict[int, np.ndarray] = {}
        self._added: dict[float, tuple[np.ndarray, np.ndarray | None]] = {}
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.pacing = LagMonitor(threshold_s=self.dt)  # real time: due times and lag
        self._pace_timer: Any = None  # rclpy Timer of the real-time pacing, when armed
        self._published_ns = -1  # stamp of the last state published
        self.step_timer = StepTimer()  # wall time of each structure step
        self.splits = Splits()  # where the time per step goes (bench `ros`)
        self._requested_ns = 0  # last /clock published
        t = self.topics
        self._pub_js = topics.publisher(self, t.joint_states)
        self._pub_poses = topics.publisher(self, t.link_poses)
        self._pub_qdd = topics.publisher(self, t.joint_accelerations)
        self._pub_clock = topics.publisher(self, t.clock)
        n = self.chain.n
        self._out_qdd = prebuilt.StampedArrayOut((n,), ["joint"])
        self._out_js = prebuilt.JointStateOut(n)
        self._out_poses = prebuilt.PosesOut(n)
        self._out_clock = prebuilt.ClockOut()
        topics.subscription(self, t.pressure, self._on_pressure)
        topics.subscription(self, t.hydro_joint_torques, self._on_torques)
        topics.subscription(self, t.hydro_added_mass, self._on_added_mass)
        topics.subscription(self, t.run_until, self._on_run_until)
        skip = () if self.free is not None else ("imu",)  # the IMU rides the free fish only
        self.sensors = SensorStage(self, "dynamics", twin_cfg, self.dt, n, skip)
        run_until_s = self.declare_parameter(
            "run_until_s",
            0.0,
            ParameterDescriptor(
                description="start at once and run to this sim time (s; inf: no end); "
                "0: wait for the run_until topic (the launcher)",
                read_only=True,
            ),
        ).value
        if not run_until_s >= 0.0:
            raise ConfigError(f"expected a time >= 0 s, got {run_until_s!r}", key="run_until_s")
        if run_until_s > 0.0:
            self._start(run_until_s)

    # ------------------------------------------------------------------ inputs
    def _on_run_until(self, msg: Float64) -> None:
        self._start(float(msg.data))

    def _start(self, run_until_s: float) -> None:
        """Set the run limit; the first call starts sim time (publishes state 0)."""
        first = self.run_until_ns is None
        self.run_until_ns = (
            convert.seconds_to_ns(run_until_s) if math.isfinite(run_until_s) else 2**62
        )
        if first:
            self.pacing.start(0.0)
            self._publish_state()
        elif self._published_ns == self.k * self.dt_ns and self._requested_ns <= self._published_ns:
            # Resuming from a pause: real time restarts from here (a pause is not lag).
            self.pacing.start(self.k * self.dt)
            self._request_next()

    def _on_pressure(self, msg: FluidPressure) -> None:
        with self.splits.section("callback"):
            with self.splits.section("convert"):
                ns, p = convert.pressure_from_msg(msg)
            if ns == (self.k + 1) * self.dt_ns:
                self._pressure[ns] = p
                self._try_step()

    def _on_torques(self, msg: JointState) -> None:
        with self.splits.section("callback"):
            with self.splits.section("convert"):
                ns, _, _, effort = convert.joint_state_arrays(msg)
            if ns == self.k * self.dt_ns:
                self._torques[ns] = effort
                self._try_step()

    def _on_added_mass(self, msg: Float64MultiArray) -> None:
        with self.splits.section("callback"):
            with self.splits.section("convert"):
                t, m_a, acc = convert.added_mass_from_msg(msg)
            if t == self.state.t:
                self._added[t] = (m_a, acc)
                self._try_step()

    # ------------------------------------------------------------------ stepping
    def _try_step(self) -> None:
        ns0, ns1 = self.k * self.dt_ns, (self.k + 1) * self.dt_ns
        if ns1 not in self._pressure or ns0 not in self._torques or self.state.t not in self._added:
            return
        p1 = self._pressure.pop(ns1)
        m_a, acc = self._added.pop(self.state.t)
        if self.free is not None:  # free fish: the loads are in its 3 + N coordinates
            assert acc is not None  # the free hydro always sends alpha
            with self.step_timer:
                self.state = self.free.step(self.k, p1, self._torques.pop(ns0), m_a, acc)
            self._stepped(p1)
            return
        # Only joint_torques and added_mass enter structure_step; the rest is not sent.
        n = self.chain.n
        loads = HydroLoads(
            t=self.state.t,
            joint_torques=self._torques.pop(ns0),
            added_mass=m_a,
            force=np.zeros(3),
            moment=np.zeros(3),
            link_forces=np.zeros((n, 3)),
            link_moments=np.zeros((n, 3)),
            power=0.0,
            added_mass_acceleration=acc,
        )
        # structure_step returns the coupling memory (Q_rest,k); fed back next step.
        with self.step_timer, self.splits.section("physics"):
            self.state, self._rest = structure_step(
                self.chain, self.state, p1, loads, self._rest, dt=self.dt
            )
        self._stepped(p1)

    def _stepped(self, p1: float) -> None:
        self.splits.step()
        self.k += 1
        self.pressure_pa = p1
        if self.mode == "realtime":
            self._pace()
        else:
            self._publish_state()

    def _pace(self) -> None:
        """Real time: publish state_k at wall time t_k after the start, or now if late."""
        wait = self.pacing.wait_s(self.k * self.dt)
        if wait > 0.0:
            self._pace_timer = self.create_timer(wait, self._on_pace, clock=self._steady)
            return
        self._publish_paced()

    def _publish_paced(self) -> None:
        t = self.k * self.dt
        report = self.pacing.observe(t)
        self._publish_state()
        if (self.k + 1) * self.dt_ns > (self.run_until_ns or 0):  # the run's last state
            report = self.pacing.finish(t) or report
        if report:
            self.get_logger().warning(report)

    def report_lines(self) -> list[str]:
        """The end-of-run report (:func:`fishtail_twin.ros.spin.run_node` prints it)."""
        return [self.pacing.stats.line()] if self.mode == "realtime" else []

    def _on_pace(self) -> None:
        with self.splits.section("callback"):
            if self._pace_timer is not None:
                self.destroy_timer(self._pace_timer)
                self._pace_timer = None
            self._publish_paced()

    def _publish_state(self) -> None:
        ns = self.k * self.dt_ns
        s = self.state
        sp = self.splits
        self._published_ns = ns
        # The clock first: the pump's answer p_{k+1} then comes back while the hydro node
        # solves (one round trip per step on the critical path), then the hydro inputs.
        self._request_next()
        with sp.section("build"):
            if self.free is None:
                qdd = self._out_qdd.fill(s.t, s.qdd)
            else:
                qdd = self.free.accelerations_msg()
            tau_p = self.chain.pressure_torque(self.pressure_pa)
            js = self._out_js.fill(ns, s.q, s.qd, tau_p)
        with sp.section("publish"):
            self._pub_qdd.publish(qdd)
            if self.free is not None:
                self.free.publish_body_state()
            self._pub_js.publish(js)
        if topics.wanted(self._pub_poses):  # not part of the handshake
            with sp.section("build"):
                kin = self.chain.kinematics(s)
                poses = self._out_poses.fill(ns, kin.joint_xy, kin.angle)
            with sp.section("publish"):
                self._pub_poses.publish(poses)
        if self.free is not None:
            self.free.publish_odometry(ns)
        if self.sensors:
            self._publish_sensors(ns)

    def _publish_sensors(self, ns: int) -> None:
        """The bend sensor and, for the free fish, the IMU (the sensors stage)."""
        stage = self.sensors
        if stage.wants("joint_states"):
            stage.publish("joint_states", ns, self.state.q)
        if self.free is not None and stage.wants("imu"):
            imu_cfg = stage.imu_config
            body = self.free.fish.body_motion(self.free.state)
            stage.publish("imu", ns, imu(body, imu_cfg.position_x_m, imu_cfg.gravity_m_s2))

    def _request_next(self) -> None:
        """Publish /clock = t_{k+1} once, if the run limit allows it."""
        ns1 = (self.k + 1) * self.dt_ns
        if self.run_until_ns is None or ns1 > self.run_until_ns or ns1 <= self._requested_ns:
            return
        self._requested_ns = ns1
        with self.splits.section("build"):
            msg = self._out_clock.fill(ns1)
        with self.splits.section("publish"):
            self._pub_clock.publish(msg)


def main(args: Sequence[str] | None = None, cfg: TwinConfig | None = None) -> int:
    """Run the dynamics node (``args``: ROS arguments)."""
    cfg = cfg or load_config()
    return run_node(lambda: DynamicsNode(cfg.topics.namespace, cfg), args)
