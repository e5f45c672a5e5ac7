"""Validation of the FE model against analytic solutions (``fishtail-twin fe validate``).

Each case returns records ``{"case", "params", "computed", "reference", "rel_error", ...}``
(the shape of ``fishtail-twin validate``). The material is the tail's silicone
(``robot.yaml``: E, nu), so the nearly incompressible mixed formulation is what is tested.

* ``beam``: a clamped solid block, L x b x d = 200 x 10 x 10 mm, under a small tip load
  F (tip deflection 1e-3 L) as a uniform shear traction on its end face, against
  Timoshenko's tip deflection F L^3 / (3 E I) + F L / (k G A) with Cowper's shear factor
  k = 10 (1 + nu) / (12 + 11 nu) (Cowper, J. Appl. Mech. 33 (1966) 335; Timoshenko & Gere,
  *Mechanics of Materials*, 1972, §9.6). Computed: the area-mean u_y of the end face.
* ``uniaxial``: a unit cube with symmetry planes, nominal traction P on its +x face,
  against the exact homogeneous solution of the same compressible energy (lateral
  stretch from traction-free sides, by root finding): stretch lambda(P), for P up to
  1.5 mu; the incompressible Neo-Hookean value P = mu (lambda - lambda^-2) (Ogden,
  *Non-linear Elastic Deformations*, 1984, §7.2) is reported beside it.
* ``inflation``: a thick sphere A = 10 mm, B = 20 mm (octant, symmetry planes, curved
  order-p elements), internal follower pressure p, against the incompressible Neo-Hookean
  solution (Ogden 1984, §5.3.2; Green & Zerna, *Theoretical Elasticity*, 1968, §3.5):
  p = mu [2 / lambda_b + 1 / (2 lambda_b^4) - 2 / lambda_a - 1 / (2 lambda_a^4)],
  lambda_b^3 = 1 + (lambda_a^3 - 1) (A / B)^3, at p = 0.8 of its maximum (lambda_a ~ 1.5).
  Computed: the inner stretch lambda_a = 1 + area-mean radial displacement / A.
"""

from __future__ import annotations

import math

import numpy as np

from fishtail_twin.config import FeConfig, RobotConfig
from fishtail_twin.fe.model import Material, TailProblem, silicone
from fishtail_twin.fe.solve import solve_levels

__all__ = ["CASES", "run_case", "sphere_pressure", "uniaxial_nominal_stress"]


def _record(case, params, computed, reference, **extra) -> dict:
    rel = (computed - reference) / reference if reference else None
    return {
        "case": case,
        "params": params,
        "computed": computed,
        "reference": reference,
        "rel_error": rel,
        **extra,
    }


def _box_mesh(lo, hi, maxh, names):
    import ngsolve as ng
    from netgen.occ import Box, OCCGeometry, X, Y, Z

    box = Box(lo, hi)
    for (axis, side), name in names.items():
        faces = getattr(box.faces, side)({"x": X, "y": Y, "z": Z}[axis])
        faces.name = name
    box.mat("silicone")
    return ng.Mesh(OCCGeometry(box).GenerateMesh(maxh=maxh))


def beam(robot: RobotConfig, fe: FeConfig, mesh_size_m: float = 0.005, order: int = 2):
    """Clamped block under a small tip load vs Timoshenko (module docstring)."""
    import ngsolve as ng

    mat = silicone(robot)
    length, b, d = 0.2, 0.01, 0.01
    mesh = _box_mesh(
        (-length, -b / 2, -d / 2),
        (0.0, b / 2, d / 2),
        mesh_size_m,
        {("x", "Max"): "root", ("x", "Min"): "tip"},
    )
    e, nu = mat.youngs_modulus_pa, mat.poisson_ratio
    inertia = d * b**3 / 12.0
    force = 1e-3 * length * 3.0 * e * inertia / length**3
    k = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)
    ref = force * length**3 / (3 * e * inertia) + force * length / (k * mat.mu * b * d)
    problem = TailProblem(
        mesh, {"silicone": mat}, order, traction_faces="tip", tip_force=(0.0, -force, 0.0)
    )
    solve_levels(problem, [1.0], 1.0, fe, lambda _l: None, unit="x load")
    uy = problem.gfu.components[1]
    tip = ng.Integrate(uy, mesh, ng.BND, definedon=mesh.Boundaries("tip")) / (b * d)
    return [
        _record(
            "beam",
            {
                "length_m": length,
                "width_m": b,
                "depth_m": d,
                "mesh_size_m": mesh_size_m,
                "order": order,
            },
            float(-tip),
            float(ref),
            force_n=force,
            ndof=problem.ndof,
            euler_bernoulli_m=force * length**3 / (3 * e * inertia),
        )
    ]


def _uniaxial_derivatives(lam, lat, mu, kappa):
    """dW/dlambda and dW/dlambda_t of W(diag(lam, lat, lat)) for the model's energy."""
    j = lam * lat * lat
    i1 = lam * lam + 2 * lat * lat
    dw_dl = 0.5 * mu * (j ** (-2 / 3) * 2 * lam - 2 / 3 * j ** (-5 / 3) * lat * lat * i1)
    dw_dl += kappa * (j - 1) * lat * lat
    dw_dt = 0.5 * mu * (j ** (-2 / 3) * 4 * lat - 2 / 3 * j ** (-5 / 3) * 2 * lam * lat * i1)
    dw_dt += kappa * (j - 1) * 2 * lam * lat
    return dw_dl, dw_dt


