"""Steady validation cases: closed bodies, a flat plate's added mass, a wing's lift slope.

Frames as in :mod:`fishtail_twin.core.hydro.validation`: bodies move toward +x, so the free
stream seen by the body is (-U, 0, 0); rho = 1000 kg/m^3.
"""

from __future__ import annotations

import math

import numpy as np

from fishtail_twin.core.hydro.geometry import Mesh
from fishtail_twin.core.hydro.lattice import lattice_wing, plate_lattice
from fishtail_twin.core.hydro.shapes import prolate_spheroid, rectangular_wing, sphere
from fishtail_twin.core.hydro.solver import PanelSolver, StepInput
from fishtail_twin.core.hydro.validation._records import ValidationRecord, record, series
from fishtail_twin.core.hydro.validation.references import (
    dnv_plate_added_mass,
    helmbold_slope,
    lamb_lateral_coefficient,
)

__all__ = [
    "RHO",
    "PLATE_ADDED_MASS_KG",
    "sphere_case",
    "sphere_convergence",
    "spheroid_case",
    "plate_case",
    "wing_case",
]

RHO = 1000.0

#: normal added mass of the 50 x 70 mm plate (zero thickness, rho = 1000), kg: the
#: lattice's converged value (64 x 64 rings with exact far field: 0.0923781; tests)
PLATE_ADDED_MASS_KG = 0.092378


def _translation_jacobian(mesh: Mesh, axis: int) -> np.ndarray:
    jac = np.zeros((mesh.vertices.shape[0], 3, 1))
    jac[:, axis, 0] = 1.0
    return jac


def _added_mass(mesh: Mesh, axis: int, free_stream=(0.0, 0.0, 0.0)):
    solver = PanelSolver(mesh, rho=RHO, free_stream=free_stream)
    inp = StepInput(
        0.0, mesh.vertices, np.zeros_like(mesh.vertices), _translation_jacobian(mesh, axis)
    )
    return solver.solve(inp)


def sphere_case(n_axial: int = 20) -> list[ValidationRecord]:
    """Sphere (R = 1) in a unit stream: surface Cp (Lamb §92) and added mass rho V / 2."""
    mesh = sphere(1.0, n_axial)
    res = _added_mass(mesh, 0, (-1.0, 0.0, 0.0))
    c = res.centers
    cos_t = c[:, 0] / np.linalg.norm(c, axis=1)
    cp = res.pressure / (0.5 * RHO)
    cp_ref = 1 - 2.25 * (1 - cos_t**2)
    coeff = res.added_mass[0, 0] / (RHO * 4 / 3 * math.pi)
    return [
        record(
            "sphere",
            {"n_axial": n_axial, "panels": mesh.n_panels},
            coeff,
            0.5,
            quantity="added-mass coefficient M/(rho V)",
            cp_max_abs_error=float(np.abs(cp - cp_ref).max()),
            cp_rms_error=float(np.sqrt(np.mean((cp - cp_ref) ** 2))),
            net_force_n=float(np.linalg.norm(res.total_force())),
            _series=series(
                theta_deg=np.degrees(np.arccos(np.clip(cos_t, -1, 1))), cp=cp, cp_ref=cp_ref
            ),
        )
    ]


def sphere_convergence(n_axials: tuple[int, ...] = (8, 12, 16, 24)) -> list[ValidationRecord]:
    """:func:`sphere_case` for several meshes (the convergence table)."""
    return [r for n in n_axials for r in sphere_case(n)]


def spheroid_case(aspect: float = 2.0, n_axial: int = 24) -> list[ValidationRecord]:
    """Lateral added mass of a prolate spheroid (b = 1, a = aspect) vs Lamb §373."""
    mesh = prolate_spheroid(aspect, 1.0, n_axial, 2 * n_axial)
    res = _added_mass(mesh, 1)
    coeff = res.added_mass[0, 0] / (RHO * 4 / 3 * math.pi * aspect)
    params = {"aspect_ratio": aspect, "n_axial": n_axial, "panels": mesh.n_panels}
    return [
        record(
            "spheroid",
            params,
            coeff,
            lamb_lateral_coefficient(aspect),
            quantity="lateral added-mass coefficient M/(rho V)",
        )
    ]


def plate_case(n_rings: int = 6, chord: float = 0.05, span: float = 0.07) -> list[ValidationRecord]:
    """Normal added mass of zero-thickness plates (the free-edge lattice rule).

    The fin-sized 50 x 70 mm plate against its converged value
    (:data:`PLATE_ADDED_MASS_KG`; ``n_rings`` per side), and a square and a 2:1 plate
    against DNV-RP-H103 Table A-2 (16 x 16 and 16 x 32 rings).
    """
    out = []
    res = _added_mass(plate_lattice(chord, span, n_rings, n_rings), 1)
    out.append(
        record(
            "plate",
            {"chord_m": chord, "span_m": span, "rings": f"{n_rings}x{n_rings}"},
            res.added_mass[0, 0],
            PLATE_ADDED_MASS_KG if (chord, span) == (0.05, 0.07) else None,
            quantity="normal added mass, kg (vs the converged lattice)",
        )
    )
    for b, n_b in ((1.0, 16), (2.0, 32)):
        res = _added_mass(plate_lattice(1.0, b, 16, n_b), 1)
        out.append(
            record(
                "plate",
                {"chord_m": 1.0, "span_m": b, "rings": f"16x{n_b}"},
                res.added_mass[0, 0],
                dnv_plate_added_mass(1.0, b, RHO),
                quantity="normal added mass, kg (vs DNV-RP-H103 Table A-2)",
            )
        )
    return out


def wing_case(
    aspect_ratio: float = 4.0,
    alpha_deg: float = 4.0,
    n_chord: int = 16,
    n_span: int = 20,
    thickness: float | None = 0.12,
) -> list[ValidationRecord]:
    """Steady lift slope of a rectangular wing (c = 1) vs Helmbold's formula.

    ``thickness`` t/c of a NACA 00xx closed wing (default NACA 0012), or None for the
    zero-thickness lattice (a flat plate is a few per cent below Helmbold, which fits
    elliptic wings).
    """
    if thickness is None:
        mesh = lattice_wing(1.0, aspect_ratio, n_chord, n_span)
    else:
        mesh = rectangular_wing(1.0, aspect_ratio, n_chord, n_span, thickness_ratio=thickness)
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
        "thickness": thickness,
        "panels": mesh.n_panels,
    }
    return [
        record(
            "wing",
            params,
            cl / al,
            helmbold_slope(aspect_ratio),
            quantity="lift slope dCL/dalpha from the surface loads, per rad",
            kutta_joukowski_slope=cl_kj / al,
        )
    ]
