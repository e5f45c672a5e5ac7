"""``fishtail-twin sweep``: design studies over any config key, on Dask, cached and resumable.

The grid comes from ``--pressures`` (``pump.amplitude_pa``), ``--frequencies``
(``pump.frequency_hz``) and any number of ``--set KEY=VALUES`` (see
:mod:`fishtail_twin.core.sweep` for ``KEY[i]=`` and ``KEY*=``). Every case is validated
before anything runs. Cases run on a Dask ``LocalCluster`` (``--jobs``) or an existing
cluster (``--scheduler``); each finished case is cached at once under its key, so a re-run
computes only what is missing. Exit code: 0 all cases ran, 1 some failed, 2 bad input.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

from fishtail_twin.cli._common import print_json
from fishtail_twin.cli.simulate import add_case_arguments

if TYPE_CHECKING:
    from fishtail_twin.core.sweep import ParabolaFit

COMMAND = "sweep"
HELP = "design study: sweep any config keys (grid or --zip) on Dask, cached; fit T = a p^2"

#: Pressure and frequency axes of ``--pressures`` / ``--frequencies``.
PRESSURE_KEY, FREQUENCY_KEY = "pump.amplitude_pa", "pump.frequency_hz"
#: In ``--out``: the failed cases with their full specs and errors.
FAILED_FILE = "failed_cases.json"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--pressures", metavar="LIST", help="pump.amplitude_pa, Pa: 'a,b,c' or 'start:stop:step'"
    )
    parser.add_argument(
        "--frequencies", metavar="LIST", help="pump.frequency_hz, Hz (default: pump.yaml)"
    )
    parser.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="KEY=VALUES",
        help="sweep a config key: 'section.key=a,b,c' or '=start:stop:step'; list keys: "
        "'section.key[i]=...' (element i) or 'section.key*=0.8:1.2:0.1' (scale all); "
        "repeatable",
    )
    parser.add_argument(
        "--zip", action="store_true", help="pair the i-th values of every axis (no grid)"
    )
    parser.add_argument(
        "--swim",
        action="store_true",
        help="free-swimming cases (fishtail-twin swim; swim.yaml keys sweep with --set)",
    )
    engine = parser.add_mutually_exclusive_group()
    engine.add_argument(
        "--jobs", type=int, default=None, help="worker processes of a local Dask cluster (2)"
    )
    engine.add_argument(
        "--scheduler", metavar="ADDR", help="run on an existing Dask cluster: tcp://HOST:PORT"
    )
    parser.add_argument(
        "--scheduler-timeout",
        type=float,
        default=10.0,
        metavar="S",
        help="seconds to reach the scheduler (and 6x that for a first worker)",
    )
    cache = parser.add_mutually_exclusive_group()
    cache.add_argument(
        "--cache",
        metavar="DIR",
        default=None,
        help="case cache (default $FISHTAIL_CACHE_DIR or ~/.cache/fishtail_twin/sweep)",
    )
    cache.add_argument("--no-cache", action="store_true", help="compute every case afresh")
    parser.add_argument(
        "--numba-cache-dir", metavar="DIR", help="NUMBA_CACHE_DIR to set on every worker"
    )
    add_case_arguments(parser)


def build_axes(args: argparse.Namespace) -> list:
    """The sweep's axes from ``--set`` (in order), then frequencies, then pressures."""
    from fishtail_twin.core.sweep import Axis, parse_list, parse_set

    axes = [parse_set(text) for text in args.sets]
    if args.frequencies:
        values = tuple(parse_list(args.frequencies, "--frequencies"))
        axes.append(Axis(FREQUENCY_KEY, values, source=f"--frequencies {args.frequencies}"))
    if args.pressures:
        values = tuple(parse_list(args.pressures, "--pressures"))
        axes.append(Axis(PRESSURE_KEY, values, source=f"--pressures {args.pressures}"))
    return axes


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.config import load_config
    from fishtail_twin.core.scenario import Case
    from fishtail_twin.core.sweep import expand_cases
    from fishtail_twin.core.sweep_cache import ResultCache, default_cache_dir
    from fishtail_twin.errors import InputError

    cfg = load_config(args.config)
    axes = build_axes(args)
    options = Case(
        speed_m_s=args.speed,
        cycles=args.cycles,
        coupling=args.coupling,
        water=args.water,
        mode="swim" if args.swim else "clamped",
    )
    cases = expand_cases(cfg, axes, options, zipped=args.zip)
    if args.jobs is not None and args.jobs < 1:
        raise InputError(f"--jobs must be >= 1, got {args.jobs}")
    if not args.scheduler_timeout > 0:
        raise InputError(f"--scheduler-timeout must be > 0, got {args.scheduler_timeout:g}")
    with tempfile.TemporaryDirectory(prefix="fishtail_sweep_") as scratch:
        cache = ResultCache(scratch if args.no_cache else args.cache or default_cache_dir())
        result = _run_cases(args, cases, cache)
        rows = [tidy_row(c, result["entries"][c.index]) for c in cases]
        out = Path(args.out) if args.out else None
        files = write_outputs(out, rows, axes, cases, cache, args.zip) if out else []
    return _report(args, rows, axes, result, files, cache, swim=args.swim)


