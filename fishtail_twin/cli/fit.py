"""``fishtail-twin fit BAG --params KEY[,KEY...]``: identify config keys from a recording.

Keys in the syntax of ``sweep --set`` (``chain.stiffness_nm_per_rad*`` one factor on the
list, ``pump.lag_time_constant_s``, ``KEY[i]``). The twin runs driven by the recording's
input; ``scipy.optimize.least_squares`` fits the keys to its outputs, each weighted by
its noise level estimated from the data; the runs go out on the sweep's engine
(``--jobs`` local Dask workers, ``--scheduler`` a cluster, ``--jobs 1`` this process).
See :mod:`fishtail_twin.robot.fit` and docs/robot.md. Exit code: 0 done, 2 bad input (one
line: keys, topics, an unidentifiable parameter), 1 a run failed, 130 interrupted (what is
done is written), 3 the bag was damaged (fitted up to the damage).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from fishtail_twin.cli._common import print_json
from fishtail_twin.cli._robot import add_recording_arguments, load_inputs

COMMAND = "fit"
HELP = "fit config keys (sweep --set syntax) to a recording: values, standard errors, plot"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("bag", metavar="BAG", help="recording (bag directory or .mcap file)")
    parser.add_argument(
        "--params",
        required=True,
        metavar="KEY[,KEY...]",
        help="keys to fit: section.key (a real value), section.key[i], or section.key* (one "
        "factor on every element), e.g. 'chain.stiffness_nm_per_rad*,pump.lag_time_constant_s'",
    )
    add_recording_arguments(parser)
    parser.add_argument(
        "--channels",
        nargs="+",
        metavar="CH",
        help="fit these channels only (group.channel, e.g. joint_states.joint_4; default: all "
        "compared channels)",
    )
    engine = parser.add_mutually_exclusive_group()
    engine.add_argument(
        "--jobs", type=int, default=None, help="worker processes (default 2; 1: this process)"
    )
    engine.add_argument(
        "--scheduler", metavar="ADDR", help="run on an existing Dask cluster: tcp://HOST:PORT"
    )
    parser.add_argument(
        "--scheduler-timeout", type=float, default=10.0, metavar="S", help="to reach it (10)"
    )
    parser.add_argument("--numba-cache-dir", metavar="DIR", help="NUMBA_CACHE_DIR on workers")
    parser.add_argument(
        "--max-runs", type=int, default=40, metavar="N", help="residual evaluations at most (40)"
    )
    parser.add_argument(
        "--input-noise-runs",
        type=int,
        default=12,
        metavar="K",
        help="runs at the solution with more of the measured input's noise, for the share of "
        "the standard errors it makes (default 12; 0: none)",
    )
    parser.add_argument(
        "--out",
        metavar="DIR",
        default="out/fit",
        help="results (default out/fit): fit.json, "
        "fit.png, params/ (for --config), runs/ (finished runs, reused by a re-run)",
    )
    parser.add_argument("--no-cache", action="store_true", help="do not keep or reuse runs")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")


def _engine(args: argparse.Namespace) -> Any:
    from fishtail_twin.errors import InputError
    from fishtail_twin.sweep_engine import DaskEngine, SerialEngine

    if args.jobs is not None and args.jobs < 1:
        raise InputError(f"--jobs must be >= 1, got {args.jobs}")
    if not args.scheduler_timeout > 0:
        raise InputError(f"--scheduler-timeout must be > 0, got {args.scheduler_timeout:g}")
    if args.scheduler:
        return DaskEngine(
            scheduler=args.scheduler,
            connect_timeout_s=args.scheduler_timeout,
            workers_timeout_s=6 * args.scheduler_timeout,
            numba_cache_dir=args.numba_cache_dir,
        )
    jobs = 2 if args.jobs is None else args.jobs
    if jobs == 1:
        return SerialEngine()
    return DaskEngine(jobs=jobs, numba_cache_dir=args.numba_cache_dir)


class _Progress:
    """A tqdm counter of runs on a terminal, else one line per residual evaluation."""

    def __init__(self, quiet: bool, keys: list[str]):
        from tqdm import tqdm

        self.quiet, self.keys, self.t0 = quiet, keys, time.perf_counter()
        self.tty = sys.stderr.isatty()
        self.bar = tqdm(
            desc="fit", unit="run", file=sys.stderr, disable=quiet or not self.tty, smoothing=0
        )
        self.n = 0

    def say(self, text: str) -> None:
        if not self.quiet:
            self.bar.write(f"fit: {text}", file=sys.stderr)

    def on_run(self, outcome: dict) -> None:
        self.bar.update(1)

    def on_event(self, event: dict) -> None:
        if event["kind"] == "input_noise":
            self.say(
                f"{event['runs']} runs with more of the input's noise ({event['sigma']:.3g}) "
                "for its share of the standard errors"
            )
        if event["kind"] != "residual":
            return
        self.n += 1
        values = ", ".join(f"{k}={v:.6g}" for k, v in zip(self.keys, event["values"], strict=True))
        text = (
            f"evaluation {self.n}: cost {event['cost']:.6g} (best {event['best']:.6g}) "
            f"{values} [{time.perf_counter() - self.t0:.0f} s]"
        )
        if self.tty:
            self.bar.set_postfix_str(f"best cost {event['best']:.5g}")
        if not self.quiet:
            self.bar.write(f"fit: {text}", file=sys.stderr)

    def close(self) -> None:
        self.bar.close()


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.core.sweep_cache import ResultCache
    from fishtail_twin.errors import InputError
    from fishtail_twin.robot.fit import FitOptions, Runner, fit
    from fishtail_twin.robot.report import fit_summary, write_fit_plot, write_params_dir

    cfg, sensors, rec = load_inputs(args, args.bag)
    if args.max_runs < 2:
        raise InputError(f"--max-runs must be >= 2, got {args.max_runs}")
    if args.input_noise_runs < 0:
        raise InputError(f"--input-noise-runs must be >= 0, got {args.input_noise_runs}")
    engine = _engine(args)
    out = Path(args.out)
    keys = [k.strip() for k in args.params.split(",") if k.strip()]
    progress = _Progress(args.json, keys)
    engine.log = progress.say if hasattr(engine, "log") else None
    options = FitOptions(
        water=args.water,
        input=args.input,
        free=args.free,
        skip_s=args.skip,
        channels=args.channels,
        max_runs=args.max_runs,
        input_noise_runs=args.input_noise_runs,
    )
    with tempfile.TemporaryDirectory(prefix="fishtail_fit_") as scratch:
        cache = ResultCache(scratch if args.no_cache else out / "runs")
        try:
            with Runner(engine, cache, progress.on_run) as runner:
                result = fit(rec, cfg, sensors, args.params, options, runner, progress.on_event)
        except KeyboardInterrupt:
            progress.close()
            if not args.no_cache:
                print(
                    f"fishtail-twin fit: interrupted before a first result; the finished runs "
                    f"are in {out / 'runs'} (the same command reuses them)",
                    file=sys.stderr,
                )
            raise
        finally:
            progress.close()
    water = args.water or cfg.hydro.model
    params_dir = write_params_dir(result, cfg.directory, out / "params", args.bag)
    summary = fit_summary(result, args.bag, water, str(params_dir))
    plot = write_fit_plot(result, out / "fit.png", f"fit of {', '.join(keys)} to {args.bag}")
    summary["plot"] = str(plot)
    _write_json(out / "fit.json", summary)
    if args.json:
        print_json(summary)
    else:
        print("\n".join(summary_lines(summary)))
    for note in result.notes:
        print(f"fishtail-twin fit: note: {note}", file=sys.stderr)
    if result.interrupted:
        print("fishtail-twin fit: interrupted: wrote the best point so far", file=sys.stderr)
        return 130
    if rec.damage:
        print(f"fishtail-twin fit: the bag is damaged: {'; '.join(rec.damage)}", file=sys.stderr)
        return 3
    return 0


def _write_json(path: Path, obj: dict) -> None:
    import json

    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(obj, indent=2, allow_nan=False) + "\n")


def summary_lines(s: dict) -> list[str]:
    """The human-readable report of a :func:`~fishtail_twin.robot.report.fit_summary`."""
    chi2 = "n/a" if s["chi2_reduced"] is None else f"{s['chi2_reduced']:.3f}"
    lines = [
        f"fit to {s['bag']} ({s['water']} water, driven by the {s['input']['kind']} on "
        f"{s['input']['topic']}, {s['duration_s']:.2f} s): {s['message']}",
        f"  {s['runs']} twin runs ({s['cached_runs']} reused) in {s['wall_time_s']:.1f} s; "
        f"reduced chi-square {chi2}",
    ]
    se = s["std_error"] or {}
    white, noisy = s["std_error_white"] or {}, s["std_error_input_noise"] or {}
    for key, value in s["params"].items():
        err = se.get(key)
        pm = f" +- {err:.3g}" if err is not None else ""
        rel = f" ({100 * err / abs(value):.2g} %)" if err is not None and value else ""
        parts = ""
        if key in noisy:
            parts = f"; white {white[key]:.2g}, input noise {noisy[key]:.2g}"
        lines.append(f"  {key} = {value:.6g}{pm}{rel}  (start {s['start'][key]:.6g}{parts})")
    if s["correlation"] and len(s["params"]) > 1:
        keys = s["correlation"]["keys"]
        lines.append("  correlation:")
        for k, row in zip(keys, s["correlation"]["matrix"], strict=True):
            lines.append(f"    {' '.join(f'{v:+.3f}' for v in row)}  {k}")
    lines.append("  RMS of measured - twin, before -> after (noise level):")
    for ch, before in s["rms_before"].items():
        after, noise = s["rms_after"][ch], s["noise"][ch]
        lines.append(f"    {ch}: {before:.4g} -> {after:.4g} ({noise:.3g})")
    lines.append(f"  fitted params: {s['config_dir']} (use with --config); plot {s['plot']}")
    return lines
