"""The 2-D unsteady panel reference (:mod:`fishtail_twin.core.hydro.reference2d`).

Thin sections against Theodorsen (1935) and Garrick (1936), the zeta(1/2, f) time-step
behaviour of the shed-vortex placement, and the converged NACA 0012 numbers that the 3-D
thick-wing validation compares against (measured values: ``docs/reference2d.md``).
Amplitudes are small (h0/c = 0.01, alpha0 = 0.01 rad), so the comparisons are linear.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, special

from fishtail_twin.core.hydro import reference2d as R
from fishtail_twin.core.hydro.validation import theodorsen_function, theodorsen_lift_moment
from fishtail_twin.errors import InputError

H0, A0 = 0.01, 0.01  # heave h0/c, pitch alpha0 (rad)
THIN = 0.005  # t/c of the thin section compared with Theodorsen


def theodorsen_cl(k: float, motion: str, pivot: float = 0.25) -> tuple[complex, complex]:
    """Theodorsen's complex C_L and C_M (pivot, nose-up) for h = H0 sin, alpha = A0 sin."""
    h_hat, a_hat = (-1j * H0, 0.0) if motion == "heave" else (0.0, -1j * A0)
    lift, mom = theodorsen_lift_moment(k, h_hat, a_hat, 2 * pivot - 1)
    return lift / 0.5, mom / 0.5  # rho = U = c = 1: C_L = L / (1/2), C_M = M / (1/2)


def amplitude_and_phase_error(value: complex, ref: complex) -> tuple[float, float]:
    return abs(value) / abs(ref) - 1.0, math.degrees(np.angle(value / ref))


def thin_heave_cl(steps: int, shed_fraction: float, k: float = 0.5) -> float:
    """|C_L| of the 1 % section in heave, 200 panels per side (time-step studies)."""
    motion = R.SectionMotion(0.01, k, heave=H0)
    run = R.simulate(motion, n_side=200, steps_per_cycle=steps, shed_fraction=shed_fraction)
    return abs(run.cl_hat)


# --------------------------------------------------------------------------- building blocks
def test_hurwitz_zeta_known_values():
    zeta_half = -1.4603545088095868  # Riemann zeta(1/2)
    assert R.hurwitz_zeta(0.5, 1.0) == pytest.approx(zeta_half, abs=1e-13)
    # zeta(s, 1/2) = (2^s - 1) zeta(s) (DLMF §25.11)
    assert R.hurwitz_zeta(0.5, 0.5) == pytest.approx((math.sqrt(2) - 1) * zeta_half, abs=1e-13)
    # recurrence zeta(s, a) = zeta(s, a + 1) + a^-s, and scipy's Hurwitz zeta for s > 1
    for a in (0.1, 0.3027, 0.77):
        assert R.hurwitz_zeta(0.5, a) - R.hurwitz_zeta(0.5, a + 1) == pytest.approx(a**-0.5)
        assert R.hurwitz_zeta(1.5, a) == pytest.approx(special.zeta(1.5, a), rel=1e-12)
    with pytest.raises(InputError):
        R.hurwitz_zeta(1.0, 0.5)


def test_optimal_shed_fractions():
    f_star = R.optimal_shed_fraction()
    assert f_star == R.SHED_FRACTION_OPTIMAL
    assert f_star == pytest.approx(0.3027218, abs=1e-7)
    assert abs(R.hurwitz_zeta(0.5, f_star)) < 1e-12
    # NACA 0012's closed trailing edge: tau = 2 atan(1.21125 * 0.12) = 16.54 deg
    s = R.trailing_edge_exponent(0.12)
    assert s == pytest.approx(math.pi / (2 * math.pi - 2 * math.atan(1.21125 * 0.12)), rel=1e-6)
    assert R.optimal_shed_fraction(s) == pytest.approx(0.29164, abs=1e-5)
    assert R.trailing_edge_exponent(1e-6) == pytest.approx(0.5, abs=1e-6)


