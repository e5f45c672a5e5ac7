"""Torque sizing against the coupled twin: the secant iteration reaches the target amplitude
(checked with the cheap stand-in water; the default chain.yaml was sized with the panel
method, see docs/chain_defaults.md)."""

import dataclasses

import numpy as np

from fishtail_twin.core.chain.sizing import scale_torque, size_torque_in_water


def test_scale_torque_multiplies_every_coefficient(cfg):
    scaled = scale_torque(cfg, 1.5)
    np.testing.assert_allclose(
        scaled.chain.torque_poly_coeffs, 1.5 * np.asarray(cfg.chain.torque_poly_coeffs)
    )


def test_secant_sizing_reaches_target_amplitude(cfg):
    standin = dataclasses.replace(cfg, hydro=dataclasses.replace(cfg.hydro, model="standin"))
    sized, runs = size_torque_in_water(standin, target_m=0.03, cycles=4, log=lambda _m: None)
    factor, amp = runs[-1]
    np.testing.assert_allclose(amp, 0.03, rtol=0.01)  # the requested tolerance
    assert len(runs) <= 4 and factor != 1.0
    np.testing.assert_allclose(
        sized.chain.torque_poly_coeffs, factor * np.asarray(cfg.chain.torque_poly_coeffs)
    )
