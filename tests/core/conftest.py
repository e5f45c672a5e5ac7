"""Fixtures shared by the core tests."""

from __future__ import annotations

import dataclasses

import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.chain import Chain


@pytest.fixture(scope="module")
def cfg():
    """The default configuration (msgs_config/)."""
    return load_config()


@pytest.fixture
def one_link(cfg):
    """Factory: a one-bar chain (L = 0.03 m, k = 0.5 N*m/rad, undamped, default fin)."""

    def make(**chain_changes) -> Chain:
        robot = dataclasses.replace(cfg.robot, n_links=1, link_length_m=(0.03,))
        chain = dataclasses.replace(
            cfg.chain,
            n_joints=1,
            stiffness_nm_per_rad=(0.5,),
            damping_nms_per_rad=(0.0,),
            torque_poly_order=1,
            torque_poly_coeffs=(1e-7,),
            **chain_changes,
        )
        return Chain(robot, chain)

    return make


@pytest.fixture(scope="session")
def default_sweep_pressures():
    """The pressures of the default-robot sweep, Pa."""
    return (75e3, 150e3, 225e3, 300e3)


@pytest.fixture(scope="session")
def default_sweep_rows(default_sweep_pressures):
    """The coupled twin with the panel method at the default robot, 1 Hz, still water,
    75-300 kPa, 6 cycles (2 start-up cycles dropped): one run for the session (the physics
    checks of test_twin_results.py and the pins of test_regression_pins.py read it)."""
    from fishtail_twin.core.sweep import run_sweep

    return run_sweep(load_config(), default_sweep_pressures, [1.0], jobs=1, cycles=6)
