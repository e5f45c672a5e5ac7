"""The matched heaving-wing case of the Ptera Software comparison, and our half of it.

The case (our matched setup, BENCHMARKS.md, Ptera Software suite): a rectangular wing of
chord c = 0.1 m and span b = 0.6 m (AR 6) in a free stream U = 1 m/s heaves as
y(t) = h0 sin(omega t), h0 = 0.025 m, at the
reduced frequency k = omega (c/2) / U = 0.5, with 40 time steps per cycle for 3 cycles. The
whole wake is kept (it grows by one row a step on both sides, no truncation).

Frame of our solver (as in :mod:`fishtail_twin.core.hydro.validation`, whose rigid wing
motion it shares): the wing moves
toward +x, so the free stream in the body frame is (-U, 0, 0); the leading edge is on
x = 0, the trailing edge at x = -c, span along z, heave and lift along +y (up). Ptera's
geometry axes have z up, so its heave ``Ler_z(t) = h0 sin(2 pi t / T)`` is the same motion.

Lift reference: Theodorsen (NACA Report 496, 1935), 2D, pure heave:
|C_L| / (h0/c) = 3.808 at k = 0.5, i.e. |C_L| = 0.952 for h0/c = 0.25. Both codes model a
finite AR-6 wing, so their whole-wing C_L is expected below that (finite-span downwash).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from fishtail_twin.core.harmonics import first_harmonic

__all__ = [
    "HeavingWingCase",
    "Run",
    "first_harmonic",
    "matched_case",
    "our_mesh",
    "run_ours",
    "theodorsen_cl",
]

RHO = 1000.0  # water, kg/m^3 (C_L does not depend on it)


@dataclass(frozen=True)
class HeavingWingCase:
    """A rectangular wing heaving sinusoidally in a uniform stream (SI units).

    Attributes:
        chord, span: m.  speed: free-stream speed U, m/s.  heave: amplitude h0, m.
        k: reduced frequency omega (chord/2) / U.
        steps_per_cycle, cycles: time steps per heave period and number of periods.
        n_chord, n_span: chordwise and spanwise rings (panels) of the lattice. Ptera's
            lifting surface has n_chord x n_span rings, and so does our lattice; our
            closed bodies have n_chord panels on each side x n_span, plus the tip caps.
        section: our wing: "lattice" (zero-thickness vortex-ring lattice, the same model
            as Ptera's, with Lan/Chebyshev placement), "plate" (closed thin lens of
            ``plate_thickness``) or "naca0012".
        plate_thickness: maximum thickness of the closed thin lens, m.
    """

    chord: float = 0.1
    span: float = 0.6
    speed: float = 1.0
    heave: float = 0.025
    k: float = 0.5
    steps_per_cycle: int = 40
    cycles: int = 3
    n_chord: int = 6
    n_span: int = 18
    section: str = "lattice"
    plate_thickness: float = 0.002

    @property
    def omega(self) -> float:
        """Angular frequency, rad/s."""
        return self.k * self.speed / (0.5 * self.chord)

    @property
    def period(self) -> float:
        """Heave period, s."""
        return 2.0 * math.pi / self.omega

    @property
    def dt(self) -> float:
        """Time step, s."""
        return self.period / self.steps_per_cycle

    @property
    def n_steps(self) -> int:
        """Number of time steps (t = 0, dt, ..., (n_steps - 1) dt, as Ptera runs them)."""
        return self.steps_per_cycle * self.cycles

    @property
    def aspect_ratio(self) -> float:
        """span / chord."""
        return self.span / self.chord

    def times(self) -> np.ndarray:
        """(n_steps,) step times, s."""
        return np.arange(self.n_steps) * self.dt

    def heave_at(self, t: float) -> tuple[float, float]:
        """Heave y (m, up) and its rate (m/s) at time t."""
        w = self.omega
        return self.heave * math.sin(w * t), self.heave * w * math.cos(w * t)


def matched_case(**changes) -> HeavingWingCase:
    """The matched case (6 x 18 lattice), with optional field changes."""
    return HeavingWingCase(**changes)


@dataclass
class Run:
    """One timed run of a solver on the case.

    Attributes:
        solver: label.  free_wake: wake model.
        step_s: (n_steps,) wall time of each step, s.
        setup_s: wall time spent before the first step (problem and mesh construction), s.
        t: (n_steps,) step times, s.  cl: (n_steps,) whole-wing lift coefficient
            L / (1/2 rho U^2 c b), lift up.
        body_elements: panels (ours) or bound rings (Ptera).
        wake_elements: wake panels / rings at the last step.
        threads: numba threads the solver's kernels may use.
    """

    solver: str
    free_wake: bool
    step_s: np.ndarray
    setup_s: float
    t: np.ndarray
    cl: np.ndarray
    body_elements: int
    wake_elements: int
    threads: int

    @property
    def total_s(self) -> float:
        """Sum of the step times, s."""
        return float(np.sum(self.step_s))

    @property
    def median_ms(self) -> float:
        """Median step time, ms."""
        return 1e3 * float(np.median(self.step_s))

    def last_cycle_median_ms(self, steps_per_cycle: int) -> float:
        """Median step time over the last cycle (longest wake), ms."""
        return 1e3 * float(np.median(self.step_s[-steps_per_cycle:]))

    def cl_last_cycle(self, case: HeavingWingCase) -> complex:
        """First harmonic of C_L over the last cycle (complex amplitude, see
        :func:`first_harmonic`)."""
        n = case.steps_per_cycle
        return first_harmonic(self.t[-n:], self.cl[-n:], case.omega)


def theodorsen_cl(case: HeavingWingCase) -> complex:
    """2D Theodorsen complex C_L amplitude (lift up) for the heave y = h0 sin(omega t).

    Theodorsen's h is positive down: h = -y = Re(i h0 e^{i omega t}), so h_hat = i h0.
    Computed per unit chord (c = 1, U = 1, rho = 1), which is exact since C_L depends
    only on k and h0/c.
    """
    from fishtail_twin.core.hydro.validation import theodorsen_lift_moment

    lift, _ = theodorsen_lift_moment(case.k, 1j * case.heave / case.chord, 0.0, -0.5)
    return lift / 0.5  # C_L = L / (1/2 rho U^2 c)


def our_mesh(case: HeavingWingCase):
    """Our wing for the case: a lattice, or a closed body (thin lens, NACA 0012)."""
    from fishtail_twin.core.hydro.lattice import lattice_wing
    from fishtail_twin.core.hydro.shapes import rectangular_wing, thin_plate
    from fishtail_twin.errors import InputError

    if case.section == "lattice":
        return lattice_wing(case.chord, case.span, case.n_chord, case.n_span)
    if case.section == "plate":
        return thin_plate(case.chord, case.span, case.plate_thickness, case.n_chord, case.n_span)
    if case.section == "naca0012":
        return rectangular_wing(case.chord, case.span, case.n_chord, case.n_span, 0.12)
    raise InputError(f"section must be 'lattice', 'plate' or 'naca0012', got {case.section!r}")


def run_ours(case: HeavingWingCase, free_wake: bool) -> Run:
    """Run our panel solver on the case; every step is timed (kinematics, solve, C_L).

    The wing moves rigidly, so all panels form one rigid group and the body influence
    matrices are built once (:class:`PanelSolver` ``rigid_groups``). Every wake row is
    kept (``wake_max_rows`` = number of steps).
    """
    import numba

    from fishtail_twin.core.hydro.solver import PanelSolver, StepInput
    from fishtail_twin.core.hydro.validation.wings import rigid_motion

    t0 = time.perf_counter()
    mesh = our_mesh(case)
    solver = PanelSolver(
        mesh,
        rho=RHO,
        free_stream=(-case.speed, 0.0, 0.0),
        free_wake=free_wake,
        wake_max_rows=case.n_steps,
        rigid_groups=np.zeros(mesh.n_panels, dtype=np.int64),
    )
    q_area = 0.5 * RHO * case.speed**2 * case.chord * case.span
    origin = np.zeros(3)  # pure heave: no pitch, so no pivot
    setup = time.perf_counter() - t0
    times = case.times()
    step_s = np.empty(case.n_steps)
    cl = np.empty(case.n_steps)
    wake = None
    for i, t in enumerate(times):
        t0 = time.perf_counter()
        y, yd = case.heave_at(float(t))
        pos, vel = rigid_motion(mesh, y, yd, 0.0, 0.0, origin)
        res = solver.solve(StepInput(float(t), pos, vel), wake)
        wake = res.wake
        cl[i] = res.total_force()[1] / q_area
        step_s[i] = time.perf_counter() - t0
    label = {"lattice": "ours, lattice", "plate": "ours, closed 2 mm lens"}.get(
        case.section, "ours, NACA 0012"
    )
    return Run(
        solver=label,
        free_wake=free_wake,
        step_s=step_s,
        setup_s=setup,
        t=times,
        cl=cl,
        body_elements=mesh.n_panels,
        wake_elements=int(wake.mu.size) if wake is not None else 0,
        threads=numba.get_num_threads(),
    )
