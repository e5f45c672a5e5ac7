"""Matplotlib figures of the twin (PNG). Lines are labelled where they end, not in a legend.

Only called from the CLI; importing this module selects the non-interactive Agg backend.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

if TYPE_CHECKING:
    from fishtail_twin.core.sweep import ParabolaFit

__all__ = [
    "plot_forces_vs_time",
    "plot_mean_thrust_vs_pressure",
    "plot_wake",
    "wake_figure",
    "plot_frequency_sweep",
    "plot_tail_motion",
    "plot_sweep_parameter",
    "plot_bending_angle",
    "write_paper_figures",
]


def _label_end(ax, x, y, text, color):
    ax.annotate(
        text,
        (x[-1], y[-1]),
        xytext=(4, 0),
        textcoords="offset points",
        color=color,
        va="center",
        fontsize=8,
    )


def _save(fig, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)
    return path


def plot_forces_vs_time(
    runs: Sequence[tuple[float, dict[str, np.ndarray]]], path: str | Path, title: str = ""
) -> Path:
    """Fig. 8: thrust and side force against time, one line per pump pressure.

    Args:
        runs: (pressure_pa, record arrays with 't', 'thrust_n', 'side_force_n') pairs.
    """
    fig, (ax_t, ax_s) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    cmap = plt.get_cmap("viridis")
    for i, (p, a) in enumerate(sorted(runs, key=lambda r: r[0])):
        c = cmap(0.15 + 0.7 * i / max(len(runs) - 1, 1))
        ax_t.plot(a["t"], a["thrust_n"] * 1e3, color=c, lw=1.2, label=f"{p / 1e3:.0f} kPa")
        ax_s.plot(a["t"], a["side_force_n"] * 1e3, color=c, lw=1.2)
    ax_t.legend(
        title="pump pressure",
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        frameon=False,
        fontsize=8,
    )
    ax_t.set_ylabel("thrust $F_x$ [mN]")
    ax_s.set_ylabel("side force $F_y$ [mN]")
    ax_s.set_xlabel("time [s]")
    for ax in (ax_t, ax_s):
        ax.axhline(0, color="0.6", lw=0.6)
        ax.grid(alpha=0.3)
    ax_t.set_title(title or "Fig. 8 - hydrodynamic forces on the fish vs time")
    return _save(fig, path)


def plot_mean_thrust_vs_pressure(
    pressures_pa: Sequence[float],
    mean_thrust_n: Sequence[float],
    fit_a: float,
    r2: float,
    path: str | Path,
) -> Path:
    """Fig. 9: mean thrust against pump pressure with the parabolic fit T = a p^2."""
    p = np.asarray(pressures_pa, float)
    t = np.asarray(mean_thrust_n, float)
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.plot(p / 1e3, t * 1e3, "o", color="C0", label="twin")
    pp = np.linspace(0, max(p.max(), 1.0), 100)
    ax.plot(pp / 1e3, fit_a * pp**2 * 1e3, "-", color="C1")
    ax.annotate(
        f"fit $T = a p^2$\n$a$ = {fit_a:.3g} N/Pa$^2$, $R^2$ = {r2:.4f}",
        (pp[70] / 1e3, fit_a * pp[70] ** 2 * 1e3),
        xytext=(-150, 20),
        textcoords="offset points",
        color="C1",
        fontsize=9,
    )
    ax.set_xlabel("pump pressure amplitude [kPa]")
    ax.set_ylabel("mean thrust [mN]")
    ax.set_title("Fig. 9 - mean thrust vs pressure")
    ax.grid(alpha=0.3)
    return _save(fig, path)


def wake_figure(cases: Sequence[tuple[str, np.ndarray, np.ndarray, np.ndarray | None]]):
    """Fig. 10 as a matplotlib Figure: the tail and its wake from above and from the side.

    One row per case (pressure), two columns (top view x-y, side view x-z), all on the same
    axes limits so that the cases compare at a glance, zoomed on the fin and the wake
    (from behind the oldest wake row to about a third of the tail ahead of the trailing
    edge; body frame, nose at +x). Every panel shares one symmetric colour scale of the wake
    doublet strength mu (m^2/s, Katz & Plotkin's sign convention), shown by one colour bar.

    Args:
        cases: (label, body panel corners (P, 4, 3), wake panel corners (W, 4, 3), wake
            strengths (W,) or None) per row, m (drawn in mm).
    """
    from matplotlib.colors import Normalize

    n = len(cases)
    mm = 1e3  # drawn in mm: short tick labels
    bodies = [mm * np.asarray(b, dtype=float).reshape(-1, 4, 3) for _, b, _, _ in cases]
    wakes = [mm * np.asarray(w, dtype=float).reshape(-1, 4, 3) for _, _, w, _ in cases]
    strengths = [np.abs(np.asarray(m)) for _, _, w, m in cases if m is not None and len(w)]
    lim = max((float(m.max()) for m in strengths if m.size), default=0.0) or 1.0
    norm = Normalize(-lim, lim)
    x_te = min(float(b[..., 0].min()) for b in bodies)  # the trailing edge, rearmost body point
    x_back = min([x_te] + [float(w[..., 0].min()) for w in wakes if len(w)])
    x_front = x_te + max(2.0 * (x_te - x_back), 0.35 * abs(x_te), 20.0)
    pad = 0.05 * (x_front - x_back)
    window = (x_back - pad, x_front)
    shown = [b[np.any(b[..., 0] <= x_front, axis=1)] for b in bodies]
    half = []
    for j in (1, 2):  # one y (top view) and one z (side view) range for every row
        pts = [b[..., j].ravel() for b in shown] + [w.mean(axis=1)[:, j] for w in wakes if len(w)]
        half.append(1.1 * max(float(np.max(np.abs(np.concatenate(pts)))), 1.0))
    fig, axes = plt.subplots(
        n, 2, figsize=(8.0, 0.8 + 2.4 * n), squeeze=False, sharex=True, layout="constrained"
    )
    mappable = None
    for row, (label, _, _, mu) in enumerate(cases):
        for col, (j, name) in enumerate(((1, "y"), (2, "z"))):
            ax = axes[row][col]
            for quad in shown[row]:
                ax.fill(quad[:, 0], quad[:, j], facecolor="0.88", edgecolor="0.55", lw=0.3)
            wake = wakes[row]
            if len(wake):
                c = wake.mean(axis=1)
                values = mu if mu is not None else np.zeros(len(wake))
                mappable = ax.scatter(
                    c[:, 0], c[:, j], c=values, cmap="coolwarm", norm=norm, s=10, linewidths=0
                )
            ax.set_xlim(*window)
            ax.set_ylim(-half[col], half[col])
            ax.set_aspect("equal", adjustable="box")
            ax.grid(alpha=0.2)
            ax.set_ylabel(f"{name} [mm]")
            if row == 0:
                ax.set_title("from above (x-y)" if name == "y" else "from the side (x-z)")
            if row == n - 1:
                ax.set_xlabel("x [mm] (body frame, nose at +x)")
        axes[row][0].annotate(
            label, (0.03, 0.95), xycoords="axes fraction", fontweight="bold", va="top"
        )
    if mappable is not None:
        bar = fig.colorbar(mappable, ax=axes, location="right", shrink=0.85)
        bar.set_label("wake doublet strength $\\mu$ [m$^2$/s]")
    fig.suptitle("Fig. 10 - the wake behind the fin (one dot per wake panel)")
    return fig


def plot_wake(
    cases: Sequence[tuple[str, np.ndarray, np.ndarray, np.ndarray | None]], path: str | Path
) -> Path:
    """Fig. 10 (:func:`wake_figure`) as a PNG."""
    return _save(wake_figure(cases), path)


def plot_frequency_sweep(
    freqs_hz: Sequence[float],
    mean_thrust_n: Sequence[float],
    tip_amplitude_m: Sequence[float],
    path: str | Path,
    pressure_pa: float | None = None,
) -> Path:
    """Mean thrust and tip amplitude against pump frequency."""
    f = np.asarray(freqs_hz, float)
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.plot(f, np.asarray(mean_thrust_n) * 1e3, "o-", color="C0")
    ax.set_xlabel("pump frequency [Hz]")
    ax.set_ylabel("mean thrust [mN]", color="C0")
    ax2 = ax.twinx()
    ax2.plot(f, np.asarray(tip_amplitude_m) * 1e3, "s--", color="C3")
    ax2.set_ylabel("tip amplitude [mm]", color="C3")
    extra = f" at {pressure_pa / 1e3:.0f} kPa" if pressure_pa is not None else ""
    ax.set_title(f"frequency sweep{extra}")
    ax.grid(alpha=0.3)
    return _save(fig, path)


def plot_tail_motion(a: dict[str, np.ndarray], path: str | Path) -> Path:
    """Pressure, joint angles and tip excursion of one run against time."""
    fig, axes = plt.subplots(3, 1, figsize=(8, 6.5), sharex=True)
    axes[0].plot(a["t"], a["pressure_pa"] / 1e3, color="C0")
    axes[0].set_ylabel("pressure [kPa]")
    q = np.atleast_2d(a["q"])
    for i in range(q.shape[1]):
        axes[1].plot(a["t"], np.degrees(q[:, i]), lw=1, label=f"joint {i + 1}")
    axes[1].legend(ncol=q.shape[1], fontsize=8, loc="upper left", frameon=False)
    axes[1].set_ylabel("joint angle [deg]")
    axes[2].plot(a["t"], a["tip_y_m"] * 1e3, color="C3")
    axes[2].set_ylabel("tip y [mm]")
    axes[2].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
    return _save(fig, path)


#: (row key, scale, axis label) of the four panels of :func:`plot_sweep_parameter`.
_SWEEP_PANELS = (
    ("mean_thrust_n", 1e3, "mean thrust [mN]"),
    ("tip_amplitude_m", 1e3, "tip amplitude [mm]"),
    ("mean_power_w", 1e3, "mean power to the water [mW]"),
    ("thrust_per_power_n_per_w", 1.0, "thrust / power to the water [N/W]"),
)


def plot_sweep_parameter(
    rows: Sequence[dict],
    name: str,
    others: Sequence[str],
    path: str | Path,
    panels: Sequence[tuple[str, float, str]] = _SWEEP_PANELS,
) -> Path:
    """A sweep's summary against one swept parameter: thrust, tip amplitude, power, T/P.

    Args:
        rows: the sweep's table rows (``status``, the swept columns and the outputs).
        name: the swept column on the x axis (numbers, or categories such as model names).
        others: the other swept columns; each combination of their values is one line
            (up to 6, named in the legend below; beyond, thin grey lines and their median).
        panels: four (row key, scale, axis label) to plot (default: the clamped twin's).
    """
    xs = list(dict.fromkeys(r[name] for r in rows))
    numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in xs)
    xs = sorted(xs) if numeric else xs
    pos = {v: (v if numeric else i) for i, v in enumerate(xs)}
    groups: dict[tuple, dict] = {}
    for r in rows:
        groups.setdefault(tuple(r[o] for o in others), {})[r[name]] = r
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    cmap = plt.get_cmap("viridis")
    many = len(groups) > 6
    x = np.array([pos[v] for v in xs], dtype=float)
    for ax, (key, scale, label) in zip(axes.flat, panels, strict=True):
        curves = []
        for g, (combo, by_x) in enumerate(groups.items()):
            y = np.array([_value(by_x.get(v), key) * scale for v in xs])
            curves.append(y)
            c = "0.75" if many else cmap(0.15 + 0.7 * g / max(len(groups) - 1, 1))
            text = ", ".join(f"{o} = {_short(v)}" for o, v in zip(others, combo, strict=True))
            ax.plot(x, y, "o-", color=c, lw=0.8 if many else 1.4, ms=3, label=text or None)
        if many:
            med = np.nanmedian(np.array(curves), axis=0)
            each = f"median over the {len(groups)} combinations of {', '.join(others)} (grey)"
            ax.plot(x, med, "o-", color="k", lw=2, ms=4, label=each)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel(name)
        if not numeric:
            ax.set_xticks(x, [str(v) for v in xs])
    handles, labels = axes[0, 0].get_legend_handles_labels()
    if many:  # the grey lines, one entry for all of them
        handles, labels = handles[-1:], labels[-1:]
    if handles:
        fig.legend(handles, labels, loc="lower center", ncol=min(3, len(handles)), fontsize=8)
    fig.suptitle(f"sweep over {name}")
    fig.tight_layout(rect=(0, 0.04 + 0.03 * ((len(handles) + 2) // 3), 1, 1))
    return _save(fig, path)


def _value(row: dict | None, key: str) -> float:
    if row is None or row.get("status") != "ok" or row.get(key) is None:
        return float("nan")
    return float(row[key])


def _short(v: object) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def plot_bending_angle(robot, result, pressure_table, path: str | Path) -> Path:
    """The paper's Fig. 5: total bending angle theta = sum theta_i vs pressure, FE table
    (markers) and calibrated chain (line) of a :mod:`fishtail_twin.core.chain.calibration`
    result. Writes a PNG.

    Raises:
        CalibrationError: the file cannot be written.
    """
    from fishtail_twin.core.chain.calibration import bending_angle_curve
    from fishtail_twin.errors import CalibrationError

    grid, theta = bending_angle_curve(robot, result, pressure_table)
    p = pressure_table.load
    fig, ax = plt.subplots(figsize=(5.5, 4.0), dpi=120)
    ax.plot(p / 1e3, np.degrees(pressure_table.theta.sum(axis=1)), "o", label="FE table")
    ax.plot(grid / 1e3, np.degrees(theta), "-", label="bar-spring chain (calibrated)")
    ax.set_xlabel("pressure p (kPa)")
    ax.set_ylabel(r"total bending angle $\theta = \sum_i \theta_i$ (deg)")
    ax.set_title("Bending angle vs pressure")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    path = Path(path)
    try:
        fig.savefig(path)
    except OSError as exc:
        raise CalibrationError(f"{path}: cannot write the plot: {exc.strerror}") from None
    finally:
        plt.close(fig)
    return path


def write_paper_figures(out: Path, rows: list[dict], fit: ParabolaFit, f0: float) -> list[Path]:
    """Figs. 8-10 of the paper (first frequency) and the frequency-sweep plot.

    ``rows`` need ``pressure_pa``, ``frequency_hz``, ``mean_thrust_n``, ``tip_amplitude_m``,
    ``_record`` (time-series arrays) and ``_wake`` (snapshot or None).
    """
    out.mkdir(parents=True, exist_ok=True)
    files = []
    at_f0 = [r for r in rows if r["frequency_hz"] == f0]
    shown = [r for r in at_f0 if r["pressure_pa"] > 0]
    if len(shown) > 4:  # keep Fig. 8 readable: four pressures spread over the range
        idx = sorted({round(i * (len(shown) - 1) / 3) for i in range(4)})
        shown = [shown[i] for i in idx]
    if shown:
        files.append(
            plot_forces_vs_time(
                [(r["pressure_pa"], r["_record"]) for r in shown], out / "fig8_forces_vs_time.png"
            )
        )
    if len(at_f0) >= 2:
        files.append(
            plot_mean_thrust_vs_pressure(
                [r["pressure_pa"] for r in at_f0],
                [r["mean_thrust_n"] for r in at_f0],
                fit["a_n_per_pa2"],
                fit["r2"],
                out / "fig9_mean_thrust_vs_pressure.png",
            )
        )
    with_wake = [r for r in at_f0 if r.get("_wake") is not None and r["pressure_pa"] > 0]
    if with_wake:  # Fig. 10: the lowest and the highest pressure side by side
        pair = [with_wake[0], with_wake[-1]] if len(with_wake) > 1 else with_wake
        files.append(
            plot_wake(
                [
                    (f"{r['pressure_pa'] / 1e3:.0f} kPa", w[0], w[1], w[2])
                    for r in pair
                    for w in [r["_wake"]]
                ],
                out / "fig10_wake.png",
            )
        )
    freqs = sorted({r["frequency_hz"] for r in rows})
    if len(freqs) >= 2:
        p_top = max(r["pressure_pa"] for r in rows)
        fr = [r for r in rows if r["pressure_pa"] == p_top]
        files.append(
            plot_frequency_sweep(
                [r["frequency_hz"] for r in fr],
                [r["mean_thrust_n"] for r in fr],
                [r["tip_amplitude_m"] for r in fr],
                out / "frequency_sweep.png",
                p_top,
            )
        )
    return files
