"""Surface meshes of closed bodies for the panel method: test bodies and the fish.

A :class:`Mesh` is a closed, outward-oriented surface of quadrilateral panels (a triangle
repeats one corner index), each panel tagged with the rigid part it belongs to, plus the
sharp trailing edge (if any) that sheds the wake. Every mesh here is a *loft*: a stack of
closed rings of M points, joined ring to ring by quads; coincident points (a nose, a
collapsed trailing edge, a wing-tip cap) are merged, so the surface is watertight.

Fish mesh (:func:`fish_mesh`), in the fish body frame of :mod:`fishtail_twin.core.kinematics`
(+x to the nose, +y left, +z up, origin at joint 1). Rings along the body, nose first:

* fore body (part 0, rigid and fixed), x in [0, L]: elliptic sections of width w(x) and
  height h(x); an elliptic nose ahead of the maximum section at 0.65 L, and a sin^2 taper
  behind it to the tail-root section (tail_thickness_root x tail_height);
* elastic tail, link i (part i + 1): elliptic sections, height tail_height, thickness tapering
  linearly from root to tip, ``tail_panels_per_link`` intervals per link;
* caudal fin (part N + 1, rigid on the last link): elliptic ("lenticular") sections of
  thickness fin_thickness, height growing linearly from tail_height to fin_span, closing
  to a sharp vertical trailing edge (zero thickness) that sheds the wake.

Deformation (:class:`FishMeshKinematics`): a ring inside link i moves rigidly with link i.
A ring *at* joint i (between link i-1, or the fore body, and link i) is blended: it sits at
the joint and is turned by the mean angle (phi_{i-1} + phi_i)/2, so the surface stays closed
and smooth; its velocity is the mean of the two links' rigid velocities there and its
Jacobian to q_i is one half of link i's. Panels therefore move rigidly with their part,
except those touching a joint ring, which deform slightly.

Trailing edge: ``te_vertices`` (Nte + 1,) along the edge, ``te_upper``/``te_lower`` (Nte,)
the panels on the +y ("upper") and -y side of TE edge k = (te_vertices[k], te_vertices[k+1]),
ordered so that the upper panel runs te_vertices[k] -> te_vertices[k+1].
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from fishtail_twin.config import HydroConfig, RobotConfig
from fishtail_twin.core.kinematics import LinkKinematics
from fishtail_twin.errors import ConfigError, HydroError

__all__ = [
    "Mesh",
    "sphere",
    "prolate_spheroid",
    "rectangular_wing",
    "thin_plate",
    "naca4_thickness",
    "fish_mesh",
    "FishMeshKinematics",
]


@dataclass(frozen=True)
class Mesh:
    """A closed panel mesh.

    Attributes:
        vertices: (Nv, 3) points, m.
        panels: (Np, 4) int64 corner indices, counter-clockwise about the outward normal.
        part: (Np,) int64 rigid part of each panel (0 = fore body / the whole test body).
        te_vertices: (Nte + 1,) int64 trailing-edge vertices (empty: no wake).
        te_upper, te_lower: (Nte,) int64 panels on either side of each trailing-edge edge.
        neighbors: (Np, 4) int64 edge-adjacent panels, -1 where none, across the TE or
            across another sharp edge (see ``SHARP_EDGE_COS``).
    """

    vertices: np.ndarray
    panels: np.ndarray
    part: np.ndarray
    te_vertices: np.ndarray
    te_upper: np.ndarray
    te_lower: np.ndarray
    neighbors: np.ndarray = field(repr=False)

    @property
    def n_panels(self) -> int:
        """Number of panels."""
        return int(self.panels.shape[0])

    @property
    def n_te(self) -> int:
        """Number of trailing-edge edges (wake strips)."""
        return int(self.te_upper.shape[0])

    def corners(self, vertices: np.ndarray | None = None) -> np.ndarray:
        """(Np, 4, 3) corner points for ``vertices`` (default: the mesh's own)."""
        v = self.vertices if vertices is None else vertices
        return np.ascontiguousarray(v[self.panels])

    def volume(self, vertices: np.ndarray | None = None) -> float:
        """Enclosed volume, m^3 (divergence theorem over the two triangles of each quad)."""
        c = self.corners(vertices)
        t1 = np.einsum("ij,ij->i", c[:, 0], np.cross(c[:, 1], c[:, 2]))
        t2 = np.einsum("ij,ij->i", c[:, 0], np.cross(c[:, 2], c[:, 3]))
        return float(np.sum(t1 + t2) / 6.0)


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
    """Raise HydroError unless every edge joins exactly two panels in opposite directions."""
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
    vertices: np.ndarray, panels: np.ndarray, te_pairs: set[tuple[int, int]]
) -> np.ndarray:
    c = vertices[panels]
    n = np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1])
    n /= np.linalg.norm(n, axis=1)[:, None]
    nbr = -np.ones((panels.shape[0], 4), dtype=np.int64)
    count = np.zeros(panels.shape[0], dtype=np.int64)
    for key, uses in _edges(panels).items():
        if key in te_pairs or len(uses) != 2:
            continue
        (p, _, _), (q, _, _) = uses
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
    panels, panel_of = [], -np.ones((s_count - 1, m), dtype=np.int64)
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
    """Orient outward, order the trailing edge, check closure, build neighbours.

    ``te``: (upper panel, lower panel, vertex a, vertex b) per trailing-edge edge, in order
    along the edge.
    """
    vertices, panels = loft.vertices, loft.panels
    mesh0 = Mesh(vertices, panels, part, *(np.zeros(0, np.int64),) * 3, np.zeros((0, 4), np.int64))
    if mesh0.volume() < 0:
        panels = panels[:, ::-1].copy()
    check_vertices(vertices)
    check_panels(vertices, panels)
    check_closed(panels)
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
        neighbors=_neighbors(vertices, panels, te_pairs),
    )


