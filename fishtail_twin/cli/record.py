"""``fishtail-twin record -o PATH [--topics T ...] [-a]``: record topics into an MCAP bag."""

from __future__ import annotations

import argparse

from fishtail_twin.cli._common import add_config_argument, print_json, stdout_to_stderr
from fishtail_twin.config import RECORDER_COMPRESSIONS, RECORDER_TIME_SOURCES
from fishtail_twin.errors import InputError

COMMAND = "record"
HELP = "record topics into a rosbag2-style MCAP bag until Ctrl-C (like ros2 bag record)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("-o", "--output", required=True, metavar="PATH", help="bag directory")
    parser.add_argument("--topics", nargs="+", default=[], metavar="T", help="topic names")
    parser.add_argument(
        "-a", "--all", action="store_true", help="every twin topic (namespace + /clock)"
    )
    parser.add_argument("--chunk-size", type=int, metavar="BYTES", help="MCAP chunk size")
    parser.add_argument("--compression", choices=RECORDER_COMPRESSIONS)
    parser.add_argument("--max-bag-size", type=int, metavar="BYTES", help="split past this size")
    parser.add_argument("--max-bag-duration", type=float, metavar="S", help="split past this span")
    parser.add_argument("--time-source", choices=RECORDER_TIME_SOURCES, help="log time clock")
    parser.add_argument("--node-name", default="recorder", help="recorder node name")
    parser.add_argument("--duration", type=float, metavar="S", help="stop after S wall seconds")
    parser.add_argument("--json", action="store_true", help="print a JSON summary at the end")
    add_config_argument(parser)


def run(args: argparse.Namespace) -> int:
    if not args.all and not args.topics:
        raise InputError("nothing to record: give --topics T ... or -a")
    from fishtail_twin.ros.recorder import record

    options = {
        "chunk_size_bytes": args.chunk_size,
        "compression": args.compression,
        "max_bag_size_bytes": args.max_bag_size,
        "max_bag_duration_s": args.max_bag_duration,
        "time_source": args.time_source,
    }
    with stdout_to_stderr(args.json):  # Fast DDS may log to stdout
        result = record(
            args.output,
            args.topics,
            all_topics=args.all,
            duration_s=args.duration,
            config_dir=args.config,
            node_name=args.node_name,
            **{k: v for k, v in options.items() if v is not None},
        )
    if args.json:
        print_json(result)
    else:
        print(
            f"recorded {result['messages']} messages on {len(result['topics'])} topics "
            f"to {result['path']}"
        )
    return 0
