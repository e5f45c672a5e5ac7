"""Loads on the panels from a solved step: pressure, vortex force, added mass.

Body frame, SI; V_inf the free stream seen by the body, V_kin the surface's own velocity
(deformation), V_rel = V_kin - V_inf its velocity through the undisturbed water.

* **Thick (closed-body) panels**: unsteady Bernoulli in the body frame (K&P Eq. 13.28 with
  the moving-frame term, §13.9):
  p_inf - p = rho [dphi/dt + |grad phi|^2 / 2 - V_rel . grad phi], with the outer
  perturbation potential phi = -mu (Dirichlet, zero inner potential), dphi/dt = -dmu/dt
  following the panel, and grad phi = -grad_s mu + sigma n (K&P Eq. 12.37, least squares
  over neighbouring panels). Panel force f = -(p - p_inf) n A.
* **Thin (lattice) panels**: the potential jump across a ring is phi(+n) - phi(-n) = -mu,
  so the unsteady part of the pressure jump gives f = -rho (dmu/dt) A n per ring, and the
  rest is the Kutta-Joukowski vortex force on every bound segment,
  f = rho (V - V_seg) x (Gamma l), with V the fluid velocity at the segment's midpoint
  (free stream, body, lattice and wake, the segment itself excluded), V_seg the
  segment's own velocity and Gamma l its circulation times its vector (K&P §13.12 for the
  unsteady lattice; Simpson, Palacios & Murua, AIAA J. 51 (2013) 1775, for this split,
  which also carries the leading-edge suction of a thin plate). A lattice trailing-edge
  segment carries no net circulation (Kutta) and no force.
* **Added mass** (joint coordinates q): a unit acceleration of q_j changes the Neumann
  right-hand side by n . J_j and the source strengths by n . J_j, so dmu/dt solves the
  same (Kutta-augmented) system; the pressure rate is rho dmu/dt on both kinds of panel and
  M_a[i, j] = rho sum_P (n . J_i)_P A_P dmu_P/dt (symmetrized: its skew part, from the
  Kutta columns, is small; see the tests).
"""

from __future__ import annotations

import numpy as np

from fishtail_twin.core.hydro import _kernels as K

__all__ = [
    "thick_pressure",
    "ring_unsteady_force",
    "vortex_force",
    "added_mass_matrix",
    "cross_rows",
]


def thick_pressure(
    pdata: np.ndarray,
    mu: np.ndarray,
    sigma: np.ndarray,
    dmu_dt: np.ndarray,
    v_rel: np.ndarray,
    neighbors: np.ndarray,
    rho: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Pressure p - p_inf (Pa) and grad phi (m/s) on thick panels (see the module docs).

    All arrays are over the thick panels: pdata (Nb, 8), mu/sigma/dmu_dt (Nb,), v_rel
    (Nb, 3), neighbors (Nb, 4) indices into the same set.
    """
    normals = pdata[:, 3:6]
    grad = np.empty((pdata.shape[0], 3))
    K.surface_gradient(pdata, mu, neighbors, grad)
    grad_phi = -grad + sigma[:, None] * normals
    bern = -dmu_dt + 0.5 * np.einsum("ij,ij->i", grad_phi, grad_phi)
    bern -= np.einsum("ij,ij->i", v_rel, grad_phi)
    return -rho * bern, grad_phi


def ring_unsteady_force(pdata: np.ndarray, dmu_dt: np.ndarray, rho: float) -> np.ndarray:
    """(Nf, 3) force -rho (dmu/dt) A n of lattice rings, N."""
    return -(rho * dmu_dt * pdata[:, 6])[:, None] * pdata[:, 3:6]


def vortex_force(
    gamma: np.ndarray,
    vectors: np.ndarray,
    fluid_velocity: np.ndarray,
    segment_velocity: np.ndarray,
    rho: float,
) -> np.ndarray:
    """(S, 3) Kutta-Joukowski force rho (V - V_seg) x (Gamma l) on bound segments, N.

    Args:
        gamma: (S,) circulation along each segment, m^2/s.
        vectors: (S, 3) segment vectors l (start -> end), m.
        fluid_velocity: (S, 3) fluid velocity at the midpoints (body frame), m/s.
        segment_velocity: (S, 3) the segments' own velocity, m/s.
        rho: density, kg/m^3.
    """
    return rho * cross_rows(fluid_velocity - segment_velocity, gamma[:, None] * vectors)


def cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b of (M, 3) arrays (or one (3,) with (M, 3)): ``np.cross``'s products
    and differences, without its axis handling (a third of its cost at these sizes)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a1 * b2 - a2 * b1
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out


def added_mass_matrix(
    n_dot_j: np.ndarray, areas: np.ndarray, dmu_per_qdd: np.ndarray, rho: float
) -> np.ndarray:
    """Symmetrized M_a (ndof, ndof) from (Np, ndof) n . J_j, areas (Np,) and the (Np, ndof)
    dmu/dt per unit joint acceleration (see the module docs), kg m^2 per unit q."""
    m_a = rho * (n_dot_j * areas[:, None]).T @ dmu_per_qdd
    return 0.5 * (m_a + m_a.T)
