"""Numba kernels of the panel method: velocities (Biot-Savart) of sources, doublets, vortices.

Same conventions as :mod:`._kernels` (float64, SI, one Cartesian frame; ``corners``
(Np, 4, 3) counter-clockwise about the unit normal; ``pdata`` (Np, 8) from
:func:`._kernels.panel_data`). The velocity is the gradient of the perturbation potential
of :mod:`._kernels` (K&P Eqs. 10.90-10.92 for the source, 10.107 for the far-field
doublet), and a constant-strength doublet panel mu is a vortex ring of circulation +mu
along its corner order (K&P §10.4.3).

Vortex segments use the Biot-Savart law of K&P Eq. 10.115 desingularized with a
Vatistas n = 2 core of radius r_c (Vatistas, Kozel & Mih, Exp. Fluids 11 (1991) 73):
the swirl 1/h becomes h / sqrt(r_c^4 + h^4), i.e.

    v = Gamma/(4 pi) (r1 x r2) [r0.(r1/|r1| - r2/|r2|)] / sqrt(|r1 x r2|^4 + (|r0| r_c)^4).

The influence-matrix kernels (:func:`ring_normal_velocity_matrix`,
:func:`source_normal_velocity_matrix`) are exact (no core): they give the normal velocity
at the collocation points of zero-thickness lattice panels, where the Neumann condition
is imposed (K&P §12.3, Eq. 12.7). A point on a segment's own line (closer than 1e-9 of
its length) gets no velocity from that segment: Biot-Savart's principal value there is
zero, and it is where the lattice's trailing-edge collocation point lies (Lan's rule),
on a segment whose net circulation the Kutta condition makes zero.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from fishtail_twin.core.hydro._quad import _cross, edge_data, near_panel

__all__ = [
    "source_velocity",
    "doublet_velocity",
    "segment_velocity",
    "ring_normal_velocity_matrix",
    "source_normal_velocity_matrix",
]

_FOUR_PI = 4.0 * math.pi
#: a point closer than this fraction of a segment's length to its line gets no velocity
#: from it in the exact (coreless) matrix kernels
_ON_LINE = 1e-9


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def source_velocity(
    corners: np.ndarray,
    pdata: np.ndarray,
    sigma: np.ndarray,
    core: float,
    points: np.ndarray,
    far_ratio: float,
    out: np.ndarray,
) -> None:
    """Velocity (M, 3), m/s, at points (M, 3) of source panels of strengths sigma (Np,), m/s.

    ``core`` (m) regularizes the logarithmic edge singularity (points on a panel edge,
    e.g. the trailing edge); 0 gives the exact K&P Eqs. 10.90-10.92.
    """
    core2 = core * core
    edges = edge_data(corners, pdata)
    for i in prange(points.shape[0]):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        ux, uy, uz = 0.0, 0.0, 0.0
        for j in range(corners.shape[0]):
            pd = pdata[j]
            if pd[6] == 0.0 or sigma[j] == 0.0:
                continue
            dx, dy, dz = px - pd[0], py - pd[1], pz - pd[2]
            r = math.sqrt(dx * dx + dy * dy + dz * dz)
            if r > far_ratio * pd[7]:
                f = sigma[j] * pd[6] / (_FOUR_PI * r**3)
                ux += f * dx
                uy += f * dy
                uz += f * dz
                continue
            _, _, gx, gy, gz = near_panel(px, py, pz, corners[j], edges[j], pd, core2, False)
            f = sigma[j] / _FOUR_PI
            ux += f * gx
            uy += f * gy
            uz += f * gz
        out[i, 0], out[i, 1], out[i, 2] = ux, uy, uz


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def doublet_velocity(
    corners: np.ndarray,
    pdata: np.ndarray,
    mu: np.ndarray,
    core: np.ndarray,
    points: np.ndarray,
    far_ratio: float,
    out: np.ndarray,
) -> None:
    """Velocity (M, 3), m/s, at points (M, 3) of doublet panels (vortex rings).

    Args:
        corners, pdata: the panels (see module docstring).
        mu: (Np,) doublet strengths, m^2/s (ring circulation +mu along the corner order).
        core: (Np,) Vatistas core radius of each ring, m (0 = singular Biot-Savart).
        points: (M, 3), m.
        far_ratio: point-doublet velocity beyond far_ratio x diameter (K&P Eq. 10.107:
            grad of -A mu n.r / (4 pi r^3)).
        out: (M, 3) filled, m/s.
    """
    for i in prange(points.shape[0]):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        ux, uy, uz = 0.0, 0.0, 0.0
        for j in range(corners.shape[0]):
            pd = pdata[j]
            if mu[j] == 0.0:
                continue
            c = corners[j]
            dx, dy, dz = px - pd[0], py - pd[1], pz - pd[2]
            r = math.sqrt(dx * dx + dy * dy + dz * dz)
            if pd[6] > 0.0 and r > far_ratio * pd[7] and r > 3.0 * core[j]:
                ndr = pd[3] * dx + pd[4] * dy + pd[5] * dz
                f = -mu[j] * pd[6] / _FOUR_PI
                r3 = r**3
                r5 = r3 * r * r
                ux += f * (pd[3] / r3 - 3.0 * ndr * dx / r5)
                uy += f * (pd[4] / r3 - 3.0 * ndr * dy / r5)
                uz += f * (pd[5] / r3 - 3.0 * ndr * dz / r5)
                continue
            gam = mu[j] / _FOUR_PI
            rc = core[j]
            for e in range(4):
                e2 = (e + 1) % 4
                r0x, r0y, r0z = c[e2, 0] - c[e, 0], c[e2, 1] - c[e, 1], c[e2, 2] - c[e, 2]
                l0sq = r0x * r0x + r0y * r0y + r0z * r0z
                if l0sq == 0.0:
                    continue
                r1x, r1y, r1z = px - c[e, 0], py - c[e, 1], pz - c[e, 2]
                r2x, r2y, r2z = px - c[e2, 0], py - c[e2, 1], pz - c[e2, 2]
                l1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
                l2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
                if l1 < 1e-14 or l2 < 1e-14:
                    continue
                cx, cy, cz = _cross(r1x, r1y, r1z, r2x, r2y, r2z)
                csq = cx * cx + cy * cy + cz * cz
                den = math.sqrt(csq * csq + (l0sq * rc * rc) ** 2)
                if den < 1e-30 * l0sq * l0sq:
                    continue
                dot = r0x * (r1x / l1 - r2x / l2) + r0y * (r1y / l1 - r2y / l2)
                dot += r0z * (r1z / l1 - r2z / l2)
                f = gam * dot / den
                ux += f * cx
                uy += f * cy
                uz += f * cz
        out[i, 0], out[i, 1], out[i, 2] = ux, uy, uz


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def segment_velocity(
    ends: np.ndarray,
    gamma: np.ndarray,
    core: np.ndarray,
    points: np.ndarray,
    far_ratio: float,
    out: np.ndarray,
) -> None:
    """Velocity (M, 3), m/s, at points (M, 3) of straight vortex segments (K&P Eq. 10.115).

    Args:
        ends: (S, 2, 3) start and end point of each segment, m.
        gamma: (S,) circulation along start -> end, m^2/s.
        core: (S,) Vatistas n = 2 core radius, m.
        points: (M, 3), m.
        far_ratio: beyond far_ratio x segment length (and 3 cores) from its midpoint, the
            segment is a vortex element, v = Gamma/(4 pi) r0 x r / |r|^3 (K&P Eq. 2.68,
            Biot-Savart for a short element); use a huge value for exact everywhere.
        out: (M, 3) filled, m/s.
    """
    for i in prange(points.shape[0]):
        px, py, pz = points[i, 0], points[i, 1], points[i, 2]
        ux, uy, uz = 0.0, 0.0, 0.0
        for e in range(ends.shape[0]):
            if gamma[e] == 0.0:
                continue
            ax, ay, az = ends[e, 0, 0], ends[e, 0, 1], ends[e, 0, 2]
            r0x, r0y, r0z = ends[e, 1, 0] - ax, ends[e, 1, 1] - ay, ends[e, 1, 2] - az
            l0sq = r0x * r0x + r0y * r0y + r0z * r0z
            if l0sq == 0.0:
                continue
            r1x, r1y, r1z = px - ax, py - ay, pz - az
            rc = core[e]
            mx, my, mz = r1x - 0.5 * r0x, r1y - 0.5 * r0y, r1z - 0.5 * r0z
            rm2 = mx * mx + my * my + mz * mz
            if rm2 > far_ratio * far_ratio * l0sq and rm2 > 9.0 * rc * rc:
                f = gamma[e] / (_FOUR_PI * rm2 * math.sqrt(rm2))
                cx, cy, cz = _cross(r0x, r0y, r0z, mx, my, mz)
                ux += f * cx
                uy += f * cy
                uz += f * cz
                continue
            r2x, r2y, r2z = r1x - r0x, r1y - r0y, r1z - r0z
            l1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
            l2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
            if l1 < 1e-14 or l2 < 1e-14:
                continue
            cx, cy, cz = _cross(r1x, r1y, r1z, r2x, r2y, r2z)
            csq = cx * cx + cy * cy + cz * cz
            if rc == 0.0 and csq <= (_ON_LINE * l0sq) ** 2:
                continue  # on the segment's line: principal value 0
            den = math.sqrt(csq * csq + (l0sq * rc * rc) ** 2)
            if den < 1e-30 * l0sq * l0sq:
                continue
            dot = r0x * (r1x / l1 - r2x / l2) + r0y * (r1y / l1 - r2y / l2)
            dot += r0z * (r1z / l1 - r2z / l2)
            f = gamma[e] / _FOUR_PI * dot / den
            ux += f * cx
            uy += f * cy
            uz += f * cz
        out[i, 0], out[i, 1], out[i, 2] = ux, uy, uz


@njit(cache=True, fastmath=True, error_model="numpy")
def _ring_unit_velocity(px, py, pz, c):
    """Exact velocity at P of a unit vortex ring (Gamma = 1 along the corner order)."""
    ux, uy, uz = 0.0, 0.0, 0.0
    for e in range(4):
        e2 = (e + 1) % 4
        r0x, r0y, r0z = c[e2, 0] - c[e, 0], c[e2, 1] - c[e, 1], c[e2, 2] - c[e, 2]
        l0sq = r0x * r0x + r0y * r0y + r0z * r0z
        if l0sq == 0.0:
            continue
        r1x, r1y, r1z = px - c[e, 0], py - c[e, 1], pz - c[e, 2]
        r2x, r2y, r2z = px - c[e2, 0], py - c[e2, 1], pz - c[e2, 2]
        l1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
        l2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
        cx, cy, cz = _cross(r1x, r1y, r1z, r2x, r2y, r2z)
        csq = cx * cx + cy * cy + cz * cz
        # |r1 x r2| = h |r0|: skip points within _ON_LINE |r0| of the segment's line
        if csq <= (_ON_LINE * l0sq) ** 2 or l1 == 0.0 or l2 == 0.0:
            continue
        dot = r0x * (r1x / l1 - r2x / l2) + r0y * (r1y / l1 - r2y / l2)
        dot += r0z * (r1z / l1 - r2z / l2)
        f = dot / (_FOUR_PI * csq)
        ux += f * cx
        uy += f * cy
        uz += f * cz
    return ux, uy, uz


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def ring_normal_velocity_matrix(
    corners: np.ndarray,
    pdata: np.ndarray,
    targets: np.ndarray,
    target_groups: np.ndarray,
    groups: np.ndarray,
    far_ratio: float,
    out: np.ndarray,
) -> None:
    """Normal velocity at target points of unit doublet panels (vortex rings), exact.

    Args:
        corners: (Np, 4, 3) panel corners, m.
        pdata: (Np, 8) from :func:`._kernels.panel_data`.
        targets: (M, 6) point (0:3, m) and unit normal (3:6) of each target.
        target_groups: (M,) int64 rigid group of each target; entries (i, j) with
            target_groups[i] == groups[j] >= 0 are left untouched (constant under the
            group's rigid motion: the normal velocity is a frame-invariant scalar).
        groups: (Np,) int64 rigid group of each panel (-1: deforms).
        far_ratio: point-doublet velocity beyond far_ratio x panel diameter
            (K&P Eq. 10.107).
        out: (M, Np) filled: n_i . v_j per unit mu_j, 1/m.
    """
    for i in prange(targets.shape[0]):
        px, py, pz = targets[i, 0], targets[i, 1], targets[i, 2]
        nx, ny, nz = targets[i, 3], targets[i, 4], targets[i, 5]
        gi = target_groups[i]
        for j in range(corners.shape[0]):
            if gi >= 0 and groups[j] == gi:
                continue
            pd = pdata[j]
            dx, dy, dz = px - pd[0], py - pd[1], pz - pd[2]
            r = math.sqrt(dx * dx + dy * dy + dz * dz)
            if pd[6] > 0.0 and r > far_ratio * pd[7]:
                ndr = pd[3] * dx + pd[4] * dy + pd[5] * dz
                r3 = r**3
                r5 = r3 * r * r
                f = -pd[6] / _FOUR_PI
                ux = f * (pd[3] / r3 - 3.0 * ndr * dx / r5)
                uy = f * (pd[4] / r3 - 3.0 * ndr * dy / r5)
                uz = f * (pd[5] / r3 - 3.0 * ndr * dz / r5)
            else:
                ux, uy, uz = _ring_unit_velocity(px, py, pz, corners[j])
            out[i, j] = nx * ux + ny * uy + nz * uz


@njit(cache=True, parallel=True, fastmath=True, error_model="numpy")
def source_normal_velocity_matrix(
    corners: np.ndarray,
    pdata: np.ndarray,
    targets: np.ndarray,
    target_groups: np.ndarray,
    groups: np.ndarray,
    far_ratio: float,
    out: np.ndarray,
) -> None:
    """Normal velocity at target points of unit source panels, exact (K&P Eqs. 10.90-10.92).

    Arguments as :func:`ring_normal_velocity_matrix`; ``out`` (M, Np): n_i . v_j per unit
    sigma_j, 1. Targets must not lie on a source panel's edge (lattice collocation points
    do not).
    """
    edges = edge_data(corners, pdata)
    for i in prange(targets.shape[0]):
        px, py, pz = targets[i, 0], targets[i, 1], targets[i, 2]
        nx, ny, nz = targets[i, 3], targets[i, 4], targets[i, 5]
        gi = target_groups[i]
        for j in range(corners.shape[0]):
            if gi >= 0 and groups[j] == gi:
                continue
            pd = pdata[j]
            dx, dy, dz = px - pd[0], py - pd[1], pz - pd[2]
            r = math.sqrt(dx * dx + dy * dy + dz * dz)
            if r > far_ratio * pd[7]:
                f = pd[6] / (_FOUR_PI * r**3)
                out[i, j] = f * (nx * dx + ny * dy + nz * dz)
                continue
            _, _, gx, gy, gz = near_panel(px, py, pz, corners[j], edges[j], pd, 0.0, False)
            out[i, j] = (nx * gx + ny * gy + nz * gz) / _FOUR_PI
