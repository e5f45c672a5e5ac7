"""The velocity field of a solved step, and keeping the free wake out of closed bodies.

Body frame, SI. The perturbation velocity is the Biot-Savart sum of the thick panels'
sources (K&P Eqs. 10.90-10.92) and of every doublet as vortex segments: a doublet panel
is a vortex ring (K&P §10.4.3), the body's (thick and lattice) rings are joined into
unique edge segments (:meth:`.geometry.Mesh.segments`) and the wake's into its own
(:func:`.wake.wake_segments`), so that at a trailing edge the body's edge and the first
wake line cancel exactly (Kutta).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from fishtail_twin.core.hydro import _kernels as K
from fishtail_twin.core.hydro import _velocity_kernels as VK
from fishtail_twin.core.hydro.geometry import Segments
from fishtail_twin.core.hydro.wake import WakeState, wake_segments

__all__ = ["Flow", "keep_outside"]


@dataclass(frozen=True)
class Flow:
    """Velocity field V_inf + grad phi of one step.

    Attributes:
        free_stream: V_inf (3,), m/s.
        far_ratio: point/element approximations beyond this x element size.
        core: default core radius of the body's segments and sources, m (the initial wake
            core: the free wake moves with this desingularized field).
        segments: the body's unique vortex segments.
        vertices: (Nv, 3) vertex positions now, m.
        thick_corners, thick_pdata: (Nb, 4, 3) and (Nb, 8) of the closed-body panels.
        sigma: (Nb,) their source strengths, m/s.  mu: (Np,) all doublet strengths, m^2/s.
        wake: the wake (None: none).  wake_weight: (R,) fade weight of each row.
        wake_cores: (R, Nte) core radius of each wake ring, m.
        exact_source_core: the tiny core of the sources in the exact velocity
            (``body_core`` 0), m, 1e-6 of the median thick panel now: it only regularizes
            the logarithm at points on a panel edge (the lattice's root on a closed body's
            sharp edge).
    """

    free_stream: np.ndarray
    far_ratio: float
    core: float
    segments: Segments
    vertices: np.ndarray
    thick_corners: np.ndarray
    thick_pdata: np.ndarray
    sigma: np.ndarray
    mu: np.ndarray
    wake: WakeState | None
    wake_weight: np.ndarray
    wake_cores: np.ndarray
    exact_source_core: float

    def velocity(
        self,
        points: np.ndarray,
        body_core: float | None = None,
        without_sources: np.ndarray | None = None,
        without_segments: np.ndarray | None = None,
    ) -> np.ndarray:
        """Fluid velocity at points (M, 3), m/s.

        ``body_core`` (default :attr:`core`) desingularizes the body's segments and
        sources; 0 is exact (for points on the body's lattice: the load and Neumann
        points), and then the newest (Kutta) wake row is exact too, as in the Neumann
        system. Older wake rows always use their grown cores. ``without_sources`` (thick
        panel indices) and ``without_segments`` (body segment indices) are left out of
        the sum (:mod:`.group_cache` adds them from its cache).
        """
        core = self.core if body_core is None else float(body_core)
        pts = np.ascontiguousarray(points, dtype=float)
        out = np.zeros_like(pts)
        if self.thick_pdata.shape[0]:
            sigma = self.sigma
            if without_sources is not None:
                sigma = sigma.copy()
                sigma[without_sources] = 0.0
            src_core = core if core > 0 else self.exact_source_core
            VK.source_velocity(
                self.thick_corners, self.thick_pdata, sigma, src_core, pts, self.far_ratio, out
            )
        ends, gamma, cores = self._segments_exact if core == 0.0 else self._segments_cored
        if core not in (0.0, self.core):
            cores = cores.copy()
            cores[: self.segments.ends.shape[0]] = core
        if without_segments is not None:
            gamma = gamma.copy()
            gamma[without_segments] = 0.0
        tmp = np.empty_like(pts)
        VK.segment_velocity(ends, gamma, cores, pts, self.far_ratio, tmp)
        return out + tmp + self.free_stream

    def body_segments(self) -> tuple[np.ndarray, np.ndarray]:
        """(S, 2, 3) ends (m) and (S,) circulations (m^2/s) of the body's segments."""
        return self._body_segments

    @cached_property
    def _body_segments(self) -> tuple[np.ndarray, np.ndarray]:
        seg = self.segments
        return self.vertices[seg.ends], seg.incidence @ self.mu

    def _all_segments(self, exact: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Ends, circulations and cores of the body's and the wake's segments (the body's
        with core :attr:`core`, or 0 and the newest wake row with 0 when ``exact``)."""
        ends, gamma = self._body_segments
        parts = [(ends, gamma, np.full(len(gamma), 0.0 if exact else self.core))]
        wake = self.wake
        if wake is not None and wake.n_rows:
            mu_w = wake.mu * self.wake_weight[:, None]
            if exact:
                zero = np.zeros_like(self.wake_cores[:1])
                parts.append(wake_segments(wake.lines[:2], mu_w[:1], zero))
                if wake.n_rows > 1:
                    parts.append(wake_segments(wake.lines[1:], mu_w[1:], self.wake_cores[1:]))
            else:
                parts.append(wake_segments(wake.lines, mu_w, self.wake_cores))
        ends, gamma, cores = (np.concatenate(p) for p in zip(*parts, strict=True))
        return np.ascontiguousarray(ends), gamma, cores

    @cached_property
    def _segments_exact(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self._all_segments(True)

    @cached_property
    def _segments_cored(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self._all_segments(False)


def keep_outside(
    lines: np.ndarray, corners: np.ndarray, pdata: np.ndarray, clearance: float
) -> np.ndarray:
    """Push wake points that the convection step carried into a closed body back out.

    A point is inside when the unit doublet layer on the closed body has potential -1
    there (Gauss; the solid angles sum to 4 pi). Such a point is moved along the normal of
    the nearest panel to ``clearance`` (m) outside that panel's plane. Euler steps with a
    desingularized body velocity otherwise let the free wake of a tail beating in still
    water cross the body, after which the Dirichlet problem sees wake sheets cut through
    its collocation points and the solution blows up.

    Args:
        lines: (..., 3) wake points, m.
        corners, pdata: (Nb, 4, 3) and (Nb, 8) of the closed body's panels.
        clearance: distance outside the nearest panel's plane, m.
    """
    if pdata.shape[0] == 0:
        return lines
    pts = np.ascontiguousarray(lines.reshape(-1, 3))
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
    pts[inside] = p_in + (clearance - depth)[:, None] * n
    return pts.reshape(lines.shape)
