"""The committed layout: Foxglove Studio's LayoutData form (what Lichtblick imports), real
topics, the viewer fixes in place."""

from __future__ import annotations

import json

from fishtail_twin.config import load_config
from fishtail_twin.ros.foxglove.layout import (
    BRIDGE_CHANNELS,
    DEFAULT_PATH,
    build_layout,
    layout_json,
    layout_topics,
    panel_ids,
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
    configs = doc["configById"]
    for panel_id, config in configs.items():
        if panel_id.startswith("Plot!"):
            assert config["legendDisplay"] != "floating"  # a floating legend hides curves
            for s in config["paths"]:
                assert s["timestampMethod"] == "headerStamp"  # against sim time
                assert s["enabled"] is True  # Lichtblick draws enabled series only
                values.add(s["value"])
        if panel_id.startswith("RawMessages!"):
            values.add("raw:" + config["topicPath"])
        if panel_id.startswith("3D!"):
            values.update("3d:" + k for k in config["topics"])
            assert config["scene"]["transforms"]["showLabel"] is False  # labels hid the scene
            assert "axisScale" in config["scene"]["transforms"]
    w = t.hydro_wrench.name
    assert {f"{w}.wrench.force.x", f"{w}.wrench.force.y"} <= values
    assert f"{t.pressure.name}.fluid_pressure" in values
    assert {f"{t.joint_states.name}.position[{i}]" for i in range(CFG.robot.n_links)} <= values
    assert f"raw:{w}" in values and "3d:/fishtail/foxglove/scene" in values
    assert f"3d:{t.robot_description.name}" in values
    assert "/fishtail/residual/joint_states.position[3]" in values  # the residual panel


def test_layout_is_layout_data_as_lichtblick_validates_it():
    """Lichtblick's validateLayoutData: configById and globalVariables objects,
    playbackConfig.speed a number, userNodes an object, layout a mosaic tree; every panel
    of the tree has a config."""
    doc = json.loads(DEFAULT_PATH.read_text())
    assert isinstance(doc["configById"], dict) and isinstance(doc["globalVariables"], dict)
    assert isinstance(doc["playbackConfig"]["speed"], float)
    assert isinstance(doc["userNodes"], dict)
    ids = panel_ids(doc)
    assert sorted(ids) == sorted(doc["configById"]) and len(ids) == 6
    assert all("!" in i for i in ids)
