"""``replay PATH --foxglove``: a recording served to Foxglove with the live twin's layout.

The replayer republishes the bag on ROS as usual and hands each message to a
:class:`~fishtail_twin.ros.foxglove.bridge.FoxgloveBridge` offering the bag's topics, so
the client sees the same channels, scene and transforms as from the live bridge. Sim time
going back (``--loop``) resets the clients' session.
"""

from __future__ import annotations

import os
import sys
import time
from typing import Any

from fishtail_twin.config import load_config, load_named_section
from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.foxglove.bridge import FoxgloveBridge

__all__ = ["bag_bridge", "BagFeed", "wait_for_client"]


def bag_bridge(
    path: str | os.PathLike,
    *,
    host: str | None = None,
    port: int | None = None,
    config_dir: str | os.PathLike | None = None,
) -> FoxgloveBridge:
    """A bridge offering every topic of the recording at ``path``.

    Raises:
        InputError: not a readable bag, or the port cannot be bound.
    """
    cfg = load_config(config_dir)
    fox = load_named_section("foxglove", cfg.directory)
    topics = {name: info.type for name, info in BagReader(str(path)).topics().items()}
    return FoxgloveBridge(
        topics,
        markers_topic=cfg.topics.hydro_markers.name,
        joints_topic=cfg.topics.joint_states.name,
        robot=cfg.robot,
        odom_topic=cfg.topics.odom.name,
        host=host or fox.host,
        port=fox.port if port is None else port,
        message_backlog_size=fox.message_backlog_size,
        time_period_s=fox.time_period_s,
    )


class BagFeed:
    """``Player.play(on_message=...)`` callback: each replayed message to the bridge."""

    def __init__(self, bridge: FoxgloveBridge):
        self.bridge = bridge
        self._last_ns = -1

    def __call__(self, message: Any) -> None:
        if message.log_time_ns < self._last_ns:
            self.bridge.restart()  # the next loop: the clients start over
        self._last_ns = message.log_time_ns
        self.bridge.forward(message.topic, message.data)


def wait_for_client(bridge: FoxgloveBridge, timeout_s: float | None = None) -> bool:
    """Wait until a client has subscribed to some channel (at most ``timeout_s``; None:
    until then, Ctrl-C stops). Returns whether one did."""
    print(
        f"fishtail-twin replay: waiting for a Foxglove client at {bridge.url} (Ctrl-C stops)",
        file=sys.stderr,
        flush=True,
    )
    deadline = None if timeout_s is None else time.monotonic() + timeout_s
    while bridge.stats.clients == 0:
        if deadline is not None and time.monotonic() >= deadline:
            return False
        time.sleep(0.05)
    time.sleep(0.2)  # the client's other subscriptions arrive in the same burst
    return True
