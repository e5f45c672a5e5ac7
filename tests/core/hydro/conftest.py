"""Shared fixtures of the panel-method tests: compile the numba kernels once per session."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.fixture(scope="session", autouse=True)
def compiled_kernels():
    """Run every kernel once on a tiny mesh so no test pays the compile (or cache load)."""
    from fishtail_twin.core.hydro import shapes
    from fishtail_twin.core.hydro.lattice import lattice_wing
    from fishtail_twin.core.hydro.solver import PanelSolver, StepInput
    from fishtail_twin.core.hydro.threads import set_solver_threads

    set_solver_threads(1)  # the machine has 2 shared cores: 1 thread is much faster

    wing = shapes.rectangular_wing(1.0, 2.0, 3, 3)
    solver = PanelSolver(wing, rho=1.0, free_stream=(-1.0, 0.0, 0.0))
    res = solver.solve(StepInput(0.0, wing.vertices, np.zeros_like(wing.vertices)))
    solver.solve(StepInput(0.1, wing.vertices, np.zeros_like(wing.vertices)), res.wake)
    thin = lattice_wing(1.0, 2.0, 3, 3)
    solver = PanelSolver(thin, rho=1.0, free_stream=(-1.0, 0.0, 0.0))
    res = solver.solve(StepInput(0.0, thin.vertices, np.zeros_like(thin.vertices)))
    solver.solve(StepInput(0.1, thin.vertices, np.zeros_like(thin.vertices)), res.wake)
    return True
