"""The joint-angle reduction rule (fishtail_twin/fe/reduction.py), without NGSolve."""

from __future__ import annotations

import numpy as np

from fishtail_twin.fe.reduction import (
    chord_angles,
    chord_stretch,
    joint_angles_from_points,
    joint_reference_x,
)

LENGTHS = np.array([0.03, 0.03, 0.03, 0.03])


def _joints(q: np.ndarray) -> np.ndarray:
    """Joint points of the chain with joint angles q (core.kinematics convention)."""
    phi = np.cumsum(q)
    d = -np.stack([np.cos(phi), np.sin(phi)], axis=-1)
    return np.concatenate([np.zeros((1, 2)), np.cumsum(LENGTHS[:, None] * d, axis=0)])


def test_chain_pose_is_recovered():
    q = np.array([0.1, 0.25, -0.4, 0.6])  # large angles of both signs
    np.testing.assert_allclose(joint_angles_from_points(_joints(q)), q, atol=1e-14)
    np.testing.assert_allclose(chord_stretch(_joints(q), LENGTHS), 1.0, rtol=1e-14)


def test_reference_points_and_straight_tail():
    x = joint_reference_x(LENGTHS)
    np.testing.assert_allclose(x, [0.0, -0.03, -0.06, -0.09, -0.12])
    straight = np.column_stack([x, np.zeros_like(x)])
    np.testing.assert_allclose(joint_angles_from_points(straight), 0.0, atol=1e-15)


def test_positive_angles_bend_toward_minus_y():
    x = joint_reference_x(LENGTHS)
    bent = np.column_stack([x, -2.0 * x**2])  # a curve toward -y
    assert np.all(joint_angles_from_points(bent) > 0)
    assert chord_angles(np.array([[0.0, 0.0], [-0.03, -0.003]]))[0] > 0


def test_circular_arc():
    """A circular midline of curvature c through the joint points: each chord turns by
    c L_i from the previous one, the first by c L_1 / 2 (it starts at the clamp)."""
    c = 2.0  # 1/m
    s = -joint_reference_x(LENGTHS)
    pts = np.column_stack([-np.sin(c * s) / c, -(1 - np.cos(c * s)) / c])
    q = joint_angles_from_points(pts)
    np.testing.assert_allclose(q[1:], c * 0.03, rtol=1e-12)
    np.testing.assert_allclose(q[0], c * 0.015, rtol=1e-12)
