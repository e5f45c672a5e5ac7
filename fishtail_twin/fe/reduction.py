"""Reduction of a deformed FE tail to the chain's joint angles (one rule for both tables).

Rule: the best-fit N-bar polyline of the deformed neutral-layer midline. The midline is
the material line y = 0, z = 0 (the neutral layer at mid-height), x in [-L, 0]. The
polyline has the chain's bars (lengths L_i, joint 1 fixed at the clamped root, the
origin) and absolute angles phi_i (:mod:`fishtail_twin.core.kinematics`: bar i points
along -(cos phi_i, sin phi_i) from joint i). Material point s (arc length from the root in
the reference state) of bar i sits at r_i + (s - S_i) d(phi_i) on the polyline and at
m(s) = X(s) + u(X(s)) on the deformed midline (its x-y components). The angles minimise

    sum over Gauss points s_k of each bar: w_k |m(s_k) - r(s_k; phi)|^2

(Gauss-Newton from the chord angles of the deformed joint points; the problem is nearly
linear and converges in a few iterations). Joint angles q_i = phi_i - phi_(i-1), positive
counter-clockwise about +z, so a tail bent toward -y has q > 0. The fit weights every bar's
material equally and is the same for the tip-force and the pressure tables.
"""

from __future__ import annotations

import numpy as np

__all__ = ["midline_stations", "fit_joint_angles", "chord_angles"]


def midline_stations(lengths, per_bar: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gauss-Legendre stations along the bars.

    Returns:
        (s, weight, bar): arc length from the root (K,), m; quadrature weight (K,), m; bar
        index of each station (K,).
    """
    g, gw = np.polynomial.legendre.leggauss(per_bar)
    lengths = np.asarray(lengths, dtype=float)
    starts = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
    s = (starts[:, None] + 0.5 * lengths[:, None] * (g[None, :] + 1.0)).ravel()
    w = (0.5 * lengths[:, None] * gw[None, :]).ravel()
    bar = np.repeat(np.arange(lengths.size), per_bar)
    return s, w, bar


def _direction(phi: np.ndarray) -> np.ndarray:
    return -np.stack([np.cos(phi), np.sin(phi)], axis=-1)


def chord_angles(joint_xy: np.ndarray) -> np.ndarray:
    """Absolute bar angles phi_i from deformed joint points (N + 1, 2), root first, rad."""
    d = np.diff(np.asarray(joint_xy, dtype=float), axis=0)
    return np.arctan2(-d[:, 1], -d[:, 0])


def fit_joint_angles(
    lengths,
    s: np.ndarray,
    weight: np.ndarray,
    bar: np.ndarray,
    midline_xy: np.ndarray,
    phi0: np.ndarray | None = None,
    iterations: int = 20,
) -> np.ndarray:
    """Joint angles q (N,), rad, of the polyline that best fits ``midline_xy`` (K, 2), m.

    Args:
        lengths: bar lengths L_i, (N,), m.
        s, weight, bar: the stations (:func:`midline_stations`).
        midline_xy: deformed x-y position of each station, (K, 2), m.
        phi0: starting absolute angles (default: zero).
    """
    lengths = np.asarray(lengths, dtype=float)
    n = lengths.size
    starts = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
    arm = s - starts[bar]
    sw = np.sqrt(weight)
    phi = np.zeros(n) if phi0 is None else np.asarray(phi0, dtype=float).copy()
    for _ in range(iterations):
        d = _direction(phi)  # (N, 2)
        joints = np.concatenate([np.zeros((1, 2)), np.cumsum(lengths[:, None] * d, axis=0)])
        r = joints[bar] + arm[:, None] * d[bar]
        res = (r - midline_xy) * sw[:, None]
        # d r / d phi_j: L_j d'(phi_j) for bars before the station's, arm d'(phi_i) on its own
        dd = np.stack([np.sin(phi), -np.cos(phi)], axis=-1)  # d d / d phi
        jac = np.zeros((s.size, 2, n))
        for j in range(n):
            before = bar > j
            jac[before, :, j] = lengths[j] * dd[j]
            own = bar == j
            jac[own, :, j] = arm[own, None] * dd[j]
        jac *= sw[:, None, None]
        step, *_ = np.linalg.lstsq(jac.reshape(-1, n), -res.ravel(), rcond=None)
        phi += step
        if np.max(np.abs(step)) < 1e-13:
            break
    return np.diff(np.concatenate([[0.0], phi]))
