"""Mass properties of the chain's links: rectangular silicone bars, the fin on the last.

The geometry assumed is in :mod:`fishtail_twin.core.chain.model`'s docstring (bar i: a
rectangular solid L_i x h x t_i with t_i the taper at its mid-length; the fin a plate
c x s x t_f of the same density lumped into link N). SI units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fishtail_twin.config import RobotConfig

__all__ = ["LinkInertia", "link_inertia", "bar_mid_thickness"]


def bar_mid_thickness(robot: RobotConfig) -> np.ndarray:
    """Tail thickness t_i (y) at the mid-length of each bar, linear taper root -> tip, m."""
    lengths = np.asarray(robot.link_length_m, dtype=float)
    s_mid = np.cumsum(lengths) - 0.5 * lengths
    frac = s_mid / lengths.sum()
    return (
        robot.tail_thickness_root_m
        + (robot.tail_thickness_tip_m - robot.tail_thickness_root_m) * frac
    )


@dataclass(frozen=True)
class LinkInertia:
    """Rigid-body properties of each link in its own frame.

    Attributes:
        mass: link mass (bar, plus the fin on the last link), (N,), kg.
        com_x: x_local of the centre of mass (negative: the tail points to -x), (N,), m.
        inertia_com: moment of inertia about +z through the centre of mass, (N,), kg*m^2.
    """

    mass: np.ndarray
    com_x: np.ndarray
    inertia_com: np.ndarray

    @property
    def inertia_joint(self) -> np.ndarray:
        """Moment of inertia about the link's own joint (parallel axes), (N,), kg*m^2."""
        return self.inertia_com + self.mass * self.com_x**2


def link_inertia(robot: RobotConfig) -> LinkInertia:
    """Mass properties of the bars (rectangular solids) with the fin lumped on the last.

    See the module docstring for the geometry assumed.
    """
    rho = robot.silicone_density_kg_m3
    lengths = np.asarray(robot.link_length_m, dtype=float)
    t = bar_mid_thickness(robot)
    m = rho * robot.tail_height_m * t * lengths
    x = -0.5 * lengths
    i_c = m * (lengths**2 + t**2) / 12.0
    c, tf = robot.fin_chord_m, robot.fin_thickness_m
    m_f = rho * c * robot.fin_span_m * tf
    x_f = -lengths[-1] - 0.5 * c
    i_f = m_f * (c**2 + tf**2) / 12.0
    m_n = m[-1] + m_f
    x_n = (m[-1] * x[-1] + m_f * x_f) / m_n
    i_n = i_c[-1] + m[-1] * (x[-1] - x_n) ** 2 + i_f + m_f * (x_f - x_n) ** 2
    m, x, i_c = m.copy(), x.copy(), i_c.copy()
    m[-1], x[-1], i_c[-1] = m_n, x_n, i_n
    return LinkInertia(mass=m, com_x=x, inertia_com=i_c)
