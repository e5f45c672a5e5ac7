"""Influence coefficients of the panel method and the Kutta-augmented system of one step.

Rows: the Dirichlet condition at each thick panel's centroid (potential, K&P Eq. 12.23),
then the Neumann condition at each lattice ring's collocation point (normal velocity,
K&P Eq. 12.7). Columns: every doublet (thick and thin panels), plus the newest wake row
folded into the trailing-edge panels' columns (Kutta, K&P §12.5 / §13.8). Sources (thick
panels only) and the older wake rows are known and go to the right-hand side.

Blocks between panels of one rigid group (``rigid_groups``) do not change under that
group's rigid motion (potentials and normal velocities are frame-invariant), so they are
computed on the first step and kept (:class:`InfluenceBlocks`).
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

    Attributes (after :meth:`update`):
        src: (Nb, Nb) potential at thick centroids per unit source, m.
        dbl: (Nb, Nb) potential at thick centroids per unit thick doublet (self term 1/2).
        dbl_thin: (Nb, Nf) potential at thick centroids per unit lattice doublet.
        vn_ring: (Nf, Np) normal velocity at lattice points per unit doublet, 1/m.
        vn_src: (Nf, Nb) normal velocity at lattice points per unit source.
    """

    def __init__(self, mesh: Mesh, rigid_groups: np.ndarray, far_ratio: float) -> None:
        self.mesh = mesh
        n = mesh.n_panels
        self.nb = int(np.count_nonzero(mesh.thick))
        self.nf = n - self.nb
        self.groups = rigid_groups
        self.far_ratio = far_ratio
        self.src = np.empty((self.nb, self.nb))
        self.dbl = np.empty((self.nb, self.nb))
        self.dbl_thin = np.empty((self.nb, self.nf))
        self.vn_ring = np.empty((self.nf, n))
        self.vn_src = np.empty((self.nf, self.nb))
        self._filled = False

    def update(self, corners: np.ndarray, pdata: np.ndarray, targets: np.ndarray) -> None:
        """Recompute the blocks for the pose ``corners`` (rigid blocks only the first time).

        Args:
            corners, pdata: (Np, 4, 3), (Np, 8) of all panels.
            targets: (Nf, 6) lattice collocation points and normals.
        """
        nb, n, far = self.nb, self.mesh.n_panels, self.far_ratio
        groups = self.groups if self._filled else np.full(n, -1, dtype=np.int64)
        if nb:
            cb = np.ascontiguousarray(corners[:nb])
            pb = np.ascontiguousarray(pdata[:nb])
            gb = np.ascontiguousarray(groups[:nb])
            K.influence_matrices(cb, pb, pb[:, 0:3], True, far, gb, self.src, self.dbl)
            if self.nf:
                ct = np.ascontiguousarray(corners[nb:])
                pt = np.ascontiguousarray(pdata[nb:])
                gt = np.ascontiguousarray(groups[nb:])
                K.doublet_matrix(ct, pt, pb[:, 0:3], gb, gt, far, self.dbl_thin)
        if self.nf:
            tg = groups[nb:]
            VK.ring_normal_velocity_matrix(corners, pdata, targets, tg, groups, far, self.vn_ring)
            if nb:
                cb = np.ascontiguousarray(corners[:nb])
                pb = np.ascontiguousarray(pdata[:nb])
                VK.source_normal_velocity_matrix(cb, pb, targets, tg, groups[:nb], far, self.vn_src)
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
        """The Kutta-augmented matrix A (Np, Np) and the older wake rows' right-hand side.

        Args:
            pdata, targets: as in :meth:`update`.
            lines: (R + 1, Nte + 1, 3) wake lines (None: no wake).
            mu_old: (R - 1, Nte) strengths of rows 1..R - 1 (row 0: the Kutta row).
            old_cores: (R - 1, Nte) their core radii, m.
            old_weight: (R - 1,) their fade weights.
            smoothing: smoothing layer of their potential at thick centroids, m.
        """
        mesh, nb, nf, far = self.mesh, self.nb, self.nf, self.far_ratio
        if nf:
            a = np.concatenate([np.concatenate([self.dbl, self.dbl_thin], axis=1), self.vn_ring])
        else:
            a = self.dbl.copy()
        rhs = np.zeros(mesh.n_panels)
        n_te = mesh.n_te
        if n_te == 0 or lines is None:
            return a, rhs
        wc = wake_corners(lines)
        wpd = np.empty((wc.shape[0], 8))
        K.panel_data(wc, wpd)
        new = np.zeros((mesh.n_panels, n_te))
        none = np.full(n_te, -1, dtype=np.int64)
        if nb:
            tg = np.full(nb, -1, dtype=np.int64)
            K.doublet_matrix(wc[:n_te], wpd[:n_te], pdata[:nb, 0:3], tg, none, far, new[:nb])
        if nf:
            tmp = np.empty((nf, n_te))
            tg = np.full(nf, -1, dtype=np.int64)
            VK.ring_normal_velocity_matrix(wc[:n_te], wpd[:n_te], targets, tg, none, far, tmp)
            new[nb:] = tmp
        a[:, mesh.te_upper] += new
        low = mesh.te_lower >= 0
        a[:, mesh.te_lower[low]] -= new[:, low]
        if mu_old is not None and mu_old.shape[0]:
            mu_w = mu_old * old_weight[:, None]
            if nb:
                phi = np.empty(nb)
                strengths = np.ascontiguousarray(mu_w.ravel())
                layer = np.full(mu_old.size, smoothing)
                K.doublet_potential(
                    wc[n_te:], wpd[n_te:], strengths, layer, pdata[:nb, 0:3], far, phi
                )
                rhs[:nb] = -phi
            if nf:
                ends, gam, cor = wake_segments(lines[1:], mu_w, old_cores)
                vel = np.empty((nf, 3))
                VK.segment_velocity(ends, gam, cor, targets[:, 0:3], far, vel)
                rhs[nb:] = -np.einsum("ij,ij->i", targets[:, 3:6], vel)
        return a, rhs
