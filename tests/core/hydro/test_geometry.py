"""Meshes: closure, orientation, volumes, trailing edges, fish deformation, bad input."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.core.hydro import geometry as G
from fishtail_twin.core.hydro import shapes as S
from fishtail_twin.core.hydro.fish_geometry import fish_mesh
from fishtail_twin.errors import ConfigError, HydroError


@pytest.fixture(scope="module")
def cfg():
    return load_config()


def test_sphere_and_spheroid_volumes_converge():
    # exact volumes 4/3 pi R^3 and 4/3 pi a b^2; inscribed polyhedra are smaller
    errs = []
    for n in (8, 16):
        m = S.sphere(1.0, n)
        errs.append(1 - m.volume() / (4 / 3 * np.pi))
    assert 0 < errs[1] < errs[0] < 0.07  # measured 6.3 % and 1.6 %
    s = S.prolate_spheroid(2.0, 1.0, 16, 32)
    np.testing.assert_allclose(s.volume(), 4 / 3 * np.pi * 2.0, rtol=0.02)


def test_wing_volume_and_trailing_edge():
    m = S.rectangular_wing(0.5, 2.0, 10, 8)
    # NACA 0012 section area = 0.0822 c^2 (Abbott & von Doenhoff); cosine panels inscribe it
    np.testing.assert_allclose(m.volume(), 0.0822 * 0.25 * 2.0, rtol=0.03)
    assert m.n_te == 8
    te = m.vertices[m.te_vertices]
    np.testing.assert_allclose(te[:, 0], -0.5, atol=1e-12)
    assert np.all(np.diff(te[:, 2]) > 0) or np.all(np.diff(te[:, 2]) < 0)
    # the upper panel runs te[k] -> te[k+1]; upper is +y
    up = m.vertices[m.panels[m.te_upper]].mean(axis=1)
    lo = m.vertices[m.panels[m.te_lower]].mean(axis=1)
    assert (up[:, 1] > 0).all() and (lo[:, 1] < 0).all()
    for k, p in enumerate(m.panels[m.te_upper].tolist()):
        a, b = m.te_vertices[k], m.te_vertices[k + 1]
        assert any(p[e] == a and p[(e + 1) % 4] == b for e in range(4))
    # no neighbour links across the trailing edge
    for u, low in zip(m.te_upper, m.te_lower, strict=True):
        assert low not in m.neighbors[u]


def test_thin_plate_is_closed():
    m = S.thin_plate(0.1, 0.3, 0.002, 6, 6)
    assert m.volume() > 0 and m.n_te == 6


def test_errors_name_the_panel():
    m = S.sphere(1.0, 6)
    bad = m.vertices.copy()
    bad[3] = np.nan
    with pytest.raises(HydroError, match="vertex 3"):
        G.check_vertices(bad)
    panels = m.panels.copy()
    panels[5] = [panels[5, 0]] * 4
    with pytest.raises(HydroError, match="panel 5 has zero area"):
        G.check_panels(m.vertices, panels)
    with pytest.raises(HydroError, match="not closed"):
        G.check_closed(m.panels[1:])


def test_fish_mesh_default_and_fine(cfg):
    fk = fish_mesh(cfg.robot, cfg.hydro)
    m = fk.mesh
    h = cfg.hydro
    around = 2 * h.fin_panels_spanwise + 4
    assert m.thin.sum() == h.fin_panels_chordwise * h.fin_panels_spanwise
    assert np.all(m.thin == (np.arange(m.n_panels) >= m.thick.sum()))  # thick first
    assert m.thick.sum() % around == 0
    assert m.n_te == h.fin_panels_spanwise and (m.te_lower == -1).all()
    parts = np.bincount(m.part)
    assert parts.size == cfg.robot.n_links + 2 and (parts > 0).all()
    te = m.vertices[m.te_vertices]
    tail_tip = -(cfg.robot.tail_length_m + cfg.robot.fin_chord_m)
    np.testing.assert_allclose(te[:, 0], tail_tip, atol=1e-12)
    # the outermost bound lines sit at the Gauss-Chebyshev nodes, just inside the rims
    ns = h.fin_panels_spanwise + 1
    span = cfg.robot.fin_span_m * np.cos(np.pi / (2 * ns))
    np.testing.assert_allclose(np.ptp(te[:, 2]), span, rtol=1e-12)
    fine = fish_mesh(cfg.robot, cfg.hydro, "fine").mesh
    assert fine.n_panels > 3 * m.n_panels
    # inscribed polyhedra: the volume grows toward the body's with refinement (measured
    # 0.802 / 0.868 / 0.895 e-3 m^3: the coarse fore body, whose resolution does not move
    # the tail's loads, docs/mesh_convergence_notes.md)
    finer = dataclasses.replace(
        h, body_panels_axial=48, tail_panels_per_link=16, fin_root_panels=24, fin_panels_spanwise=32
    )
    v = [m.volume(), fine.volume(), fish_mesh(cfg.robot, finer).mesh.volume()]
    assert v[0] < v[1] < v[2] and v[2] - v[1] < v[1] - v[0]


def test_fin_lattice_joins_the_body_without_gap_or_double_sheet(cfg):
    """Every edge of the lattice's root row is an edge of exactly two closed-body panels
    (the fairing's sharp edge): shared vertices, one sheet, and the closed part is closed."""
    m = fish_mesh(cfg.robot, cfg.hydro).mesh
    G.check_closed(m.panels[m.thick])
    edges = G._edges(m.panels)
    n_s = cfg.hydro.fin_panels_spanwise
    root = m.panels[m.thick.sum() : m.thick.sum() + n_s]  # rings (0, j): corners 0 -> 3 at the root
    for ring in root:
        a, b = int(ring[0]), int(ring[3])
        uses = edges[(min(a, b), max(a, b))]
        assert sum(not m.thin[p] for p, _, _ in uses) == 2 and len(uses) == 3
    # and no other lattice edge touches the closed body
    thin_v = np.unique(m.panels[m.thin])
    thick_v = np.unique(m.panels[m.thick])
    shared = np.intersect1d(thin_v, thick_v)
    assert shared.size == n_s + 1


def test_fish_mesh_rejects_a_fairing_longer_than_the_fin(cfg):
    import dataclasses

    with pytest.raises(ConfigError, match="fin_root_fairing_length_m"):  # the config refuses it
        dataclasses.replace(cfg.robot, fin_root_fairing_length_m=cfg.robot.fin_chord_m)
    with pytest.raises(HydroError, match="density"):
        fish_mesh(cfg.robot, cfg.hydro, "huge")


def _kin(cfg, q, qd):
    chain = Chain(cfg.robot, cfg.chain)
    n = q.size
    return chain.kinematics(ChainState(0.0, q, qd, np.zeros(n), np.zeros(n), np.zeros(n)))


def test_fish_pose_follows_links(cfg):
    fk = fish_mesh(cfg.robot, cfg.hydro)
    q = np.array([0.2, -0.1, 0.15, 0.3])
    qd = np.array([1.0, -0.5, 0.3, 0.7])
    kin = _kin(cfg, q, qd)
    pos, vel, jac = fk.pose(kin)
    m = fk.mesh
    # the TE lies on the fin trailing edge = the tip point of the kinematics
    te = pos[m.te_vertices]
    np.testing.assert_allclose(te[:, :2], np.broadcast_to(kin.tip_xy, (te.shape[0], 2)), atol=1e-12)
    np.testing.assert_allclose(
        vel[m.te_vertices, :2], np.broadcast_to(kin.tip_vel, (te.shape[0], 2)), atol=1e-12
    )
    # fore body does not move; z is unchanged
    fore = fk.link == -1
    np.testing.assert_array_equal(pos[fore], m.vertices[fore])
    np.testing.assert_allclose(pos[:, 2], m.vertices[:, 2])
    # velocity = Jacobian . qd (fixed fore body), and the Jacobian is d pos / d q
    np.testing.assert_allclose(vel, jac @ qd, atol=1e-12)
    h = 1e-7
    for j in range(q.size):
        dq = np.zeros_like(q)
        dq[j] = h
        p2, _, _ = fk.pose(_kin(cfg, q + dq, qd))
        p1, _, _ = fk.pose(_kin(cfg, q - dq, qd))
        np.testing.assert_allclose((p2 - p1) / (2 * h), jac[:, :, j], atol=1e-7)
    # the deformed surface stays closed and keeps its volume (bending at blended joints)
    G.check_closed(m.panels[m.thick])
    np.testing.assert_allclose(m.volume(pos), m.volume(), rtol=0.02)


def test_rigid_groups(cfg):
    fk = fish_mesh(cfg.robot, cfg.hydro)
    g = fk.rigid_groups()
    kin = _kin(cfg, np.array([0.2, -0.1, 0.15, 0.3]), np.zeros(4))
    pos, _, _ = fk.pose(kin)
    rest = fk.mesh.vertices
    for grp in set(g.tolist()) - {-1}:
        v = np.unique(fk.mesh.panels[g == grp])
        d0 = np.linalg.norm(rest[v][:, None] - rest[v][None], axis=-1)
        d1 = np.linalg.norm(pos[v][:, None] - pos[v][None], axis=-1)
        np.testing.assert_allclose(d1, d0, atol=1e-12)  # rigid: all distances kept
