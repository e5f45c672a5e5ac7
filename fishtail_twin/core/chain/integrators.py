"""Time integrators of the bar-spring chain (:class:`~fishtail_twin.core.chain.Chain`).

Time integration, fixed step h (``ChainConfig.integrator``):

* ``generalized_alpha``: Chung & Hulbert, J. Appl. Mech. 60 (1993) 371, with that paper's
  second-order conditions and optimal-dissipation parameters from the spectral radius at
  infinity rho_inf,
  alpha_m = (2 rho_inf - 1)/(rho_inf + 1), alpha_f = rho_inf/(rho_inf + 1),
  gamma = 1/2 - alpha_m + alpha_f, beta = (gamma + 1/2)^2 / 4, in the form of Arnold &
  Brüls, Multibody Syst. Dyn. 18 (2007) 185, §2 (their "a" formulation), which enforces
  the nonlinear EOM at t_{n+1} and carries the acceleration-like variable a
  (``ChainState.acc_aux``):
  (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) qdd_{n+1} + alpha_f qdd_n,
  q_{n+1} = q_n + h qd_n + h^2 (1/2 - beta) a_n + h^2 beta a_{n+1},
  qd_{n+1} = qd_n + h (1 - gamma) a_n + h gamma a_{n+1}.
  Second order, unconditionally stable for linear systems, numerical damping of the
  high-frequency modes set by rho_inf (1 = none).
* ``midpoint``: the implicit midpoint rule y_{n+1} = y_n + h f((y_n + y_{n+1}) / 2), the
  one-stage Gauss method (Hairer, Lubich & Wanner, *Geometric Numerical Integration*, 2nd
  ed., 2006, §II.1.3), on y = (q, qd), with the load at the midpoint taken as the mean of
  the loads at t_n and t_{n+1}. Second order, A-stable, no
  numerical damping.

Both solve their implicit equation by Newton's method with the analytic tangent
(:meth:`Chain.dynamics_terms`) and a backtracking line search, to a joint-angle increment below
``_NEWTON_TOL_RAD``; a Newton step that is below it already is taken without evaluating the
residual again (from the previous step's acceleration, 3 residuals a coupled step). For the
chain's own model terms the generalized-alpha residual and its tangent are one compiled call
(:mod:`._kernels`); a subclass with its own ``dynamics_terms`` (the free fish) gets the same
residual built on them. Measured (tests/core/test_chain.py): order 2.0 for both as dt is
halved; driven from rest at 300 kPa, 1 Hz, the tip amplitude at dt = 20 ms is within 0.1 %
of dt = 1 ms. Limitation: a start that puts a large amplitude into the highest mode
(~100 Hz in air, e.g. q0 = (0.3, -0.2, 0.25, 0.4) rad released from rest, default damping)
runs at dt = 5 ms but not at 20 ms: Newton then stops with a SimulationError asking to
reduce dt.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from fishtail_twin.core.chain import _kernels
from fishtail_twin.errors import SimulationError

if TYPE_CHECKING:
    from fishtail_twin.core.chain.model import Chain, ChainState

__all__ = ["alpha_parameters", "generalized_alpha_step", "midpoint_step", "newton"]

_NEWTON_TOL_RAD = 1e-12
_NEWTON_MAX_ITER = 30


def alpha_parameters(rho_infinity: float) -> tuple[float, float, float, float]:
    """(alpha_m, alpha_f, beta, gamma) of Chung & Hulbert for the spectral radius at
    infinity rho_infinity (second order, optimal high-frequency dissipation)."""
    rho = rho_infinity
    alpha_m = (2.0 * rho - 1.0) / (rho + 1.0)
    alpha_f = rho / (rho + 1.0)
    gamma = 0.5 - alpha_m + alpha_f
    beta = 0.25 * (gamma + 0.5) ** 2
    return alpha_m, alpha_f, beta, gamma


def newton(
    chain: Chain,
    system: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]],
    x0: np.ndarray,
    dq_dx: float,
    t1: float,
    name: str,
) -> np.ndarray:
    """Solve r(x) = 0 by Newton's method with a backtracking line search.

    ``system(x)`` returns (r, dr/dx) with the analytic tangent of
    :meth:`dynamics_terms`. Converged when the implied joint-angle increment
    dq_dx * max|dx| is below ``_NEWTON_TOL_RAD``.
    """
    x = x0.copy()
    r, jac = system(x)
    dx_max = 0.0
    for _ in range(_NEWTON_MAX_ITER):
        dx, dx_max, status = _kernels.newton_direction(jac, r)
        if status == _kernels.NON_FINITE:
            raise SimulationError(f"chain {name} became non-finite at t = {t1:.6f} s (Newton)")
        if status == _kernels.SINGULAR:
            raise SimulationError(
                f"chain {name} diverged at t = {t1:.6f} s (singular Newton Jacobian; "
                "loads too large or dt too long)"
            )
        if dq_dx * dx_max <= _NEWTON_TOL_RAD:
            # Converged with the full step: the residual there is not needed (this is
            # the line search's lam = 1 outcome whenever the residual can still drop;
            # at rounding level, where it cannot, backtracking would only shrink a step
            # that is below the tolerance already).
            return x + dx
        norm0 = math.sqrt(float(r @ r))
        lam = 1.0
        while True:
            trial = x + lam * dx
            r_trial, jac_trial = system(trial)
            norm = math.sqrt(float(r_trial @ r_trial))
            if (math.isfinite(norm) and norm <= (1.0 - 1e-4 * lam) * norm0) or lam < 1e-3:
                break
            lam *= 0.5
        if not np.isfinite(trial).all():
            raise SimulationError(f"chain {name} became non-finite at t = {t1:.6f} s (Newton)")
        x, r, jac = trial, r_trial, jac_trial
        if dq_dx * lam * dx_max <= _NEWTON_TOL_RAD:
            return x
    raise SimulationError(
        f"chain step did not converge at t = {t1:.6f} s (last joint-angle increment "
        f"{dq_dx * dx_max:.3g} rad); reduce dt"
    )


def generalized_alpha_step(
    chain: Chain, s: ChainState, force: np.ndarray, m_a: np.ndarray, h: float, t1: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One generalized-alpha step from ``s`` to t1 = s.t + h: (q, qd, qdd, a) at t1."""
    am, af, beta, gamma = alpha_parameters(chain.config.rho_infinity)
    q0, v0, a0, aux0 = s.q, s.qd, s.qdd, s.acc_aux
    q_pred = q0 + h * v0 + h * h * (0.5 - beta) * aux0
    v_pred = v0 + h * (1.0 - gamma) * aux0
    aux_const = (af * a0 - am * aux0) / (1.0 - am)
    aux_gain = (1.0 - af) / (1.0 - am)
    cq, cv = h * h * beta * aux_gain, h * gamma * aux_gain  # dq1/dx, dv1/dx
    k, d = chain.stiffness, chain.damping
    compiled = chain.compiled_terms()

    def unpack(x):
        aux1 = aux_const + aux_gain * x
        return q_pred + h * h * beta * aux1, v_pred + h * gamma * aux1, aux1

    def system(x):
        if compiled is not None:  # the same residual and tangent, in one compiled call
            return _kernels.alpha_residual(
                x, q_pred, v_pred, aux_const, aux_gain, h * h * beta, h * gamma,
                *compiled, k, d, m_a, force,
            )  # fmt: skip
        q1, v1, _ = unpack(x)
        m, g, g_q, g_v = chain.dynamics_terms(q1, v1, x)
        r = m_a @ x + g + k @ q1 + d @ v1 - force
        return r, m + m_a + cq * (g_q + k) + cv * (g_v + d)

    x = newton(chain, system, a0, cq, t1, "qdd")
    q1, v1, aux1 = unpack(x)
    return q1, v1, x, aux1


def midpoint_step(
    chain: Chain, s: ChainState, force: np.ndarray, m_a: np.ndarray, h: float, t1: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One implicit-midpoint step from ``s`` to t1 = s.t + h: (q, qd, qdd, qdd) at t1."""
    q0, v0 = s.q, s.qd
    f_mid = 0.5 * (s.force + force)
    k, d = chain.stiffness, chain.damping

    def system(v1):
        qm = q0 + 0.25 * h * (v0 + v1)
        vm = 0.5 * (v0 + v1)
        y = (v1 - v0) / h
        m, g, g_q, g_v = chain.dynamics_terms(qm, vm, y)
        r = m_a @ y + g + k @ qm + d @ vm - f_mid
        return r, (m + m_a) / h + 0.25 * h * (g_q + k) + 0.5 * (g_v + d)

    v1 = newton(chain, system, v0 + h * s.qdd, 0.5 * h, t1, "qd")
    q1 = q0 + 0.5 * h * (v0 + v1)
    a1 = chain.acceleration(q1, v1, force, m_a)
    return q1, v1, a1, a1.copy()
