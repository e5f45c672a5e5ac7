"""Hyperelastic model of the tail: mixed Neo-Hookean solid, neutral-layer membrane, loads.

Total potential energy (SI, reference configuration, u displacement in m)::

    Pi(u, p~) = int_Omega W(F, p~) dV + int_Gamma_n W_m dA - lambda_p p V(u) - lambda_F f . u_tip

* Solid (``silicone``, ``fin``): decoupled Neo-Hookean in the perturbed-Lagrangian mixed
  form (Simo & Taylor, Comput. Methods Appl. Mech. Eng. 85 (1991) 273; Bonet & Wood,
  *Nonlinear Continuum Mechanics for Finite Element Analysis*, 2nd ed. 2008, §6.6 and
  §8.6), F = I + grad u, J = det F, C = F^T F::

      W = mu / 2 (J^(-2/3) tr C - 3) + p~ (J - 1) - p~^2 / (2 kappa)

  Stationarity in p~ gives p~ = kappa (J - 1), i.e. the volumetric energy
  kappa / 2 (J - 1)^2, and p~ is the hydrostatic Cauchy stress. Small-strain moduli:
  mu = E / (2 (1 + nu)), kappa = E / (3 (1 - 2 nu)). Taylor-Hood elements (u of order p,
  p~ continuous of order p - 1) keep this free of volumetric locking as nu -> 1/2
  (inf-sup stable; Boffi, SIAM J. Numer. Anal. 34 (1997) 664). p~ is carried as
  p~ / mu (dimensionless) for conditioning.
* Neutral layer: a St. Venant-Kirchhoff membrane of thickness t_n on the internal face
  y = 0, W_m = t_n [lambda_m / 2 (tr E_s)^2 + mu_m tr E_s^2], E_s = 1/2 P (F_s^T F_s - I) P,
  F_s = I + grad_s u (surface gradient), P = I - N N, plane-stress
  lambda_m = E nu / (1 - nu^2), mu_m = E / (2 (1 + nu)). Frame-indifferent, so large
  rotations with small membrane strain are exact (Ciarlet, *Mathematical Elasticity* III,
  2000, §4).
* Chamber pressure, a follower load: the cavity of one side is closed, so the pressure
  p (gauge, Pa) is conservative with potential -p V(u), V the deformed cavity volume,
  V = -1/3 int_Gamma_c x . n da = -1/3 int_Gamma_c (X + u) . cof(F) N dA (Nanson's
  formula n da = J F^-T N dA; N is the solid's outward normal, pointing into the cavity).
  Its variation is the follower load on the deformed walls,
  d(-p V)[v] = int_Gamma_c p J F^-T N . v dA (Bonet & Wood §8.4, eq. 8.32); the test
  suite checks this identity on a deformed state. Only tangential derivatives enter
  cof(F) N, so it is evaluated with F_s.
* Tip force: a dead load f (N, fixed direction) spread uniformly over the end face x = -L
  (traction f / A_tip): its resultant acts at the face centroid, on the neutral layer,
  where the chain's tip force acts.

Newton's method on the coupled (u, p~) system with the exact tangent (NGSolve's symbolic
differentiation of ``Variation`` energies), UMFPACK sparse LU, and load stepping with
bisection in :mod:`fishtail_twin.fe.solve`.
"""

from __future__ import annotations

from dataclasses import dataclass

from fishtail_twin.config import RobotConfig

__all__ = [
    "Material",
    "silicone",
    "neutral_membrane",
    "TailProblem",
    "neo_hookean_energy",
    "membrane_energy",
    "pressure_potential",
    "follower_load",
]


@dataclass(frozen=True)
class Material:
    """Small-strain moduli of a Neo-Hookean solid.

    Attributes:
        youngs_modulus_pa: E, Pa.
        poisson_ratio: nu (< 1/2).
        density_kg_m3: rho, kg/m^3.
    """

    youngs_modulus_pa: float
    poisson_ratio: float
    density_kg_m3: float

    @property
    def mu(self) -> float:
        """Shear modulus E / (2 (1 + nu)), Pa."""
        return self.youngs_modulus_pa / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def kappa(self) -> float:
        """Bulk modulus E / (3 (1 - 2 nu)), Pa."""
        return self.youngs_modulus_pa / (3.0 * (1.0 - 2.0 * self.poisson_ratio))


