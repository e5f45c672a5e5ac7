"""Unsteady wing cases: Theodorsen, Garrick and Wagner (Read et al.'s foil: :mod:`.read2003`).

Frames: the wing (c = 1) has its leading edge on x = 0 and its trailing edge at x = -c, the
free stream seen by it is (-U, 0, 0) with U = 1, lift is +y ("up" in Theodorsen's
convention), the span is along z, pitch alpha is counter-clockwise about +z (nose up), and
Theodorsen's heave h is positive *down*, i.e. y = -h. rho = 1000 kg/m^3; coefficients per
0.5 rho U^2 c (per unit span for the midspan strip).

Sections: by default a zero-thickness lattice (:func:`.lattice.lattice_wing`; Theodorsen's
flat plate), or with ``thickness`` a closed NACA 00xx wing, whose midspan section is then
compared with the project's own converged 2-D thick-section solution
(:mod:`fishtail_twin.core.hydro.reference2d`), not with Theodorsen: a 12 %-thick section
differs from the flat plate by several per cent (docs/reference2d.md).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from fishtail_twin.core.harmonics import first_harmonic
from fishtail_twin.core.hydro.geometry import Mesh
from fishtail_twin.core.hydro.lattice import lattice_wing
from fishtail_twin.core.hydro.shapes import rectangular_wing
from fishtail_twin.core.hydro.solver import HydroResult, PanelSolver, StepInput
from fishtail_twin.core.hydro.validation._records import ValidationRecord, record, series
from fishtail_twin.core.hydro.validation.bodies import RHO
from fishtail_twin.core.hydro.validation.references import (
    garrick_heave,
    theodorsen_lift_moment,
    wagner_jones,
)
from fishtail_twin.errors import InputError

__all__ = [
    "wing_mesh",
    "rigid_motion",
    "oscillating_wing",
    "theodorsen_case",
    "garrick_case",
    "wagner_case",
]


def wing_mesh(aspect_ratio: float, n_chord: int, n_span: int, thickness: float | None) -> Mesh:
    """The validation wing: a lattice (``thickness`` None) or a NACA 00xx closed wing."""
    if thickness is None:
        return lattice_wing(1.0, aspect_ratio, n_chord, n_span)
    if not 0.0 < thickness < 0.5:
        raise InputError(f"--thickness must be a t/c in (0, 0.5), got {thickness}")
    return rectangular_wing(1.0, aspect_ratio, n_chord, n_span, thickness_ratio=thickness)


def rigid_motion(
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


class _Strip:
    """The spanwise interval(s) nearest z = 0: its panels and the lattice's bound segments
    (weight 1 inside, 1/2 on its edges, which it shares with the neighbouring strips)."""

    def __init__(self, mesh: Mesh, solver: PanelSolver) -> None:
        zc = np.abs(mesh.vertices[mesh.panels].mean(axis=1)[:, 2])
        self.panels = zc <= zc.min() + 1e-9
        z = mesh.vertices[mesh.panels[self.panels]][..., 2]
        lo, hi = float(z.min()), float(z.max())
        self.span = hi - lo
        ends = solver.segments.ends[solver._bound]
        zm = 0.5 * (mesh.vertices[ends[:, 0], 2] + mesh.vertices[ends[:, 1], 2])
        tol = 1e-9 * max(1.0, self.span)
        inside = (zm > lo + tol) & (zm < hi - tol)
        edge = (np.abs(zm - lo) <= tol) | (np.abs(zm - hi) <= tol)
        self.seg_weight = np.where(inside, 1.0, np.where(edge, 0.5, 0.0))

    def force(self, res: HydroResult) -> np.ndarray:
        return res.force[self.panels].sum(axis=0) + self.seg_weight @ res.seg_force

    def moment_z(self, res: HydroResult, about: np.ndarray) -> float:
        m = np.cross(res.centers[self.panels] - about, res.force[self.panels])[:, 2].sum()
        ms = np.cross(res.seg_center - about, res.seg_force)[:, 2]
        return float(m + self.seg_weight @ ms)

    def power(self, res: HydroResult) -> float:
        p = np.einsum("pk,pk->", res.force[self.panels], res.panel_velocity[self.panels])
        ps = np.einsum("pk,pk->p", res.seg_force, res.seg_velocity)
        return -float(p + self.seg_weight @ ps)


def oscillating_wing(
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
    thickness: float | None = None,
    progress: Callable[[int], None] | None = None,
) -> dict[str, Any]:
    """Run a rigid wing (c = 1, U = 1) heaving y = -h0 sin(wt) and pitching
    alpha = a0 sin(wt + phase) in a prescribed wake; time series of the whole wing and of
    its midspan strip (``*_mid``) and the last cycle's mask."""
    u, chord = 1.0, 1.0
    w = k * u / (chord / 2)
    period = 2 * math.pi / w
    dt = period / dt_per_cycle
    n_steps = int(round(cycles * dt_per_cycle))
    mesh = wing_mesh(aspect_ratio, n_chord, n_span, thickness)
    solver = PanelSolver(
        mesh,
        rho=RHO,
        free_stream=(-u, 0.0, 0.0),
        free_wake=False,
        wake_max_rows=n_steps + 1,
        rigid_groups=np.zeros(mesh.n_panels, dtype=np.int64),
    )
    piv = np.array([-pivot * chord, 0.0, 0.0])
    strip = _Strip(mesh, solver)
    q = 0.5 * RHO * u**2
    out: dict[str, list[float]] = {k_: [] for k_ in ("t", "cl", "cl_mid", "cm_mid", "cx", "cx_mid")}
    out.update(power=[], power_mid=[])
    wake = None
    for step in range(n_steps + 1):
        t = step * dt
        y = -heave_amp * math.sin(w * t)
        yd = -heave_amp * w * math.cos(w * t)
        al = pitch_amp * math.sin(w * t + phase_pitch)
        ald = pitch_amp * w * math.cos(w * t + phase_pitch)
        pos, vel = rigid_motion(mesh, y, yd, al, ald, piv)
        res = solver.solve(StepInput(t, pos, vel), wake)
        wake = res.wake
        f, fm = res.total_force(), strip.force(res)
        s_wing, s_mid = q * chord * aspect_ratio, q * chord * strip.span
        out["t"].append(t)
        out["cl"].append(f[1] / s_wing)
        out["cx"].append(f[0] / s_wing)
        out["cl_mid"].append(fm[1] / s_mid)
        out["cx_mid"].append(fm[0] / s_mid)
        out["cm_mid"].append(strip.moment_z(res, piv + [0.0, y, 0.0]) / (s_mid * chord))
        out["power"].append(res.power() / (s_wing * u))
        out["power_mid"].append(strip.power(res) / (s_mid * u))
        if progress is not None:
            progress(1)
    run: dict[str, Any] = {key: np.array(v) for key, v in out.items()}
    ts = run["t"]
    run.update(
        last=ts >= ts[-1] - period * (1 - 0.5 / dt_per_cycle),
        omega=w,
        panels=mesh.n_panels,
        wake_panels=0 if wake is None else wake.mu.size,
    )
    return run


