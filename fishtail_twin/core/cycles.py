"""Whole pump cycles of a run: the window that cycle statistics average over."""

from __future__ import annotations

import math

__all__ = ["whole_cycles"]


def whole_cycles(t_end: float, frequency_hz: float, skip_cycles: int) -> tuple[float, float, int]:
    """The window of whole cycles after ``skip_cycles`` start-up cycles, up to ``t_end``.

    Returns:
        ``(t0, t1, n)``: t0 = skip_cycles / f, t1 = t0 + n / f, with n the number of whole
        cycles between t0 and ``t_end`` (a 1e-9 cycle tolerance for rounding), s; n < 1
        when the run is too short.
    """
    period = 1.0 / frequency_hz
    t0 = skip_cycles * period
    n = int(math.floor(t_end / period + 1e-9)) - skip_cycles
    return t0, t0 + n * period, n
