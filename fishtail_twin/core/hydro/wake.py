"""The shed doublet wake: its state, geometry, vortex segments, cores and the shedding rule.

Row r of the wake (0 = newest) is a strip of doublet panels (vortex rings) between wake
lines r and r + 1; line 0 is the trailing edge. The Kutta condition sets row 0's strength
(K&P §12.5, §13.8: mu_upper - mu_lower of a thick trailing edge, the ring's mu on a
lattice), the older rows keep the strengths they were shed with (Kelvin: no circulation is
created in the wake).

**Where the lines go** (:func:`shed_line`). Line j >= 1 carries the vorticity shed during
one step. Replacing the continuous near wake by such lines makes an error in the bound
circulation whose two leading terms come from the two parts of the wake's influence on
the Kutta condition: a kernel that behaves like 1/sqrt(distance) near the trailing edge
gives an error ~ sqrt(U dt) unless the lines' ages satisfy a Hurwitz-zeta condition, and
the smooth remainder of the kernel gives an error ~ U dt unless every line sits at the
middle of the interval it represents. Both vanish when the newest line is at the age
f' dt and every older line at the midpoint age (j - 1/2) dt, with
f'^(-1/2) = -zeta(1/2, 3/2), f' = ``SHED_FRACTION`` = 0.245290 (derivation and the
measurements: docs/shed_vortex_placement.md; with all lines at (j - 1 + f) dt, f = 0.3027
would cancel only the first term). So a new line is placed at f' dt and, one step later,
moved on to its midpoint age on top of its convection.

The newest line sits where the fluid that left the trailing edge f' dt ago is, relative to
the edge: TE(t) + f' dt w (:func:`trailing_edge_slip`), w the velocity of that fluid
relative to the edge. At a thick (wedge) trailing edge, w = V_inf - V_TE, the edge's
motion relative to the undisturbed fluid. At a lattice's zero-thickness edge the wake
leaves tangentially (the Kutta condition): w has the speed |V_inf - V_TE| along the
sheet's chordwise direction. In a towed flow this is the same as V_inf - V_TE to second
order in the edge's lateral speed; in still water the edge of a beating fin moves nearly
broadside, and V_inf - V_TE would lay the newest row across the fin's plane. The local
fluid velocity at the edge is not used: it is near stagnation at a wedge, and at a sheet's
edge it feeds the newest row's own influence back into its placement (measured: an
oscillation from step to step that grew with the lattice's resolution).

**Free wake.** Older lines move with the fluid velocity of the previous solution (free
stream + body + wake), every ring with a Vatistas core growing as
r_c^2 = r_0^2 + 4 alpha_L (nu + a_1 |Gamma|) age (Nguyen, Kim, Han & Han, "Extended
Unsteady Vortex-Lattice Method for Insect Flapping Wings", J. Aircraft 53 (2016) 1709).
Rows older than ``wake_max_rows`` are dropped; with ``wake_fade_rows`` = F > 0 the
influence of the oldest F rows ramps down linearly first (:func:`fade_weights`), so that a
row does not vanish in one step: in still water the oldest kept rows are still next to the
fin, and an abrupt drop is a step in the Dirichlet right-hand side, i.e. an impulse in
dmu/dt (docs/mesh_convergence_notes.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "SHED_FRACTION",
    "WakeState",
    "wake_corners",
    "wake_segments",
    "fade_weights",
    "core_radii",
    "shed_line",
    "trailing_edge_slip",
]

#: age of the newest wake line in steps, f' = zeta(1/2, 3/2)^-2: with the older lines at
#: their midpoint ages it cancels the sqrt(dt) and the dt terms of the near-wake error
#: (docs/shed_vortex_placement.md)
SHED_FRACTION = 0.245290


@dataclass(frozen=True)
class WakeState:
    """The wake after a step (row 0 is the newest, attached to the trailing edge).

    Attributes:
        t: time of the step, s.
        lines: (R + 1, Nte + 1, 3) wake lines, m; lines[0] is the trailing edge.
        mu: (R, Nte) row strengths, m^2/s (row r spans lines r and r + 1).
        age: (R,) time since each row was shed, s.
        line_velocity: (R + 1, Nte + 1, 3) convection velocity of the lines, m/s (the
            free stream on line 0, the trailing edge, which the next step places anew,
            and on a line that the next step drops: the solver does not compute those).
        mu_body: (Np,) body doublet strengths of the step (for dmu/dt).
        mu_body_prev: (Np,) those of the step before, or None (first steps).
        t_prev: time of that step, s (nan if none).
        v_ref: largest surface speed through the water so far, m/s (divergence guard).
    """

    t: float
    lines: np.ndarray
    mu: np.ndarray
    age: np.ndarray
    line_velocity: np.ndarray
    mu_body: np.ndarray
    mu_body_prev: np.ndarray | None = None
    t_prev: float = float("nan")
    v_ref: float = 0.0

    @property
    def n_rows(self) -> int:
        """Number of wake rows."""
        return int(self.mu.shape[0])


def wake_corners(lines: np.ndarray) -> np.ndarray:
    """(R * Nte, 4, 3) wake panel corners from (R + 1, Nte + 1, 3) lines.

    Wake panel (r, k) = (L[r, k+1], L[r, k], L[r+1, k], L[r+1, k+1]): it continues the
    upper trailing-edge panel, so its normal points to the upper side and its ring runs
    the trailing edge opposite to that panel (Kutta: the shared edge carries no net
    circulation).
    """
    a = lines[:-1, 1:]
    b = lines[:-1, :-1]
    c = lines[1:, :-1]
    d = lines[1:, 1:]
    return np.ascontiguousarray(np.stack([a, b, c, d], axis=2).reshape(-1, 4, 3))


def wake_segments(
    lines: np.ndarray, mu: np.ndarray, core: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The wake rings of :func:`wake_corners` as unique vortex segments.

    A ring (r, k) of strength mu circulates +mu along its corner order, so the spanwise
    segment of line r (k -> k+1) carries mu[r-1, k] - mu[r, k] and the streamwise segment
    of column k (line r -> r+1) carries mu[r, k] - mu[r, k-1] (missing rings count 0).
    Each segment's core is the mean of its rings' cores.

    Returns:
        ends (S, 2, 3), gamma (S,), core (S,).
    """
    r_rows, n_te = mu.shape
    pad = np.zeros((r_rows + 2, n_te + 2))
    pad[1:-1, 1:-1] = mu
    cpad = np.zeros_like(pad)
    cpad[1:-1, 1:-1] = core
    npad = np.zeros_like(pad)
    npad[1:-1, 1:-1] = 1.0
    n_span, n_str = (r_rows + 1) * n_te, r_rows * (n_te + 1)
    ends = np.empty((n_span + n_str, 2, 3))
    gamma = np.empty(n_span + n_str)
    cores = np.empty(n_span + n_str)
    # spanwise: lines 0..R, strips 0..Nte-1
    ends[:n_span, 0] = lines[:, :-1].reshape(-1, 3)
    ends[:n_span, 1] = lines[:, 1:].reshape(-1, 3)
    gamma[:n_span] = (pad[0:-1, 1:-1] - pad[1:, 1:-1]).ravel()
    c_span = (cpad[0:-1, 1:-1] + cpad[1:, 1:-1]) / np.maximum(npad[0:-1, 1:-1] + npad[1:, 1:-1], 1)
    cores[:n_span] = c_span.ravel()
    # streamwise: rows 0..R-1, columns 0..Nte
    ends[n_span:, 0] = lines[:-1, :].reshape(-1, 3)
    ends[n_span:, 1] = lines[1:, :].reshape(-1, 3)
    gamma[n_span:] = (pad[1:-1, 1:] - pad[1:-1, :-1]).ravel()
    c_str = (cpad[1:-1, 1:] + cpad[1:-1, :-1]) / np.maximum(npad[1:-1, 1:] + npad[1:-1, :-1], 1)
    cores[n_span:] = c_str.ravel()
    return ends, gamma, cores


