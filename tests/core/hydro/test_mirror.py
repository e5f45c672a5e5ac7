"""Mirror symmetry about z = 0 (mirror.py): the half-size solve is the full solve, and it
turns itself off at the first step that is not symmetric."""

from __future__ import annotations

import numpy as np
import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.core.hydro import _kernels as K
from fishtail_twin.core.hydro.fish import FishHydro
from fishtail_twin.core.hydro.lattice import lattice_wing
from fishtail_twin.core.hydro.mirror import REFLECT, find_mirror
from fishtail_twin.core.hydro.profile import travelling_wave
from fishtail_twin.core.hydro.solver import PanelSolver, StepInput
from fishtail_twin.errors import HydroError


@pytest.fixture(scope="module")
def cfg_chain():
    cfg = load_config()
    return cfg, Chain(cfg.robot, cfg.chain)


def _swim(cfg, chain, mirror, steps=51, per_cycle=25):
    water = FishHydro(cfg.robot, cfg.hydro, mirror=mirror)
    out = []
    for k in range(steps):
        t = k / per_cycle
        q, qd, qdd = travelling_wave(t)
        out.append(water.step(chain.kinematics(ChainState(t, q, qd, qdd, qdd, np.zeros(4)))))
    return water, out


def test_fish_mesh_is_its_own_image(cfg_chain):
    cfg, _ = cfg_chain
    water = FishHydro(cfg.robot, cfg.hydro)
    m = water.solver.mirror
    assert m is not None
    mesh = water.geometry.mesh
    assert m.rows.size == mesh.n_panels // 2  # no panel straddles z = 0 on the fish
    assert (m.panel[m.panel] == np.arange(mesh.n_panels)).all()
    # panel data are mirror images (centroid and area do not depend on the corner order)
    c = mesh.corners()
    pd = np.empty((c.shape[0], 8))
    K.panel_data(c, pd)
    np.testing.assert_allclose(pd[m.panel, 0:3] * REFLECT, pd[:, 0:3], rtol=0, atol=1e-15)
    np.testing.assert_allclose(pd[m.panel, 3:6] * REFLECT, pd[:, 3:6], rtol=0, atol=1e-14)
    np.testing.assert_allclose(pd[m.panel, 6], pd[:, 6], rtol=1e-13)


def test_mirror_solve_equals_full_solve(cfg_chain):
    """Two beat cycles, free wake, still water: the same loads to rounding."""
    cfg, chain = cfg_chain
    half, loads_h = _swim(cfg, chain, mirror=None)
    full, loads_f = _swim(cfg, chain, mirror=False)
    assert half.solver.mirror is not None and full.solver.mirror is None
    for name in ("joint_torques", "added_mass", "power"):
        a = np.array([getattr(ld, name) for ld in loads_h])
        b = np.array([getattr(ld, name) for ld in loads_f])
        # measured 1e-11 of the largest value; exact in exact arithmetic
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9 * np.abs(b).max())
    for name in ("force", "link_forces"):
        a = np.array([getattr(ld, name) for ld in loads_h])
        b = np.array([getattr(ld, name) for ld in loads_f])
        scale = np.abs(b).max()
        np.testing.assert_allclose(a[..., :2], b[..., :2], rtol=0, atol=1e-9 * scale)
        # vertical forces vanish by symmetry: to rounding with the mirror; without it the
        # rounding grows (measured 3e-9 of the largest force after two cycles)
        assert np.abs(a[..., 2]).max() < 1e-12 * scale
        assert np.abs(b[..., 2]).max() < 1e-7 * scale
    # the full solve's wake points on z = 0 drift off it by rounding (measured 1e-11 m)
    np.testing.assert_allclose(half.wake.lines, full.wake.lines, rtol=0, atol=1e-9)


def _heave(mesh, t):
    y, yd = 0.02 * np.sin(5.0 * t), 0.1 * np.cos(5.0 * t)
    pos = mesh.vertices.copy()
    pos[:, 1] += y
    vel = np.zeros_like(pos)
    vel[:, 1] = yd
    return pos, vel


def test_asymmetric_step_turns_the_mirror_off():
    mesh = lattice_wing(0.1, 0.4, 4, 6)
    groups = np.zeros(mesh.n_panels, dtype=np.int64)
    kw = dict(rho=1000.0, free_stream=(-1.0, 0.0, 0.0), free_wake=True, rigid_groups=groups)
    half, full = PanelSolver(mesh, **kw), PanelSolver(mesh, mirror=False, **kw)
    assert half.mirror is not None
    wh = wf = None
    lift_h, lift_f = [], []
    for k in range(16):
        t = 0.01 * k
        pos, vel = _heave(mesh, t)
        if k >= 8:  # a roll: the z = 0 plane is no longer a plane of symmetry
            vel[:, 1] += 0.05 * mesh.vertices[:, 2]
        rh = half.solve(StepInput(t, pos, vel), wh)
        rf = full.solve(StepInput(t, pos, vel), wf)
        wh, wf = rh.wake, rf.wake
        lift_h.append(rh.total_force()[1])
        lift_f.append(rf.total_force()[1])
        assert (half.mirror is not None) == (k < 8)
    np.testing.assert_allclose(lift_h, lift_f, rtol=1e-9, atol=1e-12)


def test_mirror_true_needs_a_symmetric_mesh():
    mesh = lattice_wing(0.1, 0.4, 4, 6)
    shifted = type(mesh)(**{**mesh.__dict__, "vertices": mesh.vertices + [0.0, 0.0, 0.05]})
    assert find_mirror(shifted, shifted.segments()) is None
    with pytest.raises(HydroError, match="not symmetric about z = 0"):
        PanelSolver(shifted, rho=1000.0, mirror=True)
    assert PanelSolver(shifted, rho=1000.0).mirror is None  # the default: full solve
    with pytest.raises(HydroError, match="not symmetric about z = 0"):
        PanelSolver(mesh, rho=1000.0, free_stream=(-1.0, 0.0, 0.1), mirror=True)
