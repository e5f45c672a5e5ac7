"""The Foxglove bridge of a launched twin, through a real WebSocket client.

The client (``foxglove_client.py``, Python ``websockets``) speaks the Foxglove WebSocket
protocol to the bridge that ``TwinLaunch(foxglove=True)`` starts as one more process.
Every wait is on the graph or on the protocol's data, never a sleep.
"""

from __future__ import annotations

import socket
import subprocess
import sys

import numpy as np
import pytest
from rclpy.serialization import deserialize_message

from fishtail_twin.config import config_variant, load_config
from fishtail_twin.ros import convert
from fishtail_twin.ros.bag import msgdefs
from fishtail_twin.ros.foxglove.bridge import SCENE_TOPIC, TRANSFORMS_TOPIC
from fishtail_twin.ros.foxglove.client import FoxgloveClient, protobuf_decoder
from fishtail_twin.ros.launch import TwinLaunch
from fishtail_twin.ros.topics import message_class

pytestmark = pytest.mark.ros

CFG = load_config()
T = CFG.topics
WRENCH = T.hydro_wrench.name
DT_NS = int(round(CFG.chain.dt_s * 1e9))


def log_counts(log: str) -> dict[str, int]:
    """The bridge's counts from the line it prints at exit."""
    import re

    with open(log) as f:
        text = f.read()
    m = re.search(r"(\d+) missed \(sequence gaps\), (\d+) lost", text)
    assert m, "the bridge printed no counts"
    return {"missed": int(m.group(1)), "lost": int(m.group(2))}


def bridge_subscribed(twin: TwinLaunch, topics: list[str]):
    """The bridge node subscribes to each of ``topics`` (it does so on client demand)."""

    def ok() -> bool:
        return all(
            any(i.node_name == "foxglove" for i in twin.node.get_subscriptions_info_by_topic(t))
            for t in topics
        )

    return ok


@pytest.fixture(scope="module")
def standin(tmp_path_factory):
    """Stand-in water (cheap): for the robustness tests, which are about plumbing."""
    return config_variant(tmp_path_factory.mktemp("standin"), hydro={"model": "standin"})


def test_client_sees_the_twin_as_recorded(tmp_path):
    """Panel method (the markers then hold panels and wake): the client's wrench payloads
    are the lockstep run's own bytes, and the scene and transforms decode."""
    duration = 0.6
    steps = int(round(duration * 1e9)) // DT_NS
    with TwinLaunch(foxglove=True, foxglove_port=0, collect=[WRENCH]) as twin:
        twin.start()
        url = twin.result.foxglove_url
        assert url and url.startswith("ws://127.0.0.1:")
        client = FoxgloveClient(url)
        try:
            info = client.got.server_info
            assert info["name"] == "fishtail_twin" and "time" in info["capabilities"]
            ch = client.got.channels[WRENCH]
            assert (ch["encoding"], ch["schemaEncoding"]) == ("cdr", "ros2msg")
            assert ch["schemaName"] == "geometry_msgs/msg/WrenchStamped"
            assert ch["schema"] == msgdefs.message_definition("geometry_msgs/msg/WrenchStamped")
            # every topic of topics.yaml is offered, plus the scene and the transforms
            assert {T.joint_states.name, T.pressure.name, T.hydro_markers.name} <= set(
                client.got.channels
            )
            assert f"{T.hydro_link_wrench.name}/link_1" in client.got.channels
            client.subscribe([WRENCH, SCENE_TOPIC, TRANSFORMS_TOPIC])
            twin.wait_for(
                bridge_subscribed(twin, [WRENCH, T.hydro_markers.name, T.joint_states.name]),
                20.0,
                "the bridge's subscriptions",
            )
            result = twin.run_until(duration)
            assert result.ok, result.message
            last = steps * DT_NS

            def final_wrench(got):
                msgs = got.messages.get(WRENCH, [])
                return any(t == last for t, _ in msgs)

            client.wait_for(final_wrench, 20.0, "the last step's wrench")
            client.wait_for(
                lambda g: g.messages.get(SCENE_TOPIC) and g.messages.get(TRANSFORMS_TOPIC),
                20.0,
                "a scene and transforms",
            )
        finally:
            client.close()
        result = twin.stop()
    assert result.nodes["foxglove"].exit_code == 0
    # The bytes are forwarded unchanged: each payload is the recorded one of its stamp,
    # and the message log time is its header stamp (sim time).
    recorded = {
        convert.time_to_ns(m.header.stamp): b
        for b in result.messages[WRENCH]
        for m in [deserialize_message(b, message_class(T.hydro_wrench))]
    }
    seen = client.got.messages[WRENCH]
    assert set(recorded) == set(range(0, last + 1, DT_NS))
    assert {t for t, _ in seen} <= set(recorded)
    # On a loaded machine the bridge may miss a message (it must never hold the twin
    # back); every one it missed is counted in its log (sequence gaps / DDS losses).
    missing = set(recorded) - {t for t, _ in seen}
    counts = log_counts(result.nodes["foxglove"].log)
    assert len(missing) <= counts["missed"] + counts["lost"], (sorted(missing), counts)
    assert len(seen) >= 0.9 * len(recorded)
    cls = message_class(T.hydro_wrench)
    for log_time, payload in seen:
        assert payload == recorded[log_time]
        got, want = deserialize_message(payload, cls), deserialize_message(recorded[log_time], cls)
        assert convert.time_to_ns(got.header.stamp) == log_time
        np.testing.assert_array_equal(convert.wrench_arrays(got)[1], convert.wrench_arrays(want)[1])
    # The scene, decoded with the schema the server advertised: the tail line, the body
    # panels and the wake as coloured triangle lists, in fish_body.
    decode = protobuf_decoder(client.got.channels[SCENE_TOPIC])
    update = decode(client.got.messages[SCENE_TOPIC][-1][1])
    by_ns = {e.id.split(":")[0]: e for e in update.entities}
    assert set(by_ns) == {"tail", "panels", "wakes"}
    assert {e.frame_id for e in update.entities} == {"fish_body"}
    assert len(by_ns["tail"].lines[0].points) == 2 * CFG.robot.n_links
    panels = by_ns["panels"].triangles[0]
    assert len(panels.points) % 6 == 0 and len(panels.colors) == len(panels.points)
    assert len(by_ns["wakes"].triangles[0].points) > 0  # shed from the first step on
    decode_tf = protobuf_decoder(client.got.channels[TRANSFORMS_TOPIC])
    tf = decode_tf(client.got.messages[TRANSFORMS_TOPIC][-1][1])
    assert [t.child_frame_id for t in tf.transforms] == [
        f"link_{i + 1}" for i in range(CFG.robot.n_links)
    ] + ["fin"]  # the URDF's tree, from the joint states
    assert client.got.times and max(client.got.times) <= last  # the server's sim clock


