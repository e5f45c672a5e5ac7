"""Numba kernels of the panel method: influences of constant-strength quadrilateral panels.

Everything is float64, SI, in one Cartesian frame (the fish body frame in the twin). Panels
are stored as

* ``corners`` (Np, 4, 3): the four corner points, m, ordered counter-clockwise seen from the
  side the unit normal points to (right-hand rule). A triangle repeats one corner.
* ``pdata`` (Np, 8): per-panel data from :func:`panel_data`:
  centroid (0:3, m), unit normal (3:6), area (6, m^2), diameter (7, m; longest diagonal).

Sign conventions (Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed., §10.4):

* Unit constant source on panel S: phi = -1/(4 pi) * integral_S dS / |P - Q|
  (K&P Eq. 10.89). Its normal-velocity jump across the panel is +1 (outward flux).
* Unit constant doublet: phi = -1/(4 pi) * integral_S n.(P - Q) / |P - Q|^3 dS
  = -Omega_n / (4 pi) (K&P Eq. 10.103), with Omega_n the solid angle of the panel seen from
  P, positive on the +n side. The limits on the panel are phi(0+) = -1/2, phi(0-) = +1/2
  (K&P Eq. 10.105 and §12.5: the self-influence at an interior collocation point is +1/2).
  The potential jump across the panel is phi(+n) - phi(-n) = -mu.
* A doublet panel of strength mu equals a vortex ring of circulation Gamma = +mu along the
  corner order (K&P §10.4.3: "a constant-strength doublet panel is equivalent to a vortex
  ring"; the sign follows from our doublet sign and is checked in the tests).

Exact formulas: the source potential of a flat polygon (K&P Eqs. 10.89-10.95, written with
the edge normal instead of the slopes m_ij so that no edge is special),

    integral dS/r = sum_edges h_e ln[(r_a + r_b + d_e)/(r_a + r_b - d_e)] - z Omega_n,

with h_e = nu_e . (a - P) the distance of P's projection to edge e (positive inside), nu_e
the outward in-plane edge normal, z = n . (P - centroid); and the solid angle of each
triangle of the quad (0,1,2), (0,2,3) by Van Oosterom & Strackee (IEEE Trans. Biomed. Eng.
30 (1983) 125), which is the closed form of the arctangent sums of K&P Eq. 10.105 and
depends only on the panel's boundary (so a closed mesh is exactly watertight). The velocity
of the source panel (K&P Eqs. 10.90-10.92) is grad phi = [sum_e nu_e L_e + Omega_n n] / 4pi.
Beyond ``far_ratio`` x the panel diameter, the point source -A/(4 pi r) and point doublet
-A n.r/(4 pi r^3) are used (K&P Eqs. 10.96-10.97 and 10.106).

The per-panel terms (solid angle, source integral and its gradient, from one set of corner
distances and per-panel edge data) are in :mod:`._quad`; the velocities (Biot-Savart) of
these panels and of vortex segments are in :mod:`._velocity_kernels`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from fishtail_twin.core.hydro._quad import _cross, edge_data, near_panel, solid_angle

__all__ = [
    "panel_data",
    "influence_matrices",
    "influence_rows",
    "doublet_matrix",
    "doublet_potential",
    "nearest_panel",
    "surface_gradient",
]

_FOUR_PI = 4.0 * math.pi
_TINY = 1e-300


@njit(cache=True, fastmath=True, error_model="numpy")
def _split(c, i0, i1, i2, i3):
    """Area and area-weighted centroid sum of the triangles (i0, i1, i2), (i0, i2, i3)."""
    ex, ey, ez = c[i2, 0] - c[i0, 0], c[i2, 1] - c[i0, 1], c[i2, 2] - c[i0, 2]
    ax, ay, az = c[i1, 0] - c[i0, 0], c[i1, 1] - c[i0, 1], c[i1, 2] - c[i0, 2]
    bx, by, bz = c[i3, 0] - c[i0, 0], c[i3, 1] - c[i0, 1], c[i3, 2] - c[i0, 2]
    t1x, t1y, t1z = _cross(ax, ay, az, ex, ey, ez)
    t2x, t2y, t2z = _cross(ex, ey, ez, bx, by, bz)
    a1 = 0.5 * math.sqrt(t1x * t1x + t1y * t1y + t1z * t1z)
    a2 = 0.5 * math.sqrt(t2x * t2x + t2y * t2y + t2z * t2z)
    gx = (a1 * (c[i0, 0] + c[i1, 0] + c[i2, 0]) + a2 * (c[i0, 0] + c[i2, 0] + c[i3, 0])) / 3.0
    gy = (a1 * (c[i0, 1] + c[i1, 1] + c[i2, 1]) + a2 * (c[i0, 1] + c[i2, 1] + c[i3, 1])) / 3.0
    gz = (a1 * (c[i0, 2] + c[i1, 2] + c[i2, 2]) + a2 * (c[i0, 2] + c[i2, 2] + c[i3, 2])) / 3.0
    return a1 + a2, gx, gy, gz


@njit(cache=True, fastmath=True, error_model="numpy")
def panel_data(corners: np.ndarray, out: np.ndarray) -> None:
    """Centroid, unit normal, area and diameter of each panel.

    Args:
        corners: (Np, 4, 3) corner points, m.
        out: (Np, 8) filled with centroid (m), unit normal (from the diagonals' cross product,
            (c2 - c0) x (c3 - c1)), area (m^2) and diameter (m; longest diagonal). Area and
            centroid are the means over the two ways of cutting the quad into triangles,
            (0,1,2) + (0,2,3) and (1,2,3) + (1,3,0): a warped quad's two cuts differ, and
            the mean (like the normal) does not depend on which corner is listed first, so
            a mesh symmetric about a plane (whose mirror panels list their corners the
            other way round) has symmetric panel data. A planar quad's cuts agree. A
            zero-area panel gets normal 0 and area 0. A triangle's diameter is its longest
            edge.
    """
    for j in range(corners.shape[0]):
        c = corners[j]
        d1x, d1y, d1z = c[2, 0] - c[0, 0], c[2, 1] - c[0, 1], c[2, 2] - c[0, 2]
        d2x, d2y, d2z = c[3, 0] - c[1, 0], c[3, 1] - c[1, 1], c[3, 2] - c[1, 2]
        nx, ny, nz = _cross(d1x, d1y, d1z, d2x, d2y, d2z)
        nn = math.sqrt(nx * nx + ny * ny + nz * nz)
        s1, g1x, g1y, g1z = _split(c, 0, 1, 2, 3)
        s2, g2x, g2y, g2z = _split(c, 1, 2, 3, 0)
        area = 0.5 * (s1 + s2)
        if area > 0.0:
            w = 0.5 / area
            out[j, 0], out[j, 1], out[j, 2] = w * (g1x + g2x), w * (g1y + g2y), w * (g1z + g2z)
        else:
            for k in range(3):
                out[j, k] = 0.25 * (c[0, k] + c[1, k] + c[2, k] + c[3, k])
        if nn > 0.0 and area > 0.0:
            out[j, 3], out[j, 4], out[j, 5] = nx / nn, ny / nn, nz / nn
        else:
            out[j, 3], out[j, 4], out[j, 5] = 0.0, 0.0, 0.0
            area = 0.0
        out[j, 6] = area
        diameter = max(
            math.sqrt(d1x * d1x + d1y * d1y + d1z * d1z),
            math.sqrt(d2x * d2x + d2y * d2y + d2z * d2z),
        )
        triangle = False
        longest = 0.0
        for e in range(4):
            e2 = (e + 1) % 4
            ex, ey, ez = c[e2, 0] - c[e, 0], c[e2, 1] - c[e, 1], c[e2, 2] - c[e, 2]
            le = math.sqrt(ex * ex + ey * ey + ez * ez)
            triangle = triangle or le == 0.0
            longest = max(longest, le)
        # a triangle's diagonals are two of its edges, which two depending on the corner
        # listed twice: its longest edge instead (the same however it is listed)
        out[j, 7] = max(diameter, longest) if triangle else diameter


@njit(cache=True, fastmath=True, error_model="numpy")
def _influence_row(px, py, pz, own, gi, corners, pdata, edges, far_ratio, groups, src, dbl):
    """One target's row of :func:`influence_matrices` (own: its panel, or -1)."""
    for j in range(corners.shape[0]):
        if gi >= 0 and groups[j] == gi:
            continue
        pd = pdata[j]
        dx, dy, dz = px - pd[0], py - pd[1], pz - pd[2]
        r = math.sqrt(dx * dx + dy * dy + dz * dz)
        if r > far_ratio * pd[7]:
            src[j] = -pd[6] / (_FOUR_PI * r)
            dbl[j] = -pd[6] * (pd[3] * dx + pd[4] * dy + pd[5] * dz) / (_FOUR_PI * r**3)
            continue
        omega, integral, _, _, _ = near_panel(px, py, pz, corners[j], edges[j], pd, 0.0, own == j)
        src[j] = -integral / _FOUR_PI
        dbl[j] = 0.5 if own == j else -omega / _FOUR_PI


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def influence_matrices(
    corners: np.ndarray,
    pdata: np.ndarray,
    points: np.ndarray,
    self_panels: bool,
    far_ratio: float,
    groups: np.ndarray,
    out_src: np.ndarray,
    out_dbl: np.ndarray,
) -> None:
    """Potential of unit source and unit doublet panels at points.

    Args:
        corners: (Np, 4, 3) panel corners, m.
        pdata: (Np, 8) from :func:`panel_data`.
        points: (M, 3) field points, m.
        self_panels: points[i] is panel i's collocation point (centroid), approached from
            inside (K&P §12.5): the doublet self-influence is then +1/2.
        far_ratio: point approximations beyond far_ratio x panel diameter.
        groups: (Np,) int64 rigid group of each panel; with ``self_panels``, entries (i, j)
            with groups[i] == groups[j] >= 0 are left untouched (they do not change under
            the group's rigid motion, so a caller may keep them from an earlier call).
            Pass all -1 to fill everything.
        out_src: (M, Np) potential per unit source strength, m.
        out_dbl: (M, Np) potential per unit doublet strength, 1.
    """
    edges = edge_data(corners, pdata)
    for i in prange(points.shape[0]):
        own = i if self_panels else -1
        gi = groups[i] if self_panels else -1
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        _influence_row(
            px, py, pz, own, gi, corners, pdata, edges, far_ratio, groups, out_src[i], out_dbl[i]
        )


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def influence_rows(
    corners: np.ndarray,
    pdata: np.ndarray,
    rows: np.ndarray,
    far_ratio: float,
    groups: np.ndarray,
    out_src: np.ndarray,
    out_dbl: np.ndarray,
) -> None:
    """:func:`influence_matrices` at the centroids of the panels ``rows`` (M,) int64 only
    (self terms and rigid groups as there): out_src, out_dbl (M, Np)."""
    edges = edge_data(corners, pdata)
    for i in prange(rows.shape[0]):
        r = rows[i]
        px, py, pz, g = pdata[r, 0], pdata[r, 1], pdata[r, 2], groups[r]
        _influence_row(
            px, py, pz, r, g, corners, pdata, edges, far_ratio, groups, out_src[i], out_dbl[i]
        )


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def doublet_matrix(
    corners: np.ndarray,
    pdata: np.ndarray,
    points: np.ndarray,
    point_groups: np.ndarray,
    groups: np.ndarray,
    far_ratio: float,
    out: np.ndarray,
) -> None:
    """Potential (M, Np) at points (M, 3) of unit doublet panels (no self terms).

    Entries (i, j) with point_groups[i] == groups[j] >= 0 are left untouched (one rigid
    group: constant under its motion); pass -1 everywhere to fill all.
    """
    for i in prange(points.shape[0]):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        gi = point_groups[i]
        for j in range(corners.shape[0]):
            if gi >= 0 and groups[j] == gi:
                continue
            pd = pdata[j]
            dx, dy, dz = px - pd[0], py - pd[1], pz - pd[2]
            r = math.sqrt(dx * dx + dy * dy + dz * dz)
            if pd[6] == 0.0:
                out[i, j] = 0.0
            elif r > far_ratio * pd[7]:
                out[i, j] = -pd[6] * (pd[3] * dx + pd[4] * dy + pd[5] * dz) / (_FOUR_PI * r**3)
            else:
                out[i, j] = -solid_angle(px, py, pz, corners[j]) / _FOUR_PI


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def doublet_potential(
    corners: np.ndarray,
    pdata: np.ndarray,
    mu: np.ndarray,
    core: np.ndarray,
    points: np.ndarray,
    far_ratio: float,
    out: np.ndarray,
) -> None:
    """Potential (M,) at points (M, 3) of doublet panels of strengths mu (Np,), m^2/s.

    ``core`` (Np,) m: the potential jump -mu across a panel is smoothed over a layer of
    that half-thickness, Omega -> Omega |z| / sqrt(z^2 + core^2), with z the distance to
    the panel's plane: a heuristic counterpart of the vortex core, so that a wake sheet
    passing through a collocation point changes its potential continuously. It also damps
    the panel's influence on points near its plane beside it, so it is only for free wakes
    that wander near the body (the fish), not for a wake leaving a wing in its own plane.
    0 = exact.
    """
    for i in prange(points.shape[0]):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        acc = 0.0
        for j in range(corners.shape[0]):
            pd = pdata[j]
            if pd[6] == 0.0 or mu[j] == 0.0:
                continue
            dx, dy, dz = px - pd[0], py - pd[1], pz - pd[2]
            r = math.sqrt(dx * dx + dy * dy + dz * dz)
            if r > far_ratio * pd[7] and r > 3.0 * core[j]:
                acc -= mu[j] * pd[6] * (pd[3] * dx + pd[4] * dy + pd[5] * dz) / (_FOUR_PI * r**3)
            else:
                omega = solid_angle(px, py, pz, corners[j])
                if core[j] > 0.0:
                    z = pd[3] * dx + pd[4] * dy + pd[5] * dz
                    omega *= abs(z) / math.sqrt(z * z + core[j] * core[j])
                acc -= mu[j] * omega / _FOUR_PI
        out[i] = acc


