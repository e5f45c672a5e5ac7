"""The derived default chain (chain_defaults) and its provisional strip-theory water model."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from fishtail_twin.cli import main
from fishtail_twin.core.chain import Chain
from fishtail_twin.core.chain import defaults as cd

#: The beam-theory chain.yaml was derived with the placeholder E = 0.75 MPa, before the FE
#: stage cited RTV 25's modulus (0.92 MPa, Gent 1958) in robot.yaml.
BEAM_DERIVATION_E_PA = 0.75e6


def test_chain_yaml_holds_the_derived_defaults(cfg):
    robot = dataclasses.replace(cfg.robot, silicone_youngs_modulus_pa=BEAM_DERIVATION_E_PA)
    derived, e = cd.default_chain_config(robot, cfg.chain)
    # chain.yaml stores 4 significant digits of the derivation
    for key in ("stiffness_nm_per_rad", "damping_nms_per_rad", "torque_poly_coeffs"):
        np.testing.assert_allclose(getattr(cfg.chain, key), getattr(derived, key), rtol=5e-4)
    assert 0.0 < e < 1.0


def test_beam_stiffness_by_hand(cfg):
    # bar 1: t = 0.023125 m (mid-bar of the 0.025 -> 0.010 m taper), E = 0.75 MPa, h = 0.05 m
    k1 = 0.75e6 * 0.05 * 0.023125**3 / 12 / 0.03
    robot = dataclasses.replace(cfg.robot, silicone_youngs_modulus_pa=BEAM_DERIVATION_E_PA)
    np.testing.assert_allclose(cd.beam_stiffness(robot)[0], k1, rtol=1e-14)


def test_strip_added_mass_one_link(one_link):
    """One rigid link swinging about its joint: M_a = int m_a(x) x^2 dx, exact for Gauss."""
    chain = one_link()
    robot = chain.robot
    L, c, rho = 0.03, robot.fin_chord_m, robot.water_density_kg_m3
    m_b = rho * np.pi * (robot.tail_height_m / 2) ** 2
    m_f = rho * np.pi * (robot.fin_span_m / 2) ** 2
    expect = m_b * L**3 / 3 + m_f * ((L + c) ** 3 - L**3) / 3
    m_a = cd.strip_added_mass(chain, cd.strip_model(robot))
    np.testing.assert_allclose(m_a[0, 0], expect, rtol=1e-12)


def test_strip_drag_dissipates(cfg):
    """qd . Q_drag = -sum 1/2 rho C_D b w |v_n|^3 (power of the drag), at a bent pose."""
    chain = Chain(cfg.robot, cfg.chain)
    strips = cd.strip_model(cfg.robot)
    q, qd = np.array([0.2, -0.1, 0.3, 0.1]), np.array([1.0, -2.0, 3.0, 0.5])
    v_n = cd.strip_jacobian(chain, strips, q) @ qd
    power = -np.sum(
        0.5 * strips.rho * cd.DRAG_COEFF * strips.height * strips.weight * np.abs(v_n) ** 3
    )
    np.testing.assert_allclose(qd @ cd.strip_drag_forces(chain, strips, q, qd), power, rtol=1e-12)
    # v_n from the Jacobian equals the normal component of the link-kinematics velocity
    kin = chain.kinematics(chain.state(0.0, q, qd))
    i, x = strips.link[3], strips.x_local[3]
    r = kin.to_world(i, np.array([[x, 0.0]]))[0]
    d = r - kin.joint_xy[i]
    v = kin.joint_vel[i] + kin.omega[i] * np.array([-d[1], d[0]])
    normal = np.array([-np.sin(kin.angle[i]), np.cos(kin.angle[i])])
    np.testing.assert_allclose(v_n[3], v @ normal, rtol=1e-12)


@pytest.mark.slow
def test_time_domain_tip_amplitude_matches_linear_estimate(cfg):
    """300 kPa, 1 Hz, provisional water, with the strip-sized torque (before the panel
    factor): the describing-function estimate is 2.500 cm by construction; the time-domain
    run with quadratic drag agrees within 2 %."""
    coeffs = tuple(c / cd.PANEL_TORQUE_FACTOR for c in cfg.chain.torque_poly_coeffs)
    strip_sized = dataclasses.replace(cfg.chain, torque_poly_coeffs=coeffs)
    chain = Chain(cfg.robot, strip_sized)
    linear, _ = cd.harmonic_tip_amplitude(chain, 3e5, 1.0)
    np.testing.assert_allclose(linear, cd.TARGET_TIP_AMPLITUDE_M, rtol=1e-3)  # yaml rounding
    simulated = cd.simulated_tip_amplitude(chain, 3e5, 1.0)
    np.testing.assert_allclose(simulated, linear, rtol=0.02)


@pytest.mark.slow
def test_chain_info_json(capsys):
    assert main(["chain-info", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    air, water = out["natural_frequencies_air_hz"], out["natural_frequencies_water_hz"]
    assert len(air) == 4 and all(w < a for w, a in zip(water, air, strict=True))
    assert main(["chain-info", "--frequency", "-1"]) == 2
