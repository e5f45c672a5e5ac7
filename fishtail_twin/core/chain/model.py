"""Planar chain of N rigid bars on torsional springs: the structural model of the tail.

Model: the 4-bar / 4-spring reduction of the FE tail of Nguyen et al., *An Integrated
Simulation Approach to Study the Propulsion Mechanism of a Biomimetic Fishtail*:

* N rigid bars on revolute joints about +z; joint i carries a torsional spring k_i and a
  damper d_i acting on the relative angle q_i. The rigid caudal fin plate rides on bar N.
* Frames, signs and the link layout are those of :mod:`fishtail_twin.core.kinematics`:
  body frame +x to the nose, +y left, +z up; phi_i = q_1 + ... + q_i; bar i spans
  x_local in [-L_i, 0]; the fin spans [-L_N - c, -L_N]; positive q swings the tail to -y.
* Mass properties (:func:`.inertia.link_inertia`): each bar is a rectangular solid of length L_i,
  height h (``tail_height_m``) and thickness t_i, where t_i is the linearly tapering tail
  thickness (root -> tip) evaluated at the bar's mid-length, with the silicone density.
  Its centre of mass is at x_local = -L_i / 2 and its inertia about +z through the centre
  is m (L_i^2 + t_i^2) / 12. The fin is a rectangular plate chord c x span s x thickness
  t_f of the same silicone density (robot.yaml has no separate fin density), centre at
  x_local = -L_N - c / 2, inertia m (c^2 + t_f^2) / 12; it is lumped into link N.
  The chain lies in the horizontal plane of a neutrally buoyant fish: no gravity.

Equations of motion (Lagrange, in joint coordinates; SI units, N*m)::

    (M(q) + M_a) qdd + h(q, qd) + K q + D qd = tau_p(p) + Q_ext

With absolute angles phi = T q (T lower-triangular ones) and the centre of link i at
r_ci = sum_j b_ij u(phi_j), u(phi) = (cos phi, sin phi), b_ij = -L_j (j < i), -d_i
(j = i), 0 (j > i), the kinetic energy is
T = 1/2 sum_jk C_jk cos(phi_j - phi_k) phidot_j phidot_k + 1/2 sum_j I_j phidot_j^2 with
C = B^T diag(m) B (I_j about the centre of link j), and Lagrange's equations
d/dt dT/dphidot - dT/dphi = Q_phi give (our derivation; tested against the link kinetic
energy in tests/core/test_chain.py)::

    M_phi[j, k] = C[j, k] cos(phi_j - phi_k) + delta_jk I_j
    h_phi[j]    = sum_k C[j, k] sin(phi_j - phi_k) phidot_k^2
    M = T^T M_phi T,   h = T^T h_phi

K = diag(k), D = diag(d). The pressure torque is odd in p,
tau_i(p) = sign(p) sum_k c_ik |p|^(k+1) (``ChainConfig.torque_coeffs``) for |p| up to
``ChainConfig.rated_pressure_pa`` and held at its value there beyond (the polynomial of
a calibrated chain is a fit to an FE table that ends there). Q_ext are
generalized forces from outside (hydro), from :meth:`Chain.generalized_forces` by virtual
work. M_a is an optional added-mass matrix (joint coordinates, kg*m^2) held constant over
a step.

Time integration (generalized-alpha, implicit midpoint, Newton): :mod:`.integrators`.

Size: about 430 lines, of which this derivation is 45; the rest is one class whose model
terms, kinematics and statics share its precomputed matrices (mass properties:
:mod:`.inertia`, time stepping: :mod:`.integrators`).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from fishtail_twin.config import ChainConfig, RobotConfig
from fishtail_twin.core.chain import _kernels
from fishtail_twin.core.chain.inertia import LinkInertia, bar_mid_thickness, link_inertia
from fishtail_twin.core.chain.integrators import generalized_alpha_step, midpoint_step
from fishtail_twin.core.kinematics import LinkKinematics
from fishtail_twin.errors import ConfigError, InputError, SimulationError

_LOG = logging.getLogger(__name__)

__all__ = ["ChainState", "Chain", "LinkInertia", "link_inertia", "bar_mid_thickness"]

_STATICS_TOL_RAD = 1e-12


@dataclass(frozen=True)
class ChainState:
    """State of the chain at time t (joint coordinates, rad, rad/s, rad/s^2).

    Attributes:
        t: time, s.
        q, qd, qdd: joint angles, rates and accelerations, (N,).
        acc_aux: the generalized-alpha acceleration-like variable a, (N,) (equal to qdd
            for the midpoint rule and at a consistent start).
        force: generalized load tau_p + Q_ext applied at t, (N,), N*m (the midpoint rule
            averages it with the next step's).
    """

    t: float
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    acc_aux: np.ndarray
    force: np.ndarray


def _finite(name: str, value, shape: tuple[int, ...], error=InputError) -> np.ndarray:
    """``value`` as a float array of ``shape``, or ``error`` naming ``name``."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise error(f"{name}: expected numbers of shape {shape}, got {value!r}") from None
    if arr.shape != shape:
        raise error(f"{name}: expected shape {shape}, got {arr.shape}")
    if not np.isfinite(arr).all():
        raise error(f"{name}: expected finite values, got {arr.tolist()}")
    return arr


class Chain:
    """The bar-spring chain: mass matrix, loads, time step, kinematics, statics.

    Args:
        robot: geometry and materials.
        chain: springs, dampers, pressure-torque polynomial, time step and integrator.
        inertia: link mass properties to use instead of :func:`link_inertia` (e.g. the
            FE mesh's, :func:`fishtail_twin.fe.modes.fe_link_inertia`).

    Attributes:
        n: number of joints (= links).
        dt: configured time step, s.
        lengths: bar lengths L_i, (n,), m.
        inertia: mass properties of the links (:class:`LinkInertia`).
        stiffness: K = diag(k), (n, n), N*m/rad.
        damping: D = diag(d), (n, n), N*m*s/rad.
        torque_coeffs: pressure-torque coefficients c, (n, order), N*m/Pa^m.

    Raises:
        ConfigError: if the chain and the robot disagree on the number of joints.
    """

    def __init__(self, robot: RobotConfig, chain: ChainConfig, inertia: LinkInertia | None = None):
        if chain.n_joints != robot.n_links:
            raise ConfigError(
                f"expected n_joints = robot n_links = {robot.n_links}, got {chain.n_joints}",
                key="n_joints",
            )
        self.robot = robot
        self.config = chain
        self.n: int = chain.n_joints
        self.dt: float = chain.dt_s
        self.lengths = np.asarray(robot.link_length_m, dtype=float)
        self.inertia = link_inertia(robot) if inertia is None else inertia
        self.stiffness = np.diag(np.asarray(chain.stiffness_nm_per_rad, dtype=float))
        self.damping = np.diag(np.asarray(chain.damping_nms_per_rad, dtype=float))
        self.torque_coeffs = np.asarray(chain.torque_coeffs, dtype=float)
        self.rated_pressure_pa = float(chain.rated_pressure_pa)
        self._warned_above_rated = False
        n = self.n
        b = np.tril(np.tile(-self.lengths, (n, 1)), -1)
        b[np.arange(n), np.arange(n)] = self.inertia.com_x
        self._c = b.T @ (self.inertia.mass[:, None] * b)
        self._t = np.tril(np.ones((n, n)))

    # ------------------------------------------------------------------ model terms
    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """Structural mass matrix M(q) in joint coordinates, (n, n), kg*m^2."""
        phi = self._t @ np.asarray(q, dtype=float)
        m_phi = self._c * np.cos(phi[:, None] - phi[None, :]) + np.diag(self.inertia.inertia_com)
        return self._t.T @ m_phi @ self._t

    def velocity_terms(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Centripetal/Coriolis generalized forces h(q, qd), (n,), N*m."""
        phi = self._t @ np.asarray(q, dtype=float)
        w = self._t @ np.asarray(qd, dtype=float)
        h_phi = (self._c * np.sin(phi[:, None] - phi[None, :])) @ (w * w)
        return self._t.T @ h_phi

    def pressure_torque(self, p: float) -> np.ndarray:
        """tau_p(p) = sign(p) sum_k c_ik |p|^(k+1), (n,), N*m; p in Pa. Beyond
        ``rated_pressure_pa`` the torque is held at its value there (one warning per chain):
        the polynomial is not extrapolated past the data it was fitted to."""
        p = float(p)
        a = abs(p)
        if a > self.rated_pressure_pa:
            if not self._warned_above_rated:
                self._warned_above_rated = True
                _LOG.warning(
                    "pressure %.6g Pa is above the chain's rated %.6g Pa (chain.yaml "
                    "rated_pressure_pa): the pressure torque is held at its rated value",
                    p,
                    self.rated_pressure_pa,
                )
            a = self.rated_pressure_pa
        powers = a ** np.arange(1, self.torque_coeffs.shape[1] + 1)
        return (
            math.copysign(1.0, p) * (self.torque_coeffs @ powers) if p != 0.0 else np.zeros(self.n)
        )

    def _rhs(self, q, qd, force):
        return force - self.velocity_terms(q, qd) - self.stiffness @ q - self.damping @ qd

    def acceleration(self, q, qd, force, added_mass) -> np.ndarray:
        """qdd from the EOM at (q, qd) under the generalized load and added mass."""
        return np.linalg.solve(self.mass_matrix(q) + added_mass, self._rhs(q, qd, force))

    def energy(self, state: ChainState, added_mass: np.ndarray | None = None) -> float:
        """Kinetic (structure, plus ``added_mass`` if given) plus spring energy, J."""
        m = self.mass_matrix(state.q)
        if added_mass is not None:
            m = m + added_mass
        return float(0.5 * state.qd @ m @ state.qd + 0.5 * state.q @ self.stiffness @ state.q)

    # ------------------------------------------------------------------ states
    def state(
        self,
        t: float,
        q,
        qd,
        pressure_pa: float = 0.0,
        q_ext: np.ndarray | None = None,
        added_mass: np.ndarray | None = None,
    ) -> ChainState:
        """A consistent state at (q, qd): qdd from the EOM under the given loads."""
        n = self.n
        q = _finite("q", q, (n,))
        qd = _finite("qd", qd, (n,))
        force = self._load(pressure_pa, q_ext)
        m_a = self._added(added_mass)
        qdd = self.acceleration(q, qd, force, m_a)
        return ChainState(float(t), q, qd, qdd, qdd.copy(), force)

    def initial_state(self, t: float = 0.0) -> ChainState:
        """At rest, q = 0, no load."""
        z = np.zeros(self.n)
        return ChainState(float(t), z, z.copy(), z.copy(), z.copy(), z.copy())

    def _load(self, pressure_pa, q_ext) -> np.ndarray:
        try:
            p = float(pressure_pa)
        except (TypeError, ValueError):
            raise InputError(f"pressure_pa: expected a number, got {pressure_pa!r}") from None
        if not math.isfinite(p):
            raise InputError(f"pressure_pa: expected a finite pressure, got {p!r}")
        force = self.pressure_torque(p)
        if q_ext is not None:
            force = force + _finite("q_ext", q_ext, (self.n,))
        return force

    def _added(self, added_mass) -> np.ndarray:
        if added_mass is None:
            return np.zeros((self.n, self.n))
        return _finite("added_mass", added_mass, (self.n, self.n))

    # ------------------------------------------------------------------ time step
    def step(
        self,
        state: ChainState,
        pressure_pa: float,
        q_ext: np.ndarray | None = None,
        added_mass: np.ndarray | None = None,
        dt: float | None = None,
    ) -> ChainState:
        """Advance from state.t to state.t + dt.

        Args:
            state: state at t_n.
            pressure_pa: chamber pressure at t_{n+1}, Pa.
            q_ext: external generalized forces at t_{n+1}, (n,), N*m (e.g. lagged hydro).
            added_mass: added-mass matrix M_a held over the step, (n, n), kg*m^2.
            dt: step, s (default the configured ``dt_s``).

        Raises:
            InputError: for a non-finite or wrongly shaped input.
            SimulationError: if Newton fails or the new state is not finite.
        """
        h = self.dt if dt is None else float(dt)
        if not (math.isfinite(h) and h > 0.0):
            raise InputError(f"dt: expected a finite step > 0 s, got {dt!r}")
        force = self._load(pressure_pa, q_ext)
        m_a = self._added(added_mass)
        t1 = state.t + h
        # a diverging step is detected and reported below, not by NumPy warnings
        with np.errstate(over="ignore", invalid="ignore"):
            if self.config.integrator == "midpoint":
                q1, v1, a1, aux1 = midpoint_step(self, state, force, m_a, h, t1)
            else:
                q1, v1, a1, aux1 = generalized_alpha_step(self, state, force, m_a, h, t1)
        for name, v in (("q", q1), ("qd", v1), ("qdd", a1)):
            if not np.isfinite(v).all():
                raise SimulationError(f"chain {name} became non-finite at t = {t1:.6f} s")
        return ChainState(t1, q1, v1, a1, aux1, force)

    def dynamics_terms(
        self, q: np.ndarray, qd: np.ndarray, y: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """M(q), g = M(q) y + h(q, qd) and its tangents dg/dq, dg/dqd (for Newton).

        In absolute angles, with C_c = C cos(phi_j - phi_k), C_s = C sin(phi_j - phi_k),
        y_phi = T y and w = T qd: (M_phi y_phi)_j = sum_k C_c,jk y_k + I_j y_j and
        h_phi,j = sum_k C_s,jk w_k^2, so d/dphi_l gives
        delta_jl sum_k (-C_s,jk y_k + C_c,jk w_k^2) + C_s,jl y_l - C_c,jl w_l^2, and
        dh_phi/dw_l = 2 C_s,jl w_l; joint coordinates follow by T^T (.) T. Evaluated by
        the compiled :func:`._kernels.dynamics_terms`.

        Returns:
            (M (n, n), g (n,), dg/dq (n, n), dg/dqd (n, n)).
        """
        n = self.n
        out = np.empty((n, n)), np.empty(n), np.empty((n, n)), np.empty((n, n))
        _kernels.dynamics_terms(
            self._c,
            self.inertia.inertia_com,
            np.asarray(q, dtype=float),
            np.asarray(qd, dtype=float),
            np.asarray(y, dtype=float),
            *out,
        )
        return out

    def compiled_terms(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(C, I_com): the arrays of the compiled model terms
        (:func:`.integrators.generalized_alpha_step` uses them), or None for a subclass
        that brings its own :meth:`dynamics_terms` (which the integrators then call)."""
        if type(self).dynamics_terms is not Chain.dynamics_terms:
            return None
        return self._c, self.inertia.inertia_com

    # ------------------------------------------------------------------ kinematics
    def joint_positions(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Absolute link angles phi (n,), rad, and the joint positions (n + 1, 2), m, body
        frame; row i is joint i (origin of link i), the last row the end of bar N."""
        z = np.zeros(self.n)
        phi, _, _, r, _, _, _, _ = self._links(np.asarray(q, dtype=float), z, z)
        return phi, r

    def _links(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> tuple:
        arm = self.lengths[-1] + self.robot.fin_chord_m
        return _kernels.link_kinematics(self.lengths, arm, q, qd, qdd)

    def kinematics(self, state: ChainState) -> LinkKinematics:
        """Poses, velocities and accelerations of every link and of the fin tip.

        Joint i+1 = joint i - L_i u(phi_i); its velocity and acceleration are the time
        derivatives, -L_i omega_i u'(phi_i) and -L_i (alpha_i u'(phi_i) - omega_i^2 u(phi_i))
        (compiled: :func:`._kernels.link_kinematics`).
        """
        phi, w, al, r, vel, acc, tip, tip_vel = self._links(state.q, state.qd, state.qdd)
        return LinkKinematics(
            t=state.t,
            q=state.q.copy(),
            qd=state.qd.copy(),
            qdd=state.qdd.copy(),
            joint_xy=r[:-1],
            joint_vel=vel[:-1],
            joint_acc=acc[:-1],
            angle=phi,
            omega=w,
            alpha=al,
            tip_xy=tip,
            tip_vel=tip_vel,
        )

    def generalized_forces(
        self,
        kin: LinkKinematics,
        link_forces: np.ndarray,
        link_moments: np.ndarray,
        joint_torques: np.ndarray | None = None,
    ) -> np.ndarray:
        """Generalized forces of link loads by virtual work, (n,), N*m.

        A virtual rotation dq_j turns links j..N rigidly about joint j, so
        Q_j = sum_{i >= j} z . [(r_i - r_j) x F_i + M_i] + tau_j, with F_i the force on
        link i (taken at its joint r_i) and M_i its moment about r_i.

        Args:
            kin: the pose (only ``joint_xy`` is used).
            link_forces: (n, 2) or (n, 3), N, body frame.
            link_moments: (n,) z-moments or (n, 3), N*m, about each link's joint.
            joint_torques: optional extra torques acting directly on the joints, (n,), N*m.
        """
        n = self.n
        f = np.asarray(link_forces, dtype=float)
        mom = np.asarray(link_moments, dtype=float)
        if f.ndim != 2 or f.shape[0] != n or f.shape[1] not in (2, 3):
            raise InputError(f"link_forces: expected shape ({n}, 2) or ({n}, 3), got {f.shape}")
        if mom.shape not in ((n,), (n, 3)):
            raise InputError(f"link_moments: expected shape ({n},) or ({n}, 3), got {mom.shape}")
        mz = mom if mom.ndim == 1 else mom[:, 2]
        fx, fy = f[:, 0], f[:, 1]
        x, y = kin.joint_xy[:, 0], kin.joint_xy[:, 1]

        def tail_sum(a):
            return np.cumsum(a[::-1])[::-1]

        q = tail_sum(x * fy - y * fx + mz) - x * tail_sum(fy) + y * tail_sum(fx)
        if joint_torques is not None:
            q = q + _finite("joint_torques", joint_torques, (n,))
        if not np.all(np.isfinite(q)):
            raise InputError("generalized_forces: non-finite link loads")
        return q

    # ------------------------------------------------------------------ linear and static
    def natural_frequencies(self, added_mass: np.ndarray | None = None) -> np.ndarray:
        """Undamped natural frequencies linearised about q = 0, ascending, Hz."""
        from scipy.linalg import eigh

        m = self.mass_matrix(np.zeros(self.n)) + self._added(added_mass)
        lam = eigh(self.stiffness, m, eigvals_only=True)
        return np.sqrt(np.maximum(lam, 0.0)) / (2.0 * np.pi)

    def tip_generalized_force(self, q: np.ndarray, tip_force: np.ndarray) -> np.ndarray:
        """Q of a body-frame force applied at the end of bar N, pose q, (n,), N*m."""
        _, r = self.joint_positions(q)
        d = r[-1] - r[:-1]
        return d[:, 0] * tip_force[1] - d[:, 1] * tip_force[0]

    def statics(self, pressure_pa: float = 0.0, tip_force=None) -> np.ndarray:
        """Large-deflection static equilibrium K q = tau_p(p) + Q_tip(q), by Newton.

        Args:
            pressure_pa: chamber pressure, Pa.
            tip_force: body-frame force (2,), N, of fixed direction, applied at the end of
                the last bar (as an FE nodal force at the tail tip). Its moment about each
                joint uses the deformed positions.

        Returns:
            the joint angles q, (n,), rad.
        """
        tau = self._load(pressure_pa, None)
        f = np.zeros(2) if tip_force is None else _finite("tip_force", tip_force, (2,))
        k = self.stiffness
        idx = np.arange(self.n)
        jmax = np.maximum(idx[:, None], idx[None, :])
        q = np.linalg.solve(k, tau + self.tip_generalized_force(np.zeros(self.n), f))
        res = k @ q - tau - self.tip_generalized_force(q, f)
        for _ in range(100):
            _, r = self.joint_positions(q)
            # dQ_j/dq_k = -(r_end - r_max(j,k)) . F (a rotation dq_k moves r_end about r_k)
            jac = k + (r[-1] - r[jmax]) @ f
            dq = np.linalg.solve(jac, -res)
            lam = 1.0
            norm0 = float(np.linalg.norm(res))
            while True:
                trial = q + lam * dq
                res_t = k @ trial - tau - self.tip_generalized_force(trial, f)
                if float(np.linalg.norm(res_t)) < norm0 or lam < 1e-4:
                    break
                lam *= 0.5
            q, res = trial, res_t
            if float(np.max(np.abs(lam * dq))) < _STATICS_TOL_RAD:
                return q
        raise SimulationError(
            f"chain statics did not converge (p = {float(pressure_pa):g} Pa, "
            f"tip force {f.tolist()} N)"
        )
