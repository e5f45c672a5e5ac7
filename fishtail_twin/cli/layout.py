"""``fishtail-twin layout [-o FILE] [--config DIR]``: write the Foxglove layout."""

from __future__ import annotations

import argparse

from fishtail_twin.cli._common import add_config_argument

COMMAND = "layout"
HELP = (
    "write the layout (3D fish, wake and URDF; force, pressure and angle plots) as JSON, "
    "in the form Lichtblick and Foxglove import"
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_config_argument(parser)
    parser.add_argument(
        "-o",
        "--output",
        metavar="FILE",
        default="out/fishtail.json",
        help="where to write it (default out/fishtail.json; the committed layout is "
        "foxglove/fishtail.json)",
    )


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    from fishtail_twin.config import load_config
    from fishtail_twin.ros.foxglove.layout import build_layout, write_layout

    cfg = load_config(args.config)
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    path = write_layout(build_layout(cfg.topics, cfg.robot.n_links), args.output)
    print(f"wrote {path} (Lichtblick or Foxglove: Layouts -> Import from file)")
    return 0