def _run_cases(args: argparse.Namespace, cases: list, cache: Any) -> dict:
    from fishtail_twin.sweep_engine import DaskEngine, execute

    engine = (
        DaskEngine(
            scheduler=args.scheduler,
            connect_timeout_s=args.scheduler_timeout,
            workers_timeout_s=6 * args.scheduler_timeout,
            numba_cache_dir=args.numba_cache_dir,
        )
        if args.scheduler
        else DaskEngine(jobs=args.jobs or 2, numba_cache_dir=args.numba_cache_dir)
    )
    quiet = args.json
    engine.log = lambda text: _say(quiet, f"sweep: {text}")
    if args.no_cache:
        kept = f"in {Path(args.out) / FAILED_FILE}" if args.out else "not kept (--no-cache)"
        where_failed = lambda key: kept  # noqa: E731
    else:
        where_failed = cache.failure_path
    progress = _Progress(len(cases), quiet, where_failed)
    try:
        with progress:
            return execute(cases, engine, cache, on_outcome=progress.on_outcome)
    except KeyboardInterrupt:
        if not args.no_cache:
            done = progress.n["done"] + progress.n["cached"]
            print(
                f"fishtail-twin sweep: {done} of {len(cases)} case(s) are in the cache "
                f"{cache.directory}; run the same command again to compute the rest",
                file=sys.stderr,
            )
        raise


def _say(quiet: bool, text: str) -> None:
    if not quiet:
        print(text, file=sys.stderr, flush=True)


class _Progress:
    """tqdm bar on a terminal (done / failed / cached, ETA), else one line per case."""

    def __init__(self, total: int, quiet: bool, where_failed: Any):
        self.total, self.quiet, self.tty = total, quiet, sys.stderr.isatty()
        self.where_failed = where_failed  # case key -> where its full config is kept
        self.n = {"done": 0, "failed": 0, "cached": 0}

    def __enter__(self) -> _Progress:
        from tqdm import tqdm

        self.bar = tqdm(
            total=self.total,
            desc="sweep",
            unit="case",
            file=sys.stderr,
            disable=self.quiet or not self.tty,
            smoothing=0,  # rate = cases computed / elapsed: the ETA over cases of mixed cost
        )
        return self

    def __exit__(self, *exc: object) -> None:
        self.bar.close()

    def on_outcome(self, case: Any, entry: dict, cached: bool) -> None:
        """``on_outcome`` of :func:`fishtail_twin.sweep_engine.execute`."""
        from tqdm import tqdm

        from fishtail_twin.core.sweep import format_inputs

        ok = entry["status"] == "ok"
        self.n["cached" if cached else "done" if ok else "failed"] += 1
        if not self.bar.disable:
            if cached:  # no work done now: counted in the rate, the ETA would lie
                self.bar.initial += 1
            self.bar.set_postfix(self.n, refresh=False)
            self.bar.update(1)
        where = format_inputs(case.inputs) or "defaults"
        if not ok:
            tqdm.write(
                f"sweep: case {case.index} failed ({where}): {entry['error']} "
                f"[full config: {self.where_failed(case.key)}]",
                file=sys.stderr,
            )
        elif not self.tty and not self.quiet and not cached:
            count = sum(self.n.values())
            t = entry.get("task_time_s") or 0.0
            print(
                f"sweep: [{count}/{self.total}] case {case.index} ok ({where}) "
                f"{t:.1f} s on {entry['worker']}",
                file=sys.stderr,
                flush=True,
            )


