"""Viscous drag: the flat-plate laws' values, the surge and cross-flow integrals against hand
calculations, and the Jacobian the implicit step uses."""

import dataclasses

import numpy as np
import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.swim.drag import Drag, friction_coefficient


@pytest.fixture(scope="module")
def cfg():
    return load_config()


@pytest.fixture(scope="module")
def drag(cfg):
    return Drag(cfg.robot, cfg.swim)


def test_flat_plate_laws():
    # Blasius: 1.328 / sqrt(Re); ITTC 1957: 0.075 / (log10 Re - 2)^2
    assert friction_coefficient(1e5, "blasius", 1e3)[0] == pytest.approx(1.328 / 316.2278, 1e-6)
    assert friction_coefficient(1e6, "ittc57", 1e3)[0] == pytest.approx(0.075 / 16.0, 1e-12)
    # held below the floor: value of the floor, zero slope
    cf, dcf = friction_coefficient(10.0, "blasius", 1e3)
    assert cf == pytest.approx(1.328 / np.sqrt(1e3)) and dcf == 0.0
    for law in ("blasius", "ittc57"):
        cf, dcf = friction_coefficient(5e4, law, 1e3)
        h = 1.0
        num = (
            friction_coefficient(5e4 + h, law, 1e3)[0] - friction_coefficient(5e4 - h, law, 1e3)[0]
        )
        assert dcf == pytest.approx(num / (2 * h), rel=1e-5)


def test_surge_drag_by_hand(cfg, drag):
    u = 0.2
    g = drag.geometry
    re = u * g.length_m / cfg.robot.water_kinematic_viscosity_m2_s
    expected = 0.5 * 1000.0 * g.wetted_area_m2 * cfg.swim.form_factor * 1.328 / np.sqrt(re) * u**2
    f, _ = drag.force(np.array([u, 0.0, 0.0]))
    np.testing.assert_allclose(f, [-expected, 0.0, 0.0], rtol=1e-12, atol=1e-15)
    assert -drag.force(np.array([-u, 0.0, 0.0]))[0][0] == pytest.approx(-expected)  # odd


def test_pure_sway_cross_flow_drag_by_hand(cfg, drag):
    v = 0.05
    g = drag.geometry
    cd = cfg.swim.cross_flow_drag_coefficient
    f, _ = drag.force(np.array([0.0, v, 0.0]))
    np.testing.assert_allclose(f[1], -0.5 * 1000.0 * cd * g.lateral_area_m2 * v * v, rtol=1e-12)
    moment = -0.5 * 1000.0 * cd * v * v * float(g.lateral_weight_m2 @ g.lateral_x_m)
    np.testing.assert_allclose(f[2], moment, rtol=1e-12)
    # more of the lateral area lies ahead of joint 1 than behind it: a sway to +y turns
    # the nose to -y (negative yaw moment)
    assert f[2] < 0.0


def test_jacobian_matches_finite_differences(drag):
    rng = np.random.default_rng(1)
    for _ in range(5):
        nu = rng.normal(scale=[0.1, 0.03, 0.3])
        _, jac = drag.force(nu)
        num = np.zeros((3, 3))
        for j in range(3):
            e = np.zeros(3)
            e[j] = 1e-7
            num[:, j] = (drag.force(nu + e)[0] - drag.force(nu - e)[0]) / 2e-7
        np.testing.assert_allclose(jac, num, rtol=1e-5, atol=1e-9)


def test_zero_coefficients_mean_no_drag_and_the_speed_for_a_thrust(cfg, drag):
    off = Drag(cfg.robot, dataclasses.replace(cfg.swim, cross_flow_drag_coefficient=0.0))
    assert off.force(np.array([0.0, 0.1, 0.5]))[0] == pytest.approx(np.zeros(3))
    u = drag.speed_for(0.002)
    assert -drag.surge(u)[0] == pytest.approx(0.002, rel=1e-9)
    assert drag.speed_for(0.0) == 0.0
