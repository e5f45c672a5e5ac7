"""The fin's cached velocity at its vortex-force points (group_cache.py) against the direct
Biot-Savart sum."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from fishtail_twin.config import load_config
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.core.hydro import _kernels as K
from fishtail_twin.core.hydro.fish import FishHydro
from fishtail_twin.core.hydro.group_cache import GroupPointVelocity, rigid_rotation
from fishtail_twin.core.hydro.profile import travelling_wave


def test_rigid_rotation_recovers_a_rotation():
    rng = np.random.default_rng(3)
    pts = rng.normal(size=(20, 3))
    rot = Rotation.from_rotvec([0.3, -1.1, 0.7]).as_matrix()
    moved = pts @ rot.T + [1.0, -2.0, 0.5]
    np.testing.assert_allclose(rigid_rotation(pts, moved), rot, rtol=0, atol=1e-14)
    flat = pts.copy()
    flat[:, 2] = 0.0  # coplanar points (a flat lattice) still fix the rotation
    np.testing.assert_allclose(rigid_rotation(flat, flat @ rot.T), rot, rtol=0, atol=1e-13)


def test_cached_fin_velocity_equals_the_direct_sum():
    cfg = load_config()
    chain = Chain(cfg.robot, cfg.chain)
    water = FishHydro(cfg.robot, cfg.hydro)
    solver = water.solver
    cache = solver._load_points
    assert cache is not None and cache.sources.size and cache.segments.size
    for k in range(12):
        t = k / 25
        q, qd, qdd = travelling_wave(t)
        water.step(chain.kinematics(ChainState(t, q, qd, qdd, qdd, np.zeros(4))))
        res = water.result
        corners = solver.mesh.corners(water._vertices)
        pdata = np.empty((corners.shape[0], 8))
        K.panel_data(corners, pdata)
        flow = solver.flow(water._vertices, corners, pdata, res.sigma, res.mu, res.wake)
        # the points the solver evaluates (with its mirror: one of each pair off the edges)
        pts = res.seg_center[solver._load_pairs[0]]
        direct = flow.velocity(pts, body_core=0.0)
        cached = cache.velocity(flow, pts)
        # the fin turns by up to 0.56 rad here: the cached part is turned with it; the two
        # sums differ by rounding (measured 1.3e-11 of the largest velocity)
        np.testing.assert_allclose(cached, direct, rtol=0, atol=1e-10 * np.abs(direct).max())


def test_no_cache_without_a_rigid_group():
    cfg = load_config()
    water = FishHydro(cfg.robot, cfg.hydro)
    s = water.solver
    groups = np.full(s.mesh.n_panels, -1, dtype=np.int64)
    assert (
        GroupPointVelocity.for_segments(s.mesh, s.segments, groups, s._bound, s._seg_panel) is None
    )
