"""MCAP recorder node (rosbag2-compatible bags without rosbag2): :class:`Recorder`.

Run it as ``fishtail-twin node recorder --ros-args -p output:=PATH [-p all:=true]
[-p topics:="['/fishtail/joint_states']"] [--params-file msgs_config/recorder.yaml]``, as
``fishtail-twin record -o PATH ...``, or from Python with :func:`record`.

- Subscriptions are raw (``raw=True``): the recorder stores the exact wire bytes and never
  deserializes and re-serializes (``serialize_message`` can append uninitialised bytes
  after empty float64 arrays, docs/toolchain.md §6).
- Topics are found by name, or with ``all`` every topic under the twin's namespace
  (``topics.yaml`` ``namespace``) plus the sim clock topic. The graph is scanned every
  ``discovery_period_s`` (steady clock), so topics that appear later are picked up. A
  topic is added once a publisher is seen, with the publishers' offered QoS recorded in
  the channel metadata; the subscription is reliable / transient-local only if every
  offer is.
- Output: see :mod:`fishtail_twin.ros.bag.writer`. Every bag also holds the tail's URDF
  (``/robot_description``), and ``/tf`` / ``/tf_static`` derived from the joint states
  (:mod:`fishtail_twin.ros.description.bag_frames`).

**Which time is the log time.** With ``time_source: sim`` (the default) a message's
``log_time`` is its own stamp: the ``header.stamp`` of stamped types, or the ``clock``
field of ``rosgraph_msgs/Clock``; a message without a stamp (e.g. a MarkerArray) gets the
latest stamp seen. In lockstep mode these stamps are sim time, which the dynamics node
alone advances, so (1) a message is filed at the physics instant it describes, not at
whenever the OS scheduled its delivery; (2) two runs of the same config give the same
log times, as the payloads are bit-identical; (3) replay at ``-r 1`` reproduces the
sim-time rates, and ``replay --clock`` republishes exactly the ``/clock`` the twin ran
on; (4) plots against log time are plots against physics time. The wall-clock time at
which the DDS sample was written is kept as ``publish_time`` (the source timestamp).
``time_source: receive`` uses the wall-clock receive time instead, as ``ros2 bag
record`` does.

**Stopping.** SIGINT/SIGTERM (or ``--duration``) set a flag
(:mod:`fishtail_twin.ros.bag.stop`); the loop then takes what DDS has already delivered
(at most :data:`DRAIN_MAX_S` of draining, so it stops within about half a second even
while a twin keeps publishing; a second signal skips the drain), finishes the file (index,
summary, ``metadata.yaml``) and exits 0. After SIGKILL, every chunk written so far is on disk;
``fishtail-twin bag recover`` copies it into a new, indexed bag. A failed write (disk
full) stops the recorder with a one-line error and exit code 1.
"""

from __future__ import annotations

import importlib
import struct
import sys
import threading
import time
from collections.abc import Sequence
from typing import Any, TypedDict

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions

from fishtail_twin.config import RecorderConfig, TopicsConfig, TwinConfig, load_config
from fishtail_twin.errors import ConfigError, FishtailError, InputError
from fishtail_twin.ros.bag import msgdefs
from fishtail_twin.ros.bag.errors import BagWriteError
from fishtail_twin.ros.bag.qos import from_rclpy, to_rclpy
from fishtail_twin.ros.bag.stop import stop_on_signals
from fishtail_twin.ros.bag.writer import BagWriter
from fishtail_twin.ros.description.bag_frames import BagFrames
from fishtail_twin.ros.params import ConfigParameters
from fishtail_twin.ros.spin import make_executor, rclpy_session

__all__ = [
    "Recorder",
    "RecordResult",
    "record",
    "spin_recorder",
    "main",
    "stamp_ns",
    "import_message_type",
]


class RecordResult(TypedDict):
    """What :func:`record` wrote (``record --json``)."""

    path: str
    messages: int
    topics: list[str]
    files: list[str]


def stamp_ns(data: bytes) -> int:
    """The leading ``builtin_interfaces/Time`` of a CDR payload, ns (negative -> 0)."""
    fmt = "<iI" if data[1] & 1 else ">iI"  # encapsulation byte 1: 1 = little endian
    sec, nanosec = struct.unpack_from(fmt, data, 4)
    return max(0, sec * 1_000_000_000 + nanosec)


def import_message_type(type_name: str) -> Any:
    """The rclpy message class of ``pkg/msg/Type``.

    Raises:
        InputError: the package or type is not installed.
    """
    pkg, name = msgdefs.split_type(type_name)
    try:
        return getattr(importlib.import_module(f"{pkg}.msg"), name)
    except (ImportError, AttributeError):
        raise InputError(f"message type {type_name!r} is not installed") from None


def _absolute(name: str) -> str:
    return name if name.startswith("/") else "/" + name