def _wing_params(k, aspect_ratio, n_chord, n_span, dt_per_cycle, cycles, thickness, run):
    return {
        "k": k,
        "aspect_ratio": aspect_ratio,
        "n_chord": n_chord,
        "n_span": n_span,
        "section": "lattice (flat plate)" if thickness is None else f"NACA t/c {thickness:g}",
        "panels": run["panels"],
        "dt_per_cycle": dt_per_cycle,
        "cycles": cycles,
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
    thickness: float | None = None,
    progress: Callable[[int], None] | None = None,
) -> list[ValidationRecord]:
    """Oscillating rectangular wing vs Theodorsen, midspan section of a high-AR wing.

    ``computed``/``reference``: |C_L|/(h0/c) for heave, |C_L|/alpha0 for pitch, of the
    midspan strip's sectional lift in the last cycle; extra keys give the phases (deg,
    lift relative to h resp. alpha), the moment about the pivot and the whole-wing C_L.
    With ``thickness`` the reference is the converged 2-D panel solution of that section
    (:func:`~fishtail_twin.core.hydro.reference2d.converged_reference`), and Theodorsen's
    value is reported beside it.
    """
    if motion not in ("heave", "pitch"):
        raise InputError(f"motion must be 'heave' or 'pitch', got {motion!r}")
    if motion == "heave":
        h0, a0 = (0.02 if amplitude is None else amplitude), 0.0
        scale = h0  # chord = 1
    else:
        h0, a0 = 0.0, (math.radians(2.0) if amplitude is None else amplitude)
        scale = a0
    run = oscillating_wing(
        k, h0, a0, 0.0, pivot, aspect_ratio, n_chord, n_span, dt_per_cycle, cycles,
        thickness, progress,
    )  # fmt: skip
    # h = -y = h0 sin(wt) = Re(-i h0 e^{iwt}); likewise alpha
    heave_hat, pitch_hat = -1j * h0, -1j * a0
    lift_ref, mom_ref = theodorsen_lift_moment(k, heave_hat, pitch_hat, 2 * pivot - 1)
    q = 0.5  # rho = 1, U = 1 in the reference; C_L = L / (q c), C_M = M / (q c^2)
    clr, cmr = lift_ref / q, mom_ref / q
    theodorsen_clr = clr
    if thickness is not None:
        from fishtail_twin.core.hydro.reference2d import SectionMotion, converged_reference

        ref2d = converged_reference(SectionMotion(thickness, k, h0, a0, pivot))
        clr, cmr = ref2d.cl_hat, ref2d.cm_hat
    motion_hat = heave_hat if motion == "heave" else pitch_hat
    sel = run["last"]
    t, w = run["t"][sel], run["omega"]
    cl_hat = first_harmonic(t, run["cl_mid"][sel], w)
    cm_hat = first_harmonic(t, run["cm_mid"][sel], w)
    cl3d_hat = first_harmonic(t, run["cl"][sel], w)
    phase = math.degrees(np.angle(cl_hat / motion_hat))
    phase_ref = math.degrees(np.angle(clr / motion_hat))
    params = _wing_params(k, aspect_ratio, n_chord, n_span, dt_per_cycle, cycles, thickness, run)
    params.update(motion=motion, amplitude=scale, pivot=pivot)
    extra = {}
    if thickness is not None:
        extra["theodorsen_flat_plate"] = abs(theodorsen_clr) / scale
    return [
        record(
            "theodorsen",
            params,
            abs(cl_hat) / scale,
            abs(clr) / scale,
            quantity="|C_L|/(h0/c)" if motion == "heave" else "|C_L|/alpha0 (per rad)",
            reference_source="Theodorsen 1935" if thickness is None else "2-D panel, converged",
            phase_deg=phase,
            phase_ref_deg=phase_ref,
            phase_error_deg=(phase - phase_ref + 180) % 360 - 180,
            moment_amplitude=abs(cm_hat) / scale,
            moment_amplitude_ref=abs(cmr) / scale,
            wing_cl_amplitude=abs(cl3d_hat) / scale,
            **extra,
            _series=series(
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
    thickness: float | None = None,
    progress: Callable[[int], None] | None = None,
) -> list[ValidationRecord]:
    """Pure-heave mean thrust and efficiency of the midspan strip vs Garrick (last cycle).

    A flat plate's thrust is its leading-edge suction, which the lattice's vortex force on
    the first bound line carries (:mod:`..surface_loads`).
    """
    run = oscillating_wing(
        k, amplitude, 0.0, 0.0, 0.25, aspect_ratio, n_chord, n_span, dt_per_cycle, cycles,
        thickness, progress,
    )  # fmt: skip
    sel = run["last"]
    ct = float(np.mean(run["cx_mid"][sel]))
    cp = float(np.mean(run["power_mid"][sel]))
    st, ct_ref, eta_ref = garrick_heave(k, amplitude)
    params = _wing_params(k, aspect_ratio, n_chord, n_span, dt_per_cycle, cycles, thickness, run)
    params.update(amplitude=amplitude, strouhal=st)
    return [
        record(
            "garrick",
            params,
            ct,
            ct_ref,
            quantity="mean thrust coefficient C_T (midspan strip)",
            efficiency=ct / cp if cp else None,
            efficiency_ref=eta_ref,
            wing_ct=float(np.mean(run["cx"][sel])),
            _series=series(
                t_over_period=(run["t"][sel] - run["t"][sel][0]) * run["omega"] / (2 * math.pi),
                ct=run["cx_mid"][sel],
                ct_ref_mean=np.full(int(sel.sum()), ct_ref),
            ),
        )
    ]


def wagner_case(
    alpha_deg: float = 5.0,
    aspect_ratio: float = 100.0,
    n_chord: int = 16,
    n_span: int = 16,
    ds: float = 0.25,
    s_end: float = 10.0,
    thickness: float | None = None,
) -> list[ValidationRecord]:
    """Lift build-up after an impulsive start at alpha (midspan strip) vs Wagner.

    The ratio C_L(s)/C_L(steady) of the same wing and strip is compared with Phi(s) at
    s = 2 and s = 10 semichords (the t = 0 added-mass impulse is not resolved).
    """
    mesh = wing_mesh(aspect_ratio, n_chord, n_span, thickness)
    al = math.radians(alpha_deg)
    steps = int(round(s_end / ds))
    solver = PanelSolver(
        mesh,
        rho=RHO,
        free_stream=(-math.cos(al), math.sin(al), 0.0),
        free_wake=False,
        wake_max_rows=steps + 2,
        rigid_groups=np.zeros(mesh.n_panels, dtype=np.int64),
    )
    strip = _Strip(mesh, solver)
    lift_dir = np.array([math.sin(al), math.cos(al), 0.0])
    l_inf = float(strip.force(solver.solve_steady(mesh.vertices, 50.0)) @ lift_dir)
    dt = ds * 0.5  # s = U t / b, b = 1/2
    wake = None
    s_vals, ratio = [], []
    for n in range(steps + 1):
        res = solver.solve(StepInput(n * dt, mesh.vertices, np.zeros_like(mesh.vertices)), wake)
        wake = res.wake
        s_vals.append(n * ds)
        ratio.append(float(strip.force(res) @ lift_dir) / l_inf)
    s_arr, ratio_arr = np.array(s_vals), np.array(ratio)
    out = []
    for s in (2.0, 10.0):
        if s > s_end + 1e-9:
            continue
        params = {
            "s": s,
            "alpha_deg": alpha_deg,
            "aspect_ratio": aspect_ratio,
            "n_chord": n_chord,
            "n_span": n_span,
            "ds": ds,
            "section": "lattice (flat plate)" if thickness is None else f"NACA t/c {thickness:g}",
            "panels": mesh.n_panels,
        }
        out.append(
            record(
                "wagner",
                params,
                float(np.interp(s, s_arr, ratio_arr)),
                float(wagner_jones(s)),
                quantity="C_L(s)/C_L(steady)",
                _series=series(s=s_arr, ratio=ratio_arr, phi_jones=wagner_jones(s_arr)),
            )
        )
    return out