def neutral_membrane(robot: RobotConfig) -> tuple[str, float, float, float]:
    """The neutral layer as :class:`TailProblem`'s ``membrane`` argument."""
    s = robot.tail_structure
    return (
        "neutral",
        s.neutral_layer_thickness_m,
        s.neutral_layer_youngs_modulus_pa,
        s.neutral_layer_poisson_ratio,
    )


def silicone(robot: RobotConfig) -> Material:
    """The tail's silicone from ``robot.yaml``."""
    return Material(
        robot.silicone_youngs_modulus_pa,
        robot.tail_structure.silicone_poisson_ratio,
        robot.silicone_density_kg_m3,
    )


class TailProblem:
    """Spaces, energy and load parameters of one hyperelastic problem on ``mesh``.

    Args:
        mesh: an ``ngsolve.Mesh`` (see :mod:`fishtail_twin.fe.geometry` for its names).
        materials: ``Material`` per mesh material name.
        order: displacement order p (>= 2); the pressure has order p - 1.
        clamped: boundary names with u = 0 (a regex alternation is built from them).
        membrane: (face name, thickness m, E Pa, nu) of a membrane, or None.
        pressure_faces: boundary names of the pressurized cavity walls (closed cavity).
        traction_faces: boundary name carrying the dead tip load, or None.
        tip_force: force vector (N) of the tip load at load factor 1.
        fixed_components: extra Dirichlet data {boundary: components} for symmetry planes,
            e.g. {"sym_x": (0,)} fixes u_x there.

    Attributes:
        load: the load factor (``ngsolve.Parameter``): pressure in Pa and force scale.
        gfu: the solution (u, p~ / mu_ref) as a GridFunction on the product space.
        mu_ref: the pressure-variable scale, Pa.
    """

    def __init__(
        self,
        mesh,
        materials: dict[str, Material],
        order: int = 2,
        clamped: tuple[str, ...] = ("root",),
        membrane: tuple[str, float, float, float] | None = None,
        pressure_faces: str | None = None,
        traction_faces: str | None = None,
        tip_force: tuple[float, float, float] = (0.0, 0.0, 0.0),
        fixed_components: dict[str, tuple[int, ...]] | None = None,
    ):
        import ngsolve as ng

        self.mesh = mesh
        self.order = order
        self.materials = materials
        names = mesh.GetMaterials()
        missing = sorted(set(names) - set(materials))
        if missing:
            raise ValueError(f"no material for mesh region {missing[0]!r}")  # programming error
        self.mu_ref = max(m.mu for m in materials.values())
        dirichlet = "|".join(clamped)
        comps = []
        fixed = fixed_components or {}
        for k in range(3):
            extra = [b for b, c in fixed.items() if k in c]
            comps.append(
                ng.H1(mesh, order=order, dirichlet="|".join([dirichlet, *extra]).strip("|"))
            )
        self.fes = ng.FESpace([*comps, ng.H1(mesh, order=order - 1)])
        self.load = ng.Parameter(0.0)
        ux, uy, uz, pt = self.fes.TrialFunction()
        u = ng.CF((ux, uy, uz))
        mu = mesh.MaterialCF({k: m.mu for k, m in materials.items()}, default=self.mu_ref)
        kappa = mesh.MaterialCF({k: m.kappa for k, m in materials.items()}, default=1.0)
        self.density = mesh.MaterialCF(
            {k: m.density_kg_m3 for k, m in materials.items()}, default=0.0
        )
        self.a = ng.BilinearForm(self.fes, symmetric=True)
        grad_u = ng.CF((ng.grad(ux), ng.grad(uy), ng.grad(uz)), dims=(3, 3))
        self.a += ng.Variation(
            neo_hookean_energy(grad_u, pt, mu, kappa, self.mu_ref).Compile() * ng.dx
        )
        if membrane is not None:
            face, t, e, nu = membrane
            w_m = membrane_energy(ux, uy, uz, t, e, nu)
            self.a += ng.Variation(w_m.Compile() * ng.ds(face))
        if pressure_faces:
            self.a += ng.Variation(
                pressure_potential(ux, uy, uz, self.load).Compile() * ng.ds(pressure_faces)
            )
        self.tip_area = 0.0
        if traction_faces:
            self.tip_area = ng.Integrate(
                1.0, mesh, ng.BND, definedon=mesh.Boundaries(traction_faces)
            )
            f = ng.CF(tuple(float(c) / self.tip_area for c in tip_force))
            self.a += ng.Variation(-self.load * ng.InnerProduct(f, u) * ng.ds(traction_faces))
        self.gfu = ng.GridFunction(self.fes)

    @property
    def ndof(self) -> int:
        """Free degrees of freedom."""
        return int(sum(self.fes.FreeDofs()))

    def displacement(self):
        """The displacement field u as a 3-vector CoefficientFunction, m."""
        import ngsolve as ng

        return ng.CF(tuple(self.gfu.components[k] for k in range(3)))

    def hydrostatic_pressure(self):
        """p~ (hydrostatic Cauchy stress, Pa) as a CoefficientFunction."""
        return self.mu_ref * self.gfu.components[3]

    def deformation_gradient(self):
        """F = I + grad u of the solution (3x3 CoefficientFunction)."""
        import ngsolve as ng

        g = self.gfu.components
        return ng.Id(3) + ng.CF(tuple(ng.Grad(g[k]) for k in range(3)), dims=(3, 3))


