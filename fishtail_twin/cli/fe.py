"""``fishtail-twin fe tables|validate|modes``: the nonlinear FE model of the silicone tail."""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from pathlib import Path

from fishtail_twin.cli._common import add_config_argument, positive, print_json
from fishtail_twin.errors import InputError

COMMAND = "fe"
HELP = (
    "nonlinear finite-element model of the tail (NGSolve): the chain's tip-force and "
    "pressure tables, validation cases, bending modes"
)
_CASES = ("beam", "uniaxial", "inflation")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="fe_command", metavar="ACTION", required=True)
    t = sub.add_parser("tables", help="tip_force.csv and pressure.csv for `calibrate`")
    add_config_argument(t)
    t.add_argument("--out", default="out/fe", metavar="DIR", help="output directory (out/fe)")
    t.add_argument("--mesh-size", type=positive(float), metavar="M", help="maxh, m (fe.yaml)")
    t.add_argument("--order", type=positive(int), metavar="P", help="element order (fe.yaml)")
    t.add_argument(
        "--levels",
        type=positive(int),
        nargs=2,
        metavar=("NF", "NP"),
        help="non-zero rows of the tip-force and pressure tables (fe.yaml)",
    )
    t.add_argument(
        "--max-pressure",
        type=positive(float),
        metavar="PA",
        help="top of the pressure table, the tail's rated pressure (fe.yaml pressure_max_pa)",
    )
    t.add_argument("--no-vtu", action="store_true", help="skip the ParaView VTU files")
    t.add_argument("--plot", action="store_true", help="write Fig. 3 (deformed sections)")
    t.add_argument("--json", action="store_true", help="print the run summary as JSON")
    v = sub.add_parser("validate", help="the FE model against analytic solutions")
    v.add_argument("case", choices=(*_CASES, "all"))
    add_config_argument(v)
    v.add_argument("--mesh-size", type=positive(float), metavar="M", help="maxh, m")
    v.add_argument("--json", action="store_true", help="print the records as JSON")
    st = sub.add_parser("mesh-study", help="joint angles against the mesh size (Markdown)")
    add_config_argument(st)
    st.add_argument("--sizes", default="0.015,0.008,0.006", help="maxh list, m")
    st.add_argument("--pressure", type=positive(float), default=9e4, help="Pa (below the limit)")
    st.add_argument("--pressure-steps", type=positive(int), default=4)
    st.add_argument(
        "--out", default="out/fe_mesh_study.md", metavar="FILE.md", help="(out/fe_mesh_study.md)"
    )
    st.add_argument("--threads", type=positive(int), help="TaskManager threads (fe.yaml)")
    m = sub.add_parser("modes", help="bending frequencies in air, linearized at rest")
    add_config_argument(m)
    m.add_argument("--mesh-size", type=positive(float), metavar="M", help="maxh, m (fe.yaml)")
    m.add_argument("--order", type=positive(int), metavar="P", help="element order (fe.yaml)")
    m.add_argument("--json", action="store_true", help="print as JSON")


def _settings(args):
    from fishtail_twin.config import load_config, load_named_section

    cfg = load_config(args.config)
    fe = load_named_section("fe", args.config)
    order = getattr(args, "order", None) or fe.element_order
    if order < 2:
        raise InputError(f"--order: expected >= 2 (Taylor-Hood elements), got {order}")
    if getattr(args, "levels", None):
        fe = dataclasses.replace(
            fe, tip_force_levels=args.levels[0], pressure_levels=args.levels[1]
        )
    mesh_size = getattr(args, "mesh_size", None) or fe.mesh_size_m
    return cfg, fe, order, mesh_size


def _say(quiet: bool):
    def say(message: str) -> None:
        if not quiet:
            print(message, file=sys.stderr, flush=True)

    return say


def _tables(args) -> int:
    from fishtail_twin.fe.plots import plot_deformed_sections
    from fishtail_twin.fe.solve import FeSolveError
    from fishtail_twin.fe.tables import run_tables

    cfg, fe, order, mesh_size = _settings(args)
    out = Path(args.out)
    command = "fishtail-twin " + " ".join(sys.argv[1:]) if sys.argv[1:2] == ["fe"] else "fe tables"
    summary, results = run_tables(
        cfg.robot,
        fe,
        args.max_pressure or fe.pressure_max_pa,
        out,
        mesh_size,
        order,
        command,
        vtu=not args.no_vtu,
        progress=_say(args.json),
    )
    if args.plot and results["pressure"].load:
        summary["fig3"] = str(plot_deformed_sections(results["pressure"], out / "fig3.png"))
    if args.json:
        print_json(summary)
    else:
        print(f"wrote {summary['tip_force_csv']} and {summary['pressure_csv']}")
        print(
            f"mesh {summary['mesh_size_m']:g} m: {summary['elements']} tetrahedra, "
            f"{summary['dofs']} dofs (order {order}); {summary['newton_steps']} Newton steps, "
            f"{summary['seconds_per_newton_step']:.2f} s each; {summary['wall_time_s']:.0f} s"
        )
        print(f"largest principal stretch: {summary['max_principal_stretch']:.3f}")
        if not summary["errors"]:
            print(
                f"pressure table to {summary['rated_pressure_pa']:g} Pa (pressure_max_pa): a "
                "chain calibrated from it is rated to there"
            )
        if "fig3" in summary:
            print(f"wrote {summary['fig3']}")
    if summary["errors"]:
        r = results["pressure"] if results["pressure"].error else results["tip_force"]
        hint = limit_hint(summary) if results["pressure"].error else ""
        raise FeSolveError(
            "; ".join(summary["errors"]) + " (the rows reached were written)" + hint,
            failed_load=math.nan,
            reached=r.load[-1] if r.load else 0.0,
        )
    return 0


