"""FE validation cases against analytic solutions, with the issue's tolerances.

Measured (fishtail-twin fe validate all): uniaxial 1e-14 (exact: the homogeneous solution
is in the element space), beam -1.6 % at 5 mm, -1.2 % at 3.3 mm (Timoshenko; the 3D clamp
is a bit stiffer than the beam's), inflation -0.03 % (incompressible Neo-Hookean sphere at
0.8 of its peak pressure; the model is nearly incompressible, K/mu = 500).
"""

from __future__ import annotations

import dataclasses

import pytest

pytest.importorskip("ngsolve")

from fishtail_twin.config import load_config, load_named_section  # noqa: E402
from fishtail_twin.fe.validation import run_case, sphere_pressure  # noqa: E402


@pytest.fixture(scope="module")
def setup():
    cfg = load_config()
    return cfg.robot, dataclasses.replace(load_named_section("fe"), threads=1)


def test_uniaxial_within_0_1_percent(setup):
    records = run_case("uniaxial", *setup)
    assert len(records) == 4 and records[-1]["computed"] > 1.8  # large stretch reached
    for r in records:
        assert abs(r["rel_error"]) < 1e-3, r


def test_beam_within_2_percent_of_timoshenko(setup):
    (r,) = run_case("beam", *setup)
    assert abs(r["rel_error"]) < 0.02, r


def test_inflation_within_1_percent(setup):
    (r,) = run_case("inflation", *setup)
    assert r["computed"] > 1.3  # large deformation: inner stretch ~1.34
    assert abs(r["rel_error"]) < 0.01, r


def test_sphere_formula_thin_limit():
    """Thin sphere, wall H << A: p ~ 2 mu (H / A) (lambda^-1 - lambda^-7) (Ogden 1984)."""
    a, h, lam, mu = 1.0, 1e-4, 1.2, 1.0
    thin = 2 * mu * (h / a) * (1 / lam - lam**-7)
    assert sphere_pressure(lam, a / (a + h), mu) == pytest.approx(thin, rel=2e-3)
