"""The fish's panel mesh (fore body + tail + caudal fin) and how it follows the links.

Frame: the fish body frame of :mod:`fishtail_twin.core.kinematics` (+x to the nose, +y
left, +z up, origin at joint 1). The closed body is a loft of rings, nose first:

* fore body (part 0, rigid and fixed), x in [0, L]: elliptic sections of width w(x) and
  height h(x); an elliptic nose ahead of the maximum section at 0.65 L, and a sin^2 taper
  behind it to the tail-root section (tail_thickness_root x tail_height);
* elastic tail, link i (part i + 1): elliptic sections, height tail_height, thickness
  tapering linearly from root to tip, ``tail_panels_per_link`` intervals per link;
* the root fairing of the caudal fin (part N + 1, rigid on the last link): over
  ``fin_root_fairing_length_m`` the tail's tip section closes with the Hermite profile
  w = w_tip (1 - xi)^2 (1 + 2 xi) (smooth on the tail, a cusp into the sheet) into a sharp
  vertical edge, while its height follows the fin's planform. (A cusp keeps d'Alembert:
  the straight fish towed at 0.2 m/s feels 0.4 mN with 2 fairing panels, against 1.3 mN
  for a cos(pi xi / 2) closure, which ends in a 28-degree wedge.)

The caudal fin itself is a **zero-thickness doublet lattice** (:mod:`.lattice`, thin panels,
part N + 1) from that edge to the trailing edge, which sheds the wake: the fin is 2 mm
thick on a 50 mm chord, and a closed body that thin converges only at first order at its
sharp rims (docs/mesh_convergence_notes.md), while the lattice with Chebyshev placement
converges spectrally. Its height grows linearly from tail_height at the tail tip to
fin_span at the trailing edge; its rims are free edges (Gauss-Chebyshev spanwise rule), its
root is joined to the fairing's edge on shared vertices (the rear half of a Lan chord), so
there is no gap and no double sheet. For that, every ring of the body has
M = 2 (fin_panels_spanwise + 1) + 2 points at the angles theta = -pi/2, pi/2 and
-+pi/2 + (2k - 1) pi / (2 Ns), k = 1..Ns, Ns = fin_panels_spanwise + 1: uniform in theta
with half steps at the top and bottom, so that on the closed edge the points fall on the
lattice's Gauss-Chebyshev lines z = -(h/2) cos((2k - 1) pi / 2 Ns).

Deformation (:class:`FishMeshKinematics`): a ring inside link i moves rigidly with link i.
A ring *at* joint i (between link i-1, or the fore body, and link i) is blended: it sits at
the joint and is turned by the mean angle (phi_{i-1} + phi_i)/2, so the surface stays closed
and smooth; its velocity is the mean of the two links' rigid velocities there and its
Jacobian to q_i is one half of link i's. Panels therefore move rigidly with their part,
except those touching a joint ring, which deform slightly.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from fishtail_twin.config import HydroConfig, RobotConfig
from fishtail_twin.core.hydro.geometry import Mesh, _ellipse_rings, _loft, assemble
from fishtail_twin.core.hydro.lattice import (
    chord_rule,
    free_edge_rule,
    lattice_collocation_uv,
    lattice_panels,
)
from fishtail_twin.core.kinematics import LinkKinematics
from fishtail_twin.errors import ConfigError, HydroError

__all__ = ["FishMeshKinematics", "fish_mesh", "ring_angles"]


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
        -1 for panels touching a blended joint ring (see :class:`~.solver.PanelSolver`)."""
        pv = self.mesh.panels
        link = self.link[pv]
        rigid = (link == link[:, :1]).all(axis=1) & ~self.blend[pv].any(axis=1)
        return np.where(rigid, link[:, 0] + 1, -1).astype(np.int64)

    @cached_property
    def _moving(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Vertices on a link: their indices, owning link, the link before (blended rings
        turn by the mean of the two), blend flags, and per joint j the weight (Nm, N) of
        joint j's rotation in their Jacobian (1 outboard of j, 1/2 on joint j's ring)."""
        idx = np.flatnonzero(self.link >= 0)
        link, blend = self.link[idx], self.blend[idx]
        before = np.where(blend, link - 1, link)
        weight = (link[:, None] >= np.arange(self.n_links)).astype(float)
        weight[blend, link[blend]] = 0.5
        return idx, link, before, blend, weight

    def pose(self, kin: LinkKinematics) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vertex positions (Nv, 3), velocities (Nv, 3) and Jacobian (Nv, 3, N) d r / d q.

        Positions from kin.joint_xy/angle, velocities from kin.joint_vel/omega (rigid-body
        velocity of the owning link; mean of the two links on a joint ring), Jacobian from
        rotations about the joints (a point of link i moves by z_hat x (r - r_j) per unit
        q_j for j <= i; a joint-i ring by half of that for j = i).
        """
        idx, link, before, blend, weight = self._moving
        angle = np.asarray(kin.angle, dtype=float)
        joint_xy = np.asarray(kin.joint_xy, dtype=float)
        # the fore body (link -1) has angle 0: a joint-1 ring turns by phi_1 / 2
        padded = np.concatenate([angle, [0.0]])
        phi = np.where(blend, 0.5 * (angle[link] + padded[before]), angle[link])
        c, s = np.cos(phi), np.sin(phi)
        lx, ly = self.local[idx, 0], self.local[idx, 1]
        xy = joint_xy[link] + np.stack([c * lx - s * ly, s * lx + c * ly], axis=1)
        pos = self.mesh.vertices.copy()
        pos[idx, :2] = xy

        def rigid(k: np.ndarray) -> np.ndarray:
            d = xy - joint_xy[k]
            return kin.joint_vel[k] + kin.omega[k][:, None] * np.stack([-d[:, 1], d[:, 0]], axis=1)

        v_own = rigid(link)
        v_before = np.where((blend & (before >= 0))[:, None], rigid(np.maximum(before, 0)), 0.0)
        vel = np.zeros_like(pos)
        vel[idx, :2] = np.where(blend[:, None], 0.5 * (v_own + v_before), v_own)
        jac = np.zeros((pos.shape[0], 3, self.n_links))
        d = xy[:, None, :] - joint_xy[None, :, :]  # (Nm, N, 2)
        jac[idx, 0, :] = -weight * d[:, :, 1]
        jac[idx, 1, :] = weight * d[:, :, 0]
        return pos, vel, jac


