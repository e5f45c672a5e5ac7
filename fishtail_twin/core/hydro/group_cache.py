"""Velocity at points that move with one rigid group, the group's own part cached.

The lattice's vortex-force points (the midpoints of its bound segments,
:mod:`.surface_loads`) move with the fin's rigid group (:class:`~.solver.PanelSolver`
``rigid_groups``). The velocity that the group's own source panels and vortex segments
induce at them is linear in their strengths (sigma, and the segments' circulations
Gamma = incidence @ mu), with coefficients that do not change under the group's rigid
motion except that the velocity vectors turn with it: a rigid motion x -> R x + t carries
the points and the singularities together, and Biot-Savart is frame-covariant,
v(R x + t) = R v(x). So :class:`GroupPointVelocity` computes those coefficients once (with
the flow's own kernels and unit strengths, so the numbers are the same terms as the
direct sum), and per step finds R from the frame of three of the group's vertices (exact
for a rigid motion; :func:`rigid_rotation` is Kabsch's least-squares fit of all of them,
Acta Cryst. A32 (1976) 922), turns the cached sum and adds the rest of the field (other
groups, deforming panels, the wake), summed directly by :class:`.flow.Flow`.
The result equals the direct sum to rounding (tests/core/hydro/test_group_cache.py).
"""

from __future__ import annotations

import numpy as np

from fishtail_twin.core.hydro import _velocity_kernels as VK
from fishtail_twin.core.hydro.flow import Flow
from fishtail_twin.core.hydro.geometry import Mesh, Segments

__all__ = ["GroupPointVelocity", "rigid_rotation", "on_edges"]


def rigid_rotation(reference: np.ndarray, current: np.ndarray) -> np.ndarray:
    """(3, 3) rotation R of the rigid motion that carries points ``reference`` (K, 3) to
    ``current`` (K, 3), m (Kabsch 1976; the points must not be collinear)."""
    a = reference - reference.mean(axis=0)
    b = current - current.mean(axis=0)
    u, _, vt = np.linalg.svd(a.T @ b)
    flip = np.sign(np.linalg.det(vt.T @ u.T))
    return vt.T @ np.diag([1.0, 1.0, flip]) @ u.T


def _triad(p: np.ndarray) -> np.ndarray:
    """(3, 3) orthonormal frame (columns) of three points (3, 3): Gram-Schmidt on p1 - p0
    and p2 - p0."""
    e1 = p[1] - p[0]
    e1 = e1 / np.linalg.norm(e1)
    e2 = p[2] - p[0]
    e2 = e2 - (e2 @ e1) * e1
    e2 = e2 / np.linalg.norm(e2)
    return np.stack([e1, e2, np.cross(e1, e2)], axis=1)


def _well_spread(points: np.ndarray) -> np.ndarray:
    """Indices of three of ``points`` (K, 3) far apart and far from collinear."""
    i = int(np.argmax(np.linalg.norm(points - points[0], axis=1)))
    j = int(np.argmax(np.linalg.norm(points - points[i], axis=1)))
    d = points[j] - points[i]
    off = np.linalg.norm(np.cross(points - points[i], d), axis=1)
    return np.array([i, j, int(np.argmax(off))])


def on_edges(corners: np.ndarray, points: np.ndarray, rel: float = 1e-6) -> np.ndarray:
    """(M, Ns) bool: point i (of (M, 3)) lies within ``rel`` x the edge's length of an edge
    of panel j (corners (Ns, 4, 3)).

    The source velocity there is an edge's regularized logarithm, whose tiny core follows
    the mesh's current median panel size (:class:`.flow.Flow` ``exact_source_core``), and
    a warped panel's solid angle there depends on how it is cut into triangles: such
    (point, panel) pairs are neither cached nor mirrored, but summed directly.
    """
    a = corners
    b = np.roll(corners, -1, axis=1)
    ab = b - a  # (Ns, 4, 3)
    ap = points[:, None, None, :] - a[None]  # (M, Ns, 4, 3)
    length2 = np.maximum(np.einsum("sek,sek->se", ab, ab), 1e-300)
    t = np.clip(np.einsum("msek,sek->mse", ap, ab) / length2, 0.0, 1.0)
    gap = ap - t[..., None] * ab[None]
    dist2 = np.einsum("msek,msek->mse", gap, gap)
    return (dist2 <= rel**2 * length2[None]).any(axis=2)


