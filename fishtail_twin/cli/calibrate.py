"""``fishtail-twin calibrate``: fit the chain's springs and pressure torques to FE tables."""

from __future__ import annotations

import argparse
from pathlib import Path

from fishtail_twin.cli._common import add_config_argument, positive, print_json
from fishtail_twin.errors import InputError

COMMAND = "calibrate"
HELP = (
    "fit the chain's joint springs (tip-force table) and pressure torques (pressure table) "
    "to FE results and write a chain.yaml"
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--tip-force",
        required=True,
        metavar="TIP.csv",
        help="columns force_n, theta_1_rad..theta_N_rad (force along -y at the tail tip)",
    )
    parser.add_argument(
        "--pressure",
        required=True,
        metavar="PRESS.csv",
        help="columns pressure_pa, theta_1_rad..theta_N_rad",
    )
    parser.add_argument(
        "-o", "--output", required=True, metavar="OUT.yaml", help="chain.yaml to write"
    )
    parser.add_argument("--plot", metavar="FIG.png", help="draw bending angle vs pressure (Fig. 5)")
    parser.add_argument("--order", type=int, default=2, help="pressure-torque polynomial order (2)")
    parser.add_argument(
        "--damping-ratio",
        type=positive(float),
        metavar="ZETA",
        help="rederive the dampers for the fitted springs: stiffness-proportional, ZETA of "
        "critical in the first in-air mode (the default chain's rule, 0.05); default: keep "
        "the config's dampers",
    )
    parser.add_argument("--json", action="store_true", help="print the fit as JSON")
    add_config_argument(parser)


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.config import (
        CONFIG_FILES,
        ChainConfig,
        load_config,
        load_section,
        write_params_file,
    )
    from fishtail_twin.core.chain.calibration import calibrate, read_table
    from fishtail_twin.plots import plot_bending_angle

    if args.order < 1:
        raise InputError(f"--order: expected an integer >= 1, got {args.order}")
    out = Path(args.output)
    cfg = load_config(args.config)
    n = cfg.robot.n_links
    tip = read_table(args.tip_force, "force_n", n)
    press = read_table(args.pressure, "pressure_pa", n)
    result = calibrate(
        cfg.robot, cfg.chain, tip, press, order=args.order, damping_ratio=args.damping_ratio
    )
    _, node, _ = CONFIG_FILES["chain"]
    rated = result.chain_config.rated_pressure_pa
    damping = (
        f"Damping: {args.damping_ratio:g} of critical in the first in-air mode, "
        "stiffness-proportional on the fitted springs.\n"
        if args.damping_ratio
        else "Damping kept from the config used.\n"
    )
    header = (
        f"Calibrated by `fishtail-twin calibrate` from {tip.path} and {press.path}.\n"
        f"Largest joint-angle error over both tables: {result.max_abs_angle_error_rad:.3g} rad.\n"
        f"Rated to {rated:g} Pa, the pressure table's top (rated_pressure_pa): `simulate` "
        f"refuses a larger amplitude, and the torque is held there beyond it.\n"
        + damping
        + "dt_s, integrator and rho_infinity are kept from the config used."
    )
    try:
        out.parent.mkdir(parents=True, exist_ok=True)  # -o my_config/chain.yaml on a fresh clone
        write_params_file(result.chain_config, out, node, header=header)
    except OSError as exc:
        raise InputError(f"-o {out}: cannot write: {exc.strerror}") from None
    load_section(out, ChainConfig)  # the file must load as it is
    if args.plot:
        plot_bending_angle(cfg.robot, result, press, args.plot)
    if args.json:
        print_json(result.to_json())
    else:
        print(f"wrote {out}")
        print("stiffness (N*m/rad): " + ", ".join(f"{k:.6g}" for k in result.stiffness))
        for j, row in enumerate(result.torque_coeffs, start=1):
            terms = " + ".join(f"{c:.6g} |p|^{m}" for m, c in enumerate(row, start=1))
            print(f"tau_{j}(p) = sign(p) ({terms}) N*m")
        print(f"max |angle error|: {result.max_abs_angle_error_rad:.3g} rad")
        print(
            f"rated pressure: {rated:g} Pa (the pressure table's top; simulate with "
            f"--pressure <= {rated:g})"
        )
        if args.plot:
            print(f"wrote {args.plot}")
    return 0
