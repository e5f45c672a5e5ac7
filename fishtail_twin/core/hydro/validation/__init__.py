"""Validation cases of the panel method against analytic and published results.

Every case returns a list of records ``{"case", "params", "computed", "reference",
"rel_error", ...extra keys}`` (the ``fishtail-twin validate --json`` output). The CLI
(:mod:`fishtail_twin.cli.validate`) is a thin wrapper; the tests call these functions.

* :mod:`.bodies`: sphere and prolate spheroid (Lamb), the flat plate's added mass
  (converged lattice; DNV-RP-H103), the steady wing's lift slope (Helmbold);
* :mod:`.wings`: Theodorsen, Garrick, Wagner on a zero-thickness lattice wing (or a NACA
  00xx section against the project's 2-D reference);
* :mod:`.read2003`: the heaving and pitching NACA 0012 of Read, Hover & Triantafyllou
  (2003), reported;
* :mod:`.references`: the analytic formulas and tables, with their sources.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

from fishtail_twin.core.hydro.threads import solver_threads
from fishtail_twin.core.hydro.validation._records import ValidationRecord
from fishtail_twin.core.hydro.validation.bodies import (
    PLATE_ADDED_MASS_KG,
    plate_case,
    sphere_case,
    sphere_convergence,
    spheroid_case,
    wing_case,
)
from fishtail_twin.core.hydro.validation.read2003 import naca0012_case
from fishtail_twin.core.hydro.validation.references import (
    dnv_plate_added_mass,
    garrick_heave,
    helmbold_slope,
    lamb_lateral_coefficient,
    theodorsen_function,
    theodorsen_lift_moment,
    wagner_jones,
)
from fishtail_twin.core.hydro.validation.wings import (
    garrick_case,
    oscillating_wing,
    rigid_motion,
    theodorsen_case,
    wagner_case,
)
from fishtail_twin.errors import InputError

__all__ = [
    "ValidationRecord",
    "CASES",
    "PLATE_ADDED_MASS_KG",
    "run_case",
    "theodorsen_function",
    "theodorsen_lift_moment",
    "garrick_heave",
    "lamb_lateral_coefficient",
    "helmbold_slope",
    "wagner_jones",
    "dnv_plate_added_mass",
    "sphere_case",
    "sphere_convergence",
    "spheroid_case",
    "plate_case",
    "wing_case",
    "oscillating_wing",
    "rigid_motion",
    "theodorsen_case",
    "garrick_case",
    "wagner_case",
    "naca0012_case",
]

CASES: dict[str, Callable[..., list[ValidationRecord]]] = {
    "sphere": sphere_case,
    "spheroid": spheroid_case,
    "plate": plate_case,
    "wing": wing_case,
    "theodorsen": theodorsen_case,
    "garrick": garrick_case,
    "wagner": wagner_case,
    "naca0012": naca0012_case,
}


def run_case(name: str, threads: int = 1, **params: Any) -> list[ValidationRecord]:
    """Run validation case ``name`` with keyword parameters (unknown ones are ignored),
    on ``threads`` numba/BLAS threads (1: fastest on a shared 2-core machine)."""
    if name not in CASES:
        raise InputError(f"unknown case {name!r}; expected one of {sorted(CASES)} or 'all'")
    fn = CASES[name]
    accepted = inspect.signature(fn).parameters
    with solver_threads(threads):
        return fn(**{k: v for k, v in params.items() if k in accepted and v is not None})
