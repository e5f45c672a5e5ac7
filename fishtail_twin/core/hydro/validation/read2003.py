"""The heaving and pitching NACA 0012 of Read, Hover & Triantafyllou (2003), reported.

Read, Hover & Triantafyllou, "Forces on oscillating foils for propulsion and
maneuvering", J. Fluids Struct. 17 (2003) 163-183: MIT towing tank, chord 0.10 m, span
0.60 m, pivot at c/3, heave h0/c = 0.75, pitch leading heave by 90 deg. Frames as in
:mod:`.wings`.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from fishtail_twin.core.harmonics import first_harmonic
from fishtail_twin.core.hydro.validation._records import ValidationRecord, record, series
from fishtail_twin.core.hydro.validation.references import theodorsen_function
from fishtail_twin.core.hydro.validation.wings import oscillating_wing

__all__ = ["naca0012_case"]


def naca0012_case(
    strouhal: float = 0.3,
    heave_amp: float = 0.75,
    pivot: float = 1.0 / 3.0,
    alpha_max_deg: float = 15.0,
    aspect_ratio: float = 6.0,
    n_chord: int = 10,
    n_span: int = 10,
    dt_per_cycle: int = 40,
    cycles: float = 3.0,
    progress: Callable[[int], None] | None = None,
) -> list[ValidationRecord]:
    """Heave + pitch (pitch leads heave by 90 deg) NACA 0012 as in Read et al. (2003).

    Read, Hover & Triantafyllou, J. Fluids Struct. 17 (2003) 163: h0/c = 0.75, pivot c/3,
    span/chord 6 (their 0.6 m x 0.1 m foil). Heave h = h0 sin(wt) (down); pitch
    alpha = -theta0 cos(wt) feathers against the heave-induced angle, so the effective
    angle alpha + atan(hdot/U) peaks at alpha_max = atan(w h0/U) - theta0 at mid-stroke.
    Reported: C_T, efficiency, lateral-force and pitch-moment amplitudes. ``reference``
    is only the linear pure-heave Garrick C_T at the same St (an order-of-magnitude check,
    not the same motion): the experiment's point values are not transcribed here (the
    paper quotes C_T up to about 2.4 and an efficiency up to about 72 % at
    alpha_max = 15 deg over St 0.1-0.5), so the comparison is qualitative.
    """
    u, chord = 1.0, 1.0
    f_hz = strouhal * u / (2 * heave_amp * chord)
    k = 2 * math.pi * f_hz * (chord / 2) / u
    w = 2 * math.pi * f_hz
    theta0 = math.atan(w * heave_amp / u) - math.radians(alpha_max_deg)
    run = oscillating_wing(
        k, heave_amp, theta0, -math.pi / 2, pivot, aspect_ratio, n_chord, n_span,
        dt_per_cycle, cycles, 0.12, progress,
    )  # fmt: skip
    sel = run["last"]
    ct = float(np.mean(run["cx"][sel]))
    cp = float(np.mean(run["power"][sel]))
    t = run["t"][sel]
    cy_hat = first_harmonic(t, run["cl"][sel], run["omega"])
    cm_hat = first_harmonic(t, run["cm_mid"][sel], run["omega"])
    c = theodorsen_function(k)
    ct_lin = math.pi**3 * strouhal**2 * (c.real**2 + c.imag**2)
    params = {
        "strouhal": strouhal,
        "heave_amp": heave_amp,
        "pivot": pivot,
        "alpha_max_deg": alpha_max_deg,
        "theta0_deg": math.degrees(theta0),
        "k": k,
        "aspect_ratio": aspect_ratio,
        "panels": run["panels"],
        "dt_per_cycle": dt_per_cycle,
    }
    return [
        record(
            "naca0012",
            params,
            ct,
            ct_lin,
            quantity="mean C_T vs linear pure-heave Garrick at the same St",
            efficiency=ct / cp if cp else None,
            lateral_force_amplitude=abs(cy_hat),
            pitch_moment_amplitude=abs(cm_hat),
            read2003_note=(
                "Read, Hover & Triantafyllou 2003: C_T up to about 2.4 and efficiency up to "
                "about 72 % (alpha_max = 15 deg) over St 0.1-0.5; inviscid panel methods "
                "over-predict thrust at large alpha_max"
            ),
            _series=series(
                t_over_period=(t - t[0]) * run["omega"] / (2 * math.pi),
                lateral_force_coefficient=run["cl"][sel],
                pitch_moment_coefficient=run["cm_mid"][sel],
                thrust_coefficient=run["cx"][sel],
            ),
        )
    ]
