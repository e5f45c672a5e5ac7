"""Options shared by the graph commands (``topic``, ``param``, ``node list|info``)."""

from __future__ import annotations

import argparse
from typing import Any

from fishtail_twin.cli._common import add_config_argument, positive

#: Default wait for the twin (and for a parameter service's answer), s.
DEFAULT_TIMEOUT_S = 3.0


def add_graph_arguments(parser: argparse.ArgumentParser) -> None:
    """``--config``, ``--timeout S``, ``--domain-id N``."""
    add_config_argument(parser)
    parser.add_argument(
        "--timeout",
        type=positive(float),
        default=DEFAULT_TIMEOUT_S,
        metavar="S",
        help="wait at most S s for the twin, a service or a message "
        f"(default {DEFAULT_TIMEOUT_S:g})",
    )
    parser.add_argument(
        "--domain-id", type=int, metavar="N", help="ROS_DOMAIN_ID (default: the environment's)"
    )


def session(args: argparse.Namespace) -> Any:
    """A :class:`~fishtail_twin.ros.cli_tools.graph.GraphSession` for ``args``."""
    from fishtail_twin.config import load_config
    from fishtail_twin.ros.cli_tools.graph import GraphSession

    cfg = load_config(args.config)
    return GraphSession(cfg.topics.namespace, args.timeout, args.domain_id)
