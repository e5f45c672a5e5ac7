"""``/fishtail/pump``: the pump pressure generator as a ROS node (thin adapter).

Publishes the pump pressure (``topics.pressure``, FluidPressure, Pa) once for every
``/clock`` message it receives, evaluated by :class:`~fishtail_twin.core.pump.Pump` at that
sim time and stamped with it: in lockstep the dynamics node publishes t_{k+1} on /clock and
waits for p_{k+1} (see :mod:`fishtail_twin.ros.dynamics_node`). The time passed to the core
is ``stamp_ns * 1e-9``, the expression the offline twin uses, so both get the same numbers.

In ``mode: direct`` the pump follows ``topics.pressure_command``. A command outside the rated
range is clamped to it and a non-finite one is rejected; both are logged (at most once a
second) and counted, and the counts are reported when the node stops
(:mod:`fishtail_twin.ros.command_report`; the launcher's summary shows them). Every field of
``pump.yaml`` is a parameter that may be changed at run time through the parameter
services (phase-continuous, :meth:`Pump.set_parameters`); a bad value is refused with the
config error as the reason.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure

from fishtail_twin.config import PumpConfig, TopicsConfig, TwinConfig, load_config
from fishtail_twin.core.pump import Pump
from fishtail_twin.ros import convert, prebuilt, topics
from fishtail_twin.ros.command_report import CommandCounts
from fishtail_twin.ros.params import ConfigParameters
from fishtail_twin.ros.sensors import SensorStage
from fishtail_twin.ros.spin import run_node
from fishtail_twin.ros.splits import Splits

__all__ = ["PumpNode", "main"]


class PumpNode(Node):
    """Pump node; ``namespace`` is ``topics.yaml``'s (``/fishtail``)."""

    def __init__(
        self, namespace: str = "/fishtail", twin_cfg: TwinConfig | None = None, **kwargs: Any
    ):
        super().__init__("pump", namespace=namespace, **kwargs)
        self.topics = ConfigParameters(self, TopicsConfig).config
        self.params = ConfigParameters(self, PumpConfig, mutable=True, on_change=self._changed)
        self.pump = Pump(self.params.config)
        self._last_ns = -1
        self.commands = CommandCounts()
        self.splits = Splits()  # where the time per step goes (bench `ros`)
        self._pub = topics.publisher(self, self.topics.pressure)
        self._out = prebuilt.PressureOut()
        topics.subscription(self, self.topics.clock, self._on_clock)
        topics.subscription(self, self.topics.pressure_command, self._on_command)
        self.sensors = SensorStage(self, "pump", twin_cfg)  # launch --sensors

    def _changed(self, cfg: PumpConfig, changes: dict[str, Any]) -> None:
        self.pump.set_parameters(**changes)
        self.get_logger().info(f"pump parameters changed: {changes}")

    def _on_clock(self, msg: Clock) -> None:
        sp = self.splits
        with sp.section("callback"):
            with sp.section("convert"):
                ns = convert.time_to_ns(msg.clock)
            if ns <= self._last_ns:  # a replayed (transient_local) or repeated tick
                return
            self._last_ns = ns
            with sp.section("physics"):
                p = self.pump.advance_to(ns * 1e-9)
            with sp.section("build"):
                out = self._out.fill(ns, p)
            with sp.section("publish"):
                self._pub.publish(out)
            if self.sensors:
                for name, value in (("pressure", p), ("command", self.pump.state.command_pa)):
                    if self.sensors.wants(name):
                        self.sensors.publish(name, ns, (value,))
            sp.step()

    def _on_command(self, msg: FluidPressure) -> None:
        _, p = convert.pressure_from_msg(msg)
        accepted = self.pump.command(p)
        state, c = self.pump.state, self.commands
        c.received += 1
        if not accepted:
            c.rejected = state.rejected
            self.get_logger().warning(
                f"rejected a non-finite pressure command {p!r} ({c.rejected} so far)",
                throttle_duration_sec=1.0,
            )
        elif state.clamped > c.clamped:
            c.clamped = state.clamped
            rated = self.pump.cfg.rated_pressure_pa
            self.get_logger().warning(
                f"clamped a pressure command of {p:g} Pa to the rated range +-{rated:g} Pa "
                f"({c.clamped} so far)",
                throttle_duration_sec=1.0,
            )

    def report_lines(self) -> list[str]:
        """The end-of-run report (:func:`fishtail_twin.ros.spin.run_node` prints it)."""
        return [self.commands.line()]


def main(args: Sequence[str] | None = None, cfg: TwinConfig | None = None) -> int:
    """Run the pump node (``args``: ROS arguments, e.g. ``--ros-args --params-file F``)."""
    cfg = cfg or load_config()
    return run_node(lambda: PumpNode(cfg.topics.namespace, cfg), args)
