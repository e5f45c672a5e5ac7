"""``fishtail-twin urdf [-o FILE] [--config DIR]``: the tail's URDF."""

from __future__ import annotations

import argparse
import sys

from fishtail_twin.cli._common import add_config_argument

COMMAND = "urdf"
HELP = "write the tail's URDF (links, revolute joints joint_1..N, fin) from the config"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_config_argument(parser)
    parser.add_argument(
        "-o", "--output", metavar="FILE", help="write it to FILE (default: print it on stdout)"
    )


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.config import load_config
    from fishtail_twin.errors import InputError
    from fishtail_twin.ros.description.urdf import tail_urdf, write_urdf

    cfg = load_config(args.config)
    if args.output is None:
        sys.stdout.write(tail_urdf(cfg))
        return 0
    try:
        path = write_urdf(cfg, args.output)
    except OSError as exc:
        raise InputError(f"{args.output}: cannot write: {exc.strerror}") from None
    print(f"wrote {path}", file=sys.stderr)
    return 0
