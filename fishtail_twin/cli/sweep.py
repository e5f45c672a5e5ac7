"""``fishtail-twin sweep``: pressures x frequencies in parallel, with the a p^2 fit and plots."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from fishtail_twin.cli._common import print_json
from fishtail_twin.cli.simulate import add_case_arguments

COMMAND = "sweep"
HELP = "run the offline twin over pressures x frequencies (parallel) and fit T = a p^2"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--pressures", required=True, metavar="LIST", help="Pa: 'a,b,c' or 'start:stop:step'"
    )
    parser.add_argument(
        "--frequencies",
        default=None,
        metavar="LIST",
        help="Hz: 'a,b,c' or 'start:stop:step' (default: pump.yaml)",
    )
    parser.add_argument("--jobs", type=int, default=2, help="parallel processes (default 2)")
    add_case_arguments(parser)


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from fishtail_twin.config import load_config
    from fishtail_twin.core.sweep import fit_parabola, parse_list, run_sweep
    from fishtail_twin.errors import InputError

    cfg = load_config(args.config)
    pressures = parse_list(args.pressures, "--pressures")
    freqs = (
        parse_list(args.frequencies, "--frequencies")
        if args.frequencies
        else [cfg.pump.frequency_hz]
    )
    if args.jobs < 1:
        raise InputError(f"--jobs must be >= 1, got {args.jobs}")
    for p in pressures:
        if not 0 <= p <= cfg.pump.rated_pressure_pa:
            raise InputError(
                f"--pressures: {p:g} Pa is outside 0..{cfg.pump.rated_pressure_pa:g}"
                " Pa (pump.yaml rated_pressure_pa)"
            )
    for f in freqs:
        if f <= 0:
            raise InputError(f"--frequencies: {f:g} Hz must be > 0")
    n = len(pressures) * len(freqs)
    with tqdm(
        total=n,
        desc="sweep",
        unit="case",
        file=sys.stderr,
        disable=args.json or not sys.stderr.isatty(),
    ) as bar:
        rows = run_sweep(
            cfg,
            pressures,
            freqs,
            jobs=args.jobs,
            progress=bar.update,
            cycles=args.cycles,
            speed_m_s=args.speed,
            water=args.water,
            coupling=args.coupling,
        )
    f0 = freqs[0]
    at_f0 = [r for r in rows if r["frequency_Hz"] == f0]
    fit = fit_parabola([r["pressure_Pa"] for r in at_f0], [r["mean_thrust_N"] for r in at_f0])
    files = []
    if args.out:
        files = write_sweep_outputs(Path(args.out), rows, fit, f0)
    public = [{k: v for k, v in r.items() if not k.startswith("_")} for r in rows]
    if args.json:
        print_json({"rows": public, "fit": fit, "files": [str(f) for f in files]})
        return 0
    print(f"{'p [kPa]':>8} {'f [Hz]':>7} {'thrust [mN]':>12} {'side [mN]':>10} {'tip [mm]':>9}")
    for r in public:
        print(
            f"{r['pressure_Pa'] / 1e3:8.1f} {r['frequency_Hz']:7.2f} "
            f"{r['mean_thrust_N'] * 1e3:12.4f} {r['mean_side_force_N'] * 1e3:10.4f} "
            f"{r['tip_amplitude_m'] * 1e3:9.2f}"
        )
    print(
        f"fit at {f0:g} Hz: T = a p^2 with a = {fit['a_N_per_Pa2']:.4g} N/Pa^2, "
        f"R^2 = {fit['r2']:.4f}"
    )
    for f in files:
        print(f"wrote {f}")
    return 0


def write_sweep_outputs(out: Path, rows: list[dict], fit: dict, f0: float) -> list[Path]:
    """CSV of the rows plus Figs. 8 and 9 (first frequency) and the frequency-sweep plot."""
    import csv

    from fishtail_twin import plots

    out.mkdir(parents=True, exist_ok=True)
    keys = [k for k in rows[0] if not k.startswith("_")]
    with (out / "sweep.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    files = [out / "sweep.csv"]
    at_f0 = [r for r in rows if r["frequency_Hz"] == f0]
    shown = [r for r in at_f0 if r["pressure_Pa"] > 0]
    if len(shown) > 4:  # keep Fig. 8 readable: four pressures spread over the range
        idx = sorted({round(i * (len(shown) - 1) / 3) for i in range(4)})
        shown = [shown[i] for i in idx]
    files.append(
        plots.plot_forces_vs_time(
            [(r["pressure_Pa"], r["_record"]) for r in shown], out / "fig8_forces_vs_time.png"
        )
    )
    if len(at_f0) >= 2:
        files.append(
            plots.plot_mean_thrust_vs_pressure(
                [r["pressure_Pa"] for r in at_f0],
                [r["mean_thrust_N"] for r in at_f0],
                fit["a_N_per_Pa2"],
                fit["r2"],
                out / "fig9_mean_thrust_vs_pressure.png",
            )
        )
    with_wake = [r for r in at_f0 if r.get("_wake") is not None and r["pressure_Pa"] > 0]
    if with_wake:  # Fig. 10: the lowest and the highest pressure side by side
        pair = [with_wake[0], with_wake[-1]] if len(with_wake) > 1 else with_wake
        files.append(
            plots.plot_wake(
                [(f"{r['pressure_Pa'] / 1e3:.0f} kPa", *r["_wake"]) for r in pair],
                out / "fig10_wake.png",
            )
        )
    freqs = sorted({r["frequency_Hz"] for r in rows})
    if len(freqs) >= 2:
        p_top = max(r["pressure_Pa"] for r in rows)
        fr = [r for r in rows if r["pressure_Pa"] == p_top]
        files.append(
            plots.plot_frequency_sweep(
                [r["frequency_Hz"] for r in fr],
                [r["mean_thrust_N"] for r in fr],
                [r["tip_amplitude_m"] for r in fr],
                out / "frequency_sweep.png",
                p_top,
            )
        )
    return files
