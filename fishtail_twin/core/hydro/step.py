"""What one step of the panel solver takes and returns: :class:`StepInput`,
:class:`HydroResult`, and the backward difference :func:`backward_rate` it uses for
dmu/dt (and the coupling for the matching acceleration)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fishtail_twin.core.hydro.surface_loads import cross_rows
from fishtail_twin.core.hydro.wake import WakeState

__all__ = ["StepInput", "HydroResult", "backward_rate"]


@dataclass(frozen=True)
class StepInput:
    """Surface state at one instant.

    Attributes:
        t: time, s.
        vertices: (Nv, 3) mesh vertex positions, m (body frame).
        velocity: (Nv, 3) kinematic velocity of the vertices in the body frame, m/s.
        jacobian: optional (Nv, 3, ndof) d vertex / d q for the added-mass matrix, m/rad.
    """

    t: float
    vertices: np.ndarray
    velocity: np.ndarray
    jacobian: np.ndarray | None = None


def backward_rate(
    x: np.ndarray, t: float, history: Sequence[tuple[float, np.ndarray]]
) -> np.ndarray:
    """dx/dt at t by backward differences over the past values ``history``.

    ``history`` is [(t_{n-1}, x_{n-1}), (t_{n-2}, x_{n-2})] (newest first, up to two):
    none gives 0, one gives BDF1, two give BDF2 on a non-uniform grid (h1 = t - t_{n-1},
    h2 = t_{n-1} - t_{n-2}). The panel method's dmu/dt and the acceleration its
    added-mass reaction corresponds to (:class:`~.loads.HydroLoads`) both use it.
    """
    if not history:
        return np.zeros_like(x)
    t1, x1 = history[0]
    h1 = t - t1
    if len(history) == 1:
        return (x - x1) / h1
    t2, x2 = history[1]
    h2 = t1 - t2
    return (
        x * (2 * h1 + h2) / (h1 * (h1 + h2))
        - x1 * (h1 + h2) / (h1 * h2)
        + x2 * h1 / (h2 * (h1 + h2))
    )


@dataclass(frozen=True)
class HydroResult:
    """Solution of one step. Per-panel arrays cover thick and thin panels (mesh order).

    Attributes:
        t: time, s.
        sigma: source strengths, m/s (0 on thin panels).  mu: doublet strengths, m^2/s.
        centers, normals: (Np, 3), m and unit.  areas: (Np,), m^2.
        panel_velocity: (Np, 3) kinematic velocity of the panels, m/s.
        surface_velocity: (Np, 3) fluid velocity on thick panels (V_inf + grad phi),
            m/s; NaN on thin panels (a sheet has two sides).
        dmu_dt: dmu/dt following the panel, m^2/s^2.
        pressure: p - p_inf on thick panels; on thin ones the pressure jump p(-n) - p(+n)
            of the ring's whole load (its unsteady part plus half of each bounding
            segment's vortex force) along n, per area (for display), Pa.
        force: (Np, 3) fluid force on each panel, N (thin: the unsteady part only).
        seg_force, seg_center, seg_velocity: (S, 3) vortex force (N), midpoint (m) and
            velocity (m/s) of the lattice's bound segments.
        seg_panel: (S,) int64 one lattice ring each segment bounds (for attribution).
        added_mass: (ndof, ndof) kg*m^2 (or kg for translations), None without a Jacobian.
        panel_jacobian: (Np, 3, ndof) mean corner Jacobian of each panel, or None.
        seg_jacobian: (S, 3, ndof) midpoint Jacobian of each segment, or None.
        wake: the wake state after this step.
    """

    t: float
    sigma: np.ndarray
    mu: np.ndarray
    centers: np.ndarray
    normals: np.ndarray
    areas: np.ndarray
    panel_velocity: np.ndarray
    surface_velocity: np.ndarray
    dmu_dt: np.ndarray
    pressure: np.ndarray
    force: np.ndarray
    seg_force: np.ndarray
    seg_center: np.ndarray
    seg_velocity: np.ndarray
    seg_panel: np.ndarray
    added_mass: np.ndarray | None
    panel_jacobian: np.ndarray | None
    seg_jacobian: np.ndarray | None
    wake: WakeState

    def total_force(self) -> np.ndarray:
        """Sum of the panel and segment forces, N."""
        return self.force.sum(axis=0) + self.seg_force.sum(axis=0)

    def moment(self, about: np.ndarray) -> np.ndarray:
        """Moment of all forces about the point ``about`` (3,), N*m."""
        m = cross_rows(self.centers - about, self.force).sum(axis=0)
        return m + cross_rows(self.seg_center - about, self.seg_force).sum(axis=0)

    def power(self) -> float:
        """Rate of work of the surface on the water, -sum f . V_kin, W."""
        p = np.einsum("pk,pk->", self.force, self.panel_velocity)
        return -float(p + np.einsum("pk,pk->", self.seg_force, self.seg_velocity))
