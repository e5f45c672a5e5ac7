"""Fourier harmonics of sampled signals (validation, benchmarks, the twin's summaries)."""

from __future__ import annotations

import numpy as np

__all__ = ["first_harmonic"]


def first_harmonic(t: np.ndarray, x: np.ndarray, omega: float) -> complex:
    """Least-squares fit x(t) ~ mean + Re(X e^{i omega t}); returns the complex amplitude X.

    Args:
        t: (n,) sample times, s.  x: (n,) samples.  omega: angular frequency, rad/s.
    """
    t = np.asarray(t, dtype=float)
    a = np.stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t)], axis=1)
    coef, *_ = np.linalg.lstsq(a, np.asarray(x, dtype=float), rcond=None)
    return complex(coef[1], -coef[2])
