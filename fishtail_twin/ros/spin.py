"""The main loop shared by every twin node's ``main``: spin, stop on a signal, flush, exit.

``rclpy.init()`` returns None in Jazzy (no context manager); a SingleThreadedExecutor is
used because the multi-threaded one was ~10x slower in ping-pong here (docs/toolchain.md §4).

Nothing published is lost at a clean stop: rclpy's own signal handlers would shut the
context down at once, so a message published just before SIGINT could still be in flight
to a subscriber (a recorder) when the process exits. The nodes therefore run with
``SignalHandlerOptions.NO`` and :func:`~fishtail_twin.ros.bag.stop.stop_on_signals`: on
SIGINT/SIGTERM the loop ends, every reliable publisher waits (at most
:data:`FLUSH_TIMEOUT_S` in all) until its matched subscribers have acknowledged what it
sent, and only then is the node destroyed. A second signal skips the wait.
"""

from __future__ import annotations

import contextlib
import re
import sys
import time
from collections.abc import Callable, Iterator, Sequence

import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions

from fishtail_twin.errors import InputError
from fishtail_twin.ros.bag.stop import stop_on_signals
from fishtail_twin.ros.timing import report_lines

__all__ = ["run_node", "flush_publishers", "init_rclpy", "rclpy_session", "FLUSH_TIMEOUT_S"]

#: Longest wait for acknowledgements at a stop, s (all publishers together). They come
#: within ~50 ms (the writers' heartbeat period, fastdds_discovery.xml); well under the
#: launcher's grace time after a node died (0.7 s), where a dead subscriber never acks.
FLUSH_TIMEOUT_S = 0.3


def init_rclpy(args: Sequence[str] | None, **kwargs) -> None:
    """``rclpy.init`` whose failure (an unreadable ``--params-file``, a bad ROS argument)
    is an :class:`~fishtail_twin.errors.InputError` (one line, exit 2), not a traceback."""
    from rclpy._rclpy_pybind11 import RCLError

    try:
        rclpy.init(args=list(args) if args is not None else None, **kwargs)
    except RCLError as exc:
        # "failed to initialize rcl: Couldn't parse params file: '...'. Error: ..., at
        # /project/src/parser.c:271, at ..." -> without the C source locations
        text = re.sub(r",? at /\S+:\d+", "", str(exc)).strip()
        raise InputError(f"cannot start ROS: {text}") from None


@contextlib.contextmanager
def rclpy_session() -> Iterator[None]:
    """rclpy initialised for the block (the Python APIs ``record`` and ``play``): with no
    ROS arguments and our own signal handling, unless the caller already initialised it;
    shut down after the block if it was started here."""
    owns = not rclpy.ok()
    if owns:
        rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)
    try:
        yield
    finally:
        if owns:
            rclpy.try_shutdown()


def flush_publishers(node: Node, timeout_s: float = FLUSH_TIMEOUT_S) -> bool:
    """Wait until every reliable publisher of ``node`` has its messages acknowledged by
    every matched subscriber (at most ``timeout_s`` in all); True if all were."""
    deadline = time.monotonic() + timeout_s
    ok = True
    for pub in list(node.publishers):
        if pub.qos_profile.reliability != ReliabilityPolicy.RELIABLE:
            continue
        left = deadline - time.monotonic()
        if left <= 0:
            return False
        try:
            ok &= bool(pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9))))
        except Exception:  # the context is already gone: nothing more can be sent
            return False
    return ok


def run_node(make: Callable[[], Node], args: Sequence[str] | None = None) -> int:
    """Init rclpy with ``args`` (``--ros-args ...``), build the node, spin until SIGINT or
    SIGTERM, flush its publishers, shut down; returns the exit code 0.

    A :class:`~fishtail_twin.errors.FishtailError` raised while building the node (bad
    parameter) propagates after shutdown, so the CLI prints it as one line (exit 2).
    """
    init_rclpy(args, signal_handler_options=SignalHandlerOptions.NO)
    node = None
    try:
        with stop_on_signals() as stop:
            node = make()
            executor = SingleThreadedExecutor()
            executor.add_node(node)
            while not stop.is_set() and rclpy.ok():
                executor.spin_once(timeout_sec=0.1)
            stops = getattr(stop, "count", 1)
            if rclpy.ok() and stops < 2:
                flush_publishers(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        # A callback that was running when the context was shut down fails on its next
        # publish ("context is invalid"): that is a clean stop, not a crash.
        if node is None or rclpy.ok():
            raise
    finally:
        if node is not None:
            for line in report_lines(node):  # read back by the launcher
                # stderr, not the logger: rosout may be gone at this point
                print(f"[{node.get_fully_qualified_name()}] {line}", file=sys.stderr)
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
