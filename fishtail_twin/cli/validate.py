"""``fishtail-twin validate CASE``: the panel method against analytic and published results.

The cases live in :mod:`fishtail_twin.core.hydro.validation`; this module parses options,
shows a table (or ``--json``: a list of {"case", "params", "computed", "reference",
"rel_error", ...}) and optionally plots the case's curves.
"""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING, Any

from fishtail_twin.cli._common import positive
from fishtail_twin.errors import InputError

if TYPE_CHECKING:
    from fishtail_twin.core.hydro.validation import ValidationRecord

COMMAND = "validate"
HELP = (
    "validate the panel method (sphere, spheroid, plate, wing, theodorsen, garrick, wagner, "
    "naca0012, all)"
)

CASE_NAMES = (
    "sphere",
    "spheroid",
    "plate",
    "wing",
    "theodorsen",
    "garrick",
    "wagner",
    "naca0012",
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("case", choices=(*CASE_NAMES, "all"), help="validation case")
    parser.add_argument("--k", type=positive(float), help="reduced frequency omega b / U")
    parser.add_argument("--motion", choices=("heave", "pitch"), help="theodorsen motion")
    parser.add_argument("--pivot", type=float, help="pitch axis, chord fraction from the LE")
    parser.add_argument(
        "--amplitude",
        type=positive(float),
        help="heave h0/c, or pitch amplitude in rad (theodorsen --motion pitch)",
    )
    parser.add_argument(
        "--aspect-ratio",
        type=positive(float),
        help="wing span/chord, or a/b of the spheroid",
    )
    parser.add_argument(
        "--panels",
        type=positive(int, least=1),  # the mesh builders need at least 2
        help="resolution: rings along the sphere/spheroid, or chordwise panels per side",
    )
    parser.add_argument("--dt-per-cycle", type=positive(int), help="time steps per cycle")
    parser.add_argument(
        "--thickness",
        type=positive(float),
        help="t/c of a closed NACA 00xx wing for wing/theodorsen/garrick/wagner (default: the "
        "zero-thickness lattice; theodorsen then compares with the converged 2-D section)",
    )
    parser.add_argument("--json", action="store_true", help="print the records as JSON")
    parser.add_argument("--plot", metavar="FIG.png", help="write a plot of the case's curves")


def _params(args: argparse.Namespace, case: str) -> dict[str, Any]:
    p: dict[str, Any] = {
        "k": args.k,
        "motion": args.motion,
        "pivot": args.pivot,
        "amplitude": args.amplitude,
        "aspect_ratio": args.aspect_ratio,
        "dt_per_cycle": args.dt_per_cycle,
        "thickness": args.thickness,
    }
    if args.thickness is not None and not args.thickness < 0.5:
        raise InputError(f"--thickness must be a t/c below 0.5, got {args.thickness}")
    if args.pivot is not None and not 0.0 <= args.pivot <= 1.0:
        raise InputError(f"--pivot must be a chord fraction in [0, 1], got {args.pivot}")
    if case in ("sphere", "spheroid"):
        p["n_axial"] = args.panels
        p["aspect"] = args.aspect_ratio
    elif case == "plate":
        p["n_rings"] = args.panels
    else:
        p["n_chord"] = args.panels
    if case == "naca0012" and args.amplitude is not None:
        p["heave_amp"] = args.amplitude
    if case == "spheroid" and args.aspect_ratio is not None and args.aspect_ratio <= 1.0:
        raise InputError(
            f"--aspect-ratio of a prolate spheroid must be > 1, got {args.aspect_ratio}"
        )
    return p


def _table(records: list[ValidationRecord]) -> str:
    lines = [f"{'case':<11} {'computed':>11} {'reference':>11} {'rel_error':>10}  params / extra"]
    for r in records:
        ref = "-" if r["reference"] is None else f"{r['reference']:.5g}"
        err = "-" if r["rel_error"] is None else f"{100 * r['rel_error']:+.2f} %"
        params = ", ".join(
            f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in r["params"].items()
        )
        extra = {
            k: v
            for k, v in r.items()
            if k not in ("case", "params", "computed", "reference", "rel_error", "_series")
        }
        ext = "; ".join(
            f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in extra.items()
        )
        lines.append(f"{r['case']:<11} {r['computed']:>11.5g} {ref:>11} {err:>10}  {params}")
        if ext:
            lines.append(f"{'':<46}{ext}")
    return "\n".join(lines)


def _plot(records: list[ValidationRecord], path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with_series = [r for r in records if r.get("_series")]
    if not with_series:
        raise InputError("this case has no curves to plot")
    fig, axes = plt.subplots(
        len(with_series), 1, figsize=(6.4, 3.2 * len(with_series)), squeeze=False
    )
    for ax, r in zip(axes[:, 0], with_series, strict=True):
        s = r["_series"]
        keys = list(s)
        order = sorted(range(len(s[keys[0]])), key=s[keys[0]].__getitem__)
        x = [s[keys[0]][i] for i in order]
        for key in keys[1:]:
            style = "--" if "ref" in key or "jones" in key else "-"
            marker = "." if r["case"] == "sphere" and style == "-" else None
            ls = "none" if marker else style
            ax.plot(x, [s[key][i] for i in order], linestyle=ls, marker=marker, ms=3, label=key)
        ax.set_xlabel(keys[0])
        ax.set_title(
            f"{r['case']}: "
            + ", ".join(
                f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
                for k, v in list(r["params"].items())[:5]
            ),
            fontsize=8,
        )
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from fishtail_twin.cli._common import print_json
    from fishtail_twin.core.hydro.validation import run_case

    names = CASE_NAMES if args.case == "all" else (args.case,)
    records: list[ValidationRecord] = []
    quiet = args.json or not sys.stderr.isatty()
    for name in tqdm(names, desc="validate", file=sys.stderr, disable=quiet or len(names) == 1):
        records.extend(run_case(name, **_params(args, name)))
    if args.plot:
        _plot(records, args.plot)
    if args.json:
        print_json([{k: v for k, v in r.items() if k != "_series"} for r in records])
    else:
        print(_table(records))
        if args.plot:
            print(f"plot: {args.plot}")
    return 0
