"""Commands that write files default to ``out/``, never over committed files.

Before: ``study`` wrote into ``docs/``, ``bench`` over ``BENCHMARKS.md`` and ``layout``
over ``foxglove/fishtail.json`` by default.
"""

from __future__ import annotations

import argparse

from fishtail_twin.cli import build_parser


def _subparsers(parser: argparse.ArgumentParser, path: str = ""):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield f"{path} {name}".strip(), sub
                yield from _subparsers(sub, f"{path} {name}")


def test_every_default_output_path_is_under_out():
    seen = []
    for command, sub in _subparsers(build_parser()):
        for action in sub._actions:
            if action.dest in ("out", "output", "csv") and isinstance(action.default, str):
                seen.append(command)
                assert action.default.split("/")[0] == "out", (command, action.default)
    assert {"study", "bench", "demo", "layout"} <= set(seen)


def test_config_write_makes_an_editable_copy(tmp_path, capsys):
    from fishtail_twin.cli import main
    from fishtail_twin.config import load_config

    assert main(["config", "--write", str(tmp_path / "my_config")]) == 0
    assert load_config(tmp_path / "my_config") == load_config().__class__(
        **{**load_config().__dict__, "directory": str(tmp_path / "my_config")}
    )
    assert main(["config", "--write", str(tmp_path / "my_config")]) == 2  # never overwrites
    assert "already there" in capsys.readouterr().err
