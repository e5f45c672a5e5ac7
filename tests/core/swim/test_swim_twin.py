"""The free-swimming twin, coupled with the panel method (coarse mesh, 0.5 x every panel
count, where the physics allows; the default mesh's numbers are in docs/free_swimming.md):
held DOFs reproduce the clamped twin, the momentum balance at the self-propelled speed,
the recoil, a straight path under symmetric pumping, steering by the pump bias, speed
against pressure, and divergence reported with the quantity and the time."""

import dataclasses

import numpy as np
import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.scenario import Case, make_water, run_case
from fishtail_twin.core.studies import scale_mesh
from fishtail_twin.core.swim.cruise import run_from_cruise
from fishtail_twin.core.swim.drag import Drag
from fishtail_twin.core.swim.scenario import run_swim_case
from fishtail_twin.core.swim.twin import SwimTwin
from fishtail_twin.core.swim.water import make_swim_water
from fishtail_twin.core.twin import Twin
from fishtail_twin.errors import SimulationError


@pytest.fixture(scope="module")
def coarse():
    return scale_mesh(load_config(), 0.5)


def _variant(cfg, pressure=None, bias=0.0, **swim):
    amplitude = cfg.pump.amplitude_pa if pressure is None else pressure
    pump = dataclasses.replace(cfg.pump, bias_pa=bias, amplitude_pa=amplitude)
    return dataclasses.replace(cfg, pump=pump, swim=dataclasses.replace(cfg.swim, **swim))


