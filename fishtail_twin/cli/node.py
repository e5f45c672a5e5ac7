"""``fishtail-twin node pump|dynamics|hydro|recorder|foxglove [--config DIR] [--ros-args ...]``.

Runs one node of the twin in this process. The params files of ``--config`` that the node
reads are passed first (``--ros-args --params-file ...``); ROS arguments given after them
override them: another ``--params-file``, or ``-p name:=value``, which is passed on as a
node-keyed params file so that it wins over the node-keyed defaults.
"""

from __future__ import annotations

import argparse
import importlib
import tempfile
from pathlib import Path

import yaml

from fishtail_twin.cli._common import add_config_argument
from fishtail_twin.ros.registry import NODES, params_files

COMMAND = "node"
HELP = "run one node of the twin (pump, dynamics, hydro, recorder, foxglove) in this process"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("name", choices=sorted(NODES), help="which node")
    add_config_argument(parser)
    parser.add_argument(
        "ros_args", nargs=argparse.REMAINDER, help="ROS arguments: --ros-args -p name:=value ..."
    )


def node_arguments(name: str, config_dir: str | Path, extra: list[str] | None = None) -> list[str]:
    """The ROS arguments that give node ``name`` its params files, then ``extra``."""
    out = ["--ros-args"]
    for f in params_files([name], config_dir):
        out += ["--params-file", f]
    return out + list(extra or [])


def _split_config(
    config: str | None, rest: list[str], keep_others: bool = False
) -> tuple[str | None, list[str]]:
    """Take ``--config DIR`` given after the node name. Anything else before ``--ros-args``
    is kept if ``keep_others``, else an error (from ``--ros-args`` on it goes to rclpy)."""
    from fishtail_twin.errors import InputError

    out: list[str] = []
    i = 0
    while i < len(rest) and rest[i] != "--ros-args":
        a = rest[i]
        if a == "--config" and i + 1 < len(rest):
            config, i = rest[i + 1], i + 2
        elif a.startswith("--config="):
            config, i = a.split("=", 1)[1], i + 1
        elif keep_others:
            out.append(a)
            i += 1
        else:
            raise InputError(f"unexpected argument {a!r}; ROS arguments go after --ros-args")
    out += rest[i:]
    return config, out


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.config import load_config
    from fishtail_twin.errors import InputError
    from fishtail_twin.ros.env import apply_ros_defaults
    from fishtail_twin.ros.param_check import check_node_parameters

    # The recorder takes its own -o/-a/--topics before --ros-args, the Foxglove bridge its
    # --host/--port/--topics; the others take nothing.
    own = args.name in ("recorder", "foxglove")
    config, ros_args = _split_config(args.config, list(args.ros_args), own)
    cfg = load_config(config)
    module_name, _ = NODES[args.name]
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name != module_name:
            raise
        raise InputError(f"the {args.name} node is not available ({module_name} missing)") from None
    if args.name == "foxglove":
        ros_args = module.split_cli_args(ros_args)  # --host/--port/--topics as -p
    # What rcl would silently drop or ignore (a mistyped -p, an unknown key, an unreadable
    # --params-file) is refused here, naming the file and key.
    overrides = check_node_parameters(args.name, cfg, ros_args)
    apply_ros_defaults()
    if args.name == "recorder":
        return int(module.main(node_arguments(args.name, cfg.directory, ros_args), cfg) or 0)
    ros_args = _without_param_pairs(ros_args)
    with tempfile.TemporaryDirectory(prefix="fishtail_node_") as tmp:
        if overrides:
            # A -p override is keyed /** by rcl and would lose to the node-keyed params
            # files; as a node-keyed file passed last it wins, as users expect.
            path = Path(tmp) / "overrides.yaml"
            fqn = f"{cfg.topics.namespace.rstrip('/')}/{args.name}"
            path.write_text(yaml.safe_dump({fqn: {"ros__parameters": overrides}}))
            ros_args = [*ros_args, "--ros-args", "--params-file", str(path)]
        return int(module.main(node_arguments(args.name, cfg.directory, ros_args), cfg) or 0)


def _without_param_pairs(args: list[str]) -> list[str]:
    """ROS arguments without their ``-p/--param name:=value`` pairs (passed as a file)."""
    rest: list[str] = []
    i = 0
    while i < len(args):
        if args[i] in ("-p", "--param") and i + 1 < len(args):
            i += 2
        else:
            rest.append(args[i])
            i += 1
    return rest
