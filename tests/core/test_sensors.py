"""The simulated sensors' numerics: low-pass, latency, seeded noise, load cell, IMU."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fishtail_twin.config import load_config, load_named_section
from fishtail_twin.core.chain import Chain, ChainState
from fishtail_twin.core.sensors.filters import Delay, LowPass
from fishtail_twin.core.sensors.model import SensorModel, sensor_model
from fishtail_twin.core.sensors.signals import imu, load_cell
from fishtail_twin.core.swim.multibody import BodyMotion
from fishtail_twin.errors import ConfigError

DT = 0.02


@pytest.fixture(scope="module")
def sensors():
    return load_named_section("sensors")


@pytest.mark.parametrize("order", [1, 2])
def test_lowpass_dc_gain_and_cutoff(order):
    fc = 5.0
    lp = LowPass(order, fc, DT, 1)
    ys = [lp.push(np.array([1.0]))[0] for _ in range(20)]
    assert ys == pytest.approx([1.0] * 20, abs=1e-12)  # starts in its steady state
    lp = LowPass(order, fc, DT, 1)
    t = np.arange(4000) * DT
    x = np.sin(2 * np.pi * fc * t)
    y = np.array([lp.push(np.array([v]))[0] for v in x])
    amplitude = 0.5 * (y[-500:].max() - y[-500:].min())
    assert amplitude == pytest.approx(1 / np.sqrt(2), rel=2e-2)  # -3 dB at the cutoff


def test_lowpass_refuses_a_cutoff_above_nyquist(sensors):
    bad = dataclasses.replace(sensors, wrench=dataclasses.replace(sensors.wrench, cutoff_hz=30.0))
    with pytest.raises(ConfigError, match=r"sensors.yaml: key 'wrench.cutoff_hz'.*Nyquist"):
        sensor_model(bad, "wrench", DT, 4)


@pytest.mark.parametrize("latency", [0.0, 0.04, 0.05, 0.013])
def test_delay_is_exact_on_a_ramp(latency):
    d = Delay(latency, DT)
    t = np.arange(50) * DT
    out = np.array([d.push(np.array([v]))[0] for v in 1.0 + 3.0 * t])
    expected = 1.0 + 3.0 * np.maximum(t - latency, 0.0)  # held at the first sample before
    assert out == pytest.approx(expected, abs=1e-12)


def test_noise_is_seeded_and_has_its_level(sensors):
    spec = sensors.joint_states
    a = SensorModel(spec, DT, [0.01] * 3, [0.5] * 3)
    b = SensorModel(spec, DT, [0.01] * 3, [0.5] * 3)
    other = SensorModel(dataclasses.replace(spec, seed=spec.seed + 1), DT, [0.01] * 3, [0.5] * 3)
    x = np.zeros(3)
    ya = np.array([a.push(x) for _ in range(4000)])
    yb = np.array([b.push(x) for _ in range(4000)])
    yo = np.array([other.push(x) for _ in range(10)])
    assert np.array_equal(ya, yb)
    assert not np.array_equal(ya[:10], yo)
    assert ya.mean() == pytest.approx(0.5, abs=1e-3)  # the bias
    assert ya.std() == pytest.approx(0.01, rel=0.05)
    clean = SensorModel(spec, DT, [0.01] * 3, [0.5] * 3, noise=False)
    assert np.array_equal(clean.push(x), x + 0.5)


def _trajectory(chain: Chain, t: float) -> ChainState:
    """An analytic joint motion (rad) and its derivatives."""
    w = np.array([2.0, 3.1, 4.3, 5.7])
    a = np.array([0.3, -0.4, 0.5, 0.35])
    q = a * np.sin(w * t)
    qd = a * w * np.cos(w * t)
    qdd = -a * w**2 * np.sin(w * t)
    return ChainState(t, q, qd, qdd, qdd, np.zeros(4))


def test_load_cell_is_the_momentum_balance():
    """F_cell = F_h - dP/dt and M_cell = M_h - dL_O/dt, with P and L of the links taken
    by finite differences of their positions (central, step 1e-4 s)."""
    cfg = load_config()
    chain = Chain(cfg.robot, cfg.chain)
    inertia = chain.inertia

    def momentum(t: float) -> tuple[np.ndarray, float]:
        h = 1e-6
        pos = []
        for s in (t - h, t + h):
            kin = chain.kinematics(_trajectory(chain, s))
            c = inertia.com_x[:, None] * np.c_[np.cos(kin.angle), np.sin(kin.angle)]
            pos.append((kin.joint_xy + c, kin.angle))
        v = (pos[1][0] - pos[0][0]) / (2 * h)
        w = (pos[1][1] - pos[0][1]) / (2 * h)
        r = 0.5 * (pos[0][0] + pos[1][0])
        p = (inertia.mass[:, None] * v).sum(0)
        lz = float(np.sum(inertia.mass * (r[:, 0] * v[:, 1] - r[:, 1] * v[:, 0])))
        return p, lz + float(inertia.inertia_com @ w)

    t, h = 0.37, 1e-4
    force, moment = np.array([0.01, -0.2, 0.0]), np.array([0.0, 0.0, 0.03])
    cell = load_cell(inertia, chain.kinematics(_trajectory(chain, t)), force, moment)
    (p0, l0), (p1, l1) = momentum(t - h), momentum(t + h)
    dp, dl = (p1 - p0) / (2 * h), (l1 - l0) / (2 * h)
    assert cell[:2] == pytest.approx(force[:2] - dp, rel=1e-5, abs=1e-9)
    assert cell[5] == pytest.approx(moment[2] - dl, rel=1e-5, abs=1e-9)
    # at rest it reads the water's wrench; about x_P = 0.1 m, M_z - x_P F_y
    rest = chain.initial_state()
    still = load_cell(inertia, chain.kinematics(rest), force, moment, 0.1)
    assert still == pytest.approx([*force, 0.0, 0.0, moment[2] - 0.1 * force[1]], abs=1e-15)


def test_imu_reads_g_at_rest_and_the_rotation():
    at_rest = imu(BodyMotion(0.0, np.zeros(3), np.zeros(3), np.zeros(3)), 0.1, 9.81)
    assert at_rest == pytest.approx([0, 0, 0, 0, 0, 0, 9.81])
    # yaw rate r, yaw acceleration a: at x_P the point moves on a circle about the origin
    spin = imu(BodyMotion(0.0, np.array([1.0, 2.0, 0.3]), np.array([0, 0, 2.0]),
                          np.array([0.5, -0.2, 3.0])), 0.1, 9.81)  # fmt: skip
    assert spin == pytest.approx([0.3, 0, 0, 2.0, 0.5 - 4.0 * 0.1, -0.2 + 3.0 * 0.1, 9.81])
