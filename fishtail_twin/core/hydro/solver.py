"""Unsteady source-doublet panel solver: :class:`PanelSolver`, one step at a time.

Problem -> Solver -> Result: a :class:`StepInput` (surface pose and kinematic velocity at
time t) and the previous :class:`WakeState` go in, a :class:`HydroResult` (strengths,
pressures, panel forces, optional added-mass matrix and the new wake state) comes out. The
solver holds only the mesh topology and constants; all time-varying state is returned.

Formulation (Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed., 2001):

* Frame: the body frame (fish body frame in the twin). The free stream seen by the body is
  V_inf (the towed fish: V_inf = (-U, 0, 0)); surface points move with V_kin (deformation).
  Perturbation potential phi, total fluid velocity V_inf + grad phi.
* Neumann sources (K&P §12.5, §13.8): sigma_j = n_j . (V_kin,j - V_inf).
* Dirichlet doublets (K&P Eq. 12.23 with internal perturbation potential 0): at every
  collocation point (panel centroid, approached from inside)
  sum_j D_ij mu_j + sum_j S_ij sigma_j + sum_w D_iw mu_w = 0.
* Kutta condition (K&P §13.8, Eq. 13.36 in the steady form 12.25): the newest wake row has
  mu_w = mu_upper - mu_lower at each trailing-edge edge, put into the matrix implicitly
  (its influence is added to the upper and subtracted from the lower panel's column).
* Time stepping (K&P §13.9-13.12): at each step the wake lines convect with the velocity of
  the previous solution (free wake: free stream + body sources + body doublets + wake
  rings, every ring with a Vatistas core growing as r_c^2 = r_0^2 + 4 alpha_L (nu + a_1
  |Gamma|) age, Nguyen, Kim, Han & Han, J. Aircraft 2016; prescribed wake: the free stream
  only), the trailing edge at its new position starts a new row, and rows older than
  ``wake_max_rows`` are dropped. With ``wake_fade_rows`` = F > 0 the influence (potential at
  the body and induced velocity) of the oldest F rows is weighted by (R - r) / (F + 1)
  (row r, R = ``wake_max_rows``), so a row fades out linearly before it is dropped instead of
  vanishing in one step: in still water the oldest kept rows are still next to the fin, and
  an abrupt drop is a step in the Dirichlet right-hand side, i.e. an impulse in dmu/dt and
  in the pressure (measured: thrust spikes from the first truncation on, 17 mN vs 3 mN; see
  docs/mesh_convergence_notes.md). The stored ``mu`` stays the shed strength.
* Surface velocity: the outer perturbation potential is -mu, so grad phi = -grad_s mu +
  sigma n (K&P Eq. 12.37 in least-squares form over neighbouring panels).
* Pressure: unsteady Bernoulli in the body frame (K&P Eq. 13.28; REFERENCE §3)
  p_inf - p = rho [dphi/dt + |grad phi|^2 / 2 - V_rel . grad phi], V_rel = V_kin - V_inf
  (the surface's velocity through the undisturbed water), dphi/dt = -dmu/dt following the
  panel (second-order backward difference BDF2 on the last three steps, first order on the
  second step, 0 on the first step). Panel force f = -(p - p_inf) n A.
* Added mass (joint coordinates q): a unit acceleration of q_j changes the source rates by
  n . J_j, so dmu/dt = -A^-1 S (n . J_j) with the same (Kutta-augmented) matrix A, the
  pressure rate is rho dmu/dt and M_a[i, j] = rho sum_P (n . J_i)_P A_P dmu_P/dt. The
  matrix is returned symmetrized (its skew part, from the Kutta columns, is < 1e-2 of it
  on the fish; see the tests).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.linalg import lu_factor, lu_solve
from threadpoolctl import ThreadpoolController

from fishtail_twin.core.hydro import _kernels as K
from fishtail_twin.core.hydro.geometry import Mesh, _edges, check_vertices
from fishtail_twin.errors import HydroError

#: BLAS runs single-threaded for our small dense solves (N ~ 300-1000): measured here,
#: OpenBLAS's 2 threads on a loaded 2-core machine took 1-350 ms for one N = 300 LU
#: factorization, 1 thread 0.9-26 ms.
_BLAS = ThreadpoolController()

__all__ = [
    "StepInput",
    "WakeState",
    "HydroResult",
    "PanelSolver",
    "wake_corners",
    "wake_segments",
]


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
class WakeState:
    """The wake after a step (row 0 is the newest, attached to the trailing edge).

    Attributes:
        t: time of the step, s.
        lines: (R + 1, Nte + 1, 3) wake lines, m; lines[0] is the trailing edge.
        mu: (R, Nte) row strengths, m^2/s (row r spans lines r and r + 1).
        age: (R,) time since each row was shed, s.
        line_velocity: (R + 1, Nte + 1, 3) convection velocity of the lines, m/s.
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


