"""Replay a recording onto ROS topics, like ``ros2 bag play``: :class:`Player`, :func:`play`.

- Publishes the recorded CDR bytes unchanged (``publish(bytes)``) on the original topics
  (or ``--remap FROM:=TO``) with the original types, and a QoS every recorded offer was
  compatible with (:func:`fishtail_twin.ros.bag.qos.to_rclpy`).
- Keeps the recorded timing: message k is due at ``wall0 + (log_time_k - log_time_0) /
  rate``; the lateness of every publish against that schedule is measured and returned.
- ``clock=True`` publishes ``rosgraph_msgs/Clock`` with each new log time just before the
  messages of that time, so ``use_sim_time`` subscribers follow the recording (a recorded
  ``/clock`` topic is then not replayed, to avoid two clocks).
- Before the first message it waits until every publisher is matched (at most
  ``wait_for_subscribers_s``); after the last, until reliable messages are acknowledged
  (at most 2 s). It never blocks longer than these bounds.
- A damaged file is played up to its last readable chunk; :func:`play` then raises
  :class:`~fishtail_twin.ros.bag.errors.TruncatedBagError` (exit code 3) naming the byte
  where reading stopped. Missing and non-MCAP paths raise InputError (exit code 2)
  before anything is published.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterable, Mapping
from typing import Any, NotRequired, TypedDict

import numpy as np
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy

from fishtail_twin.errors import InputError
from fishtail_twin.ros.bag.qos import to_rclpy
from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.bag.stop import stop_on_signals
from fishtail_twin.ros.recorder import import_message_type
from fishtail_twin.ros.spin import rclpy_session

__all__ = ["Player", "PlayResult", "play", "parse_remaps"]


class PlayResult(TypedDict):
    """What a replay did (``replay --json``); lateness is publish time minus scheduled
    time, wall clock, ms (None if nothing was published)."""

    published: int
    topics: int
    loops: int
    wall_time_s: float
    clock_published: int
    recorded_clock_skipped: int
    lateness_median_ms: float | None
    lateness_p99_ms: float | None
    stopped: bool
    #: :func:`play`: every publisher had a subscriber before the first message.
    matched: NotRequired[bool]


CLOCK_TOPIC = "/clock"
ACK_TIMEOUT_S = 2.0
#: Writer history depth of the replay publishers: replay at -r > 1 can outpace a subscriber,
#: and a reliable keep-last writer drops what no longer fits before it is acknowledged.
REPLAY_DEPTH = 1000


def parse_remaps(items: Iterable[str]) -> dict[str, str]:
    """``["FROM:=TO", ...]`` -> ``{FROM: TO}``.

    Raises:
        InputError: an item without ``:=``.
    """
    out = {}
    for item in items:
        src, sep, dst = item.partition(":=")
        if not sep or not src or not dst:
            raise InputError(f"expected --remap FROM:=TO, got {item!r}")
        out[src if src.startswith("/") else "/" + src] = dst if dst.startswith("/") else "/" + dst
    return out


class Player(Node):
    """Publishers for a recording's topics; :meth:`play` does the timed replay.

    Args:
        path: bag directory or MCAP file.
        topics: replay only these (recorded names); None = all.
        remap: recorded name -> published name.
        clock: publish ``/clock`` from the log times.
    """

    def __init__(
        self,
        path: str,
        *,
        topics: Iterable[str] | None = None,
        remap: Mapping[str, str] | None = None,
        clock: bool = False,
        node_name: str = "player",
        namespace: str = "/fishtail",
    ):
        self.reader = BagReader(path)  # InputError before any node exists
        recorded = self.reader.topics()
        if topics is not None:
            wanted = {t if t.startswith("/") else "/" + t for t in topics}
            unknown = sorted(wanted - set(recorded))
            if unknown:
                raise InputError(f"not in the recording: {', '.join(unknown)}")
        else:
            wanted = set(recorded)
        if clock:
            wanted.discard(CLOCK_TOPIC)
        super().__init__(node_name, namespace=namespace)
        remap = dict(remap or {})
        self.topics = sorted(wanted)
        self.publishers_by_topic: dict[str, Any] = {}
        self.skipped: dict[str, str] = {}  # topic -> type not installed (tf2_msgs)
        for name in list(self.topics):
            info = recorded[name]
            try:
                msg_type = import_message_type(info.type)
            except InputError:
                if topics is not None:
                    raise  # asked for by name: say so
                self.skipped[name] = info.type
                self.topics.remove(name)
                continue
            self.publishers_by_topic[name] = self.create_publisher(
                msg_type, remap.get(name, name), to_rclpy(info.qos, min_depth=REPLAY_DEPTH)
            )
        self.clock_pub = None
        if clock:
            from rosgraph_msgs.msg import Clock

            self._clock_type = Clock
            self.clock_pub = self.create_publisher(
                Clock, CLOCK_TOPIC, QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
            )

    def _all_publishers(self) -> list[Any]:
        pubs = list(self.publishers_by_topic.values())
        return pubs + ([self.clock_pub] if self.clock_pub is not None else [])

    def unmatched(self) -> list[str]:
        """Topics (as published) that have no subscriber yet."""
        return [p.topic_name for p in self._all_publishers() if p.get_subscription_count() == 0]

    def wait_for_subscribers(self, timeout_s: float, stop: threading.Event) -> bool:
        """Wait until every publisher has a subscriber, at most ``timeout_s``."""
        deadline = time.monotonic() + timeout_s
        while not stop.is_set():
            if all(p.get_subscription_count() > 0 for p in self._all_publishers()):
                return True
            if time.monotonic() >= deadline:
                return False
            time.sleep(0.01)
        return False

    def _publish_clock(self, t_ns: int) -> None:
        msg = self._clock_type()
        msg.clock.sec, msg.clock.nanosec = divmod(int(t_ns), 1_000_000_000)
        if self.clock_pub is not None:
            self.clock_pub.publish(msg)

    def play(
        self,
        *,
        rate: float = 1.0,
        loop: bool = False,
        start_offset_s: float = 0.0,
        stop: threading.Event | None = None,
        on_message: Callable[[Any], None] | None = None,
        progress: Any = None,
    ) -> PlayResult:
        """Replay once (or until stopped, with ``loop``); returns counts and lateness.

        ``on_message(m)`` is called with each bag message just after it is published
        (``replay --foxglove`` feeds the Foxglove bridge with it); ``progress(n)`` with
        each message published (a progress bar's update).

        Returns:
            ``{"published", "topics", "loops", "wall_time_s", "clock_published",
            "recorded_clock_skipped", "lateness_median_ms", "lateness_p99_ms",
            "stopped"}``; lateness is publish time minus scheduled time, wall clock.
            With ``clock``, ``clock_published`` ticks are generated from the log times and
            the recording's own ``/clock`` messages (``recorded_clock_skipped`` per pass)
            are not replayed, so ``published`` counts that many fewer messages.
        """
        if rate <= 0:
            raise InputError(f"expected a rate > 0, got {rate}")
        if start_offset_s < 0:
            raise InputError(f"expected a start offset >= 0 s, got {start_offset_s}")
        stop = stop or threading.Event()
        published, loops, ticks = 0, 0, 0
        t_start = time.perf_counter()
        lateness: list[int] = []
        offset_ns = int(round(start_offset_s * 1e9))
        while not stop.is_set():
            base = first = None
            wall0 = 0
            last_clock = -1
            for m in self.reader.messages(self.topics if self.topics else []):
                if base is None:
                    base = m.log_time_ns
                if m.log_time_ns < base + offset_ns:
                    continue
                if first is None:
                    first, wall0 = m.log_time_ns, time.perf_counter_ns()
                due = wall0 + int((m.log_time_ns - first) / rate)
                while True:
                    wait = due - time.perf_counter_ns()
                    if wait <= 0 or stop.is_set():
                        break
                    time.sleep(min(wait * 1e-9, 0.05))
                if stop.is_set():
                    break
                if self.clock_pub is not None and m.log_time_ns > last_clock:
                    self._publish_clock(m.log_time_ns)
                    last_clock = m.log_time_ns
                    ticks += 1
                self.publishers_by_topic[m.topic].publish(m.data)
                if on_message is not None:
                    on_message(m)
                lateness.append(time.perf_counter_ns() - due)
                published += 1
                if progress is not None:
                    progress(1)
            loops += 1
            if not loop or self.reader.damage or published == 0:
                break
        self._wait_acked()
        lat = np.asarray(lateness, dtype=float) * 1e-6
        recorded = self.reader.topics()
        skipped = recorded[CLOCK_TOPIC].count if self.clock_pub and CLOCK_TOPIC in recorded else 0
        return PlayResult(
            published=published,
            topics=len(self.topics),
            loops=loops,
            wall_time_s=time.perf_counter() - t_start,
            clock_published=ticks,
            recorded_clock_skipped=skipped,
            lateness_median_ms=float(np.median(lat)) if lat.size else None,
            lateness_p99_ms=float(np.percentile(lat, 99)) if lat.size else None,
            stopped=stop.is_set(),
        )

    def _wait_acked(self) -> None:
        deadline = time.monotonic() + ACK_TIMEOUT_S
        for pub in self._all_publishers():
            left = deadline - time.monotonic()
            if left <= 0:
                break
            if pub.qos_profile.reliability == ReliabilityPolicy.RELIABLE:
                pub.wait_for_all_acked(Duration(nanoseconds=int(left * 1e9)))


def play(
    path: str,
    *,
    rate: float = 1.0,
    loop: bool = False,
    clock: bool = False,
    topics: Iterable[str] | None = None,
    start_offset_s: float = 0.0,
    remap: Mapping[str, str] | None = None,
    wait_for_subscribers_s: float = 2.0,
    stop: threading.Event | None = None,
    on_message: Callable[[Any], None] | None = None,
    echo: Any = None,
    progress: Any = None,
) -> PlayResult:
    """Replay ``path`` until its end (or SIGINT/SIGTERM/``stop``); the Python API.

    ``echo(text)`` is told what the player waits for (e.g. ``print`` to stderr);
    ``progress(n)`` is called with each message published.

    Returns:
        :meth:`Player.play`'s result plus ``"matched"`` (all publishers had a subscriber
        before the first message).

    Raises:
        InputError: missing or non-MCAP path, unknown topic, bad option.
        TruncatedBagError: the recording is damaged; everything readable was played.
    """
    if not rate > 0:
        raise InputError(f"expected a rate > 0, got {rate}")
    if not start_offset_s >= 0:
        raise InputError(f"expected a start offset >= 0 s, got {start_offset_s}")
    node = None
    with rclpy_session():
        try:
            with stop_on_signals(stop) as event:
                node = Player(path, topics=topics, remap=remap, clock=clock)
                if node.skipped and echo is not None:
                    echo(
                        "not republished (their message packages are not installed here; "
                        "a full ROS install plays them): "
                        + ", ".join(f"{k} [{v}]" for k, v in sorted(node.skipped.items()))
                    )
                waiting = node.unmatched()
                if waiting and echo is not None and wait_for_subscribers_s > 0:
                    echo(
                        f"waiting up to {wait_for_subscribers_s:g} s for subscribers on "
                        f"{len(waiting)} of {len(node.topics) + bool(clock)} topics "
                        "(--wait-for-subscribers)"
                    )
                matched = node.wait_for_subscribers(wait_for_subscribers_s, event)
                if not matched and echo is not None and not event.is_set():
                    echo(f"no subscriber on {len(node.unmatched())} topics; replaying anyway")
                result = node.play(
                    rate=rate,
                    loop=loop,
                    start_offset_s=start_offset_s,
                    stop=event,
                    on_message=on_message,
                    progress=progress,
                )
            result["matched"] = matched
            node.reader.raise_if_damaged(f"played {result['published']} messages")
            return result
        finally:
            if node is not None:
                node.destroy_node()
