"""What a launched run reports: :class:`LaunchResult` (the ``launch --json`` keys)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any, TypedDict

from fishtail_twin.ros.command_report import CommandJson
from fishtail_twin.ros.processes import NodeStatus

__all__ = ["LaunchResult", "RecordingSummary"]


class RecordingSummary(TypedDict):
    """``LaunchResult.recording``: the bag read back after the stop."""

    path: str
    messages: int
    topics: int
    #: what a complete run of ``steps`` steps publishes (:mod:`fishtail_twin.ros.expected`);
    #: None if the run did not complete.
    expected_messages: int | None
    damage: list[str]


@dataclass
class LaunchResult:
    """Summary of a launched run (the ``launch --json`` keys)."""

    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    real_time_factor: float = 0.0
    steps: int = 0
    mean_thrust_n: float | None = None
    mean_thrust_window_s: list[float] = field(default_factory=list)
    startup_s: float = 0.0
    mode: str = "lockstep"
    composed: bool = False
    ok: bool = True
    failed_node: str | None = None
    interrupted: bool = False
    #: real-time mode: largest lag of sim time behind the wall clock seen, s.
    max_lag_s: float = 0.0
    #: mean water-model call + structure step, as the nodes timed them (first call
    #: excluded), s per step; and 1 - that / (wall time per step): the share of the step
    #: spent in messaging (lockstep only). None until the nodes have reported (after stop).
    physics_s_per_step: float | None = None
    messaging_share: float | None = None
    #: pressure commands the pump received / clamped to the rated range / rejected
    #: (non-finite), from its end-of-run report; None until it has reported (after stop).
    pump_commands: CommandJson | None = None
    #: ``--record``: the bag, read back after the stop.
    recording: RecordingSummary | None = None
    #: where the node logs are.
    log_dir: str = ""
    message: str = ""
    nodes: dict[str, NodeStatus] = field(default_factory=dict)
    #: raw CDR payloads per collected topic name (``collect=``), in arrival order.
    messages: dict[str, list[bytes]] = field(default_factory=dict)
    #: ``ws://host:port`` of the Foxglove bridge (``foxglove=True``), once it listens.
    foxglove_url: str | None = None

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict (without the collected payloads)."""
        d = asdict(self)
        d.pop("messages")
        d["nodes"] = {
            k: {kk: vv for kk, vv in v.items() if kk != "name"} for k, v in d["nodes"].items()
        }
        return d
