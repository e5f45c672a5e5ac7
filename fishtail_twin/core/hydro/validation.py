"""Validation cases of the panel method against analytic and published results.

Every case returns a list of records ``{"case", "params", "computed", "reference",
"rel_error", ...extra keys}`` (the ``fishtail-twin validate --json`` output). The CLI
(:mod:`fishtail_twin.cli.validate`) is a thin wrapper; the tests call these functions.

Frames: as for the fish, test bodies move toward +x, so the free stream seen by the body is
(-U, 0, 0); wings have the leading edge on x = 0 and the trailing edge at x = -c, lift along
+y ("up" in Theodorsen's convention), span along z, pitch alpha counter-clockwise about +z
(nose up), and Theodorsen's heave h is positive *down*, i.e. y = -h.

References (REFERENCE.md §4):

* sphere: Cp = 1 - (9/4) sin^2(theta) (Lamb, *Hydrodynamics*, §92); added mass rho V / 2;
* prolate spheroid: Lamb §373, lateral coefficient k2 = beta0 / (2 - beta0),
  beta0 = 1/e^2 - (1 - e^2)/(2 e^3) ln((1 + e)/(1 - e)) (0.704 at a/b = 2);
* rectangular wing: Helmbold's lift slope 2 pi A / (2 + sqrt(A^2 + 4));
* Theodorsen (NACA Report 496, 1935) lift and moment, C(k) from Hankel functions;
* Garrick (NACA Report 567, 1936) heave thrust C_T = pi^3 St^2 (F^2 + G^2), efficiency
  (F^2 + G^2)/F;
* Wagner's function in R. T. Jones's fit, Phi(s) = 1 - 0.165 e^(-0.0455 s) - 0.335 e^(-0.3 s);
* Read, Hover & Triantafyllou, J. Fluids Struct. 17 (2003) 163: heave + pitch NACA 0012.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy import special

from fishtail_twin.core.hydro.geometry import Mesh, prolate_spheroid, rectangular_wing, sphere
from fishtail_twin.core.hydro.solver import HydroResult, PanelSolver, StepInput
from fishtail_twin.errors import InputError

__all__ = [
    "CASES",
    "theodorsen_function",
    "theodorsen_lift_moment",
    "lamb_lateral_coefficient",
    "helmbold_slope",
    "wagner_jones",
    "sphere_case",
    "sphere_convergence",
    "spheroid_case",
    "wing_case",
    "theodorsen_case",
    "garrick_case",
    "wagner_case",
    "naca0012_case",
    "run_case",
]

RHO = 1000.0


# --------------------------------------------------------------------------- references
def theodorsen_function(k: float) -> complex:
    """C(k) = H1(2)(k) / (H1(2)(k) + i H0(2)(k)) (Theodorsen 1935)."""
    h1, h0 = special.hankel2(1, k), special.hankel2(0, k)
    return complex(h1 / (h1 + 1j * h0))


def theodorsen_lift_moment(
    k: float, h_hat: complex, a_hat: complex, a: float, u: float = 1.0, b: float = 0.5
) -> tuple[complex, complex]:
    """Complex lift and pivot moment per unit span (REFERENCE §4, Theodorsen 1935).

    Args:
        k: reduced frequency omega b / U.
        h_hat, a_hat: complex amplitudes of heave h (m, positive down) and pitch alpha
            (rad, nose up): h(t) = Re(h_hat e^{i omega t}).
        a: pivot position aft of mid-chord in semichords.
        u, b: speed (m/s) and semichord (m); rho = 1.

    Returns:
        (L_hat, M_hat) with L up and M nose-up about the pivot, per unit span, rho = 1.
    """
    w = k * u / b
    c = theodorsen_function(k)
    hd, hdd = 1j * w * h_hat, -(w**2) * h_hat
    ad, add = 1j * w * a_hat, -(w**2) * a_hat
    q = u * a_hat + hd + b * (0.5 - a) * ad
    lift = math.pi * b**2 * (hdd + u * ad - b * a * add) + 2 * math.pi * u * b * c * q
    mom = math.pi * b**2 * (b * a * hdd - u * b * (0.5 - a) * ad - b**2 * (0.125 + a**2) * add)
    mom += 2 * math.pi * u * b**2 * (a + 0.5) * c * q
    return lift, mom


def lamb_lateral_coefficient(aspect: float) -> float:
    """Lamb's lateral added-mass coefficient k2 of a prolate spheroid with a/b = aspect."""
    e = math.sqrt(1.0 - 1.0 / aspect**2)
    lg = math.log((1 + e) / (1 - e))
    beta0 = 1.0 / e**2 - (1 - e**2) / (2 * e**3) * lg
    return beta0 / (2.0 - beta0)


