"""``launch --follow``: the twin driven live by a "robot" (a synthetic recording replayed on
/robot/... topics in real time, made by the twin itself with the same parameters): the
residuals it publishes are at the robot's noise level."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from rclpy.serialization import deserialize_message

from fishtail_twin.cli import main
from fishtail_twin.config import config_variant, load_named_section
from fishtail_twin.ros.bag.reader import BagReader
from fishtail_twin.ros.launch import launch_twin
from fishtail_twin.ros.recorder import import_message_type

pytestmark = [pytest.mark.ros, pytest.mark.slow]

ROBOT_S, FOLLOW_S = 10.0, 6.0
REMAP = {
    "/fishtail/sensors/pressure": "/robot/pressure",
    "/fishtail/sensors/joint_states": "/robot/joint_states",
    "/fishtail/sensors/wrench": "/robot/wrench",
}


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    work = tmp_path_factory.mktemp("follow")
    config = config_variant(work / "config", hydro={"model": "standin"})
    bag = work / "robot"
    r = launch_twin(config, ROBOT_S, record=str(bag), sensors=True)
    assert r.ok, r.message
    return config, bag, work


def _residuals(bag) -> dict[str, np.ndarray]:
    out: dict[str, list] = {}
    for m in BagReader(bag).messages():
        if "/residual/" not in m.topic:
            continue
        msg = deserialize_message(m.data, import_message_type(m.type))
        t = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        if m.topic.endswith("joint_states"):
            row = [t, *msg.position]
        else:
            row = [t, msg.wrench.force.x, msg.wrench.force.y, msg.wrench.torque.z]
        out.setdefault(m.topic.rsplit("/", 1)[1], []).append(row)
    return {k: np.array(v) for k, v in out.items()}


def test_the_twin_follows_itself_at_the_noise_level(setup):
    config, robot, work = setup
    replay = [sys.executable, "-m", "fishtail_twin", "replay", str(robot), "--topics", *REMAP,
              "--wait-for-subscribers", "60"]  # fmt: skip
    for a, b in REMAP.items():
        replay += ["--remap", f"{a}:={b}"]
    player = subprocess.Popen(replay, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        bag = work / "followed"
        r = launch_twin(
            config,
            FOLLOW_S,
            follow="/robot/pressure",
            follow_map={"joint_states": "/robot/joint_states", "wrench": "/robot/wrench"},
            record=str(bag),
        )
    finally:
        player.terminate()
        player.communicate(timeout=30)
    assert r.ok, r.message
    assert r.mode == "realtime" and "follow" in r.nodes and "pump" not in r.nodes
    assert r.sim_time_s == pytest.approx(FOLLOW_S)
    res = _residuals(bag)
    sensors = load_named_section("sensors", config)
    noise = {
        "joint_states": sensors.joint_states.noise_std_rad,
        "wrench": [sensors.wrench.force_noise_std_n] * 2 + [sensors.wrench.torque_noise_std_nm],
    }
    for name in ("joint_states", "wrench"):
        rows = res[name]
        assert len(rows) > 0.8 * FOLLOW_S / 0.02
        late = rows[rows[:, 0] > 1.0]  # the twin starts at rest, as the robot did
        rms = np.sqrt(np.mean(late[:, 1:] ** 2, axis=0))
        assert np.all(rms < 1.3 * np.asarray(noise[name])), (name, rms, noise[name])
        assert np.all(rms > 0.7 * np.asarray(noise[name]))  # the robot's noise is in there


@pytest.mark.parametrize(
    "args, message",
    [
        (["--follow", "robot/pressure"], "expected an absolute topic name"),
        (["--map", "joint_states=/robot/joints"], "give --follow TOPIC"),
        (["--follow", "/robot/p", "--map", "pressure=/robot/p"], "a residual needs NAME in"),
    ],
)
def test_bad_follow_input(args, message, capsys):
    assert main(["launch", "--duration", "1", *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]
