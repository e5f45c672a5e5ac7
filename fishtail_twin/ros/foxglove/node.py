"""``/fishtail/foxglove``: the live Foxglove bridge node (``fishtail-twin node foxglove``).

It offers every topic of ``topics.yaml`` (the per-link wrenches as ``.../link_i``), or the
``topics`` parameter's subset, on a :class:`~fishtail_twin.ros.foxglove.bridge.
FoxgloveBridge`, and subscribes to a ROS topic only while a Foxglove client wants it
(its channel, or the scene built from it): with no client connected the bridge adds no
reader to the twin's graph. Subscriptions are raw (the CDR bytes go out unchanged) with
the topic's reliability from ``topics.yaml`` and a deeper reader queue
(:data:`READER_DEPTH`), so that a bridge process starved of CPU for a moment catches up
instead of losing messages. They are volatile (a client sees the twin from the moment it
subscribes) except for the topics that hold a state rather than a stream: the URDF, the
last markers and ``run_until`` come at once, transient-local. A late subscriber to a
stream would otherwise get the last ``depth`` messages (one second of sim time) in one
burst, which a viewer that rates topics against the server's clock (Lichtblick's "topics
above 60 Hz" alert) takes for a thousand-hertz topic. A slow bridge
never blocks a publisher: the twin's writers keep the last ``depth`` samples and overwrite
the oldest rather than wait for a reader. Messages the bridge missed all the same are
counted from the gaps in each topic's publication sequence numbers (one publisher per
twin topic) and from Fast DDS's lost-sample events.

While a client wants anything, the node also follows ``/clock`` and starts the data
subscriptions only once that clock has run :data:`CLOCK_LEAD_S` (:meth:`FoxgloveNode.
_sync_clock`): the clients' clock then leads the data, and a viewer's rate check against
it sees 50 Hz, not a burst.

The client's wishes arrive on server threads; they only record the wanted set and
trigger a guard condition, whose callback (the executor thread) makes and destroys the
subscriptions.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Sequence
from typing import Any

from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy

from fishtail_twin.config import (
    FoxgloveConfig,
    RobotConfig,
    TopicsConfig,
    TopicSpec,
    TwinConfig,
    load_config,
    load_named_section,
)
from fishtail_twin.errors import InputError
from fishtail_twin.ros import topics as ros_topics
from fishtail_twin.ros.foxglove.bridge import FoxgloveBridge
from fishtail_twin.ros.params import ConfigParameters
from fishtail_twin.ros.recorder import stamp_ns
from fishtail_twin.ros.spin import run_node

__all__ = ["FoxgloveNode", "READER_DEPTH", "CLOCK_LEAD_S", "twin_topics", "main"]

#: Queue depth of the bridge's subscriptions (at least the topic's own depth).
READER_DEPTH = 1000
#: Sim time the clients' clock runs before the data start (see ``FoxgloveNode._sync_clock``):
#: at 50 Hz, a viewer whose clock span lags by up to ~2 s still rates the topics below 60 Hz.
CLOCK_LEAD_S = 2.0


def twin_topics(t: TopicsConfig, n_links: int) -> dict[str, TopicSpec]:
    """Every topic of ``topics.yaml`` by name, the link wrenches expanded to ``link_i``."""
    out: dict[str, TopicSpec] = {}
    for spec in t.specs():
        if spec is t.hydro_link_wrench:
            for i in range(n_links):
                out[f"{spec.name}/link_{i + 1}"] = spec
        else:
            out[spec.name] = spec
    return out


class FoxgloveNode(Node):
    """The bridge node.

    Args:
        namespace: node namespace (``topics.yaml``'s).
        **kwargs: passed to :class:`rclpy.node.Node` (``context``, ``parameter_overrides``).

    Raises:
        ConfigError / InputError: a bad parameter, an unknown topic, or a port in use.
    """

    def __init__(
        self,
        namespace: str = "/fishtail",
        extra_topics: dict[str, TopicSpec] | None = None,
        **kwargs: Any,
    ):
        # No parameter services: nothing here changes at run time, and every waitable less
        # makes each executor spin (one per forwarded message) cheaper.
        kwargs.setdefault("start_parameter_services", False)
        super().__init__("foxglove", namespace=namespace, **kwargs)
        t = ConfigParameters(self, TopicsConfig).config
        robot = ConfigParameters(self, RobotConfig).config
        self.config = ConfigParameters(self, FoxgloveConfig).config
        self.declare_parameter("topics", Parameter.Type.STRING_ARRAY)
        self.specs = twin_topics(t, robot.n_links) | (extra_topics or {})
        try:
            subset = self.get_parameter("topics").value or []
        except Exception:  # ParameterUninitializedException: not given
            subset = []
        if subset:
            unknown = sorted(set(subset) - set(self.specs))
            if unknown:
                raise InputError(
                    f"not a topic of topics.yaml: {', '.join(unknown)}; "
                    f"known: {', '.join(sorted(self.specs))}"
                )
            self.specs = {k: v for k, v in self.specs.items() if k in subset}
        self.lost: dict[str, int] = {}
        self.gaps: dict[str, int] = {}
        self._last_seq: dict[str, int] = {}
        self._subs: dict[str, Any] = {}
        self._clock_spec = t.clock
        # state, not a stream: a client gets the last one at once
        self._latched = {t.robot_description.name, t.hydro_markers.name, t.run_until.name}
        self._clock_sub: Any = None
        self._lead_timer: Any = None
        self._clock_seen = False
        self._wanted: set[str] = set()
        self._lock = threading.Lock()
        self._guard = self.create_guard_condition(self._sync)
        c = self.config
        self.bridge = FoxgloveBridge(
            {name: spec.type for name, spec in self.specs.items()},
            markers_topic=t.hydro_markers.name,
            joints_topic=t.joint_states.name,
            robot=robot,
            odom_topic=t.odom.name,
            host=c.host,
            port=c.port,
            message_backlog_size=c.message_backlog_size,
            time_period_s=c.time_period_s,
            on_demand=self._on_demand,
        )
        # stderr, flushed: the launcher reads this line from the log for the URL.
        print(
            f"[foxglove] listening on {self.bridge.url} (Foxglove: open connection -> "
            f"Foxglove WebSocket -> {self.bridge.url}; web app: {self.bridge.app_url()})",
            file=sys.stderr,
            flush=True,
        )

    def _on_demand(self, names: set[str]) -> None:  # a server thread
        with self._lock:
            self._wanted = set(names)
        self._guard.trigger()

    def _sync(self) -> None:  # the executor thread
        with self._lock:
            wanted = set(self._wanted)
        self._sync_clock(bool(wanted))
        if not self._clock_seen:
            wanted = set()  # the data follow the clock (see _sync_clock)
        for name in sorted(set(self._subs) - wanted):
            self.destroy_subscription(self._subs.pop(name))
        for name in sorted(wanted - set(self._subs)):
            spec = self.specs[name]
            qos = ros_topics.qos_profile(spec)
            qos.depth = max(qos.depth, READER_DEPTH)
            if name not in self._latched:
                qos.durability = DurabilityPolicy.VOLATILE  # from now on (see the docstring)
            self._last_seq.pop(name, None)
            self._subs[name] = self.create_subscription(
                ros_topics.message_class(spec),
                name,
                self._forwarder(name),
                qos,
                raw=True,
                event_callbacks=SubscriptionEventCallbacks(message_lost=self._loss_counter(name)),
            )

    def _sync_clock(self, on: bool) -> None:
        """While a client wants anything, follow the twin's clock (transient-local: its
        last ``depth`` ticks at once); the data subscriptions start once that clock has
        advanced :data:`CLOCK_LEAD_S` of sim time (or that much wall time has passed, for
        a paused twin): the clients' clock then runs that far ahead of the first data.
        A viewer that rates topics by the messages it counted over the span of the clock
        it has seen (Lichtblick, whose span lags while it renders) then sees 50 Hz."""
        if on and self._clock_sub is None:
            spec = self._clock_spec
            bridge, first = self.bridge, [-1]

            def on_clock(data: bytes) -> None:
                ns = stamp_ns(data)
                bridge.clock(ns)
                first[0] = ns if first[0] < 0 else first[0]
                if not self._clock_seen and ns - first[0] >= CLOCK_LEAD_S * 1e9:
                    self._lead_done()

            self._clock_sub = self.create_subscription(
                ros_topics.message_class(spec),
                spec.name,
                on_clock,
                ros_topics.qos_profile(spec),
                raw=True,
            )
            self._lead_timer = self.create_timer(CLOCK_LEAD_S, self._lead_done)
        elif not on and self._clock_sub is not None:
            self.destroy_subscription(self._clock_sub)
            self._clock_sub, self._clock_seen = None, False
            self._cancel_lead_timer()

    def _lead_done(self) -> None:
        self._cancel_lead_timer()
        if not self._clock_seen and self._clock_sub is not None:
            self._clock_seen = True
            self._guard.trigger()

    def _cancel_lead_timer(self) -> None:
        if self._lead_timer is not None:
            self.destroy_timer(self._lead_timer)
            self._lead_timer = None

    def _forwarder(self, name: str):
        forward = self.bridge.forward
        last, gaps = self._last_seq, self.gaps

        def on_message(data: bytes, info: dict) -> None:
            seq = int(info.get("publication_sequence_number") or 0)
            prev = last.get(name)
            if prev is not None and seq > prev + 1:
                gaps[name] = gaps.get(name, 0) + seq - prev - 1
            if seq:
                last[name] = seq
            forward(name, data)

        return on_message

    def _loss_counter(self, name: str):
        def on_lost(info: Any) -> None:
            self.lost[name] = self.lost.get(name, 0) + int(info.total_count_change)

        return on_lost

    def destroy_node(self) -> None:
        """Close the server, print the bridge's counts on stderr, destroy the node."""
        bridge = getattr(self, "bridge", None)
        if bridge is not None:
            bridge.close()
            lost, gaps = sum(self.lost.values()), sum(self.gaps.values())
            print(
                f"[foxglove] {bridge.stats.line()}, {gaps} missed (sequence gaps), "
                f"{lost} lost (DDS events)",
                file=sys.stderr,
            )
        super().destroy_node()


def main(args: Sequence[str] | None = None, cfg: TwinConfig | None = None) -> int:
    """Run the bridge node (``args``: ROS arguments)."""
    base = cfg or load_config()
    load_named_section("foxglove", base.directory)  # a missing or bad foxglove.yaml: one-line error
    from fishtail_twin.ros.sensors import observed_topics

    extra = observed_topics(base)  # the sensors stage's topics and launch --follow's residuals
    return run_node(lambda: FoxgloveNode(base.topics.namespace, extra), args)