class GroupPointVelocity:
    """The exact (coreless) fluid velocity at points of one rigid group.

    Args:
        vertices: (K,) int64 mesh vertices of the group (its frame is fitted to them).
        sources: (Ns,) int64 thick panels of the group whose sources are cached (not those
            with a point on an edge, see :func:`on_edges`).
        segments: (Ng,) int64 body segments with both ends on the group's vertices.
    """

    def __init__(self, vertices: np.ndarray, sources: np.ndarray, segments: np.ndarray) -> None:
        self.vertex_ids = vertices
        self.sources = sources
        self.segments = segments
        self._reference: np.ndarray | None = None  # (3, 3) frame of _triple at the build
        self._triple: np.ndarray | None = None
        self._src: np.ndarray | None = None  # (M, 3, Ns) per unit sigma, reference frame
        self._seg: np.ndarray | None = None  # (M, 3, Ng) per unit Gamma

    @classmethod
    def for_segments(
        cls,
        mesh: Mesh,
        segments: Segments,
        groups: np.ndarray,
        points: np.ndarray,
        rings: np.ndarray,
    ) -> GroupPointVelocity | None:
        """The cache for the midpoints of the body segments ``points`` (P,) int64 that
        bound the panels ``rings`` (P,) int64, or None unless those panels are of one
        rigid group >= 0 and the segments' ends lie on that group's panels.

        Args:
            groups: (Np,) int64 rigid group of each panel (-1: deforms).
        """
        if points.size == 0:
            return None
        group = int(groups[rings[0]])
        if group < 0 or (groups[rings] != group).any():
            return None
        # every vertex of a group's panel moves with the group (also one it shares with a
        # deforming panel)
        rigid = np.zeros(mesh.vertices.shape[0], dtype=bool)
        rigid[np.unique(mesh.panels[groups == group])] = True
        if not rigid[segments.ends[points]].all():
            return None
        nb = int(np.count_nonzero(mesh.thick))
        sources = np.flatnonzero(groups[:nb] == group)
        mid = 0.5 * mesh.vertices[segments.ends[points]].sum(axis=1)
        sources = sources[~on_edges(mesh.vertices[mesh.panels[sources]], mid).any(axis=0)]
        segs = np.flatnonzero(rigid[segments.ends].all(axis=1))
        return cls(np.flatnonzero(rigid), sources, segs)

    def velocity(self, flow: Flow, points: np.ndarray) -> np.ndarray:
        """Fluid velocity (M, 3) at ``points`` (M, 3) of the group, m/s: as
        ``flow.velocity(points, body_core=0.0)`` (the same points every step, moving with
        the group)."""
        if self._reference is None:
            self._build(flow, points)
            rigid = flow.vertices[self.vertex_ids]
            self._triple = self.vertex_ids[_well_spread(rigid)]
            self._reference = _triad(flow.vertices[self._triple])
        # the group moves rigidly: the frame of three of its vertices gives R exactly (to
        # rounding), cheaper than Kabsch's fit of all of them (rigid_rotation)
        rot = _triad(flow.vertices[self._triple]) @ self._reference.T
        gamma = flow.body_segments()[1][self.segments]
        local = self._src @ flow.sigma[self.sources] + self._seg @ gamma
        rest = flow.velocity(
            points, body_core=0.0, without_sources=self.sources, without_segments=self.segments
        )
        return rest + local @ rot.T

    def _build(self, flow: Flow, points: np.ndarray) -> None:
        pts = np.ascontiguousarray(points, dtype=float)
        corners = np.ascontiguousarray(flow.thick_corners[self.sources])
        pdata = np.ascontiguousarray(flow.thick_pdata[self.sources])
        self._src = np.zeros((pts.shape[0], 3, self.sources.size))
        unit = np.zeros(self.sources.size)
        out = np.empty_like(pts)
        core, far = flow.exact_source_core, flow.far_ratio
        for j in range(self.sources.size):
            unit[:] = 0.0
            unit[j] = 1.0
            VK.source_velocity(corners, pdata, unit, core, pts, far, out)
            self._src[:, :, j] = out
        ends = np.ascontiguousarray(flow.body_segments()[0][self.segments])
        self._seg = np.zeros((pts.shape[0], 3, self.segments.size))
        one, zero = np.ones(1), np.zeros(1)
        for j in range(self.segments.size):
            VK.segment_velocity(ends[j : j + 1], one, zero, pts, flow.far_ratio, out)
            self._seg[:, :, j] = out
