"""``fishtail-twin node pump|dynamics|hydro|recorder [--config DIR] [--ros-args ...]``.

Runs one node of the twin in this process. The params files of ``--config`` that the node
reads are passed first (``--ros-args --params-file ...``); ROS arguments given after them
(``-p name:=value``, another ``--params-file``) override them.
"""

from __future__ import annotations

import argparse
import importlib
from pathlib import Path

from fishtail_twin.cli._common import add_config_argument

COMMAND = "node"
HELP = "run one node of the twin (pump, dynamics, hydro, recorder) in this process"

#: node -> (module with main(args, cfg), params files it reads, in order)
NODES: dict[str, tuple[str, tuple[str, ...]]] = {
    "pump": ("fishtail_twin.ros.pump_node", ("topics.yaml", "pump.yaml")),
    "dynamics": ("fishtail_twin.ros.dynamics_node", ("topics.yaml", "robot.yaml", "chain.yaml")),
    "hydro": ("fishtail_twin.ros.hydro_node", ("topics.yaml", "robot.yaml", "hydro.yaml")),
    "recorder": ("fishtail_twin.ros.recorder", ("topics.yaml", "recorder.yaml")),
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("name", choices=sorted(NODES), help="which node")
    add_config_argument(parser)
    parser.add_argument(
        "ros_args", nargs=argparse.REMAINDER, help="ROS arguments: --ros-args -p name:=value ..."
    )


def node_arguments(name: str, config_dir: str | Path, extra: list[str] | None = None) -> list[str]:
    """The ROS arguments that give node ``name`` its params files, then ``extra``."""
    _, files = NODES[name]
    out = ["--ros-args"]
    for f in files:
        out += ["--params-file", str(Path(config_dir) / f)]
    return out + list(extra or [])


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.config import load_config
    from fishtail_twin.errors import InputError
    from fishtail_twin.ros.env import apply_ros_defaults

    cfg = load_config(args.config)
    module_name, _ = NODES[args.name]
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name != module_name:
            raise
        raise InputError(f"the {args.name} node is not available ({module_name} missing)") from None
    apply_ros_defaults()
    return int(module.main(node_arguments(args.name, cfg.directory, args.ros_args), cfg) or 0)