class Recorder(Node):
    """Record topics into a rosbag2-style MCAP bag.

    Parameters (ROS): ``output`` (bag directory), ``topics`` (names), ``all`` (every twin
    topic), ``config_dir`` (params files; default the repository's ``msgs_config/``) and
    every field of :class:`~fishtail_twin.config.RecorderConfig` (defaults from
    ``recorder.yaml``). Keyword arguments set the same parameters from Python.

    Raises:
        ConfigError / InputError: bad parameters or output path (before anything runs).
        BagWriteError: too little disk space.
    """

    def __init__(self, *, node_name: str = "recorder", namespace: str = "/fishtail", **params):
        overrides = [
            Parameter(k, value=list(v) if isinstance(v, (list, tuple)) else v)
            for k, v in params.items()
            if v is not None and v != [] and v != ()  # an empty list has no ROS type
        ]
        super().__init__(node_name, namespace=namespace, parameter_overrides=overrides)
        self.declare_parameter("output", "")
        self.declare_parameter("topics", Parameter.Type.STRING_ARRAY)
        self.declare_parameter("all", False)
        self.declare_parameter("config_dir", "")
        twin = load_config(self.get_parameter("config_dir").value or None)
        self.topics_config: TopicsConfig = twin.topics
        try:
            self.config = ConfigParameters(self, RecorderConfig, defaults=twin.recorder).config
        except ConfigError as exc:
            raise exc.in_file(f"parameters of {self.get_fully_qualified_name()}") from None
        output = self.get_parameter("output").value
        if not output:
            raise InputError("no output path: set the 'output' parameter (-p output:=PATH)")
        try:
            names = self.get_parameter("topics").value or []
        except rclpy.exceptions.ParameterUninitializedException:
            names = []
        self.all_topics = bool(self.get_parameter("all").value)
        self.topic_names = {_absolute(n) for n in names if n}
        if not self.all_topics and not self.topic_names:
            raise InputError("nothing to record: give topic names or all:=true (-a)")
        cfg = self.config
        self.writer = BagWriter(
            output,
            chunk_size=cfg.chunk_size_bytes,
            compression=cfg.compression,
            max_bag_size=cfg.max_bag_size_bytes,
            max_bag_duration_s=cfg.max_bag_duration_s,
        )
        # /robot_description (always), /tf and /tf_static (from the joint states)
        self.frames = BagFrames(self.writer, twin, self.get_logger().warning)
        self.received = 0
        self._sim_now = 0
        self._subs: dict[str, Any] = {}
        self._skipped: set[str] = set()
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(cfg.discovery_period_s, self.discover, clock=self._steady)
        self.discover()
        what = "all twin topics" if self.all_topics else ", ".join(sorted(self.topic_names))
        self.get_logger().info(f"recording {what} to {output} (log time: {cfg.time_source})")

    def wanted(self, name: str) -> bool:
        """Whether topic ``name`` is to be recorded (the URDF always is)."""
        if name == self.frames.description_topic:
            return True
        if self.all_topics:
            ns = self.topics_config.namespace.rstrip("/") + "/"
            return name.startswith(ns) or name == self.topics_config.clock.name
        return name in self.topic_names

    def discover(self) -> None:
        """Subscribe to every wanted topic that has a publisher and no subscription yet."""
        for name, types in self.get_topic_names_and_types():
            if name in self._subs or name in self._skipped or not self.wanted(name):
                continue
            pubs = self.get_publishers_info_by_topic(name)
            if not pubs:
                continue  # offered QoS unknown until a publisher exists
            type_name = types[0]
            try:
                msg_type = import_message_type(type_name)
                offers = [from_rclpy(p.qos_profile) for p in pubs]
                self.writer.add_topic(name, type_name, offers)
            except InputError as exc:
                self.get_logger().warning(f"not recording {name}: {exc}")
                self._skipped.add(name)
                continue
            qos = to_rclpy(offers, depth=self.config.queue_depth)
            stamped = msgdefs.has_leading_stamp(type_name)
            self._subs[name] = self.create_subscription(
                msg_type, name, self._callback(name, stamped), qos, raw=True
            )
            self.get_logger().info(f"recording {name} [{type_name}]")

    def _callback(self, topic: str, stamped: bool):
        write = self.writer.write
        sim = self.config.time_source == "sim"
        frames = self.frames if topic in self.frames.sources else None

        def on_message(data: bytes, info: dict) -> None:
            wall = time.time_ns()
            if sim:
                if stamped:
                    self._sim_now = max(self._sim_now, stamp_ns(data))
                    log_time = stamp_ns(data)
                else:
                    log_time = self._sim_now
            else:
                log_time = wall
            publish_time = info.get("source_timestamp") or wall
            write(topic, data, log_time, publish_time, info.get("publication_sequence_number") or 0)
            if frames is not None:
                frames.on_message(topic, data, log_time, publish_time)
            self.received += 1

        return on_message

    def close(self) -> None:
        """Finish the bag (index, summary, metadata.yaml)."""
        try:
            wrote = self.frames.close()
        except BagWriteError:  # the bag is broken already; writer.close() says how
            wrote = False
        if wrote:
            self.get_logger().info(
                f"no {self.frames.description_topic} on the graph: wrote the config's URDF"
            )
        self.writer.close()
        self.get_logger().info(
            f"recorded {self.writer.message_count} messages on {len(self.writer.topics)} "
            f"topics to {self.writer.path}"
        )


