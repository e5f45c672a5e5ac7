"""A recording's measured channels, by sensor: :func:`read_recording`.

A *sensor group* is one kind of measurement with a standard message type
(:data:`GROUPS`): ``pressure`` and ``command`` (``sensor_msgs/FluidPressure``, Pa),
``joint_states`` (``sensor_msgs/JointState``, the positions, rad), ``wrench`` (the load
cell, ``geometry_msgs/WrenchStamped``), ``hydro_wrench`` (the twin's ground-truth
``/fishtail/hydro/wrench``) and ``imu`` (``sensor_msgs/Imu``: heading from the
orientation, angular velocity, linear acceleration).

Which topic holds which group: ``--map NAME=TOPIC`` (the robot's names), else the
sensors stage's topic of ``sensors.yaml``, else the twin's ground-truth topic of
``topics.yaml`` (then the twin predicts it without a sensor model: ``Series.raw``). A
recording with any sensor topic is read as a measurement: its ground-truth topics (the
twin's own recording beside its sensors) are left out. Times
are the messages' ``header.stamp`` (the robot's clock, or sim time for the twin's own
recordings), or the log time for a topic whose stamps are all zero.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fishtail_twin.config import SensorsConfig, TopicsConfig
from fishtail_twin.core.sensors.model import channel_names
from fishtail_twin.errors import InputError

__all__ = [
    "GROUPS",
    "SensorGroup",
    "Series",
    "Recording",
    "read_recording",
    "parse_map",
    "default_topics",
]


@dataclass(frozen=True)
class SensorGroup:
    """One kind of measurement: its message type and the channels compared by default."""

    name: str
    type: str
    compared: tuple[str, ...] | None  # None: every channel


#: The sensor groups, by ``--map`` name. The compared channels leave out those the planar
#: twin holds at zero (force z, torques x and y, the roll and pitch rates, +g).
GROUPS: dict[str, SensorGroup] = {
    g.name: g
    for g in (
        SensorGroup("pressure", "sensor_msgs/msg/FluidPressure", None),
        SensorGroup("command", "sensor_msgs/msg/FluidPressure", None),
        SensorGroup("joint_states", "sensor_msgs/msg/JointState", None),
        SensorGroup(
            "wrench", "geometry_msgs/msg/WrenchStamped", ("force_x", "force_y", "torque_z")
        ),
        SensorGroup(
            "hydro_wrench", "geometry_msgs/msg/WrenchStamped", ("force_x", "force_y", "torque_z")
        ),
        SensorGroup(
            "imu",
            "sensor_msgs/msg/Imu",
            ("yaw", "angular_velocity_z", "linear_acceleration_x", "linear_acceleration_y"),
        ),
    )
}


@dataclass
class Series:
    """One group's samples: ``t_ns`` (M,) stamps, ``values`` (M, n), channel names.

    ``raw``: read from the twin's ground-truth topic (no sensor model between the twin
    and these numbers).
    """

    group: str
    topic: str
    t_ns: np.ndarray
    values: np.ndarray
    channels: tuple[str, ...]
    raw: bool = False

    def channel(self, name: str) -> np.ndarray:
        """The samples of one channel (M,)."""
        return self.values[:, self.channels.index(name)]

    def compared(self) -> tuple[str, ...]:
        """The channels compared and fitted by default."""
        keep = GROUPS[self.group].compared
        return self.channels if keep is None else tuple(c for c in self.channels if c in keep)


@dataclass
class Recording:
    """The groups found in one bag."""

    path: str
    series: dict[str, Series]
    damage: list[str] = field(default_factory=list)

    def span_ns(self, groups: Iterable[str] | None = None) -> tuple[int, int]:
        """First and last stamp over ``groups`` (default all), ns."""
        names = list(self.series) if groups is None else list(groups)
        lo = min(int(self.series[g].t_ns[0]) for g in names)
        hi = max(int(self.series[g].t_ns[-1]) for g in names)
        return lo, hi


def parse_map(items: Sequence[str]) -> dict[str, str]:
    """``--map NAME=TOPIC`` options as {NAME: TOPIC}, names checked against :data:`GROUPS`."""
    out: dict[str, str] = {}
    for item in items:
        name, sep, topic = item.partition("=")
        name, topic = name.strip(), topic.strip()
        if not sep or not name or not topic:
            raise InputError(
                f"--map {item!r}: expected NAME=TOPIC, e.g. joint_states=/robot/joints"
            )
        if name not in GROUPS:
            raise InputError(
                f"--map {item!r}: unknown name {name!r}; expected one of {list(GROUPS)}"
            )
        if not topic.startswith("/"):
            topic = "/" + topic
        out[name] = topic
    return out


def default_topics(
    sensors: SensorsConfig, topics: TopicsConfig
) -> dict[str, list[tuple[str, bool]]]:
    """Each group's candidate topics in order, with whether it is ground truth (raw)."""
    specs = sensors.specs()
    truth = {
        "pressure": topics.pressure.name,
        "command": topics.pressure_command.name,
        "joint_states": topics.joint_states.name,
        "hydro_wrench": topics.hydro_wrench.name,
    }
    out: dict[str, list[tuple[str, bool]]] = {}
    for name in GROUPS:
        cands: list[tuple[str, bool]] = []
        if name in specs:
            cands.append((specs[name].topic.name, False))
        if name in truth:
            cands.append((truth[name], True))
        out[name] = cands
    return out


