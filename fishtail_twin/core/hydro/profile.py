"""Where the panel step's time goes: exclusive thread-CPU and wall time per section.

:class:`StepProfile` wraps named functions and methods of the solver (a context manager:
the originals are back on exit) and charges each call's time to its section, less the
time of wrapped calls inside it, so the sections add up to the step. Thread CPU time
(``time.thread_time``) is the number to read on a shared machine: it leaves out the time
the thread waited for a core. ``fishtail-twin bench hydro`` prints the table for the
default fish, for this code and for the code before the optimization (issue 10).

:func:`profile_in_tree` runs :func:`profile_fish` in a child process on any copy of the
package (:func:`baseline_tree` unpacks an older commit from git), so that the benchmark
can alternate the code before and after a change in one run. This module imports nothing
from the package at module level, so that the child can load it by path next to an older
copy of the package.
"""

from __future__ import annotations

import functools
import importlib
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

__all__ = [
    "StepProfile",
    "panel_step_sections",
    "travelling_wave",
    "profile_fish",
    "profile_in_tree",
    "baseline_tree",
]

#: joint amplitudes (rad) of the benchmark's travelling wave (tip swing about +-5.3 cm)
WAVE_AMPLITUDES = (0.08, 0.12, 0.16, 0.2)

Label = str | Callable[[tuple, dict], str]
_INHERITED = object()


def _velocity_label(args: tuple, kwargs: dict) -> str:
    core = kwargs.get("body_core", args[2] if len(args) > 2 else None)
    return "velocities at the vortex-force points" if core == 0.0 else "free-wake velocities"


def panel_step_sections() -> list[tuple[object, str, Label]]:
    """(owner, attribute, label) of the sections of a :class:`~.fish.FishHydro` step, for
    this version of the package or an older one (missing names are skipped)."""
    spec: list[tuple[str, str, Label]] = [
        ("fish_geometry", "FishMeshKinematics.pose", "pose (vertices, velocities, Jacobian)"),
        ("solver", "PanelSolver._geometry", "panel geometry"),
        ("solver", "PanelSolver._wake_lines", "wake lines (convect, keep outside, shed)"),
        ("influence", "InfluenceBlocks.update", "influence blocks (body on body)"),
        ("influence", "InfluenceBlocks.system", "Kutta columns + old-wake right-hand side"),
        ("solver", "lu_factor", "LU factorization"),
        ("solver", "lu_solve", "LU solves (strengths, added mass)"),
        ("solver", "PanelSolver._loads", "pressures and forces"),
        ("solver", "PanelSolver._added_mass", "added mass"),
        ("flow", "Flow.velocity", _velocity_label),
        ("group_cache", "GroupPointVelocity.velocity", "velocities at the vortex-force points"),
        ("fish", "loads_from_result", "link loads"),
        ("solver", "PanelSolver.solve", "rest of the solver step"),
        ("fish", "FishHydro.step", "rest of the fish step"),
    ]
    out: list[tuple[object, str, Label]] = []
    for module, dotted, label in spec:
        owner: object
        try:
            owner = importlib.import_module(f"fishtail_twin.core.hydro.{module}")
        except ImportError:
            continue
        *path, attr = dotted.split(".")
        for name in path:
            owner = getattr(owner, name, None)
        if owner is not None and hasattr(owner, attr):
            out.append((owner, attr, label))
    return out


class StepProfile:
    """Exclusive time per section while active (``with StepProfile(sections) as p:``).

    Args:
        sections: (owner, attribute, label) triples; a label may be a function of the
            call's (args, kwargs).
    """

    def __init__(self, sections: list[tuple[object, str, Label]]) -> None:
        self.sections = sections
        self.cpu: dict[str, float] = {}
        self.wall: dict[str, float] = {}
        #: thread CPU time (s) per section of each step closed by :meth:`end_step`
        self.steps: list[dict[str, float]] = []
        self._step_start: dict[str, float] = {}
        self._stack: list[list[float]] = []
        self._saved: list[tuple[object, str, object]] = []

    def _wrap(self, fn, label: Label):
        prof = self

        @functools.wraps(fn)
        def timed(*args, **kwargs):
            name = label(args, kwargs) if callable(label) else label
            c0, w0 = time.thread_time(), time.perf_counter()
            prof._stack.append([0.0, 0.0])
            try:
                return fn(*args, **kwargs)
            finally:
                dc, dw = time.thread_time() - c0, time.perf_counter() - w0
                inner_c, inner_w = prof._stack.pop()
                prof.cpu[name] = prof.cpu.get(name, 0.0) + dc - inner_c
                prof.wall[name] = prof.wall.get(name, 0.0) + dw - inner_w
                if prof._stack:
                    prof._stack[-1][0] += dc
                    prof._stack[-1][1] += dw

        return timed

    def __enter__(self) -> StepProfile:
        for owner, attr, label in self.sections:
            # a class's own function (not one it inherits, which is restored by deleting)
            original = vars(owner).get(attr, _INHERITED) if isinstance(owner, type) else None
            if original is None:
                original = getattr(owner, attr)
            self._saved.append((owner, attr, original))
            setattr(owner, attr, self._wrap(getattr(owner, attr), label))
        return self

    def __exit__(self, *exc) -> None:
        for owner, attr, original in reversed(self._saved):
            if original is _INHERITED:
                delattr(owner, attr)
            else:
                setattr(owner, attr, original)
        self._saved.clear()

    def reset(self) -> None:
        """Forget the times so far."""
        self.cpu.clear()
        self.wall.clear()
        self.steps.clear()
        self._step_start = {}

    def end_step(self) -> None:
        """Close a step: its CPU time per section goes to :attr:`steps`."""
        self.steps.append({k: v - self._step_start.get(k, 0.0) for k, v in self.cpu.items()})
        self._step_start = dict(self.cpu)

    def per_step(self, steps: int) -> dict[str, tuple[float, float]]:
        """{label: (thread CPU ms, wall ms)} per step over ``steps`` steps, largest first."""
        rows = {k: (1e3 * self.cpu[k] / steps, 1e3 * self.wall[k] / steps) for k in self.cpu}
        return dict(sorted(rows.items(), key=lambda kv: -kv[1][0]))


