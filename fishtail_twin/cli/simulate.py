"""``fishtail-twin simulate``: one offline coupled run (no ROS)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from fishtail_twin.cli._common import add_config_argument, print_json

COMMAND = "simulate"
HELP = "run the coupled twin offline (pump + chain + panel method) and report cycle statistics"


def add_case_arguments(parser: argparse.ArgumentParser) -> None:
    """Options shared by ``simulate`` and ``sweep``."""
    add_config_argument(parser)
    parser.add_argument("--cycles", type=float, default=6.0, help="pump cycles (default 6)")
    parser.add_argument(
        "--speed",
        type=float,
        default=None,
        metavar="U",
        help="towing speed, m/s (default: hydro.yaml, 0 = still water)",
    )
    parser.add_argument(
        "--water",
        choices=("panel", "standin", "none"),
        default=None,
        help="water model (default: hydro.yaml 'model')",
    )
    parser.add_argument(
        "--coupling",
        choices=("added_mass", "lagged", "strong"),
        default="added_mass",
        help="FSI coupling scheme",
    )
    parser.add_argument(
        "--out", metavar="DIR", default=None, help="write the CSV time series and plots here"
    )
    parser.add_argument("--json", action="store_true", help="print the statistics as JSON")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--pressure",
        type=float,
        default=None,
        metavar="PA",
        help="pump pressure amplitude, Pa (default: pump.yaml)",
    )
    parser.add_argument(
        "--frequency",
        type=float,
        default=None,
        metavar="HZ",
        help="pump frequency, Hz (default: pump.yaml)",
    )
    add_case_arguments(parser)
    parser.add_argument(
        "--plot", action="store_true", help="write the plots (into --out, default ./out)"
    )


def progress_bar(total: int, desc: str, quiet: bool):
    """A tqdm bar on stderr, off for --json or when stderr is not a terminal."""
    from tqdm import tqdm

    return tqdm(
        total=total,
        desc=desc,
        unit="step",
        disable=quiet or not sys.stderr.isatty(),
        file=sys.stderr,
        leave=False,
    )


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.config import load_config
    from fishtail_twin.core.scenario import Case, case_steps, configure, run_case
    from fishtail_twin.output import wake_snapshot, write_csv

    cfg = load_config(args.config)
    case = Case(args.pressure, args.frequency, args.speed, args.cycles, args.coupling, args.water)
    run_cfg = configure(cfg, case)
    steps = case_steps(run_cfg, case)  # refuses absurd --cycles before anything runs
    with progress_bar(steps, "simulate", args.json) as bar:
        result = run_case(cfg, case, progress=bar.update)
    stats = result.stats
    out = Path(args.out) if args.out else (Path("out") if args.plot else None)
    files = []
    if out is not None:
        from fishtail_twin import plots

        out.mkdir(parents=True, exist_ok=True)
        a = result.record.arrays()
        files.append(write_csv(a, out / "timeseries.csv"))
        files.append(plots.plot_tail_motion(a, out / "tail_motion.png"))
        files.append(
            plots.plot_forces_vs_time([(run_cfg.pump.amplitude_pa, a)], out / "forces.png")
        )
        snap = wake_snapshot(result.twin.state.water)
        if snap is not None:
            label = f"{run_cfg.pump.amplitude_pa / 1e3:.0f} kPa"
            files.append(plots.plot_wake([(label, *snap)], out / "wake.png"))
    if args.json:
        print_json({**stats, "files": [str(f) for f in files]})
        return 0
    p = run_cfg.pump
    print(
        f"{p.amplitude_pa / 1e3:.0f} kPa, {p.frequency_hz:g} Hz, "
        f"U = {run_cfg.hydro.free_stream_speed_m_s:g} m/s, "
        f"water: {case.water or run_cfg.hydro.model}, "
        f"coupling: {case.coupling}"
    )
    print(
        f"  statistics over {stats['cycles_averaged']:.0f} cycle(s) after dropping "
        f"{stats['cycles_dropped']:.0f} start-up cycle(s)"
    )
    print(
        f"  mean thrust      {stats['mean_thrust_n'] * 1e3:9.3f} mN"
        f"   (amplitude {stats['thrust_amplitude_n'] * 1e3:.3f} mN, "
        f"2f harmonic {stats['thrust_2f_amplitude_n'] * 1e3:.3f} mN)"
    )
    print(
        f"  mean side force  {stats['mean_side_force_n'] * 1e3:9.3f} mN"
        f"   (amplitude {stats['side_force_amplitude_n'] * 1e3:.3f} mN, "
        f"1f harmonic {stats['side_force_1f_amplitude_n'] * 1e3:.3f} mN)"
    )
    print(f"  tip amplitude    {stats['tip_amplitude_m'] * 1e3:9.2f} mm")
    print(f"  mean power       {stats['mean_power_w'] * 1e3:9.3f} mW")
    print(
        f"  {stats['steps']} steps in {stats['wall_time_s']:.2f} s wall "
        f"({stats['real_time_factor']:.2f}x real time)"
    )
    for f in files:
        print(f"  wrote {f}")
    return 0
