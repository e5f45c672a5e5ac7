"""Regression pins of the defaults: numbers the default robot's config gives today.

They are not physics checks (those are in test_twin_results.py and the validation
suites): a pin fails when a change moves the defaults' prediction, and the commit that
moves it says why and updates the pin and the docs that quote it.
"""

import numpy as np
import pytest

pytestmark = pytest.mark.slow


@pytest.fixture
def rows(default_sweep_rows):
    return default_sweep_rows


def test_regression_pin_tip_amplitude_at_300_kpa(rows):
    """A pin of the defaults, not a physics check: chain.yaml's pressure torque was sized
    to a 25.0 mm tip in the closed-fin water (docs/chain_defaults.md); the converged
    lattice-fin water gives 23.73 mm with the same torque. A change here means the
    defaults' prediction moved: say why in the commit."""
    np.testing.assert_allclose(rows[-1]["tip_amplitude_m"], 0.02373, rtol=0.005)
