"""The parts of a sensor's signal chain, fed one sample per twin step (uniform sampling).

* :class:`LowPass`: a first-order or second-order Butterworth low-pass at ``cutoff_hz``,
  designed by ``scipy.signal.butter`` (bilinear transform with the cutoff pre-warped, so
  the digital filter is -3 dB at ``cutoff_hz`` exactly: Oppenheim & Schafer,
  *Discrete-Time Signal Processing*, 3rd ed., sec. 7.2.2) and run in transposed direct
  form II, channel by channel. It starts in the steady state of its first input (a
  sensor switched on mid-run shows no start-up transient).
* :class:`Delay`: x(t_k - latency) by linear interpolation between the two samples that
  bracket it; before the first sample the first one is held.

Both are written out sample by sample (a few NumPy operations on the channel vector)
rather than with ``scipy.signal.lfilter``: the ROS nodes see one sample at a time, and
the offline prediction runs the same code, so both give the same bits.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

__all__ = ["LowPass", "Delay", "butterworth"]


def butterworth(order: int, cutoff_hz: float, dt_s: float) -> tuple[np.ndarray, np.ndarray]:
    """(b, a) of the digital Butterworth low-pass of ``order`` (1 or 2) at ``cutoff_hz``
    for sample interval ``dt_s``; ``cutoff_hz`` must be below the Nyquist 1 / (2 dt_s)."""
    from scipy.signal import butter

    nyquist = 0.5 / dt_s
    if not 0.0 < cutoff_hz < nyquist:
        raise ValueError(f"cutoff {cutoff_hz:g} Hz is not below the Nyquist {nyquist:g} Hz")
    b, a = butter(order, cutoff_hz, btype="low", fs=1.0 / dt_s)
    return np.asarray(b, dtype=float), np.asarray(a, dtype=float)


class LowPass:
    """Butterworth low-pass of ``order`` 1 or 2 on an ``n``-channel signal.

    Transposed direct form II, for y_k = b0 x_k + z0; z0 <- b1 x_k - a1 y_k + z1;
    z1 <- b2 x_k - a2 y_k (a0 = 1).
    """

    def __init__(self, order: int, cutoff_hz: float, dt_s: float, n: int):
        b, a = butterworth(order, cutoff_hz, dt_s)
        self.b, self.a = b, a
        self.order = order
        self.z = np.zeros((order, n))
        self._started = False

    def _start(self, x: np.ndarray) -> None:
        # Steady state for a constant input x: y = x (unit DC gain) and the state that
        # keeps it, z_i = sum_{j > i} (b_j - a_j) x (transposed direct form II).
        for i in range(self.order):
            self.z[i] = (self.b[i + 1 :] - self.a[i + 1 :]).sum() * x
        self._started = True

    def push(self, x: np.ndarray) -> np.ndarray:
        """Filter one sample (n,) and return the output (n,)."""
        if not self._started:
            self._start(x)
        b, a, z = self.b, self.a, self.z
        y = b[0] * x + z[0]
        if self.order == 1:
            z[0] = b[1] * x - a[1] * y
        else:
            z[0] = b[1] * x - a[1] * y + z[1]
            z[1] = b[2] * x - a[2] * y
        return y


class Delay:
    """x(t_k - latency_s) of a signal sampled every ``dt_s`` (linear interpolation)."""

    def __init__(self, latency_s: float, dt_s: float):
        steps = latency_s / dt_s
        self.whole = int(math.floor(steps + 1e-9))
        self.frac = max(0.0, steps - self.whole) if steps - self.whole > 1e-9 else 0.0
        self._buf: deque[np.ndarray] = deque(maxlen=self.whole + 2)

    def push(self, x: np.ndarray) -> np.ndarray:
        """Take x_k; return the delayed value at t_k (n,)."""
        buf = self._buf
        x = np.array(x, dtype=float)  # a copy: the caller may reuse its array
        if not buf:  # before the first sample: the first one held
            for _ in range(buf.maxlen or 1):
                buf.append(x)
        else:
            buf.append(x)
        # buf[-1] is x_k, buf[-1 - j] is x_{k-j}
        newer = buf[-1 - self.whole]
        if self.frac == 0.0:
            return newer
        older = buf[-2 - self.whole]
        return (1.0 - self.frac) * newer + self.frac * older
