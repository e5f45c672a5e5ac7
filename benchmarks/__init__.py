"""Benchmarks. Each module here with ``NAME`` and ``run(quick: bool) -> str`` is one suite.

``run`` returns a Markdown section (no heading); ``fishtail-twin bench NAME`` puts it into
``BENCHMARKS.md`` between ``<!-- bench:NAME -->`` markers, replacing the previous one.
Timings are medians of repeated runs measured in one process; compile time is excluded
from them (warm-up) and reported on its own where it matters.
"""

from __future__ import annotations

import importlib
import pkgutil
import re
from pathlib import Path
from types import ModuleType

__all__ = ["suites", "update_benchmarks_file"]


def suites() -> dict[str, ModuleType]:
    """Benchmark modules by ``NAME``."""
    out = {}
    for info in pkgutil.iter_modules(__path__):
        module = importlib.import_module(f"{__name__}.{info.name}")
        if hasattr(module, "NAME"):
            out[module.NAME] = module
    return dict(sorted(out.items()))


def update_benchmarks_file(path: Path, name: str, section: str) -> None:
    """Replace (or append) the ``name`` section of the Markdown file at ``path``."""
    text = path.read_text() if path.exists() else "# Benchmarks\n\nWritten by `make bench`.\n"
    begin, end = f"<!-- bench:{name} -->", f"<!-- /bench:{name} -->"
    block = f"{begin}\n{section.strip()}\n{end}"
    pattern = re.compile(re.escape(begin) + r".*?" + re.escape(end), re.S)
    if pattern.search(text):
        text = pattern.sub(lambda _m: block, text)
    else:
        text = f"{text.rstrip()}\n\n{block}\n"
    path.write_text(text)
