"""The water alone: the fish's loads under prescribed tail kinematics, and their mesh study.

No structure and no coupling: the joints follow the travelling wave
q_j(t) = A_j sin(2 pi f t - phi_j), so the loads' mesh dependence is the panel method's own
(the coupled twin adds the motion's response to it; docs/mesh_convergence_notes.md).
Defaults: A = 0.33 (0.12, 0.15, 0.18, 0.2) rad, phi_j = 0.5 j rad (a tip swing of about
+-2.5 cm), f = 1 Hz, 50 steps per cycle, 3 cycles, statistics over cycles 2-3 (thrust,
side force) and cycle 3 (amplitudes, added mass).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from fishtail_twin.config import TwinConfig
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.core.studies import scale_mesh

__all__ = ["TRAVELLING_WAVE_RAD", "prescribed_loads", "water_mesh_study"]

#: joint amplitudes of the study's travelling wave, rad (tip about +-2.5 cm)
TRAVELLING_WAVE_RAD = tuple(0.33 * a for a in (0.12, 0.15, 0.18, 0.2))


def prescribed_loads(
    cfg: TwinConfig,
    speed_m_s: float = 0.0,
    amplitudes_rad: Sequence[float] = TRAVELLING_WAVE_RAD,
    lag_rad: float = 0.5,
    frequency_hz: float = 1.0,
    steps_per_cycle: int = 50,
    cycles: int = 3,
) -> dict[str, Any]:
    """Run the panel method under the travelling wave; summary of its loads (SI).

    Returns:
        panels, mean_thrust_n, side_force_half_ptp_n, joint_torque_half_ptp_nm (N,),
        added_mass_diag (N,) (mean over the last cycle, kg m^2), s_per_step.
    """
    from fishtail_twin.core.hydro.fish import FishHydro

    hydro = dataclasses.replace(cfg.hydro, free_stream_speed_m_s=speed_m_s)
    water = FishHydro(cfg.robot, hydro)
    chain = Chain(cfg.robot, cfg.chain)
    amp = np.asarray(amplitudes_rad, dtype=float)
    lag = lag_rad * np.arange(amp.size)
    w = 2 * np.pi * frequency_hz
    rows = []
    t0 = time.perf_counter()
    for k in range(steps_per_cycle * cycles + 1):
        t = k / (steps_per_cycle * frequency_hz)
        ph = w * t - lag
        q, qd, qdd = amp * np.sin(ph), amp * w * np.cos(ph), -amp * w * w * np.sin(ph)
        loads = water.step(chain.kinematics(ChainState(t, q, qd, qdd, qdd, np.zeros(amp.size))))
        rows.append((t, *loads.force[:2], *loads.joint_torques, *np.diag(loads.added_mass)))
    wall = time.perf_counter() - t0
    a = np.array(rows)
    n = amp.size
    period = 1.0 / frequency_hz
    mean_sel = a[:, 0] >= period - 1e-9
    last = a[:, 0] >= (cycles - 1) * period - 1e-9
    return {
        "panels": water.n_panels,
        "mean_thrust_n": float(a[mean_sel, 1].mean()),
        "side_force_half_ptp_n": 0.5 * float(np.ptp(a[last, 2])),
        "joint_torque_half_ptp_nm": (0.5 * np.ptp(a[last, 3 : 3 + n], axis=0)).tolist(),
        "added_mass_diag": a[last, 3 + n :].mean(axis=0).tolist(),
        "s_per_step": wall / len(a),
    }


def water_mesh_study(
    cfg: TwinConfig,
    scales: Sequence[float] = (1.0, 1.5, 2.0),
    speeds_m_s: Sequence[float] = (0.0, 0.1),
    progress: Callable[[int], None] | None = None,
) -> list[dict[str, Any]]:
    """:func:`prescribed_loads` at each mesh scale and towing speed, one row each."""
    out = []
    for speed in speeds_m_s:
        for s in scales:
            row = prescribed_loads(scale_mesh(cfg, s), speed_m_s=speed)
            out.append({"scale": s, "speed_m_s": speed, **row})
            if progress is not None:
                progress(1)
    return out
