"""Surface meshes for the panel method: closed bodies, zero-thickness lattices, test bodies.

A :class:`Mesh` holds two kinds of quadrilateral panel (a triangle repeats one corner):

* **thick** panels form a closed, outward-oriented surface carrying constant-strength
  sources and doublets with the Dirichlet condition (zero internal perturbation potential,
  K&P §12.5), collocated at their centroids;
* **thin** panels (``Mesh.thin``) form zero-thickness lifting surfaces: a doublet (vortex-
  ring) lattice with the Neumann condition on the mean surface (K&P §12.3 and §13.12),
  collocated at the point ``colloc_uv`` of each ring (:mod:`.lattice`: Chebyshev/Lan
  placement). A lattice may be joined to a closed body along a sharp edge of that body
  (shared vertices, no gap, no double sheet).

Either kind may shed the wake from its sharp trailing edge. Every closed body here is a
*loft*: a stack of closed rings of M points, joined ring to ring by quads; coincident
points (a nose, a collapsed trailing edge, a wing-tip cap) are merged, so the surface is
watertight.

Trailing edge: ``te_vertices`` (Nte + 1,) along the edge, ``te_upper`` (Nte,) the panel on
the +y ("upper") side of TE edge k = (te_vertices[k], te_vertices[k+1]), ordered so that it
runs te_vertices[k] -> te_vertices[k+1], and ``te_lower`` the panel on the -y side (-1 for
a lattice, whose single sheet has both sides). The Kutta condition gives the newest wake
row mu_upper - mu_lower (thick) or mu_ring (lattice), K&P §12.5 and §13.12.

The test bodies (sphere, spheroid, wings) are in :mod:`.shapes`, the lattices in
:mod:`.lattice`, the fish's mesh and its deformation in :mod:`.fish_geometry`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from fishtail_twin.errors import HydroError

__all__ = [
    "Mesh",
    "assemble",
    "Segments",
    "check_vertices",
    "check_panels",
    "check_closed",
]


@dataclass(frozen=True)
class Segments:
    """The panels' edges as unique vortex segments (a doublet panel is a vortex ring).

    Attributes:
        ends: (S, 2) int64 vertex indices of each segment, start -> end.
        incidence: (S, Np) sparse: circulation of segment s = (incidence @ mu)[s], with a
            ring's circulation +mu along its corner order (K&P §10.4.3).
        thin: (S,) bool, the segment bounds a lattice ring (its load is a vortex force).
        trailing: (S,) bool, the segment is a lattice trailing-edge edge (the Kutta
            condition cancels its circulation against the newest wake row).
    """

    ends: np.ndarray
    incidence: sp.csr_matrix
    thin: np.ndarray
    trailing: np.ndarray


@dataclass(frozen=True)
class Mesh:
    """Panels of closed bodies and zero-thickness lattices (see the module docstring).

    Attributes:
        vertices: (Nv, 3) points, m.
        panels: (Np, 4) int64 corner indices, counter-clockwise about the normal (outward
            on a closed body, toward the "upper" +y side on a lattice).
        part: (Np,) int64 rigid part of each panel (0 = fore body / the whole test body).
        te_vertices: (Nte + 1,) int64 trailing-edge vertices (empty: no wake).
        te_upper, te_lower: (Nte,) int64 panels either side of each trailing-edge edge
            (te_lower = -1 on a lattice).
        neighbors: (Np, 4) int64 edge-adjacent thick panels, -1 where none, across the TE,
            across another sharp edge (see ``SHARP_EDGE_COS``), or for a thin panel.
        thin: (Np,) bool, zero-thickness lattice ring (Neumann), else closed-body panel.
        colloc_uv: (Np, 2) bilinear parameters (u along corner 0 -> 1, v along 0 -> 3) of
            each thin panel's collocation point; unused for thick panels (centroid).
    """

    vertices: np.ndarray
    panels: np.ndarray
    part: np.ndarray
    te_vertices: np.ndarray
    te_upper: np.ndarray
    te_lower: np.ndarray
    neighbors: np.ndarray = field(repr=False)
    # None (the default) is replaced in __post_init__: after construction both are arrays
    thin: np.ndarray = field(default=None, repr=False)  # type: ignore[arg-type]
    colloc_uv: np.ndarray = field(default=None, repr=False)  # type: ignore[arg-type]

    def __post_init__(self) -> None:
        n = self.panels.shape[0]
        if self.thin is None:
            object.__setattr__(self, "thin", np.zeros(n, dtype=bool))
        if self.colloc_uv is None:
            object.__setattr__(self, "colloc_uv", np.full((n, 2), 0.5))

    @property
    def n_panels(self) -> int:
        """Number of panels (thick and thin)."""
        return int(self.panels.shape[0])

    @property
    def n_te(self) -> int:
        """Number of trailing-edge edges (wake strips)."""
        return int(self.te_upper.shape[0])

    @property
    def thick(self) -> np.ndarray:
        """(Np,) bool: closed-body (Dirichlet) panels."""
        return ~self.thin

    def corners(self, vertices: np.ndarray | None = None) -> np.ndarray:
        """(Np, 4, 3) corner points for ``vertices`` (default: the mesh's own)."""
        v = self.vertices if vertices is None else vertices
        return np.ascontiguousarray(v[self.panels])

    def bilinear(self, corners: np.ndarray, uv: np.ndarray) -> np.ndarray:
        """(Np, ...) bilinear interpolation of per-corner values (Np, 4, ...) at uv (Np, 2)."""
        u = uv[:, 0].reshape((-1,) + (1,) * (corners.ndim - 2))
        v = uv[:, 1].reshape(u.shape)
        return (
            (1 - u) * (1 - v) * corners[:, 0]
            + u * (1 - v) * corners[:, 1]
            + u * v * corners[:, 2]
            + (1 - u) * v * corners[:, 3]
        )

    def volume(self, vertices: np.ndarray | None = None) -> float:
        """Volume enclosed by the thick panels, m^3 (divergence theorem, two triangles per
        quad; a lattice encloses none)."""
        c = self.corners(vertices)[self.thick]
        t1 = np.einsum("ij,ij->i", c[:, 0], np.cross(c[:, 1], c[:, 2]))
        t2 = np.einsum("ij,ij->i", c[:, 0], np.cross(c[:, 2], c[:, 3]))
        return float(np.sum(t1 + t2) / 6.0)

    def segments(self) -> Segments:
        """The unique vortex segments of all panels (see :class:`Segments`)."""
        rows: list[int] = []
        cols: list[int] = []
        vals: list[float] = []
        ends: list[tuple[int, int]] = []
        thin: list[bool] = []
        trailing: list[bool] = []
        te_edges = set()
        for k in range(self.n_te):
            if self.te_lower[k] < 0:
                a, b = self.te_vertices[k], self.te_vertices[k + 1]
                te_edges.add((min(a, b), max(a, b)))
        for (a, b), uses in _edges(self.panels).items():
            s = len(ends)
            ends.append((a, b))
            for p, da, _ in uses:
                rows.append(s)
                cols.append(p)
                vals.append(1.0 if da == a else -1.0)
            thin.append(any(self.thin[p] for p, _, _ in uses))
            trailing.append((a, b) in te_edges)
        inc = sp.csr_matrix((vals, (rows, cols)), shape=(len(ends), self.n_panels))
        return Segments(np.array(ends, dtype=np.int64), inc, np.array(thin), np.array(trailing))


# --------------------------------------------------------------------------- checks
def check_vertices(vertices: np.ndarray, what: str = "mesh vertices") -> None:
    """Raise HydroError if any vertex is non-finite, naming the first one."""
    bad = ~np.isfinite(vertices).all(axis=1)
    if bad.any():
        raise HydroError(f"{what}: non-finite coordinates at vertex {int(np.argmax(bad))}")


def check_panels(vertices: np.ndarray, panels: np.ndarray, rel_tol: float = 1e-12) -> None:
    """Raise HydroError for a zero-area panel (naming it)."""
    c = vertices[panels]
    n = np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1])
    area = 0.5 * np.linalg.norm(n, axis=1)
    scale = np.ptp(vertices, axis=0).max() ** 2
    bad = area <= rel_tol * scale
    if bad.any():
        j = int(np.argmax(bad))
        raise HydroError(f"panel {j} has zero area (corners {panels[j].tolist()})")


