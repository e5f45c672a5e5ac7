"""The Foxglove side of the bridge: a ``foxglove-sdk`` WebSocket server and its channels.

:class:`FoxgloveBridge` knows nothing of the ROS graph. It is fed ``(topic, CDR bytes)``
by the live bridge node (:mod:`fishtail_twin.ros.foxglove.node`, raw subscriptions) or
by the replayer (``replay --foxglove``), and serves, on one ``foxglove.Context``:

* one channel per ROS topic, same name, schema ``pkg/msg/Type`` in ``ros2msg`` encoding
  with the full definition the recorder writes (:func:`msgdefs.message_definition`), and
  the CDR bytes unchanged as ``cdr`` messages: Foxglove decodes them as it decodes
  ``foxglove_bridge`` or a rosbag2 MCAP;
* :data:`SCENE_TOPIC` (``foxglove.SceneUpdate``) and :data:`TRANSFORMS_TOPIC`
  (``foxglove.FrameTransforms``, the URDF's frames), built from the markers and the joint
  states (:mod:`fishtail_twin.ros.foxglove.scene`). They exist only in this live stream; a
  recording stays pure ``cdr``/``ros2msg``.

Log times are sim time, as in the recorder: a stamped message's own stamp, else the
latest stamp seen; the server's clock (``Time`` capability) follows it, broadcast each
time sim time advances (at most every ``time_period_s`` of wall time). A viewer that
computes topic rates against that clock (Lichtblick's "topics above 60 Hz" check counts
messages since it connected over the clock's span since its first time message) needs
the clock ahead of the data: the live node feeds :meth:`FoxgloveBridge.clock` first.

**Never slow the twin.** Nothing here blocks: ``Channel.log`` only queues for each
client, and the SDK drops the oldest queued messages of a client that reads too slowly
(``message_backlog_size`` per client; the SDK does not report how many, only a throttled
"outbox for client ... full" log line, which :class:`BridgeStats` counts). The scene is
built on a worker thread from the latest markers only: markers that arrive while it is
busy replace the waiting ones and are counted as dropped scene frames. Channels without a
subscribed client cost nothing but a check (``has_sinks``); the node also subscribes to a
ROS topic only while a client wants it (``on_demand``).
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import foxglove
from foxglove.channels import FrameTransformsChannel, SceneUpdateChannel
from foxglove.websocket import Capability, ChannelView, Client, ServerListener

from fishtail_twin.errors import InputError
from fishtail_twin.ros.bag import msgdefs
from fishtail_twin.ros.foxglove import scene
from fishtail_twin.ros.recorder import stamp_ns

__all__ = ["SCENE_TOPIC", "TRANSFORMS_TOPIC", "BridgeStats", "FoxgloveBridge"]

#: Foxglove-only channels (no ROS topic of these names exists).
SCENE_TOPIC = "/fishtail/foxglove/scene"
TRANSFORMS_TOPIC = "/fishtail/foxglove/transforms"

_log = logging.getLogger(__name__)


@dataclass
class BridgeStats:
    """What the bridge did (read at any time; summarized by :meth:`line`).

    Attributes:
        forwarded: messages logged per ROS topic while a client was subscribed.
        received: messages fed in per ROS topic.
        scene_frames: SceneUpdates sent.  scene_dropped: markers replaced before the
            scene worker took them (the worker was busy).
        transforms: FrameTransforms sent.
        clients: clients subscribed to some channel now.  clients_seen: clients that ever
            subscribed.
        outbox_full: the SDK's "outbox for client ... full" notices (a slow client lost
            its oldest queued messages; throttled by the SDK to one per 30 s).
        errors: messages that could not be turned into a scene (bad payload).
    """

    forwarded: dict[str, int] = field(default_factory=dict)
    received: dict[str, int] = field(default_factory=dict)
    scene_frames: int = 0
    scene_dropped: int = 0
    transforms: int = 0
    clients: int = 0
    clients_seen: int = 0
    outbox_full: int = 0
    errors: int = 0

    def line(self) -> str:
        """One-line summary for the log."""
        return (
            f"forwarded {sum(self.forwarded.values())} of {sum(self.received.values())} "
            f"messages, {self.scene_frames} scene frames ({self.scene_dropped} dropped), "
            f"{self.transforms} transforms, {self.clients_seen} client(s) seen, "
            f"{self.outbox_full} slow-client notice(s), {self.errors} error(s)"
        )


class _OutboxCounter(logging.Handler):
    """Counts the SDK's slow-client notices (its Rust log is bridged to ``logging``)."""

    def __init__(self, stats: BridgeStats):
        super().__init__(logging.INFO)
        self.stats = stats

    def emit(self, record: logging.LogRecord) -> None:
        if "outbox for client" in record.getMessage():
            self.stats.outbox_full += 1


