"""Where an offline coupled step goes outside the panel method, for this code and an older.

An offline step (:meth:`fishtail_twin.core.twin.Twin.step` and the record of
:meth:`~fishtail_twin.core.twin.Twin.run`) is the panel step plus the pump, the chain's
generalized-alpha Newton step, the added-mass coupling, the kinematics and the checks.
:func:`profile_twin` charges each of those to a section with the panel step's profiler
(:class:`fishtail_twin.core.hydro.profile.StepProfile`: thread CPU time, exclusive of the
wrapped calls inside), the panel step as one section. :func:`offline_run` times a whole
coupled run (``run_case``) and returns its statistics, for the real-time factor and the
accuracy check.

:func:`in_tree` runs either in a child process on any copy of the package (an older
commit unpacked by :func:`fishtail_twin.core.hydro.profile.baseline_tree`), so that
``fishtail-twin bench twin`` can alternate the code before and after a change in one run.
Like the panel step's profiler, this module imports nothing from the package at module
level: the child loads it by path next to the older package.
"""

from __future__ import annotations

import importlib
import json
import operator
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from fishtail_twin.core.hydro.profile import Label

__all__ = ["offline_sections", "profile_twin", "offline_run", "in_tree"]

#: (module under fishtail_twin.core, dotted attribute, section label); names missing in
#: the profiled version of the package are skipped
_SECTIONS = [
    ("hydro.fish", "FishHydro.step", "panel step (FishHydro.step, all of it)"),
    ("chain.model", "Chain.kinematics", "chain kinematics (water input, record)"),
    ("chain.model", "Chain.dynamics_terms", "Newton: model terms M, g and tangents"),
    ("chain.integrators", "newton", "Newton: iterations, solves, line search"),
    ("chain.model", "generalized_alpha_step", "generalized-alpha update"),
    ("chain.model", "Chain.step", "Chain.step: load, input and result checks"),
    ("twin", "structure_step", "added-mass coupling (rest force, extrapolation)"),
    ("twin", "rest_force", "added-mass coupling (rest force, extrapolation)"),
    ("twin", "_check_chain", "twin checks (chain, loads)"),
    ("twin", "_check_loads", "twin checks (chain, loads)"),
    ("pump", "Pump.advance_to", "pump"),
    ("twin", "Twin.step", "twin step: state objects"),
    ("twin", "Twin.run", "twin run: record"),
]

#: the label of the panel step (what the rest is measured against)
PANEL = _SECTIONS[0][2]


def offline_sections() -> list[tuple[object, str, Label]]:
    """(owner, attribute, label) of the sections of an offline step that exist in the
    imported version of the package."""
    out: list[tuple[object, str, Label]] = []
    for module, dotted, label in _SECTIONS:
        path, _, attr = dotted.rpartition(".")
        try:
            owner = importlib.import_module(f"fishtail_twin.core.{module}")
            owner = operator.attrgetter(path)(owner) if path else owner
        except (ImportError, AttributeError):
            continue
        if hasattr(owner, attr):
            out.append((owner, attr, label))
    return out


def _twin(threads: int):
    import dataclasses

    from fishtail_twin.config import load_config
    from fishtail_twin.core.hydro.fish import FishHydro
    from fishtail_twin.core.twin import Twin

    cfg = load_config()
    cfg = dataclasses.replace(cfg, hydro=dataclasses.replace(cfg.hydro, threads=threads))
    return Twin(cfg, FishHydro(cfg.robot, cfg.hydro))


def profile_twin(steps: int = 100, warm: int = 60, threads: int = 1) -> dict:
    """Profile the default coupled twin's offline steps after ``warm`` untimed ones.

    The steps are taken one at a time through :meth:`Twin.run` (so the record is in).
    First ``steps`` steps with only the panel step wrapped (one wrapper a step): their
    thread CPU time per step, ``"cpu"``, and the panel step's, ``"panel_cpu"``. Then
    ``steps`` steps with every section wrapped (``"steps"``: per-step {section: thread
    CPU s}; the wrappers add their own cost, about 2 us a call).
    """
    from fishtail_twin.core.hydro.profile import StepProfile

    twin = _twin(threads)
    dt = twin.dt
    twin.run(warm * dt)
    cpu = []
    panel = StepProfile([s for s in offline_sections() if s[2] == PANEL])
    with panel:
        for _ in range(steps):
            c0 = time.thread_time()
            twin.run(dt)
            cpu.append(time.thread_time() - c0)
            panel.end_step()
    prof = StepProfile(offline_sections())
    with prof:
        for _ in range(steps):
            twin.run(dt)
            prof.end_step()
    panel_cpu = [st.get(PANEL, 0.0) for st in panel.steps]
    return {"steps": prof.steps, "cpu": cpu, "panel_cpu": panel_cpu}


def offline_run(cycles: float = 10.0, threads: int = 1) -> dict:
    """One offline coupled run at the defaults (``run_case``, panel method), after a
    3-cycle warm-up: wall and process CPU seconds, steps, and its statistics."""
    import dataclasses

    from fishtail_twin.config import load_config
    from fishtail_twin.core.scenario import Case, run_case

    cfg = load_config()
    cfg = dataclasses.replace(cfg, hydro=dataclasses.replace(cfg.hydro, threads=threads))
    run_case(cfg, Case(cycles=3, water="panel"))  # numba kernels loaded, caches warm
    c0, w0 = time.process_time(), time.perf_counter()
    res = run_case(cfg, Case(cycles=cycles, water="panel"))
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    return {
        "cpu_s": cpu,
        "wall_s": wall,
        "steps": res.stats["steps"],
        "sim_s": res.stats["steps"] * cfg.chain.dt_s,
        "stats": dict(res.stats),
        "thrust_n": res.record.thrust_n,
        "tip_y_m": res.record.tip_y_m,
    }


def in_tree(tree: str | None, function: str, **kwargs) -> dict:
    """This module's ``function(**kwargs)`` in a child process, on the package and params
    files under ``tree`` (None: the installed one); its JSON result."""
    env = dict(os.environ)
    if tree is not None:
        env["PYTHONPATH"] = os.pathsep.join([tree, env.get("PYTHONPATH", "")])
        env["FISHTAIL_CONFIG"] = os.path.join(tree, "msgs_config")
    # loaded by path (not run as a script, whose folder would shadow stdlib modules)
    code = (
        "import importlib.util as u, json, sys; "
        f"s = u.spec_from_file_location('_twin_profile', {str(Path(__file__).resolve())!r}); "
        "m = u.module_from_spec(s); s.loader.exec_module(m); "
        "print(json.dumps(getattr(m, sys.argv[1])(**json.loads(sys.argv[2]))))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, function, json.dumps(kwargs)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
        cwd=tempfile.gettempdir(),
    )
    return json.loads(out.stdout.strip().splitlines()[-1])