@dataclass(frozen=True)
class HydroResult:
    """Solution of one step (arrays per body panel unless stated).

    Attributes:
        t: time, s.
        sigma: source strengths, m/s.  mu: doublet strengths, m^2/s.
        centers, normals: (Np, 3), m and unit.  areas: (Np,), m^2.
        panel_velocity: (Np, 3) kinematic velocity of the panels, m/s.
        surface_velocity: (Np, 3) fluid velocity on the surface, body frame
            (V_inf + grad phi), m/s.
        dmu_dt: dmu/dt following the panel, m^2/s^2.
        pressure: p - p_inf, Pa.
        force: (Np, 3) fluid force on each panel, N.
        added_mass: (ndof, ndof) kg*m^2 (or kg for translations), None without a Jacobian.
        panel_jacobian: (Np, 3, ndof) mean corner Jacobian of each panel, or None.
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
    added_mass: np.ndarray | None
    panel_jacobian: np.ndarray | None
    wake: WakeState

    def total_force(self) -> np.ndarray:
        """Sum of the panel forces, N."""
        return self.force.sum(axis=0)

    def moment(self, about: np.ndarray) -> np.ndarray:
        """Moment of the panel forces about the point ``about`` (3,), N*m."""
        return np.cross(self.centers - about, self.force).sum(axis=0)


def wake_corners(lines: np.ndarray) -> np.ndarray:
    """(R * Nte, 4, 3) wake panel corners from (R + 1, Nte + 1, 3) lines.

    Wake panel (r, k) = (L[r, k+1], L[r, k], L[r+1, k], L[r+1, k+1]): it continues the
    upper trailing-edge panel, so its normal points to the upper side and the potential
    jump across it is that between the upper and lower surfaces (Kutta, K&P §12.5).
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
    # spanwise: lines 0..R, strips 0..Nte-1
    g_span = pad[0:-1, 1:-1] - pad[1:, 1:-1]
    c_span = (cpad[0:-1, 1:-1] + cpad[1:, 1:-1]) / np.maximum(npad[0:-1, 1:-1] + npad[1:, 1:-1], 1)
    e_span = np.stack([lines[:, :-1], lines[:, 1:]], axis=2).reshape(-1, 2, 3)
    # streamwise: rows 0..R-1, columns 0..Nte
    g_str = pad[1:-1, 1:] - pad[1:-1, :-1]
    c_str = (cpad[1:-1, 1:] + cpad[1:-1, :-1]) / np.maximum(npad[1:-1, 1:] + npad[1:-1, :-1], 1)
    e_str = np.stack([lines[:-1, :], lines[1:, :]], axis=2).reshape(-1, 2, 3)
    ends = np.ascontiguousarray(np.concatenate([e_span, e_str]))
    gamma = np.concatenate([g_span.ravel(), g_str.ravel()])
    cores = np.concatenate([c_span.ravel(), c_str.ravel()])
    return ends, gamma, cores