def travelling_wave(t: float, freq: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Joint angles q_i = A_i sin(2 pi f t - 0.5 i) (rad), their rates and accelerations
    at time t (s): the hydro benchmark's prescribed motion (:data:`WAVE_AMPLITUDES`)."""
    amp = np.asarray(WAVE_AMPLITUDES)
    w = 2.0 * np.pi * freq
    ph = w * t - 0.5 * np.arange(amp.size)
    return amp * np.sin(ph), amp * w * np.cos(ph), -amp * w * w * np.sin(ph)


def profile_fish(threads: int = 1, warm: int = 60, steps: int = 100) -> dict:
    """Profile the default fish's step under :func:`travelling_wave` (50 steps per cycle).

    Returns:
        {"steps": per-step {section: thread CPU s}, "cpu": per-step thread CPU s,
        "wall": per-step wall s} over ``steps`` steps after ``warm`` untimed ones.
    """
    import dataclasses

    from fishtail_twin.config import load_config
    from fishtail_twin.core.chain import Chain, ChainState
    from fishtail_twin.core.hydro.fish import FishHydro

    cfg = load_config()
    chain = Chain(cfg.robot, cfg.chain)
    water = FishHydro(cfg.robot, dataclasses.replace(cfg.hydro, threads=threads))
    cpu, wall = [], []
    prof = StepProfile(panel_step_sections())
    for k in range(warm + steps):
        t = k / 50.0
        q, qd, qdd = travelling_wave(t)
        kin = chain.kinematics(ChainState(t, q, qd, qdd, qdd, np.zeros(q.size)))
        if k == warm:
            prof.__enter__()
        c0, w0 = time.thread_time(), time.perf_counter()
        water.step(kin)
        if k >= warm:
            cpu.append(time.thread_time() - c0)
            wall.append(time.perf_counter() - w0)
            prof.end_step()
    prof.__exit__()
    return {"steps": prof.steps, "cpu": cpu, "wall": wall}


def profile_in_tree(tree: str | None, threads: int = 1, steps: int = 100) -> dict:
    """:func:`profile_fish` in a child process, on the package and params files under
    ``tree`` (None: the installed one), with this module's profiler."""
    env = dict(os.environ)
    if tree is not None:
        env["PYTHONPATH"] = os.pathsep.join([tree, env.get("PYTHONPATH", "")])
        env["FISHTAIL_CONFIG"] = os.path.join(tree, "msgs_config")
    args = json.dumps({"threads": threads, "steps": steps})
    # loaded by path (not run as a script, whose folder would shadow stdlib modules)
    code = (
        "import importlib.util as u, json, sys; "
        f"s = u.spec_from_file_location('_step_profile', {str(Path(__file__).resolve())!r}); "
        "m = u.module_from_spec(s); s.loader.exec_module(m); o = json.loads(sys.argv[1]); "
        "print(json.dumps(m.profile_fish(o['threads'], steps=o['steps'])))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, args],
        env=env,
        capture_output=True,
        text=True,
        check=True,
        cwd=tempfile.gettempdir(),
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def baseline_tree(commit: str, where: str) -> str | None:
    """Unpack ``commit``'s package and params files from this checkout's git history
    into ``where``; None if this is not a git checkout that has the commit."""
    root = Path(__file__).resolve().parents[3]
    try:
        archive = subprocess.run(
            ["git", "-C", str(root), "archive", commit, "fishtail_twin", "msgs_config"],
            capture_output=True,
            check=True,
        ).stdout
        subprocess.run(["tar", "-x", "-C", where], input=archive, check=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return where
