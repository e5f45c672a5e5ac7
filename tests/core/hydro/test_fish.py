"""FishHydro on the default fish mesh: loads, added mass, consistency, bad input."""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.core.hydro.fish import FishHydro
from fishtail_twin.errors import ConfigError, HydroError

FREQ = 1.0
AMP = np.array([0.08, 0.12, 0.16, 0.2])  # rad; a travelling wave, tip swing +-5.3 cm
LAG = np.arange(4) * 0.5


@pytest.fixture(scope="module")
def cfg():
    return load_config()


@pytest.fixture(scope="module")
def chain(cfg):
    return Chain(cfg.robot, cfg.chain)


def kinematics(chain, t, amp=AMP):
    w = 2 * np.pi * FREQ
    ph = w * t - LAG
    q, qd, qdd = amp * np.sin(ph), amp * w * np.cos(ph), -amp * w * w * np.sin(ph)
    return chain.kinematics(ChainState(t, q, qd, qdd, qdd, np.zeros(4)))


@pytest.fixture(scope="module")
def swimming(cfg, chain):
    """Two beat cycles at 25 steps per cycle, still water, free wake."""
    water = FishHydro(cfg.robot, cfg.hydro)
    n = 25
    loads = [water.step(kinematics(chain, k / (n * FREQ))) for k in range(2 * n + 1)]
    return water, loads, n


def test_loads_are_complete_and_finite(swimming):
    water, loads, _ = swimming
    last = loads[-1]
    assert last.joint_torques.shape == (4,) and last.added_mass.shape == (4, 4)
    assert last.link_forces.shape == (4, 3) and last.link_moments.shape == (4, 3)
    for v in (last.joint_torques, last.force, last.moment, last.link_forces, last.link_moments):
        assert np.isfinite(v).all()
    assert np.isfinite(last.power)
    # plot/marker geometry
    assert water.panel_vertices().shape == (water.n_panels, 4, 3)
    wv, mu = water.wake_vertices(), water.wake_strengths()
    assert wv.shape[0] == mu.shape[0] == water.wake.n_rows * water.geometry.mesh.n_te
    assert water.wake.n_rows <= water.hydro.wake_max_rows


def test_power_is_generalized_force_times_rate(swimming, chain):
    """Virtual work: sum_j Q_j qd_j = sum_P f_P . V_P = -power (fixed fore body)."""
    _, loads, n = swimming
    for k in (10, 2 * n):
        kin = kinematics(chain, k / (n * FREQ))
        np.testing.assert_allclose(loads[k].joint_torques @ kin.qd, -loads[k].power, rtol=1e-9)


def test_swimming_thrust_and_symmetry(swimming):
    _, loads, n = swimming
    cyc = loads[n + 1 :]
    thrust = np.mean([ld.force[0] for ld in cyc])
    side = np.array([ld.force[1] for ld in cyc])
    power = np.mean([ld.power for ld in cyc])
    # Lighthill (elongated-body theory, J. Fluid Mech. 44 (1970) 265): T ~ 1/2 m <hdot^2>,
    # m = pi/4 rho s^2: 0.11 N at +-5.3 cm, 1 Hz; measured 0.095 N
    assert thrust > 0 and power > 0
    assert abs(side.mean()) < 0.2 * np.ptp(side)  # symmetric beat: mean side force small
    assert 1e-3 < thrust < 1.0


def test_added_mass_matrix(swimming):
    m_a = swimming[1][-1].added_mass
    np.testing.assert_allclose(m_a, m_a.T, rtol=1e-12)
    assert np.all(np.linalg.eigvalsh(m_a) > 0)
    # slender-body order of magnitude (Lighthill 1960): m' = rho pi (h/2)^2, int m' x^2 dx
    # over the ~0.17 m tail+fin is 3e-3 - 6e-3 kg m^2 for joint 1
    assert 1e-3 < m_a[0, 0] < 1e-2


def test_added_mass_reaction_from_rest(cfg, chain):
    """Start from rest with a small constant acceleration: the joint torques are the
    added-mass reaction -M_a a_seen (a_seen: the backward difference the loads report)."""
    water = FishHydro(cfg.robot, cfg.hydro)
    acc = np.array([1.0, -0.5, 0.8, 0.3])
    dt = 1e-3
    for k in range(4):
        t = k * dt
        kin = chain.kinematics(ChainState(t, 0.5 * acc * t * t, acc * t, acc, acc, np.zeros(4)))
        loads = water.step(kin)
    expected = -loads.added_mass @ loads.added_mass_acceleration
    np.testing.assert_allclose(loads.added_mass_acceleration, acc, rtol=1e-6)
    # measured: agreement to 0.1 % (wake and velocity terms are small this early)
    np.testing.assert_allclose(
        loads.joint_torques, expected, rtol=0.05, atol=1e-3 * np.abs(expected).max()
    )


