"""``fishtail-twin swim``: the free-swimming fish offline (surge, sway, yaw + the tail)."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from fishtail_twin.cli._common import add_config_argument, print_json

COMMAND = "swim"
HELP = (
    "free swimming offline: the whole fish in surge, sway and yaw with viscous drag; "
    "speed, Strouhal number, heading, cost of transport"
)

_DOFS = ("surge", "sway", "yaw")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--pressure", type=float, default=None, metavar="PA", help="pump amplitude, Pa"
    )
    parser.add_argument(
        "--frequency", type=float, default=None, metavar="HZ", help="pump frequency, Hz"
    )
    parser.add_argument(
        "--bias",
        type=float,
        default=None,
        metavar="PA",
        help="pump bias, Pa (steering: > 0 bends the tail to -y and turns the fish right)",
    )
    parser.add_argument("--cycles", type=float, default=10.0, help="pump cycles (default 10)")
    parser.add_argument(
        "--initial-speed",
        default=None,
        metavar="U",
        help="surge speed at t = 0, m/s (default swim.yaml; 0 = from rest), or 'auto': "
        "probe the thrust from rest first and start where the drag balances it, let go "
        "after 3 cycles (core/swim/cruise.py)",
    )
    parser.add_argument(
        "--release",
        type=float,
        default=None,
        metavar="S",
        help="hold the surge at --initial-speed until this time, s, then let go (a "
        "self-propulsion test; default swim.yaml release_time_s)",
    )
    parser.add_argument(
        "--dofs",
        default=None,
        metavar="LIST",
        help="free body DOFs, e.g. 'surge' or 'surge,sway,yaw' (default swim.yaml)",
    )
    parser.add_argument(
        "--water",
        choices=("panel", "standin"),
        default=None,
        help="water model (default: hydro.yaml 'model')",
    )
    add_config_argument(parser)
    parser.add_argument("--json", action="store_true", help="print the statistics as JSON")
    parser.add_argument("--out", metavar="DIR", default=None, help="write the CSV (and plots)")
    parser.add_argument(
        "--plot", action="store_true", help="write the plots (into --out, default out/swim)"
    )


def swim_config(cfg, args: argparse.Namespace):
    """``cfg`` with the command's --bias, --initial-speed and --dofs applied (checked)."""
    from fishtail_twin.errors import InputError

    swim, pump = cfg.swim, cfg.pump
    if args.initial_speed not in (None, "auto"):
        try:
            speed = float(args.initial_speed)
        except ValueError:
            raise InputError(
                f"--initial-speed: expected a speed in m/s or 'auto', got {args.initial_speed!r}"
            ) from None
        swim = dataclasses.replace(swim, initial_speed_m_s=_number(speed, "initial-speed"))
    if args.release is not None:
        swim = dataclasses.replace(swim, release_time_s=_number(args.release, "release"))
    if args.dofs is not None:
        dofs = tuple(d.strip() for d in args.dofs.split(",") if d.strip())
        bad = [d for d in dofs if d not in _DOFS]
        if bad or len(set(dofs)) != len(dofs):
            raise InputError(
                f"--dofs: expected distinct names from {list(_DOFS)}, got {args.dofs!r}"
            )
        swim = dataclasses.replace(swim, body_dofs=dofs)
    if args.bias is not None:
        bias = _number(args.bias, "bias", signed=True)
        amp = pump.amplitude_pa
        if args.pressure is not None:
            amp = _number(args.pressure, "pressure")
        if amp + abs(bias) > pump.rated_pressure_pa:
            raise InputError(
                f"--bias {bias:g} Pa with an amplitude of {amp:g} Pa exceeds the rated "
                f"{pump.rated_pressure_pa:g} Pa (amplitude + |bias| <= pump.yaml "
                "rated_pressure_pa): lower --pressure"
            )
        pump = dataclasses.replace(pump, bias_pa=bias, amplitude_pa=amp)
    return dataclasses.replace(cfg, swim=swim, pump=pump)


def _number(value: float, what: str, signed: bool = False) -> float:
    import math

    from fishtail_twin.errors import InputError

    if not math.isfinite(value) or (not signed and value < 0):
        rule = "a finite number" if signed else "a finite number >= 0"
        raise InputError(f"--{what}: expected {rule}, got {value!r}")
    return float(value)


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.cli.simulate import progress_bar
    from fishtail_twin.config import load_config
    from fishtail_twin.core.scenario import Case, case_steps
    from fishtail_twin.core.swim.scenario import check_swim_case, run_swim_case
    from fishtail_twin.core.swim.stats import cycle_means

    cfg = swim_config(load_config(args.config), args)
    case = Case(args.pressure, args.frequency, None, args.cycles, water=args.water, mode="swim")
    run_cfg = check_swim_case(cfg, case)  # refuses bad input before anything runs
    steps = case_steps(run_cfg, case)
    if args.initial_speed == "auto":
        from fishtail_twin.core.swim.cruise import (
            AUTO_RELEASE_CYCLES,
            probe_cycles,
            run_from_cruise,
        )

        release = AUTO_RELEASE_CYCLES if args.release is None else None
        steps += int(round(probe_cycles(run_cfg) / run_cfg.pump.frequency_hz / run_cfg.chain.dt_s))
        with progress_bar(steps, "swim", args.json) as bar:
            result, _ = run_from_cruise(cfg, case, release, progress=bar.update)
    else:
        with progress_bar(steps, "swim", args.json) as bar:
            result = run_swim_case(cfg, case, progress=bar.update)
    stats = result.stats
    arrays = result.record.arrays()
    out = Path(args.out) if args.out else (Path("out/swim") if args.plot else None)
    files = write_outputs(out, arrays, result, run_cfg, args.plot) if out else []
    if args.json:
        means = cycle_means(arrays["t"], arrays["u_m_s"], run_cfg.pump.frequency_hz)
        finite = {k: _json_value(v) for k, v in stats.items()}
        print_json(
            {
                **finite,
                "cycle_mean_speeds_mps": [float(m) for m in means],
                "files": [str(f) for f in files],
            }
        )
        return 0
    _print_summary(run_cfg, case, stats)
    for f in files:
        print(f"  wrote {f}")
    return 0


