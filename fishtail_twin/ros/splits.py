"""Where a node's time per lockstep step goes: named sections, thread and process CPU.

A node owns a :class:`Splits` (attribute ``splits``) and wraps the parts of its callbacks
in ``with self.splits.section("publish"):`` etc. With ``FISHTAIL_SPLITS=1`` in the
environment (the ``ros`` benchmark sets it for its profiled runs) each section adds the
main thread's CPU time of its block (``time.thread_time``: wall time would count the
preemptions of a loaded machine; a call costs about 1.1 us here, so a profiled step pays
some 20-40 us); otherwise ``section`` returns a shared no-op context manager (about
0.1 us). The node's main thread and the whole process are timed with their CPU clocks
either way. Counting starts at :meth:`Splits.start` (after the first step, which holds
numba's cache load and first-call costs). What the main thread spends outside every
callback section is the executor's (wait-set rebuilds, takes, deserialization); what the
process spends outside its main thread is the middleware's threads (Fast DDS receive and
event threads).

The node prints :meth:`Splits.line` at its stop (:func:`fishtail_twin.ros.timing.report_lines`)
and the launcher reads it back with :func:`parse_line`. :func:`proc_cpu_s` reads the same
CPU split of any process from ``/proc`` (the recorder, which has no sections).
"""

from __future__ import annotations

import contextlib
import os
import re
import time
from pathlib import Path

__all__ = ["Splits", "SECTIONS", "ENV", "parse_line", "proc_cpu_s"]

#: Environment variable that switches the sections on (``1``).
ENV = "FISHTAIL_SPLITS"

#: The sections a node may time (a node need not use all).
SECTIONS = ("callback", "convert", "physics", "build", "publish")

_LINE = re.compile(r"splits: (.*)$", re.M)


class _Section:
    __slots__ = ("owner", "name", "t0")

    def __init__(self, owner: Splits, name: str):
        self.owner, self.name, self.t0 = owner, name, 0.0

    def __enter__(self) -> None:
        self.t0 = time.thread_time()

    def __exit__(self, *exc: object) -> None:
        self.owner.totals[self.name] += time.thread_time() - self.t0


_OFF = contextlib.nullcontext()


class Splits:
    """Named CPU-time sections of one node's callbacks, plus its CPU clocks.

    Args:
        enabled: time the sections (default: ``FISHTAIL_SPLITS=1`` in the environment).
    """

    def __init__(self, enabled: bool | None = None) -> None:
        self.enabled = os.environ.get(ENV) == "1" if enabled is None else enabled
        self.totals = dict.fromkeys(SECTIONS, 0.0)
        self._sections = {name: _Section(self, name) for name in SECTIONS}
        self.steps = 0
        self._started = False
        self._cpu0 = (0.0, 0.0, 0.0)

    def section(self, name: str) -> contextlib.AbstractContextManager[None]:
        """Context manager adding the CPU time of its block to ``name`` (one of SECTIONS)
        when enabled, else a no-op."""
        return self._sections[name] if self.enabled else _OFF

    def start(self) -> None:
        """Zero everything: counting starts now (call after the first step)."""
        for name in self.totals:
            self.totals[name] = 0.0
        self.steps = 0
        self._started = True
        self._cpu0 = (time.perf_counter(), time.thread_time(), time.process_time())

    def step(self) -> None:
        """One lockstep step done; the first call starts the counting."""
        if self._started:
            self.steps += 1
        else:
            self.start()

    def snapshot(self) -> dict[str, float]:
        """Totals since :meth:`start`, s: the sections, ``wall``, ``thread`` (main thread
        CPU), ``process`` (process CPU), and ``steps``."""
        w0, t0, p0 = self._cpu0
        out = dict(self.totals) if self.enabled else {}
        out["wall"] = time.perf_counter() - w0
        out["thread"] = time.thread_time() - t0
        out["process"] = time.process_time() - p0
        out["steps"] = float(self.steps)
        return out

    def line(self) -> str | None:
        """The report line :func:`parse_line` reads (None before any counted step)."""
        if not self.steps:
            return None
        return "splits: " + ", ".join(f"{k} {v:.6g}" for k, v in self.snapshot().items())


def parse_line(text: str) -> dict[str, float] | None:
    """The totals of the last ``splits:`` line in ``text``."""
    found = _LINE.findall(text)
    if not found:
        return None
    out = {}
    for item in found[-1].split(", "):
        key, _, value = item.partition(" ")
        out[key] = float(value)
    return out


def proc_cpu_s(pid: int) -> tuple[float, float]:
    """``(main thread CPU s, process CPU s)`` of a live process, from ``/proc`` (user +
    system; resolution one clock tick, 10 ms)."""
    tick = os.sysconf("SC_CLK_TCK")

    def cpu(stat: Path) -> float:
        fields = stat.read_text().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / tick  # utime, stime

    base = Path(f"/proc/{pid}")
    return cpu(base / "task" / str(pid) / "stat"), cpu(base / "stat")
