"""Design-study sweeps: cases as pure data, their keys, and the case function.

A sweep is a list of axes (:mod:`fishtail_twin.core.sweep_axes`: ``--set KEY=VALUES``,
``--pressures`` = ``pump.amplitude_pa``, ``--frequencies`` = ``pump.frequency_hz``) that
expand to a full grid (the last axis varies fastest) or, zipped, to paired lists.

Each case is a *spec*: a plain, JSON-ready mapping that holds the case's **full** config
(every section as its ``ros__parameters`` mapping, :func:`fishtail_twin.config.to_params`),
the run options (cycles, coupling, water) and the code version. :func:`run_spec` is a pure
function of it: it rebuilds the config with :func:`fishtail_twin.config.from_params` (the
checks of ``fishtail-twin config``) and never reads the worker's files, so a worker on
another machine needs the code, not the params files. The case key is the SHA-256 of the
canonical JSON of the spec, so it changes with any config value and with the code.
"""

from __future__ import annotations

import copy
import hashlib
import importlib.metadata
import itertools
import json
import platform
import time
import traceback
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, TypedDict

import numpy as np

from fishtail_twin.config import CONFIG_FILES, TwinConfig, from_params, to_params
from fishtail_twin.core.scenario import Case, case_steps, transient_cycles
from fishtail_twin.core.sweep_axes import Axis, apply_axis, check_axis, parse_list, parse_set
from fishtail_twin.errors import ConfigError, InputError

__all__ = [
    "Axis",
    "SweepCase",
    "RESULT_KEYS",
    "parse_list",
    "parse_set",
    "expand_cases",
    "format_inputs",
    "spec_from_config",
    "config_from_spec",
    "case_key",
    "code_version",
    "run_spec",
    "run_task",
    "fit_parabola",
    "run_cases",
    "run_sweep",
]

#: The outputs that are a pure function of the spec (the determinism tests compare these).
RESULT_KEYS = (
    "mean_thrust_n",
    "thrust_amplitude_n",
    "thrust_2f_amplitude_n",
    "mean_side_force_n",
    "side_force_amplitude_n",
    "side_force_1f_amplitude_n",
    "tip_amplitude_m",
    "mean_power_w",
    "cycles_averaged",
    "cycles_dropped",
    "steps",
)


# --------------------------------------------------------------------------- cases
@dataclass(frozen=True)
class SweepCase:
    """One case: its swept values (column name -> value), spec and key."""

    index: int
    inputs: dict[str, Any]
    spec: dict[str, Any]
    key: str


def spec_from_config(cfg: TwinConfig, case: Case) -> dict[str, Any]:
    """The spec of ``case`` on ``cfg``: full config, run options and code version.

    ``case.pressure_pa`` / ``frequency_hz`` / ``speed_m_s`` / ``water`` (panel, standin) are
    moved into the config, so equal runs have equal specs whichever way they were asked.
    """
    from fishtail_twin.core.scenario import configure

    run_cfg = configure(cfg, case)
    config = {name: to_params(getattr(run_cfg, name)) for name in CONFIG_FILES}
    water = case.water
    if water in ("panel", "standin"):
        config["hydro"]["model"], water = water, None
    return {
        "config": config,
        "run": {
            "cycles": float(case.cycles),
            "coupling": case.coupling,
            "water": water,
            **({"mode": case.mode} if case.mode != "clamped" else {}),
        },
        "code_version": code_version(),
    }


def config_from_spec(spec: Mapping[str, Any]) -> TwinConfig:
    """Rebuild and check the case's config (raises ConfigError naming file and key)."""
    sections: dict[str, Any] = {}
    for name, (fname, _, cls) in CONFIG_FILES.items():
        try:
            sections[name] = from_params(cls, spec["config"][name])
        except ConfigError as exc:
            raise exc.in_file(fname) from None
    return TwinConfig(**sections)