def ring_angles(n_span_rings: int) -> np.ndarray:
    """(M,) angles of the ring points, M = 2 (n + 1) + 2 (see the module docstring):
    index 0 the bottom (-pi/2), 1..Ns the +y side, Ns + 1 the top, then the -y side."""
    ns = n_span_rings + 1
    k = np.arange(1, ns + 1)
    half = (2 * k - 1) * np.pi / (2 * ns)
    return np.concatenate([[-0.5 * np.pi], -0.5 * np.pi + half, [0.5 * np.pi], 0.5 * np.pi + half])


def _fore_body_profile(xi: np.ndarray, full: float, root: float, xi_max: float = 0.65):
    """Width (or height) of the fore body at xi = x / L: elliptic nose, sin^2 taper."""
    out = np.empty_like(xi)
    nose = xi >= xi_max
    out[nose] = full * np.sqrt(np.clip(1.0 - ((xi[nose] - xi_max) / (1.0 - xi_max)) ** 2, 0, 1))
    t = xi[~nose] / xi_max
    out[~nose] = root + (full - root) * np.sin(0.5 * np.pi * t) ** 2
    return out


def _stations(robot: RobotConfig, hydro: HydroConfig, f: int):
    """Ring stations of the closed body: x, width, height, link, blended, part."""
    n_ax = hydro.body_panels_axial * f
    n_pl = hydro.tail_panels_per_link * f
    n_cl = hydro.fin_root_panels * f
    n = robot.n_links
    lengths = np.asarray(robot.link_length_m)
    starts = np.concatenate([[0.0], np.cumsum(lengths)])  # tail station of joint i
    tail_len = starts[-1]
    rows: list[tuple[float, float, float, int, bool, int]] = []
    # fore body: nose (x = L) to the root (x = 0), cosine spaced
    xf = robot.fore_body_length_m * 0.5 * (1.0 + np.cos(np.pi * np.arange(n_ax + 1) / n_ax))
    xi = xf / robot.fore_body_length_m
    w = _fore_body_profile(xi, robot.fore_body_width_m, robot.tail_thickness_root_m)
    h = _fore_body_profile(xi, robot.fore_body_height_m, robot.tail_height_m)
    for k in range(n_ax):  # the last fore-body ring (x = 0) is joint 1's ring, added below
        rows.append((xf[k], w[k], h[k], -1, False, 0))
    # tail: joint rings blended, interior rings rigid
    taper = robot.tail_thickness_tip_m - robot.tail_thickness_root_m
    for i in range(n):
        for k in range(n_pl):
            ss = starts[i] + lengths[i] * k / n_pl
            width = robot.tail_thickness_root_m + taper * ss / tail_len
            rows.append((-ss, width, robot.tail_height_m, i, k == 0, i + 1))
    # the fin's root fairing: the tail-tip ring, then the closing rings (last: width 0)
    for k in range(n_cl + 1):
        d = robot.fin_root_fairing_length_m * k / n_cl
        u = k / n_cl  # Hermite: smooth on the tail, a cusp into the fin's sheet
        width = robot.tail_thickness_tip_m * (1 - u) ** 2 * (1 + 2 * u)
        rows.append((-tail_len - d, width, _fin_height(robot, d), n - 1, False, n + 1))
    return rows, starts, tail_len


