"""Tests of the bar-spring chain (fishtail_twin.core.chain) against analytic results."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from fishtail_twin.core.chain import Chain, bar_mid_thickness
from fishtail_twin.errors import InputError, SimulationError


def make_chain(cfg, **changes) -> Chain:
    return Chain(cfg.robot, dataclasses.replace(cfg.chain, **changes))


def one_link_inertia(robot) -> float:
    """I about the joint of a rectangular bar + fin plate, by hand (parallel axes)."""
    rho, h, L = robot.silicone_density_kg_m3, robot.tail_height_m, robot.link_length_m[0]
    t = 0.5 * (robot.tail_thickness_root_m + robot.tail_thickness_tip_m)  # mid-length
    m = rho * h * t * L
    c, s, tf = robot.fin_chord_m, robot.fin_span_m, robot.fin_thickness_m
    mf = rho * c * s * tf
    return (
        m * (L**2 + t**2) / 12 + m * (L / 2) ** 2 + mf * (c**2 + tf**2) / 12 + mf * (L + c / 2) ** 2
    )


# ----------------------------------------------------------------------------- linear
@pytest.mark.slow
@pytest.mark.parametrize("integrator", ["midpoint", "generalized_alpha"])
def test_one_link_natural_frequency(one_link, integrator):
    chain = one_link(integrator=integrator)
    inertia = one_link_inertia(chain.robot)
    f_ref = math.sqrt(0.5 / inertia) / (2 * math.pi)  # sqrt(k/I), hand formula above
    np.testing.assert_allclose(chain.natural_frequencies()[0], f_ref, rtol=1e-12)
    # with an added mass: sqrt(k / (I + m_a))
    np.testing.assert_allclose(
        chain.natural_frequencies(np.array([[inertia]]))[0], f_ref / math.sqrt(2), rtol=1e-12
    )
    # time domain: free oscillation at 0.01 rad (nonlinearity nil for one link), period from
    # upward zero crossings. Both rules have an O((omega h)^2) period error: at omega h =
    # 0.024 measured 1/period - f = -4.9e-5 f (midpoint), -5.1e-5 f (generalized-alpha).
    dt = 2e-4
    s = chain.state(0.0, [0.01], [0.0])
    crossings, prev = [], s.q[0]
    while len(crossings) < 6:
        s = chain.step(s, 0.0, dt=dt)
        if prev < 0.0 <= s.q[0]:
            crossings.append(s.t - dt * s.q[0] / (s.q[0] - prev))
        prev = s.q[0]
    period = np.mean(np.diff(crossings))
    np.testing.assert_allclose(1.0 / period, f_ref, rtol=2e-4)


def test_mass_matrix_matches_link_kinetic_energy(cfg):
    """qd^T M qd / 2 against sum of m |v_c|^2 / 2 + I w^2 / 2 from the link kinematics."""
    chain = make_chain(cfg)
    rng = np.random.default_rng(1)
    q, qd = rng.normal(0, 0.5, 4), rng.normal(0, 3, 4)
    kin = chain.kinematics(chain.state(0.0, q, qd))
    ke = 0.0
    for i in range(4):
        c = np.array([chain.inertia.com_x[i], 0.0])
        r_c = kin.to_world(i, c[None])[0]
        v_c = kin.joint_vel[i] + kin.omega[i] * np.array(
            [-(r_c - kin.joint_xy[i])[1], (r_c - kin.joint_xy[i])[0]]
        )
        ke += (
            0.5 * chain.inertia.mass[i] * v_c @ v_c
            + 0.5 * chain.inertia.inertia_com[i] * kin.omega[i] ** 2
        )
    m = chain.mass_matrix(q)
    np.testing.assert_allclose(m, m.T, rtol=0, atol=1e-18)
    np.testing.assert_allclose(0.5 * qd @ m @ qd, ke, rtol=1e-12)


# ----------------------------------------------------------------------------- statics
def test_small_tip_force_matches_cantilever_chain(cfg):
    """q_j = F a_j / k_j, a_j = distance from joint j to the force (linear chain statics)."""
    chain = make_chain(cfg)
    force = 1e-4  # N, along -y: q ~ 1e-4 rad, geometric nonlinearity O(q^2) ~ 1e-8 relative
    q = chain.statics(0.0, tip_force=[0.0, -force])
    arm = np.cumsum(chain.lengths[::-1])[::-1]
    q_ref = force * arm / np.diag(chain.stiffness)
    np.testing.assert_allclose(q, q_ref, rtol=1e-6)
    deflection = float(q_ref @ arm)  # tip deflection sum_j q_j a_j
    _, r = chain.joint_positions(q)
    np.testing.assert_allclose(-r[-1, 1], deflection, rtol=1e-6)


def test_one_link_large_deflection_statics(one_link):
    """k q = F L cos q for a fixed-direction force normal to the undeformed bar."""
    chain = one_link()
    force = 20.0  # N: q about 0.8 rad
    q = chain.statics(0.0, tip_force=[0.0, -force])[0]
    q_ref = brentq(lambda x: 0.5 * x - force * 0.03 * math.cos(x), 0.0, 2.0, xtol=1e-15)
    assert q_ref > 0.5
    np.testing.assert_allclose(q, q_ref, rtol=1e-10)


def test_large_deflection_statics_self_consistent(cfg):
    """Equilibrium by Newton equals (a) the virtual-work generalized force of the tip load
    at the deformed pose and (b) where the damped dynamics settles under the same load."""
    chain = make_chain(cfg)
    force = np.array([0.0, -0.6])  # N, total bend > 0.3 rad
    q = chain.statics(2e5, tip_force=force)
    assert q.sum() > 0.3
    kin = chain.kinematics(chain.state(0.0, q, np.zeros(4)))
    _, r = chain.joint_positions(q)
    link_f = np.zeros((4, 2))
    link_m = np.zeros(4)
    link_f[3] = force
    d = r[-1] - r[3]
    link_m[3] = d[0] * force[1] - d[1] * force[0]
    q_gen = chain.generalized_forces(kin, link_f, link_m)
    np.testing.assert_allclose(chain.stiffness @ q, chain.pressure_torque(2e5) + q_gen, rtol=1e-10)
    # (b) heavy damping, tip load updated from the current pose each step
    heavy = make_chain(cfg, damping_nms_per_rad=(0.2, 0.1, 0.05, 0.03))
    s = heavy.initial_state()
    for _ in range(3000):
        s = heavy.step(s, 2e5, q_ext=heavy.tip_generalized_force(s.q, force), dt=0.002)
    np.testing.assert_allclose(s.q, q, rtol=1e-4)  # settling + one-step lag of the load


# ----------------------------------------------------------------------------- dynamics
@pytest.mark.parametrize(
    "integrator,rho,tol",
    [("midpoint", 1.0, 2e-5), ("generalized_alpha", 1.0, 5e-5)],
)
def test_energy_conserved_undamped(cfg, integrator, rho, tol):
    """No damping, no load, 0.1 rad in every joint (coupled nonlinear motion), 1 s at 1 ms.

    Measured max |E - E0| / E0: midpoint 6.1e-6, generalized-alpha (rho_inf = 1) 2.4e-5;
    tolerances are about 3x and 2x these. Neither rule conserves energy exactly for a
    configuration-dependent mass matrix; the error is O(h^2) and bounded.
    """
    chain = make_chain(cfg, integrator=integrator, rho_infinity=rho, damping_nms_per_rad=(0.0,) * 4)
    s = chain.state(0.0, [0.1, 0.1, 0.1, 0.1], np.zeros(4))
    e0 = chain.energy(s)
    err = 0.0
    for _ in range(1000):
        s = chain.step(s, 0.0, dt=1e-3)
        err = max(err, abs(chain.energy(s) - e0) / e0)
    assert err < tol


def test_generalized_alpha_dissipates_with_rho_below_one(cfg):
    """rho_inf = 0.8 damps numerically: the undamped energy decreases (linear theory:
    Chung & Hulbert 1993), measured -2.2e-3 over 1 s at 5 ms, and not by more than 1 %."""
    chain = make_chain(cfg, rho_infinity=0.8, damping_nms_per_rad=(0.0,) * 4)
    s = chain.state(0.0, [0.1, 0.1, 0.1, 0.1], np.zeros(4))
    e0 = chain.energy(s)
    for _ in range(200):
        s = chain.step(s, 0.0, dt=5e-3)
    change = (chain.energy(s) - e0) / e0
    assert -1e-2 < change < 0.0


def _run(chain: Chain, dt: float, t_end: float) -> np.ndarray:
    s = chain.initial_state()
    for k in range(1, int(round(t_end / dt)) + 1):
        s = chain.step(s, 3e5 * math.sin(2 * math.pi * 4.0 * k * dt), dt=dt)
    return s.q


@pytest.mark.slow
@pytest.mark.parametrize("integrator", ["generalized_alpha", "midpoint"])
def test_integrator_second_order(cfg, integrator):
    """Error at T = 0.25 s against a dt = T/4096 reference as dt is halved (T/64..T/256,
    3.9 ms .. 0.98 ms). Driven at 4 Hz with 5x the default torque: joint angles reach
    0.3 rad (nonlinear). Measured orders: generalized-alpha 1.96, 1.99; midpoint 1.98, 2.00
    (from T/32: 1.81 and 1.89, still pre-asymptotic).
    """
    coeffs = tuple(5 * c for c in cfg.chain.torque_poly_coeffs)
    chain = make_chain(cfg, integrator=integrator, torque_poly_coeffs=coeffs)
    t_end = 0.25
    ref = _run(chain, t_end / 4096, t_end)
    assert np.max(np.abs(ref)) > 0.25
    errs = [np.max(np.abs(_run(chain, t_end / m, t_end) - ref)) for m in (64, 128, 256)]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    np.testing.assert_allclose(orders, 2.0, atol=0.1)


@pytest.mark.slow
@pytest.mark.parametrize("integrator", ["generalized_alpha", "midpoint"])
def test_accurate_at_20ms_when_driven(cfg, integrator):
    """Tip amplitude at 300 kPa, 1 Hz (in air) at dt = 20 ms vs 1 ms: measured 0.06 % apart."""

    def amplitude(dt):
        chain = make_chain(cfg, integrator=integrator)
        s, ys = chain.initial_state(), []
        for k in range(1, int(round(3.0 / dt)) + 1):
            t = k * dt
            ramp = 0.5 * (1 - math.cos(math.pi * min(t, 1.0)))
            s = chain.step(s, 3e5 * ramp * math.sin(2 * math.pi * t), dt=dt)
            if t > 2.0 - 1e-9:
                ys.append(chain.kinematics(s).tip_xy[1])
        return 0.5 * (max(ys) - min(ys))

    np.testing.assert_allclose(amplitude(0.02), amplitude(0.001), rtol=2e-3)


def test_newton_tangent_matches_finite_differences(cfg):
    """dynamics_terms: g = M(q) y + h(q, qd) and its analytic tangents (central differences)."""
    chain = make_chain(cfg)
    rng = np.random.default_rng(11)
    q, qd, y = rng.normal(0, 0.5, 4), rng.normal(0, 5, 4), rng.normal(0, 50, 4)
    m, g, g_q, g_v = chain.dynamics_terms(q, qd, y)
    np.testing.assert_allclose(m, chain.mass_matrix(q), rtol=1e-14)
    np.testing.assert_allclose(g, m @ y + chain.velocity_terms(q, qd), rtol=1e-13)
    eps = 1e-6
    fd_q, fd_v = np.empty((4, 4)), np.empty((4, 4))
    for k in range(4):
        e = np.zeros(4)
        e[k] = eps
        fd_q[:, k] = (
            chain.dynamics_terms(q + e, qd, y)[1] - chain.dynamics_terms(q - e, qd, y)[1]
        ) / (2 * eps)
        fd_v[:, k] = (
            chain.dynamics_terms(q, qd + e, y)[1] - chain.dynamics_terms(q, qd - e, y)[1]
        ) / (2 * eps)
    scale = np.max(np.abs(fd_q))
    np.testing.assert_allclose(g_q, fd_q, rtol=1e-6, atol=1e-8 * scale)  # O(eps^2) error
    np.testing.assert_allclose(g_v, fd_v, rtol=1e-6, atol=1e-8 * np.max(np.abs(fd_v)))


# ----------------------------------------------------------------------------- kinematics
def test_generalized_forces_match_virtual_work(cfg):
    chain = make_chain(cfg)
    rng = np.random.default_rng(7)
    q = rng.normal(0, 0.4, 4)
    f = rng.normal(0, 1, (4, 3))
    m = rng.normal(0, 0.1, (4, 3))
    tau = rng.normal(0, 0.1, 4)
    kin = chain.kinematics(chain.state(0.0, q, np.zeros(4)))
    q_gen = chain.generalized_forces(kin, f, m, joint_torques=tau)
    eps = 1e-6
    fd = np.empty(4)
    for j in range(4):
        dq = np.zeros(4)
        dq[j] = eps
        kp = chain.kinematics(chain.state(0.0, q + dq, np.zeros(4)))
        km = chain.kinematics(chain.state(0.0, q - dq, np.zeros(4)))
        dr = (kp.joint_xy - km.joint_xy) / (2 * eps)
        dphi = (kp.angle - km.angle) / (2 * eps)
        fd[j] = np.sum(f[:, :2] * dr) + m[:, 2] @ dphi + tau[j]
    np.testing.assert_allclose(q_gen, fd, rtol=1e-7)  # central differences, O(eps^2)
    # the (n,) moment form equals the z column of the (n, 3) form
    np.testing.assert_allclose(
        chain.generalized_forces(kin, f[:, :2], m[:, 2], tau), q_gen, rtol=1e-14
    )


def test_kinematics_against_finite_differences(cfg):
    """Velocities and accelerations are time derivatives of the positions along
    q(t) = q + qd t + qdd t^2 / 2 (central differences, step 1e-5 s)."""
    chain = make_chain(cfg)
    rng = np.random.default_rng(3)
    q, qd, qdd = rng.normal(0, 0.5, 4), rng.normal(0, 2, 4), rng.normal(0, 20, 4)
    from fishtail_twin.core.chain import ChainState

    def kin_at(t):
        z = np.zeros(4)
        return chain.kinematics(ChainState(t, q + qd * t + 0.5 * qdd * t * t, z, z, z, z))

    k0 = chain.kinematics(ChainState(0.0, q, qd, qdd, qdd, np.zeros(4)))
    h = 1e-5
    kp, km = kin_at(h), kin_at(-h)
    np.testing.assert_allclose(
        k0.joint_vel, (kp.joint_xy - km.joint_xy) / (2 * h), rtol=1e-7, atol=1e-10
    )
    np.testing.assert_allclose(k0.tip_vel, (kp.tip_xy - km.tip_xy) / (2 * h), rtol=1e-7, atol=1e-10)
    np.testing.assert_allclose(k0.omega, (kp.angle - km.angle) / (2 * h), rtol=1e-7)
    acc = (kp.joint_xy - 2 * k0.joint_xy + km.joint_xy) / h**2
    np.testing.assert_allclose(k0.joint_acc, acc, rtol=1e-4, atol=1e-4)  # 2nd difference
    np.testing.assert_allclose(k0.alpha, np.cumsum(qdd), rtol=1e-14)
    # frame convention of core.kinematics: positive q swings the tail (and tip) toward -y
    k1 = chain.kinematics(chain.state(0.0, [0.1, 0, 0, 0], np.zeros(4)))
    assert k1.tip_xy[1] < 0 and k1.joint_xy[1, 0] < 0
    tail = chain.robot.tail_length_m + chain.robot.fin_chord_m
    np.testing.assert_allclose(
        k1.tip_xy, [-tail * math.cos(0.1), -tail * math.sin(0.1)], rtol=1e-12
    )


def test_pressure_torque_is_odd_polynomial(cfg):
    chain = make_chain(
        cfg,
        torque_poly_order=2,
        torque_poly_coeffs=(1e-7, 1e-13, 2e-7, 0.0, 3e-7, 0.0, 4e-7, 5e-13),
    )
    p = 2e5
    expect = np.array([1e-7 * p + 1e-13 * p**2, 2e-7 * p, 3e-7 * p, 4e-7 * p + 5e-13 * p**2])
    np.testing.assert_allclose(chain.pressure_torque(p), expect, rtol=1e-14)
    np.testing.assert_allclose(chain.pressure_torque(-p), -expect, rtol=1e-14)
    assert np.all(chain.pressure_torque(0.0) == 0.0)


def test_pressure_torque_is_held_beyond_the_rated_pressure(cfg, caplog):
    chain = make_chain(
        cfg,
        torque_poly_order=2,
        torque_poly_coeffs=(1e-7, 1e-12, 2e-7, 0.0, 3e-7, 0.0, 4e-7, 5e-13),
        rated_pressure_pa=1.25e5,
    )
    at_rated = chain.pressure_torque(1.25e5)
    assert at_rated[0] == pytest.approx(1e-7 * 1.25e5 + 1e-12 * 1.25e5**2, rel=1e-14)
    with caplog.at_level("WARNING"):
        np.testing.assert_array_equal(chain.pressure_torque(3e5), at_rated)
        np.testing.assert_array_equal(chain.pressure_torque(-2e5), -at_rated)
    warnings = [r for r in caplog.records if "rated_pressure_pa" in r.getMessage()]
    assert len(warnings) == 1  # once per chain, naming the key
    assert "300000 Pa is above the chain's rated 125000 Pa" in warnings[0].getMessage()


def test_bar_thickness_taper(cfg):
    # 4 bars of 0.03 m, 0.025 -> 0.010 m: mid-bars at 1/8, 3/8, 5/8, 7/8 of the tail
    np.testing.assert_allclose(
        bar_mid_thickness(cfg.robot), 0.025 - 0.015 * np.array([1, 3, 5, 7]) / 8, rtol=1e-14
    )


# ----------------------------------------------------------------------------- bad input
def test_bad_inputs_raise_clear_errors(cfg):
    chain = make_chain(cfg)
    s = chain.initial_state()
    with pytest.raises(InputError, match="pressure_pa"):
        chain.step(s, float("nan"))
    with pytest.raises(InputError, match="q_ext.*shape"):
        chain.step(s, 0.0, q_ext=np.zeros(3))
    with pytest.raises(InputError, match="q_ext.*finite"):
        chain.step(s, 0.0, q_ext=np.array([0.0, np.inf, 0.0, 0.0]))
    with pytest.raises(InputError, match="added_mass"):
        chain.step(s, 0.0, added_mass=np.eye(3))
    with pytest.raises(InputError, match="dt"):
        chain.step(s, 0.0, dt=0.0)
    with pytest.raises(InputError, match="link_forces"):
        chain.generalized_forces(chain.kinematics(s), np.zeros((3, 2)), np.zeros(4))


def test_non_finite_state_raises_simulation_error(cfg):
    chain = make_chain(cfg)
    s = chain.initial_state()
    with pytest.raises(
        SimulationError, match=r"chain qdd (became non-finite|diverged) at t = 0\.020000"
    ):
        chain.step(s, 0.0, q_ext=np.full(4, 1e308))
    mid = make_chain(cfg, integrator="midpoint")
    with pytest.raises(
        SimulationError, match=r"chain qd (became non-finite|diverged) at t = 0\.020000"
    ):
        mid.step(mid.initial_state(), 0.0, q_ext=np.full(4, 1e308))
