"""``fishtail-twin node pump|dynamics|hydro|recorder|foxglove [OPTIONS] [--ros-args ...]``.

Runs one node of the twin in this process. Its command line is split once
(:mod:`fishtail_twin.ros.args`): the options before ``--ros-args`` (``--config DIR``, and
the recorder's ``-o/-a/--topics`` or the bridge's ``--host/--port/--topics``, which become
the node's parameters of those names) and the ROS arguments. The params files of
``--config`` that the node reads are passed first (``--ros-args --params-file ...``); ROS
arguments given after them override them: another ``--params-file``, or ``-p name:=value``,
which is passed on as a node-keyed params file so that it wins over the node-keyed
defaults. Every override is checked first (:mod:`fishtail_twin.ros.param_check`).
"""

from __future__ import annotations

import argparse
import importlib
import json
import tempfile
from pathlib import Path

import yaml

from fishtail_twin.cli._common import add_config_argument
from fishtail_twin.ros.registry import NODES, params_files

COMMAND = "node"
HELP = (
    "run one node of the twin (pump, dynamics, hydro, recorder, foxglove) in this process; "
    "node list | node info NODE: the nodes on the domain, as ros2 node list / info"
)
#: ``node list`` and ``node info NODE`` (``ros2 node``), :mod:`fishtail_twin.cli._node_graph`.
GRAPH_VERBS = ("list", "info")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "name", choices=sorted(NODES) + list(GRAPH_VERBS), help="which node, or list / info"
    )
    add_config_argument(parser)
    parser.add_argument(
        "ros_args",
        nargs=argparse.REMAINDER,
        help="the node's own options (recorder: -o PATH, -a, --topics T ...; foxglove: "
        "--host H, --port N, --topics T ...), then ROS arguments: --ros-args -p name:=value ...",
    )


def node_arguments(name: str, config_dir: str | Path, extra: list[str] | None = None) -> list[str]:
    """The ROS arguments that give node ``name`` its params files, then ``extra``."""
    out = ["--ros-args"]
    for f in params_files([name], config_dir):
        out += ["--params-file", f]
    return out + list(extra or [])


def own_options(name: str) -> tuple[argparse.ArgumentParser, str]:
    """The parser of node ``name``'s own options (its parameter shortcuts), and what it
    takes, for messages."""
    parser = argparse.ArgumentParser(
        prog=f"fishtail-twin node {name}",
        description=f"Run the {name} node in this process. ROS arguments go after --ros-args "
        "(-p name:=value, --params-file FILE, -r from:=to); its parameters are listed by "
        "`fishtail-twin config`.",
        exit_on_error=False,
        allow_abbrev=False,
    )
    parser.add_argument("--config", default=None, metavar="DIR", help="params directory")
    what = "--config"
    if name == "recorder":
        parser.add_argument("-o", "--output", help="bag directory to write")
        parser.add_argument("-a", "--all", action="store_true", default=None, help="every topic")
        parser.add_argument("--topics", nargs="+", help="these topics only")
        what = "-o, -a, --topics, --config"
    elif name == "foxglove":
        parser.add_argument("--host", help="address to bind (default 127.0.0.1)")
        parser.add_argument("--port", type=int, help="WebSocket port (default 8765)")
        parser.add_argument("--topics", nargs="+", help="these topics only")
        what = "--host, --port, --topics, --config"
    return parser, what


def as_parameters(ns: argparse.Namespace) -> list[str]:
    """The node options given, as ``-p name:=value``; the values in JSON, which rcl reads
    as YAML of the same type (a path ``-o 123`` stays a string)."""
    return [
        a
        for key, value in vars(ns).items()
        if key != "config" and value is not None
        for a in ("-p", f"{key}:={json.dumps(value)}")
    ]


def run(args: argparse.Namespace) -> int:
    if args.name in GRAPH_VERBS:
        from fishtail_twin.cli._node_graph import run_graph_verb

        return run_graph_verb(args.name, args.config, args.ros_args)
    from fishtail_twin.config import load_config
    from fishtail_twin.errors import InputError
    from fishtail_twin.ros.args import parse_own_args, split_ros_args, without_param_overrides
    from fishtail_twin.ros.env import apply_ros_defaults
    from fishtail_twin.ros.param_check import check_node_parameters

    own, ros_args = split_ros_args(args.ros_args)
    parser, what = own_options(args.name)
    ns = parse_own_args(parser, own, what)
    cfg = load_config(ns.config or args.config)
    shortcuts = as_parameters(ns)
    if shortcuts:
        ros_args = [*ros_args, "--ros-args", *shortcuts]
    module_name, _ = NODES[args.name]
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name != module_name:
            raise
        raise InputError(f"the {args.name} node is not available ({module_name} missing)") from None
    # What rcl would silently drop or ignore (a mistyped -p, an unknown key, an unreadable
    # --params-file) is refused here, naming the file and key.
    overrides = check_node_parameters(args.name, cfg, ros_args)
    apply_ros_defaults()
    ros_args = without_param_overrides(ros_args)
    with tempfile.TemporaryDirectory(prefix="fishtail_node_") as tmp:
        if overrides:
            # A -p override is keyed /** by rcl and would lose to the node-keyed params
            # files; as a node-keyed file passed last it wins, as users expect.
            path = Path(tmp) / "overrides.yaml"
            fqn = f"{cfg.topics.namespace.rstrip('/')}/{args.name}"
            path.write_text(yaml.safe_dump({fqn: {"ros__parameters": overrides}}))
            ros_args = [*ros_args, "--ros-args", "--params-file", str(path)]
        return int(module.main(node_arguments(args.name, cfg.directory, ros_args), cfg) or 0)
