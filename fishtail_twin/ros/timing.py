"""Physics time inside the nodes, to split a launched step into physics and messaging.

Each node times its core call (the water model in the hydro node, the structure step in
the dynamics node) with a :class:`StepTimer` in its ``timer`` attribute; a node process
prints one :meth:`StepTimer.line` on stderr when it shuts down
(:func:`fishtail_twin.ros.spin.run_node`), and the launcher reads it back from the node's
log with :func:`parse_line` (in composed mode, from the node object).
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass, field

__all__ = ["StepTimer", "parse_line"]

_LINE = re.compile(r"physics: (\d+) calls, first ([0-9.e+-]+) s, rest ([0-9.e+-]+) s")


@dataclass
class StepTimer:
    """Wall time of each call of one core function, s."""

    times: list[float] = field(default_factory=list)
    _t0: float = 0.0

    def __enter__(self) -> StepTimer:
        self._t0 = time.perf_counter()
        return self

    def __exit__(self, *exc: object) -> None:
        self.times.append(time.perf_counter() - self._t0)

    @property
    def rest_mean_s(self) -> float:
        """Mean time per call after the first (which includes numba's cache load), s."""
        rest = self.times[1:]
        return sum(rest) / len(rest) if rest else 0.0

    def line(self) -> str:
        """The log line :func:`parse_line` reads."""
        first = self.times[0] if self.times else 0.0
        return (
            f"physics: {len(self.times)} calls, first {first:.6g} s, "
            f"rest {sum(self.times[1:]):.6g} s (mean {1e3 * self.rest_mean_s:.3f} ms)"
        )


def parse_line(text: str) -> tuple[int, float, float] | None:
    """``(calls, first_s, rest_total_s)`` from the last physics line in ``text``."""
    found = _LINE.findall(text)
    if not found:
        return None
    n, first, rest = found[-1]
    return int(n), float(first), float(rest)
