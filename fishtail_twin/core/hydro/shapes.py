"""Closed test bodies for the panel method: sphere, prolate spheroid, rectangular wings.

Lofts of closed rings (:func:`.geometry._loft`), outward-oriented and watertight; the
wings shed a wake from their sharp trailing edge. Frames: bodies centred at the origin;
wings with the leading edge on x = 0, the trailing edge at x = -chord, thickness along y
("upper" = +y) and span along z.
"""

from __future__ import annotations

import numpy as np

from fishtail_twin.core.hydro.geometry import Mesh, _check_counts, _ellipse_rings, _finish, _loft

__all__ = ["sphere", "prolate_spheroid", "naca4_thickness", "rectangular_wing", "thin_plate"]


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
