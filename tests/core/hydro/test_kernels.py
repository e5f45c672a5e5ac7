"""Numba kernels against independent quadrature, finite differences and NumPy references."""

from __future__ import annotations

import numpy as np
import pytest

from fishtail_twin.core.hydro import _kernels as K
from fishtail_twin.core.hydro import _velocity_kernels as VK
from fishtail_twin.core.hydro.reference import (
    influence_matrices_numpy,
    panel_potentials_quadrature,
    segment_velocity_numpy,
)


def _rotation(a: float, b: float) -> np.ndarray:
    ca, sa, cb, sb = np.cos(a), np.sin(a), np.cos(b), np.sin(b)
    rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    rz = np.array([[cb, -sb, 0], [sb, cb, 0], [0, 0, 1]])
    return rz @ rx


ROT = _rotation(0.3, 0.7)
SHIFT = np.array([0.2, -0.1, 0.3])
# a planar, non-rectangular quad and a triangle (repeated corner), tilted and shifted
QUAD = np.array([[0, 0, 0], [1.0, 0.1, 0], [1.2, 0.9, 0], [0.1, 1.0, 0]]) @ ROT.T + SHIFT
TRI = np.array([[0, 0, 0], [1.0, 0.0, 0], [0.3, 0.8, 0], [0.3, 0.8, 0]]) @ ROT.T + SHIFT
LOCAL_POINTS = np.array(
    [[0.5, 0.5, 0.7], [0.6, 0.4, -0.2], [3.0, 2.0, 1.0], [1.5, 1.5, 0.05], [-0.3, 0.2, -0.4]]
)
POINTS = LOCAL_POINTS @ ROT.T + SHIFT


def _pdata(corners: np.ndarray) -> np.ndarray:
    out = np.empty((corners.shape[0], 8))
    K.panel_data(np.ascontiguousarray(corners), out)
    return out


def test_panel_data_area_normal_centroid():
    pd = _pdata(QUAD[None])
    # shoelace area of the planar quad in its own plane: 0.5*|sum x_i y_{i+1} - x_{i+1} y_i|
    xy = np.array([[0, 0], [1.0, 0.1], [1.2, 0.9], [0.1, 1.0]])
    area = 0.5 * abs(np.sum(xy[:, 0] * np.roll(xy[:, 1], -1) - np.roll(xy[:, 0], -1) * xy[:, 1]))
    np.testing.assert_allclose(pd[0, 6], area, rtol=1e-12)
    np.testing.assert_allclose(pd[0, 3:6], ROT @ np.array([0, 0, 1.0]), atol=1e-12)
    tri = _pdata(TRI[None])
    np.testing.assert_allclose(tri[0, 0:3], TRI[:3].mean(axis=0), atol=1e-12)  # triangle centroid


@pytest.mark.parametrize("corners", [QUAD, TRI], ids=["quad", "triangle"])
def test_potentials_match_gauss_quadrature(corners):
    pd = _pdata(corners[None])
    src = np.empty((len(POINTS), 1))
    dbl = np.empty((len(POINTS), 1))
    K.influence_matrices(corners[None], pd, POINTS, False, 1e9, np.full(1, -1), src, dbl)
    for i, p in enumerate(POINTS):
        # independent reference: 120-point Gauss-Legendre over the bilinear panel
        s_ref, d_ref = panel_potentials_quadrature(corners, pd[0, 3:6], p, order=120)
        np.testing.assert_allclose(src[i, 0], s_ref, rtol=1e-7)
        np.testing.assert_allclose(dbl[i, 0], d_ref, rtol=1e-6, atol=1e-12)


def test_doublet_limits_on_the_panel():
    """K&P Eq. 10.105: phi -> -mu/2 just above (+n side) and +mu/2 just below the panel."""
    pd = _pdata(QUAD[None])
    n = pd[0, 3:6]
    c = pd[0, 0:3]
    pts = np.array([c + 1e-9 * n, c - 1e-9 * n])
    src = np.empty((2, 1))
    dbl = np.empty((2, 1))
    K.influence_matrices(QUAD[None], pd, pts, False, 1e9, np.full(1, -1), src, dbl)
    np.testing.assert_allclose(dbl[:, 0], [-0.5, 0.5], rtol=1e-6)
    # self-influence at an interior collocation point (K&P §12.5): +1/2
    K.influence_matrices(QUAD[None], pd, c[None], True, 1e9, np.full(1, -1), src[:1], dbl[:1])
    assert dbl[0, 0] == 0.5
    np.testing.assert_allclose(src[0, 0], src[1, 0], rtol=1e-6)  # source is continuous