def case_key(spec: Mapping[str, Any]) -> str:
    """SHA-256 (hex) of the spec's canonical JSON: config, run options, code version."""
    text = json.dumps(spec, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def expand_cases(
    base: TwinConfig, axes: Sequence[Axis], run: Case, zipped: bool = False
) -> list[SweepCase]:
    """Every case of the sweep, each validated; raises InputError on the first bad one.

    Args:
        base: the config the axes change.
        axes: the swept keys; a full grid (last axis fastest) unless ``zipped``.
        run: cycles, coupling and water of every case (its pressure etc. are ignored).
        zipped: pair the i-th values of every axis (all axes must have equal lengths).
    """
    base_spec = spec_from_config(base, run)
    for axis in axes:
        check_axis(base_spec["config"], axis)
    names = [a.name for a in axes]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise InputError(f"{sorted(dup)[0]} is swept twice; give each key once")
    if zipped:
        lengths = [(a.source or a.name, len(a.values)) for a in axes]
        if len({n for _, n in lengths}) > 1:
            raise InputError(
                "--zip needs lists of equal length; got "
                + ", ".join(f"{n} values for {s}" for s, n in lengths)
            )
        combos = list(zip(*(a.values for a in axes), strict=True)) if axes else [()]
    else:
        combos = list(itertools.product(*(a.values for a in axes)))
    cases = []
    for i, combo in enumerate(combos):
        spec = copy.deepcopy(base_spec)
        for axis, value in zip(axes, combo, strict=True):
            apply_axis(spec["config"], axis, value)
        inputs = dict(zip(names, combo, strict=True))
        cfg = _validate(spec, axes, inputs)
        # the checked values (200000 -> 200000.0), so equal configs get equal keys
        spec["config"] = {name: to_params(getattr(cfg, name)) for name in CONFIG_FILES}
        cases.append(SweepCase(i, inputs, spec, case_key(spec)))
    return cases


def _validate(spec: dict, axes: Sequence[Axis], inputs: dict) -> TwinConfig:
    """The checks of ``fishtail-twin config`` on one case, and its cycles against its ramp."""
    try:
        cfg = config_from_spec(spec)
    except ConfigError as exc:
        raise InputError(_blame(exc, axes, inputs)) from None
    need = transient_cycles(cfg) + 1
    if spec["run"]["cycles"] < need:
        raise InputError(
            f"--cycles must be at least {need} for pump.ramp_cycles = "
            f"{cfg.pump.ramp_cycles:g}: {need - 1} start-up cycle(s) are dropped and at "
            "least one whole cycle is averaged"
        )
    case_steps(cfg, Case(cycles=spec["run"]["cycles"]))  # finite, at most MAX_STEPS steps
    if spec["run"].get("mode") == "swim":
        from fishtail_twin.core.swim.scenario import check_swim_case

        check_swim_case(cfg, Case(cycles=spec["run"]["cycles"], coupling=spec["run"]["coupling"]))
    return cfg


def _blame(exc: ConfigError, axes: Sequence[Axis], inputs: dict) -> str:
    """An error message that names the option and value a config error comes from."""
    section = next(
        (s for s, (fname, _, _) in CONFIG_FILES.items() if exc.file and exc.file.endswith(fname)),
        None,
    )
    field = (exc.key or "").split(".")[0]
    for axis in axes:
        if axis.section == section and axis.path[0] == field:
            swept = {a.name for a in axes if a is not axis and len(a.values) > 1}
            others = {k: v for k, v in inputs.items() if k in swept}
            extra = f" (with {format_inputs(others)})" if others else ""
            return f"{axis.source}: value {inputs[axis.name]!r}{extra}: {exc}"
    return f"case {format_inputs(inputs) or '(defaults)'}: {exc}"


def format_inputs(inputs: Mapping[str, Any]) -> str:
    """``key=value, ...`` of a case's swept values, for messages."""
    return ", ".join(f"{k}={_fmt(v)}" for k, v in inputs.items())


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:g}"
    return repr(v) if isinstance(v, str) else str(v)


# --------------------------------------------------------------------------- the case
#: Sources whose bytes make up the code version: everything a case's numbers depend on.
_CODE_FILES = ("core/**/*.py", "config/*.py", "errors.py", "output.py")
_LIBRARIES = ("numpy", "scipy", "numba", "llvmlite")


@lru_cache(maxsize=1)
def code_version() -> str:
    """``<package version>+<12 hex>``: a digest of the physics sources and library versions.

    Any edit of ``fishtail_twin/core``, ``config/``, ``errors.py`` or ``output.py``, or a
    different Python, NumPy, SciPy or numba, gives another version (and other case keys).
    """
    from fishtail_twin import __version__

    root = Path(__file__).resolve().parent.parent
    digest = hashlib.sha256()
    files = sorted({p for pattern in _CODE_FILES for p in root.glob(pattern)})
    for path in files:
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    libs = [platform.python_version()] + [importlib.metadata.version(n) for n in _LIBRARIES]
    digest.update(" ".join(libs).encode())
    return f"{__version__}+{digest.hexdigest()[:12]}"


