"""Matched heaving wing: our panel solver against Ptera Software 5.1.0, in one run.

Issue 3, Performance: on a heaving rectangular wing with the same spanwise x chordwise
lattice, the same steps and the same wake length, our step should be at least 3x faster
than Ptera Software's (``pterasoftware`` from PyPI, bench extra only). Both lifts are
compared with 2D Theodorsen. The case and our half are in :mod:`._heaving_wing`, Ptera's
half in :mod:`._ptera_adapter`.

Protocol: numba kernels are compiled (or loaded from the disk cache) on a tiny case of
both solvers and both wake models before any timed run; the cold compile time is measured
separately in a child process with an empty ``NUMBA_CACHE_DIR``. Timed runs alternate
ours / Ptera in this process; each solver's run with the smallest total of ``repeats`` is
reported (the machine is shared, so the fastest run is the least disturbed one).
"""

from __future__ import annotations

import cmath
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from dataclasses import replace

NAME = "ptera"

TARGET_SPEEDUP = 3.0


def _warm_up() -> dict[str, float]:
    """First calls of both solvers (both wake models) on a tiny case, s each."""
    from benchmarks._heaving_wing import matched_case, run_ours
    from benchmarks._ptera_adapter import run_ptera

    tiny = matched_case(n_chord=3, n_span=3, steps_per_cycle=8, cycles=1)
    out = {}
    for name, fn in (("ours", run_ours), ("ptera", run_ptera)):
        t0 = time.perf_counter()
        fn(tiny, False)
        fn(tiny, True)
        out[name] = time.perf_counter() - t0
    return out


def _compile_probe() -> None:
    """Child-process entry: print the warm-up times as JSON (run with a cold cache)."""
    print(json.dumps(_warm_up()))


