"""The FE model's energies: the follower pressure load and the membrane (NGSolve)."""

from __future__ import annotations

import math

import numpy as np
import pytest

ng = pytest.importorskip("ngsolve")

from netgen.occ import Box, OCCGeometry, X  # noqa: E402

from fishtail_twin.fe.model import (  # noqa: E402
    Material,
    TailProblem,
    follower_load,
    membrane_energy,
)


@pytest.fixture(scope="module")
def hollow_box():
    """A 30 mm cube with a closed 10 x 12 x 14 mm cavity (faces 'cav'), clamped at x = 0."""
    outer = Box((0, 0, 0), (0.03, 0.03, 0.03))
    outer.faces.Min(X).name = "root"
    cavity = Box((0.01, 0.009, 0.008), (0.02, 0.021, 0.022))
    for f in cavity.faces:
        f.name = "cav"
    shape = outer - cavity
    shape.mat("silicone")
    return ng.Mesh(OCCGeometry(shape).GenerateMesh(maxh=0.008))


def _deform(problem):
    """A smooth, large, non-affine displacement of the free part, m."""
    cf = 0.003 * ng.CF(
        (ng.sin(60 * ng.y) * ng.x / 0.03, ng.cos(50 * ng.z) * ng.x / 0.03, ng.x * ng.y / 0.03**2)
    )
    for k in range(3):
        problem.gfu.components[k].Set(cf[k])


def test_pressure_potential_is_the_follower_load(hollow_box):
    """d(-p V)/du [v] = int p J F^-T N . v dA on a deformed state (Bonet & Wood eq. 8.32):
    the closed cavity's pressure potential gives exactly the follower load."""
    p = 1.0e5
    mat = Material(1e6, 0.45, 1000.0)
    problem = TailProblem(hollow_box, {"silicone": mat}, 2, pressure_faces="cav")
    # isolate the pressure term: a problem without it, same space layout
    plain = TailProblem(hollow_box, {"silicone": mat}, 2)
    _deform(problem)
    plain.gfu.vec.data = problem.gfu.vec
    problem.load.Set(p)
    r_all, r_plain = problem.gfu.vec.CreateVector(), problem.gfu.vec.CreateVector()
    problem.a.Apply(problem.gfu.vec, r_all)
    plain.a.Apply(plain.gfu.vec, r_plain)
    r_pressure = (r_all - r_plain).Evaluate()
    ux, uy, uz = (problem.gfu.components[k] for k in range(3))
    vx, vy, vz, _ = problem.fes.TestFunction()
    lf = ng.LinearForm(problem.fes)
    lf += follower_load(ux, uy, uz, p, vx, vy, vz) * ng.ds("cav")
    lf.Assemble()
    a, b = np.asarray(r_pressure), np.asarray(lf.vec)
    np.testing.assert_allclose(a, b, atol=1e-10 * np.max(np.abs(b)))
    assert np.max(np.abs(b)) > 1.0  # the load is there


def test_membrane_is_frame_indifferent(hollow_box):
    """A rigid rotation by 40 degrees stores no membrane energy; a 1 % stretch does."""
    fes = ng.FESpace([ng.H1(hollow_box, order=2)] * 3)
    gfu = ng.GridFunction(fes)
    c, s = math.cos(0.7), math.sin(0.7)
    field = ((c - 1) * ng.x - s * ng.y, s * ng.x + (c - 1) * ng.y, 0 * ng.x)
    for k in range(3):
        gfu.components[k].Set(field[k])
    u = gfu.components
    w = membrane_energy(u[0], u[1], u[2], 1e-4, 3e9, 0.4)
    rigid = ng.Integrate(w, hollow_box, ng.BND, definedon=hollow_box.Boundaries("cav"))
    gfu.components[0].Set(0.01 * ng.x)
    gfu.components[1].Set(0 * ng.x)
    stretched = ng.Integrate(
        membrane_energy(u[0], u[1], u[2], 1e-4, 3e9, 0.4),
        hollow_box,
        ng.BND,
        definedon=hollow_box.Boundaries("cav"),
    )
    assert abs(rigid) < 1e-9 * stretched and stretched > 0


def test_newton_failure_names_the_load_level(hollow_box):
    """Far past the cavity's ballooning limit, load stepping gives up with a clear error
    naming the level that failed and the last one reached."""
    import dataclasses

    from fishtail_twin.config import load_named_section
    from fishtail_twin.fe.solve import FeSolveError, solve_levels

    fe = dataclasses.replace(load_named_section("fe"), max_step_halvings=1, newton_max_iterations=4)
    mat = Material(1e6, 0.45, 1000.0)
    problem = TailProblem(hollow_box, {"silicone": mat}, 2, pressure_faces="cav")
    reached = []
    with pytest.raises(FeSolveError, match=r"did not converge at load .* Pa") as info:
        solve_levels(problem, [1e4, 5e7], 1.0, fe, reached.append, unit="Pa")
    assert reached == [1e4] and info.value.reached >= 1e4
    assert "last converged load" in str(info.value)