def run_task(
    spec: Mapping[str, Any], work: Callable[[], dict[str, Any]], what: str = "sweep"
) -> dict[str, Any]:
    """``work()`` as the outcome of a task on ``spec`` (never raises for a failing one):
    ``status`` "ok" and what ``work`` returned, or "failed" with ``error`` (one line) and
    ``traceback``; and ``task_time_s``, ``task_cpu_s`` (wall and CPU time of the process).
    A spec made with another code version fails (the worker's install differs; ``what``
    names the client's command in the message)."""
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        here = code_version()
        if spec["code_version"] != here:
            raise InputError(
                f"this worker runs fishtail_twin code {here}, the {what} was made with "
                f"{spec['code_version']}: install the same commit and libraries everywhere"
            )
        out: dict[str, Any] = {"status": "ok", **work()}
    except Exception as exc:  # a failing case is a result; the sweep goes on
        out = {
            "status": "failed",
            "error": f"{type(exc).__name__}: {exc}".splitlines()[0],
            "traceback": traceback.format_exc(limit=8),
        }
    out["task_time_s"] = time.perf_counter() - t0
    out["task_cpu_s"] = time.process_time() - c0  # < task_time_s when the CPU is shared
    return out


def run_spec(spec: Mapping[str, Any]) -> dict[str, Any]:
    """Run one case; a pure function of ``spec`` (never raises for a failing case).

    Returns:
        ``status`` ("ok" or "failed"), ``stats`` (the ``simulate --json`` keys), ``record``
        (time-series arrays), ``wake`` (wake snapshot or None), ``task_time_s`` and
        ``task_cpu_s`` (this call: wall and CPU time of the process), and for a failure
        ``error`` (one line) and ``traceback`` (:func:`run_task`).
    """
    from fishtail_twin.core.scenario import run_case
    from fishtail_twin.output import wake_snapshot

    def work() -> dict[str, Any]:
        cfg = config_from_spec(spec)
        run = spec["run"]
        case = Case(
            cycles=run["cycles"],
            coupling=run["coupling"],
            water=run["water"],
            mode=run.get("mode", "clamped"),
        )
        result = run_case(cfg, case)
        return {
            "stats": dict(result.stats),
            "record": result.record.arrays(),
            "wake": wake_snapshot(result.twin.state.water),
        }

    return run_task(spec, work)


# --------------------------------------------------------------------------- the T = a p^2 fit
class ParabolaFit(TypedDict):
    """T = a p^2: ``a_n_per_pa2`` in N/Pa^2, and R^2 about the mean."""

    a_n_per_pa2: float
    r2: float


def fit_parabola(p: Sequence[float], y: Sequence[float]) -> ParabolaFit:
    """Least-squares fit y = a p^2 (through the origin); R^2 about the mean of y."""
    pa = np.asarray(p, float)
    ya = np.asarray(y, float)
    denom = float(np.sum(pa**4))
    a = float(np.sum(ya * pa**2) / denom) if denom > 0 else 0.0
    ss_res = float(np.sum((ya - a * pa**2) ** 2))
    ss_tot = float(np.sum((ya - ya.mean()) ** 2))
    return ParabolaFit(a_n_per_pa2=a, r2=1.0 - ss_res / ss_tot if ss_tot > 0 else float("nan"))


# --------------------------------------------------------------------------- library API
def run_cases(
    jobs_list: Sequence[tuple[TwinConfig, Case]],
    jobs: int = 2,
    progress: Callable[[int], None] | None = None,
) -> list[dict[str, Any]]:
    """Run (config, case) pairs: in this process (``jobs`` 1) or on a Dask LocalCluster.

    Rows come in the input order, each with the ``simulate --json`` keys, ``pressure_pa``,
    ``frequency_hz``, ``_record`` (time-series arrays) and ``_wake`` (snapshot or None).
    The first failing case raises :class:`~fishtail_twin.errors.SimulationError`. Every
    case is checked (:func:`~fishtail_twin.core.scenario.case_steps`) before any runs.
    """
    from fishtail_twin.core.scenario import configure
    from fishtail_twin.errors import SimulationError
    from fishtail_twin.sweep_engine import DaskEngine, SerialEngine

    for cfg, case in jobs_list:
        case_steps(configure(cfg, case), case)

    specs = [spec_from_config(cfg, case) for cfg, case in jobs_list]
    engine = SerialEngine() if jobs <= 1 or len(specs) <= 1 else DaskEngine(jobs=jobs)
    outcomes: dict[int, dict[str, Any]] = {}
    with engine:
        if hasattr(engine, "prepare"):
            engine.prepare(specs)  # numba warm-up on the workers, outside the cases' times
        for i, outcome in engine.run(specs):
            if outcome["status"] != "ok":
                raise SimulationError(outcome["error"])
            outcomes[i] = outcome
            if progress:
                progress(1)
    rows = []
    for i, spec in enumerate(specs):
        pump = spec["config"]["pump"]
        o = outcomes[i]
        rows.append(
            {
                "pressure_pa": pump["amplitude_pa"],
                "frequency_hz": pump["frequency_hz"],
                **o["stats"],
                "_record": o["record"],
                "_wake": o["wake"],
            }
        )
    return rows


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
