"""The saved layout ``foxglove/fishtail.json``: Foxglove Studio's ``LayoutData`` form.

That form (``configById``: panel id -> config, ids ``Type!name``; ``layout``: a
react-mosaic tree of ``{direction, first, second, splitPercentage}``; ``globalVariables``,
``userNodes``, ``playbackConfig``) is what Lichtblick imports (Layouts -> Import, or a
``layoutUrl``) and what the Foxglove app exports and imports; ``foxglove-sdk``'s
``foxglove.layouts`` writes another form, which Lichtblick refuses.

Left, the 3D panel in ``fish_body``: the bridge's scene (panels coloured by Cp, the wake by
its doublet strength, the tail's centre line), the URDF from ``/robot_description``
posed by the bridge's frames (translucent), on a dark background so that the pale wake
shows, seen from above the fish's left side with the tail and the wake in the middle;
frame axes without labels (a label is drawn at a fixed screen size: the frames sit 3 cm
apart, so their labels covered the scene). Right, plots against sim time (each series'
``header.stamp``) of thrust and side force, pump pressure and the joint angles, legends
beside the plots (a floating legend covers the curves), the residuals of a robot the twin
follows (``launch --follow``: measured minus predicted joint angles and load-cell forces;
empty otherwise), and a raw-messages panel on the wrench. Topic names come from
``topics.yaml``, so ``fishtail-twin layout --config DIR`` makes the layout of a renamed
twin. :func:`layout_topics` lists every topic a layout
names (the tests check them).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from fishtail_twin.config import TopicsConfig
from fishtail_twin.ros.foxglove.bridge import SCENE_TOPIC, TRANSFORMS_TOPIC
from fishtail_twin.ros.sensors import residual_topic

__all__ = [
    "build_layout",
    "layout_json",
    "write_layout",
    "layout_topics",
    "panel_ids",
    "DEFAULT_PATH",
    "BRIDGE_CHANNELS",
    "THREE_D",
    "PLOTS",
    "RESIDUALS",
]

#: The committed layout (repository root).
DEFAULT_PATH = Path(__file__).resolve().parents[3] / "foxglove" / "fishtail.json"
#: Panel ids (``Type!name``): the 3D panel and the plots, in the layout's order.
THREE_D = "3D!fish"
PLOTS = ("Plot!force", "Plot!pressure", "Plot!angles")
#: The residuals of a robot the twin follows (``launch --follow``; no data otherwise).
RESIDUALS = "Plot!residual"
_RAW = "RawMessages!wrench"
_COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"]


def _title(title: str) -> dict[str, str]:
    # Lichtblick and Foxglove each read their own key
    return {"lichtblickPanelTitle": title, "foxglovePanelTitle": title}


def _series(value: str, label: str, color: str) -> dict[str, Any]:
    return {
        "value": value,
        "enabled": True,  # Lichtblick draws only enabled series
        "label": label,
        "color": color,
        "timestampMethod": "headerStamp",
    }


def _plot(title: str, y_label: str, series: list[dict[str, Any]]) -> dict[str, Any]:
    return {
        "paths": series,
        "showLegend": True,
        "legendDisplay": "left",
        "showPlotValuesInLegend": False,
        "showXAxisLabels": True,
        "showYAxisLabels": True,
        "isSynced": True,
        "xAxisVal": "timestamp",
        "xAxisLabel": "sim time (s)",
        "yAxisLabel": y_label,
        "followingViewWidth": 5.0,
        "sidebarDimension": 135,
        **_title(title),
    }


def _three_d(topics: TopicsConfig) -> dict[str, Any]:
    return {
        "followTf": "fish_body",
        "followMode": "follow-pose",
        "cameraState": {
            "perspective": True,
            "distance": 0.8,
            "phi": 60.0,  # from +z (0: straight down)
            "thetaOffset": -20.0,
            "targetOffset": [-0.06, 0.0, 0.0],  # toward the tail and the wake, m in fish_body
            "target": [0.0, 0.0, 0.0],
            "targetOrientation": [0.0, 0.0, 0.0, 1.0],
            "fovy": 45.0,
            "near": 0.005,
            "far": 100.0,
        },
        "scene": {
            "backgroundColor": "#15171c",
            "transforms": {"showLabel": False, "axisScale": 0.1, "enablePreloading": True},
        },
        "transforms": {},
        "topics": {
            SCENE_TOPIC: {"visible": True},
            # the same geometry as ROS markers: off, the scene draws it
            topics.hydro_markers.name: {"visible": False},
            topics.robot_description.name: {"visible": True},
        },
        "layers": {
            "grid": {
                "layerId": "foxglove.Grid",
                "visible": True,
                "size": 1.0,
                "divisions": 20,
                "color": "#ffffff30",
                "position": [0.0, 0.0, -0.06],
                "rotation": [0.0, 0.0, 0.0],
            }
        },
        "publish": {
            "type": "point",
            "poseTopic": "/move_base_simple/goal",
            "pointTopic": "/clicked_point",
            "poseEstimateTopic": "/initialpose",
            "poseEstimateXDeviation": 0.5,
            "poseEstimateYDeviation": 0.5,
            "poseEstimateThetaDeviation": 0.26179939,
        },
        "imageMode": {},
        **_title("fish, panels (Cp), wake (doublet strength), URDF"),
    }


def build_layout(topics: TopicsConfig, n_links: int) -> dict[str, Any]:
    """The layout (``LayoutData``) for a twin with these topic names and ``n_links`` joints."""
    w = topics.hydro_wrench.name
    js_res = residual_topic(topics.namespace, "joint_states")
    cell_res = residual_topic(topics.namespace, "wrench")
    config: dict[str, Any] = {
        THREE_D: _three_d(topics),
        PLOTS[0]: _plot(
            "hydrodynamic force",
            "N",
            [
                _series(f"{w}.wrench.force.x", "thrust", _COLORS[0]),
                _series(f"{w}.wrench.force.y", "side force", _COLORS[1]),
            ],
        ),
        PLOTS[1]: _plot(
            "pump pressure",
            "Pa",
            [_series(f"{topics.pressure.name}.fluid_pressure", "pressure", _COLORS[2])],
        ),
        PLOTS[2]: _plot(
            "joint angles",
            "rad",
            [
                _series(
                    f"{topics.joint_states.name}.position[{i}]", f"joint_{i + 1}", _COLORS[i % 6]
                )
                for i in range(n_links)
            ],
        ),
        RESIDUALS: _plot(
            "residual: robot - twin (launch --follow)",
            "rad, N",
            [
                _series(f"{js_res}.position[{i}]", f"joint_{i + 1}", _COLORS[i % 6])
                for i in range(n_links)
            ]
            + [
                _series(f"{cell_res}.wrench.force.x", "load cell x", _COLORS[4]),
                _series(f"{cell_res}.wrench.force.y", "load cell y", _COLORS[5]),
            ],
        ),
        _RAW: {
            "topicPath": w,
            "diffEnabled": False,
            "diffMethod": "custom",
            "diffTopicPath": "",
            "showFullMessageForDiff": False,
            "expansion": "all",
            **_title("wrench"),
        },
    }

    def split(direction: str, first: Any, second: Any, percent: float) -> dict[str, Any]:
        return {
            "direction": direction,
            "first": first,
            "second": second,
            "splitPercentage": percent,
        }

    lower = split("column", PLOTS[1], split("column", PLOTS[2], RESIDUALS, 50.0), 33.4)
    plots = split("column", PLOTS[0], lower, 25.0)
    right = split("column", plots, _RAW, 78.0)
    return {
        "configById": config,
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": {"speed": 1.0},
        "layout": split("row", THREE_D, right, 58.0),
    }


def layout_json(layout: dict[str, Any]) -> str:
    """The layout as indented JSON text (stable: sorted keys, newline at the end)."""
    return json.dumps(layout, indent=2, sort_keys=True) + "\n"


def write_layout(layout: dict[str, Any], path: str | os.PathLike = DEFAULT_PATH) -> Path:
    """Write :func:`layout_json` to ``path`` (directories made); returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(layout_json(layout))
    return path


def panel_ids(doc: dict[str, Any]) -> list[str]:
    """The panel ids of a layout's mosaic tree, left to right."""
    out: list[str] = []

    def walk(node: Any) -> None:
        if isinstance(node, str):
            out.append(node)
        elif isinstance(node, dict):
            walk(node.get("first"))
            walk(node.get("second"))

    walk(doc.get("layout"))
    return out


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
