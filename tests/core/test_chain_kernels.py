"""The chain's compiled Newton kernels (fishtail_twin.core.chain._kernels) against NumPy.

The reference here is the NumPy form of the model terms that
:meth:`Chain.dynamics_terms` had before they were compiled (its docstring's formulas,
written with the matrix T of ones); a :class:`Chain` subclass that brings it as its own
``dynamics_terms`` takes the integrators' generic path, as the free-swimming fish does.
"""

from __future__ import annotations

import numpy as np
import pytest

from fishtail_twin.core.chain import Chain
from fishtail_twin.core.chain import _kernels as K
from fishtail_twin.core.chain.integrators import newton


def numpy_terms(chain: Chain, q, qd, y):
    """M, g = M y + h and dg/dq, dg/dqd with NumPy matrix products (T: lower ones)."""
    t = np.tril(np.ones((chain.n, chain.n)))
    c = chain._c  # C = B^T diag(m) B of the module docstring
    phi, w, y_phi = t @ q, t @ qd, t @ y
    diff = phi[:, None] - phi[None, :]
    cc, cs = c * np.cos(diff), c * np.sin(diff)
    m_phi = cc + np.diag(chain.inertia.inertia_com)
    w2 = w * w
    d_phi = cs * y_phi[None, :] - cc * w2[None, :]
    d_phi[np.diag_indices(chain.n)] += -cs @ y_phi + cc @ w2
    return (
        t.T @ m_phi @ t,
        t.T @ (m_phi @ y_phi + cs @ w2),
        t.T @ d_phi @ t,
        t.T @ (2.0 * cs * w[None, :]) @ t,
    )


class NumpyTermsChain(Chain):
    """The chain with the NumPy model terms: the integrators' generic (uncompiled) path."""

    def dynamics_terms(self, q, qd, y):
        return numpy_terms(self, q, qd, y)


@pytest.fixture
def chain(cfg):
    return Chain(cfg.robot, cfg.chain)


def test_compiled_terms_equal_the_numpy_formulas(chain):
    rng = np.random.default_rng(3)
    for _ in range(20):
        q, qd, y = rng.normal(0, 0.5, 4), rng.normal(0, 5, 4), rng.normal(0, 50, 4)
        pairs = zip(chain.dynamics_terms(q, qd, y), numpy_terms(chain, q, qd, y), strict=True)
        for got, want in pairs:
            np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-14 * np.abs(want).max())


def test_only_the_chains_own_terms_are_compiled(cfg, chain):
    assert chain.compiled_terms() is not None
    assert NumpyTermsChain(cfg.robot, cfg.chain).compiled_terms() is None


def test_compiled_step_equals_the_generic_path(cfg, chain):
    """190 generalized-alpha steps under pressure, a load and an added mass: the compiled
    residual and the NumPy one give the same trajectory to rounding."""
    generic = NumpyTermsChain(cfg.robot, cfg.chain)
    assert generic.compiled_terms() is None
    m_a = 2.0 * chain.mass_matrix(np.zeros(4))
    s1 = s2 = chain.initial_state()
    swing = 0.0
    for k in range(190):
        p = 3e5 * np.sin(2 * np.pi * (k + 1) * chain.dt)
        q_ext = 1e-3 * np.cos(np.arange(4) + k * chain.dt)
        s1 = chain.step(s1, p, q_ext=q_ext, added_mass=m_a)
        s2 = generic.step(s2, p, q_ext=q_ext, added_mass=m_a)
        swing = max(swing, np.abs(s1.q).max())
    assert swing > 0.05  # the chain swings
    for name in ("q", "qd", "qdd", "acc_aux"):
        a, b = getattr(s1, name), getattr(s2, name)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(b).max())


@pytest.mark.parametrize("n", [1, 4, 7])
def test_solve_matches_lapack(n):
    rng = np.random.default_rng(n)
    a = rng.normal(size=(n, n)) + n * np.eye(n)
    a[[0, -1]] = a[[-1, 0]]  # a row swap, so that pivoting matters
    b = rng.normal(size=n)
    x, regular = K.solve(a, b)
    assert regular
    np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=1e-12)


def test_solve_and_newton_direction_report_failures():
    a = np.array([[1.0, 2.0], [2.0, 4.0]])
    assert not K.solve(a, np.ones(2))[1]
    assert K.newton_direction(a, np.ones(2))[2] == K.SINGULAR
    assert K.newton_direction(np.eye(2), np.array([1.0, np.nan]))[2] == K.NON_FINITE
    assert K.newton_direction(np.array([[1.0, np.inf], [0, 1]]), np.ones(2))[2] == K.NON_FINITE
    dx, dx_max, status = K.newton_direction(np.diag([2.0, 4.0]), np.array([1.0, -8.0]))
    assert status == K.OK
    np.testing.assert_array_equal(dx, [-0.5, 2.0])
    assert dx_max == 2.0


def test_newton_stops_when_the_full_step_is_converged(chain):
    """A linear residual: one Newton step solves it, the next direction is below the
    tolerance and is taken without another residual evaluation (2 evaluations in all)."""
    rng = np.random.default_rng(5)
    a = rng.normal(size=(4, 4)) + 4 * np.eye(4)
    b = rng.normal(size=4)
    calls = []

    def system(x):
        calls.append(x.copy())
        return a @ x - b, a

    x = newton(chain, system, np.zeros(4), 1.0, 0.0, "test")
    np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=1e-13)
    assert len(calls) == 2
