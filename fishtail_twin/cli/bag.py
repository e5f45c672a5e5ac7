"""``fishtail-twin bag info|plot|export|recover PATH``: inspect and repair recordings."""

from __future__ import annotations

import argparse

from fishtail_twin.cli._common import add_config_argument, print_json

COMMAND = "bag"
HELP = "inspect, plot, export (CSV) or recover an MCAP recording"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="bag_command", metavar="ACTION", required=True)
    p = sub.add_parser("info", help="topics, types, counts, duration, rates, compression")
    p.add_argument("path", help="bag directory or .mcap file")
    p.add_argument("--json", action="store_true", help="print JSON")
    p = sub.add_parser("plot", help="pressure, joint angles, thrust and side force vs time")
    p.add_argument("path")
    p.add_argument("-o", "--output", required=True, metavar="FIG.png")
    add_config_argument(p)
    p = sub.add_parser("export", help="one CSV per topic with flattened numeric fields")
    p.add_argument("path")
    p.add_argument("--csv", required=True, metavar="DIR", help="output directory")
    p = sub.add_parser(
        "recover",
        help="copy the readable part of a bag left unfinished (SIGKILL) into a new, indexed "
        "bag beside it (the original is kept as it is)",
    )
    p.add_argument("path")
    p.add_argument(
        "-o", "--output", metavar="PATH", help="the new bag (default: NAME_recovered beside it)"
    )
    p.add_argument("--json", action="store_true", help="print JSON")


def _bar(path: str, desc: str, quiet: bool):
    """Progress bar over the bag's messages (stderr; off for --json or without a TTY)."""
    from fishtail_twin.cli.simulate import progress_bar
    from fishtail_twin.ros.bag.reader import BagReader

    total = sum(t.count for t in BagReader(path).topics().values())
    return progress_bar(total, desc, quiet)


def run(args: argparse.Namespace) -> int:
    if args.bag_command == "info":
        from fishtail_twin.ros.bag.info import bag_info, format_info

        info = bag_info(args.path)
        if args.json:
            print_json(info)
        else:
            print(format_info(info))
        return 0
    if args.bag_command == "plot":
        from fishtail_twin.config import load_config
        from fishtail_twin.ros.bag.plot import plot_bag

        out = plot_bag(args.path, args.output, load_config(args.config).topics)
        print(f"wrote {out}")
        return 0
    if args.bag_command == "export":
        from fishtail_twin.ros.bag.errors import TruncatedBagError
        from fishtail_twin.ros.bag.export import export_csv

        with _bar(args.path, "export", False) as bar:
            result = export_csv(args.path, args.csv, progress=bar.update)
        for topic, file in result["files"].items():
            print(f"{file}: {result['rows'][topic]} rows ({topic})")
        if result["damage"]:
            n = sum(result["rows"].values())
            raise TruncatedBagError(
                "; ".join(result["damage"])
                + f"; exported the readable part only: {n} messages"
                + (f" into {args.csv}" if n else "")
            )
        return 0
    from fishtail_twin.ros.bag.recover import recover_bag

    with _bar(args.path, "recover", args.json) as bar:
        result = recover_bag(args.path, args.output, progress=bar.update)
    if args.json:
        print_json(result)
    elif not result["recovered"]:
        print(f"{args.path}: every file is complete and indexed; nothing to recover")
    else:
        print(
            f"recovered {result['messages']} messages into {result['path']} "
            f"(the original {result['source']} is kept unchanged)"
        )
        for d in result["damage"]:
            print(f"  dropped the unreadable rest: {d}")
    return 0
