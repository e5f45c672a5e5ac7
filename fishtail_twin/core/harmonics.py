"""Fourier harmonics of sampled signals (validation, benchmarks, the twin's summaries)."""

from __future__ import annotations

import numpy as np

__all__ = ["first_harmonic"]


def first_harmonic(
    t: np.ndarray, x: np.ndarray, omega: float, trend: bool = False, overtones: int = 0
) -> complex:
    """Least-squares fit x(t) ~ mean + Re(X e^{i omega t}); returns the complex amplitude X.

    Args:
        t: (n,) sample times, s.  x: (n,) samples.  omega: angular frequency, rad/s.
        trend: also fit a linear trend b (t - mean(t)), which absorbs a slowly decaying
            start-up transient (a starting vortex).
        overtones: also fit the 2nd ... (1 + overtones)-th harmonics, so that they do not
            leak into X when the record is not a whole number of periods.
    """
    t = np.asarray(t, dtype=float)
    cols = [np.ones_like(t)] + ([t - t.mean()] if trend else [])
    for m in range(1, 2 + overtones):
        cols += [np.cos(m * omega * t), np.sin(m * omega * t)]
    coef, *_ = np.linalg.lstsq(np.stack(cols, axis=1), np.asarray(x, dtype=float), rcond=None)
    i = 2 if trend else 1
    return complex(coef[i], -coef[i + 1])
