"""Unsteady panel solver for closed bodies and zero-thickness lattices: :class:`PanelSolver`.

Problem -> Solver -> Result: a :class:`StepInput` (surface pose and kinematic velocity at
time t) and the previous :class:`~.wake.WakeState` go in, a :class:`HydroResult`
(strengths, pressures, forces, optional added-mass matrix and the new wake state) comes
out. The solver holds only the mesh topology, constants and the influence blocks of rigid
groups; all time-varying state is returned.

Formulation (Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed., 2001), body frame: the
free stream seen by the body is V_inf (a towed fish: V_inf = (-U, 0, 0)), surface points
move with V_kin, perturbation potential phi, fluid velocity V_inf + grad phi.

* Thick panels (a closed body): Neumann sources sigma = n . (V_kin - V_inf) (K&P §12.5,
  §13.8) and doublets solved from the Dirichlet condition at each centroid, approached
  from inside (K&P Eq. 12.23 with zero internal perturbation potential):
  sum_j D_ij mu_j + sum_j S_ij sigma_j + sum_w D_iw mu_w = 0, over *all* doublets (thick,
  lattice, wake): Green's identity for the fluid outside the body and outside the sheets.
* Thin panels (a lattice, :mod:`.lattice`): doublets only (the normal velocity is
  continuous across a zero-thickness sheet), solved from the Neumann condition at each
  ring's collocation point (K&P §12.3, Eq. 12.7):
  n . (V_inf + grad phi) = n . V_kin, with the velocity of every doublet as a vortex ring.
* Kutta (K&P §12.5, §13.8): the newest wake row has mu_upper - mu_lower at each thick
  trailing-edge edge and mu_ring at each lattice one, put into the matrix implicitly.
* Time stepping (K&P §13.9-13.12): the wake is moved and shed by :mod:`.wake` (the newest
  line at the optimal shed fraction, placed from the trailing edge's motion, the same
  rule in a free and a prescribed wake); the system is built by :mod:`.influence`; old
  rows enter the right-hand side, their potential at the thick collocation points smoothed
  over ``smoothing`` (:func:`._kernels.doublet_potential`), their velocity at the lattice
  points with their grown cores. The free wake moves with :class:`.flow.Flow`.
* Loads, pressure and added mass: :mod:`.solver_loads` (formulas in :mod:`.surface_loads`);
  dmu/dt by BDF2 on the last three steps (:func:`backward_rate`).
* Symmetry: a mesh that is its own mirror image about z = 0, moving symmetrically, is
  solved for one panel of each mirror pair (:mod:`.mirror`), the same solution to rounding.
"""

from __future__ import annotations

import math

import numpy as np

from fishtail_twin.core.hydro import _kernels as K
from fishtail_twin.core.hydro.flow import Flow, keep_outside
from fishtail_twin.core.hydro.geometry import Mesh, check_vertices
from fishtail_twin.core.hydro.group_cache import GroupPointVelocity, on_edges
from fishtail_twin.core.hydro.influence import InfluenceBlocks
from fishtail_twin.core.hydro.linear import lu_factor, lu_solve
from fishtail_twin.core.hydro.mirror import Mirror, find_mirror, reflected
from fishtail_twin.core.hydro.solver_loads import SolverLoads
from fishtail_twin.core.hydro.step import HydroResult, StepInput, backward_rate
from fishtail_twin.core.hydro.wake import (
    SHED_FRACTION,
    WakeState,
    core_radii,
    fade_weights,
    shed_line,
    trailing_edge_slip,
)
from fishtail_twin.errors import HydroError

__all__ = ["StepInput", "HydroResult", "PanelSolver", "backward_rate", "WakeState"]

# StepInput, HydroResult and backward_rate live in .step (the solver's input and output)


