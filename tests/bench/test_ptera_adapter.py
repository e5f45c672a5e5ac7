"""The matched heaving-wing case of the Ptera benchmark (our half; no pterasoftware needed).

No timing is asserted here: the benchmark itself (`fishtail-twin bench ptera`) measures.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from benchmarks._heaving_wing import (
    first_harmonic,
    matched_case,
    our_mesh,
    run_ours,
    theodorsen_cl,
)
from fishtail_twin.errors import InputError


def test_matched_case_is_the_reference_setup():
    case = matched_case()
    # the matched case (BENCHMARKS.md): c = 0.1 m, b = 0.6 m (AR 6), U = 1 m/s, k = 0.5,
    # 40 steps x 3 cycles
    np.testing.assert_allclose(case.aspect_ratio, 6.0, rtol=1e-12)
    np.testing.assert_allclose(case.omega, 10.0, rtol=1e-12)  # k U / (c/2) = 0.5 / 0.05
    np.testing.assert_allclose(case.dt * 40, 2 * math.pi / 10.0, rtol=1e-12)
    assert case.n_steps == 120
    np.testing.assert_allclose(case.times()[-1], 119 * case.dt, rtol=1e-12)


def test_heave_rate_is_the_derivative_of_heave():
    case = matched_case()
    t, eps = 0.123, 1e-6
    y, yd = case.heave_at(t)
    fd = (case.heave_at(t + eps)[0] - case.heave_at(t - eps)[0]) / (2 * eps)
    np.testing.assert_allclose(yd, fd, rtol=1e-7)  # central difference, O(eps^2)
    assert case.heave_at(0.0)[0] == 0.0


def test_our_lattice_counts_match_the_ptera_lattice():
    mesh = our_mesh(matched_case())  # the lattice: the same ring counts as Ptera's
    assert mesh.thin.all() and mesh.n_panels == 6 * 18 and mesh.n_te == 18
    for section in ("plate", "naca0012"):
        case = matched_case(section=section)
        mesh = our_mesh(case)
        # one wake strip per spanwise lattice column, as Ptera's 18 spanwise rings
        assert mesh.n_te == case.n_span
        # n_chord panels on each side x n_span, plus two tip caps of 2 n_chord panels each
        # (shapes.rectangular_wing closes each tip with one ring of the section)
        assert mesh.n_panels == 2 * case.n_chord * case.n_span + 2 * (2 * case.n_chord)
        chord = np.ptp(mesh.vertices[:, 0])
        span = np.ptp(mesh.vertices[:, 2])
        np.testing.assert_allclose([chord, span], [case.chord, case.span], rtol=1e-12)


def test_first_harmonic_recovers_a_known_signal():
    w = 10.0
    t = np.arange(40) * (2 * math.pi / w / 40)
    x = 0.3 + 0.9 * np.cos(w * t + 0.4)
    got = first_harmonic(t, x, w)
    np.testing.assert_allclose([abs(got), np.angle(got)], [0.9, 0.4], rtol=1e-10)


def test_theodorsen_reference_amplitude():
    # Theodorsen (NACA Report 496): pure heave |C_L|/(h0/c) = 3.808 at k = 0.5; h0/c = 0.25 -> 0.952
    np.testing.assert_allclose(abs(theodorsen_cl(matched_case())), 3.808 * 0.25, rtol=2e-4)


@pytest.mark.slow
def test_run_ours_keeps_every_wake_row():
    case = matched_case(n_chord=3, n_span=3, steps_per_cycle=8, cycles=1)
    run = run_ours(case, free_wake=False)
    assert run.step_s.shape == run.cl.shape == (case.n_steps,)
    assert np.isfinite(run.cl).all()
    # one row shed per step, none dropped (Ptera's wake is not truncated either)
    assert run.wake_elements == case.n_steps * case.n_span


def test_unknown_section_is_a_clear_input_error():
    with pytest.raises(InputError, match="section must be"):
        our_mesh(matched_case(section="naca0015"))
