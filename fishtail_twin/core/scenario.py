"""One coupled run as a function: config variant -> twin -> time series -> statistics.

Shared by ``fishtail-twin simulate``, ``sweep``, ``demo`` and the benchmarks.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from fishtail_twin.config import TwinConfig
from fishtail_twin.core.hydro.loads import HydroModel
from fishtail_twin.core.twin import CycleStats, Twin, TwinRecord, summarize
from fishtail_twin.errors import InputError

if TYPE_CHECKING:
    from fishtail_twin.core.swim.scenario import SwimCaseResult

__all__ = [
    "WATER_MODELS",
    "MODES",
    "MAX_STEPS",
    "Case",
    "CaseResult",
    "make_water",
    "configure",
    "case_steps",
    "run_case",
]

#: Most steps one run may take: 20,000 cycles at the default 1 Hz and 50 steps per cycle,
#: about 3 h of wall time with the panel method here. Beyond that a typo (``--cycles 1e9``)
#: is far likelier than intent, and the time series alone would not fit in memory.
MAX_STEPS = 1_000_000

#: "panel": the 3D panel method; "standin": the simple slender-body stand-in; "none": air.
WATER_MODELS = ("panel", "standin", "none")

#: "clamped": the fore body held (still water or towed); "swim": the free-swimming fish
#: (:mod:`fishtail_twin.core.swim`).
MODES = ("clamped", "swim")


def make_water(cfg: TwinConfig, kind: str = "panel") -> HydroModel | None:
    """Build the water model named ``kind`` (see :data:`WATER_MODELS`)."""
    if kind == "none":
        return None
    if kind == "panel":
        from fishtail_twin.core.hydro.fish import FishHydro

        return FishHydro(cfg.robot, cfg.hydro)
    if kind == "standin":
        from fishtail_twin.core.hydro.standin import StandInHydro

        return StandInHydro(cfg.robot, cfg.hydro)
    raise InputError(f"unknown water model {kind!r}; expected one of {list(WATER_MODELS)}")


@dataclass(frozen=True)
class Case:
    """What to run. ``None`` keeps the config's value."""

    pressure_pa: float | None = None
    frequency_hz: float | None = None
    speed_m_s: float | None = None
    cycles: float = 6.0
    coupling: str = "added_mass"
    water: str | None = None  # None: hydro.yaml's ``model``
    mode: str = "clamped"  # one of MODES


class RunStats(CycleStats):
    """The ``simulate --json`` keys: the cycle statistics and the run's cost."""

    steps: int
    wall_time_s: float
    real_time_factor: float


@dataclass
class CaseResult:
    """Statistics (the ``simulate --json`` keys), the time series and the finished twin."""

    stats: RunStats
    record: TwinRecord
    twin: Twin


def configure(cfg: TwinConfig, case: Case) -> TwinConfig:
    """The config with the case's pressure, frequency and towing speed applied (checked)."""
    pump = cfg.pump
    if case.pressure_pa is not None:
        if not (math.isfinite(case.pressure_pa) and case.pressure_pa >= 0):
            raise InputError(f"--pressure must be >= 0 Pa, got {case.pressure_pa!r}")
        if case.pressure_pa > pump.rated_pressure_pa:
            raise InputError(
                f"--pressure {case.pressure_pa:g} Pa is above the rated "
                f"{pump.rated_pressure_pa:g} Pa (pump.yaml rated_pressure_pa)"
            )
        pump = dataclasses.replace(pump, amplitude_pa=float(case.pressure_pa))
    if case.frequency_hz is not None:
        if not (math.isfinite(case.frequency_hz) and case.frequency_hz > 0):
            raise InputError(f"--frequency must be > 0 Hz, got {case.frequency_hz!r}")
        pump = dataclasses.replace(pump, frequency_hz=float(case.frequency_hz))
    peak, rated = pump.amplitude_pa + abs(pump.bias_pa), cfg.chain.rated_pressure_pa
    if pump.mode == "harmonic" and peak > rated * (1.0 + 1e-12):
        raise InputError(
            f"peak pressure {peak:g} Pa is above the chain's rated {rated:g} Pa "
            f"(chain.yaml rated_pressure_pa: its pressure torque is fitted to FE data up to "
            f"there, beyond which the tail is not modelled); run with --pressure <= {rated:g}"
        )
    hydro = cfg.hydro
    if case.speed_m_s is not None:
        if not (math.isfinite(case.speed_m_s) and case.speed_m_s >= 0):
            raise InputError(f"--speed must be >= 0 m/s, got {case.speed_m_s!r}")
        hydro = dataclasses.replace(hydro, free_stream_speed_m_s=float(case.speed_m_s))
    return dataclasses.replace(cfg, pump=pump, hydro=hydro)


def transient_cycles(cfg: TwinConfig) -> int:
    """Start-up cycles dropped from the statistics: the ramp plus one cycle for the wake."""
    return int(math.ceil(cfg.pump.ramp_cycles)) + 1


def case_steps(cfg: TwinConfig, case: Case) -> int:
    """Steps of the case's run on the configured ``cfg`` (see :func:`configure`).

    Raises:
        InputError: ``cycles`` not finite, too few to average one cycle after the start-up,
            or more than :data:`MAX_STEPS` steps.
    """
    drop = transient_cycles(cfg)
    if not math.isfinite(case.cycles):
        raise InputError(f"--cycles must be a finite number, got {case.cycles!r}")
    steps = case.cycles / cfg.pump.frequency_hz / cfg.chain.dt_s
    if steps > MAX_STEPS:
        most = MAX_STEPS * cfg.chain.dt_s * cfg.pump.frequency_hz
        raise InputError(
            f"--cycles {case.cycles:g} is {steps:.3g} steps of {cfg.chain.dt_s:g} s; one run "
            f"takes at most {MAX_STEPS} steps ({most:g} cycles here)"
        )
    if case.cycles < drop + 1:
        raise InputError(
            f"--cycles must be at least {drop + 1}: {drop} start-up cycle(s) are dropped "
            "from the statistics and at least one whole cycle is averaged"
        )
    return int(round(steps))


def run_case(
    cfg: TwinConfig, case: Case, progress: Callable[[int], None] | None = None
) -> CaseResult | SwimCaseResult:
    """Run one case and return its statistics and time series."""
    if case.mode == "swim":
        from fishtail_twin.core.swim.scenario import run_swim_case

        return run_swim_case(cfg, case, progress)
    if case.mode != "clamped":
        raise InputError(f"unknown mode {case.mode!r}; expected one of {list(MODES)}")
    cfg = configure(cfg, case)
    drop = transient_cycles(cfg)
    case_steps(cfg, case)
    water = case.water if case.water is not None else cfg.hydro.model
    twin = Twin(cfg, make_water(cfg, water), coupling=case.coupling)
    duration = case.cycles / cfg.pump.frequency_hz
    t0 = time.perf_counter()
    rec = twin.run(duration, progress=progress)
    wall = time.perf_counter() - t0
    stats = RunStats(
        **summarize(rec, cfg.pump.frequency_hz, drop),
        steps=len(rec.t),
        wall_time_s=wall,
        real_time_factor=(rec.t[-1] / wall) if wall > 0 else math.inf,
    )
    return CaseResult(stats, rec, twin)
