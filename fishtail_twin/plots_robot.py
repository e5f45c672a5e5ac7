"""Figures of the twin against its robot (PNG): a fit's measured / twin before / twin
after, and ``compare``'s two recordings channel by channel. One panel per channel, time
on the twin's axis (s from its start), the channel in its SI unit."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from fishtail_twin.plots import _save, plt

__all__ = ["plot_channels", "UNITS"]

#: The unit of each sensor group's channels, for axis labels.
UNITS = {
    "pressure": "Pa",
    "command": "Pa",
    "joint_states": "rad",
    "imu.yaw": "rad",
    "imu.angular_velocity": "rad/s",
    "imu.linear_acceleration": "m/s^2",
}


def unit(name: str) -> str:
    """The unit of channel ``group.channel``."""
    if name.startswith(("wrench.force", "hydro_wrench.force")):
        return "N"
    if name.startswith(("wrench.torque", "hydro_wrench.torque")):
        return "N m"
    for prefix, u in UNITS.items():
        if name.startswith(prefix):
            return u
    return ""


def plot_channels(
    path: str | Path,
    names: Sequence[str],
    measured: dict[str, tuple[np.ndarray, np.ndarray]],
    curves: Sequence[tuple[str, dict[str, tuple[np.ndarray, np.ndarray]], str]],
    title: str,
    measured_label: str = "measured",
) -> Path:
    """One panel per channel of ``names``: the measured samples (grey) and each curve
    (label, {channel: (t, y)}, matplotlib line style) over them."""
    n = len(names)
    cols = 1 if n <= 3 else 2
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(7.5 * cols, 2.1 * rows + 0.8), squeeze=False)
    for ax, name in zip(axes.flat, names, strict=False):
        t, y = measured[name]
        ax.plot(t, y, ".", ms=2, color="0.55", label=measured_label)
        for label, series, style in curves:
            if name in series:
                tc, yc = series[name]
                ax.plot(tc, yc, style, lw=1.1, label=label)
        u = unit(name)
        ax.set_ylabel(f"{name}\n[{u}]" if u else name, fontsize=8)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    axes.flat[0].legend(loc="upper right", fontsize=7, frameon=False, ncol=1 + len(curves))
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)
