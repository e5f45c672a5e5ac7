"""``/robot_description``: the tail's URDF on a latched topic (the launcher's)."""

from __future__ import annotations

from typing import Any

from fishtail_twin.config import TwinConfig
from fishtail_twin.ros.description.urdf import tail_urdf

__all__ = ["publish_robot_description"]


def publish_robot_description(node: Any, cfg: TwinConfig) -> Any:
    """Publish :func:`tail_urdf` once on ``topics.yaml`` ``robot_description``
    (``std_msgs/String``, reliable, transient-local: a late subscriber still gets it, as
    from ``robot_state_publisher``); returns the publisher, which must stay alive."""
    from std_msgs.msg import String

    from fishtail_twin.ros import topics

    pub = topics.publisher(node, cfg.topics.robot_description)
    pub.publish(String(data=tail_urdf(cfg)))
    return pub
