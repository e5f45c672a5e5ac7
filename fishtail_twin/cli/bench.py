"""``fishtail-twin bench SUITE``: run benchmarks and write them into BENCHMARKS.md.

The suites live in the repository's top-level ``benchmarks/`` package, which is not part
of the installed wheel (they need Ptera Software, ``benchmarks/requirements.txt``, and
the source tree). From a source checkout (an editable install, ``make bench``) the command
finds ``benchmarks/`` next to the ``fishtail_twin/`` package it runs from; from a wheel it
says so in one line (exit 2).
"""

from __future__ import annotations

import argparse
import importlib
import os
import platform
import sys
import time
from pathlib import Path

from fishtail_twin.errors import InputError

COMMAND = "bench"
HELP = (
    "run a benchmark suite (or all) and write it to out/BENCHMARKS.md (-o); "
    "suites: benchmarks/ of a source checkout"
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
    benchmarks = benchmarks_package()
    available = benchmarks.suites()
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
        benchmarks.update_benchmarks_file(Path(args.output), name, section + stamp)
        print(section)
    return 0


def benchmarks_package():
    """The ``benchmarks`` package of the source checkout this ``fishtail_twin`` runs from.

    Its root also goes on ``PYTHONPATH``, for the suites that time a child process.

    Raises:
        InputError: ``fishtail_twin`` is an installed wheel (no checkout around it).
    """
    root = Path(__file__).resolve().parents[2]
    if not (
        (root / "pyproject.toml").is_file() and (root / "benchmarks" / "__init__.py").is_file()
    ):
        raise InputError(
            "the benchmarks are not part of the installed package; run them from a source "
            "checkout: git clone the repository, then `make bench` there (or `pip install -e "
            ". -r benchmarks/requirements.txt` and `fishtail-twin bench`)"
        )
    if str(root) not in sys.path:
        sys.path.insert(0, str(root))
    paths = [str(root), *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep))]
    os.environ["PYTHONPATH"] = os.pathsep.join(dict.fromkeys(paths))
    return importlib.import_module("benchmarks")
