"""Zero-thickness lattices: placement rules, a plate's added mass, a wing's steady lift."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fishtail_twin.config import load_config
from fishtail_twin.core.hydro import validation as V
from fishtail_twin.core.hydro.lattice import chord_rule, free_edge_rule, plate_lattice
from fishtail_twin.core.hydro.shapes import thin_plate
from fishtail_twin.core.hydro.solver import PanelSolver, StepInput


def _added_mass(mesh, jac, far=5.0) -> np.ndarray:
    s = PanelSolver(mesh, rho=1000.0, far_field_ratio=far)
    return s.solve(StepInput(0.0, mesh.vertices, np.zeros_like(mesh.vertices), jac)).added_mass


def _normal(mesh) -> np.ndarray:
    jac = np.zeros((mesh.vertices.shape[0], 3, 1))
    jac[:, 1, 0] = 1.0
    return jac


def test_rules_interlace():
    e, c = free_edge_rule(5)
    assert e.size == 6 and c.size == 5
    assert np.all((e[:-1] < c) & (c < e[1:]))  # one collocation point inside each ring
    assert -1 < e[0] and e[-1] < 1  # the bound lines stay inside the free edges
    for attached in (False, True):
        e, c = chord_rule(6, attached)
        assert e.size == 7 and c.size == 6 and e[-1] == 1.0 and c[-1] == pytest.approx(1.0)
        assert np.all((e[:-2] < c[:-1]) & (c[:-1] < e[1:-1]))
        assert e[0] == 0.0 if attached else 0 < e[0] < 0.05


def test_plate_added_mass_converges_spectrally_to_the_reference():
    """50 x 70 mm plate, normal translation, rho = 1000: the converged value 0.092378 kg.
    Measured -0.35 / -0.13 / -0.067 % at 4 / 6 / 8 rings a side (uniform rings with
    centroid collocation: +37 % at 4, +9 % at 16)."""
    errs = []
    for n in (4, 6, 8):
        m = plate_lattice(0.05, 0.07, n, n)
        errs.append(_added_mass(m, _normal(m))[0, 0] / V.PLATE_ADDED_MASS_KG - 1)
    assert abs(errs[0]) < 0.0035 and abs(errs[1]) < abs(errs[0]) and abs(errs[2]) < abs(errs[1])
    # the reference itself: 32 x 32 rings with the exact far field (measured -1.4e-5)
    m = plate_lattice(0.05, 0.07, 32, 32)
    np.testing.assert_allclose(
        _added_mass(m, _normal(m), far=1e9)[0, 0], V.PLATE_ADDED_MASS_KG, rtol=5e-5
    )


def test_plate_added_mass_at_the_fish_fin_resolution():
    """The target: within 1 % at the fish's fin lattice (hydro.yaml counts)."""
    h = load_config().hydro
    m = plate_lattice(0.05, 0.07, h.fin_panels_chordwise, h.fin_panels_spanwise)
    np.testing.assert_allclose(_added_mass(m, _normal(m))[0, 0], V.PLATE_ADDED_MASS_KG, rtol=0.01)


def test_plate_added_mass_vs_dnv_table():
    """DNV-RP-H103 Table A-2: C_A = 0.579 (square), 0.757 (b/a = 2); measured -0.03 % and
    -0.06 % at 16 x 16 and 16 x 32 rings."""
    square, double = (r for r in V.run_case("plate") if r["params"]["chord_m"] == 1.0)
    np.testing.assert_allclose(square["computed"], square["reference"], rtol=0.005)
    np.testing.assert_allclose(double["computed"], double["reference"], rtol=0.005)


def test_plate_rotation_about_a_root_axis_converges():
    """Rotation about a spanwise axis 30 mm ahead of the plate (the fin about joint 4):
    measured 2.8773 / 2.8857 / 2.8869 e-4 kg m^2 at 4 / 8 / 16 rings a side."""
    vals = []
    for n in (4, 8, 16):
        m = plate_lattice(0.05, 0.07, n, n)
        jac = np.zeros((m.vertices.shape[0], 3, 1))
        jac[:, 1, 0] = m.vertices[:, 0] + 0.025 + 0.03  # y-velocity per rad, axis at x = -0.055
        vals.append(_added_mass(m, jac)[0, 0])
    assert abs(vals[1] / vals[2] - 1) < 0.001 and abs(vals[0] / vals[2] - 1) < 0.005


def test_thin_lens_is_a_different_model():
    """The closed 2 mm lens converges only at first order at its sharp rims: measured
    +16.4 / +7.4 / +5.1 % above the sheet at 8 / 16 / 24 panels a side (its limit is about
    2 % above: thickness, a model difference), where the lattice is within 0.07 % at 8."""
    lens = thin_plate(0.05, 0.07, 0.002, 8, 8)
    m_lens = _added_mass(lens, _normal(lens))[0, 0]
    assert 1.12 < m_lens / V.PLATE_ADDED_MASS_KG < 1.21


@pytest.mark.parametrize("aspect", [4.0, 8.0])
def test_flat_wing_lift_is_converged_and_consistent(aspect):
    """Steady rectangular flat plate: the vortex-force lift equals the Trefftz (Kutta-
    Joukowski) lift within 0.1 % and is converged at 4 x 16 rings (within 0.1 % of
    12 x 32). It is below Helmbold's elliptic-wing formula (measured -7.1 % at A = 4,
    -6.6 % at A = 8), as a rectangular planform and zero thickness both lower the slope."""
    coarse = V.wing_case(aspect_ratio=aspect, n_chord=4, n_span=16, thickness=None)[0]
    fine = V.wing_case(aspect_ratio=aspect, n_chord=12, n_span=32, thickness=None)[0]
    np.testing.assert_allclose(coarse["computed"], fine["computed"], rtol=1e-3)
    np.testing.assert_allclose(fine["kutta_joukowski_slope"], fine["computed"], rtol=1e-3)
    assert 0.90 < fine["computed"] / fine["reference"] < 0.96
    assert fine["computed"] < 2 * math.pi
