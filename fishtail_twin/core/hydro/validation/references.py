"""Analytic and tabulated references of the validation cases (SI; rho = 1 where stated).

* Theodorsen, "General theory of aerodynamic instability and the mechanism of flutter",
  NACA Report 496 (1935): C(k) = H1(2)(k) / (H1(2)(k) + i H0(2)(k)), lift and moment of a
  flat plate heaving (h, positive down) and pitching (alpha, nose up) about a pivot a
  semichords aft of mid-chord;
* Garrick, "Propulsion of a flapping and oscillating airfoil", NACA Report 567 (1936):
  pure-heave thrust C_T = pi^3 St^2 (F^2 + G^2), St = 2 f h0 / U, efficiency
  (F^2 + G^2) / F;
* Wagner's function in R. T. Jones's fit (NACA Report 681, 1940),
  Phi(s) = 1 - 0.165 e^(-0.0455 s) - 0.335 e^(-0.3 s), s = U t / b;
* Helmbold's lift slope of a straight wing, 2 pi A / (2 + sqrt(A^2 + 4)) (Helmbold,
  Jahrbuch der deutschen Luftfahrtforschung, 1942);
* Lamb, *Hydrodynamics* (6th ed., 1932), §92 (sphere) and §373 (prolate spheroid);
* DNV-RP-H103, "Modelling and analysis of marine operations" (2011), Table A-2: added
  mass of a flat rectangular plate in normal translation, m_a = rho C_A (pi / 4) a^2 b,
  a the shorter side.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import special

__all__ = [
    "theodorsen_function",
    "theodorsen_lift_moment",
    "garrick_heave",
    "lamb_lateral_coefficient",
    "helmbold_slope",
    "wagner_jones",
    "DNV_PLATE_CA",
    "dnv_plate_added_mass",
]


def theodorsen_function(k: float) -> complex:
    """C(k) = H1(2)(k) / (H1(2)(k) + i H0(2)(k)) (Theodorsen 1935)."""
    h1, h0 = special.hankel2(1, k), special.hankel2(0, k)
    return complex(h1 / (h1 + 1j * h0))


def theodorsen_lift_moment(
    k: float, h_hat: complex, a_hat: complex, a: float, u: float = 1.0, b: float = 0.5
) -> tuple[complex, complex]:
    """Complex lift and pivot moment per unit span (Theodorsen 1935), rho = 1.

    Args:
        k: reduced frequency omega b / U.
        h_hat, a_hat: complex amplitudes of heave h (m, positive down) and pitch alpha
            (rad, nose up): h(t) = Re(h_hat e^{i omega t}).
        a: pivot position aft of mid-chord in semichords.
        u, b: speed (m/s) and semichord (m).

    Returns:
        (L_hat, M_hat) with L up and M nose-up about the pivot, per unit span.
    """
    w = k * u / b
    c = theodorsen_function(k)
    hd, hdd = 1j * w * h_hat, -(w**2) * h_hat
    ad, add = 1j * w * a_hat, -(w**2) * a_hat
    q = u * a_hat + hd + b * (0.5 - a) * ad
    lift = math.pi * b**2 * (hdd + u * ad - b * a * add) + 2 * math.pi * u * b * c * q
    mom = math.pi * b**2 * (b * a * hdd - u * b * (0.5 - a) * ad - b**2 * (0.125 + a**2) * add)
    mom += 2 * math.pi * u * b**2 * (a + 0.5) * c * q
    return lift, mom


def garrick_heave(k: float, h0: float) -> tuple[float, float, float]:
    """(St, C_T, efficiency) of pure heave h0/c at reduced frequency k (Garrick 1936)."""
    c = theodorsen_function(k)
    f, g = c.real, c.imag
    st = 2 * (k / math.pi) * h0  # St = 2 f h0 / U, f = k U / (pi c)
    return st, math.pi**3 * st**2 * (f * f + g * g), (f * f + g * g) / f


def lamb_lateral_coefficient(aspect: float) -> float:
    """Lamb's lateral added-mass coefficient k2 of a prolate spheroid with a/b = aspect:
    k2 = beta0 / (2 - beta0), beta0 = 1/e^2 - (1 - e^2)/(2 e^3) ln((1 + e)/(1 - e))."""
    e = math.sqrt(1.0 - 1.0 / aspect**2)
    lg = math.log((1 + e) / (1 - e))
    beta0 = 1.0 / e**2 - (1 - e**2) / (2 * e**3) * lg
    return beta0 / (2.0 - beta0)


def helmbold_slope(aspect: float) -> float:
    """Helmbold's lift slope (per rad) of a straight wing of aspect ratio ``aspect``."""
    return 2 * math.pi * aspect / (2 + math.sqrt(aspect**2 + 4))


def wagner_jones(s: np.ndarray | float) -> np.ndarray | float:
    """Wagner's function, R. T. Jones's approximation, s = U t / b."""
    return 1 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)


#: DNV-RP-H103 Table A-2, flat rectangular plate: C_A against b/a (a the shorter side)
DNV_PLATE_CA = {1.0: 0.579, 2.0: 0.757}


def dnv_plate_added_mass(a: float, b: float, rho: float = 1000.0) -> float:
    """Normal added mass (kg) of an a x b plate from DNV-RP-H103 Table A-2, tabulated b/a
    only (no interpolation: a value between table rows is not a reference)."""
    a, b = min(a, b), max(a, b)
    ratio = round(b / a, 2)
    if ratio not in DNV_PLATE_CA:
        raise ValueError(f"b/a = {ratio} is not a row of DNV-RP-H103 Table A-2")
    return rho * DNV_PLATE_CA[ratio] * math.pi / 4 * a * a * b