def _edges(panels: np.ndarray) -> dict[tuple[int, int], list[tuple[int, int, int]]]:
    """Undirected edge (a<b) -> list of (panel, a_directed, b_directed)."""
    edges: dict[tuple[int, int], list[tuple[int, int, int]]] = {}
    for j, p in enumerate(panels.tolist()):
        for e in range(4):
            a, b = p[e], p[(e + 1) % 4]
            if a == b:
                continue
            edges.setdefault((min(a, b), max(a, b)), []).append((j, a, b))
    return edges


def check_closed(panels: np.ndarray) -> None:
    """Raise HydroError unless every edge of the (thick) ``panels`` joins exactly two of
    them in opposite directions."""
    for (a, b), uses in _edges(panels).items():
        if len(uses) != 2 or uses[0][1] == uses[1][1]:
            raise HydroError(
                f"body is not closed: edge ({a}, {b}) of panel {uses[0][0]} is shared by "
                f"{len(uses)} panel(s){' with the same orientation' if len(uses) == 2 else ''}"
            )


#: neighbours whose normals differ by more than ~100 degrees (n_i . n_k < this) are across a
#: sharp edge (a thin fin's rim, a trailing edge) and are not used for surface gradients.
SHARP_EDGE_COS = -0.2


def _neighbors(
    vertices: np.ndarray, panels: np.ndarray, te_pairs: set[tuple[int, int]], thin: np.ndarray
) -> np.ndarray:
    """Edge neighbours among thick panels (see :attr:`Mesh.neighbors`)."""
    c = vertices[panels]
    n = np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1])
    n /= np.linalg.norm(n, axis=1)[:, None]
    nbr = -np.ones((panels.shape[0], 4), dtype=np.int64)
    count = np.zeros(panels.shape[0], dtype=np.int64)
    for key, uses in _edges(panels).items():
        thick = [u for u in uses if not thin[u[0]]]
        if key in te_pairs or len(thick) != 2:
            continue
        (p, _, _), (q, _, _) = thick
        if float(n[p] @ n[q]) < SHARP_EDGE_COS:
            continue
        nbr[p, count[p]] = q
        nbr[q, count[q]] = p
        count[p] += 1
        count[q] += 1
    return nbr