def _ellipse_rings(x: np.ndarray, width: np.ndarray, height: np.ndarray, m: int) -> np.ndarray:
    """(S, M, 3) rings at stations x with elliptic sections; point k at theta = -pi/2 + 2pi k/M."""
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


def prolate_spheroid(a: float, b: float, n_axial: int, n_around: int) -> Mesh:
    """Prolate spheroid x^2/a^2 + (y^2 + z^2)/b^2 = 1 (a sphere when a = b), no wake.

    Rings at x = a cos(alpha), alpha = pi s / n_axial (poles are merged points).
    """
    _check_counts(n_axial=n_axial, n_around=n_around)
    alpha = np.pi * np.arange(n_axial + 1) / n_axial
    x = a * np.cos(alpha)
    r = b * np.sin(alpha)
    r[0] = r[-1] = 0.0
    loft = _loft(_ellipse_rings(x, 2 * r, 2 * r, n_around))
    return _finish(loft, np.zeros(loft.panels.shape[0], dtype=np.int64))


def sphere(radius: float, n_axial: int, n_around: int | None = None) -> Mesh:
    """Sphere of ``radius`` centred at the origin (see :func:`prolate_spheroid`)."""
    return prolate_spheroid(radius, radius, n_axial, n_around or 2 * n_axial)


def naca4_thickness(xi: np.ndarray, thickness_ratio: float) -> np.ndarray:
    """Half-thickness / chord of a NACA 4-digit section with a closed (sharp) trailing edge.

    Abbott & von Doenhoff, *Theory of Wing Sections* (1959), §6.4, with the last coefficient
    -0.1036 (instead of -0.1015) that closes the trailing edge.
    """
    xi = np.clip(xi, 0.0, 1.0)
    return (
        5.0
        * thickness_ratio
        * (0.2969 * np.sqrt(xi) - 0.1260 * xi - 0.3516 * xi**2 + 0.2843 * xi**3 - 0.1036 * xi**4)
    )


