"""Recorder arguments and parameters without a ROS graph."""

from __future__ import annotations

import pytest

from fishtail_twin.config import RecorderConfig, from_params, load_config, to_params
from fishtail_twin.errors import ConfigError
from fishtail_twin.ros.recorder import split_cli_args, stamp_ns


def test_launcher_style_argv_is_split_into_ros_args_and_overrides():
    # what cli/node.py passes for `fishtail-twin node recorder -o PATH -a --ros-args -p ...`
    argv = ["--ros-args", "--params-file", "topics.yaml", "--params-file", "recorder.yaml",
            "-o", "bags/x", "-a", "--ros-args", "-p", "chunk_size_bytes:=4096",
            "-p", "topics:=['/a', '/b']", "-p", "pump:amplitude_pa:=1.0"]  # fmt: skip
    rest, params = split_cli_args(argv)
    assert rest == ["--ros-args", "--params-file", "topics.yaml", "--params-file",
                    "recorder.yaml", "--ros-args", "-p", "chunk_size_bytes:=4096",
                    "-p", "topics:=['/a', '/b']", "-p", "pump:amplitude_pa:=1.0"]  # fmt: skip
    assert params == {
        "output": "bags/x",
        "all": True,
        "chunk_size_bytes": 4096,
        "topics": ["/a", "/b"],
    }
    assert split_cli_args(["prog", "--topics", "/x", "/y", "-o", "p"])[1] == {
        "topics": ["/x", "/y"],
        "output": "p",
    }


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("compression", "brotli", "expected one of"),
        ("chunk_size_bytes", 0, "expected a value >= 1"),
        ("time_source", "gps", "expected one of"),
    ],
)
def test_bad_recorder_config_is_refused(key, value, message):
    params = to_params(load_config().recorder)
    params[key] = value
    with pytest.raises(ConfigError, match=message):
        from_params(RecorderConfig, params)


def test_stamp_of_little_and_big_endian_cdr():
    # CDR encapsulation header 00 01 = little endian, 00 00 = big endian; then sec, nanosec
    le = b"\x00\x01\x00\x00" + (3).to_bytes(4, "little") + (250).to_bytes(4, "little")
    be = b"\x00\x00\x00\x00" + (3).to_bytes(4, "big") + (250).to_bytes(4, "big")
    assert stamp_ns(le) == stamp_ns(be) == 3_000_000_250
    neg = b"\x00\x01\x00\x00" + (-1).to_bytes(4, "little", signed=True) + bytes(4)
    assert stamp_ns(neg) == 0


def test_replay_qos_is_compatible_with_every_recorded_offer():
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

    from fishtail_twin.ros.bag.qos import qos_dict, to_rclpy

    mixed = [qos_dict(), qos_dict(reliability="best_effort", depth=50)]
    q = to_rclpy(mixed, min_depth=10)
    assert q.reliability == ReliabilityPolicy.BEST_EFFORT and q.depth == 50
    latched = [qos_dict(durability="transient_local"), qos_dict(durability="transient_local")]
    q = to_rclpy(latched, min_depth=1000)
    assert q.durability == DurabilityPolicy.TRANSIENT_LOCAL and q.depth == 1000
    q = to_rclpy([], min_depth=10)  # nothing recorded: reliable, volatile
    assert q.reliability == ReliabilityPolicy.RELIABLE
    assert q.durability == DurabilityPolicy.VOLATILE