def _cold_compile() -> dict[str, float] | None:
    """Warm-up times in a child process whose numba cache starts empty, or None on failure."""
    with tempfile.TemporaryDirectory(prefix="numba_cold_") as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        code = "from benchmarks.ptera import _compile_probe; _compile_probe()"
        proc = subprocess.run(
            [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=600
        )
    if proc.returncode != 0:
        return None
    return json.loads(proc.stdout.strip().splitlines()[-1])


@contextmanager
def _single_thread():
    """numba and BLAS limited to one thread (threadpoolctl comes with pterasoftware)."""
    import numba
    from threadpoolctl import threadpool_limits

    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        with threadpool_limits(limits=1, user_api="blas"):
            yield
    finally:
        numba.set_num_threads(threads)


@contextmanager
def _full_solve():
    """Our solver without its mirror plane (the wing is symmetric about midspan, z = 0:
    by default we solve one half, :mod:`fishtail_twin.core.hydro.mirror`; Ptera solves
    all of it), for the like-for-like row."""
    from fishtail_twin.core.hydro import solver

    find = solver.find_mirror
    solver.find_mirror = lambda *args, **kwargs: None
    try:
        yield
    finally:
        solver.find_mirror = find


def _best(runs):
    return min(runs, key=lambda r: r.total_s)


def _phase_deg(cl_hat: complex, case) -> float:
    """Phase of the lift relative to the heave y = h0 sin(wt) = Re(-i h0 e^{iwt}), deg."""
    return math.degrees(cmath.phase(cl_hat / (-1j * case.heave)))


def _row(run, case, cl_ref: complex) -> str:
    cl_hat = run.cl_last_cycle(case)
    amp, ref = abs(cl_hat), abs(cl_ref)
    return (
        f"| {'free' if run.free_wake else 'prescribed'} | {run.solver} | {run.body_elements} "
        f"| {run.wake_elements} | {run.threads} | {run.median_ms:.1f} "
        f"| {run.last_cycle_median_ms(case.steps_per_cycle):.1f} | {run.total_s:.2f} "
        f"| {run.setup_s:.2f} | {amp:.3f} | {amp / ref - 1:+.1%} | {_phase_deg(cl_hat, case):.0f} |"
    )


def run(quick: bool = False) -> str:
    """Run the matched comparison; return the Markdown section.

    Args:
        quick: prescribed wake only, one repetition, no cold-compile child process.
    """
    import numba
    from tqdm import tqdm

    from benchmarks._heaving_wing import matched_case, run_ours, theodorsen_cl
    from benchmarks._ptera_adapter import (
        ptera_available,
        ptera_thread_ceiling,
        require_ptera,
    )
    from benchmarks._ptera_adapter import run_ptera as _run_ptera
    from fishtail_twin.core.hydro.validation import helmbold_slope

    require_ptera()
    load_start = os.getloadavg()
    case = matched_case()
    cl_ref = theodorsen_cl(case)
    modes = (False,) if quick else (False, True)
    repeats = 1 if quick else 2

    cold = None if quick else _cold_compile()
    warm = _warm_up()

    # alternate the solvers within each repetition so that load bursts hit all of them
    variants = ("ours", "ours-1t", "ours-1t-full", "ptera")
    jobs = [(free, who) for free in modes for _ in range(repeats) for who in variants]
    jobs.append((False, "naca0012"))
    results: dict[tuple[bool, str], list] = {}
    bar = tqdm(jobs, desc="bench ptera", file=sys.stderr, disable=not sys.stderr.isatty())
    for free, who in bar:
        if who == "ptera":
            r = _run_ptera(case, free)
        elif who == "naca0012":  # for its lift; one thread is the less load-sensitive timing
            with _single_thread():
                r = run_ours(replace(case, section="naca0012"), free)
            r.solver += ", 1 thread"
        elif who == "ours-1t":
            with _single_thread():
                r = run_ours(case, free)
            r.solver += ", 1 thread"
        elif who == "ours-1t-full":
            with _single_thread(), _full_solve():
                r = run_ours(case, free)
            r.solver += ", 1 thread, no mirror"
        else:
            r = run_ours(case, free)
        results.setdefault((free, who), []).append(r)
    load_end = os.getloadavg()

    n_wake_rows = case.n_steps
    lines = [
        f"### Matched heaving wing: our panel method vs Ptera Software {ptera_available()}",
        "",
        f"Rectangular wing c = {case.chord} m, b = {case.span} m (AR {case.aspect_ratio:g}), "
        f"U = {case.speed} m/s, heave h0 = {case.heave} m (h0/c = {case.heave / case.chord:g}), "
        f"k = {case.k}, {case.steps_per_cycle} steps per cycle (dt = {case.dt * 1e3:.2f} ms), "
        f"{case.cycles} cycles = {case.n_steps} steps, every wake row kept (no truncation). "
        f"Lattice {case.n_chord} chordwise x {case.n_span} spanwise: Ptera and our lattice "
        f"have {case.n_chord * case.n_span} bound rings each (ours with Lan's chordwise and "
        "the Gauss-Chebyshev spanwise placement); the closed NACA 0012 has "
        f"{case.n_chord} panels on each side x {case.n_span} plus the tip caps; all shed "
        f"{case.n_span} wake strips. "
        f"Our wake holds {n_wake_rows} rows at the last step (its row 0 is the Kutta row at "
        f"the trailing edge), Ptera's {n_wake_rows - 1} (its Kutta leg is the back leg of the "
        "trailing-edge bound ring). Our primary geometry is the zero-thickness lattice, the "
        "same model as Ptera's; the NACA 0012 row shows the thickness effect.",
        "",
        "| wake | solver | body elements | wake elements (last step) | threads "
        "| median step (ms) | last-cycle median (ms) | total of steps (s) | setup (s) "
        "| C_L amplitude, last cycle | vs Theodorsen 2D | lift phase vs heave (deg) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    best = {key: _best(runs) for key, runs in results.items()}
    for free in modes:
        lines += [_row(best[(free, who)], case, cl_ref) for who in variants]
    lines.append(_row(best[(False, "naca0012")], case, cl_ref))
    phase_ref = _phase_deg(cl_ref, case)
    lines += [
        f"| - | Theodorsen 2D (NACA Rep. 496) | - | - | - | - | - | - | - "
        f"| {abs(cl_ref):.3f} | - | {phase_ref:.0f} |",
        "",
        "| wake | ours | Ptera / ours, median step | Ptera / ours, total | target | met |",
        "|---|---|---|---|---|---|",
    ]
    for free in modes:
        ptera = best[(free, "ptera")]
        for who in ("ours", "ours-1t", "ours-1t-full"):
            ours = best[(free, who)]
            r_med = ptera.median_ms / ours.median_ms
            r_tot = ptera.total_s / ours.total_s
            ok = "yes" if min(r_med, r_tot) >= TARGET_SPEEDUP else "**no**"
            lines.append(
                f"| {'free' if free else 'prescribed'} | {ours.solver} "
                f"| {r_med:.2f}x | {r_tot:.2f}x | >= {TARGET_SPEEDUP:g}x | {ok} |"
            )
    ours_p, ptera_p = best[(False, "ours")], best[(False, "ptera")]
    diff = abs(ours_p.cl_last_cycle(case)) / abs(ptera_p.cl_last_cycle(case)) - 1
    dphase = _phase_deg(ours_p.cl_last_cycle(case), case) - _phase_deg(
        ptera_p.cl_last_cycle(case), case
    )
    lines += [
        "",
        "| compile | ours | Ptera |",
        "|---|---|---|",
    ]
    if cold is not None:
        lines.append(
            f"| cold (child process, empty NUMBA_CACHE_DIR; tiny case, both wakes) "
            f"| {cold['ours']:.1f} s | {cold['ptera']:.1f} s |"
        )
    elif not quick:
        lines.append("| cold (child process) | failed | failed |")
    lines += [
        f"| first calls in this process (numba disk cache) | {warm['ours']:.1f} s "
        f"| {warm['ptera']:.1f} s |",
        "",
        "Notes:",
        "",
        f"- Lift: whole-wing C_L = L / (1/2 rho U^2 c b), first harmonic over the last "
        f"{case.steps_per_cycle} steps. Theodorsen is 2D; an AR-6 wing carries less lift "
        "through finite-span downwash (Helmbold's steady lift-slope ratio to 2 pi at AR "
        f"{case.aspect_ratio:g} is {helmbold_slope(case.aspect_ratio) / (2 * math.pi):.2f}; "
        "the unsteady reduction at k = 0.5 is smaller). Our prescribed-wake lattice "
        f"and Ptera's lattice differ by {diff:+.1%} in C_L amplitude and by {dphase:+.0f} deg "
        f"in lift phase (Ptera is {_phase_deg(ptera_p.cl_last_cycle(case), case) - phase_ref:+.0f} "
        "deg from Theodorsen's).",
        f"- Threads: {os.cpu_count()} CPUs, NUMBA_NUM_THREADS = "
        f"{numba.config.NUMBA_NUM_THREADS}, threading layer {numba.threading_layer()}. Our "
        f"kernels use numba's {ours_p.threads} threads by default; the '1 thread' rows limit "
        "numba and BLAS to one thread each, as Ptera runs. Ptera's kernel launches use "
        "at most 3/4 of NUMBA_NUM_THREADS = "
        f"{ptera_thread_ceiling()} and it limits BLAS to 1 thread for small lattices.",
        "- Symmetry: the wing is its own mirror image about midspan (z = 0), so by default "
        "our solver builds one row per mirror pair and evaluates the free wake's velocity at "
        "one point of each pair (`fishtail_twin/core/hydro/mirror.py`, the same solution to "
        "rounding); Ptera solves the whole wing. The 'no mirror' rows solve the whole wing "
        "too.",
        f"- Shared machine: load average {load_start[0]:.1f} at the start and "
        f"{load_end[0]:.1f} at the end; best of {repeats} alternating run(s) per solver by "
        "total. Step time covers kinematics, solve, wake update and loads; setup is problem "
        "and mesh construction (Ptera: also its up-front build of every step's bound rings).",
    ]
    return "\n".join(lines)