def _quaternion_yaw(q: Any) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _values(group: str, msg: Any, names: tuple[str, ...]) -> list[float]:
    if group in ("pressure", "command"):
        return [float(msg.fluid_pressure)]
    if group == "joint_states":
        pos = list(msg.position)
        if list(msg.name) and all(n in msg.name for n in names):
            index = {n: i for i, n in enumerate(msg.name)}
            return [float(pos[index[n]]) for n in names]
        return [float(v) for v in pos[: len(names)]] + [math.nan] * (len(names) - len(pos))
    if group in ("wrench", "hydro_wrench"):
        f, t = msg.wrench.force, msg.wrench.torque
        return [f.x, f.y, f.z, t.x, t.y, t.z]
    if group == "imu":
        w, a = msg.angular_velocity, msg.linear_acceleration
        return [_quaternion_yaw(msg.orientation), w.x, w.y, w.z, a.x, a.y, a.z]
    raise ValueError(group)


def _unwrap(values: np.ndarray, channels: tuple[str, ...]) -> np.ndarray:
    if "yaw" in channels and len(values):
        i = channels.index("yaw")
        values[:, i] = np.unwrap(values[:, i])
    return values


def read_recording(
    path: str | os.PathLike,
    sensors: SensorsConfig,
    topics: TopicsConfig,
    n_joints: int,
    mapping: Mapping[str, str] | None = None,
    groups: Iterable[str] | None = None,
) -> Recording:
    """Read the sensor groups of the bag at ``path``.

    Args:
        path: bag directory or ``.mcap`` file.
        sensors, topics: the default topic names (``sensors.yaml``, ``topics.yaml``).
        n_joints: the chain's joints (the channels of ``joint_states``).
        mapping: ``--map`` NAME -> TOPIC; a mapped topic must be in the bag.
        groups: the groups wanted (default every group found).

    Raises:
        InputError: a mapped topic missing from the bag or of another type, or a mapped
            topic without messages.
    """
    from rclpy.serialization import deserialize_message

    from fishtail_twin.ros.bag.reader import BagReader
    from fishtail_twin.ros.recorder import import_message_type

    mapping = dict(mapping or {})
    reader = BagReader(path)
    recorded = reader.topics()
    wanted = list(GROUPS) if groups is None else list(groups)
    chosen: dict[str, tuple[str, bool]] = {}
    for name, topic in mapping.items():
        info = recorded.get(topic)
        if info is None:
            have = ", ".join(sorted(recorded)) or "nothing"
            raise InputError(f"{path}: no topic {topic} (--map {name}={topic}); it records {have}")
        if info.type != GROUPS[name].type:
            raise InputError(
                f"{path}: {topic} (--map {name}={topic}) is {info.type}, "
                f"expected {GROUPS[name].type}"
            )
        chosen[name] = (topic, False)
    candidates = default_topics(sensors, topics)
    for name in wanted:
        if name in chosen:
            continue
        for topic, raw in candidates[name]:
            info = recorded.get(topic)
            if info is not None and info.type == GROUPS[name].type and info.count:
                chosen[name] = (topic, raw)
                break
    if any(not raw for _, raw in chosen.values()):
        # a recording of sensors (the robot's, or the sensors stage's): the twin's ground
        # truth beside them is not a measurement
        chosen = {g: c for g, c in chosen.items() if not c[1]}
    names = {g: channel_names("wrench" if g == "hydro_wrench" else g, n_joints) for g in chosen}
    by_topic = {topic: g for g, (topic, _) in chosen.items()}
    rows: dict[str, list[tuple[int, int, list[float]]]] = {g: [] for g in chosen}
    types: dict[str, Any] = {}
    for m in reader.messages(list(by_topic)):
        group = by_topic[m.topic]
        cls = types.get(m.type) or types.setdefault(m.type, import_message_type(m.type))
        msg = deserialize_message(m.data, cls)
        stamp = int(msg.header.stamp.sec) * 1_000_000_000 + int(msg.header.stamp.nanosec)
        rows[group].append((stamp, m.log_time_ns, _values(group, msg, names[group])))
    series: dict[str, Series] = {}
    for group, items in rows.items():
        topic, raw = chosen[group]
        if not items:
            if group in mapping:
                raise InputError(f"{path}: {topic} (--map {group}={topic}) holds no messages")
            continue
        use_log = all(s == 0 for s, _, _ in items)
        items.sort(key=lambda r: r[1] if use_log else r[0])
        t = np.array([r[1] if use_log else r[0] for r in items], dtype=np.int64)
        values = np.array([r[2] for r in items], dtype=float)
        keep = np.concatenate([[True], np.diff(t) > 0])  # one sample per stamp
        series[group] = Series(
            group, topic, t[keep], _unwrap(values[keep], names[group]), names[group], raw
        )
    return Recording(str(path), series, [d.describe() for d in reader.damage])
