"""Sweep helpers: list parsing and the a p^2 fit (no physics here)."""

import numpy as np
import pytest

from fishtail_twin.core.sweep import fit_parabola, parse_list
from fishtail_twin.errors import InputError


def test_parse_list_forms():
    assert parse_list("0,150000,300000", "--pressures") == [0.0, 150e3, 300e3]
    assert parse_list("0:300000:50000", "--pressures") == pytest.approx(
        [0, 50e3, 100e3, 150e3, 200e3, 250e3, 300e3]
    )
    assert parse_list("0.5:1.5:0.25", "--frequencies") == pytest.approx([0.5, 0.75, 1.0, 1.25, 1.5])


@pytest.mark.parametrize("bad", ["", "a,b", "1:2", "3:1:1", "0:1:0", "nan"])
def test_parse_list_rejects(bad):
    with pytest.raises(InputError, match="--pressures"):
        parse_list(bad, "--pressures")


def test_fit_parabola_recovers_coefficient():
    p = np.linspace(0, 300e3, 7)
    y = 2.0e-13 * p**2
    fit = fit_parabola(p, y)
    np.testing.assert_allclose(fit["a_N_per_Pa2"], 2.0e-13, rtol=1e-12)
    np.testing.assert_allclose(fit["r2"], 1.0, rtol=1e-12)
    noisy = fit_parabola(p, y + 0.01 * y.max() * np.array([1, -1, 1, -1, 1, -1, 1]))
    assert 0.99 < noisy["r2"] < 1.0
    linear = fit_parabola(p, 1e-7 * p)  # a line is a poor parabola through the origin
    assert linear["r2"] < 0.98
