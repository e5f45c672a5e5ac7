"""``fishtail-twin replay PATH --foxglove``: the bag served to a Foxglove client."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.foxglove.bridge import SCENE_TOPIC
from fishtail_twin.ros.foxglove.client import FoxgloveClient, protobuf_decoder

pytestmark = pytest.mark.ros

SAMPLE = Path(__file__).resolve().parents[2] / "bags" / "sample"
WRENCH = "/fishtail/hydro/wrench"


def test_replay_serves_the_bag_to_a_client():
    cmd = [sys.executable, "-m", "fishtail_twin", "replay", str(SAMPLE), "-r", "4"]
    cmd += ["--foxglove", "--foxglove-port", "0", "--wait-for-subscribers", "0"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    client = None
    try:
        url = None
        for line in proc.stderr:  # it waits for a client after printing the URL
            m = re.search(r"open (ws://127\.0\.0\.1:\d+)", line)
            if m:
                url = m.group(1)
                break
        assert url, "no URL printed"
        client = FoxgloveClient(url)
        client.subscribe([WRENCH, SCENE_TOPIC])
        out, err = proc.communicate(timeout=120)
        assert proc.returncode == 0, err
    finally:
        if client is not None:
            client.close()
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    bag = [(m.log_time_ns, m.data) for m in BagReader(str(SAMPLE)).messages([WRENCH])]
    assert client.got.messages[WRENCH] == bag  # every message, its bytes, its log time
    scenes = client.got.messages[SCENE_TOPIC]
    assert scenes  # the bag's markers (line lists in this recording) as a SceneUpdate
    update = protobuf_decoder(client.got.channels[SCENE_TOPIC])(scenes[-1][1])
    assert "tail:0" in {e.id for e in update.entities}
    assert "published" in out and "Foxglove: forwarded" in err