class _Listener(ServerListener):
    def __init__(self, bridge: FoxgloveBridge):
        self.bridge = bridge

    def on_subscribe(self, client: Client, channel: ChannelView) -> None:
        self.bridge._subscribed(client.id, channel.topic, True)

    def on_unsubscribe(self, client: Client, channel: ChannelView) -> None:
        self.bridge._subscribed(client.id, channel.topic, False)


class FoxgloveBridge:
    """A Foxglove WebSocket server for ROS topics; use as a context manager (``close``).

    Args:
        topics: ROS topic name -> ``pkg/msg/Type`` of every channel to offer.
        markers_topic: the topic the scene comes from (None: no scene channel).
        joints_topic, robot: the joint states and the robot (link lengths) the transforms
            come from (None: no transforms from joints).
        odom_topic: the free fish's odometry (``world -> fish_body``).
        host, port: where to listen (port 0: any free port, see :attr:`port`).
        message_backlog_size: per-client queue of the server, messages.
        time_period_s: minimum wall time between two sim-time broadcasts.
        on_demand: called (from a server thread) with the set of ROS topics that some
            client needs, each time that set changes.
        name: the server name clients show.

    Raises:
        InputError: the port cannot be bound, or a type's definition is not installed.
    """

    def __init__(
        self,
        topics: Mapping[str, str],
        *,
        markers_topic: str | None = None,
        joints_topic: str | None = None,
        robot: Any = None,
        odom_topic: str | None = None,
        host: str = "127.0.0.1",
        port: int = 8765,
        message_backlog_size: int = 1024,
        time_period_s: float = 0.05,
        on_demand: Callable[[set[str]], None] | None = None,
        name: str = "fishtail_twin",
    ):
        self.stats = BridgeStats()
        self.types = dict(topics)
        self.markers_topic = markers_topic if markers_topic in self.types else None
        self.joints_topic = joints_topic if joints_topic in self.types and robot else None
        self.robot = robot
        self.odom_topic = odom_topic if odom_topic in self.types else None
        self.on_demand = on_demand
        self.time_period_s = time_period_s
        self._stamped = {t: msgdefs.has_leading_stamp(ty) for t, ty in self.types.items()}
        self._sim_ns = 0
        self._time_sent_ns = -1
        self._last_time_sent = 0.0
        self._lock = threading.Lock()
        self._subscribers: dict[str, set[int]] = {}
        self._clients: set[int] = set()
        self.context = foxglove.Context()
        self.channels = {
            t: foxglove.Channel(
                t,
                schema=foxglove.Schema(
                    name=ty, encoding="ros2msg", data=msgdefs.message_definition(ty).encode()
                ),
                message_encoding="cdr",
                context=self.context,
            )
            for t, ty in self.types.items()
        }
        self.scene_channel = (
            SceneUpdateChannel(SCENE_TOPIC, context=self.context) if self.markers_topic else None
        )
        self.transforms_channel = (
            FrameTransformsChannel(TRANSFORMS_TOPIC, context=self.context)
            if self.joints_topic or self.odom_topic
            else None
        )
        self._scene = _SceneWorker(self)
        self._counter = _OutboxCounter(self.stats)
        # The SDK's Rust log reaches Python's logging only once enabled (first call wins),
        # and its INFO records (clients coming and going, slow-client notices) only pass
        # a logger at INFO or below.
        foxglove.set_log_level("INFO")
        sdk_log = logging.getLogger("foxglove")
        if sdk_log.getEffectiveLevel() > logging.INFO:
            sdk_log.setLevel(logging.INFO)
        sdk_log.addHandler(self._counter)
        try:
            self.server = foxglove.start_server(
                name=name,
                host=host,
                port=port,
                capabilities=[Capability.Time],
                server_listener=_Listener(self),
                context=self.context,
                message_backlog_size=message_backlog_size,
            )
        except Exception as exc:  # the SDK raises RuntimeError with the OS error text
            self._scene.stop()
            logging.getLogger("foxglove").removeHandler(self._counter)
            raise InputError(f"cannot serve Foxglove on {host}:{port}: {exc}") from None
        self.host = host
        self._scene.start()

    # ------------------------------------------------------------------ info
    @property
    def port(self) -> int:
        """The TCP port the server listens on."""
        return int(self.server.port)

    @property
    def url(self) -> str:
        """``ws://host:port``, the data source to open in Foxglove."""
        return f"ws://{self.host}:{self.port}"

    def app_url(self) -> str:
        """The Foxglove web app URL that opens :attr:`url`."""
        return self.server.app_url() or ""

    def demand(self) -> set[str]:
        """The ROS topics some client needs now (raw channels, or the scene's sources)."""
        with self._lock:
            wanted = {t for t, ids in self._subscribers.items() if ids}
        out = {t for t in wanted if t in self.types}
        if SCENE_TOPIC in wanted and self.markers_topic:
            out.add(self.markers_topic)
        if TRANSFORMS_TOPIC in wanted and self.joints_topic:
            out.add(self.joints_topic)
        return out

    # ------------------------------------------------------------------ listener
    def _subscribed(self, client_id: int, topic: str, on: bool) -> None:
        with self._lock:
            ids = self._subscribers.setdefault(topic, set())
            (ids.add if on else ids.discard)(client_id)
            if on and client_id not in self._clients:
                self._clients.add(client_id)
                self.stats.clients_seen += 1
            self.stats.clients = len(set().union(*self._subscribers.values()))
        if on and topic in (SCENE_TOPIC, TRANSFORMS_TOPIC):
            self._scene.resend()  # a late subscriber still sees the fish
        if self.on_demand is not None:
            self.on_demand(self.demand())

    # ------------------------------------------------------------------ data
    def forward(self, topic: str, data: bytes) -> None:
        """Log one ROS message (CDR bytes) on its channel and feed the scene. Never raises
        for a bad payload (a scene that cannot be built from it counts in
        ``stats.errors``); unknown topics and calls after :meth:`close` are ignored."""
        channel = self.channels.get(topic)
        if channel is None or "server" not in self.__dict__:  # unknown topic, or closed
            return
        st = self.stats
        st.received[topic] = st.received.get(topic, 0) + 1
        log_time = self._sim_ns  # unstamped (a MarkerArray): the latest stamp seen
        if self._stamped[topic] and len(data) >= 12:
            log_time = stamp_ns(data)  # its own stamp, as the recorder files it
            self._sim_ns = max(self._sim_ns, log_time)
        if channel.has_sinks():
            channel.log(data, log_time=log_time)
            st.forwarded[topic] = st.forwarded.get(topic, 0) + 1
        scene_ch, tf_ch = self.scene_channel, self.transforms_channel  # None: no such topic
        if topic == self.markers_topic and scene_ch is not None and scene_ch.has_sinks():
            self._scene.put("scene", data, log_time)
        elif topic == self.joints_topic and tf_ch is not None and tf_ch.has_sinks():
            self._scene.put("transforms", data, log_time)
        elif topic == self.odom_topic and tf_ch is not None and tf_ch.has_sinks():
            self._scene.put("odom", data, log_time)  # world -> fish_body (free swimming)
        self._broadcast_time()

    def clock(self, sim_ns: int) -> None:
        """Sim time from the twin's clock: broadcast it (when it advanced) before any data
        of that time is forwarded."""
        if "server" in self.__dict__ and sim_ns > self._sim_ns:
            self._sim_ns = sim_ns
            self._broadcast_time()

    def _broadcast_time(self) -> None:
        if self._sim_ns <= self._time_sent_ns:
            return
        now = time.monotonic()
        if now - self._last_time_sent >= self.time_period_s:
            self._last_time_sent = now
            self._time_sent_ns = self._sim_ns
            self.server.broadcast_time(self._sim_ns)

    def restart(self) -> None:
        """Tell the clients to reset (sim time went back: a new run, a replay loop)."""
        self._sim_ns = 0
        self._time_sent_ns = -1
        self.server.clear_session()

    def close(self) -> None:
        """Stop the scene worker and the server; idempotent."""
        self._scene.stop()
        logging.getLogger("foxglove").removeHandler(self._counter)
        server = self.__dict__.pop("server", None)  # closed: no server attribute
        if server is not None:
            server.stop()

    def __enter__(self) -> FoxgloveBridge:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


