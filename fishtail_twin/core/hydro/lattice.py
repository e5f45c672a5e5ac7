"""Zero-thickness lifting surfaces: doublet (vortex-ring) lattices with Chebyshev placement.

A lattice is a structured grid of points P[i, j], i = 0..Nc chordwise (leading edge or
root first, trailing edge last) and j = 0..Ns spanwise, joined into rings (i, j) with the
corners P[i, j], P[i+1, j], P[i+1, j+1], P[i, j+1]; its unit normal is the "upper" side.
Each ring carries a constant doublet mu (a vortex ring of circulation +mu along that corner
order) and one collocation point where the Neumann condition holds on the mean surface
(K&P §12.3 and §13.12).

Where the rings and their collocation points sit decides how fast the lattice converges,
because the doublet jump of a thin plate has square-root edge behaviour:

* **Free edges** (a wing tip, the fin's rims, a plate's edges): ring edges at the
  Gauss-Chebyshev nodes -cos((2k - 1) pi / 2N), k = 1..N, collocation at the interlacing
  nodes -cos(i pi / N), i = 1..N-1. This is the Gauss-Chebyshev rule for Cauchy-type
  singular integral equations with 1/sqrt edge behaviour (Erdogan & Gupta, Quart. Appl.
  Math. 29 (1972) 525), which the ring lattice meets exactly: N bound lines carry zero net
  circulation (the Kelvin side condition of the rule) and N - 1 rings have N - 1 unknowns.
  Measured (``tests``): a 50 x 70 mm plate's normal added mass is within 0.35 % of its
  converged value with 4 x 4 rings and 0.07 % with 8 x 8, against +37 % / +9 % for uniform
  rings with centroid collocation at 4 x 4 / 16 x 16.
* **A leading edge and a trailing edge with a Kutta condition** (a wing's chord): Lan's
  quasi-vortex-lattice rule (C. E. Lan, "A quasi-vortex-lattice method in thin wing
  theory", J. Aircraft 11 (1974) 518): bound lines at x = (1 - cos((2k - 1) pi / 2N)) / 2,
  k = 1..N, the last ring closing at the trailing edge x = 1, collocation at
  x = (1 - cos(i pi / N)) / 2, i = 1..N; the last point lies on the trailing edge, whose
  net circulation the Kutta condition makes zero.
* **A root attached to a closed body** (the caudal fin on the tail): the rear half of a Lan
  chord of 2N - 1 rings, so that the root sits on a bound line at the virtual mid-chord
  (no edge singularity there, uniform-like spacing) and the trailing edge keeps Lan's
  structure.
"""

from __future__ import annotations

import numpy as np

from fishtail_twin.core.hydro.geometry import Mesh, _check_counts, assemble

__all__ = [
    "free_edge_rule",
    "chord_rule",
    "lattice_panels",
    "lattice_collocation_uv",
    "lattice_wing",
    "plate_lattice",
]


def free_edge_rule(n_rings: int) -> tuple[np.ndarray, np.ndarray]:
    """Edges (n + 1,) and collocation (n,) in [-1, 1] for ``n`` rings between free edges.

    Gauss-Chebyshev: N = n + 1 bound lines at -cos((2k - 1) pi / 2N), collocation at
    -cos(i pi / N) (see the module docstring). Both are increasing.
    """
    n = n_rings + 1
    k = np.arange(1, n + 1)
    i = np.arange(1, n)
    return -np.cos((2 * k - 1) * np.pi / (2 * n)), -np.cos(i * np.pi / n)


def chord_rule(
    n_rings: int, attached_root: bool = False, kind: str = "lan"
) -> tuple[np.ndarray, np.ndarray]:
    """Edges (n + 1,) and collocation (n,) in [0, 1] along a chord, 1 = trailing edge.

    ``attached_root`` False: Lan's rule from a free leading edge (the first edge is the
    first bound line, slightly behind x = 0). True: the rear half of a Lan chord of
    2n - 1 rings, mapped so that the root is at 0 (see the module docstring). In both the
    last edge is the trailing edge and the last collocation point lies on it.
    """
    n = int(n_rings)
    if kind == "uniform":  # K&P §12.3 / §13.12: bound lines at 1/4, collocation at 3/4
        edges = (np.arange(n + 1) + 0.25) / n
        if attached_root:
            edges[0] = 0.0
        return edges, (np.arange(n) + 0.75) / n
    if kind == "cosine":  # cosine-clustered at both ends, 1/4-3/4 within each ring
        x = 0.5 * (1 - np.cos(np.pi * np.arange(n + 1) / n))
        if attached_root:
            x = np.sin(0.5 * np.pi * np.arange(n + 1) / n)
        return x, x[:-1] + 0.75 * np.diff(x)
    if attached_root:
        big = 2 * n - 1
        theta_e = (2 * np.arange(n, big + 1) - 1) * np.pi / (2 * big)
        theta_c = np.arange(n, big + 1) * np.pi / big
        edges = np.append(-np.cos(theta_e), 1.0)
        edges[0] = 0.0  # -cos(pi/2), exactly
        return edges, -np.cos(theta_c)
    theta_e = (2 * np.arange(1, n + 1) - 1) * np.pi / (2 * n)
    theta_c = np.arange(1, n + 1) * np.pi / n
    return np.append(0.5 * (1 - np.cos(theta_e)), 1.0), 0.5 * (1 - np.cos(theta_c))


