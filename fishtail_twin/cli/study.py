"""``fishtail-twin study``: convergence (mesh, steps, wake), towed and frequency studies."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from fishtail_twin.cli._common import add_config_argument, print_json

COMMAND = "study"
HELP = (
    "parameter studies: convergence (mesh, steps per cycle, wake length), towed, frequency, "
    "water (the panel method alone under prescribed kinematics, mesh scales 1 / 1.5 / 2)"
)

_GROUPS = {
    "convergence": ("mesh", "steps", "wake"),
    "towed": ("towed",),
    "frequency": ("frequency",),
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("name", choices=sorted(_GROUPS) + ["mesh", "steps", "wake", "water"])
    add_config_argument(parser)
    parser.add_argument("--cycles", type=float, default=6.0, help="pump cycles per run")
    parser.add_argument("--jobs", type=int, default=2, help="parallel processes")
    parser.add_argument(
        "--out",
        default="out/study",
        metavar="DIR",
        help="where the Markdown table and the plot go (default out/study; the committed "
        "results were written with --out docs/results)",
    )
    parser.add_argument("--json", action="store_true", help="print the rows as JSON")
    parser.add_argument(
        "--swim",
        action="store_true",
        help="free-swimming cases: the swimming speed against each parameter (not towed)",
    )


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from fishtail_twin.config import load_config
    from fishtail_twin.core.studies import run_study, study_cases
    from fishtail_twin.errors import InputError

    cfg = load_config(args.config)
    if args.swim and args.name in ("water", "towed"):
        raise InputError(f"study {args.name} has no free-swimming form (drop --swim)")
    if args.name == "water":
        return _run_water(args, cfg)
    studies = _GROUPS.get(args.name, (args.name,))
    mode = "swim" if args.swim else "clamped"
    total = sum(len(study_cases(cfg, s)) for s in studies)
    results = {}
    with tqdm(
        total=total,
        desc=f"study {args.name}",
        unit="run",
        file=sys.stderr,
        disable=args.json or not sys.stderr.isatty(),
    ) as bar:
        for s in studies:
            results[s] = run_study(
                cfg, s, args.cycles, jobs=args.jobs, progress=bar.update, mode=mode
            )
    out = Path(args.out)
    md, png = write_study(out, args.name, results, cfg, args.cycles, swim=args.swim)
    if args.json:
        print_json(
            {
                s: [{k: v for k, v in r.items() if not k.startswith("_")} for r in rows]
                for s, rows in results.items()
            }
        )
    else:
        print(md.read_text())
        print(f"wrote {md} and {png}")
    return 0


#: (row key, scale, heading, format) of the study tables: clamped and free-swimming runs.
_COLUMNS = {
    False: [
        ("mean_thrust_n", 1e3, "mean thrust [mN]", ".3f"),
        ("thrust_amplitude_n", 1e3, "thrust ampl. [mN]", ".3f"),
        ("side_force_amplitude_n", 1e3, "side-force ampl. [mN]", ".3f"),
        ("tip_amplitude_m", 1e3, "tip ampl. [mm]", ".2f"),
    ],
    True: [
        ("mean_speed_mps", 1e3, "speed [mm/s]", ".2f"),
        ("body_lengths_per_s", 1.0, "body lengths/s", ".3f"),
        ("strouhal", 1.0, "Strouhal", ".3f"),
        ("thrust_drag_imbalance", 100.0, "(T - D)/D [%]", "+.1f"),
        ("tip_amplitude_m", 1e3, "tip ampl. [mm]", ".2f"),
    ],
}


def write_study(
    out: Path, name: str, results: dict, cfg, cycles: float, swim: bool = False
) -> tuple[Path, Path]:
    """A Markdown table per study and one figure of its main output (mean thrust, or the
    swimming speed) against each parameter."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, len(results), figsize=(4.5 * len(results), 3.6), squeeze=False)
    cols = _COLUMNS[swim]
    lines = [
        f"# Study: {name}{' (free swimming)' if swim else ''}",
        "",
        f"Written by `fishtail-twin study {name} --cycles {cycles:g}"
        f"{' --swim' if swim else ''}`. Default robot, "
        f"{cfg.pump.amplitude_pa / 1e3:.0f} kPa, {cfg.pump.frequency_hz:g} Hz unless varied; "
        "means over whole cycles after the start-up cycles.",
        "",
    ]
    for ax, (study, rows) in zip(axes[0], results.items(), strict=True):
        param = rows[0]["parameter"]
        refinement = study in _GROUPS["convergence"]  # "change" only means something there
        change_head, change_rule = (" change vs previous |", "---|") if refinement else ("", "")
        main, scale0, head0, _ = cols[0]
        heads = "".join(f" {h} |" for _, _, h, _ in cols[1:])
        lines += [
            f"## {param}",
            "",
            f"| {param} | {head0} |{change_head}{heads} real-time factor |",
            f"|---|---|{change_rule}{'---|' * len(cols[1:])}---|",
        ]
        for r in rows:
            ch = r["change_vs_previous"]
            change = (" - |" if ch is None else f" {100 * ch:+.2f} % |") if refinement else ""
            first, *rest = (f" {_cell(r.get(k), sc, fmt)} |" for k, sc, _, fmt in cols)
            rtf = f" {r['real_time_factor']:.2f} |"
            lines.append(f"| {r['value']:g} |{first}{change}{''.join(rest)}{rtf}")
        lines.append("")
        ax.plot([r["value"] for r in rows], [(r.get(main) or 0.0) * scale0 for r in rows], "o-")
        ax.set_xlabel(param)
        ax.set_ylabel(head0)
        ax.grid(alpha=0.3)
    png = out / f"study_{name}.png"
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    plt.close(fig)
    lines.append(f"![{name}]({png.name})")
    md = out / f"study_{name}.md"
    md.write_text("\n".join(lines) + "\n")
    return md, png


