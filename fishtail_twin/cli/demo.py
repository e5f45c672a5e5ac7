"""``fishtail-twin demo``: the main job of ``make demo``.

It runs, in order, and writes everything under ``--out`` (default ``out/demo``):

1. an offline run of the pump and the chain (no water), with its time-series plot.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from fishtail_twin.cli._common import add_config_argument

COMMAND = "demo"
HELP = "run the twin's demonstration (what `make demo` runs) and write its figures"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_config_argument(parser)
    parser.add_argument("--out", default="out/demo", metavar="DIR", help="output directory")


def run(args: argparse.Namespace) -> int:
    from fishtail_twin import plots
    from fishtail_twin.config import load_config
    from fishtail_twin.core.scenario import Case, run_case
    from fishtail_twin.output import write_csv

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cfg = load_config(args.config)
    print(
        f"[1/1] offline pump + chain (no water), {cfg.pump.amplitude_pa / 1e3:.0f} kPa, "
        f"{cfg.pump.frequency_hz:g} Hz, 4 cycles"
    )
    res = run_case(cfg, Case(cycles=4, water="none"))
    a = res.record.arrays()
    s = res.stats
    print(
        f"      tip amplitude {s['tip_amplitude_m'] * 1e3:.2f} mm (in air), "
        f"{s['steps']} steps, {s['real_time_factor']:.1f}x real time"
    )
    print(f"      wrote {write_csv(a, out / 'chain_in_air.csv')}")
    print(f"      wrote {plots.plot_tail_motion(a, out / 'chain_in_air.png')}")
    return 0
