"""A controller's watch on the twin: is it there, and does its sim time still move?

For controller prototypes (``examples/thrust_controller.py``,
``examples/heading_controller.py``): they must not spin forever once the twin is gone.
:class:`TwinWatch` sets ``failure`` (one sentence) when the twin's pump node has left the
ROS graph or ``/clock`` lost its publisher (the twin was stopped), when ``/clock`` has
not advanced for ``stall_timeout_s`` wall seconds (a twin that was killed or hangs), or
when no twin shows up within ``wait_s``. It polls on the wall (steady) clock, so it
works with ``use_sim_time`` on.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from typing import Any

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

__all__ = ["TwinWatch", "PumpController", "add_watch_arguments", "spin_controller"]


class TwinWatch:
    """Polls the graph every ``period_s`` wall seconds from ``node``'s executor.

    Args:
        node: the controller's node (``use_sim_time`` on: its clock is the last /clock).
        namespace: the twin's namespace (its pump node is ``<namespace>/pump``).
        clock_topic: the twin's ``/clock``.
        wait_s: give up if no twin appears within this time.
        stall_timeout_s: give up when /clock has not advanced for this long.
    """

    def __init__(
        self,
        node: Node,
        namespace: str,
        clock_topic: str,
        wait_s: float,
        stall_timeout_s: float,
        period_s: float = 0.25,
    ):
        self.node = node
        self.namespace = namespace
        self.clock_topic = clock_topic
        self.wait_s = wait_s
        self.stall_timeout_s = stall_timeout_s
        self.steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.started = self.steady.now()
        self.seen = False  # the pump and a /clock publisher were in the graph together
        self.pump_answered = False  # the pump's parameter service answered (set by the user)
        self.failure = ""
        self.last_sim = 0
        self.last_advance = self.steady.now()
        node.create_timer(period_s, self.check, clock=self.steady)

    def check(self) -> None:
        """One look at the graph and the clock (the timer's callback)."""
        now = self.steady.now()
        node = self.node
        # At start-up the pump can answer its parameter service before /clock has a
        # publisher: the twin counts as gone only after it was seen whole, or when a pump
        # that answered has left the graph.
        pump_up = ("pump", self.namespace) in node.get_node_names_and_namespaces()
        present = pump_up and node.count_publishers(self.clock_topic) > 0
        sim = node.get_clock().now().nanoseconds  # use_sim_time: the last /clock
        if sim != self.last_sim:
            self.last_sim, self.last_advance = sim, now
        waited = (now - self.started).nanoseconds * 1e-9
        stalled = (now - self.last_advance).nanoseconds * 1e-9
        if present:
            self.seen = True
        elif self.seen or (self.pump_answered and not pump_up):
            self.failure = "the twin left the ROS graph (its pump node or /clock is gone)"
        elif waited > self.wait_s:
            what = "/clock publisher" if self.pump_answered else f"node {self.namespace}/pump"
            self.failure = f"no twin found in {self.wait_s:g} s (no {what})"
        if not self.failure and self.last_sim and stalled > self.stall_timeout_s:
            self.failure = (
                f"the twin stopped: /clock has not advanced for {stalled:.1f} s "
                f"(last sim time {self.last_sim * 1e-9:.3f} s)"
            )


def add_watch_arguments(parser: argparse.ArgumentParser) -> None:
    """A controller's ``--config``, ``--stall-timeout`` and ``--wait`` options."""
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


def spin_controller(make_node: Callable[[], Any], ros_args: list[str], name: str) -> int:
    """Init rclpy with ``ros_args``, spin ``make_node()`` until its ``finished`` is set or
    its ``failure`` (its :class:`TwinWatch`'s) says why not; 1 with that message on stderr,
    else 0 (also on Ctrl-C)."""
    rclpy.init(args=ros_args)
    node = make_node()
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        while rclpy.ok() and not node.finished and not node.failure:
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        failure = node.failure
        node.destroy_node()
        rclpy.try_shutdown()
    if failure:
        print(f"{name}: {failure}; exiting", file=sys.stderr)
        return 1
    return 0


class PumpController(Node):
    """Base of a controller prototype that commands the pump: ``use_sim_time`` on, a
    :class:`TwinWatch` (``failure``), the pump's parameter client, and one read of the
    pump parameters ``names`` once its services answer (then :meth:`on_pump_parameters`).
    A subclass sets ``finished`` to end :func:`spin_controller`.

    Args:
        name: node name.  namespace, clock_topic: the twin's (topics.yaml).
        names: pump parameters to read (doubles).  wait_s, stall_timeout_s: as TwinWatch.
    """

    def __init__(
        self,
        name: str,
        namespace: str,
        clock_topic: str,
        names: list[str],
        wait_s: float,
        stall_timeout_s: float,
    ):
        from rclpy.parameter import Parameter
        from rclpy.parameter_client import AsyncParameterClient

        super().__init__(name, parameter_overrides=[Parameter("use_sim_time", value=True)])
        self.pump = AsyncParameterClient(self, f"{namespace}/pump")
        self.pump_parameters: dict[str, float] | None = None  # once read
        self.finished = False
        self._names = list(names)
        self._pending: Any = None
        # Watch (wall clock) that the twin is still there and its sim time still moves.
        self.watch = TwinWatch(self, namespace, clock_topic, wait_s, stall_timeout_s)
        # Poll (wall clock) until the pump's parameter services answer.
        self.create_timer(0.05, self._fetch_pump_parameters, clock=self.watch.steady)

    @property
    def failure(self) -> str:
        """Why the controller gave up (the twin is gone), or ''."""
        return self.watch.failure

    def _fetch_pump_parameters(self) -> None:
        if self.pump_parameters is not None or self._pending is not None:
            return
        if not self.pump.services_are_ready():
            return
        self._pending = self.pump.get_parameters(self._names)
        self._pending.add_done_callback(self._got_pump_parameters)

    def _got_pump_parameters(self, future: Any) -> None:
        self._pending = None
        self.watch.pump_answered = True  # its parameter service answered
        values = [v.double_value for v in future.result().values]
        self.pump_parameters = dict(zip(self._names, values, strict=True))
        self.on_pump_parameters(self.pump_parameters)

    def on_pump_parameters(self, values: dict[str, float]) -> None:
        """Called once with the pump parameters read (override)."""

    def set_pump_parameter(self, name: str, value: float) -> None:
        """Set one pump parameter (double); a refusal is logged as an error."""
        from rclpy.parameter import Parameter

        future = self.pump.set_parameters([Parameter(name, value=float(value))])

        def check(done: Any) -> None:
            for r in done.result().results:
                if not r.successful:
                    self.get_logger().error(f"pump refused {name}: {r.reason}")

        future.add_done_callback(check)
