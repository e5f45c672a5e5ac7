"""The panel method on the fish: :class:`FishHydro`, a :class:`~.loads.HydroModel`.

API (used by the coupled twin, the ROS hydro node and the plots)::

    water = FishHydro(robot, hydro)          # RobotConfig, HydroConfig; density="default"|"fine"
    loads = water.step(kin)                   # LinkKinematics at t -> HydroLoads at t
    water.added_mass()                        # (N, N) M_a of the last step, kg*m^2
    water.panel_vertices()                    # (Np, 4, 3) body panel corners now, m
    water.wake_vertices()                     # (Nw, 4, 3) wake panel corners, m
    water.wake_strengths()                    # (Nw,) wake doublet strengths, m^2/s
    water.result                              # last HydroResult (pressures, strengths, ...)

``step`` advances the wake from the previous call's time to ``kin.t`` (which must increase;
calling it again with the *same* t re-solves that step from the state before it, so a
caller may retry a step). The object holds only plain arrays and deep-copies cheaply
(the strong coupling copies it per sub-iteration).

Loads (body frame, SI; see :class:`~.loads.HydroLoads`): panel forces f_P = -(p - p_inf) n A
from the unsteady Bernoulli pressure (:mod:`.solver`); ``joint_torques`` Q_j =
sum_P J_j(P) . f_P = sum over panels outboard of joint j of z . ((r_P - r_j) x f_P) (J the
panel's mean corner Jacobian, which is exactly z x (r_P - r_j) on rigid panels and half of
it for the blended joint rings, see :mod:`.geometry`); ``link_forces``/``link_moments``
(about each link's joint; the fin counts with the last link); ``force``/``moment`` over the
whole fish incl. the fixed fore body (moment about the origin, joint 1); ``power`` =
-sum_P f_P . V_P, the rate of work of the fish on the water. ``joint_torques`` is the full
load: its added-mass part, -M_a qdd, enters through dmu/dt (backward difference).
"""

from __future__ import annotations

import numpy as np

from fishtail_twin.config import HydroConfig, RobotConfig
from fishtail_twin.core.hydro.fish_geometry import FishMeshKinematics, fish_mesh
from fishtail_twin.core.hydro.loads import HydroLoads
from fishtail_twin.core.hydro.solver import HydroResult, PanelSolver, StepInput, backward_rate
from fishtail_twin.core.hydro.surface_loads import cross_rows
from fishtail_twin.core.hydro.threads import set_solver_threads
from fishtail_twin.core.hydro.wake import WakeState, wake_corners
from fishtail_twin.core.kinematics import LinkKinematics
from fishtail_twin.errors import HydroError

__all__ = ["FishHydro", "check_kinematics", "loads_from_result"]

_KIN_FIELDS = ("q", "qd", "qdd", "joint_xy", "joint_vel", "angle", "omega")


def check_kinematics(kin: LinkKinematics, n_links: int) -> None:
    """Raise HydroError naming the first non-finite or mis-shaped kinematic input."""
    if not np.isfinite(kin.t):
        raise HydroError(f"kinematics: time t is not finite ({kin.t!r})")
    for name in _KIN_FIELDS:
        value = np.asarray(getattr(kin, name), dtype=float)
        if value.shape[0] != n_links:
            raise HydroError(f"kinematics: {name} has {value.shape[0]} links, expected {n_links}")
        bad = ~np.isfinite(value)
        if bad.any():
            idx = np.argwhere(bad)[0].tolist()
            raise HydroError(f"kinematics: non-finite {name}{idx} at t = {kin.t}")


def loads_from_result(
    res: HydroResult,
    kin: LinkKinematics,
    panel_link: np.ndarray,
    added_mass: np.ndarray,
    added_mass_acceleration: np.ndarray | None = None,
) -> HydroLoads:
    """Integrate the panel forces of ``res`` into :class:`HydroLoads` (see module docs)."""
    n = kin.n
    # load points: thick panels (pressure), lattice rings (unsteady term) at their
    # centroids, and the lattice's bound segments (vortex force) at their midpoints
    f = np.concatenate([res.force, res.seg_force])
    at = np.concatenate([res.centers, res.seg_center])
    owner = np.concatenate([panel_link, panel_link[res.seg_panel]])
    joints = np.zeros((n, 3))
    joints[:, :2] = kin.joint_xy
    on = owner >= 0  # the fore body (-1) is no link's
    o, f_on = owner[on], f[on]
    m_on = cross_rows(at[on] - joints[o], f_on)  # about each point's own link's joint
    link_forces = np.stack([np.bincount(o, f_on[:, k], minlength=n) for k in range(3)], 1)
    link_moments = np.stack([np.bincount(o, m_on[:, k], minlength=n) for k in range(3)], 1)
    if res.panel_jacobian is None or res.seg_jacobian is None:
        raise HydroError("link loads need a step solved with the links' Jacobian")
    q = np.einsum("pkj,pk->j", res.panel_jacobian, res.force)
    q += np.einsum("pkj,pk->j", res.seg_jacobian, res.seg_force)
    power = res.power()
    return HydroLoads(
        t=float(kin.t),
        joint_torques=q,
        added_mass=added_mass,
        force=res.total_force(),
        moment=res.moment(np.zeros(3)),
        link_forces=link_forces,
        link_moments=link_moments,
        power=power,
        added_mass_acceleration=added_mass_acceleration,
    )