def _json_value(v):
    """JSON has no NaN or infinity: such a number (e.g. the Strouhal number of a fish that
    does not move) is null."""
    import math

    return None if isinstance(v, float) and not math.isfinite(v) else v


def write_outputs(out: Path, arrays: dict, result, cfg, plot: bool) -> list[Path]:
    """The CSV time series, and with ``plot`` the speed, path and wake figures."""
    from fishtail_twin.output import wake_snapshot, write_columns_csv

    out.mkdir(parents=True, exist_ok=True)
    files = [write_columns_csv(arrays, out / "swim_timeseries.csv")]
    if plot:
        from fishtail_twin import plots_swim

        label = f"{cfg.pump.amplitude_pa / 1e3:.0f} kPa, {cfg.pump.frequency_hz:g} Hz"
        if cfg.pump.bias_pa:
            label += f", bias {cfg.pump.bias_pa / 1e3:+.0f} kPa"
        fish = result.twin.fish
        files.append(plots_swim.plot_speed(arrays, out / "swim_speed.png", label))
        files.append(plots_swim.plot_path(arrays, fish, out / "swim_path.png", label))
        snap = wake_snapshot(result.twin.state.water)
        if snap is not None:
            pose = result.twin.state.fish.q[:3]
            files.append(
                plots_swim.plot_swim_wake(arrays, pose, snap, out / "swim_wake.png", label)
            )
    return files


def _print_summary(cfg, case, s: dict) -> None:
    p = cfg.pump
    print(
        f"free swimming: {p.amplitude_pa / 1e3:.0f} kPa, {p.frequency_hz:g} Hz, bias "
        f"{p.bias_pa / 1e3:g} kPa, DOFs {', '.join(cfg.swim.body_dofs) or 'none'}, water: "
        f"{case.water or cfg.hydro.model}"
    )
    if s["initial_speed_mps"] or s["release_time_s"]:
        print(
            f"  started at {s['initial_speed_mps'] * 1e3:.1f} mm/s, surge held until "
            f"t = {s['release_time_s']:g} s"
        )
    print(
        f"  statistics over the last {s['cycles_averaged']:.0f} cycle(s) of "
        f"{case.cycles:g} ({s['cycles_dropped']:.0f} start-up cycle(s) dropped)"
    )
    steady = "steady" if s["steady"] else "NOT steady yet"
    print(
        f"  speed            {s['mean_speed_mps'] * 1e3:9.2f} mm/s = "
        f"{s['body_lengths_per_s']:.3f} body lengths/s (Re = {s['reynolds_number']:.3g}); "
        f"{100 * s['speed_change_per_cycle']:.2f} % change over the last cycle: {steady}"
    )
    est = s["cruise_speed_estimate_mps"]
    print(
        f"  thrust - drag    {100 * s['thrust_drag_imbalance']:+9.1f} % of the drag; the drag "
        f"balances the thrust at {est * 1e3:.1f} mm/s"
    )
    if abs(s["thrust_drag_imbalance"]) > 0.02:
        print(
            f"  (still accelerating: try --initial-speed {est:.3g} --release 3 to start near "
            "the cruising speed)"
        )
    print(
        f"  Strouhal number  {s['strouhal']:9.3f}   (tail-beat amplitude "
        f"{s['tail_beat_amplitude_m'] * 1e3:.1f} mm peak to peak)"
    )
    print(
        f"  yaw rate         {s['mean_yaw_rate_rad_s']:9.4f} rad/s; heading change "
        f"{s['heading_change_rad']:.4f} rad, lateral drift {s['lateral_drift_m'] * 1e3:.1f} mm"
    )
    print(
        f"  thrust / drag    {s['mean_thrust_n'] * 1e3:9.3f} / {s['mean_drag_n'] * 1e3:.3f} mN; "
        f"cost of transport {s['cost_of_transport_J_per_kg_m']:.3g} J/(kg m)"
    )
    print(
        f"  {s['steps']} steps in {s['wall_time_s']:.2f} s wall "
        f"({s['real_time_factor']:.2f}x real time)"
    )
