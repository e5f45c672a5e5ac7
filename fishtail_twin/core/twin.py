"""The coupled twin in one process: pump -> chain <-> water, stepped in fixed sim time.

Time: sim time is integer nanoseconds, t_k = k * dt_ns (dt_ns = round(dt_s * 1e9)), the
same integer the ROS ``/clock`` carries, so the offline twin and the ROS nodes call the core
with bit-identical arguments.

Step k -> k+1 (the contract the ROS nodes implement too):

1. p_{k+1} = pump pressure at t_{k+1} (``Pump.advance_to``);
2. loads_k = water.step(kin_k), kin_k = chain.kinematics(state_k) (panel solve at t_k);
3. state_{k+1} = :func:`structure_step` (chain, state_k, p_{k+1}, loads_k).

Coupling scheme (``coupling``):

* ``"added_mass"`` (default): the hydro generalized force is split as
  Q_h = -M_a qdd + Q_rest. M_a (the panel method's added-mass matrix in joint coordinates)
  goes to the left-hand side of the structure, (M + M_a) qdd_{k+1} + ... = tau_p + Q_rest,
  and only Q_rest = Q_h,k + M_a,k a_k is lagged, a_k being the acceleration the water
  model's added-mass reaction corresponds to (``HydroLoads.added_mass_acceleration``; the
  panel method's dphi/dt is a backward difference, so a_k is the same backward difference
  of qd). Q_rest is extrapolated to t_{k+1} as 2 Q_rest,k - Q_rest,k-1. Plain one-step
  lagging costs 4-7 % in tip amplitude and mean thrust at dt = 20 ms against the strong
  scheme; taking the added mass out with qdd_k where the model used a backward difference
  makes the extrapolation diverge (added-mass ratio ~6). This removes the added-mass
  instability of explicit partitioned coupling (Causin, Gerbeau & Nobile, CMAME 194
  (2005) 4506: lagged coupling is unconditionally unstable once the added-mass ratio
  exceeds a threshold of order 1, whatever dt).
* ``"lagged"``: the naive explicit scheme, Q_h,k applied to step k -> k+1 with no added
  mass. Kept to show that it fails at the real density ratio.
* ``"strong"``: the same split, with Q_rest sub-iterated to convergence at t_{k+1} (fixed
  point with Aitken relaxation, Kuettler & Wall, Comput. Mech. 43 (2008) 61) instead of
  extrapolated: the reference the added-mass scheme is checked against. Each
  sub-iteration re-solves the water at t_{k+1} from a copy of its state. Measured with the
  panel method towed at 0.1 m/s: the added-mass scheme is within 0.05 % (mean thrust) and
  0.18 % (tip amplitude) of it. In still water the sub-iterations can stall: the wake
  stays at the fin and the loads jump between states as its rows pass the fin panels.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TypedDict

import numpy as np

from fishtail_twin.config import PumpConfig, TwinConfig
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.core.cycles import whole_cycles
from fishtail_twin.core.hydro.loads import HydroLoads, HydroModel
from fishtail_twin.core.kinematics import LinkKinematics
from fishtail_twin.core.pump import Pump, PumpState
from fishtail_twin.errors import SimulationError

__all__ = [
    "COUPLINGS",
    "Twin",
    "TwinState",
    "TwinRecord",
    "structure_step",
    "rest_force",
    "CouplingMemory",
    "sim_time",
    "summarize",
    "CycleStats",
]

COUPLINGS = ("added_mass", "lagged", "strong")


def sim_time(step: int, dt_ns: int) -> float:
    """Sim time of step ``step`` in seconds, from integer nanoseconds."""
    return (step * dt_ns) * 1e-9


@dataclass(frozen=True)
class CouplingMemory:
    """What the added-mass coupling carries from one step to the next.

    Attributes:
        rest: Q_rest of step k, N*m (for the extrapolation to t_{k+2}).
    """

    rest: np.ndarray


def rest_force(loads: HydroLoads, qdd: np.ndarray) -> np.ndarray:
    """Q_rest = Q_h + M_a a: the hydro generalized force less its added-mass part, N*m.

    ``a`` is ``loads.added_mass_acceleration`` (the acceleration the water model's
    added-mass reaction corresponds to, e.g. the panel method's backward difference), or
    ``qdd`` when the model leaves it None.
    """
    a = loads.added_mass_acceleration if loads.added_mass_acceleration is not None else qdd
    return loads.joint_torques + loads.added_mass @ a


def structure_step(
    chain: Chain,
    state: ChainState,
    pressure_pa: float,
    loads: HydroLoads | None,
    memory: CouplingMemory | None = None,
    coupling: str = "added_mass",
    dt: float | None = None,
) -> tuple[ChainState, CouplingMemory | None]:
    """Advance the chain one step under pressure and the hydro loads of the step's start.

    The added-mass part of Q_h is taken out with the acceleration the water model used for
    it (:func:`rest_force`), which leaves a Q_rest that depends on positions and rates
    only; that is extrapolated to t_{k+1}, and M_a goes to the structure's mass matrix.

    Args:
        chain: the structure.
        state: chain state at t_k.
        pressure_pa: pump pressure at t_{k+1}, Pa.
        loads: hydro loads computed at t_k (None: no water).
        memory: what the previous step returned (None at the first step).
        coupling: ``"added_mass"`` or ``"lagged"`` (see the module docstring).
        dt: step, s (default: the chain's).

    Returns:
        The chain state at t_{k+1} and the memory to pass to the next step (None without
        water or for ``"lagged"``).
    """
    if loads is None:
        return chain.step(state, pressure_pa, dt=dt), None
    if coupling == "lagged":
        return chain.step(state, pressure_pa, q_ext=loads.joint_torques, dt=dt), None
    rest = rest_force(loads, state.qdd)
    # Second-order extrapolation of Q_rest to t_{k+1}: Q(t_k+1) ~ 2 Q_k - Q_{k-1}.
    predicted = rest if memory is None else 2.0 * rest - memory.rest
    new = chain.step(state, pressure_pa, q_ext=predicted, added_mass=loads.added_mass, dt=dt)
    return new, CouplingMemory(rest)


@dataclass(frozen=True)
class TwinState:
    """Plain, restorable state of the coupled twin (``copy``/``pickle`` friendly).

    Attributes:
        step: step index k; sim time is k * dt_ns.
        pump: pump state.
        chain: chain state.
        loads: last hydro loads (at t_k), or None before the first solve.
        water: the water model itself (its wake), deep-copied on save.
        memory: what the added-mass coupling carries to the next step, or None.
    """

    step: int
    pump: PumpState
    chain: ChainState
    loads: HydroLoads | None
    water: HydroModel | None
    memory: CouplingMemory | None = None


@dataclass
class TwinRecord:
    """Time series of a run, one row per step (all SI)."""

    t: list[float] = field(default_factory=list)
    pressure_pa: list[float] = field(default_factory=list)
    q: list[np.ndarray] = field(default_factory=list)
    tip_y_m: list[float] = field(default_factory=list)
    thrust_n: list[float] = field(default_factory=list)
    side_force_n: list[float] = field(default_factory=list)
    yaw_moment_nm: list[float] = field(default_factory=list)
    power_w: list[float] = field(default_factory=list)

    def arrays(self) -> dict[str, np.ndarray]:
        """Columns as NumPy arrays (``q`` as (steps, N))."""
        return {k: np.asarray(v, dtype=float) for k, v in dataclasses.asdict(self).items()}


class Twin:
    """The coupled twin, offline.

    Args:
        cfg: full configuration.
        water: hydro model (e.g. the panel method ``FishHydro``); None runs the pump and
            chain alone.
        coupling: one of :data:`COUPLINGS`.
        strong_tol: relative tolerance on Q_rest of the ``"strong"`` sub-iterations (at
            1e-8 they stall with the panel method).
        max_subiterations: cap on the ``"strong"`` sub-iterations per step.

    Attributes:
        pump_factory: makes each step's pump from the pump config and state (``Pump``; a
            recorded pressure instead: :mod:`fishtail_twin.core.drive`).
    """

    pump_factory: Callable[[PumpConfig, PumpState], Pump] = Pump

    def __init__(
        self,
        cfg: TwinConfig,
        water: HydroModel | None = None,
        coupling: str = "added_mass",
        strong_tol: float = 1e-6,
        max_subiterations: int = 50,
    ):
        if coupling not in COUPLINGS:
            raise ValueError(f"coupling must be one of {COUPLINGS}, got {coupling!r}")
        self.cfg = cfg
        self.chain = Chain(cfg.robot, cfg.chain)
        self.coupling = coupling
        self.dt_ns = int(round(cfg.chain.dt_s * 1e9))
        self.strong_tol = strong_tol
        self.max_subiterations = max_subiterations
        self._pump = Pump(cfg.pump)
        self.state = TwinState(0, self._pump.state, self.chain.initial_state(0.0), None, water)
        self._kin: tuple[ChainState, LinkKinematics] | None = None

    # ------------------------------------------------------------------ state
    @property
    def t(self) -> float:
        """Current sim time, s."""
        return sim_time(self.state.step, self.dt_ns)

    @property
    def dt(self) -> float:
        """Step, s (exactly dt_ns * 1e-9)."""
        return self.dt_ns * 1e-9

    def save(self) -> TwinState:
        """A deep copy of the state, to resume from with :meth:`restore`."""
        return copy.deepcopy(self.state)

    def restore(self, state: TwinState) -> None:
        """Resume from a state returned by :meth:`save`."""
        self.state = copy.deepcopy(state)

    # ------------------------------------------------------------------ stepping
    def step(self) -> TwinState:
        """Advance one step (see the module docstring); returns the new state."""
        s = self.state
        k1 = s.step + 1
        t1 = sim_time(k1, self.dt_ns)
        pump = self.pump_factory(self._pump.cfg, s.pump)
        p1 = pump.advance_to(t1)
        water = s.water
        loads = s.loads
        if water is not None and loads is None:
            loads = water.step(self._kinematics(s.chain))
            _check_loads(loads, self.t)
        if self.coupling == "strong" and water is not None and loads is not None:
            chain1, water, loads1 = self._strong_step(s.chain, p1, water, loads)
            memory = None
        else:
            chain1, memory = structure_step(
                self.chain, s.chain, p1, loads, s.memory, self.coupling, dt=self.dt
            )
            _check_chain(chain1, t1)
            loads1 = None
            if water is not None:
                loads1 = water.step(self._kinematics(chain1))
                _check_loads(loads1, t1)
        self.state = TwinState(k1, pump.state, chain1, loads1, water, memory)
        return self.state

    def _kinematics(self, state: ChainState) -> LinkKinematics:
        """``chain.kinematics(state)``, computed once per state: the water's input at a
        step's end and the record's tip after it are the same."""
        if self._kin is None or self._kin[0] is not state:
            self._kin = (state, self.chain.kinematics(state))
        return self._kin[1]

    def _strong_step(self, chain0: ChainState, p1: float, water: HydroModel, loads0: HydroLoads):
        """Implicit (strongly coupled) step: the loads at t_{k+1} drive the step to t_{k+1}.

        The same split as ``"added_mass"`` (M_a on the structure side with qdd_{k+1};
        Q_rest from :func:`rest_force`), but Q_rest is evaluated at
        t_{k+1} by fixed-point sub-iterations with Aitken's dynamic relaxation instead of
        being extrapolated from t_k and t_{k-1}. The two schemes differ only in the
        partitioning error, which is what the comparison measures.
        """
        m_a = loads0.added_mass
        guess = rest_force(loads0, chain0.qdd)
        omega, r_prev = 1.0, None
        for _ in range(self.max_subiterations):
            chain1 = self.chain.step(chain0, p1, q_ext=guess, added_mass=m_a, dt=self.dt)
            _check_chain(chain1, chain1.t)
            trial = copy.deepcopy(water)
            loads1 = trial.step(self.chain.kinematics(chain1))
            _check_loads(loads1, chain1.t)
            r = rest_force(loads1, chain1.qdd) - guess
            scale = max(float(np.max(np.abs(loads1.joint_torques))), 1e-12)
            if float(np.max(np.abs(r))) <= self.strong_tol * scale:
                return chain1, trial, loads1
            if r_prev is not None:
                dr = r - r_prev
                denom = float(dr @ dr)
                if denom > 0:
                    omega = -omega * float(r_prev @ dr) / denom
                # Safeguard (the water's response is not smooth everywhere: wake rows that
                # pass the fin): keep the relaxation in [0.1, 1].
                omega = min(1.0, max(0.1, omega))
            guess = guess + omega * r
            r_prev = r
        raise SimulationError(
            f"strong coupling did not converge in {self.max_subiterations} sub-iterations "
            f"at t = {chain0.t + self.dt:.6f} s (relative residual "
            f"{float(np.max(np.abs(r))) / scale:.2e} > {self.strong_tol:.0e})"
        )

    def run(
        self,
        duration_s: float,
        progress: Callable[[int], None] | None = None,
        record: TwinRecord | None = None,
    ) -> TwinRecord:
        """Step for ``duration_s`` of sim time and return (or extend) the time series."""
        rec = record if record is not None else TwinRecord()
        n = int(round(duration_s / self.dt))
        for _ in range(n):
            s = self.step()
            kin = self._kinematics(s.chain)
            rec.t.append(self.t)
            rec.pressure_pa.append(s.pump.pressure_pa)
            rec.q.append(s.chain.q.copy())
            rec.tip_y_m.append(float(kin.tip_xy[1]))
            loads = s.loads
            rec.thrust_n.append(float(loads.force[0]) if loads else 0.0)
            rec.side_force_n.append(float(loads.force[1]) if loads else 0.0)
            rec.yaw_moment_nm.append(float(loads.moment[2]) if loads else 0.0)
            rec.power_w.append(float(loads.power) if loads else 0.0)
            if progress is not None:
                progress(1)
        return rec


def _check_chain(state: ChainState, t: float) -> None:
    # one test for the usual case (NaN fails it too), the messages below otherwise
    q_max = float(np.abs(state.q).max())
    if q_max <= math.pi and np.isfinite(state.qd).all() and np.isfinite(state.qdd).all():
        return
    for name in ("q", "qd", "qdd"):
        v = getattr(state, name)
        if not np.all(np.isfinite(v)):
            raise SimulationError(f"chain {name} became non-finite at t = {t:.6f} s: {v}")
        if name == "q" and float(np.max(np.abs(v))) > math.pi:
            raise SimulationError(
                f"chain diverged at t = {t:.6f} s: joint angle {float(np.max(np.abs(v))):.3g} rad"
            )


def _check_loads(loads: HydroLoads, t: float) -> None:
    for name in ("joint_torques", "added_mass", "force", "moment"):
        v = getattr(loads, name)
        if not np.isfinite(v).all():
            raise SimulationError(f"hydro {name} became non-finite at t = {t:.6f} s")


class CycleStats(TypedDict):
    """Cycle statistics of a run (:func:`summarize`): SI, unit in each key."""

    mean_thrust_n: float
    thrust_amplitude_n: float
    thrust_2f_amplitude_n: float
    mean_side_force_n: float
    side_force_amplitude_n: float
    side_force_1f_amplitude_n: float
    tip_amplitude_m: float
    mean_power_w: float
    cycles_averaged: float
    cycles_dropped: float


def summarize(rec: TwinRecord, frequency_hz: float, transient_cycles: int) -> CycleStats:
    """Cycle statistics over whole cycles after ``transient_cycles`` start-up cycles.

    Means are over an integer number of pump cycles; ``*_amplitude_*`` are half the
    peak-to-peak range over the same window (spikes included), ``*_1f_`` / ``*_2f_`` the
    Fourier amplitudes at the pump frequency and at twice it.
    """
    a = rec.arrays()
    t = a["t"]
    t0, t1, n_cycles = whole_cycles(float(t[-1]) if len(t) else 0.0, frequency_hz, transient_cycles)
    if not len(t) or n_cycles < 1:
        raise SimulationError(
            f"run too short for statistics: {t[-1] if len(t) else 0:.3g} s is not more than "
            f"{transient_cycles} transient cycle(s) + 1 cycle at {frequency_hz:g} Hz"
        )
    w = (t > t0 + 1e-12) & (t <= t1 + 1e-12)

    def amp(x: np.ndarray) -> float:
        return 0.5 * float(np.max(x[w]) - np.min(x[w]))

    def harmonic(x: np.ndarray, order: int) -> float:
        # Fourier amplitude of the order-th pump harmonic over the whole-cycle window
        # (2/N |sum x e^{-i order w t}|); insensitive to step-to-step spikes.
        phase = 2.0 * np.pi * order * frequency_hz * t[w]
        return float(2.0 * np.abs(np.mean(x[w] * np.exp(-1j * phase))))

    return CycleStats(
        mean_thrust_n=float(np.mean(a["thrust_n"][w])),
        thrust_amplitude_n=amp(a["thrust_n"]),
        thrust_2f_amplitude_n=harmonic(a["thrust_n"], 2),
        mean_side_force_n=float(np.mean(a["side_force_n"][w])),
        side_force_amplitude_n=amp(a["side_force_n"]),
        side_force_1f_amplitude_n=harmonic(a["side_force_n"], 1),
        tip_amplitude_m=amp(a["tip_y_m"]),
        mean_power_w=float(np.mean(a["power_w"][w])),
        cycles_averaged=float(n_cycles),
        cycles_dropped=float(transient_cycles),
    )


def timed_run(twin: Twin, duration_s: float, **kw) -> tuple[TwinRecord, float]:
    """Run and return (record, wall seconds)."""
    t0 = time.perf_counter()
    rec = twin.run(duration_s, **kw)
    return rec, time.perf_counter() - t0