def rectangular_wing(
    chord: float,
    span: float,
    n_chord: int,
    n_span: int,
    thickness_ratio: float = 0.12,
    thickness_fn=None,
) -> Mesh:
    """Rectangular wing with a symmetric section, shedding a wake from its sharp TE.

    Frame: leading edge on x = 0, trailing edge at x = -chord (the free stream is -x, as
    for the fish), thickness along y ("upper" = +y), span along z in [-span/2, span/2].
    Chordwise points are cosine spaced (``n_chord`` panels per side), spanwise rings are
    cosine spaced (``n_span`` panels); each tip is closed by a flat cap on the chord line.

    Args:
        chord, span: m.
        n_chord, n_span: panels per side chordwise and panels spanwise.
        thickness_ratio: t/c of the NACA 4-digit section (0.12 = NACA 0012).
        thickness_fn: optional half-thickness/chord as a function of xi in [0, 1]
            (overrides the NACA section; see :func:`thin_plate`).
    """
    _check_counts(n_chord=n_chord, n_span=n_span)
    m = 2 * n_chord
    beta = 2.0 * np.pi * np.arange(m) / m
    xi = 0.5 * (1.0 + np.cos(beta))  # 1 at the TE (k = 0), 0 at the LE (k = n_chord)
    half = thickness_fn(xi) if thickness_fn else naca4_thickness(xi, thickness_ratio)
    sign = np.where(np.arange(m) <= n_chord, 1.0, -1.0)  # upper side first (k = 0..n_chord)
    yk = sign * half * chord
    xk = -chord * xi
    zs = -0.5 * span * np.cos(np.pi * np.arange(n_span + 1) / n_span)
    z_all = np.concatenate([[zs[0]], zs, [zs[-1]]])
    scale = np.concatenate([[0.0], np.ones(n_span + 1), [0.0]])
    rings = np.empty((z_all.size, m, 3))
    rings[:, :, 0] = xk[None, :]
    rings[:, :, 1] = scale[:, None] * yk[None, :]
    rings[:, :, 2] = z_all[:, None]
    loft = _loft(rings)
    te = []
    for s in range(1, n_span + 1):  # full sections only (not the tip caps)
        up, lo = loft.panel_of[s, 0], loft.panel_of[s, m - 1]
        te.append((up, lo, loft.ids[s, 0], loft.ids[s + 1, 0]))
    return _finish(loft, np.zeros(loft.panels.shape[0], dtype=np.int64), te)


def thin_plate(chord: float, span: float, thickness: float, n_chord: int, n_span: int) -> Mesh:
    """Thin rectangular plate of elliptic-nosed, sharp-tailed section of max ``thickness``.

    Half-thickness/chord t(xi) = (thickness/2c) * sqrt(1 - (1 - 2 xi)^2)^(1/2) * (1 - xi)^0,
    i.e. a thin biconvex-like lens closed at the trailing edge; same frame as
    :func:`rectangular_wing`.
    """
    tc = thickness / chord

    def half(xi: np.ndarray) -> np.ndarray:
        return (
            0.5 * tc * np.sqrt(np.clip(4.0 * xi * (1.0 - xi), 0.0, None)) ** 0.5 * (1 - xi) ** 0.5
        )

    return rectangular_wing(chord, span, n_chord, n_span, thickness_fn=half)


