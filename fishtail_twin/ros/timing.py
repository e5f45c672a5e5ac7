"""Physics time inside the nodes, to split a launched step into physics and messaging.

Each node times its core call (the water model in the hydro node, the structure step in
the dynamics node) with a :class:`StepTimer` in its ``step_timer`` attribute; a node
process prints its :func:`report_lines` (that timer's :meth:`StepTimer.line`, and the
node's own ``report_lines()``, e.g. the pump's command counts) on stderr when it shuts
down (:func:`fishtail_twin.ros.spin.run_node`). The launcher reads them back from the
node's log (in composed mode, from the node object) with :func:`read_back`, and
:func:`physics_split` turns them into the launch summary's physics / messaging split.
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from fishtail_twin.ros import command_report

if TYPE_CHECKING:
    from fishtail_twin.ros.launch_result import LaunchResult

__all__ = ["StepTimer", "parse_line", "report_lines", "read_back", "physics_split"]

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


def report_lines(node: Any) -> list[str]:
    """A node's end-of-run report: its physics timing, and whatever ``report_lines()`` adds."""
    lines = []
    timer = getattr(node, "step_timer", None)
    if timer is not None and timer.times:
        lines.append(timer.line())
    extra = getattr(node, "report_lines", None)
    if callable(extra):
        lines += list(extra())
    return lines


def read_back(result: LaunchResult, name: str, text: str) -> None:
    """Fill node ``name``'s physics timing (and the pump's command counts) of ``result``
    from its report lines in ``text``."""
    found = parse_line(text)
    if found is not None:
        st = result.nodes[name]
        st.physics_calls, st.physics_first_s, st.physics_rest_s = found
    if name == "pump":
        counts = command_report.parse_line(text)
        if counts is not None:
            result.pump_commands = counts.to_json()


def physics_split(result: LaunchResult, lockstep: bool) -> None:
    """``physics_s_per_step`` (water model + structure step, first calls excluded) and, in
    lockstep, ``messaging_share`` = 1 - physics / (wall time per step) of ``result``."""
    per_step = first = 0.0
    for name in ("hydro", "dynamics"):
        st = result.nodes.get(name)
        if st is None or not st.physics_calls or st.physics_calls < 2:
            return
        if st.physics_rest_s is None or st.physics_first_s is None:
            return
        per_step += st.physics_rest_s / (st.physics_calls - 1)
        first += st.physics_first_s
    result.physics_s_per_step = per_step
    wall = result.wall_time_s - first  # the first calls (numba cache load) are start-up
    if result.steps and wall > 0 and lockstep:  # real time also waits
        result.messaging_share = 1.0 - per_step / (wall / result.steps)