def helmbold_slope(aspect: float) -> float:
    """Helmbold's lift slope (per rad) of a straight wing of aspect ratio ``aspect``."""
    return 2 * math.pi * aspect / (2 + math.sqrt(aspect**2 + 4))


def wagner_jones(s: np.ndarray | float) -> np.ndarray | float:
    """Wagner's function, R. T. Jones's approximation, s = U t / b."""
    return 1 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)


def _record(case: str, params: dict, computed: float, reference: float | None, **extra) -> dict:
    rel = None if reference in (None, 0) else float(computed / reference - 1.0)
    out = {
        "case": case,
        "params": params,
        "computed": float(computed),
        "reference": None if reference is None else float(reference),
        "rel_error": rel,
    }
    out.update(
        {k: (float(v) if isinstance(v, (float, np.floating)) else v) for k, v in extra.items()}
    )
    return out


def _series(**arrays: Any) -> dict[str, list[float]]:
    """Time series for plots, under the record key ``_series`` (not part of the JSON)."""
    return {k: np.asarray(v, dtype=float).tolist() for k, v in arrays.items()}


# --------------------------------------------------------------------------- bodies
def _translation_jacobian(mesh: Mesh, axis: int) -> np.ndarray:
    jac = np.zeros((mesh.vertices.shape[0], 3, 1))
    jac[:, axis, 0] = 1.0
    return jac


def sphere_case(n_axial: int = 20) -> list[dict]:
    """Sphere (R = 1) in a unit stream: surface Cp and the added mass, ``n_axial`` rings."""
    mesh = sphere(1.0, n_axial)
    solver = PanelSolver(mesh, rho=RHO, free_stream=(-1.0, 0.0, 0.0))
    inp = StepInput(
        0.0, mesh.vertices, np.zeros_like(mesh.vertices), _translation_jacobian(mesh, 0)
    )
    res = solver.solve(inp)
    c = res.centers
    cos_t = c[:, 0] / np.linalg.norm(c, axis=1)
    cp = res.pressure / (0.5 * RHO)
    cp_ref = 1 - 2.25 * (1 - cos_t**2)
    volume = 4 / 3 * math.pi
    coeff = res.added_mass[0, 0] / (RHO * volume)
    params = {"n_axial": n_axial, "panels": mesh.n_panels}
    return [
        _record(
            "sphere",
            params,
            coeff,
            0.5,
            quantity="added-mass coefficient M/(rho V)",
            cp_max_abs_error=float(np.abs(cp - cp_ref).max()),
            cp_rms_error=float(np.sqrt(np.mean((cp - cp_ref) ** 2))),
            net_force_n=float(np.linalg.norm(res.total_force())),
            _series=_series(
                theta_deg=np.degrees(np.arccos(np.clip(cos_t, -1, 1))), cp=cp, cp_ref=cp_ref
            ),
        )
    ]


def sphere_convergence(n_axials: tuple[int, ...] = (8, 12, 16, 24)) -> list[dict]:
    """:func:`sphere_case` for several meshes (the convergence table)."""
    return [r for n in n_axials for r in sphere_case(n)]


