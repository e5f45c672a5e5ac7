"""Pump model: ramp shape, lag vs its exponential, phase continuity, clamping, NaN rejection."""

import dataclasses
import math

import numpy as np
import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.pump import Pump, waveform
from fishtail_twin.errors import ConfigError


@pytest.fixture
def cfg():
    return load_config().pump


def ideal(cfg, **kw):
    return dataclasses.replace(cfg, lag_time_constant_s=0.0, **kw)


def run(pump, dt, n):
    return np.array([pump.step(dt) for _ in range(n)])


def test_ramp_shape_is_raised_cosine_then_full_amplitude(cfg):
    c = ideal(cfg, waveform="sine", amplitude_pa=100e3, ramp_cycles=2.0, frequency_hz=1.0)
    pump = Pump(c)
    dt = 1e-3
    p = run(pump, dt, 4000)
    t = dt * np.arange(1, 4001)
    s = np.minimum(t / 2.0, 1.0)
    expected = 0.5 * (1 - np.cos(np.pi * s)) * 100e3 * np.sin(2 * np.pi * t)
    np.testing.assert_allclose(p, expected, rtol=0, atol=1e-6)  # exact formula, float noise
    assert pump.ramp(0.0) == 0.0 and pump.ramp(2 * math.pi * 2.0) == 1.0


def test_first_order_lag_matches_exponential_step_response(cfg):
    tau = 0.05
    c = dataclasses.replace(cfg, mode="direct", lag_time_constant_s=tau)
    pump = Pump(c)
    assert pump.command(200e3)
    dt = 0.01
    p = run(pump, dt, 50)
    t = dt * np.arange(1, 51)
    # The first step ramps the command linearly from 0 (the exact linear-input solution);
    # from then on the response is the exponential with the command held.
    p1 = p[0]
    expected = 200e3 + (p1 - 200e3) * np.exp(-(t - dt) / tau)
    np.testing.assert_allclose(p, expected, rtol=1e-12)
    # and the first step itself: exact solution of tau p' = c0 + (c1-c0) s/h - p, p(0)=0
    e = math.exp(-dt / tau)
    np.testing.assert_allclose(p1, 200e3 * (1 - (tau / dt) * (1 - e)), rtol=1e-12)


def test_lag_of_a_sine_has_first_order_gain_and_phase(cfg):
    tau, f = 0.05, 1.0
    c = dataclasses.replace(cfg, ramp_cycles=0.0, amplitude_pa=100e3, lag_time_constant_s=tau)
    pump = Pump(c)
    dt = 1e-3
    p = run(pump, dt, 5000)
    t = dt * np.arange(1, 5001)
    w = 2 * np.pi * f
    gain, lag = 1 / math.sqrt(1 + (w * tau) ** 2), math.atan(w * tau)
    late = t > 2.0  # transient exp(-t/tau) is gone
    expected = 100e3 * gain * np.sin(w * t - lag)
    # exponential integrator with linear command: O(dt^2) error, about 1e-3 of amplitude
    np.testing.assert_allclose(p[late], expected[late], rtol=0, atol=1e-3 * 100e3)


def test_frequency_change_is_phase_continuous(cfg):
    c = ideal(cfg, ramp_cycles=0.0, amplitude_pa=100e3, frequency_hz=1.0)
    pump = Pump(c)
    dt = 1e-3
    p_a = run(pump, dt, 300)
    theta_before = pump.state.theta
    pump.set_parameters(frequency_hz=2.0)
    p_b = run(pump, dt, 300)
    assert pump.state.theta == pytest.approx(theta_before + 2 * np.pi * 2.0 * 0.3, rel=1e-12)
    # No jump: the step across the change is no larger than the steepest step of the
    # faster sine, A * w * dt.
    jump = abs(p_b[0] - p_a[-1])
    assert jump <= 100e3 * 2 * np.pi * 2.0 * dt * 1.001
    # A naive sin(2 pi f_new t) restart would jump by about |sin(2pi*2*0.3) - sin(2pi*0.3)|
    naive = 100e3 * abs(np.sin(2 * np.pi * 2.0 * 0.301) - np.sin(2 * np.pi * 0.3))
    assert naive > 10 * jump


def test_waveforms():
    assert waveform("square", 0.3) == 1.0 and waveform("square", math.pi + 0.3) == -1.0
    # trapezoid: -1 -> +1 takes rise_fraction of a period around the zero crossing
    r = 0.2
    assert waveform("trapezoid", 2 * math.pi * (r / 2), r) == pytest.approx(1.0)
    assert waveform("trapezoid", 2 * math.pi * (r / 4), r) == pytest.approx(0.5)
    assert waveform("trapezoid", 2 * math.pi * 0.5, r) == pytest.approx(0.0, abs=1e-12)
    assert waveform("trapezoid", 2 * math.pi * 0.75, 0.5) == pytest.approx(-1.0)


def test_bias_and_clamping(cfg):
    c = ideal(cfg, ramp_cycles=0.0, amplitude_pa=100e3, bias_pa=50e3, waveform="square")
    pump = Pump(c)
    p = run(pump, 1e-2, 100)
    np.testing.assert_allclose(sorted(set(np.round(p))), [-50e3, 150e3])
    direct = Pump(dataclasses.replace(c, mode="direct"))
    assert direct.command(1e6)
    assert direct.step(0.01) == c.rated_pressure_pa
    assert direct.command(-1e6)
    assert direct.step(0.01) == -c.rated_pressure_pa
    assert direct.state.clamped == 2


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_non_finite_command_rejected_counted_state_unchanged(cfg, bad):
    pump = Pump(dataclasses.replace(cfg, mode="direct"))
    pump.command(1000.0)
    before = pump.state
    assert pump.command(bad) is False
    assert pump.state.rejected == before.rejected + 1
    assert dataclasses.replace(pump.state, rejected=before.rejected) == before


def test_bad_runtime_parameter_is_refused_and_pump_unchanged(cfg):
    pump = Pump(cfg)
    with pytest.raises(ConfigError, match="amplitude_pa"):
        pump.set_parameters(amplitude_pa=400e3)  # above rated 300 kPa
    with pytest.raises(ConfigError, match="frequency_hz"):
        pump.set_parameters(frequency_hz=0.0)
    with pytest.raises(ConfigError, match="unknown"):
        pump.set_parameters(gain=2.0)
    assert pump.cfg == cfg


def test_advance_to_cannot_go_back(cfg):
    from fishtail_twin.errors import InputError

    pump = Pump(cfg)
    pump.advance_to(0.5)
    with pytest.raises(InputError):
        pump.advance_to(0.4)