# --------------------------------------------------------------------------- lofts
@dataclass
class _Loft:
    """Vertices and panels of a lofted surface before/after merging (builder scratch)."""

    rings: np.ndarray  # (S, M, 3)
    ids: np.ndarray  # (S, M) merged vertex index of ring point
    vertices: np.ndarray
    panels: np.ndarray  # (P, 4)
    panel_of: np.ndarray  # (S-1, M) panel index or -1 (dropped degenerate)


def _loft(rings: np.ndarray, tol: float = 1e-10) -> _Loft:
    """Join ring s to s+1 by quads (s, k), (s, k+1), (s+1, k+1), (s+1, k) and merge points."""
    s_count, m = rings.shape[:2]
    flat = rings.reshape(-1, 3)
    scale = max(float(np.ptp(flat, axis=0).max()), 1e-300)
    key = np.round(flat / (tol * scale)).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    order = np.argsort(first)  # keep vertices in first-seen order
    remap = np.empty_like(order)
    remap[order] = np.arange(order.size)
    ids = remap[inverse].reshape(s_count, m)
    vertices = flat[first[order]].copy()
    panels: list[list[int]] = []
    panel_of = -np.ones((s_count - 1, m), dtype=np.int64)
    for s in range(s_count - 1):
        for k in range(m):
            k2 = (k + 1) % m
            quad = [ids[s, k], ids[s, k2], ids[s + 1, k2], ids[s + 1, k]]
            # drop consecutive repeats, keep a triangle as (a, b, c, c)
            uniq = [v for i, v in enumerate(quad) if v != quad[i - 1]]
            if len(uniq) < 3:
                continue
            if len(uniq) == 3:
                uniq.append(uniq[-1])
            panel_of[s, k] = len(panels)
            panels.append(uniq)
    return _Loft(rings, ids, vertices, np.array(panels, dtype=np.int64), panel_of)


