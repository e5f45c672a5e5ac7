"""Ptera Software 5.1.0 (``pterasoftware``, bench extra only) on the matched heaving wing.

Ptera's unsteady ring vortex-lattice method runs all steps inside one ``run()``; to time
each step we subclass its solver and stamp the clock where each step starts
(``_initialize_step_vortices``) and where the loop ends (``_finalize_loads``). Step 0's
call of ``_initialize_step_vortices`` builds the bound rings of *every* step up front; that
part is counted as setup, not as step 0. Problem construction (the ``Movement`` generates
the wing of every step) is setup too.

Geometry: one non-symmetric wing from y = 0 to y = b in Ptera's wing axes (x aft, y
spanwise, z up), NACA 0012 cross sections (the VLM uses the mean camber line, i.e. a flat
plate), cosine spacing chordwise and spanwise (as our :func:`rectangular_wing`), heave of
the wing's leading-edge root point along geometry z, ``max_wake_rows`` unset (the wake
keeps every row). Loads: ``Airplane.forceCoefficients_W`` per step; Ptera's wind axes
follow the aerospace convention (x_W forward, z_W down), so lift (up) is -CFZ_W: the
impulsive start, the wing accelerating upward, gives a downward lift (CFZ_W > 0 at step 1).
"""

from __future__ import annotations

import time

import numpy as np

from benchmarks._heaving_wing import RHO, HeavingWingCase, Run
from fishtail_twin.errors import FishtailError

__all__ = ["ptera_available", "ptera_thread_ceiling", "require_ptera", "run_ptera"]

PTERA_VERSION = "5.1.0"


def ptera_available() -> str | None:
    """The installed pterasoftware version, or None."""
    try:
        from importlib.metadata import PackageNotFoundError, version

        return version("pterasoftware")
    except PackageNotFoundError:
        return None


def require_ptera() -> None:
    """Raise a one-line FishtailError if pterasoftware is not installed."""
    if ptera_available() is None:
        raise FishtailError(
            f"pterasoftware is not installed: pip install -r benchmarks/requirements.txt "
            f"(pterasoftware=={PTERA_VERSION}; `make bench` does this)"
        )


def ptera_thread_ceiling() -> int:
    """Threads Ptera's kernel launches may use (3/4 of NUMBA_NUM_THREADS, at least 1).

    Read from Ptera's own (private) rule, which is stable for the pinned version.
    """
    from pterasoftware import _aerodynamics_functions

    return int(_aerodynamics_functions._ceiling())


def _build_problem(case: HeavingWingCase):
    import pterasoftware as ps

    airfoil = ps.geometry.airfoil.Airfoil(name="naca0012")
    root = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=airfoil,
        num_spanwise_panels=case.n_span,
        chord=case.chord,
        spanwise_spacing="cosine",
    )
    tip = ps.geometry.wing_cross_section.WingCrossSection(
        airfoil=airfoil,
        num_spanwise_panels=None,
        chord=case.chord,
        Lp_Wcsp_Lpp=(0.0, case.span, 0.0),
    )
    wing = ps.geometry.wing.Wing(
        wing_cross_sections=[root, tip],
        num_chordwise_panels=case.n_chord,
        chordwise_spacing="cosine",
    )
    airplane = ps.geometry.airplane.Airplane(wings=[wing])
    operating_point = ps.operating_point.OperatingPoint(
        rho=RHO, vCg__E=case.speed, alpha=0.0, nu=1e-6
    )
    section_movements = [
        ps.movements.wing_cross_section_movement.WingCrossSectionMovement(base_wing_cross_section=s)
        for s in (root, tip)
    ]
    wing_movement = ps.movements.wing_movement.WingMovement(
        base_wing=wing,
        wing_cross_section_movements=section_movements,
        ampLer_Gs_Cgs=(0.0, 0.0, case.heave),
        periodLer_Gs_Cgs=(0.0, 0.0, case.period),
        spacingLer_Gs_Cgs=("sine", "sine", "sine"),
    )
    movement = ps.movements.movement.Movement(
        airplane_movements=[
            ps.movements.airplane_movement.AirplaneMovement(
                base_airplane=airplane, wing_movements=[wing_movement]
            )
        ],
        operating_point_movement=ps.movements.operating_point_movement.OperatingPointMovement(
            base_operating_point=operating_point
        ),
        delta_time=case.dt,
        num_cycles=case.cycles,
    )
    if movement.num_steps != case.n_steps:
        raise FishtailError(
            f"Ptera made {movement.num_steps} steps for the case, expected {case.n_steps}"
        )
    return ps.problems.UnsteadyProblem(movement=movement, only_final_results=False)


def _timed_solver_class():
    from pterasoftware.unsteady_ring_vortex_lattice_method import (
        UnsteadyRingVortexLatticeMethodSolver,
    )

    class TimedSolver(UnsteadyRingVortexLatticeMethodSolver):
        """Ptera's solver with a clock stamp at each step's start and the loop's end."""

        def __init__(self, unsteady_problem):  # noqa: ANN001 (Ptera's signature)
            super().__init__(unsteady_problem=unsteady_problem)
            self.stamps: list[float] = []
            self.upfront_init_s = 0.0

        def _initialize_step_vortices(self, step):  # noqa: ANN001 (Ptera's signature)
            self.stamps.append(time.perf_counter())
            out = super()._initialize_step_vortices(step)
            if step == 0:
                self.upfront_init_s = time.perf_counter() - self.stamps[0]
            return out

        def _finalize_loads(self):
            self.stamps.append(time.perf_counter())
            return super()._finalize_loads()

    return TimedSolver


def run_ptera(case: HeavingWingCase, free_wake: bool) -> Run:
    """Run Ptera's unsteady ring VLM on the case with a prescribed or free wake."""
    require_ptera()
    import numba

    t0 = time.perf_counter()
    problem = _build_problem(case)
    solver = _timed_solver_class()(problem)
    build = time.perf_counter() - t0
    solver.run(prescribed_wake=not free_wake, calculate_streamlines=False, show_progress=False)
    stamps = np.array(solver.stamps)
    if stamps.size != case.n_steps + 1:
        raise FishtailError(f"Ptera step stamps: {stamps.size}, expected {case.n_steps + 1}")
    step_s = np.diff(stamps)
    step_s[0] -= solver.upfront_init_s
    cl = np.full(case.n_steps, np.nan)  # NaN where Ptera computed no loads
    for i, sp in enumerate(problem.steady_problems):
        coeffs = sp.airplanes[0].forceCoefficients_W
        if coeffs is not None:
            cl[i] = -float(coeffs[2])
    return Run(
        solver=f"Ptera {ptera_available()}",
        free_wake=free_wake,
        step_s=step_s,
        setup_s=build + solver.upfront_init_s,
        t=case.times(),
        cl=cl,
        body_elements=int(solver.num_panels),
        wake_elements=int(solver.list_num_wake_vortices[-1]),
        threads=min(numba.get_num_threads(), ptera_thread_ceiling()),
    )
