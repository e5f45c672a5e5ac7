"""The saved Foxglove layout ``foxglove/fishtail.json``, built with ``foxglove.layouts``.

Left, the 3D panel in ``fish_body`` showing the bridge's scene (panels coloured by Cp,
wake by doublet strength, the tail's centre line) and the link frames; right, plots
against sim time (each series' ``header.stamp``) of thrust and side force, pump pressure
and the joint angles, the residuals of a robot the twin follows (``launch --follow``:
measured minus predicted joint angles and load-cell forces; empty otherwise), and a
raw-messages panel on the wrench. Topic names come from
``topics.yaml``, so ``fishtail-twin layout --config DIR`` makes the layout of a renamed
twin. :func:`layout_topics` lists every topic a layout names (the tests check them).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import foxglove.layouts as fl

from fishtail_twin.config import TopicsConfig
from fishtail_twin.ros.foxglove.bridge import SCENE_TOPIC, TRANSFORMS_TOPIC
from fishtail_twin.ros.sensors import residual_topic

__all__ = [
    "build_layout",
    "layout_json",
    "write_layout",
    "layout_topics",
    "DEFAULT_PATH",
    "BRIDGE_CHANNELS",
]

#: The committed layout (repository root).
DEFAULT_PATH = Path(__file__).resolve().parents[3] / "foxglove" / "fishtail.json"


def _series(value: str, label: str, color: str) -> fl.PlotSeries:
    return fl.PlotSeries(value=value, label=label, color=color, timestamp_method="headerStamp")


def _plot(title: str, y_label: str, series: list[fl.PlotSeries]) -> fl.PlotPanel:
    return fl.PlotPanel(
        title=title,
        config=fl.PlotConfig(
            paths=series,
            show_legend=True,
            legend_display="floating",
            x_axis_val="timestamp",
            x_axis_label="sim time (s)",
            y_axis_label=y_label,
            time_window_mode="sliding",
            following_view_width=5.0,
        ),
    )


def build_layout(topics: TopicsConfig, n_links: int) -> fl.Layout:
    """The layout for a twin with these topic names and ``n_links`` joints."""
    wrench = topics.hydro_wrench.name
    colors = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"]
    three_d = fl.ThreeDeePanel(
        title="fish, panels (Cp) and wake (doublet strength)",
        config=fl.ThreeDeeConfig(
            follow_tf="fish_body",
            follow_mode="follow-pose",
            camera_state=fl.ThreeDeeCameraState(
                distance=0.7, perspective=True, phi=55.0, theta_offset=135.0
            ),
            topics={
                SCENE_TOPIC: fl.BaseRendererSceneUpdateTopicSettings(visible=True),
                # the same geometry as ROS markers: off, the scene draws it
                topics.hydro_markers.name: fl.BaseRendererRosMarkerTopicSettings(visible=False),
            },
            scene=fl.BaseRendererSceneSettings(
                transforms=fl.BaseRendererTransforms(show_label=True, axis_size=0.02)
            ),
        ),
    )
    forces = _plot(
        "hydrodynamic force",
        "N",
        [
            _series(f"{wrench}.wrench.force.x", "thrust", colors[0]),
            _series(f"{wrench}.wrench.force.y", "side force", colors[1]),
        ],
    )
    pressure = _plot(
        "pump pressure",
        "Pa",
        [_series(f"{topics.pressure.name}.fluid_pressure", "pressure", colors[2])],
    )
    angles = _plot(
        "joint angles",
        "rad",
        [
            _series(f"{topics.joint_states.name}.position[{i}]", f"joint_{i + 1}", colors[i % 6])
            for i in range(n_links)
        ],
    )
    js_res = residual_topic(topics.namespace, "joint_states")
    cell_res = residual_topic(topics.namespace, "wrench")
    residuals = _plot(
        "residual: robot - twin (launch --follow)",
        "rad, N",
        [
            _series(f"{js_res}.position[{i}]", f"joint_{i + 1}", colors[i % 6])
            for i in range(n_links)
        ]
        + [
            _series(f"{cell_res}.wrench.force.x", "load cell x", colors[4]),
            _series(f"{cell_res}.wrench.force.y", "load cell y", colors[5]),
        ],
    )
    raw = fl.RawMessagesPanel(
        title="wrench", config=fl.RawMessagesConfig(topic_path=wrench, expansion="all")
    )
    right = fl.SplitContainer(
        direction="column",
        items=[fl.SplitItem(proportion=1, content=p) for p in (forces, pressure, angles, residuals)]
        + [fl.SplitItem(proportion=0.8, content=raw)],
    )
    return fl.Layout(
        content=fl.SplitContainer(
            direction="row",
            items=[
                fl.SplitItem(proportion=1.3, content=three_d),
                fl.SplitItem(proportion=1, content=right),
            ],
        )
    )


def layout_json(layout: fl.Layout) -> str:
    """The layout as indented JSON text (stable: sorted keys, newline at the end)."""
    return json.dumps(json.loads(layout.to_json()), indent=2, sort_keys=True) + "\n"


def write_layout(layout: fl.Layout, path: str | os.PathLike = DEFAULT_PATH) -> Path:
    """Write :func:`layout_json` to ``path`` (directories made); returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(layout_json(layout))
    return path


def layout_topics(doc: Any) -> set[str]:
    """Every topic a layout's JSON (parsed) names: plot series, message paths, the 3D
    panel's topics."""
    found: set[str] = set()

    def topic_of(path: str) -> str:
        return path.split(".", 1)[0].split("[", 1)[0]

    def walk(node: Any) -> None:
        if isinstance(node, dict):
            for key, value in node.items():
                if key in ("value", "topicPath") and isinstance(value, str):
                    found.add(topic_of(value))
                elif key == "topics" and isinstance(value, dict):
                    found.update(value)
                walk(value)
        elif isinstance(node, list):
            for item in node:
                walk(item)

    walk(doc)
    return found


#: Channels the bridge adds to the twin's topics (a layout may name them too).
BRIDGE_CHANNELS = frozenset({SCENE_TOPIC, TRANSFORMS_TOPIC})
