"""``fishtail-twin config``: load and check the params files, print the result; or write a
copy of them to edit (``--write DIR``)."""

from __future__ import annotations

import argparse
from pathlib import Path

from fishtail_twin.cli._common import add_config_argument, print_json

COMMAND = "config"
HELP = "check the params files (msgs_config/) and print the loaded configuration"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_config_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the configuration as JSON")
    parser.add_argument(
        "--write",
        metavar="DIR",
        help="copy the (checked) params files into a new directory DIR, to edit and pass "
        "with --config DIR",
    )


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.config import (
        CONFIG_FILES,
        SECTIONS,
        load_config,
        load_named_section,
        to_params,
    )

    cfg = load_config(args.config)
    # the optional sections (fe.yaml, foxglove.yaml) are checked too when their file is there
    optional = {
        name: load_named_section(name, cfg.directory)
        for name, spec in SECTIONS.items()
        if not spec.in_twin and (Path(cfg.directory) / spec.file).exists()
    }
    if args.write:
        for f in write_copy(cfg.directory, args.write):
            print(f"wrote {f}")
        return 0
    sections = {name: to_params(getattr(cfg, name)) for name in CONFIG_FILES}
    sections.update({name: to_params(section) for name, section in optional.items()})
    if args.json:
        print_json({"directory": cfg.directory, **sections})
        return 0
    print(f"config OK: {cfg.directory}")
    for name, params in sections.items():
        print(f"[{SECTIONS[name].file}]")
        for key, value in params.items():
            print(f"  {key}: {value}")
    return 0


def write_copy(src: str, dst: str) -> list[Path]:
    """Copy every params file (``*.yaml``) of ``src`` into ``dst`` (created; existing
    files are never overwritten), comments included."""
    import shutil

    from fishtail_twin.errors import InputError

    out = Path(dst)
    names = sorted(p.name for p in Path(src).glob("*.yaml"))
    clash = [n for n in names if (out / n).exists()]
    if clash:
        raise InputError(f"--write {out}: {', '.join(clash)} already there; choose a new directory")
    try:
        out.mkdir(parents=True, exist_ok=True)
        return [Path(shutil.copy(Path(src) / n, out / n)) for n in names]
    except OSError as exc:
        raise InputError(f"--write {out}: cannot write ({exc.strerror})") from None
