"""Compiled (numba) kernels of the chain's Newton step: model terms, residual, small solve.

The chain has N = 4 joints, so a Newton iteration is a handful of 4 x 4 operations; as
NumPy calls each costs a few microseconds of Python overhead, as loops here a fraction of
one. The formulas are those of :meth:`fishtail_twin.core.chain.model.Chain.dynamics_terms`
(its docstring has the derivation) and of
:func:`fishtail_twin.core.chain.integrators.generalized_alpha_step`; with T the
lower-triangular matrix of ones (phi = T q), T^T A T and T^T v are sums over the trailing
rows and columns, computed here as running sums. :func:`link_kinematics` is the
recursion of :meth:`~fishtail_twin.core.chain.model.Chain.kinematics` (its docstring). SI
units throughout.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = ["dynamics_terms", "alpha_residual", "solve", "newton_direction", "link_kinematics"]

#: :func:`newton_direction` status: a direction, a non-finite residual or tangent, a
#: singular tangent
OK, NON_FINITE, SINGULAR = 0, 1, 2


@njit(cache=True)
def _running_sums(a, out, offset):
    """out[offset + i] = sum_{j >= i} a[j]: T^T a for a vector a."""
    n = a.shape[0]
    acc = 0.0
    for i in range(n - 1, -1, -1):
        acc += a[i]
        out[offset + i] = acc


@njit(cache=True)
def _congruence(a, out):
    """out = T^T a T: out[i, j] = sum_{r >= i, s >= j} a[r, s]."""
    n = a.shape[0]
    for j in range(n - 1, -1, -1):  # trailing sums along each row, right to left
        for i in range(n):
            out[i, j] = a[i, j] + (out[i, j + 1] if j + 1 < n else 0.0)
    for i in range(n - 2, -1, -1):  # then down each column, bottom to top
        for j in range(n):
            out[i, j] += out[i + 1, j]


@njit(cache=True)
def dynamics_terms(c, inertia_com, q, qd, y, mass, g, g_q, g_v):
    """M(q), g = M(q) y + h(q, qd), dg/dq and dg/dqd into ``mass``, ``g``, ``g_q``,
    ``g_v`` (shapes (n, n), (n,), (n, n), (n, n)).

    ``c`` is C = B^T diag(m) B (kg*m^2) and ``inertia_com`` the links' inertias about
    their centres (kg*m^2); q (rad), qd (rad/s), y (rad/s^2) in joint coordinates.
    """
    n = q.shape[0]
    phi = np.cumsum(q)
    w = np.cumsum(qd)
    y_phi = np.cumsum(y)
    m_phi = np.empty((n, n))
    d_phi = np.empty((n, n))
    v_phi = np.empty((n, n))
    g_phi = np.empty(n)
    for j in range(n):
        g_j = 0.0
        diag = 0.0
        for k in range(n):
            diff = phi[j] - phi[k]
            cc = c[j, k] * math.cos(diff)
            cs = c[j, k] * math.sin(diff)
            w2 = w[k] * w[k]
            m_phi[j, k] = cc
            g_j += cc * y_phi[k] + cs * w2
            d_phi[j, k] = cs * y_phi[k] - cc * w2
            diag += -cs * y_phi[k] + cc * w2
            v_phi[j, k] = 2.0 * cs * w[k]
        m_phi[j, j] += inertia_com[j]
        g_phi[j] = g_j + inertia_com[j] * y_phi[j]
        d_phi[j, j] += diag
    _congruence(m_phi, mass)
    _running_sums(g_phi, g, 0)
    _congruence(d_phi, g_q)
    _congruence(v_phi, g_v)


@njit(cache=True)
def alpha_residual(
    x, q_pred, v_pred, aux_const, aux_gain, dq_daux, dv_daux, c, inertia_com, k, d, m_a, force
):
    """Residual r(x) and tangent dr/dx of the generalized-alpha step (see
    :func:`~fishtail_twin.core.chain.integrators.generalized_alpha_step`) at the trial
    acceleration x (rad/s^2): aux = aux_const + aux_gain x, q1 = q_pred + dq_daux aux,
    v1 = v_pred + dv_daux aux, r = M_a x + g(q1, v1, x) + K q1 + D v1 - force (N*m)."""
    n = x.shape[0]
    q1 = np.empty(n)
    v1 = np.empty(n)
    for i in range(n):
        aux = aux_const[i] + aux_gain * x[i]
        q1[i] = q_pred[i] + dq_daux * aux
        v1[i] = v_pred[i] + dv_daux * aux
    mass = np.empty((n, n))
    g = np.empty(n)
    g_q = np.empty((n, n))
    g_v = np.empty((n, n))
    dynamics_terms(c, inertia_com, q1, v1, x, mass, g, g_q, g_v)
    cq, cv = dq_daux * aux_gain, dv_daux * aux_gain
    r = np.empty(n)
    jac = np.empty((n, n))
    for i in range(n):
        ma_x = 0.0
        k_q = 0.0
        d_v = 0.0
        for j in range(n):
            ma_x += m_a[i, j] * x[j]
            k_q += k[i, j] * q1[j]
            d_v += d[i, j] * v1[j]
            jac[i, j] = mass[i, j] + m_a[i, j] + cq * (g_q[i, j] + k[i, j])
            jac[i, j] += cv * (g_v[i, j] + d[i, j])
        r[i] = ma_x + g[i] + k_q + d_v - force[i]
    return r, jac


@njit(cache=True)
def solve(a, b):
    """x with a x = b for a small dense a (Gaussian elimination, partial pivoting, as
    LAPACK's dgesv); (x, False) when a pivot is exactly zero (a singular)."""
    n = b.shape[0]
    lu = a.copy()
    x = b.copy()
    for col in range(n):
        piv = col
        big = abs(lu[col, col])
        for row in range(col + 1, n):
            if abs(lu[row, col]) > big:
                piv, big = row, abs(lu[row, col])
        if big == 0.0:
            return x, False
        if piv != col:
            for j in range(n):
                lu[col, j], lu[piv, j] = lu[piv, j], lu[col, j]
            x[col], x[piv] = x[piv], x[col]
        for row in range(col + 1, n):
            f = lu[row, col] / lu[col, col]
            for j in range(col + 1, n):
                lu[row, j] -= f * lu[col, j]
            x[row] -= f * x[col]
    for row in range(n - 1, -1, -1):
        acc = x[row]
        for j in range(row + 1, n):
            acc -= lu[row, j] * x[j]
        x[row] = acc / lu[row, row]
    return x, True


@njit(cache=True)
def newton_direction(jac, r):
    """The Newton step dx = -jac^-1 r, max |dx|, and a status (:data:`OK`,
    :data:`NON_FINITE` if r or jac has a NaN or an infinity, :data:`SINGULAR`)."""
    n = r.shape[0]
    for i in range(n):
        if not math.isfinite(r[i]):
            return r.copy(), 0.0, NON_FINITE
        for j in range(n):
            if not math.isfinite(jac[i, j]):
                return r.copy(), 0.0, NON_FINITE
    dx, regular = solve(jac, -r)
    if not regular:
        return dx, 0.0, SINGULAR
    big = 0.0
    for i in range(n):
        a = abs(dx[i])
        if not math.isfinite(a):
            big = math.inf
        elif a > big:
            big = a
    return dx, big, OK


@njit(cache=True)
def link_kinematics(lengths, arm, q, qd, qdd):
    """Absolute angles, rates and accelerations of the links, (n,) each (rad, rad/s,
    rad/s^2); the joints' positions, velocities and accelerations, (n + 1, 2) each (m, m/s,
    m/s^2; row n is the end of bar n); the point at ``arm`` (m) along the last link from
    its joint, and its velocity, (2,) each. Joint i+1 = joint i - L_i u(phi_i), with
    u = (cos, sin) and u' = (-sin, cos); the sums run in the order of ``np.cumsum``.
    """
    n = q.shape[0]
    phi, w, al = np.cumsum(q), np.cumsum(qd), np.cumsum(qdd)
    r = np.zeros((n + 1, 2))
    vel = np.zeros((n + 1, 2))
    acc = np.zeros((n + 1, 2))
    sums = np.zeros(6)
    for i in range(n):
        c, s = math.cos(phi[i]), math.sin(phi[i])
        length_w = lengths[i] * w[i]
        w2 = w[i] * w[i]
        sums[0] += lengths[i] * c
        sums[1] += lengths[i] * s
        sums[2] += length_w * -s
        sums[3] += length_w * c
        sums[4] += lengths[i] * (al[i] * -s - w2 * c)
        sums[5] += lengths[i] * (al[i] * c - w2 * s)
        for k in range(2):
            r[i + 1, k] = -sums[k]
            vel[i + 1, k] = -sums[2 + k]
            acc[i + 1, k] = -sums[4 + k]
    c, s = math.cos(phi[n - 1]), math.sin(phi[n - 1])
    arm_w = arm * w[n - 1]
    tip = np.array([r[n - 1, 0] - arm * c, r[n - 1, 1] - arm * s])
    tip_vel = np.array([vel[n - 1, 0] - arm_w * -s, vel[n - 1, 1] - arm_w * c])
    return phi, w, al, r, vel, acc, tip, tip_vel
