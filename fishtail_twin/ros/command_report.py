"""Pressure commands the pump node received, clamped and rejected, as one report line.

The pump node counts every ``pressure_command`` it gets: a finite command outside the
rated range is clamped to it, a NaN or infinite one is rejected (the core
:class:`~fishtail_twin.core.pump.Pump` counts both). It logs each (throttled) and, when it
shuts down, prints :meth:`CommandCounts.line` on stderr
(:func:`fishtail_twin.ros.spin.run_node`); the launcher reads it back from the node's log
with :func:`parse_line` and shows the counts in its summary.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TypedDict

__all__ = ["CommandCounts", "CommandJson", "parse_line"]


class CommandJson(TypedDict):
    """The counts in the launch summary (``pump_commands``)."""

    received: int
    clamped: int
    rejected: int


_LINE = re.compile(r"pressure commands: (\d+) received, (\d+) clamped, (\d+) rejected")


@dataclass
class CommandCounts:
    """Pressure commands of one run."""

    received: int = 0
    clamped: int = 0
    rejected: int = 0

    def line(self) -> str:
        """The report line :func:`parse_line` reads."""
        return (
            f"pressure commands: {self.received} received, {self.clamped} clamped, "
            f"{self.rejected} rejected"
        )

    def to_json(self) -> CommandJson:
        """The counts as the launch summary holds them."""
        return CommandJson(received=self.received, clamped=self.clamped, rejected=self.rejected)


def parse_line(text: str) -> CommandCounts | None:
    """The counts of the last report line in ``text`` (None if there is none)."""
    found = _LINE.findall(text)
    if not found:
        return None
    return CommandCounts(*(int(x) for x in found[-1]))
