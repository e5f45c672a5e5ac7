"""Parameter studies of the coupled twin: numerical convergence, towing speed, frequency.

Each study is a list of (label, value, config) cases; :func:`run_study` runs them through
:func:`fishtail_twin.core.sweep.run_cases` and returns rows with the change in mean thrust
relative to the previous, coarser level.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

from fishtail_twin.config import TwinConfig
from fishtail_twin.core.scenario import Case
from fishtail_twin.core.sweep import run_cases

__all__ = ["STUDIES", "scale_mesh", "study_cases", "run_study"]

_MESH_COUNTS = (
    "body_panels_axial",
    "tail_panels_per_link",
    "fin_root_panels",
    "fin_panels_chordwise",
    "fin_panels_spanwise",
)


def scale_mesh(cfg: TwinConfig, factor: float) -> TwinConfig:
    """Every panel count of hydro.yaml times ``factor`` (rounded, at least 1).

    The sections' count around follows ``fin_panels_spanwise`` (2 x it + 4), so it scales
    with it.
    """
    changes: dict[str, Any] = {}
    for name in _MESH_COUNTS:
        changes[name] = max(1, round(getattr(cfg.hydro, name) * factor))
    return dataclasses.replace(cfg, hydro=dataclasses.replace(cfg.hydro, **changes))


def _with_steps_per_cycle(cfg: TwinConfig, n: int) -> TwinConfig:
    """n steps per pump cycle, with the wake rows scaled so the wake keeps its age span."""
    dt = 1.0 / (cfg.pump.frequency_hz * n)
    rows = max(1, round(cfg.hydro.wake_max_rows * n / _steps_per_cycle(cfg)))
    return dataclasses.replace(
        cfg,
        chain=dataclasses.replace(cfg.chain, dt_s=dt),
        hydro=dataclasses.replace(cfg.hydro, wake_max_rows=rows),
    )


def _with_wake_rows(cfg: TwinConfig, rows: int) -> TwinConfig:
    return dataclasses.replace(cfg, hydro=dataclasses.replace(cfg.hydro, wake_max_rows=rows))


def _steps_per_cycle(cfg: TwinConfig) -> int:
    return round(1.0 / (cfg.pump.frequency_hz * cfg.chain.dt_s))


def study_cases(cfg: TwinConfig, study: str) -> list[tuple[str, float, TwinConfig, Case]]:
    """(parameter, value, config, case) tuples of one study, coarse to fine."""
    n0 = _steps_per_cycle(cfg)
    w0 = cfg.hydro.wake_max_rows
    if study == "mesh":
        return [("mesh scale", f, scale_mesh(cfg, f), Case()) for f in (0.5, 0.75, 1.0, 1.5, 2.0)]
    if study == "steps":
        return [
            ("steps per cycle", n, _with_steps_per_cycle(cfg, n), Case())
            for n in sorted({n0 // 2, n0, 2 * n0})
        ]
    if study == "wake":
        return [
            ("wake rows kept", r, _with_wake_rows(cfg, r), Case())
            for r in sorted({w0 // 2, w0, 2 * w0, 4 * w0})
        ]
    if study == "towed":
        return [("towing speed [m/s]", u, cfg, Case(speed_m_s=u)) for u in (0.0, 0.05, 0.1, 0.2)]
    if study == "frequency":
        return [
            ("frequency [Hz]", f, cfg, Case(frequency_hz=f)) for f in (0.5, 0.75, 1.0, 1.5, 2.0)
        ]
    raise ValueError(study)


STUDIES = ("mesh", "steps", "wake", "towed", "frequency")


def run_study(
    cfg: TwinConfig,
    study: str,
    cycles: float,
    jobs: int = 2,
    progress: Callable[[int], None] | None = None,
    mode: str = "clamped",
) -> list[dict[str, Any]]:
    """Run a study; each row adds ``parameter``, ``value`` and ``change_vs_previous`` (of
    the mean thrust, or of the swimming speed for ``mode="swim"``)."""
    cases = study_cases(cfg, study)
    pairs = [(c, dataclasses.replace(case, cycles=cycles, mode=mode)) for _, _, c, case in cases]
    rows = run_cases(pairs, jobs=jobs, progress=progress)
    key = "mean_speed_mps" if mode == "swim" else "mean_thrust_n"
    prev = None
    for (param, value, _, _), row in zip(cases, rows, strict=True):
        row["parameter"], row["value"] = param, value
        t = row[key]
        row["change_vs_previous"] = (t - prev) / abs(t) if prev is not None and t else None
        prev = t
    return rows
