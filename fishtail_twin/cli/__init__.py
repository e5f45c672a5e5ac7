"""The ``fishtail-twin`` command line.

Each module in this package that defines ``COMMAND``, ``HELP``, ``add_arguments(parser)``
and ``run(args) -> int`` is one subcommand; they are found at run time, so adding a
subcommand is adding a module. Modules import their heavy dependencies (numba, rclpy,
matplotlib) inside ``run`` so that ``fishtail-twin --help`` stays fast.

Errors derived from :class:`~fishtail_twin.errors.FishtailError` are printed as one line
and turned into their exit code (2 for bad input); nothing else is caught.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import pkgutil
import re
import signal
import sys
import threading
from collections.abc import Sequence

from fishtail_twin import __version__
from fishtail_twin.errors import FishtailError

__all__ = ["main", "build_parser"]


_UNSIGNED = r"(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|inf|infinity|nan"


class _Parser(argparse.ArgumentParser):
    """argparse that takes ``-1e5``, ``-.5``, ``-inf`` and lists such as ``-1e5,0`` as
    values, not as options: stock argparse knows only ``-1`` and ``-1.5``, so
    ``--pressure -1e5`` failed with "expected one argument" instead of reaching the range
    check. Subparsers inherit it."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(
            rf"^-({_UNSIGNED})([,:]-?({_UNSIGNED}))*$", re.IGNORECASE
        )


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every subcommand module found in this package."""
    parser = _Parser(
        prog="fishtail-twin",
        description="Digital twin of a pump-driven soft robotic fishtail (ROS 2 Jazzy).",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="more log output")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        if not hasattr(module, "COMMAND"):
            continue
        p = sub.add_parser(module.COMMAND, help=module.HELP, description=module.HELP)
        module.add_arguments(p)
        p.set_defaults(_run=module.run)
    return parser


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C's KeyboardInterrupt so that the same clean-up runs
    (child processes stopped, files closed); the exit code is then 143."""


def _on_sigterm(signum: int, frame: object) -> None:  # noqa: ARG001
    raise Terminated()


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the process exit code.

    SIGINT and SIGTERM stop a command cleanly (exit 130 / 143; commands that own their
    signal handling, such as ``launch``, ``record`` and ``node``, install their own). A
    closed stdout (``fishtail-twin config | head -3``) ends the command quietly with 141,
    as command-line tools killed by SIGPIPE do.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.WARNING - 10 * min(args.verbose, 2),
        format="%(levelname)s %(name)s: %(message)s",
    )
    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        code = int(args._run(args) or 0)
        sys.stdout.flush()  # a closed pipe shows here, not at interpreter exit
        return code
    except FishtailError as exc:
        print(f"fishtail-twin {args.command}: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except BrokenPipeError:
        # The reader went away. Point stdout at /dev/null so that the interpreter's final
        # flush does not raise again (Python docs, "Note on SIGPIPE").
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 128 + signal.SIGPIPE
    except Terminated:
        print(f"fishtail-twin {args.command}: terminated", file=sys.stderr)
        return 128 + signal.SIGTERM
    except KeyboardInterrupt:
        print(f"fishtail-twin {args.command}: interrupted", file=sys.stderr)
        return 130
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
