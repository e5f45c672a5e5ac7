"""Recorder arguments and parameters without a ROS graph."""

from __future__ import annotations

import pytest

from fishtail_twin.cli.node import as_parameters, own_options
from fishtail_twin.config import RecorderConfig, from_params, load_config, to_params
from fishtail_twin.errors import ConfigError, InputError
from fishtail_twin.ros.args import parse_own_args, split_ros_args
from fishtail_twin.ros.recorder import stamp_ns


def test_recorder_options_become_its_parameters():
    # what the launcher runs: `fishtail-twin node recorder -o PATH -a`, plus ROS arguments
    argv = ["-o", "bags/x", "-a", "--topics", "/a", "/b", "--ros-args", "-p",
            "chunk_size_bytes:=4096"]  # fmt: skip
    own, ros = split_ros_args(argv)
    assert own == ["-o", "bags/x", "-a", "--topics", "/a", "/b"]
    assert ros == ["--ros-args", "-p", "chunk_size_bytes:=4096"]
    parser, what = own_options("recorder")
    ns = parse_own_args(parser, own, what)
    assert as_parameters(ns) == [
        "-p", 'output:="bags/x"', "-p", "all:=true", "-p", 'topics:=["/a", "/b"]',
    ]  # fmt: skip
    # a path that YAML would read as a number stays a string
    assert as_parameters(parse_own_args(parser, ["-o", "123"], what)) == ["-p", 'output:="123"']
    with pytest.raises(InputError, match="unexpected argument '--bogus'"):
        parse_own_args(parser, ["--bogus"], what)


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