def spheroid_case(aspect: float = 2.0, n_axial: int = 24) -> list[dict]:
    """Lateral added mass of a prolate spheroid (b = 1, a = aspect) vs Lamb."""
    mesh = prolate_spheroid(aspect, 1.0, n_axial, 2 * n_axial)
    solver = PanelSolver(mesh, rho=RHO)
    jac = _translation_jacobian(mesh, 1)
    res = solver.solve(StepInput(0.0, mesh.vertices, np.zeros_like(mesh.vertices), jac))
    volume = 4 / 3 * math.pi * aspect
    coeff = res.added_mass[0, 0] / (RHO * volume)
    params = {"aspect_ratio": aspect, "n_axial": n_axial, "panels": mesh.n_panels}
    return [
        _record(
            "spheroid",
            params,
            coeff,
            lamb_lateral_coefficient(aspect),
            quantity="lateral added-mass coefficient M/(rho V)",
        )
    ]


# --------------------------------------------------------------------------- wings
def wing_case(
    aspect_ratio: float = 4.0, alpha_deg: float = 4.0, n_chord: int = 16, n_span: int = 20
) -> list[dict]:
    """Steady lift slope of a rectangular NACA 0012 wing (c = 1) vs Helmbold."""
    mesh = rectangular_wing(1.0, aspect_ratio, n_chord, n_span)
    al = math.radians(alpha_deg)
    solver = PanelSolver(mesh, rho=RHO, free_stream=(-math.cos(al), math.sin(al), 0.0))
    res = solver.solve_steady(mesh.vertices, wake_length=50.0)
    lift_dir = np.array([math.sin(al), math.cos(al), 0.0])
    cl = float(res.total_force() @ lift_dir) / (0.5 * RHO * aspect_ratio)
    te = mesh.vertices[mesh.te_vertices]
    cl_kj = abs(float(np.sum(res.wake.mu[0] * np.diff(te[:, 2])))) / (0.5 * aspect_ratio)
    params = {
        "aspect_ratio": aspect_ratio,
        "alpha_deg": alpha_deg,
        "n_chord": n_chord,
        "n_span": n_span,
        "panels": mesh.n_panels,
    }
    return [
        _record(
            "wing",
            params,
            cl / al,
            helmbold_slope(aspect_ratio),
            quantity="lift slope dCL/dalpha from pressure, per rad",
            kutta_joukowski_slope=cl_kj / al,
        )
    ]