def limit_hint(summary: dict) -> str:
    """What to do when the pressure table stopped early (Newton failed: ballooning)."""
    reached, asked = summary["rated_pressure_pa"], summary["pressure_max_pa"]
    if reached <= 0.0:
        return "; no pressure row converged: check the mesh and fe.yaml's Newton settings"
    return (
        f"; the tail's limit is below the requested {asked:g} Pa: rerun with --max-pressure "
        f"{reached:g} (or lower; fe.yaml pressure_max_pa) for a table that ends below it"
    )


def _validate(args) -> int:
    from fishtail_twin.fe.validation import run_case

    cfg, fe, _, _ = _settings(args)
    names = _CASES if args.case == "all" else (args.case,)
    records = []
    for name in names:
        kwargs = {"mesh_size_m": args.mesh_size} if args.mesh_size else {}
        records.extend(run_case(name, cfg.robot, fe, **kwargs))
    if args.json:
        print_json(records)
        return 0
    print(f"{'case':<10} {'computed':>12} {'reference':>12} {'rel_error':>10}  params")
    for r in records:
        params = ", ".join(
            f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in r["params"].items()
        )
        print(
            f"{r['case']:<10} {r['computed']:>12.6g} {r['reference']:>12.6g} "
            f"{100 * r['rel_error']:>+9.3f} %  {params}"
        )
    return 0


def _modes(args) -> int:
    from fishtail_twin.core.chain import Chain
    from fishtail_twin.fe.modes import bending_modes, fe_link_inertia, modes_problem

    cfg, fe, order, mesh_size = _settings(args)
    problem = modes_problem(cfg.robot, fe, mesh_size, order)
    modes = bending_modes(problem, fe.modes_count)
    inertia = fe_link_inertia(problem, cfg.robot)
    chain_hz = Chain(cfg.robot, cfg.chain, inertia=inertia).natural_frequencies()
    lateral = [m["frequency_hz"] for m in modes if m["lateral_bending"]]
    out = {
        "mesh_size_m": mesh_size,
        "order": order,
        "dofs": problem.ndof,
        "modes": modes,
        "lateral_bending_hz": lateral,
        "chain_natural_frequencies_fe_inertia_hz": chain_hz.tolist(),
        "chain_config": cfg.directory,
        "first_lateral_rel_difference": (chain_hz[0] - lateral[0]) / lateral[0]
        if lateral
        else None,
        "fe_link_mass_kg": inertia.mass.tolist(),
        "fe_link_inertia_joint_kg_m2": inertia.inertia_joint.tolist(),
    }
    if args.json:
        print_json(out)
        return 0
    print(f"FE modes in air (mesh {mesh_size:g} m, order {order}, {problem.ndof} dofs):")
    for i, m in enumerate(modes, 1):
        kind = "lateral bending" if m["lateral_bending"] else "other"
        print(
            f"  {i}: {m['frequency_hz']:8.3f} Hz  ({kind}; u_y share {m['lateral_share']:.2f},"
            f" z-symmetry {m['z_symmetry']:.2f})"
        )
    print(
        "chain ("
        + cfg.directory
        + "/chain.yaml) with FE-derived inertia: "
        + ", ".join(f"{f:.3f}" for f in chain_hz)
        + " Hz"
    )
    if lateral:
        print(f"first lateral mode: chain vs FE {100 * out['first_lateral_rel_difference']:+.1f} %")
    return 0


def _mesh_study(args) -> int:
    from fishtail_twin.fe.study import run_mesh_study, with_threads, write_mesh_study

    cfg, fe, order, _ = _settings(args)
    try:
        sizes = [float(v) for v in args.sizes.split(",")]
    except ValueError:
        raise InputError(f"--sizes: expected comma-separated numbers, got {args.sizes!r}") from None
    if args.threads:
        fe = with_threads(fe, args.threads)
    rows = run_mesh_study(
        cfg.robot,
        fe,
        sorted(sizes, reverse=True),
        args.pressure,
        args.pressure_steps,
        order,
        _say(False),
    )
    command = "fishtail-twin " + " ".join(sys.argv[1:])
    path = write_mesh_study(rows, Path(args.out), command, order)
    print(path.read_text())
    return 0


def run(args: argparse.Namespace) -> int:
    actions = {"tables": _tables, "validate": _validate, "modes": _modes, "mesh-study": _mesh_study}
    return actions[args.fe_command](args)
