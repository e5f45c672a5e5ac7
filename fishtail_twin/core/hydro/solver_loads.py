"""The loads of a solved panel step: the part of :class:`~.solver.PanelSolver` that turns
strengths into pressures, forces and the added-mass matrix (:mod:`.surface_loads` has
the formulas and their references)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from fishtail_twin.core.hydro import surface_loads as SL
from fishtail_twin.core.hydro.flow import Flow
from fishtail_twin.core.hydro.linear import lu_solve
from fishtail_twin.core.hydro.mirror import REFLECT

if TYPE_CHECKING:
    from fishtail_twin.core.hydro.geometry import Mesh, Segments
    from fishtail_twin.core.hydro.group_cache import GroupPointVelocity
    from fishtail_twin.core.hydro.influence import InfluenceBlocks
    from fishtail_twin.core.hydro.mirror import Mirror

__all__ = ["SolverLoads"]


class SolverLoads:
    """Mixin of :class:`~.solver.PanelSolver` (uses its mesh, blocks, segments, mirror)."""

    # set by PanelSolver.__init__ / its block build (declared here for type checkers)
    mesh: Mesh
    rho: float
    free_stream: np.ndarray
    nb: int
    nf: int
    segments: Segments
    blocks: InfluenceBlocks
    mirror: Mirror | None
    _bound: np.ndarray
    _bound_inc: Any  # scipy.sparse CSR matrix
    _seg_panel: np.ndarray
    _thick_nbr: np.ndarray
    _load_pairs: tuple[np.ndarray, np.ndarray, np.ndarray] | None
    _load_points: GroupPointVelocity | None

    def _loads(self, inp, pdata, vpanel, sigma, mu, dmu_dt, flow: Flow) -> dict:
        """Pressure, panel forces and the lattice's vortex forces (:mod:`.surface_loads`)."""
        mesh, nb, rho = self.mesh, self.nb, self.rho
        normals = pdata[:, 3:6]
        force = np.zeros((mesh.n_panels, 3))
        pressure = np.zeros(mesh.n_panels)
        surface_velocity = np.zeros((mesh.n_panels, 3))
        if nb:
            v_rel = vpanel[:nb] - self.free_stream
            p_b, gphi = SL.thick_pressure(
                pdata[:nb], mu[:nb], sigma[:nb], dmu_dt[:nb], v_rel, self._thick_nbr, rho
            )
            pressure[:nb] = p_b
            force[:nb] = -(p_b * pdata[:nb, 6])[:, None] * normals[:nb]
            surface_velocity[:nb] = gphi + self.free_stream
        ends = self.segments.ends[self._bound]
        a, b = inp.vertices[ends[:, 0]], inp.vertices[ends[:, 1]]
        mid = 0.5 * (a + b)
        v_seg = 0.5 * (inp.velocity[ends[:, 0]] + inp.velocity[ends[:, 1]])
        seg_force = np.zeros((0, 3))
        if self.nf:
            # exact: the Neumann system's field; the fin's own part cached in its frame;
            # with a mirror at one point of each pair off the closed body's edges (on an
            # edge a warped panel's solid angle depends on its triangles: the lattice's
            # root on the fairing's edge is summed at both points of a pair)
            pairs = self._load_pairs
            pts = mid if pairs is None else mid[pairs[0]]
            if self._load_points is None:
                v = flow.velocity(pts, body_core=0.0)
            else:
                v = self._load_points.velocity(flow, pts)
            if pairs is not None:
                evaluated, rep, image = pairs
                full = np.empty_like(mid)
                full[image] = v[rep] * REFLECT
                full[evaluated] = v
                v = full
            gamma = self._bound_inc @ mu
            seg_force = SL.vortex_force(gamma, b - a, v, v_seg, rho)
            surface_velocity[nb:] = np.nan  # two-sided on a sheet: not one surface value
            force[nb:] = SL.ring_unsteady_force(pdata[nb:], dmu_dt[nb:], rho)
            share = np.zeros((mesh.n_panels, 3))
            np.add.at(share, self._seg_panel, 0.5 * seg_force)
            along = np.einsum("ij,ij->i", force[nb:] + share[nb:], normals[nb:])
            pressure[nb:] = -along / pdata[nb:, 6]
        return {
            "surface_velocity": surface_velocity,
            "pressure": pressure,
            "force": force,
            "seg_force": seg_force,
            "seg_center": mid,
            "seg_velocity": v_seg,
        }

    def _added_mass(self, inp, pdata, targets, lu):
        """Added-mass matrix and the load points' Jacobians (:mod:`.surface_loads`)."""
        mesh, nb = self.mesh, self.nb
        normals = pdata[:, 3:6]
        jac_p = inp.jacobian[mesh.panels].mean(axis=1)  # (Np, 3, ndof)
        ends = self.segments.ends[self._bound]
        jac_s = 0.5 * (inp.jacobian[ends[:, 0]] + inp.jacobian[ends[:, 1]])
        nj = np.einsum("ij,ijk->ik", normals, jac_p)  # (Np, ndof)
        blocks = self.blocks
        nrb, rf = blocks.thick_rows.size, blocks.thin_rows
        b = np.zeros((nrb + rf.size, nj.shape[1]))
        b[:nrb] = -(blocks.src @ nj[:nb])
        if self.nf:
            jc = mesh.bilinear(inp.jacobian[mesh.panels[nb + rf]], mesh.colloc_uv[nb + rf])
            b[nrb:] = np.einsum("ij,ijk->ik", targets[rf, 3:6], jc)
            if nb:
                b[nrb:] -= blocks.vn_src @ nj[:nb]
        dmu = lu_solve(lu, b)
        dmu = dmu if self.mirror is None else self.mirror.expand(dmu)
        return SL.added_mass_matrix(nj, pdata[:, 6], dmu, self.rho), jac_p, jac_s
