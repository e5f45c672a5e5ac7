"""``fishtail-twin param list|get|set|dump NODE [NAME [VALUE]]``: ``ros2 param`` through
the nodes' parameter services (``/fishtail/pump`` or ``pump``)."""

from __future__ import annotations

import argparse

from fishtail_twin.cli._graph import add_graph_arguments, session

COMMAND = "param"
HELP = "ros2 param list|get|set|dump on the twin's nodes, through their parameter services"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    verbs = parser.add_subparsers(dest="verb", metavar="VERB", required=True)
    p = verbs.add_parser("list", help="the parameters of a node (or of every node)")
    p.add_argument("node_name", nargs="?", help="e.g. /fishtail/pump (default: every node)")
    p.add_argument("--param-type", action="store_true", help="with their types")
    add_graph_arguments(p)
    p = verbs.add_parser("get", help="one parameter's value")
    p.add_argument("node_name")
    p.add_argument("parameter_name")
    p.add_argument("--hide-type", action="store_true", help="the value only")
    add_graph_arguments(p)
    p = verbs.add_parser("set", help="set one parameter (the node checks it)")
    p.add_argument("node_name")
    p.add_argument("parameter_name")
    p.add_argument("value", help="YAML: 150000.0, true, [1.0, 2.0], sine")
    add_graph_arguments(p)
    p = verbs.add_parser("dump", help="every parameter of a node, as a params file")
    p.add_argument("node_name")
    add_graph_arguments(p)


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.ros.cli_tools import param

    with session(args) as s:
        s.wait_for_twin()
        if args.verb == "list":
            param.param_list(s, args.node_name, args.param_type)
        elif args.verb == "get":
            param.param_get(s, args.node_name, args.parameter_name, args.hide_type)
        elif args.verb == "set":
            param.param_set(s, args.node_name, args.parameter_name, args.value)
        else:
            param.param_dump(s, args.node_name)
    return 0
