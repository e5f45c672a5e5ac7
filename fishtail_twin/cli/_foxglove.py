"""The ``--foxglove`` options shared by ``launch`` and ``replay``."""

from __future__ import annotations

import argparse
import sys
from urllib.parse import quote

__all__ = ["add_foxglove_arguments", "print_foxglove_url"]


def add_foxglove_arguments(parser: argparse.ArgumentParser) -> None:
    """``--foxglove``, ``--foxglove-port N``, ``--foxglove-host ADDR``."""
    parser.add_argument(
        "--foxglove",
        action="store_true",
        help="serve the topics, a 3D scene and the sim clock to the Foxglove app "
        "(WebSocket; see foxglove/fishtail.json for the layout)",
    )
    parser.add_argument(
        "--foxglove-port",
        type=int,
        metavar="N",
        help="its TCP port (default: foxglove.yaml, 8765; 0 = any free port)",
    )
    parser.add_argument(
        "--foxglove-host",
        metavar="ADDR",
        help="interface to bind (default 127.0.0.1: this machine only). 0.0.0.0 exposes "
        "every topic to anyone who can reach the port, without authentication",
    )


def print_foxglove_url(url: str) -> None:
    """Tell the user what to open (stderr, flushed)."""
    app = f"https://app.foxglove.dev/?ds=foxglove-websocket&ds.url={quote(url, safe='')}"
    print(
        f"fishtail-twin: Foxglove: open {url} (Open connection -> Foxglove WebSocket), "
        f"or {app}; layout: foxglove/fishtail.json",
        file=sys.stderr,
        flush=True,
    )
