"""Command lines of the twin's nodes: the node's own options and the ROS arguments.

``fishtail-twin node NAME [own options] [--ros-args ROS arguments [--]] ...`` is split in
one place, here:

* :func:`split_ros_args`: the node's own arguments are what
  :func:`rclpy.utilities.remove_ros_args` leaves (rcl's own parser, so every ROS argument
  form is known and a malformed one is refused here); the ROS arguments are the
  ``--ros-args`` sections, in their order;
* :func:`parse_own_args`: the own arguments, parsed with an ``argparse`` parser
  (``parse_known_args``; anything it does not know is a one-line error);
* :func:`ros_sources`: the ``--params-file FILE`` and ``-p NAME:=VALUE`` of the ROS
  arguments in the order given (what rcl applies, later wins), by ``parse_known_args``
  on each ``--ros-args`` section;
* :func:`without_param_overrides`: the ROS arguments without their ``-p`` pairs.

rcl opens and parses every ``--params-file`` while it splits, so a missing or broken file
fails there; :func:`split_ros_args` then names the file as ``fishtail-twin config`` does
(:mod:`fishtail_twin.ros.param_check`) instead of passing rcl's C-level message on.
"""

from __future__ import annotations

import argparse
import re
from collections.abc import Sequence

from fishtail_twin.errors import InputError

__all__ = ["split_ros_args", "parse_own_args", "ros_sources", "without_param_overrides"]

_SECTION_END = "--"


class _InOrder(argparse.Action):
    """Appends ``(kind, value)`` to one shared list, so files and -p keep their order."""

    def __call__(self, parser, namespace, values, option_string=None):  # noqa: ARG002
        namespace.sources.append((self.const, values))


def _ros_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(add_help=False, exit_on_error=False, allow_abbrev=False)
    parser.set_defaults(sources=[])
    parser.add_argument("--params-file", action=_InOrder, const="file", dest="_file")
    parser.add_argument("-p", "--param", action=_InOrder, const="param", dest="_param")
    # the other ROS arguments that take a value, so that the value is not read as an option
    for flags in (("-r", "--remap"), ("-e", "--enclave"), ("--log-level",)):
        parser.add_argument(*flags)
    parser.add_argument("--log-config-file")
    return parser


def _sections(ros_args: Sequence[str]) -> list[list[str]]:
    """The arguments of each ``--ros-args`` section (a lone ``--`` ends one)."""
    out: list[list[str]] = []
    current: list[str] | None = None
    for a in ros_args:
        if a == "--ros-args":
            current = []
            out.append(current)
        elif a == _SECTION_END:
            current = None
        elif current is not None:
            current.append(a)
    return out


def ros_sources(ros_args: Sequence[str]) -> list[tuple[str, str]]:
    """``("file", path)`` and ``("param", "name:=value")`` in the order given.

    Raises:
        InputError: ``--params-file`` or ``-p`` without its value.
    """
    parser = _ros_parser()
    sources: list[tuple[str, str]] = []
    for section in _sections(ros_args):
        try:
            ns, _ = parser.parse_known_args(section, argparse.Namespace(sources=sources))
        except argparse.ArgumentError as exc:
            raise InputError(f"--ros-args: {exc}") from None
        sources = ns.sources
    return sources


def without_param_overrides(ros_args: Sequence[str]) -> list[str]:
    """The ROS arguments without their ``-p/--param name:=value`` pairs."""
    out: list[str] = []
    skip = False
    inside = False
    for a in ros_args:
        if skip:
            skip = False
        elif inside and a in ("-p", "--param"):
            skip = True
        else:
            inside = (a == "--ros-args") or (inside and a != _SECTION_END)
            out.append(a)
    return out


def split_ros_args(argv: Sequence[str]) -> tuple[list[str], list[str]]:
    """``(own arguments, ROS arguments)`` of ``argv``, each in its order.

    Raises:
        ConfigError: a ``--params-file`` that is missing or not valid YAML (named).
        InputError: another argument rcl cannot parse (rcl's message, one line).
    """
    from rclpy._rclpy_pybind11 import RCLError, UnknownROSArgsError
    from rclpy.utilities import remove_ros_args

    argv = list(argv)
    try:
        own = remove_ros_args(args=argv)
    except UnknownROSArgsError as exc:
        raise InputError(f"unknown ROS arguments: {exc}") from None
    except RCLError as exc:
        from fishtail_twin.ros.param_check import read_params_file

        for kind, value in ros_sources(argv):
            if kind == "file":
                read_params_file(value)  # a file error, named as `fishtail-twin config` does
        text = re.sub(r",? at /\S+:\d+", "", str(exc)).strip()
        raise InputError(f"cannot parse the ROS arguments: {text}") from None
    # The ROS arguments are the --ros-args sections (rcl's rule; remove_ros_args has just
    # parsed them), kept with their markers so that they can be passed on as they are.
    ros: list[str] = []
    inside = False
    for a in argv:
        if a == "--ros-args":
            inside = True
        elif a == _SECTION_END and inside:
            inside = False
            continue
        if inside:
            ros.append(a)
    return own, ros


def parse_own_args(
    parser: argparse.ArgumentParser, own: Sequence[str], what: str
) -> argparse.Namespace:
    """``own`` parsed by ``parser``; an unknown argument is an InputError naming ``what``
    the parser takes."""
    try:
        ns, unknown = parser.parse_known_args(list(own))
    except argparse.ArgumentError as exc:
        raise InputError(str(exc)) from None
    if unknown:
        raise InputError(
            f"unexpected argument {unknown[0]!r}; expected {what}; ROS arguments go after "
            "--ros-args"
        )
    return ns