@pytest.mark.parametrize("speed", [0.0, 0.1], ids=["still_water", "towed_0.1"])
def test_held_body_is_the_clamped_twin(coarse, speed):
    """All rigid-body DOFs held at the initial speed U: the clamped twin towed at U (the
    free formulation's moving body and world wake against the towed free stream)."""
    cfg = _variant(coarse, body_dofs=(), initial_speed_m_s=speed)
    swim = SwimTwin(cfg, make_swim_water(cfg.robot, cfg.hydro, "panel")).run(2.0).arrays()
    towed = dataclasses.replace(cfg.hydro, free_stream_speed_m_s=speed)
    ref = Twin(
        dataclasses.replace(cfg, hydro=towed), make_water(dataclasses.replace(cfg, hydro=towed))
    )
    clamped = ref.run(2.0).arrays()
    np.testing.assert_allclose(swim["q"], clamped["q"], rtol=0, atol=1e-10)
    np.testing.assert_allclose(swim["thrust_n"], clamped["thrust_n"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(swim["u_m_s"], speed, atol=1e-15)


@pytest.fixture(scope="module")
def self_propelled(coarse):
    """Surge-only self-propulsion test: towed near the expected speed (from the towed
    twin's thrust at 0.25 m/s and the drag model), let go after 3 cycles, 12 cycles."""
    drag = Drag(coarse.robot, coarse.swim)
    towed = run_case(coarse, Case(cycles=4, speed_m_s=0.25, water="panel")).stats
    guess = drag.speed_for(towed["mean_thrust_n"])
    cfg = _variant(coarse, body_dofs=("surge",), initial_speed_m_s=guess, release_time_s=3.0)
    return run_swim_case(cfg, Case(cycles=12, mode="swim", water="panel")).stats, drag


@pytest.mark.slow
def test_momentum_towed_thrust_at_the_self_propelled_speed_is_the_drag(coarse, self_propelled):
    """Issue 16: at the steady self-propelled speed U*, the clamped twin towed at U* gives a
    mean thrust equal to the drag model's drag at U*, within 3 %. Measured (coarse mesh):
    U* = 0.252 m/s, towed thrust 11.054 mN, drag 11.051 mN (+0.02 %)."""
    stats, drag = self_propelled
    u_star = stats["mean_speed_mps"]
    assert stats["steady"], stats["speed_change_per_cycle"]  # 0.005 % measured
    # the momentum change's net force is 0.1 % of the drag: U* is the cruising speed
    assert abs(stats["thrust_drag_imbalance"]) < 0.02, stats["thrust_drag_imbalance"]
    towed = run_case(coarse, Case(cycles=4, speed_m_s=u_star, water="panel")).stats
    np.testing.assert_allclose(towed["mean_thrust_n"], -drag.surge(u_star)[0], rtol=0.03)


@pytest.fixture(scope="module")
def free_fish(coarse):
    """The 3-DOF fish at 300 kPa started near its cruising speed (core/swim/cruise.py)."""
    result, u0 = run_from_cruise(coarse, Case(cycles=10, mode="swim", water="panel"))
    return result.stats, result.record.arrays(), u0


@pytest.fixture(scope="module")
def towed_at_free_speed(coarse, free_fish):
    """The clamped twin towed at the free fish's speed."""
    u = free_fish[0]["mean_speed_mps"]
    return run_case(coarse, Case(cycles=4, speed_m_s=u, water="panel")).stats


@pytest.mark.slow
def test_recoil_cuts_the_thrust_several_times(free_fish, towed_at_free_speed):
    """Freed in sway and yaw, the fore body recoils against the tail (the recoil of
    Lighthill 1970) and the tail's relative swing drops: the towed *clamped* twin's thrust
    at the free fish's speed is several times the drag it balances. Measured (coarse mesh):
    speed 0.0696 m/s, towed thrust 12.69 mN against a drag of 1.60 mN (x 7.9); tip
    amplitude 15.4 mm free, 22.6 mm clamped."""
    stats = free_fish[0]
    ratio = towed_at_free_speed["mean_thrust_n"] / stats["mean_drag_n"]
    assert 5.0 < ratio < 11.0, ratio
    assert stats["tip_amplitude_m"] < 0.8 * towed_at_free_speed["tip_amplitude_m"]


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="recoil: with sway and yaw free, the clamped twin's thrust is 7.9 x the free "
    "fish's drag (test_recoil_cuts_the_thrust_several_times)",
)
def test_momentum_check_with_sway_and_yaw_free(free_fish, towed_at_free_speed):
    """The issue's momentum check applied to the 3-DOF fish (it holds for surge alone)."""
    np.testing.assert_allclose(
        towed_at_free_speed["mean_thrust_n"], free_fish[0]["mean_drag_n"], rtol=0.03
    )


@pytest.mark.slow
def test_symmetric_pumping_swims_straight(free_fish):
    """Measured (coarse mesh, cycles 9-10): mean yaw rate 7.7e-5 against an oscillation of
    0.138 rad/s; the heading moves 0.008 rad in the first strokes (the pump starts on one
    side) and then stays; lateral drift 0.16 mm in 0.69 m."""
    stats, a, _ = free_fish
    last = a["t"] > a["t"][-1] - 2.0
    assert abs(stats["mean_yaw_rate_rad_s"]) < 0.01 * np.max(np.abs(a["r_rad_s"][last]))
    psi = [
        a["psi_rad"][(a["t"] > a["t"][-1] - k) & (a["t"] <= a["t"][-1] - k + 1)].mean()
        for k in (2, 1)
    ]
    assert abs(psi[1] - psi[0]) < 1e-3  # the path does not curve
    assert abs(stats["lateral_drift_m"]) < 0.01 * stats["distance_m"]


@pytest.mark.slow
def test_a_pump_bias_turns_the_fish_as_the_signs_predict(coarse):
    """bias > 0 fills the left chambers on average: positive joint torques bend the tail to
    -y (its right); the fin's thrust along its chord then passes to the right of the centre
    of mass, and the bent tail, a rudder deflected to starboard, pushes the stern to +y:
    both turn the fish clockwise (yaw rate < 0). The turn is weak: the springs hold the
    tail's mean bend to 0.2 deg per joint at 50 kPa. Compared with symmetric pumping (whose
    start-up leaves a small yaw of its own). Measured (coarse mesh, 250 kPa, from rest,
    cycles 5-6): -2.2e-4, +1.5e-4 and +5.1e-4 rad/s at +50, 0 and -50 kPa."""
    rates = {}
    for bias in (50e3, 0.0, -50e3):
        cfg = _variant(coarse, pressure=250e3, bias=bias)
        rates[bias] = run_swim_case(cfg, Case(cycles=6, mode="swim", water="panel")).stats[
            "mean_yaw_rate_rad_s"
        ]
    right, left = rates[50e3] - rates[0.0], rates[-50e3] - rates[0.0]
    assert right < 0 < left
    assert abs(right + left) < 0.1 * (left - right)  # mirror images about the symmetric run


@pytest.mark.slow
def test_speed_grows_with_pressure_and_settles(coarse, free_fish):
    """Each started near its cruising speed (core/swim/cruise.py), 10 cycles. Measured
    (coarse mesh): 0.0235 and 0.0696 m/s at 150 and 300 kPa, speed changes 0.25 % and
    0.08 % over the last cycle (the issue's steady criterion); the net force (mass x the
    speed's change) is still 16 % and 3 % of the drag: the weak drag lets the speed settle
    only slowly (docs/free_swimming.md)."""
    low, _ = run_from_cruise(
        _variant(coarse, pressure=150e3), Case(cycles=10, mode="swim", water="panel")
    )
    stats_300 = free_fish[0]
    assert low.stats["steady"] and stats_300["steady"]  # < 1 % change over the last cycle
    # measured (coarse): 0.0254 and 0.0705 m/s
    assert stats_300["mean_speed_mps"] > 2.0 * low.stats["mean_speed_mps"] > 0.0


class _Nan:
    """A water model that fails: non-finite loads from the third step on."""

    def __init__(self, inner):
        self.inner, self.calls = inner, 0

    def step(self, kin, body):
        self.calls += 1
        loads = self.inner.step(kin, body)
        if self.calls < 3:
            return loads
        bad = loads.generalized.copy()
        bad[0] = np.nan
        return dataclasses.replace(loads, generalized=bad)


def test_a_diverging_run_stops_naming_the_quantity_and_the_time(coarse):
    cfg = _variant(coarse, max_speed_m_s=0.001, initial_speed_m_s=0.0)
    twin = SwimTwin(cfg, make_swim_water(cfg.robot, cfg.hydro, "standin"))
    with pytest.raises(SimulationError, match=r"body speed .* max_speed_m_s = 0.001.*|t = "):
        twin.run(10.0)
    twin = SwimTwin(coarse, _Nan(make_swim_water(coarse.robot, coarse.hydro, "standin")))
    with pytest.raises(SimulationError, match=r"water generalized became non-finite at t = 0\.04"):
        twin.run(1.0)
