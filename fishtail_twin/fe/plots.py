"""Figures of the FE stage: Fig. 3, deformed mid-height sections under pressure."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fishtail_twin.fe.tables import TableResult

__all__ = ["plot_deformed_sections"]


def plot_deformed_sections(result: TableResult, path: Path, max_curves: int = 5) -> Path:
    """The paper's Fig. 3: the mid-height section z = 0 (outer boundary and chambers) at
    several pressures, in the body frame (x toward the nose, y to the left), mm."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(result.load)
    picks = sorted(set(np.linspace(0, n - 1, min(max_curves, n)).round().astype(int)))
    cmap = plt.get_cmap("viridis")
    fig, ax = plt.subplots(figsize=(7.0, 4.6), dpi=120)
    for k, i in enumerate(picks):
        color = cmap(k / max(1, len(picks) - 1))
        label = f"{result.load[i] / 1e3:.0f} kPa"
        for j, line in enumerate(result.outlines[i]):
            ax.plot(
                1e3 * line[:, 0],
                1e3 * line[:, 1],
                "-",
                color=color,
                lw=1.4 if j == 0 else 0.8,
                label=label if j == 0 else None,
            )
    ax.axvline(0.0, color="k", lw=2.5)
    ax.text(1.0, 0.0, "clamped root", rotation=90, va="center", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm, toward the nose)")
    ax.set_ylabel("y (mm, fish's left)")
    ax.set_title("Deformed tail, mid-height section (left chambers pressurized)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path)
    plt.close(fig)
    return path
