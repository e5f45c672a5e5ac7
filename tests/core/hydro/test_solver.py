"""PanelSolver: steady and unsteady checks on bodies with analytic answers, and bad input."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fishtail_twin.core.harmonics import first_harmonic
from fishtail_twin.core.hydro import _kernels as K
from fishtail_twin.core.hydro import shapes as S
from fishtail_twin.core.hydro import validation as V
from fishtail_twin.core.hydro.lattice import lattice_wing
from fishtail_twin.core.hydro.solver import PanelSolver, StepInput
from fishtail_twin.core.hydro.wake import wake_corners
from fishtail_twin.errors import HydroError


def test_sphere_cp_and_added_mass():
    (r,) = V.sphere_case(n_axial=20)  # 800 panels
    # Lamb §92: Cp = 1 - 9/4 sin^2 theta; measured max |error| 0.0049 at 800 panels
    assert r["cp_max_abs_error"] < 0.01
    # added mass = rho V / 2 (Lamb §92); measured -0.64 % at 800 panels
    np.testing.assert_allclose(r["computed"], 0.5, rtol=0.01)
    assert r["net_force_n"] < 1e-9  # d'Alembert


def test_sphere_converges():
    rows = V.sphere_convergence((8, 12, 16))
    errs = [abs(r["rel_error"]) for r in rows]
    cp = [r["cp_max_abs_error"] for r in rows]
    assert errs[0] > errs[1] > errs[2] and cp[0] > cp[1] > cp[2]


def test_spheroid_lateral_added_mass():
    (r,) = V.spheroid_case(aspect=2.0, n_axial=24)
    # Lamb §373: k2 = 0.7042 at a/b = 2 (0.704 to 3 digits); measured -0.22 %
    np.testing.assert_allclose(r["reference"], 0.704, rtol=1e-3)
    np.testing.assert_allclose(r["computed"], r["reference"], rtol=0.01)


@pytest.mark.parametrize("aspect", [4.0, 8.0])
def test_wing_lift_slope_vs_helmbold(aspect):
    (r,) = V.wing_case(aspect_ratio=aspect, n_chord=16, n_span=20)
    # Helmbold 1942, a = 2 pi A / (2 + sqrt(A^2 + 4)): 3.88 (A = 4) and 4.91 (A = 8) per
    # rad; a thick (12 %) section
    # lifts a few % more in potential flow. Measured: pressure +0.3 % / +0.7 %,
    # Kutta-Joukowski -0.8 % / -0.5 % (A = 4 / 8)
    np.testing.assert_allclose(r["computed"], r["reference"], rtol=0.03)
    np.testing.assert_allclose(r["kutta_joukowski_slope"], r["reference"], rtol=0.03)


def test_unsteady_added_mass_matches_matrix():
    """Oscillating sphere, time stepped: F = -M a with M from the added-mass matrix."""
    m = S.sphere(1.0, 12)
    s = PanelSolver(m, rho=1.0, rigid_groups=np.zeros(m.n_panels, dtype=np.int64))
    w, amp, n = 2.0, 0.01, 40
    dt = 2 * np.pi / w / n
    wake, force, acc = None, [], []
    jac = np.zeros((m.vertices.shape[0], 3, 1))
    jac[:, 1, 0] = 1.0
    for k in range(2 * n):
        t = k * dt
        pos = m.vertices.copy()
        pos[:, 1] += amp * np.sin(w * t)
        vel = np.zeros_like(pos)
        vel[:, 1] = amp * w * np.cos(w * t)
        res = s.solve(StepInput(t, pos, vel, jac), wake)
        wake = res.wake
        force.append(res.total_force()[1])
        acc.append(-amp * w * w * np.sin(w * t))
    f, a = np.array(force[n:]), np.array(acc[n:])
    mass = -np.linalg.lstsq(a[:, None], f, rcond=None)[0][0]
    # measured 2.081 vs matrix 2.053 (BDF2 of mu at 40 steps per period)
    np.testing.assert_allclose(mass, res.added_mass[0, 0], rtol=0.02)


@pytest.mark.parametrize("section", ["thick", "lattice"])
def test_force_equals_impulse_rate(section):
    """Heaving wing: the surface loads = -d/dt of the fluid impulse
    rho (sum_body mu n A + sum_wake mu_w n_w A_w) (Lamb §119 / Saffman, Vortex Dynamics
    §4.2), an independent check of the unsteady pressure (thick panels), of the vortex
    force and the unsteady term (lattice), and of the wake bookkeeping."""
    if section == "thick":
        m = S.rectangular_wing(1.0, 4.0, 12, 6)
    else:
        m = lattice_wing(1.0, 4.0, 8, 8)
    s = PanelSolver(
        m,
        rho=1.0,
        free_stream=(-1.0, 0, 0),
        free_wake=False,
        wake_max_rows=200,
        rigid_groups=np.zeros(m.n_panels, dtype=np.int64),
    )
    w, h0, n = 2.0, 0.02, 40
    dt = 2 * np.pi / w / n
    wake, t_all, fy, imp = None, [], [], []
    for k in range(2 * n + 1):
        t = k * dt
        pos = m.vertices.copy()
        pos[:, 1] -= h0 * np.sin(w * t)
        vel = np.zeros_like(pos)
        vel[:, 1] = -h0 * w * np.cos(w * t)
        res = s.solve(StepInput(t, pos, vel), wake)
        wake = res.wake
        wc = wake_corners(wake.lines)
        pd = np.empty((wc.shape[0], 8))
        K.panel_data(wc, pd)
        imp.append(
            (res.mu * res.areas) @ res.normals[:, 1] + (wake.mu.ravel() * pd[:, 6]) @ pd[:, 4]
        )
        fy.append(res.total_force()[1])
        t_all.append(t)
    t_all, fy = np.array(t_all), np.array(fy)
    f_imp = -np.gradient(np.array(imp), dt)
    sel = t_all >= t_all[-1] - 2 * np.pi / w
    a = first_harmonic(t_all[sel], fy[sel], w)
    b = first_harmonic(t_all[sel], f_imp[sel], w)
    # measured, 40 steps per cycle: thick (12 per side) 0.00 % and -0.3 deg, lattice +0.9 %
    # and +0.4 deg (+0.05 % at 160 steps); 6 per side on the thick wing gives -5.6 %
    np.testing.assert_allclose(abs(a), abs(b), rtol=0.03)
    assert abs(np.degrees(np.angle(a / b))) < 2.0


def test_wake_is_truncated_and_stays_finite():
    m = S.rectangular_wing(1.0, 3.0, 4, 4)
    s = PanelSolver(m, rho=1.0, free_stream=(-1.0, 0.1, 0), free_wake=True, wake_max_rows=5)
    wake = None
    for k in range(12):
        res = s.solve(StepInput(0.05 * k, m.vertices, np.zeros_like(m.vertices)), wake)
        wake = res.wake
        assert wake.n_rows <= 5 and wake.lines.shape[0] == wake.n_rows + 1
    assert np.isfinite(wake.lines).all() and np.isfinite(res.pressure).all()


def test_bad_inputs_raise_hydro_error():
    m = S.sphere(1.0, 6)
    s = PanelSolver(m, rho=1.0, free_stream=(-1.0, 0, 0))
    good = StepInput(0.0, m.vertices, np.zeros_like(m.vertices))
    vel = np.zeros_like(m.vertices)
    vel[7, 2] = np.nan
    with pytest.raises(HydroError, match="vertex velocities.*vertex 7"):
        s.solve(dataclasses.replace(good, velocity=vel))
    res = s.solve(good)
    with pytest.raises(HydroError, match="time must increase"):
        s.solve(good, res.wake)
    flat = m.vertices.copy()
    flat[m.panels[5]] = flat[m.panels[5, 0]]  # collapse panel 5 to a point
    with pytest.raises(HydroError, match=r"panel \d+ has zero area"):
        s.solve(dataclasses.replace(good, vertices=flat))
    with pytest.raises(HydroError, match="non-zero free stream"):
        PanelSolver(m, rho=1.0).solve_steady(m.vertices, 10.0)


def test_diverged_strengths_raise():
    """A finite but absurd solution (here forced by a corrupt wake) raises, never returns."""
    m = S.rectangular_wing(1.0, 3.0, 4, 4)
    s = PanelSolver(m, rho=1.0, free_stream=(-1.0, 0, 0), free_wake=False)
    res = s.solve(StepInput(0.0, m.vertices, np.zeros_like(m.vertices)))
    res = s.solve(StepInput(0.1, m.vertices, np.zeros_like(m.vertices)), res.wake)
    bad = dataclasses.replace(res.wake, mu=np.full_like(res.wake.mu, 1e6))
    with pytest.raises(HydroError, match="diverged"):
        s.solve(StepInput(0.2, m.vertices, np.zeros_like(m.vertices)), bad)
