"""``fishtail-twin bench SUITE``: run benchmarks and write them into BENCHMARKS.md."""

from __future__ import annotations

import argparse
import platform
import time
from pathlib import Path

from fishtail_twin.errors import InputError

COMMAND = "bench"
HELP = (
    "run a benchmark suite (or all) and write it to out/BENCHMARKS.md (-o); "
    "suites: fishtail_twin/bench/"
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("suite", nargs="?", default="all", help="suite name, or 'all'")
    parser.add_argument("--quick", action="store_true", help="fewer repetitions (smoke run)")
    parser.add_argument(
        "-o",
        "--output",
        default="out/BENCHMARKS.md",
        help="Markdown file to update (default out/BENCHMARKS.md; `make bench` updates the "
        "committed BENCHMARKS.md)",
    )


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.bench import suites, update_benchmarks_file

    available = suites()
    names = list(available) if args.suite == "all" else [args.suite]
    for name in names:
        if name not in available:
            raise InputError(f"unknown suite {name!r}; expected one of {sorted(available)}")
    for name in names:
        print(f"== bench {name}", flush=True)
        t0 = time.perf_counter()
        section = available[name].run(quick=args.quick)
        stamp = (
            f"\n\n_{time.strftime('%Y-%m-%d')}, {platform.node() or 'host'}, "
            f"Python {platform.python_version()}, {time.perf_counter() - t0:.0f} s for the suite._"
        )
        Path(args.output).parent.mkdir(parents=True, exist_ok=True)
        update_benchmarks_file(Path(args.output), name, section + stamp)
        print(section)
    return 0
