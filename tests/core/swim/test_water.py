"""The water around a moving fish: at a constant surge U the free-swimming panel method is the
towed one term by term; the wake keeps its world position; a retry re-solves a step; the
stand-in extends its strips to the body DOFs."""

import dataclasses

import numpy as np
import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.core.hydro.fish import FishHydro
from fishtail_twin.core.hydro.standin import StandInHydro
from fishtail_twin.core.swim.multibody import BodyMotion
from fishtail_twin.core.swim.water import SwimmingHydro, SwimmingStandIn, move_wake
from fishtail_twin.errors import InputError


@pytest.fixture(scope="module")
def cfg():
    return load_config()


def _kinematics(chain, k, dt=0.02):
    """A travelling wave on the tail (tip about +-2.5 cm at 1 Hz)."""
    amp, lag, w = np.array([0.08, 0.12, 0.16, 0.2]), np.arange(4) * 0.5, 2 * np.pi
    t = dt * k
    ph = w * t - lag
    q, qd, qdd = amp * np.sin(ph), amp * w * np.cos(ph), -amp * w * w * np.sin(ph)
    return chain.kinematics(ChainState(t, q, qd, qdd, qdd, np.zeros(4)))


def test_constant_surge_is_the_towed_fish_term_by_term(cfg):
    """K&P ch. 13: the body's velocity as the kinematic velocity with the wake in the world,
    or as a free stream with the wake in the body frame: the same problem for steady U."""
    u = 0.15
    chain = Chain(cfg.robot, cfg.chain)
    towed = FishHydro(cfg.robot, dataclasses.replace(cfg.hydro, free_stream_speed_m_s=u))
    free = SwimmingHydro(cfg.robot, cfg.hydro)
    yaw = []
    for k in range(40):
        kin = _kinematics(chain, k)
        a = towed.step(kin)
        b = free.step(
            kin, BodyMotion(kin.t, np.array([u * kin.t, 0, 0]), np.array([u, 0, 0]), np.zeros(3))
        )
        np.testing.assert_allclose(b.force, a.force, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(b.joint_torques, a.joint_torques, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(b.added_mass, a.added_mass, rtol=1e-9, atol=1e-15)
        # the generalized load's body rows are the force and the yaw moment about joint 1
        # (by virtual work at each panel's mean corner, where the moment takes the centroid:
        # they differ at the mesh's discretization level, 0.7 % at most here)
        np.testing.assert_allclose(b.generalized[:2], b.force[:2], rtol=1e-12)
        yaw.append((b.generalized[2], b.moment[2]))
        # power through the water: the towed value less the thrust's work F_x U
        np.testing.assert_allclose(b.power, a.power - a.force[0] * u, rtol=1e-9, atol=1e-12)
    yaw = np.array(yaw)
    assert np.max(np.abs(yaw[:, 0] - yaw[:, 1])) < 0.01 * np.max(np.abs(yaw[:, 1]))
    m_a = b.generalized_added_mass
    np.testing.assert_allclose(m_a, m_a.T, atol=1e-15)
    # sway added mass of the deep fore body is of order rho pi (h/2)^2 L: ~1.4 kg
    assert 1.0 < m_a[1, 1] < 2.0 and 0.0 < m_a[0, 0] < 0.2 * m_a[1, 1]


def test_the_wake_keeps_its_world_position_under_any_body_motion(cfg):
    chain = Chain(cfg.robot, cfg.chain)
    water = SwimmingHydro(cfg.robot, cfg.hydro)
    for k in range(3):
        water.step(_kinematics(chain, k))
    wake = water.wake
    pose0, pose1 = np.array([0.3, -0.1, 0.4]), np.array([0.35, -0.02, 0.55])
    moved = move_wake(wake, pose0, pose1)

    def world(lines, pose):
        c, s = np.cos(pose[2]), np.sin(pose[2])
        return lines[..., :2] @ np.array([[c, -s], [s, c]]).T + pose[:2]

    np.testing.assert_allclose(world(moved.lines, pose1), world(wake.lines, pose0), atol=1e-15)
    back = move_wake(moved, pose1, pose0)
    np.testing.assert_allclose(back.lines, wake.lines, atol=1e-15)
    np.testing.assert_allclose(moved.lines[..., 2], wake.lines[..., 2])
    assert np.array_equal(moved.mu, wake.mu)


def test_at_rest_it_is_the_clamped_fish_and_a_retry_resolves_the_step(cfg):
    chain = Chain(cfg.robot, cfg.chain)
    clamped, free = FishHydro(cfg.robot, cfg.hydro), SwimmingHydro(cfg.robot, cfg.hydro)
    for k in range(6):
        kin = _kinematics(chain, k)
        a, b = clamped.step(kin), free.step(kin)
        np.testing.assert_allclose(b.joint_torques, a.joint_torques, rtol=1e-10, atol=1e-14)
    again = free.step(kin, BodyMotion.at_rest(kin.t))
    np.testing.assert_allclose(again.generalized, b.generalized, rtol=1e-12, atol=1e-15)


def test_a_current_is_refused(cfg):
    towed = dataclasses.replace(cfg.hydro, free_stream_speed_m_s=0.1)
    with pytest.raises(InputError, match="free_stream_speed_m_s"):
        SwimmingHydro(cfg.robot, towed)
    with pytest.raises(InputError, match="free_stream_speed_m_s"):
        SwimmingStandIn(cfg.robot, towed)


def test_standin_at_rest_is_the_clamped_standin_and_extends_its_added_mass(cfg):
    chain = Chain(cfg.robot, cfg.chain)
    clamped, free = StandInHydro(cfg.robot, cfg.hydro), SwimmingStandIn(cfg.robot, cfg.hydro)
    kin = _kinematics(chain, 7)
    a, b = clamped.step(kin), free.step(kin)
    np.testing.assert_allclose(b.joint_torques, a.joint_torques, rtol=1e-12)
    np.testing.assert_allclose(b.generalized_added_mass[3:, 3:], a.added_mass, rtol=1e-12)
    # strips sway with the body: their lateral added mass, the tail's and fin's
    # rho pi (h/2)^2 per length over 0.17 m, about 0.3-0.4 kg
    assert 0.2 < b.generalized_added_mass[1, 1] < 0.6
    # a body moving at (u, v, r) moves the strips: the loads change
    moving = free.step(kin, BodyMotion(kin.t, np.zeros(3), np.array([0.1, 0.02, 0.3]), np.zeros(3)))
    assert not np.allclose(moving.generalized, b.generalized)
