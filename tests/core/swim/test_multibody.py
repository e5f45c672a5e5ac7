"""The free fish's multibody model: tangents, energy and momentum against independent
computations, the held DOFs reproduce the clamped chain, and drag slows a coasting fish as
its ODE says."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fishtail_twin.config import load_config
from fishtail_twin.core.chain import Chain
from fishtail_twin.core.swim.multibody import FreeFish


@pytest.fixture(scope="module")
def cfg():
    return load_config()


class _NoDrag:
    def force(self, nu):
        return np.zeros(3), np.zeros((3, 3))


def _fish(cfg, dofs=("surge", "sway", "yaw"), drag=None, **chain):
    swim = dataclasses.replace(cfg.swim, body_dofs=dofs)
    return FreeFish(cfg.robot, dataclasses.replace(cfg.chain, **chain), swim, drag)


def test_newton_tangents_match_finite_differences(cfg):
    fish = _fish(cfg)
    rng = np.random.default_rng(0)
    q, qd, y = rng.normal(size=(3, fish.n)) * [[0.3], [0.5], [1.0]]
    _, _, g_q, g_v = fish.terms(q, qd, y)
    for j in range(fish.n):
        e = np.zeros(fish.n)
        e[j] = 1e-6
        dq = (fish.terms(q + e, qd, y)[1] - fish.terms(q - e, qd, y)[1]) / 2e-6
        dv = (fish.terms(q, qd + e, y)[1] - fish.terms(q, qd - e, y)[1]) / 2e-6
        np.testing.assert_allclose(g_q[:, j], dq, rtol=1e-6, atol=1e-8)
        np.testing.assert_allclose(g_v[:, j], dv, rtol=1e-6, atol=1e-8)


def _centres(fish, q):
    """World centre positions and angles of the fore body and the links at Q, by the
    chain's own joint positions (independent of the multibody's B matrix)."""
    x, y, psi = q[:3]
    rot = np.array([[math.cos(psi), -math.sin(psi)], [math.sin(psi), math.cos(psi)]])
    phi, joints = fish.chain.joint_positions(q[3:])
    pts = [np.array([fish.fore.com_x_m, 0.0])]
    for i, com in enumerate(fish.chain.inertia.com_x):
        pts.append(joints[i] + com * np.array([math.cos(phi[i]), math.sin(phi[i])]))
    world = np.array([x, y]) + np.array(pts) @ rot.T
    return world, np.concatenate([[psi], psi + phi])


def test_kinetic_energy_is_the_sum_of_the_bodies(cfg):
    fish = _fish(cfg)
    rng = np.random.default_rng(2)
    q0, qd = rng.normal(size=(2, fish.n)) * [[0.4], [0.6]]
    h = 1e-6
    (p1, a1), (p0, a0) = _centres(fish, q0 + h * qd), _centres(fish, q0 - h * qd)
    v, w = (p1 - p0) / (2 * h), (a1 - a0) / (2 * h)
    inertia = np.concatenate([[fish.fore.inertia_kg_m2], fish.chain.inertia.inertia_com])
    expected = 0.5 * float(fish.masses @ (v * v).sum(axis=1) + inertia @ (w * w))
    got = 0.5 * qd @ fish.mass_matrix(q0) @ qd
    np.testing.assert_allclose(got, expected, rtol=1e-7)


@pytest.mark.parametrize("integrator", ["generalized_alpha", "midpoint"])
def test_momentum_is_conserved_in_air_without_drag(cfg, integrator):
    """No external force: the pump bends the tail, the fore body recoils, the linear and
    angular momenta stay zero and the centre of mass stays put (Newton's third law)."""
    fish = _fish(cfg, drag=_NoDrag(), integrator=integrator)
    s = fish.initial_state()
    peak = 0.0
    com0 = None
    for k in range(100):
        s = fish.step(s, 3e5 * math.sin(2 * math.pi * (k + 1) * fish.dt))
        world, _ = _centres(fish, s.q)
        com = fish.masses @ world / fish.total_mass
        com0 = com if com0 is None else com0
        p = fish.momentum(s)
        peak = max(peak, float(np.max(np.abs(p))))
        # integration error only (neither scheme conserves momentum exactly with a
        # configuration-dependent mass matrix): 5e-8 m measured against a 1.4 mm recoil
        np.testing.assert_allclose(com, com0, atol=1e-6)
    # the tail's own momentum is of order m_tail * v_tip ~ 0.12 kg * 0.1 m/s = 1e-2
    assert peak < 1e-5
    assert np.max(np.abs(s.q[:3])) > 1e-4  # the fore body did move (recoil)


def test_held_body_dofs_step_exactly_as_the_clamped_chain(cfg):
    fish = _fish(cfg, dofs=())
    chain = Chain(cfg.robot, cfg.chain)
    s, c = fish.initial_state(), chain.initial_state()
    for k in range(50):
        p = 3e5 * math.sin(2 * math.pi * (k + 1) * fish.dt)
        s, c = fish.step(s, p), chain.step(c, p)
        np.testing.assert_allclose(s.q[3:], c.q, rtol=0, atol=1e-13)
    assert np.all(s.q[:3] == 0.0)


def test_drag_slows_a_coasting_fish_as_its_ode_says(cfg):
    """No pump, no water, straight tail: (M + 0) du/dt = F_x(u) from the drag model."""
    fish = _fish(cfg, dofs=("surge",))
    u0 = 0.2
    s = fish.initial_state(0.0, u0)
    for _ in range(250):  # 5 s
        s = fish.step(s, 0.0)
    sol = solve_ivp(
        lambda t, u: [fish.drag.surge(u[0])[0] / fish.total_mass], (0, 5.0), [u0], rtol=1e-10
    )
    np.testing.assert_allclose(s.qd[0], sol.y[0, -1], rtol=1e-4)
    assert s.qd[0] < 0.9 * u0


def test_hold_surge_tows_the_fish_at_its_speed(cfg):
    fish = _fish(cfg)
    s = fish.initial_state(0.0, 0.1, hold_surge=True)
    for k in range(20):
        s = fish.step(s, 3e5 * math.sin(2 * math.pi * (k + 1) * fish.dt), hold_surge=True)
    assert s.qd[0] == pytest.approx(0.1, abs=1e-15)
    s = fish.step(s, 0.0)  # let go: the drag decelerates it
    assert s.qd[0] < 0.1
