"""Bending modes of the tail in air, linearized at rest, and the FE-derived link inertia.

Small vibrations about the undeformed state: K phi = omega^2 M phi, with K the Hessian of
the mixed potential (:mod:`fishtail_twin.fe.model`) at u = 0, p~ = 0 (displacement and
pressure blocks) and M = int rho u . v dV (displacement block only). Solved with ARPACK in
shift-invert mode about a small negative shift (scipy.sparse.linalg.eigsh). The rigid
caudal fin is the equivalent block of :func:`fishtail_twin.fe.geometry.fin_block_density`
with E = ``rigid_fin_stiffness_factor`` x the silicone's. A mode is classed as lateral
(in-plane, the chain's plane) bending when most of its kinetic energy is in u_y and u_y is
even in z along the midline (torsion about x also moves the tall section in y, but oddly
in z).

:func:`fe_link_inertia` integrates the mass, centre and inertia about +z of each bar's
slice of the same mesh (chambers hollow, taper exact; the fin block lumped into bar N),
for the chain's natural frequencies with FE-derived inertia.
"""

from __future__ import annotations

import numpy as np

from fishtail_twin.config import FeConfig, RobotConfig
from fishtail_twin.core.chain import LinkInertia
from fishtail_twin.fe.geometry import fin_block_density, mesh_tail
from fishtail_twin.fe.model import Material, TailProblem, neutral_membrane, silicone

__all__ = ["modes_problem", "bending_modes", "fe_link_inertia"]


def modes_problem(robot: RobotConfig, fe: FeConfig, mesh_size_m: float, order: int):
    """The tail with its rigid fin block, clamped at the root, unloaded."""
    mesh = mesh_tail(robot, mesh_size_m, fe.mesh_grading, with_fin=True)
    sil = silicone(robot)
    fin = Material(
        sil.youngs_modulus_pa * fe.rigid_fin_stiffness_factor,
        sil.poisson_ratio,
        fin_block_density(robot),
    )
    membrane = neutral_membrane(robot)
    return TailProblem(mesh, {"silicone": sil, "fin": fin}, order, membrane=membrane)


def _scipy_csr(mat, free: np.ndarray):
    import scipy.sparse as sp

    rows, cols, vals = mat.COO()
    n = mat.height
    a = sp.csr_matrix((np.asarray(vals), (np.asarray(rows), np.asarray(cols))), shape=(n, n))
    return a[free][:, free]


def bending_modes(problem: TailProblem, count: int) -> list[dict]:
    """The ``count`` lowest modes: frequency (Hz) and the u_y share of kinetic energy."""
    import ngsolve as ng
    from scipy.sparse.linalg import eigsh

    fes = problem.fes
    problem.gfu.vec[:] = 0.0
    problem.load.Set(0.0)
    problem.a.AssembleLinearization(problem.gfu.vec)
    ux, uy, uz, _ = fes.TrialFunction()
    vx, vy, vz, _ = fes.TestFunction()
    m = ng.BilinearForm(fes, symmetric=True)
    m += problem.density * (ux * vx + uy * vy + uz * vz) * ng.dx
    m.Assemble()
    free = np.flatnonzero(np.asarray(list(fes.FreeDofs())))
    k = _scipy_csr(problem.a.mat, free)
    mm = _scipy_csr(m.mat, free)
    scale = float(np.max(np.abs(k.diagonal()))) / float(np.max(np.abs(mm.diagonal())))
    sigma = -1e-3 * scale * 1e-6
    vals, vecs = eigsh(k, k=count, M=mm, sigma=sigma, which="LM")
    order = np.argsort(vals)
    out = []
    # u_y dofs of the free set: the second component's range in the compound space
    comp = np.zeros(fes.ndof, dtype=int)
    offset = 0
    for c, space in enumerate(fes.components):
        comp[offset : offset + space.ndof] = c
        offset += space.ndof
    comp = comp[free]
    mesh = problem.mesh
    xs = np.linspace(-0.9 * _length(mesh), -0.1 * _length(mesh), 9)
    z0 = 0.25 * _height(mesh)
    up = mesh(xs, 0.0 * xs, z0 + 0.0 * xs)
    down = mesh(xs, 0.0 * xs, -z0 + 0.0 * xs)
    for i in order:
        v = vecs[:, i]
        e_total = float(v @ (mm @ v))
        vy = np.where(comp == 1, v, 0.0)
        share = float(vy @ (mm @ vy)) / e_total if e_total > 0 else 0.0
        omega2 = max(float(vals[i]), 0.0)
        problem.gfu.vec[:] = 0.0
        problem.gfu.vec.FV().NumPy()[free] = v
        uy = problem.gfu.components[1]
        a, b = np.asarray(uy(up)).ravel(), np.asarray(uy(down)).ravel()
        even = float(np.abs(a + b).sum() / max(np.abs(a).sum() + np.abs(b).sum(), 1e-300))
        out.append(
            {
                "frequency_hz": float(np.sqrt(omega2) / (2 * np.pi)),
                "lateral_share": share,
                "z_symmetry": even,
                "lateral_bending": share > 0.5 and even > 0.8,
            }
        )
    problem.gfu.vec[:] = 0.0
    return out


def _length(mesh) -> float:
    """Tail length: the extent of the silicone along -x, m."""
    pts = np.array([v.point for v in mesh.vertices])
    return float(-pts[:, 0].min())


def _height(mesh) -> float:
    pts = np.array([v.point for v in mesh.vertices])
    return float(pts[:, 2].max() - pts[:, 2].min())


def fe_link_inertia(problem: TailProblem, robot: RobotConfig) -> LinkInertia:
    """Mass properties of the bars (and the fin block on the last) from the FE mesh."""
    import ngsolve as ng

    mesh = problem.mesh
    rho = problem.density
    joints = -np.concatenate([[0.0], np.cumsum(robot.link_length_m)])
    n = robot.n_links
    mass, com_x, inertia = np.zeros(n), np.zeros(n), np.zeros(n)
    for i in range(n):
        hi = joints[i]
        lo = joints[i + 1] if i < n - 1 else -np.inf
        inside = ng.IfPos(ng.x - lo, 1.0, 0.0) * ng.IfPos(hi - ng.x, 1.0, 0.0)
        if i == n - 1:
            inside = ng.IfPos(hi - ng.x, 1.0, 0.0)
        xl = ng.x - hi  # local x of link i (origin at joint i)
        m = ng.Integrate(rho * inside, mesh, order=4)
        mx = ng.Integrate(rho * inside * xl, mesh, order=4)
        i_joint = ng.Integrate(rho * inside * (xl * xl + ng.y * ng.y), mesh, order=4)
        mass[i] = m
        com_x[i] = mx / m
        inertia[i] = i_joint - m * com_x[i] ** 2
    return LinkInertia(mass=mass, com_x=com_x, inertia_com=inertia)
