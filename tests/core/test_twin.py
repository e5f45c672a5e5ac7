"""Coupled twin: the added-mass scheme is stable where lagged coupling diverges, matches the
strongly coupled reference, resumes from saved state, and stops on non-finite values."""

import dataclasses

import numpy as np
import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.scenario import Case, make_water, run_case
from fishtail_twin.core.studies import scale_mesh
from fishtail_twin.core.twin import Twin, summarize
from fishtail_twin.errors import SimulationError


@pytest.fixture(scope="module")
def cfg():
    return load_config()


def test_lagged_coupling_diverges_at_real_density_ratio(cfg):
    # Explicit coupling with the full added mass lagged one step: the added-mass ratio of
    # the default tail in water is > 1, so the iteration is unstable (Causin et al. 2005).
    twin = Twin(cfg, make_water(cfg, "standin"), coupling="lagged")
    with pytest.raises(SimulationError, match="diverged|non-finite|did not converge"):
        twin.run(2.0)


def test_added_mass_ratio_of_default_tail_is_order_one(cfg):
    twin = Twin(cfg, make_water(cfg, "standin"))
    twin.step()
    m_s = twin.chain.mass_matrix(np.zeros(4))
    m_a = twin.state.loads.added_mass
    ratio = np.trace(m_a) / np.trace(m_s)
    assert ratio > 1.0, ratio  # why the lagged scheme cannot work


@pytest.mark.slow
def test_added_mass_scheme_matches_strong_reference_standin(cfg):
    ref = run_case(cfg, Case(cycles=5, water="standin", coupling="strong")).stats
    got = run_case(cfg, Case(cycles=5, water="standin", coupling="added_mass")).stats
    # Issue 4: within 1 % of the sub-iterated reference on mean thrust and tip amplitude.
    np.testing.assert_allclose(got["mean_thrust_n"], ref["mean_thrust_n"], rtol=0.01)
    np.testing.assert_allclose(got["tip_amplitude_m"], ref["tip_amplitude_m"], rtol=0.01)


def test_panel_lagged_coupling_diverges(cfg):
    twin = Twin(scale_mesh(cfg, 0.5), make_water(scale_mesh(cfg, 0.5), "panel"), "lagged")
    with pytest.raises(SimulationError, match="diverged|non-finite|did not converge"):
        twin.run(1.0)


@pytest.mark.slow
@pytest.mark.parametrize("speed", [0.0, 0.1], ids=["still_water", "towed_0.1"])
def test_panel_added_mass_scheme_matches_strong_reference(cfg, speed):
    """Default mesh, 300 kPa, 4 cycles. The strong sub-iterations converge in still water
    since the oldest wake rows fade out instead of being cut (hydro.yaml wake_fade_rows);
    before that they stalled at t = 2.56 s. Measured: still water thrust +0.7 %, tip
    +0.5 %; towed thrust +0.05 %, tip -0.18 %."""
    case = {"cycles": 4, "water": "panel", "speed_m_s": speed}
    ref = run_case(cfg, Case(coupling="strong", **case)).stats
    got = run_case(cfg, Case(coupling="added_mass", **case)).stats
    # Issue 4: within 1 % of the strongly coupled reference
    np.testing.assert_allclose(got["mean_thrust_n"], ref["mean_thrust_n"], rtol=0.01)
    np.testing.assert_allclose(got["tip_amplitude_m"], ref["tip_amplitude_m"], rtol=0.01)


def test_save_and_restore_resumes_bit_identically(cfg):
    twin = Twin(cfg, make_water(cfg, "standin"))
    twin.run(0.5)
    saved = twin.save()
    a = twin.run(0.5).arrays()
    twin.restore(saved)
    b = twin.run(0.5).arrays()
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])


def test_non_finite_load_is_caught_with_quantity_and_time(cfg):
    water = make_water(cfg, "standin")
    real_step = water.step

    def poisoned(kin):
        loads = real_step(kin)
        if kin.t > 0.1:
            return dataclasses.replace(loads, joint_torques=loads.joint_torques * np.nan)
        return loads

    water.step = poisoned
    twin = Twin(cfg, water)
    with pytest.raises(
        SimulationError, match=r"hydro joint_torques became non-finite at t = 0\.12"
    ):
        twin.run(1.0)
    assert twin.state.step == 5  # the bad step was not committed


def test_summary_drops_transient_and_averages_whole_cycles(cfg):
    res = run_case(cfg, Case(cycles=4, water="none"))
    s = summarize(res.record, cfg.pump.frequency_hz, 2)
    assert s["cycles_averaged"] == 2 and s["cycles_dropped"] == 2
    assert s["mean_thrust_n"] == 0.0  # no water, no force
    assert s["tip_amplitude_m"] > 0


def _record(thrust, side):
    from fishtail_twin.core.twin import TwinRecord

    rec = TwinRecord()
    for k in range(1, 301):  # 6 s at 50 steps per 1 Hz cycle
        t = 0.02 * k
        for name, v in (
            ("t", t),
            ("pressure_pa", 0.0),
            ("tip_y_m", 0.01 * np.sin(2 * np.pi * t)),
            ("thrust_n", thrust(k, t)),
            ("side_force_n", side(t)),
            ("yaw_moment_nm", 0.0),
            ("power_w", 0.0),
        ):
            getattr(rec, name).append(v)
        rec.q.append(np.zeros(4))
    return rec


def test_harmonic_amplitudes_of_a_known_signal():
    def side(t):
        return 0.1 * np.sin(2 * np.pi * t + 0.3)

    clean = summarize(_record(lambda k, t: 0.02 + 0.01 * np.cos(4 * np.pi * t), side), 1.0, 2)
    np.testing.assert_allclose(clean["side_force_1f_amplitude_n"], 0.1, rtol=1e-9)
    np.testing.assert_allclose(clean["thrust_2f_amplitude_n"], 0.01, rtol=1e-9)
    # half peak-to-peak of the samples: the 2f trough falls between samples (cos(0.04 pi))
    np.testing.assert_allclose(clean["thrust_amplitude_n"], 0.01, rtol=5e-3)

    def spiky(k, t):  # one-step spikes of 5x the oscillation, 6 of them in the window
        return 0.02 + 0.01 * np.cos(4 * np.pi * t) + (0.05 if k % 37 == 0 else 0.0)

    s = summarize(_record(spiky, side), 1.0, 2)
    assert s["thrust_amplitude_n"] > 0.03  # half peak-to-peak is taken over by the spikes
    # the harmonic moves by at most 2/N * sum|spikes| = 2/200 * 6 * 0.05 = 0.003 N
    assert abs(s["thrust_2f_amplitude_n"] - 0.01) <= 0.003
