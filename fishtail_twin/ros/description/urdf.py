"""The URDF of the tail, made from the config by one function: :func:`tail_urdf`.

The tree (frames and signs of :mod:`fishtail_twin.core.kinematics`)::

    fish_body --joint_1--> link_1 --joint_2--> ... --joint_N--> link_N --fin_joint--> fin

* ``fish_body``: the body frame (origin at joint 1, +x to the nose, +z up). It carries
  the fore body's shape as visual geometry and no inertia: the URDF describes the chain
  the joint states drive; the fore body's mass properties are in ``robot.yaml``
  (``fore_body_mass_kg``, ...), used by free swimming.
* ``link_i``: bar i, its frame at joint i, the bar along -x (``x_local`` in [-L_i, 0]).
  Mass, centre of mass and inertia are the chain's
  (:func:`fishtail_twin.core.chain.inertia.link_inertia`: a rectangular silicone bar
  L_i x t_i x h, the fin lumped into link N); I_zz about the centre of mass is the
  chain's own number, I_xx and I_yy are those of the same boxes (parallel axes along x
  for link N).
* ``joint_i``: revolute about +z, named exactly as the ``JointState`` names; its origin is
  joint i, at (-L_{i-1}, 0, 0) in link i-1's frame. ``<dynamics damping>`` is
  ``chain.yaml`` ``damping_nms_per_rad``. ``<limit>``: effort = |tau_i(p_rated)|, the
  pressure torque at the chain's rated pressure (N*m); velocity = effort / d_i, the rate
  at which the joint's damper alone takes that torque (rad/s; nominal: URDF requires one,
  the twin has no rate limit); lower/upper = -/+ pi, the angle beyond which the twin stops
  a run as diverged (:mod:`fishtail_twin.core.twin`): the joints are springs without
  stops, so no narrower range is physical (at 300 kPa the default tail swings joint 4
  by about +-0.07 rad). The spring stiffness k_i, for which URDF has no element, is a
  comment beside each joint.
* ``fin``: a frame at the fin's root (joint N's end of bar N), fixed to link N, carrying
  the fin plate (chord x thickness x span) as visual geometry; its mass is link N's.

Visuals are boxes (the bars, the fin, the fore body's bounding box), translucent, so
that a viewer's own drawing of the panels stays visible through them.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from fishtail_twin.config import ChainConfig, RobotConfig, TwinConfig
from fishtail_twin.core.chain.inertia import bar_mid_thickness, link_inertia

__all__ = [
    "ROBOT_NAME",
    "BODY_LINK",
    "FIN_LINK",
    "FIN_JOINT",
    "link_name",
    "joint_name",
    "tail_urdf",
    "tail_inertias",
    "write_urdf",
]

ROBOT_NAME = "fishtail"
#: The root link: the fish body frame of every message (``convert.BODY_FRAME``).
BODY_LINK = "fish_body"
FIN_LINK = "fin"
FIN_JOINT = "fin_joint"
_ALPHA = 0.35  # visuals' opacity


def link_name(i: int) -> str:
    """Link ``i`` (0-based): ``link_1`` .. ``link_N`` (the Foxglove frames' names too)."""
    return f"link_{i + 1}"


def joint_name(i: int) -> str:
    """Joint ``i`` (0-based): ``joint_1`` .. ``joint_N``, the ``JointState`` names."""
    return f"joint_{i + 1}"


def tail_inertias(robot: RobotConfig) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass (N,) kg, centre-of-mass x (N,) m and the diagonal inertia about the centre of
    mass (N, 3) [I_xx, I_yy, I_zz] kg*m^2 of the links, in their own frames.

    Mass, centre and I_zz are :func:`link_inertia`'s (the chain's); I_xx and I_yy are those
    of the same boxes, the fin plate added to link N with parallel axes along x.
    """
    li = link_inertia(robot)
    lengths = np.asarray(robot.link_length_m, dtype=float)
    t = bar_mid_thickness(robot)
    h = robot.tail_height_m
    m_bar = robot.silicone_density_kg_m3 * h * t * lengths
    ixx = m_bar * (h**2 + t**2) / 12.0
    iyy = m_bar * (lengths**2 + h**2) / 12.0
    c, s, tf = robot.fin_chord_m, robot.fin_span_m, robot.fin_thickness_m
    m_fin = robot.silicone_density_kg_m3 * c * s * tf
    x_bar, x_fin, x_n = -0.5 * lengths[-1], -lengths[-1] - 0.5 * c, li.com_x[-1]
    ixx[-1] += m_fin * (s**2 + tf**2) / 12.0
    iyy[-1] += (
        m_bar[-1] * (x_bar - x_n) ** 2 + m_fin * (c**2 + s**2) / 12.0 + m_fin * (x_fin - x_n) ** 2
    )
    return li.mass, li.com_x, np.column_stack([ixx, iyy, li.inertia_com])


def _num(x: float) -> str:
    return repr(float(x))


def _xyz(*v: float) -> str:
    return " ".join(_num(x) for x in v)


def _box_visual(
    parent: ET.Element, name: str, center: tuple[float, float, float], size: tuple, rgb: str
) -> None:
    vis = ET.SubElement(parent, "visual", name=name)
    ET.SubElement(vis, "origin", xyz=_xyz(*center), rpy="0 0 0")
    geom = ET.SubElement(vis, "geometry")
    ET.SubElement(geom, "box", size=_xyz(*size))
    ET.SubElement(vis, "material", name=f"{name}_material").append(
        ET.Element("color", rgba=f"{rgb} {_ALPHA}")
    )


def _rated_torque(chain: ChainConfig) -> np.ndarray:
    """|tau_i(p_rated)| per joint, N*m (``ChainConfig``'s polynomial, odd in p)."""
    p = float(chain.rated_pressure_pa)
    powers = p ** np.arange(1, chain.torque_poly_order + 1)
    return np.abs(np.asarray(chain.torque_coeffs) @ powers)


def tail_urdf(cfg: TwinConfig) -> str:
    """The tail's URDF (XML text) from ``cfg``'s robot and chain sections.

    See the module docstring for the tree, the inertias and the limits.
    """
    robot, chain = cfg.robot, cfg.chain
    n = robot.n_links
    lengths = np.asarray(robot.link_length_m, dtype=float)
    mass, com_x, inertia = tail_inertias(robot)
    t = bar_mid_thickness(robot)
    effort = _rated_torque(chain)
    damping = np.asarray(chain.damping_nms_per_rad, dtype=float)
    velocity = np.divide(effort, damping, out=np.full(n, np.inf), where=damping > 0)
    root = ET.Element("robot", name=ROBOT_NAME)
    root.append(
        ET.Comment(
            " generated by fishtail_twin (fishtail-twin urdf) from the params files: "
            "robot.yaml, chain.yaml; SI units "
        )
    )
    body = ET.SubElement(root, "link", name=BODY_LINK)
    length, width, height = (
        robot.fore_body_length_m,
        robot.fore_body_width_m,
        robot.fore_body_height_m,
    )
    _box_visual(body, "fore_body", (length / 2, 0.0, 0.0), (length, width, height), "0.8 0.8 0.8")
    parent = BODY_LINK
    for i in range(n):
        link = ET.SubElement(root, "link", name=link_name(i))
        inertial = ET.SubElement(link, "inertial")
        ET.SubElement(inertial, "origin", xyz=_xyz(com_x[i], 0.0, 0.0), rpy="0 0 0")
        ET.SubElement(inertial, "mass", value=_num(mass[i]))
        ixx, iyy, izz = inertia[i]
        ET.SubElement(
            inertial,
            "inertia",
            ixx=_num(ixx),
            ixy="0",
            ixz="0",
            iyy=_num(iyy),
            iyz="0",
            izz=_num(izz),
        )
        _box_visual(
            link,
            f"bar_{i + 1}",
            (-lengths[i] / 2, 0.0, 0.0),
            (lengths[i], t[i], robot.tail_height_m),
            "0.3 0.5 0.9",
        )
        root.append(
            ET.Comment(
                f" {joint_name(i)}: torsional spring k = {chain.stiffness_nm_per_rad[i]!r} N*m/rad "
            )
        )
        joint = ET.SubElement(root, "joint", name=joint_name(i), type="revolute")
        ET.SubElement(joint, "parent", link=parent)
        ET.SubElement(joint, "child", link=link_name(i))
        x0 = -lengths[i - 1] if i > 0 else 0.0
        ET.SubElement(joint, "origin", xyz=_xyz(x0, 0.0, 0.0), rpy="0 0 0")
        ET.SubElement(joint, "axis", xyz="0 0 1")
        ET.SubElement(
            joint,
            "limit",
            lower=_num(-math.pi),
            upper=_num(math.pi),
            effort=_num(effort[i]),
            velocity=_num(velocity[i]),
        )
        ET.SubElement(joint, "dynamics", damping=_num(chain.damping_nms_per_rad[i]), friction="0")
        parent = link_name(i)
    fin = ET.SubElement(root, "link", name=FIN_LINK)
    c = robot.fin_chord_m
    _box_visual(
        fin,
        "fin_plate",
        (-c / 2, 0.0, 0.0),
        (c, robot.fin_thickness_m, robot.fin_span_m),
        "0.9 0.5 0.2",
    )
    joint = ET.SubElement(root, "joint", name=FIN_JOINT, type="fixed")
    ET.SubElement(joint, "parent", link=link_name(n - 1))
    ET.SubElement(joint, "child", link=FIN_LINK)
    ET.SubElement(joint, "origin", xyz=_xyz(-lengths[-1], 0.0, 0.0), rpy="0 0 0")
    ET.indent(root, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_urdf(cfg: TwinConfig, path: str | os.PathLike) -> Path:
    """Write :func:`tail_urdf` to ``path`` (directories made); returns the path."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(tail_urdf(cfg))
    return out
