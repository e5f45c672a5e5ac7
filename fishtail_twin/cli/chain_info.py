"""``fishtail-twin chain-info``: natural frequencies and tip amplitude of the configured chain."""

from __future__ import annotations

import argparse
import math

from fishtail_twin.cli._common import add_config_argument, print_json
from fishtail_twin.errors import InputError

COMMAND = "chain-info"
HELP = (
    "natural frequencies of the chain in air and (provisional strip theory) in water, and its "
    "fin-tip amplitude under a sinusoidal pressure; --derive also prints the beam-theory defaults"
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--pressure", type=float, default=3.0e5, help="pressure amplitude, Pa (3e5)"
    )
    parser.add_argument("--frequency", type=float, default=1.0, help="pump frequency, Hz (1.0)")
    parser.add_argument(
        "--derive", action="store_true", help="also derive the default chain parameters"
    )
    parser.add_argument(
        "--panel",
        action="store_true",
        help="also the in-water frequencies with the panel method's added mass at rest",
    )
    parser.add_argument("--json", action="store_true", help="print as JSON")
    add_config_argument(parser)


def run(args: argparse.Namespace) -> int:
    from fishtail_twin.config import load_config
    from fishtail_twin.core.chain.defaults import default_chain_config, report

    if not (math.isfinite(args.pressure) and args.pressure >= 0):
        raise InputError(f"--pressure: expected a finite value >= 0 Pa, got {args.pressure}")
    if not (math.isfinite(args.frequency) and args.frequency > 0):
        raise InputError(f"--frequency: expected a finite value > 0 Hz, got {args.frequency}")
    cfg = load_config(args.config)
    out = report(cfg.robot, cfg.chain, args.pressure, args.frequency)
    if args.panel:
        from fishtail_twin.core.chain import Chain
        from fishtail_twin.core.hydro.fish import FishHydro

        chain = Chain(cfg.robot, cfg.chain)
        loads = FishHydro(cfg.robot, cfg.hydro).step(chain.kinematics(chain.initial_state()))
        out["natural_frequencies_water_panel_hz"] = chain.natural_frequencies(
            loads.added_mass
        ).tolist()
    if args.derive:
        derived, effectiveness = default_chain_config(cfg.robot, cfg.chain)
        out["derived_defaults"] = {
            "stiffness_nm_per_rad": list(derived.stiffness_nm_per_rad),
            "damping_nms_per_rad": list(derived.damping_nms_per_rad),
            "torque_poly_coeffs": list(derived.torque_poly_coeffs),
            "chamber_effectiveness": effectiveness,
        }
    if args.json:
        print_json(out)
        return 0

    def hz(values):
        return ", ".join(f"{v:.3g}" for v in values) + " Hz"

    print(f"natural frequencies in air:   {hz(out['natural_frequencies_air_hz'])}")
    print(f"natural frequencies in water: {hz(out['natural_frequencies_water_hz'])} (strip theory)")
    if args.panel:
        print(f"  with the panel method:      {hz(out['natural_frequencies_water_panel_hz'])}")
    print(
        f"fin-tip amplitude at {args.pressure / 1e3:g} kPa, {args.frequency:g} Hz: "
        f"strip-theory water {100 * out['tip_amplitude_water_harmonic_m']:.3g} cm (linear), "
        f"{100 * out['tip_amplitude_water_simulated_m']:.3g} cm (time domain); "
        f"air {100 * out['tip_amplitude_air_harmonic_m']:.3g} cm"
    )
    if args.derive:
        d = out["derived_defaults"]
        for key in ("stiffness_nm_per_rad", "damping_nms_per_rad", "torque_poly_coeffs"):
            print(f"derived {key}: " + ", ".join(f"{v:.4g}" for v in d[key]))
        print(f"derived chamber effectiveness e: {d['chamber_effectiveness']:.4g}")
    return 0
