"""One free-swimming run as a function: config variant -> free twin -> time series -> stats.

Shared by ``fishtail-twin swim``, ``sweep --swim`` (through
:func:`fishtail_twin.core.scenario.run_case` with ``Case(mode="swim")``) and the benchmark.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

from fishtail_twin.config import TwinConfig
from fishtail_twin.core.scenario import Case, case_steps, configure, transient_cycles
from fishtail_twin.core.swim.body import body_geometry
from fishtail_twin.core.swim.stats import summarize_swim
from fishtail_twin.core.swim.twin import SwimRecord, SwimTwin
from fishtail_twin.core.swim.water import make_swim_water
from fishtail_twin.errors import InputError

__all__ = ["run_swim_case", "check_swim_case", "SwimCaseResult"]


@dataclass
class SwimCaseResult:
    """Statistics (the ``swim --json`` keys), the time series and the finished free twin."""

    stats: dict[str, Any]
    record: SwimRecord
    twin: SwimTwin


def check_swim_case(cfg: TwinConfig, case: Case) -> TwinConfig:
    """The case's config, refusing what free swimming does not do (towing, other couplings).

    Raises:
        InputError: a towing speed (``--speed`` or hydro.yaml), a coupling other than
            ``added_mass``, or too few cycles.
    """
    if case.speed_m_s:
        raise InputError(
            "free swimming has no towing speed (the fish sets its own); drop --speed, or "
            "start at a speed with swim.yaml initial_speed_m_s (swim --initial-speed)"
        )
    if case.coupling != "added_mass":
        raise InputError(
            f"free swimming couples with the added-mass scheme only, got --coupling {case.coupling}"
        )
    run_cfg = configure(cfg, case)
    if run_cfg.hydro.free_stream_speed_m_s != 0.0:
        raise InputError(
            "free swimming needs hydro.yaml free_stream_speed_m_s = 0 (the fish's own motion "
            f"is the flow; a current is not modelled), got "
            f"{run_cfg.hydro.free_stream_speed_m_s:g} m/s"
        )
    case_steps(run_cfg, case)
    return run_cfg


def run_swim_case(cfg: TwinConfig, case: Case, progress=None) -> SwimCaseResult:
    """Run one free-swimming case; its statistics (:mod:`.stats`), record and twin."""
    cfg = check_swim_case(cfg, case)
    drop = transient_cycles(cfg)
    kind = case.water if case.water is not None else cfg.hydro.model
    twin = SwimTwin(cfg, make_swim_water(cfg.robot, cfg.hydro, kind))
    t0 = time.perf_counter()
    rec = twin.run(case.cycles / cfg.pump.frequency_hz, progress=progress)
    wall = time.perf_counter() - t0
    geometry = body_geometry(cfg.robot)
    fish = twin.fish
    stats: dict[str, Any] = summarize_swim(
        rec.arrays(),
        cfg.pump.frequency_hz,
        drop,
        geometry.length_m,
        fish.total_mass,
        fish.drag,
        cfg.robot.fin_span_m,
    )
    speed = stats["mean_speed_mps"]
    stats.update(
        reynolds_number=abs(speed) * geometry.length_m / cfg.robot.water_kinematic_viscosity_m2_s,
        mass_kg=fish.total_mass,
        displaced_mass_kg=cfg.robot.water_density_kg_m3 * geometry.volume_m3,
        length_m=geometry.length_m,
        initial_speed_mps=cfg.swim.initial_speed_m_s,
        release_time_s=cfg.swim.release_time_s,
        steps=len(rec.t),
        wall_time_s=wall,
        real_time_factor=(rec.t[-1] / wall) if wall > 0 else math.inf,
    )
    return SwimCaseResult(stats, rec, twin)