def neo_hookean_energy(grad_u, pt, mu, kappa, mu_ref: float):
    """W(F, p~) per reference volume, J/m^3, with p~ = mu_ref * pt (CoefficientFunctions)."""
    from ngsolve import Det, Id, Trace

    f = Id(3) + grad_u
    j = Det(f)
    p = mu_ref * pt
    return (
        0.5 * mu * (j ** (-2.0 / 3.0) * Trace(f.trans * f) - 3.0)
        + p * (j - 1.0)
        - p * p / (2.0 * kappa)
    )


def _surface_f(ux, uy, uz):
    from ngsolve import CF, Grad, Id

    return Id(3) + CF((Grad(ux).Trace(), Grad(uy).Trace(), Grad(uz).Trace()), dims=(3, 3))


def membrane_energy(ux, uy, uz, thickness: float, youngs: float, nu: float):
    """St. Venant-Kirchhoff membrane energy per reference area, J/m^2 (on a face)."""
    from ngsolve import Id, InnerProduct, OuterProduct, Trace, specialcf

    n = specialcf.normal(3)
    proj = Id(3) - OuterProduct(n, n)
    fs = _surface_f(ux, uy, uz)
    es = 0.5 * proj * (fs.trans * fs - Id(3)) * proj
    lam = youngs * nu / (1.0 - nu * nu)
    mu = youngs / (2.0 * (1.0 + nu))
    return thickness * (0.5 * lam * Trace(es) ** 2 + mu * InnerProduct(es, es))


def _cofactor_normal(ux, uy, uz):
    """cof(F) N = J F^-T N on a boundary face, from the surface gradient (Nanson)."""
    from ngsolve import Det, Inv, specialcf

    fs = _surface_f(ux, uy, uz)
    return Det(fs) * Inv(fs).trans * specialcf.normal(3)


def pressure_potential(ux, uy, uz, pressure):
    """-p V(u) per reference area of the cavity walls: (p / 3) (X + u) . cof(F) N."""
    from ngsolve import CF, InnerProduct, x, y, z

    pos = CF((x + ux, y + uy, z + uz))
    return (pressure / 3.0) * InnerProduct(pos, _cofactor_normal(ux, uy, uz))


def follower_load(ux, uy, uz, pressure, vx, vy, vz):
    """The follower-load virtual work p J F^-T N . v per reference area (for checks)."""
    from ngsolve import CF, InnerProduct

    return pressure * InnerProduct(_cofactor_normal(ux, uy, uz), CF((vx, vy, vz)))
