"""Figures of a free-swimming run (PNG): speed against time, the path from above, the wake
behind the swimming fish. World frame: fixed in the still water, the fish starts at the
origin heading +x; +y is the fish's initial left."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fishtail_twin.plots import _save, plt

__all__ = ["plot_speed", "plot_path", "plot_swim_wake", "fish_outline", "SWIM_SWEEP_PANELS"]

#: The four panels of a sweep of free-swimming cases (:func:`~.plots.plot_sweep_parameter`).
SWIM_SWEEP_PANELS = (
    ("mean_speed_mps", 1e3, "swimming speed [mm/s]"),
    ("strouhal", 1.0, "Strouhal number f A / U"),
    ("mean_yaw_rate_rad_s", 1.0, "mean yaw rate [rad/s]"),
    ("cost_of_transport_J_per_kg_m", 1.0, "cost of transport [J/(kg m)]"),
)


def _cycle_steps(t: np.ndarray, x: np.ndarray, period: float):
    """(t edges, cycle means) of ``x`` over whole cycles, for a step line."""
    n = int(np.floor(t[-1] / period + 1e-9))
    edges, means = [], []
    for k in range(n):
        w = (t > k * period + 1e-12) & (t <= (k + 1) * period + 1e-12)
        edges += [k * period, (k + 1) * period]
        means += [float(np.mean(x[w]))] * 2
    return np.array(edges), np.array(means)


def plot_speed(a: dict[str, np.ndarray], path: str | Path, label: str = "") -> Path:
    """Surge speed (and its cycle means), yaw rate and heading against time."""
    t = a["t"]
    period = _period(a)
    fig, (ax_u, ax_r) = plt.subplots(2, 1, figsize=(8, 5.6), sharex=True)
    ax_u.plot(t, a["u_m_s"] * 1e3, color="C0", lw=1.0, label="surge speed u")
    if period:
        e, m = _cycle_steps(t, a["u_m_s"] * 1e3, period)
        ax_u.plot(e, m, color="k", lw=1.4, label="cycle mean")
    ax_u.set_ylabel("surge speed [mm/s]")
    ax_u.legend(loc="upper left", frameon=False, fontsize=8)
    ax_r.plot(t, a["r_rad_s"], color="C3", lw=1.0)
    ax_r.set_ylabel("yaw rate [rad/s]", color="C3")
    ax_h = ax_r.twinx()
    ax_h.plot(t, np.degrees(a["psi_rad"]), color="C2", lw=1.2)
    ax_h.set_ylabel("heading [deg]", color="C2")
    ax_r.set_xlabel("time [s]")
    for ax in (ax_u, ax_r):
        ax.grid(alpha=0.3)
    ax_u.set_title(f"free swimming: speed and heading{f' ({label})' if label else ''}")
    return _save(fig, path)


def _period(a: dict[str, np.ndarray]) -> float | None:
    """The pump period from the pressure's zero crossings (None if not periodic)."""
    t, p = a["t"], a["pressure_pa"] - np.mean(a["pressure_pa"])
    up = np.flatnonzero((p[:-1] <= 0) & (p[1:] > 0))
    return float(np.median(np.diff(t[up]))) if up.size >= 2 else None


def fish_outline(fish) -> np.ndarray:
    """(M, 2) top-view outline of the rigid fore body in the body frame, m (closed)."""
    from fishtail_twin.core.hydro.fish_geometry import _fore_body_profile

    r = fish.robot
    xi = 0.5 * (1 - np.cos(np.linspace(0.0, np.pi, 60)))
    half = 0.5 * _fore_body_profile(xi, r.fore_body_width_m, r.tail_thickness_root_m)
    x = xi * r.fore_body_length_m
    return np.concatenate([np.stack([x, half], 1), np.stack([x[::-1], -half[::-1]], 1)])


def _midline(fish, q: np.ndarray) -> np.ndarray:
    """Body-frame midline of the tail: joints, end of the last bar, the fin's trailing edge."""
    phi, r = fish.chain.joint_positions(q)
    arm = fish.robot.fin_chord_m
    tip = r[-1] - arm * np.array([np.cos(phi[-1]), np.sin(phi[-1])])
    return np.concatenate([r, tip[None]])


def _world(pose: np.ndarray, pts: np.ndarray) -> np.ndarray:
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return pose[:2] + pts @ np.array([[c, -s], [s, c]]).T


