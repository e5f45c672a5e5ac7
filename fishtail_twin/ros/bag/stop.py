"""SIGINT/SIGTERM -> a stop flag, so the recorder and player can finish cleanly.

rclpy's own handlers shut the context down at once, so a recorder could no longer take
the messages still queued in DDS. The recorder and player therefore run with
``rclpy.init(signal_handler_options=SignalHandlerOptions.NO)`` and these handlers: a
signal sets the flag, the spin loop sees it within one short wait, drains what DDS has
delivered, closes the bag and returns.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["StopEvent", "stop_on_signals"]


class StopEvent(threading.Event):
    """An event that also counts how often it was set by a signal (``count``): a second
    Ctrl-C can then cut a drain short."""

    def __init__(self) -> None:
        super().__init__()
        self.count = 0


@contextmanager
def stop_on_signals(event: threading.Event | None = None) -> Iterator[threading.Event]:
    """Within the block, SIGINT and SIGTERM set the returned event instead of raising.

    Outside the main thread signals cannot be handled; the event is still returned (set it
    yourself to stop).
    """
    event = event if event is not None else StopEvent()
    if threading.current_thread() is not threading.main_thread():
        yield event
        return
    previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}

    def handler(signum, frame):  # noqa: ARG001
        if isinstance(event, StopEvent):
            event.count += 1
        event.set()

    for s in previous:
        signal.signal(s, handler)
    try:
        yield event
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