# --------------------------------------------------------------------------- the fish
@dataclass(frozen=True)
class FishMeshKinematics:
    """How each fish-mesh vertex follows the links (see the module docstring).

    Attributes:
        mesh: the rest mesh (all q = 0).
        link: (Nv,) int64 owning link of each vertex (-1: fore body, fixed).
        blend: (Nv,) bool, vertex on a joint ring (turned by the mean angle, half Jacobian).
        local: (Nv, 2) x, y of the vertex in its link's local frame (for a joint ring:
            x = 0 and y the section offset), m; z is unchanged by the planar motion.
        n_links: number of links.
        panel_link: (Np,) link whose loads a panel counts toward (-1: fore body).
    """

    mesh: Mesh
    link: np.ndarray
    blend: np.ndarray
    local: np.ndarray
    n_links: int
    panel_link: np.ndarray

    def rigid_groups(self) -> np.ndarray:
        """(Np,) int64: link + 1 (0: fore body) for panels that move rigidly with one part,
        -1 for panels touching a blended joint ring (see :class:`PanelSolver`)."""
        pv = self.mesh.panels
        link = self.link[pv]
        rigid = (link == link[:, :1]).all(axis=1) & ~self.blend[pv].any(axis=1)
        return np.where(rigid, link[:, 0] + 1, -1).astype(np.int64)

    def pose(self, kin: LinkKinematics) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vertex positions (Nv, 3), velocities (Nv, 3) and Jacobian (Nv, 3, N) d r / d q.

        Positions from kin.joint_xy/angle, velocities from kin.joint_vel/omega (rigid-body
        velocity of the owning link; mean of the two links on a joint ring), Jacobian from
        rotations about the joints (a point of link i moves by z_hat x (r - r_j) per unit
        q_j for j <= i; a joint-i ring by half of that for j = i).
        """
        v = self.mesh.vertices
        n = self.n_links
        pos = v.copy()
        vel = np.zeros_like(v)
        jac = np.zeros((v.shape[0], 3, n))
        angle = np.asarray(kin.angle, dtype=float)
        for i in range(n):
            for blended in (False, True):
                sel = (self.link == i) & (self.blend == blended)
                if not sel.any():
                    continue
                phi = 0.5 * (angle[i] + (angle[i - 1] if i > 0 else 0.0)) if blended else angle[i]
                c, s = np.cos(phi), np.sin(phi)
                lx, ly = self.local[sel, 0], self.local[sel, 1]
                xy = kin.joint_xy[i] + np.stack([c * lx - s * ly, s * lx + c * ly], axis=1)
                pos[sel, :2] = xy

                def rigid(k: int, xy=xy) -> np.ndarray:
                    d = xy - kin.joint_xy[k]
                    return kin.joint_vel[k] + kin.omega[k] * np.stack([-d[:, 1], d[:, 0]], axis=1)

                if blended:
                    vel[sel, :2] = 0.5 * (rigid(i) + (rigid(i - 1) if i > 0 else 0.0))
                else:
                    vel[sel, :2] = rigid(i)
                for j in range(i + 1):
                    d = xy - kin.joint_xy[j]
                    w = 0.5 if (blended and j == i) else 1.0
                    jac[sel, 0, j] = -w * d[:, 1]
                    jac[sel, 1, j] = w * d[:, 0]
        return pos, vel, jac


def _fore_body_profile(xi: np.ndarray, full: float, root: float, xi_max: float = 0.65):
    """Width (or height) of the fore body at xi = x / L: elliptic nose, sin^2 taper."""
    out = np.empty_like(xi)
    nose = xi >= xi_max
    out[nose] = full * np.sqrt(np.clip(1.0 - ((xi[nose] - xi_max) / (1.0 - xi_max)) ** 2, 0, 1))
    t = xi[~nose] / xi_max
    out[~nose] = root + (full - root) * np.sin(0.5 * np.pi * t) ** 2
    return out


def fish_mesh(
    robot: RobotConfig, hydro: HydroConfig, density: str = "default"
) -> FishMeshKinematics:
    """The fish surface (fore body + tail + caudal fin) at rest and how it deforms.

    Args:
        robot: geometry (``robot.yaml``).
        hydro: panel counts (``hydro.yaml``); ``body_panels_around`` must be even and equal
            to 2 x ``fin_panels_spanwise`` (the fin is lofted from the same rings, so each of
            its sides has body_panels_around / 2 spanwise panels).
        density: "default" or "fine" (every panel count doubled, for convergence checks).
    """
    if density not in ("default", "fine"):
        raise HydroError(f"mesh density must be 'default' or 'fine', got {density!r}")
    f = 2 if density == "fine" else 1
    m = hydro.body_panels_around * f
    if hydro.body_panels_around % 2 or hydro.body_panels_around != 2 * hydro.fin_panels_spanwise:
        raise ConfigError(
            "expected an even body_panels_around equal to 2 x fin_panels_spanwise "
            f"(the fin is lofted from the body rings), got {hydro.body_panels_around} and "
            f"{hydro.fin_panels_spanwise}",
            key="fin_panels_spanwise",
        )
    n_ax = hydro.body_panels_axial * f
    n_pl = hydro.tail_panels_per_link * f
    n_fc = hydro.fin_panels_chordwise * f
    n = robot.n_links
    lengths = np.asarray(robot.link_length_m)
    starts = np.concatenate([[0.0], np.cumsum(lengths)])  # tail station of joint i
    tail_len = starts[-1]

    x_list, w_list, h_list, link_list, blend_list, part_list = [], [], [], [], [], []
    # fore body: nose (x = L) to the root (x = 0), cosine spaced
    xf = robot.fore_body_length_m * 0.5 * (1.0 + np.cos(np.pi * np.arange(n_ax + 1) / n_ax))
    xi = xf / robot.fore_body_length_m
    w = _fore_body_profile(xi, robot.fore_body_width_m, robot.tail_thickness_root_m)
    h = _fore_body_profile(xi, robot.fore_body_height_m, robot.tail_height_m)
    for k in range(n_ax):  # the last fore-body ring (x = 0) is joint 1's ring, added below
        x_list.append(xf[k])
        w_list.append(w[k])
        h_list.append(h[k])
        link_list.append(-1)
        blend_list.append(False)
        part_list.append(0)
    # tail: joint rings blended, interior rings rigid
    for i in range(n):
        for k in range(n_pl):
            ss = starts[i] + lengths[i] * k / n_pl
            x_list.append(-ss)
            w_list.append(
                robot.tail_thickness_root_m
                + (robot.tail_thickness_tip_m - robot.tail_thickness_root_m) * ss / tail_len
            )
            h_list.append(robot.tail_height_m)
            link_list.append(i)
            blend_list.append(k == 0)
            part_list.append(i + 1)
    # fin: the tail-tip ring, then the fin rings, ending in the sharp TE
    for k in range(n_fc + 1):
        eta = k / n_fc
        x_list.append(-tail_len - robot.fin_chord_m * eta)
        w_list.append(
            robot.tail_thickness_tip_m if k == 0 else (0.0 if k == n_fc else robot.fin_thickness_m)
        )
        h_list.append(robot.tail_height_m + (robot.fin_span_m - robot.tail_height_m) * eta)
        link_list.append(n - 1)
        blend_list.append(False)
        part_list.append(n + 1)
    x = np.array(x_list)
    rings = _ellipse_rings(x, np.array(w_list), np.array(h_list), m)
    loft = _loft(rings)
    s_count = x.size
    # panel part: the part of the ring at the interval's nose-side end
    part = np.empty(loft.panels.shape[0], dtype=np.int64)
    for s in range(s_count - 1):
        for k in range(m):
            j = loft.panel_of[s, k]
            if j >= 0:
                part[j] = part_list[s]
    # vertex ownership
    nv = loft.vertices.shape[0]
    link = -np.ones(nv, dtype=np.int64)
    blend = np.zeros(nv, dtype=bool)
    local = np.zeros((nv, 2))
    for s in range(s_count):
        for k in range(m):
            vid = loft.ids[s, k]
            link[vid] = link_list[s]
            blend[vid] = blend_list[s]
            if link_list[s] >= 0:
                i = link_list[s]
                local[vid, 0] = 0.0 if blend_list[s] else x[s] + starts[i]
                local[vid, 1] = rings[s, k, 1]
    te = []
    s_te = s_count - 1
    for k in range(m // 2):
        te.append(
            (
                loft.panel_of[s_te - 1, k],
                loft.panel_of[s_te - 1, m - 1 - k],
                loft.ids[s_te, k],
                loft.ids[s_te, k + 1],
            )
        )
    mesh = _finish(loft, part, te)
    panel_link = np.where(mesh.part == 0, -1, np.minimum(mesh.part - 1, n - 1))
    return FishMeshKinematics(mesh, link, blend, local, n, panel_link)
