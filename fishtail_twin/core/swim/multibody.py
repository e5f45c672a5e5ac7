"""The free fish: the rigid fore body in the plane and the tail chain, one multibody system.

Generalized coordinates Q = (X, Y, psi, q_1 .. q_N): the world position (X, Y) of the
body-frame origin (joint 1) and the heading psi (the angle from world +x to body +x, about
+z), then the N joint angles of :mod:`fishtail_twin.core.chain`. World frame: fixed in the
still water, +z up; at t = 0 it coincides with the body frame. Body-frame velocities
nu = P(psi) Qdot = (u, v, r, qdot), P = diag(R(psi)^T, 1, I_N), R the rotation by psi;
u is surge, v sway (+y left), r the yaw rate.

Kinetic energy (our derivation, the chain's with a free base; tested against the sum of the
links' energies and for momentum conservation in tests/core/swim/test_multibody.py). The
absolute angles are theta_0 = psi (fore body) and theta_i = psi + q_1 + .. + q_i (link i);
the centre of body j is at R + sum_k B_jk u(theta_k), u(t) = (cos t, sin t), with
B_00 = c_0 (the fore body's centre, ``robot.yaml fore_body_com_x_m``), B_0k = B_k0 = 0 and
B_jk (j, k >= 1) the chain's (:mod:`~fishtail_twin.core.chain`). With m_j, I_j the masses
and centroidal inertias, M = sum m_j, s_k = sum_j m_j B_jk and C = B^T diag(m) B::

    T = 1/2 M |Rdot|^2 + Rdot . sum_k s_k u'(theta_k) thetadot_k
        + 1/2 sum_jk C_jk cos(theta_j - theta_k) thetadot_j thetadot_k
        + 1/2 sum_k I_k thetadot_k^2

Lagrange's equations in z = (R, theta) (the Rdot cross terms of the theta equations
cancel)::

    M Rddot + sum_k s_k (u'(theta_k) thetaddot_k - u(theta_k) thetadot_k^2)      = F_R
    s_j u'(theta_j) . Rddot + sum_k [C_jk cos(theta_j - theta_k) + delta_jk I_k] thetaddot_k
        + sum_k C_jk sin(theta_j - theta_k) thetadot_k^2                          = F_theta_j

and z = G Q (G = diag(I_2, lower-triangular ones)) gives M_Q = G^T M_z G, h_Q = G^T h_z.
The springs, dampers and pressure torque act on q only; the viscous drag
(:mod:`fishtail_twin.core.swim.drag`) acts on (X, Y, psi) through nu and is part of the
implicit step (with its tangent); the hydro loads and the added mass come from the
coupling (:mod:`fishtail_twin.core.swim.twin`).

Time integration: exactly the chain's (:class:`~fishtail_twin.core.chain.Chain`):
generalized-alpha (Chung & Hulbert 1993, Arnold & Bruls 2007) or the implicit midpoint
rule, solved by Newton's method with the analytic tangent, on all 3 + N coordinates.

Held DOFs (``swim.yaml body_dofs``): a rigid-body DOF left out keeps its initial velocity
(its acceleration is held at 0): 0 for sway and yaw, the initial speed for surge. All three
held with the initial speed U is the clamped fish towed at U. A step may also hold the
surge alone (``hold_surge``): the self-propulsion test's towing carriage before it lets the
fish go (``swim.yaml release_time_s``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fishtail_twin.config import ChainConfig, RobotConfig, SwimConfig
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.core.kinematics import LinkKinematics
from fishtail_twin.core.swim.body import ForeBody
from fishtail_twin.core.swim.drag import Drag
from fishtail_twin.errors import SimulationError

__all__ = ["FreeFish", "BodyMotion", "BODY_DOFS", "rotation", "frame_matrix"]

#: The rigid-body DOFs, in the order of Q[0:3].
BODY_DOFS = ("surge", "sway", "yaw")

_J = np.array([[0.0, -1.0], [1.0, 0.0]])  # z x (.) in the plane


def rotation(psi: float) -> np.ndarray:
    """R(psi), (2, 2): body-frame components -> world components."""
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s], [s, c]])


def frame_matrix(psi: float, n: int) -> np.ndarray:
    """P(psi), (n, n): nu = P Qdot (world velocities -> body-frame velocities)."""
    p = np.eye(n)
    p[:2, :2] = rotation(psi).T
    return p


@dataclass(frozen=True)
class BodyMotion:
    """The fore body's motion at one instant: what the water needs besides the links.

    Attributes:
        t: time, s.
        pose: (3,) world x, y (m) of the body-frame origin and the heading psi (rad).
        velocity: (3,) body-frame surge u, sway v (m/s) and yaw rate r (rad/s).
        acceleration: (3,) body-frame components of the origin's inertial acceleration
            (R^T Rddot, m/s^2) and the yaw acceleration (rad/s^2).
    """

    t: float
    pose: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray

    @staticmethod
    def at_rest(t: float) -> BodyMotion:
        """The body held at the world origin (the clamped fish)."""
        z = np.zeros(3)
        return BodyMotion(float(t), z, z.copy(), z.copy())


class _FreeIntegrator(Chain):
    """:class:`Chain`'s time integrators on the free fish's 3 + N coordinates.

    ``Chain.step``, ``state``, the generalized-alpha and midpoint updates and the Newton
    solver are used as they are; the model terms (mass matrix, velocity and drag terms and
    their tangents) are the free fish's (:meth:`FreeFish.terms`). Chain's geometric
    methods (kinematics, statics) do not apply to this object; use :class:`FreeFish`.
    """

    def __init__(self, fish: FreeFish, chain: Chain):  # noqa: D107 (no Chain.__init__)
        n, nj = fish.n, chain.n
        self.robot, self.config, self.n, self.dt = chain.robot, chain.config, n, chain.dt
        self.stiffness = np.zeros((n, n))
        self.stiffness[3:, 3:] = chain.stiffness
        self.damping = np.zeros((n, n))
        self.damping[3:, 3:] = chain.damping
        self.torque_coeffs = np.zeros((n, chain.torque_coeffs.shape[1]))
        self.torque_coeffs[3:] = chain.torque_coeffs
        self.rated_pressure_pa = chain.rated_pressure_pa  # Chain.pressure_torque holds it
        self._warned_above_rated = False
        self._fish = fish
        assert nj == n - 3

    def dynamics_terms(self, q, qd, y):
        return self._fish.terms(q, qd, y)

    def mass_matrix(self, q):
        return self._fish.terms(q, np.zeros(self.n), np.zeros(self.n))[0]

    def velocity_terms(self, q, qd):
        return self._fish.terms(q, qd, np.zeros(self.n))[1]


class FreeFish:
    """The free-swimming fish as one multibody system (see the module docstring).

    Args:
        robot: geometry and materials, incl. the fore body's ``fore_body_*``.
        chain: the tail's springs, dampers, pressure torque, time step and integrator.
        swim: free DOFs and drag coefficients.
        drag: the viscous drag model (built from ``robot`` and ``swim`` if None).

    Attributes:
        n: 3 + N coordinates.  chain: the tail (:class:`Chain`).  drag: :class:`Drag`.
        fore: the fore body's mass properties.  free: (3,) bool, which body DOFs move.
    """

    def __init__(
        self, robot: RobotConfig, chain: ChainConfig, swim: SwimConfig, drag: Drag | None = None
    ):
        self.chain = Chain(robot, chain)
        self.robot = robot
        nj = self.chain.n
        self.n = nj + 3
        self.dt = self.chain.dt
        self.fore = ForeBody(
            robot.fore_body_mass_kg, robot.fore_body_com_x_m, robot.fore_body_inertia_kg_m2
        )
        self.drag = drag if drag is not None else Drag(robot, swim)
        self.free = np.array([d in swim.body_dofs for d in BODY_DOFS])
        self._active = self.free.copy()  # the DOFs free in the step being taken
        inertia = self.chain.inertia
        self.masses = np.concatenate([[self.fore.mass_kg], inertia.mass])
        self.total_mass = float(self.masses.sum())
        b = np.zeros((nj + 1, nj + 1))  # B of the module docstring
        b[0, 0] = self.fore.com_x_m
        b[1:, 1:] = np.tril(np.tile(-self.chain.lengths, (nj, 1)), -1)
        b[1 + np.arange(nj), 1 + np.arange(nj)] = inertia.com_x
        self._b = b
        self._c = b.T @ (self.masses[:, None] * b)
        self._s = b.T @ self.masses
        self._i = np.concatenate([[self.fore.inertia_kg_m2], inertia.inertia_com])
        self._g = np.zeros((self.n, self.n))
        self._g[:2, :2] = np.eye(2)
        self._g[2:, 2:] = np.tril(np.ones((nj + 1, nj + 1)))
        self._integrator = _FreeIntegrator(self, self.chain)

    # ------------------------------------------------------------------ model terms
    def terms(self, q, qd, y):
        """M(Q), g = M y + h(Q, Qdot) - Q_drag and the tangents dg/dQ, dg/dQdot.

        The analytic tangents of the module docstring's equations (in z, then
        G^T (.) G), the drag's through nu = P(psi) Qdot; a held DOF's row is y_i = 0.
        """
        n, g_map = self.n, self._g
        z, w, yz = g_map @ q, g_map @ qd, g_map @ y
        th, wt, yt, y_r = z[2:], w[2:], yz[2:], yz[:2]
        diff = th[:, None] - th[None, :]
        cc = self._c * np.cos(diff)
        cs = self._c * np.sin(diff)
        u = np.stack([np.cos(th), np.sin(th)], axis=1)  # (N+1, 2)
        du = np.stack([-np.sin(th), np.cos(th)], axis=1)
        s, w2 = self._s, wt * wt
        m_z = np.zeros((n, n))
        m_z[:2, :2] = self.total_mass * np.eye(2)
        m_z[2:, :2] = s[:, None] * du
        m_z[:2, 2:] = m_z[2:, :2].T
        m_z[2:, 2:] = cc + np.diag(self._i)
        g_z = np.empty(n)
        g_z[:2] = self.total_mass * y_r + (s * yt) @ du - (s * w2) @ u
        g_z[2:] = (s[:, None] * du) @ y_r + (cc + np.diag(self._i)) @ yt + cs @ w2
        d_z = np.zeros((n, n))
        d_z[:2, 2:] = (-(s * yt)[:, None] * u - (s * w2)[:, None] * du).T
        d_th = cs * yt[None, :] - cc * w2[None, :]
        d_th[np.diag_indices(th.size)] += -cs @ yt + cc @ w2 - s * (u @ y_r)
        d_z[2:, 2:] = d_th
        v_z = np.zeros((n, n))
        v_z[:2, 2:] = (-2.0 * (s * wt)[:, None] * u).T
        v_z[2:, 2:] = 2.0 * cs * wt[None, :]
        gt = g_map.T
        mass, g, g_q, g_v = gt @ m_z @ g_map, gt @ g_z, gt @ d_z @ g_map, gt @ v_z @ g_map
        self._add_drag(q, qd, g, g_q, g_v)
        for i in np.flatnonzero(~self._active):
            mass[i] = 0.0
            mass[i, i] = 1.0
            g[i] = y[i]
            g_q[i] = 0.0
            g_v[i] = 0.0
        return mass, g, g_q, g_v

    def _add_drag(self, q, qd, g, g_q, g_v) -> None:
        """g -= Q_drag (world generalized drag force) and its tangents (module docs)."""
        rot = rotation(float(q[2]))
        drot = rot @ _J  # dR/dpsi
        vel = qd[:2]
        nu = np.concatenate([rot.T @ vel, qd[2:3]])
        f, jac = self.drag.force(nu)
        dnu_dpsi = drot.T @ vel
        g[:2] -= rot @ f[:2]
        g[2] -= f[2]
        g_q[:2, 2] -= drot @ f[:2] + rot @ (jac[:2, :2] @ dnu_dpsi)
        g_q[2, 2] -= float(jac[2, :2] @ dnu_dpsi)
        g_v[:2, :2] -= rot @ jac[:2, :2] @ rot.T
        g_v[:2, 2] -= rot @ jac[:2, 2]
        g_v[2, :2] -= jac[2, :2] @ rot.T
        g_v[2, 2] -= jac[2, 2]

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """Structural mass matrix M(Q), (n, n) (rows of held DOFs replaced by identity)."""
        return self._integrator.mass_matrix(np.asarray(q, dtype=float))

    def kinetic_energy(self, state: ChainState) -> float:
        """Kinetic energy of fore body and links, 1/2 Qdot^T M_Q Qdot, J (all DOFs)."""
        z, w = self._g @ state.q, self._g @ state.qd
        th, wt = z[2:], w[2:]
        du = np.stack([-np.sin(th), np.cos(th)], axis=1)
        rd = w[:2]
        c = self._c * np.cos(th[:, None] - th[None, :]) + np.diag(self._i)
        return float(
            0.5 * self.total_mass * rd @ rd + rd @ ((self._s * wt) @ du) + 0.5 * wt @ c @ wt
        )

    def momentum(self, state: ChainState) -> np.ndarray:
        """(p_x, p_y, L_z): the world linear momentum (kg*m/s) of fore body and links and
        their angular momentum about the world origin, sum m (r x v)_z + I omega
        (kg*m^2/s)."""
        z, w = self._g @ state.q, self._g @ state.qd
        th, wt = z[2:], w[2:]
        u = np.stack([np.cos(th), np.sin(th)], axis=1)
        du = np.stack([-np.sin(th), np.cos(th)], axis=1)
        pos = z[:2] + self._b @ u  # (N+1, 2) centres
        vel = w[:2] + self._b @ (du * wt[:, None])
        p = self.masses @ vel
        ang = float(
            (self.masses * (pos[:, 0] * vel[:, 1] - pos[:, 1] * vel[:, 0])).sum() + self._i @ wt
        )
        return np.array([p[0], p[1], ang])

    # ------------------------------------------------------------------ states and steps
    def initial_state(
        self, t: float = 0.0, speed_m_s: float = 0.0, hold_surge: bool = False
    ) -> ChainState:
        """At the world origin, heading +x, tail straight, surging at ``speed_m_s``."""
        z = np.zeros(self.n)
        qd = z.copy()
        qd[0] = float(speed_m_s)
        self._active = self._mask(hold_surge)
        return self._integrator.state(float(t), z, qd)

    def _mask(self, hold_surge: bool) -> np.ndarray:
        active = self.free.copy()
        if hold_surge:
            active[0] = False
        return active

    def state(self, t, q, qd, pressure_pa=0.0, q_ext=None, added_mass=None) -> ChainState:
        """A consistent state at (Q, Qdot): Qddot from the equations of motion."""
        q_ext, added_mass = self._hold(q_ext, added_mass)
        return self._integrator.state(t, q, qd, pressure_pa, q_ext, added_mass)

    def _hold(self, q_ext, added_mass):
        """Loads and added mass without the rows and columns of held DOFs."""
        held = np.flatnonzero(~self._active)
        if not held.size:
            return q_ext, added_mass
        if q_ext is not None:
            q_ext = np.array(q_ext, dtype=float)
            q_ext[held] = 0.0
        if added_mass is not None:
            added_mass = np.array(added_mass, dtype=float)
            added_mass[held, :] = 0.0
            added_mass[:, held] = 0.0
        return q_ext, added_mass

    def step(
        self,
        state: ChainState,
        pressure_pa: float,
        q_ext: np.ndarray | None = None,
        added_mass: np.ndarray | None = None,
        dt: float | None = None,
        hold_surge: bool = False,
    ) -> ChainState:
        """Advance one step (the chain's integrator on all coordinates).

        Args:
            state: at t_k.
            pressure_pa: pump pressure at t_{k+1}, Pa.
            q_ext: generalized external forces in Q (world forces on X, Y; N*m on psi, q).
            added_mass: M_a in Q coordinates, (n, n), held over the step.
            dt: step, s (default the chain's).
            hold_surge: hold the surge at its velocity over this step (towed, before a
                self-propulsion release), whatever ``swim.yaml body_dofs`` says.
        """
        self._active = self._mask(hold_surge)
        q_ext, added_mass = self._hold(q_ext, added_mass)
        new = self._integrator.step(state, pressure_pa, q_ext, added_mass, dt)
        _check_state(new)
        return new

    # ------------------------------------------------------------------ what the water sees
    def link_kinematics(self, state: ChainState) -> LinkKinematics:
        """The links in the body frame (their motion relative to the fore body)."""
        s = state
        return self.chain.kinematics(
            ChainState(s.t, s.q[3:], s.qd[3:], s.qdd[3:], s.acc_aux[3:], s.force[3:])
        )

    def body_motion(self, state: ChainState) -> BodyMotion:
        """Pose (world), velocity and acceleration (body frame) of the fore body."""
        psi = float(state.q[2])
        rt = rotation(psi).T
        vel = np.concatenate([rt @ state.qd[:2], state.qd[2:3]])
        acc = np.concatenate([rt @ state.qdd[:2], state.qdd[2:3]])
        return BodyMotion(state.t, state.q[:3].copy(), vel, acc)

    def to_world(self, state: ChainState, points_xy: np.ndarray) -> np.ndarray:
        """Body-frame points (M, 2) at ``state`` in world coordinates (M, 2), m."""
        rot = rotation(float(state.q[2]))
        return state.q[:2] + np.asarray(points_xy, dtype=float) @ rot.T

    def added_mass_in_q(self, added_mass_nu: np.ndarray, psi: float) -> np.ndarray:
        """M_a in Q coordinates from M_a in nu: P(psi)^T M_a P(psi)."""
        p = frame_matrix(psi, self.n)
        return p.T @ added_mass_nu @ p


def _check_state(state: ChainState) -> None:
    """Stop a diverging run, naming the quantity and the time."""
    t = state.t
    for name, v in (("position", state.q), ("velocity", state.qd), ("acceleration", state.qdd)):
        if not np.all(np.isfinite(v)):
            raise SimulationError(f"free fish {name} became non-finite at t = {t:.6f} s")
    angle = float(np.max(np.abs(state.q[3:])))
    if angle > math.pi:
        raise SimulationError(f"free fish diverged at t = {t:.6f} s: joint angle {angle:.3g} rad")
