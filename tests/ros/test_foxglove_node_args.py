"""``fishtail-twin node foxglove --host/--port/--topics``: the shortcuts become parameters."""

from __future__ import annotations

import pytest

from fishtail_twin.errors import InputError
from fishtail_twin.ros.foxglove.node import split_cli_args


def test_shortcuts_become_ros_parameters():
    out = split_cli_args(["--port", "0", "--topics", "/a", "/b", "--ros-args", "-p", "x:=1"])
    assert out == ["--ros-args", "-p", "x:=1", "-p", "port:=0", "-p", "topics:=['/a', '/b']"]
    assert split_cli_args(["--host", "0.0.0.0"]) == ["--ros-args", "-p", "host:=0.0.0.0"]
    assert split_cli_args([]) == []


@pytest.mark.parametrize("bad", [["--bogus"], ["--port", "x"], ["--topics"]])
def test_bad_shortcuts_are_input_errors(bad):
    with pytest.raises(InputError):
        split_cli_args(bad)
