"""Write the example FE tables (tip_force.csv, pressure.csv) from a known chain.

These are not FE results: they are the large-deflection statics of a bar-spring chain with
the default robot geometry (msgs_config/robot.yaml) and the KNOWN parameters below, so that
`fishtail-twin calibrate` can be tried and must give these parameters back:

    .venv/bin/python examples/fe_tables/make_tables.py
    .venv/bin/fishtail-twin calibrate --tip-force examples/fe_tables/tip_force.csv \
        --pressure examples/fe_tables/pressure.csv -o /tmp/chain.yaml --plot /tmp/fig5.png
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from fishtail_twin.config import load_config
from fishtail_twin.core.chain import Chain

STIFFNESS = (1.0, 0.6, 0.35, 0.15)  # N*m/rad
# tau_j(p) = c_j1 p + c_j2 p^2 (p >= 0; odd in p), N*m/Pa and N*m/Pa^2
TORQUE = ((4.0e-7, 4.0e-13), (3.0e-7, 2.0e-13), (2.0e-7, 2.0e-13), (1.0e-7, 1.5e-13))
FORCES = np.linspace(0.0, 2.0, 11)  # N, along -y at the end of the last bar
PRESSURES = np.linspace(0.0, 3.0e5, 11)  # Pa


def main() -> None:
    cfg = load_config()
    chain_cfg = dataclasses.replace(
        cfg.chain,
        stiffness_nm_per_rad=STIFFNESS,
        torque_poly_order=2,
        torque_poly_coeffs=tuple(c for row in TORQUE for c in row),
    )
    chain = Chain(cfg.robot, chain_cfg)
    here = Path(__file__).resolve().parent
    cols = ",".join(f"theta_{i}_rad" for i in range(1, chain.n + 1))
    note = (
        "# Synthetic table from examples/fe_tables/make_tables.py: large-deflection statics of\n"
        f"# a known chain, stiffness {list(STIFFNESS)} N*m/rad, torque coeffs {TORQUE}.\n"
    )
    rows = [(f, chain.statics(0.0, tip_force=[0.0, -f])) for f in FORCES]
    _write(
        here / "tip_force.csv",
        note + "# force_n > 0 acts along -y (body frame) at the tail tip.\n",
        "force_n," + cols,
        rows,
    )
    rows = [(p, chain.statics(p)) for p in PRESSURES]
    _write(here / "pressure.csv", note, "pressure_pa," + cols, rows)


def _write(path: Path, note: str, header: str, rows) -> None:
    lines = [header] + [f"{load:.10g}," + ",".join(f"{v:.12g}" for v in q) for load, q in rows]
    path.write_text(note + "\n".join(lines) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