def test_retry_and_copy_are_exact(cfg, chain):
    water = FishHydro(cfg.robot, cfg.hydro)
    for k in range(3):
        water.step(kinematics(chain, 0.02 * k))
    twin = copy.deepcopy(water)
    a = water.step(kinematics(chain, 0.06))
    b = water.step(kinematics(chain, 0.06))  # retry of the same time
    c = twin.step(kinematics(chain, 0.06))
    np.testing.assert_array_equal(a.joint_torques, b.joint_torques)
    np.testing.assert_array_equal(a.joint_torques, c.joint_torques)


def test_bad_kinematics(cfg, chain):
    water = FishHydro(cfg.robot, cfg.hydro)
    kin = kinematics(chain, 0.0)
    bad = dataclasses.replace(kin, omega=np.array([0.0, np.nan, 0.0, 0.0]))
    with pytest.raises(HydroError, match=r"non-finite omega\[1\]"):
        water.step(bad)
    with pytest.raises(HydroError, match="q has 3 links"):
        water.step(dataclasses.replace(kin, q=kin.q[:3]))
    water.step(kin)
    with pytest.raises(HydroError, match="time must increase"):
        water.step(kinematics(chain, -0.1))


@pytest.mark.slow
def test_towed_fish(cfg, chain):
    """U = 0.2 m/s: a straight fish feels no force (d'Alembert); a beating one thrusts."""
    towed = dataclasses.replace(cfg.hydro, free_stream_speed_m_s=0.2)
    still = FishHydro(cfg.robot, towed)
    zero = np.zeros(4)
    for k in range(30):
        loads = still.step(chain.kinematics(ChainState(k / 50, zero, zero, zero, zero, zero)))
    # scale: q A_frontal = 0.5 rho U^2 (pi/4 0.07 0.10) = 0.11 N; measured 3.6e-6 N
    assert abs(loads.force[0]) < 1e-3 and abs(loads.force[1]) < 1e-6
    # the wake is carried downstream (-x) at about U from the trailing edge (x = -0.17 m)
    assert still.wake.lines[..., 0].min() < -0.17 - 0.9 * 0.2 * 29 / 50
    beating = FishHydro(cfg.robot, towed)
    thrust = [beating.step(kinematics(chain, k / 50)).force[0] for k in range(101)]
    assert np.mean(thrust[51:]) > 0  # measured 0.078 N (0.084 N in still water)


def _thrust_kinks(cfg, chain, fade_rows: int, rows: int = 10, n: int = 50):
    """Largest |second difference| of the thrust (N) before and after the wake starts being
    truncated, for a smooth travelling wave (half of AMP) in still water."""
    hyd = dataclasses.replace(cfg.hydro, wake_max_rows=rows, wake_fade_rows=fade_rows)
    water = FishHydro(cfg.robot, hyd)
    fx = np.array(
        [water.step(kinematics(chain, k / n, amp=0.5 * AMP)).force[0] for k in range(1, 2 * n + 1)]
    )
    d2 = np.abs(np.diff(fx, 2))
    return d2[2 : rows - 2].max(), d2[rows:].max()


@pytest.mark.slow
def test_wake_truncation_does_not_kick_the_loads(cfg, chain):
    # Dropping the oldest wake row in one step while it is still next to the fin is a step
    # in the right-hand side, i.e. an impulse in dmu/dt. Measured here (10 rows, 50 steps
    # per cycle), largest thrust kink before / after the first drop: 0.79 / 2.36 mN with
    # the abrupt drop, 0.85 / 0.92 mN with the oldest 3 rows faded out. (With the closed
    # 2 mm fin it was 2.0 / 352 mN: the lattice feels old rows through their velocity,
    # the closed fin through their potential jump.)
    before, after = _thrust_kinks(cfg, chain, fade_rows=3)
    assert after < 1.5 * before, (before, after)
    before0, after0 = _thrust_kinks(cfg, chain, fade_rows=0)
    assert after0 > 2.0 * before0  # the abrupt drop: this test discriminates


def test_wake_fade_rows_must_be_below_max_rows(cfg):
    # The config refuses it (so `fishtail-twin config` does); the solver keeps its own check.
    with pytest.raises(ConfigError, match="wake_fade_rows"):
        dataclasses.replace(cfg.hydro, wake_max_rows=4, wake_fade_rows=4)
