"""``fishtail-twin node list [-a] [-c]`` and ``node info NODE``: ``ros2 node`` verbs.

``fishtail-twin node NAME`` runs a node; these two verbs share its command, so their own
options are parsed here from what follows the verb.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from fishtail_twin.cli._graph import add_graph_arguments, session
from fishtail_twin.errors import InputError


def _parser(verb: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=f"fishtail-twin node {verb}",
        description="the nodes on the domain, as ros2 node list"
        if verb == "list"
        else "a node's publishers, subscribers and services, as ros2 node info",
        exit_on_error=False,
    )
    if verb == "list":
        p.add_argument("-a", "--all", action="store_true", help="hidden nodes too")
        p.add_argument("-c", "--count-nodes", action="store_true", help="their number only")
    else:
        p.add_argument("node_name", help="e.g. /fishtail/pump")
        p.add_argument("--include-hidden", action="store_true", help="hidden topics too")
    add_graph_arguments(p)
    return p


def run_graph_verb(verb: str, config: str | None, argv: Sequence[str]) -> int:
    """Run ``node list`` / ``node info`` with the arguments after the verb."""
    from fishtail_twin.ros.cli_tools.node_info import node_info, node_list

    try:
        args = _parser(verb).parse_args(list(argv))
    except argparse.ArgumentError as exc:
        raise InputError(str(exc)) from None
    args.config = args.config or config
    with session(args) as s:
        s.wait_for_twin()
        if verb == "list":
            node_list(s, args.all, args.count_nodes)
        else:
            node_info(s, args.node_name, args.include_hidden)
    return 0
