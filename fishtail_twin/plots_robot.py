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
    zoom_s: float = 3.0,
) -> Path:
    """One row per channel of ``names``: the whole run (left) and its last ``zoom_s``
    seconds (right), the measured samples (grey) and each curve (label,
    {channel: (t, y)}, matplotlib line style) over them."""
    n = len(names)
    fig, axes = plt.subplots(
        n, 2, figsize=(13, 1.9 * n + 0.8), squeeze=False, gridspec_kw={"width_ratios": [2.2, 1]}
    )
    for row, name in zip(axes, names, strict=True):
        t, y = measured[name]
        end = float(t[-1]) if t.size else 0.0
        for ax, lo in zip(row, (-np.inf, end - zoom_s), strict=True):
            w = t >= lo
            ax.plot(t[w], y[w], ".", ms=2.5 if lo > -np.inf else 1.5, color="0.55",
                    label=measured_label)  # fmt: skip
            for label, series, style in curves:
                if name in series:
                    tc, yc = series[name]
                    wc = tc >= lo
                    ax.plot(tc[wc], yc[wc], style, lw=1.1, label=label)
            ax.grid(alpha=0.3)
        u = unit(name)
        row[0].set_ylabel(f"{name}\n[{u}]" if u else name, fontsize=8)
    axes[-1][0].set_xlabel("time [s]")
    axes[-1][1].set_xlabel(f"time [s], the last {zoom_s:g} s")
    axes[0][0].legend(loc="upper right", fontsize=7, frameon=False, ncol=1 + len(curves))
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)
