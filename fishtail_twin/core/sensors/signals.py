"""What each sensor measures, from the twin's state (pure functions, SI, fish body frame).

**Load cell at the clamp** (:func:`load_cell`). The fore body is held by the clamp through
the cell; the tail's links move. Newton-Euler for the whole fish (the fore body at rest,
internal forces such as the chamber pressure and the springs cancel):
sum_i m_i a_ci = F_h + F_c, with F_h the water's force on the fish and F_c the clamp's. The
cell reads the force the fish puts on the clamp, -F_c::

    F_cell = F_h - sum_i m_i a_ci
    M_cell,O = M_h,O - sum_i [ r_ci x m_i a_ci + I_i alpha_i z ]

(moments about the body origin O, joint 1), moved to the cell's reference point
P = (x_P, 0, 0) by M_P = M_O - P x F. With the tail at rest it is the hydro wrench
(``/fishtail/hydro/wrench``); thrust > 0 pulls the clamp forward (+x). a_ci is the
acceleration of link i's centre c_i = R(phi_i) (x_c,i, 0) from joint i:
a_ci = a_i + alpha_i z x c_i - omega_i^2 c_i (rigid-body kinematics,
:mod:`fishtail_twin.core.kinematics`), with the link masses and inertias of
:mod:`fishtail_twin.core.chain.inertia`.

**IMU on the free fore body** (:func:`imu`). World frame: X, Y in the plane, heading psi
about +z. The body-frame acceleration of the origin is a_O = R(psi)^T (Xdd, Ydd)
(:meth:`fishtail_twin.core.swim.multibody.FreeFish.body_motion`), and at
the IMU's point P = (x_P, 0) a_P = a_O + psidd z x P - psid^2 P. The accelerometer reads
the specific force a_P - g with g = (0, 0, -g): at rest it reads +g along +z. The gyro
reads (0, 0, psid); the orientation is the heading (as an attitude filter gives it).
"""

from __future__ import annotations

import numpy as np

from fishtail_twin.core.chain.inertia import LinkInertia
from fishtail_twin.core.kinematics import LinkKinematics
from fishtail_twin.core.swim.multibody import BodyMotion

__all__ = ["load_cell", "imu", "heading_quaternion", "IMU_CHANNELS", "LOAD_CELL_CHANNELS"]

#: The load cell's channels: force x, y, z (N), torque x, y, z (N*m).
LOAD_CELL_CHANNELS = ("force_x", "force_y", "force_z", "torque_x", "torque_y", "torque_z")
#: The IMU's channels: heading (rad), angular velocity x, y, z (rad/s), specific force
#: x, y, z (m/s^2).
IMU_CHANNELS = (
    "yaw",
    "angular_velocity_x",
    "angular_velocity_y",
    "angular_velocity_z",
    "linear_acceleration_x",
    "linear_acceleration_y",
    "linear_acceleration_z",
)


def load_cell(
    inertia: LinkInertia,
    kin: LinkKinematics,
    force: np.ndarray,
    moment: np.ndarray,
    position_x_m: float = 0.0,
) -> np.ndarray:
    """The clamp's load cell: (F_x, F_y, F_z, M_x, M_y, M_z), N and N*m, about (x_P, 0, 0).

    Args:
        inertia: the links' masses, centre positions (local x) and inertias.
        kin: the tail's kinematics (joint positions, accelerations, link rates).
        force: the water's total force on the fish (3,), N.
        moment: its moment about the body origin (3,), N*m.
        position_x_m: x_P of the cell's reference point.
    """
    c, s = np.cos(kin.angle), np.sin(kin.angle)
    cx = inertia.com_x * c  # link centre from its joint, body frame
    cy = inertia.com_x * s
    w2, al = kin.omega**2, kin.alpha
    ax = kin.joint_acc[:, 0] - al * cy - w2 * cx
    ay = kin.joint_acc[:, 1] + al * cx - w2 * cy
    m = inertia.mass
    rx, ry = kin.joint_xy[:, 0] + cx, kin.joint_xy[:, 1] + cy
    f = np.array(force, dtype=float, copy=True)
    f[0] -= float(m @ ax)
    f[1] -= float(m @ ay)
    mo = np.array(moment, dtype=float, copy=True)
    mo[2] -= float(np.sum(m * (rx * ay - ry * ax)) + inertia.inertia_com @ al)
    # moved to P = (x_P, 0, 0): M_P = M_O - P x F
    mo[1] += position_x_m * f[2]
    mo[2] -= position_x_m * f[1]
    return np.concatenate([f, mo])


def imu(body: BodyMotion, position_x_m: float, gravity_m_s2: float) -> np.ndarray:
    """The IMU's channels (:data:`IMU_CHANNELS`) of the free fore body.

    Args:
        body: the fore body's pose (heading psi), body-frame velocity (yaw rate) and
            acceleration (R^T Rddot of the origin, and psidd).
        position_x_m: x_P of the IMU on the body axis.
        gravity_m_s2: g.
    """
    psi, rate, acc = float(body.pose[2]), float(body.velocity[2]), body.acceleration
    ax = float(acc[0]) - rate**2 * position_x_m
    ay = float(acc[1]) + float(acc[2]) * position_x_m
    return np.array([psi, 0.0, 0.0, rate, ax, ay, gravity_m_s2])


def heading_quaternion(psi: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of the rotation by ``psi`` about +z (world -> body)."""
    return 0.0, 0.0, float(np.sin(0.5 * psi)), float(np.cos(0.5 * psi))
