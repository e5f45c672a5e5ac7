"""Numba helpers for one quadrilateral panel seen from a point: solid angle, source integral.

Conventions as in :mod:`._kernels` (float64, SI, one Cartesian frame; ``c`` (4, 3) corners
counter-clockwise about the unit normal, a triangle repeats one corner; ``pd`` (8,) the
panel's row of :func:`._kernels.panel_data`).

The exact near-field influence of a panel needs, from the field point P, the four corner
vectors r_k = c_k - P and their lengths, for the solid angle (Van Oosterom & Strackee,
IEEE Trans. Biomed. Eng. 30 (1983) 125, on the triangles (0,1,2) and (0,2,3)) and for the
source integral (K&P Eqs. 10.89-10.95 written with the in-plane edge normals)

    integral dS/r = sum_edges h_e ln[(r_a + r_b + d_e)/(r_a + r_b - d_e)] - z Omega_n.

:func:`near_panel` computes both from one set of four lengths, with the panel's edge
lengths d_e and unit edge normals nu_e precomputed once per panel (:func:`edge_data`)
instead of once per (point, panel) pair; the formulas are those of the earlier per-pair
helpers, term by term, so the results agree to rounding (tests/core/hydro/test_kernels.py).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["edge_data", "near_panel", "solid_angle"]


@njit(cache=True, fastmath=True, error_model="numpy")
def _cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


@njit(cache=True, fastmath=True, error_model="numpy")
def edge_data(corners: np.ndarray, pdata: np.ndarray) -> np.ndarray:
    """(Np, 4, 4) per edge e (corner e -> e + 1) of each panel: the outward in-plane unit
    edge normal nu_e = (c_{e+1} - c_e) x n / d_e (0:3) and the edge length d_e (3, m); an
    edge shorter than 1e-14 of the panel's diameter (a triangle's repeated corner) gets
    d_e = 0 and is skipped by :func:`near_panel`.

    Args:
        corners: (Np, 4, 3) panel corners, m.  pdata: (Np, 8) from ``panel_data``.
    """
    out = np.zeros((corners.shape[0], 4, 4))
    for j in range(corners.shape[0]):
        c, pd = corners[j], pdata[j]
        for e in range(4):
            e2 = (e + 1) % 4
            abx, aby, abz = c[e2, 0] - c[e, 0], c[e2, 1] - c[e, 1], c[e2, 2] - c[e, 2]
            d = math.sqrt(abx * abx + aby * aby + abz * abz)
            if d <= 1e-14 * pd[7]:
                continue
            vx, vy, vz = _cross(abx, aby, abz, pd[3], pd[4], pd[5])
            out[j, e, 0], out[j, e, 1], out[j, e, 2], out[j, e, 3] = vx / d, vy / d, vz / d, d
    return out


@njit(cache=True, fastmath=True, error_model="numpy")
def _tri(ax, ay, az, la, bx, by, bz, lb, cx, cy, cz, lc):
    """(num, den) of the triangle of corner vectors a, b, c (from P, lengths la, lb, lc):
    its signed solid angle, > 0 on its +n side, is -2 atan2(num, den) (Van Oosterom &
    Strackee 1983).

    P on the triangle's plane (|num| within 1e-12 of la lb lc, rounding) gets num = 0 and
    so a solid angle of 0 (:func:`_pair_angle`): outside the triangle that is the value,
    on it or on its edge it is the principal value, the mean of the +-2 pi (+-pi at an
    edge) of its two sides. Without it, at a point on an edge (where den is 0 too) the
    signs of two rounding errors chose anything in (-2 pi, 2 pi]: the lattice's vortex-force
    points on the closed fairing's edge got a random part of the fairing's source jump.
    """
    qx, qy, qz = _cross(bx, by, bz, cx, cy, cz)
    num = ax * qx + ay * qy + az * qz
    if abs(num) <= 1e-12 * la * lb * lc:
        num = 0.0
    den = (
        la * lb * lc
        + (ax * bx + ay * by + az * bz) * lc
        + (ax * cx + ay * cy + az * cz) * lb
        + (bx * cx + by * cy + bz * cz) * la
    )
    return num, den


@njit(cache=True, fastmath=True, error_model="numpy")
def _pair_angle(n1, d1, n2, d2):
    """Omega = -2 (atan2(n1, d1) + atan2(n2, d2)) of two triangles (see :func:`_tri`).

    With d1, d2 > 0 both angles lie in (-pi/2, pi/2), so their sum is in (-pi, pi) and is
    the argument of the product (d1 + i n1)(d2 + i n2): one atan2 instead of two.
    """
    if d1 > 0.0 and d2 > 0.0:
        return -2.0 * math.atan2(n1 * d2 + n2 * d1, d1 * d2 - n1 * n2)
    t1 = 0.0 if (n1 == 0.0 and d1 <= 0.0) else math.atan2(n1, d1)
    t2 = 0.0 if (n2 == 0.0 and d2 <= 0.0) else math.atan2(n2, d2)
    return -2.0 * (t1 + t2)


@njit(cache=True, fastmath=True, error_model="numpy")
def _corner(px, py, pz, c, k):
    """r_k = c_k - P and |r_k|."""
    x, y, z = c[k, 0] - px, c[k, 1] - py, c[k, 2] - pz
    return x, y, z, math.sqrt(x * x + y * y + z * z)


@njit(cache=True, fastmath=True, error_model="numpy")
def solid_angle(px, py, pz, c):
    """Signed solid angle Omega_n of the quad c (4, 3) seen from P, > 0 on its +n side."""
    x0, y0, z0, l0 = _corner(px, py, pz, c, 0)
    x1, y1, z1, l1 = _corner(px, py, pz, c, 1)
    x2, y2, z2, l2 = _corner(px, py, pz, c, 2)
    x3, y3, z3, l3 = _corner(px, py, pz, c, 3)
    n1, d1 = _tri(x0, y0, z0, l0, x1, y1, z1, l1, x2, y2, z2, l2)
    n2, d2 = _tri(x0, y0, z0, l0, x2, y2, z2, l2, x3, y3, z3, l3)
    return _pair_angle(n1, d1, n2, d2)


@njit(cache=True, fastmath=True, error_model="numpy")
def _edge(ed, e, x, y, z, ra, bx, by, bz, rb, core2):
    """One edge's terms h_e L_e and L_e nu_e, with L_e = ln[(ra + rb + d)/(ra + rb - d)]
    the edge logarithm (regularized by 1e-12 d + core2 / d); zeros if the edge is skipped.

    (x, y, z) = a - P and (bx, by, bz) = b - P are the edge's ends from P, ra and rb their
    lengths. Where P sees the edge at an obtuse angle (near the edge itself) ra + rb - d
    cancels; for velocities (core2 > 0, points that may lie on an edge) it is computed there
    as 2 |r_a x r_b|^2 / ((ra rb - r_a . r_b)(ra + rb + d)), the same number without the
    cancellation, so that the regularized logarithm at a point on an edge does not depend
    on rounding (potentials, at centroids, never meet it).
    """
    d = ed[e, 3]
    if d == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    vx, vy, vz = ed[e, 0], ed[e, 1], ed[e, 2]
    dot = x * bx + y * by + z * bz
    if core2 > 0.0 and dot < 0.0:  # a velocity (maybe on an edge): cancellation-free
        qx, qy, qz = _cross(x, y, z, bx, by, bz)
        gap = 2.0 * (qx * qx + qy * qy + qz * qz) / ((ra * rb - dot) * (ra + rb + d))
    else:
        gap = ra + rb - d
    den = gap + 1e-12 * d + core2 / d
    lg = math.log((ra + rb + d) / den)
    return (vx * x + vy * y + vz * z) * lg, vx * lg, vy * lg, vz * lg


@njit(cache=True, fastmath=True, error_model="numpy")
def near_panel(px, py, pz, c, ed, pd, core2, self_panel):
    """Exact influence terms of one panel at P: (Omega, I, gx, gy, gz).

    Omega is the signed solid angle (0 when ``self_panel``: P is the panel's own centroid,
    where the caller knows the doublet limit), I = integral dS/r (m) and
    g = grad_P(-I) = sum_e nu_e L_e + Omega n (K&P Eqs. 10.90-10.92 up to 1/(4 pi)).

    Args:
        c: (4, 3) corners.  ed: (4, 4) the panel's :func:`edge_data`.  pd: (8,) its
            panel data.  core2: m^2, regularizes the edge logarithm for velocities at
            points on an edge (0: exact).  self_panel: skip the solid angle.
    """
    x0, y0, z0, l0 = _corner(px, py, pz, c, 0)
    x1, y1, z1, l1 = _corner(px, py, pz, c, 1)
    x2, y2, z2, l2 = _corner(px, py, pz, c, 2)
    x3, y3, z3, l3 = _corner(px, py, pz, c, 3)
    omega = 0.0
    if not self_panel:
        n1, d1 = _tri(x0, y0, z0, l0, x1, y1, z1, l1, x2, y2, z2, l2)
        n2, d2 = _tri(x0, y0, z0, l0, x2, y2, z2, l2, x3, y3, z3, l3)
        omega = _pair_angle(n1, d1, n2, d2)
    s0, ax, ay, az = _edge(ed, 0, x0, y0, z0, l0, x1, y1, z1, l1, core2)
    s1, bx, by, bz = _edge(ed, 1, x1, y1, z1, l1, x2, y2, z2, l2, core2)
    s2, cx, cy, cz = _edge(ed, 2, x2, y2, z2, l2, x3, y3, z3, l3, core2)
    s3, dx, dy, dz = _edge(ed, 3, x3, y3, z3, l3, x0, y0, z0, l0, core2)
    nx, ny, nz = pd[3], pd[4], pd[5]
    z = nx * (px - pd[0]) + ny * (py - pd[1]) + nz * (pz - pd[2])
    integral = s0 + s1 + s2 + s3 - z * omega
    gx = omega * nx + ax + bx + cx + dx
    gy = omega * ny + ay + by + cy + dy
    gz = omega * nz + az + bz + cz + dz
    return omega, integral, gx, gy, gz