def _rigid_motion(
    mesh: Mesh, y: float, yd: float, alpha: float, alpha_d: float, pivot: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and velocities of the wing heaved by y (+y) and pitched by alpha about z."""
    c, s = math.cos(alpha), math.sin(alpha)
    d = mesh.vertices - pivot
    pos = pivot + np.stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1], d[:, 2]], axis=1)
    pos[:, 1] += y
    r = pos - pivot - np.array([0.0, y, 0.0])
    vel = np.stack([-alpha_d * r[:, 1], alpha_d * r[:, 0] + yd, np.zeros(len(r))], axis=1)
    return pos, vel


def _midspan_strip(mesh: Mesh) -> tuple[np.ndarray, float]:
    """Panels of the spanwise interval(s) nearest z = 0 and the strip's span, m."""
    zc = np.abs(mesh.vertices[mesh.panels].mean(axis=1)[:, 2])
    strip = zc <= zc.min() + 1e-9
    return strip, float(np.ptp(mesh.vertices[mesh.panels[strip]][..., 2]))


def _harmonic(t: np.ndarray, x: np.ndarray, w: float) -> complex:
    """Least-squares first harmonic: x ~ mean + Re(X e^{i w t}); returns X."""
    a = np.stack([np.ones_like(t), np.cos(w * t), np.sin(w * t)], axis=1)
    coef, *_ = np.linalg.lstsq(a, x, rcond=None)
    return complex(coef[1], -coef[2])


def _oscillating_wing(
    k: float,
    heave_amp: float,
    pitch_amp: float,
    phase_pitch: float,
    pivot: float,
    aspect_ratio: float,
    n_chord: int,
    n_span: int,
    dt_per_cycle: int,
    cycles: float,
    wake_max_rows: int | None = None,
    progress: Callable[[int], None] | None = None,
    thickness: float = 0.12,
) -> dict[str, Any]:
    """Run a rigid wing (c = 1, U = 1) heaving y = -h0 sin(wt) and pitching
    alpha = a0 sin(wt + phase); return the time series of the last cycle and more."""
    u, chord = 1.0, 1.0
    b = chord / 2
    w = k * u / b
    period = 2 * math.pi / w
    dt = period / dt_per_cycle
    n_steps = int(round(cycles * dt_per_cycle))
    mesh = rectangular_wing(chord, aspect_ratio, n_chord, n_span, thickness_ratio=thickness)
    rows = wake_max_rows or n_steps + 1
    solver = PanelSolver(
        mesh,
        rho=RHO,
        free_stream=(-u, 0.0, 0.0),
        free_wake=False,
        wake_max_rows=rows,
        rigid_groups=np.zeros(mesh.n_panels, dtype=np.int64),
    )
    piv = np.array([-pivot * chord, 0.0, 0.0])
    strip, strip_span = _midspan_strip(mesh)
    ts, cl, cl_mid, cm, cx, power = [], [], [], [], [], []
    wake = None
    for step in range(n_steps + 1):
        t = step * dt
        y = -heave_amp * math.sin(w * t)
        yd = -heave_amp * w * math.cos(w * t)
        al = pitch_amp * math.sin(w * t + phase_pitch)
        ald = pitch_amp * w * math.cos(w * t + phase_pitch)
        pos, vel = _rigid_motion(mesh, y, yd, al, ald, piv)
        res: HydroResult = solver.solve(StepInput(t, pos, vel), wake)
        wake = res.wake
        f = res.force
        q = 0.5 * RHO * u**2
        ts.append(t)
        cl.append(f[:, 1].sum() / (q * chord * aspect_ratio))
        cl_mid.append(f[strip, 1].sum() / (q * chord * strip_span))
        pivot_now = piv + np.array([0.0, y, 0.0])
        mom = np.cross(res.centers[strip] - pivot_now, f[strip])[:, 2].sum()
        cm.append(mom / (q * chord**2 * strip_span))
        cx.append(f[:, 0].sum() / (q * chord * aspect_ratio))
        power.append(-np.einsum("pk,pk->", f, res.panel_velocity) / (q * u * chord * aspect_ratio))
        if progress is not None:
            progress(1)
    ts = np.array(ts)
    last = ts >= ts[-1] - period * (1 - 0.5 / dt_per_cycle)
    return {
        "t": ts,
        "cl": np.array(cl),
        "cl_mid": np.array(cl_mid),
        "cm_mid": np.array(cm),
        "cx": np.array(cx),
        "power": np.array(power),
        "last": last,
        "omega": w,
        "panels": mesh.n_panels,
        "wake_panels": wake.mu.size,
    }


def theodorsen_case(
    k: float = 0.5,
    motion: str = "heave",
    amplitude: float | None = None,
    pivot: float = 0.25,
    aspect_ratio: float = 20.0,
    n_chord: int = 16,
    n_span: int = 8,
    dt_per_cycle: int = 80,
    cycles: float = 3.0,
    thickness: float = 0.12,
    progress: Callable[[int], None] | None = None,
) -> list[dict]:
    """Oscillating rectangular wing vs Theodorsen, midspan section of a high-AR wing.

    ``computed``/``reference``: |C_L|/(h0/c) for heave, |C_L|/alpha0 for pitch, of the
    midspan strip's sectional lift in the last cycle; extra keys give the phases (deg,
    lift relative to h resp. alpha), the moment about the pivot and the whole-wing C_L.
    """
    if motion not in ("heave", "pitch"):
        raise InputError(f"motion must be 'heave' or 'pitch', got {motion!r}")
    if motion == "heave":
        h0, a0 = (0.02 if amplitude is None else amplitude), 0.0
        scale = h0  # chord = 1
    else:
        h0, a0 = 0.0, (math.radians(2.0) if amplitude is None else amplitude)
        scale = a0
    run = _oscillating_wing(
        k,
        h0,
        a0,
        0.0,
        pivot,
        aspect_ratio,
        n_chord,
        n_span,
        dt_per_cycle,
        cycles,
        thickness=thickness,
        progress=progress,
    )
    # h = -y = h0 sin(wt) = Re(-i h0 e^{iwt}); likewise alpha
    heave_hat, pitch_hat = -1j * h0, -1j * a0
    lift_ref, mom_ref = theodorsen_lift_moment(k, heave_hat, pitch_hat, 2 * pivot - 1)
    motion_hat = heave_hat if motion == "heave" else pitch_hat
    sel = run["last"]
    t, w = run["t"][sel], run["omega"]
    cl_hat = _harmonic(t, run["cl_mid"][sel], w)
    cm_hat = _harmonic(t, run["cm_mid"][sel], w)
    cl3d_hat = _harmonic(t, run["cl"][sel], w)
    q = 0.5  # rho = 1, U = 1 in the reference; C_L = L / (q c), C_M = M / (q c^2)
    clr, cmr = lift_ref / q, mom_ref / q
    phase = math.degrees(np.angle(cl_hat / motion_hat))
    phase_ref = math.degrees(np.angle(clr / motion_hat))
    params = {
        "k": k,
        "motion": motion,
        "amplitude": scale,
        "pivot": pivot,
        "aspect_ratio": aspect_ratio,
        "n_chord": n_chord,
        "n_span": n_span,
        "panels": run["panels"],
        "dt_per_cycle": dt_per_cycle,
        "cycles": cycles,
        "thickness": thickness,
    }
    return [
        _record(
            "theodorsen",
            params,
            abs(cl_hat) / scale,
            abs(clr) / scale,
            quantity="|C_L|/(h0/c)" if motion == "heave" else "|C_L|/alpha0 (per rad)",
            phase_deg=phase,
            phase_ref_deg=phase_ref,
            phase_error_deg=(phase - phase_ref + 180) % 360 - 180,
            moment_amplitude=abs(cm_hat) / scale,
            moment_amplitude_ref=abs(cmr) / scale,
            wing_cl_amplitude=abs(cl3d_hat) / scale,
            _series=_series(
                t_over_period=(t - t[0]) * w / (2 * math.pi),
                cl=run["cl_mid"][sel],
                cl_ref=(clr * np.exp(1j * w * t)).real,
            ),
        )
    ]


def garrick_case(
    k: float = 1.0,
    amplitude: float = 0.05,
    aspect_ratio: float = 20.0,
    n_chord: int = 16,
    n_span: int = 8,
    dt_per_cycle: int = 80,
    cycles: float = 3.0,
    thickness: float = 0.12,
    progress: Callable[[int], None] | None = None,
) -> list[dict]:
    """Pure heave mean thrust and efficiency vs Garrick (whole wing, last cycle)."""
    run = _oscillating_wing(
        k,
        amplitude,
        0.0,
        0.0,
        0.25,
        aspect_ratio,
        n_chord,
        n_span,
        dt_per_cycle,
        cycles,
        thickness=thickness,
        progress=progress,
    )
    sel = run["last"]
    ct = float(np.mean(run["cx"][sel]))
    cp = float(np.mean(run["power"][sel]))
    c = theodorsen_function(k)
    f, g = c.real, c.imag
    st = 2 * (k / math.pi) * amplitude  # St = 2 f h0 / U, f = k U / (pi c)
    ct_ref = math.pi**3 * st**2 * (f * f + g * g)
    eta_ref = (f * f + g * g) / f
    params = {
        "k": k,
        "amplitude": amplitude,
        "strouhal": st,
        "thickness": thickness,
        "aspect_ratio": aspect_ratio,
        "n_chord": n_chord,
        "n_span": n_span,
        "panels": run["panels"],
        "dt_per_cycle": dt_per_cycle,
    }
    return [
        _record(
            "garrick",
            params,
            ct,
            ct_ref,
            quantity="mean thrust coefficient C_T (whole wing)",
            efficiency=ct / cp if cp else None,
            efficiency_ref=eta_ref,
            _series=_series(
                t_over_period=(run["t"][sel] - run["t"][sel][0]) * run["omega"] / (2 * math.pi),
                ct=run["cx"][sel],
                ct_ref_mean=np.full(int(sel.sum()), ct_ref),
            ),
        )
    ]


def wagner_case(
    alpha_deg: float = 5.0,
    aspect_ratio: float = 20.0,
    n_chord: int = 10,
    n_span: int = 8,
    ds: float = 0.25,
    s_end: float = 10.0,
) -> list[dict]:
    """Lift build-up after an impulsive start at alpha (midspan strip) vs Wagner.

    The ratio C_L(s)/C_L(steady) of the same wing and strip is compared with Phi(s) at
    s = 2 and s = 10 semichords (the t = 0 added-mass impulse is not resolved).
    """
    mesh = rectangular_wing(1.0, aspect_ratio, n_chord, n_span)
    al = math.radians(alpha_deg)
    v_inf = (-math.cos(al), math.sin(al), 0.0)
    steps = int(round(s_end / ds))
    solver = PanelSolver(
        mesh,
        rho=RHO,
        free_stream=v_inf,
        free_wake=False,
        wake_max_rows=steps + 2,
        rigid_groups=np.zeros(mesh.n_panels, dtype=np.int64),
    )
    strip, _ = _midspan_strip(mesh)
    lift_dir = np.array([math.sin(al), math.cos(al), 0.0])
    steady = solver.solve_steady(mesh.vertices, 50.0)
    l_inf = float(steady.force[strip].sum(axis=0) @ lift_dir)
    dt = ds * 0.5  # s = U t / b, b = 1/2
    wake = None
    s_vals, ratio = [], []
    for n in range(steps + 1):
        res = solver.solve(StepInput(n * dt, mesh.vertices, np.zeros_like(mesh.vertices)), wake)
        wake = res.wake
        s_vals.append(n * ds)
        ratio.append(float(res.force[strip].sum(axis=0) @ lift_dir) / l_inf)
    s_vals, ratio = np.array(s_vals), np.array(ratio)
    out = []
    for s in (2.0, 10.0):
        if s > s_end + 1e-9:
            continue
        val = float(np.interp(s, s_vals, ratio))
        params = {
            "s": s,
            "alpha_deg": alpha_deg,
            "aspect_ratio": aspect_ratio,
            "n_chord": n_chord,
            "n_span": n_span,
            "ds": ds,
            "panels": mesh.n_panels,
        }
        out.append(
            _record(
                "wagner",
                params,
                val,
                float(wagner_jones(s)),
                quantity="C_L(s)/C_L(steady)",
                _series=_series(s=s_vals, ratio=ratio, phi_jones=wagner_jones(s_vals)),
            )
        )
    return out


def naca0012_case(
    strouhal: float = 0.3,
    heave_amp: float = 0.75,
    pivot: float = 1.0 / 3.0,
    alpha_max_deg: float = 15.0,
    aspect_ratio: float = 6.0,
    n_chord: int = 10,
    n_span: int = 10,
    dt_per_cycle: int = 40,
    cycles: float = 3.0,
    progress: Callable[[int], None] | None = None,
) -> list[dict]:
    """Heave + pitch (pitch leads heave by 90 deg) NACA 0012 as in Read et al. (2003).

    h0/c = 0.75, pivot c/3, span/chord 6 (their 0.6 m x 0.1 m foil). Heave h = h0 sin(wt)
    (down); pitch alpha = -theta0 cos(wt) feathers against the heave-induced angle, so the
    effective angle alpha + atan(hdot/U) peaks at alpha_max = atan(w h0/U) - theta0 at
    mid-stroke. Reported: C_T, efficiency, lateral-force and pitch-moment amplitudes.
    ``reference`` is only the linear pure-heave Garrick C_T at the same St (an order-of-
    magnitude check, not the same motion): the experiment's point values are not
    transcribed in this project (REFERENCE §4 quotes only C_T up to about 2.4 and an
    efficiency up to about 72 % at alpha_max = 15 deg over St 0.1-0.5), so the comparison
    with Read et al. is qualitative (``read2003_note``).
    """
    u, chord = 1.0, 1.0
    f_hz = strouhal * u / (2 * heave_amp * chord)
    k = 2 * math.pi * f_hz * (chord / 2) / u
    w = 2 * math.pi * f_hz
    theta0 = math.atan(w * heave_amp / u) - math.radians(alpha_max_deg)
    run = _oscillating_wing(
        k,
        heave_amp,
        theta0,
        -math.pi / 2,
        pivot,
        aspect_ratio,
        n_chord,
        n_span,
        dt_per_cycle,
        cycles,
        progress=progress,
    )
    sel = run["last"]
    ct = float(np.mean(run["cx"][sel]))
    cp = float(np.mean(run["power"][sel]))
    t = run["t"][sel]
    cy_hat = _harmonic(t, run["cl"][sel], run["omega"])
    cm_hat = _harmonic(t, run["cm_mid"][sel], run["omega"])
    c = theodorsen_function(k)
    ct_lin = math.pi**3 * strouhal**2 * (c.real**2 + c.imag**2)
    params = {
        "strouhal": strouhal,
        "heave_amp": heave_amp,
        "pivot": pivot,
        "alpha_max_deg": alpha_max_deg,
        "theta0_deg": math.degrees(theta0),
        "k": k,
        "aspect_ratio": aspect_ratio,
        "panels": run["panels"],
        "dt_per_cycle": dt_per_cycle,
    }
    return [
        _record(
            "naca0012",
            params,
            ct,
            ct_lin,
            quantity="mean C_T vs linear pure-heave Garrick at the same St",
            efficiency=ct / cp if cp else None,
            lateral_force_amplitude=abs(cy_hat),
            pitch_moment_amplitude=abs(cm_hat),
            read2003_note=(
                "Read, Hover & Triantafyllou 2003: C_T up to about 2.4 and efficiency up to "
                "about 72 % (alpha_max = 15 deg) over St 0.1-0.5; inviscid panel methods "
                "over-predict thrust at large alpha_max"
            ),
            _series=_series(
                t_over_period=(t - t[0]) * run["omega"] / (2 * math.pi),
                lateral_force_coefficient=run["cl"][sel],
                pitch_moment_coefficient=run["cm_mid"][sel],
                thrust_coefficient=run["cx"][sel],
            ),
        )
    ]


CASES: dict[str, Callable[..., list[dict]]] = {
    "sphere": sphere_case,
    "spheroid": spheroid_case,
    "wing": wing_case,
    "theodorsen": theodorsen_case,
    "garrick": garrick_case,
    "wagner": wagner_case,
    "naca0012": naca0012_case,
}


def run_case(name: str, **params: Any) -> list[dict]:
    """Run validation case ``name`` with keyword parameters (unknown ones are ignored)."""
    import inspect

    if name not in CASES:
        raise InputError(f"unknown case {name!r}; expected one of {sorted(CASES)} or 'all'")
    fn = CASES[name]
    accepted = inspect.signature(fn).parameters
    return fn(**{k: v for k, v in params.items() if k in accepted and v is not None})
