"""Helper of the ``ros`` suite: real-time mode over a long run, and how far it lagged.

The lag of a state is how late the dynamics node published it behind its due time (start
+ t_k on the steady clock); the launcher also sees each step's wrench, one hydro solve
later. Both count as "reported" only a lag that lasts (:mod:`fishtail_twin.ros.pacing`).
"""

from __future__ import annotations

from pathlib import Path

from fishtail_twin.ros.launch import launch_twin

__all__ = ["realtime_rows", "HEAD"]

HEAD = [
    "| water model | sim s | wall s | largest lag, dynamics node (ms) | steps late > dt "
    "| lag reports, node | largest lag at the wrench, launcher (ms) | lag reports, launcher |",
    "|---|---|---|---|---|---|---|---|",
]


def realtime_rows(config: Path, model: str, duration: float, domain: int) -> tuple[str, bool, str]:
    """One launched real-time run (3 node processes + the recorder): its table row,
    whether it met the target (largest lag < one step, nothing reported), and a summary."""
    bag = Path(config).parent / f"bag_realtime_{model}"
    r = launch_twin(config, duration, mode="realtime", record=bag, domain_id=domain, echo=False)
    if not r.ok:
        return f"| {model} | not measured: {r.message} | | | | | | |", False, "not measured"
    p = r.pacing or {}
    node_lag = float(p.get("max_lag_s", float("nan")))
    node_reports = int(p.get("reports", -1))
    dt = r.sim_time_s / max(r.steps, 1)
    ok = node_lag < dt and node_reports == 0 and r.lag_reports == 0
    row = (
        f"| {model} | {r.sim_time_s:.1f} | {r.wall_time_s:.1f} | {node_lag * 1e3:.1f} | "
        f"{int(p.get('late_steps', -1))} | {node_reports} | {r.max_lag_s * 1e3:.1f} | "
        f"{r.lag_reports} |"
    )
    summary = f"{node_lag * 1e3:.1f} ms, {node_reports} + {r.lag_reports} reports"
    return row, ok, summary
