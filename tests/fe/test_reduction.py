"""The joint-angle reduction rule (fishtail_twin/fe/reduction.py), without NGSolve."""

from __future__ import annotations

import numpy as np

from fishtail_twin.fe.reduction import chord_angles, fit_joint_angles, midline_stations

LENGTHS = np.array([0.03, 0.03, 0.03, 0.03])


def _polyline(q: np.ndarray, s: np.ndarray, bar: np.ndarray) -> np.ndarray:
    """Points of the bar polyline with joint angles q (kinematics convention)."""
    phi = np.cumsum(q)
    d = -np.stack([np.cos(phi), np.sin(phi)], axis=-1)
    joints = np.concatenate([np.zeros((1, 2)), np.cumsum(LENGTHS[:, None] * d, axis=0)])
    starts = np.concatenate([[0.0], np.cumsum(LENGTHS)[:-1]])
    return joints[bar] + (s - starts[bar])[:, None] * d[bar]


def test_exact_polyline_is_recovered():
    q = np.array([0.1, 0.25, 0.4, 0.6])  # large angles: the fit is nonlinear
    s, w, bar = midline_stations(LENGTHS, 6)
    got = fit_joint_angles(LENGTHS, s, w, bar, _polyline(q, s, bar))
    np.testing.assert_allclose(got, q, atol=1e-12)


def test_positive_angles_bend_toward_minus_y():
    s, w, bar = midline_stations(LENGTHS, 4)
    straight = np.column_stack([-s, np.zeros_like(s)])
    bent = straight.copy()
    bent[:, 1] = -2.0 * s**2  # a curve toward -y
    q = fit_joint_angles(LENGTHS, s, w, bar, bent)
    assert np.all(q > 0)
    np.testing.assert_allclose(fit_joint_angles(LENGTHS, s, w, bar, straight), 0.0, atol=1e-15)


def test_circular_arc():
    """A circular midline of curvature c (measured: the last bar lies along the arc's
    tangent at its mid-length, c (L - L_4 / 2); inner joints within 15 % of c L_i, the
    first about half of it, as the root is fixed)."""
    c = 2.0  # 1/m
    s, w, bar = midline_stations(LENGTHS, 8)
    xy = np.column_stack([-np.sin(c * s) / c, -(1 - np.cos(c * s)) / c])
    q = fit_joint_angles(LENGTHS, s, w, bar, xy)
    np.testing.assert_allclose(q.sum(), c * (0.12 - 0.015), rtol=1e-3)
    np.testing.assert_allclose(q[1:], c * 0.03, rtol=0.15)
    assert 0.3 * c * 0.03 < q[0] < 0.6 * c * 0.03


def test_stations_integrate_length():
    s, w, bar = midline_stations(LENGTHS, 5)
    np.testing.assert_allclose(w.sum(), LENGTHS.sum(), rtol=1e-14)
    assert np.all(np.diff(s) > 0) and bar[-1] == 3


def test_chord_angles_sign():
    joints = np.array([[0.0, 0.0], [-0.03, -0.003]])
    assert chord_angles(joints)[0] > 0
