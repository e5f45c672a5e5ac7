"""Starting a free-swimming run near its cruising speed (``swim --initial-speed auto``).

The fish's drag is weak, so from rest its speed settles with a time constant of tens of
seconds (about 30 s at 300 kPa for the default fish). A towing-tank self-propulsion test
avoids the wait: the carriage tows the model near its expected speed and lets it go. Here:

1. a probe run from rest for ``probe_cycles`` cycles gives the mean thrust Tbar (the
   water's mean force along +x over its last cycles, with the recoil of the free DOFs);
2. the drag model gives the speed U_0 at which it balances Tbar
   (:meth:`~fishtail_twin.core.swim.drag.Drag.speed_for`);
3. the run proper starts at U_0 with the surge held (towed) for ``release_cycles`` cycles
   and free after.

U_0 is exact when the thrust does not depend on the speed; the default fish's does a
little (3-DOF at 300 kPa: 1.72 mN near rest, 1.86 mN cruising), so U_0 is a few per cent
low and the fish still accelerates slowly after the release: the run's
``thrust_drag_imbalance`` and ``speed_change_per_cycle`` say by how much.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from fishtail_twin.config import TwinConfig
from fishtail_twin.core.scenario import Case, transient_cycles
from fishtail_twin.core.swim.scenario import SwimCaseResult, run_swim_case

__all__ = ["AUTO_RELEASE_CYCLES", "probe_cycles", "probe_cruise_speed", "run_from_cruise"]

#: cycles the surge is held at U_0 before the release (the pump's start-up and one more)
AUTO_RELEASE_CYCLES = 3.0


def probe_cycles(cfg: TwinConfig) -> float:
    """Cycles of the probe run: the start-up cycles and two averaged."""
    return float(transient_cycles(cfg) + 2)


def probe_cruise_speed(
    cfg: TwinConfig, case: Case, cycles: float | None = None, progress=None
) -> float:
    """U_0 of steps 1-2 above, m/s (``cycles`` default :func:`probe_cycles`)."""
    cycles = cycles if cycles is not None else probe_cycles(cfg)
    probe_cfg = dataclasses.replace(
        cfg, swim=dataclasses.replace(cfg.swim, initial_speed_m_s=0.0, release_time_s=0.0)
    )
    probe = run_swim_case(probe_cfg, dataclasses.replace(case, cycles=cycles), progress)
    return float(probe.stats["cruise_speed_estimate_mps"])


def run_from_cruise(
    cfg: TwinConfig,
    case: Case,
    release_cycles: float | None = AUTO_RELEASE_CYCLES,
    probe: float | None = None,
    progress: Callable[[int], None] | None = None,
) -> tuple[SwimCaseResult, float]:
    """Steps 1-3 above: the run proper and its starting speed U_0 (m/s).

    Args:
        release_cycles: cycles before the release (None: ``swim.yaml release_time_s``).
        probe: cycles of the probe run (default :func:`probe_cycles`).
    """
    u0 = probe_cruise_speed(cfg, case, probe, progress)
    frequency = case.frequency_hz or cfg.pump.frequency_hz
    release = cfg.swim.release_time_s if release_cycles is None else release_cycles / frequency
    swim = dataclasses.replace(cfg.swim, initial_speed_m_s=u0, release_time_s=release)
    return run_swim_case(dataclasses.replace(cfg, swim=swim), case, progress), u0
