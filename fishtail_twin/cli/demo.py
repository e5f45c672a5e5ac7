"""``fishtail-twin demo``: the main job of ``make demo``.

It runs, in order, and writes everything under ``--out`` (default ``out/demo``):

1. the offline coupled twin (pump + chain + panel method) at four pump pressures, in
   parallel processes: Figs. 8-10 of the paper (forces against time, mean thrust against
   pressure with the a p^2 fit, the wake from above and from the side);
2. the ROS 2 twin launched as separate node processes in lockstep for a few seconds of sim
   time, recorded to an MCAP bag (``OUT/bag``), then the bag's summary and plot.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

from fishtail_twin.cli._common import add_config_argument

COMMAND = "demo"
HELP = "run the twin's demonstration (what `make demo` runs) and write its figures"

PRESSURES_PA = (75e3, 150e3, 225e3, 300e3)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_config_argument(parser)
    parser.add_argument("--out", default="out/demo", metavar="DIR", help="output directory")
    parser.add_argument("--cycles", type=float, default=5.0, help="pump cycles per offline run")
    parser.add_argument(
        "--duration", type=float, default=3.0, help="sim seconds of the launched ROS twin"
    )
    parser.add_argument("--jobs", type=int, default=2, help="parallel offline runs")


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from fishtail_twin.config import load_config
    from fishtail_twin.core.sweep import fit_parabola, run_sweep
    from fishtail_twin.errors import SimulationError
    from fishtail_twin.output import write_table
    from fishtail_twin.plots import write_paper_figures

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cfg = load_config(args.config)
    f = cfg.pump.frequency_hz

    print(
        f"[1/2] offline coupled twin, {len(PRESSURES_PA)} pressures x {args.cycles:g} cycles "
        f"at {f:g} Hz (water: {cfg.hydro.model}, {args.jobs} processes)",
        flush=True,
    )
    with tqdm(
        total=len(PRESSURES_PA),
        unit="run",
        file=sys.stderr,
        disable=not sys.stderr.isatty(),
        leave=False,
    ) as bar:
        rows = run_sweep(
            cfg, PRESSURES_PA, [f], jobs=args.jobs, progress=bar.update, cycles=args.cycles
        )
    fit = fit_parabola([r["pressure_pa"] for r in rows], [r["mean_thrust_n"] for r in rows])
    for r in rows:
        print(
            f"      {r['pressure_pa'] / 1e3:5.0f} kPa: mean thrust "
            f"{r['mean_thrust_n'] * 1e3:7.3f} mN, side-force amplitude "
            f"{r['side_force_amplitude_n'] * 1e3:7.2f} mN, tip amplitude "
            f"{r['tip_amplitude_m'] * 1e3:5.1f} mm, {r['real_time_factor']:.2f}x real time"
        )
    print(f"      fit T = a p^2: a = {fit['a_n_per_pa2']:.3g} N/Pa^2, R^2 = {fit['r2']:.4f}")
    table = [{k: v for k, v in r.items() if not k.startswith("_")} for r in rows]
    for path in write_table(table, out, "sweep") + write_paper_figures(out, rows, fit, f):
        print(f"      wrote {path}")

    from fishtail_twin.ros.launch import launch_twin

    bag = out / "bag"
    if bag.exists():
        shutil.rmtree(bag)  # the demo's own previous recording
    print(
        f"[2/2] ROS 2 twin: pump, dynamics, hydro and recorder processes, lockstep, "
        f"{args.duration:g} s of sim time, recorded to {bag}",
        flush=True,
    )
    result = launch_twin(args.config, args.duration, record=str(bag))
    if not result.ok:
        raise SimulationError(f"the launched twin failed: {result.message or result.failed_node}")
    print(
        f"      {result.steps} steps in {result.wall_time_s:.1f} s wall "
        f"({result.real_time_factor:.2f}x real time)"
    )
    from fishtail_twin.ros.bag.info import bag_info
    from fishtail_twin.ros.bag.plot import plot_bag

    info = bag_info(bag)
    n = sum(t["count"] for t in info["topics"])
    print(
        f"      recorded {n} messages on {len(info['topics'])} topics "
        f"over {info['duration_s']:.2f} s"
    )
    print(f"      wrote {plot_bag(bag, out / 'bag.png', cfg.topics)}")
    print(f"replay it with: fishtail-twin replay {bag} --clock")
    return 0
