"""The committed Foxglove layout: valid JSON, built by foxglove.layouts, real topics."""

from __future__ import annotations

import json

from fishtail_twin.config import load_config
from fishtail_twin.ros.foxglove.layout import (
    BRIDGE_CHANNELS,
    DEFAULT_PATH,
    build_layout,
    layout_json,
    layout_topics,
)
from fishtail_twin.ros.foxglove.node import twin_topics
from fishtail_twin.ros.sensors import observed_topics

CFG = load_config()


def test_layout_file_is_the_built_layout():
    text = DEFAULT_PATH.read_text()
    json.loads(text)  # parses
    # not edited by hand: `fishtail-twin layout` rewrites it identically
    assert text == layout_json(build_layout(CFG.topics, CFG.robot.n_links))


def test_layout_names_only_topics_the_twin_or_the_bridge_publish():
    doc = json.loads(DEFAULT_PATH.read_text())
    named = layout_topics(doc)
    published = set(twin_topics(CFG.topics, CFG.robot.n_links)) | BRIDGE_CHANNELS
    published |= set(observed_topics(CFG))  # the sensors' and launch --follow's residuals
    assert named, "the layout names no topic"
    assert named <= published, named - published
    t = CFG.topics
    # what the issue asks for: thrust, side force, pressure, joint angles, the 3D scene,
    # raw messages of the wrench
    values = set()

    def walk(node):
        if isinstance(node, dict):
            if node.get("panelType") == "Plot":
                for s in node["config"]["paths"]:
                    assert s["timestampMethod"] == "headerStamp"  # against sim time
                    values.add(s["value"])
            if node.get("panelType") == "RawMessages":
                values.add("raw:" + node["config"]["topicPath"])
            if node.get("panelType") == "ThreeDee":
                values.update("3d:" + k for k in node["config"]["topics"])
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)

    walk(doc)
    w = t.hydro_wrench.name
    assert {f"{w}.wrench.force.x", f"{w}.wrench.force.y"} <= values
    assert f"{t.pressure.name}.fluid_pressure" in values
    assert {f"{t.joint_states.name}.position[{i}]" for i in range(CFG.robot.n_links)} <= values
    assert f"raw:{w}" in values and "3d:/fishtail/foxglove/scene" in values
    assert "/fishtail/residual/joint_states.position[3]" in values  # the residual panel
