"""``fishtail-twin compare``: two recordings or a recording and the twin, aligned in time."""

from __future__ import annotations

import json

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message

from fishtail_twin.cli import main
from fishtail_twin.robot.compare import phase_lag
from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.bag.writer import BagWriter
from fishtail_twin.ros.recorder import import_message_type

pytestmark = [pytest.mark.ros, pytest.mark.slow]

SHIFT_S = 100.0


def shifted(bag, out, seconds: float):
    """A copy of the sensors of ``bag`` with every header stamp (and log time) ``seconds``
    later."""
    reader = BagReader(bag)
    dt = int(round(seconds * 1e9))
    topics = {n: i for n, i in reader.topics().items() if n.startswith("/fishtail/sensors/")}
    with BagWriter(out) as w:
        for name, info in topics.items():
            w.add_topic(name, info.type, info.qos)
        for m in reader.messages(list(topics)):
            msg = deserialize_message(m.data, import_message_type(m.type))
            if hasattr(msg, "header"):
                ns = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec + dt
                msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 1_000_000_000)
            w.write(m.topic, serialize_message(msg), m.log_time_ns + dt)
    return out


def compare(capsys, *args: str) -> tuple[int, dict | None, list[str]]:
    code = main(["compare", *args, "--json"])
    out = capsys.readouterr()
    return code, json.loads(out.out) if code == 0 else None, out.err.strip().splitlines()


def test_a_recording_against_itself_and_shifted(robot_bag, twin_config, tmp_path, capsys):
    code, s, _ = compare(capsys, str(robot_bag), str(robot_bag), "--config", str(twin_config))
    assert code == 0
    assert all(m["rms_error"] == 0 and m["peak_error"] == 0 for m in s["channels"].values())
    assert s["channels"]["joint_states.joint_4"]["frequency_hz"] == pytest.approx(1.0, abs=0.05)
    later = shifted(robot_bag, tmp_path / "later", SHIFT_S)
    code, _, err = compare(capsys, str(robot_bag), str(later), "--config", str(twin_config))
    assert code == 2 and len(err) == 1
    assert "do not overlap in time" in err[0] and "--align" in err[0]
    for align in ("start", "input"):
        code, s, _ = compare(
            capsys, str(robot_bag), str(later), "--config", str(twin_config), "--align", align
        )
        assert code == 0
        assert s["offset_s"] == pytest.approx(-SHIFT_S, abs=1e-6)
        assert max(m["rms_error"] for m in s["channels"].values()) < 1e-12


def test_against_the_twin_with_a_plot(robot_bag, twin_config, tmp_path, capsys):
    fig = tmp_path / "cmp.png"
    args = ["--config", str(twin_config), "--water", "standin", "--plot", str(fig)]
    code, s, _ = compare(capsys, str(robot_bag), "--twin", *args, "--topics", "joint_states")
    assert code == 0 and fig.stat().st_size > 10_000
    assert sorted(s["channels"]) == [f"joint_states.joint_{i}" for i in range(1, 5)]
    # the robot is stiffer (x 1.15) and stronger (x 1.12) than the twin: it swings more
    assert all(m["relative_rms_error"] > 0.05 for m in s["channels"].values())
    code, _, err = compare(capsys, str(robot_bag), "--twin", "--config", str(twin_config),
                           "--topics", "/nope")  # fmt: skip
    assert code == 2 and len(err) == 1 and "--topics /nope" in err[0]


def test_phase_lag_of_a_delayed_sine():
    t = np.arange(1000) * 0.02
    y = np.sin(2 * np.pi * 1.3 * t) + 0.2
    f0, lag = phase_lag(t, y, np.sin(2 * np.pi * 1.3 * (t - 0.037)) + 0.2)
    assert f0 == pytest.approx(1.3, abs=0.01)
    assert lag == pytest.approx(0.037, abs=1e-3)