@njit(cache=True, fastmath=True, error_model="numpy")
def nearest_panel(pdata: np.ndarray, points: np.ndarray, nearest: np.ndarray) -> None:
    """Index (M,) of the panel whose centroid is nearest to each point, or -1 if no
    centroid is within that panel's diameter (the point is then surely outside the body).

    Args:
        pdata: (Np, 8) panel data.  points: (M, 3), m.  nearest: (M,) int64, filled.
    """
    for i in range(points.shape[0]):
        best, arg, close = 1e300, -1, False
        for j in range(pdata.shape[0]):
            dx = points[i, 0] - pdata[j, 0]
            dy = points[i, 1] - pdata[j, 1]
            dz = points[i, 2] - pdata[j, 2]
            d2 = dx * dx + dy * dy + dz * dz
            if d2 < pdata[j, 7] * pdata[j, 7]:
                close = True
            if d2 < best:
                best, arg = d2, j
        nearest[i] = arg if close else -1


@njit(cache=True, fastmath=True, error_model="numpy")
def surface_gradient(
    pdata: np.ndarray, values: np.ndarray, nbr: np.ndarray, out: np.ndarray
) -> None:
    """Tangential surface gradient of a per-panel field by least squares over neighbours.

    For panel i, g minimizes sum_k (f_k - f_i - g.t_k)^2 / |t_k|^2 with t_k the neighbour
    centroid offset unfolded onto panel i's tangent plane (projected, then rescaled to the
    offset's length), and g.n = 0 (the discrete form of K&P
    Eq. 12.37's tangential derivatives for an unstructured mesh).

    Args:
        pdata: (Np, 8) panel data.
        values: (Np,) field (e.g. doublet strength mu, m^2/s).
        nbr: (Np, K) int64 neighbour panel indices, -1 for none (trailing-edge edges are
            not neighbours).
        out: (Np, 3) gradient, field units per m.
    """
    a = np.empty((3, 3))
    b = np.empty(3)
    for i in range(pdata.shape[0]):
        nx, ny, nz = pdata[i, 3], pdata[i, 4], pdata[i, 5]
        a[0, 0], a[0, 1], a[0, 2] = nx * nx, nx * ny, nx * nz
        a[1, 0], a[1, 1], a[1, 2] = ny * nx, ny * ny, ny * nz
        a[2, 0], a[2, 1], a[2, 2] = nz * nx, nz * ny, nz * nz
        b[:] = 0.0
        for kk in range(nbr.shape[1]):
            k = nbr[i, kk]
            if k < 0:
                continue
            tx = pdata[k, 0] - pdata[i, 0]
            ty = pdata[k, 1] - pdata[i, 1]
            tz = pdata[k, 2] - pdata[i, 2]
            dist2 = tx * tx + ty * ty + tz * tz
            tn = tx * nx + ty * ny + tz * nz
            tx, ty, tz = tx - tn * nx, ty - tn * ny, tz - tn * nz
            # unfold onto the tangent plane: keep the direction, restore the chord length
            # (an arc-length estimate), else curvature shortens offsets and inflates g
            scale = math.sqrt(dist2 / max(tx * tx + ty * ty + tz * tz, _TINY))
            tx, ty, tz = tx * scale, ty * scale, tz * scale
            w = 1.0 / max(dist2, _TINY)
            df = values[k] - values[i]
            a[0, 0] += w * tx * tx
            a[0, 1] += w * tx * ty
            a[0, 2] += w * tx * tz
            a[1, 0] += w * ty * tx
            a[1, 1] += w * ty * ty
            a[1, 2] += w * ty * tz
            a[2, 0] += w * tz * tx
            a[2, 1] += w * tz * ty
            a[2, 2] += w * tz * tz
            b[0] += w * tx * df
            b[1] += w * ty * df
            b[2] += w * tz * df
        g = np.linalg.solve(a, b)
        out[i, 0], out[i, 1], out[i, 2] = g[0], g[1], g[2]
