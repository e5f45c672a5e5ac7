"""Options and loading shared by ``fit`` and ``compare`` (the twin against a recording)."""

from __future__ import annotations

import argparse
from typing import Any

from fishtail_twin.cli._common import add_config_argument


def add_map_argument(parser: argparse.ArgumentParser, flag: str, text: str) -> None:
    """A repeatable ``FLAG NAME=TOPIC`` option."""
    parser.add_argument(flag, action="append", default=[], metavar="NAME=TOPIC", help=text)


def add_recording_arguments(parser: argparse.ArgumentParser) -> None:
    """``--config``, ``--map``, ``--water``, ``--input``, ``--free``, ``--skip``."""
    add_config_argument(parser)
    add_map_argument(
        parser,
        "--map",
        "the recording's topic for a measurement: NAME is pressure, command, joint_states, "
        "wrench, hydro_wrench or imu (default: sensors.yaml's topics, then the twin's own); "
        "repeatable",
    )
    parser.add_argument(
        "--water",
        choices=("panel", "standin", "none"),
        default=None,
        help="the twin's water model (default: hydro.yaml 'model')",
    )
    parser.add_argument(
        "--input",
        choices=("auto", "pressure", "command"),
        default="auto",
        help="what drives the twin: the measured pressure (pump model bypassed) or the pump "
        "command (through its lag); auto: the pressure, or the command for pump.* keys",
    )
    parser.add_argument(
        "--free",
        action="store_true",
        default=None,
        help="the recording is of the free-swimming fish (default: when it has an IMU and "
        "no load cell)",
    )
    parser.add_argument(
        "--skip",
        type=float,
        default=0.0,
        metavar="S",
        help="leave out the first S seconds (a robot already moving when the twin starts)",
    )


def load_inputs(args: argparse.Namespace, bag: str) -> tuple[Any, Any, Any]:
    """(twin config, sensors config, recording) of ``bag`` with ``--config``/``--map``."""
    import math

    from fishtail_twin.config import load_config, load_named_section
    from fishtail_twin.errors import InputError
    from fishtail_twin.robot.recording import parse_map, read_recording

    if not (math.isfinite(args.skip) and args.skip >= 0):
        raise InputError(f"--skip must be a time >= 0 s, got {args.skip!r}")
    cfg = load_config(args.config)
    sensors = load_named_section("sensors", cfg.directory)
    mapping = parse_map(args.map)
    rec = read_recording(bag, sensors, cfg.topics, cfg.chain.n_joints, mapping)
    return cfg, sensors, rec
