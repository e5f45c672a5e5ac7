"""Load stepping and Newton's method for a :class:`~fishtail_twin.fe.model.TailProblem`.

Newton (full, exact tangent): at load factor lambda, solve K(w) dw = R(w) with NGSolve's
sparse LDL^T factorization (the mixed tangent is symmetric indefinite; a few GMRES steps
preconditioned by it make the direction exact, since LDL^T does not pivot), then
w <- w - s dw, the step s halved only while the residual is non-finite (J <= 0 somewhere)
or grows a thousandfold. Converged when the energy norm of the update, |dw . R|^(1/2),
falls below ``newton_tolerance`` times its value at the first iteration of the load step
(quadratic convergence makes the state's error about the square of that), or below an
absolute floor.

Load stepping: from the last converged load to each requested level in
``load_increments_per_level`` equal steps; a step whose Newton fails is bisected, up to
``max_step_halvings`` times, from the last converged state. Past that,
:class:`FeSolveError` names the load level that failed and the last one reached.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from fishtail_twin.errors import SimulationError

__all__ = ["FeSolveError", "NewtonStats", "solve_levels"]

_LOG = logging.getLogger(__name__)
_ABS_FLOOR = 1e-14
_LINE_SEARCH_HALVINGS = 8
#: a Newton step is halved only if it makes the residual non-finite (J <= 0 somewhere) or
#: grows it by more than this factor; the residual norm mixes displacement and pressure
#: equations, so it is a poor merit function for small growth.
_GROWTH_LIMIT = 1e3
_LINEAR_TOL = 1e-10
_LINEAR_MAX_STEPS = 20
#: NGSolve's multithreaded sparse LDL^T; the mixed tangent is symmetric and quasi-definite
#: at the states reached here (UMFPACK was 4x slower on the default mesh).
_INVERSE = "sparsecholesky"


class FeSolveError(SimulationError):
    """Newton failed at a load level; ``reached`` holds the last converged load.

    Attributes:
        failed_load: the load (Pa or N, as the caller scales it) that failed.
        reached: the last converged load.
    """

    def __init__(self, message: str, failed_load: float, reached: float):
        super().__init__(message)
        self.failed_load = failed_load
        self.reached = reached


@dataclass
class NewtonStats:
    """Counters of a run.

    Attributes:
        newton_steps: Newton iterations (one assembly + factorization each).
        load_steps: converged load steps.
        bisections: load steps that were halved.
        factor_seconds: time in assembly and factorization + solve, s.
    """

    newton_steps: int = 0
    load_steps: int = 0
    bisections: int = 0
    factor_seconds: float = 0.0
    history: list = field(default_factory=list)

    @property
    def seconds_per_newton_step(self) -> float:
        return self.factor_seconds / self.newton_steps if self.newton_steps else math.nan


def _newton(problem, tol: float, max_it: int, stats: NewtonStats) -> bool:
    """Newton at the current load; True if converged (state left in place either way)."""
    a, w = problem.a, problem.gfu.vec
    import ngsolve as ng

    free = problem.fes.FreeDofs()
    proj = ng.Projector(free, True)
    res = w.CreateVector()
    dw = w.CreateVector()
    w_old = w.CreateVector()
    err0 = None
    for _ in range(max_it):
        t0 = time.perf_counter()
        a.AssembleLinearization(w)
        a.Apply(w, res)
        try:
            inv = a.mat.Inverse(free, inverse=_INVERSE)
        except Exception:  # singular tangent (NGSolve raises its own exception types)
            stats.factor_seconds += time.perf_counter() - t0
            return False
        dw.data = inv * res
        # The LDL^T factorization does not pivot; GMRES steps preconditioned by it
        # (iterative refinement) make the Newton direction exact to _LINEAR_TOL.
        ng.solvers.GMRes(
            A=a.mat,
            b=res,
            pre=inv,
            x=dw,
            maxsteps=_LINEAR_MAX_STEPS,
            tol=_LINEAR_TOL,
            printrates=False,
        )
        stats.factor_seconds += time.perf_counter() - t0
        stats.newton_steps += 1
        err = math.sqrt(abs(dw.InnerProduct(res)))
        if not math.isfinite(err):
            return False
        if err0 is None:
            err0 = max(err, _ABS_FLOOR)
        norm0 = (proj * res).Norm()
        w_old.data = w
        step = 1.0
        for _ in range(_LINE_SEARCH_HALVINGS):
            w.data = w_old - step * dw
            a.Apply(w, res)
            norm = (proj * res).Norm()
            if math.isfinite(norm) and norm < _GROWTH_LIMIT * max(norm0, 1e-300):
                break
            step *= 0.5
        else:
            w.data = w_old
            return False
        _LOG.debug(
            "load %.6g: |dw|_K = %.3e (%.1e of the first), step %.3g",
            problem.load.Get(),
            err,
            err / err0,
            step,
        )
        if err <= tol * err0 or err <= _ABS_FLOOR:
            return True
    return False


def solve_levels(
    problem,
    levels: Sequence[float],
    scale: float,
    fe,
    on_level: Callable[[float], None],
    unit: str = "",
    stats: NewtonStats | None = None,
) -> NewtonStats:
    """Step the load factor through ``levels`` (increasing), calling ``on_level(level)``
    at each converged one. The load factor is ``level * scale``.

    Raises:
        FeSolveError: Newton failed after ``fe.max_step_halvings`` bisections.
    """
    import ngsolve as ng

    stats = stats or NewtonStats()
    saved = problem.gfu.vec.CreateVector()
    reached = 0.0
    problem.load.Set(0.0)
    ng.SetNumThreads(fe.threads)
    with ng.TaskManager() if fe.threads > 1 else _null():
        for level in levels:
            if level == reached:
                on_level(level)
                continue
            n = fe.load_increments_per_level
            targets = [reached + (level - reached) * (k + 1) / n for k in range(n)]
            halvings = 0
            while targets:
                target = targets[0]
                saved.data = problem.gfu.vec
                problem.load.Set(target * scale)
                if _newton(problem, fe.newton_tolerance, fe.newton_max_iterations, stats):
                    reached = target
                    targets.pop(0)
                    stats.load_steps += 1
                    stats.history.append(target)
                    continue
                problem.gfu.vec.data = saved
                problem.load.Set(reached * scale)
                halvings += 1
                stats.bisections += 1
                if halvings > fe.max_step_halvings:
                    raise FeSolveError(
                        f"Newton did not converge at load {target:.6g} {unit} (on the way to "
                        f"{level:.6g} {unit}); the last converged load is {reached:.6g} {unit}, "
                        f"after {fe.max_step_halvings} step halvings. The structure may have "
                        "reached a limit point (e.g. chamber walls ballooning) or a mesh too "
                        "coarse for the strain; check the VTU output of the last level.",
                        failed_load=target,
                        reached=reached,
                    )
                targets.insert(0, 0.5 * (reached + target))
            on_level(level)
    return stats


class _null:
    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False
