"""Reduction of a deformed FE tail to the chain's joint angles (one rule for both tables).

Rule: the polyline through the deformed joint positions. The midline is the material
line y = 0, z = 0 (the neutral layer at mid-height); the chain's joints sit on it at the
reference points X_j = (-(L_1 + ... + L_(j-1)), 0, 0), j = 1..N, and the tail end at
X_(N+1) = (-L, 0, 0). After deformation they are at x_j = X_j + u(X_j). Bar i is the chord
from x_i to x_(i+1); its absolute angle phi_i follows
:mod:`fishtail_twin.core.kinematics` (bar i points along -(cos phi_i, sin phi_i) from
joint i), and the joint angles are q_i = phi_i - phi_(i-1) (phi_0 = 0, the clamped root),
positive counter-clockwise about +z, so a tail bent toward -y has q > 0.

Why chords and not a least-squares fit of the whole midline: the chambers concentrate the
bending between the joints (one chamber per bar by default), and a least-squares fit with
rigid bars then trades angle between neighbouring joints (the last angle even changed
sign at 87.5 kPa), while each chord is the mean direction of its bar's material and the
polyline passes through the points where the chain has its joints. The neutral layer is
nearly inextensible, so the chords keep the bar lengths (the largest change is reported
by :func:`chord_stretch`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["joint_reference_x", "chord_angles", "joint_angles_from_points", "chord_stretch"]


def joint_reference_x(lengths) -> np.ndarray:
    """x of the joints and of the tail end in the reference state, (N + 1,), m."""
    return -np.concatenate([[0.0], np.cumsum(np.asarray(lengths, dtype=float))])


def chord_angles(joint_xy: np.ndarray) -> np.ndarray:
    """Absolute bar angles phi_i from deformed joint points (N + 1, 2), root first, rad."""
    d = np.diff(np.asarray(joint_xy, dtype=float), axis=0)
    return np.arctan2(-d[:, 1], -d[:, 0])


def joint_angles_from_points(joint_xy: np.ndarray) -> np.ndarray:
    """Joint angles q (N,), rad, of the polyline through the deformed points (N + 1, 2)."""
    return np.diff(np.concatenate([[0.0], chord_angles(joint_xy)]))


def chord_stretch(joint_xy: np.ndarray, lengths) -> np.ndarray:
    """Chord length / bar length of each bar, (N,)."""
    d = np.diff(np.asarray(joint_xy, dtype=float), axis=0)
    return np.linalg.norm(d, axis=1) / np.asarray(lengths, dtype=float)
