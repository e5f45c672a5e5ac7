"""Unsteady validation cases against Theodorsen, Garrick and Wagner, and the thick section
against the project's converged 2-D reference. Misses stay visible as strict expected
failures that assert the measured number's range.

Validation mesh (the ``validate`` defaults): a zero-thickness lattice wing of AR 20,
16 chordwise (Lan's rule) x 8 spanwise rings (free-edge rule), midspan strip, 80 steps
per cycle, 3 cycles (the last analysed), prescribed wake.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from fishtail_twin.core.hydro import validation as V


@functools.cache
def theodorsen(**kw) -> dict:
    """One run per parameter set for the whole module (several tests read it)."""
    (r,) = V.run_case("theodorsen", **kw)
    return r


def test_theodorsen_function_values():
    # Theodorsen (1935): C(0.1) = 0.8319 - 0.1723i, C(0.5) = 0.5979 - 0.1507i,
    # C(1) = 0.5394 - 0.1003i (tabulated, e.g. Bisplinghoff, Ashley & Halfman, Table 5-1)
    for k, c in ((0.1, 0.8319 - 0.1723j), (0.5, 0.5979 - 0.1507j), (1.0, 0.5394 - 0.1003j)):
        np.testing.assert_allclose(V.theodorsen_function(k), c, atol=1e-4)
    # pure heave |C_L|/(h0/c) = 1.057, 3.808, 8.437 at k = 0.1, 0.5, 1 (from the same C(k))
    for k, ref in ((0.1, 1.057), (0.5, 3.808), (1.0, 8.437)):
        lift, _ = V.theodorsen_lift_moment(k, 1.0, 0.0, -0.5)
        np.testing.assert_allclose(abs(lift) / 0.5, ref, rtol=5e-4)
    # Lamb §373: k2 = 0.960 at a/b = 10; Helmbold 4.91 per rad at A = 8
    np.testing.assert_allclose(V.lamb_lateral_coefficient(10.0), 0.960, atol=2e-3)
    np.testing.assert_allclose(V.helmbold_slope(8.0), 4.91, atol=5e-3)
    # Wagner: Phi(0) = 0.5, Phi(2) = 0.669, Phi(10) = 0.875 (Jones's fit within 0.5 %)
    np.testing.assert_allclose(
        V.wagner_jones(np.array([0.0, 2.0, 10.0])), [0.5, 0.669, 0.875], atol=5e-3
    )


@pytest.mark.slow
@pytest.mark.parametrize(
    ("k", "motion"),
    [(0.1, "heave"), (0.5, "heave"), (1.0, "heave"), (0.5, "pitch")],
)
def test_theodorsen_lift_within_3_percent_and_2_deg(k, motion):
    """Measured: heave -0.43 / +0.07 / +0.12 % and +1.21 / +0.33 / +0.20 deg at
    k = 0.1 / 0.5 / 1; pitch (k = 0.5, about c/4) +0.12 %, +0.28 deg."""
    r = theodorsen(k=k, motion=motion)
    np.testing.assert_allclose(r["computed"], r["reference"], rtol=0.03)
    assert abs(r["phase_error_deg"]) < 2.0


@pytest.mark.slow
@pytest.mark.parametrize("k", [0.1, 0.5])
def test_theodorsen_time_step_independent(k):
    """|C_L| changes by < 1 % from 40 to 160 steps per cycle (measured 0.24 % at k = 0.1,
    0.37 % at k = 0.5): the newest wake line at f' = zeta(1/2, 3/2)^-2 and the older
    ones at their midpoint ages cancel the sqrt(dt) and dt terms (docs)."""
    coarse, fine = theodorsen(k=k, dt_per_cycle=40), theodorsen(k=k, dt_per_cycle=160)
    np.testing.assert_allclose(coarse["computed"], fine["computed"], rtol=0.01)


THEODORSEN_K1_STEPS = (
    "k = 1: |C_L| changes by 1.27 % from 40 to 160 steps per cycle (+0.87 % -> -0.40 % vs "
    "Theodorsen): at 160 steps U dt = 0.02 c approaches the 16-ring lattice's spacing near "
    "the trailing edge, so the time-step limit at this mesh is the lattice's own error "
    "(24 rings: 0.91 %)"
)


@pytest.mark.slow
@pytest.mark.xfail(reason=THEODORSEN_K1_STEPS, strict=True)
def test_theodorsen_time_step_independent_at_k1():
    coarse, fine = theodorsen(k=1.0, dt_per_cycle=40), theodorsen(k=1.0, dt_per_cycle=160)
    change = coarse["computed"] / fine["computed"] - 1.0
    assert 0.010 < change < 0.016  # the measured miss, so the reason cannot go stale
    np.testing.assert_allclose(coarse["computed"], fine["computed"], rtol=0.01)


@pytest.mark.slow
def test_garrick_thrust_and_efficiency():
    """Garrick (1936), pure heave k = 1, h0/c = 0.05: C_T 0.009458, eta 0.558.
    Measured on the midspan strip: C_T +0.03 %, eta -0.07 % (the flat plate's thrust is
    its leading-edge suction, carried by the vortex force on the first bound line)."""
    (r,) = V.run_case("garrick", k=1.0, amplitude=0.05)
    np.testing.assert_allclose(r["computed"], r["reference"], rtol=0.03)
    np.testing.assert_allclose(r["efficiency"], r["efficiency_ref"], rtol=0.03)
    assert r["wing_ct"] < r["computed"]  # the finite wing's tips shed and thrust less


def test_wagner_build_up_within_2_percent():
    """AR 100 lattice, ratio to its own steady lift: measured Phi(2) +1.55 %,
    Phi(10) +0.94 % (Jones's fit of Wagner's function)."""
    records = V.run_case("wagner")
    assert [r["params"]["s"] for r in records] == [2.0, 10.0]
    for r in records:
        np.testing.assert_allclose(r["computed"], r["reference"], rtol=0.02)
    assert 0.5 < records[0]["computed"] < records[1]["computed"] < 1.0


THICK_SECTION = (
    "NACA 0012 (closed wing, 16 panels per side, AR 20 midspan) vs the converged 2-D "
    "thick-section solution at k = 0.5: measured +6.2 % and +3.3 deg; constant-strength "
    "panels on a closed wedge trailing edge converge at first order (docs/reference2d.md)"
)


@pytest.mark.slow
@pytest.mark.xfail(reason=THICK_SECTION, strict=True)
def test_thick_section_vs_2d_reference():
    r = theodorsen(k=0.5, thickness=0.12)
    assert r["reference_source"] == "2-D panel, converged"
    assert 0.04 < r["rel_error"] < 0.085  # the measured miss
    # the thick section itself lifts less than the flat plate at k = 0.5 (2-D: -0.7 %)
    assert r["reference"] < r["theodorsen_flat_plate"]
    np.testing.assert_allclose(r["computed"], r["reference"], rtol=0.03)


def test_naca0012_heave_pitch_produces_thrust():
    """Read et al. (2003) case at St 0.3, alpha_max 15 deg: reported, not matched (the
    experiment's point values are not transcribed; see the record's note)."""
    (r,) = V.run_case("naca0012", cycles=2)
    assert r["computed"] > 0.0
    assert 0.0 < r["efficiency"] < 1.0
    assert r["lateral_force_amplitude"] > 0 and np.isfinite(r["pitch_moment_amplitude"])
