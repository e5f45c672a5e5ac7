"""Sizing the pressure torque with the coupled panel-method twin.

The default robot (docs/chain_defaults.md) asks for a default chain whose fin tip swings
about +-2.5 cm at 300 kPa and 1 Hz *in water*. :mod:`fishtail_twin.core.chain.defaults`
sizes the chamber effectiveness e
with a provisional strip-theory water model; the 3D panel method then gives a different
added mass and damping, hence a different amplitude. This module rescales the pressure
torque so that the full coupled twin (pump + chain + panel method) meets the target.

The tail's response is close to linear in the torque (linear springs, small angles, a
potential-flow water whose loads are linear in the motion but for the wake's convection),
so a secant iteration on the scale factor converges in two or three runs.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from fishtail_twin.config import TwinConfig
from fishtail_twin.core.scenario import Case, run_case

__all__ = ["scale_torque", "size_torque_in_water"]


def scale_torque(cfg: TwinConfig, factor: float) -> TwinConfig:
    """The config with every pressure-torque coefficient multiplied by ``factor``."""
    coeffs = tuple(float(c) * factor for c in cfg.chain.torque_poly_coeffs)
    return dataclasses.replace(cfg, chain=dataclasses.replace(cfg.chain, torque_poly_coeffs=coeffs))


def size_torque_in_water(
    cfg: TwinConfig,
    target_m: float = 0.025,
    pressure_pa: float = 3.0e5,
    frequency_hz: float = 1.0,
    cycles: float = 6.0,
    rtol: float = 0.01,
    max_runs: int = 4,
    log: Callable[[str], None] = print,
) -> tuple[TwinConfig, list[tuple[float, float]]]:
    """Scale the pressure torque until the coupled twin's tip amplitude is ``target_m``.

    Returns:
        The rescaled config and the (scale factor, tip amplitude m) of every run.
    """
    runs: list[tuple[float, float]] = []
    factor = 1.0
    for _ in range(max_runs):
        case = Case(pressure_pa=pressure_pa, frequency_hz=frequency_hz, cycles=cycles)
        amp = run_case(scale_torque(cfg, factor), case).stats["tip_amplitude_m"]
        runs.append((factor, amp))
        log(f"torque x {factor:.4f}: tip amplitude {amp * 1e3:.2f} mm")
        if abs(amp - target_m) <= rtol * target_m:
            break
        if len(runs) == 1:
            factor *= target_m / amp  # proportional first guess
        else:
            (f0, a0), (f1, a1) = runs[-2], runs[-1]
            factor = f1 + (target_m - a1) * (f1 - f0) / (a1 - a0)
    return scale_torque(cfg, runs[-1][0]), runs
