"""Fixtures shared by the chain tests."""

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