def test_closed_body_doublet_sum_is_one():
    """Gauss: a closed unit-doublet surface has potential 1 inside (sum of D_ij = 1)."""
    from fishtail_twin.core.hydro.shapes import sphere

    m = sphere(1.0, 8)
    c = m.corners()
    pd = _pdata(c)
    src = np.empty((m.n_panels, m.n_panels))
    dbl = np.empty_like(src)
    K.influence_matrices(
        c, pd, np.ascontiguousarray(pd[:, :3]), True, 1e9, np.full(m.n_panels, -1), src, dbl
    )
    np.testing.assert_allclose(dbl.sum(axis=1), 1.0, rtol=1e-10)


def test_velocities_are_potential_gradients():
    """Source and doublet velocity kernels vs central differences of the potential kernel."""
    corners = QUAD[None].copy()
    pd = _pdata(corners)
    one = np.ones(1)
    vs = np.empty_like(POINTS)
    vd = np.empty_like(POINTS)
    VK.source_velocity(corners, pd, one, 0.0, POINTS, 1e9, vs)
    VK.doublet_velocity(corners, pd, one, np.zeros(1), POINTS, 1e9, vd)
    h = 1e-6
    for i, p in enumerate(POINTS):
        pts = np.array([p + h * e for e in np.eye(3)] + [p - h * e for e in np.eye(3)])
        s = np.empty((6, 1))
        d = np.empty((6, 1))
        K.influence_matrices(corners, pd, pts, False, 1e9, np.full(1, -1), s, d)
        gs = (s[:3, 0] - s[3:, 0]) / (2 * h)
        gd = (d[:3, 0] - d[3:, 0]) / (2 * h)
        np.testing.assert_allclose(vs[i], gs, rtol=1e-5, atol=1e-9)
        np.testing.assert_allclose(vd[i], gd, rtol=1e-5, atol=1e-9)


def test_far_field_approximations_converge():
    """Point source/doublet (K&P Eqs. 10.96-10.97) vs exact at 5 and 20 diameters."""
    corners = QUAD[None].copy()
    pd = _pdata(corners)
    direction = np.array([0.3, -0.5, 0.81]) / np.linalg.norm([0.3, -0.5, 0.81])
    errs = []
    for dist in (5.0, 20.0):
        p = (pd[0, :3] + dist * pd[0, 7] * direction)[None]
        exact = [np.empty((1, 1)), np.empty((1, 1))]
        approx = [np.empty((1, 1)), np.empty((1, 1))]
        K.influence_matrices(corners, pd, p, False, 1e9, np.full(1, -1), *exact)
        K.influence_matrices(corners, pd, p, False, 1.0, np.full(1, -1), *approx)
        errs.append([abs(approx[k][0, 0] / exact[k][0, 0] - 1) for k in range(2)])
    errs = np.array(errs)
    assert (errs[0] < 5e-3).all()  # < 0.5 % at 5 diameters (measured 1e-4 - 1e-3)
    assert (errs[1] < errs[0]).all()  # and decreasing with distance