#: Longest drain after a stop, s: the recorder stops within about this (plus closing the
#: file) even while messages keep arriving (a twin that is still running).
DRAIN_MAX_S = 0.5


def spin_recorder(
    node: Recorder,
    stop: threading.Event,
    duration_s: float | None = None,
    drain_quiet_s: float = 0.1,
    drain_max_s: float = DRAIN_MAX_S,
) -> None:
    """Spin ``node`` until ``stop`` is set (or ``duration_s`` of wall time), then drain.

    Draining takes what DDS has already delivered: it spins until no message has arrived
    for ``drain_quiet_s``, but never longer than ``drain_max_s`` (messages that keep
    arriving after the stop are not waited for), and not at all once ``stop`` is set a
    second time (a second Ctrl-C).
    """
    executor = make_executor(node.context, message_info=True)  # its callbacks take it
    executor.add_node(node)
    deadline = None if duration_s is None else time.monotonic() + duration_s
    try:
        while not stop.is_set() and node.context.ok():
            if deadline is not None and time.monotonic() >= deadline:
                break
            executor.spin_once(timeout_sec=0.05)
        stops = getattr(stop, "count", 1)
        if node.context.ok():
            t0 = time.monotonic()
            quiet_since, seen = t0, node.received
            while time.monotonic() - quiet_since < drain_quiet_s:
                if time.monotonic() - t0 >= drain_max_s or getattr(stop, "count", 1) > stops:
                    break
                executor.spin_once(timeout_sec=drain_quiet_s / 4)
                if node.received != seen:
                    quiet_since, seen = time.monotonic(), node.received
    finally:
        executor.remove_node(node)
        executor.shutdown(timeout_sec=0)


def record(
    output: str,
    topics: Sequence[str] = (),
    *,
    all_topics: bool = False,
    duration_s: float | None = None,
    config_dir: str | None = None,
    stop: threading.Event | None = None,
    node_name: str = "recorder",
    **options: Any,
) -> RecordResult:
    """Record until SIGINT/SIGTERM (or ``stop``, or ``duration_s``); the Python API.

    Args:
        output: bag directory to create.
        topics: topic names; or ``all_topics`` for every twin topic.
        duration_s: wall-clock limit, s (None = until stopped).
        config_dir: params-file directory.
        stop: an event that ends the recording when set.
        node_name: name of the recorder node (namespace ``/fishtail``).
        **options: RecorderConfig fields (``chunk_size_bytes``, ``compression``, ...).

    Returns:
        the bag path, message count, topic names and MCAP files written.
    """
    params = dict(output=str(output), topics=list(topics), all=all_topics, **options)
    if config_dir:
        params["config_dir"] = str(config_dir)
    node = None
    with rclpy_session():
        try:
            with stop_on_signals(stop) as event:
                node = Recorder(node_name=node_name, **params)
                try:
                    spin_recorder(node, event, duration_s)
                finally:
                    node.close()
            return RecordResult(
                path=str(node.writer.path),
                messages=node.writer.message_count,
                topics=node.writer.topics,
                files=[str(f) for f in node.writer.files],
            )
        finally:
            if node is not None:
                node.destroy_node()


def main(args: list[str] | None = None, cfg: TwinConfig | None = None) -> int:
    """Entry point of ``fishtail-twin node recorder [-o PATH] [-a] [--ros-args ...]``.

    Args:
        args: ROS arguments (``fishtail-twin node recorder`` turns its ``-o``/``-a``/
            ``--topics`` options into the ``output``/``all``/``topics`` parameters).
        cfg: the :class:`~fishtail_twin.config.TwinConfig` the caller loaded, if any (its
            directory becomes ``config_dir``).

    Returns:
        The exit code: 0, 1 (write failed), 2 (bad parameters or output path).
    """
    from fishtail_twin.ros.spin import init_rclpy

    params = {"config_dir": str(cfg.directory)} if cfg is not None and cfg.directory else {}
    try:
        init_rclpy(args, signal_handler_options=SignalHandlerOptions.NO)
    except FishtailError as exc:
        print(f"fishtail-twin node recorder: error: {exc}", file=sys.stderr)
        return exc.exit_code
    node = None
    try:
        with stop_on_signals() as stop:
            node = Recorder(**params)
            try:
                spin_recorder(node, stop)
            finally:
                node.close()
        return 0
    except (KeyboardInterrupt, ExternalShutdownException):
        return 0
    except FishtailError as exc:
        print(f"fishtail-twin node recorder: error: {exc}", file=sys.stderr)
        return exc.exit_code
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