def tidy_row(case: Any, entry: dict) -> dict[str, Any]:
    """One table row: the swept inputs, the case's pump values, status and every output."""
    from fishtail_twin.core.sweep import RESULT_KEYS

    pump = case.spec["config"]["pump"]
    stats = entry.get("stats") or dict.fromkeys(RESULT_KEYS + ("wall_time_s", "real_time_factor"))
    thrust, power = stats.get("mean_thrust_n"), stats.get("mean_power_w")
    ratio = thrust / power if thrust is not None and power else None
    return {
        "case": case.index,
        **case.inputs,
        "pressure_pa": pump["amplitude_pa"],
        "frequency_hz": pump["frequency_hz"],
        "status": entry["status"],
        "error": entry.get("error"),
        **stats,
        "thrust_per_power_n_per_w": ratio,
        "task_time_s": entry.get("task_time_s"),
        "task_cpu_s": entry.get("task_cpu_s"),
        "worker": entry.get("worker"),
        "cached": entry.get("cached", False),
        "case_key": case.key,
        "code_version": case.spec["code_version"],
    }


def write_outputs(
    out: Path, rows: list[dict], axes: list, cases: list, cache: Any, zipped: bool = False
) -> list[Path]:
    """The table (Parquet + CSV), a plot per swept parameter, the paper's figures.

    In a ``zipped`` sweep the other swept columns move with the plotted one, so each plot
    is one line, not one line per combination of theirs."""
    from fishtail_twin import plots
    from fishtail_twin.output import write_table

    files = write_table(rows, out, "sweep")
    failed = [
        {"case": r["case"], "inputs": c.inputs, "error": r["error"], "spec": c.spec}
        for r, c in zip(rows, cases, strict=True)
        if r["status"] != "ok"
    ]
    if failed:
        path = out / FAILED_FILE
        path.write_text(json.dumps(failed, indent=1, allow_nan=False) + "\n")
        files.append(path)
    swept = [a.name for a in axes if len(set(a.values)) > 1]
    swim = is_swim(cases)
    kw = {}
    if swim:
        from fishtail_twin.plots_swim import SWIM_SWEEP_PANELS

        kw = {"panels": SWIM_SWEEP_PANELS}
    for name in swept:
        safe = name.replace("[", "_").replace("]", "").replace("*", "_scale")
        others = [] if zipped else [o for o in swept if o != name]
        path = out / f"sweep_{safe}.png"
        files.append(plots.plot_sweep_parameter(rows, name, others, path, **kw))
    if is_pressure_sweep(axes) and not swim:
        ok = [(r, c) for r, c in zip(rows, cases, strict=True) if r["status"] == "ok"]
        full = []
        for r, c in ok:
            record, wake = cache.arrays(c.key)
            full.append({**r, "_record": record, "_wake": wake})
        if full:
            f0 = full[0]["frequency_hz"]
            files += plots.write_paper_figures(out, full, _fit_at(full, f0), f0)
    return files


def is_swim(cases: list) -> bool:
    """Free-swimming cases (``--swim``)."""
    return any(c.spec["run"].get("mode") == "swim" for c in cases)


def is_pressure_sweep(axes: list) -> bool:
    """Pressures swept (or set), nothing but the frequency beside: the paper's study."""
    swept = {a.name for a in axes if len(set(a.values)) > 1}
    return PRESSURE_KEY in {a.name for a in axes} and swept <= {PRESSURE_KEY, FREQUENCY_KEY}