def test_numba_matches_numpy_reference_matrices():
    from fishtail_twin.core.hydro.shapes import rectangular_wing

    m = rectangular_wing(1.0, 3.0, 5, 6)
    c = m.corners()
    pd = _pdata(c)
    pts = np.ascontiguousarray(pd[:, :3])
    src = np.empty((m.n_panels, m.n_panels))
    dbl = np.empty_like(src)
    K.influence_matrices(c, pd, pts, True, 3.0, np.full(m.n_panels, -1), src, dbl)
    s_ref, d_ref = influence_matrices_numpy(c, pd, pts, True, 3.0)
    np.testing.assert_allclose(src, s_ref, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(dbl, d_ref, rtol=1e-10, atol=1e-14)


def test_rigid_groups_keep_blocks():
    """Entries within one rigid group are left untouched (the caller keeps them)."""
    from fishtail_twin.core.hydro.shapes import sphere

    m = sphere(1.0, 4)
    c = m.corners()
    pd = _pdata(c)
    pts = np.ascontiguousarray(pd[:, :3])
    groups = np.zeros(m.n_panels, dtype=np.int64)
    groups[: m.n_panels // 2] = -1
    src = np.full((m.n_panels, m.n_panels), np.nan)
    dbl = np.full_like(src, np.nan)
    K.influence_matrices(c, pd, pts, True, 5.0, groups, src, dbl)
    same = (groups[:, None] == groups[None, :]) & (groups[:, None] >= 0)
    assert np.isnan(src[same]).all() and np.isfinite(src[~same]).all()


def test_ring_equals_its_segments_and_numpy():
    """A doublet panel's velocity = its 4 vortex segments (Gamma = +mu along the corners)."""
    corners = QUAD[None].copy()
    pd = _pdata(corners)
    mu = np.array([0.7])
    core = np.array([0.05])
    ring = np.empty_like(POINTS)
    VK.doublet_velocity(corners, pd, mu, core, POINTS, 1e9, ring)
    ends = np.stack([QUAD, np.roll(QUAD, -1, axis=0)], axis=1)
    seg = np.empty_like(POINTS)
    VK.segment_velocity(ends, np.full(4, 0.7), np.full(4, 0.05), POINTS, 1e30, seg)
    np.testing.assert_allclose(ring, seg, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(
        seg, segment_velocity_numpy(ends, np.full(4, 0.7), np.full(4, 0.05), POINTS), rtol=1e-12
    )


def test_vortex_core_desingularizes():
    """On a segment the Vatistas core gives 0 velocity; far from it the core is invisible."""
    ends = np.array([[[0.0, 0, 0], [1.0, 0, 0]]])
    pts = np.array([[0.5, 0.0, 0.0], [0.5, 0.0, 10.0]])
    out = np.empty((2, 3))
    VK.segment_velocity(ends, np.ones(1), np.array([0.01]), pts, 1e30, out)
    bare = np.empty((2, 3))
    VK.segment_velocity(ends, np.ones(1), np.zeros(1), pts, 1e30, bare)
    assert np.all(np.isfinite(out)) and np.allclose(out[0], 0.0)
    # far away: Vatistas factor h^2/sqrt(rc^4 + h^4) = 1 - 5e-13 at h = 10, rc = 0.01
    np.testing.assert_allclose(out[1], bare[1], rtol=1e-9)


def test_surface_gradient_of_a_linear_field_on_a_sphere():
    """LS tangential gradient of f = x on the unit sphere vs the exact e_x - (e_x.n) n."""
    from fishtail_twin.core.hydro.shapes import sphere

    m = sphere(1.0, 24)
    pd = _pdata(m.corners())
    f = pd[:, 0].copy()
    g = np.empty((m.n_panels, 3))
    K.surface_gradient(pd, f, m.neighbors, g)
    n = pd[:, 3:6]
    exact = np.array([1.0, 0, 0])[None] - n[:, :1] * n
    # first-order LS on a 24 x 48 mesh: error measured ~1e-2 of |grad| = 1
    err = np.linalg.norm(g - exact, axis=1)
    assert np.median(err) < 0.02


def test_doublet_potential_sum_and_smoothing():
    """doublet_potential = mu-weighted D-matrix row sums; a core smooths the jump."""
    from fishtail_twin.core.hydro.shapes import rectangular_wing

    m = rectangular_wing(1.0, 2.0, 4, 4)
    c = m.corners()
    pd = _pdata(c)
    pts = POINTS
    mu = np.linspace(-1.0, 2.0, m.n_panels)
    src = np.empty((len(pts), m.n_panels))
    dbl = np.empty_like(src)
    K.influence_matrices(c, pd, pts, False, 5.0, np.full(m.n_panels, -1), src, dbl)
    out = np.empty(len(pts))
    K.doublet_potential(c, pd, mu, np.zeros(m.n_panels), pts, 5.0, out)
    np.testing.assert_allclose(out, dbl @ mu, rtol=1e-12, atol=1e-15)
    # across one panel: exact jump -mu (K&P Eq. 10.105); smoothed: continuous (-> 0 at z = 0)
    one = QUAD[None].copy()
    p1 = _pdata(one)
    n, cen = p1[0, 3:6], p1[0, 0:3]
    z = np.array([1e-9, -1e-9])
    across = cen[None] + z[:, None] * n[None]
    exact, smooth = np.empty(2), np.empty(2)
    K.doublet_potential(one, p1, np.ones(1), np.zeros(1), across, 1e9, exact)
    K.doublet_potential(one, p1, np.ones(1), np.full(1, 0.01), across, 1e9, smooth)
    np.testing.assert_allclose(exact, [-0.5, 0.5], rtol=1e-6)
    assert np.abs(smooth).max() < 1e-6


def test_segment_far_field():
    """Vortex-element approximation beyond far_ratio lengths: < 1 % at 5 lengths."""
    ends = np.array([[[0.0, 0, 0], [0.1, 0.02, 0]]])
    direction = np.array([0.2, 0.5, 0.84]) / np.linalg.norm([0.2, 0.5, 0.84])
    for dist in (0.51, 1.0):
        p = (np.array([0.05, 0.01, 0.0]) + dist * direction)[None]
        exact, approx = np.empty((1, 3)), np.empty((1, 3))
        VK.segment_velocity(ends, np.ones(1), np.zeros(1), p, 1e30, exact)
        VK.segment_velocity(ends, np.ones(1), np.zeros(1), p, 5.0, approx)
        assert not np.array_equal(exact, approx)  # the approximation was used
        np.testing.assert_allclose(approx, exact, rtol=1e-2)


# --------------------------------------------------------------------------- issue 10
WARPED = np.array([[0, 0, 0], [1.0, 0.1, 0.08], [1.2, 0.9, -0.05], [0.1, 1.0, 0.1]])


def test_panel_data_does_not_depend_on_the_first_corner():
    """A mirror image lists a panel's corners from another corner: the data must agree."""
    ref = _pdata(WARPED[None])[0]
    for shift in range(1, 4):
        np.testing.assert_allclose(_pdata(np.roll(WARPED, shift, axis=0)[None])[0], ref, atol=1e-15)
    # a triangle with its repeated corner anywhere: the same area, centroid and diameter
    tri = TRI[:3]
    listings = [tri[[0, 0, 1, 2]], tri[[0, 1, 1, 2]], tri[[0, 1, 2, 2]], tri[[2, 0, 1, 2]]]
    pds = np.array([_pdata(c[None])[0] for c in listings])
    longest = max(np.linalg.norm(tri[i] - tri[i - 1]) for i in range(3))
    np.testing.assert_allclose(pds, np.broadcast_to(pds[0], pds.shape), atol=1e-15)
    np.testing.assert_allclose(pds[0, 7], longest, rtol=1e-15)


def test_influence_rows_equal_the_full_matrix_rows():
    from fishtail_twin.core.hydro import shapes

    m = shapes.sphere(1.0, 8)
    c = m.corners()
    pd = _pdata(c)
    n = m.n_panels
    groups = np.full(n, -1, dtype=np.int64)
    src, dbl = np.empty((n, n)), np.empty((n, n))
    K.influence_matrices(c, pd, np.ascontiguousarray(pd[:, :3]), True, 5.0, groups, src, dbl)
    rows = np.array([0, 3, 17, n - 1], dtype=np.int64)
    s2, d2 = np.empty((rows.size, n)), np.empty((rows.size, n))
    K.influence_rows(c, pd, rows, 5.0, groups, s2, d2)
    np.testing.assert_allclose(s2, src[rows], rtol=1e-14, atol=1e-16)  # the same terms
    np.testing.assert_allclose(d2, dbl[rows], rtol=1e-14, atol=1e-16)


def test_solid_angle_is_the_principal_value_on_the_panel_plane():
    """On the panel (and on its edge) the solid angle jumps from -2 pi to 2 pi (-pi to pi):
    the kernels take the mean, 0, whatever the rounding; just off the plane, +-2 pi."""
    pd = _pdata(QUAD[None])
    n = pd[0, 3:6]
    inside = QUAD.mean(axis=0)
    edge = 0.5 * (QUAD[0] + QUAD[1])
    pts = np.array([inside, edge, inside + 1e-9 * n, inside - 1e-9 * n])
    out = np.empty((4, 1))
    K.doublet_matrix(QUAD[None], pd, pts, np.full(4, -1), np.full(1, -1), 1e9, out)
    omega = -4 * np.pi * out[:, 0]
    np.testing.assert_allclose(omega[:2], 0.0, atol=1e-12)
    np.testing.assert_allclose(omega[2:], [2 * np.pi, -2 * np.pi], rtol=1e-6)


def test_source_velocity_on_an_edge_does_not_depend_on_rounding():
    """The regularized edge logarithm at points on an edge: ra + rb - d is computed without
    cancellation (before: ~1e-6 of the velocity changed with the point's last bits)."""
    quad = np.array([[0.0, 0, 0], [0.02, 0, 0], [0.021, 0.013, 0.001], [-0.001, 0.012, 0]])
    pd = _pdata(quad[None])
    pts = np.zeros((16, 3))
    pts[:, 0] = 0.01 * (1 + np.arange(16) * 1e-15)  # on the edge 0-1, a few ulps apart
    out = np.empty_like(pts)
    VK.source_velocity(quad[None], pd, np.ones(1), 1e-8, pts, 1e30, out)
    spread = np.abs(out[:, :2] - out[0, :2]).max() / np.abs(out[0, :2]).max()
    assert spread < 1e-12