def _fin_height(robot: RobotConfig, d: float) -> float:
    """Height of the fin's planform at distance d (m) behind the tail tip."""
    eta = d / robot.fin_chord_m
    return robot.tail_height_m + (robot.fin_span_m - robot.tail_height_m) * eta


def fish_mesh(
    robot: RobotConfig, hydro: HydroConfig, density: str = "default"
) -> FishMeshKinematics:
    """The fish surface (fore body + tail + fairing, lattice fin) at rest and how it deforms.

    Args:
        robot: geometry (``robot.yaml``).
        hydro: panel counts (``hydro.yaml``).
        density: "default" or "fine" (every panel count doubled, for convergence checks).
    """
    if density not in ("default", "fine"):
        raise HydroError(f"mesh density must be 'default' or 'fine', got {density!r}")
    if robot.fin_root_fairing_length_m >= robot.fin_chord_m:
        raise ConfigError(
            f"expected fin_root_fairing_length_m < fin_chord_m = {robot.fin_chord_m} m, "
            f"got {robot.fin_root_fairing_length_m}",
            key="fin_root_fairing_length_m",
        )
    f = 2 if density == "fine" else 1
    n_fs = hydro.fin_panels_spanwise * f
    n_fc = hydro.fin_panels_chordwise * f
    n = robot.n_links
    theta = ring_angles(n_fs)
    m, ns = theta.size, n_fs + 1
    rows, starts, tail_len = _stations(robot, hydro, f)
    x, w, h = (np.array([r[c] for r in rows]) for c in range(3))
    link_list = [r[3] for r in rows]
    blend_list = [r[4] for r in rows]
    part_list = [r[5] for r in rows]
    rings = _ellipse_rings(x, w, h, m, theta)
    loft = _loft(rings)
    s_count = x.size
    part = np.empty(loft.panels.shape[0], dtype=np.int64)
    for s in range(s_count - 1):  # the part of the ring at the interval's nose-side end
        part[loft.panel_of[s][loft.panel_of[s] >= 0]] = part_list[s]
    # the lattice: root on the closed edge's +y-side points (ring indices 1..Ns)
    ce, cc = chord_rule(n_fc, attached_root=True)
    se, sc = free_edge_rule(n_fs)
    d0 = robot.fin_root_fairing_length_m
    d = d0 + (robot.fin_chord_m - d0) * ce  # distance behind the tail tip
    grid = np.zeros((n_fc + 1, ns, 3))
    grid[:, :, 0] = -tail_len - d[:, None]
    heights = np.array([_fin_height(robot, di) for di in d])
    grid[:, :, 2] = 0.5 * heights[:, None] * se[None, :]
    nv0 = loft.vertices.shape[0]
    ids = np.empty((n_fc + 1, ns), dtype=np.int64)
    ids[0] = loft.ids[-1, 1 : ns + 1]
    ids[1:] = nv0 + np.arange(n_fc * ns).reshape(n_fc, ns)
    vertices = np.concatenate([loft.vertices, grid[1:].reshape(-1, 3)])
    thin_panels = lattice_panels(ids)
    panels = np.concatenate([loft.panels, thin_panels])
    nb = loft.panels.shape[0]
    part = np.concatenate([part, np.full(thin_panels.shape[0], n + 1)])
    thin = np.arange(panels.shape[0]) >= nb
    uv = np.full((panels.shape[0], 2), 0.5)
    uv[nb:] = lattice_collocation_uv(ce, cc, se, sc)
    te = [(nb + (n_fc - 1) * n_fs + j, -1, ids[n_fc, j], ids[n_fc, j + 1]) for j in range(n_fs)]
    mesh = assemble(vertices, panels, part, te, thin=thin, colloc_uv=uv)
    # vertex ownership
    nv = vertices.shape[0]
    link = np.full(nv, n - 1, dtype=np.int64)  # lattice vertices: the last link
    blend = np.zeros(nv, dtype=bool)
    local = np.zeros((nv, 2))
    local[nv0:, 0] = vertices[nv0:, 0] + starts[n - 1]
    for s in range(s_count):
        vid = loft.ids[s]
        link[vid] = link_list[s]
        blend[vid] = blend_list[s]
        if link_list[s] >= 0:
            i = link_list[s]
            local[vid, 0] = 0.0 if blend_list[s] else x[s] + starts[i]
            local[vid, 1] = rings[s, :, 1]
    panel_link = np.where(mesh.part == 0, -1, np.minimum(mesh.part - 1, n - 1))
    return FishMeshKinematics(mesh, link, blend, local, n, panel_link)
