"""Numerics of fitting the twin to a recording (no rclpy): noise, residuals, statistics.

* :func:`noise_std`: the white-noise level of a sampled signal from its third
  differences. For white noise e_k of variance s^2, d_k = e_{k+3} - 3 e_{k+2} + 3 e_{k+1}
  - e_k has variance (1 + 9 + 9 + 1) s^2 = 20 s^2, while a smooth signal's third
  difference is (omega dt)^3 times its amplitude (2e-3 at 1 Hz and 50 Hz sampling), so
  s = 1.4826 MAD(d) / sqrt(20) (MAD: median absolute deviation; 1.4826 makes it the
  standard deviation of a Gaussian; robust to the odd outlier).
* :class:`Channel` and :func:`residuals`: measured minus predicted, interpolated onto the
  measurement times, divided by the channel's noise level (weighted least squares:
  Seber & Wild, *Nonlinear Regression*, Wiley 1989, sec. 2.2).
* :func:`statistics`: from the weighted Jacobian J at the solution, the covariance
  s^2 (J^T J)^-1 with s^2 = chi^2 / (m - p), the reduced chi-square, which is 1 when the
  noise levels are right and the model fits (Seber & Wild, sec. 2.1.2, eq. 2.21; the
  scaling scipy's ``curve_fit`` applies with ``absolute_sigma=False``), plus the part a
  noisy input adds (:func:`input_noise_covariance`), the standard errors and the
  correlation matrix.
* :func:`unidentifiable`: the parameters the data cannot determine: a Jacobian column
  that is zero (the parameter changes no output) or a set of columns that is (nearly)
  linearly dependent (the smallest singular value of the column-normalised Jacobian
  below ``rcond`` times the largest: the right singular vector names them).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = [
    "noise_std",
    "Channel",
    "residuals",
    "rms",
    "FitStatistics",
    "statistics",
    "unidentifiable",
]


def noise_std(y: np.ndarray) -> float:
    """White-noise standard deviation of the uniformly sampled ``y`` (see the module
    docstring); 0 for fewer than 8 samples."""
    y = np.asarray(y, dtype=float)
    y = y[np.isfinite(y)]
    if y.size < 8:
        return 0.0
    d = y[3:] - 3.0 * y[2:-1] + 3.0 * y[1:-2] - y[:-3]
    mad = float(np.median(np.abs(d - np.median(d))))
    return 1.4826 * mad / np.sqrt(20.0)


@dataclass(frozen=True)
class Channel:
    """One measured channel: its samples and its noise level.

    Attributes:
        name: ``group.channel`` (or the group alone for a one-channel group).
        t: sample times on the twin's axis, s.
        y: measured values (SI).
        sigma: the noise standard deviation each residual is divided by.
        group, index: where the prediction holds it (sensor group, column).
    """

    name: str
    t: np.ndarray
    y: np.ndarray
    sigma: float
    group: str
    index: int


def _predicted(ch: Channel, t_pred: np.ndarray, y_pred: np.ndarray) -> np.ndarray:
    return np.interp(ch.t, t_pred, y_pred[:, ch.index])


def residuals(
    channels: Sequence[Channel], prediction: dict[str, tuple[np.ndarray, np.ndarray]]
) -> np.ndarray:
    """(measured - predicted) / sigma of every channel, concatenated."""
    parts = []
    for ch in channels:
        t_pred, y_pred = prediction[ch.group]
        parts.append((ch.y - _predicted(ch, t_pred, y_pred)) / ch.sigma)
    return np.concatenate(parts) if parts else np.zeros(0)


def rms(
    channels: Sequence[Channel], prediction: dict[str, tuple[np.ndarray, np.ndarray]]
) -> dict[str, float]:
    """RMS of measured - predicted per channel, in the channel's unit."""
    out = {}
    for ch in channels:
        t_pred, y_pred = prediction[ch.group]
        out[ch.name] = float(np.sqrt(np.mean((ch.y - _predicted(ch, t_pred, y_pred)) ** 2)))
    return out


