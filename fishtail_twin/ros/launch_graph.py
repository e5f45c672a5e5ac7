"""The launcher's own node: it starts sim time, follows it, and checks the graph is up.

:class:`LauncherNode` publishes the tail's URDF on ``/robot_description`` (latched) and
``run_until``, follows the run on ``hydro/wrench`` (the
last message of each step: the thrust and the latest sim time), keeps the raw payloads of
the topics it is asked to collect, and answers :meth:`LauncherNode.missing`: what of the
twin's graph is not up yet (nodes, handshake topics with their publisher and subscriber,
its own subscriptions matched, every twin topic subscribed by the recorder).
"""

from __future__ import annotations

from typing import Any

from geometry_msgs.msg import WrenchStamped
from rclpy.node import Node

from fishtail_twin.config import TwinConfig
from fishtail_twin.errors import InputError
from fishtail_twin.ros import convert, topics
from fishtail_twin.ros.description.publisher import publish_robot_description

__all__ = ["LauncherNode"]


class LauncherNode(Node):
    """The launcher's node in the twin's namespace (no parameter services).

    Args:
        cfg: the twin's config.
        collect: topic names whose raw payloads are kept.
        messages: where they go (topic name -> payloads in arrival order).
        free: the dynamics node is in ``mode: free`` (the recorder must also have ``odom``
            and ``dynamics/body_state`` before sim time starts).
        extra_topics: more topics the twin publishes that the recorder must have first
            (the sensors stage's).
        robot_topics: ``FluidPressure`` topics another program publishes, on which a first
            message must have come before sim time starts (``launch --follow``: the
            robot's pressure).
        **kwargs: passed to :class:`rclpy.node.Node` (``context``).

    Attributes:
        thrust: ``(sim time ns, thrust N)`` of every wrench received.
        last_ns: the latest sim time seen, ns (-1 before the first wrench).
        collected: payloads collected so far.
    """

    def __init__(
        self,
        cfg: TwinConfig,
        collect: list[str],
        messages: dict[str, list[bytes]],
        free: bool = False,
        extra_topics: list[str] | None = None,
        robot_topics: list[str] | None = None,
        **kwargs: Any,
    ):
        t = cfg.topics
        # Internal node: no parameter services (a smaller wait set each spin).
        super().__init__(
            "launcher", namespace=t.namespace, start_parameter_services=False, **kwargs
        )
        self.cfg = cfg
        self.free = free  # free swimming: odom and body_state are published too
        self.extra_topics = list(extra_topics or [])
        self.robot_topics = list(robot_topics or [])
        self.robot_seen: set[str] = set()
        if self.robot_topics:
            from rclpy.qos import QoSProfile, ReliabilityPolicy
            from sensor_msgs.msg import FluidPressure

            qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)
            for name in self.robot_topics:

                def seen(_msg: bytes, name: str = name) -> None:
                    self.robot_seen.add(name)

                self.create_subscription(FluidPressure, name, seen, qos, raw=True)
        self.thrust: list[tuple[int, float]] = []
        self.last_ns = -1
        self.collected = 0
        self.run_pub = topics.publisher(self, t.run_until)
        self.description_pub = publish_robot_description(self, cfg)  # latched
        self.subs = [topics.subscription(self, t.hydro_wrench, self._on_wrench)]
        specs = {s.name: s for s in t.specs()}
        for name in collect:
            if name not in specs:
                raise InputError(f"cannot collect unknown topic {name!r}")
            store = messages.setdefault(name, [])

            def keep(data: bytes, store: list[bytes] = store) -> None:
                store.append(data)
                self.collected += 1

            spec = specs[name]
            self.subs.append(
                self.create_subscription(
                    topics.message_class(spec), name, keep, topics.qos_profile(spec), raw=True
                )
            )

    def _on_wrench(self, msg: WrenchStamped) -> None:
        # The wrench of state k is the last message of step k: it tracks progress too.
        ns, f, _ = convert.wrench_arrays(msg)
        self.thrust.append((ns, float(f[0])))
        self.last_ns = max(self.last_ns, ns)

    def missing(self, nodes: set[str], recorder: bool, foxglove_ready: bool) -> str | None:
        """What of the graph is not up yet (``nodes [...]`` or ``topics [...]``), or None."""
        t = self.cfg.topics
        found = {n for n, space in self.get_node_names_and_namespaces() if space == t.namespace}
        lost = sorted(nodes - found)
        if lost:
            return f"nodes {lost}"
        handshake = [
            t.pressure,
            t.clock,
            t.joint_states,
            t.joint_accelerations,
            t.hydro_joint_torques,
            t.hydro_added_mass,
        ]
        # Subscribers counted beyond the launcher's own (collect) subscriptions.
        own = {s.name: sum(x.topic_name == s.name for x in self.subs) for s in handshake}
        bad = [
            s.name
            for s in handshake
            if self.count_publishers(s.name) < 1 or self.count_subscribers(s.name) < 1 + own[s.name]
        ]
        if self.run_pub.get_subscription_count() < 1:
            bad.append(t.run_until.name)
        bad += [s.topic_name for s in self.subs if s.get_publisher_count() < 1]
        bad += [f"{n} (no message yet)" for n in self.robot_topics if n not in self.robot_seen]
        if recorder:
            bad += [f"{name} (recorder)" for name in self.unrecorded()]
        if not foxglove_ready:
            bad.append("the Foxglove bridge's server")
        return f"topics {bad}" if bad else None

    def unrecorded(self) -> list[str]:
        """The twin's published topics that the recorder node does not subscribe to yet.

        Sim time must not start before: volatile topics would lose their first messages,
        and a short run could end before the recorder's next graph scan.
        """
        t = self.cfg.topics
        skip: tuple[str, ...] = (t.pressure_command.name, t.hydro_link_wrench.name)
        if not self.free:  # only the free fish publishes these
            skip += (t.odom.name, t.body_state.name)
        names = [s.name for s in t.specs() if s.name not in skip]
        names += [f"{t.hydro_link_wrench.name}/link_{i + 1}" for i in range(self.cfg.robot.n_links)]
        names += self.extra_topics
        return [
            name
            for name in names
            if not any(
                i.node_name == "recorder" for i in self.get_subscriptions_info_by_topic(name)
            )
        ]