def test_section_nodes_closed_clockwise_symmetric():
    nodes = R.section_nodes(0.12, 40)
    assert nodes.shape == (81, 2)
    np.testing.assert_allclose(nodes[0], [1.0, 0.0])
    np.testing.assert_allclose(nodes[-1], [1.0, 0.0])
    np.testing.assert_allclose(nodes[40], [0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(nodes[::-1, 1], -nodes[:, 1], atol=1e-15)
    x, y = nodes[:, 0], nodes[:, 1]
    assert 0.5 * np.sum(x[:-1] * y[1:] - x[1:] * y[:-1]) < 0  # clockwise: negative area
    assert np.max(y) == pytest.approx(0.06, rel=2e-3)  # NACA 0012: 12 % thick
    for bad in ((0.0, 40), (0.12, 2)):
        with pytest.raises(InputError):
            R.section_nodes(*bad)


def test_panel_potentials_against_quadrature():
    za, zb = np.array([0.2 + 0.1j]), np.array([0.9 - 0.3j])
    pts = np.array([0.5 + 0.4j, -0.3 - 0.2j, 1.4 + 0.05j, 0.55 - 0.09j])
    src, dbl = R._panel_potentials(pts, za, zb)
    length = abs(zb[0] - za[0])
    nrm = 1j * (zb[0] - za[0]) / length
    for i, p in enumerate(pts):

        def q(s, p=p):
            return za[0] + (zb[0] - za[0]) * s / length - p

        s_ref = integrate.quad(lambda s: np.log(abs(q(s))) / (2 * np.pi), 0, length)[0]
        # d/dn_Q ln|Q - P| = n . (Q - P) / |Q - P|^2
        d_ref = integrate.quad(
            lambda s: (np.conj(nrm) * q(s)).real / abs(q(s)) ** 2 / (2 * np.pi), 0, length
        )[0]
        assert src[i, 0] == pytest.approx(s_ref, abs=1e-10)
        assert dbl[i, 0] == pytest.approx(d_ref, abs=1e-10)


def test_far_wake_expansion_matches_direct_sum(monkeypatch):
    motion = R.SectionMotion(0.12, 1.0, heave=0.05, pitch=0.1, pitch_phase=1.0)
    expanded = R.simulate(motion, n_side=40, steps_per_cycle=40, cycles=2)
    monkeypatch.setattr(R, "_FAR_RADIUS", np.inf)
    direct = R.simulate(motion, n_side=40, steps_per_cycle=40, cycles=2)
    np.testing.assert_allclose(expanded.cl, direct.cl, atol=1e-11)
    np.testing.assert_allclose(expanded.ct, direct.ct, atol=1e-11)


def test_near_wake_summation_matches_panel_angles(monkeypatch):
    monkeypatch.setattr(R, "_FAR_RADIUS", np.inf)  # every vertex near
    body = R._section_body(0.12, 20)
    rng = np.random.default_rng(7)
    wz = 1.0 + np.cumsum(rng.uniform(0.01, 0.2, 30)) + 1j * rng.uniform(-0.1, 0.1, 30)
    strengths = rng.normal(size=29)
    direct = R._doublet_chain(body.zmid, wz) @ strengths
    np.testing.assert_allclose(R._known_wake_potential(body, wz, strengths), direct, atol=1e-13)


def test_bad_input_raises_input_error():
    for bad in (dict(k=0.0, heave=H0), dict(thickness_ratio=0.0, heave=H0), dict(k=0.5)):
        with pytest.raises(InputError):
            R.SectionMotion(**bad)
    with pytest.raises(InputError):
        R.simulate(R.SectionMotion(heave=H0), shed_fraction=0.0)


# --------------------------------------------------------------------------- thin section
@pytest.mark.parametrize("k", [0.1, 0.5, 1.0])
def test_thin_section_heave_matches_theodorsen(k):
    ref = R.converged_reference(R.SectionMotion(THIN, k, heave=H0))
    amp, phase = amplitude_and_phase_error(ref.cl_hat, theodorsen_cl(k, "heave")[0])
    # measured: +0.33 / +0.02 / -0.08 %, phase -0.05 / -0.10 / -0.06 deg
    assert abs(amp) < 5e-3
    assert abs(phase) < 1.0
    assert ref.errors["cl_amplitude"] < 2.5e-3


def test_thin_section_pitch_matches_theodorsen():
    k = 0.5
    ref = R.converged_reference(R.SectionMotion(THIN, k, pitch=A0, pivot=0.25))
    cl_ref, cm_ref = theodorsen_cl(k, "pitch")
    amp, phase = amplitude_and_phase_error(ref.cl_hat, cl_ref)
    assert abs(amp) < 5e-3  # measured +0.07 %
    assert abs(phase) < 1.0  # measured -0.05 deg
    amp, phase = amplitude_and_phase_error(ref.cm_hat, cm_ref)
    assert abs(amp) < 2e-2  # quarter-chord moment (non-circulatory only): measured +0.07 %
    assert abs(phase) < 1.0


def test_thickness_effect_is_linear_and_vanishes_in_the_thin_limit():
    # at k = 0.1 a 1 % thick section is already +0.66 % above Theodorsen (thickness, not
    # discretization: the error estimate is 0.05 %); the t -> 0 extrapolation is Theodorsen's
    k = 0.1
    thin, thick = (R.converged_reference(R.SectionMotion(t, k, heave=H0)) for t in (0.005, 0.01))
    cl_ref = theodorsen_cl(k, "heave")[0]
    amp_thick, _ = amplitude_and_phase_error(thick.cl_hat, cl_ref)
    assert 5.5e-3 < amp_thick < 7.5e-3
    limit = 2 * abs(thin.cl_hat) - abs(thick.cl_hat)
    assert limit / abs(cl_ref) - 1 == pytest.approx(0.0, abs=1.5e-3)  # measured -0.01 %


@pytest.mark.slow
def test_thin_section_heave_thrust_matches_garrick():
    # Garrick (1936): C_T = pi^3 St^2 (F^2 + G^2), St = 2 f h0 / U, f = k U / (pi c);
    # efficiency (F^2 + G^2) / F
    k, h0 = 1.0, 0.05
    c = theodorsen_function(k)
    f2g2 = c.real**2 + c.imag**2
    ct_ref = math.pi**3 * (2 * k * h0 / math.pi) ** 2 * f2g2
    ref = R.converged_reference(R.SectionMotion(0.01, k, heave=h0), n_side=200)
    assert ref.ct_mean / ct_ref - 1 == pytest.approx(0.0, abs=0.02)  # measured -0.25 %
    assert ref.efficiency / (f2g2 / c.real) - 1 == pytest.approx(0.0, abs=0.02)  # -0.5 %
    # the leading-edge suction is captured only once the nose (radius 1.1 t^2 c) is resolved:
    # thrust too high by +2.9 / +0.9 / +0.1 % at 200 / 400 / 800 panels per side
    coarse, fine = ref.runs[0].ct_mean / ct_ref - 1, ref.runs[-1].ct_mean / ct_ref - 1
    assert 0.02 < coarse < 0.04
    assert 0.0 < fine < 0.005


# --------------------------------------------------------------------------- time step
def test_shed_fraction_error_goes_like_zeta_sqrt_dt():
    """Near-wake error ~ a + b zeta(1/2, f) sqrt(dt): linear in zeta, b ~ sqrt(dt)."""
    fractions = (0.25, R.SHED_FRACTION_OPTIMAL, 0.5, 1.0)
    zeta = np.array([R.hurwitz_zeta(0.5, f) for f in fractions])
    cl_ref = abs(theodorsen_cl(0.5, "heave")[0])
    slopes = []
    for steps in (64, 128):
        err = np.array([thin_heave_cl(steps, f) for f in fractions]) / cl_ref - 1
        fit = np.polyfit(zeta, err, 1)
        # measured residuals <= 0.16 / 0.07 percentage points over errors of -2 .. +19 %
        assert np.max(np.abs(np.polyval(fit, zeta) - err)) < (2e-3 if steps == 64 else 1e-3)
        slopes.append(fit[0])
    assert slopes[0] / slopes[1] == pytest.approx(math.sqrt(2), rel=0.06)  # measured 1.372


def test_optimal_shed_fraction_removes_the_sqrt_dt_term():
    changes = {}
    for f in (0.5, R.SHED_FRACTION_OPTIMAL):
        cl = [thin_heave_cl(steps, f) for steps in (64, 128, 256)]
        changes[f] = np.abs(np.diff(cl)) / cl[-1]
    half, opt = changes[0.5], changes[R.SHED_FRACTION_OPTIMAL]
    # f = 1/2: changes shrink like sqrt(dt) (ratio sqrt 2; measured 1.39)
    assert half[0] / half[1] == pytest.approx(math.sqrt(2), rel=0.08)
    # f*: at least first order (measured 2.18), and 8-14x smaller than at f = 1/2
    assert opt[0] / opt[1] > 1.8
    assert np.all(opt < half / 6)


# --------------------------------------------------------------------------- NACA 0012
# Converged NACA 0012 heave |C_L| vs Theodorsen, measured (docs/reference2d.md):
# +7.37 / -0.74 / -4.68 % at k = 0.1 / 0.5 / 1 (estimated errors 0.04 / 0.07 / 0.08 %);
# phases -2.3 / -3.8 / -1.9 deg.
NACA0012_HEAVE = {0.1: (0.070, 0.078), 0.5: (-0.010, -0.005), 1.0: (-0.050, -0.043)}


@pytest.mark.parametrize("k", sorted(NACA0012_HEAVE))
def test_naca0012_converged_heave_vs_theodorsen(k):
    ref = R.converged_reference(R.SectionMotion(0.12, k, heave=H0))
    amp, phase = amplitude_and_phase_error(ref.cl_hat, theodorsen_cl(k, "heave")[0])
    low, high = NACA0012_HEAVE[k]
    assert low < amp < high
    assert -4.5 < phase < -1.5
    assert ref.errors["cl_amplitude"] < 1.5e-3
    assert ref.errors["cl_phase_deg"] < 0.2


@pytest.mark.slow
def test_naca0012_converged_pitch_and_thrust():
    # the other thick-wing references, measured (docs/reference2d.md): pitch about c/4 at
    # k = 0.5, |C_L| -0.21 %, -3.5 deg, |C_M| -8.9 %; Garrick's heave case (k = 1,
    # h0/c = 0.05) C_T -4.5 %, efficiency -2.4 %
    k = 0.5
    ref = R.converged_reference(R.SectionMotion(0.12, k, pitch=A0, pivot=0.25))
    cl_ref, cm_ref = theodorsen_cl(k, "pitch")
    amp, phase = amplitude_and_phase_error(ref.cl_hat, cl_ref)
    assert -5e-3 < amp < 0.0 and -4.0 < phase < -3.0
    amp, phase = amplitude_and_phase_error(ref.cm_hat, cm_ref)
    assert -0.10 < amp < -0.08 and -2.2 < phase < -1.2
    k, h0 = 1.0, 0.05
    c = theodorsen_function(k)
    ct_ref = math.pi**3 * (2 * k * h0 / math.pi) ** 2 * (c.real**2 + c.imag**2)
    ref = R.converged_reference(R.SectionMotion(0.12, k, heave=h0))
    assert -0.050 < ref.ct_mean / ct_ref - 1 < -0.040
    assert ref.errors["ct"] / ct_ref < 2e-3
    eta_ref = (c.real**2 + c.imag**2) / c.real
    assert -0.030 < ref.efficiency / eta_ref - 1 < -0.020


@pytest.mark.slow
def test_naca0012_error_estimate_covers_a_finer_level():
    # one more level (800 panels per side, 400 steps per cycle) and Richardson on the two
    # finest: the estimate must cover the change (measured -0.739 % vs -0.740 % +- 0.072 %)
    k = 0.5
    ref = R.converged_reference(R.SectionMotion(0.12, k, heave=H0))
    f = ref.params["shed_fraction"]
    finer = R.simulate(ref.params["motion"], n_side=800, steps_per_cycle=400, shed_fraction=f)
    richardson = 2 * abs(finer.cl_hat) - abs(ref.runs[-1].cl_hat)
    assert abs(richardson / abs(ref.cl_hat) - 1) < ref.errors["cl_amplitude"]


def test_converged_reference_is_cached_and_reports_its_runs():
    a = R.converged_reference(R.SectionMotion(0.12, 0.5, heave=H0))
    assert R.converged_reference(R.SectionMotion(0.12, 0.5, heave=H0)) is a
    assert [r.params["n_side"] for r in a.runs] == [100, 200, 400]
    assert [r.params["steps_per_cycle"] for r in a.runs] == [50, 100, 200]
    assert a.params["shed_fraction"] == pytest.approx(0.29164, abs=1e-5)
    run = a.runs[0]
    assert run.t.shape == run.cl.shape == run.ct.shape == run.circulation.shape
    assert run.t[-1] == pytest.approx(3 * math.pi / 0.5)  # 3 periods of 2 pi / omega