def _finish(
    loft: _Loft,
    part: np.ndarray,
    te: list[tuple[int, int, int, int]] | None = None,
) -> Mesh:
    """A closed loft as a :class:`Mesh` (see :func:`assemble`)."""
    return assemble(loft.vertices, loft.panels, part, te)


def assemble(
    vertices: np.ndarray,
    panels: np.ndarray,
    part: np.ndarray,
    te: list[tuple[int, int, int, int]] | None = None,
    thin: np.ndarray | None = None,
    colloc_uv: np.ndarray | None = None,
) -> Mesh:
    """Orient the closed part outward, order the trailing edge, check, build neighbours.

    Args:
        vertices, panels, part: as :class:`Mesh` (thick panels in any orientation; thin
            panels already oriented toward their upper side).
        te: (upper panel, lower panel or -1, vertex a, vertex b) per trailing-edge edge,
            in order along the edge.
        thin, colloc_uv: as :class:`Mesh` (default: every panel thick).

    Raises:
        HydroError: non-finite vertices, a zero-area panel, or thick panels that do not
            close.
    """
    panels = np.array(panels, dtype=np.int64)
    thin = np.zeros(panels.shape[0], dtype=bool) if thin is None else np.asarray(thin, bool)
    probe = Mesh(vertices, panels, part, *(np.zeros(0, np.int64),) * 3, panels, thin)
    if thin.all():
        pass
    elif probe.volume() < 0:
        panels[~thin] = panels[~thin, ::-1]
    check_vertices(vertices)
    check_panels(vertices, panels)
    if not thin.all():
        check_closed(panels[~thin])
    te_v, te_u, te_l = [], [], []
    te_pairs: set[tuple[int, int]] = set()
    if te:
        directed = []
        for up, lo, a, b in te:
            p = panels[up].tolist()
            fwd = any(p[e] == a and p[(e + 1) % 4] == b for e in range(4))
            directed.append((a, b) if fwd else (b, a))
            te_u.append(up)
            te_l.append(lo)
            te_pairs.add((min(a, b), max(a, b)))
        if len(directed) > 1 and directed[0][1] != directed[1][0]:
            directed = [(b, a) for a, b in directed[::-1]]
            te_u, te_l = te_u[::-1], te_l[::-1]
        te_v = [directed[0][0]] + [b for _, b in directed]
        for k in range(len(directed) - 1):
            if directed[k][1] != directed[k + 1][0]:
                raise HydroError(f"trailing edge is not a chain at edge {k}")  # builder bug
    return Mesh(
        vertices=vertices,
        panels=panels,
        part=np.asarray(part, dtype=np.int64),
        te_vertices=np.array(te_v, dtype=np.int64),
        te_upper=np.array(te_u, dtype=np.int64),
        te_lower=np.array(te_l, dtype=np.int64),
        neighbors=_neighbors(vertices, panels, te_pairs, thin),
        thin=thin,
        colloc_uv=colloc_uv,  # type: ignore[arg-type]  # None: Mesh's default
    )


def _ellipse_rings(
    x: np.ndarray, width: np.ndarray, height: np.ndarray, m: int, theta: np.ndarray | None = None
) -> np.ndarray:
    """(S, M, 3) rings at stations x with elliptic sections: point k at angle theta[k]
    (default -pi/2 + 2 pi k / M; y = w/2 cos(theta), z = h/2 sin(theta))."""
    if theta is None:
        theta = -0.5 * np.pi + 2.0 * np.pi * np.arange(m) / m
    rings = np.empty((x.size, m, 3))
    rings[:, :, 0] = x[:, None]
    rings[:, :, 1] = 0.5 * width[:, None] * np.cos(theta)[None, :]
    rings[:, :, 2] = 0.5 * height[:, None] * np.sin(theta)[None, :]
    return rings


def _check_counts(**counts: int) -> None:
    for name, value in counts.items():
        if value < 2:
            raise HydroError(f"{name} must be >= 2, got {value}")
