"""Planar link kinematics shared by the chain (producer) and the hydrodynamics (consumer).

Frame and sign conventions (used by every module of the twin):

* Fish body frame: origin at joint 1 (fore body / tail junction), +x toward the nose (the
  swimming and thrust direction), +y to the fish's left, +z up. SI units.
* Joint i has a relative angle q_i (rad), positive counter-clockwise about +z.
  The absolute angle of link i is phi_i = q_1 + ... + q_i.
* Link i's local frame has its origin at joint i and is the body frame rotated by phi_i
  about +z. In it, bar i spans x_local in [-L_i, 0] (the tail points to -x at rest), so
  joint i+1 sits at x_local = -L_i. The caudal fin is rigid on the last link and spans
  x_local in [-L_N - c_fin, -L_N]; the *tip* is the fin's trailing edge at
  x_local = -L_N - c_fin.
* Positive q therefore swings the tail toward -y.

The rigid-body velocity of a point P of link i is v_P = v_i + omega_i * z_hat x (r_P - r_i).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LinkKinematics"]


@dataclass(frozen=True)
class LinkKinematics:
    """Poses, velocities and accelerations of the N links in the fish body frame.

    Attributes:
        t: time, s.
        q, qd, qdd: joint angles (rad), rates (rad/s) and accelerations (rad/s^2), (N,).
        joint_xy: position of joint i (origin of link i), (N, 2), m.
        joint_vel: its velocity, (N, 2), m/s.
        joint_acc: its acceleration, (N, 2), m/s^2.
        angle: absolute angle phi_i of link i, (N,), rad.
        omega: absolute angular velocity of link i about +z, (N,), rad/s.
        alpha: absolute angular acceleration of link i about +z, (N,), rad/s^2.
        tip_xy: fin trailing-edge point, (2,), m.
        tip_vel: its velocity, (2,), m/s.
    """

    t: float
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    joint_xy: np.ndarray
    joint_vel: np.ndarray
    joint_acc: np.ndarray
    angle: np.ndarray
    omega: np.ndarray
    alpha: np.ndarray
    tip_xy: np.ndarray
    tip_vel: np.ndarray

    @property
    def n(self) -> int:
        """Number of links."""
        return int(self.q.shape[0])

    def to_world(self, link: int, local_xy: np.ndarray) -> np.ndarray:
        """Map points (M, 2) given in link ``link``'s local frame to the body frame."""
        c, s = np.cos(self.angle[link]), np.sin(self.angle[link])
        rot = np.array([[c, -s], [s, c]])
        return self.joint_xy[link] + np.asarray(local_xy) @ rot.T
