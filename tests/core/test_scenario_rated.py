"""A run above the chain's rated pressure is refused with one line, before anything runs."""

from __future__ import annotations

import dataclasses

import pytest

from fishtail_twin.core.scenario import Case, configure
from fishtail_twin.errors import InputError


def fe_rated(cfg, rated_pa: float = 1.25e5):
    chain = dataclasses.replace(cfg.chain, rated_pressure_pa=rated_pa)
    return dataclasses.replace(cfg, chain=chain)


def test_amplitude_above_the_chains_rated_pressure_is_refused(cfg):
    rated = fe_rated(cfg)  # pump.yaml's amplitude is 300 kPa
    with pytest.raises(InputError) as err:
        configure(rated, Case())
    text = str(err.value)
    assert "\n" not in text
    assert "peak pressure 300000 Pa is above the chain's rated 125000 Pa" in text
    assert "rated_pressure_pa" in text and "--pressure <= 125000" in text
    with pytest.raises(InputError, match="above the chain's rated"):
        configure(rated, Case(pressure_pa=1.3e5))


def test_at_the_rated_pressure_it_runs_and_a_bias_counts(cfg):
    rated = fe_rated(cfg)
    assert configure(rated, Case(pressure_pa=1.25e5)).pump.amplitude_pa == 1.25e5
    pump = dataclasses.replace(rated.pump, amplitude_pa=1.25e5, bias_pa=1e4)
    with pytest.raises(InputError, match="peak pressure 135000 Pa"):
        configure(dataclasses.replace(rated, pump=pump), Case())
    direct = dataclasses.replace(rated, pump=dataclasses.replace(rated.pump, mode="direct"))
    configure(direct, Case())  # commands, not an amplitude: the chain holds the torque