def _cell(value, scale: float, fmt: str) -> str:
    if value is None:
        return "-"
    return format(value * scale, fmt)


def _run_water(args: argparse.Namespace, cfg) -> int:
    """``study water``: :func:`fishtail_twin.core.water_study.water_mesh_study`."""
    from tqdm import tqdm

    from fishtail_twin.core.water_study import water_mesh_study

    with tqdm(total=6, desc="study water", unit="run", file=sys.stderr, disable=args.json) as bar:
        rows = water_mesh_study(cfg, progress=bar.update)
    md = write_water_study(Path(args.out), rows)
    if args.json:
        print_json(rows)
    else:
        print(md.read_text())
        print(f"wrote {md}")
    return 0


def write_water_study(out: Path, rows: list[dict]) -> Path:
    """A Markdown table of the prescribed-kinematics mesh study."""
    out.mkdir(parents=True, exist_ok=True)
    lines = [
        "# Study: the water alone (prescribed kinematics)",
        "",
        "Written by `fishtail-twin study water`: the panel method under a travelling wave",
        "(tip about +-2.5 cm, 1 Hz, 50 steps per cycle, 3 cycles; means over cycles 2-3,",
        "amplitudes and the added mass over cycle 3), every panel count times the scale",
        "(`fishtail_twin/core/water_study.py`).",
        "",
        "| towing speed [m/s] | mesh scale | panels | mean thrust [mN] | change vs previous "
        "| side force 1/2 ptp [mN] | joint-4 torque 1/2 ptp [mN m] | M_a[1,1] [kg m^2] "
        "| M_a[4,4] [kg m^2] | s per step |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    prev = None
    for r in rows:
        t = r["mean_thrust_n"]
        same = prev is not None and prev["speed_m_s"] == r["speed_m_s"]
        change = f"{100 * (t / prev['mean_thrust_n'] - 1):+.2f} %" if prev and same else "-"
        lines.append(
            f"| {r['speed_m_s']:g} | {r['scale']:g} | {r['panels']} | {1e3 * t:.3f} | {change} "
            f"| {1e3 * r['side_force_half_ptp_n']:.1f} "
            f"| {1e3 * r['joint_torque_half_ptp_nm'][-1]:.3f} "
            f"| {r['added_mass_diag'][0]:.4e} | {r['added_mass_diag'][-1]:.4e} "
            f"| {r['s_per_step']:.3f} |"
        )
        prev = r
    md = out / "study_water.md"
    md.write_text("\n".join(lines) + "\n")
    return md
