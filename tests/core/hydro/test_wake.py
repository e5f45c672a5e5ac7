"""Wake shedding: the newest line's age f' and direction, older lines at midpoint ages."""

from __future__ import annotations

import numpy as np
import pytest

from fishtail_twin.core.hydro.lattice import lattice_wing
from fishtail_twin.core.hydro.reference2d import hurwitz_zeta
from fishtail_twin.core.hydro.shapes import rectangular_wing
from fishtail_twin.core.hydro.solver import PanelSolver, StepInput
from fishtail_twin.core.hydro.wake import SHED_FRACTION, trailing_edge_slip


def test_shed_fraction_is_the_zeta_condition():
    # newest line at f', older at (j + 1/2): f'^(-1/2) + zeta(1/2, 3/2) = 0 (docs)
    z = hurwitz_zeta(0.5, 1.5)
    np.testing.assert_allclose(z, -2.019112, atol=1e-6)
    np.testing.assert_allclose(SHED_FRACTION, z**-2, rtol=1e-5)
    # and the all-lines-at-(j + f) optimum is the zero of zeta(1/2, f)
    assert abs(hurwitz_zeta(0.5, 0.302722)) < 1e-5


@pytest.mark.parametrize("mesh", ["lattice", "thick"])
def test_prescribed_wake_line_ages(mesh):
    """A wing at rest in U = 1: line 1 at f' U dt behind the trailing edge, line j >= 2 at
    (j - 1/2) U dt (the midpoint of the interval it represents), and the starting line
    (the impulsive start at t = 0, an instant rather than an interval) at U t."""
    m = lattice_wing(1.0, 4.0, 4, 4) if mesh == "lattice" else rectangular_wing(1.0, 4.0, 4, 4)
    s = PanelSolver(m, rho=1.0, free_stream=(-1.0, 0, 0), free_wake=False)
    dt, wake = 0.1, None
    for k in range(6):
        wake = s.solve(StepInput(k * dt, m.vertices, np.zeros_like(m.vertices)), wake).wake
    behind = m.vertices[m.te_vertices, 0][None] - wake.lines[..., 0]  # (R + 1, Nte + 1)
    np.testing.assert_allclose(behind[0], 0.0, atol=1e-15)
    np.testing.assert_allclose(behind[1], SHED_FRACTION * dt, rtol=1e-12)
    for j in range(2, behind.shape[0] - 1):
        np.testing.assert_allclose(behind[j], (j - 0.5) * dt, rtol=1e-12)
    np.testing.assert_allclose(behind[-1], 5 * dt, rtol=1e-12)


def test_lattice_wake_leaves_tangentially_at_the_edge_speed():
    """Heaving lattice wing: w has the speed |V_inf - V_TE| along the sheet (no y part);
    a thick trailing edge keeps V_inf - V_TE."""
    v_inf = np.array([-1.0, 0.0, 0.0])
    for mesh, tangential in (
        (lattice_wing(1.0, 4.0, 4, 4), True),
        (rectangular_wing(1.0, 4.0, 4, 4), False),
    ):
        vel = np.zeros_like(mesh.vertices)
        vel[:, 1] = 0.3  # heaving up
        w = trailing_edge_slip(mesh, mesh.vertices, vel, v_inf)
        rel = v_inf - vel[mesh.te_vertices]
        if tangential:
            np.testing.assert_allclose(w[:, 1], 0.0, atol=1e-15)
            np.testing.assert_allclose(np.linalg.norm(w, axis=1), np.linalg.norm(rel, axis=1))
            assert np.all(w[:, 0] < 0)  # aft
        else:
            np.testing.assert_allclose(w, rel)