def test_bad_clients_never_crash_the_twin(standin):
    """Clients that connect and leave, send garbage, subscribe to nothing that exists,
    or subscribe to everything and never read: the twin runs to the end and the bridge
    still serves a well-behaved client afterwards."""
    from websockets.sync.client import connect

    with TwinLaunch(standin, foxglove=True, foxglove_port=0) as twin:
        twin.start()
        url = twin.result.foxglove_url
        with connect(url, subprotocols=["foxglove.sdk.v1"]):
            pass  # in and out
        rude = connect(url, subprotocols=["foxglove.sdk.v1"], legacy=True)
        for junk in ("not json", '{"op": "subscribe"}', '{"op": "nope"}', b"\x00\xff" * 100):
            rude.send(junk)
        rude.send('{"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 99999}]}')
        rude.send('{"op": "unsubscribe", "subscriptionIds": [42]}')
        slow = FoxgloveClient(url)  # subscribes to everything, then stops reading
        slow._handle = lambda frame: None
        slow.ws.send(
            '{"op": "subscribe", "subscriptions": ['
            + ", ".join(
                f'{{"id": {i}, "channelId": {c["id"]}}}'
                for i, c in enumerate(slow.got.channels.values())
            )
            + "]}"
        )
        twin.wait_for(bridge_subscribed(twin, [WRENCH, T.joint_states.name]), 20.0, "subs")
        result = twin.run_until(1.0)
        assert result.ok, result.message
        rude.close()
        slow.ws.close()
        good = FoxgloveClient(url)
        try:
            good.subscribe([WRENCH])
            # The bridge's streams are volatile (a client sees the twin from its
            # subscription on, FoxgloveNode): the twin runs on until the good client has
            # its first wrench.
            t = 1.0
            while not good.got.messages.get(WRENCH) and t < 6.0:
                t = round(t + 0.2, 6)
                result = twin.run_until(t)
                assert result.ok, result.message
            good.wait_for(lambda g: bool(g.messages.get(WRENCH)), 20.0, "a wrench")
        finally:
            good.close()
        result = twin.stop()
    assert result.sim_time_s == pytest.approx(t) and t < 6.0
    assert result.nodes["foxglove"].status == "stopped"
    assert result.nodes["foxglove"].exit_code == 0
    with open(result.nodes["foxglove"].log) as f:
        assert "[foxglove] forwarded" in f.read()  # the counts, at shutdown


def test_port_in_use_is_a_one_line_error():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        proc = subprocess.run(
            [sys.executable, "-m", "fishtail_twin", "node", "foxglove", "--port", str(port)],
            capture_output=True,
            text=True,
            timeout=60,
        )
    assert proc.returncode == 2, proc.stderr
    assert f"cannot serve Foxglove on 127.0.0.1:{port}" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_a_slow_client_loses_its_oldest_messages_and_the_bridge_counts_it():
    """The bridge alone (no twin): a client that stops reading fills its socket, then the
    server's queue of ``message_backlog_size`` messages; the SDK drops the oldest (the
    publisher side never waits) and says so, and the bridge counts the notice."""
    from rclpy.serialization import serialize_message

    from fishtail_twin.ros.foxglove.bridge import FoxgloveBridge

    markers = T.hydro_markers.name
    segments = np.zeros((20000, 2, 3))  # a ~1 MB MarkerArray
    data = serialize_message(convert.line_markers_msg(0, {"tail": segments}))
    with FoxgloveBridge({markers: T.hydro_markers.type}, port=0, message_backlog_size=4) as bridge:
        client = FoxgloveClient(bridge.url)
        try:
            client.subscribe([markers])
            client._stop.set()  # stop reading
            client._thread.join()
            client.wait_for(lambda g: bridge.stats.clients > 0, 10.0, "the subscription")
            for _ in range(200):
                bridge.forward(markers, data)  # returns at once: only queued
            client.wait_for(lambda g: bridge.stats.outbox_full > 0, 20.0, "the SDK's notice")
        finally:
            client.ws.close()
    assert bridge.stats.forwarded[markers] == 200
