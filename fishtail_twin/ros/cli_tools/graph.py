"""The graph as the command-line tools see it: :class:`GraphSession`.

A session is one rclpy context with one hidden node (``_fishtail_cli_<pid>``: hidden
names are left out of ``node list``, as ros2cli's own daemon is), no parameter services
and no ``/rosout`` publisher, on the environment's ``ROS_DOMAIN_ID`` (or ``--domain-id``)
with the twin's discovery defaults (:mod:`fishtail_twin.ros.env`). Every wait spins with a
deadline; nothing waits on a fixed sleep, and nothing waits forever:

* :meth:`GraphSession.wait_for_twin`: until a node in the twin's namespace is discovered,
  else :class:`~fishtail_twin.errors.InputError` naming the domain;
* :meth:`GraphSession.settle`: until the topic and node lists stop changing (discovery of
  a late joiner's endpoints), at most a bounded time;
* :meth:`GraphSession.topic` / :meth:`GraphSession.node_name`: a name that is not in the
  graph within the timeout is an InputError naming the close matches
  (:func:`difflib.get_close_matches`).
"""

from __future__ import annotations

import difflib
import os
import time
from collections.abc import Callable
from typing import Any

from fishtail_twin.errors import InputError

__all__ = ["GraphSession", "close_matches", "domain_id", "full_node_name"]


def domain_id(explicit: int | None = None) -> int:
    """The ROS domain in use: ``explicit``, else ``$ROS_DOMAIN_ID``, else 0."""
    if explicit is not None:
        return int(explicit)
    try:
        return int(os.environ.get("ROS_DOMAIN_ID", "0") or 0)
    except ValueError:
        raise InputError(
            f"ROS_DOMAIN_ID must be an integer, got {os.environ['ROS_DOMAIN_ID']!r}"
        ) from None


def close_matches(name: str, candidates: list[str]) -> str:
    """``'; close matches: a, b'`` (or ``'; known: ...'`` when none is close)."""
    near = difflib.get_close_matches(name, candidates, n=3, cutoff=0.6)
    if not near:  # the last path element alone ("joint_state" for "/x/joint_states")
        tail = {c.rsplit("/", 1)[-1]: c for c in candidates}
        near = [tail[t] for t in difflib.get_close_matches(name.rsplit("/", 1)[-1], list(tail))]
    if near:
        return "; close matches: " + ", ".join(near)
    return "; known: " + ", ".join(sorted(candidates)) if candidates else ""


def full_node_name(name: str, namespace: str) -> str:
    """``/fishtail/pump`` as given, or ``pump`` completed with the twin's namespace."""
    if name.startswith("/"):
        return name
    return namespace.rstrip("/") + "/" + name


