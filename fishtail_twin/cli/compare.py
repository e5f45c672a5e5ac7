"""``fishtail-twin compare BAG [BAG2 | --twin]``: how far apart two recordings, or a
recording and the twin re-run on its input, are: RMS and peak error and phase lag per
channel (:mod:`fishtail_twin.robot.compare`)."""

from __future__ import annotations

import argparse
import sys

from fishtail_twin.cli._common import print_json
from fishtail_twin.cli._robot import add_map_argument, add_recording_arguments, load_inputs

COMMAND = "compare"
HELP = "compare a recording with another or with the twin: RMS, peak error, phase lag"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("bag", metavar="BAG", help="the reference recording (the robot's)")
    other = parser.add_mutually_exclusive_group(required=True)
    other.add_argument("bag2", metavar="BAG2", nargs="?", help="a second recording")
    other.add_argument(
        "--twin", action="store_true", help="the twin (--config) re-run on BAG's input"
    )
    add_recording_arguments(parser)
    add_map_argument(parser, "--map2", "--map for BAG2")
    parser.add_argument(
        "--align",
        choices=("stamps", "start", "input"),
        default="stamps",
        help="two recordings: on their stamps (default), each from its start, or by "
        "cross-correlating their inputs",
    )
    parser.add_argument(
        "--topics", nargs="+", metavar="T", help="compare these only (names or BAG's topics)"
    )
    parser.add_argument("--plot", metavar="FIG.png", help="write a figure of every channel")
    parser.add_argument("--json", action="store_true", help="print the metrics as JSON")


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.robot.compare import compare_twin, compare_two
    from fishtail_twin.robot.recording import parse_map, read_recording
    from fishtail_twin.robot.report import finite

    cfg, sensors, rec = load_inputs(args, args.bag)
    if args.twin and not args.json:
        water = args.water or cfg.hydro.model
        print(
            f"compare: re-running the twin ({water} water) on {args.bag}'s input", file=sys.stderr
        )
    if args.twin:
        result = compare_twin(
            rec, cfg, sensors, args.input, args.free, args.water, args.skip, args.topics
        )
        other, damage = "the twin", rec.damage
    else:
        rec2 = read_recording(
            args.bag2, sensors, cfg.topics, cfg.chain.n_joints, parse_map(args.map2)
        )
        result = compare_two(rec, rec2, args.align, args.topics)
        other, damage = args.bag2, rec.damage + rec2.damage
    summary = finite(
        {
            "reference": args.bag,
            "other": other,
            "offset_s": result.offset_s,
            "window_s": list(result.window_s),
            "channels": result.metrics,
        }
    )
    if args.plot:
        from fishtail_twin.plots_robot import plot_channels

        names = list(result.metrics)
        path = plot_channels(
            args.plot,
            names,
            result.first,
            [(other, result.second, "C3-")],
            f"{other} against {args.bag}",
            measured_label=args.bag,
        )
        summary["plot"] = str(path)
    if args.json:
        print_json(summary)
    else:
        print("\n".join(summary_lines(summary)))
    if damage:
        print(f"fishtail-twin compare: damaged: {'; '.join(damage)}", file=sys.stderr)
        return 3
    return 0


def summary_lines(s: dict) -> list[str]:
    """The table of a comparison."""
    lo, hi = s["window_s"]
    lines = [
        f"{s['other']} against {s['reference']}: {hi - lo:.2f} s compared"
        + (f" (BAG2 shifted by {s['offset_s']:+.4f} s)" if s["offset_s"] else ""),
        f"  {'channel':28s} {'RMS error':>11s} {'peak error':>11s} {'rel. RMS':>9s} "
        f"{'f0 [Hz]':>8s} {'lag [ms]':>9s} {'lag [deg]':>9s}",
    ]

    def num(v, fmt):
        return format(v, fmt) if v is not None else "n/a"

    for name, m in s["channels"].items():
        rel = m["relative_rms_error"]
        lag = None if m["phase_lag_s"] is None else 1e3 * m["phase_lag_s"]
        lines.append(
            f"  {name:28s} {m['rms_error']:11.4g} {m['peak_error']:11.4g} "
            f"{num(None if rel is None else 100 * rel, '8.2f')}% {num(m['frequency_hz'], '8.3f')} "
            f"{num(lag, '9.2f')} {num(m['phase_lag_deg'], '9.2f')}"
        )
    if "plot" in s:
        lines.append(f"  plot: {s['plot']}")
    return lines
