"""The Jazzy main-loop idiom shared by every node's ``main``.

``rclpy.init()`` returns None in Jazzy (no context manager); a SingleThreadedExecutor is
used because the multi-threaded one was ~10x slower in ping-pong here (REFERENCE.md §5).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node

__all__ = ["run_node"]


def run_node(make: Callable[[], Node], args: Sequence[str] | None = None) -> int:
    """Init rclpy with ``args`` (``--ros-args ...``), build the node, spin until shutdown.

    A :class:`~fishtail_twin.errors.FishtailError` raised while building the node (bad
    parameter) propagates after shutdown, so the CLI prints it as one line (exit 2).
    """
    rclpy.init(args=list(args) if args is not None else None)
    node = None
    try:
        node = make()
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        # A callback that was running when SIGINT shut the context down fails on its next
        # publish ("context is invalid"): that is a clean stop, not a crash.
        if node is None or rclpy.ok():
            raise
    finally:
        if node is not None:
            timer = getattr(node, "timer", None)  # physics timing, read by the launcher
            if timer is not None and timer.times:
                # stderr, not the logger: rosout is gone once SIGINT has shut rclpy down
                print(f"[{node.get_fully_qualified_name()}] {timer.line()}", file=sys.stderr)
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