class GraphSession:
    """A hidden node on the domain for one command; use as a context manager.

    Args:
        namespace: the twin's namespace (``topics.yaml``).
        timeout_s: how long to wait for the twin to appear.
        domain: ROS domain (default: the environment's).
    """

    def __init__(self, namespace: str, timeout_s: float, domain: int | None = None):
        if not timeout_s > 0:
            raise InputError(f"--timeout must be > 0 s, got {timeout_s!r}")
        self.namespace = namespace
        self.timeout_s = float(timeout_s)
        self.domain = domain_id(domain)
        if not 0 <= self.domain <= 232:
            raise InputError(f"ROS_DOMAIN_ID must be in 0..232, got {self.domain}")
        self.node: Any = None
        self._ctx: Any = None
        self._executor: Any = None

    def __enter__(self) -> GraphSession:
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node
        from rclpy.signals import SignalHandlerOptions

        from fishtail_twin.ros.env import apply_ros_defaults

        apply_ros_defaults(self.domain)
        self._ctx = Context()
        rclpy.init(
            args=[],
            context=self._ctx,
            domain_id=self.domain,
            signal_handler_options=SignalHandlerOptions.NO,
        )
        self.node = Node(
            f"_fishtail_cli_{os.getpid()}",
            context=self._ctx,
            start_parameter_services=False,
            enable_rosout=False,
        )
        self._executor = SingleThreadedExecutor(context=self._ctx)
        self._executor.add_node(self.node)
        return self

    def __exit__(self, *exc: object) -> None:
        import rclpy

        if self._executor is not None:
            self._executor.shutdown(timeout_sec=0)
        if self.node is not None:
            self.node.destroy_node()
        if self._ctx is not None:
            rclpy.try_shutdown(context=self._ctx)
            self._ctx.destroy()

    # ------------------------------------------------------------------ waiting
    def spin_once(self, timeout_s: float = 0.05) -> None:
        """Run ready callbacks, waiting at most ``timeout_s``."""
        self._executor.spin_once(timeout_sec=timeout_s)

    def spin_until(self, condition: Callable[[], bool], timeout_s: float) -> bool:
        """Spin until ``condition()`` or ``timeout_s`` has passed; returns ``condition()``."""
        deadline = time.monotonic() + timeout_s
        while not condition():
            left = deadline - time.monotonic()
            if left <= 0:
                return condition()
            self.spin_once(min(0.05, left))
        return True

    def twin_nodes(self) -> list[str]:
        """Full names of the (visible) nodes in the twin's namespace."""
        ns = self.namespace.rstrip("/") or "/"
        return sorted(n for n in self.nodes() if n.rsplit("/", 1)[0] == ns)

    def wait_for_twin(self) -> None:
        """Wait until a twin node is discovered, then let the graph settle.

        Raises:
            InputError: no node in the twin's namespace within the timeout.
        """
        if not self.spin_until(lambda: bool(self.twin_nodes()), self.timeout_s):
            raise InputError(
                f"no twin on ROS_DOMAIN_ID {self.domain}: no node in {self.namespace} "
                f"answered within {self.timeout_s:g} s (is it running, with the same "
                "ROS_DOMAIN_ID and ROS_AUTOMATIC_DISCOVERY_RANGE?)"
            )
        self.settle()

    def settle(self, quiet_s: float = 0.3, limit_s: float = 2.0) -> None:
        """Spin until the topics, nodes and services have not changed for ``quiet_s``
        (at most ``limit_s``): the endpoints of a node arrive after the node itself."""

        def snapshot() -> tuple:
            n = self.node
            return (
                tuple(sorted((t, tuple(ty)) for t, ty in n.get_topic_names_and_types())),
                tuple(sorted(n.get_node_names_and_namespaces())),
                len(n.get_service_names_and_types()),
            )

        deadline = time.monotonic() + limit_s
        last, since = snapshot(), time.monotonic()
        while time.monotonic() < deadline and time.monotonic() - since < quiet_s:
            self.spin_once(0.05)
            now = snapshot()
            if now != last:
                last, since = now, time.monotonic()

    # ------------------------------------------------------------------ the graph
    def topics(self) -> dict[str, list[str]]:
        """Topic name -> type names, sorted by name."""
        return dict(sorted((t, list(ty)) for t, ty in self.node.get_topic_names_and_types()))

    def nodes(self, hidden: bool = False) -> list[str]:
        """Full names of the nodes (without hidden ones unless ``hidden``), sorted."""
        out = []
        for name, ns in self.node.get_node_names_and_namespaces():
            if not hidden and (not name or name.startswith("_")):
                continue
            out.append(ns.rstrip("/") + "/" + name)
        return sorted(out)

    def topic(self, name: str) -> tuple[str, str]:
        """``(name, type)`` of a topic in the graph.

        Raises:
            InputError: the topic is not in the graph (naming the close matches).
        """
        name = name if name.startswith("/") else "/" + name
        self.spin_until(lambda: name in self.topics(), self.timeout_s)  # a late endpoint
        known = self.topics()
        if name not in known:
            raise InputError(f"unknown topic {name!r}{close_matches(name, list(known))}")
        return name, known[name][0]

    def node_name(self, name: str) -> str:
        """The full name of a node in the graph (``pump`` means ``<namespace>/pump``).

        Raises:
            InputError: no such node (naming the close matches).
        """
        full = full_node_name(name, self.namespace)
        self.spin_until(lambda: full in self.nodes(), self.timeout_s)
        known = self.nodes()
        if full not in known:
            raise InputError(f"unknown node {full!r}{close_matches(full, known)}")
        return full

    def has_parameter_services(self, full_name: str) -> bool:
        """Whether node ``full_name`` offers ``~/list_parameters``."""
        ns, name = full_name.rsplit("/", 1)
        services = self.node.get_service_names_and_types_by_node(name, ns or "/")
        return any(s == f"{full_name}/list_parameters" for s, _ in services)
