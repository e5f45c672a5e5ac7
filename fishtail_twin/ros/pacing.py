"""Real-time pacing and lag reports, without rclpy and with an injectable clock.

In real-time mode step k is due at ``anchor + t_k`` on the steady clock. The lag of a
step is how late it came: ``now - due`` (negative: early, the dynamics node then waits).

A single late step is not "falling behind": the twin runs faster than real time and
catches up within a few steps (a scheduler hiccup of the shared machine, the first
step's numba cache load). :class:`LagMonitor` therefore reports only a lag that lasts:
more than ``threshold_s`` late for at least ``hold_s`` of wall time without catching up,
or still late when the run ends. A report says by how much (the lag now and the largest
of the episode) and the real-time factor over the episode; it comes at most once per
``period_s``, and the end of an episode (caught up) is reported once too. The largest lag
of the run is kept either way (``max_lag_s``), so a hidden hiccup is still measured.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["LagMonitor", "LagStats"]


@dataclass
class LagStats:
    """What a run's lag was: the largest, s; steps later than the threshold; reports."""

    max_lag_s: float = 0.0
    late_steps: int = 0
    reports: int = 0

    def line(self) -> str:
        """The end-of-run report line (:func:`fishtail_twin.ros.timing.report_lines`)."""
        return (
            f"real time: largest lag {self.max_lag_s:.4f} s, {self.late_steps} steps late "
            f"by more than the threshold, {self.reports} lag reports"
        )


class LagMonitor:
    """Pacing and lag bookkeeping of one real-time run.

    Args:
        threshold_s: a step later than this counts as late (one step, dt, in the node).
        hold_s: how long the lag must stay above the threshold to be reported, s.
        period_s: least time between two reports of one episode, s.
        clock: the steady clock, s (tests inject a fake one).
    """

    def __init__(
        self,
        threshold_s: float,
        hold_s: float = 0.5,
        period_s: float = 1.0,
        clock: Callable[[], float] = time.monotonic,
    ):
        self.threshold_s = threshold_s
        self.hold_s = hold_s
        self.period_s = period_s
        self.clock = clock
        self.anchor = 0.0
        self.stats = LagStats()
        self._behind_since: float | None = None  # wall time the current episode began
        self._behind_sim0 = 0.0  # sim time then
        self._episode_max = 0.0
        self._last_report = -float("inf")
        self._reported = False  # this episode

    def start(self, sim_time_s: float) -> None:
        """Real time restarts here: ``sim_time_s`` is due now (start, resume, or after the
        first step). An episode in progress ends without a report."""
        self.anchor = self.clock() - sim_time_s
        self._behind_since = None
        self._reported = False

    def wait_s(self, sim_time_s: float) -> float:
        """How long until ``sim_time_s`` is due, s (<= 0: due or late)."""
        return self.anchor + sim_time_s - self.clock()

    def observe(self, sim_time_s: float) -> str | None:
        """Account for the step of ``sim_time_s`` going out now; returns a report to log,
        or None."""
        now = self.clock()
        lag = now - (self.anchor + sim_time_s)
        st = self.stats
        st.max_lag_s = max(st.max_lag_s, lag)
        if lag <= self.threshold_s:
            if self._behind_since is not None and self._reported:
                text = (
                    f"real-time mode caught up at t = {sim_time_s:.3f} s after "
                    f"{now - self._behind_since:.2f} s behind the wall clock (largest lag "
                    f"{self._episode_max:.3f} s)"
                )
                self._behind_since = None
                return text
            self._behind_since = None
            return None
        st.late_steps += 1
        if self._behind_since is None:
            self._behind_since, self._behind_sim0 = now, sim_time_s
            self._episode_max, self._reported = lag, False
        self._episode_max = max(self._episode_max, lag)
        if now - self._behind_since < self.hold_s or now - self._last_report < self.period_s:
            return None
        return self._report(now, sim_time_s, lag)

    def finish(self, sim_time_s: float) -> str | None:
        """At the end of the run: a report if the run is still behind (not yet held long
        enough to have been reported), else None."""
        now = self.clock()
        lag = now - (self.anchor + sim_time_s)
        if self._behind_since is None or lag <= self.threshold_s or self._reported:
            return None
        return self._report(now, sim_time_s, lag)

    def _report(self, now: float, sim_time_s: float, lag: float) -> str:
        self._last_report = now
        self._reported = True
        self.stats.reports += 1
        wall = now - self._behind_since if self._behind_since is not None else 0.0
        sim = sim_time_s - self._behind_sim0
        rtf = f", real-time factor {sim / wall:.2f} over the last {wall:.2f} s" if wall > 0 else ""
        return (
            f"real-time mode is behind the wall clock by {lag:.3f} s at t = "
            f"{sim_time_s:.3f} s (largest lag {self._episode_max:.3f} s{rtf})"
        )
