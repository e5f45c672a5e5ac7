"""``fishtail-twin topic list|echo|hz|info``: ros2cli's ``ros2 topic`` verbs and output.

Each function takes a :class:`~.graph.GraphSession` on which the twin was found and prints
what ``ros2 topic`` prints:

* ``list``: one name a line (``-t``: ``name [type]``; ``-c``: the count);
* ``echo``: YAML documents, each ended by ``---`` (``--csv``: one line a message;
  ``--field a.b``: that field only); the subscription's QoS is the publishers' (reliable
  and transient-local when every publisher is, as ros2cli chooses), so a latched topic
  shows its history;
* ``hz``: every second ``average rate: R`` and ``\\tmin: .. max: .. std dev: .. window: N``
  over the last ``--window`` intervals between messages, on this machine's clock (ros2's
  default, wall time);
* ``info``: ``Type``, ``Publisher count``, ``Subscription count`` (``-v``: each endpoint).

A stream (``echo`` without ``--once``, ``hz``) runs until Ctrl-C, ``--timeout`` /
``--duration``, or until the topic has had no publisher for the session's timeout (the
twin is gone); ``echo --once`` waits at most the timeout for its message.
"""

from __future__ import annotations

import math
import sys
import time
from collections import deque
from collections.abc import Callable
from typing import Any

from fishtail_twin.errors import InputError
from fishtail_twin.ros.cli_tools.graph import GraphSession
from fishtail_twin.ros.cli_tools.message_text import (
    field_value,
    message_to_csv,
    message_to_yaml,
)

__all__ = ["topic_list", "topic_info", "topic_echo", "topic_hz", "HzStats", "echo_qos"]


def topic_list(s: GraphSession, show_types: bool = False, count: bool = False) -> None:
    """Print the topics of the graph, as ``ros2 topic list [-t] [-c]``."""
    topics = s.topics()
    if count:
        print(len(topics))
        return
    for name, types in topics.items():
        print(f"{name} [{', '.join(types)}]" if show_types else name)


def topic_info(s: GraphSession, name: str, verbose: bool = False) -> None:
    """Print a topic's type and endpoint counts, as ``ros2 topic info [-v]``."""
    name, _ = s.topic(name)
    types = s.topics()[name]
    end = "\n\n" if verbose else "\n"
    print(f"Type: {types[0] if len(types) == 1 else types}", end=end)
    print(f"Publisher count: {s.node.count_publishers(name)}", end=end)
    if verbose:
        for info in s.node.get_publishers_info_by_topic(name):
            print(info, end=end)
    print(f"Subscription count: {s.node.count_subscribers(name)}", end=end)
    if verbose:
        for info in s.node.get_subscriptions_info_by_topic(name):
            print(info, end=end)


def echo_qos(publishers: list[Any]) -> Any:
    """ros2cli's choice for ``echo``: sensor-data depth, reliable / transient-local only
    when every publisher offers it."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    qos = QoSProfile(  # rclpy's qos_profile_sensor_data, ros2cli's starting point
        depth=5, reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE
    )
    if publishers:
        if all(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in publishers):
            qos.reliability = ReliabilityPolicy.RELIABLE
        if all(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in publishers):
            qos.durability = DurabilityPolicy.TRANSIENT_LOCAL
    return qos


def _message_class(type_name: str) -> Any:
    from fishtail_twin.ros.recorder import import_message_type

    return import_message_type(type_name)


def _stream(
    s: GraphSession,
    name: str,
    handle: Callable[[], bool],
    until: float | None,
) -> None:
    """Spin until ``handle()`` says stop, the ``until`` deadline, or the topic has had no
    publisher for the session's timeout."""
    gone_since: float | None = None
    while True:
        now = time.monotonic()
        if until is not None and now >= until:
            return
        s.spin_once(0.05 if until is None else max(0.0, min(0.05, until - now)))
        if handle():
            return
        if s.node.count_publishers(name) == 0:
            gone_since = gone_since or time.monotonic()
            if time.monotonic() - gone_since > s.timeout_s:
                print(
                    f"fishtail-twin topic: {name} has had no publisher for {s.timeout_s:g} s "
                    "(the twin left the graph); stopping",
                    file=sys.stderr,
                )
                return
        else:
            gone_since = None


