"""``fishtail-twin topic | param | node`` against a running twin (stand-in water, real
time), as a user runs them: each command a process of its own, on the twin's domain."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time

import pytest
import yaml

from fishtail_twin.config import config_variant, load_config
from fishtail_twin.ros.env import ros_environment
from fishtail_twin.ros.foxglove.node import twin_topics

pytestmark = pytest.mark.ros

#: A hang guard for one command (not a timing check: the measured times are in docs/ros.md).
GUARD_S = 60


def cli(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "fishtail_twin", *args],
        capture_output=True,
        text=True,
        timeout=GUARD_S,
        env=env or ros_environment(),
    )


@pytest.fixture(scope="module")
def twin(tmp_path_factory):
    """``fishtail-twin launch --mode realtime`` with the stand-in water, until the module
    ends; yields its config directory once sim time runs."""
    config = config_variant(tmp_path_factory.mktemp("standin"), hydro={"model": "standin"})
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "fishtail_twin",
            "launch",
            "--config",
            str(config),
            "--mode",
            "realtime",
            "--duration",
            "900",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        env=ros_environment(),
    )
    try:
        for line in proc.stderr:  # wait on the launcher's own word, not on a sleep
            if "sim time running" in line:
                break
        else:
            pytest.fail(f"the twin did not start (exit {proc.wait()})")
        yield config
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def test_topic_list_names_every_topic(twin):
    cfg = load_config(twin)
    r = cli("topic", "list", "-t")
    assert r.returncode == 0, r.stderr
    listed = dict(re.fullmatch(r"(\S+) \[(\S+)\]", line).groups() for line in r.stdout.splitlines())
    expected = twin_topics(cfg.topics, cfg.robot.n_links)
    free_only = {cfg.topics.odom.name}  # published by the free fish only (launch --free)
    for name, spec in expected.items():
        if name in free_only:
            continue
        assert listed.get(name) == spec.type, name
    assert set(expected) - free_only <= set(cli("topic", "list").stdout.split())


def test_topic_list_names_every_topic_of_the_docs_table(twin):
    """docs/ros.md's table: each topic a tethered launched twin has, with its type."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "ros.md").read_text()
    rows = re.findall(r"^\| `(/[^`]+)` \| `([^`]+)` \| ([^|]+)\|", text, re.M)
    assert len(rows) >= 17, rows
    r = cli("topic", "list", "-t")
    listed = dict(re.fullmatch(r"(\S+) \[(\S+)\]", line).groups() for line in r.stdout.splitlines())
    for name, type_name, rate in rows:
        if "free swimming" in rate or "in bags only" in rate:
            continue
        for n in [name.replace("link_1..4", f"link_{i}") for i in range(1, 5)]:
            assert listed.get(n) == type_name, n


def _documents(text: str) -> list:
    docs = list(yaml.safe_load_all(text))
    assert docs[-1] is None  # the output ends with ---
    return docs[:-1]


def test_topic_echo_once_prints_one_message_of_each_type(twin):
    cfg = load_config(twin)
    t = cfg.topics
    by_type = {}
    for name, spec in twin_topics(t, cfg.robot.n_links).items():
        if name not in (t.pressure_command.name, t.odom.name):  # no publisher here
            by_type.setdefault(spec.type, name)
    for type_name, name in by_type.items():
        r = cli("topic", "echo", name, "--once")
        assert r.returncode == 0, (name, r.stderr)
        (doc,) = _documents(r.stdout)
        cls = __import__(type_name.split("/")[0] + ".msg", fromlist=["x"])
        fields = getattr(cls, type_name.split("/")[-1]).get_fields_and_field_types()
        assert list(doc) == list(fields), type_name
    r = cli("topic", "echo", t.joint_states.name, "--once", "--field", "name")
    assert r.returncode == 0 and r.stdout.splitlines() == [
        str([f"joint_{i}" for i in range(1, 5)]),
        "---",
    ]
    r = cli("topic", "echo", t.hydro_wrench.name, "--once", "--field", "wrench.force")
    assert set(_documents(r.stdout)[0]) == {"x", "y", "z"}
    r = cli("topic", "echo", t.joint_states.name, "--once", "--csv")
    (line,) = r.stdout.splitlines()
    assert line.split(",")[2:7] == ["fish_body", "joint_1", "joint_2", "joint_3", "joint_4"]


def test_topic_hz_of_the_joint_states_is_50_hz(twin):
    r = cli("topic", "hz", "/fishtail/joint_states", "--window", "50", "--duration", "3.5")
    assert r.returncode == 0, r.stderr
    rates = [float(x) for x in re.findall(r"^average rate: ([0-9.]+)$", r.stdout, re.M)]
    assert rates, r.stdout
    assert re.search(
        r"^\tmin: \d+\.\d{3}s max: \d+\.\d{3}s std dev: \d+\.\d{5}s window: \d+$", r.stdout, re.M
    )
    # the last report averages the last 50 intervals (one second of sim time)
    assert rates[-1] == pytest.approx(50.0, rel=0.05)


