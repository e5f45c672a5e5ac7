"""Influence coefficients of the panel method and the Kutta-augmented system of one step.

Rows: the Dirichlet condition at each thick panel's centroid (potential, K&P Eq. 12.23),
then the Neumann condition at each lattice ring's collocation point (normal velocity,
K&P Eq. 12.7). Columns: every doublet (thick and thin panels), plus the newest wake row
folded into the trailing-edge panels' columns (Kutta, K&P §12.5 / §13.8). Sources (thick
panels only) and the older wake rows are known and go to the right-hand side.

Blocks between panels of one rigid group (``rigid_groups``) do not change under that
group's rigid motion (potentials and normal velocities are frame-invariant), so they are
computed on the first step and kept (:class:`InfluenceBlocks`). Only the rows of the panels
``rows`` are built: all of them, or one panel of each mirror pair when the problem is
symmetric about z = 0 (:mod:`.mirror`).
"""

from __future__ import annotations

import numpy as np

from fishtail_twin.core.hydro import _kernels as K
from fishtail_twin.core.hydro import _velocity_kernels as VK
from fishtail_twin.core.hydro.geometry import Mesh
from fishtail_twin.core.hydro.wake import wake_corners, wake_segments

__all__ = ["InfluenceBlocks"]


class InfluenceBlocks:
    """The body-body influence blocks, refreshed per step except within rigid groups.

    Args:
        mesh, rigid_groups, far_ratio: as :class:`~.solver.PanelSolver`.
        rows: (Nr,) int64 panels whose conditions get a row, ascending (thick panels
            first); default all.

    Attributes (after :meth:`update`; Nrb thick and Nrf thin rows):
        src: (Nrb, Nb) potential at thick centroids per unit source, m.
        dbl: (Nrb, Nb) potential at thick centroids per unit thick doublet (self term 1/2).
        dbl_thin: (Nrb, Nf) potential at thick centroids per unit lattice doublet.
        vn_ring: (Nrf, Np) normal velocity at lattice points per unit doublet, 1/m.
        vn_src: (Nrf, Nb) normal velocity at lattice points per unit source.
    """

    def __init__(
        self,
        mesh: Mesh,
        rigid_groups: np.ndarray,
        far_ratio: float,
        rows: np.ndarray | None = None,
    ) -> None:
        self.mesh = mesh
        n = mesh.n_panels
        self.nb = int(np.count_nonzero(mesh.thick))
        self.nf = n - self.nb
        self.groups = rigid_groups
        self.far_ratio = far_ratio
        rows = np.arange(n, dtype=np.int64) if rows is None else np.asarray(rows, np.int64)
        self.rows = rows
        self.thick_rows = np.ascontiguousarray(rows[rows < self.nb])
        #: the thin rows as indices into the lattice's collocation targets (0 .. Nf - 1)
        self.thin_rows = np.ascontiguousarray(rows[rows >= self.nb] - self.nb)
        nrb, nrf = self.thick_rows.size, self.thin_rows.size
        self.src = np.empty((nrb, self.nb))
        self.dbl = np.empty((nrb, self.nb))
        self.dbl_thin = np.empty((nrb, self.nf))
        self.vn_ring = np.empty((nrf, n))
        self.vn_src = np.empty((nrf, self.nb))
        self._filled = False

    def update(self, corners: np.ndarray, pdata: np.ndarray, targets: np.ndarray) -> None:
        """Recompute the blocks for the pose ``corners`` (rigid blocks only the first time).

        Args:
            corners, pdata: (Np, 4, 3), (Np, 8) of all panels.
            targets: (Nf, 6) lattice collocation points and normals (all of them).
        """
        nb, n, far = self.nb, self.mesh.n_panels, self.far_ratio
        groups = self.groups if self._filled else np.full(n, -1, dtype=np.int64)
        rb, rf = self.thick_rows, self.thin_rows
        if nb:
            cb = np.ascontiguousarray(corners[:nb])
            pb = np.ascontiguousarray(pdata[:nb])
            gb = np.ascontiguousarray(groups[:nb])
            K.influence_rows(cb, pb, rb, far, gb, self.src, self.dbl)
            if self.nf:
                ct = np.ascontiguousarray(corners[nb:])
                pt = np.ascontiguousarray(pdata[nb:])
                gt = np.ascontiguousarray(groups[nb:])
                pts = np.ascontiguousarray(pb[rb, 0:3])
                K.doublet_matrix(ct, pt, pts, gb[rb], gt, far, self.dbl_thin)
        if self.nf:
            tg = np.ascontiguousarray(groups[nb:][rf])
            tr = np.ascontiguousarray(targets[rf])
            VK.ring_normal_velocity_matrix(corners, pdata, tr, tg, groups, far, self.vn_ring)
            if nb:
                cb = np.ascontiguousarray(corners[:nb])
                pb = np.ascontiguousarray(pdata[:nb])
                VK.source_normal_velocity_matrix(cb, pb, tr, tg, groups[:nb], far, self.vn_src)
        self._filled = True

    def system(
        self,
        pdata: np.ndarray,
        targets: np.ndarray,
        lines: np.ndarray | None,
        mu_old: np.ndarray | None,
        old_cores: np.ndarray | None,
        old_weight: np.ndarray | None,
        smoothing: float,
    ) -> tuple[np.ndarray, np.ndarray]:
        """The rows (Nr, Np) of the Kutta-augmented matrix A and the older wake rows'
        right-hand side (Nr,).

        Args:
            pdata, targets: as in :meth:`update`.
            lines: (R + 1, Nte + 1, 3) wake lines (None: no wake).
            mu_old: (R - 1, Nte) strengths of rows 1..R - 1 (row 0: the Kutta row).
            old_cores: (R - 1, Nte) their core radii, m.
            old_weight: (R - 1,) their fade weights.
            smoothing: smoothing layer of their potential at thick centroids, m.
        """
        mesh, nf, far = self.mesh, self.nf, self.far_ratio
        rb, rf = self.thick_rows, self.thin_rows
        nrb, nrf = rb.size, rf.size
        if nf:
            a = np.concatenate([np.concatenate([self.dbl, self.dbl_thin], axis=1), self.vn_ring])
        else:
            a = self.dbl.copy()
        rhs = np.zeros(nrb + nrf)
        n_te = mesh.n_te
        if n_te == 0 or lines is None:
            return a, rhs
        wc = wake_corners(lines)
        wpd = np.empty((wc.shape[0], 8))
        K.panel_data(wc, wpd)
        new = np.zeros((nrb + nrf, n_te))
        none = np.full(n_te, -1, dtype=np.int64)
        points = np.ascontiguousarray(pdata[rb, 0:3])
        tr = np.ascontiguousarray(targets[rf])
        if nrb:
            tg = np.full(nrb, -1, dtype=np.int64)
            K.doublet_matrix(wc[:n_te], wpd[:n_te], points, tg, none, far, new[:nrb])
        if nrf:
            tmp = np.empty((nrf, n_te))
            tg = np.full(nrf, -1, dtype=np.int64)
            VK.ring_normal_velocity_matrix(wc[:n_te], wpd[:n_te], tr, tg, none, far, tmp)
            new[nrb:] = tmp
        a[:, mesh.te_upper] += new
        low = mesh.te_lower >= 0
        a[:, mesh.te_lower[low]] -= new[:, low]
        if mu_old is not None and mu_old.shape[0]:
            assert old_weight is not None and old_cores is not None  # given with mu_old
            mu_w = mu_old * old_weight[:, None]
            if nrb:
                phi = np.empty(nrb)
                strengths = np.ascontiguousarray(mu_w.ravel())
                layer = np.full(mu_old.size, smoothing)
                K.doublet_potential(wc[n_te:], wpd[n_te:], strengths, layer, points, far, phi)
                rhs[:nrb] = -phi
            if nrf:
                ends, gam, cor = wake_segments(lines[1:], mu_w, old_cores)
                vel = np.empty((nrf, 3))
                VK.segment_velocity(ends, gam, cor, tr[:, 0:3], far, vel)
                rhs[nrb:] = -np.einsum("ij,ij->i", tr[:, 3:6], vel)
        return a, rhs