def _fit_at(rows: list[dict], f0: float) -> ParabolaFit:
    from fishtail_twin.core.sweep import fit_parabola

    at = [r for r in rows if r["frequency_hz"] == f0 and r.get("mean_thrust_n") is not None]
    return fit_parabola([r["pressure_pa"] for r in at], [r["mean_thrust_n"] for r in at])


def _report(args, rows, axes, result, files, cache, swim: bool = False) -> int:
    public = [{k: _json_value(v) for k, v in r.items()} for r in rows]
    counts = {k: result[k] for k in ("cached", "computed", "failed")}
    fit = None
    if is_pressure_sweep(axes) and not swim:
        ok = [r for r in rows if r["status"] == "ok"]
        fit = _fit_at(ok, ok[0]["frequency_hz"]) if len(ok) >= 2 else None
    failed = [r for r in rows if r["status"] != "ok"]
    if args.json:
        print_json(
            {
                "rows": public,
                "counts": {"cases": len(rows), **counts},
                "fit": fit and {k: _json_value(v) for k, v in fit.items()},
                "files": [str(f) for f in files],
                "cache": str(cache.directory) if not args.no_cache else None,
            }
        )
    else:
        _print_table(rows, [a.name for a in axes], swim)
        if fit:
            f0 = next(r for r in rows if r["status"] == "ok")["frequency_hz"]
            print(
                f"fit at {f0:g} Hz: T = a p^2 with a = {fit['a_n_per_pa2']:.4g} N/Pa^2, "
                f"R^2 = {fit['r2']:.4f}"
            )
        print(
            f"{len(rows)} case(s): {counts['computed']} computed, {counts['cached']} from the "
            f"cache, {counts['failed']} failed"
        )
        for f in files:
            print(f"wrote {f}")
    if failed:
        print(
            f"fishtail-twin sweep: {len(failed)} of {len(rows)} case(s) failed (see above)",
            file=sys.stderr,
        )
        return 1
    return 0


def _json_value(v: Any) -> Any:
    return None if isinstance(v, float) and not math.isfinite(v) else v


_CLAMPED_COLUMNS = [
    ("mean_thrust_n", "thrust [mN]", 1e3),
    ("mean_side_force_n", "side [mN]", 1e3),
    ("tip_amplitude_m", "tip [mm]", 1e3),
    ("mean_power_w", "power [mW]", 1e3),
    ("thrust_per_power_n_per_w", "T/P [N/W]", 1.0),
]
_SWIM_COLUMNS = [
    ("mean_speed_mps", "speed [mm/s]", 1e3),
    ("body_lengths_per_s", "BL/s", 1.0),
    ("strouhal", "St", 1.0),
    ("mean_yaw_rate_rad_s", "yaw [rad/s]", 1.0),
    ("thrust_drag_imbalance", "(T-D)/D", 1.0),
    ("cost_of_transport_J_per_kg_m", "COT [J/kg/m]", 1.0),
]


def _print_table(rows: list[dict], names: list[str], swim: bool = False) -> None:
    outputs = _SWIM_COLUMNS if swim else _CLAMPED_COLUMNS
    cols = [(n, n, "") for n in names] + outputs + [("task_time_s", "time [s]", 1.0)]

    def cell(r: dict, key: str, scale: Any) -> str:
        v = r.get(key)
        if v is None:
            return "-"
        if scale == "":
            return f"{v:g}" if isinstance(v, float) else str(v)
        return f"{v * scale:.4g}"

    table = [[h for _, h, _ in cols] + [""]]
    for r in rows:
        flag = "cached" if r["cached"] else "" if r["status"] == "ok" else "FAILED"
        table.append([cell(r, k, s) for k, _, s in cols] + [flag])
    widths = [max(len(line[i]) for line in table) for i in range(len(table[0]))]
    for line in table:
        print("  ".join(c.rjust(w) for c, w in zip(line, widths, strict=True)).rstrip())
