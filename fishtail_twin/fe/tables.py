"""The chain's FE tables: joint angles under a tip force and under chamber pressure.

``run_tables`` meshes the tail, runs both load cases by load stepping
(:mod:`fishtail_twin.fe.solve`), reduces every converged level to joint angles by one rule
(:mod:`fishtail_twin.fe.reduction`) and writes ``tip_force.csv`` and ``pressure.csv`` in
the format of :mod:`fishtail_twin.core.chain.calibration` (``force_n > 0`` along -y at the tail
end; ``pressure_pa > 0`` in the left, +y, chambers; angles positive counter-clockwise
about +z), VTU files for ParaView, and optionally Fig. 3 (deformed mid-height sections).

The pressure table runs to ``fe.yaml`` ``pressure_max_pa``, the tail's rated pressure,
which is kept below its ballooning limit (docs/fe_model.md). If Newton fails at some level
anyway (another design), the rows reached so far are still written (with a comment naming
the failure); the summary's ``errors`` and ``rated_pressure_pa`` (the last pressure row
reached) say so, and ``fishtail-twin fe tables`` exits with an error naming the level.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fishtail_twin.config import FeConfig, RobotConfig
from fishtail_twin.fe.geometry import mesh_tail, section_outlines
from fishtail_twin.fe.model import TailProblem, neutral_membrane, silicone
from fishtail_twin.fe.reduction import joint_angles_from_points, joint_reference_x
from fishtail_twin.fe.solve import FeSolveError, NewtonStats, solve_levels

__all__ = ["TableResult", "tail_problem", "run_table", "run_tables", "write_table"]

KINDS = {
    "tip_force": ("force_n", "N", "tip_force.csv"),
    "pressure": ("pressure_pa", "Pa", "pressure.csv"),
}


@dataclass
class TableResult:
    """One table.

    Attributes:
        kind: ``tip_force`` or ``pressure``.
        load: converged load levels, (R,), N or Pa.
        theta: joint angles, (R, N), rad.
        max_stretch: largest principal stretch in the silicone at each level, (R,).
        outlines: deformed mid-height outlines at each level (list of lists of (M, 2)).
        stats: Newton counters.
        error: the failure message, if Newton stopped before the last level.
    """

    kind: str
    load: list = field(default_factory=list)
    theta: list = field(default_factory=list)
    max_stretch: list = field(default_factory=list)
    outlines: list = field(default_factory=list)
    stats: NewtonStats = field(default_factory=NewtonStats)
    error: str | None = None
    seconds: float = 0.0


def tail_problem(robot: RobotConfig, mesh, order: int, kind: str) -> TailProblem:
    """The tail's problem for one load case: load factor = force (N) or pressure (Pa)."""
    membrane = neutral_membrane(robot)
    mats = {"silicone": silicone(robot)}
    if kind == "tip_force":
        return TailProblem(
            mesh, mats, order, membrane=membrane, traction_faces="tip", tip_force=(0, -1, 0)
        )
    return TailProblem(mesh, mats, order, membrane=membrane, pressure_faces="chamber_left")


