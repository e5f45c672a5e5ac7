"""Helpers of the ``ros`` suite: one launched run with its CPU splits, and their table.

:func:`measure` runs a :class:`~fishtail_twin.ros.launch.TwinLaunch` for ``duration`` s of
sim time after a 0.2 s warm-up and returns a :class:`Run`: wall time per step, the
physics per step (the nodes' own timers), each node's sections per step
(:mod:`fishtail_twin.ros.splits`), and the CPU of the processes that have no sections (the
recorder from ``/proc``; the launcher, this process, from its own clocks). :func:`table`
writes the Markdown rows of the split.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fishtail_twin.ros.launch import TwinLaunch
from fishtail_twin.ros.splits import ENV, proc_cpu_s

__all__ = ["Run", "Beside", "measure", "table", "TABLE_HEAD"]

NODES = ("pump", "dynamics", "hydro")


@dataclass
class Run:
    """One launched run, per lockstep step (s)."""

    wall: float
    rtf: float
    physics: float
    #: node name -> section / clock -> s per step (``thread``: main-thread CPU, ``process``)
    nodes: dict[str, dict[str, float]] = field(default_factory=dict)
    #: processes without sections: name -> (main thread CPU, process CPU) s per step
    others: dict[str, tuple[float, float]] = field(default_factory=dict)
    composed: bool = False

    @property
    def overhead(self) -> float:
        """ROS cost per step: wall time per step minus the physics, s."""
        return self.wall - self.physics

    @property
    def cpu_total(self) -> float:
        """CPU of every process of the run per step (composed: one process), s."""
        nodes = 0.0 if self.composed else sum(sp["process"] for sp in self.nodes.values())
        return nodes + sum(process for _, process in self.others.values())

    @property
    def overhead_cpu(self) -> float | None:
        """ROS CPU per step: all processes' CPU minus the physics sections' CPU, s (None
        without sections). Unlike the wall time it does not grow with the machine's load."""
        if not all("physics" in sp for sp in self.nodes.values()) or not self.nodes:
            return None
        return self.cpu_total - sum(sp["physics"] for sp in self.nodes.values())


@dataclass(frozen=True)
class Beside:
    """One more process to run beside the launched twin (its CPU counted in the run's):
    ``name``, its command, and the topics it publishes that the recorder must have
    before the run is timed."""

    name: str
    command: list[str]
    recorded: list[str]


