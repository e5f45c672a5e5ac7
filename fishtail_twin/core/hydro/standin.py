"""STAND-IN water model (strip theory), NOT the panel method.

This is a simple, cheap :class:`~fishtail_twin.core.hydro.loads.HydroModel` for ROS plumbing
tests and for fast controller tests. Its numbers are order-of-magnitude only. The twin's
real hydrodynamics is the panel method (``model: panel`` in ``hydro.yaml``).

Model (per strip of length ds at point P on a tail bar or on the fin; body frame, SI):

* Slender-body (strip) added mass per unit length, Lighthill, "Note on the swimming of
  slender fish", J. Fluid Mech. 9 (1960) 305, eq. (5): m(s) = rho * pi * (h(s)/2)^2, with
  h the local height (tail_height_m on the bars, growing linearly to fin_span_m at the
  fin's trailing edge).
* Normal force per strip, Morison form (Morison, O'Brien, Johnson & Schaaf, Petrol. Trans.
  AIME 189 (1950) 149): F_P = -[ m a_n + 1/2 rho C_D h |w| w ] n ds, with n the link's
  unit normal (+y_local rotated by phi_i), w = n . (v_P + U x_hat) the normal velocity of
  the strip relative to the water and a_n = n . a_P its normal acceleration.
  C_D = 1.9 (flat plate normal to the flow, Hoerner, Fluid-Dynamic Drag (1965) ch. 3).
* Trailing-edge thrust of elongated-body theory (Lighthill 1960, eq. (22) for U = 0): the
  wake carries away lateral momentum, giving a force 1/2 m_TE w_TE^2 along the fin's
  chord toward the nose. Its cycle mean is Lighthill's T = 1/2 m <w^2> (Lighthill 1960, eq. (22)).
* The fore body is held fixed (tethered) and gets no load; the convective (U d/dx) part
  of the strip reaction is neglected.

Generalized forces by virtual work: a rotation dq_j turns every point outboard of joint j
about r_j, so dr_P/dq_j = J_Pj = z_hat x (r_P - r_j) and Q_j = sum_P J_Pj . F_P. The part
of Q linear in qdd is -M_a qdd with the added-mass matrix
M_a[j, k] = sum_P m ds (n . J_Pj)(n . J_Pk) (symmetric, positive semi-definite), so the
returned ``joint_torques`` include -M_a qdd, as :class:`HydroLoads` requires.
"""

from __future__ import annotations

import numpy as np

from fishtail_twin.config import HydroConfig, RobotConfig
from fishtail_twin.core.hydro.loads import HydroLoads
from fishtail_twin.core.kinematics import LinkKinematics

__all__ = ["StandInHydro", "DRAG_COEFFICIENT"]

#: Normal-drag coefficient of a flat plate (Hoerner 1965, ch. 3), dimensionless.
DRAG_COEFFICIENT = 1.9


