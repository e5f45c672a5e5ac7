"""Physics checks of the coupled twin's results (issue 4) with the panel method at the
default robot: 1 Hz, still water, 75-300 kPa, 6 cycles (2 start-up cycles dropped).
Regression pins of the defaults' numbers are apart, in test_regression_pins.py."""

import numpy as np
import pytest

from fishtail_twin.core.sweep import fit_parabola

pytestmark = pytest.mark.slow


@pytest.fixture
def rows(default_sweep_rows):
    return default_sweep_rows


def _dominant_frequency(t, x, skip_s=2.0):
    sel = t > skip_s
    x = x[sel] - np.mean(x[sel])
    dt = t[1] - t[0]
    spec = np.abs(np.fft.rfft(x * np.hanning(len(x))))
    return np.fft.rfftfreq(len(x), dt)[int(np.argmax(spec))]


def test_mean_thrust_at_300_kpa_in_the_papers_range(rows):
    # Nguyen et al.: mean thrust about 0-0.02 N from 0 to 300 kPa; Lighthill's
    # elongated-body estimate at this tip amplitude is about 0.02 N (docs/chain_defaults.md)
    assert 0.010 <= rows[-1]["mean_thrust_n"] <= 0.030, rows[-1]["mean_thrust_n"]


def test_mean_thrust_grows_with_pressure_as_a_parabola(rows, default_sweep_pressures):
    thrust = [r["mean_thrust_n"] for r in rows]
    assert all(b > a for a, b in zip(thrust, thrust[1:], strict=False)), thrust
    fit = fit_parabola(default_sweep_pressures, thrust)
    assert fit["r2"] > 0.98, fit  # issue 4


def test_mean_side_force_is_below_5_percent_of_its_amplitude(rows):
    for r in rows:
        assert abs(r["mean_side_force_n"]) < 0.05 * r["side_force_amplitude_n"], r


def test_side_force_at_pump_frequency_thrust_at_twice_it(rows):
    a = rows[-1]["_record"]
    assert _dominant_frequency(a["t"], a["side_force_n"]) == pytest.approx(1.0, abs=0.1)
    assert _dominant_frequency(a["t"], a["thrust_n"]) == pytest.approx(2.0, abs=0.1)
