"""``fishtail-twin node NAME`` command lines: one split into the node's options and the ROS
arguments (fishtail_twin.ros.args), the options as parameters, without a ROS graph."""

from __future__ import annotations

import pytest

from fishtail_twin.cli.node import as_parameters, own_options
from fishtail_twin.errors import ConfigError, InputError
from fishtail_twin.ros.args import (
    parse_own_args,
    ros_sources,
    split_ros_args,
    without_param_overrides,
)


def test_foxglove_shortcuts_become_ros_parameters():
    own, ros = split_ros_args(["--port", "0", "--topics", "/a", "/b", "--ros-args", "-p", "x:=1"])
    assert ros == ["--ros-args", "-p", "x:=1"]
    parser, what = own_options("foxglove")
    params = as_parameters(parse_own_args(parser, own, what))
    assert params == ["-p", "port:=0", "-p", 'topics:=["/a", "/b"]']
    ns = parse_own_args(parser, ["--host", "0.0.0.0"], what)
    assert as_parameters(ns) == ["-p", 'host:="0.0.0.0"']
    assert as_parameters(parse_own_args(parser, [], what)) == []


@pytest.mark.parametrize("bad", [["--bogus"], ["--port", "x"], ["--topics"]])
def test_bad_shortcuts_are_input_errors(bad):
    parser, what = own_options("foxglove")
    with pytest.raises(InputError):
        parse_own_args(parser, bad, what)


def test_sections_sources_in_order_and_without_overrides(tmp_path):
    f = tmp_path / "a.yaml"
    f.write_text("/**:\n  ros__parameters: {}\n")
    argv = ["--config", "d", "--ros-args", "--params-file", str(f), "-p", "a:=1", "-r",
            "x:=y", "--", "--ros-args", "-p", "b:=2"]  # fmt: skip
    own, ros = split_ros_args(argv)
    assert own == ["--config", "d"]
    assert ros == ["--ros-args", "--params-file", str(f), "-p", "a:=1", "-r", "x:=y",
                   "--ros-args", "-p", "b:=2"]  # fmt: skip
    assert ros_sources(ros) == [("file", str(f)), ("param", "a:=1"), ("param", "b:=2")]
    assert without_param_overrides(ros) == [
        "--ros-args", "--params-file", str(f), "-r", "x:=y", "--ros-args",
    ]  # fmt: skip


def test_what_rcl_cannot_parse_is_one_line():
    with pytest.raises(ConfigError, match="params file not found"):
        split_ros_args(["--ros-args", "--params-file", "/nonexistent.yaml"])
    with pytest.raises(InputError, match="unknown ROS arguments"):
        split_ros_args(["--ros-args", "--bogus"])
    with pytest.raises(InputError, match="argument -p/--param: expected one argument"):
        split_ros_args(["--ros-args", "-p"])
