#!/usr/bin/env python3
"""Hold a heading by adjusting the pump bias: a steering-controller prototype.

Written the way a user would write a controller against the free-swimming twin (or the
real robot with a pose estimate):

* it subscribes to the fish's odometry (``/fishtail/odom``, ``nav_msgs/Odometry``, pose of
  ``fish_body`` in ``world``; the dynamics node publishes it in ``mode: free``), stamped
  with sim time (``use_sim_time`` is on, so it works in lockstep and real time);
* the heading psi (counter-clockwise about +z, rad) swings about a degree each stroke, so
  it averages psi over each whole pump cycle (period 1 / frequency_hz, read from the pump
  node's parameters);
* after each cycle it sets the pump's ``bias_pa`` through the standard parameter service.
  A bias b > 0 bends the tail to the fish's right on average and turns it clockwise
  (docs/free_swimming.md), at a yaw rate about proportional to b, so the update is the
  proportional law b = -K (psi_target - mean psi), clamped to
  |b| <= rated_pressure_pa - amplitude_pa (the pump's own limit). A change of bias also
  kicks the heading at once, in the same direction, by about 7e-8 rad/Pa (the tail's
  recoil), so K stays well below 1 / 7e-8 Pa/rad: the default 1e7 Pa/rad.

Run it next to a launched free-swimming twin::

    fishtail-twin launch --free --duration 120 &
    python examples/heading_controller.py 0.015

Each finished cycle is printed as one JSON line on stdout (``{"cycle", "t_end_s",
"mean_heading_rad", "heading_error_rad", "mean_yaw_rate_rad_s", "bias_pa"}``).

It exits on its own with a message on stderr and exit code 1 when the twin is gone (its
pump node left the ROS graph, ``/clock`` has not advanced for ``--stall-timeout`` wall
seconds, or no twin shows up within ``--wait`` seconds); ``--cycles N`` ends it with 0
after N cycles.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from nav_msgs.msg import Odometry
from rclpy.qos import QoSProfile, ReliabilityPolicy

from fishtail_twin.config import load_config
from fishtail_twin.ros.twin_watch import PumpController, add_watch_arguments, spin_controller


class HeadingController(PumpController):
    """Cycle-averaged heading -> pump bias (see the module docstring)."""

    def __init__(self, args: argparse.Namespace):
        topics = load_config(args.config).topics
        names = ["frequency_hz", "amplitude_pa", "bias_pa", "rated_pressure_pa"]
        super().__init__(
            "heading_controller",
            topics.namespace,
            topics.clock.name,
            names,
            args.wait,
            args.stall_timeout,
        )
        self.target = args.target
        self.gain = args.gain
        self.skip_cycles = args.skip_cycles
        self.max_cycles = args.cycles
        self.period = None  # s, from the pump's frequency_hz
        self.bias = 0.0  # Pa, the pump's current bias_pa
        self.max_bias = 0.0  # Pa, rated_pressure_pa - amplitude_pa
        self.cycle = -1
        self.headings: list[float] = []
        self.rates: list[float] = []
        self.psi = None  # unwrapped heading, rad (the quaternion keeps psi in (-pi, pi])
        qos = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
        # The topic name from the twin's topics.yaml (/fishtail/odom).
        self.create_subscription(Odometry, topics.odom.name, self.on_odometry, qos)

    def on_pump_parameters(self, values: dict[str, float]) -> None:
        freq, amplitude, self.bias = (
            values["frequency_hz"],
            values["amplitude_pa"],
            values["bias_pa"],
        )
        self.period = 1.0 / freq
        self.max_bias = max(values["rated_pressure_pa"] - amplitude, 0.0)
        self.get_logger().info(
            f"pump: {freq:g} Hz, amplitude {amplitude:g} Pa, bias {self.bias:g} Pa "
            f"(at most {self.max_bias:g}); target heading {self.target} rad"
        )

    def on_odometry(self, msg: Odometry) -> None:
        q = msg.pose.pose.orientation
        wrapped = 2.0 * math.atan2(q.z, q.w)
        if self.psi is None:
            self.psi = math.atan2(math.sin(wrapped), math.cos(wrapped))
        else:  # the nearest turn to the last heading
            self.psi += math.remainder(wrapped - self.psi, 2.0 * math.pi)
        if self.period is None or self.finished:
            return
        t = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
        # A sample at the end of a cycle (t = n T) closes cycle n - 1.
        cycle = math.ceil(t / self.period - 1e-9) - 1
        if cycle != self.cycle and self.headings:
            self.finish_cycle(self.cycle, t)
        self.cycle = max(cycle, 0)
        self.headings.append(self.psi)
        self.rates.append(msg.twist.twist.angular.z)

    def finish_cycle(self, cycle: int, t_end: float) -> None:
        mean = sum(self.headings) / len(self.headings)
        rate = sum(self.rates) / len(self.rates)
        self.headings, self.rates = [], []
        error = self.target - mean
        if cycle >= self.skip_cycles:
            self.update_bias(error)
        line = {
            "cycle": cycle,
            "t_end_s": round(t_end, 9),
            "mean_heading_rad": mean,
            "heading_error_rad": error,
            "mean_yaw_rate_rad_s": rate,
            "bias_pa": self.bias,
        }
        print(json.dumps(line), flush=True)
        if self.max_cycles is not None and cycle + 1 >= self.max_cycles:
            self.finished = True

    def update_bias(self, error: float) -> None:
        # b > 0 turns the fish clockwise (psi falls): to raise psi, lower the bias.
        new = min(max(-self.gain * error, -self.max_bias), self.max_bias)
        self.bias = new
        self.set_pump_parameter("bias_pa", new)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("target", type=float, help="target heading psi, rad (world frame)")
    parser.add_argument("--gain", type=float, default=1e7, help="K, Pa of bias per rad of error")
    parser.add_argument("--skip-cycles", type=int, default=1, help="start-up cycles ignored")
    parser.add_argument("--cycles", type=int, default=None, help="exit after this many")
    add_watch_arguments(parser)
    args, ros_args = parser.parse_known_args(argv)
    if not (math.isfinite(args.target) and math.isfinite(args.gain) and args.gain >= 0):
        parser.error("target and --gain must be finite numbers, --gain >= 0")
    return spin_controller(lambda: HeadingController(args), ros_args, "heading_controller")


if __name__ == "__main__":
    sys.exit(main())
