"""Node parameters are checked before rclpy starts a node (no ROS graph needed).

Before: ``node pump --ros-args --params-file /nonexistent.yaml`` (or a YAML error) was an
RCLError traceback with exit code 1, and ``-p amplitude_pa:=abc`` ran silently at the
default 300 kPa (rcl drops a value whose type differs from the earlier file's).
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from fishtail_twin.config import load_config
from fishtail_twin.errors import ConfigError
from fishtail_twin.ros.param_check import check_node_parameters


@pytest.fixture(scope="module")
def cfg():
    return load_config()


def _file(tmp_path, text: str, name: str = "p.yaml") -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


@pytest.mark.parametrize(
    ("args", "where", "key", "message"),
    [
        (["-p", "amplitude_pa:=abc"], "-p amplitude_pa:=abc", "amplitude_pa", "expected a number"),
        (["-p", "amplitud_pa:=1.0"], "-p amplitud_pa:=1.0", "amplitud_pa", "amplitude_pa"),
        (["-p", "frequency_hz:=-1.0"], "-p frequency_hz:=-1.0", "frequency_hz", "> 0"),
        (["-p", "amplitude_pa:=4e5"], "-p amplitude_pa:=4e5", "amplitude_pa", "rated"),
        (["-p", "mode:=auto"], "-p mode:=auto", "mode", "expected one of"),
    ],
    ids=["wrong-type", "unknown", "out-of-range", "cross-field", "choice"],
)
def test_bad_overrides_are_refused_naming_the_key(cfg, args, where, key, message):
    with pytest.raises(ConfigError) as exc:
        check_node_parameters("pump", cfg, ["--ros-args", *args])
    assert exc.value.file == where and exc.value.key == key and message in str(exc.value)


def test_good_overrides_are_parsed_as_rcl_does(cfg):
    got = check_node_parameters(
        "pump", cfg, ["--ros-args", "-p", "amplitude_pa:=200000", "-p", "frequency_hz:=2e0"]
    )
    assert got == {"amplitude_pa": 200000.0, "frequency_hz": 2.0}
    assert type(got["amplitude_pa"]) is float  # written as a double, so it wins
    got = check_node_parameters("dynamics", cfg, ["--ros-args", "-p", "run_until_s:=inf"])
    assert got == {"run_until_s": float("inf")}


def test_params_files_missing_unparsable_or_wrong(cfg, tmp_path):
    cases = {
        str(tmp_path / "missing.yaml"): "params file not found",
        _file(tmp_path, "/fishtail/pump: {ros__parameters: {a: [1\n", "syntax.yaml"): "line",
        _file(tmp_path, "/fishtail/pump:\n  ros__parameters:\n    amplitude_pa: 200000\n"): (
            "the integer 200000"
        ),
        _file(tmp_path, "/fishtail/pump:\n  ros__parameters:\n    amplitud_pa: 1.0\n", "u.yaml"): (
            "this node has no such parameter"
        ),
        _file(tmp_path, "/**:\n  ros__parameters:\n    frobnicate: 1\n", "w.yaml"): (
            "no twin node has it"
        ),
    }
    for path, message in cases.items():
        with pytest.raises(ConfigError, match=message) as exc:
            check_node_parameters("pump", cfg, ["--ros-args", "--params-file", path])
        assert exc.value.file == path


def test_keys_for_other_nodes_are_left_to_them(cfg, tmp_path):
    # robot.yaml's keys under /** belong to the dynamics and hydro nodes, not the pump.
    shared = _file(tmp_path, "/**:\n  ros__parameters:\n    n_links: 4\n    amplitude_pa: 1.0e5\n")
    other = _file(tmp_path, "/fishtail/hydro:\n  ros__parameters:\n    nonsense: 1\n", "h.yaml")
    nested = "fishtail:\n  pump:\n    ros__parameters:\n      bias_pa: 1.0\n"
    nested = _file(tmp_path, nested, "n.yaml")
    assert check_node_parameters("pump", cfg, ["--ros-args", "--params-file", shared]) == {}
    assert check_node_parameters("pump", cfg, ["--ros-args", "--params-file", other]) == {}
    with pytest.raises(ConfigError, match="amplitude_pa"):  # 300 kPa + 1 Pa bias > rated
        check_node_parameters("pump", cfg, ["--ros-args", "--params-file", nested])


@pytest.mark.parametrize(
    "extra",
    [
        ["--params-file", "/nonexistent.yaml"],
        ["-p", "amplitude_pa:=abc"],
    ],
    ids=["missing-params-file", "mistyped-override"],
)
def test_node_cli_refuses_bad_parameters_in_one_line(extra):
    out = subprocess.run(
        [sys.executable, "-m", "fishtail_twin", "node", "pump", "--ros-args", *extra],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 2, out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("fishtail-twin node: error: ")