def max_principal_stretch(problem: TailProblem) -> float:
    """Largest principal stretch sqrt(max eig C) at the element vertices and centroids."""
    import ngsolve as ng

    ir = ng.IntegrationRule(
        points=[(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (0.25, 0.25, 0.25)],
        weights=[0.2] * 5,
    )
    f = problem.deformation_gradient()
    vals = np.asarray(f(problem.mesh.MapToAllElements(ir, ng.VOL))).reshape(-1, 3, 3)
    c = np.einsum("kji,kjl->kil", vals, vals)
    return float(np.sqrt(np.max(np.linalg.eigvalsh(c))))


def _deformed(problem: TailProblem, points: np.ndarray) -> np.ndarray:
    """X + u at reference points (K, 3), m; NaN rows for points outside the mesh."""
    mesh = problem.mesh
    mp = mesh(points[:, 0], points[:, 1], points[:, 2])
    found = mp["nr"] >= 0
    out = np.full_like(points, np.nan)
    if np.any(found):
        u = np.asarray(problem.displacement()(mp[found])).reshape(-1, 3)
        out[found] = points[found] + u
    return out


def joint_angles(problem: TailProblem, robot: RobotConfig) -> np.ndarray:
    """The reduction rule of :mod:`fishtail_twin.fe.reduction` on the current state, (N,)."""
    x = joint_reference_x(robot.link_length_m)
    ref = np.column_stack([x, np.zeros_like(x), np.zeros_like(x)])
    ref[-1, 0] += 1e-9  # the tail end, just inside the mesh
    xy = _deformed(problem, ref)[:, :2]
    if not np.all(np.isfinite(xy)):  # programming error: the midline is inside the mesh
        raise RuntimeError("a joint point is outside the mesh")
    return joint_angles_from_points(xy)


def run_table(
    robot: RobotConfig,
    fe: FeConfig,
    mesh,
    kind: str,
    levels: np.ndarray,
    order: int,
    vtu_dir: Path | None = None,
    progress: Callable[[str], None] | None = None,
    csv: tuple[Path, str] | None = None,
) -> TableResult:
    """Run one table; stops at the first Newton failure (``result.error`` set).

    With ``csv`` = (path, note) the table is rewritten after every converged level, so an
    interrupted run keeps the rows it reached.
    """
    import ngsolve as ng

    column, unit, _ = KINDS[kind]
    problem = tail_problem(robot, mesh, order, kind)
    result = TableResult(kind)
    outlines = section_outlines(robot)
    t0 = time.perf_counter()

    def on_level(level: float) -> None:
        result.load.append(float(level))
        result.theta.append(joint_angles(problem, robot))
        result.max_stretch.append(max_principal_stretch(problem))
        result.outlines.append([_deformed(problem, p)[:, :2] for p in _inside(outlines)])
        if vtu_dir is not None:
            vtu_dir.mkdir(parents=True, exist_ok=True)
            ng.VTKOutput(
                ma=mesh,
                coefs=[problem.displacement(), problem.hydrostatic_pressure()],
                names=["displacement_m", "hydrostatic_stress_pa"],
                filename=str(vtu_dir / f"{kind}_{len(result.load) - 1:02d}"),
                subdivision=0,
            ).Do()
        if csv is not None:
            write_table(result, *csv)
        if progress:
            progress(
                f"{kind}: {level:g} {unit} converged, total bending "
                f"{np.degrees(result.theta[-1].sum()):.2f} deg, "
                f"max stretch {result.max_stretch[-1]:.3f}"
            )

    try:
        solve_levels(problem, list(levels), 1.0, fe, on_level, unit=unit, stats=result.stats)
    except FeSolveError as exc:
        result.error = f"{kind} table: {exc}"
    result.seconds = time.perf_counter() - t0
    return result


def _inside(outlines: list[np.ndarray]) -> list[np.ndarray]:
    """Outline points nudged 1 um into the material so the mesh search finds them."""
    out = []
    for k, p in enumerate(outlines):
        q = p.copy()
        if k == 0:  # outer boundary: toward the centre line and into the tail
            q[:, 1] *= 1.0 - 1e-4
            q[:, 0] = np.clip(q[:, 0], q[:, 0].min() + 1e-6, -1e-6)
        else:  # chamber: away from the chamber centre
            c = 0.5 * (q.min(axis=0) + q.max(axis=0))
            d = np.sign(q - c)
            q[:, :2] += 1e-6 * d[:, :2]
        out.append(q)
    return out


def write_table(result: TableResult, path: Path, note: str) -> Path:
    """Write ``result`` in the calibration CSV format, with ``note`` as # comments."""
    column, _, _ = KINDS[result.kind]
    n = len(result.theta[0]) if result.theta else 0
    header = ",".join([column] + [f"theta_{i}_rad" for i in range(1, n + 1)])
    lines = [f"# {line}" for line in note.splitlines()]
    if result.error:
        lines.append(f"# INCOMPLETE: {result.error}")
    lines.append(header)
    for load, th in zip(result.load, result.theta, strict=True):
        lines.append(f"{load:.10g}," + ",".join(f"{v:.10g}" for v in th))
    path.write_text("\n".join(lines) + "\n")
    return path


def table_levels(kind: str, fe: FeConfig, pressure_max_pa: float) -> np.ndarray:
    """Load levels of a table: 0 and equal steps to the maximum (``fe.tip_force_levels``
    to ``tip_force_max_n``; ``fe.pressure_levels`` to ``pressure_max_pa``)."""
    if kind == "tip_force":
        return np.linspace(0.0, fe.tip_force_max_n, fe.tip_force_levels + 1)
    return np.linspace(0.0, pressure_max_pa, fe.pressure_levels + 1)


def run_tables(
    robot: RobotConfig,
    fe: FeConfig,
    pressure_max_pa: float,
    out: Path,
    mesh_size_m: float,
    order: int,
    command: str,
    vtu: bool = True,
    progress: Callable[[str], None] | None = None,
) -> tuple[dict, dict[str, TableResult]]:
    """Both tables on one mesh; writes the CSVs (and VTU files) into ``out``.

    Returns:
        (the JSON summary, the results by kind). If a table stopped early, its CSV holds
        the rows reached and ``summary["errors"]`` says where Newton failed.
    """
    import ngsolve as ng

    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    mesh = mesh_tail(robot, mesh_size_m, fe.mesh_grading)
    mesh_s = time.perf_counter() - t0
    results: dict[str, TableResult] = {}
    files = {}
    ndof = 0
    for kind in KINDS:
        levels = table_levels(kind, fe, pressure_max_pa)
        ndof = tail_problem(robot, mesh, order, kind).ndof if not ndof else ndof
        note = (
            f"FE table written by `{command}`\n"
            f"NGSolve {ng.__version__}, mesh size {mesh_size_m:g} m (grading "
            f"{fe.mesh_grading:g}), {mesh.ne} tetrahedra, order {order}, {ndof} dofs.\n"
            "Joint angles: polyline through the deformed joint points of the neutral-layer "
            "midline (fishtail_twin/fe/reduction.py)."
        )
        if kind == "pressure":
            note += (
                f"\nRows to {pressure_max_pa:g} Pa (fe.yaml pressure_max_pa): the tail's rated "
                "pressure, below its ballooning limit; a chain calibrated from this table is "
                "rated to its last row."
            )
        path = out / KINDS[kind][2]
        res = run_table(
            robot,
            fe,
            mesh,
            kind,
            levels,
            order,
            out / "vtu" if vtu else None,
            progress,
            csv=(path, note),
        )
        results[kind] = res
        files[kind] = str(write_table(res, path, note))
    wall = time.perf_counter() - t0
    newton = sum(r.stats.newton_steps for r in results.values())
    factor = sum(r.stats.factor_seconds for r in results.values())
    summary = {
        "tip_force_csv": files["tip_force"],
        "pressure_csv": files["pressure"],
        "mesh_size_m": mesh_size_m,
        "mesh_grading": fe.mesh_grading,
        "order": order,
        "elements": mesh.ne,
        "dofs": ndof,
        "newton_steps": newton,
        "newton_steps_per_table": {k: r.stats.newton_steps for k, r in results.items()},
        "load_step_bisections": sum(r.stats.bisections for r in results.values()),
        "seconds_per_newton_step": factor / newton if newton else None,
        "mesh_seconds": mesh_s,
        "wall_time_s": wall,
        "threads": fe.threads,
        "max_principal_stretch": max(max(r.max_stretch, default=1.0) for r in results.values()),
        "max_principal_stretch_per_table": {
            k: max(r.max_stretch, default=1.0) for k, r in results.items()
        },
        "total_bending_at_max_rad": {
            k: float(np.sum(r.theta[-1])) if r.theta else 0.0 for k, r in results.items()
        },
        "max_load_reached": {k: r.load[-1] if r.load else 0.0 for k, r in results.items()},
        "pressure_max_pa": pressure_max_pa,
        "rated_pressure_pa": results["pressure"].load[-1] if results["pressure"].load else 0.0,
        "errors": [r.error for r in results.values() if r.error],
    }
    return summary, results
