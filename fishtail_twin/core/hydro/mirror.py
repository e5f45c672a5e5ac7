"""Mirror symmetry about the plane z = 0: half the unknowns for a symmetric problem.

A fish that bends in its horizontal plane (the chain is planar, :mod:`.fish_geometry`)
and a wing heaving or pitching about its midspan are symmetric about z = 0 for all time:
the mesh is its own mirror image, every vertex moves as its image does (z -> -z), the
free stream has no z component, and so the wake, the strengths and the pressures are
symmetric too. Then the Dirichlet/Neumann condition of a panel's image is the panel's
own condition seen in the mirror, and only one panel of each mirror pair needs a row:
with mu_j = mu_j* (j* the image of j),

    sum_j A_ij mu_j = sum_{j in R} (A_ij + A_ij*) mu_j,    i in R,

R holding one panel of each pair (the plane of symmetry of panel codes since Hess &
Smith, "Calculation of potential flow about arbitrary bodies", Prog. Aerosp. Sci. 8 (1967)
1). The rows of the other half are never computed: the influence blocks and
their LU are built for R alone (half the influence work, an eighth of the
factorization), and velocities are evaluated at one point of each mirror pair and
reflected to the other (v(x*) = M v(x), M = diag(1, 1, -1)). The result is the full
solution to rounding, as long as the problem stays symmetric:
:meth:`PanelSolver <.solver.PanelSolver>` checks every step's input and turns the mirror
off for good at the first step that is not symmetric (tests/core/hydro/test_mirror.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from fishtail_twin.core.hydro.geometry import Mesh, Segments

__all__ = ["Mirror", "find_mirror", "reflected", "REFLECT"]

#: the reflection z -> -z
REFLECT = np.array([1.0, 1.0, -1.0])


@dataclass(frozen=True)
class Mirror:
    """The mirror images of a mesh's parts about z = 0 (see the module docstring).

    Attributes:
        vertex: (Nv,) int64 image of each vertex.
        panel: (Np,) int64 image of each panel.
        rows: (Nr,) int64 the panels that keep a row: one of each mirror pair (the lower
            index) and the panels that are their own image, in mesh order.
        slot: (Np,) int64 position in ``rows`` of each panel or of its image.
        partner: (Nr,) int64 image of each row's panel, -1 if it is its own image.
        te_point: (Nte + 1,) int64 image of each trailing-edge point (k -> Nte - k).
        line_points: (Kl,) int64 trailing-edge point indices that keep a wake-line column.
        segment: (S,) int64 image of each body segment.
        size: the mesh's size (largest extent), m, for the tolerances.
    """

    vertex: np.ndarray
    panel: np.ndarray
    rows: np.ndarray
    slot: np.ndarray
    partner: np.ndarray
    te_point: np.ndarray
    line_points: np.ndarray
    segment: np.ndarray
    size: float

    def expand(self, reduced: np.ndarray) -> np.ndarray:
        """Per-panel values (Np, ...) from the rows' values (Nr, ...)."""
        return reduced[self.slot]

    def reduce_columns(self, a: np.ndarray) -> np.ndarray:
        """(Nr, Nr) A_ij + A_ij* from the rows' matrix a (Nr, Np) over all panels."""
        out = a[:, self.rows]
        pair = self.partner >= 0
        out[:, pair] += a[:, self.partner[pair]]
        return out

    def step_is_symmetric(self, inp, previous, rel_tol: float = 1e-10) -> bool:
        """Whether a step's input (:class:`~.step.StepInput`: vertices, velocities, the
        Jacobian) and the wake before it (:class:`~.wake.WakeState` or None) are their own
        mirror images, within ``rel_tol`` of each array's largest entry (of the mesh's size
        for positions)."""
        # (array with x, y, z on its last axis, image index along its first, scale)
        checks = [(inp.vertices, self.vertex, self.size), (inp.velocity, self.vertex, None)]
        if inp.jacobian is not None:
            checks.append((inp.jacobian.swapaxes(1, 2), self.vertex, None))
        if previous is not None and previous.n_rows:
            checks += [
                (previous.lines.swapaxes(0, 1), self.te_point, self.size),
                (previous.line_velocity.swapaxes(0, 1), self.te_point, None),
            ]
            mu = previous.mu
            if np.abs(mu[:, ::-1] - mu).max() > rel_tol * np.abs(mu).max(initial=0.0):
                return False
        for x, image, scale in checks:
            ref = np.abs(x).max(initial=0.0) if scale is None else scale
            if np.abs(x[image] * REFLECT - x).max(initial=0.0) > rel_tol * ref:
                return False
        return True


def reflected(values: np.ndarray, rep: np.ndarray, image: np.ndarray, n: int) -> np.ndarray:
    """(n, ..., 3) vectors at n points from those at one point of each mirror pair:
    ``values`` (K, ..., 3) at the points ``rep`` (K,), their reflections M v at the images
    ``image`` (K,); a point that is its own image (on z = 0) keeps its value without the
    z component, which vanishes there by symmetry (what is computed is rounding)."""
    out = np.empty((n,) + values.shape[1:])
    out[image] = values * REFLECT
    out[rep] = values
    out[rep[rep == image], ..., 2] = 0.0
    return out


def find_mirror(mesh: Mesh, segments: Segments, rel_tol: float = 1e-9) -> Mirror | None:
    """The mirror map of ``mesh`` about z = 0, or None if the mesh is not its own image
    (vertices within ``rel_tol`` x its size, the same kind and part for image panels, the
    trailing edge its own image in reverse order)."""
    v = mesh.vertices
    size = float(np.ptp(v, axis=0).max()) if v.size else 0.0
    if size == 0.0:
        return None
    dist, vertex = cKDTree(v).query(v * REFLECT)
    if dist.max() > rel_tol * size or (vertex[vertex] != np.arange(v.shape[0])).any():
        return None
    key = {frozenset(p.tolist()): j for j, p in enumerate(mesh.panels)}
    panel = np.array([key.get(frozenset(vertex[p].tolist()), -1) for p in mesh.panels])
    if (panel < 0).any() or (panel[panel] != np.arange(panel.size)).any():
        return None
    if (mesh.thin[panel] != mesh.thin).any() or (mesh.part[panel] != mesh.part).any():
        return None
    te = mesh.te_vertices
    if te.size and (vertex[te] != te[::-1]).any():
        return None
    if mesh.n_te and (mesh.te_upper[::-1] != panel[mesh.te_upper]).any():
        return None
    low = mesh.te_lower
    if mesh.n_te and (low[::-1] != np.where(low >= 0, panel[np.maximum(low, 0)], -1)).any():
        return None
    seg_key = {frozenset(e.tolist()): s for s, e in enumerate(segments.ends)}
    segment = np.array([seg_key.get(frozenset(vertex[e].tolist()), -1) for e in segments.ends])
    if (segment < 0).any():
        return None
    rows = np.flatnonzero(panel >= np.arange(panel.size))
    slot = np.empty(panel.size, dtype=np.int64)
    slot[rows] = np.arange(rows.size)
    slot[panel[rows]] = np.arange(rows.size)
    partner = np.where(panel[rows] != rows, panel[rows], -1)
    n_te = mesh.n_te
    te_point = n_te - np.arange(n_te + 1) if te.size else np.zeros(0, dtype=np.int64)
    line_points = np.flatnonzero(te_point >= np.arange(te_point.size))
    return Mirror(vertex, panel, rows, slot, partner, te_point, line_points, segment, size)