@dataclass(frozen=True)
class FitStatistics:
    """The fit's uncertainty: standard errors (p,), correlation and covariance (p, p),
    the covariance's parts (white residuals; the input's noise, or None), the reduced
    chi-square and the degrees of freedom."""

    std_error: np.ndarray
    correlation: np.ndarray
    covariance: np.ndarray
    covariance_white: np.ndarray
    covariance_input: np.ndarray | None
    chi2_reduced: float
    dof: int


def _normal_inverse(jac: np.ndarray) -> np.ndarray:
    """(J^T J)^-1 through the SVD (the pseudo-inverse of a rank-deficient J, which
    :func:`unidentifiable` reports first)."""
    _, s, vt = np.linalg.svd(jac, full_matrices=False)
    inv = np.zeros_like(s)
    keep = s > s[0] * 1e-12 if s.size else s.astype(bool)
    inv[keep] = 1.0 / s[keep] ** 2
    return (vt.T * inv) @ vt


def input_noise_covariance(jac: np.ndarray, shifts: Sequence[np.ndarray]) -> np.ndarray:
    """The parameters' covariance from their input's noise, by simulation.

    A twin driven by a measured input is driven by its noise too (errors in variables:
    Seber & Wild, ch. 10). ``shifts`` are the changes dr_k of the weighted residuals when
    the twin is driven by the input plus another draw of its noise; each moves the
    least-squares solution by dtheta_k = -(J^T J)^-1 J^T dr_k (to first order), and the
    noise already in the input moves it alike, so cov = mean_k dtheta_k dtheta_k^T."""
    if not shifts:
        return np.zeros((jac.shape[1], jac.shape[1]))
    moves = np.array([-_normal_inverse(jac) @ (jac.T @ dr) for dr in shifts])
    return moves.T @ moves / len(shifts)


def statistics(
    jac: np.ndarray, res: np.ndarray, input_cov: np.ndarray | None = None
) -> FitStatistics:
    """The fit's statistics from the weighted Jacobian ``jac`` (m, p) (derivatives of the
    weighted residuals by the parameters, in their own units) and the residuals ``res``:
    the classical s^2 (J^T J)^-1, plus ``input_cov`` (:func:`input_noise_covariance`)
    when the input is noisy."""
    m, p = jac.shape
    dof = max(m - p, 1)
    chi2 = float(res @ res) / dof
    white = _normal_inverse(jac) * chi2
    cov = white if input_cov is None else white + input_cov
    se = np.sqrt(np.maximum(np.diag(cov), 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(se, se)
    corr[~np.isfinite(corr)] = 0.0
    np.fill_diagonal(corr, 1.0)
    return FitStatistics(se, corr, cov, white, input_cov, chi2, dof)


def unidentifiable(
    jac: np.ndarray, names: Sequence[str], rcond: float = 1e-6
) -> tuple[list[str], str] | None:
    """The parameters the Jacobian ``jac`` (m, p) cannot tell apart, and why; None if it
    has full rank.

    A zero column (exactly, or below 1e-12 of the largest) names one parameter that
    changes nothing; otherwise the smallest singular value of the column-normalised
    Jacobian below ``rcond`` times the largest names the parameters of its singular
    vector (components above a third of its largest)."""
    norms = np.linalg.norm(jac, axis=0)
    top = float(norms.max()) if norms.size else 0.0
    dead = [n for n, c in zip(names, norms, strict=True) if not c > 1e-12 * top]
    if dead:
        return dead, "changes none of the recorded outputs (its Jacobian column is zero)"
    if len(names) < 2:
        return None
    _, s, vt = np.linalg.svd(jac / norms, full_matrices=False)
    if s[-1] >= rcond * s[0]:
        return None
    v = np.abs(vt[-1])
    which = [n for n, c in zip(names, v, strict=True) if c >= v.max() / 3.0]
    return which, (
        f"their effects on the outputs are linearly dependent (singular Jacobian: "
        f"condition number {s[0] / max(s[-1], 1e-300):.2g})"
    )
