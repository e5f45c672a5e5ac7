"""``fishtail-twin topic list [-t] | echo TOPIC [--once] [--field a.b] [--csv] | hz TOPIC
[--window N] | info TOPIC``: ``ros2 topic`` for the running twin."""

from __future__ import annotations

import argparse

from fishtail_twin.cli._common import positive
from fishtail_twin.cli._graph import add_graph_arguments, session

COMMAND = "topic"
HELP = "ros2 topic list|echo|hz|info on the running twin (ros2cli's syntax and output)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    verbs = parser.add_subparsers(dest="verb", metavar="VERB", required=True)
    p = verbs.add_parser("list", help="the topics on the domain")
    p.add_argument("-t", "--show-types", action="store_true", help="with their types")
    p.add_argument("-c", "--count-topics", action="store_true", help="their number only")
    add_graph_arguments(p)
    p = verbs.add_parser("echo", help="print the messages of a topic (YAML, --- between)")
    p.add_argument("topic_name", help="e.g. /fishtail/joint_states")
    p.add_argument("--once", action="store_true", help="print one message and exit")
    p.add_argument("--field", metavar="A.B", help="this field only (e.g. wrench.force.x)")
    p.add_argument("--csv", action="store_true", help="one comma-separated line a message")
    p.add_argument("-f", "--full-length", action="store_true", help="no truncation")
    p.add_argument(
        "-l",
        "--truncate-length",
        type=int,
        default=128,
        metavar="N",
        help="cut arrays and strings after N items (default 128)",
    )
    p.add_argument("--no-arr", action="store_true", help="arrays as their type and length")
    p.add_argument("--no-str", action="store_true", help="strings as their length")
    p.add_argument("--flow-style", action="store_true", help="YAML flow style")
    add_graph_arguments(p)
    p = verbs.add_parser("hz", help="print the rate of a topic every second")
    p.add_argument("topic_name")
    p.add_argument(
        "-w",
        "--window",
        type=positive(int),
        default=10000,
        metavar="N",
        help="intervals averaged over (default 10000)",
    )
    p.add_argument(
        "--duration", type=positive(float), metavar="S", help="stop after S s (default: Ctrl-C)"
    )
    add_graph_arguments(p)
    p = verbs.add_parser("info", help="type and publisher / subscription counts of a topic")
    p.add_argument("topic_name")
    p.add_argument("-v", "--verbose", action="store_true", help="every endpoint and its QoS")
    add_graph_arguments(p)


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.ros.cli_tools import topic

    with session(args) as s:
        s.wait_for_twin()
        try:
            if args.verb == "list":
                topic.topic_list(s, args.show_types, args.count_topics)
            elif args.verb == "info":
                topic.topic_info(s, args.topic_name, args.verbose)
            elif args.verb == "echo":
                topic.topic_echo(
                    s,
                    args.topic_name,
                    once=args.once,
                    field=args.field,
                    csv=args.csv,
                    truncate_length=None if args.full_length else args.truncate_length,
                    no_arr=args.no_arr,
                    no_str=args.no_str,
                    flow_style=args.flow_style,
                    timeout_s=args.timeout if args.once else None,
                )
            else:
                topic.topic_hz(s, args.topic_name, window=args.window, duration_s=args.duration)
        except KeyboardInterrupt:
            return 0  # Ctrl-C ends a stream, as it ends ros2's
    return 0