class FishHydro:
    """Unsteady panel method around the fish, stepped by the link kinematics.

    Args:
        robot: fish geometry and water properties.
        hydro: panel counts, wake and core parameters, towing speed U (free stream
            (-U, 0, 0) in the body frame).
        density: mesh density, "default" (live twin) or "fine" (convergence).
        mirror: the solver's mirror symmetry (:class:`~.solver.PanelSolver`; default: on,
            as the fish is symmetric about z = 0 and bends in that plane).
    """

    def __init__(
        self,
        robot: RobotConfig,
        hydro: HydroConfig,
        density: str = "default",
        mirror: bool | None = None,
    ) -> None:
        self.robot = robot
        self.hydro = hydro
        set_solver_threads(hydro.threads)
        self.geometry: FishMeshKinematics = fish_mesh(robot, hydro, density)
        self.solver = PanelSolver(
            self.geometry.mesh,
            rho=robot.water_density_kg_m3,
            free_stream=(-hydro.free_stream_speed_m_s, 0.0, 0.0),
            far_field_ratio=hydro.far_field_ratio,
            free_wake=hydro.free_wake,
            wake_max_rows=hydro.wake_max_rows,
            wake_fade_rows=hydro.wake_fade_rows,
            core_radius=hydro.vortex_core_initial_radius_m,
            core_alpha=hydro.vortex_core_alpha,
            core_a1=hydro.vortex_core_a1,
            nu=robot.water_kinematic_viscosity_m2_s,
            rigid_groups=self.geometry.rigid_groups(),
            smoothing=hydro.wake_body_smoothing_m,
            shed_fraction=hydro.shed_fraction,
            mirror=mirror,
        )
        self.wake: WakeState | None = None
        self._wake_before: WakeState | None = None
        # (t, qd) of the last two steps, newest first, and that list before the last step
        self._qd_history: list[tuple[float, np.ndarray]] = []
        self._qd_history_before: list[tuple[float, np.ndarray]] = []
        self.result: HydroResult | None = None
        self._vertices = self.geometry.mesh.vertices

    @property
    def n_panels(self) -> int:
        """Number of body panels."""
        return self.geometry.mesh.n_panels

    def step(self, kin: LinkKinematics) -> HydroLoads:
        """Solve the water at ``kin.t`` with the tail at ``kin`` and return the loads."""
        check_kinematics(kin, self.geometry.n_links)
        previous = self.wake
        if previous is not None and kin.t == previous.t:
            previous = self._wake_before  # retry of the same step
        history = self._qd_history
        if previous is not self.wake:
            history = self._qd_history_before  # the retry's history
        pos, vel, jac = self.geometry.pose(kin)
        res = self.solver.solve(StepInput(float(kin.t), pos, vel, jac), previous)
        # dmu/dt is a backward difference, so the added-mass reaction in the loads is
        # -M_a times the same backward difference of qd (HydroLoads convention).
        qdd_seen = backward_rate(np.asarray(kin.qd, float), float(kin.t), history)
        assert res.added_mass is not None  # the step carries the links' Jacobian
        loads = loads_from_result(res, kin, self.geometry.panel_link, res.added_mass, qdd_seen)
        self._qd_history_before = history
        self._qd_history = [(float(kin.t), np.array(kin.qd, float))] + history[:1]
        self._wake_before, self.wake, self.result = previous, res.wake, res
        self._vertices = pos
        return loads

    def added_mass(self) -> np.ndarray:
        """Added-mass matrix (N, N) in joint coordinates at the last step, kg*m^2."""
        if self.result is None:
            raise HydroError("added_mass() needs a step first")
        assert self.result.added_mass is not None  # every step carries the Jacobian
        return self.result.added_mass

    def panel_vertices(self) -> np.ndarray:
        """(Np, 4, 3) body panel corners at the last pose (rest pose before a step), m."""
        return self.geometry.mesh.corners(self._vertices)

    def panel_pressures(self) -> np.ndarray:
        """(Np,) p - p_inf on each body panel at the last step, Pa (zeros before a step),
        matching :meth:`panel_vertices`."""
        if self.result is None:
            return np.zeros(self.n_panels)
        return self.result.pressure.copy()

    def wake_vertices(self) -> np.ndarray:
        """(Nw, 4, 3) wake panel corners (row-major: newest row first), m."""
        if self.wake is None or self.wake.n_rows == 0:
            return np.zeros((0, 4, 3))
        return wake_corners(self.wake.lines)

    def wake_strengths(self) -> np.ndarray:
        """(Nw,) wake doublet strengths, m^2/s, matching :meth:`wake_vertices`."""
        if self.wake is None:
            return np.zeros(0)
        return self.wake.mu.ravel().copy()