def fade_weights(n_rows: int, max_rows: int, fade_rows: int) -> np.ndarray:
    """(n_rows,) weight of wake rows 0 (newest) .. n_rows - 1 in their influence:
    min(1, (R - r) / (F + 1)), R = ``max_rows``, F = ``fade_rows`` (1 when F = 0)."""
    if fade_rows == 0:
        return np.ones(n_rows)
    r = np.arange(n_rows)
    return np.clip((max_rows - r) / (fade_rows + 1.0), 0.0, 1.0)


def core_radii(
    mu: np.ndarray, age: np.ndarray, r0: float, alpha: float, a1: float, nu: float
) -> np.ndarray:
    """(R, Nte) Vatistas core radius of each wake ring, m: r0^2 + 4 alpha (nu + a1 |mu|) age
    (Nguyen, Kim, Han & Han 2016; mu = the ring's circulation, m^2/s; age in s)."""
    growth = 4.0 * alpha * (nu + a1 * np.abs(mu)) * age[:, None]
    return np.sqrt(r0**2 + growth)


def shed_line(
    te_now: np.ndarray, slip: np.ndarray, dt: float, fraction: float = SHED_FRACTION
) -> np.ndarray:
    """(Nte + 1, 3) position of the newest wake line: TE(t) + f dt w (module docstring).

    Args:
        te_now: (Nte + 1, 3) trailing-edge points now, m.
        slip: (Nte + 1, 3) velocity w of the fluid leaving the trailing edge relative to
            it, m/s (V_inf - V_TE for a prescribed wake).
        dt: step, s.
        fraction: f, the line's age as a fraction of the step.
    """
    return te_now + fraction * dt * slip


def trailing_edge_slip(
    mesh, vertices: np.ndarray, velocity: np.ndarray, free_stream: np.ndarray
) -> np.ndarray:
    """(Nte + 1, 3) velocity w of the newest wake line relative to the trailing edge, m/s.

    A thick trailing edge: w = V_inf - V_TE, its motion relative to the undisturbed fluid.
    A lattice: the same speed |V_inf - V_TE|, along the sheet's own chordwise direction at
    the edge (the last rings' streamwise edges, pointing aft), so that the wake leaves the
    zero-thickness edge tangentially (the Kutta condition). See the module docstring.
    """
    te = mesh.te_vertices
    w = free_stream - velocity[te]
    if (mesh.te_lower >= 0).any():
        return w
    ring = mesh.panels[mesh.te_upper]  # corners: 0 -> 1 and 3 -> 2 run toward the edge
    d = np.zeros((te.size, 3))
    d[:-1] += vertices[ring[:, 1]] - vertices[ring[:, 0]]
    d[1:] += vertices[ring[:, 2]] - vertices[ring[:, 3]]
    d /= np.linalg.norm(d, axis=1)[:, None]
    return np.linalg.norm(w, axis=1)[:, None] * d
