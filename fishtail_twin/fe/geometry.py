"""Parametric geometry and mesh of the elastic tail (netgen's OCC kernel).

Frame: the fish body frame of :mod:`fishtail_twin.core.kinematics` (SI units): the tail
root is clamped to the fore body at x = 0 and the tail points to -x, x in [-L, 0] with
L = sum of the bars; y to the fish's left, z up; the tail spans z in [-h/2, h/2] and
y in [-t(x)/2, t(x)/2], t(x) the linear taper from ``tail_thickness_root_m`` (x = 0) to
``tail_thickness_tip_m`` (x = -L).

Layout (``RobotConfig.tail_structure``): the neutral layer is the plane y = 0, an internal
face of the mesh (``neutral``) carrying a stiff membrane (:mod:`fishtail_twin.fe.model`).
Each half (y > 0 ``left``, y < 0 ``right``) holds ``chambers_per_side`` chambers, chamber
i spanning x in x_i +- l_c / 2 with x_i = -(i + 1/2) L / n, y from the inner wall
(``chamber_inner_wall_m``) to the skin (``chamber_outer_wall_m`` inside the tapered side),
z inside the caps (``chamber_cap_m``). A feed channel (``channel_width_m`` x
``channel_height_m``, at mid-height, against the inner wall) joins the chambers of one side
from the first chamber's centre to the last one's, so each side is one closed cavity (its
inlet through the clamped root is not modelled). Boundary names: ``root`` (clamped),
``tip`` (end face x = -L, where the tip force acts), ``chamber_left`` / ``chamber_right``
(cavity walls), ``neutral``, ``outer``; materials ``silicone`` and, with the fin, ``fin``.

The rigid caudal fin (on bar N in the chain) carries no load in the static tables, so it
changes nothing there and is left out; for the modes it is an equivalent rigid block
(:func:`tail_shape` ``with_fin``): chord ``fin_chord_m`` behind the tip, the tip section,
a density that gives the fin's mass (:func:`fin_block_density`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fishtail_twin.config import RobotConfig
from fishtail_twin.errors import ConfigError

__all__ = [
    "TailDims",
    "tail_dims",
    "tail_shape",
    "mesh_tail",
    "fin_block_density",
    "section_outlines",
]


@dataclass(frozen=True)
class TailDims:
    """Derived dimensions of the tail, m.

    Attributes:
        length: L.
        height: h (z).
        t_root, t_tip: thickness (y) at x = 0 and x = -L.
        chamber_x: centre x_i of each chamber (one side), (n,).
        chamber_length: l_c (x).
        y_inner: inner face of every chamber (y > 0 side).
        z_cap: chambers span z in [-h/2 + z_cap, h/2 - z_cap].
        outer_wall: skin thickness outside the chambers.
        channel: (y_min, y_max, z_half) of the feed channel (y > 0 side).
        joints_x: x of the chain's joints (root first) and of the tail end, (N + 1,).
    """

    length: float
    height: float
    t_root: float
    t_tip: float
    chamber_x: np.ndarray
    chamber_length: float
    y_inner: float
    z_cap: float
    outer_wall: float
    channel: tuple[float, float, float]
    joints_x: np.ndarray

    def half_thickness(self, x):
        """t(x)/2 at x in [-L, 0] (linear taper), m."""
        frac = -np.asarray(x, dtype=float) / self.length
        return 0.5 * (self.t_root + (self.t_tip - self.t_root) * frac)

    def chamber_y_outer(self, x):
        """Outer face of the chambers at x: t(x)/2 - outer wall, m."""
        return self.half_thickness(x) - self.outer_wall


def _bad(key: str, message: str) -> ConfigError:
    return ConfigError(message, key=f"tail_structure.{key}")


def tail_dims(robot: RobotConfig) -> TailDims:
    """Dimensions of ``robot``'s tail, checked for a buildable geometry.

    Raises:
        ConfigError: a chamber that does not fit (naming the ``tail_structure`` key).
    """
    s = robot.tail_structure
    length = robot.tail_length_m
    n = s.chambers_per_side
    pitch = length / n
    if s.chamber_length_m >= pitch:
        raise _bad(
            "chamber_length_m",
            f"expected chambers shorter than the pitch L/n = {pitch:.4g} m, "
            f"got {s.chamber_length_m:g} m",
        )
    x = -(np.arange(n) + 0.5) * pitch
    dims = TailDims(
        length=length,
        height=robot.tail_height_m,
        t_root=robot.tail_thickness_root_m,
        t_tip=robot.tail_thickness_tip_m,
        chamber_x=x,
        chamber_length=s.chamber_length_m,
        y_inner=s.chamber_inner_wall_m,
        z_cap=s.chamber_cap_m,
        outer_wall=s.chamber_outer_wall_m,
        channel=(
            s.chamber_inner_wall_m,
            s.chamber_inner_wall_m + s.channel_width_m,
            0.5 * s.channel_height_m,
        ),
        joints_x=-np.concatenate([[0.0], np.cumsum(robot.link_length_m)]),
    )
    depth = dims.chamber_y_outer(x[-1] - 0.5 * s.chamber_length_m) - dims.y_inner
    if depth <= 0.0:
        raise _bad(
            "chamber_outer_wall_m",
            "the last chamber has no depth: inner wall + outer wall exceed the half "
            f"thickness there ({dims.half_thickness(x[-1]):.4g} m)",
        )
    if s.channel_width_m >= depth:
        raise _bad(
            "channel_width_m",
            f"expected a channel narrower than the last chamber's depth {depth:.4g} m, "
            f"got {s.channel_width_m:g} m",
        )
    if 2 * s.chamber_cap_m >= robot.tail_height_m:
        raise _bad("chamber_cap_m", "expected caps thinner than half the tail height")
    if s.channel_height_m >= robot.tail_height_m - 2 * s.chamber_cap_m:
        raise _bad("channel_height_m", "expected a channel lower than the chambers")
    return dims


def _prism(points, z0: float, height: float):
    """A solid: the polygon ``points`` (x, y), counter-clockwise, extruded over z0..z0+h."""
    from netgen.occ import Axes, WorkPlane, X, Z

    wp = WorkPlane(Axes((0.0, 0.0, z0), n=Z, h=X))
    wp.MoveTo(*points[0])
    for p in points[1:]:
        wp.LineTo(*p)
    wp.Close()
    return wp.Face().Extrude(height)


def _mirror(points):
    """Reflect (x, y) -> (x, -y), keeping the polygon counter-clockwise."""
    return [(x, -y) for x, y in points][::-1]


def _chamber_polygon(d: TailDims, xc: float) -> list[tuple[float, float]]:
    """The y > 0 chamber centred at ``xc`` in the x-y plane, counter-clockwise, m."""
    xa, xb = xc - d.chamber_length / 2, xc + d.chamber_length / 2
    return [
        (xa, d.y_inner),
        (xb, d.y_inner),
        (xb, float(d.chamber_y_outer(xb))),
        (xa, float(d.chamber_y_outer(xa))),
    ]


def _half(d: TailDims, side: int):
    """One half of the tail (side +1: y > 0, -1: y < 0) with its cavity cut out."""
    from netgen.occ import Fuse

    h, length = d.height, d.length
    outline = [(0.0, 0.0), (-length, 0.0), (-length, d.t_tip / 2), (0.0, d.t_root / 2)]
    outline = outline[::-1]  # counter-clockwise for y > 0
    cavities = []
    zc, hc = -h / 2 + d.z_cap, h - 2 * d.z_cap
    for xc in d.chamber_x:
        pts = _chamber_polygon(d, xc)
        cavities.append(_prism(pts if side > 0 else _mirror(pts), zc, hc))
    y0, y1, zh = d.channel
    xa, xb = float(d.chamber_x[-1]), float(d.chamber_x[0])
    pts = [(xa, y0), (xb, y0), (xb, y1), (xa, y1)]
    cavities.append(_prism(pts if side > 0 else _mirror(pts), -zh, 2 * zh))
    cavity = Fuse(cavities)
    name = "chamber_left" if side > 0 else "chamber_right"
    for f in cavity.faces:
        f.name = name
    solid = _prism(outline if side > 0 else _mirror(outline), -h / 2, h) - cavity
    return solid


def fin_block_density(robot: RobotConfig) -> float:
    """Density of the equivalent fin block so that it has the fin's mass, kg/m^3.

    The fin plate (chord c, span s, thickness t_f, silicone density) becomes a block of
    the tip section t_tip x h and chord c: its in-plane inertia about its centre,
    m (c^2 + t_tip^2) / 12, differs from the plate's m (c^2 + t_f^2) / 12 by under 5 %
    for the default robot, and it is the same rigid body for the chain.
    """
    m_fin = robot.silicone_density_kg_m3 * robot.fin_chord_m * robot.fin_span_m
    m_fin *= robot.fin_thickness_m
    volume = robot.fin_chord_m * robot.tail_thickness_tip_m * robot.tail_height_m
    return m_fin / volume


def tail_shape(robot: RobotConfig, with_fin: bool = False):
    """The OCC shape of the tail (two glued halves, optionally the fin block)."""
    from netgen.occ import Box, Glue, X

    d = tail_dims(robot)
    parts = []
    for side in (1, -1):
        half = _half(d, side)
        half.faces.Max(X).name = "root"
        half.faces.Min(X).name = "tip"
        half.mat("silicone")
        parts.append(half)
    for half in parts:
        for f in half.faces:
            if f.name is None:
                f.name = "outer"
    # the plane y = 0 is shared by both halves: name it on both before gluing
    for half, pick in ((parts[0], "Min"), (parts[1], "Max")):
        from netgen.occ import Y

        getattr(half.faces, pick)(Y).name = "neutral"
    if with_fin:
        c, tt, h = robot.fin_chord_m, d.t_tip, d.height
        fin = Box((-d.length - c, -tt / 2, -h / 2), (-d.length, tt / 2, h / 2))
        for f in fin.faces:
            f.name = "outer"
        fin.mat("fin")
        parts.append(fin)
    return Glue(parts)


def mesh_tail(robot: RobotConfig, mesh_size_m: float, grading: float = 0.8, with_fin: bool = False):
    """Tetrahedral mesh of the tail (an ``ngsolve.Mesh``): netgen with ``maxh`` =
    ``mesh_size_m`` and its ``grading`` (0..1: how fast elements grow away from the thin
    walls, which set the smallest elements).

    Raises:
        ConfigError: the geometry does not fit (see :func:`tail_dims`).
        InputError: netgen cannot mesh it at this size.
    """
    import ngsolve
    from netgen.occ import OCCGeometry

    from fishtail_twin.errors import InputError

    shape = tail_shape(robot, with_fin=with_fin)
    try:
        ngmesh = OCCGeometry(shape).GenerateMesh(maxh=mesh_size_m, grading=grading)
    except Exception as exc:  # netgen raises its own NgException
        raise InputError(
            f"netgen could not mesh the tail at mesh size {mesh_size_m:g} m: {exc}"
        ) from None
    return ngsolve.Mesh(ngmesh)


def section_outlines(robot: RobotConfig, points_per_m: float = 4000.0) -> list[np.ndarray]:
    """Reference outlines of the mid-height section z = 0, each (M, 3), m: the outer
    boundary, then each chamber of both sides (the channel, which joins them at this
    height, is not drawn)."""
    d = tail_dims(robot)

    def polyline(pts) -> np.ndarray:
        pts = [*pts, pts[0]]
        out = []
        for a, b in zip(pts[:-1], pts[1:], strict=True):
            a, b = np.asarray(a, float), np.asarray(b, float)
            k = max(2, int(np.linalg.norm(b - a) * points_per_m))
            out.append(a + np.linspace(0.0, 1.0, k, endpoint=False)[:, None] * (b - a))
        out.append(np.asarray(pts[-1], float)[None, :])
        xy = np.concatenate(out)
        return np.column_stack([xy, np.zeros(len(xy))])

    length = d.length
    lines = [
        polyline(
            [
                (0.0, d.t_root / 2),
                (-length, d.t_tip / 2),
                (-length, -d.t_tip / 2),
                (0.0, -d.t_root / 2),
            ]
        )
    ]
    for side in (1, -1):
        for xc in d.chamber_x:
            lines.append(polyline([(x, side * y) for x, y in _chamber_polygon(d, xc)]))
    return lines
