"""``fishtail-twin config``: load and check the params files, print the result."""

from __future__ import annotations

import argparse

from fishtail_twin.cli._common import add_config_argument, print_json

COMMAND = "config"
HELP = "check the params files (msgs_config/) and print the loaded configuration"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_config_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the configuration as JSON")


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.config import CONFIG_FILES, load_config, to_params

    cfg = load_config(args.config)
    sections = {name: to_params(getattr(cfg, name)) for name in CONFIG_FILES}
    if args.json:
        print_json({"directory": cfg.directory, **sections})
        return 0
    print(f"config OK: {cfg.directory}")
    for name, params in sections.items():
        print(f"[{CONFIG_FILES[name][0]}]")
        for key, value in params.items():
            print(f"  {key}: {value}")
    return 0
