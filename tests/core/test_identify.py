"""Fitting numerics: noise levels, weighted residuals, statistics, identifiability."""

from __future__ import annotations

import numpy as np
import pytest

from fishtail_twin.core.identify import (
    Channel,
    noise_std,
    residuals,
    statistics,
    unidentifiable,
)


def test_noise_std_from_third_differences():
    rng = np.random.default_rng(0)
    t = np.arange(1000) * 0.02
    signal = np.sin(2 * np.pi * t) + 0.3 * np.sin(2 * np.pi * 2 * t)
    for sigma in (0.02, 0.005):
        assert noise_std(signal + sigma * rng.standard_normal(t.size)) == pytest.approx(
            sigma, rel=0.1
        )
    assert noise_std(signal) < 1e-3  # a smooth signal alone: (omega dt)^3 of its amplitude


def test_statistics_of_a_linear_model_are_the_textbook_ones():
    """y = X b + e: the covariance s^2 (X^T X)^-1 (Seber & Wild eq. 2.21)."""
    rng = np.random.default_rng(1)
    x = np.column_stack([np.ones(200), np.linspace(0, 1, 200), rng.standard_normal(200)])
    y = x @ np.array([1.0, 2.0, -0.5]) + 0.1 * rng.standard_normal(200)
    b, *_ = np.linalg.lstsq(x, y, rcond=None)
    res = y - x @ b
    st = statistics(-x, res)  # d(residual)/db = -X
    s2 = res @ res / (200 - 3)
    cov = s2 * np.linalg.inv(x.T @ x)
    assert st.covariance == pytest.approx(cov, rel=1e-10)
    assert st.std_error == pytest.approx(np.sqrt(np.diag(cov)), rel=1e-10)
    assert np.diag(st.correlation) == pytest.approx(1.0)
    assert st.chi2_reduced == pytest.approx(s2)


def test_unidentifiable_names_the_parameters():
    rng = np.random.default_rng(2)
    a, b = rng.standard_normal(50), rng.standard_normal(50)
    assert unidentifiable(np.column_stack([a, b]), ["a", "b"]) is None
    names, why = unidentifiable(np.column_stack([a, np.zeros(50)]), ["a", "b"])
    assert names == ["b"] and "zero" in why
    names, why = unidentifiable(np.column_stack([a, b, 2 * a]), ["a", "b", "c"])
    assert names == ["a", "c"] and "linearly dependent" in why


def test_residuals_interpolate_and_weight():
    t = np.array([0.0, 0.5, 1.0])
    ch = Channel("g.x", np.array([0.25, 0.75]), np.array([1.0, 2.0]), 0.5, "g", 0)
    r = residuals([ch], {"g": (t, np.array([[0.0], [1.0], [2.0]]))})
    assert r == pytest.approx([(1.0 - 0.5) / 0.5, (2.0 - 1.5) / 0.5])