def _snapshots(a: dict[str, np.ndarray], spacing_m: float) -> list[int]:
    """Steps at which to draw the fish: the first, the last, and between them whenever it
    has moved ``spacing_m`` along its path since the last one drawn."""
    step = np.hypot(np.diff(a["x_m"]), np.diff(a["y_m"]))
    travelled = np.concatenate([[0.0], np.cumsum(step)])
    marks, last = [0], 0.0
    for k, d in enumerate(travelled):
        if d - last >= spacing_m and travelled[-1] - d >= 0.5 * spacing_m:
            marks.append(k)
            last = d
    return marks + [len(travelled) - 1]


def plot_path(a: dict[str, np.ndarray], fish, path: str | Path, label: str = "") -> Path:
    """The swimming path from above: the body origin, the fin's trailing edge, and the
    fish (fore body outline and tail midline) at the start, the end and every 1.1 body
    lengths of path between."""
    mm = 1e3
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.plot(a["tip_x_m"] * mm, a["tip_y_m"] * mm, color="C1", lw=0.6, label="fin trailing edge")
    ax.plot(a["x_m"] * mm, a["y_m"] * mm, color="C0", lw=1.4, label="body origin (joint 1)")
    outline = fish_outline(fish)
    length = fish.robot.fore_body_length_m + fish.robot.tail_length_m + fish.robot.fin_chord_m
    for k in _snapshots(a, 1.1 * length):
        pose = np.array([a["x_m"][k], a["y_m"][k], a["psi_rad"][k]])
        body = _world(pose, outline) * mm
        tail = _world(pose, _midline(fish, a["q"][k])) * mm
        ax.fill(body[:, 0], body[:, 1], facecolor="0.8", alpha=0.5, edgecolor="0.3", lw=0.6)
        ax.plot(tail[:, 0], tail[:, 1], color="0.3", lw=1.2)
        ax.annotate(
            f"{a['t'][k]:.0f} s",
            (body[:, 0].max(), pose[1] * mm),
            fontsize=7,
            xytext=(3, 0),
            textcoords="offset points",
            va="center",
            color="0.3",
        )
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("world x [mm]")
    ax.set_ylabel("world y [mm] (+y = initial left)")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", frameon=False, fontsize=8)
    ax.set_title(f"swimming path from above ({label})")
    return _save(fig, path)


def plot_swim_wake(
    a: dict[str, np.ndarray], pose: np.ndarray, snapshot, path: str | Path, label: str = ""
) -> Path:
    """The wake behind the swimming fish at the end of the run, from above (world frame):
    body panels, wake panels coloured by their doublet strength, the recent path; zoomed
    on the tail and the wake."""
    from matplotlib.colors import Normalize

    body, wake, mu = snapshot
    mm = 1e3
    pose = np.asarray(pose, dtype=float)
    body = np.asarray(body)
    b = _world(pose, body[..., :2].reshape(-1, 2)).reshape(-1, 4, 2) * mm
    near = b[body[..., 0].max(axis=1) < 0.05]  # the tail, the fin and 5 cm of fore body
    fig, ax = plt.subplots(figsize=(8, 4.8))
    for quad in b:
        ax.fill(quad[:, 0], quad[:, 1], facecolor="0.88", edgecolor="0.55", lw=0.3)
    if len(wake):
        c = _world(pose, np.asarray(wake).mean(axis=1)[:, :2]) * mm
        values = np.zeros(len(c)) if mu is None else np.asarray(mu)
        lim = float(np.max(np.abs(values))) or 1.0
        sc = ax.scatter(
            c[:, 0], c[:, 1], c=values, cmap="coolwarm", norm=Normalize(-lim, lim), s=9, lw=0
        )
        fig.colorbar(sc, ax=ax, shrink=0.85).set_label("wake doublet strength $\\mu$ [m$^2$/s]")
    pts = [near.reshape(-1, 2)] + ([c] if len(wake) else [])
    lo, hi = np.min(np.concatenate(pts), axis=0), np.max(np.concatenate(pts), axis=0)
    pad = 0.15 * float(np.max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    recent = a["t"] >= a["t"][-1] - 2.0
    ax.plot(a["x_m"][recent] * mm, a["y_m"][recent] * mm, color="C0", lw=1.0, label="path, 2 s")
    ax.plot(a["tip_x_m"][recent] * mm, a["tip_y_m"][recent] * mm, color="C1", lw=0.6)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("world x [mm]")
    ax.set_ylabel("world y [mm]")
    ax.grid(alpha=0.2)
    ax.legend(loc="upper left", frameon=False, fontsize=8)
    ax.set_title(f"the wake behind the swimming fish at t = {a['t'][-1]:.2f} s ({label})")
    return _save(fig, path)
