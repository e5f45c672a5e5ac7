"""Viscous drag on the swimming fish, which potential flow lacks (d'Alembert).

Body frame (:mod:`fishtail_twin.core.kinematics`: +x to the nose, +y left, origin at joint
1), SI. The fish moves through still water with surge u, sway v (m/s) and yaw rate r
(rad/s), nu = (u, v, r). The drag acts on the rigid-body DOFs (it is computed for the
straight fish; the tail's own beating is resisted by the panel method's pressure and wake,
not here):

* **Skin friction with a form factor** (surge):
  F_x = -1/2 rho S_wet (1 + k) C_F(Re) |u| u, Re = |u| L / nu_water,
  C_F = 1.328 / sqrt(Re) (laminar flat plate, Blasius) or 0.075 / (log10 Re - 2)^2
  (ITTC 1957 line), evaluated at max(Re, Re_min). S_wet, L from
  :func:`fishtail_twin.core.swim.body.body_geometry`; 1 + k and Re_min from ``swim.yaml``.
* **Cross-flow drag** (sway and yaw; Allen & Perkins, NACA Report 1048, 1951): a section
  at x moves sideways through the water at v + r x, so
  f_y(x) = -1/2 rho C_D h(x) |v + r x| (v + r x) per unit length, h the lateral profile
  (height), F_y = int f_y dx, N_z = int x f_y dx (about the body origin).

:meth:`Drag.force` returns the force and its Jacobian d(F_x, F_y, N_z)/d(u, v, r), which
the implicit integrator uses (the drag is evaluated at the end of the step, not lagged).
"""

from __future__ import annotations

import math

import numpy as np

from fishtail_twin.config import RobotConfig, SwimConfig
from fishtail_twin.core.swim.body import BodyGeometry, body_geometry

__all__ = ["Drag", "friction_coefficient"]


def friction_coefficient(reynolds: float, law: str, min_reynolds: float) -> tuple[float, float]:
    """Flat-plate skin-friction coefficient C_F and dC_F/dRe at ``reynolds``.

    Args:
        reynolds: Re = U L / nu.
        law: ``"blasius"`` (1.328 / sqrt(Re), laminar) or ``"ittc57"``
            (0.075 / (log10 Re - 2)^2).
        min_reynolds: below this Re the coefficient is held (derivative 0).
    """
    held = reynolds < min_reynolds
    re = max(reynolds, min_reynolds)
    if law == "blasius":
        cf = 1.328 / math.sqrt(re)
        dcf = -0.5 * cf / re
    elif law == "ittc57":
        lg = math.log10(re) - 2.0
        if lg <= 0.0:
            raise ValueError(f"ITTC 1957 line needs Re > 100, got Re = {re:g}")
        cf = 0.075 / (lg * lg)
        dcf = -2.0 * cf / lg / (re * math.log(10.0))
    else:
        raise ValueError(f"unknown friction law {law!r}")
    return cf, 0.0 if held else dcf


class Drag:
    """Skin friction and cross-flow drag of the straight fish (module docstring).

    Args:
        robot: geometry and water properties.
        swim: drag coefficients (``swim.yaml``).
        geometry: the fish's integral properties (computed from ``robot`` if None).
    """

    def __init__(
        self, robot: RobotConfig, swim: SwimConfig, geometry: BodyGeometry | None = None
    ) -> None:
        self.geometry = geometry or body_geometry(robot)
        self.rho = robot.water_density_kg_m3
        self.nu = robot.water_kinematic_viscosity_m2_s
        self.law = swim.friction_law
        self.min_reynolds = swim.friction_min_reynolds
        self.form_factor = swim.form_factor
        self.cross_flow_cd = swim.cross_flow_drag_coefficient
        self._x = self.geometry.lateral_x_m
        self._w = self.geometry.lateral_weight_m2

    def surge(self, u: float) -> tuple[float, float]:
        """(F_x, dF_x/du): skin friction with the form factor, N and N*s/m."""
        g = self.geometry
        length = g.length_m
        re = abs(u) * length / self.nu
        cf, dcf = friction_coefficient(re, self.law, self.min_reynolds)
        q = 0.5 * self.rho * g.wetted_area_m2 * self.form_factor
        force = -q * cf * abs(u) * u
        # d/du [cf(Re) |u| u] = cf 2|u| + |u| u dcf/dRe * sign(u) L/nu
        deriv = -q * (2.0 * cf * abs(u) + dcf * abs(u) * abs(u) * length / self.nu)
        return force, deriv

    def force(self, nu_body: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Drag (F_x, F_y, N_z) at body velocity (u, v, r), and its (3, 3) Jacobian.

        Args:
            nu_body: (3,) surge m/s, sway m/s, yaw rate rad/s (body frame).

        Returns:
            force (3,): N, N, N*m about the body origin; jac (3, 3): d force / d nu.
        """
        u, v, r = (float(c) for c in nu_body)
        f = np.zeros(3)
        jac = np.zeros((3, 3))
        f[0], jac[0, 0] = self.surge(u)
        x, w = self._x, self._w
        vn = v + r * x
        c = 0.5 * self.rho * self.cross_flow_cd
        fy = -c * w * np.abs(vn) * vn  # per station, N
        dfy = -2.0 * c * w * np.abs(vn)  # d fy / d vn
        f[1] = float(fy.sum())
        f[2] = float((x * fy).sum())
        jac[1, 1] = float(dfy.sum())
        jac[1, 2] = float((dfy * x).sum())
        jac[2, 1] = jac[1, 2]
        jac[2, 2] = float((dfy * x * x).sum())
        return f, jac

    def speed_for(self, thrust_n: float, upper_m_s: float = 100.0) -> float:
        """The surge speed u >= 0 at which the drag equals ``thrust_n`` (N), by bisection
        (the drag grows monotonically with u); 0 for a thrust <= 0."""
        if not thrust_n > 0:
            return 0.0
        lo, hi = 0.0, upper_m_s
        if -self.surge(hi)[0] < thrust_n:
            return math.inf
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if -self.surge(mid)[0] < thrust_n:
                lo = mid
            else:
                hi = mid
            if hi - lo <= 1e-12 * hi:
                break
        return 0.5 * (lo + hi)

    def power(self, nu_body: np.ndarray) -> float:
        """Rate of work against the drag, -F . nu >= 0, W."""
        f, _ = self.force(nu_body)
        return -float(f @ np.asarray(nu_body, dtype=float))
