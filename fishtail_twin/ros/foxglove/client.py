"""A minimal Foxglove WebSocket protocol client (Python ``websockets``), for the tests and
the ``foxglove`` benchmark: it checks a bridge without the Foxglove app. It needs the
``test`` extra (``websockets``; ``protobuf`` for :func:`protobuf_decoder`).

Protocol (Foxglove WebSocket protocol, ``foxglove.sdk.v1`` subprotocol): the server sends
JSON text frames ``serverInfo`` and ``advertise`` (``channels``: id, topic, encoding,
schemaName, schema, schemaEncoding); the client sends ``{"op": "subscribe",
"subscriptions": [{"id", "channelId"}]}``; data arrive as binary frames, opcode 0x01 =
MessageData: u8 opcode, u32 subscription id, u64 log time (ns), payload (little endian);
opcode 0x02 = Time: u8 opcode, u64 time. Protobuf schemas (Foxglove's own) are
base64-encoded ``FileDescriptorSet`` s; :func:`protobuf_decoder` builds a decoder from one.
"""

from __future__ import annotations

import base64
import json
import struct
import threading
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, cast

if TYPE_CHECKING:
    from websockets.typing import Subprotocol

SUBPROTOCOLS = cast("list[Subprotocol]", ["foxglove.sdk.v1", "foxglove.websocket.v1"])


__all__ = ["SUBPROTOCOLS", "Received", "FoxgloveClient", "protobuf_decoder", "decoder_from_schema"]


@dataclass
class Received:
    """What the client got: ``serverInfo``, the advertised channels by topic, and per
    subscribed topic the (log time ns, payload) of each message, in arrival order."""

    server_info: dict = field(default_factory=dict)
    channels: dict[str, dict] = field(default_factory=dict)  # topic -> channel
    messages: dict[str, list[tuple[int, bytes]]] = field(default_factory=dict)
    times: list[int] = field(default_factory=list)
    other: list[Any] = field(default_factory=list)


class FoxgloveClient:
    """Connects, reads ``serverInfo`` and ``advertise``, subscribes, then collects the
    binary frames on a background thread until :meth:`close`."""

    def __init__(self, url: str, timeout_s: float = 10.0):
        from websockets.sync.client import connect

        self.ws = connect(
            url, subprotocols=SUBPROTOCOLS, open_timeout=timeout_s, max_size=None, legacy=True
        )
        self.got = Received()
        self._subs: dict[int, str] = {}
        self._lock = threading.Lock()
        deadline = time.monotonic() + timeout_s
        while not (self.got.server_info and self.got.channels):
            self._handle(self.ws.recv(timeout=max(0.01, deadline - time.monotonic())))
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def _handle(self, frame: Any) -> None:
        if isinstance(frame, str):
            msg = json.loads(frame)
            if msg["op"] == "serverInfo":
                self.got.server_info = msg
            elif msg["op"] == "advertise":
                for ch in msg["channels"]:
                    self.got.channels[ch["topic"]] = ch
            else:
                self.got.other.append(msg)
            return
        op = frame[0]
        if op == 1:
            sub_id, log_time = struct.unpack_from("<IQ", frame, 1)
            with self._lock:
                topic = self._subs.get(sub_id)
                if topic is not None:
                    self.got.messages.setdefault(topic, []).append((log_time, bytes(frame[13:])))
        elif op == 2:
            self.got.times.append(struct.unpack_from("<Q", frame, 1)[0])

    def subscribe(self, topics: list[str]) -> None:
        """Subscribe to these advertised topics and start collecting."""
        subs = []
        with self._lock:
            for topic in topics:
                sub_id = len(self._subs) + 1
                self._subs[sub_id] = topic
                subs.append({"id": sub_id, "channelId": self.got.channels[topic]["id"]})
        self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
        if self._thread is None:
            self._thread = threading.Thread(target=self._run, daemon=True)
            self._thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            try:
                frame = self.ws.recv(timeout=0.1)
            except TimeoutError:
                continue
            except Exception:  # connection closed
                return
            self._handle(frame)

    def wait_for(self, condition, timeout_s: float, what: str) -> None:
        """Poll ``condition(received)`` until true (the protocol's data, not a sleep)."""
        deadline = time.monotonic() + timeout_s
        while not condition(self.got):
            if time.monotonic() > deadline:
                raise AssertionError(f"timed out after {timeout_s} s waiting for {what}")
            time.sleep(0.02)

    def close(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=5)
        self.ws.close()


def protobuf_decoder(channel: dict):
    """A function bytes -> protobuf message for a channel with a protobuf schema, built
    from the schema the server advertised (no compiled Foxglove classes)."""
    assert channel["encoding"] == "protobuf" and channel["schemaEncoding"] == "protobuf"
    return decoder_from_schema(channel["schemaName"], base64.b64decode(channel["schema"]))


def decoder_from_schema(name: str, descriptor_set: bytes):
    """bytes -> message for the type ``name`` of a serialized ``FileDescriptorSet``."""
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

    fds = descriptor_pb2.FileDescriptorSet.FromString(descriptor_set)
    pool = descriptor_pool.DescriptorPool()
    for f in fds.file:
        pool.Add(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(name)).FromString
