"""The swimming fish as a rigid body: displaced volume, wetted and lateral areas, and the
fore body's mass properties for neutral buoyancy.

Everything is computed from the **geometry definition** (the analytic section profiles of
:mod:`fishtail_twin.core.hydro.fish_geometry`), not from the panel mesh: the default mesh
has 6 rings on the fore body, and its inscribed polyhedron holds about 10 % less volume
than the shape it approximates. Frame: the fish body frame (origin at joint 1, +x to the
nose, +y left, +z up), straight pose (all q = 0); SI units.

Sections are ellipses of width w(x) (along y) and height h(x) (along z):

* fore body, x in [0, L_f]: w, h from ``_fore_body_profile`` (elliptic nose, sin^2 taper
  to the tail root);
* elastic tail, x in [-L_t, 0]: height ``tail_height_m``, width tapering linearly from
  ``tail_thickness_root_m`` to ``tail_thickness_tip_m``;
* the fin's root fairing, d = -L_t - x in [0, L_c]: w = t_tip (1 - xi)^2 (1 + 2 xi),
  xi = d / L_c, h = the fin's planform height;
* the caudal fin, d in [L_c, c]: a plate of thickness ``fin_thickness_m`` and the planform
  height (``_fin_height``), linear from ``tail_height_m`` to ``fin_span_m``.

Integrals (an ellipse of semi-axes a = w/2, b = h/2 has area pi a b and
int y^2 dA = pi a^3 b / 4): volume V = int pi w h / 4 dx; lateral projected area
A_lat = int h dx (the fin counted with its planform); the fore body's centroid and its
moment of inertia about +z through the centroid at uniform density,
I = rho int [A (x - x_c)^2 + pi a^3 b / 4] dx. They are evaluated by Gauss-Legendre
quadrature on each piece (exact to ~1e-10 here). The wetted area is the area of a fine
structured loft of the same sections (quads between rings; second order, 0.01 % at the
default resolution) plus both sides of the fin's planform.

Neutral buoyancy (:func:`neutral_fore_body`): the fish's total mass equals the mass of
the water it displaces, rho_w V. The tail's links keep the chain's mass model
(:func:`fishtail_twin.core.chain.link_inertia`: silicone bars and the fin plate), so the
fore body gets the rest, m_0 = rho_w V - m_tail, spread uniformly over its volume (centre
of mass at its centroid, inertia as above). In the horizontal plane the fish swims in,
buoyancy and weight do not act; the mass only sets the inertia.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fishtail_twin.config import RobotConfig
from fishtail_twin.core.chain import link_inertia
from fishtail_twin.core.hydro.fish_geometry import _fin_height, _fore_body_profile

__all__ = [
    "BodyGeometry",
    "ForeBody",
    "body_geometry",
    "elliptic_slices",
    "neutral_fore_body",
    "hoerner_form_factor",
    "loft_area",
]

_GAUSS_POINTS = 48
_LOFT_AXIAL = 600  # stations per piece of the wetted-area loft
_LOFT_AROUND = 256


@dataclass(frozen=True)
class BodyGeometry:
    """Integral properties of the straight fish (see the module docstring), SI.

    Attributes:
        length_m: overall length, nose to the fin's trailing edge (L_f + L_t + c).
        volume_m3: displaced volume of the whole fish (closed body + fin plate).
        closed_volume_m3: the closed body's part (without the fin's plate).
        fore_volume_m3: volume of the fore body alone (x >= 0).
        wetted_area_m2: wetted surface area (closed body + both sides of the fin).
        lateral_area_m2: area projected on the x-z plane (A_lat = int h dx).
        equivalent_diameter_m: sqrt(w_max h_max) of the fore body's largest section.
        fore_centroid_x_m: x of the fore body's centroid.
        fore_inertia_per_density_m5: int [A (x - x_c)^2 + pi a^3 b / 4] dx over the fore
            body (its z inertia about the centroid at unit density), m^5.
        lateral_x_m, lateral_weight_m2: quadrature stations x_s (m) and weights h(x_s) dx_s
            (m^2) of the lateral profile, nose to tail: int f(x) h(x) dx ~ sum_s f(x_s) w_s.
    """

    length_m: float
    volume_m3: float
    closed_volume_m3: float
    fore_volume_m3: float
    wetted_area_m2: float
    lateral_area_m2: float
    equivalent_diameter_m: float
    fore_centroid_x_m: float
    fore_inertia_per_density_m5: float
    lateral_x_m: np.ndarray
    lateral_weight_m2: np.ndarray


@dataclass(frozen=True)
class ForeBody:
    """Mass properties of the rigid fore body (the ``robot.yaml`` ``fore_body_*`` keys).

    Attributes:
        mass_kg: its mass.
        com_x_m: x of its centre of mass in the body frame (on the axis, y = 0).
        inertia_kg_m2: moment of inertia about +z through its centre of mass.
    """

    mass_kg: float
    com_x_m: float
    inertia_kg_m2: float


def _pieces(robot: RobotConfig):
    """(x0, x1, width(x), height(x), kind) of the pieces, nose to tail."""
    lf = robot.fore_body_length_m
    lt = robot.tail_length_m
    lc = robot.fin_root_fairing_length_m
    c = robot.fin_chord_m

    def fore_w(x):
        return _fore_body_profile(x / lf, robot.fore_body_width_m, robot.tail_thickness_root_m)

    def fore_h(x):
        return _fore_body_profile(x / lf, robot.fore_body_height_m, robot.tail_height_m)

    taper = robot.tail_thickness_tip_m - robot.tail_thickness_root_m

    def tail_w(x):
        return robot.tail_thickness_root_m + taper * (-x) / lt

    def tail_h(x):
        return np.full_like(x, robot.tail_height_m)

    def fair_w(x):
        xi = (-lt - x) / lc
        return robot.tail_thickness_tip_m * (1 - xi) ** 2 * (1 + 2 * xi)

    def fin_h(x):
        return np.array([_fin_height(robot, float(d)) for d in np.atleast_1d(-lt - x)])

    def fin_w(x):
        return np.full_like(x, robot.fin_thickness_m)

    return [
        (0.0, lf, fore_w, fore_h, "fore"),
        (-lt, 0.0, tail_w, tail_h, "tail"),
        (-lt - lc, -lt, fair_w, fin_h, "fairing"),
        (-lt - c, -lt - lc, fin_w, fin_h, "fin"),
    ]


def _gauss(x0: float, x1: float, n: int = _GAUSS_POINTS) -> tuple[np.ndarray, np.ndarray]:
    t, w = np.polynomial.legendre.leggauss(n)
    half = 0.5 * (x1 - x0)
    return x0 + half * (t + 1.0), half * w


def elliptic_slices(
    x: np.ndarray, width: np.ndarray, height: np.ndarray, weights: np.ndarray
) -> tuple[float, float, float]:
    """Volume (m^3), centroid x (m) and z inertia about the centroid per unit density (m^5)
    of a stack of elliptic slices w x h at stations x with quadrature weights (module
    docstring: I = int [A (x - x_c)^2 + pi a^3 b / 4] dx, a = w/2, b = h/2)."""
    a, b = 0.5 * width, 0.5 * height
    area = np.pi * a * b
    volume = float(area @ weights)
    xc = float((area * x) @ weights) / volume
    inertia = float((area * (x - xc) ** 2 + np.pi * a**3 * b / 4.0) @ weights)
    return volume, xc, inertia


def loft_area(x: np.ndarray, width: np.ndarray, height: np.ndarray, n_around: int) -> float:
    """Area of the loft of elliptic rings (w_s, h_s) at stations x_s, m^2.

    Quads between neighbouring rings of ``n_around`` points, each of area
    |d1 x d2| / 2 from its diagonals (exact for planar quads); the end rings are left
    open (a zero-size ring closes the surface). Second-order accurate in the spacing.
    """
    theta = 2.0 * np.pi * np.arange(n_around + 1) / n_around
    y = 0.5 * width[:, None] * np.cos(theta)[None, :]
    z = 0.5 * height[:, None] * np.sin(theta)[None, :]
    p = np.stack([np.broadcast_to(x[:, None], y.shape), y, z], axis=-1)
    d1 = p[1:, 1:] - p[:-1, :-1]
    d2 = p[1:, :-1] - p[:-1, 1:]
    return float(0.5 * np.linalg.norm(np.cross(d1, d2), axis=-1).sum())


def body_geometry(robot: RobotConfig) -> BodyGeometry:
    """Integral properties of the straight fish from its geometry (module docstring)."""
    volume = lateral = plate = 0.0
    xs, ws = [], []
    area = 0.0
    for x0, x1, width, height, kind in _pieces(robot):
        x, w = _gauss(x0, x1)
        wid, hgt = width(x), height(x)
        section = (np.pi / 4.0) * wid * hgt if kind != "fin" else wid * hgt
        volume += float(section @ w)
        lateral += float(hgt @ w)
        xs.append(x[::-1])  # nose first
        ws.append((hgt * w)[::-1])
        if kind == "fore":
            fore_volume, xc, inertia = elliptic_slices(x, wid, hgt, w)
        if kind == "fin":  # both sides of the sheet
            area += 2.0 * float(hgt @ w)
            plate = float(section @ w)
        else:
            # cosine-spaced stations resolve the elliptic nose and the closing fairing
            s = 0.5 * (1.0 - np.cos(np.pi * np.arange(_LOFT_AXIAL + 1) / _LOFT_AXIAL))
            xl = x0 + (x1 - x0) * s
            area += loft_area(xl, width(xl), height(xl), _LOFT_AROUND)
    xi = np.linspace(0.0, 1.0, 2001)
    w_max = float(np.max(_fore_body_profile(xi, robot.fore_body_width_m, 0.0)))
    h_max = float(np.max(_fore_body_profile(xi, robot.fore_body_height_m, 0.0)))
    return BodyGeometry(
        length_m=robot.fore_body_length_m + robot.tail_length_m + robot.fin_chord_m,
        volume_m3=volume,
        closed_volume_m3=volume - plate,
        fore_volume_m3=fore_volume,
        wetted_area_m2=area,
        lateral_area_m2=lateral,
        equivalent_diameter_m=math.sqrt(w_max * h_max),
        fore_centroid_x_m=xc,
        fore_inertia_per_density_m5=inertia,
        lateral_x_m=np.concatenate(xs),
        lateral_weight_m2=np.concatenate(ws),
    )


def neutral_fore_body(robot: RobotConfig, geometry: BodyGeometry | None = None) -> ForeBody:
    """The fore body that makes the whole fish neutrally buoyant (module docstring).

    Raises:
        ValueError: if the tail alone outweighs the displaced water (no positive mass is
            left for the fore body).
    """
    g = geometry or body_geometry(robot)
    m_tail = float(link_inertia(robot).mass.sum())
    m0 = robot.water_density_kg_m3 * g.volume_m3 - m_tail
    if not m0 > 0:
        raise ValueError(
            f"the tail ({m_tail:.4g} kg) outweighs the displaced water "
            f"({robot.water_density_kg_m3 * g.volume_m3:.4g} kg): no neutral fore body"
        )
    density = m0 / g.fore_volume_m3
    return ForeBody(m0, g.fore_centroid_x_m, density * g.fore_inertia_per_density_m5)


def hoerner_form_factor(diameter_over_length: float) -> float:
    """1 + k = 1 + 1.5 (d/l)^(3/2) + 7 (d/l)^3: the pressure (form) drag of a streamlined
    body as a factor on its skin friction (Hoerner, *Fluid-Dynamic Drag*, 1965, ch. 6,
    streamline bodies)."""
    r = float(diameter_over_length)
    return 1.0 + 1.5 * r**1.5 + 7.0 * r**3
