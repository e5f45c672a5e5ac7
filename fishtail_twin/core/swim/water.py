"""The water around a free-swimming fish: the panel method and the stand-in with the body
in motion, and the loads in the free fish's coordinates (:class:`SwimLoads`).

**Formulation** (Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed., 2001, ch. 13,
§13.1-13.4: an unsteady problem solved in body-fixed axes that move with a velocity
V_0(t) and turn at Omega(t) through fluid at rest at infinity). The panel solver works in
the body frame with no free stream (V_inf = 0) and the perturbation potential of the
*inertial* flow; every surface point gets its full velocity through the still water,
expressed in body axes:

    V_kin(x) = (u, v, 0) + r z x x + v_def(x)

(surge u, sway v, yaw rate r of the fore body, v_def the tail's motion relative to it).
The zero-normal-flow condition is then K&P's n . (grad Phi - V_0 - Omega x r - v_rel) = 0
and the pressure is the unsteady Bernoulli equation in the moving axes,
p_inf - p = rho [dPhi/dt + |grad Phi|^2 / 2 - V_kin . grad Phi] with dPhi/dt taken
following the body point: exactly the solver's equations (:mod:`~fishtail_twin.core.hydro.
surface_loads`) with V_rel = V_kin. For a constant surge U this *is* the towed fish
(V_inf = (-U, 0, 0), V_kin = v_def) term by term; tests/core/swim/test_water.py checks it.

**The wake lives in the world.** Shed rows keep their world positions and move only with
the fluid's own velocity (the inertial grad Phi, which the free wake's convection velocity
is once V_inf = 0; a prescribed wake stays where it was shed). Since the solver stores the
wake in body axes, before each step the previous wake is carried from the old body frame
to the new one by the body's exact rigid displacement (:func:`move_wake`):
x_new = R(psi_1)^T (R(psi_0) x_old + O_0 - O_1), velocities rotated by R(psi_0 - psi_1).
No rotation or frame-acceleration terms are needed in the wake: they belong to the frame,
not to the fluid.

**Added mass.** The solver's added-mass matrix comes from any vertex Jacobian; here it is
d V_kin / d nu for nu = (u, v, r, qdot): columns e_x, e_y, z x x and the tail's joint
columns, so M_a is (3 + N) x (3 + N) from the same influence matrices. Its reaction in the
loads is -M_a times the backward difference of nu (the solver's dmu/dt); the coupling
(:mod:`fishtail_twin.core.swim.twin`) needs the acceleration in inertial components,
alpha = nudot + (-r v, r u, 0, ..), which :class:`SwimLoads` carries.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from fishtail_twin.config import HydroConfig, RobotConfig
from fishtail_twin.core.hydro.fish import FishHydro, check_kinematics, loads_from_result
from fishtail_twin.core.hydro.loads import HydroLoads
from fishtail_twin.core.hydro.solver import StepInput, backward_rate
from fishtail_twin.core.hydro.standin import StandInHydro
from fishtail_twin.core.hydro.wake import WakeState
from fishtail_twin.core.kinematics import LinkKinematics
from fishtail_twin.core.swim.multibody import BodyMotion, rotation
from fishtail_twin.errors import HydroError, InputError

__all__ = ["SwimLoads", "SwimmingHydro", "SwimmingStandIn", "move_wake", "make_swim_water"]


@dataclass(frozen=True)
class SwimLoads(HydroLoads):
    """:class:`HydroLoads` (body frame, the tail's joint parts) plus the loads in the free
    fish's body-frame coordinates nu = (u, v, r, qdot).

    Attributes:
        generalized: (3 + N,) F_x, F_y (N), the yaw moment about the body origin (N*m) and
            the joint torques Q_h (N*m): the full load, incl. -M_a alpha.
        generalized_added_mass: (3 + N, 3 + N) M_a in nu (kg, kg*m, kg*m^2).
        generalized_acceleration: (3 + N,) alpha, the body-frame components of the
            inertial acceleration whose -M_a alpha is inside ``generalized``.
    """

    generalized: np.ndarray | None = None
    generalized_added_mass: np.ndarray | None = None
    generalized_acceleration: np.ndarray | None = None


def _check_body(body: BodyMotion) -> None:
    for name in ("pose", "velocity", "acceleration"):
        v = np.asarray(getattr(body, name), dtype=float)
        if v.shape != (3,) or not np.all(np.isfinite(v)):
            raise HydroError(f"body motion: {name} must be 3 finite numbers, got {v.tolist()}")


def frame_acceleration(nu: np.ndarray) -> np.ndarray:
    """(-r v, r u, 0, ..): what the body frame's rotation adds to nudot to give the
    inertial acceleration's body components (d/dt of R^T Rdot = R^T Rddot - r z x nu_t)."""
    out = np.zeros_like(nu)
    out[0], out[1] = -nu[2] * nu[1], nu[2] * nu[0]
    return out


def move_wake(wake: WakeState, pose_from: np.ndarray, pose_to: np.ndarray) -> WakeState:
    """The wake carried from body frame ``pose_from`` to ``pose_to`` (world x, y, psi).

    Points keep their world position (x_new = R(psi_1)^T (R(psi_0) x + O_0 - O_1)); the
    lines' convection velocities keep their world direction. Strengths, ages and the body
    history are unchanged.
    """
    p0, p1 = np.asarray(pose_from, dtype=float), np.asarray(pose_to, dtype=float)
    turn = rotation(float(p0[2] - p1[2]))  # R(psi_1)^T R(psi_0)
    shift = rotation(float(p1[2])).T @ (p0[:2] - p1[:2])
    lines = wake.lines.copy()
    lines[..., :2] = lines[..., :2] @ turn.T + shift
    vel = wake.line_velocity.copy()
    vel[..., :2] = vel[..., :2] @ turn.T
    return dataclasses.replace(wake, lines=lines, line_velocity=vel)


def _generalized_velocity(kin: LinkKinematics, body: BodyMotion) -> np.ndarray:
    return np.concatenate([np.asarray(body.velocity, dtype=float), np.asarray(kin.qd, float)])


class SwimmingHydro(FishHydro):
    """The panel method around a fish that moves through still water (module docstring).

    ``step(kin)`` alone is the fish held at rest (the clamped fish in still water).

    Args:
        robot: fish geometry and water.
        hydro: panel counts and wake parameters; ``free_stream_speed_m_s`` must be 0 (a
            current is not modelled: the fish's own motion is its only relative flow).
        density: mesh density ("default" or "fine").

    Raises:
        InputError: for a non-zero free stream.
    """

    def __init__(self, robot: RobotConfig, hydro: HydroConfig, density: str = "default"):
        if hydro.free_stream_speed_m_s != 0.0:
            raise InputError(
                "free swimming needs hydro.yaml free_stream_speed_m_s = 0 (the fish's own "
                f"motion is the flow; a current is not modelled), got "
                f"{hydro.free_stream_speed_m_s:g} m/s"
            )
        super().__init__(robot, hydro, density)
        self.pose = np.zeros(3)  # the body frame of the stored wake (world x, y, psi)
        self._pose_before = np.zeros(3)

    def step(self, kin: LinkKinematics, body: BodyMotion | None = None) -> SwimLoads:
        """Solve the water at ``kin.t`` with the tail at ``kin`` and the body at ``body``."""
        body = BodyMotion.at_rest(kin.t) if body is None else body
        check_kinematics(kin, self.geometry.n_links)
        _check_body(body)
        previous, history, pose0 = self.wake, self._qd_history, self.pose
        if previous is not None and kin.t == previous.t:  # a retry of the same step
            previous, history = self._wake_before, self._qd_history_before
            pose0 = self._pose_before
        moved = None if previous is None else move_wake(previous, pose0, body.pose)
        pos, vel, jac_q = self.geometry.pose(kin)
        u, v, r = (float(c) for c in body.velocity)
        vel = vel.copy()
        vel[:, 0] += u - r * pos[:, 1]
        vel[:, 1] += v + r * pos[:, 0]
        jac = np.zeros((pos.shape[0], 3, 3 + jac_q.shape[2]))
        jac[:, 0, 0] = 1.0
        jac[:, 1, 1] = 1.0
        jac[:, 0, 2], jac[:, 1, 2] = -pos[:, 1], pos[:, 0]
        jac[:, :, 3:] = jac_q
        res = self.solver.solve(StepInput(float(kin.t), pos, vel, jac), moved)
        nu = _generalized_velocity(kin, body)
        alpha = backward_rate(nu, float(kin.t), history) + frame_acceleration(nu)
        assert res.added_mass is not None  # the solver computes it from the Jacobian given
        full = loads_from_result(res, kin, self.geometry.panel_link, res.added_mass, alpha)
        loads = _swim_loads(full, alpha)
        self._qd_history_before = history
        self._qd_history = [(float(kin.t), nu)] + history[:1]
        self._wake_before, self.wake, self.result = previous, res.wake, res
        self._pose_before, self.pose = pose0, np.array(body.pose, dtype=float)
        self._vertices = pos
        return loads

    def added_mass(self) -> np.ndarray:
        """Added-mass matrix (N, N) of the joints at the last step, kg*m^2."""
        return super().added_mass()[3:, 3:]


def _swim_loads(full: HydroLoads, alpha: np.ndarray) -> SwimLoads:
    """Split loads computed with the (3 + N)-column Jacobian into the joints' HydroLoads
    and the generalized parts."""
    q = full.joint_torques
    m_a = full.added_mass
    return SwimLoads(
        **{
            **{f.name: getattr(full, f.name) for f in dataclasses.fields(HydroLoads)},
            "joint_torques": q[3:],
            "added_mass": m_a[3:, 3:],
            "added_mass_acceleration": alpha[3:],
        },
        generalized=q,
        generalized_added_mass=m_a,
        generalized_acceleration=alpha,
    )


class SwimmingStandIn(StandInHydro):
    """The strip-theory STAND-IN water (:mod:`fishtail_twin.core.hydro.standin`) with the
    body in motion: the strips see their velocity and acceleration through the still water
    (body axes), and the strip added mass extends to the body DOFs through the Jacobian
    columns e_x, e_y, z x r_P. As in the clamped stand-in, the fore body gets no load.

    Args:
        robot, hydro: as :class:`~fishtail_twin.core.hydro.standin.StandInHydro`;
            ``free_stream_speed_m_s`` must be 0.
    """

    def __init__(self, robot: RobotConfig, hydro: HydroConfig, strips_per_part: int = 8):
        if hydro.free_stream_speed_m_s != 0.0:
            raise InputError(
                "free swimming needs hydro.yaml free_stream_speed_m_s = 0, got "
                f"{hydro.free_stream_speed_m_s:g} m/s"
            )
        super().__init__(robot, hydro, strips_per_part)

    def step(self, kin: LinkKinematics, body: BodyMotion | None = None) -> SwimLoads:
        """Loads at ``kin`` with the body at ``body`` (None: held at rest)."""
        body = BodyMotion.at_rest(kin.t) if body is None else body
        _check_body(body)
        inertial = inertial_kinematics(kin, body)
        loads = super().step(inertial)
        n = kin.n
        li = self._link
        phi = inertial.angle[li]
        u = np.stack([np.cos(phi), np.sin(phi)], axis=1)
        nrm = np.stack([-np.sin(phi), np.cos(phi)], axis=1)
        pos = kin.joint_xy[li] + self._s[:, None] * u
        jac = np.zeros((pos.shape[0], 3 + n, 2))
        jac[:, 0, 0] = jac[:, 1, 1] = 1.0
        jac[:, 2, 0], jac[:, 2, 1] = -pos[:, 1], pos[:, 0]
        for j in range(n):
            rel = pos - kin.joint_xy[j]
            mask = li >= j
            jac[mask, 3 + j, 0] = -rel[mask, 1]
            jac[mask, 3 + j, 1] = rel[mask, 0]
        jn = np.einsum("pjc,pc->pj", jac, nrm)
        m_a = np.einsum("p,pj,pk->jk", self._m * self._ds, jn, jn)
        alpha = np.concatenate([np.asarray(body.acceleration, float), np.asarray(kin.qdd, float)])
        generalized = np.concatenate([loads.force[:2], loads.moment[2:3], loads.joint_torques])
        return SwimLoads(
            **{f.name: getattr(loads, f.name) for f in dataclasses.fields(HydroLoads)},
            generalized=generalized,
            generalized_added_mass=m_a,
            generalized_acceleration=alpha,
        )


def inertial_kinematics(kin: LinkKinematics, body: BodyMotion) -> LinkKinematics:
    """The links' velocities and accelerations through the still water, in body axes.

    A point at body-frame position r moving at v, a relative to the body frame has, in
    body axes, the velocity V + r_z z x r + v and the acceleration
    A + rdot z x r - r_z^2 r + 2 r_z z x v + a (V, A: the origin's; r_z the yaw rate).
    """
    vel_b, acc_b = np.asarray(body.velocity, float), np.asarray(body.acceleration, float)
    r, rdot = vel_b[2], acc_b[2]

    def perp(p):
        return np.stack([-p[..., 1], p[..., 0]], axis=-1)

    xy = kin.joint_xy
    return dataclasses.replace(
        kin,
        joint_vel=vel_b[:2] + r * perp(xy) + kin.joint_vel,
        joint_acc=acc_b[:2]
        + rdot * perp(xy)
        - r * r * xy
        + 2 * r * perp(kin.joint_vel)
        + kin.joint_acc,
        omega=kin.omega + r,
        alpha=kin.alpha + rdot,
        tip_vel=vel_b[:2] + r * perp(kin.tip_xy) + kin.tip_vel,
    )


def make_swim_water(robot: RobotConfig, hydro: HydroConfig, kind: str):
    """The free-swimming water model ``kind`` ("panel" or "standin"), or None ("none")."""
    if kind == "panel":
        return SwimmingHydro(robot, hydro)
    if kind == "standin":
        return SwimmingStandIn(robot, hydro)
    if kind == "none":
        return None
    raise InputError(f"unknown water model {kind!r}; expected panel, standin or none")