def uniaxial_nominal_stress(lam: float, mat: Material) -> tuple[float, float]:
    """(nominal stress P_11 in Pa, lateral stretch) of the model's energy at stretch lam
    with traction-free sides (exact, by root finding on the lateral stretch)."""
    from scipy.optimize import brentq

    def lateral(t):
        return _uniaxial_derivatives(lam, t, mat.mu, mat.kappa)[1]

    lat = brentq(lateral, 0.2, 2.0, xtol=1e-15)
    return _uniaxial_derivatives(lam, lat, mat.mu, mat.kappa)[0], lat


def uniaxial(robot: RobotConfig, fe: FeConfig, mesh_size_m: float = 0.5, order: int = 2):
    """Homogeneous stretch of a cube vs the exact stress of the same energy."""
    import ngsolve as ng
    from scipy.optimize import brentq

    mat = silicone(robot)
    mesh = _box_mesh(
        (0, 0, 0),
        (1, 1, 1),
        mesh_size_m,
        {("x", "Min"): "sx", ("y", "Min"): "sy", ("z", "Min"): "sz", ("x", "Max"): "load"},
    )
    problem = TailProblem(
        mesh,
        {"silicone": mat},
        order,
        clamped=(),
        traction_faces="load",
        tip_force=(1.0, 0.0, 0.0),
        fixed_components={"sx": (0,), "sy": (1,), "sz": (2,)},
    )
    levels = [f * mat.mu for f in (0.25, 0.5, 1.0, 1.5)]
    records = []
    ux = problem.gfu.components[0]

    def on_level(p):
        lam_fe = 1.0 + ng.Integrate(ux, mesh, ng.BND, definedon=mesh.Boundaries("load"))
        lam_ref = brentq(lambda s: uniaxial_nominal_stress(s, mat)[0] - p, 1.0, 10.0, xtol=1e-15)
        inc = brentq(lambda s: mat.mu * (s - s**-2) - p, 1.0, 10.0, xtol=1e-15)
        records.append(
            _record(
                "uniaxial",
                {"P_over_mu": p / mat.mu, "nu": mat.poisson_ratio, "order": order},
                float(lam_fe),
                float(lam_ref),
                incompressible_stretch=inc,
            )
        )

    solve_levels(problem, levels, 1.0, fe, on_level, unit="Pa")
    return records


def sphere_pressure(lam_a: float, ratio: float, mu: float) -> float:
    """Internal pressure of an incompressible Neo-Hookean thick sphere, Pa, at inner
    stretch ``lam_a``; ``ratio`` = A / B (module docstring)."""
    lam_b = (1.0 + (lam_a**3 - 1.0) * ratio**3) ** (1.0 / 3.0)
    return mu * (2 / lam_b + 0.5 / lam_b**4 - 2 / lam_a - 0.5 / lam_a**4)


def inflation(robot: RobotConfig, fe: FeConfig, mesh_size_m: float = 0.003, order: int = 2):
    """Thick sphere under internal follower pressure vs the incompressible solution."""
    import ngsolve as ng
    from netgen.occ import Box, OCCGeometry, Sphere, X, Y, Z
    from scipy.optimize import brentq, minimize_scalar

    mat = silicone(robot)
    a_in, b_out = 0.01, 0.02
    shape = (Sphere((0, 0, 0), b_out) - Sphere((0, 0, 0), a_in)) * Box((0, 0, 0), (1, 1, 1))
    for axis, name in ((X, "sx"), (Y, "sy"), (Z, "sz")):
        shape.faces.Min(axis).name = name
    for f in shape.faces:
        if f.name is None:
            c = f.center
            f.name = "inner" if math.dist((c.x, c.y, c.z), (0, 0, 0)) < 1.5 * a_in else "outer"
    shape.mat("silicone")
    mesh = ng.Mesh(OCCGeometry(shape).GenerateMesh(maxh=mesh_size_m))
    mesh.Curve(order)
    problem = TailProblem(
        mesh,
        {"silicone": mat},
        order,
        clamped=(),
        pressure_faces="inner",
        fixed_components={"sx": (0,), "sy": (1,), "sz": (2,)},
    )
    ratio = a_in / b_out
    peak = minimize_scalar(
        lambda s: -sphere_pressure(s, ratio, mat.mu), bounds=(1.0, 5.0), method="bounded"
    )
    p_max = sphere_pressure(peak.x, ratio, mat.mu)
    target = 0.8 * p_max
    levels = list(np.linspace(0.0, target, 9)[1:])
    solve_levels(problem, levels, 1.0, fe, lambda _l: None, unit="Pa")
    u = problem.displacement()
    radial = ng.InnerProduct(u, ng.CF((ng.x, ng.y, ng.z))) / a_in
    area = ng.Integrate(1.0, mesh, ng.BND, definedon=mesh.Boundaries("inner"))
    ur = ng.Integrate(radial, mesh, ng.BND, definedon=mesh.Boundaries("inner")) / area
    lam_fe = 1.0 + ur / a_in
    lam_ref = brentq(lambda s: sphere_pressure(s, ratio, mat.mu) - target, 1.0, peak.x)
    return [
        _record(
            "inflation",
            {
                "A_m": a_in,
                "B_m": b_out,
                "p_pa": target,
                "p_over_pmax": 0.8,
                "mesh_size_m": mesh_size_m,
                "order": order,
            },
            float(lam_fe),
            float(lam_ref),
            p_max_pa=p_max,
            ndof=problem.ndof,
        )
    ]


CASES = {"beam": beam, "uniaxial": uniaxial, "inflation": inflation}


def run_case(name: str, robot: RobotConfig, fe: FeConfig, **kwargs) -> list[dict]:
    """Run one case by name (``beam``, ``uniaxial``, ``inflation``)."""
    return CASES[name](robot, fe, **kwargs)