def topic_echo(
    s: GraphSession,
    name: str,
    *,
    once: bool = False,
    field: str | None = None,
    csv: bool = False,
    truncate_length: int | None = 128,
    no_arr: bool = False,
    no_str: bool = False,
    flow_style: bool = False,
    timeout_s: float | None = None,
) -> None:
    """Print the messages of a topic, as ``ros2 topic echo``.

    Raises:
        InputError: unknown topic or field; ``once`` and no message within the timeout.
    """
    name, type_name = s.topic(name)
    path = [p for p in (field or "").split(".") if p]
    if field is not None and not path:
        raise InputError(f"--field: expected a.b, got {field!r}")
    cls = _message_class(type_name)
    printed: list[int] = [0]
    errors: list[str] = []

    def on_message(msg: Any) -> None:
        if once and printed[0]:
            return
        value = msg
        if path:
            try:
                value = field_value(msg, path)
            except KeyError as exc:
                errors.append(f"--field {field}: {exc.args[0]} ({type_name})")
                return
        if hasattr(value, "get_fields_and_field_types"):
            if csv:
                text = message_to_csv(
                    value, truncate_length=truncate_length, no_arr=no_arr, no_str=no_str
                )
            else:
                text = message_to_yaml(
                    value,
                    truncate_length=truncate_length,
                    no_arr=no_arr,
                    no_str=no_str,
                    flow_style=flow_style,
                )
        else:
            plain = value.tolist() if hasattr(value, "tolist") else value
            text = str(list(plain) if isinstance(plain, tuple | list) else plain)
        end = "\n" if csv else ("---\n" if text.endswith("\n") else "\n---\n")
        sys.stdout.write(text.rstrip("\n") + "\n" if csv else text + end)
        sys.stdout.flush()
        printed[0] += 1

    qos = echo_qos(s.node.get_publishers_info_by_topic(name))
    sub = s.node.create_subscription(cls, name, on_message, qos)
    try:
        wait = timeout_s if timeout_s is not None else (s.timeout_s if once else None)
        until = None if wait is None else time.monotonic() + wait
        _stream(s, name, lambda: bool(errors) or (once and printed[0] > 0), until)
    finally:
        s.node.destroy_subscription(sub)
    if errors:
        raise InputError(errors[0])
    if once and not printed[0]:
        raise InputError(f"no message on {name} within {wait:g} s")


class HzStats:
    """ros2cli's ``ROSTopicHz`` arithmetic over arrival times (ns): the intervals of the
    last ``window`` messages, reported once at least 1 s of messages has passed since the
    last report."""

    def __init__(self, window: int):
        self.window = int(window)
        self.intervals: deque[int] = deque(maxlen=self.window)
        self.last_ns: int | None = None
        self.last_report_ns = 0

    def add(self, t_ns: int) -> None:
        """One message arrived at ``t_ns``."""
        if self.last_ns is not None:
            self.intervals.append(t_ns - self.last_ns)
        self.last_ns = t_ns

    def report(self) -> tuple[float, float, float, float, int] | None:
        """``(rate Hz, min s, max s, std dev s, window)`` when a report is due, else None."""
        if not self.intervals or self.last_ns is None:
            return None
        if self.last_report_ns == 0:
            self.last_report_ns = self.last_ns
            return None
        if self.last_ns < self.last_report_ns + 1_000_000_000:
            return None
        self.last_report_ns = self.last_ns
        times = list(self.intervals)
        n = len(times)
        mean = sum(times) / n
        std = math.sqrt(sum((x - mean) ** 2 for x in times) / n)
        rate = 1e9 / mean if mean > 0 else 0.0
        return rate, min(times) * 1e-9, max(times) * 1e-9, std * 1e-9, n

    @staticmethod
    def line(report: tuple[float, float, float, float, int]) -> str:
        """The two lines ``ros2 topic hz`` prints for a report."""
        rate, lo, hi, std, n = report
        return (
            f"average rate: {rate:.3f}\n"
            f"\tmin: {lo:.3f}s max: {hi:.3f}s std dev: {std:.5f}s window: {n}"
        )


def topic_hz(
    s: GraphSession, name: str, *, window: int = 10000, duration_s: float | None = None
) -> HzStats:
    """Print the rate of a topic every second, as ``ros2 topic hz``; returns the stats."""
    from rclpy.qos import qos_profile_sensor_data

    name, type_name = s.topic(name)
    if window < 1:
        raise InputError(f"--window must be >= 1, got {window}")
    stats = HzStats(window)

    def on_message(_: Any) -> None:
        stats.add(time.monotonic_ns())
        report = stats.report()
        if report is not None:
            print(HzStats.line(report), flush=True)

    # raw: the rate needs no decoding
    sub = s.node.create_subscription(
        _message_class(type_name), name, on_message, qos_profile_sensor_data, raw=True
    )
    try:
        until = None if duration_s is None else time.monotonic() + duration_s
        _stream(s, name, lambda: False, until)
    finally:
        s.node.destroy_subscription(sub)
    return stats
