"""The ROS twin's nodes, run as real processes in the session's isolated domain.

Each test launches the twin for at most one simulated second. Message contents, ROS ==
offline and determinism use the water model ``hydro.yaml`` selects (the panel method);
the tests of the plumbing (composed / real-time / use_sim_time variants, pump parameters)
use the cheap strip-theory stand-in, whose physics does not matter to them.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from rclpy.serialization import deserialize_message

from fishtail_twin.config import config_variant, load_config
from fishtail_twin.core.chain import Chain
from fishtail_twin.core.pump import Pump
from fishtail_twin.core.scenario import make_water
from fishtail_twin.core.twin import Twin
from fishtail_twin.ros import convert
from fishtail_twin.ros.launch import TwinLaunch, launch_twin
from fishtail_twin.ros.topics import message_class

pytestmark = pytest.mark.ros

CFG = load_config()
T = CFG.topics
DT_NS = int(round(CFG.chain.dt_s * 1e9))
DURATION = 0.6  # s of sim time: 30 steps at dt = 0.02 s
STEPS = int(round(DURATION * 1e9)) // DT_NS
COLLECT = [
    T.joint_states.name,
    T.pressure.name,
    T.hydro_wrench.name,
    T.link_poses.name,
    T.hydro_joint_torques.name,
    T.hydro_added_mass.name,
    T.clock.name,
    T.hydro_markers.name,
]


SHORT = int(round(0.3e9)) // DT_NS  # steps of the variant runs
VARIANT_TOPICS = [T.joint_states.name, T.hydro_wrench.name, T.pressure.name]


def decode(result, spec):
    cls = message_class(spec)
    return [deserialize_message(b, cls) for b in result.messages[spec.name]]


@pytest.fixture(scope="module")
def standin_dir(tmp_path_factory):
    """The default config with the cheap stand-in water: for tests of the plumbing only."""
    return config_variant(tmp_path_factory.mktemp("standin"), hydro={"model": "standin"})


@pytest.fixture(scope="module")
def standin_run(standin_dir):
    r = launch_twin(standin_dir, SHORT * DT_NS * 1e-9, collect=VARIANT_TOPICS)
    assert r.ok, r.message
    return r


@pytest.fixture(scope="module")
def run1():
    r = launch_twin(duration_s=DURATION, collect=COLLECT)
    assert r.ok, r.message
    return r


@pytest.fixture(scope="module")
def offline():
    twin = Twin(CFG, water=make_water(CFG, CFG.hydro.model))
    states = [twin.state]
    for _ in range(STEPS):
        states.append(twin.step())
    return twin, states


def test_message_contents_and_units(run1):
    js = decode(run1, T.joint_states)
    # One joint state per step, t_0 .. t_STEPS, stamped with sim time k * dt.
    assert [convert.time_to_ns(m.header.stamp) for m in js] == [k * DT_NS for k in range(STEPS + 1)]
    assert list(js[0].name) == [f"joint_{i}" for i in range(1, CFG.robot.n_links + 1)]
    pressures = decode(run1, T.pressure)
    assert [convert.time_to_ns(m.header.stamp) for m in pressures] == [
        k * DT_NS for k in range(1, STEPS + 1)
    ]
    # Pressure in Pa: the core pump evaluated at the same sim times.
    pump = Pump(CFG.pump)
    expected = [pump.advance_to(k * DT_NS * 1e-9) for k in range(1, STEPS + 1)]
    assert [m.fluid_pressure for m in pressures] == expected
    # effort = pressure torque tau_p(p_k) in N*m, from the chain's polynomial.
    chain = Chain(CFG.robot, CFG.chain)
    for k in (1, STEPS // 2, STEPS):
        np.testing.assert_array_equal(
            js[k].effort, chain.pressure_torque(pressures[k - 1].fluid_pressure)
        )
    wrenches = decode(run1, T.hydro_wrench)
    assert len(wrenches) == STEPS + 1
    assert {w.header.frame_id for w in wrenches} == {"fish_body"}
    # Link poses: link 1 at the body origin, link i+1 one bar length from link i.
    _, xy, ang = convert.link_poses_arrays(decode(run1, T.link_poses)[-1])
    np.testing.assert_allclose(
        np.linalg.norm(np.diff(xy, axis=0), axis=1), CFG.robot.link_length_m[:-1], rtol=1e-12
    )
    np.testing.assert_allclose(ang, np.cumsum(js[-1].position), rtol=1e-12, atol=1e-15)
    # Added mass: symmetric, positive definite N x N, kg*m^2, and the (N,) acceleration
    # whose reaction the torques hold.
    t, m_a, acc = convert.added_mass_from_msg(decode(run1, T.hydro_added_mass)[-1])
    assert t == pytest.approx(DURATION, rel=1e-12)
    assert m_a.shape == (CFG.robot.n_links,) * 2 and acc.shape == (CFG.robot.n_links,)
    np.testing.assert_allclose(m_a, m_a.T, rtol=1e-12, atol=1e-18)
    assert np.all(np.linalg.eigvalsh(m_a) > 0)
    # Markers at markers_rate_hz in sim time: the tail, plus panels and wake for the panel
    # method; every marker is stamped with the step it shows.
    markers = decode(run1, T.hydro_markers)
    period_ns = int(round(1e9 / T.markers_rate_hz))
    assert [convert.time_to_ns(m.markers[0].header.stamp) for m in markers] == list(
        range(0, STEPS * DT_NS + 1, period_ns)
    )
    names = {mk.ns for mk in markers[-1].markers}
    assert "tail" in names
    if CFG.hydro.model == "panel":
        assert {"panels", "wakes"} <= names
    clocks = decode(run1, T.clock)
    assert convert.time_to_ns(clocks[-1].clock) == STEPS * DT_NS
    assert run1.steps == STEPS and run1.sim_time_s == pytest.approx(DURATION, rel=1e-12)


def test_ros_equals_offline(run1, offline):
    _, states = offline
    js = decode(run1, T.joint_states)
    q_ros = np.array([m.position for m in js])
    qd_ros = np.array([m.velocity for m in js])
    q_off = np.array([s.chain.q for s in states])
    qd_off = np.array([s.chain.qd for s in states])
    # Same core calls with the same float64 arguments: identical to the last bit.
    np.testing.assert_array_equal(q_ros, q_off)
    np.testing.assert_array_equal(qd_ros, qd_off)
    thrust = [convert.wrench_arrays(w)[1][0] for w in decode(run1, T.hydro_wrench)]
    assert thrust[1:] == [float(s.loads.force[0]) for s in states[1:]]
    assert np.max(np.abs(q_off[-1])) > 1e-3  # the tail actually moved


def test_lockstep_runs_are_bit_identical(run1):
    r2 = launch_twin(duration_s=DURATION, collect=COLLECT)
    assert r2.ok, r2.message
    for name in COLLECT:
        assert r2.messages[name] == run1.messages[name], name


SIM_TIME = {n: ["-p", "use_sim_time:=true"] for n in ("pump", "dynamics", "hydro")}


@pytest.mark.parametrize(
    "kwargs", [{"composed": True}, {"mode": "realtime"}, {"node_args": SIM_TIME}]
)
def test_composed_realtime_and_sim_time_give_the_same_payloads(standin_dir, standin_run, kwargs):
    r = launch_twin(standin_dir, SHORT * DT_NS * 1e-9, collect=VARIANT_TOPICS, **kwargs)
    assert r.ok, r.message
    for name in VARIANT_TOPICS:
        assert len(r.messages[name]) >= SHORT
        assert r.messages[name] == standin_run.messages[name], name


def test_runtime_parameter_change_and_refusal(standin_dir):
    t_change = 0.4
    with TwinLaunch(standin_dir, collect=[T.pressure.name]) as twin:
        twin.start()
        twin.run_until(t_change)
        (bad,) = twin.set_parameters("pump", {"amplitude_pa": 4.0e5})
        assert not bad.successful
        assert "rated_pressure_pa" in bad.reason and "amplitude_pa" in bad.reason
        (wrong_type,) = twin.set_parameters("pump", {"frequency_hz": "fast"})
        assert not wrong_type.successful
        ok = twin.set_parameters("pump", {"amplitude_pa": 1.0e5, "frequency_hz": 2.0})
        assert all(r.successful for r in ok)
        result = twin.run_until(1.0)
    assert result.ok, result.message
    got = {convert.time_to_ns(m.header.stamp): m.fluid_pressure for m in decode(result, T.pressure)}
    # Reference: the core pump, changed at t_change between two steps (phase-continuous).
    pump = Pump(CFG.pump)
    n_change = int(round(t_change * 1e9)) // DT_NS
    for k in range(1, n_change + 1):
        assert got[k * DT_NS] == pump.advance_to(k * DT_NS * 1e-9)
    pump.set_parameters(amplitude_pa=1.0e5, frequency_hz=2.0)
    for k in range(n_change + 1, int(round(1e9)) // DT_NS + 1):
        assert got[k * DT_NS] == pump.advance_to(k * DT_NS * 1e-9)


def test_bad_parameter_refused_at_start_up(tmp_path):
    bad = tmp_path / "bad_pump.yaml"
    bad.write_text("/fishtail/pump:\n  ros__parameters:\n    amplitude_pa: 400000.0\n")
    proc = subprocess.run(
        [sys.executable, "-m", "fishtail_twin", "node", "pump", "--ros-args", "--params-file", bad],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert "key 'amplitude_pa'" in proc.stderr and "rated_pressure_pa" in proc.stderr
    assert "Traceback" not in proc.stderr
    # The same through -p, which must win over the node-keyed pump.yaml.
    proc = subprocess.run(
        [sys.executable, "-m", "fishtail_twin", "node", "pump", "--ros-args"]
        + ["-p", "frequency_hz:=-1.0"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2
    assert "key 'frequency_hz': expected a value > 0 (in Hz), got -1.0" in proc.stderr


def test_direct_mode_follows_pressure_command(standin_dir):
    from fishtail_twin.ros import topics

    command_pa = -1.2e5
    with TwinLaunch(standin_dir, collect=[T.pressure.name]) as twin:
        twin.start()
        twin.run_until(0.4)
        pub = topics.publisher(twin.node, T.pressure_command)
        twin.wait_for(lambda: pub.get_subscription_count() >= 1, 30.0, "the pump's command sub")
        # Switching to direct holds the current command; the new command comes after it.
        (ok,) = twin.set_parameters("pump", {"mode": "direct"})
        assert ok.successful, ok.reason
        pub.publish(convert.pressure_msg(0, command_pa))
        (bad,) = twin.set_parameters("pump", {"mode": "sideways"})
        assert not bad.successful and "harmonic" in bad.reason
        result = twin.run_until(1.0)
    assert result.ok, result.message
    last = decode(result, T.pressure)[-1]
    assert convert.time_to_ns(last.header.stamp) == int(round(1e9))
    # First-order lag (tau = lag_time_constant_s = 0.02 s): 0.6 s = 30 tau after the switch
    # the pressure has settled on the held command to exp(-30) ~ 1e-13 of the jump.
    assert CFG.pump.lag_time_constant_s <= 0.02
    np.testing.assert_allclose(last.fluid_pressure, command_pa, rtol=1e-9)


def test_nodes_started_by_hand_in_any_order(standin_dir, standin_run):
    """Without the launcher: the dynamics node first (run_until_s), the others later; the
    transient_local handshake topics hand them the step in flight. Same payloads."""
    import os
    import signal
    import time

    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    from fishtail_twin.ros import topics
    from fishtail_twin.ros.env import ros_environment

    end_s = SHORT * DT_NS * 1e-9
    node_cmd = [sys.executable, "-m", "fishtail_twin", "node", "--config", str(standin_dir)]
    ctx = Context()
    rclpy.init(context=ctx)
    procs = []
    try:
        listener = rclpy.create_node("test_listener", context=ctx)
        executor = SingleThreadedExecutor(context=ctx)
        executor.add_node(listener)
        got: dict[str, list[bytes]] = {T.joint_states.name: [], T.hydro_wrench.name: []}
        for spec in (T.joint_states, T.hydro_wrench):
            listener.create_subscription(
                topics.message_class(spec),
                spec.name,
                got[spec.name].append,
                topics.qos_profile(spec),
                raw=True,
            )
        order = [("dynamics", ["-p", f"run_until_s:={end_s}"]), ("hydro", []), ("pump", [])]
        for name, extra in order:
            procs.append(
                subprocess.Popen(
                    [*node_cmd, name, "--ros-args", *extra],
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL,
                    env=ros_environment(),  # with the fast-discovery profile
                )
            )
            deadline = time.monotonic() + 60
            while name not in listener.get_node_names():  # this node is up before the next
                assert time.monotonic() < deadline, f"{name} not discovered"
                assert procs[-1].poll() is None, f"{name} exited"
                executor.spin_once(timeout_sec=0.05)
        deadline = time.monotonic() + 60
        while len(got[T.hydro_wrench.name]) < SHORT + 1:
            assert time.monotonic() < deadline, f"got {len(got[T.hydro_wrench.name])} wrenches"
            executor.spin_once(timeout_sec=0.05)
    finally:
        for p in procs:
            if p.poll() is None:
                os.kill(p.pid, signal.SIGINT)
        for p in procs:
            p.wait(timeout=30)
        rclpy.try_shutdown(context=ctx)
    for name in (T.joint_states.name, T.hydro_wrench.name):
        assert got[name] == standin_run.messages[name], name