@contextlib.contextmanager
def _started(beside: Beside | None, twin: TwinLaunch) -> Iterator[subprocess.Popen | None]:
    if beside is None:
        yield None
        return
    root = Path(__file__).resolve().parents[1]
    env = dict(twin.env, PYTHONPATH=str(root))
    proc = subprocess.Popen(
        beside.command, env=env, cwd=root, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    try:
        yield proc
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def _wait_recorded(twin: TwinLaunch, topics: list[str]) -> None:
    node = twin.node

    def recorded() -> bool:
        return all(
            any(i.node_name == "recorder" for i in node.get_subscriptions_info_by_topic(n))
            for n in topics
        )

    twin.wait_for(recorded, 30.0, f"the recorder to subscribe to {topics}")


def measure(
    config: Path, duration: float, profile: bool = False, beside: Beside | None = None, **kw: Any
) -> Run:
    """Launch, warm up 0.2 s, run ``duration`` s more; see the module docstring.

    ``profile``: time the nodes' sections (``FISHTAIL_SPLITS=1``; costs some 20-40 us per
    step), else only their clocks. ``beside``: one more process beside the twin.
    """
    old = os.environ.get(ENV)
    os.environ[ENV] = "1" if profile else "0"
    try:
        return _measure(config, duration, beside, **kw)
    finally:
        if old is None:
            os.environ.pop(ENV)
        else:
            os.environ[ENV] = old


def _measure(config: Path, duration: float, beside: Beside | None = None, **kw: Any) -> Run:
    composed = bool(kw.get("composed"))
    with TwinLaunch(config, **kw) as twin, _started(beside, twin) as proc:
        twin.start()
        if beside is not None:
            _wait_recorded(twin, beside.recorded)
        warm = twin.run_until(0.2)
        if not warm.ok:
            raise RuntimeError(warm.message)
        # run_until returns the same (updated) result object: keep the warm-up numbers.
        s0, w0, t0 = warm.steps, warm.wall_time_s, warm.sim_time_s
        pids = {name: twin.procs[name].pid for name in ("recorder",) if name in twin.procs}
        if proc is not None and beside is not None:
            pids[beside.name] = proc.pid
        cpu0 = {name: proc_cpu_s(pid) for name, pid in pids.items()}
        me0 = (time.thread_time(), time.process_time())
        res = twin.run_until(0.2 + duration)
        if not res.ok:
            raise RuntimeError(res.message)
        steps = res.steps - s0
        cpu1 = {name: proc_cpu_s(pid) for name, pid in pids.items()}
        me1 = (time.thread_time(), time.process_time())
    res = twin.result  # after stop(): with the nodes' physics timings and splits
    physics = 0.0
    for name in ("hydro", "dynamics"):
        st = res.nodes[name]
        if not st.physics_calls or st.physics_calls < 2 or st.physics_rest_s is None:
            raise RuntimeError(f"the {name} node reported no physics timing")
        physics += st.physics_rest_s / (st.physics_calls - 1)
    run = Run(
        wall=(res.wall_time_s - w0) / steps,
        rtf=(res.sim_time_s - t0) / (res.wall_time_s - w0),
        physics=physics,
        composed=composed,
    )
    for name in NODES:
        sp = res.nodes[name].splits
        if sp and sp.get("steps"):
            run.nodes[name] = {k: v / sp["steps"] for k, v in sp.items() if k != "steps"}
    for name in cpu0:
        run.others[name] = (
            (cpu1[name][0] - cpu0[name][0]) / steps,
            (cpu1[name][1] - cpu0[name][1]) / steps,
        )
    launcher = "launcher + composed nodes" if composed else "launcher"
    run.others[launcher] = ((me1[0] - me0[0]) / steps, (me1[1] - me0[1]) / steps)
    return run


TABLE_HEAD = [
    "| run | process | physics | convert in | build msgs | publish | rest of callbacks "
    "| executor | middleware threads | CPU total |",
    "|---|---|---|---|---|---|---|---|---|---|",
]


def _ms(v: float) -> str:
    return f"{v * 1e3:.3f}"


def table(label: str, run: Run) -> list[str]:
    """Rows (ms per step) of one run: one per node process, then the others, then the sum.

    The sections are wall time inside callbacks; ``executor`` is the main thread's CPU
    outside every callback; ``middleware threads`` the process's CPU outside its main
    thread. In composed mode the three nodes and the launcher share one thread and one
    process, so their executor and middleware columns are the process's, shown once.
    """
    rows = []
    sections = ("physics", "convert", "build", "publish")
    callbacks_sum = 0.0
    for name, sp in run.nodes.items():
        if "callback" not in sp:
            continue
        rest = sp["callback"] - sum(sp[k] for k in sections)
        callbacks_sum += sp["callback"]
        cells = [_ms(sp[k]) for k in sections] + [_ms(rest)]
        if run.composed:
            cells += ["(below)", "(below)", "(below)"]
        else:
            executor = sp["thread"] - sp["callback"]
            cells += [_ms(executor), _ms(sp["process"] - sp["thread"]), _ms(sp["process"])]
        rows.append(f"| {label} | {name} | " + " | ".join(cells) + " |")
    for name, (thread, process) in run.others.items():
        executor = thread - (callbacks_sum if run.composed else 0.0)
        cells = ["-"] * 5 + [_ms(executor), _ms(process - thread), _ms(process)]
        rows.append(f"| {label} | {name} | " + " | ".join(cells) + " |")
    cpu = run.overhead_cpu
    rows.append(
        f"| {label} | **all, per step** | wall {_ms(run.wall)} | physics {_ms(run.physics)} "
        f"| **ROS {_ms(run.overhead)}** | RTF {run.rtf:.2f} | | | "
        f"**ROS CPU {'-' if cpu is None else _ms(cpu)}** | {_ms(run.cpu_total)} |"
    )
    return rows
