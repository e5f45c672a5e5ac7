"""Plot a twin recording: pressure, joint angles, thrust and side force against log time.

Messages are decoded with rclpy (:func:`.export.decoded_messages`); topic names come from
``topics.yaml``. Time is the log time relative to the first message, s (sim time for
recordings made in lockstep mode, see :mod:`fishtail_twin.ros.recorder`).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from fishtail_twin.config import TopicsConfig
from fishtail_twin.errors import InputError
from fishtail_twin.ros.bag.export import decoded_messages
from fishtail_twin.ros.bag.reader import BagReader

__all__ = ["plot_bag"]


def plot_bag(path: str | os.PathLike, out: str | os.PathLike, topics: TopicsConfig) -> Path:
    """Write a 3-panel PNG of the recording at ``path`` to ``out``.

    Raises:
        InputError: the bag has none of the pressure, joint-state and wrench topics.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    reader = BagReader(path)
    names = {
        "p": topics.pressure.name,
        "q": topics.joint_states.name,
        "w": topics.hydro_wrench.name,
    }
    present = [n for n in names.values() if n in reader.topics()]
    if not present:
        raise InputError(f"{path}: records none of {sorted(names.values())}")
    data: dict[str, list] = {k: [] for k in names}
    key = {v: k for k, v in names.items()}
    t0 = None
    for topic, t, msg in decoded_messages(reader, present):
        t0 = t if t0 is None else min(t0, t)
        k = key[topic]
        if k == "p":
            data[k].append((t, msg.fluid_pressure * 1e-3))
        elif k == "q":
            data[k].append((t, [math.degrees(x) for x in msg.position]))
        else:
            data[k].append((t, msg.wrench.force.x, msg.wrench.force.y))
    t0 = t0 or 0
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 8))
    ax = axes[0]
    if data["p"]:
        ax.plot([(t - t0) * 1e-9 for t, _ in data["p"]], [v for _, v in data["p"]])
    ax.set_ylabel("pressure, kPa")
    ax = axes[1]
    if data["q"]:
        ts = [(t - t0) * 1e-9 for t, _ in data["q"]]
        for j in range(max(len(v) for _, v in data["q"])):
            ax.plot(
                ts, [v[j] if j < len(v) else math.nan for _, v in data["q"]], label=f"joint {j + 1}"
            )
        ax.legend(loc="upper right", fontsize="small")
    ax.set_ylabel("joint angle, deg")
    ax = axes[2]
    if data["w"]:
        ts = [(t - t0) * 1e-9 for t, *_ in data["w"]]
        ax.plot(ts, [fx for _, fx, _ in data["w"]], label="thrust (force.x)")
        ax.plot(ts, [fy for _, _, fy in data["w"]], label="side force (force.y)")
        ax.legend(loc="upper right", fontsize="small")
    ax.set_ylabel("force, N")
    ax.set_xlabel("log time since start, s")
    for a, k in zip(axes, ("p", "q", "w"), strict=True):
        if not data[k]:
            a.text(
                0.5,
                0.5,
                f"no {names[k]} in the recording",
                transform=a.transAxes,
                ha="center",
                va="center",
            )
        a.grid(True, alpha=0.3)
    fig.suptitle(str(path))
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out