class StandInHydro:
    """Strip-theory stand-in for the panel method (see the module docstring).

    Args:
        robot: geometry (bar lengths, heights, fin) and water density.
        hydro: hydro config; only ``free_stream_speed_m_s`` is used.
        strips_per_part: strips per tail bar and on the fin.
    """

    def __init__(self, robot: RobotConfig, hydro: HydroConfig, strips_per_part: int = 8):
        self.robot = robot
        self.speed = hydro.free_stream_speed_m_s
        rho = robot.water_density_kg_m3
        n = robot.n_links
        k = strips_per_part
        links, s_mid, ds, height = [], [], [], []
        for i, length in enumerate(robot.link_length_m):
            links += [i] * k
            s_mid += list(-(np.arange(k) + 0.5) * length / k)
            ds += [length / k] * k
            height += [robot.tail_height_m] * k
        c = robot.fin_chord_m
        frac = (np.arange(k) + 0.5) / k
        links += [n - 1] * k
        s_mid += list(-robot.link_length_m[-1] - frac * c)
        ds += [c / k] * k
        height += list(robot.tail_height_m + frac * (robot.fin_span_m - robot.tail_height_m))
        self._link = np.array(links)
        self._s = np.array(s_mid)  # x_local of each strip on its link, m
        self._ds = np.array(ds)
        self._h = np.array(height)
        self._m = rho * np.pi * (0.5 * self._h) ** 2  # added mass per length, kg/m
        self._m_te = rho * np.pi * (0.5 * robot.fin_span_m) ** 2
        self._te_s = -robot.link_length_m[-1] - c

    def step(self, kin: LinkKinematics) -> HydroLoads:
        """Loads at ``kin`` (stateless: the stand-in has no wake memory)."""
        n = kin.n
        li = self._link
        phi = kin.angle[li]
        u = np.stack([np.cos(phi), np.sin(phi)], axis=1)  # link x axis
        nrm = np.stack([-np.sin(phi), np.cos(phi)], axis=1)  # link normal (+y_local)
        d = self._s[:, None] * u  # r_P - r_i
        w_i, a_i = kin.omega[li], kin.alpha[li]
        perp = np.stack([-d[:, 1], d[:, 0]], axis=1)  # z_hat x d
        pos = kin.joint_xy[li] + d
        vel = kin.joint_vel[li] + w_i[:, None] * perp
        acc = kin.joint_acc[li] + a_i[:, None] * perp - (w_i * w_i)[:, None] * d
        rho = self.robot.water_density_kg_m3
        w = np.einsum("ij,ij->i", nrm, vel + np.array([self.speed, 0.0]))
        a_n = np.einsum("ij,ij->i", nrm, acc)
        f_n = -(self._m * a_n + 0.5 * rho * DRAG_COEFFICIENT * self._h * np.abs(w) * w)
        forces = (f_n * self._ds)[:, None] * nrm  # (P, 2), N

        # Lighthill trailing-edge thrust, along the fin chord toward the nose.
        last = n - 1
        u_te = np.array([np.cos(kin.angle[last]), np.sin(kin.angle[last])])
        n_te = np.array([-u_te[1], u_te[0]])
        w_te = float(n_te @ (kin.tip_vel + np.array([self.speed, 0.0])))
        f_te = 0.5 * self._m_te * w_te * w_te * u_te

        # Jacobians J_Pj = z x (r_P - r_j) for j <= link(P), and their normal projections.
        jac = np.zeros((pos.shape[0], n, 2))
        for j in range(n):
            rel = pos - kin.joint_xy[j]
            mask = li >= j
            jac[mask, j, 0] = -rel[mask, 1]
            jac[mask, j, 1] = rel[mask, 0]
        jn = np.einsum("pjc,pc->pj", jac, nrm)
        added_mass = np.einsum("p,pj,pk->jk", self._m * self._ds, jn, jn)
        q_h = np.einsum("pjc,pc->j", jac, forces)
        rel_te = kin.tip_xy[None, :] - kin.joint_xy
        q_h = q_h + (rel_te[:, 0] * f_te[1] - rel_te[:, 1] * f_te[0])

        link_f = np.zeros((n, 3))
        link_m = np.zeros((n, 3))
        np.add.at(link_f[:, :2], li, forces)
        np.add.at(link_m[:, 2], li, d[:, 0] * forces[:, 1] - d[:, 1] * forces[:, 0])
        link_f[last, :2] += f_te
        te_arm = kin.tip_xy - kin.joint_xy[last]
        link_m[last, 2] += te_arm[0] * f_te[1] - te_arm[1] * f_te[0]
        force = link_f.sum(axis=0)
        moment = np.zeros(3)
        moment[2] = float(
            np.sum(pos[:, 0] * forces[:, 1] - pos[:, 1] * forces[:, 0])
            + kin.tip_xy[0] * f_te[1]
            - kin.tip_xy[1] * f_te[0]
        )
        power = -float(np.sum(forces * vel)) - float(f_te @ kin.tip_vel)
        return HydroLoads(
            t=kin.t,
            joint_torques=q_h,
            added_mass=added_mass,
            force=force,
            moment=moment,
            link_forces=link_f,
            link_moments=link_m,
            power=power,
        )
