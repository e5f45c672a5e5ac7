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

from geometry_msgs.msg import WrenchStamped
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from fishtail_twin.config import load_config
from fishtail_twin.ros.twin_watch import PumpController, add_watch_arguments, spin_controller


class ThrustController(PumpController):
    """Cycle-averaged thrust -> pump amplitude (see the module docstring)."""

    def __init__(self, args: argparse.Namespace):
        topics = load_config(args.config).topics
        names = ["frequency_hz", "amplitude_pa", "rated_pressure_pa"]
        super().__init__(
            "thrust_controller",
            topics.namespace,
            topics.clock.name,
            names,
            args.wait,
            args.stall_timeout,
        )
        self.target = args.target
        self.gain = args.gain
        self.update_cycles = args.update_cycles
        self.skip_cycles = args.skip_cycles
        self.max_cycles = args.cycles
        self.period = None  # s, from the pump's frequency_hz
        self.amplitude = None  # Pa, the pump's current amplitude_pa
        self.rated = None
        self.cycle = -1
        self.samples: list[float] = []
        self.q1: list[float] = []
        qos = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
        # Topic names from the twin's topics.yaml (/fishtail/hydro/wrench, /fishtail/joint_states).
        self.create_subscription(WrenchStamped, topics.hydro_wrench.name, self.on_wrench, qos)
        self.create_subscription(JointState, topics.joint_states.name, self.on_joints, qos)

    def on_pump_parameters(self, values: dict[str, float]) -> None:
        self.period = 1.0 / values["frequency_hz"]
        self.amplitude, self.rated = values["amplitude_pa"], values["rated_pressure_pa"]
        self.get_logger().info(
            f"pump: {values['frequency_hz']:g} Hz, amplitude {self.amplitude:g} Pa; "
            f"target {self.target} N"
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
        self.set_pump_parameter("amplitude_pa", new)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("target", type=float, help="target mean thrust, N")
    parser.add_argument("--gain", type=float, default=1.0, help="1 = full Newton step on T~A^2")
    parser.add_argument("--update-cycles", type=int, default=3, help="cycles per update")
    parser.add_argument("--skip-cycles", type=int, default=2, help="start-up cycles ignored")
    parser.add_argument("--cycles", type=int, default=None, help="exit after this many")
    add_watch_arguments(parser)
    args, ros_args = parser.parse_known_args(argv)
    return spin_controller(lambda: ThrustController(args), ros_args, "thrust_controller")


if __name__ == "__main__":
    sys.exit(main())