class PanelSolver:
    """Unsteady source-doublet panel method on a fixed mesh topology.

    Args:
        mesh: the closed body (its vertices are only a template; poses come per step).
        rho: water density, kg/m^3.
        free_stream: V_inf in the body frame, (3,), m/s.
        far_field_ratio: point-singularity approximations beyond this x panel diameter.
        free_wake: convect the wake with the local velocity (else with V_inf only).
        wake_max_rows: rows kept; older rows are dropped.
        core_radius: initial Vatistas core radius r_0 of a shed row, m.
        core_alpha, core_a1, nu: alpha_L, a_1 and the kinematic viscosity (m^2/s) of the
            core-growth law.
        shed_fraction: fraction of a step that the line leaving the trailing edge is convected
            in its first step (1 = the classic scheme; 0.5 puts each shed vortex at the
            middle of the interval of shedding it represents).
        wake_fade_rows: oldest rows whose influence ramps linearly to 0 before they are
            dropped (0: dropped abruptly; must be < ``wake_max_rows``).
        smoothing: half-thickness (m) over which the potential jump of an old wake panel
            is smoothed at the body's collocation points (:func:`._kernels.doublet_potential`;
            0 = exact, the default).
        rigid_groups: (Np,) int64 rigid group of each panel (-1: deforms). The caller
            promises that panels of one group >= 0 only ever move rigidly together, so their
            mutual influence-matrix blocks are computed once and kept (REFERENCE §6).
    """

    def __init__(
        self,
        mesh: Mesh,
        *,
        rho: float,
        free_stream: np.ndarray | tuple[float, float, float] = (0.0, 0.0, 0.0),
        far_field_ratio: float = 5.0,
        free_wake: bool = True,
        wake_max_rows: int = 60,
        core_radius: float = 1e-3,
        core_alpha: float = 1.25643,
        core_a1: float = 1e-4,
        nu: float = 1e-6,
        rigid_groups: np.ndarray | None = None,
        shed_fraction: float = 0.5,
        smoothing: float = 0.0,
        wake_fade_rows: int = 0,
    ) -> None:
        self.mesh = mesh
        self.rho = float(rho)
        self.free_stream = np.asarray(free_stream, dtype=float).reshape(3)
        self.far_field_ratio = float(far_field_ratio)
        self.free_wake = bool(free_wake)
        self.wake_max_rows = int(wake_max_rows)
        self.wake_fade_rows = int(wake_fade_rows)
        if not 0 <= self.wake_fade_rows < self.wake_max_rows:
            raise HydroError(
                f"wake_fade_rows must be in [0, wake_max_rows = {self.wake_max_rows}), "
                f"got {self.wake_fade_rows}"
            )
        self.core_radius = float(core_radius)
        self.core_alpha = float(core_alpha)
        self.core_a1 = float(core_a1)
        self.nu = float(nu)
        self.shed_fraction = float(shed_fraction)
        self.smoothing = float(smoothing)
        n = mesh.n_panels
        self._src = np.empty((n, n))
        self._dbl = np.empty((n, n))
        self.rigid_groups = (
            np.full(n, -1, dtype=np.int64)
            if rigid_groups is None
            else np.ascontiguousarray(rigid_groups, dtype=np.int64)
        )
        self._filled = False
        # body doublets as unique vortex segments: edge (p, e) = corners[p, e] -> e + 1,
        # circulation mu_p - mu_q (q: the panel on the other side, which runs it backward)
        edges = [uses for uses in _edges(mesh.panels).values() if len(uses) == 2]
        self._edge_p = np.array([u[0][0] for u in edges], dtype=np.int64)
        self._edge_q = np.array([u[1][0] for u in edges], dtype=np.int64)
        pv = mesh.panels
        self._edge_e = np.array(
            [
                next(e for e in range(4) if pv[p, e] == a and pv[p, (e + 1) % 4] == b)
                for (p, a, b), _ in edges
            ],
            dtype=np.int64,
        )

    # ------------------------------------------------------------------ pieces
    def _geometry(self, vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        corners = self.mesh.corners(vertices)
        pdata = np.empty((corners.shape[0], 8))
        K.panel_data(corners, pdata)
        bad = pdata[:, 6] <= 0.0
        if bad.any():
            raise HydroError(f"panel {int(np.argmax(bad))} has zero area in this pose")
        return corners, pdata

    def fade_weights(self, n_rows: int) -> np.ndarray:
        """(n_rows,) weight of wake rows 0 (newest) .. n_rows - 1 in their influence:
        min(1, (R - r) / (F + 1)), R = ``wake_max_rows``, F = ``wake_fade_rows``."""
        if self.wake_fade_rows == 0:
            return np.ones(n_rows)
        r = np.arange(n_rows)
        return np.clip((self.wake_max_rows - r) / (self.wake_fade_rows + 1.0), 0.0, 1.0)

    def core_radii(self, mu: np.ndarray, age: np.ndarray) -> np.ndarray:
        """(R, Nte) core radius of each wake ring, m (REFERENCE §3 growth law)."""
        growth = 4.0 * self.core_alpha * (self.nu + self.core_a1 * np.abs(mu)) * age[:, None]
        return np.sqrt(self.core_radius**2 + growth)

    def velocity(
        self,
        points: np.ndarray,
        corners: np.ndarray,
        pdata: np.ndarray,
        sigma: np.ndarray,
        mu: np.ndarray,
        wake: WakeState | None,
        wake_lines: np.ndarray | None = None,
    ) -> np.ndarray:
        """Fluid velocity V_inf + grad phi at points (M, 3) off the body, m/s.

        Body sources and doublets use the initial core radius (points on the trailing edge
        are then finite); wake segments use their grown cores. Body doublets enter as
        their unique edge segments (a doublet panel is a vortex ring, K&P §10.4.3), joined
        with the wake's segments in one Biot-Savart sum: at the trailing edge the body's
        edge (mu_u - mu_l) and the first wake line (-mu_w) then cancel exactly (Kutta).
        """
        pts = np.ascontiguousarray(points, dtype=float)
        out = np.empty_like(pts)
        tmp = np.empty_like(pts)
        K.source_velocity(corners, pdata, sigma, self.core_radius, pts, self.far_field_ratio, out)
        e, p = self._edge_e, self._edge_p
        ends = np.stack([corners[p, e], corners[p, (e + 1) % 4]], axis=1)
        gamma = mu[p] - mu[self._edge_q]
        cores = np.full(gamma.shape[0], self.core_radius)
        if wake is not None and wake.n_rows:
            lines = wake.lines if wake_lines is None else wake_lines
            mu_eff = wake.mu * self.fade_weights(wake.n_rows)[:, None]
            w_ends, w_gamma, w_cores = wake_segments(
                lines, mu_eff, self.core_radii(wake.mu, wake.age)
            )
            ends = np.concatenate([ends, w_ends])
            gamma = np.concatenate([gamma, w_gamma])
            cores = np.concatenate([cores, w_cores])
        K.segment_velocity(np.ascontiguousarray(ends), gamma, cores, pts, self.far_field_ratio, tmp)
        out += tmp + self.free_stream
        return out

    def _keep_outside(self, lines: np.ndarray, corners: np.ndarray, pdata: np.ndarray):
        """Push wake points that the convection step carried into the body back out.

        A point is inside when the unit doublet layer on the closed body has potential -1
        there (Gauss; the solid angles sum to 4 pi). Such a point is moved along the normal
        of the nearest panel to ``core_radius`` outside that panel's plane. Euler steps
        with a desingularized body velocity otherwise let the free wake of a tail beating
        in still water cross the thin fin, after which the Dirichlet problem sees wake
        sheets cut through its collocation points and the solution blows up.
        """
        pts = np.ascontiguousarray(lines.reshape(-1, 3))
        # only points within a panel diameter of some centroid can be inside
        nearest = np.empty(pts.shape[0], dtype=np.int64)
        K.nearest_panel(pdata, pts, nearest)
        near = nearest >= 0
        if not near.any():
            return lines
        cand = np.ascontiguousarray(pts[near])
        phi = np.empty(cand.shape[0])
        ones = np.ones(pdata.shape[0])
        K.doublet_potential(corners, pdata, ones, np.zeros_like(ones), cand, 1e30, phi)
        inside = np.zeros(pts.shape[0], dtype=bool)
        inside[np.flatnonzero(near)[phi < -0.5]] = True
        if not inside.any():
            return lines
        p_in = pts[inside]
        j = nearest[inside]
        c, n = pdata[j, 0:3], pdata[j, 3:6]
        depth = np.einsum("ij,ij->i", p_in - c, n)
        pts = pts.copy()
        pts[inside] = p_in + (self.core_radius - depth)[:, None] * n
        return pts.reshape(lines.shape)

    # ------------------------------------------------------------------ the step
    def solve(self, inp: StepInput, previous: WakeState | None = None) -> HydroResult:
        """Advance from ``previous`` (None: impulsive start, no wake) to ``inp.t``.

        Raises:
            HydroError: non-finite input, a zero-area panel, a non-increasing time, or
                non-finite strengths.
        """
        mesh = self.mesh
        check_vertices(inp.vertices, "vertex positions")
        check_vertices(inp.velocity, "vertex velocities")
        if not math.isfinite(inp.t):
            raise HydroError(f"time is not finite: {inp.t!r}")
        corners, pdata = self._geometry(inp.vertices)
        centers = pdata[:, 0:3]
        normals = pdata[:, 3:6]
        areas = pdata[:, 6]
        vpanel = inp.velocity[mesh.panels].mean(axis=1)
        sigma = np.einsum("ij,ij->i", normals, vpanel - self.free_stream)
        n_te = mesh.n_te
        has_wake = n_te > 0

        # --- wake geometry: convect the old lines, attach the new TE line
        dt = None
        if previous is not None:
            dt = inp.t - previous.t
            if not dt > 0:
                raise HydroError(f"time must increase: t = {inp.t} after {previous.t}")
        if has_wake:
            te_line = inp.vertices[mesh.te_vertices][None]
            if previous is None:
                lines = np.concatenate([te_line, te_line])  # zero-length first row
                mu_old = np.zeros((0, n_te))
                age_old = np.zeros(0)
            else:
                moved = previous.lines + previous.line_velocity * dt
                # the line leaving the TE moves only shed_fraction of a step, so that the
                # vortex it carries (the vorticity shed during the step) sits inside the
                # interval it represents rather than at its far end (K&P §13.12)
                moved[0] -= (1.0 - self.shed_fraction) * previous.line_velocity[0] * dt
                if self.free_wake:
                    moved = self._keep_outside(moved, corners, pdata)
                lines = np.concatenate([te_line, moved])[: self.wake_max_rows + 1]
                keep = lines.shape[0] - 2  # old rows kept behind the new one
                mu_old = previous.mu[:keep]
                age_old = previous.age[:keep] + dt
        # --- influence matrices
        S, D = self._src, self._dbl
        groups = self.rigid_groups if self._filled else np.full(self.mesh.n_panels, -1)
        K.influence_matrices(corners, pdata, centers, True, self.far_field_ratio, groups, S, D)
        self._filled = True
        A = D.copy()
        rhs = -(S @ sigma)
        if has_wake:
            wc = wake_corners(lines)
            wpd = np.empty((wc.shape[0], 8))
            K.panel_data(wc, wpd)
            d_new = np.empty((centers.shape[0], n_te))
            K.doublet_matrix(wc[:n_te], wpd[:n_te], centers, self.far_field_ratio, d_new)
            A[:, mesh.te_upper] += d_new
            A[:, mesh.te_lower] -= d_new
            if mu_old.shape[0]:
                phi_w = np.empty(centers.shape[0])
                cores = np.full(mu_old.size, self.smoothing)
                # the old rows are rows 1 .. keep of the new wake (row 0: the Kutta row)
                weight = self.fade_weights(mu_old.shape[0] + 1)[1:, None]
                K.doublet_potential(
                    wc[n_te:],
                    wpd[n_te:],
                    np.ascontiguousarray((mu_old * weight).ravel()),
                    cores,
                    centers,
                    self.far_field_ratio,
                    phi_w,
                )
                rhs -= phi_w
        with _BLAS.limit(limits=1, user_api="blas"):
            lu = lu_factor(A, check_finite=False)
            mu = lu_solve(lu, rhs, check_finite=False)
        if not np.isfinite(mu).all():
            bad = int(np.argmax(~np.isfinite(mu)))
            raise HydroError(f"non-finite doublet strengths at t = {inp.t} (panel {bad})")
        # a diverged (finite but absurd) solution: |mu| scales as V L, with V the largest
        # surface speed through the water so far; allow 5x that (typical: |mu| < 0.1 V L)
        size = float(np.ptp(inp.vertices, axis=0).max())
        v_ref = float(np.linalg.norm(vpanel - self.free_stream, axis=1).max())
        if previous is not None:
            v_ref = max(v_ref, previous.v_ref)
        bound = 5.0 * v_ref * size + 1e-12
        if float(np.abs(mu).max()) > bound:
            raise HydroError(
                f"doublet strengths diverged at t = {inp.t}: max |mu| = "
                f"{float(np.abs(mu).max()):.3g} m^2/s > 5 V L = {bound:.3g} m^2/s"
            )

        # --- surface velocity and pressure
        grad = np.empty_like(centers)
        K.surface_gradient(pdata, mu, mesh.neighbors, grad)
        grad_phi = -grad + sigma[:, None] * normals
        history = []
        if previous is not None:
            history.append((previous.t, previous.mu_body))
            if previous.mu_body_prev is not None:
                history.append((previous.t_prev, previous.mu_body_prev))
        dmu_dt = backward_rate(mu, inp.t, history)
        v_rel = vpanel - self.free_stream
        bern = -dmu_dt + 0.5 * np.einsum("ij,ij->i", grad_phi, grad_phi)
        bern -= np.einsum("ij,ij->i", v_rel, grad_phi)
        pressure = -self.rho * bern
        force = -(pressure * areas)[:, None] * normals

        # --- added mass
        added_mass = jac_p = None
        if inp.jacobian is not None:
            jac_p = inp.jacobian[mesh.panels].mean(axis=1)  # (Np, 3, ndof)
            nj = np.einsum("ij,ijk->ik", normals, jac_p)  # (Np, ndof)
            with _BLAS.limit(limits=1, user_api="blas"):
                dmu = lu_solve(lu, -(S @ nj), check_finite=False)
            m_a = self.rho * (nj * areas[:, None]).T @ dmu
            added_mass = 0.5 * (m_a + m_a.T)

        # --- new wake state
        hist = (None, float("nan")) if previous is None else (previous.mu_body, previous.t)
        if has_wake:
            mu_new = np.concatenate([(mu[mesh.te_upper] - mu[mesh.te_lower])[None], mu_old])
            age = np.concatenate([[0.0], age_old])
            state = WakeState(inp.t, lines, mu_new, age, np.zeros_like(lines), mu, *hist, v_ref)
            if self.free_wake:
                vel = self.velocity(lines.reshape(-1, 3), corners, pdata, sigma, mu, state)
                vel = vel.reshape(lines.shape)
            else:
                vel = np.broadcast_to(self.free_stream, lines.shape).copy()
            if not np.isfinite(vel).all():
                raise HydroError(f"non-finite wake velocity at t = {inp.t}")
            state = WakeState(inp.t, lines, mu_new, age, vel, mu, *hist, v_ref)
        else:
            empty = np.zeros((0, 0, 3))
            state = WakeState(inp.t, empty, np.zeros((0, 0)), np.zeros(0), empty, mu, *hist, v_ref)
        return HydroResult(
            t=inp.t,
            sigma=sigma,
            mu=mu,
            centers=centers.copy(),
            normals=normals.copy(),
            areas=areas.copy(),
            panel_velocity=vpanel,
            surface_velocity=grad_phi + self.free_stream,
            dmu_dt=dmu_dt,
            pressure=pressure,
            force=force,
            added_mass=added_mass,
            panel_jacobian=jac_p,
            wake=state,
        )

    def solve_steady(self, vertices: np.ndarray, wake_length: float) -> HydroResult:
        """Steady solution with a flat wake of one long row along V_inf (K&P §12.5).

        The body is at rest in the stream V_inf; the wake leaves each trailing-edge edge as
        one panel of length ``wake_length`` (m) parallel to V_inf.
        """
        speed = float(np.linalg.norm(self.free_stream))
        if speed == 0.0:
            raise HydroError("a steady solution needs a non-zero free stream")
        inp = StepInput(0.0, vertices, np.zeros_like(vertices))
        if self.mesh.n_te == 0:
            return self.solve(inp)
        te = vertices[self.mesh.te_vertices]
        far = (te + self.free_stream / speed * wake_length)[None]
        # a previous "step" whose only line is the far end: this step's row 0 then spans
        # the trailing edge to it (the line does not move: zero line velocity)
        prev = WakeState(
            -1.0,
            far,
            np.zeros((0, self.mesh.n_te)),
            np.zeros(0),
            np.zeros_like(far),
            np.zeros(self.mesh.n_panels),
        )
        free = self.free_wake
        self.free_wake = False
        try:
            res = self.solve(inp, prev)
        finally:
            self.free_wake = free
        # remove the dmu/dt term of the artificial step
        v_rel = -self.free_stream
        gp = res.surface_velocity - self.free_stream
        bern = 0.5 * np.einsum("ij,ij->i", gp, gp) - np.einsum("j,ij->i", v_rel, gp)
        pressure = -self.rho * bern
        force = -(pressure * res.areas)[:, None] * res.normals
        return HydroResult(
            **{
                **res.__dict__,
                "dmu_dt": np.zeros_like(res.mu),
                "pressure": pressure,
                "force": force,
            }
        )
