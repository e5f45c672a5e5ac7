"""``/fishtail/follow``: the twin follows a live robot (``launch --follow TOPIC``).

It takes the pump node's place: for every ``/clock`` tick t_k it publishes, on the twin's
``pressure`` topic, the robot's measured chamber pressure (``sensor_msgs/FluidPressure``
on ``input_topic``) at the matching robot time, so the twin runs driven by the robot.
Beside it, for every measured counterpart named in ``residuals`` (``NAME=TOPIC`` with
NAME ``joint_states``, ``wrench`` or ``imu``), it publishes measured minus predicted on
``/fishtail/residual/NAME`` (the measurement's type; stamped with sim time), for a
controller or a monitor to flag a robot that drifts from its model.

**Time.** Robot time r (the messages' stamps) maps to sim time t as r = r0 + t. At the
first tick r0 is set so that the twin runs ``delay_s`` behind the newest robot sample:
each tick then has the two robot samples around it, and the pressure is interpolated
between them (corrected for the pressure sensor's bias and latency in ``sensors.yaml``,
as ``fit`` does). A tick whose sample has not come within ``hold_timeout_s`` (wall) gets
the newest pressure held, and a warning (at most once a second); the twin never stalls
on a silent robot.

**Predictions.** The twin publishes its ground truth as always. What a sensor would read
of it is the deterministic part of its :class:`~fishtail_twin.core.sensors.model.SensorModel`
(filter, latency, bias of ``sensors.yaml``) fed with the twin's states in order: the
joint angles (``joint_states``), the load cell from the states and the hydro wrench
(:func:`~fishtail_twin.core.sensors.signals.load_cell`), the IMU from the free fish's
``dynamics/body_state`` and accelerations. A measurement at robot time r is compared with
the prediction at t = r - r0, interpolated between steps, once the twin has got there.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import FluidPressure
from std_msgs.msg import Float64MultiArray

from fishtail_twin.config import (
    SensorsConfig,
    TopicsConfig,
    TopicSpec,
    TwinConfig,
    load_config,
    load_named_section,
)
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.core.sensors.model import SensorModel, sensor_model
from fishtail_twin.core.sensors.signals import imu, load_cell
from fishtail_twin.core.swim.multibody import BodyMotion
from fishtail_twin.errors import ConfigError
from fishtail_twin.ros import convert, prebuilt, topics
from fishtail_twin.ros.params import ConfigParameters
from fishtail_twin.ros.sensors import RESIDUAL_NAMES, SensorMessages, residual_topic
from fishtail_twin.ros.spin import run_node

__all__ = ["FollowNode", "RESIDUAL_NAMES", "residual_topic", "main"]


def _values(name: str, msg: Any) -> np.ndarray:
    """The channels of a measurement (as :mod:`fishtail_twin.robot.recording` reads them)."""
    if name == "joint_states":
        return np.array(msg.position, dtype=float)
    if name == "wrench":
        f, t = msg.wrench.force, msg.wrench.torque
        return np.array([f.x, f.y, f.z, t.x, t.y, t.z])
    q, w, a = msg.orientation, msg.angular_velocity, msg.linear_acceleration
    yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
    return np.array([yaw, w.x, w.y, w.z, a.x, a.y, a.z])


def parse_residuals(items: Sequence[str]) -> dict[str, str]:
    """``NAME=TOPIC`` items as {NAME: TOPIC}.

    Raises:
        ConfigError: a malformed item or an unknown NAME (key ``residuals``).
    """
    out = {}
    for item in items:
        name, sep, topic = item.partition("=")
        if not sep or name not in RESIDUAL_NAMES or not topic.strip():
            raise ConfigError(
                f"expected NAME=TOPIC with NAME one of {list(RESIDUAL_NAMES)}, got {item!r}",
                key="residuals",
            )
        topic = topic.strip()
        out[name] = topic if topic.startswith("/") else "/" + topic
    return out


class _Predictor:
    """The twin's prediction of the mapped sensors, fed with its messages of every step in
    step order (stamps paired; the hydro wrench of a step may come after the next state)."""

    def __init__(self, cfg: TwinConfig, sensors: SensorsConfig, names: Sequence[str]):
        self.dt_ns = int(round(cfg.chain.dt_s * 1e9))
        n = cfg.chain.n_joints
        self.names = list(names)
        self.models: dict[str, SensorModel] = {
            g: sensor_model(sensors, g, cfg.chain.dt_s, n, noise=False) for g in names
        }
        self.chain = Chain(cfg.robot, cfg.chain)
        self.sensors = sensors
        self.parts: dict[int, dict[str, Any]] = {}
        self.next_ns = 0
        self.series: dict[str, deque[tuple[int, np.ndarray]]] = {g: deque() for g in names}

    def needs(self, free: bool) -> set[str]:
        need = set()
        for g in self.names:
            need |= {"q"} if g == "joint_states" else set()
            need |= {"q", "qdd", "wrench"} if g == "wrench" else set()
            need |= {"qdd", "body"} if g == "imu" else set()
        if free:
            need.discard("wrench")
        return need

    def add(self, ns: int, part: str, value: Any, free: bool) -> None:
        if ns < self.next_ns:
            return
        self.parts.setdefault(ns, {})[part] = value
        need = self.needs(free)
        while need <= set(self.parts.get(self.next_ns, {})):
            self._step(self.parts.pop(self.next_ns), free)
            self.next_ns += self.dt_ns

    def _step(self, parts: dict[str, Any], free: bool) -> None:
        ns = self.next_ns
        for g in self.names:
            if g == "joint_states":
                x = parts["q"][0]
            elif g == "wrench" and not free:
                q, qd = parts["q"]
                qdd = parts["qdd"][-len(q) :]
                kin = self.chain.kinematics(ChainState(ns * 1e-9, q, qd, qdd, qdd, qdd * 0.0))
                force, moment = parts["wrench"]
                x_cell = self.sensors.wrench.position_x_m
                x = load_cell(self.chain.inertia, kin, force, moment, x_cell)
            elif g == "imu" and free:
                pos, vel = parts["body"]
                qdd = parts["qdd"]
                c, s = math.cos(pos[2]), math.sin(pos[2])
                acc = np.array([c * qdd[0] + s * qdd[1], -s * qdd[0] + c * qdd[1], qdd[2]])
                v = np.array([c * vel[0] + s * vel[1], -s * vel[0] + c * vel[1], vel[2]])
                body = BodyMotion(ns * 1e-9, pos, v, acc)
                x = imu(body, self.sensors.imu.position_x_m, self.sensors.imu.gravity_m_s2)
            else:
                continue
            self.series[g].append((ns, self.models[g].push(x)))
            while len(self.series[g]) > 2000:  # 40 s at 50 Hz: more than any lag
                self.series[g].popleft()

    def at(self, g: str, ns: float) -> np.ndarray | None:
        """The prediction of ``g`` at ``ns`` (linear between steps), None if not yet there
        or already dropped."""
        s = self.series[g]
        if not s or ns > s[-1][0] or ns < s[0][0]:
            return None
        k = int((ns - s[0][0]) // self.dt_ns)
        k = min(k, len(s) - 2) if len(s) > 1 else 0
        (t0, y0), (t1, y1) = s[k], s[min(k + 1, len(s) - 1)]
        f = 0.0 if t1 == t0 else (ns - t0) / (t1 - t0)
        return (1.0 - f) * y0 + f * y1


class FollowNode(Node):
    """The pass-through of the robot's pressure, and the residuals (module docstring)."""

    def __init__(self, cfg: TwinConfig, namespace: str = "/fishtail", **kwargs: Any):
        super().__init__("follow", namespace=namespace, **kwargs)
        self.topics = ConfigParameters(self, TopicsConfig).config

        def param(name: str, value: Any, doc: str) -> Any:
            d = ParameterDescriptor(description=doc, read_only=True)
            return self.declare_parameter(name, value, d).value

        self.input_topic = param("input_topic", "", "the robot's pressure (FluidPressure)")
        if not self.input_topic.startswith("/"):
            raise ConfigError(
                f"expected an absolute topic, got {self.input_topic!r}", key="input_topic"
            )
        items = param("residuals", [""], "NAME=TOPIC of measured counterparts")
        self.mapped = parse_residuals([i for i in items if i])
        self.delay_ns = convert.seconds_to_ns(param("delay_s", 0.1, "twin behind the robot [s]"))
        self.hold_s = float(param("hold_timeout_s", 0.5, "hold the last pressure after [s]"))
        free = param("mode", "clamped", "clamped | free (the dynamics node's)") == "free"
        if self.delay_ns < 0 or not self.hold_s > 0:
            raise ConfigError("expected delay_s >= 0 and hold_timeout_s > 0", key="delay_s")
        self.free = free
        self.sensors: SensorsConfig = load_named_section("sensors", cfg.directory)
        p = self.sensors.pressure
        self.input_latency_ns = convert.seconds_to_ns(p.latency_s)
        self.input_bias = p.bias_pa
        self.r0: int | None = None
        self.samples: deque[tuple[int, float]] = deque(maxlen=10_000)
        self.pending: list[tuple[int, float]] = []  # (tick ns, wall s when it came)
        self.holds = self.residual_count = 0
        self.steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._pub = topics.publisher(self, self.topics.pressure)
        self._out = prebuilt.PressureOut()
        t = self.topics
        # best effort matches a robot's publishers whether reliable or best effort
        sensor_qos = QoSProfile(depth=50, reliability=ReliabilityPolicy.BEST_EFFORT)
        self.create_subscription(
            FluidPressure, self.input_topic, self._on_robot_pressure, sensor_qos
        )
        topics.subscription(self, t.clock, self._on_clock)
        names = [g for g in self.mapped if (g != "imu" or free) and (g != "wrench" or not free)]
        self.predictor = _Predictor(cfg, self.sensors, names)
        self._msgs = SensorMessages(self.sensors, cfg.chain.n_joints)
        self._measured: dict[str, deque[tuple[int, np.ndarray]]] = {g: deque() for g in names}
        self._res_pubs = {}
        for g in names:
            spec = TopicSpec(
                residual_topic(namespace, g), RESIDUAL_NAMES[g], "reliable", "volatile", 50
            )
            self._res_pubs[g] = topics.publisher(self, spec)
            msg_spec = TopicSpec(self.mapped[g], RESIDUAL_NAMES[g], "reliable", "volatile", 50)
            self.create_subscription(
                topics.message_class(msg_spec), self.mapped[g], self._measured_cb(g), sensor_qos
            )
        need = self.predictor.needs(free)
        if "q" in need:
            topics.subscription(self, t.joint_states, self._on_joint_states)
        if "qdd" in need:
            topics.subscription(self, t.joint_accelerations, self._on_qdd)
        if "wrench" in need:
            topics.subscription(self, t.hydro_wrench, self._on_wrench)
        if "body" in need:
            topics.subscription(self, t.body_state, self._on_body)
        self.create_timer(0.05, self._check_holds, clock=self.steady)

    # ------------------------------------------------------------------ pass-through
    def _now(self) -> float:
        return self.steady.now().nanoseconds * 1e-9

    def _on_robot_pressure(self, msg: Any) -> None:
        ns, p = convert.pressure_from_msg(msg)
        if self.samples and ns <= self.samples[-1][0]:
            return  # one sample per stamp, in order
        self.samples.append((ns, p))
        self._answer()

    def _on_clock(self, msg: Any) -> None:
        ns = convert.time_to_ns(msg.clock)
        if self.pending and ns <= self.pending[-1][0]:
            return
        self.pending.append((ns, self._now()))
        self._answer()

    def _robot_time(self, tick_ns: int) -> int:
        assert self.r0 is not None
        return self.r0 + tick_ns + self.input_latency_ns

    def _answer(self) -> None:
        """Publish every pending tick whose robot samples have come."""
        if not self.samples:
            return
        while self.pending:
            tick, _ = self.pending[0]
            if self.r0 is None:
                self.r0 = self.samples[-1][0] - tick - self.delay_ns - self.input_latency_ns
            want = self._robot_time(tick)
            if want > self.samples[-1][0]:
                return
            self._publish(tick, self._interp(want))
            self.pending.pop(0)
        self._flush_residuals()

    def _interp(self, r: int) -> float:
        s = self.samples
        if r <= s[0][0]:
            return s[0][1] - self.input_bias
        for i in range(len(s) - 1, 0, -1):  # newest first: the tick is near the end
            (t0, p0), (t1, p1) = s[i - 1], s[i]
            if t0 <= r <= t1:
                return p0 + (p1 - p0) * (r - t0) / (t1 - t0) - self.input_bias
        return s[-1][1] - self.input_bias

    def _publish(self, tick: int, p: float) -> None:
        self._pub.publish(self._out.fill(tick, p))

    def _check_holds(self) -> None:
        if not self.pending or not self.samples:
            return
        tick, since = self.pending[0]
        if self._now() - since < self.hold_s:
            return
        self.holds += 1
        self.get_logger().warning(
            f"no robot pressure on {self.input_topic} for t = {tick * 1e-9:.3f} s after "
            f"{self.hold_s:g} s: holding the newest ({self.holds} held so far)",
            throttle_duration_sec=1.0,
        )
        self._publish(tick, self.samples[-1][1] - self.input_bias)
        self.pending.pop(0)

    # ------------------------------------------------------------------ residuals
    def _on_joint_states(self, msg: Any) -> None:
        ns, q, qd, _ = convert.joint_state_arrays(msg)
        self.predictor.add(ns, "q", (q, qd), self.free)
        self._flush_residuals()

    def _on_qdd(self, msg: Float64MultiArray) -> None:
        t, qdd = convert.stamped_array_from_msg(msg)
        self.predictor.add(convert.seconds_to_ns(t), "qdd", qdd, self.free)
        self._flush_residuals()

    def _on_wrench(self, msg: Any) -> None:
        ns, f, m = convert.wrench_arrays(msg)
        self.predictor.add(ns, "wrench", (f, m), self.free)
        self._flush_residuals()

    def _on_body(self, msg: Float64MultiArray) -> None:
        from fishtail_twin.ros.odometry import body_state_from_msg

        t, pos, vel = body_state_from_msg(msg)
        self.predictor.add(convert.seconds_to_ns(t), "body", (pos, vel), self.free)
        self._flush_residuals()

    def _measured_cb(self, g: str) -> Callable[[Any], None]:
        def on_message(msg: Any) -> None:
            self._on_measured(g, msg)

        return on_message

    def _on_measured(self, g: str, msg: Any) -> None:
        ns = convert.time_to_ns(msg.header.stamp)
        buf = self._measured[g]
        buf.append((ns, _values(g, msg)))
        while len(buf) > 5000:
            buf.popleft()
        self._flush_residuals()

    def _flush_residuals(self) -> None:
        if self.r0 is None:
            return
        for g, buf in self._measured.items():
            while buf:
                r, y = buf[0]
                t = r - self.r0
                series = self.predictor.series[g]
                if t < 0 or (series and t < series[0][0]):
                    buf.popleft()  # before the twin's start (or long gone)
                    continue
                pred = self.predictor.at(g, t)
                if pred is None:
                    break  # the twin is not there yet
                buf.popleft()
                n = min(len(y), len(pred))
                res = y[:n] - pred[:n]
                self._res_pubs[g].publish(self._msgs.message(g, t, res))
                self.residual_count += 1

    def report_lines(self) -> list[str]:
        """The end-of-run report (:func:`fishtail_twin.ros.spin.run_node` prints it)."""
        if self.r0 is None:
            return [f"follow: no robot pressure came on {self.input_topic}"]
        return [
            f"follow: robot time = sim time + {self.r0 * 1e-9:.6f} s, {self.holds} tick(s) "
            f"held, {self.residual_count} residuals published"
        ]


def main(args: Sequence[str] | None = None, cfg: TwinConfig | None = None) -> int:
    """Run the follow node (``args``: ROS arguments)."""
    base = cfg or load_config()
    return run_node(lambda: FollowNode(base, base.topics.namespace), args)
