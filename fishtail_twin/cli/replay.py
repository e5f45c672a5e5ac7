"""``fishtail-twin replay PATH [-r RATE] [-l] [--clock] ...``: republish a recording."""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING

from fishtail_twin.cli._common import print_json, stdout_to_stderr
from fishtail_twin.cli._foxglove import add_foxglove_arguments, print_foxglove_url

if TYPE_CHECKING:
    from fishtail_twin.ros.player import PlayResult

COMMAND = "replay"
HELP = "replay a recording onto its topics with the recorded timing (like ros2 bag play)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("path", help="bag directory or .mcap file")
    parser.add_argument("-r", "--rate", type=float, default=1.0, help="time scale (2 = twice)")
    parser.add_argument("-l", "--loop", action="store_true", help="start again at the end")
    parser.add_argument("--clock", action="store_true", help="publish /clock from log times")
    parser.add_argument("--topics", nargs="+", metavar="T", help="replay only these topics")
    parser.add_argument(
        "--start-offset",
        type=float,
        default=0.0,
        metavar="S",
        help="skip the first S seconds of the recording",
    )
    parser.add_argument(
        "--remap",
        action="append",
        default=[],
        metavar="FROM:=TO",
        help="publish topic FROM as TO (repeatable)",
    )
    parser.add_argument(
        "--wait-for-subscribers",
        type=float,
        default=2.0,
        metavar="S",
        help="wait at most S s for every topic to have a subscriber (default 2)",
    )
    add_foxglove_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print counts and timing as JSON")


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.cli.simulate import progress_bar
    from fishtail_twin.ros.bag.reader import BagReader
    from fishtail_twin.ros.player import parse_remaps, play

    def echo(text: str) -> None:
        print(f"fishtail-twin replay: {text}", file=sys.stderr, flush=True)

    total = sum(t.count for t in BagReader(args.path).topics().values())
    bridge = feed = None
    if args.foxglove:  # the bag's topics, scene and clock to Foxglove, once a client is in
        from fishtail_twin.ros.foxglove.replay import BagFeed, bag_bridge, wait_for_client

        bridge = bag_bridge(args.path, host=args.foxglove_host, port=args.foxglove_port)
        print_foxglove_url(bridge.url)
        feed = BagFeed(bridge)
    try:
        if bridge is not None:
            wait_for_client(bridge)
        with stdout_to_stderr(args.json), progress_bar(total, "replay", args.json) as bar:
            bar.unit = "msg"
            result = play(
                args.path,
                rate=args.rate,
                loop=args.loop,
                clock=args.clock,
                topics=args.topics,
                start_offset_s=args.start_offset,
                remap=parse_remaps(args.remap),
                wait_for_subscribers_s=args.wait_for_subscribers,
                on_message=feed,
                echo=None if args.json else echo,
                progress=bar.update,
            )
    finally:
        if bridge is not None:
            bridge.close()
            print(f"fishtail-twin replay: Foxglove: {bridge.stats.line()}", file=sys.stderr)
    if args.json:
        print_json(result)
    else:
        print(summary(result))
    return 0


def summary(result: PlayResult) -> str:
    """One line: what was published, why ``--clock`` changes the count, the lateness."""
    text = (
        f"published {result['published']} messages on {result['topics']} topics in "
        f"{result['wall_time_s']:.2f} s ({result['loops']} pass(es))"
    )
    if result["clock_published"] or result["recorded_clock_skipped"]:
        text += f"; --clock: {result['clock_published']} /clock ticks made from the log times"
        if result["recorded_clock_skipped"]:
            text += (
                f" replace the {result['recorded_clock_skipped']} recorded /clock messages "
                "(not replayed, not counted)"
            )
    if result["lateness_median_ms"] is not None:
        text += (
            f"; lateness median {result['lateness_median_ms']:.3g} ms, "
            f"p99 {result['lateness_p99_ms']:.3g} ms"
        )
    return text
