"""The free-swimming twin in one process: pump -> free fish <-> water, in fixed sim time.

It mirrors the clamped twin (:mod:`fishtail_twin.core.twin`) step for step, so that the ROS
dynamics node can step it the same way. Sim time is integer nanoseconds, t_k = k dt_ns.

Step k -> k+1 (the contract a ROS node implements too):

1. p_{k+1} = pump pressure at t_{k+1};
2. loads_k = water.step(kin_k, body_k): the tail's kinematics in the body frame and the
   fore body's motion (:class:`~fishtail_twin.core.swim.multibody.BodyMotion`) at t_k;
3. state_{k+1} = :func:`swim_step` (fish, state_k, p_{k+1}, loads_k, memory_k).

Coupling (the clamped twin's added-mass scheme on 3 + N coordinates): the water's load in
body-frame coordinates nu is F = -M_a alpha + F_rest, with M_a the (3 + N)^2 added mass
and alpha the body-frame components of the inertial acceleration it corresponds to
(:class:`~fishtail_twin.core.swim.water.SwimLoads`). In the world coordinates Q of the
integrator (nu = P(psi) Qdot, P orthogonal) the load is P^T F and the added mass
P^T M_a P; that goes to the structure's left-hand side with Qddot_{k+1}, and
Q_rest = P^T (F + M_a alpha) is extrapolated to t_{k+1} as 2 Q_rest,k - Q_rest,k-1 (the
clamped twin's second-order extrapolation; Causin, Gerbeau & Nobile, CMAME 194 (2005)
4506, for why the added mass must not be lagged). The viscous drag is not lagged: it is
part of the implicit step (:class:`~fishtail_twin.core.swim.multibody.FreeFish`).
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from fishtail_twin.config import PumpConfig, SwimConfig, TwinConfig
from fishtail_twin.core.chain import ChainState
from fishtail_twin.core.pump import Pump, PumpState
from fishtail_twin.core.swim.multibody import FreeFish, frame_matrix
from fishtail_twin.core.swim.water import SwimLoads
from fishtail_twin.core.twin import CouplingMemory, sim_time
from fishtail_twin.errors import SimulationError

__all__ = [
    "SwimTwin",
    "SwimState",
    "SwimRecord",
    "swim_step",
    "swim_rest_force",
    "check_divergence",
    "is_surge_held",
]


def check_divergence(swim: SwimConfig, fish: ChainState) -> None:
    """Stop a diverging run, naming the quantity, its limit and the time.

    Raises:
        SimulationError: the body speed or the yaw rate beyond ``swim.yaml``'s limits.
    """
    speed = float(np.hypot(fish.qd[0], fish.qd[1]))
    if speed > swim.max_speed_m_s:
        raise SimulationError(
            f"free swimming diverged at t = {fish.t:.6f} s: body speed {speed:.4g} m/s "
            f"> swim.yaml max_speed_m_s = {swim.max_speed_m_s:g}"
        )
    rate = abs(float(fish.qd[2]))
    if rate > swim.max_yaw_rate_rad_s:
        raise SimulationError(
            f"free swimming diverged at t = {fish.t:.6f} s: yaw rate {rate:.4g} rad/s "
            f"> swim.yaml max_yaw_rate_rad_s = {swim.max_yaw_rate_rad_s:g}"
        )


def is_surge_held(swim: SwimConfig, step: int, dt_ns: int) -> bool:
    """Whether the step from t_k = ``step`` dt holds the surge (before ``release_time_s``)."""
    return sim_time(step, dt_ns) < swim.release_time_s


def swim_rest_force(fish: FreeFish, state: ChainState, loads: SwimLoads) -> np.ndarray:
    """Q_rest = P(psi)^T (F + M_a alpha): the load less its added-mass part, in Q."""
    p = frame_matrix(float(state.q[2]), fish.n)
    assert loads.generalized_added_mass is not None and loads.generalized_acceleration is not None
    rest = loads.generalized + loads.generalized_added_mass @ loads.generalized_acceleration
    return p.T @ rest


def swim_step(
    fish: FreeFish,
    state: ChainState,
    pressure_pa: float,
    loads: SwimLoads | None,
    memory: CouplingMemory | None = None,
    dt: float | None = None,
    hold_surge: bool = False,
) -> tuple[ChainState, CouplingMemory | None]:
    """Advance the free fish one step under pressure and the water's loads at the start.

    Args:
        fish: the multibody model.
        state: its state at t_k (the loads were computed from it).
        pressure_pa: pump pressure at t_{k+1}, Pa.
        loads: the water's loads at t_k (None: no water, the fish in air).
        memory: what the previous step returned (None at the first step).
        dt: step, s (default the chain's).
        hold_surge: hold the surge speed over this step (towed before the release).

    Returns:
        The state at t_{k+1} and the memory for the next step.
    """
    if loads is None:
        return fish.step(state, pressure_pa, dt=dt, hold_surge=hold_surge), None
    p = frame_matrix(float(state.q[2]), fish.n)
    added = p.T @ loads.generalized_added_mass @ p
    rest = swim_rest_force(fish, state, loads)
    predicted = rest if memory is None else 2.0 * rest - memory.rest
    new = fish.step(state, pressure_pa, predicted, added, dt, hold_surge)
    return new, CouplingMemory(rest)


@dataclass(frozen=True)
class SwimState:
    """Plain, restorable state of the free-swimming twin (as :class:`~.twin.TwinState`).

    Attributes:
        step: step index k.  pump: pump state.  fish: the free fish's state (3 + N).
        loads: last water loads (at t_k) or None.  water: the water model (its wake).
        memory: what the coupling carries to the next step, or None.
    """

    step: int
    pump: PumpState
    fish: ChainState
    loads: SwimLoads | None
    water: object | None
    memory: CouplingMemory | None = None


@dataclass
class SwimRecord:
    """Time series of a free-swimming run, one row per step (SI; world frame unless said).

    ``q``: joint angles (steps, N); ``x_m, y_m, psi_rad``: the body origin's pose;
    ``u_m_s, v_m_s, r_rad_s``: its body-frame velocity; ``tip_x_m, tip_y_m``: the fin's
    trailing edge (world); ``tip_body_y_m``: the same in the body frame; ``thrust_n``,
    ``side_force_n``, ``yaw_moment_nm``: the water's load (body frame, about the origin);
    ``drag_x_n, drag_y_n, drag_yaw_nm``: the viscous drag (body frame); ``power_w``: power
    the fish gives the water; ``actuator_power_w``: the pressure torques' power
    tau_p . qdot.
    """

    t: list[float] = field(default_factory=list)
    pressure_pa: list[float] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    x_m: list[float] = field(default_factory=list)
    y_m: list[float] = field(default_factory=list)
    psi_rad: list[float] = field(default_factory=list)
    u_m_s: list[float] = field(default_factory=list)
    v_m_s: list[float] = field(default_factory=list)
    r_rad_s: list[float] = field(default_factory=list)
    tip_x_m: list[float] = field(default_factory=list)
    tip_y_m: list[float] = field(default_factory=list)
    tip_body_y_m: list[float] = field(default_factory=list)
    thrust_n: list[float] = field(default_factory=list)
    side_force_n: list[float] = field(default_factory=list)
    yaw_moment_nm: list[float] = field(default_factory=list)
    drag_x_n: list[float] = field(default_factory=list)
    drag_y_n: list[float] = field(default_factory=list)
    drag_yaw_nm: list[float] = field(default_factory=list)
    power_w: list[float] = field(default_factory=list)
    actuator_power_w: list[float] = field(default_factory=list)

    def arrays(self) -> dict[str, np.ndarray]:
        """Columns as NumPy arrays (``q`` as (steps, N))."""
        return {k: np.asarray(v, dtype=float) for k, v in dataclasses.asdict(self).items()}


class SwimTwin:
    """The free-swimming twin, offline (see the module docstring).

    Args:
        cfg: full configuration (``swim.yaml`` for the DOFs, drag and guards).
        water: a free-swimming water model (``step(kin, body) -> SwimLoads``:
            :class:`~fishtail_twin.core.swim.water.SwimmingHydro` or
            :class:`~fishtail_twin.core.swim.water.SwimmingStandIn`), or None (in air).

    Attributes:
        pump_factory: makes each step's pump (as the clamped twin's,
            :attr:`fishtail_twin.core.twin.Twin.pump_factory`).
    """

    pump_factory: Callable[[PumpConfig, PumpState], Pump] = Pump

    def __init__(self, cfg: TwinConfig, water=None):
        self.cfg = cfg
        self.fish = FreeFish(cfg.robot, cfg.chain, cfg.swim)
        self.dt_ns = int(round(cfg.chain.dt_s * 1e9))
        self._pump = Pump(cfg.pump)
        start = self.fish.initial_state(
            0.0, cfg.swim.initial_speed_m_s, cfg.swim.release_time_s > 0.0
        )
        self.state = SwimState(0, self._pump.state, start, None, water)

    @property
    def t(self) -> float:
        """Current sim time, s."""
        return sim_time(self.state.step, self.dt_ns)

    @property
    def dt(self) -> float:
        """Step, s."""
        return self.dt_ns * 1e-9

    def save(self) -> SwimState:
        """A deep copy of the state, to resume from with :meth:`restore`."""
        return copy.deepcopy(self.state)

    def restore(self, state: SwimState) -> None:
        """Resume from a state returned by :meth:`save`."""
        self.state = copy.deepcopy(state)

    def _solve(self, water, fish: ChainState) -> SwimLoads:
        loads = water.step(self.fish.link_kinematics(fish), self.fish.body_motion(fish))
        for name in ("generalized", "generalized_added_mass", "generalized_acceleration"):
            if not np.all(np.isfinite(getattr(loads, name))):
                raise SimulationError(f"water {name} became non-finite at t = {fish.t:.6f} s")
        return loads

    def step(self) -> SwimState:
        """Advance one step; returns the new state."""
        s = self.state
        k1 = s.step + 1
        t1 = sim_time(k1, self.dt_ns)
        pump = self.pump_factory(self._pump.cfg, s.pump)
        p1 = pump.advance_to(t1)
        water, loads = s.water, s.loads
        if water is not None and loads is None:
            loads = self._solve(water, s.fish)
        held = is_surge_held(self.cfg.swim, s.step, self.dt_ns)
        fish1, memory = swim_step(self.fish, s.fish, p1, loads, s.memory, self.dt, held)
        self._guard(fish1)
        loads1 = self._solve(water, fish1) if water is not None else None
        self.state = SwimState(k1, pump.state, fish1, loads1, water, memory)
        return self.state

    def _guard(self, fish: ChainState) -> None:
        check_divergence(self.cfg.swim, fish)

    def run(
        self,
        duration_s: float,
        progress: Callable[[int], None] | None = None,
        record: SwimRecord | None = None,
    ) -> SwimRecord:
        """Step for ``duration_s`` of sim time and return (or extend) the time series."""
        rec = record if record is not None else SwimRecord()
        fish = self.fish
        for _ in range(int(round(duration_s / self.dt))):
            s = self.step()
            f = s.fish
            kin = fish.link_kinematics(f)
            body = fish.body_motion(f)
            tip = fish.to_world(f, kin.tip_xy[None, :])[0]
            drag, _ = fish.drag.force(body.velocity)
            loads = s.loads
            tau = fish.chain.pressure_torque(s.pump.pressure_pa)
            rec.t.append(self.t)
            rec.pressure_pa.append(s.pump.pressure_pa)
            rec.q.append(f.q[3:].copy())
            rec.x_m.append(float(f.q[0]))
            rec.y_m.append(float(f.q[1]))
            rec.psi_rad.append(float(f.q[2]))
            rec.u_m_s.append(float(body.velocity[0]))
            rec.v_m_s.append(float(body.velocity[1]))
            rec.r_rad_s.append(float(body.velocity[2]))
            rec.tip_x_m.append(float(tip[0]))
            rec.tip_y_m.append(float(tip[1]))
            rec.tip_body_y_m.append(float(kin.tip_xy[1]))
            rec.thrust_n.append(float(loads.force[0]) if loads else 0.0)
            rec.side_force_n.append(float(loads.force[1]) if loads else 0.0)
            rec.yaw_moment_nm.append(float(loads.moment[2]) if loads else 0.0)
            rec.drag_x_n.append(float(drag[0]))
            rec.drag_y_n.append(float(drag[1]))
            rec.drag_yaw_nm.append(float(drag[2]))
            rec.power_w.append(float(loads.power) if loads else 0.0)
            rec.actuator_power_w.append(float(tau @ f.qd[3:]))
            if progress is not None:
                progress(1)
        return rec
