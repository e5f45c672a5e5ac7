"""Slow NumPy references for the numba kernels of :mod:`._kernels` (tests and benchmark).

Two kinds:

* the same closed forms, vectorized over (points x panels) in NumPy
  (:func:`influence_matrices_numpy`, :func:`segment_velocity_numpy`): the benchmark's
  numba-vs-NumPy ratio and a check that the numba loops implement the formulas;
* independent numerical integrations (:func:`panel_potentials_quadrature`): Gauss-Legendre
  quadrature of the source and doublet integrals of K&P Eqs. 10.89 and 10.103 over the
  bilinear panel, to check the closed forms themselves.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "panel_potentials_quadrature",
    "influence_matrices_numpy",
    "segment_velocity_numpy",
]

_FOUR_PI = 4.0 * np.pi


def panel_potentials_quadrature(
    corners: np.ndarray, normal: np.ndarray, point: np.ndarray, order: int = 80
) -> tuple[float, float]:
    """(source, doublet) potential of one unit-strength panel at ``point`` by quadrature.

    The panel is the bilinear surface through its 4 corners; ``normal`` is the unit normal
    of the doublet axis. K&P Eqs. 10.89 (source) and 10.103 (doublet).
    """
    g, w = np.polynomial.legendre.leggauss(order)
    u = 0.5 * (g + 1.0)
    w = 0.5 * w
    uu, vv = np.meshgrid(u, u, indexing="ij")
    ww = np.outer(w, w)
    q = corners
    x = (
        ((1 - uu) * (1 - vv))[..., None] * q[0]
        + (uu * (1 - vv))[..., None] * q[1]
        + (uu * vv)[..., None] * q[2]
        + ((1 - uu) * vv)[..., None] * q[3]
    )
    xu = (1 - vv)[..., None] * (q[1] - q[0]) + vv[..., None] * (q[2] - q[3])
    xv = (1 - uu)[..., None] * (q[3] - q[0]) + uu[..., None] * (q[2] - q[1])
    jac = np.linalg.norm(np.cross(xu, xv), axis=-1)
    d = point - x
    r = np.linalg.norm(d, axis=-1)
    src = -np.sum(ww * jac / r) / _FOUR_PI
    dbl = -np.sum(ww * jac * (d @ normal) / r**3) / _FOUR_PI
    return float(src), float(dbl)


def _solid_angle_tri(p: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Van Oosterom & Strackee solid angle, (M, Np), > 0 on the +n side (n = (b-a)x(c-a))."""
    r1, r2, r3 = a[None] - p[:, None], b[None] - p[:, None], c[None] - p[:, None]
    l1, l2, l3 = (np.linalg.norm(r, axis=-1) for r in (r1, r2, r3))
    num = np.einsum("ijk,ijk->ij", r1, np.cross(r2, r3))
    den = (
        l1 * l2 * l3
        + np.einsum("ijk,ijk->ij", r1, r2) * l3
        + np.einsum("ijk,ijk->ij", r1, r3) * l2
        + np.einsum("ijk,ijk->ij", r2, r3) * l1
    )
    out = -2.0 * np.arctan2(num, den)
    return np.where((num == 0.0) & (den <= 0.0), 0.0, out)


def influence_matrices_numpy(
    corners: np.ndarray, pdata: np.ndarray, points: np.ndarray, self_panels: bool, far_ratio: float
) -> tuple[np.ndarray, np.ndarray]:
    """NumPy version of :func:`._kernels.influence_matrices` (all entries, no groups)."""
    c, n, area, diam = pdata[:, 0:3], pdata[:, 3:6], pdata[:, 6], pdata[:, 7]
    d = points[:, None, :] - c[None]
    r = np.linalg.norm(d, axis=-1)
    z = np.einsum("ijk,jk->ij", d, n)
    omega = _solid_angle_tri(points, corners[:, 0], corners[:, 1], corners[:, 2])
    omega += _solid_angle_tri(points, corners[:, 0], corners[:, 2], corners[:, 3])
    if self_panels:
        idx = np.arange(points.shape[0])
        omega[idx, idx] = 0.0
    integral = -z * omega
    for e in range(4):
        a, b = corners[:, e], corners[:, (e + 1) % 4]
        ab = b - a
        dl = np.linalg.norm(ab, axis=-1)
        ok = dl > 1e-14 * diam
        nu = np.cross(ab, n) / np.where(ok, dl, 1.0)[:, None]
        h = np.einsum("jk,ijk->ij", nu, a[None] - points[:, None])
        ra = np.linalg.norm(points[:, None] - a[None], axis=-1)
        rb = np.linalg.norm(points[:, None] - b[None], axis=-1)
        den = ra + rb - dl + 1e-12 * dl
        lg = np.log((ra + rb + dl) / np.where(ok, den, 1.0))
        integral += np.where(ok[None], h * lg, 0.0)
    src = -integral / _FOUR_PI
    dbl = -omega / _FOUR_PI
    if self_panels:
        idx = np.arange(points.shape[0])
        dbl[idx, idx] = 0.5
    far = r > far_ratio * diam[None]
    rs = np.where(far, r, 1.0)
    src = np.where(far, -area[None] / (_FOUR_PI * rs), src)
    dbl = np.where(far, -area[None] * z / (_FOUR_PI * rs**3), dbl)
    return src, dbl


def segment_velocity_numpy(
    ends: np.ndarray, gamma: np.ndarray, core: np.ndarray, points: np.ndarray
) -> np.ndarray:
    """NumPy Biot-Savart of vortex segments with a Vatistas n = 2 core (K&P Eq. 10.115)."""
    a, b = ends[:, 0], ends[:, 1]
    r0 = b - a
    r1 = points[:, None] - a[None]
    r2 = points[:, None] - b[None]
    l1 = np.linalg.norm(r1, axis=-1)
    l2 = np.linalg.norm(r2, axis=-1)
    cr = np.cross(r1, r2)
    csq = np.einsum("ijk,ijk->ij", cr, cr)
    l0sq = np.einsum("jk,jk->j", r0, r0)
    den = np.sqrt(csq**2 + (l0sq * core**2) ** 2)
    dot = np.einsum("jk,ijk->ij", r0, r1 / l1[..., None] - r2 / l2[..., None])
    f = gamma[None] / _FOUR_PI * dot / den
    return np.einsum("ij,ijk->ik", f, cr)
