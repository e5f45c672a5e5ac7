"""Which executor a twin process spins (fishtail_twin.ros.spin.make_executor)."""

from __future__ import annotations

import pytest
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

from fishtail_twin.ros.spin import EXECUTOR_ENV, make_executor

pytestmark = pytest.mark.ros


@pytest.fixture
def node():
    ctx = Context()
    rclpy.init(context=ctx)
    n = rclpy.create_node("executor_choice", context=ctx)
    try:
        yield n
    finally:
        n.destroy_node()
        rclpy.try_shutdown(context=ctx)


def test_events_executor_unless_guards_message_info_or_asked(node, monkeypatch):
    ctx = node.context
    monkeypatch.delenv(EXECUTOR_ENV, raising=False)
    assert not isinstance(make_executor(ctx, nodes=[node]), SingleThreadedExecutor)
    assert isinstance(make_executor(ctx, message_info=True), SingleThreadedExecutor)
    monkeypatch.setenv(EXECUTOR_ENV, "single")
    assert isinstance(make_executor(ctx, nodes=[node]), SingleThreadedExecutor)
    monkeypatch.delenv(EXECUTOR_ENV)
    node.create_guard_condition(lambda: None)  # the EventsExecutor does not take them
    assert isinstance(make_executor(ctx, nodes=[node]), SingleThreadedExecutor)
