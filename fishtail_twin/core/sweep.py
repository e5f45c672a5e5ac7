"""Parameter sweeps of the coupled twin in parallel processes, and the parabolic fit."""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context
from typing import Any

import numpy as np

from fishtail_twin.config import TwinConfig
from fishtail_twin.core.scenario import Case
from fishtail_twin.errors import InputError

__all__ = ["parse_list", "fit_parabola", "run_sweep"]


def parse_list(text: str, what: str) -> list[float]:
    """``"a,b,c"`` or ``"start:stop:step"`` (stop included when on the grid) as floats."""
    try:
        if ":" in text:
            parts = [float(x) for x in text.split(":")]
            if len(parts) != 3:
                raise ValueError
            start, stop, step = parts
            if step <= 0 or stop < start:
                raise InputError(
                    f"{what}: expected start:stop:step with step > 0 and "
                    f"stop >= start, got {text!r}"
                )
            n = int(math.floor((stop - start) / step + 1e-9)) + 1
            values = [start + i * step for i in range(n)]
        else:
            values = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise InputError(f"{what}: expected 'a,b,c' or 'start:stop:step', got {text!r}") from None
    if not values or not all(math.isfinite(v) for v in values):
        raise InputError(f"{what}: expected finite numbers, got {text!r}")
    return values


def fit_parabola(p: Sequence[float], y: Sequence[float]) -> dict[str, float]:
    """Least-squares fit y = a p^2 (through the origin); R^2 about the mean of y."""
    p = np.asarray(p, float)
    y = np.asarray(y, float)
    denom = float(np.sum(p**4))
    a = float(np.sum(y * p**2) / denom) if denom > 0 else 0.0
    ss_res = float(np.sum((y - a * p**2) ** 2))
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    return {"a_N_per_Pa2": a, "r2": 1.0 - ss_res / ss_tot if ss_tot > 0 else float("nan")}


def _init_worker(threads: int) -> None:
    # One numba thread per worker process: the jobs already fill the cores.
    os.environ["NUMBA_NUM_THREADS"] = str(threads)


def _run_one(cfg: TwinConfig, case: Case) -> dict[str, Any]:
    from fishtail_twin.core.scenario import run_case
    from fishtail_twin.output import wake_snapshot

    result = run_case(cfg, case)
    run_cfg = result.twin.cfg
    return {
        "pressure_Pa": run_cfg.pump.amplitude_pa,
        "frequency_Hz": run_cfg.pump.frequency_hz,
        **result.stats,
        "_record": result.record.arrays(),
        "_wake": wake_snapshot(result.twin.state.water),
    }


def run_cases(
    jobs_list: Sequence[tuple[TwinConfig, Case]],
    jobs: int = 2,
    progress: Callable[[int], None] | None = None,
) -> list[dict[str, Any]]:
    """Run (config, case) pairs, in ``jobs`` processes; rows in the input order.

    Each row holds the ``simulate --json`` keys, ``pressure_Pa``, ``frequency_Hz``,
    ``_record`` (the time-series arrays) and ``_wake`` (a wake snapshot or None).
    """
    if jobs <= 1 or len(jobs_list) <= 1:
        rows = []
        for cfg, case in jobs_list:
            rows.append(_run_one(cfg, case))
            if progress:
                progress(1)
        return rows
    threads = max(1, (os.cpu_count() or 1) // jobs)
    rows_by_index: dict[int, dict[str, Any]] = {}
    with ProcessPoolExecutor(
        max_workers=jobs,
        mp_context=get_context("spawn"),
        initializer=_init_worker,
        initargs=(threads,),
    ) as pool:
        futures = {pool.submit(_run_one, cfg, case): i for i, (cfg, case) in enumerate(jobs_list)}
        for fut in as_completed(futures):
            rows_by_index[futures[fut]] = fut.result()
            if progress:
                progress(1)
    return [rows_by_index[i] for i in range(len(jobs_list))]


def run_sweep(
    cfg: TwinConfig,
    pressures: Sequence[float],
    frequencies: Sequence[float],
    jobs: int = 2,
    progress: Callable[[int], None] | None = None,
    **case_kwargs: Any,
) -> list[dict[str, Any]]:
    """Run every (pressure, frequency) pair; rows sorted by frequency then pressure."""
    cases = [
        (cfg, Case(pressure_pa=p, frequency_hz=f, **case_kwargs))
        for f in frequencies
        for p in pressures
    ]
    return run_cases(cases, jobs=jobs, progress=progress)