class PanelSolver(SolverLoads):
    """Unsteady panel method on a fixed mesh topology (thick panels first, then thin).

    Args:
        mesh: closed bodies and/or lattices (its vertices are only a template).
        rho: water density, kg/m^3.
        free_stream: V_inf in the body frame, (3,), m/s.
        far_field_ratio: point-singularity approximations beyond this x panel diameter.
        free_wake: convect the wake with the local velocity (else with V_inf only).
        wake_max_rows: rows kept; older rows are dropped.
        core_radius: initial Vatistas core radius r_0 of a shed row, m; also the core of
            the body's vortex segments and sources in the free wake's convection velocity.
        core_alpha, core_a1, nu: alpha_L, a_1 and the kinematic viscosity (m^2/s) of the
            core-growth law (:func:`.wake.core_radii`).
        shed_fraction: age of the newest wake line as a fraction of the step
            (:func:`.wake.shed_line`; default the zeta(1/2, f) = 0 optimum).
        wake_fade_rows: oldest rows whose influence ramps linearly to 0 before they are
            dropped (0: dropped abruptly; must be < ``wake_max_rows``).
        smoothing: half-thickness (m) over which the potential jump of an old wake panel
            is smoothed at the thick collocation points (0 = exact, the default).
        rigid_groups: (Np,) int64 rigid group of each panel (-1: deforms). The caller
            promises that panels of one group >= 0 only ever move rigidly together, so their
            mutual influence blocks are computed once and kept.
        mirror: solve for one panel of each mirror pair about z = 0 (:mod:`.mirror`):
            None (default) when the mesh is its own image and as long as every step is
            symmetric (checked), True to require it (HydroError if the mesh is not
            symmetric), False never.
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
        shed_fraction: float = SHED_FRACTION,
        smoothing: float = 0.0,
        wake_fade_rows: int = 0,
        mirror: bool | None = None,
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
        if not 0.0 < shed_fraction <= 1.0:
            raise HydroError(f"shed_fraction must be in (0, 1], got {shed_fraction}")
        self.core_radius = float(core_radius)
        self.core_alpha = float(core_alpha)
        self.core_a1 = float(core_a1)
        self.nu = float(nu)
        self.shed_fraction = float(shed_fraction)
        self.smoothing = float(smoothing)
        n = mesh.n_panels
        self.nb = int(np.count_nonzero(mesh.thick))
        if mesh.thin[: self.nb].any():
            raise HydroError("mesh: thick panels must come before thin (lattice) panels")
        self.nf = n - self.nb
        groups = (
            np.full(n, -1, dtype=np.int64)
            if rigid_groups is None
            else np.ascontiguousarray(rigid_groups, dtype=np.int64)
        )
        self.rigid_groups = groups
        self.segments = mesh.segments()
        self._bound = np.flatnonzero(self.segments.thin & ~self.segments.trailing)
        inc = self.segments.incidence[self._bound].tocsr()
        self._bound_inc = inc
        # one lattice ring per bound segment (for attributing its load to a part)
        self._seg_panel = np.array(
            [
                int(inc.indices[inc.indptr[s] : inc.indptr[s + 1]].max())
                for s in range(inc.shape[0])
            ],
            dtype=np.int64,
        )
        nbr = mesh.neighbors[: self.nb]
        self._thick_nbr = np.where(nbr < self.nb, nbr, -1)
        self._lattice_te = bool(mesh.n_te) and bool((mesh.te_lower < 0).all())
        self.mirror: Mirror | None = None
        if mirror is not False and self.free_stream[2] == 0.0:
            self.mirror = find_mirror(mesh, self.segments)
        if mirror is True and self.mirror is None:
            raise HydroError(
                "mirror=True: the mesh (or the free stream) is not symmetric about z = 0"
            )
        self._set_rows()

    def _set_rows(self) -> None:
        """Influence blocks and load points for all panels, or for one of each mirror pair."""
        m, groups = self.mirror, self.rigid_groups
        self.blocks = InfluenceBlocks(
            self.mesh, groups, self.far_field_ratio, None if m is None else m.rows
        )
        # the vortex-force points whose velocity is summed: all, or with a mirror one of
        # each pair whose points are both off the closed body's edges (the rest: both)
        bound, n = self._bound, self._bound.size
        self._load_pairs = None
        evaluated = np.arange(n)
        if m is not None and n:
            pos = np.full(self.segments.ends.shape[0], -1, dtype=np.int64)
            pos[bound] = np.arange(n)
            image = pos[m.segment[bound]]
            mid = self.mesh.vertices[self.segments.ends[bound]].mean(axis=1)
            thick = self.mesh.corners()[: self.nb]
            edge = np.asarray(on_edges(thick, mid).any(axis=1)) if self.nb else np.zeros(n, bool)
            mirrored = ~edge & ~edge[image] & (image > np.arange(n))
            evaluated = np.flatnonzero(~np.isin(np.arange(n), image[mirrored]))
            rep = np.searchsorted(evaluated, np.flatnonzero(mirrored))
            self._load_pairs = evaluated, rep, image[mirrored]
        self._load_points = GroupPointVelocity.for_segments(
            self.mesh, self.segments, groups, bound[evaluated], self._seg_panel[evaluated]
        )

    # ------------------------------------------------------------------ pieces
    def fade_weights(self, n_rows: int) -> np.ndarray:
        """(n_rows,) influence weight of wake rows (:func:`.wake.fade_weights`)."""
        return fade_weights(n_rows, self.wake_max_rows, self.wake_fade_rows)

    def core_radii(self, mu: np.ndarray, age: np.ndarray) -> np.ndarray:
        """(R, Nte) core radius of each wake ring, m (:func:`.wake.core_radii`)."""
        return core_radii(mu, age, self.core_radius, self.core_alpha, self.core_a1, self.nu)

    def _geometry(self, vertices: np.ndarray):
        corners = self.mesh.corners(vertices)
        pdata = np.empty((corners.shape[0], 8))
        K.panel_data(corners, pdata)
        bad = pdata[:, 6] <= 0.0
        if bad.any():
            raise HydroError(f"panel {int(np.argmax(bad))} has zero area in this pose")
        nb = self.nb
        colloc = self.mesh.bilinear(corners[nb:], self.mesh.colloc_uv[nb:])
        targets = np.ascontiguousarray(np.concatenate([colloc, pdata[nb:, 3:6]], axis=1))
        return corners, pdata, targets

    def flow(self, vertices, corners, pdata, sigma, mu, wake: WakeState | None) -> Flow:
        """The velocity field of a solved step (:class:`.flow.Flow`)."""
        nb = self.nb
        n_rows = 0 if wake is None else wake.n_rows
        radii = (
            np.zeros((0, 0)) if wake is None or not n_rows else self.core_radii(wake.mu, wake.age)
        )
        return Flow(
            self.free_stream,
            self.far_field_ratio,
            self.core_radius,
            self.segments,
            vertices,
            np.ascontiguousarray(corners[:nb]),
            np.ascontiguousarray(pdata[:nb]),
            sigma[:nb],
            mu,
            wake,
            self.fade_weights(n_rows),
            radii,
            1e-6 * float(np.median(pdata[:nb, 7])) if nb else 0.0,
        )

    def _wake_lines(self, inp: StepInput, previous: WakeState | None, corners, pdata):
        """New wake lines and the old rows' strengths and ages (after dropping)."""
        mesh = self.mesh
        te_now = inp.vertices[mesh.te_vertices]
        if previous is None:
            return np.stack([te_now, te_now]), np.zeros((0, mesh.n_te)), np.zeros(0)
        dt = inp.t - previous.t
        if not dt > 0:
            raise HydroError(f"time must increase: t = {inp.t} after {previous.t}")
        # the lines that survive (the next-to-newest line first); the oldest is dropped
        old = (
            previous.lines[1 : self.wake_max_rows]
            + previous.line_velocity[1 : self.wake_max_rows] * dt
        )
        if old.shape[0]:  # the last newest line moves on to its interval's midpoint age
            f = self.shed_fraction
            old[0] += (0.5 - f) / f * (previous.lines[1] - previous.lines[0])
        if self.free_wake and old.shape[0]:
            nb = self.nb
            old = keep_outside(
                old, np.ascontiguousarray(corners[:nb]), pdata[:nb], self.core_radius
            )
        slip = trailing_edge_slip(mesh, inp.vertices, inp.velocity, self.free_stream)
        new = shed_line(te_now, slip, dt, self.shed_fraction)
        lines = np.concatenate([te_now[None], new[None], old])[: self.wake_max_rows + 1]
        keep = lines.shape[0] - 2  # old rows kept behind the new one
        return lines, previous.mu[:keep], previous.age[:keep] + dt

    # ------------------------------------------------------------------ the step
    def solve(self, inp: StepInput, previous: WakeState | None = None) -> HydroResult:
        """Advance from ``previous`` (None: impulsive start, no wake) to ``inp.t``.

        Raises:
            HydroError: non-finite input, a zero-area panel, a non-increasing time, or
                non-finite or diverged strengths.
        """
        check_vertices(inp.vertices, "vertex positions")
        check_vertices(inp.velocity, "vertex velocities")
        if not math.isfinite(inp.t):
            raise HydroError(f"time is not finite: {inp.t!r}")
        corners, pdata, targets = self._geometry(inp.vertices)
        wake = None
        if self.mesh.n_te:
            wake = self._wake_lines(inp, previous, corners, pdata)
        elif previous is not None and not inp.t > previous.t:
            raise HydroError(f"time must increase: t = {inp.t} after {previous.t}")
        return self._solve(inp, previous, corners, pdata, targets, wake)

    def _solve(self, inp, previous, corners, pdata, targets, wake) -> HydroResult:
        mesh, nb = self.mesh, self.nb
        if self.mirror is not None and not self.mirror.step_is_symmetric(inp, previous):
            self.mirror = None  # for good: the blocks are rebuilt for every panel
            self._set_rows()
        vpanel = inp.velocity[mesh.panels].mean(axis=1)
        normals = pdata[:, 3:6]
        sigma = np.zeros(mesh.n_panels)
        sigma[:nb] = np.einsum("ij,ij->i", normals[:nb], vpanel[:nb] - self.free_stream)
        blocks = self.blocks
        blocks.update(corners, pdata, targets)
        lines, mu_old, age_old = wake if wake is not None else (None, None, None)
        old_cores = old_weight = None
        if mu_old is not None and age_old is not None and mu_old.shape[0]:
            old_cores = self.core_radii(mu_old, age_old)
            old_weight = self.fade_weights(mu_old.shape[0] + 1)[1:]
        a, rhs = blocks.system(pdata, targets, lines, mu_old, old_cores, old_weight, self.smoothing)
        nrb, rf = blocks.thick_rows.size, blocks.thin_rows
        rhs[:nrb] -= blocks.src @ sigma[:nb]
        if self.nf:
            v_col = mesh.bilinear(inp.velocity[mesh.panels[nb + rf]], mesh.colloc_uv[nb + rf])
            rhs[nrb:] += np.einsum("ij,ij->i", targets[rf, 3:6], v_col - self.free_stream)
            if nb:
                rhs[nrb:] -= blocks.vn_src @ sigma[:nb]
        m = self.mirror
        lu = lu_factor(a if m is None else m.reduce_columns(a))
        mu = lu_solve(lu, rhs)
        mu = mu if m is None else m.expand(mu)
        v_ref = self._check_strengths(inp, mu, vpanel, previous)
        history = []
        if previous is not None:
            history.append((previous.t, previous.mu_body))
            if previous.mu_body_prev is not None:
                history.append((previous.t_prev, previous.mu_body_prev))
        dmu_dt = backward_rate(mu, inp.t, history)
        state = self._wake_state(inp, previous, lines, mu, mu_old, age_old, v_ref)
        flow = self.flow(inp.vertices, corners, pdata, sigma, mu, state)
        loads = self._loads(inp, pdata, vpanel, sigma, mu, dmu_dt, flow)
        added_mass = jac_p = jac_s = None
        if inp.jacobian is not None:
            added_mass, jac_p, jac_s = self._added_mass(inp, pdata, targets, lu)
        if self.free_wake and mesh.n_te:
            # only the lines the next step moves: not line 0 (the trailing edge, placed
            # anew) nor a line that the next step drops (wake_max_rows); those keep V_inf
            vel = state.line_velocity.copy()
            rows = slice(1, self.wake_max_rows)
            if m is None:
                moved = state.lines[rows]
                vel[rows] = flow.velocity(moved.reshape(-1, 3)).reshape(moved.shape)
            else:  # one line point of each mirror pair
                cols = m.line_points
                moved = np.ascontiguousarray(state.lines[rows][:, cols])
                v = flow.velocity(moved.reshape(-1, 3)).reshape(moved.shape)
                full = reflected(v.swapaxes(0, 1), cols, m.te_point[cols], vel.shape[1])
                vel[rows] = full.swapaxes(0, 1)
            if not np.isfinite(vel).all():
                raise HydroError(f"non-finite wake velocity at t = {inp.t}")
            state = WakeState(**{**state.__dict__, "line_velocity": vel})
        return HydroResult(
            t=inp.t,
            sigma=sigma,
            mu=mu,
            centers=pdata[:, 0:3].copy(),
            normals=normals.copy(),
            areas=pdata[:, 6].copy(),
            panel_velocity=vpanel,
            dmu_dt=dmu_dt,
            added_mass=added_mass,
            panel_jacobian=jac_p,
            seg_jacobian=jac_s,
            seg_panel=self._seg_panel,
            wake=state,
            **loads,
        )

    def _check_strengths(self, inp, mu, vpanel, previous) -> float:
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
        return v_ref

    def _wake_state(self, inp, previous, lines, mu, mu_old, age_old, v_ref) -> WakeState:
        """The wake after this step, convected with V_inf (the free wake's velocity is
        filled in by the caller)."""
        mesh = self.mesh
        mu_prev, t_prev = (
            (None, float("nan")) if previous is None else (previous.mu_body, previous.t)
        )
        if not mesh.n_te:
            empty = np.zeros((0, 0, 3))
            return WakeState(
                inp.t, empty, np.zeros((0, 0)), np.zeros(0), empty, mu, mu_prev, t_prev, v_ref
            )
        low = np.where(mesh.te_lower >= 0, mu[np.maximum(mesh.te_lower, 0)], 0.0)
        mu_new = np.concatenate([(mu[mesh.te_upper] - low)[None], mu_old])
        age = np.concatenate([[0.0], age_old])
        vel = np.broadcast_to(self.free_stream, lines.shape).copy()
        return WakeState(inp.t, lines, mu_new, age, vel, mu, mu_prev, t_prev, v_ref)

    def solve_steady(self, vertices: np.ndarray, wake_length: float) -> HydroResult:
        """Steady solution with a flat wake of one long row along V_inf (K&P §12.5).

        The body is at rest in the stream V_inf; the wake leaves each trailing-edge edge as
        one panel of length ``wake_length`` (m) parallel to V_inf. No dmu/dt term.
        """
        speed = float(np.linalg.norm(self.free_stream))
        if speed == 0.0:
            raise HydroError("a steady solution needs a non-zero free stream")
        inp = StepInput(0.0, vertices, np.zeros_like(vertices))
        corners, pdata, targets = self._geometry(vertices)
        wake = None
        if self.mesh.n_te:
            te = vertices[self.mesh.te_vertices]
            lines = np.stack([te, te + self.free_stream / speed * wake_length])
            wake = (lines, np.zeros((0, self.mesh.n_te)), np.zeros(0))
        free = self.free_wake
        self.free_wake = False
        try:
            return self._solve(inp, None, corners, pdata, targets, wake)
        finally:
            self.free_wake = free