def test_topic_info(twin):
    r = cli("topic", "info", "/fishtail/joint_states")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == "Type: sensor_msgs/msg/JointState"
    assert lines[1] == "Publisher count: 1"
    assert re.fullmatch(r"Subscription count: \d+", lines[2]) and int(lines[2].split()[-1]) >= 1


def test_param_set_get_round_trip_and_refusal(twin):
    r = cli("param", "get", "/fishtail/pump", "amplitude_pa")
    assert r.returncode == 0 and r.stdout == "Double value is: 300000.0\n", r.stderr
    r = cli("param", "set", "/fishtail/pump", "amplitude_pa", "250000")  # an int for a double
    assert (r.returncode, r.stdout) == (0, "Set parameter successful\n"), r.stderr
    r = cli("param", "get", "/fishtail/pump", "amplitude_pa", "--hide-type")
    assert r.stdout == "250000.0\n", r.stderr
    r = cli("param", "set", "/fishtail/pump", "amplitude_pa", "400000.0")  # above the rated
    assert r.returncode == 2 and r.stdout == ""
    (line,) = r.stderr.splitlines()
    assert line.startswith(
        "fishtail-twin param: error: setting amplitude_pa of /fishtail/pump failed:"
    )
    assert "rated_pressure_pa = 300000 Pa" in line  # the node's own reason
    r = cli("param", "get", "pump", "amplitude_pa")  # unchanged; a relative node name
    assert r.stdout == "Double value is: 250000.0\n"
    r = cli("param", "set", "/fishtail/pump", "amplitude_pa", "loud")
    assert r.returncode == 2
    assert r.stderr.strip() == (
        "fishtail-twin param: error: amplitude_pa of /fishtail/pump is a double; got 'loud'"
    )
    assert cli("param", "set", "/fishtail/pump", "amplitude_pa", "300000.0").returncode == 0


def test_param_list_and_dump(twin):
    r = cli("param", "list", "/fishtail/pump", "--param-type")
    assert "  amplitude_pa (type: double)" in r.stdout.splitlines()
    r = cli("param", "dump", "/fishtail/pump")
    doc = yaml.safe_load(r.stdout)
    params = doc["/fishtail/pump"]["ros__parameters"]
    assert params["waveform"] == load_config(twin).pump.waveform
    assert params["clock"]["name"] == "/clock"  # dotted names nested, as in a params file


def test_node_list_and_info(twin):
    r = cli("node", "list")
    assert r.returncode == 0, r.stderr
    names = r.stdout.split()
    assert {"/fishtail/pump", "/fishtail/dynamics", "/fishtail/hydro"} <= set(names)
    assert names == sorted(names) and not any("/_" in n for n in names)  # no hidden node
    r = cli("node", "info", "/fishtail/pump")
    lines = r.stdout.splitlines()
    assert lines[0] == "/fishtail/pump" and lines[1] == "  Subscribers:"
    assert "    /clock: rosgraph_msgs/msg/Clock" in lines
    assert "    /fishtail/pump/pressure: sensor_msgs/msg/FluidPressure" in lines
    assert "    /fishtail/pump/set_parameters: rcl_interfaces/srv/SetParameters" in lines


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ("topic", "echo", "/fishtail/joint_state", "--once"),
            "unknown topic '/fishtail/joint_state'; close matches: /fishtail/joint_states",
        ),
        (
            ("topic", "hz", "/fishtail/pump/presure"),
            "unknown topic '/fishtail/pump/presure'; close matches: /fishtail/pump/pressure",
        ),
        (
            ("node", "info", "/fishtail/pmp"),
            "unknown node '/fishtail/pmp'; close matches: /fishtail/pump",
        ),
        (
            ("param", "get", "/fishtail/pump", "amplitude"),
            "/fishtail/pump has no parameter 'amplitude'; close matches: amplitude_pa",
        ),
        (
            ("topic", "echo", "/fishtail/joint_states", "--once", "--field", "positions"),
            "--field positions: no field 'positions'",
        ),
    ],
)
def test_bad_names_are_one_line_with_close_matches(twin, args, message):
    r = cli(*args)
    assert r.returncode == 2
    (line,) = r.stderr.splitlines()
    assert line.startswith(f"fishtail-twin {args[0]}: error: {message}")


def test_no_twin_on_the_domain_is_one_line_naming_it():
    domain = 215 + os.getpid() % 18  # a domain no test session uses (they take 1..100)
    env = ros_environment(domain)
    for args in (
        ("topic", "list"),
        ("topic", "echo", "/fishtail/joint_states", "--once"),
        ("topic", "hz", "/fishtail/joint_states"),
        ("topic", "info", "/fishtail/joint_states"),
        ("param", "get", "/fishtail/pump", "amplitude_pa"),
        ("node", "list"),
    ):
        t0 = time.monotonic()
        r = cli(*args, "--timeout", "1", env=env)
        assert r.returncode == 2, args
        (line,) = r.stderr.splitlines()
        assert f"no twin on ROS_DOMAIN_ID {domain}" in line and "within 1 s" in line, line
        assert time.monotonic() - t0 < GUARD_S