def lattice_panels(ids: np.ndarray) -> np.ndarray:
    """(Nc * Ns, 4) ring corners from an (Nc + 1, Ns + 1) grid of vertex ids, row-major."""
    a, b = ids[:-1, :-1], ids[1:, :-1]
    c, d = ids[1:, 1:], ids[:-1, 1:]
    return np.stack([a, b, c, d], axis=-1).reshape(-1, 4).astype(np.int64)


def lattice_collocation_uv(
    chord_edges: np.ndarray, chord_colloc: np.ndarray, span_edges: np.ndarray, span_colloc
) -> np.ndarray:
    """(Nc * Ns, 2) bilinear (u, v) of the collocation points of a lattice whose spanwise
    lines are at fixed fractions ``span_edges`` of a local span that varies linearly along
    the chord (so the rule's fraction is exact inside every ring)."""
    u = (chord_colloc - chord_edges[:-1]) / np.diff(chord_edges)
    v = (span_colloc - span_edges[:-1]) / np.diff(span_edges)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    return np.stack([uu.ravel(), vv.ravel()], axis=1)


def _lattice_mesh(points: np.ndarray, uv: np.ndarray, with_te: bool, part: int = 0) -> Mesh:
    nc, ns = points.shape[0] - 1, points.shape[1] - 1
    ids = np.arange(points.shape[0] * points.shape[1]).reshape(nc + 1, ns + 1)
    panels = lattice_panels(ids)
    te = None
    if with_te:
        te = [((nc - 1) * ns + j, -1, ids[nc, j], ids[nc, j + 1]) for j in range(ns)]
    return assemble(
        points.reshape(-1, 3).copy(),
        panels,
        np.full(panels.shape[0], part, dtype=np.int64),
        te,
        thin=np.ones(panels.shape[0], dtype=bool),
        colloc_uv=uv,
    )


def lattice_wing(
    chord: float, span: float, n_chord: int, n_span: int, chord_kind: str = "lan"
) -> Mesh:
    """Rectangular zero-thickness wing in the frame of :func:`.shapes.rectangular_wing`.

    Leading edge on x = 0, trailing edge at x = -chord, span along z in [-span/2, span/2],
    upper side +y. Chordwise Lan's rule (``n_chord`` rings), spanwise the free-edge rule
    (``n_span`` rings; the outermost bound lines sit just inside the tips); the wake
    leaves the trailing edge.
    """
    _check_counts(n_chord=n_chord, n_span=n_span)
    ce, cc = chord_rule(n_chord, kind=chord_kind)
    se, sc = free_edge_rule(n_span)
    pts = np.zeros((n_chord + 1, n_span + 1, 3))
    pts[:, :, 0] = -chord * ce[:, None]
    pts[:, :, 2] = 0.5 * span * se[None, :]
    return _lattice_mesh(pts, lattice_collocation_uv(ce, cc, se, sc), with_te=True)


def plate_lattice(a: float, b: float, n_a: int, n_b: int) -> Mesh:
    """Flat a x b plate (x in [-a/2, a/2], z in [-b/2, b/2], normal +y) with free edges all
    around: the free-edge rule both ways, no wake (added-mass checks)."""
    _check_counts(n_a=n_a, n_b=n_b)
    ae, ac = free_edge_rule(n_a)
    be, bc = free_edge_rule(n_b)
    pts = np.zeros((n_a + 1, n_b + 1, 3))
    pts[:, :, 0] = -0.5 * a * ae[:, None]
    pts[:, :, 2] = 0.5 * b * be[None, :]
    return _lattice_mesh(pts, lattice_collocation_uv(ae, ac, be, bc), with_te=False)
