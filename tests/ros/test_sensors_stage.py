"""The sensors stage (``launch --sensors``): what the nodes publish is the offline sensor
model of the same run, bit for bit, and a recording of it is complete."""

from __future__ import annotations

import numpy as np
import pytest

from fishtail_twin.config import config_variant, load_config, load_named_section
from fishtail_twin.robot.recording import read_recording
from fishtail_twin.robot.synthetic import synthetic_recording
from fishtail_twin.ros.launch import launch_twin

pytestmark = pytest.mark.ros

DURATION_S = 2.0


@pytest.fixture(scope="module")
def standin(tmp_path_factory):
    return config_variant(tmp_path_factory.mktemp("standin"), hydro={"model": "standin"})


def _same(bag, config, free: bool, groups: tuple[str, ...]) -> None:
    cfg = load_config(config)
    sensors = load_named_section("sensors", config)
    measured = read_recording(bag, sensors, cfg.topics, cfg.chain.n_joints)
    assert set(measured.series) == set(groups)
    offline = synthetic_recording(cfg, sensors, DURATION_S, groups, free=free)
    for g in groups:
        a, b = measured.series[g], offline.series[g]
        assert a.topic == sensors.specs()[g].topic.name
        assert np.array_equal(a.t_ns, b.t_ns), g
        exact = [i for i, c in enumerate(a.channels) if c != "yaw"]
        assert np.array_equal(a.values[:, exact], b.values[:, exact]), g  # noise and all
        if "yaw" in a.channels:  # sent as a quaternion: the round trip costs a few ulps
            i = a.channels.index("yaw")
            assert a.values[:, i] == pytest.approx(b.values[:, i], abs=1e-15)


@pytest.mark.parametrize("composed", [False, True])
def test_clamped_sensors_are_the_offline_models(standin, tmp_path, composed):
    bag = tmp_path / "bag"
    r = launch_twin(standin, DURATION_S, record=str(bag), sensors=True, composed=composed)
    assert r.ok, r.message
    assert r.recording["messages"] == r.recording["expected_messages"]  # sensors counted in
    _same(bag, standin, False, ("pressure", "command", "joint_states", "wrench"))


def test_the_free_fish_has_an_imu_and_no_load_cell(standin, tmp_path):
    bag = tmp_path / "bag"
    r = launch_twin(standin, DURATION_S, record=str(bag), sensors=True, free=True)
    assert r.ok, r.message
    assert r.recording["messages"] == r.recording["expected_messages"]
    _same(bag, standin, True, ("pressure", "command", "joint_states", "imu"))


def test_without_the_flag_there_are_no_sensors(standin, tmp_path):
    bag = tmp_path / "bag"
    r = launch_twin(standin, 0.4, record=str(bag))
    assert r.ok, r.message
    cfg = load_config(standin)
    rec = read_recording(bag, load_named_section("sensors", standin), cfg.topics, 4)
    assert all(s.raw for s in rec.series.values())  # the ground truth alone
