"""How many messages a launched run of N steps publishes on each topic (no rclpy).

The lockstep handshake (:mod:`fishtail_twin.ros.dynamics_node`) fixes every message of a
run of N steps, t_k = k dt for k = 0..N, with t_N the run limit:

* per state t_0..t_N (N + 1 each): ``joint_accelerations``, ``joint_states``,
  ``link_poses`` (dynamics node); ``hydro/added_mass``, ``hydro/joint_torques``, each
  ``hydro/link_wrenches/link_i`` and ``hydro/wrench`` (hydro node, the wrench last);
* per step t_1..t_N (N each): ``/clock`` (no clock beyond the run limit) and the pump's
  ``pressure`` answering it;
* ``hydro/markers`` at t_0 and then whenever ``markers_rate_hz`` (sim time) is due;
* ``run_until``: the launcher's one command.
* free swimming (the dynamics node's ``mode: free``): per state also ``dynamics/body_state``
  and ``odom``.
* ``robot_description``: the launcher's one URDF; and what the recorder derives
  (:mod:`fishtail_twin.ros.description.bag_frames`): ``/tf`` per joint state (and per
  odometry message), ``/tf_static`` once.
* the sensors stage (``launch --sensors``): per step the pressure and the pump command,
  per state the joint sensor and the load cell (clamped) or the IMU (free).

So the last step N publishes its state, the pump's p(t_N) (answer to the clock t_N sent
at step N-1) and the hydro loads at t_N, markers if due, and no clock. The launcher stops
the nodes only after the wrench of t_N, and each node waits for its messages to be
acknowledged before it exits, so a recording of the run holds exactly these counts, run
after run (and the same in real-time mode).
"""

from __future__ import annotations

import os

from fishtail_twin.config import SensorsConfig, TwinConfig
from fishtail_twin.ros.description.bag_frames import TF_STATIC_TOPIC, TF_TOPIC
from fishtail_twin.ros.launch_result import RecordingSummary

__all__ = ["expected_counts", "marker_count", "recording_summary"]


def marker_count(cfg: TwinConfig, steps: int) -> int:
    """Markers published over states t_0..t_steps, by the hydro node's rule (due when at
    least one marker period of sim time has passed since the last, in integer ns)."""
    dt_ns = int(round(cfg.chain.dt_s * 1e9))
    period_ns = int(round(1e9 / cfg.topics.markers_rate_hz))
    last, n = -period_ns, 0
    for k in range(steps + 1):
        if k * dt_ns - last >= period_ns:
            last, n = k * dt_ns, n + 1
    return n


def expected_counts(
    cfg: TwinConfig, steps: int, free: bool = False, sensors: SensorsConfig | None = None
) -> dict[str, int]:
    """Topic name -> messages of a run of ``steps`` steps (see the module docstring);
    ``free``: the dynamics node in ``mode: free``; ``sensors``: the sensors stage on
    (``launch --sensors``, :func:`fishtail_twin.ros.sensors.sensor_counts`)."""
    t = cfg.topics
    states = steps + 1
    counts = {
        t.joint_accelerations.name: states,
        t.joint_states.name: states,
        t.link_poses.name: states,
        t.hydro_added_mass.name: states,
        t.hydro_joint_torques.name: states,
        t.hydro_wrench.name: states,
        t.clock.name: steps,
        t.pressure.name: steps,
        t.hydro_markers.name: marker_count(cfg, steps),
        t.run_until.name: 1,
    }
    for i in range(cfg.robot.n_links):
        counts[f"{t.hydro_link_wrench.name}/link_{i + 1}"] = states
    if free:
        counts[t.body_state.name] = counts[t.odom.name] = states
    counts[t.robot_description.name] = 1
    counts[TF_TOPIC] = states * (2 if free else 1)
    counts[TF_STATIC_TOPIC] = 1
    if sensors is not None:
        from fishtail_twin.ros.sensors import sensor_counts

        counts.update(sensor_counts(sensors, steps, free))
    return counts


def recording_summary(
    path: str | os.PathLike,
    cfg: TwinConfig,
    steps: int | None = None,
    free: bool = False,
    sensors: SensorsConfig | None = None,
) -> RecordingSummary:
    """What a launched run's recording holds: ``{"path", "messages", "topics",
    "expected_messages", "damage"}``; ``expected_messages`` is :func:`expected_counts`'s
    total for ``steps`` (None: the run did not complete, so nothing is expected)."""
    from fishtail_twin.errors import InputError
    from fishtail_twin.ros.bag.reader import BagReader

    expected = None if steps is None else sum(expected_counts(cfg, steps, free, sensors).values())
    out = RecordingSummary(
        path=str(path), messages=0, topics=0, expected_messages=expected, damage=[]
    )
    try:
        reader = BagReader(path)
        topics = reader.topics()
    except InputError as exc:  # the recorder died before writing anything
        out["damage"] = [str(exc)]
        return out
    out["messages"] = sum(t.count for t in topics.values())
    out["topics"] = len(topics)
    out["damage"] = [d.describe() for d in reader.damage]
    return out
