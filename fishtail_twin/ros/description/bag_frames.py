"""What the recorder adds to every bag: ``/robot_description``, ``/tf`` and ``/tf_static``.

There is no ``tf2_msgs`` wheel, so no ``/tf`` on DDS; the recorder derives it, as
``robot_state_publisher`` would, from what it records (:class:`BagFrames`):

* each ``joint_states`` message gives one ``/tf`` message (``tf2_msgs/msg/TFMessage``,
  :mod:`.tfmsg`) with the N joint transforms of the URDF's tree (:mod:`.frames`), stamped
  and logged at the joint state's time; the first one also gives ``/tf_static`` (the
  fixed ``link_N -> fin``), once, offered transient-local as tf2's static broadcaster does;
* each ``odom`` message (free swimming) gives a ``/tf`` message ``world -> fish_body``;
* ``/robot_description`` is recorded from the graph (the launcher publishes it, latched);
  a bag of a twin started without the launcher gets the URDF of the recorder's own
  config when the recording ends, logged at the bag's first log time.

A replay in a Foxglove-compatible app, or ``ros2 bag play`` on a full ROS install, then
poses the URDF. ``rosbags`` decodes ``/tf`` from the schema in the file (tested).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from fishtail_twin.config import TwinConfig
from fishtail_twin.ros.bag.qos import qos_dict
from fishtail_twin.ros.description import frames, tfmsg
from fishtail_twin.ros.description.urdf import BODY_LINK, tail_urdf

__all__ = ["TF_TOPIC", "TF_STATIC_TOPIC", "BagFrames"]

TF_TOPIC = "/tf"
TF_STATIC_TOPIC = "/tf_static"
#: tf2's QoS: /tf reliable, volatile, depth 100; /tf_static reliable, transient-local, 1
_TF_QOS = [qos_dict(depth=100)]
_TF_STATIC_QOS = [qos_dict(depth=1, durability="transient_local")]


class BagFrames:
    """The recorder's frames and URDF for one bag.

    Args:
        writer: the bag's :class:`~fishtail_twin.ros.bag.writer.BagWriter`.
        cfg: the twin's config (topic names, link lengths, the URDF).
        warn: called once with a sentence if a joint state cannot be turned into frames.
    """

    def __init__(self, writer: Any, cfg: TwinConfig, warn: Callable[[str], None]):
        t = cfg.topics
        self.writer = writer
        self.cfg = cfg
        self.warn = warn
        self.description_topic = t.robot_description.name
        self.sources = {t.joint_states.name, t.odom.name, self.description_topic}
        self._joints = t.joint_states.name
        self._added: set[str] = set()
        self._first_log_ns: int | None = None
        self._description_seen = False
        self._warned = False

    def _add(self, topic: str, type_name: str, qos: list[dict[str, Any]]) -> None:
        if topic not in self._added:
            self.writer.add_topic(topic, type_name, qos)
            self._added.add(topic)

    def on_message(self, topic: str, data: bytes, log_ns: int, publish_ns: int) -> None:
        """A message the recorder has just written to ``topic``."""
        if self._first_log_ns is None or log_ns < self._first_log_ns:
            self._first_log_ns = log_ns
        if topic == self.description_topic:
            self._description_seen = True
            return
        try:
            transforms = self._transforms(topic, data, log_ns)
        except (ValueError, KeyError) as exc:
            if not self._warned:
                self._warned = True
                self.warn(f"no /tf from {topic}: {exc}")
            return
        if topic == self._joints and TF_STATIC_TOPIC not in self._added:
            self._add(TF_STATIC_TOPIC, tfmsg.TYPE_NAME, _TF_STATIC_QOS)
            static = frames.static_transforms(self.cfg.robot, log_ns)
            self.writer.write(TF_STATIC_TOPIC, tfmsg.encode(static), log_ns, publish_ns)
        self._add(TF_TOPIC, tfmsg.TYPE_NAME, _TF_QOS)
        self.writer.write(TF_TOPIC, tfmsg.encode(transforms), log_ns, publish_ns)

    def _transforms(self, topic: str, data: bytes, log_ns: int) -> list[tfmsg.Transform]:
        from rclpy.serialization import deserialize_message

        if topic == self._joints:
            from sensor_msgs.msg import JointState

            return frames.joint_state_transforms(
                self.cfg.robot, deserialize_message(data, JointState)
            )
        from nav_msgs.msg import Odometry

        odom = deserialize_message(data, Odometry)
        p, q = odom.pose.pose.position, odom.pose.pose.orientation
        stamp = odom.header.stamp.sec * 1_000_000_000 + odom.header.stamp.nanosec
        child = odom.child_frame_id or BODY_LINK
        return [
            frames.odometry_transform(
                stamp, odom.header.frame_id, child, (p.x, p.y, p.z), (q.x, q.y, q.z, q.w)
            )
        ]

    def close(self) -> bool:
        """Before the bag is finished: the config's URDF if none was recorded; returns
        whether it wrote one."""
        if self._description_seen:
            return False
        from rclpy.serialization import serialize_message
        from std_msgs.msg import String

        if self.description_topic not in self.writer.topics:
            self.writer.add_topic(
                self.description_topic,
                "std_msgs/msg/String",
                [qos_dict(depth=1, durability="transient_local")],
            )
        t = self._first_log_ns or 0
        self.writer.write(
            self.description_topic, serialize_message(String(data=tail_urdf(self.cfg))), t, t
        )
        return True
