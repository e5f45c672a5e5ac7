"""Argument helpers shared by the subcommands."""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import sys
from collections.abc import Iterator
from typing import Any


def add_config_argument(parser: argparse.ArgumentParser) -> None:
    """``--config DIR``: the params-file directory (default: the repository's msgs_config/)."""
    parser.add_argument(
        "--config", metavar="DIR", default=None, help="directory of params files (msgs_config/)"
    )


def positive(kind, least: float = 0.0):
    """An argparse type: a finite ``kind`` (int or float) value > ``least`` (default 0)."""

    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not (value > least and math.isfinite(value)):
            what = f"> {least:g}" if least else "> 0"
            raise argparse.ArgumentTypeError(f"expected a value {what}, got {text!r}")
        return value

    return parse


def print_json(obj: Any) -> None:
    """Print ``obj`` as indented JSON on stdout."""
    json.dump(obj, sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")


@contextlib.contextmanager
def stdout_to_stderr(enabled: bool = True) -> Iterator[None]:
    """Within the block, file descriptor 1 writes to stderr (``enabled``), so that C++
    libraries that log to stdout (Fast DDS) cannot corrupt a JSON result printed after."""
    if not enabled:
        yield
        return
    sys.stdout.flush()
    saved = os.dup(1)
    os.dup2(2, 1)
    try:
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)