class _SceneWorker:
    """Builds the SceneUpdate / FrameTransforms off the caller's thread, latest input only."""

    def __init__(self, bridge: FoxgloveBridge):
        self.bridge = bridge
        self._cond = threading.Condition()
        self._pending: dict[str, tuple[bytes, int]] = {}
        self._last: dict[str, tuple[Any, int]] = {}
        self._resend = False
        self._stop = False
        self._thread = threading.Thread(target=self._run, name="foxglove-scene", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def stop(self) -> None:
        with self._cond:
            self._stop = True
            self._cond.notify()
        if self._thread.is_alive():
            self._thread.join(timeout=5.0)

    def put(self, kind: str, data: bytes, log_time: int) -> None:
        with self._cond:
            if kind == "scene" and kind in self._pending:
                self.bridge.stats.scene_dropped += 1
            self._pending[kind] = (data, log_time)
            self._cond.notify()

    def resend(self) -> None:
        with self._cond:
            self._resend = True
            self._cond.notify()

    def _run(self) -> None:
        while True:
            with self._cond:
                while not (self._pending or self._resend or self._stop):
                    self._cond.wait()
                if self._stop:
                    return
                pending, self._pending = self._pending, {}
                resend, self._resend = self._resend, False
            for kind, (data, log_time) in pending.items():
                try:
                    self._last[kind] = (self._build(kind, data), log_time)
                except Exception as exc:  # a payload that does not decode
                    self.bridge.stats.errors += 1
                    _log.warning("cannot build the %s from a message: %s", kind, exc)
                    continue
                self._send(kind)
            if resend:
                for kind in list(self._last):
                    if kind not in pending:
                        self._send(kind)

    def _build(self, kind: str, data: bytes) -> Any:
        from rclpy.serialization import deserialize_message

        if kind == "scene":
            from visualization_msgs.msg import MarkerArray

            update, skipped = scene.scene_update(deserialize_message(data, MarkerArray))
            if skipped:
                _log.warning("scene: skipped marker types %s (unsupported)", sorted(set(skipped)))
            return update
        if kind == "odom":
            from nav_msgs.msg import Odometry

            return scene.odometry_transforms(deserialize_message(data, Odometry))
        from sensor_msgs.msg import JointState

        from fishtail_twin.ros.description import frames

        robot = self.bridge.robot
        tree = frames.joint_state_transforms(robot, deserialize_message(data, JointState))
        stamp = tree[0].stamp_ns if tree else 0
        return scene.frame_transforms(tree + frames.static_transforms(robot, stamp))

    def _send(self, kind: str) -> None:
        msg, log_time = self._last[kind]
        st = self.bridge.stats
        if kind == "scene":
            scene_ch = self.bridge.scene_channel
            assert scene_ch is not None  # only markers (which make one) are put as "scene"
            scene_ch.log(msg, log_time=log_time)
            st.scene_frames += 1
        else:
            tf_ch = self.bridge.transforms_channel
            assert tf_ch is not None  # only joint states and odometry (which make one) are put
            tf_ch.log(msg, log_time=log_time)
            st.transforms += 1
