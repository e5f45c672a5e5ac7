"""The launched twin in ``mode: free`` (free swimming): the same as the offline
:class:`~fishtail_twin.core.swim.twin.SwimTwin`, odometry in ``world``, one message per
state on the free topics. The water model is ``hydro.yaml``'s (the panel method)."""

from __future__ import annotations

import numpy as np
import pytest
from rclpy.serialization import deserialize_message

from fishtail_twin.config import config_variant, load_config
from fishtail_twin.core.swim.twin import SwimTwin
from fishtail_twin.core.swim.water import make_swim_water
from fishtail_twin.ros import convert, odometry
from fishtail_twin.ros.expected import expected_counts
from fishtail_twin.ros.launch import launch_twin
from fishtail_twin.ros.topics import message_class

pytestmark = pytest.mark.ros

CFG = load_config()
T = CFG.topics
DT_NS = int(round(CFG.chain.dt_s * 1e9))
DURATION = 0.6  # s of sim time: 30 steps at dt = 0.02 s
STEPS = int(round(DURATION * 1e9)) // DT_NS
COLLECT = [
    T.joint_states.name,
    T.body_state.name,
    T.odom.name,
    T.hydro_wrench.name,
    T.hydro_joint_torques.name,
    T.hydro_added_mass.name,
    T.joint_accelerations.name,
]


def decode(result, spec):
    cls = message_class(spec)
    return [deserialize_message(b, cls) for b in result.messages[spec.name]]


@pytest.fixture(scope="module")
def free_run():
    r = launch_twin(duration_s=DURATION, collect=COLLECT, free=True)
    assert r.ok, r.message
    return r


@pytest.fixture(scope="module")
def offline():
    twin = SwimTwin(CFG, make_swim_water(CFG.robot, CFG.hydro, CFG.hydro.model))
    states = [twin.state]
    for _ in range(STEPS):
        states.append(twin.step())
    return states


def test_free_ros_equals_offline(free_run, offline):
    body = [odometry.body_state_from_msg(m) for m in decode(free_run, T.body_state)]
    js = decode(free_run, T.joint_states)
    assert len(body) == len(js) == STEPS + 1
    z_off = np.array([s.fish.q for s in offline])
    zd_off = np.array([s.fish.qd for s in offline])
    # Same core calls with the same float64 arguments: identical to the last bit.
    np.testing.assert_array_equal(np.array([b[1] for b in body]), z_off[:, :3])
    np.testing.assert_array_equal(np.array([b[2] for b in body]), zd_off[:, :3])
    np.testing.assert_array_equal(np.array([m.position for m in js]), z_off[:, 3:])
    np.testing.assert_array_equal(np.array([m.velocity for m in js]), zd_off[:, 3:])
    thrust = [convert.wrench_arrays(w)[1][0] for w in decode(free_run, T.hydro_wrench)]
    assert thrust[1:] == [float(s.loads.force[0]) for s in offline[1:]]
    # the body did move: it recoils in sway and yaw against the tail
    assert np.max(np.abs(z_off[:, 1])) > 1e-5 and np.max(np.abs(z_off[:, 2])) > 1e-4


def test_odometry_is_the_body_pose_and_its_body_frame_twist(free_run, offline):
    odom = decode(free_run, T.odom)
    assert [convert.time_to_ns(m.header.stamp) for m in odom] == [
        k * DT_NS for k in range(STEPS + 1)
    ]
    assert {(m.header.frame_id, m.child_frame_id) for m in odom} == {("world", "fish_body")}
    twin = SwimTwin(CFG)
    for m, s in zip(odom, offline, strict=True):
        _, pose, vel = odometry.odometry_arrays(m)
        motion = twin.fish.body_motion(s.fish)
        np.testing.assert_allclose(pose, motion.pose, rtol=0, atol=1e-15)
        np.testing.assert_array_equal(vel, motion.velocity)  # surge, sway, yaw rate


def test_free_lockstep_messages_are_in_the_free_coordinates(free_run):
    n = CFG.robot.n_links
    qdd = [convert.stamped_array_from_msg(m)[1] for m in decode(free_run, T.joint_accelerations)]
    assert {a.shape for a in qdd} == {(3 + n,)}
    torques = decode(free_run, T.hydro_joint_torques)
    assert list(torques[0].name) == ["surge", "sway", "yaw"] + convert.joint_names(n)
    _, m_a, alpha = convert.added_mass_from_msg(decode(free_run, T.hydro_added_mass)[-1])
    assert m_a.shape == (3 + n, 3 + n) and alpha.shape == (3 + n,)
    np.testing.assert_allclose(m_a, m_a.T, rtol=1e-6, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(0.5 * (m_a + m_a.T)) > 0)
    counts = expected_counts(CFG, STEPS, free=True)
    for name in (T.body_state.name, T.odom.name, T.joint_states.name):
        assert len(free_run.messages[name]) == counts[name], name


def test_a_free_recording_holds_every_message_of_the_run(tmp_path):
    """The recorder records odom and body_state like every topic (stand-in water: the
    counts do not depend on the water model)."""
    config = config_variant(tmp_path / "config", hydro={"model": "standin"})
    r = launch_twin(config, 0.3, record=tmp_path / "bag", free=True)
    assert r.ok, r.message
    steps = round(0.3 / CFG.chain.dt_s)
    rec = r.recording
    assert rec is not None and not rec["damage"], rec
    assert rec["messages"] == rec["expected_messages"]
    assert rec["expected_messages"] == sum(expected_counts(CFG, steps, free=True).values())


def test_a_free_launch_in_a_current_is_refused_up_front(tmp_path):
    from fishtail_twin.errors import InputError
    from fishtail_twin.ros.launch import TwinLaunch

    towed = config_variant(tmp_path / "config", hydro={"free_stream_speed_m_s": 0.1})
    with pytest.raises(InputError, match="free_stream_speed_m_s = 0"):
        TwinLaunch(towed, free=True)
