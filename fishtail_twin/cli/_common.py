"""Argument helpers shared by the subcommands."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any


def add_config_argument(parser: argparse.ArgumentParser) -> None:
    """``--config DIR``: the params-file directory (default: the repository's msgs_config/)."""
    parser.add_argument(
        "--config", metavar="DIR", default=None, help="directory of params files (msgs_config/)"
    )


def print_json(obj: Any) -> None:
    """Print ``obj`` as indented JSON on stdout."""
    json.dump(obj, sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")
