#!/usr/bin/env python3
"""Hold a target mean thrust by adjusting the pump amplitude: a controller prototype.

Written the way a user would write a controller against the twin (or the real robot):

* it subscribes to the hydro wrench (force.x = thrust, N) and the joint states, both
  stamped with sim time (``use_sim_time`` is on, so it works in lockstep and real time);
* it averages the thrust over each whole pump cycle (period 1 / frequency_hz, which it
  reads from the pump node's parameters);
* once per ``--update-cycles`` cycles it sets the pump's ``amplitude_pa`` through the
  standard parameter service. Mean thrust grows about as the square of the pressure
  amplitude (Lighthill; the paper's parabola), so the update is the damped fixed point
  A <- A * (T_target / T_mean) ** (gain / 2), clamped to [0, rated_pressure_pa].

Run it next to a launched twin::

    fishtail-twin launch --duration 60 &
    python examples/thrust_controller.py 0.012

Each finished cycle is printed as one JSON line on stdout
(``{"cycle", "t_end_s", "mean_thrust_n", "amplitude_pa", "joint1_amplitude_rad"}``).

It exits on its own with a message on stderr and exit code 1 when the twin is gone: when
the pump node leaves the ROS graph (the twin was stopped), when ``/clock`` has not
advanced for ``--stall-timeout`` wall seconds (a twin that was killed or hangs), or when
no twin shows up within ``--wait`` seconds. ``--cycles N`` ends it with 0 after N cycles.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import rclpy
from geometry_msgs.msg import WrenchStamped
from rclpy.clock import Clock, ClockType
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from fishtail_twin.config import load_config


class ThrustController(Node):
    """Cycle-averaged thrust -> pump amplitude (see the module docstring)."""

    def __init__(self, args: argparse.Namespace):
        super().__init__(
            "thrust_controller",
            parameter_overrides=[Parameter("use_sim_time", value=True)],
        )
        topics = load_config(args.config).topics
        self.target = args.target
        self.gain = args.gain
        self.update_cycles = args.update_cycles
        self.skip_cycles = args.skip_cycles
        self.max_cycles = args.cycles
        self.pump = AsyncParameterClient(self, f"{topics.namespace}/pump")
        self.period = None  # s, from the pump's frequency_hz
        self.amplitude = None  # Pa, the pump's current amplitude_pa
        self.rated = None
        self.cycle = -1
        self.samples: list[float] = []
        self.q1: list[float] = []
        self.pending = None
        self.finished = False
        self.failure = ""  # why the controller gave up: the twin is gone
        self.namespace = topics.namespace
        self.clock_topic = topics.clock.name
        self.stall_timeout = args.stall_timeout
        self.wait = args.wait
        qos = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
        # Topic names from the twin's topics.yaml (/fishtail/hydro/wrench, /fishtail/joint_states).
        self.create_subscription(WrenchStamped, topics.hydro_wrench.name, self.on_wrench, qos)
        self.create_subscription(JointState, topics.joint_states.name, self.on_joints, qos)
        # Poll (wall clock) until the pump's parameter services answer.
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.steady = steady
        self.create_timer(0.05, self.fetch_pump_parameters, clock=steady)
        # Watch (wall clock) that the twin is still there and its sim time still moves.
        self.started = steady.now()
        self.pump_seen = False  # the pump answered its parameter service
        self.twin_seen = False  # the pump and a /clock publisher were in the graph together
        self.last_sim = 0
        self.last_advance = steady.now()
        self.create_timer(0.25, self.watch_twin, clock=steady)

    def watch_twin(self) -> None:
        now = self.steady.now()
        # The twin is there while its pump node is in the graph and /clock has a publisher.
        # At start-up the pump can answer its parameter service before /clock has a
        # publisher: the twin counts as gone only after it was seen whole, or when a pump
        # that answered has left the graph.
        pump_up = ("pump", self.namespace) in self.get_node_names_and_namespaces()
        present = pump_up and self.count_publishers(self.clock_topic) > 0
        sim = self.get_clock().now().nanoseconds  # use_sim_time: the last /clock
        if sim != self.last_sim:
            self.last_sim, self.last_advance = sim, now
        waited = (now - self.started).nanoseconds * 1e-9
        stalled = (now - self.last_advance).nanoseconds * 1e-9
        if present:
            self.twin_seen = True
        elif self.twin_seen or (self.pump_seen and not pump_up):
            self.failure = "the twin left the ROS graph (its pump node or /clock is gone)"
        elif waited > self.wait:
            what = "/clock publisher" if self.pump_seen else f"node {self.namespace}/pump"
            self.failure = f"no twin found in {self.wait:g} s (no {what})"
        if not self.failure and self.last_sim and stalled > self.stall_timeout:
            self.failure = (
                f"the twin stopped: /clock has not advanced for {stalled:.1f} s "
                f"(last sim time {self.last_sim * 1e-9:.3f} s)"
            )

    def fetch_pump_parameters(self) -> None:
        if self.period is not None or self.pending is not None:
            return
        if not self.pump.services_are_ready():
            return
        names = ["frequency_hz", "amplitude_pa", "rated_pressure_pa"]
        self.pending = self.pump.get_parameters(names)
        self.pending.add_done_callback(self.got_pump_parameters)

    def got_pump_parameters(self, future) -> None:
        self.pending = None
        self.pump_seen = True  # its parameter service answered
        values = [v.double_value for v in future.result().values]
        self.period, self.amplitude, self.rated = 1.0 / values[0], values[1], values[2]
        self.get_logger().info(
            f"pump: {values[0]:g} Hz, amplitude {self.amplitude:g} Pa; target {self.target} N"
        )

    def on_joints(self, msg) -> None:
        if msg.position:
            self.q1.append(msg.position[0])

    def on_wrench(self, msg) -> None:
        if self.period is None or self.finished:
            return
        t = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
        # A sample at the end of a cycle (t = n T) closes cycle n - 1.
        cycle = math.ceil(t / self.period - 1e-9) - 1
        if cycle != self.cycle and self.samples:
            self.finish_cycle(self.cycle, t)
        self.cycle = max(cycle, 0)
        self.samples.append(msg.wrench.force.x)

    def finish_cycle(self, cycle: int, t_end: float) -> None:
        mean = sum(self.samples) / len(self.samples)
        amp_q1 = 0.5 * (max(self.q1) - min(self.q1)) if self.q1 else 0.0
        self.samples, self.q1 = [], []
        line = {
            "cycle": cycle,
            "t_end_s": round(t_end, 9),
            "mean_thrust_n": mean,
            "amplitude_pa": self.amplitude,
            "joint1_amplitude_rad": amp_q1,
        }
        print(json.dumps(line), flush=True)
        if cycle >= self.skip_cycles and (cycle - self.skip_cycles) % self.update_cycles == (
            self.update_cycles - 1
        ):
            self.update_amplitude(mean)
        if self.max_cycles is not None and cycle + 1 >= self.max_cycles:
            self.finished = True

    def update_amplitude(self, mean: float) -> None:
        ratio = self.target / mean if mean > 0 else 4.0
        ratio = min(max(ratio, 0.25), 4.0)  # at most x2 / 2 per update
        new = min(max(self.amplitude * ratio ** (0.5 * self.gain), 0.0), self.rated)
        self.amplitude = new
        future = self.pump.set_parameters([Parameter("amplitude_pa", value=float(new))])
        future.add_done_callback(self.check_set)

    def check_set(self, future) -> None:
        for r in future.result().results:
            if not r.successful:
                self.get_logger().error(f"pump refused amplitude_pa: {r.reason}")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("target", type=float, help="target mean thrust, N")
    parser.add_argument("--gain", type=float, default=1.0, help="1 = full Newton step on T~A^2")
    parser.add_argument("--update-cycles", type=int, default=3, help="cycles per update")
    parser.add_argument("--skip-cycles", type=int, default=2, help="start-up cycles ignored")
    parser.add_argument("--cycles", type=int, default=None, help="exit after this many")
    parser.add_argument("--config", default=None, help="params-file directory")
    parser.add_argument(
        "--stall-timeout",
        type=float,
        default=10.0,
        help="exit (code 1) when /clock has not advanced for this many wall seconds",
    )
    parser.add_argument(
        "--wait", type=float, default=60.0, help="exit (code 1) if no twin shows up in this time"
    )
    args, ros_args = parser.parse_known_args(argv)
    rclpy.init(args=ros_args)
    node = ThrustController(args)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        while rclpy.ok() and not node.finished and not node.failure:
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    if node.failure:
        print(f"thrust_controller: {node.failure}; exiting", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
